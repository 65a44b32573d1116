//! The hull's triangles in the body frame, as structure-of-arrays blocks of eight: the
//! layout the step reads ([`compute`](crate::compute) sums them), built once with the hull
//! ([`Hull::with_lanes`](crate::Hull::with_lanes), [`OwnedHull`](crate::OwnedHull)).
//!
//! Each block keeps its triangles' corners relative to the hull's centroid `O` (so that a
//! mesh modelled far from its own origin keeps its precision), their doubled area vectors
//! `c = (b − a) × (c − a)` and norms, their vertex and mesh indices, the box around them
//! and the pressure integrals of the block submerged whole.

use nalgebra::{Point3, Vector3};

use crate::Real;
use crate::clip::check_len;
use crate::error::{BufferKind, StepError};
use crate::lanes::LANES;

/// Eight hull triangles in the body frame, relative to the hull's centroid `O`, one
/// array per coordinate: the layout the step reads as vector code. Built once
/// with the hull ([`Hull::with_lanes`](crate::Hull::with_lanes), [`OwnedHull`](crate::OwnedHull)); the lanes past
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
    pub(crate) fn zero() -> Self {
        let zero = T::zero();
        Self { c: [zero; 3], cs: [zero; 9], u: [zero; 3], q: [zero; 9], doubled_area: zero }
    }

    #[inline(always)]
    pub(crate) fn add(&mut self, other: &Self) {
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
    pub(crate) fn sums(&self, k: &Vector3<T>, h0: T) -> (Vector3<T>, Vector3<T>) {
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
pub(crate) fn finish_blocks<T: Real>(blocks: &mut [TriangleBlock<T>], n: usize) {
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
/// nearly level: cells flatter than they are wide put fewer blocks across it. Three gave the
/// fleet's fewest instructions without costing the heeled sphere anything; more began to
/// cost it (the measurements are in BENCHMARKS.md, "Sort cells").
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
pub(crate) fn write_lane<T: Real>(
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

/// Checks that `storage` holds the blocks of a hull of `triangle_count` triangles.
pub(crate) fn check_storage<T>(storage: &[TriangleBlock<T>], triangle_count: usize) -> Result<(), StepError> {
    check_len(BufferKind::TriangleBlocks, storage.len(), block_count(triangle_count))
}

#[cfg(all(test, feature = "alloc"))]
mod tests {
    use super::*;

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
        let borrowed = crate::Hull::new(view.vertices(), view.triangles()).unwrap().with_lanes(&mut storage).unwrap();
        assert_eq!(borrowed.lanes().unwrap(), blocks);
    }
}
