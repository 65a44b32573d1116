//! `hull.World`: a rapier3d world of floating bodies (hull-rapier), in `f32` inside and
//! `f64` at the Python boundary.

use hull_core::HydrodynamicParams;
use hull_core::nalgebra::{Matrix3, Matrix6, Point3, Quaternion, UnitQuaternion, Vector3};
use hull_core::radiation::RadiationCoefficients;
use hull_rapier::record::{
    Compression, LiveOptions, LiveServer, RecordError, RecordOptions, Recorder, TopicRates, WaterPatch,
};
use hull_rapier::{FloatingBodyHandle, FloatingBodySet, HullSource, Rudder, Thruster};
use numpy::{PyArrayDyn, PyArrayMethods, ToPyArray};
use pyo3::prelude::*;
use rapier3d::math::{Pose, Vector};
use rapier3d::pipeline::PhysicsWorld;
use rapier3d::prelude::{ColliderBuilder, MassProperties, RigidBodyBuilder, RigidBodyHandle};

use crate::arrays::{
    floats, non_negative, non_negative_or, rotation, scalar, time_step_f32, to_numpy, vec3, vec3_f32, within_f32,
};
use crate::errors::{argument, water as water_err};
use crate::hull::PyHull;
use crate::solver::{Forces, Params};
use crate::water::{AnyWater, FlatWater, Water, water_of};

struct Entry {
    body: RigidBodyHandle,
    floating: FloatingBodyHandle,
}

/// A body's validated description (`World.add_body`'s and `BoatBatch`'s arguments), from
/// which bodies are inserted into a world: in `World` once, in `BoatBatch` at every reset.
pub(crate) struct BodySpec {
    mass: f64,
    com: Point3<f64>,
    /// About the centre of mass, body axes, kg·m².
    inertia: Matrix3<f64>,
    linear_damping: f64,
    angular_damping: f64,
    params: Option<HydrodynamicParams<f64>>,
    /// The given radiation coefficients, if any.
    given: Option<RadiationCoefficients<f32>>,
    /// Whether hull's own coefficients are solved for when none are given.
    radiation: bool,
    mesh32: std::sync::Arc<hull_core::OwnedHull<f32>>,
    /// The hull's vertices in f32, for the convex-hull collider.
    points: Vec<Vector>,
}

impl BodySpec {
    /// Checks `add_body`'s arguments: every error is an `ArgumentError` naming the argument.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        hull: &PyHull,
        mass: f64,
        center_of_mass: Option<&Bound<'_, PyAny>>,
        inertia: Option<&Bound<'_, PyAny>>,
        params: Option<&Bound<'_, PyAny>>,
        (linear_damping, angular_damping): (f64, f64),
        (added_mass, radiation_damping): (Option<&Bound<'_, PyAny>>, Option<&Bound<'_, PyAny>>),
        radiation: bool,
    ) -> PyResult<Self> {
        let mass = scalar(mass, "mass")?;
        if mass <= 0.0 {
            return Err(argument(format!("mass: expected a positive mass, got {mass}")));
        }
        let centroid = hull.inner.properties().centroid;
        let com = match center_of_mass {
            Some(c) if !c.is_none() => Point3::from(vec3(c, "center_of_mass")?),
            _ => centroid,
        };
        let inertia = match inertia {
            Some(i) if !i.is_none() => {
                let (data, shape) = floats(i, "inertia")?;
                match shape.as_slice() {
                    [3] => Matrix3::from_diagonal(&Vector3::new(data[0], data[1], data[2])),
                    [3, 3] => Matrix3::from_row_slice(&data),
                    _ => return Err(argument(format!("inertia: expected shape (3,) or (3, 3), got {shape:?}"))),
                }
            }
            _ => {
                let about_centroid =
                    hull.inner.as_hull().inertia(mass).ok_or_else(|| {
                        argument("inertia: the hull has no positive volume; give the inertia explicitly")
                    })?;
                // Parallel axes to the given centre of mass.
                let d = com - centroid;
                about_centroid + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * mass
            }
        };
        if (inertia - inertia.transpose()).abs().max() > 1e-9 * inertia.abs().max()
            || inertia.symmetric_eigenvalues().min() <= 0.0
        {
            return Err(argument("inertia: expected a symmetric positive-definite matrix"));
        }
        let params = match params {
            Some(p) if !p.is_none() => {
                Some(p.cast::<Params>().map_err(|_| argument("params: expected hull.Params or None"))?.get().0)
            }
            _ => None,
        };
        let (linear_damping, angular_damping) =
            (scalar(linear_damping, "linear_damping")?, scalar(angular_damping, "angular_damping")?);
        let given = radiation_coefficients(added_mass, radiation_damping)?;
        // Before anything is inserted: a mesh that is invalid in f32 then leaves no body behind.
        let mesh32 = hull.single_precision()?;
        let points = hull.inner.vertices().iter().map(|p| glam(&p.coords)).collect();
        Ok(Self { mass, com, inertia, linear_damping, angular_damping, params, given, radiation, mesh32, points })
    }

    /// Inserts the body at `position`, `rotation` (at rest) into `world` and `floating`;
    /// with `collider`, a convex-hull collider of the mesh makes it collide.
    pub(crate) fn insert(
        &self,
        world: &mut PhysicsWorld,
        floating: &mut FloatingBodySet,
        position: &Vector3<f64>,
        rotation: &UnitQuaternion<f64>,
        collider: bool,
    ) -> PyResult<(RigidBodyHandle, FloatingBodyHandle)> {
        let q = rotation.quaternion();
        let pose = Pose::from_parts(
            glam(position),
            rapier3d::math::Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32),
        );
        let inertia32: Matrix3<f32> = self.inertia.cast();
        let props = MassProperties::with_inertia_matrix(glam(&self.com.coords), self.mass as f32, inertia32.into());
        let body = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .pose(pose)
                .linear_damping(self.linear_damping as f32)
                .angular_damping(self.angular_damping as f32)
                .additional_mass_properties(props),
        );
        if collider && let Some(c) = ColliderBuilder::convex_hull(&self.points) {
            world.colliders.insert_with_parent(c.density(0.0), body, &mut world.bodies);
        }
        // Rapier folds the additional mass properties in at the next step; the radiation solve
        // below needs them now.
        world.bodies[body].recompute_mass_properties_from_colliders(&world.colliders);
        // hull's own coefficients only when none are given and they are wanted (a solve
        // shared, through hull-rapier's cache, by the bodies of one hull and loading).
        floating.auto_radiation = self.radiation && self.given.is_none();
        let inserted = floating.insert(&world.bodies, &world.colliders, body, HullSource::Shared(self.mesh32.clone()));
        floating.auto_radiation = true;
        let handle = inserted.map_err(|e| argument(e.to_string()))?;
        let fb = floating.get_mut(handle).expect("just inserted");
        fb.params = self.params.as_ref().map(params32);
        if self.given.is_some() {
            fb.radiation = self.given;
        }
        // Python reads the pieces (`Body.forces`, the recordings): kept unless switched off.
        fb.keep_pieces = true;
        Ok((body, handle))
    }
}

fn glam(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

fn na(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x as f64, v.y as f64, v.z as f64)
}

/// `record_rates=`: a dict of heavy topic to a positive count of recorded steps.
fn topic_rates(rates: Option<&Bound<'_, pyo3::types::PyDict>>) -> PyResult<TopicRates> {
    use hull_rapier::record::topics;
    let mut out = TopicRates::default();
    for (key, value) in rates.into_iter().flat_map(|d| d.iter()) {
        let topic: String = key.extract().map_err(|_| argument("record_rates: keys must be topic names (str)"))?;
        let n = non_negative(&value, &format!("record_rates[{topic:?}]"))?.0;
        let n = u32::try_from(n).ok().filter(|&n| n >= 1).ok_or_else(|| {
            argument(format!("record_rates[{topic:?}]: expected a positive count of recorded steps, got {n}"))
        })?;
        match topic.as_str() {
            topics::WETTED => out.wetted = n,
            topics::FORCES => out.forces = n,
            topics::WATER => out.water = n,
            _ => {
                return Err(argument(format!(
                    "record_rates: {topic:?} has no rate of its own (expected {:?}, {:?} or {:?}; the transforms \
                     and statistics go into every recorded step)",
                    topics::WETTED,
                    topics::FORCES,
                    topics::WATER
                )));
            }
        }
    }
    Ok(out)
}

/// `World.run`'s progress on `sys.stderr`: a tqdm bar on a terminal when tqdm is installed
/// (`hull[progress]`), else a bar of its own redrawn with `\r`; to a file or a pipe, a plain
/// line every tenth of the run (no `\r`). Each shows the wall-time ETA.
enum Progress<'py> {
    Off,
    Tqdm { bar: Bound<'py, PyAny>, told: usize },
    Own { stderr: Bound<'py, PyAny>, terminal: bool, steps: usize, start: std::time::Instant, shown: usize },
}

impl<'py> Progress<'py> {
    fn new(py: Python<'py>, enabled: bool, steps: usize) -> PyResult<Self> {
        if !enabled || steps == 0 {
            return Ok(Self::Off);
        }
        let stderr = py.import("sys")?.getattr("stderr")?;
        let terminal = stderr.call_method0("isatty").and_then(|t| t.extract::<bool>()).unwrap_or(false);
        if terminal && let Ok(tqdm) = py.import("tqdm") {
            let kwargs = pyo3::types::PyDict::new(py);
            kwargs.set_item("total", steps)?;
            kwargs.set_item("unit", "step")?;
            kwargs.set_item("desc", "World.run")?;
            kwargs.set_item("file", &stderr)?;
            return Ok(Self::Tqdm { bar: tqdm.getattr("tqdm")?.call((), Some(&kwargs))?, told: 0 });
        }
        Ok(Self::Own { stderr, terminal, steps, start: std::time::Instant::now(), shown: usize::MAX })
    }

    /// After step `done` of the run, at simulated time `time` (s).
    fn advance(&mut self, done: usize, time: f64) -> PyResult<()> {
        match self {
            Self::Off => Ok(()),
            Self::Tqdm { bar, told } => {
                // Told in batches: a Python call per step would cost more than a small step.
                let total: usize = bar.getattr("total")?.extract()?;
                if done == total || done - *told >= (total / 500).max(1) {
                    bar.call_method1("update", (done - *told,))?;
                    *told = done;
                }
                Ok(())
            }
            Self::Own { stderr, terminal, steps, start, shown } => {
                let every = if *terminal { 1 } else { 10 };
                let percent = 100 * done / *steps;
                if percent / every == *shown / every && done != *steps {
                    return Ok(());
                }
                *shown = percent;
                let elapsed = start.elapsed().as_secs_f64();
                let eta = elapsed * (*steps - done) as f64 / done as f64;
                let text = if *terminal {
                    let bar = "#".repeat(percent / 4);
                    let end = if done == *steps { "\n" } else { "" };
                    format!("\r[{bar:<25}] {percent:>3}%  t={time:.1} s  {elapsed:.1} s elapsed, ETA {eta:.1} s{end}")
                } else {
                    format!("World.run: {percent}% (t={time:.1} s), {elapsed:.1} s elapsed, ETA {eta:.1} s\n")
                };
                stderr.call_method1("write", (text,))?;
                Ok(())
            }
        }
    }

    fn finish(self) -> PyResult<()> {
        match self {
            Self::Tqdm { bar, .. } => bar.call_method0("close").map(drop),
            Self::Own { stderr, .. } => stderr.call_method0("flush").map(drop),
            Self::Off => Ok(()),
        }
    }
}

/// A rapier3d world with water: bodies float, collide, and can be driven.
///
/// rapier steps in f32: `dt` must be normal there (about 1.2e-38 to 3.4e38 s), and
/// positions, velocities, gravity and the seabed within ±3.4e38; anything else is an
/// `ArgumentError` naming the argument, not an infinity handed to rapier.
#[pyclass(module = "hull._hull", unsendable)]
pub struct World {
    world: PhysicsWorld,
    floating: FloatingBodySet,
    water_object: Py<PyAny>,
    surface: AnyWater<f32>,
    entries: Vec<Entry>,
    /// The live view `serve` started: every run streams to it until `stop_serving`.
    live: Option<LiveServer>,
}

/// A run's recorder: to a file (and perhaps live too), or live only.
enum RunRecorder {
    File(Recorder<std::io::BufWriter<std::fs::File>>),
    Live(Recorder<std::io::Empty>),
}

impl RunRecorder {
    fn record(&mut self, time: f64, world: &World) -> Result<bool, RecordError> {
        match self {
            Self::File(r) => r.record(time, &world.world.bodies, &world.floating, &world.surface),
            Self::Live(r) => r.record(time, &world.world.bodies, &world.floating, &world.surface),
        }
    }

    fn finish(self) -> Result<(), RecordError> {
        match self {
            Self::File(r) => r.finish().map(drop),
            Self::Live(r) => r.finish().map(drop),
        }
    }
}

/// Starts a live server on `host:port` and says on `sys.stderr` where to connect.
fn start_live(py: Python<'_>, host: &str, port: u16) -> PyResult<LiveServer> {
    let options = LiveOptions { host: host.to_owned(), port, ..LiveOptions::default() };
    let server = LiveServer::start(options).map_err(|e| {
        crate::errors::RecordError::new_err(format!(
            "live: cannot serve on {host}:{port}: {e} (another program may hold the port: pass another, or 0 for a \
             free one)"
        ))
    })?;
    let stderr = py.import("sys")?.getattr("stderr")?;
    stderr.call_method1(
        "write",
        (format!(
            "hull: live view on {url}; in the Foxglove app: Open connection > Foxglove WebSocket > {url}\n",
            url = server.url()
        ),),
    )?;
    stderr.call_method0("flush")?;
    Ok(server)
}

/// `compress=`: `None` or `False` (uncompressed), `True` (LZ4), `"lz4"`, `"zstd"` or `"none"`.
fn compression(compress: Option<&Bound<'_, PyAny>>) -> PyResult<Compression> {
    let Some(compress) = compress else { return Ok(Compression::None) };
    if let Ok(on) = compress.cast::<pyo3::types::PyBool>() {
        return Ok(if on.is_true() { Compression::Lz4 } else { Compression::None });
    }
    match compress.extract::<String>().as_deref() {
        Ok("lz4") => Ok(Compression::Lz4),
        Ok("zstd") => Ok(Compression::Zstd),
        Ok("none") => Ok(Compression::None),
        _ => Err(argument(format!(
            "compress must be True (LZ4), False, \"lz4\", \"zstd\" or \"none\", got {}",
            compress.repr().map_or_else(|_| "?".to_owned(), |r| r.to_string())
        ))),
    }
}

/// `live=`: `True` (port 8765), a port number, or `False`/`None`.
fn live_port(live: Option<&Bound<'_, PyAny>>) -> PyResult<Option<u16>> {
    let Some(live) = live else { return Ok(None) };
    if let Ok(on) = live.cast::<pyo3::types::PyBool>() {
        return Ok(on.is_true().then_some(LiveOptions::default().port));
    }
    let port: i64 =
        live.extract().map_err(|_| argument("live must be True, False or a port number (int, 0 for a free one)"))?;
    u16::try_from(port).map(Some).map_err(|_| argument(format!("live: port must be in 0..=65535, got {port}")))
}

impl World {
    fn advance(&mut self) {
        self.floating.update_world(&mut self.world, &self.surface);
        self.world.step();
    }

    fn entry(&self, index: usize) -> PyResult<&Entry> {
        self.entries.get(index).ok_or_else(|| argument(format!("body {index} does not exist")))
    }
}

fn params32(p: &HydrodynamicParams<f64>) -> HydrodynamicParams<f32> {
    p.cast()
}

/// The time series of a run: `time` `(T,)` and per body `(T, B, …)` arrays.
#[pyclass(module = "hull._hull", frozen)]
pub struct RunResult {
    time: Vec<f64>,
    bodies: usize,
    position: Vec<f64>,
    rotation: Vec<f64>,
    linear_velocity: Vec<f64>,
    angular_velocity: Vec<f64>,
    force: Vec<f64>,
    torque: Vec<f64>,
}

impl RunResult {
    fn array<'py>(&self, py: Python<'py>, data: &[f64], width: usize) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        data.to_pyarray(py).reshape(vec![self.time.len(), self.bodies, width])
    }
}

#[pymethods]
impl RunResult {
    /// Simulated time after each step, s, `(T,)`.
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        to_numpy(py, &self.time)
    }
    /// Body origins, m, `(T, B, 3)`.
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.array(py, &self.position, 3)
    }
    /// Rotations as scalar-last quaternions `(x, y, z, w)`, `(T, B, 4)`.
    #[getter]
    fn rotation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.array(py, &self.rotation, 4)
    }
    /// Velocities of the centres of mass, m/s, `(T, B, 3)`.
    #[getter]
    fn linear_velocity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.array(py, &self.linear_velocity, 3)
    }
    /// Angular velocities, rad/s, `(T, B, 3)`.
    #[getter]
    fn angular_velocity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.array(py, &self.angular_velocity, 3)
    }
    /// Water and propulsion force applied at each step, N, `(T, B, 3)`.
    #[getter]
    fn force<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.array(py, &self.force, 3)
    }
    /// Torque about the centre of mass applied at each step, N·m, `(T, B, 3)`.
    #[getter]
    fn torque<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.array(py, &self.torque, 3)
    }

    fn __repr__(&self) -> String {
        let (first, last) = (self.time.first().copied().unwrap_or(0.0), self.time.last().copied().unwrap_or(0.0));
        format!("RunResult({} steps of {} bodies, t={first:?} to {last:?} s)", self.time.len(), self.bodies)
    }
}

#[pymethods]
impl World {
    #[new]
    #[pyo3(signature = (gravity = None, dt = 1.0 / 60.0, water = None, seabed = None))]
    fn py_new(
        py: Python<'_>,
        gravity: Option<&Bound<'_, PyAny>>,
        dt: f64,
        water: Option<&Bound<'_, PyAny>>,
        seabed: Option<f64>,
    ) -> PyResult<Self> {
        let gravity = gravity.map_or(Ok(Vector3::new(0.0, -9.81, 0.0)), |g| vec3_f32(g, "gravity"))?;
        if gravity.x != 0.0 || gravity.z != 0.0 || gravity.y > 0.0 {
            return Err(argument(
                "gravity: the water's surface is horizontal (Y up), so gravity must be (0, -g, 0) with g ≥ 0",
            ));
        }
        // The world steps in f32: a step that is zero or infinite there is refused too.
        let dt = time_step_f32(dt)?;
        let water_object: Py<PyAny> = match water {
            Some(w) if !w.is_none() => w.clone().unbind(),
            _ => Py::new(py, FlatWater(Water::new(crate::water::WaterKind::Flat { level: 0.0 }, 1025.0, None, 9.81)?))?
                .into_any(),
        };
        let water = water_of(water_object.bind(py))?.clone();
        let surface = water.spec.build::<f32>().map_err(water_err)?;
        let mut world = PhysicsWorld { gravity: glam(&gravity), ..Default::default() };
        world.integration_parameters.dt = dt;
        if let Some(level) = seabed {
            let level = scalar(level, "seabed")?;
            if !within_f32(level) {
                return Err(argument(format!("seabed: expected a level within ±3.4e38 m (f32), got {level}")));
            }
            let level = level as f32;
            world.insert(
                RigidBodyBuilder::fixed().translation(Vector::new(0.0, level - 0.5, 0.0)),
                ColliderBuilder::cuboid(1.0e4, 0.5, 1.0e4),
            );
        }
        let mut floating = FloatingBodySet::new();
        floating.fluid = hull_core::Fluid { density: water.spec.density as f32, gravity: -gravity.y as f32 };
        Ok(Self { world, floating, water_object, surface, entries: Vec::new(), live: None })
    }

    /// Adds a dynamic body floating on `hull` (body frame). `inertia` (kg·m², about the
    /// centre of mass, body axes) is `(3,)` principal moments or a `(3, 3)` matrix; by default
    /// that of the hull filled uniformly to `mass`. `center_of_mass` defaults to the centre of
    /// the hull's volume (`Hull.center_mass`). A convex-hull collider of the mesh makes it collide with the seabed and the
    /// other bodies.
    ///
    /// `added_mass` and `radiation_damping`, each a `(6, 6)` array (body frame, about the
    /// centre of mass, rows and columns `x, y, z, rx, ry, rz`; kg, kg·m, kg·m² and N·s/m,
    /// N·s, N·m·s), are the body's radiation coefficients (`hull.radiation_from_capytaine`
    /// computes them); either alone means zeros for the other. They act while the
    /// parameters' `radiation` term is on (by default). Without them the body gets hull's own
    /// (`hull.natural_radiation`, computed here: a boundary-element solve, about a second for
    /// 600 triangles under water, shared by the bodies of one hull and loading); with
    /// `radiation=False`, none.
    #[pyo3(signature = (hull, mass, *, center_of_mass = None, inertia = None, position = None, rotation = None, linear_damping = 0.0, angular_damping = 0.0, params = None, added_mass = None, radiation_damping = None, radiation = true))]
    #[allow(clippy::too_many_arguments)]
    fn add_body(
        slf: &Bound<'_, Self>,
        hull: PyRef<'_, PyHull>,
        mass: f64,
        center_of_mass: Option<&Bound<'_, PyAny>>,
        inertia: Option<&Bound<'_, PyAny>>,
        position: Option<&Bound<'_, PyAny>>,
        rotation: Option<&Bound<'_, PyAny>>,
        linear_damping: f64,
        angular_damping: f64,
        params: Option<&Bound<'_, PyAny>>,
        added_mass: Option<&Bound<'_, PyAny>>,
        radiation_damping: Option<&Bound<'_, PyAny>>,
        radiation: bool,
    ) -> PyResult<Body> {
        let spec = BodySpec::new(
            &hull,
            mass,
            center_of_mass,
            inertia,
            params,
            (linear_damping, angular_damping),
            (added_mass, radiation_damping),
            radiation,
        )?;
        let position = position.map_or(Ok(Vector3::zeros()), |p| vec3_f32(p, "position"))?;
        let rotation = rotation.map_or(Ok(UnitQuaternion::identity()), |r| crate::arrays::rotation(r, "rotation"))?;
        let mut this = slf.borrow_mut();
        let World { world, floating, .. } = &mut *this;
        let (body, handle) = spec.insert(world, floating, &position, &rotation, true)?;
        this.entries.push(Entry { body, floating: handle });
        Ok(Body { world: slf.clone().unbind(), index: this.entries.len() - 1 })
    }

    /// Advances the simulation by `n` steps of `dt`.
    #[pyo3(signature = (n = None), text_signature = "($self, n=1)")]
    fn step(&mut self, n: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        for _ in 0..non_negative_or(n, "n", 1)?.0 {
            self.advance();
        }
        Ok(())
    }

    /// Runs for `seconds` and returns the time series of every body. With `progress`, the
    /// progress and its wall-time ETA on `sys.stderr`: tqdm's bar on a terminal when tqdm is
    /// installed (`hull[progress]`), else a plain bar; to a file or a pipe, a line every tenth
    /// of the run, without `\r` redraws. With `record`, a path, the run is written to an MCAP
    /// file for Foxglove (every `record_every`-th step, the water patch around each body
    /// unless `record_water` is false; chunks uncompressed, the cheapest to write, or
    /// `compress=True` / `"lz4"` for files 2.4× smaller, `"zstd"` for the smallest); the file
    /// is finished even if the run stops on an error. `record_rates` writes the heavy topics
    /// (`"/hull/wetted"`, `"/hull/forces"`, `"/water/surface"`) only every n-th recorded step:
    /// a dict of topic to n (by default 6, 2 and 6: the wetted triangles and the water patch
    /// at 10 Hz of a 60 Hz run, the arrows at 30 Hz; 1 for every step). With `live` (`True` for port 8765, or a port) the same topics
    /// stream to the Foxglove app during the run (a world `serve`d streams every run);
    /// `realtime` paces the run to the wall clock, on by default when live.
    #[pyo3(signature = (seconds, *, progress = false, record = None, record_every = 1, record_water = true, compress = None, record_rates = None, live = None, realtime = None))]
    #[allow(clippy::too_many_arguments)]
    fn run(
        &mut self,
        py: Python<'_>,
        seconds: f64,
        progress: bool,
        record: Option<&Bound<'_, PyAny>>,
        record_every: i64,
        record_water: bool,
        compress: Option<&Bound<'_, PyAny>>,
        record_rates: Option<&Bound<'_, pyo3::types::PyDict>>,
        live: Option<&Bound<'_, PyAny>>,
        realtime: Option<bool>,
    ) -> PyResult<RunResult> {
        let seconds = scalar(seconds, "seconds")?;
        if seconds <= 0.0 {
            return Err(argument(format!(
                "run: seconds must be positive, got {seconds} (World.step(n) for whole steps)"
            )));
        }
        let steps = (seconds / self.world.integration_parameters.dt as f64).round().max(0.0);
        // The time series are kept in memory: refuse a run whose arrays could not be allocated
        // rather than fail inside the allocator.
        let per_step = 1 + self.entries.len() * 19;
        if steps * per_step as f64 * 8.0 > 64e9 {
            return Err(argument(format!(
                "seconds: {seconds} s is {steps:.3e} steps, more than 64 GB of time series; run in shorter pieces"
            )));
        }
        let steps = steps as usize;
        let live_port = live_port(live)?;
        let every = u32::try_from(record_every)
            .ok()
            .filter(|&n| n >= 1)
            .ok_or_else(|| argument(format!("record_every must be a positive integer, got {record_every}")))?;
        let options = RecordOptions {
            every,
            compression: compression(compress)?,
            water_patch: record_water.then(WaterPatch::default),
            arrow_scale: None,
            rates: topic_rates(record_rates)?,
        };
        // A world `serve`d streams every run; `live=` alone serves this run only.
        let run_server = match (&self.live, live_port) {
            (None, Some(port)) => Some(start_live(py, "127.0.0.1", port)?),
            _ => None,
        };
        let server = self.live.as_ref().or(run_server.as_ref());
        let live_err = |e: RecordError| crate::errors::RecordError::new_err(format!("live: {e}"));
        let mut recorder = match record {
            Some(path) => {
                let path: std::path::PathBuf =
                    path.extract().map_err(|_| argument("record must be a path (str or os.PathLike)"))?;
                // The folder first: the recorder's own error names no path.
                let folder = path.parent().filter(|p| !p.as_os_str().is_empty());
                if let Some(folder) = folder.filter(|f| !f.is_dir()) {
                    return Err(crate::errors::RecordError::new_err(format!(
                        "record: cannot write {}: the folder {} does not exist (create it first, e.g. os.makedirs)",
                        path.display(),
                        folder.display()
                    )));
                }
                let shown = path.display().to_string();
                let cannot = |e: &dyn std::fmt::Display| {
                    crate::errors::RecordError::new_err(format!("record: cannot write {shown}: {e}"))
                };
                let recorder = match server {
                    Some(server) => {
                        let file = std::fs::File::create(&path).map_err(|e| cannot(&e))?;
                        Recorder::with_live(std::io::BufWriter::new(file), options, server).map_err(|e| cannot(&e))?
                    }
                    None => Recorder::create(&path, options).map_err(|e| cannot(&e))?,
                };
                Some(RunRecorder::File(recorder))
            }
            None => match server {
                Some(server) => Some(RunRecorder::Live(Recorder::live(server, options).map_err(live_err)?)),
                None => None,
            },
        };
        let pace = realtime.unwrap_or(server.is_some());
        let wall = std::time::Instant::now();
        let start_time = self.floating.time() as f64;
        let b = self.entries.len();
        let mut r = RunResult {
            time: Vec::with_capacity(steps),
            bodies: b,
            position: Vec::with_capacity(steps * b * 3),
            rotation: Vec::with_capacity(steps * b * 4),
            linear_velocity: Vec::with_capacity(steps * b * 3),
            angular_velocity: Vec::with_capacity(steps * b * 3),
            force: Vec::with_capacity(steps * b * 3),
            torque: Vec::with_capacity(steps * b * 3),
        };
        let mut bar = Progress::new(py, progress, steps)?;
        for k in 0..steps {
            self.advance();
            r.time.push(self.floating.time() as f64);
            for e in &self.entries {
                let rb = &self.world.bodies[e.body];
                let (t, q) = (rb.translation(), rb.rotation());
                r.position.extend([t.x, t.y, t.z].map(f64::from));
                r.rotation.extend([q.x, q.y, q.z, q.w].map(f64::from));
                r.linear_velocity.extend(na(rb.linvel()).iter());
                r.angular_velocity.extend(na(rb.angvel()).iter());
                let f = self.floating.get(e.floating).expect("registered").forces();
                r.force.extend(f.force.iter().map(|&x| x as f64));
                r.torque.extend(f.torque.iter().map(|&x| x as f64));
            }
            if let Some(recorder) = recorder.as_mut() {
                let time = self.floating.time() as f64;
                recorder.record(time, self).map_err(crate::errors::record)?;
            }
            bar.advance(k + 1, self.floating.time() as f64)?;
            if pace {
                // Sleep off the lead over the wall clock, without the GIL, and let Ctrl-C in.
                let ahead = (self.floating.time() as f64 - start_time) - wall.elapsed().as_secs_f64();
                if ahead > 1e-3 {
                    py.detach(|| std::thread::sleep(std::time::Duration::from_secs_f64(ahead)));
                }
                py.check_signals()?;
            }
        }
        bar.finish()?;
        if let Some(recorder) = recorder {
            recorder.finish().map_err(crate::errors::record)?;
        }
        if let Some(server) = run_server {
            server.stop();
        }
        Ok(r)
    }

    /// Serves the live view on `host:port` (localhost, 8765 by default; 0 picks a free
    /// port) until `stop_serving`: every run from now on streams to the Foxglove app, which
    /// connects to the URL this returns (`ws://host:port`, also written to `sys.stderr`).
    /// Serving already, it returns the URL it serves on.
    #[pyo3(signature = (port = 8765, *, host = "127.0.0.1"))]
    fn serve(&mut self, py: Python<'_>, port: i64, host: &str) -> PyResult<String> {
        if let Some(server) = &self.live {
            return Ok(server.url());
        }
        let port =
            u16::try_from(port).map_err(|_| argument(format!("serve: port must be in 0..=65535, got {port}")))?;
        let server = start_live(py, host, port)?;
        let url = server.url();
        self.live = Some(server);
        Ok(url)
    }

    /// Stops the live view `serve` started (nothing if none).
    fn stop_serving(&mut self, py: Python<'_>) {
        if let Some(server) = self.live.take() {
            py.detach(|| server.stop());
        }
    }

    /// `ws://host:port` of the live view `serve` started, or None.
    #[getter]
    fn live_url(&self) -> Option<String> {
        self.live.as_ref().map(LiveServer::url)
    }

    /// Simulated time, s.
    #[getter]
    fn time(&self) -> f64 {
        self.floating.time() as f64
    }

    /// The water. Assigning another (any water class) takes effect from the next step; the
    /// bodies keep their slamming history and radiation coefficients.
    #[getter]
    fn water(&self, py: Python<'_>) -> Py<PyAny> {
        self.water_object.clone_ref(py)
    }

    #[setter]
    fn set_water(&mut self, water: &Bound<'_, PyAny>) -> PyResult<()> {
        let spec = water_of(water)?.spec.clone();
        self.surface = spec.build::<f32>().map_err(water_err)?;
        self.floating.fluid.density = spec.density as f32;
        self.water_object = water.clone().unbind();
        Ok(())
    }

    /// Refills the world's height field in place between steps, and moves it: `heights`
    /// `(nx, nz)` m (the grid's shape), `origin` `(x0, z0)` m (unchanged if None),
    /// `velocities` `(nx, nz, 3)` m/s (only for a grid made with velocities; unchanged if
    /// None). The boat-following window of the seed's WaterController: fill it around the
    /// boat from your own ocean each step. Costs one pass over the nodes; `world.water` is
    /// then a HeightField with the new values.
    #[pyo3(signature = (heights, *, origin = None, velocities = None))]
    fn update_height_field(
        &mut self,
        py: Python<'_>,
        heights: &Bound<'_, PyAny>,
        origin: Option<&Bound<'_, PyAny>>,
        velocities: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let mut spec = water_of(self.water_object.bind(py))?.spec.clone();
        let crate::water::WaterKind::Grid {
            nx,
            nz,
            origin: grid_origin,
            heights: grid_heights,
            velocities: grid_v,
            ..
        } = &mut spec.kind
        else {
            return Err(argument(
                "update_height_field: the world's water is not a HeightField; assign one with `world.water = HeightField(...)`",
            ));
        };
        let (data, shape) = floats(heights, "heights")?;
        if shape != [*nx, *nz] {
            return Err(argument(format!("heights: expected the grid's shape ({nx}, {nz}), got {shape:?}")));
        }
        if let Some(v) = velocities {
            let Some(slot) = grid_v.as_mut() else {
                return Err(argument(
                    "velocities: this HeightField holds no velocities; build it with `velocities=` to move its water",
                ));
            };
            *slot = crate::water::grid_velocities(v, (*nx, *nz))?;
        }
        if let Some(o) = origin {
            *grid_origin = crate::water::grid_origin(o)?;
        }
        *grid_heights = data;
        // The f64 copy (what `world.water` answers) and the world's f32 grid, in place.
        let water = Water::from_spec(spec.clone())?;
        let grid = self.surface.grid_mut().expect("the world's surface is built from its water");
        let crate::water::WaterKind::Grid { origin, heights, velocities, .. } = &spec.kind else { unreachable!() };
        grid.set_origin([origin[0] as f32, origin[1] as f32]).map_err(water_err)?;
        crate::water::fill_grid(grid, heights, velocities.as_deref()).map_err(water_err)?;
        self.water_object = Py::new(py, crate::water::HeightField(water))?.into_any();
        Ok(())
    }

    /// The time step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.world.integration_parameters.dt as f64
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let water = self.water_object.bind(py).repr().map_or_else(|_| "?".into(), |r| r.to_string());
        let n = self.entries.len();
        format!(
            "World({n} {}, t={:?} s, dt={:?} s, water={water})",
            if n == 1 { "body" } else { "bodies" },
            self.time(),
            self.dt()
        )
    }

    /// The bodies, in the order they were added.
    #[getter]
    fn bodies(slf: &Bound<'_, Self>) -> Vec<Body> {
        (0..slf.borrow().entries.len()).map(|index| Body { world: slf.clone().unbind(), index }).collect()
    }
}

/// A body of a `World`. Its state can be read and set (setting the position teleports it).
#[pyclass(module = "hull._hull", unsendable)]
pub struct Body {
    world: Py<World>,
    index: usize,
}

impl Body {
    fn with<R>(&self, py: Python<'_>, f: impl FnOnce(&World, &Entry) -> PyResult<R>) -> PyResult<R> {
        let w = self.world.borrow(py);
        let e = w.entry(self.index)?;
        f(&w, e)
    }

    fn with_mut<R>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&mut World, RigidBodyHandle, FloatingBodyHandle) -> PyResult<R>,
    ) -> PyResult<R> {
        let mut w = self.world.borrow_mut(py);
        let (body, floating) = {
            let e = w.entry(self.index)?;
            (e.body, e.floating)
        };
        f(&mut w, body, floating)
    }
}

#[pymethods]
impl Body {
    /// Position of the body origin, world, m. Setting it teleports the body (and forgets its
    /// slamming history).
    #[getter]
    fn get_position<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let t = self.with(py, |w, e| Ok(na(w.world.bodies[e.body].translation())))?;
        Ok(to_numpy(py, t.as_slice()))
    }
    #[setter]
    fn set_position(&self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let p = vec3_f32(value, "position")?;
        self.with_mut(py, |w, body, floating| {
            w.world.bodies[body].set_translation(glam(&p), true);
            w.floating.reset_history(floating);
            Ok(())
        })
    }

    /// Rotation as a scalar-last unit quaternion `(x, y, z, w)`; set it with a quaternion or a
    /// 3×3 matrix.
    #[getter]
    fn get_rotation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let q = self.with(py, |w, e| Ok(*w.world.bodies[e.body].rotation()))?;
        Ok(to_numpy(py, &[q.x, q.y, q.z, q.w].map(f64::from)))
    }
    #[setter]
    fn set_rotation(&self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let q = rotation(value, "rotation")?;
        let q: Quaternion<f64> = *q.quaternion();
        self.with_mut(py, |w, body, floating| {
            w.world.bodies[body].set_rotation(
                rapier3d::math::Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32),
                true,
            );
            w.floating.reset_history(floating);
            Ok(())
        })
    }

    /// Velocity of the centre of mass, world, m/s.
    #[getter]
    fn get_linear_velocity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let v = self.with(py, |w, e| Ok(na(w.world.bodies[e.body].linvel())))?;
        Ok(to_numpy(py, v.as_slice()))
    }
    #[setter]
    fn set_linear_velocity(&self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = vec3_f32(value, "linear_velocity")?;
        self.with_mut(py, |w, body, _| {
            w.world.bodies[body].set_linvel(glam(&v), true);
            Ok(())
        })
    }

    /// Angular velocity, world, rad/s.
    #[getter]
    fn get_angular_velocity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let v = self.with(py, |w, e| Ok(na(w.world.bodies[e.body].angvel())))?;
        Ok(to_numpy(py, v.as_slice()))
    }
    #[setter]
    fn set_angular_velocity(&self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = vec3_f32(value, "angular_velocity")?;
        self.with_mut(py, |w, body, _| {
            w.world.bodies[body].set_angvel(glam(&v), true);
            Ok(())
        })
    }

    /// Whether the steps build the submerged triangles and waterline segments of this body
    /// (`forces.submerged_triangles`, `forces.waterline`, `forces.center_of_buoyancy`, the
    /// recording's wetted surface). `True` by default in Python; `False` skips them (the
    /// forces, wetted area and waterline length are the same, from the same pass) and steps
    /// the body faster.
    #[getter]
    fn get_keep_pieces(&self, py: Python<'_>) -> PyResult<bool> {
        self.with(py, |w, e| Ok(w.floating.get(e.floating).is_none_or(|b| b.keep_pieces)))
    }
    #[setter]
    fn set_keep_pieces(&self, py: Python<'_>, value: bool) -> PyResult<()> {
        self.with_mut(py, |w, _, floating| {
            if let Some(b) = w.floating.get_mut(floating) {
                b.keep_pieces = value;
            }
            Ok(())
        })
    }

    /// The body's radiation coefficients, `(added_mass, radiation_damping)`, each (6, 6)
    /// (body frame, about the centre of mass), or None when it has none.
    #[getter]
    fn radiation<'py>(&self, py: Python<'py>) -> PyResult<Option<MatrixPair<'py>>> {
        let coefficients = self.with(py, |w, e| Ok(w.floating.get(e.floating).and_then(|b| b.radiation)))?;
        coefficients.map(|c| radiation_arrays(py, &c)).transpose()
    }

    /// Why the body got no radiation coefficients of hull's own (it does not float upright,
    /// is unstable at rest, has too many triangles under water...), or None.
    #[getter]
    fn radiation_error(&self, py: Python<'_>) -> PyResult<Option<String>> {
        self.with(py, |w, e| Ok(w.floating.get(e.floating).and_then(|b| b.radiation_error()).map(|e| e.to_string())))
    }

    /// Mass, kg.
    #[getter]
    fn mass(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |w, e| Ok(w.world.bodies[e.body].mass() as f64))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let (mass, p) = self.with(py, |w, e| {
            let b = &w.world.bodies[e.body];
            Ok((b.mass() as f64, na(b.translation())))
        })?;
        Ok(format!("Body({} of its World, mass={mass:?} kg, position=[{:?}, {:?}, {:?}])", self.index, p.x, p.y, p.z))
    }

    /// The forces of the last step (water and propulsion), with the submerged triangles and
    /// waterline; zero before the first step. Raises `StepError` if the last step skipped
    /// this body.
    #[getter]
    fn forces(&self, py: Python<'_>) -> PyResult<Forces> {
        self.with(py, |w, e| {
            let fb = w.floating.get(e.floating).expect("registered");
            fb.status().map_err(|reason| crate::errors::StepError::new_err(reason.to_string()))?;
            let f = fb.forces();
            let pieces: Vec<_> = fb.parts().iter().map(|p| (p.submerged(), p.waterline())).collect();
            Ok(Forces::from_parts(
                f.force,
                f.torque,
                &f.breakdown,
                f.wetted_area,
                f.waterline_length,
                f.center_of_mass,
                w.floating.fluid.specific_weight() as f64,
                fb.keep_pieces.then_some(pieces),
            ))
        })
    }

    /// Adds an engine at `position` (body frame, m) pushing along `direction` with up to
    /// `max_force` N; acts only under water. Returns its index.
    fn add_thruster(
        &self,
        py: Python<'_>,
        position: &Bound<'_, PyAny>,
        direction: &Bound<'_, PyAny>,
        max_force: f64,
    ) -> PyResult<usize> {
        let thruster = thruster(position, direction, max_force)?;
        self.with_mut(py, |w, _, floating| {
            let fb = w.floating.get_mut(floating).expect("registered");
            fb.thrusters.push(thruster);
            Ok(fb.thrusters.len() - 1)
        })
    }

    /// Sets thruster `index`'s throttle in `[−1, 1]` (full astern to full ahead); outside it
    /// is an error, not a clamp.
    fn set_throttle(&self, py: Python<'_>, index: &Bound<'_, PyAny>, throttle: f64) -> PyResult<()> {
        let index = non_negative(index, "index")?;
        let t = throttle_value(throttle, "throttle")?;
        let index = index.to_usize("index")?;
        self.with_mut(py, |w, _, floating| {
            let fb = w.floating.get_mut(floating).expect("registered");
            let th = fb.thrusters.get_mut(index).ok_or_else(|| argument(format!("thruster {index} does not exist")))?;
            th.throttle = t as f32;
            Ok(())
        })
    }

    /// Adds a rudder of `area` m² at `position` (body frame); returns its index.
    #[pyo3(signature = (position, area, *, aspect_ratio = 1.5, stall_angle = 0.35))]
    fn add_rudder(
        &self,
        py: Python<'_>,
        position: &Bound<'_, PyAny>,
        area: f64,
        aspect_ratio: f64,
        stall_angle: f64,
    ) -> PyResult<usize> {
        let mut r = rudder(position, area)?;
        r.aspect_ratio = scalar(aspect_ratio, "aspect_ratio")? as f32;
        r.stall_angle = scalar(stall_angle, "stall_angle")? as f32;
        self.with_mut(py, |w, _, floating| {
            let fb = w.floating.get_mut(floating).expect("registered");
            fb.rudders.push(r);
            Ok(fb.rudders.len() - 1)
        })
    }

    /// Sets rudder `index`'s angle, rad, about the body's +Y axis, within ±π/2 (beyond, the
    /// rudder would face backwards: an error, and most often an angle given in degrees).
    fn set_rudder_angle(&self, py: Python<'_>, index: &Bound<'_, PyAny>, angle: f64) -> PyResult<()> {
        let index = non_negative(index, "index")?;
        let a = rudder_angle_value(angle, "angle")?;
        let index = index.to_usize("index")?;
        self.with_mut(py, |w, _, floating| {
            let fb = w.floating.get_mut(floating).expect("registered");
            let r = fb.rudders.get_mut(index).ok_or_else(|| argument(format!("rudder {index} does not exist")))?;
            r.angle = a as f32;
            Ok(())
        })
    }
}

/// An added-mass and a damping array.
pub(crate) type MatrixPair<'py> = (Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArrayDyn<f64>>);

/// Radiation coefficients as `(added_mass, damping)` `(6, 6)` arrays.
pub(crate) fn radiation_arrays<'py>(py: Python<'py>, c: &RadiationCoefficients<f32>) -> PyResult<MatrixPair<'py>> {
    let matrix = |m: &Matrix6<f32>| -> Vec<f64> { (0..36).map(|k| m[(k / 6, k % 6)] as f64).collect() };
    let a = to_numpy(py, &matrix(c.added_mass())).reshape(&[6usize, 6][..])?;
    let b = to_numpy(py, &matrix(c.damping())).reshape(&[6usize, 6][..])?;
    Ok((a, b))
}

/// A `(6, 6)` array argument, or zeros when absent.
fn matrix6(value: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Option<Matrix6<f32>>> {
    let Some(value) = value.filter(|v| !v.is_none()) else { return Ok(None) };
    let (data, shape) = floats(value, name)?;
    if shape != [6, 6] {
        return Err(argument(format!("{name}: expected shape (6, 6), got {shape:?}")));
    }
    if let Some(x) = data.iter().find(|x| !x.is_finite()) {
        return Err(argument(format!("{name}: expected finite numbers, got {x}")));
    }
    Ok(Some(Matrix6::from_row_slice(&data).map(|x| x as f32)))
}

/// The body's radiation coefficients from `add_body`'s arguments.
fn radiation_coefficients(
    added_mass: Option<&Bound<'_, PyAny>>,
    damping: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<RadiationCoefficients<f32>>> {
    let (a, b) = (matrix6(added_mass, "added_mass")?, matrix6(damping, "radiation_damping")?);
    if a.is_none() && b.is_none() {
        return Ok(None);
    }
    RadiationCoefficients::new(a.unwrap_or_else(Matrix6::zeros), b.unwrap_or_else(Matrix6::zeros))
        .map(Some)
        .map_err(|e| match e {
            hull_core::StepError::InvalidParameter { name } => argument(format!(
                "{}: expected a symmetric positive semi-definite (6, 6) matrix (its symmetric part has a negative eigenvalue)",
                if name == "radiation.added_mass" { "added_mass" } else { "radiation_damping" }
            )),
            other => argument(other.to_string()),
        })
}

/// A thruster from `add_thruster`'s arguments: `position` (body frame, m), `direction`,
/// `max_force` (N).
pub(crate) fn thruster(
    position: &Bound<'_, PyAny>,
    direction: &Bound<'_, PyAny>,
    max_force: f64,
) -> PyResult<Thruster> {
    let (p, d, f) = (vec3(position, "position")?, vec3(direction, "direction")?, scalar(max_force, "max_force")?);
    // The rapier adapter would push nothing along a zero direction (or one that is zero,
    // subnormal or infinite in its f32): say so instead.
    if !d.cast::<f32>().norm().is_normal() {
        return Err(argument(format!("direction: expected a non-zero vector (body frame), got {:?}", [d.x, d.y, d.z])));
    }
    if f < 0.0 {
        return Err(argument(format!("max_force: expected the thrust at full throttle, N ≥ 0, got {f}")));
    }
    Ok(Thruster::new(Point3::from(p.cast()), d.cast(), f as f32))
}

/// A rudder from `add_rudder`'s arguments: `area` m² at `position` (body frame, m).
/// hull-rapier's defaults for the rest (`Rudder::new`).
pub(crate) fn rudder(position: &Bound<'_, PyAny>, area: f64) -> PyResult<Rudder> {
    let p = vec3(position, "position")?;
    Ok(Rudder::new(Point3::from(p.cast()), scalar(area, "area")? as f32))
}

/// A throttle in `[−1, 1]` (full astern to full ahead); outside it is an error, not a clamp.
pub(crate) fn throttle_value(throttle: f64, name: &str) -> PyResult<f64> {
    let t = scalar(throttle, name)?;
    if !(-1.0..=1.0).contains(&t) {
        return Err(argument(format!("{name}: expected -1 (full astern) to 1 (full ahead), got {t}")));
    }
    Ok(t)
}

/// A rudder angle, rad, within ±π/2 (beyond, the rudder would face backwards: most often an
/// angle given in degrees).
pub(crate) fn rudder_angle_value(angle: f64, name: &str) -> PyResult<f64> {
    let a = scalar(angle, name)?;
    if a.abs() > std::f64::consts::FRAC_PI_2 {
        return Err(argument(format!(
            "{name}: expected a rudder angle in radians within ±π/2, got {a} (degrees? use math.radians)"
        )));
    }
    Ok(a)
}
