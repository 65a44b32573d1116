//! The radiation solve (`hull_core::potential_flow`): one frequency of the boundary-element
//! system and the whole `natural_radiation` (the rest draft, the stiffness, the natural
//! frequencies by secant iteration), for the fleet's 998-triangle Wigley boat; what
//! `FloatingBodySet::insert` costs once per hull model and loading.
//!
//! `cargo bench --bench radiation`

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use hull_core::nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use hull_core::potential_flow::{PotentialFlow, natural_radiation};
use hull_core::water::FlatWater;
use hull_core::{BodyPose, Fluid, HydrodynamicParams, Scratch, StepInput, shapes};

fn radiation(c: &mut Criterion) {
    // The fleet boat: 10 × 1.2 m, 0.6 m draft, 20 × 8 panels a side.
    let hull = shapes::wigley(10.0f64, 1.2, 0.6, 0.6, 20, 8).unwrap();
    let mass = 1025.0 * 10.0 * 1.2 * 0.6 * 4.0 / 9.0;
    let com = Point3::new(0.0, -0.2, 0.0);
    let inertia = Matrix3::from_diagonal(&Vector3::new(0.3, 8.0, 8.0)) * mass;
    let fluid = Fluid::sea_water();
    let mut scratch = Scratch::new(&hull.as_hull());
    let water = FlatWater::new(0.0);
    let pose = BodyPose::new(Isometry3::identity(), Point3::origin());
    scratch
        .compute_with_pieces(&hull.as_hull(), &StepInput::new(pose, &water).params(HydrodynamicParams::none()))
        .unwrap();
    let triangles: Vec<[Point3<f64>; 3]> =
        scratch.submerged(&hull.as_hull()).unwrap().iter().map(|t| t.points.map(Point3::from)).collect();
    let flow = PotentialFlow::new(&triangles, &Point3::origin()).unwrap();
    let mut group = c.benchmark_group("potential_flow");
    group.sample_size(10).measurement_time(Duration::from_secs(10));
    group.bench_function(format!("system_{}_panels", flow.panel_count()), |b| {
        b.iter(|| PotentialFlow::new(&triangles, &Point3::origin()).unwrap())
    });
    group.bench_function(format!("one_frequency_{}_panels", flow.panel_count()), |b| {
        b.iter(|| flow.coefficients(2.5, fluid.density, fluid.gravity).unwrap())
    });
    group.bench_function("natural_radiation_998_triangles", |b| {
        b.iter(|| natural_radiation(&[hull.as_hull()], mass, &com, &inertia, &fluid).unwrap())
    });
    group.finish();
}

criterion_group!(benches, radiation);
criterion_main!(benches);
