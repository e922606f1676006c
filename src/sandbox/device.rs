//! Which device the window's simulation runs on: the GPU where the build has it, the scene is
//! one the GPU path runs and a hardware adapter exists; the CPU otherwise, with the reason in
//! one line (the panel shows it). `--device cpu` forces the CPU, `--device gpu` the GPU even on
//! a software adapter (lavapipe: correct, slow).

use crate::session::{gpu_adapter, put_on_device};
use crate::sim::device::{DeviceFallback, DeviceKind};
use bevy::prelude::*;

pub(super) fn choose(app: &mut App, asked: Option<DeviceKind>) {
    match asked {
        Some(DeviceKind::Cpu) => {
            app.insert_resource(DeviceFallback("--device cpu".into()));
        }
        Some(DeviceKind::Gpu) => put_on_device(app, DeviceKind::Gpu),
        None => match gpu_adapter() {
            Err(why) => {
                app.insert_resource(DeviceFallback(why));
            }
            Ok((name, true)) => {
                app.insert_resource(DeviceFallback(format!(
                    "the only GPU adapter, {name}, is a software one (--device gpu to use it)"
                )));
            }
            Ok(_) => put_on_device(app, DeviceKind::Gpu),
        },
    }
}

/// The panel's line: what runs the simulation, and why not the GPU where it does not.
pub fn device_line(world: &World) -> String {
    let report = crate::session::sim(world).device_report(world);
    if report.device == "gpu" {
        return format!("GPU: {} ({})", report.adapter, report.backend);
    }
    match world.get_resource::<DeviceFallback>() {
        Some(why) => format!("CPU ({})", why.0),
        None => "CPU".into(),
    }
}
