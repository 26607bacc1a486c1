//! Inverse kinematics.

pub mod puma560;

pub use puma560::{pose_error, Config, Failure, IkBatch, IkOptions, IkSolution, Puma560Ik};
