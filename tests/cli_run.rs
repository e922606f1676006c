//! Contract: `sluice run SCENE --headless` writes what README promises — VTU frames with a `.pvd`
//! index (or CSV with --format csv), one CSV per probe and `summary.json` — honours `--set`,
//! `--until` and `--format`, and does not overwrite earlier results without `--force`.
//! Shipped scenes also survive a round trip through `to_ron`.

mod common;
use std::path::{Path, PathBuf};
use std::process::Command;

fn sluice(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sluice"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sluice-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Checks the appended binary blocks of a VTU file add up to its declared arrays.
fn check_vtu(path: &Path, points: usize) {
    let bytes = std::fs::read(path).unwrap();
    let text = String::from_utf8_lossy(&bytes[..bytes.len().min(4000)]).into_owned();
    assert!(
        text.contains(&format!("NumberOfPoints=\"{points}\"")),
        "{text}"
    );
    for name in ["velocity", "density", "pressure", "kind"] {
        assert!(text.contains(&format!("Name=\"{name}\"")), "missing {name}");
    }
    let start = bytes
        .windows(2)
        .position(|w| w == b">_" || w == b"\n_")
        .unwrap()
        + 2;
    let mut at = start;
    let mut blocks = 0;
    while at + 4 <= bytes.len() && blocks < 9 {
        let len = u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
        at += 4 + len;
        blocks += 1;
    }
    assert_eq!(
        blocks, 9,
        "kind, id, velocity, density, pressure, points, connectivity, offsets, types"
    );
    assert_eq!(&bytes[at..at + 17], b"\n</AppendedData>\n");
}

#[test]
fn a_headless_run_writes_frames_probes_and_summary() {
    let out = tmp("vtu");
    let (code, err) = sluice(&[
        "run",
        "scenes/hydrostatic_2d.ron",
        "--headless",
        "--until",
        "0.2",
        "--set",
        "particle_spacing=0.05",
        "--set",
        "output.interval=0.1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let particles = summary["particles"].as_u64().unwrap() as usize;
    assert_eq!(summary["fluid_particles"], 20 * 10);
    assert!((summary["simulated_time_s"].as_f64().unwrap() - 0.2).abs() < 1e-9);
    for key in [
        "advection_steps",
        "acoustic_steps",
        "wall_time_s",
        "particle_steps_per_s",
        "max_density_deviation",
        "energy_drift",
        "stage_share",
    ] {
        assert!(!summary[key].is_null(), "summary lacks {key}");
    }
    let pvd = std::fs::read_to_string(out.join("particles.pvd")).unwrap();
    assert_eq!(
        pvd.matches("<DataSet").count(),
        3,
        "frames at t = 0, 0.1, 0.2: {pvd}"
    );
    check_vtu(&out.join("frame_00002.vtu"), particles);
    let probe = std::fs::read_to_string(out.join("probe_mid_depth.csv")).unwrap();
    assert!(probe.starts_with("time_s,pressure_pa\n"));
    assert!(probe.lines().count() > 10);
    let energy = std::fs::read_to_string(out.join("probe_energy.csv")).unwrap();
    assert!(energy.starts_with("time_s,kinetic_j,potential_j,internal_j,total_j\n"));
    // Same directory again: refused without --force, accepted with it.
    let rerun = |force: bool| {
        let mut args = vec![
            "run",
            "scenes/hydrostatic_2d.ron",
            "--headless",
            "--until",
            "0.01",
            "--set",
            "particle_spacing=0.05",
            "--out",
            out.to_str().unwrap(),
        ];
        if force {
            args.push("--force");
        }
        sluice(&args)
    };
    let (code, err) = rerun(false);
    assert_eq!(code, 2);
    assert!(err.contains("--force"), "{err}");
    let (code, err) = rerun(true);
    assert_eq!(code, 0, "{err}");
    assert!(
        !out.join("frame_00002.vtu").exists(),
        "--force leaves no stale frame behind"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn csv_frames_carry_every_particle_and_gas_energy() {
    let out = tmp("csv");
    let (code, err) = sluice(&[
        "run",
        "scenes/sod_shock_tube_1d.ron",
        "--headless",
        "--until",
        "0.01",
        "--format",
        "csv",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let frame = std::fs::read_to_string(out.join("frame_00000.csv")).unwrap();
    let mut lines = frame.lines();
    assert_eq!(
        lines.next().unwrap(),
        "kind,id,x,y,z,vx,vy,vz,density,pressure,internal_energy"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.iter().filter(|r| r.starts_with("fluid,")).count(), 400);
    assert!(rows.iter().any(|r| r.starts_with("solid0,")));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn shipped_scenes_round_trip_through_ron() {
    let mut n = 0;
    for f in &common::shipped_scene_paths() {
        let scene = sluice::scene::load_scene(f, &[]).unwrap_or_else(|e| panic!("{e}"));
        let again = sluice::scene::parse_scene(&sluice::scene::to_ron(&scene), f, &[]).unwrap();
        assert_eq!(scene, again, "{}", f.display());
        n += 1;
    }
    assert!(n >= 6);
}
