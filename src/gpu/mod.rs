//! The seed's scheme on a GPU through wgpu compute (feature `gpu`): the same stages as the CPU
//! core — bin, density summation, kernel correction, viscosity, the acoustic sub-steps and the
//! put-back net — over device buffers, called by the same systems (src/sim/device.rs). What it
//! runs is checked once, in [`supports`]; anything else is refused in one line that names it.
//! docs/gpu.md has the design, the buffers and the projection to hardware GPUs.

mod bind;
mod device;
mod layout;
mod solver;
mod sort;
mod stages;
mod support;
mod transfer;

pub use device::{AdapterReport, adapter};
pub use solver::GpuSolver;
pub use stages::attach;
pub use support::supports;

/// Why a GPU run cannot start.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error("no GPU adapter: {0}")]
    NoAdapter(String),
    #[error("GPU limits: {0}")]
    Limits(String),
    #[error("not on the GPU path: {0}")]
    Unsupported(String),
}
