//! A split run inside one process: one thread per rank, each with its own app on an
//! in-process [`Loopback`] rank — how the tests and `sluice bench --ranks` run the same
//! decomposition MPI does.

use super::halo::Ranks;
use super::loopback::Loopback;
use crate::scene::SceneSpec;
use crate::session::headless_app_across;
use crate::sim::app::ready;
use bevy::prelude::*;
use std::sync::Arc;

/// Runs `drive(&mut app)` on each of `ranks` apps of `scene`, one thread each; returns the
/// results by rank (each app runs its schedules on its own thread, see `headless_app_across`).
/// With `threads_per_rank` each rank's pair loops run in a rayon pool of their own that size
/// (as an MPI process has its own cores); without, all ranks share the global pool.
pub fn across_threads<T: Send>(
    scene: &SceneSpec,
    ranks: usize,
    threads_per_rank: Option<usize>,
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
                    let run = move || {
                        let mut app = headless_app_across(scene, None, Some(Ranks(Arc::new(comm))));
                        ready(&mut app);
                        drive(&mut app)
                    };
                    match threads_per_rank {
                        Some(k) => rayon::ThreadPoolBuilder::new()
                            .num_threads(k.max(1))
                            .build()
                            .expect("a rank's thread pool")
                            .install(run),
                        None => run(),
                    }
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    })
}
