//! The panel's run controls: play, pause, step, reset, the wanted speed and the speed achieved.

use crate::sandbox::{Frame, SandboxCommand};
use crate::sim::SimStatus;
use bevy_egui::egui;

pub(super) fn run_section(ui: &mut egui::Ui, frame: &Frame, send: &mut impl FnMut(SandboxCommand)) {
    ui.horizontal(|ui| {
        let running = frame.status == SimStatus::Running;
        if ui
            .button(if running { "⏸ pause" } else { "▶ play" })
            .on_hover_text("Space")
            .clicked()
        {
            send(SandboxCommand::TogglePause);
        }
        if ui
            .button("step")
            .on_hover_text("S: one advection step")
            .clicked()
        {
            send(SandboxCommand::Step);
        }
        if ui.button("reset").on_hover_text("R").clicked() {
            send(SandboxCommand::Reset);
        }
    });
    let status = match &frame.status {
        SimStatus::Running => "running".to_string(),
        SimStatus::Paused => "paused".into(),
        SimStatus::Finished => "finished (end_time reached)".into(),
        SimStatus::Failed(m) => format!("stopped: {m}"),
    };
    ui.label(format!(
        "t = {:.4} / {} s, {} steps — {status}",
        frame.time, frame.end_time, frame.advection_steps
    ));
    let mut speed = frame.speed_target;
    ui.horizontal(|ui| {
        ui.label("speed");
        if ui
            .add(
                egui::Slider::new(&mut speed, 0.001..=4.0)
                    .logarithmic(true)
                    .suffix("× real time"),
            )
            .changed()
        {
            send(SandboxCommand::SetSpeed(speed));
        }
    });
    let achieved = frame.diagnostics.achieved_speed;
    if frame.running() {
        let slow = achieved < 0.9 * frame.speed_target;
        ui.colored_label(
            if slow {
                egui::Color32::from_rgb(255, 200, 90)
            } else {
                egui::Color32::LIGHT_GREEN
            },
            if slow {
                format!("achieved {achieved:.3}× — slower than wanted (the machine's limit)")
            } else {
                format!("achieved {achieved:.3}×")
            },
        );
    }
    device_row(ui, frame, send);
}

/// What runs the simulation, and a switch to the other device (the state carries over).
fn device_row(ui: &mut egui::Ui, frame: &Frame, send: &mut impl FnMut(SandboxCommand)) {
    use crate::sim::device::DeviceKind;
    ui.horizontal_wrapped(|ui| {
        ui.label(&frame.device);
        let on_gpu = frame.device.starts_with("GPU");
        let (label, kind) = if on_gpu {
            ("use the CPU", DeviceKind::Cpu)
        } else {
            ("try the GPU", DeviceKind::Gpu)
        };
        if ui
            .small_button(label)
            .on_hover_text("rebuilds the run on the other device, carrying its state")
            .clicked()
        {
            send(SandboxCommand::SetDevice(kind));
        }
    });
}
