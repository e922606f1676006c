//! The window's particle spacing: the scene's own, coarsened until a simulated second costs at
//! most a wall-time budget on this machine (measured on the first steps, not guessed), and the
//! ladder of spacings the panel offers, each with its particle count and expected cost.
//! The headless run never comes here: it always uses the scene's spacing.

use crate::scene::SceneSpec;
use crate::session::headless_app;
use crate::sim::{SimClock, SimStatus};
use std::time::{Duration, Instant};

/// Wall seconds one simulated second may cost in the window (issue 15: a 1 s dam break is
/// watched in about half a minute).
pub const WINDOW_BUDGET_S: f64 = 30.0;
/// The share of headless throughput (every core) the window keeps while drawing, measured over
/// the same simulated interval under Xvfb with llvmpipe on 2 cores: 49 % (2D), 59 % (3D block),
/// 49 % (SPHERIC box), rounded down (docs/decisions.md, README's window table). The headless
/// cost aimed for is the budget times this share, so the *window* stays within the budget.
pub const WINDOW_SHARE: f64 = 0.45;
/// Coarsening factors offered, from the scene's spacing up.
pub const COARSENING: [f64; 7] = [1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0];
/// Scenes larger than this are not measured at their own spacing (building and stepping them
/// would keep the window from opening for minutes); the measurement starts at the first rung
/// below it.
const MEASURE_LIMIT: usize = 400_000;
/// Wall time spent measuring one spacing (after one warm-up step).
const MEASURE_BUDGET: Duration = Duration::from_millis(1200);

/// One spacing the window can run at.
#[derive(Clone, Debug, PartialEq)]
pub struct Rung {
    pub dx: f64,
    pub particles: usize,
    /// Expected headless wall seconds per simulated second.
    pub cost: f64,
    /// Whether `cost` was measured at this spacing (else scaled from a measured one).
    pub measured: bool,
}

/// The window's choice and what it offers.
#[derive(Clone, Debug, PartialEq)]
pub struct WindowResolution {
    pub scene_name: String,
    pub scene_dx: f64,
    pub rungs: Vec<Rung>,
    /// Index of the rung the window opens at.
    pub chosen: usize,
}

impl WindowResolution {
    pub fn chosen_dx(&self) -> f64 {
        self.rungs[self.chosen].dx
    }

    /// "dx = 6 mm for the window; scene: 2 mm" (or that the scene's own spacing is used).
    pub fn summary(&self) -> String {
        let r = &self.rungs[self.chosen];
        if self.chosen == 0 {
            format!(
                "dx = {} (the scene's): about {:.0} s per simulated second",
                mm(self.scene_dx),
                r.cost
            )
        } else {
            format!(
                "dx = {} for the window; scene: {} (about {:.0} s per simulated second here, the scene's {:.0} s)",
                mm(r.dx),
                mm(self.scene_dx),
                r.cost,
                self.rungs[0].cost
            )
        }
    }
}

/// A length in millimetres, as the panel prints spacings.
pub fn mm(dx: f64) -> String {
    let v = format!("{:.3}", dx * 1000.0);
    format!("{} mm", v.trim_end_matches('0').trim_end_matches('.'))
}

/// `scene` at spacing `dx`.
pub fn at_spacing(scene: &SceneSpec, dx: f64) -> SceneSpec {
    let mut s = scene.clone();
    s.particle_spacing = dx;
    s
}

/// Particles the scene builds.
pub fn particle_count(scene: &SceneSpec) -> usize {
    crate::session::for_dimension(scene.dimension)
        .unwrap_or_else(|e| panic!("{e}"))
        .count_particles(scene)
}

/// Headless wall seconds per simulated second of `scene`, from its first steps: one warm-up
/// step, then steps until `MEASURE_BUDGET` has passed (at least two). None if the run stops
/// (finished or failed) before two steps.
pub fn measure_cost(scene: &SceneSpec, threads: Option<usize>) -> Option<f64> {
    let mut app = warmed_up_app(scene, threads);
    let (t0, w0) = (sim_time(&app), Instant::now());
    let mut steps = 0;
    while running(&app) && (steps < 2 || w0.elapsed() < MEASURE_BUDGET) {
        app.update();
        steps += 1;
    }
    let sim = sim_time(&app) - t0;
    (steps >= 2 && sim > 0.0).then(|| w0.elapsed().as_secs_f64() / sim)
}

/// Headless wall seconds per simulated second of `scene` over the simulated interval
/// [`from`, `to`] (run from t = 0, timed from `from`): the reference a window run over the same
/// interval is compared with. The first steps of a dam break, at rest, are its cheapest (the
/// time step shrinks as the flow speeds up), so `measure_cost` alone would flatter the headless
/// run. None if the run stops before `to`.
pub fn measure_cost_between(
    scene: &SceneSpec,
    threads: Option<usize>,
    from: f64,
    to: f64,
) -> Option<f64> {
    let mut app = warmed_up_app(scene, threads);
    while running(&app) && sim_time(&app) < from {
        app.update();
    }
    let (t0, w0) = (sim_time(&app), Instant::now());
    while running(&app) && sim_time(&app) < to {
        app.update();
    }
    let sim = sim_time(&app) - t0;
    (sim_time(&app) >= to && sim > 0.0).then(|| w0.elapsed().as_secs_f64() / sim)
}

/// `scene`'s headless app, its startup systems and first advection step run. As the sandbox
/// runs it: systems on this thread, so the rayon pool measured is the caller's
/// (`ThreadPool::install`).
fn warmed_up_app(scene: &SceneSpec, threads: Option<usize>) -> bevy::prelude::App {
    let mut app = headless_app(scene.clone(), threads);
    crate::sim::app::ready(&mut app);
    crate::sim::app::run_schedules_on_this_thread(&mut app);
    for _ in 0..10 {
        app.update();
        if sim_time(&app) > 0.0 || !running(&app) {
            break;
        }
    }
    app
}

fn sim_time(app: &bevy::prelude::App) -> f64 {
    app.world().resource::<SimClock>().time
}

fn running(app: &bevy::prelude::App) -> bool {
    *app.world().resource::<SimStatus>() == SimStatus::Running
}

/// Picks the window's spacing for `scene`: the finest rung whose cost fits
/// `WINDOW_BUDGET_S · WINDOW_SHARE`, where a rung's cost is measured or, until it is, scaled by
/// particles × steps (cost ∝ N/dx, as Δt ∝ h) from the nearest measured rung. The pick is always
/// measured before it is taken: if it does not fit, the costs are rescaled from it and the pick
/// repeated (at most `MAX_MEASUREMENTS` measurements; small cases scale worse than N/dx, as
/// fixed per-step costs do not shrink with N).
pub fn choose(scene: &SceneSpec, threads: Option<usize>) -> WindowResolution {
    let target = WINDOW_BUDGET_S * WINDOW_SHARE;
    let mut rungs: Vec<Rung> = COARSENING
        .iter()
        .map(|f| {
            let dx = scene.particle_spacing * f;
            Rung {
                dx,
                particles: particle_count(&at_spacing(scene, dx)),
                cost: f64::NAN,
                measured: false,
            }
        })
        .collect();
    let last = rungs.len() - 1;
    let mut next = rungs
        .iter()
        .position(|r| r.particles <= MEASURE_LIMIT)
        .unwrap_or(last);
    let mut chosen = last;
    for _ in 0..MAX_MEASUREMENTS {
        match measure_cost(&at_spacing(scene, rungs[next].dx), threads) {
            Some(c) => {
                rungs[next].cost = c;
                rungs[next].measured = true;
                rescale(&mut rungs);
            }
            // A run that stops in its first steps has no cost to show; take the coarsest.
            None => break,
        }
        chosen = rungs.iter().position(|r| r.cost <= target).unwrap_or(last);
        if rungs[chosen].measured {
            break;
        }
        next = chosen;
    }
    WindowResolution {
        scene_name: scene.name.clone(),
        scene_dx: scene.particle_spacing,
        rungs,
        chosen,
    }
}

/// Measurements `choose` may take (each costs `MEASURE_BUDGET` plus building the case).
const MAX_MEASUREMENTS: usize = 4;

/// Fills every unmeasured rung's cost from the nearest measured rung: cost ∝ N / dx.
fn rescale(rungs: &mut [Rung]) {
    let measured: Vec<usize> = (0..rungs.len()).filter(|&k| rungs[k].measured).collect();
    for i in 0..rungs.len() {
        if rungs[i].measured {
            continue;
        }
        let Some(&k) = measured.iter().min_by_key(|&&k| k.abs_diff(i)) else {
            continue;
        };
        let (n, dx, c) = (rungs[k].particles as f64, rungs[k].dx, rungs[k].cost);
        rungs[i].cost = c * (rungs[i].particles as f64 / n) * (dx / rungs[i].dx);
    }
}

#[cfg(test)]
mod tests {
    //! Contract: the scaling fills unmeasured rungs by N/dx from the nearest measured one and
    //! keeps measured costs; spacings print as the panel shows them.
    use super::*;

    #[test]
    fn costs_scale_by_particles_over_spacing() {
        let mut rungs = vec![
            Rung {
                dx: 0.002,
                particles: 40_000,
                cost: f64::NAN,
                measured: false,
            },
            Rung {
                dx: 0.004,
                particles: 10_000,
                cost: 10.0,
                measured: true,
            },
            Rung {
                dx: 0.008,
                particles: 2_500,
                cost: f64::NAN,
                measured: false,
            },
        ];
        rescale(&mut rungs);
        assert!((rungs[0].cost - 80.0).abs() < 1e-9);
        assert!((rungs[1].cost - 10.0).abs() < 1e-9);
        assert!((rungs[2].cost - 1.25).abs() < 1e-9);
        assert_eq!(mm(0.002), "2 mm");
        assert_eq!(mm(0.0025), "2.5 mm");
    }
}
