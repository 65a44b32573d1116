//! The step allocates nothing: a counting global allocator sees zero allocations while
//! the solver runs, for every water surface, with and without a sink for the pieces
//! (`tests/support/counting_allocator.rs`).

use hull_core::hydrodynamics::Damping;
use hull_core::nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use hull_core::water::{
    AiryWaves, FlatWater, GerstnerWaves, HeightField, SeaState, WaterSurface, WaveComponent, WithCurrent,
};
use hull_core::{BodyMotion, HydrodynamicParams, PieceBuffers, StepInput, SubmergedTriangle, WaterlineSegment};
use hull_core::{BodyPose, Displacement, Scratch, compute, shapes};

#[path = "support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::allocations_during;

fn run_steps<W: WaterSurface<f64>>(name: &str, water: &W) {
    let hull = shapes::wigley(10.0, 1.2, 0.6, 0.5, 30, 8).unwrap();
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let params = HydrodynamicParams {
        damping: Some(Damping::from_decay_time(3000.0, 5000.0, 4.0)),
        ..HydrodynamicParams::default()
    };
    let count = allocations_during(|| {
        for k in 0..50 {
            let t = k as f64 * 0.1;
            let rotation = UnitQuaternion::from_euler_angles(0.1 * t.sin(), 0.3 * t, 0.05);
            let pose =
                BodyPose::new(Isometry3::from_parts(Vector3::new(t, -0.2, -t).into(), rotation), Point3::origin());
            let hydrostatic = StepInput::new(pose, water).time(t);
            scratch.compute_with_pieces(&view, &hydrostatic).unwrap();
            assert!(scratch.piece_counts().submerged() > 0);
            let motion = BodyMotion {
                linear_velocity: Vector3::new(3.0, -0.5 * t.cos(), 0.2),
                angular_velocity: Vector3::new(0.1, 0.3, 0.0),
                mass: 3000.0,
            };
            let fast = scratch.compute(&view, &hydrostatic).unwrap();
            assert!(fast.force.iter().all(|f| f.is_finite()));
            let every = hydrostatic.dt(0.1).motion(motion).params(params);
            let out = scratch.compute(&view, &every).unwrap();
            assert!(out.force.iter().all(|f| f.is_finite()));
            let out = scratch.compute_with_pieces(&view, &every).unwrap();
            assert!(out.force.iter().all(|f| f.is_finite()));
            let pieces = scratch.submerged(&view).unwrap();
            let d = Displacement::from_submerged(pieces);
            assert_eq!(pieces.iter().count(), pieces.len());
            assert!(d.volume.is_finite());
        }
    });
    assert_eq!(count, 0, "{name}: the step allocated {count} times");
}

#[test]
fn step_allocates_nothing() {
    // The counter counts.
    assert_eq!(allocations_during(|| drop(std::hint::black_box(vec![1u8; 10]))), 1);
    let g = 9.81;
    let comps = [
        WaveComponent::new(0.3, 12.0, 0.2, 0.0, None, g).unwrap(),
        WaveComponent::new(0.1, 5.0, 1.2, 2.0, None, g).unwrap(),
    ];
    run_steps("flat", &FlatWater::new(0.0));
    run_steps("airy", &AiryWaves::new(comps, 0.0, None).unwrap());
    run_steps("gerstner", &GerstnerWaves::new(comps, 0.0, 0.7).unwrap());
    let sea = SeaState::jonswap(2.0, 7.0, 3.3).with_spreading(10.0).airy::<f64>(32).unwrap();
    run_steps("jonswap", &sea);
    run_steps("current", &WithCurrent::new(FlatWater::new(0.0), Vector3::new(1.0, 0.0, 0.0)));

    // A height field on caller storage, re-centred and refilled every step, and the
    // kernel functions on plain slices: no allocation anywhere, as a no_std user runs it.
    let hull = shapes::cuboid(Vector3::new(2.0, 0.5, 1.0), 4).unwrap();
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let mut storage = vec![0.0; HeightField::<f64, Vec<f64>>::storage_len(33, 33)];
    let waves = AiryWaves::new(comps, 0.0, None).unwrap();
    let t_count = view.triangles().len();
    let mut blocks = vec![hull_core::pieces::PieceBlock::empty(); view.block_count()];
    let mut submerged = vec![SubmergedTriangle::default(); view.submerged_capacity()];
    let mut waterline = vec![WaterlineSegment::default(); t_count];
    let count = allocations_during(|| {
        let mut grid = HeightField::new(33, 33, [0.0, 0.0], 0.25, storage.as_mut_slice()).unwrap();
        for k in 0..20 {
            let t = k as f64 * 0.05;
            grid.follow(t, 0.0, &waves, t).unwrap();
            let pose = BodyPose::new(Isometry3::translation(t, -0.1, 0.0), Point3::origin());
            let input = StepInput::new(pose, &grid).time(t);
            compute(&view, &input, &mut scratch.buffers(), &mut ()).unwrap();
            let mut pieces = PieceBuffers::new(&view, &mut blocks, &mut submerged, &mut waterline).unwrap();
            compute(&view, &input, &mut scratch.buffers(), &mut pieces).unwrap();
            assert!(pieces.counts().submerged() > 0);
            // Reading them back allocates nothing either.
            assert_eq!(pieces.submerged().iter().count(), pieces.counts().submerged());
        }
    });
    assert_eq!(count, 0, "height field: the step allocated {count} times");
}
