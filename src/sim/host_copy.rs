//! The host copy of a run on a device: [`SphState`] brought up to date where something reads
//! it (probes, frames, the window's mirror, checkpoints, the summary, the guard naming a bad
//! particle), with the host's own cells rebuilt for its readers.

use super::device::OnDevice;
use super::binning::rebin;
use super::state::{SimClock, SphState};
use bevy::prelude::*;

/// Brings the host copy up to date (nothing on a CPU run or when it already is).
pub fn sync_to_host<const D: usize>(world: &mut World) {
    world.resource_scope(|world, mut st: Mut<SphState<D>>| {
        if let Some(mut dev) = world.get_resource_mut::<OnDevice<D>>()
            && dev.host_stale
        {
            dev.stages.download(&mut st);
            // The host's cells describe its own order, which the probes read: rebuilt from the
            // state just read (the device keeps its own). Its neighbour lists are not: nothing
            // on the host reads them during a device run (the device's passes have their own
            // cell walk; `Simulation::roughness`, their one other reader, refuses a device run).
            rebin(&mut st);
            dev.host_stale = false;
        }
    });
}

/// Diagnostics, before the guard and the probes: the host copy refreshed on the steps
/// something reads it — a probe due, the window's mirror, the run's end, or a bad particle for
/// the guard to name (frames sync themselves, src/output/export.rs).
pub fn sync_when_due<const D: usize>(world: &mut World) {
    let Some(dev) = world.get_resource::<OnDevice<D>>() else {
        return;
    };
    let clock = world.resource::<SimClock>();
    let due_at = |next: f64| clock.time + 1e-12 >= next;
    let probes = world
        .get_resource::<super::probes::ProbeClock>()
        .is_some_and(|p| due_at(p.next));
    let mirror = world
        .get_resource::<super::entities::ParticleMirror>()
        .is_some_and(|m| clock.advection_steps % u64::from(m.every.max(1)) == 0);
    if dev.last.bad || probes || mirror || clock.finished() {
        sync_to_host::<D>(world);
    }
}

