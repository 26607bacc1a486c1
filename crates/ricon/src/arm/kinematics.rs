//! Forward kinematics: T = base · A₁(q₁) ⋯ Aₙ(qₙ) · tool, and every intermediate frame
//! (Paul 1981, §2.6; SCOPE 2.5–2.6).

use nalgebra::{Matrix3, Matrix4, Rotation3, Translation3};

use super::data::ArmData;
use super::model::{ArmModel, CompiledLink, DhFactors, JointKind};
use crate::error::{check_vector, Result};
use crate::spatial::Pose;

/// J(q)·S for one link: a z rotation (or z translation) applied to the fixed part S, with the
/// sine and cosine of q + offset already taken. Only the first two rows of S mix under Rz, so
/// this costs 12 products instead of a full pose product.
#[inline(always)]
fn joint_motion(link: &CompiledLink, q: f64, (sn, cs): (f64, f64)) -> Pose {
    let s = &link.post;
    match link.kind {
        JointKind::Revolute => {
            let r = s.rotation.matrix();
            let t = &s.translation.vector;
            let rot = Matrix3::new(
                cs * r[(0, 0)] - sn * r[(1, 0)],
                cs * r[(0, 1)] - sn * r[(1, 1)],
                cs * r[(0, 2)] - sn * r[(1, 2)],
                sn * r[(0, 0)] + cs * r[(1, 0)],
                sn * r[(0, 1)] + cs * r[(1, 1)],
                sn * r[(0, 2)] + cs * r[(1, 2)],
                r[(2, 0)],
                r[(2, 1)],
                r[(2, 2)],
            );
            Pose::from_parts(
                Translation3::new(cs * t.x - sn * t.y, sn * t.x + cs * t.y, t.z),
                Rotation3::from_matrix_unchecked(rot),
            )
        }
        JointKind::Prismatic => {
            let mut p = *s;
            p.translation.vector.z += q + link.offset;
            p
        }
    }
}

/// T·Rz(θ)·Tz(d)·Tx(a)·Rx(α) written out on the columns (x, y, z, p) of T: 30 products instead of
/// the 52 of the general path.
#[inline(always)]
fn dh_step(t: &Pose, f: &DhFactors, (s, c): (f64, f64)) -> Pose {
    let r = t.rotation.matrix();
    let (x, y, z) = (r.column(0), r.column(1), r.column(2));
    let x1 = x * c + y * s;
    let y1 = y * c - x * s;
    let y2 = y1 * f.cos_alpha + z * f.sin_alpha;
    let z2 = z * f.cos_alpha - y1 * f.sin_alpha;
    let p = t.translation.vector + x1 * f.a + z * f.d;
    Pose::from_parts(
        Translation3::from(p),
        Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x1, y2, z2])),
    )
}

/// Fill `data` with every frame for joint values `q` (unchecked: `q` has `model.dof()` finite
/// entries).
pub(crate) fn update_frames(model: &ArmModel, data: &mut ArmData, q: &[f64]) {
    update_frames_from(model, data, q, 0);
}

/// Recompute the frames from link `start` on, keeping frames 0..=start from the last call (whose
/// joints before `start` must equal those of `q`).
pub(crate) fn update_frames_from(model: &ArmModel, data: &mut ArmData, q: &[f64], start: usize) {
    take_sincos(model, data, q, start);
    data.tool = chain::<true>(model, data, q, start) * model.tool_pose();
}

/// The joint and link frames of [`update_frames`] from the sines and cosines already in
/// `data.sincos` for `q`, without the tool pose, which the dynamics never read (it is left stale).
pub(crate) fn update_link_frames_on_sincos(model: &ArmModel, data: &mut ArmData, q: &[f64]) {
    chain::<true>(model, data, q, 0);
}

/// The sines and cosines of the joint angles q + offset from link `start` on into `data.sincos`,
/// taken apart from the chain of products so the processor overlaps them.
pub(crate) fn take_sincos(model: &ArmModel, data: &mut ArmData, q: &[f64], start: usize) {
    for ((sc, link), &qi) in data.sincos[start..]
        .iter_mut()
        .zip(&model.compiled()[start..])
        .zip(&q[start..])
    {
        *sc = (qi + link.offset).sin_cos();
    }
}

/// Taylor coefficients of sin(δ)/δ and cos δ in powers of δ².
const SIN_SERIES: [f64; 4] = [1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0];
const COS_SERIES: [f64; 5] = [1.0, -1.0 / 2.0, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40320.0];

/// Σ cₖ·xᵏ by Horner's rule.
fn series(x: f64, c: &[f64]) -> f64 {
    c.iter().rev().fold(0.0, |sum, ck| sum * x + ck)
}

/// The sines and cosines of [`take_sincos`] for `q` from `near`, those of a nearby `from`, by
/// angle addition over the step δ = q − from: within |δ| ≤ 1/32 the Taylor series of sin δ to δ⁷
/// and of cos δ to δ⁸ are exact to round-off, and cost a fraction of a sine and cosine. A joint
/// that moved further takes its own. For the stages of an integrator step, which stay close to
/// its start.
pub(crate) fn shift_sincos(
    model: &ArmModel,
    data: &mut ArmData,
    from: &[f64],
    near: &[(f64, f64)],
    q: &[f64],
) {
    for (((sc, link), (&qi, &fi)), &(s, c)) in data
        .sincos
        .iter_mut()
        .zip(model.compiled())
        .zip(q.iter().zip(from))
        .zip(near)
    {
        let d = qi - fi;
        *sc = if d.abs() <= 1.0 / 32.0 {
            let d2 = d * d;
            let (sin_d, cos_d) = (d * series(d2, &SIN_SERIES), series(d2, &COS_SERIES));
            (s * cos_d + c * sin_d, c * cos_d - s * sin_d)
        } else {
            (qi + link.offset).sin_cos()
        };
    }
}

/// The product base·A₁⋯Aₙ from link `start` on (from the base when `start` is 0) on the sines and
/// cosines in `data.sincos`, storing every joint and link frame in `data` when `STORE`; returns
/// frame n. Inlined into each caller: called from two, it was not, and the dynamics' frames took
/// 5 % longer.
#[inline(always)]
fn chain<const STORE: bool>(model: &ArmModel, data: &mut ArmData, q: &[f64], start: usize) -> Pose {
    let links = model.compiled();
    let mut t = if start == 0 {
        *model.base_pose()
    } else {
        data.frames[start]
    };
    if STORE && start == 0 {
        data.frames[0] = t;
    }
    for (i, link) in links.iter().enumerate().skip(start) {
        let joint = match &link.pre {
            Some(pre) => t * pre,
            None => t,
        };
        t = match (&link.dh, link.kind) {
            (Some(f), JointKind::Revolute) => dh_step(&joint, f, data.sincos[i]),
            _ => joint * joint_motion(link, q[i], data.sincos[i]),
        };
        if STORE {
            data.joints[i] = joint;
            data.frames[i + 1] = t;
        }
    }
    t
}

/// World pose of the tool for a `q` of the right length (unchecked), as a [`Pose`].
pub(crate) fn forward_kinematics_pose(model: &ArmModel, data: &mut ArmData, q: &[f64]) -> Pose {
    take_sincos(model, data, q, 0);
    chain::<false>(model, data, q, 0) * model.tool_pose()
}

/// World pose of the tool, base·⁰Tₙ·tool, as a homogeneous transform. `q` has one value per joint.
pub fn forward_kinematics(model: &ArmModel, data: &mut ArmData, q: &[f64]) -> Result<Matrix4<f64>> {
    check_vector("q", q, model.dof())?;
    Ok(forward_kinematics_pose(model, data, q).to_homogeneous())
}

/// World poses of frames 0..=n followed by the tool frame (n + 2 transforms).
pub fn link_frames(
    model: &ArmModel,
    data: &mut ArmData,
    q: &[f64],
    out: &mut [Matrix4<f64>],
) -> Result<()> {
    check_vector("q", q, model.dof())?;
    let expected = model.dof() + 2;
    if out.len() != expected {
        return Err(crate::Error::Shape {
            arg: "out",
            expected: format!("({expected}, 4, 4)"),
            got: format!("({}, 4, 4)", out.len()),
        });
    }
    update_frames(model, data, q);
    for (o, f) in out
        .iter_mut()
        .zip(data.frames.iter().chain(std::iter::once(&data.tool)))
    {
        *o = f.to_homogeneous();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arm::models::puma560;

    #[test]
    fn shifted_sines_and_cosines_match_those_taken() {
        let puma = puma560();
        let mut data = ArmData::new(&puma);
        let from = [0.3, -1.2, 2.9, -0.05, 1.7, -3.1];
        take_sincos(&puma, &mut data, &from, 0);
        let near = data.sincos.clone();
        // Steps within the series' range, at its edge, and beyond it.
        for step in [1e-6, 1e-3, 1.0 / 32.0, 0.04, 0.5] {
            let q: Vec<f64> = from
                .iter()
                .enumerate()
                .map(|(i, f)| f + step * [1.0, -1.0][i % 2])
                .collect();
            shift_sincos(&puma, &mut data, &from, &near, &q);
            let shifted = data.sincos.clone();
            take_sincos(&puma, &mut data, &q, 0);
            for (a, b) in shifted.iter().zip(&data.sincos) {
                assert!(
                    (a.0 - b.0).abs() < 1e-15 && (a.1 - b.1).abs() < 1e-15,
                    "step {step}: {a:?} vs {b:?}"
                );
            }
        }
    }
}
