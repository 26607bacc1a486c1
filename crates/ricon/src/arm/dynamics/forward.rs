//! Forward dynamics q̈ = M(q)⁻¹(τ − C(q, q̇)q̇ − g(q)), by the mass matrix of the composite rigid
//! body algorithm and a Cholesky solve. For six joints this is faster than the articulated body
//! algorithm (measured in the crate's benchmarks), and M is at hand for the actuator terms.

use nalgebra::Vector3;

use super::actuator;
use super::crba::crba;
use super::rnea::{backward_step, forward_pass};
use super::update_dynamics_frames;
use crate::arm::data::ArmData;
use crate::arm::model::ArmModel;
use crate::error::{check_len, check_vector, Error, Result};

/// Which drive terms forward dynamics includes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Drives {
    /// The rigid arm alone.
    Off,
    /// Motor inertia, viscous and Coulomb friction.
    On,
    /// Motor inertia and viscous friction; the caller accounts for Coulomb friction (the
    /// simulator holds it over each control step so the integrator sees no discontinuity).
    OnWithoutCoulomb,
}

/// Joint accelerations for torques `tau` at (q, q̇), into `qdd`. With `actuators`, the motor
/// inertia G²Jm is added to M and the friction torque of [`actuator::friction_torque`] is
/// subtracted from τ.
pub fn forward_dynamics(
    model: &ArmModel,
    data: &mut ArmData,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    actuators: bool,
    qdd: &mut [f64],
) -> Result<()> {
    let drives = if actuators { Drives::On } else { Drives::Off };
    forward_dynamics_with(model, data, q, qd, tau, drives, qdd)
}

/// [`forward_dynamics`] with the drive terms chosen by `drives`.
pub fn forward_dynamics_with(
    model: &ArmModel,
    data: &mut ArmData,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    drives: Drives,
    qdd: &mut [f64],
) -> Result<()> {
    let n = model.dof();
    check_vector("qd", qd, n)?;
    check_vector("tau", tau, n)?;
    check_len("qdd", qdd, n)?;
    check_vector("q", q, n)?;
    update_dynamics_frames(model, data, q);
    // The bias C q̇ + g from one Newton–Euler pass with q̈ = 0. Its backward pass shares the loop of
    // the mass matrix: the two are independent, so the processor overlaps them.
    let zeros = std::mem::take(&mut data.zeros);
    forward_pass(model, data, qd, &zeros);
    data.zeros = zeros;
    let mut m = std::mem::take(&mut data.mass);
    let mut total = (Vector3::zeros(), Vector3::zeros());
    crba(model, data, &mut m, |data, i| {
        qdd[i] = backward_step(model, data, i, &mut total)
    });
    if drives != Drives::Off {
        actuator::add_reflected_inertia(model, &mut m);
    }
    let factored = cholesky(&mut m);
    data.mass = m;
    factored?;
    for (a, t) in qdd.iter_mut().zip(tau) {
        *a = t - *a;
    }
    if drives != Drives::Off {
        for (i, link) in model.links().iter().enumerate() {
            qdd[i] -= match drives {
                Drives::OnWithoutCoulomb => actuator::viscous_torque(&link.actuator, qd[i]),
                _ => actuator::friction_torque(&link.actuator, qd[i]),
            };
        }
    }
    cholesky_solve(&data.mass, qdd);
    Ok(())
}

/// Cholesky factorisation M = L·Lᵀ in place of the symmetric n×n `m` (row-major), whose lower
/// triangle becomes L: no n×n matrix to move in and out of the workspace. The sums run in the
/// order of nalgebra's `Cholesky`, so the results are the same to the bit.
fn cholesky(m: &mut [f64]) -> Result<()> {
    let n = m.len().isqrt();
    for j in 0..n {
        for k in 0..=j {
            let mut x = m[j * n + k];
            for p in 0..k {
                x -= m[j * n + p] * m[k * n + p];
            }
            if k < j {
                m[j * n + k] = x / m[k * n + k];
            } else if x > 0.0 {
                m[j * n + j] = x.sqrt();
            } else {
                // Zero, negative or NaN.
                return Err(Error::Singular {
                    what: "mass matrix",
                    detail: "M(q) is not positive definite; check the link masses and inertias"
                        .into(),
                });
            }
        }
    }
    Ok(())
}

/// Solve L·Lᵀ·x = b in place, for the factor L of [`cholesky`].
fn cholesky_solve(l: &[f64], b: &mut [f64]) {
    let n = b.len();
    for i in 0..n {
        let mut x = b[i];
        for p in 0..i {
            x -= l[i * n + p] * b[p];
        }
        b[i] = x / l[i * n + i];
    }
    for i in (0..n).rev() {
        let dot: f64 = (i + 1..n).map(|p| l[p * n + i] * b[p]).sum();
        b[i] = (b[i] - dot) / l[i * n + i];
    }
}
