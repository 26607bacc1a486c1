//! Cartesian paths: the drive transform reaches its goal and moves on the straight line, paths are
//! continuous through their transitions, and Taylor's joint paths stay within δ of the line.

mod common;

use std::f64::consts::PI;

use nalgebra::{Matrix4, Vector3};
use rand::Rng;
use ricon::arm::ik::{pose_error, Config, Puma560Ik};
use ricon::arm::{forward_kinematics, models::puma560, ArmData};
use ricon::spatial::{homogeneous, pose_from_matrix, rpy, trans, Pose};
use ricon::trajectory::*;
use ricon::Error;

fn random_pose(rng: &mut impl Rng) -> Pose {
    let r = rpy(
        rng.gen_range(-PI..PI),
        rng.gen_range(-1.5..1.5),
        rng.gen_range(-PI..PI),
    );
    let p = Vector3::new(
        rng.gen_range(-1.0..1.0),
        rng.gen_range(-1.0..1.0),
        rng.gen_range(-1.0..1.0),
    );
    pose_from_matrix(&homogeneous(&r, &p))
}

#[test]
fn the_drive_reaches_its_goal_on_a_straight_line_at_uniform_rates() {
    let mut rng = common::rng(21);
    let flip = pose_from_matrix(&homogeneous(
        &rpy(PI, 0.0, 0.3),
        &Vector3::new(0.1, 0.0, 0.0),
    ));
    let cases: Vec<(Pose, Pose)> = (0..200)
        .map(|_| (random_pose(&mut rng), random_pose(&mut rng)))
        .chain([(Pose::identity(), flip), (flip, flip)])
        .collect();
    for (a, b) in cases {
        for mode in [Orientation::Drive, Orientation::AngleAxis] {
            let d = Drive::between(&a, &b, mode);
            let (dp, dr) = pose_error(&(a * d.at(1.0)), &b);
            assert!(dp < 1e-12 && dr < 1e-9, "{mode:?}: {dp} {dr}");
            let approach = |p: &Pose| p.rotation.matrix().column(2).into_owned();
            for r in [0.25, 0.5, 0.8] {
                let p = a * d.at(r);
                let want = a.translation.vector + r * (b.translation.vector - a.translation.vector);
                assert!((p.translation.vector - want).norm() < 1e-12);
                if mode == Orientation::Drive {
                    // The approach vector turns by r·θ, θ its total turn.
                    let total = approach(&a).angle(&approach(&b));
                    let now = approach(&a).angle(&approach(&p));
                    assert!((now - r * total).abs() < 1e-7, "{now} vs {}", r * total);
                } else {
                    let (_, total) = pose_error(&a, &b);
                    let (_, now) = pose_error(&a, &p);
                    assert!((now - r * total).abs() < 1e-7);
                }
            }
        }
    }
}

#[test]
fn paths_are_continuous_through_transitions_and_exact_outside_them() {
    let mut rng = common::rng(5);
    for _ in 0..20 {
        let poses: Vec<Matrix4<f64>> = (0..4)
            .map(|_| random_pose(&mut rng).to_homogeneous())
            .collect();
        let times = [0.0, 1.0, 2.5, 3.2];
        let tau = 0.3;
        let path =
            CartesianPath::new(&poses, &times, tau, Timing::Linear, Orientation::Drive).unwrap();
        let exact =
            CartesianPath::new(&poses, &times, 0.0, Timing::Linear, Orientation::Drive).unwrap();
        // Outside the transitions the blended path is the plain one.
        for t in [0.1, 0.5, 1.4, 2.0, 2.9, 3.2] {
            let (dp, dr) = pose_error(&path.pose(t), &exact.pose(t));
            assert!(dp < 1e-12 && dr < 1e-9, "t = {t}");
        }
        // Pose and velocity continuous at every edge of a transition window.
        let h = 1e-6;
        for via in [1.0, 2.5] {
            for edge in [via - tau, via + tau] {
                let (l, m, r) = (path.pose(edge - h), path.pose(edge), path.pose(edge + h));
                let vl = (m.translation.vector - l.translation.vector) / h;
                let vr = (r.translation.vector - m.translation.vector) / h;
                assert!((vl - vr).norm() < 1e-4 * (1.0 + vl.norm()), "{vl} {vr}");
                let (_, wl) = pose_error(&l, &m);
                let (_, wr) = pose_error(&m, &r);
                assert!((wl - wr).abs() / h < 1e-3 * (1.0 + wl / h), "{wl} {wr}");
            }
        }
        // Quintic timing: at rest at every via pose, which it passes exactly.
        let q = CartesianPath::new(&poses, &times, 0.0, Timing::Quintic, Orientation::AngleAxis)
            .unwrap();
        for (i, &t) in times.iter().enumerate() {
            let (dp, dr) = pose_error(&q.pose(t), &pose_from_matrix(&poses[i]));
            assert!(dp < 1e-12 && dr < 1e-9);
            let speed =
                (q.pose(t + 1e-4).translation.vector - q.pose(t).translation.vector).norm() / 1e-4;
            assert!(speed < 1e-6, "{speed}");
        }
    }
}

/// A PUMA straight line of `length` in a random direction from a random reachable pose.
/// The closed-form branch "lun" as the solver of the line.
fn puma_ik(ik: &Puma560Ik) -> ClosedForm<'_> {
    ClosedForm {
        ik,
        config: Config::parse("lun").unwrap(),
    }
}

fn puma_line(rng: &mut impl Rng, length: f64) -> (Matrix4<f64>, Matrix4<f64>) {
    let model = puma560();
    let mut data = ArmData::new(&model);
    let q = [0.3, -0.6, 0.5, 0.4, 0.8, -0.2].map(|v: f64| v + rng.gen_range(-0.3..0.3));
    let a = forward_kinematics(&model, &mut data, &q).unwrap();
    let dir = Vector3::new(
        rng.gen_range(-1.0..1.0),
        rng.gen_range(-1.0..1.0),
        rng.gen_range(-1.0..1.0),
    )
    .normalize();
    let turn = rpy(
        rng.gen_range(-0.5..0.5),
        rng.gen_range(-0.5..0.5),
        rng.gen_range(-0.5..0.5),
    );
    let b = trans(dir.x * length, dir.y * length, dir.z * length)
        * a
        * homogeneous(&turn, &Vector3::zeros());
    (a, b)
}

#[test]
fn taylor_paths_stay_within_delta_of_the_line() {
    let model = puma560();
    let ik = Puma560Ik::new(&model).unwrap();
    let mut data = ArmData::new(&model);
    let mut rng = common::rng(8);
    let mut cases = 0;
    while cases < 12 {
        let length = rng.gen_range(0.1..0.6);
        let (a, b) = puma_line(&mut rng, length);
        let delta = if cases % 2 == 0 { 1e-3 } else { 1e-4 };
        let options = TaylorOptions {
            delta,
            delta_rotation: None,
            orientation: Orientation::Drive,
            max_knots: 10_000,
        };
        let Ok(path) = taylor(&model, &mut data, &a, &b, &options, &mut puma_ik(&ik)) else {
            continue; // the random line left the workspace of the branch
        };
        cases += 1;
        let n = 6;
        let k = path.r.len();
        assert!(k >= 2 && path.q.len() == k * n);
        assert!(path.max_deviation <= delta);
        // Dense check against the straight segment, independent of the planner's sampling.
        let (p0, p1) = (
            a.fixed_view::<3, 1>(0, 3).into_owned(),
            b.fixed_view::<3, 1>(0, 3).into_owned(),
        );
        let mut worst: f64 = 0.0;
        for i in 0..k - 1 {
            for s in 0..=400 {
                let s = s as f64 / 400.0;
                let q: Vec<f64> = (0..n)
                    .map(|j| path.q[i * n + j] * (1.0 - s) + path.q[(i + 1) * n + j] * s)
                    .collect();
                let t = forward_kinematics(&model, &mut data, &q).unwrap();
                let p = t.fixed_view::<3, 1>(0, 3).into_owned();
                let d = p1 - p0;
                let u = ((p - p0).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
                worst = worst.max((p - p0 - u * d).norm());
            }
        }
        assert!(worst <= delta * (1.0 + 1e-6), "dense {worst} > δ = {delta}");
        assert!(
            (worst - path.max_deviation).abs() <= 0.02 * delta,
            "{worst} vs {}",
            path.max_deviation
        );
        // Knots lie on the line (they are exact inverse solutions).
        for i in 0..k {
            let t = forward_kinematics(&model, &mut data, &path.q[i * n..(i + 1) * n]).unwrap();
            let want = p0 + path.r[i] * (p1 - p0);
            assert!((t.fixed_view::<3, 1>(0, 3) - want).norm() < 1e-9);
        }
    }
}

#[test]
fn taylor_reports_where_the_line_leaves_the_workspace() {
    let model = puma560();
    let ik = Puma560Ik::new(&model).unwrap();
    let mut data = ArmData::new(&model);
    let a = forward_kinematics(&model, &mut data, &[0.0, -0.5, 0.3, 0.0, 0.5, 0.0]).unwrap();
    let b = trans(3.0, 0.0, 0.0) * a;
    let options = TaylorOptions {
        delta: 1e-3,
        delta_rotation: None,
        orientation: Orientation::Drive,
        max_knots: 10_000,
    };
    let err = taylor(&model, &mut data, &a, &b, &options, &mut puma_ik(&ik)).unwrap_err();
    assert!(
        matches!(err, Error::Unreachable { .. }) && err.to_string().contains("r ="),
        "{err}"
    );
    let bad = TaylorOptions {
        delta: 0.0,
        ..options
    };
    assert!(taylor(&model, &mut data, &a, &a, &bad, &mut puma_ik(&ik)).is_err());
}
