//! Contract (issue 16 item 3): an effect's data do not outlive it. A run with Viscosity,
//! KernelCorrection and Turbulence is checkpointed and restored into the same scene without them
//! (what the sandbox does when an effect is switched off): its held viscous acceleration must be
//! zero, its correction matrices the identity and its eddy viscosity zero, before and after the
//! next step (no plugin is left to write them).
//! Broken once (2026-12-15): without `clear_data_of_absent_effects` the restored acc_prior kept
//! the last viscous acceleration (largest 0.002 m/s² here) and was added every sub-step: the
//! test fails at "acc_prior survived the restore". Broken once (2026-12-22): `TurbulencePlugin`
//! without its `clears` → "eddy viscosity survived the restore".

mod common;
use sluice::core::vector::{Mat, Vect};
use sluice::output::checkpoint::{decode, encode, state_hash};
use sluice::session::headless_app;
use sluice::sim::SphState;
use sluice::sim::app::ready;

#[test]
fn switching_viscosity_correction_and_turbulence_off_clears_what_they_wrote() {
    let with = common::scene(
        "dam_break_obstacle_2d.ron",
        &[
            "particle_spacing=0.02",
            r#"effects=["Gravity","Viscosity","KernelCorrection","Turbulence"]"#,
        ],
    );
    let mut app = common::run(with.clone(), Some(0.05), |_| {});
    let held = app
        .world()
        .resource::<SphState<2>>()
        .particles
        .acc_prior
        .iter()
        .map(|a| a.norm())
        .fold(0.0f32, f32::max);
    assert!(held > 0.0, "the viscous run holds an acceleration to clear");
    let eddy = app
        .world()
        .resource::<SphState<2>>()
        .particles
        .eddy_viscosity
        .clone();
    assert!(
        eddy.iter().any(|&n| n > 0.0),
        "the turbulent run holds an eddy viscosity"
    );
    let bytes = encode::<2>(app.world_mut()).unwrap();
    let mut without = with.clone();
    without.effects.retain(|e| format!("{e:?}") == "Gravity");
    let mut b = headless_app(without, None);
    ready(&mut b);
    let ck = decode(bytes, std::path::Path::new("memory")).unwrap();
    ck.restore::<2>(b.world_mut()).unwrap();
    // The saved clock ended at 0.05 s; the restored run goes on.
    b.world_mut()
        .resource_mut::<sluice::sim::SimClock>()
        .end_time = 1.0;
    let check = |b: &bevy::prelude::App, when: &str| {
        let p = &b.world().resource::<SphState<2>>().particles;
        assert!(
            p.acc_prior.iter().all(|a| *a == Vect::ZERO),
            "acc_prior survived {when}"
        );
        assert!(
            p.correction.iter().all(|m| *m == Mat::IDENTITY),
            "correction survived {when}"
        );
        assert!(
            p.eddy_viscosity.iter().all(|&n| n == 0.0),
            "eddy viscosity survived {when}"
        );
    };
    check(&b, "the restore");
    let before = state_hash(b.world().resource::<SphState<2>>());
    // Update until one advection step has run (the first update runs the startup systems).
    let t0 = b.world().resource::<sluice::sim::SimClock>().time;
    for _ in 0..10 {
        b.update();
        if b.world().resource::<sluice::sim::SimClock>().time > t0 {
            break;
        }
    }
    assert_ne!(
        before,
        state_hash(b.world().resource::<SphState<2>>()),
        "the app stepped"
    );
    check(&b, "the next step");
    println!("largest held viscous acceleration cleared: {held:.4} m/s²");
}
