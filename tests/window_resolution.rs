//! Contract (issue 15 item 1), without a window: the window's spacing for the seed's 2D dam
//! break (scenes/dam_break_obstacle_2d.ron, dx = 2 mm) is the scene's coarsened until one
//! simulated second costs at most `WINDOW_BUDGET_S · WINDOW_SHARE` = 13.5 s of headless wall time
//! here, and that cost is *measured* at the chosen spacing (not only scaled); the ladder starts
//! at the scene's own spacing with falling particle counts; the headless run keeps the scene's
//! spacing. (How fast the window itself then runs is README's window table, measured by
//! `xvfb-run -a sluice run SCENE --frames N`, not a timed test.)

mod common;
use sluice::sandbox::resolution::{WINDOW_BUDGET_S, WINDOW_SHARE, choose, particle_count};

#[test]
fn the_window_coarsens_the_seed_case_to_a_measured_budget() {
    let scene = common::scene("dam_break_obstacle_2d.ron", &[]);
    let r = choose(&scene, None);
    for rung in &r.rungs {
        println!(
            "dx {:.4}: {} particles, {:.1} s per simulated s{}",
            rung.dx,
            rung.particles,
            rung.cost,
            if rung.measured { " (measured)" } else { "" }
        );
    }
    println!("{}", r.summary());
    assert_eq!(r.rungs[0].dx, scene.particle_spacing);
    assert!(r.rungs.windows(2).all(|w| w[1].particles < w[0].particles && w[1].dx > w[0].dx));
    let chosen = &r.rungs[r.chosen];
    assert!(chosen.measured, "the chosen spacing's cost is measured");
    let target = WINDOW_BUDGET_S * WINDOW_SHARE;
    assert!(
        chosen.cost <= target || r.chosen == r.rungs.len() - 1,
        "chosen dx {} costs {:.1} s per simulated s (target {target})",
        chosen.dx,
        chosen.cost
    );
    // The next finer rung would not have fitted (else the choice is coarser than it needs).
    if r.chosen > 0 {
        assert!(r.rungs[r.chosen - 1].cost > target, "{:?}", r.rungs);
    }
}

#[test]
fn the_headless_run_keeps_the_scene_spacing() {
    let scene = common::scene("dam_break_obstacle_2d.ron", &[]);
    let app = common::run(scene.clone(), Some(0.0005), |_| {});
    let n = app.world().resource::<sluice::sim::SphState<2>>().particles.len();
    assert_eq!(n, particle_count(&scene));
}
