//! Lagrange–Euler dynamics in the textbook O(n⁴) form (Uicker 1965; Fu, Gonzalez & Lee 1987, §3.2),
//! kept as the readable reference that the recursive algorithms are checked against. It allocates
//! and is slow by design; use [`super::inverse_dynamics`] in real work.
//!
//! With ⁰Tⱼ the world pose of link j, Uⱼᵢ = ∂⁰Tⱼ/∂qᵢ and Uⱼᵢₖ = ∂²⁰Tⱼ/∂qᵢ∂qₖ (each a product of
//! the link matrices with the derivative operator Q inserted after joint i, and after joint k),
//! and the pseudo-inertia Jⱼ = ∫ r̄r̄ᵀ dm of link j in its own frame:
//!
//! ```text
//! τᵢ = Σₖ Dᵢₖ q̈ₖ + Σₖ Σₘ hᵢₖₘ q̇ₖ q̇ₘ + cᵢ
//! Dᵢₖ  = Σ_{j ≥ max(i,k)}   Tr(Uⱼₖ Jⱼ Uⱼᵢᵀ)
//! hᵢₖₘ = Σ_{j ≥ max(i,k,m)} Tr(Uⱼₖₘ Jⱼ Uⱼᵢᵀ)
//! cᵢ   = Σ_{j ≥ i}          −mⱼ ḡᵀ Uⱼᵢ r̄ⱼ
//! ```
//!
//! with ḡ = (g, 0) and r̄ⱼ = (cⱼ, 1) the centre of mass of link j in its frame.

use nalgebra::{Matrix3, Matrix4, Vector4};

use crate::arm::model::{ArmModel, CompiledLink, JointKind};
use crate::error::{check_vector, Result};
use crate::spatial::Pose;

/// Derivative operator of the joint motion: dJ/dq = Q·J.
fn derivative_operator(kind: JointKind) -> Matrix4<f64> {
    let mut q = Matrix4::zeros();
    match kind {
        JointKind::Revolute => {
            q[(0, 1)] = -1.0;
            q[(1, 0)] = 1.0;
        }
        JointKind::Prismatic => q[(2, 3)] = 1.0,
    }
    q
}

fn motion(link: &CompiledLink, q: f64) -> Matrix4<f64> {
    let v = q + link.offset;
    match link.kind {
        JointKind::Revolute => Pose::rotation(nalgebra::Vector3::z() * v).to_homogeneous(),
        JointKind::Prismatic => Pose::translation(0.0, 0.0, v).to_homogeneous(),
    }
}

/// ⁰Tⱼ with Q inserted after the joint motion of each joint listed in `marks` (with repeats).
fn marked_pose(model: &ArmModel, q: &[f64], j: usize, marks: &[usize]) -> Matrix4<f64> {
    let mut t = model.base();
    for (l, link) in model.compiled().iter().enumerate().take(j + 1) {
        if let Some(pre) = &link.pre {
            t *= pre.to_homogeneous();
        }
        for _ in marks.iter().filter(|&&m| m == l) {
            t *= derivative_operator(link.kind);
        }
        t *= motion(link, q[l]) * link.post.to_homogeneous();
    }
    t
}

/// Pseudo-inertia ∫ r̄r̄ᵀ dm of a link about its frame origin: [[Σ, m c], [m cᵀ, m]] with the second
/// moment Σ = ½tr(I_c)·1 − I_c + m c cᵀ.
fn pseudo_inertia(model: &ArmModel, j: usize) -> Matrix4<f64> {
    let inertial = &model.links()[j].inertial;
    let (m, c, ic) = (inertial.mass, inertial.com, inertial.inertia);
    let second: Matrix3<f64> =
        Matrix3::identity() * (0.5 * ic.trace()) - ic + c * c.transpose() * m;
    let mut p = Matrix4::zeros();
    p.fixed_view_mut::<3, 3>(0, 0).copy_from(&second);
    p.fixed_view_mut::<3, 1>(0, 3).copy_from(&(c * m));
    p.fixed_view_mut::<1, 3>(3, 0)
        .copy_from(&(c * m).transpose());
    p[(3, 3)] = m;
    p
}

/// Joint torques by the Lagrange–Euler equations (rigid body, no actuator terms).
pub fn lagrange_euler(model: &ArmModel, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<Vec<f64>> {
    let n = model.dof();
    check_vector("q", q, n)?;
    check_vector("qd", qd, n)?;
    check_vector("qdd", qdd, n)?;
    let pseudo: Vec<Matrix4<f64>> = (0..n).map(|j| pseudo_inertia(model, j)).collect();
    // u[j][i] = Uⱼᵢ for i ≤ j.
    let u: Vec<Vec<Matrix4<f64>>> = (0..n)
        .map(|j| (0..=j).map(|i| marked_pose(model, q, j, &[i])).collect())
        .collect();
    let g = Vector4::new(model.gravity.x, model.gravity.y, model.gravity.z, 0.0);
    let mut tau = vec![0.0; n];
    for (i, tau_i) in tau.iter_mut().enumerate() {
        for j in i..n {
            let w = u[j][i].transpose();
            for k in 0..=j {
                *tau_i += (u[j][k] * pseudo[j] * w).trace() * qdd[k];
                for m in 0..=j {
                    let ujkm = marked_pose(model, q, j, &[k, m]);
                    *tau_i += (ujkm * pseudo[j] * w).trace() * qd[k] * qd[m];
                }
            }
            let com = model.links()[j].inertial.com;
            let r = Vector4::new(com.x, com.y, com.z, 1.0);
            *tau_i -= model.links()[j].inertial.mass * (g.transpose() * u[j][i] * r)[0];
        }
    }
    Ok(tau)
}
