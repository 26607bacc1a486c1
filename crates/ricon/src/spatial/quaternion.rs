//! Unit quaternions as orientation set, in the (w, x, y, z) order. q and −q are the same rotation;
//! the one returned has its first component of magnitude above [`SIGN_TOLERANCE`] positive: w > 0
//! except for half-turns, where w is zero up to round-off and x (then y, then z) decides.

use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion};

/// Components at or below this magnitude are round-off of a zero when choosing the sign: a
/// half-turn's w comes out as ±1e-17 from the matrix entries' round-off.
pub const SIGN_TOLERANCE: f64 = 1e-12;

/// Unit quaternion (w, x, y, z) of a rotation matrix, signed so each rotation has one form (its
/// first component of magnitude above [`SIGN_TOLERANCE`] is positive).
pub fn to_quaternion(r: &Matrix3<f64>) -> [f64; 4] {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    let c = [q.w, q.i, q.j, q.k];
    let lead = c
        .iter()
        .find(|v| v.abs() > SIGN_TOLERANCE)
        .copied()
        .unwrap_or(1.0);
    let s = if lead < 0.0 { -1.0 } else { 1.0 };
    c.map(|v| s * v)
}

/// Rotation matrix of the quaternion (w, x, y, z), normalised first. `None` for a zero quaternion.
pub fn from_quaternion(q: [f64; 4]) -> Option<Matrix3<f64>> {
    let raw = Quaternion::new(q[0], q[1], q[2], q[3]);
    let norm = raw.norm();
    (norm > 0.0 && norm.is_finite()).then(|| {
        *UnitQuaternion::from_quaternion(raw)
            .to_rotation_matrix()
            .matrix()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{rot_axis, rot_z};
    use nalgebra::Vector3;

    #[test]
    fn half_angle_form() {
        // Rot(k, θ) has quaternion (cos θ/2, k sin θ/2).
        let k = Vector3::new(2.0, -1.0, 2.0) / 3.0;
        let t = 1.3_f64;
        let q = to_quaternion(&rot_axis(&k, t));
        let expected = [
            (t / 2.0).cos(),
            k.x * (t / 2.0).sin(),
            k.y * (t / 2.0).sin(),
            k.z * (t / 2.0).sin(),
        ];
        for i in 0..4 {
            assert!((q[i] - expected[i]).abs() < 1e-15);
        }
        assert!((from_quaternion(q).unwrap() - rot_axis(&k, t)).amax() < 1e-15);
        // A half-turn keeps w = 0 exactly representable and the sign convention w ≥ 0.
        assert!(to_quaternion(&rot_z(std::f64::consts::PI))[0].abs() < 1e-15);
        assert!(from_quaternion([0.0; 4]).is_none());
    }

    #[test]
    fn half_turns_have_one_sign() {
        // Rot(k, π) is (0, k) or (0, −k): the first clear component of k decides, whatever the
        // round-off sign of w and of the components that are zero.
        use std::f64::consts::PI;
        let axes = [
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(-1.0, 0.0, 0.0),
            Vector3::new(0.0, -1.0, 0.0),
            Vector3::new(0.0, 0.0, -1.0),
            Vector3::new(0.0, -3.0, 4.0) / 5.0,
            Vector3::new(-2.0, 1.0, -2.0) / 3.0,
        ];
        for k in axes {
            let q = to_quaternion(&rot_axis(&k, PI));
            let lead = k.iter().find(|v| v.abs() > 1e-9).unwrap().signum();
            let expected = [0.0, lead * k.x, lead * k.y, lead * k.z];
            for i in 0..4 {
                assert!((q[i] - expected[i]).abs() < 1e-15, "{k:?}: {q:?}");
            }
            assert!(q[1..].iter().find(|v| v.abs() > 1e-9).unwrap() > &0.0);
            // From the other side of π the first clear component is still the positive one.
            let near = to_quaternion(&rot_axis(&k, PI - 1e-14));
            assert!((near[1] - q[1]).abs() < 1e-12 && (near[3] - q[3]).abs() < 1e-12);
        }
    }
}
