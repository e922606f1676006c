//! `sluice bench`: fixed cases for a fixed number of advection steps; prints a table and
//! optionally writes JSON records. Throughput counts every particle (fluid and boundary) times
//! acoustic sub-steps per wall second. The seed's 3D case runs at several spacings with its
//! memory per particle, and its cost at the paper's dx = 0.002 m is run when it fits in memory
//! or else extrapolated (and labelled so).

use crate::reference::martin_moyce::{relative_errors, surge_front_table};
use crate::scene::{SceneSpec, load_scene};
use crate::sim::device::DeviceKind;
use crate::sim::{SimClock, StageTimers, WorkCounters};
use clap::Args;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

pub(super) use super::bench_cases::{Length, SEED_3D_PAPER, cases};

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
    /// Strong scaling instead: the throughput cases split across each of these rank counts
    /// (in-process ranks sharing the threads), e.g. --ranks 1,2.
    #[arg(long, value_delimiter = ',', value_name = "N,N,…")]
    pub ranks: Option<Vec<usize>>,
    /// What each effect costs instead: the seed's 2D dam break with each effect added alone to
    /// `Gravity` (and Sod's tube for the gas-only ones), --steps advection steps each, in
    /// --rounds alternating rounds; prints a markdown table of the time per step each adds.
    #[arg(long, conflicts_with = "ranks")]
    pub effects: bool,
    /// Rounds of `--effects` or `--baseline` (the median is reported).
    #[arg(long, default_value_t = 3)]
    pub rounds: usize,
    /// Compare with another `sluice` binary: each chosen case (`--case`) runs with this binary
    /// and with that one, alternating, each run a fresh process, `--rounds` times; prints both
    /// throughputs and their ratio (the figure that holds on a noisy machine).
    #[arg(long, value_name = "PATH", conflicts_with_all = ["ranks", "effects"])]
    pub baseline: Option<PathBuf>,
    /// Where the cases run: `cpu` (default) or `gpu` (a build with `--features gpu`): prints the
    /// adapter and backend, and each case's share of wall time spent moving state between host
    /// and device. A case the GPU path does not run is skipped with the reason.
    #[arg(long, value_enum, conflicts_with_all = ["ranks", "effects", "baseline"])]
    pub device: Option<crate::sim::device::DeviceKind>,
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
    /// Resident memory the case added (VmRSS after its steps minus before its app was built),
    /// per particle [bytes]; None when it did not grow (memory freed by an earlier, larger case
    /// was reused), so run cases in increasing size to read it.
    pub bytes_per_particle: Option<f64>,
    /// Pressure-pair evaluations (the momentum and continuity passes, each pair once per pass)
    /// per particle-step: twice the directed pairs per particle of a sub-step.
    pub pair_evaluations_per_particle_step: f64,
    /// True when the figures are projected from a smaller run rather than measured.
    pub extrapolated: bool,
    /// What ran the case (`device`, `adapter`, `backend`, `software`).
    #[serde(flatten)]
    pub device: crate::sim::device::DeviceReport,
    /// Share of the measured wall time spent moving state between host and device.
    pub transfer_share: f64,
}

/// Martin & Moyce's table, as the tests use it.
const MM_TABLE: &str = include_str!("../../tests/data/mm1952_surge_front.csv");

/// A case's scene: loaded with its overrides; a case of a fixed number of steps gets an end it
/// never reaches.
pub(super) fn case_scene(
    file: &str,
    overrides: &[String],
    length: Length,
) -> Result<SceneSpec, String> {
    let mut scene = load_scene(file.as_ref(), overrides).map_err(|e| e.to_string())?;
    if let Length::Steps | Length::FewSteps(_) = length {
        scene.end_time = 1e9;
    }
    Ok(scene)
}

/// Resident set size of this process [bytes] (Linux; None elsewhere).
fn resident_bytes() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// Memory the kernel could still give this process [bytes] (Linux; None elsewhere).
fn available_bytes() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

pub(super) fn measure(
    name: &str,
    scene: SceneSpec,
    steps: u64,
    length: Length,
    threads: Option<usize>,
) -> Record {
    measure_on(name, scene, steps, length, threads, DeviceKind::Cpu).expect("the CPU runs every case")
}

/// [`measure`] on `device`; the reason where the GPU path cannot run the case.
pub(super) fn measure_on(
    name: &str,
    scene: SceneSpec,
    steps: u64,
    length: Length,
    threads: Option<usize>,
    device: DeviceKind,
) -> Result<Record, String> {
    let rss0 = resident_bytes();
    let mut app = crate::session::headless_app_on(scene, threads, None, device);
    if let Some(why) = app.world().get_resource::<crate::sim::device::DeviceFallback>() {
        return Err(why.0.clone());
    }
    // The particle entities mirrored every step, as for a reader of them (the window, a user's
    // probe): the sync share is what that costs. A run without a reader writes nothing. Not on a
    // device, where it would read the whole state back every step: there the host copy is read
    // only where the case ends.
    if device == DeviceKind::Cpu {
        app.insert_resource(crate::sim::entities::ParticleMirror { every: 1 });
    }
    crate::sim::app::ready(&mut app);
    let warmup = match length {
        Length::Steps => 5,
        Length::FewSteps(_) => 1,
        Length::ToMartinMoyce | Length::ToTime(_) => 0,
    };
    for _ in 0..warmup {
        app.update();
    }
    let c0 = app.world().resource::<SimClock>().clone();
    let t0 = app.world().resource::<StageTimers>().clone();
    let transfers = |world: &bevy::prelude::World| crate::session::sim(world).transfer_seconds(world);
    let x0 = transfers(app.world());
    let pairs0 = app.world().resource::<WorkCounters>().pressure_pairs;
    let start = Instant::now();
    let t_scale = (2.0 * 9.81f64).sqrt();
    // A time-to-solution case runs to its end; a throughput case a number of advection steps.
    let (end_time, steps) = match length {
        Length::Steps => (None, steps),
        Length::FewSteps(n) => (None, steps.min(n)),
        Length::ToMartinMoyce => (Some(2.55 / t_scale), 0),
        Length::ToTime(t) => (Some(t), 0),
    };
    if let Some(t) = end_time {
        app.world_mut().resource_mut::<SimClock>().end_time = t;
        while *app.world().resource::<crate::sim::SimStatus>() == crate::sim::SimStatus::Running {
            app.update();
        }
    }
    for _ in 0..steps {
        app.update();
    }
    // The state back on the host, as a run's end reads it: part of the case's time.
    sim_of(&app).sync_to_host(app.world_mut());
    let wall = start.elapsed().as_secs_f64();
    let transfer_s = transfers(app.world()) - x0;
    let surge_front_max_error = match length {
        Length::Steps | Length::FewSteps(_) | Length::ToTime(_) => None,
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
    let rss1 = resident_bytes();
    let world = app.world();
    let sim = crate::session::sim(world);
    let particles = sim.particles(world);
    let c1 = world.resource::<SimClock>();
    let t1 = world.resource::<StageTimers>();
    let diff = StageTimers {
        seconds: t1.seconds.since(&t0.seconds, 1.0),
    };
    Ok(Record {
        case: name.into(),
        dim: sim.dimension(),
        particles,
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
        // No growth means the case reused memory a larger case before it freed: unknown, not 0.
        bytes_per_particle: rss0
            .zip(rss1)
            .filter(|(a, b)| b > a)
            .map(|(a, b)| (b - a) / particles as f64),
        pair_evaluations_per_particle_step: (world.resource::<WorkCounters>().pressure_pairs - pairs0)
            as f64
            / (c1.particle_steps - c0.particle_steps).max(1) as f64,
        extrapolated: false,
        device: sim.device_report(world),
        transfer_share: transfer_s / wall,
    })
}

fn sim_of(app: &bevy::prelude::App) -> std::sync::Arc<dyn crate::session::Simulation> {
    crate::session::sim(app.world())
}

/// The seed's 3D case at the paper's spacing projected from `coarse` (the same scene at a
/// coarser spacing): the particle count is counted by building the particles; memory scales
/// with it at the measured bytes per particle, and wall time per simulated second with
/// particles × sub-steps per simulated second (∝ 1/dx at a fixed acoustic CFL) at the
/// measured per-particle throughput.
fn extrapolate(name: &str, scene: &SceneSpec, coarse: &Record, coarse_dx: f64) -> Record {
    let particles = crate::session::for_dimension(scene.dimension)
        .expect("a loaded scene")
        .count_particles(scene);
    let dx = scene.particle_spacing;
    let substeps_per_sim_s = coarse.steps as f64 / coarse.simulated_s * coarse_dx / dx;
    let wall_s_per_sim_s = particles as f64 * substeps_per_sim_s / coarse.particle_steps_per_s;
    Record {
        case: name.into(),
        dim: 3,
        particles,
        steps: 0,
        advection_steps: 0,
        wall_s: 0.0,
        particle_steps_per_s: coarse.particle_steps_per_s,
        wall_s_per_sim_s,
        stage_share: coarse.stage_share.clone(),
        simulated_s: 0.0,
        surge_front_max_error: None,
        bytes_per_particle: coarse.bytes_per_particle,
        pair_evaluations_per_particle_step: coarse.pair_evaluations_per_particle_step,
        extrapolated: true,
        device: coarse.device.clone(),
        transfer_share: coarse.transfer_share,
    }
}

fn print_row(r: &Record) {
    println!(
        "{:<24} {:>3} {:>9} {:>8} {:>8.4} {:>8.2} {:>12.2} {:>9.1} {:>6.1} {:>6.1} {:>9} {:>8}{}",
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
            .unwrap_or_else(|| "-".into()),
        r.bytes_per_particle
            .map(|b| format!("{b:.0}"))
            .unwrap_or_else(|| "-".into()),
        if r.extrapolated {
            "  (extrapolated)"
        } else {
            ""
        }
    );
}

pub fn bench(args: &BenchArgs) -> i32 {
    let mut records: Vec<Record> = Vec::new();
    let device = args.device.unwrap_or_default();
    let run = |name: &str, scene: SceneSpec, length: Length| {
        measure_on(name, scene, args.steps, length, args.threads, device)
    };
    let mut announced = false;
    println!(
        "{:<24} {:>3} {:>9} {:>8} {:>8} {:>8} {:>12} {:>9} {:>6} {:>6} {:>9} {:>8}",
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
        "MM_err%",
        "B/part"
    );
    for (name, file, overrides, length) in cases() {
        if args.case.as_deref().is_some_and(|c| !name.contains(c)) {
            continue;
        }
        let scene = match case_scene(file, &overrides, length) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("error: {e}");
                return 2;
            }
        };
        let r = if name == SEED_3D_PAPER {
            // Run it only if the bytes per particle measured at the next coarser spacing,
            // times its particle count, leave a quarter of the available memory free.
            let Some(coarse) = records
                .iter()
                .rev()
                .find(|r| r.case.starts_with("seed_3d_"))
            else {
                eprintln!("{name}: skipped (needs a coarser seed_3d case in the same run)");
                continue;
            };
            let coarse_dx: f64 = coarse.case["seed_3d_dx".len()..].parse().unwrap_or(0.004);
            let projected = extrapolate(name, &scene, coarse, coarse_dx);
            let need =
                projected.bytes_per_particle.unwrap_or(f64::INFINITY) * projected.particles as f64;
            let fits = available_bytes().is_some_and(|a| need < 0.75 * a);
            if fits {
                // Both: the projection from the coarser spacing, and the measurement it predicts.
                let mut projected = projected;
                projected.case = format!("{name}_projected");
                print_row(&projected);
                records.push(projected);
                match run(name, scene, length) {
                    Ok(r) => r,
                    Err(why) => {
                        eprintln!("{name}: skipped: {why}");
                        continue;
                    }
                }
            } else {
                eprintln!(
                    "{name}: {:.1} GB projected does not fit in 3/4 of the available memory: extrapolated from {}",
                    need / 1e9,
                    coarse.case
                );
                projected
            }
        } else {
            match run(name, scene, length) {
                Ok(r) => r,
                Err(why) => {
                    eprintln!("{name}: skipped: {why}");
                    continue;
                }
            }
        };
        if device != DeviceKind::Cpu && !announced {
            let d = &r.device;
            println!(
                "# device {}: adapter {}, backend {}{}",
                d.device,
                d.adapter,
                d.backend,
                if d.software { " (a software adapter: correct, not fast)" } else { "" }
            );
            announced = true;
        }
        print_row(&r);
        if device != DeviceKind::Cpu {
            println!("#   {}: {:.1} % of the wall time in host-device transfers", r.case, 100.0 * r.transfer_share);
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Every fixed case's scene and overrides load, so a misspelt override fails here and not
    /// after the cases before it have run (the Turbulence case's list first went in unquoted).
    #[test]
    fn every_case_scene_loads() {
        for (name, file, overrides, length) in cases() {
            if let Err(e) = case_scene(file, &overrides, length) {
                panic!("bench case {name}: {e}");
            }
        }
    }

    /// The Turbulence case is the plain 2D case plus that one effect, so the ratio of the two
    /// measures it alone; its override spells the scene's list out, and would drift from it.
    #[test]
    fn turbulent_case_adds_only_turbulence() {
        let scene = |case: &str| {
            let (_, file, overrides, length) = cases().into_iter().find(|c| c.0 == case).unwrap();
            case_scene(file, &overrides, length).unwrap()
        };
        let mut expected = scene("dam_break_2d_100k").effects;
        expected.push(crate::scene::Effect::Turbulence);
        assert_eq!(scene("turbulent_2d_100k").effects, expected);
    }
}
