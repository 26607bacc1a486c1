//! Taylor's bounded-deviation joint paths (Taylor, "Planning and execution of straight line
//! manipulator trajectories", IBM J. Res. Dev. 23(4), 1979; SCOPE 5.4).
//!
//! The tool is to move on the straight line L(r) = A·D(r) (Paul's drive, r ∈ [0, 1]) while the
//! joints interpolate linearly between knots. Starting from the inverse solutions at both ends,
//! each joint segment is tested at its midpoint: if FK of the joint midpoint is further than δ
//! from L at the midpoint parameter, the exact inverse solution there becomes a new knot and both
//! halves are tested again. Taylor's midpoint test alone can pass a segment whose deviation peaks
//! elsewhere, so an accepted segment is also sampled and its worst point refined by golden-section
//! search; the path returned provably stays within δ of the line at that resolution, and its true
//! maximum deviation is reported.

use nalgebra::Matrix4;

use super::cartesian::{Drive, Orientation};
use super::ctp::BranchIk;
use super::modes::unwrap_towards;
use super::piecewise::check_positive;
use crate::arm::ik::pose_error;
use crate::arm::kinematics::forward_kinematics_pose;
use crate::arm::{ArmData, ArmModel};
use crate::error::{Error, Result};
use crate::spatial::transform::ROTATION_TOLERANCE;
use crate::spatial::{check_transform, pose_from_matrix, Pose};

/// The knots of a bounded-deviation joint path and how far it strays from the line.
#[derive(Debug, Clone, PartialEq)]
pub struct TaylorPath {
    /// Knot joint values, k rows of n.
    pub q: Vec<f64>,
    /// Line parameter r ∈ [0, 1] of each knot.
    pub r: Vec<f64>,
    /// Largest distance of the tool point from the straight line (m).
    pub max_deviation: f64,
    /// Largest angle between the tool orientation and the line's at the same parameter (rad).
    pub max_rotation_deviation: f64,
}

/// Bounds of the deviation and the knot budget.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaylorOptions {
    /// Position bound δ (m).
    pub delta: f64,
    /// Optional orientation bound (rad).
    pub delta_rotation: Option<f64>,
    pub orientation: Orientation,
    /// Give up (with an error) beyond this many knots, as near a singularity.
    pub max_knots: usize,
}

/// Interior samples per segment for the deviation check (then refined around the worst).
const SAMPLES: usize = 8;

/// The joint path from pose `a` to pose `b` within the bounds of `options`; `ik` solves one
/// configuration branch, `near` being the joint values interpolated at that point (for
/// continuity, e.g. θ₄ at a wrist singularity).
pub fn taylor(
    model: &ArmModel,
    data: &mut ArmData,
    a: &Matrix4<f64>,
    b: &Matrix4<f64>,
    options: &TaylorOptions,
    ik: &mut dyn BranchIk,
) -> Result<TaylorPath> {
    check_transform("T0", a, ROTATION_TOLERANCE)?;
    check_transform("T1", b, ROTATION_TOLERANCE)?;
    check_positive("delta", options.delta)?;
    if options.max_knots < 2 {
        return Err(Error::InvalidArgument {
            arg: "max_knots",
            expected: "at least 2 (the two ends)".into(),
            got: options.max_knots.to_string(),
        });
    }
    if let Some(d) = options.delta_rotation {
        check_positive("delta_rotation", d)?;
    }
    let n = model.dof();
    let (pa, pb) = (pose_from_matrix(a), pose_from_matrix(b));
    let line = Line {
        a: pa,
        drive: Drive::between(&pa, &pb, options.orientation),
        end: pb,
    };
    let zero = vec![0.0; n];
    let solve = |ik: &mut dyn BranchIk, data: &mut ArmData, r: f64, near: &[f64]| {
        let target = line.at(r);
        ik.solve(model, data, &target, near)
            .map_err(|e| Error::Unreachable {
                reason: format!(
                    "the line leaves the reach of the branch at r = {r:.6} (tool at {:?}): {e}",
                    target.translation.vector.as_slice()
                ),
            })
    };
    let q0 = solve(ik, data, 0.0, &zero)?;
    let mut q1 = solve(ik, data, 1.0, &q0)?;
    unwrap_towards(model, &mut q1, &q0);
    let mut path = TaylorPath {
        q: q0.clone(),
        r: vec![0.0],
        max_deviation: 0.0,
        max_rotation_deviation: 0.0,
    };
    // Depth-first over segments, left half first, so knots come out in order.
    let mut stack = vec![(0.0, q0, 1.0, q1)];
    let mut mid = vec![0.0; n];
    while let Some((ra, qa, rb, qb)) = stack.pop() {
        let rm = 0.5 * (ra + rb);
        lerp(&qa, &qb, 0.5, &mut mid);
        let (dp, dr) = pose_error(&forward_kinematics_pose(model, data, &mid), &line.at(rm));
        let accepted = within(options, dp, dr) && {
            let (worst_p, worst_r) = line.segment_deviation(model, data, ra, &qa, rb, &qb);
            let ok = within(options, worst_p, worst_r);
            if ok {
                path.max_deviation = path.max_deviation.max(worst_p);
                path.max_rotation_deviation = path.max_rotation_deviation.max(worst_r);
            }
            ok
        };
        if accepted {
            path.q.extend_from_slice(&qb);
            path.r.push(rb);
            continue;
        }
        // Splitting adds a knot: every segment still to test ends in one.
        if path.r.len() + stack.len() + 2 > options.max_knots {
            return Err(Error::InvalidArgument {
                arg: "delta",
                expected: format!("a bound met with at most {} knots", options.max_knots),
                got: format!(
                    "{} m (more knots needed, e.g. near a singularity)",
                    options.delta
                ),
            });
        }
        let mut qm = solve(ik, data, rm, &mid)?;
        unwrap_towards(model, &mut qm, &mid);
        stack.push((rm, qm.clone(), rb, qb));
        stack.push((ra, qa, rm, qm));
    }
    Ok(path)
}

fn within(o: &TaylorOptions, dp: f64, dr: f64) -> bool {
    dp <= o.delta && o.delta_rotation.is_none_or(|d| dr <= d)
}

/// (1 − s)·a + s·b into `out`.
fn lerp(a: &[f64], b: &[f64], s: f64, out: &mut [f64]) {
    for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
        *o = x + s * (y - x);
    }
}

/// The straight line A·D(r).
struct Line {
    a: Pose,
    drive: Drive,
    end: Pose,
}

impl Line {
    fn at(&self, r: f64) -> Pose {
        if r == 1.0 {
            self.end
        } else {
            self.a * self.drive.at(r)
        }
    }

    /// Distance of `pose`'s point from the segment A–B, and its angle from the line's orientation
    /// at parameter `r`.
    fn deviation(&self, pose: &Pose, r: f64) -> (f64, f64) {
        let (p0, p1) = (self.a.translation.vector, self.end.translation.vector);
        let (d, x) = (p1 - p0, pose.translation.vector - p0);
        let len2 = d.norm_squared();
        let s = if len2 > 0.0 {
            (x.dot(&d) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (_, angle) = pose_error(pose, &self.at(r));
        ((x - s * d).norm(), angle)
    }

    /// The worst position and rotation deviation of the joint interpolation from `qa` (at ra) to
    /// `qb` (at rb): sampled, then the worst sample refined by golden-section search.
    fn segment_deviation(
        &self,
        model: &ArmModel,
        data: &mut ArmData,
        ra: f64,
        qa: &[f64],
        rb: f64,
        qb: &[f64],
    ) -> (f64, f64) {
        let mut q = vec![0.0; qa.len()];
        let mut eval = |s: f64, data: &mut ArmData| {
            lerp(qa, qb, s, &mut q);
            self.deviation(
                &forward_kinematics_pose(model, data, &q),
                ra + s * (rb - ra),
            )
        };
        let (mut worst, mut worst_rot, mut at) = (0.0_f64, 0.0_f64, 0.5);
        for i in 1..SAMPLES {
            let s = i as f64 / SAMPLES as f64;
            let (p, r) = eval(s, data);
            worst_rot = worst_rot.max(r);
            if p > worst {
                (worst, at) = (p, s);
            }
        }
        let h = 1.0 / SAMPLES as f64;
        let (mut lo, mut hi) = ((at - h).max(0.0), (at + h).min(1.0));
        const GOLD: f64 = 0.618_033_988_749_894_9;
        for _ in 0..24 {
            let (x1, x2) = (hi - GOLD * (hi - lo), lo + GOLD * (hi - lo));
            let ((p1, r1), (p2, r2)) = (eval(x1, data), eval(x2, data));
            worst = worst.max(p1).max(p2);
            worst_rot = worst_rot.max(r1).max(r2);
            if p1 > p2 {
                hi = x2;
            } else {
                lo = x1;
            }
        }
        (worst, worst_rot)
    }
}
