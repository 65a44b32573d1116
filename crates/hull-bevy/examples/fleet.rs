//! Many boats in a sea, headless: the time hull's update takes per frame, serially and on
//! rayon's pool, against hull-rapier's `FloatingBodySet::update` of the same boats in a plain
//! rapier world (what the Bevy glue costs), in the same run.
//!
//! `cargo run --release --example fleet --features parallel -- [boats] [frames]`
//! (100 boats of a 1.5k-triangle Wigley hull in a 32-component JONSWAP sea, 600 frames at
//! 60 Hz, by default).

use std::sync::Arc;
use std::time::{Duration, Instant};

use bevy::app::TaskPoolPlugin;
use bevy::prelude::*;
use bevy::time::{TimePlugin, TimeUpdateStrategy};
use bevy_rapier3d::prelude::*;
use hull_bevy::hull_core::shapes;
use hull_bevy::prelude::*;

/// When hull's update of this frame started, and how long the updates took in all.
#[derive(Resource, Default)]
struct UpdateClock {
    started: Option<Instant>,
    total: Duration,
}

fn main() {
    let mut args = std::env::args().skip(1).map(|a| a.parse::<usize>().expect("boats and frames are counts"));
    let boats = args.next().unwrap_or(100);
    let frames = args.next().unwrap_or(600);
    let hull = Arc::new(shapes::wigley(6.0f32, 1.2, 0.5, 0.5, 32, 8).expect("a valid Wigley hull"));
    println!(
        "{boats} boats of {} triangles, a 32-component JONSWAP sea (Hs 1.5 m, Tp 6 s), {frames} frames at 60 Hz",
        hull.triangles().len()
    );
    let modes: &[bool] = if cfg!(feature = "parallel") { &[false, true] } else { &[false] };
    for &parallel in modes {
        let (update, frame) = run(&hull, boats, frames, parallel);
        let direct = direct(&hull, boats, frames, parallel);
        println!(
            "{}: hull's update {:.3} ms per frame ({:.2} µs per boat; FloatingBodySet::update alone {:.3} ms, {:.2}×), the whole frame {:.3} ms",
            if parallel { "parallel" } else { "serial  " },
            update * 1e3,
            update * 1e6 / boats as f64,
            direct * 1e3,
            update / direct,
            frame * 1e3
        );
    }
}

/// Seconds per frame of `FloatingBodySet::update` for the same boats in a plain rapier world.
fn direct(hull: &Arc<OwnedHull<f32>>, boats: usize, frames: usize, parallel: bool) -> f64 {
    use hull_bevy::hull_rapier::rapier3d::prelude as rapier;
    use hull_bevy::hull_rapier::{FloatingBodySet, HullSource};
    let mut world = rapier::PhysicsWorld::default();
    world.integration_parameters.dt = 1.0 / 60.0;
    let mut floating = FloatingBodySet::new();
    #[cfg(feature = "parallel")]
    {
        floating.parallel = parallel;
    }
    let _ = parallel;
    let side = (boats as f32).sqrt().ceil() as usize;
    for i in 0..boats {
        let at = rapier::Vector::new((i % side) as f32 * 15.0, 0.0, (i / side) as f32 * 10.0);
        let (body, _) = world.insert(
            rapier::RigidBodyBuilder::dynamic().translation(at),
            rapier::ColliderBuilder::cuboid(3.0, 0.5, 0.6).mass(MASS),
        );
        floating
            .insert(&world.bodies, &world.colliders, body, HullSource::Shared(hull.clone()))
            .expect("a floating boat");
    }
    let sea = sea();
    let mut total = Duration::ZERO;
    for _ in 0..frames {
        let start = Instant::now();
        floating.update_world(&mut world, &sea);
        total += start.elapsed();
        world.step();
    }
    total.as_secs_f64() / frames as f64
}

/// Displacement at the design draft in sea water, the centre of mass on the waterline, kg.
const MASS: f32 = 1025.0 * 4.0 / 9.0 * 6.0 * 1.2 * 0.5;

fn sea() -> AiryWaves<f32, Vec<WaveComponent<f32>>> {
    SeaState::jonswap(1.5, 6.0, 3.3).airy::<f32>(32).expect("a valid sea")
}

/// Seconds per frame: hull's update, the whole frame.
fn run(hull: &Arc<OwnedHull<f32>>, boats: usize, frames: usize, parallel: bool) -> (f64, f64) {
    let mut app = App::new();
    app.add_plugins((TaskPoolPlugin::default(), TimePlugin, TransformPlugin))
        .add_plugins((RapierPhysicsPlugin::<NoUserData>::default(), HullPlugin::default()))
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f32(1.0 / 60.0)))
        .insert_resource(TimestepMode::Fixed { dt: 1.0 / 60.0, substeps: 1 })
        .insert_resource(HullWater::new(sea()))
        .init_resource::<UpdateClock>()
        .add_systems(
            PostUpdate,
            (
                (|mut c: ResMut<UpdateClock>| c.started = Some(Instant::now())).before(HullSystems::Apply),
                (|mut c: ResMut<UpdateClock>| {
                    if let Some(t) = c.started.take() {
                        c.total += t.elapsed();
                    }
                })
                .after(HullSystems::Apply)
                .before(PhysicsSet::StepSimulation),
            ),
        );
    #[cfg(feature = "parallel")]
    {
        app.world_mut().resource_mut::<FloatingBodies>().parallel = parallel;
    }
    let _ = parallel;
    let side = (boats as f32).sqrt().ceil() as usize;
    for i in 0..boats {
        let at = Vec3::new((i % side) as f32 * 15.0, 0.0, (i / side) as f32 * 10.0);
        app.world_mut().spawn((
            Transform::from_translation(at),
            RigidBody::Dynamic,
            Collider::cuboid(3.0, 0.5, 0.6),
            ColliderMassProperties::Mass(MASS),
            Floating::shared(hull.clone()),
        ));
    }
    // The first frame registers the boats (and solves their radiation once, for all).
    app.update();
    app.world_mut().resource_mut::<UpdateClock>().total = Duration::ZERO;
    let start = Instant::now();
    for _ in 0..frames {
        app.update();
    }
    let frame = start.elapsed().as_secs_f64() / frames as f64;
    let update = app.world().resource::<UpdateClock>().total.as_secs_f64() / frames as f64;
    (update, frame)
}
