//! `sluice bench --effects`: what each optional effect costs, measured on one case by adding it
//! alone to the least that case needs, the configurations run in alternation so that the
//! machine's drift falls on all of them alike. "A scene pays only for the physics it names",
//! shown: the table is the time per advection step each effect adds.

use super::bench::{Length, case_scene};
use crate::session::headless_app;
use crate::sim::SimClock;
use std::time::Instant;

/// One configuration: a label, what it adds to, and its overrides of the case's scene.
struct Config {
    label: &'static str,
    /// The configuration it is compared against (its label).
    against: &'static str,
    overrides: &'static [&'static str],
}

/// The liquid case: the seed paper's 2D dam break at its own dx = 2 mm (25 k particles), with
/// `Gravity` alone as the base (a dam break needs nothing else) and the paper's scheme.
const LIQUID_SCENE: &str = "scenes/dam_break_obstacle_2d.ron";
const LIQUID: &[Config] = &[
    Config { label: "Gravity (base)", against: "", overrides: &[r#"effects=["Gravity"]"#] },
    Config { label: "+ Viscosity", against: "Gravity (base)", overrides: &[r#"effects=["Gravity","Viscosity"]"#] },
    Config { label: "+ KernelCorrection", against: "Gravity (base)", overrides: &[r#"effects=["Gravity","KernelCorrection"]"#] },
    Config { label: "+ DensityReinitialisation", against: "Gravity (base)", overrides: &[r#"effects=["Gravity","DensityReinitialisation"]"#] },
    Config { label: "+ PressureFloor", against: "Gravity (base)", overrides: &[r#"effects=["Gravity","PressureFloor"]"#] },
    Config { label: "+ ParticleShifting", against: "Gravity (base)", overrides: &[r#"effects=["Gravity","ParticleShifting"]"#] },
    Config {
        label: "+ ObstacleMotion (the obstacle at rest)",
        against: "Gravity (base)",
        overrides: &[r#"effects=["Gravity","ObstacleMotion"]"#, r#"obstacles.0.motion={"Velocity":[0.0,0.0]}"#],
    },
    Config { label: "+ Viscosity + Turbulence", against: "+ Viscosity", overrides: &[r#"effects=["Gravity","Viscosity","Turbulence"]"#] },
    Config { label: "+ Air", against: "Gravity (base)", overrides: &[r#"effects=["Gravity","Air"]"#] },
];

/// The gas case: Sod's tube at its finest validated spacing (3,200 particles), the energy
/// equation with each way of setting the density.
const GAS_SCENE: &str = "scenes/sod_shock_tube_1d.ron";
const GAS: &[Config] = &[
    Config {
        label: "EnergyEquation + DensityReinitialisation (base)",
        against: "",
        overrides: &[r#"effects=["EnergyEquation","DensityReinitialisation"]"#, "particle_spacing=0.0003125"],
    },
    Config {
        label: "EnergyEquation + AdaptiveSmoothingLength",
        against: "EnergyEquation + DensityReinitialisation (base)",
        overrides: &[r#"effects=["EnergyEquation","AdaptiveSmoothingLength"]"#, "particle_spacing=0.0003125"],
    },
];

/// Per-configuration samples of wall seconds per advection step.
struct Measured {
    particles: usize,
    substeps_per_step: f64,
    per_step: Vec<f64>,
}

fn fastest(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

/// Runs `steps` advection steps of each configuration, `rounds` times in turn, and prints
/// the table (markdown). Returns the exit code.
pub fn bench_effects(steps: u64, rounds: usize, threads: Option<usize>) -> i32 {
    println!(
        "What each effect adds per advection step: `sluice bench --effects` ({steps} advection steps after 3 warm-up steps, {rounds} rounds in alternation, the fastest round of each; {} threads).\n",
        threads.map_or("all".into(), |t| t.to_string())
    );
    for (scene, configs, title) in [
        (LIQUID_SCENE, LIQUID, "the seed's 2D dam break at dx = 2 mm, the paper's scheme"),
        (GAS_SCENE, GAS, "Sod's shock tube at dx = 0.3125 mm (gas-only effects)"),
    ] {
        let mut measured: Vec<Measured> = configs
            .iter()
            .map(|_| Measured { particles: 0, substeps_per_step: 0.0, per_step: vec![] })
            .collect();
        for round in 0..rounds {
            for (k, c) in configs.iter().enumerate() {
                let overrides: Vec<String> = c.overrides.iter().map(|s| s.to_string()).collect();
                let s = match case_scene(scene, &overrides, Length::Steps) {
                    Ok(s) => s,
                    Err(e) => {
                        eprintln!("error: {}: {e}", c.label);
                        return 2;
                    }
                };
                let mut app = headless_app(s, threads);
                crate::sim::app::ready(&mut app);
                for _ in 0..3 {
                    app.update();
                }
                let c0 = app.world().resource::<SimClock>().clone();
                let start = Instant::now();
                for _ in 0..steps {
                    app.update();
                }
                let wall = start.elapsed().as_secs_f64();
                let c1 = app.world().resource::<SimClock>();
                let m = &mut measured[k];
                m.per_step.push(wall / steps as f64);
                m.substeps_per_step =
                    (c1.acoustic_steps - c0.acoustic_steps) as f64 / (c1.advection_steps - c0.advection_steps).max(1) as f64;
                m.particles = crate::session::sim(app.world()).particles(app.world());
                eprintln!("bench --effects: round {}/{rounds}: {}: {:.2} ms per step", round + 1, c.label, 1e3 * wall / steps as f64);
            }
        }
        println!(
            "On {title}:\n\n| effects | particles | sub-steps per step | ms per advection step, fastest round | adds | the rounds, ms | against |\n|---|---|---|---|---|---|---|"
        );
        for (k, c) in configs.iter().enumerate() {
            let m = &measured[k];
            // The fastest round: this machine's noise only ever slows a run down, so the
            // minimum is the estimate of what the work itself costs.
            let t = fastest(&m.per_step);
            let added = configs.iter().position(|o| o.label == c.against).map(|j| {
                let base = fastest(&measured[j].per_step);
                format!("{:+.2} ms ({:+.0} %)", 1e3 * (t - base), 100.0 * (t / base - 1.0))
            });
            let (lo, hi) = m.per_step.iter().fold((f64::MAX, f64::MIN), |a, &d| (a.0.min(d), a.1.max(d)));
            println!(
                "| {} | {} | {:.1} | {:.2} | {} | {:.1}–{:.1} | {} |",
                c.label,
                m.particles,
                m.substeps_per_step,
                1e3 * t,
                added.unwrap_or_else(|| "—".into()),
                1e3 * lo,
                1e3 * hi,
                if c.against.is_empty() { "—" } else { c.against }
            );
        }
        println!();
    }
    0
}

#[cfg(test)]
mod tests {
    //! Contract: every configuration's scene loads, and each differs from the one it is
    //! compared against by the effect its label names and nothing else. Broken once: `+ Viscosity`
    //! naming KernelCorrection too failed here ("adds [Viscosity, KernelCorrection]").
    use super::*;
    use crate::scene::Effect;

    #[test]
    fn every_configuration_adds_one_effect_to_its_reference() {
        for (scene, configs) in [(LIQUID_SCENE, LIQUID), (GAS_SCENE, GAS)] {
            let load = |c: &Config| {
                let o: Vec<String> = c.overrides.iter().map(|s| s.to_string()).collect();
                case_scene(scene, &o, Length::Steps).unwrap_or_else(|e| panic!("{}: {e}", c.label))
            };
            for c in configs.iter().filter(|c| !c.against.is_empty()) {
                let reference = configs.iter().find(|o| o.label == c.against).expect("its reference");
                let (a, b) = (load(c), load(reference));
                let added: Vec<Effect> = a.effects.iter().filter(|e| !b.effects.contains(e)).copied().collect();
                let removed: Vec<Effect> = b.effects.iter().filter(|e| !a.effects.contains(e)).copied().collect();
                let named = |e: &Effect| c.label.contains(&format!("{e:?}"));
                assert!(added.iter().all(named) && !added.is_empty(), "{}: adds {added:?}", c.label);
                assert!(removed.iter().all(|e| reference.label.contains(&format!("{e:?}"))), "{}: removes {removed:?}", c.label);
            }
        }
    }
}
