//! Moving the particle state between host and device: the upload at the start (and on a
//! resumed checkpoint), the read-backs of the step limits and of the whole state for output.

use super::solver::{Buffers, GpuSolver};
use crate::core::particles::{Kind, Particles};
use crate::core::vector::{Mat, Vect};

fn vec4s<const D: usize>(v: &[Vect<D>], w: impl Fn(usize) -> f32) -> Vec<[f32; 4]> {
    v.iter()
        .enumerate()
        .map(|(i, x)| {
            let mut o = [0.0; 4];
            o[..D].copy_from_slice(&x.0);
            o[3] = w(i);
            o
        })
        .collect()
}

fn kind_code(k: Kind) -> u32 {
    match k {
        Kind::Boundary(o) => o as u32,
        _ => 0xFFFF,
    }
}

impl GpuSolver {
    /// Copies the particle state to the device.
    pub fn upload<const D: usize>(&mut self, p: &Particles<D>) {
        let t0 = std::time::Instant::now();
        let q = &self.queue;
        let b = &self.buf;
        let mut write = |buf: &wgpu::Buffer, data: &[[f32; 4]]| {
            q.write_buffer(buf, 0, bytemuck::cast_slice(data));
            self.transfer_bytes += 16 * data.len() as u64;
        };
        write(&b.x, &vec4s(&p.pos, |i| p.mass[i]));
        write(&b.x0, &vec4s(&p.pos, |i| p.mass[i]));
        write(&b.v, &vec4s(&p.vel, |_| 0.0));
        let s: Vec<[f32; 4]> = (0..p.len()).map(|i| [p.rho[i], p.pressure[i], p.c[i], 0.0]).collect();
        write(&b.s, &s);
        write(&b.a, &vec4s(&p.acc, |i| p.drho[i]));
        write(&b.ap, &vec4s(&p.acc_prior, |_| 0.0));
        write(&b.nrm, &vec4s(&p.normal, |_| 0.0));
        let rows: Vec<[f32; 4]> = p
            .correction
            .iter()
            .flat_map(|m| {
                (0..3).map(move |r| {
                    let mut o = [0.0; 4];
                    for c in 0..D {
                        o[c] = if r < D { m.0[r][c] } else { 0.0 };
                    }
                    if r >= D {
                        o[r] = 1.0;
                    }
                    o
                })
            })
            .collect();
        write(&b.b, &rows);
        let ki: Vec<[u32; 4]> = (0..p.len()).map(|i| [kind_code(p.kind[i]), p.id[i], 0, 0]).collect();
        q.write_buffer(&b.ki, 0, bytemuck::cast_slice(&ki));
        self.transfer_bytes += 16 * ki.len() as u64;
        q.submit([]);
        self.transfer_seconds += t0.elapsed().as_secs_f64();
    }

    pub(super) fn read(&mut self, src: &wgpu::Buffer, bytes: u64) -> Vec<u8> {
        let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("staging"),
            size: bytes,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut enc = self.device.create_command_encoder(&Default::default());
        enc.copy_buffer_to_buffer(src, 0, &staging, 0, bytes);
        self.queue.submit([enc.finish()]);
        let slice = staging.slice(..);
        slice.map_async(wgpu::MapMode::Read, |r| r.expect("map a staging buffer"));
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .expect("wait for the GPU");
        let out = slice.get_mapped_range().to_vec();
        staging.unmap();
        out
    }

    fn read_vec4(&mut self, which: fn(&Buffers) -> &wgpu::Buffer, rows: u64) -> Vec<[f32; 4]> {
        let src = which(&self.buf).clone();
        let bytes = self.read(&src, 16 * rows);
        self.transfer_bytes += 16 * rows;
        bytemuck::cast_slice(&bytes).to_vec()
    }

    /// Brings the state back into `p` in the device's order (`p` is permuted to it by id; what
    /// the device does not evolve — mass, kind, normals — follows its particle).
    pub fn download<const D: usize>(&mut self, p: &mut Particles<D>, slot_of_id: &mut [u32]) {
        let t0 = std::time::Instant::now();
        let n = self.n as u64;
        let ki_bytes = {
            let src = self.buf.ki.clone();
            self.read(&src, 16 * n)
        };
        let ki: &[[u32; 4]] = bytemuck::cast_slice(&ki_bytes);
        let order: Vec<u32> = ki.iter().map(|k| slot_of_id[k[1] as usize]).collect();
        p.permute(&order);
        let x = self.read_vec4(|b| &b.x, n);
        let v = self.read_vec4(|b| &b.v, n);
        let s = self.read_vec4(|b| &b.s, n);
        let a = self.read_vec4(|b| &b.a, n);
        let ap = self.read_vec4(|b| &b.ap, n);
        let b = self.read_vec4(|b| &b.b, 3 * n);
        let take = |q: &[f32; 4]| {
            let mut o = Vect::<D>::ZERO;
            o.0.copy_from_slice(&q[..D]);
            o
        };
        for i in 0..p.len() {
            p.pos[i] = take(&x[i]);
            p.vel[i] = take(&v[i]);
            p.rho[i] = s[i][0];
            p.pressure[i] = s[i][1];
            p.c[i] = s[i][2];
            p.acc[i] = take(&a[i]);
            p.drho[i] = a[i][3];
            p.acc_prior[i] = take(&ap[i]);
            let mut m = Mat::<D>::ZERO;
            for r in 0..D {
                m.0[r].copy_from_slice(&b[3 * i + r][..D]);
            }
            p.correction[i] = m;
            slot_of_id[p.id[i] as usize] = i as u32;
        }
        self.transfer_seconds += t0.elapsed().as_secs_f64();
    }

}
