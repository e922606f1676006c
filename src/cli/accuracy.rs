//! `sluice accuracy [--quick] --out DIR`: writes DIR/accuracy.md and its figures (every validation
//! case and the error-against-time studies) in one run.

use crate::validation::accuracy::write_accuracy;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct AccuracyArgs {
    /// Coarse resolutions and fewer study levels (minutes instead of the better part of an hour).
    #[arg(long)]
    pub quick: bool,
    /// Directory that receives accuracy.md and accuracy/ (figures, tables, the validation report).
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

pub fn accuracy(args: &AccuracyArgs) -> i32 {
    let root = std::env::current_dir().unwrap_or_default();
    match write_accuracy(&root, &args.out, args.quick) {
        Ok(()) => {
            eprintln!("accuracy: {}", args.out.join("accuracy.md").display());
            0
        }
        Err(e) => {
            eprintln!("error: {e}");
            2
        }
    }
}
