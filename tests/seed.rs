//! Contract: Sluice is the seed paper's scheme on the seed paper's cases (Li et al. 2024,
//! `../shared/seed/`, docs/seed.md), and these cannot drift:
//!
//! 1. The impedance `Roe` is eq. (15) as printed, C_RL = (c_R ρ_R √ρ_R + c_L ρ_L √ρ_L)/(√ρ_R + √ρ_L)
//!    (0.9087 for Sod's states, worked by hand in `src/core/riemann.rs`'s unit test).
//! 2. Both seed scenes run the paper's scheme by default: the Riemann pair scheme with full
//!    dissipation (eq. 14, no limiter) and `Roe`, kernel gradient correction in continuity, the
//!    momentum equation (12) as printed (`pressure_gradient: Raw`), the cubic spline (eq. 6), the paper's H = 0.4 m, water and μ = 0.001 Pa·s.
//! 3. A column that starts in hydrostatic balance keeps it: after the first advection steps the
//!    pressure of the fluid at the foot of the column (lowest lattice row, within 0.05 m of the
//!    upstream wall, which the release wave from the column's face — travelling at c0 from
//!    x = 0.2 m — has not reached yet) is within 2 % of ρ0·g·H of the hydrostatic ρ0·g·(H − y),
//!    with and without density reinitialisation, in 2D and 3D. 2 % is the issue's bar; the
//!    discretisation error of a summation density under a linear pressure field is of order
//!    ρ0·g·h (h/H ≈ 3 % at H/dx = 40 would bound it if the wall mirror were first order only).
//!    Before the fix the foot fell from 3904 Pa to ~40 Pa (1 % of ρgH) after one step.
//! 4. `scenes/dam_break_obstacle_3d.ron` is the 2D case extruded: the same tank length and
//!    height, column and block streamwise/vertical sizes, and a block 0.4H wide centred across
//!    the span; SPHERIC Test 2 lives in its own file.

mod common;
use sluice::core::kernel::KernelKind;
use sluice::core::riemann::{
    Dissipation, Impedance, PairScheme, RiemannOptions, SideState, WallPressure,
};
use sluice::scene::{Effect, SceneSpec, ShapeSpec};
use sluice::sim::SphState;

const H: f64 = 0.4;
const RHO0: f64 = 1000.0;
const G: f64 = 9.81;

#[test]
fn roe_impedance_is_eq_15() {
    let o = RiemannOptions {
        impedance: Impedance::Roe,
        dissipation: Dissipation::Full,
        wall_pressure: WallPressure::Clamped,
        pressure_jump: sluice::core::riemann::PressureJump::Total,
        wall_dissipation: None,
        reconstruction: Default::default(),
    };
    let side = |rho: f32, p: f32| SideState {
        rho,
        p,
        c: (1.4 * p / rho).sqrt(),
        u: 0.0,
    };
    let z = o.impedance(&side(1.0, 1.0), &side(0.125, 0.1));
    assert!((z - 0.908_709).abs() < 2e-6, "C_RL for Sod's states: {z}");
}

fn seed_scenes() -> [SceneSpec; 2] {
    [
        common::scene("dam_break_obstacle_2d.ron", &[]),
        common::scene("dam_break_obstacle_3d.ron", &[]),
    ]
}

#[test]
fn seed_scenes_run_the_papers_scheme() {
    for s in seed_scenes() {
        assert_eq!(s.scheme, PairScheme::Riemann, "{}", s.name);
        assert_eq!(s.riemann.impedance, Impedance::Roe, "{}", s.name);
        assert_eq!(s.riemann.dissipation, Dissipation::Full, "{}", s.name);
        // Not in the paper (it prints no wall treatment); the scenes say why.
        assert_eq!(s.riemann.wall_pressure, WallPressure::Extrapolated, "{}", s.name);
        // Eq. (14) as printed: u*'s pressure difference whole, hydrostatic head included.
        assert_eq!(
            s.riemann.pressure_jump,
            sluice::core::riemann::PressureJump::Total,
            "{}",
            s.name
        );
        // Eq. (12) as printed: the kernel gradient not normalised by its lattice moment.
        assert_eq!(s.pressure_gradient, sluice::scene::PressureGradient::Raw, "{}", s.name);
        assert_eq!(s.kernel, KernelKind::CubicSpline, "{}", s.name);
        assert!(s.effects.contains(&Effect::KernelCorrection), "{}", s.name);
        assert!(s.effects.contains(&Effect::Viscosity), "{}", s.name);
        assert_eq!(s.fluid.density, RHO0);
        assert_eq!(s.fluid.viscosity, 0.001);
        let top = s.fluid_blocks[0].max[s.dimension - 1];
        assert!((top - H).abs() < 1e-12, "{}: column height {top}", s.name);
    }
}

fn boxed(shape: &ShapeSpec) -> (&[f64], &[f64]) {
    match shape {
        ShapeSpec::Box { min, max } => (min, max),
        other => panic!("the seed's obstacle is a box, got {other:?}"),
    }
}

#[test]
fn seed_3d_case_is_the_2d_case_extruded_with_a_block_04h_wide() {
    let [two, three] = seed_scenes();
    let (t2, t3) = (two.tank.unwrap(), three.tank.unwrap());
    // Streamwise (x) and vertical axes agree; y is the span in 3D.
    let same = |a: f64, b: f64| (a - b).abs() < 1e-12;
    assert!(same(t2.min[0], t3.min[0]) && same(t2.max[0], t3.max[0]));
    assert!(same(t2.min[1], t3.min[2]) && same(t2.max[1], t3.max[2]));
    assert_eq!(t2.open_top, t3.open_top);
    let (span_lo, span_hi) = (t3.min[1], t3.max[1]);
    let (c2, c3) = (&two.fluid_blocks[0], &three.fluid_blocks[0]);
    assert!(same(c2.max[0], c3.max[0]) && same(c2.max[1], c3.max[2]));
    assert!(same(c3.min[1], span_lo) && same(c3.max[1], span_hi), "column spans the tank");
    let (o2lo, o2hi) = boxed(&two.obstacles[0].shape);
    let (o3lo, o3hi) = boxed(&three.obstacles[0].shape);
    assert!(same(o2lo[0], o3lo[0]) && same(o2hi[0], o3hi[0]));
    assert!(same(o2lo[1], o3lo[2]) && same(o2hi[1], o3hi[2]));
    assert!(same(o3hi[1] - o3lo[1], 0.4 * H), "block width {}", o3hi[1] - o3lo[1]);
    assert!(same(o3lo[1] - span_lo, span_hi - o3hi[1]), "block centred across the span");
    // SPHERIC Test 2 keeps its own file.
    let spheric = common::scene("spheric_test2_3d.ron", &[]);
    assert!(spheric.name.contains("SPHERIC"));
}

/// Largest |p_i − ρ0 g (H − y_i)| / (ρ0 g H) over the lowest lattice row within 0.05 m of the
/// upstream wall, after running the seed scene to `until`.
fn foot_pressure_error<const D: usize>(name: &str, overrides: &[&str], until: f64) -> f64 {
    let scene = common::scene(name, overrides);
    let dx = scene.particle_spacing;
    let app = common::run(scene, Some(until), |_| {});
    let st = app.world().resource::<SphState<D>>();
    let p = &st.particles;
    let mut worst = 0.0f64;
    let mut n = 0;
    for i in 0..p.len() {
        let (x, y) = (p.pos[i][0] as f64, p.pos[i][D - 1] as f64);
        if p.kind[i].is_fluid() && x < 0.05 && y < dx {
            let exact = RHO0 * G * (H - y);
            worst = worst.max((p.pressure[i] as f64 - exact).abs() / (RHO0 * G * H));
            n += 1;
        }
    }
    assert!(n > 0, "no particles at the foot");
    println!("{name} {overrides:?}: foot pressure error {:.4} ρgH over {n} particles", worst);
    worst
}

/// The seed scenes run without density reinitialisation (the paper prints none); this adds it.
const WITH_REINIT: &str =
    r#"effects=["Gravity","Viscosity","KernelCorrection","DensityReinitialisation"]"#;

#[test]
fn hydrostatic_start_is_kept_in_2d() {
    // H/dx = 40: advection step ≈ 1.2 ms, so 0.003 s is the first two to three steps.
    for o in [&["particle_spacing=0.01"][..], &["particle_spacing=0.01", WITH_REINIT]] {
        let e = foot_pressure_error::<2>("dam_break_obstacle_2d.ron", o, 0.003);
        assert!(e < 0.02, "{o:?}: foot pressure off by {e} ρgH");
    }
}

#[test]
fn hydrostatic_start_is_kept_in_3d() {
    // H/dx = 40 as in 2D (the shipped spacing). At H/dx = 20 the release wave, smeared over the
    // kernel support (0.05 m), reaches the foot within these steps.
    for o in [&["particle_spacing=0.01"][..], &["particle_spacing=0.01", WITH_REINIT]] {
        let e = foot_pressure_error::<3>("dam_break_obstacle_3d.ron", o, 0.003);
        assert!(e < 0.02, "{o:?}: foot pressure off by {e} ρgH");
    }
}
