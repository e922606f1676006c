//! One rank's part of the particles: the ones it owns, and halo copies of the particles other
//! ranks own within one kernel support of its slab. Binning migrates particles to their new
//! owners and gathers a fresh halo; after each pair pass the halo copies are overwritten with
//! their owners' records, so every owned particle sums over exactly the neighbours, values and
//! order (the anchored grid) it would have in one process — the run is the same bit for bit.

use super::comm::{Collectives, Communicator};
use super::slabs::Slabs;
use crate::core::decompose::{REBALANCE_THRESHOLD, imbalance};
use crate::core::record::record_len;
use crate::core::vector::Vect;
use crate::sim::SphState;
use bevy::prelude::*;
use std::sync::Arc;

/// The ranks this run is split across; insert it before `SphPlugin` to split the run.
#[derive(Resource, Clone)]
pub struct Ranks(pub Arc<dyn Communicator>);

/// What the exchanges cost, summed over the run (this rank's side).
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct HaloStats {
    /// Halo refreshes (each an exchange of every halo copy's record).
    pub refreshes: u64,
    /// Bytes this rank sent in halo refreshes and halo gathers.
    pub halo_bytes: u64,
    /// Particles that changed owner at a rebinning.
    pub migrated: u64,
    /// Times the cuts were moved because the busiest rank exceeded the threshold.
    pub rebalances: u64,
    /// Halo copies held after the last rebinning.
    pub halo_particles: u64,
    /// Wall seconds inside halo exchanges and migrations: sending, and waiting for the slowest
    /// rank to arrive (so it measures the imbalance as well as the traffic).
    pub exchange_s: f64,
}

/// This rank's decomposition state.
#[derive(Resource)]
pub struct Decomposition {
    pub comm: Arc<dyn Communicator>,
    pub slabs: Slabs,
    /// Per rank: ids of the particles this rank sends as halo copies, in the order it sends.
    send_ids: Vec<Vec<u32>>,
    /// Per rank: ids of the halo copies received from it, in the order they arrive.
    recv_ids: Vec<Vec<u32>>,
    /// By array slot (valid from one rebinning to the next): a halo copy, not owned here.
    pub is_halo: Vec<bool>,
    pub stats: HaloStats,
}

impl Decomposition {
    pub fn rank(&self) -> usize {
        self.comm.rank()
    }

    /// Whether the particle in `slot` is owned by this rank.
    #[inline]
    pub fn owns(&self, slot: usize) -> bool {
        !self.is_halo.get(slot).copied().unwrap_or(false)
    }
}

/// Fluid particles per column among this rank's owned particles (the work a slab carries: the
/// pair loops run over fluid particles).
fn fluid_per_column<const D: usize>(st: &SphState<D>, slabs: &Slabs) -> Vec<u64> {
    let p = &st.particles;
    let mut counts = vec![0u64; slabs.columns];
    for i in 0..p.len() {
        if p.kind[i].is_fluid() {
            counts[slabs.column(p.pos[i][0])] += 1;
        }
    }
    counts
}

/// Splits a freshly built state (every rank built the whole scene, so all agree on it): anchors
/// the cell lattice at the scene's lowest corner, cuts the slabs, keeps this rank's particles and
/// gathers its halo. Errors when the domain is too narrow for the rank count or the scene asks
/// for what the decomposition cannot do yet.
pub fn split<const D: usize>(
    st: &mut SphState<D>,
    comm: Arc<dyn Communicator>,
) -> Result<Decomposition, String> {
    if st.scheme.adaptive() {
        return Err(
            "an adaptive smoothing length cannot be split across ranks yet: its cells \
                    grow with h, and the halo is one fixed support wide"
                .into(),
        );
    }
    let p = &st.particles;
    let (mut lo, mut hi) = (Vect::<D>::splat(f32::MAX), Vect::<D>::splat(f32::MIN));
    for &x in &p.pos {
        lo = lo.min_by_component(x);
        hi = hi.max_by_component(x);
    }
    st.lattice_anchor = Some(lo);
    let width = st.scheme.kernel.support();
    let periodic_x = st.scheme.periodic.filter(|b| b.wraps[0]);
    let origin = periodic_x.map_or(lo[0], |b| b.lo[0]);
    let mut slabs = Slabs::lattice(origin, hi[0], width, periodic_x.map(|b| b.len[0]));
    let counts = fluid_per_column(st, &slabs);
    slabs.balance(&counts, comm.size())?;
    let me = comm.rank();
    let mine: Vec<bool> = st
        .particles
        .pos
        .iter()
        .map(|x| slabs.owner(x[0]) == me)
        .collect();
    st.particles.retain(|i| mine[i]);
    let mut d = Decomposition {
        send_ids: vec![vec![]; comm.size()],
        recv_ids: vec![vec![]; comm.size()],
        comm,
        slabs,
        is_halo: vec![],
        stats: HaloStats::default(),
    };
    regather(st, &mut d);
    Ok(d)
}

/// A resumed rank: its owned particles and the cuts they were saved under, no halo yet (the
/// first binning gathers it; until then nothing reads a neighbour).
pub fn resume_owned<const D: usize>(
    st: &mut SphState<D>,
    d: &mut Decomposition,
    owned: crate::core::particles::Particles<D>,
    cuts: Vec<usize>,
) {
    for (k, &id) in owned.id.iter().enumerate() {
        st.slot_of_id[id as usize] = k as u32;
    }
    st.particles = owned;
    st.copies.clear();
    d.slabs.cuts = cuts;
    d.is_halo = vec![false; st.particles.len()];
    d.send_ids.iter_mut().for_each(Vec::clear);
    d.recv_ids.iter_mut().for_each(Vec::clear);
}

/// Around owned particles only (a split): gathers the halo, sorts, lists, marks.
pub fn regather<const D: usize>(st: &mut SphState<D>, d: &mut Decomposition) {
    gather_halo(st, d);
    crate::sim::binning::rebuild_lists(st);
    mark_halo(st, d);
}

/// Bin, before the sort: drop the halo, wrap, rebalance if the loads drifted past the
/// threshold, send each particle that left this slab to its new owner, gather a fresh halo.
pub fn migrate_and_gather<const D: usize>(st: &mut SphState<D>, d: &mut Decomposition) {
    let is_halo = std::mem::take(&mut d.is_halo);
    st.particles
        .retain(|i| !is_halo.get(i).copied().unwrap_or(false));
    if let Some(b) = st.scheme.periodic {
        st.particles.pos.iter_mut().for_each(|x| *x = b.wrap(*x));
    }
    let counts = d.comm.sum_u64s(&fluid_per_column(st, &d.slabs));
    let loads: Vec<u64> = d
        .slabs
        .cuts
        .windows(2)
        .map(|w| counts[w[0]..w[1]].iter().sum())
        .collect();
    if imbalance(&loads) > REBALANCE_THRESHOLD {
        let before = d.slabs.cuts.clone();
        // Every rank holds the same global counts, so every rank cuts the same way.
        d.slabs
            .balance(&counts, d.comm.size())
            .expect("the column count does not change during a run");
        if d.slabs.cuts != before {
            d.stats.rebalances += 1;
        }
    }
    let me = d.rank();
    let len = record_len(D);
    let mut out = vec![Vec::new(); d.comm.size()];
    let p = &st.particles;
    let owner: Vec<usize> = p.pos.iter().map(|x| d.slabs.owner(x[0])).collect();
    for (i, &o) in owner.iter().enumerate() {
        if o != me {
            p.write_record(i, &mut out[o]);
        }
    }
    st.particles.retain(|i| owner[i] == me);
    let t0 = std::time::Instant::now();
    let arrived = d.comm.exchange(out);
    d.stats.exchange_s += t0.elapsed().as_secs_f64();
    for words in arrived {
        d.stats.migrated += (words.len() / len) as u64;
        for rec in words.chunks(len) {
            st.particles.push_record(rec);
        }
    }
    gather_halo(st, d);
}

/// Sends each owned particle to the ranks that need it as a halo copy; appends what arrives.
fn gather_halo<const D: usize>(st: &mut SphState<D>, d: &mut Decomposition) {
    let (me, len) = (d.rank(), record_len(D));
    let mut out = vec![Vec::new(); d.comm.size()];
    d.send_ids.iter_mut().for_each(Vec::clear);
    let p = &st.particles;
    for i in 0..p.len() {
        for r in d.slabs.halo_ranks(d.slabs.column(p.pos[i][0]), me) {
            p.write_record(i, &mut out[r]);
            d.send_ids[r].push(p.id[i]);
        }
    }
    d.stats.halo_bytes += out.iter().map(|w| 4 * w.len() as u64).sum::<u64>();
    let t0 = std::time::Instant::now();
    let received = d.comm.exchange(out);
    d.stats.exchange_s += t0.elapsed().as_secs_f64();
    let mut halo = 0;
    for (from, words) in received.into_iter().enumerate() {
        d.recv_ids[from].clear();
        for rec in words.chunks(len) {
            st.particles.push_record(rec);
            d.recv_ids[from].push(*st.particles.id.last().unwrap());
            halo += 1;
        }
    }
    d.stats.halo_particles = halo;
    st.copies = d.recv_ids.concat();
}

/// Bin, after the sort: which slots hold halo copies.
pub fn mark_halo<const D: usize>(st: &SphState<D>, d: &mut Decomposition) {
    d.is_halo = vec![false; st.particles.len()];
    for &id in d.recv_ids.iter().flatten() {
        d.is_halo[st.slot_of_id[id as usize] as usize] = true;
    }
}

/// After a pair pass: every halo copy becomes its owner's record again.
pub fn refresh<const D: usize>(st: &mut SphState<D>, d: &mut Decomposition) {
    let len = record_len(D);
    let p = &st.particles;
    let out: Vec<Vec<f32>> = d
        .send_ids
        .iter()
        .map(|ids| {
            let mut words = Vec::with_capacity(ids.len() * len);
            for &id in ids {
                p.write_record(st.slot_of_id[id as usize] as usize, &mut words);
            }
            words
        })
        .collect();
    d.stats.halo_bytes += out.iter().map(|w| 4 * w.len() as u64).sum::<u64>();
    d.stats.refreshes += 1;
    let t0 = std::time::Instant::now();
    let received = d.comm.exchange(out);
    d.stats.exchange_s += t0.elapsed().as_secs_f64();
    for (from, words) in received.iter().enumerate() {
        for (rec, &id) in words.chunks(len).zip(&d.recv_ids[from]) {
            let slot = st.slot_of_id[id as usize] as usize;
            st.particles.read_record(slot, rec);
        }
    }
}
