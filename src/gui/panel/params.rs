//! The panel's live parameters (μ, gravity, c0, CFL numbers, the limiter, kernel correction) and
//! the effect toggles, each sent to the simulation as a command.

use crate::sandbox::{Frame, Param, SandboxCommand};
use crate::scene::Effect;
use bevy_egui::egui;

pub(super) fn params_section(ui: &mut egui::Ui, frame: &Frame, send: &mut impl FnMut(SandboxCommand)) {
    let s = &frame.scene;
    let d = crate::scene::build::derived_numbers(s);
    egui::Grid::new("params").num_columns(2).show(ui, |ui| {
        let mut mu = s.fluid.viscosity;
        ui.label("viscosity μ [Pa·s]");
        if ui
            .add(egui::DragValue::new(&mut mu).speed(1e-4).range(0.0..=10.0))
            .changed()
        {
            send(SandboxCommand::Set(Param::Viscosity(mu)));
        }
        ui.end_row();
        let dim = s.dimension;
        let mut g = s.gravity.get(dim - 1).copied().unwrap_or(0.0);
        ui.label("gravity (vertical) [m/s²]");
        if ui
            .add(
                egui::DragValue::new(&mut g)
                    .speed(0.05)
                    .range(-100.0..=100.0),
            )
            .changed()
        {
            let mut v = s.gravity.clone();
            v.resize(dim, 0.0);
            v[dim - 1] = g;
            send(SandboxCommand::Set(Param::Gravity(v)));
        }
        ui.end_row();
        let mut c0 = s.fluid.sound_speed.unwrap_or(d.c0 as f64);
        ui.label("sound speed c0 [m/s]");
        if ui
            .add(egui::DragValue::new(&mut c0).speed(0.2).range(0.1..=1e4))
            .changed()
        {
            send(SandboxCommand::Set(Param::SoundSpeed(c0)));
        }
        ui.end_row();
        let mut a = s.cfl.advection;
        ui.label("CFL advection");
        if ui
            .add(egui::DragValue::new(&mut a).speed(0.005).range(0.01..=1.0))
            .changed()
        {
            send(SandboxCommand::Set(Param::CflAdvection(a)));
        }
        ui.end_row();
        let mut c = s.cfl.acoustic;
        ui.label("CFL acoustic");
        if ui
            .add(egui::DragValue::new(&mut c).speed(0.005).range(0.01..=1.0))
            .changed()
        {
            send(SandboxCommand::Set(Param::CflAcoustic(c)));
        }
        ui.end_row();
    });
    let mut limiter = matches!(
        s.riemann.dissipation,
        crate::core::riemann::Dissipation::LowDissipation { .. }
    );
    if ui
        .checkbox(&mut limiter, "Riemann low-dissipation limiter (η = 3)")
        .changed()
    {
        send(SandboxCommand::Set(Param::Limiter(limiter)));
    }
    let mut kgc = s.effects.contains(&Effect::KernelCorrection);
    if ui
        .checkbox(&mut kgc, "kernel gradient correction")
        .changed()
    {
        send(SandboxCommand::SetEffect(Effect::KernelCorrection, kgc));
    }
}

pub(super) fn effects_section(ui: &mut egui::Ui, frame: &Frame, send: &mut impl FnMut(SandboxCommand)) {
    ui.label("Only the effects ticked here are in the schedule.");
    for e in Effect::ALL {
        let mut on = frame.effects.contains(&e);
        if ui.checkbox(&mut on, format!("{e:?}")).changed() {
            send(SandboxCommand::SetEffect(e, on));
        }
    }
}
