//! Contract (issue 39 item 4): the wider instruction sets change nothing but speed. The pair
//! loops are compiled three times (src/core/wide.rs): baseline, AVX2 + FMA and AVX-512, the
//! last two with the momentum and continuity loops in lanes (src/core/lane_rates/; the AVX-512
//! form two neighbours a turn), and the
//! binary takes the widest form the CPU has; `SLUICE_AVX2=1` caps it at AVX2 and
//! `SLUICE_PORTABLE=1` forces the baseline form with the list loops. Runs of the seed's 2D case
//! (walls, an obstacle, the paper's C_RL impedance, full dissipation), the Buchner dam break
//! (the limiter, the clamped wall state) and the coarse 3D SPHERIC box end with the same state
//! hash every way — bitwise, because every operation is a correctly rounded IEEE one in any form
//! and Rust never fuses a multiply with an add — and each summary says which form ran. On a CPU
//! without AVX2 all runs are the baseline form and the test says so.
//! Broken once (2026-12-24): continuity's sum taken with `mul_add` in the wide form only (what
//! "use the FMA we have" would do) gave 66018ea22a1463d0 against b4c7ef80795c6b28 on the first
//! scene and the test failed there; a summary without `pair_loops` failed the form check.
//! The lane code has no baseline form (src/core/wide.rs's `run_wide`, `run_avx2_form`); broken
//! once (2026-12-25): `lanes_apply` without its `wide_path` check → the portable runs panic
//! there ("lane code runs only where AVX2 and FMA do").

use std::path::Path;
use std::process::Command;

/// `cap`: `None` for the widest form, else the variable that caps it.
fn run(scene: &str, cap: Option<&str>) -> (String, String) {
    let out = std::env::temp_dir().join(format!(
        "sluice-simd-{}-{}-{}",
        std::process::id(),
        scene.replace('/', "_"),
        cap.unwrap_or("widest")
    ));
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_sluice"));
    cmd.args([
        "run",
        &format!("scenes/{scene}"),
        "--headless",
        "--until",
        "0.02",
        "--quiet",
        "--force",
        "--out",
    ])
    .arg(&out)
    .current_dir(env!("CARGO_MANIFEST_DIR"));
    cmd.env_remove("SLUICE_PORTABLE").env_remove("SLUICE_AVX2");
    if let Some(var) = cap {
        cmd.env(var, "1");
    }
    let status = cmd.status().expect("sluice runs");
    assert!(status.success(), "{scene}: {status}");
    let summary = std::fs::read_to_string(Path::new(&out).join("summary.json")).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    let field = |name: &str| {
        let v: serde_json::Value = serde_json::from_str(&summary).unwrap();
        v[name].as_str().unwrap_or_default().to_owned()
    };
    (field("state_hash"), field("pair_loops"))
}

#[test]
fn the_wide_and_the_portable_pair_loops_give_the_same_bits() {
    for scene in [
        "dam_break_obstacle_2d.ron",
        "dam_break_2d.ron",
        "hard/spheric_3d_coarse.ron",
    ] {
        let (wide, wide_form) = run(scene, None);
        let (avx2, avx2_form) = run(scene, Some("SLUICE_AVX2"));
        let (portable, portable_form) = run(scene, Some("SLUICE_PORTABLE"));
        println!(
            "{scene}: {wide} ({wide_form}), {avx2} ({avx2_form}), {portable} ({portable_form})"
        );
        if wide_form == "baseline" {
            println!("{scene}: this CPU has no AVX2 and FMA, so every run took the baseline form");
        } else {
            assert!(wide_form.ends_with("+lanes"), "{scene}: {wide_form}: the lane loops apply");
            assert_eq!(avx2_form, "avx2+fma+lanes", "SLUICE_AVX2=1 must cap the form at AVX2");
        }
        assert_eq!(
            portable_form, "baseline",
            "SLUICE_PORTABLE=1 must force the baseline form"
        );
        assert_eq!(
            wide, portable,
            "{scene}: the {wide_form} pair loops changed the bits"
        );
        assert_eq!(
            avx2, portable,
            "{scene}: the {avx2_form} pair loops changed the bits"
        );
    }
}
