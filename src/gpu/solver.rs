//! The GPU solver: device buffers of the particle state, one pipeline per pass, and the stages
//! the systems call (bin, density summation, correction, viscosity, a sub-step, the step limits).
//! The state stays on the device; [`GpuSolver::download`] brings it back for output and probes.

use super::GpuError;
use super::device::{AdapterReport, open};
use super::layout::{Lattice, Params, overrides, put_back_band, solid_records};
use crate::core::particles::Particles;
use crate::core::scheme::Scheme;
use crate::geometry::solid::SolidInfo;
use crate::sim::device::DeviceMeasure;
use wgpu::util::DeviceExt;

const GROUP: u32 = 64;
/// Workgroups per dispatch row: a dispatch wider than the API's 65,535 wraps into rows.
const ROW: u32 = 65_535;

/// The pair passes of src/gpu/sph.wgsl `pairs`, by its PASS constant.
#[derive(Clone, Copy)]
enum PairPass {
    Momentum = 0,
    Continuity = 1,
    Correction = 2,
    Viscosity = 3,
    Summation = 4,
}

pub(super) struct Buffers {
    pub(super) params: wgpu::Buffer,
    pub(super) x: wgpu::Buffer,
    pub(super) v: wgpu::Buffer,
    pub(super) s: wgpu::Buffer,
    pub(super) a: wgpu::Buffer,
    pub(super) ap: wgpu::Buffer,
    pub(super) nrm: wgpu::Buffer,
    pub(super) x0: wgpu::Buffer,
    pub(super) b: wgpu::Buffer,
    pub(super) keys: [wgpu::Buffer; 2],
    pub(super) vals: [wgpu::Buffer; 2],
    pub(super) reduce: wgpu::Buffer,
    pub(super) ki: wgpu::Buffer,
    pub(super) tmp: wgpu::Buffer,
}

pub struct GpuSolver {
    pub(super) device: wgpu::Device,
    pub(super) queue: wgpu::Queue,
    pub adapter: AdapterReport,
    pub(super) n: u32,
    params: Params,
    pub(super) buf: Buffers,
    sph: wgpu::BindGroup,
    pairs: Vec<wgpu::ComputePipeline>,
    stage: std::collections::HashMap<&'static str, wgpu::ComputePipeline>,
    sort_passes: Vec<wgpu::BindGroup>,
    sort_pipes: [wgpu::ComputePipeline; 3],
    blocks: u32,
    /// One gather per evolving array, and the array it writes back to.
    gathers: Vec<(wgpu::BindGroup, wgpu::Buffer)>,
    gather_pipe: wgpu::ComputePipeline,
    /// Bytes moved between host and device (uploads and downloads), for the bench's share.
    pub transfer_bytes: u64,
    pub transfer_seconds: f64,
}

fn storage(device: &wgpu::Device, label: &str, bytes: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.max(16),
        usage: wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_SRC
            | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

impl GpuSolver {
    /// Opens the device and uploads the particles (already binned or not: the first
    /// [`Self::bin`] sorts them). Fails with the reason when there is no usable adapter.
    pub fn new<const D: usize>(
        parts: &Particles<D>,
        scheme: &Scheme<D>,
        solids: &[SolidInfo<D>],
        dx: f32,
        gravity: bool,
    ) -> Result<Self, GpuError> {
        let (device, queue, adapter) = open()?;
        let n = parts.len() as u32;
        // The largest buffer, the correction rows, must fit one binding.
        let largest = 48 * n as u64;
        let limits = device.limits();
        let most = (limits.max_storage_buffer_binding_size as u64).min(limits.max_buffer_size);
        if largest > most {
            return Err(GpuError::Limits(format!(
                "{} particles need a {largest}-byte buffer; {} binds at most {most}",
                n, adapter.name
            )));
        }
        let lattice = Lattice::around(&parts.pos, scheme.kernel.support());
        let mut params = Params::new(scheme, n, &lattice, solids.len() as u32);
        params.put_back_band = put_back_band(dx);
        let records = solid_records(solids);
        let v4 = 16 * n as u64;
        let buf = Buffers {
            params: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("params"),
                contents: bytemuck::bytes_of(&params),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            }),
            x: storage(&device, "x", v4),
            v: storage(&device, "v", v4),
            s: storage(&device, "s", v4),
            a: storage(&device, "a", v4),
            ap: storage(&device, "ap", v4),
            nrm: storage(&device, "normal", v4),
            x0: storage(&device, "x0", v4),
            b: storage(&device, "correction", 3 * v4),
            keys: [storage(&device, "keys", 4 * n as u64), storage(&device, "keys2", 4 * n as u64)],
            vals: [storage(&device, "vals", 4 * n as u64), storage(&device, "vals2", 4 * n as u64)],
            reduce: storage(&device, "reduce", 32),
            ki: storage(&device, "kind_id", v4),
            tmp: storage(&device, "tmp", v4),
        };
        let cells = storage(&device, "cell_start", 4 * lattice.cells() as u64);
        let cell_end = storage(&device, "cell_end", 4 * lattice.cells() as u64);
        let solid_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("solids"),
            contents: if records.is_empty() {
                &[0u8; 48]
            } else {
                bytemuck::cast_slice(&records)
            },
            usage: wgpu::BufferUsages::STORAGE,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("sph"),
            source: wgpu::ShaderSource::Wgsl(include_str!("sph.wgsl").into()),
        });
        let bgl = super::bind::layout(&device, &[false; 15]);
        let sph = super::bind::group(
            &device,
            &bgl,
            &[
                &buf.params, &buf.x, &buf.v, &buf.s, &buf.a, &buf.ap, &buf.nrm, &buf.x0, &buf.b,
                &cells, &cell_end, &buf.keys[0], &buf.vals[0], &buf.reduce, &solid_buf, &buf.ki,
            ],
        );
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("sph"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let base = overrides(scheme, gravity);
        let pipeline = |entry: &str, extra: Option<(&'static str, f64)>| {
            let mut constants = base.clone();
            constants.extend(extra);
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: Some(&layout),
                module: &module,
                entry_point: Some(entry),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &constants,
                    zero_initialize_workgroup_memory: true,
                },
                cache: None,
            })
        };
        let pairs = (0..5)
            .map(|p| pipeline("pairs", Some(("PASS", p as f64))))
            .collect();
        let mut stage = std::collections::HashMap::new();
        for entry in [
            "take_summed_density",
            "half_kick_density_and_pressure",
            "kick_velocity_half_drift",
            "half_kick_density_half_drift",
            "measure",
            "cell_keys",
            "clear_cells",
            "cell_ranges",
        ] {
            stage.insert(entry, pipeline(entry, None));
        }
        let (sort_passes, sort_pipes, blocks) = super::sort::build(&device, &buf.keys, &buf.vals, n);
        let (gathers, gather_pipe) = super::sort::gathers(
            &device,
            n,
            &buf.vals[0],
            &buf.tmp,
            &[&buf.x, &buf.v, &buf.s, &buf.a, &buf.nrm, &buf.ki],
        );
        let mut solver = Self {
            device,
            queue,
            adapter,
            n,
            params,
            buf,
            sph,
            pairs,
            stage,
            sort_passes,
            sort_pipes,
            blocks,
            gathers,
            gather_pipe,
            transfer_bytes: 0,
            transfer_seconds: 0.0,
        };
        solver.upload(parts);
        solver.clear_reduce();
        Ok(solver)
    }

    fn dispatch(&self, pass: &mut wgpu::ComputePass, pipe: &wgpu::ComputePipeline, items: u32) {
        let groups = items.div_ceil(GROUP).max(1);
        pass.set_pipeline(pipe);
        pass.set_bind_group(0, &self.sph, &[]);
        pass.dispatch_workgroups(groups.min(ROW), groups.div_ceil(ROW), 1);
    }

    fn run(&self, steps: &[(&wgpu::ComputePipeline, u32)]) {
        let mut enc = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&Default::default());
            for (pipe, items) in steps {
                self.dispatch(&mut pass, pipe, *items);
            }
        }
        self.queue.submit([enc.finish()]);
    }

    fn pair_pass(&self, p: PairPass) -> &wgpu::ComputePipeline {
        &self.pairs[p as usize]
    }

    /// Bin: cell keys, the stable radix sort, every evolving array gathered into cell order, the
    /// cells' ranges, and the frozen geometry positions.
    pub fn bin(&mut self) {
        let mut enc = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&Default::default());
            self.dispatch(&mut pass, &self.stage["cell_keys"], self.n);
            for group in &self.sort_passes {
                for (pipe, groups) in [
                    (&self.sort_pipes[0], self.blocks),
                    (&self.sort_pipes[1], 1),
                    (&self.sort_pipes[2], self.blocks),
                ] {
                    pass.set_pipeline(pipe);
                    pass.set_bind_group(0, group, &[]);
                    pass.dispatch_workgroups(groups, 1, 1);
                }
            }
        }
        let bytes = 16 * self.n as u64;
        for (group, dst) in &self.gathers {
            {
                let mut pass = enc.begin_compute_pass(&Default::default());
                pass.set_pipeline(&self.gather_pipe);
                pass.set_bind_group(0, group, &[]);
                let groups = self.n.div_ceil(GROUP).max(1);
                pass.dispatch_workgroups(groups.min(ROW), groups.div_ceil(ROW), 1);
            }
            enc.copy_buffer_to_buffer(&self.buf.tmp, 0, dst, 0, bytes);
        }
        enc.copy_buffer_to_buffer(&self.buf.x, 0, &self.buf.x0, 0, bytes);
        {
            let mut pass = enc.begin_compute_pass(&Default::default());
            self.dispatch(&mut pass, &self.stage["clear_cells"], self.params.n_cells);
            self.dispatch(&mut pass, &self.stage["cell_ranges"], self.n);
        }
        self.queue.submit([enc.finish()]);
    }

    /// Density by kernel summation (DensityReinitialisation), then p and c.
    pub fn reinitialise_density(&mut self) {
        self.run(&[
            (self.pair_pass(PairPass::Summation), self.n),
            (&self.stage["take_summed_density"], self.n),
        ]);
    }

    /// Kernel gradient correction matrices (KernelCorrection).
    pub fn correct_kernel(&mut self) {
        self.run(&[(self.pair_pass(PairPass::Correction), self.n)]);
    }

    /// The viscous acceleration held over the step (Viscosity).
    pub fn viscosity(&mut self) {
        self.run(&[(self.pair_pass(PairPass::Viscosity), self.n)]);
    }

    fn set_dt(&mut self, dt: f32) {
        self.params.dt = dt;
        self.queue
            .write_buffer(&self.buf.params, 0, bytemuck::bytes_of(&self.params));
    }

    /// ρ += ½Δt·dρ/dt, then p and c.
    pub fn half_kick_density_and_pressure(&mut self, dt: f32) {
        self.set_dt(dt);
        self.run(&[(&self.stage["half_kick_density_and_pressure"], self.n)]);
    }

    /// dv/dt from the interface pressure (and gravity, when the scene names it).
    pub fn momentum(&mut self) {
        self.run(&[(self.pair_pass(PairPass::Momentum), self.n)]);
    }

    /// v += Δt·dv/dt, x += ½Δt·v.
    pub fn kick_velocity_half_drift(&mut self, dt: f32) {
        self.set_dt(dt);
        self.run(&[(&self.stage["kick_velocity_half_drift"], self.n)]);
    }

    /// dρ/dt from the interface velocity, with the new velocities.
    pub fn continuity(&mut self) {
        self.run(&[(self.pair_pass(PairPass::Continuity), self.n)]);
    }

    /// ρ += ½Δt·dρ/dt, x += ½Δt·v, the put-back net.
    pub fn half_kick_density_half_drift(&mut self, dt: f32) {
        self.set_dt(dt);
        self.run(&[(&self.stage["half_kick_density_half_drift"], self.n)]);
    }

    fn clear_reduce(&mut self) {
        // Max slots start at 0 (+0.0), the bad slot at u32::MAX (none).
        let init: [u32; 8] = [0, 0, u32::MAX, 0, 0, 0, 0, 0];
        self.queue
            .write_buffer(&self.buf.reduce, 0, bytemuck::cast_slice(&init));
    }

    /// The step limits' maxima over fluid particles, the guard's first bad particle, and the
    /// put-backs since the last call: one small read-back.
    pub fn measure(&mut self) -> DeviceMeasure {
        self.run(&[(&self.stage["measure"], self.n)]);
        let src = self.buf.reduce.clone();
        let bytes = self.read(&src, 32);
        let r: &[u32] = bytemuck::cast_slice(&bytes);
        // The deepest crossing in metres here; the caller divides by the spacing.
        let m = DeviceMeasure {
            max_speed: f32::from_bits(r[0]),
            max_signal: f32::from_bits(r[1]),
            bad: r[2] != u32::MAX,
            put_backs: r[3] as u64,
            deepest: f32::from_bits(r[4]),
        };
        self.clear_reduce();
        m
    }

    /// Bytes the device holds per particle (every buffer above, over the particle count).
    pub fn bytes_per_particle(&self) -> f64 {
        // x, v, s, a, ap, normal, x0, kind_id, tmp: 16 B each; correction 48 B; two key and two
        // index arrays 4 B each; the sort's histogram 4 B (256 digits a block of 256); the cells'
        // two ranges are per cell.
        let per = 9.0 * 16.0 + 48.0 + 16.0 + 4.0;
        per + 8.0 * self.params.n_cells as f64 / self.n.max(1) as f64
    }
}
