//! Case 7: the Taylor–Green vortex's kinetic-energy decay against exp(−16π²νt/L²).

use super::*;
use crate::sim::probes::scaled_series;

/// Taylor–Green vortex at Re = 100: the kinetic-energy decay rate against 16π²ν/L².
pub(super) fn taylor_green(setup: &Setup) -> Result<CaseResult, String> {
    let dx = if setup.quick { 0.02 } else { 0.01 };
    let s = scene(
        setup,
        "taylor_green_2d.ron",
        &[format!("particle_spacing={dx}")],
    )?;
    let dx = s.particle_spacing;
    let nu = s.fluid.viscosity / s.fluid.density;
    let length = 1.0f64;
    let exact_rate = 16.0 * std::f64::consts::PI.powi(2) * nu / (length * length);
    let (mut app, wall) = run(s, None)?;
    let energy = scaled_series(app.world_mut(), "energy", 1.0, 1.0).ok_or("no energy probe")?;
    let e0 = energy.first().map(|p| p.1).ok_or("empty energy series")?;
    let ratio: Vec<(f64, f64)> = energy.iter().map(|&(t, e)| (t, e / e0)).collect();
    // Least-squares slope of ln(E/E0) over the whole run: the decay is exponential from t = 0
    // because the start is the exact balanced state.
    let pts: Vec<(f64, f64)> = ratio.iter().map(|&(t, r)| (t, r.ln())).collect();
    let rate = -super::series::least_squares_slope(&pts);
    let exact: Vec<(f64, f64)> = ratio
        .iter()
        .map(|&(t, _)| (t, (-exact_rate * t).exp()))
        .collect();
    let (tolerance, reason) = if setup.quick {
        (
            0.10,
            "numerical dissipation of a second-order scheme, ∝ (h/L)²: at L/dx = 50 the vortex spans 50 particles and the Riemann limiter adds ~8 % to ν; 10 % holds it there",
        )
    } else {
        (
            0.04,
            "the same dissipation at L/dx = 100, a quarter of it: ~2 %",
        )
    };
    Ok(CaseResult {
        id: "taylor_green",
        title: "Taylor–Green vortex, Re = 100: kinetic energy".into(),
        reference: "E_k/E_k0 = exp(−16π²νt/L²) (exact solution of the Navier–Stokes equations)"
            .into(),
        x_label: "t [s]".into(),
        y_label: "E_k / E_k0".into(),
        curves: vec![
            Curve {
                label: "exact".into(),
                points: exact,
                markers: false,
                panel: String::new(),
            },
            Curve {
                label: format!("Sluice, L/dx = {:.0}", length / dx),
                points: ratio,
                markers: true,
                panel: String::new(),
            },
        ],
        metrics: vec![Metric {
            name: format!("relative decay-rate error (exact {exact_rate:.4} 1/s)"),
            value: rate / exact_rate - 1.0,
            tolerance,
            unit: "",
            reason,
        }],
        particles: particles(&app),
        dx,
        wall_s: wall,
        steps: steps(&app),
        net: net(&app),
    })
}
