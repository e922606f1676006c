//! Driving a headless app (built by `session::headless_app`): readiness, the run loop, the
//! shared thread budget.

use super::state::{SimClock, SimStatus};
use bevy::app::PluginsState;
use bevy::prelude::*;

/// The thread budget shared by rayon (the core's loops) and bevy's task pools: as asked, else
/// what a Slurm task was allocated (`SLURM_CPUS_PER_TASK`), else this process's share of the
/// machine's cores among the MPI processes launched on it, else every core this process may use.
pub fn thread_budget(threads: Option<usize>) -> usize {
    let slurm = || {
        std::env::var("SLURM_CPUS_PER_TASK")
            .ok()
            .and_then(|s| s.trim().parse::<usize>().ok())
    };
    // Several MPI processes on one machine share its cores.
    let mpi_share = || {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        crate::parallel::launch::local_size().map(|k| (cores / k.max(1)).max(1))
    };
    let n = threads
        .or_else(slurm)
        .or_else(mpi_share)
        .unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)
        })
        .max(1);
    // The global rayon pool can be set once per process; later calls keep the first budget.
    let _ = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build_global();
    n
}

/// Runs every schedule of `app` on the calling thread, in its fixed order. For an app driven
/// from its own thread next to another app (the window's sandbox): bevy's task pools are shared
/// with the window, whose render work holds them; and the core's rayon loops then run in
/// whatever pool the calling thread is in (`ThreadPool::install`), not the global one.
pub fn run_schedules_on_this_thread(app: &mut App) {
    let mut schedules = app
        .world_mut()
        .resource_mut::<bevy::ecs::schedule::Schedules>();
    for (_, schedule) in schedules.iter_mut() {
        schedule.set_executor(bevy::ecs::schedule::SingleThreadedExecutor::new());
    }
}

/// Finishes plugin set-up once (idempotent); `run_headless` calls it, tests that call
/// `App::update` themselves may too.
pub fn ready(app: &mut App) {
    if app.plugins_state() == PluginsState::Ready {
        app.finish();
        app.cleanup();
    }
}

/// Runs until the scene's end (or `until`, if earlier) or a failure; calls `on_step` after each
/// advection step. Returns the final status.
pub fn run_headless(
    app: &mut App,
    until: Option<f64>,
    mut on_step: impl FnMut(&mut App),
) -> SimStatus {
    if let Some(t) = until {
        let mut clock = app.world_mut().resource_mut::<SimClock>();
        clock.end_time = clock.end_time.min(t);
    }
    ready(app);
    loop {
        app.update();
        on_step(app);
        let status = app.world().resource::<SimStatus>().clone();
        if status != SimStatus::Running {
            return status;
        }
    }
}
