//! Resources shared by the SPH systems: the core arrays, the clock, work counters and stage timers.

use crate::core::grid::{CellGrid, NeighbourList};
use crate::core::particles::Particles;
use crate::core::rates::PeerRecords;
use crate::core::scheme::Scheme;
use crate::core::vector::Vect;
use crate::geometry::solid::SolidInfo;
use bevy::prelude::*;
use std::time::Instant;

/// The simulation's particles in core layout, with their grid, neighbour lists and scheme.
#[derive(Resource)]
pub struct SphState<const D: usize> {
    pub particles: Particles<D>,
    pub grid: CellGrid<D>,
    pub neighbours: NeighbourList<D>,
    pub scheme: Scheme<D>,
    pub solids: Vec<SolidInfo<D>>,
    /// Displacement of each solid since the start (prescribed motion).
    pub solid_offsets: Vec<Vect<D>>,
    /// `slot_of_id[id]` is the particle's current index in the sorted arrays.
    pub slot_of_id: Vec<u32>,
    pub dx: f32,
    /// How deep the tank's walls are: `wall_layers` spacings of dummy particles beyond each face.
    pub wall_depth: f32,
    /// A cell lattice fixed for the whole run (`None`: cells around the particles at each
    /// sort). A run split across ranks anchors it, so that each particle's neighbours come in
    /// the same order on any rank (`core::grid::sort_by_cell_anchored`).
    pub lattice_anchor: Option<Vect<D>>,
    /// Ids of the particles held here as copies of another rank's (a split run's halo): they
    /// get no neighbour list, so the pair loops skip them; their values are their owners',
    /// refreshed after each pair pass. Empty in one process.
    pub copies: Vec<u32>,
    /// Initial total energy, for the drift diagnostic.
    pub initial_energy: Option<f64>,
    /// The Riemann passes' packed particle records, reused from pass to pass (no state).
    pub peer_records: PeerRecords<D>,
}

/// Simulated time and step counts.
#[derive(Resource, Default, Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct SimClock {
    pub time: f64,
    pub end_time: f64,
    pub advection_steps: u64,
    pub acoustic_steps: u64,
    /// Δt of the current advection step.
    pub dt_advection: f64,
    /// Δt of the last acoustic sub-step.
    pub dt_acoustic: f64,
    /// Sum over steps of (all particles × acoustic sub-steps).
    pub particle_steps: u64,
    /// Sum over steps of (fluid particles × acoustic sub-steps).
    #[serde(default)]
    pub fluid_particle_steps: u64,
    /// How often the last-line put-back ([`crate::sim::stages::PutBack`])
    /// found a fluid particle more than its `PUT_BACK_DEPTH` past a solid face: the walls'
    /// physics failed that many times.
    #[serde(default)]
    pub wall_put_backs: u64,
    /// The deepest any fluid particle has gone past a solid face, in particle spacings, measured
    /// before the put-back acts (a graze under `PUT_BACK_DEPTH` is left to the wall's pressure).
    #[serde(default)]
    pub deepest_face_crossing: f32,
    /// The furthest any fluid particle's kernel support has reached past the tank walls' last
    /// layer, in particle spacings ([`crate::sim::wall_fill`]); 0 while the walls fill every
    /// support.
    #[serde(default)]
    pub support_past_wall: f32,
}

impl SimClock {
    /// The simulated time as a message prints it: six decimals, or three significant digits
    /// in scientific notation below a millisecond (a shock tube whose steps shrink to 10⁻¹³ s
    /// blew up "at t = 0.000000 s"), with the last sub-step's Δt beside it.
    pub fn time_text(&self) -> String {
        let t = if self.time == 0.0 || self.time >= 1e-3 {
            format!("{:.6}", self.time)
        } else {
            format!("{:.3e}", self.time)
        };
        format!("t = {t} s, last Δt = {:.3e} s", self.dt_acoustic)
    }

    pub fn finished(&self) -> bool {
        self.time >= self.end_time * (1.0 - 1e-9)
    }
}

/// Whether the run goes on.
#[derive(Resource, Default, Clone, Debug, PartialEq)]
pub enum SimStatus {
    #[default]
    Running,
    /// Stopped by the user (window) — systems skip.
    Paused,
    /// Reached `end_time`.
    Finished,
    /// The guard tripped; the message names step, time, stage, particle and value.
    Failed(String),
}

/// Stages timed and counted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Moving data between ECS components and the core arrays.
    Sync,
    Bin,
    Density,
    Forces,
    Integrate,
    Diagnostics,
}

impl Stage {
    pub const COUNT: usize = 6;
    pub const ALL: [Stage; Stage::COUNT] = [
        Stage::Sync,
        Stage::Bin,
        Stage::Density,
        Stage::Forces,
        Stage::Integrate,
        Stage::Diagnostics,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Stage::Sync => "sync",
            Stage::Bin => "bin",
            Stage::Density => "density",
            Stage::Forces => "forces",
            Stage::Integrate => "integrate",
            Stage::Diagnostics => "diagnostics",
        }
    }
}

/// One number per [`Stage`] (seconds, milliseconds per step, …), indexed by the stage.
#[derive(Default, Clone, Copy, Debug, PartialEq)]
pub struct PerStage(pub [f64; Stage::COUNT]);

impl PerStage {
    pub fn total(&self) -> f64 {
        self.0.iter().sum()
    }
    /// Each stage's value and the stage, in schedule order.
    pub fn iter(&self) -> impl Iterator<Item = (Stage, f64)> + '_ {
        Stage::ALL.into_iter().map(|s| (s, self[s]))
    }
    /// Stage by stage, `self − earlier`, times `scale`.
    pub fn since(&self, earlier: &PerStage, scale: f64) -> PerStage {
        PerStage(std::array::from_fn(|k| (self.0[k] - earlier.0[k]) * scale))
    }
}

impl std::ops::Index<Stage> for PerStage {
    type Output = f64;
    fn index(&self, s: Stage) -> &f64 {
        &self.0[s as usize]
    }
}

impl std::ops::IndexMut<Stage> for PerStage {
    fn index_mut(&mut self, s: Stage) -> &mut f64 {
        &mut self.0[s as usize]
    }
}

/// Wall-clock seconds spent per stage since the start.
#[derive(Resource, Default, Clone, Debug)]
pub struct StageTimers {
    pub seconds: PerStage,
}

impl StageTimers {
    pub fn add(&mut self, stage: Stage, since: Instant) {
        self.seconds[stage] += since.elapsed().as_secs_f64();
    }
    pub fn total(&self) -> f64 {
        self.seconds.total()
    }
    /// Fraction of the timed wall time per stage.
    pub fn shares(&self) -> Vec<(&'static str, f64)> {
        let total = self.total().max(1e-12);
        self.seconds
            .iter()
            .map(|(s, secs)| (s.name(), secs / total))
            .collect()
    }
}

/// Pair evaluations per kind of work since the start: proof of what a scene pays for.
#[derive(Resource, Default, Clone, Debug)]
pub struct WorkCounters {
    pub neighbour_pairs: u64,
    pub pressure_pairs: u64,
    pub viscous_pairs: u64,
    pub correction_pairs: u64,
    pub reinitialisation_pairs: u64,
    pub energy_pairs: u64,
    pub shifting_pairs: u64,
}

impl WorkCounters {
    pub fn total(&self) -> u64 {
        self.neighbour_pairs
            + self.pressure_pairs
            + self.viscous_pairs
            + self.correction_pairs
            + self.reinitialisation_pairs
            + self.shifting_pairs
            + self.energy_pairs
    }
}

/// A hash of the particle state (ids, positions, velocities, densities, pressures), for checking
/// that two runs agree bit for bit.
pub fn state_hash<const D: usize>(st: &SphState<D>) -> u64 {
    hash_particles(&st.particles)
}

/// Hash of id, position, velocity, density and pressure of every particle, in array order.
pub fn hash_particles<const D: usize>(p: &Particles<D>) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for i in 0..p.len() {
        p.id[i].hash(&mut h);
        for v in p.pos[i]
            .0
            .iter()
            .chain(p.vel[i].0.iter())
            .chain([p.rho[i], p.pressure[i]].iter())
        {
            v.to_bits().hash(&mut h);
        }
    }
    h.finish()
}

#[cfg(test)]
mod tests {
    //! Contract: a message's time shows its digits whatever the time's size.
    use super::SimClock;

    /// Broken once: `{:.6}` printed a shock tube's blow-up after 5,238 steps of 10⁻¹³ s as
    /// "t = 0.000000 s".
    #[test]
    fn tiny_times_keep_their_digits() {
        let at = |time: f64, dt: f64| {
            SimClock {
                time,
                dt_acoustic: dt,
                ..Default::default()
            }
            .time_text()
        };
        assert_eq!(at(0.447423, 1e-5), "t = 0.447423 s, last Δt = 1.000e-5 s");
        assert_eq!(at(5.238e-10, 1e-13), "t = 5.238e-10 s, last Δt = 1.000e-13 s");
        assert_eq!(at(0.0, 0.0), "t = 0.000000 s, last Δt = 0.000e0 s");
    }
}
