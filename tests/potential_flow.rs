//! hull's potential-flow solver (`hull_core::potential_flow`) against analytic results: a
//! floating hemisphere's surge against Hulme (1982), the rigid-lid and deep-submergence
//! limits, reciprocity, refinement, and its errors. Against capytaine: the Python suite
//! (`crates/hull-py/tests/test_potential_flow.py`).

use std::f64::consts::PI;

use hull_core::nalgebra::{Isometry3, Matrix3, Matrix6, Point3, Vector3};
use hull_core::potential_flow::{PotentialFlow, PotentialFlowError, natural_radiation};
use hull_core::water::FlatWater;
use hull_core::{BodyPose, Fluid, HydrodynamicParams, OwnedHull, Scratch, StepInput, shapes};

const RHO: f64 = 1000.0;
const G: f64 = 9.81;

/// The submerged triangles of `hull` with its body frame at `position` (world), cut by the
/// solver, and the potential-flow system about `center` (world).
fn flow_at(hull: &OwnedHull<f64>, position: Vector3<f64>, center: Point3<f64>) -> PotentialFlow {
    let mut scratch = Scratch::new(&hull.as_hull());
    let water = FlatWater::new(0.0);
    let pose = BodyPose::new(Isometry3::translation(position.x, position.y, position.z), Point3::origin());
    let input = StepInput::new(pose, &water).params(HydrodynamicParams::none());
    scratch.compute_with_pieces(&hull.as_hull(), &input).unwrap();
    let g = Point3::from(position);
    let triangles: Vec<[Point3<f64>; 3]> =
        scratch.submerged(&hull.as_hull()).unwrap().iter().map(|t| t.points.map(|c| g + c)).collect();
    PotentialFlow::new(&triangles, &center).unwrap()
}

fn hemisphere(subdivisions: u32) -> PotentialFlow {
    flow_at(&shapes::icosphere(1.0, subdivisions).unwrap(), Vector3::zeros(), Point3::origin())
}

/// ρ (2/3) π R³ for R = 1 m: the hemisphere's displaced mass, Hulme's scale.
const HEMISPHERE: f64 = RHO * 2.0 / 3.0 * PI;

#[test]
fn hemisphere_surge_matches_hulme() {
    // Hulme (1982), table 2: surge added mass A/(ρ 2/3 π a³) and damping B/(ω ρ 2/3 π a³)
    // at ka = 0.5, 0.8, 1.0.
    let flow = hemisphere(3);
    for (ka, a, b) in [(0.5, 0.6439, 0.0987), (0.8, 0.6421, 0.2653), (1.0, 0.5740, 0.3535)] {
        let omega = f64::sqrt(ka * G);
        let (added, damping) = flow.coefficients(omega, RHO, G).unwrap();
        let (a_hull, b_hull) = (added[(0, 0)] / HEMISPHERE, damping[(0, 0)] / (omega * HEMISPHERE));
        assert!((a_hull / a - 1.0).abs() < 0.05, "ka = {ka}: A {a_hull} vs Hulme {a}");
        assert!((b_hull / b - 1.0).abs() < 0.08, "ka = {ka}: B {b_hull} vs Hulme {b}");
    }
}

#[test]
fn the_rigid_lid_and_deep_submergence_limits_converge_to_the_spheres_added_mass() {
    // At ω → 0 the surface is a rigid lid: the hemisphere and its mirror image move as a
    // whole sphere in surge, A = ½ ρ V_sphere / 2 = ½ ρ (2/3) π R³, and radiate nothing. A
    // sphere 20 radii down has A = ½ ρ V in every translation, and B ≈ 0. Constant sources
    // on flat triangles approximate the sphere: the error falls with each subdivision
    // (measured: 3.7 % then 2.6 % for the lid, 3.7 % then 2.7 % deep; capytaine's constant
    // panels are as far from Hulme on meshes of this size).
    let sphere_half = 0.5 * RHO * 4.0 / 3.0 * PI;
    let mut errors = Vec::new();
    for subdivisions in [2, 3] {
        let (added, damping) = hemisphere(subdivisions).coefficients(0.0, RHO, G).unwrap();
        assert_eq!(damping, Matrix6::zeros());
        let lid = (added[(0, 0)] / (0.5 * HEMISPHERE) - 1.0).abs();
        let center = Point3::new(0.0, -20.0, 0.0);
        let flow = flow_at(&shapes::icosphere(1.0, subdivisions).unwrap(), center.coords, center);
        let mut deep: f64 = 0.0;
        for omega in [f64::INFINITY, 2.0, 0.0] {
            let (added, damping) = flow.coefficients(omega, RHO, G).unwrap();
            for i in 0..3 {
                deep = deep.max((added[(i, i)] / sphere_half - 1.0).abs());
                assert!(
                    damping[(i, i)].abs() <= 1e-6 * sphere_half * omega.min(10.0),
                    "ω = {omega}: B{i}{i} = {}",
                    damping[(i, i)]
                );
            }
        }
        errors.push((lid, deep));
    }
    let [(lid2, deep2), (lid3, deep3)] = [errors[0], errors[1]];
    assert!(lid3 < 0.8 * lid2 && lid3 < 0.03, "rigid lid: {lid2} then {lid3}");
    assert!(deep3 < 0.8 * deep2 && deep3 < 0.03, "deep: {deep2} then {deep3}");
}

#[test]
fn the_coefficients_are_reciprocal_and_converge_with_refinement() {
    // Reciprocity: potential flow's A and B are symmetric; the discrete system is so up to
    // its discretisation. Refinement: one subdivision more changes heave's A and B by
    // little.
    let coarse = hemisphere(2).coefficients(3.2, RHO, G).unwrap();
    let fine = hemisphere(3).coefficients(3.2, RHO, G).unwrap();
    for m in [&fine.0, &fine.1] {
        let scale = m.abs().max();
        assert!((m - m.transpose()).abs().max() < 0.02 * scale, "not symmetric: {m}");
    }
    for k in [0, 1] {
        let (a, b) = ([&coarse.0, &coarse.1][k][(1, 1)], [&fine.0, &fine.1][k][(1, 1)]);
        assert!((a / b - 1.0).abs() < 0.05, "heave coefficient {k}: {a} coarse vs {b} fine");
    }
}

#[test]
fn natural_radiation_finds_the_hemispheres_heave_period() {
    // Half-density sphere, centre of mass 0.2 m below the centre: the natural heave period
    // with the added mass at that frequency, and the damping ratio (capytaine, on its own
    // mesh: 1.958 s, ζ = 0.083).
    let hull = shapes::icosphere(1.0f64, 3).unwrap();
    let mass = 0.5 * RHO * hull.as_hull().properties().volume;
    let com = Point3::new(0.0, -0.2, 0.0);
    let inertia = hull.as_hull().inertia(mass).unwrap() + Matrix3::from_diagonal(&Vector3::new(0.04, 0.0, 0.04)) * mass;
    let r = natural_radiation(&[hull.as_hull()], mass, &com, &inertia, &Fluid::fresh_water()).unwrap();
    assert!((r.periods[0] / 1.958 - 1.0).abs() < 0.02, "heave period {} s", r.periods[0]);
    assert!((r.damping_ratios[0] / 0.083 - 1.0).abs() < 0.05, "heave damping ratio {}", r.damping_ratios[0]);
    // The bare mass's period is 2π √(m / (ρ g π R²)): the added mass lengthens it.
    let bare = 2.0 * PI * (mass / (RHO * G * PI)).sqrt();
    assert!(r.periods[0] > 1.15 * bare);
    // The centre of mass stays at the waterline's centre: the rest height is the hull's.
    assert!(r.rest_height.abs() < 0.02, "rest height {}", r.rest_height);
}

#[test]
fn bodies_without_a_natural_frequency_are_typed_errors() {
    let cube = shapes::cuboid(Vector3::new(0.5, 0.5, 0.5), 2).unwrap();
    let inertia = Matrix3::identity() * 100.0;
    let fluid = Fluid::fresh_water();
    // Heavier than the water it can displace.
    let sinks = natural_radiation(&[cube.as_hull()], 1500.0, &Point3::origin(), &inertia, &fluid);
    assert_eq!(sinks.unwrap_err(), PotentialFlowError::DoesNotFloat);
    // Top-heavy: a half-density cube with its centre of mass 0.4 m up is unstable in roll.
    let unstable = natural_radiation(&[cube.as_hull()], 500.0, &Point3::new(0.0, 0.4, 0.0), &inertia, &fluid);
    assert!(matches!(unstable.unwrap_err(), PotentialFlowError::Unstable { .. }));
    assert_eq!(
        natural_radiation(&[], 1.0, &Point3::origin(), &inertia, &fluid).unwrap_err(),
        PotentialFlowError::DoesNotFloat
    );
}
