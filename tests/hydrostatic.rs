//! Contract: still water stays still. After 1 s in `scenes/hydrostatic_2d.ron` (depth H = 0.5 m),
//! the pressure at a probe at depth d is within 2% of ρ0·g·d and the largest particle speed is
//! below 1% of √(gH) (the speed scale of any sloshing the start-up could cause).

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
            assert!(((p - exact) / exact).abs() < 0.02);
            assert!((*series.times.last().unwrap() - 1.0).abs() < 1e-9);
            checked += 1;
        }
    }
    assert_eq!(checked, 1);
}
