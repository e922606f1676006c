//! Finding a GPU: the adapter wgpu offers, whether it is a software one (lavapipe, llvmpipe,
//! WARP), and a device with the limits the solver's passes bind.

use super::GpuError;

/// The adapter a run used, as the summary and the bench print it.
#[derive(Clone, Debug, serde::Serialize)]
pub struct AdapterReport {
    pub name: String,
    pub backend: String,
    pub driver: String,
    /// A CPU implementation of the API (Mesa's lavapipe here): correct, not fast.
    pub software: bool,
}

/// Storage buffers one solver pass binds (src/gpu/sph.wgsl): above WebGPU's default of 8, within
/// what every desktop Vulkan, Metal and D3D12 driver offers.
const STORAGE_BUFFERS: u32 = 15;

/// The adapter a GPU run would use (a device is opened to check it works).
pub fn adapter() -> Result<AdapterReport, String> {
    open().map(|(_, _, report)| report).map_err(|e| e.to_string())
}

pub(super) fn open() -> Result<(wgpu::Device, wgpu::Queue, AdapterReport), GpuError> {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
    let adapter = bevy::tasks::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter: false,
        compatible_surface: None,
    }))
    .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
    let info = adapter.get_info();
    let report = AdapterReport {
        name: info.name.clone(),
        backend: format!("{:?}", info.backend),
        driver: format!("{} {}", info.driver, info.driver_info).trim().to_string(),
        software: info.device_type == wgpu::DeviceType::Cpu,
    };
    let have = adapter.limits();
    if have.max_storage_buffers_per_shader_stage < STORAGE_BUFFERS {
        return Err(GpuError::Limits(format!(
            "{} offers {} storage buffers per shader stage, the solver binds {STORAGE_BUFFERS}",
            report.name, have.max_storage_buffers_per_shader_stage
        )));
    }
    let limits = wgpu::Limits {
        max_storage_buffers_per_shader_stage: STORAGE_BUFFERS,
        max_storage_buffer_binding_size: have.max_storage_buffer_binding_size,
        max_buffer_size: have.max_buffer_size,
        max_compute_workgroups_per_dimension: have.max_compute_workgroups_per_dimension,
        ..wgpu::Limits::downlevel_defaults()
    };
    let (device, queue) = bevy::tasks::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("sluice"),
        required_features: wgpu::Features::empty(),
        required_limits: limits,
        ..Default::default()
    }))
    .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
    Ok((device, queue, report))
}
