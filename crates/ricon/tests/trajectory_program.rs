//! Taught programs: every malformed entry is reported with its line and field, and playback passes
//! through every taught point at rest, on straight lines for CTP moves.

use nalgebra::Matrix4;
use ricon::arm::ik::Puma560Ik;
use ricon::arm::{forward_kinematics, models::puma560, ArmData};
use ricon::trajectory::{point_to_point, Coordination, Program, Target};
use ricon::Error;

const EXAMPLE: &str = include_str!("../../../python/ricon/data/programs/pick_and_place.toml");

fn ik() -> Puma560Ik {
    Puma560Ik::new(&puma560()).unwrap()
}

#[test]
fn the_example_program_plays_through_every_point_at_rest() {
    let program = Program::parse(EXAMPLE, "pick_and_place.toml").unwrap();
    let model = puma560();
    let mut data = ArmData::new(&model);
    let traj = program.play(&model, &mut data, &mut &ik()).unwrap();
    // Find the instants at which the trajectory is at each Cartesian point.
    let times: Vec<f64> = (0..=20_000)
        .map(|i| traj.duration() * i as f64 / 20_000.0)
        .collect();
    for p in &program.points[1..] {
        let Target::Pose { pose, .. } = &p.target else {
            continue;
        };
        let closest = times
            .iter()
            .map(|&t| {
                let q = traj.at(t, 0);
                let fk = forward_kinematics(&model, &mut data, &q).unwrap();
                ((fk - pose).norm(), t)
            })
            .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a });
        assert!(closest.0 < 1e-6, "{}: {}", p.name, closest.0);
        let qd = traj.at(closest.1, 1);
        assert!(
            qd.iter().all(|v| v.abs() < 1e-3),
            "{}: not at rest {qd:?}",
            p.name
        );
    }
    // Continuous in position and velocity everywhere (every move starts and ends at rest).
    for w in times.windows(2) {
        let (a, b) = (traj.at(w[0], 0), traj.at(w[1], 0));
        let (va, vb) = (traj.at(w[0], 1), traj.at(w[1], 1));
        for j in 0..6 {
            assert!((a[j] - b[j]).abs() < 0.01 && (va[j] - vb[j]).abs() < 0.05);
        }
    }
}

#[test]
fn ctp_moves_keep_the_tool_on_the_straight_line() {
    let program = Program::parse(EXAMPLE, "p").unwrap();
    let model = puma560();
    let mut data = ArmData::new(&model);
    let traj = program.play(&model, &mut data, &mut &ik()).unwrap();
    // The "grasp" move: straight down from "above part" to "grasp".
    let poses: Vec<Matrix4<f64>> = [1, 2]
        .map(|i| match &program.points[i].target {
            Target::Pose { pose, .. } => *pose,
            _ => panic!("Cartesian points"),
        })
        .to_vec();
    let grid: Vec<f64> = (0..=40_000)
        .map(|i| traj.duration() * i as f64 / 40_000.0)
        .collect();
    let mut fk_at = |t: f64| forward_kinematics(&model, &mut data, &traj.at(t, 0)).unwrap();
    let arrival = |fk_at: &mut dyn FnMut(f64) -> Matrix4<f64>, goal: &Matrix4<f64>| {
        grid.iter()
            .copied()
            .find(|&t| (fk_at(t) - goal).norm() < 1e-6)
            .expect("the program reaches the point")
    };
    let (t0, t1) = (
        arrival(&mut fk_at, &poses[0]),
        arrival(&mut fk_at, &poses[1]),
    );
    assert!(t1 > t0 + 1.0);
    let (a, b) = (
        poses[0].fixed_view::<3, 1>(0, 3).into_owned(),
        poses[1].fixed_view::<3, 1>(0, 3).into_owned(),
    );
    for &t in grid.iter().filter(|&&t| t >= t0 && t <= t1) {
        let p = fk_at(t).fixed_view::<3, 1>(0, 3).into_owned();
        let d = b - a;
        let off = (p - a - d * ((p - a).dot(&d) / d.norm_squared())).norm();
        // Between the CTP intermediate points (every 20 ms) the spline strays by well under 1 mm.
        assert!(off < 1e-4, "t = {t}: {off} m off the line");
    }
}

fn error_of(text: &str) -> (usize, String) {
    match Program::parse(text, "bad.toml").unwrap_err() {
        Error::Program {
            file,
            line,
            field,
            detail,
        } => {
            assert_eq!(file, "bad.toml");
            (line, format!("{field}: {detail}"))
        }
        other => panic!("not a program error: {other}"),
    }
}

#[test]
fn every_malformed_entry_names_its_line_and_field() {
    let head = "[limits]\nvelocity = [1.0]\nacceleration = [1.0]\n[[point]]\njoints = [0.0]\n";
    let cases: &[(&str, usize, &str)] = &[
        ("[[point]]\njoints = [1.0]\nmode = \"fast\"\n", 8, "mode"),
        ("[[point]]\njoints = [1.0]\nspeed = -1.0\n", 8, "speed"),
        ("[[point]]\njoints = [1.0]\nspeed = 2.0\n", 8, "fraction"),
        ("[[point]]\njoints = [1.0]\ndwell = -0.5\n", 8, "dwell"),
        (
            "[[point]]\njoints = [1.0]\nmode = \"ptp\"\nduration = 1.0\n",
            9,
            "PTP",
        ),
        (
            "[[point]]\njoints = [1.0]\nspeed = 0.5\nduration = 1.0\n",
            9,
            "not both",
        ),
        (
            "[[point]]\njoints = [1.0]\nposition = [0.1, 0.2, 0.3]\n",
            6,
            "exactly one",
        ),
        ("[[point]]\nposition = [0.1, 0.2, 0.3]\n", 7, "rpy_deg"),
        ("[[point]]\njoints = [1.0]\nspeeed = 0.5\n", 8, "speeed"),
        ("[[point]]\njoints = [1.0, \"x\"]\n", 7, "toml"),
        ("[[point]]\nmode = \"cp\"\njoints = [1.0]\n", 6, "recording"),
        ("[[point]]\nmode = \"ctp\"\njoints = [1.0]\n", 6, "speed"),
        (
            "[[point]]\nposition = [0.1, 0.2, 0.3]\nrpy_deg = [0, 0, 0]\nconfig = \"lux\"\n",
            9,
            "config: expected three letters",
        ),
        (
            "[[point]]\nmode = \"cp\"\nrecording = { times = [0.0], joints = [[0.0]] }\n",
            8,
            "2 times",
        ),
    ];
    for (tail, line, needle) in cases {
        let (got_line, msg) = error_of(&format!("{head}{tail}"));
        assert_eq!(got_line, *line, "{tail}: {msg}");
        assert!(msg.contains(needle), "{tail}: {msg}");
    }
    let (line, msg) = error_of("[limits]\nvelocity = [1.0, 0.0]\nacceleration = [1.0, 1.0]\n");
    assert_eq!(line, 2);
    assert!(
        msg.contains("limits.velocity") && msg.contains("element 1"),
        "{msg}"
    );
    let (_, msg) = error_of("[[point]]\njoints = [0.0]\n");
    assert!(msg.contains("at least 2 points"), "{msg}");
    let (line, msg) =
        error_of("[program]\ndt = 0\n[[point]]\njoints=[0.0]\n[[point]]\njoints=[1.0]\n");
    assert!(line == 2 && msg.contains("program.dt"), "{msg}");
}

#[test]
fn playback_errors_name_the_point() {
    let model = puma560();
    let mut data = ArmData::new(&model);
    let text = "[[point]]\njoints = [0, 0, 0, 0, 0, 0]\n\n[[point]]\nname = \"far\"\n\
                position = [3.0, 0.0, 0.0]\nrpy_deg = [0, 0, 0]\nduration = 1.0\n";
    let err = Program::parse(text, "far.toml")
        .unwrap()
        .play(&model, &mut data, &mut &ik())
        .unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.starts_with("far.toml:4: point \"far\".position"),
        "{msg}"
    );
    let text = "[[point]]\njoints = [0, 0]\n[[point]]\njoints = [0, 1]\nduration = 1.0\n";
    let err = Program::parse(text, "short.toml")
        .unwrap()
        .play(&model, &mut data, &mut &ik())
        .unwrap_err();
    assert!(
        err.to_string().contains("2 values for an arm of 6 joints"),
        "{err}"
    );
}

#[test]
fn race_and_proportional_moves_over_taught_points() {
    let points = [0.0, 0.0, 1.0, -0.5, 1.5, 0.5];
    let (v, a) = ([1.0, 1.0], [2.0, 2.0]);
    for mode in [Coordination::Race, Coordination::Proportional] {
        let t = point_to_point(&points, 2, &v, &a, mode, 0.25).unwrap();
        // Two moves of 1.5 s (Δ = 1 at V = 1, A = 2) and two dwells.
        assert!((t.duration() - 3.5).abs() < 1e-12, "{}", t.duration());
        assert_eq!(t.at(1.6, 0), vec![1.0, -0.5]);
        assert_eq!(t.at(1.6, 1), vec![0.0, 0.0]);
    }
}

#[test]
fn ctp_chains_lines_and_a_program_builds_its_moves_the_same_way() {
    use ricon::arm::ik::Config;
    use ricon::trajectory::{controlled_path, ctp, BranchIk, ClosedForm};
    let model = puma560();
    let mut data = ArmData::new(&model);
    let solver = ik();
    let t0 = forward_kinematics(&model, &mut data, &[0.3, -0.6, 0.5, 0.4, 0.8, -0.2]).unwrap();
    let goals = [
        ricon::spatial::trans(0.0, 0.0, -0.1) * t0,
        ricon::spatial::trans(0.1, 0.0, -0.1) * t0,
    ];
    let mut branch = ClosedForm {
        ik: &solver,
        config: Config::parse("lun").unwrap(),
    };
    let pose = ricon::spatial::pose_from_matrix(&t0);
    let q0 = branch.solve(&model, &mut data, &pose, &[0.0; 6]).unwrap();
    let chain = ctp(
        &model,
        &mut data,
        &q0,
        &goals,
        &[1.0, 0.5],
        0.02,
        &mut branch,
    )
    .unwrap();
    let first = controlled_path(&model, &mut data, &q0, &goals[0], 1.0, 0.02, &mut branch).unwrap();
    assert_eq!(chain.duration(), 1.5);
    assert_eq!(chain.at(0.7, 0), first.at(0.7, 0));
    let end = forward_kinematics(&model, &mut data, &chain.at(1.5, 0)).unwrap();
    assert!((end - goals[1]).norm() < 1e-9);
    let err = ctp(&model, &mut data, &q0, &goals, &[1.0], 0.02, &mut branch).unwrap_err();
    assert!(
        matches!(
            err,
            Error::Shape {
                arg: "durations",
                ..
            }
        ),
        "{err}"
    );
    let err = ctp(
        &model,
        &mut data,
        &q0,
        &goals,
        &[1.0, 1.0],
        0.0,
        &mut branch,
    )
    .unwrap_err();
    assert!(
        err.to_string()
            .starts_with("dt: expected a finite time step"),
        "{err}"
    );
}
