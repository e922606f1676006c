//! Contract: in the first 0.5 s of every shipped scene (at its shipped resolution), no fluid
//! particle ever ends up inside a wall or an obstacle: after every advection step each fluid
//! particle is checked against every solid's shape (moved by its prescribed motion).
//!
//! "Inside" means past the solid's surface by more than a quarter of a particle spacing, i.e. more
//! than half way from the surface to the first row of wall particles (dx/2 behind it). Why not 0:
//! where a jet hits a face, the impact pressure (≈ ρ0·c0·U) squeezes the first fluid layer toward
//! the wall, and the kernel's repulsion weakens below r ≈ 0.87 dx (where |dW/dr| of the cubic
//! spline peaks), so the layer's centres can graze past the geometric surface while still lying
//! on the fluid side of the wall particles. Measured here: 0.11·dx
//! (dam_break_obstacle_2d, the jet running up the obstacle's face at t = 0.26 s); 0 in the
//! other scenes.

mod common;
use sluice::sim::SphState;

/// Deepest penetration of any fluid particle into any solid [m] (≤ 0 means none).
/// Who penetrated deepest: particle id, solid name, position, velocity.
type Culprit<const D: usize> = Option<(u32, String, [f32; D], [f32; D])>;

fn deepest<const D: usize>(st: &SphState<D>) -> (f32, Culprit<D>) {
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

fn check<const D: usize>(name: &str, overrides: &[&str]) {
    let scene = common::scene(name, overrides);
    let scene_dx = scene.particle_spacing as f32;
    let until = scene.end_time.min(0.5);
    let mut worst = (f32::MIN, None, 0.0);
    let _app = common::run(scene, Some(until), |app| {
        let st = app.world().resource::<SphState<D>>();
        let (d, who) = deepest(st);
        if d > worst.0 {
            worst = (d, who, app.world().resource::<sluice::sim::SimClock>().time);
        }
    });
    let dx = scene_dx;
    println!(
        "{name}: deepest fluid position relative to solid surfaces {:.2e} m ({:?} at t = {:.3} s)",
        worst.0, worst.1, worst.2
    );
    println!("{name}: that is {:.4} dx", worst.0.max(0.0) / dx);
    assert!(
        worst.0 <= 0.25 * dx,
        "{name}: fluid particle {:?} is {:.2e} m inside at t = {:.3} s",
        worst.1,
        worst.0,
        worst.2
    );
}

#[test]
fn hydrostatic_2d_keeps_fluid_out_of_walls() {
    check::<2>("hydrostatic_2d.ron", &[]);
}

#[test]
fn sod_shock_tube_1d_keeps_gas_out_of_walls() {
    check::<1>("sod_shock_tube_1d.ron", &[]);
}

#[test]
fn dam_break_obstacle_2d_keeps_fluid_out_of_walls_and_obstacle() {
    check::<2>("dam_break_obstacle_2d.ron", &[]);
}

#[test]
fn dam_break_2d_keeps_fluid_out_of_walls() {
    check::<2>("dam_break_2d.ron", &[]);
}

#[test]
fn dambreak_val2d_keeps_fluid_out_of_walls() {
    check::<2>("bench/dambreak_val2d.ron", &[]);
}

#[test]
fn spheric_test2_3d_keeps_fluid_out_of_walls_and_box() {
    check::<3>("spheric_test2_3d.ron", &[]);
}

/// The seed's 3D case at 2 cm (H/dx = 20) rather than its shipped 1 cm: 0.5 s at 1 cm costs
/// minutes of CI for the same geometry.
#[test]
fn dam_break_obstacle_3d_keeps_fluid_out_of_walls_and_block() {
    check::<3>("dam_break_obstacle_3d.ron", &["particle_spacing=0.02"]);
}
