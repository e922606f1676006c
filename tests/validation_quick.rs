//! Contract: the `--quick` validation cases that CI runs keep every metric within its tolerance:
//! Martin & Moyce's surge front (case 1), Buchner's far-wall pressure (case 2) and the
//! Taylor–Green vortex's decay rate (case 7). Sod (5) and the hydrostatic tank (6) run through
//! the CLI in tests/validate_cli.rs. The tolerances, and the physical reason for each, live with
//! the case in src/validation/cases/ and are printed with the values here, so a change that
//! spoils accuracy fails CI and says which number moved.
//!
//! A metric known to fail is pinned with its cause (README reports it as FAIL): the test then
//! asserts exactly that set fails, so a fix — or a new failure — shows as a changed set.

use sluice::validation::cases::{Setup, run_case};

fn check(id: &str, known_failures: &[&str]) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let setup = Setup {
        quick: true,
        root,
        overrides: &[],
    };
    let result = run_case(id, &setup).unwrap_or_else(|e| panic!("{id}: {e}"));
    let mut failed = vec![];
    for m in &result.metrics {
        println!(
            "{id}: {} = {:.4} (tolerance {}; {}) {}",
            m.name,
            m.value,
            m.tolerance,
            m.reason,
            if m.pass() { "pass" } else { "FAIL" }
        );
        let known = known_failures.iter().any(|k| m.name.starts_with(k));
        if m.pass() == known {
            failed.push(format!(
                "{} = {:.4} (tolerance {}): {}",
                m.name,
                m.value,
                m.tolerance,
                if known { "passes now: unpin it" } else { "fails" }
            ));
        }
    }
    assert!(failed.is_empty(), "{id}: {}", failed.join("; "));
}

#[test]
fn martin_moyce_surge_front() {
    check("martin_moyce", &[]);
}

#[test]
fn buchner_far_wall_pressure() {
    // KNOWN FAIL since the column keeps its hydrostatic start through density reinitialisation
    // (issue 12; the full-resolution run already failed its load RMS): arrival 0.220 late
    // (tolerance 0.2), load RMS 0.265 (0.25), mean load 0.105 high (0.1). Isolated here: the
    // start alone (ρ(p)·V masses, walls at ρ0 in the sum) gives arrival 0.188, RMS 0.307, mean
    // 0.109; the walls mirrored in the sum alone (ρ0·V masses) arrival 0.216, RMS 0.260, mean
    // 0.043; neither, as before, passes. The late front is the walls' part; why the mirrored
    // floor slows it is not found yet (issue 13's Buchner item).
    check(
        "buchner",
        &[
            "arrival time error",
            "RMS of load difference",
            "mean p/(ρgH) difference",
        ],
    );
}

#[test]
fn taylor_green_decay_rate() {
    check("taylor_green", &[]);
}
