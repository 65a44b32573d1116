//! hull-rapier in rapier3d scenes: drafts, heave period and decay, Kerner's drop-and-teleport
//! scenario, the tilted cube, driving, forces coexisting with the user's, bad input, and
//! determinism.

use hull_core::hydrodynamics::Damping;
use hull_core::nalgebra::{Point3, Vector3};
use hull_core::water::{FlatWater, WaterSurface};
use hull_core::{Fluid, ForceKind, HydrodynamicParams, OwnedHull, shapes};
use hull_rapier::{FloatingBodyHandle, FloatingBodySet, HullRapierError, HullSource, Rudder, SkipReason, Thruster};
use hull_validation::reference_submerged;
use rapier3d::prelude::*;

fn world_at(hz: f32) -> PhysicsWorld {
    let mut world = PhysicsWorld::default();
    world.integration_parameters.dt = 1.0 / hz;
    world
}

fn run(
    world: &mut PhysicsWorld,
    floating: &mut FloatingBodySet,
    water: &(impl WaterSurface<f32> + Sync),
    seconds: f32,
) {
    let steps = (seconds / world.integration_parameters.dt).round() as usize;
    for _ in 0..steps {
        floating.update_world(world, water);
        world.step();
    }
}

fn damped(mass: f32, inertia: f32) -> HydrodynamicParams<f32> {
    HydrodynamicParams { damping: Some(Damping::from_decay_time(mass, inertia, 1.0)), ..HydrodynamicParams::default() }
}

#[test]
fn box_drafts_match_archimedes() {
    // A flat 2 × 0.5 × 2 box is stable face-up at every density: draft = s · 0.5 m.
    let fluid = Fluid::<f32>::sea_water();
    for s in [0.2f32, 0.4, 0.6, 0.8] {
        let mut world = world_at(60.0);
        let (body, _) = world.insert(
            RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.3, 0.0)),
            ColliderBuilder::cuboid(1.0, 0.25, 1.0).density(s * fluid.density),
        );
        let mut floating = FloatingBodySet::new();
        let h = floating.insert(&world.bodies, &world.colliders, body, HullSource::Colliders).unwrap();
        let mass = world.bodies[body].mass();
        floating.get_mut(h).unwrap().params = Some(damped(mass, mass * 0.4));
        run(&mut world, &mut floating, &FlatWater::new(0.0), 30.0);
        let draft = 0.25 - world.bodies[body].translation().y;
        let expected = s * 0.5;
        assert!((draft - expected).abs() < 0.01 * expected, "s = {s}: draft {draft} vs {expected}");
    }
}

#[test]
fn sphere_submerged_volume_matches_its_mass() {
    let fluid = Fluid::<f32>::sea_water();
    let mut world = world_at(60.0);
    let mass = 1500.0f32;
    let (body, _) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 1.0, 0.0)),
        ColliderBuilder::ball(1.0).mass(mass),
    );
    let mut floating = FloatingBodySet::new();
    let h = floating.insert(&world.bodies, &world.colliders, body, HullSource::Colliders).unwrap();
    floating.get_mut(h).unwrap().params = Some(damped(mass, 0.4 * mass));
    run(&mut world, &mut floating, &FlatWater::new(0.0), 30.0);
    // The submerged volume of the settled mesh, by the independent clipping oracle.
    let fb = floating.get(h).unwrap();
    let pose = world.bodies[body].position();
    let mesh = fb.parts()[0].mesh();
    let world_vertices: Vec<Point3<f64>> = mesh
        .vertices()
        .iter()
        .map(|v| pose.transform_point(Vector::new(v.x, v.y, v.z)))
        .map(|p| Point3::new(p.x as f64, p.y as f64, p.z as f64))
        .collect();
    let (volume, _) = reference_submerged(&world_vertices, mesh.triangles(), 0.0);
    let expected = (mass / fluid.density) as f64;
    assert!((volume - expected).abs() < 0.01 * expected, "{volume} vs {expected}");
}

/// Heave of a flat box released 2 cm below its equilibrium; returns (period, peaks).
fn heave(params: HydrodynamicParams<f32>) -> (f32, Vec<f32>) {
    let fluid = Fluid::<f32>::sea_water();
    let mut world = world_at(480.0);
    let mass = 0.5 * fluid.density * 2.0 * 2.0 * 0.5; // s = 0.5: draft 0.25 m
    let equilibrium = 0.0f32; // centre at the surface
    let (body, _) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(0.0, equilibrium - 0.02, 0.0)),
        ColliderBuilder::cuboid(1.0, 0.25, 1.0).mass(mass),
    );
    let mut floating = FloatingBodySet::new();
    floating.params = params;
    floating.insert(&world.bodies, &world.colliders, body, HullSource::Colliders).unwrap();
    let water = FlatWater::new(0.0);
    let dt = world.integration_parameters.dt;
    let (mut crossings, mut peaks) = (Vec::new(), Vec::new());
    let (mut prev, mut prev_v) = (-0.02f32, 0.0f32);
    for k in 0..(8.0 / dt) as usize {
        floating.update_world(&mut world, &water);
        world.step();
        let y = world.bodies[body].translation().y - equilibrium;
        let v = world.bodies[body].linvel().y;
        if prev < 0.0 && y >= 0.0 {
            crossings.push(k as f32 * dt + dt * (-prev / (y - prev)));
        }
        if prev_v > 0.0 && v <= 0.0 {
            peaks.push(y);
        }
        (prev, prev_v) = (y, v);
    }
    let periods: Vec<f32> = crossings.windows(2).map(|w| w[1] - w[0]).collect();
    (periods.iter().sum::<f32>() / periods.len() as f32, peaks)
}

#[test]
fn free_heave_period_matches_the_spring_of_the_waterplane() {
    // T = 2π √(m / (ρ g A_wp)) without added mass: A_wp = 4 m², m = ρ · 1 m³ ⇒ T = 2π √(0.25/g).
    let expected = std::f32::consts::TAU * (0.25f32 / 9.81).sqrt();
    let (period, peaks) = heave(HydrodynamicParams::none());
    assert!((period - expected).abs() < 0.03 * expected, "period {period} vs {expected}");
    // Undamped: the amplitude holds.
    assert!(peaks.last().unwrap() > &(0.9 * peaks[0]), "{peaks:?}");
    // With the damping on, it decays.
    // With the damping on, it decays as a damped oscillator: per period by exp(−c T / 2m),
    // with c = r C_L1 and r = wetted / hull area = (4 + 8 · 0.25) / 12 = 1/2 at rest.
    let mass = 1025.0;
    let (_, damped_peaks) = heave(HydrodynamicParams {
        damping: Some(Damping::from_decay_time(mass, mass, 1.0)),
        ..HydrodynamicParams::none()
    });
    let ratios: Vec<f32> = damped_peaks.windows(2).map(|w| w[1] / w[0]).collect();
    let expected_ratio = (-(0.5 * mass / 1.0) * expected / (2.0 * mass)).exp();
    for r in &ratios {
        assert!((r - expected_ratio).abs() < 0.03, "decay per period {r} vs {expected_ratio}: {damped_peaks:?}");
    }
    let (_, full) = heave(HydrodynamicParams::default());
    assert!(full.last().unwrap() < &(0.5 * full[0]), "the defaults (radiation, drag) damp heave too: {full:?}");
}

fn wigley_boat(
    world: &mut PhysicsWorld,
    floating: &mut FloatingBodySet,
    at: Vector,
) -> (RigidBodyHandle, FloatingBodyHandle, f32) {
    let hull = shapes::wigley(10.0f32, 1.6, 0.6, 0.6, 30, 8).unwrap();
    let mass = 1025.0 * 4.0 / 9.0 * 10.0 * 1.6 * 0.6;
    let points: Vec<Vector> = hull.vertices().iter().map(|p| Vector::new(p.x, p.y, p.z)).collect();
    // Mass properties given, symmetric about the centre plane (the convex hull's, computed in
    // f32, put the centre of mass 3 mm to one side: enough for the thrust to yaw the boat).
    let inertia = Vector::new(1.6 * 1.6 + 1.2 * 1.2, 10.0 * 10.0 + 1.6 * 1.6, 10.0 * 10.0 + 1.2 * 1.2) * (mass / 12.0);
    let collider = ColliderBuilder::convex_hull(&points).unwrap().mass_properties(MassProperties::new(
        Vector::ZERO,
        mass,
        inertia,
    ));
    let (body, _) = world.insert(RigidBodyBuilder::dynamic().translation(at), collider);
    // A keel weight lowers the centre of mass for stability, as ballast does.
    world.bodies[body].set_additional_mass_properties(
        MassProperties::new(Vector::new(0.0, -0.5, 0.0), mass * 0.3, Vector::splat(mass * 0.3 * 0.1)),
        true,
    );
    let total = world.bodies[body].mass();
    let h = floating.insert(&world.bodies, &world.colliders, body, HullSource::Mesh(hull)).unwrap();
    floating.get_mut(h).unwrap().params = Some(damped(total, total * 4.0));
    (body, h, total)
}

#[test]
fn kerner_drop_and_teleport() {
    // Drop from 2 m, settle; teleport 2 m under water, rise and settle again, without flying
    // out of the water: the keel never rises above the surface by more than 0.5 m.
    let mut world = world_at(60.0);
    let mut floating = FloatingBodySet::new();
    let (body, handle, _) = wigley_boat(&mut world, &mut floating, Vector::new(0.0, 2.6, 0.0));
    let water = FlatWater::new(0.0);
    run(&mut world, &mut floating, &water, 20.0);
    let settled = world.bodies[body].translation().y;
    assert!(world.bodies[body].linvel().length() < 0.05, "not settled after the drop");
    world.bodies[body].set_translation(Vector::new(0.0, settled - 2.0, 0.0), true);
    floating.reset_history(handle);
    let mut highest_keel = f32::MIN;
    for _ in 0..(20.0 * 60.0) as usize {
        floating.update_world(&mut world, &water);
        world.step();
        let keel = world.bodies[body].position().transform_point(Vector::new(0.0, -0.6, 0.0)).y;
        highest_keel = highest_keel.max(keel);
    }
    assert!(highest_keel < 0.5, "the boat jumped out of the water: keel reached {highest_keel} m");
    let y = world.bodies[body].translation().y;
    assert!((y - settled).abs() < 0.01, "settled at {y}, before {settled}");
}

#[test]
fn half_density_cube_settles_tilted() {
    // Face-up is unstable for 0.2113 < s < 0.7887 (GM < 0): a nudge tips it over.
    let fluid = Fluid::<f32>::sea_water();
    let mut world = world_at(60.0);
    let mass = 0.5 * fluid.density;
    let (body, _) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, 0.0)).rotation(Vector::new(0.02, 0.0, 0.01)),
        ColliderBuilder::cuboid(0.5, 0.5, 0.5).mass(mass),
    );
    let mut floating = FloatingBodySet::new();
    let h = floating.insert(&world.bodies, &world.colliders, body, HullSource::Colliders).unwrap();
    floating.get_mut(h).unwrap().params = Some(damped(mass, mass / 6.0));
    run(&mut world, &mut floating, &FlatWater::new(0.0), 60.0);
    let up = world.bodies[body].rotation() * Vector::Y;
    // The nearest face normal to the vertical: its angle from vertical.
    let axes = [Vector::X, Vector::Y, Vector::Z].map(|a| (world.bodies[body].rotation() * a).y.abs());
    let tilt = axes.iter().cloned().fold(0.0f32, f32::max).min(1.0).acos().to_degrees();
    assert!(tilt > 15.0, "the cube stayed face-up: tilt {tilt}° (up = {up:?})");
    assert!(world.bodies[body].angvel().length() < 0.05, "still rocking");
}

#[test]
fn thrust_gives_a_terminal_speed_and_the_rudder_turns() {
    let water = FlatWater::new(0.0);
    let drive = |rudder_angle: f32| {
        let mut world = world_at(60.0);
        let mut floating = FloatingBodySet::new();
        let (body, h, _) = wigley_boat(&mut world, &mut floating, Vector::new(0.0, 0.0, 0.0));
        let fb = floating.get_mut(h).unwrap();
        let mut engine = Thruster::new(Point3::new(-4.5, -0.4, 0.0), Vector3::x(), 3000.0);
        engine.throttle = 1.0;
        fb.thrusters.push(engine);
        let mut rudder = Rudder::new(Point3::new(-4.8, -0.4, 0.0), 0.3);
        rudder.angle = rudder_angle;
        fb.rudders.push(rudder);
        run(&mut world, &mut floating, &water, 60.0);
        let v60 = world.bodies[body].linvel().length();
        let forward = world.bodies[body].rotation() * Vector::X;
        let heading60 = (forward.x, forward.z);
        run(&mut world, &mut floating, &water, 30.0);
        let v90 = world.bodies[body].linvel().length();
        let forward = world.bodies[body].rotation() * Vector::X;
        (v60, v90, heading60, forward.z.atan2(forward.x).to_degrees())
    };
    let (v60, v90, heading, _) = drive(0.0);
    assert!(v90 > 1.0, "the boat hardly moves: {v90} m/s");
    assert!((v90 - v60).abs() < 0.01 * v90, "no terminal speed: {v60} then {v90}");
    assert!(heading.1.abs() < 0.01, "goes straight without rudder: {heading:?}");
    // With the rudder over, the heading turns through tens of degrees in 90 s, the other way
    // for the opposite angle.
    let (_, _, _, port) = drive(0.3);
    let (_, _, _, starboard) = drive(-0.3);
    assert!(port.abs() > 30.0, "the rudder does not turn the boat: heading {port}°");
    assert!(
        port * starboard < 0.0 && (port + starboard).abs() < 1.0,
        "opposite rudder, opposite turn: {port}° vs {starboard}°"
    );
}

#[test]
fn user_forces_survive_the_updates() {
    let mut world = world_at(60.0);
    let mut floating = FloatingBodySet::new();
    let (body, h, _) = wigley_boat(&mut world, &mut floating, Vector::new(0.0, 0.0, 0.0));
    let wind = Vector::new(300.0, 0.0, -120.0);
    world.bodies[body].add_force(wind, true);
    for _ in 0..100 {
        floating.update_world(&mut world, &FlatWater::new(0.0));
        world.step();
        let ours = floating.get(h).unwrap().forces().force;
        let user = world.bodies[body].user_force() - Vector::new(ours.x, ours.y, ours.z);
        assert!((user - wind).length() < 1e-3 * (ours.norm() + wind.length()), "user force lost: {user:?}");
    }
    // Removing the body from the controller leaves only the user's force.
    floating.remove(h, &mut world.bodies).unwrap();
    assert!((world.bodies[body].user_force() - wind).length() < 1e-3 * wind.length());
}

#[test]
fn bad_input_is_a_typed_error_or_a_documented_skip() {
    let mut world = world_at(60.0);
    let mut floating = FloatingBodySet::new();
    let (fixed, _) = world.insert(RigidBodyBuilder::fixed(), ColliderBuilder::cuboid(1.0, 1.0, 1.0));
    assert_eq!(
        floating.insert(&world.bodies, &world.colliders, fixed, HullSource::Colliders),
        Err(HullRapierError::NotDynamic)
    );
    let (plane, plane_collider) = world
        .insert(RigidBodyBuilder::dynamic(), ColliderBuilder::halfspace(rapier3d::na::Unit::new_unchecked(Vector::Y)));
    let err = floating.insert(&world.bodies, &world.colliders, plane, HullSource::Colliders).unwrap_err();
    assert!(matches!(err, HullRapierError::UnsupportedShape { collider, .. } if collider == plane_collider), "{err}");
    let bare = world.bodies.insert(RigidBodyBuilder::dynamic());
    assert_eq!(
        floating.insert(&world.bodies, &world.colliders, bare, HullSource::Colliders),
        Err(HullRapierError::NoColliders)
    );
    let inward = shapes::cuboid(Vector3::new(0.5f32, 0.5, 0.5), 1).unwrap();
    let flipped =
        OwnedHull::new(inward.vertices().to_vec(), inward.triangles().iter().map(|t| [t[0], t[2], t[1]]).collect())
            .unwrap();
    let (tm, _) = world.insert(
        RigidBodyBuilder::dynamic(),
        ColliderBuilder::trimesh(
            flipped.vertices().iter().map(|p| Vector::new(p.x, p.y, p.z)).collect(),
            flipped.triangles().to_vec(),
        )
        .unwrap(),
    );
    assert!(matches!(
        floating.insert(&world.bodies, &world.colliders, tm, HullSource::Colliders),
        Err(HullRapierError::Mesh(_))
    ));

    // At run time: a removed body, a body made kinematic, a NaN velocity.
    let (a, _) = world.insert(RigidBodyBuilder::dynamic(), ColliderBuilder::cuboid(0.5, 0.5, 0.5));
    let (b, _) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(3.0, 0.0, 0.0)),
        ColliderBuilder::cuboid(0.5, 0.5, 0.5),
    );
    let (c, _) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(6.0, 0.0, 0.0)),
        ColliderBuilder::cuboid(0.5, 0.5, 0.5),
    );
    let ha = floating.insert(&world.bodies, &world.colliders, a, HullSource::Colliders).unwrap();
    let hb = floating.insert(&world.bodies, &world.colliders, b, HullSource::Colliders).unwrap();
    let hc = floating.insert(&world.bodies, &world.colliders, c, HullSource::Colliders).unwrap();
    floating.update_world(&mut world, &FlatWater::new(0.0));
    world.remove_body(a);
    world.bodies[b].set_body_type(RigidBodyType::KinematicPositionBased, true);
    world.bodies[c].set_linvel(Vector::new(f32::NAN, 0.0, 0.0), true);
    floating.update_world(&mut world, &FlatWater::new(0.0));
    assert_eq!(floating.get(ha).unwrap().status(), Err(SkipReason::BodyRemoved));
    assert_eq!(floating.get(hb).unwrap().status(), Err(SkipReason::NotDynamic));
    assert!(matches!(floating.get(hc).unwrap().status(), Err(SkipReason::Solver(_))));
    // Nothing non-finite reached rapier: the NaN body carries no water force.
    assert_eq!(world.bodies[c].user_force(), Vector::ZERO);
}

/// A hash of the final poses of a small scene with collisions and a seabed.
fn scene_hash(parallel: bool) -> u64 {
    let mut world = world_at(60.0);
    world.insert(
        RigidBodyBuilder::fixed().translation(Vector::new(0.0, -3.5, 0.0)),
        ColliderBuilder::cuboid(30.0, 0.5, 30.0),
    );
    let mut floating = FloatingBodySet::new();
    #[cfg(feature = "parallel")]
    {
        floating.parallel = parallel;
    }
    let _ = parallel;
    let mut bodies = Vec::new();
    for k in 0..4 {
        let (body, _, _) = wigley_boat(&mut world, &mut floating, Vector::new(0.0, 1.0 + k as f32, 1.2 * k as f32));
        bodies.push(body);
    }
    let sea = hull_core::water::SeaState::jonswap(1.5, 6.0, 3.3).with_seed(4).airy::<f32>(16).unwrap();
    run(&mut world, &mut floating, &sea, 10.0);
    let mut hash = 0xcbf2_9ce4_8422_2325u64;
    for body in bodies {
        let p = world.bodies[body].position();
        for x in
            [p.translation.x, p.translation.y, p.translation.z, p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w]
        {
            for byte in x.to_bits().to_le_bytes() {
                hash = (hash ^ byte as u64).wrapping_mul(0x100_0000_01b3);
            }
        }
    }
    hash
}

#[test]
fn rapier_scene_is_deterministic() {
    let serial = scene_hash(false);
    assert_eq!(serial, scene_hash(false));
    // With the `parallel` feature the rayon path must give the same bits.
    #[cfg(feature = "parallel")]
    assert_eq!(serial, scene_hash(true));
}

#[test]
fn hulls_from_every_collider_shape_are_closed_outward_and_of_the_right_volume() {
    use hull_rapier::{ShapeResolution, hull_from_collider};
    let fine = ShapeResolution { sphere_longitude: 64, sphere_latitude: 32, cylinder_segments: 64 };
    let pi = std::f32::consts::PI;
    let cube_points: Vec<Vector> = [-1.0f32, 1.0]
        .iter()
        .flat_map(|&x| {
            [-1.0f32, 1.0].iter().flat_map(move |&y| [-1.0f32, 1.0].map(move |z| Vector::new(x, y, z) * 0.5))
        })
        .collect();
    let cube = shapes::cuboid(Vector3::new(0.5f32, 0.5, 0.5), 1).unwrap();
    let shapes_and_volumes: Vec<(&str, ColliderBuilder, f32, f32)> = vec![
        ("cuboid", ColliderBuilder::cuboid(1.0, 0.5, 2.0), 8.0, 1e-5),
        ("ball", ColliderBuilder::ball(1.0), 4.0 / 3.0 * pi, 0.01),
        ("cylinder", ColliderBuilder::cylinder(1.0, 0.5), pi * 0.25 * 2.0, 0.01),
        ("capsule", ColliderBuilder::capsule_y(0.5, 0.5), pi * 0.25 * 1.0 + 4.0 / 3.0 * pi * 0.125, 0.01),
        ("cone", ColliderBuilder::cone(0.5, 1.0), pi * 1.0 / 3.0, 0.01),
        ("convex polyhedron", ColliderBuilder::convex_hull(&cube_points).unwrap(), 1.0, 1e-5),
        ("round cuboid (inner shape)", ColliderBuilder::round_cuboid(1.0, 0.5, 2.0, 0.1), 8.0, 1e-5),
        (
            "trimesh",
            ColliderBuilder::trimesh(
                cube.vertices().iter().map(|p| Vector::new(p.x, p.y, p.z)).collect(),
                cube.triangles().to_vec(),
            )
            .unwrap(),
            1.0,
            1e-5,
        ),
        (
            "compound of two boxes",
            ColliderBuilder::compound(vec![
                (Pose::translation(-2.0, 0.0, 0.0), SharedShape::cuboid(0.5, 0.5, 0.5)),
                (Pose::translation(2.0, 0.0, 0.0), SharedShape::cuboid(0.5, 0.5, 0.5)),
            ]),
            2.0,
            1e-5,
        ),
    ];
    let mut world = world_at(60.0);
    for (name, builder, volume, tolerance) in shapes_and_volumes {
        let (_, handle) = world.insert(RigidBodyBuilder::dynamic(), builder.translation(Vector::new(0.3, -0.2, 0.1)));
        let mesh = hull_from_collider(handle, &world.colliders[handle], fine).unwrap();
        mesh.as_hull().check_watertight_outward().unwrap_or_else(|e| panic!("{name}: {e}"));
        let v = mesh.properties().volume;
        assert!((v - volume).abs() <= tolerance * volume, "{name}: volume {v} vs {volume}");
        // The collider's offset from its body is in the hull (body frame); a cone's centroid
        // sits a quarter of its height above its base, 0.25 m below its centre here.
        let local = if name == "cone" { Point3::new(0.0, -0.25, 0.0) } else { Point3::origin() };
        let c = mesh.properties().centroid;
        assert!((c - local - Vector3::new(0.3, -0.2, 0.1)).norm() < 1e-3, "{name}: centroid {c}");
    }
}

#[test]
fn catamaran_floats_at_its_archimedes_draft() {
    // Two 0.4 × 0.4 × 4 m pontoons 3 m apart on one body: draft = m / (ρ · 2 · 0.4 · 4).
    let fluid = Fluid::<f32>::sea_water();
    let pontoon = shapes::cuboid(Vector3::new(2.0f32, 0.2, 0.2), 2).unwrap();
    let hulls = vec![pontoon.translated(Vector3::new(0.0, 0.0, -1.5)), pontoon.translated(Vector3::new(0.0, 0.0, 1.5))];
    let mut world = world_at(60.0);
    let mass = 0.25 * fluid.density * 2.0 * 0.4 * 0.4 * 4.0;
    let body = world.bodies.insert(RigidBodyBuilder::dynamic().additional_mass_properties(MassProperties::new(
        Vector::ZERO,
        mass,
        Vector::new(mass, mass, mass),
    )));
    let mut floating = FloatingBodySet::new();
    let h = floating.insert(&world.bodies, &world.colliders, body, HullSource::Meshes(hulls)).unwrap();
    floating.get_mut(h).unwrap().params = Some(damped(mass, mass));
    run(&mut world, &mut floating, &FlatWater::new(0.0), 30.0);
    let draft = 0.2 - world.bodies[body].translation().y;
    let expected = mass / (fluid.density * 2.0 * 0.4 * 4.0);
    assert!((draft - expected).abs() < 0.01 * expected, "draft {draft} vs {expected}");
    let fb = floating.get(h).unwrap();
    assert_eq!(fb.parts().len(), 2);
    // Both hulls carry half the weight.
    let lifts: Vec<f32> =
        fb.parts().iter().map(|p| p.last_forces().unwrap().breakdown[ForceKind::Hydrostatic].force.y).collect();
    assert!((lifts[0] - lifts[1]).abs() < 1e-3 * lifts[0], "{lifts:?}");
}

#[test]
fn a_body_without_pieces_moves_as_one_with_them() {
    // Two identical boats side by side in waves, one keeping its pieces and one not (the
    // default): the pieces come from the same pass as the forces, so the forces are the same
    // bit for bit, and so is the motion after 10 s; only the first has pieces.
    use hull_core::water::{AiryWaves, WaveComponent};
    let water = AiryWaves::new([WaveComponent::new(0.4, 15.0, 0.3, 0.0, None, 9.81).unwrap()], 0.0, None).unwrap();
    let mut world_a = world_at(60.0);
    let mut world_b = world_at(60.0);
    let (mut floating_a, mut floating_b) = (FloatingBodySet::new(), FloatingBodySet::new());
    let (body_a, handle_a, _) = wigley_boat(&mut world_a, &mut floating_a, Vector::new(0.0, 0.1, 0.0));
    let (body_b, handle_b, _) = wigley_boat(&mut world_b, &mut floating_b, Vector::new(0.0, 0.1, 0.0));
    assert!(!floating_b.get(handle_b).unwrap().keep_pieces, "off by default");
    floating_a.get_mut(handle_a).unwrap().keep_pieces = true;
    floating_a.update_world(&mut world_a, &water);
    floating_b.update_world(&mut world_b, &water);
    let (fa, fb) = (floating_a.get(handle_a).unwrap().forces(), floating_b.get(handle_b).unwrap().forces());
    assert_eq!(fa, fb);
    let boat_b = floating_b.get(handle_b).unwrap();
    assert!(boat_b.parts()[0].submerged().is_empty() && boat_b.submerged_triangles_ws().next().is_none());
    let boat_a = floating_a.get(handle_a).unwrap();
    assert!(boat_a.submerged_triangles_ws().count() > 100);
    world_a.step();
    world_b.step();
    run(&mut world_a, &mut floating_a, &water, 10.0);
    run(&mut world_b, &mut floating_b, &water, 10.0);
    let (pa, pb) = (world_a.bodies[body_a].translation(), world_b.bodies[body_b].translation());
    assert_eq!(pa, pb);
    assert_eq!(world_a.bodies[body_a].rotation(), world_b.bodies[body_b].rotation());
}

#[test]
fn boats_sharing_one_hull_move_as_boats_with_copies() {
    // Two fleets of three Wigley boats, dropped and rolled differently: one holds a copy of
    // the mesh per boat, the other shares one (`HullSource::Shared`). The same motions, bit
    // for bit, with and without the pieces; the shared fleet's parts hold one mesh.
    let hull = shapes::wigley(6.0f32, 1.0, 0.4, 0.4, 16, 6).unwrap();
    let shared = std::sync::Arc::new(hull.clone());
    let fleet = |share: bool| {
        let mut world = world_at(60.0);
        let mut floating = FloatingBodySet::new();
        let mut bodies = Vec::new();
        for k in 0..3 {
            let (body, _) = world.insert(
                RigidBodyBuilder::dynamic()
                    .translation(Vector::new(10.0 * k as f32, 0.3 * k as f32, 0.0))
                    .rotation(Vector::new(0.1 * k as f32, 0.0, 0.05)),
                ColliderBuilder::cuboid(3.0, 0.4, 0.5).mass(800.0),
            );
            let source = if share { HullSource::Shared(shared.clone()) } else { HullSource::Mesh(hull.clone()) };
            let h = floating.insert(&world.bodies, &world.colliders, body, source).unwrap();
            let boat = floating.get_mut(h).unwrap();
            boat.params = Some(HydrodynamicParams::default());
            boat.keep_pieces = k != 1;
            bodies.push((body, h));
        }
        run(&mut world, &mut floating, &FlatWater::new(0.0), 3.0);
        let poses: Vec<_> = bodies
            .iter()
            .map(|&(b, _)| (world.bodies[b].translation().to_array(), world.bodies[b].rotation().to_array()))
            .collect();
        let meshes: Vec<*const OwnedHull<f32>> =
            bodies.iter().map(|&(_, h)| floating.get(h).unwrap().parts()[0].mesh() as *const _).collect();
        (poses, meshes)
    };
    let ((copied, copies), (shared_poses, shared_meshes)) = (fleet(false), fleet(true));
    assert_eq!(copied, shared_poses);
    // The water held them (under gravity alone they would be 44 m down after 3 s).
    assert!(copied.iter().all(|(t, _)| t[1].abs() < 0.4), "the boats float: {copied:?}");
    assert!(shared_meshes.iter().all(|&m| std::ptr::eq(m, shared_meshes[0])));
    assert!(!std::ptr::eq(copies[0], copies[1]));
}
