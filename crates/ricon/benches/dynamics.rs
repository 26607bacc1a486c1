//! Core dynamics timings on the PUMA 560: inverse dynamics, mass matrix, Coriolis matrix, forward
//! dynamics.

use std::time::Duration;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ricon::arm::dynamics::{coriolis_matrix, forward_dynamics, inverse_dynamics, mass_matrix};
use ricon::arm::{models::puma560, ArmData};

fn dynamics(c: &mut Criterion) {
    let puma = puma560();
    let mut data = ArmData::new(&puma);
    let q = [0.1, 0.7, -0.4, 0.3, 0.9, -0.2];
    let qd = [0.5, -0.3, 0.2, 1.0, -0.7, 0.4];
    let qdd = [1.0, 0.5, -0.5, 0.2, 0.3, -1.0];
    let mut tau = [0.0; 6];
    let mut m = [0.0; 36];
    c.bench_function("rnea", |b| {
        b.iter(|| {
            inverse_dynamics(&puma, &mut data, black_box(&q), &qd, &qdd, false, &mut tau).unwrap()
        })
    });
    c.bench_function("mass_matrix_crba", |b| {
        b.iter(|| mass_matrix(&puma, &mut data, black_box(&q), &mut m).unwrap())
    });
    c.bench_function("coriolis_matrix", |b| {
        b.iter(|| coriolis_matrix(&puma, &mut data, black_box(&q), &qd, &mut m).unwrap())
    });
    let mut out = [0.0; 6];
    c.bench_function("forward_dynamics", |b| {
        b.iter(|| {
            forward_dynamics(&puma, &mut data, black_box(&q), &qd, &tau, false, &mut out).unwrap()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    targets = dynamics
}
criterion_main!(benches);
