//! Recording runs for [Foxglove](https://foxglove.dev), through Foxglove's SDK (the
//! `foxglove` crate): to [MCAP](https://mcap.dev) files (feature `mcap`), and live to the
//! Foxglove app over a WebSocket (feature `live`, [`LiveServer`]).
//!
//! A [`Recorder`] logs, at every n-th call of [`Recorder::record`]:
//!
//! | topic | schema | what |
//! | --- | --- | --- |
//! | `/tf` | `foxglove.FrameTransforms` | each body's pose (`world` → body name), and `map` → `world` |
//! | `/hull/mesh` | `foxglove.SceneUpdate` | each hull mesh, once per body, in the body's frame |
//! | `/hull/wetted` | `foxglove.SceneUpdate` | the submerged triangles and the waterline, world frame |
//! | `/hull/forces` | `foxglove.SceneUpdate` | force arrows at the centre of mass: total and per kind |
//! | `/water/surface` | `foxglove.SceneUpdate` | a patch of the water surface around each body |
//! | `/stats/<body>` | `bodystats.BodyStats` | [`BodyStats`]: time, pose angles, speed, draft, areas, forces |
//!
//! Every message is protobuf, with the SDK's well-known Foxglove schemas and, for the
//! statistics, a schema the SDK derives from [`BodyStats`]; each channel carries its schema
//! (a `FileDescriptorSet`), so any protobuf reader decodes the file. Every message's
//! `timestamp` and its log time are the simulation time (nanoseconds from `t = 0`).
//!
//! The heavy topics have rates of their own ([`TopicRates`]): the transforms and the
//! statistics go out at every recorded step, the wetted triangles, the arrows and the water
//! patch at every n-th.
//!
//! ## Frames
//!
//! The simulation is Y up; Foxglove's 3D panel is Z up. The recorder publishes `world` (the
//! simulation frame) as a child of `map` rotated by +90° about X, so that with `map` as the
//! display frame the water is horizontal and boats float upright. Positions inside the
//! messages are in the simulation's `world` frame.
//!
//! ## Size and cost
//!
//! BENCHMARKS.md measures both. The wetted triangles dominate for large hulls: a protobuf
//! `Point3` of three doubles (29 bytes) per point, each written once and indexed by the
//! triangles (4 bytes an index): the hull's vertices under water, and the points the
//! waterline cuts; then the water patch.
//!
//! Chunks are uncompressed by default ([`Compression`]): compressing costs more than
//! everything else the recorder does (LZ4 runs at about 600 MB/s, on 70 kB a step for ten
//! boats), and a file can be compressed after the run (`mcap compress`, or
//! [`Compression::Lz4`] / [`Compression::Zstd`] here, for files 2.4× and 3.8× smaller).
//!
//! ## Finishing
//!
//! [`Recorder::finish`] writes the MCAP summary and returns the writer. A recorder dropped
//! without it (an early `return`, `?`, a panic that unwinds) finishes the file in its `Drop`,
//! so a run that stops early still leaves a file the readers accept; a process killed
//! mid-run leaves one readable up to its last complete chunk.

use std::collections::BTreeMap;
use std::fmt;
use std::fs::File;
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::marker::PhantomData;
use std::path::Path;
use std::sync::{Arc, Mutex, PoisonError};

use foxglove::messages::FrameTransforms;
use foxglove::{
    Context, Encode, FoxgloveError, McapCompression, McapWriteOptions, McapWriterHandle, PartialMetadata, RawChannel,
    SinkId,
};
use hull_core::nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use hull_core::water::WaterSurface;
use rapier3d::dynamics::RigidBodySet;

use crate::convert;
use crate::floating::{FloatingBody, FloatingBodyHandle, FloatingBodySet};

#[cfg(feature = "live")]
mod live;
mod messages;
mod wire;

#[cfg(feature = "live")]
pub use live::{LiveOptions, LiveServer};
pub use messages::{BodyStats, ForceKinds, Vec3, WrenchStats};

/// The water patch drawn around each body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterPatch {
    /// Half the side of the square patch, m, centred under the body's centre of mass.
    pub half_extent: f32,
    /// Cells per side (≥ 1): `(cells + 1)²` sampled points.
    pub cells: u32,
}

impl Default for WaterPatch {
    /// 20 m × 20 m in 12 × 12 cells (1.7 m: a sea's shortest waves of note are several times
    /// longer; each sample is a query of every wave component).
    fn default() -> Self {
        Self { half_extent: 10.0, cells: 12 }
    }
}

/// What a [`Recorder`] writes and how.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecordOptions {
    /// Record at every `every`-th call of [`Recorder::record`] (the first call always
    /// records). 1 records every step.
    pub every: u32,
    /// How the file's chunks are compressed: not at all by default (the cheapest to write).
    pub compression: Compression,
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
/// and the wetted triangles are most of a recording's bytes and of its cost (BENCHMARKS.md);
/// a viewer seldom needs them at the simulation's rate. By default they go into every 6th
/// recorded step (10 Hz of a 60 Hz run), the force arrows into every 2nd (30 Hz);
/// [`TopicRates::ALL`] writes every topic at every recorded step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TopicRates {
    /// [`topics::WETTED`], the submerged triangles.
    pub wetted: u32,
    /// [`topics::FORCES`], the force arrows.
    pub forces: u32,
    /// [`topics::WATER`], the water patch around each body.
    pub water: u32,
}

impl TopicRates {
    /// Every topic at every recorded step.
    pub const ALL: Self = Self { wetted: 1, forces: 1, water: 1 };
}

impl Default for TopicRates {
    /// The wetted triangles and the water patch every 6th recorded step, the arrows every 2nd.
    fn default() -> Self {
        Self { wetted: 6, forces: 2, water: 6 }
    }
}

impl Default for RecordOptions {
    fn default() -> Self {
        Self {
            every: 1,
            compression: Compression::None,
            water_patch: Some(WaterPatch::default()),
            arrow_scale: None,
            rates: TopicRates::default(),
        }
    }
}

/// The compression of a recording's chunks (the Foxglove app reads all three). The
/// figures are BENCHMARKS.md's, ten boats in a sea at the default rates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Compression {
    /// None (the default): the largest files (7.2 kB per body and step), no compression
    /// work (1.12× the run without recording).
    #[default]
    None,
    /// LZ4: files 2.4× smaller, at 1.32× the run.
    Lz4,
    /// zstd: the smallest files, 3.8× smaller, at 1.41× the run.
    Zstd,
}

/// A recording that could not be written.
#[derive(Debug)]
#[non_exhaustive]
pub enum RecordError {
    /// The file could not be created or written.
    Io(io::Error),
    /// Foxglove's SDK failed: its MCAP writer, or (feature `live`) its server.
    Foxglove(FoxgloveError),
    /// An option is out of range.
    InvalidOption {
        /// The option.
        name: &'static str,
        /// What it must be.
        reason: &'static str,
    },
    /// The time passed to [`Recorder::record`] is negative or not finite, s.
    InvalidTime(f64),
    /// The live server already has a recorder: finish or drop it before starting another.
    LiveServerBusy,
    /// A message could not be encoded (a bug: encoding into memory does not fail).
    Encode(String),
}

impl fmt::Display for RecordError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io(e) => write!(f, "recording: {e}"),
            Self::Foxglove(e) => write!(f, "recording: Foxglove SDK: {e}"),
            Self::InvalidOption { name, reason } => write!(f, "recording option `{name}` {reason}"),
            Self::InvalidTime(t) => write!(f, "recording time {t} s is negative or not finite"),
            Self::Encode(e) => write!(f, "recording: a message could not be encoded: {e}"),
            Self::LiveServerBusy => f.write_str(
                "the live server already streams a recorder: finish or drop that recorder before starting another",
            ),
        }
    }
}

impl std::error::Error for RecordError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io(e) => Some(e),
            Self::Foxglove(e) => Some(e),
            _ => None,
        }
    }
}

impl From<io::Error> for RecordError {
    fn from(e: io::Error) -> Self {
        Self::Io(e)
    }
}

impl From<FoxgloveError> for RecordError {
    fn from(e: FoxgloveError) -> Self {
        match e {
            FoxgloveError::IoError(e) => Self::Io(e),
            e => Self::Foxglove(e),
        }
    }
}

/// The topics every recording has.
pub mod topics {
    /// `foxglove.FrameTransforms`: body poses, and `map` → `world`.
    pub const TRANSFORMS: &str = "/tf";
    /// `foxglove.SceneUpdate`: hull meshes (once per body).
    pub const MESH: &str = "/hull/mesh";
    /// `foxglove.SceneUpdate`: submerged triangles and waterline.
    pub const WETTED: &str = "/hull/wetted";
    /// `foxglove.SceneUpdate`: force arrows.
    pub const FORCES: &str = "/hull/forces";
    /// `foxglove.SceneUpdate`: the water patch.
    pub const WATER: &str = "/water/surface";
    /// Prefix of the per-body [`BodyStats`](super::BodyStats) topics: `/stats/<body name>`.
    pub const STATS_PREFIX: &str = "/stats/";
}

/// The display frame (Z up), the simulation frame (Y up) under it.
pub const ROOT_FRAME: &str = "map";
/// The simulation's world frame.
pub const WORLD_FRAME: &str = "world";

/// The writer under the SDK's MCAP sink. The SDK logs a failed write and carries on (a
/// live game must not stop for a full disk); the recorder reports it instead, from the
/// next [`Recorder::record`] or [`Recorder::finish`]: the first error is kept here.
struct Latched<W> {
    inner: W,
    error: Arc<Mutex<Option<io::Error>>>,
}

impl<W> Latched<W> {
    fn keep<T>(&self, result: io::Result<T>) -> io::Result<T> {
        if let Err(e) = &result {
            let mut slot = self.error.lock().unwrap_or_else(PoisonError::into_inner);
            if slot.is_none() {
                *slot = Some(io::Error::new(e.kind(), e.to_string()));
            }
        }
        result
    }
}

impl<W: Write> Write for Latched<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let r = self.inner.write(buf);
        self.keep(r)
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        let r = self.inner.write_all(buf);
        self.keep(r)
    }
    fn flush(&mut self) -> io::Result<()> {
        let r = self.inner.flush();
        self.keep(r)
    }
}

impl<W: Seek> Seek for Latched<W> {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        let r = self.inner.seek(pos);
        self.keep(r)
    }
}

/// An SDK channel of messages `T` (its schema and encoding), logged from the recorder's own
/// buffer: the SDK's typed `Channel::log` encodes into a fresh 256 KiB stack buffer per
/// message, which cost about as much as encoding a statistics message itself.
struct Typed<T> {
    raw: Arc<RawChannel>,
    message: PhantomData<fn(&T)>,
}

impl<T: Encode> Typed<T> {
    fn new(context: &Arc<Context>, topic: impl Into<String>) -> Self {
        Self { raw: context.channel_builder(topic).build::<T>().into_inner(), message: PhantomData }
    }

    /// Whether any sink takes this channel (a live server with no viewer takes none).
    fn wanted(&self) -> bool {
        self.raw.has_sinks()
    }

    /// Encodes `message` into `buffer` and logs it at `nanos` to every sink, or to `sink`.
    fn log(&self, message: &T, nanos: u64, buffer: &mut Vec<u8>, sink: Option<SinkId>) -> Result<(), RecordError> {
        if !self.raw.has_sinks() {
            return Ok(());
        }
        buffer.clear();
        message.encode(buffer).map_err(|e| RecordError::Encode(e.to_string()))?;
        self.raw.log_with_meta_to_sink(buffer, PartialMetadata::with_log_time(nanos), sink);
        Ok(())
    }

    fn close(&self) {
        self.raw.close();
    }
}

/// The channels of one recorder, in its context.
struct Channels {
    transforms: Typed<FrameTransforms>,
    mesh: Typed<wire::Update>,
    wetted: Typed<wire::Update>,
    forces: Typed<wire::Update>,
    water: Typed<wire::Update>,
}

impl Channels {
    fn new(context: &Arc<Context>) -> Self {
        Self {
            transforms: Typed::new(context, topics::TRANSFORMS),
            mesh: Typed::new(context, topics::MESH),
            wetted: Typed::new(context, topics::WETTED),
            forces: Typed::new(context, topics::FORCES),
            water: Typed::new(context, topics::WATER),
        }
    }

    fn close(&self) {
        self.transforms.close();
        self.mesh.close();
        self.wetted.close();
        self.forces.close();
        self.water.close();
    }
}

/// Writes a run to MCAP, streams it live, or both. See the [module docs](self).
pub struct Recorder<W: Write + Seek + Send + 'static> {
    context: Arc<Context>,
    file: Option<McapWriterHandle<Latched<W>>>,
    /// The writer of a recorder that writes no file (`io::Empty`, for a live-only one).
    unused: Option<W>,
    io_error: Arc<Mutex<Option<io::Error>>>,
    #[cfg(feature = "live")]
    live: Option<live::Link>,
    channels: Channels,
    options: RecordOptions,
    transforms: FrameTransforms,
    meshes: messages::Scene,
    /// Every body's mesh entity, for a live viewer that subscribes late.
    #[cfg(feature = "live")]
    all_meshes: wire::Update,
    wetted: messages::Scene,
    forces: messages::Scene,
    water: messages::Scene,
    bodies: BTreeMap<FloatingBodyHandle, BodyChannel>,
    names: BTreeMap<FloatingBodyHandle, String>,
    calls: u64,
    recorded: u64,
    /// Where each message is encoded (reused).
    buffer: Vec<u8>,
}

/// Per body: its name, stats channel and arrow scale.
struct BodyChannel {
    name: String,
    stats: Typed<messages::StatsWire>,
    arrow_scale: f32,
    /// Its stats message (its `body` set once, to `name`), refilled in place each step.
    message: messages::StatsWire,
}

impl Recorder<BufWriter<File>> {
    /// Creates (or truncates) the file at `path` and starts a recording.
    pub fn create(path: impl AsRef<Path>, options: RecordOptions) -> Result<Self, RecordError> {
        Self::new(BufWriter::new(File::create(path)?), options)
    }
}

#[cfg(feature = "live")]
impl Recorder<io::Empty> {
    /// Streams to `server`, writing no file (feature `live`).
    pub fn live(server: &LiveServer, options: RecordOptions) -> Result<Self, RecordError> {
        let link = server.link()?;
        let mut recorder = Self::start(io::empty(), false, options, link.context())?;
        recorder.live = Some(link);
        Ok(recorder)
    }
}

impl<W: Write + Seek + Send + 'static> Recorder<W> {
    /// Starts a recording into `writer`.
    pub fn new(writer: W, options: RecordOptions) -> Result<Self, RecordError> {
        Self::start(writer, true, options, Context::new())
    }

    /// Starts a recording into `writer` that also streams to `server` (feature `live`).
    #[cfg(feature = "live")]
    pub fn with_live(writer: W, options: RecordOptions, server: &LiveServer) -> Result<Self, RecordError> {
        let link = server.link()?;
        let mut recorder = Self::start(writer, true, options, link.context())?;
        recorder.live = Some(link);
        Ok(recorder)
    }

    fn start(writer: W, to_file: bool, options: RecordOptions, context: Arc<Context>) -> Result<Self, RecordError> {
        check(&options)?;
        let io_error = Arc::new(Mutex::new(None));
        let (file, unused) = if to_file {
            let compression = match options.compression {
                Compression::None => None,
                Compression::Lz4 => Some(McapCompression::Lz4),
                Compression::Zstd => Some(McapCompression::Zstd),
            };
            // Single-threaded compression: a recorder must not start threads in a game, and
            // the file's bytes then depend only on what was recorded.
            let mcap = McapWriteOptions::new().compression(compression).compression_threads(0).profile("");
            let latched = Latched { inner: writer, error: Arc::clone(&io_error) };
            (Some(context.mcap_writer_with_options(mcap).create(latched)?), None)
        } else {
            (None, Some(writer))
        };
        let channels = Channels::new(&context);
        Ok(Self {
            context,
            file,
            unused,
            io_error,
            #[cfg(feature = "live")]
            live: None,
            channels,
            options,
            transforms: FrameTransforms::default(),
            meshes: messages::Scene::default(),
            #[cfg(feature = "live")]
            all_meshes: wire::Update::default(),
            wetted: messages::Scene::default(),
            forces: messages::Scene::default(),
            water: messages::Scene::default(),
            bodies: BTreeMap::new(),
            names: BTreeMap::new(),
            calls: 0,
            recorded: 0,
            buffer: Vec::new(),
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
        if !(time.is_finite() && time >= 0.0) {
            return Err(RecordError::InvalidTime(time));
        }
        let call = self.calls;
        self.calls += 1;
        if !call.is_multiple_of(u64::from(self.options.every)) {
            return Ok(false);
        }
        let nanos = (time * 1e9).round() as u64;
        let due = |n: u32| self.recorded.is_multiple_of(u64::from(n));
        let rates = self.options.rates;
        // A topic no sink takes (a live view with no viewer subscribed) is not built at all.
        let c = &self.channels;
        let (with_wetted, with_forces) =
            (due(rates.wetted) && c.wetted.wanted(), due(rates.forces) && c.forces.wanted());
        let with_water = self.options.water_patch.filter(|_| due(rates.water) && c.water.wanted());
        // Y up under Z up: +90° about X takes the simulation's Y axis to the display's Z. It
        // goes with every step's transforms, so that a live viewer joining late has it.
        let root = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f32::consts::FRAC_PI_2),
        );
        // Refilled in place (the bodies' names keep their storage), cut to this step's at the end.
        messages::set_transform(&mut self.transforms.transforms, 0, nanos, ROOT_FRAME, WORLD_FRAME, &root);
        let mut written = 1;
        self.meshes.begin();
        self.wetted.begin();
        self.forces.begin();
        self.water.begin();
        for (handle, body) in floating.iter() {
            let Some(rigid) = bodies.get(body.body()) else { continue };
            let pose = convert::isometry(rigid.position());
            let velocity = convert::vector(rigid.linvel());
            if !self.bodies.contains_key(&handle) {
                let name = self.names.get(&handle).cloned().unwrap_or_else(|| format!("body_{}", handle.index()));
                let topic = format!("{}{name}", topics::STATS_PREFIX);
                let stats = Typed::new(&self.context, topic);
                let arrow_scale = self.options.arrow_scale.unwrap_or_else(|| automatic_arrow_scale(body, floating));
                messages::mesh(&mut self.meshes, nanos, &name, body);
                let message = messages::StatsWire(BodyStats { body: name.clone(), ..BodyStats::default() });
                self.bodies.insert(handle, BodyChannel { name, stats, arrow_scale, message });
            }
            let channel = self.bodies.get_mut(&handle).expect("inserted above");
            let name = channel.name.as_str();
            messages::set_transform(&mut self.transforms.transforms, written, nanos, WORLD_FRAME, name, &pose);
            written += 1;
            if with_wetted {
                messages::wetted(&mut self.wetted, nanos, name, body);
            }
            if with_forces {
                messages::forces(&mut self.forces, nanos, name, body, channel.arrow_scale);
            }
            if let Some(patch) = with_water {
                messages::water(&mut self.water, nanos, name, body.center_of_mass(), patch, water, time as f32);
            }
            let draft = draft(body, &pose, water, time as f32);
            fill_stats(&mut channel.message.0, nanos, time, &pose, &velocity, draft, body);
            channel.stats.log(&channel.message, nanos, &mut self.buffer, None)?;
        }
        self.transforms.transforms.truncate(written);
        let meshes = self.meshes.finish();
        if !meshes.entities.is_empty() {
            self.channels.mesh.log(meshes, nanos, &mut self.buffer, None)?;
            #[cfg(feature = "live")]
            if self.live.is_some() {
                self.all_meshes.entities.extend(meshes.entities.iter().cloned());
            }
        }
        self.channels.transforms.log(&self.transforms, nanos, &mut self.buffer, None)?;
        if with_wetted {
            self.channels.wetted.log(self.wetted.finish(), nanos, &mut self.buffer, None)?;
        }
        if with_forces {
            self.channels.forces.log(self.forces.finish(), nanos, &mut self.buffer, None)?;
        }
        if with_water.is_some() {
            self.channels.water.log(self.water.finish(), nanos, &mut self.buffer, None)?;
        }
        #[cfg(feature = "live")]
        if let Some(link) = &self.live {
            for sink in link.after_step(nanos) {
                self.channels.mesh.log(&self.all_meshes, nanos, &mut self.buffer, Some(sink))?;
            }
        }
        self.recorded += 1;
        self.check_io()?;
        Ok(true)
    }

    /// The first write error the SDK's sink met, if any.
    fn check_io(&self) -> Result<(), RecordError> {
        match self.io_error.lock().unwrap_or_else(PoisonError::into_inner).take() {
            Some(e) => Err(RecordError::Io(e)),
            None => Ok(()),
        }
    }

    /// Writes the MCAP summary and returns the underlying writer, flushed (`io::Empty` for
    /// a recorder that only streams live).
    pub fn finish(mut self) -> Result<W, RecordError> {
        self.channels.close();
        let inner = match (self.file.take(), self.unused.take()) {
            (Some(file), _) => {
                let mut latched = file.close()?;
                latched.flush()?;
                latched.inner
            }
            (None, Some(unused)) => unused,
            (None, None) => unreachable!("a recorder holds its writer until it finishes"),
        };
        self.check_io()?;
        Ok(inner)
    }
}

impl<W: Write + Seek + Send + 'static> Drop for Recorder<W> {
    fn drop(&mut self) {
        // The error paths end here: the handle's own drop finishes the file so that readers
        // accept it; nothing can be reported from a drop (`finish` reports errors). Closing
        // the channels takes them off a live server, for the next recorder.
        self.channels.close();
        for body in self.bodies.values() {
            body.stats.close();
        }
        if let Some(file) = self.file.take() {
            let _ = file.close();
        }
    }
}

impl<W: Write + Seek + Send + 'static> fmt::Debug for Recorder<W> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Recorder")
            .field("options", &self.options)
            .field("recorded", &self.recorded)
            .field("file", &self.file.is_some())
            .finish_non_exhaustive()
    }
}

/// Checks the options before anything is created.
fn check(options: &RecordOptions) -> Result<(), RecordError> {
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
    Ok(())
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

/// The deepest point of the body below the water, m (zero when dry). In waves, the last
/// update's vertex heights give it (the pass computed one per vertex, at the pose it used):
/// no query. In still water (where the pass needs no height per vertex) or after an update
/// that skipped the body, the deepest hull vertex below the surface at `pose`.
fn draft<S: WaterSurface<f32> + ?Sized>(body: &FloatingBody, pose: &Isometry3<f32>, water: &S, time: f32) -> f32 {
    let parts = body.parts();
    let computed = |p: &crate::floating::HullPart| p.scratch().heights().len() == p.mesh().vertices().len();
    if water.uniform_elevation().is_none() && body.status().is_ok() && parts.iter().all(computed) {
        let heights = parts.iter().flat_map(|p| p.scratch().heights());
        return heights.fold(0.0f32, |deepest, &h| deepest.max(-h));
    }
    let vertices = parts.iter().flat_map(|p| p.mesh().vertices());
    vertices.fold(0.0f32, |deepest, v| {
        let p = pose * v;
        // A vertex the water cannot answer for (outside a height field) is left out, as the
        // update would have skipped the body.
        water.elevation(p.x, p.z, time).map_or(deepest, |eta| deepest.max(eta - p.y))
    })
}

/// One body's [`BodyStats`] into `out`, in place: its name stays, its status keeps its
/// storage.
fn fill_stats(
    out: &mut BodyStats,
    nanos: u64,
    time: f64,
    pose: &Isometry3<f32>,
    velocity: &Vector3<f32>,
    draft: f32,
    body: &FloatingBody,
) {
    let forces = body.forces();
    let (yaw, pitch, roll) = yaw_pitch_roll(&pose.rotation);
    let submerged: usize = body.parts().iter().map(|p| p.submerged().len()).sum();
    let mut status = std::mem::take(&mut out.status);
    status.clear();
    match body.status() {
        Ok(()) => status.push_str("ok"),
        // Writing into a `String` cannot fail.
        Err(reason) => drop(fmt::Write::write_fmt(&mut status, format_args!("{reason}"))),
    }
    let ratio = body.parts().first().and_then(|p| p.last_forces()).map_or(0.0, |f| f.submerged_area_ratio());
    *out = BodyStats {
        timestamp: messages::timestamp(nanos),
        time,
        body: std::mem::take(&mut out.body),
        status,
        position: Vec3::from(&pose.translation.vector),
        center_of_mass: Vec3::from(&forces.center_of_mass.coords),
        heave: pose.translation.vector.y,
        roll,
        pitch,
        yaw,
        velocity: Vec3::from(velocity),
        speed: velocity.norm(),
        draft,
        wetted_area: forces.wetted_area,
        hull_area: forces.hull_area,
        waterline_length: forces.waterline_length,
        submerged_triangles: u32::try_from(submerged).unwrap_or(u32::MAX),
        submerged_area_ratio: ratio,
        force: Vec3::from(&forces.force),
        torque: Vec3::from(&forces.torque),
        propulsion: WrenchStats::from(&forces.propulsion),
        kinds: ForceKinds::from(&forces.breakdown),
    };
}
