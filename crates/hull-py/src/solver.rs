//! `hull.compute`, `hull.Solver`, `hull.Params`, `hull.Forces`.

use hull_core::nalgebra::{Isometry3, Point3, Translation3, Vector3};
use hull_core::{
    BodyMotion, BodyPose, Fluid, ForceBreakdown, ForceKind, HydrodynamicParams, KeptPieces, Real, Scratch, StepInput,
    Submerged, WaterForces, WaterlineSegment,
};
use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyDictMethods};
use std::sync::OnceLock;

use crate::arrays::{Seconds, floats, scalar, to_numpy, vec3, vectors};
use crate::errors::{argument, step};
use crate::hull::{PooledScratch, PyHull};
use crate::water::{Water, water_of};

fn array3<'py>(py: Python<'py>, v: &Vector3<f64>) -> Bound<'py, PyArrayDyn<f64>> {
    to_numpy(py, v.as_slice())
}

/// The names of the hydrodynamic terms, which `Params` takes as keywords.
fn term_names() -> Vec<&'static str> {
    ForceKind::ALL.into_iter().filter(|k| k.is_hydrodynamic()).map(ForceKind::name).collect()
}

/// Applies one keyword of `Params` to `params`: None/False off, True the term's defaults, a
/// dict overriding its coefficients by name.
fn set_term(params: &mut HydrodynamicParams<f64>, kind: ForceKind, value: &Bound<'_, PyAny>) -> PyResult<()> {
    let name = kind.name();
    if value.is_none() {
        params.set_on(kind, false);
        return Ok(());
    }
    if let Ok(flag) = value.extract::<bool>() {
        // True: the defaults, whatever was there.
        params.set_on(kind, false);
        params.set_on(kind, flag);
        return Ok(());
    }
    let dict = value
        .cast::<PyDict>()
        .map_err(|_| argument(format!("{name}: expected None, a bool or a dict of coefficients")))?;
    params.set_on(kind, false);
    params.set_on(kind, true);
    let fields = HydrodynamicParams::<f64>::coefficient_names(kind);
    for (k, v) in dict.iter() {
        let key: String = k.extract().map_err(|_| argument(format!("{name}: keys must be strings")))?;
        let x: f64 = v.extract().map_err(|_| argument(format!("{name}.{key}: expected a number")))?;
        let x = scalar(x, &format!("{name}.{key}"))?;
        params
            .set_coefficient(kind, &key, x)
            .map_err(|_| argument(format!("{name}: unknown coefficient {key:?} (expected one of {fields:?})")))?;
    }
    Ok(())
}

/// Which hydrodynamic forces act, and their coefficients (see `hull_core::hydrodynamics`).
///
/// Each keyword (a hydrodynamic force kind's name) takes `None`/`False` (off), `True` (the
/// documented defaults) or a dict of coefficients overriding the defaults. A kind not given
/// keeps its default: on, except damping.
#[pyclass(module = "hull._hull", frozen)]
#[derive(Clone)]
pub struct Params(pub HydrodynamicParams<f64>);

#[pymethods]
impl Params {
    #[new]
    #[pyo3(signature = (**terms))]
    fn py_new(terms: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut params = HydrodynamicParams::<f64>::default();
        for (key, value) in terms.into_iter().flat_map(|t| t.iter()) {
            let name: String = key.extract()?;
            let kind = ForceKind::from_name(&name).filter(|k| k.is_hydrodynamic()).ok_or_else(|| {
                argument(format!("Params: unknown term {name:?} (expected one of {:?})", term_names()))
            })?;
            set_term(&mut params, kind, &value)?;
        }
        params.validate().map_err(step)?;
        Ok(Self(params))
    }

    /// Every hydrodynamic term off: hydrostatics only.
    #[staticmethod]
    fn hydrostatics_only() -> Self {
        Self(HydrodynamicParams::none())
    }

    /// Which terms are on.
    #[getter]
    fn enabled(&self) -> Vec<&'static str> {
        ForceKind::ALL.into_iter().filter(|k| k.is_hydrodynamic() && self.0.is_on(*k)).map(ForceKind::name).collect()
    }

    /// The coefficients of each term that is on, by name: `{"viscous": {"form_factor": 0.0, …}, …}`.
    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for kind in ForceKind::ALL.into_iter().filter(|k| k.is_hydrodynamic() && self.0.is_on(*k)) {
            let term = PyDict::new(py);
            for name in HydrodynamicParams::<f64>::coefficient_names(kind) {
                if let Some(value) = self.0.coefficient(kind, name) {
                    term.set_item(*name, value)?;
                }
            }
            out.set_item(kind.name(), term)?;
        }
        Ok(out)
    }

    fn __repr__(&self) -> String {
        let names: Vec<String> = self.enabled().iter().map(|n| format!("'{n}'")).collect();
        format!("Params(enabled=[{}])", names.join(", "))
    }

    /// Equal when every term's switch and coefficient is.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Params>().is_ok_and(|o| o.get().0 == self.0)
    }

    /// Pickled as the keywords that rebuild it: each term off, or its coefficients.
    fn __reduce__<'py>(&self, py: Python<'py>) -> crate::Reduced<(Bound<'py, PyDict>,)> {
        let terms = PyDict::new(py);
        let coefficients = self.coefficients(py)?;
        for kind in ForceKind::ALL.into_iter().filter(|k| k.is_hydrodynamic()) {
            match coefficients.get_item(kind.name())? {
                Some(c) => terms.set_item(kind.name(), c)?,
                None => terms.set_item(kind.name(), false)?,
            }
        }
        Ok((crate::rebuilder(py, "_rebuild_params")?, (terms,)))
    }
}

/// Rebuilds a pickled `Params`.
#[pyfunction]
pub fn _rebuild_params(terms: &Bound<'_, PyDict>) -> PyResult<Params> {
    Params::py_new(Some(terms))
}

/// A force (N) and a torque about the centre of mass (N·m), world frame.
#[pyclass(module = "hull._hull", frozen)]
#[derive(Clone)]
pub struct Wrench {
    force: Vector3<f64>,
    torque: Vector3<f64>,
}

#[pymethods]
impl Wrench {
    /// Force, N, `(3,)`.
    #[getter]
    fn force<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        array3(py, &self.force)
    }
    /// Torque about the centre of mass, N·m, `(3,)`.
    #[getter]
    fn torque<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        array3(py, &self.torque)
    }
    fn __repr__(&self) -> String {
        format!("Wrench(force={:?}, torque={:?})", self.force.as_slice(), self.torque.as_slice())
    }
    fn __reduce__(&self, py: Python<'_>) -> crate::Reduced<([f64; 3], [f64; 3])> {
        Ok((crate::rebuilder(py, "_rebuild_wrench")?, (self.force.into(), self.torque.into())))
    }
}

/// Rebuilds a pickled `Wrench`.
#[pyfunction]
pub fn _rebuild_wrench(force: [f64; 3], torque: [f64; 3]) -> Wrench {
    Wrench { force: force.into(), torque: torque.into() }
}

/// A pickled `Forces`: `(force, torque, breakdown, wetted area, waterline length, centre of
/// mass, hydrostatic volume, pieces)`, the pieces read (corners, depths, waterline, volume,
/// centre) or `None`.
type ForcesState = (
    [f64; 3],
    [f64; 3],
    Vec<(String, [f64; 3], [f64; 3])>,
    f64,
    f64,
    [f64; 3],
    f64,
    Option<(Vec<f64>, Vec<f64>, Vec<f64>, f64, [f64; 3])>,
);

/// Rebuilds a pickled `Forces` (its pieces read).
#[pyfunction]
pub fn _rebuild_forces(state: ForcesState) -> PyResult<Forces> {
    let (force, torque, breakdown, wetted_area, waterline_length, com, hydrostatic_volume, pieces) = state;
    let breakdown = breakdown
        .into_iter()
        .map(|(name, f, t)| {
            let kind =
                ForceKind::from_name(&name).ok_or_else(|| argument(format!("Forces state: unknown kind {name:?}")))?;
            Ok((kind.name(), Wrench { force: f.into(), torque: t.into() }))
        })
        .collect::<PyResult<_>>()?;
    let pieces = match pieces {
        None => Pieces::None,
        Some((submerged, depths, waterline, volume, center)) => {
            Pieces::Read(Read { submerged, depths, waterline, volume, center: Point3::from(center) })
        }
    };
    Ok(Forces {
        force: force.into(),
        torque: torque.into(),
        breakdown,
        wetted_area,
        waterline_length,
        center_of_mass: Point3::from(com),
        hydrostatic_volume,
        pieces,
    })
}

/// The result of one step.
#[pyclass(module = "hull._hull", frozen)]
pub struct Forces {
    force: Vector3<f64>,
    torque: Vector3<f64>,
    breakdown: Vec<(&'static str, Wrench)>,
    wetted_area: f64,
    waterline_length: f64,
    center_of_mass: Point3<f64>,
    /// The hydrostatic force's vertical component over `ρ g`: the displaced volume when the
    /// step kept no pieces.
    hydrostatic_volume: f64,
    pieces: Pieces,
}

/// A step's pieces as `Forces` holds them.
enum Pieces {
    /// The step kept none.
    None,
    /// Read already (a `World` step, whose bodies may have several hulls).
    Read(Read),
    /// As the step left them, read at the first access (`keep_pieces=True`: a loop reading
    /// the forces alone never pays for turning every piece to the world). The storage goes
    /// back to the hull's spares when the result is dropped.
    Kept(Box<Kept>),
    /// Not kept by the step (the default of `Solver.compute` and `compute`): computed again,
    /// on the same inputs, at the first access.
    Deferred(Box<Deferred>),
}

/// What a step's pieces depend on: the hull, the water (an immutable Python object), the
/// pose and the time; computed again from them when first read, the same bits.
struct Deferred {
    hull: PyHull,
    water: Py<PyAny>,
    pose: Isometry3<f64>,
    motion: Motion,
    kept: OnceLock<Kept>,
}

impl Deferred {
    fn resolve(&self, py: Python<'_>) -> PyResult<&Kept> {
        if let Some(kept) = self.kept.get() {
            return Ok(kept);
        }
        let water = water_of(self.water.bind(py))?;
        let mut scratch = self.hull.scratch();
        // The cut depends on the pose, the water and the time alone: hydrostatics suffices.
        let m = Motion { params: HydrodynamicParams::none(), ..self.motion };
        py.detach(|| step_on(&mut scratch, &self.hull, water, self.pose, &m, true)).map_err(step)?;
        let kept = Kept::take(&self.hull, &mut scratch);
        Ok(self.kept.get_or_init(|| kept))
    }
}

struct Kept {
    hull: PyHull,
    /// `Some` until the result is dropped.
    pieces: Option<KeptPieces<f64>>,
    displacement: OnceLock<(f64, Point3<f64>)>,
    submerged: OnceLock<(Vec<f64>, Vec<f64>)>,
    waterline: OnceLock<Vec<f64>>,
}

/// Pieces turned to world arrays: corners, depths and waterline points flat, m; the displaced
/// volume, m³, and its centre, world.
#[derive(Default)]
struct Read {
    submerged: Vec<f64>,
    depths: Vec<f64>,
    waterline: Vec<f64>,
    volume: f64,
    center: Point3<f64>,
}

impl Read {
    /// Adds one hull's submerged triangles, relative to the centre of mass `g` (world
    /// orientation).
    fn add_submerged<T: Real>(&mut self, g: &Point3<f64>, submerged: Submerged<'_, T>) {
        // Sized once: growing by doubling reallocates (and, this large, maps fresh pages) often.
        self.submerged.reserve(9 * submerged.len());
        self.depths.reserve(3 * submerged.len());
        // `for_each`: the iterator's `fold` turns a block at a time (a `for` loop, piece by piece).
        submerged.into_iter().for_each(|t| {
            for p in &t.points {
                self.submerged.extend_from_slice(&world(g, p));
            }
            self.depths.extend_from_slice(&t.depths.map(Real::to_f64));
        });
    }

    /// Adds one hull's waterline segments, relative to `g`.
    fn add_waterline<T: Real>(&mut self, g: &Point3<f64>, segments: &[WaterlineSegment<T>]) {
        self.waterline.reserve(6 * segments.len());
        for s in segments {
            for p in &s.points {
                self.waterline.extend_from_slice(&world(g, p));
            }
        }
    }

    /// Adds one hull's pieces, relative to `g`.
    fn add<T: Real>(&mut self, g: &Point3<f64>, submerged: Submerged<'_, T>, segments: &[WaterlineSegment<T>]) {
        self.add_submerged(g, submerged);
        self.add_waterline(g, segments);
        let (volume, moment) = displacement(submerged);
        // The centre accumulates as a moment until `finish`.
        self.volume += volume;
        self.center += moment;
    }

    /// The centre from the summed moments.
    fn finish(mut self, g: &Point3<f64>) -> Self {
        self.center = centre(g, self.volume, self.center.coords);
        self
    }
}

/// A point `p` relative to `g` in the world, as `[x, y, z]`, m.
fn world<T: Real>(g: &Point3<f64>, p: &Vector3<T>) -> [f64; 3] {
    [g.x + p.x.to_f64(), g.y + p.y.to_f64(), g.z + p.z.to_f64()]
}

/// The displaced volume of `pieces`, m³, and its first moment about the centre of mass.
fn displacement<T: Real>(pieces: Submerged<'_, T>) -> (f64, Vector3<f64>) {
    let d = pieces.displacement();
    let volume = d.volume.to_f64();
    (volume, d.center.map(Real::to_f64) * volume)
}

/// The centre of a volume from its moment about `g` (`g` itself for no volume).
fn centre(g: &Point3<f64>, volume: f64, moment: Vector3<f64>) -> Point3<f64> {
    if volume != 0.0 { g + moment / volume } else { *g }
}

impl Drop for Kept {
    fn drop(&mut self) {
        if let Some(pieces) = self.pieces.take() {
            self.hull.spare.keep_pieces(pieces);
        }
    }
}

impl Kept {
    /// The pieces `scratch`'s last step kept, swapped out into storage from `hull`'s spares.
    fn take(hull: &PyHull, scratch: &mut Scratch<f64>) -> Self {
        let mut pieces = hull.spare.pieces(&hull.inner);
        scratch.swap_pieces(&mut pieces);
        Self {
            hull: hull.clone(),
            pieces: Some(pieces),
            displacement: OnceLock::new(),
            submerged: OnceLock::new(),
            waterline: OnceLock::new(),
        }
    }

    fn pieces(&self) -> &KeptPieces<f64> {
        self.pieces.as_ref().expect("kept pieces are taken only when the result is dropped")
    }

    fn submerged(&self) -> PyResult<Submerged<'_, f64>> {
        // Kept for this very hull (the solver's): the hull check passes.
        self.pieces().submerged(&self.hull.inner.as_hull()).map_err(step)
    }

    fn displacement(&self, g: &Point3<f64>) -> PyResult<(f64, Point3<f64>)> {
        if let Some(d) = self.displacement.get() {
            return Ok(*d);
        }
        let (volume, moment) = displacement(self.submerged()?);
        Ok(*self.displacement.get_or_init(|| (volume, centre(g, volume, moment))))
    }

    fn read_submerged(&self, g: &Point3<f64>) -> PyResult<&(Vec<f64>, Vec<f64>)> {
        if let Some(read) = self.submerged.get() {
            return Ok(read);
        }
        let mut read = Read::default();
        read.add_submerged(g, self.submerged()?);
        Ok(self.submerged.get_or_init(|| (read.submerged, read.depths)))
    }

    fn read_waterline(&self, g: &Point3<f64>) -> &[f64] {
        self.waterline.get_or_init(|| {
            let mut read = Read::default();
            read.add_waterline(g, self.pieces().waterline());
            read.waterline
        })
    }
}

impl Forces {
    /// `Solver.compute`'s result, its pieces kept or deferred.
    fn kept(out: &WaterForces<f64>, pieces: Pieces, specific_weight: f64) -> Self {
        let mut forces = Self::from_parts(
            out.force,
            out.torque,
            &out.breakdown,
            out.wetted_area,
            out.waterline_length,
            out.center_of_mass,
            specific_weight,
            None::<[(Submerged<'_, f64>, &[WaterlineSegment<f64>]); 0]>,
        );
        forces.pieces = pieces;
        forces
    }

    /// From any scalar's results (the rapier world runs in `f32`); `pieces` holds each hull's
    /// submerged triangles and waterline if the step kept them. Without them the displaced volume comes from the
    /// hydrostatic force, `V = F_y / (ρ g)` (the same sum as the pieces', `−Σ c_y Σd / 6`),
    /// and the centre of buoyancy is not known.
    #[allow(clippy::too_many_arguments)]
    pub fn from_parts<'a, T: Real>(
        force: Vector3<T>,
        torque: Vector3<T>,
        breakdown: &ForceBreakdown<T>,
        wetted_area: T,
        waterline_length: T,
        center_of_mass: Point3<T>,
        specific_weight: f64,
        pieces: Option<impl IntoIterator<Item = (Submerged<'a, T>, &'a [WaterlineSegment<T>])>>,
    ) -> Self {
        let f = |v: Vector3<T>| v.map(Real::to_f64);
        let g = Point3::from(f(center_of_mass.coords));
        let pieces = match pieces {
            None => Pieces::None,
            Some(hulls) => {
                let mut read = Read::default();
                for (submerged, segments) in hulls {
                    read.add(&g, submerged, segments);
                }
                Pieces::Read(read.finish(&g))
            }
        };
        let hydrostatic = breakdown[ForceKind::Hydrostatic].force.y.to_f64();
        let breakdown =
            breakdown.iter().map(|(k, w)| (k.name(), Wrench { force: f(w.force), torque: f(w.torque) })).collect();
        Self {
            force: f(force),
            torque: f(torque),
            breakdown,
            wetted_area: wetted_area.to_f64(),
            waterline_length: waterline_length.to_f64(),
            center_of_mass: g,
            hydrostatic_volume: if specific_weight > 0.0 { hydrostatic / specific_weight } else { 0.0 },
            pieces,
        }
    }
}

/// The error for reading the pieces of a step that kept none.
fn no_pieces(what: &str) -> PyErr {
    crate::errors::StepError::new_err(format!(
        "Forces.{what} needs the submerged triangles, and this step kept none: set body.keep_pieces = True"
    ))
}

impl Forces {
    /// The kept pieces, computed now if they were deferred; `None` for the other storages.
    fn kept_pieces(&self, py: Python<'_>) -> PyResult<Option<&Kept>> {
        match &self.pieces {
            Pieces::Kept(kept) => Ok(Some(kept)),
            Pieces::Deferred(deferred) => deferred.resolve(py).map(Some),
            Pieces::None | Pieces::Read(_) => Ok(None),
        }
    }

    /// The displaced volume and its centre, `None` for the centre without pieces.
    fn displacement(&self, py: Python<'_>) -> PyResult<(f64, Option<Point3<f64>>)> {
        if let Some(kept) = self.kept_pieces(py)? {
            let (volume, center) = kept.displacement(&self.center_of_mass)?;
            return Ok((volume, Some(center)));
        }
        Ok(match &self.pieces {
            Pieces::Read(read) => (read.volume, Some(read.center)),
            _ => (self.hydrostatic_volume, None),
        })
    }

    /// The submerged triangles' corners and depths, flat, world, m.
    fn submerged(&self, py: Python<'_>, what: &str) -> PyResult<(&[f64], &[f64])> {
        if let Some(kept) = self.kept_pieces(py)? {
            let (corners, depths) = kept.read_submerged(&self.center_of_mass)?;
            return Ok((corners, depths));
        }
        match &self.pieces {
            Pieces::Read(read) => Ok((&read.submerged, &read.depths)),
            _ => Err(no_pieces(what)),
        }
    }

    /// The waterline segments' ends, flat, world, m.
    fn waterline_points(&self, py: Python<'_>) -> PyResult<&[f64]> {
        if let Some(kept) = self.kept_pieces(py)? {
            return Ok(kept.read_waterline(&self.center_of_mass));
        }
        match &self.pieces {
            Pieces::Read(read) => Ok(&read.waterline),
            _ => Err(no_pieces("waterline")),
        }
    }
}

#[pymethods]
impl Forces {
    /// Total force, world frame, N, `(3,)`.
    #[getter]
    fn force<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        array3(py, &self.force)
    }
    /// Total torque about the centre of mass, world frame, N·m, `(3,)`.
    #[getter]
    fn torque<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        array3(py, &self.torque)
    }
    /// Force and torque per kind (the names of `hull.FORCE_KINDS`, in that order).
    #[getter]
    fn breakdown<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, w) in &self.breakdown {
            d.set_item(*name, w.clone())?;
        }
        Ok(d)
    }
    /// Wetted (submerged) area, m².
    #[getter]
    fn wetted_area(&self) -> f64 {
        self.wetted_area
    }
    /// Total length of the waterline curves, m.
    #[getter]
    fn waterline_length(&self) -> f64 {
        self.waterline_length
    }
    /// Displaced volume, m³ (exact in flat water; in waves the volume the hydrostatic force
    /// corresponds to).
    #[getter]
    fn displaced_volume(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.displacement(py)?.0)
    }
    /// Centre of buoyancy, world, m (flat water; see `displaced_volume`).
    #[getter]
    fn center_of_buoyancy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let center = self.displacement(py)?.1.ok_or_else(|| no_pieces("center_of_buoyancy"))?;
        Ok(array3(py, &center.coords))
    }
    /// The centre of mass the torques are about, world, m.
    #[getter]
    fn center_of_mass<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        array3(py, &self.center_of_mass.coords)
    }
    /// Submerged triangles, world, `(k, 3, 3)`, m.
    #[getter]
    fn submerged_triangles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let (corners, _) = self.submerged(py, "submerged_triangles")?;
        corners.to_pyarray(py).reshape(vec![corners.len() / 9, 3, 3])
    }
    /// Depth below the water at each corner of the submerged triangles, `(k, 3)`, m.
    #[getter]
    fn submerged_depths<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let (_, depths) = self.submerged(py, "submerged_depths")?;
        depths.to_pyarray(py).reshape(vec![depths.len() / 3, 3])
    }
    /// Waterline segments, world, `(s, 2, 3)`, m.
    #[getter]
    fn waterline<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let points = self.waterline_points(py)?;
        points.to_pyarray(py).reshape(vec![points.len() / 6, 2, 3])
    }
    /// The waterplane's moments from the waterline, by Green's theorem over its closed
    /// loops, horizontal coordinates relative to `(x0, z0)` (world, m): `(A, ∫x dA, ∫z dA,
    /// ∫x² dA, ∫z² dA, ∫xz dA)`, m² to m⁴, signed so that `A ≥ 0` (every segment is oriented
    /// alike by the cut). For the analysis (`equilibrium`, `gz_curve`, `hydrostatics`).
    fn _waterplane_moments(&self, py: Python<'_>, x0: f64, z0: f64) -> PyResult<(f64, f64, f64, f64, f64, f64)> {
        let points = self.waterline_points(py)?;
        let [mut a, mut sx, mut sz, mut ixx, mut izz, mut ixz] = [0.0; 6];
        for s in points.chunks_exact(6) {
            let (x1, z1, x2, z2) = (s[0] - x0, s[2] - z0, s[3] - x0, s[5] - z0);
            let c = x1 * z2 - x2 * z1;
            a += c;
            sx += c * (x1 + x2);
            sz += c * (z1 + z2);
            ixx += c * (x1 * x1 + x1 * x2 + x2 * x2);
            izz += c * (z1 * z1 + z1 * z2 + z2 * z2);
            ixz += c * (2.0 * x1 * z1 + x1 * z2 + x2 * z1 + 2.0 * x2 * z2);
        }
        let sign = if a < 0.0 { -1.0 } else { 1.0 };
        Ok((sign * a / 2.0, sign * sx / 6.0, sign * sz / 6.0, sign * ixx / 12.0, sign * izz / 12.0, sign * ixz / 24.0))
    }

    /// Pickled with its pieces read (they are the result's, not a solver's).
    fn __reduce__(&self, py: Python<'_>) -> crate::Reduced<(ForcesState,)> {
        let pieces = match &self.pieces {
            Pieces::None => None,
            _ => {
                let (corners, depths) = self.submerged(py, "submerged_triangles")?;
                let (volume, center) = self.displacement(py)?;
                let center = center.unwrap_or(self.center_of_mass);
                Some((
                    corners.to_vec(),
                    depths.to_vec(),
                    self.waterline_points(py)?.to_vec(),
                    volume,
                    center.coords.into(),
                ))
            }
        };
        let breakdown = self.breakdown.iter().map(|(n, w)| (n.to_string(), w.force.into(), w.torque.into())).collect();
        let state = (
            self.force.into(),
            self.torque.into(),
            breakdown,
            self.wetted_area,
            self.waterline_length,
            self.center_of_mass.coords.into(),
            self.hydrostatic_volume,
            pieces,
        );
        Ok((crate::rebuilder(py, "_rebuild_forces")?, (state,)))
    }

    fn __repr__(&self) -> String {
        format!(
            "Forces(force={:?}, torque={:?}, wetted_area={:.6})",
            self.force.as_slice(),
            self.torque.as_slice(),
            self.wetted_area
        )
    }
}

/// The keyword arguments shared by `compute`, `Solver.compute` and `Solver.compute_batch`.
#[derive(Clone, Copy)]
struct Motion {
    linear_velocity: Vector3<f64>,
    angular_velocity: Vector3<f64>,
    center_of_mass: Point3<f64>,
    time: f64,
    params: HydrodynamicParams<f64>,
    dt: f64,
    mass: f64,
}

#[allow(clippy::too_many_arguments)]
fn motion(
    hull: &PyHull,
    water: &Water,
    linear_velocity: Option<&Bound<'_, PyAny>>,
    angular_velocity: Option<&Bound<'_, PyAny>>,
    center_of_mass: Option<&Bound<'_, PyAny>>,
    time: f64,
    params: Option<&Bound<'_, PyAny>>,
    dt: Option<f64>,
    mass: Option<f64>,
) -> PyResult<Motion> {
    let opt_vec = |v: Option<&Bound<'_, PyAny>>, name: &str| v.map_or(Ok(Vector3::zeros()), |v| vec3(v, name));
    let mut params = match params {
        None => HydrodynamicParams::default(),
        Some(p) if p.is_none() => HydrodynamicParams::default(),
        Some(p) => p.cast::<Params>().map_err(|_| argument("params: expected hull.Params or None"))?.get().0,
    };
    // Slamming follows a triangle from one step to the next: it needs the step.
    let dt = match dt {
        Some(dt) => {
            let dt = scalar(dt, "dt")?;
            if dt <= 0.0 {
                return Err(argument(format!("dt: expected a positive time step, got {dt}")));
            }
            dt
        }
        None => {
            params.slamming = None;
            1.0
        }
    };
    let mass = match mass {
        Some(m) => scalar(m, "mass")?,
        None => water.spec.density * hull.inner.properties().volume.max(0.0),
    };
    Ok(Motion {
        linear_velocity: opt_vec(linear_velocity, "linear_velocity")?,
        angular_velocity: opt_vec(angular_velocity, "angular_velocity")?,
        center_of_mass: match center_of_mass {
            Some(c) if !c.is_none() => Point3::from(vec3(c, "center_of_mass")?),
            _ => hull.inner.properties().centroid,
        },
        time: scalar(time, "time")?,
        params,
        dt,
        mass,
    })
}

fn fluid(water: &Water) -> Fluid<f64> {
    Fluid { density: water.spec.density, gravity: water.spec.gravity }
}

/// Preallocated buffers for repeated steps of one hull (and its slamming history).
#[pyclass(module = "hull._hull")]
pub struct Solver {
    hull: PyHull,
    scratch: PooledScratch,
}

impl Solver {
    /// One step at `pose` on the solver's scratch (see [`step_on`]).
    fn step(
        &mut self,
        water: &Water,
        pose: Isometry3<f64>,
        m: &Motion,
        pieces: bool,
    ) -> Result<WaterForces<f64>, hull_core::StepError> {
        step_on(&mut self.scratch, &self.hull, water, pose, m, pieces)
    }
}

/// One step of `hull` at `pose` on `scratch`; with `pieces` the submerged triangles and
/// waterline are kept in the scratch for `Forces` (the batch, which returns the forces
/// alone, keeps none: the same forces).
fn step_on(
    scratch: &mut Scratch<f64>,
    hull: &PyHull,
    water: &Water,
    pose: Isometry3<f64>,
    m: &Motion,
    pieces: bool,
) -> Result<WaterForces<f64>, hull_core::StepError> {
    let motion = BodyMotion { linear_velocity: m.linear_velocity, angular_velocity: m.angular_velocity, mass: m.mass };
    let input = StepInput::new(BodyPose::new(pose, m.center_of_mass), &water.surface)
        .time(m.time)
        .dt(m.dt)
        .motion(motion)
        .fluid(fluid(water))
        .params(m.params);
    let hull = hull.inner.as_hull();
    if pieces { scratch.compute_with_pieces(&hull, &input) } else { scratch.compute(&hull, &input) }
}

/// `threads=`: None for every core, else a positive count.
fn thread_count(threads: Option<&Bound<'_, PyAny>>) -> PyResult<usize> {
    let Some(threads) = threads.filter(|t| !t.is_none()) else { return Ok(crate::hull::cores()) };
    let bad =
        || argument(format!("threads: expected a positive number of threads or None (every core), got {threads}"));
    if threads.is_instance_of::<pyo3::types::PyBool>() {
        return Err(bad());
    }
    match threads.extract::<i64>() {
        Ok(count) if count >= 1 => Ok(usize::try_from(count).unwrap_or(usize::MAX)),
        _ => Err(bad()),
    }
}

/// The result of `Solver.compute_batch`: forces and torques, one row per pose. Unpacks as
/// `force, torque`.
#[pyclass(module = "hull._hull", frozen)]
pub struct Batch {
    force: Py<PyArrayDyn<f64>>,
    torque: Py<PyArrayDyn<f64>>,
}

#[pymethods]
impl Batch {
    /// Forces, world frame, N, `(N, 3)`.
    #[getter]
    fn force(&self, py: Python<'_>) -> Py<PyArrayDyn<f64>> {
        self.force.clone_ref(py)
    }
    /// Torques about the centre of mass, world frame, N·m, `(N, 3)`.
    #[getter]
    fn torque(&self, py: Python<'_>) -> Py<PyArrayDyn<f64>> {
        self.torque.clone_ref(py)
    }
    fn __len__(&self) -> usize {
        2
    }
    fn __getitem__(&self, py: Python<'_>, index: isize) -> PyResult<Py<PyArrayDyn<f64>>> {
        match index {
            0 | -2 => Ok(self.force.clone_ref(py)),
            1 | -1 => Ok(self.torque.clone_ref(py)),
            _ => Err(pyo3::exceptions::PyIndexError::new_err("Batch has two items: force, torque")),
        }
    }
    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let items = pyo3::types::PyTuple::new(py, [self.force.clone_ref(py), self.torque.clone_ref(py)])?;
        Ok(items.as_any().try_iter()?.into_any().unbind())
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        let n = self.force.bind(py).shape().first().copied().unwrap_or(0);
        format!("Batch({n} poses: force, torque)")
    }
}

#[pymethods]
impl Solver {
    #[new]
    fn py_new(hull: PyRef<'_, PyHull>) -> Self {
        Self { hull: hull.clone(), scratch: hull.scratch() }
    }

    /// The forces on the hull at one pose (see `hull.compute`). Keeps the slamming history
    /// between calls when `dt` is given. The submerged pieces are computed again, on the same
    /// inputs, when the result's pieces are first read; `keep_pieces` keeps them in the step
    /// (1.3× the step) for a caller that reads them every time.
    #[pyo3(
        signature = (water, position, rotation, *, linear_velocity = None, angular_velocity = None, center_of_mass = None, time = Seconds(0.0), params = None, dt = None, mass = None, keep_pieces = false),
        text_signature = "($self, water, position, rotation, *, linear_velocity=None, angular_velocity=None, center_of_mass=None, time=0.0, params=None, dt=None, mass=None, keep_pieces=False)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn compute(
        &mut self,
        py: Python<'_>,
        water: &Bound<'_, PyAny>,
        position: &Bound<'_, PyAny>,
        rotation: &Bound<'_, PyAny>,
        linear_velocity: Option<&Bound<'_, PyAny>>,
        angular_velocity: Option<&Bound<'_, PyAny>>,
        center_of_mass: Option<&Bound<'_, PyAny>>,
        time: Seconds,
        params: Option<&Bound<'_, PyAny>>,
        dt: Option<f64>,
        mass: Option<f64>,
        keep_pieces: bool,
    ) -> PyResult<Forces> {
        let water_object = water;
        let water = water_of(water)?;
        let m = motion(&self.hull, water, linear_velocity, angular_velocity, center_of_mass, time.0, params, dt, mass)?;
        let pose = Isometry3::from_parts(
            Translation3::from(vec3(position, "position")?),
            crate::arrays::rotation(rotation, "rotation")?,
        );
        let out = py.detach(|| self.step(water, pose, &m, keep_pieces)).map_err(step)?;
        let pieces = if keep_pieces {
            Pieces::Kept(Box::new(Kept::take(&self.hull, &mut self.scratch)))
        } else {
            let hull = self.hull.clone();
            Pieces::Deferred(Box::new(Deferred {
                hull,
                water: water_object.clone().unbind(),
                pose,
                motion: m,
                kept: OnceLock::new(),
            }))
        };
        Ok(Forces::kept(&out, pieces, fluid(water).specific_weight()))
    }

    /// The forces at many poses without a Python loop: `positions` `(N, 3)`, `rotations`
    /// `(N, 4)` quaternions or `(N, 3, 3)` matrices, optional `(N, 3)` velocities. Returns a
    /// `Batch` (`.force`, `.torque`, each `(N, 3)`; it unpacks as `force, torque`). No
    /// slamming (the poses are independent). The poses are spread over `threads` threads
    /// (default: every core this process may use), without the GIL; the results are the same
    /// bits whatever the count.
    #[pyo3(
        signature = (water, positions, rotations, *, linear_velocities = None, angular_velocities = None, center_of_mass = None, time = Seconds(0.0), params = None, threads = None),
        text_signature = "($self, water, positions, rotations, *, linear_velocities=None, angular_velocities=None, center_of_mass=None, time=0.0, params=None, threads=None)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn compute_batch<'py>(
        &mut self,
        py: Python<'py>,
        water: &Bound<'py, PyAny>,
        positions: &Bound<'py, PyAny>,
        rotations: &Bound<'py, PyAny>,
        linear_velocities: Option<&Bound<'py, PyAny>>,
        angular_velocities: Option<&Bound<'py, PyAny>>,
        center_of_mass: Option<&Bound<'py, PyAny>>,
        time: Seconds,
        params: Option<&Bound<'py, PyAny>>,
        threads: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Batch> {
        let water = water_of(water)?;
        let m = motion(&self.hull, water, None, None, center_of_mass, time.0, params, None, None)?;
        let threads = thread_count(threads)?;
        let positions = vectors(positions, "positions", None)?;
        let n = positions.len();
        let rotations = crate::arrays::rotations(rotations, "rotations", n)?;
        let lin = linear_velocities.map(|v| vectors(v, "linear_velocities", Some(n))).transpose()?;
        let ang = angular_velocities.map(|v| vectors(v, "angular_velocities", Some(n))).transpose()?;
        let pose = |i: usize| {
            let motion = Motion {
                linear_velocity: lin.as_ref().map_or(Vector3::zeros(), |v| v[i]),
                angular_velocity: ang.as_ref().map_or(Vector3::zeros(), |v| v[i]),
                ..m
            };
            (Isometry3::from_parts(Translation3::from(positions[i]), rotations[i]), motion)
        };
        // A thread only for a share worth its start (tens of µs): about 3 ns per triangle
        // and pose, at least ~0.2 ms each.
        let work = n as f64 * self.hull.inner.triangles().len() as f64 * 3e-9;
        let threads = threads.min(n).min((work / 2e-4) as usize).max(1);
        let mut force = vec![Vector3::zeros(); n];
        let mut torque = vec![Vector3::zeros(); n];
        let hull = &self.hull;
        let scratch = &mut *self.scratch;
        let result: Result<(), (usize, hull_core::StepError)> = py.detach(|| {
            let chunk = n.div_ceil(threads);
            let run =
                |scratch: &mut Scratch<f64>, start: usize, force: &mut [Vector3<f64>], torque: &mut [Vector3<f64>]| {
                    for (k, (f, t)) in force.iter_mut().zip(torque.iter_mut()).enumerate() {
                        let (at, motion) = pose(start + k);
                        let out = step_on(scratch, hull, water, at, &motion, false).map_err(|e| (start + k, e))?;
                        (*f, *t) = (out.force, out.torque);
                    }
                    Ok(())
                };
            if threads == 1 {
                return run(scratch, 0, &mut force, &mut torque);
            }
            std::thread::scope(|scope| {
                let mut parts = force.chunks_mut(chunk).zip(torque.chunks_mut(chunk)).enumerate();
                let first = parts.next();
                let others: Vec<_> = parts
                    .map(|(i, (f, t))| {
                        let run = &run;
                        scope.spawn(move || run(&mut hull.scratch(), i * chunk, f, t))
                    })
                    .collect();
                // The caller's thread takes the first share on the solver's own scratch.
                let mine = first.map_or(Ok(()), |(_, (f, t))| run(scratch, 0, f, t));
                // The lowest failing pose, as one thread would report.
                let mut outcome = mine;
                for handle in others {
                    // The step does not panic (fuzzed); if it did, the panic goes on to Python.
                    let theirs = handle.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
                    if let (Ok(()), Err(e)) = (&outcome, theirs) {
                        outcome = Err(e);
                    }
                }
                outcome
            })
        });
        result.map_err(|(i, e)| crate::errors::StepError::new_err(format!("pose {i}: {}", step(e))))?;
        let flat = |v: &[Vector3<f64>]| -> Vec<f64> { v.iter().flat_map(|v| [v.x, v.y, v.z]).collect() };
        Ok(Batch {
            force: flat(&force).to_pyarray(py).reshape(vec![n, 3])?.unbind(),
            torque: flat(&torque).to_pyarray(py).reshape(vec![n, 3])?.unbind(),
        })
    }

    /// The hull.
    #[getter]
    fn hull(&self) -> PyHull {
        self.hull.clone()
    }

    fn __repr__(&self) -> String {
        format!("Solver({})", self.hull.__repr__())
    }

    /// Forgets the slamming history.
    fn reset_history(&mut self) {
        self.scratch.reset_history();
    }
}

/// The forces on `hull` in `water` at one pose.
///
/// `position` (m) and `rotation` (a scalar-last unit quaternion `(x, y, z, w)` or a 3×3
/// matrix) map the body frame to the world. `center_of_mass` is in the body frame (default:
/// the centre of the hull's volume, `Hull.center_mass`). Hydrodynamic forces follow `params` (default `Params()`) and the
/// velocities; slamming needs `dt` and acts only in a `Solver` across calls.
#[pyfunction]
#[pyo3(
    signature = (hull, water, position, rotation, *, linear_velocity = None, angular_velocity = None, center_of_mass = None, time = Seconds(0.0), params = None, keep_pieces = false),
    text_signature = "(hull, water, position, rotation, *, linear_velocity=None, angular_velocity=None, center_of_mass=None, time=0.0, params=None, keep_pieces=False)"
)]
#[allow(clippy::too_many_arguments)]
pub fn compute(
    py: Python<'_>,
    hull: &Bound<'_, PyAny>,
    water: &Bound<'_, PyAny>,
    position: &Bound<'_, PyAny>,
    rotation: &Bound<'_, PyAny>,
    linear_velocity: Option<&Bound<'_, PyAny>>,
    angular_velocity: Option<&Bound<'_, PyAny>>,
    center_of_mass: Option<&Bound<'_, PyAny>>,
    time: Seconds,
    params: Option<&Bound<'_, PyAny>>,
    keep_pieces: bool,
) -> PyResult<Forces> {
    let hull = hull.cast::<PyHull>().map_err(|_| {
        if water.is_instance_of::<PyHull>() {
            argument("compute: the hull and the water are swapped; the hull comes first: hull.compute(hull, water, position, rotation)")
        } else {
            let kind = hull.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
            argument(format!("hull: expected hull.Hull, got {kind}"))
        }
    })?;
    // On a spare scratch of the hull's: building one per call would cost tens of poses.
    Solver::py_new(hull.borrow()).compute(
        py,
        water,
        position,
        rotation,
        linear_velocity,
        angular_velocity,
        center_of_mass,
        time,
        params,
        None,
        None,
        keep_pieces,
    )
}

/// hull's own boundary-element solution (Rust, `hull_core::potential_flow`): the radiation
/// coefficients of `hull` floating upright at rest in still `water` with `mass` (kg) at
/// `center_of_mass` and `inertia` (3 × 3, kg m², about the centre of mass; body frame), each
/// column at the natural frequency of its degree of freedom (zero for surge, sway and yaw).
/// Returns a dict of NumPy arrays: `added_mass` and `damping` (6, 6), `frequencies` (6,),
/// `periods`, `damping_ratios` and `stiffness` (3,: heave, roll, pitch), `rest_height`.
/// `hull.natural_radiation` wraps it.
#[pyfunction]
#[pyo3(signature = (hull, mass, center_of_mass, inertia, water))]
pub fn natural_radiation<'py>(
    py: Python<'py>,
    hull: PyRef<'_, PyHull>,
    mass: f64,
    center_of_mass: &Bound<'_, PyAny>,
    inertia: &Bound<'_, PyAny>,
    water: &Bound<'_, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    use hull_core::nalgebra::{Matrix3, Matrix6};
    let com = Point3::from(vec3(center_of_mass, "center_of_mass")?);
    let (data, shape) = floats(inertia, "inertia")?;
    if shape != [3, 3] || data.iter().any(|x| !x.is_finite()) {
        return Err(argument(format!("inertia: expected a finite (3, 3) array, got shape {shape:?}")));
    }
    let inertia = Matrix3::from_row_slice(&data);
    let fluid = fluid(water_of(water)?);
    let view = hull.inner.as_hull();
    let r = py
        .detach(|| hull_core::potential_flow::natural_radiation(&[view], mass, &com, &inertia, &fluid))
        .map_err(|e| argument(format!("natural_radiation: {e}")))?;
    let out = PyDict::new(py);
    let matrix = |m: &Matrix6<f64>| -> Vec<f64> { (0..36).map(|k| m[(k / 6, k % 6)]).collect() };
    out.set_item("added_mass", to_numpy(py, &matrix(r.coefficients.added_mass())).reshape(&[6usize, 6][..])?)?;
    out.set_item("damping", to_numpy(py, &matrix(r.coefficients.damping())).reshape(&[6usize, 6][..])?)?;
    out.set_item("frequencies", to_numpy(py, &r.frequencies))?;
    out.set_item("periods", to_numpy(py, &r.periods))?;
    out.set_item("damping_ratios", to_numpy(py, &r.damping_ratios))?;
    out.set_item("stiffness", to_numpy(py, &r.stiffness))?;
    out.set_item("rest_height", r.rest_height)?;
    Ok(out)
}
