//! The hydrodynamic terms: zero at rest, never injecting energy, scaling as their formulas
//! say, acting on the velocity relative to the water, slamming only on entry.

use hull_core::hydrodynamics::{Damping, PressureDrag, Suction, friction_coefficient};
use hull_core::nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use hull_core::water::{FlatWater, WithCurrent};
use hull_core::{
    BodyMotion, BodyPose, BufferKind, Fluid, ForceKind, HydrodynamicParams, OwnedHull, Scratch, StepError, StepInput,
    WaterForces, shapes,
};
use hull_validation::Rng;

const DT: f64 = 0.02;

fn all_on() -> HydrodynamicParams<f64> {
    HydrodynamicParams { damping: Some(Damping::from_decay_time(1000.0, 500.0, 5.0)), ..HydrodynamicParams::default() }
}

fn hulls() -> Vec<(&'static str, OwnedHull<f64>)> {
    vec![
        ("box", shapes::cuboid(Vector3::new(1.0, 0.5, 2.0), 2).unwrap()),
        ("sphere", shapes::icosphere(1.5, 2).unwrap()),
        ("wigley", shapes::wigley(10.0, 1.0, 0.625, 0.5, 24, 6).unwrap()),
        ("torus", shapes::torus(2.0, 0.6, 24, 12).unwrap()),
    ]
}

fn step(
    scratch: &mut Scratch<f64>,
    hull: &OwnedHull<f64>,
    pose: Isometry3<f64>,
    motion: BodyMotion<f64>,
    current: Vector3<f64>,
    params: &HydrodynamicParams<f64>,
) -> WaterForces<f64> {
    let water = WithCurrent::new(FlatWater::new(0.0), current);
    let pose = BodyPose::new(pose, Point3::origin());
    scratch
        .compute_with_pieces(&hull.as_hull(), &StepInput::new(pose, &water).dt(DT).motion(motion).params(*params))
        .unwrap()
}

#[test]
fn at_rest_in_still_water_every_hydrodynamic_term_is_exactly_zero() {
    let mut rng = Rng(1);
    for (name, hull) in hulls() {
        let mut scratch = Scratch::new(&hull.as_hull());
        for _ in 0..10 {
            let pose = rng.pose(Vector3::new(5.0, 1.0, 5.0));
            // Twice, so that slamming has a history on the second step.
            for _ in 0..2 {
                let out = step(&mut scratch, &hull, pose, BodyMotion::at_rest(1000.0), Vector3::zeros(), &all_on());
                for (kind, w) in out.breakdown.iter().skip(1) {
                    assert!(w.force == Vector3::zeros() && w.torque == Vector3::zeros(), "{name}: {kind} = {w:?}");
                }
            }
        }
    }
}

#[test]
fn no_dissipative_term_injects_energy() {
    // In a uniform current the relative velocity field is rigid, v_i = v_rel + ω × c_i, so a
    // term's power against it is F·v_rel + τ·ω = Σ F_i·v_i, which must not be positive.
    let mut rng = Rng(2);
    let params = all_on();
    for (name, hull) in hulls() {
        let mut scratch = Scratch::new(&hull.as_hull());
        let radius = hull.vertices().iter().map(|p| p.coords.norm()).fold(0.0, f64::max);
        for _ in 0..40 {
            let pose = rng.pose(Vector3::new(5.0, 0.8 * radius, 5.0));
            let current = Vector3::new(rng.range(-2.0, 2.0), 0.0, rng.range(-2.0, 2.0));
            let motion = BodyMotion {
                linear_velocity: Vector3::new(rng.range(-8.0, 8.0), rng.range(-3.0, 3.0), rng.range(-8.0, 8.0)),
                // Up to 10 rad/s about each axis: spins where ω × r outruns v_G.
                angular_velocity: Vector3::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0), rng.range(-10.0, 10.0)),
                mass: 1000.0,
            };
            // A previous step with a slower, shallower state, so that slamming can act.
            let before = Isometry3::from_parts(
                Translation3::from(pose.translation.vector + Vector3::new(0.0, 0.1, 0.0)),
                pose.rotation,
            );
            step(
                &mut scratch,
                &hull,
                before,
                BodyMotion { linear_velocity: motion.linear_velocity * 0.5, ..motion },
                current,
                &params,
            );
            let out = step(&mut scratch, &hull, pose, motion, current, &params);
            let v_rel = motion.linear_velocity - current;
            let b = out.breakdown;
            for (kind, w) in [
                ("damping", b[ForceKind::Damping]),
                ("viscous", b[ForceKind::Viscous]),
                ("pressure_drag", b[ForceKind::PressureDrag]),
                ("suction", b[ForceKind::Suction]),
                ("slamming", b[ForceKind::Slamming]),
            ] {
                let power = w.force.dot(&v_rel) + w.torque.dot(&motion.angular_velocity);
                let scale =
                    (w.force.norm() * v_rel.norm() + w.torque.norm() * motion.angular_velocity.norm()).max(1e-300);
                assert!(power <= 1e-9 * scale, "{name}: {kind} power {power} > 0 (scale {scale})");
            }
            // Air acts on the motion relative to the (still) air, the rotation included.
            let air = b[ForceKind::Air];
            let power = air.force.dot(&motion.linear_velocity) + air.torque.dot(&motion.angular_velocity);
            let scale =
                air.force.norm() * motion.linear_velocity.norm() + air.torque.norm() * motion.angular_velocity.norm();
            assert!(power <= 1e-9 * scale.max(1e-300), "{name}: air power {power} > 0");
            // Suction is bounded: |F| ≤ (C_SD1 s + C_SD2 s²) A_wet with s the largest point speed.
            let suction = params.suction.unwrap();
            let s_max = (v_rel.norm() + motion.angular_velocity.norm() * radius) / suction.reference_speed;
            let bound = (suction.linear * s_max + suction.quadratic * s_max * s_max) * out.wetted_area;
            assert!(
                b[ForceKind::Suction].force.norm() <= bound * (1.0 + 1e-12),
                "{name}: suction {} > {bound}",
                b[ForceKind::Suction].force.norm()
            );
        }
    }
}

#[test]
fn breakdown_sums_to_the_total() {
    let hull = shapes::wigley(10.0, 1.0, 0.625, 0.5, 24, 6).unwrap();
    let mut scratch = Scratch::new(&hull.as_hull());
    let motion = BodyMotion {
        linear_velocity: Vector3::new(4.0, -1.0, 0.5),
        angular_velocity: Vector3::new(0.1, 0.3, -0.2),
        mass: 3000.0,
    };
    let pose =
        Isometry3::from_parts(Translation3::new(0.0, -0.1, 0.0), UnitQuaternion::from_euler_angles(0.1, 0.2, 0.05));
    // The step before: higher and slower, so that the hull slams into the water now.
    let before = Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.0), pose.rotation);
    step(
        &mut scratch,
        &hull,
        before,
        BodyMotion { linear_velocity: motion.linear_velocity * 0.3, ..motion },
        Vector3::zeros(),
        &all_on(),
    );
    let out = step(&mut scratch, &hull, pose, motion, Vector3::zeros(), &all_on());
    let total = out.breakdown.total();
    assert_eq!((total.force, total.torque), (out.force, out.torque));
    // Every hydrodynamic kind acts, but radiation, which the integrator adapter applies
    // (tests/radiation.rs): hull-core's step leaves it zero.
    for (kind, w) in out.breakdown.iter().skip(1) {
        assert_eq!(w.force.norm() > 0.0, kind != ForceKind::Radiation, "{kind}: {:?}", out.breakdown);
    }
}

fn drag_at(speed: f64, params: &HydrodynamicParams<f64>) -> WaterForces<f64> {
    let hull = shapes::wigley(10.0, 1.0, 0.625, 0.5, 32, 8).unwrap();
    let mut scratch = Scratch::new(&hull.as_hull());
    let motion =
        BodyMotion { linear_velocity: Vector3::new(speed, 0.0, 0.0), angular_velocity: Vector3::zeros(), mass: 2800.0 };
    step(&mut scratch, &hull, Isometry3::identity(), motion, Vector3::zeros(), params)
}

#[test]
fn drag_scales_as_the_formulas_say_and_is_symmetric() {
    let viscous_only =
        HydrodynamicParams { viscous: HydrodynamicParams::default().viscous, ..HydrodynamicParams::none() };
    let nu = viscous_only.viscous.unwrap().kinematic_viscosity;
    let (v1, v2) = (2.0, 4.0);
    let (f1, f2) = (
        drag_at(v1, &viscous_only).breakdown[ForceKind::Viscous].force.x,
        drag_at(v2, &viscous_only).breakdown[ForceKind::Viscous].force.x,
    );
    // The wetted length along the flow of an upright Wigley hull is its length, 10 m.
    let ratio_cf = friction_coefficient(v2 * 10.0 / nu, 1e3) / friction_coefficient(v1 * 10.0 / nu, 1e3);
    let exponent = (f2 / f1).ln() / 2f64.ln();
    let expected = 2.0 + ratio_cf.ln() / 2f64.ln();
    assert!((exponent - expected).abs() < 1e-9, "viscous exponent {exponent} vs {expected}");
    assert!(f1 < 0.0 && f2 < 0.0, "drag opposes the motion");

    let only = |linear: f64, quadratic: f64| HydrodynamicParams {
        pressure_drag: Some(PressureDrag { linear, quadratic, falloff: 0.5, reference_speed: 1.0 }),
        suction: Some(Suction { linear, quadratic, falloff: 0.5, reference_speed: 1.0 }),
        ..HydrodynamicParams::none()
    };
    for (params, power) in [(only(0.0, 100.0), 2.0), (only(100.0, 0.0), 1.0)] {
        let a = drag_at(v1, &params).breakdown;
        let b = drag_at(v2, &params).breakdown;
        for (fa, fb) in [
            (a[ForceKind::PressureDrag].force.x, b[ForceKind::PressureDrag].force.x),
            (a[ForceKind::Suction].force.x, b[ForceKind::Suction].force.x),
        ] {
            let exponent = (fb / fa).ln() / 2f64.ln();
            assert!((exponent - power).abs() < 1e-9, "exponent {exponent} vs {power}");
        }
    }
    // Straight ahead, the port–starboard symmetric hull feels no side force, no roll and no
    // yaw moment (to rounding of the force scale).
    let out = drag_at(5.0, &all_on());
    let scale = out.force.norm();
    let hydro = out.breakdown[ForceKind::Viscous].force
        + out.breakdown[ForceKind::PressureDrag].force
        + out.breakdown[ForceKind::Suction].force;
    assert!(hydro.x < 0.0);
    assert!(out.force.z.abs() < 1e-9 * scale, "side force {}", out.force.z);
    assert!(out.torque.y.abs() < 1e-9 * scale * 10.0, "yaw moment {}", out.torque.y);
    assert!(out.torque.x.abs() < 1e-9 * scale * 10.0, "roll moment {}", out.torque.x);
}

#[test]
fn currents_push_a_hull_at_rest_and_leave_a_drifting_one_alone() {
    let hull = shapes::wigley(10.0, 1.0, 0.625, 0.5, 24, 6).unwrap();
    let mut scratch = Scratch::new(&hull.as_hull());
    let current = Vector3::new(1.5, 0.0, -0.5);
    let params = all_on();
    // At rest in the world, the current drags the hull along with it.
    let out = step(&mut scratch, &hull, Isometry3::identity(), BodyMotion::at_rest(2800.0), current, &params);
    let water_drag = out.force - out.breakdown[ForceKind::Hydrostatic].force - out.breakdown[ForceKind::Air].force;
    assert!(water_drag.dot(&current) > 0.0, "{water_drag}");
    // Drifting with the current (in still air moving with it too), nothing acts but buoyancy.
    let drifting = BodyMotion { linear_velocity: current, ..BodyMotion::at_rest(2800.0) };
    let mut with_wind = params;
    with_wind.air.as_mut().unwrap().wind = current;
    scratch.reset_history();
    for _ in 0..2 {
        let out = step(&mut scratch, &hull, Isometry3::identity(), drifting, current, &with_wind);
        for (kind, w) in out.breakdown.iter().skip(1) {
            assert!(w.force == Vector3::zeros() && w.torque == Vector3::zeros(), "{kind} = {w:?}");
        }
    }
}

/// Slamming on the second of two steps of a sphere moving vertically at `speed` (m/s,
/// negative down) near the surface.
fn slam(speed: f64) -> Vector3<f64> {
    let hull = shapes::icosphere(1.0, 3).unwrap();
    let mut scratch = Scratch::new(&hull.as_hull());
    let params = HydrodynamicParams { slamming: HydrodynamicParams::default().slamming, ..HydrodynamicParams::none() };
    let motion =
        BodyMotion { linear_velocity: Vector3::new(0.0, speed, 0.0), angular_velocity: Vector3::zeros(), mass: 500.0 };
    let y0 = 0.9;
    step(&mut scratch, &hull, Isometry3::translation(0.0, y0, 0.0), motion, Vector3::zeros(), &params);
    let out =
        step(&mut scratch, &hull, Isometry3::translation(0.0, y0 + speed * DT, 0.0), motion, Vector3::zeros(), &params);
    out.breakdown[ForceKind::Slamming].force
}

#[test]
fn slamming_acts_on_entry_only_and_rises_with_entry_speed() {
    let forces: Vec<f64> = [-0.5, -1.0, -2.0, -4.0].iter().map(|&v| slam(v).y).collect();
    assert!(forces[0] > 0.0, "an entering sphere is slowed: {forces:?}");
    for w in forces.windows(2) {
        assert!(w[1] > w[0], "slamming does not rise with entry speed: {forces:?}");
    }
    // Leaving the water: no slamming.
    assert_eq!(slam(2.0), Vector3::zeros());
    // Steady draft: at rest, and moving ahead at constant speed over flat water.
    let hull = shapes::wigley(10.0, 1.0, 0.625, 0.5, 24, 6).unwrap();
    let mut scratch = Scratch::new(&hull.as_hull());
    let params = all_on();
    let ahead = BodyMotion { linear_velocity: Vector3::new(6.0, 0.0, 0.0), ..BodyMotion::at_rest(2800.0) };
    let mut last = None;
    for k in 0..5 {
        let pose = Isometry3::translation(6.0 * DT * k as f64, 0.0, 0.0);
        last = Some(step(&mut scratch, &hull, pose, ahead, Vector3::zeros(), &params));
    }
    let out = last.unwrap();
    // Translating the hull changes its relative geometry only by rounding.
    assert!(
        out.breakdown[ForceKind::Slamming].force.norm() <= 1e-12 * out.breakdown[ForceKind::PressureDrag].force.norm(),
        "{:?}",
        out.breakdown[ForceKind::Slamming]
    );
}

#[test]
fn hydrostatics_only_is_the_hydrostatic_step() {
    let hull = shapes::icosphere(1.0, 3).unwrap();
    let view = hull.as_hull();
    let mut a = Scratch::new(&view);
    let mut b = Scratch::new(&view);
    let pose = BodyPose::new(
        Isometry3::from_parts(Translation3::new(0.3, 0.2, 0.0), UnitQuaternion::from_euler_angles(0.3, 0.1, 0.2)),
        Point3::origin(),
    );
    let motion = BodyMotion {
        linear_velocity: Vector3::new(1.0, 2.0, 3.0),
        angular_velocity: Vector3::new(0.5, 0.0, 0.1),
        mass: 100.0,
    };
    let water = FlatWater::new(0.0);
    let fluid = Fluid::sea_water();
    let x = a
        .compute_with_pieces(
            &view,
            &StepInput::new(pose, &water).dt(DT).motion(motion).fluid(fluid).params(HydrodynamicParams::none()),
        )
        .unwrap();
    let y = b.compute_with_pieces(&view, &StepInput::new(pose, &water).fluid(fluid)).unwrap();
    assert_eq!(x, y);
    assert_eq!(a.submerged(&view).unwrap(), b.submerged(&view).unwrap());
}

#[test]
fn bad_parameters_are_typed_errors() {
    let hull = shapes::cuboid(Vector3::new(0.5, 0.5, 0.5), 1).unwrap();
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let pose = BodyPose::new(Isometry3::identity(), Point3::origin());
    let water = FlatWater::new(0.0);
    let fluid = Fluid::sea_water();
    let motion = BodyMotion::at_rest(800.0);
    let mut run = |motion: &BodyMotion<f64>, dt: f64, fluid: &Fluid<f64>, params: &HydrodynamicParams<f64>| {
        scratch
            .compute_with_pieces(
                &view,
                &StepInput::new(pose, &water).dt(dt).motion(*motion).fluid(*fluid).params(*params),
            )
            .unwrap_err()
    };
    let ok = HydrodynamicParams::default();
    assert_eq!(run(&motion, 0.0, &fluid, &ok), StepError::InvalidTimeStep);
    assert_eq!(run(&motion, -0.1, &fluid, &ok), StepError::InvalidTimeStep);
    assert_eq!(run(&motion, f64::NAN, &fluid, &ok), StepError::InvalidTimeStep);
    assert_eq!(
        run(&motion, DT, &Fluid { density: -1.0, gravity: 9.81 }, &ok),
        StepError::InvalidFluid { name: "density" }
    );
    let nan_speed = BodyMotion { linear_velocity: Vector3::new(f64::NAN, 0.0, 0.0), ..motion };
    assert_eq!(run(&nan_speed, DT, &fluid, &ok), StepError::NonFiniteMotion);
    assert_eq!(run(&BodyMotion::at_rest(-1.0), DT, &fluid, &ok), StepError::NonFiniteMotion);
    let mut nan_coefficient = ok;
    nan_coefficient.pressure_drag.as_mut().unwrap().linear = f64::NAN;
    assert_eq!(
        run(&motion, DT, &fluid, &nan_coefficient),
        StepError::InvalidParameter { name: "pressure_drag.coefficients" }
    );
    let mut zero_reference = ok;
    zero_reference.suction.as_mut().unwrap().reference_speed = 0.0;
    assert_eq!(
        run(&motion, DT, &fluid, &zero_reference),
        StepError::InvalidParameter { name: "suction.reference_speed" }
    );
    let mut low_power = ok;
    low_power.slamming.as_mut().unwrap().power = 1.0;
    assert_eq!(run(&motion, DT, &fluid, &low_power), StepError::InvalidParameter { name: "slamming.power" });
    let mut negative_damping = ok;
    negative_damping.damping =
        Some(Damping { linear: -1.0, linear_quadratic: 0.0, angular: 0.0, angular_quadratic: 0.0 });
    assert_eq!(run(&motion, DT, &fluid, &negative_damping), StepError::InvalidParameter { name: "damping.linear" });
    let mut nan_viscosity = ok;
    nan_viscosity.viscous.as_mut().unwrap().kinematic_viscosity = f64::NAN;
    assert_eq!(
        run(&motion, DT, &fluid, &nan_viscosity),
        StepError::InvalidParameter { name: "viscous.kinematic_viscosity" }
    );
    // A slamming history shorter than the hull.
    let mut buffers = scratch.buffers();
    buffers.previous_flux = &mut [];
    let input = StepInput::new(pose, &water).dt(DT).motion(motion).fluid(fluid).params(ok);
    let err = hull_core::compute(&view, &input, &mut buffers, &mut ()).unwrap_err();
    assert_eq!(err, StepError::BufferTooSmall { buffer: BufferKind::PreviousFlux, needed: 12, got: 0 });
}

#[test]
fn damping_is_proportional_to_the_submerged_area_ratio() {
    let hull = shapes::cuboid(Vector3::new(0.5, 0.5, 0.5), 1).unwrap();
    let damping = Damping { linear: 100.0, linear_quadratic: 10.0, angular: 50.0, angular_quadratic: 5.0 };
    let params = HydrodynamicParams { damping: Some(damping), ..HydrodynamicParams::none() };
    let motion = BodyMotion {
        linear_velocity: Vector3::new(0.0, -2.0, 0.0),
        angular_velocity: Vector3::new(0.0, 1.0, 0.0),
        mass: 800.0,
    };
    let mut scratch = Scratch::new(&hull.as_hull());
    // Bottom face and half the sides wet: r = (1 + 4·0.5)/6 = 1/2.
    let out = step(&mut scratch, &hull, Isometry3::identity(), motion, Vector3::zeros(), &params);
    let r = 0.5;
    assert!(
        (out.breakdown[ForceKind::Damping].force - Vector3::new(0.0, r * (100.0 + 10.0 * 2.0) * 2.0, 0.0)).norm()
            < 1e-9
    );
    assert!((out.breakdown[ForceKind::Damping].torque - Vector3::new(0.0, -r * (50.0 + 5.0), 0.0)).norm() < 1e-9);
    // Dry: no damping.
    let out = step(&mut scratch, &hull, Isometry3::translation(0.0, 2.0, 0.0), motion, Vector3::zeros(), &params);
    assert_eq!(out.breakdown[ForceKind::Damping].force, Vector3::zeros());
}

/// Water turning rigidly about the body's centre of mass, `u(p) = Ω × (p − G)`, asked for
/// per vertex (its velocity is not declared uniform): the solver interpolates it linearly
/// over each triangle, which is exact for a linear field, so every term equals that of the
/// body turning at `−Ω` in still water, where the velocity is uniform and never queried.
#[test]
fn per_vertex_water_velocity_is_exact_for_a_rigid_rotation_field() {
    struct Turning {
        center: Point3<f64>,
        spin: Vector3<f64>,
    }
    impl hull_core::water::WaterSurface<f64> for Turning {
        fn elevation(&self, _x: f64, _z: f64, _t: f64) -> Result<f64, hull_core::WaterError> {
            Ok(0.0)
        }
        fn velocity(&self, p: &Point3<f64>, _t: f64) -> Vector3<f64> {
            self.spin.cross(&(p - self.center))
        }
    }
    let mut rng = Rng(5);
    for (name, hull) in hulls() {
        let view = hull.as_hull();
        let (mut turning_water, mut turning_body) = (Scratch::new(&view), Scratch::new(&view));
        for _ in 0..5 {
            let position = rng.pose(Vector3::new(5.0, 0.5, 5.0));
            let pose = BodyPose::new(position, Point3::origin());
            let spin = Vector3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            let linear = Vector3::new(rng.range(-3.0, 3.0), rng.range(-1.0, 1.0), rng.range(-3.0, 3.0));
            let water = Turning { center: pose.center_of_mass_ws(), spin };
            let fluid = Fluid::sea_water();
            // Two steps each, so that slamming compares with a history too.
            for k in 0..2 {
                let t = k as f64 * DT;
                let in_turning_water = turning_water
                    .compute_with_pieces(
                        &view,
                        &StepInput::new(pose, &water)
                            .time(t)
                            .dt(DT)
                            .motion(BodyMotion {
                                linear_velocity: linear,
                                angular_velocity: Vector3::zeros(),
                                mass: 900.0,
                            })
                            .fluid(fluid)
                            .params(HydrodynamicParams::default()),
                    )
                    .unwrap();
                let turning_in_still_water = turning_body
                    .compute_with_pieces(
                        &view,
                        &StepInput::new(pose, &FlatWater::new(0.0))
                            .time(t)
                            .dt(DT)
                            .motion(BodyMotion { linear_velocity: linear, angular_velocity: -spin, mass: 900.0 })
                            .fluid(fluid)
                            .params(HydrodynamicParams::default()),
                    )
                    .unwrap();
                // Every water kind; not the air, which does not turn with the water.
                for ((kind, a), (_, b)) in in_turning_water
                    .breakdown
                    .iter()
                    .zip(turning_in_still_water.breakdown.iter())
                    .filter(|((kind, _), _)| *kind != ForceKind::Air)
                {
                    let scale = 1.0 + b.force.norm() + b.torque.norm();
                    let diff = (a.force - b.force).norm() + (a.torque - b.torque).norm();
                    assert!(diff <= 1e-9 * scale, "{name}, {kind}: {a:?} vs {b:?}");
                }
            }
        }
    }
}

/// Only the vertices of triangles that touch the water are asked for the water's velocity:
/// water whose velocity is NaN high above the surface (where no triangle is wet) changes
/// nothing, and gives the same forces as water that is still everywhere.
#[test]
fn dry_vertices_are_not_asked_for_the_water_velocity() {
    struct StillBelow {
        poison_above: f64,
    }
    impl hull_core::water::WaterSurface<f64> for StillBelow {
        fn elevation(&self, _x: f64, _z: f64, _t: f64) -> Result<f64, hull_core::WaterError> {
            Ok(0.0)
        }
        fn velocity(&self, p: &Point3<f64>, _t: f64) -> Vector3<f64> {
            if p.y > self.poison_above { Vector3::repeat(f64::NAN) } else { Vector3::zeros() }
        }
    }
    let hull = shapes::icosphere(1.0, 3).unwrap();
    let view = hull.as_hull();
    let pose = BodyPose::new(Isometry3::translation(0.0, 0.0, 0.0), Point3::origin());
    let motion = BodyMotion {
        linear_velocity: Vector3::new(2.0, -0.5, 0.3),
        angular_velocity: Vector3::new(0.2, 0.0, 0.1),
        mass: 4000.0,
    };
    let run = |water: &StillBelow| {
        let mut scratch = Scratch::new(&view);
        scratch
            .compute_with_pieces(&view, &StepInput::new(pose, water).dt(DT).motion(motion).params(all_on()))
            .map(|out| out.breakdown)
    };
    let reference = run(&StillBelow { poison_above: f64::INFINITY }).unwrap();
    // The sphere's top half is dry: NaN there is never read.
    assert_eq!(run(&StillBelow { poison_above: 0.5 }).unwrap(), reference);
    // NaN reaching a wet triangle's vertex is a typed error naming it.
    let err = run(&StillBelow { poison_above: -0.5 }).unwrap_err();
    assert!(matches!(err, StepError::NonFiniteWaterVelocity { .. }), "{err}");
}

/// The per-triangle terms recomputed from the module's formula table, piece by piece from
/// the step's own submerged triangles, with no code shared with the solver's loop (which
/// sums the pieces eight at a time in lanes and finishes each cut triangle at its last piece).
#[test]
fn per_triangle_terms_equal_their_formulas_summed_piece_by_piece() {
    let fluid = Fluid::<f64>::sea_water();
    let wind = Vector3::new(-4.0, 0.0, 2.5);
    let mut params = HydrodynamicParams { slamming: None, ..HydrodynamicParams::default() };
    params.air.as_mut().unwrap().wind = wind;
    // A falloff the loop has no special case for, for suction.
    params.suction.as_mut().unwrap().falloff = 0.7;
    let motion = BodyMotion {
        linear_velocity: Vector3::new(2.5, -0.4, 0.9),
        angular_velocity: Vector3::new(0.3, -0.2, 0.5),
        mass: 5000.0,
    };
    for (name, hull) in hulls() {
        let view = hull.as_hull();
        let pose = BodyPose::new(
            Isometry3::from_parts(Translation3::new(7.0, 0.05, -3.0), UnitQuaternion::from_euler_angles(0.4, 0.2, 0.6)),
            Point3::origin(),
        );
        let mut scratch = Scratch::new(&view);
        let out = scratch
            .compute_with_pieces(
                &view,
                &StepInput::new(pose, &FlatWater::new(0.0)).dt(DT).motion(motion).fluid(fluid).params(params),
            )
            .unwrap();
        let pieces = scratch.submerged(&view).unwrap();
        assert!(pieces.len() > 20, "{name}: too few pieces to test");
        let velocity = |c: &Vector3<f64>| motion.linear_velocity + motion.angular_velocity.cross(c);
        let v_rel = motion.linear_velocity;
        let flow = v_rel.normalize();
        let (lo, hi) = pieces
            .iter()
            .flat_map(|p| p.points.into_iter().map(|q| q.dot(&flow)))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| (lo.min(s), hi.max(s)));
        let viscous = params.viscous.unwrap();
        let cf = friction_coefficient(v_rel.norm() * (hi - lo) / viscous.kinematic_viscosity, viscous.min_reynolds);
        let [mut f_visc, mut t_visc, mut f_drag, mut t_drag, mut f_suct, mut t_suct] = [Vector3::zeros(); 6];
        let mut wet_area = vec![0.0; view.triangles().len()];
        let mut wet_moment = vec![Vector3::zeros(); view.triangles().len()];
        for piece in pieces {
            let (area, centroid) = (piece.area(), piece.centroid());
            wet_area[piece.source as usize] += area;
            wet_moment[piece.source as usize] += centroid * area;
            if area == 0.0 {
                continue;
            }
            let normal = piece.doubled_area_vector().normalize();
            let v = velocity(&centroid);
            let tangential = v - normal * v.dot(&normal);
            let f = -tangential * (0.5 * fluid.density * cf * area * v.norm());
            f_visc += f;
            t_visc += centroid.cross(&f);
            let cos = v.normalize().dot(&normal);
            let (p, sign, f_sum, t_sum) = if cos > 0.0 {
                (params.pressure_drag.unwrap(), -1.0, &mut f_drag, &mut t_drag)
            } else {
                (params.suction.unwrap(), 1.0, &mut f_suct, &mut t_suct)
            };
            let s = v.norm() / p.reference_speed;
            let f = normal * (sign * (p.linear * s + p.quadratic * s * s) * area * cos.abs().powf(p.falloff));
            *f_sum += f;
            *t_sum += centroid.cross(&f);
        }
        // Air: the drag equation on each dry part, with the apparent wind at its centroid
        // (the body's motion there, rotation included, less the wind).
        let air = params.air.unwrap();
        let (mut f_air, mut t_air) = (Vector3::zeros(), Vector3::zeros());
        for (t, tri) in view.triangles().iter().enumerate() {
            let [a, b, c] = tri.map(|i| pose.position.rotation * (view.vertices()[i as usize] - pose.center_of_mass));
            let doubled = (b - a).cross(&(c - a));
            let full = doubled.norm() / 2.0;
            let dry = full - wet_area[t];
            if dry <= full * 1e-9 {
                continue;
            }
            let dry_centroid = ((a + b + c) / 3.0 * full - wet_moment[t]) / dry;
            let w = velocity(&dry_centroid) - wind;
            let facing = doubled.normalize().dot(&w.normalize());
            if facing > 0.0 {
                let f = -w.normalize() * (0.5 * air.density * air.coefficient * w.norm_squared() * facing * dry);
                f_air += f;
                t_air += dry_centroid.cross(&f);
            }
        }
        let b = &out.breakdown;
        for (kind, got, (force, torque)) in [
            ("viscous", b[ForceKind::Viscous], (f_visc, t_visc)),
            ("pressure drag", b[ForceKind::PressureDrag], (f_drag, t_drag)),
            ("suction", b[ForceKind::Suction], (f_suct, t_suct)),
            ("air", b[ForceKind::Air], (f_air, t_air)),
        ] {
            let scale = force.norm().max(1e-9);
            assert!(force.norm() > 0.0, "{name} {kind}: the scene does not exercise it");
            assert!((got.force - force).norm() <= 1e-9 * scale, "{name} {kind}: {} vs {force}", got.force);
            assert!((got.torque - torque).norm() <= 1e-9 * scale * 10.0, "{name} {kind}: {} vs {torque}", got.torque);
        }
    }
}

/// Skin friction is continuous as a face's tangential speed goes to zero: a box sinking
/// straight down, with a sideways drift ε, feels a sideways friction proportional to ε
/// (`|v| v_t`; with `|v|² t̂` its bottom would feel `½ρ C_F A |v|²` sideways however small
/// ε, and none at ε = 0).
#[test]
fn skin_friction_is_continuous_as_the_tangential_speed_vanishes() {
    let hull = shapes::cuboid(Vector3::new(1.0, 0.5, 1.0), 2).unwrap();
    let view = hull.as_hull();
    let params =
        HydrodynamicParams { viscous: HydrodynamicParams::<f64>::default().viscous, ..HydrodynamicParams::none() };
    let pose = BodyPose::new(Isometry3::translation(0.0, 0.1, 0.0), Point3::origin());
    let sideways = |eps: f64| {
        let motion = BodyMotion {
            linear_velocity: Vector3::new(eps, -2.0, 0.0),
            angular_velocity: Vector3::zeros(),
            mass: 1000.0,
        };
        let (mut scratch, water) = (Scratch::new(&view), FlatWater::new(0.0));
        let input = StepInput::new(pose, &water).dt(DT).motion(motion).params(params);
        scratch.compute(&view, &input).unwrap().breakdown[ForceKind::Viscous].force.x
    };
    let (big, small, none) = (sideways(1e-3), sideways(1e-6), sideways(0.0));
    assert_eq!(none, 0.0);
    assert!(big < 0.0, "friction opposes the drift: {big}");
    let ratio = small / big;
    assert!((ratio - 1e-3).abs() < 1e-5, "F(1e-6) / F(1e-3) = {ratio}: not proportional to the drift");
}

/// The slamming impulse, N·s (upward), on a flat-bottomed 2 × 0.5 × 2 m box of 1 000 kg
/// driven down through the surface at a constant `speed` (m/s) in steps of `dt` for 0.5 s
/// from 0.1 m above the water, with the default slamming alone.
fn slam_impulse(speed: f64, dt: f64) -> f64 {
    let hull = shapes::cuboid(Vector3::new(1.0, 0.25, 1.0), 1).unwrap();
    let mut scratch = Scratch::new(&hull.as_hull());
    let params = HydrodynamicParams { slamming: HydrodynamicParams::default().slamming, ..HydrodynamicParams::none() };
    let motion = BodyMotion {
        linear_velocity: Vector3::new(0.0, -speed, 0.0),
        angular_velocity: Vector3::zeros(),
        mass: 1000.0,
    };
    let water = FlatWater::new(0.0);
    let steps = (0.5 / dt).round() as usize;
    let mut impulse = 0.0;
    for k in 0..=steps {
        let y = 0.25 + 0.1 - speed * dt * k as f64;
        let pose = BodyPose::new(Isometry3::translation(0.0, y, 0.0), Point3::origin());
        let input = StepInput::new(pose, &water).dt(dt).motion(motion).params(params);
        impulse += scratch.compute(&hull.as_hull(), &input).unwrap().breakdown[ForceKind::Slamming].force.y * dt;
    }
    impulse
}

#[test]
fn the_slamming_impulse_does_not_depend_on_the_step() {
    // The flux jumps when the flat bottom enters: a per-step difference made the force grow
    // with the step rate (12 N at 1/30 s, 194 N at 1/120 s for this entry). The rate filtered
    // over τ_stop gives the same impulse at every step.
    let finest = slam_impulse(3.0, 1.0 / 480.0);
    for dt in [1.0 / 30.0, 1.0 / 60.0, 1.0 / 120.0, 1.0 / 240.0] {
        let impulse = slam_impulse(3.0, dt);
        assert!((impulse / finest - 1.0).abs() < 0.05, "impulse {impulse} N·s at dt = {dt} vs {finest} N·s at 1/480 s");
    }
}

#[test]
fn default_slamming_stops_a_hard_flat_entry_and_spares_a_gentle_one() {
    // The calibration: a flat 3 m/s entry loses a substantial share of its momentum to the
    // slam; a 0.5 m/s one almost none.
    let hard = slam_impulse(3.0, 1.0 / 60.0) / (1000.0 * 3.0);
    let gentle = slam_impulse(0.5, 1.0 / 60.0) / (1000.0 * 0.5);
    assert!((0.1..0.6).contains(&hard), "a 3 m/s flat entry loses {hard} of its momentum");
    assert!(gentle < 0.02, "a 0.5 m/s flat entry loses {gentle} of its momentum");
}

/// A water surface of `W` with a rigid velocity field `u(p) = u₀ + Ω × (p − c)` in place of
/// its own: the surface (and so the wetted pieces) is every water's, and the relative
/// velocity of a rigid body in it is rigid too, `vᵢ = (v_G − u(G)) + (ω − Ω) × rᵢ`, so that each
/// water term's power relative to the water is `F·(v_G − u(G)) + τ·(ω − Ω)`.
struct RigidFlow<W> {
    surface: W,
    center: Point3<f64>,
    drift: Vector3<f64>,
    spin: Vector3<f64>,
}

impl<W: hull_core::water::WaterSurface<f64>> hull_core::water::WaterSurface<f64> for RigidFlow<W> {
    fn elevation(&self, x: f64, z: f64, t: f64) -> Result<f64, hull_core::WaterError> {
        self.surface.elevation(x, z, t)
    }
    fn velocity(&self, p: &Point3<f64>, _t: f64) -> Vector3<f64> {
        self.drift + self.spin.cross(&(p - self.center))
    }
}

#[test]
fn no_dissipative_term_injects_energy_on_any_waters_surface_spinning_fast() {
    use hull_core::water::{AiryWaves, GerstnerWaves, HeightField, SeaState, WaterSurface, WaveComponent};
    // The surfaces of every water (flat, Airy, steep Gerstner, a JONSWAP sea, a height field
    // following it), a rotating current, and the body spinning at up to 10 rad/s.
    let g = 9.81;
    let components = [
        WaveComponent::new(0.5, 12.0, 0.3, 0.1, None, g).unwrap(),
        WaveComponent::new(0.2, 5.0, -0.8, 1.3, None, g).unwrap(),
    ];
    let sea = SeaState::jonswap(2.0, 7.0, 3.3).with_spreading(8.0).with_seed(3).airy::<f64>(16).unwrap();
    let mut grid = HeightField::allocate(161, 161, [-20.0, -20.0], 0.25, 0.0).unwrap();
    grid.follow(0.0, 0.0, &sea, 0.0).unwrap();
    let surfaces: Vec<(&str, Box<dyn WaterSurface<f64>>)> = vec![
        ("flat", Box::new(FlatWater::new(0.0))),
        ("airy", Box::new(AiryWaves::new(components, 0.0, None).unwrap())),
        ("gerstner", Box::new(GerstnerWaves::new(components, 0.0, 0.9).unwrap())),
        ("sea", Box::new(sea.clone())),
        ("height field", Box::new(grid)),
    ];
    let mut rng = Rng(11);
    let params = all_on();
    let mut acted = [false; ForceKind::COUNT];
    for (water_name, surface) in &surfaces {
        for (name, hull) in hulls() {
            let mut scratch = Scratch::new(&hull.as_hull());
            let radius = hull.vertices().iter().map(|p| p.coords.norm()).fold(0.0, f64::max);
            for _ in 0..12 {
                let position = rng.pose(Vector3::new(5.0, 0.8 * radius, 5.0));
                let motion = BodyMotion {
                    linear_velocity: Vector3::new(rng.range(-8.0, 8.0), rng.range(-3.0, 3.0), rng.range(-8.0, 8.0)),
                    angular_velocity: Vector3::new(
                        rng.range(-10.0, 10.0),
                        rng.range(-10.0, 10.0),
                        rng.range(-10.0, 10.0),
                    ),
                    mass: 1000.0,
                };
                let center = Point3::from(position.translation.vector);
                let water = RigidFlow {
                    surface: surface.as_ref(),
                    center,
                    drift: Vector3::new(rng.range(-2.0, 2.0), 0.0, rng.range(-2.0, 2.0)),
                    spin: Vector3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)),
                };
                let pose = |p: Isometry3<f64>| BodyPose::new(p, Point3::origin());
                let before = Isometry3::from_parts(
                    Translation3::from(position.translation.vector + Vector3::new(0.0, 0.1, 0.0)),
                    position.rotation,
                );
                let slow = BodyMotion { linear_velocity: motion.linear_velocity * 0.5, ..motion };
                let input = StepInput::new(pose(before), &water).dt(DT).motion(slow).params(params);
                scratch.compute(&hull.as_hull(), &input).unwrap();
                let input = StepInput::new(pose(position), &water).time(DT).dt(DT).motion(motion).params(params);
                let out = scratch.compute(&hull.as_hull(), &input).unwrap();
                let relative = motion.linear_velocity - water.velocity(&center, DT);
                let b = out.breakdown;
                let power = |w: &hull_core::Wrench<f64>, v: Vector3<f64>, spin: Vector3<f64>| {
                    let p = w.force.dot(&v) + w.torque.dot(&spin);
                    let scale = (w.force.norm() * v.norm() + w.torque.norm() * spin.norm()).max(1e-300);
                    (p, scale)
                };
                let spin_rel = motion.angular_velocity - water.spin;
                for (kind, w) in b.iter() {
                    acted[kind.index()] |= w.force.norm() > 0.0;
                }
                for kind in [ForceKind::Viscous, ForceKind::PressureDrag, ForceKind::Suction, ForceKind::Slamming] {
                    let (p, scale) = power(&b[kind], relative, spin_rel);
                    assert!(p <= 1e-9 * scale, "{water_name}, {name}: {kind} power {p} > 0 (scale {scale})");
                }
                // Damping acts on v_G − u(G) and on ω itself; air on the motion through the
                // still air.
                let (p, scale) = power(&b[ForceKind::Damping], relative, motion.angular_velocity);
                assert!(p <= 1e-9 * scale, "{water_name}, {name}: damping power {p} > 0");
                let (p, scale) = power(&b[ForceKind::Air], motion.linear_velocity, motion.angular_velocity);
                assert!(p <= 1e-9 * scale, "{water_name}, {name}: air power {p} > 0");
            }
        }
    }
    // Every dissipative kind acted somewhere (radiation is the adapter's, not hull-core's).
    for kind in ForceKind::ALL.into_iter().filter(|k| ![ForceKind::Hydrostatic, ForceKind::Radiation].contains(k)) {
        assert!(acted[kind.index()], "{kind} never acted");
    }
}

/// A height field that carries a water velocity: every relative-velocity term acts on the
/// velocity relative to the grid's water. A hull at rest in a grid whose water moves at `U`
/// feels, term by term, what the same hull moving at `−U` through a still grid feels (and a
/// grid without velocities is still water).
#[test]
fn a_moving_height_field_drags_a_hull_at_rest_as_still_water_drags_a_moving_one() {
    use hull_core::water::{HeightField, WaterSurface};
    let params = HydrodynamicParams { air: None, ..all_on() };
    let u = Vector3::new(1.5, 0.2, -0.7);
    for (name, hull) in hulls() {
        let mut moving =
            HeightField::<f64, Vec<f64>>::allocate_with_velocity(33, 33, [-16.0, -16.0], 1.0, 0.0).unwrap();
        // A swell's heights and a uniform velocity.
        moving.fill(|x, z| 0.1 * (0.4 * x).sin() + 0.05 * (0.3 * z).cos()).unwrap();
        moving.fill_velocity(|_, _| u).unwrap();
        let mut still = HeightField::<f64, Vec<f64>>::allocate(33, 33, [-16.0, -16.0], 1.0, 0.0).unwrap();
        still.heights_mut().copy_from_slice(moving.heights());
        still.update_planes().unwrap();
        assert_eq!(moving.uniform_velocity(), None);
        assert_eq!(still.uniform_velocity(), Some(Vector3::zeros()));
        assert_eq!(moving.velocity(&Point3::new(3.3, -2.0, 1.7), 0.0), u);
        let pose = BodyPose::new(
            Isometry3::from_parts(
                Translation3::new(0.3, -0.2, 0.1),
                UnitQuaternion::from_euler_angles(0.1, 0.4, -0.05),
            ),
            Point3::origin(),
        );
        let view = hull.as_hull();
        let (mut a, mut b) = (Scratch::new(&view), Scratch::new(&view));
        let at_rest = BodyMotion::at_rest(900.0);
        let moving_body = BodyMotion { linear_velocity: -u, ..at_rest };
        // Twice: the first step records the slamming history, the second uses it.
        for _ in 0..2 {
            let fa = a.compute(&view, &StepInput::new(pose, &moving).dt(DT).motion(at_rest).params(params)).unwrap();
            let fb = b.compute(&view, &StepInput::new(pose, &still).dt(DT).motion(moving_body).params(params)).unwrap();
            let scale = fb.breakdown.iter().map(|(_, w)| w.force.norm()).fold(1.0, f64::max);
            for ((kind, wa), (_, wb)) in fa.breakdown.iter().zip(fb.breakdown.iter()) {
                assert!(
                    (wa.force - wb.force).norm() <= 1e-9 * scale && (wa.torque - wb.torque).norm() <= 1e-8 * scale,
                    "{name} {kind}: {wa:?} vs {wb:?}"
                );
            }
            let drag =
                fb.breakdown[ForceKind::Viscous].force.norm() + fb.breakdown[ForceKind::PressureDrag].force.norm();
            assert!(drag > 1.0, "{name}: not vacuous, {drag} N of drag");
        }
    }
}

/// Under linear wave pressure the step's heads are not heights, yet the water's velocity is
/// asked with the height above the surface, `y − η`, at every wet vertex: a wrapper of the
/// waves checks each call against its own elevation.
#[test]
fn the_water_velocity_is_asked_with_heights_not_pressure_heads() {
    use hull_core::water::{AiryWaves, QUERY_LANES, WaterSurface, WaveComponent};
    use std::cell::Cell;
    struct Checked<'a>(AiryWaves<f64, [WaveComponent<f64>; 2]>, &'a Cell<usize>);
    impl WaterSurface<f64> for Checked<'_> {
        fn elevation(&self, x: f64, z: f64, t: f64) -> Result<f64, hull_core::WaterError> {
            self.0.elevation(x, z, t)
        }
        fn pressure_head_lanes(
            &self,
            x: &[f64; QUERY_LANES],
            y: &[f64; QUERY_LANES],
            z: &[f64; QUERY_LANES],
            t: f64,
            heads: &mut [f64; QUERY_LANES],
        ) -> Result<(), hull_core::WaterError> {
            self.0.pressure_head_lanes(x, y, z, t, heads)
        }
        fn pressure_heads(&self, p: &[Point3<f64>], t: f64, heads: &mut [f64]) -> Result<(), hull_core::WaterError> {
            self.0.pressure_heads(p, t, heads)
        }
        fn velocity(&self, p: &Point3<f64>, t: f64) -> Vector3<f64> {
            self.0.velocity(p, t)
        }
        fn velocity_at(&self, p: &Point3<f64>, height: f64, t: f64) -> Vector3<f64> {
            let expected = p.y - self.0.elevation(p.x, p.z, t).unwrap();
            assert!((height - expected).abs() < 1e-9, "height {height} vs y − η {expected}");
            self.1.set(self.1.get() + 1);
            self.0.velocity_at(p, height, t)
        }
    }
    let waves = AiryWaves::new(
        [
            WaveComponent::new(0.4, 12.0, 0.3, 0.1, None, 9.81).unwrap(),
            WaveComponent::new(0.2, 5.0, -0.8, 1.3, None, 9.81).unwrap(),
        ],
        0.0,
        None,
    )
    .unwrap();
    let calls = Cell::new(0);
    let water = Checked(waves, &calls);
    let hull = shapes::wigley(10.0, 1.0, 0.625, 0.5, 24, 6).unwrap();
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let motion = BodyMotion { linear_velocity: Vector3::new(2.0, 0.1, 0.3), ..BodyMotion::at_rest(3000.0) };
    for t in [0.0, 1.3, 2.9] {
        let pose = BodyPose::new(Isometry3::translation(0.5, -0.3, 0.2), Point3::origin());
        scratch.compute(&view, &StepInput::new(pose, &water).time(t).dt(DT).motion(motion).params(all_on())).unwrap();
    }
    assert!(calls.get() > 100, "{} velocity queries", calls.get());
}
