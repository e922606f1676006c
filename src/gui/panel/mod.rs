//! The egui panel: its state, its plugin and the layout that calls one file per section (scene,
//! run, view, parameters and effects, obstacles, diagnostics, plots), in the order the panel
//! shows them. The panel only sends `SandboxCommand`s and edits `ViewSettings`; the simulation
//! host does the rest.

mod diagnostics;
mod obstacles;
mod params;
mod plots;
mod run;
mod scene;
mod view;

use diagnostics::{diagnostics_section, inspect_section};
use obstacles::obstacles_section;
use params::{effects_section, params_section};
use plots::plots;
use run::run_section;
use scene::{resolution_section, scene_section};
use view::view_section;

use super::layout::{PANEL_WIDTH, PLOTS_HEIGHT};
use super::view::{ColourRange, ViewSettings};
use crate::sandbox::reload::{SceneWatch, list_scenes};
use crate::sandbox::{SandboxCommand, SimView};
use bevy::diagnostic::{DiagnosticsStore, FrameTimeDiagnosticsPlugin};
use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};
use std::path::PathBuf;

/// Panel state that is not simulation state.
#[derive(Resource)]
pub struct PanelState {
    scenes: Vec<PathBuf>,
    save_path: String,
    new_shape_sphere: bool,
    new_center: [f64; 3],
    new_size: f64,
    /// Render-thread frame time [ms], smoothed.
    pub frame_ms: f64,
}

impl Default for PanelState {
    fn default() -> Self {
        PanelState {
            scenes: list_scenes(std::path::Path::new("scenes")),
            save_path: String::new(),
            new_shape_sphere: false,
            new_center: [0.0; 3],
            new_size: 0.05,
            frame_ms: 0.0,
        }
    }
}

pub struct PanelPlugin;

impl Plugin for PanelPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<PanelState>()
            .add_systems(EguiPrimaryContextPass, panel);
    }
}

#[allow(clippy::too_many_arguments)]
fn panel(
    mut contexts: EguiContexts,
    view: Res<SimView>,
    mut settings: ResMut<ViewSettings>,
    range: Res<ColourRange>,
    mut state: ResMut<PanelState>,
    mut watch: ResMut<SceneWatch>,
    diagnostics: Res<DiagnosticsStore>,
    spacing: Res<super::WindowSpacing>,
    mut out: MessageWriter<SandboxCommand>,
) -> Result {
    if let Some(ms) = diagnostics
        .get(&FrameTimeDiagnosticsPlugin::FRAME_TIME)
        .and_then(|d| d.smoothed())
    {
        state.frame_ms = ms;
    }
    let ctx = contexts.ctx_mut()?;
    let mut root = egui::Ui::new(
        ctx.clone(),
        "sluice-root".into(),
        egui::UiBuilder::new()
            .layer_id(egui::LayerId::background())
            .max_rect(ctx.viewport_rect()),
    );
    let Some(frame) = view.frame.clone() else {
        egui::Panel::left("controls").show(&mut root, |ui| {
            ui.heading("Sluice");
            ui.label("starting the simulation…");
        });
        return Ok(());
    };
    let mut send = |c: SandboxCommand| {
        out.write(c);
    };
    // Unfilled panels: the window's clear colour is their background (with a software
    // rasteriser every filled pixel costs). Edited on a copy: handing egui `&mut` to the
    // resource would mark it changed every frame, and a changed `ViewSettings` makes the particle
    // image redraw and re-upload (docs/decisions.md has the frame times).
    let mut edited = settings.clone();
    let frame_style =
        egui::Frame::side_top_panel(&ctx.global_style()).fill(egui::Color32::TRANSPARENT);
    egui::Panel::left("controls")
        .exact_size(PANEL_WIDTH)
        .frame(frame_style)
        .show(&mut root, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                ui.heading("Sluice");
                scene_section(ui, &frame, &mut state, &mut watch, &mut send);
                if let Some(msg) = &view.crashed {
                    ui.colored_label(egui::Color32::RED, format!("simulation stopped: {msg}"));
                }
                run_section(ui, &frame, &mut send);
                resolution_section(ui, &frame, spacing.0.as_ref(), &mut send);
                view_section(ui, &frame, &mut edited, &range);
                ui.collapsing("Parameters", |ui| params_section(ui, &frame, &mut send));
                ui.collapsing("Effects", |ui| effects_section(ui, &frame, &mut send));
                ui.collapsing("Obstacles", |ui| {
                    obstacles_section(ui, &frame, &mut state, &mut send)
                });
                ui.collapsing("Diagnostics", |ui| {
                    diagnostics_section(ui, &frame, state.frame_ms)
                });
                inspect_section(ui, &frame);
            });
        });
    egui::Panel::bottom("plots")
        .exact_size(PLOTS_HEIGHT)
        .frame(frame_style)
        .show(&mut root, |ui| plots(ui, &frame));
    if edited != *settings {
        *settings = edited;
    }
    Ok(())
}
