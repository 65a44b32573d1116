//! `hull._hull`: the Python extension module. The public Python API is the `hull` package
//! (`python/hull/__init__.py`), which re-exports these classes and adds the analysis tools.

#![forbid(unsafe_code)]
#![allow(missing_docs)] // documented in python/hull/_hull.pyi, where Python users read it

mod arrays;
mod boats;
mod errors;
mod hull;
mod solver;
mod water;
mod world;

use pyo3::prelude::*;

/// What `__reduce__` returns: the function that rebuilds the object, and its arguments.
pub(crate) type Reduced<A> = PyResult<(Py<PyAny>, A)>;

/// The module's function `name`, by which pickles rebuild an object (pickle finds it again by
/// its module and name).
pub(crate) fn rebuilder(py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
    Ok(py.import("hull._hull")?.getattr(name)?.unbind())
}

#[pymodule]
fn _hull(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("HullError", py.get_type::<errors::HullError>())?;
    m.add("MeshError", py.get_type::<errors::MeshError>())?;
    m.add("WaterError", py.get_type::<errors::WaterError>())?;
    m.add("ArgumentError", py.get_type::<errors::ArgumentError>())?;
    m.add("StepError", py.get_type::<errors::StepError>())?;
    m.add("RecordError", py.get_type::<errors::RecordError>())?;
    m.add("MeshFileNotFoundError", errors::file_not_found_class(py)?)?;
    m.add("HullWarning", py.get_type::<errors::HullWarning>())?;
    let kinds: Vec<&str> = hull_core::ForceKind::ALL.iter().map(|k| k.name()).collect();
    m.add("FORCE_KINDS", pyo3::types::PyTuple::new(py, kinds)?)?;
    m.add_class::<hull::PyHull>()?;
    m.add_class::<water::FlatWater>()?;
    m.add_class::<water::AiryWaves>()?;
    m.add_class::<water::GerstnerWaves>()?;
    m.add_class::<water::Sea>()?;
    m.add_class::<water::HeightField>()?;
    m.add_class::<solver::Params>()?;
    m.add_class::<solver::Wrench>()?;
    m.add_class::<solver::Forces>()?;
    m.add_class::<solver::Solver>()?;
    m.add_class::<solver::Batch>()?;
    m.add_function(wrap_pyfunction!(solver::compute, m)?)?;
    m.add_function(wrap_pyfunction!(water::_rebuild_water, m)?)?;
    m.add_function(wrap_pyfunction!(hull::_rebuild_hull, m)?)?;
    m.add_function(wrap_pyfunction!(solver::_rebuild_params, m)?)?;
    m.add_function(wrap_pyfunction!(solver::_rebuild_wrench, m)?)?;
    m.add_function(wrap_pyfunction!(solver::_rebuild_forces, m)?)?;
    m.add_function(wrap_pyfunction!(solver::natural_radiation, m)?)?;
    m.add_class::<world::World>()?;
    m.add_class::<world::Body>()?;
    m.add_class::<world::RunResult>()?;
    m.add_class::<boats::BoatBatch>()?;
    Ok(())
}
