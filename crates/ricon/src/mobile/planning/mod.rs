//! Planning for nonholonomic mobile robots (SCOPE 5.5, 5.6, 6.10).
//!
//! Chained forms of the unicycle, the kinematic car and the on-axle n-trailer, steering of chained
//! systems by sinusoids and polynomials, Kanayama–Hartman cubic spirals between postures, and the
//! shortest paths of bounded curvature of Dubins (forward only) and Reeds–Shepp (forward and
//! backward). Poses are [x, y, θ] in the floor frame (m, rad).

pub mod chained_form;
pub mod cubic_spiral;
pub mod dubins;
pub mod reeds_shepp;
pub mod segment_path;
pub mod steering;

pub use chained_form::{ChainedForm, OnAxleTrailers, Unicycle, MAX_TRAILERS};
pub use cubic_spiral::{chord_ratio, cubic_spiral, symmetric_spiral, CubicSpiral, SpiralPath};
pub use dubins::{dubins, Dubins, DubinsWord};
pub use reeds_shepp::{reeds_shepp, reeds_shepp_candidates};
pub use segment_path::{Segment, SegmentPath, Steer, MAX_SEGMENTS};
pub use steering::{sinusoid_inputs, steer_polynomial, steer_sinusoids, ChainedPath};

use crate::error::{check_finite, check_len, Result};

/// A planned path of the robot's reference point in the floor plane, by distance driven s (m):
/// the cubic spirals, Dubins and Reeds–Shepp paths here, which the path followers of
/// [`super::control`] sample ([`super::control::SampledPath::from_path`]).
pub trait PlanarPath {
    /// Distance driven over the whole path (m).
    fn length(&self) -> f64;
    /// Pose [x, y, θ] after driving distance `s` (m, clamped to [0, length]).
    fn pose(&self, s: f64) -> [f64; 3];
    /// Signed curvature (1/m, left positive) at `s`.
    fn curvature(&self, s: f64) -> f64;
    /// Whether any part of the path is driven backwards.
    fn reverses(&self) -> bool {
        false
    }

    /// Poses at the distances `s` (each finite) into `poses` (3 per distance).
    fn poses(&self, s: &[f64], poses: &mut [f64]) -> Result<()> {
        check_finite("s", s)?;
        check_len("poses", poses, 3 * s.len())?;
        for (si, out) in s.iter().zip(poses.chunks_exact_mut(3)) {
            out.copy_from_slice(&self.pose(*si));
        }
        Ok(())
    }

    /// Curvatures at the distances `s` (each finite) into `curvatures` (1/m, one per distance).
    fn curvatures(&self, s: &[f64], curvatures: &mut [f64]) -> Result<()> {
        check_finite("s", s)?;
        check_len("curvatures", curvatures, s.len())?;
        for (si, k) in s.iter().zip(curvatures) {
            *k = self.curvature(*si);
        }
        Ok(())
    }
}

impl PlanarPath for SpiralPath {
    fn length(&self) -> f64 {
        SpiralPath::length(self)
    }
    fn pose(&self, s: f64) -> [f64; 3] {
        SpiralPath::pose(self, s)
    }
    fn curvature(&self, s: f64) -> f64 {
        SpiralPath::curvature(self, s)
    }
}

impl PlanarPath for SegmentPath {
    fn length(&self) -> f64 {
        SegmentPath::length(self)
    }
    fn pose(&self, s: f64) -> [f64; 3] {
        SegmentPath::pose(self, s)
    }
    fn curvature(&self, s: f64) -> f64 {
        SegmentPath::curvature(self, s)
    }
    fn reverses(&self) -> bool {
        self.segments().iter().any(|g| g.length < 0.0)
    }
}

impl PlanarPath for Dubins {
    fn length(&self) -> f64 {
        self.path.length()
    }
    fn pose(&self, s: f64) -> [f64; 3] {
        self.path.pose(s)
    }
    fn curvature(&self, s: f64) -> f64 {
        self.path.curvature(s)
    }
}
