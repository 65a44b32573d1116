//! Continuity of the cutting and the pressure sums (property tests).
//!
//! The hydrostatic force on a triangle, `F(h) = −ρ g ∫ max(−h(x), 0) n dA` with `h` the linear
//! interpolation of the vertex heights, has `|∂F/∂hᵢ| = ρ g ∫_wet λᵢ dA ≤ ρ g A/3`. So the cut
//! must satisfy the Lipschitz bound `|ΔF| ≤ ρ g (A/3) Σ|Δhᵢ|` for any change of heights,
//! across every case boundary, including vertices exactly at `h = 0` and triangles lying in
//! the surface. The wetted area is continuous too, except for a triangle lying in the
//! surface (it is all wet or all dry, and its pressure is zero either way).

use hull_core::clip::{TriangleCut, cut_triangle};
use hull_core::hydrostatics::pressure_force;
use hull_core::nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use hull_core::water::FlatWater;
use hull_core::{BodyPose, Fluid, Scratch, StepInput, shapes};
use proptest::prelude::*;

const RHO_G: f64 = 1025.0 * 9.81;

fn force_and_area(p: [Vector3<f64>; 3], h: [f64; 3]) -> (Vector3<f64>, f64) {
    let pieces: Vec<_> = match cut_triangle(p, h, 0) {
        TriangleCut::Dry => vec![],
        TriangleCut::Submerged(q) | TriangleCut::OneBelow { piece: q, .. } => vec![q],
        TriangleCut::TwoBelow { pieces, .. } => pieces.to_vec(),
    };
    for q in &pieces {
        assert!(q.depths.iter().all(|d| *d >= 0.0 && d.is_finite()));
        assert!(q.points.iter().all(|c| c.iter().all(|x| x.is_finite())));
    }
    (pieces.iter().map(|q| pressure_force(q, RHO_G)).sum(), pieces.iter().map(|q| q.area()).sum())
}

fn point() -> impl Strategy<Value = Vector3<f64>> {
    (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// Heights that hit the special values often: exactly zero, and tiny of either sign.
fn height() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -1.0..1.0f64,
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => -1e-300..1e-300f64,
        1 => -1e-9..1e-9f64,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn force_is_lipschitz_in_the_heights(
        p in [point(), point(), point()],
        h in [height(), height(), height()],
        dh in [height(), height(), height()],
    ) {
        let area = (p[1] - p[0]).cross(&(p[2] - p[0])).norm() / 2.0;
        let h2 = [h[0] + dh[0] * 1e-3, h[1] + dh[1] * 1e-3, h[2] + dh[2] * 1e-3];
        let (f1, a1) = force_and_area(p, h);
        let (f2, a2) = force_and_area(p, h2);
        let change: f64 = (0..3).map(|k| (h2[k] - h[k]).abs()).sum();
        let bound = RHO_G * area / 3.0 * change;
        // Rounding: a few ulp of the largest force term, ρ g A max|h|.
        let max_h = h.iter().chain(h2.iter()).fold(0.0f64, |m, x| m.max(x.abs()));
        let rounding = 1e-12 * RHO_G * area * (max_h + 1.0);
        prop_assert!((f2 - f1).norm() <= bound + rounding, "ΔF {} > bound {}", (f2 - f1).norm(), bound);
        prop_assert!(a1 <= area * (1.0 + 1e-12) + 1e-15 && a2 <= area * (1.0 + 1e-12) + 1e-15);
    }

    #[test]
    fn wetted_area_is_continuous_unless_the_triangle_lies_in_the_surface(
        p in [point(), point(), point()],
        h in [height(), height(), height()],
        dh in [-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64],
    ) {
        let spread = h.iter().fold(f64::MIN, |m, x| m.max(*x)) - h.iter().fold(f64::MAX, |m, x| m.min(*x));
        prop_assume!(spread > 1e-3);
        let area = (p[1] - p[0]).cross(&(p[2] - p[0])).norm() / 2.0;
        let eps = 1e-9;
        let h2 = [h[0] + dh[0] * eps, h[1] + dh[1] * eps, h[2] + dh[2] * eps];
        let (_, a1) = force_and_area(p, h);
        let (_, a2) = force_and_area(p, h2);
        // The wet fraction moves by at most (change of heights) / (spread of heights) per corner.
        let bound = area * 3.0 * 3.0 * eps / spread;
        prop_assert!((a2 - a1).abs() <= bound + 1e-12 * area, "ΔA {} > {}", (a2 - a1).abs(), bound);
    }

    #[test]
    fn pose_changes_move_the_hull_force_continuously(
        x in -3.0..3.0f64, y in -1.5..1.5f64, roll in -3.2..3.2f64, pitch in -1.6..1.6f64,
        d in [-1.0..1.0f64, -1.0..1.0f64],
    ) {
        // A cube and a sphere: |ΔF| ≤ ρ g (A_hull/3)·3·max|Δy_vertex|, from the per-triangle bound.
        for hull in [shapes::cuboid(Vector3::new(0.5, 0.5, 0.5), 2).unwrap(), shapes::icosphere(1.0, 2).unwrap()] {
            let view = hull.as_hull();
            let mut scratch = Scratch::new(&view);
            let fluid = Fluid::sea_water();
            let mut force = |ty: f64, r: f64| {
                let pose = Isometry3::from_parts(Translation3::new(x, ty, 0.0), UnitQuaternion::from_euler_angles(r, pitch, 0.0));
                scratch.compute_with_pieces(&view, &StepInput::new(BodyPose::new(pose, Point3::origin()), &FlatWater::new(0.0)).fluid(fluid)).unwrap().force
            };
            let (dy, dr) = (d[0] * 1e-6, d[1] * 1e-6);
            let f1 = force(y, roll);
            let f2 = force(y + dy, roll + dr);
            let radius = view.vertices().iter().map(|p| p.coords.norm()).fold(0.0, f64::max);
            let max_move = dy.abs() + dr.abs() * radius;
            let bound = fluid.specific_weight() * view.properties().area * max_move;
            prop_assert!((f2 - f1).norm() <= bound * (1.0 + 1e-6) + 1e-9 * f1.norm().max(1.0));
        }
    }
}

#[test]
fn triangle_lying_in_the_surface_has_zero_force_on_either_side() {
    let p = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 1.0)];
    for h in [[0.0; 3], [-1e-300; 3], [1e-300; 3], [0.0, -0.0, 0.0]] {
        let (f, _) = force_and_area(p, h);
        assert!(f.norm() <= RHO_G * 0.5 * 1e-300, "{h:?}: {f}");
    }
}
