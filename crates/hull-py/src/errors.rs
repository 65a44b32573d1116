//! The exception hierarchy: every error hull raises is a `hull.HullError`.

use pyo3::PyErr;
use pyo3::create_exception;
use pyo3::exceptions::PyFileNotFoundError;
use pyo3::exceptions::{PyException, PyUserWarning};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple, PyType};

create_exception!(hull, HullError, PyException, "The root of every error hull raises.");
create_exception!(hull, MeshError, HullError, "An invalid hull mesh (the message names the triangle, vertex or edge).");
create_exception!(hull, WaterError, HullError, "Invalid water parameters, or a query the water cannot answer.");
create_exception!(
    hull,
    ArgumentError,
    HullError,
    "An argument of the wrong shape, type or value (the message names it)."
);
create_exception!(hull, StepError, HullError, "The solver refused a step (the message says why).");
create_exception!(
    hull,
    HullWarning,
    PyUserWarning,
    "A hull that is allowed but likely not what was meant: open, or taller than it is long (Z-up?)."
);
create_exception!(hull, RecordError, HullError, "A recording could not be written (the message says why).");

pub fn record(e: hull_rapier::record::RecordError) -> PyErr {
    RecordError::new_err(e.to_string())
}

pub fn argument(message: impl Into<String>) -> PyErr {
    ArgumentError::new_err(message.into())
}

pub fn mesh(e: hull_core::MeshError) -> PyErr {
    MeshError::new_err(e.to_string())
}

pub fn water(e: hull_core::WaterError) -> PyErr {
    WaterError::new_err(e.to_string())
}

pub fn step(e: hull_core::StepError) -> PyErr {
    match e {
        hull_core::StepError::Water(w) => water(w),
        other => StepError::new_err(other.to_string()),
    }
}

/// `MeshFileNotFoundError(MeshError, FileNotFoundError)`: both a `HullError` and what Python
/// raises for a missing file. Two bases, so it is made by `type(...)` at import.
pub fn file_not_found_class<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    let bases =
        PyTuple::new(py, [py.get_type::<MeshError>().into_any(), py.get_type::<PyFileNotFoundError>().into_any()])?;
    let namespace = PyDict::new(py);
    namespace.set_item("__module__", "hull")?;
    namespace.set_item(
        "__doc__",
        "`Hull.load` on a path with no file: a `MeshError` (so a `HullError`) and a `FileNotFoundError`.",
    )?;
    py.get_type::<PyType>().call1(("MeshFileNotFoundError", bases, namespace))
}

/// The error for `Hull.load(path)` when `path` names no file.
pub fn file_not_found(py: Python<'_>, path: &str) -> PyErr {
    let message = format!("Hull.load: no such file (relative paths start in {})", cwd());
    match py.import("hull._hull").and_then(|m| m.getattr("MeshFileNotFoundError")).map(|c| c.cast_into::<PyType>()) {
        Ok(Ok(class)) => PyErr::from_type(class, (2, message, path.to_string())),
        _ => MeshError::new_err(format!("{message}: {path:?}")),
    }
}

fn cwd() -> String {
    std::env::current_dir().map_or_else(|_| "the working directory".into(), |d| d.display().to_string())
}
