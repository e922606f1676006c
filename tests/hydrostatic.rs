//! Contract: still water stays still. After 1 s in `scenes/hydrostatic_2d.ron` (depth H = 0.5 m),
//! the pressure at a probe at depth d is within 1 % of ρ0·g·d (issue 13's bound; it was 2 %) and
//! the largest particle speed is below 1% of √(gH) (the speed scale of any sloshing the start-up
//! could cause). In 3D (`scenes/hydrostatic_3d.ron`, a closed tank 0.4 × 0.2 m, 0.3 m deep,
//! dx = 0.02 m) the bound is issue 13's too: mid-depth pressure within 1 % at 1 s and still at
//! 5 s, speed below 1 % of √(gH) at 5 s. Broken once each (2026-12-15): `wall_pressure: Clamped`
//! → +8.9 % at 1 s; `pressure_jump: Total` → +14 % at 5 s, speed 1.1 % of √(gH);
//! `pressure_gradient: Raw` → 3D +1.08 % at 1 s, 2D −1.00 %.
//!
//! The last is the cause named by `still_water_with_the_raw_gradient_is_off_by_the_lattice_moment`:
//! the SPH gradient of a linear pressure field on the starting lattice is M·∇p, M = 1.0105 (2D)
//! and 0.9935 (3D) for the cubic spline at h = 1.3 dx (`src/core/lattice_sums.rs`), so with the
//! raw gradient still water balances gravity at ∇p = ρ0·g/M: −1.04 % in 2D, +0.66 % in 3D.

mod common;
use sluice::core::integrate::max_speed;
use sluice::sim::SphState;
use sluice::sim::probes::{Probe, ProbeSeries};

#[test]
fn still_water_keeps_hydrostatic_pressure_and_stays_at_rest() {
    let scene = common::scene("hydrostatic_2d.ron", &[]);
    let (rho0, g, depth_h): (f64, f64, f64) = (1000.0, 9.81, 0.5);
    let mut app = common::run(scene, Some(1.0), |_| {});
    let world = app.world_mut();
    let vmax = max_speed(&world.resource::<SphState<2>>().particles) as f64;
    let limit = 0.01 * (g * depth_h).sqrt();
    println!("max speed after 1 s: {vmax:.5} m/s (limit {limit:.5})");
    assert!(
        vmax < limit,
        "max speed {vmax} exceeds 1% of sqrt(gH) = {limit}"
    );
    let mut q = world.query::<(&Probe, &ProbeSeries)>();
    let mut checked = 0;
    for (probe, series) in q.iter(world) {
        if probe.spec.name() == "mid_depth" {
            let p = *series.rows.last().unwrap().first().unwrap();
            let d = 0.25;
            let exact = rho0 * g * d;
            println!(
                "mid-depth pressure {p:.1} Pa vs rho0 g d = {exact:.1} Pa ({:+.2}%)",
                100.0 * (p - exact) / exact
            );
            assert!(((p - exact) / exact).abs() < 0.01);
            assert!((*series.times.last().unwrap() - 1.0).abs() < 1e-9);
            checked += 1;
        }
    }
    assert_eq!(checked, 1);
}

/// A uniform drift of the 3D tank's pressure (+0.43 % at 1 s, +0.63 % at 5 s) remains: the
/// free surface's truncated support, not the interior balance; it is inside the bound.
#[test]
fn still_water_3d_keeps_hydrostatic_pressure_for_5_s() {
    let scene = common::scene("hydrostatic_3d.ron", &[]);
    let (rho0, g, depth_h, d): (f64, f64, f64, f64) = (1000.0, 9.81, 0.3, 0.15);
    let mut app = common::run(scene, Some(5.0), |_| {});
    let world = app.world_mut();
    let vmax = max_speed(&world.resource::<SphState<3>>().particles) as f64;
    let limit = 0.01 * (g * depth_h).sqrt();
    println!("3D: max speed after 5 s: {vmax:.5} m/s (limit {limit:.5})");
    assert!(
        vmax < limit,
        "max speed {vmax} exceeds 1% of sqrt(gH) = {limit}"
    );
    let mut q = world.query::<(&Probe, &ProbeSeries)>();
    let (_, series) = q
        .iter(world)
        .find(|(p, _)| p.spec.name() == "mid_depth")
        .expect("mid_depth probe");
    let exact = rho0 * g * d;
    let at = |t: f64| {
        let k = series.times.iter().position(|&s| s >= t - 1e-9).unwrap();
        (series.rows[k][0] - exact) / exact
    };
    let (e1, e5) = (at(1.0), at(5.0));
    println!(
        "3D: mid-depth pressure error {:+.3} % at 1 s, {:+.3} % at 5 s",
        100.0 * e1,
        100.0 * e5
    );
    for (t, e) in [(1, e1), (5, e5)] {
        assert!(
            e.abs() < 0.01,
            "3D still water at {t} s: mid-depth pressure {:+.3} % (bound 1 %)",
            100.0 * e
        );
    }
}

/// The cause, isolated: the same 2D tank with the seed's raw gradient (`pressure_gradient: Raw`)
/// holds its mid-depth pressure low by about 1/M − 1 = −1.04 %. Asserted below −0.5 % (half the
/// predicted lattice error: more than the 0.1 % the normalised run leaves, so the difference is
/// the normalisation's and not noise).
#[test]
fn still_water_with_the_raw_gradient_is_off_by_the_lattice_moment() {
    let scene = common::scene("hydrostatic_2d.ron", &["pressure_gradient=Raw"]);
    let exact = 1000.0 * 9.81 * 0.25;
    let mut app = common::run(scene, Some(1.0), |_| {});
    let world = app.world_mut();
    let mut q = world.query::<(&Probe, &ProbeSeries)>();
    let (_, series) = q
        .iter(world)
        .find(|(p, _)| p.spec.name() == "mid_depth")
        .expect("mid_depth probe");
    let e = (series.rows.last().unwrap()[0] - exact) / exact;
    println!(
        "2D, raw gradient: mid-depth pressure {:+.3} % (lattice prediction −1.04 %)",
        100.0 * e
    );
    assert!(
        e < -0.005,
        "raw gradient: {:+.3} %, expected about −1.04 %",
        100.0 * e
    );
}
