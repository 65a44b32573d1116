//! Exact hydrostatic pressure on submerged triangles.
//!
//! Over a submerged triangle with corners `x₁, x₂, x₃`, corner depths `d₁, d₂, d₃ ≥ 0`,
//! area `A` and outward unit normal `n`, the pressure `p = ρ g d` is linear, so its
//! integral is exact in closed form (PHYSICS.md, "Hydrostatic force, exactly"):
//!
//! - force `F = −ρ g A (d₁ + d₂ + d₃)/3 · n`;
//! - centre of pressure `c_p = (Σd · Σx + Σ dᵢ xᵢ) / (4 Σd)`, from
//!   `∫ λᵢ λⱼ dA = A (1 + δᵢⱼ)/12` over the barycentric coordinates `λ`;
//! - torque about the origin of the points, `τ = c_p × F`.
//!
//! With `c = (x₂ − x₁) × (x₃ − x₁) = 2 A n` and `M = Σd · Σx + Σ dᵢ xᵢ` these become
//! `F = −ρ g (Σd / 6) c` and `τ = −(ρ g / 24) M × c`: no square root and no division per
//! triangle, which is how the solver's hot loop sums them ([`PressureSums`], and the same
//! formulas eight pieces at a time as vector code).
//!
//! The submerged volume is never closed: the pressure on its open top is zero. In flat
//! water, for a closed hull, the sums equal `ρ g V_sub` upward acting through the centre
//! of buoyancy.

use core::borrow::Borrow;

use nalgebra::Vector3;

use crate::Real;
use crate::clip::SubmergedTriangle;
use crate::error::StepError;

/// The water's physical constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fluid<T> {
    /// Water density `ρ`, kg/m³ (1025 sea water, 1000 fresh). Raising it raises buoyancy
    /// and every pressure force in proportion.
    pub density: T,
    /// Gravitational acceleration `g`, m/s², acting along −Y.
    pub gravity: T,
}

impl<T: Real> Fluid<T> {
    /// Sea water: `ρ = 1025 kg/m³`, `g = 9.81 m/s²`.
    pub fn sea_water() -> Self {
        Self { density: T::lit(1025.0), gravity: T::lit(9.81) }
    }

    /// Fresh water: `ρ = 1000 kg/m³`, `g = 9.81 m/s²` (the seed paper's scene).
    pub fn fresh_water() -> Self {
        Self { density: T::lit(1000.0), gravity: T::lit(9.81) }
    }

    /// `ρ g`, N/m³: the pressure gradient with depth.
    #[inline]
    pub fn specific_weight(&self) -> T {
        self.density * self.gravity
    }

    /// Checks that both constants are finite and non-negative.
    pub fn validate(&self) -> Result<(), StepError> {
        let ok = |v: T| v.is_finite() && v >= T::zero();
        if !ok(self.density) {
            return Err(StepError::InvalidFluid { name: "density" });
        }
        if !ok(self.gravity) {
            return Err(StepError::InvalidFluid { name: "gravity" });
        }
        Ok(())
    }
}

impl<T: Real> Default for Fluid<T> {
    /// Sea water.
    fn default() -> Self {
        Self::sea_water()
    }
}

/// The hydrostatic force on one submerged triangle, `F = −ρ g A d̄ n`, N, with `ρ g` in N/m³.
#[inline]
pub fn pressure_force<T: Real>(piece: &SubmergedTriangle<T>, specific_weight: T) -> Vector3<T> {
    let [d1, d2, d3] = piece.depths;
    piece.doubled_area_vector() * (-(specific_weight * (d1 + d2 + d3)) / T::lit(6.0))
}

/// The centre of pressure of one submerged triangle, `c_p = (Σd Σx + Σ dᵢ xᵢ) / (4 Σd)`, in
/// the frame of its points; `None` when every corner is at zero depth (no force).
///
/// Equal depths give the centroid. One corner at the surface with the opposite side
/// horizontal (equal depths at its ends) gives the classic point 3/4 of the way down the
/// median from the surface corner.
#[inline]
pub fn center_of_pressure<T: Real>(piece: &SubmergedTriangle<T>) -> Option<Vector3<T>> {
    let sum_d = piece.depths[0] + piece.depths[1] + piece.depths[2];
    (sum_d > T::zero()).then(|| pressure_moment_arm(piece) / (T::lit(4.0) * sum_d))
}

/// `M = Σd · Σx + Σ dᵢ xᵢ` (m²): `4 Σd` times the centre of pressure.
#[inline(always)]
fn pressure_moment_arm<T: Real>(piece: &SubmergedTriangle<T>) -> Vector3<T> {
    let [a, b, c] = &piece.points;
    let [d1, d2, d3] = piece.depths;
    (a + b + c) * (d1 + d2 + d3) + a * d1 + b * d2 + c * d3
}

/// Running sums of the hydrostatic force and torque over submerged triangles, with `ρ g`
/// factored out: `S_F = Σ Σd · c`, `S_τ = Σ M × c` (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressureSums<T: nalgebra::Scalar> {
    force: Vector3<T>,
    torque: Vector3<T>,
}

impl<T: Real> Default for PressureSums<T> {
    fn default() -> Self {
        Self { force: Vector3::zeros(), torque: Vector3::zeros() }
    }
}

impl<T: Real> PressureSums<T> {
    /// Adds one submerged triangle, given its doubled area vector `c = (b − a) × (c − a)`.
    #[inline(always)]
    pub fn add(&mut self, piece: &SubmergedTriangle<T>, doubled_area_vector: &Vector3<T>) {
        // Component by component: on `Vector3` temporaries the compiler packs three-wide
        // lanes into four-wide registers with a shuffle per operation, which costs more than
        // it saves (measured with callgrind, benches/budget.txt).
        let [a, b, p] = &piece.points;
        let [d1, d2, d3] = piece.depths;
        let sum_d = d1 + d2 + d3;
        // M = Σd Σx + Σ dᵢ xᵢ = Σ (Σd + dᵢ) xᵢ.
        let (w1, w2, w3) = (sum_d + d1, sum_d + d2, sum_d + d3);
        let mx = a.x * w1 + b.x * w2 + p.x * w3;
        let my = a.y * w1 + b.y * w2 + p.y * w3;
        let mz = a.z * w1 + b.z * w2 + p.z * w3;
        let c = doubled_area_vector;
        self.force.x += c.x * sum_d;
        self.force.y += c.y * sum_d;
        self.force.z += c.z * sum_d;
        self.torque.x += my * c.z - mz * c.y;
        self.torque.y += mz * c.x - mx * c.z;
        self.torque.z += mx * c.y - my * c.x;
    }

    /// Sums from their parts `S_F`, `S_τ`.
    #[inline]
    pub(crate) fn from_parts(force: Vector3<T>, torque: Vector3<T>) -> Self {
        Self { force, torque }
    }

    /// Both sums added (in the same frame and about the same point).
    #[inline]
    pub(crate) fn merged(&self, other: &Self) -> Self {
        Self { force: self.force + other.force, torque: self.torque + other.torque }
    }

    /// The force `F = −(ρ g / 6) S_F` (N) and the torque about the points' origin
    /// `τ = −(ρ g / 24) S_τ` (N·m), for `ρ g` in N/m³.
    #[inline]
    pub fn wrench(&self, specific_weight: T) -> (Vector3<T>, Vector3<T>) {
        (self.force * (-specific_weight / T::lit(6.0)), self.torque * (-specific_weight / T::lit(24.0)))
    }
}

/// The hydrostatic force and torque (about the points' origin) on a set of submerged
/// triangles (a slice of them, or a step's [`Submerged`](crate::Submerged)), one by one.
pub fn sum_pressure<T: Real, I>(pieces: I, fluid: &Fluid<T>) -> (Vector3<T>, Vector3<T>)
where
    I: IntoIterator,
    I::Item: Borrow<SubmergedTriangle<T>>,
{
    let mut sums = PressureSums::default();
    for piece in pieces {
        let piece = piece.borrow();
        sums.add(piece, &piece.doubled_area_vector());
    }
    sums.wrench(fluid.specific_weight())
}

/// The displaced volume and its centroid, from the submerged triangles alone.
///
/// The submerged volume is closed by the water surface, where the depth is zero. The
/// divergence theorem with vertical fields that vanish there gives, per triangle with
/// `c_y = 2 A n_y`:
///
/// - `V = ∫ 1 dV = −Σ ∫ d n_y dA = −Σ c_y Σd / 6`, from the field `(0, −d, 0)`;
/// - `V x_B = −Σ ∫ d x n_y dA = −Σ c_y M_x / 24`, from `(0, −d x, 0)` (likewise `z`);
/// - `V y_B = Σ ∫ (−d y − d²/2) n_y dA = −Σ c_y (M_y + ((Σd)² + Σd²)/2) / 24`, from
///   `(0, −d y − d²/2, 0)`,
///
/// using `∫ d x dA = A M / 12` and `∫ d² dA = A ((Σd)² + Σd²) / 12`. In flat water these
/// are exact for a closed hull. In waves the depths are interpolated from the vertex
/// heights and the "surface" closing the volume is the one those depths describe, so the
/// result is the volume the hydrostatic force corresponds to, not a geometric volume.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Displacement<T: nalgebra::Scalar> {
    /// Displaced volume `V`, m³.
    pub volume: T,
    /// Centre of buoyancy, in the frame of the triangles' points (relative to the centre of
    /// mass for step output), m. Zero when `volume` is zero.
    pub center: Vector3<T>,
}

impl<T: Real> Displacement<T> {
    /// Computes the displacement of a set of submerged triangles (a slice of them, or a
    /// step's [`Submerged`](crate::Submerged)): one extra pass; the step does not do it for
    /// you.
    pub fn from_submerged<I>(pieces: I) -> Self
    where
        I: IntoIterator,
        I::Item: Borrow<SubmergedTriangle<T>>,
    {
        let mut sums = DisplacementSums::default();
        // `for_each`, not a `for` loop: a step's `Submerged` turns its blocks to the world a
        // block at a time in `fold`, several times faster than piece by piece in `next`.
        pieces.into_iter().for_each(|piece| sums.add(piece.borrow()));
        sums.finish()
    }
}

/// The sums of [`Displacement::from_submerged`], with the sign folded in at the end: per
/// piece of doubled area vector `c`, `6 V = −Σ c_y Σd` and `24 V B = −Σ c_y (M + ŷ q/2)`,
/// `M` the [`pressure_moment_arm`] and `q = (Σd)² + Σ dᵢ²`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DisplacementSums<T: nalgebra::Scalar> {
    /// `Σ c_y Σd`, m⁴.
    pub(crate) depth: T,
    /// `Σ c_y M`, m⁵.
    pub(crate) moment: Vector3<T>,
    /// `Σ c_y q`, m⁵.
    pub(crate) squares: T,
}

impl<T: Real> Default for DisplacementSums<T> {
    fn default() -> Self {
        Self { depth: T::zero(), moment: Vector3::zeros(), squares: T::zero() }
    }
}

impl<T: Real> DisplacementSums<T> {
    /// Adds one piece.
    #[inline(always)]
    pub(crate) fn add(&mut self, piece: &SubmergedTriangle<T>) {
        let c_y = piece.doubled_area_vector().y;
        let [d1, d2, d3] = piece.depths;
        let sum_d = d1 + d2 + d3;
        self.depth += c_y * sum_d;
        self.moment += pressure_moment_arm(piece) * c_y;
        self.squares += c_y * (sum_d * sum_d + d1 * d1 + d2 * d2 + d3 * d3);
    }

    /// The volume and its centre.
    pub(crate) fn finish(self) -> Displacement<T> {
        let volume = -self.depth / T::lit(6.0);
        let moment = -(self.moment + Vector3::new(T::zero(), self.squares * T::lit(0.5), T::zero()));
        let center = if volume != T::zero() { moment / (T::lit(24.0) * volume) } else { Vector3::zeros() };
        Displacement { volume, center }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn piece(points: [[f64; 3]; 3], depths: [f64; 3]) -> SubmergedTriangle<f64> {
        SubmergedTriangle { points: points.map(Vector3::from), depths, source: 0 }
    }

    #[test]
    fn uniform_depth_acts_at_the_centroid() {
        let p = piece([[0.0, -2.0, 0.0], [3.0, -2.0, 0.0], [0.0, -2.0, -3.0]], [2.0; 3]);
        let cp = center_of_pressure(&p).unwrap();
        assert!((cp - p.centroid()).norm() < 1e-12);
        // ρ g A d̄ along −n; here (b − a) × (c − a) = (3,0,0) × (0,0,−3) = (0,9,0), so n = +Y.
        let f = pressure_force(&p, 1000.0 * 9.81);
        assert!((f - Vector3::new(0.0, -1000.0 * 9.81 * 4.5 * 2.0, 0.0)).norm() < 1e-9);
    }

    #[test]
    fn one_corner_at_surface_is_three_quarters_down_the_median() {
        // Vertical triangle, apex S at the surface, base at depth 3: the classic result puts
        // the centre of pressure 3/4 of the way from S to the base midpoint.
        let p = piece([[0.0, 0.0, 0.0], [-1.0, -3.0, 0.0], [1.0, -3.0, 0.0]], [0.0, 3.0, 3.0]);
        let cp = center_of_pressure(&p).unwrap();
        let expected = Vector3::new(0.0, -3.0 * 0.75, 0.0);
        assert!((cp - expected).norm() < 1e-12, "{cp}");
    }

    #[test]
    fn gazebo_reference_triangle() {
        // Gazebo buoyancy plugin test (Z up there, water z < 0): H(5,0,0), M(−5,0,−2),
        // L(5,0,−2) gives 134 070 N at (1.25, 0, −1.5). Mapped to Y up: (x, z, y)→(x, y, z).
        let p = piece([[5.0, 0.0, 0.0], [-5.0, -2.0, 0.0], [5.0, -2.0, 0.0]], [0.0, 2.0, 2.0]);
        let f = pressure_force(&p, 1025.0 * 9.81).norm();
        assert!((f - 134_070.0).abs() < 0.5, "{f}");
        let cp = center_of_pressure(&p).unwrap();
        assert!((cp - Vector3::new(1.25, -1.5, 0.0)).norm() < 1e-12, "{cp}");
    }

    #[test]
    fn sums_match_per_piece_formulas() {
        let pieces = [
            piece([[0.3, -1.0, 0.2], [1.0, -0.5, 0.1], [0.1, -0.7, 1.2]], [1.0, 0.5, 0.7]),
            piece([[2.0, -0.1, 0.0], [1.0, -2.5, 0.5], [0.0, -0.2, -1.0]], [0.1, 2.5, 0.2]),
        ];
        let rho_g = 1025.0 * 9.81;
        let (f, t) = sum_pressure(pieces, &Fluid { density: 1025.0, gravity: 9.81 });
        let mut f2 = Vector3::zeros();
        let mut t2 = Vector3::zeros();
        for p in &pieces {
            let fi = pressure_force(p, rho_g);
            f2 += fi;
            t2 += center_of_pressure(p).unwrap().cross(&fi);
        }
        assert!((f - f2).norm() < 1e-9 * f.norm());
        assert!((t - t2).norm() < 1e-9 * t.norm());
    }
}
