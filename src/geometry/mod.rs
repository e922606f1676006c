//! Solid shapes: signed distances (for leak checks) and lattice fills (for boundary particles),
//! and the solids built from them with their run-time collision geometry.

pub mod clearance;
pub mod shape;
pub mod solid;
pub use clearance::clear_of_solids;
pub use shape::SolidShape;
pub use solid::SealedFaces;
