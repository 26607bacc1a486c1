//! `ricon.mobile.control`: controllers of wheeled robots, and their closed loops in Rust.

use std::sync::{Arc, Mutex};

use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use ricon::mobile::control::{
    self as mc, Backstepping, Car, PathFollower, SampledPath, SamsonLaw, TrailerController,
    UnicycleController,
};
use ricon::mobile::planning::OnAxleTrailers;
use ricon::mobile::sim::{self as ms, MobileReference};
use ricon::mobile::ReducedModel;

use crate::convert::{input, vec_array};
use crate::errors::{raise, IntoPy};
use crate::mobile::{PyMobileDynamics, PyTractorTrailer};
use crate::mobile_planning::read_pose;

type Model = Arc<dyn ReducedModel + Send + Sync>;

/// A kinematic unicycle controller (commands [v, ω]) run by `ricon.sim.simulate_unicycle`:
/// made by `Kanayama` or `PolarPosture`.
#[pyclass(name = "UnicycleController", module = "ricon.mobile.control", frozen)]
pub struct PyUnicycleController {
    inner: Mutex<Box<dyn UnicycleController>>,
    name: &'static str,
}

#[pymethods]
impl PyUnicycleController {
    /// [v, ω] for the measured `pose` at time t and the reference pose with its (v_r, ω_r).
    #[pyo3(signature = (t, pose, reference, v_r, omega_r))]
    fn step(
        &self,
        t: f64,
        pose: &Bound<'_, PyAny>,
        reference: &Bound<'_, PyAny>,
        v_r: f64,
        omega_r: f64,
    ) -> PyResult<[f64; 2]> {
        let p = read_pose(pose, "pose")?;
        let r = mc::RefPoint::new(read_pose(reference, "reference")?, v_r, omega_r);
        let mut out = [0.0; 2];
        self.inner
            .lock()
            .expect("controller lock")
            .step(t, &p, &r, &mut out)
            .py_err()?;
        Ok(out)
    }

    /// The Lyapunov function at the last step, where the law has one.
    #[getter]
    fn lyapunov(&self) -> Option<f64> {
        self.inner.lock().expect("controller lock").lyapunov()
    }

    fn reset(&self) {
        self.inner.lock().expect("controller lock").reset();
    }

    fn __repr__(&self) -> String {
        format!("{}()", self.name)
    }
}

/// Kanayama et al.'s tracking law v = v_r cos e_θ + K_x e_x, ω = ω_r + v_r(K_y e_y + K_θ sin e_θ)
/// with the robot-frame error e; K_θ defaults to 2√K_y (critical damping). With `limits` =
/// (v_max, ω_max, a_max, α_max, dt) the commands are clipped in size and rate.
#[pyfunction]
#[pyo3(name = "Kanayama", signature = (kx, ky, ktheta=None, limits=None))]
pub fn kanayama(
    kx: f64,
    ky: f64,
    ktheta: Option<f64>,
    limits: Option<(f64, f64, f64, f64, f64)>,
) -> PyResult<PyUnicycleController> {
    let mut law = match ktheta {
        Some(k) => mc::Kanayama::new(kx, ky, k),
        None => mc::Kanayama::critically_damped(kx, ky),
    }
    .py_err()?;
    if let Some((v, w, a, al, dt)) = limits {
        law = law.with_limiter(mc::Limiter::new(v, w, a, al, dt).py_err()?);
    }
    Ok(PyUnicycleController {
        inner: Mutex::new(Box::new(law)),
        name: "Kanayama",
    })
}

/// Posture stabilisation by the polar-coordinate law (Aicardi et al. 1995): stops within
/// `tolerance` of the goal given as the reference pose.
#[pyfunction]
#[pyo3(name = "PolarPosture", signature = (k_rho=1.0, k_alpha=3.0, k_beta=1.0, tolerance=1e-4))]
pub fn polar_posture(
    k_rho: f64,
    k_alpha: f64,
    k_beta: f64,
    tolerance: f64,
) -> PyResult<PyUnicycleController> {
    let law = mc::PolarPosture::new(k_rho, k_alpha, k_beta, tolerance).py_err()?;
    Ok(PyUnicycleController {
        inner: Mutex::new(Box::new(law)),
        name: "PolarPosture",
    })
}

/// A car-like robot's path follower (steering angle for the rear-axle pose), made by `Samson`,
/// `PurePursuit` or `Stanley`; run it with `ricon.sim.simulate_car`.
#[pyclass(name = "PathFollower", module = "ricon.mobile.control", frozen)]
pub struct PyPathFollower {
    inner: Mutex<Box<dyn PathFollower>>,
    car: Car,
    name: &'static str,
}

#[pymethods]
impl PyPathFollower {
    /// The steering angle φ for the rear-axle `pose` at speed v ≥ 0.
    fn step(&self, pose: &Bound<'_, PyAny>, v: f64) -> PyResult<f64> {
        let p = read_pose(pose, "pose")?;
        self.inner
            .lock()
            .expect("follower lock")
            .step(&p, v)
            .py_err()
    }

    /// [s, d, θ̃] of the last step: arc length, signed lateral error and heading error.
    #[getter]
    fn path_error(&self) -> [f64; 3] {
        self.inner.lock().expect("follower lock").path_error()
    }

    #[getter]
    fn wheelbase(&self) -> f64 {
        self.car.wheelbase
    }

    fn __repr__(&self) -> String {
        format!("{}(wheelbase={})", self.name, self.car.wheelbase)
    }
}

/// The path as sampled postures (N, 3) and curvatures (N,), or an object with `length`, `pose(s)`
/// and `curvature(s)` (a SpiralPath or SegmentPath) sampled every `step` metres.
fn sampled_path(
    path: &Bound<'_, PyAny>,
    curvature: Option<&Bound<'_, PyAny>>,
    step: f64,
) -> PyResult<SampledPath> {
    if let Some(k) = curvature {
        let poses = input(path, "path")?;
        if poses.ndim() != 2 || poses.shape()[1] != 3 {
            return Err(raise(
                "ShapeError",
                format!("path: expected postures (N, 3), got {:?}", poses.shape()),
            ));
        }
        let k = crate::convert::vector(k, "curvature")?;
        return SampledPath::new(poses.as_slice()?, &k).py_err();
    }
    if !(step.is_finite() && step > 0.0) {
        return Err(raise(
            "ArgumentError",
            format!("step: expected a length > 0 m, got {step}"),
        ));
    }
    let not_a_path = |_| {
        raise(
            "ArgumentError",
            "path: expected a SpiralPath or SegmentPath, or postures (N, 3) with curvature=".into(),
        )
    };
    if let Ok(p) = path.cast::<crate::mobile_planning::PySegmentPath>() {
        if p.get().reverses() {
            return Err(raise(
                "ArgumentError",
                "path: the followers drive forwards; this path has reverse segments (split it at its cusps)"
                    .into(),
            ));
        }
    }
    let length: f64 = path
        .getattr("length")
        .and_then(|l| l.extract())
        .map_err(not_a_path)?;
    let samples = ((length / step).ceil() as usize).clamp(2, 1_000_000) + 1;
    let s: Vec<f64> = (0..samples)
        .map(|i| length * i as f64 / (samples - 1) as f64)
        .collect();
    let py = path.py();
    let s_arr = numpy::PyArray1::from_vec(py, s);
    let poses = input(&path.call_method1("pose", (&s_arr,))?, "path.pose(s)")?;
    let kappa = crate::convert::vector(
        &path.call_method1("curvature", (&s_arr,))?,
        "path.curvature(s)",
    )?;
    SampledPath::new(poses.as_slice()?, &kappa).py_err()
}

fn follower(f: impl PathFollower + 'static, car: Car, name: &'static str) -> PyPathFollower {
    PyPathFollower {
        inner: Mutex::new(Box::new(f)),
        car,
        name,
    }
}

/// Samson's path following in path coordinates (d, θ̃) for a car of `wheelbase` and steering
/// limit `max_steer`: law "chained" (from the chained form) or "nonlinear" (with a sinc-safe
/// sin θ̃/θ̃), gains k2 (1/m²), k3 (1/m). `path`: postures (N, 3) with `curvature` (N,), or a
/// planned path sampled every `step` m.
#[pyfunction]
#[pyo3(name = "Samson", signature = (wheelbase, path, k2=1.0, k3=2.0, law="chained", max_steer=0.6, curvature=None, step=0.01))]
#[allow(clippy::too_many_arguments)]
pub fn samson(
    wheelbase: f64,
    path: &Bound<'_, PyAny>,
    k2: f64,
    k3: f64,
    law: &str,
    max_steer: f64,
    curvature: Option<&Bound<'_, PyAny>>,
    step: f64,
) -> PyResult<PyPathFollower> {
    let car = Car::new(wheelbase, max_steer).py_err()?;
    let law = match law {
        "chained" => SamsonLaw::Chained { k2, k3 },
        "nonlinear" => SamsonLaw::Nonlinear { k2, k3 },
        other => {
            return Err(raise(
                "ArgumentError",
                format!("law: expected \"chained\" or \"nonlinear\", got {other:?}"),
            ))
        }
    };
    let p = sampled_path(path, curvature, step)?;
    Ok(follower(
        mc::Samson::new(car, p, law).py_err()?,
        car,
        "Samson",
    ))
}

/// Pure pursuit (Coulter 1992): steer onto the arc through the path point `lookahead` m ahead.
#[pyfunction]
#[pyo3(name = "PurePursuit", signature = (wheelbase, path, lookahead=1.0, max_steer=0.6, curvature=None, step=0.01))]
pub fn pure_pursuit(
    wheelbase: f64,
    path: &Bound<'_, PyAny>,
    lookahead: f64,
    max_steer: f64,
    curvature: Option<&Bound<'_, PyAny>>,
    step: f64,
) -> PyResult<PyPathFollower> {
    let car = Car::new(wheelbase, max_steer).py_err()?;
    let p = sampled_path(path, curvature, step)?;
    Ok(follower(
        mc::PurePursuit::new(car, p, lookahead).py_err()?,
        car,
        "PurePursuit",
    ))
}

/// Stanley (Thrun et al. 2006): φ = θ̃_front + atan(k·d / (softening + v)) at the front axle.
#[pyfunction]
#[pyo3(name = "Stanley", signature = (wheelbase, path, gain=2.0, softening=0.1, max_steer=0.6, curvature=None, step=0.01))]
#[allow(clippy::too_many_arguments)]
pub fn stanley(
    wheelbase: f64,
    path: &Bound<'_, PyAny>,
    gain: f64,
    softening: f64,
    max_steer: f64,
    curvature: Option<&Bound<'_, PyAny>>,
    step: f64,
) -> PyResult<PyPathFollower> {
    let car = Car::new(wheelbase, max_steer).py_err()?;
    let p = sampled_path(path, curvature, step)?;
    Ok(follower(
        mc::Stanley::new(car, p, gain, softening).py_err()?,
        car,
        "Stanley",
    ))
}

/// A tractor–trailer controller in chained form (tractor commands [v₀, ω₀]); made by
/// `ChainedLineFollower` or `ChainedStabiliser`; run it with `ricon.sim.simulate_trailer`.
#[pyclass(name = "TrailerController", module = "ricon.mobile.control", frozen)]
pub struct PyTrailerController {
    inner: Mutex<Box<dyn TrailerController>>,
    name: &'static str,
}

#[pymethods]
impl PyTrailerController {
    /// [v₀, ω₀] for the state [x, y, θ₀ … θₙ].
    fn step(&self, state: &Bound<'_, PyAny>) -> PyResult<[f64; 2]> {
        let x = crate::convert::vector(state, "state")?;
        self.inner
            .lock()
            .expect("controller lock")
            .step(&x)
            .py_err()
    }

    fn __repr__(&self) -> String {
        format!("{}()", self.name)
    }
}

/// Follow the x axis of `line` = [x, y, θ] with the last trailer at tractor speed `speed`, every
/// pole of the chained error at −`rate` (1/m); a hitch angle reaching `jackknife` ends the run.
#[pyfunction]
#[pyo3(name = "ChainedLineFollower", signature = (trailer, line, speed=1.0, rate=1.0, jackknife=1.2))]
pub fn chained_line_follower(
    trailer: &PyTractorTrailer,
    line: &Bound<'_, PyAny>,
    speed: f64,
    rate: f64,
    jackknife: f64,
) -> PyResult<PyTrailerController> {
    let form = OnAxleTrailers::of(&trailer.inner).py_err()?;
    let line = read_pose(line, "line")?;
    let c = mc::ChainedPathFollower::new(form, line, speed, rate, jackknife).py_err()?;
    Ok(PyTrailerController {
        inner: Mutex::new(Box::new(c)),
        name: "ChainedLineFollower",
    })
}

/// Follow a curved `path` (a planned path, or postures (N, 3) with `curvature`) with the last
/// trailer's axle: the chained law in the path's tangent frame at each step's projection, with
/// the path's curvature as feed-forward.
#[pyfunction]
#[pyo3(name = "ChainedPathFollower", signature = (trailer, path, speed=1.0, rate=1.0, jackknife=1.2, curvature=None, step=0.01))]
pub fn chained_path_follower(
    trailer: &PyTractorTrailer,
    path: &Bound<'_, PyAny>,
    speed: f64,
    rate: f64,
    jackknife: f64,
    curvature: Option<&Bound<'_, PyAny>>,
    step: f64,
) -> PyResult<PyTrailerController> {
    let form = OnAxleTrailers::of(&trailer.inner).py_err()?;
    let path = sampled_path(path, curvature, step)?;
    let c = mc::ChainedPathFollower::along(form, path, speed, rate, jackknife).py_err()?;
    Ok(PyTrailerController {
        inner: Mutex::new(Box::new(c)),
        name: "ChainedPathFollower",
    })
}

/// Stabilise the tractor–trailer to `goal` = [x, y, θ] (the last axle there, every body along θ)
/// by Astolfi's σ-process in chained form: u₁ = −k z₁, the rest at poles −`rate`.
#[pyfunction]
#[pyo3(name = "ChainedStabiliser", signature = (trailer, goal, k=0.5, rate=1.5, tolerance=1e-3, jackknife=1.2))]
pub fn chained_stabiliser(
    trailer: &PyTractorTrailer,
    goal: &Bound<'_, PyAny>,
    k: f64,
    rate: f64,
    tolerance: f64,
    jackknife: f64,
) -> PyResult<PyTrailerController> {
    let form = OnAxleTrailers::of(&trailer.inner).py_err()?;
    let goal = read_pose(goal, "goal")?;
    let c = mc::ChainedStabiliser::new(form, goal, k, rate, tolerance, jackknife).py_err()?;
    Ok(PyTrailerController {
        inner: Mutex::new(Box::new(c)),
        name: "ChainedStabiliser",
    })
}

/// Fierro & Lewis's backstepping: the Kanayama law (kx, ky, kθ) backstepped into the reduced
/// dynamics `model` (the controller's model, which may differ from the plant) by computed
/// torque with velocity-loop gains k4 = (k_v, k_ω).
#[pyclass(name = "Backstepping", module = "ricon.mobile.control", frozen)]
pub struct PyBackstepping {
    inner: Mutex<Backstepping<Model>>,
}

#[pymethods]
impl PyBackstepping {
    #[new]
    #[pyo3(signature = (model, kx=2.0, ky=4.0, ktheta=None, k4=(10.0, 10.0)))]
    fn new(
        model: &PyMobileDynamics,
        kx: f64,
        ky: f64,
        ktheta: Option<f64>,
        k4: (f64, f64),
    ) -> PyResult<Self> {
        let law = match ktheta {
            Some(k) => mc::Kanayama::new(kx, ky, k),
            None => mc::Kanayama::critically_damped(kx, ky),
        }
        .py_err()?;
        let c = Backstepping::new(model.inner.clone(), law, [k4.0, k4.1]).py_err()?;
        Ok(PyBackstepping {
            inner: Mutex::new(c),
        })
    }

    fn __repr__(&self) -> String {
        "Backstepping()".into()
    }
}

/// Samples of a closed mobile loop, one per step: t (K,), state (K, n), input (K, 2), error
/// (K, 3) — [e_x, e_y, e_θ] in the robot frame for tracking, [s, d, θ̃] for a path follower,
/// [y_n, θ_n, max hitch angle] for a tractor–trailer — lyapunov (K,) where the law has one,
/// and for the dynamic robot nu (K, 2) and velocity_error (K, 2) = v_c − ν.
#[pyclass(name = "MobileRun", module = "ricon.sim", frozen, get_all)]
pub struct PyMobileRun {
    t: Py<PyAny>,
    state: Py<PyAny>,
    input: Py<PyAny>,
    error: Py<PyAny>,
    lyapunov: Py<PyAny>,
    nu: Py<PyAny>,
    velocity_error: Py<PyAny>,
}

#[pymethods]
impl PyMobileRun {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("MobileRun({} samples)", self.t.bind(py).len()?))
    }
}

impl PyMobileRun {
    fn new(py: Python<'_>, r: ms::MobileRun) -> PyResult<Self> {
        let k = r.t.len();
        let width = r.state.len().checked_div(k).unwrap_or(0);
        let pairs = |v: Vec<f64>| {
            let rows = v.len() / 2;
            vec_array(py, v, &[rows, 2])
        };
        Ok(PyMobileRun {
            t: vec_array(py, r.t, &[k])?,
            state: vec_array(py, r.state, &[k, width])?,
            input: pairs(r.input)?,
            error: vec_array(py, r.error, &[k, 3])?,
            lyapunov: vec_array(py, r.lyapunov.clone(), &[r.lyapunov.len()])?,
            nu: pairs(r.nu)?,
            velocity_error: pairs(r.velocity_error)?,
        })
    }
}

/// A reference (pose (K, 3), v (K,), omega (K,)[, accel (K, 2)]) as arrays.
struct Reference {
    pose: Vec<f64>,
    v: Vec<f64>,
    omega: Vec<f64>,
    accel: Option<Vec<f64>>,
}

impl Reference {
    fn parse(obj: &Bound<'_, PyAny>) -> PyResult<Self> {
        let parts: Vec<Bound<'_, PyAny>> = match obj.cast::<PyTuple>() {
            Ok(t) => t.iter().collect(),
            Err(_) => obj.try_iter()?.collect::<PyResult<_>>()?,
        };
        if !(3..=4).contains(&parts.len()) {
            return Err(raise(
                "ArgumentError",
                format!(
                    "reference: expected (pose, v, omega) or (pose, v, omega, accel), got {} parts",
                    parts.len()
                ),
            ));
        }
        let flat = |o: &Bound<'_, PyAny>, name: &str| -> PyResult<Vec<f64>> {
            Ok(input(o, name)?.as_slice()?.to_vec())
        };
        Ok(Reference {
            pose: flat(&parts[0], "reference pose")?,
            v: flat(&parts[1], "reference v")?,
            omega: flat(&parts[2], "reference omega")?,
            accel: match parts.get(3) {
                Some(a) => Some(flat(a, "reference accel")?),
                None => None,
            },
        })
    }

    fn view(&self) -> MobileReference<'_> {
        MobileReference {
            pose: &self.pose,
            v: &self.v,
            omega: &self.omega,
            accel: self.accel.as_deref(),
        }
    }
}

/// Run a unicycle controller from `pose0` along `reference` = (pose (K, 3), v (K,), omega (K,)
/// [, accel (K, 2)]) sampled every `dt`, the kinematic unicycle integrated by RK4 in Rust.
#[pyfunction]
pub fn simulate_unicycle(
    py: Python<'_>,
    controller: &PyUnicycleController,
    reference: &Bound<'_, PyAny>,
    pose0: &Bound<'_, PyAny>,
    dt: f64,
) -> PyResult<PyMobileRun> {
    let r = Reference::parse(reference)?;
    let p0 = read_pose(pose0, "pose0")?;
    let mut guard = controller.inner.lock().expect("controller lock");
    let c: &mut dyn UnicycleController = &mut **guard;
    let run = py
        .detach(|| ms::simulate_unicycle(c, &r.view(), &p0, dt))
        .py_err()?;
    PyMobileRun::new(py, run)
}

/// Run a car path follower from the rear-axle `pose0` at constant `speed` for `steps` steps.
#[pyfunction]
pub fn simulate_car(
    py: Python<'_>,
    follower: &PyPathFollower,
    speed: f64,
    pose0: &Bound<'_, PyAny>,
    steps: usize,
    dt: f64,
) -> PyResult<PyMobileRun> {
    let p0 = read_pose(pose0, "pose0")?;
    let car = follower.car;
    let mut guard = follower.inner.lock().expect("follower lock");
    let f: &mut dyn PathFollower = &mut **guard;
    let run = py
        .detach(|| ms::simulate_car(f, &car, speed, &p0, steps, dt))
        .py_err()?;
    PyMobileRun::new(py, run)
}

/// Run a tractor–trailer controller on `trailer` from `state0` = [x, y, θ₀ … θₙ].
#[pyfunction]
pub fn simulate_trailer(
    py: Python<'_>,
    controller: &PyTrailerController,
    trailer: &PyTractorTrailer,
    state0: &Bound<'_, PyAny>,
    steps: usize,
    dt: f64,
) -> PyResult<PyMobileRun> {
    let x0 = crate::convert::vector(state0, "state0")?;
    let mut guard = controller.inner.lock().expect("controller lock");
    let c: &mut dyn TrailerController = &mut **guard;
    let model = &trailer.inner;
    let run = py
        .detach(|| ms::simulate_trailer(c, model, &x0, steps, dt))
        .py_err()?;
    PyMobileRun::new(py, run)
}

/// Run the backstepping controller on the reduced dynamics `plant` from (q0, nu0) along
/// `reference` (as for `simulate_unicycle`).
#[pyfunction]
pub fn simulate_dynamic(
    py: Python<'_>,
    controller: &PyBackstepping,
    plant: &PyMobileDynamics,
    reference: &Bound<'_, PyAny>,
    q0: &Bound<'_, PyAny>,
    nu0: (f64, f64),
    dt: f64,
) -> PyResult<PyMobileRun> {
    let r = Reference::parse(reference)?;
    let q0 = crate::convert::vector(q0, "q0")?;
    let mut guard = controller.inner.lock().expect("controller lock");
    let c: &mut Backstepping<Model> = &mut guard;
    let model = plant.inner.clone();
    let run = py
        .detach(|| ms::simulate_dynamic(c, &model, &r.view(), &q0, &[nu0.0, nu0.1], dt))
        .py_err()?;
    PyMobileRun::new(py, run)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyUnicycleController>()?;
    m.add_class::<PyPathFollower>()?;
    m.add_class::<PyTrailerController>()?;
    m.add_class::<PyBackstepping>()?;
    m.add_class::<PyMobileRun>()?;
    for f in [
        wrap_pyfunction!(kanayama, m)?,
        wrap_pyfunction!(polar_posture, m)?,
        wrap_pyfunction!(samson, m)?,
        wrap_pyfunction!(pure_pursuit, m)?,
        wrap_pyfunction!(stanley, m)?,
        wrap_pyfunction!(chained_line_follower, m)?,
        wrap_pyfunction!(chained_path_follower, m)?,
        wrap_pyfunction!(chained_stabiliser, m)?,
        wrap_pyfunction!(simulate_unicycle, m)?,
        wrap_pyfunction!(simulate_car, m)?,
        wrap_pyfunction!(simulate_trailer, m)?,
        wrap_pyfunction!(simulate_dynamic, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
