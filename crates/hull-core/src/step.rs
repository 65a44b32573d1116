//! One step of the solver for one body: vertices → water heights → cutting → force sums.
//!
//! [`compute_hydrostatics`] runs the whole pipeline with a single pass over the hull
//! triangles: each is cut ([`clip::cut_triangle`](crate::clip::cut_triangle)), its pieces
//! are written to the caller's buffers and summed at once (the formulas of [`PressureSums`],
//! eight pieces at a time as vector code, with one accumulator per lane, so the sums agree
//! with the stages run one by one to rounding, not bit for bit). The stages are
//! also available alone ([`prepare_vertices`], [`clip::cut_hull`](crate::clip::cut_hull),
//! [`hydrostatics::sum_pressure`](crate::hydrostatics::sum_pressure)) for callers and
//! benchmarks that want one of them.
//!
//! ## Frames and precision
//!
//! The hull's vertices are transformed once per step to `rᵢ = R (vᵢ − G_local)`: the world
//! orientation, relative to the centre of mass `G`. The water is queried at the world points
//! `G_ws + rᵢ`, and every piece, force arm and torque is computed from the `rᵢ`, so a ship
//! 10 km from the origin keeps its torque to the precision of its own size, even in `f32`.
//! Heights are `hᵢ = (G_y − ηᵢ) + r_{i,y}`.

use nalgebra::{Isometry3, Point3, Vector3};

use crate::Real;
use crate::body_lanes::{self, HeightFloor, HeightSource, TriangleBlock};
use crate::clip::{SubmergedTriangle, TriangleCut, WaterlineSegment, check_len, cut_triangle};
use crate::error::{BufferKind, StepError, WaterError};
use crate::hull::Hull;
use crate::hydrodynamics::{
    BodyMotion, ForceBreakdown, HydrodynamicParams, HydrodynamicPass, WaterVelocity, damping_wrench,
};
use crate::hydrostatics::{CutTriangles, Fluid, LANES, LaneEntry, LaneKind, PressureSums, SubmergedLanes};
use crate::water::{QUERY_LANES, WaterSurface};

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

/// The per-step buffers, borrowed from the caller. Size them once from the hull: one entry
/// per vertex for the point, height and velocity buffers, [`Hull::submerged_capacity`] and
/// [`Hull::waterline_capacity`] for the pieces, one per triangle for the slamming history.
#[derive(Debug)]
pub struct StepBuffers<'a, T: nalgebra::Scalar> {
    /// World positions of the vertices, m (the water query points).
    pub points_ws: &'a mut [Point3<T>],
    /// Vertex positions relative to the centre of mass, world orientation, m. The steps
    /// without pieces do not use it (it may be empty for them).
    pub points_rel: &'a mut [Vector3<T>],
    /// Vertex heights above the water `h = y − η`, m.
    pub heights: &'a mut [T],
    /// The water's velocity at the vertices of the triangles that touch the water, m/s
    /// ([`WaterSurface::velocity_at`]; NaN at the others). One per vertex when a hydrodynamic
    /// term needs it and the water's velocity is not uniform; may be empty otherwise (the
    /// hydrostatic step never touches it).
    pub water_velocities: &'a mut [Vector3<T>],
    /// Submerged triangles; the first [`WaterForces::submerged_count`] are valid after a step.
    pub submerged: &'a mut [SubmergedTriangle<T>],
    /// Waterline segments; the first [`WaterForces::waterline_count`] are valid after a step.
    pub waterline: &'a mut [WaterlineSegment<T>],
    /// Slamming history: each hull triangle's swept-volume rate at the previous step (m³/s),
    /// NaN where there is none yet. One per triangle when slamming is on; may be empty
    /// otherwise. Fill it with NaN to start (or restart, after a teleport) a body's history.
    pub previous_flux: &'a mut [T],
}

impl<T: Real> StepBuffers<'_, T> {
    /// Checks every buffer against the hull; the error names the first too-small one.
    pub fn check(&self, hull: &Hull<'_, T>) -> Result<(), StepError> {
        let v = hull.vertices().len();
        check_len(BufferKind::PointsWorld, self.points_ws.len(), v)?;
        check_len(BufferKind::PointsRelative, self.points_rel.len(), v)?;
        check_len(BufferKind::Heights, self.heights.len(), v)?;
        check_len(BufferKind::Submerged, self.submerged.len(), hull.submerged_capacity())?;
        check_len(BufferKind::Waterline, self.waterline.len(), hull.waterline_capacity())
    }
}

/// A force and a torque.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wrench<T: nalgebra::Scalar> {
    /// Force, world frame, N.
    pub force: Vector3<T>,
    /// Torque about the centre of mass, world frame, N·m.
    pub torque: Vector3<T>,
}

impl<T: Real> Wrench<T> {
    /// No force, no torque.
    pub fn zero() -> Self {
        Self { force: Vector3::zeros(), torque: Vector3::zeros() }
    }
}

/// The result of one step for one body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterForces<T: nalgebra::Scalar> {
    /// Total water force, world frame, N. Apply it at the centre of mass.
    pub force: Vector3<T>,
    /// Total torque about the centre of mass, world frame, N·m.
    pub torque: Vector3<T>,
    /// The force and torque of each kind (hydrostatic, damping, ...); they sum to the total.
    pub breakdown: ForceBreakdown<T>,
    /// The centre of mass the torque is about, world frame, m.
    pub center_of_mass: Point3<T>,
    /// Submerged (wetted) area `Σ Aᵢ` over the submerged triangles, m².
    pub wetted_area: T,
    /// Total hull area, m² (for the submerged-area ratio).
    pub hull_area: T,
    /// Waterline length `Σ |segment|`, m.
    pub waterline_length: T,
    /// Submerged triangles written to [`StepBuffers::submerged`].
    pub submerged_count: usize,
    /// Waterline segments written to [`StepBuffers::waterline`].
    pub waterline_count: usize,
}

impl<T: Real> WaterForces<T> {
    /// Submerged area over hull area, `r ∈ [0, 1]`.
    pub fn submerged_area_ratio(&self) -> T {
        if self.hull_area > T::zero() { (self.wetted_area / self.hull_area).min(T::one()) } else { T::zero() }
    }
}

/// Stage 1 and 2: transforms the vertices (`points_rel`, `points_ws`), queries the water once
/// per vertex and stores the heights `h = y − η` (`heights`). Returns the centre of mass in
/// the world.
///
/// Errors: a too-small buffer or a non-finite pose before anything is written; a water
/// error or a non-finite elevation (naming the vertex) after.
pub fn prepare_vertices<T: Real, W: WaterSurface<T> + ?Sized>(
    hull: &Hull<'_, T>,
    pose: &BodyPose<T>,
    water: &W,
    time: T,
    buffers: &mut StepBuffers<'_, T>,
) -> Result<Point3<T>, StepError> {
    buffers.check(hull)?;
    if !pose.is_valid() || !time.is_finite() {
        return Err(StepError::NonFinitePose);
    }
    let n = hull.vertices().len();
    let rotation = pose.position.rotation.to_rotation_matrix();
    let com_ws = pose.center_of_mass_ws();
    let points_rel = &mut buffers.points_rel[..n];
    let points_ws = &mut buffers.points_ws[..n];
    let heights = &mut buffers.heights[..n];
    if let Some(level) = water.uniform_elevation() {
        // Still water: one loop, no query. A non-finite level makes every height so.
        if !level.is_finite() {
            return Err(StepError::NonFiniteWaterHeight { vertex: 0 });
        }
        let above = com_ws.y - level;
        let vertices = hull.vertices().iter().zip(points_rel.iter_mut()).zip(points_ws.iter_mut());
        let mut finite = true;
        for (((v, rel), ws), h) in vertices.zip(heights.iter_mut()) {
            *rel = rotation * (v - pose.center_of_mass);
            *ws = com_ws + *rel;
            *h = above + rel.y;
            finite &= h.is_finite();
        }
        first_non_finite_elevation(finite, heights)?;
        return Ok(com_ws);
    }
    let rotation = rotation.into_inner();
    let (vertex_chunks, vertex_rest) = hull.vertices().as_chunks::<LANES>();
    let (rel_chunks, rel_rest) = points_rel.as_chunks_mut::<LANES>();
    let (ws_chunks, ws_rest) = points_ws.as_chunks_mut::<LANES>();
    for ((vertices, rel), ws) in vertex_chunks.iter().zip(rel_chunks).zip(ws_chunks.iter_mut()) {
        let [x, y, z] = rotate_lanes(vertices, &pose.center_of_mass, &rotation);
        for l in 0..LANES {
            rel[l] = Vector3::new(x[l], y[l], z[l]);
            ws[l] = com_ws + rel[l];
        }
    }
    for ((v, rel), ws) in vertex_rest.iter().zip(rel_rest).zip(ws_rest) {
        *rel = rotate_one(v, &pose.center_of_mass, &rotation);
        *ws = com_ws + *rel;
    }
    water.elevations(points_ws, time, heights)?;
    let mut finite = true;
    for (h, rel) in heights.iter_mut().zip(points_rel.iter()) {
        finite &= h.is_finite();
        *h = (com_ws.y - *h) + rel.y;
    }
    first_non_finite_elevation(finite, heights)?;
    Ok(com_ws)
}

/// `R (v − G)` of eight vertices, by coordinate (`[x, y, z]`, each by lane): the rotation as
/// vector code across the vertices. [`rotate_one`] is the same arithmetic for one vertex.
#[inline(always)]
fn rotate_lanes<T: Real>(
    vertices: &[Point3<T>; LANES],
    center_of_mass: &Point3<T>,
    rotation: &nalgebra::Matrix3<T>,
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
fn rotate_one<T: Real>(vertex: &Point3<T>, center_of_mass: &Point3<T>, rotation: &nalgebra::Matrix3<T>) -> Vector3<T> {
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
    rotation: &nalgebra::Matrix3<T>,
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

/// What the single pass over the hull triangles hands its pieces and dry triangles to.
///
/// The hydrostatic-only path uses `()`, which keeps the methods' empty defaults: they
/// compile away, so switching the hydrodynamic terms off costs nothing in the loop.
pub(crate) trait PassVisitor<T: Real> {
    /// Whether dry triangles (no vertex under water) are handed to the visitor at all.
    const VISITS_DRY: bool;
    /// Whether the submerged pieces are handed to the visitor at all.
    const SUMS_PIECES: bool;
    /// A batch of `count` submerged pieces, just summed, with their hull triangles (corners
    /// and area vectors) where the pass has them (see [`HydrodynamicPass::submerged_batch`]).
    #[inline(always)]
    fn submerged_batch(
        &mut self,
        _lanes: &SubmergedLanes<T>,
        _entries: &[LaneEntry; LANES],
        _count: usize,
        _cut_triangles: Option<&CutTriangles<T>>,
    ) {
    }
    /// A triangle with every vertex at or above the surface.
    #[inline(always)]
    fn dry_triangle(&mut self, _t: usize, _indices: [usize; 3]) {}
    /// The lanes of a body-frame block with `dry[l] = 1`, `offset` from G to the blocks'
    /// origin (see [`HydrodynamicPass::dry_lanes`]).
    #[inline(always)]
    fn dry_lanes(&mut self, _block: &TriangleBlock<T>, _offset: &Vector3<T>, _dry: &[T; LANES]) {}
    /// The triangles of a body-frame block submerged whole, `whole[l] = 1` (see
    /// [`HydrodynamicPass::whole_lanes`]).
    #[inline(always)]
    fn whole_lanes(&mut self, _block: &TriangleBlock<T>, _offset: &Vector3<T>, _whole: &[T; LANES]) {}
}

impl<T: Real> PassVisitor<T> for () {
    const VISITS_DRY: bool = false;
    const SUMS_PIECES: bool = false;
}

impl<T: Real> PassVisitor<T> for HydrodynamicPass<'_, T> {
    // Slamming records every triangle's flux (zero when dry) and air acts on dry faces.
    const VISITS_DRY: bool = true;
    const SUMS_PIECES: bool = true;
    #[inline(always)]
    fn submerged_batch(
        &mut self,
        lanes: &SubmergedLanes<T>,
        entries: &[LaneEntry; LANES],
        count: usize,
        cut_triangles: Option<&CutTriangles<T>>,
    ) {
        HydrodynamicPass::submerged_batch(self, lanes, entries, count, cut_triangles);
    }
    #[inline(always)]
    fn dry_triangle(&mut self, t: usize, indices: [usize; 3]) {
        HydrodynamicPass::dry_triangle(self, t, indices);
    }
    #[inline(always)]
    fn dry_lanes(&mut self, block: &TriangleBlock<T>, offset: &Vector3<T>, dry: &[T; LANES]) {
        HydrodynamicPass::dry_lanes(self, block, offset, dry);
    }
    #[inline(always)]
    fn whole_lanes(&mut self, block: &TriangleBlock<T>, offset: &Vector3<T>, whole: &[T; LANES]) {
        HydrodynamicPass::whole_lanes(self, block, offset, whole);
    }
}

/// What the pass sums besides the visitor's terms.
struct PassTotals<T: Real> {
    pressure: PressureSums<T>,
    doubled_area: T,
    waterline_length: T,
    submerged_count: usize,
    waterline_count: usize,
}

/// The single pass: cut every triangle, write its pieces and segment, sum the pressure and
/// hand the pieces to the visitor.
///
/// Written for speed, because it is the hot loop: the points and heights are resliced to one
/// length so that one bounds check covers both; a dry triangle costs its three heights and a
/// compare; every submerged piece (mostly whole triangles, the other common case; the few
/// triangles the surface crosses are cut by [`cut_triangle`]) is written to the output and
/// gathered into [`SubmergedLanes`], which sums [`LANES`] at a time as vector code and hands
/// the batch to the visitor. The order of the sums is fixed by the triangle order.
#[inline(always)]
fn fused_pass<T: Real, V: PassVisitor<T>>(
    triangles: &[[u32; 3]],
    points: &[Vector3<T>],
    heights: &[T],
    submerged: &mut [SubmergedTriangle<T>],
    waterline: &mut [WaterlineSegment<T>],
    visitor: &mut V,
) -> PassTotals<T> {
    let n = points.len().min(heights.len());
    let (points, heights) = (&points[..n], &heights[..n]);
    let zero = T::zero();
    let mut totals = PassTotals {
        pressure: PressureSums::default(),
        doubled_area: zero,
        waterline_length: zero,
        submerged_count: 0,
        waterline_count: 0,
    };
    let mut lanes = SubmergedLanes::new();
    let mut entries = [LaneEntry::EMPTY; LANES];
    for (t, tri) in triangles.iter().enumerate() {
        let [i, j, k] = tri.map(|v| v as usize);
        let h = [heights[i], heights[j], heights[k]];
        let below = (h[0] < zero) as u8 | (((h[1] < zero) as u8) << 1) | (((h[2] < zero) as u8) << 2);
        if below == 0 {
            if V::VISITS_DRY {
                visitor.dry_triangle(t, [i, j, k]);
            }
            continue;
        }
        let p = [points[i], points[j], points[k]];
        let vertices = [i, j, k];
        let mut batch =
            Batch { lanes: &mut lanes, entries: &mut entries, submerged: &mut *submerged, visitor: &mut *visitor };
        if below == 0b111 {
            let depths = [-h[0], -h[1], -h[2]];
            batch.push(
                SubmergedTriangle { points: p, depths, source: t as u32 },
                t,
                vertices,
                LaneKind::Whole,
                &mut totals,
            );
            continue;
        }
        match cut_triangle(p, h, t as u32) {
            TriangleCut::Dry => {}
            // Two corners under water and the third exactly on the surface: the triangle itself.
            TriangleCut::Submerged(piece) => batch.push(piece, t, vertices, LaneKind::Whole, &mut totals),
            TriangleCut::OneBelow { piece, waterline: segment } => {
                batch.push(piece, t, vertices, LaneKind::LastPiece, &mut totals);
                add_segment(segment, &mut totals, waterline);
            }
            TriangleCut::TwoBelow { pieces, waterline: segment } => {
                batch.push(pieces[0], t, vertices, LaneKind::Piece, &mut totals);
                batch.push(pieces[1], t, vertices, LaneKind::LastPiece, &mut totals);
                add_segment(segment, &mut totals, waterline);
            }
        }
    }
    if lanes.len > 0 {
        flush(&mut lanes, &entries, None, visitor);
    }
    (totals.pressure, totals.doubled_area) = lanes.totals();
    totals
}

/// Where a submerged piece goes: the output buffer and the lanes, which are summed and
/// handed to the visitor when full.
struct Batch<'a, T: Real, V> {
    lanes: &'a mut SubmergedLanes<T>,
    entries: &'a mut [LaneEntry; LANES],
    submerged: &'a mut [SubmergedTriangle<T>],
    visitor: &'a mut V,
}

impl<T: Real, V: PassVisitor<T>> Batch<'_, T, V> {
    #[inline(always)]
    fn push(
        &mut self,
        piece: SubmergedTriangle<T>,
        t: usize,
        vertices: [usize; 3],
        kind: LaneKind,
        totals: &mut PassTotals<T>,
    ) {
        self.submerged[totals.submerged_count] = piece;
        totals.submerged_count += 1;
        self.entries[self.lanes.len % LANES] = LaneEntry { triangle: t, vertices, kind };
        self.lanes.push(&piece.points, piece.depths);
        if self.lanes.len == LANES {
            flush(self.lanes, self.entries, None, self.visitor);
        }
    }
}

/// Sums the gathered pieces and hands them to the visitor, with their hull triangles if the
/// pass has them.
#[inline(always)]
pub(crate) fn flush<T: Real, V: PassVisitor<T>>(
    lanes: &mut SubmergedLanes<T>,
    entries: &[LaneEntry; LANES],
    cut_triangles: Option<&CutTriangles<T>>,
    visitor: &mut V,
) {
    let count = lanes.len;
    lanes.sum_batch();
    visitor.submerged_batch(lanes, entries, count, cut_triangles);
}

/// Sums one waterline segment and stores it.
#[inline(always)]
fn add_segment<T: Real>(
    segment: WaterlineSegment<T>,
    totals: &mut PassTotals<T>,
    waterline: &mut [WaterlineSegment<T>],
) {
    totals.waterline_length += segment.length();
    waterline[totals.waterline_count] = segment;
    totals.waterline_count += 1;
}

fn all_finite<T: Real>(w: &Wrench<T>) -> bool {
    w.force.iter().chain(w.torque.iter()).all(|c| c.is_finite())
}

/// The whole step, hydrostatics only: the pressure force and torque on the hull, its
/// submerged triangles and its waterline.
///
/// Writes the submerged triangles and waterline segments to the front of
/// `buffers.submerged` / `buffers.waterline` (counts in the result). Allocates nothing and
/// does not touch `buffers.previous_flux`. Errors as [`prepare_vertices`], on an invalid
/// `fluid`, or with [`StepError::NonFiniteResult`] if the sums overflow; the buffers'
/// contents are then unspecified.
pub fn compute_hydrostatics<T: Real, W: WaterSurface<T> + ?Sized>(
    hull: &Hull<'_, T>,
    pose: &BodyPose<T>,
    water: &W,
    time: T,
    fluid: &Fluid<T>,
    buffers: &mut StepBuffers<'_, T>,
) -> Result<WaterForces<T>, StepError> {
    fluid.validate()?;
    let com_ws = prepare_vertices(hull, pose, water, time, buffers)?;
    let totals = fused_pass(
        hull.triangles(),
        buffers.points_rel,
        buffers.heights,
        buffers.submerged,
        buffers.waterline,
        &mut (),
    );
    let (force, torque) = totals.pressure.wrench(fluid.specific_weight());
    let mut breakdown = ForceBreakdown::zero();
    breakdown.hydrostatic = Wrench { force, torque };
    finish(hull, com_ws, &totals, breakdown)
}

/// The hydrostatic step without the submerged triangles: the same force, torque, wetted
/// area and waterline length as [`compute_hydrostatics`] (to rounding), about twice as
/// fast, with no pieces written ([`WaterForces::submerged_count`] and
/// [`WaterForces::waterline_count`] are zero).
///
/// For bodies that need only the wrench (hydrostatics, plus damping from the wetted-area
/// ratio): the triangles submerged whole are summed in the body frame from the hull's
/// triangle blocks ([`Hull::with_lanes`]; an [`OwnedHull`](crate::OwnedHull) has them), and
/// only the triangles the surface crosses are transformed and cut (see
/// [`crate::body_lanes`]).
///
/// In still water ([`WaterSurface::uniform_elevation`]) the buffers are not touched, and
/// may be empty. In other water the step queries the water once per vertex, as
/// [`compute_hydrostatics`] does, into `buffers.heights` (one per vertex; the other buffers,
/// `buffers.points_ws` too, are not used: the world points are queried from registers, eight
/// at a time, through [`WaterSurface::elevation_lanes`]). Blocks of triangles that lie wholly
/// above [`WaterSurface::elevation_bounds`]' highest elevation, or whose corners are all
/// above the water, are skipped.
///
/// Errors: [`StepError::NoTriangleBlocks`] for a hull without blocks, and as
/// [`compute_hydrostatics`].
pub fn compute_hydrostatics_without_pieces<T: Real, W: WaterSurface<T> + ?Sized>(
    hull: &Hull<'_, T>,
    pose: &BodyPose<T>,
    water: &W,
    time: T,
    fluid: &Fluid<T>,
    buffers: &mut StepBuffers<'_, T>,
) -> Result<WaterForces<T>, StepError> {
    fluid.validate()?;
    let frame = BodyFrame::new(hull, pose)?;
    let heights = frame.heights(hull, pose, water, time, false, buffers.points_ws, buffers.heights)?;
    let sums = body_lanes::sum_blocks(hull, frame.blocks, &frame.offset, heights, &mut ());
    let mut breakdown = ForceBreakdown::zero();
    breakdown.hydrostatic = frame.to_world(sums.pressure.wrench(fluid.specific_weight()));
    finish(hull, frame.com_ws, &frame.totals(&sums), breakdown)
}

/// The body frame of the steps without pieces: the rotation, the blocks and their origin.
struct BodyFrame<'a, T: Real> {
    blocks: &'a [TriangleBlock<T>],
    rotation: nalgebra::Matrix3<T>,
    com_ws: Point3<T>,
    /// `O − G`, body frame: from the centre of mass to the blocks' origin (the centroid).
    offset: Vector3<T>,
}

impl<'a, T: Real> BodyFrame<'a, T> {
    fn new(hull: &Hull<'a, T>, pose: &BodyPose<T>) -> Result<Self, StepError> {
        let blocks = hull.lanes().ok_or(StepError::NoTriangleBlocks)?;
        if !pose.is_valid() {
            return Err(StepError::NonFinitePose);
        }
        Ok(Self {
            blocks,
            rotation: pose.position.rotation.to_rotation_matrix().into_inner(),
            com_ws: pose.center_of_mass_ws(),
            offset: hull.properties().centroid - pose.center_of_mass,
        })
    }

    /// The corner heights: linear in the body-frame position in still water,
    /// `h(v) = (G_y − η) + k · (v − G)` with `k = Rᵀ ŷ` (the world's up in the body frame);
    /// otherwise, or with `per_vertex` (the water's velocity is wanted at the vertices), one
    /// water query per vertex into `heights`, and with `per_vertex` the world points into
    /// `points_ws`.
    #[allow(clippy::too_many_arguments)]
    fn heights<'h, W: WaterSurface<T> + ?Sized>(
        &self,
        hull: &Hull<'_, T>,
        pose: &BodyPose<T>,
        water: &W,
        time: T,
        per_vertex: bool,
        points_ws: &mut [Point3<T>],
        heights: &'h mut [T],
    ) -> Result<HeightSource<'h, T>, StepError> {
        if !time.is_finite() {
            return Err(StepError::NonFinitePose);
        }
        let r = &self.rotation;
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
            return Ok(HeightSource::Linear { k, h0 });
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
        for (c, (vertices, h)) in vertex_chunks.iter().zip(height_chunks).enumerate() {
            let [x, y, z] = rotate_lanes(vertices, &center_of_mass, r);
            let (mut world_x, mut world_z) = ([T::zero(); LANES], [T::zero(); LANES]);
            for l in 0..LANES {
                (world_x[l], world_z[l]) = (com_ws.x + x[l], com_ws.z + z[l]);
            }
            if let Some(ws) = ws_chunks.get_mut(c) {
                for l in 0..LANES {
                    ws[l] = com_ws + Vector3::new(x[l], y[l], z[l]);
                }
            }
            water.elevation_lanes(&world_x, &world_z, time, h)?;
            for l in 0..LANES {
                finite &= h[l].is_finite();
                highest_seen[l] = if h[l] > highest_seen[l] { h[l] } else { highest_seen[l] };
                h[l] = (com_ws.y - h[l]) + y[l];
            }
        }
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
        for (l, (h, y)) in height_rest.iter_mut().zip(rest_y).enumerate() {
            finite &= h.is_finite();
            highest_seen[l] = if *h > highest_seen[l] { *h } else { highest_seen[l] };
            *h = (com_ws.y - *h) + y;
        }
        first_non_finite_elevation(finite, heights)?;
        if let Some((_, highest)) = bounds
            && highest_seen.iter().any(|&eta| eta > highest)
        {
            return Err(elevation_above_bounds(hull, pose, &self.rotation, com_ws, water, time, highest));
        }
        let floor = bounds.map(|(_, highest)| {
            // Every h is (G_y − η) + k · (v − G) ≥ (G_y − η_max) + k · (O − G) + k · (v − O),
            // each side rounded on numbers up to |G_y| + |η_max| + max |k · (v − G)|.
            let scale = com_ws.y.abs() + highest.abs() + height_reach(hull, &center_of_mass, &k);
            HeightFloor { k, h0: self.still_water_h0(&k, highest), slack: scale * T::default_epsilon() * T::lit(16.0) }
        });
        Ok(HeightSource::PerVertex { heights, floor: floor.filter(|f| f.h0.is_finite() && f.slack.is_finite()) })
    }

    /// The heights' constant in still water at `level`, `h₀ = (G_y − level) + k · (O − G)`,
    /// so that `h = h₀ + k · (v − O)` (`k = Rᵀ ŷ`).
    fn still_water_h0(&self, k: &Vector3<T>, level: T) -> T {
        (self.com_ws.y - level) + k.dot(&self.offset)
    }

    /// A body-frame wrench in the world: `(R F, R τ)`.
    fn to_world(&self, (force, torque): (Vector3<T>, Vector3<T>)) -> Wrench<T> {
        Wrench { force: self.rotation * force, torque: self.rotation * torque }
    }

    fn totals(&self, sums: &body_lanes::LaneTotals<T>) -> PassTotals<T> {
        PassTotals {
            pressure: sums.pressure,
            doubled_area: sums.doubled_area,
            waterline_length: sums.waterline_length,
            submerged_count: 0,
            waterline_count: 0,
        }
    }
}

/// [`compute_forces`] without the submerged triangles: the same forces (to rounding), with
/// every term the per-triangle ones included, computed in the body frame from the hull's
/// triangle blocks as [`compute_hydrostatics_without_pieces`] does; nothing is written to
/// `buffers.submerged` or `buffers.waterline` (the counts are zero).
///
/// The body's motion, the water's velocity and the wind are turned into the body frame
/// (`Rᵀ v`), the terms summed there, and every wrench turned back (`R F`, `R τ`): the
/// formulas do not depend on the frame. Buffers: `buffers.previous_flux` as in
/// [`compute_forces`] (the same history, so the two steps can be mixed on one body); in
/// water that is not still, `buffers.heights` (one per vertex); in water whose velocity is
/// not uniform, for the terms that read it, `buffers.water_velocities` and
/// `buffers.points_ws` (the vertices' world points). `buffers.points_rel` is neither read
/// nor written (it may be empty): the cut triangles' corners come from the blocks.
///
/// Errors as [`compute_forces`], and [`StepError::NoTriangleBlocks`] for a hull without
/// blocks.
#[allow(clippy::too_many_arguments)]
pub fn compute_forces_without_pieces<T: Real, W: WaterSurface<T> + ?Sized>(
    hull: &Hull<'_, T>,
    pose: &BodyPose<T>,
    motion: &BodyMotion<T>,
    water: &W,
    time: T,
    dt: T,
    fluid: &Fluid<T>,
    params: &HydrodynamicParams<T>,
    buffers: &mut StepBuffers<'_, T>,
) -> Result<WaterForces<T>, StepError> {
    check_force_inputs(hull, motion, dt, fluid, params, buffers.previous_flux.len())?;
    let n = hull.vertices().len();
    let frame = BodyFrame::new(hull, pose)?;
    let StepBuffers { points_ws, heights, water_velocities, previous_flux, .. } = buffers;
    // The water's velocity per vertex needs the vertices' world points and heights.
    let uniform_velocity = water.uniform_velocity();
    let velocity_per_vertex = params.needs_pass() && params.needs_water_velocity() && uniform_velocity.is_none();
    let heights = frame.heights(hull, pose, water, time, velocity_per_vertex, points_ws, heights)?;
    let relative_velocity = motion.linear_velocity - water.velocity(&frame.com_ws, time);
    let mut breakdown = ForceBreakdown::zero();
    let sums = if params.needs_pass() {
        let to_body = frame.rotation.transpose();
        let water_velocity = match (uniform_velocity, &heights) {
            (Some(u), _) => WaterVelocity::Uniform(to_body * u),
            (None, HeightSource::PerVertex { heights: per_vertex, .. }) if velocity_per_vertex => {
                check_len(BufferKind::WaterVelocities, water_velocities.len(), n)?;
                let velocities = &mut water_velocities[..n];
                water_velocities_of_wet_triangles(
                    hull.triangles(),
                    &points_ws[..n],
                    per_vertex,
                    water,
                    time,
                    velocities,
                )?;
                for u in velocities.iter_mut().filter(|u| u.x.is_finite()) {
                    *u = to_body * *u;
                }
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
        let mut pass = HydrodynamicPass::new(
            dt,
            body_motion,
            &body_params,
            hull.properties().area,
            previous_flux,
            // The cut triangles' corners come with their batches.
            &[],
            water_velocity,
            to_body * relative_velocity,
        );
        let sums = body_lanes::sum_blocks(hull, frame.blocks, &frame.offset, heights, &mut pass);
        let terms = pass.finish(fluid.density, relative_velocity.norm());
        set_pass_terms(&mut breakdown, terms.map(|w| frame.to_world((w.force, w.torque))));
        sums
    } else {
        body_lanes::sum_blocks(hull, frame.blocks, &frame.offset, heights, &mut ())
    };
    breakdown.hydrostatic = frame.to_world(sums.pressure.wrench(fluid.specific_weight()));
    breakdown.damping = hull_damping(hull, params, sums.doubled_area, relative_velocity, motion);
    finish(hull, frame.com_ws, &frame.totals(&sums), breakdown)
}

/// The whole step with the hydrodynamic forces: hydrostatics plus every term switched on in
/// `params` ([`crate::hydrodynamics`]), in one pass over the triangles.
///
/// `motion` is the body's velocity (world frame) and mass; `dt` (s) the step the slamming
/// history advances by. With slamming on, `buffers.previous_flux` (one entry per hull
/// triangle, NaN before the first step) carries the swept-volume rates from one step to the
/// next. With every term off this is [`compute_hydrostatics`], at the same speed.
///
/// Errors as [`compute_hydrostatics`], and on a non-finite motion, a bad `dt` or an invalid
/// coefficient.
#[allow(clippy::too_many_arguments)]
pub fn compute_forces<T: Real, W: WaterSurface<T> + ?Sized>(
    hull: &Hull<'_, T>,
    pose: &BodyPose<T>,
    motion: &BodyMotion<T>,
    water: &W,
    time: T,
    dt: T,
    fluid: &Fluid<T>,
    params: &HydrodynamicParams<T>,
    buffers: &mut StepBuffers<'_, T>,
) -> Result<WaterForces<T>, StepError> {
    check_force_inputs(hull, motion, dt, fluid, params, buffers.previous_flux.len())?;
    let com_ws = prepare_vertices(hull, pose, water, time, buffers)?;
    let relative_velocity = motion.linear_velocity - water.velocity(&com_ws, time);
    let mut breakdown = ForceBreakdown::zero();
    let totals = if params.needs_pass() {
        let water_velocity = match water.uniform_velocity() {
            Some(u) => WaterVelocity::Uniform(u),
            None if params.needs_water_velocity() => {
                let n = hull.vertices().len();
                check_len(BufferKind::WaterVelocities, buffers.water_velocities.len(), n)?;
                let velocities = &mut buffers.water_velocities[..n];
                water_velocities_of_wet_triangles(
                    hull.triangles(),
                    &buffers.points_ws[..n],
                    &buffers.heights[..n],
                    water,
                    time,
                    velocities,
                )?;
                WaterVelocity::PerVertex(velocities)
            }
            None => WaterVelocity::Uniform(Vector3::zeros()),
        };
        let mut pass = HydrodynamicPass::new(
            dt,
            *motion,
            params,
            hull.properties().area,
            buffers.previous_flux,
            buffers.points_rel,
            water_velocity,
            relative_velocity,
        );
        let totals = fused_pass(
            hull.triangles(),
            buffers.points_rel,
            buffers.heights,
            buffers.submerged,
            buffers.waterline,
            &mut pass,
        );
        set_pass_terms(&mut breakdown, pass.finish(fluid.density, relative_velocity.norm()));
        totals
    } else {
        fused_pass(hull.triangles(), buffers.points_rel, buffers.heights, buffers.submerged, buffers.waterline, &mut ())
    };
    let (force, torque) = totals.pressure.wrench(fluid.specific_weight());
    breakdown.hydrostatic = Wrench { force, torque };
    breakdown.damping = hull_damping(hull, params, totals.doubled_area, relative_velocity, motion);
    finish(hull, com_ws, &totals, breakdown)
}

/// The checks both force steps make before anything is written: the fluid, the
/// coefficients, the motion, `dt`, and the slamming history's length.
fn check_force_inputs<T: Real>(
    hull: &Hull<'_, T>,
    motion: &BodyMotion<T>,
    dt: T,
    fluid: &Fluid<T>,
    params: &HydrodynamicParams<T>,
    previous_flux_len: usize,
) -> Result<(), StepError> {
    fluid.validate()?;
    params.validate()?;
    if !motion.is_valid() {
        return Err(StepError::NonFiniteMotion);
    }
    if !(dt.is_finite() && dt > T::zero()) {
        return Err(StepError::InvalidTimeStep);
    }
    if params.slamming.is_some() {
        check_len(BufferKind::PreviousFlux, previous_flux_len, hull.triangles().len())?;
    }
    Ok(())
}

/// The per-triangle terms' wrenches, in [`HydrodynamicPass::finish`]'s order, into `breakdown`.
fn set_pass_terms<T: Real>(breakdown: &mut ForceBreakdown<T>, terms: [Wrench<T>; 5]) {
    [breakdown.viscous, breakdown.pressure_drag, breakdown.suction, breakdown.slamming, breakdown.air] = terms;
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

/// The water's velocity at the vertices of the triangles with a vertex under water (the only
/// ones that have pieces, so the only ones the pass reads); the other entries are left NaN.
/// Dry triangles are about half of a floating hull, and in waves the velocity (a sine, a
/// cosine and an exponential per component) is most of the hydrodynamic cost.
fn water_velocities_of_wet_triangles<T: Real, W: WaterSurface<T> + ?Sized>(
    triangles: &[[u32; 3]],
    points_ws: &[Point3<T>],
    heights: &[T],
    water: &W,
    time: T,
    velocities: &mut [Vector3<T>],
) -> Result<(), StepError> {
    let unneeded = Vector3::repeat(T::lit(f64::NAN));
    velocities.fill(unneeded);
    for tri in triangles {
        let [i, j, k] = tri.map(|v| v as usize);
        if heights[i] < T::zero() || heights[j] < T::zero() || heights[k] < T::zero() {
            for v in [i, j, k] {
                velocities[v] = Vector3::zeros();
            }
        }
    }
    for (vertex, u) in velocities.iter_mut().enumerate() {
        if !u.x.is_finite() {
            continue;
        }
        *u = water.velocity_at(&points_ws[vertex], heights[vertex], time);
        if !u.iter().all(|c| c.is_finite()) {
            return Err(StepError::NonFiniteWaterVelocity { vertex });
        }
    }
    Ok(())
}

fn finish<T: Real>(
    hull: &Hull<'_, T>,
    com_ws: Point3<T>,
    totals: &PassTotals<T>,
    breakdown: ForceBreakdown<T>,
) -> Result<WaterForces<T>, StepError> {
    let wetted_area = totals.doubled_area * T::lit(0.5);
    let total = breakdown.total();
    let finite = breakdown.kinds().iter().all(|(_, w)| all_finite(w))
        && all_finite(&total)
        && wetted_area.is_finite()
        && totals.waterline_length.is_finite();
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
        waterline_length: totals.waterline_length,
        submerged_count: totals.submerged_count,
        waterline_count: totals.waterline_count,
    })
}

/// Owned step buffers sized for one hull, with the counts of the last step.
#[cfg(feature = "alloc")]
#[derive(Clone, Debug)]
pub struct Scratch<T: nalgebra::Scalar> {
    points_ws: alloc::vec::Vec<Point3<T>>,
    points_rel: alloc::vec::Vec<Vector3<T>>,
    heights: alloc::vec::Vec<T>,
    water_velocities: alloc::vec::Vec<Vector3<T>>,
    submerged: alloc::vec::Vec<SubmergedTriangle<T>>,
    waterline: alloc::vec::Vec<WaterlineSegment<T>>,
    previous_flux: alloc::vec::Vec<T>,
    counts: (usize, usize),
}

#[cfg(feature = "alloc")]
impl<T: Real> Scratch<T> {
    /// Buffers for `hull` (allocated once, here).
    pub fn new(hull: &Hull<'_, T>) -> Self {
        let v = hull.vertices().len();
        Self {
            points_ws: alloc::vec![Point3::origin(); v],
            points_rel: alloc::vec![Vector3::zeros(); v],
            heights: alloc::vec![T::zero(); v],
            water_velocities: alloc::vec![Vector3::zeros(); v],
            submerged: alloc::vec![SubmergedTriangle::default(); hull.submerged_capacity()],
            waterline: alloc::vec![WaterlineSegment::default(); hull.waterline_capacity()],
            previous_flux: alloc::vec![T::lit(f64::NAN); hull.triangles().len()],
            counts: (0, 0),
        }
    }

    /// The buffers as the kernel functions take them.
    pub fn buffers(&mut self) -> StepBuffers<'_, T> {
        StepBuffers {
            points_ws: &mut self.points_ws,
            points_rel: &mut self.points_rel,
            heights: &mut self.heights,
            water_velocities: &mut self.water_velocities,
            submerged: &mut self.submerged,
            waterline: &mut self.waterline,
            previous_flux: &mut self.previous_flux,
        }
    }

    /// Forgets the slamming history (after a teleport or a reset), so that the next step
    /// only records.
    pub fn reset_history(&mut self) {
        self.previous_flux.fill(T::lit(f64::NAN));
    }

    /// [`compute_forces`] into these buffers, keeping the slamming history here.
    #[allow(clippy::too_many_arguments)]
    pub fn compute_forces<W: WaterSurface<T> + ?Sized>(
        &mut self,
        hull: &Hull<'_, T>,
        pose: &BodyPose<T>,
        motion: &BodyMotion<T>,
        water: &W,
        time: T,
        dt: T,
        fluid: &Fluid<T>,
        params: &HydrodynamicParams<T>,
    ) -> Result<WaterForces<T>, StepError> {
        self.counts = (0, 0);
        let result = compute_forces(hull, pose, motion, water, time, dt, fluid, params, &mut self.buffers())?;
        self.counts = (result.submerged_count, result.waterline_count);
        Ok(result)
    }

    /// [`compute_hydrostatics`] into these buffers; afterwards [`Scratch::submerged`] and
    /// [`Scratch::waterline`] hold that step's pieces (empty after an error).
    pub fn compute_hydrostatics<W: WaterSurface<T> + ?Sized>(
        &mut self,
        hull: &Hull<'_, T>,
        pose: &BodyPose<T>,
        water: &W,
        time: T,
        fluid: &Fluid<T>,
    ) -> Result<WaterForces<T>, StepError> {
        self.counts = (0, 0);
        let result = compute_hydrostatics(hull, pose, water, time, fluid, &mut self.buffers())?;
        self.counts = (result.submerged_count, result.waterline_count);
        Ok(result)
    }

    /// [`compute_hydrostatics_without_pieces`] with these buffers: the wrench, wetted area and
    /// waterline length without the pieces ([`Scratch::submerged`] and
    /// [`Scratch::waterline`] are empty afterwards; in still water [`Scratch::heights`]
    /// is not updated).
    pub fn compute_hydrostatics_without_pieces<W: WaterSurface<T> + ?Sized>(
        &mut self,
        hull: &Hull<'_, T>,
        pose: &BodyPose<T>,
        water: &W,
        time: T,
        fluid: &Fluid<T>,
    ) -> Result<WaterForces<T>, StepError> {
        self.counts = (0, 0);
        compute_hydrostatics_without_pieces(hull, pose, water, time, fluid, &mut self.buffers())
    }

    /// [`compute_forces_without_pieces`] with these buffers, keeping the slamming history
    /// here (the same history as [`Scratch::compute_forces`]'s); [`Scratch::submerged`] and
    /// [`Scratch::waterline`] are empty afterwards.
    #[allow(clippy::too_many_arguments)]
    pub fn compute_forces_without_pieces<W: WaterSurface<T> + ?Sized>(
        &mut self,
        hull: &Hull<'_, T>,
        pose: &BodyPose<T>,
        motion: &BodyMotion<T>,
        water: &W,
        time: T,
        dt: T,
        fluid: &Fluid<T>,
        params: &HydrodynamicParams<T>,
    ) -> Result<WaterForces<T>, StepError> {
        self.counts = (0, 0);
        compute_forces_without_pieces(hull, pose, motion, water, time, dt, fluid, params, &mut self.buffers())
    }

    /// The last step's submerged triangles.
    pub fn submerged(&self) -> &[SubmergedTriangle<T>] {
        &self.submerged[..self.counts.0]
    }

    /// The last step's waterline segments.
    pub fn waterline(&self) -> &[WaterlineSegment<T>] {
        &self.waterline[..self.counts.1]
    }

    /// The last step's vertex heights above the water, m.
    pub fn heights(&self) -> &[T] {
        &self.heights
    }
}
