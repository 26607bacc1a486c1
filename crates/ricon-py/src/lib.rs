//! Python bindings of ricon: numpy conversion, error mapping and thin wrappers; no maths here.

mod arm;
mod convert;
mod dynamics;
mod errors;
mod models;
mod transforms;

use pyo3::prelude::*;

#[pymodule]
fn _ricon(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("PEDESTAL_HEIGHT", ricon::arm::models::PEDESTAL_HEIGHT)?;
    m.add_class::<arm::PyLink>()?;
    m.add_class::<arm::PyArmModel>()?;
    m.add_class::<arm::PyIkSolution>()?;
    m.add_function(wrap_pyfunction!(arm::sr_inverse, m)?)?;
    m.add_function(wrap_pyfunction!(models::puma560, m)?)?;
    transforms::register(m)?;
    Ok(())
}
