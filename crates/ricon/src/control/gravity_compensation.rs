//! PD control with gravity compensation (Takegaki & Arimoto 1981): τ = Kp·e + Kd·ė + ĝ(q), which
//! brings the arm to any set-point for positive gains (Lyapunov, with the model's gravity exact).

use super::{ArmController, Pd, Setpoint};
use crate::arm::dynamics::gravity_torque;
use crate::arm::{ArmData, ArmModel};
use crate::error::Result;

pub struct PdGravity {
    pd: Pd,
    model: ArmModel,
    data: ArmData,
    gravity: Vec<f64>,
}

impl PdGravity {
    /// Gains per joint; `model` is the controller's model of the arm (it may differ from the plant).
    pub fn new(model: ArmModel, kp: &[f64], kd: &[f64]) -> Result<Self> {
        crate::error::check_len("kp", kp, model.dof())?;
        let pd = Pd::new(kp, kd)?;
        let data = ArmData::new(&model);
        let gravity = vec![0.0; model.dof()];
        Ok(PdGravity {
            pd,
            model,
            data,
            gravity,
        })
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
        gravity_torque(&self.model, &mut self.data, q, &mut self.gravity)?;
        self.pd.feedback(q, qd, r, tau);
        for (t, g) in tau.iter_mut().zip(&self.gravity) {
            *t += g;
        }
        Ok(())
    }
}
