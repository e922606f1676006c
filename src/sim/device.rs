//! Where a run's stages execute: the CPU core (no resource) or a device solver ([`OnDevice`],
//! the GPU of src/gpu/), called by the same systems at the same places in the schedule. The
//! state lives on the device; the host copy in [`SphState`] is brought up to date only where it
//! is read — probes, frames, the window's mirror, checkpoints, the summary — and when the
//! guard's check on the device finds a bad particle.

use super::state::{SimClock, SphState};
use bevy::prelude::*;

/// Which solver a run asks for (`sluice run --device`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
pub enum DeviceKind {
    #[default]
    Cpu,
    Gpu,
}

/// The step limits' maxima and the guard's verdict, measured on the device.
#[derive(Clone, Copy, Debug, Default)]
pub struct DeviceMeasure {
    pub max_speed: f32,
    pub max_signal: f32,
    /// Whether some fluid particle is non-finite or past the runaway bound.
    pub bad: bool,
    pub put_backs: u64,
    /// The deepest face crossing since the last measure [m].
    pub deepest: f32,
}

/// The core's stages on a device: what the systems call instead of the CPU core.
pub trait DeviceStages<const D: usize>: Send + Sync + 'static {
    fn bin(&mut self);
    fn reinitialise_density(&mut self);
    fn correct_kernel(&mut self);
    fn viscosity(&mut self);
    fn half_kick_density_and_pressure(&mut self, dt: f32);
    fn momentum(&mut self);
    fn kick_velocity_half_drift(&mut self, dt: f32);
    fn continuity(&mut self);
    fn half_kick_density_half_drift(&mut self, dt: f32);
    fn measure(&mut self) -> DeviceMeasure;
    /// The device state into the host's arrays (and `slot_of_id`).
    fn download(&mut self, st: &mut SphState<D>);
    /// The host's arrays onto the device (a resumed checkpoint).
    fn upload(&mut self, st: &SphState<D>);
    /// `device`, `adapter`, `backend`, `software` for the summary and the panel.
    fn report(&self) -> DeviceReport;
    /// Bytes and seconds spent moving state between host and device so far.
    fn transfers(&self) -> (u64, f64);
}

/// What ran the simulation, as summary.json and the panel say it.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize, PartialEq)]
pub struct DeviceReport {
    pub device: String,
    pub adapter: String,
    pub backend: String,
    pub software: bool,
}

impl DeviceReport {
    pub fn cpu() -> Self {
        Self {
            device: "cpu".into(),
            ..Default::default()
        }
    }
}

/// A run's device solver; absent for a CPU run.
#[derive(Resource)]
pub struct OnDevice<const D: usize> {
    pub stages: Box<dyn DeviceStages<D>>,
    /// The host copy is behind the device.
    pub host_stale: bool,
    /// The last measure (the next step's limits and the guard's verdict).
    pub last: DeviceMeasure,
}

impl<const D: usize> OnDevice<D> {
    pub fn new(stages: Box<dyn DeviceStages<D>>) -> Self {
        Self {
            stages,
            host_stale: false,
            last: DeviceMeasure::default(),
        }
    }
}

/// Why a run asked for the GPU runs on the CPU instead (the window falls back; a headless
/// `--device gpu` run stops with it).
#[derive(Resource, Clone, Debug)]
pub struct DeviceFallback(pub String);

/// What runs the simulation of `world`.
pub fn report<const D: usize>(world: &World) -> DeviceReport {
    world
        .get_resource::<OnDevice<D>>()
        .map_or_else(DeviceReport::cpu, |d| d.stages.report())
}

/// Measures on the device, if the run is on one: the step limits for the next sub-step and the
/// guard's verdict kept in [`OnDevice::last`], the put-backs since the last measure added to the
/// clock.
pub fn measure_into_clock<const D: usize>(world: &mut World) -> Option<DeviceMeasure> {
    let m = {
        let mut dev = world.get_resource_mut::<OnDevice<D>>()?;
        let m = dev.stages.measure();
        dev.last = m;
        m
    };
    let mut clock = world.resource_mut::<SimClock>();
    clock.wall_put_backs += m.put_backs;
    clock.deepest_face_crossing = clock.deepest_face_crossing.max(m.deepest);
    Some(m)
}
