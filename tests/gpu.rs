//! Contract (issue 41): the GPU path (feature `gpu`; in CI on Mesa's lavapipe) runs the seed's
//! scheme as the CPU does. Tolerances written before the first run, from the issue:
//! - the seed's 2D case at dx = 0.02 m and its 3D case at 0.05 m against the CPU run of the
//!   same scene: the same particles and total mass exactly; over the first 0.1 s the largest
//!   particle-position difference (by id, at the end) ≤ 10⁻³·H and every probe sample's
//!   pressure within 1 % of ρgH of the CPU's (the two differ by rounding only: another summation
//!   order and the device's own float unit);
//! - the 2D hydrostatic tank on the GPU: mid-depth pressure within 1 % of ρ0·g·d after 1 s;
//! - two GPU runs give the same `state_hash` (no float atomics: the sort is stable and every
//!   sum a gather in a fixed order);
//! - a checkpoint written by a GPU run resumes on the CPU and the reverse, to within the same
//!   position bound as the GPU/CPU comparison;
//! - an effect the GPU path does not run is refused in one line that names it.
//! - the guard's check on the device stops a run with a non-finite particle and names one.
//! Each broken once (docs/gpu.md, "Checked in CI").
//! Where the machine has no GPU adapter at all (not even a software one) the tests say so and
//! pass vacuously; CI installs lavapipe, so there they run.
#![cfg(feature = "gpu")]

mod common;
use bevy::prelude::*;
use sluice::scene::SceneSpec;
use sluice::session::headless_app_on;
use sluice::sim::device::{DeviceFallback, DeviceKind};
use sluice::sim::host_copy::sync_to_host;
use sluice::sim::{SimStatus, SphState, run_headless};

/// The app of `scene` on `device`; `None` when the GPU was asked for and no adapter exists.
fn app_on(scene: SceneSpec, device: DeviceKind) -> Option<App> {
    let app = headless_app_on(scene, None, None, device);
    if let Some(why) = app.world().get_resource::<DeviceFallback>() {
        assert!(
            why.0.starts_with("no GPU adapter"),
            "the GPU path refused a scene it should run: {}",
            why.0
        );
        eprintln!("skipped: {}", why.0);
        return None;
    }
    Some(app)
}

fn run_to(app: &mut App, t: f64) {
    let status = run_headless(app, Some(t), |_| {});
    if let SimStatus::Failed(msg) = status {
        panic!("run failed: {msg}");
    }
}

/// Positions by id.
fn positions<const D: usize>(app: &mut App) -> Vec<[f32; D]> {
    sync_to_host::<D>(app.world_mut());
    let st = app.world().resource::<SphState<D>>();
    let mut out = vec![[0.0; D]; st.particles.len()];
    for (i, &id) in st.particles.id.iter().enumerate() {
        out[id as usize] = st.particles.pos[i].0;
    }
    out
}

fn total_mass<const D: usize>(app: &App) -> f64 {
    let p = &app.world().resource::<SphState<D>>().particles;
    p.mass.iter().map(|&m| m as f64).sum()
}

/// Probes where the water is in the first 0.1 s (the shipped ones downstream see none yet).
const PROBES_2D: &str = r#"probes=[{"Pressure":{"name":"column_foot","at":[0.0,0.0219]}},
    {"Pressure":{"name":"column_middle","at":[0.1,0.1]}},
    {"Pressure":{"name":"obstacle_face","at":[0.4,0.0219]}}]"#;

/// Runs `scene` to `until` on both devices and checks the contract's bounds.
fn matches_the_cpu<const D: usize>(scene: SceneSpec, height: f64, until: f64) {
    let Some(mut gpu) = app_on(scene.clone(), DeviceKind::Gpu) else {
        return;
    };
    let mut cpu = app_on(scene, DeviceKind::Cpu).unwrap();
    assert_eq!(total_mass::<D>(&gpu), total_mass::<D>(&cpu), "total mass");
    run_to(&mut gpu, until);
    run_to(&mut cpu, until);
    let (g, c) = (positions::<D>(&mut gpu), positions::<D>(&mut cpu));
    assert_eq!(g.len(), c.len(), "particle counts");
    assert_eq!(total_mass::<D>(&gpu), total_mass::<D>(&cpu), "total mass");
    let worst = g
        .iter()
        .zip(&c)
        .map(|(a, b)| (0..D).map(|k| (a[k] - b[k]) as f64).map(|d| d * d).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let bound = 1e-3 * height;
    println!("largest position difference at {until} s: {worst:.3e} m (bound {bound:.1e})");
    assert!(worst <= bound, "positions differ by {worst} m > {bound}");
    let rho_g_h = 1000.0 * 9.81 * height;
    let mut compared = 0;
    for name in ["column_foot", "column_middle", "obstacle_face"] {
        let (pg, pc) = (common::probe_rows(&mut gpu, name), common::probe_rows(&mut cpu, name));
        assert_eq!(pg.len(), pc.len(), "probe {name}: sample counts");
        let worst = pg
            .iter()
            .zip(&pc)
            .map(|(a, b)| (a[0] - b[0]).abs() / rho_g_h)
            .fold(0.0, f64::max);
        let peak = pc.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
        println!(
            "probe {name}: largest difference {:.4} % of rho g H (CPU peak {:.0} % of it)",
            100.0 * worst,
            100.0 * peak / rho_g_h
        );
        assert!(worst <= 0.01, "probe {name} differs by {:.2} % of ρgH", 100.0 * worst);
        compared += pg.len();
    }
    assert!(compared > 10, "compared {compared} probe samples");
}

#[test]
fn the_seed_2d_case_matches_the_cpu_for_0_1_s() {
    matches_the_cpu::<2>(
        common::scene("dam_break_obstacle_2d.ron", &["particle_spacing=0.02", PROBES_2D]),
        0.4,
        0.1,
    );
}

#[test]
fn the_seed_3d_case_matches_the_cpu_for_0_1_s() {
    let probes = r#"probes=[{"Pressure":{"name":"column_foot","at":[0.0,0.2,0.0219]}},
        {"Pressure":{"name":"column_middle","at":[0.1,0.2,0.1]}},
        {"Pressure":{"name":"obstacle_face","at":[0.4,0.2,0.0219]}}]"#;
    matches_the_cpu::<3>(
        common::scene("dam_break_obstacle_3d.ron", &["particle_spacing=0.05", probes]),
        0.4,
        0.1,
    );
}

/// Every option the GPU path names (docs/gpu.md) beside the seed's own, each against the CPU
/// with the same bounds over 0.05 s.
#[test]
fn every_option_the_gpu_runs_matches_the_cpu() {
    let variants: [&[&str]; 5] = [
        &[
            r#"riemann.dissipation={"LowDissipation":{"eta":3.0}}"#,
            "riemann.impedance=MeanDensitySoundSpeed",
        ],
        &["kernel=WendlandC2", "riemann.impedance=RoeProduct"],
        &[r#"fluid.eos={"Tait":{"gamma":7.0}}"#],
        &[
            "riemann.wall_pressure=Clamped",
            "riemann.pressure_jump=Dynamic",
            "pressure_gradient=LatticeNormalised",
        ],
        &[r#"effects=["Gravity","Viscosity","KernelCorrection","DensityReinitialisation"]"#],
    ];
    for v in variants {
        println!("variant {v:?}");
        let mut overrides = vec!["particle_spacing=0.02", PROBES_2D];
        overrides.extend_from_slice(v);
        matches_the_cpu::<2>(common::scene("dam_break_obstacle_2d.ron", &overrides), 0.4, 0.05);
    }
}

#[test]
fn still_water_on_the_gpu_keeps_hydrostatic_pressure_for_1_s() {
    let Some(mut app) = app_on(common::scene("hydrostatic_2d.ron", &[]), DeviceKind::Gpu) else {
        return;
    };
    run_to(&mut app, 1.0);
    let p = common::probe_rows(&mut app, "mid_depth").last().unwrap()[0];
    let exact = 1000.0 * 9.81 * 0.25;
    println!("GPU mid-depth pressure at 1 s: {p:.1} Pa vs {exact:.1} ({:+.2} %)", 100.0 * (p - exact) / exact);
    assert!(((p - exact) / exact).abs() < 0.01);
}

#[test]
fn two_gpu_runs_give_the_same_bits() {
    let scene = common::scene("dam_break_obstacle_2d.ron", &["particle_spacing=0.02"]);
    let hash = |scene: SceneSpec| {
        let mut app = app_on(scene, DeviceKind::Gpu)?;
        run_to(&mut app, 0.05);
        sync_to_host::<2>(app.world_mut());
        Some(sluice::output::checkpoint::state_hash(app.world().resource::<SphState<2>>()))
    };
    let (Some(a), Some(b)) = (hash(scene.clone()), hash(scene)) else {
        return;
    };
    assert_eq!(a, b, "two GPU runs differ");
}

#[test]
fn checkpoints_cross_between_gpu_and_cpu() {
    let scene = common::scene("dam_break_obstacle_2d.ron", &["particle_spacing=0.02"]);
    let Some(mut gpu) = app_on(scene.clone(), DeviceKind::Gpu) else {
        return;
    };
    let mut cpu = app_on(scene.clone(), DeviceKind::Cpu).unwrap();
    run_to(&mut gpu, 0.05);
    run_to(&mut cpu, 0.05);
    let sim = sluice::session::sim(gpu.world());
    let from_gpu = sim.encode(gpu.world_mut()).unwrap();
    let from_cpu = sim.encode(cpu.world_mut()).unwrap();
    // GPU → CPU and CPU → GPU, each continued to 0.1 s, against the runs that did not stop.
    let resume = |bytes: &[u8], device: DeviceKind| {
        let mut app = app_on(scene.clone(), device).unwrap();
        let ck = sluice::output::checkpoint::decode(bytes.to_vec(), std::path::Path::new("memory")).unwrap();
        sim.restore(ck, app.world_mut()).unwrap();
        run_to(&mut app, 0.1);
        positions::<2>(&mut app)
    };
    let on_cpu = resume(&from_gpu, DeviceKind::Cpu);
    let on_gpu = resume(&from_cpu, DeviceKind::Gpu);
    run_to(&mut cpu, 0.1);
    let reference = positions::<2>(&mut cpu);
    for (what, got) in [("GPU checkpoint on the CPU", &on_cpu), ("CPU checkpoint on the GPU", &on_gpu)] {
        let worst = got
            .iter()
            .zip(&reference)
            .map(|(a, b)| (((a[0] - b[0]) as f64).powi(2) + ((a[1] - b[1]) as f64).powi(2)).sqrt())
            .fold(0.0, f64::max);
        println!("{what}: largest position difference at 0.1 s {worst:.3e} m");
        assert!(worst <= 1e-3 * 0.4, "{what}: {worst} m");
    }
}

#[test]
fn an_effect_the_gpu_does_not_run_is_refused_by_name() {
    let scene = common::scene(
        "dam_break_obstacle_2d.ron",
        &["particle_spacing=0.02", r#"effects=["Gravity","Viscosity","KernelCorrection","ParticleShifting"]"#],
    );
    let app = headless_app_on(scene, None, None, DeviceKind::Gpu);
    let why = &app.world().resource::<DeviceFallback>().0;
    assert!(!why.contains('\n'), "one line: {why}");
    assert!(why.contains("ParticleShifting"), "names the effect: {why}");
}

/// The guard's check runs on the device; when it finds a bad particle the host copy is read back
/// and the CPU's guard names it, as in a CPU run. A non-finite density put into one fluid particle
/// on the device (as a blow-up would leave it) stops the run at the next step.
#[test]
fn the_guard_on_the_gpu_stops_a_run_and_names_a_particle() {
    use sluice::sim::device::OnDevice;
    let scene = common::scene("dam_break_obstacle_2d.ron", &["particle_spacing=0.02"]);
    let Some(mut app) = app_on(scene, DeviceKind::Gpu) else {
        return;
    };
    run_to(&mut app, 0.01);
    let world = app.world_mut();
    sync_to_host::<2>(world);
    {
        let mut st = world.resource_mut::<SphState<2>>();
        let i = st.particles.kind.iter().position(|k| k.is_fluid()).unwrap();
        st.particles.rho[i] = f32::NAN;
    }
    world.resource_scope(|world, st: Mut<SphState<2>>| {
        world.resource_mut::<OnDevice<2>>().stages.upload(&st);
    });
    // The run reached its end at 0.01 s: on to 0.02 s.
    *world.resource_mut::<SimStatus>() = SimStatus::Running;
    world.resource_mut::<sluice::sim::SimClock>().end_time = 0.02;
    let status = run_headless(&mut app, Some(0.02), |_| {});
    let SimStatus::Failed(msg) = status else {
        panic!("the guard did not trip: {status:?}");
    };
    println!("{msg}");
    assert!(msg.contains("guard tripped") && msg.contains("particle id"), "{msg}");
}
