//! Semantic checks of a parsed scene: every bad value is refused with the field path and the
//! reason. One file per section of the scene; this one has the shared helpers and the order.

use super::field_error::FieldError;
pub use distance::shape_signed_distance;
use super::spec::*;

/// Scenes above this many particles are refused before anything is allocated.
pub const MAX_PARTICLES: f64 = 50_000_000.0;
/// Rough bytes per particle of the core arrays plus its neighbour list (3D, ~75 neighbours).
pub const BYTES_PER_PARTICLE: f64 = 2_000.0;

mod blocks;
mod distance;
mod domain;
mod fluid;
mod probes;

type Check = Result<(), FieldError>;

fn positive(field: &str, v: f64) -> Check {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must be a positive number, got {v}"),
        ))
    }
}

fn finite_vec(field: &str, v: &[f64], len: usize) -> Check {
    if v.len() != len {
        return Err(FieldError::new(
            field,
            format!(
                "needs {len} components (the scene's dimension), got {}",
                v.len()
            ),
        ));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(FieldError::new(
            field,
            format!("components must be finite, got {x}"),
        ));
    }
    Ok(())
}

fn ordered_box(field: &str, min: &[f64], max: &[f64], dim: usize) -> Check {
    finite_vec(&format!("{field}.min"), min, dim)?;
    finite_vec(&format!("{field}.max"), max, dim)?;
    for k in 0..dim {
        if max[k] <= min[k] {
            return Err(FieldError::new(
                format!("{field}.max"),
                format!("component {k} ({}) must exceed min ({})", max[k], min[k]),
            ));
        }
    }
    Ok(())
}

/// Bounds of an obstacle shape (only called after its vectors were checked).
pub fn shape_bounds(shape: &ShapeSpec, dim: usize) -> (Vec<f64>, Vec<f64>) {
    match shape {
        ShapeSpec::Box { min, max } => (min.clone(), max.clone()),
        ShapeSpec::Sphere { center, radius } => (
            center.iter().map(|c| c - radius).collect(),
            center.iter().map(|c| c + radius).collect(),
        ),
        ShapeSpec::Polygon { vertices } => {
            let mut lo = vec![f64::MAX; dim];
            let mut hi = vec![f64::MIN; dim];
            for v in vertices {
                for k in 0..2 {
                    lo[k] = lo[k].min(v[k]);
                    hi[k] = hi[k].max(v[k]);
                }
            }
            (lo, hi)
        }
    }
}

/// Checks a scene; the first problem found is returned.
pub fn validate(s: &SceneSpec) -> Check {
    fluid::check(s)?;
    domain::check(s)?;
    blocks::check(s)?;
    probes::check(s)
}
