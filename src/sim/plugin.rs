//! `SphCorePlugin<D>` (installed by `session::SphPlugin`): the ordered system sets of one
//! advection step in `FixedUpdate`, the acoustic sub-step schedule run inside it, and one plugin
//! per optional effect.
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
    particle_mirror_due, solids_into_core, spawn_entities, write_back_particles, write_back_solids,
};
use super::probes::{ProbeClock, sample_probes};
use super::sets::*;
use super::stages::*;
use super::state::*;
use crate::parallel::Ranks;
use crate::parallel::plugin::DecompositionPlugin;
use crate::scene::SceneSpec;
use bevy::prelude::*;

/// The dimension-specific core schedule.
pub struct SphCorePlugin<const D: usize> {
    pub scene: SceneSpec,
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
            .init_resource::<SubstepSignal>()
            .insert_resource(ActiveScene(scene.clone()))
            .init_schedule(AcousticSchedule)
            // The sub-step's systems form one chain, so a thread pool has nothing to run beside
            // them; on the calling thread they reach the core's rayon loops without a hand-off
            // (`run_acoustic_substeps`).
            .edit_schedule(AcousticSchedule, |s| {
                s.set_executor(bevy::ecs::schedule::SingleThreadedExecutor::new());
            })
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
                    super::probes::refill_probes,
                    sample_probes::<D>,
                    record_initial_energy::<D>,
                )
                    .chain(),
            )
            .add_systems(
                FixedUpdate,
                (
                    solids_into_core::<D>.in_set(SphSystems::Prepare),
                    bin_and_list::<D>.in_set(SphSystems::Bin),
                    run_acoustic_substeps::<D>.in_set(SphSystems::Integrate),
                    (
                        advance_clock::<D>,
                        super::host_copy::sync_when_due::<D>,
                        super::wall_fill::record_wall_fill::<D>,
                        guard::<D>,
                        sample_probes::<D>,
                    )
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
        // A run split across ranks: the same schedule plus the exchanges.
        if let Some(ranks) = app.world().get_resource::<Ranks>().cloned() {
            app.add_plugins(DecompositionPlugin::<D> {
                scene,
                ranks,
                _dim: std::marker::PhantomData,
            });
        }
    }
}

/// Rebuilds the scheme from `scene` in place, keeping the solids' current motion.
pub fn apply_scheme<const D: usize>(world: &mut World, scene: &SceneSpec) {
    let mut st = world.resource_mut::<SphState<D>>();
    let solids = std::mem::take(&mut st.scheme.solids);
    let mut scheme = crate::scene::build::scheme::<D>(scene, &st.solids);
    scheme.solids = solids;
    st.scheme = scheme;
    world.resource_mut::<crate::sim::ActiveScene>().0 = scene.clone();
}
