//! Contract (issue 17, item 5): `sluice study CASE --vary ... --slurm DIR` runs nothing and
//! writes DIR/study.sbatch, a bash script that passes `bash -n` and carries one Slurm array task
//! per point (`#SBATCH --array=0-(N-1)`); running its tasks by hand (SLURM_ARRAY_TASK_ID = K, as
//! Slurm sets it) and then `sluice study --collect DIR` reproduces the local study's table. Every
//! column of study.csv must match except the two that are measured, not computed: wall_s and the
//! Pareto flag that depends on it (the runs are bitwise deterministic, so error, steps and
//! particles are equal, not close). Collecting before every task has finished is an error that
//! names the missing task ids; a task id past the last point is an error.
//! Broken once: the task entry run with the opposite `quick` flag → the error column differs
//! and the comparison fails.

use std::path::Path;
use std::process::{Command, Output};

const VARIES: [&str; 4] = [
    "--vary",
    "particle_spacing=0.01,0.005",
    "--vary",
    r#"riemann.dissipation=Full,{"LowDissipation":{"eta":3.0}}"#,
];

fn sluice(args: &[&str], dir_args: &[&Path]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sluice"))
        .args(args)
        .args(dir_args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

fn ok(out: &Output) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{stderr}");
    stderr
}

/// study.csv's rows without the measured columns: settings, dx, particles, steps, error.
fn computed_columns(dir: &Path) -> Vec<String> {
    let csv = std::fs::read_to_string(dir.join("study.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("settings,dx,particles,steps,wall_s,error,pareto")
    );
    lines
        .map(|line| {
            // The settings are quoted and may hold commas (JSON values); the rest are numbers.
            let (settings, rest) = line[1..].rsplit_once("\",").unwrap();
            let f: Vec<&str> = rest.split(',').collect();
            assert_eq!(f.len(), 6, "{line}");
            format!("{settings} | {} | {} | {} | {}", f[0], f[1], f[2], f[4])
        })
        .collect()
}

#[test]
fn slurm_array_tasks_reproduce_the_local_study() {
    let base = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("study-slurm");
    let _ = std::fs::remove_dir_all(&base);
    let (local, job) = (base.join("local"), base.join("job"));

    let mut args = vec!["study", "sod"];
    args.extend(VARIES);
    args.push("--out");
    ok(&sluice(&args, &[&local]));

    let mut args = vec!["study", "sod"];
    args.extend(VARIES);
    args.extend(["--sbatch=--partition=short", "--slurm"]);
    ok(&sluice(&args, &[&job]));
    assert!(
        !job.join("study.csv").exists(),
        "--slurm writes the job, it runs nothing"
    );

    let script_path = job.join("study.sbatch");
    let script = std::fs::read_to_string(&script_path).unwrap();
    let syntax = Command::new("bash")
        .arg("-n")
        .arg(&script_path)
        .output()
        .unwrap();
    assert!(
        syntax.status.success(),
        "bash -n: {}",
        String::from_utf8_lossy(&syntax.stderr)
    );
    assert!(script.starts_with("#!/usr/bin/env bash\n"), "{script}");
    for needle in [
        "#SBATCH --array=0-3\n",
        "#SBATCH --cpus-per-task=2\n",
        "#SBATCH --partition=short\n",
        "study --task",
    ] {
        assert!(
            script.contains(needle),
            "study.sbatch lacks `{needle}`:\n{script}"
        );
    }
    // Slurm stops reading #SBATCH lines at the first command.
    let first_command = script
        .lines()
        .position(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap();
    let lines: Vec<&str> = script.lines().collect();
    let last_sbatch = lines
        .iter()
        .rposition(|l| l.starts_with("#SBATCH"))
        .unwrap();
    assert!(last_sbatch < first_command, "{script}");

    // Before any task has run, collecting names what is missing.
    let early = sluice(&["study", "--collect"], &[&job]);
    assert_eq!(early.status.code(), Some(2));
    let why = String::from_utf8_lossy(&early.stderr);
    assert!(why.contains("task ids 0,1,2,3"), "{why}");

    // The array's tasks, by hand, as Slurm would start them (in a scrambled order).
    let run_task = |k: &str| {
        Command::new("bash")
            .arg(&script_path)
            .env("SLURM_ARRAY_TASK_ID", k)
            .env("SLUICE", env!("CARGO_BIN_EXE_sluice"))
            .output()
            .unwrap()
    };
    for k in ["2", "0", "3", "1"] {
        ok(&run_task(k));
    }
    let past_end = run_task("4");
    assert!(!past_end.status.success());
    assert!(String::from_utf8_lossy(&past_end.stderr).contains("point 4 does not exist"));

    ok(&sluice(&["study", "--collect"], &[&job]));
    let (a, b) = (computed_columns(&local), computed_columns(&job));
    assert_eq!(a.len(), 4, "{a:?}");
    assert_eq!(a, b, "the collected table differs from the local study's");
    for f in ["study.md", "study.png"] {
        assert!(job.join(f).exists(), "--collect writes {f}");
    }
    let md = std::fs::read_to_string(job.join("study.md")).unwrap();
    assert!(md.contains("convergence order"), "{md}");
}
