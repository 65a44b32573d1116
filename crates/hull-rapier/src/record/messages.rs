//! The recorded messages: Foxglove's well-known protobuf schemas, filled from the simulation,
//! and hull's own [`BodyStats`].
//!
//! The scene updates are hull's own encoding of the SDK's schema ([`super::wire`]); the
//! builders reuse the vectors of the last message of their topic: a recording of a large
//! hull sends thousands of points per step, and the points of one step are the capacity of
//! the next.

use foxglove::messages::{FrameTransform, Quaternion, Timestamp, Vector3 as FgVector3};
use hull_core::nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use hull_core::water::{QUERY_LANES, WaterSurface};
use hull_core::{ForceBreakdown, ForceKind, Wrench};

use super::wire::{Arrow, Entity, Segments, Triangles, Update, WirePose};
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

/// A transform `parent → child`.
pub(super) fn transform(nanos: u64, parent: &str, child: &str, pose: &Isometry3<f32>) -> FrameTransform {
    FrameTransform {
        timestamp: Some(timestamp(nanos)),
        parent_frame_id: parent.to_owned(),
        child_frame_id: child.to_owned(),
        translation: Some(vector(&pose.translation.vector)),
        rotation: Some(quaternion(&pose.rotation)),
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

    /// The next entity, reset to `id` in `frame` at `nanos`, its primitives emptied but
    /// keeping their capacity.
    fn next(&mut self, nanos: u64, frame: &str, id: &str) -> &mut Entity {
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
        if e.id != id {
            id.clone_into(&mut e.id);
        }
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
    let id = format!("{name}/hull");
    let t = triangle_list(scene.next(nanos, name, &id), [0.75, 0.75, 0.72, 0.35]);
    let mut base = 0u32;
    for part in body.parts() {
        t.points.extend(part.mesh().vertices().iter().map(xyz));
        t.indices.extend(part.mesh().triangles().iter().flatten().map(|i| base + i));
        base += part.mesh().vertices().len() as u32;
    }
}

/// The submerged triangles and the waterline (a line list), world frame.
///
/// The triangles submerged whole share their corners, the hull's vertices: each vertex is
/// written once and the triangles index it, a third of the bytes of three corners each. The
/// pieces cut at the waterline (a corner at depth zero) keep corners of their own.
pub(super) fn wetted(scene: &mut Scene, nanos: u64, name: &str, body: &FloatingBody) {
    let id = format!("{name}/wetted");
    let g = body.forces().center_of_mass;
    let vertices: usize = body.parts().iter().map(|p| p.mesh().vertices().len()).sum();
    let mut slots = std::mem::take(&mut scene.slots);
    slots.clear();
    slots.resize(vertices, u32::MAX);
    let e = scene.next(nanos, WORLD_FRAME, &id);
    let t = triangle_list(e, [0.1, 0.35, 0.9, 0.7]);
    let mut base = 0usize;
    for part in body.parts() {
        let triangles = part.mesh().triangles();
        for piece in part.submerged().iter() {
            let whole = piece.depths.iter().all(|&d| d > 0.0);
            for (k, c) in piece.points.iter().enumerate() {
                let world = [g.x + c.x, g.y + c.y, g.z + c.z];
                let slot =
                    if whole { Some(&mut slots[base + triangles[piece.source as usize][k] as usize]) } else { None };
                match slot {
                    Some(slot) if *slot != u32::MAX => t.indices.push(*slot),
                    slot => {
                        let at = t.points.len() as u32;
                        if let Some(slot) = slot {
                            *slot = at;
                        }
                        t.points.push(world);
                        t.indices.push(at);
                    }
                }
            }
        }
        base += part.mesh().vertices().len();
    }
    // Each pair of points is one waterline segment.
    let line = e.segments.get_or_insert_with(Segments::default);
    line.points.clear();
    line.points.extend(body.waterline_ws().flatten().map(|p| xyz(&p)));
    line.thickness = 3.0;
    line.color = [1.0, 0.2, 0.1, 1.0];
    scene.slots = slots;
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
    let id = format!("{name}/forces");
    let e = scene.next(nanos, WORLD_FRAME, &id);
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
    let id = format!("{name}/water");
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
    let t = triangle_list(scene.next(nanos, WORLD_FRAME, &id), [0.0, 0.45, 0.65, 0.45]);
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

/// A force and a torque, world frame: N and N·m.
#[derive(Clone, Debug, Default, PartialEq, foxglove::Encode)]
pub struct WrenchStats {
    /// N.
    pub force: FgVector3,
    /// About the centre of mass, N·m.
    pub torque: FgVector3,
}

impl From<&Wrench<f32>> for WrenchStats {
    fn from(w: &Wrench<f32>) -> Self {
        Self { force: vector(&w.force), torque: vector(&w.torque) }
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
    pub position: FgVector3,
    /// m.
    pub center_of_mass: FgVector3,
    /// Height of the body origin, world Y, m.
    pub heave: f32,
    /// Rotation about the body's X axis, rad (`R = R_y(yaw) R_z(pitch) R_x(roll)`).
    pub roll: f32,
    /// Bow (+X) up, rad.
    pub pitch: f32,
    /// Heading about world Y, rad.
    pub yaw: f32,
    /// Linear velocity of the body, m/s.
    pub velocity: FgVector3,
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
    pub force: FgVector3,
    /// Total torque about the centre of mass, N·m.
    pub torque: FgVector3,
    /// Thrusters and rudders.
    pub propulsion: WrenchStats,
    /// The water's force per kind.
    pub kinds: ForceKinds,
}
