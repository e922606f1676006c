//! The live plot of every probe along the window's bottom, with the experiment's curve where the
//! scene names reference data.

use crate::gui::layout::PLOTS_HEIGHT;
use crate::sandbox::Frame;
use bevy_egui::egui;
use egui_plot::{Line, Plot, PlotPoints, Points};

pub(super) fn plots(ui: &mut egui::Ui, frame: &Frame) {
    if frame.probes.is_empty() {
        ui.label("this scene has no probes");
        return;
    }
    let n = frame.probes.len();
    let width = (ui.available_width() / n.min(4) as f32 - 8.0).max(150.0);
    // Room for the probe name above and the scroll bar below (a height taken from the space
    // available would feed back into the panel's size).
    let height = PLOTS_HEIGHT - 45.0;
    egui::ScrollArea::horizontal().show(ui, |ui| {
        ui.horizontal(|ui| {
            for p in &frame.probes {
                ui.vertical(|ui| {
                    // The caption carries the legend, above the plot, so it never covers a curve.
                    let caption = crate::sandbox::frame::plot_caption(p);
                    ui.horizontal(|ui| {
                        ui.label(caption.title);
                        for (label, reference) in caption.legend {
                            let colour = if reference {
                                REFERENCE_COLOUR
                            } else {
                                SLUICE_COLOUR
                            };
                            // Coloured text, no symbol: egui's default font has no "●".
                            ui.colored_label(colour, label);
                        }
                    });
                    let plot = Plot::new(format!("probe-{}", p.name))
                        .width(width)
                        .height(height)
                        .x_axis_label("t [s]")
                        .x_grid_spacer(egui_plot::uniform_grid_spacer(steps_1_2_5))
                        .y_grid_spacer(egui_plot::uniform_grid_spacer(steps_1_2_5))
                        .x_axis_formatter(tick_label)
                        .y_axis_formatter(tick_label)
                        .show_background(false);
                    plot.show(ui, |pu| {
                        if let Some(r) = &p.reference {
                            let upto = frame.time.max(0.05) * 1.5;
                            let shown: Vec<[f64; 2]> =
                                r.iter().filter(|q| q[0] <= upto).copied().collect();
                            // Each marker is a tessellated circle: a few hundred are enough.
                            let pts = thin(&shown, 400);
                            pu.points(
                                Points::new(p.reference_label.clone(), PlotPoints::from(pts))
                                    .radius(1.5)
                                    .color(REFERENCE_COLOUR),
                            );
                        }
                        let pts: Vec<[f64; 2]> = thin(&p.points, 2000);
                        pu.line(Line::new("Sluice", PlotPoints::from(pts)).color(SLUICE_COLOUR));
                        if let Some(note) = &caption.note {
                            pu.text(egui_plot::Text::new(
                                "note",
                                egui_plot::PlotPoint::new(0.0, 0.0),
                                note.clone(),
                            ));
                        }
                    });
                });
            }
        });
    });
}

/// Colours of the live plots' two series.
const REFERENCE_COLOUR: egui::Color32 = egui::Color32::from_rgb(240, 160, 60);
const SLUICE_COLOUR: egui::Color32 = egui::Color32::from_rgb(100, 170, 255);

/// At most `n` points of a series (every k-th), so long runs stay cheap to plot.
pub(super) fn thin(points: &[[f64; 2]], n: usize) -> Vec<[f64; 2]> {
    let k = points.len().div_ceil(n).max(1);
    points.iter().step_by(k).copied().collect()
}

/// Grid steps of 1, 2 and 5 times a power of ten. egui_plot's default steps are powers of ten
/// only, so a range like the surge front's 0.1–0.8 m in a plot 130 points high had its tens
/// too close to label (18 points apart) and its units outside the range: the axis showed no
/// label at all. With 0.2 between them the labels are 36 points apart and drawn.
fn steps_1_2_5(input: egui_plot::GridInput) -> [f64; 3] {
    let nice = |x: f64| {
        let p = 10f64.powf(x.max(1e-300).log10().floor());
        [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * p).find(|&s| s >= x * (1.0 - 1e-9)).unwrap_or(10.0 * p)
    };
    let a = nice(input.base_step_size);
    let b = nice(2.0 * a * 1.0001);
    let c = nice(2.0 * b * 1.0001);
    [a, b, c]
}

/// A tick's label with the decimals its step needs: egui_plot's default takes them from a power
/// of ten (a 0.5 step's mark read "0").
fn tick_label(mark: egui_plot::GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    let decimals = (-mark.step_size.log10().floor()).max(0.0) as usize;
    format!("{:.*}", decimals, mark.value)
}
