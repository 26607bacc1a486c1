//! Joint-space mass matrix by the composite rigid body algorithm (Walker & Orin 1982), with
//! spatial quantities taken about the world origin.
//!
//! Each body's spatial inertia about the origin, for spatial velocity [ω; v₀] (v₀ the velocity of
//! the body point at the origin), is [[I_c − m[c]ₓ², m[c]ₓ], [−m[c]ₓ, m·1]]. Summed from the tip it
//! gives the composite inertia Iᶜᵢ of links i..n, and Mᵢⱼ = sⱼᵀ·Iᶜᵢ·sᵢ for j ≤ i, with the joint
//! axes sᵢ = [zᵢ; jᵢ × zᵢ] (revolute) or [0; zᵢ] (prismatic).

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::arm::data::ArmData;
use crate::arm::dynamics::{update_dynamics_frames, world_inertia};
use crate::arm::model::{ArmModel, JointKind};
use crate::error::{check_len, check_vector, Result};

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    v.cross_matrix()
}

/// Spatial inertia about the world origin of a body of mass `m`, centre `c` and inertia `ic`
/// about it (world axes).
pub(crate) fn spatial_inertia(m: f64, c: &Vector3<f64>, ic: &Matrix3<f64>) -> Matrix6<f64> {
    let cx = skew(c);
    let mut s = Matrix6::zeros();
    s.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(ic - cx * cx * m));
    s.fixed_view_mut::<3, 3>(0, 3).copy_from(&(cx * m));
    s.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-cx * m));
    s.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(Matrix3::identity() * m));
    s
}

/// The spatial axis of joint `i` about the world origin, from the current frames.
pub(crate) fn joint_axis(model: &ArmModel, data: &ArmData, i: usize) -> Vector6<f64> {
    let joint = &data.joints[i];
    let z: Vector3<f64> = joint.rotation.matrix().column(2).into();
    match model.compiled()[i].kind {
        JointKind::Revolute => {
            let v = joint.translation.vector.cross(&z);
            Vector6::new(z.x, z.y, z.z, v.x, v.y, v.z)
        }
        JointKind::Prismatic => Vector6::new(0.0, 0.0, 0.0, z.x, z.y, z.z),
    }
}

/// The symmetric positive-definite mass matrix M(q), n×n row-major into `m`.
pub fn mass_matrix(model: &ArmModel, data: &mut ArmData, q: &[f64], m: &mut [f64]) -> Result<()> {
    let n = model.dof();
    check_vector("q", q, n)?;
    check_len("M", m, n * n)?;
    update_dynamics_frames(model, data, q);
    for i in 0..n {
        data.axes[i] = joint_axis(model, data, i);
    }
    let mut composite = Matrix6::zeros();
    for i in (0..n).rev() {
        let (mass, c, ic) = world_inertia(data, i);
        composite += spatial_inertia(mass, &c, &ic);
        let f = composite * data.axes[i];
        for j in 0..=i {
            let mij = data.axes[j].dot(&f);
            m[i * n + j] = mij;
            m[j * n + i] = mij;
        }
    }
    Ok(())
}
