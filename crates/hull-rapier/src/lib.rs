//! # hull-rapier
//!
//! Water forces on [rapier3d](https://rapier.rs) rigid bodies: any dynamic body given a
//! triangle-mesh hull floats at the right draft, heels and rights itself, pitches over
//! waves, slows down in the water and can be driven. The forces come from
//! [`hull_core`]: exact hydrostatics and Kerner's hydrodynamic terms.
//!
//! ```no_run
//! use hull_core::water::FlatWater;
//! use hull_rapier::{FloatingBodySet, HullSource};
//! use rapier3d::prelude::*;
//!
//! let mut world = PhysicsWorld::default();
//! let (boat, _) = world.insert(
//!     RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 1.0, 0.0)),
//!     ColliderBuilder::cuboid(2.0, 0.5, 1.0).density(400.0),
//! );
//! let mut floating = FloatingBodySet::new();
//! floating.insert(&world.bodies, &world.colliders, boat, HullSource::Colliders).unwrap();
//! let water = FlatWater::new(0.0);
//! for _ in 0..600 {
//!     floating.update_world(&mut world, &water); // before every step
//!     world.step();
//! }
//! ```
//!
//! ## How the forces reach rapier
//!
//! Rapier keeps forces added with `add_force` / `add_torque` until they are reset. Each
//! [`FloatingBodySet::update`] therefore takes back exactly the force and torque it added
//! at the previous update and adds the new ones, so forces you add yourself stay as they
//! are. Precisely, for each body: `user = current − ours_prev` (snapped to zero when it is
//! only the rounding of that subtraction, |user| ≤ 8 ε (|current| + |ours_prev|)), then the
//! body's forces are reset and `user + ours_new` added. If you call `reset_forces` or
//! `reset_torques` on a floating body yourself, call [`FloatingBodySet::forget_applied`] for
//! it too, so that the next update does not take back a force that is no longer there.
//! [`FloatingBodySet::remove`] takes the controller's forces off the body.
//!
//! The forces are those of the pose each body reaches [`lead_time`] after the step's start
//! at its current velocity, `(N − 1)/(2N) dt` for rapier's `N` substeps: evaluated at the
//! start pose, a force held through the substeps while the position moves lags it and pumps
//! energy into every oscillation (see [`lead_time`]).
//!
//! The water force is applied at the centre of mass together with its torque about it
//! (world frame). Bodies whose hulls touch the water are woken up; a floating body is never
//! left asleep in mid-air by the controller.
//!
//! ## Conventions
//!
//! Y up (rapier's default gravity `(0, −9.81, 0)`), SI units, water surface `y = η(x, z, t)`.
//! Hull meshes are in the body frame; counter-clockwise seen from outside.

#![forbid(unsafe_code)]

mod convert;
mod error;
mod floating;
mod hull_source;
mod propulsion;
#[cfg(feature = "mcap")]
pub mod record;

pub use error::{HullRapierError, SkipReason};
pub use floating::{
    BodyForces, FloatingBody, FloatingBodyHandle, FloatingBodySet, HullPart, RADIATION_TRIANGLE_LIMIT, lead_time,
};
pub use hull_source::{HullSource, ShapeResolution, hull_from_collider};
pub use propulsion::{Rudder, Thruster};

pub use hull_core;
pub use rapier3d;

/// The crate README's code blocks (the recording ones need the `live` feature), compiled
/// and run as doctests so that they cannot rot (`scripts/test` runs them with it).
#[doc = include_str!("../README.md")]
#[cfg(all(doctest, feature = "live"))]
pub struct ReadmeDoctests;
