//! Scenes reload when edited: the open scene file is polled (a few times a second, no platform
//! watcher needed); a change that parses restarts the simulation with it, one that does not keeps
//! the old scene running and holds the error (file, line, column, message) for the panel.

use super::commands::SandboxCommand;
use crate::scene::load_scene;
use bevy::prelude::*;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

const POLL: Duration = Duration::from_millis(200);

/// The scene file being watched and the last load error.
#[derive(Resource)]
pub struct SceneWatch {
    pub path: Option<PathBuf>,
    stamp: Option<(SystemTime, u64)>,
    last_poll: Instant,
    /// Why the file on disk is not running (None when it is).
    pub error: Option<String>,
}

fn stamp(path: &Path) -> Option<(SystemTime, u64)> {
    let m = std::fs::metadata(path).ok()?;
    Some((m.modified().ok()?, m.len()))
}

impl SceneWatch {
    pub fn new(path: Option<PathBuf>) -> Self {
        let stamp = path.as_deref().and_then(stamp);
        SceneWatch {
            path,
            stamp,
            last_poll: Instant::now(),
            error: None,
        }
    }

    /// Watch another file (the scene picker opened it).
    pub fn switch_to(&mut self, path: PathBuf) {
        *self = SceneWatch::new(Some(path));
    }

    /// Loads the file if it changed since the last look; Some(command) when it should run.
    pub fn poll(&mut self) -> Option<SandboxCommand> {
        let path = self.path.clone()?;
        let now = stamp(&path);
        if now.is_none() || now == self.stamp {
            return None;
        }
        self.stamp = now;
        match load_scene(&path, &[]) {
            Ok(scene) => {
                self.error = None;
                Some(SandboxCommand::Load {
                    scene: Box::new(scene),
                    path: Some(path),
                })
            }
            Err(e) => {
                self.error = Some(e.to_string());
                None
            }
        }
    }
}

pub fn watch_scene_file(mut watch: ResMut<SceneWatch>, mut out: MessageWriter<SandboxCommand>) {
    if watch.last_poll.elapsed() < POLL {
        return;
    }
    watch.last_poll = Instant::now();
    if let Some(cmd) = watch.poll() {
        out.write(cmd);
    }
}

/// The scenes a picker offers: `*.ron` under `dir`, sub-folders included, sorted.
pub fn list_scenes(dir: &Path) -> Vec<PathBuf> {
    let mut out = vec![];
    let mut stack = vec![dir.to_owned()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "ron") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}
