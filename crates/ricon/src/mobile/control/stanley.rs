//! The Stanley steering law (S. Thrun et al., "Stanley: the robot that won the DARPA Grand
//! Challenge", J. Field Robotics 23(9), 2006, §9.2).
//!
//! With the front axle's signed lateral distance d from the path (left positive) and the heading
//! error θ̃ = θ − θ_path at its projection, φ = −θ̃ − atan(k d / (k_s + v)): the heading term aligns
//! the wheels with the path, the second steers the front axle back to it, k_s > 0 keeping the law
//! finite at low speed. On a circle the kinematic car then settles with its front axle on the path.

use super::{check_follower_input, Car, PathFollower, SampledPath};
use crate::error::{check_positive, check_vector, invalid, Result};
use crate::spatial::wrap;

/// The Stanley law for `car` along `path` with cross-track gain k and softening speed k_s.
#[derive(Debug, Clone, PartialEq)]
pub struct Stanley {
    car: Car,
    path: SampledPath,
    gain: f64,
    softening: f64,
    hint: Option<usize>,
    error: [f64; 3],
}

impl Stanley {
    /// Cross-track gain k (1/s, > 0) and softening speed k_s (m/s, ≥ 0; > 0 to start from rest).
    pub fn new(car: Car, path: SampledPath, gain: f64, softening: f64) -> Result<Self> {
        check_positive("gain", gain)?;
        check_vector("softening", &[softening], 1)?;
        if softening < 0.0 {
            return Err(invalid(
                "softening",
                "a speed ≥ 0 m/s",
                softening.to_string(),
            ));
        }
        Ok(Stanley {
            car,
            path,
            gain,
            softening,
            hint: None,
            error: [0.0; 3],
        })
    }
}

impl PathFollower for Stanley {
    fn step(&mut self, pose: &[f64; 3], v: f64) -> Result<f64> {
        check_follower_input(pose, v)?;
        let (s, c) = pose[2].sin_cos();
        let l = self.car.wheelbase;
        let front = [pose[0] + l * c, pose[1] + l * s];
        let p = self.path.project(front, self.hint);
        self.hint = Some(p.segment);
        let heading = wrap(pose[2] - p.pose[2]);
        self.error = [p.s, p.lateral, heading];
        // atan(k d / (k_s + v)), also at k_s + v = 0.
        let cross = (self.gain * p.lateral).atan2(self.softening + v);
        let m = self.car.max_steer;
        Ok((-heading - cross).clamp(-m, m))
    }

    fn reset(&mut self) {
        self.hint = None;
    }

    fn path_error(&self) -> [f64; 3] {
        self.error
    }
}
