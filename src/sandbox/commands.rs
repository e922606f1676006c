//! What a front end can ask of the simulation host.

use crate::scene::{Effect, ObstacleSpec, SceneSpec};
use bevy::prelude::Message;
use std::path::PathBuf;

/// A live parameter change, applied to the running simulation without restarting it.
#[derive(Clone, Debug, PartialEq)]
pub enum Param {
    /// Dynamic viscosity μ [Pa·s].
    Viscosity(f64),
    /// Gravity vector [m/s²] (its magnitude also sets the hydrostatic wall pressure).
    Gravity(Vec<f64>),
    /// Artificial sound speed c0 [m/s].
    SoundSpeed(f64),
    /// CFL number of the advection step.
    CflAdvection(f64),
    /// CFL number of the acoustic sub-step.
    CflAcoustic(f64),
    /// The low-dissipation limiter on (η = 3) or full Riemann dissipation.
    Limiter(bool),
}

/// Commands from the panel, the keyboard, the mouse and the file watcher.
#[derive(Message, Clone, Debug)]
pub enum SandboxCommand {
    Play,
    Pause,
    TogglePause,
    /// One advection step, then pause.
    Step,
    /// Restart the (edited) scene from t = 0.
    Reset,
    /// Wanted ratio of simulated to wall time.
    SetSpeed(f64),
    Set(Param),
    /// Add or remove an effect's systems; the particle state carries over.
    SetEffect(Effect, bool),
    /// Add an obstacle (restarts the scene with it).
    AddObstacle(ObstacleSpec),
    /// Delete the obstacle with this index in `scene.obstacles` (restarts the scene).
    DeleteObstacle(usize),
    /// Drag the obstacle with this index toward a displacement from its start position [m].
    Drag {
        obstacle: usize,
        target: Vec<f64>,
    },
    EndDrag,
    /// Write the edited scene (obstacles where they were dragged) to a RON file.
    Save(PathBuf),
    /// Restart the (edited) scene at this particle spacing [m] (the panel's resolution control).
    SetSpacing(f64),
    /// Show this particle (by id) in the inspector, or none. The host reads it from the
    /// particle's entity.
    Inspect(Option<u32>),
    /// Run on this device from here on (the state carries over): the GPU where it can run the
    /// scene (on a software adapter too), else the CPU with the reason.
    SetDevice(crate::sim::device::DeviceKind),
    /// Replace the scene (scene picker, or the open file changed on disk).
    Load {
        scene: Box<SceneSpec>,
        path: Option<PathBuf>,
    },
}
