//! The steps with and without pieces, timed in alternation in one process: the ratio of
//! their costs stays meaningful on a shared machine whose speed drifts between criterion's
//! groups (BENCHMARKS.md, "The steps without pieces").
//!
//! `cargo run --release --example pieces_ab` prints, per workload, the median over rounds
//! of each step's time (ns per hull triangle; for the fleets of 100 boats, per triangle of
//! all of them, through `FloatingBodySet::update_world`) and the median of the per-round
//! ratios.

use hull_core::water::{FlatWater, WaterSurface};
use hull_core::{Fluid, Hull, HydrodynamicParams, Scratch};
use hull_validation::workload::{
    FleetHull, bench_grid, every_force, fleet_triangles, heeled_pose, icosphere, wigley_fleet,
};
use std::hint::black_box;
use std::time::Instant;

const ROUNDS: usize = 31;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Times `a` and `b` alternately (`calls` each per round); prints ns per `elements`.
fn ab(name: &str, elements: usize, calls: usize, mut a: impl FnMut(), mut b: impl FnMut()) {
    let (mut ta, mut tb, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..ROUNDS {
        let t0 = Instant::now();
        (0..calls).for_each(|_| a());
        let t1 = Instant::now();
        (0..calls).for_each(|_| b());
        let t2 = Instant::now();
        let per = |d: std::time::Duration| d.as_secs_f64() * 1e9 / (calls * elements) as f64;
        ta.push(per(t1 - t0));
        tb.push(per(t2 - t1));
        ratio.push((t1 - t0).as_secs_f64() / (t2 - t1).as_secs_f64());
    }
    println!(
        "{name:<34} with pieces {:>7.2} ns  without {:>7.2} ns  ratio {:.2}",
        median(ta),
        median(tb),
        median(ratio)
    );
}

fn steps<W: WaterSurface<f32>>(name: &str, view: &Hull<'_, f32>, water: &W, every_force: bool, calls: usize) {
    let (mut sa, mut sb) = (Scratch::new(view), Scratch::new(view));
    let (pose, fluid) = (heeled_pose::<f32>(), Fluid::<f32>::sea_water());
    let (motion, params) = self::every_force::<f32>();
    let dt = 1.0 / 60.0;
    let n = view.triangles().len();
    if every_force {
        ab(
            name,
            n,
            calls,
            || _ = black_box(sa.compute_forces(view, black_box(&pose), &motion, water, 0.0, dt, &fluid, &params)),
            || {
                let out =
                    sb.compute_forces_without_pieces(view, black_box(&pose), &motion, water, 0.0, dt, &fluid, &params);
                _ = black_box(out);
            },
        );
    } else {
        ab(
            name,
            n,
            calls,
            || _ = black_box(sa.compute_hydrostatics(view, black_box(&pose), water, 0.0, &fluid)),
            || _ = black_box(sb.compute_hydrostatics_without_pieces(view, black_box(&pose), water, 0.0, &fluid)),
        );
    }
}

fn main() {
    for subdivisions in [3, 5] {
        let hull = icosphere::<f32>(subdivisions);
        let view = hull.as_hull();
        let n = view.triangles().len();
        let calls = (2_000_000 / n).max(1);
        let flat = FlatWater::new(0.0f32);
        steps(&format!("hydrostatics, flat, {n}"), &view, &flat, false, calls);
        steps(&format!("every force, flat, {n}"), &view, &flat, true, calls / 3);
        let grid = bench_grid();
        steps(&format!("hydrostatics, height field, {n}"), &view, &grid, false, calls);
    }
    let water = FlatWater::new(0.0f32);
    for (name, damping_only, hull) in [
        ("100 boats, every force", false, FleetHull::Shared),
        ("100 boats, hydrostatics + damping", true, FleetHull::Shared),
        ("100 boats, every force, hull copies", false, FleetHull::Copies),
    ] {
        // The `bodies_still_water` fleets of `benches/bodies.rs`.
        let terms = if damping_only { HydrodynamicParams::none() } else { HydrodynamicParams::default() };
        let (mut wa, mut fa) = wigley_fleet(100, hull, true, terms);
        let (mut wb, mut fb) = wigley_fleet(100, hull, false, terms);
        let triangles = fleet_triangles(&fa);
        ab(name, triangles, 20, || fa.update_world(&mut wa, &water), || fb.update_world(&mut wb, &water));
    }
}
