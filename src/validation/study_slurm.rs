//! A study handed to Slurm: `study.sbatch`, a job array with one task per point of the cross
//! product, each task running the point entry the local study runs (`sluice study --task`).

use super::study_points::StudySpec;
use crate::output::files::write_atomic;
use std::fmt::Write;
use std::path::Path;

/// What the job asks of the scheduler.
#[derive(Clone, Debug)]
pub struct SlurmOptions {
    /// Cores per task (`--cpus-per-task`); the task's thread budget follows it.
    pub cpus_per_task: usize,
    /// Time limit per task (`--time`, Slurm's `[D-]HH:MM:SS`).
    pub time: String,
    /// Further `#SBATCH` options as given (`--partition=short`, `--account=...`).
    pub extra: Vec<String>,
    /// The `sluice` executable the tasks run (absolute; `$SLUICE` overrides it at run time).
    pub executable: std::path::PathBuf,
}

/// `'…'` for the shell, with single quotes inside escaped.
fn quoted(path: &Path) -> String {
    format!("'{}'", path.display().to_string().replace('\'', r"'\''"))
}

/// The job script for the study `spec` whose files live in `dir` (absolute).
pub fn job_script(spec: &StudySpec, dir: &Path, opts: &SlurmOptions) -> String {
    let n = spec.points.len();
    let mut s = String::new();
    let _ = writeln!(s, "#!/usr/bin/env bash");
    let _ = writeln!(
        s,
        "# sluice study {}: {n} points, one Slurm array task per point.",
        spec.case
    );
    let _ = writeln!(
        s,
        "#   submit:   sbatch {}",
        quoted(&dir.join("study.sbatch"))
    );
    let _ = writeln!(
        s,
        "#   collect:  sluice study --collect {}   (when every task has finished)",
        quoted(dir)
    );
    let _ = writeln!(
        s,
        "#   no Slurm: SLURM_ARRAY_TASK_ID=K bash {} for K in 0..{}",
        quoted(&dir.join("study.sbatch")),
        n - 1
    );
    let _ = writeln!(s, "# Points (task id: overrides):");
    for (k, p) in spec.points.iter().enumerate() {
        let _ = writeln!(s, "#   {k}: {}", p.join(" "));
    }
    // #SBATCH lines must come before the first command; Slurm reads them up to there.
    let _ = writeln!(s, "#SBATCH --job-name=sluice-{}", spec.case);
    let _ = writeln!(s, "#SBATCH --array=0-{}", n - 1);
    let _ = writeln!(s, "#SBATCH --ntasks=1");
    let _ = writeln!(s, "#SBATCH --cpus-per-task={}", opts.cpus_per_task);
    let _ = writeln!(s, "#SBATCH --time={}", opts.time);
    // Slurm does not expand quotes here: a path with spaces would break, so the log path is
    // written as is (the directory was created with the script).
    let _ = writeln!(s, "#SBATCH --output={}/logs/task_%a.out", dir.display());
    for line in &opts.extra {
        let _ = writeln!(s, "#SBATCH {line}");
    }
    let _ = writeln!(s, "set -euo pipefail");
    let _ = writeln!(
        s,
        ": \"${{SLURM_ARRAY_TASK_ID:?this script runs one point per array task; set SLURM_ARRAY_TASK_ID to run one by hand}}\""
    );
    let _ = writeln!(
        s,
        "SLUICE=\"${{SLUICE:-{}}}\"",
        opts.executable.display().to_string().replace('"', "\\\"")
    );
    let _ = writeln!(
        s,
        "# The task's thread budget is SLURM_CPUS_PER_TASK (as the scheduler allocated it)."
    );
    let _ = writeln!(
        s,
        "export SLURM_CPUS_PER_TASK=\"${{SLURM_CPUS_PER_TASK:-{}}}\"",
        opts.cpus_per_task
    );
    let _ = writeln!(s, "cd {}", quoted(&spec.root));
    let _ = writeln!(
        s,
        "exec \"$SLUICE\" study --task {} --index \"$SLURM_ARRAY_TASK_ID\"",
        quoted(dir)
    );
    s
}

/// Writes `study.json`, `study.sbatch` and `logs/` into `dir`; runs nothing.
pub fn write_job(spec: &StudySpec, dir: &Path, opts: &SlurmOptions) -> Result<(), String> {
    if spec.points.is_empty() {
        return Err("the study has no points".into());
    }
    if opts.cpus_per_task == 0 {
        return Err("--slurm-cpus must be at least 1".into());
    }
    let dir = std::path::absolute(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    spec.save(&dir)?;
    std::fs::create_dir_all(dir.join("logs"))
        .map_err(|e| format!("cannot create {}: {e}", dir.join("logs").display()))?;
    let script = job_script(spec, &dir, opts);
    let path = dir.join("study.sbatch");
    write_atomic(&path, script.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755));
    }
    Ok(())
}
