//! Case 6: still water against ρ0·g·depth.

use super::*;
use crate::sim::SphState;
use crate::sim::probes::pressure_at;

/// Still water: the pressure profile and the force on a side wall against ρ0·g·depth.
pub(super) fn hydrostatic(setup: &Setup) -> Result<CaseResult, String> {
    let quick = setup.quick;
    let dx = if quick { 0.02 } else { 0.01 };
    let s = scene(
        setup,
        "hydrostatic_2d.ron",
        &[format!("particle_spacing={dx}")],
    )?;
    let dx = s.particle_spacing;
    let (app, wall) = run(s, None)?;
    let st = app.world().resource::<SphState<2>>();
    let (rho0, g, depth) = (1000.0f64, 9.81f64, 0.5f64);
    let profile: Vec<(f64, f64)> = (1..20)
        .map(|k| {
            let z = depth * k as f64 / 20.0;
            let p = pressure_at(st, crate::core::vector::Vect::from_slice(&[0.5, z]));
            ((depth - z) / depth, p / (rho0 * g * depth))
        })
        .collect();
    let exact: Vec<(f64, f64)> = (0..=20)
        .map(|k| (k as f64 / 20.0, k as f64 / 20.0))
        .collect();
    let mid = profile[9].1;
    // Force on the left wall per unit width: trapezoid over wall samples, against ½ρ0 g H².
    let n = 50;
    let wall_p: Vec<f64> = (0..=n)
        .map(|k| {
            let z = depth * k as f64 / n as f64;
            pressure_at(st, crate::core::vector::Vect::from_slice(&[0.0, z])).max(0.0)
        })
        .collect();
    let h = depth / n as f64;
    let force: f64 = (0..n).map(|k| 0.5 * h * (wall_p[k] + wall_p[k + 1])).sum();
    let exact_force = 0.5 * rho0 * g * depth * depth;
    Ok(CaseResult {
        id: "hydrostatic",
        title: "Hydrostatic tank after 1 s: pressure profile".into(),
        reference: "p = ρ0·g·(H − z), wall force ½ρ0·g·H²".into(),
        x_label: "depth / H".into(),
        y_label: "p/(ρ0 g H)".into(),
        curves: vec![
            Curve {
                label: "ρ0 g depth".into(),
                points: exact,
                markers: false,
                panel: String::new(),
            },
            Curve {
                label: format!("Sluice, H/dx = {:.0}", depth / dx),
                points: profile,
                markers: true,
                panel: String::new(),
            },
        ],
        metrics: vec![
            Metric {
                name: "mid-depth pressure relative error".into(),
                value: mid / 0.5 - 1.0,
                tolerance: 0.02,
                unit: "",
                reason: "weak compressibility: ρ changes by gH/c0² = 0.5 %; start-up waves of the released column",
            },
            Metric {
                name: "side-wall force relative error".into(),
                value: force / exact_force - 1.0,
                tolerance: 0.05,
                unit: "",
                reason: "the kernel-smoothed pressure drops within h of the free surface and the floor corner (~2h/H)",
            },
        ],
        particles: particles(&app),
        dx,
        wall_s: wall,
        steps: steps(&app),
        net: net(&app),
    })
}
