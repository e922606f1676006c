//! Checkpoints: the complete core state of a run (particles with their rates, clock, solid
//! offsets, probe series, frame log) in one file, written atomically, so a run killed at any
//! moment keeps the previous checkpoint and `sluice run --resume DIR` continues bitwise-identically.
//!
//! Layout: `SLUICECK` magic, u64 length of a JSON header, the header, then the particle arrays as
//! little-endian 32-bit values in the core's (cell-sorted) order.

use super::export::ExportLog;
use super::files::write_atomic;
use crate::core::particles::Kind;
use crate::core::vector::{Mat, Vect};
use crate::sim::sets::ActiveScene;
use crate::sim::probes::{Probe, ProbeClock, ProbeSeries};
use crate::sim::state::{SimClock, SphState};
use bevy::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;

const MAGIC: &[u8; 8] = b"SLUICECK";
/// The file name of the latest checkpoint in a run's output directory.
pub const FILE: &str = "checkpoint.bin";

#[derive(Serialize, Deserialize)]
struct Header {
    version: u32,
    dimension: usize,
    /// The scene as run (overrides applied), in RON.
    scene: String,
    clock: SimClock,
    initial_energy: Option<f64>,
    solid_offsets: Vec<Vec<f32>>,
    probe_next: f64,
    /// (probe name, times, rows)
    probes: Vec<(String, Vec<f64>, Vec<Vec<f64>>)>,
    frames: Vec<(f64, String)>,
    next_frame: f64,
    particles: usize,
}

fn put(out: &mut Vec<u8>, v: f32) {
    out.extend_from_slice(&v.to_le_bytes());
}

/// Writes the app's state to `dir/checkpoint.bin` (atomically).
pub fn write<const D: usize>(world: &mut World, dir: &Path) -> std::io::Result<()> {
    write_atomic(&dir.join(FILE), &encode::<D>(world)?)
}

/// The app's state as checkpoint bytes (the sandbox keeps them in memory to carry a running
/// simulation across a rebuild of its schedule).
pub fn encode<const D: usize>(world: &mut World) -> std::io::Result<Vec<u8>> {
    let mut q = world.query::<(&Probe, &ProbeSeries)>();
    let probes = q
        .iter(world)
        .map(|(p, s)| (p.spec.name().to_owned(), s.times.clone(), s.rows.clone()))
        .collect();
    let st = world.resource::<SphState<D>>();
    let log = world
        .get_resource::<ExportLog>()
        .cloned()
        .unwrap_or_default();
    let header = Header {
        version: 2,
        dimension: D,
        scene: crate::scene::to_ron(&world.resource::<ActiveScene>().0),
        clock: world.resource::<SimClock>().clone(),
        initial_energy: st.initial_energy,
        solid_offsets: st.solid_offsets.iter().map(|o| o.0.to_vec()).collect(),
        probe_next: world.resource::<ProbeClock>().next,
        probes,
        frames: log.frames,
        next_frame: log.next_frame,
        particles: st.particles.len(),
    };
    let json = serde_json::to_vec(&header).map_err(std::io::Error::other)?;
    let p = &st.particles;
    let mut out = Vec::with_capacity(json.len() + p.len() * (16 + 4 * D * (4 + D)) * 4);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(json.len() as u64).to_le_bytes());
    out.extend_from_slice(&json);
    for i in 0..p.len() {
        for v in [p.pos[i], p.vel[i], p.acc[i], p.acc_prior[i]] {
            v.0.iter().for_each(|&x| put(&mut out, x));
        }
        for x in [
            p.rho[i], p.pressure[i], p.c[i], p.energy[i], p.mass[i], p.drho[i], p.energy_rate[i], p.h[i], p.omega[i],
        ] {
            put(&mut out, x);
        }
        p.correction[i]
            .0
            .iter()
            .flatten()
            .for_each(|&x| put(&mut out, x));
        let kind: i32 = match p.kind[i] {
            Kind::Fluid => -1,
            Kind::Boundary(o) => o as i32,
        };
        out.extend_from_slice(&kind.to_le_bytes());
        out.extend_from_slice(&p.id[i].to_le_bytes());
    }
    Ok(out)
}

/// A checkpoint read back: the scene to rebuild the app from, and the state to put into it.
pub struct Checkpoint {
    pub scene: crate::scene::SceneSpec,
    header: Header,
    data: Vec<u8>,
}

/// Reads `dir/checkpoint.bin`.
pub fn read(dir: &Path) -> Result<Checkpoint, String> {
    let path = dir.join(FILE);
    let bytes = std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    decode(bytes, &path)
}

/// Checkpoint bytes read back; `path` names their origin in messages.
pub fn decode(bytes: Vec<u8>, path: &Path) -> Result<Checkpoint, String> {
    if bytes.len() < 16 || &bytes[..8] != MAGIC {
        return Err(format!("{} is not a Sluice checkpoint", path.display()));
    }
    let len = u64::from_le_bytes(bytes[8..16].try_into().expect("8 bytes")) as usize;
    let header: Header = serde_json::from_slice(
        bytes
            .get(16..16 + len)
            .ok_or("truncated checkpoint header")?,
    )
    .map_err(|e| format!("{}: bad checkpoint header: {e}", path.display()))?;
    if header.version != 2 {
        return Err(format!(
            "{}: checkpoint format {} (this build reads format 2, which adds smoothing lengths)",
            path.display(),
            header.version
        ));
    }
    let scene = crate::scene::parse_scene(&header.scene, path, &[]).map_err(|e| e.to_string())?;
    Ok(Checkpoint {
        scene,
        data: bytes[16 + len..].to_vec(),
        header,
    })
}

impl Checkpoint {
    /// Puts the saved state into an app built from `self.scene` (before its first update).
    pub fn restore<const D: usize>(self, world: &mut World) -> Result<(), String> {
        let h = self.header;
        let n = h.particles;
        let per = 4 * (4 * D + 9 + D * D + 2);
        if h.dimension != D || self.data.len() != n * per {
            return Err(format!(
                "checkpoint holds {} bytes of particle data, expected {}",
                self.data.len(),
                n * per
            ));
        }
        let mut at = 0usize;
        let mut f = || {
            let v = f32::from_le_bytes(self.data[at..at + 4].try_into().expect("4 bytes"));
            at += 4;
            v
        };
        let mut st = world.resource_mut::<SphState<D>>();
        if st.particles.len() != n {
            return Err(format!(
                "the scene builds {} particles, the checkpoint holds {n}",
                st.particles.len()
            ));
        }
        let mut p = std::mem::take(&mut st.particles);
        // Wall normals are geometry, not state: carried over by particle id.
        let mut normal_of_id = vec![Vect::<D>::ZERO; n];
        for (k, &id) in p.id.iter().enumerate() {
            normal_of_id[id as usize] = p.normal[k];
        }
        for i in 0..n {
            let mut vects = [Vect::<D>::ZERO; 4];
            for v in vects.iter_mut() {
                for k in 0..D {
                    v[k] = f();
                }
            }
            [p.pos[i], p.vel[i], p.acc[i], p.acc_prior[i]] = vects;
            p.rho[i] = f();
            p.pressure[i] = f();
            p.c[i] = f();
            p.energy[i] = f();
            p.mass[i] = f();
            p.drho[i] = f();
            p.energy_rate[i] = f();
            p.h[i] = f();
            p.omega[i] = f();
            let mut m = Mat::<D>::ZERO;
            for row in m.0.iter_mut() {
                for x in row.iter_mut() {
                    *x = f();
                }
            }
            p.correction[i] = m;
            let kind = f().to_bits() as i32;
            p.kind[i] = if kind < 0 {
                Kind::Fluid
            } else {
                Kind::Boundary(kind as u16)
            };
            p.id[i] = f().to_bits();
            p.normal[i] = normal_of_id[p.id[i] as usize];
        }
        for (k, &id) in p.id.iter().enumerate() {
            st.slot_of_id[id as usize] = k as u32;
        }
        st.particles = p;
        // The app may run a different set of effects than the one that saved (the sandbox
        // toggles effects by rebuilding from a checkpoint): what an absent effect wrote goes.
        let effects = world.resource::<ActiveScene>().0.effects.clone();
        let mut st = world.resource_mut::<SphState<D>>();
        crate::sim::effects::clear_data_of_absent_effects(&mut st, &effects);
        st.initial_energy = h.initial_energy;
        for (o, saved) in st.solid_offsets.iter_mut().zip(&h.solid_offsets) {
            *o = Vect::from_slice(&saved.iter().map(|&x| x as f64).collect::<Vec<_>>());
        }
        *world.resource_mut::<SimClock>() = h.clock;
        world.resource_mut::<ProbeClock>().next = h.probe_next;
        if let Some(mut log) = world.get_resource_mut::<ExportLog>() {
            log.frames = h.frames;
            log.next_frame = h.next_frame;
        }
        world.insert_resource(crate::sim::probes::RestoredProbes(h.probes));
        Ok(())
    }
}

pub use crate::sim::state::state_hash;
