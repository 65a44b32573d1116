//! The plugin: registration, the per-frame update inside bevy_rapier's schedule, and the
//! withdrawal of the forces after the step.

use std::collections::BTreeMap;

use bevy::ecs::intern::Interned;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;
use bevy_rapier3d::plugin::context::{
    RapierContextColliders, RapierContextEntityLink, RapierContextSimulation, RapierRigidBodySet,
    SimulationToRenderTime,
};
use bevy_rapier3d::plugin::{PhysicsSet, RapierConfiguration, TimestepMode};
use bevy_rapier3d::prelude::{Collider, RapierColliderHandle, RapierRigidBodyHandle, RigidBody};
use bevy_rapier3d::rapier::dynamics::{IntegrationParameters, RigidBodyHandle, RigidBodySet};
use hull_rapier::hull_core::{Fluid, HydrodynamicParams};
use hull_rapier::{FloatingBody, FloatingBodyHandle, FloatingBodySet, HullSource};

use crate::components::{Floating, FloatingHull, FloatingState, FloatingStatus, Radiation, Rudders, Thrusters, vec3};
use crate::water::HullWater;

/// Water forces on bevy_rapier3d bodies: add it after `RapierPhysicsPlugin`, in the same
/// schedule (`PostUpdate` by default; [`HullPlugin::in_fixed_schedule`] with
/// `RapierPhysicsPlugin::in_fixed_schedule`).
///
/// Each physics update, between bevy_rapier's [`PhysicsSet::SyncBackend`] and
/// [`PhysicsSet::StepSimulation`] ([`HullSystems::Apply`]), it registers new [`Floating`]
/// bodies and drops removed ones, works out from the [`TimestepMode`] how many rapier steps
/// the coming `StepSimulation` runs and how long, and applies to every body the forces of
/// the pose `hull_rapier::lead_time` of that whole interval ahead (the energy-correct
/// coupling, held through bevy_rapier's substeps). After the step ([`HullSystems::Withdraw`])
/// it takes its forces off again, so that the rapier bodies hold only yours (bevy_rapier's
/// `ExternalForce`, or what you add to rapier directly) between updates.
pub struct HullPlugin {
    schedule: Interned<dyn ScheduleLabel>,
}

impl Default for HullPlugin {
    /// In `PostUpdate`, where `RapierPhysicsPlugin` runs by default.
    fn default() -> Self {
        Self { schedule: PostUpdate.intern() }
    }
}

impl HullPlugin {
    /// In `FixedUpdate`, for `RapierPhysicsPlugin::in_fixed_schedule()`.
    pub fn in_fixed_schedule(self) -> Self {
        self.in_schedule(FixedUpdate)
    }

    /// In `schedule`: the one `RapierPhysicsPlugin` runs in.
    pub fn in_schedule(mut self, schedule: impl ScheduleLabel) -> Self {
        self.schedule = schedule.intern();
        self
    }
}

/// The plugin's systems, ordered around bevy_rapier's [`PhysicsSet`]s.
#[derive(SystemSet, Debug, Hash, PartialEq, Eq, Clone, Copy)]
pub enum HullSystems {
    /// Registers and unregisters bodies and applies the water forces: after
    /// [`PhysicsSet::SyncBackend`], before [`PhysicsSet::StepSimulation`]. Set thrusters and
    /// rudders before it.
    Apply,
    /// Takes the water forces off the rapier bodies: after [`PhysicsSet::StepSimulation`],
    /// before [`PhysicsSet::Writeback`].
    Withdraw,
}

impl Plugin for HullPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<HullWater>().init_resource::<FloatingBodies>();
        app.configure_sets(
            self.schedule,
            (
                HullSystems::Apply.after(PhysicsSet::SyncBackend).before(PhysicsSet::StepSimulation),
                HullSystems::Withdraw.after(PhysicsSet::StepSimulation).before(PhysicsSet::Writeback),
            ),
        );
        app.add_systems(self.schedule, apply_water_forces.in_set(HullSystems::Apply));
        app.add_systems(self.schedule, withdraw_water_forces.in_set(HullSystems::Withdraw));
    }
}

/// Every registered floating body, one `hull_rapier::FloatingBodySet` per rapier context.
#[derive(Resource)]
pub struct FloatingBodies {
    contexts: BTreeMap<Entity, ContextBodies>,
    /// Hydrodynamic parameters of bodies whose [`Floating::params`] is `None`.
    pub params: HydrodynamicParams<f32>,
    /// Whether the bodies of a context are computed on rayon's thread pool (with the
    /// `parallel` feature; on by default there). The results are the same bits either way.
    #[cfg(feature = "parallel")]
    pub parallel: bool,
}

#[allow(clippy::derivable_impls)] // Not derivable with the `parallel` feature (on by default there).
impl Default for FloatingBodies {
    fn default() -> Self {
        Self {
            contexts: BTreeMap::new(),
            params: HydrodynamicParams::default(),
            #[cfg(feature = "parallel")]
            parallel: true,
        }
    }
}

/// The floating bodies of one rapier context.
struct ContextBodies {
    set: FloatingBodySet,
    tracked: BTreeMap<Entity, Tracked>,
}

/// What a registered entity was registered with.
struct Tracked {
    handle: FloatingBodyHandle,
    body: RigidBodyHandle,
    hull: FloatingHull,
    /// Whether its coefficients are [`Radiation::Auto`]'s, so that a change to `Auto` from
    /// `Off` or `Given` solves them (and a change of the other settings does not).
    auto_radiation: bool,
}

impl FloatingBodies {
    /// The registered body of `entity`, with its hulls, last forces and pieces.
    pub fn get(&self, entity: Entity) -> Option<&FloatingBody> {
        self.contexts.values().find_map(|c| c.set.get(c.tracked.get(&entity)?.handle))
    }

    /// The hull-rapier set of the rapier context `context` (the entity holding its
    /// `RapierContextSimulation`), for what the components do not say.
    pub fn set(&self, context: Entity) -> Option<&FloatingBodySet> {
        self.contexts.get(&context).map(|c| &c.set)
    }

    /// How many bodies are registered, in every context.
    pub fn len(&self) -> usize {
        self.contexts.values().map(|c| c.tracked.len()).sum()
    }

    /// Whether none is.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The rapier steps the coming `StepSimulation` runs: their integration parameters (the
/// context's, with each step's `dt`) and how many; no step when the count is zero.
///
/// It repeats bevy_rapier's own arithmetic (`RapierContextSimulation::step_simulation`) with
/// the same `f32` operations, so that the count and length agree with it to the bit.
pub fn coming_steps(
    mode: TimestepMode,
    context: &IntegrationParameters,
    frame_delta: f32,
    sim_to_render: f32,
) -> (IntegrationParameters, usize) {
    let mut params = *context;
    let (dt, steps) = match mode {
        TimestepMode::Fixed { dt, substeps } => (dt / substeps as f32, substeps),
        TimestepMode::Variable { max_dt, time_scale, substeps } => {
            ((frame_delta * time_scale).min(max_dt) / substeps as f32, substeps)
        }
        TimestepMode::Interpolated { dt, time_scale, substeps } => {
            let mut diff = sim_to_render + frame_delta;
            let mut frames = 0;
            // The same loop as bevy_rapier's, bounded: a `dt` of zero or NaN steps nothing.
            while diff > 0.0 && dt > 0.0 && frames < MAX_INTERPOLATED_FRAMES {
                diff -= dt;
                frames += 1;
            }
            (dt / substeps as f32 * time_scale, frames * substeps)
        }
    };
    params.dt = dt;
    // bevy_rapier skips a step of zero length (or NaN: `dt > 0` is false for it).
    let steps = if dt > 0.0 { steps } else { 0 };
    (params, steps)
}

/// More catch-up steps than a frame can ask for: a `dt` tiny against the frame time would
/// otherwise make the emulation of bevy_rapier's loop as slow as that loop.
const MAX_INTERPOLATED_FRAMES: usize = 1 << 20;

type FloatingQuery<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        Ref<'static, Floating>,
        &'static RapierRigidBodyHandle,
        &'static RapierContextEntityLink,
        &'static mut FloatingState,
        Option<&'static Thrusters>,
        Option<&'static Rudders>,
    ),
>;

type ContextQuery<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        &'static RapierContextSimulation,
        &'static mut RapierRigidBodySet,
        &'static RapierContextColliders,
        &'static RapierConfiguration,
        &'static SimulationToRenderTime,
    ),
>;

/// The collider entities changed or added since the last update.
type ChangedColliders<'w, 's> = Query<'w, 's, Entity, Or<(Changed<Collider>, Added<RapierColliderHandle>)>>;

/// [`HullSystems::Apply`].
#[allow(clippy::too_many_arguments)]
fn apply_water_forces(
    mut registry: ResMut<FloatingBodies>,
    mut water: ResMut<HullWater>,
    mode: Res<TimestepMode>,
    time: Res<Time>,
    mut floating: FloatingQuery,
    changed_colliders: ChangedColliders,
    changed_bodies: Query<Entity, Changed<RigidBody>>,
    mut contexts: ContextQuery,
) {
    let registry = &mut *registry;
    // Contexts that are gone take their bodies with them.
    registry.contexts.retain(|context, _| contexts.contains(*context));

    // Bodies whose hull is to be rebuilt: a collider of theirs changed, or their rigid body.
    let mut rebuild: Vec<Entity> = changed_bodies.iter().collect();
    for collider in &changed_colliders {
        for (_, _, set, colliders, _, _) in &contexts {
            if let Some(parent) = colliders.collider_parent(set, collider) {
                rebuild.push(parent);
            }
        }
    }

    // Unregister what is gone, moved context or changed rigid body.
    for (context_entity, context) in &mut registry.contexts {
        let Ok((_, _, mut rapier, ..)) = contexts.get_mut(*context_entity) else { continue };
        context.tracked.retain(|entity, tracked| {
            let keep = floating.get(*entity).is_ok_and(|(_, f, handle, link, ..)| {
                link.0 == *context_entity && handle.0 == tracked.body && f.hull == tracked.hull
            }) && !rebuild.contains(entity);
            if !keep {
                context.set.remove(tracked.handle, &mut rapier.bodies);
            }
            keep
        });
    }

    // Register what is new (or was dropped above to be rebuilt).
    let density = water.density;
    for (entity, f, handle, link, mut state, ..) in &mut floating {
        let Ok((_, _, rapier, colliders, config, _)) = contexts.get(link.0) else { continue };
        let context = registry
            .contexts
            .entry(link.0)
            .or_insert_with(|| ContextBodies { set: FloatingBodySet::new(), tracked: BTreeMap::new() });
        let tracked = context.tracked.contains_key(&entity);
        let failed = matches!(state.status, FloatingStatus::Failed(_));
        if tracked || (failed && !f.is_changed() && !rebuild.contains(&entity)) {
            if tracked && f.is_changed() {
                let entry = context.tracked.get_mut(&entity).expect("tracked");
                let auto = matches!(f.radiation, Radiation::Auto);
                let solve = auto && !entry.auto_radiation;
                entry.auto_radiation = auto;
                let handle = entry.handle;
                if solve {
                    // The outcome is the body's `radiation_error`, which `configure` reports.
                    context.set.fluid = fluid(density, config);
                    let _ = context.set.compute_radiation(handle, &rapier.bodies);
                }
                configure(context.set.get_mut(handle), &f, &mut state);
            }
            continue;
        }
        context.set.fluid = fluid(density, config);
        context.set.auto_radiation = matches!(f.radiation, Radiation::Auto);
        let source = match &f.hull {
            FloatingHull::Colliders(resolution) => HullSource::CollidersWith(*resolution),
            FloatingHull::Mesh(mesh) => HullSource::Shared(mesh.clone()),
        };
        match context.set.insert(&rapier.bodies, &colliders.colliders, handle.0, source) {
            Ok(h) => {
                let auto_radiation = context.set.auto_radiation;
                context
                    .tracked
                    .insert(entity, Tracked { handle: h, body: handle.0, hull: f.hull.clone(), auto_radiation });
                configure(context.set.get_mut(h), &f, &mut state);
            }
            Err(error) => {
                log::warn!("hull-bevy: entity {entity} cannot float: {error}");
                state.status = FloatingStatus::Failed(error);
            }
        }
    }

    // Thrusters and rudders, as the game set them this frame.
    for context in registry.contexts.values_mut() {
        for (entity, tracked) in &context.tracked {
            let (Ok((.., thrusters, rudders)), Some(fb)) = (floating.get(*entity), context.set.get_mut(tracked.handle))
            else {
                continue;
            };
            match thrusters {
                Some(t) => fb.thrusters.clone_from(&t.0),
                None => fb.thrusters.clear(),
            }
            match rudders {
                Some(r) => fb.rudders.clone_from(&r.0),
                None => fb.rudders.clear(),
            }
        }
    }

    // The update, held through the steps the coming StepSimulation runs.
    let mut advanced = None;
    for (context_entity, simulation, mut rapier, _, config, sim_to_render) in &mut contexts {
        if !config.physics_pipeline_active {
            continue;
        }
        let (params, steps) =
            coming_steps(*mode, &simulation.integration_parameters, time.delta_secs(), sim_to_render.diff);
        if steps == 0 {
            continue;
        }
        advanced = Some(params.dt * steps as f32);
        let Some(context) = registry.contexts.get_mut(&context_entity) else { continue };
        context.set.fluid = fluid(density, config);
        context.set.params = registry.params;
        #[cfg(feature = "parallel")]
        {
            context.set.parallel = registry.parallel;
        }
        context.set.set_time(water.time);
        context.set.update_steps(&mut rapier.bodies, water.surface(), &params, steps);
        for (entity, tracked) in &context.tracked {
            let (Ok((.., mut state, _, _)), Some(fb)) = (floating.get_mut(*entity), context.set.get(tracked.handle))
            else {
                continue;
            };
            read_back(fb, &rapier.bodies, &water, &mut state);
        }
    }
    // The same sum as each set's clock, so that water and sets agree to the bit.
    if let Some(interval) = advanced {
        water.time += interval;
    }
}

/// [`HullSystems::Withdraw`].
fn withdraw_water_forces(mut registry: ResMut<FloatingBodies>, mut contexts: Query<(Entity, &mut RapierRigidBodySet)>) {
    for (context_entity, mut rapier) in &mut contexts {
        if let Some(context) = registry.contexts.get_mut(&context_entity) {
            context.set.withdraw(&mut rapier.bodies);
        }
    }
}

/// The set's water: the resource's density, the context's gravity.
fn fluid(density: f32, config: &RapierConfiguration) -> Fluid<f32> {
    Fluid { density, gravity: -config.gravity.y }
}

/// Copies a [`Floating`]'s settings onto its registered body.
fn configure(fb: Option<&mut FloatingBody>, f: &Floating, state: &mut FloatingState) {
    let Some(fb) = fb else { return };
    fb.params = f.params;
    fb.keep_pieces = f.keep_pieces;
    match &f.radiation {
        // Solved at registration, or on the change to `Auto` before this call.
        Radiation::Auto => {}
        Radiation::Off => fb.radiation = None,
        Radiation::Given(coefficients) => fb.radiation = Some(**coefficients),
    }
    state.status = FloatingStatus::Active { radiation_error: fb.radiation_error() };
}

/// Fills a [`FloatingState`] from the last update.
fn read_back(fb: &FloatingBody, bodies: &RigidBodySet, water: &HullWater, state: &mut FloatingState) {
    let forces = fb.forces();
    state.status = match fb.status() {
        Ok(()) => FloatingStatus::Active { radiation_error: fb.radiation_error() },
        Err(reason) => FloatingStatus::Skipped(reason),
    };
    state.force = vec3(forces.force);
    state.torque = vec3(forces.torque);
    state.breakdown = forces.breakdown;
    state.propulsion = forces.propulsion;
    state.center_of_mass = vec3(forces.center_of_mass.coords);
    state.wetted_area = forces.wetted_area;
    state.hull_area = forces.hull_area;
    state.waterline_length = forces.waterline_length;
    state.draft = draft(fb, bodies, water);
    state.waterline.clear();
    if fb.keep_pieces {
        state.waterline.extend(fb.waterline_ws().map(|s| s.map(|p| vec3(p.coords))));
    }
}

/// How deep the lowest hull vertex is under the surface above it, m: from the heights the
/// step computed (waves), or from the pose in still water, which the step cuts without them.
fn draft(fb: &FloatingBody, bodies: &RigidBodySet, water: &HullWater) -> Option<f32> {
    let parts = fb.parts();
    let Some(level) = water.surface().uniform_elevation() else {
        let lowest = parts.iter().flat_map(|p| p.scratch().heights()).fold(f32::INFINITY, |a, &h| a.min(h));
        return lowest.is_finite().then_some(-lowest);
    };
    let rb = bodies.get(fb.body())?;
    let pose = rb.position();
    // Only the height of each vertex: the world's up in the body frame, dotted.
    let up = pose.rotation.inverse() * bevy::math::Vec3::Y;
    let lowest = parts
        .iter()
        .flat_map(|p| p.mesh().vertices())
        .map(|v| up.x * v.x + up.y * v.y + up.z * v.z)
        .fold(f32::INFINITY, f32::min);
    lowest.is_finite().then_some(level - (pose.translation.y + lowest))
}
