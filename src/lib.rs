//! Sluice: weakly-compressible SPH with a Riemann solver, in a bevy ECS schedule.
//!
//! - [`core`]: the numerical scheme over plain arrays (no ECS).
//! - [`geometry`]: solid shapes.
//! - [`draw`]: particle pictures (projection, colour map, splats) for the window and `sluice render`.
//! - [`scene`]: the RON scene format.
//! - [`sim`]: the bevy ECS layer (`SphCorePlugin<D>`, its sets, effects, entities, probes).
//! - [`session`]: the boundary front ends use (`SphPlugin`, `headless_app`, `SimHandle`).

pub mod cli;
pub mod core;
pub mod draw;
pub mod geometry;
#[cfg(feature = "gpu")]
pub mod gpu;
#[cfg(feature = "gui")]
pub mod gui;
pub mod output;
pub mod parallel;
pub mod reference;
pub mod sandbox;
pub mod scene;
pub mod session;
pub mod sim;
pub mod validation;
