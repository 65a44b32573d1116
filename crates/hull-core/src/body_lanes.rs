//! The steps without submerged triangles: the hull's triangles kept in the body frame in
//! structure-of-arrays blocks, and the forces summed there.
//!
//! [`compute_hydrostatics`](crate::compute_hydrostatics) writes every submerged piece out,
//! in the world orientation, for drawing and for the hydrodynamic terms; for that it
//! transforms every vertex and gathers every submerged triangle's corners. When only the
//! force, the torque, the wetted area and the waterline length are wanted (a game body
//! with hydrostatics and damping, a batch of poses), most of that work can go:
//!
//! - The depth below still water is linear in the body-frame position: with
//!   `k = Rᵀ ŷ` (the world's up in the body frame), `h(v) = (G_y − η) + k · (v − G)`. Three
//!   multiply-adds per corner give the heights; no vertex is transformed.
//! - The pressure integrals of [`crate::hydrostatics`] hold in any orthonormal frame, so
//!   the triangles submerged whole (most of the wet ones) are summed in the body frame,
//!   from corners and doubled area vectors `c = (b − a) × (c − a)` stored once, as
//!   [`TriangleBlock`]s of eight triangles, and the sums are rotated to the world once:
//!   `S_F,w = R S_F`, `S_τ,w = R (S_τ + 4 (O − G) × S_F)` (moving the torque from the
//!   blocks' origin `O` to the centre of mass; `4 S_F` because `F = −ρg S_F / 6` and
//!   `τ = −ρg S_τ / 24`).
//! - Better still, the sums of a triangle submerged whole are linear in `h₀` and `k`
//!   (`BlockIntegrals`), so a block's sums are stored with it; a block whose box lies under
//!   water (its heights are within `h₀ + k · centre ± Σ |kᵢ| halfᵢ`) adds them, 25 numbers,
//!   and a block whose box lies above is skipped. Only the blocks the surface crosses go
//!   through the lanes.
//! - The few triangles the surface crosses are cut as in the full step ([`cut_triangle`]),
//!   in the body frame relative to the centre of mass, and their pieces summed in lanes.
//! - With the hydrodynamic terms ([`compute_forces_without_pieces`](crate::compute_forces_without_pieces)),
//!   the same pass hands each block's whole triangles, the cut pieces and the dry triangles to
//!   the terms' pass, all in the body frame: the body's and the water's velocities and the
//!   wind are turned into it, and every wrench back; the formulas do not depend on the frame.
//!
//! In other water the heights come from one query per vertex, as in the full step, and are
//! gathered per triangle. The blocks' origin `O` is the hull's centroid
//! ([`HullProperties::centroid`](crate::HullProperties::centroid)), so that a mesh modelled
//! far from its own origin keeps its precision.

use nalgebra::{Point3, Vector3};

use crate::Real;
use crate::clip::{SubmergedTriangle, TriangleCut, check_len, cut_triangle};
use crate::error::{BufferKind, StepError};
use crate::hull::Hull;
use crate::hydrostatics::{CutTriangle, LANES, LaneEntry, LaneKind, PressureSums, SubmergedLanes, sum_lanes};
use crate::step::{PassVisitor, flush};

/// Eight hull triangles in the body frame, relative to the hull's centroid `O`, one
/// array per coordinate: the layout the step without pieces reads as vector code. Built once
/// with the hull ([`Hull::with_lanes`], [`OwnedHull`](crate::OwnedHull)); the lanes past
/// the last triangle are zero (no area, so they add nothing).
///
/// The triangles are stored in the Z-order (Morton order) of their centroids, not the
/// mesh's order, so that the eight of a block are neighbours: at any pose most blocks are
/// then under water or out of it as a whole, whatever order the mesh came in (a ship's
/// strips from keel to deck would otherwise put the waterline in every block). The key's
/// cells are flatter than wide (the vertical axis is split three more times), since an
/// upright body's waterline is nearly level in its frame. Each lane keeps its triangle's
/// index in the mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleBlock<T> {
    /// The box around the block's corners: centre (x, y, z) and half extents, m.
    pub(crate) bounds: [T; 6],
    /// The block's pressure integrals as linear forms of the still-water heights (see
    /// [`BlockIntegrals`]).
    pub(crate) integrals: BlockIntegrals<T>,
    /// Corner coordinates `[a_x, a_y, a_z, b_x, …, c_z]` relative to `O`, m.
    pub(crate) corners: [[T; LANES]; 9],
    /// Doubled area vectors `c = (b − a) × (c − a)` (x, y, z), m², and their norms `|c|`.
    pub(crate) area_vectors: [[T; LANES]; 4],
    /// The corners' vertex indices (for heights from a water query).
    pub(crate) vertices: [[u32; LANES]; 3],
    /// Each lane's triangle index in the mesh (its slamming history, its pieces' source).
    pub(crate) triangles: [u32; LANES],
}

/// The pressure sums of a block submerged whole, as linear forms in the heights' constants.
///
/// With the corner heights linear, `h(x) = h₀ + k · x`, a triangle's depths are
/// `dᵢ = −h₀ − k · xᵢ`, and its sums (see [`PressureSums`]) are linear in `h₀` and `k`:
/// with `s = x₁ + x₂ + x₃`, `u = s × c`, `vᵢ = xᵢ × c`,
///
/// - `S_F = c Σd = −3 h₀ c − (c sᵀ) k`;
/// - `S_τ = M × c = Σd u + Σ dᵢ vᵢ = −4 h₀ u − (u sᵀ + Σ vᵢ xᵢᵀ) k` (as `Σ vᵢ = u`).
///
/// Summed over the block's triangles once, at construction: a block that is under water as
/// a whole then costs 25 additions per step, not a pass over its eight lanes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BlockIntegrals<T> {
    /// `Σ c`, m².
    pub(crate) c: [T; 3],
    /// `Σ c sᵀ`, m³, row-major.
    pub(crate) cs: [T; 9],
    /// `Σ u`, m³.
    pub(crate) u: [T; 3],
    /// `Σ (u sᵀ + Σᵢ vᵢ xᵢᵀ)`, m⁴, row-major.
    pub(crate) q: [T; 9],
    /// `Σ |c|`, m².
    pub(crate) doubled_area: T,
}

impl<T: Real> BlockIntegrals<T> {
    fn zero() -> Self {
        let zero = T::zero();
        Self { c: [zero; 3], cs: [zero; 9], u: [zero; 3], q: [zero; 9], doubled_area: zero }
    }

    #[inline(always)]
    fn add(&mut self, other: &Self) {
        // Array by array: a chain of iterators over the four costs more than the 25 additions.
        fn add_to<T: Real, const N: usize>(a: &mut [T; N], b: &[T; N]) {
            for (a, b) in a.iter_mut().zip(b) {
                *a += *b;
            }
        }
        add_to(&mut self.c, &other.c);
        add_to(&mut self.cs, &other.cs);
        add_to(&mut self.u, &other.u);
        add_to(&mut self.q, &other.q);
        self.doubled_area += other.doubled_area;
    }

    /// The integrals of one triangle with corners `x` (relative to `O`).
    fn of_triangle(x: &[Vector3<T>; 3]) -> Self {
        let c = (x[1] - x[0]).cross(&(x[2] - x[0]));
        let s = x[0] + x[1] + x[2];
        let u = s.cross(&c);
        let mut q = u * s.transpose();
        for xi in x {
            q += xi.cross(&c) * xi.transpose();
        }
        let cs = c * s.transpose();
        Self {
            c: [c.x, c.y, c.z],
            cs: core::array::from_fn(|i| cs[(i / 3, i % 3)]),
            u: [u.x, u.y, u.z],
            q: core::array::from_fn(|i| q[(i / 3, i % 3)]),
            doubled_area: c.norm(),
        }
    }

    /// The pressure sums `(S_F, S_τ about O)` for heights `h₀ + k · x`.
    fn sums(&self, k: &Vector3<T>, h0: T) -> (Vector3<T>, Vector3<T>) {
        let m = |a: &[T; 9]| nalgebra::Matrix3::from_row_slice(a);
        let force = Vector3::from(self.c) * (T::lit(-3.0) * h0) - m(&self.cs) * k;
        let torque = Vector3::from(self.u) * (T::lit(-4.0) * h0) - m(&self.q) * k;
        (force, torque)
    }
}

impl<T: Real> TriangleBlock<T> {
    /// A block of zero-area triangles at vertex 0.
    pub fn empty() -> Self {
        let zero = [T::zero(); LANES];
        Self {
            corners: [zero; 9],
            area_vectors: [zero; 4],
            vertices: [[0; LANES]; 3],
            triangles: [0; LANES],
            bounds: [T::zero(); 6],
            integrals: BlockIntegrals::zero(),
        }
    }
}

impl<T: Real> Default for TriangleBlock<T> {
    fn default() -> Self {
        Self::empty()
    }
}

/// Blocks for `triangle_count` triangles: `⌈n / LANES⌉`.
#[inline]
pub fn block_count(triangle_count: usize) -> usize {
    triangle_count.div_ceil(LANES)
}

/// Fills `blocks` (exactly [`block_count`] long) from the mesh, relative to `origin`, in
/// the Z-order of the triangles' centroids, ties broken by mesh index (so the order is
/// unique: [`fill_blocks_sorted`] gives the same blocks). A heapsort in place: no
/// allocation, `O(n log n)` with the keys recomputed at each comparison.
pub(crate) fn fill_blocks<T: Real>(
    vertices: &[Point3<T>],
    triangles: &[[u32; 3]],
    origin: &Point3<T>,
    blocks: &mut [TriangleBlock<T>],
) {
    blocks.fill(TriangleBlock::empty());
    for (t, tri) in triangles.iter().enumerate() {
        write_lane(&mut blocks[t / LANES], t % LANES, vertices, origin, tri, t);
    }
    let n = triangles.len();
    let (lo, hi) = centered_bounds(vertices, origin);
    let key = |blocks: &[TriangleBlock<T>], p: usize| {
        let (block, l) = (&blocks[p / LANES], p % LANES);
        let c = &block.corners;
        let corners = [0, 1, 2].map(|k| Vector3::new(c[3 * k][l], c[3 * k + 1][l], c[3 * k + 2][l]));
        (morton_key(&centroid(&corners), &lo, &hi), block.triangles[l])
    };
    let sift_down = |blocks: &mut [TriangleBlock<T>], mut root: usize, end: usize| loop {
        let mut child = 2 * root + 1;
        if child >= end {
            break;
        }
        if child + 1 < end && key(blocks, child + 1) > key(blocks, child) {
            child += 1;
        }
        if key(blocks, root) >= key(blocks, child) {
            break;
        }
        swap_lanes(blocks, root, child);
        root = child;
    };
    for start in (0..n / 2).rev() {
        sift_down(blocks, start, n);
    }
    for end in (1..n).rev() {
        swap_lanes(blocks, 0, end);
        sift_down(blocks, 0, end);
    }
    finish_blocks(blocks, n);
}

/// Each block's box and integrals, over its first `min(8, n − 8b)` lanes.
fn finish_blocks<T: Real>(blocks: &mut [TriangleBlock<T>], n: usize) {
    for (b, block) in blocks.iter_mut().enumerate() {
        let lanes = LANES.min(n.saturating_sub(b * LANES));
        let (mut lo, mut hi) = (
            Vector3::repeat(T::max_value().unwrap_or(T::zero())),
            Vector3::repeat(T::min_value().unwrap_or(T::zero())),
        );
        let mut integrals = BlockIntegrals::zero();
        for l in 0..lanes {
            let c = &block.corners;
            let x = [0, 1, 2].map(|k| Vector3::new(c[3 * k][l], c[3 * k + 1][l], c[3 * k + 2][l]));
            for xi in &x {
                lo = lo.inf(xi);
                hi = hi.sup(xi);
            }
            integrals.add(&BlockIntegrals::of_triangle(&x));
        }
        let half = T::lit(0.5);
        let (center, extent) = ((lo + hi) * half, (hi - lo) * half);
        block.bounds = [center.x, center.y, center.z, extent.x, extent.y, extent.z];
        block.integrals = integrals;
    }
}

/// [`fill_blocks`] with a list of keys: the same blocks, sorted once (`OwnedHull`).
#[cfg(feature = "alloc")]
pub(crate) fn fill_blocks_sorted<T: Real>(
    vertices: &[Point3<T>],
    triangles: &[[u32; 3]],
    origin: &Point3<T>,
    blocks: &mut [TriangleBlock<T>],
) {
    let (lo, hi) = centered_bounds(vertices, origin);
    let mut order: alloc::vec::Vec<(u64, u32)> = triangles
        .iter()
        .enumerate()
        .map(|(t, tri)| {
            let corners = tri.map(|k| vertices[k as usize] - origin);
            (morton_key(&centroid(&corners), &lo, &hi), t as u32)
        })
        .collect();
    order.sort_unstable();
    blocks.fill(TriangleBlock::empty());
    for (p, &(_, t)) in order.iter().enumerate() {
        let t = t as usize;
        write_lane(&mut blocks[p / LANES], p % LANES, vertices, origin, &triangles[t], t);
    }
    finish_blocks(blocks, triangles.len());
}

/// The bounding box of the vertices relative to `origin`, in f64.
fn centered_bounds<T: Real>(vertices: &[Point3<T>], origin: &Point3<T>) -> (Vector3<f64>, Vector3<f64>) {
    vertices.iter().fold((Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)), |(lo, hi), v| {
        let v = (v - origin).map(|c| c.to_f64());
        (lo.inf(&v), hi.sup(&v))
    })
}

/// The centroid of three corners, in f64 (the sort key's point).
fn centroid<T: Real>(corners: &[Vector3<T>; 3]) -> Vector3<f64> {
    Vector3::from_fn(|axis, _| {
        (corners[0][axis].to_f64() + corners[1][axis].to_f64() + corners[2][axis].to_f64()) / 3.0
    })
}

/// How many more levels of subdivision the vertical (y) axis gets than x and z in the sort
/// key. A floating body is upright most of the time, so in its own frame the waterline is
/// nearly level: cells flatter than they are wide put fewer blocks across it. Measured when
/// it was set (seventh session, `scripts/bench-guard`): the fleet of 1 498-triangle Wigley
/// hulls at rest took 209 instructions per triangle with 0, 197 with 1, 189 with 2, 180
/// with 3 and 179 with 4 or more; the heeled sphere's every-force step stayed at 138 up to
/// 3 and grew from 4 on (5: 145, 10: 185).
const VERTICAL_REFINEMENT: u32 = 3;

/// The Z-order key of a point in the box `[lo, hi]`, interleaved: 21 bits for y, 21 −
/// [`VERTICAL_REFINEMENT`] for x and z (so the key's first levels split y alone).
fn morton_key(p: &Vector3<f64>, lo: &Vector3<f64>, hi: &Vector3<f64>) -> u64 {
    let mut key = 0u64;
    for axis in 0..3 {
        let bits = if axis == 1 { 21 } else { 21 - VERTICAL_REFINEMENT };
        let scale = f64::from((1u32 << bits) - 1);
        let span = hi[axis] - lo[axis];
        let unit = if span > 0.0 { ((p[axis] - lo[axis]) / span).clamp(0.0, 1.0) } else { 0.0 };
        key |= spread_bits((unit * scale) as u64) << axis;
    }
    key
}

/// The low 21 bits of `x`, two zero bits between each (`…b₂b₁b₀` → `…b₂00b₁00b₀`).
fn spread_bits(x: u64) -> u64 {
    let mut x = x & 0x1f_ffff;
    x = (x | x << 32) & 0x001f_0000_0000_ffff;
    x = (x | x << 16) & 0x001f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    (x | x << 2) & 0x1249_2492_4924_9249
}

/// Swaps two lanes (positions `block · LANES + lane`) of the blocks, every field.
fn swap_lanes<T: Real>(blocks: &mut [TriangleBlock<T>], a: usize, b: usize) {
    let (ba, la, bb, lb) = (a / LANES, a % LANES, b / LANES, b % LANES);
    let read = |blocks: &[TriangleBlock<T>], bi: usize, l: usize| {
        let block = &blocks[bi];
        (
            block.corners.map(|c| c[l]),
            block.area_vectors.map(|c| c[l]),
            block.vertices.map(|c| c[l]),
            block.triangles[l],
        )
    };
    let write = |blocks: &mut [TriangleBlock<T>], bi: usize, l: usize, lane: ([T; 9], [T; 4], [u32; 3], u32)| {
        let block = &mut blocks[bi];
        for (out, value) in block.corners.iter_mut().zip(lane.0) {
            out[l] = value;
        }
        for (out, value) in block.area_vectors.iter_mut().zip(lane.1) {
            out[l] = value;
        }
        for (out, value) in block.vertices.iter_mut().zip(lane.2) {
            out[l] = value;
        }
        block.triangles[l] = lane.3;
    };
    let (lane_a, lane_b) = (read(blocks, ba, la), read(blocks, bb, lb));
    write(blocks, ba, la, lane_b);
    write(blocks, bb, lb, lane_a);
}

/// Writes mesh triangle `t` (`tri`) into lane `l` of `block`, relative to `origin`.
fn write_lane<T: Real>(
    block: &mut TriangleBlock<T>,
    l: usize,
    vertices: &[Point3<T>],
    origin: &Point3<T>,
    tri: &[u32; 3],
    t: usize,
) {
    let p = tri.map(|k| vertices[k as usize] - origin);
    for (corner, point) in p.iter().enumerate() {
        for axis in 0..3 {
            block.corners[3 * corner + axis][l] = point[axis];
        }
        block.vertices[corner][l] = tri[corner];
    }
    let c = (p[1] - p[0]).cross(&(p[2] - p[0]));
    for axis in 0..3 {
        block.area_vectors[axis][l] = c[axis];
    }
    block.area_vectors[3][l] = c.norm();
    block.triangles[l] = t as u32;
}

/// Where the pass without pieces takes the corner heights from.
pub(crate) enum HeightSource<'a, T> {
    /// Still water: `h = h₀ + k · v` from the block's corners (`v` relative to `O`).
    Linear { k: Vector3<T>, h0: T },
    /// One height per vertex, already computed (`h = y − η`, m), and a floor under them when
    /// the water's highest elevation is known.
    PerVertex { heights: &'a [T], floor: Option<HeightFloor<T>> },
}

/// A plane under every vertex height: `h ≥ h₀ + k · v − slack` at each vertex `v` (relative
/// to `O`), with `h₀ = (G_y − η_max) + k · (O − G)`: the heights the body would have in
/// still water at the water's highest elevation, less their rounding.
#[derive(Clone, Copy)]
pub(crate) struct HeightFloor<T> {
    pub(crate) k: Vector3<T>,
    pub(crate) h0: T,
    pub(crate) slack: T,
}

/// The still-water heights `h₀ + k · v` over a block's box lie within `h_c ± r`; returns
/// `(h_c, r, margin)`, the margin covering their rounding (so that a block whose corners are
/// within rounding of the surface stays on the exact lane path).
#[inline(always)]
fn box_heights<T: Real>(bounds: &[T; 6], k: &Vector3<T>, h0: T) -> (T, T, T) {
    let [cx, cy, cz, ex, ey, ez] = *bounds;
    let hc = h0 + k.x * cx + k.y * cy + k.z * cz;
    let r = k.x.abs() * ex + k.y.abs() * ey + k.z.abs() * ez;
    (hc, r, (hc.abs() + r) * T::default_epsilon() * T::lit(16.0))
}

/// What the pass without pieces sums, in the body frame about the centre of mass.
pub(crate) struct LaneTotals<T: Real> {
    /// Pressure sums `S_F`, `S_τ` (body frame, about G).
    pub(crate) pressure: PressureSums<T>,
    /// `Σ |c|` over the submerged pieces, m² (twice the wetted area).
    pub(crate) doubled_area: T,
    /// `Σ |segment|`, m.
    pub(crate) waterline_length: T,
}

/// The pass: for each block, in still water first its box (a block under water as a whole
/// adds its [`BlockIntegrals`], a dry one nothing); otherwise the three corner heights, the
/// pressure sums of the triangles submerged whole (in lanes, masked) and a cut of the others
/// that touch the water. A visitor that takes them (the hydrodynamic terms) gets the whole
/// triangles of each block as one batch, the cut pieces in batches of [`LANES`] and the dry
/// triangles of each block at once, all in the body frame relative to the centre of mass.
///
/// `offset = O − G` (body frame), from the centre of mass to the blocks' origin.
pub(crate) fn sum_blocks<T: Real, V: PassVisitor<T>>(
    hull: &Hull<'_, T>,
    blocks: &[TriangleBlock<T>],
    offset: &Vector3<T>,
    heights: HeightSource<'_, T>,
    visitor: &mut V,
) -> LaneTotals<T> {
    let zero = T::zero();
    let triangle_count = hull.triangles().len();
    // S_F (x, y, z), S_τ (x, y, z) about O and Σ |c| of the triangles submerged whole, by lane.
    let mut whole_sums = [[zero; LANES]; 7];
    // The cut pieces, summed here and handed to the visitor.
    let mut cut_lanes = SubmergedLanes::new();
    let mut cut_entries = [LaneEntry::EMPTY; LANES];
    let mut cut_triangles = [CutTriangle::of_corners([Vector3::zeros(); 3]); LANES];
    let mut waterline_length = zero;
    // The blocks under water as a whole, in still water: their integrals (applied once at
    // the end), no pass over their lanes.
    let mut whole_blocks = BlockIntegrals::zero();
    // One for the lanes that hold a triangle: all of them but the last block's tail (built
    // once here: per block, the compiler built the array lane by lane).
    let every_lane = [T::one(); LANES];
    let mut last_lanes = [zero; LANES];
    last_lanes[..(triangle_count - 1) % LANES + 1].fill(T::one());
    for (b, block) in blocks.iter().enumerate() {
        let first = b * LANES;
        let lanes_here = LANES.min(triangle_count - first);
        let valid = if lanes_here == LANES { &every_lane } else { &last_lanes };
        if let HeightSource::PerVertex { floor: Some(floor), .. } = heights {
            // Above the water's highest elevation as a whole: dry, whatever the water does.
            let (hc, r, margin) = box_heights(&block.bounds, &floor.k, floor.h0);
            if hc - r > margin + floor.slack {
                if V::VISITS_DRY {
                    visitor.dry_lanes(block, offset, valid);
                }
                continue;
            }
        }
        if let HeightSource::Linear { k, h0 } = heights {
            let (hc, r, margin) = box_heights(&block.bounds, &k, h0);
            if hc + r < -margin {
                whole_blocks.add(&block.integrals);
                if V::SUMS_PIECES {
                    hand_over_whole(block, valid, offset, visitor);
                }
                continue;
            }
            if hc - r > margin {
                if V::VISITS_DRY {
                    visitor.dry_lanes(block, offset, valid);
                }
                continue;
            }
        }
        let mut h = [[zero; LANES]; 3];
        match heights {
            HeightSource::Linear { k, h0 } => linear_heights(&block.corners, &k, h0, &mut h),
            HeightSource::PerVertex { heights: per_vertex, .. } => {
                // In range: the hull validated its indices, and the lanes past the last
                // triangle point at vertex 0.
                for (corner, indices) in block.vertices.iter().enumerate() {
                    for l in 0..LANES {
                        h[corner][l] = per_vertex[indices[l] as usize];
                    }
                }
                // No corner under water: a dry block, skipped as in still water (the waves'
                // bounds above catch only the blocks above the highest crest).
                let mut wet = [0u32; LANES];
                for corner in &h {
                    for l in 0..LANES {
                        wet[l] |= (corner[l] < zero) as u32;
                    }
                }
                if wet.iter().fold(0, |a, &w| a | w) == 0 {
                    if V::VISITS_DRY {
                        visitor.dry_lanes(block, offset, valid);
                    }
                    continue;
                }
            }
        }
        let mut masks = LaneMasks { whole: [zero; LANES], dry: [zero; LANES] };
        let with_masks = V::SUMS_PIECES || V::VISITS_DRY;
        let crossed = match with_masks {
            true => sum_whole::<T, true>(&block.corners, &block.area_vectors, &h, valid, &mut whole_sums, &mut masks),
            false => sum_whole::<T, false>(&block.corners, &block.area_vectors, &h, valid, &mut whole_sums, &mut masks),
        };
        if V::SUMS_PIECES {
            hand_over_whole(block, &masks.whole, offset, visitor);
        }
        if V::VISITS_DRY {
            visitor.dry_lanes(block, offset, &masks.dry);
        }
        if crossed.iter().fold(0, |a, &c| a | c) == 0 {
            continue;
        }
        for l in (0..lanes_here).filter(|&l| crossed[l] != 0) {
            let t = block.triangles[l] as usize;
            let corner = |i: usize| {
                let c = &block.corners;
                Vector3::new(c[3 * i][l], c[3 * i + 1][l], c[3 * i + 2][l]) + offset
            };
            let vertices = [0, 1, 2].map(|c| block.vertices[c][l] as usize);
            let corners = [corner(0), corner(1), corner(2)];
            let [cx, cy, cz, norm] = &block.area_vectors;
            let cut =
                CutTriangle { corners, doubled_area: Vector3::new(cx[l], cy[l], cz[l]), doubled_area_norm: norm[l] };
            let mut push = |piece: &SubmergedTriangle<T>, kind: LaneKind| {
                let slot = cut_lanes.len % LANES;
                cut_entries[slot] = LaneEntry { triangle: t, vertices, kind };
                if V::SUMS_PIECES {
                    cut_triangles[slot] = cut;
                }
                cut_lanes.push(&piece.points, piece.depths);
                if cut_lanes.len == LANES {
                    flush(&mut cut_lanes, &cut_entries, Some(&cut_triangles), visitor);
                }
            };
            match cut_triangle(corners, [h[0][l], h[1][l], h[2][l]], t as u32) {
                TriangleCut::Dry => {}
                // Two corners under water and the third exactly on the surface.
                TriangleCut::Submerged(piece) => push(&piece, LaneKind::LastPiece),
                TriangleCut::OneBelow { piece, waterline } => {
                    push(&piece, LaneKind::LastPiece);
                    waterline_length += waterline.length();
                }
                TriangleCut::TwoBelow { pieces, waterline } => {
                    push(&pieces[0], LaneKind::Piece);
                    push(&pieces[1], LaneKind::LastPiece);
                    waterline_length += waterline.length();
                }
            }
        }
    }
    if cut_lanes.len > 0 {
        flush(&mut cut_lanes, &cut_entries, Some(&cut_triangles), visitor);
    }
    let (cut, cut_area) = cut_lanes.totals();
    let sum = sum_lanes::<T>;
    let [fx, fy, fz, tx, ty, tz, doubled_area] = &whole_sums;
    let (mut force, mut torque_about_origin) =
        (Vector3::new(sum(fx), sum(fy), sum(fz)), Vector3::new(sum(tx), sum(ty), sum(tz)));
    if let HeightSource::Linear { k, h0 } = heights {
        let (f, t) = whole_blocks.sums(&k, h0);
        force += f;
        torque_about_origin += t;
    }
    // About G instead of O: τ_G = τ_O + (O − G) × F, with F ∝ S_F / 6 and τ ∝ S_τ / 24.
    let torque = torque_about_origin + offset.cross(&force) * T::lit(4.0);
    LaneTotals {
        pressure: PressureSums::from_parts(force, torque).merged(&cut),
        doubled_area: sum(doubled_area) + whole_blocks.doubled_area + cut_area,
        waterline_length,
    }
}

/// Hands the block's lanes with `whole[l] = 1` (zero elsewhere), triangles submerged whole,
/// to the visitor, if there are any.
#[inline(always)]
fn hand_over_whole<T: Real, V: PassVisitor<T>>(
    block: &TriangleBlock<T>,
    whole: &[T; LANES],
    offset: &Vector3<T>,
    visitor: &mut V,
) {
    if whole.iter().fold(T::zero(), |a, &m| a + m) > T::zero() {
        visitor.whole_lanes(block, offset, whole);
    }
}

/// Which lanes of a block are submerged whole and which are dry (one, zero elsewhere),
/// for the visitor.
struct LaneMasks<T> {
    whole: [T; LANES],
    dry: [T; LANES],
}

/// Corner heights `h = h₀ + k · v` of a block in still water.
#[inline(always)]
fn linear_heights<T: Real>(corners: &[[T; LANES]; 9], k: &Vector3<T>, h0: T, h: &mut [[T; LANES]; 3]) {
    // Scalars, not a `Vector3`: with those the compiler vectorises across x, y, z, with a
    // shuffle per operation, instead of across the lanes.
    let (kx, ky, kz) = (k.x, k.y, k.z);
    for (corner, heights) in h.iter_mut().enumerate() {
        let [x, y, z] = [&corners[3 * corner], &corners[3 * corner + 1], &corners[3 * corner + 2]];
        for l in 0..LANES {
            heights[l] = h0 + kx * x[l] + ky * y[l] + kz * z[l];
        }
    }
}

/// Adds the pressure sums of the block's triangles submerged whole to `sums` (`S_F`, `S_τ`
/// and `Σ |c|` by lane, the formulas of [`PressureSums::add`]); returns which lanes the
/// surface crosses (non-zero), for the cut. With `MASKS`, also which of the `valid` lanes
/// are submerged whole and which dry, in `masks` (in the loop that compares the heights
/// anyway, as vector code).
///
/// Not inlined: inside the pass (with the cut below it) the compiler keeps this loop scalar;
/// alone it turns it into vector code (45 instead of 112 instructions per triangle, by
/// `scripts/bench-guard`). The call costs little against eight triangles.
#[inline(never)]
fn sum_whole<T: Real, const MASKS: bool>(
    corners: &[[T; LANES]; 9],
    area_vectors: &[[T; LANES]; 4],
    h: &[[T; LANES]; 3],
    valid: &[T; LANES],
    sums: &mut [[T; LANES]; 7],
    masks: &mut LaneMasks<T>,
) -> [u32; LANES] {
    let (zero, one) = (T::zero(), T::one());
    let [ax, ay, az, bx, by, bz, cx, cy, cz] = corners;
    let [px, py, pz, norm] = area_vectors;
    let [fx, fy, fz, tx, ty, tz, area] = sums;
    let mut crossed = [0u32; LANES];
    for l in 0..LANES {
        let (h1, h2, h3) = (h[0][l], h[1][l], h[2][l]);
        let whole = (h1 < zero) & (h2 < zero) & (h3 < zero);
        crossed[l] = ((h1 < zero) | (h2 < zero) | (h3 < zero)) as u32 & !(whole as u32);
        // Masked rather than branched: a lane that is not submerged whole gets zero depths,
        // hence adds zero.
        let m = if whole { one } else { zero };
        if MASKS {
            masks.whole[l] = m * valid[l];
            masks.dry[l] = if (h1 >= zero) & (h2 >= zero) & (h3 >= zero) { valid[l] } else { zero };
        }
        let (d1, d2, d3) = (-h1 * m, -h2 * m, -h3 * m);
        let sum_d = d1 + d2 + d3;
        let (w1, w2, w3) = (sum_d + d1, sum_d + d2, sum_d + d3);
        let mx = ax[l] * w1 + bx[l] * w2 + cx[l] * w3;
        let my = ay[l] * w1 + by[l] * w2 + cy[l] * w3;
        let mz = az[l] * w1 + bz[l] * w2 + cz[l] * w3;
        fx[l] += px[l] * sum_d;
        fy[l] += py[l] * sum_d;
        fz[l] += pz[l] * sum_d;
        tx[l] += my * pz[l] - mz * py[l];
        ty[l] += mz * px[l] - mx * pz[l];
        tz[l] += mx * py[l] - my * px[l];
        area[l] += norm[l] * m;
    }
    crossed
}

/// Checks that `storage` holds the blocks of a hull of `triangle_count` triangles.
pub(crate) fn check_storage<T>(storage: &[TriangleBlock<T>], triangle_count: usize) -> Result<(), StepError> {
    check_len(BufferKind::TriangleBlocks, storage.len(), block_count(triangle_count))
}

#[cfg(all(test, feature = "alloc"))]
mod tests {
    use super::*;

    #[test]
    fn block_integrals_give_the_lane_sums_of_a_block_under_water() {
        // Eight random triangles, heights h₀ + k·x all negative: the linear forms give what
        // the lanes sum, to rounding.
        let mut block = TriangleBlock::<f64>::empty();
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let vertices: alloc::vec::Vec<Point3<f64>> = (0..24).map(|_| Point3::new(next(), next(), next())).collect();
        for l in 0..LANES {
            let tri = [3 * l as u32, 3 * l as u32 + 1, 3 * l as u32 + 2];
            write_lane(&mut block, l, &vertices, &Point3::origin(), &tri, l);
        }
        let mut blocks = [block];
        finish_blocks(&mut blocks, LANES);
        let k = Vector3::new(0.3, 0.9, -0.2).normalize();
        let h0 = -3.0;
        let mut h = [[0.0; LANES]; 3];
        linear_heights(&blocks[0].corners, &k, h0, &mut h);
        assert!(h.iter().flatten().all(|&h| h < 0.0));
        let mut lanes = [[0.0; LANES]; 7];
        let mut masks = LaneMasks { whole: [0.0; LANES], dry: [0.0; LANES] };
        let (corners, area_vectors) = (&blocks[0].corners, &blocks[0].area_vectors);
        let crossed = sum_whole::<_, true>(corners, area_vectors, &h, &[1.0; LANES], &mut lanes, &mut masks);
        assert_eq!(crossed, [0; LANES]);
        assert_eq!((masks.whole, masks.dry), ([1.0; LANES], [0.0; LANES]));
        // Out of the water, with the last three lanes past the hull's end: dry where valid.
        linear_heights(&blocks[0].corners, &k, 3.0, &mut h);
        let valid = core::array::from_fn(|l| if l < 5 { 1.0 } else { 0.0 });
        sum_whole::<_, true>(corners, area_vectors, &h, &valid, &mut lanes, &mut masks);
        assert_eq!((masks.whole, masks.dry), ([0.0; LANES], valid));
        let sum = |a: &[f64; LANES]| a.iter().sum::<f64>();
        let (force, torque) = blocks[0].integrals.sums(&k, h0);
        let (f_lanes, t_lanes) = (
            Vector3::new(sum(&lanes[0]), sum(&lanes[1]), sum(&lanes[2])),
            Vector3::new(sum(&lanes[3]), sum(&lanes[4]), sum(&lanes[5])),
        );
        assert!((force - f_lanes).norm() < 1e-12 * f_lanes.norm(), "{force} vs {f_lanes}");
        assert!((torque - t_lanes).norm() < 1e-12 * t_lanes.norm(), "{torque} vs {t_lanes}");
        assert!((blocks[0].integrals.doubled_area - sum(&lanes[6])).abs() < 1e-12 * sum(&lanes[6]));
        // The box holds every corner.
        let [cx, cy, cz, ex, ey, ez] = blocks[0].bounds;
        for v in &vertices {
            assert!((v.x - cx).abs() <= ex && (v.y - cy).abs() <= ey && (v.z - cz).abs() <= ez);
        }
    }

    #[test]
    fn bits_spread_three_apart() {
        assert_eq!(spread_bits(0b111), 0b1001001);
        assert_eq!(spread_bits(1 << 20), 1 << 60);
        assert_eq!(spread_bits(0x1f_ffff).count_ones(), 21);
    }

    #[test]
    fn blocks_hold_every_triangle_once_in_z_order() {
        let hull = crate::shapes::wigley(8.0f64, 1.3, 0.5, 0.5, 30, 8).unwrap();
        let view = hull.as_hull();
        let blocks = view.lanes().unwrap();
        let n = view.triangles().len();
        let mut seen = alloc::vec![false; n];
        let (lo, hi) = (
            view.properties().bounds_min - view.properties().centroid,
            view.properties().bounds_max - view.properties().centroid,
        );
        let mut previous = (0u64, 0u32);
        for p in 0..n {
            let (block, l) = (&blocks[p / LANES], p % LANES);
            let t = block.triangles[l] as usize;
            assert!(!seen[t], "triangle {t} twice");
            seen[t] = true;
            // The lane is that triangle: its vertices and corners.
            let tri = view.triangles()[t];
            assert_eq!([0, 1, 2].map(|c| block.vertices[c][l]), tri);
            let a = view.vertices()[tri[0] as usize] - view.properties().centroid;
            assert_eq!([block.corners[0][l], block.corners[1][l], block.corners[2][l]], [a.x, a.y, a.z]);
            let centroid = Vector3::from_fn(|axis, _| {
                (block.corners[axis][l] + block.corners[3 + axis][l] + block.corners[6 + axis][l]) / 3.0
            });
            let key = (morton_key(&centroid, &lo, &hi), t as u32);
            assert!(key >= previous, "position {p} out of order");
            previous = key;
        }
        assert!(seen.iter().all(|&s| s));
        // The in-place sort of a borrowed hull gives the owned hull's blocks exactly.
        let mut storage = alloc::vec![TriangleBlock::empty(); view.block_count()];
        let borrowed = Hull::new(view.vertices(), view.triangles()).unwrap().with_lanes(&mut storage).unwrap();
        assert_eq!(borrowed.lanes().unwrap(), blocks);
    }
}
