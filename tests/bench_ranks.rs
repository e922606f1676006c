//! Contract (issue 17 item 4): `sluice bench --ranks 1,2` measures the throughput cases on one
//! and on two ranks in the same run and reports, per row, the speed-up against the 1-rank row,
//! the particles and halo copies of each rank and the halo bytes per rank per step; the two
//! ranks together own every particle once. (Timings are not asserted: this machine is shared;
//! only what the run must report and the counts that do not depend on timing.)

use std::process::Command;

#[test]
fn bench_ranks_reports_scaling_rows_with_halo_figures() {
    let json = std::env::temp_dir().join("sluice-bench-ranks.json");
    let out = Command::new(env!("CARGO_BIN_EXE_sluice"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "bench",
            "--ranks",
            "2",
            "--steps",
            "2",
            "--case",
            "dam_break_2d",
        ])
        .arg("--json")
        .arg(&json)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let rows = v["scaling"].as_array().unwrap();
    let ranks: Vec<u64> = rows.iter().map(|r| r["ranks"].as_u64().unwrap()).collect();
    assert_eq!(
        ranks,
        [1, 2],
        "the 1-rank reference is added and measured in the same run"
    );
    assert_eq!(rows[0]["speedup"], 1.0);
    let two = &rows[1];
    assert!(two["speedup"].as_f64().unwrap() > 0.0);
    let owned: u64 = two["particles_per_rank"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap())
        .sum();
    assert_eq!(
        owned,
        rows[0]["particles"].as_u64().unwrap(),
        "each particle owned once"
    );
    assert!(
        two["halo_particles_per_rank"]
            .as_array()
            .unwrap()
            .iter()
            .all(|h| h.as_u64().unwrap() > 0)
    );
    assert!(two["halo_bytes_per_rank_per_step"].as_f64().unwrap() > 0.0);
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.contains("speedup") && table.contains("halo/rank"),
        "{table}"
    );
}
