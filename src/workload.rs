//! The hot loop's benchmark workload, shared by the criterion benches (`benches/step.rs`,
//! `benches/compare.rs`) and the instruction-count guard (`examples/bench_guard.rs`), so that
//! the guard counts what the benches time.
//!
//! An icosphere of radius 1 m, its centre 0.1 m above still water and heeled by
//! (0.5, 0.3, 0.2) rad, so that about half of it is under water and many triangles are cut;
//! for the hydrodynamic terms, every term on and the body moving ahead and sinking; the
//! benches' waves and the grid filled from them. And the
//! fleet of `benches/bodies.rs` and `examples/pieces_ab.rs`: Wigley boats through rapier.

use std::sync::Arc;

use hull_core::hydrodynamics::Damping;
use hull_core::nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use hull_core::water::{AiryWaves, HeightField, SeaState, WaveComponent};
use hull_core::{BodyMotion, BodyPose, HydrodynamicParams, OwnedHull, Real, shapes};
use hull_rapier::{FloatingBodySet, HullSource};
use rapier3d::prelude::{ColliderBuilder, PhysicsWorld, RigidBodyBuilder, Vector};

/// `n` Airy components of 0.1 m amplitude, wavelengths 4, 5, … m, headings 0.3 k rad and
/// phases k rad: the benches' waves (8 of them reach ±0.8 m, about ±0.3 m most of the time).
pub fn bench_waves(n: usize) -> AiryWaves<f32, Vec<WaveComponent<f32>>> {
    let components = (0..n)
        .map(|k| WaveComponent::new(0.1, 4.0 + k as f32, 0.3 * k as f32, k as f32, None, 9.81))
        .collect::<Result<Vec<_>, _>>()
        .expect("the benches' wave components are valid");
    AiryWaves::new(components, 0.0, None).expect("the benches' waves are valid")
}

/// The benches' sea: JONSWAP, Hs 2 m, Tp 7 s, spreading 8, 32 components (`jonswap32`).
pub fn bench_sea() -> AiryWaves<f32, Vec<WaveComponent<f32>>> {
    SeaState::jonswap(2.0, 7.0, 3.3).with_spreading(8.0).airy::<f32>(32).expect("a valid sea")
}

/// The seed's WaterController as the benches use it: a 65 × 65 grid at 0.1 m centred on the
/// heeled pose's body, filled from [`bench_waves`]`(8)` at time 0.
pub fn bench_grid() -> HeightField<f32, Vec<f32>> {
    let mut grid = HeightField::allocate(65, 65, [0.0f32, 0.0], 0.1, 0.0).expect("a 65 × 65 grid");
    grid.follow(3.0, -2.0, &bench_waves(8), 0.0).expect("the grid samples finite waves");
    grid
}

/// [`bench_grid`]'s spacing and waves on a 129 × 65 grid centred on [`wigley_heeled`]'s
/// body: 12.8 m × 6.4 m, enough for the 10 m hull.
pub fn wigley_grid() -> HeightField<f32, Vec<f32>> {
    let mut grid = HeightField::allocate(129, 65, [0.0f32, 0.0], 0.1, 0.0).expect("a 129 × 65 grid");
    grid.follow(1.0, -2.0, &bench_waves(8), 0.0).expect("the grid samples finite waves");
    grid
}

/// The heeled, half-submerged pose: at (3, 0.1, −2) m, Euler angles (0.5, 0.3, 0.2) rad,
/// centre of mass at the body origin.
pub fn heeled_pose<T: Real>() -> BodyPose<T> {
    BodyPose::new(
        Isometry3::from_parts(
            Translation3::new(T::lit(3.0), T::lit(0.1), T::lit(-2.0)),
            UnitQuaternion::from_euler_angles(T::lit(0.5), T::lit(0.3), T::lit(0.2)),
        ),
        Point3::origin(),
    )
}

/// The Wigley hull of the pieces comparison: 10 m long, 1.2 m beam, 0.6 m draft and
/// freeboard, 9 478 triangles, in `T`.
pub fn wigley_hull<T: Real>() -> OwnedHull<T> {
    let hull = shapes::wigley(10.0f64, 1.2, 0.6, 0.6, 60, 26).expect("a Wigley hull is valid");
    OwnedHull::new(hull.vertices().iter().map(|p| p.map(T::lit)).collect(), hull.triangles().to_vec())
        .expect("a Wigley hull rounded to f32 is still a valid hull")
}

/// [`wigley_hull`] heeled 30° about its length (x), its design waterline at the surface
/// (y = 0), centre of mass at the body origin: about half the deck and one side cut.
pub fn wigley_heeled<T: Real>() -> BodyPose<T> {
    BodyPose::new(
        Isometry3::from_parts(
            Translation3::new(T::lit(1.0), T::zero(), T::lit(-2.0)),
            UnitQuaternion::from_euler_angles(T::lit(30f64.to_radians()), T::zero(), T::zero()),
        ),
        Point3::origin(),
    )
}

/// The gymnasium envs' default boat (`hull.envs.default_hull`): a Wigley hull 5 m long,
/// 1.4 m beam, 0.4 m draft, 0.5 m freeboard, 998 triangles, in `T`.
pub fn boat_hull<T: Real>() -> OwnedHull<T> {
    let hull = shapes::wigley(5.0f64, 1.4, 0.4, 0.5, 20, 8).expect("a Wigley hull is valid");
    OwnedHull::new(hull.vertices().iter().map(|p| p.map(T::lit)).collect(), hull.triangles().to_vec())
        .expect("a Wigley hull rounded to f32 is still a valid hull")
}

/// [`boat_hull`] at its design waterline, heeled 10° and trimmed 2°, centre of mass at the
/// body origin.
pub fn boat_pose<T: Real>() -> BodyPose<T> {
    BodyPose::new(
        Isometry3::from_parts(
            Translation3::new(T::lit(2.0), T::zero(), T::lit(1.0)),
            UnitQuaternion::from_euler_angles(T::lit(10f64.to_radians()), T::zero(), T::lit(2f64.to_radians())),
        ),
        Point3::origin(),
    )
}

/// A sea of the envs' middle range for [`boat_hull`]: JONSWAP, Hs 0.6 m, Tp 4.5 s, 16
/// components. Its shortest waves (2.5 m) are short against the boat, so the step sums the
/// waves at the vertices (a grid would have more nodes than the hull has vertices).
pub fn boat_sea() -> AiryWaves<f32, Vec<WaveComponent<f32>>> {
    SeaState::jonswap(0.6, 4.5, 3.3).with_seed(7).airy::<f32>(16).expect("a valid sea")
}

/// The unit icosphere with `20 · 4^subdivisions` triangles, built in f64 and rounded to `T`.
pub fn icosphere<T: Real>(subdivisions: u32) -> OwnedHull<T> {
    let hull = shapes::icosphere(1.0f64, subdivisions).expect("an icosphere is a valid hull");
    OwnedHull::new(hull.vertices().iter().map(|p| p.map(T::lit)).collect(), hull.triangles().to_vec())
        .expect("an icosphere rounded to f32 is still a valid hull")
}

/// The motion (5 m/s ahead, sinking at 0.5 m/s, turning; 1000 kg) and the parameters (every
/// term on, damping with a 5 s decay) of the every-force benchmarks.
pub fn every_force<T: Real>() -> (BodyMotion<T>, HydrodynamicParams<T>) {
    let motion = BodyMotion {
        linear_velocity: Vector3::new(T::lit(5.0), T::lit(-0.5), T::lit(0.3)),
        angular_velocity: Vector3::new(T::lit(0.1), T::lit(0.2), T::zero()),
        mass: T::lit(1000.0),
    };
    let params = HydrodynamicParams {
        damping: Some(Damping::from_decay_time(T::lit(1000.0), T::lit(500.0), T::lit(5.0))),
        ..HydrodynamicParams::default()
    };
    (motion, params)
}

/// The hull triangles of every body in `floating`: the elements a fleet's timings and
/// instruction counts are per.
pub fn fleet_triangles(floating: &FloatingBodySet) -> usize {
    floating.iter().flat_map(|(_, body)| body.parts()).map(|part| part.mesh().triangles().len()).sum()
}

/// How the boats of a fleet hold their hull.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FleetHull {
    /// One mesh for all ([`HullSource::Shared`]): what a game does with many boats of one
    /// model, and the fleet the targets are measured on.
    Shared,
    /// A copy per boat ([`HullSource::Mesh`]): the same work, with a hundred times the
    /// triangle blocks to bring through the cache each frame.
    Copies,
}

/// `boats` Wigley hulls of 998 triangles (8 × 1.3 × 0.5 m, 20 × 8 panels: the targets'
/// "1k triangles") at rest on a grid
/// at y = 0, each with `terms` plus damping with a 2 s decay, and `keep_pieces` set.
pub fn wigley_fleet(
    boats: usize,
    hull: FleetHull,
    keep_pieces: bool,
    terms: HydrodynamicParams<f32>,
) -> (PhysicsWorld, FloatingBodySet) {
    let mut world = PhysicsWorld::default();
    let mut floating = FloatingBodySet::new();
    let mesh = shapes::wigley(8.0f32, 1.3, 0.5, 0.5, 20, 8).expect("a Wigley hull is valid");
    let shared = Arc::new(mesh.clone());
    let mass = 1025.0 * 4.0 / 9.0 * 8.0 * 1.3 * 0.5;
    let side = (boats as f32).sqrt().ceil() as usize;
    for k in 0..boats {
        let at = Vector::new(12.0 * (k % side) as f32, 0.0, 6.0 * (k / side) as f32);
        let (body, _) = world
            .insert(RigidBodyBuilder::dynamic().translation(at), ColliderBuilder::cuboid(4.0, 0.5, 0.65).mass(mass));
        let h = floating
            .insert(
                &world.bodies,
                &world.colliders,
                body,
                match hull {
                    FleetHull::Shared => HullSource::Shared(shared.clone()),
                    FleetHull::Copies => HullSource::Mesh(mesh.clone()),
                },
            )
            .expect("a dynamic body with a closed hull");
        let boat = floating.get_mut(h).expect("just inserted");
        boat.keep_pieces = keep_pieces;
        boat.params = Some(HydrodynamicParams { damping: Some(Damping::from_decay_time(mass, mass, 2.0)), ..terms });
    }
    (world, floating)
}
