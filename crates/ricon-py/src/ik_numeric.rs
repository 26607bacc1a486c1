//! Numeric inverse kinematics of any arm, as `ArmModel.inverse_kinematics_numeric`.

use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use ricon::arm::ik::numeric::{batch_width, solve_batch};
use ricon::arm::ik::{Damping, NumericOptions, Posture};

use crate::arm::PyArmModel;
use crate::convert::{input, vec_array, vector};
use crate::errors::{raise, IntoPy};

/// A numeric IK solution: q, success, position_error (m), rotation_error (rad), iterations (over
/// all starts), starts and reason ("" on success); arrays with a leading N for a batch.
#[pyclass(name = "NumericIKSolution", module = "ricon", frozen, get_all)]
pub struct PyNumericSolution {
    q: Py<PyAny>,
    success: Py<PyAny>,
    position_error: Py<PyAny>,
    rotation_error: Py<PyAny>,
    iterations: Py<PyAny>,
    starts: Py<PyAny>,
    reason: Py<PyAny>,
}

#[pymethods]
impl PyNumericSolution {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let show = |o: &Py<PyAny>| -> PyResult<String> { Ok(o.bind(py).repr()?.to_string()) };
        Ok(format!(
            "NumericIKSolution(success={}, q={}, position_error={}, rotation_error={}, iterations={})",
            show(&self.success)?,
            show(&self.q)?,
            show(&self.position_error)?,
            show(&self.rotation_error)?,
            show(&self.iterations)?
        ))
    }
}

fn damping(kind: &str, value: Option<f64>) -> PyResult<Damping> {
    Ok(match kind {
        "sugihara" => Damping::Sugihara {
            bias: value.unwrap_or(1e-9),
        },
        "chan" => Damping::Chan {
            gain: value.unwrap_or(1.0),
        },
        "wampler" => Damping::Wampler {
            lambda: value.unwrap_or(1e-4),
        },
        other => {
            return Err(raise(
                "ArgumentError",
                format!("damping: expected \"sugihara\", \"chan\" or \"wampler\", got {other:?}"),
            ))
        }
    })
}

impl PyArmModel {
    /// The null-space goal: None, "limits" or a rest posture, with optional weights.
    fn posture(
        &self,
        goal: Option<&Bound<'_, PyAny>>,
        weights: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Option<Posture>> {
        let Some(goal) = goal else {
            return match weights {
                None => Ok(None),
                Some(_) => Err(raise(
                    "ArgumentError",
                    "posture_weights: given without a posture".into(),
                )),
            };
        };
        let mut posture = match goal.extract::<String>() {
            Ok(name) if name == "limits" => Posture::limits_centre(&self.model),
            Ok(other) => {
                return Err(raise(
                    "ArgumentError",
                    format!("posture: expected \"limits\" or a rest posture (n,), got {other:?}"),
                ))
            }
            Err(_) => Posture::rest(&vector(goal, "posture")?),
        };
        if let Some(w) = weights {
            posture.weights = vector(w, "posture_weights")?;
        }
        Ok(Some(posture))
    }
}

#[pymethods]
impl PyArmModel {
    /// Numeric IK by damped least squares with Levenberg–Marquardt acceptance, for any arm: T
    /// (4, 4) or a batch (N, 4, 4) solved in parallel (in order, each seeded by the previous
    /// solution, with `warm_start`), from q0 (n,) or (N, n) (zeros when None). Tolerances on the
    /// position (m) and rotation (rad) error; `mask` six booleans for [x, y, z, rx, ry, rz];
    /// `restarts` extra seeded random starts when a start fails; `damping` "sugihara" (λ = E +
    /// value), "chan" (λ = value·E) or "wampler" (λ = value). For redundant arms, `posture`
    /// picks among the task's solutions: "limits" (the centre of the joint ranges) or a rest
    /// posture (n,), optionally weighted per joint by `posture_weights` (n,).
    #[pyo3(signature = (t, q0=None, *, position_tolerance=1e-10, rotation_tolerance=1e-10, max_iterations=100, restarts=0, seed=0, mask=None, respect_limits=true, damping="sugihara", damping_value=None, warm_start=false, posture=None, posture_weights=None))]
    #[allow(clippy::too_many_arguments)]
    fn inverse_kinematics_numeric(
        &self,
        py: Python<'_>,
        t: &Bound<'_, PyAny>,
        q0: Option<&Bound<'_, PyAny>>,
        position_tolerance: f64,
        rotation_tolerance: f64,
        max_iterations: usize,
        restarts: usize,
        seed: u64,
        mask: Option<[bool; 6]>,
        respect_limits: bool,
        damping: &str,
        damping_value: Option<f64>,
        warm_start: bool,
        posture: Option<&Bound<'_, PyAny>>,
        posture_weights: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyNumericSolution> {
        let n = self.model.dof();
        let options = NumericOptions {
            position_tolerance,
            rotation_tolerance,
            max_iterations,
            restarts,
            seed,
            mask: mask.unwrap_or([true; 6]),
            respect_limits,
            damping: self::damping(damping, damping_value)?,
            posture: self.posture(posture, posture_weights)?,
        };
        let targets = input(t, "T")?;
        let batch = match targets.shape() {
            [4, 4] => None,
            [k, 4, 4] => Some(*k),
            other => {
                return Err(raise(
                    "ShapeError",
                    format!("T: expected (4, 4) or (N, 4, 4), got {other:?}"),
                ))
            }
        };
        let seeds = match q0 {
            None => vec![0.0; n],
            Some(q) => input(q, "q0")?.as_slice()?.to_vec(),
        };
        let count = batch.unwrap_or(1);
        let w = batch_width(n);
        let mut out = vec![0.0; count * w];
        let (model, ts) = (&self.model, targets.as_slice()?);
        py.detach(|| solve_batch(model, ts, &seeds, &options, warm_start, &mut out))
            .py_err()?;
        let column = |c: usize| -> Vec<f64> { out.chunks(w).map(|r| r[n + c]).collect() };
        let q: Vec<f64> = out.chunks(w).flat_map(|r| r[..n].to_vec()).collect();
        let success: Vec<bool> = column(0).iter().map(|s| *s == 1.0).collect();
        let (pos, rot) = (column(1), column(2));
        let reason: Vec<String> = (0..count)
            .map(|i| {
                if success[i] {
                    String::new()
                } else {
                    format!(
                        "did not converge: position error {:.3e} m (tolerance {position_tolerance:.1e}), rotation error {:.3e} rad (tolerance {rotation_tolerance:.1e})",
                        pos[i], rot[i]
                    )
                }
            })
            .collect();
        let ints = |c: usize| -> Vec<i64> { column(c).iter().map(|x| *x as i64).collect() };
        let (iterations, starts) = (ints(3), ints(4));
        let one = |v: Py<PyAny>| -> PyResult<Py<PyAny>> { Ok(v.bind(py).get_item(0)?.unbind()) };
        let shape = |dims: &[usize]| -> Vec<usize> {
            match batch {
                Some(k) => [&[k][..], dims].concat(),
                None => dims.to_vec(),
            }
        };
        let wrap = |v: Py<PyAny>| if batch.is_some() { Ok(v) } else { one(v) };
        Ok(PyNumericSolution {
            q: vec_array(py, q, &shape(&[n]))?,
            success: wrap(vec_array(py, success, &[count])?)?,
            position_error: wrap(vec_array(py, pos, &[count])?)?,
            rotation_error: wrap(vec_array(py, rot, &[count])?)?,
            iterations: wrap(vec_array(py, iterations, &[count])?)?,
            starts: wrap(vec_array(py, starts, &[count])?)?,
            reason: if batch.is_some() {
                reason.into_pyobject(py)?.into_any().unbind()
            } else {
                reason[0].clone().into_pyobject(py)?.into_any().unbind()
            },
        })
    }
}
