//! Feed-forward plus feedback: τ = τ̂(q_d, q̇_d, q̈_d) + Kp·e + Kd·ė, the model torque of the
//! desired motion (from the controller's model) plus independent-joint PD.

use super::{ArmController, ModelBased, Setpoint};
use crate::arm::dynamics::inverse_dynamics;
use crate::arm::ArmModel;
use crate::error::Result;

pub struct FeedForward {
    /// Its scratch holds the feed-forward torque.
    base: ModelBased,
    actuators: bool,
}

impl FeedForward {
    pub fn new(model: ArmModel, kp: &[f64], kd: &[f64], actuators: bool) -> Result<Self> {
        Ok(FeedForward {
            base: ModelBased::new(model, kp, kd)?,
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
        let c = &mut self.base;
        inverse_dynamics(
            &c.model,
            &mut c.data,
            r.q,
            r.qd,
            r.qdd,
            self.actuators,
            &mut c.scratch,
        )?;
        c.gains.feedback(q, qd, r, tau);
        for (t, f) in tau.iter_mut().zip(&c.scratch) {
            *t += f;
        }
        Ok(())
    }
}
