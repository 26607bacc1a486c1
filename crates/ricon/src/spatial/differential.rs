//! Differential translation and rotation (Paul 1981, chapter 4; SCOPE 3.2–3.5).
//!
//! A differential motion is a translation d and a rotation δ (small angles about x, y, z). Its
//! differential operator Δ satisfies dT = Δ·T when (d, δ) is given in the base frame, and
//! dT = T·ᵀΔ when it is given in the frame T.

use nalgebra::{Matrix3, Matrix4, Vector3};

/// A differential motion: translation `d` (m) and rotation `delta` (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Differential {
    pub d: Vector3<f64>,
    pub delta: Vector3<f64>,
}

/// The differential operator Δ = [[δ]ₓ d; 0 0] (Paul 1981, eq. 4.15).
pub fn delta_matrix(m: &Differential) -> Matrix4<f64> {
    let (d, r) = (m.d, m.delta);
    Matrix4::new(
        0.0, -r.z, r.y, d.x, //
        r.z, 0.0, -r.x, d.y, //
        -r.y, r.x, 0.0, d.z, //
        0.0, 0.0, 0.0, 0.0,
    )
}

/// Express a base-frame differential motion in the frame `t` (Paul 1981, eq. 4.35–4.40):
/// ᵀδ = (δ·n, δ·o, δ·a) and ᵀd = (n·(δ×p + d), o·(δ×p + d), a·(δ×p + d)),
/// so that ᵀΔ = T⁻¹·Δ·T.
pub fn delta_to_frame(t: &Matrix4<f64>, m: &Differential) -> Differential {
    let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into();
    let p: Vector3<f64> = t.fixed_view::<3, 1>(0, 3).into();
    Differential {
        d: r.transpose() * (m.delta.cross(&p) + m.d),
        delta: r.transpose() * m.delta,
    }
}

/// The differential motion, in the base frame, that takes pose `t0` to the nearby pose `t1`,
/// read off Δ = (T₁ − T₀)·T₀⁻¹ to first order: δ = vex of the skew part of R₁R₀ᵀ and
/// d = p₁ − p₀ − δ × p₀ (the rotation about the base origin also moves p₀).
pub fn tr2delta(t0: &Matrix4<f64>, t1: &Matrix4<f64>) -> Differential {
    let r0: Matrix3<f64> = t0.fixed_view::<3, 3>(0, 0).into();
    let r1: Matrix3<f64> = t1.fixed_view::<3, 3>(0, 0).into();
    let p0: Vector3<f64> = t0.fixed_view::<3, 1>(0, 3).into();
    let p1: Vector3<f64> = t1.fixed_view::<3, 1>(0, 3).into();
    let e = r1 * r0.transpose();
    let delta = 0.5
        * Vector3::new(
            e[(2, 1)] - e[(1, 2)],
            e[(0, 2)] - e[(2, 0)],
            e[(1, 0)] - e[(0, 1)],
        );
    Differential {
        d: p1 - p0 - delta.cross(&p0),
        delta,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{homogeneous, inverse, rpy};

    fn sample() -> (Matrix4<f64>, Differential) {
        let t = homogeneous(&rpy(0.4, -0.7, 1.9), &Vector3::new(0.3, -1.2, 2.0));
        let m = Differential {
            d: Vector3::new(1e-3, -2e-3, 0.5e-3),
            delta: Vector3::new(-1e-3, 0.4e-3, 2e-3),
        };
        (t, m)
    }

    #[test]
    fn frame_change_matches_similarity_transform() {
        // Paul's component formulas against the matrix identity ᵀΔ = T⁻¹ Δ T.
        let (t, m) = sample();
        let direct = inverse(&t) * delta_matrix(&m) * t;
        assert!((delta_matrix(&delta_to_frame(&t, &m)) - direct).amax() < 1e-15);
    }

    #[test]
    fn tr2delta_recovers_the_motion_that_made_dt() {
        let (t, m) = sample();
        let t1 = t + delta_matrix(&m) * t;
        let got = tr2delta(&t, &t1);
        assert!((got.d - m.d).amax() < 1e-12);
        assert!((got.delta - m.delta).amax() < 1e-12);
    }
}
