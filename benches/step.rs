//! The hot loop, in ns per hull triangle (criterion `Throughput::Elements`).
//!
//! Hulls are icospheres of 80 to 20 480 triangles (and 82k, 1.3M for scaling), and a
//! 12-triangle cube, heeled and half submerged so that many triangles are cut. `step/*` is the whole `compute_hydrostatics`; `no_pieces/*` is
//! `compute_hydrostatics_without_pieces` (no pieces written); `stage/*` the parts of the first.
//! Run `cargo bench --bench step`; CI runs it once as a smoke test (`-- --test`).

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hull_core::clip::cut_hull;
use hull_core::hydrostatics::sum_pressure;
use hull_core::nalgebra::Vector3;
use hull_core::step::prepare_vertices;
use hull_core::water::{FlatWater, GerstnerWaves, SeaState, WaterSurface};
use hull_core::{Fluid, Real, Scratch, shapes};
use hull_validation::workload::{bench_grid, bench_waves, every_force, heeled_pose, icosphere};
use std::hint::black_box;

/// Which hydrostatic step a bench times.
#[derive(Clone, Copy)]
enum Step {
    /// `compute_hydrostatics`: the pieces written out.
    WithPieces,
    /// `compute_hydrostatics_without_pieces`: the wrench alone, from the body-frame blocks.
    NoPieces,
}

fn bench_step<T: Real, W: WaterSurface<T>>(c: &mut Criterion, name: &str, water: &W) {
    bench_step_sizes(c, name, water, &[1, 3, 5], 100, Step::WithPieces);
}

/// The hydrostatic step on icospheres of the given subdivisions (20 · 4^s triangles).
fn bench_step_sizes<T: Real, W: WaterSurface<T>>(
    c: &mut Criterion,
    name: &str,
    water: &W,
    sizes: &[u32],
    samples: usize,
    step: Step,
) {
    let mut group = c.benchmark_group(name);
    group.sample_size(samples);
    let fluid = Fluid::<T>::sea_water();
    for &subdivisions in sizes {
        let hull = icosphere::<T>(subdivisions);
        let view = hull.as_hull();
        let mut scratch = Scratch::new(&view);
        let pose = heeled_pose::<T>();
        group.throughput(Throughput::Elements(view.triangles().len() as u64));
        group.bench_with_input(BenchmarkId::from_parameter(view.triangles().len()), &view, |b, view| {
            b.iter(|| {
                let pose = black_box(&pose);
                black_box(match step {
                    Step::WithPieces => scratch.compute_hydrostatics(view, pose, water, T::zero(), &fluid).unwrap(),
                    Step::NoPieces => {
                        scratch.compute_hydrostatics_without_pieces(view, pose, water, T::zero(), &fluid).unwrap()
                    }
                })
            })
        });
    }
    group.finish();
}

fn step(c: &mut Criterion) {
    bench_step::<f32, _>(c, "step/flat/f32", &FlatWater::new(0.0f32));
    bench_step::<f64, _>(c, "step/flat/f64", &FlatWater::new(0.0f64));
    for n in [1, 8, 32] {
        bench_step::<f32, _>(c, &format!("step/airy{n}/f32"), &bench_waves(n));
    }
    bench_step::<f32, _>(
        c,
        "step/gerstner4/f32",
        &GerstnerWaves::new(bench_waves(4).components().to_vec(), 0.0, 0.8).unwrap(),
    );
    bench_step::<f32, _>(
        c,
        "step/jonswap32/f32",
        &SeaState::jonswap(2.0, 7.0, 3.3).with_spreading(8.0).airy::<f32>(32).unwrap(),
    );
    // The seed's WaterController: a grid around the body, filled from the waves.
    let grid = bench_grid();
    bench_step::<f32, _>(c, "step/heightfield/f32", &grid);
}

/// The smallest hull: a unit cube (12 triangles), heeled and half submerged, flat water,
/// hydrostatics alone and every force: what a step costs when the per-call work dominates.
fn cube(c: &mut Criterion) {
    let hull = shapes::cuboid(Vector3::new(0.5f32, 0.5, 0.5), 1).unwrap();
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let (pose, water, fluid) = (heeled_pose::<f32>(), FlatWater::new(0.0f32), Fluid::<f32>::sea_water());
    let (motion, params) = every_force::<f32>();
    let mut group = c.benchmark_group("step/cube/f32");
    group.throughput(Throughput::Elements(view.triangles().len() as u64));
    group.bench_function("hydrostatics", |b| {
        b.iter(|| black_box(scratch.compute_hydrostatics(&view, black_box(&pose), &water, 0.0, &fluid).unwrap()))
    });
    group.bench_function("no_pieces", |b| {
        b.iter(|| {
            black_box(
                scratch.compute_hydrostatics_without_pieces(&view, black_box(&pose), &water, 0.0, &fluid).unwrap(),
            )
        })
    });
    group.bench_function("all_forces", |b| {
        b.iter(|| {
            black_box(
                scratch
                    .compute_forces(&view, black_box(&pose), &motion, &water, 0.0, 1.0 / 60.0, &fluid, &params)
                    .unwrap(),
            )
        })
    });
    group.finish();
}

/// Larger hulls (82k and 1.3M triangles), flat water, for the scaling exponent.
fn large(c: &mut Criterion) {
    bench_step_sizes::<f32, _>(c, "step/large/f32", &FlatWater::new(0.0f32), &[6, 8], 10, Step::WithPieces);
}

/// The step without pieces (no pieces written), in the waters of the step above.
fn no_pieces(c: &mut Criterion) {
    let sizes = [1, 3, 5];
    bench_step_sizes::<f32, _>(c, "no_pieces/flat/f32", &FlatWater::new(0.0f32), &sizes, 100, Step::NoPieces);
    bench_step_sizes::<f64, _>(c, "no_pieces/flat/f64", &FlatWater::new(0.0f64), &sizes, 100, Step::NoPieces);
    bench_step_sizes::<f32, _>(c, "no_pieces/airy8/f32", &bench_waves(8), &sizes, 100, Step::NoPieces);
    let grid = bench_grid();
    bench_step_sizes::<f32, _>(c, "no_pieces/heightfield/f32", &grid, &sizes, 100, Step::NoPieces);
    bench_step_sizes::<f32, _>(c, "no_pieces/large/f32", &FlatWater::new(0.0f32), &[6, 8], 10, Step::NoPieces);
}

/// Every hydrodynamic term on (damping, viscous, pressure drag, suction, slamming, air),
/// moving ahead and sinking, in flat water and in 8 Airy components (where the water's
/// velocity is queried at every vertex).
fn all_forces(c: &mut Criterion) {
    all_forces_in(c, "step/all_forces/f32", &FlatWater::new(0.0f32), Step::WithPieces);
    all_forces_in(c, "step/all_forces_airy8/f32", &bench_waves(8), Step::WithPieces);
    all_forces_in(c, "no_pieces/all_forces/f32", &FlatWater::new(0.0f32), Step::NoPieces);
    all_forces_in(c, "no_pieces/all_forces_airy8/f32", &bench_waves(8), Step::NoPieces);
}

fn all_forces_in<W: WaterSurface<f32>>(c: &mut Criterion, name: &str, water: &W, step: Step) {
    let mut group = c.benchmark_group(name);
    let fluid = Fluid::<f32>::sea_water();
    let (motion, params) = every_force::<f32>();
    for subdivisions in [1, 3, 5] {
        let hull = icosphere::<f32>(subdivisions);
        let view = hull.as_hull();
        let mut scratch = Scratch::new(&view);
        let pose = heeled_pose::<f32>();
        group.throughput(Throughput::Elements(view.triangles().len() as u64));
        group.bench_with_input(BenchmarkId::from_parameter(view.triangles().len()), &view, |b, view| {
            b.iter(|| {
                let pose = black_box(&pose);
                black_box(match step {
                    Step::WithPieces => {
                        scratch.compute_forces(view, pose, &motion, water, 0.0, 1.0 / 60.0, &fluid, &params).unwrap()
                    }
                    Step::NoPieces => scratch
                        .compute_forces_without_pieces(view, pose, &motion, water, 0.0, 1.0 / 60.0, &fluid, &params)
                        .unwrap(),
                })
            })
        });
    }
    group.finish();
}

fn stages(c: &mut Criterion) {
    let hull = icosphere::<f32>(5);
    let view = hull.as_hull();
    let n = view.triangles().len() as u64;
    let mut scratch = Scratch::new(&view);
    let pose = heeled_pose::<f32>();
    let water = FlatWater::new(0.0f32);
    let fluid = Fluid::<f32>::sea_water();
    let mut group = c.benchmark_group("stage/f32");
    group.throughput(Throughput::Elements(n));
    group.bench_function("prepare_vertices", |b| {
        b.iter(|| black_box(prepare_vertices(&view, &pose, &water, 0.0, &mut scratch.buffers()).unwrap()))
    });
    let mut buffers = scratch.buffers();
    prepare_vertices(&view, &pose, &water, 0.0, &mut buffers).unwrap();
    group.bench_function("cut_hull", |b| {
        b.iter(|| {
            black_box(
                cut_hull(view.triangles(), buffers.points_rel, buffers.heights, buffers.submerged, buffers.waterline)
                    .unwrap(),
            )
        })
    });
    let (k, _) =
        cut_hull(view.triangles(), buffers.points_rel, buffers.heights, buffers.submerged, buffers.waterline).unwrap();
    group.bench_function("sum_pressure", |b| b.iter(|| black_box(sum_pressure(&buffers.submerged[..k], &fluid))));
    group.finish();
}

criterion_group!(benches, step, cube, large, no_pieces, all_forces, stages);
criterion_main!(benches);
