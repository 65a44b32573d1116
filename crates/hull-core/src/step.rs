//! One step of the solver for one body: the pose, the water and the motion in; the water's
//! force and torque, per kind, out, with the pieces written to a sink if the caller wants
//! them.
//!
//! [`compute`] is the whole step, in one pass over the hull's triangle blocks
//! (see [`crate::blocks`]), in the body frame:
//!
//! 1. the corner heights `h = y − η`: in still water linear in the body-frame position,
//!    `h = h₀ + k · v` with `k = Rᵀ ŷ` (no vertex is transformed); in other water one query
//!    per vertex, eight at a time ([`WaterSurface::elevation_lanes`]);
//! 2. per block: a block under water as a whole adds its stored pressure integrals, a dry
//!    one is skipped, and the rest sum their triangles submerged whole in lanes and cut the
//!    few the surface crosses ([`clip::cut_triangle`](crate::clip::cut_triangle));
//! 3. the hydrodynamic terms switched on in [`StepInput::params`] on the same lanes, with
//!    the body's motion, the water's velocity and the wind turned into the body frame;
//! 4. every sum turned back to the world once (`R F`, `R τ`).
//!
//! A [`PieceSink`] that takes pieces gets each submerged triangle and waterline segment,
//! in the world orientation relative to the centre of mass, from the same pass.
//!
//! ## Frames and precision
//!
//! Everything is relative to the centre of mass `G`; only the water query sees world
//! coordinates (`G_ws + R (v − G)`), so a ship 10 km from the origin keeps its torque to the
//! precision of its own size, even in `f32`.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

use crate::Real;
use crate::blocks::TriangleBlock;
use crate::clip::check_len;
#[cfg(feature = "alloc")]
use crate::clip::{SubmergedTriangle, WaterlineSegment};
use crate::error::{BufferKind, StepError, WaterError};
use crate::forces::{ForceBreakdown, ForceKind, Wrench};
use crate::hull::Hull;
use crate::hydrodynamics::{BodyMotion, HydrodynamicParams, HydrodynamicPass, WaterVelocity, damping_wrench};
use crate::hydrostatics::Fluid;
use crate::lanes::LANES;
use crate::pass::{self, HeightFloor, HeightSource};
#[cfg(feature = "alloc")]
use crate::pieces::{PieceBlock, PieceBuffers, PieceCounts, Submerged};
use crate::pieces::{PieceFrame, PieceSink};
use crate::water::{QUERY_LANES, SampleRegion, WaterSurface, heights_above_surface};

// The vertices' lanes are the water query's.
const _: () = assert!(LANES == QUERY_LANES);

/// Where a body is: its pose and its centre of mass.
#[derive(Clone, Copy, Debug)]
pub struct BodyPose<T: nalgebra::Scalar> {
    /// Body frame → world: `x_ws = R x_local + t` (rotation as a unit quaternion, m).
    pub position: Isometry3<T>,
    /// Centre of mass `G`, body frame, m. Torques are taken about it.
    pub center_of_mass: Point3<T>,
}

impl<T: Real> BodyPose<T> {
    /// A body at `position` with its centre of mass at `center_of_mass` (body frame, m).
    pub fn new(position: Isometry3<T>, center_of_mass: Point3<T>) -> Self {
        Self { position, center_of_mass }
    }

    /// The centre of mass in the world, m.
    pub fn center_of_mass_ws(&self) -> Point3<T> {
        self.position * self.center_of_mass
    }

    fn is_valid(&self) -> bool {
        let q = self.position.rotation.quaternion();
        let finite = q.coords.iter().all(|c| c.is_finite())
            && self.position.translation.vector.iter().all(|c| c.is_finite())
            && self.center_of_mass.coords.iter().all(|c| c.is_finite());
        // A unit quaternion to a tolerance far above either scalar's rounding.
        finite && (q.norm_squared() - T::one()).abs() <= T::lit(1e-4)
    }
}

/// Everything one step reads besides the hull and the buffers.
///
/// [`StepInput::new`] gives a hydrostatic step (every hydrodynamic term off) at time 0 in
/// sea water; the chained setters change one field each:
///
/// ```
/// # use hull_core::{BodyMotion, BodyPose, HydrodynamicParams, StepInput, water::FlatWater};
/// # use hull_core::nalgebra::{Isometry3, Point3};
/// let water = FlatWater::new(0.0f64);
/// let pose = BodyPose::new(Isometry3::identity(), Point3::origin());
/// let input = StepInput::new(pose, &water)
///     .time(1.5)
///     .dt(1.0 / 60.0)
///     .motion(BodyMotion::at_rest(800.0))
///     .params(HydrodynamicParams::default());
/// assert_eq!(input.time, 1.5);
/// ```
pub struct StepInput<'w, T: nalgebra::Scalar, W: ?Sized> {
    /// The body's pose and centre of mass.
    pub pose: BodyPose<T>,
    /// The body's velocity (world frame) and mass, which the hydrodynamic terms read.
    pub motion: BodyMotion<T>,
    /// The water surface.
    pub water: &'w W,
    /// Time, s: the water is queried at it.
    pub time: T,
    /// The step, s, that the slamming history advances by (finite and positive).
    pub dt: T,
    /// The water's density and gravity.
    pub fluid: Fluid<T>,
    /// Which hydrodynamic terms act, and their coefficients.
    pub params: HydrodynamicParams<T>,
}

// By hand: derived, they would ask the water surface to be `Copy` and `Debug` too.
impl<T: Real, W: ?Sized> Clone for StepInput<'_, T, W> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T: Real, W: ?Sized> Copy for StepInput<'_, T, W> {}

impl<T: Real, W: ?Sized> core::fmt::Debug for StepInput<'_, T, W> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("StepInput")
            .field("pose", &self.pose)
            .field("motion", &self.motion)
            .field("time", &self.time)
            .field("dt", &self.dt)
            .field("fluid", &self.fluid)
            .field("params", &self.params)
            .finish_non_exhaustive()
    }
}

impl<'w, T: Real, W: ?Sized> StepInput<'w, T, W> {
    /// A hydrostatic step of a body at `pose` in `water`: time 0, `dt = 1/60 s`, at rest with
    /// no mass, sea water, every hydrodynamic term off.
    pub fn new(pose: BodyPose<T>, water: &'w W) -> Self {
        Self {
            pose,
            motion: BodyMotion::at_rest(T::zero()),
            water,
            time: T::zero(),
            dt: T::lit(1.0 / 60.0),
            fluid: Fluid::sea_water(),
            params: HydrodynamicParams::none(),
        }
    }

    /// With the time `time`, s.
    #[must_use]
    pub fn time(self, time: T) -> Self {
        Self { time, ..self }
    }

    /// With the step `dt`, s.
    #[must_use]
    pub fn dt(self, dt: T) -> Self {
        Self { dt, ..self }
    }

    /// With the body's motion.
    #[must_use]
    pub fn motion(self, motion: BodyMotion<T>) -> Self {
        Self { motion, ..self }
    }

    /// With the fluid.
    #[must_use]
    pub fn fluid(self, fluid: Fluid<T>) -> Self {
        Self { fluid, ..self }
    }

    /// With the hydrodynamic terms of `params`.
    #[must_use]
    pub fn params(self, params: HydrodynamicParams<T>) -> Self {
        Self { params, ..self }
    }
}

/// The per-step buffers, borrowed from the caller. Size them once from the hull (one
/// entry per vertex, one per triangle for the slamming history); each may be empty where
/// the step does not need it, and a buffer the step needs but is too short is an error
/// naming it ([`StepError::BufferTooSmall`]).
#[derive(Debug)]
pub struct StepBuffers<'a, T: nalgebra::Scalar> {
    /// Vertex heights above the water `h = y − η`, m. Written in water that is not still
    /// (one per vertex); still water does not touch it (the heights there are linear in
    /// the body-frame position and never stored).
    pub heights: &'a mut [T],
    /// World positions of the vertices, m: one per vertex when a hydrodynamic term reads
    /// the water's velocity and that velocity is not uniform, written at the vertices whose
    /// velocity the step asks the water for apart from their pressure heads (only the last
    /// few for waves on a grid and deep-water waves with the linear pressure, which answer
    /// both in one query; all of them otherwise).
    pub points_ws: &'a mut [Point3<T>],
    /// The water's velocity at the vertices of the triangles that touch the water, m/s
    /// ([`WaterSurface::velocity_at`]). At the others NaN, or the velocity there too where
    /// the water answers heads and velocities in one query
    /// ([`WaterSurface::pressure_head_and_velocity_lanes`]). One per vertex under the same
    /// condition as `points_ws`.
    pub water_velocities: &'a mut [Vector3<T>],
    /// Slamming history: each hull triangle's swept-volume rate at the previous step (m³/s),
    /// NaN where there is none yet. One per triangle when slamming is on. Fill it with NaN to
    /// start (or restart, after a teleport) a body's history.
    pub previous_flux: &'a mut [T],
    /// Room for waves sampled on a grid around the body ([`WaterSurface::sample_grid`],
    /// [`WaveSampling`](crate::water::WaveSampling)); empty, or too small for the grid a
    /// step would use, means the waves are summed at every vertex instead (the same forces
    /// to the grid's accuracy, slower). [`wave_grid_len`] entries for a hull is what
    /// [`Scratch`] gives.
    pub wave_grid: &'a mut [T],
}

/// The room [`StepBuffers::wave_grid`] gets in a [`Scratch`] for a hull of `vertices`
/// vertices: `16 V + 8192` values (a grid node holds its elevation and eight values per
/// depth level). That holds the grids of the benches' hulls in their seas with room to
/// spare (the Wigley hull's, 9 478 triangles, uses about a third); a grid that would need
/// more is one much larger than the hull, where sampling pays little, and the step sums at
/// the vertices instead.
pub const fn wave_grid_len(vertices: usize) -> usize {
    vertices.saturating_mul(16).saturating_add(8192)
}

/// The result of one step for one body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterForces<T: nalgebra::Scalar> {
    /// Total water force, world frame, N. Apply it at the centre of mass.
    pub force: Vector3<T>,
    /// Total torque about the centre of mass, world frame, N·m.
    pub torque: Vector3<T>,
    /// The force and torque of each kind, indexed by [`ForceKind`]; they sum to the total.
    pub breakdown: ForceBreakdown<T>,
    /// The centre of mass the torque is about, world frame, m.
    pub center_of_mass: Point3<T>,
    /// Submerged (wetted) area `Σ Aᵢ` over the submerged pieces, m².
    pub wetted_area: T,
    /// Total hull area, m² (for the submerged-area ratio).
    pub hull_area: T,
    /// Waterline length `Σ |segment|`, m.
    pub waterline_length: T,
}

impl<T: Real> WaterForces<T> {
    /// Submerged area over hull area, `r ∈ [0, 1]`.
    pub fn submerged_area_ratio(&self) -> T {
        if self.hull_area > T::zero() { (self.wetted_area / self.hull_area).min(T::one()) } else { T::zero() }
    }
}

/// The whole step: the water's force and torque on the body, per kind, with the wetted
/// area and the waterline length; the submerged triangles and waterline segments go to
/// `pieces` (`&mut ()` for none: the fast path).
///
/// With every hydrodynamic term off (`input.params`, [`HydrodynamicParams::none`], as
/// [`StepInput::new`] sets it) this is the hydrostatic step. Otherwise `input.motion` is the
/// body's velocity (world frame) and mass, and `input.dt` the step the slamming history
/// (`buffers.previous_flux`) advances by. Allocates nothing. The hull needs its triangle
/// blocks ([`Hull::with_lanes`]; an [`OwnedHull`](crate::OwnedHull) has them).
///
/// Buffers: see [`StepBuffers`]: in still water with no per-vertex water velocity none is
/// touched and each may be empty. In other water `buffers.heights` takes one height per
/// vertex; blocks of triangles that lie wholly above [`WaterSurface::elevation_bounds`]'
/// highest elevation, or whose corners are all above the water, are skipped.
///
/// Errors, before anything is written: [`StepError::NoTriangleBlocks`], an invalid fluid,
/// coefficient, motion or `dt`, a non-finite pose or time, a buffer too small
/// ([`StepError::BufferTooSmall`], also from the sink's [`PieceSink::begin`]). After: a water
/// error or a non-finite elevation naming the vertex, and [`StepError::NonFiniteResult`] if
/// the sums overflow; the buffers' and the sink's contents are then unspecified.
pub fn compute<T: Real, W: WaterSurface<T> + ?Sized, S: PieceSink<T>>(
    hull: &Hull<'_, T>,
    input: &StepInput<'_, T, W>,
    buffers: &mut StepBuffers<'_, T>,
    pieces: &mut S,
) -> Result<WaterForces<T>, StepError> {
    let StepInput { ref pose, water, time, ref params, .. } = *input;
    check_inputs(hull, input, buffers.previous_flux.len())?;
    let frame = BodyFrame::new(hull, pose)?;
    pieces.begin(hull, &frame.pass)?;
    let n = hull.vertices().len();
    let StepBuffers { points_ws, heights, water_velocities, previous_flux, wave_grid } = buffers;
    // The water's velocity per vertex needs the vertices' world points and heights.
    let uniform_velocity = water.uniform_velocity();
    let velocity_per_vertex = params.needs_pass() && params.needs_water_velocity() && uniform_velocity.is_none();
    // Waves that sample on a grid are read from it for every vertex query; the body's own
    // relative velocity below still asks the water itself.
    let sampled = match water.uniform_elevation().is_none() && !wave_grid.is_empty() && time.is_finite() {
        true => water.sample_grid(&frame.region(hull, n, velocity_per_vertex), time, wave_grid)?,
        false => None,
    };
    let buffers = VertexBuffers { points_ws, heights, water_velocities, previous_flux };
    match &sampled {
        Some(grid) => sum(hull, input, &frame, grid, buffers, velocity_per_vertex, uniform_velocity, pieces),
        None => sum(hull, input, &frame, water, buffers, velocity_per_vertex, uniform_velocity, pieces),
    }
}

/// The step's per-vertex buffers, out of [`StepBuffers`].
struct VertexBuffers<'b, T: nalgebra::Scalar> {
    points_ws: &'b mut [Point3<T>],
    heights: &'b mut [T],
    water_velocities: &'b mut [Vector3<T>],
    previous_flux: &'b mut [T],
}

/// The step after its checks: the heights and the sums, with `query` answering every
/// per-vertex question about the water (the water itself or its grid).
#[allow(clippy::too_many_arguments)]
fn sum<T: Real, W: WaterSurface<T> + ?Sized, Q: WaterSurface<T> + ?Sized, S: PieceSink<T>>(
    hull: &Hull<'_, T>,
    input: &StepInput<'_, T, W>,
    frame: &BodyFrame<'_, T>,
    query: &Q,
    buffers: VertexBuffers<'_, T>,
    velocity_per_vertex: bool,
    uniform_velocity: Option<Vector3<T>>,
    pieces: &mut S,
) -> Result<WaterForces<T>, StepError> {
    let StepInput { ref pose, ref motion, water, time, dt, ref fluid, ref params } = *input;
    let VertexBuffers { points_ws, heights, water_velocities, previous_flux } = buffers;
    let n = hull.vertices().len();
    let above = match velocity_per_vertex {
        true => {
            check_len(BufferKind::WaterVelocities, water_velocities.len(), hull.vertices().len())?;
            Some(&mut water_velocities[..])
        }
        false => None,
    };
    // Compiled apart with and without the water's velocity: the loop without it stays lean.
    let (heights, pending) = match above {
        Some(_) => frame.heights::<true, _>(hull, pose, query, time, above, points_ws, heights)?,
        None => frame.heights::<false, _>(hull, pose, query, time, above, points_ws, heights)?,
    };
    let relative_velocity = motion.linear_velocity - water.velocity(&frame.com_ws, time);
    let triangle_count = hull.triangles().len();
    let mut breakdown = ForceBreakdown::zero();
    let sums = if params.needs_pass() {
        let to_body = frame.pass.rotation.transpose();
        let water_velocity = match (uniform_velocity, &heights) {
            (Some(u), _) => WaterVelocity::Uniform(to_body * u),
            (None, HeightSource::PerVertex { heights: per_vertex, .. }) if velocity_per_vertex => {
                let velocities = &mut water_velocities[..n];
                let query_frame =
                    QueryFrame { points_ws: &points_ws[..n], water: query, time, rotation: &frame.pass.rotation };
                water_velocities_of_wet_triangles(hull.triangles(), per_vertex, &query_frame, pending, velocities)?;
                WaterVelocity::PerVertex(velocities)
            }
            _ => WaterVelocity::Uniform(Vector3::zeros()),
        };
        let mut body_params = *params;
        if let Some(air) = &mut body_params.air {
            air.wind = to_body * air.wind;
        }
        let body_motion = BodyMotion {
            linear_velocity: to_body * motion.linear_velocity,
            angular_velocity: to_body * motion.angular_velocity,
            mass: motion.mass,
        };
        let mut terms = HydrodynamicPass::new(
            dt,
            body_motion,
            &body_params,
            hull.properties().area,
            previous_flux,
            water_velocity,
            to_body * relative_velocity,
        );
        let sums = pass::sum_blocks(frame.blocks, triangle_count, &frame.pass, heights, &mut terms, pieces);
        for (kind, wrench) in terms.finish(fluid.density, relative_velocity.norm()) {
            breakdown[kind] = frame.to_world(wrench);
        }
        sums
    } else {
        pass::sum_blocks(frame.blocks, triangle_count, &frame.pass, heights, &mut (), pieces)
    };
    let (force, torque) = sums.pressure.wrench(fluid.specific_weight());
    breakdown[ForceKind::Hydrostatic] = frame.to_world(Wrench { force, torque });
    breakdown[ForceKind::Damping] = hull_damping(hull, params, sums.doubled_area, relative_velocity, motion);
    finish(hull, frame.com_ws, sums.doubled_area, sums.waterline_length, breakdown)
}

/// The checks made before anything is written: the fluid, the coefficients, the motion,
/// `dt`, and the slamming history's length.
fn check_inputs<T: Real, W: ?Sized>(
    hull: &Hull<'_, T>,
    input: &StepInput<'_, T, W>,
    previous_flux_len: usize,
) -> Result<(), StepError> {
    input.fluid.validate()?;
    input.params.validate()?;
    if !input.motion.is_valid() {
        return Err(StepError::NonFiniteMotion);
    }
    if !(input.dt.is_finite() && input.dt > T::zero()) {
        return Err(StepError::InvalidTimeStep);
    }
    if input.params.slamming.is_some() {
        check_len(BufferKind::PreviousFlux, previous_flux_len, hull.triangles().len())?;
    }
    Ok(())
}

fn finish<T: Real>(
    hull: &Hull<'_, T>,
    com_ws: Point3<T>,
    doubled_area: T,
    waterline_length: T,
    breakdown: ForceBreakdown<T>,
) -> Result<WaterForces<T>, StepError> {
    let wetted_area = doubled_area * T::lit(0.5);
    let total = breakdown.total();
    let finite = breakdown.is_finite() && total.is_finite() && wetted_area.is_finite() && waterline_length.is_finite();
    if !finite {
        return Err(StepError::NonFiniteResult);
    }
    Ok(WaterForces {
        force: total.force,
        torque: total.torque,
        breakdown,
        center_of_mass: com_ws,
        wetted_area,
        hull_area: hull.properties().area,
        waterline_length,
    })
}

/// `R (v − G)` of eight vertices, by coordinate (`[x, y, z]`, each by lane): the rotation as
/// vector code across the vertices. [`rotate_one`] is the same arithmetic for one vertex.
#[inline(always)]
fn rotate_lanes<T: Real>(
    vertices: &[Point3<T>; LANES],
    center_of_mass: &Point3<T>,
    rotation: &Matrix3<T>,
) -> [[T; LANES]; 3] {
    // Plain loops: `array::from_fn` here is left as calls, not inlined.
    let [dx, dy, dz] = offsets_lanes(vertices, center_of_mass);
    let mut rotated = [[T::zero(); LANES]; 3];
    for (row, out) in rotated.iter_mut().enumerate() {
        let (a, b, c) = (rotation[(row, 0)], rotation[(row, 1)], rotation[(row, 2)]);
        for l in 0..LANES {
            out[l] = a * dx[l] + b * dy[l] + c * dz[l];
        }
    }
    rotated
}

/// `v − G` of eight vertices, by coordinate.
#[inline(always)]
fn offsets_lanes<T: Real>(vertices: &[Point3<T>; LANES], center_of_mass: &Point3<T>) -> [[T; LANES]; 3] {
    let mut d = [[T::zero(); LANES]; 3];
    for (l, v) in vertices.iter().enumerate() {
        d[0][l] = v.x - center_of_mass.x;
        d[1][l] = v.y - center_of_mass.y;
        d[2][l] = v.z - center_of_mass.z;
    }
    d
}

/// `R (v − G)` of one vertex, in the order of [`rotate_lanes`] (the same value to the bit).
#[inline(always)]
fn rotate_one<T: Real>(vertex: &Point3<T>, center_of_mass: &Point3<T>, rotation: &Matrix3<T>) -> Vector3<T> {
    let d = vertex - center_of_mass;
    let row = |r: usize| rotation[(r, 0)] * d.x + rotation[(r, 1)] * d.y + rotation[(r, 2)] * d.z;
    Vector3::new(row(0), row(1), row(2))
}

/// The error for an elevation above the surface's own highest bound: the first vertex where
/// it happens, found again by querying the vertices one by one (off the hot path).
#[cold]
fn elevation_above_bounds<T: Real, W: WaterSurface<T> + ?Sized>(
    hull: &Hull<'_, T>,
    pose: &BodyPose<T>,
    rotation: &Matrix3<T>,
    com_ws: Point3<T>,
    water: &W,
    time: T,
    highest: T,
) -> StepError {
    for (vertex, v) in hull.vertices().iter().enumerate() {
        let p = com_ws + rotate_one(v, &pose.center_of_mass, rotation);
        if let Ok(elevation) = water.elevation(p.x, p.z, time)
            && elevation > highest
        {
            let (elevation, highest) = (elevation.to_f64(), highest.to_f64());
            return StepError::Water(WaterError::AboveElevationBounds { vertex, elevation, highest });
        }
    }
    // The batched query answered above the bound where the point query does not.
    let highest = highest.to_f64();
    StepError::Water(WaterError::AboveElevationBounds { vertex: 0, elevation: f64::NAN, highest })
}

/// `max |k · (v − p)|` bounded over the hull's bounding box (`Σ |kᵢ| max |vᵢ − pᵢ|`): how far
/// the still-water heights reach from their value at `p`.
fn height_reach<T: Real>(hull: &Hull<'_, T>, p: &Point3<T>, k: &Vector3<T>) -> T {
    let properties = hull.properties();
    let (lo, hi) = (properties.bounds_min - p, properties.bounds_max - p);
    lo.abs().sup(&hi.abs()).dot(&k.abs())
}

/// The error for the first non-finite water elevation, when `finite` says there is one:
/// the heights computed from it are not finite either.
fn first_non_finite_elevation<T: Real>(finite: bool, heights: &[T]) -> Result<(), StepError> {
    if finite {
        return Ok(());
    }
    let vertex = heights.iter().position(|h| !h.is_finite()).unwrap_or(0);
    Err(StepError::NonFiniteWaterHeight { vertex })
}

/// Rigid-body damping with the submerged-area ratio `(Σ|c| / 2) / A_hull` (at most 1; zero
/// for a hull of no area), zero when `params.damping` is off.
fn hull_damping<T: Real>(
    hull: &Hull<'_, T>,
    params: &HydrodynamicParams<T>,
    doubled_area: T,
    relative_velocity: Vector3<T>,
    motion: &BodyMotion<T>,
) -> Wrench<T> {
    let Some(damping) = &params.damping else { return Wrench::zero() };
    let hull_area = hull.properties().area;
    let ratio = if hull_area > T::zero() { (doubled_area * T::lit(0.5) / hull_area).min(T::one()) } else { T::zero() };
    damping_wrench(damping, ratio, relative_velocity, motion.angular_velocity)
}

/// Where the velocity pass asks the water: the vertices' world points, the water (or its
/// grid), the time, and the body's rotation `R` (velocities go to the body frame by `Rᵀ`).
struct QueryFrame<'q, T: Real, W: ?Sized> {
    points_ws: &'q [Point3<T>],
    water: &'q W,
    time: T,
    rotation: &'q Matrix3<T>,
}

/// The water's velocity (body frame) at the `pending` vertices of the height pass
/// (`velocities[v] = (h, NaN, NaN)`, `h` the height above the surface) that a wet
/// triangle needs, and NaN at the others: dry triangles are about half of a floating hull,
/// and waves summed at each vertex make the velocity most of the hydrodynamic cost.
fn water_velocities_of_wet_triangles<T: Real, W: WaterSurface<T> + ?Sized>(
    triangles: &[[u32; 3]],
    heads: &[T],
    query: &QueryFrame<'_, T, W>,
    pending: usize,
    velocities: &mut [Vector3<T>],
) -> Result<(), StepError> {
    if pending == 0 {
        return Ok(());
    }
    // A pending vertex is needed when its `z` is 0. Fewer than eight pending are the last
    // few vertices (the height pass gave the rest), asked without the scan. A head and its
    // height have the same sign.
    let n = velocities.len();
    if pending < QUERY_LANES {
        velocities[n - pending..].iter_mut().for_each(|u| u.z = T::zero());
    } else {
        for tri in triangles {
            let [i, j, k] = tri.map(|v| v as usize);
            if heads[i] < T::zero() || heads[j] < T::zero() || heads[k] < T::zero() {
                for v in [i, j, k] {
                    let u = &mut velocities[v];
                    if !u.y.is_finite() {
                        u.z = T::zero();
                    }
                }
            }
        }
    }
    // The needed vertices eight at a time (the last group padded with its first vertex).
    let nan = T::lit(f64::NAN);
    let mut group = [0usize; QUERY_LANES];
    let mut count = 0;
    for vertex in 0..velocities.len() {
        let u = &mut velocities[vertex];
        if u.y.is_finite() {
            continue;
        }
        if u.z != T::zero() {
            *u = Vector3::repeat(nan);
            continue;
        }
        group[count] = vertex;
        count += 1;
        if count == QUERY_LANES {
            velocities_of_group(&group, count, query, velocities)?;
            count = 0;
        }
    }
    if count > 0 {
        let first = group[0];
        group[count..].fill(first);
        velocities_of_group(&group, count, query, velocities)?;
    }
    Ok(())
}

/// The water's velocity (body frame) at the vertices `group[..count]` (heights above the
/// surface in `velocities[v].x`), by [`WaterSurface::velocity_lanes`].
#[inline]
fn velocities_of_group<T: Real, W: WaterSurface<T> + ?Sized>(
    group: &[usize; QUERY_LANES],
    count: usize,
    query: &QueryFrame<'_, T, W>,
    velocities: &mut [Vector3<T>],
) -> Result<(), StepError> {
    let points = query.points_ws;
    let x = group.map(|v| points[v].x);
    let y = group.map(|v| points[v].y);
    let z = group.map(|v| points[v].z);
    let heights = group.map(|v| velocities[v].x);
    let (mut out, mut body) = ([Vector3::zeros(); QUERY_LANES], [Vector3::zeros(); QUERY_LANES]);
    query.water.velocity_lanes(&x, &y, &z, &heights, query.time, &mut out);
    if let Some(l) = to_body_lanes(query.rotation, &out, &mut body[..count]) {
        return Err(StepError::NonFiniteWaterVelocity { vertex: group[l] });
    }
    for (&vertex, u) in group[..count].iter().zip(&body) {
        velocities[vertex] = *u;
    }
    Ok(())
}

/// `out[l] = Rᵀ u[l]` for the lanes `out` has: world velocities to the body frame, in
/// lanes. `Some(l)`, and nothing written, when velocity `l` is not finite.
#[inline(always)]
fn to_body_lanes<T: Real>(r: &Matrix3<T>, u: &[Vector3<T>; LANES], out: &mut [Vector3<T>]) -> Option<usize> {
    // One test of all the lanes (vector code), and the search only when one fails.
    let finite = u[..out.len()]
        .iter()
        .fold(true, |all, u| all & u.x.is_finite_in_lanes() & u.y.is_finite_in_lanes() & u.z.is_finite_in_lanes());
    if !finite {
        return u.iter().position(|u| !u.iter().all(|c| c.is_finite()));
    }
    let (x, y, z) = (u.map(|u| u.x), u.map(|u| u.y), u.map(|u| u.z));
    for (l, out) in out.iter_mut().enumerate() {
        // Rᵀ's rows are R's columns.
        *out = Vector3::new(
            r.m11 * x[l] + r.m21 * y[l] + r.m31 * z[l],
            r.m12 * x[l] + r.m22 * y[l] + r.m32 * z[l],
            r.m13 * x[l] + r.m23 * y[l] + r.m33 * z[l],
        );
    }
    None
}

/// The body frame of the step: the blocks, the rotation and the blocks' origin.
struct BodyFrame<'a, T: Real> {
    blocks: &'a [TriangleBlock<T>],
    com_ws: Point3<T>,
    /// The rotation `R` and `O − G`, body frame: from the centre of mass to the blocks'
    /// origin (the centroid).
    pass: PieceFrame<T>,
}

impl<'a, T: Real> BodyFrame<'a, T> {
    fn new(hull: &Hull<'a, T>, pose: &BodyPose<T>) -> Result<Self, StepError> {
        let blocks = hull.lanes().ok_or(StepError::NoTriangleBlocks)?;
        // The world centre of mass is an output and the origin of every water query: finite
        // parts can still overflow in `t + R G`.
        let com_ws = pose.center_of_mass_ws();
        if !(pose.is_valid() && com_ws.iter().all(|c| c.is_finite())) {
            return Err(StepError::NonFinitePose);
        }
        Ok(Self {
            blocks,
            com_ws,
            pass: PieceFrame {
                offset: hull.properties().centroid - pose.center_of_mass,
                rotation: pose.position.rotation.to_rotation_matrix().into_inner(),
            },
        })
    }

    /// The corner heights: linear in the body-frame position in still water,
    /// `h(v) = (G_y − η) + k · (v − G)` with `k = Rᵀ ŷ` (the world's up in the body frame);
    /// otherwise, or with `above` (the water's velocity is wanted at the vertices), one
    /// water query per vertex into `heights`, and with `above` the world points into
    /// `points_ws` and into `above[v]` either the water's velocity (body frame), where the
    /// water gives it with the head ([`WaterSurface::pressure_head_and_velocity_lanes`]), or
    /// `(h, NaN, NaN)`, pending, with `h` the height above the surface. Also returns how many
    /// are pending.
    #[allow(clippy::too_many_arguments)]
    fn heights<'h, const VELOCITY: bool, W: WaterSurface<T> + ?Sized>(
        &self,
        hull: &Hull<'_, T>,
        pose: &BodyPose<T>,
        water: &W,
        time: T,
        mut above: Option<&mut [Vector3<T>]>,
        points_ws: &mut [Point3<T>],
        heights: &'h mut [T],
    ) -> Result<(HeightSource<'h, T>, usize), StepError> {
        let per_vertex = above.is_some();
        if !time.is_finite() {
            return Err(StepError::NonFinitePose);
        }
        let r = &self.pass.rotation;
        let k = Vector3::new(r.m21, r.m22, r.m23);
        if let Some(level) = water.uniform_elevation().filter(|_| !per_vertex) {
            if !level.is_finite() {
                return Err(StepError::NonFiniteWaterHeight { vertex: 0 });
            }
            let h0 = self.still_water_h0(&k, level);
            // Every |h| ≤ |h₀| + Σ |k_i| max|v_i − O_i| over the bounding box: when that
            // bound is finite, so is every height.
            if !(h0.abs() + height_reach(hull, &hull.properties().centroid, &k)).is_finite() {
                return Err(StepError::NonFiniteResult);
            }
            return Ok((HeightSource::Linear { k, h0 }, 0));
        }
        let n = hull.vertices().len();
        if per_vertex {
            check_len(BufferKind::PointsWorld, points_ws.len(), n)?;
        }
        check_len(BufferKind::Heights, heights.len(), n)?;
        let heights = &mut heights[..n];
        let (com_ws, center_of_mass) = (self.com_ws, pose.center_of_mass);
        // Eight vertices at a time: rotated in lanes, queried from the lanes, and
        // `h = (G_y − η) + r_y` from the rotated `y` still at hand. The world points are
        // stored only for the water's velocity per vertex. The highest elevation seen is
        // checked against the surface's bounds, which the block pass trusts.
        let bounds = water.elevation_bounds();
        let mut finite = true;
        let mut highest_seen = [T::min_value().unwrap_or(T::zero()); LANES];
        let (vertex_chunks, vertex_rest) = hull.vertices().as_chunks::<LANES>();
        let (ws_chunks, ws_rest) = match per_vertex {
            true => points_ws[..n].as_chunks_mut::<LANES>(),
            false => (&mut [][..], &mut [][..]),
        };
        let (height_chunks, height_rest) = heights.as_chunks_mut::<LANES>();
        let nan = T::lit(f64::NAN);
        let mut pending = 0;
        for (c, (vertices, h)) in vertex_chunks.iter().zip(height_chunks).enumerate() {
            let [x, y, z] = rotate_lanes(vertices, &center_of_mass, r);
            let (mut world_x, mut world_y, mut world_z) = ([T::zero(); LANES], [T::zero(); LANES], [T::zero(); LANES]);
            for l in 0..LANES {
                (world_x[l], world_y[l], world_z[l]) = (com_ws.x + x[l], com_ws.y + y[l], com_ws.z + z[l]);
            }
            // The elevations, then the heights above the surface turned into pressure heads
            // (waves with linear pressure; nothing by default). A non-finite elevation gives
            // a non-finite head. With the water's velocity per vertex, the velocities too
            // where the water gives them in the same query (and the elevations from it);
            // else the heights above the surface, kept for the velocity pass.
            if let Some(above) = above.as_deref_mut().filter(|_| VELOCITY) {
                let (mut eta, mut u) = ([T::zero(); LANES], [Vector3::zeros(); LANES]);
                let answered = water.elevation_head_and_velocity_lanes(
                    &world_x, &world_y, &world_z, time, com_ws.y, &y, &mut eta, h, &mut u,
                )?;
                for l in 0..LANES {
                    highest_seen[l] = if eta[l] > highest_seen[l] { eta[l] } else { highest_seen[l] };
                }
                let above = &mut above[c * LANES..(c + 1) * LANES];
                if answered {
                    if let Some(l) = to_body_lanes(r, &u, above) {
                        return Err(StepError::NonFiniteWaterVelocity { vertex: c * LANES + l });
                    }
                } else {
                    for (a, h) in above.iter_mut().zip(heights_above_surface(com_ws.y, &y, &eta)) {
                        *a = Vector3::new(h, nan, nan);
                    }
                    pending += LANES;
                    // Only the pending vertices' world points are read (by the velocity pass).
                    for (l, ws) in ws_chunks[c].iter_mut().enumerate() {
                        *ws = Point3::new(world_x[l], world_y[l], world_z[l]);
                    }
                }
            } else {
                water.elevation_lanes(&world_x, &world_z, time, h)?;
                for l in 0..LANES {
                    highest_seen[l] = if h[l] > highest_seen[l] { h[l] } else { highest_seen[l] };
                }
                *h = heights_above_surface(com_ws.y, &y, h);
                water.pressure_head_lanes(&world_x, &world_y, &world_z, time, h)?;
            }
            finite &= h.iter().fold(true, |all, h| all & h.is_finite_in_lanes());
        }
        // The last few vertices one by one; their velocities, if wanted, are pending.
        let mut rest_points = [Point3::origin(); LANES];
        let mut rest_y = [T::zero(); LANES];
        for (l, v) in vertex_rest.iter().enumerate() {
            let rotated = rotate_one(v, &center_of_mass, r);
            (rest_points[l], rest_y[l]) = (com_ws + rotated, rotated.y);
        }
        let rest_points = &rest_points[..vertex_rest.len()];
        if per_vertex {
            ws_rest.copy_from_slice(rest_points);
        }
        water.elevations(rest_points, time, height_rest)?;
        let first_rest = n - height_rest.len();
        for (l, (h, y)) in height_rest.iter_mut().zip(rest_y).enumerate() {
            highest_seen[l] = if *h > highest_seen[l] { *h } else { highest_seen[l] };
            *h = (com_ws.y - *h) + y;
            if let Some(above) = above.as_deref_mut() {
                above[first_rest + l] = Vector3::new(*h, nan, nan);
                pending += 1;
            }
        }
        water.pressure_heads(rest_points, time, height_rest)?;
        finite &= height_rest.iter().all(|h| h.is_finite());
        first_non_finite_elevation(finite, heights)?;
        if let Some((_, highest)) = bounds
            && highest_seen.iter().any(|&eta| eta > highest)
        {
            return Err(elevation_above_bounds(hull, pose, r, com_ws, water, time, highest));
        }
        let floor = bounds.map(|(_, highest)| {
            // Every h is (G_y − η) + k · (v − G) ≥ (G_y − η_max) + k · (O − G) + k · (v − O),
            // each side rounded on numbers up to |G_y| + |η_max| + max |k · (v − G)|.
            let scale = com_ws.y.abs() + highest.abs() + height_reach(hull, &center_of_mass, &k);
            HeightFloor { k, h0: self.still_water_h0(&k, highest), slack: scale * T::default_epsilon() * T::lit(16.0) }
        });
        let floor = floor.filter(|f| f.h0.is_finite() && f.slack.is_finite());
        Ok((HeightSource::PerVertex { heights, floor }, pending))
    }

    /// The box around the hull's (body-frame) bounding box in this pose, for a grid of the
    /// waves turned to the body's heading `ψ`: `Qᵀ (G_ws + R (c − G)) ± |Qᵀ R| e` for the box's
    /// centre `c` and half-extents `e`, `Q` the turn by `ψ` about the vertical.
    fn region(&self, hull: &Hull<'_, T>, points: usize, velocity: bool) -> SampleRegion<T> {
        let properties = hull.properties();
        let half = (properties.bounds_max - properties.bounds_min) * T::lit(0.5);
        let centre = nalgebra::center(&properties.bounds_min, &properties.bounds_max);
        let r = &self.pass.rotation;
        let mid = self.com_ws + r * (centre - (properties.centroid - self.pass.offset));
        let heading = heading(r);
        let [c, s] = heading;
        let (zero, one) = (T::zero(), T::one());
        // `Qᵀ`: the grid frame's `(u, y, v)` of the world's `(x, y, z)`.
        let turn = Matrix3::new(c, zero, s, zero, one, zero, -s, zero, c);
        let mid = turn * mid.coords;
        let reach = (turn * r).abs() * half;
        SampleRegion { min: Point3::from(mid - reach), max: Point3::from(mid + reach), heading, points, velocity }
    }

    /// The heights' constant in still water at `level`, `h₀ = (G_y − level) + k · (O − G)`,
    /// so that `h = h₀ + k · (v − O)` (`k = Rᵀ ŷ`).
    fn still_water_h0(&self, k: &Vector3<T>, level: T) -> T {
        (self.com_ws.y - level) + k.dot(&self.pass.offset)
    }

    /// A body-frame wrench in the world: `(R F, R τ)`.
    fn to_world(&self, w: Wrench<T>) -> Wrench<T> {
        let r = &self.pass.rotation;
        Wrench { force: r * w.force, torque: r * w.torque }
    }
}

/// The body's heading for its wave grid: its x axis turned to the horizontal, `(cos ψ, sin ψ)`
/// in the world's `(x, z)`; the world's x where the body's x axis stands nearly upright
/// (its horizontal part under a third of its length), as it has no heading then.
fn heading<T: Real>(r: &Matrix3<T>) -> [T; 2] {
    let (x, z) = (r[(0, 0)], r[(2, 0)]);
    let squared = x * x + z * z;
    if squared.is_finite() && squared > T::lit(1.0 / 9.0) {
        let n = squared.sqrt();
        [x / n, z / n]
    } else {
        [T::one(), T::zero()]
    }
}

/// Owned step buffers sized for one hull, with the pieces of the last step that kept them.
#[cfg(feature = "alloc")]
#[derive(Clone, Debug)]
pub struct Scratch<T: nalgebra::Scalar> {
    points_ws: alloc::vec::Vec<Point3<T>>,
    heights: alloc::vec::Vec<T>,
    water_velocities: alloc::vec::Vec<Vector3<T>>,
    previous_flux: alloc::vec::Vec<T>,
    wave_grid: alloc::vec::Vec<T>,
    pieces: KeptPieces<T>,
}

/// The submerged triangles and waterline of one step, in owned storage sized for one hull:
/// a [`Scratch`]'s, or set apart from it by [`Scratch::swap_pieces`] to be read after later
/// steps (a renderer's last frame, a result object read lazily).
///
/// Its triangles submerged whole are read from the hull's blocks, so reading needs that hull
/// ([`KeptPieces::submerged`]). Moving the storage in and out costs nothing: the buffers
/// are swapped, not copied.
#[cfg(feature = "alloc")]
#[derive(Clone, Debug)]
pub struct KeptPieces<T: nalgebra::Scalar> {
    blocks: alloc::vec::Vec<PieceBlock<T>>,
    cut: alloc::vec::Vec<SubmergedTriangle<T>>,
    waterline: alloc::vec::Vec<WaterlineSegment<T>>,
    counts: PieceCounts,
    frame: PieceFrame<T>,
    /// The address and length of the blocks of the hull the pieces were kept for.
    kept_for: (usize, usize),
}

#[cfg(feature = "alloc")]
impl<T: Real> KeptPieces<T> {
    /// Empty storage with room for any step of `hull` (allocated once, here:
    /// [`Hull::block_count`] blocks, [`Hull::submerged_capacity`] cut triangles and
    /// [`Hull::waterline_capacity`] segments).
    pub fn new(hull: &Hull<'_, T>) -> Self {
        Self {
            blocks: alloc::vec![PieceBlock::empty(); hull.block_count()],
            cut: alloc::vec![SubmergedTriangle::default(); hull.submerged_capacity()],
            waterline: alloc::vec![WaterlineSegment::default(); hull.waterline_capacity()],
            counts: PieceCounts::default(),
            frame: PieceFrame::identity(),
            kept_for: (0, 0),
        }
    }

    /// Forgets the pieces (the storage stays).
    pub fn clear(&mut self) {
        self.counts = PieceCounts::default();
    }

    /// How many submerged triangles and waterline segments are kept.
    pub fn counts(&self) -> PieceCounts {
        let whole = self.blocks[..self.counts.blocks].iter().map(|b| b.len()).sum();
        PieceCounts { whole, ..self.counts }
    }

    /// The submerged triangles: iterate for [`SubmergedTriangle`]s in the world orientation
    /// relative to the centre of mass. `hull` is the hull of the step that kept them (the
    /// triangles submerged whole are read from its blocks).
    ///
    /// Errors: [`StepError::PiecesOfAnotherHull`] when `hull` is not the one the pieces were
    /// kept for (no pieces kept reads as none, whatever the hull). The check compares the
    /// address and length of the hull's blocks: it catches another live hull, not a hull
    /// dropped and another built in its place at the same address (read the pieces before
    /// dropping the hull they came from).
    pub fn submerged<'s>(&'s self, hull: &Hull<'s, T>) -> Result<Submerged<'s, T>, StepError> {
        let (blocks, cut) = (&self.blocks[..self.counts.blocks], &self.cut[..self.counts.cut]);
        if blocks.is_empty() {
            return Ok(Submerged::new(&[], blocks, cut, self.frame));
        }
        match hull.lanes() {
            Some(lanes) if identity(hull) == self.kept_for => Ok(Submerged::new(lanes, blocks, cut, self.frame)),
            _ => Err(StepError::PiecesOfAnotherHull),
        }
    }

    /// The waterline segments, world orientation relative to the centre of mass.
    pub fn waterline(&self) -> &[WaterlineSegment<T>] {
        &self.waterline[..self.counts.waterline]
    }
}

#[cfg(feature = "alloc")]
impl<T: Real> Scratch<T> {
    /// Buffers for `hull` (allocated once, here).
    pub fn new(hull: &Hull<'_, T>) -> Self {
        let v = hull.vertices().len();
        Self {
            points_ws: alloc::vec![Point3::origin(); v],
            heights: alloc::vec![T::zero(); v],
            water_velocities: alloc::vec![Vector3::zeros(); v],
            previous_flux: alloc::vec![T::lit(f64::NAN); hull.triangles().len()],
            wave_grid: alloc::vec![T::zero(); wave_grid_len(v)],
            pieces: KeptPieces::new(hull),
        }
    }

    /// The per-step buffers as [`compute`] takes them.
    pub fn buffers(&mut self) -> StepBuffers<'_, T> {
        StepBuffers {
            heights: &mut self.heights,
            points_ws: &mut self.points_ws,
            water_velocities: &mut self.water_velocities,
            previous_flux: &mut self.previous_flux,
            wave_grid: &mut self.wave_grid,
        }
    }

    /// Forgets the slamming history (after a teleport or a reset), so that the next step
    /// only records.
    pub fn reset_history(&mut self) {
        self.previous_flux.fill(T::lit(f64::NAN));
    }

    /// [`compute`] with these buffers and no pieces (the fast path), keeping the slamming
    /// history here; [`Scratch::submerged`] and [`Scratch::waterline`] are empty afterwards.
    pub fn compute<W: WaterSurface<T> + ?Sized>(
        &mut self,
        hull: &Hull<'_, T>,
        input: &StepInput<'_, T, W>,
    ) -> Result<WaterForces<T>, StepError> {
        self.compute_into(hull, input, &mut ())
    }

    /// [`compute`] with these buffers, keeping the pieces here: afterwards
    /// [`Scratch::submerged`] and [`Scratch::waterline`] hold that step's (empty after an
    /// error).
    pub fn compute_with_pieces<W: WaterSurface<T> + ?Sized>(
        &mut self,
        hull: &Hull<'_, T>,
        input: &StepInput<'_, T, W>,
    ) -> Result<WaterForces<T>, StepError> {
        self.pieces.clear();
        let mut buffers = StepBuffers {
            heights: &mut self.heights,
            points_ws: &mut self.points_ws,
            water_velocities: &mut self.water_velocities,
            previous_flux: &mut self.previous_flux,
            wave_grid: &mut self.wave_grid,
        };
        let kept = &mut self.pieces;
        let mut pieces = PieceBuffers::new(hull, &mut kept.blocks, &mut kept.cut, &mut kept.waterline)?;
        let result = compute(hull, input, &mut buffers, &mut pieces)?;
        (kept.counts, kept.frame, kept.kept_for) = (pieces.counts(), *pieces.frame(), identity(hull));
        Ok(result)
    }

    /// [`compute`] with these buffers and the caller's sink (this scratch's pieces are
    /// emptied).
    pub fn compute_into<W: WaterSurface<T> + ?Sized, S: PieceSink<T>>(
        &mut self,
        hull: &Hull<'_, T>,
        input: &StepInput<'_, T, W>,
        pieces: &mut S,
    ) -> Result<WaterForces<T>, StepError> {
        self.pieces.clear();
        compute(hull, input, &mut self.buffers(), pieces)
    }

    /// How many submerged triangles and waterline segments the last step kept (without the
    /// hull: the count of [`Scratch::submerged`]).
    pub fn piece_counts(&self) -> PieceCounts {
        self.pieces.counts()
    }

    /// The submerged triangles of the last step that kept them
    /// ([`Scratch::compute_with_pieces`]): see [`KeptPieces::submerged`].
    pub fn submerged<'s>(&'s self, hull: &Hull<'s, T>) -> Result<Submerged<'s, T>, StepError> {
        self.pieces.submerged(hull)
    }

    /// The waterline segments of the last step that kept them.
    pub fn waterline(&self) -> &[WaterlineSegment<T>] {
        self.pieces.waterline()
    }

    /// Exchanges the last step's pieces with `other`'s storage, which must have been made for
    /// a hull of this one's size ([`KeptPieces::new`]; the next
    /// [`Scratch::compute_with_pieces`] checks): afterwards `other` holds the pieces, to be
    /// read while this scratch computes further steps, and this scratch holds none. No copy.
    pub fn swap_pieces(&mut self, other: &mut KeptPieces<T>) {
        core::mem::swap(&mut self.pieces, other);
        self.pieces.clear();
    }

    /// The vertex heights above the water, m, of the last step in water that is not still
    /// (still water does not compute them per vertex).
    pub fn heights(&self) -> &[T] {
        &self.heights
    }
}

/// Which hull's blocks a scratch's pieces refer to: their address and length.
#[cfg(feature = "alloc")]
fn identity<T: Real>(hull: &Hull<'_, T>) -> (usize, usize) {
    hull.lanes().map_or((0, 0), |lanes| (lanes.as_ptr() as usize, lanes.len()))
}
