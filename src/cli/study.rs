//! `sluice study CASE --vary key=v1,v2,... [--vary ...] --out DIR`: error against wall time over
//! the cross product of variations, with the Pareto front and convergence orders; or the same
//! study as a Slurm job array (`--slurm DIR`, then `--collect DIR`).

use crate::validation::study::{collect, run_study};
use crate::validation::study_points::{StudySpec, run_point};
use crate::validation::study_slurm::{SlurmOptions, write_job};
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct StudyArgs {
    /// Validation case whose error metric is studied (the names `sluice validate` lists).
    #[arg(required_unless_present_any = ["task", "collect"])]
    pub case: Option<String>,
    /// A scene field and its values, e.g. particle_spacing=0.05,0.025,0.0125 (repeatable; JSON
    /// values may contain commas: scheme={"Classic":{"alpha":0.02}},Riemann). `with=a=1&b=2,c=3`
    /// varies bundles of settings that belong together.
    #[arg(long = "vary", value_name = "KEY=V1,V2,...", required_unless_present_any = ["task", "collect"])]
    pub varies: Vec<String>,
    /// Start from the case's coarse resolution (a varied particle_spacing overrides it anyway).
    #[arg(long)]
    pub quick: bool,
    /// Which of the case's metrics is the error (a part of its name, as `sluice validate`
    /// prints it, e.g. "front speed"); default: the case's first metric.
    #[arg(long)]
    pub metric: Option<String>,
    #[arg(long, default_value = "out/study")]
    pub out: PathBuf,
    /// Run nothing: write DIR/study.sbatch, a Slurm job array with one task per point (submit
    /// it with `sbatch`), then build the table with `--collect DIR`.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["task", "collect"])]
    pub slurm: Option<PathBuf>,
    /// Cores per Slurm task (each task's thread budget).
    #[arg(long, default_value_t = 2, requires = "slurm")]
    pub slurm_cpus: usize,
    /// Time limit per Slurm task, [D-]HH:MM:SS.
    #[arg(long, default_value = "02:00:00", requires = "slurm")]
    pub slurm_time: String,
    /// A further #SBATCH option for the job (repeatable), e.g. --sbatch=--partition=short.
    #[arg(
        long = "sbatch",
        value_name = "OPTION",
        allow_hyphen_values = true,
        requires = "slurm"
    )]
    pub sbatch: Vec<String>,
    /// Run one point of the study in DIR (what each array task does) and write
    /// DIR/points/K.json.
    #[arg(long, value_name = "DIR", conflicts_with = "collect")]
    pub task: Option<PathBuf>,
    /// The point `--task` runs; default: $SLURM_ARRAY_TASK_ID.
    #[arg(long, value_name = "K", requires = "task")]
    pub index: Option<usize>,
    /// Build study.csv, study.md and study.png in DIR from its finished points.
    #[arg(long, value_name = "DIR")]
    pub collect: Option<PathBuf>,
}

pub fn study(args: &StudyArgs) -> i32 {
    match dispatch(args) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            2
        }
    }
}

fn dispatch(args: &StudyArgs) -> Result<(), String> {
    if let Some(dir) = &args.task {
        let spec = StudySpec::load(dir)?;
        let index = match args.index {
            Some(k) => k,
            None => {
                let v = std::env::var("SLURM_ARRAY_TASK_ID").map_err(|_| {
                    "--task needs --index K or SLURM_ARRAY_TASK_ID (set by Slurm for each array task)"
                        .to_owned()
                })?;
                v.trim()
                    .parse()
                    .map_err(|_| format!("SLURM_ARRAY_TASK_ID = `{v}` is not a point index"))?
            }
        };
        run_point(&spec, index, dir)?;
        return Ok(());
    }
    if let Some(dir) = &args.collect {
        let runs = collect(dir)?;
        eprintln!(
            "study: {} runs collected; table {}",
            runs.len(),
            dir.join("study.md").display()
        );
        return Ok(());
    }
    let case = args.case.as_deref().expect("clap requires CASE here");
    let root = std::env::current_dir().map_err(|e| e.to_string())?;
    if let Some(dir) = &args.slurm {
        let spec = StudySpec::new(
            case,
            &args.varies,
            args.metric.as_deref(),
            args.quick,
            &root,
        )?;
        let opts = SlurmOptions {
            cpus_per_task: args.slurm_cpus,
            time: args.slurm_time.clone(),
            extra: args.sbatch.clone(),
            executable: std::env::current_exe().map_err(|e| e.to_string())?,
        };
        write_job(&spec, dir, &opts)?;
        eprintln!(
            "study: {} points; submit with `sbatch {}`, then `sluice study --collect {}`",
            spec.points.len(),
            dir.join("study.sbatch").display(),
            dir.display()
        );
        return Ok(());
    }
    let runs = run_study(
        case,
        &args.varies,
        args.metric.as_deref(),
        args.quick,
        &root,
        &args.out,
    )?;
    eprintln!(
        "study: {} runs; table {}",
        runs.len(),
        args.out.join("study.md").display()
    );
    Ok(())
}
