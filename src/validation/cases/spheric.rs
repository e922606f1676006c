//! Case 4: SPHERIC Test 2 (Kleefsman et al. 2005), the 3D dam break against a box: water heights
//! H1–H4 and box pressures P1, P3, P5, P7 (all eight are in the scene's live plots).

use super::series::*;
use super::*;
use crate::core::wall_force::LoadPart;
use crate::sim::probes::scaled_series;

/// (probe, column in assets/reference/spheric_test2.csv, panel title).
const GAUGES: [(&str, usize, &str); 4] = [
    ("H1", 9, "H1, x = 0.496 m"),
    ("H2", 10, "H2, x = 0.992 m"),
    ("H3", 11, "H3, x = 1.488 m"),
    ("H4", 12, "H4, x = 2.638 m (in the column)"),
];
const SENSORS: [(&str, usize, &str); 4] = [
    ("P1", 1, "P1, box front, z = 0.021 m"),
    ("P3", 3, "P3, box front, z = 0.101 m"),
    ("P5", 5, "P5, box top, x = 0.8035 m"),
    ("P7", 7, "P7, box top, x = 0.7235 m"),
];

/// Wall loads beside the point probes: (probe, sensor centre, face normal into the water).
const LOADS: [(&str, [f64; 3], [f64; 3]); 2] = [
    ("P1_load", [0.8245, 0.471, 0.021], [1.0, 0.0, 0.0]),
    ("P5_load", [0.8035, 0.471, 0.161], [0.0, 0.0, 1.0]),
];

pub(super) fn spheric(setup: &Setup) -> Result<CaseResult, String> {
    let dx = if setup.quick { 0.05 } else { 0.03 };
    let mut s = scene(
        setup,
        "spheric_test2_3d.ron",
        &[format!("particle_spacing={dx}")],
    )?;
    // What the box feels at P1 (front face) and P5 (top): its pressure force per face area.
    for (name, at, normal) in LOADS {
        s.probes.push(wall_load_probe(
            name.into(),
            at.to_vec(),
            normal.to_vec(),
            LoadPart::Total,
        ));
    }
    let dx = s.particle_spacing;
    let h = 0.55f64;
    let t_scale = (9.81 / h).sqrt();
    let p_scale = 1.0 / (1000.0 * 9.81 * h);
    let (mut app, wall) = run(s, Some(2.0))?;
    let file = setup.root.join("assets/reference/spheric_test2.csv");
    let scaled = |v: Vec<(f64, f64)>, k: f64| -> Vec<(f64, f64)> {
        v.into_iter().map(|(t, y)| (t * t_scale, y * k)).collect()
    };
    let label = format!("Sluice, H/dx = {:.0}", h / dx);
    let (mut curves, mut metrics) = (vec![], vec![]);
    for (probe, column, title) in GAUGES {
        let sim = scaled_series(app.world_mut(), probe, t_scale, 1.0 / h)
            .ok_or(format!("no {probe} probe"))?;
        let end = 2.0 * t_scale;
        let exp: Vec<(f64, f64)> = scaled(reference_series(&file, column)?, 1.0 / h)
            .into_iter()
            .filter(|p| p.0 <= end)
            .collect();
        metrics.push(Metric {
            name: format!("{title}: RMS h/H difference, 0 ≤ t ≤ 2 s"),
            value: rms_difference(&sim, &exp, 0.0..=end),
            tolerance: 0.1,
            unit: "",
            reason: "the collapse and the wave over the box; at H/dx ≈ 11–18 a thin sheet is one particle thick, which the gauge reads as dx/H ≈ 0.05–0.09",
        });
        curves.push(Curve::simulated(&label, sim).in_panel(title));
        curves.push(Curve::reference("Kleefsman et al. (2005)", exp).in_panel(title));
    }
    for (probe, column, title) in SENSORS {
        let sim = scaled_series(app.world_mut(), probe, t_scale, p_scale)
            .ok_or(format!("no {probe} probe"))?;
        let exp: Vec<(f64, f64)> = scaled(reference_series(&file, column)?, p_scale)
            .into_iter()
            .filter(|p| p.0 <= 2.0 * t_scale)
            .collect();
        if probe == "P1" {
            metrics.push(Metric {
                name: "P1 impact time error (first p/(ρgH) > 0.3), in T".into(),
                value: first_above(&sim, 0.3) - first_above(&exp, 0.3),
                tolerance: 0.2,
                unit: "",
                reason: "the front reaches the box at T ≈ 1.7; the experiment's gate opens in finite time (~0.1 in T) and a coarse front lags by up to 0.1",
            });
            metrics.push(Metric {
                name: "P1 mean p/(ρgH) difference, 1 ≤ t ≤ 1.5 s".into(),
                value: mean_difference(&sim, &exp, 1.0 * t_scale..=1.5 * t_scale),
                tolerance: 0.1,
                unit: "",
                reason: "the quasi-steady load of the flow held up by the box; 0.1 ρgH is the hydrostatic pressure of 5.5 cm of water",
            });
        }
        if probe == "P5" {
            metrics.push(Metric {
                name: "P5 (box top) mean p/(ρgH) difference, 2 ≤ T ≤ 5".into(),
                value: mean_difference(&sim, &exp, 2.0..=5.0),
                tolerance: 0.1,
                unit: "",
                reason: "after the wave passes over the box the real flow separates from its top and lets air in: the sensor reads about 0; a single-phase liquid that may go into tension reads −0.5 to −3.5 there (issue 13); 0.1 ρgH as for P1",
            });
        }
        // Noise per sensor in the quasi-steady window, beside the experiment's own over the same
        // window and filter: like with like (issue 13, "pressure you can read").
        let window = 1.0 * t_scale..=1.5 * t_scale;
        metrics.push(Metric::reported(
            format!("{probe}: noise, RMS of p/(ρgH) about its ΔT = 0.2 mean, 1 ≤ t ≤ 1.5 s"),
            high_frequency_rms(&sim, window.clone(), 0.2),
            "",
            "the probe's own scatter about its load, sampled at 500 Hz (the scene's probe_interval 0.002 s); compare with the experiment's figure in the next row",
        ));
        metrics.push(Metric::reported(
            format!("{probe}: the experiment's noise, same window and filter"),
            high_frequency_rms(&exp, window, 0.2),
            "",
            "Kleefsman et al.'s sensor through the same ΔT = 0.2 filter: the scatter a measured load has",
        ));
        curves.push(Curve::simulated(&label, sim).in_panel(title));
        curves.push(Curve::reference("Kleefsman et al. (2005)", exp).in_panel(title));
    }
    for (probe, window, column) in [
        ("P1_load", 1.0 * t_scale..=1.5 * t_scale, 1),
        ("P5_load", 2.0..=5.0, 5),
    ] {
        let load = scaled_series(app.world_mut(), probe, t_scale, p_scale)
            .ok_or(format!("no {probe} probe"))?;
        let exp = scaled(reference_series(&file, column)?, p_scale);
        let (lo, hi) = (*window.start(), *window.end());
        metrics.push(Metric::reported(
            format!("{probe}: wall load, mean p/(ρgH) difference, {:.2} ≤ T ≤ {:.2}", lo, hi),
            mean_difference(&load, &exp, window),
            "",
            "what a flush transducer reads: the box particles' pressure force on the water per face area (one spacing square), where the metric above interpolates the fluid's pressure at the face",
        ));
    }
    Ok(CaseResult {
        id: "spheric",
        title: "SPHERIC Test 2: 3D dam break against a box (Kleefsman et al. 2005)".into(),
        reference: "Kleefsman et al. (2005) / SPHERIC Test 2 measurements (assets/reference/spheric_test2.csv; H1/H3 columns reordered per SOURCE.txt)".into(),
        x_label: "T = t·√(g/H), H = 0.55 m".into(),
        y_label: "h/H, p/(ρgH)".into(),
        curves,
        metrics,
        particles: particles(&app),
        dx,
        wall_s: wall,
        steps: steps(&app),
        net: net(&app),
    })
}
