//! Waves sampled on a grid around the body (`WaveSampling::Grid`, the default) against the
//! same waves summed at every vertex (`WaveSampling::Direct`): the forces agree within 1 %
//! on the benches' hulls, the error falls about fourfold per halving of the spacing, and the
//! step falls back to the direct sums (to the bit) where the grid would not pay.

use hull_core::nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use hull_core::water::{
    AiryWaves, SampleRegion, SeaState, WaterSurface, WaveComponent, WavePressure, WaveSampling, WithCurrent,
};
use hull_core::{
    BodyMotion, BodyPose, ForceKind, HydrodynamicParams, OwnedHull, Real, Scratch, StepInput, WaterForces,
};
use hull_validation::workload::{
    bench_sea, bench_waves, every_force, heeled_pose, icosphere, wigley_heeled, wigley_hull,
};

type Waves<T> = AiryWaves<T, Vec<WaveComponent<T>>>;

/// A named hull, its waves, its pose and its size (m).
type Case = (&'static str, OwnedHull<f64>, Waves<f64>, BodyPose<f64>, f64);

fn step<T: Real, W: WaterSurface<T>>(
    hull: &OwnedHull<T>,
    water: &W,
    pose: BodyPose<T>,
    time: T,
    terms: Option<(BodyMotion<T>, HydrodynamicParams<T>)>,
) -> WaterForces<T> {
    let mut scratch = Scratch::new(&hull.as_hull());
    let mut input = StepInput::new(pose, water).time(time);
    if let Some((motion, params)) = terms {
        input = input.motion(motion).params(params);
    }
    scratch.compute(&hull.as_hull(), &input).expect("the step succeeds")
}

/// The largest error of the grid's total force and torque, and of each kind's force, each
/// relative to the direct result's magnitude of the same (the torque's over |F| times the
/// hull's size, where the torque itself is small).
fn relative_error<T: Real>(grid: &WaterForces<T>, direct: &WaterForces<T>, size: T) -> f64 {
    let f = direct.force.norm().to_f64();
    let mut worst = (grid.force - direct.force).norm().to_f64() / f;
    let torque_scale = direct.torque.norm().to_f64().max(f * size.to_f64() * 0.01);
    let t = (grid.torque - direct.torque).norm().to_f64() / torque_scale;
    if std::env::var("GRID_DEBUG").is_ok() {
        println!("  force {worst:.2e} torque {t:.2e} (|tau| {:.3e}, |F| {f:.3e})", direct.torque.norm().to_f64());
    }
    worst = worst.max(t);
    for kind in ForceKind::ALL {
        let (g, d) = (grid.breakdown[kind], direct.breakdown[kind]);
        let scale = d.force.norm().to_f64().max(f * 1e-3);
        let e = (g.force - d.force).norm().to_f64() / scale;
        if std::env::var("GRID_DEBUG").is_ok() {
            println!("  {kind:?} {e:.2e} |F_kind| {:.3e}", d.force.norm().to_f64());
        }
        worst = worst.max(e);
    }
    worst
}

/// [`bench_waves`] in f64.
fn waves64(n: usize) -> Waves<f64> {
    let f32 = bench_waves(n);
    let components = f32
        .components()
        .iter()
        .enumerate()
        .map(|(k, _)| WaveComponent::new(0.1, 4.0 + k as f64, 0.3 * k as f64, k as f64, None, 9.81).unwrap())
        .collect();
    AiryWaves::new(components, 0.0, None).unwrap()
}

/// A 200 m Wigley hull (12 m beam, 6 m draft and freeboard, 9 478 triangles).
fn long_wigley() -> OwnedHull<f64> {
    let hull = hull_core::shapes::wigley(200.0f64, 12.0, 6.0, 6.0, 60, 26).unwrap();
    OwnedHull::new(hull.vertices().to_vec(), hull.triangles().to_vec()).unwrap()
}

/// Eight components of 40 to 75 m along and across a long hull.
fn long_waves() -> Waves<f64> {
    let components = (0..8)
        .map(|k| WaveComponent::new(0.5, 40.0 + 5.0 * k as f64, 0.4 * k as f64, k as f64, None, 9.81).unwrap())
        .collect();
    AiryWaves::new(components, 0.0, None).unwrap()
}

/// [`bench_sea`] in f64.
fn sea64() -> Waves<f64> {
    SeaState::jonswap(2.0, 7.0, 3.3).with_spreading(8.0).airy::<f64>(32).unwrap()
}

fn direct<T: Real>(waves: &Waves<T>) -> Waves<T> {
    waves.clone().with_sampling(WaveSampling::Direct).unwrap()
}

fn grid<T: Real>(waves: &Waves<T>, cells: u16) -> Waves<T> {
    waves.clone().with_sampling(WaveSampling::grid(cells).unwrap()).unwrap()
}

/// The region of a grid turned to `heading` covering the world points `corners`.
fn region_around<T: Real>(
    corners: impl IntoIterator<Item = Point3<T>>,
    heading: [T; 2],
    points: usize,
    velocity: bool,
) -> SampleRegion<T> {
    let (mut min, mut max) =
        (Point3::from(Vector3::repeat(T::lit(1e30))), Point3::from(Vector3::repeat(T::lit(-1e30))));
    for p in corners {
        let (u, v) = SampleRegion::to_grid(heading, p.x, p.z);
        let g = Point3::new(u, p.y, v);
        min = min.inf(&g);
        max = max.sup(&g);
    }
    SampleRegion { min, max, heading, points, velocity }
}

/// The eight corners of a world box.
fn box_corners<T: Real>(lo: Point3<T>, hi: Point3<T>) -> impl Iterator<Item = Point3<T>> {
    (0..8).map(move |c| {
        Point3::new(
            if c & 1 == 0 { lo.x } else { hi.x },
            if c & 2 == 0 { lo.y } else { hi.y },
            if c & 4 == 0 { lo.z } else { hi.z },
        )
    })
}

/// The heading the step gives a body's grid: its x axis turned to the horizontal.
fn body_heading<T: Real>(pose: &BodyPose<T>) -> [T; 2] {
    let axis = pose.position.rotation * Vector3::x();
    let n = (axis.x * axis.x + axis.z * axis.z).sqrt();
    [axis.x / n, axis.z / n]
}

/// Whether the step samples `waves` on a grid for `hull` at `pose` (the region the step
/// uses: the hull's box turned to the body's heading).
fn samples<T: Real>(waves: &Waves<T>, hull: &OwnedHull<T>, pose: &BodyPose<T>, velocity: bool) -> bool {
    let (lo, hi) = (hull.as_hull().properties().bounds_min, hull.as_hull().properties().bounds_max);
    let corners = box_corners(lo, hi).map(|p| pose.position * p);
    let n = hull.as_hull().vertices().len();
    let region = region_around(corners, body_heading(pose), n, velocity);
    let mut data = vec![T::zero(); hull_core::step::wave_grid_len(n)];
    waves.sample_grid(&region, T::zero(), &mut data).unwrap().is_some()
}

/// The benches' hulls and waves, hydrostatic and with every force, at several times: within
/// 1 % at the default 24 cells per wavelength.
#[test]
fn the_benches_hulls_feel_the_direct_forces_within_one_percent() {
    let cases: Vec<Case> = vec![
        ("sphere, 8 Airy", icosphere(5), waves64(8), heeled_pose(), 2.0),
        ("sphere, 32 Airy", icosphere(5), waves64(32), heeled_pose(), 2.0),
        ("Wigley, JONSWAP", wigley_hull(), sea64(), wigley_heeled(), 10.0),
        ("sphere, JONSWAP", icosphere(5), sea64(), heeled_pose(), 2.0),
        // Rows of hundreds of nodes: the phases' walk along them restarts from direct values.
        ("200 m Wigley, 40–75 m waves", long_wigley(), long_waves(), wigley_heeled(), 200.0),
    ];
    for (name, hull, waves, pose, size) in &cases {
        for terms in [None, Some(every_force::<f64>())] {
            assert!(samples(waves, hull, pose, terms.is_some()), "{name}: the step samples these waves");
            for time in [0.0, 1.3, 4.1] {
                let g = step(hull, waves, *pose, time, terms);
                let d = step(hull, &direct(waves), *pose, time, terms);
                let e = relative_error(&g, &d, *size);
                println!("{name}, terms {}, t = {time}: {e:.2e}", terms.is_some());
                assert!(e < 0.01, "{name} at t = {time}: the grid's forces are {e:.2e} off the direct sums");
            }
        }
    }
}

/// The benches' own f32 workload: the Wigley hull, every force, the JONSWAP sea.
#[test]
fn the_f32_wigley_in_the_benches_sea_holds_too() {
    let (hull, pose, waves) = (wigley_hull::<f32>(), wigley_heeled::<f32>(), bench_sea());
    let terms = Some(every_force::<f32>());
    assert!(samples(&waves, &hull, &pose, true));
    for time in [0.0, 3.0] {
        let e = relative_error(
            &step(&hull, &waves, pose, time, terms),
            &step(&hull, &direct(&waves), pose, time, terms),
            10.0,
        );
        assert!(e < 0.01, "t = {time}: {e:.2e}");
    }
}

/// A boat turned to any heading keeps its grid, and its forces within 1 % of the direct
/// sums: the fleet's 8 m Wigley boat (1k triangles) in the benches' sea at 5° of heel, turned
/// by up to 135°. A grid on the world's axes covers a box up to 4× the hull's at 45°, where
/// the step fell back to the direct sums (2.5× the step's cost over a fleet's first 30 s).
#[test]
fn a_turned_boat_keeps_its_grid() {
    let hull = hull_core::shapes::wigley(8.0f64, 1.3, 0.5, 0.5, 20, 8).unwrap();
    let hull = OwnedHull::new(hull.vertices().to_vec(), hull.triangles().to_vec()).unwrap();
    let waves = sea64();
    let terms = Some(every_force::<f64>());
    for yaw in [0.0f64, 10.0, 30.0, 45.0, 60.0, 90.0, 135.0, -45.0] {
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), yaw.to_radians())
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 5f64.to_radians());
        let pose = BodyPose::new(Isometry3::from_parts(Translation3::new(3.0, -0.3, -2.0), rotation), Point3::origin());
        assert!(samples(&waves, &hull, &pose, true), "yaw {yaw}°: the grid pays");
        for time in [0.0, 1.3, 2.7, 4.1] {
            let (g, d) = (step(&hull, &waves, pose, time, terms), step(&hull, &direct(&waves), pose, time, terms));
            // The direct sums' fallback gives their bits; the grid does not.
            assert_ne!(g, d, "yaw {yaw}°, t = {time}: the step fell back to the direct sums");
            let e = relative_error(&g, &d, 8.0);
            println!("yaw {yaw}°, t = {time}: {e:.2e}");
            assert!(e < 0.01, "yaw {yaw}°, t = {time}: the grid's forces are {e:.2e} off the direct sums");
        }
    }
}

/// Halving the spacing cuts the error about fourfold (bilinear in the cell, cubic in depth).
#[test]
fn the_error_falls_under_refinement() {
    let (hull, pose, waves) = (wigley_hull::<f64>(), wigley_heeled::<f64>(), sea64());
    let terms = Some(every_force::<f64>());
    let d = step(&hull, &direct(&waves), pose, 0.0, terms);
    let errors: Vec<f64> = [12u16, 24, 48]
        .iter()
        .map(|&cells| {
            let refined = grid(&waves, cells);
            assert!(samples(&refined, &hull, &pose, true), "{cells} cells per wavelength: the step samples");
            relative_error(&step(&hull, &refined, pose, 0.0, terms), &d, 10.0)
        })
        .collect();
    println!("errors at 12, 24, 48 cells per wavelength: {errors:?}");
    for pair in errors.windows(2) {
        assert!(pair[1] < pair[0] / 3.0, "refining from {:.2e} gave {:.2e}", pair[0], pair[1]);
    }
}

/// Where the grid does not pay or does not fit, the step sums at the vertices: the same
/// bits as `WaveSampling::Direct`.
#[test]
fn the_step_falls_back_to_the_direct_sums_to_the_bit() {
    let hull = icosphere::<f64>(3);
    let pose = heeled_pose::<f64>();
    let terms = Some(every_force::<f64>());
    // One component: the direct sum is cheaper than reading a grid.
    let one = AiryWaves::new(vec![WaveComponent::new(0.3, 8.0, 0.2, 0.1, None, 9.81).unwrap()], 0.0, None).unwrap();
    assert!(!samples(&one, &hull, &pose, true));
    assert_eq!(step(&hull, &one, pose, 1.0, terms), step(&hull, &direct(&one), pose, 1.0, terms));
    // Waves so short against the body that the grid would have more nodes than the hull
    // has vertices.
    let short: Vec<_> =
        (0..8).map(|k| WaveComponent::new(0.01, 0.05, 0.3 * k as f64, k as f64, None, 9.81).unwrap()).collect();
    let short = AiryWaves::new(short, 0.0, None).unwrap();
    assert!(!samples(&short, &hull, &pose, true));
    assert_eq!(step(&hull, &short, pose, 1.0, terms), step(&hull, &direct(&short), pose, 1.0, terms));
    // No room for the grid in the caller's buffers: the direct sums.
    let sea = sea64();
    let n = hull.as_hull().vertices().len();
    let (mut h, mut ws, mut u, mut flux) = (
        vec![0.0; n],
        vec![Point3::origin(); n],
        vec![Vector3::zeros(); n],
        vec![f64::NAN; hull.as_hull().triangles().len()],
    );
    let mut buffers = hull_core::StepBuffers {
        heights: &mut h,
        points_ws: &mut ws,
        water_velocities: &mut u,
        previous_flux: &mut flux,
        wave_grid: &mut [],
    };
    let (motion, params) = every_force::<f64>();
    let input = StepInput::new(pose, &sea).time(1.0).motion(motion).params(params);
    let without_room = hull_core::step::compute(&hull.as_hull(), &input, &mut buffers, &mut ()).unwrap();
    assert_eq!(without_room, step(&hull, &direct(&sea), pose, 1.0, terms));
    assert_ne!(without_room, step(&hull, &sea, pose, 1.0, terms), "with room, the grid is used");
}

/// A current rides on the grid's velocities as on the direct ones, and a finite-depth sea
/// samples its own profiles; both with linear and surface-following pressure.
#[test]
fn currents_depth_and_both_pressures_hold_on_the_grid() {
    let (hull, pose) = (wigley_hull::<f64>(), wigley_heeled::<f64>());
    let terms = Some(every_force::<f64>());
    let shallow = SeaState::jonswap(2.0, 7.0, 3.3).with_spreading(8.0).with_depth(6.0).airy::<f64>(32).unwrap();
    for waves in [sea64(), shallow] {
        for pressure in [WavePressure::Linear, WavePressure::SurfaceFollowing] {
            let waves = waves.clone().with_pressure(pressure);
            let current = Vector3::new(1.5, 0.0, -0.5);
            let g = step(&hull, &WithCurrent::new(waves.clone(), current), pose, 2.0, terms);
            let d = step(&hull, &WithCurrent::new(direct(&waves), current), pose, 2.0, terms);
            let e = relative_error(&g, &d, 10.0);
            println!("depth {:?}, {pressure:?}: {e:.2e}", waves.depth());
            assert!(e < 0.01, "depth {:?}, {pressure:?}: {e:.2e} off the direct sums", waves.depth());
        }
    }
}

/// The grid's answers at the time it was sampled only, and in bounds that hold.
#[test]
fn a_sampled_grid_answers_only_for_its_time_and_within_its_bounds() {
    let waves = sea64();
    for degrees in [0.0f64, 30.0, 135.0] {
        let heading = [degrees.to_radians().cos(), degrees.to_radians().sin()];
        let corners = box_corners(Point3::new(-5.0, -1.0, -1.0), Point3::new(5.0, 1.0, 1.0));
        let region = region_around(corners, heading, 5000, true);
        let mut data = vec![0.0; hull_core::step::wave_grid_len(5000)];
        let grid = waves.sample_grid(&region, 2.0, &mut data).unwrap().expect("a grid");
        assert!(grid.elevation(0.0, 0.0, 2.5).is_err());
        assert!(grid.velocity(&Point3::new(0.0, -0.5, 0.0), 2.5).x.is_nan());
        let (lo, hi) = grid.elevation_bounds().unwrap();
        for k in 0..200 {
            let (x, z) = (-5.0 + 0.05 * k as f64, (0.37 * k as f64).sin());
            let e = grid.elevation(x, z, 2.0).unwrap();
            assert!(lo <= e && e <= hi);
            assert!((e - waves.elevation(x, z, 2.0).unwrap()).abs() < 0.01, "{heading:?} at ({x}, {z})");
        }
    }
}

/// What the step asks a grid in one read per vertex (`pressure_head_and_velocity_lanes`)
/// equals its two separate answers exactly: the heads of `pressure_head_lanes` and the
/// velocities of `velocity_lanes`, wet and dry lanes, groups all above the surface, deep and
/// finite depth, with a current; a grid without velocities, or with the surface-following
/// pressure (nothing to share), leaves them to the second pass.
fn one_read_matches_the_two<T: Real>() {
    let deep = SeaState::jonswap(2.0, 7.0, 3.3).with_spreading(8.0).airy::<T>(32).unwrap();
    let shallow = SeaState::jonswap(2.0, 7.0, 3.3).with_spreading(8.0).with_depth(6.0).airy::<T>(32).unwrap();
    let t = T::lit;
    let region = |velocity| SampleRegion {
        min: Point3::new(t(-5.0), t(-1.5), t(-1.0)),
        max: Point3::new(t(5.0), t(1.0), t(1.0)),
        heading: [T::one(), T::zero()],
        points: 5000,
        velocity,
    };
    let mut data = vec![T::zero(); hull_core::step::wave_grid_len(5000)];
    let mut groups = 0;
    for waves in [deep, shallow] {
        for pressure in [WavePressure::Linear, WavePressure::SurfaceFollowing] {
            let waves = waves.clone().with_pressure(pressure);
            for velocity in [true, false] {
                let grid = waves.sample_grid(&region(velocity), t(1.5), &mut data).unwrap().expect("a grid");
                let grid = grid.with_current(Vector3::new(t(0.7), t(0.0), t(-0.3)));
                for g in 0..40 {
                    // Odd groups straddle the surface; every fourth lies above it.
                    let lift = if g % 4 == 0 { t(2.5) } else { T::zero() };
                    let mut x = [T::zero(); 8];
                    let (mut y, mut z) = (x, x);
                    for l in 0..8 {
                        let s = t((g * 8 + l) as f64);
                        (x[l], y[l], z[l]) =
                            (t(-4.9) + s * t(0.03), (s * t(0.77)).sin() * t(1.2) + lift, (s * t(1.3)).cos());
                    }
                    let mut heights = [T::zero(); 8];
                    grid.elevation_lanes(&x, &z, t(1.5), &mut heights).unwrap();
                    for l in 0..8 {
                        heights[l] = y[l] - heights[l];
                    }
                    let mut heads = heights;
                    grid.pressure_head_lanes(&x, &y, &z, t(1.5), &mut heads).unwrap();
                    let mut u = [Vector3::zeros(); 8];
                    grid.velocity_lanes(&x, &y, &z, &heights, t(1.5), &mut u);
                    let (mut fused_heads, mut fused_u) = (heights, [Vector3::repeat(t(9.0)); 8]);
                    let both = grid
                        .pressure_head_and_velocity_lanes(&x, &y, &z, t(1.5), &mut fused_heads, &mut fused_u)
                        .unwrap();
                    // Only with both sampled is there one read to share.
                    let shared = velocity && pressure == WavePressure::Linear;
                    assert_eq!(both, shared, "{pressure:?}, depth {:?}", waves.depth());
                    assert_eq!(fused_heads, heads, "group {g}, {pressure:?}, depth {:?}", waves.depth());
                    if shared {
                        assert_eq!(fused_u, u, "group {g}, {pressure:?}, depth {:?}", waves.depth());
                    } else {
                        assert_eq!(fused_u, [Vector3::repeat(t(9.0)); 8], "velocities left alone");
                    }
                    groups += usize::from(heights.iter().any(|h| *h < T::zero()));
                }
            }
        }
    }
    assert!(groups > 100, "only {groups} groups had a lane under water");
}

#[test]
fn one_read_gives_the_heads_and_velocities_of_two() {
    one_read_matches_the_two::<f64>();
    one_read_matches_the_two::<f32>();
}
