//! The interactive sandbox without any window: a host that owns the simulation app (built exactly
//! as `--headless` builds it), the commands a front end sends it, and the frames it sends back.
//!
//! The window front end (`crate::gui`) only draws frames and turns input into commands, so all of
//! the panel's logic is testable here without a display.

pub mod commands;
pub mod device;
mod drag;
pub mod frame;
pub mod host;
pub mod link;
mod pace;
mod publish;
pub mod reference;
pub mod reload;
pub mod resolution;
mod solids;

pub use commands::{Param, SandboxCommand};
pub use frame::{Frame, ParticleField, ProbeView, SolidView};
pub use solids::translated;
pub use host::SimHost;
pub use link::{SandboxPlugin, SimLink, SimView};
