//! Euler ZYZ and roll–pitch–yaw angles, forward and inverse (Paul 1981, §2.3–2.4).

use nalgebra::Matrix3;

use super::{rot_x, rot_y, rot_z};

/// Below this |sin θ| (ZYZ) or |cos pitch| (RPY) the inverse is treated as singular.
const SINGULAR: f64 = 1e-12;

/// Euler(φ, θ, ψ) = Rot(z, φ)·Rot(y, θ)·Rot(z, ψ).
pub fn euler_zyz(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    rot_z(phi) * rot_y(theta) * rot_z(psi)
}

/// ZYZ Euler angles (φ, θ, ψ) of a rotation, with θ ∈ [0, π] and φ, ψ ∈ (−π, π].
///
/// At the singular cases θ = 0 and θ = π only φ + ψ (resp. ψ − φ) is defined; φ = 0 is returned
/// and ψ carries the whole rotation about z.
pub fn to_euler_zyz(r: &Matrix3<f64>) -> (f64, f64, f64) {
    let sin_theta = r[(0, 2)].hypot(r[(1, 2)]);
    let theta = sin_theta.atan2(r[(2, 2)]);
    if sin_theta > SINGULAR {
        let phi = r[(1, 2)].atan2(r[(0, 2)]);
        let psi = r[(2, 1)].atan2(-r[(2, 0)]);
        (phi, theta, psi)
    } else if r[(2, 2)] > 0.0 {
        (0.0, 0.0, r[(1, 0)].atan2(r[(0, 0)]))
    } else {
        (0.0, std::f64::consts::PI, r[(1, 0)].atan2(-r[(0, 0)]))
    }
}

/// RPY(roll, pitch, yaw) = Rot(z, yaw)·Rot(y, pitch)·Rot(x, roll): roll about x, then pitch about
/// y, then yaw about z, all about fixed axes (Paul's RPY(φ, θ, ψ) with φ = yaw, θ = pitch,
/// ψ = roll).
pub fn rpy(roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    rot_z(yaw) * rot_y(pitch) * rot_x(roll)
}

/// Roll, pitch, yaw of a rotation, with pitch ∈ [−π/2, π/2].
///
/// At the singular cases pitch = ±π/2 only yaw ∓ roll is defined; yaw = 0 is returned and roll
/// carries the rotation.
pub fn to_rpy(r: &Matrix3<f64>) -> (f64, f64, f64) {
    let cos_pitch = r[(0, 0)].hypot(r[(1, 0)]);
    let pitch = (-r[(2, 0)]).atan2(cos_pitch);
    if cos_pitch > SINGULAR {
        let yaw = r[(1, 0)].atan2(r[(0, 0)]);
        let roll = r[(2, 1)].atan2(r[(2, 2)]);
        (roll, pitch, yaw)
    } else if r[(2, 0)] < 0.0 {
        (r[(0, 1)].atan2(r[(1, 1)]), pitch, 0.0)
    } else {
        ((-r[(0, 1)]).atan2(r[(1, 1)]), pitch, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn zyz_round_trip_including_singular_cases() {
        for &(a, b, c) in &[(0.3, 1.2, -2.0), (-3.0, 0.01, 3.0), (1.0, PI - 1e-3, 0.5)] {
            let (p, t, s) = to_euler_zyz(&euler_zyz(a, b, c));
            assert!((p - a).abs() < 1e-12 && (t - b).abs() < 1e-12 && (s - c).abs() < 1e-12);
        }
        for &(a, b, c) in &[(0.4, 0.0, 0.3), (0.4, PI, 0.3), (-1.0, PI, 2.5)] {
            let r = euler_zyz(a, b, c);
            let (p, t, s) = to_euler_zyz(&r);
            assert_eq!(p, 0.0);
            assert!((euler_zyz(p, t, s) - r).amax() < 1e-14);
        }
    }

    #[test]
    fn rpy_round_trip_including_gimbal_lock() {
        for &(a, b, c) in &[(0.3, 1.2, -2.0), (-3.0, -1.5, 3.0), (1.0, 0.0, 0.5)] {
            let (r, p, y) = to_rpy(&rpy(a, b, c));
            assert!((r - a).abs() < 1e-12 && (p - b).abs() < 1e-12 && (y - c).abs() < 1e-12);
        }
        for &(a, b, c) in &[(0.4, FRAC_PI_2, 0.3), (0.4, -FRAC_PI_2, -0.3)] {
            let m = rpy(a, b, c);
            let (r, p, y) = to_rpy(&m);
            assert_eq!(y, 0.0);
            assert!((rpy(r, p, y) - m).amax() < 1e-14);
        }
    }
}
