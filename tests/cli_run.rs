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

/// Issue 15: a CSV frame stands on its own (its time is a column of every row) and the run
/// writes an index, frames.csv (time → file), as VTU runs write particles.pvd; the index and
/// the frames agree. Broken once (2026-12-15): the old header without `time_s` fails the first
/// assertion.
#[test]
fn csv_frames_carry_their_time_every_particle_and_gas_energy() {
    let out = tmp("csv");
    let (code, err) = sluice(&[
        "run",
        "scenes/sod_shock_tube_1d.ron",
        "--headless",
        "--until",
        "0.06",
        "--format",
        "csv",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let index = std::fs::read_to_string(out.join("frames.csv")).unwrap();
    let mut entries = index.lines();
    assert_eq!(entries.next(), Some("time_s,file"));
    let entries: Vec<(f64, String)> = entries
        .map(|l| {
            let (t, f) = l.split_once(',').unwrap();
            (t.parse().unwrap(), f.to_string())
        })
        .collect();
    // Frames every 0.05 s: t = 0, one near 0.05, and the final t = 0.06.
    assert_eq!(entries.len(), 3, "{index}");
    assert!((entries.last().unwrap().0 - 0.06).abs() < 1e-9, "{index}");
    for (t, file) in &entries {
        let frame = std::fs::read_to_string(out.join(file)).unwrap();
        let mut lines = frame.lines();
        assert_eq!(
            lines.next().unwrap(),
            "time_s,kind,id,x,y,z,vx,vy,vz,density,pressure,internal_energy"
        );
        let rows: Vec<&str> = lines.collect();
        for r in &rows {
            let row_t: f64 = r.split(',').next().unwrap().parse().unwrap();
            assert_eq!(row_t, *t, "{file}: row time {row_t} vs index {t}");
        }
        let kinds: Vec<&str> = rows.iter().map(|r| r.split(',').nth(1).unwrap()).collect();
        assert_eq!(kinds.iter().filter(|k| **k == "fluid").count(), 400);
        assert!(kinds.contains(&"solid0"));
    }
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

/// Issue 15: `--until` that is not a positive, finite time is refused with one line and a
/// non-zero exit, before anything is written. Broken once (2026-12-15): without the check,
/// `--until=-1` ran one step and exited 0 and `--until nan` ran to end_time.
#[test]
fn until_that_is_not_a_positive_finite_time_is_refused_and_writes_nothing() {
    for bad in ["-1", "0", "nan", "inf", "-inf"] {
        let out = tmp(&format!("until-{bad}"));
        let (code, err) = sluice(&[
            "run",
            "scenes/sod_shock_tube_1d.ron",
            "--headless",
            &format!("--until={bad}"),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_ne!(code, 0, "--until={bad} accepted: {err}");
        let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
        assert_eq!(lines.len(), 1, "--until={bad}: one line expected:\n{err}");
        assert!(lines[0].contains("--until"), "{err}");
        assert!(!out.exists(), "--until={bad} wrote {}", out.display());
    }
}

/// Issue 15: `--until` past the scene's end_time runs to it (the help: "instead of the scene's
/// end_time", later as well as earlier). Broken once: it stopped silently at end_time (0.2).
#[test]
fn until_past_end_time_runs_to_it() {
    let out = tmp("until-late");
    let (code, err) = sluice(&[
        "run",
        "scenes/sod_shock_tube_1d.ron",
        "--headless",
        "--until",
        "0.23",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let t = summary["simulated_time_s"].as_f64().unwrap();
    assert!((t - 0.23).abs() < 1e-9, "stopped at {t}");
    let _ = std::fs::remove_dir_all(&out);
}

/// Issue 15: gravity not along the last axis gets its hydrostatic start along gravity. A 2D
/// block 0.4 × 0.2 m under g = (−9.81, 0) must start with p = ρ0 |g| (x_max − x) at every
/// particle (within the f32 rounding of p, 1e-4 relative) and no pressure change along y.
/// Broken once (2026-12-15): with the depth along the last axis the start had p growing
/// downward in y and none along x.
#[test]
fn gravity_along_x_starts_hydrostatic_along_x() {
    let mut scene = common::scene("hydrostatic_2d.ron", &["gravity=[-9.81,0.0]"]);
    scene.fluid_blocks[0].max = vec![0.4, 0.2];
    let (parts, _) = sluice::scene::build::build_particles::<2>(&scene);
    let (rho0, g, x_max) = (1000.0f64, 9.81f64, 0.4f64);
    let mut checked = 0;
    for i in 0..parts.len() {
        if !parts.kind[i].is_fluid() {
            continue;
        }
        let exact = rho0 * g * (x_max - parts.pos[i][0] as f64);
        let p = parts.pressure[i] as f64;
        assert!(
            (p - exact).abs() <= 1e-4 * exact.max(1.0),
            "particle at {:?}: p = {p}, ρ0|g|(x_max − x) = {exact}",
            parts.pos[i].0
        );
        checked += 1;
    }
    assert_eq!(checked, 40 * 20);
}
