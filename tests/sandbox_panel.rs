//! Contract: the window's panel logic works without a window. The commands the panel sends —
//! run controls, live parameters, effect toggles, obstacle add/delete/drag, save, reload — do
//! what the panel promises to the simulation host that runs the headless app:
//! - a parameter change reaches the scheme at once and does not restart the run;
//! - an effect toggle adds or removes exactly that effect's systems and carries the particle
//!   state across bitwise (same state hash, same time), and one the loader would refuse in that
//!   scene (Turbulence without Viscosity) is refused with its reason (broken once, 2026-12-22:
//!   the toggle without the loader's check → the scene held Turbulence → fails);
//! - a dragged obstacle moves and its boundary particles carry its velocity;
//! - adding/deleting an obstacle restarts with it; saving writes RON that loads back to the same
//!   scene (a round trip); a scene that fails validation is refused with the field named;
//! - the inspector's particle is read through its entity (`ParticleState`), current after every
//!   step and the same as the core's arrays;
//! - through `SandboxPlugin` (messages in, frames out) the same commands reach the simulation
//!   thread, and editing the scene file reloads it or reports the parse error with its line;
//! - the panel names the device that runs the simulation, and in one line why not the GPU
//!   (`--device cpu`; no GPU solver in the build; only a software adapter); its switch moves the
//!   run to the other device with the state carried bitwise, or says why it cannot.

mod common;
use bevy::prelude::*;
use sluice::output::checkpoint::state_hash;
use sluice::sandbox::reload::SceneWatch;
use sluice::sandbox::{Param, SandboxCommand, SandboxPlugin, SimHost, SimLink};
use sluice::scene::{Effect, MotionSpec, ObstacleSpec, ShapeSpec, load_scene};
use sluice::sim::effect_systems::systems_of;
use sluice::sim::{SimStatus, SphState};
use std::time::Duration;

fn coarse() -> sluice::scene::SceneSpec {
    common::scene("dam_break_obstacle_2d.ron", &["particle_spacing=0.01"])
}

fn host() -> SimHost {
    SimHost::new(coarse(), None, Some(2))
}

fn hash(h: &SimHost) -> u64 {
    state_hash(h.app().world().resource::<SphState<2>>())
}

#[test]
fn run_controls_pause_step_and_reset() {
    let mut h = host();
    h.apply(SandboxCommand::Pause);
    assert_eq!(h.status(), SimStatus::Paused);
    let t0 = h.time();
    h.apply(SandboxCommand::Step);
    assert!(h.time() > t0, "a step advances time");
    assert_eq!(h.status(), SimStatus::Paused, "and leaves the run paused");
    h.apply(SandboxCommand::Reset);
    assert_eq!(h.time(), 0.0);
    assert_eq!(h.status(), SimStatus::Paused, "reset keeps the run state");
    h.apply(SandboxCommand::TogglePause);
    assert_eq!(h.status(), SimStatus::Running);
}

#[test]
fn the_inspector_reads_the_particle_through_its_entity() {
    let mut h = host();
    h.apply(SandboxCommand::Pause);
    assert!(h.frame().inspected.is_none());
    let id = {
        let st = h.app().world().resource::<SphState<2>>();
        let k = (0..st.particles.len())
            .find(|&k| st.particles.kind[k].is_fluid())
            .unwrap();
        st.particles.id[k]
    };
    h.apply(SandboxCommand::Inspect(Some(id)));
    for _ in 0..3 {
        h.step();
        let seen = h.frame().inspected.expect("an inspected particle");
        let st = h.app().world().resource::<SphState<2>>();
        let k = st.slot_of_id[id as usize] as usize;
        assert_eq!(seen.id, id);
        assert!(seen.fluid);
        assert_eq!(
            seen.state.position[..2],
            st.particles.pos[k].0,
            "current, not a step late"
        );
        assert_eq!(seen.state.pressure, st.particles.pressure[k]);
        assert_eq!(
            h.app()
                .world()
                .get::<sluice::sim::entities::Particle>(seen.entity)
                .unwrap()
                .id,
            id
        );
    }
    h.apply(SandboxCommand::Inspect(None));
    assert!(h.frame().inspected.is_none());
}

#[test]
fn live_parameters_reach_the_scheme_without_a_restart() {
    let mut h = host();
    for _ in 0..3 {
        h.step();
    }
    let t = h.time();
    h.apply(SandboxCommand::Set(Param::Viscosity(0.05)));
    h.apply(SandboxCommand::Set(Param::Gravity(vec![0.0, -5.0])));
    h.apply(SandboxCommand::Set(Param::SoundSpeed(40.0)));
    h.apply(SandboxCommand::Set(Param::CflAcoustic(0.4)));
    h.apply(SandboxCommand::Set(Param::Limiter(false)));
    let st = h.app().world().resource::<SphState<2>>();
    assert_eq!(st.scheme.viscosity, 0.05);
    assert_eq!(st.scheme.gravity.0, [0.0, -5.0]);
    assert_eq!(st.scheme.eos.c0, 40.0);
    assert_eq!(st.scheme.cfl.acoustic, 0.4);
    assert_eq!(
        st.scheme.riemann.dissipation,
        sluice::core::riemann::Dissipation::Full
    );
    assert_eq!(h.time(), t, "no restart");
    assert_eq!(h.scene().fluid.viscosity, 0.05, "the edited scene follows");
    // An invalid value is refused, naming the field, and changes nothing.
    h.apply(SandboxCommand::Set(Param::CflAcoustic(-1.0)));
    assert!(
        h.notice.as_deref().unwrap_or("").contains("cfl"),
        "{:?}",
        h.notice
    );
    assert_eq!(
        h.app()
            .world()
            .resource::<SphState<2>>()
            .scheme
            .cfl
            .acoustic,
        0.4
    );
}

#[test]
fn effect_toggles_change_the_schedule_and_carry_the_state() {
    let mut h = host();
    for _ in 0..5 {
        h.step();
    }
    assert!(h.scene().effects.contains(&Effect::Viscosity));
    let (t, before) = (h.time(), hash(&h));
    h.apply(SandboxCommand::SetEffect(Effect::Viscosity, false));
    assert_eq!(h.time(), t, "the run goes on from where it was");
    assert_eq!(hash(&h), before, "particle state carried bitwise");
    h.apply(SandboxCommand::SetEffect(Effect::Viscosity, true));
    assert_eq!(hash(&h), before);
    assert_eq!(h.time(), t);
    // The schedules are initialised by a step.
    h.step();
    assert!(h.time() > t);
    let names = common::system_names(h.app());
    for sys in systems_of(Effect::Viscosity) {
        assert!(names.iter().any(|n| n.contains(sys.as_str())), "{sys} back");
    }
    h.apply(SandboxCommand::SetEffect(Effect::Viscosity, false));
    h.step();
    let names = common::system_names(h.app());
    for sys in systems_of(Effect::Viscosity) {
        assert!(
            !names.iter().any(|n| n.contains(sys.as_str())),
            "{sys} removed"
        );
    }
    assert!(names.iter().any(|n| n.contains("riemann_momentum")));
    assert!(!h.scene().effects.contains(&Effect::Viscosity));
    // Turbulence without Viscosity is a scene the loader refuses: so does the toggle.
    h.apply(SandboxCommand::SetEffect(Effect::Turbulence, true));
    assert!(!h.scene().effects.contains(&Effect::Turbulence));
    let notice = h.notice.clone().unwrap_or_default();
    assert!(notice.contains("Turbulence"), "notice: {notice}");
}

#[test]
fn dragging_moves_an_obstacle_whose_particles_carry_its_velocity() {
    let mut h = host();
    assert!(!h.scene().effects.contains(&Effect::ObstacleMotion));
    h.apply(SandboxCommand::Drag {
        obstacle: 0,
        target: vec![0.05, 0.0],
    });
    assert!(
        h.scene().effects.contains(&Effect::ObstacleMotion),
        "dragging schedules obstacle motion"
    );
    h.step();
    h.step();
    let st = h.app().world().resource::<SphState<2>>();
    let k = 1; // solid 0 is the tank
    let v = st.solids[k].velocity;
    assert!(
        v[0] > 0.0 && v[1].abs() < 1e-6,
        "moves toward the target: {v:?}"
    );
    for i in 0..st.particles.len() {
        if st.particles.kind[i] == sluice::core::particles::Kind::Boundary(k as u16) {
            assert_eq!(
                st.particles.vel[i], v,
                "boundary particles carry the body's velocity"
            );
        }
    }
    // Never faster than U_ref, whatever the cursor does.
    let u_ref = sluice::scene::build::derived_numbers(h.scene()).reference_velocity;
    assert!(v.norm() <= u_ref * 1.0001);
    for _ in 0..200 {
        h.step();
    }
    h.apply(SandboxCommand::EndDrag);
    let edited = h.edited_scene();
    let ShapeSpec::Box { min, .. } = &edited.obstacles[0].shape else {
        panic!("box")
    };
    let ShapeSpec::Box { min: min0, .. } = &coarse().obstacles[0].shape else {
        panic!("box")
    };
    assert!(
        (min[0] - min0[0] - 0.05).abs() < 1e-3,
        "reached the target: {} vs {}",
        min[0],
        min0[0] + 0.05
    );
}

#[test]
fn obstacles_add_delete_and_save_round_trip() {
    let dir = std::env::temp_dir().join(format!("sluice-panel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut h = host();
    let n0 = h.scene().obstacles.len();
    let p0 = h.app().world().resource::<SphState<2>>().particles.len();
    h.apply(SandboxCommand::AddObstacle(ObstacleSpec {
        name: "post".into(),
        shape: ShapeSpec::Sphere {
            center: vec![0.65, 0.05],
            radius: 0.03,
        },
        motion: MotionSpec::Fixed,
    }));
    assert_eq!(h.scene().obstacles.len(), n0 + 1, "{:?}", h.notice);
    assert_eq!(h.time(), 0.0, "adding restarts the scene");
    assert!(h.app().world().resource::<SphState<2>>().particles.len() > p0);
    // A box in the water column: the column fills around it (its fluid particles inside the box
    // or within half a spacing of it are left out), so the scene restarts with less fluid.
    let fluid = |h: &SimHost| {
        let p = &h.app().world().resource::<SphState<2>>().particles;
        (0..p.len()).filter(|&k| p.kind[k].is_fluid()).count()
    };
    let f0 = fluid(&h);
    h.apply(SandboxCommand::AddObstacle(ObstacleSpec {
        name: "in the water".into(),
        shape: ShapeSpec::Box {
            min: vec![0.05, 0.05],
            max: vec![0.1, 0.1],
        },
        motion: MotionSpec::Fixed,
    }));
    assert_eq!(h.scene().obstacles.len(), n0 + 2, "{:?}", h.notice);
    assert!(fluid(&h) < f0, "the box displaced no fluid: {} vs {f0}", fluid(&h));
    // One wholly outside the tank is refused, naming the field.
    h.apply(SandboxCommand::AddObstacle(ObstacleSpec {
        name: "outside".into(),
        shape: ShapeSpec::Box {
            min: vec![5.0, 5.0],
            max: vec![5.1, 5.1],
        },
        motion: MotionSpec::Fixed,
    }));
    assert_eq!(h.scene().obstacles.len(), n0 + 2);
    assert!(h.notice.as_deref().unwrap_or("").contains("refused"), "{:?}", h.notice);
    let path = dir.join("edited.ron");
    h.apply(SandboxCommand::Save(path.clone()));
    let loaded = load_scene(&path, &[]).expect("the saved scene loads");
    assert_eq!(loaded, h.edited_scene(), "save → load round trip");
    h.apply(SandboxCommand::DeleteObstacle(n0 + 1));
    h.apply(SandboxCommand::DeleteObstacle(n0));
    assert_eq!(h.scene().obstacles.len(), n0);
    let _ = std::fs::remove_dir_all(&dir);
}

fn wait(link: &SimLink, what: &str, pred: impl Fn(&sluice::sandbox::Frame) -> bool) {
    let (_, serial, _) = link.latest();
    assert!(
        link.wait_for(serial, Duration::from_secs(120), pred)
            .is_some(),
        "timed out waiting for: {what}"
    );
}

#[test]
fn the_plugin_forwards_messages_and_reloads_the_edited_file() {
    let dir = std::env::temp_dir().join(format!("sluice-reload-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("scene.ron");
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/dam_break_obstacle_2d.ron"),
    )
    .unwrap()
    .replace("particle_spacing: 0.002", "particle_spacing: 0.01");
    assert!(text.contains("particle_spacing: 0.01"));
    std::fs::write(&path, &text).unwrap();
    let scene = load_scene(&path, &[]).unwrap();
    let mut app = App::new();
    app.add_plugins(MinimalPlugins).add_plugins(SandboxPlugin {
        scene,
        path: Some(path.clone()),
        threads: Some(1),
        thread_setup: None,
        pool: None,
        device: None,
    });
    app.update();
    app.world_mut()
        .write_message(SandboxCommand::Set(Param::Viscosity(0.02)));
    app.update();
    wait(app.world().resource::<SimLink>(), "viscosity 0.02", |f| {
        f.scene.fluid.viscosity == 0.02
    });
    app.world_mut().write_message(SandboxCommand::Pause);
    app.update();
    wait(app.world().resource::<SimLink>(), "paused", |f| {
        f.status == SimStatus::Paused
    });

    // A broken edit keeps the old scene and reports file, line and column.
    std::thread::sleep(Duration::from_millis(1100));
    std::fs::write(&path, text.replace("end_time", "end_time: : ")).unwrap();
    let t0 = std::time::Instant::now();
    while app.world().resource::<SceneWatch>().error.is_none() && t0.elapsed().as_secs() < 10 {
        app.update();
        std::thread::sleep(Duration::from_millis(50));
    }
    let err = app.world().resource::<SceneWatch>().error.clone();
    let err = err.expect("the parse error is reported");
    assert!(err.contains("scene.ron:"), "names the file and line: {err}");

    // A good edit restarts with the new scene within a second of polling.
    std::thread::sleep(Duration::from_millis(1100));
    std::fs::write(&path, text.replace("viscosity: 0.001", "viscosity: 0.003")).unwrap();
    let t0 = std::time::Instant::now();
    while app.world().resource::<SceneWatch>().error.is_some() && t0.elapsed().as_secs() < 10 {
        app.update();
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(app.world().resource::<SceneWatch>().error.is_none());
    app.update();
    wait(app.world().resource::<SimLink>(), "reloaded scene", |f| {
        f.scene.fluid.viscosity == 0.003
    });
    let _ = std::fs::remove_dir_all(&dir);
}

/// The panel names the device that runs the simulation, and why not the GPU where it does not:
/// `--device cpu` says so; the automatic choice here takes the CPU (a build without the GPU
/// solver, or a machine whose only adapter is a software one) with its reason in one line, and
/// would take the GPU only on a hardware adapter.
#[test]
fn the_panel_says_which_device_runs_the_simulation() {
    use sluice::sim::device::DeviceKind;
    let mut forced = SimHost::with_device(coarse(), None, Some(2), Some(DeviceKind::Cpu));
    assert_eq!(forced.frame().device, "CPU (--device cpu)");
    let line = host().frame().device;
    println!("device line: {line}");
    assert!(!line.contains('\n'), "one line: {line}");
    let software = ["llvmpipe", "lavapipe", "SwiftShader", "WARP"];
    assert!(
        line.starts_with("CPU (") || (line.starts_with("GPU: ") && !software.iter().any(|s| line.contains(s))),
        "{line}"
    );
    // The panel's switch: the run moves to the asked device with its state (the same hash, the
    // same time); asked for the GPU where it cannot go, it stays on the CPU and says why.
    let mut h = host();
    h.apply(SandboxCommand::Pause);
    h.apply(SandboxCommand::Step);
    let (before, t) = (hash(&h), h.time());
    h.apply(SandboxCommand::SetDevice(DeviceKind::Cpu));
    assert_eq!((hash(&h), h.time()), (before, t), "the state carried to the CPU");
    assert_eq!(h.frame().device, "CPU (--device cpu)");
    h.apply(SandboxCommand::SetDevice(DeviceKind::Gpu));
    assert_eq!((hash(&h), h.time()), (before, t), "the state carried");
    let line = h.frame().device;
    println!("asked for the GPU: {line}");
    if cfg!(feature = "gpu") {
        // On the GPU wherever an adapter exists, a software one too (asked for by name).
        assert!(line.starts_with("GPU: ") || line.starts_with("CPU (no GPU adapter"), "{line}");
    } else {
        assert!(line.starts_with("CPU (this build has no GPU solver"), "{line}");
    }
}
