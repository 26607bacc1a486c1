//! Numeric IK: agrees with the closed-form PUMA branch nearest to its seed, meets 1e-10 from
//! random starts with restarts, reports failure on unreachable poses, honours the task mask and
//! works on a redundant arm; a posture objective reaches the optimum of the self-motion found by
//! brute force on a planar 3R arm, is stationary in the null space of a 7-joint arm, and keeps
//! away from the limits; bad input is refused.

mod common;

use std::f64::consts::PI;

use nalgebra::Matrix4;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use ricon::arm::ik::numeric::solve;
use ricon::arm::ik::{IkOptions, NumericIkStatus, NumericOptions, Posture, Puma560Ik};
use ricon::arm::models::puma560;
use ricon::arm::{forward_kinematics, jacobian, ArmData, ArmModel, Frame, JointKind, Link};
use ricon::Error;

fn wrapped(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

fn within_limits(model: &ArmModel, rng: &mut ChaCha8Rng) -> Vec<f64> {
    model
        .links()
        .iter()
        .map(|l| rng.gen_range(l.limits.0.max(-PI) * 0.9..l.limits.1.min(PI) * 0.9))
        .collect()
}

#[test]
fn numeric_ik_agrees_with_the_closed_form_branch_nearest_its_seed() {
    let puma = puma560();
    let mut data = ArmData::new(&puma);
    let closed = Puma560Ik::new(&puma).unwrap();
    let mut rng = common::rng(21);
    let options = NumericOptions {
        respect_limits: false,
        ..NumericOptions::default()
    };
    for _ in 0..200 {
        let truth = within_limits(&puma, &mut rng);
        let t: Matrix4<f64> = forward_kinematics(&puma, &mut data, &truth).unwrap();
        let seed: Vec<f64> = truth.iter().map(|q| q + rng.gen_range(-0.1..0.1)).collect();
        let s = solve(&puma, &mut data, &t, &seed, &options).unwrap();
        assert!(s.success(), "{:?}", s.reason);
        assert!(s.position_error <= 1e-10 && s.rotation_error <= 1e-10);
        // The nearest closed-form branch to the seed, by wrapped joint distance.
        let branches = closed
            .solve_all(&puma, &mut data, &t, &IkOptions::default())
            .unwrap();
        let distance = |q: &[f64]| -> f64 {
            q.iter()
                .zip(&seed)
                .map(|(a, b)| wrapped(a - b).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let nearest = branches
            .iter()
            .filter(|b| b.success() && !b.wrist_singular)
            .min_by(|a, b| distance(&a.q).total_cmp(&distance(&b.q)))
            .unwrap();
        // Branches lie ≫ 0.1 rad apart; near the elbow singularity 1e-7 rad moves the pose by
        // 1e-14 m, so agreement is judged at 1e-5 rad.
        for (a, b) in s.q.iter().zip(&nearest.q) {
            assert!(wrapped(a - b).abs() < 1e-5, "{:?} vs {:?}", s.q, nearest.q);
        }
    }
}

#[test]
fn random_starts_with_restarts_meet_the_tolerance() {
    let puma = puma560();
    let mut data = ArmData::new(&puma);
    let mut rng = common::rng(5);
    let options = NumericOptions {
        restarts: 10,
        seed: 3,
        ..NumericOptions::default()
    };
    let mut solved = 0;
    for _ in 0..200 {
        let truth = within_limits(&puma, &mut rng);
        let t = forward_kinematics(&puma, &mut data, &truth).unwrap();
        let start = within_limits(&puma, &mut rng);
        let s = solve(&puma, &mut data, &t, &start, &options).unwrap();
        if s.success() {
            solved += 1;
            let back = forward_kinematics(&puma, &mut data, &s.q).unwrap();
            assert!((back - t).fixed_view::<3, 1>(0, 3).norm() < 1e-9);
            assert!(puma.check_limits("q", &s.q).is_ok());
        }
    }
    assert!(solved >= 196, "{solved} of 200");
}

#[test]
fn unreachable_targets_fail_with_a_reason_and_the_mask_frees_directions() {
    let puma = puma560();
    let mut data = ArmData::new(&puma);
    let mut far = Matrix4::identity();
    far[(0, 3)] = 5.0;
    let s = solve(
        &puma,
        &mut data,
        &far,
        &[0.0; 6],
        &NumericOptions::default(),
    )
    .unwrap();
    assert!(!s.success() && s.reason.unwrap().contains("did not converge"));
    assert_eq!(s.status, NumericIkStatus::IterationLimit);
    // Given time, the descent settles at the closest reach and no step lowers the error.
    let patient = NumericOptions {
        max_iterations: 10_000,
        ..NumericOptions::default()
    };
    let s = solve(&puma, &mut data, &far, &[0.0; 6], &patient).unwrap();
    assert_eq!(s.status, NumericIkStatus::Stalled, "{s:?}");
    assert!(s.iterations < 10_000);
    // Position only: any orientation, the point reached to 1e-10.
    let mut point = Matrix4::identity();
    point
        .fixed_view_mut::<3, 1>(0, 3)
        .copy_from_slice(&[0.4, 0.2, 0.3]);
    let options = NumericOptions {
        mask: [true, true, true, false, false, false],
        ..NumericOptions::default()
    };
    let s = solve(&puma, &mut data, &point, &[0.1; 6], &options).unwrap();
    assert!(s.success(), "{:?}", s.reason);
    let t = forward_kinematics(&puma, &mut data, &s.q).unwrap();
    assert!((t.fixed_view::<3, 1>(0, 3) - point.fixed_view::<3, 1>(0, 3)).norm() < 1e-10);
}

#[test]
fn a_redundant_arm_is_solved() {
    let arm = common::mixed_arm();
    let mut data = ArmData::new(&arm);
    let mut rng = common::rng(9);
    let options = NumericOptions {
        restarts: 5,
        respect_limits: false,
        ..NumericOptions::default()
    };
    for _ in 0..50 {
        let truth: Vec<f64> = (0..arm.dof()).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let t = forward_kinematics(&arm, &mut data, &truth).unwrap();
        let s = solve(&arm, &mut data, &t, &vec![0.0; arm.dof()], &options).unwrap();
        assert!(s.success(), "{:?}", s.reason);
    }
}

#[test]
fn bad_input_is_refused() {
    let puma = puma560();
    let mut data = ArmData::new(&puma);
    let eye = Matrix4::identity();
    let o = NumericOptions::default();
    assert!(matches!(
        solve(&puma, &mut data, &eye, &[f64::NAN; 6], &o),
        Err(Error::NonFinite { .. })
    ));
    let mut skew = eye;
    skew[(0, 1)] = 0.5;
    assert!(matches!(
        solve(&puma, &mut data, &skew, &[0.0; 6], &o),
        Err(Error::NotRotation { .. })
    ));
    let zero = NumericOptions {
        position_tolerance: 0.0,
        ..NumericOptions::default()
    };
    assert!(solve(&puma, &mut data, &eye, &[0.0; 6], &zero).is_err());
}

#[test]
fn the_batch_equals_single_solves_and_warm_starts_save_iterations() {
    use ricon::arm::ik::numeric::solve_batch;
    let puma = puma560();
    let mut data = ArmData::new(&puma);
    // 400 poses along a joint-space line.
    let (a, b) = (
        [0.2, -0.6, 0.4, 0.3, 0.6, -0.2],
        [0.9, -0.2, -0.3, -0.4, 1.0, 0.5],
    );
    let mut targets = Vec::new();
    for k in 0..400 {
        let s = k as f64 / 399.0;
        let q: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + s * (y - x)).collect();
        let t = forward_kinematics(&puma, &mut data, &q).unwrap();
        targets.extend(t.transpose().iter().copied());
    }
    let o = NumericOptions::default();
    let cold = solve_batch(&puma, &targets, &a, &o, false).unwrap();
    for (i, q) in cold.q.chunks(6).enumerate().step_by(37) {
        let t = Matrix4::from_row_slice(&targets[16 * i..16 * i + 16]);
        let s = solve(&puma, &mut data, &t, &a, &o).unwrap();
        assert_eq!(q, s.q.as_slice());
        assert_eq!(
            (cold.status[i], cold.iterations[i], cold.starts[i]),
            (s.status, s.iterations, s.starts)
        );
        assert_eq!(
            (cold.position_error[i], cold.rotation_error[i]),
            (s.position_error, s.rotation_error)
        );
    }
    let warm = solve_batch(&puma, &targets, &a, &o, true).unwrap();
    let iterations = |r: &ricon::arm::ik::NumericResults| r.iterations.iter().sum::<usize>() as f64;
    assert!(warm.success().iter().all(|s| *s));
    assert!(iterations(&warm) < 0.5 * iterations(&cold));
}

fn posture_cost(p: &Posture, q: &[f64]) -> f64 {
    (0..q.len())
        .map(|i| 0.5 * p.weights[i] * (q[i] - p.goal[i]).powi(2))
        .sum()
}

/// A planar 3R arm with a position-only task has a one-parameter self-motion: for q₁ = φ the
/// last two links reach the rest by the two-link formula. The posture objective along it,
/// h(φ), must have a local minimum at the solver's q₁.
#[test]
fn a_posture_reaches_the_brute_force_optimum_of_a_planar_self_motion() {
    let (l1, l2, l3) = (0.5, 0.4, 0.3);
    let links = [l1, l2, l3]
        .map(|a| Link::standard_dh(JointKind::Revolute, a, 0.0, 0.0, 0.0))
        .to_vec();
    let arm = ArmModel::new("planar 3R", links).unwrap();
    let mut data = ArmData::new(&arm);
    let target = forward_kinematics(&arm, &mut data, &[1.0, -0.4, 1.2]).unwrap();
    let (px, py) = (target[(0, 3)], target[(1, 3)]);
    let rest = Posture::rest(&[0.3, 0.8, -0.5]);
    let options = NumericOptions {
        mask: [true, true, false, false, false, false],
        posture: Some(rest.clone()),
        max_iterations: 200,
        ..NumericOptions::default()
    };
    let s = solve(&arm, &mut data, &target, &[0.0, 0.5, 0.5], &options).unwrap();
    assert!(s.success() && s.position_error < 1e-10, "{s:?}");
    let plain = NumericOptions {
        posture: None,
        ..options.clone()
    };
    let p = solve(&arm, &mut data, &target, &[0.0, 0.5, 0.5], &plain).unwrap();
    assert!(posture_cost(&rest, &s.q) < posture_cost(&rest, &p.q));
    // The self-motion through the solution's elbow branch, angles taken nearest the solution's.
    let near = |a: f64, b: f64| b + wrapped(a - b);
    let h = |phi: f64| {
        let (rx, ry) = (px - l1 * phi.cos(), py - l1 * phi.sin());
        let c3 = (rx * rx + ry * ry - l2 * l2 - l3 * l3) / (2.0 * l2 * l3);
        let q3 = c3.clamp(-1.0, 1.0).acos() * s.q[2].signum();
        let q2 = ry.atan2(rx) - phi - (l3 * q3.sin()).atan2(l2 + l3 * q3.cos());
        posture_cost(&rest, &[phi, near(q2, s.q[1]), near(q3, s.q[2])])
    };
    let phi = s.q[0];
    assert!((h(phi) - posture_cost(&rest, &s.q)).abs() < 1e-9);
    let slope = (h(phi + 1e-5) - h(phi - 1e-5)) / 2e-5;
    assert!(slope.abs() < 1e-6, "h'(φ*) = {slope:e}");
    assert!(h(phi + 0.05) > h(phi) && h(phi - 0.05) > h(phi));
}

#[test]
fn a_posture_is_stationary_in_the_null_space_and_limits_keep_the_arm_central() {
    let arm = common::mixed_arm();
    let mut data = ArmData::new(&arm);
    let mut rng = common::rng(8);
    let rest = Posture::rest(&[0.2, -0.3, 0.1, 0.4, 0.0, 0.1, -0.2]);
    for _ in 0..10 {
        let q = common::random_q(&mut rng, 7);
        let target = forward_kinematics(&arm, &mut data, &q).unwrap();
        let options = NumericOptions {
            posture: Some(rest.clone()),
            max_iterations: 300,
            respect_limits: false,
            ..NumericOptions::default()
        };
        let s = solve(&arm, &mut data, &target, &q, &options).unwrap();
        assert!(s.success(), "{s:?}");
        // The self-motion direction is the right singular vector of J (padded square with a
        // zero row) for the zero singular value: the cost gradient has no component along it.
        let j = jacobian(&arm, &mut data, &s.q, Frame::Base)
            .unwrap()
            .clone();
        let mut square = nalgebra::DMatrix::zeros(7, 7);
        square.rows_mut(0, 6).copy_from(&j);
        let svd = square.svd(false, true);
        let (i, _) = svd.singular_values.argmin();
        let v = svd.v_t.unwrap().row(i).transpose();
        let gradient: f64 = (0..7).map(|k| v[k] * (s.q[k] - rest.goal[k])).sum();
        assert!(gradient.abs() < 1e-8, "{gradient:e} {s:?}");
        assert!(posture_cost(&rest, &s.q) <= posture_cost(&rest, &q) + 1e-12);
    }
    // Centre of the limits: on an arm with limits, the solution is more central than the start.
    let links = arm
        .links()
        .iter()
        .map(|l| l.clone().with_limits(-2.5, 2.5))
        .collect();
    let limited = arm.with_links(links).unwrap();
    let centre = Posture::limits_centre(&limited);
    assert!(centre.goal.iter().all(|g| *g == 0.0));
    for _ in 0..10 {
        let q: Vec<f64> = (0..7).map(|_| rng.gen_range(-2.3..2.3)).collect();
        let target = forward_kinematics(&limited, &mut data, &q).unwrap();
        let options = NumericOptions {
            posture: Some(centre.clone()),
            max_iterations: 300,
            ..NumericOptions::default()
        };
        let s = solve(&limited, &mut data, &target, &q, &options).unwrap();
        assert!(s.success());
        assert!(posture_cost(&centre, &s.q) <= posture_cost(&centre, &q) + 1e-12);
    }
}
