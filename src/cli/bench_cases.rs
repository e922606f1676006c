//! The fixed cases of `sluice bench`: each one's scene, overrides and how long it runs.

/// How long a case runs.
#[derive(Clone, Copy, Debug)]
pub(super) enum Length {
    /// A fixed number of advection steps (throughput).
    Steps,
    /// At most this many advection steps after one warm-up step (large cases).
    FewSteps(u64),
    /// To T = t·√(2g/a) = 2.5 of the Martin & Moyce column (a = 1 m): time to solution, with the
    /// surge-front error against the table.
    ToMartinMoyce,
    /// To this simulated time [s] from the start: time to solution.
    ToTime(f64),
}

/// `scenes/dam_break_2d.ron` as SPHinXsys's `test_2d_dambreak` runs it (the same tank and column,
/// H = 0.6 m): no viscosity, density reinitialisation, c0 = 48.52 m/s (20 √(gH)), to
/// T = t √(g/H) = 20. Issue 39 timed SPHinXsys on it at H/dx = 40: 15.0 s on this machine.
const SPHINXSYS_PHYSICS: [&str; 3] = [
    r#"effects=["Gravity","DensityReinitialisation"]"#,
    "fluid.viscosity=0",
    "fluid.sound_speed=48.52",
];

/// The seed's 3D case at the paper's spacing: run only if the memory measured at the next
/// coarser spacing says it fits, else extrapolated from it.
pub(super) const SEED_3D_PAPER: &str = "seed_3d_dx0.002";

/// (name, scene file, overrides, length)
pub(super) fn cases() -> Vec<(&'static str, &'static str, Vec<String>, Length)> {
    vec![
        (
            "dam_break_2d_100k",
            "scenes/dam_break_2d.ron",
            vec!["particle_spacing=0.0028".into()],
            Length::Steps,
        ),
        (
            // dam_break_2d_100k with `Turbulence` named: what the eddy viscosity and the wall law
            // cost, as a ratio to the case above measured in the same run.
            "turbulent_2d_100k",
            "scenes/dam_break_2d.ron",
            vec![
                "particle_spacing=0.0028".into(),
                r#"effects=["Gravity","Viscosity","KernelCorrection","PressureFloor","Turbulence"]"#.into(),
            ],
            Length::Steps,
        ),
        (
            "spheric_3d_100k",
            "scenes/spheric_test2_3d.ron",
            vec!["particle_spacing=0.025".into()],
            Length::Steps,
        ),
        (
            "seed_3d_dx0.01",
            "scenes/dam_break_obstacle_3d.ron",
            vec!["particle_spacing=0.01".into()],
            Length::FewSteps(10),
        ),
        (
            "seed_3d_dx0.005",
            "scenes/dam_break_obstacle_3d.ron",
            vec!["particle_spacing=0.005".into()],
            Length::FewSteps(4),
        ),
        (
            "seed_3d_dx0.004",
            "scenes/dam_break_obstacle_3d.ron",
            vec!["particle_spacing=0.004".into()],
            Length::FewSteps(3),
        ),
        (
            SEED_3D_PAPER,
            "scenes/dam_break_obstacle_3d.ron",
            vec!["particle_spacing=0.002".into()],
            Length::FewSteps(2),
        ),
        (
            // The seed's 2D case at H/dx = 100 with the paper's scheme, and with its states
            // reconstructed (`riemann.reconstruction`): what the reconstruction costs per
            // particle-step and per simulated second, as a ratio measured in the same run.
            "seed_2d_dx0.004",
            "scenes/dam_break_obstacle_2d.ron",
            vec!["particle_spacing=0.004".into()],
            Length::Steps,
        ),
        (
            "seed_2d_muscl_dx0.004",
            "scenes/dam_break_obstacle_2d.ron",
            vec![
                "particle_spacing=0.004".into(),
                r#"riemann.reconstruction={"Linear":{"limiter":"VanLeer"}}"#.into(),
            ],
            Length::Steps,
        ),
        (
            // A small case, where a step's fixed costs decide (the window runs cases this size).
            "sphinxsys_dambreak_dx0.015",
            "scenes/dam_break_2d.ron",
            std::iter::once("particle_spacing=0.015")
                .chain(SPHINXSYS_PHYSICS)
                .map(String::from)
                .collect(),
            Length::ToTime(20.0 * (0.6f64 / 9.81).sqrt()),
        ),
        // The options issue 39 asks to keep their speed, each the 2D 100k case (the limiter is
        // its default) with one option changed, or the case the option belongs to: compare each
        // as a ratio between two binaries (`--baseline`), not with the other rows.
        (
            "options_classic_2d_100k",
            "scenes/dam_break_2d.ron",
            vec!["particle_spacing=0.0028".into(), r#"scheme={"Classic":{"alpha":0.02}}"#.into()],
            Length::Steps,
        ),
        (
            "options_wendland_2d_100k",
            "scenes/dam_break_2d.ron",
            vec!["particle_spacing=0.0028".into(), "kernel=WendlandC2".into()],
            Length::Steps,
        ),
        (
            "options_full_dissipation_2d_100k",
            "scenes/dam_break_2d.ron",
            vec!["particle_spacing=0.0028".into(), "riemann.dissipation=Full".into()],
            Length::Steps,
        ),
        (
            // Sod's tube (gas, the energy equation, an adaptive smoothing length) at 32,000
            // particles: the list loops (the lane form needs a fixed h).
            "options_gas_adaptive_1d",
            "scenes/sod_shock_tube_1d.ron",
            vec!["particle_spacing=0.00003125".into()],
            Length::Steps,
        ),
        (
            // The seed's 2D case with the air phase (two-phase: the list loops).
            "options_two_phase_2d",
            "scenes/dam_break_obstacle_2d.ron",
            vec!["particle_spacing=0.004".into(), r#"effects=["Gravity","Air"]"#.into()],
            Length::Steps,
        ),
        (
            "dambreak_val2d_dx0.01",
            "scenes/bench/dambreak_val2d.ron",
            vec!["particle_spacing=0.01".into()],
            Length::ToMartinMoyce,
        ),
        (
            "dambreak_val2d_dx0.005",
            "scenes/bench/dambreak_val2d.ron",
            vec!["particle_spacing=0.005".into()],
            Length::ToMartinMoyce,
        ),
    ]
}

