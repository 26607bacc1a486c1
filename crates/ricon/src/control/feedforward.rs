//! Feed-forward plus feedback: τ = τ̂(q_d, q̇_d, q̈_d) + Kp·e + Kd·ė, the model torque of the
//! desired motion (from the controller's model) plus independent-joint PD.

use super::{ArmController, Pd, Setpoint};
use crate::arm::dynamics::inverse_dynamics;
use crate::arm::{ArmData, ArmModel};
use crate::error::Result;

pub struct FeedForward {
    gains: Pd,
    model: ArmModel,
    data: ArmData,
    feedforward: Vec<f64>,
    actuators: bool,
}

impl FeedForward {
    pub fn new(model: ArmModel, kp: &[f64], kd: &[f64], actuators: bool) -> Result<Self> {
        crate::error::check_len("kp", kp, model.dof())?;
        let gains = Pd::new(kp, kd)?;
        let data = ArmData::new(&model);
        let feedforward = vec![0.0; model.dof()];
        Ok(FeedForward {
            gains,
            model,
            data,
            feedforward,
            actuators,
        })
    }
}

impl ArmController for FeedForward {
    fn step(
        &mut self,
        _t: f64,
        _dt: f64,
        q: &[f64],
        qd: &[f64],
        r: &Setpoint<'_>,
        tau: &mut [f64],
    ) -> Result<()> {
        inverse_dynamics(
            &self.model,
            &mut self.data,
            r.q,
            r.qd,
            r.qdd,
            self.actuators,
            &mut self.feedforward,
        )?;
        self.gains.feedback(q, qd, r, tau);
        for (t, f) in tau.iter_mut().zip(&self.feedforward) {
            *t += f;
        }
        Ok(())
    }
}
