//! Posture stabilisation of a unicycle by the polar-coordinate law (Aicardi, Casalino, Bicchi &
//! Balestrino, "Closed loop steering of unicycle-like vehicles via Lyapunov techniques", IEEE
//! Robotics & Automation Magazine 2(1), 1995; after Astolfi's polar coordinates).
//!
//! With the goal [x_g, y_g, θ_g], the distance ρ = ‖p_g − p‖, the bearing of the goal from the
//! robot α = atan2(Δy, Δx) − θ and the angle β = atan2(Δy, Δx) − θ_g of the line to the goal in
//! the goal frame (both wrapped), the motion is ρ̇ = −v cos α, α̇ = −ω + v sin α/ρ,
//! β̇ = v sin α/ρ, and the law
//!
//! v = k_ρ ρ cos α,   ω = k_α α + k_ρ (sin α cos α / α)(α + k_β β)
//!
//! gives V = (ρ² + α² + k_β β²)/2 with V̇ = −k_ρ ρ² cos²α − k_α α² ≤ 0: ρ, α, β → 0 (the robot
//! reaches the goal with the goal heading) whenever k_ρ > 0, k_α > 0, k_β > 0. The quotient
//! sin α/α is evaluated by its series near α = 0. Once ρ is below `tolerance` the robot is at the
//! goal and the commands are zero (α and β are undefined there).

use super::{sinc, RefPoint, UnicycleController};
use crate::error::{check_positive, check_vector, invalid, Result};
use crate::spatial::wrap;

/// The polar-coordinate posture stabiliser with gains (k_ρ, k_α, k_β).
#[derive(Debug, Clone, PartialEq)]
pub struct PolarPosture {
    k_rho: f64,
    k_alpha: f64,
    k_beta: f64,
    tolerance: f64,
    last_lyapunov: f64,
}

impl PolarPosture {
    /// Gains k_ρ (1/s), k_α (1/s), k_β (–); refused unless each is finite and > 0 (Aicardi's
    /// condition for V̇ ≤ 0). `tolerance` (m, > 0) is the distance counted as arrival.
    pub fn new(k_rho: f64, k_alpha: f64, k_beta: f64, tolerance: f64) -> Result<Self> {
        for (arg, k) in [("k_rho", k_rho), ("k_alpha", k_alpha), ("k_beta", k_beta)] {
            check_vector(arg, &[k], 1)?;
            if k <= 0.0 {
                return Err(invalid(
                    arg,
                    "k_rho > 0, k_alpha > 0 and k_beta > 0 (the condition of V̇ ≤ 0)",
                    k.to_string(),
                ));
            }
        }
        check_positive("tolerance", tolerance)?;
        Ok(PolarPosture {
            k_rho,
            k_alpha,
            k_beta,
            tolerance,
            last_lyapunov: 0.0,
        })
    }

    /// The polar coordinates [ρ, α, β] of `pose` relative to `goal`.
    pub fn polar(pose: &[f64; 3], goal: &[f64; 3]) -> [f64; 3] {
        let (dx, dy) = (goal[0] - pose[0], goal[1] - pose[1]);
        let bearing = dy.atan2(dx);
        [
            dx.hypot(dy),
            wrap(bearing - pose[2]),
            wrap(bearing - goal[2]),
        ]
    }

    /// V = (ρ² + α² + k_β β²)/2.
    pub fn lyapunov_of(&self, [rho, alpha, beta]: [f64; 3]) -> f64 {
        0.5 * (rho * rho + alpha * alpha + self.k_beta * beta * beta)
    }
}

impl UnicycleController for PolarPosture {
    /// Drives `pose` to the posture `reference.pose` (the reference velocities are not used).
    fn step(
        &mut self,
        _t: f64,
        pose: &[f64; 3],
        reference: &RefPoint,
        out: &mut [f64; 2],
    ) -> Result<()> {
        check_vector("pose", pose, 3)?;
        reference.check()?;
        let polar = Self::polar(pose, &reference.pose);
        let [rho, alpha, beta] = polar;
        if rho < self.tolerance {
            self.last_lyapunov = 0.5 * rho * rho;
            *out = [0.0; 2];
            return Ok(());
        }
        self.last_lyapunov = self.lyapunov_of(polar);
        let c = alpha.cos();
        *out = [
            self.k_rho * rho * c,
            self.k_alpha * alpha + self.k_rho * sinc(alpha) * c * (alpha + self.k_beta * beta),
        ];
        Ok(())
    }

    fn lyapunov(&self) -> Option<f64> {
        Some(self.last_lyapunov)
    }
}
