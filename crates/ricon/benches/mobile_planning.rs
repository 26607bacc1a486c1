//! Core mobile-planning timings: one cubic-spiral, Dubins and Reeds–Shepp query, a chained-form
//! conversion of a 3-trailer and polynomial steering of a 6-state chained system.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ricon::mobile::planning::*;

const START: [f64; 3] = [0.3, -0.2, 0.4];
const GOAL: [f64; 3] = [3.1, 1.7, -0.9];

fn queries(c: &mut Criterion) {
    c.bench_function("cubic spiral: split postures", |b| {
        b.iter(|| cubic_spiral(black_box(&START), black_box(&GOAL)).unwrap())
    });
    c.bench_function("dubins: one query", |b| {
        b.iter(|| dubins(black_box(&START), black_box(&GOAL), 1.0).unwrap())
    });
    c.bench_function("reeds-shepp: one query", |b| {
        b.iter(|| reeds_shepp(black_box(&START), black_box(&GOAL), 1.0).unwrap())
    });
    let spiral = cubic_spiral(&START, &GOAL).unwrap();
    c.bench_function("cubic spiral: one pose", |b| {
        b.iter(|| spiral.pose(black_box(1.3)))
    });
}

fn chained(c: &mut Criterion) {
    let form = OnAxleTrailers::new(&[1.0, 0.8, 1.2]).unwrap();
    let state = [0.0, 0.0, 0.3, 0.2, 0.1, -0.1];
    let mut z = [0.0; 6];
    c.bench_function("chained form: 3 trailers to chained", |b| {
        b.iter(|| form.to_chained(black_box(&state), &mut z).unwrap())
    });
    let z1 = [1.0, 0.1, -0.2, 0.3, 0.1, 0.2];
    c.bench_function("steering: polynomial, 6 states", |b| {
        b.iter(|| steer_polynomial(black_box(&[0.0; 6]), &z1, 2.0).unwrap())
    });
}

criterion_group!(benches, queries, chained);
criterion_main!(benches);
