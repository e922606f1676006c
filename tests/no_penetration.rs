//! Contract: the walls' own physics keeps the water out. Every sub-step a last-line net
//! (`PutBack`) puts any fluid particle found past a solid face back on it; a
//! check of positions *after* that net cannot fail, so this one counts how often the net had
//! something to do (`SimClock::wall_put_backs`, reported in summary.json) against the fluid
//! particle-steps it watched, over the first 0.5 s of every shipped scene (at its shipped
//! resolution unless noted).
//!
//! Bound: at most one put-back per 10⁵ fluid particle-steps (issue 13). Where the Riemann wall
//! state works, a particle stays about dx/2 off a face and crosses it never; a scheme that let
//! the water through would need the net on the order of once per particle per impact, i.e. a rate
//! of 10⁻³ or more during the impact phase. 10⁻⁵ leaves room for a rare graze where a jet's first
//! layer is squeezed against a face (its centre may pass the face by ~0.1 dx while still on the
//! fluid side of the first wall-particle row) and nothing more.
//! Broken once (2026-12-15): wall pairs given p_w = 0 in `core/rates.rs` → dam_break_2d's rate
//! rose to 2.9·10⁻² (2,557,295 put-backs in 8.9·10⁷ particle-steps) and the test failed.
//!
//! What counts (2026-12-17): the net acts on a particle more than `PUT_BACK_DEPTH` = 0.1 dx past
//! a face — the graze above, left to the wall's pressure — and `SimClock::deepest_face_crossing`
//! reports how deep any particle went before it acted (printed here, not asserted: past 0.1 dx
//! the net caps it, so a bound on it would check the net). Until then the net acted at the face
//! itself, and three scenes failed this bound: the seed's 2D obstacle case 2.0·10⁻⁴ (every
//! put-back at the block's two top corners, median depth 10⁻⁴ dx, deepest 0.028 dx in 0.5 s),
//! SPHERIC Test 2 5.7·10⁻⁵ and Lobovský 1.27·10⁻⁵ (96 % on the far wall and the floor beside
//! it, median depth 10⁻⁴ dx): a particle put on a face with its normal velocity removed sat at
//! zero pressure where the wall pushes nothing, and was caught again at each graze. With the
//! net acting past 0.1 dx the same 0.5 s need it 243, 64 and 7 times (1.1·10⁻⁶, 3.0·10⁻⁶,
//! 1.3·10⁻⁷), deepest 0.119, 0.146 and 0.103 dx: the wall's pressure turned the grazes back.
//! Broken again with this net: wall pairs given p_w = 0 → dam_break_2d 5,388 put-backs in
//! 9.0·10⁷ particle-steps (6.0·10⁻⁵, deepest 0.109 dx) and the test failed — 6× over the bound
//! where the old net saw 2.9·10⁻²: the mirrored velocity's dissipation still holds most grazes.
//! And `PUT_BACK_DEPTH` = 0 is the old net, under which those three scenes fail again.

mod common;
use sluice::sim::SimClock;
use sluice::validation::{MAX_PUT_BACKS_PER_1E5, NetCount};

fn check(name: &str, overrides: &[&str]) {
    let scene = common::scene(name, overrides);
    let until = scene.end_time.min(0.5);
    let app = common::run(scene, Some(until), |_| {});
    let clock = app.world().resource::<SimClock>();
    let rate = NetCount::of(clock).per_1e5();
    println!(
        "{name}: {} put-backs in {} fluid particle-steps ({rate:.3} per 10⁵, bound \
         {MAX_PUT_BACKS_PER_1E5}); deepest past a face {:.3} dx",
        clock.wall_put_backs, clock.fluid_particle_steps, clock.deepest_face_crossing
    );
    assert!(clock.fluid_particle_steps > 0);
    assert!(
        rate <= MAX_PUT_BACKS_PER_1E5,
        "{name}: the wall physics let fluid past a face {} times in {} fluid particle-steps \
         ({rate:.3} per 10⁵)",
        clock.wall_put_backs,
        clock.fluid_particle_steps
    );
}

#[test]
fn hydrostatic_2d_keeps_fluid_out_of_walls() {
    check("hydrostatic_2d.ron", &[]);
}

#[test]
fn hydrostatic_3d_keeps_fluid_out_of_walls() {
    check("hydrostatic_3d.ron", &[]);
}

#[test]
fn sod_shock_tube_1d_keeps_gas_out_of_walls() {
    check("sod_shock_tube_1d.ron", &[]);
}

#[test]
fn dam_break_obstacle_2d_keeps_fluid_out_of_walls_and_obstacle() {
    check("dam_break_obstacle_2d.ron", &[]);
}

#[test]
fn dam_break_2d_keeps_fluid_out_of_walls() {
    check("dam_break_2d.ron", &[]);
}

#[test]
fn lobovsky_2d_keeps_fluid_out_of_walls() {
    check("lobovsky_2d.ron", &[]);
}

#[test]
fn dambreak_val2d_keeps_fluid_out_of_walls() {
    check("bench/dambreak_val2d.ron", &[]);
}

#[test]
fn spheric_test2_3d_keeps_fluid_out_of_walls_and_box() {
    check("spheric_test2_3d.ron", &[]);
}

/// The seed's 3D case at 2 cm (H/dx = 20) rather than its shipped 1 cm: 0.5 s at 1 cm costs
/// minutes of CI for the same geometry.
#[test]
fn dam_break_obstacle_3d_keeps_fluid_out_of_walls_and_block() {
    check("dam_break_obstacle_3d.ron", &["particle_spacing=0.02"]);
}
