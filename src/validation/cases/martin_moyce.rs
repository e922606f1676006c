//! Case 1: the surge front of a dam break against Martin & Moyce (1952).

use super::*;
use crate::reference::martin_moyce::{FrontErrors, relative_errors, summarise, surge_front_table};
use crate::scene::{Effect, MotionSpec, ObstacleSpec, ShapeSpec};
use crate::sim::probes::scaled_series;

/// Martin & Moyce's Table 2 and Koshizuka & Oka (1996)'s MPS simulation of the same n² = 2
/// column, each with its source lines.
const TABLE_FILE: &str = "tests/data/mm1952_surge_front.csv";
const MPS_FILE: &str = "tests/data/ko1996_mps_surge_front.csv";

/// (T, Z) points of a surge front.
type Front = Vec<(f64, f64)>;

/// Compared and plotted up to this T = t·√(2g/a).
const T_END: f64 = 2.6;

/// Lift speed of the gate in the comparison run, in units of √(g·a): 1.5 m/s at Martin & Moyce's
/// a = 2.25 in, a brisk pull by hand.
const GATE_SPEED: f64 = 2.0;

/// The same scene with a plate at the column's face, as thick as the scene's walls and higher
/// than the column, lifted at `GATE_SPEED`·√(g·a) from t = 0: what a finite-time gate does to
/// the front.
fn with_lifting_gate(mut s: SceneSpec, a: f64) -> SceneSpec {
    let thickness = crate::scene::build::derived_numbers(&s).wall_layers as f64 * s.particle_spacing;
    if !s.effects.contains(&Effect::ObstacleMotion) {
        s.effects.push(Effect::ObstacleMotion);
    }
    s.obstacles.push(ObstacleSpec {
        name: "gate".into(),
        shape: ShapeSpec::Box {
            min: vec![a, 0.0],
            max: vec![a + thickness, 2.4 * a],
        },
        motion: MotionSpec::Velocity(vec![0.0, GATE_SPEED * (9.81 * a).sqrt()]),
    });
    s
}

/// Surge front of Martin & Moyce's n² = 2 column (a = 1 m) against their Table 2.
pub(super) fn martin_moyce(setup: &Setup) -> Result<CaseResult, String> {
    let (quick, root) = (setup.quick, setup.root);
    let dx = if quick { 0.025 } else { 0.0125 };
    let s = scene(
        setup,
        "bench/dambreak_val2d.ron",
        &[format!("particle_spacing={dx}")],
    )?;
    let dx = s.particle_spacing;
    let a = 1.0f64;
    let t_scale = (2.0 * 9.81 / a).sqrt();
    // The table lags the released column; a gate lifted in finite time is the usual suspect, so
    // the report runs one and shows which way it moves the front (ahead: water jets under it).
    // A study (scene overrides) measures only the released column's error, so it skips this.
    let gated = setup
        .overrides
        .is_empty()
        .then(|| with_lifting_gate(s.clone(), a));
    // The scene's front probe as (T, Z); the app for its particle and step counts.
    let front = |scene: SceneSpec| -> Result<(Front, App, f64), String> {
        let (mut app, wall) = run(scene, Some(T_END / t_scale))?;
        let series =
            scaled_series(app.world_mut(), "front", t_scale, 1.0 / a).ok_or("no front probe")?;
        Ok((series, app, wall))
    };
    let (sim, app, wall) = front(s)?;
    let sim_gated = gated.map(front).transpose()?.map(|(series, ..)| series);
    let read = |file: &str| -> Result<Front, String> {
        let text = std::fs::read_to_string(root.join(file)).map_err(|e| format!("{file}: {e}"))?;
        Ok(surge_front_table(&text))
    };
    let table = read(TABLE_FILE)?;
    // Koshizuka & Oka's MPS run of the same column, released at once as here: an independent
    // method for the flow this scene models, so it separates scheme error from the experiment's
    // start.
    let mps = read(MPS_FILE)?;
    let mps_summary = summarise(&relative_errors(&sim, &mps, 2.5));
    let errors = relative_errors(&sim, &table, 2.5);
    let FrontErrors {
        lag,
        rms,
        worst,
        late: late_error,
    } = summarise(&errors);
    // Front speed once the start no longer matters: least-squares dZ/dT over 1.4 ≤ T ≤ 2.5 of
    // the table's points and of the simulation at the same times.
    let late: Vec<(f64, f64, f64)> = super::series::at_reference_times(&sim, &table, 1.4..=2.5);
    let slope = super::series::least_squares_slope;
    let speed_sim = slope(&late.iter().map(|p| (p.0, p.1)).collect::<Vec<_>>());
    let speed_exp = slope(&late.iter().map(|p| (p.0, p.2)).collect::<Vec<_>>());
    Ok(CaseResult {
        id: "martin_moyce",
        title: "Dam break surge front, Martin & Moyce (1952), n² = 2".into(),
        reference: format!(
            "Martin & Moyce (1952) Table 2 ({TABLE_FILE}); Koshizuka & Oka (1996), MPS of the same release ({MPS_FILE})"
        ),
        x_label: "T = t·√(2g/a)".into(),
        y_label: "Z = x/a".into(),
        curves: [
            Curve::simulated(format!("Sluice, a/dx = {:.0}", a / dx), sim),
            Curve::reference("Martin & Moyce (1952)", table),
            Curve::reference("Koshizuka & Oka (1996), MPS, instantaneous release", mps),
        ]
        .into_iter()
        .chain(sim_gated.map(|g| {
            Curve::simulated(
                format!("Sluice, gate lifted at {GATE_SPEED}·√(ga) from t = 0"),
                g,
            )
        }))
        .map(|mut c| {
            c.points.retain(|p| p.0 <= T_END);
            c
        })
        .collect(),
        metrics: vec![
            Metric::reported(
                "RMS relative Z error against the 1952 table, T ≤ 2.5".into(),
                rms,
                "",
                "a known offset, reported and not asserted: from T = 0.84 on the table's marks come ~0.27 later in T than this release and than Koshizuka & Oka's MPS of the same release (asserted below, within 1.5 % RMS); a gate lifted in finite time moves the front further ahead, not back (the gate curve), so the offset is in how the experiment started, which the paper does not record",
            ),
            Metric::reported(
                "largest relative Z error against the table, T ≤ 2.5".into(),
                worst,
                "",
                "the same offset at its largest (the front leads the table by 11–20 % from T = 0.84)",
            ),
            Metric::reported(
                "largest relative Z error against the table, 2 ≤ T ≤ 2.5".into(),
                late_error,
                "",
                "the offset late in the run, when the front's speed matches the table's (the speed metric below)",
            ),
            Metric {
                name: format!(
                    "front speed dZ/dT, 1.4 ≤ T ≤ 2.5, relative error (table {speed_exp:.3})"
                ),
                value: speed_sim / speed_exp - 1.0,
                tolerance: 0.08,
                unit: "",
                reason: "past T = 1.4 the speed no longer depends on how the flow started; the table's marks are 1/4 in apart (±4 % on a slope over ΔZ ≈ 1.3) and the thin tip is a few particles thick",
            },
            Metric {
                name: "largest lag behind the table".into(),
                value: lag.max(0.0),
                tolerance: 0.03,
                unit: "",
                reason: "the released column meets the table's first mark (T = 0.41) and leads it after; a lag would mean numerical drag at the floor (mark spacing ±2 %)",
            },
            Metric {
                name: "RMS relative Z difference from K&O's MPS (instantaneous release), T ≤ 2.5"
                    .into(),
                value: mps_summary.rms,
                tolerance: 0.03,
                unit: "",
                reason: "the same release by an incompressible particle method: the digitised curve is good to ±0.02 in Z (±1.5 %) and the front's thin tip, a few particles thick in either method, moves it by about as much",
            },
            Metric {
                name: "largest relative Z difference from K&O's MPS, T ≤ 2.5".into(),
                value: mps_summary.worst,
                tolerance: 0.05,
                unit: "",
                reason: "single points carry the digitisation (±1.5 %) and tip-resolution (±2 %) errors together, and near T = 0 a 0.02 error in Z is 2 %",
            },
            Metric {
                name: "largest relative Z difference from K&O's MPS, 2 ≤ T ≤ 2.5".into(),
                value: mps_summary.late,
                tolerance: 0.035,
                unit: "",
                reason: "late points carry the digitisation (±1.5 %) and tip-resolution (±2 %) errors without the start's: at Z ≈ 3 a 0.02 error in Z is under 1 %",
            },
        ],
        particles: particles(&app),
        dx,
        wall_s: wall,
        steps: steps(&app),
        net: net(&app),
    })
}
