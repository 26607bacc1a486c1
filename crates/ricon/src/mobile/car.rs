//! The kinematic car, with its rear-axle midpoint as reference point (SCOPE 2.13, 5.5, 6.9):
//! ẋ = v cos θ, ẏ = v sin θ, θ̇ = v tan φ / L with steering |φ| ≤ φ_max. The same car is
//! planned for in chained form ([`super::planning::ChainedForm`]), steered by the path followers
//! of [`super::control`] and simulated by [`super::sim::simulate_car`]; its wheel-level model
//! (four wheels, Ackermann steering) is [`super::models::car`].

use std::f64::consts::FRAC_PI_2;

use crate::error::{check_distance, check_positive, invalid, Result};

/// A kinematic car: wheelbase and steering limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Car {
    /// Wheelbase L (m): from the rear axle to the front axle.
    pub wheelbase: f64,
    /// Steering limit φ_max (rad, in (0, π/2]).
    pub max_steer: f64,
}

impl Car {
    /// A car of `wheelbase` (m, > 0) and steering limit `max_steer` (rad, in (0, π/2)).
    pub fn new(wheelbase: f64, max_steer: f64) -> Result<Self> {
        check_distance("wheelbase", wheelbase)?;
        check_positive("max_steer", max_steer)?;
        if max_steer >= FRAC_PI_2 {
            return Err(invalid(
                "max_steer",
                "a steering limit < π/2 rad",
                max_steer.to_string(),
            ));
        }
        Ok(Car {
            wheelbase,
            max_steer,
        })
    }

    /// A car of `wheelbase` (m, > 0) whose steering is bounded only by the geometry
    /// (φ_max = π/2), as planning in chained form takes it.
    pub fn unlimited(wheelbase: f64) -> Result<Self> {
        check_distance("wheelbase", wheelbase)?;
        Ok(Car {
            wheelbase,
            max_steer: FRAC_PI_2,
        })
    }

    /// The steering angle φ = atan(L·c) that drives the curvature `c` (1/m), clipped to ±φ_max.
    pub fn steer_for(&self, curvature: f64) -> f64 {
        (self.wheelbase * curvature)
            .atan()
            .clamp(-self.max_steer, self.max_steer)
    }

    /// The turn rate θ̇ = v tan φ / L (rad/s) at rear-axle speed `v` (m/s) and steering `phi` (rad).
    pub fn turn_rate(&self, v: f64, phi: f64) -> f64 {
        v * phi.tan() / self.wheelbase
    }
}
