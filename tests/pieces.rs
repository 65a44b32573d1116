//! The one pipeline and its pieces. The step runs one pass over the hull's triangle blocks
//! whether or not the caller takes the pieces; this holds it to
//!
//! - an independent reference ([`hull_validation::reference_step`]: every vertex queried,
//!   every triangle clipped and integrated the textbook way) for the force, torque, wetted
//!   area and waterline length, to rounding, on several hulls, at random poses, in every kind
//!   of water, in f64 and in f32;
//! - itself with and without a sink: the same bits, hydrostatics and every force, over steps
//!   with a slamming history;
//! - its pieces: summed by the standalone formulas ([`sum_pressure`], areas, lengths,
//!   [`Displacement`]) they give the step's own results, each names its hull triangle, and in
//!   flat water their displacement is the clipped volume of [`reference_submerged`];
//!
//! and checks its errors, the hull built on caller storage (`Hull::with_lanes`) and the
//! caller's own sink.

use hull_core::blocks::TriangleBlock;
use hull_core::hydrodynamics::{AirResistance, Damping};
use hull_core::hydrostatics::sum_pressure;
use hull_core::nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use hull_core::pieces::{PieceBlock, PieceFrame};
use hull_core::water::{AiryWaves, FlatWater, GerstnerWaves, HeightField, WaterSurface, WaveComponent, WithCurrent};
use hull_core::{
    BodyMotion, BodyPose, BufferKind, Displacement, Fluid, ForceKind, Hull, HydrodynamicParams, OwnedHull,
    PieceBuffers, PieceSink, Scratch, StepBuffers, StepError, StepInput, SubmergedTriangle, WaterlineSegment, compute,
    shapes,
};
use hull_validation::{Rng, reference_step, reference_submerged};

/// Buffers with only the per-vertex points and heights.
fn vertex_buffers<'a>(points_ws: &'a mut [Point3<f64>], heights: &'a mut [f64]) -> StepBuffers<'a, f64> {
    StepBuffers { heights, points_ws, water_velocities: &mut [], previous_flux: &mut [], wave_grid: &mut [] }
}

fn hulls() -> Vec<(&'static str, OwnedHull<f64>)> {
    vec![
        ("cube", shapes::cuboid(Vector3::new(0.5, 0.5, 0.5), 1).unwrap()),
        ("box 4x1x2", shapes::cuboid(Vector3::new(2.0, 0.5, 1.0), 4).unwrap()),
        ("sphere", shapes::icosphere(1.0, 3).unwrap()),
        ("torus", shapes::torus(2.0, 0.5, 24, 12).unwrap()),
        ("wigley", shapes::wigley(10.0, 1.2, 0.6, 0.5, 30, 8).unwrap()),
        // A mesh modelled 1 km from its own origin: the blocks are relative to its centroid.
        ("far sphere", shapes::icosphere(1.0, 2).unwrap().translated(Vector3::new(1000.0, 3.0, -500.0))),
    ]
}

fn waves() -> [WaveComponent<f64>; 2] {
    [
        WaveComponent::new(0.3, 12.0, 0.2, 0.0, None, 9.81).unwrap(),
        WaveComponent::new(0.1, 5.0, 1.2, 2.0, None, 9.81).unwrap(),
    ]
}

/// A random pose with the hull's centroid within a fifth of its size of `level`, and its
/// centre of mass off the centroid.
fn near_surface(rng: &mut Rng, props: &hull_core::HullProperties<f64>, level: f64) -> BodyPose<f64> {
    let size = (props.bounds_max - props.bounds_min).norm();
    let mut position = rng.pose(Vector3::new(5.0, 0.0, 5.0));
    let centroid_y = (position.rotation * props.centroid.coords).y;
    position.translation.vector.y = level + rng.range(-0.2, 0.2) * size - centroid_y;
    let com = props.centroid + Vector3::new(rng.range(-0.2, 0.2), rng.range(-0.2, 0.2), 0.0) * size;
    BodyPose::new(position, com)
}

/// The step with its pieces against the reference and against itself without them, at
/// `count` random poses; returns the largest differences to the reference, relative to the
/// scale of the force (ρ g V), of the torque (ρ g V times the size), of the area and of the
/// size.
fn compare<W: WaterSurface<f64>>(hull: &OwnedHull<f64>, water: &W, level: f64, seed: u64, count: usize) -> [f64; 4] {
    let view = hull.as_hull();
    let props = *view.properties();
    let size = (props.bounds_max - props.bounds_min).norm();
    let fluid = Fluid::sea_water();
    let rho_g = fluid.specific_weight();
    let force_scale = rho_g * props.volume.abs().max(size * size * size * 1e-3);
    let (mut with, mut without) = (Scratch::new(&view), Scratch::new(&view));
    let mut rng = Rng(seed);
    let mut worst = [0.0f64; 4];
    let mut crossing = 0;
    for _ in 0..count {
        let pose = near_surface(&mut rng, &props, level);
        let input = StepInput::new(pose, water).time(rng.range(0.0, 10.0)).fluid(fluid);
        let a = with.compute_with_pieces(&view, &input).unwrap();
        let b = without.compute(&view, &input).unwrap();
        assert_eq!(a, b, "a sink changed the forces");
        assert!(without.submerged(&view).unwrap().is_empty() && without.waterline().is_empty());
        let r = reference_step(&view, &pose, water, input.time, rho_g);
        let d = [
            (a.force - r.force).norm() / force_scale,
            (a.torque - r.torque).norm() / (force_scale * size),
            (a.wetted_area - r.wetted_area).abs() / props.area,
            (a.waterline_length - r.waterline_length).abs() / size,
        ];
        for (w, x) in worst.iter_mut().zip(d) {
            *w = w.max(x);
        }
        crossing += usize::from(r.crosses);
        check_pieces(&with, &view, &a, rho_g);
        // Hydrostatics only: the breakdown is the total.
        assert_eq!(a.breakdown[ForceKind::Hydrostatic], hull_core::Wrench { force: a.force, torque: a.torque });
    }
    // The poses exercise the cut: most of them cross the surface.
    assert!(crossing > count / 2, "{crossing} of {count} poses cross the surface");
    worst
}

/// The kept pieces give the step's own results through the standalone formulas: the
/// hydrostatic wrench (world orientation, about G), the wetted area, the waterline length;
/// each names a hull triangle, and no triangle has more than two pieces or one segment.
fn check_pieces(scratch: &Scratch<f64>, hull: &Hull<'_, f64>, out: &hull_core::WaterForces<f64>, rho_g: f64) {
    let triangles = hull.triangles().len();
    let pieces = scratch.submerged(hull).unwrap();
    let segments = scratch.waterline();
    let scale = 1.0 + out.force.norm();
    let (f, t) = sum_pressure(pieces, &Fluid { density: rho_g, gravity: 1.0 });
    let hydrostatic = out.breakdown[ForceKind::Hydrostatic];
    assert!((f - hydrostatic.force).norm() < 1e-12 * scale, "{f} vs {}", hydrostatic.force);
    assert!((t - hydrostatic.torque).norm() < 1e-11 * (scale + t.norm()), "{t} vs {}", hydrostatic.torque);
    assert_eq!(pieces.iter().count(), pieces.len());
    let area: f64 = pieces.iter().map(|p| p.area()).sum();
    assert!((area - out.wetted_area).abs() < 1e-12 * (1.0 + area), "{area} vs {}", out.wetted_area);
    let length: f64 = segments.iter().map(WaterlineSegment::length).sum();
    assert!((length - out.waterline_length).abs() < 1e-12 * (1.0 + length));
    let mut per_triangle = vec![(0, 0); triangles];
    for p in pieces {
        per_triangle[p.source as usize].0 += 1;
        assert!(p.depths.iter().all(|&d| d >= 0.0), "{p:?}");
    }
    for s in segments {
        per_triangle[s.source as usize].1 += 1;
    }
    assert!(per_triangle.iter().all(|&(p, s)| p <= 2 && s <= 1));
}

fn assert_agree<W: WaterSurface<f64>>(label: &str, water: &W, level: f64) {
    for (seed, (name, hull)) in hulls().iter().enumerate() {
        let worst = compare(hull, water, level, 17 + seed as u64, 60);
        // Rounding only: the same integrals in another frame and order.
        assert!(worst.iter().all(|&w| w < 1e-13), "{label}, {name}: force, torque, area, waterline {worst:?}");
    }
}

#[test]
fn agrees_with_the_reference_in_still_water() {
    assert_agree("flat", &FlatWater::new(0.0), 0.0);
    assert_agree("flat at 2.5 m", &FlatWater::new(2.5), 2.5);
    // A current changes nothing hydrostatic, and keeps the still-water path.
    assert_agree("current", &WithCurrent::new(FlatWater::new(-1.0), Vector3::new(1.0, 0.0, 0.5)), -1.0);
}

#[test]
fn agrees_with_the_reference_in_waves_and_grids() {
    assert_agree("airy", &AiryWaves::new(waves(), 0.0, None).unwrap(), 0.0);
    assert_agree("gerstner", &GerstnerWaves::new(waves(), 0.0, 0.7).unwrap(), 0.0);
    let mut grid = HeightField::allocate(129, 129, [-16.0f64, -16.0], 0.25, 0.0).unwrap();
    grid.fill(|x: f64, z: f64| 0.2 * (0.7 * x).sin() * (0.4 * z).cos()).unwrap();
    let hull = shapes::icosphere(1.0, 3).unwrap();
    let worst = compare(&hull, &grid, 0.0, 5, 60);
    assert!(worst.iter().all(|&w| w < 1e-13), "height field: {worst:?}");
}

#[test]
fn pieces_displace_the_clipped_volume_in_flat_water() {
    // The pieces close the submerged volume with the surface: their displacement is the
    // volume and centroid of the mesh clipped by the plane (an independent clip).
    for (seed, (name, hull)) in hulls().iter().enumerate().filter(|(_, (n, _))| *n != "torus") {
        let view = hull.as_hull();
        let props = *view.properties();
        let mut scratch = Scratch::new(&view);
        let mut rng = Rng(40 + seed as u64);
        for _ in 0..20 {
            let pose = near_surface(&mut rng, &props, 0.0);
            scratch.compute_with_pieces(&view, &StepInput::new(pose, &FlatWater::new(0.0))).unwrap();
            let d = Displacement::from_submerged(scratch.submerged(&view).unwrap());
            let world: Vec<_> = view.vertices().iter().map(|v| pose.position * v).collect();
            let (volume, centroid) = reference_submerged(&world, view.triangles(), 0.0);
            assert!((d.volume - volume).abs() < 1e-12 * props.volume, "{name}: {} vs {volume}", d.volume);
            let at = pose.center_of_mass_ws() + d.center;
            let size = (props.bounds_max - props.bounds_min).norm();
            if volume > 1e-3 * props.volume {
                assert!((at - centroid).norm() < 1e-10 * size, "{name}: {at} vs {centroid}");
            }
        }
    }
}

#[test]
fn f32_agrees_with_the_reference_to_its_rounding() {
    let hull64 = shapes::icosphere(1.0, 4).unwrap();
    let hull = OwnedHull::<f32>::new(
        hull64.vertices().iter().map(|p| p.map(|c| c as f32)).collect(),
        hull64.triangles().to_vec(),
    )
    .unwrap();
    let view = hull.as_hull();
    let (mut with, mut without) = (Scratch::new(&view), Scratch::new(&view));
    let fluid = Fluid::<f32>::sea_water();
    let mut rng = Rng(3);
    for _ in 0..40 {
        let q = rng.rotation();
        let rotation = UnitQuaternion::new_normalize(q.quaternion().cast::<f32>());
        let y = rng.range(-0.8, 0.8) as f32;
        let pose = BodyPose::new(Isometry3::from_parts(Translation3::new(3.0, y, -2.0), rotation), Point3::origin());
        let water = FlatWater::new(0.0f32);
        let input = StepInput::new(pose, &water).fluid(fluid);
        let a = with.compute_with_pieces(&view, &input).unwrap();
        assert_eq!(a, without.compute(&view, &input).unwrap());
        // The reference in f64 on the f32 mesh and pose.
        let pose64 = BodyPose::new(pose.position.cast::<f64>(), Point3::origin());
        let r =
            reference_step(&hull64.as_hull(), &pose64, &FlatWater::new(0.0), 0.0, f64::from(fluid.specific_weight()));
        // ρ g V of the whole sphere is the force's scale; f32 sums of 5 120 triangles.
        let scale = f64::from(fluid.specific_weight()) * 4.19;
        assert!((a.force.cast::<f64>() - r.force).norm() / scale < 2e-5, "{} vs {}", a.force, r.force);
        assert!((a.torque.cast::<f64>() - r.torque).norm() / scale < 2e-5, "{} vs {}", a.torque, r.torque);
        assert!((f64::from(a.wetted_area) - r.wetted_area).abs() < 1e-4 * f64::from(a.hull_area));
    }
}

#[test]
fn archimedes_for_a_box_at_its_draft() {
    // A 4 × 1 × 2 m box with its bottom 0.3 m under still water: ρ g V upward through the
    // centre of buoyancy, straight under the centre of mass, so no torque.
    let hull = shapes::cuboid(Vector3::new(2.0f64, 0.5, 1.0), 3).unwrap();
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let fluid = Fluid::fresh_water();
    let pose = BodyPose::new(Isometry3::translation(7.0, 0.2, -3.0), Point3::origin());
    let water = FlatWater::new(0.0);
    let out = scratch.compute_with_pieces(&view, &StepInput::new(pose, &water).fluid(fluid)).unwrap();
    let expected = fluid.specific_weight() * 4.0 * 2.0 * 0.3;
    assert!((out.force - Vector3::new(0.0, expected, 0.0)).norm() < 1e-9 * expected, "{}", out.force);
    assert!(out.torque.norm() < 1e-9 * expected, "{}", out.torque);
    // Wetted: the bottom 8 m² and the sides up to 0.3 m; the waterline is the 12 m rim.
    assert!((out.wetted_area - (8.0 + 0.3 * 12.0)).abs() < 1e-9, "{}", out.wetted_area);
    assert!((out.waterline_length - 12.0).abs() < 1e-9, "{}", out.waterline_length);
    // The pieces are in the world's orientation: the bottom's face down, at depth 0.3 m.
    let bottom: Vec<_> = scratch.submerged(&view).unwrap().iter().filter(|p| p.doubled_area_vector().y < 0.0).collect();
    assert!(!bottom.is_empty());
    for p in bottom {
        assert!(p.depths.iter().all(|&d| (d - 0.3).abs() < 1e-12), "{p:?}");
        assert!(p.points.iter().all(|c| (c.y + 0.5).abs() < 1e-12), "{p:?}");
    }
}

#[test]
fn deterministic_and_same_on_caller_storage() {
    let owned = shapes::wigley(10.0, 1.2, 0.6, 0.5, 30, 8).unwrap();
    let mut storage = vec![TriangleBlock::empty(); owned.as_hull().block_count()];
    let borrowed = Hull::new(owned.vertices(), owned.triangles()).unwrap().with_lanes(&mut storage).unwrap();
    let water = AiryWaves::new(waves(), 0.0, None).unwrap();
    let pose = BodyPose::new(
        Isometry3::from_parts(Translation3::new(1.0, 0.1, 2.0), UnitQuaternion::from_euler_angles(0.2, 0.1, 0.7)),
        Point3::new(0.3, -0.1, 0.0),
    );
    let input = StepInput::new(pose, &water).time(1.5);
    let mut scratch = Scratch::new(&owned.as_hull());
    let a = scratch.compute(&owned.as_hull(), &input).unwrap();
    let b = scratch.compute(&owned.as_hull(), &input).unwrap();
    let n = owned.vertices().len();
    let (mut points, mut heights) = (vec![Point3::origin(); n], vec![0.0; n]);
    let c = compute(&borrowed, &input, &mut vertex_buffers(&mut points, &mut heights), &mut ()).unwrap();
    assert_eq!(a, b);
    assert_eq!(a, c);
    // Pieces into caller slices: the same pieces as the scratch keeps.
    let t = owned.triangles().len();
    let mut blocks = vec![PieceBlock::empty(); borrowed.block_count()];
    let (mut sub, mut wl) = (vec![SubmergedTriangle::default(); 2 * t], vec![WaterlineSegment::default(); t]);
    let mut pieces = PieceBuffers::new(&borrowed, &mut blocks, &mut sub, &mut wl).unwrap();
    let d = compute(&borrowed, &input, &mut vertex_buffers(&mut points, &mut heights), &mut pieces).unwrap();
    assert_eq!(a, d);
    scratch.compute_with_pieces(&owned.as_hull(), &input).unwrap();
    assert_eq!(pieces.submerged(), scratch.submerged(&owned.as_hull()).unwrap());
    assert_eq!(pieces.waterline(), scratch.waterline());
    let counts = pieces.counts();
    assert_eq!((counts.submerged(), counts.waterline), (scratch.piece_counts().submerged(), scratch.waterline().len()));
    assert!(counts.whole > 0 && counts.cut > 0, "{counts:?}");
    // Read back through another hull, or stepped into another hull's buffers: an error, not
    // another hull's corners.
    let other = shapes::wigley(10.0, 1.2, 0.6, 0.5, 30, 8).unwrap();
    assert_eq!(scratch.submerged(&other.as_hull()).unwrap_err(), StepError::PiecesOfAnotherHull);
    let mut pieces_of_other = PieceBuffers::new(&other.as_hull(), &mut blocks, &mut sub, &mut wl).unwrap();
    let e = compute(&borrowed, &input, &mut vertex_buffers(&mut points, &mut heights), &mut pieces_of_other);
    assert_eq!(e.unwrap_err(), StepError::PiecesOfAnotherHull);
    // In still water the buffers are not needed at all.
    let flat = FlatWater::new(0.0);
    let still = StepInput::new(pose, &flat);
    let e = compute(&borrowed, &still, &mut vertex_buffers(&mut [], &mut []), &mut ()).unwrap();
    assert!(e.force.y > 0.0);
}

/// A sink of the caller's own: counts and areas, no storage.
#[derive(Default)]
struct Tally {
    begun: usize,
    pieces: usize,
    segments: usize,
    area: f64,
}

impl PieceSink<f64> for Tally {
    fn begin(&mut self, hull: &Hull<'_, f64>, _frame: &PieceFrame<f64>) -> Result<(), StepError> {
        assert!(!hull.triangles().is_empty());
        self.begun += 1;
        Ok(())
    }
    fn submerged(&mut self, piece: SubmergedTriangle<f64>) {
        self.pieces += 1;
        self.area += piece.area();
    }
    fn waterline(&mut self, _segment: WaterlineSegment<f64>) {
        self.segments += 1;
    }
}

#[test]
fn a_callers_own_sink_gets_every_piece() {
    let hull = shapes::icosphere(1.0, 3).unwrap();
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let water = AiryWaves::new(waves(), 0.0, None).unwrap();
    let pose = BodyPose::new(Isometry3::translation(0.0, 0.1, 0.0), Point3::origin());
    let input = StepInput::new(pose, &water).time(0.7);
    let mut tally = Tally::default();
    let out = scratch.compute_into(&view, &input, &mut tally).unwrap();
    assert_eq!(tally.begun, 1);
    scratch.compute_with_pieces(&view, &input).unwrap();
    assert_eq!((tally.pieces, tally.segments), (scratch.piece_counts().submerged(), scratch.waterline().len()));
    assert!(tally.segments > 0);
    assert!((tally.area - out.wetted_area).abs() < 1e-12 * out.wetted_area);
}

#[test]
fn bad_input_is_a_typed_error() {
    let owned = shapes::icosphere(1.0, 1).unwrap();
    let pose = BodyPose::new(Isometry3::translation(0.0, 0.2, 0.0), Point3::origin());
    let n = owned.vertices().len();
    let (mut points, mut heights) = (vec![Point3::origin(); n], vec![0.0; n]);
    let mut buffers = vertex_buffers(&mut points, &mut heights);
    // A hull without blocks.
    let bare = Hull::new(owned.vertices(), owned.triangles()).unwrap();
    let water = FlatWater::new(0.0);
    let input = StepInput::new(pose, &water);
    let e = compute(&bare, &input, &mut buffers, &mut ()).unwrap_err();
    assert_eq!(e, StepError::NoTriangleBlocks);
    assert!(e.to_string().contains("with_lanes"), "{e}");
    // Too little block storage.
    let mut short = vec![TriangleBlock::empty(); bare.block_count() - 1];
    let e = bare.with_lanes(&mut short).unwrap_err();
    assert_eq!(e, StepError::BufferTooSmall { buffer: BufferKind::TriangleBlocks, needed: 10, got: 9 });
    // A non-finite pose, level and fluid.
    let hull = owned.as_hull();
    let bad_pose = BodyPose::new(Isometry3::translation(f64::NAN, 0.0, 0.0), Point3::origin());
    let e = compute(&hull, &StepInput::new(bad_pose, &water), &mut buffers, &mut ()).unwrap_err();
    assert_eq!(e, StepError::NonFinitePose);
    let infinite = FlatWater::new(f64::INFINITY);
    let e = compute(&hull, &StepInput::new(pose, &infinite), &mut buffers, &mut ());
    assert_eq!(e.unwrap_err(), StepError::NonFiniteWaterHeight { vertex: 0 });
    let bad_fluid = Fluid { density: -1.0, gravity: 9.81 };
    let e = compute(&hull, &input.fluid(bad_fluid), &mut buffers, &mut ()).unwrap_err();
    assert_eq!(e, StepError::InvalidFluid { name: "density" });
    // Too small piece buffers: named, and nothing computed.
    let (t, b) = (hull.triangles().len(), hull.block_count());
    let mut blocks = vec![PieceBlock::empty(); b];
    let (mut sub, mut wl) = (vec![SubmergedTriangle::default(); 2 * t - 1], vec![WaterlineSegment::default(); t]);
    let e =
        compute(&hull, &input, &mut buffers, &mut PieceBuffers::new(&hull, &mut blocks, &mut sub, &mut wl).unwrap())
            .unwrap_err();
    assert_eq!(e, StepError::BufferTooSmall { buffer: BufferKind::Submerged, needed: 2 * t, got: 2 * t - 1 });
    let (mut sub, mut wl) = (vec![SubmergedTriangle::default(); 2 * t], vec![WaterlineSegment::default(); 1]);
    let e =
        compute(&hull, &input, &mut buffers, &mut PieceBuffers::new(&hull, &mut blocks, &mut sub, &mut wl).unwrap())
            .unwrap_err();
    assert_eq!(e, StepError::BufferTooSmall { buffer: BufferKind::Waterline, needed: t, got: 1 });
    let mut few = vec![PieceBlock::empty(); b - 1];
    let mut wl = vec![WaterlineSegment::default(); t];
    let e = compute(&hull, &input, &mut buffers, &mut PieceBuffers::new(&hull, &mut few, &mut sub, &mut wl).unwrap())
        .unwrap_err();
    assert_eq!(e, StepError::BufferTooSmall { buffer: BufferKind::PieceBlocks, needed: b, got: b - 1 });
    // Queried water needs the per-vertex heights, and says so.
    let airy = AiryWaves::new(waves(), 0.0, None).unwrap();
    let mut short_heights = vec![0.0; n - 1];
    let mut points2 = vec![Point3::origin(); n];
    let mut buffers = vertex_buffers(&mut points2, &mut short_heights);
    let e = compute(&hull, &StepInput::new(pose, &airy), &mut buffers, &mut ()).unwrap_err();
    assert_eq!(e, StepError::BufferTooSmall { buffer: BufferKind::Heights, needed: n, got: n - 1 });
    // The hydrostatics query the water from registers: no world points needed, none written.
    let mut heights = vec![0.0; n];
    assert!(compute(&hull, &StepInput::new(pose, &airy), &mut vertex_buffers(&mut [], &mut heights), &mut ()).is_ok());
    // The water's velocity at the vertices needs their world points, and says so.
    let motion =
        BodyMotion { linear_velocity: Vector3::new(2.0, 0.0, 0.0), angular_velocity: Vector3::zeros(), mass: 100.0 };
    let mut velocities = vec![Vector3::zeros(); n];
    let mut history = vec![f64::NAN; hull.triangles().len()];
    let mut buffers = StepBuffers {
        points_ws: &mut [],
        heights: &mut heights,
        water_velocities: &mut velocities,
        previous_flux: &mut history,
        wave_grid: &mut [],
    };
    let moving = StepInput::new(pose, &airy).dt(0.01).motion(motion).params(HydrodynamicParams::default());
    let e = compute(&hull, &moving, &mut buffers, &mut ());
    assert_eq!(e.unwrap_err(), StepError::BufferTooSmall { buffer: BufferKind::PointsWorld, needed: n, got: 0 });
    // A grid the hull is outside of: the water's error, not a wrong force.
    let grid = HeightField::allocate(5, 5, [100.0, 100.0], 0.5, 0.0).unwrap();
    let mut scratch = Scratch::new(&hull);
    let e = scratch.compute(&hull, &StepInput::new(pose, &grid)).unwrap_err();
    assert!(matches!(e, StepError::Water(_)), "{e:?}");
    // A body so deep that the pressure overflows: an error with and without pieces.
    let abyss = BodyPose::new(Isometry3::translation(0.0, -1.5e308, 0.0), Point3::origin());
    let e = scratch.compute(&hull, &StepInput::new(abyss, &water));
    assert_eq!(e.unwrap_err(), StepError::NonFiniteResult);
    let e = scratch.compute_with_pieces(&hull, &StepInput::new(abyss, &water));
    assert_eq!(e.unwrap_err(), StepError::NonFiniteResult);
    assert_eq!(scratch.piece_counts().submerged(), 0, "no pieces kept from a failed step");
}

/// Every hydrodynamic term on (damping, viscous, pressure drag, suction, slamming, air with
/// a wind), moving and turning, 40 steps so that slamming has a history: with a sink and
/// without, every kind of force is the same to the bit, and so is the slamming history
/// left behind; and the kept pieces still give the hydrostatic wrench.
fn compare_every_force<W: WaterSurface<f64>>(label: &str, water: &W) {
    for (seed, (name, hull)) in hulls().iter().enumerate() {
        let view = hull.as_hull();
        let props = *view.properties();
        let size = (props.bounds_max - props.bounds_min).norm();
        let fluid = Fluid::sea_water();
        let params = HydrodynamicParams {
            damping: Some(Damping::from_decay_time(1000.0, 500.0, 5.0)),
            air: Some(AirResistance { density: 1.225, coefficient: 0.8, wind: Vector3::new(-8.0, 0.0, 3.0) }),
            ..HydrodynamicParams::default()
        };
        let (mut with, mut without) = (Scratch::new(&view), Scratch::new(&view));
        let mut rng = Rng(100 + seed as u64);
        let mut crossing = 0;
        let mut acted = [false; ForceKind::COUNT];
        for step in 0..40 {
            let mut position = rng.pose(Vector3::new(5.0, 0.0, 5.0));
            let centroid_y = (position.rotation * props.centroid.coords).y;
            position.translation.vector.y = rng.range(-0.2, 0.2) * size - centroid_y;
            let pose = BodyPose::new(position, props.centroid);
            let motion = BodyMotion {
                linear_velocity: Vector3::new(rng.range(-5.0, 5.0), rng.range(-2.0, 2.0), rng.range(-5.0, 5.0)),
                angular_velocity: Vector3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)),
                mass: 1000.0,
            };
            let input = StepInput::new(pose, water).time(step as f64 * 0.05).dt(0.05).motion(motion).params(params);
            let a = with.compute_with_pieces(&view, &input).unwrap();
            let b = without.compute(&view, &input).unwrap();
            assert_eq!(a, b, "{label}, {name}, step {step}");
            crossing += usize::from(!with.waterline().is_empty());
            check_pieces(&with, &view, &a, fluid.specific_weight());
            for (kind, w) in a.breakdown.iter() {
                acted[kind.index()] |= w.force.norm() > 0.0;
            }
        }
        assert_eq!(with.buffers().previous_flux.to_vec(), without.buffers().previous_flux.to_vec());
        assert!(crossing > 20, "{label}, {name}: {crossing} of 40 steps cross the surface");
        // The terms did act (a test of nothing would pass too).
        for kind in ForceKind::ALL {
            // Radiation is the integrator adapter's (hull-core leaves it zero).
            let silent = [ForceKind::Slamming, ForceKind::Radiation].contains(&kind);
            assert!(acted[kind.index()] || silent, "{label}, {name}: {kind} never acted");
        }
    }
}

#[test]
fn every_force_is_the_same_with_and_without_pieces() {
    compare_every_force("flat", &FlatWater::new(0.0));
    compare_every_force("current", &WithCurrent::new(FlatWater::new(0.0), Vector3::new(1.5, 0.0, -0.5)));
    // Waves: the water's velocity per vertex, interpolated over each piece.
    compare_every_force("airy", &AiryWaves::new(waves(), 0.0, None).unwrap());
    compare_every_force(
        "gerstner in a current",
        &WithCurrent::new(GerstnerWaves::new(waves(), 0.0, 0.7).unwrap(), Vector3::new(0.5, 0.0, 0.0)),
    );
}

/// Pieces set apart with `Scratch::swap_pieces` stay those of their step while the scratch
/// computes others, and read as a fresh scratch's of that step; the scratch holds none after
/// the swap, and storage made for a smaller hull is refused at the next step, not overrun.
#[test]
fn pieces_set_apart_outlive_later_steps() {
    use hull_core::KeptPieces;
    let owned = shapes::wigley(10.0, 1.2, 0.6, 0.5, 30, 8).unwrap();
    let hull = owned.as_hull();
    let water = AiryWaves::new(waves(), 0.0, None).unwrap();
    let pose = |heel: f64, y: f64| {
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), heel);
        BodyPose::new(Isometry3::from_parts(Translation3::new(0.0, y, 0.0), rotation), owned.properties().centroid)
    };
    let (first, second) = (pose(0.3, -0.1), pose(-0.5, 0.2));
    let mut scratch = Scratch::new(&hull);
    let mut kept = KeptPieces::new(&hull);
    scratch.compute_with_pieces(&hull, &StepInput::new(first, &water).time(0.7)).unwrap();
    let counts = scratch.piece_counts();
    scratch.swap_pieces(&mut kept);
    assert_eq!(scratch.piece_counts().submerged() + scratch.waterline().len(), 0);
    assert_eq!(scratch.submerged(&hull).unwrap().into_iter().count(), 0);
    scratch.compute_with_pieces(&hull, &StepInput::new(second, &water).time(0.7)).unwrap();
    assert_ne!(scratch.waterline(), kept.waterline());
    let mut fresh = Scratch::new(&hull);
    fresh.compute_with_pieces(&hull, &StepInput::new(first, &water).time(0.7)).unwrap();
    assert_eq!(kept.counts(), counts);
    assert!(counts.whole > 0 && counts.cut > 0, "{counts:?}");
    assert_eq!(kept.submerged(&hull).unwrap(), fresh.submerged(&hull).unwrap());
    assert_eq!(kept.waterline(), fresh.waterline());
    let other = shapes::wigley(10.0, 1.2, 0.6, 0.5, 10, 4).unwrap();
    assert_eq!(kept.submerged(&other.as_hull()).unwrap_err(), StepError::PiecesOfAnotherHull);
    let mut small = KeptPieces::new(&other.as_hull());
    scratch.swap_pieces(&mut small);
    let e = scratch.compute_with_pieces(&hull, &StepInput::new(first, &water)).unwrap_err();
    assert!(matches!(e, StepError::BufferTooSmall { buffer: BufferKind::PieceBlocks, .. }), "{e:?}");
}

/// `Submerged::displacement`, summed a block at a time in the body frame, is
/// `Displacement::from_submerged` of the same pieces read one by one, to rounding: several
/// hulls, random poses (centres of mass off the centroid), still water (the heights' plane)
/// and waves (heights per corner), f64 and f32; with nothing under water it is zero.
#[test]
fn block_displacement_is_the_pieces_displacement() {
    let mut rng = Rng(0xd15b);
    let airy = AiryWaves::new(waves(), 0.0, None).unwrap();
    let flat = FlatWater::new(0.0);
    let (mut worst, mut worst32) = (0.0f64, 0.0f64);
    for (name, hull) in hulls() {
        let props = *hull.properties();
        let size = (props.bounds_max - props.bounds_min).norm();
        let single =
            OwnedHull::new(hull.vertices().iter().map(|p| p.cast::<f32>()).collect(), hull.triangles().to_vec())
                .unwrap();
        let (mut scratch, mut scratch32) = (Scratch::new(&hull.as_hull()), Scratch::new(&single.as_hull()));
        for i in 0..40 {
            let pose = near_surface(&mut rng, &props, 0.0);
            let waters: [&dyn WaterSurface<f64>; 2] = [&flat, &airy];
            for water in waters {
                scratch.compute_with_pieces(&hull.as_hull(), &StepInput::new(pose, water).time(1.3)).unwrap();
                let pieces = scratch.submerged(&hull.as_hull()).unwrap();
                let (fast, slow) = (pieces.displacement(), Displacement::from_submerged(pieces));
                let scale = props.volume.abs().max(1e-300);
                let e = ((fast.volume - slow.volume).abs() / scale)
                    .max((fast.center - slow.center).norm() * slow.volume.abs() / (scale * size));
                assert!(e < 1e-12, "{name} pose {i}: {fast:?} vs {slow:?}");
                worst = worst.max(e);
            }
            let pose32 = BodyPose::new(pose.position.cast::<f32>(), pose.center_of_mass.cast::<f32>());
            let flat32 = FlatWater::new(0.0f32);
            scratch32.compute_with_pieces(&single.as_hull(), &StepInput::new(pose32, &flat32)).unwrap();
            let pieces = scratch32.submerged(&single.as_hull()).unwrap();
            let (fast, slow) = (pieces.displacement(), Displacement::from_submerged(pieces));
            let scale = props.volume.abs() as f32;
            let e = ((fast.volume - slow.volume).abs() / scale)
                .max((fast.center - slow.center).norm() * slow.volume.abs() / (scale * size as f32));
            assert!(e < 1e-4, "{name} f32 pose {i}: {fast:?} vs {slow:?}");
            worst32 = worst32.max(f64::from(e));
        }
        // Out of the water: nothing, not a NaN.
        let above = BodyPose::new(Isometry3::translation(0.0, 10.0 * size, 0.0), props.centroid);
        scratch.compute_with_pieces(&hull.as_hull(), &StepInput::new(above, &flat)).unwrap();
        let none = scratch.submerged(&hull.as_hull()).unwrap().displacement();
        assert_eq!((none.volume, none.center), (0.0, Vector3::zeros()));
    }
    assert!(worst > 0.0 || worst32 > 0.0, "the two sums agree bit for bit everywhere: is one reading the other?");
}
