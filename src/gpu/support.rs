//! What the GPU path runs: the seed's scheme and its neighbours. Every other option is refused
//! here, in one line that names it, before a device is touched (no silent CPU fallback inside a
//! GPU run).

use super::GpuError;
use crate::core::eos::EquationOfState;
use crate::core::reconstruction::Reconstruction;
use crate::core::riemann::PairScheme;
use crate::core::scheme::Scheme;
use crate::geometry::shape::SolidShape;
use crate::geometry::solid::{SolidGeometry, SolidInfo};
use crate::scene::Effect;

/// The effects the GPU stages implement.
pub const GPU_EFFECTS: [Effect; 4] = [
    Effect::Gravity,
    Effect::Viscosity,
    Effect::KernelCorrection,
    Effect::DensityReinitialisation,
];

/// Whether a scene with this scheme, these solids and effects runs on the GPU path.
pub fn supports<const D: usize>(
    scheme: &Scheme<D>,
    solids: &[SolidInfo<D>],
    effects: &[Effect],
) -> Result<(), GpuError> {
    let refuse = |what: String| Err(GpuError::Unsupported(what));
    if D != 2 && D != 3 {
        return refuse(format!("dimension {D} (the GPU path runs 2D and 3D)"));
    }
    if let Some(e) = effects.iter().find(|e| !GPU_EFFECTS.contains(e)) {
        return refuse(format!(
            "effect {e:?} (the GPU path runs Gravity, Viscosity, KernelCorrection, \
             DensityReinitialisation)"
        ));
    }
    if let PairScheme::Classic { .. } = scheme.pair_scheme {
        return refuse("scheme Classic (the GPU path runs the Riemann scheme)".into());
    }
    if scheme.riemann.reconstruction != Reconstruction::None {
        return refuse("riemann.reconstruction (the GPU path runs first-order states)".into());
    }
    if let EquationOfState::IdealGas { .. } = scheme.eos.law {
        return refuse("eos IdealGas (the GPU path runs Linear and Tait)".into());
    }
    if scheme.periodic.is_some() {
        return refuse("a periodic domain".into());
    }
    for s in solids {
        let ok = matches!(
            s.geometry,
            SolidGeometry::Tank {
                interior: SolidShape::Box { .. },
                ..
            } | SolidGeometry::Obstacle {
                shape: SolidShape::Box { .. },
                ..
            }
        );
        if !ok {
            return refuse(format!(
                "solid '{}' (the GPU path runs box tanks and box obstacles)",
                s.name
            ));
        }
        if s.velocity != crate::core::vector::Vect::ZERO {
            return refuse(format!("moving solid '{}'", s.name));
        }
    }
    Ok(())
}
