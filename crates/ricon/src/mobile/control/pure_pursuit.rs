//! Pure pursuit (R. C. Coulter, "Implementation of the pure pursuit path tracking algorithm",
//! CMU-RI-TR-92-01, 1992).
//!
//! The goal point is the first point of the path ahead of the rear axle's projection at distance
//! ℓ from the rear axle; with y_g its lateral coordinate in the robot frame, the arc through it
//! tangent to the heading has curvature γ = 2 y_g / ℓ², steered by φ = atan(L γ). Near the path's
//! end the goal is the end point (and ℓ its distance).

use super::{check_follower_input, Car, PathFollower, SampledPath};
use crate::error::{check_positive, Result};
use crate::spatial::wrap;

/// Pure pursuit of `path` by `car` with a fixed look-ahead distance.
#[derive(Debug, Clone, PartialEq)]
pub struct PurePursuit {
    car: Car,
    path: SampledPath,
    lookahead: f64,
    hint: Option<usize>,
    error: [f64; 3],
}

impl PurePursuit {
    /// Look-ahead distance ℓ (m, finite and > 0).
    pub fn new(car: Car, path: SampledPath, lookahead: f64) -> Result<Self> {
        check_positive("lookahead", lookahead)?;
        Ok(PurePursuit {
            car,
            path,
            lookahead,
            hint: None,
            error: [0.0; 3],
        })
    }
}

impl PathFollower for PurePursuit {
    fn step(&mut self, pose: &[f64; 3], v: f64) -> Result<f64> {
        check_follower_input(pose, v)?;
        let at = [pose[0], pose[1]];
        let p = self.path.project(at, self.hint);
        self.hint = Some(p.segment);
        self.error = [p.s, p.lateral, wrap(pose[2] - p.pose[2])];
        let g = self.path.ahead(at, &p, self.lookahead);
        let (s, c) = pose[2].sin_cos();
        let (dx, dy) = (g[0] - pose[0], g[1] - pose[1]);
        let dist2 = dx * dx + dy * dy;
        if dist2 == 0.0 {
            return Ok(0.0);
        }
        Ok(self.car.steer_for(2.0 * (c * dy - s * dx) / dist2))
    }

    fn reset(&mut self) {
        self.hint = None;
    }

    fn path_error(&self) -> [f64; 3] {
        self.error
    }
}
