//! Closed-form and published reference values: single triangles, the Gazebo buoyancy
//! plugin's unit-test numbers, and the seed paper's cube.

use hull_core::clip::{TriangleCut, cut_triangle};
use hull_core::hydrostatics::{center_of_pressure, pressure_force};
use hull_core::nalgebra::{Isometry3, Point3, Vector3};
use hull_core::water::FlatWater;
use hull_core::{BodyPose, Fluid, Scratch, StepInput, shapes};

fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z)
}

#[test]
fn submerged_triangle_force_is_rho_g_area_mean_depth() {
    // A tilted triangle fully under water: |F| = ρ g A d̄ along −n.
    let p = [v(0.0, -1.0, 0.0), v(2.0, -3.0, 0.5), v(0.5, -2.0, 2.0)];
    let h = p.map(|q| q.y);
    let TriangleCut::Submerged(piece) = cut_triangle(p, h, 0) else { panic!("not submerged") };
    let rho_g = 1025.0 * 9.81;
    let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
    let area = n.norm() / 2.0;
    let expected = -n.normalize() * rho_g * area * (1.0 + 3.0 + 2.0) / 3.0;
    assert!((pressure_force(&piece, rho_g) - expected).norm() < 1e-9 * expected.norm());
}

#[test]
fn cut_triangle_with_corner_at_surface_has_cp_three_quarters_down_the_median() {
    // Vertical triangle, apex on the surface, base horizontal at depth 2, cut by the solver.
    let p = [v(0.0, 0.0, 0.0), v(-1.0, -2.0, 0.0), v(1.0, -2.0, 0.0)];
    let cut = cut_triangle(p, p.map(|q| q.y), 0);
    // The apex on the surface is dry by convention, yet the whole triangle is wetted.
    let TriangleCut::Submerged(piece) = cut else { panic!("{cut:?}") };
    let pieces = [piece];
    let rho_g = 1000.0 * 9.81;
    let f: Vector3<f64> = pieces.iter().map(|q| pressure_force(q, rho_g)).sum();
    let moment: Vector3<f64> =
        pieces.iter().map(|q| center_of_pressure(q).unwrap().cross(&pressure_force(q, rho_g))).sum();
    let area = 2.0;
    assert!((f.norm() - rho_g * area * (0.0 + 2.0 + 2.0) / 3.0).abs() < 1e-9);
    // Centre of pressure 3/4 down the median from the apex: (0, −1.5, 0). With F along z,
    // moment = cp × F; recover cp's x and y.
    let cp = Vector3::new(-moment.y / f.z, moment.x / f.z, 0.0);
    assert!((cp - v(0.0, -1.5, 0.0)).norm() < 1e-12, "{cp}");
}

fn box_force(size: Vector3<f64>, centre_y: f64) -> Vector3<f64> {
    let hull = shapes::cuboid(size / 2.0, 1).unwrap();
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let pose = BodyPose::new(Isometry3::translation(0.0, centre_y, 0.0), Point3::origin());
    scratch.compute_with_pieces(&view, &StepInput::new(pose, &FlatWater::new(0.0))).unwrap().force
}

#[test]
fn gazebo_plugin_box_references() {
    // Unit box centred on the surface: 5 027.6 N. 10 × 4 × 2 box (2 m tall) half under: 402 210 N.
    let unit = box_force(v(1.0, 1.0, 1.0), 0.0);
    assert!((unit.y - 5027.625).abs() < 1e-6, "{unit}");
    let big = box_force(v(10.0, 2.0, 4.0), 0.0);
    assert!((big.y - 402_210.0).abs() < 1e-3, "{big}");
    assert!(unit.xz().norm() < 1e-9 && big.xz().norm() < 1e-6);
}

/// The draft at which the cube's buoyancy balances its weight, by bisection on the pose.
fn equilibrium_draft(mass: f64, fluid: &Fluid<f64>) -> Option<f64> {
    let hull = shapes::cuboid(v(0.5, 0.5, 0.5), 1).unwrap();
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let mut lift = |draft: f64| {
        let pose = BodyPose::new(Isometry3::translation(0.0, 0.5 - draft, 0.0), Point3::origin());
        scratch.compute_with_pieces(&view, &StepInput::new(pose, &FlatWater::new(0.0)).fluid(*fluid)).unwrap().force.y
    };
    let weight = mass * fluid.gravity;
    if lift(1.0 + 1e-9) < weight {
        return None; // sinks
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if lift(mid) < weight { lo = mid } else { hi = mid }
    }
    Some(0.5 * (lo + hi))
}

#[test]
fn seed_cube_floats_at_its_archimedes_draft() {
    // The seed paper: a 1 m cube of 800 kg in fresh water floats 0.8 m deep; above 1000 kg
    // it sinks.
    let fresh = Fluid::fresh_water();
    let draft = equilibrium_draft(800.0, &fresh).unwrap();
    assert!((draft - 0.8).abs() < 1e-12, "{draft}");
    for mass in [100.0, 250.0, 500.0, 999.0] {
        let draft = equilibrium_draft(mass, &fresh).unwrap();
        assert!((draft - mass / 1000.0).abs() < 1e-12, "{mass} kg: {draft}");
    }
    assert_eq!(equilibrium_draft(1100.0, &fresh), None);
}
