//! Cutting hull triangles against the water surface.
//!
//! The water surface is taken as linear between a triangle's three vertices (the seed
//! paper's "fast and continuous" simplification): the cut points are where the linear
//! interpolation of the vertex heights `h = y − η` is zero. This is exact in flat water;
//! in waves the error shrinks with the triangle size relative to the wavelength.
//!
//! **Which side `h = 0` belongs to:** a vertex is *submerged* when `h < 0` and *dry* when
//! `h ≥ 0`. A vertex exactly on the surface is dry, and a cut point is only interpolated
//! along an edge whose ends are strictly on opposite sides (`h_wet < 0 ≤ h_dry`), so the
//! denominator `h_wet − h_dry` is never zero and no NaN is produced. A triangle with a
//! vertex at `h = 0` is not dropped (a known bug of the Unity tutorial): it is cut with
//! that vertex as a cut point. Small changes of the heights give small changes of the
//! pieces, with no jump between the cases.
//!
//! Each hull triangle gives 0, 1 or 2 submerged triangles and 0 or 1 waterline segment, so
//! [`submerged_capacity`] and [`waterline_capacity`] bound the buffers. The pieces keep the
//! winding of the hull triangle (the corners are relabelled cyclically, never sorted), so
//! their normals are the hull triangle's.
//!
//! Waterline segments run along the boundary of the submerged part in its
//! counter-clockwise order, and a cut point is always interpolated from the submerged end
//! of its edge, so the two triangles that share a cut edge compute the same point bit for
//! bit: on a closed hull the segments chain head to tail into closed loops.

use nalgebra::Vector3;

use crate::Real;
use crate::error::{BufferKind, StepError};

/// Submerged triangles that `triangles` hull triangles can produce: `2 · triangles`.
#[inline]
pub const fn submerged_capacity(triangles: usize) -> usize {
    triangles.saturating_mul(2)
}

/// Waterline segments that `triangles` hull triangles can produce: `triangles`.
#[inline]
pub const fn waterline_capacity(triangles: usize) -> usize {
    triangles
}

/// A fully submerged triangle cut from a hull triangle.
///
/// Corners are in the world orientation, relative to the body's centre of mass `G`
/// (world position = `G_ws + points[i]`), so that torques keep their precision however
/// far the body is from the world origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SubmergedTriangle<T: nalgebra::Scalar> {
    /// Corners relative to the centre of mass, world orientation, m; same winding as the
    /// hull triangle.
    pub points: [Vector3<T>; 3],
    /// Depth below the (interpolated) surface at each corner, `d = −h ≥ 0`, m; zero at cut
    /// points.
    pub depths: [T; 3],
    /// Index of the hull triangle it was cut from.
    pub source: u32,
}

impl<T: Real> Default for SubmergedTriangle<T> {
    fn default() -> Self {
        Self { points: [Vector3::zeros(); 3], depths: [T::zero(); 3], source: 0 }
    }
}

impl<T: Real> SubmergedTriangle<T> {
    /// Twice the area vector, `(b − a) × (c − a) = 2 A n` (m²): outward normal times twice
    /// the area.
    #[inline(always)]
    pub fn doubled_area_vector(&self) -> Vector3<T> {
        let [a, b, c] = &self.points;
        let (ux, uy, uz) = (b.x - a.x, b.y - a.y, b.z - a.z);
        let (vx, vy, vz) = (c.x - a.x, c.y - a.y, c.z - a.z);
        Vector3::new(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx)
    }

    /// Area `|(b − a) × (c − a)| / 2`, m².
    #[inline]
    pub fn area(&self) -> T {
        self.doubled_area_vector().norm() * T::lit(0.5)
    }

    /// Centroid `(a + b + c) / 3`, relative to the centre of mass, m.
    #[inline]
    pub fn centroid(&self) -> Vector3<T> {
        let [a, b, c] = &self.points;
        (a + b + c) / T::lit(3.0)
    }
}

/// A piece of the waterline: where a hull triangle crosses the water surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterlineSegment<T: nalgebra::Scalar> {
    /// Ends relative to the centre of mass, world orientation, m, in the
    /// counter-clockwise order of the submerged part's boundary.
    pub points: [Vector3<T>; 2],
    /// Index of the hull triangle it lies on.
    pub source: u32,
}

impl<T: Real> Default for WaterlineSegment<T> {
    fn default() -> Self {
        Self { points: [Vector3::zeros(); 2], source: 0 }
    }
}

impl<T: Real> WaterlineSegment<T> {
    /// Length, m.
    #[inline]
    pub fn length(&self) -> T {
        (self.points[1] - self.points[0]).norm()
    }
}

/// How one hull triangle lies relative to the water.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TriangleCut<T: nalgebra::Scalar> {
    /// Every vertex has `h ≥ 0`: nothing is submerged (this includes a triangle lying in
    /// the surface).
    Dry,
    /// Every vertex has `h < 0`, or two do and the third is exactly on the surface
    /// (`h = 0`): the whole triangle is submerged, with no waterline segment.
    Submerged(SubmergedTriangle<T>),
    /// One vertex below: one submerged triangle (the wet corner and two cut points).
    OneBelow {
        /// The submerged triangle.
        piece: SubmergedTriangle<T>,
        /// The waterline across the triangle.
        waterline: WaterlineSegment<T>,
    },
    /// Two vertices below and the third above (`h > 0`): the submerged quadrilateral, split
    /// into two triangles.
    TwoBelow {
        /// The two submerged triangles.
        pieces: [SubmergedTriangle<T>; 2],
        /// The waterline across the triangle.
        waterline: WaterlineSegment<T>,
    },
}

/// The point where the edge from a submerged vertex `wet` (`h_wet < 0`) to a dry vertex
/// `dry` (`h_dry ≥ 0`) meets the surface: `wet + t (dry − wet)`, `t = h_wet / (h_wet − h_dry)`.
///
/// `h_wet − h_dry ≤ h_wet < 0`, so the division is safe; `t ∈ (0, 1]`. A dry vertex exactly
/// on the surface is returned as it is, so neighbours agree on it bit for bit.
#[inline(always)]
fn surface_point<T: Real>(wet: &Vector3<T>, h_wet: T, dry: &Vector3<T>, h_dry: T) -> Vector3<T> {
    if h_dry == T::zero() {
        return *dry;
    }
    let t = h_wet / (h_wet - h_dry);
    wet + (dry - wet) * t
}

/// Cuts one triangle with corners `p` (any frame) and heights `h` above the water.
///
/// See the module docs for the rules. `source` is stored in the pieces.
#[inline(always)]
pub fn cut_triangle<T: Real>(p: [Vector3<T>; 3], h: [T; 3], source: u32) -> TriangleCut<T> {
    let zero = T::zero();
    let below = (h[0] < zero) as u8 | (((h[1] < zero) as u8) << 1) | (((h[2] < zero) as u8) << 2);
    match below {
        0 => TriangleCut::Dry,
        0b111 => TriangleCut::Submerged(SubmergedTriangle { points: p, depths: [-h[0], -h[1], -h[2]], source }),
        // One below: L is the wet corner, A and B follow it in the triangle's cyclic order.
        0b001 => one_below(p, h, [0, 1, 2], source),
        0b010 => one_below(p, h, [1, 2, 0], source),
        0b100 => one_below(p, h, [2, 0, 1], source),
        // Two below: H is the dry corner, A and B follow it.
        0b110 => two_below(p, h, [0, 1, 2], source),
        0b101 => two_below(p, h, [1, 2, 0], source),
        _ => two_below(p, h, [2, 0, 1], source), // 0b011
    }
}

#[inline(always)]
fn one_below<T: Real>(p: [Vector3<T>; 3], h: [T; 3], [l, a, b]: [usize; 3], source: u32) -> TriangleCut<T> {
    let p_la = surface_point(&p[l], h[l], &p[a], h[a]);
    let p_lb = surface_point(&p[l], h[l], &p[b], h[b]);
    let zero = T::zero();
    TriangleCut::OneBelow {
        piece: SubmergedTriangle { points: [p[l], p_la, p_lb], depths: [-h[l], zero, zero], source },
        waterline: WaterlineSegment { points: [p_la, p_lb], source },
    }
}

#[inline(always)]
fn two_below<T: Real>(p: [Vector3<T>; 3], h: [T; 3], [hi, a, b]: [usize; 3], source: u32) -> TriangleCut<T> {
    let zero = T::zero();
    if h[hi] == zero {
        // The dry corner touches the surface: the whole triangle is under water and the
        // waterline only passes through that corner (both cut points would be H itself).
        let depths = [zero - h[0], zero - h[1], zero - h[2]];
        return TriangleCut::Submerged(SubmergedTriangle { points: p, depths, source });
    }
    let p_ha = surface_point(&p[a], h[a], &p[hi], h[hi]);
    let p_bh = surface_point(&p[b], h[b], &p[hi], h[hi]);
    let (d_a, d_b) = (-h[a], -h[b]);
    // Submerged boundary, counter-clockwise: P_HA → A → B → P_BH; split along P_HA–B.
    TriangleCut::TwoBelow {
        pieces: [
            SubmergedTriangle { points: [p_ha, p[a], p[b]], depths: [zero, d_a, d_b], source },
            SubmergedTriangle { points: [p_ha, p[b], p_bh], depths: [zero, d_b, zero], source },
        ],
        waterline: WaterlineSegment { points: [p_bh, p_ha], source },
    }
}

#[inline]
pub(crate) fn check_len(buffer: BufferKind, got: usize, needed: usize) -> Result<(), StepError> {
    if got < needed { Err(StepError::BufferTooSmall { buffer, needed, got }) } else { Ok(()) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    fn total_area(cut: &TriangleCut<f64>) -> f64 {
        match cut {
            TriangleCut::Dry => 0.0,
            TriangleCut::Submerged(p) | TriangleCut::OneBelow { piece: p, .. } => p.area(),
            TriangleCut::TwoBelow { pieces, .. } => pieces[0].area() + pieces[1].area(),
        }
    }

    #[test]
    fn vertex_on_surface_is_not_dropped() {
        // A vertical triangle with its top corner exactly on the surface.
        let p = [v(0.0, -1.0, 0.0), v(1.0, -1.0, 0.0), v(0.5, 0.0, 0.0)];
        let h = [-1.0, -1.0, 0.0];
        let cut = cut_triangle(p, h, 0);
        let TriangleCut::Submerged(piece) = cut else { panic!("{cut:?}") };
        assert_eq!(piece.depths, [1.0, 1.0, 0.0]);
        assert!((total_area(&cut) - 0.5).abs() < 1e-15);
        // Just above the surface it is cut, with a waterline through nearly that corner.
        let cut = cut_triangle(p, [-1.0, -1.0, 1e-12], 0);
        assert!(matches!(cut, TriangleCut::TwoBelow { .. }));
        assert!((total_area(&cut) - 0.5).abs() < 1e-11);
    }

    #[test]
    fn pieces_keep_the_winding() {
        let p = [v(0.0, -1.0, 0.0), v(1.0, 0.5, 0.0), v(0.0, 1.0, 1.0)];
        let h = [-1.0, 0.5, 1.0];
        let normal = (p[1] - p[0]).cross(&(p[2] - p[0])).normalize();
        for hh in [h, [1.0, -0.5, -1.0], [-0.2, 0.3, -0.1]] {
            match cut_triangle(p, hh, 7) {
                TriangleCut::OneBelow { piece, .. } => {
                    assert!((piece.doubled_area_vector().normalize() - normal).norm() < 1e-12);
                }
                TriangleCut::TwoBelow { pieces, .. } => {
                    for piece in pieces {
                        assert!((piece.doubled_area_vector().normalize() - normal).norm() < 1e-12);
                        assert_eq!(piece.source, 7);
                    }
                }
                other => panic!("unexpected {other:?}"),
            }
        }
    }

    #[test]
    fn every_case_of_the_mask_is_reached_and_area_is_bounded() {
        let p = [v(0.0, 0.0, 0.0), v(2.0, 0.0, 0.0), v(0.0, 0.0, 2.0)];
        let full = 2.0;
        for mask in 0..8u8 {
            let h = [0, 1, 2].map(|k| if mask & (1 << k) != 0 { -0.5 } else { 0.25 });
            let cut = cut_triangle(p, h, 0);
            let area = total_area(&cut);
            assert!(area >= 0.0 && area <= full * (1.0 + 1e-12), "mask {mask}: {area}");
            match mask.count_ones() {
                0 => assert_eq!(cut, TriangleCut::Dry),
                3 => assert!(matches!(cut, TriangleCut::Submerged(_))),
                1 => assert!(matches!(cut, TriangleCut::OneBelow { .. })),
                _ => assert!(matches!(cut, TriangleCut::TwoBelow { .. })),
            }
        }
    }
}
