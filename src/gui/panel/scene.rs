//! The panel's scene section (picker, reload errors, notices) and the resolution ladder the
//! window can respawn the scene at.

use super::PanelState;
use crate::sandbox::reload::SceneWatch;
use crate::sandbox::{Frame, SandboxCommand};
use crate::scene::load_scene;
use bevy_egui::egui;

pub(super) fn scene_section(
    ui: &mut egui::Ui,
    frame: &Frame,
    state: &mut PanelState,
    watch: &mut SceneWatch,
    send: &mut impl FnMut(SandboxCommand),
) {
    let current = frame
        .scene_path
        .as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|| "(unsaved scene)".into());
    egui::ComboBox::from_label("scene")
        .selected_text(current)
        .width(220.0)
        .show_ui(ui, |ui| {
            for p in state.scenes.clone() {
                if ui
                    .selectable_label(false, p.display().to_string())
                    .clicked()
                {
                    match load_scene(&p, &[]) {
                        Ok(s) => {
                            watch.switch_to(p.clone());
                            send(SandboxCommand::Load {
                                scene: Box::new(s),
                                path: Some(p),
                            });
                        }
                        Err(e) => watch.error = Some(e.to_string()),
                    }
                }
            }
        });
    ui.label(format!("{} — {}D", frame.scene_name, frame.dimension));
    if let Some(e) = &watch.error {
        ui.colored_label(
            egui::Color32::from_rgb(255, 110, 90),
            format!("not reloaded (old scene keeps running):\n{e}"),
        );
    }
    if let Some(n) = &frame.notice {
        ui.colored_label(egui::Color32::from_rgb(255, 200, 90), n);
    }
}

/// The particle spacing the window runs at, and the ladder to respawn at another: the scene's
/// own spacing and coarser ones, each with its particle count and expected cost per simulated
/// second (measured at startup where marked, else scaled by particles × steps).
pub(super) fn resolution_section(
    ui: &mut egui::Ui,
    frame: &Frame,
    choice: Option<&crate::sandbox::resolution::WindowResolution>,
    send: &mut impl FnMut(SandboxCommand),
) {
    use crate::sandbox::resolution::mm;
    let current = frame.dx as f64;
    let Some(r) = choice.filter(|r| r.scene_name == frame.scene_name) else {
        ui.label(format!("dx = {} (the scene's)", mm(current)));
        return;
    };
    let scene_dx = r.scene_dx;
    if (current - scene_dx).abs() > 1e-9 * scene_dx {
        // The button on its own line: beside the text it ran past the panel's edge.
        ui.label(format!(
            "dx = {} for the window; scene: {} —",
            mm(current),
            mm(scene_dx)
        ));
        if ui.button("use the scene's").clicked() {
            send(SandboxCommand::SetSpacing(scene_dx));
        }
    } else {
        ui.label(format!("dx = {} (the scene's)", mm(current)));
    }
    egui::ComboBox::from_label("resolution")
        .selected_text(mm(current))
        .width(220.0)
        .show_ui(ui, |ui| {
            for rung in &r.rungs {
                let text = format!(
                    "{} · {} particles · ~{:.0} s per sim s{}",
                    mm(rung.dx),
                    rung.particles,
                    rung.cost / crate::sandbox::resolution::WINDOW_SHARE,
                    if rung.measured { " (measured)" } else { "" }
                );
                let selected = (rung.dx - current).abs() < 1e-9 * rung.dx;
                if ui.selectable_label(selected, text).clicked() && !selected {
                    send(SandboxCommand::SetSpacing(rung.dx));
                }
            }
        });
}
