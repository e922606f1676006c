//! `ExportPlugin`: writes frames at the scene's output interval during a run, and the probe CSVs
//! and `summary.json` at its end.

use super::files::write_atomic;
use super::frames;
use crate::parallel::{Collectives, Decomposition};
use crate::scene::FrameFormat;
use crate::sim::probes::{Probe, ProbeSeries};
use crate::sim::sets::{ActiveScene, SphSystems};
use crate::sim::state::*;
use bevy::prelude::*;
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

/// Where and how a run writes.
#[derive(Resource, Clone, Debug)]
pub struct ExportSettings {
    pub dir: PathBuf,
    pub format: FrameFormat,
}

/// Frames written so far.
#[derive(Resource, Default, Clone, Debug)]
pub struct ExportLog {
    pub next_frame: f64,
    pub frames: Vec<(f64, String)>,
    pub error: Option<String>,
}

/// Writes particle frames for a run (front-end plugin; headless runs add it, tests need not).
pub struct ExportPlugin<const D: usize> {
    pub dir: PathBuf,
    pub format: FrameFormat,
}

impl<const D: usize> Plugin for ExportPlugin<D> {
    fn build(&self, app: &mut App) {
        app.insert_resource(ExportSettings {
            dir: self.dir.clone(),
            format: self.format,
        })
        .init_resource::<ExportLog>()
        .add_systems(PostStartup, write_frame::<D>)
        .add_systems(
            FixedUpdate,
            (sync_for_frame::<D>, write_frame::<D>)
                .chain()
                .after(SphSystems::Writeback),
        );
    }
}

/// A run on a device: the host copy brought up to date when a frame is due.
fn sync_for_frame<const D: usize>(world: &mut World) {
    let clock = world.resource::<SimClock>();
    let due = world
        .get_resource::<ExportLog>()
        .is_some_and(|l| clock.time + 1e-12 >= l.next_frame || clock.finished());
    if due {
        crate::sim::host_copy::sync_to_host::<D>(world);
    }
}

fn write_frame<const D: usize>(
    st: Res<SphState<D>>,
    split: Option<Res<Decomposition>>,
    clock: Res<SimClock>,
    scene: Res<ActiveScene>,
    settings: Res<ExportSettings>,
    mut log: ResMut<ExportLog>,
    mut timers: ResMut<StageTimers>,
) {
    let interval = scene.0.output.interval;
    if interval <= 0.0
        || (clock.time + 1e-12 < log.next_frame && !clock.finished())
        || log.error.is_some()
    {
        return;
    }
    if clock.finished() && log.frames.last().is_some_and(|f| f.0 >= clock.time) {
        return;
    }
    let t0 = Instant::now();
    let gas = st.scheme.eos.is_gas();
    let k = log.frames.len();
    // A split run: each rank writes its owned particles as one piece of the frame, and rank 0
    // the frame's index of pieces (`.pvtu`) and the run's indexes.
    let (piece, rank, ranks) = match &split {
        Some(d) => (
            Some(crate::parallel::gather::owned(&st.particles, d)),
            d.rank(),
            d.comm.size(),
        ),
        None => (None, 0, 1),
    };
    let particles = piece.as_ref().unwrap_or(&st.particles);
    let ext = match settings.format {
        FrameFormat::Vtu => "vtu",
        FrameFormat::Csv => "csv",
    };
    let piece_name = |r: usize| match split {
        Some(_) => format!("frame_{k:05}_r{r}.{ext}"),
        None => format!("frame_{k:05}.{ext}"),
    };
    let bytes = match settings.format {
        FrameFormat::Vtu => frames::vtu(particles, gas),
        FrameFormat::Csv => frames::csv(particles, gas, clock.time).into_bytes(),
    };
    let pieces: Vec<String> = (0..ranks).map(piece_name).collect();
    // The frame as the indexes name it: the one file, or a split VTU frame's `.pvtu`.
    let frame_name = match (&split, settings.format) {
        (Some(_), FrameFormat::Vtu) => format!("frame_{k:05}.pvtu"),
        _ => pieces[0].clone(),
    };
    let result = write_atomic(&settings.dir.join(&pieces[rank]), &bytes).and_then(|_| {
        log.frames.push((clock.time, frame_name.clone()));
        if rank != 0 {
            return Ok(());
        }
        match settings.format {
            FrameFormat::Vtu => {
                if split.is_some() {
                    write_atomic(
                        &settings.dir.join(&frame_name),
                        frames::pvtu(&pieces, gas).as_bytes(),
                    )?;
                }
                write_atomic(
                    &settings.dir.join("particles.pvd"),
                    frames::pvd(&log.frames).as_bytes(),
                )
            }
            FrameFormat::Csv => {
                // Every piece of every frame, by time.
                let rows: Vec<(f64, String)> = log
                    .frames
                    .iter()
                    .flat_map(|(t, name)| {
                        (0..ranks).map(move |r| {
                            (
                                *t,
                                name.replace(&format!("_r0.{ext}"), &format!("_r{r}.{ext}")),
                            )
                        })
                    })
                    .collect();
                write_atomic(
                    &settings.dir.join(frames::CSV_INDEX),
                    frames::csv_index(&rows).as_bytes(),
                )
            }
        }
    });
    if let Err(e) = result {
        log.error = Some(format!(
            "cannot write frame into {}: {e}",
            settings.dir.display()
        ));
    }
    log.next_frame = (clock.time / interval).floor() * interval + interval;
    timers.add(Stage::Diagnostics, t0);
}

/// The scene a run directory was made with, as RON.
pub const RUN_SCENE: &str = "scene.ron";

/// The run's `summary.json`.
#[derive(Serialize, Clone, Debug)]
pub struct Summary {
    pub scene: String,
    pub status: String,
    pub dimension: usize,
    pub particles: usize,
    pub fluid_particles: usize,
    pub simulated_time_s: f64,
    pub advection_steps: u64,
    pub acoustic_steps: u64,
    /// Fluid particles × acoustic sub-steps.
    pub fluid_particle_steps: u64,
    /// Fluid particles found past a solid face and put back (see `PutBack`).
    pub wall_put_backs: u64,
    /// The deepest any fluid particle went past a solid face, in particle spacings, before the
    /// put-back acted (it acts beyond `PUT_BACK_DEPTH`, 0.1).
    pub deepest_face_crossing: f64,
    /// The furthest a fluid particle's kernel support reached past the tank walls' last layer,
    /// in particle spacings (`crate::sim::wall_fill`): 0 when the walls filled every support.
    pub support_past_wall: f64,
    pub wall_time_s: f64,
    pub particle_steps_per_s: f64,
    pub wall_s_per_sim_s: f64,
    /// Largest |ρ − ρ0|/ρ0 of a liquid; absent (null) for a gas, which has no reference density.
    pub max_density_deviation: Option<f64>,
    /// Smallest and largest fluid density [kg/m³ or the scene's unit]: a gas's compression.
    pub density_range: [f64; 2],
    pub energy_drift: Option<f64>,
    pub stage_share: std::collections::BTreeMap<String, f64>,
    pub frames: usize,
    /// Hash of the final particle state (equal hashes: bitwise-identical runs). A split run
    /// hashes its particles in id order, so its hash is the same on any rank count.
    pub state_hash: String,
    /// The instruction set the pair loops ran with — `avx512` or `avx2+fma` where the CPU has
    /// it, `baseline` otherwise or under `SLUICE_PORTABLE=1` — with `+lanes` where the momentum
    /// and continuity loops took the lane form (src/core/lane_rates.rs). The same bits any way.
    pub pair_loops: &'static str,
    /// What ran the simulation: `device` (`cpu` or `gpu`) and, on a GPU, its `adapter`,
    /// `backend` and whether it is a `software` one (src/sim/device.rs).
    #[serde(flatten)]
    pub device: crate::sim::device::DeviceReport,
    /// Wall seconds spent moving state between host and device (0 on the CPU).
    pub transfer_s: f64,
    /// Ranks the run was split across (1: one process, not split).
    pub ranks: usize,
    /// A split run: where its ranks ran and what their exchanges cost.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub split: Option<SplitReport>,
}

/// What a run split across ranks reports beside its physics.
#[derive(Serialize, Clone, Debug)]
pub struct SplitReport {
    pub ranks_are: String,
    /// Owned particles per rank at the end.
    pub particles_per_rank: Vec<u64>,
    /// Halo copies per rank after the last rebinning.
    pub halo_particles_per_rank: Vec<u64>,
    /// Bytes each rank sent in halo exchanges, per advection step.
    pub halo_bytes_per_step_per_rank: Vec<f64>,
    pub rebalances: u64,
    pub migrated_particles: u64,
}

/// Builds the summary of the app's current state.
pub fn summary<const D: usize>(world: &World, wall_time_s: f64) -> Summary {
    let st = world.resource::<SphState<D>>();
    let clock = world.resource::<SimClock>();
    let status = world.resource::<SimStatus>();
    let scene = &world.resource::<ActiveScene>().0;
    // A split run reports the whole run: every rank's owned particles and counters.
    let split = world.get_resource::<Decomposition>();
    let gathered = split.map(|d| crate::parallel::gather::owned_in_id_order(st, d));
    let p = gathered.as_ref().unwrap_or(&st.particles);
    let summed = |x: u64| split.map_or(x, |d| d.comm.gather_u64(x).iter().sum());
    let largest = |x: f32| split.map_or(x as f64, |d| d.comm.max_f64(x as f64));
    let split_report = split.map(|d| {
        let steps = clock.advection_steps.max(1) as f64;
        SplitReport {
            ranks_are: d.comm.describe(),
            particles_per_rank: d
                .comm
                .gather_u64((0..st.particles.len()).filter(|&i| d.owns(i)).count() as u64),
            halo_particles_per_rank: d.comm.gather_u64(d.stats.halo_particles),
            halo_bytes_per_step_per_rank: d
                .comm
                .gather_u64(d.stats.halo_bytes)
                .iter()
                .map(|&b| b as f64 / steps)
                .collect(),
            rebalances: d.stats.rebalances,
            migrated_particles: d.comm.gather_u64(d.stats.migrated).iter().sum(),
        }
    });
    let (particle_steps, fluid_particle_steps, wall_put_backs) = (
        summed(clock.particle_steps),
        summed(clock.fluid_particle_steps),
        summed(clock.wall_put_backs),
    );
    let rho0 = st.scheme.eos.rho0 as f64;
    // The liquid's: a two-phase run's air has its own ρ0.
    let max_dev = (0..p.len())
        .filter(|&i| p.kind[i].is_liquid())
        .map(|i| ((p.rho[i] as f64 - rho0) / rho0).abs())
        .fold(0.0, f64::max);
    let density_range = (0..p.len())
        .filter(|&i| p.kind[i].is_liquid())
        .map(|i| p.rho[i] as f64)
        .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], r| {
            [lo.min(r), hi.max(r)]
        });
    let energy = crate::sim::probes::energy(p, &st.scheme);
    let total: f64 = energy.iter().sum();
    let drift = st
        .initial_energy
        .map(|e0| (total - e0) / e0.abs().max(1e-30));
    Summary {
        scene: scene.name.clone(),
        status: match status {
            SimStatus::Failed(m) => format!("failed: {m}"),
            SimStatus::Finished => "finished".into(),
            SimStatus::Running => "stopped".into(),
            SimStatus::Paused => "paused".into(),
        },
        dimension: D,
        particles: p.len(),
        fluid_particles: p.fluid_count(),
        simulated_time_s: clock.time,
        advection_steps: clock.advection_steps,
        acoustic_steps: clock.acoustic_steps,
        fluid_particle_steps,
        wall_put_backs,
        deepest_face_crossing: largest(clock.deepest_face_crossing),
        support_past_wall: largest(clock.support_past_wall),
        wall_time_s,
        particle_steps_per_s: particle_steps as f64 / wall_time_s.max(1e-12),
        wall_s_per_sim_s: wall_time_s / clock.time.max(1e-12),
        max_density_deviation: (!st.scheme.eos.is_gas()).then_some(max_dev),
        density_range,
        energy_drift: drift,
        stage_share: world
            .resource::<StageTimers>()
            .shares()
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect(),
        frames: world
            .get_resource::<ExportLog>()
            .map(|l| l.frames.len())
            .unwrap_or(0),
        state_hash: format!("{:016x}", crate::sim::state::hash_particles(p)),
        pair_loops: crate::core::lane_rates::pair_loops(&st.scheme),
        device: crate::sim::device::report::<D>(world),
        transfer_s: world
            .get_resource::<crate::sim::device::OnDevice<D>>()
            .map_or(0.0, |d| d.stages.transfers().1),
        ranks: split.map_or(1, |d| d.comm.size()),
        split: split_report,
    }
}

/// Writes the probe CSVs and `summary.json` into `dir`.
pub fn write_final_outputs<const D: usize>(
    world: &mut World,
    dir: &std::path::Path,
    wall_time_s: f64,
) -> std::io::Result<Summary> {
    // Every rank of a split run builds the summary (its numbers are reduced over the ranks);
    // rank 0 writes the files, whose contents every rank holds alike.
    crate::sim::host_copy::sync_to_host::<D>(world);
    let summary = summary::<D>(world, wall_time_s);
    if world
        .get_resource::<Decomposition>()
        .is_some_and(|d| d.rank() != 0)
    {
        return Ok(summary);
    }
    let mut q = world.query::<(&Probe, &ProbeSeries)>();
    for (probe, series) in q.iter(world) {
        let mut s = format!("time_s,{}\n", series.columns.join(","));
        for (t, row) in series.times.iter().zip(&series.rows) {
            s.push_str(&format!("{t}"));
            for v in row {
                s.push_str(&format!(",{v}"));
            }
            s.push('\n');
        }
        write_atomic(
            &dir.join(format!("probe_{}.csv", probe.spec.name())),
            s.as_bytes(),
        )?;
    }
    // The scene as run (overrides applied), so a run directory explains itself and
    // `sluice render` knows the geometry.
    let scene = crate::scene::to_ron(&world.resource::<ActiveScene>().0);
    write_atomic(&dir.join(RUN_SCENE), scene.as_bytes())?;
    let json = serde_json::to_string_pretty(&summary).expect("summary serialises");
    write_atomic(&dir.join("summary.json"), json.as_bytes())?;
    Ok(summary)
}
