//! The scalar type the solver is generic over.

use nalgebra::RealField;

/// A floating-point scalar: `f32` or `f64`.
///
/// Sealed: the solver's numerical choices (tolerances, iteration counts) are made for
/// IEEE binary32 and binary64 only.
pub trait Real: RealField + Copy + sealed::Sealed {
    /// Converts an `f64` literal or parameter to this scalar (rounding to nearest for `f32`).
    #[inline(always)]
    fn lit(value: f64) -> Self {
        nalgebra::convert(value)
    }

    /// Converts to `f64` exactly (every `f32` is an `f64`).
    #[inline(always)]
    fn to_f64(self) -> f64 {
        nalgebra::try_convert(self).unwrap_or(f64::NAN)
    }

    /// `⌊x⌋` for `0 ≤ x < 2²³`, by float arithmetic and a bit cast (adding `2²³` for `f32`,
    /// `2⁵²` for `f64`, leaves the nearest integer in the low bits of the mantissa; one less
    /// where that rounded up), which vectorises on every x86-64 where a float-to-integer
    /// conversion (saturating in Rust) does not. Outside that range the result is
    /// unspecified (but no panic): callers check the range first.
    fn floor_to_i32_in_range(self) -> i32;

    /// Converts an `i32` (exactly for `f64`, and for `f32` up to `2²⁴` in magnitude).
    fn of_i32(value: i32) -> Self;

    /// The largest `|x|` whose `sin` and `cos` the polynomial code takes (`trig`): where the
    /// quadrant number times the first part of `π/2` is still exact.
    const FAST_TRIG_LIMIT: f64;

    /// `π/2` in three parts for Cody–Waite reduction, the first two short enough that their
    /// products with a quadrant number below the limit are exact.
    const HALF_PI_PARTS: [f64; 3];

    /// `ln 2` in two parts, the first short enough that its product with an exponent is exact.
    const LN_2_PARTS: [f64; 2];

    /// How many of fdlibm's `sin` and `cos` kernel coefficients this precision needs (`trig`:
    /// the first term left out is below half an ulp on `[−π/4, π/4]`), and the degree of
    /// `exp`'s Taylor polynomial on `[−ln 2/2, ln 2/2]`.
    const SIN_TERMS: usize;
    /// See [`Real::SIN_TERMS`].
    const COS_TERMS: usize;
    /// See [`Real::SIN_TERMS`].
    const EXP_DEGREE: usize;

    /// The nearest integer `n` to `x` (ties to even) for `|x| < 2²¹`, as a float, and
    /// `n mod 4`, by adding and subtracting `1.5 · 2^p` (`p` the mantissa's bits); branch-free.
    fn round_with_quadrant(self) -> (Self, u32);

    /// `2ⁿ` for an integral `n` in `[−120, 120]`, from its exponent bits.
    fn pow2i(n: Self) -> Self;

    /// Whether `self` is finite, as `self − self = 0` (NaN for an infinite or NaN `self`):
    /// the same answer as `is_finite`, for code in lanes. `is_finite`, and `x < 0 &&
    /// x.is_finite()`, compile to class tests in integer code, about ten instructions per
    /// lane, where this is a vector subtraction and compare.
    #[inline(always)]
    // `x − x` is the point: it is 0 exactly for the finite `x`.
    #[allow(clippy::eq_op)]
    fn is_finite_in_lanes(self) -> bool {
        self - self == Self::zero()
    }
}

impl Real for f32 {
    #[inline(always)]
    fn floor_to_i32_in_range(self) -> i32 {
        const SHIFT: f32 = 8_388_608.0; // 2²³: its mantissa's last bit is 1.
        let nearest = (self + SHIFT).to_bits().wrapping_sub(SHIFT.to_bits()) as i32;
        nearest - ((nearest as f32 > self) as i32)
    }

    #[inline(always)]
    fn of_i32(value: i32) -> Self {
        value as f32
    }

    const FAST_TRIG_LIMIT: f64 = 1.0e4;
    // Cephes' sinf parts (for π/4), doubled: 8, 12 and 24 significant bits.
    const HALF_PI_PARTS: [f64; 3] = [1.5703125, 4.837_512_969_970_703e-4, 7.549_789_954_891_882e-8];
    const LN_2_PARTS: [f64; 2] = [0.693_359_375, -2.121_944_4e-4];
    // Left out: S5 x¹¹ < 2e-9, C4 x¹⁰ < 3e-8, r⁸/8! < 6e-9.
    const SIN_TERMS: usize = 4;
    const COS_TERMS: usize = 3;
    const EXP_DEGREE: usize = 7;

    #[inline(always)]
    fn round_with_quadrant(self) -> (Self, u32) {
        const SHIFT: f32 = 12_582_912.0; // 1.5 · 2²³
        let t = self + SHIFT;
        (t - SHIFT, t.to_bits() & 3)
    }

    #[inline(always)]
    fn pow2i(n: Self) -> Self {
        // `n + 1.5 · 2²³` holds `n` in its low mantissa bits: integer arithmetic on the bits
        // alone, which stays vector code (a float-to-integer `as` saturates, and did not).
        const SHIFT: f32 = 12_582_912.0;
        let n = (n + SHIFT).to_bits().wrapping_sub(SHIFT.to_bits());
        f32::from_bits(n.wrapping_add(127) << 23)
    }
}

impl Real for f64 {
    #[inline(always)]
    fn floor_to_i32_in_range(self) -> i32 {
        const SHIFT: f64 = 4_503_599_627_370_496.0; // 2⁵²
        let nearest = (self + SHIFT).to_bits().wrapping_sub(SHIFT.to_bits()) as i32;
        nearest - ((nearest as f64 > self) as i32)
    }

    #[inline(always)]
    fn of_i32(value: i32) -> Self {
        value as f64
    }

    const FAST_TRIG_LIMIT: f64 = 8.0e5;
    // fdlibm's pio2_1, pio2_2 (33 bits each) and pio2_2t; ln2_hi, ln2_lo.
    #[allow(clippy::excessive_precision)]
    const HALF_PI_PARTS: [f64; 3] = [1.570_796_326_734_125_6, 6.077_100_506_303_966e-11, 2.022_266_248_795_950_6e-21];
    #[allow(clippy::excessive_precision)]
    const LN_2_PARTS: [f64; 2] = [6.931_471_803_691_238e-1, 1.908_214_929_270_587_7e-10];
    const SIN_TERMS: usize = 6;
    const COS_TERMS: usize = 6;
    const EXP_DEGREE: usize = 12;

    #[inline(always)]
    fn round_with_quadrant(self) -> (Self, u32) {
        const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5 · 2⁵²
        let t = self + SHIFT;
        (t - SHIFT, (t.to_bits() & 3) as u32)
    }

    #[inline(always)]
    fn pow2i(n: Self) -> Self {
        // As f32's: `n` from the low mantissa bits of `n + 1.5 · 2⁵²`.
        const SHIFT: f64 = 6_755_399_441_055_744.0;
        let n = (n + SHIFT).to_bits().wrapping_sub(SHIFT.to_bits());
        f64::from_bits(n.wrapping_add(1023) << 52)
    }
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

#[cfg(test)]
mod tests {
    use super::Real;

    #[test]
    fn finite_in_lanes_is_is_finite() {
        let specials = [0.0f64, -0.0, 1.0, -1.0, f64::MIN_POSITIVE, -f64::MIN_POSITIVE, 5e-324, -5e-324];
        let ends = [f64::MAX, f64::MIN, f64::INFINITY, f64::NEG_INFINITY, f64::NAN, -f64::NAN, 1e300, -1e300];
        for x in specials.into_iter().chain(ends) {
            assert_eq!(x.is_finite_in_lanes(), x.is_finite(), "f64 {x:e}");
        }
        let ends = [f32::MAX, f32::MIN, f32::INFINITY, f32::NEG_INFINITY, f32::NAN, 1e-45, -1e-45, f32::MIN_POSITIVE];
        for x in specials.map(|x| x as f32).into_iter().chain(ends) {
            assert_eq!(x.is_finite_in_lanes(), x.is_finite(), "f32 {x:e}");
        }
    }

    #[test]
    fn conversions_are_exact_where_they_can_be() {
        assert_eq!(1.5f32.to_f64(), 1.5);
        assert_eq!(0.1f32.to_f64(), 0.1f32 as f64);
        assert_eq!((-3.25f64).to_f64(), -3.25);
        assert_eq!(f32::lit(0.1), 0.1f32);
        assert_eq!(f64::lit(0.1), 0.1);
        assert!(f32::lit(f64::NAN).is_nan());
        for x in [0.0f64, 0.25, 0.5, 0.999_999, 1.0, 1.5, 2.5, 2.999, 3.0, 1e6 + 0.5, 8_388_607.5] {
            assert_eq!(x.floor_to_i32_in_range(), x.floor() as i32, "f64 {x}");
            let x = x as f32;
            assert_eq!(x.floor_to_i32_in_range(), x.floor() as i32, "f32 {x}");
        }
        // Just below an integer, where adding 2²³ rounds up.
        let below = 3.0f32.next_down();
        assert_eq!(below.floor_to_i32_in_range(), 2);
        assert_eq!(3.0f64.next_down().floor_to_i32_in_range(), 2);
        assert_eq!(f32::MAX.floor_to_i32_in_range(), f32::MAX.floor_to_i32_in_range(), "no panic");
        assert_eq!(f32::of_i32(-7), -7.0);
        assert_eq!(f64::of_i32(i32::MIN), -2147483648.0);
    }
}
