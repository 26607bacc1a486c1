//! Core mobile-control timings: one step of each controller, and the target, a 60-s
//! closed-loop Kanayama tracking run at 1 kHz.

use std::f64::consts::{FRAC_PI_2, PI};

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ricon::mobile::control::*;
use ricon::mobile::sim::{simulate_unicycle, MobileReference};
use ricon::mobile::DifferentialDriveDynamics;

fn circle(steps: usize, dt: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let pose = (0..steps)
        .flat_map(|k| {
            let th = 0.5 * k as f64 * dt;
            [2.0 * th.sin(), 2.0 * (1.0 - th.cos()), th]
        })
        .collect();
    (pose, vec![1.0; steps], vec![0.5; steps])
}

fn closed_loop(c: &mut Criterion) {
    let (pose, v, omega) = circle(60_000, 1e-3);
    let reference = MobileReference {
        pose: &pose,
        v: &v,
        omega: &omega,
        accel: None,
    };
    let mut k = Kanayama::new(2.0, 4.0, 4.0).unwrap();
    c.bench_function("kanayama: 60 s closed loop at 1 kHz", |b| {
        b.iter(|| {
            simulate_unicycle(&mut k, black_box(&reference), &[0.5, -0.3, 0.4], 1e-3).unwrap()
        })
    });
}

fn steps(c: &mut Criterion) {
    let r = RefPoint::new([1.0, 0.5, 0.3], 1.0, 0.5);
    let pose = [0.8, 0.7, 0.1];
    let mut u = [0.0; 2];
    let mut k = Kanayama::new(2.0, 4.0, 4.0).unwrap();
    c.bench_function("kanayama: one step", |b| {
        b.iter(|| k.step(0.0, black_box(&pose), &r, &mut u).unwrap())
    });
    let mut p = PolarPosture::new(1.0, 3.0, 2.0, 1e-4).unwrap();
    c.bench_function("polar posture: one step", |b| {
        b.iter(|| p.step(0.0, black_box(&pose), &r, &mut u).unwrap())
    });
    let path = SampledPath::from_fn(2.0 * PI * 10.0 - 1.0, 4000, |s| {
        let a = s / 10.0;
        ([10.0 * a.cos(), 10.0 * a.sin(), a + FRAC_PI_2], 0.1)
    })
    .unwrap();
    let car = Car::new(2.5, 0.6).unwrap();
    let mut samson = Samson::new(car, path, SamsonLaw::Chained { k2: 0.25, k3: 1.0 }).unwrap();
    let on = [10.2, 1.0, FRAC_PI_2 + 0.1];
    samson.step(&on, 2.0).unwrap();
    c.bench_function("samson: one step (warm projection)", |b| {
        b.iter(|| samson.step(black_box(&on), 2.0).unwrap())
    });
    let robot = DifferentialDriveDynamics::new(10.0, 0.5, 0.1, 0.2, 0.05, 0.01).unwrap();
    let mut bs =
        Backstepping::new(robot, Kanayama::new(2.0, 4.0, 4.0).unwrap(), [5.0, 8.0]).unwrap();
    let q = [0.8, 0.7, 0.1, 0.0, 0.0];
    let mut tau = [0.0; 2];
    c.bench_function("backstepping: one step", |b| {
        b.iter(|| {
            bs.step(0.0, black_box(&q), &[0.9, 0.4], &r, &mut tau)
                .unwrap()
        })
    });
}

criterion_group!(benches, closed_loop, steps);
criterion_main!(benches);
