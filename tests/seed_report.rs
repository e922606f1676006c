//! Contract: `sluice seed --quick --out DIR` writes DIR/seed.md with every equation of the paper
//! mapped to code, both cases, snapshots that exist on disk, and a claim table with a row for
//! each of the five schemes at each resolution, and DIR/seed/claim.csv with the same rows.

use std::path::PathBuf;
use std::process::Command;

#[test]
fn quick_seed_report_is_complete() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("seed-report");
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_sluice"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["seed", "--quick", "--out"])
        .arg(&dir)
        .arg("--work")
        .arg(dir.join("runs"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let md = std::fs::read_to_string(dir.join("seed.md")).unwrap();
    for eq in ["(6)", "(9)", "(11)", "(12)", "(13)", "(14)", "(15)"] {
        assert!(md.contains(&format!("| {eq} |")), "equation {eq} missing");
    }
    assert!(md.contains("dam_break_obstacle_3d.ron"));
    // Every image the page links exists.
    let mut images = 0;
    for link in md.split("![](").skip(1) {
        let file = link.split(')').next().unwrap();
        assert!(dir.join(file).exists(), "missing {file}");
        images += 1;
    }
    assert!(images >= 8, "only {images} snapshots");
    // Quick plan: 2 resolutions × 2 cases × 5 schemes.
    let csv = std::fs::read_to_string(dir.join("seed/claim.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 20, "{csv}");
    for scheme in ["paper", "muscl", "limiter", "classic_0.02", "classic_0.1"] {
        assert_eq!(csv.lines().filter(|l| l.starts_with(&format!("{scheme},"))).count(), 4);
    }
}
