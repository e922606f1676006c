//! Writing a validation run: per case a CSV of every series and a PNG; one `report.md` with each
//! metric, its tolerance, the reason for it, and pass/fail.

use super::CaseResult;
use crate::output::files::write_atomic;
use std::fmt::Write;
use std::path::Path;

/// Writes `dir/<case>.csv`, `dir/<case>.png` and `dir/report.md`.
pub fn write(dir: &Path, cases: &[CaseResult], quick: bool) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Sluice validation report\n\nResolution: {}. Each metric is held to the tolerance beside it; the reason column says where the tolerance comes from.\n",
        if quick {
            "`--quick` (the coarse runs CI makes)"
        } else {
            "full (the resolutions quoted in docs)"
        }
    );
    let _ = writeln!(
        md,
        "| case | particles | dx [m] | wall s | put-backs per 10⁵ fluid particle-steps | result |\n|---|---|---|---|---|---|"
    );
    for c in cases {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.1} | {} | {} |",
            c.id,
            c.particles,
            c.dx,
            c.wall_s,
            c.net.per_1e5_text(),
            if c.pass() { "pass" } else { "**FAIL**" }
        );
    }
    for c in cases {
        let mut csv = String::from("series,x,y\n");
        for curve in &c.curves {
            for (x, y) in &curve.points {
                let _ = writeln!(csv, "{},{x},{y}", curve.label.replace(',', ";"));
            }
        }
        write_atomic(&dir.join(format!("{}.csv", c.id)), csv.as_bytes())
            .map_err(|e| format!("cannot write {}.csv: {e}", c.id))?;
        if !c.curves.is_empty() {
            super::plot::write_png(c, &dir.join(format!("{}.png", c.id)))?;
        }
        case_section(&mut md, c, "##", "");
    }
    write_atomic(&dir.join("report.md"), md.as_bytes())
        .map_err(|e| format!("cannot write report.md: {e}"))
}

/// One case's section: heading, title, reference, its plot (under `image_dir`) and the table of
/// metrics with value, tolerance, result and the tolerance's reason.
pub fn case_section(md: &mut String, c: &CaseResult, heading: &str, image_dir: &str) {
    let _ = writeln!(
        md,
        "\n{heading} {}\n\n{}\n\nReference: {}\n\n![{}]({image_dir}{}.png)\n",
        c.id, c.title, c.reference, c.id, c.id
    );
    metric_table(md, &c.metrics, true);
}

/// The table of `metrics`: value, tolerance and result, and with `reasons` their units and the
/// tolerance's reason (the report's form; the accuracy page links there for them).
pub fn metric_table(md: &mut String, metrics: &[super::Metric], reasons: bool) {
    let _ = writeln!(
        md,
        "{}",
        if reasons {
            "| metric | value | tolerance | result | reason |\n|---|---|---|---|---|"
        } else {
            "| metric | value | tolerance | result |\n|---|---|---|---|"
        }
    );
    for m in metrics {
        let result = if m.pass() { "pass" } else { "**FAIL**" };
        let _ = if reasons {
            writeln!(
                md,
                "| {} | {:.4} {} | {} {} | {result} | {} |",
                m.name,
                m.value,
                m.unit,
                m.tolerance_text(),
                m.unit,
                m.reason
            )
        } else {
            writeln!(
                md,
                "| {} | {:.4} | {} | {result} |",
                m.name,
                m.value,
                m.tolerance_text()
            )
        };
    }
}
