//! The whole run's particles assembled from the ranks' owned ones, in id order: what the state
//! hash, a single-file summary and the tests compare, whatever the rank count.

use super::comm::Collectives;
use super::halo::Decomposition;
use crate::core::particles::Particles;
use crate::core::record::record_len;
use crate::sim::SphState;

/// This rank's owned particles (its piece of a frame), in array order.
pub fn owned<const D: usize>(p: &Particles<D>, d: &Decomposition) -> Particles<D> {
    let mut mine = p.clone();
    mine.retain(|i| d.owns(i));
    mine
}

/// Every rank's owned particles, on every rank, sorted by id.
pub fn owned_in_id_order<const D: usize>(st: &SphState<D>, d: &Decomposition) -> Particles<D> {
    let p = &st.particles;
    let mut words = Vec::new();
    for i in (0..p.len()).filter(|&i| d.owns(i)) {
        p.write_record(i, &mut words);
    }
    let mut all = Particles::<D>::default();
    for from in d.comm.all_gather(words) {
        for rec in from.chunks(record_len(D)) {
            all.push_record(rec);
        }
    }
    let mut order: Vec<u32> = (0..all.len() as u32).collect();
    order.sort_by_key(|&k| all.id[k as usize]);
    all.permute(&order);
    all
}

/// [`crate::sim::state::hash_particles`] of the whole run in id order: equal for equal runs on
/// any number of ranks.
pub fn state_hash<const D: usize>(st: &SphState<D>, d: &Decomposition) -> u64 {
    crate::sim::state::hash_particles(&owned_in_id_order(st, d))
}
