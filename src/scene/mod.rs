//! Scenes: the RON file format, its loading and validation, and building particles from it.

pub mod advice;
mod air;
pub mod build;
mod derived;
pub mod field_error;
pub mod load;
pub mod spec;
pub mod validate;
mod vertices;

pub use load::{SceneError, apply_override, load_scene, parse_scene, to_ron};
pub use spec::*;
