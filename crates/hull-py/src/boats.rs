//! `hull.BoatBatch`: many independent one-boat worlds, stepped together in one call with the
//! GIL released, spread over a thread pool. The engine of `hull.envs.BoatVectorEnv`, and of
//! anything else that runs many boats that do not meet (design sweeps, Monte Carlo runs).
//!
//! Each boat is a whole `World` of its own (a rapier3d world, hull-rapier's floating set, its
//! own water and clock), built by the same code as `World.add_body` and stepped by the same
//! two calls as `World.step`, so a boat here follows the same trajectory as one in a `World`.
//! Boats are independent, so the result does not depend on the threads, bit for bit.

use hull_core::nalgebra::{UnitQuaternion, Vector3};
use hull_rapier::{FloatingBodyHandle, FloatingBodySet, Rudder, Thruster};
use numpy::{PyArray2, PyArrayMethods, PyUntypedArrayMethods, ToPyArray};
use pyo3::prelude::*;
use rapier3d::pipeline::PhysicsWorld;
use rapier3d::prelude::RigidBodyHandle;

use crate::arrays::{floats, non_negative, non_negative_or, time_step_f32, vec3_f32, within_f32};
use crate::errors::{argument, water as water_err};
use crate::hull::{PyHull, cores};
use crate::water::{AnyWater, FlatWater, Water, WaterKind, water_of};
use crate::world::{BodySpec, MatrixPair, radiation_arrays, rudder, rudder_angle_value, throttle_value, thruster};

/// Numbers per boat in `BoatBatch.state`: position (3), rotation quaternion `(x, y, z, w)`
/// (4), linear velocity (3), angular velocity (3), all in the world frame.
const STATE: usize = 13;

/// The most boats a batch holds: far more than a machine steps at a useful rate.
const MAX_BOATS: usize = 1 << 20;

/// One boat in a world of its own.
struct Lone {
    world: PhysicsWorld,
    floating: FloatingBodySet,
    surface: AnyWater<f32>,
    body: RigidBodyHandle,
    handle: FloatingBodyHandle,
}

impl Lone {
    /// Sets the controls (throttles, then rudder angles) and takes `steps` steps, as
    /// `World.step` does.
    fn advance(&mut self, controls: &[f64], steps: usize) {
        let fb = self.floating.get_mut(self.handle).expect("registered");
        let (throttles, angles) = controls.split_at(fb.thrusters.len());
        for (t, &c) in fb.thrusters.iter_mut().zip(throttles) {
            t.throttle = c as f32;
        }
        for (r, &c) in fb.rudders.iter_mut().zip(angles) {
            r.angle = c as f32;
        }
        for _ in 0..steps {
            self.floating.update_world(&mut self.world, &self.surface);
            self.world.step();
        }
    }

    fn write_state(&self, out: &mut [f64]) {
        let rb = &self.world.bodies[self.body];
        let (p, q, v, w) = (rb.translation(), rb.rotation(), rb.linvel(), rb.angvel());
        let values = [p.x, p.y, p.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z, w.x, w.y, w.z];
        for (o, x) in out.iter_mut().zip(values) {
            *o = x as f64;
        }
    }
}

/// `n` independent boats of one design, each alone in a world with its own water. Usable
/// from any Python thread (pyo3 borrows it for each call, so concurrent calls are refused).
#[pyclass(module = "hull._hull")]
pub struct BoatBatch {
    spec: BodySpec,
    thrusters: Vec<Thruster>,
    rudders: Vec<Rudder>,
    dt: f32,
    gravity: f32,
    boats: Vec<Lone>,
    waters: Vec<Py<PyAny>>,
    /// `None`: every boat on the caller's thread.
    pool: Option<rayon::ThreadPool>,
}

impl BoatBatch {
    /// A new world holding the boat at rest at the pose, in `water`.
    fn build(
        &self,
        water: &Bound<'_, PyAny>,
        position: &Vector3<f64>,
        rotation: &UnitQuaternion<f64>,
    ) -> PyResult<Lone> {
        let water = water_of(water)?;
        let surface = water.spec.build::<f32>().map_err(water_err)?;
        let mut world =
            PhysicsWorld { gravity: rapier3d::math::Vector::new(0.0, -self.gravity, 0.0), ..Default::default() };
        world.integration_parameters.dt = self.dt;
        let mut floating = FloatingBodySet::new();
        floating.fluid = hull_core::Fluid { density: water.spec.density as f32, gravity: self.gravity };
        let (body, handle) = self.spec.insert(&mut world, &mut floating, position, rotation, false)?;
        let fb = floating.get_mut(handle).expect("just inserted");
        // The batch reads no pieces: the step keeps none.
        fb.keep_pieces = false;
        fb.thrusters.clone_from(&self.thrusters);
        fb.rudders.clone_from(&self.rudders);
        Ok(Lone { world, floating, surface, body, handle })
    }

    fn index(&self, index: &Bound<'_, PyAny>) -> PyResult<usize> {
        let i = non_negative(index, "index")?.to_usize("index")?;
        if i >= self.boats.len() {
            return Err(argument(format!("index: boat {i} does not exist (the batch has {})", self.boats.len())));
        }
        Ok(i)
    }

    fn controls_per_boat(&self) -> usize {
        self.thrusters.len() + self.rudders.len()
    }

    /// Reads `actions` `(n, controls)`, checking every value; row by row, throttles then
    /// rudder angles.
    fn read_controls(&self, actions: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        let (n, k, nt) = (self.boats.len(), self.controls_per_boat(), self.thrusters.len());
        let (data, shape) = floats(actions, "actions")?;
        if shape != [n, k] {
            return Err(argument(format!(
                "actions: expected shape ({n}, {k}): a row per boat of {nt} throttle(s), then {} rudder angle(s); got {shape:?}",
                self.rudders.len()
            )));
        }
        let check = |c: usize, x: f64, name: &str| {
            if c < nt { throttle_value(x, name) } else { rudder_angle_value(x, name) }
        };
        // The entry's name is written only for the error: the check runs every step.
        if let Some(i) = data.iter().enumerate().position(|(i, &x)| check(i % k, x, "").is_err()) {
            let (j, c) = (i / k, i % k);
            check(c, data[i], &format!("actions[{j}, {c}]"))?;
        }
        Ok(data)
    }

    fn output<'py>(&self, py: Python<'py>, out: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.boats.len();
        let Some(out) = out.filter(|o| !o.is_none()) else {
            return Ok(PyArray2::zeros(py, [n, STATE], false));
        };
        let array = out
            .cast::<PyArray2<f64>>()
            .map_err(|_| argument(format!("out: expected a float64 numpy array of shape ({n}, {STATE})")))?;
        if array.shape() != [n, STATE] || !array.is_c_contiguous() {
            return Err(argument(format!(
                "out: expected a C-contiguous float64 array of shape ({n}, {STATE}), got shape {:?}",
                array.shape()
            )));
        }
        Ok(array.clone())
    }
}

#[pymethods]
impl BoatBatch {
    #[new]
    #[pyo3(signature = (hull, mass, n, *, dt = 1.0 / 60.0, water = None, gravity = 9.81, center_of_mass = None, inertia = None, linear_damping = 0.0, angular_damping = 0.0, params = None, added_mass = None, radiation_damping = None, radiation = true, thrusters = None, rudders = None, threads = None))]
    #[allow(clippy::too_many_arguments)]
    fn py_new(
        py: Python<'_>,
        hull: PyRef<'_, PyHull>,
        mass: f64,
        n: &Bound<'_, PyAny>,
        dt: f64,
        water: Option<&Bound<'_, PyAny>>,
        gravity: f64,
        center_of_mass: Option<&Bound<'_, PyAny>>,
        inertia: Option<&Bound<'_, PyAny>>,
        linear_damping: f64,
        angular_damping: f64,
        params: Option<&Bound<'_, PyAny>>,
        added_mass: Option<&Bound<'_, PyAny>>,
        radiation_damping: Option<&Bound<'_, PyAny>>,
        radiation: bool,
        thrusters: Option<Vec<Bound<'_, PyAny>>>,
        rudders: Option<Vec<Bound<'_, PyAny>>>,
        threads: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let n = non_negative(n, "n")?.to_usize("n")?;
        if n == 0 || n > MAX_BOATS {
            return Err(argument(format!("n: expected at least one boat and at most {MAX_BOATS}, got {n}")));
        }
        let dt = time_step_f32(dt)?;
        if !(gravity.is_finite() && gravity >= 0.0 && within_f32(gravity)) {
            return Err(argument(format!(
                "gravity: expected g ≥ 0 (m/s², acting along -Y) within f32's range (below 3.4e38), got {gravity}"
            )));
        }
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
        let thrusters = thrusters
            .unwrap_or_default()
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let (p, d, f): (Bound<'_, PyAny>, Bound<'_, PyAny>, f64) = t
                    .extract()
                    .map_err(|_| argument(format!("thrusters[{i}]: expected (position, direction, max_force)")))?;
                thruster(&p, &d, f).map_err(|e| argument(format!("thrusters[{i}]: {}", e.value(t.py()))))
            })
            .collect::<PyResult<Vec<_>>>()?;
        let rudders = rudders
            .unwrap_or_default()
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let described: Result<(Bound<'_, PyAny>, f64), _> = r.extract();
                let (p, area) = described.map_err(|_| argument(format!("rudders[{i}]: expected (position, area)")))?;
                rudder(&p, area).map_err(|e| argument(format!("rudders[{i}]: {}", e.value(r.py()))))
            })
            .collect::<PyResult<Vec<_>>>()?;
        let threads = non_negative_or(threads, "threads", cores() as u64)?.to_usize("threads")?.clamp(1, n);
        let pool = if threads > 1 {
            Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .thread_name(|i| format!("hull-boats-{i}"))
                    .build()
                    .map_err(|e| argument(format!("threads: could not start {threads} threads: {e}")))?,
            )
        } else {
            None
        };
        let water: Py<PyAny> = match water {
            Some(w) if !w.is_none() => w.clone().unbind(),
            _ => Py::new(py, FlatWater(Water::new(WaterKind::Flat { level: 0.0 }, 1025.0, None, 9.81)?))?.into_any(),
        };
        let mut batch = Self {
            spec,
            thrusters,
            rudders,
            dt,
            gravity: gravity as f32,
            boats: Vec::with_capacity(n),
            waters: Vec::with_capacity(n),
            pool,
        };
        let (origin, upright) = (Vector3::zeros(), UnitQuaternion::identity());
        for _ in 0..n {
            let boat = batch.build(water.bind(py), &origin, &upright)?;
            batch.boats.push(boat);
            batch.waters.push(water.clone_ref(py));
        }
        Ok(batch)
    }

    /// Puts boat `index` back at rest at `position` and `rotation` (or moves it with the
    /// velocities given), in `water` (its own kept if None), with its clock at 0 and no
    /// history: a new world, the same as the boat the batch was built with.
    #[pyo3(signature = (index, *, water = None, position = None, rotation = None, linear_velocity = None, angular_velocity = None))]
    #[allow(clippy::too_many_arguments)]
    fn reset(
        &mut self,
        py: Python<'_>,
        index: &Bound<'_, PyAny>,
        water: Option<&Bound<'_, PyAny>>,
        position: Option<&Bound<'_, PyAny>>,
        rotation: Option<&Bound<'_, PyAny>>,
        linear_velocity: Option<&Bound<'_, PyAny>>,
        angular_velocity: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let i = self.index(index)?;
        let water = match water {
            Some(w) if !w.is_none() => w.clone().unbind(),
            _ => self.waters[i].clone_ref(py),
        };
        let vector = |v: Option<&Bound<'_, PyAny>>, name: &str| -> PyResult<Vector3<f64>> {
            v.map_or(Ok(Vector3::zeros()), |v| vec3_f32(v, name))
        };
        let position = vector(position, "position")?;
        let q = rotation.map_or(Ok(UnitQuaternion::identity()), |r| crate::arrays::rotation(r, "rotation"))?;
        let v = vector(linear_velocity, "linear_velocity")?;
        let w = vector(angular_velocity, "angular_velocity")?;
        let mut boat = self.build(water.bind(py), &position, &q)?;
        let rb = &mut boat.world.bodies[boat.body];
        let cast = |v: Vector3<f64>| rapier3d::math::Vector::new(v.x as f32, v.y as f32, v.z as f32);
        rb.set_linvel(cast(v), true);
        rb.set_angvel(cast(w), true);
        self.boats[i] = boat;
        self.waters[i] = water;
        Ok(())
    }

    /// Sets every boat's controls from `actions` `(n, controls)`, a row per boat of its
    /// throttles in `[-1, 1]` then its rudder angles in rad within ±π/2 (in the order given
    /// to the constructor; out of range is an `ArgumentError` naming the entry, not a clamp),
    /// takes `steps` steps of `dt` (default 1) and returns `state`. The boats are stepped on
    /// the batch's threads with the GIL released. `out`, a C-contiguous float64 `(n, 13)`
    /// array, receives the state in place of a new array. `active`, a bool `(n,)` array,
    /// steps only the boats it marks (the others keep their state and clock).
    #[pyo3(
        signature = (actions, steps = None, *, out = None, active = None),
        text_signature = "($self, actions, steps=1, *, out=None, active=None)"
    )]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: &Bound<'py, PyAny>,
        steps: Option<&Bound<'py, PyAny>>,
        out: Option<&Bound<'py, PyAny>>,
        active: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let steps = non_negative_or(steps, "steps", 1)?.to_usize("steps")?;
        let controls = self.read_controls(actions)?;
        let n = self.boats.len();
        let active: Vec<bool> = match active.filter(|a| !a.is_none()) {
            None => vec![true; n],
            Some(a) => {
                let mask: Vec<bool> = a
                    .extract::<numpy::PyReadonlyArray1<'_, bool>>()
                    .map_err(|_| argument(format!("active: expected a bool numpy array of shape ({n},)")))?
                    .as_array()
                    .to_vec();
                if mask.len() != n {
                    return Err(argument(format!("active: expected shape ({n},), got ({},)", mask.len())));
                }
                mask
            }
        };
        let array = self.output(py, out)?;
        let mut state = vec![0.0; self.boats.len() * STATE];
        let k = self.controls_per_boat();
        let (boats, controls, pool, active) = (&mut self.boats, &controls, &self.pool, &active);
        py.detach(|| {
            let one = |(j, (boat, out)): (usize, (&mut Lone, &mut [f64]))| {
                if active[j] {
                    boat.advance(&controls[j * k..(j + 1) * k], steps);
                }
                boat.write_state(out);
            };
            match pool {
                Some(pool) => pool.install(|| {
                    use rayon::prelude::*;
                    boats.par_iter_mut().zip(state.par_chunks_mut(STATE)).enumerate().for_each(one);
                }),
                None => boats.iter_mut().zip(state.chunks_mut(STATE)).enumerate().for_each(one),
            }
        });
        array.readwrite().as_slice_mut().expect("C-contiguous, checked").copy_from_slice(&state);
        Ok(array)
    }

    /// Every boat's state now, `(n, 13)`: position (m), rotation `(x, y, z, w)`, linear
    /// velocity (m/s) and angular velocity (rad/s), world frame. `out` as for `step`.
    #[pyo3(signature = (*, out = None))]
    fn state<'py>(&self, py: Python<'py>, out: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let array = self.output(py, out)?;
        {
            let mut rw = array.readwrite();
            let slice = rw.as_slice_mut().expect("C-contiguous, checked");
            for (boat, row) in self.boats.iter().zip(slice.chunks_mut(STATE)) {
                boat.write_state(row);
            }
        }
        Ok(array)
    }

    /// Each boat's simulated time since its last reset, s, `(n,)`.
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        let t: Vec<f64> = self.boats.iter().map(|b| b.floating.time() as f64).collect();
        t.to_pyarray(py)
    }

    /// Boat `index`'s water.
    fn water(&self, py: Python<'_>, index: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        Ok(self.waters[self.index(index)?].clone_ref(py))
    }

    /// The controls per boat: throttles, then rudder angles.
    #[getter]
    fn controls(&self) -> usize {
        self.controls_per_boat()
    }

    /// The time step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.dt as f64
    }

    /// The threads the boats are stepped on.
    #[getter]
    fn threads(&self) -> usize {
        self.pool.as_ref().map_or(1, |p| p.current_num_threads())
    }

    /// Boat `index`'s radiation coefficients, `(added_mass, damping)` `(6, 6)` each, or None.
    fn radiation<'py>(&self, py: Python<'py>, index: &Bound<'py, PyAny>) -> PyResult<Option<MatrixPair<'py>>> {
        let boat = &self.boats[self.index(index)?];
        let fb = boat.floating.get(boat.handle).expect("registered");
        fb.radiation.as_ref().map(|c| radiation_arrays(py, c)).transpose()
    }

    fn __len__(&self) -> usize {
        self.boats.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "BoatBatch({} boats, {} thruster(s), {} rudder(s), dt={:?} s, {} thread(s))",
            self.boats.len(),
            self.thrusters.len(),
            self.rudders.len(),
            self.dt as f64,
            self.threads()
        )
    }
}
