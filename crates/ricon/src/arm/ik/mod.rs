//! Inverse kinematics.

pub mod numeric;
pub mod puma560;
pub mod table;

pub use numeric::{
    Damping, NumericIkStatus, NumericOptions, NumericResults, NumericSolution, Posture, PostureGoal,
};
pub use puma560::{
    pose_error, Config, Failure, IkOptions, IkResults, IkSolution, IkStatus, Puma560Ik,
};
pub use table::{SeedTable, SinCosTable};
