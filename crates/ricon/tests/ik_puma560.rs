//! Closed-form PUMA 560 inverse kinematics checked by forward kinematics, by the geometric
//! definition of the configuration labels, and serial against parallel batches.

mod common;

use std::f64::consts::PI;

use nalgebra::{Matrix4, Vector3};
use rand::Rng;
use ricon::arm::ik::{pose_error, Config, Failure, IkOptions, IkStatus, Puma560Ik};
use ricon::arm::{
    forward_kinematics, models::puma560, ArmData, ArmModel, Geometry, JointKind, Link,
};
use ricon::batch::PARALLEL_THRESHOLD;
use ricon::spatial::{homogeneous, pose_from_matrix, rpy, trans};

fn theta_of(model: &ArmModel, q: &[f64; 6]) -> [f64; 6] {
    let mut t = *q;
    for (ti, link) in t.iter_mut().zip(model.links()) {
        let Geometry::StandardDh { theta, .. } = link.geometry else {
            unreachable!()
        };
        *ti += link.offset + theta;
    }
    t
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

/// Every branch of many random reachable poses reproduces the pose, carries the label its geometry
/// has, and the branches are distinct; the branch of the generating configuration returns it.
fn check_model(model: &ArmModel, seed: u64) {
    let ik = Puma560Ik::new(model).unwrap();
    let mut data = ArmData::new(model);
    let mut rng = common::rng(seed);
    let checked = IkOptions {
        residuals: true,
        ..Default::default()
    };
    for _ in 0..500 {
        let q: Vec<f64> = (0..6).map(|_| rng.gen_range(-PI..PI)).collect();
        let t = forward_kinematics(model, &mut data, &q).unwrap();
        let all = ik.solve_all(model, &mut data, &t, &checked).unwrap();
        let mut found = false;
        for (k, sol) in all.iter().enumerate() {
            assert!(sol.success(), "{:?}", sol.failure);
            assert_eq!(sol.config, Config::ALL[k]);
            let tk = forward_kinematics(model, &mut data, &sol.q).unwrap();
            assert!(
                (tk - t).amax() < 1e-10,
                "branch {} error {}",
                sol.config.label(),
                (tk - t).amax()
            );
            // The residuals, from frames shared between branches, are those of a fresh FK.
            let (pe, re) = pose_error(&pose_from_matrix(&tk), &pose_from_matrix(&t));
            assert!((sol.position_error - pe).abs() < 1e-15, "{sol:?}");
            assert!((sol.rotation_error - re).abs() < 1e-15, "{sol:?}");
            assert!(sol.position_error < 1e-10 && sol.rotation_error < 1e-10);
            assert_eq!(
                Config::of(ik.dimensions(), &theta_of(model, &sol.q)),
                sol.config
            );
            for other in &all[..k] {
                let gap = (0..6)
                    .map(|i| angle_diff(sol.q[i], other.q[i]))
                    .fold(0.0, f64::max);
                assert!(
                    gap > 1e-6,
                    "{} and {} coincide",
                    sol.config.label(),
                    other.config.label()
                );
            }
            found |= (0..6).all(|i| angle_diff(sol.q[i], q[i]) < 1e-8);
        }
        assert!(
            found,
            "no branch returns the generating configuration {q:?}"
        );
    }
}

#[test]
fn puma_all_branches_reproduce_the_pose() {
    check_model(&puma560(), 20);
}

#[test]
fn pedestal_flange_offsets_base_and_tool_are_handled() {
    let mut links: Vec<Link> = puma560().links().to_vec();
    if let Geometry::StandardDh { ref mut d, .. } = links[0].geometry {
        *d = 0.67183;
    }
    if let Geometry::StandardDh { ref mut d, .. } = links[5].geometry {
        *d = 0.056;
    }
    // Move the shoulder offset to d2 (z1 ∥ z2) and add joint offsets.
    if let Geometry::StandardDh { ref mut d, .. } = links[1].geometry {
        *d = 0.05;
    }
    if let Geometry::StandardDh { ref mut d, .. } = links[2].geometry {
        *d = 0.10005;
    }
    links[1] = links[1].clone().with_offset(0.3);
    links[4] = links[4].clone().with_offset(-0.2);
    let mut model = ArmModel::new("variant", links).unwrap();
    model
        .set_base(&homogeneous(
            &rpy(0.1, -0.2, 0.3),
            &Vector3::new(1.0, 2.0, 0.5),
        ))
        .unwrap();
    model.set_tool(&trans(0.0, 0.02, 0.1)).unwrap();
    check_model(&model, 21);
}

#[test]
fn wrist_singularity_keeps_theta4_and_reproduces_the_pose() {
    let puma = puma560();
    let ik = Puma560Ik::new(&puma).unwrap();
    let mut data = ArmData::new(&puma);
    let q = [0.3, 0.5, -0.4, 1.0, 0.0, -0.7];
    let t = forward_kinematics(&puma, &mut data, &q).unwrap();
    let options = IkOptions {
        theta4_ref: 0.25,
        ..Default::default()
    };
    let own = Config::of(ik.dimensions(), &q);
    for sol in ik.solve_all(&puma, &mut data, &t, &options).unwrap() {
        assert!(sol.success());
        let tk = forward_kinematics(&puma, &mut data, &sol.q).unwrap();
        assert!((tk - t).amax() < 1e-12);
        // Only the branches sharing the arm and elbow of q have the wrist singular.
        if (sol.config.right, sol.config.up) != (own.right, own.up) {
            assert!(!sol.wrist_singular);
            continue;
        }
        assert!(sol.wrist_singular);
        let expected = if sol.config.flip { 0.25 + PI } else { 0.25 };
        assert!(angle_diff(sol.q[3], expected) < 1e-12);
    }
    // Arbitrarily close to the singularity the consistent wrist formulas still reproduce the pose.
    for eps in [1e-6, 1e-9, 1e-11, 1e-13] {
        let q = [0.3, 0.5, -0.4, 1.0, eps, -0.7];
        let t = forward_kinematics(&puma, &mut data, &q).unwrap();
        for sol in ik
            .solve_all(&puma, &mut data, &t, &IkOptions::default())
            .unwrap()
        {
            let tk = forward_kinematics(&puma, &mut data, &sol.q).unwrap();
            assert!((tk - t).amax() < 1e-11, "θ5 = {eps}: {}", (tk - t).amax());
        }
    }
}

#[test]
fn unreachable_poses_fail_with_reasons() {
    let puma = puma560();
    let ik = Puma560Ik::new(&puma).unwrap();
    let mut data = ArmData::new(&puma);
    let far = ik
        .solve_all(
            &puma,
            &mut data,
            &trans(2.0, 0.0, 0.0),
            &IkOptions::default(),
        )
        .unwrap();
    for sol in far {
        assert!(!sol.success());
        assert!(matches!(sol.failure, Some(Failure::OutOfReach { .. })));
        assert_eq!(sol.status(), IkStatus::OutOfReach);
        assert!(sol.failure.unwrap().to_string().contains("reaches from"));
    }
    // Inside the cylinder of radius d3 about joint 1 no shoulder angle works.
    let near = ik
        .solve_all(
            &puma,
            &mut data,
            &trans(0.05, 0.0, 0.3),
            &IkOptions::default(),
        )
        .unwrap();
    assert!(near
        .iter()
        .all(|s| matches!(s.failure, Some(Failure::InsideShoulderOffset { .. }))));
    assert!(near
        .iter()
        .all(|s| s.status() == IkStatus::InsideShoulderOffset));
    // Bad transforms are errors, not failures.
    let mut bad = Matrix4::identity();
    bad[(0, 1)] = 0.5;
    assert!(ik
        .solve_all(&puma, &mut data, &bad, &IkOptions::default())
        .is_err());
    bad = Matrix4::identity();
    bad[(2, 3)] = f64::NAN;
    assert!(ik
        .solve_all(&puma, &mut data, &bad, &IkOptions::default())
        .is_err());
}

#[test]
fn joint_limits_are_respected_when_asked() {
    let puma = puma560();
    let ik = Puma560Ik::new(&puma).unwrap();
    let mut data = ArmData::new(&puma);
    let t = forward_kinematics(&puma, &mut data, puma.configuration("qn").unwrap()).unwrap();
    let options = IkOptions {
        respect_limits: true,
        ..Default::default()
    };
    let all = ik.solve_all(&puma, &mut data, &t, &options).unwrap();
    assert!(all.iter().any(|s| s.success()) && all.iter().any(|s| !s.success()));
    for sol in all {
        if sol.success() {
            puma.check_limits("q", &sol.q).unwrap();
            assert_eq!(sol.status(), IkStatus::Solved);
        } else {
            assert!(matches!(sol.failure, Some(Failure::JointLimit { .. })));
            assert_eq!(sol.status(), IkStatus::JointLimit);
        }
    }
    // qn is the right-arm, elbow-up, flipped branch (as in the Robotics Toolbox) and lies within
    // the limits (θ3 = −π).
    let ruf = ik
        .solve(
            &puma,
            &mut data,
            &t,
            Config::parse("ruf").unwrap(),
            &options,
        )
        .unwrap();
    assert!(ruf.success(), "{:?} {:?}", ruf.failure, ruf.q);
    let qn = puma.configuration("qn").unwrap();
    assert!(
        (0..6).all(|i| angle_diff(ruf.q[i], qn[i]) < 1e-9),
        "{:?}",
        ruf.q
    );
    assert!((ruf.q[2] + PI).abs() < 1e-9);
}

#[test]
fn model_structure_is_checked() {
    let mut links = puma560().links().to_vec();
    links[3] = Link::standard_dh(JointKind::Revolute, 0.1, PI / 2.0, 0.4318, 0.0);
    let model = ArmModel::new("bent", links).unwrap();
    let e = Puma560Ik::new(&model).unwrap_err().to_string();
    assert!(e.contains("a4"), "{e}");
    let two = ArmModel::new("two", puma560().links()[..2].to_vec()).unwrap();
    assert!(Puma560Ik::new(&two).is_err());
}

#[test]
fn parallel_batch_is_identical_to_serial() {
    let puma = puma560();
    let ik = Puma560Ik::new(&puma).unwrap();
    let mut data = ArmData::new(&puma);
    let mut rng = common::rng(22);
    let n = 4 * PARALLEL_THRESHOLD;
    let mut poses = Vec::with_capacity(16 * n);
    for _ in 0..n {
        let q = common::random_q(&mut rng, 6);
        let t = forward_kinematics(&puma, &mut data, &q).unwrap();
        poses.extend(t.transpose().iter());
    }
    let checked = IkOptions {
        residuals: true,
        ..Default::default()
    };
    let plain = ik
        .solve_batch(&puma, &poses, None, &IkOptions::default())
        .unwrap();
    assert!(plain.position_error.is_none() && plain.rotation_error.is_none());
    for config in [None, Some(Config::parse("rdf").unwrap())] {
        let res = ik.solve_batch(&puma, &poses, config, &checked).unwrap();
        let (pe, re) = (res.position_error.unwrap(), res.rotation_error.unwrap());
        let k = res.branches;
        assert_eq!(k, if config.is_some() { 1 } else { 8 });
        for (row, pose) in poses.chunks(16).enumerate() {
            let t = Matrix4::from_row_slice(pose);
            let all = ik.solve_all(&puma, &mut data, &t, &checked).unwrap();
            let chosen: Vec<_> = match config {
                Some(c) => vec![all[c.index()]],
                None => all.to_vec(),
            };
            for (j, s) in chosen.iter().enumerate() {
                let at = row * k + j;
                let q = &res.q[6 * at..6 * at + 6];
                assert!(q.iter().zip(&s.q).all(|(a, b)| a.to_bits() == b.to_bits()));
                assert_eq!(pe[at].to_bits(), s.position_error.to_bits());
                assert_eq!(re[at].to_bits(), s.rotation_error.to_bits());
                assert_eq!(
                    (res.success[at], res.wrist_singular[at], res.failure[at]),
                    (s.success(), s.wrist_singular, s.status().code())
                );
            }
        }
    }
    // A bad pose is reported with its row.
    poses[16 * 300 + 5] = f64::NAN;
    let e = ik
        .solve_batch(&puma, &poses, None, &IkOptions::default())
        .unwrap_err();
    assert!(
        e.to_string().starts_with("row 300: T: element 5 is NaN"),
        "{e}"
    );
}
