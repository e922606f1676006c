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
    /// `--device`: None picks the GPU where the scene runs there and a hardware adapter exists.
    pub device: Option<crate::sim::device::DeviceKind>,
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

/// The solver threads' nice value. At 5 a contended solver thread still gets a quarter of a core
/// (weights 335 : 1024), so its fork-join loops do not stall on a preempted thread as they did at
/// 15 (3 %), and the renderer still comes first: 28.6-28.9 fps against 24.3-29.2 at 0
/// (docs/decisions.md).
const SOLVER_NICE: libc::c_int = 5;

/// Lowers the calling thread's scheduling priority (Linux: per thread).
fn lower_priority() {
    #[cfg(target_os = "linux")]
    // SAFETY: setpriority with who = 0 only changes the calling thread's nice value.
    unsafe {
        libc::setpriority(libc::PRIO_PROCESS, 0, SOLVER_NICE);
    }
}

/// Keeps freed memory in the heap instead of handing it back to the kernel. The software
/// Vulkan driver allocates its per-frame buffers with malloc; with glibc's defaults they came
/// back as fresh pages, faulted in again every frame (perf on the 2D window: the faults sit in the
/// driver's copy code; the frame rate while the solver ran rose from ~25 to 25-28 fps;
/// docs/decisions.md).
fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets allocator parameters; called before the window's threads start.
    unsafe {
        // Above any buffer a window frame allocates (a 4K RGBA frame is 33 MB, just past
        // glibc's own 32 MB cap on its adaptive threshold); not a tuned figure.
        const LIMIT: libc::c_int = 256 << 20;
        libc::mallopt(libc::M_MMAP_THRESHOLD, LIMIT);
        libc::mallopt(libc::M_TRIM_THRESHOLD, LIMIT);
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
    keep_freed_memory();
    let budget = opts
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1);
    // One budget: the solver's rayon pool takes every core, a little below the renderer's
    // priority, and the frame limiter below keeps the renderer to ~29 fps, so between frames
    // the solver has the machine. (A nice-15 pool one core short, with a controller resting it
    // while frames were slow, kept 20-28 % of headless throughput; docs/decisions.md, "The
    // window", has the runs that settled this.)
    let pool = std::sync::Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(budget)
            .thread_name(|k| format!("sluice-solver-{k}"))
            .start_handler(|_| lower_priority())
            .build()
            .expect("the solver's thread pool"),
    );
    // Measured before the window opens, on the solver's own pool as the window will run it
    // (issue 15: the window plays the dam break while you watch; the headless run keeps the
    // scene's spacing).
    let mut scene = opts.scene;
    let spacing = if opts.scene_spacing {
        None
    } else {
        let r = pool.install(|| crate::sandbox::resolution::choose(&scene, Some(budget)));
        eprintln!("sluice: {}", r.summary());
        scene = crate::sandbox::resolution::at_spacing(&scene, r.chosen_dx());
        Some(r)
    };
    let mut app = App::new();
    // A frame every 34 ms, not as fast as it can: the renderer idles between frames and the
    // solver gets that share of the cores. The reactive wait alone is no cap (egui's repaint
    // requests wake the loop at once), so `hold_frame_interval` enforces it (docs/decisions.md).
    let every = FRAME_INTERVAL;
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
        scene: scene.clone(),
        path: opts.path,
        threads: Some(budget),
        thread_setup: Some(lower_priority),
        pool: Some(pool),
        device: opts.device,
    })
    .insert_resource(FrameLimiter {
        interval: every,
        next: None,
    })
    .add_systems(Last, hold_frame_interval)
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
            scene,
        });
    }
    match app.run() {
        AppExit::Success => 0,
        AppExit::Error(code) => code.get() as i32,
    }
}

/// The window's frame interval: the update loop waits this long between frames and
/// `hold_frame_interval` holds it to this, 29.4 fps, leaving the rest of each interval to the
/// solver. Not 40 ms (25 fps): measured frames run 1-5 ms past the interval while the solver
/// shares the cores, and the window must draw at least 25 fps (docs/decisions.md).
const FRAME_INTERVAL: std::time::Duration = std::time::Duration::from_millis(34);

/// When the next frame may start: frames come at most every `interval`.
#[derive(Resource)]
struct FrameLimiter {
    interval: std::time::Duration,
    next: Option<std::time::Instant>,
}

/// Sleeps out the rest of the frame interval at the end of each update. A frame late by more
/// than one interval starts the count afresh, so a slow frame is not followed by a burst.
fn hold_frame_interval(mut limiter: ResMut<FrameLimiter>) {
    let now = std::time::Instant::now();
    let next = match limiter.next {
        Some(due) if due > now => {
            std::thread::sleep(due - now);
            due + limiter.interval
        }
        Some(due) if now - due < limiter.interval => due + limiter.interval,
        _ => now + limiter.interval,
    };
    limiter.next = Some(next);
}
