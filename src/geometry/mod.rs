//! Solid shapes: signed distances (for leak checks) and lattice fills (for boundary particles).

pub mod shape;
pub use shape::SolidShape;
