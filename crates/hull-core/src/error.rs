//! Typed errors. Small, `Copy`, numeric: each names the offending item by index.

use core::fmt;

use crate::forces::ForceKind;

/// A hull mesh that cannot be used, or fails a check the caller asked for.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum MeshError {
    /// The mesh has no triangles (or no vertices).
    Empty,
    /// More vertices than a `u32` index can address.
    TooManyVertices {
        /// Number of vertices given.
        count: usize,
    },
    /// A vertex coordinate is NaN or infinite.
    NonFiniteVertex {
        /// Index of the vertex.
        vertex: usize,
    },
    /// The coordinates are so large that the hull's area, volume or centroid overflows the
    /// scalar type (the centroid's moments grow as the fourth power of the size: about 10⁹ m
    /// in `f32`, 10⁷⁷ m in `f64`).
    PropertiesOverflow {
        /// The largest coordinate magnitude, m.
        largest_coordinate: f64,
    },
    /// A triangle refers to a vertex that does not exist.
    IndexOutOfRange {
        /// Index of the triangle.
        triangle: usize,
        /// Which corner of the triangle (0, 1 or 2).
        corner: usize,
        /// The index found there.
        index: u32,
        /// Number of vertices in the mesh.
        vertex_count: usize,
    },
    /// Closedness check: the edge is used by only one triangle.
    OpenEdge {
        /// The edge's vertex indices, as the triangle traverses it.
        edge: [u32; 2],
        /// The triangle that uses it.
        triangle: usize,
    },
    /// Closedness check: the edge is shared by more than two triangles.
    NonManifoldEdge {
        /// The edge's vertex indices, smaller first.
        edge: [u32; 2],
        /// How many triangles use it.
        triangle_count: usize,
    },
    /// Orientation check: two triangles traverse a shared edge in the same direction,
    /// so one of them is wound the other way.
    InconsistentOrientation {
        /// The edge's vertex indices, in the direction both triangles traverse it.
        edge: [u32; 2],
        /// The two triangles.
        triangles: [usize; 2],
    },
    /// Outward check: the signed volume is not positive, so the triangles are wound
    /// clockwise seen from outside (normals point inward).
    InwardFacing {
        /// The signed volume, m³.
        signed_volume: f64,
    },
    /// A caller-provided scratch buffer is too small.
    BufferTooSmall {
        /// Entries needed.
        needed: usize,
        /// Entries given.
        got: usize,
    },
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Empty => write!(f, "hull mesh is empty: it needs at least one triangle"),
            Self::TooManyVertices { count } => {
                write!(f, "hull mesh has {count} vertices, more than u32 indices address")
            }
            Self::NonFiniteVertex { vertex } => {
                write!(f, "vertex {vertex} has a NaN or infinite coordinate")
            }
            Self::PropertiesOverflow { largest_coordinate } => write!(
                f,
                "mesh too large for its scalar type: with coordinates up to {largest_coordinate:e} m its area or volume overflows"
            ),
            Self::IndexOutOfRange { triangle, corner, index, vertex_count } => write!(
                f,
                "triangle {triangle}, corner {corner}: vertex index {index} is out of range (the mesh has {vertex_count} vertices)"
            ),
            Self::OpenEdge { edge, triangle } => {
                write!(f, "mesh is not closed: edge ({}, {}) of triangle {triangle} has no neighbour", edge[0], edge[1])
            }
            Self::NonManifoldEdge { edge, triangle_count } => write!(
                f,
                "mesh is not manifold: edge ({}, {}) is shared by {triangle_count} triangles",
                edge[0], edge[1]
            ),
            Self::InconsistentOrientation { edge, triangles } => write!(
                f,
                "mesh is not consistently oriented: triangles {} and {} both traverse edge ({}, {}) in the same direction",
                triangles[0], triangles[1], edge[0], edge[1]
            ),
            Self::InwardFacing { signed_volume } => write!(
                f,
                "mesh faces inward: its signed volume is {signed_volume} m³ (triangles must be counter-clockwise seen from outside)"
            ),
            Self::BufferTooSmall { needed, got } => {
                write!(f, "edge scratch buffer too small: needs {needed} entries, got {got}")
            }
        }
    }
}

impl core::error::Error for MeshError {}

/// A water surface that cannot answer a query.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum WaterError {
    /// A query point lies outside a height-field grid whose edge policy is
    /// [`EdgePolicy::Error`](crate::water::EdgePolicy::Error).
    OutsideHeightField {
        /// World x of the query, m.
        x: f64,
        /// World z of the query, m.
        z: f64,
    },
    /// A query point has a NaN or infinite coordinate.
    NonFiniteQuery,
    /// A parameter of the water surface is invalid.
    InvalidParameter {
        /// Which parameter.
        name: &'static str,
        /// Why.
        reason: &'static str,
    },
    /// A caller-provided buffer is too small.
    BufferTooSmall {
        /// Entries needed.
        needed: usize,
        /// Entries given.
        got: usize,
    },
    /// The surface answered an elevation above the highest of its own
    /// [`WaterSurface::elevation_bounds`](crate::water::WaterSurface::elevation_bounds), which
    /// the step relies on to skip dry blocks.
    AboveElevationBounds {
        /// The hull vertex queried.
        vertex: usize,
        /// The elevation the surface gave there, m.
        elevation: f64,
        /// The highest its bounds allow, m.
        highest: f64,
    },
}

impl fmt::Display for WaterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::OutsideHeightField { x, z } => write!(
                f,
                "water query at (x = {x}, z = {z}) is outside the height-field grid (re-centre or enlarge it)"
            ),
            Self::NonFiniteQuery => write!(f, "water query point is NaN or infinite"),
            Self::InvalidParameter { name, reason } => {
                write!(f, "invalid water parameter `{name}`: {reason}")
            }
            Self::BufferTooSmall { needed, got } => {
                write!(f, "water buffer too small: needs {needed} entries, got {got}")
            }
            Self::AboveElevationBounds { vertex, elevation, highest } => write!(
                f,
                "the water surface gave elevation {elevation} at hull vertex {vertex}, above the highest \
                 {highest} of its own elevation_bounds (fix the bounds, or return None)"
            ),
        }
    }
}

impl core::error::Error for WaterError {}

/// Which per-step buffer an error is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum BufferKind {
    /// World-space vertex positions (one per hull vertex).
    PointsWorld,
    /// Vertex heights above the water (one per hull vertex).
    Heights,
    /// Submerged triangles (two per hull triangle): the pieces cut from the triangles the
    /// surface crosses.
    Submerged,
    /// Blocks of triangles submerged whole ([`PieceBlock`](crate::pieces::PieceBlock)), one
    /// per triangle block of the hull.
    PieceBlocks,
    /// Waterline segments (one per hull triangle).
    Waterline,
    /// Slamming history: the previous swept-volume rate of each hull triangle.
    PreviousFlux,
    /// The water's velocity at the vertices (one per hull vertex, when it is needed).
    WaterVelocities,
    /// The hull's triangle blocks, which the step reads
    /// ([`blocks::block_count`](crate::blocks::block_count) of them).
    TriangleBlocks,
}

impl fmt::Display for BufferKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::PointsWorld => "world points",
            Self::Heights => "heights",
            Self::Submerged => "submerged triangles",
            Self::PieceBlocks => "piece blocks",
            Self::Waterline => "waterline segments",
            Self::PreviousFlux => "previous flux",
            Self::WaterVelocities => "water velocities",
            Self::TriangleBlocks => "triangle blocks",
        })
    }
}

/// A step that could not be computed. Nothing the step returned alongside is valid.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum StepError {
    /// A buffer is smaller than the hull needs; nothing was written.
    BufferTooSmall {
        /// Which buffer.
        buffer: BufferKind,
        /// Entries needed.
        needed: usize,
        /// Entries given.
        got: usize,
    },
    /// The body pose (rotation, translation or centre of mass) has a NaN or infinite
    /// component, the rotation is not a unit quaternion, or the centre of mass placed in
    /// the world overflows (finite parts near `T::MAX` whose sum is not).
    NonFinitePose,
    /// The water returned a NaN or infinite elevation for a hull vertex.
    NonFiniteWaterHeight {
        /// Index of the hull vertex.
        vertex: usize,
    },
    /// The water returned a NaN or infinite velocity for a hull vertex.
    NonFiniteWaterVelocity {
        /// Index of the hull vertex.
        vertex: usize,
    },
    /// The water surface could not answer.
    Water(WaterError),
    /// A fluid parameter is invalid (negative density, NaN gravity, ...).
    InvalidFluid {
        /// Which parameter.
        name: &'static str,
    },
    /// The body's velocity or mass is NaN or infinite, or the mass is negative.
    NonFiniteMotion,
    /// The time step `dt` is not finite and positive.
    InvalidTimeStep,
    /// A hydrodynamic coefficient is invalid (NaN, negative, or zero where it divides).
    InvalidParameter {
        /// Which coefficient, as `term.field`.
        name: &'static str,
    },
    /// The result overflowed to a non-finite value (coordinates or densities so large that
    /// the pressure integral does not fit the scalar type).
    NonFiniteResult,
    /// The step needs the hull's triangle blocks, and this hull was built without them
    /// ([`Hull::with_lanes`](crate::Hull::with_lanes), or use
    /// [`OwnedHull`](crate::OwnedHull), which has them).
    NoTriangleBlocks,
    /// Pieces kept for one hull stepped with, or read back through, another
    /// ([`PieceBuffers`](crate::PieceBuffers), [`Scratch::submerged`](crate::Scratch::submerged)):
    /// the triangles submerged whole are read from the hull's blocks.
    PiecesOfAnotherHull,
    /// A coefficient asked for by name that the force kind does not have
    /// ([`HydrodynamicParams::set_coefficient`](crate::HydrodynamicParams::set_coefficient)).
    UnknownCoefficient {
        /// The kind asked.
        kind: ForceKind,
        /// The coefficients it has.
        names: &'static [&'static str],
    },
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::BufferTooSmall { buffer, needed, got } => {
                write!(f, "{buffer} buffer too small: the hull needs {needed} entries, got {got}")
            }
            Self::NonFinitePose => write!(
                f,
                "body pose is not finite (or its rotation is not a unit quaternion, or its centre \
                 of mass in the world overflows)"
            ),
            Self::NonFiniteWaterHeight { vertex } => {
                write!(f, "water elevation at hull vertex {vertex} is NaN or infinite")
            }
            Self::NonFiniteWaterVelocity { vertex } => {
                write!(f, "water velocity at hull vertex {vertex} is NaN or infinite")
            }
            Self::Water(e) => write!(f, "water query failed: {e}"),
            Self::InvalidFluid { name } => {
                write!(f, "invalid fluid parameter `{name}`: it must be finite and non-negative")
            }
            Self::NonFiniteMotion => {
                write!(f, "body motion is not finite (velocity or mass NaN or infinite, or mass negative)")
            }
            Self::InvalidTimeStep => write!(f, "time step dt must be finite and positive"),
            Self::InvalidParameter { name } => write!(
                f,
                "invalid hydrodynamic parameter `{name}`: it must be finite and non-negative (positive where it divides)"
            ),
            Self::NonFiniteResult => write!(f, "water force overflowed to a non-finite value"),
            Self::NoTriangleBlocks => write!(
                f,
                "the step needs the hull's triangle blocks: build it with Hull::with_lanes or as an OwnedHull"
            ),
            Self::PiecesOfAnotherHull => {
                write!(f, "these pieces belong to another hull: step and read them with the hull they were made for")
            }
            Self::UnknownCoefficient { kind, names } => {
                write!(f, "force kind `{kind}` has no coefficient by that name; its coefficients are: ")?;
                if names.is_empty() {
                    return f.write_str("none");
                }
                for (i, name) in names.iter().enumerate() {
                    write!(f, "{}{name}", if i > 0 { ", " } else { "" })?;
                }
                Ok(())
            }
        }
    }
}

impl core::error::Error for StepError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            Self::Water(e) => Some(e),
            _ => None,
        }
    }
}

impl From<WaterError> for StepError {
    fn from(e: WaterError) -> Self {
        Self::Water(e)
    }
}
