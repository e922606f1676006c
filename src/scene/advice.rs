//! Warnings for settings that load but are known to do badly for the flow a scene sets up:
//! printed by `sluice run` and shown by the window, never an error (the scene may mean it).

use super::spec::*;
use crate::core::riemann::{Dissipation, PairScheme};

/// One line per setting this scene's flow is known to do badly with.
pub fn warnings(s: &SceneSpec) -> Vec<String> {
    let mut out = vec![];
    if still_water(s) && limiter_anywhere(s) {
        out.push(
            "the water starts at rest and stays in the tank (no initial velocity, no moving body), \
             but `riemann.dissipation` is the low-dissipation limiter (the default), which damps \
             only compressing pairs: a still tank's start-up waves are never damped and grow \
             (a 0.4 × 0.2 × 0.3 m tank at dx = 0.02 m moves at 0.02 m/s after 1 s and 0.14 m/s \
             after 2.5 s). For water that should stay or come to rest name \
             `riemann: (dissipation: Full)` (docs/scenes.md, \"Which settings for which flow\")"
                .to_owned(),
        );
    }
    out
}

/// Whether any pair is solved with the limiter (the Riemann scheme with `LowDissipation` in
/// the fluid or at the walls).
fn limiter_anywhere(s: &SceneSpec) -> bool {
    let limiter = |d: Dissipation| matches!(d, Dissipation::LowDissipation { .. });
    s.scheme == PairScheme::Riemann
        && (limiter(s.riemann.dissipation) || s.riemann.wall_dissipation.is_some_and(limiter))
}

/// A liquid at rest under gravity in a tank whose floor it covers with one level surface, with
/// nothing to set it moving: no block velocity or flow field and no moving obstacle. (A dam
/// break's column covers part of the floor only.)
fn still_water(s: &SceneSpec) -> bool {
    let Some(t) = &s.tank else { return false };
    let d = s.dimension;
    let vertical = d - 1;
    let dx = s.particle_spacing;
    let moving = s.fluid_blocks.iter().any(|b| {
        b.flow.is_some() || b.velocity.as_ref().is_some_and(|v| v.iter().any(|&x| x != 0.0))
    }) || s
        .obstacles
        .iter()
        .any(|o| matches!(o.motion, MotionSpec::Velocity(_)));
    let top = s.fluid_blocks.iter().map(|b| b.max[vertical]).fold(f64::MIN, f64::max);
    let level = s
        .fluid_blocks
        .iter()
        .filter(|b| (b.max[vertical] - top).abs() < 0.5 * dx)
        .collect::<Vec<_>>();
    let covers_floor = (0..vertical).all(|a| {
        level.iter().map(|b| b.min[a]).fold(f64::MAX, f64::min) <= t.min[a] + 0.5 * dx
            && level.iter().map(|b| b.max[a]).fold(f64::MIN, f64::max) >= t.max[a] - 0.5 * dx
    });
    s.effects.contains(&Effect::Gravity)
        && !matches!(s.fluid.eos, crate::core::eos::EquationOfState::IdealGas { .. })
        && !moving
        && d >= 2
        && covers_floor
}

#[cfg(test)]
mod tests {
    //! Contract: the still-water warning fires for a tank of water at rest with the limiter, and
    //! not for a dam break, a body pushed through still water, or still water named with full
    //! dissipation (each case changes one thing of the first). Broken once: without the test
    //! that the water covers the tank's floor, the dam break was warned about too.
    use super::*;
    use crate::scene::parse_scene;

    fn scene(extra: &str, block_max_x: f64, riemann: &str) -> SceneSpec {
        let text = format!(
            r#"SceneSpec(dimension: 2, particle_spacing: 0.02, fluid: (density: 1000.0),
            gravity: [0.0, -9.81], effects: [Gravity{extra}], {riemann}
            tank: Some((min: [0.0, 0.0], max: [0.4, 0.4])),
            fluid_blocks: [(min: [0.0, 0.0], max: [{block_max_x}, 0.3])],
            end_time: 1.0)"#
        );
        parse_scene(&text, "t.ron".as_ref(), &[]).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn still_water_with_the_limiter_is_warned_about() {
        assert_eq!(warnings(&scene("", 0.4, "")).len(), 1);
        assert!(warnings(&scene("", 0.2, "")).is_empty(), "a dam break");
        assert!(
            warnings(&scene("", 0.4, "riemann: (dissipation: Full),")).is_empty(),
            "full dissipation named"
        );
        assert_eq!(
            warnings(&scene("", 0.4, "riemann: (dissipation: Full, wall_dissipation: Some(LowDissipation(eta: 3.0))),")).len(),
            1,
            "the limiter at the walls"
        );
        let mut pushed = scene("", 0.4, "");
        pushed.fluid_blocks[0].velocity = Some(vec![0.5, 0.0]);
        assert!(warnings(&pushed).is_empty(), "water set moving");
    }
}
