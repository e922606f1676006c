//! The window front end: the simulation thread's frames drawn with bevy's 2D renderer, an egui
//! panel, mouse and keyboard input, and `--frames/--screenshot` capture. Built with the `gui`
//! feature only; the simulation itself is the same app `--headless` runs (see `crate::sandbox`).

pub mod capture;
pub mod input;
pub mod panel;
pub mod view;

use crate::sandbox::SandboxPlugin;
use crate::scene::SceneSpec;
use bevy::app::{TaskPoolOptions, TaskPoolPlugin};
use bevy::diagnostic::FrameTimeDiagnosticsPlugin;
use bevy::prelude::*;
use bevy_egui::EguiPlugin;
use std::path::PathBuf;

/// What `sluice run SCENE` (without --headless) opens.
pub struct WindowOptions {
    pub scene: SceneSpec,
    pub path: Option<PathBuf>,
    pub threads: Option<usize>,
    pub frames: Option<u32>,
    pub screenshot: Option<PathBuf>,
}

/// Why no window can open here, if so: no X display to talk to (this build speaks X11 only).
pub fn no_display_reason() -> Option<String> {
    let Some(display) = std::env::var_os("DISPLAY").filter(|d| !d.is_empty()) else {
        return Some("no display (DISPLAY is not set)".into());
    };
    let d = display.to_string_lossy().into_owned();
    // ":N" or ":N.S" is a local server with a socket in /tmp/.X11-unix; anything else (host:N)
    // is left to the X library.
    if let Some(n) = d
        .strip_prefix(':')
        .map(|r| r.split('.').next().unwrap_or("").to_owned())
    {
        let socket = format!("/tmp/.X11-unix/X{n}");
        if std::os::unix::net::UnixStream::connect(&socket).is_err() {
            return Some(format!("no X server answers on DISPLAY={d} ({socket})"));
        }
    }
    None
}

/// Opens the window and runs until it is closed (or the capture is done); returns the exit code.
pub fn run_window(opts: WindowOptions) -> i32 {
    let budget = crate::sim::app::thread_budget(opts.threads);
    // The simulation thread's solver gets all but one core; the render thread takes the rest.
    let sim_threads = opts.threads.or(Some(budget.saturating_sub(1).max(1)));
    let mut app = App::new();
    app.add_plugins(
        DefaultPlugins
            .set(WindowPlugin {
                primary_window: Some(Window {
                    title: format!("Sluice — {}", opts.scene.name),
                    resolution: (1400u32, 860u32).into(),
                    ..default()
                }),
                ..default()
            })
            .set(TaskPoolPlugin {
                task_pool_options: TaskPoolOptions::with_num_threads(budget),
            }),
    )
    .add_plugins(FrameTimeDiagnosticsPlugin::default())
    .add_plugins(EguiPlugin::default())
    .add_plugins(SandboxPlugin {
        scene: opts.scene,
        path: opts.path,
        threads: sim_threads,
    })
    .add_plugins((view::ViewPlugin, input::InputPlugin, panel::PanelPlugin));
    if let Some(frames) = opts.frames {
        app.add_plugins(capture::CapturePlugin {
            frames,
            screenshot: opts.screenshot,
        });
    }
    match app.run() {
        AppExit::Success => 0,
        AppExit::Error(code) => code.get() as i32,
    }
}
