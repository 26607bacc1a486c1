//! Forward kinematics against hand-derived values and against an independent product of
//! elementary transforms written from each convention's definition.

mod common;

use nalgebra::{Matrix4, Vector3};
use ricon::arm::{
    forward_kinematics, link_frames, models::puma560, ArmData, ArmModel, Geometry, JointKind, Link,
};
use ricon::spatial::{homogeneous, rot_axis, rot_x, rot_z, trans};

fn rz(t: f64) -> Matrix4<f64> {
    homogeneous(&rot_z(t), &Vector3::zeros())
}
fn rx(t: f64) -> Matrix4<f64> {
    homogeneous(&rot_x(t), &Vector3::zeros())
}

/// The chain product written straight from the definitions of each geometry.
fn reference_fk(arm: &ArmModel, q: &[f64]) -> Matrix4<f64> {
    let mut t = arm.base();
    for (link, &qi) in arm.links().iter().zip(q) {
        let v = qi + link.offset;
        let prismatic = link.kind == JointKind::Prismatic;
        t *= match link.geometry {
            Geometry::StandardDh { a, alpha, d, theta } => {
                let (th, dd) = if prismatic {
                    (theta, d + v)
                } else {
                    (theta + v, d)
                };
                rz(th) * trans(0.0, 0.0, dd) * trans(a, 0.0, 0.0) * rx(alpha)
            }
            Geometry::ModifiedDh { a, alpha, d, theta } => {
                let (th, dd) = if prismatic {
                    (theta, d + v)
                } else {
                    (theta + v, d)
                };
                rx(alpha) * trans(a, 0.0, 0.0) * rz(th) * trans(0.0, 0.0, dd)
            }
            Geometry::Placement { origin, axis } => {
                let k = axis.normalize();
                let motion = if prismatic {
                    trans(k.x * v, k.y * v, k.z * v)
                } else {
                    homogeneous(&rot_axis(&k, v), &Vector3::zeros())
                };
                origin * motion
            }
        };
    }
    t * arm.tool()
}

#[test]
fn puma_named_configurations_match_hand_derivation() {
    let puma = puma560();
    let mut data = ArmData::new(&puma);
    // qz: every twist cancels, R = I; p = (a2 + a3, −d3, d4).
    let t = forward_kinematics(&puma, &mut data, puma.configuration("qz").unwrap()).unwrap();
    let expected = trans(0.4318 + 0.0203, -0.15005, 0.4318);
    assert!((t - expected).amax() < 1e-15, "{t}");
    // qr: arm vertical, R = I; p = (a3, −d3, a2 + d4).
    let t = forward_kinematics(&puma, &mut data, puma.configuration("qr").unwrap()).unwrap();
    assert!((t - trans(0.0203, -0.15005, 0.8636)).amax() < 1e-15, "{t}");
    // qs: forearm horizontal along x: p = (a2 + d4, −d3, −a3) with the tool z along x.
    let t = forward_kinematics(&puma, &mut data, puma.configuration("qs").unwrap()).unwrap();
    let p = Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]);
    assert!(
        (p - Vector3::new(0.8636, -0.15005, -0.0203)).amax() < 1e-15,
        "{p}"
    );
    assert!((Vector3::new(t[(0, 2)], t[(1, 2)], t[(2, 2)]) - Vector3::x()).amax() < 1e-15);
}

#[test]
fn puma_wrist_centre_matches_closed_form() {
    // p = (c1·r + s1·d3, s1·r − c1·d3, h) with r = a2c2 + a3c23 − d4s23, h = a2s2 + a3s23 + d4c23.
    let puma = puma560();
    let mut data = ArmData::new(&puma);
    let mut rng = common::rng(1);
    for _ in 0..100 {
        let q = common::random_q(&mut rng, 6);
        let t = forward_kinematics(&puma, &mut data, &q).unwrap();
        let (a2, a3, d3, d4) = (0.4318, 0.0203, 0.15005, 0.4318);
        let (s1, c1) = q[0].sin_cos();
        let r = a2 * q[1].cos() + a3 * (q[1] + q[2]).cos() - d4 * (q[1] + q[2]).sin();
        let h = a2 * q[1].sin() + a3 * (q[1] + q[2]).sin() + d4 * (q[1] + q[2]).cos();
        let p = Vector3::new(c1 * r + s1 * d3, s1 * r - c1 * d3, h);
        assert!((Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]) - p).amax() < 1e-14);
    }
}

#[test]
fn every_link_form_matches_its_definition() {
    let arm = common::mixed_arm();
    let mut data = ArmData::new(&arm);
    let mut rng = common::rng(2);
    let mut frames = vec![Matrix4::zeros(); arm.dof() + 2];
    for (i, link) in arm.links().iter().enumerate() {
        let one = ArmModel::new("one", vec![link.clone()]).unwrap();
        let mut d1 = ArmData::new(&one);
        let t = forward_kinematics(&one, &mut d1, &[0.7]).unwrap();
        assert!(
            (t - reference_fk(&one, &[0.7])).amax() < 1e-13,
            "link {i}: {t} {}",
            reference_fk(&one, &[0.7])
        );
    }
    for _ in 0..200 {
        let q = common::random_q(&mut rng, arm.dof());
        let t = forward_kinematics(&arm, &mut data, &q).unwrap();
        assert!((t - reference_fk(&arm, &q)).amax() < 1e-13);
        link_frames(&arm, &mut data, &q, &mut frames).unwrap();
        assert!((frames[0] - arm.base()).amax() < 1e-15);
        assert!((frames[arm.dof() + 1] - t).amax() < 1e-15);
    }
}

#[test]
fn placement_frames_are_the_child_frames() {
    // A placed joint's frame is origin · Rot(axis, q), as in URDF, whatever the axis.
    let origin = trans(0.1, 0.2, 0.3) * rx(0.4);
    let axis = Vector3::new(1.0, -1.0, 0.5).normalize();
    let arm = ArmModel::new(
        "one",
        vec![Link::placement(JointKind::Revolute, origin, axis)],
    )
    .unwrap();
    let mut data = ArmData::new(&arm);
    let t = forward_kinematics(&arm, &mut data, &[0.8]).unwrap();
    assert!((t - origin * homogeneous(&rot_axis(&axis, 0.8), &Vector3::zeros())).amax() < 1e-15);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let puma = puma560();
    let mut data = ArmData::new(&puma);
    assert!(forward_kinematics(&puma, &mut data, &[0.0; 5]).is_err());
    assert!(forward_kinematics(&puma, &mut data, &[0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0]).is_err());
    let bad = [
        Link::standard_dh(JointKind::Revolute, f64::NAN, 0.0, 0.0, 0.0),
        Link::standard_dh(JointKind::Revolute, 0.0, 0.0, 0.0, 0.0).with_limits(1.0, -1.0),
        Link::placement(JointKind::Revolute, Matrix4::identity(), Vector3::zeros()),
        Link::placement(JointKind::Revolute, Matrix4::identity() * 2.0, Vector3::z()),
    ];
    for link in bad {
        let e = ArmModel::new("bad", vec![link]).unwrap_err();
        assert!(e.to_string().starts_with("model: link 0"), "{e}");
    }
    assert!(ArmModel::new("empty", vec![]).is_err());
}
