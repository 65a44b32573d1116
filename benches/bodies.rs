//! Many boats through rapier: 1, 10, 100, 1000 boats of ~1k triangles (one shared hull) in a
//! JONSWAP sea,
//! water forces alone (`FloatingBodySet::update`) and water forces plus `PhysicsWorld::step`;
//! the water forces alone in still water; and the cost of recording to MCAP (`recording/*`).
//! With `--features parallel` the water forces run on rayon's pool.
//! Throughput is in boats, so the reading is time per boat.
//!
//! `cargo bench --bench bodies [--features parallel]`

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hull_core::HydrodynamicParams;
use hull_core::water::{FlatWater, SeaState, WaterSurface};
use hull_rapier::FloatingBodySet;
use hull_rapier::record::{RecordOptions, Recorder, TopicRates};
use hull_validation::workload::{FleetHull, wigley_fleet};
use rapier3d::prelude::*;

fn scene(boats: usize, hull: FleetHull, keep_pieces: bool) -> (PhysicsWorld, FloatingBodySet) {
    wigley_fleet(boats, hull, keep_pieces, HydrodynamicParams::default())
}

fn bodies(c: &mut Criterion) {
    let sea = SeaState::jonswap(2.0, 7.0, 3.3).with_spreading(8.0).with_seed(5).airy::<f32>(8).unwrap();
    fleets(c, "bodies", &sea, FleetHull::Shared, true, true);
    // Still water: the target case (every force on, no wave queries).
    let still = FlatWater::new(0.0f32);
    fleets(c, "bodies_still_water", &still, FleetHull::Shared, false, true);
    // The same without the pieces (`FloatingBody::keep_pieces` off).
    fleets(c, "bodies_still_water_no_pieces", &still, FleetHull::Shared, false, false);
    // And with a copy of the hull per boat.
    fleets(c, "bodies_still_water_no_pieces_copies", &still, FleetHull::Copies, false, false);
}

/// 1 to 1000 boats in `water`: the water forces, and with `and_step` also the forces plus
/// `PhysicsWorld::step`.
fn fleets<W: WaterSurface<f32> + Sync>(
    c: &mut Criterion,
    name: &str,
    water: &W,
    hull: FleetHull,
    and_step: bool,
    keep_pieces: bool,
) {
    let mut group = c.benchmark_group(name);
    group.sample_size(10);
    for boats in [1, 10, 100, 1000] {
        let (mut world, mut floating) = scene(boats, hull, keep_pieces);
        group.throughput(Throughput::Elements(boats as u64));
        group.bench_with_input(BenchmarkId::new("water_forces", boats), &boats, |b, _| {
            b.iter(|| floating.update_world(&mut world, water))
        });
        if and_step {
            group.bench_with_input(BenchmarkId::new("water_forces_and_step", boats), &boats, |b, _| {
                b.iter(|| {
                    floating.update_world(&mut world, water);
                    world.step();
                })
            });
        }
    }
    group.finish();
}

/// A sink that keeps no bytes (the MCAP writer seeks, so it tracks a position).
#[derive(Default)]
struct Discard {
    position: u64,
    length: u64,
}

impl std::io::Write for Discard {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.position += buf.len() as u64;
        self.length = self.length.max(self.position);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl std::io::Seek for Discard {
    fn seek(&mut self, to: std::io::SeekFrom) -> std::io::Result<u64> {
        self.position = match to {
            std::io::SeekFrom::Start(p) => p,
            std::io::SeekFrom::End(d) => self.length.saturating_add_signed(d),
            std::io::SeekFrom::Current(d) => self.position.saturating_add_signed(d),
        };
        Ok(self.position)
    }
}

/// What recording costs: 10 boats in the sea, water forces plus the rapier step, without a
/// recorder and with one writing every step (zstd; default rates with and without the water
/// patch, and every topic at every step).
fn recording(c: &mut Criterion) {
    let sea = SeaState::jonswap(2.0, 7.0, 3.3).with_spreading(8.0).with_seed(5).airy::<f32>(8).unwrap();
    let mut group = c.benchmark_group("recording");
    group.sample_size(10);
    let boats = 10;
    group.throughput(Throughput::Elements(boats as u64));
    let with_water = RecordOptions::default();
    let without_water = RecordOptions { water_patch: None, ..RecordOptions::default() };
    let every_topic = RecordOptions { rates: TopicRates::ALL, ..RecordOptions::default() };
    let cases = [
        ("off", None),
        ("on", Some(with_water)),
        ("on_without_water", Some(without_water)),
        ("on_every_topic_every_step", Some(every_topic)),
    ];
    for (name, options) in cases {
        let (mut world, mut floating) = scene(boats, FleetHull::Shared, true);
        let mut recorder = options.map(|o| Recorder::new(Discard::default(), o).unwrap());
        let mut time = 0.0f64;
        group.bench_function(name, |b| {
            b.iter(|| {
                floating.update_world(&mut world, &sea);
                world.step();
                time += f64::from(world.integration_parameters.dt);
                if let Some(r) = recorder.as_mut() {
                    r.record(time, &world.bodies, &floating, &sea).unwrap();
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bodies, recording);
criterion_main!(benches);
