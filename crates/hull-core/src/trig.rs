//! `sin`, `cos` and `exp` as straight-line polynomial code, for the waves' per-vertex and
//! per-component sums.
//!
//! A wave's elevation, pressure and velocity cost a `cos`, a `sin` and an `exp` per component
//! and vertex. As libm calls these are the step's cost in a sea, and they run one at a
//! time; written as arithmetic with no branch they inline, and a loop over the eight lanes
//! of a query becomes vector code.
//!
//! - `sin` and `cos`: Cody–Waite reduction by `π/2` in three parts (each part's product
//!   with the quadrant number exact for the arguments accepted), then fdlibm's minimax
//!   kernels on `[−π/4, π/4]` (degree 13 for `sin`, 14 for `cos` in `f64`; 9 and 8 in `f32`,
//!   [`Real::SIN_TERMS`]), and the quadrant's swap and
//!   signs. Arguments beyond [`Real::FAST_TRIG_LIMIT`] (`8e5` rad in `f64`, `1e4` in `f32`)
//!   take libm's exact reduction instead, as does a non-finite argument.
//! - `exp` for `x ≤ 0`: reduction by `ln 2` in two parts, a degree-12 Taylor polynomial on
//!   `[−ln 2/2, ln 2/2]` (degree 7 in `f32`; truncation below `2e-16` and `6e-9` relative)
//!   and the power of two from its
//!   exponent bits; below `−80` it is `e^{−80} ≈ 2e-35` (beneath any wave's decay).
//!
//! Errors (tested against libm in `f64`): `sin`/`cos` within `8e-16` absolute in `f64` and
//! `2e-7` in `f32` (the kernels' coefficients rounded to `f32`; 1.5 ulp of 1), `exp` within
//! `4e-16` relative in `f64` and `3e-7` in `f32`. The same input always gives the same bits, in a lane or alone.

use crate::Real;
use crate::lanes::LANES;

/// fdlibm's `__kernel_sin` coefficients: `sin x ≈ x + x³ (S1 + x² (S2 + … + x² S6))`.
#[allow(clippy::excessive_precision)] // as fdlibm prints them
const S: [f64; 6] = [
    -1.666_666_666_666_663_2e-1,
    8.333_333_333_322_49e-3,
    -1.984_126_982_985_795e-4,
    2.755_731_370_707_007e-6,
    -2.505_076_025_340_686_3e-8,
    1.589_690_995_211_55e-10,
];

/// fdlibm's `__kernel_cos` coefficients: `cos x ≈ 1 − x²/2 + x⁴ (C1 + x² (C2 + … + x² C6))`.
#[allow(clippy::excessive_precision)] // as fdlibm prints them
const C: [f64; 6] = [
    4.166_666_666_666_660_2e-2,
    -1.388_888_888_887_411e-3,
    2.480_158_728_947_673e-5,
    -2.755_731_435_139_066_3e-7,
    2.087_572_321_298_175e-9,
    -1.135_964_755_778_819_5e-11,
];

/// `sin x` and `cos x` (see the module docs).
#[inline(always)]
pub(crate) fn sin_cos<T: Real>(x: T) -> (T, T) {
    if x.abs() <= T::lit(T::FAST_TRIG_LIMIT) { sin_cos_kernel(x) } else { x.sin_cos() }
}

/// [`sin_cos`] of eight arguments: the same bits as one by one, as vector code when all of
/// them are within the limit.
#[inline(always)]
pub(crate) fn sin_cos_lanes<T: Real>(x: &[T; LANES]) -> ([T; LANES], [T; LANES]) {
    let limit = T::lit(T::FAST_TRIG_LIMIT);
    let within = x.iter().fold(true, |ok, &v| ok & (v.abs() <= limit));
    let (mut sin, mut cos) = ([T::zero(); LANES], [T::zero(); LANES]);
    if within {
        for l in 0..LANES {
            (sin[l], cos[l]) = sin_cos_kernel(x[l]);
        }
    } else {
        for l in 0..LANES {
            (sin[l], cos[l]) = sin_cos(x[l]);
        }
    }
    (sin, cos)
}

/// The reduction and the kernels, for `|x| ≤ FAST_TRIG_LIMIT`: no branch but the
/// quadrant's selects.
#[inline(always)]
fn sin_cos_kernel<T: Real>(x: T) -> (T, T) {
    let (n, quadrant) = (x * T::lit(core::f64::consts::FRAC_2_PI)).round_with_quadrant();
    let [p1, p2, p3] = T::HALF_PI_PARTS;
    let r = ((x - n * T::lit(p1)) - n * T::lit(p2)) - n * T::lit(p3);
    let z = r * r;
    let mut sp = T::lit(S[T::SIN_TERMS - 1]);
    for &coefficient in S[..T::SIN_TERMS - 1].iter().rev() {
        sp = sp * z + T::lit(coefficient);
    }
    let s = r + r * z * sp;
    let mut cp = T::lit(C[T::COS_TERMS - 1]);
    for &coefficient in C[..T::COS_TERMS - 1].iter().rev() {
        cp = cp * z + T::lit(coefficient);
    }
    let c = (T::one() - T::lit(0.5) * z) + z * z * cp;
    // sin(r + q π/2), cos(r + q π/2) for q = 0, 1, 2, 3: (s, c), (c, −s), (−s, −c), (−c, s).
    let (sin, cos) = if quadrant & 1 == 0 { (s, c) } else { (c, s) };
    let sin = if quadrant & 2 == 0 { sin } else { -sin };
    let cos = if (quadrant + 1) & 2 == 0 { cos } else { -cos };
    (sin, cos)
}

/// `e^x` for `x ≤ 0` (see the module docs: `e^{max(x, −80)}`); libm's for `x > 0` or NaN.
#[inline(always)]
pub(crate) fn exp_nonpositive<T: Real>(x: T) -> T {
    if x <= T::zero() { exp_nonpositive_unchecked(x) } else { x.exp() }
}

/// [`exp_nonpositive`] for an `x` known to be `≤ 0` (to the bit), without its branch: vector
/// code in a loop over lanes.
#[inline(always)]
pub(crate) fn exp_nonpositive_unchecked<T: Real>(x: T) -> T {
    exp_kernel(x.max(T::lit(-80.0)))
}

/// `e^x` for `−80 ≤ x ≤ 0`: no branch.
#[inline(always)]
fn exp_kernel<T: Real>(x: T) -> T {
    let (n, _) = (x * T::lit(core::f64::consts::LOG2_E)).round_with_quadrant();
    let [l1, l2] = T::LN_2_PARTS;
    let r = (x - n * T::lit(l1)) - n * T::lit(l2);
    // Horner on 1 + r + r²/2! + … + rⁿ/n!, n = `Real::EXP_DEGREE`.
    let mut p = T::lit(1.0 / FACTORIALS[T::EXP_DEGREE]);
    for k in (1..T::EXP_DEGREE).rev() {
        p = p * r + T::lit(1.0 / FACTORIALS[k]);
    }
    let p = p * r + T::one();
    p * T::pow2i(n)
}

/// `k!` for `k ≤ 12`.
const FACTORIALS: [f64; 13] =
    [1.0, 1.0, 2.0, 6.0, 24.0, 120.0, 720.0, 5040.0, 40_320.0, 362_880.0, 3_628_800.0, 39_916_800.0, 479_001_600.0];

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic spread of arguments: small, near multiples of π/4, and large.
    fn arguments(limit: f64) -> impl Iterator<Item = f64> {
        let mut seed = 17u64;
        (0..200_000).map(move |i| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
            match i % 4 {
                0 => (u - 0.5) * 8.0,
                1 => (u - 0.5) * 2.0 * limit,
                2 => core::f64::consts::FRAC_PI_4 * ((u * 400.0).round() - 200.0) + (u - 0.5) * 1e-9,
                _ => (u - 0.5) * 200.0,
            }
        })
    }

    #[test]
    fn sin_and_cos_agree_with_libm() {
        let mut worst: f64 = 0.0;
        for x in arguments(f64::FAST_TRIG_LIMIT) {
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
        }
        assert!(worst < 2e-16 * 4.0, "f64: {worst:e}");
        let mut worst: f64 = 0.0;
        for x in arguments(f32::FAST_TRIG_LIMIT) {
            let x = x as f32;
            let (s, c) = sin_cos(x);
            let exact = (x as f64).sin_cos();
            worst = worst.max((s as f64 - exact.0).abs()).max((c as f64 - exact.1).abs());
        }
        assert!(worst < 2e-7, "f32: {worst:e}");
        // Eight at a time: the same bits.
        let xs: [f64; LANES] = core::array::from_fn(|l| 0.37 * l as f64 - 1.1);
        let (s8, c8) = sin_cos_lanes(&xs);
        for l in 0..LANES {
            assert_eq!((s8[l].to_bits(), c8[l].to_bits()), (sin_cos(xs[l]).0.to_bits(), sin_cos(xs[l]).1.to_bits()));
        }
        // Beyond the limit and at non-finite arguments: libm's.
        for x in [1e7, -3e9, f64::INFINITY, f64::NAN] {
            let (s, c) = sin_cos(x);
            assert!(s.to_bits() == x.sin().to_bits() || (s.is_nan() && x.sin().is_nan()));
            assert!(c.to_bits() == x.cos().to_bits() || (c.is_nan() && x.cos().is_nan()));
        }
    }

    #[test]
    fn pow2i_gives_the_powers_of_two_exactly() {
        for n in -120..=120 {
            assert_eq!(f32::pow2i(n as f32).to_bits(), 2f32.powi(n).to_bits(), "f32, {n}");
            assert_eq!(f64::pow2i(n as f64).to_bits(), 2f64.powi(n).to_bits(), "f64, {n}");
        }
    }

    #[test]
    fn exp_agrees_with_libm_below_zero() {
        let mut worst: f64 = 0.0;
        for i in 0..=200_000 {
            let x = -80.0 * i as f64 / 200_000.0;
            assert_eq!(exp_nonpositive_unchecked(x).to_bits(), exp_nonpositive(x).to_bits());
            worst = worst.max((exp_nonpositive(x) / x.exp() - 1.0).abs());
        }
        assert!(worst < 4e-16, "f64: {worst:e}");
        let mut worst: f64 = 0.0;
        for i in 0..=200_000 {
            let x = (-80.0 * i as f64 / 200_000.0) as f32;
            worst = worst.max((exp_nonpositive(x) as f64 / (x as f64).exp() - 1.0).abs());
        }
        assert!(worst < 3e-7, "f32: {worst:e}");
        assert_eq!(exp_nonpositive(0.0f64), 1.0);
        assert!(exp_nonpositive(-1000.0f64) < 1e-34);
        assert_eq!(exp_nonpositive(0.5f64), 0.5f64.exp());
        assert!(exp_nonpositive(f64::NAN).is_nan());
    }
}
