//! URDF import: the folded chain equals the plain product of the file's joint transforms, the
//! dynamics of the imported arms pass RNEA = Lagrange–Euler and keep the file's total moving mass,
//! and malformed files or chains are refused with the reason; written back, every arm's file
//! gives the same tool pose by the plain product, and reads back to the same kinematics and
//! dynamics.

mod common;

use nalgebra::{Matrix3, Matrix4, Vector3};
use rand::Rng;
use ricon::arm::dynamics::{inverse_dynamics, lagrange_euler, mass_matrix};
use ricon::arm::models::puma560;
use ricon::arm::urdf::{from_urdf, to_urdf};
use ricon::arm::{forward_kinematics, jacobian, ArmData, ArmModel, Frame, JointKind};
use ricon::spatial::{homogeneous, rot_axis, rpy};
use ricon::Error;

fn read(name: &str) -> String {
    let path = format!(
        "{}/../../python/ricon/data/urdf/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path).unwrap()
}

/// The tool pose by multiplying the joint transforms along the named chain, straight from the
/// parsed file: origin · Rot(axis, q) per revolute joint, origin · Trans(axis·q) per prismatic
/// one, origin per fixed joint.
fn naive_fk(text: &str, base: &str, tip: &str, q: &[f64]) -> Matrix4<f64> {
    let robot = urdf_rs::read_from_string(text).unwrap();
    let mut chain = Vec::new();
    let mut at = tip.to_string();
    while at != base {
        let j = robot.joints.iter().find(|j| j.child.link == at).unwrap();
        chain.push(j.clone());
        at = j.parent.link.clone();
    }
    chain.reverse();
    let mut t = Matrix4::identity();
    let mut k = 0;
    for j in &chain {
        let o = &j.origin;
        t *= homogeneous(&rpy(o.rpy[0], o.rpy[1], o.rpy[2]), &Vector3::from(o.xyz.0));
        if j.joint_type != urdf_rs::JointType::Fixed {
            let axis = Vector3::from(j.axis.xyz.0).normalize();
            t *= match j.joint_type {
                urdf_rs::JointType::Prismatic => homogeneous(&Matrix3::identity(), &(axis * q[k])),
                _ => homogeneous(&rot_axis(&axis, q[k]), &Vector3::zeros()),
            };
            k += 1;
        }
    }
    t
}

#[test]
fn imported_arms_match_the_file_and_their_dynamics_agree() {
    for (file, base, tip, dof) in [
        ("ur5_robot.urdf", "base_link", "tool0", 6),
        ("panda.urdf", "panda_link0", "panda_hand", 7),
    ] {
        let text = read(file);
        let arm = from_urdf(&text, file, Some(base), Some(tip)).unwrap();
        assert_eq!(arm.dof(), dof, "{file}");
        let mut data = ArmData::new(&arm);
        let mut rng = common::rng(4);
        for _ in 0..20 {
            let q: Vec<f64> = (0..dof).map(|_| rng.gen_range(-2.0..2.0)).collect();
            let t = forward_kinematics(&arm, &mut data, &q).unwrap();
            assert!(
                (t - naive_fk(&text, base, tip, &q)).amax() < 1e-12,
                "{file}"
            );
            let qd: Vec<f64> = (0..dof).map(|_| rng.gen_range(-1.0..1.0)).collect();
            let qdd: Vec<f64> = (0..dof).map(|_| rng.gen_range(-1.0..1.0)).collect();
            let mut tau = vec![0.0; dof];
            inverse_dynamics(&arm, &mut data, &q, &qd, &qdd, false, &mut tau).unwrap();
            let reference = lagrange_euler(&arm, &q, &qd, &qdd).unwrap();
            for (a, b) in tau.iter().zip(&reference) {
                assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "{file}: {a} vs {b}");
            }
        }
        // Every link below the base, fixed-attached ones merged in, keeps its mass.
        let robot = urdf_rs::read_from_string(&text).unwrap();
        let moving: f64 = arm.links().iter().map(|l| l.inertial.mass).sum();
        let mut below = 0.0;
        let mut stack = vec![base.to_string()];
        while let Some(at) = stack.pop() {
            for j in robot.joints.iter().filter(|j| j.parent.link == at) {
                let child = robot.links.iter().find(|l| l.name == j.child.link).unwrap();
                let on_chain = naive_on_chain(&robot, base, tip, &child.name);
                if on_chain {
                    below += child.inertial.mass.value;
                }
                stack.push(child.name.clone());
            }
        }
        assert!(
            (moving - below).abs() < 1e-12,
            "{file}: {moving} vs {below}"
        );
    }
}

/// Whether `link` is on the chain base → tip or fixed-attached to it before the tip's end.
fn naive_on_chain(robot: &urdf_rs::Robot, base: &str, tip: &str, link: &str) -> bool {
    let mut at = tip.to_string();
    while at != base {
        if at == link {
            return true;
        }
        at = robot
            .joints
            .iter()
            .find(|j| j.child.link == at)
            .unwrap()
            .parent
            .link
            .clone();
    }
    false
}

#[test]
fn malformed_files_and_chains_are_refused_with_the_reason() {
    let model_detail = |r: Result<_, Error>| match r {
        Err(Error::Model { detail }) => detail,
        other => panic!("{other:?}"),
    };
    assert!(
        model_detail(from_urdf("<robot><link", "broken.urdf", None, None)).contains("broken.urdf")
    );
    let ur5 = read("ur5_robot.urdf");
    assert!(
        model_detail(from_urdf(&ur5, "ur5", Some("base_link"), Some("nowhere")))
            .contains("nowhere")
    );
    assert!(model_detail(from_urdf(&ur5, "ur5", Some("base_link"), None)).contains("branches"));
    assert!(
        model_detail(from_urdf(&ur5, "ur5", Some("tool0"), Some("base_link")))
            .contains("not below")
    );
    let floating = r#"<robot name="f"><link name="a"/><link name="b"/>
        <joint name="j" type="floating"><parent link="a"/><child link="b"/></joint></robot>"#;
    assert!(model_detail(from_urdf(floating, "f", None, None)).contains("not supported"));
    // Where: the XML reader's line and column, or the attribute that is not a number.
    let unclosed = "<robot name=\"r\">\n  <link name=\"a\">\n</robot>";
    let detail = model_detail(from_urdf(unclosed, "u.urdf", None, None));
    assert!(detail.contains("u.urdf: 3:"), "{detail}");
    let word = r#"<robot name="w"><link name="a"/><link name="b"/>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
        <limit lower="x" upper="1" effort="1" velocity="1"/></joint></robot>"#;
    let detail = model_detail(from_urdf(word, "w.urdf", None, None));
    assert!(
        detail.contains(r#"3:9: <limit lower="x">: expected 1 number"#),
        "{detail}"
    );
    let short = word.replace(r#"lower="x""#, r#"lower="0""#).replace(
        r#"<parent link="a"/>"#,
        r#"<origin xyz="0 1"/><parent link="a"/>"#,
    );
    let detail = model_detail(from_urdf(&short, "s.urdf", None, None));
    assert!(
        detail.contains(r#"<origin xyz="0 1">: expected 3 numbers"#),
        "{detail}"
    );
}

/// A URDF tree from (parent, child, joint type) triples; every link a point mass on its joint.
fn tree(joints: &[(&str, &str, &str)]) -> String {
    let mut links: Vec<&str> = vec![joints[0].0];
    links.extend(joints.iter().map(|j| j.1));
    let mut text = String::from(r#"<robot name="t">"#);
    for l in links {
        text += &format!(r#"<link name="{l}"/>"#);
    }
    for (k, (parent, child, kind)) in joints.iter().enumerate() {
        text += &format!(
            r#"<joint name="j{k}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>
            <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
        );
    }
    text + "</robot>"
}

#[test]
fn without_a_tip_the_longest_chain_in_moving_joints_is_the_arm_and_ties_are_named() {
    let model_detail = |r: Result<_, Error>| match r {
        Err(Error::Model { detail }) => detail,
        other => panic!("{other:?}"),
    };
    // A two-joint arm with a fixed sensor on its first link and a one-joint side branch.
    let arm = tree(&[
        ("base", "l1", "revolute"),
        ("l1", "sensor", "fixed"),
        ("l1", "l2", "revolute"),
        ("base", "side", "revolute"),
        ("l2", "flange", "fixed"),
    ]);
    let model = from_urdf(&arm, "arm", None, None).unwrap();
    assert_eq!(model.dof(), 2);
    let named = from_urdf(&arm, "arm", None, Some("flange")).unwrap();
    assert_eq!(largest_difference(&model, &named, 3), 0.0);
    // Two fingers of one joint each on l2: the end links tie and are listed.
    let hand = tree(&[
        ("base", "l1", "revolute"),
        ("l1", "left", "prismatic"),
        ("l1", "right", "prismatic"),
    ]);
    let detail = model_detail(from_urdf(&hand, "hand", None, None));
    assert!(
        detail.contains(r#"["left", "right"] with 2 moving joints"#),
        "{detail}"
    );
    // The UR5's two tool frames on wrist 3 and the Panda's two fingers tie in the same way.
    let detail = model_detail(from_urdf(&read("ur5_robot.urdf"), "ur5", None, None));
    assert!(
        detail.contains(r#"["ee_link", "tool0"] with 6"#),
        "{detail}"
    );
    let detail = model_detail(from_urdf(&read("panda.urdf"), "panda", None, None));
    assert!(
        detail.contains(r#"["panda_leftfinger", "panda_rightfinger"] with 8"#),
        "{detail}"
    );
}

/// FK, base Jacobian, RNEA and M of two arms on seeded random states, largest difference.
fn largest_difference(a: &ArmModel, b: &ArmModel, seed: u64) -> f64 {
    let n = a.dof();
    let (mut da, mut db) = (ArmData::new(a), ArmData::new(b));
    let mut rng = common::rng(seed);
    let mut worst = 0.0_f64;
    for _ in 0..20 {
        let q: Vec<f64> = (0..n).map(|_| rng.gen_range(-0.9..0.9)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let ta = forward_kinematics(a, &mut da, &q).unwrap();
        worst = worst.max((ta - forward_kinematics(b, &mut db, &q).unwrap()).amax());
        let ja = jacobian(a, &mut da, &q, Frame::Base).unwrap();
        worst = worst.max((ja - jacobian(b, &mut db, &q, Frame::Base).unwrap()).amax());
        let (mut ua, mut ub) = (vec![0.0; n], vec![0.0; n]);
        inverse_dynamics(a, &mut da, &q, &qd, &qdd, false, &mut ua).unwrap();
        inverse_dynamics(b, &mut db, &q, &qd, &qdd, false, &mut ub).unwrap();
        let (mut ma, mut mb) = (vec![0.0; n * n], vec![0.0; n * n]);
        mass_matrix(a, &mut da, &q, &mut ma).unwrap();
        mass_matrix(b, &mut db, &q, &mut mb).unwrap();
        for (x, y) in ua.iter().zip(&ub).chain(ma.iter().zip(&mb)) {
            worst = worst.max((x - y).abs());
        }
    }
    worst
}

#[test]
fn written_urdf_reads_back_to_the_same_arm() {
    // The mixed arm (every link form, base and tool) with its prismatic joints limited, as URDF
    // needs; its revolute joints stay unlimited and become continuous.
    let mixed = common::mixed_arm();
    let links = mixed
        .links()
        .iter()
        .map(|l| match l.kind {
            JointKind::Prismatic => l.clone().with_limits(-0.5, 0.5),
            JointKind::Revolute => l.clone(),
        })
        .collect();
    let mixed = mixed.with_links(links).unwrap();
    let ur5 = from_urdf(
        &read("ur5_robot.urdf"),
        "ur5",
        Some("base_link"),
        Some("tool0"),
    )
    .unwrap();
    for arm in [puma560(), mixed, ur5] {
        let text = to_urdf(&arm).unwrap();
        let stem = arm.name.replace(|c: char| !c.is_alphanumeric(), "_");
        let (base, tip) = (format!("{stem}_base"), format!("{stem}_tool"));
        // The file itself, multiplied out without ricon's reader, gives the arm's tool pose.
        let mut data = ArmData::new(&arm);
        let mut rng = common::rng(9);
        for _ in 0..10 {
            let q: Vec<f64> = (0..arm.dof()).map(|_| rng.gen_range(-0.9..0.9)).collect();
            let t = forward_kinematics(&arm, &mut data, &q).unwrap();
            let naive = naive_fk(&text, &base, &tip, &q);
            assert!((t - naive).amax() < 1e-12, "{}", arm.name);
        }
        let back = from_urdf(&text, "written", None, None).unwrap();
        assert_eq!(back.dof(), arm.dof());
        let worst = largest_difference(&arm, &back, 2);
        assert!(worst < 1e-12, "{}: {worst:e}", arm.name);
        for (a, b) in arm.links().iter().zip(back.links()) {
            assert_eq!(a.limits, b.limits, "{}", arm.name);
        }
    }
}

#[test]
fn arms_urdf_cannot_hold_are_refused() {
    let puma = puma560();
    let links = puma
        .links()
        .iter()
        .map(|l| l.clone().with_limits(-1.0, f64::INFINITY))
        .collect();
    let half_limited = puma.with_links(links).unwrap();
    let e = to_urdf(&half_limited).unwrap_err().to_string();
    assert!(e.contains("link 1") && e.contains("limits"), "{e}");
}

/// A chain of `n` revolute joints as URDF text, with `extra` inside the robot element.
fn chain_urdf(n: usize, extra: &str) -> String {
    let mut text = String::from(r#"<robot name="c"><link name="l0"/>"#);
    for i in 1..=n {
        text += &format!(
            r#"<link name="l{i}"/><joint name="j{i}" type="continuous"><parent link="l{}"/><child link="l{i}"/><axis xyz="0 0 1"/></joint>"#,
            i - 1
        );
    }
    text + extra + "</robot>"
}

#[test]
fn trees_that_are_not_trees_are_refused() {
    let detail = |text: &str| match from_urdf(text, "t.urdf", None, None) {
        Err(Error::Model { detail }) => detail,
        other => panic!("{other:?}"),
    };
    assert!(from_urdf(&chain_urdf(3, ""), "ok", None, None).is_ok());
    let twice = chain_urdf(2, r#"<link name="l1"/>"#);
    assert!(detail(&twice).contains(r#"two links are named "l1""#));
    let joints = chain_urdf(2, "").replace(r#"name="j2""#, r#"name="j1""#);
    assert!(detail(&joints).contains(r#"two joints are named "j1""#));
    // l1 → l2 → l1: l1 becomes the child of two joints.
    let cycle = chain_urdf(
        2,
        r#"<joint name="back" type="fixed"><parent link="l2"/><child link="l1"/></joint>"#,
    );
    assert!(detail(&cycle).contains("child of two joints"));
    // A cycle with no way in from the root: every link but l0 is a child once.
    let ring = chain_urdf(3, "").replace(
        r#"<parent link="l0"/><child link="l1"/>"#,
        r#"<parent link="l3"/><child link="l1"/>"#,
    );
    assert!(detail(&ring).contains("no moving joint"));
    assert_eq!(
        from_urdf(&ring, "t.urdf", Some("l1"), Some("l3"))
            .unwrap()
            .dof(),
        2
    );
    // The walk up from l3 goes round the ring; it ends after as many steps as there are joints.
    assert!(matches!(
        from_urdf(&ring, "t.urdf", Some("l0"), Some("l3")),
        Err(Error::Model { detail }) if detail.contains("not below")
    ));
    let ghost = chain_urdf(1, "").replace(r#"<parent link="l0"/>"#, r#"<parent link="x"/>"#);
    assert!(detail(&ghost).contains(r#"names link "x""#));
}

#[test]
fn hostile_files_are_refused_quickly() {
    let start = std::time::Instant::now();
    let detail = |text: &str| match from_urdf(text, "h.urdf", None, None) {
        Err(Error::Model { detail }) => detail,
        other => panic!("{other:?}"),
    };
    // Deep nesting (which overflowed the parser's stack at 20,000 levels).
    let deep = format!(
        "<robot name=\"d\">{}{}</robot>",
        "<a>".repeat(200_000),
        "</a>".repeat(200_000)
    );
    assert!(detail(&deep).contains("nested more than 32"));
    // Entity expansion ("billion laughs").
    let laughs = r#"<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">]><robot name="&b;"><link name="l"/></robot>"#;
    assert!(detail(laughs).contains("entities"));
    // 20,000 joints.
    assert!(detail(&chain_urdf(20_000, "")).contains("more than 1000 links"));
    // Larger than any robot description.
    let big = chain_urdf(1, &" ".repeat(17 << 20));
    assert!(detail(&big).contains("bytes"));
    // Generous for a loaded debug build; each of these took seconds to forever before.
    assert!(start.elapsed().as_secs_f64() < 5.0, "{:?}", start.elapsed());
}
