//! Linear potential flow around a floating body: its added mass and wave damping, by a
//! boundary-element method with the deep-water free-surface Green function, from the hull
//! mesh alone (needs `alloc`).
//!
//! The submerged part of the hull at rest is cut into triangles (the solver's own cut), each
//! carrying a constant source strength `σⱼ`; the velocity potential is
//! `φ(x) = Σⱼ σⱼ ∫ⱼ G(x, ξ) dS`, with (Wehausen & Laitone; `e^(−iωt)`, `K = ω²/g`, `Y` up,
//! the surface at `y = 0`)
//!
//! `G = 1/r + 1/r₁ + 2K F(KR, −K(y + η)) + 2πiK e^(K(y + η)) J₀(KR)`,
//!
//! `r₁` the distance to the source's image above the surface, `R` the horizontal distance,
//! and `F(X, Y) = PV ∫₀^∞ e^(−tY) J₀(tX)/(t − 1) dt` (Havelock's form, `special.rs`). `G`
//! satisfies the free-surface condition `∂G/∂y = K G` and radiates outgoing waves, so
//! only the body condition is left: at each triangle's centroid, for each rigid mode `m`
//! (surge, heave, sway, roll, yaw, pitch about the centre of mass: rows `x, y, z, rx, ry, rz`),
//!
//! `−2π σᵢ + Σⱼ σⱼ ∫ⱼ ∂G(xᵢ, ξ)/∂nᵢ dS = nᵢ,ₘ` (the generalised normal `(n, (c − G) × n)`).
//!
//! The Rankine parts `1/r` and `1/r₁` are integrated over each triangle exactly (the edge
//! logarithms and the solid angle), the wave part at the centroids. Then
//! `A_lm − (i/ω) B_lm = −ρ Σᵢ φₘ(xᵢ) nᵢ,ₗ Aᵢ`. At `ω = ∞` the surface condition is `φ = 0`:
//! `G = 1/r − 1/r₁`, and `B = 0`.
//!
//! [`natural_radiation`] finds the hull's rest draft, its hydrostatic stiffness and the
//! natural frequency of heave, roll and pitch (`ω = √(C/(M + A(ω)))`, by fixed point), and
//! returns the coefficients there, with surge, sway and yaw at `ω = 0` (no restoring force:
//! no natural frequency; a drift or a turn is slow, and radiates nothing): what
//! `hull_rapier` uses by default. The cost is a dense
//! complex solve per frequency, `O(N³)` for `N` submerged triangles (hundreds: about a
//! second in all for 700), once per hull and loading.

mod special;

use alloc::vec::Vec;

use nalgebra::{
    Complex, DMatrix, Isometry3, Matrix3, Matrix6, Point3, SymmetricEigen, Translation3, UnitQuaternion, Vector3,
    Vector6,
};

use crate::HydrodynamicParams;
use crate::hull::Hull;
use crate::hydrostatics::Fluid;
use crate::radiation::RadiationCoefficients;
use crate::step::{BodyPose, Scratch, StepInput};
use crate::water::FlatWater;
use special::{abs, atan2, sqrt};

/// Why [`natural_radiation`] or [`PotentialFlow::new`] could not give coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum PotentialFlowError {
    /// The hull cannot carry the mass (it sinks whole), or the mass is not positive.
    DoesNotFloat,
    /// No submerged triangle with a positive area: nothing to solve on.
    NoSubmergedPanels,
    /// A degree of freedom has no positive stiffness (heave, roll or pitch unstable at rest):
    /// it has no natural frequency.
    Unstable {
        /// The degree of freedom, `"y"`, `"rx"` or `"rz"`.
        dof: &'static str,
    },
    /// The linear system is singular (a degenerate mesh).
    Singular,
    /// More triangles than the caller's limit allows (the solve costs `O(N³)`).
    TooManyPanels {
        /// The triangles there are.
        count: usize,
        /// The limit.
        limit: usize,
    },
}

impl core::fmt::Display for PotentialFlowError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::DoesNotFloat => f.write_str("the hull cannot carry the mass: it does not float"),
            Self::NoSubmergedPanels => f.write_str("no submerged triangle to solve the potential flow on"),
            Self::Unstable { dof } => write!(f, "{dof} has no positive stiffness at rest: no natural frequency"),
            Self::Singular => f.write_str("the potential-flow system is singular (a degenerate mesh?)"),
            Self::TooManyPanels { count, limit } => write!(
                f,
                "{count} triangles, over the limit of {limit} for a solve at insertion: compute the coefficients offline with natural_radiation and set them"
            ),
        }
    }
}

/// One constant-source triangle.
#[derive(Clone, Copy, Debug)]
struct Panel {
    corners: [Point3<f64>; 3],
    centroid: Point3<f64>,
    normal: Vector3<f64>,
    area: f64,
    /// `(n, (c − G) × n)`.
    modes: [f64; 6],
}

/// The Rankine influences of one source triangle on a field point: `(∫ 1/r dS, ∇ ∫ 1/r dS)`,
/// exactly: `φ = Σₖ dₖ Lₖ − h Ω`, `∇φ = −Σₖ mₖ Lₖ − Ω n`, with `Lₖ = ln((rₐ + r_b + l)/(rₐ + r_b − l))`
/// over edge `k` (length `l`, in-plane outward normal `mₖ`, signed distance `dₖ` of the
/// projected point inside), `h` the point's height over the plane along `n` and `Ω` the
/// signed solid angle (positive seen from the `n` side). `on_plane`: the point is the
/// triangle's own centroid (the solid angle's jump is the caller's).
fn triangle_source(p: &Point3<f64>, corners: &[Point3<f64>; 3], on_plane: bool) -> (f64, Vector3<f64>) {
    let [a, b, c] = corners;
    let doubled = (b - a).cross(&(c - a));
    let normal = doubled.normalize();
    let mut phi = 0.0;
    let mut gradient = Vector3::zeros();
    for k in 0..3 {
        let (s, e) = (corners[k], corners[(k + 1) % 3]);
        let edge = e - s;
        let l = edge.norm();
        if l == 0.0 {
            continue;
        }
        let m = edge.cross(&normal) / l;
        let (ra, rb) = ((s - p).norm(), (e - p).norm());
        let log = special::ln((ra + rb + l) / (ra + rb - l).max(1e-300 * l));
        phi += (s - p).dot(&m) * log;
        gradient -= m * log;
    }
    if !on_plane {
        let (va, vb, vc) = (a - p, b - p, c - p);
        let (la, lb, lc) = (va.norm(), vb.norm(), vc.norm());
        let det = va.dot(&vb.cross(&vc));
        let denominator = la * lb * lc + va.dot(&vb) * lc + va.dot(&vc) * lb + vb.dot(&vc) * la;
        let omega = -2.0 * atan2(det, denominator);
        let h = (p - a).dot(&normal);
        phi -= h * omega;
        gradient -= normal * omega;
    }
    (phi, gradient)
}

/// A hull's submerged triangles at rest, with the frequency-independent parts of the
/// boundary-element system: see the module docs.
#[derive(Clone, Debug)]
pub struct PotentialFlow {
    panels: Vec<Panel>,
    /// `∫ⱼ 1/r` and `∂/∂nᵢ ∫ⱼ 1/r` (with `−2π` on the diagonal), then the same for `1/r₁`.
    direct: [DMatrix<f64>; 2],
    image: [DMatrix<f64>; 2],
}

impl PotentialFlow {
    /// The system for `triangles` (world frame at rest, `Y` up, the water surface at
    /// `y = 0`, corners counter-clockwise seen from the water), the modes about `center` (the
    /// centre of mass). Triangles of zero area are skipped.
    pub fn new(triangles: &[[Point3<f64>; 3]], center: &Point3<f64>) -> Result<Self, PotentialFlowError> {
        let panels: Vec<Panel> = triangles
            .iter()
            .filter_map(|&corners| {
                let [a, b, c] = corners;
                let doubled = (b - a).cross(&(c - a));
                let area = 0.5 * doubled.norm();
                if area.is_nan() || area <= 0.0 {
                    return None;
                }
                let normal = doubled / (2.0 * area);
                let centroid = Point3::from((a.coords + b.coords + c.coords) / 3.0);
                let moment = (centroid - center).cross(&normal);
                let modes = [normal.x, normal.y, normal.z, moment.x, moment.y, moment.z];
                Some(Panel { corners, centroid, normal, area, modes })
            })
            .collect();
        let n = panels.len();
        if n == 0 {
            return Err(PotentialFlowError::NoSubmergedPanels);
        }
        let mut direct = [DMatrix::zeros(n, n), DMatrix::zeros(n, n)];
        let mut image = [DMatrix::zeros(n, n), DMatrix::zeros(n, n)];
        let mirror = |p: &Point3<f64>| Point3::new(p.x, -p.y, p.z);
        for (i, field) in panels.iter().enumerate() {
            for (j, source) in panels.iter().enumerate() {
                let (phi, gradient) = triangle_source(&field.centroid, &source.corners, i == j);
                direct[0][(i, j)] = phi;
                direct[1][(i, j)] = if i == j { -2.0 * core::f64::consts::PI } else { gradient.dot(&field.normal) };
                let (phi, gradient) = triangle_source(&field.centroid, &source.corners.map(|c| mirror(&c)), false);
                image[0][(i, j)] = phi;
                image[1][(i, j)] = gradient.dot(&field.normal);
            }
        }
        Ok(Self { panels, direct, image })
    }

    /// How many triangles the system has.
    pub fn panel_count(&self) -> usize {
        self.panels.len()
    }

    /// The added mass `A(ω)` and wave damping `B(ω)` (kg…, N·s/m…; rows and columns
    /// `x, y, z, rx, ry, rz` about the centre), at the angular frequency `omega` (rad/s;
    /// `f64::INFINITY` for the infinite-frequency limit and `0` for the zero-frequency one,
    /// where `B = 0`) in water of `density` (kg/m³) under `gravity` (m/s²).
    pub fn coefficients(
        &self,
        omega: f64,
        density: f64,
        gravity: f64,
    ) -> Result<(Matrix6<f64>, Matrix6<f64>), PotentialFlowError> {
        let n = self.panels.len();
        let infinite = !omega.is_finite();
        let sign = if infinite { -1.0 } else { 1.0 };
        let mut s = DMatrix::<Complex<f64>>::zeros(n, n);
        let mut d = DMatrix::<Complex<f64>>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                s[(i, j)] = Complex::new(self.direct[0][(i, j)] + sign * self.image[0][(i, j)], 0.0);
                d[(i, j)] = Complex::new(self.direct[1][(i, j)] + sign * self.image[1][(i, j)], 0.0);
            }
        }
        // At ω = 0 the surface is a rigid lid: G = 1/r + 1/r₁, and no wave part.
        if !infinite && omega > 0.0 {
            self.add_wave_part(omega * omega / gravity, &mut s, &mut d);
        }
        let rhs = DMatrix::<Complex<f64>>::from_fn(n, 6, |i, m| Complex::new(self.panels[i].modes[m], 0.0));
        let sigma = d.lu().solve(&rhs).ok_or(PotentialFlowError::Singular)?;
        let phi = s * sigma;
        let mut added = Matrix6::zeros();
        let mut damping = Matrix6::zeros();
        for l in 0..6 {
            for m in 0..6 {
                let z: Complex<f64> =
                    self.panels.iter().enumerate().map(|(i, p)| phi[(i, m)] * (p.modes[l] * p.area)).sum();
                added[(l, m)] = -density * z.re;
                damping[(l, m)] = if infinite { 0.0 } else { -density * omega * z.im };
            }
        }
        if !added.iter().chain(damping.iter()).all(|x| x.is_finite()) {
            return Err(PotentialFlowError::Singular);
        }
        Ok((added, damping))
    }

    /// The wave part of `G` at wave number `k`, centroid to centroid (area-weighted).
    fn add_wave_part(&self, k: f64, s: &mut DMatrix<Complex<f64>>, d: &mut DMatrix<Complex<f64>>) {
        use core::f64::consts::PI;
        let n = self.panels.len();
        for i in 0..n {
            for j in i..n {
                let (pi, pj) = (&self.panels[i], &self.panels[j]);
                let dx = pi.centroid.x - pj.centroid.x;
                let dz = pi.centroid.z - pj.centroid.z;
                let horizontal = sqrt(dx * dx + dz * dz);
                let x = k * horizontal;
                let y = (-k * (pi.centroid.y + pj.centroid.y)).max(0.0);
                let f = special::wave_term(x, y);
                let step = 1e-5 * x.max(1.0);
                let f_x = (special::wave_term(x + step, y) - special::wave_term(abs(x - step), y)) / (2.0 * step);
                let (j0, j1) = special::bessel_j(x);
                let decay = special::exp(-y);
                let g = Complex::new(2.0 * k * f, 2.0 * PI * k * decay * j0);
                // ∂G/∂R, and ∂G/∂y (the field point's height; the same for either end) but for
                // its part 2K/r₁ (∂G/∂y = K G + 2K/r₁, from ∂F/∂Y = −F − 1/√(X² + Y²)): that
                // part is as singular as the image source and is taken from its exact
                // integral below, not at the centroid.
                let g_r = Complex::new(2.0 * k * k * f_x, -2.0 * PI * k * k * decay * j1);
                let g_y = Complex::new(2.0 * k * k * f, 2.0 * PI * k * k * decay * j0);
                let (ux, uz) = if horizontal > 0.0 { (dx / horizontal, dz / horizontal) } else { (0.0, 0.0) };
                let dn_i = g_r * (ux * pi.normal.x + uz * pi.normal.z) + g_y * pi.normal.y;
                let dn_j = g_r * (-ux * pj.normal.x - uz * pj.normal.z) + g_y * pj.normal.y;
                s[(i, j)] += g * pj.area;
                d[(i, j)] += dn_i * pj.area + 2.0 * k * self.image[0][(i, j)] * pi.normal.y;
                if i != j {
                    s[(j, i)] += g * pi.area;
                    d[(j, i)] += dn_j * pi.area + 2.0 * k * self.image[0][(j, i)] * pj.normal.y;
                }
            }
        }
    }
}

/// A hull's radiation coefficients at its natural frequencies (see [`natural_radiation`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NaturalRadiation {
    /// `A` and `B`, body frame at rest, about the centre of mass, made symmetric positive
    /// semi-definite.
    pub coefficients: RadiationCoefficients<f64>,
    /// The frequency each column was evaluated at, rad/s (`x, y, z, rx, ry, rz`): the natural
    /// frequency of heave, roll and pitch; zero for surge, sway and yaw (no restoring force:
    /// slow motions, where `B = 0` and `A` is manoeuvring theory's rigid-lid added mass).
    pub frequencies: [f64; 6],
    /// The natural periods of heave, roll and pitch, s, each alone: `2π √((M + A)/C)`.
    pub periods: [f64; 3],
    /// Their damping ratios `B / (2 √(C (M + A)))`.
    pub damping_ratios: [f64; 3],
    /// The hydrostatic stiffness of heave (N/m), roll and pitch (N·m/rad) at rest.
    pub stiffness: [f64; 3],
    /// The body origin's height at rest over the water, m (upright).
    pub rest_height: f64,
}

/// The degrees of freedom with a stiffness: heave, roll, pitch (indices into `x, y, z, rx, ry, rz`).
const RESTORING: [(usize, &str); 3] = [(1, "y"), (3, "rx"), (5, "rz")];

/// The radiation coefficients of a body made of `hulls` (body frame; one for most boats,
/// two for a catamaran, solved together so that they interact) floating upright at rest in
/// still water of `fluid`, with `mass` (kg) at `center_of_mass` (body frame) and `inertia`
/// (kg·m², body frame, about the centre of mass), each column at its natural frequency (see
/// the module docs). The body's heel and trim at rest are taken as zero (its centre of mass
/// over its centre of buoyancy).
pub fn natural_radiation(
    hulls: &[Hull<'_, f64>],
    mass: f64,
    center_of_mass: &Point3<f64>,
    inertia: &Matrix3<f64>,
    fluid: &Fluid<f64>,
) -> Result<NaturalRadiation, PotentialFlowError> {
    if !(mass > 0.0 && mass.is_finite()) || hulls.is_empty() {
        return Err(PotentialFlowError::DoesNotFloat);
    }
    let weight = mass * fluid.gravity;
    let water = FlatWater::new(0.0);
    let mut scratches: Vec<Scratch<f64>> = hulls.iter().map(Scratch::new).collect();
    let params = HydrodynamicParams::none();
    // The water's wrench on the body with its origin at `height` over the water, turned by
    // `rotation` about its centre of mass, which stays over the world origin.
    let wrench = |height: f64, rotation: UnitQuaternion<f64>, scratches: &mut [Scratch<f64>], keep: bool| {
        let com_ws = Point3::new(0.0, height + center_of_mass.y, 0.0);
        let origin = com_ws - rotation * center_of_mass.coords;
        let pose = BodyPose::new(Isometry3::from_parts(Translation3::from(origin.coords), rotation), *center_of_mass);
        let input = StepInput::new(pose, &water).fluid(*fluid).params(params);
        let mut total = crate::Wrench::zero();
        for (hull, scratch) in hulls.iter().zip(scratches.iter_mut()) {
            let forces = if keep { scratch.compute_with_pieces(hull, &input) } else { scratch.compute(hull, &input) };
            total += forces.map_err(|_| PotentialFlowError::DoesNotFloat)?.breakdown.total();
        }
        Ok::<_, PotentialFlowError>(total)
    };
    // The rest height by bisection on the buoyancy, between all dry and all under water.
    let top = hulls.iter().map(|h| h.properties().bounds_max.y).fold(f64::MIN, f64::max);
    let bottom = hulls.iter().map(|h| h.properties().bounds_min.y).fold(f64::MAX, f64::min);
    let size = hulls.iter().map(|h| (h.properties().bounds_max - h.properties().bounds_min).norm()).fold(0.0, f64::max);
    let upright = UnitQuaternion::identity();
    let (mut low, mut high) = (-top - 1e-9, -bottom + 1e-9);
    if wrench(low, upright, &mut scratches, false)?.force.y < weight {
        return Err(PotentialFlowError::DoesNotFloat);
    }
    for _ in 0..200 {
        let mid = 0.5 * (low + high);
        if wrench(mid, upright, &mut scratches, false)?.force.y > weight {
            low = mid;
        } else {
            high = mid;
        }
        if high - low < 1e-12 * (1.0 + size) {
            break;
        }
    }
    let height = 0.5 * (low + high);
    // Hydrostatic stiffness by central differences (gravity acts at G: no moment about it).
    let (dy, da) = (1e-4 * size, 1e-4);
    let heave = (wrench(height - dy, upright, &mut scratches, false)?.force.y
        - wrench(height + dy, upright, &mut scratches, false)?.force.y)
        / (2.0 * dy);
    let turn = |axis: Vector3<f64>, angle: f64| UnitQuaternion::from_scaled_axis(axis * angle);
    let roll = (wrench(height, turn(Vector3::x(), -da), &mut scratches, false)?.torque.x
        - wrench(height, turn(Vector3::x(), da), &mut scratches, false)?.torque.x)
        / (2.0 * da);
    let pitch = (wrench(height, turn(Vector3::z(), -da), &mut scratches, false)?.torque.z
        - wrench(height, turn(Vector3::z(), da), &mut scratches, false)?.torque.z)
        / (2.0 * da);
    let stiffness = [heave, roll, pitch];
    // The submerged triangles at rest, world frame.
    wrench(height, upright, &mut scratches, true)?;
    let com_ws = Point3::new(0.0, height + center_of_mass.y, 0.0);
    let mut triangles: Vec<[Point3<f64>; 3]> = Vec::new();
    for (hull, scratch) in hulls.iter().zip(&scratches) {
        let pieces = scratch.submerged(hull).map_err(|_| PotentialFlowError::NoSubmergedPanels)?;
        triangles.extend(pieces.iter().map(|t| t.points.map(|c| com_ws + c)));
    }
    let flow = PotentialFlow::new(&triangles, &com_ws)?;
    let mut generalised = Matrix6::zeros();
    generalised.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * mass));
    generalised.fixed_view_mut::<3, 3>(3, 3).copy_from(inertia);
    let (infinite, _) = flow.coefficients(f64::INFINITY, fluid.density, fluid.gravity)?;
    let mut added = Matrix6::zeros();
    let mut damping = Matrix6::zeros();
    let mut frequencies = [0.0; 6];
    let (mut periods, mut ratios) = ([0.0; 3], [0.0; 3]);
    for (r, &(dof, name)) in RESTORING.iter().enumerate() {
        let c = stiffness[r];
        if c.is_nan() || c <= 0.0 {
            return Err(PotentialFlowError::Unstable { dof: name });
        }
        let m = generalised[(dof, dof)];
        // The fixed point of ω = √(C/(M + A(ω))) by the secant method on
        // g(ω) = ω − √(C/(M + A(ω))), from the infinite-frequency estimate, to 1e-4 of ω
        // (the period to 0.01 %: far below the method's own error).
        let residual =
            |omega: f64, solution: &(Matrix6<f64>, Matrix6<f64>)| omega - sqrt(c / (m + solution.0[(dof, dof)]));
        let mut omega = sqrt(c / (m + infinite[(dof, dof)]));
        let mut solution = flow.coefficients(omega, fluid.density, fluid.gravity)?;
        let mut g = residual(omega, &solution);
        let mut previous: Option<(f64, f64)> = None;
        for _ in 0..30 {
            if abs(g) <= 1e-4 * omega {
                break;
            }
            let next = match previous {
                Some((w0, g0)) if g != g0 => omega - g * (omega - w0) / (g - g0),
                _ => omega - g,
            };
            // Keep the step within a factor of two: A(ω) is not monotonic.
            let next = next.clamp(0.5 * omega, 2.0 * omega);
            previous = Some((omega, g));
            omega = next;
            solution = flow.coefficients(omega, fluid.density, fluid.gravity)?;
            g = residual(omega, &solution);
        }
        let (a, b) = solution;
        added.set_column(dof, &a.column(dof));
        damping.set_column(dof, &b.column(dof));
        frequencies[dof] = omega;
        periods[r] = 2.0 * core::f64::consts::PI / omega;
        ratios[r] = b[(dof, dof)] / (2.0 * sqrt(c * (m + a[(dof, dof)])));
    }
    // Surge, sway and yaw have no restoring force: a boat's motion in them is mostly slow
    // (drift, turning), where radiation damps nothing, B(0) = 0, and the inertia is the
    // rigid-lid added mass A(0) of manoeuvring theory.
    // Their rows and columns of B are zero: the damping that couples a slow motion to an
    // oscillating one (surge–pitch, sway–roll) acts at the oscillation's frequency only, and
    // applied to a steady speed it would brake or pitch a boat under way.
    let (a, _) = flow.coefficients(0.0, fluid.density, fluid.gravity)?;
    for dof in [0, 2, 4] {
        added.set_column(dof, &a.column(dof));
        damping.set_column(dof, &Vector6::zeros());
        damping.set_row(dof, &Vector6::zeros().transpose());
        frequencies[dof] = 0.0;
    }
    let coefficients = RadiationCoefficients::new(nearest_semidefinite(&added), nearest_semidefinite(&damping))
        .map_err(|_| PotentialFlowError::Singular)?;
    Ok(NaturalRadiation { coefficients, frequencies, periods, damping_ratios: ratios, stiffness, rest_height: height })
}

/// The symmetric positive semi-definite matrix nearest `m` (Frobenius): its symmetric part
/// with the negative eigenvalues set to zero. Columns taken at different frequencies can
/// miss definiteness by a little.
fn nearest_semidefinite(m: &Matrix6<f64>) -> Matrix6<f64> {
    let eigen = SymmetricEigen::new((m + m.transpose()) * 0.5);
    let clipped = eigen.eigenvalues.map(|e| e.max(0.0));
    eigen.eigenvectors * Matrix6::from_diagonal(&clipped) * eigen.eigenvectors.transpose()
}
