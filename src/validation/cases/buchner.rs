//! Case 2: far-wall pressure of the Zhang et al. (2017) dam break against Buchner (2002).

use super::series::*;
use super::*;
use crate::core::wall_force::LoadPart;
use crate::sim::probes::scaled_series;

/// The experiment's sensor centre on the far wall [m] (Buchner 2002, 160 mm;
/// ../shared/validation/buchner_2002_2d_dambreak/SOURCE.txt).
const SENSOR_Z: f64 = 0.16;
/// The scene's own far-wall probe (0.2H) and the one this case adds at the sensor's height.
const FAR_WALL_PROBE: &str = "far_wall_0.2H";
const SENSOR_PROBE: &str = "far_wall_sensor_height";
/// Wall loads at the two heights: (probe, z [m]).
const LOAD_PROBES: [(&str, f64); 2] = [
    ("far_wall_load_0.2H", 0.12),
    ("far_wall_load_sensor_height", SENSOR_Z),
];

/// Far-wall pressure at z = 0.2H of the Zhang et al. (2017) dam break against Buchner (2002).
pub(super) fn buchner(setup: &Setup) -> Result<CaseResult, String> {
    let (quick, root) = (setup.quick, setup.root);
    let dx = if quick { 0.015 } else { 0.006 };
    let mut s = scene(
        setup,
        "dam_break_2d.ron",
        &[format!("particle_spacing={dx}")],
    )?;
    let dx = s.particle_spacing;
    let h = 0.6f64;
    // The experiment's sensor centre is at z = 160 mm = 0.267H, not at the 0.2H the SPH papers
    // (and the scene's own probe) use: sample there too, on the same wall, to compare like
    // with like.
    let wall_x = s
        .probes
        .iter()
        .find_map(|p| match p {
            crate::scene::ProbeSpec::Pressure { name, at, .. } if name == FAR_WALL_PROBE => {
                Some(at[0])
            }
            _ => None,
        })
        .ok_or("no far_wall_0.2H probe in the scene")?;
    s.probes.push(crate::scene::ProbeSpec::Pressure {
        name: SENSOR_PROBE.into(),
        at: vec![wall_x, SENSOR_Z],
        reference: None,
    });
    // What the wall feels at both heights: its pressure force per face area (issue 13 item 4).
    for (name, z) in LOAD_PROBES {
        s.probes.push(wall_load_probe(
            name.into(),
            vec![wall_x, z],
            vec![-1.0, 0.0],
            LoadPart::Total,
        ));
    }
    let t_scale = (9.81 / h).sqrt();
    let p_scale = 1.0 / (1000.0 * 9.81 * h);
    let (mut app, wall) = run(s, Some(7.0 / t_scale))?;
    let sim = scaled_series(app.world_mut(), FAR_WALL_PROBE, t_scale, p_scale)
        .ok_or("no far_wall_0.2H probe")?;
    let exp = reference_series(&root.join("assets/reference/buchner2002_far_wall.csv"), 1)?;
    // Arrival: first time p/(ρgH) exceeds 0.2.
    let (ta_sim, ta_exp) = (first_above(&sim, 0.2), first_above(&exp, 0.2));
    // RMS difference over the first impact and run-up, of the load: the simulated signal averaged
    // over ΔT = 0.2 (50 ms), which removes the acoustic ringing (reported on its own below).
    let rms = rms_difference(&moving_average(&sim, 0.2), &exp, 2.5..=6.0);
    let noise = high_frequency_rms(&sim, 2.5..=6.0, 0.2);
    let mean_load = mean_difference(&sim, &exp, 3.0..=5.5);
    let at_sensor = scaled_series(app.world_mut(), SENSOR_PROBE, t_scale, p_scale)
        .ok_or("no sensor-height probe")?;
    let sensor_rms = rms_difference(&moving_average(&at_sensor, 0.2), &exp, 2.5..=6.0);
    let sensor_mean = mean_difference(&at_sensor, &exp, 3.0..=5.5);
    let mut load_rows = vec![];
    for ((name, _), label) in LOAD_PROBES.iter().zip(["z = 0.2H", "z = 0.267H"]) {
        let load =
            scaled_series(app.world_mut(), name, t_scale, p_scale).ok_or("no wall load probe")?;
        load_rows.push(Metric::reported(
            format!("wall load at {label}: RMS of load difference, 2.5 ≤ T ≤ 6"),
            rms_difference(&moving_average(&load, 0.2), &exp, 2.5..=6.0),
            "",
            "the wall particles' pressure force on the water per face area (one spacing), where the rows above interpolate the fluid's pressure at the face",
        ));
        load_rows.push(Metric::reported(
            format!("wall load at {label}: mean p/(ρgH) difference, 3 ≤ T ≤ 5.5"),
            mean_difference(&load, &exp, 3.0..=5.5),
            "",
            "as above",
        ));
    }
    Ok(CaseResult {
        id: "buchner",
        title: "Far-wall pressure at z = 0.2H, 2D dam break (H = 0.6 m)".into(),
        reference: "Buchner (2002), digitised by PySPH (assets/reference/buchner2002_far_wall.csv)"
            .into(),
        x_label: "T = t·√(g/H)".into(),
        y_label: "p/(ρgH)".into(),
        curves: vec![
            Curve::simulated(format!("Sluice, H/dx = {:.0}", h / dx), sim),
            Curve::reference("Buchner (2002)", exp),
        ],
        metrics: vec![
            Metric {
                name: "arrival time error (first p/(ρgH) > 0.2)".into(),
                value: ta_sim - ta_exp,
                tolerance: 0.2,
                unit: "",
                reason: "the digitised rise itself spans ~0.1 in T, and a coarse front is a few particles thick and lags by ~0.1; the other differences would make the simulation early, not late (the experiment's sensor sits higher, 0.267H against 0.2H, and its gate lifts in finite time), so lateness beyond 0.2 means the run-up of the front's tip builds pressure too slowly (measured at H/dx = 40: the front reaches the wall at T = 2.39 and the pressure at 0.2H passes 0.2 at T = 2.68 with the pressure floor, 2.56 without)",
            },
            Metric {
                name: "RMS of load difference (sim averaged over ΔT = 0.2), 2.5 ≤ T ≤ 6".into(),
                value: rms,
                tolerance: if quick { 0.25 } else { 0.2 },
                unit: "",
                reason: "the sensor is at 0.267H in the experiment, 0.2H here (as in the SPH literature); the impact's rise to 0.7 ρgH takes ~0.2 in T, so a shift of 0.1 costs ~0.15, and at H/dx = 40 the front arrives ~0.1 later than at 100",
            },
            Metric {
                name: "pressure noise: RMS of p/(ρgH) minus its ΔT = 0.2 average, 2.5 ≤ T ≤ 6"
                    .into(),
                value: noise,
                tolerance: 0.25,
                unit: "",
                reason: "acoustic ringing of weakly compressible water (c0 = 10 U): the experiment's own scatter about its load is ~0.05; held below the load's half-amplitude so that a noisier change fails",
            },
            Metric {
                name: "mean p/(ρgH) difference, 3 ≤ T ≤ 5.5".into(),
                value: mean_load,
                tolerance: 0.1,
                unit: "",
                reason: "the quasi-static run-up load: hydrostatics of the water against the wall, insensitive to the impact's timing",
            },
            Metric::reported(
                "at the experiment's sensor height z = 0.267H: RMS of load difference, 2.5 ≤ T ≤ 6"
                    .into(),
                sensor_rms,
                "",
                "like with like: the experiment's sensor centre is at 160 mm (SOURCE.txt), 0.067H above the probe the SPH papers use",
            ),
            Metric::reported(
                "at z = 0.267H: mean p/(ρgH) difference, 3 ≤ T ≤ 5.5".into(),
                sensor_mean,
                "",
                "as above; hydrostatics alone would put it 0.067 below the 0.2H figure",
            ),
        ]
        .into_iter()
        .chain(load_rows)
        .collect(),
        particles: particles(&app),
        dx,
        wall_s: wall,
        steps: steps(&app),
        net: net(&app),
    })
}
