//! Decoding fuzzer bytes into solver inputs, and the invariants every target checks.
//!
//! Numbers are drawn so that the fuzzer reaches both the ordinary and the pathological:
//! a tag byte picks NaN, ±∞, ±0, the extremes of the type, a raw bit pattern, or a small
//! value on a 1/16 grid (where meshes and poses make geometric sense).

use hull_core::nalgebra::{Point3, Vector3};
use hull_core::{StepError, WaterForces};

/// A cursor over the fuzzer's bytes; reads past the end give zeros.
pub struct Input<'a> {
    bytes: &'a [u8],
}

impl<'a> Input<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes }
    }

    pub fn byte(&mut self) -> u8 {
        match self.bytes.split_first() {
            Some((&b, rest)) => {
                self.bytes = rest;
                b
            }
            None => 0,
        }
    }

    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.byte(), self.byte(), self.byte(), self.byte()])
    }

    pub fn bool(&mut self) -> bool {
        self.byte() & 1 == 1
    }

    /// A float from the pathological set or a small grid value.
    pub fn f64(&mut self) -> f64 {
        match self.byte() {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => -0.0,
            4 => f64::MAX,
            5 => f64::MIN_POSITIVE,
            6 => 5e-324,
            7 => f64::from_bits(u64::from(self.u32()) << 32 | u64::from(self.u32())),
            8 => 1e12 * (f64::from(self.byte()) - 128.0),
            b => (f64::from(b) - 128.0) / 16.0 + f64::from(self.byte()) / 4096.0,
        }
    }

    pub fn vector(&mut self) -> Vector3<f64> {
        Vector3::new(self.f64(), self.f64(), self.f64())
    }

    pub fn point(&mut self) -> Point3<f64> {
        Point3::from(self.vector())
    }

    pub fn is_empty(&self) -> bool {
        self.bytes.is_empty()
    }
}

/// What every successful step must satisfy: finite outputs and a wetted area no larger than
/// the hull's up to `area_slack` (m²: the rounding of points taken relative to a centre of
/// mass that may be far from the hull). Every kind of [`hull_core::ForceKind::ALL`] is
/// checked.
pub fn check_step(out: &WaterForces<f64>, area_slack: f64) {
    for (kind, w) in out.breakdown.iter() {
        assert!(w.force.iter().chain(w.torque.iter()).all(|x| x.is_finite()), "{kind} not finite: {w:?}");
    }
    assert!(out.force.iter().chain(out.torque.iter()).all(|x| x.is_finite()));
    assert!(out.center_of_mass.iter().all(|x| x.is_finite()), "centre of mass {:?}", out.center_of_mass);
    assert!(out.wetted_area.is_finite() && out.wetted_area >= 0.0);
    assert!(out.waterline_length.is_finite() && out.waterline_length >= 0.0);
    assert!(
        out.wetted_area <= out.hull_area * (1.0 + 1e-9) + area_slack,
        "{} > {} (slack {area_slack}): {out:?}",
        out.wetted_area,
        out.hull_area
    );
}

/// A step error is fine; a panic is not. Returns whether the step succeeded.
pub fn accept(result: &Result<WaterForces<f64>, StepError>, area_slack: f64) -> bool {
    match result {
        Ok(out) => {
            check_step(out, area_slack);
            true
        }
        Err(e) => {
            // The message must render (Display is part of the contract).
            assert!(!e.to_string().is_empty());
            false
        }
    }
}
