//! Contract: in the first 0.5 s of every shipped scene (at its shipped resolution), no fluid
//! particle ever ends up inside a wall or an obstacle: after every advection step each fluid
//! particle is checked against every solid's shape (moved by its prescribed motion).
//!
//! "Inside" means past the solid's surface by more than a tenth of a particle spacing. The
//! surface lies dx/2 in front of the first layer of wall particles; a fluid particle at the free
//! surface sliding down a wall (pressure ≈ 0, so the wall state pushes back only through the
//! Riemann dissipation of its tiny normal speed) can graze it. Measured here: at most 0.0015·dx
//! (dambreak_val2d, top of the collapsing column at the back wall); every other scene 0.

mod common;
use sluice::sim::SphState;

/// Deepest penetration of any fluid particle into any solid [m] (≤ 0 means none).
fn deepest<const D: usize>(st: &SphState<D>) -> (f32, Option<(u32, String, [f32; D], [f32; D])>) {
    let p = &st.particles;
    let mut worst = (f32::MIN, None);
    for i in 0..p.len() {
        if !p.kind[i].is_fluid() {
            continue;
        }
        for (k, s) in st.solids.iter().enumerate() {
            let d = s.penetration(p.pos[i], st.solid_offsets[k]);
            if d > worst.0 {
                worst = (d, Some((p.id[i], s.name.clone(), p.pos[i].0, p.vel[i].0)));
            }
        }
    }
    worst
}

fn check<const D: usize>(name: &str) {
    let scene = common::scene(name, &[]);
    let scene_dx = scene.particle_spacing as f32;
    let until = scene.end_time.min(0.5);
    let mut worst = (f32::MIN, None, 0.0);
    common::run(scene, Some(until), |app| {
        let st = app.world().resource::<SphState<D>>();
        let (d, who) = deepest(st);
        if d > worst.0 {
            worst = (d, who, app.world().resource::<sluice::sim::SimClock>().time);
        }
    });
    let dx = scene_dx;
    println!("{name}: deepest fluid position relative to solid surfaces {:.2e} m ({:?} at t = {:.3} s)", worst.0, worst.1, worst.2);
    println!("{name}: that is {:.4} dx", worst.0.max(0.0) / dx);
    assert!(worst.0 <= 0.1 * dx, "{name}: fluid particle {:?} is {:.2e} m inside at t = {:.3} s", worst.1, worst.0, worst.2);
}

#[test]
fn hydrostatic_2d_keeps_fluid_out_of_walls() {
    check::<2>("hydrostatic_2d.ron");
}

#[test]
fn sod_shock_tube_1d_keeps_gas_out_of_walls() {
    check::<1>("sod_shock_tube_1d.ron");
}

#[test]
fn dam_break_obstacle_2d_keeps_fluid_out_of_walls_and_obstacle() {
    check::<2>("dam_break_obstacle_2d.ron");
}

#[test]
fn dam_break_2d_keeps_fluid_out_of_walls() {
    check::<2>("dam_break_2d.ron");
}

#[test]
fn dambreak_val2d_keeps_fluid_out_of_walls() {
    check::<2>("bench/dambreak_val2d.ron");
}

#[test]
fn dam_break_obstacle_3d_keeps_fluid_out_of_walls_and_box() {
    check::<3>("dam_break_obstacle_3d.ron");
}
