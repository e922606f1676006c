//! The page's headline figure: for every study with a tolerance, each setting's error over its
//! tolerance against its wall time over the default setting's, at the finest spacing.

use super::studied::Studied;
use plotters::prelude::*;
use std::path::Path;

/// One point of the figure.
struct Point {
    study: usize,
    label: String,
    cost: f64,
    error: f64,
    /// The error is below what the metric resolves and is drawn at that resolution.
    floored: bool,
}

pub fn write(studies: &[Studied], path: &Path) -> Result<(), String> {
    crate::validation::plot::register_font();
    let mut pts: Vec<Point> = vec![];
    let mut names: Vec<&str> = vec![];
    for st in studies.iter().filter(|s| s.tolerance().is_finite()) {
        let (Some(dx), Some(base)) = (st.finest(), st.default_at_finest()) else {
            continue;
        };
        let k = names.len();
        names.push(st.plan.name);
        let (tol, res) = (st.tolerance(), st.resolves());
        for label in st.labels() {
            if let Some(r) = st.at(&label, dx) {
                pts.push(Point {
                    study: k,
                    label: label.clone(),
                    cost: r.wall_s / base.wall_s,
                    error: r.error.max(res) / tol,
                    floored: r.error < res,
                });
            }
        }
    }
    if pts.is_empty() {
        return Err("no study with a tolerance finished".into());
    }
    let (c0, c1) = pts.iter().fold((1.0f64, 1.0f64), |a, p| (a.0.min(p.cost), a.1.max(p.cost)));
    let (e0, e1) = pts.iter().fold((1.0f64, 1.0f64), |a, p| (a.0.min(p.error), a.1.max(p.error)));
    let root = BitMapBackend::new(path, (1100, 700)).into_drawing_area();
    let e = |e: DrawingAreaErrorKind<_>| format!("plot {}: {e}", path.display());
    root.fill(&WHITE).map_err(e)?;
    let (area, legend) = root.split_horizontally(860);
    let mut chart = ChartBuilder::on(&area)
        .caption("What accuracy costs: every study at its finest spacing", ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(
            (c0 / 1.3..c1 * 1.3).log_scale(),
            (e0 / 2.0..e1 * 2.0).log_scale(),
        )
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("wall time / the default setting's")
        .y_desc("error / tolerance (below 1: within tolerance)")
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    let grey = RGBColor(120, 120, 120);
    chart
        .draw_series(LineSeries::new(
            vec![(c0 / 1.3, 1.0), (c1 * 1.3, 1.0)],
            grey.stroke_width(2),
        ))
        .map_err(e)?;
    chart
        .draw_series(LineSeries::new(
            vec![(1.0, e0 / 2.0), (1.0, e1 * 2.0)],
            grey.stroke_width(1),
        ))
        .map_err(e)?;
    let font = ("sans-serif", 13).into_font();
    // Each label goes to the first of a few places beside its point that overlaps no label or
    // point already drawn, so that two settings at nearly the same point both read.
    let at: Vec<(i32, i32)> = pts.iter().map(|p| chart.backend_coord(&(p.cost, p.error))).collect();
    let mut placed: Vec<(i32, i32, i32, i32)> = at.iter().map(|&(x, y)| (x - 7, y - 7, x + 7, y + 7)).collect();
    for (p, &(x, y)) in pts.iter().zip(&at) {
        let colour = crate::validation::plot::series_colour(p.study);
        let style = if p.floored { colour.stroke_width(2) } else { colour.filled() };
        root.draw(&Circle::new((x, y), 6, style)).map_err(e)?;
        let label = format!("{}{}", p.label, if p.floored { " (≤)" } else { "" });
        let w = 7 * label.chars().count() as i32;
        let candidates = [
            (10, -16),
            (10, 2),
            (-10 - w, -16),
            (-10 - w, 2),
            (10, -32),
            (10, 18),
            (-10 - w, -32),
            (-10 - w, 18),
            (10, -48),
            (10, 34),
        ];
        let free = |(dx, dy): (i32, i32)| {
            let r = (x + dx, y + dy, x + dx + w, y + dy + 14);
            !placed.iter().any(|q| r.0 < q.2 && q.0 < r.2 && r.1 < q.3 && q.1 < r.3)
        };
        let (dx, dy) = candidates.iter().copied().find(|&c| free(c)).unwrap_or(candidates[0]);
        placed.push((x + dx, y + dy, x + dx + w, y + dy + 14));
        root.draw(&Text::new(label, (x + dx, y + dy), font.clone().color(&colour)))
            .map_err(e)?;
    }
    let text = ("sans-serif", 14).into_font();
    let mut y = 60;
    for (k, name) in names.iter().enumerate() {
        let colour = crate::validation::plot::series_colour(k);
        legend.draw(&Circle::new((16, y), 6, colour.filled())).map_err(e)?;
        legend.draw(&Text::new(name.to_string(), (30, y - 8), text.clone())).map_err(e)?;
        y += 26;
    }
    for (k, line) in [
        "grey line: the tolerance",
        "thin line: the default's cost",
        "hollow, (≤): the error is below",
        "what the metric resolves and",
        "is drawn at that resolution",
    ]
    .iter()
    .enumerate()
    {
        legend
            .draw(&Text::new(line.to_string(), (8, y + 14 + 17 * k as i32), text.clone()))
            .map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}
