//! A probe of your own: a bevy system that reads the particles as entities during a headless
//! run. Sluice keeps the numerical state in plain arrays (`SphState`); the particle entities'
//! `ParticleState` components mirror it on the steps a `ParticleMirror` asks for, and any system
//! ordered after `SphSystems::Writeback` in `FixedUpdate` can query them like any other entity.
//!
//! This one follows the surge front of a dam break (the largest x of any fluid particle) and the
//! height of the water's centre of mass:
//!
//!     cargo run --release --example custom_probe -- [SCENE.ron] [UNTIL_S]
//!
//! (default: scenes/dam_break_2d.ron at 2 cm spacing, to t = 0.3 s).

use bevy::prelude::*;
use sluice::scene::load_scene;
use sluice::sim::entities::{Particle, ParticleMirror, ParticleState, particle_mirror_due};
use sluice::sim::{SimClock, SimStatus, SphSystems, run_headless};
use sluice::session::headless_app;

/// What the probe has measured: (t, front x, centre-of-mass height) per mirrored step.
#[derive(Resource, Default, Debug)]
pub struct SurgeFront {
    pub samples: Vec<(f64, f32, f32)>,
}

/// The probe: runs after the particle states are written back, on the same steps.
pub fn measure_surge_front(
    clock: Res<SimClock>,
    particles: Query<(&Particle, &ParticleState)>,
    mut front: ResMut<SurgeFront>,
) {
    let (mut x_max, mut height, mut n) = (f32::MIN, 0.0f64, 0usize);
    for (particle, state) in &particles {
        if particle.fluid {
            x_max = x_max.max(state.position[0]);
            // The last used axis is vertical: y in 2D, z in 3D (unused axes are 0).
            let up = if state.position[2] != 0.0 { 2 } else { 1 };
            height += state.position[up] as f64;
            n += 1;
        }
    }
    front
        .samples
        .push((clock.time, x_max, (height / n.max(1) as f64) as f32));
}

/// Adds the probe to `app`, reading the particles every `every` advection steps.
pub fn add_surge_front_probe(app: &mut App, every: u32) {
    app.insert_resource(ParticleMirror { every })
        .init_resource::<SurgeFront>()
        .add_systems(
            FixedUpdate,
            measure_surge_front
                .after(SphSystems::Writeback)
                .run_if(particle_mirror_due),
        );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (path, overrides) = match args.first() {
        Some(p) => (std::path::PathBuf::from(p), vec![]),
        None => (
            std::path::PathBuf::from("scenes/dam_break_2d.ron"),
            vec!["particle_spacing=0.02".to_owned()],
        ),
    };
    let until: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(0.3);
    let scene = match load_scene(&path, &overrides) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let mut app = headless_app(scene, None);
    add_surge_front_probe(&mut app, 10);
    if let SimStatus::Failed(m) = run_headless(&mut app, Some(until), |_| {}) {
        eprintln!("run failed: {m}");
        std::process::exit(1);
    }
    println!("t [s]     front x [m]   centre-of-mass height [m]");
    for (t, x, z) in &app.world().resource::<SurgeFront>().samples {
        println!("{t:.4}    {x:.4}        {z:.4}");
    }
}
