//! What recording costs, timed in alternation in one process (BENCHMARKS.md): ten Wigley
//! boats in the benches' 32-component sea, the water forces plus the rapier step, without a
//! recorder and with one per variant (every step recorded into memory).
//!
//! `cargo run --release --example recording_ab` prints each variant's median time per step
//! and the median of its per-round ratios to the run without recording, and the bytes per
//! body-step, and for the defaults the bytes per body-step of each topic.

use std::io::Cursor;
use std::time::Instant;

use hull_core::HydrodynamicParams;
use hull_rapier::record::{Compression, RecordOptions, Recorder, TopicRates};
use hull_validation::workload::{FleetHull, bench_sea, wigley_fleet};

const ROUNDS: usize = 9;
const STEPS: usize = 60;
const BOATS: usize = 10;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let sea = bench_sea();
    let light = TopicRates { wetted: u32::MAX, forces: u32::MAX, water: u32::MAX };
    let variants: Vec<(&str, Option<RecordOptions>)> = vec![
        ("off", None),
        (
            "transforms, stats, meshes",
            Some(RecordOptions { rates: light, water_patch: None, ..RecordOptions::default() }),
        ),
        ("defaults (uncompressed)", Some(RecordOptions::default())),
        ("defaults, LZ4", Some(RecordOptions { compression: Compression::Lz4, ..RecordOptions::default() })),
        ("defaults, zstd", Some(RecordOptions { compression: Compression::Zstd, ..RecordOptions::default() })),
        ("every topic every step", Some(RecordOptions { rates: TopicRates::ALL, ..RecordOptions::default() })),
    ];
    // `-- NAME` runs the variant named (and `off`) only: for instruction counts under
    // `perf stat`, steadier than times on a busy machine.
    let only = std::env::args().nth(1);
    let variants: Vec<_> = variants
        .into_iter()
        .filter(|(n, _)| only.as_ref().is_none_or(|o| *n == "off" || n.contains(o.as_str())))
        .collect();
    let mut scenes: Vec<_> =
        variants.iter().map(|_| wigley_fleet(BOATS, FleetHull::Shared, true, HydrodynamicParams::default())).collect();
    let mut times = vec![Vec::new(); variants.len()];
    let mut ratios = vec![Vec::new(); variants.len()];
    let mut bytes = vec![0.0; variants.len()];
    let mut clock = vec![0.0f64; variants.len()];
    let mut topics = std::collections::BTreeMap::<String, usize>::new();
    // `HULL_ROUNDS=1` for a run under callgrind.
    let rounds = std::env::var("HULL_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(ROUNDS);
    for _ in 0..rounds {
        let mut round = Vec::new();
        for (k, (_, options)) in variants.iter().enumerate() {
            let (world, floating) = &mut scenes[k];
            let mut recorder = options.map(|o| Recorder::new(Cursor::new(Vec::new()), o).expect("valid options"));
            let t0 = Instant::now();
            for _ in 0..STEPS {
                floating.update_world(world, &sea);
                world.step();
                clock[k] += f64::from(world.integration_parameters.dt);
                if let Some(r) = recorder.as_mut() {
                    r.record(clock[k], &world.bodies, floating, &sea).expect("recorded");
                }
            }
            if let Some(r) = recorder {
                let file = r.finish().expect("finished").into_inner();
                bytes[k] = file.len() as f64 / (STEPS * BOATS) as f64;
                if variants[k].0.starts_with("defaults (") {
                    topics.clear();
                    for message in mcap::MessageStream::new(&file).expect("an MCAP file") {
                        let message = message.expect("a message");
                        *topics.entry(message.channel.topic.clone()).or_default() += message.data.len();
                    }
                }
            }
            round.push(t0.elapsed().as_secs_f64() / STEPS as f64);
        }
        for (k, t) in round.iter().enumerate() {
            times[k].push(*t);
            ratios[k].push(t / round[0]);
        }
    }
    for (k, (name, _)) in variants.iter().enumerate() {
        println!(
            "{name:28} {:7.3} ms/step  {:5.2}x  {:6.2} kB/body-step",
            median(times[k].clone()) * 1e3,
            median(ratios[k].clone()),
            bytes[k] / 1e3
        );
    }
    // The statistics' topics (one per body) as one.
    let mut grouped = std::collections::BTreeMap::<String, usize>::new();
    for (topic, n) in topics {
        let topic = if topic.starts_with("/stats/") { "/stats/*".to_owned() } else { topic };
        *grouped.entry(topic).or_default() += n;
    }
    for (topic, n) in grouped {
        println!("  defaults: {topic:24} {:6.2} kB/body-step", n as f64 / (STEPS * BOATS) as f64 / 1e3);
    }
}
