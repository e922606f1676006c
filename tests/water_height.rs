//! Contract (issue 15): the water-height probe follows the free surface continuously. A still
//! tank (scenes/hydrostatic_2d.ron, dx = 0.01 m) filled to H0 + k·dx/8 for k = 0..7 must read
//! each depth within dx/10, and the eight readings must increase strictly with k. The bound
//! comes from the geometry: at rest the fluid fraction φ crosses ½ at the block's face to within
//! the lattice's own discretisation, and interpolating φ linearly between samples dx/2 apart
//! errs by far less than dx/10 where φ is this smooth. A probe that counts wet samples moves in
//! steps of dx/2 and cannot pass: eight depths inside one dx give at most three distinct values.
//! Broken once (2026-12-15): the sample-counting version read 0.500, 0.500, 0.505, 0.505,
//! 0.505, 0.505, 0.510, 0.510 m (off by up to 0.25 dx, and not increasing).

mod common;
use sluice::sim::probes::water_height_at;
use sluice::sim::stages::new_state;

#[test]
fn water_height_tracks_the_surface_between_samples() {
    let base = common::scene("hydrostatic_2d.ron", &[]);
    let dx = base.particle_spacing;
    let h0 = base.fluid_blocks[0].max[1];
    let mut last = f64::NEG_INFINITY;
    let mut bad = vec![];
    for k in 0..8 {
        let depth = h0 + k as f64 * dx / 8.0;
        let mut scene = base.clone();
        scene.fluid_blocks[0].max[1] = depth;
        let st = new_state::<2>(&scene);
        let h = water_height_at(&st, &[0.5]);
        println!("depth {depth:.5} m: probe {h:.5} m ({:+.3} dx)", (h - depth) / dx);
        if (h - depth).abs() > 0.1 * dx {
            bad.push(format!("depth {depth:.5}: read {h:.5}"));
        }
        if h <= last {
            bad.push(format!("depth {depth:.5}: {h:.5} not above the previous {last:.5}"));
        }
        last = h;
    }
    assert!(bad.is_empty(), "{}", bad.join("; "));
}
