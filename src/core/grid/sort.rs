//! Reordering the particles into cell order, so that each row of neighbouring cells is one
//! contiguous index range and pair loops walk memory forward.

use super::CellGrid;
use crate::core::particles::Particles;
use crate::core::periodic::PeriodicBox;
use crate::core::vector::Vect;
use rayon::prelude::*;

/// Sorts `particles` into cell order (after wrapping them into a periodic box); returns the grid.
pub fn sort_by_cell<const D: usize>(
    particles: &mut Particles<D>,
    cell_size: f32,
    periodic: Option<&PeriodicBox<D>>,
) -> CellGrid<D> {
    if let Some(b) = periodic {
        particles.pos.par_iter_mut().for_each(|x| *x = b.wrap(*x));
    }
    let (grid, order) = CellGrid::build(&particles.pos, cell_size, periodic);
    particles.permute(&order);
    grid
}

/// As [`sort_by_cell`] on the cell lattice anchored at `anchor`, each cell in id order
/// ([`CellGrid::build_anchored`]): lists built from it are the same, particle by particle and
/// pair by pair, in any subset of the particles that holds each listed particle's support.
pub fn sort_by_cell_anchored<const D: usize>(
    particles: &mut Particles<D>,
    cell_size: f32,
    periodic: Option<&PeriodicBox<D>>,
    anchor: Vect<D>,
) -> CellGrid<D> {
    if let Some(b) = periodic {
        particles.pos.par_iter_mut().for_each(|x| *x = b.wrap(*x));
    }
    let (grid, order) =
        CellGrid::build_anchored(&particles.pos, &particles.id, cell_size, periodic, anchor);
    particles.permute(&order);
    grid
}
