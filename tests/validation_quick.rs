//! Contract: the `--quick` validation cases that CI runs keep every metric within its tolerance:
//! Martin & Moyce's surge front (case 1), Buchner's far-wall pressure (case 2) and the
//! Taylor–Green vortex's decay rate (case 7). Sod (5) and the hydrostatic tank (6) run through
//! the CLI in tests/validate_cli.rs. The tolerances, and the physical reason for each, live with
//! the case in src/validation/cases/ and are printed with the values here, so a change that
//! spoils accuracy fails CI and says which number moved.

use sluice::validation::cases::{Setup, run_case};

fn check(id: &str) {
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
        if !m.pass() {
            failed.push(format!("{} = {:.4} > {}", m.name, m.value, m.tolerance));
        }
    }
    assert!(failed.is_empty(), "{id}: {}", failed.join("; "));
}

#[test]
fn martin_moyce_surge_front() {
    check("martin_moyce");
}

#[test]
fn buchner_far_wall_pressure() {
    check("buchner");
}

#[test]
fn taylor_green_decay_rate() {
    check("taylor_green");
}
