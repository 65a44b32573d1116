//! The water queries the steps use besides `elevation`: the height field's batched queries
//! (`elevations`, `elevation_lanes`) give the point query's heights to the bit, errors
//! included; every surface's `elevation_bounds` hold wherever it is asked; and the blocks the
//! step without pieces skips above the water's highest elevation change no bit of its result;
//! nor does the deep-water waves' (or their sampled grid's) answering heads and velocities in
//! one query.

use hull_core::nalgebra::{Isometry3, Point3, Vector3};
use hull_core::water::{
    AiryWaves, EdgePolicy, FlatWater, GerstnerWaves, HeightField, QUERY_LANES, SampleRegion, SeaState, WaterSurface,
    WaveComponent, WithCurrent,
};
use hull_core::{
    BodyMotion, BodyPose, Fluid, HydrodynamicParams, OwnedHull, Real, Scratch, StepInput, WaterError, WaterForces,
    shapes,
};
use hull_validation::Rng;

fn grid<T: Real>(edge: EdgePolicy) -> HeightField<T, Vec<T>> {
    let mut grid = HeightField::allocate(33, 21, [T::lit(-4.0), T::lit(-2.5)], T::lit(0.25), T::zero()).unwrap();
    grid.fill(|x, z| T::lit(0.3) * (T::lit(1.3) * x).sin() * (T::lit(0.8) * z).cos() + T::lit(0.05) * x).unwrap();
    grid.with_edge_policy(edge)
}

/// Points inside the grid, on its nodes and edges, and (with `outside`) beyond it.
fn points<T: Real>(rng: &mut Rng, count: usize, outside: bool) -> Vec<Point3<T>> {
    let (lo_x, hi_x, lo_z, hi_z) = if outside { (-6.0, 6.0, -4.0, 4.0) } else { (-4.0, 4.0, -2.5, 2.5) };
    (0..count)
        .map(|i| {
            let (x, z) = match i % 5 {
                // Exactly on a node, where the floor must not round up.
                0 => (-4.0 + 0.25 * (i % 33) as f64, -2.5 + 0.25 * (i % 21) as f64),
                1 => (4.0, rng.range(lo_z, hi_z)),
                _ => (rng.range(lo_x, hi_x), rng.range(lo_z, hi_z)),
            };
            Point3::new(T::lit(x), T::lit(rng.range(-1.0, 1.0)), T::lit(z))
        })
        .collect()
}

/// `elevations` and `elevation_lanes` against `elevation`, point by point, bit for bit.
fn assert_batches_match<T: Real>(water: &HeightField<T, Vec<T>>, points: &[Point3<T>]) {
    let pointwise: Vec<Result<T, WaterError>> = points.iter().map(|p| water.elevation(p.x, p.z, T::zero())).collect();
    let mut batch = vec![T::zero(); points.len()];
    match water.elevations(points, T::zero(), &mut batch) {
        Ok(()) => {
            for (i, (b, p)) in batch.iter().zip(&pointwise).enumerate() {
                assert_eq!(Ok(*b), *p, "elevations, point {i}");
            }
        }
        // The batch stops at the first point the pointwise query refuses, with its error.
        Err(e) => assert_eq!(Some(&Err(e)), pointwise.iter().find(|r| r.is_err()), "elevations' error"),
    }
    for (chunk, expected) in points.chunks_exact(QUERY_LANES).zip(pointwise.chunks_exact(QUERY_LANES)) {
        let x = std::array::from_fn(|l| chunk[l].x);
        let z = std::array::from_fn(|l| chunk[l].z);
        let mut out = [T::zero(); QUERY_LANES];
        match water.elevation_lanes(&x, &z, T::zero(), &mut out) {
            Ok(()) => assert!(out.iter().zip(expected).all(|(o, e)| Ok(*o) == *e), "lanes {out:?} vs {expected:?}"),
            Err(e) => assert_eq!(Some(&Err(e)), expected.iter().find(|r| r.is_err()), "lanes' error"),
        }
    }
}

#[test]
fn batched_height_field_queries_give_the_point_query_to_the_bit() {
    let mut rng = Rng(11);
    for count in [1, 7, 8, 9, 64, 1001] {
        for (outside, edge) in [(false, EdgePolicy::Error), (true, EdgePolicy::Error), (true, EdgePolicy::Clamp)] {
            assert_batches_match(&grid::<f64>(edge), &points(&mut rng, count, outside));
            assert_batches_match(&grid::<f32>(edge), &points(&mut rng, count, outside));
        }
    }
    // A non-finite coordinate in a batch of eight: the point query's error, in lanes too.
    let water = grid::<f64>(EdgePolicy::Clamp);
    let mut bad = points::<f64>(&mut rng, 8, false);
    bad[5].z = f64::NAN;
    assert_batches_match(&water, &bad);
    let mut out = [0.0; QUERY_LANES];
    let (x, z) = (std::array::from_fn(|l| bad[l].x), std::array::from_fn(|l| bad[l].z));
    let err = water.elevation_lanes(&x, &z, 0.0, &mut out).unwrap_err();
    assert_eq!(err, WaterError::NonFiniteQuery);
}

/// Every elevation asked at `count` random points and times lies within the bounds.
fn assert_bounds_hold<T: Real, W: WaterSurface<T>>(name: &str, water: &W, rng: &mut Rng, extent: f64, count: usize) {
    let (lo, hi) = water.elevation_bounds().unwrap_or_else(|| panic!("{name}: no bounds"));
    for _ in 0..count {
        let (x, z, t) = (rng.range(-extent, extent), rng.range(-extent, extent), rng.range(0.0, 600.0));
        let eta = water.elevation(T::lit(x), T::lit(z), T::lit(t)).unwrap();
        assert!(lo <= eta && eta <= hi, "{name}: η({x}, {z}, {t}) = {eta:?} outside [{lo:?}, {hi:?}]");
    }
}

#[test]
fn elevation_bounds_hold_everywhere_and_are_tight() {
    let mut rng = Rng(12);
    fn components<T: Real>() -> [WaveComponent<T>; 3] {
        [(0.6, 14.0, 0.3, 0.0), (0.25, 6.0, 1.7, 1.0), (0.1, 3.0, -0.4, 2.5)].map(|(a, l, d, p)| {
            WaveComponent::new(T::lit(a), T::lit(l), T::lit(d), T::lit(p), None, T::lit(9.81)).unwrap()
        })
    }
    let airy = AiryWaves::new(components::<f64>(), 0.4, None).unwrap();
    assert_bounds_hold("airy", &airy, &mut rng, 200.0, 20_000);
    let (lo, hi) = airy.elevation_bounds().unwrap();
    assert!((hi - 1.35).abs() < 1e-12 && (lo + 0.55).abs() < 1e-12, "airy: [{lo}, {hi}] for 0.4 ± 0.95");
    // Where the components line up the surface reaches its bound: at x = z = t = 0 every
    // phase is its own, so the crest of one tall component comes within rounding of it.
    let one = AiryWaves::new([WaveComponent::new(0.5, 10.0, 0.0, 0.0, None, 9.81).unwrap()], 0.0, None).unwrap();
    let (_, hi) = one.elevation_bounds().unwrap();
    assert!(hi - one.elevation(0.0, 0.0, 0.0).unwrap() < 1e-14, "a crest at its bound");
    let gerstner = GerstnerWaves::new(components::<f64>(), -0.2, 0.8).unwrap();
    assert_bounds_hold("gerstner", &gerstner, &mut rng, 200.0, 5_000);
    let sea = SeaState::jonswap(3.0, 9.0, 3.3).with_seed(7).airy::<f64>(48).unwrap();
    assert_bounds_hold("sea state", &sea, &mut rng, 500.0, 20_000);
    let f32_airy = AiryWaves::new(components::<f32>(), 0.4f32, None).unwrap();
    assert_bounds_hold("airy f32", &f32_airy, &mut rng, 200.0, 20_000);
    assert_bounds_hold("current", &WithCurrent::new(airy, Vector3::new(1.0, 0.0, 0.0)), &mut rng, 50.0, 1_000);
    assert_eq!(FlatWater::new(-0.75).elevation_bounds(), Some((-0.75, -0.75)));
    // The grid: the node heights' range, from the clamped edges too.
    let clamped = grid::<f64>(EdgePolicy::Clamp);
    assert_bounds_hold("grid", &clamped, &mut rng, 8.0, 20_000);
    let nodes = clamped.heights();
    let (min, max) = nodes.iter().fold((f64::MAX, f64::MIN), |(a, b), &h| (a.min(h), b.max(h)));
    let (lo, hi) = clamped.elevation_bounds().unwrap();
    assert!(min - lo < 1e-12 && hi - max < 1e-12 && lo <= min && max <= hi, "[{lo}, {hi}] vs nodes [{min}, {max}]");
    assert_bounds_hold("grid f32", &grid::<f32>(EdgePolicy::Clamp), &mut rng, 8.0, 20_000);
    // Edited nodes count once the planes are: until then the queries use the old planes.
    let mut edited = grid::<f64>(EdgePolicy::Clamp);
    edited.heights_mut()[100] = 3.0;
    assert!(edited.elevation_bounds().unwrap().1 < 1.0);
    edited.update_planes().unwrap();
    assert!(edited.elevation_bounds().unwrap().1 >= 3.0);
    edited.heights_mut()[7] = f64::NAN;
    assert!(edited.update_planes().is_err());
    assert_eq!(edited.elevation_bounds(), None, "no bounds from a non-finite node");
}

/// A surface that hides its bounds: the steps then take every block through the lanes.
struct WithoutBounds<W>(W);

impl<T: Real, W: WaterSurface<T>> WaterSurface<T> for WithoutBounds<W> {
    fn elevation(&self, x: T, z: T, time: T) -> Result<T, WaterError> {
        self.0.elevation(x, z, time)
    }
    fn elevations(&self, points: &[Point3<T>], time: T, out: &mut [T]) -> Result<(), WaterError> {
        self.0.elevations(points, time, out)
    }
    fn elevation_lanes(
        &self,
        x: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        out: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        self.0.elevation_lanes(x, z, time, out)
    }
    fn pressure_head_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        self.0.pressure_head_lanes(x, y, z, time, heads)
    }
    fn pressure_heads(&self, points: &[Point3<T>], time: T, heads: &mut [T]) -> Result<(), WaterError> {
        self.0.pressure_heads(points, time, heads)
    }
    fn velocity(&self, point: &Point3<T>, time: T) -> Vector3<T> {
        self.0.velocity(point, time)
    }
    fn velocity_at(&self, point: &Point3<T>, height: T, time: T) -> Vector3<T> {
        self.0.velocity_at(point, height, time)
    }
    fn uniform_velocity(&self) -> Option<Vector3<T>> {
        self.0.uniform_velocity()
    }
}

fn same_bits(a: &WaterForces<f64>, b: &WaterForces<f64>) -> bool {
    let bits = |w: &WaterForces<f64>| {
        let mut v: Vec<u64> = w.force.iter().chain(w.torque.iter()).map(|c| c.to_bits()).collect();
        for (_, kind) in w.breakdown.iter() {
            v.extend(kind.force.iter().chain(kind.torque.iter()).map(|c| c.to_bits()));
        }
        v.extend([w.wetted_area.to_bits(), w.waterline_length.to_bits()]);
        v
    };
    bits(a) == bits(b)
}

#[test]
fn skipping_the_blocks_above_the_highest_water_changes_no_bit() {
    let hull: OwnedHull<f64> = shapes::wigley(12.0, 1.4, 0.8, 0.5, 40, 10).unwrap();
    let view = hull.as_hull();
    let fluid = Fluid::sea_water();
    let params = HydrodynamicParams::default();
    let airy = AiryWaves::new([WaveComponent::new(0.3f64, 15.0, 0.4, 0.0, None, 9.81).unwrap()], 0.0, None).unwrap();
    let mut field = HeightField::allocate(97, 97, [-12.0, -12.0], 0.25, 0.0).unwrap();
    field.follow(0.0, 0.0, &airy, 3.0).unwrap();
    let mut rng = Rng(13);
    let (mut with_bounds, mut without_bounds) = (Scratch::new(&view), Scratch::new(&view));
    let highest: f64 = field.elevation_bounds().unwrap().1.max(airy.elevation_bounds().unwrap().1);
    let mut poses_with_dry_parts = 0;
    for step in 0..40 {
        let heave = rng.range(-0.6, 0.3);
        let pose = BodyPose::new(
            Isometry3::new(
                Vector3::new(rng.range(-1.0, 1.0), heave, rng.range(-1.0, 1.0)),
                Vector3::new(rng.range(-0.3, 0.3), rng.range(-3.0, 3.0), rng.range(-0.2, 0.2)),
            ),
            view.properties().centroid,
        );
        let motion = BodyMotion {
            linear_velocity: Vector3::new(rng.range(-3.0, 3.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)),
            angular_velocity: Vector3::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5), rng.range(-0.5, 0.5)),
            mass: 4000.0,
        };
        // Not vacuous: part of the hull is above the highest water, where blocks are skipped.
        let top = view.vertices().iter().map(|v| (pose.position * v).y).fold(f64::MIN, f64::max);
        poses_with_dry_parts += usize::from(top > highest + 0.2);
        let time = 3.0 + 0.05 * step as f64;
        let grid_with = with_bounds.compute(
            &view,
            &StepInput::new(pose, &field).time(time).dt(0.05).motion(motion).fluid(fluid).params(params),
        );
        let grid_without = without_bounds.compute(
            &view,
            &StepInput::new(pose, &WithoutBounds(&field))
                .time(time)
                .dt(0.05)
                .motion(motion)
                .fluid(fluid)
                .params(params),
        );
        assert!(same_bits(&grid_with.unwrap(), &grid_without.unwrap()), "grid, step {step}");
        let a = with_bounds.compute(&view, &StepInput::new(pose, &airy).time(time).fluid(fluid)).unwrap();
        let b = without_bounds
            .compute(&view, &StepInput::new(pose, &WithoutBounds(&airy)).time(time).fluid(fluid))
            .unwrap();
        assert!(same_bits(&a, &b), "airy, step {step}");
    }
    assert!(poses_with_dry_parts >= 30, "{poses_with_dry_parts} of 40 poses reach above the water");
}

/// A surface whose bounds say 0.1 m while it rises to 0.3 m: the steps without pieces, which
/// would skip blocks on its word, report it instead of a wrong force.
struct LyingBounds(AiryWaves<f64, [WaveComponent<f64>; 1]>);

impl WaterSurface<f64> for LyingBounds {
    fn elevation(&self, x: f64, z: f64, time: f64) -> Result<f64, WaterError> {
        self.0.elevation(x, z, time)
    }
    fn elevation_bounds(&self) -> Option<(f64, f64)> {
        Some((-0.1, 0.1))
    }
}

#[test]
fn a_surface_above_its_own_bounds_is_an_error() {
    use hull_core::{StepError, WaterError as E};
    let hull: OwnedHull<f64> = shapes::icosphere(1.0, 3).unwrap();
    let view = hull.as_hull();
    let fluid = Fluid::sea_water();
    let water =
        LyingBounds(AiryWaves::new([WaveComponent::new(0.3, 10.0, 0.0, 0.0, None, 9.81).unwrap()], 0.0, None).unwrap());
    let pose = BodyPose::new(Isometry3::translation(0.0, 0.0, 0.0), Point3::origin());
    let mut scratch = Scratch::new(&view);
    let e = scratch.compute(&view, &StepInput::new(pose, &water).fluid(fluid)).unwrap_err();
    let StepError::Water(E::AboveElevationBounds { vertex, elevation, highest }) = e else { panic!("{e:?}") };
    assert_eq!(highest, 0.1);
    assert!(elevation > 0.1, "{elevation}");
    // The vertex named is the first one whose elevation exceeds the bound.
    let first = view.vertices().iter().position(|v| water.elevation(v.x, v.z, 0.0).unwrap() > 0.1);
    assert_eq!(Some(vertex), first);
    assert!(e.to_string().contains("elevation_bounds"), "{e}");
    // One pass: keeping the pieces trusts the bounds too, and says so the same way.
    assert_eq!(scratch.compute_with_pieces(&view, &StepInput::new(pose, &water).fluid(fluid)).unwrap_err(), e);
}

/// The waves' lanes give the point queries' values to the bit: `elevation_lanes` and
/// `elevations` against `elevation`, `velocity_lanes` against `velocity_at` (deep and finite
/// depth, with a current), `pressure_head_lanes` against `pressure_heads`, and
/// `pressure_head_and_velocity_lanes` against the two apart, in f32 and f64,
/// at phases within the polynomial code's range and beyond it (libm's).
#[test]
fn wave_lanes_give_the_point_queries_bits() {
    fn check<T: Real>(scale: f64) {
        let comps = |depth: Option<f64>| -> Vec<WaveComponent<T>> {
            [(0.6, 14.0, 0.3, 0.0), (0.25, 6.0, 1.7, 1.0), (0.1, 3.0, -0.4, 2.5)]
                .iter()
                .map(|&(a, l, d, p)| {
                    WaveComponent::new(T::lit(a), T::lit(l), T::lit(d), T::lit(p), depth.map(T::lit), T::lit(9.81))
                        .unwrap()
                })
                .collect()
        };
        let deep = AiryWaves::new(comps(None), T::lit(0.1), None).unwrap();
        let finite = AiryWaves::new(comps(Some(6.0)), T::lit(0.1), Some(T::lit(6.0))).unwrap();
        let current = WithCurrent::new(deep.clone(), Vector3::new(T::lit(0.5), T::zero(), T::lit(-0.2)));
        let mut rng = Rng(31);
        for round in 0..200 {
            let t = T::lit(rng.range(0.0, 30.0) * scale);
            let p: [Point3<T>; QUERY_LANES] = core::array::from_fn(|_| {
                Point3::new(
                    T::lit(rng.range(-40.0, 40.0) * scale),
                    T::lit(rng.range(-3.0, 1.0)),
                    T::lit(rng.range(-40.0, 40.0) * scale),
                )
            });
            let (x, y, z) = (p.map(|p| p.x), p.map(|p| p.y), p.map(|p| p.z));
            for (name, water) in [("deep", &deep), ("finite", &finite)] {
                let mut lanes = [T::zero(); QUERY_LANES];
                water.elevation_lanes(&x, &z, t, &mut lanes).unwrap();
                let mut batch = [T::zero(); QUERY_LANES];
                water.elevations(&p, t, &mut batch).unwrap();
                let heights: [T; QUERY_LANES] = core::array::from_fn(|l| p[l].y - lanes[l]);
                for l in 0..QUERY_LANES {
                    let one = water.elevation(x[l], z[l], t).unwrap();
                    assert_eq!((lanes[l], batch[l]), (one, one), "{name} elevation, round {round}");
                }
                let mut u = [Vector3::zeros(); QUERY_LANES];
                water.velocity_lanes(&x, &y, &z, &heights, t, &mut u);
                for l in 0..QUERY_LANES {
                    assert_eq!(u[l], water.velocity_at(&p[l], heights[l], t), "{name} velocity, round {round}");
                }
                let mut heads = heights;
                water.pressure_head_lanes(&x, &y, &z, t, &mut heads).unwrap();
                for l in 0..QUERY_LANES {
                    let mut one = [heights[l]];
                    water.pressure_heads(&p[l..=l], t, &mut one).unwrap();
                    assert_eq!(heads[l], one[0], "{name} head, round {round}");
                }
                // Both at once: deep water answers both, the same bits as apart; finite depth
                // declines and gives the head alone. Also a group wholly above the surface.
                for lift in [0.0, 5.0] {
                    let above: [T; QUERY_LANES] = core::array::from_fn(|l| heights[l] + T::lit(lift));
                    let y_above: [T; QUERY_LANES] = core::array::from_fn(|l| y[l] + T::lit(lift));
                    let (mut apart, mut both) = (above, above);
                    water.pressure_head_lanes(&x, &y_above, &z, t, &mut apart).unwrap();
                    let mut u_apart = [Vector3::zeros(); QUERY_LANES];
                    water.velocity_lanes(&x, &y_above, &z, &above, t, &mut u_apart);
                    let mut u_both = [Vector3::repeat(T::lit(7.0)); QUERY_LANES];
                    let answered = water.pressure_head_and_velocity_lanes(&x, &y_above, &z, t, &mut both, &mut u_both);
                    assert_eq!(answered.unwrap(), name == "deep", "{name}, round {round}");
                    assert_eq!(both, apart, "{name} heads with velocities, round {round}, lift {lift}");
                    let expected = if name == "deep" { u_apart } else { [Vector3::repeat(T::lit(7.0)); QUERY_LANES] };
                    assert_eq!(u_both, expected, "{name} velocities with heads, round {round}, lift {lift}");
                }
            }
            let heights: [T; QUERY_LANES] = core::array::from_fn(|l| p[l].y - deep.elevation(x[l], z[l], t).unwrap());
            let mut u = [Vector3::zeros(); QUERY_LANES];
            current.velocity_lanes(&x, &y, &z, &heights, t, &mut u);
            for l in 0..QUERY_LANES {
                assert_eq!(u[l], current.velocity_at(&p[l], heights[l], t));
            }
        }
    }
    // Ordinary phases, and positions and times large enough that some phases take libm's path.
    check::<f64>(1.0);
    check::<f32>(1.0);
    check::<f64>(2.0e4);
    check::<f32>(300.0);
}

/// Waves with every query forwarded but `pressure_head_and_velocity_lanes`, so that the step
/// asks the velocities apart, at the vertices of the wet triangles only.
struct HeadsApart<W>(W);

impl<T: Real, W: WaterSurface<T>> WaterSurface<T> for HeadsApart<W> {
    fn elevation(&self, x: T, z: T, time: T) -> Result<T, WaterError> {
        self.0.elevation(x, z, time)
    }
    fn elevations(&self, points: &[Point3<T>], time: T, out: &mut [T]) -> Result<(), WaterError> {
        self.0.elevations(points, time, out)
    }
    fn elevation_lanes(
        &self,
        x: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        out: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        self.0.elevation_lanes(x, z, time, out)
    }
    fn elevation_bounds(&self) -> Option<(T, T)> {
        self.0.elevation_bounds()
    }
    fn pressure_head_lanes(
        &self,
        x: &[T; QUERY_LANES],
        y: &[T; QUERY_LANES],
        z: &[T; QUERY_LANES],
        time: T,
        heads: &mut [T; QUERY_LANES],
    ) -> Result<(), WaterError> {
        self.0.pressure_head_lanes(x, y, z, time, heads)
    }
    fn pressure_heads(&self, points: &[Point3<T>], time: T, heads: &mut [T]) -> Result<(), WaterError> {
        self.0.pressure_heads(points, time, heads)
    }
    fn velocity(&self, point: &Point3<T>, time: T) -> Vector3<T> {
        self.0.velocity(point, time)
    }
    fn velocity_at(&self, point: &Point3<T>, height: T, time: T) -> Vector3<T> {
        self.0.velocity_at(point, height, time)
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
        self.0.velocity_lanes(x, y, z, heights, time, out)
    }
    fn uniform_velocity(&self) -> Option<Vector3<T>> {
        self.0.uniform_velocity()
    }
}

/// Deep-water waves summed at the vertices answer the heads and velocities in one sum; the
/// step's forces are the same bits as with the velocities asked apart at the wet triangles'
/// vertices, every force on, in f64 and f32, over poses from dry to deep and fast motions;
/// also under a current's wrapper.
#[test]
fn heads_and_velocities_in_one_sum_change_no_bit_of_the_step() {
    fn check<T: Real>() -> usize {
        let hull: OwnedHull<T> = shapes::wigley(T::lit(5.0), T::lit(1.4), T::lit(0.4), T::lit(0.5), 20, 8).unwrap();
        let view = hull.as_hull();
        let sea = SeaState::jonswap(0.8, 4.5, 3.3)
            .with_spreading(6.0)
            .with_seed(3)
            .airy::<T>(16)
            .unwrap()
            .with_sampling(hull_core::water::WaveSampling::Direct)
            .unwrap();
        let current = WithCurrent::new(sea.clone(), Vector3::new(T::lit(0.8), T::zero(), T::lit(-0.5)));
        let (apart, current_apart) = (HeadsApart(sea.clone()), HeadsApart(current.clone()));
        let params = HydrodynamicParams::<T>::default();
        let (mut a, mut b) = (Scratch::new(&view), Scratch::new(&view));
        let (mut c, mut d) = (Scratch::new(&view), Scratch::new(&view));
        let mut rng = Rng(41);
        let mut wet_and_dry = 0;
        for step in 0..60 {
            let pose = BodyPose::new(
                Isometry3::new(
                    Vector3::new(
                        T::lit(rng.range(-5.0, 5.0)),
                        T::lit(rng.range(-1.2, 0.9)),
                        T::lit(rng.range(-5.0, 5.0)),
                    ),
                    Vector3::new(
                        T::lit(rng.range(-0.6, 0.6)),
                        T::lit(rng.range(-3.0, 3.0)),
                        T::lit(rng.range(-0.3, 0.3)),
                    ),
                ),
                view.properties().centroid,
            );
            let motion = BodyMotion {
                linear_velocity: Vector3::new(
                    T::lit(rng.range(-8.0, 8.0)),
                    T::lit(rng.range(-2.0, 2.0)),
                    T::lit(rng.range(-2.0, 2.0)),
                ),
                angular_velocity: Vector3::new(
                    T::lit(rng.range(-6.0, 6.0)),
                    T::lit(rng.range(-6.0, 6.0)),
                    T::lit(rng.range(-6.0, 6.0)),
                ),
                mass: T::lit(1200.0),
            };
            let time = T::lit(0.1 * step as f64);
            let run = |w: &dyn WaterSurface<T>, s: &mut Scratch<T>| {
                s.compute(
                    &view,
                    &StepInput::new(pose, w).time(time).dt(T::lit(1.0 / 30.0)).motion(motion).params(params),
                )
            };
            // Each scratch keeps its own slamming history, stepped alike.
            let fused = run(&sea, &mut a).unwrap();
            let separate = run(&apart, &mut b).unwrap();
            assert_eq!(bits(&fused), bits(&separate), "step {step}");
            // The current's wrapper forwards the one sum and adds its current to it.
            let with_current = run(&current, &mut c).unwrap();
            assert_eq!(bits(&with_current), bits(&run(&current_apart, &mut d).unwrap()), "current, step {step}");
            if fused.wetted_area > T::zero() {
                assert_ne!(bits(&with_current), bits(&fused), "the current changes the drag, step {step}");
            }
            let area = view.properties().area;
            wet_and_dry +=
                usize::from(fused.wetted_area > T::lit(0.05) * area && fused.wetted_area < T::lit(0.95) * area);
        }
        wet_and_dry
    }
    fn bits<T: Real>(w: &WaterForces<T>) -> Vec<u64> {
        let mut v: Vec<T> = w.force.iter().chain(w.torque.iter()).copied().collect();
        for (_, kind) in w.breakdown.iter() {
            v.extend(kind.force.iter().chain(kind.torque.iter()));
        }
        v.extend([w.wetted_area, w.waterline_length]);
        v.iter().map(|c| c.to_f64().to_bits()).collect()
    }
    // Not vacuous: most poses are partly under water, where both paths have work to do.
    assert!(check::<f64>() >= 30);
    assert!(check::<f32>() >= 30);
}

/// `water`'s `elevation_head_and_velocity_lanes` at the points `(x, level + rise, z)` at
/// `t` against `elevation_lanes`, the heights `(level − η) + rise` and
/// `pressure_head_and_velocity_lanes`, to the bit; both answer `answers`. Returns the heads.
fn whole_query_against_apart<T: Real, W: WaterSurface<T> + ?Sized>(
    water: &W,
    (x, z, t): (&[T; QUERY_LANES], &[T; QUERY_LANES], T),
    (level, rise): (T, &[T; QUERY_LANES]),
    answers: bool,
    what: &str,
) -> [T; QUERY_LANES] {
    let y: [T; QUERY_LANES] = core::array::from_fn(|l| level + rise[l]);
    let mut eta_apart = [T::zero(); QUERY_LANES];
    water.elevation_lanes(x, z, t, &mut eta_apart).unwrap();
    let mut heads_apart: [T; QUERY_LANES] = core::array::from_fn(|l| (level - eta_apart[l]) + rise[l]);
    let mut u_apart = [Vector3::repeat(T::lit(3.0)); QUERY_LANES];
    let answered_apart = water.pressure_head_and_velocity_lanes(x, &y, z, t, &mut heads_apart, &mut u_apart).unwrap();
    let (mut eta, mut heads, mut u) =
        ([T::zero(); QUERY_LANES], [T::zero(); QUERY_LANES], [Vector3::repeat(T::lit(3.0)); QUERY_LANES]);
    let answered =
        water.elevation_head_and_velocity_lanes(x, &y, z, t, level, rise, &mut eta, &mut heads, &mut u).unwrap();
    assert_eq!((answered, answered_apart), (answers, answers), "{what}");
    assert_eq!(eta, eta_apart, "{what}: elevations");
    assert_eq!(heads, heads_apart, "{what}: heads");
    assert_eq!(u, u_apart, "{what}: velocities");
    heads
}

/// `elevation_head_and_velocity_lanes` against `elevation_lanes`, the heights and
/// `pressure_head_and_velocity_lanes` (and, where those decline, `pressure_head_lanes`) to
/// the bit: deep water with fewer components than the query keeps the sines of and with more,
/// finite depth, the surface-following pressure, and a current's wrapper, in f64 and f32.
#[test]
fn the_whole_vertex_query_gives_the_queries_apart_bits() {
    fn check<T: Real>() {
        let sea = |n: usize| SeaState::jonswap(1.5, 6.0, 3.3).with_spreading(4.0).with_seed(n as u64);
        let deep_few = sea(8).airy::<T>(8).unwrap();
        let deep_many = sea(48).airy::<T>(48).unwrap();
        let finite = sea(16).with_depth(6.0).airy::<T>(16).unwrap();
        let surface = deep_few.clone().with_pressure(hull_core::water::WavePressure::SurfaceFollowing);
        let current = WithCurrent::new(deep_many.clone(), Vector3::new(T::lit(0.4), T::zero(), T::lit(0.9)));
        let waters: [(&str, &dyn WaterSurface<T>, bool); 5] = [
            ("deep, 8", &deep_few, true),
            ("deep, 48", &deep_many, true),
            ("finite", &finite, false),
            ("surface-following", &surface, false),
            ("current", &current, true),
        ];
        let mut rng = Rng(77);
        for round in 0..100 {
            let t = T::lit(rng.range(0.0, 60.0));
            let level = T::lit(rng.range(-1.0, 1.0));
            let rise: [T; QUERY_LANES] = core::array::from_fn(|_| T::lit(rng.range(-3.0, 2.5)));
            let x: [T; QUERY_LANES] = core::array::from_fn(|_| T::lit(rng.range(-50.0, 50.0)));
            let z: [T; QUERY_LANES] = core::array::from_fn(|_| T::lit(rng.range(-50.0, 50.0)));
            for &(name, water, answers) in &waters {
                whole_query_against_apart(
                    water,
                    (&x, &z, t),
                    (level, &rise),
                    answers,
                    &format!("{name}, round {round}"),
                );
            }
        }
    }
    check::<f64>();
    check::<f32>();
}

/// The same of waves sampled on a grid: one search for each lane's cell serves the
/// elevation, the head and the velocity where the grid holds the linear pressure and the
/// velocity (with and without a current); without the velocity, or with the
/// surface-following pressure, the calls apart. Wet, dry and straddling groups, points off
/// the grid (which read its edge), in f64 and f32.
#[test]
fn a_sampled_grid_gives_the_whole_vertex_query_the_queries_apart_bits() {
    fn check<T: Real>() -> usize {
        let deep = SeaState::jonswap(1.5, 6.0, 3.3).with_spreading(4.0).with_seed(5).airy::<T>(32).unwrap();
        let surface = deep.clone().with_pressure(hull_core::water::WavePressure::SurfaceFollowing);
        let lit = T::lit;
        let region = |velocity| SampleRegion {
            min: Point3::new(lit(-6.0), lit(-2.0), lit(-1.5)),
            max: Point3::new(lit(6.0), lit(1.0), lit(1.5)),
            heading: [lit(0.8), lit(0.6)],
            points: 5000,
            velocity,
        };
        let mut data = vec![T::zero(); hull_core::step::wave_grid_len(5000)];
        let mut rng = Rng(91);
        let mut wet_groups = 0;
        for round in 0..30 {
            let t = lit(rng.range(0.0, 60.0));
            for (name, waves, velocity, answers, current) in [
                ("linear, velocity", &deep, true, true, false),
                ("linear, velocity, current", &deep, true, true, true),
                ("linear, no velocity", &deep, false, false, false),
                ("surface-following", &surface, true, false, false),
            ] {
                let grid = waves.sample_grid(&region(velocity), t, &mut data).unwrap().expect("a grid");
                let grid = match current {
                    true => grid.with_current(Vector3::new(lit(0.4), T::zero(), lit(-0.7))),
                    false => grid,
                };
                let level = lit(rng.range(-0.5, 0.5));
                let rise: [T; QUERY_LANES] = core::array::from_fn(|_| lit(rng.range(-2.0, 1.5)));
                let x: [T; QUERY_LANES] = core::array::from_fn(|_| lit(rng.range(-8.0, 8.0)));
                let z: [T; QUERY_LANES] = core::array::from_fn(|_| lit(rng.range(-3.0, 3.0)));
                let what = format!("{name}, round {round}");
                let heads = whole_query_against_apart(&grid, (&x, &z, t), (level, &rise), answers, &what);
                wet_groups += usize::from(heads.iter().any(|h| *h < T::zero()));
            }
        }
        wet_groups
    }
    // Not vacuous: most groups have a lane under water, where the head and velocity differ.
    assert!(check::<f64>() >= 60);
    assert!(check::<f32>() >= 60);
}
