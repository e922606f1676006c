//! Contract: `sluice validate CASE... --quick --out DIR` runs the cases and writes `report.md`
//! (every metric with its tolerance, reason and pass/fail), a CSV of both series and a PNG plot
//! per case, and exits 0 when every metric passes. Sod and the hydrostatic tank are the cheap
//! cases: their bounds are those of tests/shock_tubes.rs and tests/hydrostatic.rs.

use std::process::Command;

#[test]
fn validate_writes_report_csv_and_plots() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("validate-quick");
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_sluice"))
        .args(["validate", "sod", "hydrostatic", "--quick", "--out"])
        .arg(&dir)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for needle in [
        "## sod",
        "## hydrostatic",
        "L1(ρ)",
        "side-wall force",
        "tolerance",
        "pass",
    ] {
        assert!(
            report.contains(needle),
            "report.md lacks `{needle}`:\n{report}"
        );
    }
    assert!(!report.contains("FAIL"), "{report}");
    for case in ["sod", "hydrostatic"] {
        let csv = std::fs::read_to_string(dir.join(format!("{case}.csv"))).unwrap();
        assert!(csv.lines().count() > 20, "{case}.csv has both series");
        let png = std::fs::read(dir.join(format!("{case}.png"))).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{case}.png is a PNG");
        assert!(png.len() > 10_000, "{case}.png has a drawn plot");
    }
    // An unknown case is an error naming the valid ones.
    let bad = Command::new(env!("CARGO_BIN_EXE_sluice"))
        .args(["validate", "nonsense", "--out"])
        .arg(dir.join("bad"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("martin_moyce"));
}

/// `sluice study` runs the cross product of its `--vary` lists (JSON values with commas kept
/// whole), and writes the table with the Pareto front and convergence orders, a CSV and the
/// log–log plot.
#[test]
fn study_runs_the_cross_product() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("study-sod");
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_sluice"))
        .args([
            "study",
            "sod",
            "--vary",
            "particle_spacing=0.005,0.0025",
            "--vary",
            r#"riemann.dissipation=Full,{"LowDissipation":{"eta":3.0}}"#,
            "--out",
        ])
        .arg(&dir)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("study.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 4, "2 × 2 runs:\n{csv}");
    assert!(csv.contains("true"), "some run is on the Pareto front");
    let md = std::fs::read_to_string(dir.join("study.md")).unwrap();
    assert!(
        md.contains("convergence order") && md.contains("LowDissipation"),
        "{md}"
    );
    let png = std::fs::read(dir.join("study.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}
