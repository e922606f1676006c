//! The boundary between the simulation and its front ends: [`SphPlugin`] matches the scene's
//! dimension once, here, and installs a [`SimHandle`], one type whose methods hide the
//! dimension (checkpoints, summary, frames for the window, particle counts, exports). The host,
//! the CLI, the bench and the validation cases go through it and never name `D`.

use crate::output::checkpoint::{self, Checkpoint};
use crate::output::export::{self, ExportPlugin, Summary};
use crate::sandbox::frame::Frame;
use crate::scene::{FrameFormat, SceneSpec};
use crate::sim::SphState;
use crate::sim::plugin::SphCorePlugin;
use bevy::app::{TaskPoolOptions, TaskPoolPlugin};
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use std::path::Path;
use std::sync::Arc;

/// What a front end may do with a simulation, whatever its dimension.
pub trait Simulation: Send + Sync + 'static {
    fn dimension(&self) -> usize;
    /// Adds the dimension's core schedule for `scene` to `app`.
    fn install(&self, app: &mut App, scene: SceneSpec);
    /// Particles `scene` generates (fluid and boundary), without an app.
    fn count_particles(&self, scene: &SceneSpec) -> usize;
    /// Particles in the app's core state.
    fn particles(&self, world: &World) -> usize;
    /// Hash of the particle state (equal hashes: bitwise-identical runs).
    fn state_hash(&self, world: &World) -> u64;
    /// The whole run state as checkpoint bytes.
    fn encode(&self, world: &mut World) -> std::io::Result<Vec<u8>>;
    /// Writes the checkpoint file into `dir`.
    fn write_checkpoint(&self, world: &mut World, dir: &Path) -> std::io::Result<()>;
    /// Puts a decoded checkpoint into the app.
    fn restore(&self, ck: Checkpoint, world: &mut World) -> Result<(), String>;
    /// Puts the run's stages on the GPU (src/gpu/), or says in one line why it cannot.
    fn attach_gpu(&self, world: &mut World) -> Result<(), String>;
    /// What runs the simulation (the CPU, or the GPU and its adapter).
    fn device_report(&self, world: &World) -> crate::sim::device::DeviceReport;
    /// A run on a device: the host copy brought up to date (nothing on the CPU).
    fn sync_to_host(&self, world: &mut World);
    /// Wall seconds a run on a device has spent moving state to and from it (0 on the CPU).
    fn transfer_seconds(&self, world: &World) -> f64;
    /// Frames written at the scene's output interval into `dir`.
    fn add_export(&self, app: &mut App, dir: &Path, format: FrameFormat);
    fn summary(&self, world: &World, wall_time_s: f64) -> Summary;
    /// Probe CSVs, the scene as run and `summary.json`.
    fn write_final_outputs(
        &self,
        world: &mut World,
        dir: &Path,
        wall_time_s: f64,
    ) -> std::io::Result<Summary>;
    /// A picture of the current state for the window.
    fn frame(&self, world: &mut World) -> Frame;
    /// Rebuilds the scheme from `scene` in place (live parameters), keeping the solids' motion.
    fn apply_scheme(&self, world: &mut World, scene: &SceneSpec);
    /// Pressure and velocity roughness of the current state and the particles measured
    /// (`core::roughness`), counting particles with fewer than half a full support's lattice
    /// neighbours as free surface (the seed paper's claim, `sluice seed`).
    fn roughness(&self, world: &World) -> (f64, f64, usize);
}

/// The simulation of one dimension.
struct Core<const D: usize>;

impl<const D: usize> Simulation for Core<D> {
    fn dimension(&self) -> usize {
        D
    }
    fn install(&self, app: &mut App, scene: SceneSpec) {
        app.add_plugins(SphCorePlugin::<D> { scene });
    }
    fn count_particles(&self, scene: &SceneSpec) -> usize {
        crate::scene::build::build_particles::<D>(scene).0.len()
    }
    fn particles(&self, world: &World) -> usize {
        world.resource::<SphState<D>>().particles.len()
    }
    fn state_hash(&self, world: &World) -> u64 {
        checkpoint::state_hash(world.resource::<SphState<D>>())
    }
    fn encode(&self, world: &mut World) -> std::io::Result<Vec<u8>> {
        checkpoint::encode::<D>(world)
    }
    fn write_checkpoint(&self, world: &mut World, dir: &Path) -> std::io::Result<()> {
        checkpoint::write::<D>(world, dir)
    }
    fn device_report(&self, world: &World) -> crate::sim::device::DeviceReport {
        crate::sim::device::report::<D>(world)
    }
    fn sync_to_host(&self, world: &mut World) {
        crate::sim::host_copy::sync_to_host::<D>(world)
    }
    fn transfer_seconds(&self, world: &World) -> f64 {
        world
            .get_resource::<crate::sim::device::OnDevice<D>>()
            .map_or(0.0, |d| d.stages.transfers().1)
    }
    fn attach_gpu(&self, world: &mut World) -> Result<(), String> {
        #[cfg(feature = "gpu")]
        {
            let scene = world.resource::<crate::sim::ActiveScene>().0.clone();
            crate::gpu::attach::<D>(world, &scene)
        }
        #[cfg(not(feature = "gpu"))]
        {
            let _ = world;
            Err("this build has no GPU solver (build it with `--features gpu`)".into())
        }
    }
    fn restore(&self, ck: Checkpoint, world: &mut World) -> Result<(), String> {
        ck.restore::<D>(world)
    }
    fn add_export(&self, app: &mut App, dir: &Path, format: FrameFormat) {
        app.add_plugins(ExportPlugin::<D> {
            dir: dir.to_owned(),
            format,
        });
    }
    fn summary(&self, world: &World, wall_time_s: f64) -> Summary {
        export::summary::<D>(world, wall_time_s)
    }
    fn write_final_outputs(
        &self,
        world: &mut World,
        dir: &Path,
        wall_time_s: f64,
    ) -> std::io::Result<Summary> {
        export::write_final_outputs::<D>(world, dir, wall_time_s)
    }
    fn frame(&self, world: &mut World) -> Frame {
        crate::sandbox::frame::frame_of::<D>(world)
    }
    fn apply_scheme(&self, world: &mut World, scene: &SceneSpec) {
        crate::sim::plugin::apply_scheme::<D>(world, scene)
    }
    fn roughness(&self, world: &World) -> (f64, f64, usize) {
        // It reads the host's neighbour lists, which a device run does not keep up to date.
        assert!(
            !world.contains_resource::<crate::sim::device::OnDevice<D>>(),
            "roughness reads the CPU's neighbour lists: not of a run on a device"
        );
        let st = world.resource::<SphState<D>>();
        // Half the fluid neighbours of a full lattice support: fewer means a free surface.
        let r = st.scheme.kernel.support() / st.dx;
        let full = match D {
            1 => 2.0 * r,
            2 => std::f32::consts::PI * r * r,
            _ => 4.0 / 3.0 * std::f32::consts::PI * r * r * r,
        };
        crate::core::roughness::roughness(
            &st.particles,
            &crate::sim::binning::lists_with_records(st),
            &st.scheme.kernel,
            (0.5 * full) as usize,
        )
    }
}

/// The simulation for a scene of dimension `d`: the one place a runtime dimension becomes a
/// type. Scenes are validated to 1..=3 on load; anything else is an error, never a fallback.
pub fn for_dimension(d: usize) -> Result<Arc<dyn Simulation>, String> {
    match d {
        1 => Ok(Arc::new(Core::<1>)),
        2 => Ok(Arc::new(Core::<2>)),
        3 => Ok(Arc::new(Core::<3>)),
        d => Err(format!("a scene has dimension 1, 2 or 3, not {d}")),
    }
}

/// The app's simulation, as [`SphPlugin`] installed it.
#[derive(Resource, Clone)]
pub struct SimHandle(pub Arc<dyn Simulation>);

/// The simulation of the app whose world this is (cheap: an `Arc`).
pub fn sim(world: &World) -> Arc<dyn Simulation> {
    world.resource::<SimHandle>().0.clone()
}

/// Everything the simulation needs, for the scene's dimension. Front ends add their own plugins.
pub struct SphPlugin {
    pub scene: SceneSpec,
}

impl Plugin for SphPlugin {
    fn build(&self, app: &mut App) {
        // Loaded scenes are validated; a hand-built one with a bad dimension stops here with why.
        let core = for_dimension(self.scene.dimension).unwrap_or_else(|e| panic!("{e}"));
        core.install(app, self.scene.clone());
        app.insert_resource(SimHandle(core));
    }
}

/// A windowless app running `scene`: every `update` runs exactly one fixed step, i.e. one
/// advection step, as fast as the machine allows.
pub fn headless_app(scene: SceneSpec, threads: Option<usize>) -> App {
    headless_app_across(scene, threads, None)
}

/// [`headless_app`] as this process's part of a run split across `ranks` (`None`: the whole
/// run here).
pub fn headless_app_across(
    scene: SceneSpec,
    threads: Option<usize>,
    ranks: Option<crate::parallel::Ranks>,
) -> App {
    headless_app_on(scene, threads, ranks, crate::sim::device::DeviceKind::Cpu)
}

/// [`headless_app_across`] with its stages on `device`; where the GPU was asked for and cannot
/// run the scene, the app holds a [`crate::sim::device::DeviceFallback`] saying why (and runs
/// on the CPU: the caller decides whether that is an error).
pub fn headless_app_on(
    scene: SceneSpec,
    threads: Option<usize>,
    ranks: Option<crate::parallel::Ranks>,
    device: crate::sim::device::DeviceKind,
) -> App {
    let n = crate::sim::app::thread_budget(threads);
    let mut app = App::new();
    app.add_plugins(MinimalPlugins.set(TaskPoolPlugin {
        task_pool_options: TaskPoolOptions::with_num_threads(n),
    }))
    .insert_resource(TimeUpdateStrategy::FixedTimesteps(1));
    let split = ranks.is_some();
    if let Some(r) = ranks {
        app.insert_resource(r);
    }
    app.add_plugins(SphPlugin { scene });
    put_on_device(&mut app, device);
    // A split run's systems run in order on this thread: a rank waiting at an exchange must
    // not hold a task-pool thread that another rank's system (in-process ranks) needs, and
    // collective calls never run side by side.
    if split {
        crate::sim::app::run_schedules_on_this_thread(&mut app);
    }
    app
}

/// The GPU adapter this machine offers: its name and whether it is a software one; why not
/// where there is none (or the build has no GPU solver).
pub fn gpu_adapter() -> Result<(String, bool), String> {
    #[cfg(feature = "gpu")]
    {
        crate::gpu::adapter().map(|a| (a.name, a.software))
    }
    #[cfg(not(feature = "gpu"))]
    {
        Err("this build has no GPU solver (build it with `--features gpu`)".into())
    }
}

/// Puts `app`'s run on `device`. Where the GPU cannot take it the run stays on the CPU and the
/// app holds a [`crate::sim::device::DeviceFallback`] with the reason (a headless `--device gpu`
/// run stops with it; the window shows it and goes on).
pub fn put_on_device(app: &mut App, device: crate::sim::device::DeviceKind) {
    if device != crate::sim::device::DeviceKind::Gpu {
        return;
    }
    if let Err(why) = sim(app.world()).attach_gpu(app.world_mut()) {
        app.insert_resource(crate::sim::device::DeviceFallback(why));
    }
}
