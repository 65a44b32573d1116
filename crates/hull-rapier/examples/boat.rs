//! A 10 m boat with an engine and a rudder in a JONSWAP sea (Hs 1 m, Tp 5 s), pushed by linear
//! theory's incident-wave pressure (the default, decaying with depth). Full throttle,
//! then the rudder over at 60 s. Prints speed, heel, pitch, heading and the largest
//! slamming force of each 5 s over time.
//!
//! `cargo run --release -p hull-rapier --example boat`; add `--features mcap` and
//! `-- --record boat.mcap` to record the run for Foxglove.

mod common;

use hull_core::ForceKind;
use hull_core::water::SeaState;
use hull_rapier::FloatingBodySet;
use rapier3d::prelude::*;

fn main() {
    let mut recording = common::Args::parse().recording();
    let mut world = PhysicsWorld::default();
    let mut floating = FloatingBodySet::new();
    let (body, handle) = common::boat(&mut world, &mut floating, 10.0, Vector::new(0.0, 0.0, 0.0), 0.0);
    let sea =
        SeaState::jonswap(1.0, 5.0, 3.3).with_spreading(10.0).with_direction(0.6).with_seed(1).airy::<f32>(16).unwrap();
    floating.get_mut(handle).unwrap().thrusters[0].throttle = 1.0;
    println!(
        "A 10 m boat, full throttle in a JONSWAP sea (Hs 1 m, Tp 5 s, {:?} wave pressure); rudder 20° over at 60 s\n",
        sea.pressure()
    );
    println!(
        "{:>6}  {:>9}  {:>9}  {:>9}  {:>10}  {:>10}  {:>11}",
        "t s", "speed m/s", "heel deg", "pitch deg", "heading", "wetted m²", "max slam N"
    );
    recording.keep_pieces(&mut floating);
    let dt = world.integration_parameters.dt;
    let mut max_slam = 0.0f32;
    for step in 0..=(120.0 / dt) as usize {
        let t = step as f32 * dt;
        if (t - 60.0).abs() < dt / 2.0 {
            floating.get_mut(handle).unwrap().rudders[0].angle = 0.35;
        }
        floating.update_world(&mut world, &sea);
        world.step();
        recording.record(t + dt, &world, &floating, &sea);
        max_slam = max_slam.max(floating.get(handle).unwrap().forces().breakdown[ForceKind::Slamming].force.norm());
        if step % (5.0 / dt).round() as usize == 0 {
            let rb = &world.bodies[body];
            let (heel, pitch) = common::heel_and_pitch(rb);
            let forces = floating.get(handle).unwrap().forces();
            println!(
                "{t:>6.1}  {:>9.2}  {heel:>9.2}  {pitch:>9.2}  {:>10.1}  {:>10.2}  {:>11.2}",
                rb.linvel().length(),
                common::heading(rb),
                forces.wetted_area,
                max_slam
            );
            max_slam = 0.0;
        }
    }
    recording.finish();
}
