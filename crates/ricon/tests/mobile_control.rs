//! Mobile-robot control in closed loop against independent references: Lyapunov functions
//! recomputed from the recorded errors, the linearisation of Kanayama's loop by finite
//! differences, path errors measured from the simulated poses and the path's own geometry, the
//! backstepping velocity error against the exponential e^(−K₄t), and bad input as typed errors.

use std::f64::consts::{FRAC_PI_2, PI};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use ricon::mobile::control::*;
use ricon::mobile::planning::{cubic_spiral, OnAxleTrailers};
use ricon::mobile::sim::*;
use ricon::mobile::{DifferentialDriveDynamics, TractorTrailer};
use ricon::Error;

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

/// A circle of radius v/ω about (0, v/ω) traversed from the origin heading along x, sampled at
/// K steps of dt: poses, speeds and turn rates.
fn circle_reference(v: f64, omega: f64, steps: usize, dt: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let r = v / omega;
    let pose = (0..steps)
        .flat_map(|k| {
            let th = omega * k as f64 * dt;
            [r * th.sin(), r * (1.0 - th.cos()), th]
        })
        .collect();
    (pose, vec![v; steps], vec![omega; steps])
}

fn reference<'a>(pose: &'a [f64], v: &'a [f64], omega: &'a [f64]) -> MobileReference<'a> {
    MobileReference {
        pose,
        v,
        omega,
        accel: None,
    }
}

/// Most of a circle of radius `r` about the origin, counter-clockwise from the angle −0.5 rad to
/// 2π − 0.5 rad (one lap less 0.5 rad, so that no two parts of the path coincide).
fn circle_path(r: f64, samples: usize) -> SampledPath {
    SampledPath::from_fn((2.0 * PI - 0.5) * r, samples, |s| {
        let a = s / r - 0.5;
        ([r * a.cos(), r * a.sin(), a + FRAC_PI_2], 1.0 / r)
    })
    .unwrap()
}

fn tail_max(values: &[f64], stride: usize, index: usize, from: usize) -> f64 {
    values
        .chunks(stride)
        .skip(from)
        .map(|row| row[index].abs())
        .fold(0.0, f64::max)
}

// ---------------------------------------------------------------- Kanayama

#[test]
fn kanayama_lyapunov_never_increases_and_the_error_converges() {
    let (dt, steps) = (1e-3, 15_000);
    let (pose, v, omega) = circle_reference(1.0, 0.5, steps, dt);
    let mut r = rng(11);
    for run in 0..25 {
        let mut c = Kanayama::new(2.0, 4.0, 4.0).unwrap();
        let p0 = [
            r.gen_range(-1.0..1.0),
            r.gen_range(-1.0..1.0),
            r.gen_range(-2.5..2.5),
        ];
        let res = simulate_unicycle(&mut c, &reference(&pose, &v, &omega), &p0, dt).unwrap();
        for (k, e) in res.error.chunks(3).enumerate() {
            let own = 0.5 * (e[0] * e[0] + e[1] * e[1]) + (1.0 - e[2].cos()) / 4.0;
            assert!((own - res.lyapunov[k]).abs() < 1e-14, "run {run}, step {k}");
        }
        for (k, w) in res.lyapunov.windows(2).enumerate() {
            assert!(w[1] <= w[0] + 1e-12, "run {run}: V rose at step {k}: {w:?}");
        }
        let last = &res.error[3 * (steps - 1)..];
        assert!(
            last.iter().all(|e| e.abs() < 1e-4),
            "run {run} from {p0:?}: final error {last:?}"
        );
    }
}

/// The closed-loop error rates ė for the error `e` under the controller's commands.
fn error_rates(c: &mut Kanayama, e: [f64; 3], v_r: f64) -> [f64; 3] {
    // Reference at the origin heading along x; the robot placed so that its error is e.
    let th = -e[2];
    let (s, co) = th.sin_cos();
    let pose = [-(co * e[0] - s * e[1]), -(s * e[0] + co * e[1]), th];
    let mut u = [0.0; 2];
    c.step(0.0, &pose, &RefPoint::new([0.0; 3], v_r, 0.0), &mut u)
        .unwrap();
    let [v, w] = u;
    [
        w * e[1] - v + v_r * e[2].cos(),
        -w * e[0] + v_r * e[2].sin(),
        -w,
    ]
}

#[test]
fn critical_damping_rule_gives_a_double_real_root() {
    for (kx, ky, v_r) in [(2.0, 4.0, 1.0), (1.0, 9.0, 0.5), (3.0, 2.0, 2.0)] {
        for (critical, mut c) in [
            (true, Kanayama::critically_damped(kx, ky).unwrap()),
            (false, Kanayama::new(kx, ky, ky.sqrt()).unwrap()),
        ] {
            let h = 1e-6;
            let mut jac = [[0.0; 3]; 3];
            for j in 0..3 {
                let (mut ep, mut em) = ([0.0; 3], [0.0; 3]);
                ep[j] = h;
                em[j] = -h;
                let (fp, fm) = (error_rates(&mut c, ep, v_r), error_rates(&mut c, em, v_r));
                for i in 0..3 {
                    jac[i][j] = (fp[i] - fm[i]) / (2.0 * h);
                }
            }
            // e_x decouples at ω_r = 0; its root is −K_x.
            assert!(jac[1][0].abs() < 1e-8 && jac[2][0].abs() < 1e-8);
            assert!((jac[0][0] + kx).abs() < 1e-8);
            let (tr, det) = (
                jac[1][1] + jac[2][2],
                jac[1][1] * jac[2][2] - jac[1][2] * jac[2][1],
            );
            let disc = tr * tr - 4.0 * det;
            if critical {
                assert!(disc.abs() < 1e-6 * tr * tr, "discriminant {disc}");
                // The double root −v_r√K_y.
                assert!((0.5 * tr + v_r * ky.sqrt()).abs() < 1e-7);
            } else {
                assert!(disc < -1e-3, "K_θ = √K_y is underdamped");
            }
        }
    }
    assert_eq!(
        Kanayama::critically_damped(2.0, 4.0).unwrap().gains(),
        [2.0, 4.0, 4.0]
    );
}

#[test]
fn limiter_bounds_speeds_and_their_rates_in_closed_loop() {
    let dt = 1e-3;
    let (pose, v, omega) = circle_reference(1.0, 0.5, 8000, dt);
    let limiter = Limiter::new(1.5, 1.0, 2.0, 3.0, dt).unwrap();
    let mut c = Kanayama::new(2.0, 4.0, 4.0).unwrap().with_limiter(limiter);
    let res =
        simulate_unicycle(&mut c, &reference(&pose, &v, &omega), &[-1.0, 0.5, 1.0], dt).unwrap();
    let u: Vec<&[f64]> = res.input.chunks(2).collect();
    assert!(u.iter().all(|u| u[0].abs() <= 1.5 && u[1].abs() <= 1.0));
    for w in u.windows(2) {
        assert!((w[1][0] - w[0][0]).abs() <= 2.0 * dt + 1e-12);
        assert!((w[1][1] - w[0][1]).abs() <= 3.0 * dt + 1e-12);
    }
    assert!(
        u.iter().any(|u| u[1].abs() == 1.0),
        "the limit should be active"
    );
    let last = &res.error[res.error.len() - 3..];
    assert!(last.iter().all(|e| e.abs() < 1e-3), "{last:?}");
}

// ---------------------------------------------------------------- posture

#[test]
fn polar_law_reaches_the_goal_from_seeded_starts() {
    let mut r = rng(5);
    let dt = 1e-3;
    for run in 0..30 {
        let goal = [
            r.gen_range(-2.0..2.0),
            r.gen_range(-2.0..2.0),
            r.gen_range(-3.0..3.0),
        ];
        let start = [
            r.gen_range(-3.0..3.0),
            r.gen_range(-3.0..3.0),
            r.gen_range(-3.0..3.0),
        ];
        let steps = 25_000;
        let pose = goal.repeat(steps);
        let zeros = vec![0.0; steps];
        let mut c = PolarPosture::new(1.0, 3.0, 2.0, 1e-5).unwrap();
        let res = simulate_unicycle(&mut c, &reference(&pose, &zeros, &zeros), &start, dt).unwrap();
        let end = &res.state[3 * (steps - 1)..];
        let dist = (end[0] - goal[0]).hypot(end[1] - goal[1]);
        assert!(dist < 1e-4, "run {run}: {start:?} → {goal:?} ended {end:?}");
        assert!(
            wrap(end[2] - goal[2]).abs() < 1e-3,
            "run {run}: heading {end:?}"
        );
    }
}

#[test]
fn polar_law_is_finite_at_zero_bearing() {
    // Heading straight at the goal: α = 0, β = −π/2, so v = k_ρρ and ω = k_ρk_ββ by hand.
    let mut c = PolarPosture::new(1.5, 3.0, 2.0, 1e-6).unwrap();
    let mut u = [0.0; 2];
    let goal = RefPoint::new([2.0, 0.0, FRAC_PI_2], 0.0, 0.0);
    c.step(0.0, &[0.0; 3], &goal, &mut u).unwrap();
    assert!((u[0] - 3.0).abs() < 1e-15 && (u[1] + 1.5 * 2.0 * FRAC_PI_2).abs() < 1e-14);
    let v = 0.5 * (4.0 + 2.0 * FRAC_PI_2 * FRAC_PI_2);
    assert!((c.lyapunov().unwrap() - v).abs() < 1e-14);
}

// ---------------------------------------------------------------- car path following

#[test]
fn samson_laws_on_a_straight_path_by_hand() {
    // κ = 0: the nonlinear law's c = −k₂d·sinc θ̃ − k₃θ̃ (at θ̃ = 0 exactly, −k₂d); the chained
    // law's c = cos³θ̃ (−k₂d − k₃ tan θ̃).
    let car = Car::new(2.0, 1.2).unwrap();
    let line = SampledPath::new(&[0.0, 0.0, 0.0, 10.0, 0.0, 0.0], &[0.0; 2]).unwrap();
    let (k2, k3, d) = (0.5, 1.2, 0.3);
    for heading in [0.0f64, 0.2] {
        let pose = [4.0, d, heading];
        let mut nl = Samson::new(car, line.clone(), SamsonLaw::Nonlinear { k2, k3 }).unwrap();
        let sinc = if heading == 0.0 {
            1.0
        } else {
            heading.sin() / heading
        };
        let want = -k2 * d * sinc - k3 * heading;
        let phi = nl.step(&pose, 1.0).unwrap();
        assert!((phi.tan() / 2.0 - want).abs() < 1e-14, "{heading}");
        let mut ch = Samson::new(car, line.clone(), SamsonLaw::Chained { k2, k3 }).unwrap();
        let want = heading.cos().powi(3) * (-k2 * d - k3 * heading.tan());
        let phi = ch.step(&pose, 1.0).unwrap();
        assert!((phi.tan() / 2.0 - want).abs() < 1e-14, "{heading}");
    }
}

#[test]
fn samson_turns_at_v_kappa_on_the_path() {
    let car = Car::new(2.5, 0.6).unwrap();
    let spiral = cubic_spiral(&[0.0, 0.0, 0.0], &[6.0, 3.0, 0.9]).unwrap();
    let path = SampledPath::from_fn(spiral.length(), 400, |s| {
        (spiral.pose(s), spiral.curvature(s))
    })
    .unwrap();
    for law in [
        SamsonLaw::Chained { k2: 1.0, k3: 2.0 },
        SamsonLaw::Nonlinear { k2: 1.0, k3: 2.0 },
    ] {
        let mut f = Samson::new(car, path.clone(), law).unwrap();
        for i in [1, 50, 123, 200, 333] {
            let s = spiral.length() * i as f64 / 399.0;
            let (pose, kappa) = (spiral.pose(s), spiral.curvature(s));
            let v = 2.0;
            let phi = f.step(&pose, v).unwrap();
            let omega = v * phi.tan() / car.wheelbase;
            assert!(
                (omega - v * kappa).abs() < 1e-9,
                "{law:?} at s = {s}: {omega} vs {}",
                v * kappa
            );
            let [_, d, th] = f.path_error();
            assert!(d.abs() < 1e-9 && th.abs() < 1e-9);
        }
    }
}

#[test]
fn samson_converges_to_a_circle_and_its_lyapunov_function_falls() {
    let car = Car::new(2.5, 0.6).unwrap();
    let path = circle_path(10.0, 4000);
    for law in [
        SamsonLaw::Chained { k2: 0.25, k3: 1.0 },
        SamsonLaw::Nonlinear { k2: 0.25, k3: 1.0 },
    ] {
        let mut f = Samson::new(car, path.clone(), law).unwrap();
        let res = simulate_car(
            &mut f,
            &car,
            3.0,
            &[11.0, 0.0, FRAC_PI_2 + 0.3],
            15_000,
            1e-3,
        )
        .unwrap();
        // The rear axle's distance from the circle, measured from the poses.
        let dist: Vec<f64> = res
            .state
            .chunks(3)
            .map(|p| p[0].hypot(p[1]) - 10.0)
            .collect();
        assert!(
            dist[dist.len() - 1].abs() < 1e-3,
            "{law:?}: {}",
            dist[dist.len() - 1]
        );
        for (e, d) in res.error.chunks(3).zip(&dist) {
            assert!((e[1] + d).abs() < 1e-4, "lateral {} vs {}", e[1], -d);
        }
        if let SamsonLaw::Nonlinear { k2, .. } = law {
            let v: Vec<f64> = res
                .error
                .chunks(3)
                .map(|e| 0.5 * k2 * e[1] * e[1] + 0.5 * e[2] * e[2])
                .collect();
            assert!(v.windows(2).all(|w| w[1] <= w[0] + 1e-9));
        }
    }
}

#[test]
fn pure_pursuit_and_stanley_follow_a_circle() {
    let car = Car::new(2.5, 0.6).unwrap();
    let (r, steps, dt) = (10.0, 20_000, 1e-3);
    let speed = 2.0;
    let path = circle_path(r, 4000);
    let start = [9.0, -1.0, FRAC_PI_2 - 0.2];
    let mut pp = PurePursuit::new(car, path.clone(), 3.0).unwrap();
    let res = simulate_car(&mut pp, &car, speed, &start, steps, dt).unwrap();
    let rear: Vec<f64> = res.state.chunks(3).map(|p| p[0].hypot(p[1]) - r).collect();
    assert!(rear[..2000].iter().any(|d| d.abs() > 0.5));
    let late = rear[steps / 2..].iter().fold(0.0f64, |m, d| m.max(d.abs()));
    assert!(late < 0.02, "pure pursuit: rear-axle offset {late}");

    let mut st = Stanley::new(car, path, 2.0, 0.5).unwrap();
    let res = simulate_car(&mut st, &car, speed, &start, steps, dt).unwrap();
    let front: Vec<f64> = res
        .state
        .chunks(3)
        .map(|p| (p[0] + 2.5 * p[2].cos()).hypot(p[1] + 2.5 * p[2].sin()) - r)
        .collect();
    let late = front[steps / 2..]
        .iter()
        .fold(0.0f64, |m, d| m.max(d.abs()));
    assert!(late < 0.01, "Stanley: front-axle offset {late}");
    assert!(tail_max(&res.error, 3, 1, steps / 2) < 0.01);
}

// ---------------------------------------------------------------- tractor–trailer

#[test]
fn tractor_trailer_follows_a_circle_and_the_curvature_feedforward_matters() {
    let model = TractorTrailer::new(vec![1.0, 1.2], 0.3, 0.1).unwrap();
    let form = OnAxleTrailers::of(&model).unwrap();
    // Three quarters of a circle of radius 8 m about the origin, counter-clockwise from (8, 0).
    let r = 8.0;
    let circle = |s: f64| {
        let a = s / r;
        ([r * a.cos(), r * a.sin(), a + FRAC_PI_2], 1.0 / r)
    };
    let path = SampledPath::from_fn(1.5 * PI * r, 4000, circle).unwrap();
    // Every body along the tangent at (9, 0), the last axle 1 m outside the circle.
    let state0 = [9.0, 2.2, FRAC_PI_2, FRAC_PI_2, FRAC_PI_2];
    let steps = 30_000;
    let radial_error = |straight: bool| {
        let mut f = if straight {
            // Followed without its curvature: the same law against the tangent line only.
            let flat = SampledPath::from_fn(1.5 * PI * r, 4000, |s| (circle(s).0, 0.0)).unwrap();
            ChainedPathFollower::along(form.clone(), flat, 1.0, 0.8, 1.4).unwrap()
        } else {
            ChainedPathFollower::along(form.clone(), path.clone(), 1.0, 0.8, 1.4).unwrap()
        };
        let res = simulate_trailer(&mut f, &model, &state0, steps, 1e-3).unwrap();
        let end = &res.state[5 * (steps - 1)..];
        // The last axle's distance from the circle, from the state alone.
        let xn = end[0] - 1.0 * end[3].cos() - 1.2 * end[4].cos();
        let yn = end[1] - 1.0 * end[3].sin() - 1.2 * end[4].sin();
        xn.hypot(yn) - r
    };
    let with = radial_error(false);
    let without = radial_error(true);
    assert!(with.abs() < 1e-3, "last axle {with} m off the circle");
    assert!(
        without.abs() > 10.0 * with.abs(),
        "{without} without the feed-forward"
    );
}

#[test]
fn tractor_trailer_follows_a_line_and_reports_jackknife() {
    let model = TractorTrailer::new(vec![1.0, 0.8], 0.3, 0.1).unwrap();
    let form = OnAxleTrailers::of(&model).unwrap();
    let line = [1.0, -0.5, 0.3];
    let mut f = ChainedPathFollower::new(form.clone(), line, 1.0, 0.8, 1.4).unwrap();
    let (s, c) = 0.3f64.sin_cos();
    // 0.8 m to the left of the line, headings off it.
    let state0 = [1.0 - 0.8 * s, -0.5 + 0.8 * c, 0.5, 0.4, 0.3];
    let steps = 30_000;
    let res = simulate_trailer(&mut f, &model, &state0, steps, 1e-3).unwrap();
    let end = &res.state[5 * (steps - 1)..];
    // The last axle and every heading, in the line frame, measured from the state.
    let (xn, yn) = (
        end[0] - 1.0 * end[3].cos() - 0.8 * end[4].cos(),
        end[1] - 1.0 * end[3].sin() - 0.8 * end[4].sin(),
    );
    let lateral = -s * (xn - 1.0) + c * (yn + 0.5);
    assert!(lateral.abs() < 1e-4, "last axle {lateral} m from the line");
    assert!(
        end[2..].iter().all(|th| wrap(th - 0.3).abs() < 1e-4),
        "{end:?}"
    );
    assert!(res.error.chunks(3).all(|e| e[2] < 1.4));

    // A tight limit with a large offset: the turn-in jackknifes, reported with its time.
    let mut f = ChainedPathFollower::new(form, [0.0; 3], 1.0, 2.0, 0.4).unwrap();
    let err =
        simulate_trailer(&mut f, &model, &[0.0, 3.0, 0.0, 0.0, 0.0], 10_000, 1e-3).unwrap_err();
    match err {
        Error::Diverged { time, detail } => {
            assert!(
                time > 0.0 && detail.contains("jackknife"),
                "{time}: {detail}"
            )
        }
        other => panic!("expected a jackknife, got {other}"),
    }
    assert_eq!(jackknifed(&[0.0, 0.0, 0.2, 0.1, 1.0], 0.8), Some(2));
}

#[test]
fn tractor_trailer_is_stabilised_to_a_posture_by_the_sigma_process() {
    let goal: [f64; 3] = [2.0, 1.0, 0.4];
    let (s, c) = goal[2].sin_cos();
    // Rounding in zᵢ grows like z₁^(2−i) in the σ-process: the arrival tolerance grows with n.
    for (hitches, tol) in [(vec![0.8], 1e-4), (vec![1.0, 0.7], 1e-3)] {
        let model = TractorTrailer::new(hitches.clone(), 0.3, 0.1).unwrap();
        let form = OnAxleTrailers::of(&model).unwrap();
        let mut f = ChainedStabiliser::new(form, goal, 0.4, 1.0, tol, 1.5).unwrap();
        let n = hitches.len();
        // The last axle 3 m behind the goal and 0.4 m to its side, the bodies turned.
        let mut state0 = vec![0.0; n + 3];
        for (i, th) in state0[2..].iter_mut().enumerate() {
            *th = goal[2] + 0.2 - 0.1 * i as f64;
        }
        let (mut x, mut y) = (goal[0] - 3.0 * c - 0.4 * s, goal[1] - 3.0 * s + 0.4 * c);
        for (d, th) in hitches.iter().zip(&state0[3..]) {
            x += d * th.cos();
            y += d * th.sin();
        }
        state0[..2].copy_from_slice(&[x, y]);
        let steps = 60_000;
        let res = simulate_trailer(&mut f, &model, &state0, steps, 1e-3).unwrap();
        let end = &res.state[(n + 3) * (steps - 1)..];
        let (mut xn, mut yn) = (end[0], end[1]);
        for (d, th) in hitches.iter().zip(&end[3..]) {
            xn -= d * th.cos();
            yn -= d * th.sin();
        }
        let miss = (xn - goal[0]).hypot(yn - goal[1]);
        // Arrival stops the robot once every chained coordinate is within the tolerance.
        assert!(
            miss < 2.0 * tol,
            "{n} trailers: last axle {miss} m from the goal"
        );
        assert!(
            end[2..]
                .iter()
                .all(|th| wrap(th - goal[2]).abs() < 2.0 * tol),
            "{n} trailers: headings {end:?}"
        );
    }
    // Starting on the goal's normal line (z₁ = 0) is refused.
    let form = OnAxleTrailers::new(&[1.0]).unwrap();
    let mut f = ChainedStabiliser::new(form, [0.0; 3], 0.4, 1.0, 1e-7, 1.5).unwrap();
    assert!(matches!(
        f.step(&[1.0, 0.5, 0.0, 0.0]),
        Err(Error::Singular {
            what: "σ-process",
            ..
        })
    ));
}

// ---------------------------------------------------------------- dynamics

fn robot(scale: f64) -> DifferentialDriveDynamics {
    DifferentialDriveDynamics::new(10.0 * scale, 0.5 / scale, 0.1, 0.2, 0.05, 0.01).unwrap()
}

#[test]
fn backstepping_velocity_error_decays_exponentially_with_the_exact_model() {
    let (dt, steps) = (2.5e-5, 60_000);
    let (pose, v, omega) = circle_reference(0.5, 0.25, steps, dt);
    let k4 = [5.0, 8.0];
    let mut c = Backstepping::new(robot(1.0), Kanayama::new(2.0, 4.0, 4.0).unwrap(), k4).unwrap();
    let q0 = [-0.2, 0.1, 0.3, 0.0, 0.0];
    let res = simulate_dynamic(
        &mut c,
        &robot(1.0),
        &reference(&pose, &v, &omega),
        &q0,
        &[0.0; 2],
        dt,
    )
    .unwrap();
    let e0 = [res.velocity_error[0], res.velocity_error[1]];
    assert!(e0.iter().all(|e| e.abs() > 0.1), "{e0:?}");
    for (k, e) in res.velocity_error.chunks(2).enumerate() {
        let t = res.t[k];
        for i in 0..2 {
            // The torques held over each step leave a residue of order dt (m/s, rad/s).
            let want = e0[i] * (-k4[i] * t).exp();
            assert!(
                (e[i] - want).abs() < 5e-3 * want.abs() + dt,
                "t = {t}: velocity error {i} {} vs {want}",
                e[i]
            );
        }
    }
    let (v0, v1) = (res.lyapunov[0], res.lyapunov[steps - 1]);
    assert!(
        v1 < 0.5 * v0,
        "the tracking error should be shrinking: V {v0} → {v1}"
    );
}

#[test]
fn backstepping_with_a_perturbed_model_still_tracks() {
    let (dt, steps) = (1e-3, 20_000);
    let (pose, v, omega) = circle_reference(0.5, 0.25, steps, dt);
    let gains = Kanayama::new(2.0, 4.0, 4.0).unwrap();
    let mut c = Backstepping::new(robot(1.3), gains, [5.0, 8.0]).unwrap();
    let res = simulate_dynamic(
        &mut c,
        &robot(1.0),
        &reference(&pose, &v, &omega),
        &[-0.2, 0.1, 0.3, 0.0, 0.0],
        &[0.0; 2],
        dt,
    )
    .unwrap();
    let last = &res.error[res.error.len() - 3..];
    assert!(last.iter().all(|e| e.abs() < 0.02), "{last:?}");
    assert!(res.velocity_error[2 * (steps - 1)].abs() < 0.05);
}

// ---------------------------------------------------------------- bad input

#[test]
fn bad_input_is_a_typed_error() {
    let invalid = |r: Result<_, Error>, needle: &str| match r {
        Err(Error::InvalidArgument { expected, arg, .. }) => {
            assert!(
                expected.contains(needle) || arg.contains(needle),
                "{arg}: {expected}"
            )
        }
        Err(other) => panic!("expected InvalidArgument ({needle}), got {other}"),
        Ok(_) => panic!("expected InvalidArgument ({needle}), got Ok"),
    };
    invalid(Kanayama::new(2.0, 0.0, 4.0).map(|_| ()), "ky");
    invalid(Kanayama::new(-1.0, 4.0, 4.0).map(|_| ()), "kx");
    invalid(Kanayama::critically_damped(1.0, -4.0).map(|_| ()), "ky");
    invalid(
        PolarPosture::new(1.0, 3.0, -2.0, 1e-4).map(|_| ()),
        "k_beta > 0",
    );
    invalid(
        PolarPosture::new(1.0, 0.0, 2.0, 1e-4).map(|_| ()),
        "k_alpha > 0",
    );
    assert!(matches!(
        Limiter::new(1.0, 1.0, f64::INFINITY, 1.0, 1e-3),
        Err(Error::NonFinite {
            arg: "accel_max",
            ..
        })
    ));
    invalid(Limiter::new(1.0, 1.0, 1.0, 1.0, 0.0).map(|_| ()), "dt");
    invalid(Car::new(2.5, 1.6).map(|_| ()), "π/2");
    let car = Car::new(2.5, 0.6).unwrap();
    let path = circle_path(5.0, 100);
    invalid(
        Samson::new(car, path.clone(), SamsonLaw::Chained { k2: 1.0, k3: 0.0 }).map(|_| ()),
        "k3",
    );
    invalid(
        Stanley::new(car, path.clone(), 1.0, -1.0).map(|_| ()),
        "softening",
    );
    invalid(
        PurePursuit::new(car, path.clone(), 0.0).map(|_| ()),
        "lookahead",
    );
    let form = OnAxleTrailers::new(&[1.0]).unwrap();
    invalid(
        ChainedPathFollower::new(form.clone(), [0.0; 3], 1.0, 1.0, 2.0).map(|_| ()),
        "π/2",
    );
    invalid(
        Backstepping::new(
            robot(1.0),
            Kanayama::new(1.0, 1.0, 1.0).unwrap(),
            [1.0, 0.0],
        )
        .map(|_| ()),
        "k4",
    );

    // NaN and inf in states and references.
    let mut k = Kanayama::new(2.0, 4.0, 4.0).unwrap();
    let mut u = [0.0; 2];
    let r = RefPoint::new([0.0; 3], 1.0, 0.0);
    assert!(matches!(
        k.step(0.0, &[0.0, f64::NAN, 0.0], &r, &mut u),
        Err(Error::NonFinite { index: 1, .. })
    ));
    let bad = RefPoint::new([0.0; 3], f64::INFINITY, 0.0);
    assert!(matches!(
        k.step(0.0, &[0.0; 3], &bad, &mut u),
        Err(Error::NonFinite { .. })
    ));
    let mut s = Samson::new(car, path.clone(), SamsonLaw::Nonlinear { k2: 1.0, k3: 1.0 }).unwrap();
    assert!(matches!(
        s.step(&[f64::NAN, 0.0, 0.0], 1.0),
        Err(Error::NonFinite { .. })
    ));
    invalid(s.step(&[5.0, 0.0, FRAC_PI_2], -1.0).map(|_| ()), "v");
    assert!(matches!(
        SampledPath::new(&[0.0; 3], &[0.0]),
        Err(Error::Shape { .. })
    ));
    invalid(
        SampledPath::new(&[0.0; 6], &[0.0; 2]).map(|_| ()),
        "distinct",
    );

    // Singular path coordinates: beyond the centre of curvature, or across the path.
    let mut s = Samson::new(car, path.clone(), SamsonLaw::Chained { k2: 1.0, k3: 1.0 }).unwrap();
    assert!(matches!(
        s.step(&[5.0, 0.0, -FRAC_PI_2], 1.0),
        Err(Error::Singular { .. })
    ));
    let quarter = SampledPath::from_fn(2.5 * PI, 50, |s| {
        let a = s / 5.0;
        ([5.0 * a.cos(), 5.0 * a.sin(), a + FRAC_PI_2], 0.2)
    })
    .unwrap();
    let mut s = Samson::new(car, quarter, SamsonLaw::Nonlinear { k2: 1.0, k3: 1.0 }).unwrap();
    assert!(matches!(
        s.step(&[-2.0, -2.0, 0.0], 1.0),
        Err(Error::Singular { .. })
    ));

    // A reference standing still, a bad step, a run that blows up.
    let still = [0.0; 30];
    let zeros = [0.0; 10];
    invalid(
        simulate_unicycle(
            &mut k,
            &reference(&still, &zeros, &zeros),
            &[1.0, 0.0, 0.0],
            1e-3,
        )
        .map(|_| ()),
        "v_ref",
    );
    let (pose, v, omega) = circle_reference(1.0, 0.5, 100, 1e-2);
    invalid(
        simulate_unicycle(&mut k, &reference(&pose, &v, &omega), &[0.0; 3], 0.0).map(|_| ()),
        "dt",
    );
    assert!(matches!(
        simulate_unicycle(&mut k, &reference(&pose[..30], &v, &omega), &[0.0; 3], 1e-2),
        Err(Error::Shape { .. })
    ));
    let mut wild = Kanayama::new(1e4, 4.0, 4.0).unwrap();
    match simulate_unicycle(
        &mut wild,
        &reference(&pose, &v, &omega),
        &[0.5, 0.0, 0.0],
        1e-2,
    ) {
        Err(Error::Diverged { time, .. }) => assert!(time > 0.0 && time <= 1.0),
        other => panic!("expected divergence, got {other:?}"),
    }
}

#[test]
fn planned_paths_are_sampled_forwards_only_and_trailers_share_one_geometry() {
    let spiral = cubic_spiral(&[0.0; 3], &[4.0, 1.0, 0.0]).unwrap();
    let sampled = SampledPath::from_path(&spiral, 0.01).unwrap();
    let by_fn = SampledPath::from_fn(spiral.length(), sampled.len(), |s| {
        (spiral.pose(s), spiral.curvature(s))
    })
    .unwrap();
    assert_eq!(sampled, by_fn);
    let back = ricon::mobile::planning::reeds_shepp(&[0.0; 3], &[-3.0, 0.0, 0.0], 1.0).unwrap();
    let e = SampledPath::from_path(&back, 0.01).unwrap_err();
    assert!(e.to_string().contains("reverse"), "{e}");
    assert!(SampledPath::from_path(&spiral, 0.0).is_err());
    let model = TractorTrailer::new(vec![1.0, 1.2], 0.3, 0.1).unwrap();
    let state = [2.0, 1.0, 0.3, 0.2, -0.1];
    let last = model.last_axle(&state).unwrap();
    let form = OnAxleTrailers::of(&model).unwrap();
    assert_eq!([last[0], last[1]], form.last_axle(&state));
    assert_eq!(last[2], -0.1);
    let mut axles = [0.0; 6];
    model.axles(&state, &mut axles).unwrap();
    assert_eq!(&axles[..2], &[2.0, 1.0]);
    assert_eq!(&axles[4..], &[last[0], last[1]]);
    let hitch = (axles[0] - axles[2]).hypot(axles[1] - axles[3]);
    assert!((hitch - 1.0).abs() < 1e-12);
}
