//! The solver's invariants as property tests over random hulls, poses and seas:
//!
//! - bounds: the wetted area never exceeds the hull's, the piece and segment counts never
//!   exceed their buffers' bounds (2T, T), every output is finite;
//! - horizontal translation in flat water changes nothing, bit for bit (everything is
//!   computed relative to the centre of mass, and the heights do not depend on x, z);
//! - yaw: turning body and sea together about the vertical turns the force and torque with
//!   them (to 1e-9 relative);
//! - buoyancy grows monotonically as a closed hull is pushed down into flat water, from zero
//!   above the water to `ρ g V` below it.

use hull_core::nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector2, Vector3};
use hull_core::water::{AiryWaves, FlatWater, WaterSurface, WaveComponent};
use hull_core::{
    BodyMotion, BodyPose, ForceKind, HydrodynamicParams, OwnedHull, Scratch, StepInput, WaterForces, shapes,
};
use proptest::prelude::*;

fn hulls() -> Vec<OwnedHull<f64>> {
    vec![
        shapes::cuboid(Vector3::new(1.0, 0.4, 0.6), 2).unwrap(),
        shapes::icosphere(0.8, 2).unwrap(),
        shapes::wigley(6.0, 1.0, 0.5, 0.5, 16, 6).unwrap(),
        shapes::torus(1.5, 0.4, 16, 8).unwrap(),
        shapes::cylinder(0.5, 2.0, 16, 2).unwrap(),
    ]
}

fn rotation() -> impl Strategy<Value = UnitQuaternion<f64>> {
    (-3.2..3.2f64, -1.6..1.6f64, -3.2..3.2f64).prop_map(|(r, p, y)| UnitQuaternion::from_euler_angles(r, p, y))
}

fn sea(seed: u64) -> AiryWaves<f64, Vec<WaveComponent<f64>>> {
    let comps = (0..3)
        .map(|k| {
            let s = (seed.wrapping_mul(2654435761).wrapping_add(k) % 1000) as f64 / 1000.0;
            WaveComponent::new(0.1 + 0.3 * s, 6.0 + 20.0 * s, 6.3 * s, 3.0 * s + k as f64, None, 9.81).unwrap()
        })
        .collect();
    AiryWaves::new(comps, 0.0, None).unwrap()
}

/// Every force on, with the pieces kept: the forces and the piece and segment counts.
fn step_counting<W: WaterSurface<f64>>(
    hull: &OwnedHull<f64>,
    pose: &BodyPose<f64>,
    water: &W,
) -> (WaterForces<f64>, usize, usize) {
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let motion = BodyMotion {
        linear_velocity: Vector3::new(2.0, -0.3, 0.5),
        angular_velocity: Vector3::new(0.1, 0.2, -0.1),
        mass: 1000.0,
    };
    let input = StepInput::new(*pose, water).dt(0.02).motion(motion).params(HydrodynamicParams::default());
    let out = scratch.compute_with_pieces(&view, &input).unwrap();
    (out, scratch.piece_counts().submerged(), scratch.waterline().len())
}

fn step<W: WaterSurface<f64>>(hull: &OwnedHull<f64>, pose: &BodyPose<f64>, water: &W) -> WaterForces<f64> {
    step_counting(hull, pose, water).0
}

fn bits(out: &WaterForces<f64>) -> Vec<u64> {
    let mut v: Vec<u64> = out
        .breakdown
        .iter()
        .flat_map(|(_, w)| w.force.iter().chain(w.torque.iter()).map(|x| x.to_bits()).collect::<Vec<_>>())
        .collect();
    v.extend([out.wetted_area.to_bits(), out.waterline_length.to_bits()]);
    v
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn outputs_stay_within_their_bounds(
        which in 0usize..5,
        rotation in rotation(),
        t in (-2.0..2.0f64, -1.5..1.5f64, -2.0..2.0f64),
        seed in 0u64..1000,
    ) {
        let hull = &hulls()[which];
        let pose = BodyPose::new(Isometry3::from_parts(Translation3::new(t.0, t.1, t.2), rotation), Point3::origin());
        for (out, submerged, waterline) in [step_counting(hull, &pose, &FlatWater::new(0.0)), step_counting(hull, &pose, &sea(seed))] {
            let triangles = hull.triangles().len();
            prop_assert!(out.wetted_area <= out.hull_area * (1.0 + 1e-12));
            prop_assert!(submerged <= 2 * triangles && waterline <= triangles);
            prop_assert!(out.force.iter().chain(out.torque.iter()).all(|x| x.is_finite()));
            prop_assert!(out.waterline_length.is_finite() && out.waterline_length >= 0.0);
        }
    }

    #[test]
    fn horizontal_translation_in_flat_water_changes_nothing(
        which in 0usize..5,
        rotation in rotation(),
        y in -1.5..1.5f64,
        shift in (-1e4..1e4f64, -1e4..1e4f64),
    ) {
        let hull = &hulls()[which];
        let at = |x: f64, z: f64| BodyPose::new(Isometry3::from_parts(Translation3::new(x, y, z), rotation), Point3::origin());
        let water = FlatWater::new(0.0);
        prop_assert_eq!(bits(&step(hull, &at(0.0, 0.0), &water)), bits(&step(hull, &at(shift.0, shift.1), &water)));
    }

    #[test]
    fn yawing_body_and_sea_together_yaws_the_forces(
        which in 0usize..5,
        rotation in rotation(),
        t in (-2.0..2.0f64, -1.0..1.0f64, -2.0..2.0f64),
        yaw in -3.1..3.1f64,
        seed in 0u64..1000,
    ) {
        let hull = &hulls()[which];
        let turn = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), yaw);
        let pose = BodyPose::new(Isometry3::from_parts(Translation3::new(t.0, t.1, t.2), rotation), Point3::origin());
        let turned = BodyPose::new(Isometry3::from_parts(Translation3::from(turn * Vector3::new(t.0, t.1, t.2)), turn * rotation), Point3::origin());
        let waves = sea(seed);
        // The sea turned by the same yaw: each component's direction rotated.
        let comps: Vec<_> = waves.components().iter().map(|c| {
            let d = turn * Vector3::new(c.direction.x, 0.0, c.direction.y);
            WaveComponent { direction: Vector2::new(d.x, d.z), ..*c }
        }).collect();
        let turned_waves = AiryWaves::new(comps, 0.0, None).unwrap();
        let a = step(hull, &pose, &waves);
        let b = step(hull, &turned, &turned_waves);
        // The motion is given in world axes: turn it too, or compare hydrostatics only.
        let (fa, ta) = (a.breakdown[ForceKind::Hydrostatic].force, a.breakdown[ForceKind::Hydrostatic].torque);
        let (fb, tb) = (b.breakdown[ForceKind::Hydrostatic].force, b.breakdown[ForceKind::Hydrostatic].torque);
        let scale = 1.0 + fa.norm();
        prop_assert!((turn * fa - fb).norm() <= 1e-9 * scale, "{} vs {}", turn * fa, fb);
        prop_assert!((turn * ta - tb).norm() <= 1e-9 * (scale + ta.norm()), "{} vs {}", turn * ta, tb);
        prop_assert!((a.wetted_area - b.wetted_area).abs() <= 1e-9 * (1.0 + a.wetted_area));
    }

    #[test]
    fn buoyancy_grows_as_the_hull_goes_down(which in 0usize..5, rotation in rotation()) {
        let hull = &hulls()[which];
        let water = FlatWater::new(0.0);
        let weight = hull_core::Fluid::<f64>::sea_water().specific_weight() * hull.properties().volume;
        let mut previous = -1e-9 * weight;
        for k in 0..=40 {
            let y = 4.0 - 0.2 * k as f64;
            let pose = BodyPose::new(Isometry3::from_parts(Translation3::new(0.0, y, 0.0), rotation), Point3::origin());
            let lift = step(hull, &pose, &water).breakdown[ForceKind::Hydrostatic].force.y;
            prop_assert!(lift >= previous - 1e-9 * weight, "at y = {y}: {lift} after {previous}");
            prop_assert!(lift <= weight * (1.0 + 1e-9));
            previous = lift;
        }
        prop_assert!((previous - weight).abs() <= 1e-9 * weight, "deep: {previous} vs {weight}");
    }
}
