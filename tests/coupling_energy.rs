//! The rapier coupling keeps a floating body's energy: with hydrostatics only, free heave,
//! roll and pitch keep their amplitude over 50 periods at 60 Hz, |damping ratio| ≤ 0.001,
//! for a cube, a sphere, a box and a Wigley hull, and at rapier's other substep counts.
//!
//! Before the forces were evaluated at the lead pose (`hull_rapier::lead_time`), the cube's
//! heave grew by 7 % per cycle at 60 Hz (ζ = −0.0109, −(N − 1)/(4N) ω dt for N = 4 substeps).

use hull_core::hydrodynamics::Damping;
use hull_core::nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3 as NVector3};
use hull_core::water::FlatWater;
use hull_core::{BodyPose, Displacement, Fluid, HydrodynamicParams, OwnedHull, Scratch, StepInput, shapes};
use hull_rapier::{FloatingBodySet, HullSource, lead_time};
use rapier3d::prelude::*;

#[path = "support/oscillation.rs"]
mod oscillation;
use oscillation::amplitudes;

/// A body to release and the coordinate of its free motion.
struct Case {
    name: &'static str,
    body: RigidBodyBuilder,
    collider: Option<ColliderBuilder>,
    mesh: Option<OwnedHull<f32>>,
    /// The coordinate whose amplitude is measured: heave (y) or an angle.
    coordinate: fn(&RigidBody) -> f32,
    /// The free period, s, roughly: sets the run length to 50 periods.
    period: f32,
}

fn heave(rb: &RigidBody) -> f32 {
    rb.translation().y
}

fn roll(rb: &RigidBody) -> f32 {
    // The angle of the body's y axis from the vertical, signed by its z component.
    let up = rb.rotation() * Vector::Y;
    up.z.atan2(up.y)
}

fn pitch(rb: &RigidBody) -> f32 {
    let up = rb.rotation() * Vector::Y;
    up.x.atan2(up.y)
}

/// Fresh water, hydrostatics only: the forces the coupling must not add energy to.
fn hydrostatics_only() -> FloatingBodySet {
    let mut floating = FloatingBodySet::new();
    floating.fluid = Fluid::fresh_water();
    floating.params = HydrodynamicParams::none();
    floating
}

/// Runs `case` for 50 periods at `hz` with `substeps` solver iterations; returns the damping
/// ratio of its free motion, ζ = ln(a_first / a_last) / (2π n).
fn damping_ratio(case: &Case, hz: f32, substeps: usize) -> f32 {
    damping_ratio_held(case, hz, substeps, 1, true, 50.0)
}

/// [`damping_ratio`] over `periods` periods, with the forces of one update held through `held` rapier steps, as
/// bevy_rapier's substeps hold them: through `update_steps` (`lead`), or by a plain `update`
/// that knows of one step only; the forces are withdrawn after every step, as hull-bevy does.
fn damping_ratio_held(case: &Case, hz: f32, substeps: usize, held: usize, lead: bool, periods: f32) -> f32 {
    let mut world = PhysicsWorld::default();
    world.integration_parameters.dt = 1.0 / hz;
    world.integration_parameters.num_solver_iterations = substeps;
    let body = match &case.collider {
        Some(c) => world.insert(case.body.clone(), c.clone()).0,
        None => world.bodies.insert(case.body.clone()),
    };
    let mut floating = hydrostatics_only();
    let source = match &case.mesh {
        Some(mesh) => HullSource::Mesh(mesh.clone()),
        None => HullSource::Colliders,
    };
    floating.insert(&world.bodies, &world.colliders, body, source).unwrap();
    let steps = (periods * case.period * hz) as usize;
    let mut x = Vec::with_capacity(steps);
    for step in 0..steps {
        if step % held == 0 {
            let water = FlatWater::new(0.0);
            let solver = world.integration_parameters;
            match (held, lead) {
                (1, _) => floating.update(&mut world.bodies, &water, &solver),
                (_, true) => floating.update_steps(&mut world.bodies, &water, &solver, held),
                (_, false) => floating.update(&mut world.bodies, &water, &solver),
            }
        }
        world.step();
        if held > 1 && step % held == held - 1 {
            floating.withdraw(&mut world.bodies);
            assert_eq!(world.bodies[body].user_force(), Vector::ZERO, "withdrawn");
        }
        x.push((case.coordinate)(&world.bodies[body]));
    }
    let (first, last, cycles) = amplitudes(&x);
    (first / last).ln() / (2.0 * std::f32::consts::PI * cycles)
}

fn cube() -> Case {
    // 1 m, 800 kg in fresh water: 0.8 m draft, released 5 cm low (top of the cube at 0.15 m).
    Case {
        name: "cube heave",
        body: RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.5 - 0.85, 0.0)),
        collider: Some(ColliderBuilder::cuboid(0.5, 0.5, 0.5).density(800.0)),
        mesh: None,
        coordinate: heave,
        period: 1.8,
    }
}

fn sphere() -> Case {
    // Radius 0.5 m at half water density: floats with its centre at the surface.
    Case {
        name: "sphere heave",
        body: RigidBodyBuilder::dynamic().translation(Vector::new(0.0, -0.05, 0.0)),
        collider: Some(ColliderBuilder::ball(0.5).density(500.0)),
        mesh: None,
        coordinate: heave,
        period: 1.2,
    }
}

fn box_roll() -> Case {
    // 4 m long, 1 m high, 1.6 m wide at half density: 0.5 m draft, GM ≈ 0.18 m; 5° of heel.
    Case {
        name: "box roll",
        body: RigidBodyBuilder::dynamic().rotation(Vector::new(5f32.to_radians(), 0.0, 0.0)),
        collider: Some(ColliderBuilder::cuboid(2.0, 0.5, 0.8).density(500.0)),
        mesh: None,
        coordinate: roll,
        period: 2.6,
    }
}

/// The Wigley boat (10 × 1.2 m, 0.6 m draft), its mass the displacement at the design draft,
/// centre of mass at the waterline, released `offset` from it.
fn wigley(name: &'static str, offset: Pose, coordinate: fn(&RigidBody) -> f32, period: f32) -> Case {
    let mesh = shapes::wigley(10.0f32, 1.2, 0.6, 0.6, 20, 8).unwrap();
    let mass = 1000.0 * 10.0 * 1.2 * 0.6 * 4.0 / 9.0;
    let inertia = Vector::new(0.2 * mass, 8.0 * mass, 8.0 * mass);
    let properties = MassProperties::new(Vector::ZERO, mass, inertia);
    Case {
        name,
        body: RigidBodyBuilder::dynamic().pose(offset).additional_mass_properties(properties),
        collider: None,
        mesh: Some(mesh),
        coordinate,
        period,
    }
}

fn cases() -> Vec<Case> {
    let low = Pose::from_translation(Vector::new(0.0, -0.05, 0.0));
    let pitched = Pose::from_rotation(Rotation::from_rotation_z(2f32.to_radians()));
    vec![
        cube(),
        sphere(),
        box_roll(),
        wigley("wigley heave", low, heave, 1.6),
        wigley("wigley pitch", pitched, pitch, 1.6),
    ]
}

#[test]
fn free_motion_keeps_its_amplitude_at_60_hz() {
    for case in cases() {
        let zeta = damping_ratio(&case, 60.0, 4);
        assert!(zeta.abs() <= 0.001, "{}: damping ratio {zeta} at 60 Hz", case.name);
    }
}

#[test]
fn free_heave_keeps_its_amplitude_at_every_substep_count_and_rate() {
    for (hz, substeps) in [(30.0, 4), (60.0, 1), (60.0, 2), (60.0, 8), (120.0, 4)] {
        let zeta = damping_ratio(&cube(), hz, substeps);
        assert!(zeta.abs() <= 0.001, "cube: damping ratio {zeta} at {hz} Hz, {substeps} substeps");
    }
}

/// bevy_rapier runs `S` whole pipeline steps per frame under one update's forces;
/// `update_steps` leads by `lead_time(S dt, S N)` and keeps the amplitude, where an update
/// that knows of one step gains energy at about the rate of forces held from the start of an
/// interval `T` of `M` substeps in all: ζ ≈ −(M − 1)/(4M) · ω T (the coupling's derivation in
/// PHYSICS.md, with `T` the whole interval).
#[test]
fn forces_held_through_several_steps_keep_the_amplitude() {
    for (held, substeps) in [(2, 1), (3, 4), (4, 2)] {
        let zeta = damping_ratio_held(&cube(), 120.0, substeps, held, true, 50.0);
        assert!(zeta.abs() <= 0.001, "cube: damping ratio {zeta} held through {held} steps of {substeps} substeps");
    }
    // Twelve periods: the growing motion would leave the water within fifty.
    let (held, substeps, hz, case) = (4, 1, 120.0, cube());
    let zeta = damping_ratio_held(&case, hz, substeps, held, false, 12.0);
    let (m, omega_t) = ((held * substeps) as f32, std::f32::consts::TAU / case.period * held as f32 / hz);
    let predicted = -(m - 1.0) / (4.0 * m) * omega_t;
    assert!(
        (1.5 * predicted..=0.5 * predicted).contains(&zeta),
        "without the lead the motion grows as predicted ({predicted}): damping ratio {zeta}"
    );
}

#[test]
fn the_lead_is_zero_for_one_substep_and_tends_to_half_a_step() {
    assert_eq!(lead_time(1.0 / 60.0, 1), 0.0);
    assert_eq!(lead_time(1.0, 4), 3.0 / 8.0);
    assert!((lead_time(1.0, 1000) - 0.5).abs() < 1e-3);
    // Zero substeps is taken as one, as rapier does not run fewer.
    assert_eq!(lead_time(1.0, 0), 0.0);
}

#[test]
fn the_forces_are_those_of_the_lead_pose() {
    // A body moving and spinning gets the forces of its pose moved by v τ and turned by ω τ
    // about its centre of mass (here off the body origin), as hull-core computes them there.
    let mut world = PhysicsWorld::default();
    let dt = world.integration_parameters.dt;
    let (v, w) = (NVector3::new(1.0f32, 2.0, 3.0), NVector3::new(0.5f32, 5.0, 0.0));
    let (body, _) = world.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.1, 0.0))
            .rotation(Vector::new(0.2, 0.0, 0.1))
            .linvel(Vector::from(v))
            .angvel(Vector::from(w)),
        ColliderBuilder::cuboid(1.0, 0.5, 0.5).translation(Vector::new(1.0, 0.0, 0.0)).density(500.0),
    );
    let mut floating = hydrostatics_only();
    let h = floating.insert(&world.bodies, &world.colliders, body, HullSource::Colliders).unwrap();
    let rb = &world.bodies[body];
    let tau = lead_time(dt, world.integration_parameters.num_solver_iterations);
    assert!(tau > 0.0);
    let local_com = Point3::from(NVector3::from(rb.local_center_of_mass()));
    let start = Isometry3::from_parts(
        Translation3::from(NVector3::from(rb.translation())),
        UnitQuaternion::new_unchecked(Quaternion::from(*rb.rotation())),
    );
    let com = start * local_com + v * tau;
    let rotation = UnitQuaternion::from_scaled_axis(w * tau) * start.rotation;
    let lead = Isometry3::from_parts(Translation3::from(com - rotation * local_com), rotation);
    floating.update_world(&mut world, &FlatWater::new(0.0));
    let got = floating.get(h).unwrap();
    let mesh = got.parts()[0].mesh().as_hull();
    let mut scratch = Scratch::new(&mesh);
    let water = FlatWater::new(0.0f32);
    let input = StepInput::new(BodyPose::new(lead, local_com), &water).fluid(Fluid::fresh_water());
    let expected = scratch.compute(&mesh, &input).unwrap().breakdown.total();
    let forces = got.forces();
    assert!((forces.center_of_mass - com).norm() < 1e-6);
    assert!((forces.force - expected.force).norm() <= 1e-4 * expected.force.norm(), "{forces:?} vs {expected:?}");
    assert!((forces.torque - expected.torque).norm() <= 1e-4 * expected.torque.norm(), "{forces:?} vs {expected:?}");
    // And the lead matters: the start pose's force differs by more than that.
    let input = StepInput::new(BodyPose::new(start, local_com), &water).fluid(Fluid::fresh_water());
    let at_start = scratch.compute(&mesh, &input).unwrap().breakdown.total();
    assert!((forces.torque - at_start.torque).norm() > 1e-2 * expected.torque.norm());
}

/// The body's mechanical energy in still water at `y = 0`, J: kinetic, gravity's
/// `m g y_G` and the buoyancy's `−ρ g V y_B` (the potential whose gradient is the
/// hydrostatic force), the displacement from hull-core's pieces at the body's pose now.
fn mechanical_energy(rb: &RigidBody, mesh: &OwnedHull<f32>, scratch: &mut Scratch<f32>, fluid: &Fluid<f32>) -> f64 {
    let position = Isometry3::from_parts(
        Translation3::from(NVector3::from(rb.translation())),
        UnitQuaternion::new_unchecked(Quaternion::from(*rb.rotation())),
    );
    let pose = BodyPose::new(position, Point3::from(NVector3::from(rb.local_center_of_mass())));
    let water = FlatWater::new(0.0f32);
    scratch.compute_with_pieces(&mesh.as_hull(), &StepInput::new(pose, &water).fluid(*fluid)).unwrap();
    let displacement = Displacement::from_submerged(scratch.submerged(&mesh.as_hull()).unwrap());
    let g = fluid.gravity as f64;
    let com = rb.center_of_mass();
    let y_b = com.y as f64 + displacement.center.y as f64;
    let v = rb.linvel();
    let w = rb.angvel();
    // ½ Σ Iᵢ ωᵢ² in the principal axes.
    let props = &rb.mass_properties().local_mprops;
    let local = (*rb.rotation() * props.principal_inertia_local_frame).inverse() * w;
    let principal = props.principal_inertia();
    let spin: f64 = (0..3).map(|i| principal[i] as f64 * (local[i] as f64).powi(2)).sum();
    let kinetic = 0.5 * rb.mass() as f64 * v.length_squared() as f64 + 0.5 * spin;
    kinetic + rb.mass() as f64 * g * com.y as f64 - fluid.density as f64 * g * displacement.volume as f64 * y_b
}

#[test]
fn with_every_term_on_a_body_left_alone_never_gains_energy() {
    // Fast spins, heels, drops and runs in still water with every hydrodynamic term on
    // (damping with a 5 s decay): the mechanical energy never rises above its start, and
    // never rises from one second to the next by more than the integrator's own wobble.
    let fluid = Fluid::<f32>::fresh_water();
    let cases: Vec<(&str, RigidBodyBuilder, ColliderBuilder)> = vec![
        (
            "cube spinning at 10 rad/s",
            RigidBodyBuilder::dynamic().translation(Vector::new(0.0, -0.3, 0.0)).angvel(Vector::new(10.0, 0.0, 0.0)),
            ColliderBuilder::cuboid(0.5, 0.5, 0.5).density(800.0),
        ),
        (
            "box heeled 40° and yawing at 10 rad/s",
            RigidBodyBuilder::dynamic()
                .rotation(Vector::new(40f32.to_radians(), 0.0, 0.0))
                .angvel(Vector::new(0.0, 10.0, 0.0)),
            ColliderBuilder::cuboid(2.0, 0.5, 0.8).density(500.0),
        ),
        (
            "sphere dropped from 1 m, running at 5 m/s, spinning",
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.0, 1.5, 0.0))
                .linvel(Vector::new(5.0, 0.0, 0.0))
                .angvel(Vector::new(3.0, 2.0, 10.0)),
            ColliderBuilder::ball(0.5).density(300.0),
        ),
        (
            "boat running at 8 m/s and rolling at 3 rad/s",
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.0, -0.1, 0.0))
                .linvel(Vector::new(8.0, 0.0, 0.0))
                .angvel(Vector::new(3.0, 0.0, 0.0)),
            ColliderBuilder::cuboid(3.0, 0.4, 1.0).density(400.0),
        ),
    ];
    for (name, body, collider) in cases {
        let mut world = PhysicsWorld::default();
        let (body, _) = world.insert(body, collider);
        let mut floating = FloatingBodySet::new();
        floating.fluid = fluid;
        let h = floating.insert(&world.bodies, &world.colliders, body, HullSource::Colliders).unwrap();
        let rb = &world.bodies[body];
        let (mass, inertia) = (rb.mass(), rb.mass_properties().local_mprops.principal_inertia().max_element());
        floating.params.damping = Some(Damping::from_decay_time(mass, inertia, 5.0));
        let mesh = floating.get(h).unwrap().parts()[0].mesh().clone();
        let mut scratch = Scratch::new(&mesh.as_hull());
        let start = mechanical_energy(&world.bodies[body], &mesh, &mut scratch, &fluid);
        let mut last_second = start;
        let mut lowest = start;
        for step in 1..=60 * 20 {
            floating.update_world(&mut world, &FlatWater::new(0.0));
            world.step();
            let e = mechanical_energy(&world.bodies[body], &mesh, &mut scratch, &fluid);
            lowest = lowest.min(e);
            assert!(e <= start, "{name}: energy {e} J above its start {start} J at step {step}");
            if step % 60 == 0 {
                let wobble = 1e-3 * (start - lowest);
                assert!(e <= last_second + wobble, "{name}: energy rose from {last_second} J to {e} J at step {step}");
                last_second = e;
            }
        }
        assert!(start - lowest > 0.0, "{name}: the energy never fell ({start} J)");
    }
}
