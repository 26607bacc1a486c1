//! Map `ricon::Error` to the exception classes of `ricon.exceptions`.

use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::PyType;

/// The `ricon.exceptions` class for an error.
fn class_name(e: &ricon::Error) -> &'static str {
    use ricon::Error::*;
    match e.root() {
        Shape { .. } => "ShapeError",
        NonFinite { .. } => "NonFiniteError",
        NotRotation { .. } => "InvalidTransformError",
        InvalidArgument { .. } => "ArgumentError",
        JointLimit { .. } => "JointLimitError",
        Unreachable { .. } => "UnreachableError",
        Singular { .. } => "SingularError",
        Model { .. } => "ModelError",
        Diverged { .. } => "DivergenceError",
        Program { .. } => "ProgramError",
        _ => "RiconError",
    }
}

/// A Python exception of the right `ricon.exceptions` class, carrying the core's message.
pub fn to_py(e: ricon::Error) -> PyErr {
    if e == ricon::Error::Interrupted {
        return PyKeyboardInterrupt::new_err("interrupted");
    }
    raise(class_name(&e), e.to_string())
}

/// A `ricon.exceptions` error of class `name` with `message`.
pub fn raise(name: &str, message: String) -> PyErr {
    Python::attach(|py| {
        let class = py
            .import("ricon.exceptions")
            .and_then(|m| m.getattr(name))
            .and_then(|c| c.cast_into::<PyType>().map_err(PyErr::from));
        match class {
            Ok(class) => PyErr::from_type(class, message),
            Err(_) => PyRuntimeError::new_err(message),
        }
    })
}

/// Extension to turn core results into Python results.
pub trait IntoPy<T> {
    fn py_err(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for ricon::Result<T> {
    fn py_err(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}

/// Issue a `ricon.exceptions` warning of class `name` with `message`.
pub fn warn(py: Python<'_>, name: &str, message: &str) -> PyResult<()> {
    let class = py
        .import("ricon.exceptions")?
        .getattr(name)?
        .cast_into::<PyType>()?;
    let text = std::ffi::CString::new(message).expect("no NUL in the message");
    PyErr::warn(py, &class, &text, 1)
}
