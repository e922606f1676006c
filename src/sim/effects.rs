//! One plugin per optional effect. A scene that does not name an effect never gets its systems,
//! so it pays nothing for it (see `tests/schedule_effects.rs`).

use super::sets::{AcousticSchedule, AcousticSystems, DensitySystems, SphSystems};
use super::device::OnDevice;
use super::state::*;
use crate::core::correction::update_correction;
use crate::core::integrate::{add_body_force, update_pressure};
use crate::core::particles::Kind;
use crate::core::energy_rates::energy_rates;
use crate::core::smoothing::solve_smoothing_lengths;
use crate::core::summation::reinitialise_density;
use crate::core::turbulence::update_eddy_viscosity;
use crate::core::vector::{Mat, Vect};
use crate::core::viscosity::viscous_acceleration;
use crate::scene::{Effect, SceneSpec};
use bevy::prelude::*;
use std::marker::PhantomData;
use std::time::Instant;

/// What an effect brings to an app: its systems (its `Plugin`) and the particle data only it
/// writes. One list, [`plugin_for`], maps each [`Effect`] to its plugin; scheduling, the data
/// reset and `effect_systems::systems_of` all go through it.
pub trait EffectPlugin<const D: usize>: Send + Sync + 'static {
    /// Adds the effect's systems to `app`.
    fn install(&self, app: &mut App);
    /// Resets what only this effect writes, for a run that goes on without it.
    fn clear_data(&self, _st: &mut SphState<D>) {}
}

macro_rules! effect_plugin {
    ($(#[$doc:meta])* $name:ident $(, clears: $clear:expr)?) => {
        $(#[$doc])*
        pub struct $name<const D: usize>;
        impl<const D: usize> EffectPlugin<D> for $name<D> {
            fn install(&self, app: &mut App) {
                app.add_plugins($name::<D>);
            }
            $(fn clear_data(&self, st: &mut SphState<D>) {
                let clear: fn(&mut SphState<D>) = $clear;
                clear(st)
            })?
        }
    };
}

effect_plugin!(
    /// Gravity as a body force in every acoustic sub-step (it also enters the wall pressure).
    GravityPlugin
);
effect_plugin!(
    /// Laminar viscosity, evaluated once per advection step. Its held acceleration `acc_prior`
    /// is zeroed without it (else the last one would be added every sub-step).
    ViscosityPlugin,
    clears: |st| st.particles.acc_prior.iter_mut().for_each(|a| *a = Vect::ZERO)
);
effect_plugin!(
    /// Kernel gradient correction matrices for the continuity equation (the identity without).
    KernelCorrectionPlugin,
    clears: |st| st.particles.correction.iter_mut().for_each(|b| *b = Mat::IDENTITY)
);
effect_plugin!(
    /// Free-surface density reinitialisation by summation, once per advection step.
    DensityReinitialisationPlugin
);
effect_plugin!(
    /// Internal-energy equation (ideal gases); its rate de/dt is zeroed without it.
    EnergyEquationPlugin,
    clears: |st| st.particles.energy_rate.iter_mut().for_each(|d| *d = 0.0)
);
effect_plugin!(
    /// Particle shifting toward uniform spacing, once per advection step after the sub-steps.
    ParticleShiftingPlugin
);
effect_plugin!(
    /// Liquid pressure floored at `fluid.pressure_floor` after every equation-of-state update.
    PressureFloorPlugin
);
effect_plugin!(
    /// Smoothing lengths solved with the summation density once per advection step; without
    /// it every particle has the kernel's h and Ω = 1.
    AdaptiveSmoothingLengthPlugin,
    clears: |st| {
        let h = st.scheme.kernel.h;
        st.particles.set_smoothing_length(h)
    }
);
effect_plugin!(
    /// The Smagorinsky eddy viscosity of each fluid particle, once per advection step before
    /// the viscous term that adds it; zeroed without it (else the last one would be kept).
    TurbulencePlugin,
    clears: |st| st.particles.eddy_viscosity.iter_mut().for_each(|n| *n = 0.0)
);
effect_plugin!(
    /// Prescribed motion of obstacles: their boundary particles carry the body's velocity.
    ObstacleMotionPlugin
);
effect_plugin!(
    /// The air of a two-phase run: its particles are built with the scene and its pairs solved
    /// in the core (src/core/phases.rs); the plugin keeps them near a lattice once per advection
    /// step.
    AirPlugin
);

/// The plugin of `effect`: the one place an effect is tied to its systems and data.
pub fn plugin_for<const D: usize>(effect: Effect) -> Box<dyn EffectPlugin<D>> {
    match effect {
        Effect::Gravity => Box::new(GravityPlugin::<D>),
        Effect::Viscosity => Box::new(ViscosityPlugin::<D>),
        Effect::KernelCorrection => Box::new(KernelCorrectionPlugin::<D>),
        Effect::DensityReinitialisation => Box::new(DensityReinitialisationPlugin::<D>),
        Effect::EnergyEquation => Box::new(EnergyEquationPlugin::<D>),
        Effect::ObstacleMotion => Box::new(ObstacleMotionPlugin::<D>),
        Effect::ParticleShifting => Box::new(ParticleShiftingPlugin::<D>),
        Effect::PressureFloor => Box::new(PressureFloorPlugin::<D>),
        Effect::AdaptiveSmoothingLength => Box::new(AdaptiveSmoothingLengthPlugin::<D>),
        Effect::Turbulence => Box::new(TurbulencePlugin::<D>),
        Effect::Air => Box::new(AirPlugin::<D>),
    }
}

impl<const D: usize> Plugin for GravityPlugin<D> {
    fn build(&self, app: &mut App) {
        app.add_systems(
            AcousticSchedule,
            apply_gravity::<D>.in_set(AcousticSystems::BodyForces),
        );
    }
}

impl<const D: usize> Plugin for ViscosityPlugin<D> {
    fn build(&self, app: &mut App) {
        app.add_systems(FixedUpdate, viscous_forces::<D>.in_set(SphSystems::Forces));
    }
}

impl<const D: usize> Plugin for KernelCorrectionPlugin<D> {
    fn build(&self, app: &mut App) {
        app.add_systems(
            FixedUpdate,
            kernel_correction::<D>.in_set(DensitySystems::Correct),
        );
    }
}

impl<const D: usize> Plugin for TurbulencePlugin<D> {
    fn build(&self, app: &mut App) {
        // In the correction's set, after it (the gradient uses B_i): a split run refreshes its
        // halo copies after this set, so every neighbour's ν_t is its owner's.
        app.add_systems(
            FixedUpdate,
            eddy_viscosity::<D>
                .in_set(DensitySystems::Correct)
                .after(kernel_correction::<D>),
        );
    }
}

impl<const D: usize> Plugin for DensityReinitialisationPlugin<D> {
    fn build(&self, app: &mut App) {
        app.add_systems(
            FixedUpdate,
            density_reinitialisation::<D>.in_set(DensitySystems::Reinitialise),
        );
    }
}

impl<const D: usize> Plugin for AdaptiveSmoothingLengthPlugin<D> {
    fn build(&self, app: &mut App) {
        app.add_systems(
            FixedUpdate,
            adaptive_smoothing_length::<D>.in_set(DensitySystems::Reinitialise),
        );
    }
}

impl<const D: usize> Plugin for EnergyEquationPlugin<D> {
    fn build(&self, app: &mut App) {
        // After every force of the sub-step is known, before the kick: the energy rate uses the
        // sub-step's mean velocity (src/core/energy_rates.rs).
        app.add_systems(
            AcousticSchedule,
            energy_equation::<D>
                .in_set(AcousticSystems::Kick)
                .before(super::stages::kick_velocity_half_drift::<D>),
        );
    }
}

impl<const D: usize> Plugin for PressureFloorPlugin<D> {
    fn build(&self, app: &mut App) {
        app.add_systems(
            AcousticSchedule,
            floor_liquid_pressure::<D>
                .in_set(AcousticSystems::Pressure)
                .after(super::stages::half_kick_density_and_pressure::<D>),
        );
    }
}

impl<const D: usize> Plugin for ObstacleMotionPlugin<D> {
    fn build(&self, app: &mut App) {
        app.add_systems(
            FixedUpdate,
            (
                prescribe_solid_velocities::<D>
                    .in_set(SphSystems::Prepare)
                    .after(super::entities::solids_into_core::<D>),
                track_solid_offsets::<D>.in_set(SphSystems::Diagnostics),
            ),
        );
    }
}

impl<const D: usize> Plugin for AirPlugin<D> {
    fn build(&self, app: &mut App) {
        app.add_systems(
            FixedUpdate,
            super::shifting_systems::regularise_air::<D>
                .in_set(SphSystems::Integrate)
                .after(super::stages::run_acoustic_substeps::<D>),
        );
    }
}

impl<const D: usize> Plugin for ParticleShiftingPlugin<D> {
    fn build(&self, app: &mut App) {
        app.add_systems(
            FixedUpdate,
            super::shifting_systems::shift_toward_uniform_spacing::<D>
                .in_set(SphSystems::Integrate)
                .after(super::stages::run_acoustic_substeps::<D>),
        );
    }
}

/// Resets the particle data that only an effect writes, for every effect not in `effects`:
/// an effect's data must not outlive its plugin. Called when a checkpoint is restored into an
/// app (the sandbox toggles effects by rebuilding from one).
pub fn clear_data_of_absent_effects<const D: usize>(st: &mut SphState<D>, effects: &[Effect]) {
    for e in Effect::ALL.into_iter().filter(|e| !effects.contains(e)) {
        plugin_for::<D>(e).clear_data(st);
    }
}

/// The effect plugins a scene names.
pub struct EffectPlugins<const D: usize> {
    effects: Vec<Effect>,
    _dim: PhantomData<[(); D]>,
}

impl<const D: usize> EffectPlugins<D> {
    pub fn for_scene(scene: &SceneSpec) -> Self {
        let mut effects = scene.effects.clone();
        effects.sort();
        effects.dedup();
        Self {
            effects,
            _dim: PhantomData,
        }
    }
}

impl<const D: usize> Plugin for EffectPlugins<D> {
    fn build(&self, app: &mut App) {
        for &e in &self.effects {
            plugin_for::<D>(e).install(app);
        }
    }
}

fn apply_gravity<const D: usize>(mut st: ResMut<SphState<D>>, dev: Option<Res<OnDevice<D>>>) {
    // On a device the momentum pass adds it (one dispatch fewer per sub-step).
    if dev.is_some() {
        return;
    }
    let g = st.scheme.gravity;
    add_body_force(&mut st.particles, g);
}

fn viscous_forces<const D: usize>(
    mut st: ResMut<SphState<D>>,
    mut timers: ResMut<StageTimers>,
    mut work: ResMut<WorkCounters>,
    dev: Option<ResMut<OnDevice<D>>>,
) {
    let t0 = Instant::now();
    if let Some(mut dev) = dev {
        dev.stages.viscosity();
        return timers.add(Stage::Forces, t0);
    }
    let st = &mut *st;
    work.viscous_pairs += viscous_acceleration(&mut st.particles, &st.neighbours, &st.scheme);
    timers.add(Stage::Forces, t0);
}

fn kernel_correction<const D: usize>(
    mut st: ResMut<SphState<D>>,
    mut timers: ResMut<StageTimers>,
    mut work: ResMut<WorkCounters>,
    dev: Option<ResMut<OnDevice<D>>>,
) {
    let t0 = Instant::now();
    if let Some(mut dev) = dev {
        dev.stages.correct_kernel();
        return timers.add(Stage::Density, t0);
    }
    let st = &mut *st;
    work.correction_pairs += update_correction(&mut st.particles, &st.neighbours, &st.scheme.kernel);
    timers.add(Stage::Density, t0);
}

fn eddy_viscosity<const D: usize>(
    mut st: ResMut<SphState<D>>,
    mut timers: ResMut<StageTimers>,
    mut work: ResMut<WorkCounters>,
) {
    let t0 = Instant::now();
    let st = &mut *st;
    work.viscous_pairs += update_eddy_viscosity(&mut st.particles, &st.neighbours, &st.scheme);
    timers.add(Stage::Forces, t0);
}

fn density_reinitialisation<const D: usize>(
    mut st: ResMut<SphState<D>>,
    mut timers: ResMut<StageTimers>,
    mut work: ResMut<WorkCounters>,
    dev: Option<ResMut<OnDevice<D>>>,
) {
    let t0 = Instant::now();
    if let Some(mut dev) = dev {
        dev.stages.reinitialise_density();
        return timers.add(Stage::Density, t0);
    }
    let st = &mut *st;
    work.reinitialisation_pairs +=
        reinitialise_density(&mut st.particles, &st.neighbours, &st.scheme);
    update_pressure(&mut st.particles, &st.scheme);
    timers.add(Stage::Density, t0);
}

/// Solves h, ρ and Ω of every fluid particle on the grid just built, rebinning with larger cells
/// when a support outgrows them, then rebuilds the lists with the new h (the bin stage's lists
/// were built with the previous step's h).
fn adaptive_smoothing_length<const D: usize>(
    mut st: ResMut<SphState<D>>,
    mut timers: ResMut<StageTimers>,
    mut work: ResMut<WorkCounters>,
    clock: Res<SimClock>,
    mut status: ResMut<SimStatus>,
) {
    let t0 = Instant::now();
    let st = &mut *st;
    let eta = st
        .scheme
        .adaptive_eta
        .expect("the plugin is added only for scenes that name AdaptiveSmoothingLength");
    // Each rebinning lets h grow by up to 2.5× (×2 per Newton step within cells 1.25× the
    // largest support): ten are a factor 10⁴, far beyond any gas that still has neighbours. A
    // particle alone in its domain has no solution h and would grow without end.
    const MAX_REBINS: usize = 10;
    let mut rebins = 0;
    loop {
        let report = solve_smoothing_lengths(&mut st.particles, &st.grid, &st.scheme, eta);
        if report.outgrown == 0 {
            break;
        }
        if rebins == MAX_REBINS {
            let p = &st.particles;
            let i = (0..p.len())
                .filter(|&i| p.kind[i].is_fluid())
                .max_by(|&a, &b| p.h[a].total_cmp(&p.h[b]))
                .unwrap_or(0);
            *status = SimStatus::Failed(format!(
                "adaptive smoothing length after advection step {} ({}): particle id {} at {:?} finds no neighbours; its h grew to {} (×{:.0} the scene's) without a solution",
                clock.advection_steps,
                clock.time_text(),
                p.id[i],
                p.pos[i].0,
                p.h[i],
                p.h[i] / st.scheme.kernel.h
            ));
            break;
        }
        super::binning::rebin(st);
        rebins += 1;
    }
    update_pressure(&mut st.particles, &st.scheme);
    super::binning::rebuild_neighbours(st);
    work.neighbour_pairs += st.neighbours.pair_count() as u64;
    work.reinitialisation_pairs += st.neighbours.pair_count() as u64;
    timers.add(Stage::Density, t0);
}

fn floor_liquid_pressure<const D: usize>(mut st: ResMut<SphState<D>>) {
    let st = &mut *st;
    if !st.scheme.eos.is_gas() {
        crate::core::integrate::floor_pressure(
            &mut st.particles,
            &st.scheme.eos,
            st.scheme.pressure_floor,
        );
    }
}

fn energy_equation<const D: usize>(
    mut st: ResMut<SphState<D>>,
    mut work: ResMut<WorkCounters>,
    dt: Res<super::sets::SubstepDt>,
) {
    let st = &mut *st;
    work.energy_pairs +=
        energy_rates(&mut st.particles, &st.neighbours, &st.scheme, dt.0, &mut st.peer_records);
}

/// Copies each solid's prescribed velocity onto its boundary particles (and into the scheme).
fn prescribe_solid_velocities<const D: usize>(
    mut st: ResMut<SphState<D>>,
    mut timers: ResMut<StageTimers>,
) {
    let t0 = Instant::now();
    let st = &mut *st;
    for (k, s) in st.solids.iter().enumerate() {
        st.scheme.solids[k].velocity = s.velocity;
    }
    let solids = &st.scheme.solids;
    for (v, kind) in st.particles.vel.iter_mut().zip(&st.particles.kind) {
        if let Kind::Boundary(owner) = kind {
            *v = solids[*owner as usize].velocity;
        }
    }
    timers.add(Stage::Sync, t0);
}

/// Accumulates how far each solid has moved (its boundary particles drift with it).
fn track_solid_offsets<const D: usize>(mut st: ResMut<SphState<D>>, clock: Res<SimClock>) {
    let st = &mut *st;
    for (off, s) in st.solid_offsets.iter_mut().zip(&st.scheme.solids) {
        *off += s.velocity * clock.dt_advection as f32;
    }
}
