//! Calibration: injected DH errors are identified from noisy tool positions or poses so that the
//! held-out error drops by more than 90 %, and compensated joints bring the real arm to the
//! nominal pose; the observability index matches a hand-derived one-link arm, and chosen poses
//! beat random ones.

mod common;

use nalgebra::Vector3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use ricon::arm::calibration::{
    compensate, identify, observability, perturbed, select_poses, Measure, PER_LINK,
};
use ricon::arm::models::puma560;
use ricon::arm::{forward_kinematics, ArmData, ArmModel, JointKind, Link};
use ricon::spatial::{angle_axis, rot_axis};

fn configurations(rng: &mut ChaCha8Rng, k: usize) -> Vec<f64> {
    (0..6 * k).map(|_| rng.gen_range(-1.5..1.5)).collect()
}

fn positions(model: &ArmModel, qs: &[f64]) -> Vec<Vector3<f64>> {
    let mut data = ArmData::new(model);
    qs.chunks(6)
        .map(|q| {
            let t = forward_kinematics(model, &mut data, q).unwrap();
            Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)])
        })
        .collect()
}

#[test]
fn identification_cuts_held_out_error_and_compensation_reaches_the_nominal_pose() {
    let nominal = puma560();
    let mut rng = common::rng(12);
    // Errors of about 1 mm and 1 mrad on every parameter.
    let injected: Vec<f64> = (0..PER_LINK * 6)
        .map(|_| rng.gen_range(-2e-3..2e-3))
        .collect();
    let real = perturbed(&nominal, &injected).unwrap();
    let noise = Normal::new(0.0, 2e-5).unwrap();
    let train = configurations(&mut rng, 60);
    let measured: Vec<f64> = positions(&real, &train)
        .iter()
        .flat_map(|p| {
            p.iter()
                .map(|x| x + noise.sample(&mut rng))
                .collect::<Vec<_>>()
        })
        .collect();
    let cal = identify(&nominal, &train, Measure::Positions, &measured).unwrap();
    assert!(
        cal.rms_after < 0.1 * cal.rms_before,
        "{} → {}",
        cal.rms_before,
        cal.rms_after
    );
    assert!(cal.rank < PER_LINK * 6 && cal.observability > 0.0);
    // Nothing drifts along directions the positions cannot see (errors are ≤ 2 mm / 2 mrad).
    assert!(cal.delta.iter().all(|d| d.abs() < 5e-3), "{:?}", cal.delta);
    // Held-out poses: the identified model predicts the real arm within the noise.
    let test = configurations(&mut rng, 40);
    let (truth, before, after) = (
        positions(&real, &test),
        positions(&nominal, &test),
        positions(&cal.model, &test),
    );
    let rms = |a: &[Vector3<f64>]| {
        (a.iter()
            .zip(&truth)
            .map(|(p, t)| (p - t).norm_squared())
            .sum::<f64>()
            / 40.0)
            .sqrt()
    };
    let (e0, e1) = (rms(&before), rms(&after));
    assert!(e1 < 0.1 * e0, "held-out error {e0:e} → {e1:e}");
    assert!(e1 < 1e-4, "{e1:e}");
    // Compensation: commanded on the real arm, the corrected joints reach the nominal position.
    for q in test.chunks(6).take(10) {
        let qc = compensate(&nominal, &cal.model, q).unwrap();
        let want = positions(&nominal, q)[0];
        let got = positions(&real, &qc)[0];
        assert!((want - got).norm() < 1e-4, "{:e}", (want - got).norm());
    }
}

#[test]
fn calibration_refuses_bad_input() {
    let nominal = puma560();
    let positions = Measure::Positions;
    assert!(identify(&nominal, &[0.0; 5], positions, &[0.0; 3]).is_err());
    assert!(identify(&nominal, &[0.0; 6], positions, &[f64::NAN, 0.0, 0.0]).is_err());
    assert!(perturbed(&nominal, &[0.0; 3]).is_err());
    // A pose whose rotation block is not a rotation, and a non-positive weight.
    let mut pose = [0.0; 16];
    pose[0] = 2.0;
    let poses = Measure::Poses { length: 1.0 };
    assert!(identify(&nominal, &[0.0; 6], poses, &pose).is_err());
    let bad = Measure::Poses { length: 0.0 };
    assert!(observability(&nominal, &[0.0; 6], bad).is_err());
    assert!(select_poses(&nominal, &[0.0; 12], 3, positions).is_err());
    assert!(select_poses(&nominal, &[0.0; 12], 0, positions).is_err());
}

/// One revolute link of length a: by hand, ∂p/∂[a, α, d, θ₀] = [(c, s, 0), 0, (0, 0, 1),
/// (−a s, a c, 0)], orthogonal, so the singular values are √K·(1, 1, a) and O₁ = a^{1/3} for
/// any K configurations. With poses weighted by w the rotation rows add w·x₁ for α and w·z for
/// θ₀: singular values √K·(1, w, 1, √(a² + w²)) and O₁ = (w√(a² + w²))^{1/4}.
#[test]
fn observability_of_one_link_matches_the_hand_derived_index() {
    let a = 0.7;
    let arm = ArmModel::new(
        "one link",
        vec![Link::standard_dh(JointKind::Revolute, a, 0.4, 0.2, 0.0)],
    )
    .unwrap();
    let qs = [0.3, -1.1, 2.5, 0.9, -2.8];
    let o = observability(&arm, &qs, Measure::Positions).unwrap();
    assert_eq!(o.rank, 3);
    assert!((o.index - a.powf(1.0 / 3.0)).abs() < 1e-6, "{}", o.index);
    let w = 0.5;
    let o = observability(&arm, &qs, Measure::Poses { length: w }).unwrap();
    assert_eq!(o.rank, 4);
    let want = (w * (a * a + w * w).sqrt()).powf(0.25);
    assert!((o.index - want).abs() < 1e-6, "{} vs {want}", o.index);
}

/// Row-major 4×4 tool poses of `model` at `qs`, with noise on positions and rotations.
fn noisy_poses(model: &ArmModel, qs: &[f64], sigma: f64, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let noise = Normal::new(0.0, sigma).unwrap();
    let mut data = ArmData::new(model);
    let mut out = Vec::new();
    for q in qs.chunks(6) {
        let mut t = forward_kinematics(model, &mut data, q).unwrap();
        let w = Vector3::from_fn(|_, _| noise.sample(rng));
        let r = rot_axis(&w.normalize(), w.norm()) * t.fixed_view::<3, 3>(0, 0);
        t.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        for c in 0..3 {
            t[(c, 3)] += noise.sample(rng);
        }
        out.extend((0..16).map(|i| t[(i / 4, i % 4)]));
    }
    out
}

#[test]
fn poses_identify_more_parameters_and_cut_held_out_pose_error() {
    let nominal = puma560();
    let mut rng = common::rng(31);
    let injected: Vec<f64> = (0..PER_LINK * 6)
        .map(|_| rng.gen_range(-2e-3..2e-3))
        .collect();
    let real = perturbed(&nominal, &injected).unwrap();
    let train = configurations(&mut rng, 40);
    let measured = noisy_poses(&real, &train, 2e-5, &mut rng);
    let poses = Measure::Poses { length: 1.0 };
    let cal = identify(&nominal, &train, poses, &measured).unwrap();
    let with_positions = observability(&nominal, &train, Measure::Positions).unwrap();
    // Orientation sees the wrist's parameters, which cannot move a tool point at the wrist centre.
    assert!(
        cal.rank > with_positions.rank,
        "{} vs {}",
        cal.rank,
        with_positions.rank
    );
    assert!(cal.delta.iter().all(|d| d.abs() < 5e-3), "{:?}", cal.delta);
    let (r0, r1) = cal.rms_rotation.unwrap();
    assert!(r1 < 0.1 * r0 && cal.rms_after < 0.1 * cal.rms_before);
    let test = configurations(&mut rng, 30);
    let mut data = [&real, &nominal, &cal.model].map(ArmData::new);
    let (mut before, mut after) = ((0.0, 0.0), (0.0, 0.0));
    for q in test.chunks(6) {
        let t = forward_kinematics(&real, &mut data[0], q).unwrap();
        let error = |model: &ArmModel, d: &mut ArmData, acc: &mut (f64, f64)| {
            let m = forward_kinematics(model, d, q).unwrap();
            let dp = (m.fixed_view::<3, 1>(0, 3) - t.fixed_view::<3, 1>(0, 3)).norm();
            let rel = m.fixed_view::<3, 3>(0, 0).transpose() * t.fixed_view::<3, 3>(0, 0);
            acc.0 = f64::max(acc.0, dp);
            acc.1 = f64::max(acc.1, angle_axis(&rel).0);
        };
        let [_, dn, dc] = &mut data;
        error(&nominal, dn, &mut before);
        error(&cal.model, dc, &mut after);
    }
    assert!(
        after.0 < 0.1 * before.0 && after.1 < 0.1 * before.1,
        "{before:?} → {after:?}"
    );
    assert!(after.0 < 1e-4 && after.1 < 1e-4, "{after:?}");
}

#[test]
fn chosen_poses_are_more_observable_than_random_ones() {
    let nominal = puma560();
    let mut rng = common::rng(5);
    let candidates = configurations(&mut rng, 300);
    let pick = select_poses(&nominal, &candidates, 12, Measure::Positions).unwrap();
    let mut distinct = pick.clone();
    distinct.sort();
    distinct.dedup();
    assert_eq!(distinct.len(), 12);
    let subset = |idx: &[usize]| -> Vec<f64> {
        idx.iter()
            .flat_map(|&i| candidates[6 * i..6 * i + 6].to_vec())
            .collect()
    };
    let chosen = observability(&nominal, &subset(&pick), Measure::Positions).unwrap();
    for _ in 0..30 {
        let idx: Vec<usize> = rand::seq::index::sample(&mut rng, 300, 12).into_vec();
        let random = observability(&nominal, &subset(&idx), Measure::Positions).unwrap();
        assert!(random.rank <= chosen.rank);
        assert!(random.index < chosen.index, "{random:?} vs {chosen:?}");
    }
}
