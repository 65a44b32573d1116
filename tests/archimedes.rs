//! Flat water, closed hulls, random poses: the pressure sums must equal Archimedes.
//!
//! For every closed outward hull and pose, `ΣF = ρ g V_sub ŷ` and `τ = (B − G) × ΣF`, with
//! `V_sub` and `B` from the independent oracle `hull_validation::reference_submerged`
//! (clipping plus tetrahedra), to rounding: relative 1e-5 in f64.

use hull_core::nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use hull_core::water::FlatWater;
use hull_core::{BodyPose, Displacement, Fluid, OwnedHull, Scratch, StepInput, shapes};
use hull_validation::{Rng, reference_submerged, rel};

fn catamaran() -> OwnedHull<f64> {
    let hull = shapes::wigley(8.0, 0.8, 0.5, 0.4, 24, 8).unwrap();
    OwnedHull::merged(&[&hull.translated(Vector3::new(0.0, 0.0, -1.5)), &hull.translated(Vector3::new(0.0, 0.0, 1.5))])
        .unwrap()
}

fn hulls() -> Vec<(&'static str, OwnedHull<f64>)> {
    vec![
        ("box", shapes::cuboid(Vector3::new(1.0, 0.5, 2.0), 2).unwrap()),
        ("sphere", shapes::icosphere(1.5, 3).unwrap()),
        ("cylinder", shapes::cylinder(0.7, 3.0, 24, 4).unwrap()),
        ("wigley", shapes::wigley(10.0, 1.0, 0.625, 0.5, 32, 8).unwrap()),
        ("catamaran", catamaran()),
        ("torus", shapes::torus(2.0, 0.6, 32, 16).unwrap()),
    ]
}

/// Checks one pose; returns the submerged fraction of the hull's volume.
fn check_pose(name: &str, hull: &OwnedHull<f64>, position: Isometry3<f64>, com: Point3<f64>, level: f64) -> f64 {
    let view = hull.as_hull();
    let fluid = Fluid::sea_water();
    let mut scratch = Scratch::new(&view);
    let pose = BodyPose::new(position, com);
    let out = scratch.compute_with_pieces(&view, &StepInput::new(pose, &FlatWater::new(level)).fluid(fluid)).unwrap();
    let world: Vec<_> = view.vertices().iter().map(|v| position * v).collect();
    let (v_sub, b) = reference_submerged(&world, view.triangles(), level);
    let rho_g = fluid.specific_weight();
    let size = (view.properties().bounds_max - view.properties().bounds_min).norm();
    let force_scale = rho_g * view.properties().volume;
    let expected_force = Vector3::new(0.0, rho_g * v_sub, 0.0);
    let g = pose.center_of_mass_ws();
    let expected_torque = (b - g).cross(&expected_force);
    assert!(rel(out.force, expected_force, force_scale) < 1e-5, "{name}: force {} vs {}", out.force, expected_force);
    assert!(
        rel(out.torque, expected_torque, force_scale * size) < 1e-5,
        "{name}: torque {} vs {}",
        out.torque,
        expected_torque
    );
    // The displaced volume and centre of buoyancy that follow from the pieces.
    let displacement = Displacement::from_submerged(scratch.submerged(&view).unwrap());
    assert!((displacement.volume - v_sub).abs() <= 1e-5 * view.properties().volume, "{name}: volume");
    if v_sub > 1e-3 * view.properties().volume {
        let b_from_pieces = g + displacement.center;
        assert!((b_from_pieces - b).norm() <= 1e-5 * size, "{name}: centre of buoyancy {b_from_pieces} vs {b}");
    }
    v_sub / view.properties().volume
}

#[test]
fn random_poses_match_archimedes() {
    let mut rng = Rng(2024);
    for (name, hull) in hulls() {
        let size = (hull.properties().bounds_max - hull.properties().bounds_min).norm();
        let (mut dry, mut wet, mut partial) = (0, 0, 0);
        for _ in 0..60 {
            // Heights from fully dry to fully submerged, any rotation (heeled, capsized).
            let position = rng.pose(Vector3::new(50.0, 0.7 * size, 50.0));
            let com = hull.properties().centroid
                + Vector3::new(rng.range(-0.2, 0.2), rng.range(-0.3, 0.1), rng.range(-0.2, 0.2));
            let fraction = check_pose(name, &hull, position, com, rng.range(-1.0, 1.0));
            match fraction {
                f if f <= 0.0 => dry += 1,
                f if f >= 1.0 - 1e-9 => wet += 1,
                _ => partial += 1,
            }
        }
        assert!(dry > 0 && wet > 0 && partial > 20, "{name}: poses dry {dry}, wet {wet}, partial {partial}");
    }
}

#[test]
fn upright_box_matches_closed_form() {
    // A 2 × 1 × 4 box with its bottom at y = −0.3: V = 2·4·0.3, B at y = −0.15.
    let hull = shapes::cuboid(Vector3::new(1.0f64, 0.5, 2.0), 1).unwrap();
    let position = Isometry3::translation(3.0, 0.2, -7.0);
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let fluid = Fluid::sea_water();
    let out = scratch
        .compute_with_pieces(
            &view,
            &StepInput::new(BodyPose::new(position, Point3::origin()), &FlatWater::new(0.0)).fluid(fluid),
        )
        .unwrap();
    let v = 2.0 * 4.0 * 0.3;
    assert!((out.force - Vector3::new(0.0, fluid.specific_weight() * v, 0.0)).norm() < 1e-9 * out.force.norm());
    assert!(out.torque.norm() < 1e-9 * out.force.norm());
    let d = Displacement::from_submerged(scratch.submerged(&view).unwrap());
    assert!((d.volume - v).abs() < 1e-12);
    assert!((d.center - Vector3::new(0.0, -0.35, 0.0)).norm() < 1e-12, "{}", d.center);
    // Wetted area: bottom 8 m² plus the sides below water, 2·(2 + 4)·0.3.
    assert!((out.wetted_area - (8.0 + 3.6)).abs() < 1e-12, "{}", out.wetted_area);
    assert!((out.waterline_length - 12.0).abs() < 1e-12);
}

#[test]
fn sphere_cap_matches_analytic_volume_within_faceting() {
    // The icosphere's facets sit inside the sphere; refine until the cap volume
    // π h² (3r − h)/3 converges to it (error ∝ edge², so each subdivision ÷ ≈ 4).
    let r = 1.0;
    let h = 0.6;
    let exact = std::f64::consts::PI * h * h * (3.0 * r - h) / 3.0;
    let mut errors = Vec::new();
    for s in 2..=5 {
        let hull = shapes::icosphere(r, s).unwrap();
        let view = hull.as_hull();
        let mut scratch = Scratch::new(&view);
        let pose = BodyPose::new(Isometry3::translation(0.0, r - h, 0.0), Point3::origin());
        let fluid = Fluid { density: 1000.0, gravity: 10.0 };
        let out = scratch.compute_with_pieces(&view, &StepInput::new(pose, &FlatWater::new(0.0)).fluid(fluid)).unwrap();
        errors.push((out.force.y / fluid.specific_weight() - exact).abs() / exact);
    }
    for w in errors.windows(2) {
        assert!(w[1] < 0.35 * w[0], "cap volume error does not converge at second order: {errors:?}");
    }
    assert!(errors[3] < 2e-3, "{errors:?}");
}

#[test]
fn f32_matches_archimedes_to_single_precision() {
    // The same check in f32: relative 2e-5 is ~ 300 ulp of the force scale over a
    // 1280-triangle sphere, whose horizontal components cancel from terms of that scale.
    let hull64 = shapes::icosphere(1.5, 3).unwrap();
    let vertices: Vec<Point3<f32>> = hull64.vertices().iter().map(|p| p.cast()).collect();
    let hull = OwnedHull::new(vertices, hull64.triangles().to_vec()).unwrap();
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let fluid = Fluid::<f32>::sea_water();
    let mut rng = Rng(7);
    for _ in 0..40 {
        let p = rng.pose(Vector3::new(20.0, 1.5, 20.0));
        let pose32 = Isometry3::from_parts(
            Translation3::from(p.translation.vector.cast::<f32>()),
            UnitQuaternion::from_quaternion(p.rotation.quaternion().cast::<f32>()),
        );
        let out = scratch
            .compute_with_pieces(
                &view,
                &StepInput::new(BodyPose::new(pose32, Point3::origin()), &FlatWater::new(0.0f32)).fluid(fluid),
            )
            .unwrap();
        let world: Vec<_> = hull64.vertices().iter().map(|v| pose32.cast::<f64>() * v).collect();
        let (v_sub, b) = reference_submerged(&world, hull64.triangles(), 0.0);
        let scale = fluid.specific_weight() as f64 * hull64.properties().volume;
        let f = Vector3::new(0.0, fluid.specific_weight() as f64 * v_sub, 0.0);
        let g = pose32.cast::<f64>() * Point3::origin();
        assert!(rel(out.force.cast(), f, scale) < 2e-5, "{} vs {f}", out.force);
        assert!(rel(out.torque.cast(), (b - g).cross(&f), scale * 3.0) < 2e-5);
    }
}

#[test]
fn far_from_origin_f32_keeps_the_torque() {
    // A heeled ship 10 km from the origin in f32: the torque must match the same ship at
    // the origin, because everything is computed relative to the centre of mass.
    let hull64 = shapes::wigley(10.0, 1.0, 0.625, 0.5, 32, 8).unwrap();
    let vertices: Vec<Point3<f32>> = hull64.vertices().iter().map(|p| p.cast()).collect();
    let hull = OwnedHull::new(vertices, hull64.triangles().to_vec()).unwrap();
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let fluid = Fluid::<f32>::sea_water();
    let heel = UnitQuaternion::from_euler_angles(0.2f32, 0.0, 0.05);
    let run = |scratch: &mut Scratch<f32>, x: f32, z: f32| {
        let pose =
            BodyPose::new(Isometry3::from_parts(Translation3::new(x, -0.1, z), heel), Point3::new(0.0, -0.2, 0.0));
        scratch.compute_with_pieces(&view, &StepInput::new(pose, &FlatWater::new(0.0f32)).fluid(fluid)).unwrap()
    };
    let near = run(&mut scratch, 0.0, 0.0);
    let far = run(&mut scratch, 10_000.0, -7_000.0);
    let torque_scale = near.force.norm() * 10.0;
    assert!((far.torque - near.torque).norm() < 1e-5 * torque_scale, "{} vs {}", far.torque, near.torque);
    assert!((far.force - near.force).norm() < 1e-5 * near.force.norm());
}
