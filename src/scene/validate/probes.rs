//! The probes: unique file-safe names, positions and axes in the scene's dimension.

use super::super::field_error::FieldError;
use super::super::spec::*;
use super::Check;
use super::finite_vec;

pub(super) fn check(s: &SceneSpec) -> Check {
    let d = s.dimension;
    let mut names = std::collections::HashSet::new();
    for (k, p) in s.probes.iter().enumerate() {
        let f = format!("probes[{k}]");
        if p.name().is_empty() || !names.insert(p.name().to_owned()) {
            return Err(FieldError::new(
                format!("{f}.name"),
                "probe names must be non-empty and unique",
            ));
        }
        if p.name().contains(['/', '\\']) {
            return Err(FieldError::new(
                format!("{f}.name"),
                "a probe name becomes a file name: no slashes",
            ));
        }
        match p {
            ProbeSpec::Pressure { at, .. } => finite_vec(&format!("{f}.at"), at, d)?,
            ProbeSpec::WallLoad {
                at, normal, size, ..
            } => {
                finite_vec(&format!("{f}.at"), at, d)?;
                finite_vec(&format!("{f}.normal"), normal, d)?;
                if normal.iter().all(|c| *c == 0.0) {
                    return Err(FieldError::new(
                        format!("{f}.normal"),
                        "the face's normal must not be zero",
                    ));
                }
                if let Some(size) = size
                    && !(size.is_finite() && *size > 0.0)
                {
                    return Err(FieldError::new(
                        format!("{f}.size"),
                        "the sensor's side must be a positive length in metres",
                    ));
                }
            }
            ProbeSpec::WaterHeight { at, .. } => {
                if d < 2 {
                    return Err(FieldError::new(
                        &f,
                        "a water-height gauge needs a vertical axis (2D or 3D)",
                    ));
                }
                finite_vec(&format!("{f}.at"), at, d - 1)?
            }
            ProbeSpec::SurgeFront { axis, .. } if *axis >= d => {
                return Err(FieldError::new(
                    format!("{f}.axis"),
                    format!("must be below the dimension {d}"),
                ));
            }
            _ => {}
        }
    }
    Ok(())
}
