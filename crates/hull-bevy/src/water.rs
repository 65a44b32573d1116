//! The water every floating body of the app floats in, on the physics clock.

use core::any::Any;

use bevy::prelude::Resource;
use hull_rapier::hull_core::water::{FlatWater, WaterSurface};

/// A hull-core water surface that can also be downcast (to refill a height field in place).
pub(crate) trait AnyWater: WaterSurface<f32> + Any + Send + Sync {}

impl<W: WaterSurface<f32> + Any + Send + Sync> AnyWater for W {}

/// The water of the app: any hull-core surface (flat, Airy, Gerstner, a spectral sea, a
/// height field, one with a current), its density, and the physics clock it is evaluated on.
///
/// The plugin evaluates the surface at [`HullWater::time`], the water time of the coming
/// physics step, and advances it by every step's length: `time` is simulated seconds since
/// the start (or since you set it), not Bevy's frame clock, so a rendered water mesh that
/// samples [`HullWater::surface`] at `time` shows the water that pushes the boats. Gravity is
/// each rapier context's (`RapierConfiguration::gravity`, its `−y`).
#[derive(Resource)]
pub struct HullWater {
    surface: Box<dyn AnyWater>,
    /// Water density `ρ`, kg/m³ (1025 sea water, the default; 1000 fresh water).
    pub density: f32,
    /// The water time of the coming physics step, s.
    pub time: f32,
}

impl Default for HullWater {
    /// Still sea water at `y = 0`, time 0.
    fn default() -> Self {
        Self::new(FlatWater::new(0.0))
    }
}

impl HullWater {
    /// Sea water (1025 kg/m³) with `surface`, time 0.
    pub fn new(surface: impl WaterSurface<f32> + Any + Send + Sync) -> Self {
        Self { surface: Box::new(surface), density: 1025.0, time: 0.0 }
    }

    /// Fresh water (1000 kg/m³) with `surface`, time 0.
    pub fn fresh(surface: impl WaterSurface<f32> + Any + Send + Sync) -> Self {
        Self { density: 1000.0, ..Self::new(surface) }
    }

    /// The surface, to sample (a rendered water mesh, a buoy, a camera) at [`HullWater::time`].
    pub fn surface(&self) -> &(dyn WaterSurface<f32> + Send + Sync) {
        &*self.surface
    }

    /// Replaces the surface (the time goes on).
    pub fn set_surface(&mut self, surface: impl WaterSurface<f32> + Any + Send + Sync) {
        self.surface = Box::new(surface);
    }

    /// The surface as its concrete type, or `None` when it is another.
    pub fn get<W: Any>(&self) -> Option<&W> {
        let any: &dyn Any = &*self.surface;
        any.downcast_ref()
    }

    /// The surface as its concrete type, to change it in place between steps (refill or move
    /// a boat-following `HeightField`), or `None` when it is another.
    pub fn get_mut<W: Any>(&mut self) -> Option<&mut W> {
        let any: &mut dyn Any = &mut *self.surface;
        any.downcast_mut()
    }
}
