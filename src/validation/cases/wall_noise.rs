//! Classic WCSPH against Riemann-SPH on the seed's obstacle dam break: the high-frequency noise of
//! the wall pressure, at the same resolution. The seed's claim that the Riemann solver removes
//! classic SPH's pressure oscillations at walls, as a measured number.

use super::series::*;
use super::*;
use crate::sim::probes::scaled_series;

/// The two runs' impact window, T = t·√(g/H) (the water reaches the obstacle at T ≈ 1.5).
const WINDOW: std::ops::RangeInclusive<f64> = 1.5..=5.0;
/// The averaging width that separates noise from load (ΔT = 0.2, ~40 ms at H = 0.4 m).
const WIDTH: f64 = 0.2;

pub(super) fn wall_noise(setup: &Setup) -> Result<CaseResult, String> {
    let dx = if setup.quick { 0.01 } else { 0.004 };
    let h = 0.4f64;
    let t_scale = (9.81 / h).sqrt();
    let p_scale = 1.0 / (1000.0 * 9.81 * h);
    let mut curves = vec![];
    let mut noise = vec![];
    let mut stopped: Vec<String> = vec![];
    let (mut wall_s, mut particles_n, mut steps_n) = (0.0, 0, 0);
    let mut net_n = NetCount::default();
    // Classic gets the density filter it needs here (see validation::seed::VARIANTS); the
    // paper's scheme runs as its scene does, without one.
    for (scheme, label, extra) in [
        (
            "\"Riemann\"",
            "Riemann (the paper's scheme: full dissipation, C_RL)",
            None,
        ),
        (
            "{\"Classic\":{\"alpha\":0.02}}",
            "Classic, α = 0.02, density filter",
            Some(crate::validation::seed::CLASSIC_FILTER),
        ),
    ] {
        let mut own = vec![format!("particle_spacing={dx}"), format!("scheme={scheme}")];
        own.extend(extra.map(String::from));
        let s = scene(setup, "dam_break_obstacle_2d.ron", &own)?;
        // A run its guard stops is compared over the part it ran (classic SPH blows up at the
        // far wall at H/dx = 100 when the run-up falls back), and the title says so.
        let (mut app, wall, failed) = run_to_the_end_or_failure(s, Some(5.0 / t_scale));
        let sim = scaled_series(app.world_mut(), "obstacle_face", t_scale, p_scale)
            .ok_or("no obstacle_face probe")?;
        if failed.is_some() {
            let t = sim.last().map(|p| p.0).unwrap_or(0.0);
            stopped.push(format!("{label} stopped by its guard at T = {t:.2}"));
        }
        let end = sim.last().map(|p| p.0).unwrap_or(0.0).min(*WINDOW.end());
        noise.push(high_frequency_rms(&sim, *WINDOW.start()..=end, WIDTH));
        curves.push(Curve::simulated(label, sim));
        wall_s += wall;
        particles_n = particles(&app);
        steps_n += steps(&app);
        net_n += net(&app);
    }
    let [riemann, classic] = [noise[0], noise[1]];
    Ok(CaseResult {
        id: "wall_noise",
        title: format!(
            "Obstacle-face pressure, obstacle dam break, H/dx = {:.0}: noise {riemann:.3} (Riemann) vs {classic:.3} (Classic){}",
            h / dx,
            if stopped.is_empty() {
                String::new()
            } else {
                format!(" ({})", stopped.join("; "))
            }
        ),
        reference: "the two schemes against each other at the same resolution; noise = RMS of p/(ρgH) minus its ΔT = 0.2 moving average, 1.5 ≤ T ≤ 5".into(),
        x_label: "T = t·√(g/H)".into(),
        y_label: "p/(ρgH)".into(),
        curves,
        metrics: vec![
            Metric {
                name: "Riemann noise / Classic noise".into(),
                value: riemann / classic,
                tolerance: 0.8,
                unit: "",
                reason: "the seed's claim: the Riemann solver's dissipation damps the acoustic oscillations classic SPH leaves at walls; held to at least 20 % quieter",
            },
            Metric {
                name: "Riemann noise, RMS p/(ρgH)".into(),
                value: riemann,
                tolerance: 0.3,
                unit: "",
                reason: "below the impact load's half-amplitude (the face sees ~0.6 ρgH)",
            },
        ],
        particles: particles_n,
        dx,
        wall_s,
        steps: steps_n,
        net: net_n,
    })
}
