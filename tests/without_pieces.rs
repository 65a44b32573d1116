//! The step without pieces (`compute_hydrostatics_without_pieces`: triangle blocks in the body
//! frame, no pieces written) against the full step, which the other tests hold to
//! Archimedes, trimesh and the closed forms: the same force, torque, wetted area and
//! waterline length, to rounding, on several hulls, at random poses, in every kind of water;
//! its own errors; no allocation; and the hull built on caller storage (`Hull::with_lanes`).

use hull_core::body_lanes::TriangleBlock;
use hull_core::nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use hull_core::water::{AiryWaves, FlatWater, GerstnerWaves, HeightField, WaterSurface, WaveComponent, WithCurrent};
use hull_core::{
    BodyPose, BufferKind, Fluid, Hull, OwnedHull, Scratch, StepBuffers, StepError, compute_hydrostatics_without_pieces,
    shapes,
};
use hull_validation::Rng;

/// Buffers with only the per-vertex points and heights, the ones the steps without pieces
/// read in queried water.
fn vertex_buffers<'a>(points_ws: &'a mut [Point3<f64>], heights: &'a mut [f64]) -> StepBuffers<'a, f64> {
    StepBuffers {
        points_ws,
        points_rel: &mut [],
        heights,
        water_velocities: &mut [],
        submerged: &mut [],
        waterline: &mut [],
        previous_flux: &mut [],
    }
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

/// Both steps at `count` random poses near the surface; the largest differences, relative
/// to the scale of the force (ρ g V) and of the torque (ρ g V times the hull's size).
fn compare<W: WaterSurface<f64>>(hull: &OwnedHull<f64>, water: &W, level: f64, seed: u64, count: usize) -> [f64; 4] {
    let view = hull.as_hull();
    let props = *view.properties();
    let size = (props.bounds_max - props.bounds_min).norm();
    let fluid = Fluid::sea_water();
    let force_scale = fluid.specific_weight() * props.volume.abs().max(size * size * size * 1e-3);
    let mut full = Scratch::new(&view);
    let mut fast = Scratch::new(&view);
    let mut rng = Rng(seed);
    let mut worst = [0.0f64; 4];
    let mut crossing = 0;
    for _ in 0..count {
        let mut position = rng.pose(Vector3::new(5.0, 0.0, 5.0));
        // The centroid within a fifth of the size of the mean surface: most poses cross it.
        let centroid_y = (position.rotation * props.centroid.coords).y;
        position.translation.vector.y = level + rng.range(-0.2, 0.2) * size - centroid_y;
        let com = props.centroid + Vector3::new(rng.range(-0.2, 0.2), rng.range(-0.2, 0.2), 0.0) * size;
        let pose = BodyPose::new(position, com);
        let t = rng.range(0.0, 10.0);
        let a = full.compute_hydrostatics(&view, &pose, water, t, &fluid).unwrap();
        let b = fast.compute_hydrostatics_without_pieces(&view, &pose, water, t, &fluid).unwrap();
        assert_eq!((b.submerged_count, b.waterline_count), (0, 0));
        assert!(fast.submerged().is_empty() && fast.waterline().is_empty());
        assert_eq!(a.center_of_mass, b.center_of_mass);
        assert_eq!(a.hull_area, b.hull_area);
        let d = [
            (a.force - b.force).norm() / force_scale,
            (a.torque - b.torque).norm() / (force_scale * size),
            (a.wetted_area - b.wetted_area).abs() / props.area,
            (a.waterline_length - b.waterline_length).abs() / size,
        ];
        for (w, x) in worst.iter_mut().zip(d) {
            *w = w.max(x);
        }
        crossing += usize::from(a.waterline_count > 0);
        // The breakdown: hydrostatics only.
        assert_eq!(b.breakdown.total(), hull_core::Wrench { force: b.force, torque: b.torque });
    }
    // The poses exercise the cut: most of them cross the surface.
    assert!(crossing > count / 2, "{crossing} of {count} poses cross the surface");
    worst
}

fn assert_agree<W: WaterSurface<f64>>(label: &str, water: &W, level: f64) {
    for (seed, (name, hull)) in hulls().iter().enumerate() {
        let worst = compare(hull, water, level, 17 + seed as u64, 60);
        // Rounding only (2e-15 at worst when written): the same integrals in another
        // frame and order.
        assert!(worst.iter().all(|&w| w < 1e-13), "{label}, {name}: force, torque, area, waterline {worst:?}");
    }
}

#[test]
fn agrees_with_the_full_step_in_still_water() {
    assert_agree("flat", &FlatWater::new(0.0), 0.0);
    assert_agree("flat at 2.5 m", &FlatWater::new(2.5), 2.5);
    // A current changes nothing hydrostatic, and keeps the still-water path.
    assert_agree("current", &WithCurrent::new(FlatWater::new(-1.0), Vector3::new(1.0, 0.0, 0.5)), -1.0);
}

#[test]
fn agrees_with_the_full_step_in_waves_and_grids() {
    assert_agree("airy", &AiryWaves::new(waves(), 0.0, None).unwrap(), 0.0);
    assert_agree("gerstner", &GerstnerWaves::new(waves(), 0.0, 0.7).unwrap(), 0.0);
    let mut grid = HeightField::allocate(129, 129, [-16.0f64, -16.0], 0.25, 0.0).unwrap();
    grid.fill(|x: f64, z: f64| 0.2 * (0.7 * x).sin() * (0.4 * z).cos()).unwrap();
    let hull = shapes::icosphere(1.0, 3).unwrap();
    let worst = compare(&hull, &grid, 0.0, 5, 60);
    assert!(worst.iter().all(|&w| w < 1e-13), "height field: {worst:?}");
}

#[test]
fn f32_agrees_to_its_rounding() {
    let hull64 = shapes::icosphere(1.0, 4).unwrap();
    let hull = OwnedHull::<f32>::new(
        hull64.vertices().iter().map(|p| p.map(|c| c as f32)).collect(),
        hull64.triangles().to_vec(),
    )
    .unwrap();
    let view = hull.as_hull();
    let (mut full, mut fast) = (Scratch::new(&view), Scratch::new(&view));
    let fluid = Fluid::<f32>::sea_water();
    let mut rng = Rng(3);
    for _ in 0..40 {
        let q = rng.rotation();
        let rotation = UnitQuaternion::new_normalize(q.quaternion().cast::<f32>());
        let y = rng.range(-0.8, 0.8) as f32;
        let pose = BodyPose::new(Isometry3::from_parts(Translation3::new(3.0, y, -2.0), rotation), Point3::origin());
        let water = FlatWater::new(0.0f32);
        let a = full.compute_hydrostatics(&view, &pose, &water, 0.0, &fluid).unwrap();
        let b = fast.compute_hydrostatics_without_pieces(&view, &pose, &water, 0.0, &fluid).unwrap();
        // ρ g V of the whole sphere is the force's scale; f32 sums of 5 120 triangles.
        let scale = fluid.specific_weight() * 4.19;
        assert!((a.force - b.force).norm() / scale < 2e-5, "{} vs {}", a.force, b.force);
        assert!((a.torque - b.torque).norm() / scale < 2e-5, "{} vs {}", a.torque, b.torque);
        assert!((a.wetted_area - b.wetted_area).abs() < 1e-4 * a.hull_area);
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
    let out = scratch.compute_hydrostatics_without_pieces(&view, &pose, &FlatWater::new(0.0), 0.0, &fluid).unwrap();
    let expected = fluid.specific_weight() * 4.0 * 2.0 * 0.3;
    assert!((out.force - Vector3::new(0.0, expected, 0.0)).norm() < 1e-9 * expected, "{}", out.force);
    assert!(out.torque.norm() < 1e-9 * expected, "{}", out.torque);
    // Wetted: the bottom 8 m² and the sides up to 0.3 m; the waterline is the 12 m rim.
    assert!((out.wetted_area - (8.0 + 0.3 * 12.0)).abs() < 1e-9, "{}", out.wetted_area);
    assert!((out.waterline_length - 12.0).abs() < 1e-9, "{}", out.waterline_length);
}

#[test]
fn deterministic_and_same_on_caller_storage() {
    let owned = shapes::wigley(10.0, 1.2, 0.6, 0.5, 30, 8).unwrap();
    let mut storage = vec![TriangleBlock::empty(); owned.as_hull().block_count()];
    let borrowed = Hull::new(owned.vertices(), owned.triangles()).unwrap().with_lanes(&mut storage).unwrap();
    let water = AiryWaves::new(waves(), 0.0, None).unwrap();
    let fluid = Fluid::sea_water();
    let pose = BodyPose::new(
        Isometry3::from_parts(Translation3::new(1.0, 0.1, 2.0), UnitQuaternion::from_euler_angles(0.2, 0.1, 0.7)),
        Point3::new(0.3, -0.1, 0.0),
    );
    let mut scratch = Scratch::new(&owned.as_hull());
    let a = scratch.compute_hydrostatics_without_pieces(&owned.as_hull(), &pose, &water, 1.5, &fluid).unwrap();
    let b = scratch.compute_hydrostatics_without_pieces(&owned.as_hull(), &pose, &water, 1.5, &fluid).unwrap();
    let n = owned.vertices().len();
    let (mut points, mut heights) = (vec![Point3::origin(); n], vec![0.0; n]);
    let mut buffers = vertex_buffers(&mut points, &mut heights);
    let c = compute_hydrostatics_without_pieces(&borrowed, &pose, &water, 1.5, &fluid, &mut buffers).unwrap();
    assert_eq!(a, b);
    assert_eq!(a, c);
    // In still water the buffers are not needed at all.
    let mut empty = vertex_buffers(&mut [], &mut []);
    let d =
        compute_hydrostatics_without_pieces(&borrowed, &pose, &FlatWater::new(0.0), 0.0, &fluid, &mut empty).unwrap();
    assert!(d.force.y > 0.0);
}

#[test]
fn bad_input_is_a_typed_error() {
    let owned = shapes::icosphere(1.0, 1).unwrap();
    let fluid = Fluid::sea_water();
    let pose = BodyPose::new(Isometry3::translation(0.0, 0.2, 0.0), Point3::origin());
    let n = owned.vertices().len();
    let (mut points, mut heights) = (vec![Point3::origin(); n], vec![0.0; n]);
    let mut buffers = vertex_buffers(&mut points, &mut heights);
    // A hull without blocks.
    let bare = Hull::new(owned.vertices(), owned.triangles()).unwrap();
    let water = FlatWater::new(0.0);
    let e = compute_hydrostatics_without_pieces(&bare, &pose, &water, 0.0, &fluid, &mut buffers).unwrap_err();
    assert_eq!(e, StepError::NoTriangleBlocks);
    assert!(e.to_string().contains("with_lanes"), "{e}");
    // Too little block storage.
    let mut short = vec![TriangleBlock::empty(); bare.block_count() - 1];
    let e = bare.with_lanes(&mut short).unwrap_err();
    assert_eq!(e, StepError::BufferTooSmall { buffer: BufferKind::TriangleBlocks, needed: 10, got: 9 });
    // A non-finite pose, level and fluid; a water that cannot answer for a vertex.
    let hull = owned.as_hull();
    let bad_pose = BodyPose::new(Isometry3::translation(f64::NAN, 0.0, 0.0), Point3::origin());
    let e = compute_hydrostatics_without_pieces(&hull, &bad_pose, &water, 0.0, &fluid, &mut buffers).unwrap_err();
    assert_eq!(e, StepError::NonFinitePose);
    let e =
        compute_hydrostatics_without_pieces(&hull, &pose, &FlatWater::new(f64::INFINITY), 0.0, &fluid, &mut buffers);
    assert_eq!(e.unwrap_err(), StepError::NonFiniteWaterHeight { vertex: 0 });
    let bad_fluid = Fluid { density: -1.0, gravity: 9.81 };
    let e = compute_hydrostatics_without_pieces(&hull, &pose, &water, 0.0, &bad_fluid, &mut buffers).unwrap_err();
    assert_eq!(e, StepError::InvalidFluid { name: "density" });
    // Queried water needs the per-vertex buffers, and says which is short.
    let airy = AiryWaves::new(waves(), 0.0, None).unwrap();
    let mut short_heights = vec![0.0; n - 1];
    let mut points2 = vec![Point3::origin(); n];
    let mut buffers = vertex_buffers(&mut points2, &mut short_heights);
    let e = compute_hydrostatics_without_pieces(&hull, &pose, &airy, 0.0, &fluid, &mut buffers).unwrap_err();
    assert_eq!(e, StepError::BufferTooSmall { buffer: BufferKind::Heights, needed: n, got: n - 1 });
    // The hydrostatics query the water from registers: no world points needed, none written.
    let mut heights = vec![0.0; n];
    let mut no_points = vertex_buffers(&mut [], &mut heights);
    assert!(compute_hydrostatics_without_pieces(&hull, &pose, &airy, 0.0, &fluid, &mut no_points).is_ok());
    // The water's velocity at the vertices needs their world points, and says so.
    {
        use hull_core::{BodyMotion, HydrodynamicParams, compute_forces_without_pieces};
        let motion = BodyMotion {
            linear_velocity: Vector3::new(2.0, 0.0, 0.0),
            angular_velocity: Vector3::zeros(),
            mass: 100.0,
        };
        let params = HydrodynamicParams::default();
        let mut velocities = vec![Vector3::zeros(); n];
        let mut history = vec![f64::NAN; hull.triangles().len()];
        let mut buffers = StepBuffers {
            points_ws: &mut [],
            points_rel: &mut [],
            heights: &mut heights,
            water_velocities: &mut velocities,
            submerged: &mut [],
            waterline: &mut [],
            previous_flux: &mut history,
        };
        let e = compute_forces_without_pieces(&hull, &pose, &motion, &airy, 0.0, 0.01, &fluid, &params, &mut buffers);
        assert_eq!(e.unwrap_err(), StepError::BufferTooSmall { buffer: BufferKind::PointsWorld, needed: n, got: 0 });
    }
    // A grid the hull is outside of: the water's error, not a wrong force.
    let grid = HeightField::allocate(5, 5, [100.0, 100.0], 0.5, 0.0).unwrap();
    let mut scratch = Scratch::new(&hull);
    let e = scratch.compute_hydrostatics_without_pieces(&hull, &pose, &grid, 0.0, &fluid).unwrap_err();
    assert!(matches!(e, StepError::Water(_)), "{e:?}");
    // A body so deep that the pressure overflows: an error from both steps, not a force.
    let abyss = BodyPose::new(Isometry3::translation(0.0, -1.5e308, 0.0), Point3::origin());
    let e = scratch.compute_hydrostatics_without_pieces(&hull, &abyss, &water, 0.0, &fluid);
    assert_eq!(e.unwrap_err(), StepError::NonFiniteResult);
    let e = scratch.compute_hydrostatics(&hull, &abyss, &water, 0.0, &fluid);
    assert_eq!(e.unwrap_err(), StepError::NonFiniteResult);
}

/// Every hydrodynamic term on (damping, viscous, pressure drag, suction, slamming, air with
/// a wind), moving and turning, several steps so that slamming has a history: both steps
/// give every kind of force to rounding, and leave the same slamming history (the step
/// without pieces given no `points_rel`).
fn compare_every_force<W: WaterSurface<f64>>(label: &str, water: &W) {
    use hull_core::hydrodynamics::{AirResistance, Damping};
    use hull_core::{BodyMotion, HydrodynamicParams};
    for (seed, (name, hull)) in hulls().iter().enumerate() {
        let view = hull.as_hull();
        let props = *view.properties();
        let size = (props.bounds_max - props.bounds_min).norm();
        let fluid = Fluid::sea_water();
        let scale = fluid.specific_weight() * props.volume.abs().max(size * size * size * 1e-3);
        let params = HydrodynamicParams {
            damping: Some(Damping::from_decay_time(1000.0, 500.0, 5.0)),
            air: Some(AirResistance { density: 1.225, coefficient: 0.8, wind: Vector3::new(-8.0, 0.0, 3.0) }),
            ..HydrodynamicParams::default()
        };
        let (mut full, mut fast) = (Scratch::new(&view), Scratch::new(&view));
        let mut rng = Rng(100 + seed as u64);
        let mut crossing = 0;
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
            let t = step as f64 * 0.05;
            let a = full.compute_forces(&view, &pose, &motion, water, t, 0.05, &fluid, &params).unwrap();
            // Through the caller's buffers without the relative points, which the step without
            // pieces neither reads nor writes.
            let mut buffers = fast.buffers();
            buffers.points_rel = &mut [];
            let b = hull_core::compute_forces_without_pieces(
                &view,
                &pose,
                &motion,
                water,
                t,
                0.05,
                &fluid,
                &params,
                &mut buffers,
            )
            .unwrap();
            crossing += usize::from(a.waterline_count > 0);
            assert_eq!((b.submerged_count, b.waterline_count), (0, 0));
            for ((kind, wa), (_, wb)) in a.breakdown.kinds().iter().zip(b.breakdown.kinds()) {
                let df = (wa.force - wb.force).norm() / scale;
                let dt = (wa.torque - wb.torque).norm() / (scale * size);
                assert!(df < 1e-12 && dt < 1e-12, "{label}, {name}, step {step}, {kind}: {df:e} {dt:e}");
            }
            assert!((a.wetted_area - b.wetted_area).abs() < 1e-12 * props.area);
            assert!((a.waterline_length - b.waterline_length).abs() < 1e-12 * size);
        }
        assert!(crossing > 20, "{label}, {name}: {crossing} of 40 steps cross the surface");
        // The terms did act (a test of nothing would pass too).
        let last = full
            .compute_forces(
                &view,
                &BodyPose::new(Isometry3::translation(0.0, -props.centroid.y, 0.0), props.centroid),
                &BodyMotion {
                    linear_velocity: Vector3::new(3.0, -1.0, 0.0),
                    angular_velocity: Vector3::zeros(),
                    mass: 1000.0,
                },
                water,
                2.0,
                0.05,
                &fluid,
                &params,
            )
            .unwrap();
        assert!(last.breakdown.viscous.force.norm() > 0.0 && last.breakdown.air.force.norm() > 0.0, "{name}");
    }
}

#[test]
fn every_force_agrees_with_the_full_step() {
    compare_every_force("flat", &FlatWater::new(0.0));
    compare_every_force("current", &WithCurrent::new(FlatWater::new(0.0), Vector3::new(1.5, 0.0, -0.5)));
    // Waves: the water's velocity per vertex, interpolated over each piece.
    compare_every_force("airy", &AiryWaves::new(waves(), 0.0, None).unwrap());
    compare_every_force(
        "gerstner in a current",
        &WithCurrent::new(GerstnerWaves::new(waves(), 0.0, 0.7).unwrap(), Vector3::new(0.5, 0.0, 0.0)),
    );
}
