//! `hull.Hull`: a validated triangle mesh in the body frame.

use std::sync::{Arc, Mutex, OnceLock};

use hull_core::nalgebra::{Point3, Vector3};
use hull_core::{KeptPieces, OwnedHull, Scratch};
use numpy::{PyArrayDyn, PyArrayMethods, ToPyArray};
use pyo3::prelude::*;

use crate::arrays::{points, scalar, to_numpy, triangles};
use crate::errors::{HullWarning, argument, mesh};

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

/// Which axis of a mesh is up: hull's own Y, or the Z of CAD and naval files.
#[derive(Clone, Copy, PartialEq)]
pub enum Up {
    Y,
    Z,
}

/// `up=`: `"y"`, `"z"`, or None (Y, and a warning for a hull taller than it is long).
fn up_axis(up: Option<&str>) -> PyResult<Option<Up>> {
    match up {
        None => Ok(None),
        Some("y" | "Y") => Ok(Some(Up::Y)),
        Some("z" | "Z") => Ok(Some(Up::Z)),
        Some(other) => Err(argument(format!(
            "up: expected \"y\" (hull's axes: x forward, y up) or \"z\" (CAD and naval files: x forward, z up), got {other:?}"
        ))),
    }
}

/// How a constructor takes its mesh: the up axis and whether to flip an inside-out one.
#[derive(Clone, Copy)]
struct Reading {
    up: Option<Up>,
    fix_normals: bool,
}

impl PyHull {
    /// A hull from a mesh as read: turned to Y up, an inside-out closed mesh flipped with
    /// `fix_normals` and refused without, an open one kept with a `HullWarning`, and a
    /// warning for a hull taller than it is long when the up axis was not given.
    fn read(py: Python<'_>, mut vertices: Vec<Point3<f64>>, mut tris: Vec<[u32; 3]>, how: Reading) -> PyResult<Self> {
        if how.up == Some(Up::Z) {
            // (x, y, z) Z-up to (x, z, −y) Y-up: a proper rotation (−90° about x).
            for p in &mut vertices {
                *p = Point3::new(p.x, p.z, -p.y);
            }
        }
        let mut hull = Self::from_parts(vertices.clone(), tris.clone())?;
        let volume = hull.inner.properties().volume;
        if hull.closed.is_ok() && volume < 0.0 {
            if !how.fix_normals {
                return Err(crate::errors::MeshError::new_err(format!(
                    "Hull: the mesh is closed but inside out (signed volume {volume:.6} m³: its triangles wind \
                     clockwise seen from outside, so the water would push it down); pass fix_normals=True to flip them"
                )));
            }
            for t in &mut tris {
                t.swap(1, 2);
            }
            hull = Self::from_parts(vertices, tris)?;
        }
        if let Err(e) = hull.closed {
            let (what, advice) = match e {
                hull_core::MeshError::InconsistentOrientation { .. } => (
                    "not consistently wound",
                    "Hull.from_trimesh(mesh, fix_normals=True) or Hull.load(path, fix_normals=True) mends it",
                ),
                _ => (
                    "open",
                    "kept as it is: pressure acts on the triangles there are, right for a hull open at its deck \
                     while the water stays below the opening",
                ),
            };
            let message = format!("Hull: the mesh is {what} ({e}); {advice}. Hull.check() raises this as an error");
            PyErr::warn(py, &py.get_type::<HullWarning>(), &std::ffi::CString::new(message).unwrap_or_default(), 1)?;
        }
        let (lo, hi) = (hull.inner.properties().bounds_min, hull.inner.properties().bounds_max);
        let extent = hi - lo;
        if how.up.is_none() && extent.y > extent.x.max(extent.z) {
            let message = format!(
                "Hull: the mesh is taller ({:.3} m in y) than it is long or wide; hull's axes are Y-up. If the mesh is \
                 Z-up (CAD and naval files usually are), pass up=\"z\"; for a tall body (a spar, a buoy) pass \
                 up=\"y\" to say so",
                extent.y
            );
            PyErr::warn(py, &py.get_type::<HullWarning>(), &std::ffi::CString::new(message).unwrap_or_default(), 1)?;
        }
        Ok(hull)
    }
}

#[pymethods]
impl PyHull {
    #[new]
    // Both are required; a missing `triangles` is caught here to point to `from_trimesh`.
    #[pyo3(
        signature = (vertices, triangles = None, *, up = None, fix_normals = false),
        text_signature = "(vertices, triangles, *, up=None, fix_normals=False)"
    )]
    fn py_new(
        py: Python<'_>,
        vertices: &Bound<'_, PyAny>,
        triangles: Option<&Bound<'_, PyAny>>,
        up: Option<&str>,
        fix_normals: bool,
    ) -> PyResult<Self> {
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
        let how = Reading { up: up_axis(up)?, fix_normals };
        Self::read(py, points(vertices, "vertices")?, crate::arrays::triangles(triangles, "triangles")?, how)
    }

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

    /// A hull from a `trimesh.Trimesh` (its `vertices` and `faces`); with `fix_normals`
    /// trimesh's `repair.fix_normals` mends a copy's winding first.
    #[staticmethod]
    #[pyo3(signature = (mesh, *, up = None, fix_normals = false))]
    fn from_trimesh(py: Python<'_>, mesh: &Bound<'_, PyAny>, up: Option<&str>, fix_normals: bool) -> PyResult<Self> {
        let how = Reading { up: up_axis(up)?, fix_normals };
        let mut mesh = mesh.clone();
        if !(mesh.hasattr("vertices")? && mesh.hasattr("faces")?) {
            return Err(argument("mesh: expected a trimesh.Trimesh (with `vertices` and `faces`)"));
        }
        if fix_normals
            && mesh.hasattr("copy")?
            && let Ok(repair) = py.import("trimesh.repair")
        {
            mesh = mesh.call_method0("copy")?;
            repair.call_method1("fix_normals", (&mesh,))?;
        }
        let vertices = mesh.getattr("vertices")?;
        let faces = mesh.getattr("faces")?;
        Self::read(py, points(&vertices, "mesh.vertices")?, triangles(&faces, "mesh.faces")?, how)
    }

    /// A hull from an STL, OBJ, PLY or other mesh file, read with trimesh (install
    /// `hull[mesh]`). Vertices are merged as trimesh loads them.
    #[staticmethod]
    #[pyo3(signature = (path, *, up = None, fix_normals = false))]
    fn load(py: Python<'_>, path: &Bound<'_, PyAny>, up: Option<&str>, fix_normals: bool) -> PyResult<Self> {
        up_axis(up)?;
        let os = py.import("os")?;
        let text: String =
            os.call_method1("fspath", (path,)).and_then(|p| p.str()).map(|p| p.to_string()).map_err(|_| {
                argument(format!(
                    "path: expected a str or os.PathLike, got {}",
                    path.get_type().name().map_or("?".into(), |n| n.to_string())
                ))
            })?;
        if !std::path::Path::new(&text).is_file() {
            return Err(crate::errors::file_not_found(py, &text));
        }
        let trimesh = py
            .import("trimesh")
            .map_err(|_| argument("Hull.load needs trimesh: pip install 'hull[mesh]' (or trimesh)"))?;
        let kwargs = pyo3::types::PyDict::new(py);
        kwargs.set_item("force", "mesh")?;
        let loaded = trimesh
            .call_method("load", (path,), Some(&kwargs))
            .map_err(|e| crate::errors::MeshError::new_err(format!("could not read {text}: {e}")))?;
        Self::from_trimesh(py, &loaded, up, fix_normals)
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

    /// Centre of the enclosed volume (of the surface when the volume is zero), m: trimesh's
    /// `center_mass`, the default centre of mass everywhere in hull.
    #[getter]
    fn center_mass<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        to_numpy(py, self.inner.properties().centroid.coords.as_slice())
    }

    /// Area-weighted centroid of the surface (of the triangles' centroids), m: trimesh's
    /// `centroid`. Not the centre of the volume (`center_mass`).
    #[getter]
    fn centroid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let (v, t) = (self.inner.vertices(), self.inner.triangles());
        let (mut sum, mut area) = (Vector3::zeros(), 0.0);
        for [a, b, c] in t.iter().map(|t| t.map(|i| v[i as usize])) {
            let doubled = (b - a).cross(&(c - a)).norm();
            sum += (a.coords + b.coords + c.coords) * (doubled / 6.0);
            area += doubled / 2.0;
        }
        let centre = if area > 0.0 { sum / area } else { self.inner.properties().centroid.coords };
        to_numpy(py, centre.as_slice())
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

    pub fn __repr__(&self) -> String {
        let p = self.inner.properties();
        let closed = if self.closed.is_ok() { "True" } else { "False" };
        format!(
            "Hull({} vertices, {} triangles, volume={:?} m³, closed={closed})",
            self.inner.vertices().len(),
            self.inner.triangles().len(),
            p.volume
        )
    }

    /// Pickled as its vertices and triangles (the same bits; no warnings when rebuilt).
    fn __reduce__(&self, py: Python<'_>) -> crate::Reduced<(Vec<[f64; 3]>, Triangles)> {
        let vertices = self.inner.vertices().iter().map(|p| [p.x, p.y, p.z]).collect();
        Ok((crate::rebuilder(py, "_rebuild_hull")?, (vertices, self.inner.triangles().to_vec())))
    }
}

/// A mesh's triangles, as pickled.
type Triangles = Vec<[u32; 3]>;

/// Rebuilds a pickled `Hull`.
#[pyfunction]
pub fn _rebuild_hull(vertices: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) -> PyResult<PyHull> {
    PyHull::from_parts(vertices.into_iter().map(Point3::from).collect(), triangles)
}
