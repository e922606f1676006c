//! Contract: a scene pays only for the physics it names. Built from two scenes, the app's
//! schedules contain a system of an effect exactly when the scene names that effect, and a scene
//! without viscosity does less work per step, shown by the pair-evaluation counters (not a timer).

mod common;
use bevy::prelude::*;
use sluice::scene::Effect;
use sluice::sim::effects::systems_of;
use sluice::sim::{WorkCounters, headless_app};

fn app_for(effects: &str) -> App {
    let scene = common::scene(
        "hydrostatic_2d.ron",
        &["particle_spacing=0.04", &format!("effects={effects}")],
    );
    let mut app = headless_app(scene, None);
    sluice::sim::app::ready(&mut app);
    for _ in 0..3 {
        app.update();
    }
    app
}

#[test]
fn unnamed_effects_have_no_systems_in_the_schedule() {
    let full = app_for(r#"["Gravity","Viscosity","KernelCorrection","DensityReinitialisation"]"#);
    let bare = app_for(r#"["Gravity"]"#);
    for (app, named) in [
        (
            &full,
            vec![
                Effect::Gravity,
                Effect::Viscosity,
                Effect::KernelCorrection,
                Effect::DensityReinitialisation,
            ],
        ),
        (&bare, vec![Effect::Gravity]),
    ] {
        let names = common::system_names(app);
        assert!(
            names.iter().any(|n| n.contains("riemann_momentum")),
            "core systems present: {names:?}"
        );
        for effect in Effect::ALL {
            for sys in systems_of(effect) {
                let present = names.iter().any(|n| n.contains(sys));
                assert_eq!(
                    present,
                    named.contains(&effect),
                    "{effect:?}: system `{sys}` present = {present}; schedule: {names:?}"
                );
            }
        }
    }
}

#[test]
fn a_scene_without_viscosity_does_less_work_per_step() {
    let with = app_for(r#"["Gravity","Viscosity"]"#);
    let without = app_for(r#"["Gravity"]"#);
    let (w, wo) = (
        with.world().resource::<WorkCounters>(),
        without.world().resource::<WorkCounters>(),
    );
    println!("with viscosity: {w:?}\nwithout: {wo:?}");
    assert!(w.viscous_pairs > 0);
    assert_eq!(wo.viscous_pairs, 0);
    assert_eq!(
        wo.correction_pairs + wo.reinitialisation_pairs + wo.energy_pairs,
        0
    );
    // Same particles and steps, so the same neighbour work; the difference is the viscous pass.
    assert_eq!(w.neighbour_pairs, wo.neighbour_pairs);
    assert!(wo.total() < w.total());
}
