//! The window front end: the simulation thread's frames drawn with bevy's 2D renderer, an egui
//! panel, mouse and keyboard input, and `--frames/--screenshot` capture. Built with the `gui`
//! feature only; the simulation itself is the same app `--headless` runs (see `crate::sandbox`).

pub mod capture;
pub mod input;
pub mod layout;
pub mod outlines;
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
    /// Run at the scene's spacing instead of the one chosen for watching.
    pub scene_spacing: bool,
}

/// The window's resolution choice, for the panel and the capture report (None: the scene's own
/// spacing was asked for).
#[derive(Resource, Clone, Debug, Default)]
pub struct WindowSpacing(pub Option<crate::sandbox::resolution::WindowResolution>);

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

/// Lowers the calling thread's scheduling priority (Linux: per thread).
fn lower_priority() {
    #[cfg(target_os = "linux")]
    // SAFETY: setpriority with who = 0 only changes the calling thread's nice value.
    unsafe {
        libc::setpriority(libc::PRIO_PROCESS, 0, 15);
    }
}

/// Window size in logical pixels: `SLUICE_WINDOW=WxH`, default 1120x700 (fits a 1366x768 screen;
/// with a software renderer the frame cost grows with the pixel count).
fn window_size() -> (u32, u32) {
    std::env::var("SLUICE_WINDOW")
        .ok()
        .and_then(|v| {
            let (w, h) = v.split_once('x')?;
            Some((w.trim().parse().ok()?, h.trim().parse().ok()?))
        })
        .unwrap_or((1120, 700))
}

/// Opens the window and runs until it is closed (or the capture is done); returns the exit code.
pub fn run_window(opts: WindowOptions) -> i32 {
    let budget = opts
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1);
    // One budget: the renderer keeps one core, the solver's rayon pool takes the rest
    // (at least one thread), at a lower priority, so drawing and the panel come first. With the
    // pool on every core its fork-join loops wait on threads the renderer has preempted; the
    // runs that settled this are in docs/decisions.md, "The window".
    let solver = budget.saturating_sub(1).max(1);
    let sim_threads = Some(solver);
    let pool = std::sync::Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(solver)
            .thread_name(|k| format!("sluice-solver-{k}"))
            .start_handler(|_| lower_priority())
            .build()
            .expect("the solver's thread pool"),
    );
    // The global pool (every core) only measures the all-core reference below.
    let _ = rayon::ThreadPoolBuilder::new()
        .num_threads(budget)
        .build_global();
    // Measured before the window opens, with every core (issue 15: the window plays the dam
    // break while you watch; the headless run keeps the scene's spacing).
    let mut scene = opts.scene;
    let spacing = if opts.scene_spacing {
        None
    } else {
        // Measured on the solver's own pool, as the window will run it.
        let mut r = pool.install(|| crate::sandbox::resolution::choose(&scene, sim_threads));
        // What the same spacing does headless on every core, for the share the window reports.
        let at = crate::sandbox::resolution::at_spacing(&scene, r.chosen_dx());
        r.all_cores_cost = crate::sandbox::resolution::measure_cost(&at, Some(budget));
        eprintln!("sluice: {}", r.summary());
        scene = crate::sandbox::resolution::at_spacing(&scene, r.chosen_dx());
        Some(r)
    };
    let mut app = App::new();
    // A frame every 36 ms (or at once on input), not as fast as it can: the render thread idles
    // between frames and the solver gets that share of the cores (continuous updates starved
    // it; docs/decisions.md).
    let every = crate::sandbox::link::FRAME_INTERVAL_WINDOW;
    app.insert_resource(bevy::winit::WinitSettings {
        focused_mode: bevy::winit::UpdateMode::reactive(every),
        unfocused_mode: bevy::winit::UpdateMode::reactive(every),
    });
    app.insert_resource(WindowSpacing(spacing));
    app.add_plugins(
        DefaultPlugins
            .set(WindowPlugin {
                primary_window: Some(Window {
                    title: format!("Sluice — {}", scene.name),
                    resolution: window_size().into(),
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
        scene,
        path: opts.path,
        threads: sim_threads,
        thread_setup: Some(lower_priority),
        pool: Some(pool),
    })
    .add_plugins((
        view::ViewPlugin,
        outlines::OutlinePlugin,
        input::InputPlugin,
        panel::PanelPlugin,
    ));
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
