//! `sluice bench --baseline PATH`: the chosen cases with this binary and with another `sluice`
//! binary, alternating the two round by round, each run a fresh process (`bench --case NAME
//! --json FILE`), so both see the same machine. Prints each case's throughput for both and their
//! ratio — the figure that holds on a shared, noisy machine where absolute rates drift.

use super::bench::{Record, SEED_3D_PAPER, cases};
use std::path::{Path, PathBuf};
use std::process::Command;

/// One binary's run of one case: the record of that case from its JSON, None when the binary
/// does not know the case (an older binary) or the run failed.
fn run_case(binary: &Path, name: &str, steps: u64, threads: Option<usize>, json: &Path) -> Option<Record> {
    // The paper-spacing seed case is run only after a coarser one in the same process.
    let filter = if name == SEED_3D_PAPER { "seed_3d_dx0.00" } else { name };
    let mut cmd = Command::new(binary);
    cmd.args(["bench", "--case", filter, "--steps", &steps.to_string(), "--json"])
        .arg(json)
        .stdout(std::process::Stdio::null());
    if let Some(t) = threads {
        cmd.args(["--threads", &t.to_string()]);
    }
    let _ = std::fs::remove_file(json);
    let status = cmd.status().ok()?;
    if !status.success() {
        eprintln!("bench --baseline: {} failed on {name} ({status})", binary.display());
        return None;
    }
    let text = std::fs::read_to_string(json).ok()?;
    let records: Vec<serde_json::Value> = serde_json::from_str(&text).ok()?;
    let r = records.into_iter().find(|r| r["case"] == name)?;
    Some(Record {
        case: name.into(),
        dim: r["dim"].as_u64().unwrap_or(0) as usize,
        particles: r["particles"].as_u64().unwrap_or(0) as usize,
        steps: r["steps"].as_u64().unwrap_or(0),
        advection_steps: r["advection_steps"].as_u64().unwrap_or(0),
        wall_s: r["wall_s"].as_f64().unwrap_or(f64::NAN),
        particle_steps_per_s: r["particle_steps_per_s"].as_f64().unwrap_or(f64::NAN),
        wall_s_per_sim_s: r["wall_s_per_sim_s"].as_f64().unwrap_or(f64::NAN),
        stage_share: Default::default(),
        simulated_s: r["simulated_s"].as_f64().unwrap_or(f64::NAN),
        surge_front_max_error: r["surge_front_max_error"].as_f64(),
        bytes_per_particle: r["bytes_per_particle"].as_f64(),
        pair_evaluations_per_particle_step: r["pair_evaluations_per_particle_step"].as_f64().unwrap_or(f64::NAN),
        extrapolated: false,
        device: crate::sim::device::DeviceReport::cpu(),
        transfer_share: 0.0,
    })
}

fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Runs the comparison; returns the exit code.
pub fn bench_baseline(baseline: &Path, case: Option<&str>, steps: u64, rounds: usize, threads: Option<usize>) -> i32 {
    let this = match std::env::current_exe() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: cannot find this binary: {e}");
            return 2;
        }
    };
    if !baseline.is_file() {
        eprintln!("error: --baseline {}: no such binary", baseline.display());
        return 2;
    }
    let json: PathBuf = std::env::temp_dir().join(format!("sluice-bench-baseline-{}.json", std::process::id()));
    println!(
        "{:<28} {:>10} {:>12} {:>12} {:>8} {:>12} {:>12} {:>8}",
        "case", "particles", "this M/s", "base M/s", "ratio", "this w/sim", "base w/sim", "rounds"
    );
    for (name, _, _, _) in cases() {
        if case.is_some_and(|c| !name.contains(c)) {
            continue;
        }
        let (mut a, mut b, mut ratios, mut particles) = (vec![], vec![], vec![], 0);
        let (mut wa, mut wb) = (vec![], vec![]);
        for round in 0..rounds {
            // Alternate which binary goes first, so neither always runs on a warmer machine.
            let order: [&Path; 2] = if round % 2 == 0 { [&this, baseline] } else { [baseline, &this] };
            let mut got: [Option<Record>; 2] = [None, None];
            for (k, bin) in order.iter().enumerate() {
                got[k] = run_case(bin, name, steps, threads, &json);
            }
            let (mine, theirs) = if round % 2 == 0 { (&got[0], &got[1]) } else { (&got[1], &got[0]) };
            if let Some(m) = mine {
                a.push(m.particle_steps_per_s);
                wa.push(m.wall_s_per_sim_s);
                particles = m.particles;
            }
            if let Some(t) = theirs {
                b.push(t.particle_steps_per_s);
                wb.push(t.wall_s_per_sim_s);
            }
            if let (Some(m), Some(t)) = (mine, theirs) {
                ratios.push(m.particle_steps_per_s / t.particle_steps_per_s);
            }
            eprintln!(
                "bench --baseline: {name} round {}/{rounds}: this {:.2} M/s, baseline {}",
                round + 1,
                mine.as_ref().map_or(f64::NAN, |m| m.particle_steps_per_s / 1e6),
                theirs.as_ref().map_or("—".into(), |t| format!("{:.2} M/s", t.particle_steps_per_s / 1e6))
            );
        }
        let fmt = |x: f64, scale: f64| if x.is_finite() { format!("{:.2}", x / scale) } else { "—".into() };
        println!(
            "{:<28} {:>10} {:>12} {:>12} {:>8} {:>12} {:>12} {:>8}",
            name,
            particles,
            fmt(median(a), 1e6),
            fmt(median(b), 1e6),
            fmt(median(ratios), 1.0),
            fmt(median(wa), 1.0),
            fmt(median(wb), 1.0),
            rounds
        );
    }
    let _ = std::fs::remove_file(&json);
    0
}
