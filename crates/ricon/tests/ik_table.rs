//! Table look-up: the interpolated sine and cosine stay within h²/8 (and come close to it), and
//! seeds from the workspace table make numeric IK converge more often in fewer iterations.

mod common;

use std::f64::consts::PI;

use rand::Rng;
use ricon::arm::ik::numeric::solve;
use ricon::arm::ik::{NumericOptions, SeedTable, SinCosTable};
use ricon::arm::models::puma560;
use ricon::arm::{forward_kinematics, ArmData};

#[test]
fn interpolation_error_stays_under_h_squared_over_eight() {
    for n in [16, 256, 4096] {
        let table = SinCosTable::new(n).unwrap();
        let mut worst: f64 = 0.0;
        for k in 0..200_000 {
            let x = -7.0 + 14.0 * k as f64 / 200_000.0;
            worst = worst.max((table.sin(x) - x.sin()).abs());
            worst = worst.max((table.cos(x) - x.cos()).abs());
        }
        let bound = (2.0 * PI / n as f64).powi(2) / 8.0;
        assert!((table.bound() - bound).abs() < 1e-15 * bound.max(1.0));
        assert!(
            worst <= bound * (1.0 + 1e-9),
            "n = {n}: {worst:e} > {bound:e}"
        );
        assert!(
            worst >= 0.9 * bound,
            "n = {n}: the bound is tight, got {worst:e} of {bound:e}"
        );
    }
    assert!(SinCosTable::new(2).is_err());
    let table = SinCosTable::new(64).unwrap();
    let x = [0.3, -2.0, 7.0];
    let cos = table.map(&x, SinCosTable::cos).unwrap();
    assert!(x.iter().zip(&cos).all(|(x, c)| *c == table.cos(*x)));
    assert!(table.map(&[0.1, f64::NAN], SinCosTable::sin).is_err());
}

#[test]
fn table_seeds_beat_random_starts() {
    let puma = puma560();
    let mut data = ArmData::new(&puma);
    let table = SeedTable::new(&puma, 20_000, 0.05, 1).unwrap();
    assert!(table.filled() > 100);
    let mut rng = common::rng(8);
    let options = NumericOptions {
        max_iterations: 30,
        ..NumericOptions::default()
    };
    let (mut seeded, mut random, mut seeded_iterations, mut random_iterations) = (0, 0, 0, 0);
    for _ in 0..300 {
        let q: Vec<f64> = puma
            .links()
            .iter()
            .map(|l| rng.gen_range(l.limits.0.max(-PI) * 0.9..l.limits.1.min(PI) * 0.9))
            .collect();
        let t = forward_kinematics(&puma, &mut data, &q).unwrap();
        let start: Vec<f64> = puma
            .links()
            .iter()
            .map(|l| rng.gen_range(l.limits.0.max(-PI) * 0.9..l.limits.1.min(PI) * 0.9))
            .collect();
        let a = solve(&puma, &mut data, &t, table.seed(&t).unwrap(), &options).unwrap();
        let b = solve(&puma, &mut data, &t, &start, &options).unwrap();
        seeded += usize::from(a.success());
        random += usize::from(b.success());
        seeded_iterations += a.iterations;
        random_iterations += b.iterations;
    }
    assert!(seeded > random, "table {seeded} vs random {random} of 300");
    assert!(seeded_iterations < random_iterations);
}
