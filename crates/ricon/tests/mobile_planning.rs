//! Mobile-robot planning against independent references: chained forms against finite
//! differences of the physical kinematics, steering against RK4 integration of its own inputs,
//! cubic spirals, Dubins and Reeds–Shepp paths against numerical integration of their curvature
//! and hand-derived cases.

use std::f64::consts::{FRAC_PI_2, PI};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use ricon::mobile::planning::*;
use ricon::mobile::{Car, TractorTrailer};
use ricon::Error;

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= tol * (1.0 + x.abs().max(y.abs())))
}

/// Classical RK4 over `steps` steps of ż = f(t, z) from `z` at t0 to t1.
fn rk4(f: impl Fn(f64, &[f64], &mut [f64]), z: &mut [f64], t0: f64, t1: f64, steps: usize) {
    let n = z.len();
    let h = (t1 - t0) / steps as f64;
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
    );
    for i in 0..steps {
        let t = t0 + i as f64 * h;
        f(t, z, &mut k1);
        (0..n).for_each(|j| tmp[j] = z[j] + 0.5 * h * k1[j]);
        f(t + 0.5 * h, &tmp, &mut k2);
        (0..n).for_each(|j| tmp[j] = z[j] + 0.5 * h * k2[j]);
        f(t + 0.5 * h, &tmp, &mut k3);
        (0..n).for_each(|j| tmp[j] = z[j] + h * k3[j]);
        f(t + h, &tmp, &mut k4);
        (0..n).for_each(|j| z[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
    }
}

/// The chained rates (u₁, u₂, z₂u₁, …, z_{n−1}u₁) at `z`.
fn chained_rates(z: &[f64], u: [f64; 2], out: &mut [f64]) {
    out[0] = u[0];
    out[1] = u[1];
    for i in 2..z.len() {
        out[i] = z[i - 1] * u[0];
    }
}

// ---------------------------------------------------------------- chained form

/// Physical state rates of a state under inputs.
type Rates<'a> = &'a dyn Fn(&[f64], [f64; 2], &mut [f64]);

/// Along the physical motion (central differences of z over the state rates) the chained
/// coordinates obey the chained system with the mapped inputs; the maps invert each other.
fn check_chained_form(form: &dyn ChainedForm, state: &[f64], inputs: [f64; 2], state_rates: Rates) {
    let n = form.dim();
    let mut rates = vec![0.0; n];
    state_rates(state, inputs, &mut rates);
    let h = 1e-6;
    let (mut zp, mut zm, mut z) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let shifted = |sign: f64| -> Vec<f64> {
        state
            .iter()
            .zip(&rates)
            .map(|(s, r)| s + sign * h * r)
            .collect()
    };
    form.to_chained(&shifted(1.0), &mut zp).unwrap();
    form.to_chained(&shifted(-1.0), &mut zm).unwrap();
    form.to_chained(state, &mut z).unwrap();
    let fd: Vec<f64> = zp
        .iter()
        .zip(&zm)
        .map(|(a, b)| (a - b) / (2.0 * h))
        .collect();
    let u = form.inputs_to_chained(state, inputs).unwrap();
    let mut want = vec![0.0; n];
    chained_rates(&z, u, &mut want);
    assert!(close(&fd, &want, 1e-6), "{state:?}: {fd:?} vs {want:?}");
    let mut back = vec![0.0; n];
    form.to_state(&z, &mut back).unwrap();
    assert!(close(&back, state, 1e-10), "{back:?} vs {state:?}");
    let again = form.inputs_to_physical(state, u).unwrap();
    assert!(close(&again, &inputs, 1e-10), "{again:?} vs {inputs:?}");
}

fn unicycle_rates(s: &[f64], [v, w]: [f64; 2], out: &mut [f64]) {
    out.copy_from_slice(&[v * s[2].cos(), v * s[2].sin(), w]);
}

#[test]
fn unicycle_and_car_follow_the_chained_system() {
    let mut r = rng(1);
    let l = 2.5;
    let car = Car::unlimited(l).unwrap();
    let car_rates = |s: &[f64], [v, pd]: [f64; 2], out: &mut [f64]| {
        out.copy_from_slice(&[v * s[2].cos(), v * s[2].sin(), v * s[3].tan() / l, pd]);
    };
    for _ in 0..200 {
        let (x, y) = (r.gen_range(-5.0..5.0), r.gen_range(-5.0..5.0));
        let th = r.gen_range(-1.3..1.3);
        let inputs = [r.gen_range(-2.0..2.0), r.gen_range(-1.0..1.0)];
        check_chained_form(&Unicycle, &[x, y, th], inputs, &unicycle_rates);
        let phi = r.gen_range(-1.2..1.2);
        check_chained_form(&car, &[x, y, th, phi], inputs, &car_rates);
    }
    // Hand-derived: heading π/4 gives z₂ = 1; the car with φ = π/4 at θ = 0 has z₂ = 1/L.
    let mut z = [0.0; 4];
    Unicycle
        .to_chained(&[1.0, 2.0, PI / 4.0], &mut z[..3])
        .unwrap();
    assert!(close(&z[..3], &[1.0, 1.0, 2.0], 1e-15));
    car.to_chained(&[1.0, 2.0, 0.0, PI / 4.0], &mut z).unwrap();
    assert!(close(&z, &[1.0, 1.0 / l, 0.0, 2.0], 1e-15));
}

#[test]
fn trailers_follow_the_chained_system_for_several_n() {
    let mut r = rng(2);
    for n in 0..=5 {
        let hitches: Vec<f64> = (0..n).map(|_| r.gen_range(0.5..2.0)).collect();
        let model = TractorTrailer::new(hitches.clone(), 0.4, 0.2).unwrap();
        let form = OnAxleTrailers::of(&model).unwrap();
        let rates = |s: &[f64], [v, w]: [f64; 2], out: &mut [f64]| {
            let mut speeds = vec![0.0; n + 1];
            model.rates(s, v, w, out, &mut speeds).unwrap();
        };
        for _ in 0..50 {
            let mut state: Vec<f64> = vec![r.gen_range(-3.0..3.0), r.gen_range(-3.0..3.0)];
            let mut th = r.gen_range(-1.0..1.0);
            state.push(th);
            for _ in 0..n {
                th += r.gen_range(-0.6..0.6);
                state.push(th);
            }
            if state[n + 2].abs() < 1.3 {
                let inputs = [r.gen_range(-2.0..2.0), r.gen_range(-1.0..1.0)];
                check_chained_form(&form, &state, inputs, &rates);
            }
        }
    }
}

#[test]
fn zero_and_one_trailer_reduce_to_unicycle_and_car() {
    let mut r = rng(3);
    let d = 1.7;
    let one = OnAxleTrailers::new(&[d]).unwrap();
    let car = Car::unlimited(d).unwrap();
    let zero = OnAxleTrailers::new(&[]).unwrap();
    for _ in 0..100 {
        let (x, y, t0, t1) = (
            r.gen_range(-3.0..3.0),
            r.gen_range(-3.0..3.0),
            r.gen_range(-1.2..1.2),
            r.gen_range(-1.2..1.2),
        );
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        zero.to_chained(&[x, y, t0], &mut a[..3]).unwrap();
        Unicycle.to_chained(&[x, y, t0], &mut b[..3]).unwrap();
        assert!(close(&a[..3], &b[..3], 1e-14));
        if (t0 - t1).abs() < 1.4 {
            // The trailer's axle is the car's rear axle; θ₀ − θ₁ its steering angle.
            one.to_chained(&[x, y, t0, t1], &mut a).unwrap();
            let rear = [x - d * t1.cos(), y - d * t1.sin(), t1, t0 - t1];
            car.to_chained(&rear, &mut b).unwrap();
            assert!(close(&a, &b, 1e-12), "{a:?} vs {b:?}");
        }
    }
}

#[test]
fn chained_forms_refuse_singular_and_bad_input() {
    let mut z = [0.0; 4];
    let singular = |r: ricon::Result<()>| matches!(r, Err(Error::Singular { .. }));
    assert!(singular(
        Unicycle.to_chained(&[0.0, 0.0, FRAC_PI_2], &mut z[..3])
    ));
    assert!(singular(Unicycle.to_chained(&[0.0, 0.0, 3.0], &mut z[..3])));
    let car = Car::unlimited(1.0).unwrap();
    assert!(singular(car.to_chained(&[0.0, 0.0, 0.1, 1.6], &mut z)));
    let two = OnAxleTrailers::new(&[1.0, 1.0]).unwrap();
    let mut z5 = [0.0; 5];
    assert!(singular(
        two.to_chained(&[0.0, 0.0, 1.0, -0.7, -0.5], &mut z5)
    ));
    assert!(matches!(
        Unicycle.to_chained(&[0.0, f64::NAN, 0.0], &mut z[..3]),
        Err(Error::NonFinite { index: 1, .. })
    ));
    assert!(matches!(
        Unicycle.to_chained(&[0.0, 0.0], &mut z[..3]),
        Err(Error::Shape { .. })
    ));
    assert!(matches!(
        Car::unlimited(0.0),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(matches!(
        OnAxleTrailers::new(&[1.0, -2.0]),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(matches!(
        OnAxleTrailers::new(&[1.0; MAX_TRAILERS + 1]),
        Err(Error::InvalidArgument { .. })
    ));
}

// ---------------------------------------------------------------- steering

/// RK4 of the chained system under the path's own inputs, stage by stage (`stage` s each), with
/// the path's closed-form state compared at every stage end.
fn integrate_path(path: &ChainedPath, z0: &[f64], stage: f64) -> Vec<f64> {
    let mut z = z0.to_vec();
    let mut exact = vec![0.0; z0.len()];
    let stages = (path.duration() / stage).round() as usize;
    for i in 0..stages {
        let (t0, t1) = (i as f64 * stage, (i + 1) as f64 * stage);
        let f = |t: f64, z: &[f64], out: &mut [f64]| {
            chained_rates(
                z,
                path.inputs(t.clamp(t0 + 1e-12, t1 - 1e-12)).unwrap(),
                out,
            )
        };
        rk4(f, &mut z, t0, t1, 4000);
        path.state(t1, &mut exact).unwrap();
        assert!(close(&z, &exact, 1e-9), "stage {i}: {z:?} vs {exact:?}");
    }
    z
}

#[test]
fn one_sinusoid_period_moves_z3_by_pi_a_b_over_omega_squared() {
    for (a, b, omega) in [(1.0, 1.0, 1.0), (0.7, -1.3, 2.5), (2.0, 0.4, 0.3)] {
        let period = 2.0 * PI / omega;
        let want = PI * a * b / (omega * omega);
        let mut z = [0.0; 3];
        let f = |t: f64, z: &[f64], out: &mut [f64]| {
            chained_rates(z, [a * (omega * t).sin(), b * (omega * t).cos()], out)
        };
        rk4(f, &mut z, 0.0, period, 20_000);
        assert!((z[2] - want).abs() < 1e-10 * (1.0 + want.abs()), "{z:?}");
        assert!(z[0].abs() < 1e-10 && z[1].abs() < 1e-10);
        let path = sinusoid_inputs(&[0.0; 3], [a, b], omega, 1, period).unwrap();
        let mut exact = [0.0; 3];
        path.state(period, &mut exact).unwrap();
        assert!(close(&exact, &z, 1e-10), "{exact:?} vs {z:?}");
    }
}

#[test]
fn sinusoids_and_polynomials_steer_to_the_goal() {
    let mut r = rng(4);
    for n in 2..=6 {
        for _ in 0..5 {
            let z0: Vec<f64> = (0..n).map(|_| r.gen_range(-1.0..1.0)).collect();
            let mut z1: Vec<f64> = (0..n).map(|_| r.gen_range(-1.0..1.0)).collect();
            // A short z₁ travel needs huge u₂ (z_n moves as u₂·Δz₁ⁿ⁻²): keep it ≥ 1.
            z1[0] = z0[0] + r.gen_range(1.0..2.0);
            let path = steer_sinusoids(&z0, &z1, 1.0, 4.0).unwrap();
            assert!((path.duration() - (n - 1) as f64).abs() < 1e-12);
            let end = integrate_path(&path, &z0, 1.0);
            assert!(
                close(&end, &z1, 1e-8),
                "sinusoids n = {n}: {end:?} vs {z1:?}"
            );
            let path = steer_polynomial(&z0, &z1, 2.0).unwrap();
            let end = integrate_path(&path, &z0, 2.0);
            assert!(
                close(&end, &z1, 1e-8),
                "polynomial n = {n}: {end:?} vs {z1:?}"
            );
            let mut start = vec![0.0; n];
            path.state(0.0, &mut start).unwrap();
            assert!(close(&start, &z0, 1e-14));
        }
    }
}

#[test]
fn steering_refuses_bad_requests() {
    let z = [0.0, 0.0, 0.0];
    let invalid = |r: ricon::Result<ChainedPath>| matches!(r, Err(Error::InvalidArgument { .. }));
    assert!(invalid(steer_polynomial(&z, &[0.0, 1.0, 1.0], 1.0)));
    assert!(invalid(steer_sinusoids(&z, &[1.0, 1.0, 1.0], -1.0, 1.0)));
    assert!(invalid(steer_sinusoids(&z, &[1.0, 1.0, 1.0], 1.0, 0.0)));
    assert!(matches!(
        steer_sinusoids(&z, &[1.0, f64::INFINITY, 1.0], 1.0, 1.0),
        Err(Error::NonFinite { index: 1, .. })
    ));
    assert!(matches!(
        steer_polynomial(&z, &[1.0, 1.0], 1.0),
        Err(Error::Shape { .. })
    ));
    let path = steer_polynomial(&z, &[1.0, 1.0, 1.0], 1.0).unwrap();
    assert!(matches!(
        path.inputs(1.5),
        Err(Error::InvalidArgument { .. })
    ));
}

// ---------------------------------------------------------------- Dubins and Reeds–Shepp

/// The end pose of driving the segments, by RK4 of ẋ = cos θ, ẏ = sin θ, θ̇ = κ in signed arc
/// length (independent of the closed-form arcs of the planners).
fn drive(start: [f64; 3], path: &SegmentPath) -> [f64; 3] {
    let mut p = start.to_vec();
    for seg in path.segments() {
        let kappa = seg.steer.sign() / path.radius();
        let f = |_: f64, q: &[f64], out: &mut [f64]| {
            out.copy_from_slice(&[q[2].cos(), q[2].sin(), kappa]);
        };
        rk4(f, &mut p, 0.0, seg.length, 2000);
    }
    [p[0], p[1], p[2]]
}

fn same_pose(a: [f64; 3], b: &[f64], tol: f64) -> bool {
    let dth = (a[2] - b[2] + PI).rem_euclid(2.0 * PI) - PI;
    (a[0] - b[0]).abs() < tol && (a[1] - b[1]).abs() < tol && dth.abs() < tol
}

fn random_pose(r: &mut ChaCha8Rng) -> [f64; 3] {
    [
        r.gen_range(-6.0..6.0),
        r.gen_range(-6.0..6.0),
        r.gen_range(-PI..PI),
    ]
}

/// Shkel & Lumelsky's closed forms of the six Dubins words in the chord frame (a derivation
/// separate from the planner's circle-centre one), each kept only if it reaches the goal.
fn dubins_brute_force(start: [f64; 3], goal: [f64; 3], r: f64) -> f64 {
    use Steer::*;
    let m = |a: f64| a.rem_euclid(2.0 * PI);
    let (dx, dy) = (goal[0] - start[0], goal[1] - start[1]);
    let d = dx.hypot(dy) / r;
    let chord = dy.atan2(dx);
    let (a, b) = (m(start[2] - chord), m(goal[2] - chord));
    let (sa, ca, sb, cb) = (a.sin(), a.cos(), b.sin(), b.cos());
    let cab = (a - b).cos();
    let mut words: Vec<([Steer; 3], [f64; 3])> = Vec::new();
    let p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb);
    let tmp = (cb - ca).atan2(d + sa - sb);
    words.push((
        [Left, Straight, Left],
        [m(-a + tmp), p2.max(0.0).sqrt(), m(b - tmp)],
    ));
    let p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa);
    let tmp = (ca - cb).atan2(d - sa + sb);
    words.push((
        [Right, Straight, Right],
        [m(a - tmp), p2.max(0.0).sqrt(), m(tmp - b)],
    ));
    let p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb);
    if p2 >= 0.0 {
        let p = p2.sqrt();
        let tmp = (-ca - cb).atan2(d + sa + sb) - (-2.0f64).atan2(p);
        words.push(([Left, Straight, Right], [m(-a + tmp), p, m(-b + tmp)]));
    }
    let p2 = d * d - 2.0 + 2.0 * cab - 2.0 * d * (sa + sb);
    if p2 >= 0.0 {
        let p = p2.sqrt();
        let tmp = (ca + cb).atan2(d - sa - sb) - 2.0f64.atan2(p);
        words.push(([Right, Straight, Left], [m(a - tmp), p, m(b - tmp)]));
    }
    let c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0;
    if c.abs() <= 1.0 {
        let p = m(2.0 * PI - c.acos());
        let t = m(a - (ca - cb).atan2(d - sa + sb) + p / 2.0);
        words.push(([Right, Left, Right], [t, p, m(a - b - t + p)]));
    }
    let c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0;
    if c.abs() <= 1.0 {
        let p = m(2.0 * PI - c.acos());
        let t = m(-a - (ca - cb).atan2(d + sa - sb) + p / 2.0);
        words.push(([Left, Right, Left], [t, p, m(b - a - t + p)]));
    }
    words
        .iter()
        .filter_map(|(steers, l)| {
            let mut p = start;
            for (s, li) in steers.iter().zip(l) {
                let kappa = s.sign() / r;
                let f = |_: f64, q: &[f64], out: &mut [f64]| {
                    out.copy_from_slice(&[q[2].cos(), q[2].sin(), kappa]);
                };
                let mut q = p.to_vec();
                rk4(f, &mut q, 0.0, li * r, 2000);
                p = [q[0], q[1], q[2]];
            }
            same_pose(p, &goal, 1e-8).then(|| r * (l[0] + l[1] + l[2]))
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn dubins_and_reeds_shepp_reach_the_goal_and_order_their_lengths() {
    let mut r = rng(5);
    for i in 0..400 {
        let (start, goal) = (random_pose(&mut r), random_pose(&mut r));
        let radius = r.gen_range(0.2..3.0);
        let d = dubins(&start, &goal, radius).unwrap();
        let rs = reeds_shepp(&start, &goal, radius).unwrap();
        for (name, path) in [("Dubins", &d.path), ("Reeds–Shepp", &rs)] {
            let end = drive(start, path);
            assert!(
                same_pose(end, &goal, 1e-9),
                "{i} {name} {}: {end:?} vs {goal:?}",
                path.word(true)
            );
            assert!(same_pose(path.end(), &goal, 1e-9));
        }
        assert!(d.path.segments().iter().all(|s| s.length >= 0.0));
        let word: String = d
            .word
            .steers()
            .iter()
            .map(|s| format!("{s:?}")[..1].to_string())
            .collect();
        assert_eq!(word, d.path.word(false));
        let euclid = (goal[0] - start[0]).hypot(goal[1] - start[1]);
        assert!(d.path.length() >= rs.length() - 1e-9, "{i}");
        assert!(rs.length() >= euclid - 1e-9, "{i}");
        // Reeds–Shepp paths reversed are paths of the reversed query.
        let back = reeds_shepp(&goal, &start, radius).unwrap();
        assert!((back.length() - rs.length()).abs() < 1e-9, "{i}");
        // Every candidate the formulas admit is a path to the goal.
        reeds_shepp_candidates(&start, &goal, radius, |p| {
            let end = drive(start, p);
            assert!(
                same_pose(end, &goal, 1e-9),
                "{i} {}: {end:?} vs {goal:?}",
                p.word(true)
            );
            assert!(p.length() >= rs.length() - 1e-12);
        })
        .unwrap();
        if i < 60 {
            let brute = dubins_brute_force(start, goal, radius);
            assert!(
                (brute - d.path.length()).abs() < 1e-8,
                "{i}: {brute} vs {}",
                d.path.length()
            );
        }
    }
}

#[test]
fn dubins_and_reeds_shepp_hand_cases() {
    let start = [1.0, 2.0, 0.3];
    let goal = [1.0 + 5.0 * 0.3f64.cos(), 2.0 + 5.0 * 0.3f64.sin(), 0.3];
    assert!((dubins(&start, &goal, 1.0).unwrap().path.length() - 5.0).abs() < 1e-12);
    assert!((reeds_shepp(&start, &goal, 1.0).unwrap().length() - 5.0).abs() < 1e-12);
    // A quarter turn to the left at radius r: length r·π/2, one arc.
    let r = 1.7;
    let quarter = [r, r, FRAC_PI_2];
    let d = dubins(&[0.0; 3], &quarter, r).unwrap();
    assert!((d.path.length() - r * FRAC_PI_2).abs() < 1e-12);
    assert!((reeds_shepp(&[0.0; 3], &quarter, r).unwrap().length() - r * FRAC_PI_2).abs() < 1e-12);
    // Straight backwards: Reeds–Shepp reverses 3 m.
    let back = reeds_shepp(&[0.0; 3], &[-3.0, 0.0, 0.0], 1.0).unwrap();
    assert!((back.length() - 3.0).abs() < 1e-12 && back.end()[0] < -2.9);
    // Poses along the path are sampled into a caller buffer.
    let s = [0.0, 0.5 * d.path.length(), d.path.length()];
    let mut poses = [0.0; 9];
    d.path.poses(&s, &mut poses).unwrap();
    let mid = [
        r * (FRAC_PI_2 / 2.0).sin(),
        r * (1.0 - (FRAC_PI_2 / 2.0).cos()),
        FRAC_PI_2 / 2.0,
    ];
    assert!(close(&poses[3..6], &mid, 1e-12), "{poses:?}");
    assert!(matches!(
        dubins(&[0.0; 3], &quarter, 0.0),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(matches!(
        reeds_shepp(&[0.0, f64::NAN, 0.0], &quarter, 1.0),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        dubins(&[0.0; 2], &quarter, 1.0),
        Err(Error::Shape { .. })
    ));
}

// ---------------------------------------------------------------- cubic spirals

/// The end pose of the path by RK4 of ẋ = cos θ, ẏ = sin θ, θ̇ = κ(s) piece by piece, the
/// curvature being the only thing taken from the path.
fn integrate_curvature(path: &SpiralPath) -> [f64; 3] {
    let mut p = path.pieces()[0].start.to_vec();
    let mut s0 = 0.0;
    for piece in path.pieces() {
        let f = |s: f64, q: &[f64], out: &mut [f64]| {
            out.copy_from_slice(&[q[2].cos(), q[2].sin(), path.curvature(s)]);
        };
        rk4(f, &mut p, s0, s0 + piece.length, 4000);
        s0 += piece.length;
    }
    [p[0], p[1], p[2]]
}

#[test]
fn symmetric_postures_are_joined_by_one_spiral() {
    let mut r = rng(6);
    for _ in 0..200 {
        let p1 = random_pose(&mut r);
        let (alpha, d) = (r.gen_range(-4.5..4.5), r.gen_range(0.1..5.0));
        let dir = p1[2] + alpha / 2.0;
        let p2 = [p1[0] + d * dir.cos(), p1[1] + d * dir.sin(), p1[2] + alpha];
        let path = cubic_spiral(&p1, &p2).unwrap();
        assert_eq!(path.pieces().len(), 1);
        let len = path.length();
        assert!(path.curvature(0.0).abs() < 1e-15 && path.curvature(len).abs() < 1e-12);
        let end = integrate_curvature(&path);
        assert!(same_pose(end, &p2, 1e-9), "{end:?} vs {p2:?}");
        assert!(same_pose(path.pose(len), &p2, 1e-9));
        let one = symmetric_spiral(&p1, &p2).unwrap();
        assert!((one.deflection - alpha).abs() < 1e-9 && (one.length - len).abs() < 1e-12);
        // dκ/ds is the derivative of κ.
        let (s, h) = (0.37 * len, 1e-6 * len);
        let fd = (path.curvature(s + h) - path.curvature(s - h)) / (2.0 * h);
        assert!((fd - path.curvature_rate(s)).abs() < 1e-6 * (1.0 + fd.abs()));
    }
    // Straight ahead is a spiral of zero deflection: a line.
    let line = symmetric_spiral(&[0.0, 0.0, 0.0], &[2.0, 0.0, 0.0]).unwrap();
    assert!(line.deflection == 0.0 && (line.length - 2.0).abs() < 1e-15);
}

#[test]
fn other_postures_are_split_into_two_symmetric_spirals() {
    let mut r = rng(7);
    for _ in 0..200 {
        let p1 = random_pose(&mut r);
        let (dir, d) = (r.gen_range(-PI..PI), r.gen_range(0.1..5.0));
        let p2 = [
            p1[0] + d * dir.cos(),
            p1[1] + d * dir.sin(),
            dir + r.gen_range(-1.2..1.2),
        ];
        let p1 = [p1[0], p1[1], dir + r.gen_range(-1.2..1.2)];
        let path = cubic_spiral(&p1, &p2).unwrap();
        assert_eq!(path.pieces().len(), 2);
        let end = integrate_curvature(&path);
        assert!(same_pose(end, &p2, 1e-9), "{end:?} vs {p2:?}");
        // Both halves are symmetric; the curvature is continuous (zero) at the join.
        let (a, b) = (path.pieces()[0], path.pieces()[1]);
        assert!(same_pose(a.pose(a.length), &b.start, 1e-9));
        let j = a.length;
        let eps = 1e-9;
        let jump = (path.curvature(j - eps) - path.curvature(j + eps)).abs();
        let slopes = path.curvature_rate(j - eps).abs() + path.curvature_rate(j + eps).abs();
        assert!(path.curvature(j).abs() < 1e-9 && jump <= 1.01 * slopes * eps + 1e-12);
        assert!(symmetric_spiral(&a.start, &b.start).is_ok());
        assert!(matches!(
            symmetric_spiral(&p1, &p2),
            Err(Error::InvalidArgument { .. })
        ));
        let s = [0.0, 0.5 * j, j, path.length()];
        let (mut poses, mut kappa) = ([0.0; 12], [0.0; 4]);
        path.poses(&s, &mut poses).unwrap();
        path.curvatures(&s, &mut kappa).unwrap();
        assert!(same_pose([poses[9], poses[10], poses[11]], &p2, 1e-9));
        assert!(kappa[0].abs() < 1e-15 && kappa[3].abs() < 1e-12);
    }
    assert!(matches!(
        cubic_spiral(&[1.0, 1.0, 0.0], &[1.0, 1.0, 1.0]),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(matches!(
        cubic_spiral(&[1.0, 1.0, f64::NAN], &[2.0, 1.0, 1.0]),
        Err(Error::NonFinite { index: 2, .. })
    ));
}
