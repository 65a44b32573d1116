//! Many boats in a JONSWAP storm (Hs 4 m, Tp 9 s, 24 components, short-crested), with
//! collisions. Prints the step time per body of the water forces and of the whole rapier
//! step.
//!
//! `cargo run --release -p hull-rapier --example storm [-- BOATS]` (default 20 boats); add
//! `--features mcap` and `--record storm.mcap` to record the run for Foxglove (the timings
//! then include nothing of the recording, which happens outside the timed sections).

mod common;

use std::time::Instant;

use hull_core::water::{SeaState, WaterSurface};
use hull_rapier::FloatingBodySet;
use rapier3d::prelude::*;

fn main() {
    let args = common::Args::parse();
    let count: usize = args.positional.first().and_then(|a| a.parse().ok()).unwrap_or(20);
    let mut recording = args.recording();
    let mut world = PhysicsWorld::default();
    let mut floating = FloatingBodySet::new();
    let side = (count as f32).sqrt().ceil() as usize;
    let mut boats = Vec::new();
    for k in 0..count {
        let at = Vector::new(14.0 * (k % side) as f32, 0.0, 8.0 * (k / side) as f32);
        boats.push(common::boat(&mut world, &mut floating, 8.0, at, 0.3 * k as f32));
    }
    for &(_, h) in &boats {
        floating.get_mut(h).unwrap().thrusters[0].throttle = 0.5;
    }
    let sea = SeaState::jonswap(4.0, 9.0, 3.3).with_spreading(8.0).with_seed(2026).airy::<f32>(24).unwrap();
    let triangles: usize =
        floating.iter().map(|(_, b)| b.parts().iter().map(|p| p.mesh().triangles().len()).sum::<usize>()).sum();
    println!(
        "{count} boats ({} triangles each) in a JONSWAP storm, Hs 4 m, Tp 9 s, 24 components\n",
        triangles / count
    );
    println!("{:>6}  {:>16}  {:>16}  {:>12}  {:>12}", "t s", "water µs/body", "step µs/body", "max speed", "max heel");
    let dt = world.integration_parameters.dt;
    let (mut water_time, mut step_time) = (0.0f64, 0.0f64);
    let report = (10.0 / dt).round() as usize;
    recording.keep_pieces(&mut floating);
    for step in 1..=(60.0 / dt) as usize {
        let start = Instant::now();
        floating.update_world(&mut world, &sea);
        let mid = Instant::now();
        world.step();
        water_time += (mid - start).as_secs_f64();
        step_time += mid.elapsed().as_secs_f64();
        recording.record(step as f32 * dt, &world, &floating, &sea);
        if step % report == 0 {
            let max_speed = boats.iter().map(|(b, _)| world.bodies[*b].linvel().length()).fold(0.0, f32::max);
            let max_heel =
                boats.iter().map(|(b, _)| common::heel_and_pitch(&world.bodies[*b]).0.abs()).fold(0.0, f32::max);
            let per = 1e6 / (report * count) as f64;
            println!(
                "{:>6.1}  {:>16.1}  {:>16.1}  {max_speed:>10.2} m/s  {max_heel:>10.1}°",
                step as f32 * dt,
                water_time * per,
                step_time * per
            );
            (water_time, step_time) = (0.0, 0.0);
        }
    }
    let t = floating.time();
    let highest = boats
        .iter()
        .map(|(b, _)| {
            let p = world.bodies[*b].center_of_mass();
            p.y - sea.elevation(p.x, p.z, t).unwrap()
        })
        .fold(f32::MIN, f32::max);
    println!("\nhighest centre of mass above the local surface at the end: {highest:.2} m");
    recording.finish();
}
