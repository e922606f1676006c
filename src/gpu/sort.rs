//! The host side of the stable radix sort and the reordering gathers (src/gpu/sort.wgsl,
//! src/gpu/gather.wgsl): pipelines and one bind group per digit pass, ping-ponging between two
//! key/index pairs. The pass count is even, so the result lands where it started.

use super::bind::{group, layout, pipe, uniform};

/// Digit passes of 8 bits: enough for 2³² cell keys; four passes always (an even count, and a
/// pass over all-zero digits keeps the order: the sort is stable).
const PASSES: u32 = 4;

/// The sort's bind groups (one per digit pass), its three pipelines (histogram, scan,
/// scatter) and its block count.
pub(super) fn build(
    device: &wgpu::Device,
    keys: &[wgpu::Buffer; 2],
    vals: &[wgpu::Buffer; 2],
    n: u32,
) -> (Vec<wgpu::BindGroup>, [wgpu::ComputePipeline; 3], u32) {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("sort"),
        source: wgpu::ShaderSource::Wgsl(include_str!("sort.wgsl").into()),
    });
    let bgl = layout(device, &[true, true, false, false, false]);
    let blocks = n.div_ceil(256).max(1);
    let hist = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("histogram"),
        size: 4 * 256 * blocks as u64,
        usage: wgpu::BufferUsages::STORAGE,
        mapped_at_creation: false,
    });
    let groups = (0..PASSES)
        .map(|p| {
            let (i, o) = ((p % 2) as usize, ((p + 1) % 2) as usize);
            let u = uniform(device, [n, blocks, 8 * p, 0]);
            group(device, &bgl, &[&u, &keys[i], &vals[i], &keys[o], &vals[o], &hist])
        })
        .collect();
    let pipes = ["histogram", "scan", "scatter"].map(|e| pipe(device, &bgl, &module, e));
    (groups, pipes, blocks)
}

/// One gather per array: `order` (the sorted indices) applied to the array into `tmp`, with the
/// array the caller copies `tmp` back to.
pub(super) fn gathers(
    device: &wgpu::Device,
    n: u32,
    order: &wgpu::Buffer,
    tmp: &wgpu::Buffer,
    arrays: &[&wgpu::Buffer],
) -> (Vec<(wgpu::BindGroup, wgpu::Buffer)>, wgpu::ComputePipeline) {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("gather"),
        source: wgpu::ShaderSource::Wgsl(include_str!("gather.wgsl").into()),
    });
    let bgl = layout(device, &[true, true, false]);
    let u = uniform(device, [n, 0, 0, 0]);
    let groups = arrays
        .iter()
        .map(|a| (group(device, &bgl, &[&u, order, a, tmp]), (*a).clone()))
        .collect();
    (groups, pipe(device, &bgl, &module, "gather"))
}
