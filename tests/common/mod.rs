//! Helpers shared by the integration tests: load a shipped scene, run it headless.
#![allow(dead_code)]

use bevy::ecs::schedule::{ScheduleLabel, Schedules};
use bevy::prelude::*;
use sluice::scene::{SceneSpec, load_scene};
use sluice::session::headless_app;
use sluice::sim::probes::{Probe, ProbeSeries};
use sluice::sim::{SimStatus, run_headless};
use std::path::Path;

/// Loads `scenes/<name>` with overrides; panics with the scene error (tests only).
pub fn scene(name: &str, overrides: &[&str]) -> SceneSpec {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name);
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    load_scene(&path, &overrides).unwrap_or_else(|e| panic!("{e}"))
}

/// The rows the probe called `name` sampled in `app`; panics if there is no such probe.
pub fn probe_rows(app: &mut App, name: &str) -> Vec<Vec<f64>> {
    let world = app.world_mut();
    let mut q = world.query::<(&Probe, &ProbeSeries)>();
    q.iter(world)
        .find(|(p, _)| p.spec.name() == name)
        .map(|(_, s)| s.rows.clone())
        .unwrap_or_else(|| panic!("no probe {name}"))
}

/// Runs `scene` headless to `until` (or its end), calling `each` after every advection step;
/// panics if the run fails.
pub fn run(scene: SceneSpec, until: Option<f64>, each: impl FnMut(&mut App)) -> App {
    let mut app = headless_app(scene, None);
    let status = run_headless(&mut app, until, each);
    if let SimStatus::Failed(msg) = status {
        panic!("run failed: {msg}");
    }
    app
}

/// Paths of every shipped scene (`scenes/*.ron` and the benchmark scene).
pub fn shipped_scene_paths() -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    files.push(dir.join("bench/dambreak_val2d.ron"));
    files.retain(|f| f.extension().is_some_and(|e| e == "ron"));
    files.sort();
    files
}

/// Names of every system in FixedUpdate and the acoustic sub-step schedule.
pub fn system_names(app: &App) -> Vec<String> {
    let schedules = app.world().resource::<Schedules>();
    let mut names = Vec::new();
    for label in [FixedUpdate.intern(), sluice::sim::AcousticSchedule.intern()] {
        let schedule = schedules.get(label).expect("schedule exists");
        for (_, system) in schedule.systems().expect("schedule ran") {
            names.push(system.name().as_string());
        }
    }
    names
}
