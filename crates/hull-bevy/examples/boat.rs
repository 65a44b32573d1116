//! A drivable boat on a JONSWAP sea. The water mesh is sampled every frame from the same
//! `HullWater` the physics uses, at the physics clock, so what you see is what pushes.
//!
//! Arrow keys: up and down for the throttle, left and right for the rudder.
//!
//! `cargo run --release --example boat --features render`

mod common;

use std::sync::Arc;

use bevy::mesh::{Indices, PrimitiveTopology};
use bevy::prelude::*;
use bevy_rapier3d::prelude::*;
use hull_bevy::debug::{HullDebugDraw, HullDebugPlugin};
use hull_bevy::hull_core::shapes;
use hull_bevy::prelude::*;

/// The water patch: `CELLS` × `CELLS` squares of `SPACING` m around the boat.
const CELLS: usize = 160;
const SPACING: f32 = 0.5;

#[derive(Component)]
struct Boat;

#[derive(Component)]
struct WaterPatch;

fn main() {
    let sea = SeaState::jonswap(1.2, 6.0, 3.3).with_seed(7).airy::<f32>(32).expect("a valid sea");
    common::rendered_app("hull: a boat on a JONSWAP sea")
        .add_plugins((RapierPhysicsPlugin::<NoUserData>::default(), HullPlugin::default(), HullDebugPlugin))
        .insert_resource(HullWater::new(sea))
        // A 5 t boat: its buoyancy an arrow of 2 m.
        .insert_resource(HullDebugDraw { newtons_per_metre: 25_000.0, ..default() })
        .add_systems(Startup, scene)
        .add_systems(Update, drive.before(HullSystems::Apply))
        .add_systems(PostUpdate, (water_mesh, follow).after(PhysicsSet::Writeback))
        .run();
}

fn scene(mut commands: Commands, mut meshes: ResMut<Assets<Mesh>>, mut materials: ResMut<Assets<StandardMaterial>>) {
    // An 8 m Wigley hull, 2.4 m beam, 0.6 m draft, 0.8 m freeboard.
    let hull = Arc::new(shapes::wigley(8.0f32, 2.4, 0.6, 0.8, 32, 8).expect("a valid Wigley hull"));
    let points: Vec<Vec3> = hull.vertices().iter().map(|p| Vec3::new(p.x, p.y, p.z)).collect();
    // Its displacement at the design draft, the centre of mass a little under the waterline.
    let mass = 1025.0 * 4.0 / 9.0 * 8.0 * 2.4 * 0.6;
    let inertia = Vec3::new(0.1 * mass, 6.0 * mass, 6.0 * mass);
    commands.spawn((
        Boat,
        Mesh3d(meshes.add(hull_mesh(&hull))),
        MeshMaterial3d(materials.add(Color::srgb(0.9, 0.9, 0.85))),
        Transform::from_xyz(0.0, 0.0, 0.0),
        RigidBody::Dynamic,
        Collider::convex_hull(&points).expect("the hull's convex hull"),
        ColliderMassProperties::MassProperties(MassProperties {
            local_center_of_mass: Vec3::new(0.0, -0.15, 0.0),
            mass,
            principal_inertia_local_frame: Quat::IDENTITY,
            principal_inertia: inertia,
        }),
        Floating::shared(hull).keep_pieces(true),
        Thrusters(vec![Thruster::new([-3.8, -0.45, 0.0].into(), [1.0, 0.0, 0.0].into(), 6000.0)]),
        Rudders(vec![Rudder::new([-4.0, -0.4, 0.0].into(), 0.35)]),
    ));
    commands.spawn((
        WaterPatch,
        Mesh3d(meshes.add(grid())),
        MeshMaterial3d(materials.add(StandardMaterial {
            base_color: Color::srgba(0.05, 0.3, 0.5, 0.85),
            alpha_mode: AlphaMode::Blend,
            perceptual_roughness: 0.15,
            ..default()
        })),
        Transform::default(),
    ));
    commands.spawn((Camera3d::default(), Transform::from_xyz(-14.0, 6.0, 10.0).looking_at(Vec3::ZERO, Vec3::Y)));
}

/// A flat grid of `CELLS` × `CELLS` squares, centred on the origin; `water_mesh` moves it.
fn grid() -> Mesh {
    let n = CELLS + 1;
    let positions = vec![[0.0f32; 3]; n * n];
    let normals = vec![[0.0f32, 1.0, 0.0]; n * n];
    let mut indices = Vec::with_capacity(CELLS * CELLS * 6);
    for j in 0..CELLS as u32 {
        for i in 0..CELLS as u32 {
            let a = j * n as u32 + i;
            let (b, c, d) = (a + 1, a + n as u32, a + n as u32 + 1);
            indices.extend([a, c, b, b, c, d]);
        }
    }
    Mesh::new(PrimitiveTopology::TriangleList, Default::default())
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
        .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
        .with_inserted_indices(Indices::U32(indices))
}

/// The water patch around the boat, at the physics clock: the surface the forces came from.
fn water_mesh(
    water: Res<HullWater>,
    boat: Query<&Transform, With<Boat>>,
    patch: Query<&Mesh3d, With<WaterPatch>>,
    mut meshes: ResMut<Assets<Mesh>>,
) {
    let (Ok(boat), Ok(patch)) = (boat.single(), patch.single()) else { return };
    let Some(mut mesh) = meshes.get_mut(&patch.0) else { return };
    // Snapped to the grid, so that the patch follows the boat without its vertices swimming.
    let half = CELLS as f32 * SPACING / 2.0;
    let origin = (boat.translation / SPACING).round() * SPACING - Vec3::new(half, 0.0, half);
    let n = CELLS + 1;
    let surface = water.surface();
    let positions: Vec<[f32; 3]> = (0..n * n)
        .map(|k| {
            let (x, z) = (origin.x + (k % n) as f32 * SPACING, origin.z + (k / n) as f32 * SPACING);
            [x, surface.elevation(x, z, water.time).unwrap_or(0.0), z]
        })
        .collect();
    mesh.insert_attribute(Mesh::ATTRIBUTE_POSITION, positions);
    mesh.compute_smooth_normals();
}

fn drive(keys: Res<ButtonInput<KeyCode>>, mut boat: Query<(&mut Thrusters, &mut Rudders), With<Boat>>) {
    let Ok((mut thrusters, mut rudders)) = boat.single_mut() else { return };
    let throttle = &mut thrusters.0[0].throttle;
    if keys.pressed(KeyCode::ArrowUp) {
        *throttle = (*throttle + 0.02).min(1.0);
    }
    if keys.pressed(KeyCode::ArrowDown) {
        *throttle = (*throttle - 0.02).max(-0.5);
    }
    let angle = &mut rudders.0[0].angle;
    let steer = keys.pressed(KeyCode::ArrowLeft) as i32 - keys.pressed(KeyCode::ArrowRight) as i32;
    *angle = if steer == 0 { *angle * 0.9 } else { (*angle + 0.03 * steer as f32).clamp(-0.6, 0.6) };
    // Without a driver (a screenshot run), motor ahead on a gentle turn.
    if std::env::var_os("HULL_SCREENSHOT").is_some() {
        *throttle = 0.8;
        *angle = 0.15;
    }
}

/// The camera behind and above the boat, looking at it.
fn follow(boat: Query<&Transform, With<Boat>>, mut camera: Query<&mut Transform, (With<Camera3d>, Without<Boat>)>) {
    let (Ok(boat), Ok(mut camera)) = (boat.single(), camera.single_mut()) else { return };
    let heading = boat.rotation * Vec3::X;
    let flat = Vec3::new(heading.x, 0.0, heading.z).normalize_or(Vec3::X);
    let eye = boat.translation - flat * 16.0 + Vec3::new(0.0, 7.0, 0.0) + flat.cross(Vec3::Y) * 6.0;
    let target = Transform::from_translation(eye).looking_at(boat.translation, Vec3::Y);
    camera.translation = camera.translation.lerp(target.translation, 0.1);
    camera.rotation = camera.rotation.slerp(target.rotation, 0.1);
}

/// A Bevy mesh of a hull's triangles, flat-shaded (each triangle its own corners and normal).
fn hull_mesh(hull: &hull_bevy::hull_core::OwnedHull<f32>) -> Mesh {
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    for t in hull.triangles() {
        let [a, b, c] = t.map(|i| {
            let p = hull.vertices()[i as usize];
            Vec3::new(p.x, p.y, p.z)
        });
        let n = (b - a).cross(c - a).normalize_or_zero();
        positions.extend([a, b, c].map(|p| p.to_array()));
        normals.extend([n.to_array(); 3]);
    }
    Mesh::new(bevy::mesh::PrimitiveTopology::TriangleList, Default::default())
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
        .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
}
