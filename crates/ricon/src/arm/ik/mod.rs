//! Inverse kinematics.

pub mod puma560;

pub use puma560::{pose_error, Config, Failure, IkOptions, IkResults, IkSolution, Puma560Ik};
