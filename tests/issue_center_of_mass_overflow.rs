//! Found by the `step` fuzz target (`fuzz/`): a finite pose whose centre of mass lies near
//! `f64::MAX` placed it in the world as `t + R G` = ±∞ (or NaN, ∞ − ∞). A dry hull then
//! stepped successfully with a non-finite `center_of_mass` in its output, and two equal steps
//! compared unequal (NaN ≠ NaN). The world centre of mass is now checked with the pose:
//! [`StepError::NonFinitePose`].

use hull_core::nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use hull_core::water::{AiryWaves, FlatWater, WaterSurface, WaveComponent};
use hull_core::{BodyMotion, BodyPose, HydrodynamicParams, Scratch, StepError, StepInput, shapes};

fn step<W: WaterSurface<f64>>(
    water: &W,
    translation: [f64; 3],
    com: [f64; 3],
    hydrodynamics: bool,
) -> Result<Point3<f64>, StepError> {
    let hull = shapes::cuboid(Vector3::new(0.5, 0.5, 0.5), 1).unwrap();
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let rotation = UnitQuaternion::from_euler_angles(0.3, 0.7, 0.1);
    let position = Isometry3::from_parts(Translation3::new(translation[0], translation[1], translation[2]), rotation);
    let pose = BodyPose::new(position, Point3::new(com[0], com[1], com[2]));
    let mut input = StepInput::new(pose, water);
    if hydrodynamics {
        input = input.params(HydrodynamicParams::default()).motion(BodyMotion::at_rest(800.0)).dt(1.0 / 60.0);
    }
    scratch.compute_with_pieces(&view, &input).map(|f| f.center_of_mass)
}

#[test]
fn a_centre_of_mass_that_overflows_in_the_world_is_refused() {
    let m = f64::MAX;
    let flat = FlatWater::new(0.0);
    let waves = AiryWaves::new(vec![WaveComponent::new(0.3, 20.0, 0.0, 0.0, None, 9.81).unwrap()], 0.0, None).unwrap();
    for (translation, com) in
        [([0.0, 10.0, 0.0], [m, 0.0, m]), ([m, 10.0, m], [m, 0.0, m]), ([-m, 10.0, 0.0], [-m, 0.0, -m])]
    {
        for hydrodynamics in [false, true] {
            assert_eq!(step(&flat, translation, com, hydrodynamics), Err(StepError::NonFinitePose));
            assert_eq!(step(&waves, translation, com, hydrodynamics), Err(StepError::NonFinitePose));
        }
    }
    // Large but representable: still a step, with a finite centre of mass.
    let com = step(&flat, [0.0, 10.0, 0.0], [1e300, 0.0, 1e300], true).unwrap();
    assert!(com.iter().all(|c| c.is_finite()));
}
