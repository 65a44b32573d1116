//! Hull meshes from rapier colliders, or from a separate physics mesh.

use std::sync::Arc;

use hull_core::nalgebra::Point3;
use hull_core::{Hull, MeshError, OwnedHull};
use rapier3d::geometry::{Collider, ColliderHandle};
use rapier3d::math::{Pose, Vector};
use rapier3d::parry::shape::{Shape, ShapeType};

use crate::convert;
use crate::error::HullRapierError;

/// How finely curved collider shapes are turned into triangles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShapeResolution {
    /// Subdivisions around a ball or capsule (longitude). Raise for smoother buoyancy of
    /// round hulls; cost grows with the triangle count.
    pub sphere_longitude: u32,
    /// Subdivisions from pole to pole of a ball or capsule (latitude).
    pub sphere_latitude: u32,
    /// Sides of a cylinder or cone.
    pub cylinder_segments: u32,
}

impl Default for ShapeResolution {
    /// 24 × 12 for balls and capsules (528 triangles), 24 sides for cylinders and cones.
    fn default() -> Self {
        Self { sphere_longitude: 24, sphere_latitude: 12, cylinder_segments: 24 }
    }
}

/// Where a floating body's hull comes from.
#[derive(Clone, Debug)]
pub enum HullSource {
    /// Every collider attached to the body, at [`ShapeResolution::default`]: one hull per
    /// collider (see [`hull_from_collider`]).
    Colliders,
    /// Every collider attached to the body, at the given resolution.
    CollidersWith(ShapeResolution),
    /// A separate physics mesh, in the body frame. The sources recommend a low-poly hull
    /// distinct from the render mesh: buoyancy needs few triangles, and a closed one.
    Mesh(OwnedHull<f32>),
    /// Several meshes, in the body frame: a catamaran, outriggers.
    Meshes(Vec<OwnedHull<f32>>),
    /// A mesh shared with other bodies (a fleet of one boat model): one copy of its
    /// triangle blocks for all of them, which stays in the cache while the bodies' steps
    /// read it in turn (each body still has its own buffers and slamming history).
    Shared(Arc<OwnedHull<f32>>),
}

/// The hull mesh of a collider, in its parent body's frame.
///
/// Supported shapes: triangle mesh, convex polyhedron, cuboid, ball, capsule, cylinder,
/// cone, their rounded variants (the rounding border is left out: the hull is the inner
/// shape) and compounds of these. A triangle-mesh collider must face outward (a
/// [`MeshError::InwardFacing`] error otherwise); the meshes generated for the primitive
/// shapes are oriented here. Other shapes (half-space, height field, polyline, segment,
/// triangle, voxels) have no closed surface and give [`HullRapierError::UnsupportedShape`].
pub fn hull_from_collider(
    handle: ColliderHandle,
    collider: &Collider,
    resolution: ShapeResolution,
) -> Result<OwnedHull<f32>, HullRapierError> {
    let pose = collider.position_wrt_parent().copied().unwrap_or(Pose::IDENTITY);
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    append_shape(handle, collider.shape(), &pose, resolution, &mut vertices, &mut triangles)?;
    Ok(OwnedHull::new(vertices, triangles)?)
}

fn append_shape(
    handle: ColliderHandle,
    shape: &dyn Shape,
    pose: &Pose,
    resolution: ShapeResolution,
    vertices: &mut Vec<Point3<f32>>,
    triangles: &mut Vec<[u32; 3]>,
) -> Result<(), HullRapierError> {
    let unsupported = || HullRapierError::UnsupportedShape { collider: handle, shape: shape.shape_type() };
    let ShapeResolution { sphere_longitude, sphere_latitude, cylinder_segments } = resolution;
    let (points, indices, generated): (Vec<Vector>, Vec<[u32; 3]>, bool) = match shape.shape_type() {
        ShapeType::Compound => {
            let compound = shape.as_compound().ok_or_else(unsupported)?;
            for (sub_pose, sub_shape) in compound.shapes() {
                append_shape(handle, sub_shape.as_ref(), &(*pose * *sub_pose), resolution, vertices, triangles)?;
            }
            return Ok(());
        }
        ShapeType::TriMesh => {
            let mesh = shape.as_trimesh().ok_or_else(unsupported)?;
            (mesh.vertices().to_vec(), mesh.indices().to_vec(), false)
        }
        ShapeType::ConvexPolyhedron => {
            let (p, i) = shape.as_convex_polyhedron().ok_or_else(unsupported)?.to_trimesh();
            (p, i, true)
        }
        ShapeType::RoundConvexPolyhedron => {
            let (p, i) = shape.as_round_convex_polyhedron().ok_or_else(unsupported)?.inner_shape.to_trimesh();
            (p, i, true)
        }
        ShapeType::Cuboid => {
            let (p, i) = shape.as_cuboid().ok_or_else(unsupported)?.to_trimesh();
            (p, i, true)
        }
        ShapeType::RoundCuboid => {
            let (p, i) = shape.as_round_cuboid().ok_or_else(unsupported)?.inner_shape.to_trimesh();
            (p, i, true)
        }
        ShapeType::Ball => {
            let (p, i) = shape.as_ball().ok_or_else(unsupported)?.to_trimesh(sphere_longitude, sphere_latitude);
            (p, i, true)
        }
        ShapeType::Capsule => {
            let (p, i) = shape.as_capsule().ok_or_else(unsupported)?.to_trimesh(sphere_longitude, sphere_latitude);
            (p, i, true)
        }
        ShapeType::Cylinder => {
            let (p, i) = shape.as_cylinder().ok_or_else(unsupported)?.to_trimesh(cylinder_segments);
            (p, i, true)
        }
        ShapeType::RoundCylinder => {
            let (p, i) = shape.as_round_cylinder().ok_or_else(unsupported)?.inner_shape.to_trimesh(cylinder_segments);
            (p, i, true)
        }
        ShapeType::Cone => {
            let (p, i) = shape.as_cone().ok_or_else(unsupported)?.to_trimesh(cylinder_segments);
            (p, i, true)
        }
        ShapeType::RoundCone => {
            let (p, i) = shape.as_round_cone().ok_or_else(unsupported)?.inner_shape.to_trimesh(cylinder_segments);
            (p, i, true)
        }
        _ => return Err(unsupported()),
    };
    let local: Vec<Point3<f32>> = points.iter().map(|p| convert::point(pose.transform_point(*p))).collect();
    let mut indices = indices;
    // Orientation: the generated meshes are ours to orient; a user's mesh must already be
    // outward, or it is an error rather than a silent flip.
    let volume = *Hull::new(&local, &indices)?.properties();
    if volume.volume < 0.0 {
        if !generated {
            return Err(MeshError::InwardFacing { signed_volume: volume.volume as f64 }.into());
        }
        for t in &mut indices {
            t.swap(1, 2);
        }
    }
    let base = vertices.len() as u32;
    vertices.extend(local);
    triangles.extend(indices.iter().map(|t| t.map(|k| k + base)));
    Ok(())
}
