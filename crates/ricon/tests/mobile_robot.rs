//! Wheeled-robot kinematics against hand-derived values (Uranus, differential drive), the
//! classification of Campion et al., forward∘inverse identity, finite differences of the
//! acceleration kinematics, and the refusal of infeasible velocities and impossible wheel sets.

use std::f64::consts::FRAC_PI_4;

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use ricon::mobile::models::*;
use ricon::mobile::{MobileRobot, Wheel, WheelKind};
use ricon::Error;

const R: f64 = 0.1;
const LX: f64 = 0.3;
const LY: f64 = 0.25;

fn actuated(robot: &MobileRobot, v: [f64; 3]) -> Vec<f64> {
    let mut steering = robot.reference_steering();
    let mut rates = vec![0.0; robot.variable_count()];
    robot.inverse(&v, &mut steering, &mut rates).unwrap();
    let mut out = vec![0.0; robot.actuated_names().len()];
    robot.actuated(&rates, &steering, &mut out);
    out
}

#[test]
fn uranus_wheel_rates_match_muir_and_neuman() {
    let u = uranus(R, LX, LY).unwrap();
    let l = LX + LY;
    let rates = actuated(&u, [0.7, 0.0, 0.0]);
    assert!(
        rates.iter().all(|r| (r - 0.7 / R).abs() < 1e-12),
        "{rates:?}"
    );
    let rates = actuated(&u, [0.0, 0.0, 1.3]);
    let want = [-1.0, 1.0, -1.0, 1.0].map(|s| s * l * 1.3 / R);
    assert!(
        rates.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12),
        "{rates:?}"
    );
    let rates = actuated(&u, [0.0, 0.5, 0.0]);
    let want = [-1.0, 1.0, 1.0, -1.0].map(|s| s * 0.5 / R);
    assert!(
        rates.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12),
        "{rates:?}"
    );
    // The 4×3 wheel-rate Jacobian J (columns: rates of unit vx, vy, ω) has J⁺J = I.
    let cols: Vec<Vec<f64>> = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
        .iter()
        .map(|v| actuated(&u, *v))
        .collect();
    let j = DMatrix::from_fn(4, 3, |r, c| cols[c][r]);
    let pinv = j.clone().pseudo_inverse(1e-12).unwrap();
    assert!((&pinv * &j - DMatrix::<f64>::identity(3, 3)).norm() < 1e-12);
    // Consistent rates: the sensed forward solution recovers v with zero residual.
    let steering = u.reference_steering();
    let mut v = [0.0; 3];
    let res = u
        .forward(&actuated(&u, [0.3, -0.2, 0.4]), &steering, &mut v)
        .unwrap();
    assert!(
        res < 1e-12
            && (v[0] - 0.3).abs() < 1e-12
            && (v[1] + 0.2).abs() < 1e-12
            && (v[2] - 0.4).abs() < 1e-12
    );
    // A rate vector in the left null space of J is no rigid motion at all: v = 0, residual > 0.
    let svd = j.clone().svd(true, false);
    let u_full = svd.u.unwrap();
    let left_null = DVector::from_iterator(4, {
        // Complete J's column space to R⁴: the component of e₀ orthogonal to it.
        let e0 = DVector::from_vec(vec![1.0, 0.0, 0.0, 0.0]);
        let proj = &u_full * (u_full.transpose() * &e0);
        (e0 - proj).iter().copied().collect::<Vec<_>>()
    })
    .normalize();
    let res = u.forward(left_null.as_slice(), &steering, &mut v).unwrap();
    assert!(
        v.iter().all(|x| x.abs() < 1e-12) && res > 1e-3,
        "{v:?} {res}"
    );
    assert_eq!((u.mobility(), u.steerability()), (3, 0));
}

#[test]
fn classification_of_the_models() {
    let models = [
        (differential_drive(R, 0.5).unwrap(), (2, 0)),
        (castor_cart(R, 0.5, -0.3, 0.05).unwrap(), (2, 0)),
        (car(0.3, 2.5, 1.5).unwrap(), (1, 1)),
        (tricycle(0.2, 1.0, 0.8).unwrap(), (1, 1)),
        (uranus(R, LX, LY).unwrap(), (3, 0)),
    ];
    for (robot, want) in models {
        assert_eq!(
            (robot.mobility(), robot.steerability()),
            want,
            "{}",
            robot.name
        );
    }
    // Three fixed wheels whose axles do not meet in one point (two are parallel, the third
    // crosses them): no motion left.
    let w =
        |n: &str, x: f64, y: f64, h: f64| Wheel::new(n, WheelKind::Fixed, [x, y], h, R).unwrap();
    let err = MobileRobot::new(
        "stuck",
        vec![
            w("a", 0.0, 0.3, 0.0),
            w("b", 1.0, 0.0, 0.0),
            w("c", 0.0, -0.5, std::f64::consts::FRAC_PI_2),
        ],
    )
    .unwrap_err();
    assert!(
        matches!(err, Error::Model { .. }) && err.to_string().contains("no motion"),
        "{err}"
    );
    let err = Wheel::new("x", WheelKind::Fixed, [0.0, 0.0], 0.0, -0.1).unwrap_err();
    assert!(err.to_string().contains("radius"), "{err}");
    let err = Wheel::new(
        "m",
        WheelKind::Mecanum { roller_angle: 2.0 },
        [0.0, 0.0],
        0.0,
        0.1,
    )
    .unwrap_err();
    assert!(err.to_string().contains("roller angle"), "{err}");
}

/// A random velocity the robot can follow: any for Uranus, no sideways motion of the robot
/// frame for the others (their frames sit on a fixed axle).
fn feasible(robot: &MobileRobot, rng: &mut ChaCha8Rng) -> [f64; 3] {
    let vx = rng.gen_range(-1.0..1.0);
    let w = rng.gen_range(-1.0..1.0);
    if robot.mobility() == 3 {
        [vx, rng.gen_range(-1.0..1.0), w]
    } else {
        [vx, 0.0, w]
    }
}

#[test]
fn forward_of_inverse_is_the_identity_and_sideways_motion_is_refused() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let models = [
        differential_drive(R, 0.5).unwrap(),
        castor_cart(R, 0.5, -0.3, 0.05).unwrap(),
        car(0.3, 2.5, 1.5).unwrap(),
        tricycle(0.2, 1.0, 0.8).unwrap(),
        uranus(R, LX, LY).unwrap(),
    ];
    for robot in &models {
        for _ in 0..200 {
            let v = feasible(robot, &mut rng);
            let mut steering = robot.reference_steering();
            let mut rates = vec![0.0; robot.variable_count()];
            robot.inverse(&v, &mut steering, &mut rates).unwrap();
            // The sensed variables as the wheels would report them.
            let names = robot.variable_names();
            let sensed: Vec<f64> = robot
                .sensed_names()
                .iter()
                .map(|s| {
                    let (wheel, var) = s.split_once('.').unwrap();
                    if var == "steering" {
                        steering[robot.wheels().iter().position(|w| w.name == wheel).unwrap()]
                    } else {
                        rates[names.iter().position(|n| n == s).unwrap()]
                    }
                })
                .collect();
            let mut back = [0.0; 3];
            let res = robot.forward(&sensed, &steering, &mut back).unwrap();
            for k in 0..3 {
                assert!(
                    (back[k] - v[k]).abs() < 1e-9,
                    "{}: {v:?} -> {back:?}",
                    robot.name
                );
            }
            assert!(res < 1e-9, "{}: residual {res}", robot.name);
        }
        if robot.mobility() < 3 {
            let mut steering = robot.reference_steering();
            let mut rates = vec![0.0; robot.variable_count()];
            let err = robot
                .inverse(&[0.0, 0.4, 0.0], &mut steering, &mut rates)
                .unwrap_err();
            let msg = err.to_string();
            assert!(
                matches!(err, Error::InvalidArgument { .. }) && msg.contains("sideways"),
                "{}: {msg}",
                robot.name
            );
        }
    }
}

#[test]
fn car_front_wheels_take_the_ackermann_angles() {
    let (l, t) = (2.5, 1.5);
    let c = car(0.3, l, t).unwrap();
    // Turning about a centre 5 m to the left of the rear axle midpoint.
    let (v, rho) = (2.0, 5.0);
    let mut steering = c.reference_steering();
    let mut rates = vec![0.0; c.variable_count()];
    c.inverse(&[v, 0.0, v / rho], &mut steering, &mut rates)
        .unwrap();
    let inner = (l / (rho - 0.5 * t)).atan();
    let outer = (l / (rho + 0.5 * t)).atan();
    assert!(
        (steering[2] - inner).abs() < 1e-12 && (steering[3] - outer).abs() < 1e-12,
        "{steering:?}"
    );
    // cot δo − cot δi = track / wheelbase.
    assert!((1.0 / outer.tan() - 1.0 / inner.tan() - t / l).abs() < 1e-12);
}

#[test]
fn acceleration_kinematics_match_finite_differences() {
    let velocity = |t: f64| [0.8 + 0.3 * t.sin(), 0.0, 0.4 * (1.3 * t).cos()];
    let accel = |t: f64| [0.3 * t.cos(), 0.0, -0.52 * (1.3 * t).sin()];
    for robot in [
        car(0.3, 2.5, 1.5).unwrap(),
        castor_cart(R, 0.5, -0.3, 0.05).unwrap(),
        uranus(R, LX, LY).unwrap(),
    ] {
        let k = robot.variable_count();
        let m = robot.wheels().len();
        let t = 0.7;
        let mut steering = robot.reference_steering();
        // Let the castor settle along the motion first.
        let (mut rates, mut qdd, mut beta_dot) = (vec![0.0; k], vec![0.0; k], vec![0.0; m]);
        robot
            .inverse_acceleration(
                &velocity(t),
                &accel(t),
                &mut steering,
                &mut rates,
                &mut qdd,
                &mut beta_dot,
            )
            .unwrap();
        let h = 1e-5;
        let at = |dt: f64| {
            let mut s: Vec<f64> = steering
                .iter()
                .zip(&beta_dot)
                .map(|(b, bd)| b + bd * dt)
                .collect();
            let mut r = vec![0.0; k];
            robot.inverse(&velocity(t + dt), &mut s, &mut r).unwrap();
            (r, s)
        };
        let ((rp, sp), (rm, sm)) = (at(h), at(-h));
        for i in 0..k {
            let fd = (rp[i] - rm[i]) / (2.0 * h);
            assert!(
                (fd - qdd[i]).abs() < 1e-5 * (1.0 + fd.abs()),
                "{} var {i}: {fd} vs {}",
                robot.name,
                qdd[i]
            );
        }
        for i in 0..m {
            if robot.wheels()[i].kind == WheelKind::Steered {
                let fd = (sp[i] - sm[i]) / (2.0 * h);
                assert!(
                    (fd - beta_dot[i]).abs() < 1e-6,
                    "{} steering {i}: {fd} vs {}",
                    robot.name,
                    beta_dot[i]
                );
            }
        }
    }
}

#[test]
fn mecanum_handedness_is_explicit() {
    let w = |eta: f64| {
        Wheel::new(
            "w",
            WheelKind::Mecanum { roller_angle: eta },
            [0.0, 0.0],
            0.0,
            R,
        )
        .unwrap()
    };
    let robot = |eta: f64| MobileRobot::new("one", vec![w(eta).driven()]).unwrap();
    // Sideways motion turns a right-handed and a left-handed wheel in opposite senses.
    let (right, left) = (
        actuated(&robot(FRAC_PI_4), [0.0, 1.0, 0.0]),
        actuated(&robot(-FRAC_PI_4), [0.0, 1.0, 0.0]),
    );
    assert!(
        (right[0] - 1.0 / R).abs() < 1e-12 && (left[0] + 1.0 / R).abs() < 1e-12,
        "{right:?} {left:?}"
    );
}

#[test]
fn trailers_settle_to_the_steady_turn() {
    let tt = tractor_trailer(&[1.0, 1.5], 0.4, 0.2).unwrap();
    let (v, w) = (1.0, 0.3);
    let mut state = vec![0.0; 5];
    let (mut rates, mut speeds) = (vec![0.0; 5], vec![0.0; 3]);
    for _ in 0..60_000 {
        tt.rates(&state, v, w, &mut rates, &mut speeds).unwrap();
        for (s, r) in state.iter_mut().zip(&rates) {
            *s += 1e-3 * r;
        }
    }
    // In the steady turn every body turns at ω and sin(θᵢ₋₁ − θᵢ) = ω·dᵢ/vᵢ₋₁.
    tt.rates(&state, v, w, &mut rates, &mut speeds).unwrap();
    assert!((rates[3] - w).abs() < 1e-6 && (rates[4] - w).abs() < 1e-6);
    assert!(((state[2] - state[3]).sin() - w * 1.0 / v).abs() < 1e-6);
    let mut wheels = vec![0.0; 6];
    tt.wheel_rates(&rates, &speeds, &mut wheels).unwrap();
    assert!((wheels[1] - wheels[0] - 2.0 * 0.4 * w / 0.2).abs() < 1e-6);
    assert!(tractor_trailer(&[0.0], 0.4, 0.2).is_err());
}

#[test]
fn batches_name_their_row_and_dead_reckoning_integrates_the_sensed_twists() {
    let dd = differential_drive(R, 0.4).unwrap();
    let mut steering = dd.reference_steering();
    let mut out = [0.0; 4];
    dd.actuated_inverse_rows(&[0.5, 0.0, 1.0, 0.2, 0.0, 0.0], &mut steering, &mut out)
        .unwrap();
    assert_eq!(&out[..2], &actuated(&dd, [0.5, 0.0, 1.0])[..]);
    let e = dd
        .actuated_inverse_rows(&[0.5, 0.0, 1.0, 0.0, 0.3, 0.0], &mut steering, &mut out)
        .unwrap_err();
    assert!(matches!(e, Error::Row { row: 1, .. }), "{e}");
    // Driving straight at 0.5 m/s for 2 s, then turning on the spot at 1 rad/s for 1 s.
    let sensed = [0.5 / R, 0.5 / R, -0.2 / R, 0.2 / R];
    let (mut poses, mut residual) = ([0.0; 9], [1.0; 2]);
    dd.dead_reckoning(
        &sensed,
        &[0.0, 2.0, 3.0],
        &[0.0; 3],
        &steering,
        &mut poses,
        &mut residual,
    )
    .unwrap();
    let expected = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1.0];
    assert!(
        poses
            .iter()
            .zip(&expected)
            .all(|(a, b)| (a - b).abs() < 1e-12),
        "{poses:?}"
    );
    assert!(residual.iter().all(|r| r.abs() < 1e-12));
    let blind = MobileRobot::new(
        "blind",
        vec![Wheel::new("w", WheelKind::Ball, [0.0, 0.0], 0.0, R).unwrap()],
    )
    .unwrap();
    assert!(matches!(blind.sensed_width(), Err(Error::Singular { .. })));
}
