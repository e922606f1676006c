//! Sorting the particles into cells and building what the pair loops read: neighbour lists,
//! or the cell groups of the lane loops with the lists or without them.

use super::state::SphState;
use crate::core::grid::{
    NeighbourList, build_lists_and_groups, build_neighbours_except, sort_by_cell,
    sort_by_cell_anchored,
};
use std::borrow::Cow;

/// Sort, refresh `slot_of_id`, rebuild neighbour lists. Cells hold the kernel support, or under
/// an adaptive smoothing length the largest particle's support with room to grow.
pub(crate) fn rebuild_lists<const D: usize>(st: &mut SphState<D>) {
    rebin(st);
    rebuild_neighbours(st);
}

/// Sort into cells and refresh `slot_of_id`; the neighbour lists are left to the caller.
pub(crate) fn rebin<const D: usize>(st: &mut SphState<D>) {
    let support = if st.scheme.adaptive() {
        crate::core::smoothing::cell_size_for(crate::core::smoothing::largest_h(&st.particles))
    } else {
        st.scheme.kernel.support()
    };
    let periodic = st.scheme.periodic.as_ref();
    st.grid = match st.lattice_anchor {
        Some(anchor) => sort_by_cell_anchored(&mut st.particles, support, periodic, anchor),
        None => sort_by_cell(&mut st.particles, support, periodic),
    };
    for (k, &id) in st.particles.id.iter().enumerate() {
        st.slot_of_id[id as usize] = k as u32;
    }
}

/// The particles that get no neighbour list: a split run's copies of another rank's.
fn unlisted<const D: usize>(st: &SphState<D>) -> Vec<bool> {
    let mut unlisted = vec![];
    if !st.copies.is_empty() {
        unlisted = vec![false; st.particles.len()];
        for &id in &st.copies {
            unlisted[st.slot_of_id[id as usize] as usize] = true;
        }
    }
    unlisted
}

/// The neighbour lists with their pair records, for a reader without a lane form (the set-up's
/// mass matching, the roughness diagnostic): the state's own, or where it keeps only cell
/// groups, the lists it would have stored, built from the groups' positions.
pub fn lists_with_records<const D: usize>(st: &SphState<D>) -> Cow<'_, NeighbourList<D>> {
    if st.neighbours.has_records() {
        return Cow::Borrowed(&st.neighbours);
    }
    let mut at_build = st.particles.clone();
    at_build.pos.clone_from(&st.neighbours.groups.pos);
    let mut list = NeighbourList::default();
    let kernel = &st.scheme.kernel;
    build_neighbours_except(&at_build, &st.grid, kernel, false, &unlisted(st), &mut list);
    Cow::Owned(list)
}

/// Neighbour lists from the current grid and smoothing lengths.
pub(crate) fn rebuild_neighbours<const D: usize>(st: &mut SphState<D>) {
    let unlisted = unlisted(st);
    // Where the pair loops run in lanes, the groups are built, and the lists in the same scan
    // if a pass without a lane form reads them.
    let (p, grid, kernel, list) = (
        &st.particles,
        &st.grid,
        &st.scheme.kernel,
        &mut st.neighbours,
    );
    if crate::core::lane_rates::lanes_apply(&st.scheme) {
        let store = crate::core::lane_rates::lists_stored(&st.scheme);
        build_lists_and_groups(p, grid, kernel, &unlisted, store, list);
    } else {
        build_neighbours_except(p, grid, kernel, st.scheme.adaptive(), &unlisted, list);
    }
}
