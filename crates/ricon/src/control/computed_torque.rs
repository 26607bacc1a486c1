//! Computed-torque control (Paul 1972; Luh, Walker & Paul 1980): τ = M̂(q)(q̈_d + Kd·ė + Kp·e) +
//! Ĉ(q, q̇)q̇ + ĝ(q), evaluated as one Newton–Euler call of the controller's model. With an exact
//! model the error obeys ë + Kd·ė + Kp·e = 0; give a model with parameter errors to study
//! robustness.

use super::{ArmController, ModelBased, Setpoint};
use crate::arm::dynamics::inverse_dynamics;
use crate::arm::ArmModel;
use crate::error::Result;

pub struct ComputedTorque {
    /// Its scratch holds the commanded acceleration q̈_d + Kd·ė + Kp·e.
    base: ModelBased,
    actuators: bool,
}

impl ComputedTorque {
    /// `model` is the controller's model; `actuators` includes its drive model in the torques.
    pub fn new(model: ArmModel, kp: &[f64], kd: &[f64], actuators: bool) -> Result<Self> {
        Ok(ComputedTorque {
            base: ModelBased::new(model, kp, kd)?,
            actuators,
        })
    }
}

impl ArmController for ComputedTorque {
    fn step(
        &mut self,
        _t: f64,
        _dt: f64,
        q: &[f64],
        qd: &[f64],
        r: &Setpoint<'_>,
        tau: &mut [f64],
    ) -> Result<()> {
        let c = &mut self.base;
        c.gains.feedback(q, qd, r, &mut c.scratch);
        for (a, desired) in c.scratch.iter_mut().zip(r.qdd) {
            *a += desired;
        }
        inverse_dynamics(
            &c.model,
            &mut c.data,
            q,
            qd,
            &c.scratch,
            self.actuators,
            tau,
        )
    }
}
