//! Case 5: Sod's shock tube against the exact Riemann solution.

use super::*;
use crate::reference::exact_riemann::ExactRiemann;
use crate::sim::SphState;

/// Sod's shock tube at t = 0.2 against the exact Riemann solution.
pub(super) fn sod(setup: &Setup) -> Result<CaseResult, String> {
    let s = scene(setup, "sod_shock_tube_1d.ron", &[])?;
    let dx = s.particle_spacing;
    let (app, wall) = run(s, None)?;
    let st = app.world().resource::<SphState<1>>();
    let exact = ExactRiemann::sod();
    let p = &st.particles;
    let mut pts: Vec<(f64, f64, f64, f64)> = (0..p.len())
        .filter(|&i| p.kind[i].is_fluid())
        .map(|i| {
            (
                p.pos[i][0] as f64,
                p.rho[i] as f64,
                p.vel[i][0] as f64,
                p.p[i] as f64,
            )
        })
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut e_rho, mut e_u, mut e_p, mut n) = (0.0, 0.0, 0.0, 0);
    for &(x, rho, u, pr) in pts.iter().filter(|q| (0.05..=0.95).contains(&q.0)) {
        let ex = exact.sample((x - 0.5) / 0.2);
        e_rho += (rho - ex.rho).abs();
        e_u += (u - ex.u).abs();
        e_p += (pr - ex.p).abs();
        n += 1;
    }
    let n = n.max(1) as f64;
    let exact_curve: Vec<(f64, f64)> = (0..=400)
        .map(|k| {
            let x = k as f64 / 400.0;
            (x, exact.sample((x - 0.5) / 0.2).rho)
        })
        .collect();
    Ok(CaseResult {
        id: "sod",
        title: "Sod shock tube, density at t = 0.2".into(),
        reference: "exact Riemann solution (src/reference/exact_riemann.rs; star state p* = 0.30313, u* = 0.92745 as in Toro)".into(),
        x_label: "x".into(),
        y_label: "ρ".into(),
        curves: vec![
            Curve {
                label: "exact".into(),
                points: exact_curve,
                markers: false,
                panel: String::new(),
            },
            Curve {
                label: format!("Sluice, {} particles", pts.len()),
                points: pts.iter().map(|q| (q.0, q.1)).collect(),
                markers: true,
                panel: String::new(),
            },
        ],
        metrics: vec![
            Metric {
                name: "L1(ρ)".into(),
                value: e_rho / n,
                tolerance: 0.013,
                unit: "",
                reason: "a shock smeared over ~3h = 0.015 and the contact's overshoot at 400 particles (tests/sod_shock_tube.rs)",
            },
            Metric {
                name: "L1(u)".into(),
                value: e_u / n,
                tolerance: 0.020,
                unit: "",
                reason: "same smearing of the velocity jump",
            },
            Metric {
                name: "L1(p)".into(),
                value: e_p / n,
                tolerance: 0.0135,
                unit: "",
                reason: "same smearing of the pressure jump",
            },
        ],
        particles: p.len(),
        dx,
        wall_s: wall,
        steps: steps(&app),
    })
}
