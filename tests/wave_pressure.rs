//! Linear incident-wave (Froude–Krylov) pressure against linear wave theory
//! (`WavePressure::Linear`, the default for Airy, Gerstner and sea-state waves):
//!
//! - a sphere fully submerged at several depths: `F = ρ g V a k e^{k y_c}`, horizontal in
//!   phase with `sin θ_c` and vertical with `−cos θ_c` (exact for a sphere, by the mean-value
//!   property of the harmonic incident potential), within 3 % on a fine mesh and converging
//!   under refinement; in finite depth, the `cosh` profile's gradient;
//! - a floating box's heave excitation, `ρ g a B e^{−kT} (2/k) sin(kL/2)`, where the
//!   surface-following pressure gives `e^{kT}` times more;
//! - long waves: linear and surface-following pressure agree, the more the longer the waves.
//!
//! Forces are compared by their first harmonic over a period (16 equally spaced instants:
//! the projection is exact for the fundamental, and the Wheeler stretching's second-order
//! terms fall in the other harmonics).

use std::f64::consts::{PI, TAU};

use hull_core::nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use hull_core::water::{AiryWaves, GerstnerWaves, WaterSurface, WaveComponent, WavePressure};
use hull_core::{BodyPose, Fluid, OwnedHull, Scratch, StepInput, shapes};

const G: f64 = 9.81;
const SAMPLES: usize = 16;

/// The first harmonic `(c, s)` of `f(t)` over one period: `f ≈ f₀ + c cos ωt + s sin ωt`,
/// for the force at pose `pose` in `water` (the component `axis` of the force).
fn first_harmonic<W: WaterSurface<f64>>(
    hull: &OwnedHull<f64>,
    pose: Isometry3<f64>,
    water: &W,
    period: f64,
) -> [(f64, f64); 3] {
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let mut out = [(0.0, 0.0); 3];
    for i in 0..SAMPLES {
        let t = period * i as f64 / SAMPLES as f64;
        let phase = TAU * i as f64 / SAMPLES as f64;
        let input = StepInput::new(BodyPose::new(pose, Point3::origin()), water).time(t).fluid(Fluid::sea_water());
        let f = scratch.compute(&view, &input).unwrap().force;
        for (axis, (c, s)) in out.iter_mut().enumerate() {
            *c += 2.0 * f[axis] * phase.cos() / SAMPLES as f64;
            *s += 2.0 * f[axis] * phase.sin() / SAMPLES as f64;
        }
    }
    out
}

/// `|(c, s) − (c₀, s₀)| / |(c₀, s₀)|`: amplitude and phase together.
fn harmonic_error(got: (f64, f64), expected: (f64, f64)) -> f64 {
    ((got.0 - expected.0).powi(2) + (got.1 - expected.1).powi(2)).sqrt() / expected.0.hypot(expected.1)
}

/// The submerged sphere: wave `η = a cos(k x − ω t)` along +X, sphere centre at `(0, y_c, 0)`,
/// so `θ_c = −ω t`: `F_x = A sin θ_c = −A sin ωt`, `F_y − ρgV = −A cos θ_c = −A cos ωt`.
fn sphere_errors(subdivisions: u32, a: f64, depth_of_centre: f64, water_depth: Option<f64>) -> (f64, f64) {
    let wavelength = 20.0;
    let c = WaveComponent::new(a, wavelength, 0.0, 0.0, water_depth, G).unwrap();
    let waves = AiryWaves::new([c], 0.0, water_depth).unwrap();
    let k = c.wavenumber;
    let hull = shapes::icosphere(1.0, subdivisions).unwrap();
    let volume = 4.0 / 3.0 * PI;
    let rho_g = Fluid::<f64>::sea_water().specific_weight();
    let yc = -depth_of_centre;
    // The incident potential's pressure gradient at the centre (mean value over the ball):
    // deep water e^{k y}; finite depth cosh(k(y + D))/cosh(kD) horizontally, sinh/cosh vertically.
    let (horizontal, vertical) = match water_depth {
        None => ((k * yc).exp(), (k * yc).exp()),
        Some(d) => ((k * (yc + d)).cosh() / (k * d).cosh(), (k * (yc + d)).sinh() / (k * d).cosh()),
    };
    let amplitude = rho_g * volume * a * k;
    let [fx, fy, _] = first_harmonic(&hull, Isometry3::translation(0.0, yc, 0.0), &waves, c.period());
    (harmonic_error(fx, (0.0, -amplitude * horizontal)), harmonic_error(fy, (-amplitude * vertical, 0.0)))
}

#[test]
fn a_submerged_sphere_feels_the_decayed_wave_force_and_converges() {
    // The case, a = 0.3 m: within 3 % on 20 480 triangles (the rest is the mesh and
    // the stretching's (ka)² ≈ 0.9 % terms in the fundamental).
    for depth in [2.0, 4.0, 8.0] {
        let (ex, ey) = sphere_errors(5, 0.3, depth, None);
        assert!(ex < 0.03 && ey < 0.03, "depth {depth}: {ex} {ey}");
    }
    // Convergence, at a = 0.03 m where the nonlinear terms are 1e-5: the error falls with each
    // refinement (each level quarters the triangles' area) to 0.1 %.
    for depth in [2.0, 4.0, 8.0] {
        let errors: Vec<(f64, f64)> = (2..=5).map(|s| sphere_errors(s, 0.03, depth, None)).collect();
        for w in errors.windows(2) {
            assert!(w[1].0 < 0.6 * w[0].0 && w[1].1 < 0.6 * w[0].1, "depth {depth}: {errors:?}");
        }
        let (fine_x, fine_y) = errors[errors.len() - 1];
        assert!(fine_x < 1e-3 && fine_y < 1e-3, "depth {depth}: {errors:?}");
    }
    // Finite depth: the sphere at 4 m in 8 m of water, the cosh/sinh profiles.
    let (ex, ey) = sphere_errors(5, 0.03, 4.0, Some(8.0));
    assert!(ex < 1e-3 && ey < 1e-3, "finite depth: {ex} {ey}");
}

#[test]
fn surface_following_pressure_does_not_decay_on_the_submerged_sphere() {
    // Kerner's pressure: the horizontal force of the sphere is ρ g V a k at every depth.
    let c = WaveComponent::new(0.3, 20.0, 0.0, 0.0, None, G).unwrap();
    let waves = AiryWaves::new([c], 0.0, None).unwrap().with_pressure(WavePressure::SurfaceFollowing);
    let hull = shapes::icosphere(1.0, 4).unwrap();
    let amplitude = Fluid::<f64>::sea_water().specific_weight() * 4.0 / 3.0 * PI * 0.3 * c.wavenumber;
    for depth in [2.0, 8.0] {
        let [fx, fy, _] = first_harmonic(&hull, Isometry3::translation(0.0, -depth, 0.0), &waves, c.period());
        assert!(harmonic_error(fx, (0.0, -amplitude)) < 0.03, "{fx:?}");
        assert!(fy.0.hypot(fy.1) < 1e-6 * amplitude, "no vertical wave force: {fy:?}");
    }
}

/// A box of length `L` (along the waves), beam `B` and draft `T`, held at its waterline:
/// linear theory's Froude–Krylov heave force `ρ g a B e^{−kT} (2/k) sin(kL/2)` (the bottom
/// only; the sides are vertical), in phase with `cos ωt`.
#[test]
fn a_floating_box_heave_excitation_follows_linear_theory() {
    let (length, beam, draft, a) = (2.0, 1.0, 0.5, 0.01);
    let hull = shapes::cuboid(Vector3::new(length / 2.0, draft, beam / 2.0), 32).unwrap();
    let pose = Isometry3::translation(0.0, 0.0, 0.0);
    let rho_g = Fluid::<f64>::sea_water().specific_weight();
    for wavelength in [6.0, 12.0, 40.0] {
        let c = WaveComponent::new(a, wavelength, 0.0, 0.0, None, G).unwrap();
        let k = c.wavenumber;
        let linear = AiryWaves::new([c], 0.0, None).unwrap();
        let following = linear.clone().with_pressure(WavePressure::SurfaceFollowing);
        let expected = rho_g * a * beam * (-k * draft).exp() * (2.0 / k) * (k * length / 2.0).sin();
        let [_, fy, _] = first_harmonic(&hull, pose, &linear, c.period());
        assert!(harmonic_error(fy, (expected, 0.0)) < 0.01, "λ {wavelength}: {fy:?} vs {expected}");
        // Kerner's model overestimates it by e^{kT}: 1.69×, 1.30×, 1.08× here.
        let [_, fy_following, _] = first_harmonic(&hull, pose, &following, c.period());
        let ratio = fy_following.0 / fy.0;
        assert!((ratio / (k * draft).exp() - 1.0).abs() < 0.01, "λ {wavelength}: ratio {ratio}");
    }
}

#[test]
fn in_long_waves_linear_pressure_reduces_to_the_surface_following_one() {
    // A Wigley hull in waves 100 to 10 000 m long: the two pressures differ by about k T of
    // the wave force, so the difference falls tenfold per decade of wavelength.
    let hull = shapes::wigley(10.0, 1.2, 0.6, 0.5, 24, 8).unwrap();
    let pose =
        Isometry3::from_parts(Vector3::new(3.0, -0.05, 1.0).into(), UnitQuaternion::from_euler_angles(0.05, 0.3, 0.02));
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    let mut previous = f64::INFINITY;
    for wavelength in [100.0, 1000.0, 10_000.0] {
        let c = WaveComponent::new(0.5, wavelength, 0.2, 0.4, None, G).unwrap();
        let linear = AiryWaves::new([c], 0.0, None).unwrap();
        let following = linear.clone().with_pressure(WavePressure::SurfaceFollowing);
        let mut worst: f64 = 0.0;
        for t in [0.0, 2.0, 5.0, 11.0] {
            let input = |w| StepInput::new(BodyPose::new(pose, Point3::origin()), w).time(t);
            let a = scratch.compute(&view, &input(&linear)).unwrap().force;
            let b = scratch.compute(&view, &input(&following)).unwrap().force;
            worst = worst.max((a - b).norm() / b.norm());
        }
        let kt = c.wavenumber * 0.6;
        assert!(worst <= kt, "λ {wavelength}: relative difference {worst} vs k T = {kt}");
        assert!(worst < previous / 5.0, "λ {wavelength}: {worst} after {previous}");
        previous = worst;
    }
}

#[test]
fn gerstner_pressure_is_linear_theory_at_zero_steepness_and_zero_on_its_surface() {
    let comps = [
        WaveComponent::new(0.3, 20.0, 0.0, 0.0, None, G).unwrap(),
        WaveComponent::new(0.1, 7.0, 0.7, 1.0, None, G).unwrap(),
    ];
    let airy = AiryWaves::new(comps, 0.0, None).unwrap();
    let flat_gerstner = GerstnerWaves::new(comps, 0.0, 0.0).unwrap();
    let steep = GerstnerWaves::new(comps, 0.0, 0.8).unwrap();
    let hull = shapes::icosphere(1.0, 3).unwrap();
    let view = hull.as_hull();
    let mut scratch = Scratch::new(&view);
    for (x, y, t) in [(1.0, -0.4, 0.3), (5.0, -2.5, 1.7), (-3.0, 0.1, 4.0)] {
        let pose = BodyPose::new(Isometry3::translation(x, y, 0.5), Point3::origin());
        let a = scratch.compute(&view, &StepInput::new(pose, &airy).time(t)).unwrap();
        let b = scratch.compute(&view, &StepInput::new(pose, &flat_gerstner).time(t)).unwrap();
        assert!((a.force - b.force).norm() < 1e-9 * a.force.norm(), "{} vs {}", a.force, b.force);
    }
    // On the steep surface the head is zero, under it negative, above it the height.
    for (x, z, t) in [(0.3, 0.0, 0.0), (4.1, 2.0, 1.1), (-7.5, -1.0, 3.3)] {
        let eta = steep.elevation(x, z, t).unwrap();
        for (dy, sign) in [(0.0, 0.0), (-0.2, -1.0), (0.2, 1.0)] {
            let p = Point3::new(x, eta + dy, z);
            let mut head = [dy];
            steep.pressure_heads(&[p], t, &mut head).unwrap();
            assert!(head[0] * sign >= 0.0 && (sign != 0.0 || head[0] == 0.0), "{dy}: {}", head[0]);
            if sign > 0.0 {
                assert_eq!(head[0], dy);
            }
        }
    }
}
