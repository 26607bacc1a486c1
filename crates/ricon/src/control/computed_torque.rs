//! Computed-torque control (Paul 1972; Luh, Walker & Paul 1980): τ = M̂(q)(q̈_d + Kd·ė + Kp·e) +
//! Ĉ(q, q̇)q̇ + ĝ(q), evaluated as one Newton–Euler call of the controller's model, or from the plant's M and bias
//! when the simulator offers them for the same model. With an exact
//! model the error obeys ë + Kd·ė + Kp·e = 0; give a model with parameter errors to study
//! robustness.

use super::{ArmController, ModelBased, PlantTerms, Setpoint};
use crate::arm::dynamics::actuator::add_actuator_torques;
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

    /// The commanded acceleration q̈_d + Kd·ė + Kp·e into the scratch.
    fn commanded(&mut self, q: &[f64], qd: &[f64], r: &Setpoint<'_>) {
        let c = &mut self.base;
        c.gains.feedback(q, qd, r, &mut c.scratch);
        for (a, desired) in c.scratch.iter_mut().zip(r.qdd) {
            *a += desired;
        }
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
        self.commanded(q, qd, r);
        let c = &mut self.base;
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

    fn model(&self) -> Option<&ArmModel> {
        Some(&self.base.model)
    }

    /// τ = M·q̈_c + bias (+ the drive torques), the Newton–Euler torques of `step` from the terms.
    fn step_with_plant(
        &mut self,
        _t: f64,
        _dt: f64,
        q: &[f64],
        qd: &[f64],
        r: &Setpoint<'_>,
        plant: &PlantTerms<'_>,
        tau: &mut [f64],
    ) -> Result<()> {
        self.commanded(q, qd, r);
        let c = &self.base;
        let n = tau.len();
        for (i, t) in tau.iter_mut().enumerate() {
            let row = &plant.mass[i * n..(i + 1) * n];
            *t = plant.bias[i] + row.iter().zip(&c.scratch).map(|(m, a)| m * a).sum::<f64>();
        }
        if self.actuators {
            add_actuator_torques(&c.model, qd, &c.scratch, tau);
        }
        Ok(())
    }
}
