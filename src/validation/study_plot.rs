//! A study's plot: error against wall time on log axes, one colour and marker per series joined
//! by dx, the Pareto front circled, the legend beside the chart so that it covers no run.

use super::study_points::Run;
use plotters::prelude::*;
use std::path::Path;

/// A series key without JSON punctuation, for the plot's legend
/// (`scheme={"Classic":{"alpha":0.02}}` → `scheme=Classic alpha 0.02`).
fn legend_label(key: &str) -> String {
    key.replace("riemann.", "")
        .replace(['"', '{', '}'], "")
        .replace(':', " ")
}

/// How a study's plot names its series and where its errors stop meaning anything.
#[derive(Clone, Debug, Default)]
pub struct PlotStyle {
    /// Short labels by series key (a key not listed is drawn with its settings).
    pub labels: Vec<(String, String)>,
    /// Errors below this are not resolved by the metric: drawn at it, hollow (0: none).
    pub floor: f64,
}

impl PlotStyle {
    fn label(&self, key: &str) -> String {
        match self.labels.iter().find(|(k, _)| k == key) {
            Some((_, l)) => l.clone(),
            None if key.is_empty() => "baseline".into(),
            None => legend_label(key),
        }
    }
}

/// A marker of series `k` at `at`: shapes cycle (circle, triangle, square, diamond) and shrink
/// with `k`, all drawn as outlines, so runs of two series at the same point both show.
fn marker(k: usize, at: (i32, i32), colour: RGBAColor, filled: bool) -> Vec<PathElement<(i32, i32)>> {
    let r = 9 - 2 * (k % 4) as i32;
    let (x, y) = at;
    let style = if filled {
        colour.stroke_width(3)
    } else {
        colour.stroke_width(1)
    };
    let ring = |pts: Vec<(i32, i32)>| {
        let mut p = pts.clone();
        p.push(pts[0]);
        PathElement::new(p, style)
    };
    let shape = match (k / 4 + k) % 4 {
        0 => ring((0..16)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / 16.0;
                (x + (r as f64 * a.cos()).round() as i32, y + (r as f64 * a.sin()).round() as i32)
            })
            .collect()),
        1 => ring(vec![(x, y - r), (x + r, y + r), (x - r, y + r)]),
        2 => ring(vec![(x - r, y - r), (x + r, y - r), (x + r, y + r), (x - r, y + r)]),
        _ => ring(vec![(x, y - r), (x + r, y), (x, y + r), (x - r, y)]),
    };
    vec![shape]
}

/// Error against wall time on log axes, one colour and marker per series joined by dx, the
/// Pareto front circled; the legend beside the chart, so it covers no run.
pub fn plot(runs: &[Run], case: &str, metric: &str, style: &PlotStyle, path: &Path) -> Result<(), String> {
    super::plot::register_font();
    let shown = |r: &Run| r.error.max(style.floor);
    let pos: Vec<&Run> = runs
        .iter()
        .filter(|r| shown(r) > 0.0 && r.error.is_finite() && r.wall_s > 0.0)
        .collect();
    if pos.is_empty() {
        return Err("no run with a positive error to plot".into());
    }
    let (w0, w1) = pos.iter().fold((f64::MAX, f64::MIN), |a, r| {
        (a.0.min(r.wall_s), a.1.max(r.wall_s))
    });
    let (e0, e1) = pos.iter().fold((f64::MAX, f64::MIN), |a, r| {
        (a.0.min(shown(r)), a.1.max(shown(r)))
    });
    let root = BitMapBackend::new(path, (1100, 600)).into_drawing_area();
    let e = |e: DrawingAreaErrorKind<_>| format!("plot {}: {e}", path.display());
    root.fill(&WHITE).map_err(e)?;
    let (area, legend) = root.split_horizontally(800);
    let mut chart = ChartBuilder::on(&area)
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
        let colour = crate::validation::plot::series_colour(k);
        let mut pts: Vec<(f64, f64, f64, bool)> = pos
            .iter()
            .filter(|r| r.series_key() == *key)
            .map(|r| (r.dx, r.wall_s, shown(r), r.error >= style.floor))
            .collect();
        pts.sort_by(|a, b| b.0.total_cmp(&a.0));
        chart
            .draw_series(LineSeries::new(
                pts.iter().map(|p| (p.1, p.2)),
                colour.stroke_width(2),
            ))
            .map_err(e)?;
        for p in &pts {
            chart
                .draw_series(std::iter::once(EmptyElement::at((p.1, p.2)) + {
                    let m = marker(k, (0, 0), colour, p.3);
                    m.into_iter().next().expect("a marker")
                }))
                .map_err(e)?;
        }
    }
    let mut front: Vec<(f64, f64)> = pos
        .iter()
        .filter(|r| r.pareto)
        .map(|r| (r.wall_s, shown(r)))
        .collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    chart
        .draw_series(
            front
                .iter()
                .map(|p| Circle::new(*p, 13, BLACK.stroke_width(1))),
        )
        .map_err(e)?;
    chart
        .draw_series(LineSeries::new(front, BLACK.stroke_width(1)))
        .map_err(e)?;
    // The legend, in its own area: marker, line and label per series, then the front.
    let text = ("sans-serif", 14).into_font();
    let mut y = 60;
    for (k, key) in keys.iter().enumerate() {
        let colour = crate::validation::plot::series_colour(k);
        legend
            .draw(&PathElement::new(vec![(8, y), (40, y)], colour.stroke_width(2)))
            .map_err(e)?;
        for m in marker(k, (24, y), colour, true) {
            legend.draw(&m).map_err(e)?;
        }
        for (line, chunk) in wrap(&style.label(key), 30).iter().enumerate() {
            legend
                .draw(&Text::new(chunk.clone(), (50, y - 8 + 16 * line as i32), text.clone()))
                .map_err(e)?;
            if line > 0 {
                y += 16;
            }
        }
        y += 28;
    }
    legend
        .draw(&Circle::new((24, y), 13, BLACK.stroke_width(1)))
        .map_err(e)?;
    legend
        .draw(&Text::new("Pareto front", (50, y - 8), text.clone()))
        .map_err(e)?;
    if style.floor > 0.0 {
        y += 32;
        for (line, chunk) in wrap(
            &format!("thin outline: error below what the metric resolves ({:.2e}), drawn there", style.floor),
            30,
        )
        .iter()
        .enumerate()
        {
            legend
                .draw(&Text::new(chunk.clone(), (8, y + 16 * line as i32), text.clone()))
                .map_err(e)?;
        }
    }
    root.present().map_err(e)?;
    Ok(())
}

/// `s` broken into lines of at most `width` characters at spaces.
fn wrap(s: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in s.split(' ') {
        let last = lines.last_mut().expect("one line");
        if !last.is_empty() && last.chars().count() + 1 + word.chars().count() > width {
            lines.push(word.to_owned());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    lines
}

