//! `SimHost`: owns one simulation app — built by the same `headless_app` as `sluice run
//! --headless`, so the window runs the very same `SphPlugin` schedule — and applies commands to it.
//!
//! A change the schedule cannot absorb in place (an effect switched on or off) rebuilds the app
//! from the edited scene and carries the particle state across through an in-memory checkpoint,
//! so "a scene pays only for the effects it names" holds live. Parameter changes edit the scheme
//! in place. Adding or deleting an obstacle changes the particle set and restarts the scene.

use super::commands::{Param, SandboxCommand};
use super::frame::{Diagnostics, Frame, ProbeView, SolidView};
use crate::core::particles::Kind;
use crate::core::riemann::Dissipation;
use crate::core::vector::Vect;
use crate::output::checkpoint;
use crate::scene::{MotionSpec, ProbeSpec, SceneSpec, ShapeSpec, build, to_ron, validate};
use crate::sim::entities::{ParticleEntities, ParticleMirror, ParticleState, Solid, SolidPose};
use crate::sim::probes::{Probe, ProbeSeries};
use crate::sim::{SimClock, SimStatus, SphState, StageTimers, headless_app};
use bevy::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// Calls `$f::<D>(args)` for the scene's dimension.
macro_rules! by_dim {
    ($dim:expr, $f:ident ( $($arg:expr),* )) => {
        match $dim {
            1 => $f::<1>($($arg),*),
            2 => $f::<2>($($arg),*),
            _ => $f::<3>($($arg),*),
        }
    };
}

/// Time constant [simulated s] with which a dragged obstacle closes the gap to the cursor.
const DRAG_RESPONSE_S: f64 = 0.02;

/// Counters at the previous frame, for rates over the last interval.
struct Mark {
    at: Instant,
    time: f64,
    steps: u64,
    particle_steps: u64,
    stage_seconds: [f64; 6],
}

/// A reference curve shared by every published frame.
type SharedCurve = Arc<Vec<[f64; 2]>>;

pub struct SimHost {
    app: App,
    /// The scene the app was built from (obstacles at their start positions).
    scene: SceneSpec,
    path: Option<PathBuf>,
    threads: Option<usize>,
    /// Wanted simulated seconds per wall second.
    speed: f64,
    /// (wall, simulated time) from which the wanted speed is measured.
    anchor: Option<(Instant, f64)>,
    /// (solid index, target displacement) of the obstacle being dragged.
    drag: Option<(usize, Vec<f64>)>,
    mark: Mark,
    diagnostics: Diagnostics,
    entities: Arc<Vec<Entity>>,
    /// Reference curves of the scene's probes, read once per scene: (probe name, label, curve).
    references: Vec<(String, String, SharedCurve)>,
    /// The last message for the user (saved, refused, guard trip).
    pub notice: Option<String>,
    /// Rest between acoustic sub-steps (the window's); kept across rebuilds.
    pacer: Option<crate::sim::SubstepPacer>,
    /// The particle id the inspector shows.
    inspected: Option<u32>,
}

fn build_app(scene: &SceneSpec, threads: Option<usize>) -> App {
    let mut app = headless_app(scene.clone(), threads);
    crate::sim::app::ready(&mut app);
    // The solver's parallelism is rayon's; the systems run in their fixed order anyway
    // (bin → density → forces → integrate → diagnostics).
    crate::sim::app::run_schedules_on_this_thread(&mut app);
    // The inspector reads particles through their entities: mirror them every step.
    app.insert_resource(ParticleMirror { every: 1 });
    app
}

/// Runs the app's start-up (entities, probes) without taking a step.
fn start(app: &mut App, status: SimStatus) {
    *app.world_mut().resource_mut::<SimStatus>() = SimStatus::Paused;
    app.update();
    *app.world_mut().resource_mut::<SimStatus>() = status;
}

impl SimHost {
    /// A host running `scene` (paused if `paused`).
    pub fn new(scene: SceneSpec, path: Option<PathBuf>, threads: Option<usize>) -> Self {
        let mut app = build_app(&scene, threads);
        start(&mut app, SimStatus::Running);
        let mut host = SimHost {
            app,
            scene,
            path,
            threads,
            speed: 1.0,
            anchor: None,
            drag: None,
            mark: Mark {
                at: Instant::now(),
                time: 0.0,
                steps: 0,
                particle_steps: 0,
                stage_seconds: [0.0; 6],
            },
            diagnostics: Diagnostics::default(),
            entities: Arc::default(),
            references: vec![],
            notice: None,
            pacer: None,
            inspected: None,
        };
        host.after_build();
        host
    }

    /// Rests after every acoustic sub-step as `pacer` says, in this app and every rebuilt one.
    pub fn set_pacer(&mut self, pacer: crate::sim::SubstepPacer) {
        self.app.insert_resource(pacer.clone());
        self.pacer = Some(pacer);
    }

    fn after_build(&mut self) {
        self.entities = Arc::new(self.app.world().resource::<ParticleEntities>().0.clone());
        self.anchor = None;
        self.drag = None;
        self.mark = self.mark_now();
        self.references = super::reference::curves(&self.scene, self.path.as_deref())
            .into_iter()
            .map(|(name, label, curve)| (name, label, Arc::new(curve)))
            .collect();
        if let Some(p) = &self.pacer {
            self.app.insert_resource(p.clone());
        }
    }

    fn mark_now(&self) -> Mark {
        let clock = self.app.world().resource::<SimClock>();
        Mark {
            at: Instant::now(),
            time: clock.time,
            steps: clock.advection_steps,
            particle_steps: clock.particle_steps,
            stage_seconds: self.app.world().resource::<StageTimers>().seconds,
        }
    }

    /// The simulation app (the same one `--headless` runs).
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

    fn solid_index(&self, obstacle: usize) -> usize {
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
                self.rebuild_carrying_state(scene);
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
            SandboxCommand::Load { scene, path } => self.restart(*scene, path),
        }
    }

    /// Starts `scene` from t = 0, keeping the run state (running or paused).
    fn restart(&mut self, scene: SceneSpec, path: Option<PathBuf>) {
        let status = match self.status() {
            SimStatus::Paused => SimStatus::Paused,
            _ => SimStatus::Running,
        };
        let mut app = build_app(&scene, self.threads);
        start(&mut app, status);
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
    fn rebuild_carrying_state(&mut self, scene: SceneSpec) {
        let status = self.status();
        let bytes = by_dim!(scene.dimension, encode(self.app.world_mut()));
        let ck = match bytes.and_then(|b| {
            checkpoint::decode(b, Path::new("<memory>")).map_err(std::io::Error::other)
        }) {
            Ok(ck) => ck,
            Err(e) => {
                self.notice = Some(format!("cannot carry the state over: {e}"));
                return;
            }
        };
        let mut app = build_app(&scene, self.threads);
        if let Err(e) = by_dim!(scene.dimension, restore(ck, app.world_mut())) {
            self.notice = Some(format!("cannot carry the state over: {e}"));
            return;
        }
        // The solids' velocities (a drag in progress) are not part of a checkpoint.
        let velocities = solid_velocities(self.app.world(), self.scene.dimension);
        start(&mut app, status);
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
        by_dim!(scene.dimension, apply_scheme(self.app.world_mut(), &scene));
        self.scene = scene;
    }

    fn drag(&mut self, obstacle: usize, target: Vec<f64>) {
        let Some(o) = self.scene.obstacles.get(obstacle) else {
            return;
        };
        if o.motion != MotionSpec::Fixed {
            self.notice = Some(format!(
                "{} moves by prescribed motion and cannot be dragged",
                o.name
            ));
            return;
        }
        if !self
            .scene
            .effects
            .contains(&crate::scene::Effect::ObstacleMotion)
        {
            // Dragging makes the obstacle a moving body: that effect's systems join the schedule.
            let mut scene = self.scene.clone();
            scene.effects.push(crate::scene::Effect::ObstacleMotion);
            self.rebuild_carrying_state(scene);
        }
        self.drag = Some((self.solid_index(obstacle), target));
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
        if let Some((k, target)) = &self.drag {
            let d = self.scene.dimension;
            let offset = solid_offsets(self.app.world(), d)[*k].clone();
            let clock = self.app.world().resource::<SimClock>();
            // The step about to be taken is about as long as the last one.
            let dt = clock.dt_advection.max(1e-6);
            let vmax = build::derive(&self.scene).reference_velocity as f64;
            let gap: Vec<f64> = (0..d).map(|i| target[i] - offset[i]).collect();
            let dist = gap.iter().map(|x| x * x).sum::<f64>().sqrt();
            // Close the gap quickly but never faster than U_ref (the time step assumes it) and
            // never past the cursor within one step.
            let speed = (dist / DRAG_RESPONSE_S).min(vmax).min(dist / dt);
            let v: Vec<f64> = gap
                .iter()
                .map(|x| if dist > 0.0 { x / dist * speed } else { 0.0 })
                .collect();
            let k = *k;
            set_solid_velocity(self.app.world_mut(), k, &v);
        }
        self.app.update();
        if let SimStatus::Failed(msg) = self.status() {
            self.notice = Some(msg);
        }
    }

    /// Steps while the simulation is behind the wanted speed, for at most `budget` of wall time.
    /// Returns the number of steps taken.
    pub fn advance(&mut self, budget: std::time::Duration) -> usize {
        if self.status() != SimStatus::Running {
            return 0;
        }
        let t = self.time();
        let (w0, t0) = *self.anchor.get_or_insert((Instant::now(), t));
        let begin = Instant::now();
        let mut n = 0;
        while self.status() == SimStatus::Running
            && self.time() < t0 + self.speed * w0.elapsed().as_secs_f64()
            && begin.elapsed() < budget
        {
            self.step();
            n += 1;
        }
        // Far behind (slower than wanted): measure from now, so catching up never bursts.
        if self.time() + 0.25 * self.speed < t0 + self.speed * w0.elapsed().as_secs_f64() {
            self.anchor = Some((Instant::now(), self.time()));
        }
        n
    }

    /// A picture of the current state for a front end; rates cover the time since the last call.
    pub fn frame(&mut self) -> Frame {
        let now = self.mark_now();
        let wall = now.at.duration_since(self.mark.at).as_secs_f64();
        let steps = now.steps - self.mark.steps;
        if wall > 0.2 || steps > 0 {
            let mut stage_ms = [0.0; 6];
            for (k, ms) in stage_ms.iter_mut().enumerate() {
                *ms =
                    1e3 * (now.stage_seconds[k] - self.mark.stage_seconds[k]) / steps.max(1) as f64;
            }
            self.diagnostics.stage_ms = stage_ms;
            self.diagnostics.particle_steps_per_s =
                (now.particle_steps - self.mark.particle_steps) as f64 / wall.max(1e-9);
            self.diagnostics.achieved_speed = (now.time - self.mark.time) / wall.max(1e-9);
            self.mark = now;
        }
        let mut f = by_dim!(self.scene.dimension, frame_of(self.app.world_mut()));
        f.diagnostics.particle_steps_per_s = self.diagnostics.particle_steps_per_s;
        f.diagnostics.stage_ms = self.diagnostics.stage_ms;
        f.diagnostics.achieved_speed = self.diagnostics.achieved_speed;
        f.entities = self.entities.clone();
        f.effects = self.scene.effects.clone();
        f.speed_target = self.speed;
        f.scene = self.scene.clone();
        f.scene_path = self.path.clone();
        f.notice = self.notice.clone();
        f.inspected = self.inspected.and_then(|id| self.inspect(id));
        for (i, o) in self.scene.obstacles.iter().enumerate() {
            let k = self.solid_index(i);
            if let Some(s) = f.solids.get_mut(k) {
                s.shape = o.shape.clone();
                s.obstacle = Some(i);
                s.draggable = o.motion == MotionSpec::Fixed;
            }
        }
        if let Some(t) = &self.scene.tank
            && let Some(s) = f.solids.first_mut()
        {
            s.tank = true;
            s.shape = ShapeSpec::Box {
                min: t.min.clone(),
                max: t.max.clone(),
            };
        }
        for p in &mut f.probes {
            if let Some((_, label, curve)) = self.references.iter().find(|r| r.0 == p.name) {
                p.reference_label = label.clone();
                p.reference = Some(curve.clone());
            }
        }
        f
    }
}

/// `shape` moved by `by`.
pub fn translated(shape: &ShapeSpec, by: &[f64]) -> ShapeSpec {
    let add = |v: &[f64]| v.iter().zip(by).map(|(a, b)| a + b).collect::<Vec<_>>();
    match shape {
        ShapeSpec::Box { min, max } => ShapeSpec::Box {
            min: add(min),
            max: add(max),
        },
        ShapeSpec::Sphere { center, radius } => ShapeSpec::Sphere {
            center: add(center),
            radius: *radius,
        },
        ShapeSpec::Polygon { vertices } => ShapeSpec::Polygon {
            vertices: vertices
                .iter()
                .map(|v| [v[0] + by[0], v[1] + by.get(1).copied().unwrap_or(0.0)])
                .collect(),
        },
    }
}

fn encode<const D: usize>(world: &mut World) -> std::io::Result<Vec<u8>> {
    checkpoint::encode::<D>(world)
}

fn restore<const D: usize>(ck: checkpoint::Checkpoint, world: &mut World) -> Result<(), String> {
    ck.restore::<D>(world)
}

/// Each solid's pose by solid index, from its entity (the solids' authority).
fn solid_poses(world: &World) -> Vec<SolidPose> {
    let Some(mut q) = world.try_query::<(&Solid, &SolidPose)>() else {
        return vec![];
    };
    let mut poses: Vec<(u16, SolidPose)> = q.iter(world).map(|(s, p)| (s.index, *p)).collect();
    poses.sort_by_key(|p| p.0);
    poses.into_iter().map(|p| p.1).collect()
}

/// How far each solid has moved, in the scene's `d` coordinates.
fn solid_offsets(world: &World, d: usize) -> Vec<Vec<f64>> {
    solid_poses(world)
        .iter()
        .map(|p| p.offset[..d].iter().map(|&x| x as f64).collect())
        .collect()
}

fn solid_velocities(world: &World, d: usize) -> Vec<Vec<f64>> {
    solid_poses(world)
        .iter()
        .map(|p| p.velocity[..d].iter().map(|&x| x as f64).collect())
        .collect()
}

/// Moves solid `k` at `v` from the next step on: written to its entity, which the core reads.
fn set_solid_velocity(world: &mut World, k: usize, v: &[f64]) {
    let mut q = world.query::<(&Solid, &mut SolidPose)>();
    for (solid, mut pose) in q.iter_mut(world) {
        if solid.index as usize == k {
            pose.velocity = [0.0; 3];
            for (p, &x) in pose.velocity.iter_mut().zip(v) {
                *p = x as f32;
            }
        }
    }
}

/// Rebuilds the scheme from `scene` in place, keeping the solids' current motion.
fn apply_scheme<const D: usize>(world: &mut World, scene: &SceneSpec) {
    let mut st = world.resource_mut::<SphState<D>>();
    let solids = std::mem::take(&mut st.scheme.solids);
    let mut scheme = build::scheme::<D>(scene, &st.solids);
    scheme.solids = solids;
    st.scheme = scheme;
    world.resource_mut::<crate::sim::ActiveScene>().0 = scene.clone();
}

fn pad<const D: usize>(v: Vect<D>) -> [f32; 3] {
    let mut out = [0.0; 3];
    out[..D].copy_from_slice(&v.0);
    out
}

fn frame_of<const D: usize>(world: &mut World) -> Frame {
    let mut q = world.query::<(&Probe, &ProbeSeries)>();
    let probes: Vec<ProbeView> = q
        .iter(world)
        .map(|(p, s)| {
            let (unit, col) = match &p.spec {
                ProbeSpec::Pressure { .. } => ("Pa", 0),
                ProbeSpec::WaterHeight { .. } | ProbeSpec::SurgeFront { .. } => ("m", 0),
                ProbeSpec::Energy { .. } => ("J", 3),
            };
            ProbeView {
                name: p.spec.name().to_owned(),
                unit,
                points: s
                    .times
                    .iter()
                    .zip(&s.rows)
                    .map(|(t, r)| [*t, r.get(col).copied().unwrap_or(f64::NAN)])
                    .collect(),
                reference: None,
                reference_label: String::new(),
            }
        })
        .collect();
    let st = world.resource::<SphState<D>>();
    let clock = world.resource::<SimClock>();
    let p = &st.particles;
    let rho0 = st.scheme.eos.rho0;
    let n = p.len();
    let mut f = Frame {
        dimension: D,
        scene_name: world.resource::<crate::sim::ActiveScene>().0.name.clone(),
        time: clock.time,
        end_time: clock.end_time,
        advection_steps: clock.advection_steps,
        status: world.resource::<SimStatus>().clone(),
        dx: st.dx,
        pos: p.pos.iter().map(|&x| pad(x)).collect(),
        vel: p.vel.iter().map(|&v| pad(v)).collect(),
        speed: p.vel.iter().map(|v| v.norm()).collect(),
        pressure: p.p.clone(),
        density_deviation: p.rho.iter().map(|r| 100.0 * (r - rho0) / rho0).collect(),
        owner: p
            .kind
            .iter()
            .map(|k| match k {
                Kind::Fluid => None,
                Kind::Boundary(o) => Some(*o),
            })
            .collect(),
        id: p.id.clone(),
        entities: Arc::default(),
        solids: st
            .solids
            .iter()
            .zip(&st.solid_offsets)
            .map(|(s, o)| {
                let off = pad(*o);
                SolidView {
                    name: s.name.clone(),
                    tank: false,
                    shape: ShapeSpec::Box {
                        min: vec![],
                        max: vec![],
                    },
                    offset: [off[0] as f64, off[1] as f64, off[2] as f64],
                    obstacle: None,
                    draggable: false,
                }
            })
            .collect(),
        probes,
        diagnostics: Diagnostics {
            particles: n,
            fluid_particles: p.fluid_count(),
            max_density_deviation: (0..n)
                .filter(|&i| p.kind[i].is_fluid())
                .map(|i| ((p.rho[i] - rho0) / rho0).abs() as f64)
                .fold(0.0, f64::max),
            total_energy: crate::sim::probes::energy(p, &st.scheme).iter().sum(),
            ..Default::default()
        },
        effects: vec![],
        speed_target: 1.0,
        scene: world.resource::<crate::sim::ActiveScene>().0.clone(),
        scene_path: None,
        notice: None,
        inspected: None,
    };
    if st.scheme.eos.is_gas() {
        f.diagnostics.max_density_deviation = f64::NAN;
    }
    f
}
