//! The schedule's vocabulary: the ordered system sets of an advection step, the acoustic
//! sub-step schedule and its sets, and the resources every stage reads. `plugin.rs` assembles
//! them; stages, effects, entities and probes place their systems by these names.

use super::state::SimStatus;
use crate::scene::SceneSpec;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;

/// The steps of one advection step, in order.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SphSystems {
    Prepare,
    Bin,
    Density,
    Forces,
    Integrate,
    Diagnostics,
    Writeback,
}

/// Order inside [`SphSystems::Density`]: summation first, then correction matrices from it.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DensitySystems {
    Reinitialise,
    Correct,
}

/// One acoustic sub-step (position-Verlet), run several times per advection step.
#[derive(ScheduleLabel, Clone, Debug, PartialEq, Eq, Hash)]
pub struct AcousticSchedule;

/// The pieces of an acoustic sub-step, in order.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AcousticSystems {
    /// ρ += ½Δt·dρ/dt, then p, c from the equation of state.
    Pressure,
    /// dv/dt from the interface pressure p* (and de/dt for gases).
    Momentum,
    /// Gravity added to dv/dt.
    BodyForces,
    /// v += Δt·dv/dt, x += ½Δt·v.
    Kick,
    /// dρ/dt from the interface velocity u*, with the new velocities.
    Continuity,
    /// ρ += ½Δt·dρ/dt, x += ½Δt·v.
    Finish,
}

/// The scene being simulated (as loaded, after overrides).
#[derive(Resource, Clone, Debug)]
pub struct ActiveScene(pub SceneSpec);

/// Δt of the acoustic sub-step being taken.
#[derive(Resource, Default, Clone, Copy, Debug)]
pub struct SubstepDt(pub f32);

/// The largest c + |v| of a fluid particle as the last sub-step's final sweep left it (`None`
/// before a step's first sub-step): the next sub-step's Δt without a pass of its own. Read only
/// in one process with a fixed h; a split run refreshes its halo after that sweep and measures
/// afresh.
#[derive(Resource, Default, Clone, Copy, Debug)]
pub struct SubstepSignal(pub Option<f32>);

/// How the ranks of a split run agree on a time step: each proposes its own, all take the
/// smallest. Absent in one process (the step is the process's own).
#[derive(Resource, Clone)]
pub struct AgreeOnStep(pub std::sync::Arc<dyn Fn(f64) -> f64 + Send + Sync>);

/// The particles this process counts in the work counters (`particle_steps`): a split run's
/// owned ones, not its halo copies. Absent in one process (all of them).
#[derive(Resource, Clone, Copy, Debug, Default)]
pub struct CountedParticles {
    pub all: u64,
    pub fluid: u64,
}

/// Systems of the step run only while the simulation is running.
pub fn sim_running(status: Res<SimStatus>) -> bool {
    *status == SimStatus::Running
}
