//! The workload of the instruction-count guard (`scripts/bench-guard`): the step alone, so
//! that callgrind's count per triangle is stable on noisy machines.
//!
//! The hull, pose and motion are `hull_validation::workload`'s, as in `benches/step.rs`: a
//! heeled, half-submerged icosphere of 20 480 triangles, `ITERATIONS` calls after one
//! warm-up. Modes, each the step as `Scratch` runs it:
//!
//! - `no_pieces`, `no_pieces_heightfield`, `all_no_pieces`: `Scratch::compute` (no pieces)
//!   in flat water, in the benches' height field, and with every hydrodynamic term on;
//! - `hydrostatics`, `heightfield`, `all`: the same three keeping the pieces
//!   (`Scratch::compute_with_pieces`);
//! - `read`: `hydrostatics`, then every piece read back (only the reading is counted);
//! - `sea`: `all_no_pieces` in the benches' 32-component JONSWAP sea with linear wave
//!   pressure (the default); `sea_surface` with the surface-following pressure (reported,
//!   not budgeted);
//! - `wigley_all`, `wigley_sea`: `all_no_pieces` and `sea` on the 9 478-triangle Wigley hull
//!   at 30° heel (issue 17's workload: the sea against flat water, every force on);
//! - `boat_sea`: `sea` on the envs' 998-triangle boat in its 16-component sea, whose waves
//!   the step sums at the vertices (the default for a hull this small against the waves);
//! - `fleet`: `FloatingBodySet::update_world` on the 100 Wigley boats of
//!   `benches/bodies.rs` (998 triangles each, one shared hull, every force on, no pieces).
//!
//! `scripts/bench-guard` counts only the instructions inside the `guarded_*` functions
//! (`--toggle-collect`) and divides by the calls × triangles this prints.

use hull_core::water::{AiryWaves, FlatWater, HeightField, WaveComponent, WavePressure};
use hull_core::{BodyMotion, BodyPose, Fluid, Hull, HydrodynamicParams, Scratch, StepInput, WaterForces};
use hull_rapier::FloatingBodySet;
use hull_validation::workload::{
    FleetHull, bench_grid, bench_sea, boat_hull, boat_pose, boat_sea, every_force, fleet_triangles, heeled_pose,
    icosphere, wigley_fleet, wigley_heeled, wigley_hull,
};
use rapier3d::prelude::PhysicsWorld;
use std::hint::black_box;

/// Calls per run (plus one warm-up); `scripts/bench-guard` divides by `ITERATIONS + 1`.
const ITERATIONS: usize = 20;

/// The measured call (callgrind counts what runs inside `guarded_*`).
#[inline(never)]
fn guarded_hydrostatics(
    s: &mut Scratch<f32>,
    h: &Hull<'_, f32>,
    p: &BodyPose<f32>,
    w: &FlatWater<f32>,
    f: &Fluid<f32>,
) -> WaterForces<f32> {
    s.compute_with_pieces(h, &StepInput::new(*p, w).fluid(*f)).unwrap()
}

/// The measured call in height-field water (the seed's WaterController grid).
#[inline(never)]
fn guarded_height_field(
    s: &mut Scratch<f32>,
    h: &Hull<'_, f32>,
    p: &BodyPose<f32>,
    w: &HeightField<f32, Vec<f32>>,
    f: &Fluid<f32>,
) -> WaterForces<f32> {
    s.compute_with_pieces(h, &StepInput::new(*p, w).fluid(*f)).unwrap()
}

/// The measured call without the pieces (`Scratch::compute`).
#[inline(never)]
fn guarded_no_pieces(
    s: &mut Scratch<f32>,
    h: &Hull<'_, f32>,
    p: &BodyPose<f32>,
    w: &FlatWater<f32>,
    f: &Fluid<f32>,
) -> WaterForces<f32> {
    s.compute(h, &StepInput::new(*p, w).fluid(*f)).unwrap()
}

/// The call without pieces in height-field water.
#[inline(never)]
fn guarded_no_pieces_height_field(
    s: &mut Scratch<f32>,
    h: &Hull<'_, f32>,
    p: &BodyPose<f32>,
    w: &HeightField<f32, Vec<f32>>,
    f: &Fluid<f32>,
) -> WaterForces<f32> {
    s.compute(h, &StepInput::new(*p, w).fluid(*f)).unwrap()
}

/// The measured call with every hydrodynamic term on, without pieces.
#[inline(never)]
fn guarded_all_no_pieces(
    s: &mut Scratch<f32>,
    h: &Hull<'_, f32>,
    p: &BodyPose<f32>,
    m: &BodyMotion<f32>,
    w: &FlatWater<f32>,
    f: &Fluid<f32>,
    params: &HydrodynamicParams<f32>,
) -> WaterForces<f32> {
    s.compute(h, &StepInput::new(*p, w).dt(1.0 / 60.0).motion(*m).fluid(*f).params(*params)).unwrap()
}

/// The measured call with every hydrodynamic term on.
#[inline(never)]
fn guarded_forces(
    s: &mut Scratch<f32>,
    h: &Hull<'_, f32>,
    p: &BodyPose<f32>,
    m: &BodyMotion<f32>,
    w: &FlatWater<f32>,
    f: &Fluid<f32>,
    params: &HydrodynamicParams<f32>,
) -> WaterForces<f32> {
    s.compute_with_pieces(h, &StepInput::new(*p, w).dt(1.0 / 60.0).motion(*m).fluid(*f).params(*params)).unwrap()
}

/// The call with every hydrodynamic term on, without pieces, in a sea.
#[inline(never)]
fn guarded_sea(
    s: &mut Scratch<f32>,
    h: &Hull<'_, f32>,
    p: &BodyPose<f32>,
    m: &BodyMotion<f32>,
    w: &AiryWaves<f32, Vec<WaveComponent<f32>>>,
    f: &Fluid<f32>,
    params: &HydrodynamicParams<f32>,
) -> WaterForces<f32> {
    s.compute(h, &StepInput::new(*p, w).time(3.0).dt(1.0 / 60.0).motion(*m).fluid(*f).params(*params)).unwrap()
}

/// Every piece of the last step kept, read back in the world orientation.
#[inline(never)]
fn guarded_read(s: &Scratch<f32>, h: &Hull<'_, f32>) -> f32 {
    s.submerged(h).unwrap().iter().fold(0.0, |a, p| a + p.depths[0] + p.points[2].x)
}

/// The fleet's water forces for one frame.
#[inline(never)]
fn guarded_fleet(floating: &mut FloatingBodySet, world: &mut PhysicsWorld, water: &FlatWater<f32>) {
    floating.update_world(world, water);
}

fn main() {
    let mode = std::env::args().nth(1).unwrap_or_else(|| "hydrostatics".into());
    if mode == "fleet" {
        let (mut world, mut floating) = wigley_fleet(100, FleetHull::Shared, false, HydrodynamicParams::default());
        let water = FlatWater::new(0.0f32);
        for _ in 0..=ITERATIONS {
            guarded_fleet(&mut floating, &mut world, black_box(&water));
        }
        println!("{} triangles, {} calls", fleet_triangles(&floating), ITERATIONS + 1);
        return;
    }
    // The icosphere's subdivision level (20 · 4^s triangles): 5 for the guard; smaller ones
    // show the per-call costs when profiling by hand.
    let subdivisions = std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(5);
    // The Wigley hull at 30° heel for the `wigley_*` modes (issue 17's sea workload).
    // The envs' boat for `boat_sea`.
    let wigley = mode.starts_with("wigley_");
    let boat = mode == "boat_sea";
    let (hull, pose) = match (wigley, boat) {
        (true, _) => (wigley_hull::<f32>(), wigley_heeled::<f32>()),
        (_, true) => (boat_hull::<f32>(), boat_pose::<f32>()),
        _ => (icosphere::<f32>(subdivisions), heeled_pose::<f32>()),
    };
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let water = FlatWater::new(0.0f32);
    let fluid = Fluid::<f32>::sea_water();
    // The benches' grid: 65 × 65 at 0.1 m around the body, filled from 8 Airy components.
    let grid = bench_grid();
    let (motion, params) = every_force::<f32>();
    let sea = if boat { boat_sea() } else { bench_sea() };
    let sea_surface = sea.clone().with_pressure(WavePressure::SurfaceFollowing);
    for _ in 0..=ITERATIONS {
        let out = match mode.as_str() {
            "all_no_pieces" | "wigley_all" => {
                guarded_all_no_pieces(&mut scratch, &view, black_box(&pose), &motion, &water, &fluid, &params)
            }
            "all" => guarded_forces(&mut scratch, &view, black_box(&pose), &motion, &water, &fluid, &params),
            "read" => {
                let out = guarded_hydrostatics(&mut scratch, &view, black_box(&pose), &water, &fluid);
                black_box(guarded_read(&scratch, &view));
                out
            }
            "sea" | "wigley_sea" | "boat_sea" => {
                guarded_sea(&mut scratch, &view, black_box(&pose), &motion, &sea, &fluid, &params)
            }
            "sea_surface" => guarded_sea(&mut scratch, &view, black_box(&pose), &motion, &sea_surface, &fluid, &params),
            "heightfield" => guarded_height_field(&mut scratch, &view, black_box(&pose), &grid, &fluid),
            "no_pieces" => guarded_no_pieces(&mut scratch, &view, black_box(&pose), &water, &fluid),
            "no_pieces_heightfield" => {
                guarded_no_pieces_height_field(&mut scratch, &view, black_box(&pose), &grid, &fluid)
            }
            _ => guarded_hydrostatics(&mut scratch, &view, black_box(&pose), &water, &fluid),
        };
        black_box(out);
    }
    println!("{} triangles, {} calls", view.triangles().len(), ITERATIONS + 1);
}
