//! Naval-architecture numbers from hull-core alone (no rigid-body simulation):
//!
//! 1. a 10 m Wigley hull's righting arm GZ over heel angle in flat water;
//! 2. its resistance moving ahead, per force kind;
//! 3. the forces on it held at its calm-water draft while a JONSWAP sea passes under it.
//!
//! Run with `cargo run --release --example hull_analysis` (part of `scripts/demo`).

use hull_core::hydrodynamics::friction_coefficient;
use hull_core::nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use hull_core::water::{FlatWater, SeaState, WaterSurface};
use hull_core::{
    BodyMotion, BodyPose, Displacement, Fluid, ForceKind, HydrodynamicParams, OwnedHull, Scratch, StepInput, shapes,
};

const DT: f64 = 0.02;

fn main() {
    righting_arm();
    resistance();
    boat_in_waves();
}

fn resistance() {
    let boat = wigley_boat();
    let fluid = Fluid::sea_water();
    let hull = boat.hull.as_hull();
    let mut scratch = Scratch::new(&hull);
    let (y0, _) = equilibrium(&boat, &mut scratch, 0.0, &fluid);
    let params = HydrodynamicParams::<f64>::default();
    let viscous = params.viscous.unwrap();
    println!("== The same hull moving ahead in flat water at its design draft: the water's resistance");
    println!("   (Kerner's pressure-drag defaults, ITTC 1957 friction; forces along -X, N)\n");
    println!(
        "   {:>7}  {:>9}  {:>8}  {:>10}  {:>13}  {:>10}  {:>10}",
        "speed", "Rn", "C_F", "viscous", "pressure drag", "suction", "total"
    );
    let pose = BodyPose::new(Isometry3::translation(0.0, y0, 0.0), boat.center_of_mass);
    for speed in [0.5, 1.0, 2.0, 4.0, 6.0, 8.0] {
        let motion = BodyMotion { linear_velocity: Vector3::new(speed, 0.0, 0.0), ..BodyMotion::at_rest(boat.mass) };
        let out = scratch
            .compute_with_pieces(
                &hull,
                &StepInput::new(pose, &FlatWater::new(0.0)).dt(DT).motion(motion).fluid(fluid).params(params),
            )
            .unwrap();
        let rn = speed * 10.0 / viscous.kinematic_viscosity;
        let b = out.breakdown;
        let drag = b[ForceKind::Viscous].force.x + b[ForceKind::PressureDrag].force.x + b[ForceKind::Suction].force.x;
        println!(
            "   {speed:>5.1} m/s  {rn:>9.2e}  {:>8.5}  {:>10.1}  {:>13.1}  {:>10.1}  {:>10.1}",
            friction_coefficient(rn, viscous.min_reynolds),
            -b[ForceKind::Viscous].force.x,
            -b[ForceKind::PressureDrag].force.x,
            -b[ForceKind::Suction].force.x,
            -drag
        );
    }
    println!();
}

struct Boat {
    hull: OwnedHull<f64>,
    mass: f64,
    center_of_mass: Point3<f64>,
}

fn wigley_boat() -> Boat {
    let (length, beam, draft) = (10.0, 1.6, 0.6);
    let hull = shapes::wigley(length, beam, draft, 0.6, 40, 12).unwrap();
    // Loaded to its design draft: displacement (4/9) L B T of sea water.
    let mass = Fluid::<f64>::sea_water().density * 4.0 / 9.0 * length * beam * draft;
    Boat { hull, mass, center_of_mass: Point3::new(0.0, -0.15, 0.0) }
}

/// The height at which the boat's buoyancy carries its weight, at a given heel (rad).
fn equilibrium(boat: &Boat, scratch: &mut Scratch<f64>, heel: f64, fluid: &Fluid<f64>) -> (f64, Vector3<f64>) {
    let hull = boat.hull.as_hull();
    let rotation = UnitQuaternion::from_euler_angles(heel, 0.0, 0.0);
    let mut at = |y: f64| {
        let pose = BodyPose::new(Isometry3::from_parts(Translation3::new(0.0, y, 0.0), rotation), boat.center_of_mass);
        scratch.compute_with_pieces(&hull, &StepInput::new(pose, &FlatWater::new(0.0)).fluid(*fluid)).unwrap()
    };
    let weight = boat.mass * fluid.gravity;
    let (mut lo, mut hi) = (-2.0, 2.0); // origin height: deep (lift > weight) to high (lift < weight)
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if at(mid).force.y > weight { lo = mid } else { hi = mid }
    }
    let y = 0.5 * (lo + hi);
    (y, at(y).torque)
}

fn righting_arm() {
    let boat = wigley_boat();
    let fluid = Fluid::sea_water();
    let hull = boat.hull.as_hull();
    let mut scratch = Scratch::new(&hull);
    println!(
        "== A Wigley hull, L = 10 m, B = 1.6 m, T = 0.6 m ({} triangles), mass {:.0} kg, G at y = {} m",
        hull.triangles().len(),
        boat.mass,
        boat.center_of_mass.y
    );
    println!("   righting arm in flat water: GZ = -torque_x / weight (positive rights the boat)");
    println!("   (sinkage: how far the design waterline sits below the surface)\n");
    println!("   {:>8}  {:>10}  {:>10}  {:>12}", "heel deg", "GZ m", "sinkage m", "displaced m³");
    for heel_deg in [0.0f64, 5.0, 10.0, 20.0, 30.0, 45.0, 60.0, 75.0] {
        let (y, torque) = equilibrium(&boat, &mut scratch, heel_deg.to_radians(), &fluid);
        let gz = -torque.x / (boat.mass * fluid.gravity);
        let volume = Displacement::from_submerged(scratch.submerged(&hull).unwrap()).volume;
        println!("   {heel_deg:>8.0}  {:>10.4}  {:>10.4}  {volume:>12.4}", gz + 0.0, -y + 0.0);
    }
    println!();
}

fn boat_in_waves() {
    let boat = wigley_boat();
    let fluid = Fluid::sea_water();
    let hull = boat.hull.as_hull();
    let mut scratch = Scratch::new(&hull);
    let (y0, _) = equilibrium(&boat, &mut scratch, 0.0, &fluid);
    let sea = SeaState::jonswap(1.0, 5.0, 3.3).with_spreading(10.0).with_seed(7).airy::<f64>(32).unwrap();
    println!("== The same hull held at its calm-water draft in a JONSWAP sea (Hs 1 m, Tp 5 s, 32 components)");
    println!("   (forces relative to the weight; pitch and roll moments about G)\n");
    println!(
        "   {:>6}  {:>9}  {:>12}  {:>12}  {:>11}  {:>11}  {:>10}",
        "t s", "eta(G) m", "lift/weight", "pitch kN·m", "roll kN·m", "wetted m²", "waterline m"
    );
    let weight = boat.mass * fluid.gravity;
    let pose = BodyPose::new(Isometry3::translation(0.0, y0, 0.0), boat.center_of_mass);
    for k in 0..=16 {
        let t = k as f64 * 0.5;
        let out = scratch.compute_with_pieces(&hull, &StepInput::new(pose, &sea).time(t).fluid(fluid)).unwrap();
        let eta = sea.elevation(0.0, 0.0, t).unwrap();
        println!(
            "   {t:>6.1}  {eta:>9.3}  {:>12.3}  {:>12.2}  {:>11.2}  {:>11.2}  {:>10.2}",
            out.force.y / weight,
            out.torque.z / 1e3,
            out.torque.x / 1e3,
            out.wetted_area,
            out.waterline_length
        );
    }
    println!();
}
