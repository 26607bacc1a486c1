//! Core kinematics timings on the PUMA 560: forward kinematics, Jacobians, all eight IK branches
//! (with and without the forward-kinematics check of each), and a parallel IK batch.

use std::time::Duration;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ricon::arm::ik::{IkOptions, Puma560Ik};
use ricon::arm::{
    forward_kinematics, jacobian, jacobian_dot_qdot, jacobian_paul, models::puma560, ArmData, Frame,
};

fn kinematics(c: &mut Criterion) {
    let puma = puma560();
    let mut data = ArmData::new(&puma);
    let q = [0.1, 0.7, -0.4, 0.3, 0.9, -0.2];
    c.bench_function("fk", |b| {
        b.iter(|| forward_kinematics(&puma, &mut data, black_box(&q)).unwrap())
    });
    c.bench_function("jacobian_geometric", |b| {
        b.iter(|| {
            jacobian(&puma, &mut data, black_box(&q), Frame::Base).unwrap();
        })
    });
    c.bench_function("jacobian_paul", |b| {
        b.iter(|| {
            jacobian_paul(&puma, &mut data, black_box(&q), Frame::Tool).unwrap();
        })
    });
    c.bench_function("jacobian_dot_qdot", |b| {
        b.iter(|| jacobian_dot_qdot(&puma, &mut data, black_box(&q), black_box(&q)).unwrap())
    });
    let ik = Puma560Ik::new(&puma).unwrap();
    let t = forward_kinematics(&puma, &mut data, &q).unwrap();
    let solve_only = IkOptions::default();
    let checked = IkOptions {
        residuals: true,
        ..Default::default()
    };
    c.bench_function("ik_all_branches", |b| {
        b.iter(|| {
            ik.solve_all(&puma, &mut data, black_box(&t), &solve_only)
                .unwrap()
        })
    });
    c.bench_function("ik_all_branches_with_residuals", |b| {
        b.iter(|| {
            ik.solve_all(&puma, &mut data, black_box(&t), &checked)
                .unwrap()
        })
    });

    let n = 10_000;
    let poses: Vec<f64> = (0..n)
        .flat_map(|i| {
            let x = i as f64 * 1e-3;
            let qi = [x.sin(), 0.7 - x.cos(), x, 0.3 * x, 0.9, -x];
            let t = forward_kinematics(&puma, &mut data, &qi).unwrap();
            t.transpose().iter().copied().collect::<Vec<_>>()
        })
        .collect();
    c.bench_function("ik_all_branches_batch_10k_parallel", |b| {
        b.iter(|| ik.solve_batch(&puma, &poses, None, &solve_only).unwrap())
    });
}

/// Numeric IK of reachable PUMA poses from seeded random starts with up to 10 restarts: the
/// mean over 64 poses (the failed first starts dominate it; the median is in bench_kinematics.py).
fn numeric_ik(c: &mut Criterion) {
    use ricon::arm::ik::numeric::solve;
    use ricon::arm::ik::NumericOptions;
    let puma = puma560();
    let mut data = ArmData::new(&puma);
    let cases: Vec<_> = (0..64)
        .map(|i| {
            let x = i as f64 * 0.37;
            let truth = [
                x.sin(),
                0.7 * x.cos() - 0.3,
                (1.3 * x).sin(),
                x.cos(),
                0.9,
                -x.sin(),
            ];
            let start = [
                (2.0 * x).cos(),
                -0.4,
                0.3 * x.sin(),
                0.2,
                0.5 * x.cos(),
                0.1,
            ];
            (forward_kinematics(&puma, &mut data, &truth).unwrap(), start)
        })
        .collect();
    let options = NumericOptions {
        restarts: 10,
        ..NumericOptions::default()
    };
    let mut k = 0;
    c.bench_function("numeric_ik_random_start_1e-10", |b| {
        b.iter(|| {
            k = (k + 1) % cases.len();
            let (t, q0) = &cases[k];
            solve(&puma, &mut data, black_box(t), q0, &options).unwrap()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    targets = kinematics, numeric_ik
}
criterion_main!(benches);
