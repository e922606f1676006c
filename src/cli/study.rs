//! `sluice study CASE --vary key=v1,v2,... [--vary ...] --out DIR`: error against wall time over
//! the cross product of variations, with the Pareto front and convergence orders.

use crate::validation::study::run_study;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct StudyArgs {
    /// Validation case whose error metric is studied (the names `sluice validate` lists).
    pub case: String,
    /// A scene field and its values, e.g. particle_spacing=0.05,0.025,0.0125 (repeatable; JSON
    /// values may contain commas: scheme={"Classic":{"alpha":0.02}},Riemann). `with=a=1&b=2,c=3`
    /// varies bundles of settings that belong together.
    #[arg(long = "vary", value_name = "KEY=V1,V2,...", required = true)]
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
}

pub fn study(args: &StudyArgs) -> i32 {
    let root = std::env::current_dir().unwrap_or_default();
    match run_study(
        &args.case,
        &args.varies,
        args.metric.as_deref(),
        args.quick,
        &root,
        &args.out,
    ) {
        Ok(runs) => {
            eprintln!(
                "study: {} runs; table {}",
                runs.len(),
                args.out.join("study.md").display()
            );
            0
        }
        Err(e) => {
            eprintln!("error: {e}");
            2
        }
    }
}
