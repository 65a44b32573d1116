//! The step, in ns per hull triangle (criterion `Throughput::Elements`).
//!
//! Hulls are icospheres of 80 to 20 480 triangles (and 82k, 1.3M for scaling), a 12-triangle
//! cube, heeled and half submerged so that many triangles are cut, and a 9 478-triangle
//! Wigley hull at 30° heel. `step/*` is the step as most callers run it, with no pieces
//! (`Scratch::compute`); `pieces/*` is the same step keeping its pieces
//! (`Scratch::compute_with_pieces`), and `pieces_read/*` that plus reading every piece back
//! in the world orientation.
//! Run `cargo bench --bench step`; CI runs it once as a smoke test (`-- --test`).

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hull_core::nalgebra::Vector3;
use hull_core::water::{FlatWater, GerstnerWaves, WaterSurface, WavePressure, WaveSampling};
use hull_core::{BodyMotion, BodyPose, HydrodynamicParams, OwnedHull, Real, Scratch, StepInput, shapes};
use hull_validation::workload::{
    bench_grid, bench_sea, bench_waves, every_force, heeled_pose, icosphere, wigley_grid, wigley_heeled, wigley_hull,
};
use std::hint::black_box;

/// What a bench times.
#[derive(Clone, Copy)]
enum Step {
    /// `Scratch::compute`: the forces, no pieces.
    Forces,
    /// `Scratch::compute_with_pieces`: the forces and the pieces kept.
    Pieces,
    /// The same, then every piece read back (summing their areas).
    PiecesRead,
}

impl Step {
    fn group(self) -> &'static str {
        match self {
            Self::Forces => "step",
            Self::Pieces => "pieces",
            Self::PiecesRead => "pieces_read",
        }
    }
}

/// One call of `step` on `hull` at `pose`.
#[inline(always)]
fn run<T: Real, W: WaterSurface<T>>(
    step: Step,
    scratch: &mut Scratch<T>,
    hull: &OwnedHull<T>,
    input: &StepInput<'_, T, W>,
) -> T {
    let view = hull.as_hull();
    match step {
        Step::Forces => scratch.compute(&view, input).unwrap().force.y,
        Step::Pieces => scratch.compute_with_pieces(&view, input).unwrap().force.y,
        Step::PiecesRead => {
            scratch.compute_with_pieces(&view, input).unwrap();
            let pieces = scratch.submerged(&view).unwrap();
            pieces.iter().fold(T::zero(), |a, p| a + p.area())
        }
    }
}

/// `hulls` at `pose`, in `water`, hydrostatics alone or with `terms` (and `motion`).
#[allow(clippy::too_many_arguments)]
fn bench_hulls<T: Real, W: WaterSurface<T>>(
    c: &mut Criterion,
    name: &str,
    water: &W,
    hulls: &[OwnedHull<T>],
    pose: BodyPose<T>,
    terms: Option<(BodyMotion<T>, HydrodynamicParams<T>)>,
    samples: usize,
    steps: &[Step],
) {
    for &step in steps {
        let mut group = c.benchmark_group(format!("{}/{name}", step.group()));
        group.sample_size(samples);
        for hull in hulls {
            let view = hull.as_hull();
            let mut scratch = Scratch::new(&view);
            let mut input = StepInput::new(pose, water).dt(T::lit(1.0 / 60.0));
            if let Some((motion, params)) = terms {
                input = input.motion(motion).params(params);
            }
            group.throughput(Throughput::Elements(view.triangles().len() as u64));
            group.bench_with_input(BenchmarkId::from_parameter(view.triangles().len()), hull, |b, hull| {
                b.iter(|| black_box(run(step, &mut scratch, hull, black_box(&input))))
            });
        }
        group.finish();
    }
}

const ALL: [Step; 3] = [Step::Forces, Step::Pieces, Step::PiecesRead];
const FORCES: [Step; 1] = [Step::Forces];

fn spheres<T: Real>(sizes: &[u32]) -> Vec<OwnedHull<T>> {
    sizes.iter().map(|&s| icosphere::<T>(s)).collect()
}

fn step(c: &mut Criterion) {
    let (pose32, pose64) = (heeled_pose::<f32>(), heeled_pose::<f64>());
    let (s32, s64) = (spheres::<f32>(&[1, 3, 5]), spheres::<f64>(&[1, 3, 5]));
    bench_hulls(c, "flat/f32", &FlatWater::new(0.0f32), &s32, pose32, None, 100, &ALL);
    bench_hulls(c, "flat/f64", &FlatWater::new(0.0f64), &s64, pose64, None, 100, &FORCES);
    for n in [1, 8, 32] {
        bench_hulls(c, &format!("airy{n}/f32"), &bench_waves(n), &s32, pose32, None, 100, &FORCES);
    }
    let gerstner = GerstnerWaves::new(bench_waves(4).components().to_vec(), 0.0, 0.8).unwrap();
    bench_hulls(c, "gerstner4/f32", &gerstner, &s32, pose32, None, 100, &FORCES);
    let jonswap = bench_sea();
    bench_hulls(c, "jonswap32/f32", &jonswap, &s32, pose32, None, 100, &FORCES);
    // The seed's WaterController: a grid around the body, filled from the waves.
    bench_hulls(c, "heightfield/f32", &bench_grid(), &s32, pose32, None, 100, &ALL);
    // Every hydrodynamic term on, moving ahead and sinking, in flat water and in 8 Airy
    // components (where the water's velocity is queried at every vertex).
    let terms = Some(every_force::<f32>());
    bench_hulls(c, "all_forces/f32", &FlatWater::new(0.0f32), &s32, pose32, terms, 100, &ALL);
    bench_hulls(c, "all_forces_airy8/f32", &bench_waves(8), &s32, pose32, terms, 100, &FORCES);
}

/// The 9 478-triangle Wigley hull at 30° heel: flat water, the height field and every force.
fn wigley(c: &mut Criterion) {
    let (hull, pose) = ([wigley_hull::<f32>()], wigley_heeled::<f32>());
    let flat = FlatWater::new(0.0f32);
    bench_hulls(c, "wigley_flat/f32", &flat, &hull, pose, None, 50, &ALL);
    bench_hulls(c, "wigley_heightfield/f32", &wigley_grid(), &hull, pose, None, 50, &ALL);
    bench_hulls(c, "wigley_all_forces/f32", &flat, &hull, pose, Some(every_force::<f32>()), 50, &ALL);
    // Issue 17's target workload: every force in a 32-component sea, with linear wave
    // pressure (the default) and with the surface-following one, against flat water above.
    let sea = bench_sea();
    let surface = sea.clone().with_pressure(WavePressure::SurfaceFollowing);
    let terms = Some(every_force::<f32>());
    bench_hulls(c, "wigley_all_forces_jonswap32/f32", &sea, &hull, pose, terms, 50, &FORCES);
    bench_hulls(c, "wigley_all_forces_jonswap32_surface/f32", &surface, &hull, pose, terms, 50, &FORCES);
    // The same sea summed at every vertex (no grid): the exact path's cost.
    let direct = sea.clone().with_sampling(WaveSampling::Direct).expect("direct sampling is valid");
    bench_hulls(c, "wigley_all_forces_jonswap32_direct/f32", &direct, &hull, pose, terms, 50, &FORCES);
}

/// The smallest hull: a unit cube (12 triangles), heeled and half submerged, flat water,
/// hydrostatics alone and every force: what a step costs when the per-call work dominates.
fn cube(c: &mut Criterion) {
    let hull = [shapes::cuboid(Vector3::new(0.5f32, 0.5, 0.5), 1).unwrap()];
    let (pose, water) = (heeled_pose::<f32>(), FlatWater::new(0.0f32));
    bench_hulls(c, "cube/f32", &water, &hull, pose, None, 100, &ALL);
    bench_hulls(c, "cube_all_forces/f32", &water, &hull, pose, Some(every_force::<f32>()), 100, &ALL);
}

/// Larger hulls (82k and 1.3M triangles), flat water, for the scaling exponent.
fn large(c: &mut Criterion) {
    let water = FlatWater::new(0.0f32);
    bench_hulls(c, "large/f32", &water, &spheres::<f32>(&[6, 8]), heeled_pose(), None, 10, &ALL[..2]);
}

criterion_group!(benches, step, wigley, cube, large);
criterion_main!(benches);
