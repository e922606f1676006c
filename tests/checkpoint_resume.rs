//! Contract: no run loses its work. `--checkpoint-every T` writes checkpoints atomically, so a
//! run killed with SIGKILL at any moment, even mid-write, leaves a readable previous checkpoint;
//! `sluice run --resume DIR` continues from it, and a resumed run ends bitwise-identical to the
//! uninterrupted one (same state hash, same probe series, same frame index).

use std::path::{Path, PathBuf};
use std::process::Command;

const ARGS: &[&str] = &[
    "run",
    "scenes/dam_break_obstacle_2d.ron",
    "--headless",
    "-q",
    "--set",
    "particle_spacing=0.008",
    "--until",
    "0.1",
];

fn sluice(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sluice"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sluice-ck-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn a_resumed_run_matches_the_uninterrupted_one_bitwise() {
    let (whole, split) = (tmp("whole"), tmp("split"));
    let mut a = ARGS.to_vec();
    a.extend(["--out", whole.to_str().unwrap()]);
    assert!(sluice(&a).status.success());
    let mut b = ARGS.to_vec();
    b.extend([
        "--checkpoint-every",
        "0.07",
        "--out",
        split.to_str().unwrap(),
    ]);
    assert!(sluice(&b).status.success());
    // Throw away what came after the checkpoint (t ≈ 0.07), as a crash would, then resume.
    std::fs::remove_file(split.join("summary.json")).unwrap();
    let ck = sluice::output::checkpoint::read(&split, None).unwrap();
    assert!(ck.scene.particle_spacing == 0.008);
    let out = sluice(&["run", "--resume", split.to_str().unwrap(), "-q"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (sw, ss) = (summary(&whole), summary(&split));
    assert_eq!(sw["state_hash"], ss["state_hash"]);
    assert_eq!(sw["advection_steps"], ss["advection_steps"]);
    for f in [
        "probe_front.csv",
        "probe_energy.csv",
        "probe_obstacle_face.csv",
        "particles.pvd",
    ] {
        assert_eq!(
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(split.join(f)).unwrap(),
            "{f} differs"
        );
    }
    let _ = (
        std::fs::remove_dir_all(&whole),
        std::fs::remove_dir_all(&split),
    );
}

#[test]
fn sigkill_at_any_moment_leaves_a_readable_checkpoint() {
    let dir = tmp("kill");
    let mut seed = 12345u64;
    let mut kills = 0;
    for round in 0..6 {
        let mut args: Vec<String> = ARGS.iter().map(|s| s.to_string()).collect();
        args.extend([
            "--checkpoint-every".into(),
            "0.001".into(),
            "--out".into(),
            dir.to_str().unwrap().into(),
        ]);
        if round > 0 {
            args.push("--force".into());
        }
        let mut child = Command::new(env!("CARGO_BIN_EXE_sluice"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(&args)
            .spawn()
            .unwrap();
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        std::thread::sleep(std::time::Duration::from_millis(150 + (seed >> 33) % 400));
        if child.try_wait().unwrap().is_none() {
            child.kill().unwrap(); // SIGKILL on Unix
            kills += 1;
        }
        child.wait().unwrap();
        if dir.join(sluice::output::checkpoint::FILE).exists() {
            let ck = sluice::output::checkpoint::read(&dir, None);
            assert!(ck.is_ok(), "round {round}: {}", ck.err().unwrap());
        }
    }
    assert!(kills > 0, "the runs finished before they could be killed");
    // A kill before the first checkpoint (300 ms into round 5 can be, on a loaded machine:
    // CI 2026-12-22) leaves nothing to resume, which is no failure of the atomic write. Then
    // one more run is killed once it has written a checkpoint, so the resume below always
    // continues a killed run's.
    let file = dir.join(sluice::output::checkpoint::FILE);
    if !file.exists() {
        let mut args: Vec<String> = ARGS.iter().map(|s| s.to_string()).collect();
        args.extend(["--checkpoint-every", "0.001", "--force", "--out"].map(String::from));
        args.push(dir.to_str().unwrap().into());
        let mut child = Command::new(env!("CARGO_BIN_EXE_sluice"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(&args)
            .spawn()
            .unwrap();
        let start = std::time::Instant::now();
        while !file.exists() && start.elapsed().as_secs() < 60 {
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        if child.try_wait().unwrap().is_none() {
            child.kill().unwrap();
        }
        child.wait().unwrap();
    }
    // The last checkpoint resumes to the end.
    let out = sluice(&["run", "--resume", dir.to_str().unwrap(), "-q"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!((summary(&dir)["simulated_time_s"].as_f64().unwrap() - 0.1).abs() < 1e-9);
    let _ = std::fs::remove_dir_all(&dir);
}
