//! Solid shapes: signed distances (for leak checks) and lattice fills (for boundary particles),
//! and the solids built from them with their run-time collision geometry.

pub mod shape;
pub mod solid;
pub use shape::SolidShape;
pub use solid::SealedFaces;
