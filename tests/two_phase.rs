//! Contract: the `Air` effect (src/core/phases.rs) fills a tank's empty space with a second phase
//! and leaves still water still.
//! - The air takes exactly the lattice cells no fluid block or obstacle takes: in
//!   `scenes/hydrostatic_2d.ron` (1.0 × 0.8 m tank, 0.5 m of water, dx = 0.01 m) the 100 × 30
//!   cells above the water; in `scenes/dam_break_obstacle_2d.ron` none inside the obstacle (the
//!   rule a fluid block's lattice follows too, `geometry::clear_of_solids`; until 2026-12-24 the
//!   air kept half a spacing off the face), and none closer than 3/4 dx to a water particle (the
//!   lattice puts them a whole dx away where a block starts on it).
//! - Water under air after 1 s: the mid-depth pressure within 1 % of ρ0·g·d (the still-water bound
//!   of tests/hydrostatic.rs; the air's weight on the surface adds 0.01 %), the largest speed of
//!   either phase below 1 % of √(gH) (the speed scale of any sloshing the start could cause),
//!   no wall put-back (so nothing held the phases apart but the pair forces), and the gauge
//!   reading the water as the single-phase run does, within dx/4 (it sees the liquid only).
//!
//! Measured (2026-12-22): +0.24 %, 0.0006 m/s, no put-back, level 0.4999 m against 0.5000 m.
//! Broken once each: the fill without the fluid blocks' exclusion → 8000 air particles, not
//! 3000; the gauge counting the air too → level 0.5075 m (its scan stops a spacing above the
//! highest water particle); water–air pairs solved with the single-phase solver's mean impedance
//! and mean pressure → the run fails at its first step (NaN: the air takes half the water's
//! pressure at the surface).

mod common;
use sluice::core::integrate::max_speed;
use sluice::core::particles::Kind;
use sluice::scene::build::build_particles;
use sluice::sim::{SimClock, SphState};

const AIR: &str = r#"effects=["Gravity","Viscosity","Air"]"#;

#[test]
fn air_fills_the_cells_no_block_or_obstacle_takes() {
    let scene = common::scene("hydrostatic_2d.ron", &[AIR]);
    let (parts, _) = build_particles::<2>(&scene);
    assert_eq!(parts.air_count(), 3000);
    assert_eq!(
        parts.kind.iter().filter(|k| **k == Kind::Fluid).count(),
        5000
    );
    // Above the water, at rest, at the air's density (its hydrostatic head, 3.5 Pa at most over
    // ρ_a c0² = 1.2 kPa: +0.3 %).
    for i in (0..parts.len()).filter(|&i| parts.kind[i] == Kind::Air) {
        assert!(parts.pos[i][1] > 0.5 && parts.pos[i][1] < 0.8);
        assert!(
            (parts.rho[i] / 1.204 - 1.0).abs() < 0.01,
            "{}",
            parts.rho[i]
        );
    }

    let scene = common::scene("dam_break_obstacle_2d.ron", &[AIR]);
    let dx = scene.particle_spacing as f32;
    let (parts, solids) = build_particles::<2>(&scene);
    assert!(parts.air_count() > 0);
    let air: Vec<usize> = (0..parts.len())
        .filter(|&i| parts.kind[i] == Kind::Air)
        .collect();
    let water: Vec<usize> = (0..parts.len())
        .filter(|&i| parts.kind[i] == Kind::Fluid)
        .collect();
    for &i in &air {
        for s in &solids {
            if let sluice::scene::build::SolidGeometry::Obstacle { shape, .. } = &s.geometry {
                assert!(shape.signed_distance(parts.pos[i]) >= 0.0);
            }
        }
        let nearest = water
            .iter()
            .map(|&j| (parts.pos[i] - parts.pos[j]).norm())
            .fold(f32::MAX, f32::min);
        assert!(nearest >= 0.75 * dx, "air {i} is {nearest} m from water");
    }
}

fn level_and_state(effects: &str) -> (f64, f64, f64, u64) {
    let scene = common::scene("hydrostatic_2d.ron", &[effects]);
    let mut app = common::run(scene, Some(1.0), |_| {});
    let mid = *common::probe_rows(&mut app, "mid_depth")
        .last()
        .unwrap()
        .first()
        .unwrap();
    let level = *common::probe_rows(&mut app, "level")
        .last()
        .unwrap()
        .first()
        .unwrap();
    let world = app.world();
    let vmax = max_speed(&world.resource::<SphState<2>>().particles) as f64;
    (
        mid,
        level,
        vmax,
        world.resource::<SimClock>().wall_put_backs,
    )
}

#[test]
fn still_water_under_air_stays_still() {
    let (rho0, g, depth_h, d, dx) = (1000.0, 9.81, 0.5f64, 0.25, 0.01);
    let (mid, level, vmax, put_backs) = level_and_state(AIR);
    let (_, single_level, ..) = level_and_state(r#"effects=["Gravity","Viscosity"]"#);
    let exact = rho0 * g * d;
    let limit = 0.01 * (g * depth_h).sqrt();
    println!(
        "under air: mid-depth {mid:.1} Pa ({:+.3} %), level {level:.4} m (single phase \
         {single_level:.4}), max speed {vmax:.5} m/s (limit {limit:.5}), put-backs {put_backs}",
        100.0 * (mid - exact) / exact
    );
    assert!(((mid - exact) / exact).abs() < 0.01);
    assert!(vmax < limit, "max speed {vmax} exceeds 1 % of sqrt(gH)");
    assert_eq!(put_backs, 0);
    assert!((level - single_level).abs() < 0.25 * dx);
}
