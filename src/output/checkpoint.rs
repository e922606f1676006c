//! Checkpoints: the complete core state of a run (particles with their rates, clock, solid
//! offsets, probe series, frame log) in one file, written atomically, so a run killed at any
//! moment keeps the previous checkpoint and `sluice run --resume DIR` continues bitwise-identically.
//!
//! Layout: `SLUICECK` magic, u64 length of a JSON header, the header, then one record per
//! particle (`core::record`, little-endian 32-bit words) in the core's (cell-sorted) order. A
//! run split across ranks writes one file per rank (`checkpoint_rK.bin`) with the particles
//! that rank owns and the slabs' cuts, and resumes on the same rank count.

use super::export::ExportLog;
use super::files::write_atomic;
use crate::core::record::record_len;
use crate::core::vector::Vect;
use crate::parallel::Decomposition;
use crate::sim::probes::{Probe, ProbeClock, ProbeSeries};
use crate::sim::sets::ActiveScene;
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
    /// A split run's rank: this file holds the particles it owns, and the slabs' cuts.
    #[serde(default)]
    split: Option<SplitPart>,
}

#[derive(Serialize, Deserialize, Clone, Debug)]
struct SplitPart {
    rank: usize,
    ranks: usize,
    cuts: Vec<usize>,
}

/// 4: particle records carry the eddy viscosity.
const VERSION: u32 = 4;

/// The checkpoint file of `rank` of a run split across ranks (each writes its own), or of the
/// whole run.
pub fn file_name(rank: Option<usize>) -> String {
    match rank {
        Some(r) => format!("checkpoint_r{r}.bin"),
        None => FILE.to_string(),
    }
}

/// Whether `name` is a checkpoint file a run writes (whole or per rank).
pub fn is_checkpoint_file(name: &str) -> bool {
    name == FILE || (name.starts_with("checkpoint_r") && name.ends_with(".bin"))
}

/// Writes the app's state to its checkpoint file in `dir` (atomically): `checkpoint.bin`, or
/// each rank's `checkpoint_rK.bin` in a split run.
pub fn write<const D: usize>(world: &mut World, dir: &Path) -> std::io::Result<()> {
    let rank = world.get_resource::<Decomposition>().map(|d| d.rank());
    write_atomic(&dir.join(file_name(rank)), &encode::<D>(world)?)
}

/// The app's state as checkpoint bytes (the sandbox keeps them in memory to carry a running
/// simulation across a rebuild of its schedule). The particles are whole records
/// (`core::record`), in the core's order; a split run's rank saves the ones it owns.
pub fn encode<const D: usize>(world: &mut World) -> std::io::Result<Vec<u8>> {
    crate::sim::host_copy::sync_to_host::<D>(world);
    let mut q = world.query::<(&Probe, &ProbeSeries)>();
    let probes = q
        .iter(world)
        .map(|(p, s)| (p.spec.name().to_owned(), s.times.clone(), s.rows.clone()))
        .collect();
    let st = world.resource::<SphState<D>>();
    let split = world.get_resource::<Decomposition>();
    let log = world
        .get_resource::<ExportLog>()
        .cloned()
        .unwrap_or_default();
    let p = &st.particles;
    let mut words = Vec::with_capacity(p.len() * record_len(D));
    for i in (0..p.len()).filter(|&i| split.is_none_or(|d| d.owns(i))) {
        p.write_record(i, &mut words);
    }
    let header = Header {
        version: VERSION,
        dimension: D,
        scene: crate::scene::to_ron(&world.resource::<ActiveScene>().0),
        clock: world.resource::<SimClock>().clone(),
        initial_energy: st.initial_energy,
        solid_offsets: st.solid_offsets.iter().map(|o| o.0.to_vec()).collect(),
        probe_next: world.resource::<ProbeClock>().next,
        probes,
        frames: log.frames,
        next_frame: log.next_frame,
        particles: words.len() / record_len(D),
        split: split.map(|d| SplitPart {
            rank: d.rank(),
            ranks: d.comm.size(),
            cuts: d.slabs.cuts.clone(),
        }),
    };
    let json = serde_json::to_vec(&header).map_err(std::io::Error::other)?;
    let mut out = Vec::with_capacity(16 + json.len() + 4 * words.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(json.len() as u64).to_le_bytes());
    out.extend_from_slice(&json);
    for w in words {
        out.extend_from_slice(&w.to_bits().to_le_bytes());
    }
    Ok(out)
}

/// A checkpoint read back: the scene to rebuild the app from, and the state to put into it.
pub struct Checkpoint {
    pub scene: crate::scene::SceneSpec,
    header: Header,
    data: Vec<u8>,
}

/// Reads the checkpoint in `dir`: the whole run's, or rank `which.0`'s of a run split across
/// `which.1` ranks (refused if it was written by another rank count).
pub fn read(dir: &Path, which: Option<(usize, usize)>) -> Result<Checkpoint, String> {
    let path = dir.join(file_name(which.map(|w| w.0)));
    let bytes = std::fs::read(&path).map_err(|e| {
        let hint = match which {
            Some((_, n)) if dir.join(FILE).exists() => format!(
                " ({} holds a checkpoint of a run that was not split; resume it without mpirun, \
                 not on {n} ranks)",
                dir.display()
            ),
            None if dir.join(file_name(Some(0))).exists() => format!(
                " ({} holds the checkpoints of a split run: resume it under mpirun with as \
                 many ranks as wrote them)",
                dir.display()
            ),
            _ => String::new(),
        };
        format!("cannot read {}: {e}{hint}", path.display())
    })?;
    let ck = decode(bytes, &path)?;
    if let (Some((rank, n)), Some(part)) = (which, &ck.header.split)
        && (part.ranks != n || part.rank != rank)
    {
        return Err(format!(
            "{} was written by rank {} of {}; this is rank {rank} of {n}: resume on {} ranks",
            path.display(),
            part.rank,
            part.ranks,
            part.ranks
        ));
    }
    Ok(ck)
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
    if header.version != VERSION {
        return Err(format!(
            "{}: checkpoint format {} (this build reads format {VERSION}: whole particle records, \
             split runs per rank)",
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
        let len = record_len(D);
        if h.dimension != D || self.data.len() != 4 * n * len {
            return Err(format!(
                "checkpoint holds {} bytes of particle data, expected {}",
                self.data.len(),
                4 * n * len
            ));
        }
        let words: Vec<f32> = self
            .data
            .chunks_exact(4)
            .map(|b| f32::from_bits(u32::from_le_bytes(b.try_into().expect("4 bytes"))))
            .collect();
        let mut p = crate::core::particles::Particles::<D>::default();
        for rec in words.chunks(len) {
            p.push_record(rec);
        }
        match (h.split, world.contains_resource::<Decomposition>()) {
            (None, false) => {
                let mut st = world.resource_mut::<SphState<D>>();
                if st.particles.len() != n {
                    return Err(format!(
                        "the scene builds {} particles, the checkpoint holds {n}",
                        st.particles.len()
                    ));
                }
                for (k, &id) in p.id.iter().enumerate() {
                    st.slot_of_id[id as usize] = k as u32;
                }
                st.particles = p;
            }
            (Some(part), true) => {
                // This rank's owned particles and the cuts, no halo: the first step's binning
                // gathers it, as it would have after the checkpoint (no exchange here, so a
                // rank whose restore failed leaves no other waiting).
                world.resource_scope(|world, mut d: Mut<Decomposition>| {
                    let mut st = world.resource_mut::<SphState<D>>();
                    crate::parallel::halo::resume_owned(&mut st, &mut d, p, part.cuts);
                });
            }
            (Some(part), false) => {
                return Err(format!(
                    "this checkpoint is rank {}'s of a run split across {} ranks; resume it \
                     under mpirun on {} ranks",
                    part.rank, part.ranks, part.ranks
                ));
            }
            (None, true) => {
                return Err(
                    "this checkpoint is of a run that was not split; resume it without \
                            mpirun"
                        .into(),
                );
            }
        }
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
        // A run on a device continues from the restored state there.
        world.resource_scope(|world, st: Mut<SphState<D>>| {
            if let Some(mut dev) = world.get_resource_mut::<crate::sim::device::OnDevice<D>>() {
                dev.stages.upload(&st);
                dev.host_stale = false;
            }
        });
        Ok(())
    }
}

pub use crate::sim::state::state_hash;
