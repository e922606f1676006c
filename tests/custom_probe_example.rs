//! Contract (issue 16 item 2): particles are entities a user's own system can read. The probe of
//! `examples/custom_probe.rs` (compiled here from that file) queries `ParticleState` in a headless
//! run; on every step it samples, its surge front equals, bitwise, the largest x of the fluid in
//! the core arrays at that step (the mirror is current, not a step late). Particle states are
//! written at the cadence a reader asks for: with `every = 3` the probe samples steps 3, 6, 9…;
//! with no `ParticleMirror` nothing is written (a fluid particle's state stays as spawned while
//! the core's moves). Solid entities are the authority for their velocity and place: writing an
//! obstacle's `SolidPose.velocity` moves its boundary particles in the core; writing its
//! `SolidPose.offset` places them there before the next step's binning (each shifted by exactly
//! the written difference, the core's offset equal to the entity's), and the step after, with
//! nothing written, leaves them where the core's own motion takes them (here: at rest).
//! Broken once: `solids_into_core` without its shifting loop → "boundary particle … moved by".
//! Broken once: `write_back_particles` without its `run_if(particle_mirror_due)` → the
//! no-mirror run's state moved ("written with no reader").

mod common;
#[path = "../examples/custom_probe.rs"]
#[allow(dead_code)]
mod custom_probe;

use bevy::prelude::*;
use custom_probe::{SurgeFront, add_surge_front_probe};
use sluice::session::headless_app;
use sluice::sim::entities::{Particle, ParticleEntities, ParticleState, Solid, SolidPose};
use sluice::sim::{SimClock, SphState};

fn dam_break() -> sluice::scene::SceneSpec {
    common::scene("dam_break_2d.ron", &["particle_spacing=0.04"])
}

fn core_front(app: &App) -> f32 {
    let p = &app.world().resource::<SphState<2>>().particles;
    (0..p.len())
        .filter(|&i| p.kind[i].is_fluid())
        .map(|i| p.pos[i].0[0])
        .fold(f32::MIN, f32::max)
}

#[test]
fn a_users_system_reads_current_particles_as_entities() {
    let mut app = headless_app(dam_break(), None);
    add_surge_front_probe(&mut app, 1);
    sluice::sim::app::ready(&mut app);
    for _ in 0..20 {
        app.update();
        let steps = app.world().resource::<SimClock>().advection_steps as usize;
        let samples = &app.world().resource::<SurgeFront>().samples;
        assert_eq!(samples.len(), steps, "one sample per advection step");
        if let Some(last) = samples.last() {
            assert_eq!(last.1, core_front(&app), "step {steps}");
        }
    }
    assert!(app.world().resource::<SimClock>().advection_steps >= 19);
    let front = app.world().resource::<SurgeFront>().samples.clone();
    assert!(
        front.last().unwrap().1 > front[0].1,
        "the front moves: {front:?}"
    );
}

#[test]
fn particle_states_are_written_at_the_cadence_asked_for() {
    let mut every3 = headless_app(dam_break(), None);
    add_surge_front_probe(&mut every3, 3);
    sluice::sim::app::ready(&mut every3);
    for _ in 0..10 {
        every3.update();
    }
    let steps = every3.world().resource::<SimClock>().advection_steps as usize;
    assert!(steps >= 9, "{steps}");
    assert_eq!(
        every3.world().resource::<SurgeFront>().samples.len(),
        steps / 3,
        "{steps} steps"
    );

    let mut none = headless_app(dam_break(), None);
    sluice::sim::app::ready(&mut none);
    none.update();
    let (entity, id) = {
        let world = none.world_mut();
        let mut q = world.query::<(Entity, &Particle)>();
        let (e, p) = q.iter(world).find(|(_, p)| p.fluid).unwrap();
        (e, p.id)
    };
    let spawned = *none.world().get::<ParticleState>(entity).unwrap();
    for _ in 0..10 {
        none.update();
    }
    let st = none.world().resource::<SphState<2>>();
    let core_x = st.particles.pos[st.slot_of_id[id as usize] as usize].0;
    assert_ne!(core_x[..2], spawned.position[..2], "the core moved");
    let after = *none.world().get::<ParticleState>(entity).unwrap();
    assert_eq!(after.position, spawned.position, "written with no reader");
    assert_eq!(
        none.world().resource::<ParticleEntities>().0[id as usize],
        entity
    );
}

/// The obstacle dam break with prescribed motion on, one step taken.
fn obstacle_that_may_move() -> App {
    let scene = common::scene(
        "dam_break_obstacle_2d.ron",
        &[
            "particle_spacing=0.02",
            r#"effects=["Gravity","ObstacleMotion"]"#,
        ],
    );
    let mut app = headless_app(scene, None);
    sluice::sim::app::ready(&mut app);
    app.update();
    app
}

#[test]
fn a_solid_moves_at_the_velocity_its_entity_holds() {
    let mut app = obstacle_that_may_move();
    let world = app.world_mut();
    let mut q = world.query::<(&Solid, &mut SolidPose)>();
    let k = {
        let (solid, mut pose) = q.iter_mut(world).find(|(s, _)| s.index == 1).unwrap();
        pose.velocity = [0.05, 0.0, 0.0];
        solid.index as usize
    };
    app.update();
    let st = app.world().resource::<SphState<2>>();
    assert_eq!(
        st.solids[k].velocity.0,
        [0.05, 0.0],
        "the entity's velocity reached the core"
    );
    let owned: Vec<usize> = (0..st.particles.len())
        .filter(|&i| st.particles.kind[i] == sluice::core::particles::Kind::Boundary(k as u16))
        .collect();
    assert!(!owned.is_empty());
    assert!(owned.iter().all(|&i| st.particles.vel[i].0 == [0.05, 0.0]));
    let offset = app
        .world_mut()
        .query::<(&Solid, &SolidPose)>()
        .iter(app.world())
        .find(|(s, _)| s.index as usize == k)
        .unwrap()
        .1
        .offset;
    assert!(offset[0] > 0.0, "the pose follows: {offset:?}");
}

#[test]
fn writing_a_solids_offset_places_it() {
    let mut app = obstacle_that_may_move();
    let k = 1u16;
    let owned_positions = |app: &App| -> Vec<[f32; 2]> {
        let st = app.world().resource::<SphState<2>>();
        let p = &st.particles;
        let mut by_id: Vec<(u32, [f32; 2])> = (0..p.len())
            .filter(|&i| p.kind[i] == sluice::core::particles::Kind::Boundary(k))
            .map(|i| (p.id[i], p.pos[i].0))
            .collect();
        by_id.sort_by_key(|x| x.0);
        by_id.into_iter().map(|x| x.1).collect()
    };
    let before = owned_positions(&app);
    assert!(!before.is_empty());
    // Up by 0.04 m: two spacings, far enough to be unmistakable, inside the tank.
    let shift = [0.0f32, 0.04];
    {
        let world = app.world_mut();
        let mut q = world.query::<(&Solid, &mut SolidPose)>();
        let (_, mut pose) = q.iter_mut(world).find(|(s, _)| s.index == k).unwrap();
        pose.offset = [shift[0], shift[1], 0.0];
    }
    app.update();
    let after = owned_positions(&app);
    for (a, b) in after.iter().zip(&before) {
        let moved = [a[0] - b[0], a[1] - b[1]];
        assert!(
            a[0] == b[0] + shift[0] && a[1] == b[1] + shift[1],
            "boundary particle at {b:?} moved by {moved:?}, not {shift:?}"
        );
    }
    let st = app.world().resource::<SphState<2>>();
    assert_eq!(
        st.solid_offsets[k as usize].0, shift,
        "the core's offset is the entity's"
    );
    app.update();
    assert_eq!(
        owned_positions(&app),
        after,
        "nothing written: the solid stays (at rest)"
    );
}
