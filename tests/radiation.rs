//! Radiation in rapier: added mass lengthens the free periods as `√(1 + a/m)`, wave damping
//! decays them at `ζ = b / (2 √(c (m + a)))`, both stable when the added mass is many times
//! the body's, coupled terms turning with the body, and bad coefficients refused.

use hull_core::nalgebra::Matrix6;
use hull_core::radiation::RadiationCoefficients;
use hull_core::water::FlatWater;
use hull_core::{Fluid, ForceKind, HydrodynamicParams, StepError};
use hull_rapier::{FloatingBodyHandle, FloatingBodySet, HullSource, SkipReason};
use rapier3d::prelude::*;

const HZ: f32 = 60.0;

/// The box of [`box_heave`] released 5 cm low at 60 Hz, hydrostatics and radiation only, its
/// radiation computed at insertion.
fn released_box() -> (PhysicsWorld, RigidBodyHandle, FloatingBodySet, FloatingBodyHandle) {
    let mut world = PhysicsWorld::default();
    world.integration_parameters.dt = 1.0 / HZ;
    let (body, _) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.25 - 0.3, 0.0)),
        ColliderBuilder::cuboid(1.0, 0.25, 1.0).density(500.0),
    );
    let mut floating = FloatingBodySet::new();
    floating.fluid = Fluid::fresh_water();
    floating.params =
        HydrodynamicParams { radiation: HydrodynamicParams::default().radiation, ..HydrodynamicParams::none() };
    let h = floating.insert(&world.bodies, &world.colliders, body, HullSource::Colliders).unwrap();
    (world, body, floating, h)
}

/// A flat 2 × 0.5 × 2 m box of 1 000 kg in fresh water (c = ρ g A = 39 240 N/m, 0.25 m
/// draft, GM = 1.2 m: the seed's cube, with GM = 4 mm, rolls off its heave parametrically
/// once its heave is slow), released 5 cm low, hydrostatics and radiation only, with heave
/// added mass `a` and damping `b`; its heave for `seconds`.
fn box_heave(a: f32, b: f32, seconds: f32) -> Vec<f32> {
    let (mut world, body, mut floating, h) = released_box();
    let (mut added, mut damping) = (Matrix6::zeros(), Matrix6::zeros());
    added[(1, 1)] = a;
    damping[(1, 1)] = b;
    floating.get_mut(h).unwrap().radiation = Some(RadiationCoefficients::new(added, damping).unwrap());
    let mut y = Vec::new();
    for _ in 0..(seconds * HZ) as usize {
        floating.update_world(&mut world, &FlatWater::new(0.0));
        world.step();
        assert!(floating.get(h).unwrap().status().is_ok());
        y.push(world.bodies[body].translation().y);
    }
    y
}

/// The mean period (s, from upward crossings of the mean) and the damping ratio (from
/// successive maxima) of a free decay.
fn period_and_damping(y: &[f32]) -> (f32, f32) {
    let tail = &y[y.len() / 2..];
    let mean = tail.iter().sum::<f32>() / tail.len() as f32;
    // With hysteresis: a slow motion's steps wobble across the mean by rounding.
    let band = 0.25 * (tail.iter().fold(f32::MIN, |a, &b| a.max(b)) - mean);
    let mut crossings = Vec::new();
    let mut armed = false;
    for (i, w) in y.windows(2).enumerate() {
        armed |= w[0] < mean - band;
        if armed && w[0] < mean && w[1] >= mean {
            crossings.push(i as f32 + (mean - w[0]) / (w[1] - w[0]));
            armed = false;
        }
    }
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f32 / HZ;
    let peaks: Vec<f32> = crossings
        .windows(2)
        .map(|c| y[c[0] as usize..c[1] as usize].iter().fold(f32::MIN, |a, &b| a.max(b)) - mean)
        .collect();
    let n = peaks.len().min(4) - 1;
    let zeta = (peaks[0] / peaks[n]).ln() / (2.0 * std::f32::consts::PI * n as f32);
    (period, zeta)
}

#[test]
fn added_mass_lengthens_the_heave_period_as_potential_flow_says() {
    let bare = 2.0 * std::f32::consts::PI * (1000.0f32 / 39240.0).sqrt();
    for ratio in [0.0f32, 0.5, 1.0, 20.0] {
        let a = ratio * 1000.0;
        let seconds = 12.0 * bare * (1.0 + ratio).sqrt();
        let (period, zeta) = period_and_damping(&box_heave(a, 0.0, seconds));
        let expected = bare * (1.0 + ratio).sqrt();
        assert!((period / expected - 1.0).abs() < 0.01, "a/m = {ratio}: period {period} s vs {expected} s");
        // Stable and undamped, even at an added mass of twenty times the body's.
        assert!(zeta.abs() < 2e-3, "a/m = {ratio}: damping ratio {zeta}");
    }
}

#[test]
fn wave_damping_decays_the_heave_at_its_damping_ratio() {
    for (ratio, zeta) in [(0.0f32, 0.02f32), (0.4, 0.08), (3.0, 0.2)] {
        let a = ratio * 1000.0;
        let b = 2.0 * zeta * (39240.0 * (1000.0 + a)).sqrt();
        let period = 2.0 * std::f32::consts::PI * ((1000.0 + a) / 39240.0).sqrt();
        let (_, measured) = period_and_damping(&box_heave(a, b, 6.0 * period));
        assert!((measured / zeta - 1.0).abs() < 0.05, "a/m = {ratio}: damping ratio {measured} vs {zeta}");
    }
}

#[test]
fn radiation_is_in_the_breakdown_and_off_when_switched_off() {
    let mut world = PhysicsWorld::default();
    let (body, _) = world.insert(
        RigidBodyBuilder::dynamic().linvel(Vector::new(0.0, -1.0, 0.0)),
        ColliderBuilder::cuboid(0.5, 0.5, 0.5).density(800.0),
    );
    let mut floating = FloatingBodySet::new();
    let h = floating.insert(&world.bodies, &world.colliders, body, HullSource::Colliders).unwrap();
    let mut damping = Matrix6::zeros();
    damping[(1, 1)] = 500.0;
    floating.get_mut(h).unwrap().radiation = Some(RadiationCoefficients::new(Matrix6::zeros(), damping).unwrap());
    floating.update_world(&mut world, &FlatWater::new(0.0));
    let forces = *floating.get(h).unwrap().forces();
    // Moving down at 1 m/s: 500 N up, and the total includes it.
    assert!((forces.breakdown[ForceKind::Radiation].force.y - 500.0).abs() < 1e-3, "{forces:?}");
    assert_eq!(forces.breakdown.total().force, forces.force);
    floating.params.radiation = None;
    floating.update_world(&mut world, &FlatWater::new(0.0));
    assert_eq!(floating.get(h).unwrap().forces().breakdown[ForceKind::Radiation].force.y, 0.0);
}

#[test]
fn bad_radiation_coefficients_are_typed_errors() {
    let mut negative = Matrix6::<f32>::zeros();
    negative[(1, 1)] = -100.0;
    assert_eq!(
        RadiationCoefficients::new(negative, Matrix6::zeros()),
        Err(StepError::InvalidParameter { name: "radiation.added_mass" })
    );
    assert_eq!(
        RadiationCoefficients::new(Matrix6::zeros(), negative),
        Err(StepError::InvalidParameter { name: "radiation.damping" })
    );
    // Negative scales are refused by the parameters' check, and the body is skipped with
    // the reason, no force applied.
    let mut world = PhysicsWorld::default();
    let (body, _) = world.insert(RigidBodyBuilder::dynamic(), ColliderBuilder::cuboid(0.5, 0.5, 0.5).density(800.0));
    let mut floating = FloatingBodySet::new();
    let h = floating.insert(&world.bodies, &world.colliders, body, HullSource::Colliders).unwrap();
    floating.params.radiation.as_mut().unwrap().damping_scale = -1.0;
    floating.update_world(&mut world, &FlatWater::new(0.0));
    assert_eq!(
        floating.get(h).unwrap().status(),
        Err(SkipReason::Solver(StepError::InvalidParameter { name: "radiation.scales" }))
    );
}

#[test]
fn insert_computes_the_radiation_of_the_hull_and_the_body_heaves_at_its_period() {
    // The flat box of the tests above, radiation from its hull by default: its free heave
    // period in rapier is natural_radiation's, longer than the bare mass's.
    use hull_core::nalgebra::{Matrix3, Point3, Vector3};
    use hull_core::potential_flow::natural_radiation;
    let (mut world, body, mut floating, h) = released_box();
    let fb = floating.get(h).unwrap();
    assert_eq!(fb.radiation_error(), None);
    let coefficients = fb.radiation.expect("the box floats upright: it has coefficients");
    assert!(coefficients.added_mass()[(1, 1)] > 100.0, "{coefficients:?}");
    // The prediction from the same solve in f64.
    let mesh = fb.parts()[0].mesh();
    let hull64 =
        hull_core::OwnedHull::new(mesh.vertices().iter().map(|p| p.cast()).collect(), mesh.triangles().to_vec())
            .unwrap();
    let inertia = Matrix3::from_diagonal(&Vector3::<f64>::new(
        1000.0 * (0.25 + 4.0) / 12.0,
        1000.0 * 8.0 / 12.0,
        1000.0 * (4.0 + 0.25) / 12.0,
    ));
    let expected =
        natural_radiation(&[hull64.as_hull()], 1000.0, &Point3::origin(), &inertia, &Fluid::fresh_water()).unwrap();
    let mut y = Vec::new();
    for _ in 0..(8.0 * expected.periods[0] as f32 * HZ) as usize {
        floating.update_world(&mut world, &FlatWater::new(0.0));
        world.step();
        y.push(world.bodies[body].translation().y);
    }
    let (period, zeta) = period_and_damping(&y);
    let bare = 2.0 * std::f32::consts::PI * (1000.0f32 / 39240.0).sqrt();
    assert!((period / expected.periods[0] as f32 - 1.0).abs() < 0.01, "period {period} s vs {}", expected.periods[0]);
    assert!(period > 1.2 * bare, "period {period} s, bare mass {bare} s");
    assert!((zeta / expected.damping_ratios[0] as f32 - 1.0).abs() < 0.1, "ζ {zeta} vs {}", expected.damping_ratios[0]);
}

#[test]
fn the_automatic_radiation_can_be_skipped_redone_and_says_why_it_is_missing() {
    let mut world = PhysicsWorld::default();
    let (body, _) = world.insert(RigidBodyBuilder::dynamic(), ColliderBuilder::cuboid(1.0, 0.25, 1.0).density(500.0));
    let mut floating = FloatingBodySet::new();
    floating.auto_radiation = false;
    let h = floating.insert(&world.bodies, &world.colliders, body, HullSource::Colliders).unwrap();
    assert!(floating.get(h).unwrap().radiation.is_none());
    assert_eq!(floating.get(h).unwrap().radiation_error(), None);
    // Redone on request, with the mass it has now: heavier, deeper, more added mass.
    floating.compute_radiation(h, &world.bodies).unwrap();
    let light = floating.get(h).unwrap().radiation.unwrap().added_mass()[(1, 1)];
    world.bodies[body].set_additional_mass(500.0, true);
    world.bodies[body].recompute_mass_properties_from_colliders(&world.colliders);
    floating.compute_radiation(h, &world.bodies).unwrap();
    let heavy = floating.get(h).unwrap().radiation.unwrap().added_mass()[(1, 1)];
    assert!(heavy != light, "{light} then {heavy}");
    // A body too heavy to float gets none, and says why.
    let (sinker, _) = world.insert(RigidBodyBuilder::dynamic(), ColliderBuilder::cuboid(0.5, 0.5, 0.5).density(3000.0));
    let mut floating = FloatingBodySet::new();
    let h = floating.insert(&world.bodies, &world.colliders, sinker, HullSource::Colliders).unwrap();
    assert!(floating.get(h).unwrap().radiation.is_none());
    assert_eq!(
        floating.get(h).unwrap().radiation_error(),
        Some(hull_core::potential_flow::PotentialFlowError::DoesNotFloat)
    );
}
