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
//! - [`Rng`]: a tiny seeded generator for reproducible random poses.
//! - [`workload`]: the hot loop's benchmark workload, shared by the benches and the
//!   instruction-count guard.

use hull_core::nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};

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
