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

/// Still water around bodies the fluid block fills around (`scenes/submerged_bodies_2d.ron`: a
/// cylinder under the surface and a wedge on the floor, one block for the whole tank), with
/// the bodies on the block's lattice as shipped and moved off it (centres and vertices by
/// 0.3–0.5 dx, the cylinder's radius by −0.3 dx). No fluid particle starts inside a body; after
/// 1 s each pressure probe (depths 0.08–0.25 m, at least 2h from any face) is within 1 % of
/// ρ0·g·d and the largest speed below 1 % of √(gH) — the bounds of the open tank above, since
/// bodies at rest change neither the hydrostatic field nor the speed scale. Measured
/// (2026-12-24): on the lattice within 0.17 % at every probe (the open tank's 0.1 %), off it
/// −0.82 % above the cylinder after a start-up ring of ±4 %. Broken once: with fluid kept half
/// a spacing off the faces (the first rule tried) the start rang at ±35 % and the probe above
/// the wedge read +1.03 % at 1 s, a FAIL.
#[test]
fn still_water_around_submerged_bodies_stays_hydrostatic_and_at_rest() {
    still_water_around_bodies(&[]);
    still_water_around_bodies(&[
        r#"obstacles.0.shape={"Sphere":{"center":[0.3033,0.2047],"radius":0.0571}}"#,
        r#"obstacles.1.shape={"Polygon":{"vertices":[[0.6037,0.0],[0.8051,0.0],[0.7013,0.1237]]}}"#,
    ]);
}

fn still_water_around_bodies(overrides: &[&str]) {
    use sluice::core::particles::Kind;
    let scene = common::scene("submerged_bodies_2d.ron", overrides);
    let (rho0, g, depth_h): (f64, f64, f64) = (1000.0, 9.81, 0.4);
    let case = if overrides.is_empty() { "on the lattice" } else { "off the lattice" };
    let mut app = headless_start(scene.clone());
    {
        let parts = &app.world().resource::<SphState<2>>().particles;
        let shapes: Vec<sluice::geometry::SolidShape<2>> = scene
            .obstacles
            .iter()
            .map(|o| sluice::scene::build::solid_shape::<2>(&o.shape))
            .collect();
        let inside = (0..parts.len())
            .filter(|&i| parts.kind[i] == Kind::Fluid)
            .filter(|&i| shapes.iter().any(|s| s.signed_distance(parts.pos[i]) < 0.0))
            .count();
        assert_eq!(inside, 0, "{case}: {inside} fluid particles start inside a body");
    }
    let status = sluice::sim::run_headless(&mut app, Some(1.0), |_| {});
    assert_eq!(status, sluice::sim::SimStatus::Finished, "{status:?}");
    let world = app.world_mut();
    let vmax = max_speed(&world.resource::<SphState<2>>().particles) as f64;
    let limit = 0.01 * (g * depth_h).sqrt();
    println!("around bodies, {case}: max speed after 1 s {vmax:.5} m/s (limit {limit:.5})");
    let mut q = world.query::<(&Probe, &ProbeSeries)>();
    let mut checked = 0;
    for (probe, series) in q.iter(world) {
        let sluice::scene::ProbeSpec::Pressure { name, at, .. } = &probe.spec else {
            continue;
        };
        let p = series.rows.last().unwrap()[0];
        let exact = rho0 * g * (depth_h - at[1]);
        let e = (p - exact) / exact;
        println!("around bodies, {case}: {name} {p:.1} Pa vs rho0 g d = {exact:.1} Pa ({:+.2} %)", 100.0 * e);
        assert!(e.abs() < 0.01, "{case}: {name}: {:+.2} % (bound 1 %)", 100.0 * e);
        checked += 1;
    }
    assert_eq!(checked, 4);
    assert!(vmax < limit, "{case}: max speed {vmax} exceeds 1% of sqrt(gH) = {limit}");
}

/// The app of a scene, built and ready, before its first step.
fn headless_start(scene: sluice::scene::SceneSpec) -> bevy::prelude::App {
    let mut app = sluice::session::headless_app(scene, None);
    sluice::sim::app::ready(&mut app);
    app
}
