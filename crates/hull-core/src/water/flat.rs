//! Still water.

use nalgebra::{Point3, Vector3};

use super::WaterSurface;
use crate::Real;
use crate::error::WaterError;

/// Still water: `η(x, z, t) = level`, zero velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatWater<T> {
    /// Height of the surface, m.
    pub level: T,
}

impl<T: Real> FlatWater<T> {
    /// Still water at `level` (m).
    pub fn new(level: T) -> Self {
        Self { level }
    }
}

impl<T: Real> Default for FlatWater<T> {
    /// Still water at `y = 0`.
    fn default() -> Self {
        Self { level: T::zero() }
    }
}

impl<T: Real> WaterSurface<T> for FlatWater<T> {
    #[inline]
    fn elevation(&self, _x: T, _z: T, _time: T) -> Result<T, WaterError> {
        Ok(self.level)
    }

    #[inline]
    fn elevations(&self, points: &[Point3<T>], _time: T, out: &mut [T]) -> Result<(), WaterError> {
        let got = out.len();
        let out = out.get_mut(..points.len()).ok_or(WaterError::BufferTooSmall { needed: points.len(), got })?;
        out.fill(self.level);
        Ok(())
    }

    #[inline]
    fn uniform_velocity(&self) -> Option<Vector3<T>> {
        Some(Vector3::zeros())
    }

    #[inline]
    fn uniform_elevation(&self) -> Option<T> {
        Some(self.level)
    }

    #[inline]
    fn elevation_bounds(&self) -> Option<(T, T)> {
        Some((self.level, self.level))
    }
}
