//! Side by side, same hull and pose, same run: our step against what a user would write
//! without this library.
//!
//! - `ours`: the step (`Scratch::compute`), flat water; `ours_pieces` the same keeping its
//!   pieces (`Scratch::compute_with_pieces`), `ours_pieces_read` that and every piece read
//!   back in the world orientation.
//! - `parry`: split a parry `TriMesh` by the water plane (parry caps the cut) and take the
//!   submerged piece's mass properties (volume, centre): buoyancy `ρ g V` through `B`.
//! - `naive`: the sources' straightforward per-triangle loop: each triangle's corners
//!   transformed and the water queried per corner (no sharing), submerged triangles collected
//!   as objects in a fresh `Vec`, the water re-queried at each centroid for the pressure
//!   depth, the force applied at the centroid.
//!
//! Before measuring, the setup checks that parry and ours give the same buoyancy.
//! Run `cargo bench --bench compare`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hull_core::nalgebra::{Isometry3, Point3, Vector3};
use hull_core::water::{FlatWater, WaterSurface};
use hull_core::{Fluid, OwnedHull, Scratch, StepInput};
use hull_validation::workload::{heeled_pose, icosphere, wigley_heeled, wigley_hull};
use parry3d::query::SplitResult;
use parry3d::shape::{Shape, TriMesh, TriMeshFlags};
use rapier3d::math::{Pose, Vector};
use std::hint::black_box;

/// Buoyancy by parry: split at y = 0 and take the submerged piece's volume and centre.
fn parry_buoyancy(mesh: &TriMesh, pose: &Pose, rho_g: f32) -> (Vector, Vector) {
    match mesh.split(pose, Vector::Y, 0.0, 1e-6) {
        SplitResult::Pair(below, _) => {
            let props = below.mass_properties(1.0);
            let volume = props.mass();
            (Vector::new(0.0, rho_g * volume, 0.0), pose.transform_point(props.local_com))
        }
        SplitResult::Negative => {
            let props = mesh.mass_properties(1.0);
            (Vector::new(0.0, rho_g * props.mass(), 0.0), pose.transform_point(props.local_com))
        }
        SplitResult::Positive => (Vector::ZERO, Vector::ZERO),
    }
}

/// A submerged triangle as the tutorials keep it.
struct NaiveTriangle {
    center: Vector3<f32>,
    normal: Vector3<f32>,
    area: f32,
    depth: f32,
}

/// The sources' straightforward loop (see the module docs). Returns force and torque.
fn naive_step<W: WaterSurface<f32>>(
    hull: &OwnedHull<f32>,
    pose: &Isometry3<f32>,
    water: &W,
    rho_g: f32,
) -> (Vector3<f32>, Vector3<f32>) {
    let mut under: Vec<NaiveTriangle> = Vec::new();
    let g = pose * Point3::origin();
    for tri in hull.triangles() {
        let p = tri.map(|k| pose * hull.vertices()[k as usize]);
        let h = p.map(|q| q.y - water.elevation(q.x, q.z, 0.0).unwrap());
        let mut push = |a: Point3<f32>, b: Point3<f32>, c: Point3<f32>| {
            let cross = (b - a).cross(&(c - a));
            let area = 0.5 * cross.norm();
            if area > 0.0 {
                let center = (a.coords + b.coords + c.coords) / 3.0;
                let depth = water.elevation(center.x, center.z, 0.0).unwrap() - center.y;
                under.push(NaiveTriangle { center, normal: cross / (2.0 * area), area, depth: depth.max(0.0) });
            }
        };
        let lerp = |a: Point3<f32>, ha: f32, b: Point3<f32>, hb: f32| a + (b - a) * (ha / (ha - hb));
        let below: Vec<usize> = (0..3).filter(|&k| h[k] < 0.0).collect();
        match below.len() {
            3 => push(p[0], p[1], p[2]),
            1 => {
                let l = below[0];
                let (a, b) = ((l + 1) % 3, (l + 2) % 3);
                push(p[l], lerp(p[l], h[l], p[a], h[a]), lerp(p[l], h[l], p[b], h[b]));
            }
            2 => {
                let hi = (0..3).find(|k| h[*k] >= 0.0).unwrap();
                let (a, b) = ((hi + 1) % 3, (hi + 2) % 3);
                let pa = lerp(p[a], h[a], p[hi], h[hi]);
                let pb = lerp(p[b], h[b], p[hi], h[hi]);
                push(pa, p[a], p[b]);
                push(pa, p[b], pb);
            }
            _ => {}
        }
    }
    let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
    for t in &under {
        let f = t.normal * (-rho_g * t.depth * t.area);
        force += f;
        torque += (t.center - g.coords).cross(&f);
    }
    (force, torque)
}

fn compare(c: &mut Criterion) {
    let fluid = Fluid::<f32>::sea_water();
    let rho_g = fluid.specific_weight();
    let water = FlatWater::new(0.0f32);
    let mut group = c.benchmark_group("compare/flat");
    let workloads = [
        ("sphere", icosphere::<f32>(3), heeled_pose::<f32>()),
        ("sphere", icosphere::<f32>(5), heeled_pose::<f32>()),
        ("wigley_30deg", wigley_hull::<f32>(), wigley_heeled::<f32>()),
    ];
    for (name, hull, body) in &workloads {
        let view = hull.as_hull();
        let n = view.triangles().len();
        let iso = body.position;
        let input = StepInput::new(*body, &water).fluid(fluid);
        let mut scratch = Scratch::new(&view);
        let ours = scratch.compute(&view, &input).unwrap();
        let vertices: Vec<Vector> = hull.vertices().iter().map(|p| Vector::new(p.x, p.y, p.z)).collect();
        let mesh = TriMesh::with_flags(vertices, hull.triangles().to_vec(), TriMeshFlags::ORIENTED).unwrap();
        let q = iso.rotation.quaternion();
        let parry_pose = Pose::from_parts(
            Vector::new(iso.translation.x, iso.translation.y, iso.translation.z),
            rapier3d::math::Rotation::from_xyzw(q.i, q.j, q.k, q.w),
        );
        let (parry_force, _) = parry_buoyancy(&mesh, &parry_pose, rho_g);
        assert!(
            (parry_force.y - ours.force.y).abs() < 1e-4 * ours.force.y,
            "{name}: parry {} vs ours {}",
            parry_force.y,
            ours.force.y
        );
        let (naive_force, _) = naive_step(hull, &iso, &water, rho_g);
        assert!(
            (naive_force.y - ours.force.y).abs() < 1e-4 * ours.force.y,
            "{name}: naive {} vs ours {}",
            naive_force.y,
            ours.force.y
        );
        group.throughput(Throughput::Elements(n as u64));
        let id = |what: &str| BenchmarkId::new(format!("{name}/{what}"), n);
        group.bench_function(id("ours"), |b| b.iter(|| black_box(scratch.compute(&view, black_box(&input)).unwrap())));
        group.bench_function(id("ours_pieces"), |b| {
            b.iter(|| black_box(scratch.compute_with_pieces(&view, black_box(&input)).unwrap()))
        });
        group.bench_function(id("ours_pieces_read"), |b| {
            b.iter(|| {
                scratch.compute_with_pieces(&view, black_box(&input)).unwrap();
                black_box(scratch.submerged(&view).unwrap().iter().fold(0.0f32, |a, p| a + p.area()))
            })
        });
        group.bench_function(id("parry"), |b| {
            b.iter(|| black_box(parry_buoyancy(&mesh, black_box(&parry_pose), rho_g)))
        });
        group.bench_function(id("naive"), |b| b.iter(|| black_box(naive_step(hull, black_box(&iso), &water, rho_g))));
    }
    group.finish();
}

criterion_group!(benches, compare);
criterion_main!(benches);
