//! Same inputs, same outputs: bit for bit, across repeated runs and reused or fresh buffers
//! (the pieces' agreement with the forces they came from is `tests/pieces.rs`'s).

use hull_core::nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use hull_core::water::SeaState;
use hull_core::{BodyMotion, HydrodynamicParams, StepInput};
use hull_core::{BodyPose, Fluid, Hull, OwnedHull, Real, Scratch, WaterForces, shapes};

fn fingerprint<T: Real>(out: &WaterForces<T>, scratch: &Scratch<T>, hull: &Hull<'_, T>) -> Vec<u64> {
    let mut bits: Vec<u64> = out.force.iter().chain(out.torque.iter()).map(|x| x.to_f64().to_bits()).collect();
    bits.push(out.wetted_area.to_f64().to_bits());
    bits.push(out.waterline_length.to_f64().to_bits());
    for piece in scratch.submerged(hull).unwrap() {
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
        let out = scratch.compute_with_pieces(&view, &StepInput::new(pose, &sea).time(t)).unwrap();
        all.extend(fingerprint(&out, scratch, &view));
        let motion = BodyMotion {
            linear_velocity: Vector3::new(T::lit(3.0), T::lit(-0.4), T::lit(0.1)),
            angular_velocity: Vector3::new(T::lit(0.05), T::lit(0.2), T::zero()),
            mass: T::lit(4000.0),
        };
        let out = scratch
            .compute_with_pieces(
                &view,
                &StepInput::new(pose, &sea)
                    .time(t)
                    .dt(T::lit(0.2))
                    .motion(motion)
                    .params(HydrodynamicParams::default()),
            )
            .unwrap();
        all.extend(out.breakdown.iter().flat_map(|(_, w)| {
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

/// Flat water that only answers queries (no `uniform_elevation`): the solver takes the
/// general path (transform, batch query, heights) for it.
struct QueriedFlat(f64);

impl hull_core::water::WaterSurface<f64> for QueriedFlat {
    fn elevation(&self, _x: f64, _z: f64, _time: f64) -> Result<f64, hull_core::WaterError> {
        Ok(self.0)
    }
}

/// Still water takes its heights as a plane in the body frame (`h = h₀ + k · v`, no vertex
/// transformed); water that only answers queries takes them one per vertex. The two are the
/// same surface, so the forces of every kind, the wetted area and the pieces agree to
/// rounding (not bit for bit: the two formulas round differently).
#[test]
fn still_water_plane_agrees_with_the_queried_path() {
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
    let weight = fluid.specific_weight() * hull.properties().volume;
    for (k, level) in [0.0, 0.3, -1.7].into_iter().enumerate() {
        let pose = BodyPose::new(
            Isometry3::from_parts(
                Vector3::new(100.0 * k as f64, 0.1 + level, -3.0).into(),
                UnitQuaternion::from_euler_angles(0.3, 0.1, 0.7 * k as f64),
            ),
            Point3::new(0.0, 0.1, 0.0),
        );
        let (mut plane, mut queried) = (Scratch::new(&view), Scratch::new(&view));
        let (flat, answers) = (FlatWater::new(level), QueriedFlat(level));
        let a = plane
            .compute_with_pieces(
                &view,
                &StepInput::new(pose, &flat).dt(0.02).motion(motion).fluid(fluid).params(params),
            )
            .unwrap();
        let b = queried
            .compute_with_pieces(
                &view,
                &StepInput::new(pose, &answers).dt(0.02).motion(motion).fluid(fluid).params(params),
            )
            .unwrap();
        for ((kind, wa), (_, wb)) in a.breakdown.iter().zip(b.breakdown.iter()) {
            assert!((wa.force - wb.force).norm() <= 1e-11 * weight, "{kind}: {wa:?} vs {wb:?}");
            assert!((wa.torque - wb.torque).norm() <= 1e-10 * weight, "{kind}: {wa:?} vs {wb:?}");
        }
        assert!((a.wetted_area - b.wetted_area).abs() <= 1e-12 * a.hull_area);
        let (pa, pb) = (plane.submerged(&view).unwrap(), queried.submerged(&view).unwrap());
        assert_eq!(pa.len(), pb.len());
        let sources = |p: hull_core::Submerged<'_, f64>| {
            let mut v: Vec<u32> = p.iter().map(|t| t.source).collect();
            v.sort_unstable();
            v
        };
        assert_eq!(sources(pa), sources(pb));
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
        let err =
            Scratch::new(&view).compute_with_pieces(&view, &StepInput::new(pose, &FlatWater::new(level))).unwrap_err();
        assert_eq!(err, StepError::NonFiniteWaterHeight { vertex: 0 }, "level {level}");
    }
}
