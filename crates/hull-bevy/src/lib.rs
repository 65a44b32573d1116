//! # hull-bevy
//!
//! Boats in [Bevy](https://bevyengine.org) games: hull's water forces on
//! [bevy_rapier3d](https://rapier.rs) rigid bodies. Any dynamic body given a [`Floating`]
//! floats at the right draft, heels and rights itself, pitches over the waves of the
//! [`HullWater`] resource and can be driven with [`Thrusters`] and [`Rudders`]; its
//! [`FloatingState`] says what the water did to it.
//!
//! ```no_run
//! use bevy::prelude::*;
//! use bevy_rapier3d::prelude::*;
//! use hull_bevy::prelude::*;
//!
//! App::new()
//!     .add_plugins((MinimalPlugins, TransformPlugin))
//!     .add_plugins((RapierPhysicsPlugin::<NoUserData>::default(), HullPlugin::default()))
//!     .insert_resource(HullWater::new(FlatWater::new(0.0)))
//!     .add_systems(Startup, |mut commands: Commands| {
//!         commands.spawn((
//!             Transform::from_xyz(0.0, 0.5, 0.0),
//!             RigidBody::Dynamic,
//!             Collider::cuboid(2.0, 0.5, 1.0),
//!             ColliderMassProperties::Density(400.0),
//!             Floating::from_colliders(),
//!         ));
//!     })
//!     .run();
//! ```
//!
//! It is [`hull_rapier`] inside bevy_rapier's schedule: see [`HullPlugin`] for when it
//! runs, how it holds the forces through bevy_rapier's substeps without gaining energy, and
//! how your own forces stay.
//!
//! ## Conventions
//!
//! Y up, SI units, water surface `y = η(x, z, t)` with `t` the physics clock
//! ([`HullWater::time`]). Hull meshes are in the body frame, counter-clockwise seen from
//! outside.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod components;
#[cfg(feature = "debug-draw")]
pub mod debug;
#[cfg(feature = "mesh")]
mod mesh;
mod plugin;
mod water;

pub use components::{Floating, FloatingHull, FloatingState, FloatingStatus, Radiation, Rudders, Thrusters};
#[cfg(feature = "mesh")]
pub use mesh::{MeshHullError, hull_from_mesh};
pub use plugin::{FloatingBodies, HullPlugin, HullSystems, coming_steps};
pub use water::HullWater;

pub use hull_rapier;
pub use hull_rapier::hull_core;

/// What a game needs: the plugin, the components and resources, the water surfaces and the
/// propulsion.
pub mod prelude {
    pub use crate::{
        Floating, FloatingBodies, FloatingHull, FloatingState, FloatingStatus, HullPlugin, HullSystems, HullWater,
        Radiation, Rudders, Thrusters,
    };
    pub use hull_rapier::hull_core::water::{
        AiryWaves, FlatWater, GerstnerWaves, HeightField, SeaState, WaveComponent,
    };
    pub use hull_rapier::hull_core::{ForceKind, HydrodynamicParams, OwnedHull};
    pub use hull_rapier::{Rudder, ShapeResolution, Thruster};
}

/// The README's code blocks, compiled as doctests so that they cannot rot.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
