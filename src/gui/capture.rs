//! `--frames N [--screenshot FILE]`: run the window for N frames, save a screenshot through bevy,
//! print the frame-time split (render thread vs simulation thread), and exit.

use crate::sandbox::{SandboxCommand, SimLink, SimView};
use crate::scene::SceneSpec;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use std::path::PathBuf;
use std::time::Instant;

pub struct CapturePlugin {
    pub frames: u32,
    pub screenshot: Option<PathBuf>,
    /// The scene the window runs, to time the same interval headless at the end.
    pub scene: SceneSpec,
}

#[derive(Resource)]
struct Capture {
    frames: u32,
    screenshot: Option<PathBuf>,
    scene: SceneSpec,
    count: u32,
    /// Start of the timed frames (after the first few, which compile pipelines).
    timed_from: Option<(Instant, u32)>,
    requested_at: Option<u32>,
    done: bool,
    saved: Option<Result<PathBuf, String>>,
    /// Wall clock, simulated time and frame count of the first and the latest frame that showed
    /// the simulation running (a run that finishes before the capture ends is timed to its end,
    /// and the frame rate while it played is counted over the same frames).
    sim_from: Option<(Instant, f64, u32)>,
    sim_last: Option<(Instant, f64, u32)>,
}

/// Frames not timed at the start: the first ones build render pipelines and fonts.
const WARM_UP_FRAMES: u32 = 10;

impl Plugin for CapturePlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(Capture {
            frames: self.frames,
            screenshot: self.screenshot.clone(),
            scene: self.scene.clone(),
            count: 0,
            timed_from: None,
            requested_at: None,
            done: false,
            saved: None,
            sim_from: None,
            sim_last: None,
        })
        .add_observer(on_captured)
        .add_systems(Last, count_frames);
    }
}

fn on_captured(ev: On<ScreenshotCaptured>, mut cap: ResMut<Capture>) {
    let Some(path) = cap.screenshot.clone() else {
        return;
    };
    let result = ev
        .image
        .clone()
        .try_into_dynamic()
        .map_err(|e| e.to_string())
        .and_then(|img| {
            img.to_rgb8()
                .save(&path)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))
        })
        .map(|()| path);
    cap.saved = Some(result);
}

fn count_frames(
    mut commands: Commands,
    mut cap: ResMut<Capture>,
    view: Res<SimView>,
    link: Res<SimLink>,
    mut exit: MessageWriter<AppExit>,
) {
    if cap.done {
        return;
    }
    cap.count += 1;
    if let Some(f) = view.frame.as_ref().filter(|f| f.running()) {
        let now = (Instant::now(), f.time, cap.count);
        cap.sim_from.get_or_insert(now);
        if cap.sim_last.is_none_or(|(_, t, _)| f.time > t) {
            cap.sim_last = Some(now);
        }
    }
    if cap.count == WARM_UP_FRAMES.min(cap.frames) {
        cap.timed_from = Some((Instant::now(), cap.count));
    }
    if cap.count >= cap.frames && cap.requested_at.is_none() {
        cap.requested_at = Some(cap.count);
        if cap.screenshot.is_some() {
            commands.spawn(Screenshot::primary_window());
        }
    }
    let Some(at) = cap.requested_at else { return };
    let saved = cap.screenshot.is_none() || cap.saved.is_some();
    // The read-back takes a few frames; give up after many.
    let timed_out = cap.count > at + 600;
    if !(saved || timed_out) {
        return;
    }
    cap.done = true;
    let (t0, f0) = cap.timed_from.unwrap_or((Instant::now(), cap.count));
    let timed = (at - f0).max(1);
    let frame_ms = 1e3 * t0.elapsed().as_secs_f64() / (cap.count - f0).max(1) as f64;
    println!(
        "window: {} frames, {:.1} ms per frame on the render thread ({:.1} fps over {timed} timed frames)",
        at,
        frame_ms,
        1e3 / frame_ms
    );
    if let Some(f) = &view.frame {
        let d = &f.diagnostics;
        let step_ms: f64 = d.stage_ms.total();
        println!(
            "simulation: {} particles, t = {:.4} s, {} advection steps, {:.1} ms per step on the simulation thread, {:.3}x real time",
            d.particles, f.time, f.advection_steps, step_ms, d.achieved_speed
        );
        println!("device: {}", f.device);
        // The pace the window kept, against the same interval run headless (issue 15: the
        // window should keep ≥ 70 % of headless throughput).
        if let (Some((w0, t0, n0)), Some((w1, t1, n1))) = (cap.sim_from, cap.sim_last) {
            let (wall, sim) = (w1.duration_since(w0).as_secs_f64(), t1 - t0);
            let window_cost = wall / sim.max(1e-12);
            let mut line = format!(
                "pace: simulated {sim:.4} s in {wall:.1} s of wall time ({:.2} simulated s per wall minute, drawing {:.1} fps meanwhile)",
                60.0 * sim / wall.max(1e-12),
                (n1 - n0) as f64 / wall.max(1e-12)
            );
            // The same interval headless on every core, with the window's simulation paused so
            // the two do not share the machine.
            link.send(SandboxCommand::Pause);
            if view.crashed.is_none() {
                let _ = link.wait_for(view.serial, std::time::Duration::from_secs(2), |f| {
                    !f.running()
                });
            }
            let scene = crate::sandbox::resolution::at_spacing(&cap.scene, f.dx as f64);
            match crate::sandbox::resolution::measure_cost_between(&scene, None, t0, t1) {
                Some(headless) => line.push_str(&format!(
                    "; headless over the same interval (every core, measured now): {headless:.1} s per simulated s → the window keeps {:.0} % of headless throughput",
                    100.0 * headless / window_cost
                )),
                None => line.push_str("; the headless run over the same interval stopped early"),
            }
            println!("{line}");
        }
    } else {
        println!("simulation: no frame received");
    }
    match cap.saved.take() {
        Some(Ok(p)) => {
            println!("screenshot: {}", p.display());
            exit.write(AppExit::Success);
        }
        Some(Err(e)) => {
            eprintln!("error: screenshot failed: {e}");
            exit.write(AppExit::error());
        }
        None if cap.screenshot.is_some() => {
            eprintln!("error: the screenshot never arrived");
            exit.write(AppExit::error());
        }
        None => {
            exit.write(AppExit::Success);
        }
    }
}
