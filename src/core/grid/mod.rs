//! The cell grid and the neighbour lists: particles binned into cells of the kernel support's
//! size by a counting sort (`cells`), reordered into cell order (`sort`), and each fluid
//! particle's neighbours listed with their frozen pair geometry (`neighbours`). The tests pin
//! the lists against brute force, across periodic seams, and in any subset of an anchored
//! lattice (what a run split across ranks needs).

mod cells;
mod groups;
mod neighbours;
mod sort;

pub use cells::CellGrid;
pub use groups::{
    CellGroups, Group, GroupChunk, Near, build_lists_and_groups, lane_geometry, lane_offsets,
    lane_offsets_to,
    lane_positions,
};
pub use neighbours::{ListChunk, NeighbourList, Pair, build_neighbours, build_neighbours_except};
pub use sort::{sort_by_cell, sort_by_cell_anchored};

#[cfg(test)]
mod tests;
