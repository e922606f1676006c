//! The air of a two-phase run (`Air`, src/core/phases.rs) as a scene builds it: its equation of
//! state and the particles that fill the tank's empty space.

use super::derived::Derived;
use super::spec::*;
use crate::core::eos::{Eos, EquationOfState};
use crate::core::lattice::lattice_indices;
use crate::core::particles::{Kind, Particles};
use crate::core::phases::AirPhase;
use crate::core::vector::Vect;
use crate::geometry::solid::{SolidGeometry, SolidInfo};

/// The air's constants when the scene names `Air` (its viscosity only with `Viscosity`).
pub(super) fn air_phase(s: &SceneSpec, dr: &Derived) -> Option<AirPhase> {
    s.effects.contains(&Effect::Air).then(|| AirPhase {
        eos: air_eos(s, dr),
        viscosity: if s.effects.contains(&Effect::Viscosity) {
            s.fluid.air.viscosity as f32
        } else {
            0.0
        },
    })
}

/// The air's equation of state: linear about its own density, at `fluid.air.sound_speed` or
/// the liquid's c0.
fn air_eos(s: &SceneSpec, dr: &Derived) -> Eos {
    Eos {
        law: EquationOfState::Linear,
        rho0: s.fluid.air.density as f32,
        c0: s.fluid.air.sound_speed.map_or(dr.c0, |c| c as f32),
    }
}

/// With `Air` named, fills the tank's interior with air particles where no fluid block or obstacle is, on the
/// lattice of spacing dx from the tank's `min` corner (the fluid blocks' own lattice wherever a
/// block starts on it, as the dam breaks' columns in a tank corner do), at rest in hydrostatic
/// balance below the tank's top. A lattice point within dx/4 of a block is the block's; one
/// whose centre is inside an obstacle is the obstacle's, as a fluid block's is
/// ([`crate::geometry::clear_of_solids`]).
pub(super) fn fill_with_air<const D: usize>(
    parts: &mut Particles<D>,
    s: &SceneSpec,
    solids: &[SolidInfo<D>],
    dr: &Derived,
) {
    let Some(t) = s.tank.as_ref().filter(|_| s.effects.contains(&Effect::Air)) else {
        return;
    };
    let dx = dr.dx;
    let (lo, hi): (Vect<D>, Vect<D>) = (Vect::from_slice(&t.min), Vect::from_slice(&t.max));
    let eos = air_eos(s, dr);
    let mut counts = [0usize; D];
    for k in 0..D {
        counts[k] = ((hi[k] - lo[k]) / dx + 1e-3).floor() as usize;
    }
    let margin = 0.25 * dx;
    let in_block = |x: Vect<D>| {
        s.fluid_blocks.iter().any(|b| {
            (0..D).all(|k| x[k] > b.min[k] as f32 - margin && x[k] < b.max[k] as f32 + margin)
        })
    };
    let shapes: Vec<_> = solids
        .iter()
        .filter_map(|so| match &so.geometry {
            SolidGeometry::Obstacle { shape, .. } => Some(shape.clone()),
            SolidGeometry::Tank { .. } => None,
        })
        .collect();
    let in_obstacle = |x: Vect<D>| !crate::geometry::clear_of_solids(&shapes, x);
    let cell = dx.powi(D as i32);
    for idx in lattice_indices(counts) {
        let mut x = lo;
        for k in 0..D {
            x[k] += (idx[k] as f32 + 0.5) * dx;
        }
        if in_block(x) || in_obstacle(x) {
            continue;
        }
        let p = eos.rho0 * dr.gravity_magnitude * (hi[D - 1] - x[D - 1]).max(0.0);
        let rho = eos.density_for_pressure(p);
        parts.push(Kind::Air, x, Vect::ZERO, rho, p, eos.c0, 0.0, rho * cell);
    }
}
