//! The step's one pass: the hull's triangles kept in the body frame in structure-of-arrays
//! blocks ([`crate::blocks`]), and the forces summed there.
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
//! - The few triangles the surface crosses are cut ([`cut_triangle`]), in the body frame
//!   relative to the centre of mass, and their pieces summed in lanes.
//! - With the hydrodynamic terms, the same pass hands each block's whole triangles, the
//!   cut pieces and the dry triangles to the terms (a [`PassVisitor`]), all in the body
//!   frame: the body's and the water's velocities and the wind are turned into it, and every
//!   wrench back; the formulas do not depend on the frame.
//! - A [`PieceSink`] that takes pieces gets them from the same pass: each block's triangles
//!   submerged whole as the block holds them, the cut pieces and waterline segments turned to
//!   the world. The sums do not depend on the sink: it changes no bit of the forces.
//!
//! In other water the heights come from one query per vertex and are gathered per
//! triangle. The blocks' origin `O` is the hull's centroid
//! ([`HullProperties::centroid`](crate::HullProperties::centroid)), so that a mesh modelled
//! far from its own origin keeps its precision.

use nalgebra::Vector3;

use crate::Real;
use crate::blocks::{BlockIntegrals, TriangleBlock};
use crate::clip::{SubmergedTriangle, TriangleCut, WaterlineSegment, cut_triangle};
use crate::hydrostatics::PressureSums;
use crate::lanes::{CutTriangle, CutTriangles, LANES, LaneEntry, LaneKind, SubmergedLanes, sum_lanes};
use crate::pieces::{CornerHeights, PieceFrame, PieceSink, WholeTriangles};

/// What the pass hands the pieces it sums and the dry triangles to, besides the sink: the
/// hydrodynamic terms ([`HydrodynamicPass`](crate::hydrodynamics::HydrodynamicPass)).
///
/// The hydrostatic-only step uses `()`, which keeps the methods' empty defaults: they
/// compile away, so switching the hydrodynamic terms off costs nothing in the loop. Every
/// geometry the visitor gets is in the body frame.
pub(crate) trait PassVisitor<T: Real> {
    /// Whether dry triangles (no vertex under water) are handed to the visitor at all.
    const VISITS_DRY: bool;
    /// Whether the submerged pieces are handed to the visitor at all.
    const SUMS_PIECES: bool;
    /// A batch of `count` pieces cut from the triangles the surface crosses, just summed
    /// (corners relative to G), with their hull triangles.
    #[inline(always)]
    fn submerged_batch(
        &mut self,
        _lanes: &SubmergedLanes<T>,
        _entries: &[LaneEntry; LANES],
        _count: usize,
        _cut_triangles: &CutTriangles<T>,
    ) {
    }
    /// The lanes of a block with `dry[l] = 1`, `offset` from G to the blocks' origin.
    #[inline(always)]
    fn dry_lanes(&mut self, _block: &TriangleBlock<T>, _offset: &Vector3<T>, _dry: &[T; LANES]) {}
    /// The triangles of a block submerged whole, `whole[l] = 1`.
    #[inline(always)]
    fn whole_lanes(&mut self, _block: &TriangleBlock<T>, _offset: &Vector3<T>, _whole: &[T; LANES]) {}
}

impl<T: Real> PassVisitor<T> for () {
    const VISITS_DRY: bool = false;
    const SUMS_PIECES: bool = false;
}

/// Sums the gathered pieces and hands them to the visitor with their hull triangles.
#[inline(always)]
fn flush<T: Real, V: PassVisitor<T>>(
    lanes: &mut SubmergedLanes<T>,
    entries: &[LaneEntry; LANES],
    cut_triangles: &CutTriangles<T>,
    visitor: &mut V,
) {
    let count = lanes.len;
    lanes.sum_batch();
    visitor.submerged_batch(lanes, entries, count, cut_triangles);
}

/// Where the pass takes the corner heights from.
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

/// What the pass sums, in the body frame about the centre of mass.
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
/// A sink that takes pieces ([`PieceSink::TAKES_PIECES`]) gets every submerged piece and
/// waterline segment, turned into the world orientation (`R p`, relative to G) as they are
/// found: the triangles submerged whole of a block in lanes, the cut pieces one by one.
///
/// `frame.offset = O − G` (body frame), from the centre of mass to the blocks' origin.
pub(crate) fn sum_blocks<T: Real, V: PassVisitor<T>, S: PieceSink<T>>(
    blocks: &[TriangleBlock<T>],
    triangle_count: usize,
    frame: &PieceFrame<T>,
    heights: HeightSource<'_, T>,
    visitor: &mut V,
    sink: &mut S,
) -> LaneTotals<T> {
    let zero = T::zero();
    let offset = &frame.offset;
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
                if S::TAKES_PIECES {
                    let plane = CornerHeights::Plane([k.x, k.y, k.z, h0]);
                    sink.whole(WholeTriangles::new(b, &block.corners, plane, &block.triangles, valid, frame));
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
        let with_masks = V::SUMS_PIECES || V::VISITS_DRY || S::TAKES_PIECES;
        let crossed = match with_masks {
            true => sum_whole::<T, true>(&block.corners, &block.area_vectors, &h, valid, &mut whole_sums, &mut masks),
            false => sum_whole::<T, false>(&block.corners, &block.area_vectors, &h, valid, &mut whole_sums, &mut masks),
        };
        if V::SUMS_PIECES {
            hand_over_whole(block, &masks.whole, offset, visitor);
        }
        if S::TAKES_PIECES && masks.whole.iter().any(|&m| m != zero) {
            let heights = CornerHeights::Lanes(&h);
            let (corners, triangles) = (&block.corners, &block.triangles);
            sink.whole(WholeTriangles::new(b, corners, heights, triangles, &masks.whole, frame));
        }
        // Most blocks the waterline crosses have no lane dry: the air drag's lanes would
        // all add zero.
        if V::VISITS_DRY && masks.dry.iter().any(|&m| m != zero) {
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
                    flush(&mut cut_lanes, &cut_entries, &cut_triangles, visitor);
                }
                if S::TAKES_PIECES {
                    sink.cut(*piece, frame);
                }
            };
            match cut_triangle(corners, [h[0][l], h[1][l], h[2][l]], t as u32) {
                TriangleCut::Dry => {}
                // Two corners under water and the third exactly on the surface.
                TriangleCut::Submerged(piece) => push(&piece, LaneKind::LastPiece),
                TriangleCut::OneBelow { piece, waterline } => {
                    push(&piece, LaneKind::LastPiece);
                    add_segment(&waterline, frame, &mut waterline_length, sink);
                }
                TriangleCut::TwoBelow { pieces, waterline } => {
                    push(&pieces[0], LaneKind::Piece);
                    push(&pieces[1], LaneKind::LastPiece);
                    add_segment(&waterline, frame, &mut waterline_length, sink);
                }
            }
        }
    }
    if cut_lanes.len > 0 {
        flush(&mut cut_lanes, &cut_entries, &cut_triangles, visitor);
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

/// Adds a waterline segment (body frame, relative to G) to the length and, turned to the
/// world orientation, to the sink.
#[inline(always)]
fn add_segment<T: Real, S: PieceSink<T>>(
    segment: &WaterlineSegment<T>,
    frame: &PieceFrame<T>,
    length: &mut T,
    sink: &mut S,
) {
    *length += segment.length();
    if S::TAKES_PIECES {
        sink.waterline(WaterlineSegment { points: segment.points.map(|p| frame.rotation * p), ..*segment });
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
/// alone it turns it into vector code (`scripts/bench-guard` shows the difference). The call
/// costs little against eight triangles.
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

#[cfg(all(test, feature = "alloc"))]
mod tests {
    use nalgebra::Point3;

    use super::*;
    use crate::blocks::{finish_blocks, write_lane};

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
}
