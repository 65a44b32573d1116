//! What the rendered examples share: the window, a light, screenshots on request.

use bevy::app::AppExit;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use bevy::window::{PresentMode, WindowResolution};

/// Bevy for the rendered examples: a 1280 × 720 window, and with `HULL_SCREENSHOT=<png>` a
/// screenshot after `HULL_SCREENSHOT_FRAMES` frames (240 by default), then exit (the README's
/// pictures are taken so, under Xvfb).
pub fn rendered_app(title: &str) -> App {
    let mut app = App::new();
    app.add_plugins(DefaultPlugins.set(WindowPlugin {
        primary_window: Some(Window {
            title: title.into(),
            resolution: WindowResolution::new(1280, 720),
            present_mode: PresentMode::AutoVsync,
            ..default()
        }),
        ..default()
    }))
    .insert_resource(ClearColor(Color::srgb(0.62, 0.75, 0.88)))
    .add_systems(Startup, light)
    .add_systems(Update, screenshot_on_request);
    app
}

fn light(mut commands: Commands) {
    commands.spawn((
        DirectionalLight { illuminance: 12_000.0, shadow_maps_enabled: true, ..default() },
        Transform::from_xyz(30.0, 60.0, 20.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.insert_resource(GlobalAmbientLight { brightness: 600.0, ..default() });
}

/// Takes the screenshot `HULL_SCREENSHOT` asks for, then exits a few frames later.
fn screenshot_on_request(mut commands: Commands, mut frame: Local<u32>, mut exit: MessageWriter<AppExit>) {
    let Ok(path) = std::env::var("HULL_SCREENSHOT") else { return };
    let at = std::env::var("HULL_SCREENSHOT_FRAMES").ok().and_then(|f| f.parse().ok()).unwrap_or(240);
    *frame += 1;
    if *frame == at {
        commands.spawn(Screenshot::primary_window()).observe(save_to_disk(path));
    }
    if *frame == at + 30 {
        exit.write(AppExit::Success);
    }
}
