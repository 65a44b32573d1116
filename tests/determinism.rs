//! Same inputs, same outputs: bit for bit, across repeated runs, reused or fresh buffers,
//! and the fused step versus its stages run one by one.

use hull_core::clip::cut_hull;
use hull_core::hydrostatics::sum_pressure;
use hull_core::nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use hull_core::step::prepare_vertices;
use hull_core::water::SeaState;
use hull_core::{BodyMotion, HydrodynamicParams};
use hull_core::{BodyPose, Fluid, OwnedHull, Real, Scratch, WaterForces, shapes};

fn fingerprint<T: Real>(out: &WaterForces<T>, scratch: &Scratch<T>) -> Vec<u64> {
    let mut bits: Vec<u64> = out.force.iter().chain(out.torque.iter()).map(|x| x.to_f64().to_bits()).collect();
    bits.push(out.wetted_area.to_f64().to_bits());
    bits.push(out.waterline_length.to_f64().to_bits());
    for piece in scratch.submerged() {
        bits.extend(piece.points.iter().flat_map(|p| p.iter().map(|x| x.to_f64().to_bits())));
        bits.extend(piece.depths.iter().map(|x| x.to_f64().to_bits()));
        bits.push(piece.source as u64);
    }
    bits
}

fn scene<T: Real>(hull: &OwnedHull<T>, scratch: &mut Scratch<T>) -> Vec<u64> {
    let sea = SeaState::jonswap(3.0, 8.0, 3.3).with_spreading(6.0).with_seed(9).airy::<T>(24).unwrap();
    let view = hull.as_hull();
    // The slamming history is state: start every scene from none.
    scratch.reset_history();
    let mut all = Vec::new();
    for k in 0..30 {
        let t = T::lit(k as f64 * 0.2);
        let rotation = UnitQuaternion::from_euler_angles(T::lit(0.2), T::lit(k as f64 * 0.1), T::lit(-0.05));
        let pose = BodyPose::new(
            Isometry3::from_parts(Vector3::new(t, T::lit(-0.3), t).into(), rotation),
            Point3::new(T::zero(), T::lit(-0.1), T::zero()),
        );
        let out = scratch.compute_hydrostatics(&view, &pose, &sea, t, &Fluid::sea_water()).unwrap();
        all.extend(fingerprint(&out, scratch));
        let motion = BodyMotion {
            linear_velocity: Vector3::new(T::lit(3.0), T::lit(-0.4), T::lit(0.1)),
            angular_velocity: Vector3::new(T::lit(0.05), T::lit(0.2), T::zero()),
            mass: T::lit(4000.0),
        };
        let out = scratch
            .compute_forces(
                &view,
                &pose,
                &motion,
                &sea,
                t,
                T::lit(0.2),
                &Fluid::sea_water(),
                &HydrodynamicParams::default(),
            )
            .unwrap();
        all.extend(out.breakdown.kinds().iter().flat_map(|(_, w)| {
            w.force.iter().chain(w.torque.iter()).map(|x| x.to_f64().to_bits()).collect::<Vec<_>>()
        }));
    }
    all
}

#[test]
fn repeated_runs_are_bit_identical_in_f64_and_f32() {
    let hull = shapes::wigley(10.0f64, 1.2, 0.6, 0.5, 30, 8).unwrap();
    let mut reused = Scratch::new(&hull.as_hull());
    let first = scene(&hull, &mut reused);
    assert_eq!(first, scene(&hull, &mut reused));
    assert_eq!(first, scene(&hull, &mut Scratch::new(&hull.as_hull())));

    let hull32 =
        OwnedHull::new(hull.vertices().iter().map(|p| p.cast::<f32>()).collect(), hull.triangles().to_vec()).unwrap();
    let mut s32 = Scratch::new(&hull32.as_hull());
    assert_eq!(scene(&hull32, &mut s32), scene(&hull32, &mut Scratch::new(&hull32.as_hull())));
}

#[test]
fn fused_step_equals_its_stages() {
    let hull = shapes::icosphere(1.3, 3).unwrap();
    let view = hull.as_hull();
    let sea = SeaState::pierson_moskowitz(2.0, 6.0).with_seed(3).airy::<f64>(16).unwrap();
    let fluid = Fluid::sea_water();
    let pose = BodyPose::new(
        Isometry3::from_parts(Vector3::new(4.0, -0.4, 1.0).into(), UnitQuaternion::from_euler_angles(0.4, 0.2, 0.9)),
        Point3::origin(),
    );
    let mut fused = Scratch::new(&view);
    let out = fused.compute_hydrostatics(&view, &pose, &sea, 1.5, &fluid).unwrap();

    let mut staged = Scratch::new(&view);
    let mut buffers = staged.buffers();
    prepare_vertices(&view, &pose, &sea, 1.5, &mut buffers).unwrap();
    let (n_sub, n_wl) =
        cut_hull(view.triangles(), buffers.points_rel, buffers.heights, buffers.submerged, buffers.waterline).unwrap();
    assert_eq!((n_sub, n_wl), (out.submerged_count, out.waterline_count));
    assert_eq!(&buffers.submerged[..n_sub], fused.submerged());
    assert_eq!(&buffers.waterline[..n_wl], fused.waterline());
    // The fused step sums the pieces in eight lanes (vector code, one accumulator per lane),
    // so its sums agree with the staged ones to rounding, not bit for bit: about 1e-16 of the
    // force in f64, far inside 1e-12.
    let (force, torque) = sum_pressure(&buffers.submerged[..n_sub], &fluid);
    assert!((force - out.force).norm() <= 1e-12 * force.norm(), "{force} {}", out.force);
    assert!((torque - out.torque).norm() <= 1e-12 * force.norm() * 1.3, "{torque} {}", out.torque);
}

/// Flat water that only answers queries (no `uniform_elevation`): the solver takes the
/// general path (transform, batch query, heights) for it.
struct QueriedFlat(f64);

impl hull_core::water::WaterSurface<f64> for QueriedFlat {
    fn elevation(&self, _x: f64, _z: f64, _time: f64) -> Result<f64, hull_core::WaterError> {
        Ok(self.0)
    }
}

#[test]
fn still_water_fast_path_equals_the_queried_path_bit_for_bit() {
    use hull_core::water::FlatWater;
    let hull = shapes::wigley(10.0f64, 1.2, 0.6, 0.5, 30, 8).unwrap();
    let view = hull.as_hull();
    let fluid = Fluid::sea_water();
    let params = HydrodynamicParams::default();
    let motion = BodyMotion {
        linear_velocity: Vector3::new(3.0, -0.2, 0.4),
        angular_velocity: Vector3::new(0.05, 0.1, -0.02),
        mass: 4000.0,
    };
    for (k, level) in [0.0, 0.3, -1.7].into_iter().enumerate() {
        let pose = BodyPose::new(
            Isometry3::from_parts(
                Vector3::new(100.0 * k as f64, 0.1, -3.0).into(),
                UnitQuaternion::from_euler_angles(0.3, 0.1, 0.7 * k as f64),
            ),
            Point3::new(0.0, 0.1, 0.0),
        );
        let mut fast = Scratch::new(&view);
        let mut queried = Scratch::new(&view);
        let a = fast.compute_forces(&view, &pose, &motion, &FlatWater::new(level), 0.0, 0.02, &fluid, &params).unwrap();
        let b = queried.compute_forces(&view, &pose, &motion, &QueriedFlat(level), 0.0, 0.02, &fluid, &params).unwrap();
        assert_eq!(fingerprint(&a, &fast), fingerprint(&b, &queried));
        assert_eq!(fast.heights(), queried.heights());
    }
}

#[test]
fn still_water_with_a_non_finite_level_names_the_first_vertex() {
    use hull_core::StepError;
    use hull_core::water::FlatWater;
    let hull = shapes::icosphere(1.0f64, 1).unwrap();
    let view = hull.as_hull();
    let pose = BodyPose::new(Isometry3::identity(), Point3::origin());
    for level in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let err = Scratch::new(&view)
            .compute_hydrostatics(&view, &pose, &FlatWater::new(level), 0.0, &Fluid::sea_water())
            .unwrap_err();
        assert_eq!(err, StepError::NonFiniteWaterHeight { vertex: 0 }, "level {level}");
    }
}
