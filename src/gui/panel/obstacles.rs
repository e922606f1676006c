//! The panel's obstacle list: delete one, add a box or a circle/sphere (the scene restarts with
//! it), and save the edited scene as RON.

use super::PanelState;
use crate::sandbox::{Frame, SandboxCommand};
use crate::scene::{MotionSpec, ObstacleSpec, ShapeSpec};
use bevy_egui::egui;
use std::path::PathBuf;

pub(super) fn obstacles_section(
    ui: &mut egui::Ui,
    frame: &Frame,
    state: &mut PanelState,
    send: &mut impl FnMut(SandboxCommand),
) {
    let dim = frame.dimension;
    for (i, o) in frame.scene.obstacles.iter().enumerate() {
        ui.horizontal(|ui| {
            let kind = match o.shape {
                ShapeSpec::Box { .. } => "box",
                ShapeSpec::Sphere { .. } => {
                    if dim == 3 {
                        "sphere"
                    } else {
                        "circle"
                    }
                }
                ShapeSpec::Polygon { .. } => "polygon",
            };
            ui.label(format!("{} ({kind})", o.name));
            if ui.small_button("delete").clicked() {
                send(SandboxCommand::DeleteObstacle(i));
            }
        });
    }
    ui.separator();
    ui.horizontal(|ui| {
        ui.radio_value(&mut state.new_shape_sphere, false, "box");
        ui.radio_value(
            &mut state.new_shape_sphere,
            true,
            if dim == 3 { "sphere" } else { "circle" },
        );
    });
    ui.horizontal(|ui| {
        ui.label("centre");
        for k in 0..dim {
            ui.add(egui::DragValue::new(&mut state.new_center[k]).speed(0.005));
        }
    });
    ui.horizontal(|ui| {
        ui.label("size [m]");
        ui.add(
            egui::DragValue::new(&mut state.new_size)
                .speed(0.002)
                .range(0.001..=10.0),
        );
    });
    if ui.button("add obstacle (restarts the scene)").clicked() {
        let c: Vec<f64> = state.new_center[..dim].to_vec();
        let r = 0.5 * state.new_size;
        let shape = if state.new_shape_sphere {
            ShapeSpec::Sphere {
                center: c,
                radius: r,
            }
        } else {
            ShapeSpec::Box {
                min: c.iter().map(|x| x - r).collect(),
                max: c.iter().map(|x| x + r).collect(),
            }
        };
        send(SandboxCommand::AddObstacle(ObstacleSpec {
            name: format!("obstacle_{}", frame.scene.obstacles.len() + 1),
            shape,
            motion: MotionSpec::Fixed,
        }));
    }
    ui.separator();
    if state.save_path.is_empty() {
        state.save_path = frame
            .scene_path
            .as_ref()
            .map(|p| p.with_extension("edited.ron").display().to_string())
            .unwrap_or_else(|| "scenes/edited.ron".into());
    }
    ui.horizontal(|ui| {
        ui.text_edit_singleline(&mut state.save_path);
        if ui.button("save").clicked() {
            send(SandboxCommand::Save(PathBuf::from(&state.save_path)));
        }
    });
}
