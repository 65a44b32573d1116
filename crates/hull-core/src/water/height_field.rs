//! A caller-filled height-field grid (the seed paper's WaterController).
//!
//! Nodes sit at `(x₀ + i s, z₀ + j s)` for `i < n_x`, `j < n_z`, spacing `s`; the height of
//! node `(i, j)` is `heights[i · n_z + j]` (x-major, as `numpy.meshgrid(xs, zs,
//! indexing="ij")` lays it out). Each square cell is two triangles split along its
//! `(0,0)–(1,1)` diagonal; their plane equations `η = c₀ + c_u u + c_v v` in the cell's local
//! coordinates `u, v ∈ [0, 1]` are computed once per update ([`HeightField::update_planes`]),
//! so a query finds the cell, picks the triangle (`u ≥ v` or not) and evaluates one plane.
//! The surface is continuous and exact at the nodes.
//!
//! The grid follows the body: [`HeightField::follow`] re-centres it on a point (snapping the
//! origin to a multiple of the spacing, so that the nodes stay on a fixed world lattice and
//! the sampled surface does not swim as the body moves) and refills it from another surface.
//!
//! A query outside the grid is an error ([`EdgePolicy::Error`], the default) or, with
//! [`EdgePolicy::Clamp`], takes the height at the nearest point of the grid's edge. It is
//! never a silent zero.
//!
//! **Water velocity.** A grid made with [`HeightField::with_velocity`] (or
//! `allocate_with_velocity`) also holds a velocity per node (m/s, world frame), interpolated
//! on the same triangles as the heights, which every relative-velocity term (drag, slamming,
//! damping) uses: a swell from an FFT ocean or a game's wave system then moves the water the
//! hull meets, not only its surface. The grid knows no wavelength to decay the velocity with,
//! so a point under water gets the velocity of the surface above it. Without it the water
//! under the grid is still. Grids carry the surface-following pressure (they know heights,
//! not wave components).
//!
//! **Moving and refilling** between steps costs only what is written: [`HeightField::set_origin`]
//! moves it, [`HeightField::heights_mut`] and [`HeightField::velocities_mut`] refill it in
//! place and [`HeightField::update_planes`] recomputes the planes (one pass over the cells);
//! [`HeightField::follow`] does all of it from another surface.

use nalgebra::{Point3, Vector3};

use super::{QUERY_LANES, WaterSurface, require};
use crate::Real;
use crate::error::WaterError;

/// What a query outside the grid does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EdgePolicy {
    /// Return [`WaterError::OutsideHeightField`].
    #[default]
    Error,
    /// Use the nearest point on the grid's edge.
    Clamp,
}

/// A regular grid of water heights with per-cell plane equations.
///
/// `S` is the storage: [`HeightField::storage_len`] scalars (an array, a `&mut [T]`, or with
/// `alloc` a `Vec`), holding the node heights followed by six plane coefficients per cell.
#[derive(Clone, Debug, PartialEq)]
pub struct HeightField<T, S> {
    nx: usize,
    nz: usize,
    origin: [T; 2],
    spacing: T,
    /// `1 / spacing`: queries multiply instead of dividing.
    inverse_spacing: T,
    edge: EdgePolicy,
    /// [`WaterSurface::elevation_bounds`] of the planes, from the node heights at the last
    /// [`HeightField::update_planes`] (`None` if one of them was not finite).
    bounds: Option<(T, T)>,
    /// Whether the storage holds a velocity per node after the planes.
    velocity: bool,
    storage: S,
}

impl<T: Real, S: AsRef<[T]> + AsMut<[T]>> HeightField<T, S> {
    /// Scalars of storage an `nx × nz` grid needs: `nx·nz` heights and `6 (nx−1)(nz−1)` plane
    /// coefficients.
    /// Saturates at `usize::MAX` for grids too large to store.
    pub const fn storage_len(nx: usize, nz: usize) -> usize {
        let cells = nx.saturating_sub(1).saturating_mul(nz.saturating_sub(1));
        nx.saturating_mul(nz).saturating_add(cells.saturating_mul(6))
    }

    /// Scalars of storage an `nx × nz` grid with a velocity per node needs:
    /// [`Self::storage_len`] and `3 nx nz` velocity components.
    pub const fn storage_len_with_velocity(nx: usize, nz: usize) -> usize {
        Self::storage_len(nx, nz).saturating_add(nx.saturating_mul(nz).saturating_mul(3))
    }

    /// A grid as [`HeightField::new`] with a velocity per node (m/s, world frame), stored
    /// after the planes: `storage` needs [`Self::storage_len_with_velocity`] scalars, the
    /// velocities at `storage[storage_len(nx, nz)..]`, three per node, x-major
    /// ([`HeightField::velocities`]). Errors as `new`, and when a velocity is not finite.
    pub fn with_velocity(nx: usize, nz: usize, origin: [T; 2], spacing: T, storage: S) -> Result<Self, WaterError> {
        Self::build(nx, nz, origin, spacing, storage, true)
    }

    /// A grid of `nx × nz` nodes (at least 2 × 2) with `origin = (x₀, z₀)` (m) and `spacing`
    /// (m), over `storage` whose first `nx·nz` entries are the node heights (m). Computes
    /// the plane equations.
    ///
    /// Errors ([`WaterError::InvalidParameter`]) on fewer nodes, a spacing that is not finite
    /// and positive or so small that `1/spacing` overflows (queries multiply by it), a
    /// non-finite origin, a node height that is not finite; [`WaterError::BufferTooSmall`]
    /// when `storage` is shorter than [`Self::storage_len`].
    pub fn new(nx: usize, nz: usize, origin: [T; 2], spacing: T, storage: S) -> Result<Self, WaterError> {
        Self::build(nx, nz, origin, spacing, storage, false)
    }

    /// [`HeightField::new`] or, with `velocity`, [`HeightField::with_velocity`]: the checks,
    /// then the planes once.
    fn build(nx: usize, nz: usize, origin: [T; 2], spacing: T, storage: S, velocity: bool) -> Result<Self, WaterError> {
        require(nx >= 2 && nz >= 2, "shape", "the grid needs at least 2 × 2 nodes")?;
        require(spacing.is_finite() && spacing > T::zero(), "spacing", "must be finite and positive")?;
        require(origin[0].is_finite() && origin[1].is_finite(), "origin", "must be finite")?;
        let needed = if velocity { Self::storage_len_with_velocity(nx, nz) } else { Self::storage_len(nx, nz) };
        let got = storage.as_ref().len();
        if got < needed {
            return Err(WaterError::BufferTooSmall { needed, got });
        }
        let inverse_spacing = T::one() / spacing;
        require(inverse_spacing.is_finite(), "spacing", "too small: its inverse overflows")?;
        let mut field =
            Self { nx, nz, origin, spacing, inverse_spacing, edge: EdgePolicy::Error, bounds: None, velocity, storage };
        field.update_planes()?;
        Ok(field)
    }

    /// Sets what a query outside the grid does.
    pub fn with_edge_policy(mut self, edge: EdgePolicy) -> Self {
        self.edge = edge;
        self
    }

    /// Node counts `(n_x, n_z)`.
    pub fn shape(&self) -> (usize, usize) {
        (self.nx, self.nz)
    }

    /// The origin `(x₀, z₀)`, m.
    pub fn origin(&self) -> [T; 2] {
        self.origin
    }

    /// The spacing, m.
    pub fn spacing(&self) -> T {
        self.spacing
    }

    /// The node heights, x-major (`heights[i · n_z + j]`), m.
    pub fn heights(&self) -> &[T] {
        &self.storage.as_ref()[..self.nx * self.nz]
    }

    /// The node heights for editing; call [`HeightField::update_planes`] afterwards.
    pub fn heights_mut(&mut self) -> &mut [T] {
        let n = self.nx * self.nz;
        &mut self.storage.as_mut()[..n]
    }

    /// The node velocities for editing (see [`HeightField::velocities`]); call
    /// [`HeightField::update_planes`] afterwards, which checks them.
    pub fn velocities_mut(&mut self) -> Option<&mut [T]> {
        let start = Self::storage_len(self.nx, self.nz);
        let n = 3 * self.nx * self.nz;
        self.velocity.then(|| &mut self.storage.as_mut()[start..start + n])
    }

    /// Moves the grid (m); call [`HeightField::fill`] or edit the heights afterwards.
    pub fn set_origin(&mut self, origin: [T; 2]) -> Result<(), WaterError> {
        require(origin[0].is_finite() && origin[1].is_finite(), "origin", "must be finite")?;
        self.origin = origin;
        Ok(())
    }

    /// Recomputes the cells' plane equations from the node heights. Errors if a height is
    /// not finite (or so large, beyond `T::MAX / 8`, that interpolating could overflow); the planes are updated all the same, so that a query near that node
    /// answers NaN (which the solver reports) rather than a stale height.
    pub fn update_planes(&mut self) -> Result<(), WaterError> {
        let (nx, nz) = (self.nx, self.nz);
        let (heights, planes) = self.storage.as_mut().split_at_mut(nx * nz);
        for i in 0..nx - 1 {
            for j in 0..nz - 1 {
                let h00 = heights[i * nz + j];
                let h10 = heights[(i + 1) * nz + j];
                let h01 = heights[i * nz + j + 1];
                let h11 = heights[(i + 1) * nz + j + 1];
                let cell = 6 * (i * (nz - 1) + j);
                // Lower triangle (u ≥ v): corners 00, 10, 11.
                planes[cell..cell + 3].copy_from_slice(&[h00, h10 - h00, h11 - h10]);
                // Upper triangle (u < v): corners 00, 11, 01.
                planes[cell + 3..cell + 6].copy_from_slice(&[h00, h11 - h01, h01 - h00]);
            }
        }
        // |η| ≤ 5 max|h| inside a cell (h₀₀ plus two differences of at most 2 max|h|), so this
        // bound keeps every interpolated elevation finite.
        let limit = T::max_value().unwrap_or(T::one()) / T::lit(8.0);
        let valid = heights.iter().all(|h| h.is_finite() && h.abs() <= limit);
        // Each plane is a convex combination of its cell's three corners (weights 1 − u,
        // u − v, v for u ≥ v, and alike above the diagonal), so the nodes bound it; its
        // five rounded operations act on numbers up to 2 max|h|.
        self.bounds = valid.then(|| {
            let (lo, hi) = heights.iter().fold((heights[0], heights[0]), |(lo, hi), &h| (lo.min(h), hi.max(h)));
            super::widen_for_rounding(lo, hi, T::lit(2.0) * lo.abs().max(hi.abs()), 5)
        });
        require(valid, "heights", "every node height must be finite (and below an eighth of the scalar's maximum)")?;
        if let Some(velocities) = self.velocities() {
            // Interpolated like the heights: the same bound keeps them finite.
            let valid = velocities.iter().all(|u| u.is_finite() && u.abs() <= limit);
            require(
                valid,
                "velocities",
                "every node velocity must be finite (and below an eighth of the scalar's maximum)",
            )?;
        }
        Ok(())
    }

    /// Sets every node height to `height(x, z)` and updates the planes.
    pub fn fill(&mut self, mut height: impl FnMut(T, T) -> T) -> Result<(), WaterError> {
        let nodes = self.nodes();
        let heights = self.heights_mut();
        for (node, x, z) in nodes {
            heights[node] = height(x, z);
        }
        self.update_planes()
    }

    /// Every node as `(index, x, z)` (world, m), x-major: what the fills walk.
    fn nodes(&self) -> impl Iterator<Item = (usize, T, T)> + use<T, S> {
        let (nz, [x0, z0], s) = (self.nz, self.origin, self.spacing);
        (0..self.nx * nz).map(move |node| {
            let (i, j) = (node / nz, node % nz);
            (node, x0 + s * T::lit(i as f64), z0 + s * T::lit(j as f64))
        })
    }

    /// Re-centres the grid on world `(x, z)` (origin snapped to a multiple of the spacing)
    /// and refills it by sampling `source` at time `time`: the per-step update of a grid
    /// that follows a body.
    pub fn follow<W: WaterSurface<T> + ?Sized>(&mut self, x: T, z: T, source: &W, time: T) -> Result<(), WaterError> {
        require(x.is_finite() && z.is_finite(), "centre", "must be finite")?;
        let half_x = self.spacing * T::lit((self.nx - 1) as f64) * T::lit(0.5);
        let half_z = self.spacing * T::lit((self.nz - 1) as f64) * T::lit(0.5);
        let snap = |v: T| (v / self.spacing).round() * self.spacing;
        self.origin = [snap(x - half_x), snap(z - half_z)];
        let mut error = None;
        let nodes = self.nodes();
        let n = self.nx * self.nz;
        let (heights, rest) = self.storage.as_mut().split_at_mut(n);
        let start = Self::storage_len(self.nx, self.nz) - n;
        let mut velocities = self.velocity.then(|| &mut rest[start..start + 3 * n]);
        for (node, px, pz) in nodes {
            heights[node] = match source.elevation(px, pz, time) {
                Ok(h) => h,
                Err(e) => {
                    error.get_or_insert(e);
                    T::zero()
                }
            };
            if let Some(v) = velocities.as_mut() {
                // The velocity of the water at the surface point.
                let u = source.velocity(&Point3::new(px, heights[node], pz), time);
                v[3 * node..3 * node + 3].copy_from_slice(&[u.x, u.y, u.z]);
            }
        }
        self.update_planes()?;
        error.map_or(Ok(()), Err)
    }

    /// Sets every node velocity to `velocity(x, z)` (m/s) and updates the planes; an error
    /// for a grid without velocities.
    pub fn fill_velocity(&mut self, mut velocity: impl FnMut(T, T) -> Vector3<T>) -> Result<(), WaterError> {
        let nodes = self.nodes();
        let Some(v) = self.velocities_mut() else {
            return Err(WaterError::InvalidParameter {
                name: "velocities",
                reason: "this grid holds no velocities: build it with HeightField::with_velocity",
            });
        };
        for (node, x, z) in nodes {
            let u = velocity(x, z);
            v[3 * node..3 * node + 3].copy_from_slice(&[u.x, u.y, u.z]);
        }
        self.update_planes()
    }
}

impl<T: Real, S: AsRef<[T]>> HeightField<T, S> {
    /// Whether the grid holds a water velocity per node ([`HeightField::with_velocity`]).
    pub fn has_velocity(&self) -> bool {
        self.velocity
    }

    /// The node velocities (m/s, world frame), three per node in the heights' order
    /// (`velocities[3 (i · n_z + j) + c]`); `None` for a grid without them.
    pub fn velocities(&self) -> Option<&[T]> {
        let cells = (self.nx - 1) * (self.nz - 1);
        let start = self.nx * self.nz + 6 * cells;
        self.velocity.then(|| &self.storage.as_ref()[start..start + 3 * self.nx * self.nz])
    }

    /// The grid's constants, read once per batch of queries.
    #[inline(always)]
    fn lookup(&self) -> GridLookup<'_, T> {
        GridLookup {
            origin: self.origin,
            inverse_spacing: self.inverse_spacing,
            max_u: T::lit((self.nx - 1) as f64),
            max_v: T::lit((self.nz - 1) as f64),
            last_i: self.nx as i64 - 2,
            last_j: self.nz as i64 - 2,
            row: self.nz - 1,
            clamp: self.edge == EdgePolicy::Clamp,
            planes: &self.storage.as_ref()[self.nx * self.nz..],
            // Node and plane numbers below 2²³, exact in the floats of the batched query:
            // grids up to about 2 000 × 2 000 nodes; a larger one takes the per-point query.
            lanes_fit: self.nx <= LARGEST_LANE_GRID
                && self.nz <= LARGEST_LANE_GRID
                && (self.nx - 1).saturating_mul(self.nz - 1) < LARGEST_LANE_GRID / 2,
        }
    }

    #[inline(always)]
    fn query(&self, x: T, z: T) -> Result<T, WaterError> {
        self.lookup().query(x, z)
    }

    /// The node velocities interpolated at `(x, z)` on the heights' triangles, clamped to the
    /// grid's edge (a point outside has already failed the elevation query, or clamps);
    /// zero for a grid without velocities or a non-finite point.
    fn interpolated_velocity(&self, x: T, z: T) -> Vector3<T> {
        let Some(v) = self.velocities() else { return Vector3::zeros() };
        if !(x.is_finite() && z.is_finite()) {
            return Vector3::zeros();
        }
        let (max_u, max_v) = (T::lit((self.nx - 1) as f64), T::lit((self.nz - 1) as f64));
        let fx = ((x - self.origin[0]) * self.inverse_spacing).max(T::zero()).min(max_u);
        let fz = ((z - self.origin[1]) * self.inverse_spacing).max(T::zero()).min(max_v);
        let i = (fx.to_f64() as usize).min(self.nx - 2);
        let j = (fz.to_f64() as usize).min(self.nz - 2);
        let (u, w) = (fx - T::lit(i as f64), fz - T::lit(j as f64));
        let node = |a: usize, b: usize| {
            let k = 3 * (a * self.nz + b);
            Vector3::new(v[k], v[k + 1], v[k + 2])
        };
        let (v00, v10, v01, v11) = (node(i, j), node(i + 1, j), node(i, j + 1), node(i + 1, j + 1));
        // The triangles of the heights' planes: corners 00, 10, 11 for u ≥ v, else 00, 11, 01.
        if u >= w { v00 + (v10 - v00) * u + (v11 - v10) * w } else { v00 + (v11 - v01) * u + (v01 - v00) * w }
    }
}

/// A height field's query constants and plane coefficients, hoisted out of the per-point
/// loop of [`WaterSurface::elevations`].
struct GridLookup<'a, T> {
    origin: [T; 2],
    inverse_spacing: T,
    max_u: T,
    max_v: T,
    last_i: i64,
    last_j: i64,
    row: usize,
    clamp: bool,
    planes: &'a [T],
    /// Whether [`GridLookup::query_lanes`] may serve this grid: node and plane numbers below
    /// `2²³`, where its floats hold them exactly (grids up to about 2 000 × 2 000 nodes).
    lanes_fit: bool,
}

/// The bound on node and plane numbers of the batched query: its floor needs values below
/// `2²³`.
const LARGEST_LANE_GRID: usize = 1 << 23;

impl<T: Real> GridLookup<'_, T> {
    #[inline(always)]
    fn query(&self, x: T, z: T) -> Result<T, WaterError> {
        if !(x.is_finite() && z.is_finite()) {
            return Err(WaterError::NonFiniteQuery);
        }
        let mut fx = (x - self.origin[0]) * self.inverse_spacing;
        let mut fz = (z - self.origin[1]) * self.inverse_spacing;
        let inside = fx >= T::zero() && fx <= self.max_u && fz >= T::zero() && fz <= self.max_v;
        if !inside {
            if !self.clamp {
                return Err(WaterError::OutsideHeightField { x: x.to_f64(), z: z.to_f64() });
            }
            fx = fx.max(T::zero()).min(self.max_u);
            fz = fz.max(T::zero()).min(self.max_v);
        }
        // The last row of nodes belongs to the last cell (u or v = 1 there). `fx, fz ≥ 0`
        // here, so truncation is the floor (`floor` itself is a libm call on baseline x86-64,
        // which has no `roundss`), and `i64` converts in one instruction each way where
        // `usize` takes a dozen.
        let i = (fx.to_f64() as i64).min(self.last_i);
        let j = (fz.to_f64() as i64).min(self.last_j);
        let u = fx - T::lit(i as f64);
        let v = fz - T::lit(j as f64);
        let cell = 6 * (i as usize * self.row + j as usize) + if u >= v { 0 } else { 3 };
        let c = &self.planes[cell..cell + 3];
        Ok(c[0] + c[1] * u + c[2] * v)
    }

    /// [`GridLookup::query`] of eight points at once, in lanes: `false` (with `out`
    /// unspecified) when one of them is not inside the grid or not finite, for the caller to
    /// ask each point alone (which reports the error or clamps).
    ///
    /// The same arithmetic as the per-point query, so the same heights to the bit: the cell
    /// and the position in it by lane (the floor by [`Real::floor_to_i32_in_range`] and the
    /// plane's number in floats, which vectorise where a float-to-integer conversion and an
    /// integer multiplication do not on baseline x86-64), the three plane coefficients
    /// gathered per lane, the plane evaluated by lane.
    #[inline(always)]
    fn query_lanes(&self, x: &[T; QUERY_LANES], z: &[T; QUERY_LANES], out: &mut [T; QUERY_LANES]) -> bool {
        let zero = T::zero();
        let (mut fx, mut fz) = ([zero; QUERY_LANES], [zero; QUERY_LANES]);
        let mut inside = true;
        for l in 0..QUERY_LANES {
            fx[l] = (x[l] - self.origin[0]) * self.inverse_spacing;
            fz[l] = (z[l] - self.origin[1]) * self.inverse_spacing;
            // `&`, not `&&`: no branch per comparison. NaN compares false, so a non-finite
            // point is not inside.
            inside &= (fx[l] >= zero) & (fx[l] <= self.max_u) & (fz[l] >= zero) & (fz[l] <= self.max_v);
        }
        if !inside {
            return false;
        }
        let (last_i, last_j) = (self.last_i as i32, self.last_j as i32);
        let (row, two) = (T::of_i32(self.row as i32), T::lit(2.0));
        let (mut u, mut v, mut slot) = ([zero; QUERY_LANES], [zero; QUERY_LANES], [0i32; QUERY_LANES]);
        for l in 0..QUERY_LANES {
            // 0 ≤ fx ≤ n_x − 1 < 2²³ here (checked above and by `lanes_fit`).
            let i = fx[l].floor_to_i32_in_range().min(last_i);
            let j = fz[l].floor_to_i32_in_range().min(last_j);
            let (i, j) = (T::of_i32(i), T::of_i32(j));
            u[l] = fx[l] - i;
            v[l] = fz[l] - j;
            // The plane's number among the cells' triangles, 2 (i row + j) + (upper): in
            // floats, exact below 2²³ (`lanes_fit`), which vectorise where an `i32`
            // multiplication does not on baseline x86-64.
            let upper = if u[l] >= v[l] { zero } else { T::one() };
            slot[l] = ((i * row + j) * two + upper).floor_to_i32_in_range();
        }
        let (planes, _) = self.planes.as_chunks::<3>();
        let mut c = [[zero; QUERY_LANES]; 3];
        for l in 0..QUERY_LANES {
            let plane = &planes[slot[l] as usize];
            (c[0][l], c[1][l], c[2][l]) = (plane[0], plane[1], plane[2]);
        }
        for l in 0..QUERY_LANES {
            out[l] = c[0][l] + c[1][l] * u[l] + c[2][l] * v[l];
        }
        true
    }

    /// Eight points: in lanes when the grid allows it and they are all inside, otherwise one
    /// by one (the error or the clamp of [`GridLookup::query`]).
    #[inline(always)]
    fn query_eight(
        &self,
        x: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        out: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        if !(self.lanes_fit && self.query_lanes(x, z, out)) {
            for l in 0..QUERY_LANES {
                out[l] = self.query(x[l], z[l])?;
            }
        }
        Ok(())
    }
}

impl<T: Real, S: AsRef<[T]>> WaterSurface<T> for HeightField<T, S> {
    #[inline]
    fn elevation(&self, x: T, z: T, _time: T) -> Result<T, WaterError> {
        self.query(x, z)
    }

    fn elevations(&self, points: &[Point3<T>], _time: T, out: &mut [T]) -> Result<(), WaterError> {
        if out.len() < points.len() {
            return Err(WaterError::BufferTooSmall { needed: points.len(), got: out.len() });
        }
        let lookup = self.lookup();
        let out = &mut out[..points.len()];
        let (point_chunks, rest_points) = points.as_chunks::<QUERY_LANES>();
        let (out_chunks, rest_out) = out.as_chunks_mut::<QUERY_LANES>();
        for (chunk, etas) in point_chunks.iter().zip(out_chunks.iter_mut()) {
            lookup.query_eight(&chunk.map(|p| p.x), &chunk.map(|p| p.z), etas)?;
        }
        for (p, eta) in rest_points.iter().zip(rest_out.iter_mut()) {
            *eta = lookup.query(p.x, p.z)?;
        }
        Ok(())
    }

    #[inline]
    fn elevation_lanes(
        &self,
        x: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        _time: T,
        out: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        self.lookup().query_eight(x, z, out)
    }

    /// The interpolated node velocity ([`HeightField::with_velocity`]) at every depth; zero
    /// for a grid without velocities.
    #[inline]
    fn velocity(&self, point: &Point3<T>, _time: T) -> Vector3<T> {
        self.interpolated_velocity(point.x, point.z)
    }

    /// Without velocities the grid is still water under a moving surface (`Some(0)`: the
    /// solver skips the per-vertex query); with them, `None`.
    #[inline]
    fn uniform_velocity(&self) -> Option<Vector3<T>> {
        (!self.velocity).then(Vector3::zeros)
    }

    /// The lowest and highest node heights at the last [`HeightField::update_planes`]
    /// (widened for rounding): the planes interpolate between them, and a clamped query
    /// takes the edge's.
    #[inline]
    fn elevation_bounds(&self) -> Option<(T, T)> {
        self.bounds
    }
}

#[cfg(feature = "alloc")]
impl<T: Real> HeightField<T, alloc::vec::Vec<T>> {
    /// A grid with its own storage, every node at `level` (m).
    pub fn allocate(nx: usize, nz: usize, origin: [T; 2], spacing: T, level: T) -> Result<Self, WaterError> {
        require(nx >= 2 && nz >= 2, "shape", "the grid needs at least 2 × 2 nodes")?;
        require(Self::storage_len(nx, nz) < usize::MAX / 2, "shape", "grid too large to store")?;
        Self::new(nx, nz, origin, spacing, alloc::vec![level; Self::storage_len(nx, nz)])
    }

    /// A grid with its own storage and a velocity per node ([`HeightField::with_velocity`]):
    /// every node at `level` (m), the water at rest.
    pub fn allocate_with_velocity(
        nx: usize,
        nz: usize,
        origin: [T; 2],
        spacing: T,
        level: T,
    ) -> Result<Self, WaterError> {
        require(nx >= 2 && nz >= 2, "shape", "the grid needs at least 2 × 2 nodes")?;
        let len = Self::storage_len_with_velocity(nx, nz);
        require(len < usize::MAX / 2, "shape", "grid too large to store")?;
        let mut storage = alloc::vec![level; len];
        storage[Self::storage_len(nx, nz)..].fill(T::zero());
        Self::with_velocity(nx, nz, origin, spacing, storage)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planes_reproduce_a_linear_surface_exactly_and_nodes_exactly() {
        let mut grid = HeightField::<f64, _>::allocate(5, 4, [-2.0, -1.5], 1.0, 0.0).unwrap();
        grid.fill(|x, z| 0.25 * x - 0.5 * z + 1.0).unwrap();
        for &(x, z) in &[(-2.0, -1.5), (0.3, 0.7), (1.99, 1.5), (2.0, 1.5), (-1.2, 0.9)] {
            let eta = grid.elevation(x, z, 0.0).unwrap();
            assert!((eta - (0.25 * x - 0.5 * z + 1.0)).abs() < 1e-12, "({x}, {z}): {eta}");
        }
    }

    #[test]
    fn outside_is_an_error_or_a_clamp_never_zero() {
        let mut grid = HeightField::<f64, _>::allocate(3, 3, [0.0, 0.0], 1.0, 0.0).unwrap();
        grid.fill(|x, _| 1.0 + x).unwrap();
        assert!(matches!(grid.elevation(2.5, 1.0, 0.0), Err(WaterError::OutsideHeightField { .. })));
        let grid = grid.with_edge_policy(EdgePolicy::Clamp);
        assert_eq!(grid.elevation(2.5, 1.0, 0.0).unwrap(), 3.0);
        assert_eq!(grid.elevation(-7.0, 9.0, 0.0).unwrap(), 1.0);
    }

    #[test]
    fn too_small_storage_names_the_size() {
        let storage = [0.0f32; 10];
        let err = HeightField::new(3, 3, [0.0, 0.0], 1.0, storage).unwrap_err();
        assert_eq!(err, WaterError::BufferTooSmall { needed: 9 + 24, got: 10 });
    }
}
