//! `SphPlugin`: the ordered system sets of one advection step in `FixedUpdate`, the acoustic
//! sub-step schedule run inside it, and one plugin per optional effect.
//!
//! Each `FixedUpdate` run is one advection step:
//! 1. [`SphSystems::Prepare`] — solid entities' velocities into the core (and onto their
//!    boundary particles with `ObstacleMotion`).
//! 2. [`SphSystems::Bin`] — counting sort into cells, neighbour lists, Δt_adv.
//! 3. [`SphSystems::Density`] — density reinitialisation, kernel correction matrices.
//! 4. [`SphSystems::Forces`] — forces held over the step (viscosity).
//! 5. [`SphSystems::Integrate`] — acoustic sub-steps: runs [`AcousticSchedule`] until Δt_adv is used.
//! 6. [`SphSystems::Diagnostics`] — clock, probes, guard.
//! 7. [`SphSystems::Writeback`] — solid offsets into their entities; particle states into theirs
//!    on the steps a `ParticleMirror` asks for.
//!
//! [`AcousticSchedule`] orders [`AcousticSystems`]: half kick of ρ and the equation of state,
//! momentum rates (Riemann p*; energy), body forces, velocity kick and half drift, continuity
//! rates (Riemann u*) with the new velocity, second half kick of ρ and half drift.

use super::effects::EffectPlugins;
use super::entities::{
    particle_mirror_due, solid_velocities_into_core, spawn_entities, write_back_particles,
    write_back_solids,
};
use super::probes::{ProbeClock, sample_probes};
use super::stages::*;
use super::state::*;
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

/// Everything the simulation needs, for the scene's dimension. Front ends add their own plugins.
pub struct SphPlugin {
    pub scene: SceneSpec,
}

impl Plugin for SphPlugin {
    fn build(&self, app: &mut App) {
        match self.scene.dimension {
            1 => app.add_plugins(SphCorePlugin::<1> {
                scene: self.scene.clone(),
            }),
            2 => app.add_plugins(SphCorePlugin::<2> {
                scene: self.scene.clone(),
            }),
            3 => app.add_plugins(SphCorePlugin::<3> {
                scene: self.scene.clone(),
            }),
            d => panic!("validated scenes have dimension 1..3, got {d}"),
        };
    }
}

/// The dimension-specific core schedule.
pub struct SphCorePlugin<const D: usize> {
    pub scene: SceneSpec,
}

/// Systems of the step run only while the simulation is running.
pub fn sim_running(status: Res<SimStatus>) -> bool {
    *status == SimStatus::Running
}

impl<const D: usize> Plugin for SphCorePlugin<D> {
    fn build(&self, app: &mut App) {
        let scene = self.scene.clone();
        app.insert_resource(new_state::<D>(&scene))
            .insert_resource(SimClock {
                end_time: scene.end_time,
                ..default()
            })
            .init_resource::<SimStatus>()
            .init_resource::<StageTimers>()
            .init_resource::<WorkCounters>()
            .init_resource::<SubstepDt>()
            .insert_resource(ActiveScene(scene.clone()))
            .init_schedule(AcousticSchedule)
            .configure_sets(
                FixedUpdate,
                (
                    SphSystems::Prepare,
                    SphSystems::Bin,
                    SphSystems::Density,
                    SphSystems::Forces,
                    SphSystems::Integrate,
                    SphSystems::Diagnostics,
                    SphSystems::Writeback,
                )
                    .chain()
                    .run_if(sim_running),
            )
            .configure_sets(
                FixedUpdate,
                (DensitySystems::Reinitialise, DensitySystems::Correct)
                    .chain()
                    .in_set(SphSystems::Density),
            )
            .configure_sets(
                AcousticSchedule,
                (
                    AcousticSystems::Pressure,
                    AcousticSystems::Momentum,
                    AcousticSystems::BodyForces,
                    AcousticSystems::Kick,
                    AcousticSystems::Continuity,
                    AcousticSystems::Finish,
                )
                    .chain(),
            )
            .init_resource::<ProbeClock>()
            .add_systems(Startup, spawn_entities::<D>)
            .add_systems(
                PostStartup,
                (
                    crate::output::checkpoint::refill_probes,
                    sample_probes::<D>,
                    record_initial_energy::<D>,
                )
                    .chain(),
            )
            .add_systems(
                FixedUpdate,
                (
                    solid_velocities_into_core::<D>.in_set(SphSystems::Prepare),
                    bin_and_list::<D>.in_set(SphSystems::Bin),
                    run_acoustic_substeps::<D>.in_set(SphSystems::Integrate),
                    (advance_clock::<D>, guard::<D>, sample_probes::<D>)
                        .chain()
                        .in_set(SphSystems::Diagnostics),
                    write_back_solids::<D>.in_set(SphSystems::Writeback),
                    write_back_particles::<D>
                        .run_if(particle_mirror_due)
                        .in_set(SphSystems::Writeback),
                ),
            )
            .add_systems(
                AcousticSchedule,
                (
                    half_kick_density_and_pressure::<D>.in_set(AcousticSystems::Pressure),
                    riemann_momentum::<D>.in_set(AcousticSystems::Momentum),
                    kick_velocity_half_drift::<D>.in_set(AcousticSystems::Kick),
                    riemann_continuity::<D>.in_set(AcousticSystems::Continuity),
                    half_kick_density_half_drift::<D>.in_set(AcousticSystems::Finish),
                ),
            )
            .add_plugins(EffectPlugins::<D>::for_scene(&scene));
    }
}
