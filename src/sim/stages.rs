//! The systems of the core schedule: thin wrappers that time a stage and call the numerical core.

use super::sets::{AcousticSchedule, AgreeOnStep, CountedParticles, SubstepDt, SubstepSignal};
use super::device::OnDevice;
use super::state::*;
use super::binning::{lists_with_records, rebin, rebuild_lists};
use crate::core::integrate;
use crate::core::particles::Kind;
use crate::core::rates::{continuity_rates, momentum_rates};
use crate::core::vector::Vect;
use crate::geometry::solid::SolidInfo;
use crate::scene::SceneSpec;
use crate::scene::build::{build_particles, derived_numbers, scheme};
use bevy::prelude::*;
use std::time::Instant;

/// Builds the core state of a scene (particles sorted, lists ready, pressures consistent).
pub fn new_state<const D: usize>(scene: &SceneSpec) -> SphState<D> {
    let (particles, solids) = build_particles::<D>(scene);
    let scheme = scheme::<D>(scene, &solids);
    let derived = derived_numbers(scene);
    let n = particles.len();
    let mut particles = particles;
    particles.set_smoothing_length(scheme.kernel.h);
    let mut st = SphState {
        particles,
        grid: Default::default(),
        neighbours: Default::default(),
        scheme,
        solid_offsets: vec![Vect::ZERO; solids.len()],
        solids,
        slot_of_id: (0..n as u32).collect(),
        dx: derived.dx,
        wall_depth: derived.wall_thickness(),
        lattice_anchor: None,
        copies: Vec::new(),
        initial_energy: None,
        peer_records: Default::default(),
    };
    rebuild_lists(&mut st);
    disordered_start_masses(scene, &mut st);
    st
}

/// A block with `jitter` (a disordered start) gets masses its summation density agrees with
/// ([`crate::core::summation::match_masses_to_density`]); lattice blocks keep ρ·V (no change).
fn disordered_start_masses<const D: usize>(scene: &SceneSpec, st: &mut SphState<D>) {
    let jittered: Vec<_> = scene
        .fluid_blocks
        .iter()
        .filter(|b| b.jitter.unwrap_or(0.0) > 0.0 && !st.scheme.eos.is_gas())
        .collect();
    if jittered.is_empty() {
        return;
    }
    let dx = st.dx as f64;
    let selected: Vec<bool> = (0..st.particles.len())
        .map(|i| {
            let x = st.particles.pos[i];
            jittered.iter().any(|b| {
                let reach = b.jitter.unwrap_or(0.0) * dx;
                (0..D)
                    .all(|k| (x[k] as f64) >= b.min[k] - reach && (x[k] as f64) <= b.max[k] + reach)
            })
        })
        .collect();
    let list = lists_with_records(st).into_owned();
    crate::core::summation::match_masses_to_density(
        &mut st.particles,
        &list,
        &st.scheme,
        &selected,
    );
}

/// Runs `f` on one of the rayon pool's threads. A stage runs a dozen parallel passes; called
/// from outside the pool (bevy's executor thread), each pass is handed to the pool and waited
/// for (a futex wake and wait each), while from a pool thread a pass starts at once. Small
/// cases gain most; the bits are the same (measured in docs/performance.md).
fn on_pool_thread<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if rayon::current_thread_index().is_some() {
        f()
    } else {
        rayon::scope(|_| f())
    }
}

/// Bin: counting sort into cells and neighbour lists with frozen pair geometry. Under an adaptive
/// smoothing length only the sort: the lists need this step's h, which the smoothing-length
/// effect solves on these cells and then builds the lists with (they would be built twice).
pub fn bin_and_list<const D: usize>(
    mut st: ResMut<SphState<D>>,
    mut timers: ResMut<StageTimers>,
    mut work: ResMut<WorkCounters>,
    dev: Option<ResMut<OnDevice<D>>>,
) {
    let t0 = Instant::now();
    if let Some(mut dev) = dev {
        dev.stages.bin();
        dev.host_stale = true;
        return timers.add(Stage::Bin, t0);
    }
    let st = &mut *st;
    // Local work, no exchange: it may take a pool thread in a split run too.
    on_pool_thread(|| {
        if st.scheme.adaptive() {
            rebin(st);
        } else {
            rebuild_lists(st);
            work.neighbour_pairs += st.neighbours.pair_count() as u64;
        }
    });
    timers.add(Stage::Bin, t0);
}

/// Integrate: acoustic sub-steps until this advection step's Δt_adv is used up.
pub fn run_acoustic_substeps<const D: usize>(world: &mut World) {
    let t0 = Instant::now();
    let viscous = world.resource::<SphState<D>>().scheme.viscosity > 0.0;
    let agree = world.get_resource::<AgreeOnStep>().map(|a| a.0.clone());
    let agreed = |dt: f64| agree.as_ref().map_or(dt, |f| f(dt));
    // On a device its own measure gives the limits: one small read-back a sub-step.
    let measure = super::device::measure_into_clock::<D>;
    let first = measure(world);
    let (dt_adv, remaining_time) = {
        let st = world.resource::<SphState<D>>();
        let clock = world.resource::<SimClock>();
        let dt = match first {
            Some(m) => integrate::advection_dt_at(m.max_speed, st.scheme.h(), &st.scheme, viscous, 0.0),
            None => integrate::advection_dt(&st.particles, &st.scheme, viscous),
        } as f64;
        (agreed(dt), clock.end_time - clock.time)
    };
    // Land exactly on end_time rather than overshooting it.
    let dt_adv = dt_adv.min(remaining_time.max(0.0));
    world.resource_mut::<SimClock>().dt_advection = dt_adv;
    let mut used = 0.0f64;
    // What this process counts as its work: all its particles, or a split run's owned ones.
    let (n, n_fluid) = match world.get_resource::<CountedParticles>() {
        Some(c) => (c.all, c.fluid),
        None => {
            let p = &world.resource::<SphState<D>>().particles;
            (p.len() as u64, p.fluid_count() as u64)
        }
    };
    let mut next = first;
    // The step's first sub-step measures its signal speed; each next one reads what the last
    // sweep of the one before measured (in one process with a fixed h: `SubstepSignal`).
    world.resource_mut::<SubstepSignal>().0 = None;
    let reuse = agree.is_none() && !world.resource::<SphState<D>>().scheme.adaptive();
    let mut sub_steps = |world: &mut World| {
        while used < dt_adv * (1.0 - 1e-9) {
            let m = next.take().or_else(|| measure(world));
            let last = world.resource::<SubstepSignal>().0.filter(|_| reuse);
            let dt_ac = {
                let st = world.resource::<SphState<D>>();
                agreed(match (m, last) {
                    (Some(m), _) => integrate::acoustic_dt_at(m.max_signal, &st.scheme),
                    (None, Some(signal)) => integrate::acoustic_dt_at(signal, &st.scheme),
                    (None, None) => integrate::acoustic_dt(&st.particles, &st.scheme),
                } as f64)
            };
            let dt = dt_ac.min(dt_adv - used);
            world.resource_mut::<SubstepDt>().0 = dt as f32;
            world.run_schedule(AcousticSchedule);
            used += dt;
            let mut clock = world.resource_mut::<SimClock>();
            clock.acoustic_steps += 1;
            clock.dt_acoustic = dt;
            clock.particle_steps += n;
            clock.fluid_particle_steps += n_fluid;
        }
    };
    // A split run stays where it is: a rank waiting at an exchange must not hold a pool thread
    // another rank's passes need.
    if agree.is_none() {
        on_pool_thread(|| sub_steps(world));
    } else {
        sub_steps(world);
    }
    // The step's last state, measured for the guard (and its put-backs counted).
    measure(world);
    world
        .resource_mut::<StageTimers>()
        .add(Stage::Integrate, t0);
}

/// ρ += ½Δt·dρ/dt (rates of the previous sub-step), then p and c.
pub fn half_kick_density_and_pressure<const D: usize>(
    mut st: ResMut<SphState<D>>,
    dt: Res<SubstepDt>,
    dev: Option<ResMut<OnDevice<D>>>,
) {
    if let Some(mut dev) = dev {
        return dev.stages.half_kick_density_and_pressure(dt.0);
    }
    let st = &mut *st;
    integrate::kick_density_and_pressure(&mut st.particles, &st.scheme, 0.5 * dt.0);
}

/// Riemann momentum rates.
pub fn riemann_momentum<const D: usize>(
    mut st: ResMut<SphState<D>>,
    mut work: ResMut<WorkCounters>,
    dev: Option<ResMut<OnDevice<D>>>,
) {
    if let Some(mut dev) = dev {
        return dev.stages.momentum();
    }
    let st = &mut *st;
    work.pressure_pairs +=
        momentum_rates(&mut st.particles, &st.neighbours, &st.scheme, &mut st.peer_records);
}

/// v += Δt·dv/dt, then the first half drift.
pub fn kick_velocity_half_drift<const D: usize>(
    mut st: ResMut<SphState<D>>,
    dt: Res<SubstepDt>,
    dev: Option<ResMut<OnDevice<D>>>,
) {
    if let Some(mut dev) = dev {
        return dev.stages.kick_velocity_half_drift(dt.0);
    }
    integrate::kick_velocity_and_drift(&mut st.particles, dt.0, 0.5 * dt.0);
}

/// Riemann continuity rates with the new velocities.
pub fn riemann_continuity<const D: usize>(
    mut st: ResMut<SphState<D>>,
    mut work: ResMut<WorkCounters>,
    dev: Option<ResMut<OnDevice<D>>>,
) {
    if let Some(mut dev) = dev {
        return dev.stages.continuity();
    }
    let st = &mut *st;
    work.pressure_pairs +=
        continuity_rates(&mut st.particles, &st.neighbours, &st.scheme, &mut st.peer_records);
}

/// ρ += ½Δt·dρ/dt, second half drift, then the put-back net, in one sweep that also measures
/// the next sub-step's signal speed ([`SubstepSignal`]).
pub fn half_kick_density_half_drift<const D: usize>(
    mut st: ResMut<SphState<D>>,
    mut clock: ResMut<SimClock>,
    mut signal: ResMut<SubstepSignal>,
    dt: Res<SubstepDt>,
    dev: Option<ResMut<OnDevice<D>>>,
) {
    // On a device the put-backs are counted by its measure (`run_acoustic_substeps`).
    if let Some(mut dev) = dev {
        return dev.stages.half_kick_density_half_drift(dt.0);
    }
    let SphState {
        particles,
        solids,
        solid_offsets,
        scheme,
        dx,
        ..
    } = &mut *st;
    let net = PutBack::new(solids, solid_offsets, scheme, *dx);
    let ((put_backs, deepest), largest) = integrate::kick_density_and_drift(
        particles,
        0.5 * dt.0,
        0.5 * dt.0,
        (0u64, 0.0f32),
        |x, v| net.apply(x, v),
        |a, b| (a.0 + b.0, a.1.max(b.1)),
    );
    signal.0 = Some(largest);
    clock.wall_put_backs += put_backs;
    clock.deepest_face_crossing = clock.deepest_face_crossing.max(deepest / *dx);
}

/// How far past a solid face, in particle spacings, a fluid particle may go before the put-back
/// acts. In a dummy-particle wall the face is where the fluid's volume ends, not where the wall's
/// force begins: the first wall row is dx/2 beyond it, and a particle whose centre grazes the face
/// still has that row ahead and its pressure acting. A net at the face itself pre-empted that
/// response — it put the particle on the face with its normal velocity gone, at zero pressure
/// the wall then pushed nothing, and the next graze caught it again (the seed's 2D obstacle
/// case: 43,587 put-backs in 0.5 s, median depth 10⁻⁴ dx). 0.1 dx is the graze the wall
/// physics is expected to absorb (tests/no_penetration.rs), a fifth of the way to a thin plate's
/// middle. A sub-step moves a particle 0.6·h·U/(c0 + U) ≈ 0.07 dx at the reference speed
/// U = c0/10 (acoustic CFL 0.6, h = 1.3 dx), so the net still catches it well short of that
/// middle.
pub const PUT_BACK_DEPTH: f32 = 0.1;

/// The walls' last line of defence: a fluid particle that has gone more than
/// [`PUT_BACK_DEPTH`] past a wall or obstacle face is put back on the face and loses its
/// velocity into the solid (relative to the solid's motion). The Riemann wall state normally
/// keeps fluid dx/2 off a face; where a solid is thinner than the kernel support (a plate one dx
/// thick) its single particle layer cannot, and without this the water of a dam break streamed
/// through such a plate. Applied to each fluid particle in the sub-step's last sweep
/// (`half_kick_density_half_drift`).
pub struct PutBack<'a, const D: usize> {
    solids: &'a [SolidInfo<D>],
    offsets: &'a [Vect<D>],
    velocities: Vec<Vect<D>>,
    band: f32,
}

impl<'a, const D: usize> PutBack<'a, D> {
    /// The net of `solids` where they are now (displaced by `offsets`, moving as `scheme`
    /// says), for particles of spacing `dx`.
    pub fn new(
        solids: &'a [SolidInfo<D>],
        offsets: &'a [Vect<D>],
        scheme: &crate::core::scheme::Scheme<D>,
        dx: f32,
    ) -> Self {
        PutBack {
            solids,
            offsets,
            velocities: scheme.solids.iter().map(|s| s.velocity).collect(),
            band: PUT_BACK_DEPTH * dx,
        }
    }

    /// Puts fluid particle (x, v) back if it is past a face: 1 if it was, and the deepest it
    /// had gone past any face (put back or not; in metres).
    #[inline]
    pub fn apply(&self, x: &mut Vect<D>, v: &mut Vect<D>) -> (u64, f32) {
        let mut put_back = 0u64;
        let mut deepest = 0.0f32;
        for (s, (solid, offset)) in self.solids.iter().zip(self.offsets).enumerate() {
            let Some((n, depth)) = solid.push_out(*x, *offset) else {
                continue;
            };
            deepest = deepest.max(depth);
            if depth <= self.band {
                continue;
            }
            *x += n * depth;
            let vn = (*v - self.velocities[s]).dot(n);
            if vn < 0.0 {
                *v -= n * vn;
            }
            put_back = 1;
        }
        (put_back, deepest)
    }
}

/// Advance the clock by the step just taken.
pub fn advance_clock<const D: usize>(mut clock: ResMut<SimClock>, mut status: ResMut<SimStatus>) {
    clock.time += clock.dt_advection;
    clock.advection_steps += 1;
    if clock.finished() && *status == SimStatus::Running {
        *status = SimStatus::Finished;
    }
}

/// Largest density deviation |ρ−ρ0|/ρ0 a liquid may reach before the run is stopped, as a multiple
/// of U_ref/c0. An impact at speed U compresses by about U/c0 (acoustic pressure ρ0·c0·U), so
/// three times the largest physical value is a blow-up, not a splash (0.3 for c0 = 10·U_ref).
pub const RUNAWAY_FACTOR: f32 = 3.0;

/// Guard: stop on a non-finite value or runaway density, naming where it happened.
pub fn guard<const D: usize>(
    st: Res<SphState<D>>,
    clock: Res<SimClock>,
    mut status: ResMut<SimStatus>,
    mut timers: ResMut<StageTimers>,
    dev: Option<Res<OnDevice<D>>>,
) {
    // On a device the check ran there (its measure); the host copy, synced when it found a bad
    // particle, is scanned only then, to name it.
    if dev.is_some_and(|d| !d.last.bad) {
        return;
    }
    let t0 = Instant::now();
    let p = &st.particles;
    let gas = st.scheme.eos.is_gas();
    let liquid_bound = RUNAWAY_FACTOR * st.scheme.reference_velocity / st.scheme.eos.c0;
    // The air of a two-phase run is compressed by the liquid's pressure, not its own: a pocket
    // the liquid closes on at speed U takes its impact pressure ρ_l c0 U, which compresses the
    // air by ρ_l c0 U/(ρ_a c_a²) (83 relative for water and air at a shared c0 = 10·√(2gH):
    // such air is soft, src/core/phases.rs): its bound is three times that.
    let air_bound = st.scheme.air.map_or(liquid_bound, |a| {
        let (l, c) = (&st.scheme.eos, a.eos.c0);
        RUNAWAY_FACTOR * l.rho0 * l.c0 * st.scheme.reference_velocity / (a.eos.rho0 * c * c)
    });
    // Each phase's deviation from its own ρ0, against its own bound.
    let rho0_of = |i: usize| st.scheme.eos_of(p.kind[i]).rho0;
    let bound_of = |i: usize| {
        if p.kind[i] == Kind::Air {
            air_bound
        } else {
            liquid_bound
        }
    };
    let bad = (0..p.len()).find(|&i| {
        let (rho0, bound) = (rho0_of(i), bound_of(i));
        p.kind[i].is_fluid()
            && (!p.pos[i].is_finite()
                || !p.vel[i].is_finite()
                || !p.rho[i].is_finite()
                || !p.pressure[i].is_finite()
                || p.rho[i] <= 0.0
                || (gas && p.pressure[i] < 0.0)
                || (!gas && ((p.rho[i] - rho0) / rho0).abs() > bound))
    });
    if let Some(i) = bad {
        *status = SimStatus::Failed(format!(
            "guard tripped after advection step {} ({}, stage integrate): particle id {} at {:?} has \
             density {} (ρ0 = {}, runaway bound {:.3} relative), pressure {}, velocity {:?}",
            clock.advection_steps,
            clock.time_text(),
            p.id[i],
            p.pos[i].0,
            p.rho[i],
            rho0_of(i),
            bound_of(i),
            p.pressure[i],
            p.vel[i].0
        ));
    }
    timers.add(Stage::Diagnostics, t0);
}

/// PostStartup: remember the initial total energy for the drift diagnostic.
/// A run resumed from a checkpoint keeps the energy of its original start.
pub fn record_initial_energy<const D: usize>(mut st: ResMut<SphState<D>>) {
    if st.initial_energy.is_none() {
        let e = crate::sim::probes::energy(&st.particles, &st.scheme);
        st.initial_energy = Some(e.iter().sum());
    }
}
