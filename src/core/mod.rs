//! The numerical core: kernels, neighbour search, equations of state, the Riemann solver and the
//! integrator, as plain functions over contiguous arrays. Nothing here knows about bevy.

pub mod correction;
pub mod decompose;
pub mod energy_rates;
pub mod eos;
pub mod grid;
pub mod integrate;
pub mod kernel;
pub mod lane_rates;
pub mod lanes;
pub mod lattice;
pub mod lattice_sums;
pub mod pair_sides;
pub mod particles;
pub mod periodic;
pub mod phases;
pub mod rates;
pub mod reconstruction;
pub mod record;
pub mod riemann;
pub mod roughness;
pub mod scheme;
pub mod shifting;
pub mod smoothing;
pub mod summation;
pub mod turbulence;
pub mod vector;
pub mod viscosity;
pub mod wall_force;
pub mod wide;
