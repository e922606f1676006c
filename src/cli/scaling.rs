//! `sluice bench --ranks 1,2,…`: strong scaling of one case split across ranks on this machine
//! — the same case, the same steps, on each rank count in one run, so the speed-ups are ratios
//! measured side by side. Ranks are in-process (one thread and its own share of the cores
//! each, the decomposition MPI runs), with the halo each rank holds and the bytes it sends.

use super::bench::{self, BenchArgs};
use crate::parallel::threads::across_threads;
use crate::parallel::{Collectives, Decomposition};
use crate::scene::SceneSpec;
use crate::sim::SimClock;
use crate::sim::sets::CountedParticles;
use serde::Serialize;
use std::time::Instant;

/// `--ranks`: each throughput case on each rank count, speed-ups against its 1-rank row.
pub fn bench_scaling(args: &BenchArgs, ranks: &[usize]) -> i32 {
    if ranks.is_empty() || ranks.contains(&0) {
        eprintln!("error: --ranks takes rank counts of at least 1, e.g. --ranks 1,2");
        return 2;
    }
    let mut ranks = ranks.to_vec();
    // The speed-up is against one rank, measured in the same run.
    if !ranks.contains(&1) {
        ranks.insert(0, 1);
    }
    let cores = crate::sim::app::thread_budget(args.threads);
    let largest = *ranks.iter().max().expect("at least one rank count");
    let per_rank = (cores / largest).max(1);
    let mut records = Vec::new();
    print_header();
    for (name, file, overrides, length) in bench::cases() {
        if !matches!(length, bench::Length::Steps)
            || args.case.as_deref().is_some_and(|c| !name.contains(c))
        {
            continue;
        }
        let scene = match bench::case_scene(file, &overrides, length) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("error: {e}");
                return 2;
            }
        };
        let mut rows: Vec<_> = ranks
            .iter()
            .map(|&r| measure_split(name, &scene, r, per_rank, args.steps))
            .collect();
        relate(&mut rows);
        rows.iter().for_each(print_row);
        records.extend(rows);
    }
    // The seed's 3D case at the paper's spacing on many one-core ranks, from what was just
    // measured: the 3D case's one-rank throughput and halo refreshes per sub-step, and the
    // sub-steps per simulated second of the seed case at a coarse spacing (∝ 1/dx).
    let mut projection = vec![];
    let measured_3d = records.iter().find(|r| r.dim == 3 && r.ranks == 1);
    if let Some(one) = measured_3d {
        let coarse = "seed_3d_dx0.01";
        let (_, file, overrides, _) = bench::cases().into_iter().find(|c| c.0 == coarse).unwrap();
        let (_, _, paper, _) = bench::cases()
            .into_iter()
            .find(|c| c.0 == bench::SEED_3D_PAPER)
            .unwrap();
        let scene_at = |o: &[String]| {
            bench::case_scene(file, o, bench::Length::FewSteps(10)).expect("the seed's 3D scene")
        };
        let coarse_scene = scene_at(&overrides);
        let r = bench::measure(
            coarse,
            coarse_scene.clone(),
            10,
            bench::Length::FewSteps(10),
            Some(1),
        );
        let substeps = r.steps as f64 / r.simulated_s * coarse_scene.particle_spacing / 0.002;
        // Refreshes per sub-step as the split 3D case measured them (2 with this scheme).
        let exchanges = records
            .iter()
            .find(|r| r.dim == 3 && r.ranks > 1)
            .map_or(2.0, |s| s.exchanges_per_substep);
        let ranks: Vec<usize> = (0..=7).map(|k| 1 << k).collect();
        projection = project(
            "seed_3d_dx0.002",
            &scene_at(&paper),
            &ranks,
            one.fluid_particle_steps_per_s,
            substeps,
            exchanges,
        );
        println!(
            "\nprojection inputs: {:.2} M fluid particle-steps/s per one-thread rank (measured above), \
             {substeps:.0} sub-steps per simulated second at dx = 0.002 m (measured at dx = {} m, \
             ∝ 1/dx), {:.0} MB/s per rank of interconnect (assumed)",
            one.fluid_particle_steps_per_s / 1e6,
            coarse_scene.particle_spacing,
            ASSUMED_BYTES_PER_S_PER_RANK / 1e6
        );
        print_projection(&projection);
    }
    if let Some(path) = &args.json {
        let json = serde_json::to_string_pretty(&serde_json::json!({
            "scaling": records,
            "projection": projection,
        }))
        .expect("records serialise");
        if let Err(e) = std::fs::write(path, json) {
            eprintln!("error: cannot write {}: {e}", path.display());
            return 1;
        }
    }
    0
}

/// One case on one rank count.
#[derive(Serialize, Clone, Debug)]
pub struct ScalingRecord {
    pub case: String,
    pub dim: usize,
    pub ranks: usize,
    pub threads_per_rank: usize,
    pub particles: u64,
    pub advection_steps: u64,
    pub wall_s: f64,
    /// Owned particles × acoustic sub-steps per wall second, all ranks together.
    pub particle_steps_per_s: f64,
    /// The same for fluid particles only (the pair loops' work, which the slabs balance).
    pub fluid_particle_steps_per_s: f64,
    /// Against the 1-rank row of the same case in this run.
    pub speedup: f64,
    pub efficiency: f64,
    pub particles_per_rank: Vec<u64>,
    pub fluid_particles_per_rank: Vec<u64>,
    pub halo_particles_per_rank: Vec<u64>,
    /// Share of each rank's wall time spent in exchanges (traffic and waiting for the slowest).
    pub exchange_share_per_rank: Vec<f64>,
    /// Halo copies over owned particles, the busiest rank's.
    pub halo_fraction: f64,
    /// Bytes sent in halo exchanges per rank per advection step (mean over ranks).
    pub halo_bytes_per_rank_per_step: f64,
    /// Halo refreshes per advection step (each one exchange with the neighbours).
    pub exchanges_per_step: f64,
    /// Halo refreshes per acoustic sub-step (advection-step refreshes spread over its sub-steps).
    pub exchanges_per_substep: f64,
}

/// Runs `scene` for `steps` advection steps (after 5 warm-up steps) on `ranks` in-process
/// ranks of `threads_per_rank` threads each.
pub fn measure_split(
    case: &str,
    scene: &SceneSpec,
    ranks: usize,
    threads_per_rank: usize,
    steps: u64,
) -> ScalingRecord {
    // Strong scaling: the same threads per rank at every rank count, so N ranks use N times
    // the cores of one (`threads_per_rank` = the cores over the largest rank count).
    let per_rank = threads_per_rank.max(1);
    let rows = across_threads(scene, ranks, Some(per_rank), |app| {
        for _ in 0..5 {
            app.update();
        }
        let comm = app.world().resource::<Decomposition>().comm.clone();
        let c0 = app.world().resource::<SimClock>().clone();
        let s0 = app.world().resource::<Decomposition>().stats;
        // Every rank starts and stops the clock at an exchange: the wall time is the run's.
        comm.any(false);
        let start = Instant::now();
        for _ in 0..steps {
            app.update();
        }
        comm.any(false);
        let wall = start.elapsed().as_secs_f64();
        let c1 = app.world().resource::<SimClock>();
        let s1 = app.world().resource::<Decomposition>().stats;
        let owned = *app.world().resource::<CountedParticles>();
        RankSample {
            wall,
            particle_steps: c1.particle_steps - c0.particle_steps,
            fluid_particle_steps: c1.fluid_particle_steps - c0.fluid_particle_steps,
            advection_steps: c1.advection_steps - c0.advection_steps,
            acoustic_steps: c1.acoustic_steps - c0.acoustic_steps,
            owned,
            halo: s1.halo_particles,
            halo_bytes: s1.halo_bytes - s0.halo_bytes,
            refreshes: s1.refreshes - s0.refreshes,
            exchange_share: (s1.exchange_s - s0.exchange_s) / wall.max(1e-12),
        }
    });
    let wall = rows.iter().map(|r| r.wall).fold(0.0, f64::max);
    let steps_done = rows[0].advection_steps.max(1);
    let owned: Vec<u64> = rows.iter().map(|r| r.owned.all).collect();
    let halo: Vec<u64> = rows.iter().map(|r| r.halo).collect();
    let busiest = (0..ranks).max_by_key(|&k| owned[k]).unwrap_or(0);
    let sum = |f: fn(&RankSample) -> u64| rows.iter().map(f).sum::<u64>() as f64;
    ScalingRecord {
        case: case.into(),
        dim: scene.dimension,
        ranks,
        threads_per_rank: per_rank,
        particles: owned.iter().sum(),
        advection_steps: steps_done,
        wall_s: wall,
        particle_steps_per_s: sum(|r| r.particle_steps) / wall,
        fluid_particle_steps_per_s: sum(|r| r.fluid_particle_steps) / wall,
        speedup: 1.0,
        efficiency: 1.0,
        halo_fraction: halo[busiest] as f64 / owned[busiest].max(1) as f64,
        halo_bytes_per_rank_per_step: sum(|r| r.halo_bytes) / (ranks as f64 * steps_done as f64),
        exchanges_per_step: rows[0].refreshes as f64 / steps_done as f64,
        exchanges_per_substep: rows[0].refreshes as f64 / rows[0].acoustic_steps.max(1) as f64,
        particles_per_rank: owned,
        fluid_particles_per_rank: rows.iter().map(|r| r.owned.fluid).collect(),
        halo_particles_per_rank: halo,
        exchange_share_per_rank: rows.iter().map(|r| r.exchange_share).collect(),
    }
}

/// What one rank measured over the timed steps.
struct RankSample {
    wall: f64,
    particle_steps: u64,
    fluid_particle_steps: u64,
    advection_steps: u64,
    acoustic_steps: u64,
    /// Owned particles (all, fluid) after the last rebinning.
    owned: CountedParticles,
    halo: u64,
    halo_bytes: u64,
    refreshes: u64,
    /// Share of the wall time spent in exchanges.
    exchange_share: f64,
}

/// Fills speed-up and efficiency against each case's 1-rank row.
pub fn relate(records: &mut [ScalingRecord]) {
    let base: Vec<(String, f64)> = records
        .iter()
        .filter(|r| r.ranks == 1)
        .map(|r| (r.case.clone(), r.particle_steps_per_s))
        .collect();
    for r in records.iter_mut() {
        if let Some((_, b)) = base.iter().find(|b| b.0 == r.case) {
            r.speedup = r.particle_steps_per_s / b;
            r.efficiency = r.speedup / r.ranks as f64;
        }
    }
}

pub fn print_header() {
    println!(
        "{:<20} {:>3} {:>5} {:>7} {:>9} {:>7} {:>12} {:>7} {:>5} {:>16} {:>16} {:>6} {:>10} {:>6} {:>11}",
        "case",
        "dim",
        "ranks",
        "thr/rk",
        "particles",
        "wall_s",
        "Mpart-step/s",
        "speedup",
        "eff",
        "fluid/rank",
        "halo/rank",
        "halo%",
        "kB/rk/step",
        "xch/st",
        "xch_wait%"
    );
}

pub fn print_row(r: &ScalingRecord) {
    let list = |v: &[u64]| {
        v.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join("/")
    };
    println!(
        "{:<20} {:>3} {:>5} {:>7} {:>9} {:>7.2} {:>12.2} {:>7.2} {:>5.2} {:>16} {:>16} {:>6.1} {:>10.1} {:>6.1} {:>11}",
        r.case,
        r.dim,
        r.ranks,
        r.threads_per_rank,
        r.particles,
        r.wall_s,
        r.particle_steps_per_s / 1e6,
        r.speedup,
        r.efficiency,
        list(&r.fluid_particles_per_rank),
        list(&r.halo_particles_per_rank),
        100.0 * r.halo_fraction,
        r.halo_bytes_per_rank_per_step / 1e3,
        r.exchanges_per_step,
        r.exchange_share_per_rank
            .iter()
            .map(|s| format!("{:.0}", 100.0 * s))
            .collect::<Vec<_>>()
            .join("/")
    );
}

/// Interconnect bandwidth the projection assumes per rank [bytes/s]: 100 Gb/s InfiniBand
/// shared by the ranks of a 32-core node (~0.4 GB/s each). Not measured here (one machine).
pub const ASSUMED_BYTES_PER_S_PER_RANK: f64 = 12.5e9 / 32.0;

/// One row of the projection of a large case onto many ranks.
#[derive(Serialize, Clone, Debug)]
pub struct Projection {
    pub case: String,
    pub ranks: usize,
    pub particles: u64,
    /// The busiest rank's owned particles and halo copies (exact: the scene's particles binned
    /// into the slabs `balanced_cuts` gives), and its owned fluid (the pair loops' work).
    pub max_owned: u64,
    pub max_halo: u64,
    pub max_fluid_work: u64,
    pub halo_fraction: f64,
    /// Wall seconds per simulated second: pair loops (owned and halo copies, at the measured
    /// per-rank throughput) and halo traffic (at the assumed bandwidth).
    pub compute_s_per_sim_s: f64,
    pub transfer_s_per_sim_s: f64,
    pub wall_s_per_sim_s: f64,
    /// Ideal (N·S/(R·X)) over projected.
    pub efficiency: f64,
}

/// Projects `scene` (3D) onto each of `ranks` one-core ranks: `fluid_throughput` fluid particle
/// sub-steps per second per rank (measured, one thread: the wall particles' share of the work
/// is inside it, at the measured case's mix), `substeps_per_sim_s` acoustic sub-steps per
/// simulated second, `exchanges_per_substep` halo refreshes per sub-step.
pub fn project(
    case: &str,
    scene: &SceneSpec,
    ranks: &[usize],
    fluid_throughput: f64,
    substeps_per_sim_s: f64,
    exchanges_per_substep: f64,
) -> Vec<Projection> {
    use crate::core::decompose::balanced_cuts;
    let (particles, solids) = crate::scene::build::build_particles::<3>(scene);
    let support = crate::scene::build::scheme::<3>(scene, &solids)
        .kernel
        .support();
    let lo = particles.pos.iter().map(|x| x[0]).fold(f32::MAX, f32::min);
    let hi = particles.pos.iter().map(|x| x[0]).fold(f32::MIN, f32::max);
    let slabs = crate::parallel::slabs::Slabs::lattice(lo, hi, support, None);
    let (mut all, mut fluid) = (vec![0u64; slabs.columns], vec![0u64; slabs.columns]);
    for (x, k) in particles.pos.iter().zip(&particles.kind) {
        let c = slabs.column(x[0]);
        all[c] += 1;
        fluid[c] += u64::from(k.is_fluid());
    }
    let n = particles.len() as u64;
    let record_bytes = 4.0 * crate::core::record::record_len(3) as f64;
    ranks
        .iter()
        .filter_map(|&r| {
            let cuts = balanced_cuts(&fluid, r)?;
            let (mut max_owned, mut max_halo, mut max_work) = (0u64, 0u64, 0u64);
            let beside = |v: &[u64], w: &[usize]| {
                (if w[0] > 0 { v[w[0] - 1] } else { 0 }) + if w[1] < v.len() { v[w[1]] } else { 0 }
            };
            for w in cuts.windows(2) {
                let owned: u64 = all[w[0]..w[1]].iter().sum();
                let owned_fluid: u64 = fluid[w[0]..w[1]].iter().sum();
                max_owned = max_owned.max(owned);
                max_halo = max_halo.max(beside(&all, w));
                // Halo copies get no neighbour list: the pair loops run over owned fluid only
                // (the copies' other per-particle work, binning and the kick, is left out).
                max_work = max_work.max(owned_fluid);
            }
            let compute = substeps_per_sim_s * max_work as f64 / fluid_throughput;
            let transfer =
                substeps_per_sim_s * exchanges_per_substep * max_halo as f64 * record_bytes
                    / ASSUMED_BYTES_PER_S_PER_RANK;
            let n_fluid: u64 = fluid.iter().sum();
            let ideal = substeps_per_sim_s * n_fluid as f64 / (r as f64 * fluid_throughput);
            Some(Projection {
                case: case.into(),
                ranks: r,
                particles: n,
                max_owned,
                max_halo,
                max_fluid_work: max_work,
                halo_fraction: max_halo as f64 / max_owned.max(1) as f64,
                compute_s_per_sim_s: compute,
                transfer_s_per_sim_s: transfer,
                wall_s_per_sim_s: compute + transfer,
                efficiency: ideal / (compute + transfer),
            })
        })
        .collect()
}

pub fn print_projection(rows: &[Projection]) {
    println!(
        "{:<22} {:>6} {:>10} {:>10} {:>9} {:>6} {:>11} {:>11} {:>11} {:>5}",
        "projection",
        "ranks",
        "particles",
        "max_owned",
        "max_halo",
        "halo%",
        "compute/sim",
        "transfer/sim",
        "wall/sim",
        "eff"
    );
    for p in rows {
        println!(
            "{:<22} {:>6} {:>10} {:>10} {:>9} {:>6.1} {:>11.0} {:>11.0} {:>11.0} {:>5.2}",
            p.case,
            p.ranks,
            p.particles,
            p.max_owned,
            p.max_halo,
            100.0 * p.halo_fraction,
            p.compute_s_per_sim_s,
            p.transfer_s_per_sim_s,
            p.wall_s_per_sim_s,
            p.efficiency
        );
    }
}
