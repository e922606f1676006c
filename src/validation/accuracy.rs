//! `sluice accuracy`: the page docs/accuracy.md, generated in one run. It validates every case,
//! runs the studies of error against wall time (resolution × scheme, kernel, kernel correction),
//! and writes their tables, plots, convergence orders, the machine, and a reading of the results
//! drawn from the numbers.

use super::CaseResult;
use super::cases::{CASES, Setup, run_case_or_failure};
use super::report;
use super::study::{Run, convergence_orders, run_study};
use crate::output::files::write_atomic;
use std::fmt::Write;
use std::path::Path;

/// One study on the page.
struct StudyPlan {
    name: &'static str,
    case: &'static str,
    /// Part of the metric's name (None: the case's first metric).
    metric: Option<&'static str>,
    /// `--vary` values at full resolution and with `--quick`.
    full: &'static [&'static str],
    quick: &'static [&'static str],
    /// What the metric measures and why it is the one studied.
    about: &'static str,
}

/// The three schemes: classic WCSPH, Riemann with full dissipation, Riemann with the limiter.
const SCHEMES: &str = r#"with=scheme={"Classic":{"alpha":0.02}},scheme="Riemann"&riemann.dissipation="Full",scheme="Riemann"&riemann.dissipation={"LowDissipation":{"eta":3.0}}"#;

const STUDIES: [StudyPlan; 6] = [
    StudyPlan {
        name: "taylor_green",
        case: "taylor_green",
        metric: None,
        full: &[
            "particle_spacing=0.04,0.02,0.01",
            SCHEMES,
            r#"effects=["Viscosity","KernelCorrection","ParticleShifting"],["Viscosity","ParticleShifting"]"#,
        ],
        quick: &["particle_spacing=0.04,0.02", SCHEMES],
        about: "The Taylor–Green vortex has an exact solution, so its decay-rate error is pure numerical error: the scheme's dissipation on top of the physical viscosity. The classic scheme's artificial viscosity and the Riemann solver's dissipation compete here directly.",
    },
    StudyPlan {
        name: "martin_moyce",
        case: "martin_moyce",
        metric: Some("front speed"),
        full: &["particle_spacing=0.05,0.025,0.0125", SCHEMES],
        quick: &["particle_spacing=0.05,0.025", SCHEMES],
        about: "The surge front's speed once the start no longer matters (1.4 ≤ T ≤ 2.5), against Martin & Moyce (1952): a free-surface flow whose error does not vanish with dx (the table's marks are ±2 %), so the curves flatten at the data's scatter.",
    },
    StudyPlan {
        name: "sod",
        case: "sod",
        metric: Some("L1(ρ)"),
        full: &[
            "particle_spacing=0.0025,0.00125,0.000625,0.0003125",
            r#"effects=["EnergyEquation","AdaptiveSmoothingLength"],["EnergyEquation","DensityReinitialisation"]"#,
        ],
        quick: &[
            "particle_spacing=0.0025,0.00125",
            r#"effects=["EnergyEquation","AdaptiveSmoothingLength"],["EnergyEquation","DensityReinitialisation"]"#,
        ],
        about: "Sod's shock tube against the exact Riemann solution: L1 of density over the whole tube, with the smoothing length solved from the density (AdaptiveSmoothingLength, the scene's choice) against the fixed h = 2dx₀ (density summation each step). With the fixed h the rarefied gas loses its neighbours and the error stalls; the adaptive h costs about twice the time steps (the compressed gas has the smaller h) and the Newton solve.",
    },
    StudyPlan {
        name: "buchner",
        case: "buchner",
        metric: Some("mean p"),
        full: &[
            "particle_spacing=0.03,0.015,0.01",
            r#"effects=["Gravity","Viscosity","KernelCorrection"],["Gravity","Viscosity"]"#,
        ],
        quick: &[
            "particle_spacing=0.03,0.015",
            r#"effects=["Gravity","Viscosity","KernelCorrection"],["Gravity","Viscosity"]"#,
        ],
        about: "The far-wall load of the Buchner dam break (mean p/(ρgH) over 3 ≤ T ≤ 5.5, against the experiment) with and without kernel gradient correction in the continuity equation.",
    },
    StudyPlan {
        name: "buchner_time_step",
        case: "buchner",
        metric: Some("RMS of load"),
        full: &[
            "particle_spacing=0.015,0.01",
            "with=cfl.acoustic=0.6,cfl.acoustic=0.3,fluid.sound_speed=48.52",
        ],
        quick: &[
            "particle_spacing=0.03",
            "with=cfl.acoustic=0.6,cfl.acoustic=0.3,fluid.sound_speed=48.52",
        ],
        about: "What the time step costs in accuracy: the defaults (c0 = 10√(2gH) = 34.3 m/s, acoustic CFL 0.6) against half the acoustic CFL and against DualSPHysics's c0 = 20√(gH) = 48.5 m/s (a 1.41× smaller time step and a stiffer fluid), on the far-wall load's RMS error.",
    },
    StudyPlan {
        name: "lobovsky_time_step",
        case: "lobovsky",
        metric: Some("sensor 1, z = 3 mm: mean"),
        full: &[
            "particle_spacing=0.004",
            "with=cfl.acoustic=0.6,cfl.acoustic=0.3,fluid.sound_speed=34.31",
        ],
        quick: &[
            "particle_spacing=0.01",
            "with=cfl.acoustic=0.6,cfl.acoustic=0.3,fluid.sound_speed=34.31",
        ],
        about: "The same for the Lobovský case at the peer's spacing: defaults (c0 = 24.3 m/s, acoustic CFL 0.6), acoustic CFL 0.3, and c0 = 20√(gH) = 34.3 m/s as DualSPHysics runs it, on sensor 1's quasi-static load (the noise at each is in the study's table).",
    },
];

/// One row per case: particles, dx, wall time, metrics passed and the result, each case linked
/// to its section of the report at `report`.
fn case_table(results: &[CaseResult], report: &str) -> String {
    let mut t = String::from(
        "| case | particles | dx [m] | wall s | put-backs per 10⁵ fluid particle-steps | metrics passed | result |\n|---|---|---|---|---|---|---|\n",
    );
    for c in results {
        let passed = c.metrics.iter().filter(|m| m.pass()).count();
        let _ = writeln!(
            t,
            "| [{}]({report}#{}) | {} | {} | {:.1} | {} | {passed}/{} | {} |",
            c.id,
            c.id,
            c.particles,
            c.dx,
            c.wall_s,
            c.net.per_1e5_text(),
            c.metrics.len(),
            if c.pass() { "pass" } else { "**FAIL**" }
        );
    }
    t
}

/// The failing metrics of every case, one line each with value and tolerance.
fn failure_list(results: &[CaseResult]) -> String {
    let mut t = String::new();
    for c in results {
        for m in c.metrics.iter().filter(|m| !m.pass()) {
            let _ = writeln!(
                t,
                "- **FAIL** `{}`: {} = {:.4} (tolerance {})",
                c.id,
                m.name,
                m.value,
                m.tolerance_text()
            );
        }
    }
    t
}

/// Where README.md's generated results begin and end.
const README_BEGIN: &str = "<!-- results: generated by `sluice accuracy`; do not edit by hand -->";
const README_END: &str = "<!-- /results -->";

/// Rewrites the block of `readme` between the markers with the last full run's case table and
/// failures (a README without the markers is left alone, with a warning).
fn update_readme(readme: &Path, results: &[CaseResult], date: &str) -> Result<(), String> {
    let text = std::fs::read_to_string(readme).map_err(|e| format!("{}: {e}", readme.display()))?;
    let (Some(a), Some(b)) = (text.find(README_BEGIN), text.find(README_END)) else {
        eprintln!("accuracy: {} has no results markers; not updated", readme.display());
        return Ok(());
    };
    let passed = results.iter().filter(|c| c.pass()).count();
    let block = format!(
        "{README_BEGIN}\nLast full run, {date}: `cargo run --release -- accuracy --out docs` ({passed} of {} cases pass; every metric with its tolerance and reason in [the report](docs/accuracy/validation/report.md)).\n\n{}\n{}",
        results.len(),
        case_table(results, "docs/accuracy/validation/report.md"),
        failure_list(results)
    );
    let new = format!("{}{block}{}", &text[..a], &text[b..]);
    write_atomic(readme, new.as_bytes()).map_err(|e| e.to_string())
}

/// Runs everything and writes `docs_dir/accuracy.md` with its figures under `docs_dir/accuracy/`.
pub fn write_accuracy(root: &Path, docs_dir: &Path, quick: bool) -> Result<(), String> {
    let fig = docs_dir.join("accuracy");
    let started = std::time::Instant::now();
    let mut results: Vec<CaseResult> = vec![];
    for id in CASES {
        eprintln!("accuracy: validate {id}");
        let setup = Setup {
            quick,
            root,
            overrides: &[],
        };
        results.push(run_case_or_failure(id, &setup).map_err(|e| format!("{id}: {e}"))?);
    }
    report::write(&fig.join("validation"), &results, quick)?;
    let mut studies: Vec<(&StudyPlan, Vec<Run>)> = vec![];
    for plan in &STUDIES {
        eprintln!("accuracy: study {}", plan.name);
        let varies: Vec<String> = (if quick { plan.quick } else { plan.full })
            .iter()
            .map(|s| s.to_string())
            .collect();
        let runs = run_study(
            plan.case,
            &varies,
            plan.metric,
            quick,
            root,
            &fig.join(format!("study_{}", plan.name)),
        )?;
        studies.push((plan, runs));
    }
    let md = page(&results, &studies, quick, started.elapsed().as_secs_f64());
    write_atomic(&docs_dir.join("accuracy.md"), md.as_bytes()).map_err(|e| e.to_string())?;
    if !quick {
        update_readme(&root.join("README.md"), &results, &utc_date())?;
    }
    Ok(())
}

fn page(
    results: &[CaseResult],
    studies: &[(&StudyPlan, Vec<Run>)],
    quick: bool,
    total_s: f64,
) -> String {
    let mut md = String::new();
    let command = if quick {
        "cargo run --release -- accuracy --quick --out docs"
    } else {
        "cargo run --release -- accuracy --out docs"
    };
    let _ = writeln!(
        md,
        "# What accuracy costs in time\n\nGenerated by `{command}` (this whole page, its tables and figures, in {:.0} min). Do not edit by hand: rerun the command.\n\n**Machine:** {}.\n\nEvery wall time below was measured on that machine, one run at a time, in the same session, so compare them as ratios. Resolution: {}.\n",
        total_s / 60.0,
        machine(),
        if quick {
            "`--quick` (the coarse runs CI makes)"
        } else {
            "full (the resolutions named in each case)"
        }
    );
    let _ = writeln!(
        md,
        "## Validation\n\nEach case against its experiment or exact solution; every metric, tolerance and reason is in [the full report](accuracy/validation/report.md).\n\n{}",
        case_table(results, "accuracy/validation/report.md")
    );
    for c in results {
        let _ = writeln!(
            md,
            "\n### {}\n\n{}. Reference: {}.\n\n![{}](accuracy/validation/{}.png)\n",
            c.id, c.title, c.reference, c.id, c.id
        );
        super::report::metric_table(&mut md, &c.metrics, false);
    }
    let _ = writeln!(
        md,
        "\n## Error against wall time\n\nEach study runs the cross product of its settings; a line joins runs that differ only in resolution, circled runs are the Pareto front (no other run is both cheaper and more accurate), and the order is the slope of log error against log dx, fitted only through series whose error falls at every refinement (\"no order\" otherwise)."
    );
    for (plan, runs) in studies {
        let _ = writeln!(
            md,
            "\n### {}\n\n{}\n\n![{}](accuracy/study_{}/study.png)\n\nTable: [study.md](accuracy/study_{}/study.md) (CSV beside it).\n\n| series | order | runs |\n|---|---|---|",
            plan.name, plan.about, plan.name, plan.name, plan.name
        );
        for (key, order, n) in convergence_orders(runs) {
            let _ = writeln!(md, "| `{key}` | {} | {n} |", super::study::order_text(order));
        }
        let _ = writeln!(md, "\n{}", reading(runs));
    }
    md
}

/// A reading of one study from its numbers: what the front is made of, and at the finest
/// resolution what each setting costs and buys against the cheapest.
fn reading(runs: &[Run]) -> String {
    let mut out = String::new();
    let failed: Vec<&Run> = runs.iter().filter(|r| r.failure.is_some()).collect();
    let ok: Vec<&Run> = runs.iter().filter(|r| r.failure.is_none()).collect();
    let Some(finest) = ok.iter().map(|r| r.dx).min_by(f64::total_cmp) else {
        return "Every run failed.".into();
    };
    let mut at: Vec<&&Run> = ok.iter().filter(|r| r.dx == finest).collect();
    at.sort_by(|a, b| a.error.total_cmp(&b.error));
    let _ = write!(out, "**Reading.** At the finest spacing (dx = {finest}), ");
    if let (Some(best), Some(cheap)) = (
        at.first(),
        at.iter().min_by(|a, b| a.wall_s.total_cmp(&b.wall_s)),
    ) {
        let _ = write!(
            out,
            "the most accurate setting is `{}` (error {:.4}, {:.1} s); the cheapest is `{}` (error {:.4}, {:.1} s)",
            best.series_key(),
            best.error,
            best.wall_s,
            cheap.series_key(),
            cheap.error,
            cheap.wall_s
        );
        if best.series_key() != cheap.series_key() {
            let _ = write!(
                out,
                ": {:.2}× the time for {:.2}× less error",
                best.wall_s / cheap.wall_s,
                cheap.error / best.error.max(1e-300)
            );
        }
        let _ = write!(out, ". ");
    }
    let mut front: Vec<&&Run> = ok.iter().filter(|r| r.pareto).collect();
    front.sort_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
    let mut keys: Vec<String> = vec![];
    for r in &front {
        if !keys.contains(&r.series_key()) {
            keys.push(r.series_key());
        }
    }
    let _ = write!(
        out,
        "The Pareto front ({} runs) is made of {}: {}.",
        front.len(),
        if keys.len() == 1 {
            "one setting only"
        } else {
            "these settings, from cheap to accurate"
        },
        keys.iter()
            .map(|k| format!("`{k}`"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let dominated: Vec<String> = {
        let mut all: Vec<String> = vec![];
        for r in &ok {
            let k = r.series_key();
            if !keys.contains(&k) && !all.contains(&k) {
                all.push(k);
            }
        }
        all
    };
    if !dominated.is_empty() {
        let _ = write!(
            out,
            " Never worth its cost here: {}.",
            dominated
                .iter()
                .map(|k| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    if !failed.is_empty() {
        let _ = write!(
            out,
            " Failed (blew up or tripped the guard): {}.",
            failed
                .iter()
                .map(|r| format!("`{}`", r.settings.join(" ")))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    out
}

/// CPU model, core count, OS and date of this run.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let os = std::fs::read_to_string("/etc/os-release")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("PRETTY_NAME=")).map(|l| {
                l.trim_start_matches("PRETTY_NAME=")
                    .trim_matches('"')
                    .to_owned()
            })
        })
        .unwrap_or_else(|| std::env::consts::OS.into());
    let memory = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("MemTotal:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|k| k.parse::<f64>().ok())
        })
        .map(|kib| format!(", {:.0} GiB", kib / (1u64 << 20) as f64))
        .unwrap_or_default();
    format!(
        "{cpu}, {cores} threads{memory}, {os}; run on {} (UTC)",
        utc_date()
    )
}

/// Today's date from the system clock, as YYYY-MM-DD.
fn utc_date() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    // Civil date from days since 1970-01-01 (Howard Hinnant's algorithm).
    let z = secs.div_euclid(86_400) + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}
