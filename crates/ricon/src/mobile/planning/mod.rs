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

pub use chained_form::{ChainedForm, KinematicCar, OnAxleTrailers, Unicycle, MAX_TRAILERS};
pub use cubic_spiral::{chord_ratio, cubic_spiral, symmetric_spiral, CubicSpiral, SpiralPath};
pub use dubins::{dubins, Dubins, DubinsWord};
pub use reeds_shepp::{reeds_shepp, reeds_shepp_candidates};
pub use segment_path::{Segment, SegmentPath, Steer, MAX_SEGMENTS};
pub use steering::{sinusoid_inputs, steer_polynomial, steer_sinusoids, ChainedPath};
