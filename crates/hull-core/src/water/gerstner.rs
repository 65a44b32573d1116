//! Gerstner (trochoidal) waves: sharper crests, flatter troughs.
//!
//! A water particle whose rest position is `p₀ = (x₀, z₀)` sits at
//! `p = p₀ − Σ bᵢ dᵢ sin θᵢ(p₀)`, `y = mean + Σ (aᵢ cos θᵢ(p₀) + sᵢ)`, with the phase `θ` of
//! [`WaveComponent::phase_at`], horizontal amplitude `bᵢ = Q aᵢ` for the steepness
//! `Q ∈ [0, 1]` (`Q = 0`: Airy waves; `Q = 1`: Gerstner's trochoid, whose crest is a cusp
//! when `k a = 1`) and the set-up `sᵢ = Q kᵢ aᵢ² / 2`.
//!
//! **The mean level.** The horizontal displacement crowds the particles under the crests and
//! spreads them under the troughs, so without the set-up the surface averaged over `(x, z)`
//! would sit `Σ Q kᵢ aᵢ²/2` below the particles' mean (exactly, for one component; to third
//! order in the slopes for several). The set-up `sᵢ` compensates it: the surface's spatial
//! mean is [`GerstnerWaves::mean_level`], as for Airy waves, and the crest of a single
//! component stands `a + s` above it, the trough `a − s` below.
//!
//! **The height at `(x, z)`** needs the rest position first: the root of
//! `F(p₀) = p₀ − Σ bᵢ dᵢ sin θᵢ(p₀) − p`. `F` is the gradient of
//! `Φ(p₀) = |p₀|²/2 + Σ (bᵢ/kᵢ) cos θᵢ(p₀) − p · p₀`, whose Hessian
//! `J = I − Σ bᵢ kᵢ cos θᵢ dᵢ dᵢᵀ` has eigenvalues in `[1 − S, 1 + S]`, `S = Σ bᵢ kᵢ`:
//! for `S < 1` the root is unique (no looping crests) and `J` is never singular. Newton's
//! method, safeguarded by halving any step that does not reduce `|F|` (the Newton direction
//! always descends `|F|²`), converges from `p₀ = p` for every `S < 1`, quadratically near the
//! root. It stops when `|F|` is at rounding level or after [`MAX_NEWTON_STEPS`]; the height
//! error is at most `Σ aᵢkᵢ |F| / (1 − S)`. The constructor refuses `S >` [`MAX_SLOPE`], where
//! the crest's curvature makes the surface ill-conditioned (`1/(1 − S)` amplifies rounding).
//! The same query always takes the same path: deterministic.
//!
//! Deep water only. **Velocity**: linear theory's, `Σ aᵢ ωᵢ e^{kᵢζ} (cos θᵢ dᵢ, sin θᵢ)` at the
//! particle's phase `θᵢ(p₀)`, with `ζ = min(y − η, 0)`: the particle velocity of the
//! trochoid at `Q = 1` and Airy's at `Q = 0`. **Pressure** ([`WavePressure::Linear`], the
//! default): `p = ρ g (−(y − mean) + Σ (aᵢ cos θᵢ(p₀) + sᵢ) e^{kᵢζ})`, zero on the surface and
//! hydrostatic under the mean level far below; linear theory's at `Q = 0`.

use nalgebra::{Matrix2, Point3, Vector2, Vector3};

use super::airy::{DecayProfile, require_valid_components, wave_elevation_bounds};
use super::{QUERY_LANES, WaterSurface, WaveComponent, WavePressure, require};
use crate::error::WaterError;
use crate::{Real, trig};

/// The largest `S = Σ Q aᵢ kᵢ` [`GerstnerWaves::new`] accepts. At it the height is still
/// found to rounding level (1e-9 m in f64; tested), but `1/(1 − S) = 100` amplifies rounding,
/// and the crest is within 1 % of a cusp.
pub const MAX_SLOPE: f64 = 0.99;

/// The most Newton steps of the rest-position search (about 3 to 6 at `S ≤ 0.9`, up to
/// about 20 near [`MAX_SLOPE`], where the first steps are shortened).
pub const MAX_NEWTON_STEPS: u32 = 60;

/// Trochoidal waves over a mean level, deep water.
#[derive(Clone, Debug, PartialEq)]
pub struct GerstnerWaves<T, S> {
    components: S,
    mean_level: T,
    steepness: T,
    pressure: WavePressure,
}

impl<T: Real, S: AsRef<[WaveComponent<T>]>> GerstnerWaves<T, S> {
    /// Trochoidal waves made of `components` (deep-water dispersion) over `mean_level`
    /// (m, the surface's spatial mean), with steepness `Q ∈ [0, 1]`.
    ///
    /// Errors when `Q` is outside `[0, 1]` or when `Σ Q aᵢ kᵢ >` [`MAX_SLOPE`] (at 1 the
    /// crests would loop over themselves and the surface would not be a height field).
    pub fn new(components: S, mean_level: T, steepness: T) -> Result<Self, WaterError> {
        require(mean_level.is_finite(), "mean_level", "must be finite")?;
        require(
            steepness.is_finite() && steepness >= T::zero() && steepness <= T::one(),
            "steepness",
            "must be in [0, 1]",
        )?;
        require_valid_components(components.as_ref())?;
        let slope = components.as_ref().iter().fold(T::zero(), |s, c| s + steepness * c.amplitude * c.wavenumber);
        require(
            slope <= T::lit(MAX_SLOPE),
            "steepness",
            "Σ Q·a·k must be at most 0.99 (at 1 the crests loop over themselves): lower Q or the amplitudes",
        )?;
        Ok(Self { components, mean_level, steepness, pressure: WavePressure::Linear })
    }

    /// Sets the pressure model ([`WavePressure`]; linear theory's by default).
    pub fn with_pressure(mut self, pressure: WavePressure) -> Self {
        self.pressure = pressure;
        self
    }

    /// The pressure model.
    pub fn pressure(&self) -> WavePressure {
        self.pressure
    }

    /// The components.
    pub fn components(&self) -> &[WaveComponent<T>] {
        self.components.as_ref()
    }

    /// The steepness `Q`.
    pub fn steepness(&self) -> T {
        self.steepness
    }

    /// The surface's spatial mean, m.
    pub fn mean_level(&self) -> T {
        self.mean_level
    }

    /// The set-up of a component, `s = Q k a² / 2` (m; see the module docs).
    #[inline(always)]
    fn set_up(&self, c: &WaveComponent<T>) -> T {
        T::lit(0.5) * self.steepness * c.wavenumber * c.amplitude * c.amplitude
    }

    /// `F(p₀) = p₀ − Σ bᵢ dᵢ sin θᵢ(p₀) − target` and its Jacobian.
    #[inline]
    fn residual(&self, p0: Vector2<T>, target: Vector2<T>, time: T) -> (Vector2<T>, Matrix2<T>) {
        let mut r = p0 - target;
        let mut jacobian = Matrix2::identity();
        for c in self.components.as_ref() {
            let theta = c.phase_at(p0.x, p0.y, time);
            let b = self.steepness * c.amplitude;
            let (sin, cos) = trig::sin_cos(theta);
            r -= c.direction * (b * sin);
            jacobian -= c.direction * c.direction.transpose() * (b * c.wavenumber * cos);
        }
        (r, jacobian)
    }

    /// The rest position `p₀` of the particle now at world `(x, z)` (see the module docs).
    pub fn rest_position(&self, x: T, z: T, time: T) -> Vector2<T> {
        let target = Vector2::new(x, z);
        // Rounding level of |F|: the terms summed are up to |p| + Σ b.
        let reach = self.components.as_ref().iter().fold(T::zero(), |s, c| s + self.steepness * c.amplitude);
        let scale = x.abs().max(z.abs()) + reach + T::one();
        let count = T::lit(self.components.as_ref().len() as f64 + 2.0);
        let tolerance = T::lit(4.0) * T::default_epsilon() * scale * count;
        let mut p0 = target;
        let (mut r, mut jacobian) = self.residual(p0, target, time);
        for _ in 0..MAX_NEWTON_STEPS {
            let norm = r.norm();
            if norm <= tolerance || !norm.is_finite() {
                break;
            }
            // J is symmetric positive definite: solve J δ = r directly.
            let det = jacobian.m11 * jacobian.m22 - jacobian.m12 * jacobian.m21;
            let delta =
                Vector2::new(jacobian.m22 * r.x - jacobian.m12 * r.y, jacobian.m11 * r.y - jacobian.m21 * r.x) / det;
            // Halve the step until |F| decreases (at most 30 times: then the residual is at
            // rounding level and the search ends where it is).
            let mut step = T::one();
            let mut accepted = false;
            for _ in 0..30 {
                let candidate = p0 - delta * step;
                let (rc, jc) = self.residual(candidate, target, time);
                if rc.norm() < norm {
                    (p0, r, jacobian, accepted) = (candidate, rc, jc, true);
                    break;
                }
                step *= T::lit(0.5);
            }
            if !accepted {
                break;
            }
        }
        p0
    }

    /// The displaced surface point of the particle at rest position `p₀`: its world
    /// `(x, z)` and its elevation.
    pub fn surface_point(&self, p0: Vector2<T>, time: T) -> (Vector2<T>, T) {
        let mut p = p0;
        let mut eta = self.mean_level;
        for c in self.components.as_ref() {
            let theta = c.phase_at(p0.x, p0.y, time);
            let (sin, cos) = trig::sin_cos(theta);
            p -= c.direction * (self.steepness * c.amplitude * sin);
            eta += c.amplitude * cos + self.set_up(c);
        }
        (p, eta)
    }
}

impl<T: Real, S: AsRef<[WaveComponent<T>]>> WaterSurface<T> for GerstnerWaves<T, S> {
    fn elevation(&self, x: T, z: T, time: T) -> Result<T, WaterError> {
        if !(x.is_finite() && z.is_finite() && time.is_finite()) {
            return Err(WaterError::NonFiniteQuery);
        }
        let p0 = self.rest_position(x, z, time);
        Ok(self.surface_point(p0, time).1)
    }

    /// `mean + Σ sᵢ ± Σ aᵢ` (the particles' heights), widened for the rounding of the sum.
    fn elevation_bounds(&self) -> Option<(T, T)> {
        let set_up = self.components.as_ref().iter().fold(T::zero(), |s, c| s + self.set_up(c));
        wave_elevation_bounds(self.mean_level + set_up, self.components.as_ref())
    }

    fn velocity(&self, point: &Point3<T>, time: T) -> Vector3<T> {
        let p0 = self.rest_position(point.x, point.z, time);
        let (_, eta) = self.surface_point(p0, time);
        let zeta = (point.y - eta).min(T::zero());
        let mut u = Vector3::zeros();
        for c in self.components.as_ref() {
            let (sin, cos) = trig::sin_cos(c.phase_at(p0.x, p0.y, time));
            let speed = c.amplitude * c.angular_frequency * trig::exp_nonpositive(c.wavenumber * zeta);
            let horizontal = speed * cos;
            u += Vector3::new(horizontal * c.direction.x, speed * sin, horizontal * c.direction.y);
        }
        u
    }

    /// Linear pressure under the surface (see the module docs): the rest position is found
    /// again for the lanes under water.
    fn pressure_head_lanes(
        &self,
        x: &[T; QUERY_LANES],
        _y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        if self.pressure == WavePressure::SurfaceFollowing {
            return Ok(());
        }
        for l in 0..QUERY_LANES {
            let h = heads[l];
            if h >= T::zero() || !h.is_finite() {
                continue;
            }
            let p0 = self.rest_position(x[l], z[l], time);
            let mut correction = T::zero();
            for c in self.components.as_ref() {
                let (_, cos) = trig::sin_cos(c.phase_at(p0.x, p0.y, time));
                correction += (c.amplitude * cos + self.set_up(c)) * DecayProfile::new(c, None).deficit(h);
            }
            heads[l] = (h + correction).min(T::zero());
        }
        Ok(())
    }
}
