//! `sluice bench`: fixed cases for a fixed number of advection steps; prints a table and
//! optionally writes JSON records. Throughput counts every particle (fluid and boundary) times
//! acoustic sub-steps per wall second.

use crate::reference::martin_moyce::{relative_errors, surge_front_table};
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
    /// Advection steps per throughput case (after 5 warm-up steps); the DualSPHysics cases run to
    /// T = 2.5 of Martin & Moyce instead (time to solution).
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
    /// Simulated time covered [s].
    pub simulated_s: f64,
    /// Largest |Z − Z_MM|/Z_MM for T ≤ 2.5 (time-to-solution cases only).
    pub surge_front_max_error: Option<f64>,
}

/// How long a case runs.
#[derive(Clone, Copy, Debug)]
enum Length {
    /// A fixed number of advection steps (throughput).
    Steps,
    /// To T = t·√(2g/a) = 2.5 of the Martin & Moyce column (a = 1 m): time to solution, with the
    /// surge-front error against the table.
    ToMartinMoyce,
}

/// Martin & Moyce's table, as the tests use it.
const MM_TABLE: &str = include_str!("../../tests/data/mm1952_surge_front.csv");

/// (name, scene file, overrides, length)
fn cases() -> Vec<(&'static str, &'static str, Vec<String>, Length)> {
    vec![
        (
            "dam_break_2d_100k",
            "scenes/dam_break_2d.ron",
            vec!["particle_spacing=0.0028".into()],
            Length::Steps,
        ),
        (
            "spheric_3d_100k",
            "scenes/dam_break_obstacle_3d.ron",
            vec!["particle_spacing=0.025".into()],
            Length::Steps,
        ),
        (
            "dambreak_val2d_dx0.01",
            "scenes/bench/dambreak_val2d.ron",
            vec!["particle_spacing=0.01".into()],
            Length::ToMartinMoyce,
        ),
        (
            "dambreak_val2d_dx0.005",
            "scenes/bench/dambreak_val2d.ron",
            vec!["particle_spacing=0.005".into()],
            Length::ToMartinMoyce,
        ),
    ]
}

fn measure<const D: usize>(
    name: &str,
    scene: SceneSpec,
    steps: u64,
    length: Length,
    threads: Option<usize>,
) -> Record {
    let mut app = headless_app(scene, threads);
    crate::sim::app::ready(&mut app);
    let warmup = match length {
        Length::Steps => 5,
        Length::ToMartinMoyce => 0,
    };
    for _ in 0..warmup {
        app.update();
    }
    let c0 = app.world().resource::<SimClock>().clone();
    let t0 = app.world().resource::<StageTimers>().clone();
    let start = Instant::now();
    let t_scale = (2.0 * 9.81f64).sqrt();
    match length {
        Length::Steps => {
            for _ in 0..steps {
                app.update();
            }
        }
        Length::ToMartinMoyce => {
            app.world_mut().resource_mut::<SimClock>().end_time = 2.55 / t_scale;
            while *app.world().resource::<crate::sim::SimStatus>() == crate::sim::SimStatus::Running
            {
                app.update();
            }
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let surge_front_max_error = match length {
        Length::Steps => None,
        Length::ToMartinMoyce => {
            let sim = crate::sim::probes::scaled_series(app.world_mut(), "front", t_scale, 1.0)
                .expect("the case has a surge-front probe");
            let table = surge_front_table(MM_TABLE);
            Some(
                relative_errors(&sim, &table, 2.5)
                    .iter()
                    .map(|e| e.1.abs())
                    .fold(0.0, f64::max),
            )
        }
    };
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
        stage_share: diff
            .shares()
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect(),
        simulated_s: c1.time - c0.time,
        surge_front_max_error,
    }
}

pub fn bench(args: &BenchArgs) -> i32 {
    let mut records = Vec::new();
    println!(
        "{:<24} {:>3} {:>9} {:>8} {:>8} {:>8} {:>12} {:>9} {:>6} {:>6} {:>9}",
        "case",
        "dim",
        "particles",
        "substeps",
        "sim_s",
        "wall_s",
        "Mpart-step/s",
        "wall/sim",
        "sync%",
        "bin%",
        "MM_err%"
    );
    for (name, file, overrides, length) in cases() {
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
        if let Length::Steps = length {
            scene.end_time = 1e9;
        }
        let r = match scene.dimension {
            2 => measure::<2>(name, scene, args.steps, length, args.threads),
            _ => measure::<3>(name, scene, args.steps, length, args.threads),
        };
        println!(
            "{:<24} {:>3} {:>9} {:>8} {:>8.4} {:>8.2} {:>12.2} {:>9.1} {:>6.1} {:>6.1} {:>9}",
            r.case,
            r.dim,
            r.particles,
            r.steps,
            r.simulated_s,
            r.wall_s,
            r.particle_steps_per_s / 1e6,
            r.wall_s_per_sim_s,
            100.0 * r.stage_share["sync"],
            100.0 * r.stage_share["bin"],
            r.surge_front_max_error
                .map(|e| format!("{:.1}", 100.0 * e))
                .unwrap_or_else(|| "-".into())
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
