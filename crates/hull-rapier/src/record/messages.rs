//! The recorded messages: Foxglove's well-known protobuf schemas, filled from the simulation,
//! and hull's own [`BodyStats`].
//!
//! The scene updates are hull's own encoding of the SDK's schema ([`super::wire`]); the
//! builders reuse the vectors of the last message of their topic: a recording of a large
//! hull sends thousands of points per step, and the points of one step are the capacity of
//! the next.

use foxglove::Schema;
use foxglove::bytes::BufMut;
use foxglove::messages::{FrameTransform, Quaternion, Timestamp, Vector3 as FgVector3};
use hull_core::nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use hull_core::water::{QUERY_LANES, WaterSurface};
use hull_core::{ForceBreakdown, ForceKind, Wrench};
use rustc_hash::FxHashMap;

use super::wire::{Arrow, Entity, Segments, Triangles, Update, WirePose, put_varint, varint_len};
use super::{WORLD_FRAME, WaterPatch};
use crate::floating::FloatingBody;

/// A simulation time in nanoseconds as a protobuf timestamp (`sec`, `nsec`).
pub(super) fn timestamp(nanos: u64) -> Timestamp {
    // `u32` seconds reach past 136 years of simulated time; beyond, the stamp saturates
    // (the log time, a `u64` of nanoseconds, does not).
    let sec = u32::try_from(nanos / 1_000_000_000).unwrap_or(u32::MAX);
    Timestamp::new(sec, (nanos % 1_000_000_000) as u32)
}

pub(super) fn vector(v: &Vector3<f32>) -> FgVector3 {
    FgVector3 { x: f64::from(v.x), y: f64::from(v.y), z: f64::from(v.z) }
}

pub(super) fn quaternion(q: &UnitQuaternion<f32>) -> Quaternion {
    Quaternion { x: f64::from(q.i), y: f64::from(q.j), z: f64::from(q.k), w: f64::from(q.w) }
}

/// Sets entry `k` of `list` (added if `list` is shorter) to the transform `parent → child`,
/// in place: its names keep their storage, so that a step's transforms allocate nothing once
/// written.
pub(super) fn set_transform(
    list: &mut Vec<FrameTransform>,
    k: usize,
    nanos: u64,
    parent: &str,
    child: &str,
    pose: &Isometry3<f32>,
) {
    if list.len() <= k {
        list.resize_with(k + 1, FrameTransform::default);
    }
    let out = &mut list[k];
    out.timestamp = Some(timestamp(nanos));
    parent.clone_into(&mut out.parent_frame_id);
    child.clone_into(&mut out.child_frame_id);
    out.translation = Some(vector(&pose.translation.vector));
    out.rotation = Some(quaternion(&pose.rotation));
}

/// Sets `out` to `name/suffix` in place (no allocation when it already is, or has room).
pub(super) fn set_entity_id(out: &mut String, name: &str, suffix: &str) {
    let same = out.len() == name.len() + 1 + suffix.len()
        && out.starts_with(name)
        && out[name.len()..].starts_with('/')
        && out.ends_with(suffix);
    if !same {
        out.clear();
        out.push_str(name);
        out.push('/');
        out.push_str(suffix);
    }
}

/// The messages of one topic. Entity `k` of a step is the same body's as the last step's
/// (bodies are recorded in the set's order), so its vectors are refilled in place.
#[derive(Default)]
pub(super) struct Scene {
    pub(super) update: Update,
    /// Entities written this step.
    len: usize,
    /// The water patch's sample points and heights (reused).
    grid: Samples,
    /// Per hull vertex, its point in the wetted triangle list (`u32::MAX`: not yet).
    slots: Vec<u32>,
    /// The points written so far by their bits, for the points that are no hull vertex.
    shared: FxHashMap<[u32; 3], u32>,
}

/// Points and the water's heights under them.
#[derive(Default)]
struct Samples {
    points: Vec<Point3<f32>>,
    heights: Vec<f32>,
}

impl Scene {
    /// Starts a step's message.
    pub(super) fn begin(&mut self) {
        self.len = 0;
    }

    /// The next entity, reset to the id `name/suffix` in `frame` at `nanos`, its primitives
    /// emptied but keeping their capacity (and its strings theirs).
    fn next(&mut self, nanos: u64, frame: &str, (name, suffix): (&str, &str)) -> &mut Entity {
        let k = self.len;
        self.len += 1;
        if self.update.entities.len() <= k {
            self.update.entities.push(Entity::default());
        }
        let e = &mut self.update.entities[k];
        e.nanos = nanos;
        if e.frame_id != frame {
            frame.clone_into(&mut e.frame_id);
        }
        set_entity_id(&mut e.id, name, suffix);
        // Entities in a body's frame move with it between messages.
        e.frame_locked = frame != WORLD_FRAME;
        e.arrows.clear();
        e
    }

    /// The step's message (entities beyond this step's cut off).
    pub(super) fn finish(&mut self) -> &Update {
        self.update.entities.truncate(self.len);
        &self.update
    }
}

/// The entity's triangle list, emptied, of one colour.
fn triangle_list(e: &mut Entity, color: [f32; 4]) -> &mut Triangles {
    let t = e.triangles.get_or_insert_with(Triangles::default);
    t.points.clear();
    t.indices.clear();
    t.color = color;
    t
}

fn xyz(p: &Point3<f32>) -> [f32; 3] {
    [p.x, p.y, p.z]
}

/// The hull mesh of one body, in the body's frame (locked to it).
pub(super) fn mesh(scene: &mut Scene, nanos: u64, name: &str, body: &FloatingBody) {
    let t = triangle_list(scene.next(nanos, name, (name, "hull")), [0.75, 0.75, 0.72, 0.35]);
    let mut base = 0u32;
    for part in body.parts() {
        t.points.extend(part.mesh().vertices().iter().map(xyz));
        t.indices.extend(part.mesh().triangles().iter().flatten().map(|i| base + i));
        base += part.mesh().vertices().len() as u32;
    }
}

/// The submerged triangles and the waterline (a line list), world frame.
///
/// Each point is written once and the triangles and segments index it, about a third of
/// the bytes of three corners each. The triangles submerged whole share the hull's
/// vertices, found by vertex index. The pieces cut at the waterline share their points by
/// value: a waterline point is computed from its edge's two vertices alone, so the two
/// triangles of the edge (and the two pieces of a cut quadrilateral) have it bit for bit.
pub(super) fn wetted(scene: &mut Scene, nanos: u64, name: &str, body: &FloatingBody) {
    let g = body.forces().center_of_mass;
    let vertices: usize = body.parts().iter().map(|p| p.mesh().vertices().len()).sum();
    let (mut slots, mut shared) = (std::mem::take(&mut scene.slots), std::mem::take(&mut scene.shared));
    slots.clear();
    slots.resize(vertices, u32::MAX);
    shared.clear();
    let e = scene.next(nanos, WORLD_FRAME, (name, "wetted"));
    let t = triangle_list(e, [0.1, 0.35, 0.9, 0.7]);
    let mut base = 0usize;
    for part in body.parts() {
        let triangles = part.mesh().triangles();
        for piece in part.submerged().iter() {
            let whole = piece.depths.iter().all(|&d| d > 0.0);
            for (k, c) in piece.points.iter().enumerate() {
                let world = [g.x + c.x, g.y + c.y, g.z + c.z];
                let next = t.points.len() as u32;
                let at = if whole {
                    let slot = &mut slots[base + triangles[piece.source as usize][k] as usize];
                    if *slot == u32::MAX {
                        *slot = next;
                    }
                    *slot
                } else {
                    *shared.entry(world.map(f32::to_bits)).or_insert(next)
                };
                if at == next {
                    t.points.push(world);
                }
                t.indices.push(at);
            }
        }
        base += part.mesh().vertices().len();
    }
    // Each pair of indices is one waterline segment; neighbouring segments share their end.
    let line = e.segments.get_or_insert_with(Segments::default);
    line.points.clear();
    line.indices.clear();
    shared.clear();
    for p in body.waterline_ws().flatten() {
        let (world, next) = (xyz(&p), line.points.len() as u32);
        let at = *shared.entry(world.map(f32::to_bits)).or_insert(next);
        if at == next {
            line.points.push(world);
        }
        line.indices.push(at);
    }
    line.thickness = 3.0;
    line.color = [1.0, 0.2, 0.1, 1.0];
    (scene.slots, scene.shared) = (slots, shared);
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

/// Force arrows at the centre of mass, `scale` m/N: each kind, the propulsion and the total.
pub(super) fn forces(scene: &mut Scene, nanos: u64, name: &str, body: &FloatingBody, scale: f32) {
    let e = scene.next(nanos, WORLD_FRAME, (name, "forces"));
    let forces = body.forces();
    let g = forces.center_of_mass;
    let kinds = forces.breakdown.iter().map(|(kind, w)| (w.force, kind_color(kind)));
    let all = kinds.chain([(forces.propulsion.force, PROPULSION_COLOR), (forces.force, TOTAL_COLOR)]);
    for (force, [r, gr, b]) in all {
        let length = force.norm() * scale;
        if !(length.is_finite() && length > 1e-4) {
            continue;
        }
        // The arrow points along +x of its pose: rotate +x onto the force.
        let q = UnitQuaternion::rotation_between(&Vector3::x(), &force)
            .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f32::consts::PI));
        let head = (0.2 * length).min(0.5);
        e.arrows.push(Arrow {
            pose: WirePose { position: xyz(&g), orientation: [q.i, q.j, q.k, q.w] },
            shaft_length: (length - head).max(0.0),
            shaft_diameter: head * 0.25,
            head_length: head,
            head_diameter: head * 0.6,
            color: [r, gr, b, 0.9],
        });
    }
}

/// The surface over a square around the centre of mass, or nothing where the water cannot
/// answer there (outside a height field, say).
#[allow(clippy::too_many_arguments)]
pub(super) fn water<S: WaterSurface<f32> + ?Sized>(
    scene: &mut Scene,
    nanos: u64,
    name: &str,
    center: Point3<f32>,
    patch: WaterPatch,
    water: &S,
    time: f32,
) {
    let n = patch.cells as usize;
    let step = 2.0 * patch.half_extent / n as f32;
    // Eight points at a time through the water's lane query, the step's own vector path (an
    // Airy sea's polynomial cosines in lanes), rather than a call per point.
    let grid = &mut scene.grid;
    grid.points.clear();
    for row in 0..=n {
        for col in 0..=n {
            let x = center.x - patch.half_extent + col as f32 * step;
            let z = center.z - patch.half_extent + row as f32 * step;
            grid.points.push(Point3::new(x, 0.0, z));
        }
    }
    grid.heights.clear();
    let mut sampled = true;
    for chunk in grid.points.chunks(QUERY_LANES) {
        let (mut x, mut z, mut eta) = ([0.0f32; QUERY_LANES], [0.0f32; QUERY_LANES], [0.0f32; QUERY_LANES]);
        for (l, p) in chunk.iter().enumerate() {
            (x[l], z[l]) = (p.x, p.z);
        }
        // The last chunk's spare lanes repeat its first point (a point the water answers for).
        for l in chunk.len()..QUERY_LANES {
            (x[l], z[l]) = (x[0], z[0]);
        }
        sampled &= water.elevation_lanes(&x, &z, time, &mut eta).is_ok();
        grid.heights.extend_from_slice(&eta[..chunk.len()]);
    }
    let sampled = sampled && grid.heights.iter().all(|eta| eta.is_finite());
    if !sampled {
        return;
    }
    let grid = std::mem::take(&mut scene.grid);
    let t = triangle_list(scene.next(nanos, WORLD_FRAME, (name, "water")), [0.0, 0.45, 0.65, 0.45]);
    t.points.extend(grid.points.iter().zip(&grid.heights).map(|(p, &eta)| [p.x, eta, p.z]));
    let at = |row: usize, col: usize| (row * (n + 1) + col) as u32;
    // Counter-clockwise seen from above (+Y).
    for row in 0..n {
        for col in 0..n {
            let (a, b, c, d) = (at(row, col), at(row, col + 1), at(row + 1, col), at(row + 1, col + 1));
            t.indices.extend([a, c, b, b, c, d]);
        }
    }
    scene.grid = grid;
}

/// A vector of the statistics, in single precision as the simulation computes it (half
/// the bytes of `foxglove.Vector3`'s doubles, in a message sent every step): m, m/s, N or
/// N·m by field.
#[derive(Clone, Copy, Debug, Default, PartialEq, foxglove::Encode)]
#[allow(missing_docs)]
pub struct Vec3 {
    pub x: f32,
    pub y: f32,
    pub z: f32,
}

impl From<&Vector3<f32>> for Vec3 {
    fn from(v: &Vector3<f32>) -> Self {
        Self { x: v.x, y: v.y, z: v.z }
    }
}

/// A force and a torque, world frame: N and N·m.
#[derive(Clone, Debug, Default, PartialEq, foxglove::Encode)]
pub struct WrenchStats {
    /// N.
    pub force: Vec3,
    /// About the centre of mass, N·m.
    pub torque: Vec3,
}

impl From<&Wrench<f32>> for WrenchStats {
    fn from(w: &Wrench<f32>) -> Self {
        Self { force: Vec3::from(&w.force), torque: Vec3::from(&w.torque) }
    }
}

/// The water's force per kind (hull-core's [`ForceKind`], one field each, named by
/// [`ForceKind::name`]).
#[derive(Clone, Debug, Default, PartialEq, foxglove::Encode)]
#[allow(missing_docs)]
pub struct ForceKinds {
    pub hydrostatic: WrenchStats,
    pub damping: WrenchStats,
    pub viscous: WrenchStats,
    pub pressure_drag: WrenchStats,
    pub suction: WrenchStats,
    pub slamming: WrenchStats,
    pub air: WrenchStats,
    pub radiation: WrenchStats,
}

impl From<&ForceBreakdown<f32>> for ForceKinds {
    fn from(b: &ForceBreakdown<f32>) -> Self {
        let w = |kind| WrenchStats::from(&b[kind]);
        // A kind added to hull-core fails to compile here only if it is matched; the test
        // `a_recording_reads_back_as_simulated` (tests/recording.rs) checks the fields against
        // `ForceKind::ALL`.
        Self {
            hydrostatic: w(ForceKind::Hydrostatic),
            damping: w(ForceKind::Damping),
            viscous: w(ForceKind::Viscous),
            pressure_drag: w(ForceKind::PressureDrag),
            suction: w(ForceKind::Suction),
            slamming: w(ForceKind::Slamming),
            air: w(ForceKind::Air),
            radiation: w(ForceKind::Radiation),
        }
    }
}

/// One body's state and water forces at a recorded step, on `/stats/<body>` (protobuf,
/// schema `bodystats.BodyStats`, named by the SDK's derive). World frame, Y up, SI units.
#[derive(Clone, Debug, Default, PartialEq, foxglove::Encode)]
pub struct BodyStats {
    /// The simulation time as a stamp.
    pub timestamp: Timestamp,
    /// Simulation time, s.
    pub time: f64,
    /// The body's name.
    pub body: String,
    /// `"ok"`, or why the last update skipped the body.
    pub status: String,
    /// The body origin, m.
    pub position: Vec3,
    /// m.
    pub center_of_mass: Vec3,
    /// Height of the body origin, world Y, m.
    pub heave: f32,
    /// Rotation about the body's X axis, rad (`R = R_y(yaw) R_z(pitch) R_x(roll)`).
    pub roll: f32,
    /// Bow (+X) up, rad.
    pub pitch: f32,
    /// Heading about world Y, rad.
    pub yaw: f32,
    /// Linear velocity of the body, m/s.
    pub velocity: Vec3,
    /// m/s.
    pub speed: f32,
    /// Deepest submerged point below the surface, m.
    pub draft: f32,
    /// m².
    pub wetted_area: f32,
    /// m².
    pub hull_area: f32,
    /// m.
    pub waterline_length: f32,
    /// Submerged pieces of the last update; 0 for a body that keeps none
    /// ([`FloatingBody::keep_pieces`] off).
    pub submerged_triangles: u32,
    /// Wetted over hull area of the first hull.
    pub submerged_area_ratio: f32,
    /// Total force applied to the body, N.
    pub force: Vec3,
    /// Total torque about the centre of mass, N·m.
    pub torque: Vec3,
    /// Thrusters and rudders.
    pub propulsion: WrenchStats,
    /// The water's force per kind.
    pub kinds: ForceKinds,
}

/// A [`BodyStats`] encoded in one pass, to the bytes its derived encoding writes (every
/// field in order, zeros too; the test below compares them). The derive measures each nested
/// message again at every level above it, about ten times the work, in a message sent per
/// body and step.
pub(super) struct StatsWire(pub(super) BodyStats);

/// Protobuf wire types.
const FIXED64: u32 = 1;
const LEN: u32 = 2;
const FIXED32: u32 = 5;
const VARINT: u32 = 0;

/// `Vec3`: three tagged floats.
const VEC3_LEN: usize = 3 * 5;
/// `WrenchStats`: two `Vec3`s.
const WRENCH_LEN: usize = 2 * (2 + VEC3_LEN);
/// `ForceKinds`: eight `WrenchStats`.
const KINDS_LEN: usize = 8 * (2 + WRENCH_LEN);

fn put_tag(buf: &mut impl BufMut, field: u32, wire: u32) {
    put_varint(buf, u64::from((field << 3) | wire));
}

fn put_float(buf: &mut impl BufMut, field: u32, x: f32) {
    put_tag(buf, field, FIXED32);
    buf.put_f32_le(x);
}

fn put_vec3(buf: &mut impl BufMut, field: u32, v: &Vec3) {
    put_tag(buf, field, LEN);
    buf.put_u8(VEC3_LEN as u8);
    put_float(buf, 1, v.x);
    put_float(buf, 2, v.y);
    put_float(buf, 3, v.z);
}

fn put_wrench(buf: &mut impl BufMut, field: u32, w: &WrenchStats) {
    put_tag(buf, field, LEN);
    buf.put_u8(WRENCH_LEN as u8);
    put_vec3(buf, 1, &w.force);
    put_vec3(buf, 2, &w.torque);
}

fn put_string(buf: &mut impl BufMut, field: u32, s: &str) {
    put_tag(buf, field, LEN);
    put_varint(buf, s.len() as u64);
    buf.put_slice(s.as_bytes());
}

impl StatsWire {
    /// The bytes of every field but the timestamp, the two strings and the triangle count
    /// (fields from 16 on take two-byte tags).
    const FIXED_LEN: usize = (1 + 8) // time
        + 3 * (1 + 1 + VEC3_LEN) // position, centre of mass, velocity (fields 5, 6, 11)
        + 4 * 5 // heave, roll, pitch, yaw
        + 4 * 5 + 6 // speed, draft, the areas (12–15), the waterline length (16)
        + 6 // the submerged area ratio (18)
        + 2 * (2 + 1 + VEC3_LEN) // force, torque (19, 20)
        + (2 + 1 + WRENCH_LEN) // propulsion (21)
        + (2 + 2 + KINDS_LEN); // kinds (22)

    fn string_len(s: &str) -> usize {
        1 + varint_len(s.len() as u64) + s.len()
    }
}

impl foxglove::Encode for StatsWire {
    type Error = std::convert::Infallible;

    fn get_schema() -> Option<Schema> {
        <BodyStats as foxglove::Encode>::get_schema()
    }

    fn get_message_encoding() -> String {
        <BodyStats as foxglove::Encode>::get_message_encoding()
    }

    fn encode(&self, buf: &mut impl BufMut) -> Result<(), Self::Error> {
        let s = &self.0;
        foxglove::protobuf::ProtobufField::write_tagged(&s.timestamp, 1, buf);
        put_tag(buf, 2, FIXED64);
        buf.put_f64_le(s.time);
        put_string(buf, 3, &s.body);
        put_string(buf, 4, &s.status);
        put_vec3(buf, 5, &s.position);
        put_vec3(buf, 6, &s.center_of_mass);
        for (field, x) in [(7, s.heave), (8, s.roll), (9, s.pitch), (10, s.yaw)] {
            put_float(buf, field, x);
        }
        put_vec3(buf, 11, &s.velocity);
        let areas = [s.speed, s.draft, s.wetted_area, s.hull_area, s.waterline_length];
        for (field, x) in (12..).zip(areas) {
            put_float(buf, field, x);
        }
        put_tag(buf, 17, VARINT);
        put_varint(buf, u64::from(s.submerged_triangles));
        put_float(buf, 18, s.submerged_area_ratio);
        put_vec3(buf, 19, &s.force);
        put_vec3(buf, 20, &s.torque);
        put_wrench(buf, 21, &s.propulsion);
        put_tag(buf, 22, LEN);
        put_varint(buf, KINDS_LEN as u64);
        let k = &s.kinds;
        let kinds =
            [&k.hydrostatic, &k.damping, &k.viscous, &k.pressure_drag, &k.suction, &k.slamming, &k.air, &k.radiation];
        for (field, w) in (1..).zip(kinds) {
            put_wrench(buf, field, w);
        }
        Ok(())
    }

    fn encoded_len(&self) -> Option<usize> {
        let s = &self.0;
        let stamp = foxglove::protobuf::ProtobufField::encoded_len_tagged(&s.timestamp, 1);
        Some(
            stamp
                + Self::string_len(&s.body)
                + Self::string_len(&s.status)
                + 2
                + varint_len(u64::from(s.submerged_triangles))
                + Self::FIXED_LEN,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use foxglove::Encode;

    fn stats(seed: f32) -> BodyStats {
        let v = |k: f32| Vec3 { x: seed * k, y: -1.5 * seed + k, z: if k > 3.0 { 0.0 } else { 1e-30 * k } };
        let w = |k: f32| WrenchStats { force: v(k), torque: v(k + 0.5) };
        BodyStats {
            timestamp: timestamp((seed.abs() * 1e9) as u64),
            time: f64::from(seed) * 0.1,
            body: "boat_ünïcode".repeat(seed.abs() as usize % 20),
            status: if seed > 0.0 { "ok".into() } else { "skipped: the body's state is not finite".into() },
            position: v(1.0),
            center_of_mass: v(2.0),
            heave: seed,
            roll: -seed,
            pitch: f32::MIN_POSITIVE,
            yaw: f32::INFINITY,
            velocity: v(3.0),
            speed: 0.0,
            draft: f32::NAN,
            wetted_area: 12.5,
            hull_area: 30.0,
            waterline_length: -0.0,
            submerged_triangles: (seed.abs() * 1e5) as u32,
            submerged_area_ratio: 0.4,
            force: v(4.0),
            torque: v(5.0),
            propulsion: w(6.0),
            kinds: ForceKinds {
                hydrostatic: w(7.0),
                damping: w(8.0),
                viscous: w(9.0),
                pressure_drag: w(10.0),
                suction: w(11.0),
                slamming: w(12.0),
                air: w(13.0),
                radiation: w(14.0),
            },
        }
    }

    #[test]
    fn statistics_encode_to_the_derives_bytes() {
        for seed in [0.0, 1.0, -3.25, 17.5, 1e6, -4.0e9] {
            let s = stats(seed);
            let (mut ours, mut derived) = (Vec::new(), Vec::new());
            let wire = StatsWire(s.clone());
            wire.encode(&mut ours).unwrap();
            s.encode(&mut derived).unwrap();
            assert_eq!(ours, derived, "seed {seed}");
            assert_eq!(wire.encoded_len(), Some(ours.len()), "seed {seed}");
        }
        assert_eq!(StatsWire::get_schema(), BodyStats::get_schema());
    }
}
