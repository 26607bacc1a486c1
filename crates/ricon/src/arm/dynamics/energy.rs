//! Kinetic and potential energy of the rigid arm, from link velocities (not from M(q)).

use nalgebra::Vector3;

use crate::arm::data::ArmData;
use crate::arm::dynamics::{split_axis, update_dynamics_frames, world_inertia};
use crate::arm::model::ArmModel;
use crate::error::{check_vector, Result};

/// T = Σ ½(mᵢ|v_cᵢ|² + ωᵢᵀIᵢωᵢ), with each link's angular velocity and the velocity of its centre
/// of mass propagated along the chain.
pub fn kinetic_energy(model: &ArmModel, data: &mut ArmData, q: &[f64], qd: &[f64]) -> Result<f64> {
    check_vector("q", q, model.dof())?;
    check_vector("qd", qd, model.dof())?;
    update_dynamics_frames(model, data, q);
    Ok(kinetic(data, qd))
}

/// Kinetic and potential energy (T, V) from one pass of forward kinematics.
pub fn energy(model: &ArmModel, data: &mut ArmData, q: &[f64], qd: &[f64]) -> Result<(f64, f64)> {
    check_vector("q", q, model.dof())?;
    check_vector("qd", qd, model.dof())?;
    update_dynamics_frames(model, data, q);
    Ok((kinetic(data, qd), potential(model, data)))
}

/// T + V on the frames of the last [`update_dynamics_frames`] (for the simulator, which has
/// just computed them for the plant).
pub(crate) fn energy_on_frames(model: &ArmModel, data: &ArmData, qd: &[f64]) -> f64 {
    kinetic(data, qd) + potential(model, data)
}

/// T on the current frames.
fn kinetic(data: &ArmData, qd: &[f64]) -> f64 {
    let mut omega = Vector3::zeros();
    // Velocity of the body point at the world origin: the spatial-velocity form adds s·q̇ per
    // joint for its spatial axis s.
    let mut v0 = Vector3::zeros();
    let mut energy = 0.0;
    for (i, &rate) in qd.iter().enumerate() {
        let (s_omega, s_v) = split_axis(&data.axes[i]);
        omega += s_omega * rate;
        v0 += s_v * rate;
        let (m, c, inertia) = world_inertia(data, i);
        let vc = v0 + omega.cross(&c);
        energy += 0.5 * (m * vc.norm_squared() + omega.dot(&(inertia * omega)));
    }
    energy
}

/// V = −Σ mᵢ g·cᵢ, zero with every centre of mass at the world origin.
pub fn potential_energy(model: &ArmModel, data: &mut ArmData, q: &[f64]) -> Result<f64> {
    check_vector("q", q, model.dof())?;
    update_dynamics_frames(model, data, q);
    Ok(potential(model, data))
}

/// V on the current frames.
fn potential(model: &ArmModel, data: &ArmData) -> f64 {
    (0..model.dof())
        .map(|i| {
            let (m, c, _) = world_inertia(data, i);
            -m * model.gravity.dot(&c)
        })
        .sum()
}
