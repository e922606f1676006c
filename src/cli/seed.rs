//! `sluice seed [--quick] --out DIR`: writes DIR/seed.md — the seed paper's equations with their
//! code and tests, its two cases, snapshots of the paper's scheme beside classic WCSPH, and the
//! paper's claim measured (`validation::seed`).

use crate::validation::seed::write_seed_report;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct SeedArgs {
    /// Coarse resolutions and short runs (about a minute instead of about an hour).
    #[arg(long)]
    pub quick: bool,
    /// Directory that receives seed.md and seed/ (snapshots, claim.csv).
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Where the runs' own directories go (frames of the snapshot runs).
    #[arg(long, default_value = "out/seed_runs")]
    pub work: PathBuf,
    /// Only these schemes (keys: paper, muscl, limiter, classic_0.02, classic_0.1), e.g. to
    /// measure a new one without rerunning the rest; the page then shows only them.
    #[arg(long, value_delimiter = ',')]
    pub schemes: Vec<String>,
}

pub fn seed(args: &SeedArgs) -> i32 {
    let root = std::env::current_dir().unwrap_or_default();
    if let Some(bad) = args
        .schemes
        .iter()
        .find(|k| !crate::validation::seed::VARIANTS.iter().any(|v| v.key == k.as_str()))
    {
        eprintln!("error: --schemes: no scheme `{bad}` (paper, muscl, limiter, classic_0.02, classic_0.1)");
        return 2;
    }
    match write_seed_report(&root, &args.out, &args.work, args.quick, &args.schemes) {
        Ok(()) => {
            eprintln!("seed: {}", args.out.join("seed.md").display());
            0
        }
        Err(e) => {
            eprintln!("error: {e}");
            2
        }
    }
}
