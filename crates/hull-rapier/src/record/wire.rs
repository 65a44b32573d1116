//! The scene updates hull records, encoded by hand in protobuf's wire format under the
//! SDK's `foxglove.SceneUpdate` schema.
//!
//! A wetted surface is thousands of points per body and step. Built as the SDK's prost
//! structs (a `Point3` of three `f64` each) and encoded by prost, which recomputes the
//! length of every nested message at each level above it, it cost about 19 instructions a
//! byte, more than the step it records. Here the scene keeps its points as they come (`f32`,
//! reused between steps), every nested length follows from the counts in closed form, and a
//! point is one 29-byte record written in one copy. The bytes decode as the schema's messages
//! (`tests/recording.rs` decodes every one with the file's own descriptors, and the unit tests
//! below against prost's decoder).
//!
//! Every field is written, zero or not (proto3 readers take an explicit default as the
//! default), so that each record's length is fixed by its kind.

use foxglove::bytes::BufMut;
use foxglove::messages::SceneUpdate;
use foxglove::{Encode, Schema};

/// `(field << 3) | wire type`: 0 varint, 1 fixed64, 2 length-delimited, 5 fixed32.
const fn tag(field: u8, wire: u8) -> u8 {
    (field << 3) | wire
}

const VARINT: u8 = 0;
const FIXED64: u8 = 1;
const LEN: u8 = 2;

pub(super) fn varint_len(mut v: u64) -> usize {
    let mut n = 1;
    while v >= 0x80 {
        v >>= 7;
        n += 1;
    }
    n
}

pub(super) fn put_varint(buf: &mut impl BufMut, mut v: u64) {
    while v >= 0x80 {
        buf.put_u8((v as u8) | 0x80);
        v >>= 7;
    }
    buf.put_u8(v as u8);
}

/// A length-delimited field of `len` bytes, with its tag and length prefix.
fn field_len(len: usize) -> usize {
    1 + varint_len(len as u64) + len
}

fn put_len(buf: &mut impl BufMut, field: u8, len: usize) {
    buf.put_u8(tag(field, LEN));
    put_varint(buf, len as u64);
}

fn put_double(buf: &mut impl BufMut, field: u8, x: f64) {
    buf.put_u8(tag(field, FIXED64));
    buf.put_f64_le(x);
}

/// `Vector3`/`Point3`: three doubles.
const XYZ_LEN: usize = 27;
/// `Quaternion`/`Color`: four doubles.
const XYZW_LEN: usize = 36;
/// `Pose`: a position and an orientation.
const POSE_LEN: usize = 2 + XYZ_LEN + 2 + XYZW_LEN;
/// One point of a `repeated Point3` field: tag, length, three doubles.
const POINT_RECORD: usize = 2 + XYZ_LEN;

fn put_xyz(buf: &mut impl BufMut, [x, y, z]: [f64; 3]) {
    put_double(buf, 1, x);
    put_double(buf, 2, y);
    put_double(buf, 3, z);
}

fn put_xyzw(buf: &mut impl BufMut, [x, y, z, w]: [f64; 4]) {
    put_double(buf, 1, x);
    put_double(buf, 2, y);
    put_double(buf, 3, z);
    put_double(buf, 4, w);
}

/// A `Quaternion` or `Color` (four doubles, `x y z w` or `r g b a`) as field `field`.
fn put_xyzw_field(buf: &mut impl BufMut, field: u8, v: [f32; 4]) {
    put_len(buf, field, XYZW_LEN);
    put_xyzw(buf, widen(v));
}

fn widen<const N: usize>(v: [f32; N]) -> [f64; N] {
    v.map(f64::from)
}

/// A pose (`Pose`): position, orientation `[x, y, z, w]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct WirePose {
    pub(super) position: [f32; 3],
    pub(super) orientation: [f32; 4],
}

impl WirePose {
    pub(super) const IDENTITY: Self = Self { position: [0.0; 3], orientation: [0.0, 0.0, 0.0, 1.0] };

    fn put(&self, buf: &mut impl BufMut, field: u8) {
        put_len(buf, field, POSE_LEN);
        put_len(buf, 1, XYZ_LEN);
        put_xyz(buf, widen(self.position));
        put_xyzw_field(buf, 2, self.orientation);
    }
}

/// The points of a `repeated Point3` field, kept as their encoded records: each point is
/// written once, as it comes, and the message copies them in one slice.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Points {
    field: u8,
    records: Vec<u8>,
}

impl Points {
    fn new(field: u8) -> Self {
        Self { field, records: Vec::new() }
    }

    pub(super) fn clear(&mut self) {
        self.records.clear();
    }

    /// How many points.
    pub(super) fn len(&self) -> usize {
        self.records.len() / POINT_RECORD
    }

    pub(super) fn push(&mut self, [x, y, z]: [f32; 3]) {
        let mut record = [0u8; POINT_RECORD];
        record[0] = tag(self.field, LEN);
        record[1] = XYZ_LEN as u8;
        for (k, c) in [x, y, z].into_iter().enumerate() {
            let at = 2 + 9 * k;
            record[at] = tag(k as u8 + 1, FIXED64);
            record[at + 1..at + 9].copy_from_slice(&f64::from(c).to_le_bytes());
        }
        self.records.extend_from_slice(&record);
    }

    pub(super) fn extend(&mut self, points: impl IntoIterator<Item = [f32; 3]>) {
        let points = points.into_iter();
        self.records.reserve(points.size_hint().0 * POINT_RECORD);
        points.for_each(|p| self.push(p));
    }

    fn put(&self, buf: &mut impl BufMut) {
        buf.put_slice(&self.records);
    }

    /// The points back (for the tests).
    #[cfg(test)]
    fn coords(&self) -> Vec<[f32; 3]> {
        let at = |r: &[u8], k: usize| f64::from_le_bytes(r[3 + 9 * k..11 + 9 * k].try_into().unwrap()) as f32;
        self.records.chunks(POINT_RECORD).map(|r| [at(r, 0), at(r, 1), at(r, 2)]).collect()
    }
}

/// `repeated fixed32` packed.
fn indices_len(indices: &[u32]) -> usize {
    if indices.is_empty() { 0 } else { field_len(4 * indices.len()) }
}

fn put_indices(buf: &mut impl BufMut, field: u8, indices: &[u32]) {
    if indices.is_empty() {
        return;
    }
    put_len(buf, field, 4 * indices.len());
    for i in indices {
        buf.put_u32_le(*i);
    }
}

/// A `TriangleListPrimitive`: an identity pose, points, one colour, indices (none: each three
/// points a triangle).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Triangles {
    pub(super) points: Points,
    pub(super) indices: Vec<u32>,
    pub(super) color: [f32; 4],
}

impl Default for Triangles {
    fn default() -> Self {
        Self { points: Points::new(2), indices: Vec::new(), color: [1.0; 4] }
    }
}

impl Triangles {
    fn len(&self) -> usize {
        field_len(POSE_LEN) + self.points.len() * POINT_RECORD + field_len(XYZW_LEN) + indices_len(&self.indices)
    }

    fn put(&self, buf: &mut impl BufMut) {
        WirePose::IDENTITY.put(buf, 1);
        self.points.put(buf);
        put_xyzw_field(buf, 3, self.color);
        put_indices(buf, 5, &self.indices);
    }
}

/// A `LinePrimitive` of type LINE_LIST (each pair of points a segment, or of indices into
/// them when there are indices), identity pose, scale-invariant thickness in pixels.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Segments {
    pub(super) points: Points,
    pub(super) indices: Vec<u32>,
    pub(super) thickness: f32,
    pub(super) color: [f32; 4],
}

impl Default for Segments {
    fn default() -> Self {
        Self { points: Points::new(5), indices: Vec::new(), thickness: 1.0, color: [1.0; 4] }
    }
}

/// `LinePrimitive.Type.LINE_LIST`.
const LINE_LIST: u64 = 2;

impl Segments {
    fn len(&self) -> usize {
        2 + field_len(POSE_LEN)
            + 9
            + 2
            + self.points.len() * POINT_RECORD
            + field_len(XYZW_LEN)
            + indices_len(&self.indices)
    }

    fn put(&self, buf: &mut impl BufMut) {
        buf.put_u8(tag(1, VARINT));
        put_varint(buf, LINE_LIST);
        WirePose::IDENTITY.put(buf, 2);
        put_double(buf, 3, f64::from(self.thickness));
        buf.put_u8(tag(4, VARINT));
        buf.put_u8(1);
        self.points.put(buf);
        put_xyzw_field(buf, 6, self.color);
        put_indices(buf, 8, &self.indices);
    }
}

/// An `ArrowPrimitive`: along +x of its pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Arrow {
    pub(super) pose: WirePose,
    pub(super) shaft_length: f32,
    pub(super) shaft_diameter: f32,
    pub(super) head_length: f32,
    pub(super) head_diameter: f32,
    pub(super) color: [f32; 4],
}

const ARROW_LEN: usize = 2 + POSE_LEN + 4 * 9 + 2 + XYZW_LEN;

impl Arrow {
    fn put(&self, buf: &mut impl BufMut) {
        self.pose.put(buf, 1);
        put_double(buf, 2, f64::from(self.shaft_length));
        put_double(buf, 3, f64::from(self.shaft_diameter));
        put_double(buf, 4, f64::from(self.head_length));
        put_double(buf, 5, f64::from(self.head_diameter));
        put_xyzw_field(buf, 6, self.color);
    }
}

/// A `SceneEntity` with the primitives hull draws: arrows, a line list, a triangle list.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct Entity {
    /// Simulation time, ns.
    pub(super) nanos: u64,
    pub(super) frame_id: String,
    pub(super) id: String,
    pub(super) frame_locked: bool,
    pub(super) arrows: Vec<Arrow>,
    pub(super) segments: Option<Segments>,
    pub(super) triangles: Option<Triangles>,
}

/// `Timestamp` content: `sec`, `nsec` (uint32 each; the seconds saturate past 136 years).
fn stamp(nanos: u64) -> (u64, u64) {
    ((nanos / 1_000_000_000).min(u64::from(u32::MAX)), nanos % 1_000_000_000)
}

fn stamp_len(nanos: u64) -> usize {
    let (sec, nsec) = stamp(nanos);
    2 + varint_len(sec) + varint_len(nsec)
}

impl Entity {
    fn len(&self) -> usize {
        let mut n = field_len(stamp_len(self.nanos))
            + field_len(self.frame_id.len())
            + field_len(self.id.len())
            + 2
            + self.arrows.len() * field_len(ARROW_LEN);
        if let Some(s) = &self.segments {
            n += field_len(s.len());
        }
        if let Some(t) = &self.triangles {
            n += field_len(t.len());
        }
        n
    }

    fn put(&self, buf: &mut impl BufMut) {
        let (sec, nsec) = stamp(self.nanos);
        put_len(buf, 1, stamp_len(self.nanos));
        buf.put_u8(tag(1, VARINT));
        put_varint(buf, sec);
        buf.put_u8(tag(2, VARINT));
        put_varint(buf, nsec);
        put_len(buf, 2, self.frame_id.len());
        buf.put_slice(self.frame_id.as_bytes());
        put_len(buf, 3, self.id.len());
        buf.put_slice(self.id.as_bytes());
        buf.put_u8(tag(5, VARINT));
        buf.put_u8(u8::from(self.frame_locked));
        for a in &self.arrows {
            put_len(buf, 7, ARROW_LEN);
            a.put(buf);
        }
        if let Some(s) = &self.segments {
            put_len(buf, 11, s.len());
            s.put(buf);
        }
        if let Some(t) = &self.triangles {
            put_len(buf, 12, t.len());
            t.put(buf);
        }
    }
}

/// A `foxglove.SceneUpdate` of entities (no deletions).
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct Update {
    pub(super) entities: Vec<Entity>,
}

impl Encode for Update {
    type Error = std::convert::Infallible;

    fn get_schema() -> Option<Schema> {
        SceneUpdate::get_schema()
    }

    fn get_message_encoding() -> String {
        SceneUpdate::get_message_encoding()
    }

    fn encode(&self, buf: &mut impl BufMut) -> Result<(), Self::Error> {
        for e in &self.entities {
            put_len(buf, 2, e.len());
            e.put(buf);
        }
        Ok(())
    }

    fn encoded_len(&self) -> Option<usize> {
        Some(self.entities.iter().map(|e| field_len(e.len())).sum())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use foxglove::Decode;
    use foxglove::messages::{
        ArrowPrimitive, Color, LinePrimitive, Point3, Pose, Quaternion, SceneEntity, Timestamp, TriangleListPrimitive,
        Vector3, line_primitive,
    };

    fn fg_pose(p: &WirePose) -> Option<Pose> {
        let [x, y, z] = widen(p.position);
        let [qx, qy, qz, qw] = widen(p.orientation);
        Some(Pose { position: Some(Vector3 { x, y, z }), orientation: Some(Quaternion { x: qx, y: qy, z: qz, w: qw }) })
    }

    fn fg_color(c: [f32; 4]) -> Option<Color> {
        let [r, g, b, a] = widen(c);
        Some(Color { r, g, b, a })
    }

    fn fg_points(points: &Points) -> Vec<Point3> {
        points.coords().into_iter().map(widen).map(|[x, y, z]| Point3 { x, y, z }).collect()
    }

    fn points(field: u8, list: impl IntoIterator<Item = [f32; 3]>) -> Points {
        let mut p = Points::new(field);
        p.extend(list);
        p
    }

    /// The same scene as the SDK's structs.
    fn as_sdk(update: &Update) -> SceneUpdate {
        let entities = update
            .entities
            .iter()
            .map(|e| SceneEntity {
                timestamp: Some(Timestamp::new(stamp(e.nanos).0 as u32, stamp(e.nanos).1 as u32)),
                frame_id: e.frame_id.clone(),
                id: e.id.clone(),
                frame_locked: e.frame_locked,
                arrows: e
                    .arrows
                    .iter()
                    .map(|a| ArrowPrimitive {
                        pose: fg_pose(&a.pose),
                        shaft_length: f64::from(a.shaft_length),
                        shaft_diameter: f64::from(a.shaft_diameter),
                        head_length: f64::from(a.head_length),
                        head_diameter: f64::from(a.head_diameter),
                        color: fg_color(a.color),
                    })
                    .collect(),
                lines: e
                    .segments
                    .iter()
                    .map(|s| LinePrimitive {
                        r#type: line_primitive::Type::LineList as i32,
                        pose: fg_pose(&WirePose::IDENTITY),
                        thickness: f64::from(s.thickness),
                        scale_invariant: true,
                        points: fg_points(&s.points),
                        color: fg_color(s.color),
                        indices: s.indices.clone(),
                        ..LinePrimitive::default()
                    })
                    .collect(),
                triangles: e
                    .triangles
                    .iter()
                    .map(|t| TriangleListPrimitive {
                        pose: fg_pose(&WirePose::IDENTITY),
                        points: fg_points(&t.points),
                        color: fg_color(t.color),
                        indices: t.indices.clone(),
                        ..TriangleListPrimitive::default()
                    })
                    .collect(),
                ..SceneEntity::default()
            })
            .collect();
        SceneUpdate { deletions: Vec::new(), entities }
    }

    fn sample() -> Update {
        let tri = Triangles {
            points: points(2, (0..300).map(|k| [k as f32 * 0.1, -0.5 - k as f32, 1e-3 * k as f32])),
            indices: Vec::new(),
            color: [0.1, 0.35, 0.9, 0.7],
        };
        let mesh = Triangles {
            points: points(2, [[0.0; 3], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
            indices: vec![0, 2, 1, 70_000],
            color: [1.0; 4],
        };
        let arrow = Arrow {
            pose: WirePose { position: [1.0, 2.0, -3.0], orientation: [0.0, 0.6, 0.0, 0.8] },
            shaft_length: 2.5,
            shaft_diameter: 0.1,
            head_length: 0.5,
            head_diameter: 0.3,
            color: [1.0, 0.5, 0.0, 0.9],
        };
        Update {
            entities: vec![
                Entity {
                    nanos: 5_000_000_123,
                    frame_id: "world".into(),
                    id: "boat/wetted".into(),
                    frame_locked: false,
                    arrows: vec![],
                    segments: Some(Segments {
                        points: points(5, [[0.5, 0.0, 0.25]; 8]),
                        indices: vec![0, 1, 1, 7, 7, 300],
                        thickness: 3.0,
                        color: [1.0, 0.2, 0.1, 1.0],
                    }),
                    triangles: Some(tri),
                },
                Entity {
                    nanos: 0,
                    frame_id: "b".repeat(200),
                    id: String::new(),
                    frame_locked: true,
                    arrows: vec![arrow; 3],
                    segments: None,
                    triangles: Some(mesh),
                },
                // Past 136 years of seconds the stamp saturates; the encoding stays valid.
                Entity { nanos: u64::MAX, frame_id: "world".into(), id: "empty".into(), ..Entity::default() },
            ],
        }
    }

    #[test]
    fn the_bytes_decode_as_the_sdk_scene_and_match_their_length() {
        let update = sample();
        let mut buf = Vec::new();
        update.encode(&mut buf).unwrap();
        assert_eq!(Some(buf.len()), update.encoded_len());
        let decoded = SceneUpdate::decode(buf.as_slice()).expect("valid protobuf");
        assert_eq!(decoded, as_sdk(&update));
        // prost's own encoding decodes to the same message (it leaves zeros out; we write them).
        let mut theirs = Vec::new();
        Encode::encode(&as_sdk(&update), &mut theirs).unwrap();
        assert_eq!(SceneUpdate::decode(theirs.as_slice()).unwrap(), decoded);
    }

    #[test]
    fn varints_and_lengths_agree() {
        for v in [0u64, 1, 127, 128, 16_383, 16_384, u64::from(u32::MAX), u64::MAX] {
            let mut buf = Vec::new();
            put_varint(&mut buf, v);
            assert_eq!(buf.len(), varint_len(v), "{v}");
        }
    }
}
