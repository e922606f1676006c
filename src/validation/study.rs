//! `sluice study`: the cross product of scene variations for one validation case, each run's
//! error metric against its wall time, the Pareto front of that trade-off, and the observed
//! convergence order of every resolution series.

pub use super::study_points::{BUNDLE_KEY, cross_product, split_values};
use super::study_points::{PointResult, StudySpec, load_points, run_point};
use crate::output::files::write_atomic;
use plotters::prelude::*;
use std::fmt::Write;
use std::path::Path;

/// One run of the study.
#[derive(Clone, Debug)]
pub struct Run {
    /// The `key=value` overrides of this run.
    pub settings: Vec<String>,
    pub error: f64,
    pub wall_s: f64,
    pub particles: usize,
    pub steps: u64,
    pub dx: f64,
    pub pareto: bool,
    /// Why the run stopped, when it failed (its error is then infinite).
    pub failure: Option<String>,
}

impl Run {
    /// The run's settings other than the resolution: runs with the same key form one series.
    pub fn series_key(&self) -> String {
        let key: Vec<&str> = self
            .settings
            .iter()
            .filter(|s| !s.starts_with("particle_spacing="))
            .map(|s| s.as_str())
            .collect();
        key.join(" ")
    }
}

impl From<PointResult> for Run {
    fn from(p: PointResult) -> Self {
        Run {
            settings: p.settings,
            error: p.error.unwrap_or(f64::INFINITY),
            wall_s: p.wall_s.unwrap_or(f64::NAN),
            particles: p.particles,
            steps: p.steps,
            dx: p.dx.unwrap_or(f64::NAN),
            pareto: false,
            failure: p.failure,
        }
    }
}

/// Marks the runs no other run beats in both error and wall time.
fn mark_pareto(runs: &mut [Run]) {
    let snapshot: Vec<(f64, f64)> = runs.iter().map(|r| (r.wall_s, r.error.abs())).collect();
    for (k, r) in runs.iter_mut().enumerate() {
        let (w, e) = snapshot[k];
        r.pareto = e.is_finite()
            && !snapshot
                .iter()
                .enumerate()
                .any(|(j, &(w2, e2))| j != k && w2 <= w && e2 <= e && (w2 < w || e2 < e));
    }
}

/// Least-squares slope of log|error| against log dx over runs that differ only in dx (failed
/// runs left out), or `None` ("no order") unless |error| falls at every refinement: a slope
/// fitted through a non-monotone series describes no convergence.
pub fn convergence_orders(runs: &[Run]) -> Vec<(String, Option<f64>, usize)> {
    let mut groups: Vec<(String, Vec<(f64, f64)>)> = vec![];
    for r in runs.iter().filter(|r| r.failure.is_none()) {
        let key = match r.series_key() {
            k if k.is_empty() => "(baseline)".to_owned(),
            k => k,
        };
        let point = (r.dx.ln(), r.error.abs().max(1e-300).ln());
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push(point),
            None => groups.push((key, vec![point])),
        }
    }
    groups
        .into_iter()
        .filter(|g| g.1.len() >= 2)
        .map(|(key, mut pts)| {
            // Coarsest first: ln dx falls, so ln|error| must fall with it.
            pts.sort_by(|a, b| b.0.total_cmp(&a.0));
            let monotone = pts.windows(2).all(|w| w[1].1 < w[0].1);
            let order = monotone.then(|| super::cases::series::least_squares_slope(&pts));
            (key, order, pts.len())
        })
        .collect()
}

/// An order as the tables print it.
pub fn order_text(order: Option<f64>) -> String {
    order.map_or("no order (not monotone)".into(), |o| format!("{o:.2}"))
}

/// Runs the study of `case` over `varies` point by point (the same entry a batch task runs,
/// [`run_point`]), and writes study.csv, study.md and study.png to `dir` from the point files.
/// The error is the case's metric whose name contains `metric` (its first metric if `None`).
pub fn run_study(
    case: &str,
    varies: &[String],
    metric: Option<&str>,
    quick: bool,
    root: &Path,
    dir: &Path,
) -> Result<Vec<Run>, String> {
    let spec = StudySpec::new(case, varies, metric, quick, root)?;
    spec.save(dir)?;
    for index in 0..spec.points.len() {
        run_point(&spec, index, dir)?;
    }
    collect(dir)
}

/// Builds study.csv, study.md and study.png in `dir` from its `study.json` and the results of
/// every point (an error naming the points still missing).
pub fn collect(dir: &Path) -> Result<Vec<Run>, String> {
    let spec = StudySpec::load(dir)?;
    let points = load_points(&spec, dir)?;
    let case = spec.case.as_str();
    let metric_name = points
        .iter()
        .find_map(|p| p.metric.clone())
        .unwrap_or_else(|| "(no run finished)".into());
    let mut hosts: Vec<(String, usize)> = vec![];
    for p in points.iter().filter(|p| p.failure.is_none()) {
        match hosts.iter_mut().find(|h| h.0 == p.host) {
            Some(h) => h.1 += 1,
            None => hosts.push((p.host.clone(), 1)),
        }
    }
    let machines = match hosts.as_slice() {
        [] | [_] => "Wall time measured on one machine, one run at a time".to_owned(),
        many => format!(
            "**Wall times come from {} machines** ({}): compare them only within one machine",
            many.len(),
            many.iter()
                .map(|(h, n)| format!("{h}: {n} runs"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let machines = if points.iter().any(|p| p.slurm_job.is_some()) {
        format!(
            "{machines}. The points ran as Slurm array tasks, which may have shared a node at the same time"
        )
    } else {
        machines
    };
    let mut runs: Vec<Run> = points.into_iter().map(Run::from).collect();
    mark_pareto(&mut runs);
    let orders = convergence_orders(&runs);
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let mut csv = String::from("settings,dx,particles,steps,wall_s,error,pareto\n");
    let mut md = format!(
        "# Study: {case}\n\nError metric: {metric_name}. {machines}.\n\n| settings | dx | particles | steps | wall s | error | Pareto |\n|---|---|---|---|---|---|---|\n"
    );
    for r in &runs {
        let _ = writeln!(
            csv,
            "\"{}\",{},{},{},{:.3},{:.6},{}",
            r.settings.join(" ").replace('"', "'"),
            r.dx,
            r.particles,
            r.steps,
            r.wall_s,
            r.error,
            r.pareto
        );
        let error = match &r.failure {
            Some(f) => format!("failed: {}", f.chars().take(120).collect::<String>()),
            None => format!("{:.4}", r.error),
        };
        let _ = writeln!(
            md,
            "| `{}` | {} | {} | {} | {:.1} | {} | {} |",
            r.settings.join(" "),
            r.dx,
            r.particles,
            r.steps,
            r.wall_s,
            error,
            if r.pareto { "**yes**" } else { "" }
        );
    }
    let _ = writeln!(
        md,
        "\nObserved convergence order (slope of log error against log dx, fitted only where the error falls at every refinement):\n\n| series | order | runs |\n|---|---|---|"
    );
    for (key, order, n) in &orders {
        let _ = writeln!(md, "| `{key}` | {} | {n} |", order_text(*order));
    }
    let _ = writeln!(md, "\n![error against wall time](study.png)");
    write_atomic(&dir.join("study.csv"), csv.as_bytes()).map_err(|e| e.to_string())?;
    write_atomic(&dir.join("study.md"), md.as_bytes()).map_err(|e| e.to_string())?;
    plot(&runs, case, &metric_name, &dir.join("study.png"))?;
    Ok(runs)
}

/// A series key without JSON punctuation, for the plot's legend
/// (`scheme={"Classic":{"alpha":0.02}}` → `scheme=Classic alpha 0.02`).
fn legend_label(key: &str) -> String {
    key.replace("riemann.", "")
        .replace(['"', '{', '}'], "")
        .replace(':', " ")
}

fn plot(runs: &[Run], case: &str, metric: &str, path: &Path) -> Result<(), String> {
    super::plot::register_font();
    let pos: Vec<&Run> = runs
        .iter()
        .filter(|r| r.error > 0.0 && r.error.is_finite() && r.wall_s > 0.0)
        .collect();
    if pos.is_empty() {
        return Err("no run with a positive error to plot".into());
    }
    let (w0, w1) = pos.iter().fold((f64::MAX, f64::MIN), |a, r| {
        (a.0.min(r.wall_s), a.1.max(r.wall_s))
    });
    let (e0, e1) = pos.iter().fold((f64::MAX, f64::MIN), |a, r| {
        (a.0.min(r.error), a.1.max(r.error))
    });
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    let e = |e: DrawingAreaErrorKind<_>| format!("plot {}: {e}", path.display());
    root.fill(&WHITE).map_err(e)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{case}: error against cost"), ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(
            (w0 / 1.5..w1 * 1.5).log_scale(),
            (e0 / 1.5..e1 * 1.5).log_scale(),
        )
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("wall time [s]")
        .y_desc(metric)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    // One colour per series (runs that differ only in resolution), joined by dx.
    let mut keys: Vec<String> = vec![];
    for r in &pos {
        let key = r.series_key();
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    for (k, key) in keys.iter().enumerate() {
        let colour = Palette99::pick(k).to_rgba();
        let mut pts: Vec<(f64, f64, f64)> = pos
            .iter()
            .filter(|r| r.series_key() == *key)
            .map(|r| (r.dx, r.wall_s, r.error))
            .collect();
        pts.sort_by(|a, b| b.0.total_cmp(&a.0));
        let label = if key.is_empty() {
            "baseline".to_owned()
        } else {
            legend_label(key)
        };
        chart
            .draw_series(LineSeries::new(
                pts.iter().map(|p| (p.1, p.2)),
                colour.stroke_width(2),
            ))
            .map_err(e)?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
        chart
            .draw_series(
                pts.iter()
                    .map(|p| Circle::new((p.1, p.2), 4, colour.filled())),
            )
            .map_err(e)?;
    }
    let mut front: Vec<(f64, f64)> = pos
        .iter()
        .filter(|r| r.pareto)
        .map(|r| (r.wall_s, r.error))
        .collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    chart
        .draw_series(
            front
                .iter()
                .map(|p| Circle::new(*p, 9, BLACK.stroke_width(2))),
        )
        .map_err(e)?
        .label("Pareto front")
        .legend(|(x, y)| Circle::new((x + 10, y), 6, BLACK.stroke_width(2)));
    chart
        .draw_series(LineSeries::new(front, BLACK.stroke_width(1)))
        .map_err(e)?;
    chart
        .configure_series_labels()
        // Cheap and accurate at once is the corner no run reaches: the legend never hides one.
        .position(SeriesLabelPosition::LowerLeft)
        .label_font(("sans-serif", 13))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(e)?;
    root.present().map_err(e)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    //! Contract: `--vary` values split at top-level commas only (JSON values keep theirs), the
    //! cross product has one run per combination, and a `with=` bundle sets all its assignments.
    use super::*;

    /// Orders are fitted only through series whose error falls at every refinement. Checked
    /// broken once: without the monotone test the second series reads order 0.50 instead of None.
    #[test]
    fn orders_only_through_monotone_series() {
        let run = |key: &str, dx: f64, error: f64| Run {
            settings: vec![format!("particle_spacing={dx}"), key.to_owned()],
            error,
            wall_s: 1.0,
            particles: 1,
            steps: 1,
            dx,
            pareto: false,
            failure: None,
        };
        let runs = [
            run("a=1", 0.04, 0.4),
            run("a=1", 0.02, 0.1),
            run("a=1", 0.01, 0.025),
            run("a=2", 0.04, 0.4),
            run("a=2", 0.02, 0.1),
            run("a=2", 0.01, 0.2),
        ];
        let orders = convergence_orders(&runs);
        assert_eq!(orders.len(), 2);
        assert!((orders[0].1.unwrap() - 2.0).abs() < 1e-9, "{orders:?}");
        assert_eq!(orders[1].1, None, "{orders:?}");
        assert_eq!(order_text(None), "no order (not monotone)");
    }

    #[test]
    fn cross_product_with_bundles() {
        let runs = cross_product(&[
            "particle_spacing=0.1,0.05".into(),
            r#"with=scheme={"Classic":{"alpha":0.02}},scheme="Riemann"&riemann.dissipation="Full""#
                .into(),
        ])
        .unwrap();
        assert_eq!(runs.len(), 4);
        assert_eq!(
            runs[1],
            vec![
                "particle_spacing=0.1".to_owned(),
                r#"scheme="Riemann""#.to_owned(),
                r#"riemann.dissipation="Full""#.to_owned()
            ]
        );
        assert_eq!(runs[2][1], r#"scheme={"Classic":{"alpha":0.02}}"#);
    }
}
