//! Cases 5 and 9: shock tubes (Sod; Toro's test 1) against the exact Riemann solution, each
//! at the scene's spacing and refined, so the observed order of convergence is the metric.

use super::*;
use crate::reference::exact_riemann::{ExactRiemann, Primitive};
use crate::sim::SphState;

/// A shock tube: its scene, its Riemann problem and where the exact solution applies.
#[derive(Clone, Copy, Debug)]
pub struct ShockTube {
    pub id: &'static str,
    pub title: &'static str,
    pub file: &'static str,
    pub exact: ExactRiemann,
    /// Initial position of the discontinuity.
    pub x0: f64,
    pub t: f64,
    /// The range compared with the exact solution: the whole tube, or the part the closed ends'
    /// own waves have not reached by `t`.
    pub window: (f64, f64),
    /// The closed end whose undisturbed state must stay undisturbed (x of the end, the
    /// exact density there), or None if no wave leaves it untouched.
    pub quiet_end: Option<(f64, f64)>,
}

fn state(rho: f64, u: f64, p: f64) -> Primitive {
    Primitive { rho, u, p }
}

impl ShockTube {
    pub fn sod() -> Self {
        ShockTube {
            id: "sod",
            title: "Sod shock tube, density at t = 0.2",
            file: "sod_shock_tube_1d.ron",
            exact: ExactRiemann::sod(),
            x0: 0.5,
            t: 0.2,
            window: (0.0, 1.0),
            quiet_end: Some((1.0, 0.125)),
        }
    }

    /// Toro (2009) §4.3.3 test 1: Sod with the left state moving at 0.75 (a sonic rarefaction).
    pub fn toro_1() -> Self {
        ShockTube {
            id: "toro_1",
            title: "Toro's test 1 (sonic rarefaction), density at t = 0.2",
            file: "toro_1_shock_tube_1d.ron",
            exact: ExactRiemann::new(state(1.0, 0.75, 1.0), state(0.125, 0.0, 0.1), 1.4),
            x0: 0.3,
            t: 0.2,
            window: (0.0, 1.0),
            quiet_end: Some((1.0, 0.125)),
        }
    }

    /// Toro (2009) §4.3.3 test 2, the "123 problem": two rarefactions and a near-vacuum.
    pub fn double_rarefaction() -> Self {
        ShockTube {
            id: "double_rarefaction",
            title: "Double rarefaction (Toro's test 2), density at t = 0.15",
            file: "double_rarefaction_1d.ron",
            exact: ExactRiemann::new(state(1.0, -2.0, 0.4), state(1.0, 2.0, 0.4), 1.4),
            x0: 0.5,
            t: 0.15,
            window: (0.0, 1.0),
            quiet_end: None,
        }
    }

    /// Density of the star region between the two waves on the left.
    pub fn star_density_left(&self) -> f64 {
        let e = &self.exact;
        let r = e.p_star / e.left.p;
        if e.p_star > e.left.p {
            let g = (e.gamma - 1.0) / (e.gamma + 1.0);
            e.left.rho * (r + g) / (g * r + 1.0)
        } else {
            e.left.rho * r.powf(1.0 / e.gamma)
        }
    }

    /// What a finished run of this tube measures.
    pub fn measure(&self, st: &SphState<1>) -> TubeMeasures {
        let p = &st.particles;
        let mut pts: Vec<[f64; 4]> = (0..p.len())
            .filter(|&i| p.kind[i].is_fluid())
            .map(|i| {
                [
                    p.pos[i][0] as f64,
                    p.rho[i] as f64,
                    p.vel[i][0] as f64,
                    p.pressure[i] as f64,
                ]
            })
            .collect();
        pts.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let (lo, hi) = self.window;
        let inside: Vec<&[f64; 4]> = pts.iter().filter(|q| (lo..=hi).contains(&q[0])).collect();
        let n = inside.len().max(1) as f64;
        let mut l1 = [0.0; 3];
        for q in &inside {
            let ex = self.exact.sample((q[0] - self.x0) / self.t);
            l1[0] += (q[1] - ex.rho).abs() / n;
            l1[1] += (q[2] - ex.u).abs() / n;
            l1[2] += (q[3] - ex.p).abs() / n;
        }
        // Mean pressure over 2..6 % of the tube either side of the contact (clear of its smearing
        // at every spacing used, inside the star region: it spans 0.06–0.17 either side).
        let xc = self.x0 + self.exact.u_star * self.t;
        let mean_p = |a: f64, b: f64| {
            let v: Vec<f64> = pts.iter().filter(|q| q[0] > a && q[0] < b).map(|q| q[3]).collect();
            v.iter().sum::<f64>() / v.len().max(1) as f64
        };
        let (p_left, p_right) = (mean_p(xc - 0.06, xc - 0.02), mean_p(xc + 0.02, xc + 0.06));
        let end_excess = self.quiet_end.map(|(x_end, rho)| {
            pts.iter()
                .filter(|q| (q[0] - x_end).abs() < 0.03)
                .map(|q| q[1] / rho - 1.0)
                .fold(0.0f64, |m, d| if d.abs() > m.abs() { d } else { m })
        });
        let energy: f64 = crate::sim::probes::energy(p, &st.scheme).iter().sum();
        let e0 = st.initial_energy.unwrap_or(energy);
        TubeMeasures {
            particles: inside.len(),
            l1,
            contact_jump: (p_left - p_right).abs() / self.exact.p_star,
            end_excess,
            min_density: pts.iter().map(|q| q[1]).fold(f64::INFINITY, f64::min),
            energy_drift: (energy - e0) / e0.abs().max(1e-30),
            profile: pts.iter().map(|q| (q[0], q[1])).collect(),
        }
    }
}

/// The figures of one run.
#[derive(Clone, Debug)]
pub struct TubeMeasures {
    /// Fluid particles inside the window.
    pub particles: usize,
    /// Mean |error| of ρ, u, p per particle inside the window.
    pub l1: [f64; 3],
    /// |p_L − p_R|/p* across the contact.
    pub contact_jump: f64,
    /// Largest relative density change within 0.03 of the quiet end.
    pub end_excess: Option<f64>,
    pub min_density: f64,
    /// (E(t) − E(0))/E(0) of the closed tube.
    pub energy_drift: f64,
    /// (x, ρ) of every fluid particle, sorted by x.
    pub profile: Vec<(f64, f64)>,
}

/// The smallest order a shock-capturing scheme's L1 must show: a contact discontinuity converges
/// at p/(p+1) for a scheme of order p (Banks, Aslam & Rider 2008, J. Comput. Phys. 227, 6985),
/// 1/2 for first order; 0.6 asks for better than a first-order scheme's contact (issue 14).
pub const MIN_ORDER: f64 = 0.6;

/// Runs `tube` at the setup's spacing and, unless a study fixes the spacing, at 1/2 (quick) or
/// 1/2 and 1/4 (full) of it.
pub(super) fn shock_tube(setup: &Setup, tube: ShockTube) -> Result<CaseResult, String> {
    let base = scene(setup, tube.file, &[])?;
    let dx = base.particle_spacing;
    let study_fixes_dx = setup.overrides.iter().any(|o| o.starts_with("particle_spacing"));
    let refinements = if study_fixes_dx { 0 } else if setup.quick { 1 } else { 2 };
    let mut runs = Vec::new();
    let mut first_wall = 0.0;
    let mut first_steps = 0;
    let mut first_net = NetCount::default();
    for k in 0..=refinements {
        let mut s = base.clone();
        let dx_k = dx / f64::from(1u32 << k);
        s.particle_spacing = dx_k;
        let (app, wall) = run(s, None)?;
        if k == 0 {
            first_wall = wall;
            first_steps = steps(&app);
            first_net = net(&app);
        }
        runs.push((dx_k, tube.measure(app.world().resource::<SphState<1>>())));
    }
    let (_, coarse) = &runs[0];
    let (_, finest) = runs.last().expect("one run at least");
    let exact_curve: Vec<(f64, f64)> = (0..=800)
        .map(|k| {
            let x = tube.window.0 + (tube.window.1 - tube.window.0) * k as f64 / 800.0;
            (x, tube.exact.sample((x - tube.x0) / tube.t).rho)
        })
        .collect();
    let mut metrics = vec![Metric::reported(
        "L1(ρ), mean |ρ − ρ_exact| per particle over the compared range".into(),
        coarse.l1[0],
        "",
        "the case's own spacing; what is asserted is how it falls with refinement",
    )];
    metrics.push(Metric::reported("L1(u)".into(), coarse.l1[1], "", "same range"));
    metrics.push(Metric::reported("L1(p)".into(), coarse.l1[2], "", "same range"));
    for w in runs.windows(2) {
        let ((dx_a, a), (dx_b, b)) = (&w[0], &w[1]);
        metrics.push(Metric {
            name: format!(
                "L1(ρ) ratio dx = {:.3e} → {:.3e} (order {:.2})",
                dx_a,
                dx_b,
                (a.l1[0] / b.l1[0]).log2()
            ),
            value: b.l1[0] / a.l1[0],
            tolerance: 0.5f64.powf(MIN_ORDER),
            unit: "",
            reason: "halving dx must cut L1 by 2^−0.6 = 0.66 at least: order ≥ 0.6, above the ½ a first-order scheme's contact allows (Banks, Aslam & Rider 2008)",
        });
    }
    metrics.push(Metric {
        name: format!("pressure jump across the contact at dx = {:.3e}, |p_L − p_R|/p*", runs.last().unwrap().0),
        value: finest.contact_jump,
        tolerance: 0.01,
        unit: "",
        reason: "pressure is continuous across a contact; 1 % is issue 14's bound at the finest spacing",
    });
    if let Some(excess) = coarse.end_excess {
        metrics.push(Metric {
            name: "density change within 0.03 of the closed end no wave reaches".into(),
            value: excess,
            tolerance: 0.05,
            unit: "",
            reason: "the gas there is undisturbed at t (exact change 0); 5 % is issue 14's bound for a wall's mirrored state",
        });
    }
    metrics.push(Metric {
        name: "total energy drift of the closed tube".into(),
        value: runs.iter().map(|(_, m)| m.energy_drift.abs()).fold(0.0, f64::max),
        tolerance: 0.005,
        unit: "",
        reason: "a closed tube conserves Σ m(½v² + e); 0.5 % is issue 14's bound (the scheme's pair terms conserve it exactly, so what is left is round-off and the walls)",
    });
    Ok(CaseResult {
        id: tube.id,
        title: tube.title.into(),
        reference: format!(
            "exact Riemann solution (src/reference/exact_riemann.rs; p* = {:.5}, u* = {:.5}; Toro 2009 ch. 4)",
            tube.exact.p_star, tube.exact.u_star
        ),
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
                label: format!("Sluice, {} particles", finest.profile.len()),
                points: finest.profile.clone(),
                markers: true,
                panel: String::new(),
            },
        ],
        metrics,
        particles: coarse.profile.len(),
        dx,
        wall_s: first_wall,
        steps: first_steps,
        net: first_net,
    })
}
