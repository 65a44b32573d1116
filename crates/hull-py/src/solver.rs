//! `hull.compute`, `hull.Solver`, `hull.Params`, `hull.Forces`.

use hull_core::nalgebra::{Isometry3, Point3, Translation3, Vector3};
use hull_core::{
    BodyMotion, BodyPose, Displacement, Fluid, ForceBreakdown, ForceKind, HydrodynamicParams, Real, Scratch, StepInput,
    Submerged, WaterForces, WaterlineSegment,
};
use numpy::{PyArrayDyn, PyArrayMethods, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyDictMethods};

use crate::arrays::{Seconds, floats, scalar, to_numpy, vec3, vectors};
use crate::errors::{argument, step};
use crate::hull::PyHull;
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
        format!("Params(enabled={:?})", self.enabled())
    }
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
}

/// The result of one step.
#[pyclass(module = "hull._hull", frozen)]
pub struct Forces {
    force: Vector3<f64>,
    torque: Vector3<f64>,
    breakdown: Vec<(&'static str, Wrench)>,
    wetted_area: f64,
    waterline_length: f64,
    displaced_volume: f64,
    /// `None` when the step kept no pieces (the centre needs them).
    center_of_buoyancy: Option<Point3<f64>>,
    center_of_mass: Point3<f64>,
    /// Whether the step kept its pieces (`submerged`, `depths`, `waterline` are empty else).
    pieces: bool,
    submerged: Vec<f64>,
    depths: Vec<f64>,
    waterline: Vec<f64>,
}

impl Forces {
    pub fn new(
        out: &WaterForces<f64>,
        pieces: Submerged<'_, f64>,
        waterline: &[WaterlineSegment<f64>],
        specific_weight: f64,
    ) -> Self {
        Self::from_parts(
            out.force,
            out.torque,
            &out.breakdown,
            out.wetted_area,
            out.waterline_length,
            out.center_of_mass,
            specific_weight,
            Some([(pieces, waterline)]),
        )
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
        let (force, torque, wetted_area, waterline_length) =
            (f(force), f(torque), wetted_area.to_f64(), waterline_length.to_f64());
        let center_of_mass = Point3::from(f(center_of_mass.coords));
        let g = center_of_mass;
        let (mut submerged, mut depths, mut waterline) = (Vec::new(), Vec::new(), Vec::new());
        let (mut volume, mut moment) = (0.0, Vector3::zeros());
        let kept = pieces.is_some();
        for (submerged_pieces, segments) in pieces.into_iter().flatten() {
            for t in submerged_pieces {
                submerged
                    .extend(t.points.iter().flat_map(|p| [g.x + p.x.to_f64(), g.y + p.y.to_f64(), g.z + p.z.to_f64()]));
                depths.extend(t.depths.map(Real::to_f64));
            }
            for s in segments {
                waterline
                    .extend(s.points.iter().flat_map(|p| [g.x + p.x.to_f64(), g.y + p.y.to_f64(), g.z + p.z.to_f64()]));
            }
            let d = Displacement::from_submerged(submerged_pieces);
            volume += d.volume.to_f64();
            moment += f(d.center) * d.volume.to_f64();
        }
        let center = kept.then(|| if volume != 0.0 { g + moment / volume } else { g });
        if !kept {
            let hydrostatic = breakdown[ForceKind::Hydrostatic].force.y.to_f64();
            volume = if specific_weight > 0.0 { hydrostatic / specific_weight } else { 0.0 };
        }
        let breakdown =
            breakdown.iter().map(|(k, w)| (k.name(), Wrench { force: f(w.force), torque: f(w.torque) })).collect();
        Self {
            force,
            torque,
            breakdown,
            wetted_area,
            waterline_length,
            displaced_volume: volume,
            center_of_buoyancy: center,
            center_of_mass,
            pieces: kept,
            submerged,
            depths,
            waterline,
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
    fn require_pieces(&self, what: &str) -> PyResult<()> {
        if self.pieces { Ok(()) } else { Err(no_pieces(what)) }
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
    fn displaced_volume(&self) -> f64 {
        self.displaced_volume
    }
    /// Centre of buoyancy, world, m (flat water; see `displaced_volume`).
    #[getter]
    fn center_of_buoyancy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let center = self.center_of_buoyancy.ok_or_else(|| no_pieces("center_of_buoyancy"))?;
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
        self.require_pieces("submerged_triangles")?;
        self.submerged.to_pyarray(py).reshape(vec![self.submerged.len() / 9, 3, 3])
    }
    /// Depth below the water at each corner of the submerged triangles, `(k, 3)`, m.
    #[getter]
    fn submerged_depths<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.require_pieces("submerged_depths")?;
        self.depths.to_pyarray(py).reshape(vec![self.depths.len() / 3, 3])
    }
    /// Waterline segments, world, `(s, 2, 3)`, m.
    #[getter]
    fn waterline<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.require_pieces("waterline")?;
        self.waterline.to_pyarray(py).reshape(vec![self.waterline.len() / 6, 2, 3])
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

/// A force array and a torque array.
type ArrayPair<'py> = (Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArrayDyn<f64>>);

/// Preallocated buffers for repeated steps of one hull (and its slamming history).
#[pyclass(module = "hull._hull")]
pub struct Solver {
    hull: PyHull,
    scratch: Scratch<f64>,
}

impl Solver {
    /// One step at `pose`; with `pieces` the submerged triangles and waterline are kept for
    /// `Forces` (the batch, which returns the forces alone, keeps none: the same forces).
    fn step(
        &mut self,
        water: &Water,
        pose: Isometry3<f64>,
        m: &Motion,
        pieces: bool,
    ) -> Result<WaterForces<f64>, hull_core::StepError> {
        let motion =
            BodyMotion { linear_velocity: m.linear_velocity, angular_velocity: m.angular_velocity, mass: m.mass };
        let input = StepInput::new(BodyPose::new(pose, m.center_of_mass), &water.surface)
            .time(m.time)
            .dt(m.dt)
            .motion(motion)
            .fluid(fluid(water))
            .params(m.params);
        let hull = self.hull.inner.as_hull();
        if pieces { self.scratch.compute_with_pieces(&hull, &input) } else { self.scratch.compute(&hull, &input) }
    }
}

#[pymethods]
impl Solver {
    #[new]
    fn py_new(hull: PyRef<'_, PyHull>) -> Self {
        let scratch = Scratch::new(&hull.inner.as_hull());
        Self { hull: hull.clone(), scratch }
    }

    /// The forces on the hull at one pose (see `hull.compute`). Keeps the slamming history
    /// between calls when `dt` is given.
    #[pyo3(
        signature = (water, position, rotation, *, linear_velocity = None, angular_velocity = None, center_of_mass = None, time = Seconds(0.0), params = None, dt = None, mass = None),
        text_signature = "($self, water, position, rotation, *, linear_velocity=None, angular_velocity=None, center_of_mass=None, time=0.0, params=None, dt=None, mass=None)"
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
    ) -> PyResult<Forces> {
        let water = water_of(water)?;
        let m = motion(&self.hull, water, linear_velocity, angular_velocity, center_of_mass, time.0, params, dt, mass)?;
        let pose = Isometry3::from_parts(
            Translation3::from(vec3(position, "position")?),
            crate::arrays::rotation(rotation, "rotation")?,
        );
        let out = py.detach(|| self.step(water, pose, &m, true)).map_err(step)?;
        let pieces = self.scratch.submerged(&self.hull.inner.as_hull()).map_err(step)?;
        Ok(Forces::new(&out, pieces, self.scratch.waterline(), fluid(water).specific_weight()))
    }

    /// The forces at many poses without a Python loop: `positions` `(N, 3)`, `rotations`
    /// `(N, 4)` quaternions or `(N, 3, 3)` matrices, optional `(N, 3)` velocities. Returns
    /// `(force, torque)`, each `(N, 3)`. No slamming (the poses are independent).
    #[pyo3(
        signature = (water, positions, rotations, *, linear_velocities = None, angular_velocities = None, center_of_mass = None, time = Seconds(0.0), params = None),
        text_signature = "($self, water, positions, rotations, *, linear_velocities=None, angular_velocities=None, center_of_mass=None, time=0.0, params=None)"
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
    ) -> PyResult<ArrayPair<'py>> {
        let water = water_of(water)?;
        let m = motion(&self.hull, water, None, None, center_of_mass, time.0, params, None, None)?;
        let positions = vectors(positions, "positions", None)?;
        let n = positions.len();
        let rotations = crate::arrays::rotations(rotations, "rotations", n)?;
        let lin = linear_velocities.map(|v| vectors(v, "linear_velocities", Some(n))).transpose()?;
        let ang = angular_velocities.map(|v| vectors(v, "angular_velocities", Some(n))).transpose()?;
        let result: Result<Vec<f64>, (usize, hull_core::StepError)> = py.detach(|| {
            let mut out = Vec::with_capacity(6 * n);
            let mut torques = Vec::with_capacity(3 * n);
            for i in 0..n {
                let mi = Motion {
                    linear_velocity: lin.as_ref().map_or(Vector3::zeros(), |v| v[i]),
                    angular_velocity: ang.as_ref().map_or(Vector3::zeros(), |v| v[i]),
                    ..m
                };
                let pose = Isometry3::from_parts(Translation3::from(positions[i]), rotations[i]);
                let f = self.step(water, pose, &mi, false).map_err(|e| (i, e))?;
                out.extend_from_slice(f.force.as_slice());
                torques.extend_from_slice(f.torque.as_slice());
            }
            out.extend(torques);
            Ok(out)
        });
        let flat = result.map_err(|(i, e)| crate::errors::StepError::new_err(format!("pose {i}: {}", step(e))))?;
        let (f, t) = flat.split_at(3 * n);
        Ok((f.to_pyarray(py).reshape(vec![n, 3])?, t.to_pyarray(py).reshape(vec![n, 3])?))
    }

    /// The hull.
    #[getter]
    fn hull(&self) -> PyHull {
        self.hull.clone()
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
/// the hull's centroid). Hydrodynamic forces follow `params` (default `Params()`) and the
/// velocities; slamming needs `dt` and acts only in a `Solver` across calls.
#[pyfunction]
#[pyo3(
    signature = (hull, water, position, rotation, *, linear_velocity = None, angular_velocity = None, center_of_mass = None, time = Seconds(0.0), params = None),
    text_signature = "(hull, water, position, rotation, *, linear_velocity=None, angular_velocity=None, center_of_mass=None, time=0.0, params=None)"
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
) -> PyResult<Forces> {
    let hull = hull.cast::<PyHull>().map_err(|_| {
        if water.is_instance_of::<PyHull>() {
            argument("compute: the hull and the water are swapped; the hull comes first: hull.compute(hull, water, position, rotation)")
        } else {
            let kind = hull.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
            argument(format!("hull: expected hull.Hull, got {kind}"))
        }
    })?;
    let mut solver = Solver::py_new(hull.borrow());
    solver.compute(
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
