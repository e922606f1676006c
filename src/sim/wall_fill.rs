//! Whether the tank's walls fill every fluid particle's kernel support: how far a support reaches
//! past the walls' last layer of dummy particles, recorded once per advection step.
//!
//! Why: a wall is `wall_layers` layers deep, enough for the scene's h (⌈2h/dx⌉). An adaptive h
//! grows as a gas expands, and by a wall its support can outgrow them: in Toro's test 1 the gas
//! by the closed end falls to about half its density, so h doubles and the support reaches 8 dx
//! into a wall 4 dx deep. The wall's share of that particle's density sum and of its pressure
//! force is then short, so it reads too thin (0.37 against the exact 0.51) and drifts into the
//! wall, where only the put-back net stops it (21 put-backs in 0.2 s; none with 10 layers). The
//! reach is measured before anything acts on it, so a wall too thin for its fluid shows in
//! summary.json (`support_past_wall`) and in the run's closing line.

use super::state::{SimClock, SphState};
use bevy::prelude::*;
use rayon::prelude::*;

/// The furthest any fluid particle's support reaches past the tank walls' last layer, in particle
/// spacings (0 when every support is filled). A particle is taken at the face when it has grazed
/// past it: how deep it went is the put-back's measure (`deepest_face_crossing`), not the wall's
/// fill.
pub fn support_past_walls<const D: usize>(st: &SphState<D>) -> f32 {
    let p = &st.particles;
    // With one fixed h every support is the kernel's, and a particle at a face is the deepest
    // reach: the walls are built to hold that, so skip the walk unless the scene made them
    // thinner (`wall_layers`) or lets h grow.
    if !st.scheme.adaptive() && st.scheme.kernel.support() <= st.wall_depth {
        return 0.0;
    }
    let support_per_h = st.scheme.kernel.support() / st.scheme.kernel.h;
    let reach_past = (0..p.len())
        .into_par_iter()
        .with_min_len(1024)
        .filter(|&i| p.kind[i].is_fluid())
        .map(|i| {
            let support = support_per_h * p.h[i];
            st.solids
                .iter()
                .zip(&st.solid_offsets)
                .filter_map(|(solid, offset)| solid.wall_clearance(p.pos[i], *offset))
                .map(|clearance| support - clearance.max(0.0) - st.wall_depth)
                .fold(0.0f32, f32::max)
        })
        .reduce(|| 0.0, f32::max);
    reach_past / st.dx
}

/// Keeps the run's largest reach in the clock.
pub fn record_wall_fill<const D: usize>(st: Res<SphState<D>>, mut clock: ResMut<SimClock>) {
    clock.support_past_wall = clock.support_past_wall.max(support_past_walls(&st));
}
