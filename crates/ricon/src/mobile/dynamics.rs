//! Dynamics of wheeled robots under nonholonomic constraints (SCOPE 4.5): Lagrange–d'Alembert
//! equations M(q)q̈ + V(q, q̇) = B(q)τ + Aᵀ(q)λ with the constraints A(q)q̇ = 0, reduced with a
//! basis S(q) of null(A), q̇ = S(q)ν:
//!
//! SᵀMS·ν̇ + Sᵀ(M·Ṡ·ν + V) = SᵀB·τ   (Sarkar, Yun & Kumar 1994; Fierro & Lewis 1997)
//!
//! so the constraint forces drop out. [`ReducedModel`] describes a robot by M, V, S, Ṡν and B;
//! [`reduced_acceleration`] solves the reduced equation for ν̇; [`super::sim::simulate`] integrates
//! (q̇ = Sν, ν̇) by RK4.

use nalgebra::{DMatrix, DVector};

use super::robot::MobileRobot;
use crate::error::{check_len, check_vector, Error, Result};

/// A wheeled robot's dynamics in the form the reduction needs.
pub trait ReducedModel {
    /// Generalised coordinates q, pseudo-velocities ν and inputs τ.
    fn sizes(&self) -> (usize, usize, usize);
    /// M(q), nq × nq.
    fn mass(&self, q: &[f64], m: &mut DMatrix<f64>);
    /// V(q, q̇): velocity-dependent (Coriolis and centripetal) generalised forces.
    fn velocity_forces(&self, q: &[f64], qd: &[f64], v: &mut DVector<f64>);
    /// S(q), nq × nν, spanning the velocities the constraints allow.
    fn basis(&self, q: &[f64], s: &mut DMatrix<f64>);
    /// Ṡ(q, q̇)·ν.
    fn basis_rate(&self, q: &[f64], nu: &[f64], out: &mut DVector<f64>);
    /// B(q), nq × nτ: how the inputs enter.
    fn input(&self, q: &[f64], b: &mut DMatrix<f64>);
    /// The residual A(q)·q̇ of the constraints (for checks).
    fn constraint_residual(&self, q: &[f64], qd: &[f64]) -> f64;
}

/// A shared model is the model: controllers and plants can hold one description.
impl<T: ReducedModel + ?Sized> ReducedModel for std::sync::Arc<T> {
    fn sizes(&self) -> (usize, usize, usize) {
        (**self).sizes()
    }
    fn mass(&self, q: &[f64], m: &mut DMatrix<f64>) {
        (**self).mass(q, m)
    }
    fn velocity_forces(&self, q: &[f64], qd: &[f64], v: &mut DVector<f64>) {
        (**self).velocity_forces(q, qd, v)
    }
    fn basis(&self, q: &[f64], s: &mut DMatrix<f64>) {
        (**self).basis(q, s)
    }
    fn basis_rate(&self, q: &[f64], nu: &[f64], out: &mut DVector<f64>) {
        (**self).basis_rate(q, nu, out)
    }
    fn input(&self, q: &[f64], b: &mut DMatrix<f64>) {
        (**self).input(q, b)
    }
    fn constraint_residual(&self, q: &[f64], qd: &[f64]) -> f64 {
        (**self).constraint_residual(q, qd)
    }
}

/// Workspace of the reduction, sized once for a model.
pub struct ReducedData {
    m: DMatrix<f64>,
    s: DMatrix<f64>,
    b: DMatrix<f64>,
    v: DVector<f64>,
    sdot: DVector<f64>,
    /// q̇ = Sν of the last state passed to [`reduced_acceleration`].
    pub(crate) qd: Vec<f64>,
    /// Kinetic energy ½q̇ᵀMq̇ of the last state passed to [`reduced_acceleration`].
    pub(crate) energy: f64,
}

impl ReducedData {
    pub fn new(model: &dyn ReducedModel) -> Self {
        let (nq, nu, nt) = model.sizes();
        ReducedData {
            m: DMatrix::zeros(nq, nq),
            s: DMatrix::zeros(nq, nu),
            b: DMatrix::zeros(nq, nt),
            v: DVector::zeros(nq),
            sdot: DVector::zeros(nq),
            qd: vec![0.0; nq],
            energy: 0.0,
        }
    }
}

/// ν̇ from SᵀMS·ν̇ = SᵀB·τ − Sᵀ(M·Ṡ·ν + V) into `nu_dot` (and q̇ = Sν into the workspace).
pub fn reduced_acceleration(
    model: &dyn ReducedModel,
    data: &mut ReducedData,
    q: &[f64],
    nu: &[f64],
    tau: &[f64],
    nu_dot: &mut [f64],
) -> Result<()> {
    let (nq, nn, nt) = model.sizes();
    check_vector("q", q, nq)?;
    check_vector("nu", nu, nn)?;
    check_vector("tau", tau, nt)?;
    check_len("nu_dot", nu_dot, nn)?;
    model.mass(q, &mut data.m);
    model.basis(q, &mut data.s);
    model.input(q, &mut data.b);
    let nu_v = DVector::from_column_slice(nu);
    let qd = &data.s * &nu_v;
    data.qd.copy_from_slice(qd.as_slice());
    data.energy = 0.5 * qd.dot(&(&data.m * &qd));
    model.velocity_forces(q, &data.qd, &mut data.v);
    model.basis_rate(q, nu, &mut data.sdot);
    let st = data.s.transpose();
    let reduced = &st * &data.m * &data.s;
    let rhs = &st * (&data.b * DVector::from_column_slice(tau) - &data.m * &data.sdot - &data.v);
    let chol = reduced.clone().cholesky().ok_or_else(|| Error::Singular {
        what: "reduced mass matrix SᵀMS",
        detail: "not positive definite; check the masses and inertias".into(),
    })?;
    nu_dot.copy_from_slice(chol.solve(&rhs).as_slice());
    Ok(())
}

/// Kinetic energy ½νᵀSᵀMSν of the state (q, ν) (J).
pub fn kinetic_energy(
    model: &dyn ReducedModel,
    data: &mut ReducedData,
    q: &[f64],
    nu: &[f64],
) -> f64 {
    model.mass(q, &mut data.m);
    model.basis(q, &mut data.s);
    let qd = &data.s * DVector::from_column_slice(nu);
    0.5 * qd.dot(&(&data.m * &qd))
}

/// A differential drive whose centre of mass lies `com_offset` ahead of the axle (Fierro & Lewis
/// 1997): q = [x, y, θ, φ_R, φ_L] with (x, y) the axle midpoint, ν = [v, ω], τ = [τ_R, τ_L] at the
/// wheels. Mass and inertia (about the centre of mass) of the whole robot; each wheel's spin
/// inertia about its axle.
#[derive(Debug, Clone, PartialEq)]
pub struct DifferentialDriveDynamics {
    pub mass: f64,
    pub inertia: f64,
    pub com_offset: f64,
    pub half_track: f64,
    pub radius: f64,
    pub wheel_inertia: f64,
}

impl DifferentialDriveDynamics {
    pub fn new(
        mass: f64,
        inertia: f64,
        com_offset: f64,
        half_track: f64,
        radius: f64,
        wheel_inertia: f64,
    ) -> Result<Self> {
        for (what, v, min_ok) in [
            ("mass", mass, mass > 0.0),
            ("inertia", inertia, inertia > 0.0),
            ("half track", half_track, half_track > 0.0),
            ("radius", radius, radius > 0.0),
            ("wheel inertia", wheel_inertia, wheel_inertia >= 0.0),
            ("centre-of-mass offset", com_offset, true),
        ] {
            if !(min_ok && v.is_finite()) {
                return Err(Error::Model {
                    detail: format!(
                        "differential drive: {what} = {v}; expected a finite value{}",
                        if what.contains("offset") { "" } else { " > 0" }
                    ),
                });
            }
        }
        Ok(Self {
            mass,
            inertia,
            com_offset,
            half_track,
            radius,
            wheel_inertia,
        })
    }
}

impl ReducedModel for DifferentialDriveDynamics {
    fn sizes(&self) -> (usize, usize, usize) {
        (5, 2, 2)
    }

    fn mass(&self, q: &[f64], m: &mut DMatrix<f64>) {
        let (s, c) = q[2].sin_cos();
        let (mm, d) = (self.mass, self.com_offset);
        m.fill(0.0);
        m[(0, 0)] = mm;
        m[(1, 1)] = mm;
        m[(0, 2)] = -mm * d * s;
        m[(2, 0)] = -mm * d * s;
        m[(1, 2)] = mm * d * c;
        m[(2, 1)] = mm * d * c;
        m[(2, 2)] = self.inertia + mm * d * d;
        m[(3, 3)] = self.wheel_inertia;
        m[(4, 4)] = self.wheel_inertia;
    }

    fn velocity_forces(&self, q: &[f64], qd: &[f64], v: &mut DVector<f64>) {
        let (s, c) = q[2].sin_cos();
        let k = self.mass * self.com_offset * qd[2] * qd[2];
        v.fill(0.0);
        v[0] = -k * c;
        v[1] = -k * s;
    }

    fn basis(&self, q: &[f64], s: &mut DMatrix<f64>) {
        let (sn, c) = q[2].sin_cos();
        let (b, r) = (self.half_track, self.radius);
        s.fill(0.0);
        s[(0, 0)] = c;
        s[(1, 0)] = sn;
        s[(2, 1)] = 1.0;
        s[(3, 0)] = 1.0 / r;
        s[(3, 1)] = b / r;
        s[(4, 0)] = 1.0 / r;
        s[(4, 1)] = -b / r;
    }

    fn basis_rate(&self, q: &[f64], nu: &[f64], out: &mut DVector<f64>) {
        let (s, c) = q[2].sin_cos();
        out.fill(0.0);
        out[0] = -nu[0] * nu[1] * s;
        out[1] = nu[0] * nu[1] * c;
    }

    fn input(&self, _q: &[f64], b: &mut DMatrix<f64>) {
        b.fill(0.0);
        b[(3, 0)] = 1.0;
        b[(4, 1)] = 1.0;
    }

    fn constraint_residual(&self, q: &[f64], qd: &[f64]) -> f64 {
        let (s, c) = q[2].sin_cos();
        let (b, r) = (self.half_track, self.radius);
        let lateral = -qd[0] * s + qd[1] * c;
        let forward = qd[0] * c + qd[1] * s;
        let right = forward + b * qd[2] - r * qd[3];
        let left = forward - b * qd[2] - r * qd[4];
        (lateral * lateral + right * right + left * left).sqrt()
    }
}

/// An omnidirectional robot (Uranus) with massless rollers: q = [x, y, θ, φ₁ … φₘ], ν the body
/// twist [vₓ, v_y, ω] in robot axes, τ the torques of its m driven wheels, whose rates are
/// φ̇ = W·ν by the actuated inverse solution of `robot`.
#[derive(Debug, Clone, PartialEq)]
pub struct OmniDynamics {
    pub mass: f64,
    pub inertia: f64,
    pub wheel_inertia: f64,
    /// W (m × 3), row-major.
    rates: Vec<f64>,
    wheels: usize,
}

impl OmniDynamics {
    pub fn new(robot: &MobileRobot, mass: f64, inertia: f64, wheel_inertia: f64) -> Result<Self> {
        if robot.mobility() != 3 || robot.wheels().iter().any(|w| w.steerable()) {
            return Err(Error::Model {
                detail: format!(
                    "robot \"{}\": omnidirectional dynamics need δm = 3 and no steered wheels",
                    robot.name
                ),
            });
        }
        for (what, v) in [
            ("mass", mass),
            ("inertia", inertia),
            ("wheel inertia", wheel_inertia),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(Error::Model {
                    detail: format!("{what} = {v}; expected a finite value > 0"),
                });
            }
        }
        let m = robot.actuated_count();
        if m == 0 {
            return Err(Error::Model {
                detail: format!(
                    "robot \"{}\": no driven wheels to apply torques",
                    robot.name
                ),
            });
        }
        let mut rates = vec![0.0; 3 * m];
        let mut steering = robot.reference_steering();
        let mut all = vec![0.0; robot.variable_count()];
        let mut act = vec![0.0; m];
        for axis in 0..3 {
            let mut v = [0.0; 3];
            v[axis] = 1.0;
            robot.inverse(&v, &mut steering, &mut all)?;
            robot.actuated(&all, &steering, &mut act);
            for (i, a) in act.iter().enumerate() {
                rates[i * 3 + axis] = *a;
            }
        }
        Ok(Self {
            mass,
            inertia,
            wheel_inertia,
            rates,
            wheels: m,
        })
    }
}

impl ReducedModel for OmniDynamics {
    fn sizes(&self) -> (usize, usize, usize) {
        (3 + self.wheels, 3, self.wheels)
    }

    fn mass(&self, _q: &[f64], m: &mut DMatrix<f64>) {
        m.fill(0.0);
        m[(0, 0)] = self.mass;
        m[(1, 1)] = self.mass;
        m[(2, 2)] = self.inertia;
        for i in 0..self.wheels {
            m[(3 + i, 3 + i)] = self.wheel_inertia;
        }
    }

    fn velocity_forces(&self, _q: &[f64], _qd: &[f64], v: &mut DVector<f64>) {
        v.fill(0.0);
    }

    fn basis(&self, q: &[f64], s: &mut DMatrix<f64>) {
        let (sn, c) = q[2].sin_cos();
        s.fill(0.0);
        s[(0, 0)] = c;
        s[(0, 1)] = -sn;
        s[(1, 0)] = sn;
        s[(1, 1)] = c;
        s[(2, 2)] = 1.0;
        for i in 0..self.wheels {
            for j in 0..3 {
                s[(3 + i, j)] = self.rates[i * 3 + j];
            }
        }
    }

    fn basis_rate(&self, q: &[f64], nu: &[f64], out: &mut DVector<f64>) {
        let (s, c) = q[2].sin_cos();
        out.fill(0.0);
        out[0] = nu[2] * (-s * nu[0] - c * nu[1]);
        out[1] = nu[2] * (c * nu[0] - s * nu[1]);
    }

    fn input(&self, _q: &[f64], b: &mut DMatrix<f64>) {
        b.fill(0.0);
        for i in 0..self.wheels {
            b[(3 + i, i)] = 1.0;
        }
    }

    fn constraint_residual(&self, q: &[f64], qd: &[f64]) -> f64 {
        let (s, c) = q[2].sin_cos();
        let body = [c * qd[0] + s * qd[1], -s * qd[0] + c * qd[1], qd[2]];
        (0..self.wheels)
            .map(|i| {
                let want: f64 = (0..3).map(|j| self.rates[i * 3 + j] * body[j]).sum();
                (qd[3 + i] - want).powi(2)
            })
            .sum::<f64>()
            .sqrt()
    }
}
