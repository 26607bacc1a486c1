//! PD control with gravity compensation (Takegaki & Arimoto 1981): τ = Kp·e + Kd·ė + ĝ(q), which
//! brings the arm to any set-point for positive gains (Lyapunov, with the model's gravity exact).

use super::{ArmController, ModelBased, Setpoint};
use crate::arm::dynamics::gravity_torque;
use crate::arm::ArmModel;
use crate::error::Result;

pub struct PdGravity(ModelBased);

impl PdGravity {
    /// Gains per joint; `model` is the controller's model of the arm (it may differ from the plant).
    pub fn new(model: ArmModel, kp: &[f64], kd: &[f64]) -> Result<Self> {
        Ok(PdGravity(ModelBased::new(model, kp, kd)?))
    }
}

impl ArmController for PdGravity {
    fn step(
        &mut self,
        _t: f64,
        _dt: f64,
        q: &[f64],
        qd: &[f64],
        r: &Setpoint<'_>,
        tau: &mut [f64],
    ) -> Result<()> {
        let c = &mut self.0;
        gravity_torque(&c.model, &mut c.data, q, &mut c.scratch)?;
        c.gains.feedback(q, qd, r, tau);
        for (t, g) in tau.iter_mut().zip(&c.scratch) {
            *t += g;
        }
        Ok(())
    }
}
