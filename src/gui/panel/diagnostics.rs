//! The panel's diagnostics (particles, time, throughput, ms per stage, density deviation,
//! energy) and the particle the user clicked.

use crate::sandbox::Frame;
use bevy_egui::egui;

pub(super) fn diagnostics_section(ui: &mut egui::Ui, frame: &Frame, render_ms: f64) {
    let d = &frame.diagnostics;
    egui::Grid::new("diag").num_columns(2).show(ui, |ui| {
        let mut row = |k: &str, v: String| {
            ui.label(k);
            ui.label(v);
            ui.end_row();
        };
        row(
            "particles",
            format!("{} ({} fluid)", d.particles, d.fluid_particles),
        );
        row("device", frame.device.clone());
        row("simulated time", format!("{:.4} s", frame.time));
        row("advection steps", frame.advection_steps.to_string());
        row(
            "particle-steps/s",
            format!("{:.2} M", d.particle_steps_per_s / 1e6),
        );
        for (stage, ms) in d.stage_ms.iter() {
            row(&format!("{} [ms/step]", stage.name()), format!("{ms:.2}"));
        }
        row("rendering [ms/frame]", format!("{render_ms:.1}"));
        row(
            "max |ρ−ρ0|/ρ0",
            if d.max_density_deviation.is_nan() {
                "— (gas)".into()
            } else {
                format!("{:.3} %", 100.0 * d.max_density_deviation)
            },
        );
        row("total energy", format!("{:.4e} J", d.total_energy));
    });
}

/// The clicked particle, read by the host from its entity in the simulation world
/// (`ParticleState`, mirrored every step while the sandbox runs).
pub(super) fn inspect_section(ui: &mut egui::Ui, frame: &Frame) {
    let Some(particle) = &frame.inspected else {
        return;
    };
    ui.separator();
    let s = &particle.state;
    let n = frame.dimension;
    ui.label(format!(
        "particle {}, entity {} ({})",
        particle.id,
        particle.entity,
        if particle.fluid { "fluid" } else { "boundary" }
    ));
    ui.label(format!("x = {:?} m", &s.position[..n]));
    ui.label(format!("v = {:?} m/s", &s.velocity[..n]));
    ui.label(format!(
        "ρ = {:.3} kg/m³, p = {:.1} Pa",
        s.density, s.pressure
    ));
}
