//! The plugin's per-frame systems allocate nothing once the bodies are registered: a counting
//! global allocator sees zero allocations between marker systems around `HullSystems::Apply`
//! and `HullSystems::Withdraw`, with waves, thrusters, rudders, kept pieces and user forces.
//! (Rapier itself allocates its list of modified bodies at the first `RigidBodySet::get_mut`
//! after each step, one allocation per step and world, for any caller: the test lets a marker
//! make that call before it counts.)

use std::sync::Arc;
use std::time::Duration;

use bevy::ecs::schedule::SingleThreadedExecutor;
use bevy::prelude::*;
use bevy::time::{TimePlugin, TimeUpdateStrategy};
use bevy_rapier3d::plugin::context::RapierRigidBodySet;
use bevy_rapier3d::prelude::*;
use hull_bevy::hull_core::shapes;
use hull_bevy::prelude::*;

// The root crate's counting allocator (per thread, as the schedule runs on the test thread
// here: single-threaded executor, the bodies computed serially).
#[path = "../../../tests/support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::allocations as count;

/// The allocation count when the measured system began, and what each measured run allocated.
#[derive(Resource)]
struct Counts {
    start: usize,
    apply: Vec<usize>,
    withdraw: Vec<usize>,
}

#[test]
fn apply_and_withdraw_allocate_nothing_per_frame() {
    let mut app = App::new();
    app.add_plugins((TransformPlugin, TimePlugin, RapierPhysicsPlugin::<NoUserData>::default(), HullPlugin::default()))
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f32(1.0 / 60.0)))
        .insert_resource(TimestepMode::Fixed { dt: 1.0 / 60.0, substeps: 2 })
        .insert_resource(HullWater::new(SeaState::jonswap(1.0, 5.0, 3.3).airy::<f32>(16).unwrap()))
        .insert_resource(Counts { start: 0, apply: Vec::with_capacity(256), withdraw: Vec::with_capacity(256) })
        .add_systems(
            PostUpdate,
            (
                (|mut c: ResMut<Counts>| c.start = count()).after(PhysicsSet::SyncBackend).before(HullSystems::Apply),
                (|mut c: ResMut<Counts>| {
                    let n = count() - c.start;
                    c.apply.push(n);
                })
                .after(HullSystems::Apply)
                .before(PhysicsSet::StepSimulation),
                (|mut c: ResMut<Counts>, mut sets: Query<&mut RapierRigidBodySet>| {
                    // Rapier's own change tracking: the step hands its list of modified bodies
                    // to the pipeline, and the first `RigidBodySet::get_mut` after it allocates
                    // a new one, whoever calls it. Let that happen here, outside the count.
                    for mut set in &mut sets {
                        let any = set.bodies.iter().next().map(|(h, _)| h);
                        if let Some(h) = any {
                            let _ = set.bodies.get_mut(h);
                        }
                    }
                    c.start = count();
                })
                .after(PhysicsSet::StepSimulation)
                .before(HullSystems::Withdraw),
                (|mut c: ResMut<Counts>| {
                    let n = count() - c.start;
                    c.withdraw.push(n);
                })
                .after(HullSystems::Withdraw)
                .before(PhysicsSet::Writeback),
            ),
        );
    app.edit_schedule(PostUpdate, |s| {
        s.set_executor(SingleThreadedExecutor::new());
    });
    #[cfg(feature = "parallel")]
    {
        app.world_mut().resource_mut::<FloatingBodies>().parallel = false;
    }
    app.finish();
    let hull = Arc::new(shapes::wigley(6.0f32, 1.2, 0.5, 0.5, 16, 6).unwrap());
    for i in 0..4 {
        let mut boat = app.world_mut().spawn((
            Transform::from_xyz(i as f32 * 12.0, 0.0, 0.0),
            RigidBody::Dynamic,
            Collider::cuboid(3.0, 0.25, 0.6),
            ColliderMassProperties::Mass(700.0),
            Floating::shared(hull.clone()).keep_pieces(i == 0),
            Thrusters(vec![Thruster::new([-2.9, -0.3, 0.0].into(), [1.0, 0.0, 0.0].into(), 900.0)]),
            Rudders(vec![Rudder::new([-3.0, -0.3, 0.0].into(), 0.1)]),
        ));
        if i == 1 {
            boat.insert(ExternalForce { force: Vec3::new(0.0, 0.0, 50.0), torque: Vec3::ZERO });
        }
    }
    // Registration allocates (the bodies, their buffers), and the waterline read-back grows
    // its buffer to the longest waterline it meets: warm up, then measure.
    for _ in 0..120 {
        app.update();
    }
    let warm = app.world().resource::<Counts>().apply.len();
    for frame in 0..120 {
        // The game drives the boats: throttles and rudders change every frame.
        let mut q = app.world_mut().query::<(&mut Thrusters, &mut Rudders)>();
        for (mut t, mut r) in q.iter_mut(app.world_mut()) {
            t.0[0].throttle = (frame as f32 * 0.05).sin();
            r.0[0].angle = 0.3 * (frame as f32 * 0.03).cos();
        }
        app.update();
    }
    let counts = app.world().resource::<Counts>();
    assert_eq!(counts.apply.len(), warm + 120, "the apply markers ran every frame");
    assert!(counts.apply[warm..].iter().all(|&n| n == 0), "apply allocated: {:?}", &counts.apply[warm..]);
    assert!(counts.withdraw[warm..].iter().all(|&n| n == 0), "withdraw allocated: {:?}", &counts.withdraw[warm..]);
    let registry = app.world().resource::<FloatingBodies>();
    assert_eq!(registry.len(), 4);
    let mut states = app.world_mut().query::<&FloatingState>();
    assert!(states.iter(app.world()).all(|s| matches!(s.status, FloatingStatus::Active { .. }) && s.wetted_area > 1.0));
}
