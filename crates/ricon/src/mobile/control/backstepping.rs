//! Dynamic tracking control of a nonholonomic robot by backstepping a kinematic law into its
//! reduced dynamics (R. Fierro and F. L. Lewis, "Control of a nonholonomic mobile robot:
//! backstepping kinematics into dynamics", J. Robotic Systems 14(3), 1997).
//!
//! The reduced dynamics of [`crate::mobile::dynamics`] are M̄ ν̇ + V̄ = B̄ τ with M̄ = SᵀMS,
//! V̄ = Sᵀ(M Ṡ ν + V(q, Sν)) and B̄ = SᵀB, ν = [v, ω]. The kinematic law of [`Kanayama`] gives the
//! velocity v_c the robot should have; its time derivative v̇_c is taken along the error motion
//! ė_x = ω e_y − v + v_r cos e_θ, ė_y = −ω e_x + v_r sin e_θ, ė_θ = ω_r − ω and the reference
//! rates. The computed torque
//!
//! τ = B̄⁻¹ (M̄ u + V̄),   u = v̇_c + K₄ (v_c − ν),   K₄ = diag(k₄ᵥ, k₄ω) > 0,
//!
//! makes ν̇ = u with an exact model, so the velocity error decays as v_c − ν ∝ e^{−K₄ t}. The
//! controller holds its own model, which may differ from the plant's.

use nalgebra::{DMatrix, DVector, Matrix2, Vector2};

use super::{tracking_error, Kanayama, RefPoint};
use crate::error::{check_len, check_positive, check_vector, Error, Result};
use crate::mobile::ReducedModel;

/// The Fierro–Lewis controller: a [`Kanayama`] law, the velocity gains K₄ and the controller's
/// own model `M` with its workspace.
pub struct Backstepping<M: ReducedModel> {
    model: M,
    kinematic: Kanayama,
    k4: [f64; 2],
    m: DMatrix<f64>,
    s: DMatrix<f64>,
    b: DMatrix<f64>,
    forces: DVector<f64>,
    sdot: DVector<f64>,
    qd: Vec<f64>,
    commanded: [f64; 2],
    last_lyapunov: f64,
}

impl<M: ReducedModel> Backstepping<M> {
    /// `model`: the controller's model, with two pseudo-velocities [v, ω] (the first three
    /// coordinates of q the pose [x, y, θ]) and two inputs; `kinematic` the tracking law;
    /// `k4` the velocity-loop gains (1/s, each finite and > 0).
    pub fn new(model: M, kinematic: Kanayama, k4: [f64; 2]) -> Result<Self> {
        let (nq, nn, nt) = model.sizes();
        if nq < 3 || nn != 2 || nt != 2 {
            return Err(Error::Model {
                detail: format!(
                    "backstepping needs q ⊇ [x, y, θ], ν = [v, ω] and two inputs; the model has \
                     {nq} coordinates, {nn} pseudo-velocities and {nt} inputs"
                ),
            });
        }
        check_positive("k4[0]", k4[0])?;
        check_positive("k4[1]", k4[1])?;
        Ok(Backstepping {
            model,
            kinematic,
            k4,
            m: DMatrix::zeros(nq, nq),
            s: DMatrix::zeros(nq, 2),
            b: DMatrix::zeros(nq, 2),
            forces: DVector::zeros(nq),
            sdot: DVector::zeros(nq),
            qd: vec![0.0; nq],
            commanded: [0.0; 2],
            last_lyapunov: 0.0,
        })
    }

    /// The kinematic command v_c = [v, ω] of the last step.
    pub fn commanded(&self) -> [f64; 2] {
        self.commanded
    }

    /// Kanayama's V of the kinematic error at the last step.
    pub fn lyapunov(&self) -> f64 {
        self.last_lyapunov
    }

    /// v_c and v̇_c for the error `e`, the measured `nu` and the reference `r`.
    fn command_and_rate(&self, e: &[f64; 3], nu: &[f64; 2], r: &RefPoint) -> ([f64; 2], [f64; 2]) {
        let [kx, ky, kt] = self.kinematic.gains();
        let vc = self.kinematic.law(e, r.v, r.omega);
        let (se, ce) = e[2].sin_cos();
        let [v, w] = *nu;
        let de = [w * e[1] - v + r.v * ce, -w * e[0] + r.v * se, r.omega - w];
        let [dv_r, dw_r] = r.accel;
        let rate = [
            dv_r * ce - r.v * se * de[2] + kx * de[0],
            dw_r + dv_r * (ky * e[1] + kt * se) + r.v * (ky * de[1] + kt * ce * de[2]),
        ];
        (vc, rate)
    }

    /// Wheel inputs `tau` at the state (q, ν) for the reference `r`; no allocation.
    pub fn step(
        &mut self,
        _t: f64,
        q: &[f64],
        nu: &[f64; 2],
        r: &RefPoint,
        tau: &mut [f64; 2],
    ) -> Result<()> {
        let nq = self.qd.len();
        check_vector("q", q, nq)?;
        check_vector("nu", nu, 2)?;
        check_len("tau", tau, 2)?;
        r.check()?;
        let e = tracking_error(&[q[0], q[1], q[2]], &r.pose);
        self.last_lyapunov = self.kinematic.lyapunov_of(&e);
        let (vc, rate) = self.command_and_rate(&e, nu, r);
        self.commanded = vc;
        let u = Vector2::new(
            rate[0] + self.k4[0] * (vc[0] - nu[0]),
            rate[1] + self.k4[1] * (vc[1] - nu[1]),
        );
        self.model.mass(q, &mut self.m);
        self.model.basis(q, &mut self.s);
        self.model.input(q, &mut self.b);
        for i in 0..nq {
            self.qd[i] = self.s[(i, 0)] * nu[0] + self.s[(i, 1)] * nu[1];
        }
        self.model.velocity_forces(q, &self.qd, &mut self.forces);
        self.model.basis_rate(q, nu, &mut self.sdot);
        // M̄u + V̄ = Sᵀ(M(S u + Ṡν) + V): one product with M.
        let mut m_bar_u = Vector2::zeros();
        let mut b_bar = Matrix2::zeros();
        for i in 0..nq {
            let mut row = self.forces[i];
            for k in 0..nq {
                let qdd = self.s[(k, 0)] * u[0] + self.s[(k, 1)] * u[1] + self.sdot[k];
                row += self.m[(i, k)] * qdd;
            }
            for j in 0..2 {
                m_bar_u[j] += self.s[(i, j)] * row;
                for l in 0..2 {
                    b_bar[(j, l)] += self.s[(i, j)] * self.b[(i, l)];
                }
            }
        }
        let inverse = b_bar.try_inverse().ok_or_else(|| Error::Singular {
            what: "input matrix SᵀB",
            detail: "the inputs do not act on both pseudo-velocities".into(),
        })?;
        let t = inverse * m_bar_u;
        *tau = [t[0], t[1]];
        Ok(())
    }
}
