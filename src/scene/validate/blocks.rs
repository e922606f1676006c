//! The fluid blocks, and the particle budget the scene would allocate.

use super::super::field_error::FieldError;
use super::super::spec::*;
use super::Check;
use super::{BYTES_PER_PARTICLE, MAX_PARTICLES, finite_vec, ordered_box, positive, shape_bounds};
use super::distance::shape_signed_distance;
use crate::core::eos::EquationOfState;

pub(super) fn check(s: &SceneSpec) -> Check {
    let d = s.dimension;
    let dx = s.particle_spacing;
    let gas = matches!(s.fluid.eos, EquationOfState::IdealGas { .. });
    if s.fluid_blocks.is_empty() {
        return Err(FieldError::new(
            "fluid_blocks",
            "a scene needs at least one fluid block",
        ));
    }
    let mut estimate = 0.0;
    if let Some(t) = &s.tank {
        // Wall particles: the shell of `layers` spacings around the tank. Building them walks the
        // whole lattice box, so that box is bounded too.
        let layers = crate::scene::build::wall_layers(s) as f64;
        let inner: f64 = (0..d)
            .map(|a| ((t.max[a] - t.min[a]) / dx).round())
            .product();
        let outer: f64 = (0..d)
            .map(|a| ((t.max[a] - t.min[a]) / dx).round() + 2.0 * layers)
            .product();
        estimate += outer - inner;
        if outer > 20.0 * MAX_PARTICLES {
            return Err(FieldError::new(
                "particle_spacing",
                format!(
                    "the tank spans about {outer:.3e} lattice points at this spacing, which exceeds the limit of {:.0e}; use a larger spacing",
                    20.0 * MAX_PARTICLES
                ),
            ));
        }
    }
    for (k, b) in s.fluid_blocks.iter().enumerate() {
        let f = format!("fluid_blocks[{k}]");
        ordered_box(&f, &b.min, &b.max, d)?;
        if let Some(v) = &b.velocity {
            finite_vec(&format!("{f}.velocity"), v, d)?;
        }
        if let Some(j) = b.jitter
            && !(j.is_finite() && (0.0..=0.4).contains(&j))
        {
            // Beyond 0.4 dx particles may swap places or start inside a wall.
            return Err(FieldError::new(
                format!("{f}.jitter"),
                format!("must be between 0 and 0.4 (a fraction of dx), got {j}"),
            ));
        }
        let mut count = 1.0;
        for a in 0..d {
            let n = ((b.max[a] - b.min[a]) / dx).round();
            if n < 1.0 {
                return Err(FieldError::new(
                    &f,
                    format!(
                        "is thinner than one particle spacing ({dx} m) along axis {a}: it would hold no particle"
                    ),
                ));
            }
            count *= n;
        }
        estimate += count;
        // Refuse before anything scans or allocates per particle.
        if estimate > MAX_PARTICLES {
            return Err(FieldError::new(
                "particle_spacing",
                format!(
                    "about {estimate:.3e} particles (~{:.1} GiB) exceeds the limit of {MAX_PARTICLES:.0e}; use a larger spacing",
                    estimate * BYTES_PER_PARTICLE / (1u64 << 30) as f64
                ),
            ));
        }
        if let Some(t) = &s.tank {
            let tol = 1e-6 * dx;
            if (0..d).any(|a| b.min[a] < t.min[a] - tol || b.max[a] > t.max[a] + tol) {
                return Err(FieldError::new(&f, "extends outside the tank"));
            }
        }
        if let Some(p) = &s.periodic {
            let tol = 1e-6 * dx;
            if (0..d).any(|a| b.min[a] < p.min[a] - tol || b.max[a] > p.max[a] + tol) {
                return Err(FieldError::new(&f, "extends outside the periodic box"));
            }
        }
        if let Some(InitialFlow::TaylorGreen {
            amplitude,
            wavelength,
            background_pressure,
        }) = b.flow
        {
            if d < 2 {
                return Err(FieldError::new(
                    format!("{f}.flow"),
                    "TaylorGreen is a 2D flow (the first two axes of a 2D or 3D scene)",
                ));
            }
            if !amplitude.is_finite() || !background_pressure.is_finite() {
                return Err(FieldError::new(
                    format!("{f}.flow"),
                    "amplitude and background_pressure must be finite",
                ));
            }
            positive(&format!("{f}.flow.wavelength"), wavelength)?;
            if gas {
                return Err(FieldError::new(
                    format!("{f}.flow"),
                    "an initial flow field is for liquids (its pressure is set through ρ0)",
                ));
            }
        }
        if gas {
            positive(&format!("{f}.density"), b.density.unwrap_or(f64::NAN)).map_err(|_| {
                FieldError::new(
                    format!("{f}.density"),
                    "a gas block needs a positive density",
                )
            })?;
            positive(&format!("{f}.pressure"), b.pressure.unwrap_or(f64::NAN)).map_err(|_| {
                FieldError::new(
                    format!("{f}.pressure"),
                    "a gas block needs a positive pressure",
                )
            })?;
        }
        // A block fills around the obstacles in it (its lattice points inside a solid are left
        // out when it is built); one with no point outside them holds nothing.
        let inside: Vec<&ObstacleSpec> = s
            .obstacles
            .iter()
            .filter(|obs| {
                let (lo, hi) = shape_bounds(&obs.shape, d);
                (0..d).all(|a| b.min[a] < hi[a] && b.max[a] > lo[a])
            })
            .collect();
        if !inside.is_empty() && !block_has_clear_point(b, &inside, dx, d) {
            return Err(FieldError::new(
                &f,
                format!(
                    "lies inside obstacle '{}': none of its lattice points is outside the solid",
                    inside
                        .iter()
                        .map(|o| o.name.as_str())
                        .collect::<Vec<_>>()
                        .join("', '")
                ),
            ));
        }
    }
    Ok(())
}

/// Whether any fluid lattice point of block `b` is outside every obstacle (the builder's rule,
/// [`crate::geometry::clear_of_solids`]).
fn block_has_clear_point(b: &FluidBlock, obstacles: &[&ObstacleSpec], dx: f64, d: usize) -> bool {
    // Up to three axes; the unused ones have a single point.
    let n: [usize; 3] =
        std::array::from_fn(|a| if a < d { ((b.max[a] - b.min[a]) / dx).round() as usize } else { 1 });
    crate::core::lattice::lattice_indices(n).any(|idx| {
        let p: Vec<f64> = (0..d)
            .map(|a| b.min[a] + (idx[a] as f64 + 0.5) * dx)
            .collect();
        obstacles
            .iter()
            .all(|o| shape_signed_distance(&o.shape, &p) >= 0.0)
    })
}
