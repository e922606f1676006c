//! Contract (issue 17 items 1–3, with `--features mpi`): `mpirun -np N sluice run SCENE
//! --headless` is the same run on 1, 2 and 3 MPI processes — the state hash in summary.json is
//! bit for bit the same, and `ranks` says N — for the 2D obstacle dam break and the 3D SPHERIC
//! box (the tolerance is bitwise for the reason tests/ranks.rs gives: the same decomposition,
//! here over Open MPI). Each rank writes its piece of every frame and rank 0 a `.pvtu` per frame
//! and `particles.pvd` pointing at them; the pieces together hold every particle once. A split
//! run's checkpoints are per rank; `--resume` on the same rank count ends bitwise where the
//! uninterrupted run ended, and on another rank count is refused with one clear line.
//! Probes are reduced over ranks: the point probes (pressure, water height, evaluated by the
//! rank owning the point) and the surge front (a maximum) are bitwise the same files on any rank
//! count; the energies are sums over owned particles added in another order, held to 1e-12
//! relative (the rounding bound of a sum of ~10³ terms, n·ε ≈ 10⁻¹³).
//! Broken once: rank 0 writing the `.pvd` with the pieces instead of the `.pvtu` → "the pvd
//! names pvtu frames" fails.
#![cfg(feature = "mpi")]

use std::path::{Path, PathBuf};
use std::process::Command;

fn scene(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name)
}

/// `mpirun -np n sluice run …`; returns (exit ok, stderr).
fn mpirun(n: usize, args: &[&str]) -> (bool, String) {
    let out = Command::new("mpirun")
        .args(["--oversubscribe", "-np", &n.to_string()])
        // CI runs as root; Open MPI refuses that unless told twice.
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .arg(env!("CARGO_BIN_EXE_sluice"))
        .args(args)
        .output()
        .expect("mpirun (Open MPI: apt-get install openmpi-bin libopenmpi-dev)");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).unwrap()
}

fn run_on(n: usize, scene_file: &str, set: &str, until: &str, out: &Path, extra: &[&str]) {
    let s = scene(scene_file);
    let mut args = vec![
        "run",
        s.to_str().unwrap(),
        "--headless",
        "-q",
        "--force",
        "--set",
        set,
        "--until",
        until,
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let (ok, err) = mpirun(n, &args);
    assert!(ok, "mpirun -np {n} failed:\n{err}");
}

fn same_hash_on_1_2_3(scene_file: &str, set: &str, until: &str) {
    let base = std::env::temp_dir().join(format!("sluice-mpi-{}", scene_file.replace('/', "_")));
    let mut hashes = vec![];
    for n in [1, 2, 3] {
        let out = base.join(format!("np{n}"));
        run_on(n, scene_file, set, until, &out, &[]);
        let s = summary(&out);
        assert_eq!(s["ranks"], n, "summary.json reports the rank count");
        hashes.push(s["state_hash"].as_str().unwrap().to_string());
        if n > 1 {
            check_pieces(&out, n, s["particles"].as_u64().unwrap() as usize);
        }
    }
    assert!(
        hashes.iter().all(|h| *h == hashes[0]),
        "{scene_file}: state hashes on 1, 2, 3 ranks: {hashes:?}"
    );
    same_probes(&base.join("np1"), &base.join("np3"));
}

/// Every probe CSV of `b` equals `a`'s: bitwise but for energies (1e-12 relative).
fn same_probes(a: &Path, b: &Path) {
    for entry in std::fs::read_dir(a).unwrap().flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if !name.starts_with("probe_") {
            continue;
        }
        let (x, y) = (
            std::fs::read_to_string(a.join(&name)).unwrap(),
            std::fs::read_to_string(b.join(&name)).unwrap(),
        );
        if !x.starts_with("time_s,kinetic_j") {
            assert_eq!(x, y, "{name} differs between 1 and 3 ranks");
            continue;
        }
        for (lx, ly) in x.lines().zip(y.lines()).skip(1) {
            for (u, v) in lx.split(',').zip(ly.split(',')) {
                let (u, v): (f64, f64) = (u.parse().unwrap(), v.parse().unwrap());
                assert!(
                    (u - v).abs() <= 1e-12 * u.abs().max(v.abs()).max(1e-300),
                    "{name}: {u} on 1 rank, {v} on 3"
                );
            }
        }
    }
}

/// The pvd names one pvtu per frame; each pvtu's pieces exist and hold every particle once.
fn check_pieces(dir: &Path, ranks: usize, particles: usize) {
    let pvd = std::fs::read_to_string(dir.join("particles.pvd")).unwrap();
    let frames = sluice::output::read::frame_index(dir).unwrap();
    assert!(!frames.is_empty());
    assert!(
        frames
            .iter()
            .all(|(_, f)| f.extension().is_some_and(|e| e == "pvtu")),
        "the pvd names pvtu frames: {pvd}"
    );
    for (_, f) in &frames {
        let text = std::fs::read_to_string(f).unwrap();
        assert_eq!(text.matches("<Piece ").count(), ranks, "{}", f.display());
        let frame = sluice::output::read::read_frame(f).unwrap();
        assert_eq!(
            frame.pos.len(),
            particles,
            "{}: every particle once",
            f.display()
        );
    }
}

#[test]
fn the_2d_obstacle_dam_break_is_the_same_on_1_2_and_3_processes() {
    same_hash_on_1_2_3("dam_break_obstacle_2d.ron", "particle_spacing=0.02", "0.15");
}

#[test]
fn the_3d_spheric_box_is_the_same_on_1_2_and_3_processes() {
    same_hash_on_1_2_3("spheric_test2_3d.ron", "particle_spacing=0.05", "0.1");
}

#[test]
fn a_split_run_resumes_bitwise_on_its_rank_count_only() {
    let dir = std::env::temp_dir().join("sluice-mpi-resume");
    let file = "dam_break_obstacle_2d.ron";
    let set = "particle_spacing=0.02";
    run_on(2, file, set, "0.1", &dir, &["--checkpoint-every", "0.04"]);
    let full = summary(&dir)["state_hash"].clone();
    for r in 0..2 {
        assert!(
            dir.join(format!("checkpoint_r{r}.bin")).exists(),
            "rank {r}'s checkpoint"
        );
    }
    let d = dir.to_str().unwrap();
    let (ok, err) = mpirun(3, &["run", "--resume", d, "--headless", "-q"]);
    assert!(!ok, "resumed on 3 ranks");
    assert!(err.contains("resume on 2 ranks"), "{err}");
    let (ok, err) = mpirun(2, &["run", "--resume", d, "--headless", "-q"]);
    assert!(ok, "{err}");
    assert_eq!(
        summary(&dir)["state_hash"],
        full,
        "resumed run ends where the full one did"
    );
}
