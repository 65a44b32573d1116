//! Recording runs to [MCAP](https://mcap.dev) files for [Foxglove](https://foxglove.dev)
//! (feature `mcap`).
//!
//! A [`Recorder`] writes, at every n-th call of [`Recorder::record`]:
//!
//! | topic | schema | what |
//! | --- | --- | --- |
//! | `/tf` | `foxglove.FrameTransform` | each body's pose (`world` → body name); once, `map` → `world` |
//! | `/hull/mesh` | `foxglove.SceneUpdate` | each hull mesh, once per body, in the body's frame |
//! | `/hull/wetted` | `foxglove.SceneUpdate` | the submerged triangles and the waterline, world frame |
//! | `/hull/forces` | `foxglove.SceneUpdate` | force arrows at the centre of mass: total and per kind |
//! | `/water/surface` | `foxglove.SceneUpdate` | a patch of the water surface around each body |
//! | `/stats/<body>` | `hull.BodyStats` | time, pose angles, speed, draft, areas, forces: for the Plot panel |
//!
//! Messages are JSON (`json` message encoding) with JSON-Schema schemas (`jsonschema`
//! encoding). The Foxglove schemas are written here with the fields hull emits, named and
//! typed as Foxglove's own, under the names Foxglove recognises. Every message's
//! `timestamp` and its MCAP log time are the simulation time (nanoseconds from `t = 0`).
//!
//! ## Frames
//!
//! The simulation is Y up; Foxglove's 3D panel is Z up. The recorder publishes `world` (the
//! simulation frame) as a child of `map` rotated by +90° about X, so that with `map` as the
//! display frame the water is horizontal and boats float upright. Positions inside the
//! messages are in the simulation's `world` frame.
//!
//! ## Size
//!
//! Numbers are written in their shortest decimal form (read back as `f32` they are exact).
//! Measured, zstd on: the `boat` example's 10 m boat (1 440 triangles, about 700 of them
//! wet) takes 24 kB per recorded step with the water patch (24 × 24 cells), about 7 kB of
//! which is the patch; `tests/recording.rs` (two small hulls) takes 21 kB per step, 7.6 kB
//! without the patch, and 143 kB uncompressed. The hull mesh is written once. Recording
//! the boat at every step of 60 Hz is about 85 MB per simulated minute; `every: 6` (10 Hz,
//! plenty for the Plot panel) gives 14 MB, and turning the patch off a third less again.
//! The wetted triangles dominate for large hulls: about 60 bytes of JSON per submerged
//! triangle before compression.
//!
//! ## Finishing
//!
//! [`Recorder::finish`] writes the MCAP summary and returns the writer. A recorder dropped
//! without it (an early `return`, `?`, a panic that unwinds) finishes the file in its `Drop`,
//! so a run that stops early still leaves a file the readers accept.

use std::collections::BTreeMap;
use std::fmt::{self, Write as _};
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use hull_core::nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use hull_core::water::WaterSurface;
use hull_core::{ForceBreakdown, ForceKind, WaterForces};
use mcap::records::MessageHeader;
use rapier3d::dynamics::RigidBodySet;
use serde_json::{Value, json};

use crate::convert;
use crate::floating::{FloatingBody, FloatingBodyHandle, FloatingBodySet};

/// The water patch drawn around each body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterPatch {
    /// Half the side of the square patch, m, centred under the body's centre of mass.
    pub half_extent: f32,
    /// Cells per side (≥ 1): `(cells + 1)²` sampled points.
    pub cells: u32,
}

impl Default for WaterPatch {
    /// 20 m × 20 m in 24 × 24 cells.
    fn default() -> Self {
        Self { half_extent: 10.0, cells: 24 }
    }
}

/// What a [`Recorder`] writes and how.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecordOptions {
    /// Record at every `every`-th call of [`Recorder::record`] (the first call always
    /// records). 1 records every step.
    pub every: u32,
    /// zstd chunk compression (on by default).
    pub compression: bool,
    /// The water surface around each body; `None` writes none.
    pub water_patch: Option<WaterPatch>,
    /// Arrow length per newton, m/N. `None` scales each body's arrows so that its weight in
    /// water when fully submerged, `ρ g V`, draws as long as the hull.
    pub arrow_scale: Option<f32>,
    /// How often the heavy topics are written, in recorded steps: the transforms and the
    /// statistics go into every recorded step, these into every n-th (the first included).
    pub rates: TopicRates,
}

/// Per-topic rates, each a count of recorded steps (1: every recorded step). A water patch
/// and the wetted triangles are most of a recording's bytes; a viewer scrubbing a run seldom
/// needs them at the simulation's rate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TopicRates {
    /// [`topics::WETTED`], the submerged triangles.
    pub wetted: u32,
    /// [`topics::FORCES`], the force arrows.
    pub forces: u32,
    /// [`topics::WATER`], the water patch around each body.
    pub water: u32,
}

impl Default for TopicRates {
    fn default() -> Self {
        Self { wetted: 1, forces: 1, water: 1 }
    }
}

impl Default for RecordOptions {
    fn default() -> Self {
        Self {
            every: 1,
            compression: true,
            water_patch: Some(WaterPatch::default()),
            arrow_scale: None,
            rates: TopicRates::default(),
        }
    }
}

/// A recording that could not be written.
#[derive(Debug)]
#[non_exhaustive]
pub enum RecordError {
    /// The file could not be created or written.
    Io(std::io::Error),
    /// The MCAP writer failed.
    Mcap(mcap::McapError),
    /// An option is out of range.
    InvalidOption {
        /// The option.
        name: &'static str,
        /// What it must be.
        reason: &'static str,
    },
    /// The time passed to [`Recorder::record`] is negative or not finite, s.
    InvalidTime(f64),
    /// [`Recorder::finish`] was called before.
    Finished,
}

impl fmt::Display for RecordError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io(e) => write!(f, "recording: {e}"),
            Self::Mcap(e) => write!(f, "recording: MCAP writer: {e}"),
            Self::InvalidOption { name, reason } => write!(f, "recording option `{name}` {reason}"),
            Self::InvalidTime(t) => write!(f, "recording time {t} s is negative or not finite"),
            Self::Finished => write!(f, "the recording is already finished"),
        }
    }
}

impl std::error::Error for RecordError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io(e) => Some(e),
            Self::Mcap(e) => Some(e),
            _ => None,
        }
    }
}

impl From<std::io::Error> for RecordError {
    fn from(e: std::io::Error) -> Self {
        Self::Io(e)
    }
}

impl From<mcap::McapError> for RecordError {
    fn from(e: mcap::McapError) -> Self {
        Self::Mcap(e)
    }
}

/// The topics every recording has.
pub mod topics {
    /// `foxglove.FrameTransform`: body poses, and `map` → `world`.
    pub const TRANSFORMS: &str = "/tf";
    /// `foxglove.SceneUpdate`: hull meshes (once per body).
    pub const MESH: &str = "/hull/mesh";
    /// `foxglove.SceneUpdate`: submerged triangles and waterline.
    pub const WETTED: &str = "/hull/wetted";
    /// `foxglove.SceneUpdate`: force arrows.
    pub const FORCES: &str = "/hull/forces";
    /// `foxglove.SceneUpdate`: the water patch.
    pub const WATER: &str = "/water/surface";
    /// Prefix of the per-body `hull.BodyStats` topics: `/stats/<body name>`.
    pub const STATS_PREFIX: &str = "/stats/";
}

/// The display frame (Z up), the simulation frame (Y up) under it.
pub const ROOT_FRAME: &str = "map";
/// The simulation's world frame.
pub const WORLD_FRAME: &str = "world";

/// Writes a run to MCAP. See the [module docs](self).
pub struct Recorder<W: Write + Seek> {
    writer: Option<mcap::Writer<W>>,
    options: RecordOptions,
    transforms: u16,
    mesh: u16,
    wetted: u16,
    forces: u16,
    water: u16,
    stats_schema: u16,
    bodies: BTreeMap<FloatingBodyHandle, BodyChannel>,
    names: BTreeMap<FloatingBodyHandle, String>,
    calls: u64,
    recorded: u64,
    sequence: u32,
}

/// Per body: its stats channel, whether its mesh went out, its arrow scale.
struct BodyChannel {
    name: String,
    stats: u16,
    arrow_scale: f32,
}

impl Recorder<BufWriter<File>> {
    /// Creates (or truncates) the file at `path` and starts a recording.
    pub fn create(path: impl AsRef<Path>, options: RecordOptions) -> Result<Self, RecordError> {
        Self::new(BufWriter::new(File::create(path)?), options)
    }
}

impl<W: Write + Seek> Recorder<W> {
    /// Starts a recording into `writer`.
    pub fn new(writer: W, options: RecordOptions) -> Result<Self, RecordError> {
        let rates = options.rates;
        for (name, n) in [
            ("every", options.every),
            ("rates.wetted", rates.wetted),
            ("rates.forces", rates.forces),
            ("rates.water", rates.water),
        ] {
            if n == 0 {
                return Err(RecordError::InvalidOption { name, reason: "must be at least 1" });
            }
        }
        if let Some(patch) = options.water_patch {
            if !(patch.half_extent.is_finite() && patch.half_extent > 0.0) {
                return Err(RecordError::InvalidOption {
                    name: "water_patch.half_extent",
                    reason: "must be finite and positive",
                });
            }
            if patch.cells == 0 || patch.cells > 1024 {
                return Err(RecordError::InvalidOption { name: "water_patch.cells", reason: "must be in 1..=1024" });
            }
        }
        if let Some(s) = options.arrow_scale
            && !(s.is_finite() && s > 0.0)
        {
            return Err(RecordError::InvalidOption { name: "arrow_scale", reason: "must be finite and positive" });
        }
        let compression = if options.compression { Some(mcap::Compression::Zstd) } else { None };
        // Single-threaded compression: a recorder must not start threads in a game, and the
        // file's bytes then depend only on what was recorded.
        let mut writer = mcap::WriteOptions::new()
            .compression(compression)
            .compression_threads(0)
            .profile("")
            .library(concat!("hull-rapier ", env!("CARGO_PKG_VERSION")))
            .create(writer)?;
        let no_metadata = BTreeMap::new();
        let channel = |writer: &mut mcap::Writer<W>, schema: (&str, Value), topic: &str| {
            let id =
                writer.add_schema(schema.0, "jsonschema", &serde_json::to_vec(&schema.1).expect("a JSON value"))?;
            writer.add_channel(id, topic, "json", &no_metadata)
        };
        let transforms = channel(&mut writer, schema::frame_transform(), topics::TRANSFORMS)?;
        let mesh = channel(&mut writer, schema::scene_update(), topics::MESH)?;
        let wetted = channel(&mut writer, schema::scene_update(), topics::WETTED)?;
        let forces = channel(&mut writer, schema::scene_update(), topics::FORCES)?;
        let water = channel(&mut writer, schema::scene_update(), topics::WATER)?;
        let (stats_name, stats) = schema::body_stats();
        let stats_schema = writer.add_schema(stats_name, "jsonschema", &serde_json::to_vec(&stats).expect("JSON"))?;
        Ok(Self {
            writer: Some(writer),
            options,
            transforms,
            mesh,
            wetted,
            forces,
            water,
            stats_schema,
            bodies: BTreeMap::new(),
            names: BTreeMap::new(),
            calls: 0,
            recorded: 0,
            sequence: 0,
        })
    }

    /// Names a body in the recording (its frame, entity ids and stats topic) before it is
    /// first recorded; bodies are `body_<n>` otherwise, `n` their insertion order.
    pub fn set_name(&mut self, handle: FloatingBodyHandle, name: impl Into<String>) {
        self.names.insert(handle, name.into());
    }

    /// Steps recorded so far.
    pub fn recorded_steps(&self) -> u64 {
        self.recorded
    }

    /// Records the state after a [`FloatingBodySet::update`] at simulation time `time` (s,
    /// ≥ 0), if this is a recorded call (every [`RecordOptions::every`]-th). `bodies` gives
    /// the poses, `water` the surface patch. Returns whether it recorded.
    pub fn record<S: WaterSurface<f32> + ?Sized>(
        &mut self,
        time: f64,
        bodies: &RigidBodySet,
        floating: &FloatingBodySet,
        water: &S,
    ) -> Result<bool, RecordError> {
        if self.writer.is_none() {
            return Err(RecordError::Finished);
        }
        if !(time.is_finite() && time >= 0.0) {
            return Err(RecordError::InvalidTime(time));
        }
        let call = self.calls;
        self.calls += 1;
        if !call.is_multiple_of(u64::from(self.options.every)) {
            return Ok(false);
        }
        let nanos = (time * 1e9).round() as u64;
        let stamp = json!({ "sec": nanos / 1_000_000_000, "nsec": nanos % 1_000_000_000 });
        if self.recorded == 0 {
            // Y up under Z up: +90° about X takes the simulation's Y axis to the display's Z.
            let half = std::f64::consts::FRAC_1_SQRT_2;
            let root = json!({
                "timestamp": stamp, "parent_frame_id": ROOT_FRAME, "child_frame_id": WORLD_FRAME,
                "translation": {"x": 0.0, "y": 0.0, "z": 0.0},
                "rotation": {"x": half, "y": 0.0, "z": 0.0, "w": half},
            });
            self.write(self.transforms, nanos, &root)?;
        }
        let clock = Stamp::from_nanos(nanos);
        let due = |n: u32| self.recorded.is_multiple_of(u64::from(n));
        let rates = self.options.rates;
        let (with_wetted, with_forces) = (due(rates.wetted), due(rates.forces));
        let with_water = self.options.water_patch.filter(|_| due(rates.water));
        let (mut wetted, mut arrows, mut surfaces) = (SceneUpdate::new(), SceneUpdate::new(), SceneUpdate::new());
        let mut stats = Vec::new();
        for (handle, body) in floating.iter() {
            let Some(rigid) = bodies.get(body.body()) else { continue };
            let pose = convert::isometry(rigid.position());
            let velocity = convert::vector(rigid.linvel());
            if !self.bodies.contains_key(&handle) {
                self.add_body(handle, body, floating, Stamp::from_nanos(nanos), nanos)?;
            }
            let channel = &self.bodies[&handle];
            let (name, stats_channel, arrow_scale) = (channel.name.clone(), channel.stats, channel.arrow_scale);
            let transform = json!({
                "timestamp": stamp, "parent_frame_id": WORLD_FRAME, "child_frame_id": name,
                "translation": vector_json(&pose.translation.vector),
                "rotation": quaternion_json(&pose.rotation),
            });
            self.write(self.transforms, nanos, &transform)?;
            if with_wetted {
                wetted_entity(wetted.entity(), clock, &name, body);
            }
            if with_forces {
                force_entity(arrows.entity(), clock, &name, body, arrow_scale);
            }
            if let Some(patch) = with_water {
                let mark = surfaces.mark();
                if !water_entity(surfaces.entity(), clock, &name, body.center_of_mass(), patch, water, time as f32) {
                    surfaces.rewind(mark);
                }
            }
            let draft = draft(body, &pose, water, time as f32);
            stats.push((stats_channel, stats_json(&stamp, time, &name, &pose, &velocity, draft, body)));
        }
        if with_wetted {
            self.write_raw(self.wetted, nanos, wetted.finish().as_bytes())?;
        }
        if with_forces {
            self.write_raw(self.forces, nanos, arrows.finish().as_bytes())?;
        }
        if with_water.is_some() {
            self.write_raw(self.water, nanos, surfaces.finish().as_bytes())?;
        }
        for (channel, message) in stats {
            self.write(channel, nanos, &message)?;
        }
        self.recorded += 1;
        Ok(true)
    }

    /// Writes the MCAP summary and returns the underlying writer, flushed.
    pub fn finish(mut self) -> Result<W, RecordError> {
        let mut writer = self.writer.take().ok_or(RecordError::Finished)?;
        writer.finish()?;
        let mut inner = writer.into_inner();
        inner.flush()?;
        Ok(inner)
    }

    fn add_body(
        &mut self,
        handle: FloatingBodyHandle,
        body: &FloatingBody,
        floating: &FloatingBodySet,
        stamp: Stamp,
        nanos: u64,
    ) -> Result<(), RecordError> {
        let name = self.names.get(&handle).cloned().unwrap_or_else(|| format!("body_{}", handle.index()));
        let writer = self.writer.as_mut().ok_or(RecordError::Finished)?;
        let stats = writer.add_channel(
            self.stats_schema,
            &format!("{}{name}", topics::STATS_PREFIX),
            "json",
            &BTreeMap::new(),
        )?;
        let arrow_scale = self.options.arrow_scale.unwrap_or_else(|| automatic_arrow_scale(body, floating));
        let mut mesh = SceneUpdate::new();
        mesh_entity(mesh.entity(), stamp, &name, body);
        self.bodies.insert(handle, BodyChannel { name, stats, arrow_scale });
        self.write_raw(self.mesh, nanos, mesh.finish().as_bytes())
    }

    fn write(&mut self, channel: u16, nanos: u64, message: &Value) -> Result<(), RecordError> {
        let data = serde_json::to_vec(message).expect("a JSON value serialises");
        self.write_raw(channel, nanos, &data)
    }

    fn write_raw(&mut self, channel: u16, nanos: u64, data: &[u8]) -> Result<(), RecordError> {
        let writer = self.writer.as_mut().ok_or(RecordError::Finished)?;
        let header =
            MessageHeader { channel_id: channel, sequence: self.sequence, log_time: nanos, publish_time: nanos };
        self.sequence = self.sequence.wrapping_add(1);
        writer.write_to_known_channel(&header, data)?;
        Ok(())
    }
}

impl<W: Write + Seek> Drop for Recorder<W> {
    fn drop(&mut self) {
        // The error paths end here: finish the file so that readers accept it. Nothing can be
        // reported from a drop; `finish` reports errors.
        if let Some(mut writer) = self.writer.take() {
            let _ = writer.finish();
            let _ = writer.into_inner().flush();
        }
    }
}

impl<W: Write + Seek> fmt::Debug for Recorder<W> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Recorder")
            .field("options", &self.options)
            .field("recorded", &self.recorded)
            .field("finished", &self.writer.is_none())
            .finish_non_exhaustive()
    }
}

/// `ρ g V` draws as long as the hull's longest side.
fn automatic_arrow_scale(body: &FloatingBody, floating: &FloatingBodySet) -> f32 {
    let (mut volume, mut lo, mut hi) = (0.0f32, Vector3::repeat(f32::MAX), Vector3::repeat(f32::MIN));
    for part in body.parts() {
        volume += part.mesh().properties().volume;
        for v in part.mesh().vertices() {
            lo = lo.inf(&v.coords);
            hi = hi.sup(&v.coords);
        }
    }
    let size = (hi - lo).max();
    let weight = floating.fluid.specific_weight() * volume;
    if weight.is_finite() && weight > 0.0 && size.is_finite() && size > 0.0 { size / weight } else { 1e-3 }
}

/// `x` as the `f64` of its shortest decimal form, so that JSON carries `0.1` rather than
/// `0.10000000149011612`; read back and narrowed to `f32` it is `x` again, bit for bit.
fn short(x: f32) -> f64 {
    if x.is_finite() { x.to_string().parse().unwrap_or(f64::from(x)) } else { f64::from(x) }
}

fn vector_json(v: &Vector3<f32>) -> Value {
    json!({ "x": short(v.x), "y": short(v.y), "z": short(v.z) })
}

fn point_json(p: &Point3<f32>) -> Value {
    vector_json(&p.coords)
}

fn quaternion_json(q: &UnitQuaternion<f32>) -> Value {
    json!({ "x": short(q.i), "y": short(q.j), "z": short(q.k), "w": short(q.w) })
}

// The scene updates carry thousands of points per step: they are written straight into
// one string (numbers in Rust's shortest round-trip form, which is valid JSON) rather than
// built as `serde_json` values, which cost an allocated map per point.

/// A time stamp `{sec, nsec}`.
#[derive(Clone, Copy, Debug)]
struct Stamp {
    sec: u64,
    nsec: u64,
}

impl Stamp {
    fn from_nanos(nanos: u64) -> Self {
        Self { sec: nanos / 1_000_000_000, nsec: nanos % 1_000_000_000 }
    }
}

/// A JSON number: the shortest decimal that reads back as the same `f32`; `null` for a
/// non-finite value (which JSON cannot hold).
struct Num(f32);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_finite() { write!(f, "{}", self.0) } else { f.write_str("null") }
    }
}

/// A `foxglove.SceneUpdate` being written: `{"deletions":[],"entities":[…]}`.
struct SceneUpdate {
    json: String,
    entities: usize,
}

impl SceneUpdate {
    fn new() -> Self {
        Self { json: String::from(r#"{"deletions":[],"entities":["#), entities: 0 }
    }

    /// Where a new entity starts, to write it.
    fn entity(&mut self) -> &mut String {
        if self.entities > 0 {
            self.json.push(',');
        }
        self.entities += 1;
        &mut self.json
    }

    fn mark(&self) -> (usize, usize) {
        (self.json.len(), self.entities)
    }

    /// Drops what was written since `mark`.
    fn rewind(&mut self, (len, entities): (usize, usize)) {
        self.json.truncate(len);
        self.entities = entities;
    }

    fn finish(mut self) -> String {
        self.json.push_str("]}");
        self.json
    }
}

fn push_point(out: &mut String, p: &Point3<f32>) {
    let _ = write!(out, r#"{{"x":{},"y":{},"z":{}}}"#, Num(p.x), Num(p.y), Num(p.z));
}

fn push_points<'p>(out: &mut String, points: impl Iterator<Item = Point3<f32>> + 'p) {
    out.push('[');
    for (k, p) in points.enumerate() {
        if k > 0 {
            out.push(',');
        }
        push_point(out, &p);
    }
    out.push(']');
}

fn push_color(out: &mut String, [r, g, b, a]: [f32; 4]) {
    let _ = write!(out, r#"{{"r":{},"g":{},"b":{},"a":{}}}"#, Num(r), Num(g), Num(b), Num(a));
}

fn push_indices(out: &mut String, indices: impl Iterator<Item = u32>) {
    out.push('[');
    for (k, i) in indices.enumerate() {
        if k > 0 {
            out.push(',');
        }
        let _ = write!(out, "{i}");
    }
    out.push(']');
}

const IDENTITY_POSE: &str = r#"{"position":{"x":0,"y":0,"z":0},"orientation":{"x":0,"y":0,"z":0,"w":1}}"#;

/// A `foxglove.TriangleListPrimitive` with an identity pose and one colour.
fn push_triangle_list(
    out: &mut String,
    points: impl FnOnce(&mut String),
    indices: impl FnOnce(&mut String),
    rgba: [f32; 4],
) {
    out.push_str(r#"{"pose":"#);
    out.push_str(IDENTITY_POSE);
    out.push_str(r#","points":"#);
    points(out);
    out.push_str(r#","color":"#);
    push_color(out, rgba);
    out.push_str(r#","colors":[],"indices":"#);
    indices(out);
    out.push('}');
}

/// A `foxglove.SceneEntity` with every required field; `primitives` writes the lists used
/// (each as `,"name":[…]`), the others are written empty.
fn push_entity(
    out: &mut String,
    stamp: Stamp,
    frame: &str,
    id: &str,
    frame_locked: bool,
    used: &[&str],
    primitives: impl FnOnce(&mut String),
) {
    let quoted = |s: &str| serde_json::to_string(s).expect("a string serialises");
    let _ = write!(
        out,
        r#"{{"timestamp":{{"sec":{},"nsec":{}}},"frame_id":{},"id":{},"lifetime":{{"sec":0,"nsec":0}},"frame_locked":{frame_locked},"metadata":[]"#,
        stamp.sec,
        stamp.nsec,
        quoted(frame),
        quoted(id),
    );
    for list in ["arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"] {
        if !used.contains(&list) {
            let _ = write!(out, r#","{list}":[]"#);
        }
    }
    primitives(out);
    out.push('}');
}

fn mesh_entity(out: &mut String, stamp: Stamp, name: &str, body: &FloatingBody) {
    push_entity(out, stamp, name, &format!("{name}/hull"), true, &["triangles"], |out| {
        out.push_str(r#","triangles":["#);
        push_triangle_list(
            out,
            |out| push_points(out, body.parts().iter().flat_map(|p| p.mesh().vertices().iter().copied())),
            |out| {
                let mut base = 0u32;
                let mut all = Vec::new();
                for part in body.parts() {
                    all.extend(part.mesh().triangles().iter().flatten().map(|i| base + i));
                    base += part.mesh().vertices().len() as u32;
                }
                push_indices(out, all.into_iter());
            },
            [0.75, 0.75, 0.72, 0.35],
        );
        out.push(']');
    });
}

fn wetted_entity(out: &mut String, stamp: Stamp, name: &str, body: &FloatingBody) {
    push_entity(out, stamp, WORLD_FRAME, &format!("{name}/wetted"), false, &["triangles", "lines"], |out| {
        out.push_str(r#","triangles":["#);
        push_triangle_list(
            out,
            |out| push_points(out, body.submerged_triangles_ws().flatten()),
            |out| out.push_str("[]"),
            [0.1, 0.35, 0.9, 0.7],
        );
        // LINE_LIST (2): each pair of points is one waterline segment.
        out.push_str(r#"],"lines":[{"type":2,"pose":"#);
        out.push_str(IDENTITY_POSE);
        out.push_str(r#","thickness":3,"scale_invariant":true,"points":"#);
        push_points(out, body.waterline_ws().flatten());
        out.push_str(r#","color":"#);
        push_color(out, [1.0, 0.2, 0.1, 1.0]);
        out.push_str(r#","colors":[],"indices":[]}]"#);
    });
}

/// The colour of each force kind's arrow. A kind added to hull-core after this list gets
/// the fallback colour, never no arrow.
fn kind_color(kind: ForceKind) -> [f32; 3] {
    match kind {
        ForceKind::Hydrostatic => [0.1, 0.5, 1.0],
        ForceKind::Damping => [0.6, 0.6, 0.6],
        ForceKind::Viscous => [0.2, 0.8, 0.3],
        ForceKind::PressureDrag => [1.0, 0.5, 0.0],
        ForceKind::Suction => [0.8, 0.2, 0.8],
        ForceKind::Slamming => [1.0, 0.1, 0.1],
        ForceKind::Air => [0.9, 0.9, 0.2],
        _ => [0.5, 0.3, 0.1],
    }
}

/// The propulsion's arrow colour, and the total's.
const PROPULSION_COLOR: [f32; 3] = [0.0, 0.9, 0.9];
const TOTAL_COLOR: [f32; 3] = [1.0, 1.0, 1.0];

fn force_entity(out: &mut String, stamp: Stamp, name: &str, body: &FloatingBody, scale: f32) {
    let forces = body.forces();
    let g = forces.center_of_mass;
    push_entity(out, stamp, WORLD_FRAME, &format!("{name}/forces"), false, &["arrows"], |out| {
        out.push_str(r#","arrows":["#);
        let kinds = forces.breakdown.iter().map(|(kind, w)| (w.force, kind_color(kind)));
        let all = kinds.chain([(forces.propulsion.force, PROPULSION_COLOR), (forces.force, TOTAL_COLOR)]);
        let mut first = true;
        for (force, [r, gr, b]) in all {
            let length = force.norm() * scale;
            if !(length.is_finite() && length > 1e-4) {
                continue;
            }
            if !first {
                out.push(',');
            }
            first = false;
            // The arrow points along +x of its pose: rotate +x onto the force.
            let q = UnitQuaternion::rotation_between(&Vector3::x(), &force)
                .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f32::consts::PI));
            let head = (0.2 * length).min(0.5);
            out.push_str(r#"{"pose":{"position":"#);
            push_point(out, &g);
            let _ = write!(
                out,
                r#","orientation":{{"x":{},"y":{},"z":{},"w":{}}}}},"shaft_length":{},"shaft_diameter":{},"head_length":{},"head_diameter":{},"color":"#,
                Num(q.i),
                Num(q.j),
                Num(q.k),
                Num(q.w),
                Num((length - head).max(0.0)),
                Num(head * 0.25),
                Num(head),
                Num(head * 0.6),
            );
            push_color(out, [r, gr, b, 0.9]);
            out.push('}');
        }
        out.push(']');
    });
}

/// The surface over a square around the centre of mass; `false` (and a partial entity the
/// caller drops) where the water cannot answer there (outside a height field, say).
fn water_entity<S: WaterSurface<f32> + ?Sized>(
    out: &mut String,
    stamp: Stamp,
    name: &str,
    center: Point3<f32>,
    patch: WaterPatch,
    water: &S,
    time: f32,
) -> bool {
    let n = patch.cells as usize;
    let step = 2.0 * patch.half_extent / n as f32;
    let mut points = Vec::with_capacity((n + 1) * (n + 1));
    for row in 0..=n {
        for col in 0..=n {
            let x = center.x - patch.half_extent + col as f32 * step;
            let z = center.z - patch.half_extent + row as f32 * step;
            match water.elevation(x, z, time) {
                Ok(eta) if eta.is_finite() => points.push(Point3::new(x, eta, z)),
                _ => return false,
            }
        }
    }
    let at = move |row: usize, col: usize| (row * (n + 1) + col) as u32;
    // Counter-clockwise seen from above (+Y).
    let indices = (0..n).flat_map(move |row| {
        (0..n).flat_map(move |col| {
            let (a, b, c, d) = (at(row, col), at(row, col + 1), at(row + 1, col), at(row + 1, col + 1));
            [a, c, b, b, c, d]
        })
    });
    push_entity(out, stamp, WORLD_FRAME, &format!("{name}/water"), false, &["triangles"], |out| {
        out.push_str(r#","triangles":["#);
        push_triangle_list(
            out,
            |out| push_points(out, points.into_iter()),
            |out| push_indices(out, indices),
            [0.0, 0.45, 0.65, 0.45],
        );
        out.push(']');
    });
    true
}

/// Heading, pitch and roll of a Y-up body whose length runs along its X axis:
/// `R = R_y(yaw) R_z(pitch) R_x(roll)`, rad. Pitch is positive bow (+X) up, roll positive
/// turning about +X (right-handed), yaw positive turning about +Y.
pub fn yaw_pitch_roll(rotation: &UnitQuaternion<f32>) -> (f32, f32, f32) {
    let r = rotation.to_rotation_matrix();
    let m = r.matrix();
    let pitch = m[(1, 0)].clamp(-1.0, 1.0).asin();
    let yaw = (-m[(2, 0)]).atan2(m[(0, 0)]);
    let roll = (-m[(1, 2)]).atan2(m[(1, 1)]);
    (yaw, pitch, roll)
}

fn wrench_json(w: &hull_core::Wrench<f32>) -> Value {
    json!({ "force": vector_json(&w.force), "torque": vector_json(&w.torque) })
}

fn breakdown_json(b: &ForceBreakdown<f32>) -> Value {
    Value::Object(b.iter().map(|(kind, w)| (kind.name().to_string(), wrench_json(&w))).collect())
}

/// The deepest point of the body below the water, m (zero when dry): the deepest corner of
/// the last update's pieces, or, for a body that keeps none (`keep_pieces` off), the deepest
/// hull vertex below the surface, which is the same point.
fn draft<S: WaterSurface<f32> + ?Sized>(body: &FloatingBody, pose: &Isometry3<f32>, water: &S, time: f32) -> f32 {
    if body.keep_pieces {
        return body.parts().iter().flat_map(|p| p.submerged()).flat_map(|t| t.depths).fold(0.0f32, f32::max);
    }
    let vertices = body.parts().iter().flat_map(|p| p.mesh().vertices());
    vertices.fold(0.0f32, |deepest, v| {
        let p = pose * v;
        // A vertex the water cannot answer for (outside a height field) is left out, as the
        // update would have skipped the body.
        water.elevation(p.x, p.z, time).map_or(deepest, |eta| deepest.max(eta - p.y))
    })
}

#[allow(clippy::too_many_arguments)]
fn stats_json(
    stamp: &Value,
    time: f64,
    name: &str,
    pose: &Isometry3<f32>,
    velocity: &Vector3<f32>,
    draft: f32,
    body: &FloatingBody,
) -> Value {
    let forces = body.forces();
    let (yaw, pitch, roll) = yaw_pitch_roll(&pose.rotation);
    let submerged: usize = body.parts().iter().map(|p| p.submerged().len()).sum();
    let status = match body.status() {
        Ok(()) => "ok".to_string(),
        Err(reason) => reason.to_string(),
    };
    let last: Option<&WaterForces<f32>> = body.parts().first().and_then(|p| p.last_forces());
    json!({
        "timestamp": stamp,
        "time": time,
        "body": name,
        "status": status,
        "position": vector_json(&pose.translation.vector),
        "center_of_mass": point_json(&forces.center_of_mass),
        "heave": short(pose.translation.vector.y),
        "roll": short(roll),
        "pitch": short(pitch),
        "yaw": short(yaw),
        "velocity": vector_json(velocity),
        "speed": short(velocity.norm()),
        "draft": short(draft),
        "wetted_area": short(forces.wetted_area),
        "hull_area": short(forces.hull_area),
        "waterline_length": short(forces.waterline_length),
        "submerged_triangles": submerged,
        "submerged_area_ratio": short(last.map_or(0.0, |f| f.submerged_area_ratio())),
        "force": vector_json(&forces.force),
        "torque": vector_json(&forces.torque),
        "propulsion": wrench_json(&forces.propulsion),
        "kinds": breakdown_json(&forces.breakdown),
    })
}

/// The JSON schemas of the recorded messages.
mod schema {
    use serde_json::{Value, json};

    fn number() -> Value {
        json!({ "type": "number" })
    }

    fn object(title: Option<&str>, fields: &[(&str, Value)]) -> Value {
        let properties: serde_json::Map<String, Value> =
            fields.iter().map(|(k, v)| ((*k).to_string(), v.clone())).collect();
        let required: Vec<&str> = fields.iter().map(|(k, _)| *k).collect();
        let mut o = json!({ "type": "object", "properties": properties, "required": required });
        if let Some(t) = title {
            o["title"] = json!(t);
        }
        o
    }

    fn array(items: Value) -> Value {
        json!({ "type": "array", "items": items })
    }

    fn time() -> Value {
        object(
            Some("time"),
            &[
                ("sec", json!({ "type": "integer", "minimum": 0 })),
                ("nsec", json!({ "type": "integer", "minimum": 0, "maximum": 999_999_999 })),
            ],
        )
    }

    fn duration() -> Value {
        object(
            Some("duration"),
            &[
                ("sec", json!({ "type": "integer" })),
                ("nsec", json!({ "type": "integer", "minimum": 0, "maximum": 999_999_999 })),
            ],
        )
    }

    fn vector3() -> Value {
        object(Some("foxglove.Vector3"), &[("x", number()), ("y", number()), ("z", number())])
    }

    fn quaternion() -> Value {
        object(Some("foxglove.Quaternion"), &[("x", number()), ("y", number()), ("z", number()), ("w", number())])
    }

    fn color() -> Value {
        object(Some("foxglove.Color"), &[("r", number()), ("g", number()), ("b", number()), ("a", number())])
    }

    fn pose() -> Value {
        object(Some("foxglove.Pose"), &[("position", vector3()), ("orientation", quaternion())])
    }

    fn indices() -> Value {
        array(json!({ "type": "integer", "minimum": 0 }))
    }

    /// `foxglove.FrameTransform`.
    pub(super) fn frame_transform() -> (&'static str, Value) {
        let mut s = object(
            Some("foxglove.FrameTransform"),
            &[
                ("timestamp", time()),
                ("parent_frame_id", json!({ "type": "string" })),
                ("child_frame_id", json!({ "type": "string" })),
                ("translation", vector3()),
                ("rotation", quaternion()),
            ],
        );
        s["description"] = json!("A transform between two reference frames in 3D space");
        ("foxglove.FrameTransform", s)
    }

    /// `foxglove.SceneUpdate`, with the arrow, line and triangle-list primitives hull
    /// writes (the other primitive lists are written empty).
    pub(super) fn scene_update() -> (&'static str, Value) {
        let arrow = object(
            Some("foxglove.ArrowPrimitive"),
            &[
                ("pose", pose()),
                ("shaft_length", number()),
                ("shaft_diameter", number()),
                ("head_length", number()),
                ("head_diameter", number()),
                ("color", color()),
            ],
        );
        let line = object(
            Some("foxglove.LinePrimitive"),
            &[
                // LINE_STRIP 0, LINE_LOOP 1, LINE_LIST 2.
                ("type", json!({ "type": "integer", "enum": [0, 1, 2] })),
                ("pose", pose()),
                ("thickness", json!({ "type": "number", "minimum": 0 })),
                ("scale_invariant", json!({ "type": "boolean" })),
                ("points", array(vector3())),
                ("color", color()),
                ("colors", array(color())),
                ("indices", indices()),
            ],
        );
        let triangles = object(
            Some("foxglove.TriangleListPrimitive"),
            &[
                ("pose", pose()),
                ("points", array(vector3())),
                ("color", color()),
                ("colors", array(color())),
                ("indices", indices()),
            ],
        );
        let any_list = json!({ "type": "array" });
        let entity = object(
            Some("foxglove.SceneEntity"),
            &[
                ("timestamp", time()),
                ("frame_id", json!({ "type": "string" })),
                ("id", json!({ "type": "string" })),
                ("lifetime", duration()),
                ("frame_locked", json!({ "type": "boolean" })),
                (
                    "metadata",
                    array(object(None, &[("key", json!({"type": "string"})), ("value", json!({"type": "string"}))])),
                ),
                ("arrows", array(arrow)),
                ("cubes", any_list.clone()),
                ("spheres", any_list.clone()),
                ("cylinders", any_list.clone()),
                ("lines", array(line)),
                ("triangles", array(triangles)),
                ("texts", any_list.clone()),
                ("models", any_list),
            ],
        );
        let deletion = object(
            Some("foxglove.SceneEntityDeletion"),
            &[
                ("timestamp", time()),
                ("type", json!({ "type": "integer", "enum": [0, 1] })),
                ("id", json!({ "type": "string" })),
            ],
        );
        let mut s =
            object(Some("foxglove.SceneUpdate"), &[("deletions", array(deletion)), ("entities", array(entity))]);
        s["description"] = json!("An update to the entities displayed in a 3D scene");
        ("foxglove.SceneUpdate", s)
    }

    /// `hull.BodyStats`: one body's state and forces at a recorded step.
    pub(super) fn body_stats() -> (&'static str, Value) {
        let wrench = object(None, &[("force", vector3()), ("torque", vector3())]);
        let kinds: Vec<_> = hull_core::ForceKind::ALL.iter().map(|k| (k.name(), wrench.clone())).collect();
        let kinds = object(None, &kinds);
        let described = |kind: &str, text: &str| json!({ "type": kind, "description": text });
        let mut s = object(
            Some("hull.BodyStats"),
            &[
                ("timestamp", time()),
                ("time", described("number", "simulation time, s")),
                ("body", json!({ "type": "string" })),
                ("status", described("string", "\"ok\", or why the last update skipped the body")),
                ("position", vector3()),
                ("center_of_mass", vector3()),
                ("heave", described("number", "height of the body origin, world Y, m")),
                ("roll", described("number", "rotation about the body's X axis, rad (R = Ry(yaw) Rz(pitch) Rx(roll))")),
                ("pitch", described("number", "bow (+X) up, rad")),
                ("yaw", described("number", "heading about world Y, rad")),
                ("velocity", vector3()),
                ("speed", described("number", "m/s")),
                ("draft", described("number", "deepest submerged point below the surface, m")),
                ("wetted_area", described("number", "m²")),
                ("hull_area", described("number", "m²")),
                ("waterline_length", described("number", "m")),
                (
                    "submerged_triangles",
                    json!({ "type": "integer", "minimum": 0, "description": "submerged pieces of the last update; 0 for a body that keeps no pieces (FloatingBody::keep_pieces off)" }),
                ),
                ("submerged_area_ratio", described("number", "wetted / hull area of the first hull")),
                ("force", vector3()),
                ("torque", vector3()),
                ("propulsion", wrench),
                ("kinds", kinds),
            ],
        );
        s["description"] = json!("A floating body's state and water forces (world frame, Y up, SI units)");
        ("hull.BodyStats", s)
    }
}
