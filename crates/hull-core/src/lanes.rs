//! The solver's lanes: up to eight submerged pieces in structure-of-arrays form, summed as
//! vector code, and what the hydrodynamic terms read of each lane.

use nalgebra::Vector3;

use crate::Real;
use crate::hydrostatics::PressureSums;

/// How many pieces [`SubmergedLanes`] sums at once: eight `f32` fill two SSE or one AVX
/// register per operation, eight `f64` four or two.
pub(crate) const LANES: usize = 8;

/// The sum of the lanes, in lane order.
#[inline(always)]
pub(crate) fn sum_lanes<T: Real>(lanes: &[T; LANES]) -> T {
    lanes.iter().fold(T::zero(), |acc, &v| acc + v)
}

/// A hull triangle that the surface cuts, as the hydrodynamic terms read it at its last
/// piece: corners relative to the centre of mass and doubled area vector
/// `c = (b − a) × (c − a)` with its norm `|c|` (m, m², m²).
#[derive(Clone, Copy, Debug)]
pub(crate) struct CutTriangle<T: nalgebra::Scalar> {
    pub(crate) corners: [Vector3<T>; 3],
    pub(crate) doubled_area: Vector3<T>,
    pub(crate) doubled_area_norm: T,
}

impl<T: Real> CutTriangle<T> {
    /// From its corners (relative to the centre of mass).
    #[inline(always)]
    pub(crate) fn of_corners(corners: [Vector3<T>; 3]) -> Self {
        let [a, b, c] = corners;
        let doubled_area = (b - a).cross(&(c - a));
        Self { corners, doubled_area, doubled_area_norm: doubled_area.norm() }
    }
}

/// The hull triangles a batch's lanes came from, carried with the batch: read from the
/// blocks, with the area vectors they keep.
pub(crate) type CutTriangles<T> = [CutTriangle<T>; LANES];

/// What a lane of [`SubmergedLanes`] holds besides its geometry.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LaneEntry {
    /// The hull triangle it is (or was cut from).
    pub(crate) triangle: usize,
    /// That triangle's vertex indices.
    pub(crate) vertices: [usize; 3],
    pub(crate) kind: LaneKind,
}

impl LaneEntry {
    pub(crate) const EMPTY: Self = Self { triangle: 0, vertices: [0; 3], kind: LaneKind::Empty };
}

/// Which piece of a cut hull triangle a lane holds (the triangles submerged whole are read
/// from their blocks, not batched).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LaneKind {
    /// A piece of a cut triangle, with another piece of it to come.
    Piece,
    /// The last piece of a cut triangle.
    LastPiece,
    /// Nothing: a lane past a batch's count (zero area, so its terms are zero; no slamming
    /// history).
    Empty,
}

/// The pressure sums of submerged pieces in structure-of-arrays form: the pass gathers the
/// pieces cut from the triangles the surface crosses, up to [`LANES`] at a time, and sums
/// them in one loop the compiler turns into vector code, with one accumulator per lane
/// (which also breaks the chain of dependent additions). The formulas are [`PressureSums::add`]'s; lanes past `len` are zero and add
/// nothing.
#[derive(Clone, Debug)]
pub(crate) struct SubmergedLanes<T> {
    /// Triangles gathered so far.
    pub(crate) len: usize,
    /// Corner coordinates `[a_x, a_y, a_z, b_x, …, c_z]`, one array per coordinate, m.
    corners: [[T; LANES]; 9],
    /// Corner depths `d = −h ≥ 0`, m.
    depths: [[T; LANES]; 3],
    /// Running `S_F` and `S_τ` (see [`PressureSums`]) per lane and component.
    force: [[T; LANES]; 3],
    torque: [[T; LANES]; 3],
    /// Running `Σ |c|` per lane, m² (twice the wetted area).
    doubled_area: [T; LANES],
    /// The last batch's doubled area vectors `c` (x, y, z) and norms `|c|`, by lane.
    pub(crate) area_vectors: [[T; LANES]; 4],
}

impl<T: Real> SubmergedLanes<T> {
    pub(crate) fn new() -> Self {
        let zero = [T::zero(); LANES];
        Self {
            len: 0,
            corners: [zero; 9],
            depths: [zero; 3],
            force: [zero; 3],
            torque: [zero; 3],
            doubled_area: zero,
            area_vectors: [zero; 4],
        }
    }

    /// Adds a piece with corners `p` and depths `d` to the batch (`len < LANES`).
    #[inline(always)]
    pub(crate) fn push(&mut self, p: &[Vector3<T>; 3], d: [T; 3]) {
        let l = self.len % LANES;
        for (corner, point) in p.iter().enumerate() {
            self.corners[3 * corner][l] = point.x;
            self.corners[3 * corner + 1][l] = point.y;
            self.corners[3 * corner + 2][l] = point.z;
        }
        for (depth, value) in self.depths.iter_mut().zip(d) {
            depth[l] = value;
        }
        self.len += 1;
    }

    /// Sums the batch into the lane accumulators, leaves each triangle's `c` and `|c|` in
    /// [`Self::area_vectors`], and empties the batch.
    #[inline(always)]
    pub(crate) fn sum_batch(&mut self) {
        let zero = T::zero();
        for l in self.len..LANES {
            for coordinate in &mut self.corners {
                coordinate[l] = zero;
            }
            for depth in &mut self.depths {
                depth[l] = zero;
            }
        }
        let [ax, ay, az, bx, by, bz, cx, cy, cz] = &self.corners;
        let [d1, d2, d3] = &self.depths;
        let [fx, fy, fz] = &mut self.force;
        let [tx, ty, tz] = &mut self.torque;
        let [nx, ny, nz, norm] = &mut self.area_vectors;
        for l in 0..LANES {
            let (ux, uy, uz) = (bx[l] - ax[l], by[l] - ay[l], bz[l] - az[l]);
            let (vx, vy, vz) = (cx[l] - ax[l], cy[l] - ay[l], cz[l] - az[l]);
            let (px, py, pz) = (uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
            let sum_d = d1[l] + d2[l] + d3[l];
            let (w1, w2, w3) = (sum_d + d1[l], sum_d + d2[l], sum_d + d3[l]);
            let mx = ax[l] * w1 + bx[l] * w2 + cx[l] * w3;
            let my = ay[l] * w1 + by[l] * w2 + cy[l] * w3;
            let mz = az[l] * w1 + bz[l] * w2 + cz[l] * w3;
            fx[l] += px * sum_d;
            fy[l] += py * sum_d;
            fz[l] += pz * sum_d;
            tx[l] += my * pz - mz * py;
            ty[l] += mz * px - mx * pz;
            tz[l] += mx * py - my * px;
            let n = (px * px + py * py + pz * pz).sqrt();
            self.doubled_area[l] += n;
            (nx[l], ny[l], nz[l], norm[l]) = (px, py, pz, n);
        }
        self.len = 0;
    }

    /// The batch's corner coordinates `[a_x, a_y, a_z, b_x, …, c_z]` by lane (zero past the
    /// last triangle once summed).
    #[inline(always)]
    pub(crate) fn corners(&self) -> &[[T; LANES]; 9] {
        &self.corners
    }

    /// The lane sums reduced, in lane order: the pressure sums and `Σ |c|` (twice the
    /// wetted area, m²).
    pub(crate) fn totals(&self) -> (PressureSums<T>, T) {
        let sum = sum_lanes::<T>;
        let [fx, fy, fz] = &self.force;
        let [tx, ty, tz] = &self.torque;
        let pressure =
            PressureSums::from_parts(Vector3::new(sum(fx), sum(fy), sum(fz)), Vector3::new(sum(tx), sum(ty), sum(tz)));
        (pressure, sum(&self.doubled_area))
    }
}
