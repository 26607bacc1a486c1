//! Homogeneous transforms: Trans(x, y, z), Rot(x|y|z, θ), composition and the fast inverse
//! (Paul 1981, §1.5–1.8).

use nalgebra::{IsometryMatrix3, Matrix3, Matrix4, Rotation3, Translation3, Vector3};

use crate::error::{Error, Result};

/// A rigid motion as a rotation matrix plus a translation: the fast internal form of a
/// homogeneous transform.
pub type Pose = IsometryMatrix3<f64>;

/// Default tolerance on ‖RᵀR − I‖ (largest element) when validating rotations given by callers.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// Trans(x, y, z): pure translation.
pub fn trans(x: f64, y: f64, z: f64) -> Matrix4<f64> {
    Matrix4::new_translation(&Vector3::new(x, y, z))
}

/// Rotation by `theta` about the x axis.
pub fn rot_x(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Rotation by `theta` about the y axis.
pub fn rot_y(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Rotation by `theta` about the z axis.
pub fn rot_z(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// The homogeneous transform [R p; 0 1].
pub fn homogeneous(rotation: &Matrix3<f64>, position: &Vector3<f64>) -> Matrix4<f64> {
    let mut t = Matrix4::identity();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(rotation);
    t.fixed_view_mut::<3, 1>(0, 3).copy_from(position);
    t
}

/// Inverse of a homogeneous transform without a general matrix inverse: [Rᵀ −Rᵀp; 0 1]
/// (Paul 1981, eq. 1.27). The argument is assumed to be a valid transform.
pub fn inverse(t: &Matrix4<f64>) -> Matrix4<f64> {
    let r = t.fixed_view::<3, 3>(0, 0).transpose();
    let p = -(r * t.fixed_view::<3, 1>(0, 3));
    homogeneous(&r, &p)
}

/// The rigid motion of a homogeneous transform (no validation).
pub fn pose_from_matrix(t: &Matrix4<f64>) -> Pose {
    let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into();
    let p: Vector3<f64> = t.fixed_view::<3, 1>(0, 3).into();
    Pose::from_parts(Translation3::from(p), Rotation3::from_matrix_unchecked(r))
}

/// Check that `r` is a proper rotation: finite, orthonormal within `tol` (largest element of
/// RᵀR − I) and with determinant +1.
pub fn check_rotation(arg: &'static str, r: &Matrix3<f64>, tol: f64) -> Result<()> {
    if let Some(index) = r.iter().position(|v| !v.is_finite()) {
        return Err(Error::NonFinite {
            arg,
            index,
            value: r[index],
        });
    }
    let err = (r.transpose() * r - Matrix3::identity()).amax();
    if err > tol {
        return Err(Error::NotRotation {
            arg,
            what: "rotation matrix",
            detail: format!("RᵀR differs from I by {err:.3e}, more than the tolerance {tol:.1e}"),
        });
    }
    let det = r.determinant();
    if det < 0.0 {
        return Err(Error::NotRotation {
            arg,
            what: "rotation matrix",
            detail: format!("determinant is {det:.6}, expected +1 (a reflection was given)"),
        });
    }
    Ok(())
}

/// Check that `t` is a homogeneous transform: last row [0 0 0 1] and a proper rotation block.
pub fn check_transform(arg: &'static str, t: &Matrix4<f64>, tol: f64) -> Result<()> {
    if let Some(index) = t.iter().position(|v| !v.is_finite()) {
        // nalgebra stores column-major; report the row-major index the caller sees.
        let (row, col) = (index % 4, index / 4);
        return Err(Error::NonFinite {
            arg,
            index: row * 4 + col,
            value: t[index],
        });
    }
    let last = [t[(3, 0)], t[(3, 1)], t[(3, 2)], t[(3, 3)]];
    if last != [0.0, 0.0, 0.0, 1.0] {
        return Err(Error::NotRotation {
            arg,
            what: "homogeneous transform",
            detail: format!("last row is {last:?}, expected [0, 0, 0, 1]"),
        });
    }
    check_rotation(arg, &t.fixed_view::<3, 3>(0, 0).into(), tol).map_err(|e| match e {
        Error::NotRotation { arg, detail, .. } => Error::NotRotation {
            arg,
            what: "homogeneous transform",
            detail: format!("rotation block: {detail}"),
        },
        other => other,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn elementary_rotations_map_axes_as_paul() {
        // Rot(z, 90°) takes x to y; Rot(x, 90°) takes y to z; Rot(y, 90°) takes z to x.
        let ex = Vector3::x();
        let ey = Vector3::y();
        let ez = Vector3::z();
        assert!((rot_z(FRAC_PI_2) * ex - ey).norm() < 1e-15);
        assert!((rot_x(FRAC_PI_2) * ey - ez).norm() < 1e-15);
        assert!((rot_y(FRAC_PI_2) * ez - ex).norm() < 1e-15);
    }

    #[test]
    fn fast_inverse_matches_general_inverse() {
        let t = homogeneous(
            &(rot_x(0.3) * rot_y(-1.1) * rot_z(2.0)),
            &Vector3::new(1.0, -2.0, 0.5),
        );
        let general = t.try_inverse().unwrap();
        assert!((inverse(&t) - general).amax() < 1e-14);
    }

    #[test]
    fn validation_rejects_non_rotations() {
        let mut t = trans(1.0, 2.0, 3.0);
        assert!(check_transform("T", &t, ROTATION_TOLERANCE).is_ok());
        t[(0, 0)] = 1.1;
        assert!(matches!(
            check_transform("T", &t, ROTATION_TOLERANCE),
            Err(Error::NotRotation { .. })
        ));
        let reflection = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        let msg = check_rotation("R", &reflection, 1e-9)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("determinant"), "{msg}");
        let mut t = trans(0.0, 0.0, 0.0);
        t[(3, 0)] = 0.5;
        assert!(check_transform("T", &t, 1e-9)
            .unwrap_err()
            .to_string()
            .contains("last row"));
        t[(3, 0)] = 0.0;
        t[(1, 3)] = f64::INFINITY;
        match check_transform("T", &t, 1e-9) {
            Err(Error::NonFinite { index, .. }) => assert_eq!(index, 7),
            other => panic!("{other:?}"),
        }
    }
}
