//! Neighbour lists, built once per advection step from the cell grid's candidates, holding the
//! pair geometry (distance, unit vector, kernel slope) that the acoustic sub-steps reuse. The
//! candidates' order is the pair sums' order, so it is what keeps a split run bitwise.

use super::CellGrid;
use crate::core::kernel::Kernel;
use crate::core::particles::Particles;
use crate::core::vector::Vect;
use rayon::prelude::*;

/// One neighbour j of particle i, with the geometry frozen at list-build time.
#[derive(Clone, Copy, Debug)]
pub struct Pair<const D: usize> {
    pub j: u32,
    /// |r_j − r_i|.
    pub r: f32,
    /// −dW/dr ≥ 0, so that ∇_i W_ij = dw · unit.
    pub dw: f32,
    /// The unit vector (r_j − r_i)/|r_j − r_i| (e_ij in the equations' comments).
    pub unit: Vect<D>,
}

/// Particles per list chunk (a power of two, so finding a particle's chunk is a shift).
const CHUNK_BITS: usize = 9;
pub(super) const CHUNK: usize = 1 << CHUNK_BITS;

/// The lists of `CHUNK` consecutive particles in compressed rows.
#[derive(Clone, Debug, Default)]
pub struct ListChunk<const D: usize> {
    /// `start[k]..start[k+1]` index `pairs` for the chunk's k-th particle.
    pub start: Vec<u32>,
    pub pairs: Vec<Pair<D>>,
}

/// Neighbour lists, one compressed-row chunk per `CHUNK` particles: each chunk is filled by one
/// task in a single scan and kept (and reused) where it was built, so building never copies.
/// Only fluid particles get pairs (boundary particles do not evolve).
#[derive(Clone, Debug, Default)]
pub struct NeighbourList<const D: usize> {
    pub chunks: Vec<ListChunk<D>>,
    /// The same pairs by cell group, for the lane loops (src/core/lane_rates/): built by
    /// [`super::build_lists_and_groups`] where those loops run, with the lists or in their
    /// place, empty otherwise (and emptied by every list build, so they never outlive their
    /// particles' order).
    pub groups: super::CellGroups<D>,
}

impl<const D: usize> NeighbourList<D> {
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[Pair<D>] {
        let Some(c) = self.chunks.get(i >> CHUNK_BITS) else {
            panic!("particle {i} has no list: these lists keep no pair records (`has_records`)");
        };
        let k = i & (CHUNK - 1);
        &c.pairs[c.start[k] as usize..c.start[k + 1] as usize]
    }

    /// Total number of pairs: the stored ones, or the groups' where only groups are built.
    pub fn pair_count(&self) -> usize {
        if self.chunks.is_empty() && self.groups.is_built() {
            return self.groups.pair_count();
        }
        self.chunks.iter().map(|c| c.pairs.len()).sum()
    }

    /// Whether the pair records are stored (a build of groups alone keeps none: a pass that
    /// reads them must run in lanes, or the run must ask for them, `Scheme::pair_records`).
    pub fn has_records(&self) -> bool {
        !self.chunks.is_empty() || !self.groups.is_built()
    }
}

/// Builds neighbour lists for the fluid particles of `particles` (which must be in `grid`'s order).
///
/// With `adaptive` each particle has its own `particles.h`: fluid j is i's neighbour if
/// r < 2 max(h_i, h_j) (symmetric, so every pair force has its reaction), a wall particle if
/// r < 2 h_i (it mirrors i), and `dw` is i's own slope −∂W(r, h_i)/∂r; the grid's cells must
/// hold the largest support. Otherwise every pair uses `kernel`.
pub fn build_neighbours<const D: usize>(
    particles: &Particles<D>,
    grid: &CellGrid<D>,
    kernel: &Kernel,
    adaptive: bool,
    list: &mut NeighbourList<D>,
) {
    build_neighbours_except(particles, grid, kernel, adaptive, &[], list)
}

/// As [`build_neighbours`], leaving out the lists of the particles `unlisted` marks (by
/// index; shorter than the particles: the rest are listed). They stay candidates of the
/// others' lists. A run split across ranks leaves its halo copies unlisted: their values are
/// their owners', so pair sums for them would be work thrown away.
pub fn build_neighbours_except<const D: usize>(
    particles: &Particles<D>,
    grid: &CellGrid<D>,
    kernel: &Kernel,
    adaptive: bool,
    unlisted: &[bool],
    list: &mut NeighbourList<D>,
) {
    list.groups.clear();
    let n = particles.len();
    let support = if adaptive {
        grid.cell_size
    } else {
        kernel.support()
    };
    let support2 = support * support;
    let (h, kind) = (&particles.h, &particles.kind);
    let pos = &particles.pos;
    // Candidate scan shared by the counting and the filling pass (generic, so it inlines).
    // `PERIODIC` is a constant so that the closed-domain loop carries no image arithmetic.
    #[inline(always)]
    fn scan<const D: usize, const PERIODIC: bool>(
        pos: &[Vect<D>],
        grid: &CellGrid<D>,
        support2: f32,
        i: usize,
        mut f: impl FnMut(usize, Vect<D>, f32),
    ) {
        let pi = pos[i];
        let image = grid.periodic;
        grid.for_each_candidate_run(grid.coords(pi), |run| {
            for j in run {
                if j == i {
                    continue;
                }
                let mut d = pos[j] - pi;
                if PERIODIC && let Some(b) = &image {
                    d = b.nearest_image(d);
                }
                let r2 = d.norm_squared();
                // r2 > 0 drops exact duplicates, whose direction is undefined.
                if r2 < support2 && r2 > 0.0 {
                    f(j, d, r2);
                }
            }
        });
    }
    list.chunks
        .resize_with(n.div_ceil(CHUNK), ListChunk::default);
    list.chunks
        .par_iter_mut()
        .enumerate()
        .for_each(|(c, chunk)| {
            chunk.start.clear();
            chunk.pairs.clear();
            chunk.start.push(0);
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                if particles.kind[i].is_fluid() && !unlisted.get(i).copied().unwrap_or(false) {
                    let own = if adaptive {
                        kernel.with_h(h[i])
                    } else {
                        *kernel
                    };
                    let push = |j: usize, d: Vect<D>, r2: f32| {
                        let r = r2.sqrt();
                        if adaptive {
                            let reach = if kind[j].is_fluid() {
                                h[i].max(h[j])
                            } else {
                                h[i]
                            };
                            if r >= 2.0 * reach {
                                return;
                            }
                        }
                        chunk.pairs.push(Pair {
                            j: j as u32,
                            r,
                            dw: -own.derivative(r),
                            unit: d / r,
                        });
                    };
                    if grid.periodic.is_some() {
                        scan::<D, true>(pos, grid, support2, i, push);
                    } else {
                        scan::<D, false>(pos, grid, support2, i, push);
                    }
                }
                chunk.start.push(chunk.pairs.len() as u32);
            }
        });
}
