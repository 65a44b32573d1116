//! Hull meshes from Bevy meshes.

use std::collections::HashMap;
use std::fmt;

use bevy::mesh::{Indices, Mesh, PrimitiveTopology, VertexAttributeValues};
use hull_rapier::hull_core::nalgebra::Point3;
use hull_rapier::hull_core::{MeshError, OwnedHull};

/// Why a Bevy mesh gives no hull.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshHullError {
    /// The mesh is not a `PrimitiveTopology::TriangleList`: give the hull as triangles.
    NotTriangles(PrimitiveTopology),
    /// The mesh has no `Mesh::ATTRIBUTE_POSITION` of `Float32x3`.
    NoPositions,
    /// The welded triangles are no valid hull (open, non-manifold, inward facing...): the
    /// error names the triangle or edge.
    Mesh(MeshError),
}

impl fmt::Display for MeshHullError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotTriangles(t) => write!(f, "the mesh's topology is {t:?}, not a triangle list"),
            Self::NoPositions => write!(f, "the mesh has no Float32x3 vertex positions"),
            Self::Mesh(e) => write!(f, "the mesh is not a closed hull: {e}"),
        }
    }
}

impl std::error::Error for MeshHullError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Mesh(e) => Some(e),
            _ => None,
        }
    }
}

/// The hull of a Bevy triangle mesh (its positions, body frame, m), welded: render meshes
/// repeat a corner once per face for its normals and UVs, so vertices at the same position
/// (bit for bit) become one, which closes the surface. Unindexed meshes take their
/// positions three by three. The result must be closed and face outward
/// (counter-clockwise seen from outside, Bevy's front faces), or the error says where not.
pub fn hull_from_mesh(mesh: &Mesh) -> Result<OwnedHull<f32>, MeshHullError> {
    if mesh.primitive_topology() != PrimitiveTopology::TriangleList {
        return Err(MeshHullError::NotTriangles(mesh.primitive_topology()));
    }
    let Some(VertexAttributeValues::Float32x3(positions)) = mesh.attribute(Mesh::ATTRIBUTE_POSITION) else {
        return Err(MeshHullError::NoPositions);
    };
    let corners: Vec<u32> = match mesh.indices() {
        Some(Indices::U16(i)) => i.iter().map(|&i| u32::from(i)).collect(),
        Some(Indices::U32(i)) => i.clone(),
        None => (0..positions.len() as u32).collect(),
    };
    let mut welded: HashMap<[u32; 3], u32> = HashMap::with_capacity(positions.len());
    let mut vertices = Vec::new();
    let mut index_of = Vec::with_capacity(positions.len());
    for p in positions {
        // -0.0 and 0.0 are the same point.
        let key = p.map(|c| if c == 0.0 { 0 } else { c.to_bits() });
        let i = *welded.entry(key).or_insert_with(|| {
            vertices.push(Point3::new(p[0], p[1], p[2]));
            vertices.len() as u32 - 1
        });
        index_of.push(i);
    }
    let mut triangles = Vec::with_capacity(corners.len() / 3);
    for (t, c) in corners.chunks_exact(3).enumerate() {
        let mut triangle = [0; 3];
        for (k, &i) in c.iter().enumerate() {
            triangle[k] = *index_of.get(i as usize).ok_or(MeshHullError::Mesh(MeshError::IndexOutOfRange {
                triangle: t,
                corner: k,
                index: i,
                vertex_count: positions.len(),
            }))?;
        }
        triangles.push(triangle);
    }
    OwnedHull::new(vertices, triangles).map_err(MeshHullError::Mesh)
}
