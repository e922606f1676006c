//! The domain: tank, periodic box and obstacles.

use super::super::field_error::FieldError;
use super::super::spec::*;
use super::Check;
use super::{finite_vec, ordered_box, positive, shape_bounds};

pub(super) fn check(s: &SceneSpec) -> Check {
    let d = s.dimension;
    let has = |e: Effect| s.effects.contains(&e);
    let dx = s.particle_spacing;
    if let Some(t) = &s.tank {
        ordered_box("tank", &t.min, &t.max, d)?;
    }
    if let Some(p) = &s.periodic {
        ordered_box("periodic", &p.min, &p.max, d)?;
        if s.tank.is_some() {
            return Err(FieldError::new(
                "periodic",
                "a periodic domain has no tank walls: set `tank: None`",
            ));
        }
        if let Some(axes) = &p.axes
            && axes.len() != d
        {
            return Err(FieldError::new(
                "periodic.axes",
                format!("needs one flag per axis ({d}), got {}", axes.len()),
            ));
        }
        // The cell grid needs 3 cells of one kernel support across a periodic axis, or a cell
        // would neighbour itself through the seam.
        let support = 2.0 * s.smoothing_ratio * dx;
        for a in 0..d {
            let wraps = p.axes.as_ref().is_none_or(|x| x[a]);
            if wraps && p.max[a] - p.min[a] < 3.0 * support {
                return Err(FieldError::new(
                    "periodic",
                    format!(
                        "axis {a} is {:.4} m long, shorter than 3 kernel supports ({:.4} m)",
                        p.max[a] - p.min[a],
                        3.0 * support
                    ),
                ));
            }
        }
    }
    for (k, o) in s.obstacles.iter().enumerate() {
        let f = format!("obstacles[{k}]");
        match &o.shape {
            ShapeSpec::Box { min, max } => ordered_box(&format!("{f}.shape.Box"), min, max, d)?,
            ShapeSpec::Sphere { center, radius } => {
                finite_vec(&format!("{f}.shape.Sphere.center"), center, d)?;
                positive(&format!("{f}.shape.Sphere.radius"), *radius)?;
            }
            ShapeSpec::Polygon { vertices } => {
                if d != 2 {
                    return Err(FieldError::new(
                        format!("{f}.shape"),
                        "a Polygon is a 2D shape",
                    ));
                }
                if vertices.len() < 3 || vertices.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(FieldError::new(
                        format!("{f}.shape.Polygon.vertices"),
                        "needs at least 3 finite vertices",
                    ));
                }
            }
        }
        if let MotionSpec::Velocity(v) = &o.motion {
            finite_vec(&format!("{f}.motion"), v, d)?;
            if !has(Effect::ObstacleMotion) {
                return Err(FieldError::new(
                    "effects",
                    format!(
                        "obstacle {k} ('{}') moves: add the ObstacleMotion effect",
                        o.name
                    ),
                ));
            }
        }
        if let Some(t) = &s.tank {
            let (lo, hi) = shape_bounds(&o.shape, d);
            if (0..d).any(|a| hi[a] <= t.min[a] || lo[a] >= t.max[a]) {
                return Err(FieldError::new(
                    format!("{f}.shape"),
                    "the obstacle lies entirely outside the tank",
                ));
            }
        }
    }
    Ok(())
}
