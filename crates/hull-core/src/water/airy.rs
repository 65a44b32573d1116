//! Linear (Airy) waves.
//!
//! Each component is `aᵢ cos θᵢ` with phase `θᵢ = kᵢ (dᵢ · (x, z)) − ωᵢ t + φᵢ`: amplitude
//! `a` (m), wavenumber `k = 2π/λ` (rad/m), unit direction of travel `d` in the XZ plane,
//! angular frequency `ω` (rad/s) from the dispersion relation `ω² = g k tanh(k D)` (deep
//! water, `D → ∞`: `ω² = g k`), phase `φ` (rad).
//!
//! Orbital velocity (linear theory): under a component,
//! `u_h = a ω cosh(k(ζ + D))/sinh(k D) · cos θ · d` and `u_y = a ω sinh(k(ζ + D))/sinh(k D) · sin θ`,
//! which in deep water is `a ω e^{kζ}` times `cos θ · d` and `sin θ`. The vertical coordinate
//! is Wheeler-stretched, `ζ = D (y − η)/(D + η)` (deep water: `ζ = y − η`, heights relative to
//! the mean level), so the velocity at the instantaneous surface is the linear-theory surface
//! velocity and does not grow exponentially in the crests. Points above the surface get the
//! surface velocity; points below the seabed the seabed's.

use nalgebra::{Point3, Vector2, Vector3};

use super::sampled::{AiryGrid, SampleRegion, SampledWaves, WaveSampling, sample_airy};
use super::{
    QUERY_LANES, WaterSurface, WavePressure, elevation_head_and_velocity_apart, heights_above_surface, require,
};
use crate::error::WaterError;
use crate::{Real, trig};

/// The wavenumber `k` (rad/m) of a linear wave of angular frequency `omega` (rad/s) in water
/// of `depth` (m; `None`: deep water, `k = ω²/g`) under `gravity` (m/s²): the root of the
/// dispersion relation `ω² = g k tanh(k d)`.
///
/// Newton's method on `f(k) = g k tanh(k d) − ω²` from the shallow/deep blend
/// `k₀ = k_∞ / √tanh(k_∞ d)` (`k_∞ = ω²/g`; exact in both limits); `f` is increasing and
/// convex in `k`, so after the first step the iterates decrease monotonically to the root. Stops when a step changes `k` by less than `4 ε k` (at most 50 steps;
/// about 3 in practice). Non-positive or non-finite inputs give NaN or 0 (the callers check).
pub fn dispersion_wavenumber(omega: f64, depth: Option<f64>, gravity: f64) -> f64 {
    use nalgebra::ComplexField as F;
    let deep = omega * omega / gravity;
    let Some(d) = depth else { return deep };
    if deep * d >= 18.0 || deep.is_nan() || d.is_nan() {
        // tanh(k d) = 1 to rounding: deep water (also catches NaN inputs).
        return deep;
    }
    let mut k = deep / F::sqrt(F::tanh(deep * d));
    for _ in 0..50 {
        let t = F::tanh(k * d);
        let f = gravity * k * t - omega * omega;
        let slope = gravity * (t + k * d * (1.0 - t * t));
        let step = f / slope;
        k -= step;
        if F::abs(step) <= 4.0 * f64::EPSILON * k || step.is_nan() {
            break;
        }
    }
    k
}

/// One linear wave component. Build it with [`WaveComponent::new`], which applies the
/// dispersion relation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaveComponent<T: nalgebra::Scalar> {
    /// Amplitude `a` (half the crest-to-trough height), m.
    pub amplitude: T,
    /// Wavenumber `k = 2π/λ`, rad/m.
    pub wavenumber: T,
    /// Unit direction of travel `(d_x, d_z)` in the XZ plane.
    pub direction: Vector2<T>,
    /// Angular frequency `ω`, rad/s.
    pub angular_frequency: T,
    /// Phase `φ`, rad.
    pub phase: T,
}

impl<T: Real> WaveComponent<T> {
    /// A component of `amplitude` (m) and `wavelength` (m) travelling at `direction` rad
    /// (measured from +X towards +Z), with `phase` (rad), in water of `depth` (m; `None`
    /// for deep water) under gravity `gravity` (m/s²).
    ///
    /// Errors when the amplitude is negative, the wavelength, depth or gravity not
    /// positive, or anything is not finite.
    pub fn new(
        amplitude: T,
        wavelength: T,
        direction: T,
        phase: T,
        depth: Option<T>,
        gravity: T,
    ) -> Result<Self, WaterError> {
        let finite = |v: T| v.is_finite();
        require(finite(amplitude) && amplitude >= T::zero(), "amplitude", "must be finite and non-negative")?;
        require(finite(wavelength) && wavelength > T::zero(), "wavelength", "must be finite and positive")?;
        require(finite(direction) && finite(phase), "direction/phase", "must be finite")?;
        require(finite(gravity) && gravity > T::zero(), "gravity", "must be finite and positive")?;
        if let Some(d) = depth {
            require(finite(d) && d > T::zero(), "depth", "must be finite and positive")?;
        }
        let k = T::two_pi() / wavelength;
        let omega = (gravity * k * depth.map_or(T::one(), |d| (k * d).tanh())).sqrt();
        Ok(Self {
            amplitude,
            wavenumber: k,
            direction: Vector2::new(direction.cos(), direction.sin()),
            angular_frequency: omega,
            phase,
        })
    }

    /// Whether every field is finite, the amplitude non-negative and the wavenumber positive.
    pub fn is_valid(&self) -> bool {
        [self.amplitude, self.wavenumber, self.angular_frequency, self.phase, self.direction.x, self.direction.y]
            .iter()
            .all(|v| v.is_finite())
            && self.amplitude >= T::zero()
            && self.wavenumber > T::zero()
    }

    /// Wavelength `λ = 2π/k`, m.
    pub fn wavelength(&self) -> T {
        T::two_pi() / self.wavenumber
    }

    /// Period `T = 2π/ω`, s.
    pub fn period(&self) -> T {
        T::two_pi() / self.angular_frequency
    }

    /// The phase `θ = k (d · (x, z)) − ω t + φ`, rad.
    #[inline(always)]
    pub fn phase_at(&self, x: T, z: T, time: T) -> T {
        self.wavenumber * (self.direction.x * x + self.direction.y * z) - self.angular_frequency * time + self.phase
    }
}

/// Bounds on `η = mean + Σ aᵢ cos θᵢ` (Airy and Gerstner): `mean ± Σ aᵢ`, widened by the
/// rounding of a sum of that many terms.
pub(crate) fn wave_elevation_bounds<T: Real>(mean: T, components: &[WaveComponent<T>]) -> Option<(T, T)> {
    let reach = components.iter().fold(T::zero(), |sum, c| sum + c.amplitude);
    let (lo, hi) = super::widen_for_rounding(mean - reach, mean + reach, mean.abs() + reach, 2 * components.len() + 2);
    (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
}

/// Checks every component ([`WaveComponent::is_valid`]).
pub(crate) fn require_valid_components<T: Real>(components: &[WaveComponent<T>]) -> Result<(), WaterError> {
    require(
        components.iter().all(WaveComponent::is_valid),
        "components",
        "every component needs finite values, amplitude ≥ 0 and wavenumber > 0",
    )
}

/// A sum of linear wave components over a mean level, in deep or finite-depth water.
///
/// `S` is the component storage: an array, a slice or (with `alloc`) a `Vec`.
#[derive(Clone, Debug, PartialEq)]
pub struct AiryWaves<T, S> {
    components: S,
    mean_level: T,
    depth: Option<T>,
    pressure: WavePressure,
    sampling: WaveSampling,
    /// The largest wavenumber, rad/m: the grid's spacing comes from it.
    max_wavenumber: T,
}

/// Above this `k D` the finite-depth profile equals the deep-water one to f64 rounding
/// (`tanh(18) = 1 − 5e-16`), and `cosh` would only risk overflow.
const DEEP_KD: f64 = 18.0;

/// The depth a component of wavenumber `k` feels: `Some(D)` when its finite-depth profiles
/// differ from the deep-water ones (`k D ≤ 18`), `None` in deep water or beyond.
#[inline(always)]
pub(crate) fn felt_depth<T: Real>(k: T, depth: Option<T>) -> Option<T> {
    depth.filter(|&d| (k * d).to_f64() <= DEEP_KD)
}

impl<T: Real, S: AsRef<[WaveComponent<T>]>> AiryWaves<T, S> {
    /// Waves made of `components` over `mean_level` (m), in water of `depth` (m below the
    /// mean level; `None` for deep water). The components' frequencies must have been
    /// computed for the same depth ([`WaveComponent::new`]).
    pub fn new(components: S, mean_level: T, depth: Option<T>) -> Result<Self, WaterError> {
        require(mean_level.is_finite(), "mean_level", "must be finite")?;
        if let Some(d) = depth {
            require(d.is_finite() && d > T::zero(), "depth", "must be finite and positive")?;
        }
        require_valid_components(components.as_ref())?;
        let max_wavenumber = components.as_ref().iter().fold(T::zero(), |k, c| k.max(c.wavenumber));
        Ok(Self {
            components,
            mean_level,
            depth,
            pressure: WavePressure::Linear,
            sampling: WaveSampling::default(),
            max_wavenumber,
        })
    }

    /// Sets how the step evaluates the waves at the hull's vertices ([`WaveSampling`]: on a
    /// grid around the body by default). Errors for a grid coarser than
    /// [`WaveSampling::MIN_CELLS_PER_WAVELENGTH`].
    pub fn with_sampling(mut self, sampling: WaveSampling) -> Result<Self, WaterError> {
        require(
            sampling.is_valid(),
            "sampling",
            "a grid needs at least 8 cells per wavelength (WaveSampling::MIN_CELLS_PER_WAVELENGTH)",
        )?;
        self.sampling = sampling;
        Ok(self)
    }

    /// How the step evaluates the waves ([`WaveSampling`]).
    pub fn sampling(&self) -> WaveSampling {
        self.sampling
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

    /// The mean level, m.
    pub fn mean_level(&self) -> T {
        self.mean_level
    }

    /// The water depth below the mean level, m (`None`: deep water).
    pub fn depth(&self) -> Option<T> {
        self.depth
    }

    #[inline(always)]
    fn elevation_unchecked(&self, x: T, z: T, time: T) -> T {
        let mut eta = self.mean_level;
        for c in self.components.as_ref() {
            eta += c.amplitude * trig::sin_cos(c.phase_at(x, z, time)).1;
        }
        eta
    }
}

impl<T: Real, S: AsRef<[WaveComponent<T>]>> WaterSurface<T> for AiryWaves<T, S> {
    #[inline]
    fn elevation(&self, x: T, z: T, time: T) -> Result<T, WaterError> {
        Ok(self.elevation_unchecked(x, z, time))
    }

    fn elevations(&self, points: &[Point3<T>], time: T, out: &mut [T]) -> Result<(), WaterError> {
        if out.len() < points.len() {
            return Err(WaterError::BufferTooSmall { needed: points.len(), got: out.len() });
        }
        // Component-outer order: each component's constants stay in registers over the
        // whole vertex array.
        out[..points.len()].fill(self.mean_level);
        for c in self.components.as_ref() {
            for (p, eta) in points.iter().zip(out.iter_mut()) {
                *eta += c.amplitude * trig::sin_cos(c.phase_at(p.x, p.z, time)).1;
            }
        }
        Ok(())
    }

    /// The sum in lanes (polynomial cosines as vector code), the same bits as one by one.
    #[inline]
    fn elevation_lanes(
        &self,
        x: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        out: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        *out = [self.mean_level; QUERY_LANES];
        for c in self.components.as_ref() {
            let theta: [T; QUERY_LANES] = core::array::from_fn(|l| c.phase_at(x[l], z[l], time));
            let (_, cos) = trig::sin_cos_lanes(&theta);
            for l in 0..QUERY_LANES {
                out[l] += c.amplitude * cos[l];
            }
        }
        Ok(())
    }

    /// `mean ± Σ aᵢ`, widened for the rounding of the sum.
    fn elevation_bounds(&self) -> Option<(T, T)> {
        wave_elevation_bounds(self.mean_level, self.components.as_ref())
    }

    fn velocity(&self, point: &Point3<T>, time: T) -> Vector3<T> {
        self.orbital_velocity(point, point.y - self.elevation_unchecked(point.x, point.z, time), time)
    }

    /// With the height the solver already has: no second elevation sum.
    #[inline]
    fn velocity_at(&self, point: &Point3<T>, height: T, time: T) -> Vector3<T> {
        self.orbital_velocity(point, height, time)
    }

    /// Deep water in lanes (vector code), the same bits as [`WaterSurface::velocity_at`]
    /// point by point; finite depth point by point.
    fn velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        heights: &[T; QUERY_LANES],
        time: T,
        out: &mut [Vector3<T>; QUERY_LANES],
    ) {
        if self.depth.is_some() {
            for l in 0..QUERY_LANES {
                out[l] = self.orbital_velocity(&Point3::new(x[l], y[l], z[l]), heights[l], time);
            }
            return;
        }
        let zeta: [T; QUERY_LANES] = core::array::from_fn(|l| heights[l].min(T::zero()));
        let mut u = [[T::zero(); QUERY_LANES]; 3];
        for c in self.components.as_ref() {
            let theta: [T; QUERY_LANES] = core::array::from_fn(|l| c.phase_at(x[l], z[l], time));
            let (sin, cos) = trig::sin_cos_lanes(&theta);
            let aw = c.amplitude * c.angular_frequency;
            for l in 0..QUERY_LANES {
                let speed = aw * trig::exp_nonpositive_unchecked(c.wavenumber * zeta[l]);
                let horizontal = speed * cos[l];
                u[0][l] += horizontal * c.direction.x;
                u[1][l] += speed * sin[l];
                u[2][l] += horizontal * c.direction.y;
            }
        }
        for l in 0..QUERY_LANES {
            out[l] = Vector3::new(u[0][l], u[1][l], u[2][l]);
        }
    }

    /// On a grid around the body when [`AiryWaves::sampling`] asks for one and it is cheaper
    /// than the direct sums (see [`WaveSampling`]).
    fn sample_grid<'d>(
        &self,
        region: &SampleRegion<T>,
        time: T,
        data: &'d mut [T],
    ) -> Result<Option<SampledWaves<'d, T>>, WaterError> {
        let WaveSampling::Grid { cells_per_wavelength } = self.sampling else { return Ok(None) };
        let waves = AiryGrid {
            components: self.components.as_ref(),
            mean_level: self.mean_level,
            depth: self.depth,
            pressure: self.pressure,
            cells_per_wavelength,
            max_wavenumber: self.max_wavenumber,
        };
        sample_airy(&waves, region, time, data)
    }

    /// Linear theory's pressure under the surface (with [`WavePressure::Linear`]): the
    /// height `h = y − η` becomes `h + Σ aᵢ cos θᵢ (1 − Zᵢ(ζ))`, the head of
    /// `p = ρ g (−y + Σ aᵢ Zᵢ(ζ) cos θᵢ)` (see [`WavePressure`]).
    fn pressure_head_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        if self.pressure == WavePressure::SurfaceFollowing {
            return Ok(());
        }
        // Every lane in vector code, the dry ones at ζ = 0 (a zero deficit); only the lanes
        // under water take the result (above the surface the head is the height).
        let wet: [bool; QUERY_LANES] = core::array::from_fn(|l| heads[l] < T::zero() && heads[l].is_finite());
        if !wet.iter().any(|&w| w) {
            return Ok(());
        }
        let zeta: [T; QUERY_LANES] = core::array::from_fn(|l| match wet[l] {
            // η − mean = (y − mean) − (y − η).
            true => stretched_depth(heads[l], (y[l] - self.mean_level) - heads[l], self.depth),
            false => T::zero(),
        });
        let mut correction = [T::zero(); QUERY_LANES];
        for c in self.components.as_ref() {
            let profile = DecayProfile::new(c, self.depth);
            let theta: [T; QUERY_LANES] = core::array::from_fn(|l| c.phase_at(x[l], z[l], time));
            let (_, cos) = trig::sin_cos_lanes(&theta);
            for l in 0..QUERY_LANES {
                correction[l] += c.amplitude * cos[l] * profile.deficit(zeta[l]);
            }
        }
        for l in 0..QUERY_LANES {
            if wet[l] {
                heads[l] = (heads[l] + correction[l]).min(T::zero());
            }
        }
        Ok(())
    }

    /// In deep water with the linear pressure, both from one phase, one sine and cosine and
    /// one exponential per component and point: the head's deficit `1 − e^{kζ}` and the
    /// velocity's `aω e^{kζ}` share `e^{kζ}` (both at `ζ = min(h, 0)`), which makes a velocity
    /// at every vertex cheaper than a second sum over the components at the vertices of the
    /// wet triangles. The same bits as [`WaterSurface::pressure_head_lanes`] and
    /// [`WaterSurface::velocity_lanes`] apart. Over finite depth, or with the
    /// surface-following pressure (no sum to share), the default.
    fn pressure_head_and_velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
        velocities: &mut [Vector3<T>; QUERY_LANES],
    ) -> Result<bool, WaterError> {
        if !self.sums_heads_with_velocities() {
            self.pressure_head_lanes(x, y, z, time, heads)?;
            return Ok(false);
        }
        self.heads_and_velocities(x, z, time, &[], heads, velocities);
        Ok(true)
    }

    /// In deep water with the linear pressure, the elevation too from the same sum: each
    /// component's phase, sine and cosine, computed once for the elevation, serve the head
    /// and the velocity after it (for the first 32 components; any beyond are
    /// computed again). The same bits as the calls apart.
    fn elevation_head_and_velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        level: T,
        rise: &[T; QUERY_LANES],
        eta: &mut [T; QUERY_LANES],
        heads: &mut [T; QUERY_LANES],
        velocities: &mut [Vector3<T>; QUERY_LANES],
    ) -> Result<bool, WaterError> {
        if !self.sums_heads_with_velocities() {
            return elevation_head_and_velocity_apart(self, x, y, z, time, level, rise, eta, heads, velocities);
        }
        let components = self.components.as_ref();
        let mut cached = [[[T::zero(); QUERY_LANES]; 2]; CACHED_COMPONENTS];
        *eta = [self.mean_level; QUERY_LANES];
        for (k, c) in components.iter().enumerate() {
            let theta: [T; QUERY_LANES] = core::array::from_fn(|l| c.phase_at(x[l], z[l], time));
            let (sin, cos) = trig::sin_cos_lanes(&theta);
            for l in 0..QUERY_LANES {
                eta[l] += c.amplitude * cos[l];
            }
            if k < CACHED_COMPONENTS {
                cached[k] = [sin, cos];
            }
        }
        *heads = heights_above_surface(level, rise, eta);
        let cached = &cached[..components.len().min(CACHED_COMPONENTS)];
        self.heads_and_velocities(x, z, time, cached, heads, velocities);
        Ok(true)
    }
}

/// Components whose sines and cosines [`AiryWaves`]' one-sum query keeps between the
/// elevation and the head (a JONSWAP sea of the default 32 in all).
const CACHED_COMPONENTS: usize = 32;

impl<T: Real, S: AsRef<[WaveComponent<T>]>> AiryWaves<T, S> {
    /// Whether the head and the velocity come from one sum: deep water, linear pressure.
    fn sums_heads_with_velocities(&self) -> bool {
        self.depth.is_none() && self.pressure == WavePressure::Linear
    }

    /// The deep-water head and velocity sums at eight points, heights above the surface in
    /// `heads` on entry: `cached[k]` the first components' `[sin θ, cos θ]` at the points
    /// (computed here for the rest).
    #[inline(always)]
    fn heads_and_velocities(
        &self,
        x: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        cached: &[[[T; QUERY_LANES]; 2]],
        heads: &mut [T; QUERY_LANES],
        velocities: &mut [Vector3<T>; QUERY_LANES],
    ) {
        let wet: [bool; QUERY_LANES] = core::array::from_fn(|l| heads[l] < T::zero() && heads[l].is_finite());
        // Deep water: the stretched depth of a wet point is its height, and 0 at and above the
        // surface, for the head and the velocity alike.
        let zeta: [T; QUERY_LANES] = core::array::from_fn(|l| if wet[l] { heads[l] } else { T::zero() });
        let any_wet = wet.iter().any(|&w| w);
        let (mut correction, mut u) = ([T::zero(); QUERY_LANES], [[T::zero(); QUERY_LANES]; 3]);
        for (k, c) in self.components.as_ref().iter().enumerate() {
            let [sin, cos] = match cached.get(k) {
                Some(&pair) => pair,
                None => {
                    let theta: [T; QUERY_LANES] = core::array::from_fn(|l| c.phase_at(x[l], z[l], time));
                    let (sin, cos) = trig::sin_cos_lanes(&theta);
                    [sin, cos]
                }
            };
            let aw = c.amplitude * c.angular_frequency;
            // `e^{k·0}` is 1 exactly: a group above the surface needs no exponential.
            let mut decay = [T::one(); QUERY_LANES];
            if any_wet {
                for l in 0..QUERY_LANES {
                    decay[l] = trig::exp_nonpositive_unchecked(c.wavenumber * zeta[l]);
                }
            }
            for l in 0..QUERY_LANES {
                correction[l] += c.amplitude * cos[l] * (T::one() - decay[l]);
                let speed = aw * decay[l];
                let horizontal = speed * cos[l];
                u[0][l] += horizontal * c.direction.x;
                u[1][l] += speed * sin[l];
                u[2][l] += horizontal * c.direction.y;
            }
        }
        for l in 0..QUERY_LANES {
            velocities[l] = Vector3::new(u[0][l], u[1][l], u[2][l]);
            if wet[l] {
                heads[l] = (heads[l] + correction[l]).min(T::zero());
            }
        }
    }
}

/// The Wheeler-stretched depth `ζ ∈ [−D, 0]` of a point `height` (m) above a surface `eta`
/// (m, above the mean level): `D (y − η)/(D + η)` over depth `D` (it maps `[−D, η]` onto
/// `[−D, 0]`), `y − η` in deep water, and 0 at and above the surface. The pressure heads and
/// the orbital velocity both use it.
#[inline(always)]
pub(crate) fn stretched_depth<T: Real>(height: T, eta: T, depth: Option<T>) -> T {
    let under = height.min(T::zero());
    match depth {
        None => under,
        Some(d) => {
            let column = (d + eta).max(T::default_epsilon() * d);
            (d * under / column).max(-d)
        }
    }
}

/// A component's vertical profile of the pressure, `Z(ζ)`, through its deficit `1 − Z(ζ)`.
#[derive(Clone, Copy)]
pub(crate) struct DecayProfile<T> {
    k: T,
    /// `Some((D, cosh(k D)))` over finite depth, `None` in deep water or when `k D` is so
    /// large that the profiles agree to rounding.
    finite: Option<(T, T)>,
}

impl<T: Real> DecayProfile<T> {
    #[inline(always)]
    pub(crate) fn new(c: &WaveComponent<T>, depth: Option<T>) -> Self {
        let k = c.wavenumber;
        let finite = felt_depth(k, depth).map(|d| (d, (k * d).cosh()));
        Self { k, finite }
    }

    /// `1 − Z(ζ)` for `ζ ≤ 0`: `1 − e^{k ζ}` in deep water (polynomial, vector code),
    /// `1 − cosh(k(ζ + D))/cosh(k D)`.
    #[inline(always)]
    pub(crate) fn deficit(&self, zeta: T) -> T {
        match self.finite {
            None => T::one() - trig::exp_nonpositive_unchecked(self.k * zeta),
            Some((d, cosh_kd)) => T::one() - (self.k * (zeta + d)).cosh() / cosh_kd,
        }
    }
}

impl<T: Real, S: AsRef<[WaveComponent<T>]>> AiryWaves<T, S> {
    /// The orbital velocity at `point`, `height` (m) above the surface there (`y − η`).
    #[inline]
    fn orbital_velocity(&self, point: &Point3<T>, height: T, time: T) -> Vector3<T> {
        let eta = (point.y - self.mean_level) - height;
        let zeta = stretched_depth(height, eta, self.depth);
        let mut u = Vector3::zeros();
        match self.depth {
            None => {
                for c in self.components.as_ref() {
                    let (sin, cos) = trig::sin_cos(c.phase_at(point.x, point.z, time));
                    let speed =
                        c.amplitude * c.angular_frequency * trig::exp_nonpositive_unchecked(c.wavenumber * zeta);
                    let horizontal = speed * cos;
                    u += Vector3::new(horizontal * c.direction.x, speed * sin, horizontal * c.direction.y);
                }
            }
            Some(depth) => {
                for c in self.components.as_ref() {
                    let (sin, cos) = trig::sin_cos(c.phase_at(point.x, point.z, time));
                    let kd = c.wavenumber * depth;
                    let (horizontal_profile, vertical_profile) = if kd.to_f64() > DEEP_KD {
                        let e = trig::exp_nonpositive(c.wavenumber * zeta);
                        (e, e)
                    } else {
                        let s = kd.sinh();
                        let arg = c.wavenumber * (zeta + depth);
                        (arg.cosh() / s, arg.sinh() / s)
                    };
                    let aw = c.amplitude * c.angular_frequency;
                    let horizontal = aw * horizontal_profile * cos;
                    u += Vector3::new(
                        horizontal * c.direction.x,
                        aw * vertical_profile * sin,
                        horizontal * c.direction.y,
                    );
                }
            }
        }
        u
    }
}
