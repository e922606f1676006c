//! `sluice study`: the cross product of scene variations for one validation case, each run's
//! error metric against its wall time, the Pareto front of that trade-off, and the observed
//! convergence order of every resolution series.

pub use super::study_plot::{PlotStyle, plot};
pub use super::study_points::{BUNDLE_KEY, cross_product, split_values};
pub use super::study_points::Run;
use super::study_points::{StudySpec, load_points, run_point};
use crate::output::files::write_atomic;
use std::fmt::Write;
use std::path::Path;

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

/// What a series' errors say about its order of convergence.
#[derive(Clone, Debug, PartialEq)]
pub enum OrderFit {
    /// The least-squares slope of log|error| against log dx: |error| falls at every refinement
    /// and keeps its sign.
    Order(f64),
    /// |error| does not fall at every refinement: a slope would describe no convergence.
    NotMonotone,
    /// The error changes sign between these two spacings (coarser, finer): its magnitude passes
    /// through zero there, and a slope through the small value would be an artefact of the
    /// crossing (the Taylor–Green limiter's 6.18 of 2026-12-23), not an order.
    CrossesZero(f64, f64),
    /// One spacing only: the study measures no order.
    OneResolution,
    /// The finest spacing's error is below what the metric resolves: a slope through it would
    /// measure the metric's scatter.
    BelowResolution(f64),
}

/// The order of every series (runs that differ only in dx; failed runs left out), as
/// [`OrderFit`] tells it; `resolves` is the smallest error the metric tells from zero (0 when
/// unknown).
pub fn convergence_orders(runs: &[Run], resolves: f64) -> Vec<(String, OrderFit, usize)> {
    let mut groups: Vec<(String, Vec<(f64, f64, f64)>)> = vec![];
    for r in runs.iter().filter(|r| r.failure.is_none()) {
        let key = match r.series_key() {
            k if k.is_empty() => "(baseline)".to_owned(),
            k => k,
        };
        let point = (r.dx, r.error.abs().max(1e-300), r.signed);
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push(point),
            None => groups.push((key, vec![point])),
        }
    }
    groups
        .into_iter()
        .map(|(key, mut pts)| {
            // Coarsest first: dx falls, so |error| must fall with it.
            pts.sort_by(|a, b| b.0.total_cmp(&a.0));
            let n = pts.len();
            let crossing = pts
                .windows(2)
                .find(|w| w[0].2.is_finite() && w[1].2.is_finite() && w[0].2.signum() != w[1].2.signum());
            let fit = if n < 2 {
                OrderFit::OneResolution
            } else if pts[n - 1].1 < resolves {
                OrderFit::BelowResolution(resolves)
            } else if let Some(w) = crossing {
                OrderFit::CrossesZero(w[0].0, w[1].0)
            } else if pts.windows(2).all(|w| w[1].1 < w[0].1) {
                let logs: Vec<(f64, f64)> = pts.iter().map(|p| (p.0.ln(), p.1.ln())).collect();
                OrderFit::Order(super::cases::series::least_squares_slope(&logs))
            } else {
                OrderFit::NotMonotone
            };
            (key, fit, n)
        })
        .collect()
}

/// An order as the tables print it.
pub fn order_text(order: &OrderFit) -> String {
    match order {
        OrderFit::Order(o) => format!("{o:.2}"),
        OrderFit::NotMonotone => "no order (the error does not fall at every refinement)".into(),
        OrderFit::CrossesZero(a, b) => {
            format!("no order: the error changes sign between dx = {a} and {b} (it crosses zero)")
        }
        OrderFit::OneResolution => "no order: one resolution only".into(),
        OrderFit::BelowResolution(r) => {
            format!("no order: the finest error is below the ±{r:.4} the metric resolves")
        }
    }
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
    let orders = convergence_orders(&runs, 0.0);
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
        "\nObserved convergence order (slope of log error against log dx, fitted only where the error falls at every refinement and keeps its sign):\n\n| series | order | runs |\n|---|---|---|"
    );
    for (key, order, n) in &orders {
        let _ = writeln!(md, "| `{key}` | {} | {n} |", order_text(order));
    }
    let _ = writeln!(md, "\n![error against wall time](study.png)");
    write_atomic(&dir.join("study.csv"), csv.as_bytes()).map_err(|e| e.to_string())?;
    write_atomic(&dir.join("study.md"), md.as_bytes()).map_err(|e| e.to_string())?;
    plot(&runs, case, &metric_name, &PlotStyle::default(), &dir.join("study.png"))?;
    Ok(runs)
}

#[cfg(test)]
mod tests {
    //! Contract: `--vary` values split at top-level commas only (JSON values keep theirs), the
    //! cross product has one run per combination, and a `with=` bundle sets all its assignments.
    use super::*;

    /// Orders are fitted only through series whose error falls at every refinement and keeps
    /// its sign. Checked broken once: without the monotone test the second series reads order
    /// 0.50 instead of no order; without the sign test the third, whose error goes 0.4, 0.1,
    /// −0.0001 (the Taylor–Green limiter's crossing), reads an order of 6.3.
    #[test]
    fn orders_only_through_monotone_series_of_one_sign() {
        let run = |key: &str, dx: f64, signed: f64| Run {
            settings: vec![format!("particle_spacing={dx}"), key.to_owned()],
            error: signed.abs(),
            signed,
            tolerance: 1.0,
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
            run("a=3", 0.04, 0.4),
            run("a=3", 0.02, 0.1),
            run("a=3", 0.01, -0.0001),
            run("a=4", 0.01, 0.3),
        ];
        let orders = convergence_orders(&runs, 0.0);
        assert_eq!(orders.len(), 4);
        let OrderFit::Order(o) = orders[0].1 else {
            panic!("{orders:?}")
        };
        assert!((o - 2.0).abs() < 1e-9, "{orders:?}");
        assert_eq!(orders[1].1, OrderFit::NotMonotone, "{orders:?}");
        assert_eq!(orders[2].1, OrderFit::CrossesZero(0.02, 0.01), "{orders:?}");
        assert_eq!(orders[3].1, OrderFit::OneResolution, "{orders:?}");
        assert!(order_text(&orders[2].1).contains("crosses zero"));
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
