//! The `sluice` binary.

use clap::Parser;
use sluice::cli::{
    Cli, Command, DEFAULT_SCENE, accuracy, bench, render, run, seed, study, validate,
};

fn main() {
    let cli = Cli::parse();
    let code = match cli.command {
        Some(Command::Run(args)) => run::run(&args),
        Some(Command::Bench(args)) => match &args.ranks {
            // Strong scaling across ranks (it reuses the bench's cases).
            Some(ranks) => sluice::cli::scaling::bench_scaling(&args, ranks),
            None if args.baseline.is_some() => sluice::cli::bench_baseline::bench_baseline(
                args.baseline.as_deref().expect("checked"),
                args.case.as_deref(),
                args.steps,
                args.rounds.max(1),
                args.threads,
            ),
            None if args.effects => {
                sluice::cli::bench_effects::bench_effects(args.steps, args.rounds.max(1), args.threads)
            }
            None => bench::bench(&args),
        },
        Some(Command::Validate(args)) => validate::validate(&args),
        Some(Command::Study(args)) => study::study(&args),
        Some(Command::Accuracy(args)) => accuracy::accuracy(&args),
        Some(Command::Render(args)) => render::render(&args),
        Some(Command::Seed(args)) => seed::seed(&args),
        None => {
            // No arguments: the default scene in the window (headless in a build without one,
            // where, like `run`, it refuses to overwrite earlier results without --force).
            let args = run::RunArgs {
                scene: Some(DEFAULT_SCENE.into()),
                checkpoint_every: None,
                resume: None,
                headless: false,
                frames: None,
                screenshot: None,
                scene_spacing: false,
                until: None,
                out: None,
                overrides: vec![],
                format: None,
                threads: None,
                device: None,
                force: false,
                quiet: false,
            };
            run::run(&args)
        }
    };
    std::process::exit(code);
}
