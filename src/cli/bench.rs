//! `sluice bench`: fixed cases for a fixed number of advection steps; prints a table and
//! optionally writes JSON records. Throughput counts every particle (fluid and boundary) times
//! acoustic sub-steps per wall second.

use crate::scene::{SceneSpec, load_scene};
use crate::sim::{SimClock, SphState, StageTimers, headless_app};
use clap::Args;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug, Clone)]
pub struct BenchArgs {
    /// Write the records as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Advection steps per case (after 5 warm-up steps).
    #[arg(long, default_value_t = 40)]
    pub steps: u64,
    /// Only cases whose name contains this.
    #[arg(long)]
    pub case: Option<String>,
    /// Threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
}

/// One benchmark result.
#[derive(Serialize, Clone, Debug)]
pub struct Record {
    pub case: String,
    pub dim: usize,
    pub particles: usize,
    pub steps: u64,
    pub advection_steps: u64,
    pub wall_s: f64,
    pub particle_steps_per_s: f64,
    pub wall_s_per_sim_s: f64,
    pub stage_share: BTreeMap<String, f64>,
}

/// (name, scene file, overrides)
fn cases() -> Vec<(&'static str, &'static str, Vec<String>)> {
    vec![
        ("dam_break_2d_100k", "scenes/dam_break_2d.ron", vec!["particle_spacing=0.0035".into()]),
        ("spheric_3d_100k", "scenes/dam_break_obstacle_3d.ron", vec!["particle_spacing=0.02".into()]),
        ("dambreak_val2d_dx0.01", "scenes/bench/dambreak_val2d.ron", vec!["particle_spacing=0.01".into()]),
        ("dambreak_val2d_dx0.005", "scenes/bench/dambreak_val2d.ron", vec!["particle_spacing=0.005".into()]),
    ]
}

fn measure<const D: usize>(name: &str, scene: SceneSpec, steps: u64, threads: Option<usize>) -> Record {
    let mut app = headless_app(scene, threads);
    crate::sim::app::ready(&mut app);
    for _ in 0..5 {
        app.update();
    }
    let c0 = app.world().resource::<SimClock>().clone();
    let t0 = app.world().resource::<StageTimers>().clone();
    let start = Instant::now();
    for _ in 0..steps {
        app.update();
    }
    let wall = start.elapsed().as_secs_f64();
    let world = app.world();
    let c1 = world.resource::<SimClock>();
    let t1 = world.resource::<StageTimers>();
    let mut diff = StageTimers::default();
    for k in 0..diff.seconds.len() {
        diff.seconds[k] = t1.seconds[k] - t0.seconds[k];
    }
    Record {
        case: name.into(),
        dim: D,
        particles: world.resource::<SphState<D>>().particles.len(),
        steps: c1.acoustic_steps - c0.acoustic_steps,
        advection_steps: c1.advection_steps - c0.advection_steps,
        wall_s: wall,
        particle_steps_per_s: (c1.particle_steps - c0.particle_steps) as f64 / wall,
        wall_s_per_sim_s: wall / (c1.time - c0.time).max(1e-12),
        stage_share: diff.shares().into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
    }
}

pub fn bench(args: &BenchArgs) -> i32 {
    let mut records = Vec::new();
    println!("{:<26} {:>3} {:>9} {:>7} {:>8} {:>12} {:>10} {:>6} {:>6}", "case", "dim", "particles", "substeps", "wall_s", "Mpart-step/s", "wall/sim", "sync%", "bin%");
    for (name, file, overrides) in cases() {
        if args.case.as_deref().is_some_and(|c| !name.contains(c)) {
            continue;
        }
        let mut scene = match load_scene(file.as_ref(), &overrides) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("error: {e}");
                return 2;
            }
        };
        scene.end_time = 1e9;
        let r = match scene.dimension {
            2 => measure::<2>(name, scene, args.steps, args.threads),
            _ => measure::<3>(name, scene, args.steps, args.threads),
        };
        println!(
            "{:<26} {:>3} {:>9} {:>7} {:>8.2} {:>12.2} {:>10.1} {:>6.1} {:>6.1}",
            r.case,
            r.dim,
            r.particles,
            r.steps,
            r.wall_s,
            r.particle_steps_per_s / 1e6,
            r.wall_s_per_sim_s,
            100.0 * r.stage_share["sync"],
            100.0 * r.stage_share["bin"]
        );
        records.push(r);
    }
    if let Some(path) = &args.json {
        let json = serde_json::to_string_pretty(&records).expect("records serialise");
        if let Err(e) = std::fs::write(path, json) {
            eprintln!("error: cannot write {}: {e}", path.display());
            return 1;
        }
    }
    0
}
