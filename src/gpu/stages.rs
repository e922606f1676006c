//! The GPU solver as the schedule's device ([`DeviceStages`]): how a run is put on it.

use super::{GpuSolver, supports};
use crate::sim::SphState;
use crate::sim::device::{DeviceMeasure, DeviceReport, DeviceStages, OnDevice};
use crate::scene::{Effect, SceneSpec};
use bevy::prelude::*;

/// The solver and the spacing the put-back depth is measured in.
struct Gpu {
    solver: GpuSolver,
    dx: f32,
}

impl<const D: usize> DeviceStages<D> for Gpu {
    fn bin(&mut self) {
        self.solver.bin()
    }
    fn reinitialise_density(&mut self) {
        self.solver.reinitialise_density()
    }
    fn correct_kernel(&mut self) {
        self.solver.correct_kernel()
    }
    fn viscosity(&mut self) {
        self.solver.viscosity()
    }
    fn half_kick_density_and_pressure(&mut self, dt: f32) {
        self.solver.half_kick_density_and_pressure(dt)
    }
    fn momentum(&mut self) {
        self.solver.momentum()
    }
    fn kick_velocity_half_drift(&mut self, dt: f32) {
        self.solver.kick_velocity_half_drift(dt)
    }
    fn continuity(&mut self) {
        self.solver.continuity()
    }
    fn half_kick_density_half_drift(&mut self, dt: f32) {
        self.solver.half_kick_density_half_drift(dt)
    }
    fn measure(&mut self) -> DeviceMeasure {
        let m = self.solver.measure();
        DeviceMeasure {
            deepest: m.deepest / self.dx,
            ..m
        }
    }
    fn download(&mut self, st: &mut SphState<D>) {
        self.solver.download(&mut st.particles, &mut st.slot_of_id)
    }
    fn upload(&mut self, st: &SphState<D>) {
        self.solver.upload(&st.particles)
    }
    fn report(&self) -> DeviceReport {
        let a = &self.solver.adapter;
        DeviceReport {
            device: "gpu".into(),
            adapter: a.name.clone(),
            backend: a.backend.clone(),
            software: a.software,
        }
    }
    fn transfers(&self) -> (u64, f64) {
        (self.solver.transfer_bytes, self.solver.transfer_seconds)
    }
}

/// Puts the run of `scene` on the GPU: checks that it runs there, opens the device and uploads
/// the particles. The reason in one line where it cannot.
pub fn attach<const D: usize>(world: &mut World, scene: &SceneSpec) -> Result<(), String> {
    let st = world.resource::<SphState<D>>();
    let effects: Vec<Effect> = scene.effects.clone();
    supports(&st.scheme, &st.solids, &effects).map_err(|e| e.to_string())?;
    let gravity = effects.contains(&Effect::Gravity);
    let solver = GpuSolver::new(&st.particles, &st.scheme, &st.solids, st.dx, gravity)
        .map_err(|e| e.to_string())?;
    let dx = st.dx;
    world.insert_resource(OnDevice::<D>::new(Box::new(Gpu { solver, dx })));
    Ok(())
}
