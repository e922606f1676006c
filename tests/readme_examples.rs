//! Contract: README's examples work as written. Its example scene (the first ```ron block that
//! holds a whole `SceneSpec`) is saved as the file name the README gives it (`my_tank.ron`), and
//! every `sluice` command of its GitHub Actions job (the ```yaml block's `run:` lines, with
//! `target/release/sluice` this build's binary) runs in a directory that holds it beside the
//! project's `scenes/`, `assets/` and `tests/` (the reference data), as a clone of this
//! repository would, and exits 0; the run wrote every probe the scene names, with samples, and
//! its summary says it finished.
//! Broken once (2026-12-24): the job's `sluice validate --quick` naming `buchner` too, whose
//! quick run fails a pinned metric → exit 1, and this test failed on it.

use std::path::Path;
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn fenced(text: &str, lang: &str) -> Vec<String> {
    let mut out = vec![];
    let mut cur: Option<String> = None;
    for line in text.lines() {
        let t = line.trim_start();
        match &mut cur {
            None if t.starts_with(&format!("```{lang}")) => cur = Some(String::new()),
            Some(_) if t.starts_with("```") => out.push(cur.take().unwrap()),
            Some(b) => {
                b.push_str(line);
                b.push('\n');
            }
            None => {}
        }
    }
    out
}

#[test]
fn readme_scene_and_ci_job_run_as_written() {
    let readme = std::fs::read_to_string(Path::new(ROOT).join("README.md")).unwrap();
    let scene = fenced(&readme, "ron")
        .into_iter()
        .find(|b| b.contains("SceneSpec("))
        .expect("README has an example scene");
    let jobs = fenced(&readme, "yaml");
    let job = jobs.first().expect("README has a GitHub Actions job");
    let commands: Vec<String> = job
        .lines()
        .filter_map(|l| l.trim().strip_prefix("- run:").or_else(|| l.trim().strip_prefix("run:")))
        .map(|c| c.trim().to_owned())
        .filter(|c| c.starts_with("target/release/sluice "))
        .collect();
    assert!(
        commands.iter().any(|c| c.contains(" run ")) && commands.iter().any(|c| c.contains(" validate ")),
        "the job runs a scene and `sluice validate`: {commands:?}"
    );
    let file = commands
        .iter()
        .find(|c| c.contains(" run "))
        .and_then(|c| c.split_whitespace().find(|w| w.ends_with(".ron")))
        .expect("the job's run names a scene file")
        .to_owned();
    let dir = std::env::temp_dir().join(format!("sluice-readme-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(&file), &scene).unwrap();
    for sub in ["scenes", "assets", "tests"] {
        std::os::unix::fs::symlink(Path::new(ROOT).join(sub), dir.join(sub)).unwrap();
    }
    let mut out_dir = None;
    for c in &commands {
        let args: Vec<&str> = c.split_whitespace().skip(1).collect();
        let status = Command::new(env!("CARGO_BIN_EXE_sluice"))
            .args(&args)
            .current_dir(&dir)
            .status()
            .expect("sluice runs");
        assert!(status.success(), "`{c}` exited {status}");
        if args.first() == Some(&"run") {
            let k = args.iter().position(|a| *a == "--out").expect("the run names --out");
            out_dir = Some(dir.join(args[k + 1]));
        }
    }
    let out = out_dir.unwrap();
    let spec = sluice::scene::parse_scene(&scene, Path::new(&file), &[]).unwrap();
    assert!(!spec.obstacles.is_empty(), "the example scene has an obstacle");
    assert!(!spec.probes.is_empty(), "the example scene has a probe");
    for p in &spec.probes {
        let csv = std::fs::read_to_string(out.join(format!("probe_{}.csv", p.name())))
            .unwrap_or_else(|e| panic!("probe {}: {e}", p.name()));
        assert!(csv.lines().count() > 10, "probe {} wrote {} lines", p.name(), csv.lines().count());
    }
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"finished\""), "{summary}");
    let _ = std::fs::remove_dir_all(&dir);
}
