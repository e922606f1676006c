//! PNG plots of a case: simulation lines over reference markers, with a bundled font so no
//! system fonts are needed.

use super::{CaseResult, Curve};
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

pub fn register_font() {
    FONT.call_once(|| {
        // DejaVu Sans (free licence, assets/fonts/DejaVuSans.LICENSE.txt).
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../../assets/fonts/DejaVuSans.ttf"),
        );
    });
}

const COLOURS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

/// The colour of series `k` of a study's or the accuracy page's plot: Tableau's ten, which stay
/// apart on white (plotters' `Palette99` has a yellow a reader cannot see there).
pub fn series_colour(k: usize) -> RGBAColor {
    const TEN: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    TEN[k % TEN.len()].to_rgba()
}

/// Writes `case`'s curves to a PNG at `path`: one chart, or a grid of charts (two columns) when
/// the curves name panels.
pub fn write_png(case: &CaseResult, path: &Path) -> Result<(), String> {
    register_font();
    let mut panels: Vec<&str> = vec![];
    for c in &case.curves {
        if !panels.contains(&c.panel.as_str()) {
            panels.push(&c.panel);
        }
    }
    let e = |e: DrawingAreaErrorKind<_>| format!("plot {}: {e}", path.display());
    if panels.len() <= 1 {
        let root = BitMapBackend::new(path, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let curves: Vec<&Curve> = case.curves.iter().collect();
        draw_chart(&root, &case.title, case, &curves, 22).map_err(e)?;
        return root.present().map_err(e);
    }
    let rows = panels.len().div_ceil(2);
    let root = BitMapBackend::new(path, (1100, 60 + 300 * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let body = root.titled(&case.title, ("sans-serif", 24)).map_err(e)?;
    for (area, panel) in body.split_evenly((rows, 2)).iter().zip(&panels) {
        let curves: Vec<&Curve> = case.curves.iter().filter(|c| c.panel == *panel).collect();
        draw_chart(area, panel, case, &curves, 17).map_err(e)?;
    }
    root.present().map_err(e)
}

/// One chart of `curves` on `area`: simulations as lines, references as markers, with a legend.
fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    case: &CaseResult,
    curves: &[&Curve],
    font: u32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for c in curves {
        for &(x, y) in &c.points {
            if x.is_finite() && y.is_finite() {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
    }
    if x0 > x1 {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    let pad = 0.05 * (y1 - y0).max(1e-9);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", font))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1.max(x0 + 1e-9), (y0 - pad)..(y1 + pad))?;
    chart
        .configure_mesh()
        .x_desc(case.x_label.as_str())
        .y_desc(case.y_label.as_str())
        .label_style(("sans-serif", 14))
        .draw()?;
    for (k, c) in curves.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let pts = c
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite());
        if c.markers {
            chart
                .draw_series(pts.map(|p| Circle::new(p, 2, colour.filled())))?
                .label(c.label.as_str())
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, colour.filled()));
        } else {
            chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(2)))?
                .label(c.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
        }
    }
    chart
        .configure_series_labels()
        .position(emptiest_corner(curves, (x0, x1), (y0 - pad, y1 + pad)))
        .label_font(("sans-serif", 14))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
}

/// The chart corner whose legend-sized box covers the fewest data points, so the legend never
/// hides the comparison it explains (the box: 45 % of the width, a line per curve in height).
fn emptiest_corner(
    curves: &[&Curve],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> SeriesLabelPosition {
    let (w, h) = (0.45, (0.06 * curves.len() as f64 + 0.04).min(0.5));
    let corners = [
        (SeriesLabelPosition::UpperLeft, 0.0, 1.0 - h),
        (SeriesLabelPosition::UpperRight, 1.0 - w, 1.0 - h),
        (SeriesLabelPosition::LowerRight, 1.0 - w, 0.0),
        (SeriesLabelPosition::LowerLeft, 0.0, 0.0),
    ];
    let unit = |v: f64, lo: f64, hi: f64| (v - lo) / (hi - lo).max(1e-300);
    let covered = |&(_, cx, cy): &(SeriesLabelPosition, f64, f64)| {
        curves
            .iter()
            .flat_map(|c| c.points.iter())
            .filter(|&&(x, y)| {
                let (u, v) = (unit(x, x0, x1), unit(y, y0, y1));
                (cx..=cx + w).contains(&u) && (cy..=cy + h).contains(&v)
            })
            .count()
    };
    // min_by_key keeps the first of equals: upper left wins ties, as readers look there first.
    let best = corners
        .iter()
        .min_by_key(|c| covered(c))
        .expect("four corners");
    best.0.clone()
}
