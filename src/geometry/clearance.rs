//! Where fluid may start beside a solid: the rule a fluid block's lattice and the air's fill
//! share when they leave out the points a solid takes.

use super::SolidShape;
use crate::core::vector::Vect;

/// Whether a fluid (or air) lattice point at `x` is clear of every solid: its centre lies
/// outside them all. The solid's own dummy particles are the points of its lattice inside it,
/// so the two together tile space as one lattice would, with neither a gap nor an overlap of
/// their cells on average; where the two lattices coincide (a body placed on the block's
/// lattice) they are exactly one lattice. Keeping fluid half a spacing off the face instead left
/// a gap the water fell into: a tank at rest around a cylinder and a wedge rang at ±35 % of
/// ρgd (docs/decisions.md, "A block fills around its obstacles").
pub fn clear_of_solids<const D: usize>(shapes: &[SolidShape<D>], x: Vect<D>) -> bool {
    shapes.iter().all(|shape| shape.signed_distance(x) >= 0.0)
}
