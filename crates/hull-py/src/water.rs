//! The Python water classes. Each keeps its parameters (to build an `f32` copy for the
//! rapier world) and its `f64` surface for the solver.

use hull_core::nalgebra::{self, Point3, Vector3};
use hull_core::water::Spectrum;
use hull_core::water::{
    AiryWaves as CoreAiry, EdgePolicy, FlatWater as CoreFlat, GerstnerWaves as CoreGerstner, HeightField as CoreGrid,
    QUERY_LANES, SampleRegion, SampledWaves, SeaState, WaterSurface, WaveComponent, WavePressure, WaveSampling,
    WithCurrent,
};
use hull_core::{Real, WaterError};
use numpy::{PyArrayDyn, PyArrayMethods, ToPyArray};
use pyo3::prelude::*;

use crate::arrays::{NonNegative, floats, non_negative_or, scalar, to_numpy, vec3};
use crate::errors::{argument, water as water_err};

/// What kind of surface, with its parameters.
#[derive(Clone, Debug)]
pub enum WaterKind {
    Flat {
        level: f64,
    },
    Airy {
        components: Vec<[f64; 4]>,
        depth: Option<f64>,
        mean_level: f64,
    },
    Gerstner {
        components: Vec<[f64; 4]>,
        steepness: f64,
        mean_level: f64,
    },
    Sea {
        state: SeaState,
        components: usize,
    },
    /// `velocities`: three per node (x-major), or none (still water under the grid).
    Grid {
        nx: usize,
        nz: usize,
        origin: [f64; 2],
        spacing: f64,
        heights: Vec<f64>,
        velocities: Option<Vec<f64>>,
        clamp: bool,
    },
}

/// A water surface's full description.
#[derive(Clone, Debug)]
pub struct WaterSpec {
    pub kind: WaterKind,
    pub density: f64,
    pub current: Vector3<f64>,
    pub gravity: f64,
    /// The pressure model of waves (ignored by flat water and grids).
    pub pressure: WavePressure,
    /// How the step evaluates Airy waves and seas (ignored by the other surfaces).
    pub sampling: WaveSampling,
}

/// Any of the surfaces, in `T`, with its current.
#[derive(Clone, Debug)]
pub enum Surface<T: nalgebra::Scalar> {
    Flat(CoreFlat<T>),
    Airy(CoreAiry<T, Vec<WaveComponent<T>>>),
    Gerstner(CoreGerstner<T, Vec<WaveComponent<T>>>),
    Grid(CoreGrid<T, Vec<T>>),
}

#[derive(Clone, Debug)]
pub struct AnyWater<T: nalgebra::Scalar> {
    surface: Surface<T>,
    current: Vector3<T>,
}

impl<T: Real> AnyWater<T> {
    /// The surface itself, whatever its kind (its own velocity field: zero for flat water and
    /// the grid, the orbital velocity for waves).
    fn inner(&self) -> &dyn WaterSurface<T> {
        match &self.surface {
            Surface::Flat(w) => w,
            Surface::Airy(w) => w,
            Surface::Gerstner(w) => w,
            Surface::Grid(w) => w,
        }
    }
}

impl<T: Real> WaterSurface<T> for AnyWater<T> {
    fn elevation(&self, x: T, z: T, time: T) -> Result<T, WaterError> {
        self.inner().elevation(x, z, time)
    }
    fn elevations(&self, points: &[Point3<T>], time: T, out: &mut [T]) -> Result<(), WaterError> {
        self.inner().elevations(points, time, out)
    }
    fn elevation_lanes(
        &self,
        x: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        out: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        self.inner().elevation_lanes(x, z, time, out)
    }
    fn pressure_head_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        self.inner().pressure_head_lanes(x, y, z, time, heads)
    }
    fn pressure_heads(&self, points: &[Point3<T>], time: T, heads: &mut [T]) -> Result<(), WaterError> {
        self.inner().pressure_heads(points, time, heads)
    }
    /// The waves' grid (the step's fast path in a sea), with the current added.
    fn sample_grid<'d>(
        &self,
        region: &SampleRegion<T>,
        time: T,
        data: &'d mut [T],
    ) -> Result<Option<SampledWaves<'d, T>>, WaterError> {
        Ok(self.inner().sample_grid(region, time, data)?.map(|grid| grid.with_current(self.current)))
    }
    fn velocity(&self, point: &Point3<T>, time: T) -> Vector3<T> {
        self.inner().velocity(point, time) + self.current
    }
    fn velocity_at(&self, point: &Point3<T>, height: T, time: T) -> Vector3<T> {
        self.inner().velocity_at(point, height, time) + self.current
    }
    fn velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        heights: &[T; QUERY_LANES],
        time: T,
        out: &mut [Vector3<T>; QUERY_LANES],
    ) {
        self.inner().velocity_lanes(x, y, z, heights, time, out);
        for u in out.iter_mut() {
            *u += self.current;
        }
    }
    /// Forwarded so that the waves answering both in one query (deep-water Airy) do, with
    /// the current added by hull-core's `WithCurrent`, as `velocity_lanes` adds it.
    fn pressure_head_and_velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
        velocities: &mut [Vector3<T>; QUERY_LANES],
    ) -> Result<bool, WaterError> {
        WithCurrent::new(self.inner(), self.current).pressure_head_and_velocity_lanes(x, y, z, time, heads, velocities)
    }
    /// Forwarded as `pressure_head_and_velocity_lanes` is.
    fn elevation_head_and_velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        level: T,
        rise: &[T; QUERY_LANES],
        eta: &mut [T; QUERY_LANES],
        heads: &mut [T; QUERY_LANES],
        velocities: &mut [Vector3<T>; QUERY_LANES],
    ) -> Result<bool, WaterError> {
        WithCurrent::new(self.inner(), self.current)
            .elevation_head_and_velocity_lanes(x, y, z, time, level, rise, eta, heads, velocities)
    }
    fn uniform_velocity(&self) -> Option<Vector3<T>> {
        self.inner().uniform_velocity().map(|u| u + self.current)
    }
    fn elevation_bounds(&self) -> Option<(T, T)> {
        self.inner().elevation_bounds()
    }
    fn uniform_elevation(&self) -> Option<T> {
        self.inner().uniform_elevation()
    }
}

fn components<T: Real>(c: &[[f64; 4]], depth: Option<f64>, gravity: f64) -> Result<Vec<WaveComponent<T>>, WaterError> {
    c.iter()
        .map(|&[a, l, d, p]| {
            WaveComponent::new(T::lit(a), T::lit(l), T::lit(d), T::lit(p), depth.map(T::lit), T::lit(gravity))
        })
        .collect()
}

impl WaterSpec {
    /// The surface in `T`.
    pub fn build<T: Real>(&self) -> Result<AnyWater<T>, WaterError> {
        let surface = match &self.kind {
            WaterKind::Flat { level } => Surface::Flat(CoreFlat::new(T::lit(*level))),
            WaterKind::Airy { components: c, depth, mean_level } => Surface::Airy(
                CoreAiry::new(components(c, *depth, self.gravity)?, T::lit(*mean_level), depth.map(T::lit))?
                    .with_pressure(self.pressure)
                    .with_sampling(self.sampling)?,
            ),
            WaterKind::Gerstner { components: c, steepness, mean_level } => Surface::Gerstner(
                CoreGerstner::new(components(c, None, self.gravity)?, T::lit(*mean_level), T::lit(*steepness))?
                    .with_pressure(self.pressure),
            ),
            WaterKind::Sea { state, components } => {
                Surface::Airy(state.airy::<T>(*components)?.with_pressure(self.pressure).with_sampling(self.sampling)?)
            }
            WaterKind::Grid { nx, nz, origin, spacing, heights, velocities, clamp } => {
                let origin = [T::lit(origin[0]), T::lit(origin[1])];
                let mut grid = match velocities {
                    Some(_) => CoreGrid::allocate_with_velocity(*nx, *nz, origin, T::lit(*spacing), T::zero())?,
                    None => CoreGrid::allocate(*nx, *nz, origin, T::lit(*spacing), T::zero())?,
                };
                fill_grid(&mut grid, heights, velocities.as_deref())?;
                Surface::Grid(grid.with_edge_policy(if *clamp { EdgePolicy::Clamp } else { EdgePolicy::Error }))
            }
        };
        Ok(AnyWater { surface, current: self.current.map(T::lit) })
    }
}

/// Copies `heights` (and `velocities`, three per node) into `grid` and updates its planes.
pub fn fill_grid<T: Real>(
    grid: &mut CoreGrid<T, Vec<T>>,
    heights: &[f64],
    velocities: Option<&[f64]>,
) -> Result<(), WaterError> {
    for (dst, src) in grid.heights_mut().iter_mut().zip(heights) {
        *dst = T::lit(*src);
    }
    if let (Some(dst), Some(src)) = (grid.velocities_mut(), velocities) {
        for (d, s) in dst.iter_mut().zip(src) {
            *d = T::lit(*s);
        }
    }
    grid.update_planes()
}

impl<T: Real> AnyWater<T> {
    /// The height field, if this water is one.
    pub fn grid_mut(&mut self) -> Option<&mut CoreGrid<T, Vec<T>>> {
        match &mut self.surface {
            Surface::Grid(g) => Some(g),
            _ => None,
        }
    }
}

/// The water's shared state on the Python side.
#[derive(Clone, Debug)]
pub struct Water {
    pub spec: WaterSpec,
    pub surface: AnyWater<f64>,
}

impl Water {
    pub fn new(kind: WaterKind, density: f64, current: Option<&Bound<'_, PyAny>>, gravity: f64) -> PyResult<Self> {
        Self::with_models(kind, density, current, gravity, WavePressure::Linear, WaveSampling::default())
    }

    /// Waves with the pressure model named `pressure`: `"linear"` (linear theory's
    /// incident-wave pressure, decaying with depth) or `"surface"` (hydrostatic under the
    /// local surface, Kerner's).
    /// `sampling` names how the step evaluates Airy waves and seas: `"grid"` (sampled once per
    /// step on a grid around the body, the default) or `"direct"` (every component summed at
    /// every vertex).
    pub fn waves(
        kind: WaterKind,
        density: f64,
        current: Option<&Bound<'_, PyAny>>,
        gravity: f64,
        pressure: &str,
        sampling: &str,
    ) -> PyResult<Self> {
        let pressure = match pressure {
            "linear" => WavePressure::Linear,
            "surface" => WavePressure::SurfaceFollowing,
            other => {
                return Err(argument(format!(
                    "pressure: expected \"linear\" (decaying with depth, the default) or \"surface\" \
                     (hydrostatic under the local surface), got {other:?}"
                )));
            }
        };
        let sampling = match sampling {
            "grid" => WaveSampling::default(),
            "direct" => WaveSampling::Direct,
            other => {
                return Err(argument(format!(
                    "sampling: expected \"grid\" (sampled once per step around the body, the default) or \
                     \"direct\" (every component at every vertex), got {other:?}"
                )));
            }
        };
        Self::with_models(kind, density, current, gravity, pressure, sampling)
    }

    fn with_models(
        kind: WaterKind,
        density: f64,
        current: Option<&Bound<'_, PyAny>>,
        gravity: f64,
        pressure: WavePressure,
        sampling: WaveSampling,
    ) -> PyResult<Self> {
        let density = scalar(density, "density")?;
        if density <= 0.0 {
            return Err(water_err(WaterError::InvalidParameter { name: "density", reason: "must be positive" }));
        }
        let gravity = scalar(gravity, "gravity")?;
        if gravity <= 0.0 {
            return Err(water_err(WaterError::InvalidParameter { name: "gravity", reason: "must be positive" }));
        }
        let current = match current {
            Some(c) => vec3(c, "current")?,
            None => Vector3::zeros(),
        };
        Self::from_spec(WaterSpec { kind, density, current, gravity, pressure, sampling })
    }

    /// The water of a description (its values checked by building it).
    pub fn from_spec(spec: WaterSpec) -> PyResult<Self> {
        let surface = spec.build::<f64>().map_err(water_err)?;
        Ok(Self { spec, surface })
    }

    /// The sampling's name (`"grid"` or `"direct"`).
    pub fn sampling_name(&self) -> &'static str {
        match self.spec.sampling {
            WaveSampling::Direct => "direct",
            WaveSampling::Grid { .. } => "grid",
        }
    }

    /// The pressure model's name (`"linear"` or `"surface"`).
    pub fn pressure_name(&self) -> &'static str {
        match self.spec.pressure {
            WavePressure::Linear => "linear",
            WavePressure::SurfaceFollowing => "surface",
        }
    }

    fn height(&self, py: Python<'_>, x: &Bound<'_, PyAny>, z: &Bound<'_, PyAny>, t: f64) -> PyResult<Py<PyAny>> {
        let t = scalar(t, "t")?;
        let (xs, xshape) = floats(x, "x")?;
        let (zs, zshape) = floats(z, "z")?;
        let (shape, n) = match (xs.len(), zs.len()) {
            (a, b) if xshape == zshape => (xshape.clone(), a.max(b)),
            (1, b) if xshape.is_empty() => (zshape.clone(), b),
            (a, 1) if zshape.is_empty() => (xshape.clone(), a),
            _ => return Err(argument(format!("x and z: shapes {xshape:?} and {zshape:?} do not match"))),
        };
        let surface = &self.surface;
        let out: Result<Vec<f64>, WaterError> = py.detach(|| {
            (0..n)
                .map(|i| {
                    surface.elevation(xs[if xs.len() == 1 { 0 } else { i }], zs[if zs.len() == 1 { 0 } else { i }], t)
                })
                .collect()
        });
        let out = out.map_err(water_err)?;
        if let Some(i) = out.iter().position(|e| !e.is_finite()) {
            let (x, z) = (xs[if xs.len() == 1 { 0 } else { i }], zs[if zs.len() == 1 { 0 } else { i }]);
            return Err(not_finite("elevation", x, z, t));
        }
        if shape.is_empty() {
            return Ok(out[0].into_pyobject(py)?.into_any().unbind());
        }
        let array = out.to_pyarray(py).reshape(shape)?;
        Ok(array.into_any().unbind())
    }
}

/// A query whose answer overflowed: the wave phases `k·x − ω t` of a time or position far
/// too large are infinite.
fn not_finite(what: &str, x: f64, z: f64, t: f64) -> PyErr {
    crate::errors::WaterError::new_err(format!(
        "the water {what} at x = {x}, z = {z}, t = {t} is not finite (time or position too large for the waves)"
    ))
}

macro_rules! water_methods {
    ($ty:ident) => {
        #[pymethods]
        impl $ty {
            /// The surface elevation η(x, z, t), m: vectorised over numpy arrays (broadcasting a
            /// scalar against an array).
            #[pyo3(signature = (x, z, t = 0.0))]
            fn height(
                &self,
                py: Python<'_>,
                x: &Bound<'_, PyAny>,
                z: &Bound<'_, PyAny>,
                t: f64,
            ) -> PyResult<Py<PyAny>> {
                self.0.height(py, x, z, t)
            }

            /// The water's velocity at a world point (current plus orbital velocity), m/s.
            #[pyo3(signature = (point, t = 0.0))]
            fn velocity<'py>(
                &self,
                py: Python<'py>,
                point: &Bound<'py, PyAny>,
                t: f64,
            ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
                let p = vec3(point, "point")?;
                let t = scalar(t, "t")?;
                let v = self.0.surface.velocity(&Point3::from(p), t);
                if !v.iter().all(|c| c.is_finite()) {
                    return Err(not_finite("velocity", p.x, p.z, t));
                }
                Ok(to_numpy(py, v.as_slice()))
            }

            /// Water density, kg/m³.
            #[getter]
            fn density(&self) -> f64 {
                self.0.spec.density
            }

            /// Gravitational acceleration, m/s², as the water was built with (its waves'
            /// dispersion; the analysis helpers weigh bodies with it).
            #[getter]
            fn gravity(&self) -> f64 {
                self.0.spec.gravity
            }

            /// Uniform current, world frame, m/s.
            #[getter]
            fn current<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
                to_numpy(py, self.0.spec.current.as_slice())
            }
        }
    };
}

/// Still water at a level.
#[pyclass(module = "hull._hull", frozen)]
pub struct FlatWater(pub Water);

#[pymethods]
impl FlatWater {
    fn __reduce__(&self, py: Python<'_>) -> crate::Reduced<(State,)> {
        reduce(py, &self.0)
    }
    fn __repr__(&self) -> String {
        self.0.spec.describe()
    }
    #[new]
    #[pyo3(signature = (level = 0.0, density = 1025.0, *, current = None, gravity = 9.81))]
    fn py_new(level: f64, density: f64, current: Option<&Bound<'_, PyAny>>, gravity: f64) -> PyResult<Self> {
        Ok(Self(Water::new(WaterKind::Flat { level: scalar(level, "level")? }, density, current, gravity)?))
    }

    /// Height of the surface, m.
    #[getter]
    fn level(&self) -> f64 {
        match self.0.spec.kind {
            WaterKind::Flat { level } => level,
            _ => unreachable!("FlatWater holds flat water"),
        }
    }
}
water_methods!(FlatWater);

/// The per-component parameters (amplitude, wavelength, direction, phase), broadcast.
fn wave_components(
    amplitudes: &Bound<'_, PyAny>,
    wavelengths: &Bound<'_, PyAny>,
    directions: &Bound<'_, PyAny>,
    phases: &Bound<'_, PyAny>,
) -> PyResult<Vec<[f64; 4]>> {
    let columns = [
        floats(amplitudes, "amplitudes")?.0,
        floats(wavelengths, "wavelengths")?.0,
        floats(directions, "directions")?.0,
        floats(phases, "phases")?.0,
    ];
    let n = columns.iter().map(Vec::len).max().unwrap_or(0);
    let names = ["amplitudes", "wavelengths", "directions", "phases"];
    for (c, name) in columns.iter().zip(names) {
        if c.len() != n && c.len() != 1 {
            return Err(argument(format!("{name}: expected {n} values (or one), got {}", c.len())));
        }
    }
    if n == 0 {
        return Err(argument("amplitudes: expected at least one wave component"));
    }
    Ok((0..n).map(|i| columns.each_ref().map(|c| if c.len() == 1 { c[0] } else { c[i] })).collect())
}

/// A sum of linear (Airy) waves.
#[pyclass(module = "hull._hull", frozen)]
pub struct AiryWaves(pub Water);

#[pymethods]
impl AiryWaves {
    fn __reduce__(&self, py: Python<'_>) -> crate::Reduced<(State,)> {
        reduce(py, &self.0)
    }
    fn __repr__(&self) -> String {
        self.0.spec.describe()
    }
    #[new]
    #[pyo3(signature = (amplitudes, wavelengths, directions = None, phases = None, *, depth = None, mean_level = 0.0, density = 1025.0, current = None, gravity = 9.81, pressure = "linear", sampling = "grid"))]
    #[allow(clippy::too_many_arguments)]
    fn py_new(
        py: Python<'_>,
        amplitudes: &Bound<'_, PyAny>,
        wavelengths: &Bound<'_, PyAny>,
        directions: Option<&Bound<'_, PyAny>>,
        phases: Option<&Bound<'_, PyAny>>,
        depth: Option<f64>,
        mean_level: f64,
        density: f64,
        current: Option<&Bound<'_, PyAny>>,
        gravity: f64,
        pressure: &str,
        sampling: &str,
    ) -> PyResult<Self> {
        let zero = 0.0f64.into_pyobject(py)?.into_any();
        let components =
            wave_components(amplitudes, wavelengths, directions.unwrap_or(&zero), phases.unwrap_or(&zero))?;
        let kind = WaterKind::Airy { components, depth, mean_level: scalar(mean_level, "mean_level")? };
        Ok(Self(Water::waves(kind, density, current, gravity, pressure, sampling)?))
    }

    /// The pressure model: `"linear"` or `"surface"`.
    #[getter]
    fn pressure(&self) -> &'static str {
        self.0.pressure_name()
    }

    /// How the step evaluates the waves: `"grid"` or `"direct"`.
    #[getter]
    fn sampling(&self) -> &'static str {
        self.0.sampling_name()
    }
}
water_methods!(AiryWaves);

/// Trochoidal (Gerstner) waves, deep water.
#[pyclass(module = "hull._hull", frozen)]
pub struct GerstnerWaves(pub Water);

#[pymethods]
impl GerstnerWaves {
    fn __reduce__(&self, py: Python<'_>) -> crate::Reduced<(State,)> {
        reduce(py, &self.0)
    }
    fn __repr__(&self) -> String {
        self.0.spec.describe()
    }
    #[new]
    #[pyo3(signature = (amplitudes, wavelengths, directions = None, phases = None, *, steepness = 1.0, mean_level = 0.0, density = 1025.0, current = None, gravity = 9.81, pressure = "linear"))]
    #[allow(clippy::too_many_arguments)]
    fn py_new(
        py: Python<'_>,
        amplitudes: &Bound<'_, PyAny>,
        wavelengths: &Bound<'_, PyAny>,
        directions: Option<&Bound<'_, PyAny>>,
        phases: Option<&Bound<'_, PyAny>>,
        steepness: f64,
        mean_level: f64,
        density: f64,
        current: Option<&Bound<'_, PyAny>>,
        gravity: f64,
        pressure: &str,
    ) -> PyResult<Self> {
        let zero = 0.0f64.into_pyobject(py)?.into_any();
        let components =
            wave_components(amplitudes, wavelengths, directions.unwrap_or(&zero), phases.unwrap_or(&zero))?;
        let kind = WaterKind::Gerstner { components, steepness, mean_level: scalar(mean_level, "mean_level")? };
        // Gerstner waves are queried directly: no grid to choose.
        Ok(Self(Water::waves(kind, density, current, gravity, pressure, "grid")?))
    }

    /// The pressure model: `"linear"` or `"surface"`.
    #[getter]
    fn pressure(&self) -> &'static str {
        self.0.pressure_name()
    }
}
water_methods!(GerstnerWaves);

/// A sea state sampled from a wave spectrum into linear components, reproducibly from a seed.
#[pyclass(module = "hull._hull", frozen)]
pub struct Sea(pub Water);

impl Sea {
    #[allow(clippy::too_many_arguments)]
    fn build(
        mut state: SeaState,
        direction: f64,
        spreading: Option<f64>,
        components: NonNegative,
        seed: NonNegative,
        density: f64,
        current: Option<&Bound<'_, PyAny>>,
        gravity: f64,
        depth: Option<f64>,
        pressure: &str,
        sampling: &str,
    ) -> PyResult<Self> {
        let components = components.to_usize("components")?;
        state.depth = depth;
        state.direction = direction;
        state.spreading = spreading;
        state.seed = seed.0;
        state.gravity = gravity;
        let kind = WaterKind::Sea { state, components };
        Ok(Self(Water::waves(kind, density, current, gravity, pressure, sampling)?))
    }
}

#[pymethods]
impl Sea {
    fn __reduce__(&self, py: Python<'_>) -> crate::Reduced<(State,)> {
        reduce(py, &self.0)
    }
    fn __repr__(&self) -> String {
        self.0.spec.describe()
    }
    /// A JONSWAP sea: significant height `hs` (m), peak period `tp` (s), peak enhancement
    /// `gamma`, mean direction (rad from +X towards +Z), cos-2s `spreading` (None:
    /// long-crested), `components` and `seed`; `depth` (m below the mean level, None: deep
    /// water) sets the dispersion `ω² = g k tanh(k d)` and the finite-depth profiles.
    #[staticmethod]
    #[pyo3(signature = (hs, tp, gamma = 3.3, direction = 0.0, spreading = None, components = None, seed = None, *, depth = None, density = 1025.0, current = None, gravity = 9.81, pressure = "linear", sampling = "grid"))]
    #[pyo3(
        text_signature = "(hs, tp, gamma=3.3, direction=0.0, spreading=None, components=32, seed=0, *, depth=None, density=1025.0, current=None, gravity=9.81, pressure=\"linear\", sampling=\"grid\")"
    )]
    #[allow(clippy::too_many_arguments)]
    fn jonswap(
        hs: f64,
        tp: f64,
        gamma: f64,
        direction: f64,
        spreading: Option<f64>,
        components: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        depth: Option<f64>,
        density: f64,
        current: Option<&Bound<'_, PyAny>>,
        gravity: f64,
        pressure: &str,
        sampling: &str,
    ) -> PyResult<Self> {
        let state = SeaState::jonswap(hs, tp, gamma);
        let (components, seed) = (non_negative_or(components, "components", 32)?, non_negative_or(seed, "seed", 0)?);
        Self::build(state, direction, spreading, components, seed, density, current, gravity, depth, pressure, sampling)
    }

    /// A Pierson–Moskowitz sea (fully developed): `hs` (m), `tp` (s); the other arguments
    /// as in `jonswap`.
    #[staticmethod]
    #[pyo3(signature = (hs, tp, direction = 0.0, spreading = None, components = None, seed = None, *, depth = None, density = 1025.0, current = None, gravity = 9.81, pressure = "linear", sampling = "grid"))]
    #[pyo3(
        text_signature = "(hs, tp, direction=0.0, spreading=None, components=32, seed=0, *, depth=None, density=1025.0, current=None, gravity=9.81, pressure=\"linear\", sampling=\"grid\")"
    )]
    #[allow(clippy::too_many_arguments)]
    fn pierson_moskowitz(
        hs: f64,
        tp: f64,
        direction: f64,
        spreading: Option<f64>,
        components: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        depth: Option<f64>,
        density: f64,
        current: Option<&Bound<'_, PyAny>>,
        gravity: f64,
        pressure: &str,
        sampling: &str,
    ) -> PyResult<Self> {
        let state = SeaState::pierson_moskowitz(hs, tp);
        let (components, seed) = (non_negative_or(components, "components", 32)?, non_negative_or(seed, "seed", 0)?);
        Self::build(state, direction, spreading, components, seed, density, current, gravity, depth, pressure, sampling)
    }

    /// The pressure model: `"linear"` or `"surface"`.
    #[getter]
    fn pressure(&self) -> &'static str {
        self.0.pressure_name()
    }

    /// How the step evaluates the sea: `"grid"` or `"direct"`.
    #[getter]
    fn sampling(&self) -> &'static str {
        self.0.sampling_name()
    }

    /// The water depth below the mean level, m (None: deep water).
    #[getter]
    fn depth(&self) -> Option<f64> {
        match &self.0.spec.kind {
            WaterKind::Sea { state, .. } => state.depth,
            _ => None,
        }
    }

    /// The sampled components as an `(n, 4)` array: amplitude (m), wavenumber (rad/m),
    /// direction (rad), phase (rad).
    #[getter]
    fn components<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let Surface::Airy(waves) = &self.0.surface.surface else { unreachable!("a sea is Airy waves") };
        let rows: Vec<f64> = waves
            .components()
            .iter()
            .flat_map(|c| [c.amplitude, c.wavenumber, c.direction.y.atan2(c.direction.x), c.phase])
            .collect();
        rows.to_pyarray(py).reshape(vec![waves.components().len(), 4])
    }
}
water_methods!(Sea);

/// A caller-filled height field: `heights[i, j]` at `(x₀ + i·spacing, z₀ + j·spacing)`.
#[pyclass(module = "hull._hull", frozen)]
pub struct HeightField(pub Water);

#[pymethods]
impl HeightField {
    fn __reduce__(&self, py: Python<'_>) -> crate::Reduced<(State,)> {
        reduce(py, &self.0)
    }
    fn __repr__(&self) -> String {
        self.0.spec.describe()
    }
    #[new]
    #[pyo3(signature = (heights, origin, spacing, *, velocities = None, edge = "error", density = 1025.0, current = None))]
    #[allow(clippy::too_many_arguments)]
    fn py_new(
        heights: &Bound<'_, PyAny>,
        origin: &Bound<'_, PyAny>,
        spacing: f64,
        velocities: Option<&Bound<'_, PyAny>>,
        edge: &str,
        density: f64,
        current: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let (data, shape) = floats(heights, "heights")?;
        if shape.len() != 2 || shape[0] < 2 || shape[1] < 2 {
            return Err(argument(format!("heights: expected shape (nx, nz) with nx, nz ≥ 2, got {shape:?}")));
        }
        let origin = grid_origin(origin)?;
        let velocities = velocities.map(|v| grid_velocities(v, (shape[0], shape[1]))).transpose()?;
        let clamp = match edge {
            "error" => false,
            "clamp" => true,
            other => return Err(argument(format!("edge: expected 'error' or 'clamp', got {other:?}"))),
        };
        let kind = WaterKind::Grid { nx: shape[0], nz: shape[1], origin, spacing, heights: data, velocities, clamp };
        Ok(Self(Water::new(kind, density, current, 9.81)?))
    }

    /// The node velocities, `(nx, nz, 3)` m/s, or None (still water under the grid).
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArrayDyn<f64>>>> {
        let WaterKind::Grid { nx, nz, velocities, .. } = &self.0.spec.kind else { unreachable!("a grid") };
        velocities.as_ref().map(|v| v.to_pyarray(py).reshape(vec![*nx, *nz, 3])).transpose()
    }

    /// The node heights, `(nx, nz)` m.
    #[getter]
    fn heights<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let WaterKind::Grid { nx, nz, heights, .. } = &self.0.spec.kind else { unreachable!("a grid") };
        heights.to_pyarray(py).reshape(vec![*nx, *nz])
    }

    /// The grid's origin `(x0, z0)`, m.
    #[getter]
    fn origin(&self) -> (f64, f64) {
        let WaterKind::Grid { origin, .. } = &self.0.spec.kind else { unreachable!("a grid") };
        (origin[0], origin[1])
    }
}

/// A grid origin, `(x0, z0)`.
pub fn grid_origin(origin: &Bound<'_, PyAny>) -> PyResult<[f64; 2]> {
    let (o, oshape) = floats(origin, "origin")?;
    if oshape != [2] {
        return Err(argument(format!("origin: expected shape (2,) as (x0, z0), got {oshape:?}")));
    }
    Ok([o[0], o[1]])
}

/// Node velocities of an `(nx, nz)` grid: an `(nx, nz, 3)` array, m/s.
pub fn grid_velocities(velocities: &Bound<'_, PyAny>, (nx, nz): (usize, usize)) -> PyResult<Vec<f64>> {
    let (v, shape) = floats(velocities, "velocities")?;
    if shape != [nx, nz, 3] {
        return Err(argument(format!(
            "velocities: expected shape ({nx}, {nz}, 3), one world-frame velocity (m/s) per node, got {shape:?}"
        )));
    }
    Ok(v)
}
water_methods!(HeightField);

/// The water behind any of the Python water classes.
pub fn water_of<'a>(obj: &'a Bound<'_, PyAny>) -> PyResult<&'a Water> {
    macro_rules! try_class {
        ($($ty:ident),*) => {
            $(if let Ok(w) = obj.cast::<$ty>() {
                return Ok(&w.get().0);
            })*
        };
    }
    try_class!(FlatWater, AiryWaves, GerstnerWaves, Sea, HeightField);
    Err(argument("water: expected FlatWater, AiryWaves, GerstnerWaves, Sea or HeightField"))
}

/// A water's description as Python values, for pickling: `(kind, fields, density, current,
/// gravity, pressure, sampling)`, every float as stored (the rebuilt water is the same bits).
type State = (String, Vec<f64>, Option<Vec<f64>>, f64, [f64; 3], f64, bool, Option<u16>);

impl WaterSpec {
    /// The description as plain values: the kind's name, its numbers (in a fixed order per
    /// kind), a second list (a grid's velocities), and the shared fields.
    fn state(&self) -> State {
        let nan = f64::NAN;
        let opt = |v: Option<f64>| v.unwrap_or(nan);
        let flat4 = |c: &[[f64; 4]]| c.iter().flatten().copied().collect::<Vec<f64>>();
        let (kind, mut numbers, extra) = match &self.kind {
            WaterKind::Flat { level } => ("flat", vec![*level], None),
            WaterKind::Airy { components, depth, mean_level } => {
                ("airy", [vec![opt(*depth), *mean_level], flat4(components)].concat(), None)
            }
            WaterKind::Gerstner { components, steepness, mean_level } => {
                ("gerstner", [vec![*steepness, *mean_level], flat4(components)].concat(), None)
            }
            WaterKind::Sea { state, components } => {
                let (spectrum, hs, tp, gamma) = match state.spectrum {
                    Spectrum::PiersonMoskowitz { hs, tp } => (0.0, hs, tp, nan),
                    Spectrum::Jonswap { hs, tp, gamma } => (1.0, hs, tp, gamma),
                };
                let numbers = vec![
                    spectrum,
                    hs,
                    tp,
                    gamma,
                    state.direction,
                    opt(state.spreading),
                    state.mean_level,
                    state.gravity,
                    opt(state.depth),
                    *components as f64,
                ];
                // The seed as two exact halves: a u64 does not fit an f64.
                let seed = [(state.seed >> 32) as f64, (state.seed & 0xffff_ffff) as f64];
                ("sea", [numbers, seed.to_vec()].concat(), None)
            }
            WaterKind::Grid { nx, nz, origin, spacing, heights, velocities, clamp } => (
                "grid",
                [
                    vec![*nx as f64, *nz as f64, origin[0], origin[1], *spacing, f64::from(u8::from(*clamp))],
                    heights.clone(),
                ]
                .concat(),
                velocities.clone(),
            ),
        };
        numbers.shrink_to_fit();
        let sampling = match self.sampling {
            WaveSampling::Direct => None,
            WaveSampling::Grid { cells_per_wavelength } => Some(cells_per_wavelength),
        };
        let current = [self.current.x, self.current.y, self.current.z];
        let linear = self.pressure == WavePressure::Linear;
        (kind.to_string(), numbers, extra, self.density, current, self.gravity, linear, sampling)
    }

    /// The description of `state` (see [`WaterSpec::state`]).
    fn from_state(state: State) -> PyResult<Self> {
        let (kind, n, extra, density, current, gravity, linear, sampling) = state;
        let bad = || argument(format!("water state: not a pickled {kind} water"));
        let opt = |v: f64| (!v.is_nan()).then_some(v);
        let fours = |c: &[f64]| -> PyResult<Vec<[f64; 4]>> {
            if !c.len().is_multiple_of(4) {
                return Err(bad());
            }
            Ok(c.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect())
        };
        let kind = match (kind.as_str(), n.as_slice()) {
            ("flat", [level]) => WaterKind::Flat { level: *level },
            ("airy", [depth, mean_level, c @ ..]) => {
                WaterKind::Airy { components: fours(c)?, depth: opt(*depth), mean_level: *mean_level }
            }
            ("gerstner", [steepness, mean_level, c @ ..]) => {
                WaterKind::Gerstner { components: fours(c)?, steepness: *steepness, mean_level: *mean_level }
            }
            ("sea", [spectrum, hs, tp, gamma, direction, spreading, mean_level, g, depth, components, high, low]) => {
                let mut state = if *spectrum == 0.0 {
                    SeaState::pierson_moskowitz(*hs, *tp)
                } else {
                    SeaState::jonswap(*hs, *tp, *gamma)
                };
                state.direction = *direction;
                state.spreading = opt(*spreading);
                state.seed = ((*high as u64) << 32) | (*low as u64);
                state.mean_level = *mean_level;
                state.gravity = *g;
                state.depth = opt(*depth);
                WaterKind::Sea { state, components: *components as usize }
            }
            ("grid", [nx, nz, x0, z0, spacing, clamp, heights @ ..]) => WaterKind::Grid {
                nx: *nx as usize,
                nz: *nz as usize,
                origin: [*x0, *z0],
                spacing: *spacing,
                heights: heights.to_vec(),
                velocities: extra,
                clamp: *clamp != 0.0,
            },
            _ => return Err(bad()),
        };
        let sampling = match sampling {
            None => WaveSampling::Direct,
            Some(cells_per_wavelength) => WaveSampling::Grid { cells_per_wavelength },
        };
        let pressure = if linear { WavePressure::Linear } else { WavePressure::SurfaceFollowing };
        Ok(Self { kind, density, current: Vector3::from(current), gravity, pressure, sampling })
    }

    /// A Python-style description: the constructor's arguments that matter.
    fn describe(&self) -> String {
        let mut extra = String::new();
        if self.current != Vector3::zeros() {
            extra += &format!(", current=({:?}, {:?}, {:?})", self.current.x, self.current.y, self.current.z);
        }
        if self.density != 1025.0 {
            extra += &format!(", density={:?}", self.density);
        }
        if self.gravity != 9.81 {
            extra += &format!(", gravity={:?}", self.gravity);
        }
        let waves = |extra: &mut String| {
            if self.pressure == WavePressure::SurfaceFollowing {
                *extra += ", pressure='surface'";
            }
            if self.sampling == WaveSampling::Direct {
                *extra += ", sampling='direct'";
            }
        };
        let depth = |d: Option<f64>| d.map_or("None".to_string(), |d| format!("{d:?}"));
        match &self.kind {
            WaterKind::Flat { level } => format!("FlatWater(level={level:?}{extra})"),
            WaterKind::Airy { components, depth: d, mean_level } => {
                waves(&mut extra);
                format!(
                    "AiryWaves({} components, mean_level={mean_level:?}, depth={}{extra})",
                    components.len(),
                    depth(*d)
                )
            }
            WaterKind::Gerstner { components, steepness, mean_level } => {
                format!(
                    "GerstnerWaves({} components, steepness={steepness:?}, mean_level={mean_level:?}{extra})",
                    components.len()
                )
            }
            WaterKind::Sea { state, components } => {
                waves(&mut extra);
                let spectrum = match state.spectrum {
                    Spectrum::PiersonMoskowitz { hs, tp } => format!("pierson_moskowitz(hs={hs:?}, tp={tp:?}"),
                    Spectrum::Jonswap { hs, tp, gamma } => format!("jonswap(hs={hs:?}, tp={tp:?}, gamma={gamma:?}"),
                };
                let spreading = state.spreading.map_or("None".to_string(), |s| format!("{s:?}"));
                format!(
                    "Sea.{spectrum}, direction={:?}, spreading={spreading}, components={components}, seed={}, depth={}{extra})",
                    state.direction,
                    state.seed,
                    depth(state.depth)
                )
            }
            WaterKind::Grid { nx, nz, origin, spacing, velocities, clamp, .. } => format!(
                "HeightField({nx} × {nz} nodes, origin=({:?}, {:?}), spacing={spacing:?}, velocities={}, edge='{}'{extra})",
                origin[0],
                origin[1],
                if velocities.is_some() { "yes" } else { "None" },
                if *clamp { "clamp" } else { "error" }
            ),
        }
    }
}

/// Rebuilds a pickled water (`__reduce__` of every water class).
#[pyfunction]
pub fn _rebuild_water(py: Python<'_>, state: State) -> PyResult<Py<PyAny>> {
    let water = Water::from_spec(WaterSpec::from_state(state)?)?;
    let object = match water.spec.kind {
        WaterKind::Flat { .. } => Py::new(py, FlatWater(water))?.into_any(),
        WaterKind::Airy { .. } => Py::new(py, AiryWaves(water))?.into_any(),
        WaterKind::Gerstner { .. } => Py::new(py, GerstnerWaves(water))?.into_any(),
        WaterKind::Sea { .. } => Py::new(py, Sea(water))?.into_any(),
        WaterKind::Grid { .. } => Py::new(py, HeightField(water))?.into_any(),
    };
    Ok(object)
}

/// `__reduce__` of every water class: rebuilt from its description, the same bits.
fn reduce(py: Python<'_>, water: &Water) -> crate::Reduced<(State,)> {
    Ok((crate::rebuilder(py, "_rebuild_water")?, (water.spec.state(),)))
}
