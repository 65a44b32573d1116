//! Water surfaces: the height field `y = η(x, z, t)` and the water's velocity under it.
//!
//! Every surface implements [`WaterSurface`]; a user can plug in their own (an FFT ocean
//! read back from the GPU, say) by implementing it, or by filling a [`HeightField`].
//!
//! | type | what it is |
//! | --- | --- |
//! | [`FlatWater`] | still water at a level |
//! | [`AiryWaves`] | a sum of linear (Airy) waves, with orbital velocities |
//! | [`GerstnerWaves`] | trochoidal waves with sharper crests |
//! | [`SeaState`] | JONSWAP / Pierson–Moskowitz spectra sampled into [`AiryWaves`] |
//! | [`HeightField`] | a caller-filled grid that follows the body |
//! | [`WithCurrent`] | any surface plus a uniform current |
//! | [`SampledWaves`] | Airy waves sampled once per step on a grid around the body ([`WaveSampling`], the step's default in a sea) |

use nalgebra::{Point3, Vector3};

use crate::Real;
use crate::error::WaterError;

mod airy;
mod flat;
mod gerstner;
mod height_field;
mod sampled;
mod spectrum;

pub use airy::{AiryWaves, WaveComponent, dispersion_wavenumber};

pub use flat::FlatWater;
pub use gerstner::{GerstnerWaves, MAX_NEWTON_STEPS as GERSTNER_MAX_NEWTON_STEPS, MAX_SLOPE as GERSTNER_MAX_SLOPE};
pub use height_field::{EdgePolicy, HeightField};
pub use sampled::{SampleRegion, SampledWaves, WaveSampling};
pub use spectrum::{SeaState, Spectrum};

/// Points per call of [`WaterSurface::elevation_lanes`].
pub const QUERY_LANES: usize = 8;

/// A water surface `y = η(x, z, t)` with a velocity field under it.
///
/// World frame, Y up, SI units. Implementations must be deterministic: the same query
/// gives the same answer.
pub trait WaterSurface<T: Real> {
    /// The surface elevation `η(x, z, t)` at world `(x, z)` and time `t`, m.
    fn elevation(&self, x: T, z: T, time: T) -> Result<T, WaterError>;

    /// The elevation under each of `points` (their `y` is ignored): `out[i] = η(xᵢ, zᵢ, t)`.
    ///
    /// The step calls [`WaterSurface::elevation_lanes`] for the hull's vertices eight at a
    /// time, and this for the last few; the default loops over [`WaterSurface::elevation`],
    /// and a batch that vectorises is worth an override. Errors with
    /// [`WaterError::BufferTooSmall`] when `out` is shorter than `points`.
    fn elevations(&self, points: &[Point3<T>], time: T, out: &mut [T]) -> Result<(), WaterError> {
        if out.len() < points.len() {
            return Err(WaterError::BufferTooSmall { needed: points.len(), got: out.len() });
        }
        for (p, eta) in points.iter().zip(out.iter_mut()) {
            *eta = self.elevation(p.x, p.z, time)?;
        }
        Ok(())
    }

    /// The elevations under eight points given by coordinate: `out[l] = η(x[l], z[l], t)`, m.
    ///
    /// The step queries the hull's vertices eight at a time with this, as it
    /// rotate them, so that a surface whose query runs as vector code (the
    /// [`HeightField`]'s) takes them straight from the lanes. The default hands the points to
    /// [`WaterSurface::elevations`]; an override must give the same heights as that.
    #[inline]
    fn elevation_lanes(
        &self,
        x: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        out: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        let points: [Point3<T>; QUERY_LANES] = core::array::from_fn(|l| Point3::new(x[l], T::zero(), z[l]));
        self.elevations(&points, time, out)
    }

    /// Turns heights above the surface into pressure heads, for the points given by
    /// coordinate (world, m): on entry `heads[l] = y[l] − η(x[l], z[l], t)`, as the step
    /// computed it from [`WaterSurface::elevation_lanes`]; on return, under the surface,
    /// `heads[l] = −p/(ρ g)` with `p` the incident-wave pressure above the atmosphere's, and
    /// above the surface the height unchanged.
    ///
    /// The step cuts each triangle where the head is zero and integrates `p = −ρ g h`
    /// linearly over its pieces, so a head must be negative exactly under the surface
    /// (`p > 0`), zero on it and the height above it. The default changes nothing: Kerner's
    /// surface-following pressure `ρ g (η − y)` ([`WavePressure::SurfaceFollowing`]). Waves
    /// that know their components override it with linear theory's pressure, which decays
    /// with depth ([`WavePressure::Linear`], in `AiryWaves` and `GerstnerWaves`). A surface
    /// that wraps another must forward this and [`WaterSurface::pressure_heads`], or the
    /// wrapped waves' pressure falls back to the surface-following one (and should forward
    /// [`WaterSurface::elevation_lanes`] and [`WaterSurface::velocity_lanes`], which are only
    /// faster).
    #[inline]
    fn pressure_head_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        let _ = (x, y, z, time, heads);
        Ok(())
    }

    /// [`WaterSurface::pressure_head_lanes`] and, where the surface answers both from one
    /// query, the water's velocity at the same eight points: `heads` as there, and on
    /// `Ok(true)` `velocities[l]` the velocity (m/s, world frame) that
    /// [`WaterSurface::velocity_lanes`] gives with the heights `heads` held on entry, at every
    /// lane, above the surface too. On `Ok(false)` the velocities are left alone and the step
    /// asks `velocity_lanes` for the vertices of the wet triangles only. The default is that.
    /// Waves sampled on a grid answer both from one read of their cell, which is what makes
    /// their step cheap; deep-water Airy waves summed at the points answer both from one sum
    /// over their components, each component's phase and decay serving the head and the
    /// velocity. For those a velocity at every vertex costs less than a second sum at the
    /// vertices of the wet triangles.
    ///
    /// A surface that wraps another may forward it only if it forwards both
    /// `pressure_head_lanes` and `velocity_lanes`, changing the velocities the same way (as
    /// [`WithCurrent`] adds its current to both).
    #[inline]
    fn pressure_head_and_velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
        velocities: &mut [Vector3<T>; QUERY_LANES],
    ) -> Result<bool, WaterError> {
        let _ = velocities;
        self.pressure_head_lanes(x, y, z, time, heads)?;
        Ok(false)
    }

    /// The step's whole query at eight vertices: the elevations, the pressure heads and,
    /// where the surface answers them together, the velocities. The world `y[l]` is
    /// `level + rise[l]` (the centre of mass's height and the vertex's rise above it, as the
    /// step holds them). On return `eta` holds [`WaterSurface::elevation_lanes`]'s
    /// elevations, `heads` the heights above the surface `(level − η) + rise` turned into
    /// heads by [`WaterSurface::pressure_head_and_velocity_lanes`], and `velocities` and the
    /// result are as there.
    ///
    /// The default is those two calls with the heights between them; an override must give
    /// the same bits. Deep-water Airy waves override it so that each component's phase, sine
    /// and cosine serve the elevation, the head and the velocity alike. A surface that wraps
    /// another may forward it under the same condition as `pressure_head_and_velocity_lanes`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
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
        elevation_head_and_velocity_apart(self, x, y, z, time, level, rise, eta, heads, velocities)
    }

    /// [`WaterSurface::pressure_head_lanes`] for a slice of world points (the step's last
    /// few vertices): `heads[i]` holds `yᵢ − η` on entry. The default loops over the lanes
    /// method eight at a time, padding with points above the surface.
    fn pressure_heads(&self, points: &[Point3<T>], time: T, heads: &mut [T]) -> Result<(), WaterError> {
        if heads.len() < points.len() {
            return Err(WaterError::BufferTooSmall { needed: points.len(), got: heads.len() });
        }
        for (chunk, out) in points.chunks(QUERY_LANES).zip(heads.chunks_mut(QUERY_LANES)) {
            let (mut x, mut y, mut z) = ([T::zero(); QUERY_LANES], [T::zero(); QUERY_LANES], [T::zero(); QUERY_LANES]);
            // Padding lanes: a point one metre above the surface, which every head leaves alone.
            let mut lanes = [T::one(); QUERY_LANES];
            for (l, p) in chunk.iter().enumerate() {
                (x[l], y[l], z[l], lanes[l]) = (p.x, p.y, p.z, out[l]);
            }
            self.pressure_head_lanes(&x, &y, &z, time, &mut lanes)?;
            out[..chunk.len()].copy_from_slice(&lanes[..chunk.len()]);
        }
        Ok(())
    }

    /// Samples the surface once for a step on a grid over `region` at `time`, in `data` (the
    /// step's scratch, [`StepBuffers::wave_grid`](crate::step::StepBuffers::wave_grid)):
    /// `Some` view that the step then queries instead of this surface, or `None` to be
    /// queried directly (the default; also when the grid would not be cheaper or does not
    /// fit). The view's answers are this surface's to the accuracy it documents
    /// ([`WaveSampling`] for [`AiryWaves`]). A surface that wraps another should forward it.
    fn sample_grid<'d>(
        &self,
        region: &SampleRegion<T>,
        time: T,
        data: &'d mut [T],
    ) -> Result<Option<SampledWaves<'d, T>>, WaterError> {
        let _ = (region, time, data);
        Ok(None)
    }

    /// The velocity of the water at a world point at or under the surface, m/s: the
    /// current plus the waves' orbital velocity. Zero by default (still water).
    fn velocity(&self, point: &Point3<T>, time: T) -> Vector3<T> {
        let _ = (point, time);
        Vector3::zeros()
    }

    /// The velocity at `point` (m/s), which lies `height` (m) above the surface there
    /// (`y − η(x, z, t)`, negative under water) as the solver computed it from
    /// [`WaterSurface::elevations`] the same step, so that a surface whose velocity depends
    /// on the depth need not evaluate the elevation again (the height, not the pressure head
    /// of [`WaterSurface::pressure_head_lanes`]). Must equal
    /// [`WaterSurface::velocity`] at that point, which the default calls.
    ///
    /// The solver calls it for the vertices of the hull triangles that have a vertex under
    /// water (when a hydrodynamic term needs the water's velocity and
    /// [`WaterSurface::uniform_velocity`] is `None`) and interpolates linearly between them.
    fn velocity_at(&self, point: &Point3<T>, height: T, time: T) -> Vector3<T> {
        let _ = height;
        self.velocity(point, time)
    }

    /// [`WaterSurface::velocity_at`] of eight points given by coordinate (world, m) with
    /// their heights above the surface: `out[l]` the velocity at point `l`, m/s. The step
    /// asks the vertices of the wet triangles eight at a time with this; the default asks
    /// `velocity_at` point by point, and an override (the Airy waves', as vector code) must
    /// give the same velocities.
    #[inline]
    fn velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        heights: &[T; QUERY_LANES],
        time: T,
        out: &mut [Vector3<T>; QUERY_LANES],
    ) {
        for l in 0..QUERY_LANES {
            out[l] = self.velocity_at(&Point3::new(x[l], y[l], z[l]), heights[l], time);
        }
    }

    /// `Some(u)` when the water moves with the same velocity `u` (m/s) everywhere and at all
    /// times (still water, a uniform current): the solver then skips the per-vertex query.
    /// `None` by default.
    fn uniform_velocity(&self) -> Option<Vector3<T>> {
        None
    }

    /// `Some(level)` when the surface is the plane `η = level` (m) everywhere and at all
    /// times (still water): the solver then computes the heights in the same loop as the
    /// vertex transform, without a query. Must agree with [`WaterSurface::elevation`].
    /// `None` by default.
    fn uniform_elevation(&self) -> Option<T> {
        None
    }

    /// Bounds `(lowest, highest)` on every elevation the surface gives, anywhere and at any
    /// time, rounding included, m; `None` when it cannot say (the default).
    ///
    /// The step skips the blocks of hull triangles that lie wholly above the
    /// highest (they add nothing to the pressure), so the bounds must hold: an elevation
    /// above `highest` would be missed. Loose bounds only cost speed.
    fn elevation_bounds(&self) -> Option<(T, T)> {
        None
    }
}

/// `(lo − slack, hi + slack)` with `slack = count · 4 ε · scale`: bounds on a value computed
/// in `count` rounded operations on numbers of magnitude up to `scale`, from bounds on its
/// exact value.
pub(crate) fn widen_for_rounding<T: Real>(lo: T, hi: T, scale: T, count: usize) -> (T, T) {
    let slack = scale * T::default_epsilon() * T::lit(4.0 * (count as f64 + 1.0));
    (lo - slack, hi + slack)
}

/// The heights above the surface `(level − η) + rise` of points at `y = level + rise`, in
/// the order the step rounds them (the centre of mass's height less the elevation, then the
/// vertex's rise).
#[inline(always)]
pub(crate) fn heights_above_surface<T: Real>(
    level: T,
    rise: &[T; QUERY_LANES],
    eta: &[T; QUERY_LANES],
) -> [T; QUERY_LANES] {
    core::array::from_fn(|l| (level - eta[l]) + rise[l])
}

/// [`WaterSurface::elevation_head_and_velocity_lanes`] as its default: the elevations, the
/// heights above the surface, then [`WaterSurface::pressure_head_and_velocity_lanes`].
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn elevation_head_and_velocity_apart<T: Real, W: WaterSurface<T> + ?Sized>(
    water: &W,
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
    water.elevation_lanes(x, z, time, eta)?;
    *heads = heights_above_surface(level, rise, eta);
    water.pressure_head_and_velocity_lanes(x, y, z, time, heads, velocities)
}

impl<T: Real, W: WaterSurface<T> + ?Sized> WaterSurface<T> for &W {
    #[inline]
    fn elevation(&self, x: T, z: T, time: T) -> Result<T, WaterError> {
        (**self).elevation(x, z, time)
    }
    #[inline]
    fn elevations(&self, points: &[Point3<T>], time: T, out: &mut [T]) -> Result<(), WaterError> {
        (**self).elevations(points, time, out)
    }

    #[inline]
    fn elevation_lanes(
        &self,
        x: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        out: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        (**self).elevation_lanes(x, z, time, out)
    }
    #[inline]
    fn pressure_head_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        (**self).pressure_head_lanes(x, y, z, time, heads)
    }
    #[inline]
    fn pressure_heads(&self, points: &[Point3<T>], time: T, heads: &mut [T]) -> Result<(), WaterError> {
        (**self).pressure_heads(points, time, heads)
    }
    #[inline]
    fn pressure_head_and_velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
        velocities: &mut [Vector3<T>; QUERY_LANES],
    ) -> Result<bool, WaterError> {
        (**self).pressure_head_and_velocity_lanes(x, y, z, time, heads, velocities)
    }
    #[inline]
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
        (**self).elevation_head_and_velocity_lanes(x, y, z, time, level, rise, eta, heads, velocities)
    }
    #[inline]
    fn sample_grid<'d>(
        &self,
        region: &SampleRegion<T>,
        time: T,
        data: &'d mut [T],
    ) -> Result<Option<SampledWaves<'d, T>>, WaterError> {
        (**self).sample_grid(region, time, data)
    }
    #[inline]
    fn velocity(&self, point: &Point3<T>, time: T) -> Vector3<T> {
        (**self).velocity(point, time)
    }
    #[inline]
    fn velocity_at(&self, point: &Point3<T>, height: T, time: T) -> Vector3<T> {
        (**self).velocity_at(point, height, time)
    }
    #[inline]
    fn velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        heights: &[T; QUERY_LANES],
        time: T,
        out: &mut [Vector3<T>; QUERY_LANES],
    ) {
        (**self).velocity_lanes(x, y, z, heights, time, out)
    }
    #[inline]
    fn uniform_velocity(&self) -> Option<Vector3<T>> {
        (**self).uniform_velocity()
    }
    #[inline]
    fn uniform_elevation(&self) -> Option<T> {
        (**self).uniform_elevation()
    }
    #[inline]
    fn elevation_bounds(&self) -> Option<(T, T)> {
        (**self).elevation_bounds()
    }
}

/// A surface with a uniform current added to its velocity field.
///
/// The current does not move the surface's shape (waves are not Doppler-shifted): it is
/// the velocity of the water the hull moves through, used by the hydrodynamic forces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WithCurrent<W, T: nalgebra::Scalar> {
    /// The surface.
    pub water: W,
    /// The current, world frame, m/s (usually horizontal).
    pub current: Vector3<T>,
}

impl<W, T: Real> WithCurrent<W, T> {
    /// Adds `current` (m/s, world frame) to `water`'s velocity field.
    pub fn new(water: W, current: Vector3<T>) -> Self {
        Self { water, current }
    }

    /// The current added to eight velocities of the wrapped surface.
    #[inline(always)]
    fn add_current(&self, velocities: &mut [Vector3<T>; QUERY_LANES]) {
        for u in velocities.iter_mut() {
            *u += self.current;
        }
    }
}

impl<T: Real, W: WaterSurface<T>> WaterSurface<T> for WithCurrent<W, T> {
    #[inline]
    fn elevation(&self, x: T, z: T, time: T) -> Result<T, WaterError> {
        self.water.elevation(x, z, time)
    }
    #[inline]
    fn elevations(&self, points: &[Point3<T>], time: T, out: &mut [T]) -> Result<(), WaterError> {
        self.water.elevations(points, time, out)
    }

    #[inline]
    fn elevation_lanes(
        &self,
        x: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        out: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        self.water.elevation_lanes(x, z, time, out)
    }
    #[inline]
    fn pressure_head_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        self.water.pressure_head_lanes(x, y, z, time, heads)
    }
    #[inline]
    fn pressure_heads(&self, points: &[Point3<T>], time: T, heads: &mut [T]) -> Result<(), WaterError> {
        self.water.pressure_heads(points, time, heads)
    }
    /// The wrapped surface's grid, with the current added to its velocities.
    #[inline]
    fn sample_grid<'d>(
        &self,
        region: &SampleRegion<T>,
        time: T,
        data: &'d mut [T],
    ) -> Result<Option<SampledWaves<'d, T>>, WaterError> {
        Ok(self.water.sample_grid(region, time, data)?.map(|grid| grid.with_current(self.current)))
    }
    #[inline]
    fn velocity(&self, point: &Point3<T>, time: T) -> Vector3<T> {
        self.water.velocity(point, time) + self.current
    }
    #[inline]
    fn velocity_at(&self, point: &Point3<T>, height: T, time: T) -> Vector3<T> {
        self.water.velocity_at(point, height, time) + self.current
    }
    #[inline]
    fn velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        heights: &[T; QUERY_LANES],
        time: T,
        out: &mut [Vector3<T>; QUERY_LANES],
    ) {
        self.water.velocity_lanes(x, y, z, heights, time, out);
        self.add_current(out);
    }
    /// The wrapped surface's answer, with the current added to the velocities it gives (as
    /// [`WithCurrent::velocity_lanes`] adds it).
    #[inline]
    fn pressure_head_and_velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
        velocities: &mut [Vector3<T>; QUERY_LANES],
    ) -> Result<bool, WaterError> {
        let answered = self.water.pressure_head_and_velocity_lanes(x, y, z, time, heads, velocities)?;
        if answered {
            self.add_current(velocities);
        }
        Ok(answered)
    }
    /// The wrapped surface's answer, with the current added to the velocities it gives.
    #[inline]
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
        let answered =
            self.water.elevation_head_and_velocity_lanes(x, y, z, time, level, rise, eta, heads, velocities)?;
        if answered {
            self.add_current(velocities);
        }
        Ok(answered)
    }
    #[inline]
    fn uniform_velocity(&self) -> Option<Vector3<T>> {
        self.water.uniform_velocity().map(|u| u + self.current)
    }
    #[inline]
    fn uniform_elevation(&self) -> Option<T> {
        self.water.uniform_elevation()
    }
    #[inline]
    fn elevation_bounds(&self) -> Option<(T, T)> {
        self.water.elevation_bounds()
    }
}

/// The pressure under waves that know their components ([`AiryWaves`], [`GerstnerWaves`],
/// and so a [`SeaState`]'s).
///
/// With `y` relative to the mean level and the surface `η = Σ aᵢ cos θᵢ`:
/// - [`WavePressure::Linear`] (the default): linear theory's incident-wave pressure,
///   `p = ρ g (−y + Σ aᵢ Zᵢ(ζ) cos θᵢ)`, with `Zᵢ = e^{kᵢ ζ}` in deep water and
///   `cosh(kᵢ(ζ + D))/cosh(kᵢ D)` over depth `D`, and `ζ` Wheeler-stretched (`ζ = D (y − η)/(D + η)`;
///   deep water `ζ = y − η`) so that `p = 0` on the instantaneous surface. Under the
///   surface `p` is clamped at 0 from below (no suction where linear theory, past its
///   steepness, would give `p < 0`).
/// - [`WavePressure::SurfaceFollowing`]: Kerner's `p = ρ g (η − y)`, hydrostatic under the
///   local surface at every depth: right in long waves, `e^{k T}` too strong at draft `T`.
///
/// Both are zero on the surface, so the waterline and the cut are the same.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum WavePressure {
    /// Linear incident-wave (Froude–Krylov) pressure, decaying with depth.
    #[default]
    Linear,
    /// Hydrostatic under the local surface (Kerner's model; what height fields use).
    SurfaceFollowing,
}

/// Checks a water parameter: `Err(InvalidParameter)` unless `ok`.
pub(crate) fn require(ok: bool, name: &'static str, reason: &'static str) -> Result<(), WaterError> {
    if ok { Ok(()) } else { Err(WaterError::InvalidParameter { name, reason }) }
}
