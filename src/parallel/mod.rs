//! One case across ranks: slabs of cell columns balanced by particle count, halo copies kept
//! current after every pair pass, particles migrating at each rebinning, one agreed time step.
//! The same schedule runs on every rank; [`Communicator`] is the only thing that differs
//! between in-process ranks ([`loopback`], for tests) and MPI processes (`--features mpi`).

pub mod comm;
pub mod gather;
pub mod halo;
pub mod launch;
pub mod loopback;
#[cfg(feature = "mpi")]
pub mod mpi;
pub mod plugin;
pub mod slabs;
pub mod threads;

pub use comm::{Collectives, Communicator};
pub use halo::{Decomposition, Ranks};
