//! Contract: hard cases stay numerically stable. Every scene in `scenes/hard/` runs to its end
//! time and keeps, at every advection step or at the end as marked:
//! - `Finite`: every particle value finite (every step);
//! - `NoPenetration`: the walls' physics, not the put-back net behind it, keeps the fluid out:
//!   the net (`PutBack`, every sub-step) found a fluid particle more than
//!   `PUT_BACK_DEPTH` = 0.1 dx past a face at most once per 10⁵ fluid particle-steps (counted before it acts; the bound of
//!   tests/no_penetration.rs). A position check after the net could not fail;
//! - `NoneLost`: every fluid particle still inside the tank (end): the count is conserved;
//! - `Density` (liquids): max |ρ−ρ0|/ρ0 ≤ U/c0 (every step). The bound is the water-hammer limit:
//!   an impact at the reference speed U raises the pressure by at most ρ0·c0·U, i.e. the density by
//!   ρ0·U/c0 (with the usual c0 = 10·U: 10 %; the guard trips at three times this);
//! - `Energy`: total energy never more than 1 % above its start (liquids: the scheme only
//!   dissipates, and time-integration error is far below 1 %; except where a prescribed body does
//!   work on the water) or, for the closed gas tube, within 1 % of its start;
//! - `Case`: the case's own physical check (see each test).
//!
//! Each case also runs with the `Classic` scheme (Monaghan artificial viscosity, α = 0.02 unless
//! the case says otherwise). Where Classic fails a check that Riemann passes, the expected list
//! records it: the seed paper's claim that the Riemann solver is the more robust, tested.

mod common;
use bevy::prelude::*;
use sluice::core::particles::Kind;
use sluice::scene::SceneSpec;
use sluice::scene::build::derived_numbers;
use sluice::session::headless_app;
use sluice::sim::probes::{Probe, ProbeSeries, energy};
use sluice::sim::{SimStatus, SphState, run_headless};

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Check {
    Completed,
    Finite,
    NoPenetration,
    NoneLost,
    Density,
    Energy,
    Case,
}

/// What a run measured, for the checks and the failure message.
#[derive(Debug, Default)]
struct Outcome {
    failed: Vec<Check>,
    status: String,
    /// Put-backs per 10⁵ fluid particle-steps.
    put_back_rate: f64,
    lost: usize,
    max_density_deviation: f64,
    density_bound: f64,
    max_energy_gain: f64,
    case_value: f64,
}

/// The case's own check: a value measured during the run and whether it passes.
type CaseCheck<const D: usize> = fn(&mut World, &mut f64, bool);

fn run_case<const D: usize>(
    scene: SceneSpec,
    check_energy: bool,
    overshoot: f64,
    case: CaseCheck<D>,
) -> Outcome {
    let d = derived_numbers(&scene);
    let gas = matches!(
        scene.fluid.eos,
        sluice::core::eos::EquationOfState::IdealGas { .. }
    );
    let mut out = Outcome {
        density_bound: overshoot * (d.reference_velocity / d.c0) as f64,
        ..Default::default()
    };
    let mut app = headless_app(scene.clone(), None);
    let mut e0: Option<f64> = None;
    let mut finite = true;
    let mut case_value = f64::NAN;
    let status = run_headless(&mut app, None, |app| {
        case(app.world_mut(), &mut case_value, false);
        let st = app.world().resource::<SphState<D>>();
        let p = &st.particles;
        let rho0 = st.scheme.eos.rho0 as f64;
        for i in 0..p.len() {
            let ok = p.pos[i].0.iter().chain(&p.vel[i].0).all(|x| x.is_finite())
                && p.rho[i].is_finite()
                && p.pressure[i].is_finite();
            finite &= ok;
            if p.kind[i].is_fluid() && !gas {
                let dev = ((p.rho[i] as f64 - rho0) / rho0).abs();
                out.max_density_deviation = out.max_density_deviation.max(dev);
            }
        }
        let e: f64 = energy(p, &st.scheme).iter().sum();
        let e0 = *e0.get_or_insert(e);
        let gain = if gas {
            ((e - e0) / e0.abs()).abs()
        } else {
            (e - e0) / e0.abs().max(1e-30)
        };
        out.max_energy_gain = out.max_energy_gain.max(gain);
    });
    out.status = format!("{status:?}");
    if status != SimStatus::Finished {
        out.failed.push(Check::Completed);
    }
    if !finite {
        out.failed.push(Check::Finite);
    }
    case(app.world_mut(), &mut case_value, true);
    out.case_value = case_value;
    let st = app.world().resource::<SphState<D>>();
    let p = &st.particles;
    let tank = scene.tank.as_ref().expect("hard cases have a tank");
    let clock = app.world().resource::<sluice::sim::SimClock>();
    out.put_back_rate = sluice::validation::NetCount::of(clock).per_1e5();
    for i in 0..p.len() {
        if p.kind[i] != Kind::Fluid {
            continue;
        }
        let inside = (0..D).all(|k| {
            let x = p.pos[i][k] as f64;
            let open = tank.open_top && k == D - 1;
            x >= tank.min[k] - 0.5 * st.dx as f64 && (open || x <= tank.max[k] + 0.5 * st.dx as f64)
        });
        out.lost += !inside as usize;
    }
    if out.put_back_rate.is_nan() || out.put_back_rate > sluice::validation::MAX_PUT_BACKS_PER_1E5 {
        out.failed.push(Check::NoPenetration);
    }
    if out.lost > 0 {
        out.failed.push(Check::NoneLost);
    }
    if !gas && out.max_density_deviation > out.density_bound {
        out.failed.push(Check::Density);
    }
    if check_energy && out.max_energy_gain > 0.01 {
        out.failed.push(Check::Energy);
    }
    if case_value.is_nan() || case_value < 0.0 {
        out.failed.push(Check::Case);
    }
    out
}

/// Runs a case with both schemes and compares with the expected outcomes.
fn hard_case<const D: usize>(
    file: &str,
    check_energy: bool,
    classic_alpha: f64,
    case: CaseCheck<D>,
    classic_fails: &[Check],
) {
    hard_case_with_overshoot::<D>(
        file,
        check_energy,
        classic_alpha,
        1.0,
        case,
        classic_fails,
        &[],
    );
}

/// KNOWN FAIL (pinned per scheme): the put-back net catches fluid past a face more often than
/// once per 10⁵ fluid particle-steps in these cases. Measured 2026-12-17, with the net acting
/// past `PUT_BACK_DEPTH` = 0.1 dx (src/sim/stages.rs; it acted at the face itself before, and
/// re-caught particles it had left there — Riemann's rates were then thin_plate 4.6·10⁻³,
/// fast_jet 1.2·10⁻⁴, spheric_3d_coarse 4.0·10⁻⁴, coarse_dam_break 3.9·10⁻⁴,
/// obstacle_dam_break_3s 9.5·10⁻⁵). Now: the one-dx plate 1.2·10⁻⁴ (Riemann) and 7.7·10⁻⁵
/// (Classic) — the net is that plate's defence by design, its single particle row cannot hold a
/// jet; the coarse SPHERIC box (H/dx = 18) with Classic 2.1·10⁻⁵; the 20 m/s jet 1.2·10⁻⁵
/// with Classic only (Riemann 0). coarse_dam_break (Riemann 0, Classic 6.1·10⁻⁶),
/// obstacle_dam_break_3s (7.3·10⁻⁷, 2.3·10⁻⁶) and, with Riemann, the coarse SPHERIC box
/// (6.1·10⁻⁶) pass. The box was 1.9·10⁻⁵ (Riemann) and 3.8·10⁻⁵ (Classic) until its dummy
/// particles held their own stretched cells' volume and a point in it stopped being put back
/// through its bottom face onto the floor (2026-12-17, src/geometry/solid.rs `SealedFaces`).
const PUT_BACK_KNOWN_RIEMANN: [&str; 1] = ["thin_plate.ron"];
const PUT_BACK_KNOWN_CLASSIC: [&str; 3] =
    ["thin_plate.ron", "spheric_3d_coarse.ron", "fast_jet.ron"];

/// As `hard_case`, with the density bound raised to `overshoot`·U/c0 (a case that states why),
/// and `riemann_fails`: checks the Riemann scheme is known to fail, each with its reason where
/// the case is called — pinned, so that a fix shows up as a changed list, and reported in
/// README as FAIL.
fn hard_case_with_overshoot<const D: usize>(
    file: &str,
    check_energy: bool,
    classic_alpha: f64,
    overshoot: f64,
    case: CaseCheck<D>,
    classic_fails: &[Check],
    riemann_fails: &[Check],
) {
    let riemann = run_case::<D>(
        common::scene(&format!("hard/{file}"), &[]),
        check_energy,
        overshoot,
        case,
    );
    let classic_set = format!(r#"scheme={{"Classic":{{"alpha":{classic_alpha}}}}}"#);
    let classic = run_case::<D>(
        common::scene(&format!("hard/{file}"), &[&classic_set]),
        check_energy,
        overshoot,
        case,
    );
    eprintln!("{file}\n  Riemann: {riemann:?}\n  Classic: {classic:?}");
    let mut riemann_fails = riemann_fails.to_vec();
    let mut classic_fails = classic_fails.to_vec();
    if PUT_BACK_KNOWN_RIEMANN.contains(&file) {
        riemann_fails.push(Check::NoPenetration);
    }
    if PUT_BACK_KNOWN_CLASSIC.contains(&file) {
        classic_fails.push(Check::NoPenetration);
    }
    riemann_fails.sort();
    assert_eq!(
        riemann.failed, riemann_fails,
        "{file}: Riemann's failures changed (known: {riemann_fails:?}): {riemann:?}"
    );
    let mut expected = classic_fails;
    expected.sort();
    assert_eq!(
        classic.failed, expected,
        "{file}: Classic's failures changed (update the expected list with the reason): {classic:?}"
    );
}

/// Value of the probe `name`'s first column over the run (max).
fn probe_max(world: &mut World, name: &str) -> f64 {
    let mut q = world.query::<(&Probe, &ProbeSeries)>();
    q.iter(world)
        .find(|(p, _)| p.spec.name() == name)
        .map(|(_, s)| s.rows.iter().map(|r| r[0]).fold(f64::MIN, f64::max))
        .unwrap_or(f64::NAN)
}

/// Fluid particles' extreme coordinate along `axis` (max if `upper`).
fn fluid_extreme<const D: usize>(world: &World, axis: usize, upper: bool) -> f64 {
    let st = world.resource::<SphState<D>>();
    let p = &st.particles;
    let xs = (0..p.len())
        .filter(|&i| p.kind[i].is_fluid())
        .map(|i| p.pos[i][axis] as f64);
    if upper {
        xs.fold(f64::MIN, f64::max)
    } else {
        xs.fold(f64::MAX, f64::min)
    }
}

fn max_fluid_speed<const D: usize>(world: &World) -> f64 {
    let st = world.resource::<SphState<D>>();
    let p = &st.particles;
    (0..p.len())
        .filter(|&i| p.kind[i].is_fluid())
        .map(|i| p.vel[i].norm() as f64)
        .fold(0.0, f64::max)
}

#[test]
fn obstacle_dam_break_to_3_s() {
    // The water reaches the far wall (x = 0.8 m): the surge front probe passes 0.78 m.
    hard_case::<2>(
        "obstacle_dam_break_3s.ron",
        true,
        0.02,
        |w, v, end| {
            if end {
                *v = probe_max(w, "front") - 0.78;
            }
        },
        // Classic: the impacts compress it by 12 % (> U/c0 = 10 %); Riemann 4 %.
        &[Check::Density],
    );
}

#[test]
fn fast_jet_against_a_wall() {
    // The jet hits: the wall pressure exceeds the stagnation pressure ρ0·U²/2 = 200 kPa.
    // The block slides 0.4 m on the floor and hits the wall at its full 20 m/s: the acoustic jump
    // is exactly U/c0 = 10 %, and a discontinuous impact rings above it (the low-dissipation
    // limiter damps a jump of 2U with η·2U = 120 m/s < c0, i.e. less than ρ0c0): measured 12.2 %,
    // bound 1.3·U/c0. (Until the wall state mirrored only the normal velocity, a spurious floor drag
    // slowed the block before impact and it compressed by 7.6 %.)
    hard_case_with_overshoot::<2>(
        "fast_jet.ron",
        true,
        0.02,
        1.3,
        |w, v, end| {
            if end {
                *v = probe_max(w, "wall") - 2.0e5;
            }
        },
        // Classic: the impact compresses it to 25 % (> 13 %); Riemann 12 %.
        &[Check::Density],
        &[],
    );
}

#[test]
fn still_water_for_20_s() {
    // Spurious speeds stay below 1 % of √(gH) = 0.02 m/s at the end, and the free surface stays
    // flat: the three gauges agree within half a spacing (0.01 m) and with the initial 0.4 m.
    hard_case::<2>(
        "still_water_20s.ron",
        true,
        0.02,
        |w, v, end| {
            if !end {
                return;
            }
            let speed = max_fluid_speed::<2>(w);
            let mut q = w.query::<(&Probe, &ProbeSeries)>();
            let levels: Vec<f64> = q
                .iter(w)
                .filter(|(p, _)| p.spec.name().starts_with("h_"))
                .map(|(_, s)| s.rows.last().map(|r| r[0]).unwrap_or(f64::NAN))
                .collect();
            let spread = levels.iter().fold(f64::MIN, |a, &b| a.max((b - 0.4).abs()));
            *v = (0.02 - speed).min(0.01 - spread);
        },
        // Classic (with the same density reinitialisation): energy +2.7 % and speeds of 0.4 m/s
        // after 20 s; Riemann stays below 0.02 m/s.
        &[Check::Energy, Check::Case],
    );
}

#[test]
fn coarse_dam_break_h_over_dx_10() {
    // Even this coarse, the front crosses the 1.6 m tank.
    hard_case::<2>(
        "coarse_dam_break.ron",
        true,
        0.02,
        |w, v, end| {
            if end {
                *v = probe_max(w, "front") - 1.5;
            }
        },
        // Classic: compression 7.1 %, Riemann 1.9 % (bound 10 %). Classic exceeded it (10.5 %)
        // while the put-back net acted at the face itself; which particle's compression the
        // change removed was not isolated (issue 13's note, 2026-12-17).
        &[],
    );
}

#[test]
fn thin_plate_lets_nothing_through() {
    // No fluid particle ever gets past the plate's far face (x = 0.61 m).
    hard_case::<2>(
        "thin_plate.ron",
        true,
        0.02,
        |w, v, _| {
            let beyond = 0.61 - fluid_extreme::<2>(w, 0, true);
            *v = if v.is_nan() { beyond } else { v.min(beyond) };
        },
        // Classic: the impact compresses it by 12 %; Riemann 3 %. (Classic let water through the
        // plate until the reinitialised density counted the walls as mirrored fluid, issue 12.)
        &[Check::Density],
    );
}

#[test]
fn obstacle_moved_fast_through_still_water() {
    // The cylinder travels its prescribed 2 m/s × 0.4 s = 0.8 m (within 1 %). Energy is not
    // checked: the body does work on the water.
    hard_case::<2>(
        "moving_obstacle.ron",
        false,
        0.02,
        |w, v, end| {
            if end {
                let st = w.resource::<SphState<2>>();
                *v = 0.008 - (st.solid_offsets[1][0] as f64 - 0.8).abs();
            }
        },
        // Classic: 8.9 % ahead of the cylinder, within U/c0 since the wall state mirrors only the
        // normal velocity (10.3 % before); Riemann 3.3 %.
        &[],
    );
}

#[test]
fn strong_gas_shock_stays_positive() {
    // Density and pressure stay positive everywhere at every step.
    hard_case::<1>(
        "gas_shock_1000.ron",
        true,
        1.0,
        |w, v, _| {
            let st = w.resource::<SphState<1>>();
            let p = &st.particles;
            let min = (0..p.len())
                .filter(|&i| p.kind[i].is_fluid())
                .map(|i| p.rho[i].min(p.pressure[i]) as f64)
                .fold(f64::MAX, f64::min);
            *v = if v.is_nan() { min } else { v.min(min) };
        },
        // Classic: even with α = 1 the pressure goes negative behind the shock at step 4 and the guard stops it.
        &[Check::Completed, Check::Case],
    );
}

#[test]
fn disordered_start_relaxes() {
    // The disorder relaxes: at the end no particle moves faster than 5 % of √(gH) = 0.086 m/s.
    // Riemann passes every check (energy +0.0008 %) since the jittered block's masses are
    // matched to its summation density (`core::summation::match_masses_to_density`). Before, it
    // gained +1.07 % (bound 1 %): density reinitialisation summed the kernel over the disordered
    // lattice, which reads 1.3 % high on average (the next test), re-imposed that pressure every
    // step, and the column expanded. Broken once: the matching removed → +1.07 %, FAIL. A Shepard-normalised sum also
    // removes the bias but smooths away the impact density that keeps water out of the one-dx
    // plate (it leaked), so it is not the fix.
    hard_case::<2>(
        "disordered_start.ron",
        true,
        0.02,
        |w, v, end| {
            if end {
                *v = 0.086 - max_fluid_speed::<2>(w);
            }
        },
        // Classic: energy +2.7 % and speeds still 0.44 m/s at the end; Riemann relaxes to 0.002 m/s.
        &[Check::Energy, Check::Case],
    );
}

/// The mass matching behind `disordered_start_relaxes`, at the start itself. Over the jittered
/// block's full-support particles the summation density with block-share masses ρ·V reads
/// +1.3 % above the density each was given on average (RMS 2.2 %; the disorder's bias of Σ W):
/// after the matching the mean excess must be below a tenth of that bias (0.13 %) and the RMS at
/// most half the unmatched one (1.1 %); every free-surface particle keeps its block share ρ·V.
/// Broken once: the sweeps set to 0 → mean +1.32 %, FAIL.
#[test]
fn disordered_start_masses_match_the_summation_density() {
    use sluice::core::summation::{reinitialise_density, support_fill};
    let scene = common::scene("hard/disordered_start.ron", &[]);
    let st = sluice::sim::stages::new_state::<2>(&scene);
    let share = 0.01f32 * 0.01;
    // The fill the matching decided on: with every fluid particle at its block share.
    let mut before = st.particles.clone();
    for i in 0..before.len() {
        if before.kind[i] == Kind::Fluid {
            before.mass[i] = before.rho[i] * share;
        }
    }
    // The lists with their pair records (where the state keeps cell groups alone, the ones it
    // would have stored).
    let lists = sluice::sim::binning::lists_with_records(&st);
    let fill = support_fill(&before, &lists, &st.scheme);
    let mut probe = st.particles.clone();
    reinitialise_density(&mut probe, &lists, &st.scheme);
    let (mut excess, mut kept) = (vec![], 0);
    for i in 0..st.particles.len() {
        if st.particles.kind[i] != Kind::Fluid {
            continue;
        }
        let rho = st.particles.rho[i];
        if fill[i] >= 0.97 {
            excess.push(((probe.rho[i] - rho) / rho) as f64);
        } else {
            kept += 1;
            let vol = st.particles.mass[i] / rho;
            assert!(
                (vol - share).abs() < 1e-6 * share,
                "surface particle {i}: V = {vol}, not its block share {share}"
            );
        }
    }
    let n = excess.len() as f64;
    let mean = excess.iter().sum::<f64>() / n;
    let rms = (excess.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
    println!(
        "{} matched: summation excess mean {:+.3} %, RMS {:.3} %; {kept} kept at the surface",
        excess.len(),
        100.0 * mean,
        100.0 * rms
    );
    assert!(
        excess.len() > 1000 && kept > 100,
        "{} matched, {kept} kept",
        excess.len()
    );
    assert!(
        mean.abs() < 0.0013,
        "summation reads {:+.3} % off the start's density on average",
        100.0 * mean
    );
    assert!(
        rms < 0.011,
        "summation scatter {:.3} % (unmatched 2.2 %)",
        100.0 * rms
    );
}

#[test]
fn spheric_3d_dam_break_to_2_s() {
    // The water, released at the right end, passes the box's downstream face (x = 0.6635 m).
    hard_case::<3>(
        "spheric_3d_coarse.ron",
        true,
        0.02,
        |w, v, _| {
            let reach = 0.6635 - fluid_extreme::<3>(w, 0, false);
            *v = if v.is_nan() { reach } else { v.max(reach) };
        },
        // Classic: compression 12 % at the box; Riemann 3 %.
        &[Check::Density],
    );
}
