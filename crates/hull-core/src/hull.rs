//! The hull mesh: vertices and counter-clockwise triangles in the body frame, validated once.
//!
//! ## Degenerate triangles
//!
//! A triangle whose area is zero to rounding (`|(b − a) × (c − a)| ≤ ε · e²`, with `ε` the
//! scalar's machine epsilon and `e` its longest edge), including one that repeats a vertex
//! index, is **kept**: the pressure integral over it is zero (its area vector is zero, and
//! so is the area vector of every piece cut from it), so it cannot disturb the forces. It
//! is counted in [`HullProperties::degenerate_triangles`] so that a user can find and
//! clean it ([`Hull::degenerate_triangles`] lists them). Triangles that repeat a vertex
//! index have no well-defined edges and are left out of the topology checks
//! ([`Hull::check_closed`]); zero-area triangles with three distinct indices take part.

use nalgebra::{Matrix3, Point3, Vector3};

use crate::Real;
use crate::blocks::{self, TriangleBlock};
use crate::error::{MeshError, StepError};

/// The hull's own geometry, computed once when it is built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HullProperties<T: nalgebra::Scalar> {
    /// Total surface area `Σ |(b − a) × (c − a)| / 2`, m².
    pub area: T,
    /// Signed enclosed volume by the divergence theorem, `Σ (a − o)·((b − o) × (c − o)) / 6`, m³.
    /// Positive for a closed, outward hull; meaningless for an open one.
    pub volume: T,
    /// Centroid of the enclosed volume (body frame, m) when `volume ≠ 0`; otherwise the
    /// area-weighted centroid of the surface.
    pub centroid: Point3<T>,
    /// Smallest corner of the axis-aligned bounding box of the vertices (body frame, m).
    pub bounds_min: Point3<T>,
    /// Largest corner of the axis-aligned bounding box of the vertices (body frame, m).
    pub bounds_max: Point3<T>,
    /// Number of zero-area triangles (see the module docs for the rule).
    pub degenerate_triangles: usize,
}

/// One use of an edge by a triangle, the scratch entry of [`Hull::check_closed`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub struct MeshEdge {
    /// Smaller vertex index.
    lo: u32,
    /// Larger vertex index.
    hi: u32,
    /// Whether the triangle traverses it from `hi` to `lo`.
    reversed: bool,
    /// The triangle.
    triangle: u32,
}

/// A validated hull mesh, borrowed from the caller.
///
/// Vertices are in the body frame (m); triangles index them, counter-clockwise seen from
/// outside. Built with [`Hull::new`], which checks what every step relies on (indices in
/// range, finite coordinates, at least one triangle); the topology checks that a solver
/// does not need but a user may want ([`Hull::check_closed`], [`Hull::check_outward`]) are
/// separate.
#[derive(Clone, Copy, Debug)]
pub struct Hull<'a, T: nalgebra::Scalar> {
    vertices: &'a [Point3<T>],
    triangles: &'a [[u32; 3]],
    properties: HullProperties<T>,
    /// The triangles in body-frame blocks for the step, built from these
    /// vertices and triangles (so they cannot disagree).
    lanes: Option<&'a [TriangleBlock<T>]>,
}

/// Twice the area vector of a triangle: `(b − a) × (c − a)` = `2 A n`.
#[inline(always)]
pub(crate) fn doubled_area_vector<T: Real>(a: &Point3<T>, b: &Point3<T>, c: &Point3<T>) -> Vector3<T> {
    (b - a).cross(&(c - a))
}

fn is_degenerate<T: Real>(a: &Point3<T>, b: &Point3<T>, c: &Point3<T>) -> bool {
    let longest_sq = (b - a).norm_squared().max((c - b).norm_squared()).max((a - c).norm_squared());
    doubled_area_vector(a, b, c).norm() <= T::default_epsilon() * longest_sq
}

/// ## Construction
impl<'a, T: Real> Hull<'a, T> {
    /// Validates the mesh and computes its [`HullProperties`].
    ///
    /// Errors: [`MeshError::Empty`] without triangles or vertices,
    /// [`MeshError::TooManyVertices`], [`MeshError::NonFiniteVertex`] naming the first bad
    /// vertex, [`MeshError::IndexOutOfRange`] naming the triangle and corner,
    /// [`MeshError::PropertiesOverflow`] when the coordinates are too large for `T`.
    pub fn new(vertices: &'a [Point3<T>], triangles: &'a [[u32; 3]]) -> Result<Self, MeshError> {
        if triangles.is_empty() || vertices.is_empty() {
            return Err(MeshError::Empty);
        }
        if u32::try_from(vertices.len()).is_err() || u32::try_from(triangles.len()).is_err() {
            return Err(MeshError::TooManyVertices { count: vertices.len() });
        }
        if let Some(vertex) = vertices.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
            return Err(MeshError::NonFiniteVertex { vertex });
        }
        for (triangle, tri) in triangles.iter().enumerate() {
            for (corner, &index) in tri.iter().enumerate() {
                if index as usize >= vertices.len() {
                    return Err(MeshError::IndexOutOfRange { triangle, corner, index, vertex_count: vertices.len() });
                }
            }
        }
        let properties = compute_properties(vertices, triangles);
        let finite = properties.area.is_finite()
            && properties.volume.is_finite()
            && properties.centroid.coords.iter().all(|c| c.is_finite());
        if !finite {
            let largest = vertices.iter().flat_map(|p| p.coords.iter()).fold(0.0f64, |m, c| m.max(c.to_f64().abs()));
            return Err(MeshError::PropertiesOverflow { largest_coordinate: largest });
        }
        Ok(Self { vertices, triangles, properties, lanes: None })
    }

    /// The hull with its triangle blocks, which the step ([`compute`](crate::compute))
    /// reads: `storage` (at least [`Hull::block_count`] long) is filled from the mesh here
    /// and borrowed from then on, so it always describes this mesh. 84 bytes per triangle in
    /// `f32`, 151 in `f64`; allocates nothing; sorts the triangles into Z-order in place (a
    /// heapsort: about 1 s for 330k triangles on the project's machine, where
    /// [`OwnedHull::new`], which may allocate a key list, takes 50 ms; the blocks are the
    /// same).
    ///
    /// Errors: [`StepError::BufferTooSmall`] naming [`BufferKind::TriangleBlocks`](crate::BufferKind::TriangleBlocks).
    pub fn with_lanes(self, storage: &'a mut [TriangleBlock<T>]) -> Result<Self, StepError> {
        blocks::check_storage(storage, self.triangles.len())?;
        let blocks = &mut storage[..self.block_count()];
        blocks::fill_blocks(self.vertices, self.triangles, &self.properties.centroid, blocks);
        Ok(Self { lanes: Some(blocks), ..self })
    }
}

/// ## Access
impl<'a, T: Real> Hull<'a, T> {
    /// The vertices, body frame, m.
    #[inline]
    pub fn vertices(&self) -> &'a [Point3<T>] {
        self.vertices
    }

    /// The triangles, as indices into [`Hull::vertices`], counter-clockwise from outside.
    #[inline]
    pub fn triangles(&self) -> &'a [[u32; 3]] {
        self.triangles
    }

    /// The geometry computed at construction.
    #[inline]
    pub fn properties(&self) -> &HullProperties<T> {
        &self.properties
    }

    /// Triangle blocks the hull needs for the step: `⌈triangles / 8⌉`.
    #[inline]
    pub fn block_count(&self) -> usize {
        blocks::block_count(self.triangles.len())
    }

    /// The triangle blocks, if the hull was built with them ([`Hull::with_lanes`],
    /// [`OwnedHull`]).
    #[inline]
    pub fn lanes(&self) -> Option<&'a [TriangleBlock<T>]> {
        self.lanes
    }

    /// Indices of the zero-area triangles (see the module docs).
    pub fn degenerate_triangles(&self) -> impl Iterator<Item = usize> + '_ {
        self.triangles.iter().enumerate().filter_map(|(i, t)| {
            let [a, b, c] = t.map(|k| &self.vertices[k as usize]);
            is_degenerate(a, b, c).then_some(i)
        })
    }
}

/// ## Mass properties
impl<'a, T: Real> Hull<'a, T> {
    /// The inertia tensor (kg·m², body axes, about [`HullProperties::centroid`]) of the hull
    /// filled uniformly with `mass` (kg); `None` when the signed volume is not positive or
    /// the tensor is not finite (a non-finite `mass`, or a hull so large that the fifth
    /// powers of its size overflow).
    ///
    /// Each triangle `(a, b, c)` spans a signed tetrahedron with a reference point `o`; with
    /// `r` relative to `o`, its second moment is
    /// `∫ r rᵀ dV = (det[a b c] / 120) (a aᵀ + b bᵀ + c cᵀ + (a + b + c)(a + b + c)ᵀ)`. Summed,
    /// shifted to the centroid (`C_G = C_o − V d dᵀ`, `d = G − o`) and scaled by the density
    /// `m / V`: `I = ρ (tr(C_G) 𝟙 − C_G)`.
    pub fn inertia(&self, mass: T) -> Option<Matrix3<T>> {
        let volume = self.properties.volume;
        if !volume.is_finite() || volume <= T::zero() {
            return None;
        }
        let origin = nalgebra::center(&self.properties.bounds_min, &self.properties.bounds_max);
        let mut second = Matrix3::zeros();
        for tri in self.triangles {
            let [a, b, c] = tri.map(|k| self.vertices[k as usize] - origin);
            let det = a.dot(&b.cross(&c));
            let s = a + b + c;
            second +=
                (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose()) * (det / T::lit(120.0));
        }
        let d = self.properties.centroid - origin;
        let about_centroid = second - d * d.transpose() * volume;
        let inertia = (Matrix3::identity() * about_centroid.trace() - about_centroid) * (mass / volume);
        // Fifth powers of the size: a hull whose area and volume fit the scalar can still
        // overflow here (or `mass` can be NaN).
        inertia.iter().all(|x| x.is_finite()).then_some(inertia)
    }
}

/// ## Buffer sizes
impl<'a, T: Real> Hull<'a, T> {
    /// Submerged triangles a step can produce: two per hull triangle.
    #[inline]
    pub fn submerged_capacity(&self) -> usize {
        crate::clip::submerged_capacity(self.triangles.len())
    }

    /// Waterline segments a step can produce: one per hull triangle.
    #[inline]
    pub fn waterline_capacity(&self) -> usize {
        crate::clip::waterline_capacity(self.triangles.len())
    }

    /// Entries of scratch that [`Hull::check_closed`] needs: three per triangle.
    #[inline]
    pub fn edge_scratch_len(&self) -> usize {
        3 * self.triangles.len()
    }
}

/// ## Topology checks
impl<'a, T: Real> Hull<'a, T> {
    /// Checks that the mesh is closed (every edge shared by exactly two triangles) and
    /// consistently oriented (the two traverse it in opposite directions).
    ///
    /// `scratch` needs [`Hull::edge_scratch_len`] entries; it is sorted in place, so the
    /// check is O(T log T) and allocates nothing. Triangles that repeat a vertex index are
    /// skipped. The error names the first offending edge in sorted order.
    pub fn check_closed(&self, scratch: &mut [MeshEdge]) -> Result<(), MeshError> {
        let needed = self.edge_scratch_len();
        if scratch.len() < needed {
            return Err(MeshError::BufferTooSmall { needed, got: scratch.len() });
        }
        let mut n = 0;
        for (t, tri) in self.triangles.iter().enumerate() {
            if tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0] {
                continue;
            }
            for k in 0..3 {
                let (from, to) = (tri[k], tri[(k + 1) % 3]);
                scratch[n] = MeshEdge { lo: from.min(to), hi: from.max(to), reversed: from > to, triangle: t as u32 };
                n += 1;
            }
        }
        let edges = &mut scratch[..n];
        edges.sort_unstable();
        let mut start = 0;
        while start < edges.len() {
            let e = edges[start];
            let mut end = start + 1;
            while end < edges.len() && edges[end].lo == e.lo && edges[end].hi == e.hi {
                end += 1;
            }
            match end - start {
                1 => {
                    let edge = if e.reversed { [e.hi, e.lo] } else { [e.lo, e.hi] };
                    return Err(MeshError::OpenEdge { edge, triangle: e.triangle as usize });
                }
                2 => {
                    let f = edges[start + 1];
                    if e.reversed == f.reversed {
                        let edge = if e.reversed { [e.hi, e.lo] } else { [e.lo, e.hi] };
                        return Err(MeshError::InconsistentOrientation {
                            edge,
                            triangles: [e.triangle as usize, f.triangle as usize],
                        });
                    }
                }
                count => {
                    return Err(MeshError::NonManifoldEdge { edge: [e.lo, e.hi], triangle_count: count });
                }
            }
            start = end;
        }
        Ok(())
    }

    /// Checks that the signed volume is positive, i.e. that the triangles face outward.
    /// Meaningful for a closed, consistently oriented mesh ([`Hull::check_closed`]).
    pub fn check_outward(&self) -> Result<(), MeshError> {
        if self.properties.volume > T::zero() {
            Ok(())
        } else {
            Err(MeshError::InwardFacing { signed_volume: self.properties.volume.to_f64() })
        }
    }
}

#[cfg(feature = "alloc")]
impl<T: Real> Hull<'_, T> {
    /// [`Hull::check_closed`] with an allocated scratch buffer.
    pub fn check_closed_alloc(&self) -> Result<(), MeshError> {
        let mut scratch = alloc::vec![MeshEdge::default(); self.edge_scratch_len()];
        self.check_closed(&mut scratch)
    }

    /// Runs every check: closed, consistently oriented, outward.
    pub fn check_watertight_outward(&self) -> Result<(), MeshError> {
        self.check_closed_alloc()?;
        self.check_outward()
    }
}

fn compute_properties<T: Real>(vertices: &[Point3<T>], triangles: &[[u32; 3]]) -> HullProperties<T> {
    let mut lo = vertices[0];
    let mut hi = vertices[0];
    for p in vertices {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    // Reference point at the box centre, so that f32 volumes of hulls far from the body
    // origin keep their precision.
    let origin = nalgebra::center(&lo, &hi);
    let zero = T::zero();
    let mut doubled_area = zero;
    let mut six_volume = zero;
    let mut volume_moment = Vector3::zeros(); // Σ 6 V_tet · (a + b + c − 3 o)
    let mut area_moment = Vector3::zeros(); // Σ 2 A · (a + b + c − 3 o)
    let mut degenerate = 0;
    for tri in triangles {
        let [a, b, c] = tri.map(|k| vertices[k as usize] - origin);
        let cross = (b - a).cross(&(c - a));
        let twice_area = cross.norm();
        let six_tet = a.dot(&b.cross(&c));
        let sum = a + b + c;
        doubled_area += twice_area;
        six_volume += six_tet;
        volume_moment += sum * six_tet;
        area_moment += sum * twice_area;
        let [pa, pb, pc] = tri.map(|k| &vertices[k as usize]);
        if is_degenerate(pa, pb, pc) {
            degenerate += 1;
        }
    }
    let four = T::lit(4.0);
    let three = T::lit(3.0);
    let centroid = if six_volume != zero {
        origin + volume_moment / (four * six_volume)
    } else if doubled_area != zero {
        origin + area_moment / (three * doubled_area)
    } else {
        origin
    };
    HullProperties {
        area: doubled_area / T::lit(2.0),
        volume: six_volume / T::lit(6.0),
        centroid,
        bounds_min: lo,
        bounds_max: hi,
        degenerate_triangles: degenerate,
    }
}

/// An owned hull: the vertex and index storage together with its validated properties.
#[cfg(feature = "alloc")]
#[derive(Clone, Debug)]
pub struct OwnedHull<T: nalgebra::Scalar> {
    vertices: alloc::vec::Vec<Point3<T>>,
    triangles: alloc::vec::Vec<[u32; 3]>,
    properties: HullProperties<T>,
    /// The triangle blocks of [`Hull::with_lanes`], built with the hull.
    lanes: alloc::vec::Vec<TriangleBlock<T>>,
}

#[cfg(feature = "alloc")]
impl<T: Real> OwnedHull<T> {
    /// Takes ownership of the mesh and validates it as [`Hull::new`] does; builds its
    /// triangle blocks ([`Hull::with_lanes`]) too.
    pub fn new(vertices: alloc::vec::Vec<Point3<T>>, triangles: alloc::vec::Vec<[u32; 3]>) -> Result<Self, MeshError> {
        let properties = *Hull::new(&vertices, &triangles)?.properties();
        Ok(Self::with_properties(vertices, triangles, properties))
    }

    fn with_properties(
        vertices: alloc::vec::Vec<Point3<T>>,
        triangles: alloc::vec::Vec<[u32; 3]>,
        properties: HullProperties<T>,
    ) -> Self {
        let mut lanes = alloc::vec![TriangleBlock::empty(); blocks::block_count(triangles.len())];
        blocks::fill_blocks_sorted(&vertices, &triangles, &properties.centroid, &mut lanes);
        Self { vertices, triangles, properties, lanes }
    }

    /// Builds from flat arrays: `positions` as `[x, y, z]` triples, `indices` as triangles.
    pub fn from_arrays(positions: &[[T; 3]], indices: &[[u32; 3]]) -> Result<Self, MeshError> {
        Self::new(positions.iter().map(|p| Point3::from(*p)).collect(), indices.to_vec())
    }

    /// The borrowed view the solver takes.
    #[inline]
    pub fn as_hull(&self) -> Hull<'_, T> {
        Hull {
            vertices: &self.vertices,
            triangles: &self.triangles,
            properties: self.properties,
            lanes: Some(&self.lanes),
        }
    }

    /// The hull with every vertex moved by `offset` (body frame, m): for placing several
    /// hulls on one body, or moving the mesh origin.
    pub fn translated(&self, offset: Vector3<T>) -> Self {
        let vertices: alloc::vec::Vec<_> = self.vertices.iter().map(|p| p + offset).collect();
        let properties = compute_properties(&vertices, &self.triangles);
        Self::with_properties(vertices, self.triangles.clone(), properties)
    }

    /// Joins several hulls into one mesh (for a multi-hull body such as a catamaran).
    pub fn merged(parts: &[&Self]) -> Result<Self, MeshError> {
        let mut vertices = alloc::vec::Vec::new();
        let mut triangles = alloc::vec::Vec::new();
        for part in parts {
            let base =
                u32::try_from(vertices.len()).map_err(|_| MeshError::TooManyVertices { count: vertices.len() })?;
            vertices.extend_from_slice(&part.vertices);
            triangles.extend(part.triangles.iter().map(|t| t.map(|k| k + base)));
        }
        Self::new(vertices, triangles)
    }

    /// The geometry computed at construction.
    #[inline]
    pub fn properties(&self) -> &HullProperties<T> {
        &self.properties
    }

    /// The vertices, body frame, m.
    #[inline]
    pub fn vertices(&self) -> &[Point3<T>] {
        &self.vertices
    }

    /// The triangles.
    #[inline]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }
}
