//! The seed paper's scene in rapier: water at y = 0, a seabed (fixed collider) at y = −5,
//! 1 m cubes with buoyancy, the paper's stabilising damping, its rigid-body drag (linear damping 0.5; Unity's default angular
//! drag 0.05) in fresh water. The
//! 800 kg cube floats 0.8 m deep; the 1100 kg cube sinks and rests on the seabed; a light
//! one rises. Prints the final drafts next to Archimedes' values.
//!
//! `cargo run --release -p hull-rapier --example seed_scene`; add `--features mcap` and
//! `-- --record seed.mcap` to record the run for Foxglove.

mod common;

use hull_core::hydrodynamics::Damping;
use hull_core::water::FlatWater;
use hull_core::{Fluid, HydrodynamicParams};
use hull_rapier::{FloatingBodySet, HullSource};
use rapier3d::prelude::*;

fn main() {
    let mut recording = common::Args::parse().recording();
    let mut world = PhysicsWorld::default();
    // The seabed: a fixed slab whose top is at y = −5.
    world.insert(
        RigidBodyBuilder::fixed().translation(Vector::new(0.0, -5.5, 0.0)),
        ColliderBuilder::cuboid(50.0, 0.5, 50.0),
    );
    let mut floating = FloatingBodySet::new();
    floating.fluid = Fluid::fresh_water();
    // The paper's model: buoyancy, its stabilising damping (proportional to the submerged
    // area ratio), and the body's own drag.
    floating.params = HydrodynamicParams::none();
    // Relative densities 0.15, 0.8, 0.85, 0.95, 1.1: face-up is stable below 0.2113 and above
    // 0.7887, so each cube keeps its orientation.
    let masses = [150.0f32, 800.0, 850.0, 950.0, 1100.0];
    let mut cubes = Vec::new();
    for (k, &mass) in masses.iter().enumerate() {
        // Dropped with its bottom face on the surface; the light one starts 2 m under water.
        let y = if mass < 300.0 { -2.0 } else { 0.5 };
        let (body, _) = world.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(3.0 * k as f32, y, 0.0))
                .linear_damping(0.5)
                .angular_damping(0.05),
            ColliderBuilder::cuboid(0.5, 0.5, 0.5).mass(mass),
        );
        let handle = floating.insert(&world.bodies, &world.colliders, body, HullSource::Colliders).unwrap();
        // Damping that, fully submerged, takes 1 s to slow the cube by a factor e.
        let inertia = mass / 6.0; // of a 1 m cube, kg·m²
        floating.get_mut(handle).unwrap().params = Some(HydrodynamicParams {
            damping: Some(Damping::from_decay_time(mass, inertia, 1.0)),
            ..HydrodynamicParams::none()
        });
        cubes.push((mass, body));
    }
    let water = FlatWater::new(0.0);
    let seconds = 60.0;
    let steps = (seconds / world.integration_parameters.dt) as usize;
    recording.keep_pieces(&mut floating);
    for step in 0..steps {
        floating.update_world(&mut world, &water);
        world.step();
        recording.record((step + 1) as f32 * world.integration_parameters.dt, &world, &floating, &water);
    }
    println!("The seed paper's scene: 1 m cubes in fresh water, seabed at y = -5 m, drag 0.5, {seconds} s\n");
    println!("{:>8}  {:>10}  {:>13}  {:>8}", "mass kg", "draft m", "Archimedes m", "tilt deg");
    for (mass, body) in cubes {
        let y = world.bodies[body].translation().y;
        let up = world.bodies[body].rotation() * Vector::Y;
        let tilt = up.y.clamp(-1.0, 1.0).acos().to_degrees();
        let bottom = y - 0.5;
        let archimedes = mass / 1000.0;
        if bottom <= -4.99 {
            println!(
                "{mass:>8.0}  {:>10}  {:>13}  sinks: rests on the seabed (bottom at {bottom:.3} m)",
                "seabed", "none"
            );
        } else {
            let error = 100.0 * (-bottom - archimedes).abs() / archimedes;
            println!("{mass:>8.0}  {:>10.4}  {archimedes:>13.4}  {tilt:>8.2}  error {error:.2}%", -bottom);
        }
    }
    recording.finish();
}
