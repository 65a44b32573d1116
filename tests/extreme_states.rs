//! Extreme states: a hull deep under water and far above it, spinning fast, moving at
//! 100 m/s, 1 cm and 400 m long, and 100 km from the origin. In each the forces stay finite
//! and "sensible", which each test states precisely; the yardsticks are Archimedes (a fully
//! submerged closed hull feels exactly `ρ g V` up, through its centroid), the energy rule
//! (every dissipative term opposes the motion) and invariance (the same answer wherever the
//! body is).

use hull_core::hydrodynamics::Damping;
use hull_core::nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use hull_core::water::{AiryWaves, FlatWater, WaterSurface, WaveComponent, WavePressure};
use hull_core::{
    BodyMotion, BodyPose, Fluid, ForceKind, HydrodynamicParams, OwnedHull, Real, Scratch, StepInput, WaterForces,
    shapes,
};

fn every_force() -> HydrodynamicParams<f64> {
    HydrodynamicParams { damping: Some(Damping::from_decay_time(1000.0, 800.0, 3.0)), ..HydrodynamicParams::default() }
}

fn finite<T: Real>(out: &WaterForces<T>) -> bool {
    out.force.iter().chain(out.torque.iter()).all(|x| x.is_finite())
        && out.breakdown.iter().all(|(_, w)| w.force.iter().chain(w.torque.iter()).all(|x| x.is_finite()))
        && out.wetted_area.is_finite()
        && out.waterline_length.is_finite()
}

/// Forces with every term on, two steps (so that slamming has a history), the second returned.
fn step_twice<T: Real, W: WaterSurface<T>>(
    hull: &OwnedHull<T>,
    pose: &BodyPose<T>,
    motion: &BodyMotion<T>,
    water: &W,
    params: &HydrodynamicParams<T>,
) -> WaterForces<T> {
    step_twice_counting(hull, pose, motion, water, params).0
}

/// [`step_twice`] with the counts of submerged pieces and waterline segments it kept.
fn step_twice_counting<T: Real, W: WaterSurface<T>>(
    hull: &OwnedHull<T>,
    pose: &BodyPose<T>,
    motion: &BodyMotion<T>,
    water: &W,
    params: &HydrodynamicParams<T>,
) -> (WaterForces<T>, usize, usize) {
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let fluid = Fluid::sea_water();
    let dt = T::lit(1.0 / 60.0);
    scratch
        .compute_with_pieces(
            &view,
            &StepInput::new(*pose, water).time(T::zero()).dt(dt).motion(*motion).fluid(fluid).params(*params),
        )
        .unwrap();
    let out = scratch
        .compute_with_pieces(
            &view,
            &StepInput::new(*pose, water).time(dt).dt(dt).motion(*motion).fluid(fluid).params(*params),
        )
        .unwrap();
    assert!(finite(&out), "non-finite output: {out:?}");
    (out, scratch.piece_counts().submerged(), scratch.waterline().len())
}

/// Deep under water (1 km), still water: the hydrostatic force is `ρ g V` up to 1e-9
/// relative, through the centroid (torque about the centroid ≤ 1e-9 ρ g V L), although the
/// pressure on each face is 10⁷ Pa and the faces' forces cancel to 1 part in 10³ of their
/// size. Every triangle is submerged whole; there is no waterline.
#[test]
fn deep_under_water_is_archimedes() {
    for (name, hull) in [
        ("sphere", shapes::icosphere(1.0, 3).unwrap()),
        ("wigley", shapes::wigley(20.0, 3.0, 1.5, 1.5, 30, 8).unwrap()),
        ("torus", shapes::torus(3.0, 1.0, 24, 12).unwrap()),
    ] {
        let centroid = hull.properties().centroid;
        let pose = BodyPose::new(
            Isometry3::from_parts(
                Translation3::new(5.0, -1000.0, -3.0),
                UnitQuaternion::from_euler_angles(0.4, 1.0, -0.2),
            ),
            centroid,
        );
        let (out, submerged, waterline) = step_twice_counting(
            &hull,
            &pose,
            &BodyMotion::at_rest(1000.0),
            &FlatWater::new(0.0),
            &HydrodynamicParams::default(),
        );
        let weight = Fluid::<f64>::sea_water().specific_weight() * hull.properties().volume;
        let f = out.breakdown[ForceKind::Hydrostatic].force;
        assert!((f.y - weight).abs() <= 1e-9 * weight, "{name}: {} vs {weight}", f.y);
        assert!(f.x.abs() + f.z.abs() <= 1e-9 * weight, "{name}: {f}");
        let size = (hull.properties().bounds_max - hull.properties().bounds_min).norm();
        assert!(out.breakdown[ForceKind::Hydrostatic].torque.norm() <= 1e-9 * weight * size, "{name}: {}", out.torque);
        assert_eq!(submerged, hull.triangles().len(), "{name}");
        assert_eq!(waterline, 0, "{name}");
        assert!((out.wetted_area - out.hull_area).abs() <= 1e-12 * out.hull_area);
    }
}

/// Deep under waves (1 km), linear pressure (the default) has decayed to the hydrostatic
/// `ρ g (mean − y)`: Archimedes exactly, no horizontal force. The surface-following option
/// keeps Kerner's `ρ g (η − y)` at any depth, so a small body there still feels the surface
/// slope, `F = ρ g V (−∂η/∂x, 1, −∂η/∂z)` (here to 2 % of the horizontal part for a sphere 60
/// times smaller than the wavelength): the limit that linear pressure removes.
#[test]
fn deep_under_waves_linear_pressure_has_decayed_and_surface_following_has_not() {
    let waves = AiryWaves::new([WaveComponent::new(2.0, 60.0, 0.3, 0.0, None, 9.81).unwrap()], 0.0, None).unwrap();
    let following = waves.clone().with_pressure(WavePressure::SurfaceFollowing);
    let hull = shapes::icosphere(1.0, 4).unwrap();
    let weight = Fluid::<f64>::sea_water().specific_weight() * hull.properties().volume;
    for (x, z, t) in [(5.0, -3.0, 0.0), (12.0, 4.0, 1.3), (-7.0, 20.0, 4.1)] {
        let pose = BodyPose::new(Isometry3::translation(x, -1000.0, z), Point3::origin());
        let mut scratch = Scratch::new(&hull.as_hull());
        let linear = scratch.compute_with_pieces(&hull.as_hull(), &StepInput::new(pose, &waves).time(t)).unwrap();
        let still =
            scratch.compute_with_pieces(&hull.as_hull(), &StepInput::new(pose, &FlatWater::new(0.0)).time(t)).unwrap();
        assert!(finite(&linear));
        assert!((linear.force - still.force).norm() <= 1e-9 * weight, "{} vs {}", linear.force, still.force);
        let out = scratch.compute_with_pieces(&hull.as_hull(), &StepInput::new(pose, &following).time(t)).unwrap();
        assert!(finite(&out));
        // The elevation's slope at the centre, by central differences.
        let e = 1e-4;
        let slope_x = (waves.elevation(x + e, z, t).unwrap() - waves.elevation(x - e, z, t).unwrap()) / (2.0 * e);
        let slope_z = (waves.elevation(x, z + e, t).unwrap() - waves.elevation(x, z - e, t).unwrap()) / (2.0 * e);
        let expected = Vector3::new(-slope_x, 1.0, -slope_z) * weight;
        let f = out.force;
        let horizontal = (expected.x.powi(2) + expected.z.powi(2)).sqrt();
        assert!(
            ((f.x - expected.x).powi(2) + (f.z - expected.z).powi(2)).sqrt() <= 0.02 * horizontal,
            "at ({x}, {z}): {f} vs {expected}"
        );
        assert!((f.y - weight).abs() <= 1e-3 * weight, "{} vs {weight}", f.y);
    }
}

/// Far above the water (1 km up, moving and spinning): no piece, no waterline, and exactly
/// zero force of every water kind; air resistance alone acts, against the motion.
#[test]
fn far_above_the_water_only_the_air_acts() {
    let hull = shapes::wigley(10.0, 1.5, 0.8, 0.8, 20, 6).unwrap();
    let pose = BodyPose::new(Isometry3::translation(0.0, 1000.0, 0.0), Point3::origin());
    let motion = BodyMotion {
        linear_velocity: Vector3::new(20.0, -5.0, 3.0),
        angular_velocity: Vector3::new(1.0, 2.0, -1.0),
        mass: 3000.0,
    };
    let (out, submerged, waterline) = step_twice_counting(&hull, &pose, &motion, &FlatWater::new(0.0), &every_force());
    assert_eq!((submerged, waterline), (0, 0));
    assert_eq!(out.wetted_area, 0.0);
    for (kind, w) in out.breakdown.iter() {
        if kind != ForceKind::Air {
            assert!(w.force == Vector3::zeros() && w.torque == Vector3::zeros(), "{kind}: {w:?}");
        }
    }
    assert!(out.breakdown[ForceKind::Air].force.dot(&motion.linear_velocity) < 0.0);
}

/// Spinning at 100 rad/s (a hull tip at 500 m/s) and moving at 100 m/s, half submerged:
/// finite, and every dissipative term takes power out, `F·v + τ·ω ≤ 0` for each kind with
/// the body's velocity field (the water is still). Magnitudes stay within the drag
/// equation's bound: no single kind exceeds `½ ρ C (v_max)² A_hull` with `C = 10`, a bound
/// that only a wrong unit or a missing square root would break.
#[test]
fn spinning_fast_and_moving_at_100_metres_per_second() {
    let hull = shapes::wigley(10.0, 1.5, 0.8, 0.8, 24, 8).unwrap();
    let fluid = Fluid::<f64>::sea_water();
    for (linear, angular) in [
        (Vector3::new(100.0, 0.0, 0.0), Vector3::zeros()),
        (Vector3::new(0.0, -100.0, 0.0), Vector3::zeros()),
        (Vector3::zeros(), Vector3::new(100.0, 0.0, 0.0)),
        (Vector3::new(30.0, 5.0, -60.0), Vector3::new(-20.0, 100.0, 40.0)),
    ] {
        let pose = BodyPose::new(
            Isometry3::from_parts(Translation3::new(0.0, 0.1, 0.0), UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1)),
            Point3::origin(),
        );
        let motion = BodyMotion { linear_velocity: linear, angular_velocity: angular, mass: 3000.0 };
        let out = step_twice(&hull, &pose, &motion, &FlatWater::new(0.0), &every_force());
        let v_max = linear.norm() + angular.norm() * 5.0;
        let bound = 0.5 * fluid.density * 10.0 * v_max * v_max * out.hull_area;
        for (kind, w) in out.breakdown.iter().skip(1) {
            let power = w.force.dot(&linear) + w.torque.dot(&angular);
            let scale = w.force.norm() * linear.norm() + w.torque.norm() * angular.norm();
            assert!(power <= 1e-9 * scale, "{kind} injects {power} W at v = {linear}, ω = {angular}");
            assert!(w.force.norm() <= bound, "{kind}: {} N above the bound {bound} N", w.force.norm());
        }
    }
}

/// A 1 cm box and a 400 m box, f32 and f64, half submerged: the draft's buoyancy is
/// `ρ g V_sub` to 1e-5 (f32) / 1e-12 (f64) relative, the same relative accuracy at both
/// sizes, and the centre of buoyancy is where geometry puts it.
#[test]
fn tiny_and_huge_hulls_keep_their_relative_accuracy() {
    fn check<T: Real>(half: f64, tolerance: f64) {
        let extents = Vector3::new(T::lit(half), T::lit(0.25 * half), T::lit(0.5 * half));
        let hull = shapes::cuboid(extents, 3).unwrap();
        let view = hull.as_hull();
        let mut scratch = Scratch::new(&view);
        let draft = 0.3 * half; // of a box 0.5 half tall
        let pose =
            BodyPose::new(Isometry3::translation(T::zero(), T::lit(0.25 * half - draft), T::zero()), Point3::origin());
        let fluid = Fluid::<T>::sea_water();
        let out = scratch
            .compute_with_pieces(&view, &StepInput::new(pose, &FlatWater::new(T::zero())).time(T::zero()).fluid(fluid))
            .unwrap();
        let volume = 2.0 * half * 2.0 * 0.5 * half * draft;
        let expected = fluid.specific_weight().to_f64() * volume;
        let got = out.force.y.to_f64();
        assert!((got - expected).abs() <= tolerance * expected, "half {half}: {got} vs {expected}");
        // Upright and symmetric: no torque beyond rounding.
        let torque = out.torque.norm().to_f64();
        assert!(torque <= tolerance * expected * half, "half {half}: torque {torque}");
        let waterline = out.waterline_length.to_f64();
        let perimeter = 2.0 * (2.0 * half + half);
        assert!((waterline - perimeter).abs() <= tolerance * perimeter, "{waterline} vs {perimeter}");
    }
    for half in [0.005, 200.0] {
        check::<f32>(half, 1e-5);
        check::<f64>(half, 1e-12);
    }
}

/// 100 km from the origin, in f32: the forces equal those at the origin (same hull, pose
/// relative to the water, waves shifted with it) to the f32 precision of the hull's own
/// size, not of 100 km: relative 1e-4 on the force, 1e-4 ρ g V L on the torque.
#[test]
fn a_hull_100_km_from_the_origin_keeps_its_precision_in_f32() {
    let sphere = shapes::icosphere(1.0f64, 3).unwrap();
    let wigley = shapes::wigley(12.0f64, 2.0, 1.0, 1.0, 24, 8).unwrap();
    for (name, hull) in [("sphere", sphere), ("wigley", wigley)] {
        let hull32 =
            OwnedHull::new(hull.vertices().iter().map(|p| p.cast::<f32>()).collect(), hull.triangles().to_vec())
                .unwrap();
        let rotation = UnitQuaternion::from_euler_angles(0.2f32, 0.7, -0.1);
        let motion = BodyMotion {
            linear_velocity: Vector3::new(4.0f32, -0.5, 1.0),
            angular_velocity: Vector3::new(0.2, 0.1, -0.3),
            mass: 2000.0,
        };
        let params: HydrodynamicParams<f32> = every_force().cast();
        let at = |x: f32, z: f32| {
            let pose = BodyPose::new(Isometry3::from_parts(Translation3::new(x, -0.3, z), rotation), Point3::origin());
            // Flat water: the surface is the same everywhere, so the answers must agree.
            step_twice(&hull32, &pose, &motion, &FlatWater::new(0.0f32), &params)
        };
        let near = at(0.0, 0.0);
        let far = at(100_000.0, -100_000.0);
        let weight = 1025.0 * 9.81 * hull.properties().volume as f32;
        let size = (hull.properties().bounds_max - hull.properties().bounds_min).norm() as f32;
        for ((kind, a), (_, b)) in near.breakdown.iter().zip(far.breakdown.iter()) {
            let scale = weight.max(a.force.norm());
            assert!((a.force - b.force).norm() <= 1e-4 * scale, "{name} {kind}: {} vs {}", a.force, b.force);
            assert!((a.torque - b.torque).norm() <= 1e-4 * scale * size, "{name} {kind}: {} vs {}", a.torque, b.torque);
        }
        assert!((near.wetted_area - far.wetted_area).abs() <= 1e-4 * near.wetted_area);
    }
}

/// Air drag takes power out of the motion relative to the air, rotation included: each dry
/// face meets the apparent wind `v_G + ω × r − wind` there, so `F·(v_G − wind) + τ·ω ≤ 0`
/// for random spins up to 10 rad/s, speeds and winds up to 10 m/s, and poses from half
/// submerged to far above the water. (With the body's centre-of-mass velocity alone a spin
/// drew power from nowhere: issue 16 measured +0.2 MW for a 10 m hull at 5 rad/s.)
#[test]
fn air_drag_takes_power_out_of_fast_spins() {
    let hull = shapes::wigley(10.0, 1.5, 0.8, 0.8, 24, 8).unwrap();
    let mut rng = hull_validation::Rng(61);
    let mut spun = 0;
    for _ in 0..200 {
        let pose = BodyPose::new(
            Isometry3::from_parts(
                Translation3::new(0.0, rng.range(0.0, 3.0), 0.0),
                UnitQuaternion::from_euler_angles(rng.range(-3.0, 3.0), rng.range(-1.5, 1.5), rng.range(-3.0, 3.0)),
            ),
            Point3::origin(),
        );
        let vector =
            |rng: &mut hull_validation::Rng, r: f64| Vector3::new(rng.range(-r, r), rng.range(-r, r), rng.range(-r, r));
        let motion = BodyMotion {
            linear_velocity: vector(&mut rng, 10.0),
            angular_velocity: vector(&mut rng, 10.0),
            mass: 3000.0,
        };
        let wind = vector(&mut rng, 10.0);
        let mut params = HydrodynamicParams::none();
        params.air = Some(hull_core::hydrodynamics::AirResistance { density: 1.225, coefficient: 0.8, wind });
        let out = step_twice(&hull, &pose, &motion, &FlatWater::new(0.0), &params);
        let w = out.breakdown[ForceKind::Air];
        let relative = motion.linear_velocity - wind;
        let power = w.force.dot(&relative) + w.torque.dot(&motion.angular_velocity);
        let scale = w.force.norm() * relative.norm() + w.torque.norm() * motion.angular_velocity.norm();
        assert!(
            power <= 1e-9 * scale,
            "air injects {power} W at v = {}, ω = {}, wind = {wind}",
            motion.linear_velocity,
            motion.angular_velocity
        );
        spun += usize::from(w.torque.dot(&motion.angular_velocity) < 0.0);
    }
    // The spins were resisted, not only the translations.
    assert!(spun > 100, "{spun} of 200 spins resisted");
}
