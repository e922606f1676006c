//! `SimHost`: owns one simulation app — built by the same `headless_app` as `sluice run
//! --headless`, so the window runs the very same `SphPlugin` schedule — and applies commands to it.
//! This file is its lifecycle (build, restart, rebuild carrying the state, commands); dragging is
//! `drag.rs`, pacing `pace.rs`, the published frame `publish.rs`.
//!
//! A change the schedule cannot absorb in place (an effect switched on or off) rebuilds the app
//! from the edited scene and carries the particle state across through an in-memory checkpoint,
//! so "a scene pays only for the effects it names" holds live. Parameter changes edit the scheme
//! in place. Adding or deleting an obstacle changes the particle set and restarts the scene.

use super::commands::{Param, SandboxCommand};
use super::frame::Diagnostics;
use super::solids::{set_solid_velocity, solid_offsets, solid_velocities, translated};
use crate::core::riemann::Dissipation;
use crate::output::checkpoint;
use crate::scene::{MotionSpec, SceneSpec, to_ron, validate};
use crate::session::headless_app;
use crate::sim::entities::{ParticleEntities, ParticleMirror, ParticleState};
use crate::sim::{SimClock, SimStatus};
use bevy::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// Counters at the previous frame, for rates over the last interval.
pub(super) struct CountersAtLastFrame {
    pub(super) at: Instant,
    pub(super) time: f64,
    pub(super) steps: u64,
    pub(super) particle_steps: u64,
    pub(super) stage_seconds: crate::sim::state::PerStage,
}

/// A reference curve shared by every published frame.
type SharedCurve = Arc<Vec<[f64; 2]>>;

pub struct SimHost {
    pub(super) app: App,
    /// The scene the app was built from (obstacles at their start positions).
    pub(super) scene: SceneSpec,
    pub(super) path: Option<PathBuf>,
    pub(super) threads: Option<usize>,
    /// Wanted simulated seconds per wall second.
    pub(super) speed: f64,
    /// (wall, simulated time) from which the wanted speed is measured.
    pub(super) anchor: Option<(Instant, f64)>,
    /// (solid index, target displacement) of the obstacle being dragged.
    pub(super) drag: Option<(usize, Vec<f64>)>,
    pub(super) mark: CountersAtLastFrame,
    pub(super) diagnostics: Diagnostics,
    pub(super) entities: Arc<Vec<Entity>>,
    /// Reference curves of the scene's probes, read once per scene: (probe name, label, curve).
    pub(super) references: Vec<(String, String, SharedCurve)>,
    /// The last message for the user (saved, refused, guard trip).
    pub notice: Option<String>,
    /// The particle id the inspector shows.
    pub(super) inspected: Option<u32>,
    /// `--device` (None: the GPU where it can run the scene on a hardware adapter).
    pub(super) device: Option<crate::sim::device::DeviceKind>,
}

fn build_app(
    scene: &SceneSpec,
    threads: Option<usize>,
    device: Option<crate::sim::device::DeviceKind>,
) -> App {
    let mut app = headless_app(scene.clone(), threads);
    super::device::choose(&mut app, device);
    crate::sim::app::ready(&mut app);
    // The solver's parallelism is rayon's; the systems run in their fixed order anyway
    // (bin → density → forces → integrate → diagnostics).
    crate::sim::app::run_schedules_on_this_thread(&mut app);
    // The inspector reads particles through their entities: mirror them every step.
    app.insert_resource(ParticleMirror { every: 1 });
    app
}

/// Runs the app's start-up (entities, probes) without taking a step.
fn run_startup(app: &mut App, status: SimStatus) {
    *app.world_mut().resource_mut::<SimStatus>() = SimStatus::Paused;
    app.update();
    *app.world_mut().resource_mut::<SimStatus>() = status;
}

impl SimHost {
    /// A host running `scene`, on the GPU where it can run the scene on a hardware adapter.
    pub fn new(scene: SceneSpec, path: Option<PathBuf>, threads: Option<usize>) -> Self {
        Self::with_device(scene, path, threads, None)
    }

    /// A host running `scene` on `device` (`None`: chosen as [`super::device::choose`] says).
    pub fn with_device(
        scene: SceneSpec,
        path: Option<PathBuf>,
        threads: Option<usize>,
        device: Option<crate::sim::device::DeviceKind>,
    ) -> Self {
        let mut app = build_app(&scene, threads, device);
        run_startup(&mut app, SimStatus::Running);
        let mut host = SimHost {
            app,
            scene,
            path,
            threads,
            speed: 1.0,
            anchor: None,
            drag: None,
            mark: CountersAtLastFrame {
                at: Instant::now(),
                time: 0.0,
                steps: 0,
                particle_steps: 0,
                stage_seconds: Default::default(),
            },
            diagnostics: Diagnostics::default(),
            entities: Arc::default(),
            references: vec![],
            notice: None,
            inspected: None,
            device,
        };
        host.after_build();
        host
    }

    pub(super) fn after_build(&mut self) {
        self.entities = Arc::new(self.app.world().resource::<ParticleEntities>().0.clone());
        self.anchor = None;
        self.drag = None;
        self.mark = self.mark_now();
        self.references = super::reference::curves(&self.scene, self.path.as_deref())
            .into_iter()
            .map(|(name, label, curve)| (name, label, Arc::new(curve)))
            .collect();
        let warnings = crate::scene::advice::warnings(&self.scene);
        if !warnings.is_empty() {
            self.notice = Some(format!("warning: {}", warnings.join("; ")));
        }
    }

    pub fn app(&self) -> &App {
        &self.app
    }
    pub fn app_mut(&mut self) -> &mut App {
        &mut self.app
    }
    /// The scene the running simulation was built from.
    pub fn scene(&self) -> &SceneSpec {
        &self.scene
    }
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }
    pub fn status(&self) -> SimStatus {
        self.app.world().resource::<SimStatus>().clone()
    }
    pub fn time(&self) -> f64 {
        self.app.world().resource::<SimClock>().time
    }
    pub fn speed(&self) -> f64 {
        self.speed
    }

    fn set_status(&mut self, s: SimStatus) {
        *self.app.world_mut().resource_mut::<SimStatus>() = s;
        self.anchor = None;
    }

    pub(super) fn solid_index(&self, obstacle: usize) -> usize {
        self.scene.tank.is_some() as usize + obstacle
    }

    /// The scene as edited: what Save writes and Reset starts from. Fixed obstacles stand where
    /// they were dragged to.
    pub fn edited_scene(&self) -> SceneSpec {
        let mut s = self.scene.clone();
        let offsets = solid_offsets(self.app.world(), s.dimension);
        for (i, o) in s.obstacles.iter_mut().enumerate() {
            if o.motion == MotionSpec::Fixed {
                let off = &offsets[self.scene.tank.is_some() as usize + i];
                if off.iter().any(|&x| x != 0.0) {
                    o.shape = translated(&o.shape, off);
                }
            }
        }
        s
    }

    /// Applies one command.
    pub fn apply(&mut self, cmd: SandboxCommand) {
        match cmd {
            SandboxCommand::Play => {
                if matches!(self.status(), SimStatus::Paused) {
                    self.set_status(SimStatus::Running);
                }
            }
            SandboxCommand::Pause => {
                if self.status() == SimStatus::Running {
                    self.set_status(SimStatus::Paused);
                }
            }
            SandboxCommand::TogglePause => match self.status() {
                SimStatus::Running => self.set_status(SimStatus::Paused),
                SimStatus::Paused => self.set_status(SimStatus::Running),
                _ => {}
            },
            SandboxCommand::Step => {
                if matches!(self.status(), SimStatus::Paused | SimStatus::Running) {
                    self.set_status(SimStatus::Running);
                    self.step();
                    if self.status() == SimStatus::Running {
                        self.set_status(SimStatus::Paused);
                    }
                }
            }
            SandboxCommand::Reset => {
                let scene = self.edited_scene();
                self.restart(scene, self.path.clone());
            }
            SandboxCommand::SetSpeed(s) => {
                if s.is_finite() && s > 0.0 {
                    self.speed = s;
                    self.anchor = None;
                }
            }
            SandboxCommand::Set(p) => self.set_param(p),
            SandboxCommand::SetEffect(e, on) => {
                let mut scene = self.scene.clone();
                scene.effects.retain(|x| *x != e);
                if on {
                    scene.effects.push(e);
                }
                // A combination the loader refuses (Turbulence without Viscosity, say) is
                // refused here too, with the loader's reason. Air adds or removes particles, so
                // the run starts again from t = 0 with or without them.
                match validate::validate(&scene) {
                    Ok(()) if e == crate::scene::Effect::Air => {
                        self.restart(scene, self.path.clone())
                    }
                    Ok(()) => self.rebuild_carrying_state(scene),
                    Err(e) => self.notice = Some(format!("refused: {}: {}", e.field, e.reason)),
                }
            }
            SandboxCommand::AddObstacle(o) => {
                let mut scene = self.edited_scene();
                scene.obstacles.push(o);
                self.restart_if_valid(scene);
            }
            SandboxCommand::DeleteObstacle(i) => {
                let mut scene = self.edited_scene();
                if i < scene.obstacles.len() {
                    scene.obstacles.remove(i);
                    self.restart_if_valid(scene);
                }
            }
            SandboxCommand::Drag { obstacle, target } => self.drag(obstacle, target),
            SandboxCommand::EndDrag => {
                if let Some((k, _)) = self.drag.take() {
                    set_solid_velocity(self.app.world_mut(), k, &[0.0; 3]);
                }
            }
            SandboxCommand::Save(path) => {
                let text = to_ron(&self.edited_scene());
                self.notice = Some(
                    match crate::output::files::write_atomic(&path, text.as_bytes()) {
                        Ok(()) => format!("saved {}", path.display()),
                        Err(e) => format!("cannot save {}: {e}", path.display()),
                    },
                );
            }
            SandboxCommand::SetSpacing(dx) => {
                let scene = crate::sandbox::resolution::at_spacing(&self.edited_scene(), dx);
                self.restart_if_valid(scene);
            }
            SandboxCommand::Inspect(id) => self.inspected = id,
            SandboxCommand::SetDevice(kind) => {
                self.device = Some(kind);
                let scene = self.edited_scene();
                self.rebuild_carrying_state(scene);
            }
            SandboxCommand::Load { scene, path } => self.restart(*scene, path),
        }
    }

    /// Starts `scene` from t = 0, keeping the run state (running or paused).
    fn restart(&mut self, scene: SceneSpec, path: Option<PathBuf>) {
        let status = match self.status() {
            SimStatus::Paused => SimStatus::Paused,
            _ => SimStatus::Running,
        };
        let mut app = build_app(&scene, self.threads, self.device);
        run_startup(&mut app, status);
        self.app = app;
        self.scene = scene;
        self.path = path;
        // A new scene's ids name other particles.
        self.inspected = None;
        self.after_build();
    }

    fn restart_if_valid(&mut self, scene: SceneSpec) {
        match validate::validate(&scene) {
            Ok(()) => self.restart(scene, self.path.clone()),
            Err(e) => self.notice = Some(format!("refused: {}: {}", e.field, e.reason)),
        }
    }

    /// Rebuilds the app (new schedule) from `scene` and puts the current state back into it.
    pub(super) fn rebuild_carrying_state(&mut self, scene: SceneSpec) {
        let status = self.status();
        let bytes = crate::session::sim(self.app.world()).encode(self.app.world_mut());
        let ck = match bytes.and_then(|b| {
            checkpoint::decode(b, Path::new("<memory>")).map_err(std::io::Error::other)
        }) {
            Ok(ck) => ck,
            Err(e) => {
                self.notice = Some(format!("cannot carry the state over: {e}"));
                return;
            }
        };
        let mut app = build_app(&scene, self.threads, self.device);
        if let Err(e) = crate::session::sim(app.world()).restore(ck, app.world_mut()) {
            self.notice = Some(format!("cannot carry the state over: {e}"));
            return;
        }
        // The solids' velocities (a drag in progress) are not part of a checkpoint.
        let velocities = solid_velocities(self.app.world(), self.scene.dimension);
        run_startup(&mut app, status);
        for (k, v) in velocities.iter().enumerate() {
            set_solid_velocity(app.world_mut(), k, v);
        }
        let drag = self.drag.take();
        self.app = app;
        self.scene = scene;
        self.after_build();
        self.drag = drag;
    }

    fn set_param(&mut self, p: Param) {
        let mut scene = self.scene.clone();
        match &p {
            Param::Viscosity(mu) => scene.fluid.viscosity = *mu,
            Param::Gravity(g) => scene.gravity = g.clone(),
            Param::SoundSpeed(c) => scene.fluid.sound_speed = Some(*c),
            Param::CflAdvection(c) => scene.cfl.advection = *c,
            Param::CflAcoustic(c) => scene.cfl.acoustic = *c,
            Param::Limiter(on) => {
                scene.riemann.dissipation = if *on {
                    Dissipation::LowDissipation { eta: 3.0 }
                } else {
                    Dissipation::Full
                }
            }
        }
        if let Err(e) = validate::validate(&scene) {
            self.notice = Some(format!("refused: {}: {}", e.field, e.reason));
            return;
        }
        crate::session::sim(self.app.world()).apply_scheme(self.app.world_mut(), &scene);
        self.scene = scene;
    }

    /// Particle `id` as its entity holds it (None if there is no such particle).
    pub fn inspect(&self, id: u32) -> Option<super::frame::InspectedParticle> {
        let entity = *self.entities.get(id as usize)?;
        let world = self.app.world();
        Some(super::frame::InspectedParticle {
            id,
            entity,
            fluid: world.get::<crate::sim::entities::Particle>(entity)?.fluid,
            state: *world.get::<ParticleState>(entity)?,
        })
    }

    /// One advection step (with the drag velocity for it).
    pub fn step(&mut self) {
        self.set_drag_velocity();
        self.app.update();
        if let SimStatus::Failed(msg) = self.status() {
            self.notice = Some(msg);
        }
    }
}
