//! Contract: a 2D dam break (Martin & Moyce's n² = 2 column, a = 1 m, H/dx = 80) advances its surge
//! front like the experiment. Martin & Moyce (1952) Table 2, copied in tests/data with its source.
//!
//! Measured here (dx = a/40): the front leads the experiment by up to 15% in Z for T ≈ 0.8–1.5 and
//! by 5–8% around T = 2–2.5. SPH with an instantaneous release always leads there: the
//! experiment's gate took time to lift, and refining (a/80) moves the lead to 17%, so this is not
//! a resolution error. Asserted: the largest relative error for T ≤ 2.5 stays below 17%, the
//! error for 2 ≤ T ≤ 2.5 below 10%, and the front never lags the table by more than 3%.

mod common;
use sluice::reference::martin_moyce::{FrontErrors, relative_errors, summarise, surge_front_table};
use sluice::sim::probes::scaled_series;

#[test]
fn surge_front_follows_martin_and_moyce() {
    let scene = common::scene("bench/dambreak_val2d.ron", &["particle_spacing=0.025"]);
    let a: f64 = 1.0;
    let t_scale = (2.0 * 9.81 / a).sqrt();
    let mut app = common::run(scene, Some(2.6 / t_scale), |_| {});
    let sim = scaled_series(app.world_mut(), "front", t_scale, 1.0 / a).expect("front probe");
    let table = surge_front_table(include_str!("data/mm1952_surge_front.csv"));
    let errors = relative_errors(&sim, &table, 2.5);
    assert!(
        errors.len() >= 9,
        "compared at {} table times",
        errors.len()
    );
    for (t, e) in &errors {
        println!("T = {t:.2}: Z error {:+.1}%", 100.0 * e);
    }
    let FrontErrors {
        worst, late, lag, ..
    } = summarise(&errors);
    println!(
        "max |Z error| for T <= 2.5: {:.1}%, for 2 <= T <= 2.5: {:.1}%",
        100.0 * worst,
        100.0 * late
    );
    assert!(worst < 0.17, "max Z error {worst}");
    assert!(late < 0.10, "late Z error {late}");
    assert!(lag < 0.03, "front lags the experiment by {lag}");
}
