//! The panel's view section: the field particles are coloured by, its colour bar and range, and
//! the 3D orbit and clipping plane.

use crate::gui::view::{ColourRange, ViewSettings, colour_map};
use crate::sandbox::{Frame, ParticleField};
use bevy_egui::egui;

pub(super) fn view_section(ui: &mut egui::Ui, frame: &Frame, s: &mut ViewSettings, range: &ColourRange) {
    ui.separator();
    egui::ComboBox::from_label("colour by")
        .selected_text(s.field.label())
        .show_ui(ui, |ui| {
            for f in ParticleField::ALL {
                ui.selectable_value(&mut s.field, f, f.label());
            }
        });
    colour_bar(ui, s.field, range);
    let mut fixed = s.range.is_some();
    ui.horizontal(|ui| {
        if ui.checkbox(&mut fixed, "fixed range").changed() {
            s.range = fixed.then_some((range.min, range.max));
        }
        if let Some((lo, hi)) = &mut s.range {
            let speed = 0.01 * (*hi - *lo).abs().max(1e-3);
            ui.add(egui::DragValue::new(lo).speed(speed));
            ui.add(egui::DragValue::new(hi).speed(speed));
        }
    });
    ui.checkbox(&mut s.show_boundary_particles, "show wall particles");
    if frame.air.iter().any(|&a| a) {
        ui.checkbox(&mut s.show_air, "show air");
    }
    if frame.dimension == 3 {
        ui.label("drag with the left button to orbit");
        ui.add(
            egui::Slider::new(&mut s.yaw, -std::f32::consts::PI..=std::f32::consts::PI).text("yaw"),
        );
        ui.add(egui::Slider::new(&mut s.pitch, -1.5..=1.5).text("pitch"));
        let mut clip = s.clip.is_some();
        if ui.checkbox(&mut clip, "clipping plane").changed() {
            s.clip = clip.then_some((1, 0.5));
        }
        if let Some((axis, at)) = &mut s.clip {
            ui.horizontal(|ui| {
                for (k, n) in ["x", "y", "z"].iter().enumerate() {
                    ui.radio_value(axis, k, *n);
                }
                ui.add(egui::DragValue::new(at).speed(0.005).suffix(" m"));
            });
        }
    } else {
        ui.label("wheel: zoom · right drag: pan · left drag: move an obstacle · click: inspect");
    }
}

pub(super) fn colour_bar(ui: &mut egui::Ui, field: ParticleField, range: &ColourRange) {
    if field == ParticleField::Kind {
        ui.label("blue: fluid · grey: walls · brown: obstacles");
        return;
    }
    let (rect, _) = ui.allocate_exact_size(egui::vec2(260.0, 14.0), egui::Sense::hover());
    let n = 64;
    for k in 0..n {
        let t = k as f32 / (n - 1) as f32;
        let c = colour_map(t);
        let x0 = rect.left() + rect.width() * k as f32 / n as f32;
        let x1 = rect.left() + rect.width() * (k + 1) as f32 / n as f32;
        ui.painter().rect_filled(
            egui::Rect::from_min_max(egui::pos2(x0, rect.top()), egui::pos2(x1, rect.bottom())),
            0.0,
            egui::Color32::from_rgb(
                (c[0] * 255.0) as u8,
                (c[1] * 255.0) as u8,
                (c[2] * 255.0) as u8,
            ),
        );
    }
    ui.horizontal(|ui| {
        ui.label(format!("{:.4}", range.min));
        ui.label(format!("{} [{}]", field.label(), field.unit()));
        ui.label(format!("{:.4}", range.max));
    });
}
