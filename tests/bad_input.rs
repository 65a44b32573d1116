//! Bad input gets a typed error that names the problem, never a panic or a NaN.

use hull_core::clip::{SubmergedTriangle, WaterlineSegment};
use hull_core::nalgebra::{self, Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use hull_core::water::{AiryWaves, FlatWater, HeightField, SeaState, WaterSurface, WaveComponent};
use hull_core::{
    BodyMotion, BodyPose, BufferKind, Fluid, Hull, HydrodynamicParams, MeshError, OwnedHull, PieceBuffers, Scratch,
    StepBuffers, StepError, StepInput, WaterError, compute, shapes,
};

fn unit_box() -> OwnedHull<f64> {
    shapes::cuboid(Vector3::new(0.5, 0.5, 0.5), 1).unwrap()
}

#[test]
fn mesh_errors_name_the_offender() {
    let p = [Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)];
    assert_eq!(Hull::<f64>::new(&p, &[]).unwrap_err(), MeshError::Empty);
    assert_eq!(Hull::<f64>::new(&[], &[[0, 1, 2]]).unwrap_err(), MeshError::Empty);
    assert_eq!(
        Hull::new(&p, &[[0, 1, 2], [0, 2, 7]]).unwrap_err(),
        MeshError::IndexOutOfRange { triangle: 1, corner: 2, index: 7, vertex_count: 3 }
    );
    let mut bad = p;
    bad[1].y = f64::NAN;
    assert_eq!(Hull::new(&bad, &[[0, 1, 2]]).unwrap_err(), MeshError::NonFiniteVertex { vertex: 1 });
    bad[1].y = f64::INFINITY;
    assert_eq!(Hull::new(&bad, &[[0, 1, 2]]).unwrap_err(), MeshError::NonFiniteVertex { vertex: 1 });
    let message = MeshError::IndexOutOfRange { triangle: 1, corner: 2, index: 7, vertex_count: 3 }.to_string();
    assert!(message.contains("triangle 1") && message.contains("index 7"), "{message}");
}

#[test]
fn topology_checks_name_the_edge() {
    let cube = unit_box();
    cube.as_hull().check_watertight_outward().unwrap();
    // Open: drop the last triangle.
    let open = OwnedHull::new(cube.vertices().to_vec(), cube.triangles()[..11].to_vec()).unwrap();
    let err = open.as_hull().check_closed_alloc().unwrap_err();
    assert!(matches!(err, MeshError::OpenEdge { .. }), "{err}");
    // Inconsistent: flip one triangle.
    let mut flipped = cube.triangles().to_vec();
    flipped[3].swap(1, 2);
    let inconsistent = OwnedHull::new(cube.vertices().to_vec(), flipped).unwrap();
    let err = inconsistent.as_hull().check_closed_alloc().unwrap_err();
    let MeshError::InconsistentOrientation { triangles, .. } = err else { panic!("{err}") };
    assert!(triangles.contains(&3), "{err}");
    // Inward: flip them all.
    let inward: Vec<_> = cube.triangles().iter().map(|t| [t[0], t[2], t[1]]).collect();
    let inward = OwnedHull::new(cube.vertices().to_vec(), inward).unwrap();
    inward.as_hull().check_closed_alloc().unwrap();
    assert!(
        matches!(inward.as_hull().check_outward(), Err(MeshError::InwardFacing { signed_volume }) if (signed_volume + 1.0).abs() < 1e-12)
    );
    // Non-manifold: the same triangle twice.
    let mut doubled = cube.triangles().to_vec();
    doubled.push(doubled[0]);
    doubled.push([doubled[0][0], doubled[0][2], doubled[0][1]]);
    let err = OwnedHull::new(cube.vertices().to_vec(), doubled).unwrap().as_hull().check_closed_alloc().unwrap_err();
    assert!(matches!(err, MeshError::NonManifoldEdge { triangle_count: 3.., .. }), "{err}");
    // Too-small scratch is an error, not a panic.
    let mut scratch = [Default::default(); 4];
    assert_eq!(
        cube.as_hull().check_closed(&mut scratch).unwrap_err(),
        MeshError::BufferTooSmall { needed: 36, got: 4 }
    );
}

#[test]
fn degenerate_triangles_are_counted_and_harmless() {
    let cube = unit_box();
    let mut triangles = cube.triangles().to_vec();
    triangles.push([0, 0, 1]); // repeated index
    let mut vertices = cube.vertices().to_vec();
    vertices.push(nalgebra_center(&vertices[0], &vertices[1]));
    let mid = vertices.len() as u32 - 1;
    triangles.push([0, 1, mid]); // zero area: its corners are collinear
    let hull = OwnedHull::new(vertices, triangles).unwrap();
    assert_eq!(hull.properties().degenerate_triangles, 2);
    assert_eq!(hull.as_hull().degenerate_triangles().collect::<Vec<_>>(), vec![12, 13]);
    let mut scratch = Scratch::new(&hull.as_hull());
    let out = scratch
        .compute_with_pieces(
            &hull.as_hull(),
            &StepInput::new(
                BodyPose::new(Isometry3::translation(0.0, -2.0, 0.0), Point3::origin()),
                &FlatWater::new(0.0),
            ),
        )
        .unwrap();
    assert!((out.force.y - Fluid::<f64>::sea_water().specific_weight()).abs() < 1e-9);
}

fn nalgebra_center(a: &Point3<f64>, b: &Point3<f64>) -> Point3<f64> {
    nalgebra::center(a, b)
}

#[test]
fn step_errors() {
    let cube = unit_box();
    let hull = cube.as_hull();
    let fluid = Fluid::sea_water();
    let water = FlatWater::new(0.0);
    let mut scratch = Scratch::new(&hull);
    let good = BodyPose::new(Isometry3::identity(), Point3::origin());
    // NaN pose, NaN centre of mass, non-unit quaternion, NaN time.
    let nan_pose = BodyPose::new(Isometry3::translation(f64::NAN, 0.0, 0.0), Point3::origin());
    assert_eq!(
        scratch.compute_with_pieces(&hull, &StepInput::new(nan_pose, &water).fluid(fluid)).unwrap_err(),
        StepError::NonFinitePose
    );
    let nan_com = BodyPose::new(Isometry3::identity(), Point3::new(0.0, f64::NAN, 0.0));
    assert_eq!(
        scratch.compute_with_pieces(&hull, &StepInput::new(nan_com, &water).fluid(fluid)).unwrap_err(),
        StepError::NonFinitePose
    );
    let stretched = Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::new_unchecked(Quaternion::new(2.0, 0.0, 0.0, 0.0)),
    );
    let err = scratch
        .compute_with_pieces(&hull, &StepInput::new(BodyPose::new(stretched, Point3::origin()), &water).fluid(fluid));
    assert_eq!(err.unwrap_err(), StepError::NonFinitePose);
    assert_eq!(
        scratch.compute_with_pieces(&hull, &StepInput::new(good, &water).time(f64::NAN).fluid(fluid)).unwrap_err(),
        StepError::NonFinitePose
    );
    // Bad fluid.
    let negative = Fluid { density: -1.0, gravity: 9.81 };
    assert_eq!(
        scratch.compute_with_pieces(&hull, &StepInput::new(good, &water).fluid(negative)).unwrap_err(),
        StepError::InvalidFluid { name: "density" }
    );
    let nan_g = Fluid { density: 1000.0, gravity: f64::NAN };
    assert_eq!(
        scratch.compute_with_pieces(&hull, &StepInput::new(good, &water).fluid(nan_g)).unwrap_err(),
        StepError::InvalidFluid { name: "gravity" }
    );
    // Water that answers NaN: the error names the vertex.
    struct Broken;
    impl WaterSurface<f64> for Broken {
        fn elevation(&self, x: f64, _z: f64, _t: f64) -> Result<f64, WaterError> {
            Ok(if x > 0.0 { f64::NAN } else { 0.0 })
        }
    }
    let err = scratch.compute_with_pieces(&hull, &StepInput::new(good, &Broken).fluid(fluid)).unwrap_err();
    let StepError::NonFiniteWaterHeight { vertex } = err else { panic!("{err}") };
    assert!(hull.vertices()[vertex].x > 0.0);
    // Overflow: a density so large that ρ g V is infinite.
    let huge = Fluid { density: f64::MAX, gravity: 9.81 };
    assert_eq!(
        scratch
            .compute_with_pieces(
                &hull,
                &StepInput::new(BodyPose::new(Isometry3::translation(0.0, -5.0, 0.0), Point3::origin()), &water)
                    .fluid(huge)
            )
            .unwrap_err(),
        StepError::NonFiniteResult
    );
    // After errors the scratch reports no pieces, and a good step still works.
    assert_eq!(scratch.piece_counts().submerged(), 0);
    assert!(scratch.compute_with_pieces(&hull, &StepInput::new(good, &water).fluid(fluid)).is_ok());
}

#[test]
fn too_small_buffers_name_the_buffer_and_write_nothing() {
    let cube = unit_box();
    let hull = cube.as_hull();
    let (v, t) = (hull.vertices().len(), hull.triangles().len());
    let pose = BodyPose::new(Isometry3::translation(0.0, -0.3, 0.0), Point3::origin());
    // Waves: the heights, and for the terms that read the water's velocity the world points,
    // are per vertex.
    let waves = AiryWaves::new([WaveComponent::new(0.2, 8.0, 0.0, 0.0, None, 9.81).unwrap()], 0.0, None).unwrap();
    let motion = BodyMotion { linear_velocity: Vector3::new(1.0, 0.0, 0.0), ..BodyMotion::at_rest(500.0) };
    let every = StepInput::new(pose, &waves).dt(0.01).motion(motion).params(HydrodynamicParams::default());
    for kind in [
        BufferKind::PointsWorld,
        BufferKind::Heights,
        BufferKind::WaterVelocities,
        BufferKind::PreviousFlux,
        BufferKind::Submerged,
        BufferKind::Waterline,
    ] {
        let short = |k: BufferKind| usize::from(k == kind);
        let mut ws = vec![Point3::origin(); v - short(BufferKind::PointsWorld)];
        let mut h = vec![0.0; v - short(BufferKind::Heights)];
        let mut u = vec![Vector3::zeros(); v - short(BufferKind::WaterVelocities)];
        let mut flux = vec![f64::NAN; t - short(BufferKind::PreviousFlux)];
        let mut sub = vec![SubmergedTriangle::default(); 2 * t - short(BufferKind::Submerged)];
        let mut wl = vec![WaterlineSegment::default(); t - short(BufferKind::Waterline)];
        let mut buffers = StepBuffers {
            points_ws: &mut ws,
            heights: &mut h,
            water_velocities: &mut u,
            previous_flux: &mut flux,
            wave_grid: &mut [],
        };
        let mut blocks = vec![hull_core::pieces::PieceBlock::empty(); hull.block_count()];
        let mut pieces = PieceBuffers::new(&hull, &mut blocks, &mut sub, &mut wl).unwrap();
        let err = compute(&hull, &every, &mut buffers, &mut pieces).unwrap_err();
        let StepError::BufferTooSmall { buffer, needed, got } = err else { panic!("{err}") };
        assert_eq!(buffer, kind);
        assert_eq!(needed, got + 1);
        assert_eq!(pieces.counts().submerged(), 0);
        assert!(sub.iter().all(|p| *p == SubmergedTriangle::default()), "{kind:?}: wrote into the buffer");
        assert!(wl.iter().all(|p| *p == WaterlineSegment::default()), "{kind:?}: wrote into the buffer");
        // The message names the buffer and the sizes.
        assert!(err.to_string().contains(&needed.to_string()), "{err}");
    }
}

/// The velocity buffer is needed only when a term uses the water's velocity and the water's
/// velocity is not uniform; a short one is named, and a NaN velocity names its vertex.
#[test]
fn water_velocity_buffer_and_values() {
    let cube = unit_box();
    let hull = cube.as_hull();
    let (v, t) = (hull.vertices().len(), hull.triangles().len());
    let pose = BodyPose::new(Isometry3::translation(0.0, 0.1, 0.0), Point3::origin());
    let motion = BodyMotion { linear_velocity: Vector3::new(1.0, 0.0, 0.0), ..BodyMotion::at_rest(500.0) };
    let params = HydrodynamicParams::default();
    let waves = AiryWaves::new([WaveComponent::new(0.2, 8.0, 0.0, 0.0, None, 9.81).unwrap()], 0.0, None).unwrap();
    let (mut ws, mut h) = (vec![Point3::origin(); v], vec![0.0; v]);
    let mut flux = vec![f64::NAN; t];
    let mut run = |water: &dyn WaterSurface<f64>, velocities: &mut [Vector3<f64>]| {
        let mut buffers = StepBuffers {
            points_ws: &mut ws,
            heights: &mut h,
            water_velocities: velocities,
            previous_flux: &mut flux,
            wave_grid: &mut [],
        };
        let input = StepInput::new(pose, water).dt(0.01).motion(motion).params(params);
        compute(&hull, &input, &mut buffers, &mut ())
    };
    // Still water: no buffer needed.
    assert!(run(&FlatWater::new(0.0), &mut []).is_ok());
    // Waves: one per vertex.
    let err = run(&waves, &mut vec![Vector3::zeros(); v - 1]).unwrap_err();
    assert_eq!(err, StepError::BufferTooSmall { buffer: BufferKind::WaterVelocities, needed: v, got: v - 1 });
    assert!(run(&waves, &mut vec![Vector3::zeros(); v]).is_ok());
    // Water whose velocity is NaN on one side.
    struct Broken;
    impl WaterSurface<f64> for Broken {
        fn elevation(&self, _x: f64, _z: f64, _t: f64) -> Result<f64, WaterError> {
            Ok(0.0)
        }
        fn velocity(&self, p: &Point3<f64>, _t: f64) -> Vector3<f64> {
            if p.z > 0.0 { Vector3::new(f64::NAN, 0.0, 0.0) } else { Vector3::zeros() }
        }
    }
    let err = run(&Broken, &mut vec![Vector3::zeros(); v]).unwrap_err();
    let StepError::NonFiniteWaterVelocity { vertex } = err else { panic!("{err}") };
    assert!(hull.vertices()[vertex].z > 0.0);
}

#[test]
fn water_parameter_errors() {
    assert!(matches!(
        WaveComponent::new(-1.0, 10.0, 0.0, 0.0, None, 9.81),
        Err(WaterError::InvalidParameter { name: "amplitude", .. })
    ));
    assert!(matches!(
        WaveComponent::new(1.0, 0.0, 0.0, 0.0, None, 9.81),
        Err(WaterError::InvalidParameter { name: "wavelength", .. })
    ));
    assert!(matches!(
        WaveComponent::new(1.0, 10.0, f64::NAN, 0.0, None, 9.81),
        Err(WaterError::InvalidParameter { .. })
    ));
    assert!(matches!(
        WaveComponent::new(1.0, 10.0, 0.0, 0.0, Some(-3.0), 9.81),
        Err(WaterError::InvalidParameter { name: "depth", .. })
    ));
    assert!(AiryWaves::<f64, [WaveComponent<f64>; 0]>::new([], f64::NAN, None).is_err());
    assert!(SeaState::jonswap(-1.0, 8.0, 3.3).airy::<f64>(8).is_err());
    assert!(SeaState::jonswap(1.0, 0.0, 3.3).airy::<f64>(8).is_err());
    assert!(SeaState::jonswap(1.0, 8.0, 0.5).airy::<f64>(8).is_err());
    assert!(SeaState::jonswap(1.0, 8.0, 3.3).airy::<f64>(0).is_err());

    assert!(matches!(
        HeightField::<f64, _>::allocate(1, 5, [0.0, 0.0], 1.0, 0.0),
        Err(WaterError::InvalidParameter { name: "shape", .. })
    ));
    assert!(matches!(
        HeightField::<f64, _>::allocate(3, 5, [0.0, 0.0], -1.0, 0.0),
        Err(WaterError::InvalidParameter { name: "spacing", .. })
    ));
    let mut grid = HeightField::<f64, _>::allocate(3, 3, [0.0, 0.0], 1.0, 0.0).unwrap();
    assert!(grid.fill(|_, _| f64::NAN).is_err());
    // The failed fill is not silently ignored later: the step reports the NaN.
    let cube = unit_box();
    let mut scratch = Scratch::new(&cube.as_hull());
    let pose = BodyPose::new(Isometry3::translation(1.0, 0.0, 1.0), Point3::origin());
    let err = scratch.compute_with_pieces(&cube.as_hull(), &StepInput::new(pose, &grid)).unwrap_err();
    assert!(matches!(err, StepError::NonFiniteWaterHeight { .. }), "{err}");
    assert!(matches!(grid.elevation(f64::NAN, 0.0, 0.0), Err(WaterError::NonFiniteQuery)));
}
