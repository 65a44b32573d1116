//! `hull.compute`, `hull.Solver`, `hull.Params`, `hull.Forces`.

use std::collections::HashMap;

use hull_core::hydrodynamics::{AirResistance, Damping, FacePressure, Slamming, ViscousResistance};
use hull_core::nalgebra::{Isometry3, Point3, Translation3, Vector3};
use hull_core::{
    BodyMotion, BodyPose, Displacement, Fluid, ForceBreakdown, HydrodynamicParams, Real, Scratch, WaterForces,
};
use numpy::{PyArrayDyn, PyArrayMethods, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyDictMethods};

use crate::arrays::{scalar, to_numpy, vec3, vectors};
use crate::errors::{argument, step};
use crate::hull::PyHull;
use crate::water::{Water, water_of};

fn array3<'py>(py: Python<'py>, v: &Vector3<f64>) -> Bound<'py, PyArrayDyn<f64>> {
    to_numpy(py, v.as_slice())
}

/// Reads one term of `Params`: None/False off, True the default, a dict overriding fields.
fn term<'py>(value: Option<&Bound<'py, PyAny>>, name: &str, fields: &[&str]) -> PyResult<Option<HashMap<String, f64>>> {
    let Some(value) = value else { return Ok(None) };
    if value.is_none() {
        return Ok(None);
    }
    if let Ok(flag) = value.extract::<bool>() {
        return Ok(flag.then(HashMap::new));
    }
    let dict = value
        .cast::<PyDict>()
        .map_err(|_| argument(format!("{name}: expected None, a bool or a dict of coefficients")))?;
    let mut out = HashMap::new();
    for (k, v) in dict.iter() {
        let key: String = k.extract().map_err(|_| argument(format!("{name}: keys must be strings")))?;
        if !fields.contains(&key.as_str()) {
            return Err(argument(format!("{name}: unknown coefficient {key:?} (expected one of {fields:?})")));
        }
        let x: f64 = v.extract().map_err(|_| argument(format!("{name}.{key}: expected a number")))?;
        let x = scalar(x, &format!("{name}.{key}"))?;
        out.insert(key, x);
    }
    Ok(Some(out))
}

/// Which hydrodynamic forces act, and their coefficients (see `hull_core::hydrodynamics`).
///
/// Each keyword takes `None`/`False` (off), `True` (the documented defaults) or a dict of
/// coefficients overriding the defaults.
#[pyclass(module = "hull._hull", frozen)]
#[derive(Clone)]
pub struct Params(pub HydrodynamicParams<f64>);

#[pymethods]
impl Params {
    #[new]
    #[pyo3(signature = (*, damping = None, viscous = None, pressure_drag = None, suction = None, slamming = None, air = None))]
    fn py_new(
        damping: Option<&Bound<'_, PyAny>>,
        viscous: Option<&Bound<'_, PyAny>>,
        pressure_drag: Option<&Bound<'_, PyAny>>,
        suction: Option<&Bound<'_, PyAny>>,
        slamming: Option<&Bound<'_, PyAny>>,
        air: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let d = HydrodynamicParams::<f64>::default();
        let get = |m: &HashMap<String, f64>, k: &str, default: f64| m.get(k).copied().unwrap_or(default);
        let params = HydrodynamicParams {
            damping: term(damping, "damping", &["linear", "linear_quadratic", "angular", "angular_quadratic"])?.map(
                |m| Damping {
                    linear: get(&m, "linear", 0.0),
                    linear_quadratic: get(&m, "linear_quadratic", 0.0),
                    angular: get(&m, "angular", 0.0),
                    angular_quadratic: get(&m, "angular_quadratic", 0.0),
                },
            ),
            viscous: default_on(viscous, "viscous", &["kinematic_viscosity", "form_factor", "min_reynolds"])?.map(
                |m| {
                    let x = d.viscous.unwrap();
                    ViscousResistance {
                        kinematic_viscosity: get(&m, "kinematic_viscosity", x.kinematic_viscosity),
                        form_factor: get(&m, "form_factor", x.form_factor),
                        min_reynolds: get(&m, "min_reynolds", x.min_reynolds),
                    }
                },
            ),
            pressure_drag: default_on(pressure_drag, "pressure_drag", FACE_FIELDS)?
                .map(|m| face(&m, d.pressure_drag.unwrap())),
            suction: default_on(suction, "suction", FACE_FIELDS)?.map(|m| face(&m, d.suction.unwrap())),
            slamming: default_on(slamming, "slamming", &["max_acceleration", "power", "stopping_time"])?.map(|m| {
                let x = d.slamming.unwrap();
                Slamming {
                    max_acceleration: get(&m, "max_acceleration", x.max_acceleration),
                    power: get(&m, "power", x.power),
                    stopping_time: get(&m, "stopping_time", x.stopping_time),
                }
            }),
            air: default_on(air, "air", &["density", "coefficient"])?.map(|m| {
                let x = d.air.unwrap();
                AirResistance {
                    density: get(&m, "density", x.density),
                    coefficient: get(&m, "coefficient", x.coefficient),
                    wind: x.wind,
                }
            }),
        };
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
        let p = &self.0;
        [
            ("damping", p.damping.is_some()),
            ("viscous", p.viscous.is_some()),
            ("pressure_drag", p.pressure_drag.is_some()),
            ("suction", p.suction.is_some()),
            ("slamming", p.slamming.is_some()),
            ("air", p.air.is_some()),
        ]
        .into_iter()
        .filter_map(|(n, on)| on.then_some(n))
        .collect()
    }

    fn __repr__(&self) -> String {
        format!("Params(enabled={:?})", self.enabled())
    }
}

const FACE_FIELDS: &[&str] = &["linear", "quadratic", "falloff", "reference_speed"];

/// A pressure-drag or suction term: the defaults `x` overridden by `m`.
fn face(m: &HashMap<String, f64>, x: FacePressure<f64>) -> FacePressure<f64> {
    let get = |k: &str, default: f64| m.get(k).copied().unwrap_or(default);
    FacePressure {
        linear: get("linear", x.linear),
        quadratic: get("quadratic", x.quadratic),
        falloff: get("falloff", x.falloff),
        reference_speed: get("reference_speed", x.reference_speed),
    }
}

/// Like [`term`] but `None` (not given) means the default is on.
fn default_on(value: Option<&Bound<'_, PyAny>>, name: &str, fields: &[&str]) -> PyResult<Option<HashMap<String, f64>>> {
    match value {
        None => Ok(Some(HashMap::new())),
        Some(v) => term(Some(v), name, fields),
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
    center_of_buoyancy: Point3<f64>,
    center_of_mass: Point3<f64>,
    submerged: Vec<f64>,
    depths: Vec<f64>,
    waterline: Vec<f64>,
}

impl Forces {
    pub fn new(out: &WaterForces<f64>, scratch: &Scratch<f64>) -> Self {
        Self::from_parts(
            out.force,
            out.torque,
            &out.breakdown,
            out.wetted_area,
            out.waterline_length,
            out.center_of_mass,
            [scratch],
        )
    }

    /// From any scalar's results (the rapier world runs in `f32`).
    #[allow(clippy::too_many_arguments)]
    pub fn from_parts<'a, T: Real>(
        force: Vector3<T>,
        torque: Vector3<T>,
        breakdown: &ForceBreakdown<T>,
        wetted_area: T,
        waterline_length: T,
        center_of_mass: Point3<T>,
        scratches: impl IntoIterator<Item = &'a Scratch<T>>,
    ) -> Self {
        let f = |v: Vector3<T>| v.map(Real::to_f64);
        let (force, torque, wetted_area, waterline_length) =
            (f(force), f(torque), wetted_area.to_f64(), waterline_length.to_f64());
        let center_of_mass = Point3::from(f(center_of_mass.coords));
        let g = center_of_mass;
        let (mut submerged, mut depths, mut waterline) = (Vec::new(), Vec::new(), Vec::new());
        let (mut volume, mut moment) = (0.0, Vector3::zeros());
        for scratch in scratches {
            for t in scratch.submerged() {
                submerged
                    .extend(t.points.iter().flat_map(|p| [g.x + p.x.to_f64(), g.y + p.y.to_f64(), g.z + p.z.to_f64()]));
                depths.extend(t.depths.map(Real::to_f64));
            }
            for s in scratch.waterline() {
                waterline
                    .extend(s.points.iter().flat_map(|p| [g.x + p.x.to_f64(), g.y + p.y.to_f64(), g.z + p.z.to_f64()]));
            }
            let d = Displacement::from_submerged(scratch.submerged());
            volume += d.volume.to_f64();
            moment += f(d.center) * d.volume.to_f64();
        }
        let center = if volume != 0.0 { g + moment / volume } else { g };
        let breakdown = breakdown.kinds().map(|(n, w)| (n, Wrench { force: f(w.force), torque: f(w.torque) })).to_vec();
        Self {
            force,
            torque,
            breakdown,
            wetted_area,
            waterline_length,
            displaced_volume: volume,
            center_of_buoyancy: center,
            center_of_mass,
            submerged,
            depths,
            waterline,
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
    /// Force and torque per kind: hydrostatic, damping, viscous, pressure_drag, suction,
    /// slamming, air.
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
    fn center_of_buoyancy<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        array3(py, &self.center_of_buoyancy.coords)
    }
    /// The centre of mass the torques are about, world, m.
    #[getter]
    fn center_of_mass<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        array3(py, &self.center_of_mass.coords)
    }
    /// Submerged triangles, world, `(k, 3, 3)`, m.
    #[getter]
    fn submerged_triangles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.submerged.to_pyarray(py).reshape(vec![self.submerged.len() / 9, 3, 3])
    }
    /// Depth below the water at each corner of the submerged triangles, `(k, 3)`, m.
    #[getter]
    fn submerged_depths<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.depths.to_pyarray(py).reshape(vec![self.depths.len() / 3, 3])
    }
    /// Waterline segments, world, `(s, 2, 3)`, m.
    #[getter]
    fn waterline<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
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
    /// One step at `pose`; with `pieces` false (the batch, which returns the forces alone)
    /// the step without submerged triangles: the same forces to rounding, faster.
    fn step(
        &mut self,
        water: &Water,
        pose: Isometry3<f64>,
        m: &Motion,
        pieces: bool,
    ) -> Result<WaterForces<f64>, hull_core::StepError> {
        let body = BodyPose::new(pose, m.center_of_mass);
        let motion =
            BodyMotion { linear_velocity: m.linear_velocity, angular_velocity: m.angular_velocity, mass: m.mass };
        let hull = self.hull.inner.as_hull();
        let (surface, fluid, scratch) = (&water.surface, fluid(water), &mut self.scratch);
        if pieces {
            scratch.compute_forces(&hull, &body, &motion, surface, m.time, m.dt, &fluid, &m.params)
        } else {
            scratch.compute_forces_without_pieces(&hull, &body, &motion, surface, m.time, m.dt, &fluid, &m.params)
        }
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
    #[pyo3(signature = (water, position, rotation, *, linear_velocity = None, angular_velocity = None, center_of_mass = None, time = 0.0, params = None, dt = None, mass = None))]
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
        time: f64,
        params: Option<&Bound<'_, PyAny>>,
        dt: Option<f64>,
        mass: Option<f64>,
    ) -> PyResult<Forces> {
        let water = water_of(water)?;
        let m = motion(&self.hull, water, linear_velocity, angular_velocity, center_of_mass, time, params, dt, mass)?;
        let pose = Isometry3::from_parts(
            Translation3::from(vec3(position, "position")?),
            crate::arrays::rotation(rotation, "rotation")?,
        );
        let out = py.detach(|| self.step(water, pose, &m, true)).map_err(step)?;
        Ok(Forces::new(&out, &self.scratch))
    }

    /// The forces at many poses without a Python loop: `positions` `(N, 3)`, `rotations`
    /// `(N, 4)` quaternions or `(N, 3, 3)` matrices, optional `(N, 3)` velocities. Returns
    /// `(force, torque)`, each `(N, 3)`. No slamming (the poses are independent).
    #[pyo3(signature = (water, positions, rotations, *, linear_velocities = None, angular_velocities = None, center_of_mass = None, time = 0.0, params = None))]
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
        time: f64,
        params: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<ArrayPair<'py>> {
        let water = water_of(water)?;
        let m = motion(&self.hull, water, None, None, center_of_mass, time, params, None, None)?;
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
#[pyo3(signature = (hull, water, position, rotation, *, linear_velocity = None, angular_velocity = None, center_of_mass = None, time = 0.0, params = None))]
#[allow(clippy::too_many_arguments)]
pub fn compute(
    py: Python<'_>,
    hull: PyRef<'_, PyHull>,
    water: &Bound<'_, PyAny>,
    position: &Bound<'_, PyAny>,
    rotation: &Bound<'_, PyAny>,
    linear_velocity: Option<&Bound<'_, PyAny>>,
    angular_velocity: Option<&Bound<'_, PyAny>>,
    center_of_mass: Option<&Bound<'_, PyAny>>,
    time: f64,
    params: Option<&Bound<'_, PyAny>>,
) -> PyResult<Forces> {
    let mut solver = Solver::py_new(hull);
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
