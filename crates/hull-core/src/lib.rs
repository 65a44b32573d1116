//! # hull-core
//!
//! The solver kernel of **hull**: given a rigid body's triangle-mesh hull, its pose and a
//! water surface, it computes the water's force and torque on the body, the wetted
//! (submerged) triangles and the waterline. It follows the method of Skvortsov & Pirogova
//! and of J. Kerner, "Water interaction model for boats in video games" (2015):
//!
//! 1. transform the hull's vertices to the world once ([`step`]);
//! 2. query the water once per vertex: `h = y − η(x, z, t)` ([`water`]);
//! 3. cut each hull triangle into 0, 1 or 2 fully submerged triangles and 0 or 1
//!    waterline segment ([`clip`]);
//! 4. integrate the hydrostatic pressure `p = ρ g d` over the submerged triangles in
//!    closed form, with the exact centre of pressure ([`hydrostatics`]).
//!
//! The submerged volume is never closed: the pressure on its open top is zero.
//!
//! ## Conventions
//!
//! SI units (m, kg, s, N, N·m). Right-handed, **Y up**, gravity along −Y; the water surface
//! is the height field `y = η(x, z, t)`. Hull triangles are wound counter-clockwise seen
//! from outside, so the outward normal is `(b − a) × (c − a)`. A point's height above the
//! water is `h = y − η`; its depth is `d = −h`.
//!
//! ## No allocation
//!
//! Every per-step buffer is sized once from the hull ([`Hull::submerged_capacity`],
//! [`Hull::waterline_capacity`]) and passed in by the caller ([`StepBuffers`]); the step
//! writes into it and allocates nothing. A buffer that is too small is an error carrying
//! the size needed. Owned conveniences ([`OwnedHull`], [`Scratch`], [`shapes`]) need the
//! `alloc` feature.
//!
//! ## Scalars
//!
//! Everything is generic over [`Real`], implemented for `f32` (rapier3d) and `f64`
//! (analysis, Python). Both are tested.
//!
//! ## Features
//!
//! - `std` (default): float math from the standard library; implies `alloc`.
//! - `alloc`: owned conveniences.
//! - `libm`: float math from the `libm` crate, for `no_std` targets.
//!
//! One of `std` and `libm` must be on.
#![no_std]
#![forbid(unsafe_code)]
#![doc = ""]
#![doc = include_str!("../PHYSICS.md")]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("hull-core needs float math: enable the `std` feature (default) or the `libm` feature");

#[cfg(feature = "alloc")]
extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

pub mod blocks;
pub mod clip;
mod error;
pub mod forces;
pub mod hull;
pub mod hydrodynamics;
pub mod hydrostatics;
mod lanes;
mod pass;
pub mod pieces;
#[cfg(feature = "alloc")]
pub mod potential_flow;
pub mod radiation;
mod real;
#[cfg(feature = "alloc")]
pub mod shapes;
pub mod step;
mod trig;
pub mod water;

pub use clip::{SubmergedTriangle, TriangleCut, WaterlineSegment};
pub use error::{BufferKind, MeshError, StepError, WaterError};
pub use forces::{ForceBreakdown, ForceKind, Wrench};
#[cfg(feature = "alloc")]
pub use hull::OwnedHull;
pub use hull::{Hull, HullProperties, MeshEdge};
pub use hydrodynamics::{BodyMotion, HydrodynamicParams};
pub use hydrostatics::{Displacement, Fluid};
pub use pieces::{PieceBuffers, PieceSink, Submerged};
pub use real::Real;
pub use step::{BodyPose, StepBuffers, StepInput, WaterForces, compute};
#[cfg(feature = "alloc")]
pub use step::{KeptPieces, Scratch};
pub use water::WaterSurface;

/// Re-export of the `nalgebra` version this crate's math types come from.
pub use nalgebra;

/// The crate README's code blocks, compiled and run as doctests so that they cannot rot.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
