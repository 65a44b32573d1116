//! Gerstner (trochoidal) waves: sharper crests, flatter troughs.
//!
//! A water particle whose rest position is `p₀ = (x₀, z₀)` sits at
//! `p = p₀ − Σ bᵢ dᵢ sin θᵢ(p₀)`, `y = mean + Σ aᵢ cos θᵢ(p₀)`, with the phase `θ` of
//! [`WaveComponent::phase_at`] and horizontal amplitude `bᵢ = Q aᵢ` for the steepness
//! `Q ∈ [0, 1]` (`Q = 0`: Airy waves; `Q = 1`: Gerstner's trochoid, whose crest is a cusp
//! when `k a = 1`).
//!
//! The elevation at a world point `p` needs the rest position first: solve
//! `p₀ − D(p₀) = p` by Newton's method, with Jacobian `J = I − Σ bᵢ kᵢ cos θᵢ dᵢ dᵢᵀ`. The
//! map is one-to-one (no looping crests) when `Σ bᵢ kᵢ < 1`, which the constructor
//! requires; then `J`'s eigenvalues are at least `1 − Σ bᵢ kᵢ > 0` and Newton converges from
//! `p₀ = p`. The iteration count is fixed ([`GerstnerWaves::with_iterations`], default 4)
//! so that the result is deterministic and branch-free.
//!
//! Deep water only. Orbital velocity: `Σ aᵢ ωᵢ e^{kᵢζ} (Q cos θᵢ dᵢ, sin θᵢ)` with
//! `ζ = min(y − η, 0)`, the particle velocity at the surface decayed with depth below it.

use nalgebra::{Matrix2, Point3, Vector2, Vector3};

use super::airy::{require_valid_components, wave_elevation_bounds};
use super::{WaterSurface, WaveComponent, require};
use crate::Real;
use crate::error::WaterError;

/// Trochoidal waves over a mean level, deep water.
#[derive(Clone, Debug, PartialEq)]
pub struct GerstnerWaves<T, S> {
    components: S,
    mean_level: T,
    steepness: T,
    iterations: u32,
}

impl<T: Real, S: AsRef<[WaveComponent<T>]>> GerstnerWaves<T, S> {
    /// Trochoidal waves made of `components` (deep-water dispersion) over `mean_level`
    /// (m), with steepness `Q ∈ [0, 1]`.
    ///
    /// Errors when `Q` is outside `[0, 1]` or when `Σ Q aᵢ kᵢ ≥ 1` (the crests would loop
    /// over themselves and the surface would not be a height field).
    pub fn new(components: S, mean_level: T, steepness: T) -> Result<Self, WaterError> {
        require(mean_level.is_finite(), "mean_level", "must be finite")?;
        require(
            steepness.is_finite() && steepness >= T::zero() && steepness <= T::one(),
            "steepness",
            "must be in [0, 1]",
        )?;
        require_valid_components(components.as_ref())?;
        let slope = components.as_ref().iter().fold(T::zero(), |s, c| s + steepness * c.amplitude * c.wavenumber);
        require(slope < T::one(), "steepness", "Σ Q·a·k must be below 1, or the crests loop over themselves")?;
        Ok(Self { components, mean_level, steepness, iterations: 4 })
    }

    /// Sets the number of Newton iterations of the horizontal inversion (at least 1).
    pub fn with_iterations(mut self, iterations: u32) -> Self {
        self.iterations = iterations.max(1);
        self
    }

    /// The components.
    pub fn components(&self) -> &[WaveComponent<T>] {
        self.components.as_ref()
    }

    /// The steepness `Q`.
    pub fn steepness(&self) -> T {
        self.steepness
    }

    /// The rest position `p₀` of the particle now at world `(x, z)`.
    pub fn rest_position(&self, x: T, z: T, time: T) -> Vector2<T> {
        let target = Vector2::new(x, z);
        let mut p0 = target;
        for _ in 0..self.iterations {
            let mut displacement = Vector2::zeros();
            let mut jacobian = Matrix2::identity();
            for c in self.components.as_ref() {
                let theta = c.phase_at(p0.x, p0.y, time);
                let b = self.steepness * c.amplitude;
                displacement -= c.direction * (b * theta.sin());
                jacobian -= c.direction * c.direction.transpose() * (b * c.wavenumber * theta.cos());
            }
            let residual = p0 + displacement - target;
            // J is symmetric positive definite (see the module docs): solve J δ = r directly.
            let det = jacobian.m11 * jacobian.m22 - jacobian.m12 * jacobian.m21;
            let delta = Vector2::new(
                jacobian.m22 * residual.x - jacobian.m12 * residual.y,
                jacobian.m11 * residual.y - jacobian.m21 * residual.x,
            ) / det;
            p0 -= delta;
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
            p -= c.direction * (self.steepness * c.amplitude * theta.sin());
            eta += c.amplitude * theta.cos();
        }
        (p, eta)
    }
}

impl<T: Real, S: AsRef<[WaveComponent<T>]>> WaterSurface<T> for GerstnerWaves<T, S> {
    fn elevation(&self, x: T, z: T, time: T) -> Result<T, WaterError> {
        if !(x.is_finite() && z.is_finite()) {
            return Err(WaterError::NonFiniteQuery);
        }
        let p0 = self.rest_position(x, z, time);
        Ok(self.surface_point(p0, time).1)
    }

    /// `mean ± Σ aᵢ` (the particles' heights), widened for the rounding of the sum.
    fn elevation_bounds(&self) -> Option<(T, T)> {
        wave_elevation_bounds(self.mean_level, self.components.as_ref())
    }

    fn velocity(&self, point: &Point3<T>, time: T) -> Vector3<T> {
        let p0 = self.rest_position(point.x, point.z, time);
        let (_, eta) = self.surface_point(p0, time);
        let zeta = (point.y - eta).min(T::zero());
        let mut u = Vector3::zeros();
        for c in self.components.as_ref() {
            let theta = c.phase_at(p0.x, p0.y, time);
            let speed = c.amplitude * c.angular_frequency * (c.wavenumber * zeta).exp();
            let horizontal = self.steepness * speed * theta.cos();
            u += Vector3::new(horizontal * c.direction.x, speed * theta.sin(), horizontal * c.direction.y);
        }
        u
    }
}
