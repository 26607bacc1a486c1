//! The actuator model, opt-in everywhere (Corke & Armstrong-Hélouvry 1994 drive parameters).
//!
//! A joint driven through gear ratio G by a motor of rotor inertia Jm sees the reflected inertia
//! G²·Jm (added to the diagonal of M). Friction acts at the motor, at speed ω = G·q̇: viscous B·ω
//! and Coulomb Tc⁺ for ω > 0, Tc⁻ for ω < 0 (Tc⁻ ≤ 0 ≤ Tc⁺), none at rest. Referred to the joint it
//! is G·(B·ω + Tc(ω)): the torque the drive must add to move against friction, so it has the sign
//! of q̇·G² (that is, of q̇) and is added to the rigid-body torque in inverse dynamics.

use crate::arm::model::{Actuator, ArmModel};

/// G²·Jm, the motor inertia seen at the joint (kg·m² or kg).
pub fn reflected_inertia(a: &Actuator) -> f64 {
    a.gear_ratio * a.gear_ratio * a.motor_inertia
}

/// The joint torque that overcomes friction at joint rate `qd`: viscous plus Coulomb.
pub fn friction_torque(a: &Actuator, qd: f64) -> f64 {
    viscous_torque(a, qd) + coulomb_torque(a, qd)
}

/// The viscous part G·B·G·q̇.
pub fn viscous_torque(a: &Actuator, qd: f64) -> f64 {
    a.gear_ratio * a.viscous * a.gear_ratio * qd
}

/// The Coulomb part G·Tc(G·q̇): Tc⁺ for positive motor speed, Tc⁻ for negative, none at rest.
pub fn coulomb_torque(a: &Actuator, qd: f64) -> f64 {
    let omega = a.gear_ratio * qd;
    let tc = if omega > 0.0 {
        a.coulomb_positive
    } else if omega < 0.0 {
        a.coulomb_negative
    } else {
        0.0
    };
    a.gear_ratio * tc
}

/// Add G²·Jm of every joint to the diagonal of the n×n mass matrix `m` (row-major).
pub fn add_reflected_inertia(model: &ArmModel, m: &mut [f64]) {
    let n = model.dof();
    for (i, link) in model.links().iter().enumerate() {
        m[i * n + i] += reflected_inertia(&link.actuator);
    }
}

/// Add the actuator torques G²·Jm·q̈ + friction(q̇) to rigid-body torques `tau`.
pub fn add_actuator_torques(model: &ArmModel, qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
    for (i, link) in model.links().iter().enumerate() {
        tau[i] +=
            reflected_inertia(&link.actuator) * qdd[i] + friction_torque(&link.actuator, qd[i]);
    }
}
