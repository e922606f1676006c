//! The validation cases: each runs a shipped scene headless, compares with its reference in the
//! reference's own non-dimensional units, and states its metrics and tolerances.

mod buchner;
mod hydrostatic;
mod lobovsky;
mod martin_moyce;
pub mod series;
pub mod shock_tube;
mod spheric;
mod taylor_green;
mod wall_noise;

pub(crate) use super::{CaseResult, Curve, Metric, NetCount};
use crate::scene::{SceneSpec, load_scene};
use crate::session::headless_app;
use crate::sim::{SimStatus, run_headless};
pub(crate) use bevy::prelude::*;
use std::path::Path;
use std::time::Instant;

/// Case names, in report order.
pub const CASES: [&str; 10] = [
    "martin_moyce",
    "buchner",
    "lobovsky",
    "lobovsky_3d",
    "spheric",
    "sod",
    "hydrostatic",
    "taylor_green",
    "wall_noise",
    "toro_1",
];

/// How a case is run: coarse or full resolution, the project root, and extra scene overrides
/// (a study's `--vary` values; they win over the case's own resolution).
#[derive(Clone, Copy)]
pub struct Setup<'a> {
    pub quick: bool,
    pub root: &'a Path,
    pub overrides: &'a [String],
}

pub(super) fn scene(setup: &Setup, file: &str, own: &[String]) -> Result<SceneSpec, String> {
    let all: Vec<String> = own.iter().chain(setup.overrides).cloned().collect();
    load_scene(&setup.root.join("scenes").join(file), &all).map_err(|e| e.to_string())
}

/// A wall-load probe (the wall's pressure force per face area, what a flush transducer reads;
/// or its `part`) on a face of one particle spacing: the sources give no sensor size.
pub(super) fn wall_load_probe(
    name: String,
    at: Vec<f64>,
    normal: Vec<f64>,
    part: crate::core::wall_force::LoadPart,
) -> crate::scene::ProbeSpec {
    crate::scene::ProbeSpec::WallLoad {
        name,
        at,
        normal,
        size: None,
        part,
        reference: None,
    }
}

/// How the error of a run that blew up starts (a study records such runs instead of stopping).
pub const SIMULATION_FAILED: &str = "simulation failed: ";

/// Runs `scene` to `until`; the app and the wall time.
pub(super) fn run(scene: SceneSpec, until: Option<f64>) -> Result<(App, f64), String> {
    let t0 = Instant::now();
    let mut app = headless_app(scene, None);
    match run_headless(&mut app, until, |_| {}) {
        SimStatus::Failed(m) => Err(format!("{SIMULATION_FAILED}{m}")),
        _ => Ok((app, t0.elapsed().as_secs_f64())),
    }
}

/// Runs `scene` to `until` or until its guard stops it; the app, the wall time and why it
/// stopped early, if it did.
pub(super) fn run_to_the_end_or_failure(
    scene: SceneSpec,
    until: Option<f64>,
) -> (App, f64, Option<String>) {
    let t0 = Instant::now();
    let mut app = headless_app(scene, None);
    let failed = match run_headless(&mut app, until, |_| {}) {
        SimStatus::Failed(m) => Some(m),
        _ => None,
    };
    (app, t0.elapsed().as_secs_f64(), failed)
}

pub(super) fn particles(app: &App) -> usize {
    crate::session::sim(app.world()).particles(app.world())
}

pub(super) fn net(app: &App) -> super::NetCount {
    super::NetCount::of(app.world().resource::<crate::sim::SimClock>())
}

pub(super) fn steps(app: &App) -> u64 {
    app.world()
        .resource::<crate::sim::SimClock>()
        .advection_steps
}

/// Runs the case `id`, or, if its simulation fails (the guard stops it), a result with one failing
/// metric that says why: a report of eight cases keeps the seven that ran (an unknown id is
/// still an error).
pub fn run_case_or_failure(id: &str, setup: &Setup) -> Result<CaseResult, String> {
    let Some(&known) = CASES.iter().find(|c| **c == id) else {
        return run_case(id, setup);
    };
    run_case(id, setup).or_else(|e| {
        Ok(CaseResult {
            id: known,
            title: format!("`{known}` did not complete"),
            reference: "—".into(),
            x_label: String::new(),
            y_label: String::new(),
            curves: vec![],
            metrics: vec![Metric {
                name: format!("run completed ({e})"),
                value: f64::NAN,
                tolerance: 0.0,
                unit: "",
                reason: "a case whose run fails has no metrics; the report keeps the rest",
            }],
            particles: 0,
            dx: f64::NAN,
            wall_s: f64::NAN,
            steps: 0,
            net: Default::default(),
        })
    })
}

/// The cases that run a shipped dam break: issue 13 holds each to at most one put-back per 10⁵
/// fluid particle-steps, so their results carry that bound as a metric (`net_metric`).
pub const DAM_BREAKS: [&str; 6] = [
    "martin_moyce",
    "buchner",
    "lobovsky",
    "lobovsky_3d",
    "spheric",
    "wall_noise",
];

/// The put-back net's count over the whole run as a metric held to issue 13's bound.
pub fn net_metric(net: NetCount) -> Metric {
    Metric {
        name: "wall put-backs per 10⁵ fluid particle-steps, whole run".into(),
        value: net.per_1e5(),
        tolerance: super::MAX_PUT_BACKS_PER_1E5,
        unit: "",
        reason: "the walls' pressure, not the safety net behind it, keeps the water out: the net \
                 acts only on a particle more than 0.1 dx past a face (PUT_BACK_DEPTH, a fifth of \
                 the way to a one-dx plate's middle), and issue 13 lets a shipped dam break need \
                 it at most once per 10⁵ fluid particle-steps",
    }
}

/// Runs the case `id`; `setup.root` is the project directory (scenes/, tests/data/, assets/).
pub fn run_case(id: &str, setup: &Setup) -> Result<CaseResult, String> {
    let mut result = run_case_alone(id, setup)?;
    if DAM_BREAKS.contains(&id) {
        result.metrics.push(net_metric(result.net));
    }
    Ok(result)
}

/// The case's own metrics, without the shared ones `run_case` adds.
fn run_case_alone(id: &str, setup: &Setup) -> Result<CaseResult, String> {
    match id {
        "martin_moyce" => martin_moyce::martin_moyce(setup),
        "buchner" => buchner::buchner(setup),
        "lobovsky" => lobovsky::lobovsky(setup, lobovsky::Tank::two_d()),
        "lobovsky_3d" => lobovsky::lobovsky(setup, lobovsky::Tank::three_d()),
        "spheric" => spheric::spheric(setup),
        "sod" => shock_tube::shock_tube(setup, shock_tube::ShockTube::sod()),
        "toro_1" => shock_tube::shock_tube(setup, shock_tube::ShockTube::toro_1()),
        "hydrostatic" => hydrostatic::hydrostatic(setup),
        "taylor_green" => taylor_green::taylor_green(setup),
        "wall_noise" => wall_noise::wall_noise(setup),
        _ => Err(format!("unknown case `{id}`; cases: {}", CASES.join(", "))),
    }
}
