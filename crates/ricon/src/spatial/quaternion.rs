//! Unit quaternions as orientation set, in the (w, x, y, z) order with w ≥ 0.

use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion};

/// Unit quaternion (w, x, y, z) of a rotation matrix, with w ≥ 0 so each rotation has one form.
pub fn to_quaternion(r: &Matrix3<f64>) -> [f64; 4] {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [s * q.w, s * q.i, s * q.j, s * q.k]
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
}
