//! The controller: the floating bodies of a rapier world and the water forces on them.

use std::sync::Arc;

use hull_core::hydrodynamics::damping_wrench;
use hull_core::nalgebra::{Isometry3, Matrix3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use hull_core::potential_flow::{PotentialFlowError, natural_radiation};
use hull_core::radiation::RadiationCoefficients;
use hull_core::water::WaterSurface;
use hull_core::{
    BodyMotion, BodyPose, Fluid, ForceBreakdown, ForceKind, HydrodynamicParams, OwnedHull, Scratch, StepInput,
    Submerged, WaterForces, WaterlineSegment, Wrench,
};
use rapier3d::dynamics::{IntegrationParameters, RigidBody, RigidBodyHandle, RigidBodySet};
use rapier3d::geometry::ColliderSet;
use rapier3d::pipeline::PhysicsWorld;

use crate::convert;
use crate::error::{HullRapierError, SkipReason};
use crate::hull_source::{HullSource, ShapeResolution, hull_from_collider};
use crate::propulsion::{Rudder, Thruster};

/// A handle to a body registered in a [`FloatingBodySet`]. Handles are never reused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FloatingBodyHandle(u32);

impl FloatingBodyHandle {
    /// The insertion number of the body (0 for the first inserted); never reused.
    pub fn index(self) -> u32 {
        self.0
    }
}

/// One hull of a floating body: its mesh (body frame) and the solver's buffers.
#[derive(Clone, Debug)]
pub struct HullPart {
    mesh: Arc<OwnedHull<f32>>,
    scratch: Scratch<f32>,
    last: Option<WaterForces<f32>>,
}

impl HullPart {
    fn new(mesh: Arc<OwnedHull<f32>>) -> Self {
        let scratch = Scratch::new(&mesh.as_hull());
        Self { mesh, scratch, last: None }
    }

    /// The hull mesh, body frame.
    pub fn mesh(&self) -> &OwnedHull<f32> {
        &self.mesh
    }

    /// The last update's submerged triangles, corners relative to the centre of mass (world
    /// orientation): add [`FloatingBody::center_of_mass`] for world positions.
    pub fn submerged(&self) -> Submerged<'_, f32> {
        // The scratch's pieces were kept for this mesh, or none were.
        self.scratch.submerged(&self.mesh.as_hull()).unwrap_or_else(|_| Submerged::empty())
    }

    /// The last update's waterline segments, relative to the centre of mass.
    pub fn waterline(&self) -> &[WaterlineSegment<f32>] {
        self.scratch.waterline()
    }

    /// The solver's buffers of this hull (the last update's heights, pieces and segments).
    pub fn scratch(&self) -> &Scratch<f32> {
        &self.scratch
    }

    /// The last update's forces on this hull alone (without damping and propulsion, which
    /// act on the body).
    pub fn last_forces(&self) -> Option<&WaterForces<f32>> {
        self.last.as_ref()
    }
}

/// The forces of the last update on one body, world frame, torques about its centre of mass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyForces {
    /// Total force applied to the body by the controller, N.
    pub force: Vector3<f32>,
    /// Total torque applied about the centre of mass, N·m.
    pub torque: Vector3<f32>,
    /// The water's part, per kind, summed over the hulls (damping once for the body).
    pub breakdown: ForceBreakdown<f32>,
    /// Thrusters and rudders.
    pub propulsion: Wrench<f32>,
    /// The centre of mass the torques are about, world, m.
    pub center_of_mass: Point3<f32>,
    /// Wetted area of all hulls, m².
    pub wetted_area: f32,
    /// Total hull area, m².
    pub hull_area: f32,
    /// Waterline length of all hulls, m.
    pub waterline_length: f32,
}

impl BodyForces {
    fn zero(center_of_mass: Point3<f32>, hull_area: f32) -> Self {
        Self {
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
            breakdown: ForceBreakdown::zero(),
            propulsion: Wrench::zero(),
            center_of_mass,
            wetted_area: 0.0,
            hull_area,
            waterline_length: 0.0,
        }
    }
}

/// A rigid body with one or more hulls, its propulsion and its last forces.
#[derive(Clone, Debug)]
pub struct FloatingBody {
    body: RigidBodyHandle,
    parts: Vec<HullPart>,
    hull_area: f32,
    /// Engines and propellers; set their throttle between updates.
    pub thrusters: Vec<Thruster>,
    /// Rudders; set their angle between updates.
    pub rudders: Vec<Rudder>,
    /// Hydrodynamic parameters for this body; `None` uses the set's.
    pub params: Option<HydrodynamicParams<f32>>,
    /// Whether the updates keep the submerged triangles and waterline segments
    /// ([`HullPart::submerged`], [`FloatingBody::submerged_triangles_ws`], the recorder's
    /// wetted surface and triangle count). **Off by default**: the step then hands its pieces
    /// to no sink and runs at the speed of the forces alone; the forces, wetted area and
    /// waterline length are the same either way (the same pass computes them). Switch it on
    /// for the bodies whose wetted surface you draw or record; it costs up to about 1.5× the
    /// step (BENCHMARKS.md).
    pub keep_pieces: bool,
    /// The body's added mass and wave damping (body frame, about the centre of mass), or
    /// `None` for none. [`FloatingBodySet::insert`] computes them from the hulls by default
    /// ([`hull_core::potential_flow::natural_radiation`], at the natural frequencies of the
    /// body floating upright at rest; see [`FloatingBodySet::auto_radiation`]); set your own
    /// (from a BEM tool, or Python's `hull.radiation_from_capytaine`) to replace them. While
    /// the radiation term is on in the parameters (it is by default), every force the set
    /// applies is folded through `M (M + A)⁻¹` and the damping `−B (v_rel, ω)` added (see
    /// [`hull_core::radiation`]); the difference it makes is the breakdown's
    /// [`ForceKind::Radiation`].
    pub radiation: Option<RadiationCoefficients<f32>>,
    radiation_error: Option<PotentialFlowError>,
    applied: Wrench<f32>,
    forces: BodyForces,
    status: Result<(), SkipReason>,
}

/// ## Access
impl FloatingBody {
    /// The rapier body.
    pub fn body(&self) -> RigidBodyHandle {
        self.body
    }

    /// Its hulls.
    pub fn parts(&self) -> &[HullPart] {
        &self.parts
    }

    /// The forces of the last update (zero before the first, or after a skip).
    pub fn forces(&self) -> &BodyForces {
        &self.forces
    }

    /// `Ok` if the last update applied forces, or why it skipped this body.
    pub fn status(&self) -> Result<(), SkipReason> {
        self.status
    }

    /// Why [`FloatingBodySet::insert`] gave this body no radiation coefficients (it does not
    /// float upright, is unstable at rest, has more than [`RADIATION_TRIANGLE_LIMIT`]
    /// triangles...), or `None` when it did or was not asked to.
    pub fn radiation_error(&self) -> Option<PotentialFlowError> {
        self.radiation_error
    }

    /// The centre of mass at the last update, world, m.
    pub fn center_of_mass(&self) -> Point3<f32> {
        self.forces.center_of_mass
    }

    /// The last update's submerged triangles of every hull, world coordinates, for drawing.
    pub fn submerged_triangles_ws(&self) -> impl Iterator<Item = [Point3<f32>; 3]> + '_ {
        let g = self.forces.center_of_mass;
        self.parts.iter().flat_map(|p| p.submerged()).map(move |t| t.points.map(|c| g + c))
    }

    /// The last update's waterline segments of every hull, world coordinates.
    pub fn waterline_ws(&self) -> impl Iterator<Item = [Point3<f32>; 2]> + '_ {
        let g = self.forces.center_of_mass;
        self.parts.iter().flat_map(|p| p.waterline()).map(move |s| s.points.map(|c| g + c))
    }

    /// Computes this body's forces from the rigid body's state; touches nothing in rapier.
    #[allow(clippy::too_many_arguments)]
    fn compute<W: WaterSurface<f32> + ?Sized>(
        &mut self,
        rb: Option<&RigidBody>,
        water: &W,
        time: f32,
        clock: Clock<'_>,
        fluid: &Fluid<f32>,
        set_params: &HydrodynamicParams<f32>,
    ) {
        let Some(rb) = rb else {
            self.status = Err(SkipReason::BodyRemoved);
            return;
        };
        let com_ws = convert::point(rb.center_of_mass());
        self.forces = BodyForces::zero(com_ws, self.hull_area);
        if !rb.is_dynamic() {
            self.status = Err(SkipReason::NotDynamic);
            return;
        }
        match self.compute_dynamic(rb, water, time, clock, fluid, set_params) {
            Ok(forces) => {
                self.forces = forces;
                self.status = Ok(());
            }
            Err(e) => self.status = Err(e),
        }
    }

    fn compute_dynamic<W: WaterSurface<f32> + ?Sized>(
        &mut self,
        rb: &RigidBody,
        water: &W,
        time: f32,
        clock: Clock<'_>,
        fluid: &Fluid<f32>,
        set_params: &HydrodynamicParams<f32>,
    ) -> Result<BodyForces, SkipReason> {
        let params = self.params.unwrap_or(*set_params);
        // The force is held through `steps` rapier steps of `N` substeps each: `steps · N`
        // equal substeps of the whole interval.
        let dt = clock.interval();
        let linear_velocity = convert::vector(rb.linvel());
        let angular_velocity = convert::vector(rb.angvel());
        let substeps = clock.steps * (clock.solver.num_solver_iterations.max(1) + rb.additional_solver_iterations());
        let lead = lead_time(dt, substeps);
        let isometry = predicted(
            &convert::isometry(rb.position()),
            &convert::point(rb.local_center_of_mass()),
            &linear_velocity,
            &angular_velocity,
            lead,
        );
        let time = time + lead;
        let pose = BodyPose::new(isometry, convert::point(rb.local_center_of_mass()));
        let com_ws = pose.center_of_mass_ws();
        // Damping acts on the body once, with the wetted ratio of all hulls; each hull gets
        // the slamming mass share of its area. Every other kind is summed over the hulls as
        // the solver returns it.
        let per_hull = HydrodynamicParams { damping: None, ..params };
        let input = StepInput::new(pose, water).time(time).dt(dt).fluid(*fluid).params(per_hull);
        let mut out = BodyForces::zero(com_ws, self.hull_area);
        for part in &mut self.parts {
            let share = part.mesh.properties().area / self.hull_area;
            let input = input.motion(BodyMotion { linear_velocity, angular_velocity, mass: rb.mass() * share });
            let hull = part.mesh.as_hull();
            let result = if self.keep_pieces {
                part.scratch.compute_with_pieces(&hull, &input)
            } else {
                part.scratch.compute(&hull, &input)
            };
            part.last = result.ok();
            let forces = result.map_err(SkipReason::Solver)?;
            out.breakdown += forces.breakdown;
            out.wetted_area += forces.wetted_area;
            out.waterline_length += forces.waterline_length;
        }
        // Damping and radiation act on the velocity relative to the water at G: one query.
        let relative = if params.damping.is_some() || (params.radiation.is_some() && self.radiation.is_some()) {
            linear_velocity - water.velocity(&com_ws, time)
        } else {
            Vector3::zeros()
        };
        if let Some(damping) = &params.damping {
            let ratio = (out.wetted_area / self.hull_area).min(1.0);
            out.breakdown[ForceKind::Damping] = damping_wrench(damping, ratio, relative, angular_velocity);
        }
        for thruster in &self.thrusters {
            let w = thruster.wrench(&isometry, &com_ws, water, time);
            out.propulsion.force += w.force;
            out.propulsion.torque += w.torque;
        }
        for rudder in &self.rudders {
            let w = rudder.wrench(&isometry, &com_ws, &linear_velocity, &angular_velocity, water, time, fluid.density);
            out.propulsion.force += w.force;
            out.propulsion.torque += w.torque;
        }
        let water_total = out.breakdown.total();
        out.force = water_total.force + out.propulsion.force;
        out.torque = water_total.torque + out.propulsion.torque;
        if let (Some(scales), Some(coefficients)) = (&params.radiation, &self.radiation) {
            let other = Wrench { force: out.force, torque: out.torque };
            let gravity = Vector3::new(0.0, -fluid.gravity * rb.mass() * rb.gravity_scale(), 0.0);
            let w = coefficients
                .wrench(
                    scales,
                    &isometry.rotation,
                    rb.mass(),
                    &inertia_at(rb, &isometry.rotation),
                    &gravity,
                    &other,
                    &relative,
                    &angular_velocity,
                )
                .map_err(SkipReason::Solver)?;
            out.breakdown[ForceKind::Radiation] = w;
            out.force += w.force;
            out.torque += w.torque;
        }
        let finite = out.force.iter().chain(out.torque.iter()).all(|c| c.is_finite());
        if !finite {
            return Err(SkipReason::Solver(hull_core::StepError::NonFiniteResult));
        }
        Ok(out)
    }

    /// Replaces the controller's force on the rapier body (see the crate docs).
    fn apply(&mut self, bodies: &mut RigidBodySet) {
        let new = if self.status.is_ok() {
            Wrench { force: self.forces.force, torque: self.forces.torque }
        } else {
            Wrench::zero()
        };
        let wake = self.status.is_ok() && self.forces.wetted_area > 0.0;
        self.replace(bodies, new, wake);
    }

    /// Replaces the controller's force on the rapier body by `new`, keeping the user's.
    fn replace(&mut self, bodies: &mut RigidBodySet, new: Wrench<f32>, wake: bool) {
        let Some(rb) = bodies.get_mut(self.body) else {
            self.applied = Wrench::zero();
            return;
        };
        let user_force = without_ours(convert::vector(rb.user_force()), self.applied.force);
        let user_torque = without_ours(convert::vector(rb.user_torque()), self.applied.torque);
        rb.reset_forces(false);
        rb.reset_torques(false);
        rb.add_force(convert::glam(user_force + new.force), wake);
        rb.add_torque(convert::glam(user_torque + new.torque), wake);
        self.applied = if rb.is_dynamic() { new } else { Wrench::zero() };
    }
}

/// How long the forces of one update are held: `steps` rapier steps of `solver.dt` each.
#[derive(Clone, Copy)]
struct Clock<'a> {
    solver: &'a IntegrationParameters,
    steps: usize,
}

impl Clock<'_> {
    /// The whole interval, s.
    fn interval(&self) -> f32 {
        self.solver.dt * self.steps as f32
    }
}

/// `current − ours`, snapped to zero when it is only the rounding of that subtraction.
fn without_ours(current: Vector3<f32>, ours: Vector3<f32>) -> Vector3<f32> {
    let user = current - ours;
    if user.norm() <= 8.0 * f32::EPSILON * (current.norm() + ours.norm()) { Vector3::zeros() } else { user }
}

/// The floating bodies of a rapier world, the water's physical constants, the water time,
/// and the default hydrodynamic parameters.
///
/// Call [`FloatingBodySet::update`] (or [`FloatingBodySet::update_world`]) once per physics
/// step, before the step. It computes the water forces on every registered body from the
/// body's pose and velocity at the current water time, applies them (see the crate docs for
/// how they coexist with yours), and advances the water time by `dt`.
#[derive(Clone, Debug)]
pub struct FloatingBodySet {
    bodies: Vec<Option<FloatingBody>>,
    /// Water density and gravity (sea water by default). Keep `gravity` equal to the
    /// world's.
    pub fluid: Fluid<f32>,
    /// Hydrodynamic parameters of bodies that have none of their own.
    pub params: HydrodynamicParams<f32>,
    /// Whether [`FloatingBodySet::update`] computes the bodies on rayon's thread pool (with
    /// the `parallel` feature; on by default there). The results are the same either way.
    #[cfg(feature = "parallel")]
    pub parallel: bool,
    /// Whether [`FloatingBodySet::insert`] computes each body's radiation coefficients from
    /// its hulls (on by default): a boundary-element solve of the body at rest, about 0.2 s
    /// per frequency for 600 triangles under water and a few frequencies, once per hull
    /// model and loading (bodies of the same meshes and mass properties share one solve, in
    /// this process).
    /// Switch it off to insert without that cost, and give [`FloatingBody::radiation`]
    /// yourself, or none.
    pub auto_radiation: bool,
    time: f32,
}

/// At most this many hull triangles (all hulls of a body) for [`FloatingBodySet::insert`]'s
/// radiation solve: about 1 200 under water for a boat floating at half its height (its cost
/// grows as the cube of those: about 1 s per frequency at 1 000). Checked before the cut, on
/// the mesh; above it the body gets none and [`FloatingBody::radiation_error`] says so. Call
/// [`hull_core::potential_flow::natural_radiation`] yourself for larger meshes (offline).
pub const RADIATION_TRIANGLE_LIMIT: usize = 2400;

/// The radiation solves of this process, for the bodies inserted after with the same meshes,
/// mass properties and water (by value: the same inputs give the same bits, so the cache
/// changes no result). The oldest goes past [`RADIATION_CACHE_SIZE`].
static RADIATION_CACHE: std::sync::Mutex<Vec<CachedRadiation>> = std::sync::Mutex::new(Vec::new());

/// How many solves [`RADIATION_CACHE`] keeps.
const RADIATION_CACHE_SIZE: usize = 32;

/// One radiation solve, kept for the bodies inserted after with the same meshes and mass
/// properties.
#[derive(Clone, Debug)]
struct CachedRadiation {
    meshes: Vec<Arc<OwnedHull<f32>>>,
    mass_properties: [u32; 10],
    fluid: [u32; 2],
    result: Result<RadiationCoefficients<f32>, PotentialFlowError>,
}

impl Default for FloatingBodySet {
    fn default() -> Self {
        Self::new()
    }
}

/// ## Construction and registration
impl FloatingBodySet {
    /// No bodies, sea water, [`HydrodynamicParams::default`], water time 0.
    pub fn new() -> Self {
        Self {
            bodies: Vec::new(),
            fluid: Fluid::sea_water(),
            params: HydrodynamicParams::default(),
            #[cfg(feature = "parallel")]
            parallel: true,
            auto_radiation: true,
            time: 0.0,
        }
    }

    /// Registers a dynamic rigid body with its hull(s).
    ///
    /// Errors: the handle is not in `bodies`, the body is not dynamic, it has no colliders
    /// (for [`HullSource::Colliders`]), a collider's shape has no closed surface, or a mesh
    /// is invalid.
    pub fn insert(
        &mut self,
        bodies: &RigidBodySet,
        colliders: &ColliderSet,
        body: RigidBodyHandle,
        source: HullSource,
    ) -> Result<FloatingBodyHandle, HullRapierError> {
        let rb = bodies.get(body).ok_or(HullRapierError::UnknownBody)?;
        if !rb.is_dynamic() {
            return Err(HullRapierError::NotDynamic);
        }
        let meshes = match source {
            HullSource::Colliders => shared(meshes_from_colliders(rb, colliders, ShapeResolution::default())?),
            HullSource::CollidersWith(resolution) => shared(meshes_from_colliders(rb, colliders, resolution)?),
            HullSource::Mesh(mesh) => vec![Arc::new(mesh)],
            HullSource::Meshes(meshes) => shared(meshes),
            HullSource::Shared(mesh) => vec![mesh],
        };
        if meshes.is_empty() {
            return Err(HullRapierError::Mesh(hull_core::MeshError::Empty));
        }
        let (radiation, radiation_error) = if self.auto_radiation {
            match self.radiation_for(rb, &meshes) {
                Ok(r) => (Some(r), None),
                Err(e) => (None, Some(e)),
            }
        } else {
            (None, None)
        };
        let parts: Vec<HullPart> = meshes.into_iter().map(HullPart::new).collect();
        let hull_area = parts.iter().map(|p| p.mesh.properties().area).sum();
        let com = convert::point(rb.center_of_mass());
        let handle = FloatingBodyHandle(self.bodies.len() as u32);
        self.bodies.push(Some(FloatingBody {
            body,
            parts,
            hull_area,
            thrusters: Vec::new(),
            rudders: Vec::new(),
            params: None,
            keep_pieces: false,
            radiation,
            radiation_error,
            applied: Wrench::zero(),
            forces: BodyForces::zero(com, hull_area),
            status: Ok(()),
        }));
        Ok(handle)
    }

    /// Recomputes `handle`'s radiation coefficients from its hulls and its rigid body's mass
    /// properties now (after a change of loading, say), as [`FloatingBodySet::insert`] does.
    pub fn compute_radiation(
        &mut self,
        handle: FloatingBodyHandle,
        bodies: &RigidBodySet,
    ) -> Result<(), PotentialFlowError> {
        let Some(fb) = self.get(handle) else { return Err(PotentialFlowError::NoSubmergedPanels) };
        let Some(rb) = bodies.get(fb.body) else { return Err(PotentialFlowError::NoSubmergedPanels) };
        let meshes: Vec<Arc<OwnedHull<f32>>> = fb.parts.iter().map(|p| p.mesh.clone()).collect();
        let result = self.radiation_for(rb, &meshes);
        let fb = self.get_mut(handle).expect("looked up above");
        fb.radiation = result.ok();
        fb.radiation_error = result.err();
        result.map(|_| ())
    }

    /// The radiation coefficients of a body of `meshes` with `rb`'s mass properties, from the
    /// cache or solved (and cached).
    fn radiation_for(
        &self,
        rb: &RigidBody,
        meshes: &[Arc<OwnedHull<f32>>],
    ) -> Result<RadiationCoefficients<f32>, PotentialFlowError> {
        let props = rb.mass_properties().local_mprops;
        let (com, principal) = (convert::vector(props.local_com), convert::vector(props.principal_inertia()));
        let q = props.principal_inertia_local_frame;
        let mass_properties =
            [rb.mass(), com.x, com.y, com.z, principal.x, principal.y, principal.z, q.x, q.y, q.z].map(f32::to_bits);
        let fluid = [self.fluid.density.to_bits(), self.fluid.gravity.to_bits()];
        let same = |c: &CachedRadiation| {
            c.mass_properties == mass_properties
                && c.fluid == fluid
                && c.meshes.len() == meshes.len()
                && c.meshes
                    .iter()
                    .zip(meshes)
                    .all(|(a, b)| Arc::ptr_eq(a, b) || (a.vertices() == b.vertices() && a.triangles() == b.triangles()))
        };
        // A poisoned lock only means a panic elsewhere while it was held: the entries are
        // whole (each is pushed at once), so keep using them.
        let cache = RADIATION_CACHE.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(cached) = cache.iter().find(|c| same(c)) {
            return cached.result;
        }
        drop(cache);
        let result = solve_radiation(rb, meshes, &self.fluid);
        let mut cache = RADIATION_CACHE.lock().unwrap_or_else(|e| e.into_inner());
        if cache.len() >= RADIATION_CACHE_SIZE {
            cache.remove(0);
        }
        cache.push(CachedRadiation { meshes: meshes.to_vec(), mass_properties, fluid, result });
        result
    }

    /// Unregisters a body and takes the controller's last force off it.
    pub fn remove(&mut self, handle: FloatingBodyHandle, bodies: &mut RigidBodySet) -> Option<FloatingBody> {
        let mut fb = self.bodies.get_mut(handle.0 as usize)?.take()?;
        fb.status = Err(SkipReason::BodyRemoved);
        fb.apply(bodies);
        Some(fb)
    }
}

/// ## Access
impl FloatingBodySet {
    /// A registered body.
    pub fn get(&self, handle: FloatingBodyHandle) -> Option<&FloatingBody> {
        self.bodies.get(handle.0 as usize)?.as_ref()
    }

    /// A registered body, to set its thrusters, rudders or parameters.
    pub fn get_mut(&mut self, handle: FloatingBodyHandle) -> Option<&mut FloatingBody> {
        self.bodies.get_mut(handle.0 as usize)?.as_mut()
    }

    /// Every registered body, in registration order.
    pub fn iter(&self) -> impl Iterator<Item = (FloatingBodyHandle, &FloatingBody)> {
        self.bodies.iter().enumerate().filter_map(|(i, b)| b.as_ref().map(|b| (FloatingBodyHandle(i as u32), b)))
    }

    /// Number of registered bodies.
    pub fn len(&self) -> usize {
        self.bodies.iter().filter(|b| b.is_some()).count()
    }

    /// Whether no body is registered.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The water time, s: the time the next update evaluates the water at.
    pub fn time(&self) -> f32 {
        self.time
    }

    /// Sets the water time, s.
    pub fn set_time(&mut self, time: f32) {
        self.time = time;
    }

    /// Forgets the controller's record of the force it added to `handle`'s body: call it
    /// after resetting that body's forces yourself.
    pub fn forget_applied(&mut self, handle: FloatingBodyHandle) {
        if let Some(fb) = self.get_mut(handle) {
            fb.applied = Wrench::zero();
        }
    }

    /// Forgets the slamming history of `handle`'s hulls: call it after teleporting the body,
    /// so that the jump is not taken for a slam.
    pub fn reset_history(&mut self, handle: FloatingBodyHandle) {
        if let Some(fb) = self.get_mut(handle) {
            for part in &mut fb.parts {
                part.scratch.reset_history();
            }
        }
    }
}

/// ## The per-step update
impl FloatingBodySet {
    /// Computes and applies the water forces on every registered body for the coming physics
    /// step of `solver.dt` seconds, then advances the water time by `solver.dt`. Call it before
    /// every physics step, with the integration parameters that step uses.
    ///
    /// The forces are evaluated at the pose each body is predicted to have [`lead_time`]
    /// after the step's start (constant velocity), with the water at that time too: with
    /// rapier's substeps this is what keeps a floating body's free heave and roll at constant
    /// amplitude (TESTING.md, the coupling's energy tests). [`BodyForces::center_of_mass`] and
    /// the pieces are those of that pose.
    ///
    /// Never panics on bad state: a removed or no-longer-dynamic body, or a step the solver
    /// refuses (NaN state, a water query outside a height field...), is skipped with the
    /// reason in [`FloatingBody::status`], and no non-finite force reaches rapier.
    pub fn update<W: WaterSurface<f32> + Sync + ?Sized>(
        &mut self,
        bodies: &mut RigidBodySet,
        water: &W,
        solver: &IntegrationParameters,
    ) {
        self.update_steps(bodies, water, solver, 1);
    }

    /// [`FloatingBodySet::update`] for forces held through `steps` rapier steps of
    /// `solver.dt` each, as an engine that runs several `PhysicsPipeline::step`s between
    /// two updates does (bevy_rapier's substeps): the forces are those of the pose
    /// [`lead_time`]`(steps · dt, steps · N)` ahead, and the water time advances by
    /// `steps · dt`. `steps = 0` does nothing (no step will run).
    pub fn update_steps<W: WaterSurface<f32> + Sync + ?Sized>(
        &mut self,
        bodies: &mut RigidBodySet,
        water: &W,
        solver: &IntegrationParameters,
        steps: usize,
    ) {
        if steps == 0 {
            return;
        }
        let clock = Clock { solver, steps };
        let (time, fluid, params) = (self.time, self.fluid, self.params);
        let read: &RigidBodySet = bodies;
        #[cfg(feature = "parallel")]
        if self.parallel {
            use rayon::prelude::*;
            self.bodies.par_iter_mut().flatten().for_each(|fb| {
                fb.compute(read.get(fb.body), water, time, clock, &fluid, &params);
            });
        } else {
            for fb in self.bodies.iter_mut().flatten() {
                fb.compute(read.get(fb.body), water, time, clock, &fluid, &params);
            }
        }
        #[cfg(not(feature = "parallel"))]
        for fb in self.bodies.iter_mut().flatten() {
            fb.compute(read.get(fb.body), water, time, clock, &fluid, &params);
        }
        for fb in self.bodies.iter_mut().flatten() {
            fb.apply(bodies);
        }
        self.time += clock.interval();
    }

    /// Takes the controller's forces off every body, leaving the user's (the forces the
    /// bodies held before the last update, plus what was added since).
    ///
    /// For an engine that keeps rapier's forces between its own steps and rewrites them from
    /// its components (bevy_rapier resets a body's forces to its `ExternalForce` when that
    /// changes): call it after the step, and the rapier bodies hold only the user's forces
    /// until the next [`FloatingBodySet::update`]. [`FloatingBody::forces`] keeps the last
    /// update's forces.
    pub fn withdraw(&mut self, bodies: &mut RigidBodySet) {
        for fb in self.bodies.iter_mut().flatten() {
            fb.replace(bodies, Wrench::zero(), false);
        }
    }

    /// [`FloatingBodySet::update`] for a [`PhysicsWorld`], with its integration parameters.
    pub fn update_world<W: WaterSurface<f32> + Sync + ?Sized>(&mut self, world: &mut PhysicsWorld, water: &W) {
        self.update(&mut world.bodies, water, &world.integration_parameters);
    }
}

/// [`natural_radiation`] for a rigid body of `meshes` (f32, turned to f64), within
/// [`RADIATION_TRIANGLE_LIMIT`].
fn solve_radiation(
    rb: &RigidBody,
    meshes: &[Arc<OwnedHull<f32>>],
    fluid: &Fluid<f32>,
) -> Result<RadiationCoefficients<f32>, PotentialFlowError> {
    let hulls: Vec<OwnedHull<f64>> = meshes
        .iter()
        .map(|m| {
            let vertices = m.vertices().iter().map(|p| p.cast::<f64>()).collect();
            OwnedHull::new(vertices, m.triangles().to_vec())
        })
        .collect::<Result<_, _>>()
        .map_err(|_| PotentialFlowError::NoSubmergedPanels)?;
    // Checked on the mesh, before the rest draft and the cut: most boats have about half
    // their triangles under water.
    let triangles: usize = hulls.iter().map(|h| h.triangles().len()).sum();
    if triangles > RADIATION_TRIANGLE_LIMIT {
        return Err(PotentialFlowError::TooManyPanels { count: triangles, limit: RADIATION_TRIANGLE_LIMIT });
    }
    let props = rb.mass_properties().local_mprops;
    let inertia = inertia_at(rb, &UnitQuaternion::identity()).cast::<f64>();
    let views: Vec<_> = hulls.iter().map(|h| h.as_hull()).collect();
    let fluid = Fluid { density: fluid.density as f64, gravity: fluid.gravity as f64 };
    let com = convert::point(props.local_com).cast::<f64>();
    let r = natural_radiation(&views, rb.mass() as f64, &com, &inertia, &fluid)?;
    RadiationCoefficients::new(r.coefficients.added_mass().cast(), r.coefficients.damping().cast())
        .map_err(|_| PotentialFlowError::Singular)
}

/// The body's inertia tensor about its centre of mass, kg·m², turned by `rotation` (the
/// identity: the body frame).
fn inertia_at(rb: &RigidBody, rotation: &UnitQuaternion<f32>) -> Matrix3<f32> {
    let props = &rb.mass_properties().local_mprops;
    let frame = UnitQuaternion::new_unchecked(Quaternion::from(props.principal_inertia_local_frame));
    let axes = (rotation * frame).to_rotation_matrix().into_inner();
    axes * Matrix3::from_diagonal(&convert::vector(props.principal_inertia())) * axes.transpose()
}

/// How far ahead of the step's start the forces are evaluated, s: `(N − 1)/(2N) · dt` for
/// rapier's `N` substeps.
///
/// Rapier holds an external force through its `N` substeps while the position moves with
/// the velocity of each substep, so a step from `(x, v)` under a force `F` ends at
/// `x + dt v + (N + 1)/(2N) dt² F/m` with `v + dt F/m`. For a stiffness `k` evaluated at
/// `x + τ v`, the determinant of that linear map is `1 + (1 − (N + 1)/(2N) − τ/dt) k dt²/m`,
/// so the step gains energy (by `(N − 1)/(4N) (ω dt)²` per step for the start pose, a damping
/// ratio of `−(N − 1)/(4N) ω dt`: −0.011 for a 1 m cube at 60 Hz) unless `τ = (N − 1)/(2N) dt`,
/// where the map preserves area and so the amplitude. `N = 1` gives `τ = 0`: plain symplectic
/// Euler.
pub fn lead_time(dt: f32, substeps: usize) -> f32 {
    let n = substeps.max(1) as f32;
    (n - 1.0) / (2.0 * n) * dt
}

/// The pose a body at `position` reaches after `lead` seconds at constant velocity: its centre
/// of mass (`local_com`, body frame) moves by `lead · v`, and it turns by `lead · ω` about it.
fn predicted(
    position: &Isometry3<f32>,
    local_com: &Point3<f32>,
    linear_velocity: &Vector3<f32>,
    angular_velocity: &Vector3<f32>,
    lead: f32,
) -> Isometry3<f32> {
    let com = position * local_com + linear_velocity * lead;
    let rotation = UnitQuaternion::from_scaled_axis(angular_velocity * lead) * position.rotation;
    let translation = com - rotation * local_com;
    Isometry3::from_parts(Translation3::from(translation), rotation)
}

fn shared(meshes: Vec<OwnedHull<f32>>) -> Vec<Arc<OwnedHull<f32>>> {
    meshes.into_iter().map(Arc::new).collect()
}

fn meshes_from_colliders(
    rb: &RigidBody,
    colliders: &ColliderSet,
    resolution: ShapeResolution,
) -> Result<Vec<OwnedHull<f32>>, HullRapierError> {
    if rb.colliders().is_empty() {
        return Err(HullRapierError::NoColliders);
    }
    rb.colliders()
        .iter()
        .map(|&h| {
            let collider = colliders.get(h).ok_or(HullRapierError::NoColliders)?;
            hull_from_collider(h, collider, resolution)
        })
        .collect()
}
