//! Contract: every scheme option the scene format offers runs a dam break stably and moves its
//! front: kernels (cubic spline, Wendland C2), impedance (mean ρc, the seed's C_RL `Roe`, `RoeProduct`), dissipation (limiter,
//! full; at the walls alone), wall pressure (clamped, extrapolated) and equations of state (linear, Tait γ = 7).
//! Each variant runs Martin & Moyce's column at a/dx = 20 to T = 2 and must stay finite (the
//! guard), keep |ρ−ρ0|/ρ0 below U_ref/c0 = 0.1 at every step (the water-hammer bound: an impact
//! at U_ref compresses by at most ρ0·c0·U_ref/c0² — the guard's stop is three times this, so a
//! bound equal to the guard's, as this test had until issue 13, could never fail; broken once by
//! halving c0 (fluid.sound_speed=31.3): the deviation reached 0.21, which the old bound passed), and
//! put the front within 20% of the table at
//! T = 1.98 (the baseline is 10.8 % ahead there at this resolution since the column keeps its
//! hydrostatic start; 4.5 % when density reinitialisation reset it).
//!
//! Full Riemann dissipation is the exception, and the test pins it: Z̃ = ρc on every pair acts
//! like a strong artificial viscosity, and against the mirrored wall state it also drags the flow
//! along the floor, so its front lags (measured −13.8 % at T = 1.98; −29 % before the hydrostatic
//! start was kept). That is the seed paper's case
//! for the low-dissipation limiter, measured rather than asserted.

mod common;
use sluice::reference::martin_moyce::{interpolate, surge_front_table};
use sluice::sim::SphState;
use sluice::sim::probes::scaled_series;

fn front_error(overrides: &[&str]) -> f64 {
    let mut o = vec!["particle_spacing=0.05"];
    o.extend_from_slice(overrides);
    let scene = common::scene("bench/dambreak_val2d.ron", &o);
    let t_scale = (2.0f64 * 9.81).sqrt();
    let mut dev = 0.0f32;
    let mut app = common::run(scene, Some(2.1 / t_scale), |app| {
        let st = app.world().resource::<SphState<2>>();
        dev = st
            .particles
            .rho
            .iter()
            .zip(&st.particles.kind)
            .filter(|(_, k)| k.is_fluid())
            .map(|(r, _)| ((r - 1000.0) / 1000.0).abs())
            .fold(dev, f32::max);
    });
    let world = app.world_mut();
    println!("{overrides:?}: largest |ρ−ρ0|/ρ0 over the run {dev:.4}");
    assert!(dev < 0.1, "{overrides:?}: density deviation {dev}");
    let sim = scaled_series(world, "front", t_scale, 1.0).expect("front probe");
    let table = surge_front_table(include_str!("data/mm1952_surge_front.csv"));
    let (t, z) = table
        .iter()
        .copied()
        .find(|p| (p.0 - 1.98).abs() < 1e-9)
        .unwrap();
    (interpolate(&sim, t).unwrap() - z) / z
}

#[test]
fn every_scheme_option_runs_a_dam_break() {
    let variants: &[&[&str]] = &[
        &[],
        &["kernel=WendlandC2"],
        &["riemann.impedance=Roe"],
        &["riemann.impedance=RoeProduct"],
        &["riemann.wall_pressure=Extrapolated"],
        &["riemann.wall_dissipation=\"Full\""],
        &["fluid.eos={\"Tait\":{\"gamma\":7}}"],
        &["effects=[\"Gravity\"]"],
        &["scheme={\"Classic\":{\"alpha\":0.02}}"],
    ];
    for v in variants {
        let e = front_error(v);
        println!("{v:?}: front error at T = 1.98: {:+.1}%", 100.0 * e);
        assert!(e.abs() < 0.2, "{v:?}: front error {e}");
    }
    let full = front_error(&["riemann.dissipation=Full"]);
    let limiter = front_error(&[]);
    println!(
        "full dissipation: front error at T = 1.98: {:+.1}%",
        100.0 * full
    );
    assert!(
        full < limiter - 0.15 && full > -0.5,
        "full {full} vs limiter {limiter}"
    );
}
