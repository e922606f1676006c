//! Contract: the ideal-gas branch converges. Bounds are issue 14's, written before the runs:
//!
//! - Sod (scenes/sod_shock_tube_1d.ron) and Toro's test 1 (scenes/toro_1_shock_tube_1d.ron) at
//!   dx = 2.5, 1.25, 0.625, 0.3125 mm: L1(ρ) over the compared range (Sod: the whole tube, walls'
//!   neighbours included; Toro 1: Toro's [0, 1] of a longer tube) falls at every halving with an
//!   observed order ≥ 0.6 (above the ½ of a first-order scheme's contact, Banks et al. 2008); the
//!   mean pressures either side of the contact agree within 1 % at the finest spacing; total
//!   energy of the closed tube is conserved to 0.5 %.
//! - Sod at 0.625 mm: the largest density within 0.03 of the closed right end is ≤ 0.131 (5 %
//!   over the undisturbed 0.125): the walls' mirrored state does not pile the gas up.
//! - Double rarefaction (Toro's test 2, scenes/double_rarefaction_1d.ron) at dx = 5, 2.5,
//!   1.25 mm, with no density floor: the density stays positive, and its minimum falls toward
//!   the exact star density 0.02185 at every halving (its distance to it shrinks).
//! - Every run of every tube: the closed ends' walls hold the gas. No particle's kernel support
//!   reaches past a wall's last layer (`support_past_wall` = 0: walls are built to fill a
//!   support, so any reach past them is a wall too thin for the gas; there is no tolerance, a
//!   layer is there or it is not), and the put-back net never acts (`wall_put_backs` = 0: a tube
//!   has no solid thinner than the support, so a put-back is gas the wall's pressure let in).
//!
//! Pinned FAILs (asserted to fail, so a fix shows; each test says why): Toro 1's order at its
//! first two halvings, and the double rarefaction's two put-backs per run.
//!
//! Broken once each (2026-12-15): the scene's fixed h (`DensityReinitialisation` instead of
//! `AdaptiveSmoothingLength`) → Sod orders 0.24, 0.04, 0.02 and the double rarefaction's
//! minimum stuck near 1/3; energy rate with the start-of-step velocity instead of the mean →
//! energy drift still within 0.5 % (+0.1 %) but Toro 1's order 0.36 at the finest pair;
//! `conductivity: 0` → Sod's finest order 0.38. The wall-fill check (2026-12-23): Toro 1 with
//! the default 4 wall layers → "a kernel support reached 6.85 dx past a wall's last layer" at
//! 2.5 mm, the first run.

mod common;
use sluice::sim::{SimClock, SphState};
use sluice::validation::cases::shock_tube::{MIN_ORDER, ShockTube, TubeMeasures};

/// One run at `dx`: its measures, after asserting that its walls filled every support, and
/// how many times the put-back net acted.
fn run_at(tube: &ShockTube, dx: f64) -> (TubeMeasures, u64) {
    let spacing = format!("particle_spacing={dx}");
    let scene = common::scene(tube.file, &[spacing.as_str()]);
    let app = common::run(scene, None, |_| {});
    let clock = app.world().resource::<SimClock>();
    assert!(
        clock.support_past_wall == 0.0,
        "{} at dx {dx}: a kernel support reached {:.2} dx past a wall's last layer",
        tube.id,
        clock.support_past_wall
    );
    let put_backs = clock.wall_put_backs;
    (
        tube.measure(app.world().resource::<SphState<1>>()),
        put_backs,
    )
}

const SPACINGS: [f64; 4] = [0.0025, 0.00125, 0.000625, 0.0003125];

/// Asserts the contract's convergence, energy and put-back lines; the halvings (1 = the first)
/// in `pinned_below` are known to fall short of `MIN_ORDER` and are asserted to.
fn converges(tube: ShockTube, pinned_below: &[usize]) -> Vec<TubeMeasures> {
    let mut bad = vec![];
    let runs: Vec<TubeMeasures> = SPACINGS
        .iter()
        .map(|&dx| {
            let (m, put_backs) = run_at(&tube, dx);
            if put_backs > 0 {
                bad.push(format!("{put_backs} put-backs at dx {dx}"));
            }
            m
        })
        .collect();
    for (k, m) in runs.iter().enumerate() {
        println!(
            "{}: dx {:.3e}: L1 ρ {:.5} u {:.5} p {:.5}, contact jump {:.4}, energy drift {:+.2e}, min ρ {:.4}",
            tube.id,
            SPACINGS[k],
            m.l1[0],
            m.l1[1],
            m.l1[2],
            m.contact_jump,
            m.energy_drift,
            m.min_density
        );
        if m.energy_drift.abs() > 0.005 {
            bad.push(format!(
                "energy drift {:+.4} at dx {}",
                m.energy_drift, SPACINGS[k]
            ));
        }
    }
    for k in 1..runs.len() {
        let order = (runs[k - 1].l1[0] / runs[k].l1[0]).log2();
        println!(
            "{}: order {:.2} between dx {} and {}",
            tube.id,
            order,
            SPACINGS[k - 1],
            SPACINGS[k]
        );
        if (order >= MIN_ORDER) == pinned_below.contains(&k) {
            bad.push(format!(
                "order {order:.2} between dx {} and {} (bound {MIN_ORDER}; pinned below it: {})",
                SPACINGS[k - 1],
                SPACINGS[k],
                pinned_below.contains(&k)
            ));
        }
    }
    let finest = runs.last().unwrap();
    if finest.contact_jump > 0.01 {
        bad.push(format!(
            "contact pressure jump {:.4} > 1 % at the finest dx",
            finest.contact_jump
        ));
    }
    assert!(bad.is_empty(), "{}: {}", tube.id, bad.join("; "));
    runs
}

#[test]
fn sod_converges_with_order_at_least_0_6_and_keeps_the_closed_end_undisturbed() {
    let runs = converges(ShockTube::sod(), &[]);
    let at_0625 = runs[2].end_excess.expect("Sod has a quiet end");
    println!("sod: density change within 0.03 of the right end at 0.625 mm: {at_0625:+.4}");
    assert!(
        0.125 * (1.0 + at_0625) <= 0.131,
        "gas piles up at the closed end: {at_0625:+.4}"
    );
}

/// FAIL, pinned: the first two halvings fall short of 0.6 (0.50 and 0.59; the third is 0.82).
/// Cause: L1 at a contact counts whole particles on the wrong side of it, so one run's L1 moves
/// with the time-step sequence by 4.5, 2.0, 0.2 and 4.6 % at the four spacings (five runs at
/// advection CFL 0.24–0.26, docs/decisions.md "Toro 1's walls"), about ±0.1 in one halving's
/// order. The middle halving is short in all five (0.52–0.59; 0.57 from their mean L1), the first
/// scatters across the bound (0.50–0.66; 0.61), the last passes (0.68–0.82; 0.73). With the 4
/// wall layers the tube had before 2026-12-23 (a support past the wall, gas put back into the
/// tube 21 times) the shipped run read 0.61, 0.64, 0.77, and three of the five runs read the
/// middle halving below 0.6 (0.51–0.64): that pass was the lucky side of the scatter.
#[test]
fn toro_test_1_converges_with_order_at_least_0_6() {
    converges(ShockTube::toro_1(), &[1, 2]);
}

#[test]
fn double_rarefaction_approaches_the_near_vacuum_without_a_floor() {
    let tube = ShockTube::double_rarefaction();
    let exact = tube.star_density_left();
    assert!((exact - 0.02185).abs() < 1e-4, "exact star density {exact}");
    let mins: Vec<f64> = [0.005, 0.0025, 0.00125]
        .iter()
        .map(|&dx| {
            let (m, put_backs) = run_at(&tube, dx);
            // FAIL, pinned: the put-back net acts once at each closed end in the first two
            // steps, at every spacing (0.171 dx deep): the gas starts at Mach 2.7 into the walls,
            // and the end particle, half a spacing off a face, goes past it before its own
            // compression stops it (the distance scales with dx, so refining does not help).
            assert_eq!(put_backs, 2, "put-backs at dx {dx}");
            println!(
                "double rarefaction: dx {dx}: min ρ {:.5} (exact {exact:.5}), L1 ρ {:.5}, energy drift {:+.2e}",
                m.min_density, m.l1[0], m.energy_drift
            );
            assert!(m.min_density > 0.0, "density not positive at dx {dx}");
            assert!(m.energy_drift.abs() < 0.005, "energy drift {} at dx {dx}", m.energy_drift);
            m.min_density
        })
        .collect();
    for w in mins.windows(2) {
        assert!(
            (w[1] - exact).abs() < (w[0] - exact).abs(),
            "minimum density does not approach {exact}: {mins:?}"
        );
    }
}

/// A gas particle with no neighbour inside any support has no solution h: the run stops with a
/// message naming it instead of growing h without end. Broken once (2026-12-15): without the
/// cap on rebinning h grew to infinity and the run stopped a step later at the guard, with NaN
/// position and density and no cause named.
#[test]
fn a_particle_alone_stops_the_run_with_a_message() {
    let mut scene = common::scene("sod_shock_tube_1d.ron", &["particle_spacing=0.01"]);
    scene.fluid_blocks.truncate(1);
    scene.fluid_blocks[0].min = vec![0.49];
    scene.fluid_blocks[0].max = vec![0.5];
    let mut app = sluice::session::headless_app(scene, None);
    match sluice::sim::run_headless(&mut app, Some(0.01), |_| {}) {
        sluice::sim::SimStatus::Failed(m) => {
            println!("{m}");
            assert!(m.contains("finds no neighbours"), "{m}");
        }
        other => panic!("a lone particle ran on: {other:?}"),
    }
}
