//! # hull-validation
//!
//! Reference oracles and fixtures shared by the workspace's integration tests, benches and
//! demo. Nothing here is part of the solver: these are the *independent* computations the
//! solver is checked against.
//!
//! - [`reference_submerged`]: the submerged volume and its centroid of a closed mesh below a
//!   flat water level, by Sutherland–Hodgman clipping of each triangle and a signed
//!   tetrahedron decomposition from an apex on the water plane. It shares no code with the
//!   solver's cutting or pressure integration.
//! - [`reference_step`]: the hydrostatic force and torque, wetted area and waterline length
//!   of a hull in any water, the plain way: every vertex transformed and queried on its own,
//!   every triangle clipped where the linear interpolation of its corner pressure heads
//!   (the water's [`WaterSurface::pressure_heads`], one vertex at a time) is zero
//!   (Sutherland–Hodgman, fanned), and the linear pressure integrated over each fan
//!   triangle with the textbook centre of pressure. It shares no code with the solver's
//!   blocks, lanes, cut or sums.
//! - [`Rng`]: a tiny seeded generator for reproducible random poses.
//! - [`workload`]: the hot loop's benchmark workload, shared by the benches and the
//!   instruction-count guard.

use hull_core::nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use hull_core::water::WaterSurface;
use hull_core::{BodyPose, Hull};

pub mod workload;

/// Submerged volume (m³) and its centroid (world, m) of the closed mesh `vertices_ws` /
/// `triangles` below the plane `y = level`.
///
/// Each triangle is clipped to the half-space `y ≤ level` (Sutherland–Hodgman), the
/// clipped polygon is fanned into triangles, and each fan triangle `(a, b, c)` with the
/// apex `o` on the plane contributes the signed tetrahedron `(a−o)·((b−o)×(c−o))/6` with
/// centroid `(o+a+b+c)/4`. The open top of the clipped surface needs no lid: a lid lies in
/// the plane through `o`, so its tetrahedra have zero volume.
pub fn reference_submerged(vertices_ws: &[Point3<f64>], triangles: &[[u32; 3]], level: f64) -> (f64, Point3<f64>) {
    // Apex: the mesh's mean position projected onto the plane, to keep the terms small.
    let mean = vertices_ws.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / vertices_ws.len() as f64;
    let apex = Point3::new(mean.x, level, mean.z);
    let mut volume = 0.0;
    let mut moment = Vector3::zeros();
    for tri in triangles {
        let polygon = clip_below(tri.map(|i| vertices_ws[i as usize]), level);
        for k in 1..polygon.len().saturating_sub(1) {
            let (a, b, c) = (polygon[0] - apex, polygon[k] - apex, polygon[k + 1] - apex);
            let v = a.dot(&b.cross(&c)) / 6.0;
            volume += v;
            moment += (a + b + c) / 4.0 * v;
        }
    }
    let centroid = if volume != 0.0 { apex + moment / volume } else { apex };
    (volume, centroid)
}

/// Sutherland–Hodgman clipping of a triangle to `y ≤ level`: up to four corners.
fn clip_below(corners: [Point3<f64>; 3], level: f64) -> Vec<Point3<f64>> {
    let mut out = Vec::with_capacity(4);
    for k in 0..3 {
        let (p, q) = (corners[k], corners[(k + 1) % 3]);
        let (p_in, q_in) = (p.y <= level, q.y <= level);
        if p_in {
            out.push(p);
        }
        if p_in != q_in {
            let s = (level - p.y) / (q.y - p.y);
            out.push(p + (q - p) * s);
        }
    }
    out
}

/// What [`reference_step`] computes: world frame, torque about the centre of mass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceStep {
    /// Hydrostatic force, N.
    pub force: Vector3<f64>,
    /// Hydrostatic torque about the centre of mass, N·m.
    pub torque: Vector3<f64>,
    /// Wetted area, m².
    pub wetted_area: f64,
    /// Waterline length, m.
    pub waterline_length: f64,
    /// Whether any triangle crosses the surface.
    pub crosses: bool,
}

/// The hydrostatics of `hull` at `pose` in `water` at `time`, computed the plain way (see
/// the crate docs), in `f64`: `ρ g` is `specific_weight` (N/m³).
///
/// Per fan triangle with corners `xᵢ` (relative to G) at depths `dᵢ ≥ 0` (linear over it):
/// `F = −ρ g A (Σd / 3) n` at the centre of pressure `c_p = (Σd Σx + Σ dᵢ xᵢ) / (4 Σd)`,
/// from `∫ λᵢ λⱼ dA = A (1 + δᵢⱼ) / 12`.
pub fn reference_step<W: WaterSurface<f64> + ?Sized>(
    hull: &Hull<'_, f64>,
    pose: &BodyPose<f64>,
    water: &W,
    time: f64,
    specific_weight: f64,
) -> ReferenceStep {
    let g = pose.center_of_mass_ws();
    let corners: Vec<(Vector3<f64>, f64)> = hull
        .vertices()
        .iter()
        .map(|v| {
            // Relative to G in the body frame first, so that a mesh modelled far from its own
            // origin keeps its precision here too.
            let r = pose.position.rotation * (v - pose.center_of_mass);
            let p = g + r;
            let eta = water.elevation(p.x, p.z, time).expect("the water answers at every vertex");
            // The water's pressure head (its linear-wave pressure, or the height itself).
            let mut head = [(g.y - eta) + r.y];
            water.pressure_heads(&[p], time, &mut head).expect("the water answers at every vertex");
            (r, head[0])
        })
        .collect();
    let mut out = ReferenceStep {
        force: Vector3::zeros(),
        torque: Vector3::zeros(),
        wetted_area: 0.0,
        waterline_length: 0.0,
        crosses: false,
    };
    for tri in hull.triangles() {
        let c = tri.map(|i| corners[i as usize]);
        // Clip to h < 0, keeping each corner's depth −h (zero at the cut points).
        let mut polygon: Vec<(Vector3<f64>, f64)> = Vec::with_capacity(4);
        let mut cuts = Vec::with_capacity(2);
        for k in 0..3 {
            let ((p, hp), (q, hq)) = (c[k], c[(k + 1) % 3]);
            if hp < 0.0 {
                polygon.push((p, -hp));
            }
            if (hp < 0.0) != (hq < 0.0) {
                let s = hp / (hp - hq);
                let x = p + (q - p) * s;
                polygon.push((x, 0.0));
                cuts.push(x);
            }
        }
        if cuts.len() == 2 {
            out.waterline_length += (cuts[1] - cuts[0]).norm();
            out.crosses = true;
        }
        for k in 1..polygon.len().saturating_sub(1) {
            let [(a, da), (b, db), (q, dq)] = [polygon[0], polygon[k], polygon[k + 1]];
            let doubled = (b - a).cross(&(q - a));
            let area = 0.5 * doubled.norm();
            if area == 0.0 {
                continue;
            }
            let n = doubled / (2.0 * area);
            let sum_d = da + db + dq;
            let f = n * (-specific_weight * area * sum_d / 3.0);
            out.wetted_area += area;
            out.force += f;
            if sum_d > 0.0 {
                let cp = ((a + b + q) * sum_d + a * da + b * db + q * dq) / (4.0 * sum_d);
                out.torque += cp.cross(&f);
            }
        }
    }
    out
}

/// SplitMix64: reproducible random numbers for tests (no dependency, stable stream).
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// A uniformly distributed rotation (Shoemake's method).
    pub fn rotation(&mut self) -> UnitQuaternion<f64> {
        let (u1, u2, u3) = (self.uniform(), self.uniform(), self.uniform());
        let tau = std::f64::consts::TAU;
        let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
        let q = Quaternion::new(b * (tau * u3).cos(), a * (tau * u2).sin(), a * (tau * u2).cos(), b * (tau * u3).sin());
        UnitQuaternion::from_quaternion(q)
    }

    /// A pose with a uniformly random rotation and its translation in the box `±extent`.
    pub fn pose(&mut self, extent: Vector3<f64>) -> Isometry3<f64> {
        let t = Vector3::new(
            self.range(-extent.x, extent.x),
            self.range(-extent.y, extent.y),
            self.range(-extent.z, extent.z),
        );
        Isometry3::from_parts(Translation3::from(t), self.rotation())
    }
}

/// Relative difference `|a − b| / scale`.
pub fn rel(a: Vector3<f64>, b: Vector3<f64>, scale: f64) -> f64 {
    (a - b).norm() / scale
}

/// The README's code blocks, compiled and run as doctests so that they cannot rot.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
