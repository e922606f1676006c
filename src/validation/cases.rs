//! The validation cases: each runs a shipped scene headless, compares with its reference in the
//! reference's own non-dimensional units, and states its metrics and tolerances.

use super::{CaseResult, Curve, Metric};
use crate::reference::exact_riemann::ExactRiemann;
use crate::reference::martin_moyce::{
    FrontErrors, interpolate, relative_errors, summarise, surge_front_table,
};
use crate::reference::table::read_table;
use crate::scene::{SceneSpec, load_scene};
use crate::sim::probes::{pressure_at, scaled_series};
use crate::sim::{SimStatus, SphState, headless_app, run_headless};
use bevy::prelude::*;
use std::path::Path;
use std::time::Instant;

/// Case names, in report order.
pub const CASES: [&str; 4] = ["martin_moyce", "buchner", "sod", "hydrostatic"];

/// How a case is run: coarse or full resolution, the project root, and extra scene overrides
/// (a study's `--vary` values; they win over the case's own resolution).
#[derive(Clone, Copy)]
pub struct Setup<'a> {
    pub quick: bool,
    pub root: &'a Path,
    pub overrides: &'a [String],
}

fn scene(setup: &Setup, file: &str, own: &[String]) -> Result<SceneSpec, String> {
    let all: Vec<String> = own.iter().chain(setup.overrides).cloned().collect();
    load_scene(&setup.root.join("scenes").join(file), &all).map_err(|e| e.to_string())
}

/// Runs `scene` to `until`; the app and the wall time.
fn run(scene: SceneSpec, until: Option<f64>) -> Result<(App, f64), String> {
    let t0 = Instant::now();
    let mut app = headless_app(scene, None);
    match run_headless(&mut app, until, |_| {}) {
        SimStatus::Failed(m) => Err(m),
        _ => Ok((app, t0.elapsed().as_secs_f64())),
    }
}

fn particles<const D: usize>(app: &App) -> usize {
    app.world().resource::<SphState<D>>().particles.len()
}

fn steps(app: &App) -> u64 {
    app.world()
        .resource::<crate::sim::SimClock>()
        .advection_steps
}

/// Runs the case `id`; `setup.root` is the project directory (scenes/, tests/data/, assets/).
pub fn run_case(id: &str, setup: &Setup) -> Result<CaseResult, String> {
    match id {
        "martin_moyce" => martin_moyce(setup),
        "buchner" => buchner(setup),
        "sod" => sod(setup),
        "hydrostatic" => hydrostatic(setup),
        _ => Err(format!("unknown case `{id}`; cases: {}", CASES.join(", "))),
    }
}

/// Surge front of Martin & Moyce's n² = 2 column (a = 1 m) against their Table 2.
fn martin_moyce(setup: &Setup) -> Result<CaseResult, String> {
    let (quick, root) = (setup.quick, setup.root);
    let dx = if quick { 0.025 } else { 0.0125 };
    let s = scene(
        setup,
        "bench/dambreak_val2d.ron",
        &[format!("particle_spacing={dx}")],
    )?;
    let dx = s.particle_spacing;
    let a = 1.0f64;
    let t_scale = (2.0 * 9.81 / a).sqrt();
    let (mut app, wall) = run(s, Some(2.6 / t_scale))?;
    let sim = scaled_series(app.world_mut(), "front", t_scale, 1.0 / a).ok_or("no front probe")?;
    let text = std::fs::read_to_string(root.join("tests/data/mm1952_surge_front.csv"))
        .map_err(|e| format!("tests/data/mm1952_surge_front.csv: {e}"))?;
    let table = surge_front_table(&text);
    let errors = relative_errors(&sim, &table, 2.5);
    let FrontErrors {
        worst, late, rms, ..
    } = summarise(&errors);
    Ok(CaseResult {
        id: "martin_moyce",
        title: "Dam break surge front, Martin & Moyce (1952), n² = 2".into(),
        reference: "Martin & Moyce (1952) Table 2 (tests/data/mm1952_surge_front.csv)".into(),
        x_label: "T = t·√(2g/a)".into(),
        y_label: "Z = x/a".into(),
        curves: vec![
            Curve {
                label: format!("Sluice, a/dx = {:.0}", a / dx),
                points: sim.into_iter().filter(|p| p.0 <= 2.6).collect(),
                markers: false,
            },
            Curve {
                label: "Martin & Moyce (1952)".into(),
                points: table.into_iter().filter(|p| p.0 <= 2.6).collect(),
                markers: true,
            },
        ],
        metrics: vec![
            Metric {
                name: "RMS relative Z error, T ≤ 2.5".into(),
                value: rms,
                tolerance: 0.12,
                unit: "",
                reason: "instantaneous release vs the experiment's lifting gate: SPH leads by up to 15 % at T ≈ 1.2 at every resolution",
            },
            Metric {
                name: "max relative Z error, T ≤ 2.5".into(),
                value: worst,
                tolerance: 0.17,
                unit: "",
                reason: "same; 17 % measured at a/dx = 200 (tests/dam_break_surge_front.rs)",
            },
            Metric {
                name: "max relative Z error, 2 ≤ T ≤ 2.5".into(),
                value: late,
                tolerance: 0.10,
                unit: "",
                reason: "once the gate effect has passed; the table's marks are 1/4 in apart (±2 %)",
            },
        ],
        particles: particles::<2>(&app),
        dx,
        wall_s: wall,
        steps: steps(&app),
    })
}

/// Far-wall pressure at z = 0.2H of the Zhang et al. (2017) dam break against Buchner (2002).
fn buchner(setup: &Setup) -> Result<CaseResult, String> {
    let (quick, root) = (setup.quick, setup.root);
    let dx = if quick { 0.015 } else { 0.006 };
    let s = scene(
        setup,
        "dam_break_2d.ron",
        &[format!("particle_spacing={dx}")],
    )?;
    let dx = s.particle_spacing;
    let h = 0.6f64;
    let t_scale = (9.81 / h).sqrt();
    let p_scale = 1.0 / (1000.0 * 9.81 * h);
    let (mut app, wall) = run(s, Some(7.0 / t_scale))?;
    let sim = scaled_series(app.world_mut(), "far_wall_0.2H", t_scale, p_scale)
        .ok_or("no far_wall_0.2H probe")?;
    let mut exp: Vec<(f64, f64)> =
        read_table(&root.join("assets/reference/buchner2002_far_wall.csv"))?
            .into_iter()
            .map(|r| (r[0], r[1]))
            .collect();
    exp.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Arrival: first time p/(ρgH) exceeds 0.2.
    let arrival = |s: &[(f64, f64)]| {
        s.iter()
            .find(|p| p.1 > 0.2)
            .map(|p| p.0)
            .unwrap_or(f64::NAN)
    };
    let (ta_sim, ta_exp) = (arrival(&sim), arrival(&exp));
    // RMS difference over the first impact and run-up, T ∈ [2.5, 6].
    let diffs: Vec<f64> = exp
        .iter()
        .filter(|p| (2.5..=6.0).contains(&p.0))
        .filter_map(|&(t, pe)| interpolate(&sim, t).map(|ps| ps - pe))
        .collect();
    let rms = (diffs.iter().map(|d| d * d).sum::<f64>() / diffs.len().max(1) as f64).sqrt();
    let sim_at_exp = exp_clone_sim(&exp, &sim);
    let mean = |s: &[(f64, f64)]| {
        let v: Vec<f64> = s
            .iter()
            .filter(|p| (3.0..=5.5).contains(&p.0))
            .map(|p| p.1)
            .collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    };
    let mean_difference = mean(&sim_at_exp) - mean(&exp);
    Ok(CaseResult {
        id: "buchner",
        title: "Far-wall pressure at z = 0.2H, 2D dam break (H = 0.6 m)".into(),
        reference: "Buchner (2002), digitised by PySPH (assets/reference/buchner2002_far_wall.csv)"
            .into(),
        x_label: "T = t·√(g/H)".into(),
        y_label: "p/(ρgH)".into(),
        curves: vec![
            Curve {
                label: format!("Sluice, H/dx = {:.0}", h / dx),
                points: sim,
                markers: false,
            },
            Curve {
                label: "Buchner (2002)".into(),
                points: exp,
                markers: true,
            },
        ],
        metrics: vec![
            Metric {
                name: "arrival time error (first p/(ρgH) > 0.2)".into(),
                value: ta_sim - ta_exp,
                tolerance: 0.25,
                unit: "",
                reason: "the release leads the experiment's gate (see martin_moyce) by about 0.2 in T at the far wall",
            },
            Metric {
                name: "RMS of p/(ρgH) difference, 2.5 ≤ T ≤ 6".into(),
                value: rms,
                tolerance: 0.25,
                unit: "",
                reason: "the sensor is at 0.267H in the experiment, 0.2H here (as in the SPH literature); impact peaks are sharp and arrive early",
            },
            Metric {
                name: "mean p/(ρgH) difference, 3 ≤ T ≤ 5.5".into(),
                value: mean_difference,
                tolerance: 0.1,
                unit: "",
                reason: "the quasi-static run-up load: hydrostatics of the water against the wall, insensitive to the impact's timing",
            },
        ],
        particles: particles::<2>(&app),
        dx,
        wall_s: wall,
        steps: steps(&app),
    })
}

/// The simulation sampled at the experiment's times.
fn exp_clone_sim(exp: &[(f64, f64)], sim: &[(f64, f64)]) -> Vec<(f64, f64)> {
    exp.iter()
        .filter_map(|&(t, _)| interpolate(sim, t).map(|p| (t, p)))
        .collect()
}

/// Sod's shock tube at t = 0.2 against the exact Riemann solution.
fn sod(setup: &Setup) -> Result<CaseResult, String> {
    let s = scene(setup, "sod_shock_tube_1d.ron", &[])?;
    let dx = s.particle_spacing;
    let (app, wall) = run(s, None)?;
    let st = app.world().resource::<SphState<1>>();
    let exact = ExactRiemann::sod();
    let p = &st.particles;
    let mut pts: Vec<(f64, f64, f64, f64)> = (0..p.len())
        .filter(|&i| p.kind[i].is_fluid())
        .map(|i| {
            (
                p.pos[i][0] as f64,
                p.rho[i] as f64,
                p.vel[i][0] as f64,
                p.p[i] as f64,
            )
        })
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut e_rho, mut e_u, mut e_p, mut n) = (0.0, 0.0, 0.0, 0);
    for &(x, rho, u, pr) in pts.iter().filter(|q| (0.05..=0.95).contains(&q.0)) {
        let ex = exact.sample((x - 0.5) / 0.2);
        e_rho += (rho - ex.rho).abs();
        e_u += (u - ex.u).abs();
        e_p += (pr - ex.p).abs();
        n += 1;
    }
    let n = n.max(1) as f64;
    let exact_curve: Vec<(f64, f64)> = (0..=400)
        .map(|k| {
            let x = k as f64 / 400.0;
            (x, exact.sample((x - 0.5) / 0.2).rho)
        })
        .collect();
    Ok(CaseResult {
        id: "sod",
        title: "Sod shock tube, density at t = 0.2".into(),
        reference: "exact Riemann solution (src/reference/exact_riemann.rs; star state p* = 0.30313, u* = 0.92745 as in Toro)".into(),
        x_label: "x".into(),
        y_label: "ρ".into(),
        curves: vec![
            Curve {
                label: "exact".into(),
                points: exact_curve,
                markers: false,
            },
            Curve {
                label: format!("Sluice, {} particles", pts.len()),
                points: pts.iter().map(|q| (q.0, q.1)).collect(),
                markers: true,
            },
        ],
        metrics: vec![
            Metric {
                name: "L1(ρ)".into(),
                value: e_rho / n,
                tolerance: 0.013,
                unit: "",
                reason: "a shock smeared over ~3h = 0.015 and the contact's overshoot at 400 particles (tests/sod_shock_tube.rs)",
            },
            Metric {
                name: "L1(u)".into(),
                value: e_u / n,
                tolerance: 0.020,
                unit: "",
                reason: "same smearing of the velocity jump",
            },
            Metric {
                name: "L1(p)".into(),
                value: e_p / n,
                tolerance: 0.0135,
                unit: "",
                reason: "same smearing of the pressure jump",
            },
        ],
        particles: p.len(),
        dx,
        wall_s: wall,
        steps: steps(&app),
    })
}

/// Still water: the pressure profile and the force on a side wall against ρ0·g·depth.
fn hydrostatic(setup: &Setup) -> Result<CaseResult, String> {
    let quick = setup.quick;
    let dx = if quick { 0.02 } else { 0.01 };
    let s = scene(
        setup,
        "hydrostatic_2d.ron",
        &[format!("particle_spacing={dx}")],
    )?;
    let dx = s.particle_spacing;
    let (app, wall) = run(s, None)?;
    let st = app.world().resource::<SphState<2>>();
    let (rho0, g, depth) = (1000.0f64, 9.81f64, 0.5f64);
    let profile: Vec<(f64, f64)> = (1..20)
        .map(|k| {
            let z = depth * k as f64 / 20.0;
            let p = pressure_at(st, crate::core::vector::Vect::from_slice(&[0.5, z]));
            ((depth - z) / depth, p / (rho0 * g * depth))
        })
        .collect();
    let exact: Vec<(f64, f64)> = (0..=20)
        .map(|k| (k as f64 / 20.0, k as f64 / 20.0))
        .collect();
    let mid = profile[9].1;
    // Force on the left wall per unit width: trapezoid over wall samples, against ½ρ0 g H².
    let n = 50;
    let wall_p: Vec<f64> = (0..=n)
        .map(|k| {
            let z = depth * k as f64 / n as f64;
            pressure_at(st, crate::core::vector::Vect::from_slice(&[0.0, z])).max(0.0)
        })
        .collect();
    let h = depth / n as f64;
    let force: f64 = (0..n).map(|k| 0.5 * h * (wall_p[k] + wall_p[k + 1])).sum();
    let exact_force = 0.5 * rho0 * g * depth * depth;
    Ok(CaseResult {
        id: "hydrostatic",
        title: "Hydrostatic tank after 1 s: pressure profile".into(),
        reference: "p = ρ0·g·(H − z), wall force ½ρ0·g·H²".into(),
        x_label: "depth / H".into(),
        y_label: "p/(ρ0 g H)".into(),
        curves: vec![
            Curve {
                label: "ρ0 g depth".into(),
                points: exact,
                markers: false,
            },
            Curve {
                label: format!("Sluice, H/dx = {:.0}", depth / dx),
                points: profile,
                markers: true,
            },
        ],
        metrics: vec![
            Metric {
                name: "mid-depth pressure relative error".into(),
                value: mid / 0.5 - 1.0,
                tolerance: 0.02,
                unit: "",
                reason: "weak compressibility: ρ changes by gH/c0² = 0.5 %; start-up waves of the released column",
            },
            Metric {
                name: "side-wall force relative error".into(),
                value: force / exact_force - 1.0,
                tolerance: 0.05,
                unit: "",
                reason: "the kernel-smoothed pressure drops within h of the free surface and the floor corner (~2h/H)",
            },
        ],
        particles: particles::<2>(&app),
        dx,
        wall_s: wall,
        steps: steps(&app),
    })
}
