//! Computed-torque control (Paul 1972; Luh, Walker & Paul 1980): τ = M̂(q)(q̈_d + Kd·ė + Kp·e) +
//! Ĉ(q, q̇)q̇ + ĝ(q), evaluated as one Newton–Euler call of the controller's model. With an exact
//! model the error obeys ë + Kd·ė + Kp·e = 0; give a model with parameter errors to study
//! robustness.

use super::{ArmController, Pd, Setpoint};
use crate::arm::dynamics::inverse_dynamics;
use crate::arm::{ArmData, ArmModel};
use crate::error::Result;

pub struct ComputedTorque {
    gains: Pd,
    model: ArmModel,
    data: ArmData,
    /// The commanded acceleration q̈_d + Kd·ė + Kp·e.
    command: Vec<f64>,
    actuators: bool,
}

impl ComputedTorque {
    /// `model` is the controller's model; `actuators` includes its drive model in the torques.
    pub fn new(model: ArmModel, kp: &[f64], kd: &[f64], actuators: bool) -> Result<Self> {
        crate::error::check_len("kp", kp, model.dof())?;
        let gains = Pd::new(kp, kd)?;
        let data = ArmData::new(&model);
        let command = vec![0.0; model.dof()];
        Ok(ComputedTorque {
            gains,
            model,
            data,
            command,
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
        self.gains.feedback(q, qd, r, &mut self.command);
        for (c, a) in self.command.iter_mut().zip(r.qdd) {
            *c += a;
        }
        inverse_dynamics(
            &self.model,
            &mut self.data,
            q,
            qd,
            &self.command,
            self.actuators,
            tau,
        )
    }
}
