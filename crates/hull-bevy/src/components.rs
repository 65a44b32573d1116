//! What a game puts on a boat entity, and what it reads back.

use std::sync::Arc;

use bevy::prelude::{Component, Vec3};
use hull_rapier::hull_core::radiation::RadiationCoefficients;
use hull_rapier::hull_core::{ForceBreakdown, ForceKind, HydrodynamicParams, OwnedHull, Wrench};
use hull_rapier::{HullRapierError, Rudder, ShapeResolution, SkipReason, Thruster};

/// Makes a bevy_rapier dynamic rigid body float: put it on the entity that has the
/// `RigidBody::Dynamic`. Its hull comes from its colliders or from a separate mesh.
///
/// The plugin registers the body on the first physics update that sees it, rebuilds it when
/// [`Floating::hull`] changes or one of its colliders changes (for [`FloatingHull::Colliders`]),
/// and unregisters it when the component is removed or the entity despawned. A [`FloatingState`]
/// comes with it, for reading the forces back.
#[derive(Component, Clone, Debug)]
#[require(FloatingState)]
pub struct Floating {
    /// Where the hull comes from.
    pub hull: FloatingHull,
    /// This body's hydrodynamic parameters, or `None` for [`crate::FloatingBodies::params`]
    /// ([`HydrodynamicParams::default`] unless you set them).
    pub params: Option<HydrodynamicParams<f32>>,
    /// Keep each update's submerged triangles and waterline segments, for drawing
    /// ([`FloatingState::waterline`], `FloatingBody::submerged_triangles_ws`). Off by
    /// default: the forces do not need them and the step is faster without (up to 1.5×).
    pub keep_pieces: bool,
    /// The body's added mass and wave damping.
    pub radiation: Radiation,
}

/// Where a [`Floating`] body's hull comes from.
#[derive(Clone, Debug)]
pub enum FloatingHull {
    /// One hull per collider attached to the body (its own and its children's), curved
    /// shapes at the given resolution: cuboids, balls, capsules, cylinders, cones, convex
    /// polyhedra, triangle meshes facing outward, and compounds of these
    /// (`hull_rapier::hull_from_collider`).
    Colliders(ShapeResolution),
    /// A separate low-poly mesh (body frame, m), shared by every body given the same `Arc`:
    /// a fleet of one model keeps one copy of its triangle blocks and one radiation solve.
    Mesh(Arc<OwnedHull<f32>>),
}

impl PartialEq for FloatingHull {
    /// The same resolution, or the same shared mesh (by address: a new mesh is a new hull).
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Self::Colliders(a), Self::Colliders(b)) => a == b,
            (Self::Mesh(a), Self::Mesh(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

/// A floating body's added mass and wave damping ([`ForceKind::Radiation`]).
#[derive(Clone, Debug, Default)]
pub enum Radiation {
    /// Solved from the hull at registration by hull's boundary-element method, at the
    /// body's natural frequencies floating upright at rest (the default: periods and decays
    /// as linear potential flow gives them), and again when a registered body's setting
    /// changes to `Auto` from `Off` or `Given`. Costs about 0.2 s per frequency for 600
    /// triangles under water, once per hull model and mass in the process; above
    /// `hull_rapier::RADIATION_TRIANGLE_LIMIT` triangles the body gets none and
    /// [`FloatingStatus::Active`]'s `radiation_error` says why.
    #[default]
    Auto,
    /// None: no added mass, no wave damping (heave and roll then decay by the damping terms
    /// of the parameters only).
    Off,
    /// These coefficients (body frame, about the centre of mass; from a BEM tool or
    /// Python's `hull.radiation_from_capytaine`).
    Given(Box<RadiationCoefficients<f32>>),
}

impl Floating {
    /// The hull from the body's colliders, at `ShapeResolution::default()`.
    pub fn from_colliders() -> Self {
        Self::with_hull(FloatingHull::Colliders(ShapeResolution::default()))
    }

    /// A separate hull mesh in the body frame (m), for this body alone.
    pub fn from_hull(hull: OwnedHull<f32>) -> Self {
        Self::with_hull(FloatingHull::Mesh(Arc::new(hull)))
    }

    /// A hull mesh shared with other bodies (clone the `Arc` for each).
    pub fn shared(hull: Arc<OwnedHull<f32>>) -> Self {
        Self::with_hull(FloatingHull::Mesh(hull))
    }

    /// The hull from a Bevy mesh (positions and triangle indices, body frame, m; closed and
    /// facing outward), for this body alone: see [`crate::hull_from_mesh`].
    #[cfg(feature = "mesh")]
    pub fn from_mesh(mesh: &bevy::mesh::Mesh) -> Result<Self, crate::MeshHullError> {
        Ok(Self::from_hull(crate::hull_from_mesh(mesh)?))
    }

    fn with_hull(hull: FloatingHull) -> Self {
        Self { hull, params: None, keep_pieces: false, radiation: Radiation::Auto }
    }

    /// With these hydrodynamic parameters.
    pub fn params(mut self, params: HydrodynamicParams<f32>) -> Self {
        self.params = Some(params);
        self
    }

    /// Keeping the wetted triangles and the waterline, for drawing.
    pub fn keep_pieces(mut self, keep: bool) -> Self {
        self.keep_pieces = keep;
        self
    }

    /// With this choice of radiation coefficients.
    pub fn radiation(mut self, radiation: Radiation) -> Self {
        self.radiation = radiation;
        self
    }
}

/// The thrusters of a [`Floating`] body (body frame): set their `throttle` in your systems;
/// the plugin reads them at every physics update.
#[derive(Component, Clone, Debug, Default)]
pub struct Thrusters(pub Vec<Thruster>);

/// The rudders of a [`Floating`] body (body frame): set their `angle` in your systems.
#[derive(Component, Clone, Debug, Default)]
pub struct Rudders(pub Vec<Rudder>);

/// What the last physics update did to a [`Floating`] body, for gameplay and UI. World
/// frame, SI units; torques about the centre of mass.
#[derive(Component, Clone, Debug, Default)]
pub struct FloatingState {
    /// Whether the body is registered and its forces applied.
    pub status: FloatingStatus,
    /// The whole force the plugin applied, N.
    pub force: Vec3,
    /// The whole torque the plugin applied, N·m.
    pub torque: Vec3,
    /// The water's part per kind, summed over the hulls.
    pub breakdown: ForceBreakdown<f32>,
    /// The thrusters' and rudders' part.
    pub propulsion: Wrench<f32>,
    /// The centre of mass the torques are about, m (at the pose the forces were evaluated at:
    /// `hull_rapier::lead_time` ahead of the step's start).
    pub center_of_mass: Vec3,
    /// Wetted area, m².
    pub wetted_area: f32,
    /// Whole hull area, m².
    pub hull_area: f32,
    /// Waterline length, m.
    pub waterline_length: f32,
    /// How deep the lowest hull vertex is under the water surface above it, m (negative: the
    /// hull is clear of the water), at the pose of the forces; `None` before the first update.
    pub draft: Option<f32>,
    /// The waterline segments, world, m: kept only with [`Floating::keep_pieces`] (the
    /// buffer is reused, so it allocates only when the waterline grows).
    pub waterline: Vec<[Vec3; 2]>,
}

impl FloatingState {
    /// The force of one kind, N.
    pub fn force_of(&self, kind: ForceKind) -> Vec3 {
        self.breakdown.iter().find(|(k, _)| *k == kind).map_or(Vec3::ZERO, |(_, w)| vec3(w.force))
    }

    /// The torque of one kind about the centre of mass, N·m.
    pub fn torque_of(&self, kind: ForceKind) -> Vec3 {
        self.breakdown.iter().find(|(k, _)| *k == kind).map_or(Vec3::ZERO, |(_, w)| vec3(w.torque))
    }
}

/// Where a [`Floating`] body stands.
#[derive(Clone, Debug, Default)]
pub enum FloatingStatus {
    /// Not registered yet: the entity has no rapier body yet (bevy_rapier creates it in the
    /// physics schedule), or no update has run.
    #[default]
    Pending,
    /// Registered, and the last update applied its forces.
    Active {
        /// Why it has no radiation coefficients, when [`Radiation::Auto`] found none.
        radiation_error: Option<hull_rapier::hull_core::potential_flow::PotentialFlowError>,
    },
    /// Registered, but the last update applied no force, for this reason.
    Skipped(SkipReason),
    /// It could not be registered (a collider with no closed surface, an invalid mesh, a
    /// body that is not dynamic): fix the entity's components, and the plugin tries again
    /// when they change.
    Failed(HullRapierError),
}

pub(crate) fn vec3(v: hull_rapier::hull_core::nalgebra::Vector3<f32>) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}
