//! The fluid, its equation of state, the effects it names and the scheme's numbers (CFL,
//! output intervals, wall layers).

use super::super::field_error::FieldError;
use super::super::spec::*;
use super::Check;
use super::{finite_vec, positive};
use crate::core::eos::EquationOfState;
use crate::core::riemann::Dissipation;

pub(super) fn check(s: &SceneSpec) -> Check {
    let d = s.dimension;
    if !(1..=3).contains(&d) {
        return Err(FieldError::new(
            "dimension",
            format!("must be 1, 2 or 3, got {d}"),
        ));
    }
    positive("particle_spacing", s.particle_spacing)?;
    positive("smoothing_ratio", s.smoothing_ratio)?;
    if !(0.9..=4.0).contains(&s.smoothing_ratio) {
        return Err(FieldError::new(
            "smoothing_ratio",
            format!(
                "h/dx = {} is outside 0.9..4 (1.3 is usual)",
                s.smoothing_ratio
            ),
        ));
    }
    positive("fluid.density", s.fluid.density)?;
    if !(s.fluid.viscosity.is_finite() && s.fluid.viscosity >= 0.0) {
        return Err(FieldError::new(
            "fluid.viscosity",
            format!("must be zero or positive, got {}", s.fluid.viscosity),
        ));
    }
    if let Some(c) = s.fluid.sound_speed {
        positive("fluid.sound_speed", c)?;
    }
    if let Some(u) = s.fluid.reference_velocity {
        positive("fluid.reference_velocity", u)?;
    }
    let has = |e: Effect| s.effects.contains(&e);
    let gas = matches!(s.fluid.eos, EquationOfState::IdealGas { .. });
    match s.fluid.eos {
        EquationOfState::Tait { gamma } if !(gamma >= 1.0 && gamma.is_finite()) => {
            return Err(FieldError::new(
                "fluid.eos.Tait.gamma",
                format!("must be at least 1, got {gamma}"),
            ));
        }
        EquationOfState::IdealGas { gamma } if !(gamma > 1.0 && gamma.is_finite()) => {
            return Err(FieldError::new(
                "fluid.eos.IdealGas.gamma",
                format!("must exceed 1, got {gamma}"),
            ));
        }
        _ => {}
    }
    if gas && !has(Effect::EnergyEquation) {
        return Err(FieldError::new(
            "effects",
            "the IdealGas equation of state needs the EnergyEquation effect",
        ));
    }
    if !gas && has(Effect::EnergyEquation) {
        return Err(FieldError::new(
            "effects",
            "EnergyEquation is only meaningful with fluid.eos: IdealGas(..)",
        ));
    }
    if !(s.fluid.conductivity >= 0.0 && s.fluid.conductivity.is_finite()) {
        return Err(FieldError::new(
            "fluid.conductivity",
            format!("must be zero or positive, got {}", s.fluid.conductivity),
        ));
    }
    if s.fluid.conductivity > 0.0 && !gas {
        return Err(FieldError::new(
            "fluid.conductivity",
            "artificial conductivity acts on a gas's internal energy: it needs fluid.eos: IdealGas(..)",
        ));
    }
    if has(Effect::AdaptiveSmoothingLength) {
        // The adaptive solve is itself a density summation, and the viscous and shifting
        // stages are written for one h (their pair terms are not yet symmetrised over h_i, h_j).
        refuse_with(
            &has,
            Effect::AdaptiveSmoothingLength,
            &[
                (
                    Effect::DensityReinitialisation,
                    "the adaptive solve already sets the density by summation",
                ),
                (
                    Effect::Viscosity,
                    "the viscous term is not yet formulated for a varying h",
                ),
                (
                    Effect::ParticleShifting,
                    "shifting is not yet formulated for a varying h",
                ),
            ],
        )?;
    }
    if has(Effect::Viscosity) && s.fluid.viscosity <= 0.0 {
        return Err(FieldError::new(
            "fluid.viscosity",
            "the Viscosity effect needs a positive viscosity",
        ));
    }
    if has(Effect::Turbulence) && !has(Effect::Viscosity) {
        // The eddy viscosity is added to μ in the viscous term, which only Viscosity schedules.
        return Err(FieldError::new(
            "effects",
            "Turbulence adds an eddy viscosity to the viscous term: name Viscosity too",
        ));
    }
    if has(Effect::Air) {
        air(s, gas, &has)?;
    }
    if !(s.fluid.smagorinsky > 0.0 && s.fluid.smagorinsky <= 1.0) {
        return Err(FieldError::new(
            "fluid.smagorinsky",
            format!(
                "must be in (0, 1] (the usual values are 0.1-0.2), got {}",
                s.fluid.smagorinsky
            ),
        ));
    }
    if has(Effect::Gravity) {
        finite_vec("gravity", &s.gravity, d)?;
        if s.gravity.iter().all(|g| *g == 0.0) {
            return Err(FieldError::new(
                "gravity",
                "the Gravity effect needs a non-zero gravity vector",
            ));
        }
    } else if !s.gravity.is_empty() {
        finite_vec("gravity", &s.gravity, d)?;
    }
    if !gas && !has(Effect::Gravity) && s.fluid.sound_speed.is_none() {
        return Err(FieldError::new(
            "fluid.sound_speed",
            "a liquid without Gravity needs an explicit sound speed",
        ));
    }
    if let Dissipation::LowDissipation { eta } = s.riemann.dissipation
        && !(eta.is_finite() && eta > 0.0)
    {
        {
            return Err(FieldError::new(
                "riemann.dissipation.LowDissipation.eta",
                format!("must be positive, got {eta}"),
            ));
        }
    }
    if matches!(s.scheme, crate::core::riemann::PairScheme::Classic { .. })
        && s.riemann.reconstruction != crate::core::reconstruction::Reconstruction::None
    {
        return Err(FieldError::new(
            "riemann.reconstruction",
            "reconstructs the Riemann states, and the Classic scheme solves no Riemann problem: name `scheme: Riemann` or drop it",
        ));
    }
    if let crate::core::riemann::PairScheme::Classic { alpha } = s.scheme
        && !(alpha.is_finite() && alpha >= 0.0)
    {
        return Err(FieldError::new(
            "scheme.Classic.alpha",
            format!("must be zero or positive, got {alpha}"),
        ));
    }
    positive("cfl.advection", s.cfl.advection)?;
    positive("cfl.acoustic", s.cfl.acoustic)?;
    positive("cfl.viscous", s.cfl.viscous)?;
    // A tiny CFL number is a run that never ends (1e-3 already means ~1000× the usual steps).
    for (k, v) in [
        ("cfl.advection", s.cfl.advection),
        ("cfl.acoustic", s.cfl.acoustic),
        ("cfl.viscous", s.cfl.viscous),
    ] {
        if v < 1e-3 {
            return Err(FieldError::new(
                k,
                format!(
                    "{v} is too small (at least 0.001; the usual values are 0.1-0.6): the run would take forever"
                ),
            ));
        }
    }
    if s.cfl.advection > 1.0 || s.cfl.acoustic > 1.0 || s.cfl.viscous > 1.0 {
        return Err(FieldError::new(
            "cfl",
            "Courant numbers above 1 are unstable for this scheme",
        ));
    }
    positive("end_time", s.end_time)?;
    if !(s.output.interval.is_finite() && s.output.interval >= 0.0) {
        return Err(FieldError::new(
            "output.interval",
            format!("must be zero or positive, got {}", s.output.interval),
        ));
    }
    if !(s.output.probe_interval.is_finite() && s.output.probe_interval >= 0.0) {
        return Err(FieldError::new(
            "output.probe_interval",
            format!("must be zero or positive, got {}", s.output.probe_interval),
        ));
    }
    if let Some(l) = s.wall_layers
        && (l == 0 || l > 10)
    {
        {
            return Err(FieldError::new(
                "wall_layers",
                format!("must be 1..10, got {l}"),
            ));
        }
    }
    Ok(())
}

/// A two-phase run: the air fills a tank, its pairs with the liquid need the Riemann solver's
/// two-impedance solution, and the summation densities are single-phase.
fn air(s: &SceneSpec, gas: bool, has: &impl Fn(Effect) -> bool) -> Check {
    positive("fluid.air.density", s.fluid.air.density)?;
    if let Some(c) = s.fluid.air.sound_speed {
        positive("fluid.air.sound_speed", c)?;
    }
    if !(s.fluid.air.viscosity.is_finite() && s.fluid.air.viscosity >= 0.0) {
        return Err(FieldError::new(
            "fluid.air.viscosity",
            format!("must be zero or positive, got {}", s.fluid.air.viscosity),
        ));
    }
    if s.fluid.air.density >= s.fluid.density {
        return Err(FieldError::new(
            "fluid.air.density",
            format!(
                "the air must be lighter than the fluid ({} kg/m³), got {}",
                s.fluid.density, s.fluid.air.density
            ),
        ));
    }
    if s.tank.is_none() {
        return Err(FieldError::new(
            "effects",
            "Air fills a tank's empty space: the scene needs a tank",
        ));
    }
    if gas {
        return Err(FieldError::new(
            "effects",
            "Air is a second phase beside a liquid, not beside fluid.eos: IdealGas(..)",
        ));
    }
    if matches!(s.scheme, crate::core::riemann::PairScheme::Classic { .. }) {
        return Err(FieldError::new(
            "scheme",
            "Air needs the Riemann pair scheme: its water-air pairs are solved with each side's own impedance",
        ));
    }
    refuse_with(
        has,
        Effect::Air,
        &[
            (
                Effect::DensityReinitialisation,
                "the density summation is written for one phase",
            ),
            (
                Effect::AdaptiveSmoothingLength,
                "the adaptive solve is a density summation, written for one phase",
            ),
        ],
    )
}

/// Refuses `effect` beside any of `others` the scene names, saying why they do not combine.
fn refuse_with(has: &impl Fn(Effect) -> bool, effect: Effect, others: &[(Effect, &str)]) -> Check {
    match others.iter().find(|(other, _)| has(*other)) {
        Some((other, why)) => Err(FieldError::new(
            "effects",
            format!("{effect:?} cannot be combined with {other:?}: {why}"),
        )),
        None => Ok(()),
    }
}
