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
        "| case | particles | dx [m] | wall s | result |\n|---|---|---|---|---|"
    );
    for c in cases {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.1} | {} |",
            c.id,
            c.particles,
            c.dx,
            c.wall_s,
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
        "\n{heading} {}\n\n{}\n\nReference: {}\n\n![{}]({image_dir}{}.png)\n\n| metric | value | tolerance | result | reason |\n|---|---|---|---|---|",
        c.id, c.title, c.reference, c.id, c.id
    );
    for m in &c.metrics {
        let _ = writeln!(
            md,
            "| {} | {:.4} {} | {} {} | {} | {} |",
            m.name,
            m.value,
            m.unit,
            m.tolerance_text(),
            m.unit,
            if m.pass() { "pass" } else { "**FAIL**" },
            m.reason
        );
    }
}
