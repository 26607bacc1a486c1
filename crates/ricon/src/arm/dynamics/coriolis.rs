//! The Coriolis/centrifugal matrix C(q, q̇), computed directly from link Jacobians and their rates.
//!
//! With Jᵥ, J_ω the Jacobians of link l's centre of mass and its angular velocity ω, the kinetic
//! energy is Σ ½(m q̇ᵀJᵥᵀJᵥq̇ + q̇ᵀJ_ωᵀ I J_ω q̇), and
//!
//! ```text
//! C = Σₗ  m Jᵥᵀ J̇ᵥ + J_ωᵀ (I J̇_ω + [ω]ₓ I J_ω)
//! ```
//!
//! gives C q̇ the Coriolis and centrifugal torques and makes Ṁ − 2C skew-symmetric: with
//! İ = [ω]ₓI − I[ω]ₓ, what remains of Ṁ − 2C after the skew pairs XᵀY − YᵀX is
//! −J_ωᵀ([ω]ₓI + I[ω]ₓ)J_ω, itself skew. O(n³); no inverse-dynamics calls.

use nalgebra::Vector3;

use crate::arm::data::ArmData;
use crate::arm::dynamics::{split_axis, update_dynamics_frames, world_inertia};
use crate::arm::model::{ArmModel, JointKind};
use crate::error::{check_len, check_vector, Result};

/// C(q, q̇), n×n row-major into `c`.
pub fn coriolis_matrix(
    model: &ArmModel,
    data: &mut ArmData,
    q: &[f64],
    qd: &[f64],
    c: &mut [f64],
) -> Result<()> {
    let n = model.dof();
    check_vector("q", q, n)?;
    check_vector("qd", qd, n)?;
    check_len("C", c, n * n)?;
    update_dynamics_frames(model, data, q);
    c.fill(0.0);
    // Forward pass: link angular velocity ω and the velocity v₀ of the link point at the world
    // origin (so any point p of the link moves at v₀ + ω × p); per joint the axis rate ż and the
    // velocity of the joint origin, both carried by the previous link.
    let (mut omega, mut v0) = (Vector3::zeros(), Vector3::zeros());
    for (j, &rate) in qd.iter().enumerate() {
        let joint = &data.joints[j];
        let z: Vector3<f64> = joint.rotation.matrix().column(2).into();
        let p = joint.translation.vector;
        data.axis_rate[j] = omega.cross(&z);
        data.origin_rate[j] = v0 + omega.cross(&p);
        let (s_omega, s_v) = split_axis(&data.axes[j]);
        omega += s_omega * rate;
        v0 += s_v * rate;
        data.omega[j] = omega;
        data.origin_velocity[j] = v0;
    }
    for l in 0..n {
        let (m, com, inertia) = world_inertia(data, l);
        let omega = data.omega[l];
        let com_rate = data.origin_velocity[l] + omega.cross(&com);
        // Columns j ≤ l of Jᵥ, J_ω, J̇ᵥ, J̇_ω.
        for j in 0..=l {
            let joint = &data.joints[j];
            let z: Vector3<f64> = joint.rotation.matrix().column(2).into();
            let (z_rate, p_rate) = (data.axis_rate[j], data.origin_rate[j]);
            data.columns[j] = match model.compiled()[j].kind {
                JointKind::Revolute => {
                    let r = com - joint.translation.vector;
                    [
                        z.cross(&r),
                        z,
                        z_rate.cross(&r) + z.cross(&(com_rate - p_rate)),
                        z_rate,
                    ]
                }
                JointKind::Prismatic => [z, Vector3::zeros(), z_rate, Vector3::zeros()],
            };
        }
        for j in 0..=l {
            let [_, jw, jvd, jwd] = data.columns[j];
            let rotational = inertia * jwd + omega.cross(&(inertia * jw));
            for i in 0..=l {
                let [jv_i, jw_i, _, _] = data.columns[i];
                c[i * n + j] += m * jv_i.dot(&jvd) + jw_i.dot(&rotational);
            }
        }
    }
    Ok(())
}
