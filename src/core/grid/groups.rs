//! Cell groups: the fluid particles of one cell (or of two adjacent along x) taken eight at a
//! time, each group with the neighbours of any of its eight, so that a pair loop can solve eight particles against one
//! neighbour per instruction (src/core/lane_rates.rs). Built beside the neighbour lists, from the
//! same candidates in the same order and with the same test, so a lane's hits are its particle's
//! list, pair for pair: the lane sums are the list sums bit for bit.

use super::CellGrid;
use super::neighbours::{ListChunk, NeighbourList, Pair};
use crate::core::kernel::Kernel;
use crate::core::lanes::{F8, LANES, M8, Real, lanes_of};
use crate::core::particles::Particles;
use crate::core::vector::Vect;
use rayon::prelude::*;

/// Up to eight fluid particles of one cell, or of two adjacent along x.
#[derive(Clone, Copy, Debug)]
pub struct Group {
    /// The particles; lanes past `len` repeat the first (finite values, never counted).
    pub lanes: [u32; LANES],
    pub len: u8,
    /// Bit k: lane k has a neighbour list (a run split across ranks lists no halo copy; its
    /// rate is the empty sum's, as the list path gives it).
    pub listed: u8,
}

impl Group {
    /// Lanes that count: used and listed.
    #[inline(always)]
    pub fn live(&self) -> M8 {
        M8::from_fn(|k| self.listed >> k & 1 == 1)
    }
}

/// The groups of the particles `lo..hi` (a list chunk's; a cell across its edge is split).
#[derive(Clone, Debug, Default)]
pub struct GroupChunk {
    pub lo: usize,
    pub hi: usize,
    pub groups: Vec<Group>,
    /// `start[g]..start[g+1]` index `near` for group g.
    pub start: Vec<u32>,
    /// Each group's neighbours (of any of its lanes), in the lists' candidate order.
    pub near: Vec<u32>,
    /// Beside each `near` entry, bit k: the entry is a pair of lane k's list. Stored, not
    /// retested: a group of two cells tests a candidate only for the lanes whose own cell's
    /// runs hold it (a particle off its bin may be near a lane whose runs do not).
    pub hits: Vec<u8>,
    /// The pairs its lanes' lists hold (whether or not the lists are stored).
    pub pairs: usize,
}

/// A group's neighbours and, beside each, the lanes whose lists hold it (bit k: lane k).
#[derive(Clone, Copy)]
pub struct Near<'a> {
    pub js: &'a [u32],
    pub hits: &'a [u8],
}

impl GroupChunk {
    /// The neighbours of group `g`.
    #[inline(always)]
    pub fn near_of(&self, g: usize) -> Near<'_> {
        let range = self.start[g] as usize..self.start[g + 1] as usize;
        Near {
            js: &self.near[range.clone()],
            hits: &self.hits[range],
        }
    }
}

/// Every fluid particle in exactly one group, with the positions the groups were built at (the
/// frozen geometry of the lists, recomputed from them).
#[derive(Clone, Debug, Default)]
pub struct CellGroups<const D: usize> {
    pub chunks: Vec<GroupChunk>,
    pub pos: Vec<Vect<D>>,
    /// The squared support the lists were built with.
    pub support2: f32,
}

impl<const D: usize> CellGroups<D> {
    /// Whether groups are built (for the particles of the current lists).
    pub fn is_built(&self) -> bool {
        !self.chunks.is_empty()
    }

    pub fn clear(&mut self) {
        self.chunks.clear();
        self.pos.clear();
    }

    /// The pairs of all lanes' lists.
    pub fn pair_count(&self) -> usize {
        self.chunks.iter().map(|c| c.pairs).sum()
    }

    /// Splits `out` (one entry per particle) into the chunks' slices, for writing in parallel.
    pub fn split<'a, T>(&self, mut out: &'a mut [T]) -> Vec<&'a mut [T]> {
        let mut parts = Vec::with_capacity(self.chunks.len());
        let mut at = 0;
        for c in &self.chunks {
            let (_, rest) = out.split_at_mut(c.lo - at);
            let (mine, rest) = rest.split_at_mut(c.hi - c.lo);
            parts.push(mine);
            out = rest;
            at = c.hi;
        }
        parts
    }
}

/// The lanes' displacements to `pj` and their squared lengths.
#[inline(always)]
pub fn lane_offsets<const D: usize>(pi: &[F8; D], pj: Vect<D>) -> ([F8; D], F8) {
    lane_offsets_to(pi, &lanes_of(#[inline(always)] |k| F8::splat(pj[k])))
}

/// [`lane_offsets`] to a position given in lanes (two neighbours' side by side in an `F16`).
#[inline(always)]
pub fn lane_offsets_to<T: Real, const D: usize>(pi: &[T; D], pj: &[T; D]) -> ([T; D], T) {
    let d: [T; D] = lanes_of(#[inline(always)] |k| pj[k] - pi[k]);
    let mut r2 = T::splat(0.0);
    for dk in &d {
        r2 = r2 + *dk * *dk;
    }
    (d, r2)
}

/// Whether each lane's list holds `j` at squared distance `r2`: r² < support², r² > 0 and not
/// itself (the list build's test, `build_neighbours_except`), among the lanes `live`.
#[inline(always)]
fn lane_hits(lanes: &[u32; LANES], live: M8, j: u32, r2: F8, support2: f32) -> M8 {
    live.and(M8::ne_u32(lanes, j))
        .and(r2.lt(F8::splat(support2)))
        .and(F8::splat(0.0).lt(r2))
}

/// The list build's pair geometry from the lanes' displacements `d` and their squared lengths:
/// r = √r², the kernel's −dW/dr and e = d·(1/r), the operations of the scalar build.
#[inline(always)]
pub fn lane_geometry<T: Real, const D: usize>(kernel: &Kernel, d: &[T; D], r2: T) -> (T, T, [T; D]) {
    let r = r2.sqrt();
    let dw = -kernel.slope(r);
    let inv = T::splat(1.0) / r;
    (r, dw, lanes_of(#[inline(always)] |k| d[k] * inv))
}

/// The lanes' positions.
#[inline(always)]
pub fn lane_positions<const D: usize>(pos: &[Vect<D>], lanes: &[u32; LANES]) -> [F8; D] {
    lanes_of(#[inline(always)] |k| F8::from_fn(#[inline(always)] |l| pos[lanes[l] as usize][k]))
}

/// Builds the cell groups of `particles` (in `grid`'s order) and, with `store_pairs`, their
/// neighbour lists in the same scan: each group's candidates are tested in all its lanes at
/// once, and a lane's hits, in candidate order, are its particle's list — the pairs, order and
/// geometry (r, −dW/dr, e) of [`super::build_neighbours_except`] for a fixed smoothing length
/// `kernel` in a closed domain (the lane loops' case; the caller checks), with the same
/// `unlisted` marks. Without `store_pairs` the lists are left empty: the passes that run in
/// lanes recompute each pair from the groups, and a list record costs 20–24 B.
pub fn build_lists_and_groups<const D: usize>(
    particles: &Particles<D>,
    grid: &CellGrid<D>,
    kernel: &Kernel,
    unlisted: &[bool],
    store_pairs: bool,
    list: &mut NeighbourList<D>,
) {
    debug_assert!(grid.periodic.is_none());
    let n = particles.len();
    let support = kernel.support();
    let support2 = support * support;
    let groups = &mut list.groups;
    groups.support2 = support2;
    groups.pos.clear();
    groups.pos.extend_from_slice(&particles.pos);
    let nchunks = n.div_ceil(LIST_CHUNK);
    groups.chunks.resize_with(nchunks, GroupChunk::default);
    list.chunks.resize_with(nchunks, ListChunk::default);
    if !store_pairs {
        // One empty chunk per group chunk while building; none kept.
        list.chunks.iter_mut().for_each(|c| *c = ListChunk::default());
    }
    let pos = &groups.pos;
    groups
        .chunks
        .par_iter_mut()
        .zip(list.chunks.par_iter_mut())
        .enumerate()
        .for_each(|(c, (chunk, pairs))| {
            let (lo, hi) = (c * LIST_CHUNK, ((c + 1) * LIST_CHUNK).min(n));
            let mut b = ChunkBuilder {
                chunk,
                pairs,
                store: store_pairs,
                lanes: Default::default(),
                next: lo,
            };
            b.chunk.lo = lo;
            b.chunk.hi = hi;
            b.chunk.groups.clear();
            b.chunk.start.clear();
            b.chunk.near.clear();
            b.chunk.hits.clear();
            b.chunk.pairs = 0;
            b.chunk.start.push(0);
            b.pairs.start.clear();
            b.pairs.pairs.clear();
            b.pairs.start.push(0);
            // Built only where the lane passes run: no baseline form.
            crate::core::wide::run_wide(
                #[inline(always)]
                || {
                    let mut members = Vec::with_capacity(LANES);
                    // The cell the group being filled began in.
                    let mut began = usize::MAX;
                    let cells = grid.cell_start.len() - 1;
                    // The cells overlapping lo..hi (a cell across a chunk edge is split).
                    let mut cell = grid.cell_start.partition_point(|&s| s as usize <= lo) - 1;
                    while cell < cells && (grid.cell_start[cell] as usize) < hi {
                        let a = (grid.cell_start[cell] as usize).max(lo);
                        let e = (grid.cell_start[cell + 1] as usize).min(hi);
                        for i in a..e {
                            if !particles.kind[i].is_fluid() {
                                continue;
                            }
                            // A particle whose position left its bin since the sort searches
                            // from the cell it is in now, as its list does: its own group.
                            if grid.linear(&grid.coords(pos[i])) != cell {
                                b.flush(&members, grid, pos, kernel, unlisted, support2);
                                members.clear();
                                b.flush(&[i as u32], grid, pos, kernel, unlisted, support2);
                                continue;
                            }
                            if members.is_empty() {
                                began = cell;
                            }
                            members.push(i as u32);
                            if members.len() == LANES {
                                b.flush(&members, grid, pos, kernel, unlisted, support2);
                                members.clear();
                            }
                        }
                        // A group begun here and not full takes the next cell along x too
                        // (cells hold 6.9 particles on a 2D lattice: groups of one cell held
                        // 5.0 lanes, of two 7.6; docs/tools/lane_model.py).
                        let next_along_x = (cell + 1) % grid.dims[0] != 0
                            && cell + 1 < cells
                            && (grid.cell_start[cell + 1] as usize) < hi;
                        if !(began == cell && next_along_x) {
                            b.flush(&members, grid, pos, kernel, unlisted, support2);
                            members.clear();
                        }
                        cell += 1;
                    }
                    b.flush(&members, grid, pos, kernel, unlisted, support2);
                    b.skip_to(hi);
                },
            );
        });
    if !store_pairs {
        list.chunks.clear();
    }
}

/// Particles per list chunk: the lists' own chunks (src/core/grid/neighbours.rs).
const LIST_CHUNK: usize = super::neighbours::CHUNK;

/// One chunk's groups and lists as they are built, in particle order.
struct ChunkBuilder<'a, const D: usize> {
    chunk: &'a mut GroupChunk,
    pairs: &'a mut ListChunk<D>,
    /// Whether the lists are written (otherwise only counted).
    store: bool,
    /// Each lane's pairs of the group being built.
    lanes: [Vec<Pair<D>>; LANES],
    /// The first particle whose list is not written yet.
    next: usize,
}

impl<const D: usize> ChunkBuilder<'_, D> {
    /// Empty lists up to (not including) particle `i`.
    #[inline(always)]
    fn skip_to(&mut self, i: usize) {
        if !self.store {
            return;
        }
        while self.next < i {
            self.pairs.start.push(self.pairs.pairs.len() as u32);
            self.next += 1;
        }
    }

    /// The group of `members` (ascending, all in one cell), its candidates tested in lanes;
    /// then the lists of its particles.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn flush(
        &mut self,
        members: &[u32],
        grid: &CellGrid<D>,
        pos: &[Vect<D>],
        kernel: &Kernel,
        unlisted: &[bool],
        support2: f32,
    ) {
        if members.is_empty() {
            return;
        }
        let mut lanes = [members[0]; LANES];
        lanes[..members.len()].copy_from_slice(members);
        let mut listed = 0u8;
        for (k, &i) in members.iter().enumerate() {
            if !unlisted.get(i as usize).copied().unwrap_or(false) {
                listed |= 1 << k;
            }
        }
        let group = Group {
            lanes,
            len: members.len() as u8,
            listed,
        };
        let live = group.live();
        let pi = lane_positions(pos, &lanes);
        let cell = grid.coords(pos[members[0] as usize]);
        // A group holds one cell or two along x (the caller's choice): which lanes are in the
        // second, and so which of a run's candidates each lane's own runs hold.
        let second = M8::from_fn(|k| grid.coords(pos[lanes[k] as usize]) != cell);
        let (first, second) = (live.and(M8::from_bits(!second.bits() as u8)), live.and(second));
        let two = second.any();
        // The runs first, the lane tests after: a closure holding lane code is compiled out of
        // line in the baseline instruction set, where the AVX form's operations are calls.
        let mut runs = [(0, 0, 0); 27];
        let mut count = 0;
        grid.for_each_candidate_run_of_two(cell, two, |run, of| {
            runs[count] = (run.start, run.end, of);
            count += 1;
        });
        for list in &mut self.lanes {
            list.clear();
        }
        for &(a, b, of) in &runs[..count] {
            let of = match of {
                0b01 => first,
                0b10 => second,
                _ => live,
            };
            for (k, &pj) in pos[a..b].iter().enumerate() {
                let j = a + k;
                let (d, r2) = lane_offsets(&pi, pj);
                let hit = lane_hits(&lanes, of, j as u32, r2, support2);
                if !hit.any() {
                    continue;
                }
                let bits = hit.bits();
                self.chunk.near.push(j as u32);
                self.chunk.hits.push(bits as u8);
                self.chunk.pairs += bits.count_ones() as usize;
                if !self.store {
                    continue;
                }
                let (r, dw, unit) = lane_geometry(kernel, &d, r2);
                let (r, dw) = (r.to_array(), dw.to_array());
                let unit: [[f32; LANES]; D] = std::array::from_fn(|k| unit[k].to_array());
                for l in 0..members.len() {
                    if bits >> l & 1 == 1 {
                        self.lanes[l].push(Pair {
                            j: j as u32,
                            r: r[l],
                            dw: dw[l],
                            unit: Vect(std::array::from_fn(|k| unit[k][l])),
                        });
                    }
                }
            }
        }
        self.chunk.groups.push(group);
        self.chunk.start.push(self.chunk.near.len() as u32);
        if !self.store {
            return;
        }
        for (l, &i) in members.iter().enumerate() {
            self.skip_to(i as usize);
            self.pairs.pairs.extend_from_slice(&self.lanes[l]);
            self.pairs.start.push(self.pairs.pairs.len() as u32);
            self.next = i as usize + 1;
        }
    }
}
