//! The `sluice` command line: `run`, `bench`, `validate`, `study`, `accuracy`, `render`, `seed`.

pub mod accuracy;
pub mod bench;
pub mod bench_baseline;
mod bench_cases;
pub mod bench_effects;
pub mod scaling;
pub mod render;
pub mod run;
pub mod seed;
pub mod study;
pub mod validate;

use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "sluice",
    version,
    about = "Riemann-SPH sandbox for free-surface flow"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run a scene: headless, writing frames, probe CSVs and summary.json to --out.
    Run(run::RunArgs),
    /// Fixed benchmark cases: throughput, time to solution and stage shares.
    Bench(bench::BenchArgs),
    /// Validation against experiments and exact solutions: report.md, CSVs and PNG plots.
    Validate(validate::ValidateArgs),
    /// Error against wall time over the cross product of scene variations (Pareto front, orders).
    Study(study::StudyArgs),
    /// Generate docs/accuracy.md: every validation case and the error-against-time studies.
    Accuracy(accuracy::AccuracyArgs),
    /// Draw a finished run's frames as PNG snapshots (pressure, speed or density, colour bar,
    /// time and scale; 3D as a view and a mid-span slice).
    Render(render::RenderArgs),
    /// Generate docs/seed.md: the seed paper's equations, cases, snapshots and claim, measured.
    Seed(seed::SeedArgs),
}

/// The scene a bare `sluice` runs.
pub const DEFAULT_SCENE: &str = "scenes/dam_break_obstacle_2d.ron";

pub fn default_out_dir(scene: &std::path::Path) -> PathBuf {
    PathBuf::from("out").join(scene.file_stem().unwrap_or_default())
}
