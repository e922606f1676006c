//! Contract: the same scene gives bitwise-identical particle state with 1 and 2 threads. Every
//! pair sum is a gather in a fixed order per particle and every reduction is a max, so the thread
//! count cannot change a bit; the test hashes positions, velocities, densities and pressures.

mod common;
use sluice::sim::{SphState, run_headless};
use sluice::session::headless_app;

fn state_hash(threads: usize) -> (u64, u64) {
    let scene = common::scene("dam_break_obstacle_2d.ron", &["particle_spacing=0.008"]);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut app = headless_app(scene, Some(threads));
        run_headless(&mut app, Some(0.1), |_| {});
        let st = app.world().resource::<SphState<2>>();
        (
            sluice::output::checkpoint::state_hash(st),
            app.world()
                .resource::<sluice::sim::SimClock>()
                .acoustic_steps,
        )
    })
}

#[test]
fn one_and_two_threads_give_bitwise_identical_state() {
    let (h1, n1) = state_hash(1);
    let (h2, n2) = state_hash(2);
    assert!(n1 > 100, "ran {n1} sub-steps");
    assert_eq!(n1, n2);
    assert_eq!(h1, h2, "state hashes differ between 1 and 2 threads");
}
