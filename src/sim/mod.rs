//! The ECS layer: `SphCorePlugin<D>` and its system sets, effect plugins, entities, probes, and
//! the headless run loop. It owns scheduling and moves data in and out of [`crate::core`];
//! front ends reach it through [`crate::session`].

pub mod app;
pub mod binning;
pub mod device;
pub mod effect_systems;
pub mod effects;
pub mod entities;
pub mod face;
pub mod host_copy;
pub mod plugin;
pub mod probes;
pub mod sets;
mod shifting_systems;
pub mod stages;
pub mod state;
pub mod wall_fill;

pub use app::run_headless;
pub use sets::{AcousticSchedule, AcousticSystems, ActiveScene, SphSystems};
pub use state::{SimClock, SimStatus, SphState, StageTimers, WorkCounters};
