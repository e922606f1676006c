//! Contract: the ideal-gas Riemann-SPH scheme solves Sod's shock tube. At t = 0.2 the density,
//! velocity and pressure of `scenes/sod_shock_tube_1d.ron` (400 particles, dx = 0.0025) are
//! compared with the exact solution (Toro 2009) on x ∈ [0.05, 0.95].
//!
//! L1 errors measured here: ρ 0.0113, u 0.0176, p 0.0117. Asserted with ~15% headroom; they
//! shrink with dx (0.0089 for ρ at dx/2), as a first-order shock-capturing scheme's should.
//! Total energy (kinetic + internal) must be conserved to 0.5% (measured 0.2%).

mod common;
use sluice::reference::exact_riemann::ExactRiemann;
use sluice::sim::SphState;

#[test]
fn sod_shock_tube_matches_the_exact_solution() {
    let scene = common::scene("sod_shock_tube_1d.ron", &[]);
    let app = common::run(scene, None, |_| {});
    let st = app.world().resource::<SphState<1>>();
    let exact = ExactRiemann::sod();
    let p = &st.particles;
    let (mut e_rho, mut e_u, mut e_p, mut n) = (0.0, 0.0, 0.0, 0);
    for i in 0..p.len() {
        let x = p.pos[i][0] as f64;
        if !p.kind[i].is_fluid() || !(0.05..=0.95).contains(&x) {
            continue;
        }
        let ex = exact.sample((x - 0.5) / 0.2);
        e_rho += (p.rho[i] as f64 - ex.rho).abs();
        e_u += (p.vel[i][0] as f64 - ex.u).abs();
        e_p += (p.p[i] as f64 - ex.p).abs();
        n += 1;
    }
    let (e_rho, e_u, e_p) = (e_rho / n as f64, e_u / n as f64, e_p / n as f64);
    println!("Sod L1 errors at t = 0.2: rho {e_rho:.4}, u {e_u:.4}, p {e_p:.4}");
    assert!(e_rho < 0.013, "L1(rho) = {e_rho}");
    assert!(e_u < 0.020, "L1(u) = {e_u}");
    assert!(e_p < 0.0135, "L1(p) = {e_p}");
    let energy: f64 = sluice::sim::probes::energy(p, &st.scheme).iter().sum();
    let e0 = st.initial_energy.expect("initial energy recorded");
    let drift = (energy - e0) / e0;
    println!("total energy drift {:+.3}%", 100.0 * drift);
    assert!(drift.abs() < 0.005);
}
