//! Core trajectory timings: evaluation, sampling 10⁶ times, Taylor's planner and scheduling.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use ricon::arm::ik::{Config, IkOptions, Puma560Ik};
use ricon::arm::{forward_kinematics, models::puma560, ArmData, ArmModel};
use ricon::spatial::{trans, Pose};
use ricon::trajectory::*;

const Q0: [f64; 6] = [0.0, -0.5, 0.8, 0.2, 0.4, -0.3];
const Q1: [f64; 6] = [1.2, 0.4, -0.3, -0.9, 1.1, 0.7];

fn sampling(c: &mut Criterion) {
    let z = [0.0; 6];
    let (a, b) = (
        Boundary {
            q: &Q0,
            qd: &z,
            qdd: &z,
        },
        Boundary {
            q: &Q1,
            qd: &z,
            qdd: &z,
        },
    );
    let quintic = quintic(&a, &b, 2.0, 0.0).unwrap();
    let times: Vec<f64> = (0..1_000_000).map(|i| 2.0 * i as f64 / 999_999.0).collect();
    let mut out = vec![0.0; 6 * times.len()];
    c.bench_function("quintic: evaluate one time (6 joints)", |bch| {
        let mut q = [0.0; 6];
        bch.iter(|| quintic.evaluate_into(black_box(1.3), 0, 0, &mut q))
    });
    c.bench_function("quintic: 10^6 positions", |bch| {
        bch.iter(|| quintic.sample(black_box(&times), 0, &mut out).unwrap())
    });
    let points: Vec<f64> = [Q0, Q0.map(|v| v + 0.1), Q1.map(|v| v - 0.1), Q1].concat();
    let t434 = four_three_four(&points, 6, &[0.5, 1.0, 0.5], &EndRates::rest(6), 0.0).unwrap();
    c.bench_function("4-3-4: 10^6 positions", |bch| {
        bch.iter(|| t434.sample(black_box(&times), 0, &mut out).unwrap())
    });
    let (v, acc) = ([1.0; 6], [2.0; 6]);
    let limits = Limits {
        velocity: &v,
        acceleration: &acc,
        jerk: None,
    };
    c.bench_function("schedule: 4 via points, 6 joints", |bch| {
        bch.iter(|| schedule(black_box(&points), 6, &limits, 0.0).unwrap())
    });
}

fn taylor_line(c: &mut Criterion) {
    let model = puma560();
    let mut data = ArmData::new(&model);
    let a = forward_kinematics(&model, &mut data, &[0.3, -0.6, 0.5, 0.4, 0.8, -0.2]).unwrap();
    let d = Vector3::new(0.6, 0.6, -0.52915026) * 0.5;
    let b = trans(d.x, d.y, d.z) * a;
    let solver = Puma560Ik::new(&model).unwrap();
    let config = Config::parse("lun").unwrap();
    let mut ik = |m: &ArmModel, data: &mut ArmData, pose: &Pose, near: &[f64]| {
        let o = IkOptions {
            theta4_ref: near[3],
            ..Default::default()
        };
        Ok(solver
            .solve(m, data, &pose.to_homogeneous(), config, &o)?
            .q
            .to_vec())
    };
    let options = TaylorOptions {
        delta: 1e-4,
        delta_rotation: None,
        orientation: Orientation::Drive,
        max_knots: 10_000,
    };
    c.bench_function("Taylor: 0.5 m PUMA line, delta 0.1 mm", |bch| {
        bch.iter(|| taylor(&model, &mut data, black_box(&a), &b, &options, &mut ik).unwrap())
    });
}

criterion_group!(benches, sampling, taylor_line);
criterion_main!(benches);
