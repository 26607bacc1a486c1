//! Recursive Newton–Euler inverse dynamics, O(n) (Luh, Walker & Paul 1980), in the world frame.
//!
//! Forward pass: the spatial velocity and acceleration of each link about the world origin (ω and
//! the velocity v₀ of the link point there; α and a₀), starting from a base accelerating at −g so
//! gravity needs no separate term. Backward pass: the total force f and the total moment about the
//! world origin M of links i..n, accumulated from the tip; the joint torque is sᵢᵀ·(M, f) for the
//! joint's spatial axis sᵢ = (zᵢ, jᵢ × zᵢ) (revolute) or (0, zᵢ) (prismatic).

use nalgebra::Vector3;

use crate::arm::data::ArmData;
use crate::arm::dynamics::{split_axis, update_dynamics_frames, world_inertia};
use crate::arm::model::ArmModel;
use crate::error::{check_len, check_vector, Result};

/// Joint torques τ = M(q)q̈ + C(q, q̇)q̇ + g(q) of the rigid arm, into `tau`; with `actuators`, plus
/// the motor inertia and friction torques of [`super::actuator`].
pub fn inverse_dynamics(
    model: &ArmModel,
    data: &mut ArmData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    actuators: bool,
    tau: &mut [f64],
) -> Result<()> {
    let n = model.dof();
    check_vector("q", q, n)?;
    check_vector("qd", qd, n)?;
    check_vector("qdd", qdd, n)?;
    check_len("tau", tau, n)?;
    update_dynamics_frames(model, data, q);
    rnea(model, data, qd, qdd, tau);
    if actuators {
        super::actuator::add_actuator_torques(model, qd, qdd, tau);
    }
    Ok(())
}

/// Gravity torques g(q): the torques that hold the arm still against gravity, into `tau`.
pub fn gravity_torque(
    model: &ArmModel,
    data: &mut ArmData,
    q: &[f64],
    tau: &mut [f64],
) -> Result<()> {
    check_vector("q", q, model.dof())?;
    check_len("tau", tau, model.dof())?;
    update_dynamics_frames(model, data, q);
    let zeros = std::mem::take(&mut data.zeros);
    rnea(model, data, &zeros, &zeros, tau);
    data.zeros = zeros;
    Ok(())
}

/// The two passes on frames already computed for q.
pub(crate) fn rnea(model: &ArmModel, data: &mut ArmData, qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
    forward_pass(model, data, qd, Some(qdd));
    let mut total = (Vector3::zeros(), Vector3::zeros());
    for i in (0..model.dof()).rev() {
        tau[i] = backward_step(data, i, &mut total);
    }
}

/// The forward pass: each link's spatial velocity (ω, v₀) and acceleration (α, a₀) into `data`,
/// v₀ and a₀ those of the link point at the world origin. Each joint adds s·q̇ and s·q̈ + (v × s)·q̇
/// for its spatial axis s; no joint-kind cases, no lever arms to the frame origins. `qdd` None
/// stands for q̈ = 0 (the bias of forward dynamics), whose products it skips.
pub(crate) fn forward_pass(model: &ArmModel, data: &mut ArmData, qd: &[f64], qdd: Option<&[f64]>) {
    let (mut omega, mut v0) = (Vector3::zeros(), Vector3::zeros());
    let (mut alpha, mut a0) = (Vector3::zeros(), -model.gravity);
    for i in 0..model.dof() {
        let (s_omega, s_v) = split_axis(&data.axes[i]);
        omega += s_omega * qd[i];
        v0 += s_v * qd[i];
        alpha += omega.cross(&s_omega) * qd[i];
        a0 += (omega.cross(&s_v) + v0.cross(&s_omega)) * qd[i];
        if let Some(qdd) = qdd {
            alpha += s_omega * qdd[i];
            a0 += s_v * qdd[i];
        }
        data.omega[i] = omega;
        data.origin_velocity[i] = v0;
        data.alpha[i] = alpha;
        data.origin_acc[i] = a0;
    }
}

/// One step of the backward pass: add link `i` to the force and moment about the world origin of
/// links i+1..n in `total`; returns the torque of joint i, sᵀ·(moment, force).
#[inline(always)]
pub(crate) fn backward_step(
    data: &ArmData,
    i: usize,
    (force, moment): &mut (Vector3<f64>, Vector3<f64>),
) -> f64 {
    let (m, c, inertia) = world_inertia(data, i);
    let (omega, alpha) = (data.omega[i], data.alpha[i]);
    let v_c = data.origin_velocity[i] + omega.cross(&c);
    let f = (data.origin_acc[i] + alpha.cross(&c) + omega.cross(&v_c)) * m;
    *force += f;
    *moment += inertia * alpha + omega.cross(&(inertia * omega)) + c.cross(&f);
    let (s_omega, s_v) = split_axis(&data.axes[i]);
    s_omega.dot(moment) + s_v.dot(force)
}
