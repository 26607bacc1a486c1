//! Built-in arm models, each with the source of every number in its documentation.

pub mod puma560;

pub use puma560::{puma560, PEDESTAL_HEIGHT};
