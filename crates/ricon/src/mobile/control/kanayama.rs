//! Trajectory tracking of a unicycle (Kanayama, Kimura, Miyazaki & Noguchi, "A stable tracking
//! control method for an autonomous mobile robot", ICRA 1990).
//!
//! The error posture in the robot frame, e = [e_x, e_y, e_θ] with [e_x, e_y] = R(−θ)(p_r − p) and
//! e_θ = θ_r − θ (wrapped to [−π, π)), is driven to zero by
//!
//! v = v_r cos e_θ + K_x e_x,   ω = ω_r + v_r (K_y e_y + K_θ sin e_θ),
//!
//! for which V = (e_x² + e_y²)/2 + (1 − cos e_θ)/K_y has V̇ = −K_x e_x² − v_r K_θ sin²e_θ / K_y ≤ 0
//! when K_x, K_y, K_θ > 0 and v_r ≥ 0. The error converges only while the reference moves
//! (v_r ≢ 0: with v_r = ω_r = 0 the lateral error e_y is not corrected); [`check_moving`] refuses
//! a reference that stands still throughout. Linearised about e = 0 at ω_r = 0 the (e_y, e_θ)
//! loop has the characteristic polynomial λ² + v_r K_θ λ + v_r² K_y, critically damped for
//! K_θ = 2√K_y ([`Kanayama::critically_damped`]).

use super::{Limiter, RefPoint, UnicycleController};
use crate::error::{check_finite, check_positive, check_vector, invalid, Result};
use crate::spatial::wrap;

/// The tracking error [e_x, e_y, e_θ] of `pose` from `reference` in the robot frame.
pub fn tracking_error(pose: &[f64; 3], reference: &[f64; 3]) -> [f64; 3] {
    rotated_error(pose, pose[2].sin_cos(), reference)
}

/// [`tracking_error`] with (sin θ, cos θ) of the pose given (a loop that needs them anyway).
pub(crate) fn rotated_error(pose: &[f64; 3], (s, c): (f64, f64), reference: &[f64; 3]) -> [f64; 3] {
    let (dx, dy) = (reference[0] - pose[0], reference[1] - pose[1]);
    [
        c * dx + s * dy,
        -s * dx + c * dy,
        wrap(reference[2] - pose[2]),
    ]
}

/// Refuse reference speeds `v_ref` (m/s) that are all zero (or contain NaN/inf): Kanayama's law
/// needs a moving reference to converge.
pub fn check_moving(v_ref: &[f64]) -> Result<()> {
    check_finite("v_ref", v_ref)?;
    if v_ref.iter().all(|v| *v == 0.0) {
        return Err(invalid(
            "v_ref",
            "a reference speed not identically zero (Kanayama's law cannot correct e_y at rest)",
            "v_r = 0 throughout",
        ));
    }
    Ok(())
}

/// Kanayama's tracking law with gains (K_x, K_y, K_θ) and an optional [`Limiter`].
#[derive(Debug, Clone, PartialEq)]
pub struct Kanayama {
    kx: f64,
    ky: f64,
    ktheta: f64,
    limiter: Option<Limiter>,
    last_lyapunov: f64,
}

impl Kanayama {
    /// Gains K_x (1/s), K_y (1/m²), K_θ (1/m), each finite and > 0 (the condition of V̇ ≤ 0).
    pub fn new(kx: f64, ky: f64, ktheta: f64) -> Result<Self> {
        check_positive("kx", kx)?;
        check_positive("ky", ky)?;
        check_positive("ktheta", ktheta)?;
        Ok(Kanayama {
            kx,
            ky,
            ktheta,
            limiter: None,
            last_lyapunov: 0.0,
        })
    }

    /// The critically damped gains K_θ = 2√K_y.
    pub fn critically_damped(kx: f64, ky: f64) -> Result<Self> {
        check_positive("ky", ky)?;
        Self::new(kx, ky, 2.0 * ky.sqrt())
    }

    /// Pass every command through `limiter` (the Lyapunov decrease then holds only while the
    /// limits are not active).
    pub fn with_limiter(mut self, limiter: Limiter) -> Self {
        self.limiter = Some(limiter);
        self
    }

    /// (K_x, K_y, K_θ).
    pub fn gains(&self) -> [f64; 3] {
        [self.kx, self.ky, self.ktheta]
    }

    /// The law's commands [v, ω] for the error `e` and the reference velocities (v_r, ω_r).
    pub fn law(&self, e: &[f64; 3], v_r: f64, omega_r: f64) -> [f64; 2] {
        let (s, c) = e[2].sin_cos();
        [
            v_r * c + self.kx * e[0],
            omega_r + v_r * (self.ky * e[1] + self.ktheta * s),
        ]
    }

    /// V(e) = (e_x² + e_y²)/2 + (1 − cos e_θ)/K_y.
    pub fn lyapunov_of(&self, e: &[f64; 3]) -> f64 {
        0.5 * (e[0] * e[0] + e[1] * e[1]) + (1.0 - e[2].cos()) / self.ky
    }
}

impl UnicycleController for Kanayama {
    fn step(
        &mut self,
        _t: f64,
        pose: &[f64; 3],
        reference: &RefPoint,
        out: &mut [f64; 2],
    ) -> Result<()> {
        check_vector("pose", pose, 3)?;
        reference.check()?;
        let e = tracking_error(pose, &reference.pose);
        self.last_lyapunov = self.lyapunov_of(&e);
        *out = self.law(&e, reference.v, reference.omega);
        if let Some(l) = &mut self.limiter {
            l.apply(out);
        }
        Ok(())
    }

    fn reset(&mut self) {
        if let Some(l) = &mut self.limiter {
            l.reset();
        }
    }

    fn lyapunov(&self) -> Option<f64> {
        Some(self.last_lyapunov)
    }

    fn needs_reference_motion(&self) -> bool {
        true
    }
}
