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
