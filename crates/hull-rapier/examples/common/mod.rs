//! What the examples share: a ballasted Wigley-hull boat with an engine and a rudder.

#![allow(dead_code)]

use hull_core::hydrodynamics::Damping;
use hull_core::nalgebra::{Point3, Vector3};
use hull_core::{HydrodynamicParams, OwnedHull, shapes};
use hull_rapier::{FloatingBodyHandle, FloatingBodySet, HullSource, Rudder, Thruster};
use rapier3d::prelude::*;

/// A boat of the given length (m): a Wigley hull of beam L/6 and draft L/16, loaded to its
/// design draft, ballast below the waterline, an engine and a rudder at the stern.
pub fn boat(
    world: &mut PhysicsWorld,
    floating: &mut FloatingBodySet,
    length: f32,
    at: Vector,
    heading: f32,
) -> (RigidBodyHandle, FloatingBodyHandle) {
    let (beam, draft) = (length / 6.0, length / 16.0);
    let hull = shapes::wigley(length, beam, draft, draft, 30, 8).unwrap();
    add_hulls(world, floating, vec![hull], length, beam, draft, at, heading)
}

/// Two slender Wigley hulls 3 beams apart, carrying one body.
pub fn catamaran(
    world: &mut PhysicsWorld,
    floating: &mut FloatingBodySet,
    length: f32,
    at: Vector,
) -> (RigidBodyHandle, FloatingBodyHandle) {
    let (beam, draft) = (length / 12.0, length / 16.0);
    let one = shapes::wigley(length, beam, draft, draft, 30, 8).unwrap();
    let hulls = vec![
        one.translated(Vector3::new(0.0, 0.0, -1.5 * beam * 2.0)),
        one.translated(Vector3::new(0.0, 0.0, 1.5 * beam * 2.0)),
    ];
    add_hulls(world, floating, hulls, length, beam * 6.0, draft, at, 0.0)
}

#[allow(clippy::too_many_arguments)]
fn add_hulls(
    world: &mut PhysicsWorld,
    floating: &mut FloatingBodySet,
    hulls: Vec<OwnedHull<f32>>,
    length: f32,
    beam: f32,
    draft: f32,
    at: Vector,
    heading: f32,
) -> (RigidBodyHandle, FloatingBodyHandle) {
    let volume: f32 = hulls.iter().map(|h| 4.0 / 9.0 * hull_design_volume(h, draft)).sum();
    let mass = 1025.0 * volume;
    let body =
        world.bodies.insert(RigidBodyBuilder::dynamic().translation(at).rotation(Vector::new(0.0, heading, 0.0)));
    for hull in &hulls {
        let points: Vec<Vector> = hull.vertices().iter().map(|p| Vector::new(p.x, p.y, p.z)).collect();
        world.colliders.insert_with_parent(
            ColliderBuilder::convex_hull(&points).unwrap().mass(0.7 * mass / hulls.len() as f32),
            body,
            &mut world.bodies,
        );
    }
    // 30 % of the mass as ballast low in the hull.
    world.bodies[body].set_additional_mass_properties(
        MassProperties::new(
            Vector::new(0.0, -0.8 * draft, 0.0),
            0.3 * mass,
            Vector::splat(0.3 * mass * 0.05 * beam * beam),
        ),
        true,
    );
    let handle = floating.insert(&world.bodies, &world.colliders, body, HullSource::Meshes(hulls)).unwrap();
    let fb = floating.get_mut(handle).unwrap();
    let total = world.bodies[body].mass();
    let roll_inertia = total * beam * beam / 8.0;
    fb.params = Some(HydrodynamicParams {
        damping: Some(Damping::from_decay_time(total, roll_inertia, 2.0)),
        ..HydrodynamicParams::default()
    });
    fb.thrusters.push(Thruster::new(Point3::new(-0.45 * length, -0.6 * draft, 0.0), Vector3::x(), 0.08 * total * 9.81));
    fb.rudders.push(Rudder::new(Point3::new(-0.48 * length, -0.6 * draft, 0.0), 0.01 * length * length / 4.0));
    let _ = length;
    (body, handle)
}

/// `L · B · T` of a Wigley hull mesh from its bounds (the (4/9) factor is applied by the caller).
fn hull_design_volume(hull: &OwnedHull<f32>, draft: f32) -> f32 {
    let p = hull.properties();
    (p.bounds_max.x - p.bounds_min.x) * (p.bounds_max.z - p.bounds_min.z) * draft
}

/// Heel (roll about the body's forward axis) and pitch of a body, degrees.
pub fn heel_and_pitch(rb: &RigidBody) -> (f32, f32) {
    let forward = rb.rotation() * Vector::X;
    let side = rb.rotation() * Vector::Z;
    (side.y.asin().to_degrees(), forward.y.asin().to_degrees())
}

/// Heading of the body's forward axis, degrees from +X towards +Z.
pub fn heading(rb: &RigidBody) -> f32 {
    let forward = rb.rotation() * Vector::X;
    forward.z.atan2(forward.x).to_degrees()
}

/// The command line every example takes: `[--record PATH [--record-every N]] [positional…]`.
pub struct Args {
    /// Arguments that are not options, in order.
    pub positional: Vec<String>,
    record: Option<(std::path::PathBuf, u32)>,
}

impl Args {
    /// Parses `std::env::args`; prints the usage and exits on a malformed option.
    pub fn parse() -> Self {
        let usage = |message: &str| -> ! {
            eprintln!("{message}\nusage: [--record PATH [--record-every N]] [arguments]");
            std::process::exit(2)
        };
        let (mut positional, mut path, mut every) = (Vec::new(), None, 1u32);
        let mut args = std::env::args().skip(1);
        while let Some(arg) = args.next() {
            match arg.as_str() {
                "--record" => path = Some(args.next().unwrap_or_else(|| usage("--record needs a path")).into()),
                "--record-every" => {
                    every = args
                        .next()
                        .and_then(|n| n.parse().ok())
                        .filter(|&n| n >= 1)
                        .unwrap_or_else(|| usage("--record-every needs a positive integer"))
                }
                _ => positional.push(arg),
            }
        }
        Self { positional, record: path.map(|p| (p, every)) }
    }

    /// The recorder asked for on the command line, if any.
    pub fn recording(&self) -> Recording {
        Recording::start(self.record.clone())
    }
}

/// `--record PATH`: the run written to an MCAP file for Foxglove (needs the `mcap`
/// feature: `cargo run --release -p hull-rapier --features mcap --example boat -- --record boat.mcap`).
pub struct Recording {
    #[cfg(feature = "mcap")]
    recorder: Option<(hull_rapier::record::Recorder<std::io::BufWriter<std::fs::File>>, std::path::PathBuf)>,
}

impl Recording {
    #[cfg(feature = "mcap")]
    fn start(request: Option<(std::path::PathBuf, u32)>) -> Self {
        use hull_rapier::record::{RecordOptions, Recorder};
        let recorder = request.map(|(path, every)| {
            let options = RecordOptions { every, ..RecordOptions::default() };
            let recorder = Recorder::create(&path, options).unwrap_or_else(|e| {
                eprintln!("cannot record to {}: {e}", path.display());
                std::process::exit(1)
            });
            (recorder, path)
        });
        Self { recorder }
    }

    #[cfg(not(feature = "mcap"))]
    fn start(request: Option<(std::path::PathBuf, u32)>) -> Self {
        if request.is_some() {
            eprintln!(
                "--record needs hull-rapier's `mcap` feature: \
                 cargo run --release -p hull-rapier --features mcap --example <name> -- --record run.mcap"
            );
            std::process::exit(2);
        }
        Self {}
    }

    /// When recording, switches every body's `keep_pieces` on, so that the recording shows
    /// their wetted surfaces (the forces are the same either way).
    pub fn keep_pieces(&self, floating: &mut FloatingBodySet) {
        #[cfg(feature = "mcap")]
        if self.recorder.is_some() {
            let handles: Vec<_> = floating.iter().map(|(h, _)| h).collect();
            for h in handles {
                if let Some(body) = floating.get_mut(h) {
                    body.keep_pieces = true;
                }
            }
        }
        #[cfg(not(feature = "mcap"))]
        let _ = floating;
    }

    /// Records the state after a step at simulation time `time` (s), when recording.
    pub fn record<W: hull_core::water::WaterSurface<f32> + ?Sized>(
        &mut self,
        time: f32,
        world: &PhysicsWorld,
        floating: &FloatingBodySet,
        water: &W,
    ) {
        #[cfg(feature = "mcap")]
        if let Some((recorder, path)) = self.recorder.as_mut()
            && let Err(e) = recorder.record(f64::from(time), &world.bodies, floating, water)
        {
            // Dropping the recorder on the way out finishes what was written.
            eprintln!("recording to {} stopped: {e}", path.display());
            self.recorder = None;
        }
        #[cfg(not(feature = "mcap"))]
        let _ = (time, world, floating, water);
    }

    /// Finishes the file and says where it is.
    pub fn finish(self) {
        #[cfg(feature = "mcap")]
        if let Some((recorder, path)) = self.recorder {
            let steps = recorder.recorded_steps();
            match recorder.finish() {
                Ok(_) => println!("\nrecorded {steps} steps to {} (open it in Foxglove)", path.display()),
                Err(e) => eprintln!("recording to {} failed: {e}", path.display()),
            }
        }
    }
}
