//! The seed paper's scene: 1 m cubes dropped into a 5 m pool of fresh water, each a Unity
//! rigid body of its own mass with drag 0.5. The 800 kg cube floats 0.8 m deep, the lighter
//! ones higher, the 1100 kg one sinks to the bottom. Gizmos show the wetted triangles, the
//! waterline and the water's force.
//!
//! `cargo run --release --example seed_scene --features render`

mod common;

use bevy::prelude::*;
use bevy_rapier3d::prelude::*;
use hull_bevy::debug::HullDebugPlugin;
use hull_bevy::prelude::*;

fn main() {
    common::rendered_app("hull: the seed's cubes")
        .add_plugins((RapierPhysicsPlugin::<NoUserData>::default(), HullPlugin::default(), HullDebugPlugin))
        .insert_resource(HullWater::fresh(FlatWater::new(0.0)))
        .add_systems(Startup, scene)
        .run();
}

fn scene(mut commands: Commands, mut meshes: ResMut<Assets<Mesh>>, mut materials: ResMut<Assets<StandardMaterial>>) {
    commands.spawn((
        Camera3d::default(),
        Transform::from_xyz(-3.0, 3.5, 9.0).looking_at(Vec3::new(1.5, -0.8, 0.0), Vec3::Y),
    ));
    // The pool: a floor 5 m down and the water's surface, seen through.
    commands.spawn((
        Mesh3d(meshes.add(Cuboid::new(16.0, 1.0, 10.0))),
        MeshMaterial3d(materials.add(Color::srgb(0.55, 0.5, 0.4))),
        Transform::from_xyz(1.5, -5.5, 0.0),
        RigidBody::Fixed,
        Collider::cuboid(8.0, 0.5, 5.0),
    ));
    commands.spawn((
        Mesh3d(meshes.add(Plane3d::default().mesh().size(16.0, 10.0))),
        MeshMaterial3d(materials.add(StandardMaterial {
            base_color: Color::srgba(0.1, 0.35, 0.6, 0.45),
            alpha_mode: AlphaMode::Blend,
            perceptual_roughness: 0.1,
            ..default()
        })),
        Transform::from_xyz(1.5, 0.0, 0.0),
    ));
    let cube = meshes.add(Cuboid::new(1.0, 1.0, 1.0));
    for (i, mass) in [200.0, 500.0, 800.0, 1100.0].into_iter().enumerate() {
        // Lighter cubes are lighter in colour.
        let shade = 0.9 - 0.2 * i as f32;
        commands.spawn((
            Mesh3d(cube.clone()),
            MeshMaterial3d(materials.add(Color::srgb(0.95, shade, 0.2))),
            Transform::from_xyz(i as f32 * 1.8 - 1.2, 1.5, 0.0),
            RigidBody::Dynamic,
            Collider::cuboid(0.5, 0.5, 0.5),
            ColliderMassProperties::Mass(mass),
            Damping { linear_damping: 0.5, angular_damping: 0.05 },
            Floating::from_colliders().keep_pieces(true),
        ));
    }
}
