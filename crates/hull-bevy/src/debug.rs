//! Debug drawing with Bevy's gizmos: the wetted triangles, the waterline and the force
//! arrows of every floating body (feature `debug-draw`).

use bevy::color::Color;
use bevy::color::palettes::css;
use bevy::gizmos::AppGizmoBuilder;
use bevy::gizmos::config::GizmoConfigGroup;
use bevy::gizmos::gizmos::Gizmos;
use bevy::prelude::*;
use hull_rapier::FloatingBody;
use hull_rapier::hull_core::ForceKind;

use crate::components::{FloatingState, vec3};
use crate::plugin::{FloatingBodies, HullSystems};

/// Draws what the water does to every [`crate::Floating`] body, with Bevy's gizmos: add it
/// after [`crate::HullPlugin`] and Bevy's `GizmoPlugin` (in `DefaultPlugins`). Its gizmos are
/// the [`HullGizmos`] group: switch them off, or change their line width, through Bevy's
/// `GizmoConfigStore`; choose what is drawn with the [`HullDebugDraw`] resource.
///
/// The wetted triangles need the body's [`crate::Floating::keep_pieces`] (the waterline
/// too); the arrows do not. Everything is drawn at the pose the forces were evaluated at
/// (`hull_rapier::lead_time` into the last step), a fraction of a step from the rendered one.
#[derive(Default)]
pub struct HullDebugPlugin;

impl Plugin for HullDebugPlugin {
    fn build(&self, app: &mut App) {
        app.init_gizmo_group::<HullGizmos>()
            .init_resource::<HullDebugDraw>()
            .add_systems(PostUpdate, draw.after(HullSystems::Withdraw));
    }
}

/// The gizmo group of [`HullDebugPlugin`]'s drawing.
#[derive(Default, Reflect, GizmoConfigGroup)]
pub struct HullGizmos;

/// What [`HullDebugPlugin`] draws, and how.
#[derive(Resource, Clone, Debug)]
pub struct HullDebugDraw {
    /// The edges of the wetted triangles (bodies that keep their pieces).
    pub wetted: Option<Color>,
    /// The waterline segments (bodies that keep their pieces).
    pub waterline: Option<Color>,
    /// The water's whole force, an arrow from the centre of mass.
    pub water_force: Option<Color>,
    /// The thrusters' and rudders' force, an arrow from the centre of mass.
    pub propulsion: Option<Color>,
    /// Each kind's force on its own arrow from the centre of mass, in these colours (in
    /// [`ForceKind::ALL`]'s order); `None` for none (the default).
    pub per_kind: Option<[Color; ForceKind::COUNT]>,
    /// Newtons per metre of arrow.
    pub newtons_per_metre: f32,
}

impl Default for HullDebugDraw {
    /// Wetted triangles in blue, the waterline in white, the water's force in yellow and the
    /// propulsion in green at 10 kN per metre; no arrow per kind.
    fn default() -> Self {
        Self {
            wetted: Some(css::DODGER_BLUE.into()),
            waterline: Some(css::WHITE.into()),
            water_force: Some(css::YELLOW.into()),
            propulsion: Some(css::LIME.into()),
            per_kind: None,
            newtons_per_metre: 10_000.0,
        }
    }
}

/// One thing to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DebugShape {
    /// A line segment, world, m.
    Line(Vec3, Vec3, Color),
    /// An arrow from the first point to the second, world, m.
    Arrow(Vec3, Vec3, Color),
}

/// The shapes [`HullDebugPlugin`] draws for one body: its wetted triangles' edges (three
/// lines each) and waterline segments, then its arrows, longer than a millimetre.
pub fn debug_shapes(
    body: Option<&FloatingBody>,
    state: &FloatingState,
    draw: &HullDebugDraw,
    mut out: impl FnMut(DebugShape),
) {
    if let (Some(color), Some(fb)) = (draw.wetted, body) {
        for [a, b, c] in fb.submerged_triangles_ws().map(|t| t.map(|p| vec3(p.coords))) {
            out(DebugShape::Line(a, b, color));
            out(DebugShape::Line(b, c, color));
            out(DebugShape::Line(c, a, color));
        }
    }
    if let Some(color) = draw.waterline {
        for [a, b] in &state.waterline {
            out(DebugShape::Line(*a, *b, color));
        }
    }
    let scale = 1.0 / draw.newtons_per_metre;
    if !scale.is_finite() || scale <= 0.0 {
        return;
    }
    let from = state.center_of_mass;
    let mut arrow = |force: Vec3, color: Color| {
        let tip = from + force * scale;
        if (tip - from).length() > 1e-3 && tip.is_finite() {
            out(DebugShape::Arrow(from, tip, color));
        }
    };
    if let Some(color) = draw.water_force {
        arrow(state.force - vec3(state.propulsion.force), color);
    }
    if let Some(color) = draw.propulsion {
        arrow(vec3(state.propulsion.force), color);
    }
    if let Some(colors) = draw.per_kind {
        for ((_, wrench), color) in state.breakdown.iter().zip(colors) {
            arrow(vec3(wrench.force), color);
        }
    }
}

/// The drawing system.
fn draw(
    registry: Res<FloatingBodies>,
    settings: Res<HullDebugDraw>,
    bodies: Query<(Entity, &FloatingState)>,
    mut gizmos: Gizmos<HullGizmos>,
) {
    for (entity, state) in &bodies {
        debug_shapes(registry.get(entity), state, &settings, |shape| match shape {
            DebugShape::Line(a, b, color) => gizmos.line(a, b, color),
            DebugShape::Arrow(a, b, color) => {
                gizmos.arrow(a, b, color);
            }
        });
    }
}
