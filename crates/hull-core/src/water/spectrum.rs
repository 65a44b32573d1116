//! Sea states from wave spectra, sampled deterministically into linear wave components.
//!
//! Spectra (`ω` in rad/s, peak `ω_p = 2π/T_p`, significant height `H_s`):
//!
//! - Pierson–Moskowitz: `S(ω) = (5/16) H_s² ω_p⁴ ω⁻⁵ exp(−(5/4)(ω_p/ω)⁴)` (m²·s).
//! - JONSWAP: `S_J(ω) = A_γ S_PM(ω) γ^r`, `r = exp(−(ω − ω_p)² / (2 σ² ω_p²))`,
//!   `σ = 0.07` for `ω ≤ ω_p`, `0.09` above, `A_γ = 1 − 0.287 ln γ` (DNV-RP-C205 §3.5.5).
//!
//! Directional spreading `D(θ) ∝ cos^{2s}((θ − θ_m)/2)` (Longuet-Higgins' cos-2s), or
//! long-crested waves (every component along `θ_m`).
//!
//! Sampling ("equal energy" method): the band `[0.5 ω_p, 4 ω_p]`, which holds all but a
//! fraction of a percent of either spectrum's energy, is cut into `N` bins of equal
//! energy; each component's frequency is drawn inside its bin, its direction from the
//! spreading function (by rejection) and its phase uniformly. Every component gets the
//! same amplitude `a = √(2 m₀ / N)`, with `m₀ = (H_s/4)²`, so the sampled sea has exactly the
//! requested `H_s = 4 √(Σ aᵢ²/2)`. The random numbers come from SplitMix64 seeded with
//! [`SeaState::seed`]; its stream is part of this crate's stability promise: the same
//! seed, parameters and `N` give the same sea on every machine and version 0.1.x.

use nalgebra::ComplexField;

use super::{WaveComponent, dispersion_wavenumber, require};
use crate::Real;
use crate::error::WaterError;

/// A wave energy spectrum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spectrum {
    /// Fully developed sea.
    PiersonMoskowitz {
        /// Significant wave height `H_s`, m.
        hs: f64,
        /// Peak period `T_p`, s.
        tp: f64,
    },
    /// Fetch-limited sea (North Sea).
    Jonswap {
        /// Significant wave height `H_s`, m.
        hs: f64,
        /// Peak period `T_p`, s.
        tp: f64,
        /// Peak enhancement `γ` (3.3 is the mean JONSWAP value; 1 gives Pierson–Moskowitz).
        gamma: f64,
    },
}

impl Spectrum {
    /// Spectral density `S(ω)` at angular frequency `omega` (rad/s), m²·s.
    pub fn density(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            return 0.0;
        }
        let (hs, tp, gamma) = match *self {
            Self::PiersonMoskowitz { hs, tp } => (hs, tp, 1.0),
            Self::Jonswap { hs, tp, gamma } => (hs, tp, gamma),
        };
        let wp = core::f64::consts::TAU / tp;
        let ratio4 = ComplexField::powi(wp / omega, 4);
        let pm = 5.0 / 16.0
            * hs
            * hs
            * ComplexField::powi(wp, 4)
            * ComplexField::powi(omega, -5)
            * ComplexField::exp(-1.25 * ratio4);
        if gamma == 1.0 {
            return pm;
        }
        let sigma = if omega <= wp { 0.07 } else { 0.09 };
        let r = ComplexField::exp(-(omega - wp) * (omega - wp) / (2.0 * sigma * sigma * wp * wp));
        (1.0 - 0.287 * ComplexField::ln(gamma)) * pm * ComplexField::powf(gamma, r)
    }

    fn hs_tp(&self) -> (f64, f64) {
        match *self {
            Self::PiersonMoskowitz { hs, tp } | Self::Jonswap { hs, tp, .. } => (hs, tp),
        }
    }
}

/// A sea state: a spectrum, a mean direction, a spreading and a seed. Sample it into wave
/// components with [`SeaState::sample_into`] (or `SeaState::airy` with `alloc`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeaState {
    /// The energy spectrum.
    pub spectrum: Spectrum,
    /// Mean direction of travel `θ_m`, rad from +X towards +Z.
    pub direction: f64,
    /// Spreading exponent `s` of `cos^{2s}((θ − θ_m)/2)`; `None` for long-crested waves.
    /// Larger is narrower (wind sea about 1–10, swell 15–75).
    pub spreading: Option<f64>,
    /// Seed of the random phases, frequencies and directions.
    pub seed: u64,
    /// Mean level, m.
    pub mean_level: f64,
    /// Gravity, m/s², for the dispersion relation.
    pub gravity: f64,
    /// Water depth below the mean level, m; `None` (the default) for deep water. The
    /// components' wavenumbers solve `ω² = g k tanh(k d)` ([`dispersion_wavenumber`]), and
    /// the Airy waves built from them use the finite-depth velocity and pressure profiles.
    pub depth: Option<f64>,
}

/// Sample points of the numerical energy integral over the band.
const BAND_SAMPLES: usize = 2048;
/// The band, as multiples of the peak frequency.
const BAND: (f64, f64) = (0.5, 4.0);

impl SeaState {
    /// A JONSWAP sea of significant height `hs` (m), peak period `tp` (s) and peak
    /// enhancement `gamma`, long-crested along +X, seed 0, mean level 0, `g = 9.81`.
    pub fn jonswap(hs: f64, tp: f64, gamma: f64) -> Self {
        Self::from_spectrum(Spectrum::Jonswap { hs, tp, gamma })
    }

    /// A Pierson–Moskowitz sea of significant height `hs` (m) and peak period `tp` (s).
    pub fn pierson_moskowitz(hs: f64, tp: f64) -> Self {
        Self::from_spectrum(Spectrum::PiersonMoskowitz { hs, tp })
    }

    fn from_spectrum(spectrum: Spectrum) -> Self {
        Self { spectrum, direction: 0.0, spreading: None, seed: 0, mean_level: 0.0, gravity: 9.81, depth: None }
    }

    /// Sets the mean direction of travel (rad from +X towards +Z).
    pub fn with_direction(mut self, direction: f64) -> Self {
        self.direction = direction;
        self
    }

    /// Sets the cos-2s spreading exponent `s` (short-crested sea).
    pub fn with_spreading(mut self, s: f64) -> Self {
        self.spreading = Some(s);
        self
    }

    /// Sets the water depth below the mean level (m): finite-depth dispersion and profiles.
    pub fn with_depth(mut self, depth: f64) -> Self {
        self.depth = Some(depth);
        self
    }

    /// Sets the seed.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), WaterError> {
        let (hs, tp) = self.spectrum.hs_tp();
        require(hs.is_finite() && hs >= 0.0, "hs", "significant height must be finite and non-negative")?;
        require(tp.is_finite() && tp > 0.0, "tp", "peak period must be finite and positive")?;
        if let Spectrum::Jonswap { gamma, .. } = self.spectrum {
            require(
                gamma.is_finite() && (1.0..=20.0).contains(&gamma),
                "gamma",
                "peak enhancement must be in [1, 20]",
            )?;
        }
        require(self.direction.is_finite(), "direction", "must be finite")?;
        if let Some(s) = self.spreading {
            require(s.is_finite() && s >= 0.0, "spreading", "must be finite and non-negative")?;
        }
        require(self.mean_level.is_finite(), "mean_level", "must be finite")?;
        require(self.gravity.is_finite() && self.gravity > 0.0, "gravity", "must be finite and positive")?;
        if let Some(d) = self.depth {
            require(d.is_finite() && d > 0.0, "depth", "must be finite and positive (None for deep water)")?;
        }
        Ok(())
    }

    /// The most components [`SeaState::airy`] samples: far beyond what a sea needs (the
    /// elevation costs one cosine per component and vertex), low enough that a wrong count
    /// is an error rather than an attempt to allocate gigabytes.
    pub const MAX_COMPONENTS: usize = 65_536;

    /// Fills `out` with `out.len()` components (for [`SeaState::depth`]) sampled from this sea state (see
    /// the module docs). Errors on invalid parameters or an empty `out`.
    pub fn sample_into<T: Real>(&self, out: &mut [WaveComponent<T>]) -> Result<(), WaterError> {
        self.validate()?;
        require(!out.is_empty(), "components", "need at least one component")?;
        let n = out.len();
        let (hs, tp) = self.spectrum.hs_tp();
        let wp = core::f64::consts::TAU / tp;
        let (w_lo, w_hi) = (BAND.0 * wp, BAND.1 * wp);
        let dw = (w_hi - w_lo) / BAND_SAMPLES as f64;
        // Total energy in the band (trapezoid rule).
        let mut total = 0.0;
        for i in 0..BAND_SAMPLES {
            let w = w_lo + dw * i as f64;
            total += 0.5 * (self.spectrum.density(w) + self.spectrum.density(w + dw)) * dw;
        }
        // a = √(2 m₀ / N) with m₀ = (H_s / 4)².
        let amplitude = (hs / 4.0) * ComplexField::sqrt(2.0 / n as f64);
        let mut rng = SplitMix64(self.seed);
        // Walk the cumulative energy once; component k's target is (k + u) / N of it.
        let mut cumulative = 0.0;
        let mut i = 0;
        for (k, slot) in out.iter_mut().enumerate() {
            let target = total * (k as f64 + rng.next_f64()) / n as f64;
            let mut omega = w_hi;
            while i < BAND_SAMPLES {
                let w = w_lo + dw * i as f64;
                let piece = 0.5 * (self.spectrum.density(w) + self.spectrum.density(w + dw)) * dw;
                if cumulative + piece >= target {
                    let fraction = if piece > 0.0 { (target - cumulative) / piece } else { 0.0 };
                    omega = w + fraction * dw;
                    break;
                }
                cumulative += piece;
                i += 1;
            }
            let direction = self.direction + self.draw_spread(&mut rng);
            let phase = core::f64::consts::TAU * rng.next_f64();
            let k_wave = dispersion_wavenumber(omega, self.depth, self.gravity);
            *slot = WaveComponent {
                amplitude: T::lit(if total > 0.0 { amplitude } else { 0.0 }),
                wavenumber: T::lit(k_wave),
                direction: nalgebra::Vector2::new(
                    T::lit(ComplexField::cos(direction)),
                    T::lit(ComplexField::sin(direction)),
                ),
                angular_frequency: T::lit(omega),
                phase: T::lit(phase),
            };
        }
        Ok(())
    }

    /// A direction offset from the mean drawn from `cos^{2s}(Δ/2)` on `(−π, π]`.
    fn draw_spread(&self, rng: &mut SplitMix64) -> f64 {
        let Some(s) = self.spreading else { return 0.0 };
        loop {
            let delta = core::f64::consts::PI * (2.0 * rng.next_f64() - 1.0);
            let weight = ComplexField::powf(ComplexField::cos(0.5 * delta), 2.0 * s);
            if rng.next_f64() < weight {
                return delta;
            }
        }
    }

    /// `n` components sampled from this sea state, as Airy waves over its mean level;
    /// `1 ≤ n ≤` [`SeaState::MAX_COMPONENTS`] (an error otherwise, before allocating).
    #[cfg(feature = "alloc")]
    pub fn airy<T: Real>(
        &self,
        n: usize,
    ) -> Result<super::AiryWaves<T, alloc::vec::Vec<WaveComponent<T>>>, WaterError> {
        require(n <= Self::MAX_COMPONENTS, "components", "at most SeaState::MAX_COMPONENTS (65 536)")?;
        let mut components = alloc::vec![
            WaveComponent {
                amplitude: T::zero(),
                wavenumber: T::one(),
                direction: nalgebra::Vector2::x(),
                angular_frequency: T::zero(),
                phase: T::zero(),
            };
            n
        ];
        self.sample_into(&mut components)?;
        super::AiryWaves::new(components, T::lit(self.mean_level), self.depth.map(T::lit))
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a 64-bit state, one add and three xor-shift-
/// multiplies per draw. Kept here rather than taken from a crate so that its stream is ours
/// to keep stable.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}
