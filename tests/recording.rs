//! MCAP recordings read back with the `mcap` crate, every message decoded with
//! `prost-reflect` from the protobuf descriptors its channel carries (as Foxglove decodes
//! them): the channels and schemas Foxglove expects, the message counts, increasing
//! timestamps, the recorded poses equal to the simulated ones, a file left readable by a run
//! that stops on an error, the same bytes from the same run, and steps that reuse their
//! messages' storage (`tests/support/counting_allocator.rs`).

use std::collections::{BTreeMap, BTreeSet};
use std::io::Cursor;

use hull_core::hydrodynamics::Damping;
use hull_core::water::{AiryWaves, WaterSurface, WaveComponent};
use hull_core::{ForceKind, HydrodynamicParams, shapes};
use hull_rapier::record::{
    Compression, RecordError, RecordOptions, Recorder, TopicRates, WaterPatch, topics, yaw_pitch_roll,
};
use hull_rapier::{FloatingBodySet, HullSource};
use prost_reflect::{DescriptorPool, DynamicMessage, MessageDescriptor, Value as ReflectValue};
use rapier3d::prelude::*;
use serde_json::Value;

#[path = "support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::allocations_during;

fn waves() -> AiryWaves<f32, [WaveComponent<f32>; 2]> {
    let comps = [
        WaveComponent::new(0.3, 14.0, 0.2, 0.0, None, 9.81).unwrap(),
        WaveComponent::new(0.1, 6.0, 1.0, 1.0, None, 9.81).unwrap(),
    ];
    AiryWaves::new(comps, 0.0, None).unwrap()
}

/// Two boats in waves: a Wigley hull and a box from its collider.
fn scene() -> (PhysicsWorld, FloatingBodySet, Vec<RigidBodyHandle>) {
    let mut world = PhysicsWorld::default();
    let mut floating = FloatingBodySet::new();
    let hull = shapes::wigley(6.0f32, 1.0, 0.5, 0.5, 16, 6).unwrap();
    let mass = 1025.0 * 4.0 / 9.0 * 6.0 * 1.0 * 0.5 * 0.6;
    let (boat, _) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.1, 0.0)),
        ColliderBuilder::cuboid(3.0, 0.25, 0.5).mass(mass),
    );
    let h = floating.insert(&world.bodies, &world.colliders, boat, HullSource::Mesh(hull)).unwrap();
    floating.get_mut(h).unwrap().params = Some(HydrodynamicParams {
        damping: Some(Damping::from_decay_time(mass, mass, 2.0)),
        ..HydrodynamicParams::default()
    });
    let (cube, _) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(8.0, 0.5, 3.0)),
        ColliderBuilder::cuboid(1.0, 0.5, 1.0).density(500.0),
    );
    let c = floating.insert(&world.bodies, &world.colliders, cube, HullSource::Colliders).unwrap();
    // The recording draws the wetted surfaces of the bodies that keep their pieces.
    for h in [h, c] {
        floating.get_mut(h).unwrap().keep_pieces = true;
    }
    (world, floating, vec![boat, cube])
}

/// A body's translation and rotation (x, y, z, w).
type Pose = ([f32; 3], [f32; 4]);

struct Run {
    bytes: Vec<u8>,
    /// The simulated poses at each recorded step: log time (ns) and each body's pose.
    poses: Vec<(u64, Vec<Pose>)>,
}

fn record_run(steps: usize, options: RecordOptions) -> Run {
    let (mut world, mut floating, handles) = scene();
    let water = waves();
    let mut recorder = Recorder::new(Cursor::new(Vec::new()), options).unwrap();
    recorder.set_name(floating.iter().next().unwrap().0, "wigley");
    let dt = f64::from(world.integration_parameters.dt);
    let mut poses = Vec::new();
    for k in 0..steps {
        floating.update_world(&mut world, &water);
        world.step();
        let time = (k + 1) as f64 * dt;
        if recorder.record(time, &world.bodies, &floating, &water).unwrap() {
            let at = handles
                .iter()
                .map(|&h| {
                    let (t, q) = (world.bodies[h].translation(), world.bodies[h].rotation());
                    ([t.x, t.y, t.z], [q.x, q.y, q.z, q.w])
                })
                .collect();
            poses.push(((time * 1e9).round() as u64, at));
        }
    }
    assert_eq!(recorder.recorded_steps() as usize, poses.len());
    Run { bytes: recorder.finish().unwrap().into_inner(), poses }
}

/// A decoded protobuf message as JSON, every field present (defaults included), named as in
/// the schema; timestamps are `{seconds, nanos}`, enums their numbers.
fn to_json(message: &DynamicMessage) -> Value {
    let mut out = serde_json::Map::new();
    for field in prost_reflect::ReflectMessage::descriptor(message).fields() {
        out.insert(field.name().to_owned(), value_json(&message.get_field(&field)));
    }
    Value::Object(out)
}

fn value_json(v: &ReflectValue) -> Value {
    match v {
        ReflectValue::Bool(b) => Value::from(*b),
        ReflectValue::I32(x) | ReflectValue::EnumNumber(x) => Value::from(*x),
        ReflectValue::I64(x) => Value::from(*x),
        ReflectValue::U32(x) => Value::from(*x),
        ReflectValue::U64(x) => Value::from(*x),
        ReflectValue::F32(x) => Value::from(f64::from(*x)),
        ReflectValue::F64(x) => Value::from(*x),
        ReflectValue::String(s) => Value::from(s.as_str()),
        ReflectValue::Bytes(b) => Value::from(b.len()),
        ReflectValue::Message(m) => to_json(m),
        ReflectValue::List(items) => Value::Array(items.iter().map(value_json).collect()),
        ReflectValue::Map(_) => panic!("hull writes no protobuf maps"),
    }
}

/// Every message of a recording: topic, schema name, log time and the message decoded with
/// its channel's own schema.
fn messages(bytes: &[u8]) -> Vec<(String, String, u64, Value)> {
    let mut pools: BTreeMap<u16, MessageDescriptor> = BTreeMap::new();
    mcap::MessageStream::new(bytes)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            let schema = m.channel.schema.as_ref().expect("every channel has a schema");
            assert_eq!(m.channel.message_encoding, "protobuf");
            assert_eq!(schema.encoding, "protobuf");
            let descriptor = pools.entry(m.channel.id).or_insert_with(|| {
                let pool = DescriptorPool::decode(schema.data.as_ref()).expect("a FileDescriptorSet");
                pool.get_message_by_name(&schema.name).unwrap_or_else(|| panic!("{} in its descriptors", schema.name))
            });
            let decoded = DynamicMessage::decode(descriptor.clone(), m.data.as_ref()).expect("a message of its schema");
            (m.channel.topic.clone(), schema.name.clone(), m.log_time, to_json(&decoded))
        })
        .collect()
}

fn stamp_nanos(v: &Value) -> u64 {
    v["seconds"].as_u64().or_else(|| v["seconds"].as_i64().map(|s| s as u64)).unwrap() * 1_000_000_000
        + v["nanos"].as_i64().unwrap() as u64
}

/// A decoded primitive's points and indices (a triangle or line list).
fn indexed_points(primitive: &Value) -> (Vec<[f64; 3]>, Vec<usize>) {
    let points = primitive["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| ["x", "y", "z"].map(|c| p[c].as_f64().unwrap()))
        .collect();
    let indices = primitive["indices"].as_array().unwrap().iter().map(|i| i.as_u64().unwrap() as usize).collect();
    (points, indices)
}

#[test]
fn a_recording_reads_back_as_simulated() {
    let steps = 90;
    let run = record_run(steps, RecordOptions { every: 3, rates: TopicRates::ALL, ..RecordOptions::default() });
    let recorded = run.poses.len();
    assert_eq!(recorded, steps / 3);
    let all = messages(&run.bytes);

    // Channels and schemas, as Foxglove names them.
    let channels: BTreeMap<&str, &str> = all.iter().map(|(t, s, _, _)| (t.as_str(), s.as_str())).collect();
    let expected: BTreeMap<&str, &str> = [
        (topics::TRANSFORMS, "foxglove.FrameTransforms"),
        (topics::MESH, "foxglove.SceneUpdate"),
        (topics::WETTED, "foxglove.SceneUpdate"),
        (topics::FORCES, "foxglove.SceneUpdate"),
        (topics::WATER, "foxglove.SceneUpdate"),
        ("/stats/wigley", "bodystats.BodyStats"),
        ("/stats/body_1", "bodystats.BodyStats"),
    ]
    .into_iter()
    .collect();
    assert_eq!(channels, expected);

    // Counts: one message per topic per step (transforms: the root and one per body); the
    // meshes once, both bodies in the first message.
    let count = |topic: &str| all.iter().filter(|(t, ..)| t == topic).count();
    assert_eq!(count(topics::MESH), 1);
    let meshes = &all.iter().find(|(t, ..)| t == topics::MESH).unwrap().3["entities"];
    assert_eq!(meshes.as_array().map(Vec::len), Some(2));
    for mesh in meshes.as_array().unwrap() {
        assert_eq!(mesh["frame_locked"], true);
        let t = &mesh["triangles"][0];
        let (points, indices) = (t["points"].as_array().unwrap().len(), t["indices"].as_array().unwrap());
        assert!(points >= 8 && indices.len() % 3 == 0, "{points} points, {} indices", indices.len());
        assert!(indices.iter().all(|i| (i.as_u64().unwrap() as usize) < points));
    }
    for topic in [topics::TRANSFORMS, topics::WETTED, topics::FORCES, topics::WATER, "/stats/wigley", "/stats/body_1"] {
        assert_eq!(count(topic), recorded, "{topic}");
    }
    let summary = mcap::Summary::read(&run.bytes).unwrap().expect("a summary");
    assert_eq!(summary.stats.unwrap().message_count as usize, all.len());

    // Log times never decrease, rise from step to step, and equal the messages' timestamps.
    let times: Vec<u64> = all.iter().map(|(_, _, t, _)| *t).collect();
    assert!(times.windows(2).all(|w| w[0] <= w[1]));
    let steps_seen: BTreeSet<u64> = times.iter().copied().collect();
    assert_eq!(steps_seen.len(), recorded);
    for (topic, _, log_time, m) in &all {
        let stamps: Vec<&Value> = if topic.starts_with("/stats") {
            vec![&m["timestamp"]]
        } else if topic == topics::TRANSFORMS {
            m["transforms"].as_array().unwrap().iter().map(|t| &t["timestamp"]).collect()
        } else {
            m["entities"].as_array().unwrap().iter().map(|e| &e["timestamp"]).collect()
        };
        for stamp in stamps {
            assert_eq!(stamp_nanos(stamp), *log_time, "{topic}");
        }
    }

    // The recorded poses are the simulated ones, to the bit (f32 → protobuf double is exact).
    let frames = ["wigley", "body_1"];
    let transforms: Vec<_> = all.iter().filter(|(t, ..)| t == topics::TRANSFORMS).collect();
    for (k, (log_time, poses)) in run.poses.iter().enumerate() {
        let (_, _, t, message) = transforms[k];
        assert_eq!(t, log_time);
        let list = message["transforms"].as_array().unwrap();
        assert_eq!(list.len(), 1 + poses.len());
        // The root transform, in every message (a live viewer may join late), turns Y up
        // into Z up: +90° about X.
        assert_eq!(
            (list[0]["parent_frame_id"].as_str(), list[0]["child_frame_id"].as_str()),
            (Some("map"), Some("world"))
        );
        let half = std::f64::consts::FRAC_1_SQRT_2;
        assert!((list[0]["rotation"]["x"].as_f64().unwrap() - half).abs() < 1e-7);
        assert!((list[0]["rotation"]["w"].as_f64().unwrap() - half).abs() < 1e-7);
        for (b, (translation, rotation)) in poses.iter().enumerate() {
            let m = &list[1 + b];
            assert_eq!(m["parent_frame_id"], "world");
            assert_eq!(m["child_frame_id"], frames[b]);
            let got_t = ["x", "y", "z"].map(|c| m["translation"][c].as_f64().unwrap() as f32);
            let got_q = ["x", "y", "z", "w"].map(|c| m["rotation"][c].as_f64().unwrap() as f32);
            assert_eq!(&got_t, translation, "step {k}, body {b}");
            assert_eq!(&got_q, rotation, "step {k}, body {b}");
        }
    }

    // The boats float: the stats say so, consistently with the poses.
    let last_stats = &all.iter().rev().find(|(t, ..)| t == "/stats/wigley").unwrap().3;
    let (_, last_poses) = run.poses.last().unwrap();
    assert_eq!(last_stats["heave"].as_f64().unwrap() as f32, last_poses[0].0[1]);
    assert!(last_stats["draft"].as_f64().unwrap() > 0.05);
    assert!(last_stats["wetted_area"].as_f64().unwrap() > 1.0);
    assert!(last_stats["waterline_length"].as_f64().unwrap() > 8.0);
    assert!(last_stats["kinds"]["hydrostatic"]["force"]["y"].as_f64().unwrap() > 0.0);
    // Every force kind is in the statistics' schema (a field each, named by ForceKind::name).
    let kinds: Vec<&str> = last_stats["kinds"].as_object().unwrap().keys().map(String::as_str).collect();
    let mut expected: Vec<&str> = ForceKind::ALL.iter().map(|k| k.name()).collect();
    expected.sort_unstable();
    let mut sorted = kinds.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, expected);
    // One arrow per kind that acts (every kind here but slamming may be zero), and the total.
    let arrows = &all.iter().rev().find(|(t, ..)| t == topics::FORCES).unwrap().3;
    let count = arrows["entities"][0]["arrows"].as_array().unwrap().len();
    assert!(count >= 5, "{count} arrows");
    assert_eq!(last_stats["status"], "ok");
    // Wetted triangles come in threes of indices into shared corners, and their area is the
    // wetted area the statistics of the same step give.
    let (_, _, wet_time, wetted) = all.iter().rev().find(|(t, ..)| t == topics::WETTED).unwrap();
    for entity in wetted["entities"].as_array().unwrap() {
        let (points, indices) = indexed_points(&entity["triangles"][0]);
        assert!(!points.is_empty(), "the boats keep their pieces");
        assert!(indices.len().is_multiple_of(3) && indices.iter().all(|&i| i < points.len()));
        assert!(
            points.len() < indices.len(),
            "whole triangles share corners: {} points, {} indices",
            points.len(),
            indices.len()
        );
        let area: f64 = indices
            .chunks(3)
            .map(|t| {
                let [a, b, c] = [points[t[0]], points[t[1]], points[t[2]]];
                let (u, v) = ([b[0] - a[0], b[1] - a[1], b[2] - a[2]], [c[0] - a[0], c[1] - a[1], c[2] - a[2]]);
                let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
                0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
            })
            .sum();
        let body = entity["id"].as_str().unwrap().trim_end_matches("/wetted");
        let stats = &all.iter().find(|(t, _, time, _)| t == &format!("/stats/{body}") && time == wet_time).unwrap().3;
        let recorded = stats["wetted_area"].as_f64().unwrap();
        assert!((area - recorded).abs() <= 1e-4 * recorded, "{body}: triangles {area} m², stats {recorded} m²");
        // The waterline: pairs of indices into points shared by neighbouring segments, as
        // long as the statistics say.
        assert_eq!(entity["lines"][0]["type"], 2);
        let (ends, pairs) = indexed_points(&entity["lines"][0]);
        assert!(pairs.len().is_multiple_of(2) && pairs.iter().all(|&i| i < ends.len()));
        assert!(ends.len() < pairs.len(), "segments share their ends: {} points, {} indices", ends.len(), pairs.len());
        let length: f64 =
            pairs.chunks(2).map(|s| (0..3).map(|c| (ends[s[1]][c] - ends[s[0]][c]).powi(2)).sum::<f64>().sqrt()).sum();
        let recorded = stats["waterline_length"].as_f64().unwrap();
        assert!((length - recorded).abs() <= 1e-4 * recorded, "{body}: waterline {length} m, stats {recorded} m");
    }
    // The water patch lies on the surface.
    let water = waves();
    let patch = &all.iter().rev().find(|(t, ..)| t == topics::WATER).unwrap();
    let t = patch.2 as f64 * 1e-9;
    for p in patch.3["entities"][0]["triangles"][0]["points"].as_array().unwrap().iter().step_by(37) {
        let (x, y, z) = (p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap(), p["z"].as_f64().unwrap());
        let eta = water.elevation(x as f32, z as f32, t as f32).unwrap();
        assert!((y as f32 - eta).abs() <= 1e-6, "patch point ({x}, {z}): {y} vs {eta}");
    }
}

#[test]
fn the_same_run_gives_the_same_bytes_in_every_compression() {
    let every = |compression| {
        let options = RecordOptions { compression, rates: TopicRates::ALL, ..RecordOptions::default() };
        let (a, b) = (record_run(30, options), record_run(30, options));
        assert!(a.bytes == b.bytes, "{compression:?}: a recording is deterministic");
        a
    };
    let (lz4, zstd, plain) = (every(Compression::Lz4), every(Compression::Zstd), every(Compression::None));
    assert_eq!(RecordOptions::default().compression, Compression::None);
    // Each reads back to the same messages.
    let (m_lz4, m_zstd, m_plain) = (messages(&lz4.bytes), messages(&zstd.bytes), messages(&plain.bytes));
    assert!(m_lz4 == m_plain && m_zstd == m_plain, "the messages do not depend on the compression");
    let compression = |bytes: &[u8]| {
        let summary = mcap::Summary::read(bytes).unwrap().expect("a summary");
        summary.chunk_indexes.iter().map(|c| c.compression.clone()).collect::<BTreeSet<_>>()
    };
    assert_eq!(compression(&lz4.bytes), BTreeSet::from(["lz4".to_owned()]));
    assert_eq!(compression(&zstd.bytes), BTreeSet::from(["zstd".to_owned()]));
    assert_eq!(compression(&plain.bytes), BTreeSet::from([String::new()]));
    assert!(zstd.bytes.len() < lz4.bytes.len() && lz4.bytes.len() * 2 < plain.bytes.len());
    let no_water = record_run(30, RecordOptions { water_patch: None, ..RecordOptions::default() });
    assert!(messages(&no_water.bytes).iter().all(|(t, ..)| t != topics::WATER));
    let per_step = |r: &Run| r.bytes.len() as f64 / r.poses.len() as f64;
    println!(
        "bytes per recorded step, 2 bodies, every topic: {:.0} lz4, {:.0} zstd, {:.0} uncompressed",
        per_step(&lz4),
        per_step(&zstd),
        per_step(&plain),
    );
}

/// A run that stops on an error (`?` out of the loop) drops the recorder, which finishes
/// the file: the reader accepts it, summary included, with everything recorded before.
#[test]
fn a_run_stopped_by_an_error_leaves_a_readable_file() {
    let path = std::env::temp_dir().join(format!("hull-interrupted-{}.mcap", std::process::id()));
    fn stopped_run(path: &std::path::Path) -> Result<(), RecordError> {
        let (mut world, mut floating, _) = scene();
        let water = waves();
        let mut recorder = Recorder::create(path, RecordOptions::default())?;
        for k in 0..20 {
            floating.update_world(&mut world, &water);
            world.step();
            // The 11th call goes wrong (a NaN clock): the `?` leaves the function.
            let time = if k == 10 { f64::NAN } else { k as f64 / 60.0 };
            recorder.record(time, &world.bodies, &floating, &water)?;
        }
        recorder.finish().map(drop)
    }
    let err = stopped_run(&path).unwrap_err();
    assert!(matches!(err, RecordError::InvalidTime(t) if t.is_nan()), "{err}");
    let bytes = std::fs::read(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    let all = messages(&bytes);
    assert_eq!(all.iter().filter(|(t, ..)| t == "/stats/body_0").count(), 10);
    assert!(mcap::Summary::read(&bytes).unwrap().is_some());
}

#[test]
fn a_body_without_pieces_records_its_draft_from_the_vertices() {
    // The scene settled in still water, with the pieces and without: no wetted triangles
    // without, but the same draft (the deepest vertex is the pieces' deepest corner; the
    // pieces are the last update's, a step before the recorded pose, which at rest is the
    // same pose to 0.1 mm). The Wigley boat, its centre of mass at the mesh origin (the design
    // waterline, well above its centre of buoyancy at 0.6 of its displacement), is unstable
    // upright and capsizes to about 56° of heel between 10 and 20 s, when rounding has grown
    // enough to start it: at 15 s the two runs are mid-roll at different angles; by 30 s both
    // rest at the same heel.
    let last_stats = |keep_pieces: bool| {
        let (mut world, mut floating, _) = scene();
        let bodies: Vec<_> = floating.iter().map(|(h, _)| h).collect();
        for &h in &bodies {
            floating.get_mut(h).unwrap().keep_pieces = keep_pieces;
        }
        let water = hull_core::water::FlatWater::new(0.0f32);
        let mut recorder = Recorder::new(Cursor::new(Vec::new()), RecordOptions::default()).unwrap();
        recorder.set_name(bodies[0], "wigley");
        let dt = f64::from(world.integration_parameters.dt);
        for k in 0..1800 {
            floating.update_world(&mut world, &water);
            world.step();
            if k == 1799 {
                recorder.record((k + 1) as f64 * dt, &world.bodies, &floating, &water).unwrap();
            }
        }
        let all = messages(&recorder.finish().unwrap().into_inner());
        all.into_iter().find(|(t, ..)| t == "/stats/wigley").unwrap().3
    };
    let (a, b) = (last_stats(true), last_stats(false));
    let (da, db) = (a["draft"].as_f64().unwrap(), b["draft"].as_f64().unwrap());
    assert!(da > 0.05 && (da - db).abs() < 5e-4, "draft {da} with pieces, {db} without");
    assert!(a["submerged_triangles"].as_u64().unwrap() > 0);
    assert_eq!(b["submerged_triangles"].as_u64(), Some(0));
}

#[test]
fn bad_options_are_named() {
    let bad = |options: RecordOptions| Recorder::new(Cursor::new(Vec::new()), options).unwrap_err().to_string();
    assert!(bad(RecordOptions { every: 0, ..RecordOptions::default() }).contains("`every`"));
    let patch = WaterPatch { cells: 0, ..WaterPatch::default() };
    assert!(bad(RecordOptions { water_patch: Some(patch), ..RecordOptions::default() }).contains("cells"));
    let patch = WaterPatch { half_extent: f32::NAN, ..WaterPatch::default() };
    assert!(bad(RecordOptions { water_patch: Some(patch), ..RecordOptions::default() }).contains("half_extent"));
    assert!(bad(RecordOptions { arrow_scale: Some(-1.0), ..RecordOptions::default() }).contains("arrow_scale"));
    // A finished recorder refuses more.
    let (world, floating, _) = scene();
    let mut recorder = Recorder::new(Cursor::new(Vec::new()), RecordOptions::default()).unwrap();
    assert!(matches!(recorder.record(-1.0, &world.bodies, &floating, &waves()), Err(RecordError::InvalidTime(_))));
}

#[test]
fn yaw_pitch_roll_recovers_each_angle() {
    use hull_core::nalgebra::{UnitQuaternion, Vector3};
    for (yaw, pitch, roll) in [(0.3f32, 0.0, 0.0), (0.0, 0.2, 0.0), (0.0, 0.0, -0.4), (1.0, -0.3, 0.25)] {
        let q = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), yaw)
            * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), pitch)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), roll);
        let (y, p, r) = yaw_pitch_roll(&q);
        assert!((y - yaw).abs() < 1e-5 && (p - pitch).abs() < 1e-5 && (r - roll).abs() < 1e-5, "{y} {p} {r}");
    }
}

#[test]
fn by_default_the_heavy_topics_go_out_at_10_hz_of_a_60_hz_run_and_the_arrows_at_30() {
    let run = record_run(30, RecordOptions::default());
    let all = messages(&run.bytes);
    let count = |topic: &str| all.iter().filter(|(t, ..)| t == topic).count();
    assert_eq!((count(topics::WETTED), count(topics::WATER)), (5, 5));
    assert_eq!((count(topics::FORCES), count(topics::TRANSFORMS), count("/stats/wigley")), (15, 30, 30));
}

/// Per-topic rates: the transforms and statistics at every recorded step, the wetted
/// triangles, force arrows and water patch at every n-th of them (the first included); a
/// rate of zero is an error naming it.
#[test]
fn heavy_topics_follow_their_rates() {
    let steps = 60;
    let rates = TopicRates { wetted: 4, forces: 3, water: 7 };
    let run = record_run(steps, RecordOptions { every: 2, rates, ..RecordOptions::default() });
    let recorded = run.poses.len();
    assert_eq!(recorded, steps / 2);
    let all = messages(&run.bytes);
    let times = |topic: &str| all.iter().filter(|(t, ..)| t == topic).map(|(_, _, time, _)| *time).collect::<Vec<_>>();
    let every = |n: usize| run.poses.iter().step_by(n).map(|(t, _)| *t).collect::<Vec<_>>();
    assert_eq!(times(topics::WETTED), every(4));
    assert_eq!(times(topics::FORCES), every(3));
    assert_eq!(times(topics::WATER), every(7));
    assert_eq!(times("/stats/wigley"), every(1));
    assert_eq!(times(topics::TRANSFORMS), every(1));
    // Each message written still holds every body.
    for (topic, _, _, value) in all.iter().filter(|(t, ..)| t == topics::WETTED) {
        assert_eq!(value["entities"].as_array().map(Vec::len), Some(2), "{topic}");
    }
    for (name, rates) in [
        ("rates.wetted", TopicRates { wetted: 0, ..TopicRates::default() }),
        ("rates.forces", TopicRates { forces: 0, ..TopicRates::default() }),
        ("rates.water", TopicRates { water: 0, ..TopicRates::default() }),
    ] {
        let e =
            Recorder::new(Cursor::new(Vec::new()), RecordOptions { rates, ..RecordOptions::default() }).unwrap_err();
        assert!(matches!(e, RecordError::InvalidOption { name: n, .. } if n == name), "{e}");
    }
}

/// A writer that fails once it has taken `limit` bytes, as a full disk does.
struct FullDisk {
    inner: Cursor<Vec<u8>>,
    limit: usize,
}

impl std::io::Write for FullDisk {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.inner.get_ref().len() + buf.len() > self.limit {
            return Err(std::io::Error::new(std::io::ErrorKind::StorageFull, "disk full"));
        }
        self.inner.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl std::io::Seek for FullDisk {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        self.inner.seek(pos)
    }
}

/// The SDK's sink logs a failed write and carries on; the recorder reports it, from the
/// `record` after it (or from `finish`), as an I/O error.
#[test]
fn a_failed_write_is_reported() {
    let (mut world, mut floating, _) = scene();
    let water = waves();
    let disk = FullDisk { inner: Cursor::new(Vec::new()), limit: 4096 };
    let options = RecordOptions { compression: Compression::None, ..RecordOptions::default() };
    let mut recorder = Recorder::new(disk, options).unwrap();
    let mut failed = None;
    for k in 0..200 {
        floating.update_world(&mut world, &water);
        world.step();
        if let Err(e) = recorder.record(k as f64 / 60.0, &world.bodies, &floating, &water) {
            failed = Some((k, e));
            break;
        }
    }
    let (k, e) = failed.expect("a full disk stops the recording");
    assert!(matches!(&e, RecordError::Io(io) if io.kind() == std::io::ErrorKind::StorageFull), "step {k}: {e}");
    assert!(e.to_string().contains("disk full"), "{e}");
}

/// Once running, a recorded step builds its messages in the storage of the last (names,
/// ids, transforms, stats, primitives): with every topic at every step of two bodies, most
/// steps allocate nothing, and the rest are the MCAP writer's, at its chunks (each body's
/// messages allocated about ten times per step before, so that no step was quiet).
#[test]
fn recorded_steps_reuse_their_messages_storage() {
    let (mut world, mut floating, _) = scene();
    let water = waves();
    let options = RecordOptions { rates: TopicRates::ALL, ..RecordOptions::default() };
    let mut recorder = Recorder::new(Cursor::new(Vec::with_capacity(1 << 26)), options).unwrap();
    recorder.set_name(floating.iter().next().unwrap().0, "wigley");
    let dt = f64::from(world.integration_parameters.dt);
    let (warm_up, counted) = (100, 300);
    let mut per_step = Vec::with_capacity(counted);
    for k in 0..warm_up + counted {
        floating.update_world(&mut world, &water);
        world.step();
        let time = (k + 1) as f64 * dt;
        let n = allocations_during(|| assert!(recorder.record(time, &world.bodies, &floating, &water).unwrap()));
        if k >= warm_up {
            per_step.push(n);
        }
    }
    let total: usize = per_step.iter().sum();
    let quiet = per_step.iter().filter(|&&n| n == 0).count();
    println!("{total} allocations over {counted} steps; {quiet} steps without any");
    // An allocation of ours in every step would leave none quiet; the writer's chunks, a
    // fifth of them (three quarters quiet on 2026-12-24, about two allocations per step).
    assert!(quiet * 10 >= counted * 6, "only {quiet} of {counted} steps allocated nothing");
    assert!(total < 4 * counted, "{total} allocations over {counted} recorded steps");
    // The run still records what it ran.
    assert!(recorder.finish().unwrap().into_inner().len() > 100_000);
}
