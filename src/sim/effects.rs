//! One plugin per optional effect. A scene that does not name an effect never gets its systems,
//! so it pays nothing for it (see `tests/schedule_effects.rs`).

use super::plugin::{AcousticSchedule, AcousticSystems, DensitySystems, SphSystems};
use super::state::*;
use crate::core::correction::update_correction;
use crate::core::integrate::max_speed;
use crate::core::integrate::{add_body_force, update_pressure};
use crate::core::particles::Kind;
use crate::core::rates::energy_rates;
use crate::core::shifting::shift_particles;
use crate::core::smoothing::solve_smoothing_lengths;
use crate::core::summation::reinitialise_density;
use crate::core::viscosity::viscous_acceleration;
use crate::scene::{Effect, SceneSpec};
use bevy::prelude::*;
use std::marker::PhantomData;
use std::time::Instant;

macro_rules! effect_plugin {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        pub struct $name<const D: usize>;
    };
}

effect_plugin!(
    /// Gravity as a body force in every acoustic sub-step (it also enters the wall pressure).
    GravityPlugin
);
effect_plugin!(
    /// Laminar viscosity, evaluated once per advection step.
    ViscosityPlugin
);
effect_plugin!(
    /// Kernel gradient correction matrices for the continuity equation.
    KernelCorrectionPlugin
);
effect_plugin!(
    /// Free-surface density reinitialisation by summation, once per advection step.
    DensityReinitialisationPlugin
);
effect_plugin!(
    /// Internal-energy equation (ideal gases).
    EnergyEquationPlugin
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
    /// Smoothing lengths solved with the summation density once per advection step.
    AdaptiveSmoothingLengthPlugin
);
effect_plugin!(
    /// Prescribed motion of obstacles: their boundary particles carry the body's velocity.
    ObstacleMotionPlugin
);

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
        // sub-step's mean velocity (src/core/rates.rs `energy_rates`).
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
                prescribe_solid_velocities::<D>.in_set(SphSystems::Prepare),
                track_solid_offsets::<D>.in_set(SphSystems::Diagnostics),
            ),
        );
    }
}

impl<const D: usize> Plugin for ParticleShiftingPlugin<D> {
    fn build(&self, app: &mut App) {
        app.add_systems(
            FixedUpdate,
            shift_toward_uniform_spacing::<D>
                .in_set(SphSystems::Integrate)
                .after(super::stages::run_acoustic_substeps::<D>),
        );
    }
}

/// The systems an effect adds (function names), for tests and diagnostics that inspect a schedule.
pub fn systems_of(effect: Effect) -> &'static [&'static str] {
    match effect {
        Effect::Gravity => &["apply_gravity"],
        Effect::Viscosity => &["viscous_forces"],
        Effect::KernelCorrection => &["kernel_correction"],
        Effect::DensityReinitialisation => &["density_reinitialisation"],
        Effect::EnergyEquation => &["energy_equation"],
        Effect::ObstacleMotion => &["prescribe_solid_velocities", "track_solid_offsets"],
        Effect::ParticleShifting => &["shift_toward_uniform_spacing"],
        Effect::PressureFloor => &["floor_liquid_pressure"],
        Effect::AdaptiveSmoothingLength => &["adaptive_smoothing_length"],
    }
}

/// Resets the particle data that only an effect writes, for every effect not in `effects`: an
/// effect's data must not outlive its plugin. Viscosity's held acceleration `acc_prior` (else
/// the last viscous acceleration would be added every sub-step after Viscosity is switched off),
/// KernelCorrection's matrices (identity), AdaptiveSmoothingLength's h and Ω (the kernel's h,
/// 1), EnergyEquation's rate de/dt. Called when a checkpoint is restored into an app.
pub fn clear_data_of_absent_effects<const D: usize>(st: &mut SphState<D>, effects: &[Effect]) {
    use crate::core::vector::{Mat, Vect};
    let absent = |e: Effect| !effects.contains(&e);
    let h = st.scheme.kernel.h;
    let p = &mut st.particles;
    if absent(Effect::Viscosity) {
        p.acc_prior.iter_mut().for_each(|a| *a = Vect::ZERO);
    }
    if absent(Effect::KernelCorrection) {
        p.correction.iter_mut().for_each(|b| *b = Mat::IDENTITY);
    }
    if absent(Effect::AdaptiveSmoothingLength) {
        p.set_smoothing_length(h);
    }
    if absent(Effect::EnergyEquation) {
        p.de.iter_mut().for_each(|d| *d = 0.0);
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
        for e in &self.effects {
            match e {
                Effect::Gravity => app.add_plugins(GravityPlugin::<D>),
                Effect::Viscosity => app.add_plugins(ViscosityPlugin::<D>),
                Effect::KernelCorrection => app.add_plugins(KernelCorrectionPlugin::<D>),
                Effect::DensityReinitialisation => {
                    app.add_plugins(DensityReinitialisationPlugin::<D>)
                }
                Effect::EnergyEquation => app.add_plugins(EnergyEquationPlugin::<D>),
                Effect::ObstacleMotion => app.add_plugins(ObstacleMotionPlugin::<D>),
                Effect::ParticleShifting => app.add_plugins(ParticleShiftingPlugin::<D>),
                Effect::PressureFloor => app.add_plugins(PressureFloorPlugin::<D>),
                Effect::AdaptiveSmoothingLength => {
                    app.add_plugins(AdaptiveSmoothingLengthPlugin::<D>)
                }
            };
        }
    }
}

fn apply_gravity<const D: usize>(mut st: ResMut<SphState<D>>) {
    let g = st.scheme.gravity;
    add_body_force(&mut st.particles, g);
}

fn viscous_forces<const D: usize>(
    mut st: ResMut<SphState<D>>,
    mut timers: ResMut<StageTimers>,
    mut work: ResMut<WorkCounters>,
) {
    let t0 = Instant::now();
    let st = &mut *st;
    work.viscous_pairs += viscous_acceleration(&mut st.particles, &st.neighbours, &st.scheme);
    timers.add(Stage::Forces, t0);
}

fn kernel_correction<const D: usize>(
    mut st: ResMut<SphState<D>>,
    mut timers: ResMut<StageTimers>,
    mut work: ResMut<WorkCounters>,
) {
    let t0 = Instant::now();
    let st = &mut *st;
    work.correction_pairs += update_correction(&mut st.particles, &st.neighbours);
    timers.add(Stage::Density, t0);
}

fn density_reinitialisation<const D: usize>(
    mut st: ResMut<SphState<D>>,
    mut timers: ResMut<StageTimers>,
    mut work: ResMut<WorkCounters>,
) {
    let t0 = Instant::now();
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
                "adaptive smoothing length after advection step {} (t = {:.6} s): particle id {} at {:?} finds no neighbours; its h grew to {} (×{:.0} the scene's) without a solution",
                clock.advection_steps,
                clock.time,
                p.id[i],
                p.pos[i].0,
                p.h[i],
                p.h[i] / st.scheme.kernel.h
            ));
            break;
        }
        super::stages::rebuild_lists(st);
        rebins += 1;
    }
    update_pressure(&mut st.particles, &st.scheme);
    super::stages::rebuild_neighbours(st);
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
    dt: Res<super::plugin::SubstepDt>,
) {
    let st = &mut *st;
    work.energy_pairs += energy_rates(&mut st.particles, &st.neighbours, &st.scheme, dt.0);
}

fn shift_toward_uniform_spacing<const D: usize>(
    mut st: ResMut<SphState<D>>,
    clock: Res<SimClock>,
    mut timers: ResMut<StageTimers>,
    mut work: ResMut<WorkCounters>,
) {
    let t0 = Instant::now();
    let st = &mut *st;
    let speed = max_speed(&st.particles).max(st.scheme.reference_velocity);
    work.shifting_pairs += shift_particles(
        &mut st.particles,
        &st.neighbours,
        &st.scheme,
        st.dx,
        speed,
        clock.dt_advection as f32,
    );
    timers.add(Stage::Integrate, t0);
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
