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

/// How many pieces [`SubmergedLanes`] sums at once: eight `f32` fill two SSE or one AVX
/// register per operation, eight `f64` four or two.
pub(crate) const LANES: usize = 8;

/// The sum of the lanes, in lane order.
#[inline(always)]
pub(crate) fn sum_lanes<T: Real>(lanes: &[T; LANES]) -> T {
    lanes.iter().fold(T::zero(), |acc, &v| acc + v)
}

/// A hull triangle that the surface cuts, as the hydrodynamic terms read it at its last
/// piece: corners relative to the centre of mass and doubled area vector
/// `c = (b − a) × (c − a)` with its norm `|c|` (m, m², m²).
#[derive(Clone, Copy, Debug)]
pub(crate) struct CutTriangle<T: nalgebra::Scalar> {
    pub(crate) corners: [Vector3<T>; 3],
    pub(crate) doubled_area: Vector3<T>,
    pub(crate) doubled_area_norm: T,
}

impl<T: Real> CutTriangle<T> {
    /// From its corners (relative to the centre of mass).
    #[inline(always)]
    pub(crate) fn of_corners(corners: [Vector3<T>; 3]) -> Self {
        let [a, b, c] = corners;
        let doubled_area = (b - a).cross(&(c - a));
        Self { corners, doubled_area, doubled_area_norm: doubled_area.norm() }
    }
}

/// The hull triangles a batch's lanes came from, carried with the batch where the solver
/// has them at hand (the step without pieces: from its blocks, with the area vectors they
/// keep, instead of the per-vertex points it does not fill).
pub(crate) type CutTriangles<T> = [CutTriangle<T>; LANES];

/// What a lane of [`SubmergedLanes`] holds besides its geometry.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LaneEntry {
    /// The hull triangle it is (or was cut from).
    pub(crate) triangle: usize,
    /// That triangle's vertex indices.
    pub(crate) vertices: [usize; 3],
    pub(crate) kind: LaneKind,
}

impl LaneEntry {
    pub(crate) const EMPTY: Self = Self { triangle: 0, vertices: [0; 3], kind: LaneKind::Empty };
}

/// Whether a lane holds a hull triangle submerged whole or a piece of a cut one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LaneKind {
    /// The hull triangle itself, all of it under water.
    Whole,
    /// A piece of a cut triangle, with another piece of it to come.
    Piece,
    /// The last piece of a cut triangle.
    LastPiece,
    /// Nothing: a lane past a batch's count (zero area, so its terms are zero; no slamming
    /// history).
    Empty,
}

/// The pressure sums of submerged pieces in structure-of-arrays form: the hot loop gathers
/// up to [`LANES`] pieces (mostly hull triangles submerged whole, the common case on a
/// floating hull with the dry ones) and sums them in one pass the compiler turns into
/// vector code, with one accumulator per lane (which also breaks the chain of dependent
/// additions). The formulas are [`PressureSums::add`]'s; lanes past `len` are zero and add
/// nothing.
#[derive(Clone, Debug)]
pub(crate) struct SubmergedLanes<T> {
    /// Triangles gathered so far.
    pub(crate) len: usize,
    /// Corner coordinates `[a_x, a_y, a_z, b_x, …, c_z]`, one array per coordinate, m.
    corners: [[T; LANES]; 9],
    /// Corner depths `d = −h ≥ 0`, m.
    depths: [[T; LANES]; 3],
    /// Running `S_F` and `S_τ` (see [`PressureSums`]) per lane and component.
    force: [[T; LANES]; 3],
    torque: [[T; LANES]; 3],
    /// Running `Σ |c|` per lane, m² (twice the wetted area).
    doubled_area: [T; LANES],
    /// The last batch's doubled area vectors `c` (x, y, z) and norms `|c|`, by lane.
    pub(crate) area_vectors: [[T; LANES]; 4],
}

impl<T: Real> SubmergedLanes<T> {
    pub(crate) fn new() -> Self {
        let zero = [T::zero(); LANES];
        Self {
            len: 0,
            corners: [zero; 9],
            depths: [zero; 3],
            force: [zero; 3],
            torque: [zero; 3],
            doubled_area: zero,
            area_vectors: [zero; 4],
        }
    }

    /// Adds a piece with corners `p` and depths `d` to the batch (`len < LANES`).
    #[inline(always)]
    pub(crate) fn push(&mut self, p: &[Vector3<T>; 3], d: [T; 3]) {
        let l = self.len % LANES;
        for (corner, point) in p.iter().enumerate() {
            self.corners[3 * corner][l] = point.x;
            self.corners[3 * corner + 1][l] = point.y;
            self.corners[3 * corner + 2][l] = point.z;
        }
        for (depth, value) in self.depths.iter_mut().zip(d) {
            depth[l] = value;
        }
        self.len += 1;
    }

    /// Sums the batch into the lane accumulators, leaves each triangle's `c` and `|c|` in
    /// [`Self::area_vectors`], and empties the batch.
    #[inline(always)]
    pub(crate) fn sum_batch(&mut self) {
        let zero = T::zero();
        for l in self.len..LANES {
            for coordinate in &mut self.corners {
                coordinate[l] = zero;
            }
            for depth in &mut self.depths {
                depth[l] = zero;
            }
        }
        let [ax, ay, az, bx, by, bz, cx, cy, cz] = &self.corners;
        let [d1, d2, d3] = &self.depths;
        let [fx, fy, fz] = &mut self.force;
        let [tx, ty, tz] = &mut self.torque;
        let [nx, ny, nz, norm] = &mut self.area_vectors;
        for l in 0..LANES {
            let (ux, uy, uz) = (bx[l] - ax[l], by[l] - ay[l], bz[l] - az[l]);
            let (vx, vy, vz) = (cx[l] - ax[l], cy[l] - ay[l], cz[l] - az[l]);
            let (px, py, pz) = (uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
            let sum_d = d1[l] + d2[l] + d3[l];
            let (w1, w2, w3) = (sum_d + d1[l], sum_d + d2[l], sum_d + d3[l]);
            let mx = ax[l] * w1 + bx[l] * w2 + cx[l] * w3;
            let my = ay[l] * w1 + by[l] * w2 + cy[l] * w3;
            let mz = az[l] * w1 + bz[l] * w2 + cz[l] * w3;
            fx[l] += px * sum_d;
            fy[l] += py * sum_d;
            fz[l] += pz * sum_d;
            tx[l] += my * pz - mz * py;
            ty[l] += mz * px - mx * pz;
            tz[l] += mx * py - my * px;
            let n = (px * px + py * py + pz * pz).sqrt();
            self.doubled_area[l] += n;
            (nx[l], ny[l], nz[l], norm[l]) = (px, py, pz, n);
        }
        self.len = 0;
    }

    /// The batch's corner coordinates `[a_x, a_y, a_z, b_x, …, c_z]` by lane (zero past the
    /// last triangle once summed).
    #[inline(always)]
    pub(crate) fn corners(&self) -> &[[T; LANES]; 9] {
        &self.corners
    }

    /// The lane sums reduced, in lane order: the pressure sums and `Σ |c|` (twice the
    /// wetted area, m²).
    pub(crate) fn totals(&self) -> (PressureSums<T>, T) {
        let sum = sum_lanes::<T>;
        let [fx, fy, fz] = &self.force;
        let [tx, ty, tz] = &self.torque;
        let pressure = PressureSums {
            force: Vector3::new(sum(fx), sum(fy), sum(fz)),
            torque: Vector3::new(sum(tx), sum(ty), sum(tz)),
        };
        (pressure, sum(&self.doubled_area))
    }
}

/// The hydrostatic force and torque (about the points' origin) on a set of submerged
/// triangles: the summing stage alone.
pub fn sum_pressure<T: Real>(pieces: &[SubmergedTriangle<T>], fluid: &Fluid<T>) -> (Vector3<T>, Vector3<T>) {
    let mut sums = PressureSums::default();
    for piece in pieces {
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
    /// Computes the displacement of a set of submerged triangles (one extra pass; the step
    /// does not do it for you).
    pub fn from_submerged(pieces: &[SubmergedTriangle<T>]) -> Self {
        let mut six_volume = T::zero();
        let mut moment = Vector3::zeros(); // 24 V · centre, with the sign folded in below
        let half = T::lit(0.5);
        for piece in pieces {
            let c_y = piece.doubled_area_vector().y;
            let [d1, d2, d3] = piece.depths;
            let sum_d = d1 + d2 + d3;
            let m = pressure_moment_arm(piece);
            let sum_sq = sum_d * sum_d + d1 * d1 + d2 * d2 + d3 * d3;
            six_volume -= c_y * sum_d;
            moment -= Vector3::new(m.x, m.y + sum_sq * half, m.z) * c_y;
        }
        let volume = six_volume / T::lit(6.0);
        let center = if volume != T::zero() { moment / (T::lit(24.0) * volume) } else { Vector3::zeros() };
        Self { volume, center }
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
        let (f, t) = sum_pressure(&pieces, &Fluid { density: 1025.0, gravity: 9.81 });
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
