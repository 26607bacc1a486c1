//! Built-in models.

use pyo3::prelude::*;

use crate::arm::PyArmModel;

/// The canonical PUMA 560 (see the ricon.models documentation for the source of every number).
#[pyfunction]
pub fn puma560() -> PyArmModel {
    PyArmModel::from_model(ricon::arm::models::puma560())
}
