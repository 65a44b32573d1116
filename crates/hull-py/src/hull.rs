//! `hull.Hull`: a validated triangle mesh in the body frame.

use std::sync::{Arc, Mutex, OnceLock};

use hull_core::nalgebra::Point3;
use hull_core::{KeptPieces, OwnedHull, Scratch};
use numpy::{PyArrayDyn, PyArrayMethods, ToPyArray};
use pyo3::prelude::*;

use crate::arrays::{points, scalar, to_numpy, triangles};
use crate::errors::{argument, mesh};

/// A hull: `(n, 3)` vertices (m, body frame, Y up) and `(m, 3)` counter-clockwise triangles.
#[pyclass(module = "hull._hull", frozen, name = "Hull")]
#[derive(Clone)]
pub struct PyHull {
    /// Shared, not copied, by the solvers and results made from this hull.
    pub inner: Arc<OwnedHull<f64>>,
    closed: Result<(), hull_core::MeshError>,
    /// The mesh in `f32` for `World` bodies, built at the first `World.add_body` and shared
    /// by every body added with this hull (one copy of its triangle blocks for a fleet).
    single: Arc<OnceLock<Arc<OwnedHull<f32>>>>,
    /// Buffers sized for this hull, kept between calls so that a call does not allocate them.
    pub spare: Arc<Spare>,
}

/// Step buffers of one hull waiting to be reused: scratches for `Solver`s, `hull.compute` and
/// the threads of `compute_batch` (with no slamming history: it is forgotten when they are
/// given back), and piece storage for the results of `Solver.compute` (given back when a
/// result is dropped).
#[derive(Default)]
pub struct Spare {
    scratches: Mutex<Vec<Scratch<f64>>>,
    pieces: Mutex<Vec<KeptPieces<f64>>>,
}

/// Spare piece storages kept at most: a loop holding one result while it computes the next
/// needs one.
const SPARE_PIECES: usize = 2;

impl Spare {
    /// A scratch for `hull` (a kept one, or a new one).
    fn scratch(&self, hull: &OwnedHull<f64>) -> Scratch<f64> {
        let kept = self.scratches.lock().ok().and_then(|mut s| s.pop());
        kept.unwrap_or_else(|| Scratch::new(&hull.as_hull()))
    }

    /// Keeps `scratch` for a later call (at most one per core); its history must be empty.
    fn keep_scratch(&self, scratch: Scratch<f64>) {
        if let Ok(mut s) = self.scratches.lock()
            && s.len() < cores()
        {
            s.push(scratch);
        }
    }

    /// Piece storage for `hull` (a kept one, or a new one).
    pub fn pieces(&self, hull: &OwnedHull<f64>) -> KeptPieces<f64> {
        let kept = self.pieces.lock().ok().and_then(|mut p| p.pop());
        kept.unwrap_or_else(|| KeptPieces::new(&hull.as_hull()))
    }

    /// Keeps `pieces`' storage for a later result.
    pub fn keep_pieces(&self, mut pieces: KeptPieces<f64>) {
        if let Ok(mut p) = self.pieces.lock()
            && p.len() < SPARE_PIECES
        {
            pieces.clear();
            p.push(pieces);
        }
    }
}

/// A scratch from a hull's spares, given back to them when dropped with its slamming history
/// forgotten (so a spare never carries another solver's history).
pub struct PooledScratch {
    /// `Some` until dropped.
    scratch: Option<Scratch<f64>>,
    spare: Arc<Spare>,
}

impl std::ops::Deref for PooledScratch {
    type Target = Scratch<f64>;
    fn deref(&self) -> &Scratch<f64> {
        self.scratch.as_ref().expect("taken only when dropped")
    }
}

impl std::ops::DerefMut for PooledScratch {
    fn deref_mut(&mut self) -> &mut Scratch<f64> {
        self.scratch.as_mut().expect("taken only when dropped")
    }
}

impl Drop for PooledScratch {
    fn drop(&mut self) {
        if let Some(mut scratch) = self.scratch.take() {
            scratch.reset_history();
            self.spare.keep_scratch(scratch);
        }
    }
}

/// The cores this process may run on, asked once (the question reads files on Linux).
pub fn cores() -> usize {
    static CORES: OnceLock<usize> = OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

impl PyHull {
    pub fn from_parts(vertices: Vec<Point3<f64>>, tris: Vec<[u32; 3]>) -> PyResult<Self> {
        let inner = OwnedHull::new(vertices, tris).map_err(mesh)?;
        let closed = inner.as_hull().check_closed_alloc();
        Ok(Self { inner: Arc::new(inner), closed, single: Arc::default(), spare: Arc::default() })
    }

    /// A scratch for this hull: a spare one (building one costs tens of poses), given back
    /// when dropped.
    pub fn scratch(&self) -> PooledScratch {
        PooledScratch { scratch: Some(self.spare.scratch(&self.inner)), spare: self.spare.clone() }
    }

    /// The hull in `f32`, shared by the `World` bodies that use it.
    pub fn single_precision(&self) -> PyResult<Arc<OwnedHull<f32>>> {
        if let Some(single) = self.single.get() {
            return Ok(single.clone());
        }
        let vertices = self.inner.vertices().iter().map(|p| p.cast::<f32>()).collect();
        let built = Arc::new(OwnedHull::new(vertices, self.inner.triangles().to_vec()).map_err(mesh)?);
        // Another thread may have set it first: the one stored is the one shared.
        Ok(self.single.get_or_init(|| built).clone())
    }
}

fn rows<'py>(py: Python<'py>, data: Vec<f64>, n: usize, width: usize) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    data.to_pyarray(py).reshape(vec![n, width])
}

#[pymethods]
impl PyHull {
    #[new]
    // Both are required; a missing `triangles` is caught here to point to `from_trimesh`.
    #[pyo3(signature = (vertices, triangles = None), text_signature = "(vertices, triangles)")]
    fn py_new(vertices: &Bound<'_, PyAny>, triangles: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let Some(triangles) = triangles.filter(|t| !t.is_none()) else {
            // A mesh object where the arrays were expected: name the constructor that takes it.
            let mesh = vertices.hasattr("faces")? && vertices.hasattr("vertices")?;
            return Err(argument(match mesh {
                true => "Hull: got a mesh object; build it with hull.Hull.from_trimesh(mesh) (or Hull.load(path))",
                false => {
                    "Hull: expected vertices (n, 3) and triangles (m, 3); for a trimesh.Trimesh use hull.Hull.from_trimesh"
                }
            }));
        };
        Self::from_parts(points(vertices, "vertices")?, crate::arrays::triangles(triangles, "triangles")?)
    }

    /// A hull from a `trimesh.Trimesh` (its `vertices` and `faces`).
    /// The Wigley hull `η = (1 − (2x/L)²)(1 − (y/T)²)` (half-breadth `B/2 · η` below the
    /// waterline, vertical sides above it up to `freeboard`, a flat deck), `length` along x,
    /// `beam` along z, `draft` and `freeboard` in m, the design waterline at `y = 0`, with
    /// `nx` × `ny` panels per side below the waterline.
    #[staticmethod]
    #[pyo3(signature = (length, beam, draft, freeboard, nx = 20, ny = 8))]
    fn wigley(length: f64, beam: f64, draft: f64, freeboard: f64, nx: u32, ny: u32) -> PyResult<Self> {
        for (value, name) in [(length, "length"), (beam, "beam"), (draft, "draft"), (freeboard, "freeboard")] {
            if !(value.is_finite() && value > 0.0) {
                return Err(argument(format!("{name}: expected a positive length in m, got {value}")));
            }
        }
        if !(2..=512).contains(&nx) || !(2..=512).contains(&ny) {
            return Err(argument(format!("nx, ny: expected 2 to 512 panels, got {nx} and {ny}")));
        }
        let inner = hull_core::shapes::wigley(length, beam, draft, freeboard, nx, ny).map_err(mesh)?;
        Self::from_parts(inner.vertices().to_vec(), inner.triangles().to_vec())
    }

    #[staticmethod]
    fn from_trimesh(mesh: &Bound<'_, PyAny>) -> PyResult<Self> {
        let vertices =
            mesh.getattr("vertices").map_err(|_| argument("mesh: expected a trimesh.Trimesh (no `vertices`)"))?;
        let faces = mesh.getattr("faces").map_err(|_| argument("mesh: expected a trimesh.Trimesh (no `faces`)"))?;
        Self::from_parts(points(&vertices, "mesh.vertices")?, triangles(&faces, "mesh.faces")?)
    }

    /// A hull from an STL, OBJ, PLY or other mesh file, read with trimesh (install
    /// `hull[mesh]`). Vertices are merged as trimesh loads them.
    #[staticmethod]
    fn load(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<Self> {
        let trimesh = py
            .import("trimesh")
            .map_err(|_| argument("Hull.load needs trimesh: pip install 'hull[mesh]' (or trimesh)"))?;
        let kwargs = pyo3::types::PyDict::new(py);
        kwargs.set_item("force", "mesh")?;
        let loaded = trimesh
            .call_method("load", (path,), Some(&kwargs))
            .map_err(|e| crate::errors::MeshError::new_err(format!("could not read {path}: {e}")))?;
        Self::from_trimesh(&loaded)
    }

    /// Vertices, `(n, 3)` float64, m.
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let v = self.inner.vertices();
        rows(py, v.iter().flat_map(|p| [p.x, p.y, p.z]).collect(), v.len(), 3)
    }

    /// Triangles, `(m, 3)` int64.
    #[getter]
    fn triangles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<i64>>> {
        let t = self.inner.triangles();
        let flat: Vec<i64> = t.iter().flat_map(|t| t.map(i64::from)).collect();
        flat.to_pyarray(py).reshape(vec![t.len(), 3])
    }

    /// Enclosed volume (signed; positive for a closed outward hull), m³.
    #[getter]
    fn volume(&self) -> f64 {
        self.inner.properties().volume
    }

    /// Centroid of the enclosed volume (of the surface when the volume is zero), m.
    #[getter]
    fn centroid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        to_numpy(py, self.inner.properties().centroid.coords.as_slice())
    }

    /// Surface area, m².
    #[getter]
    fn area(&self) -> f64 {
        self.inner.properties().area
    }

    /// Bounding box as a `(2, 3)` array: `[min, max]`, m.
    #[getter]
    fn bounds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let p = self.inner.properties();
        let (lo, hi) = (p.bounds_min, p.bounds_max);
        rows(py, vec![lo.x, lo.y, lo.z, hi.x, hi.y, hi.z], 2, 3)
    }

    /// Whether every edge is shared by exactly two triangles traversing it in opposite
    /// directions (closed and consistently oriented).
    #[getter]
    fn is_closed(&self) -> bool {
        self.closed.is_ok()
    }

    /// Whether the hull is closed and faces outward (positive volume).
    #[getter]
    fn is_outward(&self) -> bool {
        self.closed.is_ok() && self.inner.properties().volume > 0.0
    }

    /// Number of zero-area triangles (kept: they carry no pressure).
    #[getter]
    fn degenerate_triangles(&self) -> usize {
        self.inner.properties().degenerate_triangles
    }

    /// Raises `MeshError` naming the first open, non-manifold or inconsistently wound edge,
    /// or the inward orientation; returns None for a closed outward hull.
    fn check(&self) -> PyResult<()> {
        self.closed.map_err(mesh)?;
        self.inner.as_hull().check_outward().map_err(mesh)
    }

    /// The inertia tensor about the centroid of the hull filled uniformly with `mass` kg,
    /// `(3, 3)`, kg·m².
    fn inertia<'py>(&self, py: Python<'py>, mass: f64) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let mass = scalar(mass, "mass")?;
        let i = self.inner.as_hull().inertia(mass).ok_or_else(|| {
            argument("inertia: the hull has no positive volume (is it closed and outward?) or is too large for float64")
        })?;
        let flat: Vec<f64> = (0..3).flat_map(|r| (0..3).map(move |c| i[(r, c)])).collect();
        rows(py, flat, 3, 3)
    }

    fn __repr__(&self) -> String {
        format!(
            "Hull({} vertices, {} triangles, volume {:.6} m³, closed: {})",
            self.inner.vertices().len(),
            self.inner.triangles().len(),
            self.inner.properties().volume,
            self.closed.is_ok()
        )
    }
}
