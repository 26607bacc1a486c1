//! Core kinematics timings on the PUMA 560: forward kinematics, Jacobian, all eight IK branches.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ricon::arm::ik::{IkOptions, Puma560Ik};
use ricon::arm::{
    forward_kinematics, jacobian, jacobian_dot_qdot, models::puma560, ArmData, Frame,
};

fn kinematics(c: &mut Criterion) {
    let puma = puma560();
    let mut data = ArmData::new(&puma);
    let q = [0.1, 0.7, -0.4, 0.3, 0.9, -0.2];
    c.bench_function("sincos6", |b| {
        b.iter(|| {
            let q: &[f64; 6] = black_box(&q);
            let mut a = 0.0;
            for x in q.iter() {
                let (s, c): (f64, f64) = x.sin_cos();
                a += s * c;
            }
            a
        })
    });
    c.bench_function("fk_puma560", |b| {
        b.iter(|| forward_kinematics(&puma, &mut data, black_box(&q)).unwrap())
    });
    c.bench_function("jacobian_puma560", |b| {
        b.iter(|| {
            jacobian(&puma, &mut data, black_box(&q), Frame::Base).unwrap();
        })
    });
    c.bench_function("jacobian_dot_qdot_puma560", |b| {
        b.iter(|| jacobian_dot_qdot(&puma, &mut data, black_box(&q), black_box(&q)).unwrap())
    });
    let ik = Puma560Ik::new(&puma).unwrap();
    let t = forward_kinematics(&puma, &mut data, &q).unwrap();
    c.bench_function("ik_all_branches_puma560", |b| {
        b.iter(|| {
            ik.solve_all(&puma, &mut data, black_box(&t), &IkOptions::default())
                .unwrap()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(1));
    targets = kinematics
}
criterion_main!(benches);
