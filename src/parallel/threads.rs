//! A split run inside one process: one thread per rank, each with its own app on an
//! in-process [`Loopback`] rank — how the tests (and `--ranks` without mpirun) run the same
//! decomposition MPI does.

use super::halo::Ranks;
use super::loopback::Loopback;
use crate::scene::SceneSpec;
use crate::session::headless_app_across;
use crate::sim::app::{ready, run_schedules_on_this_thread};
use bevy::prelude::*;
use std::sync::Arc;

/// Runs `drive(&mut app)` on each of `ranks` apps of `scene`, one thread each; returns the
/// results by rank. Each app runs its schedules on its own thread: a rank waiting at an
/// exchange must not hold a task-pool thread another rank needs to reach it.
pub fn across_threads<T: Send>(
    scene: &SceneSpec,
    ranks: usize,
    drive: impl Fn(&mut App) -> T + Sync,
) -> Vec<T> {
    let group = Loopback::group(ranks);
    std::thread::scope(|s| {
        let handles: Vec<_> = group
            .into_iter()
            .map(|comm| {
                let scene = scene.clone();
                let drive = &drive;
                s.spawn(move || {
                    let mut app = headless_app_across(scene, None, Some(Ranks(Arc::new(comm))));
                    run_schedules_on_this_thread(&mut app);
                    ready(&mut app);
                    drive(&mut app)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    })
}
