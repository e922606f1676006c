//! The simulation runs on its own thread so the window stays responsive when a step takes longer
//! than a frame: `SimLink` sends commands there and picks up the latest frame; `SandboxPlugin`
//! forwards `SandboxCommand` messages and keeps `SimView` current.

use super::commands::SandboxCommand;
use super::frame::Frame;
use super::host::SimHost;
use super::reload::{SceneWatch, watch_scene_file};
use crate::scene::SceneSpec;
use bevy::prelude::*;
use std::path::PathBuf;
use std::sync::mpsc::{self, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Wall time the simulation thread steps before it looks at commands again.
const STEP_BUDGET: Duration = Duration::from_millis(30);
/// How often a running simulation publishes a frame.
const FRAME_INTERVAL: Duration = Duration::from_millis(15);

#[derive(Default)]
struct Mailbox {
    frame: Option<Arc<Frame>>,
    serial: u64,
    /// Set if the simulation thread died.
    crashed: Option<String>,
}

/// The window's end of the simulation thread.
#[derive(Resource)]
pub struct SimLink {
    commands: Mutex<Sender<SandboxCommand>>,
    mailbox: Arc<Mutex<Mailbox>>,
}

impl SimLink {
    /// Starts the simulation thread running `scene`.
    /// `thread_setup` runs first on the new thread (the window lowers its priority there).
    /// With `pool`, the simulation runs inside that rayon pool (its systems run on the
    /// simulation thread, so the core's parallel loops use the pool), else on the global one.
    pub fn spawn(
        scene: SceneSpec,
        path: Option<PathBuf>,
        threads: Option<usize>,
        thread_setup: Option<fn()>,
        pool: Option<Arc<rayon::ThreadPool>>,
        device: Option<crate::sim::device::DeviceKind>,
    ) -> Self {
        let (tx, rx) = mpsc::channel::<SandboxCommand>();
        let mailbox = Arc::new(Mutex::new(Mailbox::default()));
        let mb = mailbox.clone();
        std::thread::Builder::new()
            .name("sluice-simulation".into())
            .spawn(move || {
                if let Some(setup) = thread_setup {
                    setup();
                }
                let mb2 = mb.clone();
                let run = std::panic::AssertUnwindSafe(move || {
                    let mut host = SimHost::with_device(scene, path, threads, device);
                    let publish = |host: &mut SimHost| {
                        let f = Arc::new(host.frame());
                        let mut m = mb2.lock().expect("mailbox");
                        m.frame = Some(f);
                        m.serial += 1;
                    };
                    publish(&mut host);
                    let mut last = Instant::now();
                    loop {
                        let idle = host.status() != crate::sim::SimStatus::Running;
                        let wait = if idle {
                            Duration::from_millis(50)
                        } else {
                            Duration::ZERO
                        };
                        let mut changed = false;
                        match rx.recv_timeout(wait) {
                            Ok(cmd) => {
                                host.apply(cmd);
                                while let Ok(cmd) = rx.try_recv() {
                                    host.apply(cmd);
                                }
                                changed = true;
                            }
                            Err(RecvTimeoutError::Timeout) => {}
                            Err(RecvTimeoutError::Disconnected) => return,
                        }
                        let steps = host.advance(STEP_BUDGET);
                        if steps == 0 && !idle {
                            // Ahead of the wanted speed: let the render thread have the cores.
                            std::thread::sleep(Duration::from_millis(2));
                        }
                        if changed
                            || (steps > 0 && last.elapsed() >= FRAME_INTERVAL)
                            || last.elapsed() > Duration::from_millis(250)
                        {
                            publish(&mut host);
                            last = Instant::now();
                        }
                    }
                });
                let result = match &pool {
                    Some(p) => p.install(|| std::panic::catch_unwind(run)),
                    None => std::panic::catch_unwind(run),
                };
                if let Err(e) = result {
                    let msg = e
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_else(|| "unknown panic".into());
                    mb.lock().expect("mailbox").crashed = Some(msg);
                }
            })
            .expect("spawn the simulation thread");
        SimLink {
            commands: Mutex::new(tx),
            mailbox,
        }
    }

    pub fn send(&self, cmd: SandboxCommand) {
        // A dead simulation thread shows up as `crashed`; nothing to do here.
        let _ = self.commands.lock().expect("sender").send(cmd);
    }

    /// The latest frame and its serial number.
    pub fn latest(&self) -> (Option<Arc<Frame>>, u64, Option<String>) {
        let m = self.mailbox.lock().expect("mailbox");
        (m.frame.clone(), m.serial, m.crashed.clone())
    }

    /// Waits (up to `timeout`) for a frame published after `after` that satisfies `pred`.
    pub fn wait_for(
        &self,
        after: u64,
        timeout: Duration,
        pred: impl Fn(&Frame) -> bool,
    ) -> Option<Arc<Frame>> {
        let t0 = Instant::now();
        while t0.elapsed() < timeout {
            let (f, serial, crashed) = self.latest();
            if let Some(msg) = crashed {
                panic!("simulation thread crashed: {msg}");
            }
            if let Some(f) = f
                && serial > after
                && pred(&f)
            {
                return Some(f);
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        None
    }
}

/// The frame being shown.
#[derive(Resource, Default)]
pub struct SimView {
    pub frame: Option<Arc<Frame>>,
    pub serial: u64,
    pub crashed: Option<String>,
}

/// Starts the simulation thread and connects it to the app: `SandboxCommand` messages go to the
/// simulation, `SimView` holds the latest frame, and the scene file is watched for edits.
pub struct SandboxPlugin {
    pub scene: SceneSpec,
    pub path: Option<PathBuf>,
    pub threads: Option<usize>,
    /// Runs first on the simulation thread.
    pub thread_setup: Option<fn()>,
    /// The rayon pool the solver runs in (None: the global pool).
    pub pool: Option<Arc<rayon::ThreadPool>>,
    /// `--device` (None: the GPU where it can run the scene on a hardware adapter).
    pub device: Option<crate::sim::device::DeviceKind>,
}

impl Plugin for SandboxPlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(SimLink::spawn(
            self.scene.clone(),
            self.path.clone(),
            self.threads,
            self.thread_setup,
            self.pool.clone(),
            self.device,
        ))
        .insert_resource(SceneWatch::new(self.path.clone()))
        .init_resource::<SimView>()
        .add_message::<SandboxCommand>()
        .add_systems(PreUpdate, pick_up_frame)
        .add_systems(Update, watch_scene_file)
        .add_systems(PostUpdate, forward_commands);
    }
}

fn pick_up_frame(link: Res<SimLink>, mut view: ResMut<SimView>) {
    let (frame, serial, crashed) = link.latest();
    if serial != view.serial {
        view.frame = frame;
        view.serial = serial;
    }
    view.crashed = crashed;
}

fn forward_commands(link: Res<SimLink>, mut commands: MessageReader<SandboxCommand>) {
    for c in commands.read() {
        link.send(c.clone());
    }
}
