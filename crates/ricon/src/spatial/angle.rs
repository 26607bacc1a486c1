//! Planar angles.

use std::f64::consts::{PI, TAU};

/// The angle `a` (rad) wrapped to [−π, π).
pub fn wrap(a: f64) -> f64 {
    a - TAU * ((a + PI) / TAU).floor()
}
