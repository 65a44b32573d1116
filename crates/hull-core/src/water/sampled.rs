//! Waves sampled once per step on a grid around the body, and read back per vertex.
//!
//! A sea of `N` components costs `N` sines, cosines and exponentials per vertex and per
//! quantity when it is summed at every vertex ([`WaveSampling::Direct`]). The seed's
//! WaterController samples the sea on a grid that follows the boat instead; here the step
//! does the same in its scratch ([`WaveSampling::Grid`], the default): the components are
//! summed on the nodes of a grid over the body's bounding box, turned with the body's
//! heading, at a few depths, and each vertex interpolates.
//!
//! - **Horizontally**, nodes `h = λ_min / c` apart (`λ_min` the shortest component's
//!   wavelength, `c` = [`WaveSampling::Grid::cells_per_wavelength`]), on the lattice
//!   `(i h, j h)` of axes turned about the vertical to the body's heading
//!   ([`SampleRegion::heading`]): a long hull's grid stays as narrow as the hull however the
//!   boat is turned (a world-aligned box of a boat at 45° is up to 4× the area, and the step
//!   would fall back to the direct sums). Bilinear interpolation between the four nodes of a
//!   vertex's cell; its error on a component of amplitude `a` is at most `a (k h)²/8`, in any
//!   direction of the grid.
//! - **In depth**, levels `Δ = 4 h` apart in the Wheeler-stretched depth `ζ` from the surface
//!   down to the lowest point of the box, each holding the sum *and its derivative in `ζ`*
//!   (analytic), and cubic Hermite interpolation between two levels: error at most about
//!   `a (k Δ)⁴/384`.
//! - **What is sampled**: the elevation `η`; with [`WavePressure::Linear`] the dynamic part
//!   of the pressure head, `P(ζ) = Σ aᵢ Zᵢ(ζ) cos θᵢ` (the head is `h + (η − η̄) − P(ζ)`, as
//!   summed at the vertex); when the step wants the water's velocity, the orbital velocity
//!   of linear theory at each level. The heads and velocities read back follow the same
//!   formulas as the direct sums, with the interpolated `η`.
//!
//! - **On the nodes**, each component's phase walks along a row by rotation (`cos`, `sin` of
//!   the step between nodes, precomputed), restarting from its direct value every 128 nodes:
//!   four products per node and component in place of a sine and a cosine.
//!
//! At the default 32 cells per wavelength the bounds are 0.5 % of the shortest component's
//! amplitude for `η` and 0.1 % for the depth profile; longer components fare better by
//! `(k/k_max)²`, and the forces, integrals over the hull, better still (`tests/wave_grid.rs`
//! holds them within 1 % of the direct sums' on the benches' hulls, 0.56 % worst, with the
//! error falling 4.5× per halving of `h`).
//!
//! The step samples only when it is cheaper than the direct sums (a cost model in
//! [`SampleRegion`]'s terms: few components, or a body large against the shortest wave,
//! stay direct) and the grid fits the scratch ([`crate::step::StepBuffers::wave_grid`]);
//! otherwise, and for waters that do not sample ([`WaterSurface::sample_grid`]'s default),
//! it sums at the vertices as before.

use nalgebra::{Point3, Vector3};

use super::airy::{WaveComponent, felt_depth, stretched_depth};
use super::{
    QUERY_LANES, WaterSurface, WavePressure, elevation_head_and_velocity_apart, heights_above_surface,
    widen_for_rounding,
};
use crate::error::WaterError;
use crate::{Real, trig};

/// How waves that know their components ([`AiryWaves`](super::AiryWaves), and so a
/// [`SeaState`](super::SeaState)'s) are evaluated at the hull's vertices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WaveSampling {
    /// Every component summed at every vertex: exact, at `N` components × `V` vertices.
    Direct,
    /// Sampled once per step on a grid around the body and interpolated (see the module
    /// docs for the error), when that is cheaper; the default, at
    /// [`WaveSampling::DEFAULT_CELLS_PER_WAVELENGTH`].
    Grid {
        /// Grid cells per shortest wavelength, at least [`WaveSampling::MIN_CELLS_PER_WAVELENGTH`]:
        /// the horizontal spacing is `λ_min / cells`, the depth levels four cells apart.
        cells_per_wavelength: u16,
    },
}

impl WaveSampling {
    /// The default grid's cells per shortest wavelength.
    pub const DEFAULT_CELLS_PER_WAVELENGTH: u16 = 32;
    /// The coarsest grid accepted: 8 cells per wavelength (interpolation error up to 7.7 %
    /// of a component's amplitude).
    pub const MIN_CELLS_PER_WAVELENGTH: u16 = 8;

    /// A grid of `cells_per_wavelength` cells per shortest wavelength; an error below
    /// [`WaveSampling::MIN_CELLS_PER_WAVELENGTH`].
    pub fn grid(cells_per_wavelength: u16) -> Result<Self, WaterError> {
        super::require(
            cells_per_wavelength >= Self::MIN_CELLS_PER_WAVELENGTH,
            "cells_per_wavelength",
            "must be at least 8 (WaveSampling::MIN_CELLS_PER_WAVELENGTH); use WaveSampling::Direct for exact sums",
        )?;
        Ok(Self::Grid { cells_per_wavelength })
    }

    /// Whether this is valid (a grid has at least the minimum cells per wavelength).
    pub fn is_valid(&self) -> bool {
        match *self {
            Self::Direct => true,
            Self::Grid { cells_per_wavelength } => cells_per_wavelength >= Self::MIN_CELLS_PER_WAVELENGTH,
        }
    }
}

impl Default for WaveSampling {
    fn default() -> Self {
        Self::Grid { cells_per_wavelength: Self::DEFAULT_CELLS_PER_WAVELENGTH }
    }
}

/// Where the step will query the water, for [`WaterSurface::sample_grid`]: a box in the
/// grid's frame, whose horizontal axes are turned about the vertical to `heading`.
///
/// The step turns the grid with the body's heading, so that a long hull's box stays as
/// narrow as the hull however the boat is turned: a boat at 45° to the world's axes would
/// otherwise cover a world box up to 4× the area (and the step fall back to the direct sums).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleRegion<T: nalgebra::Scalar> {
    /// The box's lowest corner in the grid's frame, m (see [`SampleRegion::to_grid`]; `y` is
    /// the world's): every query point lies in the box (to rounding).
    pub min: Point3<T>,
    /// The box's highest corner in the grid's frame, m.
    pub max: Point3<T>,
    /// The grid's first axis as the world's horizontal unit vector `(cos ψ, sin ψ)` in
    /// `(x, z)`; the second is `(−sin ψ, cos ψ)`. `[1, 0]`: the world's own axes.
    pub heading: [T; 2],
    /// How many points will be queried (the hull's vertices): the direct sums' cost.
    pub points: usize,
    /// Whether the water's velocity will be asked too.
    pub velocity: bool,
}

impl<T: Real> SampleRegion<T> {
    /// A world point's horizontal coordinates `(u, v)` in the grid's frame:
    /// `u = x cos ψ + z sin ψ`, `v = −x sin ψ + z cos ψ`.
    #[inline(always)]
    pub fn to_grid(heading: [T; 2], x: T, z: T) -> (T, T) {
        let [c, s] = heading;
        (x * c + z * s, z * c - x * s)
    }

    /// The world's `(x, z)` of the grid frame's `(u, v)` (the inverse of [`Self::to_grid`]).
    #[inline(always)]
    pub fn to_world(heading: [T; 2], u: T, v: T) -> (T, T) {
        let [c, s] = heading;
        (u * c - v * s, u * s + v * c)
    }
}

/// Cost units, about eight floating-point operations each (estimates from the operation
/// counts, not fitted), of the cost model that decides between the grid and the direct sums.
/// The direct sums, per point and component, for the elevation, the pressure and the velocity.
const DIRECT_COST: usize = 12;
/// A node and component: the phase's two walks along the row, and the elevation (plus one
/// unit per depth level).
const NODE_COST: usize = 5;
/// The interpolation, per point.
const READ_COST: usize = 36;

/// The most quantities (levels × planes per level) a grid holds: more levels than this
/// (a body reaching 16 levels down, 64 cells per shortest wavelength) is summed directly.
const MAX_QUANTITIES: usize = 128;

/// The quantities per depth level: the pressure's `P` and `P'`, then the velocity's
/// `u_x, u_x', u_z, u_z'` (with `cos θ`) and `u_y, u_y'` (with `sin θ`).
const PRESSURE_PLANES: usize = 2;
const VELOCITY_PLANES: usize = 6;

/// Waves sampled on a grid for one step ([`WaterSurface::sample_grid`]): a surface that
/// answers from the samples, for the points of the region it was sampled for and its time.
///
/// Heights are bilinear in the cell; pressure heads and velocities bilinear in the cell and
/// cubic (Hermite) between depth levels. Points outside the grid read its edge; a query at
/// another time than the sampled one is [`WaterError::InvalidParameter`] (a velocity then
/// NaN), as the samples hold one instant.
#[derive(Clone, Copy, Debug)]
pub struct SampledWaves<'d, T: nalgebra::Scalar> {
    data: &'d [T],
    /// `(u, v)` of node `(0, 0)` in the grid's frame, m.
    origin: [T; 2],
    /// The grid's first axis in the world, `(cos ψ, sin ψ)` ([`SampleRegion::heading`]).
    heading: [T; 2],
    spacing: T,
    inverse_spacing: T,
    /// Nodes along x and z (row-major in z), and the floats of a node's record.
    nx: usize,
    nz: usize,
    record: usize,
    levels: usize,
    level_spacing: T,
    inverse_level_spacing: T,
    /// Values per level in a record, and where in a level the pressure's (`P, P'`) and the
    /// velocity's (`u_x, u_x', u_z, u_z', u_y, u_y'`) begin, if sampled.
    per_level: usize,
    pressure: Option<usize>,
    velocity: Option<usize>,
    mean_level: T,
    depth: Option<T>,
    current: Vector3<T>,
    time: T,
    bounds: (T, T),
}

/// The grid's shape, before it is filled.
struct Layout<T> {
    origin: [T; 2],
    heading: [T; 2],
    spacing: T,
    nx: usize,
    nz: usize,
}

impl<T: Real> Layout<T> {
    /// Nodes on the lattice `(i h, j h)` of the grid's frame covering the region's `(u, v)`;
    /// `None` when that is not a finite grid of at most `max_nodes`.
    fn cover(region: &SampleRegion<T>, spacing: T, max_nodes: usize) -> Option<Self> {
        let h = spacing.to_f64();
        let first = |lo: T| floor(lo.to_f64() / h);
        let (i0, j0) = (first(region.min.x), first(region.min.z));
        // One node past the last that the box reaches, so that rounding stays inside.
        let count = |lo: f64, hi: T| (floor(hi.to_f64() / h) - lo) + 2.0;
        let (nx, nz) = (count(i0, region.max.x), count(j0, region.max.z));
        let fits = |n: f64| n.is_finite() && n >= 2.0 && n <= max_nodes as f64;
        if !(fits(nx) && fits(nz) && fits(nx * nz)) {
            return None;
        }
        let (nx, nz) = (nx as usize, nz as usize);
        let origin = [T::lit(i0 * h), T::lit(j0 * h)];
        let heading = region.heading;
        if !(origin[0].is_finite() && origin[1].is_finite() && heading.iter().all(|c| c.is_finite())) {
            return None;
        }
        Some(Self { origin, heading, spacing, nx, nz })
    }

    /// The world `(x, z)` of node `(column, row)`.
    fn node(&self, column: usize, row: usize) -> (T, T) {
        let u = self.origin[0] + T::of_i32(column as i32) * self.spacing;
        let v = self.origin[1] + T::of_i32(row as i32) * self.spacing;
        SampleRegion::to_world(self.heading, u, v)
    }
}

/// `⌊x⌋` in `f64`, with or without `std`.
fn floor(x: f64) -> f64 {
    nalgebra::ComplexField::floor(x)
}

/// What the Airy waves hand to [`sample_airy`].
pub(crate) struct AiryGrid<'c, T: nalgebra::Scalar> {
    pub(crate) components: &'c [WaveComponent<T>],
    pub(crate) mean_level: T,
    pub(crate) depth: Option<T>,
    pub(crate) pressure: WavePressure,
    pub(crate) cells_per_wavelength: u16,
    pub(crate) max_wavenumber: T,
}

/// Samples Airy waves on a grid over `region` at `time` into `data`: `None` when the
/// direct sums are cheaper or the grid does not fit `data`.
pub(crate) fn sample_airy<'d, T: Real>(
    waves: &AiryGrid<'_, T>,
    region: &SampleRegion<T>,
    time: T,
    data: &'d mut [T],
) -> Result<Option<SampledWaves<'d, T>>, WaterError> {
    let n = waves.components.len();
    let k_max = waves.max_wavenumber;
    if n == 0 || k_max <= T::zero() || !(k_max.is_finite() && time.is_finite()) {
        return Ok(None);
    }
    let direct = region.points.saturating_mul(n).saturating_mul(DIRECT_COST);
    let spacing = T::two_pi() / (k_max * T::lit(f64::from(waves.cells_per_wavelength)));
    // Even the elevation alone must be cheaper on the grid than at the points.
    let max_nodes = direct.saturating_sub(region.points * READ_COST) / (n * NODE_COST);
    // The cells' floor is float arithmetic, exact below 2²² nodes a side.
    let max_nodes = max_nodes.min(data.len()).min(1 << 22);
    let Some(layout) = Layout::cover(region, spacing, max_nodes) else { return Ok(None) };
    // Node-major: each node's record is its elevation, then per level the planes' values,
    // so that a vertex reads each corner's two levels as one run of memory.
    let nodes = layout.nx * layout.nz;
    // Each component's phase walks along the rows by rotation (`Phases`), kept at the end of
    // `data` with each component's `cos θ`, `sin θ` at the current run of eight nodes; the
    // elevations go to its first `nodes` entries, which are the records when there are no
    // levels (otherwise the second pass writes each record whole).
    let phase_room = n.saturating_mul(PHASE_FLOATS + 2 * QUERY_LANES);
    if data.len() < nodes.saturating_add(phase_room) {
        return Ok(None);
    }
    let (data, phase_data) = data.split_at_mut(data.len() - phase_room);
    let (phase_data, phase_waves) = phase_data.split_at_mut(n * PHASE_FLOATS);
    let (waves_data, _) = phase_waves.as_chunks_mut::<QUERY_LANES>();
    let mut phases = Phases::new(waves.components, &layout, phase_data, waves_data);
    // The elevation on the nodes first: its highest value bounds the depth the levels must
    // reach.
    let (mut lowest, mut highest) = (T::max_value().unwrap_or(T::zero()), T::min_value().unwrap_or(T::zero()));
    for row in 0..layout.nz {
        for first in (0..layout.nx).step_by(QUERY_LANES) {
            let out = phases.at(waves.components, &layout, (row, first), time, waves.mean_level);
            let count = QUERY_LANES.min(layout.nx - first);
            data[row * layout.nx + first..][..count].copy_from_slice(&out[..count]);
            for &e in &out[..count] {
                lowest = lowest.min(e);
                highest = highest.max(e);
            }
        }
    }
    if !(lowest.is_finite() && highest.is_finite()) {
        return Ok(None);
    }
    let pressure = waves.pressure == WavePressure::Linear;
    let per_level = if pressure { PRESSURE_PLANES } else { 0 } + if region.velocity { VELOCITY_PLANES } else { 0 };
    let level_spacing = T::lit(4.0) * spacing;
    let levels = match per_level {
        0 => 0,
        _ => {
            let deepest = stretched_depth(region.min.y - highest, highest - waves.mean_level, waves.depth);
            let reach = (-deepest / level_spacing).to_f64();
            if !reach.is_finite() {
                return Ok(None);
            }
            (floor(reach) + 2.0).min(1e9) as usize
        }
    };
    // The cost model and the room: the records, and a table of each component's
    // coefficients per level.
    let grid_cost = nodes.saturating_mul(n).saturating_mul(NODE_COST + levels) + region.points * READ_COST;
    let quantities = levels * per_level;
    let record = 1 + quantities;
    let table = n.saturating_mul(quantities);
    let records = nodes.saturating_mul(record);
    // Below 2²³ floats of records the cells' indices are exact in float arithmetic.
    let fits = records < 1 << 23 && data.len() >= records.saturating_add(table);
    if grid_cost >= direct || quantities > MAX_QUANTITIES || !fits {
        return Ok(None);
    }
    // The records: the second pass below writes each node's whole record, its elevation
    // again (the same walk and sum, so the same bits); without it they are the elevations
    // already in place.
    let (records_data, rest) = data.split_at_mut(records);
    let table_data = &mut rest[..table];
    fill_table(waves, levels, level_spacing, pressure, region.velocity, table_data);
    // Per level, the quantities with `cos θ` (the pressure's `P, P'`, the horizontal
    // velocity's `u_x, u_x', u_z, u_z'`), then those with `sin θ` (`u_y, u_y'`).
    let cos_planes = if pressure { PRESSURE_PLANES } else { 0 } + if region.velocity { 4 } else { 0 };
    // Per row and run of eight nodes: every component's `cos θ` and `sin θ` into `waves`
    // first (and the elevations), then each quantity's sum over the components, a few
    // quantities at a time in registers (`weighted_sums`), then out to the eight records.
    // (Adding each component to every quantity's sum in turn loaded and stored all the sums
    // once per component.)
    let mut sums = [[T::zero(); QUERY_LANES]; MAX_QUANTITIES];
    for row in (0..layout.nz).filter(|_| quantities > 0) {
        for first in (0..layout.nx).step_by(QUERY_LANES) {
            let elevations = phases.at(waves.components, &layout, (row, first), time, waves.mean_level);
            let waves_data = &phases.waves[..2 * n];
            for (level, level_sums) in sums[..quantities].chunks_exact_mut(per_level).enumerate() {
                let (with_cos, with_sin) = level_sums.split_at_mut(cos_planes);
                let q = level * per_level;
                weighted_sums(waves_data, 0, table_data, quantities, q, with_cos);
                weighted_sums(waves_data, 1, table_data, quantities, q + cos_planes, with_sin);
            }
            for l in 0..QUERY_LANES.min(layout.nx - first) {
                let (elevation, out) = records_data[(row * layout.nx + first + l) * record..][..record]
                    .split_first_mut()
                    .expect("a record holds its elevation");
                *elevation = elevations[l];
                for (o, sum) in out.iter_mut().zip(sums.iter()) {
                    *o = sum[l];
                }
            }
        }
    }
    let data: &'d [T] = records_data;
    let bounds = widen_for_rounding(lowest, highest, lowest.abs().max(highest.abs()), 4);
    Ok(Some(SampledWaves {
        data,
        origin: layout.origin,
        heading: layout.heading,
        spacing,
        inverse_spacing: T::one() / spacing,
        nx: layout.nx,
        nz: layout.nz,
        record,
        levels,
        level_spacing,
        inverse_level_spacing: T::one() / level_spacing,
        per_level,
        pressure: pressure.then_some(0),
        velocity: region.velocity.then_some(if pressure { PRESSURE_PLANES } else { 0 }),
        mean_level: waves.mean_level,
        depth: waves.depth,
        current: Vector3::zeros(),
        time,
        bounds,
    }))
}

/// Nodes between the direct phases of [`Phases::at`] (a multiple of the lanes).
const PHASE_ANCHOR: usize = 16 * QUERY_LANES;

/// Floats per component in [`Phases`]'s steps.
const PHASE_FLOATS: usize = 2 * QUERY_LANES + 2;

/// Each component's phase along a row of nodes by rotation, in place of a sine and a cosine
/// per node: per component the steps `cos lα`, `sin lα` for the lanes `l` (`α = k d_x h`, the
/// phase step between nodes) and `cos 8α`, `sin 8α`; and in `waves`, its `cos θ` and
/// `sin θ` at the current run of eight nodes, each lane turned by `8α` per run. Every
/// [`PHASE_ANCHOR`] nodes the walk restarts from the direct value; between, the rounding
/// grows by about an ulp per run of eight nodes.
struct Phases<'p, T> {
    steps: &'p mut [T],
    /// Per component, `cos θ` then `sin θ` at the current run's eight nodes.
    waves: &'p mut [[T; QUERY_LANES]],
}

impl<'p, T: Real> Phases<'p, T> {
    fn new(
        components: &[WaveComponent<T>],
        layout: &Layout<T>,
        steps: &'p mut [T],
        waves: &'p mut [[T; QUERY_LANES]],
    ) -> Self {
        for (c, p) in components.iter().zip(steps.chunks_exact_mut(PHASE_FLOATS)) {
            // The phase step between nodes of a row: `k (d · û) h`, `û` the grid's first axis.
            let along = c.direction.x * layout.heading[0] + c.direction.y * layout.heading[1];
            let alpha = c.wavenumber * along * layout.spacing;
            for l in 0..QUERY_LANES {
                (p[QUERY_LANES + l], p[l]) = trig::sin_cos(alpha * T::of_i32(l as i32));
            }
            (p[2 * QUERY_LANES + 1], p[2 * QUERY_LANES]) = trig::sin_cos(alpha * T::of_i32(QUERY_LANES as i32));
        }
        Self { steps, waves }
    }

    /// Every component's `cos θ`, `sin θ` at the eight nodes from `first` in `row`, in
    /// `waves`: directly at the row's start and every [`PHASE_ANCHOR`] nodes after (so that
    /// the rounding of the rotations does not grow with the row's length), else the last
    /// run's turned by `8α`. Returns the elevations there, `η̄ + Σ aᵢ cos θᵢ`.
    ///
    /// The elevation's sum, in the components' order, also keeps the compiler from
    /// vectorising the turn across components (gathering each component's values, three
    /// times the instructions) instead of across the lanes.
    #[inline(always)]
    fn at(
        &mut self,
        components: &[WaveComponent<T>],
        layout: &Layout<T>,
        (row, first): (usize, usize),
        time: T,
        mean_level: T,
    ) -> [T; QUERY_LANES] {
        let mut elevations = [mean_level; QUERY_LANES];
        let each = components.iter().zip(self.steps.chunks_exact(PHASE_FLOATS)).zip(self.waves.chunks_exact_mut(2));
        if first.is_multiple_of(PHASE_ANCHOR) {
            let (x, z) = layout.node(first, row);
            for ((c, p), pair) in each {
                let (s0, c0) = trig::sin_cos(c.phase_at(x, z, time));
                let (mut cos, mut sin) = ([T::zero(); QUERY_LANES], [T::zero(); QUERY_LANES]);
                for l in 0..QUERY_LANES {
                    cos[l] = c0 * p[l] - s0 * p[QUERY_LANES + l];
                    sin[l] = s0 * p[l] + c0 * p[QUERY_LANES + l];
                }
                add_turned(&mut elevations, c.amplitude, [cos, sin], pair);
            }
            return elevations;
        }
        for ((c, p), pair) in each {
            let (c8, s8) = (p[2 * QUERY_LANES], p[2 * QUERY_LANES + 1]);
            let (last_cos, last_sin) = (pair[0], pair[1]);
            let (mut cos, mut sin) = ([T::zero(); QUERY_LANES], [T::zero(); QUERY_LANES]);
            for l in 0..QUERY_LANES {
                cos[l] = last_cos[l] * c8 - last_sin[l] * s8;
                sin[l] = last_sin[l] * c8 + last_cos[l] * s8;
            }
            add_turned(&mut elevations, c.amplitude, [cos, sin], pair);
        }
        elevations
    }
}

/// A component's `cos θ`, `sin θ` at a run's nodes to its `pair` in [`Phases`]'s `waves`, and
/// `amplitude · cos θ` added to the elevations: from locals, so that the stores are whole
/// vectors and the amplitude is not read again after each (the compiler cannot tell that
/// the stores leave it alone).
#[inline(always)]
fn add_turned<T: Real>(
    elevations: &mut [T; QUERY_LANES],
    amplitude: T,
    [cos, sin]: [[T; QUERY_LANES]; 2],
    pair: &mut [[T; QUERY_LANES]],
) {
    pair[0] = cos;
    pair[1] = sin;
    for l in 0..QUERY_LANES {
        elevations[l] += amplitude * cos[l];
    }
}

/// `out[g][l] = Σ_k table[k · stride + q + g] · waves[2k + which][l]`: the sums over the
/// components of `out.len()` quantities from `q` on, at eight nodes, `which` choosing each
/// component's `cos θ` (0) or `sin θ` (1). Every sum takes the components in order.
#[inline(always)]
fn weighted_sums<T: Real>(
    waves: &[[T; QUERY_LANES]],
    which: usize,
    table: &[T],
    stride: usize,
    q: usize,
    out: &mut [[T; QUERY_LANES]],
) {
    let mut done = 0;
    while done < out.len() {
        let rest = &mut out[done..];
        done += match rest.len() {
            1 => weighted_group::<T, 1>(waves, which, table, stride, q + done, rest),
            2 => weighted_group::<T, 2>(waves, which, table, stride, q + done, rest),
            3 => weighted_group::<T, 3>(waves, which, table, stride, q + done, rest),
            _ => weighted_group::<T, 4>(waves, which, table, stride, q + done, rest),
        };
    }
}

/// [`weighted_sums`] of `G` quantities, their sums held in registers over the components;
/// returns `G`.
#[inline(always)]
fn weighted_group<T: Real, const G: usize>(
    waves: &[[T; QUERY_LANES]],
    which: usize,
    table: &[T],
    stride: usize,
    q: usize,
    out: &mut [[T; QUERY_LANES]],
) -> usize {
    let mut sums = [[T::zero(); QUERY_LANES]; G];
    for (pair, coefficients) in waves.chunks_exact(2).zip(table.chunks_exact(stride)) {
        let wave = &pair[which];
        let coefficients: &[T; G] = coefficients[q..q + G].try_into().expect("G coefficients");
        for g in 0..G {
            for l in 0..QUERY_LANES {
                sums[g][l] += coefficients[g] * wave[l];
            }
        }
    }
    out[..G].copy_from_slice(&sums);
    G
}

/// Each component's coefficients at the levels `ζ_m = −m Δ`, in the records' order, per
/// level: `a Z`, `a Z'` for the pressure; `a ω Z_h d_x`, its derivative, `a ω Z_h d_z`, its
/// derivative, `a ω Z_v` and its derivative for the velocity, with the profiles of
/// [`AiryWaves`](super::AiryWaves) (deep water `Z = Z_h = Z_v = e^{kζ}`; over depth `D`,
/// `cosh(k(ζ+D))/cosh(kD)`, `cosh(k(ζ+D))/sinh(kD)` and `sinh(k(ζ+D))/sinh(kD)`).
fn fill_table<T: Real>(
    waves: &AiryGrid<'_, T>,
    levels: usize,
    level_spacing: T,
    pressure: bool,
    velocity: bool,
    table: &mut [T],
) {
    let mut out = table.iter_mut();
    let mut put = |v: T| {
        if let Some(slot) = out.next() {
            *slot = v;
        }
    };
    for c in waves.components {
        let (a, k, aw) = (c.amplitude, c.wavenumber, c.amplitude * c.angular_frequency);
        // `(D, cosh kD, sinh kD)` where the depth is felt.
        let finite = felt_depth(k, waves.depth).map(|d| (d, (k * d).cosh(), (k * d).sinh()));
        // (pressure profile, its slope, horizontal, its slope, vertical, its slope) at level m.
        let profiles = |m: usize| {
            let zeta = -T::of_i32(m as i32) * level_spacing;
            match finite {
                None => {
                    let e = trig::exp_nonpositive(k * zeta);
                    (e, k * e, e, k * e, e, k * e)
                }
                Some((d, ckd, skd)) => {
                    let arg = k * (zeta + d);
                    let (ch, sh) = (arg.cosh(), arg.sinh());
                    (ch / ckd, k * sh / ckd, ch / skd, k * sh / skd, sh / skd, k * ch / skd)
                }
            }
        };
        for m in 0..levels {
            let (zp, dzp, zh, dzh, zv, dzv) = profiles(m);
            if pressure {
                put(a * zp);
                put(a * dzp);
            }
            if velocity {
                put(aw * zh * c.direction.x);
                put(aw * dzh * c.direction.x);
                put(aw * zh * c.direction.y);
                put(aw * dzh * c.direction.y);
                put(aw * zv);
                put(aw * dzv);
            }
        }
    }
}

/// A point's cell: where the record of its first node `(i, j)` begins (the others,
/// `(i+1, j)`, `(i, j+1)`, `(i+1, j+1)`, follow from it: [`SampledWaves::corners`]) and the
/// four nodes' bilinear weights.
#[derive(Clone, Copy)]
struct Cell<T> {
    first: usize,
    weights: [T; 4],
}

/// `values` and zeros, sixteen in all.
#[inline(always)]
fn pad<T: Real, const R: usize>(values: [T; R]) -> [T; 16] {
    let mut out = [T::zero(); 16];
    out[..R].copy_from_slice(&values);
    out
}

/// The bilinear weights of a cell's four nodes (`(i, j)`, `(i+1, j)`, `(i, j+1)`,
/// `(i+1, j+1)`) at the position `(u, v)` in it.
#[inline(always)]
fn bilinear<T: Real>(u: T, v: T) -> [T; 4] {
    let (gu, gv) = (T::one() - u, T::one() - v);
    [gu * gv, u * gv, gu * v, u * v]
}

/// Cubic Hermite on `[0, 1]` from the values `p0, p1` and slopes in `ζ` `s0, s1` at its
/// ends, one level `Δ` apart downwards (`dζ/dt = −Δ`).
#[inline(always)]
fn hermite<T: Real>(t: T, spacing: T, p0: T, s0: T, p1: T, s1: T) -> T {
    hermite_with(&hermite_basis(t, spacing), p0, s0, p1, s1)
}

/// The cubic Hermite basis at `t` with the slopes' weights scaled to slopes in `ζ` over
/// levels `Δ` apart downwards: `[h₀₀, h₀₁, −Δ h₁₀, −Δ h₁₁]`.
#[inline(always)]
fn hermite_basis<T: Real>(t: T, spacing: T) -> [T; 4] {
    let (t2, t3) = (t * t, t * t * t);
    let (two, three) = (T::lit(2.0), T::lit(3.0));
    let (h10, h11) = (t3 - two * t2 + t, t3 - t2);
    [two * t3 - three * t2 + T::one(), three * t2 - two * t3, -spacing * h10, -spacing * h11]
}

/// [`hermite`] from its basis at `t` ([`hermite_basis`]): `(h₀₀ p₀ + h₀₁ p₁) + (m₁₀ s₀ + m₁₁ s₁)`.
#[inline(always)]
fn hermite_with<T: Real>([h00, h01, m10, m11]: &[T; 4], p0: T, s0: T, p1: T, s1: T) -> T {
    (*h00 * p0 + *h01 * p1) + (*m10 * s0 + *m11 * s1)
}

/// Whether a vertex's height above the surface `h` puts it under water, and is finite
/// ([`Real::is_finite_in_lanes`]: this is called in lanes).
#[inline(always)]
fn under_water<T: Real>(h: T) -> bool {
    h < T::zero() && h.is_finite_in_lanes()
}

/// Values per level of a grid holding both the linear pressure and the velocity.
const BOTH_PLANES: usize = PRESSURE_PLANES + VELOCITY_PLANES;

/// Every quantity of a lane's run over two levels (each value followed by its slope, the
/// lower level [`BOTH_PLANES`] after), by [`hermite_with`] with the lane's basis:
/// `out[q / 2]` for the quantity at `q`. Values and slopes are weighted where they lie and
/// each pair summed after, so the run is read as it is, in vector code.
#[inline(always)]
fn profiles_of_run<T: Real>(run: &[T; 2 * BOTH_PLANES], [h00, h01, m10, m11]: &[T; 4]) -> [T; BOTH_PLANES / 2] {
    let mut weighted = [T::zero(); BOTH_PLANES];
    for i in 0..BOTH_PLANES {
        let (upper, lower) = if i % 2 == 0 { (*h00, *h01) } else { (*m10, *m11) };
        weighted[i] = upper * run[i] + lower * run[BOTH_PLANES + i];
    }
    let mut out = [T::zero(); BOTH_PLANES / 2];
    for q in 0..BOTH_PLANES / 2 {
        out[q] = weighted[2 * q] + weighted[2 * q + 1];
    }
    out
}

impl<'d, T: Real> SampledWaves<'d, T> {
    /// The same samples with a uniform `current` (m/s) added to every velocity
    /// ([`WithCurrent`](super::WithCurrent) forwards the sampling through this).
    pub fn with_current(mut self, current: Vector3<T>) -> Self {
        self.current += current;
        self
    }

    /// Nodes along x and z, and their spacing (m).
    pub fn shape(&self) -> (usize, usize, T) {
        (self.nx, self.nz, self.spacing)
    }

    /// Depth levels sampled (0 when neither pressure nor velocity needs them), and their
    /// spacing in the stretched depth (m).
    pub fn levels(&self) -> (usize, T) {
        (self.levels, self.level_spacing)
    }

    /// The cell of `(x, z)`, clamped to the grid.
    #[inline(always)]
    fn cell(&self, x: T, z: T) -> Cell<T> {
        let (i, j, fu, fv) = self.position(x, z);
        Cell { first: self.first_record(i, j), weights: bilinear(fu, fv) }
    }

    /// The cell `(i, j)` of `(x, z)` and the position `(u, v) ∈ [0, 1]²` in it, clamped to
    /// the grid. NaN goes to the edge too (`max` and `min` return the other operand); the
    /// callers keep a NaN point's answer NaN.
    #[inline(always)]
    fn position(&self, x: T, z: T) -> (i32, i32, T, T) {
        let zero = T::zero();
        let last = |n: usize| T::of_i32(n as i32 - 1);
        let (u, v) = SampleRegion::to_grid(self.heading, x, z);
        let u = ((u - self.origin[0]) * self.inverse_spacing).max(zero).min(last(self.nx));
        let v = ((v - self.origin[1]) * self.inverse_spacing).max(zero).min(last(self.nz));
        let i = u.floor_to_i32_in_range().min(self.nx as i32 - 2);
        let j = v.floor_to_i32_in_range().min(self.nz as i32 - 2);
        (i, j, u - T::of_i32(i), v - T::of_i32(j))
    }

    /// Where the record of node `(i, j)` begins, by float arithmetic (exact: the records are
    /// fewer than 2²³ floats, `sample_airy` checks), which vectorises where integer products
    /// do not.
    #[inline(always)]
    fn first_record(&self, i: i32, j: i32) -> usize {
        let (nx, record) = (T::of_i32(self.nx as i32), T::of_i32(self.record as i32));
        ((T::of_i32(j) * nx + T::of_i32(i)) * record).floor_to_i32_in_range() as usize
    }

    /// The level above `zeta` (≤ 0), and the position `t ∈ [0, 1]` down to the next.
    #[inline(always)]
    fn level(&self, zeta: T) -> (i32, T) {
        let s = (-zeta * self.inverse_level_spacing).max(T::zero()).min(T::of_i32(self.levels as i32 - 1));
        let m = s.floor_to_i32_in_range().min(self.levels as i32 - 2).max(0);
        (m, (s - T::of_i32(m)).min(T::one()))
    }

    /// [`SampledWaves::cell`] of eight points, the arithmetic in lanes (vector code).
    #[inline(always)]
    fn cells_lanes(&self, x: &[T; QUERY_LANES], z: &[T; QUERY_LANES]) -> ([usize; QUERY_LANES], [[T; QUERY_LANES]; 4]) {
        // Loop by loop over the lanes, so that each vectorises.
        let zero = T::zero();
        let (mut fu, mut fv) = ([zero; QUERY_LANES], [zero; QUERY_LANES]);
        let (mut i, mut j) = ([0i32; QUERY_LANES], [0i32; QUERY_LANES]);
        for l in 0..QUERY_LANES {
            (i[l], j[l], fu[l], fv[l]) = self.position(x[l], z[l]);
        }
        let mut weights = [[zero; QUERY_LANES]; 4];
        for l in 0..QUERY_LANES {
            [weights[0][l], weights[1][l], weights[2][l], weights[3][l]] = bilinear(fu[l], fv[l]);
        }
        let mut first = [0usize; QUERY_LANES];
        for l in 0..QUERY_LANES {
            first[l] = self.first_record(i[l], j[l]);
        }
        (first, weights)
    }

    /// Bilinear elevations at eight points in their cells ([`SampledWaves::cells_lanes`]);
    /// a non-finite coordinate gives NaN.
    #[inline(always)]
    fn elevations_in_cells(
        &self,
        x: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        (first, weights): (&[usize; QUERY_LANES], &[[T; QUERY_LANES]; 4]),
        out: &mut [T; QUERY_LANES],
    ) {
        // The corners' values lane by lane (loads), then the weighted sums and the checks
        // across the lanes (vector code).
        let mut values = [[T::zero(); QUERY_LANES]; 4];
        for l in 0..QUERY_LANES {
            let [a, b, c, d] = self.corners(first[l]).map(|at| self.data[at]);
            (values[0][l], values[1][l], values[2][l], values[3][l]) = (a, b, c, d);
        }
        for l in 0..QUERY_LANES {
            let [a, b, c, d] = [values[0][l], values[1][l], values[2][l], values[3][l]];
            let e = weights[0][l] * a + weights[1][l] * b + weights[2][l] * c + weights[3][l] * d;
            // A non-finite coordinate reads the edge; answer NaN, as the direct sums would.
            out[l] = if x[l].is_finite_in_lanes() & z[l].is_finite_in_lanes() { e } else { T::lit(f64::NAN) };
        }
    }

    /// The records of a cell's four nodes from its first's.
    #[inline(always)]
    fn corners(&self, first: usize) -> [usize; 4] {
        let next_row = self.nx * self.record;
        [first, first + self.record, first + next_row, first + next_row + self.record]
    }

    /// [`SampledWaves::level`] of eight depths, in lanes.
    #[inline(always)]
    fn levels_lanes(&self, zeta: &[T; QUERY_LANES]) -> ([usize; QUERY_LANES], [T; QUERY_LANES]) {
        let (mut m, mut t) = ([0i32; QUERY_LANES], [T::zero(); QUERY_LANES]);
        for l in 0..QUERY_LANES {
            (m[l], t[l]) = self.level(zeta[l]);
        }
        (m.map(|m| m as usize), t)
    }

    /// `N` values from `offset` into levels `m[l]` and `m[l] + 1` at eight points, interpolated
    /// in their cells: `(upper[q][l], lower[q][l])`. With most of a level wanted, each node's
    /// two levels are read as one run (vector code over the run); a few values element by
    /// element.
    #[inline(always)]
    fn read_levels_lanes<const N: usize>(
        &self,
        m: &[usize; QUERY_LANES],
        offset: usize,
        first: &[usize; QUERY_LANES],
        weights: &[[T; QUERY_LANES]; 4],
    ) -> ([[T; QUERY_LANES]; N], [[T; QUERY_LANES]; N]) {
        let (mut upper, mut lower) = ([[T::zero(); QUERY_LANES]; N], [[T::zero(); QUERY_LANES]; N]);
        if 2 * N < self.per_level {
            // A few of each level's values (the pressure's two among the velocity's six):
            // both levels from one pass over the corners.
            for l in 0..QUERY_LANES {
                let start = self.level_offset(m[l]) + offset;
                for (c, record) in self.corners(first[l]).into_iter().enumerate() {
                    let w = weights[c][l];
                    let values = &self.data[record + start..record + start + self.per_level + N];
                    for q in 0..N {
                        upper[q][l] += w * values[q];
                        lower[q][l] += w * values[self.per_level + q];
                    }
                }
            }
            return (upper, lower);
        }
        for l in 0..QUERY_LANES {
            let start = self.level_offset(m[l]);
            let w = [weights[0][l], weights[1][l], weights[2][l], weights[3][l]];
            let run = match self.per_level {
                8 => self.run::<16>(first[l], start, &w),
                6 => pad(self.run::<12>(first[l], start, &w)),
                _ => pad(self.run::<4>(first[l], start, &w)),
            };
            for q in 0..N {
                upper[q][l] = run[offset + q];
                lower[q][l] = run[self.per_level + offset + q];
            }
        }
        (upper, lower)
    }

    /// [`WaterSurface::pressure_head_and_velocity_lanes`] of a grid holding both (the
    /// pressure's values at `pressure` in each level, the velocity's at `velocity`): each
    /// lane's two levels whole from one run over its cell's nodes, then the Hermite basis once
    /// per lane for every quantity. A group with no lane under water reads the top level
    /// alone: at `t = 0` the Hermite gives the level's values, so this is the general path's
    /// answer without its second level.
    #[inline(always)]
    fn heads_and_velocities(
        &self,
        (first, weights): (&[usize; QUERY_LANES], &[[T; QUERY_LANES]; 4]),
        y: &[T; QUERY_LANES],
        [pressure, velocity]: [usize; 2],
        heads: &mut [T; QUERY_LANES],
        velocities: &mut [Vector3<T>; QUERY_LANES],
    ) {
        // Loop by loop over the lanes: `array::from_fn` here stays a call per lane.
        let mut wet = [false; QUERY_LANES];
        for l in 0..QUERY_LANES {
            wet[l] = under_water(heads[l]);
        }
        let weights_of = |l: usize| [weights[0][l], weights[1][l], weights[2][l], weights[3][l]];
        if !wet.iter().any(|&w| w) {
            let top = self.level_offset(0) + velocity;
            for (l, u) in velocities.iter_mut().enumerate() {
                let run = self.run::<VELOCITY_PLANES>(first[l], top, &weights_of(l));
                *u = Vector3::new(run[0], run[4], run[2]) + self.current;
            }
            return;
        }
        let (mut eta, mut zeta) = ([T::zero(); QUERY_LANES], [T::zero(); QUERY_LANES]);
        for l in 0..QUERY_LANES {
            eta[l] = (y[l] - self.mean_level) - heads[l];
            // Zero at and above the surface, where both read the top level alone.
            zeta[l] = stretched_depth(heads[l], eta[l], self.depth);
        }
        let (m, t) = self.levels_lanes(&zeta);
        let mut runs = [[T::zero(); 2 * BOTH_PLANES]; QUERY_LANES];
        for (l, run) in runs.iter_mut().enumerate() {
            *run = self.run::<{ 2 * BOTH_PLANES }>(first[l], self.level_offset(m[l]), &weights_of(l));
        }
        // The basis by its four weights across the lanes (vector code), read per lane.
        let mut basis = [[T::zero(); QUERY_LANES]; 4];
        for l in 0..QUERY_LANES {
            let weights = hermite_basis(t[l], self.level_spacing);
            for (b, w) in basis.iter_mut().zip(weights) {
                b[l] = w;
            }
        }
        let (ux, uy, uz) = (velocity / 2, velocity / 2 + 2, velocity / 2 + 1);
        for l in 0..QUERY_LANES {
            let profiles = profiles_of_run(&runs[l], &[basis[0][l], basis[1][l], basis[2][l], basis[3][l]]);
            velocities[l] = Vector3::new(profiles[ux], profiles[uy], profiles[uz]) + self.current;
            if wet[l] {
                heads[l] = ((heads[l] + eta[l]) - profiles[pressure / 2]).min(T::zero());
            }
        }
    }

    /// Where level `m`'s values begin in a record.
    #[inline(always)]
    fn level_offset(&self, m: usize) -> usize {
        1 + m * self.per_level
    }

    /// `R` values from `start` of the four records of the cell whose first record is at
    /// `first` ([`SampledWaves::corner_values`]), weighted.
    #[inline(always)]
    fn run<const R: usize>(&self, first: usize, start: usize, weights: &[T; 4]) -> [T; R] {
        let mut out = [T::zero(); R];
        for (values, &w) in self.corner_values::<R>(first, start).into_iter().zip(weights) {
            for q in 0..R {
                out[q] += w * values[q];
            }
        }
        out
    }

    /// `R` values from `start` of each of the four records of the cell whose first record is
    /// at `first`, in [`SampledWaves::corners`]' order. A row's two nodes are one record
    /// apart: one slice of both, one bounds check (its split leaves the second node exactly
    /// `R` values, and `R ≤ record` is checked once, outside the lanes' loops).
    #[inline(always)]
    fn corner_values<const R: usize>(&self, first: usize, start: usize) -> [&[T; R]; 4] {
        let pair = |at: usize| {
            let both = &self.data[at + start..][..self.record + R];
            let (left, right) = both.split_at(self.record);
            let left: &[T; R] = left[..R].try_into().expect("R values");
            let right: &[T; R] = right.try_into().expect("R values");
            (left, right)
        };
        let [row, _, next_row, _] = self.corners(first);
        let ((a, b), (c, d)) = (pair(row), pair(next_row));
        [a, b, c, d]
    }

    /// [`hermite`] in lanes.
    #[inline(always)]
    fn hermite_lanes(
        &self,
        t: &[T; QUERY_LANES],
        (p0, s0): (&[T; QUERY_LANES], &[T; QUERY_LANES]),
        (p1, s1): (&[T; QUERY_LANES], &[T; QUERY_LANES]),
    ) -> [T; QUERY_LANES] {
        let mut out = [T::zero(); QUERY_LANES];
        for l in 0..QUERY_LANES {
            out[l] = hermite(t[l], self.level_spacing, p0[l], s0[l], p1[l], s1[l]);
        }
        out
    }

    fn check_time(&self, time: T) -> Result<(), WaterError> {
        super::require(
            time == self.time,
            "time",
            "sampled waves answer only at the time they were sampled at (sample again)",
        )
    }

    #[inline(always)]
    fn elevation_in(&self, x: T, z: T) -> T {
        let cell = self.cell(x, z);
        self.run::<1>(cell.first, 0, &cell.weights)[0]
    }

    /// The velocity at a point `height` above the surface, from the samples.
    #[inline(always)]
    fn velocity_in(&self, x: T, y: T, z: T, height: T) -> Vector3<T> {
        let Some(offset) = self.velocity else { return Vector3::repeat(T::lit(f64::NAN)) };
        let cell = self.cell(x, z);
        let eta = (y - self.mean_level) - height;
        let (m, t) = self.level(stretched_depth(height, eta, self.depth));
        let at = self.level_offset(m as usize) + offset;
        let upper = self.run::<VELOCITY_PLANES>(cell.first, at, &cell.weights);
        let lower = self.run::<VELOCITY_PLANES>(cell.first, at + self.per_level, &cell.weights);
        let d = self.level_spacing;
        let u = |q: usize| hermite(t, d, upper[q], upper[q + 1], lower[q], lower[q + 1]);
        Vector3::new(u(0), u(4), u(2)) + self.current
    }
}

impl<T: Real> WaterSurface<T> for SampledWaves<'_, T> {
    /// Bilinear in the cell; NaN at a non-finite point (as the direct sums give).
    fn elevation(&self, x: T, z: T, time: T) -> Result<T, WaterError> {
        self.check_time(time)?;
        Ok(if x.is_finite() && z.is_finite() { self.elevation_in(x, z) } else { T::lit(f64::NAN) })
    }

    /// Bilinear in the cell, lane by lane; a non-finite point gives a non-finite elevation.
    #[inline(always)]
    fn elevation_lanes(
        &self,
        x: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        out: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        self.check_time(time)?;
        let (first, weights) = self.cells_lanes(x, z);
        self.elevations_in_cells(x, z, (&first, &weights), out);
        Ok(())
    }

    /// The head `h + (η − η̄) − P(ζ)` under the surface, as the direct sums with the
    /// sampled `P` (nothing with the surface-following pressure).
    fn pressure_head_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        self.check_time(time)?;
        let Some(offset) = self.pressure else { return Ok(()) };
        let wet: [bool; QUERY_LANES] = core::array::from_fn(|l| under_water(heads[l]));
        if !wet.iter().any(|&w| w) {
            return Ok(());
        }
        // Every lane in vector code, the dry ones at the surface; only the wet take the head.
        let eta: [T; QUERY_LANES] = core::array::from_fn(|l| (y[l] - self.mean_level) - heads[l]);
        let zeta: [T; QUERY_LANES] = core::array::from_fn(|l| match wet[l] {
            true => stretched_depth(heads[l], eta[l], self.depth),
            false => T::zero(),
        });
        let (first, weights) = self.cells_lanes(x, z);
        let (m, t) = self.levels_lanes(&zeta);
        let (upper, lower) = self.read_levels_lanes::<PRESSURE_PLANES>(&m, offset, &first, &weights);
        let dynamic = self.hermite_lanes(&t, (&upper[0], &upper[1]), (&lower[0], &lower[1]));
        for l in 0..QUERY_LANES {
            if wet[l] {
                heads[l] = ((heads[l] + eta[l]) - dynamic[l]).min(T::zero());
            }
        }
        Ok(())
    }

    /// Both from one read of each lane's cell and levels, when the grid holds both the linear
    /// pressure and the velocity: the velocity at every lane (as
    /// [`SampledWaves::velocity_lanes`]), the head at the wet ones (as
    /// [`SampledWaves::pressure_head_lanes`], bit for bit: the same sums in the same order).
    /// Otherwise `Ok(false)`, as the default.
    ///
    /// Inlined into the step's height pass, so that the cells found there for the
    /// elevations are not found again here.
    #[inline(always)]
    fn pressure_head_and_velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
        velocities: &mut [Vector3<T>; QUERY_LANES],
    ) -> Result<bool, WaterError> {
        self.check_time(time)?;
        // With the surface-following pressure there is no read to share: a velocity at every
        // vertex would cost more than the scan for the wet triangles saves.
        let (Some(velocity), Some(pressure)) = (self.velocity, self.pressure) else {
            self.pressure_head_lanes(x, y, z, time, heads)?;
            return Ok(false);
        };
        debug_assert_eq!(self.per_level, BOTH_PLANES);
        let (first, weights) = self.cells_lanes(x, z);
        self.heads_and_velocities((&first, &weights), y, [pressure, velocity], heads, velocities);
        Ok(true)
    }

    /// The elevations, heads and velocities from one search for each lane's cell (the
    /// calls apart find it twice), when the grid holds both the linear pressure and the
    /// velocity; otherwise the calls apart. The same bits as the calls apart.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn elevation_head_and_velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        level: T,
        rise: &[T; QUERY_LANES],
        eta: &mut [T; QUERY_LANES],
        heads: &mut [T; QUERY_LANES],
        velocities: &mut [Vector3<T>; QUERY_LANES],
    ) -> Result<bool, WaterError> {
        let (Some(velocity), Some(pressure)) = (self.velocity, self.pressure) else {
            return elevation_head_and_velocity_apart(self, x, y, z, time, level, rise, eta, heads, velocities);
        };
        self.check_time(time)?;
        let (first, weights) = self.cells_lanes(x, z);
        self.elevations_in_cells(x, z, (&first, &weights), eta);
        *heads = heights_above_surface(level, rise, eta);
        self.heads_and_velocities((&first, &weights), y, [pressure, velocity], heads, velocities);
        Ok(true)
    }

    fn velocity(&self, point: &Point3<T>, time: T) -> Vector3<T> {
        if time != self.time {
            return Vector3::repeat(T::lit(f64::NAN));
        }
        let height = point.y - self.elevation_in(point.x, point.z);
        self.velocity_in(point.x, point.y, point.z, height)
    }

    fn velocity_at(&self, point: &Point3<T>, height: T, time: T) -> Vector3<T> {
        if time != self.time {
            return Vector3::repeat(T::lit(f64::NAN));
        }
        self.velocity_in(point.x, point.y, point.z, height)
    }

    fn velocity_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        heights: &[T; QUERY_LANES],
        time: T,
        out: &mut [Vector3<T>; QUERY_LANES],
    ) {
        let Some(offset) = self.velocity.filter(|_| time == self.time) else {
            *out = [Vector3::repeat(T::lit(f64::NAN)); QUERY_LANES];
            return;
        };
        let zeta: [T; QUERY_LANES] =
            core::array::from_fn(|l| stretched_depth(heights[l], (y[l] - self.mean_level) - heights[l], self.depth));
        let (first, weights) = self.cells_lanes(x, z);
        let (m, t) = self.levels_lanes(&zeta);
        let (upper, lower) = self.read_levels_lanes::<VELOCITY_PLANES>(&m, offset, &first, &weights);
        let u = |q: usize| self.hermite_lanes(&t, (&upper[q], &upper[q + 1]), (&lower[q], &lower[q + 1]));
        let (ux, uz, uy) = (u(0), u(2), u(4));
        for l in 0..QUERY_LANES {
            out[l] = Vector3::new(ux[l], uy[l], uz[l]) + self.current;
        }
    }

    /// The lowest and highest sampled elevation, widened for the interpolation's rounding:
    /// tighter than the waves' own `η̄ ± Σ aᵢ`, so more dry blocks are skipped.
    fn elevation_bounds(&self) -> Option<(T, T)> {
        Some(self.bounds)
    }
}
