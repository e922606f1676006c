//! The seed paper's claim, measured: "smooth pressure and velocity, less oscillation at
//! boundaries than traditional SPH" (Li et al. 2024, §3) as numbers for the paper's scheme, the
//! low-dissipation limiter and classic WCSPH on the paper's two cases, with snapshots.
//!
//! Figures (each averaged over samples every ΔT = 0.05 of T = t·√(g/H) through the run):
//! - pressure roughness: RMS over fluid particles of p_i minus the kernel-weighted mean of its
//!   fluid neighbours' p, over ρgH (`core::roughness`; particles with under half a full
//!   support of fluid neighbours — the free surface — left out);
//! - velocity roughness: the same for |v_i − ⟨v⟩_i|, over √(gH);
//! - obstacle-face noise: RMS of the obstacle-face probe's p/(ρgH) minus its ΔT = 0.2 moving
//!   mean over 1.5 ≤ T ≤ T_end (the water reaches the obstacle at T ≈ 1.5), as `wall_noise`.

use super::cases::series::high_frequency_rms;
use crate::scene::{FrameFormat, SceneSpec, load_scene};
use crate::sim::probes::scaled_series;
use crate::sim::{SimClock, SimStatus, run_headless};
use crate::session::headless_app;
use std::path::Path;
use std::time::Instant;

pub use super::seed_variants::{CLASSIC_FILTER, ClaimRow, VARIANTS, Variant};
use super::seed_variants::{G, H, RHO0};

/// Runs one seed scene variant to `until`, sampling the roughness; with `frames`, writes VTU
/// frames, probes and scene.ron there (for `sluice render`).
pub fn measure(
    root: &Path,
    file: &str,
    variant: &Variant,
    dx: f64,
    until: f64,
    frames: Option<(&Path, f64)>,
) -> Result<ClaimRow, String> {
    let mut overrides: Vec<String> = variant.overrides.iter().map(|s| s.to_string()).collect();
    overrides.push(format!("particle_spacing={dx}"));
    if let Some((_, interval)) = frames {
        overrides.push(format!("output.interval={interval}"));
    }
    let scene = load_scene(&root.join("scenes").join(file), &overrides).map_err(|e| e.to_string())?;
    measure_scene(scene, variant, until, frames)
}

fn measure_scene(
    scene: SceneSpec,
    variant: &Variant,
    until: f64,
    frames: Option<(&Path, f64)>,
) -> Result<ClaimRow, String> {
    let t_scale = (G / H).sqrt();
    let h_over_dx = H / scene.particle_spacing;
    let start = Instant::now();
    let mut app = headless_app(scene, None);
    let core = crate::session::sim(app.world());
    if let Some((dir, _)) = frames {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        core.add_export(&mut app, dir, FrameFormat::Vtu);
    }
    let sample_dt = 0.05 / t_scale;
    let mut next = 0.0;
    let (mut sum_p, mut sum_v, mut samples) = (0.0, 0.0, 0usize);
    let status = run_headless(&mut app, Some(until), |app| {
        let t = app.world().resource::<SimClock>().time;
        if t + 1e-12 < next {
            return;
        }
        next += sample_dt;
        let (p, v, n) = core.roughness(app.world());
        if n > 0 {
            sum_p += p;
            sum_v += v;
            samples += 1;
        }
    });
    let wall_s = start.elapsed().as_secs_f64();
    let status = match status {
        SimStatus::Failed(m) => format!("failed: {m}"),
        _ => "finished".into(),
    };
    if let Some((dir, _)) = frames {
        core.write_final_outputs(app.world_mut(), dir, wall_s)
            .map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let end = app.world().resource::<SimClock>().time;
    let sim = scaled_series(app.world_mut(), "obstacle_face", t_scale, 1.0 / (RHO0 * G * H))
        .ok_or("the seed scenes have an obstacle_face probe")?;
    let face_noise = if end * t_scale > 1.7 {
        high_frequency_rms(&sim, 1.5..=end * t_scale, 0.2)
    } else {
        f64::NAN
    };
    let particles = core.particles(app.world());
    Ok(ClaimRow {
        scheme: variant.key.into(),
        dim: core.dimension(),
        h_over_dx,
        particles,
        end_time_s: end,
        wall_s,
        pressure_roughness: sum_p / samples.max(1) as f64 / (RHO0 * G * H),
        velocity_roughness: sum_v / samples.max(1) as f64 / (G * H).sqrt(),
        face_noise,
        status,
    })
}

/// Resolutions and lengths of the comparison.
struct Plan {
    /// (scene file, spacings, end time, spacing of the snapshot runs, snapshot times)
    cases: Vec<(&'static str, Vec<f64>, f64, f64, Vec<f64>)>,
}

fn plan(quick: bool) -> Plan {
    if quick {
        Plan {
            cases: vec![
                ("dam_break_obstacle_2d.ron", vec![0.02, 0.01], 0.4, 0.01, vec![0.2, 0.4]),
                ("dam_break_obstacle_3d.ron", vec![0.04, 0.02], 0.45, 0.02, vec![0.4]),
            ],
        }
    } else {
        Plan {
            cases: vec![
                // H/dx = 50, 100, 200 (the paper's dx) to T ≈ 5.
                ("dam_break_obstacle_2d.ron", vec![0.008, 0.004, 0.002], 1.0, 0.002, vec![0.2, 0.4, 0.6, 1.0]),
                // H/dx = 20 and 40 to T ≈ 3: H/dx = 50 costs ~11 min per scheme and simulated
                // second here (sluice bench --case seed_3d).
                ("dam_break_obstacle_3d.ron", vec![0.02, 0.01], 0.6, 0.01, vec![0.3, 0.6]),
            ],
        }
    }
}

/// Runs the comparison and writes `out/seed.md` with `out/seed/` (snapshots, claim.csv).
/// Run directories go to `work`.
pub fn write_seed_report(
    root: &Path,
    out: &Path,
    work: &Path,
    quick: bool,
    only: &[String],
) -> Result<(), String> {
    let started = Instant::now();
    let fig_dir = out.join("seed");
    std::fs::create_dir_all(&fig_dir).map_err(|e| format!("{}: {e}", fig_dir.display()))?;
    let mut rows: Vec<ClaimRow> = vec![];
    let mut snapshots: Vec<(String, Vec<(String, f64, String, String)>)> = vec![];
    let mut drops: Vec<super::seed_page::DropletRow> = vec![];
    for (file, spacings, until, snap_dx, times) in plan(quick).cases {
        let mut shots = vec![];
        for &dx in &spacings {
            for v in VARIANTS.iter().filter(|v| only.is_empty() || only.iter().any(|k| k == v.key)) {
                let snap = dx == snap_dx && matches!(v.key, "paper" | "muscl" | "classic_0.02");
                let dir = work.join(format!("{}_{}_dx{dx}", file.trim_end_matches(".ron"), v.key));
                if snap {
                    let _ = std::fs::remove_dir_all(&dir);
                }
                let frames = snap.then_some((dir.as_path(), 0.1));
                eprintln!("seed: {file} {} dx = {dx} …", v.key);
                let row = match measure(root, file, v, dx, until, frames) {
                    Ok(r) => r,
                    Err(e) => ClaimRow {
                        scheme: v.key.into(),
                        dim: 0,
                        h_over_dx: H / dx,
                        particles: 0,
                        end_time_s: 0.0,
                        wall_s: 0.0,
                        pressure_roughness: f64::NAN,
                        velocity_roughness: f64::NAN,
                        face_noise: f64::NAN,
                        status: e,
                    },
                };
                eprintln!(
                    "seed:   p {:.4} ρgH, v {:.4} √(gH), face noise {:.4}, {:.0} s ({})",
                    row.pressure_roughness, row.velocity_roughness, row.face_noise, row.wall_s, row.status
                );
                rows.push(row);
                if snap {
                    for &t in &times {
                        if let Some(d) = super::seed_page::droplets_at(&dir, t, dx)? {
                            drops.push(super::seed_page::DropletRow { file: file.to_string(), scheme: v.key, asked: t, droplets: d });
                        }
                    }
                    for field in [crate::cli::render::Field::Pressure, crate::cli::render::Field::Speed] {
                        let args = crate::cli::render::RenderArgs {
                            run_dir: dir.clone(),
                            field,
                            times: times.clone(),
                            range: Some(match field {
                                crate::cli::render::Field::Pressure => vec![0.0, RHO0 * G * H],
                                _ => vec![0.0, (2.0 * G * H).sqrt()],
                            }),
                            out: Some(dir.join("render")),
                            width: 700,
                            yaw: -35.0,
                            pitch: 30.0,
                        };
                        for img in crate::cli::render::run(&args)? {
                            let name = format!("{}_{}_{}", file.trim_end_matches(".ron"), v.key, img.file);
                            std::fs::copy(dir.join("render").join(&img.file), fig_dir.join(&name))
                                .map_err(|e| format!("copy {name}: {e}"))?;
                            // Rows are keyed by the time asked for: each run's frame nearest it
                            // may be a step apart (0.200 against 0.201 s).
                            // A run stopped early shows its last frame instead, at its own time.
                            let asked = times
                                .iter()
                                .copied()
                                .filter(|a| (a - img.time).abs() <= 0.06)
                                .min_by(|a, b| (a - img.time).abs().total_cmp(&(b - img.time).abs()))
                                .unwrap_or(img.time);
                            shots.push((v.key.to_string(), asked, format!("{field:?}").to_lowercase(), format!("{}|{name}", img.view)));
                        }
                    }
                }
            }
        }
        snapshots.push((file.to_string(), shots));
    }
    let mut csv = String::from("scheme,dim,h_over_dx,particles,end_time_s,wall_s,pressure_roughness,velocity_roughness,face_noise,status\n");
    for r in &rows {
        csv.push_str(&format!(
            "{},{},{},{},{},{:.2},{:.6},{:.6},{:.6},{}\n",
            r.scheme, r.dim, r.h_over_dx, r.particles, r.end_time_s, r.wall_s,
            r.pressure_roughness, r.velocity_roughness, r.face_noise, r.status.replace(',', ";")
        ));
    }
    std::fs::write(fig_dir.join("claim.csv"), csv).map_err(|e| e.to_string())?;
    let md = super::seed_page::report_markdown(root, &rows, &snapshots, &drops, quick, started.elapsed().as_secs_f64())?;
    std::fs::write(out.join("seed.md"), md).map_err(|e| e.to_string())?;
    Ok(())
}

