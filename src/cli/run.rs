//! `sluice run SCENE`: a headless run with a progress bar, frames, probes and a summary.

use crate::output::checkpoint;
use crate::output::export::ExportLog;
use crate::parallel::{Collectives, Ranks};
use crate::scene::{FrameFormat, SceneSpec, load_scene};
use crate::sim::{SimClock, SimStatus, run_headless};
use bevy::prelude::*;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// Scene file (RON); not needed with --resume.
    #[arg(required_unless_present = "resume")]
    pub scene: Option<PathBuf>,
    /// Write a checkpoint (DIR/checkpoint.bin, atomically) every T simulated seconds.
    #[arg(long, value_name = "T")]
    pub checkpoint_every: Option<f64>,
    /// Continue the run whose output directory is DIR from its last checkpoint.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["overrides", "out"])]
    pub resume: Option<PathBuf>,
    /// Run without a window: write frames, probes and a summary to --out (CI, batch runs).
    #[arg(long)]
    pub headless: bool,
    /// Window: run this many frames, then exit (with --screenshot: after saving it).
    #[arg(long, conflicts_with = "headless")]
    pub frames: Option<u32>,
    /// Window: save a screenshot (PNG) after --frames frames.
    #[arg(
        long,
        value_name = "FILE.png",
        requires = "frames",
        conflicts_with = "headless"
    )]
    pub screenshot: Option<PathBuf>,
    /// Window: run at the scene's own particle spacing instead of the coarser one chosen for
    /// watching (by default the window measures the first steps and coarsens the spacing until a
    /// simulated second costs at most 30 s of wall time here; the headless run always uses the
    /// scene's).
    #[arg(long, conflicts_with = "headless")]
    pub scene_spacing: bool,
    /// Run to this simulated time [s] instead of the scene's end_time (earlier or later; a
    /// positive, finite number).
    #[arg(long)]
    pub until: Option<f64>,
    /// Output directory (default out/<scene name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a scene field by path, e.g. --set particle_spacing=0.004 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
    /// Particle frame format (default: the scene's output.format).
    #[arg(long)]
    pub format: Option<FrameFormat>,
    /// Threads for the solver (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Where the solver runs: `cpu`, or `gpu` (a build with `--features gpu`; the scene must be
    /// one the GPU path runs, docs/gpu.md). The window takes the GPU by itself where it can.
    #[arg(long, value_enum)]
    pub device: Option<crate::sim::device::DeviceKind>,
    /// Write into an output directory that already holds results.
    #[arg(long)]
    pub force: bool,
    /// No progress output.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs `args`; returns the process exit code.
pub fn run(args: &RunArgs) -> i32 {
    // Checked before anything is read or written: a run to a time that is not a positive number
    // has no meaning (`--until=-1` used to run one step and exit 0, `--until nan` was ignored).
    if let Some(t) = args.until
        && !(t.is_finite() && t > 0.0)
    {
        eprintln!("error: --until must be a positive, finite simulated time in seconds, got {t}");
        return 2;
    }
    // Under an MPI launcher (a build with `--features mpi`) this process is one rank of a
    // split run; every rank goes through the same steps below.
    let ranks = match crate::parallel::launch::ranks() {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    if let Some(dir) = &args.resume {
        let which = ranks.as_ref().map(|r| (r.0.rank(), r.0.size()));
        let ck = checkpoint::read(dir, which);
        if let Err(e) = &ck {
            eprintln!("error: {e}");
        }
        // Every rank goes on only if every rank could read its part.
        return match (ck, agree_all_ok(&ranks, false)) {
            (Ok(ck), true) => run_scene(ck.scene.clone(), dir, args, Some(ck), ranks),
            _ => 2,
        };
    }
    if let Some(t) = args.checkpoint_every
        && !(t.is_finite() && t > 0.0)
    {
        eprintln!("error: --checkpoint-every must be a positive time, got {t}");
        return 2;
    }
    let Some(scene_path) = args.scene.as_deref() else {
        eprintln!("error: give a scene file, or --resume DIR");
        return 2;
    };
    let mut scene = match load_scene(scene_path, &args.overrides) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    if let Some(f) = args.format {
        scene.output.format = f;
    }
    for w in crate::scene::advice::warnings(&scene) {
        eprintln!("warning: {}: {w}", scene_path.display());
    }
    if !args.headless {
        #[cfg(feature = "gui")]
        return run_window(scene, scene_path, args);
        #[cfg(not(feature = "gui"))]
        {
            if args.frames.is_some() || args.screenshot.is_some() {
                eprintln!(
                    "error: --frames and --screenshot need the window, and this build has none (built without the `gui` feature)"
                );
                return 2;
            }
            eprintln!(
                "note: this build has no window (built without the `gui` feature); running headless"
            );
        }
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| super::default_out_dir(scene_path));
    // One rank prepares the directory; all learn whether it could.
    let rank0 = ranks.as_ref().is_none_or(|r| r.0.rank() == 0);
    let prepared = if rank0 {
        prepare_out_dir(&out, args.force)
    } else {
        Ok(())
    };
    if let Err(msg) = &prepared {
        eprintln!("error: {msg}");
    }
    if !agree_all_ok(&ranks, prepared.is_err()) {
        return 2;
    }
    run_scene(scene, &out, args, None, ranks)
}

/// Whether no rank failed (`failed`: this one did), agreed by every rank of a split run so
/// that none waits at an exchange for a rank that gave up.
fn agree_all_ok(ranks: &Option<Ranks>, failed: bool) -> bool {
    match ranks {
        Some(r) => !r.0.any(failed),
        None => !failed,
    }
}

/// Opens the window on `scene`, or says in one line why it cannot and how to run headless.
#[cfg(feature = "gui")]
fn run_window(scene: SceneSpec, scene_path: &Path, args: &RunArgs) -> i32 {
    if let Some(why) = crate::gui::no_display_reason() {
        eprintln!(
            "sluice: cannot open a window: {why}; without one: sluice run {} --headless",
            scene_path.display()
        );
        return 1;
    }
    crate::gui::run_window(crate::gui::WindowOptions {
        scene,
        path: Some(scene_path.to_owned()),
        threads: args.threads,
        frames: args.frames,
        screenshot: args.screenshot.clone(),
        scene_spacing: args.scene_spacing,
        device: args.device,
    })
}

/// Refuses to mix results: an existing, non-empty directory needs --force, which then removes the
/// files a previous run wrote there (frames, index, probes, summary) and nothing else.
fn prepare_out_dir(out: &Path, force: bool) -> Result<(), String> {
    if out.exists()
        && std::fs::read_dir(out)
            .map(|mut d| d.next().is_some())
            .unwrap_or(false)
    {
        if !force {
            return Err(format!(
                "{} already holds results; pass --force to overwrite or choose --out",
                out.display()
            ));
        }
        let entries =
            std::fs::read_dir(out).map_err(|e| format!("cannot read {}: {e}", out.display()))?;
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            let ours = (name.starts_with("frame_") || name.starts_with("probe_"))
                || name == "particles.pvd"
                || name == "summary.json"
                || checkpoint::is_checkpoint_file(&name);
            if ours {
                std::fs::remove_file(entry.path())
                    .map_err(|e| format!("cannot remove {name}: {e}"))?;
            }
        }
    }
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))
}

fn progress_bar(quiet: bool) -> Option<ProgressBar> {
    if quiet {
        return None;
    }
    let bar = ProgressBar::new(1000);
    if std::io::stderr().is_terminal() {
        bar.set_style(
            ProgressStyle::with_template("{bar:30} t = {msg} ETA {eta}").expect("valid template"),
        );
    } else {
        // Not a terminal: plain lines from the caller, no bar.
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    Some(bar)
}

fn run_scene(
    scene: SceneSpec,
    out: &Path,
    args: &RunArgs,
    resume: Option<checkpoint::Checkpoint>,
    ranks: Option<Ranks>,
) -> i32 {
    // A split run: rank 0 speaks for the run (every rank computes the same summary).
    let speaker = ranks.as_ref().is_none_or(|r| r.0.rank() == 0);
    let quiet = args.quiet || !speaker;
    let ranks_line = ranks
        .as_ref()
        .map(|r| format!(", split across {}", r.0.describe()));
    // --until replaces end_time, later as well as earlier (the clock's end is what the last
    // step lands on).
    let mut scene = scene;
    if let Some(u) = args.until {
        scene.end_time = u;
    }
    let mut end = scene.end_time;
    let name = scene.name.clone();
    let format = scene.output.format;
    let device = args.device.unwrap_or_default();
    if device == crate::sim::device::DeviceKind::Gpu && ranks.is_some() {
        eprintln!("error: --device gpu runs in one process (no --ranks, no mpirun)");
        return 2;
    }
    let mut app = crate::session::headless_app_on(scene, args.threads, ranks.clone(), device);
    if let Some(why) = app.world().get_resource::<crate::sim::device::DeviceFallback>() {
        eprintln!("error: --device gpu: {}", why.0);
        return 2;
    }
    let sim = crate::session::sim(app.world());
    sim.add_export(&mut app, out, format);
    crate::sim::app::ready(&mut app);
    if let Some(ck) = resume {
        let restored = sim.restore(ck, app.world_mut());
        if let Err(e) = &restored {
            eprintln!("error: cannot resume: {e}");
        }
        if !agree_all_ok(&ranks, restored.is_err()) {
            return 2;
        }
        // The run continues to where the interrupted one was going, or to --until.
        let mut clock = app.world_mut().resource_mut::<SimClock>();
        if let Some(u) = args.until {
            clock.end_time = u;
        }
        end = clock.end_time;
    }
    let n = sim.particles(app.world());
    if !quiet {
        eprintln!(
            "sluice: {name}: {n} particles{}, to t = {end} s, writing {}",
            ranks_line
                .as_deref()
                .map_or(String::new(), |l| format!(" on this rank{l}")),
            out.display()
        );
    }
    let bar = progress_bar(quiet);
    let tty = std::io::stderr().is_terminal();
    let start = Instant::now();
    let mut last_line = Instant::now();
    let mut next_checkpoint = args.checkpoint_every.map(|every| {
        let t = app.world().resource::<SimClock>().time;
        (t / every).floor() * every + every
    });
    let mut checkpoint_error = None;
    let status = run_headless(&mut app, Some(end), |app| {
        let t = app.world().resource::<SimClock>().time;
        if let (Some(next), Some(every)) = (next_checkpoint.as_mut(), args.checkpoint_every)
            && t >= *next
        {
            if let Err(e) = sim.write_checkpoint(app.world_mut(), out) {
                checkpoint_error.get_or_insert(format!(
                    "cannot write a checkpoint into {}: {e}",
                    out.display()
                ));
            }
            *next = (t / every).floor() * every + every;
        }
        let clock = app.world().resource::<SimClock>();
        let wall = start.elapsed().as_secs_f64();
        let rate = clock.particle_steps as f64 / wall.max(1e-9);
        let msg = format!(
            "{:.4} / {end} s, {} steps ({} sub-steps), {:.2} M particle-steps/s",
            clock.time,
            clock.advection_steps,
            clock.acoustic_steps,
            rate / 1e6
        );
        if let Some(bar) = &bar {
            if tty {
                bar.set_position((clock.time / end * 1000.0) as u64);
                bar.set_message(msg);
            } else if last_line.elapsed().as_secs_f64() > 5.0 {
                let eta = wall * (end - clock.time) / clock.time.max(1e-12);
                eprintln!("t = {msg}, ETA {eta:.0} s");
                last_line = Instant::now();
            }
        }
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let wall = start.elapsed().as_secs_f64();
    let export_error = app.world().resource::<ExportLog>().error.clone();
    let summary = match sim.write_final_outputs(app.world_mut(), out, wall) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: cannot write results into {}: {e}", out.display());
            return 1;
        }
    };
    if let Some(e) = export_error.or(checkpoint_error) {
        eprintln!("error: {e}");
        return 1;
    }
    match status {
        SimStatus::Failed(msg) => {
            eprintln!("error: {msg}");
            1
        }
        _ => {
            if summary.support_past_wall > 0.0 {
                eprintln!(
                    "warning: a fluid particle's kernel support reached {:.2} dx past the tank walls' last layer: the walls are thinner than the support there, so the wall's share of its density and pressure force is short (raise `wall_layers`, up to 10; summary.json `support_past_wall`)",
                    summary.support_past_wall
                );
            }
            if !quiet {
                let density = match summary.max_density_deviation {
                    Some(dev) => format!("max |ρ−ρ0|/ρ0 = {dev:.4}"),
                    None => format!(
                        "ρ from {:.4} to {:.4}",
                        summary.density_range[0], summary.density_range[1]
                    ),
                };
                eprintln!(
                    "done: t = {:.4} s in {:.1} s wall ({} advection / {} acoustic steps, {:.2} M particle-steps/s, {density}); results in {}",
                    summary.simulated_time_s,
                    wall,
                    summary.advection_steps,
                    summary.acoustic_steps,
                    summary.particle_steps_per_s / 1e6,
                    out.display()
                );
            }
            0
        }
    }
}
