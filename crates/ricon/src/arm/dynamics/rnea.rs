//! Recursive Newton–Euler inverse dynamics, O(n) (Luh, Walker & Paul 1980), in the world frame.
//!
//! Forward pass: angular velocity ωᵢ and acceleration αᵢ of each link and the linear acceleration
//! of its frame origin, starting from a base accelerating at −g so gravity needs no separate term.
//! Backward pass: the total force f and the total moment about the world origin M of links i..n,
//! accumulated from the tip; the joint torque is τᵢ = zᵢ·(M − jᵢ × f) (revolute) or zᵢ·f
//! (prismatic).

use nalgebra::Vector3;

use crate::arm::data::ArmData;
use crate::arm::dynamics::{update_dynamics_frames, world_inertia};
use crate::arm::model::{ArmModel, JointKind};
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
    forward_pass(model, data, qd, qdd);
    let mut total = (Vector3::zeros(), Vector3::zeros());
    for i in (0..model.dof()).rev() {
        tau[i] = backward_step(model, data, i, &mut total);
    }
}

/// The forward pass: each link's ω, α and the acceleration of its frame origin into `data`.
pub(crate) fn forward_pass(model: &ArmModel, data: &mut ArmData, qd: &[f64], qdd: &[f64]) {
    let links = model.compiled();
    let mut omega = Vector3::zeros();
    let mut alpha = Vector3::zeros();
    let mut acc = -model.gravity;
    let mut origin = model.base_pose().translation.vector;
    for (i, link) in links.iter().enumerate() {
        let joint = data.joints[i];
        let z: Vector3<f64> = joint.rotation.matrix().column(2).into();
        let o = data.frames[i + 1].translation.vector;
        let carried =
            |p: Vector3<f64>, omega: &Vector3<f64>, alpha: &Vector3<f64>, acc: &Vector3<f64>| {
                let r = p - origin;
                acc + alpha.cross(&r) + omega.cross(&omega.cross(&r))
            };
        match link.kind {
            JointKind::Revolute => {
                let j = joint.translation.vector;
                let a_j = carried(j, &omega, &alpha, &acc);
                let omega_next = omega + z * qd[i];
                alpha += z * qdd[i] + omega.cross(&z) * qd[i];
                omega = omega_next;
                let r = o - j;
                acc = a_j + alpha.cross(&r) + omega.cross(&omega.cross(&r));
            }
            JointKind::Prismatic => {
                acc = carried(o, &omega, &alpha, &acc) + z * qdd[i] + 2.0 * omega.cross(&z) * qd[i];
            }
        }
        origin = o;
        data.omega[i] = omega;
        data.alpha[i] = alpha;
        data.acc[i] = acc;
    }
}

/// One step of the backward pass: add link `i` to the force and moment about the world origin of
/// links i+1..n in `total`; returns the torque of joint i.
#[inline(always)]
pub(crate) fn backward_step(
    model: &ArmModel,
    data: &ArmData,
    i: usize,
    (force, moment): &mut (Vector3<f64>, Vector3<f64>),
) -> f64 {
    let (m, c, inertia) = world_inertia(data, i);
    let (omega, alpha) = (data.omega[i], data.alpha[i]);
    let r = c - data.frames[i + 1].translation.vector;
    let a_c = data.acc[i] + alpha.cross(&r) + omega.cross(&omega.cross(&r));
    let f = a_c * m;
    *force += f;
    *moment += inertia * alpha + omega.cross(&(inertia * omega)) + c.cross(&f);
    let joint = &data.joints[i];
    let z: Vector3<f64> = joint.rotation.matrix().column(2).into();
    match model.compiled()[i].kind {
        JointKind::Revolute => z.dot(&(*moment - joint.translation.vector.cross(force))),
        JointKind::Prismatic => z.dot(force),
    }
}
