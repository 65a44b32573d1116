//! The whole step with arbitrary poses, velocities, times, fluids, water parameters and
//! hydrodynamic coefficients (NaN, infinities, huge and tiny values), on hulls from a menu
//! (closed, open, inverted, with degenerate and duplicate triangles) or from the bytes.
//! Invariants: no panic; a success has finite outputs, counts within their bounds and a
//! wetted area no larger than the hull's; a sink that takes the pieces changes no bit of
//! the forces.
#![no_main]

use hull_core::nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use hull_core::water::{
    AiryWaves, FlatWater, GerstnerWaves, HeightField, WaterSurface, WaveComponent, WavePressure, WaveSampling,
};
use hull_core::{BodyMotion, BodyPose, Fluid, ForceKind, HydrodynamicParams, OwnedHull, Scratch, StepInput, shapes};
use hull_fuzz::{Input, accept};
use libfuzzer_sys::fuzz_target;

fn hull(input: &mut Input<'_>) -> Option<OwnedHull<f64>> {
    match input.byte() % 8 {
        0 => shapes::cuboid(input.vector(), 1 + u32::from(input.byte() % 3)).ok(),
        1 => shapes::icosphere(input.f64(), u32::from(input.byte() % 3)).ok(),
        2 => {
            shapes::wigley(input.f64(), input.f64(), input.f64(), input.f64(), 4 + u32::from(input.byte() % 8), 3).ok()
        }
        3 => shapes::torus(input.f64(), input.f64(), 6, 4).ok(),
        4 => {
            // Inverted: the unit box with every triangle reversed.
            let b = shapes::cuboid(hull_core::nalgebra::Vector3::new(0.5, 0.5, 0.5), 1).ok()?;
            let flipped = b.triangles().iter().map(|&[a, b, c]| [a, c, b]).collect();
            OwnedHull::new(b.vertices().to_vec(), flipped).ok()
        }
        5 => {
            // Open (a face removed) with a duplicate and a degenerate triangle added.
            let b = shapes::cuboid(hull_core::nalgebra::Vector3::new(1.0, 0.5, 0.5), 1).ok()?;
            let mut t = b.triangles()[2..].to_vec();
            t.push(t[0]);
            t.push([0, 0, 1]);
            OwnedHull::new(b.vertices().to_vec(), t).ok()
        }
        _ => {
            let n = 3 + usize::from(input.byte() % 12);
            let vertices = (0..n).map(|_| input.point()).collect();
            let triangles =
                (0..1 + input.byte() % 16).map(|_| [0, 1, 2].map(|_| u32::from(input.byte()) % n as u32)).collect();
            OwnedHull::new(vertices, triangles).ok()
        }
    }
}

/// The terms by kind: each hydrodynamic kind on or off, and each coefficient it has from the
/// bytes (so a kind added to hull-core is fuzzed here without an edit).
fn params(input: &mut Input<'_>) -> HydrodynamicParams<f64> {
    if input.bool() {
        return HydrodynamicParams::default();
    }
    let mut params = HydrodynamicParams::none();
    for kind in ForceKind::ALL.into_iter().filter(|k| k.is_hydrodynamic()) {
        if input.bool() {
            for name in HydrodynamicParams::<f64>::coefficient_names(kind) {
                params.set_coefficient(kind, name, input.f64()).expect("a listed coefficient");
            }
        }
    }
    // The one vector coefficient.
    if let Some(air) = &mut params.air {
        air.wind = input.vector();
    }
    params
}

fn run<W: WaterSurface<f64>>(input: &mut Input<'_>, hull: &OwnedHull<f64>, water: &W) {
    let view = hull.as_hull();
    let triangles = view.triangles().len();
    let mut scratch = Scratch::new(&view);
    let fluid = if input.bool() { Fluid::sea_water() } else { Fluid { density: input.f64(), gravity: input.f64() } };
    let params = params(input);
    for _ in 0..1 + input.byte() % 3 {
        let q = Quaternion::new(input.f64(), input.f64(), input.f64(), input.f64());
        let rotation = if input.bool() { UnitQuaternion::new_unchecked(q) } else { UnitQuaternion::new_normalize(q) };
        let position = Isometry3::from_parts(Translation3::from(input.vector()), rotation);
        let pose = BodyPose::new(position, input.point());
        let motion =
            BodyMotion { linear_velocity: input.vector(), angular_velocity: input.vector(), mass: input.f64() };
        let (time, dt) = (input.f64(), input.f64());
        // Corners are taken relative to the centre of mass: each piece's area carries a
        // rounding of ε r² with r the largest distance from it.
        let reach = view.vertices().iter().map(|v| (v - pose.center_of_mass).norm()).fold(0.0, f64::max);
        let slack = 16.0 * f64::EPSILON * reach * reach * triangles as f64;
        let hydrostatic = StepInput::new(pose, water).time(time).fluid(fluid);
        accept(&scratch.compute_with_pieces(&view, &hydrostatic), slack);
        let every = hydrostatic.motion(motion).dt(dt).params(params);
        // The same step without pieces, from the same slamming history: the same bits.
        let mut twin = scratch.clone();
        let all = scratch.compute_with_pieces(&view, &every);
        assert_eq!(all, twin.compute(&view, &every), "a sink changed the forces");
        if accept(&all, slack) {
            let pieces = scratch.submerged(&view).expect("the pieces of this hull");
            assert!(pieces.len() <= 2 * triangles && scratch.waterline().len() <= triangles);
            assert!(pieces.iter().all(|p| p.points.iter().all(|c| c.iter().all(|x| x.is_finite()))));
        }
        if input.bool() {
            scratch.reset_history();
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let mut input = Input::new(data);
    let Some(hull) = hull(&mut input) else { return };
    match input.byte() % 4 {
        0 => {
            let level = input.f64();
            run(&mut input, &hull, &FlatWater::new(level));
        }
        1 | 2 => {
            let depth = input.bool().then(|| input.f64());
            let comps: Result<Vec<_>, _> = (0..1 + input.byte() % 8)
                .map(|_| WaveComponent::new(input.f64(), input.f64(), input.f64(), input.f64(), depth, 9.81))
                .collect();
            let Ok(comps) = comps else { return };
            // Either pressure model: linear theory's (the default) or surface-following.
            let pressure = if input.bool() { WavePressure::Linear } else { WavePressure::SurfaceFollowing };
            if input.bool() {
                let Ok(waves) = AiryWaves::new(comps, input.f64(), depth) else { return };
                // Sampled on a grid around the body (any resolution the constructor takes,
                // the default included) or summed at the vertices.
                let sampling = match input.byte() % 3 {
                    0 => WaveSampling::Direct,
                    1 => WaveSampling::default(),
                    _ => WaveSampling::Grid { cells_per_wavelength: input.byte() as u16 * 4 },
                };
                let Ok(waves) = waves.with_pressure(pressure).with_sampling(sampling) else { return };
                run(&mut input, &hull, &waves);
            } else {
                let Ok(waves) = GerstnerWaves::new(comps, input.f64(), input.f64()) else { return };
                run(&mut input, &hull, &waves.with_pressure(pressure));
            }
        }
        _ => {
            // With or without a velocity per node (then every relative-velocity term reads it).
            let grid = match input.bool() {
                true => HeightField::<f64, Vec<f64>>::allocate_with_velocity(9, 9, [-4.0, -4.0], 1.0, 0.0),
                false => HeightField::<f64, Vec<f64>>::allocate(9, 9, [-4.0, -4.0], 1.0, 0.0),
            };
            let Ok(mut grid) = grid else { return };
            for h in grid.heights_mut() {
                *h = input.f64();
            }
            if let Some(velocities) = grid.velocities_mut() {
                for u in velocities {
                    *u = input.f64();
                }
            }
            let _ = grid.update_planes();
            run(&mut input, &hull, &grid);
        }
    }
});
