//! hull-bevy headless: Bevy's time and transforms, bevy_rapier's plugin, ours.

use std::sync::Arc;
use std::time::Duration;

use bevy::prelude::*;
use bevy::time::{TimePlugin, TimeUpdateStrategy};
use bevy_rapier3d::plugin::context::RapierRigidBodySet;
use bevy_rapier3d::prelude::*;
use bevy_rapier3d::rapier::prelude as rapier;
use hull_bevy::hull_core::{Fluid, shapes};
use hull_bevy::hull_rapier::{FloatingBodySet, HullRapierError, HullSource};
use hull_bevy::prelude::*;

// The root crate's amplitude measure, the one its coupling-energy tests use.
#[path = "../../../tests/support/oscillation.rs"]
mod oscillation;
use oscillation::amplitudes;

const DT: f32 = 1.0 / 60.0;

/// Bevy with a manual clock of `frame` seconds per update, bevy_rapier in `mode`, hull-bevy.
fn app(mode: TimestepMode, frame: f32, water: HullWater) -> App {
    let mut app = unfinished_app(mode, frame, water);
    app.finish();
    app
}

/// [`app`] before `App::finish`, for more plugins.
fn unfinished_app(mode: TimestepMode, frame: f32, water: HullWater) -> App {
    let mut app = App::new();
    app.add_plugins((TransformPlugin, TimePlugin, RapierPhysicsPlugin::<NoUserData>::default(), HullPlugin::default()))
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f32(frame)))
        .insert_resource(mode)
        .insert_resource(water);
    app
}

fn fixed(substeps: usize) -> TimestepMode {
    TimestepMode::Fixed { dt: DT, substeps }
}

/// The seed's cube: 1 m, `mass` kg, Unity's drag 0.5 (a linear damping), released at rest
/// with its bottom at the surface.
fn seed_cube(mass: f32) -> impl Bundle {
    seed_cube_at(mass, Vec3::new(0.0, 0.5, 0.0), Floating::from_colliders())
}

/// [`seed_cube`] at `at` with `floating`.
fn seed_cube_at(mass: f32, at: Vec3, floating: Floating) -> impl Bundle {
    (
        Transform::from_translation(at),
        RigidBody::Dynamic,
        Collider::cuboid(0.5, 0.5, 0.5),
        ColliderMassProperties::Mass(mass),
        Damping { linear_damping: 0.5, angular_damping: 0.05 },
        floating,
    )
}

fn run(app: &mut App, frames: usize) {
    for _ in 0..frames {
        app.update();
    }
}

fn position(app: &mut App, entity: Entity) -> Vec3 {
    app.world().get::<Transform>(entity).unwrap().translation
}

fn state(app: &App, entity: Entity) -> FloatingState {
    app.world().get::<FloatingState>(entity).unwrap().clone()
}

#[test]
fn the_seed_cube_floats_at_its_draft_and_the_heavy_one_rests_on_the_seabed() {
    let mut app = app(fixed(1), DT, HullWater::fresh(FlatWater::new(0.0)));
    // The seed's pool: 5 m deep.
    app.world_mut().spawn((Transform::from_xyz(0.0, -5.5, 0.0), RigidBody::Fixed, Collider::cuboid(20.0, 0.5, 20.0)));
    let light = app.world_mut().spawn(seed_cube(800.0)).id();
    let heavy = app.world_mut().spawn(seed_cube_at(1100.0, Vec3::new(5.0, 0.5, 0.0), Floating::from_colliders())).id();
    run(&mut app, 60 * 30);
    // 800 kg / 1000 kg/m³ = 0.8 m³ under water: the centre 0.3 m below the surface.
    let y = position(&mut app, light).y;
    assert!((y - (0.5 - 0.8)).abs() < 1e-3, "the 800 kg cube's centre is at {y} m, not −0.3 m");
    let s = state(&app, light);
    assert!(matches!(s.status, FloatingStatus::Active { .. }), "{:?}", s.status);
    // A cube of density 0.8 is barely stable upright (above 0.79): it may rest a few degrees
    // off, so its draft (the lowest corner's depth) is checked against its pose.
    let pose = *app.world().get::<Transform>(light).unwrap();
    let corners = (0..8).map(|i| Vec3::new([-0.5, 0.5][i & 1], [-0.5, 0.5][i >> 1 & 1], [-0.5, 0.5][i >> 2 & 1]));
    let lowest = corners.map(|c| pose.transform_point(c).y).fold(f32::INFINITY, f32::min);
    let draft = s.draft.unwrap();
    assert!((draft + lowest).abs() < 2e-3, "the 800 kg cube's draft is {draft} m, its lowest corner at {lowest} m");
    assert!(pose.rotation.to_axis_angle().1 < 0.1, "tilted by {:?}", pose.rotation.to_axis_angle());
    let buoyancy = s.force_of(ForceKind::Hydrostatic).y;
    assert!((buoyancy - 800.0 * 9.81).abs() < 0.5, "buoyancy {buoyancy} N against a weight of 7848 N");
    assert!((s.wetted_area - (1.0 + 4.0 * 0.8)).abs() < 2e-3, "wetted area {}", s.wetted_area);
    // 1100 kg outweighs the 1000 kg of water it displaces: on the seabed, its centre 0.5 m up.
    let y = position(&mut app, heavy).y;
    assert!((y - (-5.0 + 0.5)).abs() < 0.02, "the 1100 kg cube's centre is at {y} m, not on the seabed");
    assert!(matches!(state(&app, heavy).status, FloatingStatus::Active { .. }));
}

/// A plain hull-rapier world of the same scene, stepped as bevy_rapier steps its context:
/// `substeps` pipeline steps of `DT / substeps` per frame under one `update_steps`.
fn reference_heave(app: &mut App, mass: f32, substeps: usize, frames: usize) -> Vec<f32> {
    let params = {
        let world = app.world_mut();
        let mut q = world.query::<&bevy_rapier3d::plugin::context::RapierContextSimulation>();
        q.single(world).unwrap().integration_parameters
    };
    let mut world = rapier::PhysicsWorld { integration_parameters: params, ..Default::default() };
    world.integration_parameters.dt = DT / substeps as f32;
    let (body, _) = world.insert(
        rapier::RigidBodyBuilder::dynamic()
            .translation(rapier::Vector::new(0.0, 0.5, 0.0))
            .linear_damping(0.5)
            .angular_damping(0.05),
        rapier::ColliderBuilder::cuboid(0.5, 0.5, 0.5).mass(mass),
    );
    let mut floating = FloatingBodySet::new();
    floating.fluid = Fluid::fresh_water();
    floating
        .insert(&world.bodies, &world.colliders, body, HullSource::CollidersWith(ShapeResolution::default()))
        .unwrap();
    let mut heave = Vec::new();
    for _ in 0..frames {
        let solver = world.integration_parameters;
        floating.update_steps(&mut world.bodies, &FlatWater::new(0.0), &solver, substeps);
        for _ in 0..substeps {
            world.step();
        }
        floating.withdraw(&mut world.bodies);
        heave.push(world.bodies[body].translation().y);
    }
    heave
}

#[test]
fn the_same_scene_gives_the_same_trajectory_as_a_floating_body_set() {
    for substeps in [1, 4] {
        let mut app = app(fixed(substeps), DT, HullWater::fresh(FlatWater::new(0.0)));
        let cube = app.world_mut().spawn(seed_cube(800.0)).id();
        let mut heave = Vec::new();
        for _ in 0..240 {
            app.update();
            heave.push(position(&mut app, cube).y);
        }
        let reference = reference_heave(&mut app, 800.0, substeps, 240);
        let worst = heave.iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
        assert!(worst <= 1e-6, "{substeps} substeps: the trajectories differ by up to {worst} m");
        // It did move: the cube fell 0.8 m and bounced.
        assert!(heave.iter().fold(f32::INFINITY, |a, &b| a.min(b)) < -0.3);
    }
}

/// The free heave of the cube with hydrostatics only, sampled every frame: its damping ratio
/// over `periods` periods of 1.8 s. Checks every frame that the water clock advanced by the
/// steps bevy_rapier ran.
fn heave_damping_ratio(mode: TimestepMode, frame: f32, periods: f32) -> f32 {
    let mut app = app(mode, frame, HullWater::fresh(FlatWater::new(0.0)));
    let cube = app
        .world_mut()
        .spawn((
            Transform::from_xyz(0.0, 0.5 - 0.85, 0.0),
            RigidBody::Dynamic,
            Collider::cuboid(0.5, 0.5, 0.5),
            ColliderMassProperties::Mass(800.0),
            Floating::from_colliders().params(HydrodynamicParams::none()).radiation(Radiation::Off),
        ))
        .id();
    // Bevy's first update has no time delta: it steps nothing in the variable and interpolated
    // modes.
    let frames = (periods * 1.8 / frame) as usize;
    let substep = match mode {
        TimestepMode::Fixed { dt, substeps } => dt / substeps as f32,
        TimestepMode::Variable { max_dt, time_scale, substeps } => (frame * time_scale).min(max_dt) / substeps as f32,
        TimestepMode::Interpolated { dt, time_scale, substeps } => dt / substeps as f32 * time_scale,
    };
    let mut x = Vec::new();
    for frame in 0..frames {
        let before = app.world().resource::<HullWater>().time;
        app.update();
        x.push(position(&mut app, cube).y);
        // The water clock advanced by the rapier steps bevy_rapier ran this frame.
        let world = app.world_mut();
        let mut q = world.query::<&bevy_rapier3d::plugin::context::RapierContextSimulation>();
        let steps = q.single(world).unwrap().step_stats().num_steps;
        let advanced = app.world().resource::<HullWater>().time - before;
        assert!(
            (advanced - steps as f32 * substep).abs() <= 1e-5,
            "frame {frame}: the water advanced {advanced} s over {steps} steps of {substep} s"
        );
    }
    let (first, last, cycles) = amplitudes(&x);
    (first / last).ln() / (2.0 * std::f32::consts::PI * cycles)
}

#[test]
fn free_heave_keeps_its_amplitude_in_every_timestep_mode() {
    let cases = [
        ("fixed, 1 substep", fixed(1), DT),
        ("fixed, 4 substeps", fixed(4), DT),
        ("variable, 2 substeps", TimestepMode::Variable { max_dt: 1.0 / 30.0, time_scale: 1.0, substeps: 2 }, DT),
        // Four 1/120 s steps of 2 substeps each per 1/30 s frame: 8 rapier steps held.
        (
            "interpolated, 4 steps a frame",
            TimestepMode::Interpolated { dt: 1.0 / 120.0, time_scale: 1.0, substeps: 2 },
            1.0 / 30.0,
        ),
    ];
    for (name, mode, frame) in cases {
        let zeta = heave_damping_ratio(mode, frame, 30.0);
        assert!(zeta.abs() <= 0.001, "{name}: damping ratio {zeta}");
    }
}

#[test]
fn user_forces_survive_every_update() {
    let push = Vec3::new(400.0, 0.0, 0.0);
    let mut app = app(fixed(2), DT, HullWater::fresh(FlatWater::new(0.0)));
    let pushed = app.world_mut().spawn((seed_cube(800.0), ExternalForce { force: push, torque: Vec3::ZERO })).id();
    let still = app.world_mut().spawn(seed_cube_at(800.0, Vec3::new(0.0, 0.5, 10.0), Floating::from_colliders())).id();
    for frame in 0..300 {
        app.update();
        // Between updates the rapier body holds the user's force only, bit for bit.
        let world = app.world_mut();
        let handle = world.get::<RapierRigidBodyHandle>(pushed).unwrap().0;
        let mut q = world.query::<&RapierRigidBodySet>();
        let force = q.single(world).unwrap().bodies[handle].user_force();
        assert_eq!([force.x, force.y, force.z], [push.x, push.y, push.z], "frame {frame}");
    }
    let (a, b) = (position(&mut app, pushed), position(&mut app, still));
    // Pushed through the water it moved on in x; the other stayed put. Both float.
    // (The other drifts by millimetres: its faces' diagonals make the drag of its drop
    // slightly asymmetric.)
    assert!(a.x > 1.0 && b.x.abs() < 0.01, "pushed {a}, still {b}");
    assert!((a.y - b.y).abs() < 0.05, "both float: {} and {} m", a.y, b.y);
}

#[test]
fn despawned_and_unfloated_bodies_are_dropped_and_respawned_ones_float() {
    let mut app = app(fixed(1), DT, HullWater::fresh(FlatWater::new(0.0)));
    let a = app.world_mut().spawn(seed_cube(800.0)).id();
    let b = app.world_mut().spawn(seed_cube_at(800.0, Vec3::new(4.0, 0.5, 0.0), Floating::from_colliders())).id();
    run(&mut app, 5);
    assert_eq!(app.world().resource::<FloatingBodies>().len(), 2);
    app.world_mut().despawn(a);
    app.world_mut().entity_mut(b).remove::<Floating>();
    run(&mut app, 120);
    assert_eq!(app.world().resource::<FloatingBodies>().len(), 0);
    // Without its Floating, b has no water force left on it and sinks as a stone does.
    let y = position(&mut app, b).y;
    assert!(y < -5.0, "b is at {y} m");
    let c = app.world_mut().spawn(seed_cube(800.0)).id();
    run(&mut app, 60 * 20);
    assert_eq!(app.world().resource::<FloatingBodies>().len(), 1);
    let y = position(&mut app, c).y;
    assert!((y + 0.3).abs() < 2e-3, "the respawned cube is at {y} m");
}

#[test]
fn a_hull_from_colliders_and_from_a_separate_mesh_float_alike() {
    let mut app = app(fixed(1), DT, HullWater::fresh(FlatWater::new(0.0)));
    let from_colliders = app.world_mut().spawn(seed_cube(800.0)).id();
    // A separate mesh, shared: the collider is only there for the mass and contacts.
    let mesh = Arc::new(shapes::cuboid(hull_bevy::hull_core::nalgebra::Vector3::new(0.5f32, 0.5, 0.5), 1).unwrap());
    let from_mesh = app.world_mut().spawn(seed_cube_at(800.0, Vec3::new(3.0, 0.5, 0.0), Floating::shared(mesh))).id();
    run(&mut app, 60 * 20);
    for entity in [from_colliders, from_mesh] {
        let y = position(&mut app, entity).y;
        assert!((y + 0.3).abs() < 1e-3, "{entity}: centre at {y} m");
        assert!((state(&app, entity).hull_area - 6.0).abs() < 1e-4);
    }
}

#[cfg(feature = "mesh")]
#[test]
fn a_hull_from_a_bevy_render_mesh_is_welded_and_floats() {
    let render = Mesh::from(Cuboid::new(1.0, 1.0, 1.0));
    // 24 corners (4 per face, for the normals) weld into the cube's 8.
    let hull = hull_bevy::hull_from_mesh(&render).unwrap();
    assert_eq!((hull.vertices().len(), hull.triangles().len()), (8, 12));
    assert!((hull.properties().volume - 1.0).abs() < 1e-6);
    let mut app = app(fixed(1), DT, HullWater::fresh(FlatWater::new(0.0)));
    let cube = app
        .world_mut()
        .spawn(seed_cube_at(800.0, Vec3::new(0.0, 0.5, 0.0), Floating::from_mesh(&render).unwrap()))
        .id();
    run(&mut app, 60 * 20);
    let y = position(&mut app, cube).y;
    assert!((y + 0.3).abs() < 1e-3, "centre at {y} m");
    // A line list is no hull, and says so.
    let lines = Mesh::new(bevy::mesh::PrimitiveTopology::LineList, Default::default());
    assert!(matches!(hull_bevy::hull_from_mesh(&lines), Err(hull_bevy::MeshHullError::NotTriangles(_))));
}

#[test]
fn a_changed_collider_rebuilds_the_hull() {
    let mut app = app(fixed(1), DT, HullWater::fresh(FlatWater::new(0.0)));
    let cube = app.world_mut().spawn(seed_cube(800.0)).id();
    run(&mut app, 10);
    assert!((state(&app, cube).hull_area - 6.0).abs() < 1e-4);
    // Twice as long and wide, the same mass: a quarter of the draft, a larger hull. (The
    // collider's mass is set, so rapier keeps it.)
    *app.world_mut().get_mut::<Collider>(cube).unwrap() = Collider::cuboid(1.0, 0.5, 1.0);
    run(&mut app, 60 * 20);
    let s = state(&app, cube);
    assert!((s.hull_area - 16.0).abs() < 1e-4, "hull area {}", s.hull_area);
    assert!((s.draft.unwrap() - 0.2).abs() < 2e-3, "draft {:?}", s.draft);
}

/// Switching a floating body's [`Radiation`] takes effect at the next update, both ways:
/// `Auto` gives the coefficients a body registered with `Auto` gets, from `Off` and from
/// `Given` alike; `Given` gives its own; `Off` none.
#[test]
fn a_changed_radiation_setting_takes_effect() {
    let mut app = app(fixed(1), DT, HullWater::fresh(FlatWater::new(0.0)));
    let at = |x: f32| Vec3::new(x, 0.5, 0.0);
    let off = Floating::from_colliders().radiation(Radiation::Off);
    let cube = app.world_mut().spawn(seed_cube_at(800.0, at(0.0), off)).id();
    let reference = app.world_mut().spawn(seed_cube_at(800.0, at(5.0), Floating::from_colliders())).id();
    run(&mut app, 2);
    let radiation = |app: &App, entity| app.world().resource::<FloatingBodies>().get(entity).unwrap().radiation;
    let auto = radiation(&app, reference).expect("the default solves the cube's coefficients");
    assert_eq!(radiation(&app, cube), None);
    let given =
        hull_bevy::hull_core::radiation::RadiationCoefficients::new(auto.added_mass() * 2.0, auto.damping() * 3.0)
            .unwrap();
    let settings = [
        (Radiation::Auto, Some(auto)),
        (Radiation::Given(Box::new(given)), Some(given)),
        (Radiation::Auto, Some(auto)),
        (Radiation::Off, None),
        (Radiation::Auto, Some(auto)),
    ];
    for (setting, expected) in settings {
        let name = format!("{setting:?}");
        app.world_mut().get_mut::<Floating>(cube).unwrap().radiation = setting;
        run(&mut app, 1);
        assert_eq!(radiation(&app, cube), expected, "after the change to {name}");
        let status = state(&app, cube).status;
        assert!(matches!(status, FloatingStatus::Active { radiation_error: None }), "{name}: {status:?}");
    }
}

#[test]
fn a_body_that_cannot_float_says_why() {
    let mut app = app(fixed(1), DT, HullWater::default());
    let plane = app
        .world_mut()
        .spawn((
            Transform::default(),
            RigidBody::Dynamic,
            Collider::halfspace(Vec3::Y).unwrap(),
            Floating::from_colliders(),
        ))
        .id();
    run(&mut app, 2);
    let status = state(&app, plane).status;
    assert!(
        matches!(status, FloatingStatus::Failed(HullRapierError::UnsupportedShape { .. })),
        "a half-space has no hull: {status:?}"
    );
    assert_eq!(app.world().resource::<FloatingBodies>().len(), 0);
}

/// Twenty boats in a sea with every force on, after `frames`: their transforms.
fn fleet(parallel: bool, frames: usize) -> Vec<Transform> {
    let sea = SeaState::jonswap(1.5, 6.0, 3.3).airy::<f32>(16).unwrap();
    let mut app = app(fixed(2), DT, HullWater::new(sea));
    #[cfg(feature = "parallel")]
    {
        app.world_mut().resource_mut::<FloatingBodies>().parallel = parallel;
    }
    let _ = parallel;
    let hull = Arc::new(shapes::wigley(6.0f32, 1.2, 0.5, 0.5, 16, 6).unwrap());
    let boats: Vec<Entity> = (0..20)
        .map(|i| {
            let at = Vec3::new((i % 5) as f32 * 12.0, 0.0, (i / 5) as f32 * 8.0);
            app.world_mut()
                .spawn((
                    Transform::from_translation(at),
                    RigidBody::Dynamic,
                    Collider::cuboid(3.0, 0.25, 0.6),
                    ColliderMassProperties::Mass(1000.0 * 6.0 * 1.2 * 0.5 * 4.0 / 9.0 * 0.6),
                    Floating::shared(hull.clone()),
                ))
                .id()
        })
        .collect();
    run(&mut app, frames);
    boats.iter().map(|&b| *app.world().get::<Transform>(b).unwrap()).collect()
}

#[test]
fn many_boats_serial_and_parallel_give_the_same_bits() {
    let (serial, parallel) = (fleet(false, 120), fleet(true, 120));
    for (s, p) in serial.iter().zip(&parallel) {
        assert_eq!(s.translation.to_array().map(f32::to_bits), p.translation.to_array().map(f32::to_bits));
        assert_eq!(s.rotation.to_array().map(f32::to_bits), p.rotation.to_array().map(f32::to_bits));
    }
    // They float and move in the sea.
    assert!(serial.iter().all(|t| t.translation.y.abs() < 1.5 && t.translation.is_finite()));
    assert!(serial.iter().any(|t| t.rotation.to_axis_angle().1 > 0.01));
}

#[cfg(feature = "debug-draw")]
#[test]
fn the_debug_drawing_shows_the_wetted_triangles_the_waterline_and_the_forces() {
    use hull_bevy::debug::{DebugShape, HullDebugDraw, HullDebugPlugin, debug_shapes};
    let mut app = unfinished_app(fixed(1), DT, HullWater::fresh(FlatWater::new(0.0)));
    // Bevy's gizmos, headless: the drawing system runs, with nothing to render to (Bevy's
    // GizmoPlugin wants more of a renderer than this app has; the gizmo assets suffice).
    app.add_plugins(bevy::asset::AssetPlugin::default());
    bevy::asset::AssetApp::init_asset::<bevy::gizmos::GizmoAsset>(&mut app);
    app.add_plugins(HullDebugPlugin);
    app.finish();
    let cube = app
        .world_mut()
        .spawn(seed_cube_at(800.0, Vec3::new(0.0, 0.5, 0.0), Floating::from_colliders().keep_pieces(true)))
        .id();
    run(&mut app, 60 * 10);
    let s = state(&app, cube);
    let registry = app.world().resource::<FloatingBodies>();
    let body = registry.get(cube).unwrap();
    let wetted = body.submerged_triangles_ws().count();
    assert!(wetted >= 10, "{wetted} wetted triangles");
    let mut shapes = Vec::new();
    debug_shapes(Some(body), &s, &HullDebugDraw::default(), |shape| shapes.push(shape));
    let lines: Vec<_> =
        shapes.iter().filter_map(|s| if let DebugShape::Line(a, b, _) = s { Some((*a, *b)) } else { None }).collect();
    assert_eq!(lines.len(), 3 * wetted + s.waterline.len());
    // The wetted edges lie under the surface; the waterline is a square of 4 m around the cube.
    assert!(lines[..3 * wetted].iter().all(|(a, b)| a.y <= 1e-4 && b.y <= 1e-4));
    let length: f32 = s.waterline.iter().map(|[a, b]| a.distance(*b)).sum();
    assert!((length - 4.0).abs() < 0.05, "waterline {length} m");
    // One arrow, the water's force (no propulsion) at 10 kN a metre: about the weight's 7848 N
    // up, as the cube settles.
    let arrows: Vec<_> =
        shapes.iter().filter_map(|s| if let DebugShape::Arrow(a, b, _) = s { Some(*b - *a) } else { None }).collect();
    assert_eq!(arrows.len(), 1);
    assert!((arrows[0] - s.force / 1e4).length() < 1e-6, "arrow {} for a force of {} N", arrows[0], s.force);
    assert!((arrows[0] - Vec3::new(0.0, 0.7848, 0.0)).length() < 0.04, "arrow {}", arrows[0]);
}
