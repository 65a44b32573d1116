//! Waves: mesh refinement convergence, pieces below the interpolated surface, closed
//! waterline loops, and the water surfaces' own formulas.

use std::collections::HashMap;
use std::f64::consts::TAU;

use hull_core::nalgebra::{Isometry3, Point3, UnitQuaternion, Vector2, Vector3};
use hull_core::water::{
    AiryWaves, EdgePolicy, FlatWater, GerstnerWaves, HeightField, SeaState, Spectrum, WaterSurface, WaveComponent,
    WavePressure, WithCurrent, dispersion_wavenumber,
};
use hull_core::{BodyPose, Fluid, OwnedHull, Scratch, StepInput, WaterError, WaterForces, shapes};
use hull_validation::Rng;

const G: f64 = 9.81;

fn swell() -> AiryWaves<f64, [WaveComponent<f64>; 2]> {
    let a = WaveComponent::new(0.4, 12.0, 0.3, 0.1, None, G).unwrap();
    let b = WaveComponent::new(0.15, 5.0, -0.8, 1.3, None, G).unwrap();
    AiryWaves::new([a, b], 0.0, None).unwrap()
}

fn step<W: WaterSurface<f64>>(
    hull: &OwnedHull<f64>,
    pose: Isometry3<f64>,
    water: &W,
    t: f64,
) -> (WaterForces<f64>, Scratch<f64>) {
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let out = scratch
        .compute_with_pieces(&view, &StepInput::new(BodyPose::new(pose, Point3::origin()), water).time(t))
        .unwrap();
    (out, scratch)
}

#[test]
fn force_in_waves_converges_under_mesh_refinement() {
    let waves = swell();
    let pose =
        Isometry3::from_parts(Vector3::new(1.0, -0.2, 2.0).into(), UnitQuaternion::from_euler_angles(0.3, 0.1, 0.0));
    let forces: Vec<_> = (1..=5)
        .map(|s| {
            let (out, _) = step(&shapes::icosphere(1.5, s).unwrap(), pose, &waves, 0.7);
            (out.force, out.torque)
        })
        .collect();
    // Each subdivision halves the edge length; the faceting error is second order, so the
    // differences between successive meshes shrink by about 4.
    let diffs: Vec<f64> = forces.windows(2).map(|w| (w[1].0 - w[0].0).norm()).collect();
    for w in diffs.windows(2) {
        assert!(w[1] < 0.35 * w[0], "force differences do not shrink at second order: {diffs:?}");
    }
    // Richardson estimate of the finest mesh's remaining error: diff · r / (1 − r).
    let r = diffs[3] / diffs[2];
    let remaining = diffs[3] * r / (1.0 - r);
    let scale = forces[4].0.norm();
    assert!(remaining < 1e-3 * scale, "{diffs:?} vs {scale}");
}

/// Each submerged triangle lies below the surface interpolated from its hull triangle's
/// vertex heights, and its depths are that interpolation.
#[test]
fn pieces_lie_below_the_interpolated_surface() {
    let waves = swell();
    let hull = shapes::wigley(10.0, 1.2, 0.6, 0.5, 30, 8).unwrap();
    let mut rng = Rng(11);
    for _ in 0..20 {
        let pose = Isometry3::from_parts(
            Vector3::new(rng.range(-20.0, 20.0), rng.range(-0.5, 0.3), rng.range(-20.0, 20.0)).into(),
            UnitQuaternion::from_euler_angles(rng.range(-0.5, 0.5), rng.range(-3.0, 3.0), rng.range(-0.2, 0.2)),
        );
        let (_, scratch) = step(&hull, pose, &waves, rng.range(0.0, 10.0));
        let view = hull.as_hull();
        let rotation = pose.rotation;
        let rel: Vec<Vector3<f64>> = view.vertices().iter().map(|v| rotation * v.coords).collect();
        for piece in scratch.submerged(&view).unwrap() {
            let tri = view.triangles()[piece.source as usize].map(|i| i as usize);
            let [a, b, c] = tri.map(|i| rel[i]);
            let hs = tri.map(|i| scratch.heights()[i]);
            let n = (b - a).cross(&(c - a));
            for (corner, depth) in piece.points.iter().zip(piece.depths) {
                // Barycentric coordinates of the corner in its hull triangle.
                let l0 = (b - corner).cross(&(c - corner)).dot(&n) / n.norm_squared();
                let l1 = (c - corner).cross(&(a - corner)).dot(&n) / n.norm_squared();
                let l2 = 1.0 - l0 - l1;
                assert!(l0 > -1e-9 && l1 > -1e-9 && l2 > -1e-9, "corner outside its triangle");
                let h = l0 * hs[0] + l1 * hs[1] + l2 * hs[2];
                assert!(h <= 1e-9, "corner above the interpolated surface: h = {h}");
                assert!((depth + h).abs() <= 1e-9, "depth {depth} vs interpolated {}", -h);
            }
        }
        assert!(scratch.piece_counts().submerged() > 0);
    }
}

/// Every waterline segment's end is exactly (bit for bit) one other segment's start.
fn assert_closed_loops(scratch: &Scratch<f64>) -> usize {
    let key = |v: &Vector3<f64>| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
    let mut starts: HashMap<_, usize> = HashMap::new();
    for s in scratch.waterline() {
        *starts.entry(key(&s.points[0])).or_default() += 1;
    }
    let mut ends: HashMap<_, usize> = HashMap::new();
    for s in scratch.waterline() {
        *ends.entry(key(&s.points[1])).or_default() += 1;
    }
    assert_eq!(starts, ends, "waterline segments do not chain into closed loops");
    assert!(starts.values().all(|&n| n == 1), "a waterline point is shared by more than two segments");
    // Count loops by following the chain.
    let next: HashMap<_, _> = scratch.waterline().iter().map(|s| (key(&s.points[0]), key(&s.points[1]))).collect();
    let mut seen = std::collections::HashSet::new();
    let mut loops = 0;
    for s in scratch.waterline() {
        let mut k = key(&s.points[0]);
        if seen.contains(&k) {
            continue;
        }
        loops += 1;
        while seen.insert(k) {
            k = next[&k];
        }
    }
    loops
}

#[test]
fn waterline_forms_closed_loops() {
    let waves = swell();
    let tilt = UnitQuaternion::from_euler_angles(0.2, 0.4, 0.1);
    let wigley = shapes::wigley(10.0, 1.2, 0.6, 0.5, 30, 8).unwrap();
    // Heeled in the full swell the crests wash over the deck: several loops, still closed.
    let (_, s) = step(&wigley, Isometry3::from_parts(Vector3::new(0.0, -0.1, 0.0).into(), tilt), &waves, 1.0);
    assert!(assert_closed_loops(&s) >= 1);
    // Upright in a low swell: one waterline around the hull.
    let low = AiryWaves::new([WaveComponent::new(0.1, 12.0, 0.3, 0.1, None, G).unwrap()], 0.0, None).unwrap();
    let (_, s) = step(
        &wigley,
        Isometry3::from_parts(Vector3::zeros().into(), UnitQuaternion::from_euler_angles(0.05, 0.4, 0.0)),
        &low,
        1.0,
    );
    assert_eq!(assert_closed_loops(&s), 1);
    let (_, s) =
        step(&shapes::icosphere(1.0, 3).unwrap(), Isometry3::from_parts(Vector3::zeros().into(), tilt), &waves, 2.0);
    assert_eq!(assert_closed_loops(&s), 1);
    // A flat-floating torus cuts the water in two loops, inner and outer.
    let (_, s) = step(&shapes::torus(3.0, 0.5, 48, 16).unwrap(), Isometry3::identity(), &FlatWater::new(0.1), 0.0);
    assert_eq!(assert_closed_loops(&s), 2);
    // Vertices exactly on the surface: a cube with its top face at the level.
    let (_, s) = step(
        &shapes::cuboid(Vector3::new(0.5, 0.5, 0.5), 3).unwrap(),
        Isometry3::translation(0.0, -0.5, 0.0),
        &FlatWater::new(0.0),
        0.0,
    );
    assert_eq!(assert_closed_loops(&s), 1);
}

#[test]
fn airy_dispersion_and_surface_velocity() {
    // ω² = g k tanh(k D), and the vertical water velocity at the surface is ∂η/∂t.
    let c = WaveComponent::new(0.3, 20.0, 0.0, 0.0, Some(4.0), G).unwrap();
    let k = TAU / 20.0;
    assert!((c.angular_frequency.powi(2) - G * k * (k * 4.0).tanh()).abs() < 1e-12);
    for depth in [None, Some(4.0)] {
        let comp = WaveComponent::new(0.3, 20.0, 0.7, 0.2, depth, G).unwrap();
        let waves = AiryWaves::new([comp], 0.0, depth).unwrap();
        for &(x, z, t) in &[(0.0, 0.0, 0.0), (3.0, -2.0, 1.3), (10.0, 4.0, 7.7)] {
            let eta = waves.elevation(x, z, t).unwrap();
            let dt = 1e-6;
            let deta_dt =
                (waves.elevation(x, z, t + dt).unwrap() - waves.elevation(x, z, t - dt).unwrap()) / (2.0 * dt);
            let u = waves.velocity(&Point3::new(x, eta, z), t);
            assert!((u.y - deta_dt).abs() < 1e-6, "{depth:?}: {} vs {deta_dt}", u.y);
            // Below the surface the velocity decays with depth.
            let deep = waves.velocity(&Point3::new(x, eta - 3.0, z), t);
            assert!(deep.norm() < u.norm() + 1e-12);
        }
    }
}

#[test]
fn velocity_given_the_height_equals_the_pointwise_query() {
    // The solver's per-vertex query (height given) must answer what `velocity` answers,
    // above, at and below the surface, deep and finite depth, plus a current.
    let mut rng = Rng(77);
    for depth in [None, Some(6.0)] {
        let comps: Vec<_> = (0..4)
            .map(|k| WaveComponent::new(0.2, 7.0 + 3.0 * k as f64, 0.4 * k as f64, k as f64, depth, G).unwrap())
            .collect();
        let waves = AiryWaves::new(comps, 0.3, depth).unwrap();
        let current = Vector3::new(0.5, 0.0, -0.2);
        let moving = WithCurrent::new(&waves, current);
        for _ in 0..64 {
            let p = Point3::new(rng.range(-20.0, 20.0), rng.range(-4.0, 1.5), rng.range(-20.0, 20.0));
            let height = p.y - waves.elevation(p.x, p.z, 2.5).unwrap();
            let u = moving.velocity_at(&p, height, 2.5);
            let expected = moving.velocity(&p, 2.5);
            assert!((u - expected).norm() <= 1e-12 * (1.0 + expected.norm()), "{depth:?} at {p}: {u} vs {expected}");
        }
        assert_eq!(moving.uniform_velocity(), None);
    }
    assert_eq!(WithCurrent::new(FlatWater::new(1.0), Vector3::x()).uniform_velocity(), Some(Vector3::x()));
}

#[test]
fn gerstner_inversion_and_crest_shape() {
    let comps = [
        WaveComponent::new(0.5, 10.0, 0.0, 0.0, None, G).unwrap(),
        WaveComponent::new(0.2, 6.0, 0.9, 1.0, None, G).unwrap(),
    ];
    let steep = GerstnerWaves::new(comps, 0.0, 0.9).unwrap();
    let linear = GerstnerWaves::new(comps, 0.0, 0.0).unwrap();
    let airy = AiryWaves::new(comps, 0.0, None).unwrap();
    let mut rng = Rng(5);
    for _ in 0..200 {
        let (x, z, t) = (rng.range(-30.0, 30.0), rng.range(-30.0, 30.0), rng.range(0.0, 20.0));
        // The inversion finds the particle that is at (x, z): residual at rounding level.
        let p0 = steep.rest_position(x, z, t);
        let (p, _) = steep.surface_point(p0, t);
        assert!((p.x - x).abs() < 1e-9 && (p.y - z).abs() < 1e-9, "residual {} {}", p.x - x, p.y - z);
        // Q = 0 is the Airy surface.
        assert!((linear.elevation(x, z, t).unwrap() - airy.elevation(x, z, t).unwrap()).abs() < 1e-12);
    }
    // Sharper crests, flatter troughs: along the direction of the first wave, a
    // single-component trochoid's crest stands higher above its spatial mean (0) than its
    // trough sinks below it, by twice the set-up Q k a² / 2, and it is above the mean over
    // less than half of a wavelength.
    let single = GerstnerWaves::new([comps[0]], 0.0, 0.9).unwrap();
    let samples = 2000;
    let heights: Vec<f64> =
        (0..samples).map(|i| single.elevation(10.0 * i as f64 / samples as f64, 0.0, 0.0).unwrap()).collect();
    let (crest, trough) = heights.iter().fold((f64::MIN, f64::MAX), |(hi, lo), &h| (hi.max(h), lo.min(h)));
    let set_up = 0.5 * 0.9 * comps[0].wavenumber * comps[0].amplitude.powi(2);
    assert!((crest - (0.5 + set_up)).abs() < 1e-4 && (trough + (0.5 - set_up)).abs() < 1e-4, "{crest} {trough}");
    let above = heights.iter().filter(|&&h| h > 0.0).count();
    assert!((above as f64) < 0.47 * samples as f64, "{above}");
    // Looping crests are refused.
    assert!(GerstnerWaves::new([WaveComponent::new(2.0, 10.0, 0.0, 0.0, None, G).unwrap()], 0.0, 1.0).is_err());
}

/// The rest position by plain fixed-point iteration, `p₀ ← p + Σ bᵢ dᵢ sin θᵢ(p₀)`: a
/// contraction of factor `S = Σ Q aᵢ kᵢ < 1`, so slow near 1 but sure; run to convergence it
/// is an independent reference for the safeguarded Newton search.
fn rest_position_by_contraction(
    waves: &GerstnerWaves<f64, Vec<WaveComponent<f64>>>,
    x: f64,
    z: f64,
    t: f64,
) -> Vector2<f64> {
    let target = Vector2::new(x, z);
    let mut p0 = target;
    for _ in 0..20_000 {
        let mut next = target;
        for c in waves.components() {
            next += c.direction * (waves.steepness() * c.amplitude * c.phase_at(p0.x, p0.y, t).sin());
        }
        if next == p0 {
            break;
        }
        p0 = next;
    }
    p0
}

#[test]
fn gerstner_heights_are_accurate_up_to_the_steepest_accepted_sea() {
    // Three components whose slopes Σ Q a k reach 0.8 … 0.99 (the largest accepted).
    let base = [(1.0, 30.0, 0.0, 0.0), (0.5, 14.0, 0.5, 1.0), (0.25, 7.0, -0.4, 2.0)];
    let slope_of = |scale: f64| base.iter().map(|&(a, l, _, _)| scale * a * TAU / l).sum::<f64>();
    let mut rng = Rng(11);
    for target in [0.8, 0.9, 0.95, 0.9899] {
        let scale = target / slope_of(1.0);
        let comps: Vec<_> =
            base.iter().map(|&(a, l, d, p)| WaveComponent::new(scale * a, l, d, p, None, G).unwrap()).collect();
        let waves = GerstnerWaves::new(comps, 0.0, 1.0).unwrap();
        let mut worst: f64 = 0.0;
        for _ in 0..300 {
            let (x, z, t) = (rng.range(-60.0, 60.0), rng.range(-60.0, 60.0), rng.range(0.0, 30.0));
            let reference = waves.surface_point(rest_position_by_contraction(&waves, x, z, t), 0.0 + t).1;
            worst = worst.max((waves.elevation(x, z, t).unwrap() - reference).abs());
        }
        assert!(worst < 1e-6, "Σ Q a k = {target}: height error {worst} m");
    }
    // Steeper than the limit: refused, naming the fix.
    let comps: Vec<_> = base
        .iter()
        .map(|&(a, l, d, p)| WaveComponent::new(a * 1.0 / slope_of(1.0), l, d, p, None, G).unwrap())
        .collect();
    let err = GerstnerWaves::new(comps, 0.0, 1.0).unwrap_err();
    assert!(err.to_string().contains("0.99"), "{err}");
}

#[test]
fn gerstner_velocity_is_airy_at_zero_steepness_and_its_mean_level_is_the_mean() {
    let comps = vec![
        WaveComponent::new(0.5, 10.0, 0.0, 0.0, None, G).unwrap(),
        WaveComponent::new(0.2, 6.0, 0.9, 1.0, None, G).unwrap(),
    ];
    let airy = AiryWaves::new(comps.clone(), 0.2, None).unwrap();
    let flat = GerstnerWaves::new(comps.clone(), 0.2, 0.0).unwrap();
    let mut rng = Rng(2);
    for _ in 0..100 {
        let p = Point3::new(rng.range(-20.0, 20.0), rng.range(-3.0, 0.5), rng.range(-20.0, 20.0));
        let t = rng.range(0.0, 10.0);
        let (a, b) = (airy.velocity(&p, t), flat.velocity(&p, t));
        assert!((a - b).norm() < 1e-12, "{a} vs {b}");
        assert!(a.x.abs() + a.z.abs() > 0.0 || p.y > 0.4);
    }
    // A trochoid of one component (Q = 1, k a = 0.5): its surface averaged over a wavelength
    // is the mean level (the set-up Q k a²/2 = 0.04 m compensates the crowding under the
    // crests), and the particles orbit at Airy's speed a ω.
    let c = WaveComponent::new(0.8 / TAU * 10.0 * 0.5, 10.0, 0.0, 0.0, None, G).unwrap();
    let single = GerstnerWaves::new(vec![c], 0.3, 1.0).unwrap();
    let n = 4000;
    let mean: f64 =
        (0..n).map(|i| single.elevation(10.0 * i as f64 / n as f64, 1.0, 0.7).unwrap()).sum::<f64>() / n as f64;
    assert!((mean - 0.3).abs() < 1e-9, "spatial mean {mean}");
    let uncompensated = 0.3 - 0.5 * c.wavenumber * c.amplitude * c.amplitude;
    assert!((mean - uncompensated).abs() > 0.03);
    let surface = Point3::new(2.0, single.elevation(2.0, 0.0, 1.0).unwrap() - 1e-9, 0.0);
    let u = single.velocity(&surface, 1.0);
    assert!((u.norm() - c.amplitude * c.angular_frequency).abs() < 1e-6 * u.norm(), "{u}");
}

#[test]
fn sea_state_has_the_requested_height_and_is_reproducible() {
    let sea = SeaState::jonswap(3.0, 8.0, 3.3).with_spreading(8.0).with_direction(0.5).with_seed(42);
    let a = sea.airy::<f64>(64).unwrap();
    let b = sea.airy::<f64>(64).unwrap();
    assert_eq!(a, b, "same seed, same sea");
    assert_ne!(a, sea.with_seed(43).airy::<f64>(64).unwrap());
    let m0: f64 = a.components().iter().map(|c| c.amplitude.powi(2) / 2.0).sum();
    assert!((4.0 * m0.sqrt() - 3.0).abs() < 1e-12, "Hs = {}", 4.0 * m0.sqrt());
    // Frequencies follow the spectrum: the median sampled ω is near the peak.
    let mut omegas: Vec<f64> = a.components().iter().map(|c| c.angular_frequency).collect();
    omegas.sort_by(f64::total_cmp);
    let wp = TAU / 8.0;
    assert!((omegas[32] / wp - 1.0).abs() < 0.15, "median ω / ω_p = {}", omegas[32] / wp);
    // Deep-water dispersion and spread around the mean direction.
    for c in a.components() {
        assert!((c.angular_frequency.powi(2) - G * c.wavenumber).abs() < 1e-9);
    }
    let mean_dir = a.components().iter().map(|c| c.direction).sum::<Vector2<f64>>().normalize();
    assert!((mean_dir.y.atan2(mean_dir.x) - 0.5).abs() < 0.25);
    // The sea surface's sample variance matches m₀ (the record is long enough to average).
    let n = 4000;
    let var: f64 = (0..n).map(|i| a.elevation(0.0, 0.0, i as f64 * 0.37).unwrap().powi(2)).sum::<f64>() / n as f64;
    assert!((var / m0 - 1.0).abs() < 0.15, "variance ratio {}", var / m0);
    // Pierson–Moskowitz: the peak of S(ω) is at ω_p.
    let pm = Spectrum::PiersonMoskowitz { hs: 2.0, tp: 10.0 };
    let wp = TAU / 10.0;
    assert!(pm.density(wp) > pm.density(wp * 0.98) && pm.density(wp) > pm.density(wp * 1.02));
}

#[test]
fn finite_depth_dispersion_and_a_narrow_sea_over_five_metres() {
    // The root of ω² = g k tanh(k d), over kd from very shallow to deep.
    for &d in &[0.05, 0.5, 5.0, 50.0, 500.0] {
        for &omega in &[0.05, 0.3, 0.785, 2.0, 8.0] {
            let k = dispersion_wavenumber(omega, Some(d), G);
            let residual = G * k * (k * d).tanh() - omega * omega;
            assert!(residual.abs() <= 1e-12 * omega * omega, "d {d} ω {omega}: residual {residual}");
            // Shallower water, shorter waves; deep water is the limit.
            assert!(k >= omega * omega / G * (1.0 - 1e-15));
        }
    }
    assert_eq!(dispersion_wavenumber(1.0, None, G), 1.0 / G);
    // A narrow JONSWAP sea (γ = 20), T_p = 8 s, over the seed's 5 m of water: the median
    // component's wavelength is the finite-depth one at ω_p: 53.0815 m (scipy's brentq on
    // the same relation gives 53.081522; deep water: 99.9 m).
    let sea = SeaState::jonswap(1.0, 8.0, 20.0).with_depth(5.0).with_seed(3);
    let waves = sea.airy::<f64>(64).unwrap();
    assert_eq!(waves.depth(), Some(5.0));
    let mut lengths: Vec<f64> = waves.components().iter().map(|c| c.wavelength()).collect();
    lengths.sort_by(f64::total_cmp);
    let wp = TAU / 8.0;
    let expected = TAU / dispersion_wavenumber(wp, Some(5.0), G);
    assert!((expected - 53.081522).abs() < 1e-5, "λ_p over 5 m: {expected}");
    assert!((lengths[32] / expected - 1.0).abs() < 0.05, "median λ {} vs {expected}", lengths[32]);
    for c in waves.components() {
        let k = c.wavenumber;
        assert!((c.angular_frequency.powi(2) - G * k * (k * 5.0).tanh()).abs() < 1e-12);
    }
    // The same seed in deep water: the same frequencies, longer waves.
    let deep = SeaState::jonswap(1.0, 8.0, 20.0).with_seed(3).airy::<f64>(64).unwrap();
    for (a, b) in waves.components().iter().zip(deep.components()) {
        assert_eq!(a.angular_frequency, b.angular_frequency);
        assert!(b.wavelength() > a.wavelength());
    }
    assert!(SeaState::jonswap(1.0, 8.0, 3.3).with_depth(0.0).validate().is_err());
    assert!(SeaState::jonswap(1.0, 8.0, 3.3).with_depth(f64::NAN).validate().is_err());
}

#[test]
fn height_field_following_the_body_matches_the_waves_it_samples() {
    // The seed's WaterController: a grid re-centred on the body and filled from the waves
    // each step gives nearly the same force as querying the waves directly.
    // A grid knows heights only, so it carries the surface-following pressure: compared
    // with the same pressure of the waves.
    let waves = swell().with_pressure(WavePressure::SurfaceFollowing);
    let hull = shapes::wigley(10.0, 1.2, 0.6, 0.5, 30, 8).unwrap();
    let pose = Isometry3::from_parts(
        Vector3::new(103.0, -0.1, -47.0).into(),
        UnitQuaternion::from_euler_angles(0.1, 0.6, 0.0),
    );
    let (direct, _) = step(&hull, pose, &waves, 3.0);
    let mut grid = HeightField::allocate(81, 81, [0.0, 0.0], 0.2, 0.0).unwrap();
    grid.follow(pose.translation.x, pose.translation.z, &waves, 3.0).unwrap();
    let (gridded, _) = step(&hull, pose, &grid, 3.0);
    assert!(
        (gridded.force - direct.force).norm() < 0.01 * direct.force.norm(),
        "{} vs {}",
        gridded.force,
        direct.force
    );
    // A body that leaves the grid is an error, not a silent zero.
    let away = Isometry3::translation(500.0, 0.0, 0.0);
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let err =
        scratch.compute_with_pieces(&view, &StepInput::new(BodyPose::new(away, Point3::origin()), &grid).time(3.0));
    assert!(matches!(err, Err(hull_core::StepError::Water(WaterError::OutsideHeightField { .. }))), "{err:?}");
    let clamped = grid.with_edge_policy(EdgePolicy::Clamp);
    assert!(
        scratch
            .compute_with_pieces(&view, &StepInput::new(BodyPose::new(away, Point3::origin()), &clamped).time(3.0))
            .is_ok()
    );
}

#[test]
fn f32_agrees_with_f64_in_waves_and_on_a_height_field() {
    let hull64 = shapes::wigley(10.0f64, 1.2, 0.6, 0.5, 30, 8).unwrap();
    let hull32 =
        OwnedHull::new(hull64.vertices().iter().map(|p| p.cast::<f32>()).collect(), hull64.triangles().to_vec())
            .unwrap();
    let comps64 = [WaveComponent::new(0.4, 12.0, 0.3, 0.1, None, G).unwrap()];
    let comps32 = [WaveComponent::new(0.4f32, 12.0, 0.3, 0.1, None, 9.81).unwrap()];
    let waves64 = AiryWaves::new(comps64, 0.0, None).unwrap();
    let waves32 = AiryWaves::new(comps32, 0.0, None).unwrap();
    let mut grid64 = HeightField::allocate(61, 61, [0.0, 0.0], 0.25, 0.0).unwrap();
    grid64.follow(2.0, -1.0, &waves64, 1.0).unwrap();
    let mut grid32 = HeightField::allocate(61, 61, [0.0f32, 0.0], 0.25, 0.0).unwrap();
    grid32.follow(2.0, -1.0, &waves32, 1.0).unwrap();
    let rot64 = UnitQuaternion::from_euler_angles(0.1, 0.5, 0.0);
    let pose64 = BodyPose::new(Isometry3::from_parts(Vector3::new(2.0, -0.1, -1.0).into(), rot64), Point3::origin());
    let pose32 = BodyPose::new(pose64.position.cast::<f32>(), Point3::origin());
    let fluid64 = Fluid::sea_water();
    let fluid32 = Fluid::<f32>::sea_water();
    let mut s64 = Scratch::new(&hull64.as_hull());
    let mut s32 = Scratch::new(&hull32.as_hull());
    for (a, b) in [
        (
            s64.compute_with_pieces(&hull64.as_hull(), &StepInput::new(pose64, &waves64).time(1.0).fluid(fluid64))
                .unwrap(),
            s32.compute_with_pieces(&hull32.as_hull(), &StepInput::new(pose32, &waves32).time(1.0).fluid(fluid32))
                .unwrap(),
        ),
        (
            s64.compute_with_pieces(&hull64.as_hull(), &StepInput::new(pose64, &grid64).time(1.0).fluid(fluid64))
                .unwrap(),
            s32.compute_with_pieces(&hull32.as_hull(), &StepInput::new(pose32, &grid32).time(1.0).fluid(fluid32))
                .unwrap(),
        ),
    ] {
        // Single precision over ~3000 triangles: a few 1e-6 of the force scale.
        assert!((b.force.cast::<f64>() - a.force).norm() < 2e-5 * a.force.norm(), "{} vs {}", b.force, a.force);
        assert!((b.torque.cast::<f64>() - a.torque).norm() < 2e-5 * a.force.norm() * 10.0);
    }
}

#[test]
fn a_following_grid_with_velocity_samples_the_waves_surface_velocity() {
    let waves = swell();
    let mut grid = HeightField::<f64, Vec<f64>>::allocate_with_velocity(21, 17, [0.0, 0.0], 0.5, 0.0).unwrap();
    grid.follow(12.3, -4.0, &waves, 2.5).unwrap();
    let [x0, z0] = grid.origin();
    let velocities = grid.velocities().unwrap().to_vec();
    for i in [0, 7, 20] {
        for j in [0, 9, 16] {
            let (x, z) = (x0 + 0.5 * i as f64, z0 + 0.5 * j as f64);
            let eta = waves.elevation(x, z, 2.5).unwrap();
            assert_eq!(grid.heights()[i * 17 + j], eta);
            let u = waves.velocity(&Point3::new(x, eta, z), 2.5);
            let k = 3 * (i * 17 + j);
            assert_eq!(Vector3::new(velocities[k], velocities[k + 1], velocities[k + 2]), u);
            // At a node the interpolation is the node's value, at every depth.
            assert!((grid.velocity(&Point3::new(x, eta - 1.0, z), 0.0) - u).norm() < 1e-12);
        }
    }
    // Bad velocities are refused by name; a grid without them cannot be given any.
    grid.velocities_mut().unwrap()[4] = f64::NAN;
    assert!(matches!(grid.update_planes(), Err(WaterError::InvalidParameter { name: "velocities", .. })));
    let mut plain = HeightField::<f64, Vec<f64>>::allocate(3, 3, [0.0, 0.0], 1.0, 0.0).unwrap();
    assert!(plain.velocities().is_none() && plain.fill_velocity(|_, _| Vector3::x()).is_err());
}
