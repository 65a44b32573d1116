//! Where the step writes its pieces: the submerged triangles and the waterline segments.
//!
//! The step ([`compute`](crate::compute)) makes one pass over the hull, and the pieces are
//! an output of that pass that the caller opts into, in the manner of lyon's geometry
//! builders: it hands them to a [`PieceSink`]. `()` takes none, and the pass then builds
//! none (the fast path: forces, wetted area and waterline length only); [`PieceBuffers`]
//! keeps them in caller-owned slices; a user's own sink can write them straight into a
//! vertex buffer.
//!
//! The pass finds the pieces in two kinds:
//!
//! - hull triangles submerged whole, up to eight at a time, as the pass holds them: a
//!   block's lanes in the body frame ([`WholeTriangles`]). [`PieceBuffers`] keeps only the
//!   block's index, its lane mask and the corner heights ([`PieceBlock`]), and reads the
//!   corners back from the hull's block, turned to the world, when they are read; the
//!   default [`PieceSink::whole`] turns each to the world and hands it to
//!   [`PieceSink::submerged`];
//! - the pieces cut from the triangles the surface crosses, one by one, in the body frame
//!   ([`PieceSink::cut`]; the default turns each to the world and hands it to
//!   [`PieceSink::submerged`]), and their waterline segments in the world orientation.
//!
//! Every piece carries its hull triangle's index ([`SubmergedTriangle::source`],
//! [`WaterlineSegment::source`]); read back, corners are relative to the centre of mass in
//! the world orientation (add the centre of mass for world positions).

use nalgebra::{Matrix3, Vector3};

use crate::Real;
use crate::blocks::TriangleBlock;
use crate::clip::{SubmergedTriangle, WaterlineSegment, check_len};
use crate::error::{BufferKind, StepError};
use crate::hull::Hull;
use crate::hydrostatics::{Displacement, DisplacementSums};
use crate::lanes::LANES;

/// The body frame of a step, as the pieces need it: the rotation `R` (body → world) and
/// `offset = O − G`, from the centre of mass to the hull's centroid `O` (body frame, m), the
/// origin of the hull's blocks. A body-frame point `x` relative to `O` is, relative to the
/// centre of mass in the world orientation, `R (x + offset)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PieceFrame<T: nalgebra::Scalar> {
    /// Body → world rotation.
    pub rotation: Matrix3<T>,
    /// `O − G`, body frame, m.
    pub offset: Vector3<T>,
}

impl<T: Real> PieceFrame<T> {
    /// The identity: no rotation, no offset.
    pub fn identity() -> Self {
        Self { rotation: Matrix3::identity(), offset: Vector3::zeros() }
    }

    /// `R (x + offset)`: a body-frame point relative to `O`, relative to the centre of mass
    /// in the world orientation.
    #[inline(always)]
    pub fn to_world(&self, x: &Vector3<T>) -> Vector3<T> {
        self.rotation * (x + self.offset)
    }

    /// A piece in the body frame relative to the centre of mass, turned to the world
    /// orientation (`R p`).
    #[inline(always)]
    fn turn(&self, piece: &SubmergedTriangle<T>) -> SubmergedTriangle<T> {
        SubmergedTriangle { points: piece.points.map(|p| self.rotation * p), ..*piece }
    }
}

/// Up to [`PieceBlock::LANES`] hull triangles submerged whole, as the pass holds them: a
/// block's lanes in the body frame, relative to the hull's centroid, with their corner
/// depths and the lanes that count.
#[derive(Clone, Copy, Debug)]
pub struct WholeTriangles<'a, T: nalgebra::Scalar> {
    /// The hull block they are in.
    block: u32,
    corners: &'a [[T; LANES]; 9],
    heights: CornerHeights<'a, T>,
    sources: &'a [u32; LANES],
    /// One for the lanes that hold a triangle, zero for the others.
    mask: &'a [T; LANES],
    frame: &'a PieceFrame<T>,
}

/// The corner heights `h = −d` (m) of a batch of triangles submerged whole.
#[derive(Clone, Copy, Debug)]
pub(crate) enum CornerHeights<'a, T: nalgebra::Scalar> {
    /// By corner and lane.
    Lanes(&'a [[T; LANES]; 3]),
    /// Still water: `h = h₀ + k · x` at the corners `x` (body frame, relative to the
    /// hull's centroid), `[k_x, k_y, k_z, h₀]`.
    Plane([T; 4]),
}

impl<'a, T: Real> WholeTriangles<'a, T> {
    #[inline(always)]
    pub(crate) fn new(
        block: usize,
        corners: &'a [[T; LANES]; 9],
        heights: CornerHeights<'a, T>,
        sources: &'a [u32; LANES],
        mask: &'a [T; LANES],
        frame: &'a PieceFrame<T>,
    ) -> Self {
        Self { block: block as u32, corners, heights, sources, mask, frame }
    }

    /// The index of the hull's block they are in ([`Hull::lanes`]).
    #[inline]
    pub fn block(&self) -> usize {
        self.block as usize
    }

    /// How many triangles.
    #[inline]
    pub fn len(&self) -> usize {
        self.mask.iter().filter(|&&m| m != T::zero()).count()
    }

    /// Whether there are none.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The triangles, turned to the world orientation relative to the centre of mass.
    pub fn iter(&self) -> impl Iterator<Item = SubmergedTriangle<T>> + '_ {
        let mut kept = PieceBlock::empty();
        kept.fill(self);
        let pieces = kept.pieces(self.corners, self.sources, self.frame);
        (0..LANES).filter(move |&l| kept.holds(l)).map(move |l| pieces[l])
    }
}

/// What the step hands its pieces to.
///
/// [`PieceSink::begin`] is called once per step before anything is handed over (to check
/// capacity and forget the last step's pieces); then, during the pass, one call per batch
/// of triangles submerged whole, per cut piece and per waterline segment. A hull of `T`
/// triangles gives at most [`Hull::submerged_capacity`] (`2 T`) submerged triangles and
/// [`Hull::waterline_capacity`] (`T`) segments.
pub trait PieceSink<T: Real> {
    /// Whether the pass builds pieces for this sink at all. `false` only for sinks that take
    /// nothing (`()`): the pass then skips building them, and the step runs at the speed of
    /// the forces alone.
    const TAKES_PIECES: bool = true;

    /// Called once before the pass with the hull and the step's body frame. An error stops
    /// the step before anything is written (the default accepts every hull).
    #[inline]
    fn begin(&mut self, hull: &Hull<'_, T>, frame: &PieceFrame<T>) -> Result<(), StepError> {
        let _ = (hull, frame);
        Ok(())
    }

    /// Hull triangles submerged whole (up to eight). The default hands each, turned to the
    /// world, to [`PieceSink::submerged`].
    #[inline]
    fn whole(&mut self, triangles: WholeTriangles<'_, T>) {
        for piece in triangles.iter() {
            self.submerged(piece);
        }
    }

    /// A piece cut from a triangle the surface crosses, as the pass has it: in the body
    /// frame, relative to the centre of mass. The default turns it to the world
    /// (`R p`, [`PieceFrame::rotation`]) and hands it to [`PieceSink::submerged`].
    #[inline]
    fn cut(&mut self, piece: SubmergedTriangle<T>, frame: &PieceFrame<T>) {
        let points = piece.points.map(|p| frame.rotation * p);
        self.submerged(SubmergedTriangle { points, ..piece });
    }

    /// One submerged triangle in the world orientation, relative to the centre of mass (a
    /// cut piece or a triangle submerged whole, through the defaults of [`PieceSink::cut`]
    /// and [`PieceSink::whole`]).
    fn submerged(&mut self, piece: SubmergedTriangle<T>);

    /// One waterline segment, world orientation, relative to the centre of mass.
    fn waterline(&mut self, segment: WaterlineSegment<T>);
}

/// No pieces: the step computes the forces, the wetted area and the waterline length only.
impl<T: Real> PieceSink<T> for () {
    const TAKES_PIECES: bool = false;
    #[inline(always)]
    fn whole(&mut self, _triangles: WholeTriangles<'_, T>) {}
    #[inline(always)]
    fn cut(&mut self, _piece: SubmergedTriangle<T>, _frame: &PieceFrame<T>) {}
    #[inline(always)]
    fn submerged(&mut self, _piece: SubmergedTriangle<T>) {}
    #[inline(always)]
    fn waterline(&mut self, _segment: WaterlineSegment<T>) {}
}

/// A sink that forwards to another: so that `&mut sink` can be passed where a sink is taken.
impl<T: Real, S: PieceSink<T>> PieceSink<T> for &mut S {
    const TAKES_PIECES: bool = S::TAKES_PIECES;
    #[inline(always)]
    fn begin(&mut self, hull: &Hull<'_, T>, frame: &PieceFrame<T>) -> Result<(), StepError> {
        (**self).begin(hull, frame)
    }
    #[inline(always)]
    fn whole(&mut self, triangles: WholeTriangles<'_, T>) {
        (**self).whole(triangles);
    }
    #[inline(always)]
    fn cut(&mut self, piece: SubmergedTriangle<T>, frame: &PieceFrame<T>) {
        (**self).cut(piece, frame);
    }
    #[inline(always)]
    fn submerged(&mut self, piece: SubmergedTriangle<T>) {
        (**self).submerged(piece);
    }
    #[inline(always)]
    fn waterline(&mut self, segment: WaterlineSegment<T>) {
        (**self).waterline(segment);
    }
}

/// Up to eight hull triangles submerged whole, as [`PieceBuffers`] keeps them: which block
/// of the hull they are in, which of its lanes, and their corner heights (or, in still
/// water, the plane that gives them). The corners are read from the hull's block when the
/// pieces are read, so that keeping the pieces costs the pass no copy of them. A hull needs
/// [`Hull::block_count`] of these.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PieceBlock<T> {
    /// Corner heights `h = −d`, m (negated when read), unless `plane` gives them.
    heights: [[T; LANES]; 3],
    /// Still water: the heights' plane `[k_x, k_y, k_z, h₀]`, `h = h₀ + k · x` (kept instead
    /// of the 24 heights for the blocks under water as a whole).
    plane: Option<[T; 4]>,
    /// One for the lanes that hold a triangle, zero for the others.
    mask: [T; LANES],
    /// The hull block.
    block: u32,
}

impl<T: Real> PieceBlock<T> {
    /// Triangles a block holds at most.
    pub const LANES: usize = LANES;

    /// A block holding nothing.
    pub fn empty() -> Self {
        let zero = T::zero();
        Self { heights: [[zero; LANES]; 3], plane: None, mask: [zero; LANES], block: 0 }
    }

    /// Keeps `triangles` here.
    #[inline(always)]
    fn fill(&mut self, triangles: &WholeTriangles<'_, T>) {
        match triangles.heights {
            CornerHeights::Lanes(h) => {
                self.heights = *h;
                self.plane = None;
            }
            CornerHeights::Plane(plane) => self.plane = Some(plane),
        }
        self.mask = *triangles.mask;
        self.block = triangles.block;
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether lane `l` holds a triangle.
    #[inline(always)]
    fn holds(&self, l: usize) -> bool {
        self.mask[l] != T::zero()
    }

    /// How many lanes hold a triangle.
    pub fn len(&self) -> usize {
        self.mask.iter().filter(|&&m| m != T::zero()).count()
    }

    /// Every lane's corner depths, m, from the block's `corners` (relative to `O`, body frame).
    #[inline(always)]
    fn depths(&self, corners: &[[T; LANES]; 9]) -> [[T; LANES]; 3] {
        let mut depths = [[T::zero(); LANES]; 3];
        match self.plane {
            // The pass's own formula for the plane (`h₀ + k_x x + k_y y + k_z z`).
            Some([kx, ky, kz, h0]) => {
                for (corner, d) in depths.iter_mut().enumerate() {
                    let [x, y, z] = [&corners[3 * corner], &corners[3 * corner + 1], &corners[3 * corner + 2]];
                    for l in 0..LANES {
                        d[l] = -(h0 + kx * x[l] + ky * y[l] + kz * z[l]);
                    }
                }
            }
            None => {
                for (d, h) in depths.iter_mut().zip(&self.heights) {
                    for l in 0..LANES {
                        d[l] = -h[l];
                    }
                }
            }
        }
        depths
    }

    /// Every lane's triangle (those that hold none too), from the block's `corners` and
    /// `sources`, turned to the world by `frame`: eight at a time, as vector code.
    #[inline]
    fn pieces(
        &self,
        corners: &[[T; LANES]; 9],
        sources: &[u32; LANES],
        frame: &PieceFrame<T>,
    ) -> [SubmergedTriangle<T>; LANES] {
        let zero = T::zero();
        let r = &frame.rotation;
        // R (x + offset) = R x + R offset, with R offset once per block; the matrix in
        // scalars, so that the loops below run across the lanes as vector code.
        let shift = r * frame.offset;
        let rows = [0, 1, 2].map(|i| (r[(i, 0)], r[(i, 1)], r[(i, 2)], shift[i]));
        let mut world = [[zero; LANES]; 9];
        for corner in 0..3 {
            let [x, y, z] = [&corners[3 * corner], &corners[3 * corner + 1], &corners[3 * corner + 2]];
            for (row, &(a, b, c, s)) in rows.iter().enumerate() {
                let out = &mut world[3 * corner + row];
                for l in 0..LANES {
                    out[l] = a * x[l] + b * y[l] + c * z[l] + s;
                }
            }
        }
        let depths = self.depths(corners);
        core::array::from_fn(|l| {
            let corner = |i: usize| Vector3::new(world[3 * i][l], world[3 * i + 1][l], world[3 * i + 2][l]);
            SubmergedTriangle {
                points: [corner(0), corner(1), corner(2)],
                depths: [depths[0][l], depths[1][l], depths[2][l]],
                source: sources[l],
            }
        })
    }
}

impl<T: Real> Default for PieceBlock<T> {
    fn default() -> Self {
        Self::empty()
    }
}

/// The pieces of one hull kept in caller-owned slices, sized once from the hull: at least
/// [`Hull::block_count`] blocks for the triangles submerged whole,
/// [`Hull::submerged_capacity`] submerged triangles for the cut pieces and
/// [`Hull::waterline_capacity`] segments (checked by [`PieceSink::begin`], which names the
/// short one). Allocates nothing. Read them with [`PieceBuffers::submerged`] and
/// [`PieceBuffers::waterline`].
///
/// They borrow the hull: the triangles submerged whole are read from its blocks. A step of
/// another hull into them is an error ([`StepError::PiecesOfAnotherHull`]).
#[derive(Debug)]
pub struct PieceBuffers<'a, T: nalgebra::Scalar> {
    hull: &'a [TriangleBlock<T>],
    blocks: &'a mut [PieceBlock<T>],
    cut: &'a mut [SubmergedTriangle<T>],
    waterline: &'a mut [WaterlineSegment<T>],
    counts: PieceCounts,
    frame: PieceFrame<T>,
}

/// How much of a [`PieceBuffers`]' storage the last step filled.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PieceCounts {
    /// Blocks of triangles submerged whole.
    pub blocks: usize,
    /// Triangles submerged whole, in those blocks.
    pub whole: usize,
    /// Pieces cut from the triangles the surface crosses.
    pub cut: usize,
    /// Waterline segments.
    pub waterline: usize,
}

impl PieceCounts {
    /// Every submerged triangle: whole and cut.
    pub fn submerged(&self) -> usize {
        self.whole + self.cut
    }
}

impl<'a, T: Real> PieceBuffers<'a, T> {
    /// The pieces of `hull` kept in `blocks` (the triangles submerged whole), `cut` (the
    /// pieces of the crossed ones) and `waterline`, from their fronts.
    ///
    /// Errors: [`StepError::NoTriangleBlocks`] for a hull without blocks.
    pub fn new(
        hull: &Hull<'a, T>,
        blocks: &'a mut [PieceBlock<T>],
        cut: &'a mut [SubmergedTriangle<T>],
        waterline: &'a mut [WaterlineSegment<T>],
    ) -> Result<Self, StepError> {
        let hull = hull.lanes().ok_or(StepError::NoTriangleBlocks)?;
        Ok(Self { hull, blocks, cut, waterline, counts: PieceCounts::default(), frame: PieceFrame::identity() })
    }

    /// The last step's submerged triangles.
    pub fn submerged(&self) -> Submerged<'_, T> {
        Submerged::new(self.hull, &self.blocks[..self.counts.blocks], &self.cut[..self.counts.cut], self.frame)
    }

    /// The last step's waterline segments.
    pub fn waterline(&self) -> &[WaterlineSegment<T>] {
        &self.waterline[..self.counts.waterline]
    }

    /// How much of the storage the last step filled.
    pub fn counts(&self) -> PieceCounts {
        let whole = self.blocks[..self.counts.blocks].iter().map(PieceBlock::len).sum();
        PieceCounts { whole, ..self.counts }
    }

    /// The last step's body frame (how the kept blocks turn to the world).
    pub fn frame(&self) -> &PieceFrame<T> {
        &self.frame
    }
}

impl<T: Real> PieceSink<T> for PieceBuffers<'_, T> {
    fn begin(&mut self, hull: &Hull<'_, T>, frame: &PieceFrame<T>) -> Result<(), StepError> {
        self.counts = PieceCounts::default();
        self.frame = *frame;
        if !hull.lanes().is_some_and(|lanes| same_blocks(lanes, self.hull)) {
            return Err(StepError::PiecesOfAnotherHull);
        }
        check_len(BufferKind::PieceBlocks, self.blocks.len(), hull.block_count())?;
        check_len(BufferKind::Submerged, self.cut.len(), hull.submerged_capacity())?;
        check_len(BufferKind::Waterline, self.waterline.len(), hull.waterline_capacity())
    }

    #[inline(always)]
    fn whole(&mut self, triangles: WholeTriangles<'_, T>) {
        // The block's index, lanes and heights; its corners are read from the hull and
        // turned to the world when read. Within capacity, as `begin` checked (a block's whole
        // triangles come once); `get_mut` keeps a sink used without `begin` from panicking
        // (it drops what does not fit).
        if let Some(slot) = self.blocks.get_mut(self.counts.blocks) {
            slot.fill(&triangles);
            self.counts.blocks += 1;
        }
    }

    #[inline(always)]
    fn cut(&mut self, piece: SubmergedTriangle<T>, _frame: &PieceFrame<T>) {
        // Kept in the body frame (the frame is this step's, kept by `begin`), turned to the
        // world when read.
        if let Some(slot) = self.cut.get_mut(self.counts.cut) {
            *slot = piece;
            self.counts.cut += 1;
        }
    }

    /// A world-oriented piece (the pass hands this sink none: its pieces come through
    /// [`PieceSink::whole`] and [`PieceSink::cut`]), kept turned back to the body frame.
    fn submerged(&mut self, piece: SubmergedTriangle<T>) {
        let back = self.frame.rotation.transpose();
        let frame = self.frame;
        self.cut(SubmergedTriangle { points: piece.points.map(|p| back * p), ..piece }, &frame);
    }

    #[inline(always)]
    fn waterline(&mut self, segment: WaterlineSegment<T>) {
        if let Some(slot) = self.waterline.get_mut(self.counts.waterline) {
            *slot = segment;
            self.counts.waterline += 1;
        }
    }
}

/// A step's submerged triangles, as [`PieceBuffers`] (and [`Scratch`](crate::Scratch)) keep
/// them: iterate for [`SubmergedTriangle`]s in the world orientation, relative to the centre
/// of mass (the triangles submerged whole first, in block order, then the cut pieces).
#[derive(Clone, Copy, Debug)]
pub struct Submerged<'a, T: nalgebra::Scalar> {
    hull: &'a [TriangleBlock<T>],
    blocks: &'a [PieceBlock<T>],
    cut: &'a [SubmergedTriangle<T>],
    frame: PieceFrame<T>,
    len: usize,
}

impl<'a, T: Real> Submerged<'a, T> {
    pub(crate) fn new(
        hull: &'a [TriangleBlock<T>],
        blocks: &'a [PieceBlock<T>],
        cut: &'a [SubmergedTriangle<T>],
        frame: PieceFrame<T>,
    ) -> Self {
        let whole: usize = blocks.iter().map(PieceBlock::len).sum();
        Self { hull, blocks, cut, frame, len: whole + cut.len() }
    }

    /// No pieces.
    pub fn empty() -> Self {
        Self { hull: &[], blocks: &[], cut: &[], frame: PieceFrame::identity(), len: 0 }
    }

    /// How many submerged triangles.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The triangles, world orientation, relative to the centre of mass.
    pub fn iter(&self) -> SubmergedIter<'a, T> {
        (*self).into_iter()
    }

    /// Their displaced volume and centre of buoyancy (relative to the centre of mass, world
    /// orientation): [`Displacement::from_submerged`] of these pieces, equal to rounding,
    /// with the triangles submerged whole summed in the body frame a block at a time instead
    /// of being turned to the world one by one (several times faster).
    ///
    /// In the body frame, with `x_w = R (x + o)` (`o = O − G`) and `k = Rᵀ ŷ`, a piece's
    /// `c_y = k · c` and `M_w = R (M + 4 Σd o)`, so the whole blocks add `R (Σ c_y M + 4 o
    /// Σ c_y Σd)` to the moment.
    pub fn displacement(&self) -> Displacement<T> {
        let zero = T::zero();
        let r = &self.frame.rotation;
        let k = [r[(1, 0)], r[(1, 1)], r[(1, 2)]];
        // Per lane, summed across blocks; folded at the end.
        let (mut depth, mut squares) = ([zero; LANES], [zero; LANES]);
        let mut moment = [[zero; LANES]; 3];
        for kept in self.blocks {
            let Some(block) = self.hull.get(kept.block as usize) else { break };
            let d = kept.depths(&block.corners);
            let (x, a) = (&block.corners, &block.area_vectors);
            for l in 0..LANES {
                let c_y = (k[0] * a[0][l] + k[1] * a[1][l] + k[2] * a[2][l]) * kept.mask[l];
                let sum_d = d[0][l] + d[1][l] + d[2][l];
                depth[l] += c_y * sum_d;
                squares[l] += c_y * (sum_d * sum_d + d[0][l] * d[0][l] + d[1][l] * d[1][l] + d[2][l] * d[2][l]);
                for (axis, m) in moment.iter_mut().enumerate() {
                    let arm = (x[axis][l] + x[3 + axis][l] + x[6 + axis][l]) * sum_d
                        + x[axis][l] * d[0][l]
                        + x[3 + axis][l] * d[1][l]
                        + x[6 + axis][l] * d[2][l];
                    m[l] += c_y * arm;
                }
            }
        }
        let sum = |v: &[T; LANES]| v.iter().fold(zero, |s, &x| s + x);
        let depth = sum(&depth);
        let body = Vector3::new(sum(&moment[0]), sum(&moment[1]), sum(&moment[2]));
        let moment = r * (body + self.frame.offset * (T::lit(4.0) * depth));
        let mut sums = DisplacementSums { depth, moment, squares: sum(&squares) };
        for piece in self.cut {
            sums.add(&self.frame.turn(piece));
        }
        sums.finish()
    }
}

/// Piece by piece, in order, as read (world orientation): two steps' pieces compare equal
/// however they are stored.
impl<T: Real> PartialEq for Submerged<'_, T> {
    fn eq(&self, other: &Self) -> bool {
        self.len == other.len && self.iter().eq(other.iter())
    }
}

impl<'a, T: Real> IntoIterator for Submerged<'a, T> {
    type Item = SubmergedTriangle<T>;
    type IntoIter = SubmergedIter<'a, T>;
    fn into_iter(self) -> SubmergedIter<'a, T> {
        SubmergedIter::new(self.hull, self.blocks, self.cut, self.frame)
    }
}

impl<'a, T: Real> IntoIterator for &Submerged<'a, T> {
    type Item = SubmergedTriangle<T>;
    type IntoIter = SubmergedIter<'a, T>;
    fn into_iter(self) -> SubmergedIter<'a, T> {
        (*self).into_iter()
    }
}

/// The iterator of [`Submerged`]: the kept blocks' triangles, turned to the world, then the
/// cut pieces.
#[derive(Clone, Debug)]
pub struct SubmergedIter<'a, T: nalgebra::Scalar> {
    hull: &'a [TriangleBlock<T>],
    blocks: &'a [PieceBlock<T>],
    cut: &'a [SubmergedTriangle<T>],
    frame: PieceFrame<T>,
    /// The next kept block to turn to the world.
    block: usize,
    /// The current block's triangles, turned, and the next lane to look at (`LANES`: none).
    lanes: [SubmergedTriangle<T>; LANES],
    mask: [T; LANES],
    lane: usize,
    next_cut: usize,
}

impl<'a, T: Real> SubmergedIter<'a, T> {
    fn new(
        hull: &'a [TriangleBlock<T>],
        blocks: &'a [PieceBlock<T>],
        cut: &'a [SubmergedTriangle<T>],
        frame: PieceFrame<T>,
    ) -> Self {
        let lanes = [SubmergedTriangle::default(); LANES];
        Self { hull, blocks, cut, frame, block: 0, lanes, mask: [T::zero(); LANES], lane: LANES, next_cut: 0 }
    }
}

impl<T: Real> Iterator for SubmergedIter<'_, T> {
    type Item = SubmergedTriangle<T>;
    fn next(&mut self) -> Option<SubmergedTriangle<T>> {
        loop {
            while self.lane < LANES {
                let l = self.lane;
                self.lane += 1;
                if self.mask[l] != T::zero() {
                    return Some(self.lanes[l]);
                }
            }
            let Some(kept) = self.blocks.get(self.block) else { break };
            self.block += 1;
            // In range: the sink kept indices of this hull's blocks.
            let Some(block) = self.hull.get(kept.block as usize) else { break };
            self.lanes = kept.pieces(&block.corners, &block.triangles, &self.frame);
            (self.mask, self.lane) = (kept.mask, 0);
        }
        let piece = self.cut.get(self.next_cut).map(|p| self.frame.turn(p));
        self.next_cut += usize::from(piece.is_some());
        piece
    }

    /// By block: each kept block turned to the world at once and its lanes folded, then the
    /// cut pieces (what `for_each`, `sum`, `collect` and `extend` run on).
    fn fold<B, F: FnMut(B, SubmergedTriangle<T>) -> B>(mut self, init: B, mut f: F) -> B {
        let mut acc = init;
        while self.lane < LANES {
            let l = self.lane;
            self.lane += 1;
            if self.mask[l] != T::zero() {
                acc = f(acc, self.lanes[l]);
            }
        }
        for kept in &self.blocks[self.block.min(self.blocks.len())..] {
            let Some(block) = self.hull.get(kept.block as usize) else { break };
            let lanes = kept.pieces(&block.corners, &block.triangles, &self.frame);
            for (piece, &m) in lanes.iter().zip(&kept.mask) {
                if m != T::zero() {
                    acc = f(acc, *piece);
                }
            }
        }
        for piece in &self.cut[self.next_cut.min(self.cut.len())..] {
            acc = f(acc, self.frame.turn(piece));
        }
        acc
    }
}

/// Whether two block slices are the same hull's (the same storage).
pub(crate) fn same_blocks<T>(a: &[TriangleBlock<T>], b: &[TriangleBlock<T>]) -> bool {
    core::ptr::eq(a, b)
}
