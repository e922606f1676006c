//! Uniform cell grid (cell size = kernel support) built by counting sort, and the neighbour
//! lists it yields.
//!
//! Particles are reordered into cell order, so each row of neighbouring cells is one contiguous
//! index range and pair loops walk memory forward. Lists are built once per advection step and hold
//! the pair geometry (distance, unit vector, kernel slope), which the acoustic sub-steps reuse.
//! Over 450 lines: the cells and the lists share one candidate scan (its order is the pair sums'
//! order), and a third of the file is the tests that pin it (brute force, periodic seams, the
//! same lists in any subset of an anchored lattice).

use super::kernel::Kernel;
use super::particles::Particles;
use super::periodic::PeriodicBox;
use super::vector::Vect;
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

/// Cell bookkeeping for particles sorted by cell.
#[derive(Clone, Debug)]
pub struct CellGrid<const D: usize> {
    pub origin: Vect<D>,
    /// Cells between `origin` and the first cell of this grid, per axis: zero for a grid built
    /// around its particles; for an anchored grid the same lattice of cells is shared by every
    /// subset of the particles (see [`CellGrid::build_anchored`]).
    pub first: [f32; D],
    pub cell_size: f32,
    pub dims: [usize; D],
    /// `cell_start[c]..cell_start[c+1]` are the particles of cell `c`.
    pub cell_start: Vec<u32>,
    /// The periodic box, whose wrapped axes' cells neighbour across the seam.
    pub periodic: Option<PeriodicBox<D>>,
}

impl<const D: usize> Default for CellGrid<D> {
    fn default() -> Self {
        Self {
            origin: Vect::ZERO,
            first: [0.0; D],
            cell_size: 1.0,
            dims: [1; D],
            cell_start: vec![0, 0],
            periodic: None,
        }
    }
}

impl<const D: usize> CellGrid<D> {
    #[inline]
    fn coords(&self, p: Vect<D>) -> [usize; D] {
        let mut c = [0usize; D];
        for k in 0..D {
            let x = ((p[k] - self.origin[k]) / self.cell_size).floor() - self.first[k];
            c[k] = (x.max(0.0) as usize).min(self.dims[k] - 1);
        }
        c
    }

    #[inline]
    fn linear(&self, c: &[usize; D]) -> usize {
        let mut idx = 0;
        for k in (0..D).rev() {
            idx = idx * self.dims[k] + c[k];
        }
        idx
    }

    /// Bins `pos` by counting sort; returns the order (new index → old index). Along a periodic
    /// axis the grid spans the box exactly (its last cell absorbs the remainder, so no cell is
    /// smaller than `cell_size`) and needs at least 3 cells, so no cell is its own wrapped neighbour.
    pub fn build(
        pos: &[Vect<D>],
        cell_size: f32,
        periodic: Option<&PeriodicBox<D>>,
    ) -> (Self, Vec<u32>) {
        Self::build_on(pos, cell_size, periodic, None)
    }

    /// Bins `pos` into the cells of a lattice anchored at `anchor` (cell k spans
    /// anchor + [k, k+1)·cell_size along each axis, whatever the particles), with the particles
    /// of each cell in order of `ids`. Each particle's candidate neighbours then come in the same
    /// order in any subset that holds its whole support — the order a pair sum takes, so sums
    /// over such a subset equal the full set's bit for bit (the property a domain split across
    /// processes needs).
    pub fn build_anchored(
        pos: &[Vect<D>],
        ids: &[u32],
        cell_size: f32,
        periodic: Option<&PeriodicBox<D>>,
        anchor: Vect<D>,
    ) -> (Self, Vec<u32>) {
        let (grid, mut order) = Self::build_on(pos, cell_size, periodic, Some(anchor));
        for c in 0..grid.cell_start.len() - 1 {
            let (a, b) = (grid.cell_start[c] as usize, grid.cell_start[c + 1] as usize);
            order[a..b].sort_unstable_by_key(|&k| ids[k as usize]);
        }
        (grid, order)
    }

    fn build_on(
        pos: &[Vect<D>],
        cell_size: f32,
        periodic: Option<&PeriodicBox<D>>,
        anchor: Option<Vect<D>>,
    ) -> (Self, Vec<u32>) {
        let (mut lo, mut hi) = (Vect::splat(f32::MAX), Vect::splat(f32::MIN));
        for &p in pos {
            lo = lo.min_by_component(p);
            hi = hi.max_by_component(p);
        }
        if pos.is_empty() {
            lo = Vect::ZERO;
            hi = Vect::ZERO;
        }
        let mut dims = [1usize; D];
        let mut first = [0.0f32; D];
        let origin = match anchor {
            // The same arithmetic as `coords`, so that the extreme particles land in the end
            // cells; cells before the first particle are not stored.
            Some(a) => {
                for k in 0..D {
                    first[k] = ((lo[k] - a[k]) / cell_size).floor();
                    let last = ((hi[k] - a[k]) / cell_size).floor();
                    dims[k] = ((last - first[k]) as usize + 1).max(1);
                }
                a
            }
            None => {
                for k in 0..D {
                    dims[k] = (((hi[k] - lo[k]) / cell_size).floor() as usize + 1).max(1);
                }
                lo
            }
        };
        let mut lo = origin;
        if let Some(b) = periodic {
            for k in (0..D).filter(|&k| b.wraps[k]) {
                lo[k] = b.lo[k];
                first[k] = 0.0;
                dims[k] = (b.len[k] / cell_size).floor() as usize;
                assert!(
                    dims[k] >= 3,
                    "periodic axis {k} is shorter than 3 kernel supports (scene validation refuses this)"
                );
            }
        }
        let mut grid = Self {
            origin: lo,
            first,
            cell_size,
            dims,
            cell_start: Vec::new(),
            periodic: periodic.copied(),
        };
        let ncells: usize = dims.iter().product();
        let cell_of: Vec<u32> = pos
            .par_iter()
            .map(|&p| grid.linear(&grid.coords(p)) as u32)
            .collect();
        let mut count = vec![0u32; ncells + 1];
        for &c in &cell_of {
            count[c as usize + 1] += 1;
        }
        for c in 0..ncells {
            count[c + 1] += count[c];
        }
        let mut next = count.clone();
        let mut order = vec![0u32; pos.len()];
        for (i, &c) in cell_of.iter().enumerate() {
            let slot = &mut next[c as usize];
            order[*slot as usize] = i as u32;
            *slot += 1;
        }
        grid.cell_start = count;
        (grid, order)
    }

    /// Calls `f(j)` for every particle in the cells around point `x` (candidates within one cell).
    pub fn for_each_near(&self, x: Vect<D>, mut f: impl FnMut(usize)) {
        if self.cell_start.len() < 2 {
            return;
        }
        self.for_each_candidate_run(self.coords(x), |run| run.for_each(&mut f));
    }

    /// Calls `f(range)` for each contiguous run of candidate neighbours of a point in cell `c`:
    /// one run per row of 3 cells along x, i.e. 1, 3 or 9 runs in 1D, 2D, 3D.
    #[inline(always)]
    fn for_each_candidate_run(&self, c: [usize; D], mut f: impl FnMut(std::ops::Range<usize>)) {
        let wraps = self.periodic.map(|b| b.wraps).unwrap_or([false; D]);
        // Offsets in the axes above x: 3^(D-1) combinations.
        let rows = 3usize.pow(D as u32 - 1);
        'rows: for row in 0..rows {
            let mut cc = c;
            let mut code = row;
            for k in 1..D {
                let off = (code % 3) as isize - 1;
                code /= 3;
                let n = self.dims[k] as isize;
                let mut v = c[k] as isize + off;
                if v < 0 || v >= n {
                    if !wraps[k] {
                        continue 'rows;
                    }
                    v = v.rem_euclid(n);
                }
                cc[k] = v as usize;
            }
            let last = self.dims[0] - 1;
            let mut run = |x0: usize, x1: usize| {
                cc[0] = x0;
                let a = self.cell_start[self.linear(&cc)] as usize;
                cc[0] = x1;
                let b = self.cell_start[self.linear(&cc) + 1] as usize;
                f(a..b);
            };
            // A row is contiguous in memory; across a periodic seam it splits in two.
            match (wraps[0], c[0]) {
                (true, 0) => {
                    run(0, 1);
                    run(last, last);
                }
                (true, x) if x == last => {
                    run(0, 0);
                    run(last - 1, last);
                }
                _ => run(c[0].saturating_sub(1), (c[0] + 1).min(last)),
            }
        }
    }
}

/// Particles per list chunk (a power of two, so finding a particle's chunk is a shift).
const CHUNK_BITS: usize = 9;
const CHUNK: usize = 1 << CHUNK_BITS;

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
}

impl<const D: usize> NeighbourList<D> {
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[Pair<D>] {
        let c = &self.chunks[i >> CHUNK_BITS];
        let k = i & (CHUNK - 1);
        &c.pairs[c.start[k] as usize..c.start[k + 1] as usize]
    }

    /// Total number of stored pairs.
    pub fn pair_count(&self) -> usize {
        self.chunks.iter().map(|c| c.pairs.len()).sum()
    }
}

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

#[cfg(test)]
mod tests {
    //! Contract: the grid finds exactly the pairs a brute-force O(N²) search finds, in 1D, 2D and
    //! 3D, including particles placed exactly on cell borders, and in periodic boxes (whose length
    //! is not a multiple of the cell size) the pairs across the seam with their nearest image.
    use super::*;
    use crate::core::kernel::KernelKind;
    use crate::core::particles::Kind;
    use std::collections::BTreeSet;

    fn lcg(seed: &mut u64) -> f32 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 33) as f32) / (1u64 << 31) as f32
    }

    fn check<const D: usize>(periodic: Option<PeriodicBox<D>>) {
        let h = 0.05;
        let kernel = Kernel::new(KernelKind::CubicSpline, D, h);
        let support = kernel.support();
        let mut seed = 42u64 + D as u64;
        let mut p = Particles::<D>::default();
        for n in 0..600 {
            let mut x = Vect::<D>::ZERO;
            for k in 0..D {
                x[k] = lcg(&mut seed);
                // Every third particle snaps to a cell border of the grid's lattice.
                if n % 3 == 0 {
                    x[k] = (x[k] / support).round() * support;
                }
            }
            let kind = if n % 5 == 0 {
                Kind::Boundary(0)
            } else {
                Kind::Fluid
            };
            p.push(kind, x, Vect::ZERO, 1.0, 0.0, 1.0, 0.0, 1.0);
        }
        let grid = sort_by_cell(&mut p, support, periodic.as_ref());
        let image = |d: Vect<D>| periodic.map(|b| b.nearest_image(d)).unwrap_or(d);
        let mut list = NeighbourList::default();
        build_neighbours(&p, &grid, &kernel, false, &mut list);
        let mut found = BTreeSet::new();
        for i in 0..p.len() {
            for pair in list.of(i) {
                found.insert((p.id[i], p.id[pair.j as usize]));
                let d = image(p.pos[pair.j as usize] - p.pos[i]);
                assert!((pair.r - d.norm()).abs() < 1e-6);
                assert!((pair.unit * pair.r - d).norm() < 1e-5);
            }
        }
        let mut brute = BTreeSet::new();
        for i in 0..p.len() {
            if !p.kind[i].is_fluid() {
                continue;
            }
            for j in 0..p.len() {
                let r2 = image(p.pos[j] - p.pos[i]).norm_squared();
                if i != j && r2 < support * support && r2 > 0.0 {
                    brute.insert((p.id[i], p.id[j]));
                }
            }
        }
        assert!(!brute.is_empty());
        assert_eq!(found, brute, "{D}D grid search differs from brute force");
        // Sorted order: cell index never decreases along the arrays.
        let cells: Vec<usize> = p
            .pos
            .iter()
            .map(|&x| grid.linear(&grid.coords(x)))
            .collect();
        assert!(cells.windows(2).all(|w| w[0] <= w[1]));
    }

    /// The property a domain split needs: on an anchored grid, a particle's list — neighbour ids
    /// in order, r, dW and the unit vector, bit for bit — is the same in the full set and in a
    /// subset that holds its support, whatever order either was stored in. Checked broken once:
    /// with `sort_by_cell` (lattice from each set's own bounding box, cells in storage order)
    /// the lists differ.
    fn anchored_subset_lists<const D: usize>() {
        let kernel = Kernel::new(KernelKind::CubicSpline, D, if D == 3 { 0.06 } else { 0.04 });
        let support = kernel.support();
        let mut seed = 7u64 + D as u64;
        let points: Vec<Vect<D>> = (0..900)
            .map(|_| {
                let mut x = Vect::<D>::ZERO;
                for k in 0..D {
                    x[k] = lcg(&mut seed);
                }
                x
            })
            .collect();
        // Stored in a shuffled order; ids are the points' indices.
        let set = |keep: &dyn Fn(Vect<D>) -> bool, seed: &mut u64| {
            let mut idx: Vec<usize> = (0..points.len()).filter(|&n| keep(points[n])).collect();
            for k in (1..idx.len()).rev() {
                let j = (lcg(seed) * (k + 1) as f32) as usize % (k + 1);
                idx.swap(k, j);
            }
            let mut p = Particles::<D>::default();
            for &n in &idx {
                p.push(Kind::Fluid, points[n], Vect::ZERO, 1.0, 0.0, 1.0, 0.0, 1.0);
                *p.id.last_mut().unwrap() = n as u32;
            }
            let grid = sort_by_cell_anchored(&mut p, support, None, Vect::splat(-0.37));
            let mut list = NeighbourList::default();
            build_neighbours(&p, &grid, &kernel, false, &mut list);
            let lists: std::collections::BTreeMap<u32, Vec<(u32, u32, u32, Vec<u32>)>> = (0..p
                .len())
                .map(|i| {
                    let pairs = list
                        .of(i)
                        .iter()
                        .map(|q| {
                            (
                                p.id[q.j as usize],
                                q.r.to_bits(),
                                q.dw.to_bits(),
                                q.unit.0.iter().map(|u| u.to_bits()).collect(),
                            )
                        })
                        .collect();
                    (p.id[i], pairs)
                })
                .collect();
            lists
        };
        let full = set(&|_| true, &mut seed);
        let inside = |x: Vect<D>| (0.4..0.7).contains(&x[0]);
        let part = set(
            &|x: Vect<D>| (0.4 - support..0.7 + support).contains(&x[0]),
            &mut seed,
        );
        let mut checked = 0;
        for (id, pairs) in &part {
            if inside(points[*id as usize]) {
                assert_eq!(pairs, &full[id], "{D}D particle {id}");
                checked += pairs.len();
            }
        }
        assert!(checked > 1000, "{checked} pairs compared");
    }

    #[test]
    fn anchored_lists_do_not_depend_on_the_subset() {
        anchored_subset_lists::<2>();
        anchored_subset_lists::<3>();
    }

    #[test]
    fn grid_matches_brute_force_in_1d_2d_3d() {
        check::<1>(None);
        check::<2>(None);
        check::<3>(None);
    }

    fn unit_box<const D: usize>(wraps: [bool; D]) -> Option<PeriodicBox<D>> {
        // 1.0 is 10 cells of 0.1 exactly; 0.93 makes the last cell 0.13 wide.
        let mut len = Vect::splat(1.0);
        len[0] = 0.93;
        Some(PeriodicBox {
            lo: Vect::ZERO,
            len,
            wraps,
        })
    }

    #[test]
    fn periodic_grid_matches_brute_force_nearest_image() {
        check::<1>(unit_box([true]));
        check::<2>(unit_box([true, true]));
        check::<2>(unit_box([true, false]));
        check::<3>(unit_box([true, true, true]));
        check::<3>(unit_box([false, true, false]));
    }
}
