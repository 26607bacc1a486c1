//! `ricon.mobile.odometry`, `transform_twist` and `to_floor` (core `ricon::mobile::odometry`).

use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use ricon::mobile as core;

use crate::convert::{input, vector};
use crate::errors::{raise, IntoPy};

/// Dead reckoning of body twists v (K, 3) held over the intervals of `times` (K + 1,): the poses
/// [x, y, θ] (K + 1, 3) from `pose0`, by the exact SE(2) exponential of each twist.
#[pyfunction]
#[pyo3(signature = (v, times, pose0=(0.0, 0.0, 0.0)))]
pub fn odometry(
    py: Python<'_>,
    v: &Bound<'_, PyAny>,
    times: &Bound<'_, PyAny>,
    pose0: (f64, f64, f64),
) -> PyResult<Py<PyAny>> {
    let (twists, times) = (input(v, "v")?, input(times, "times")?);
    if times.ndim() != 1 {
        return Err(raise(
            "ShapeError",
            format!("times: expected shape (K + 1,), got {:?}", times.shape()),
        ));
    }
    let k = match twists.shape() {
        [k, 3] => *k,
        other => {
            return Err(raise(
                "ShapeError",
                format!("v: expected shape (K, 3), got {other:?}"),
            ))
        }
    };
    let (tw, ts) = (twists.as_slice()?, times.as_slice()?);
    // SAFETY: the new array is not shared with anyone, and `integrate` writes every element
    // (or fails, and the array is dropped unread).
    let poses = unsafe { numpy::PyArray2::<f64>::new(py, [k + 1, 3], false) };
    let out = unsafe { poses.as_slice_mut()? };
    py.detach(|| core::integrate(&[pose0.0, pose0.1, pose0.2], tw, ts, out))
        .py_err()?;
    Ok(poses.into_any().unbind())
}

/// The body twist v (3,) seen at a frame fixed on the body at `frame` = (x, y, φ) in the robot
/// frame.
#[pyfunction]
pub fn transform_twist<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    frame: (f64, f64, f64),
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let v = vector(v, "v")?;
    ricon::error::check_vector("v", &v, 3).py_err()?;
    ricon::error::check_finite("frame", &[frame.0, frame.1, frame.2]).py_err()?;
    Ok(PyArray1::from_slice(
        py,
        &core::transform_twist(&[v[0], v[1], v[2]], &[frame.0, frame.1, frame.2]),
    ))
}

/// Floor-frame rates [ẋ, ẏ, θ̇] of the body twist v at heading theta.
#[pyfunction]
pub fn to_floor<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    theta: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let v = vector(v, "v")?;
    ricon::error::check_vector("v", &v, 3).py_err()?;
    ricon::error::check_finite("theta", &[theta]).py_err()?;
    Ok(PyArray1::from_slice(
        py,
        &core::to_floor(&[v[0], v[1], v[2]], theta),
    ))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    for f in [
        wrap_pyfunction!(odometry, m)?,
        wrap_pyfunction!(transform_twist, m)?,
        wrap_pyfunction!(to_floor, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
