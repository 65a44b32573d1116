//! The step without pieces, with them, and with them read back, timed in alternation in one
//! process, so that their ratios stay meaningful on a shared machine whose speed drifts
//! between criterion's groups (BENCHMARKS.md).
//!
//! `cargo run --release --example pieces_ab` prints, per workload, the median over rounds of
//! each variant's time (ns per hull triangle; for the fleets of 100 boats, per triangle of
//! all of them, through `FloatingBodySet::update_world`) and the medians of the per-round
//! ratios to the step without pieces. The last workload is issue 17's: every force in the
//! benches' 32-component sea against flat water, then the envs' 998-triangle boat in its
//! 16-component sea, summed at the vertices. An argument runs only the workloads whose name
//! contains it (`-- sea`, `-- envs`).

use hull_core::water::{FlatWater, WaterSurface};
use hull_core::{BodyPose, HydrodynamicParams, OwnedHull, Scratch, StepInput};
use hull_validation::workload::{
    FleetHull, bench_grid, bench_sea, boat_hull, boat_pose, boat_sea, every_force, fleet_triangles, heeled_pose,
    icosphere, wigley_fleet, wigley_grid, wigley_heeled, wigley_hull,
};
use std::hint::black_box;
use std::time::Instant;

const ROUNDS: usize = 31;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Times the variants in turn (`calls` each per round); prints ns per `elements` and the
/// ratios to the first.
fn rounds(name: &str, elements: usize, calls: usize, variants: &mut [(&str, &mut dyn FnMut())]) {
    if std::env::args().nth(1).is_some_and(|only| !name.contains(&only)) {
        return;
    }
    let mut times = vec![Vec::new(); variants.len()];
    let mut ratios = vec![Vec::new(); variants.len()];
    for _ in 0..ROUNDS {
        let mut round = Vec::new();
        for (_, f) in variants.iter_mut() {
            let t0 = Instant::now();
            (0..calls).for_each(|_| f());
            round.push(t0.elapsed().as_secs_f64() * 1e9 / (calls * elements) as f64);
        }
        for (k, t) in round.iter().enumerate() {
            times[k].push(*t);
            ratios[k].push(t / round[0]);
        }
    }
    let mut line = format!("{name:<40}");
    for (k, (label, _)) in variants.iter().enumerate() {
        let t = median(times[k].clone());
        if k == 0 {
            line += &format!(" {label} {t:>6.2} ns");
        } else {
            line += &format!("  {label} {t:>6.2} ns ({:.2}x)", median(ratios[k].clone()));
        }
    }
    println!("{line}");
}

fn steps<W: WaterSurface<f32>>(name: &str, hull: &OwnedHull<f32>, pose: BodyPose<f32>, water: &W, every: bool) {
    let view = hull.as_hull();
    let n = view.triangles().len();
    let calls = (2_000_000 / n).max(1) / if every { 3 } else { 1 };
    let (motion, params) = every_force::<f32>();
    let mut input = StepInput::new(pose, water).dt(1.0 / 60.0);
    if every {
        input = input.motion(motion).params(params);
    }
    let (mut a, mut b, mut c) = (Scratch::new(&view), Scratch::new(&view), Scratch::new(&view));
    rounds(
        &format!("{name}, {n}"),
        n,
        calls.max(1),
        &mut [
            ("without", &mut || _ = black_box(a.compute(&view, black_box(&input)))),
            ("pieces", &mut || _ = black_box(b.compute_with_pieces(&view, black_box(&input)))),
            ("pieces+read", &mut || {
                c.compute_with_pieces(&view, black_box(&input)).unwrap();
                black_box(c.submerged(&view).unwrap().iter().fold(0.0f32, |s, p| s + p.depths[0] + p.points[2].x));
            }),
        ],
    );
}

/// Every force on the heeled Wigley hull in flat water and in the benches' sea (sampled on
/// the step's grid, the default), in alternation: the sea at t = 0 (criterion's instant),
/// and cycling through 64 instants over 14 s (two peak periods), which is what a simulation
/// pays on average as crests and troughs pass the hull.
fn seas() {
    let (hull, pose) = (wigley_hull::<f32>(), wigley_heeled::<f32>());
    let view = hull.as_hull();
    let n = view.triangles().len();
    let (flat, sea) = (FlatWater::new(0.0f32), bench_sea());
    let (motion, params) = every_force::<f32>();
    let still = StepInput::new(pose, &flat).dt(1.0 / 60.0).motion(motion).params(params);
    let waves = StepInput::new(pose, &sea).dt(1.0 / 60.0).motion(motion).params(params);
    let (mut a, mut b, mut c) = (Scratch::new(&view), Scratch::new(&view), Scratch::new(&view));
    let mut instant = 0u32;
    rounds(
        &format!("wigley 30°, every force: flat / sea, {n}"),
        n,
        128,
        &mut [
            ("flat", &mut || _ = black_box(a.compute(&view, black_box(&still)))),
            ("sea t=0", &mut || _ = black_box(b.compute(&view, black_box(&waves)))),
            ("sea over 14 s", &mut || {
                instant = (instant + 1) % 64;
                let at = waves.time(instant as f32 * (14.0 / 64.0));
                _ = black_box(c.compute(&view, black_box(&at)));
            }),
        ],
    );
}

/// Every force on the envs' 998-triangle boat in flat water and in its 16-component sea,
/// whose waves are summed at the vertices (the grid does not pay for a hull this small), in
/// alternation over 64 instants in 14 s.
fn boat_seas() {
    let (hull, pose) = (boat_hull::<f32>(), boat_pose::<f32>());
    let view = hull.as_hull();
    let n = view.triangles().len();
    let (flat, sea) = (FlatWater::new(0.0f32), boat_sea());
    let (motion, params) = every_force::<f32>();
    let still = StepInput::new(pose, &flat).dt(1.0 / 30.0).motion(motion).params(params);
    let waves = StepInput::new(pose, &sea).dt(1.0 / 30.0).motion(motion).params(params);
    let (mut a, mut b) = (Scratch::new(&view), Scratch::new(&view));
    let mut instant = 0u32;
    rounds(
        &format!("envs' boat, every force: flat / waves 16 summed at the vertices, {n}"),
        n,
        512,
        &mut [
            ("flat", &mut || _ = black_box(a.compute(&view, black_box(&still)))),
            ("sea over 14 s", &mut || {
                instant = (instant + 1) % 64;
                let at = waves.time(instant as f32 * (14.0 / 64.0));
                _ = black_box(b.compute(&view, black_box(&at)));
            }),
        ],
    );
}

fn main() {
    let flat = FlatWater::new(0.0f32);
    let grid = bench_grid();
    let wigley = wigley_hull::<f32>();
    steps("wigley 30°, hydrostatics, flat", &wigley, wigley_heeled(), &flat, false);
    steps("wigley 30°, hydrostatics, height field", &wigley, wigley_heeled(), &wigley_grid(), false);
    steps("wigley 30°, every force, flat", &wigley, wigley_heeled(), &flat, true);
    for subdivisions in [3, 5] {
        let hull = icosphere::<f32>(subdivisions);
        steps("sphere, hydrostatics, flat", &hull, heeled_pose(), &flat, false);
        steps("sphere, hydrostatics, height field", &hull, heeled_pose(), &grid, false);
        steps("sphere, every force, flat", &hull, heeled_pose(), &flat, true);
    }
    for (name, damping_only, hull) in [
        ("100 boats, every force", false, FleetHull::Shared),
        ("100 boats, hydrostatics + damping", true, FleetHull::Shared),
        ("100 boats, every force, hull copies", false, FleetHull::Copies),
    ] {
        // The `bodies_still_water` fleets of `benches/bodies.rs`.
        let terms = if damping_only { HydrodynamicParams::none() } else { HydrodynamicParams::default() };
        let (mut wa, mut fa) = wigley_fleet(100, hull, false, terms);
        let (mut wb, mut fb) = wigley_fleet(100, hull, true, terms);
        let triangles = fleet_triangles(&fa);
        rounds(
            name,
            triangles,
            20,
            &mut [
                ("without", &mut || fa.update_world(&mut wa, &flat)),
                ("pieces", &mut || fb.update_world(&mut wb, &flat)),
            ],
        );
    }
    seas();
    boat_seas();
}
