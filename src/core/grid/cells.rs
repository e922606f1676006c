//! The uniform cell grid (cell size = the kernel support), built by a counting sort, and the
//! candidate neighbours of a point: one contiguous run of particles per row of cells.

use crate::core::periodic::PeriodicBox;
use crate::core::vector::Vect;
use rayon::prelude::*;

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
    pub(super) fn coords(&self, p: Vect<D>) -> [usize; D] {
        let mut c = [0usize; D];
        for k in 0..D {
            let x = ((p[k] - self.origin[k]) / self.cell_size).floor() - self.first[k];
            c[k] = (x.max(0.0) as usize).min(self.dims[k] - 1);
        }
        c
    }

    #[inline]
    pub(super) fn linear(&self, c: &[usize; D]) -> usize {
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
    #[inline(always)]
    pub fn for_each_near(&self, x: Vect<D>, mut f: impl FnMut(usize)) {
        if self.cell_start.len() < 2 {
            return;
        }
        self.for_each_candidate_run(self.coords(x), #[inline(always)] |run| run.for_each(&mut f));
    }

    /// Calls `f(range)` for each contiguous run of candidate neighbours of a point in cell `c`:
    /// one run per row of 3 cells along x, i.e. 1, 3 or 9 runs in 1D, 2D, 3D.
    #[inline(always)]
    pub(super) fn for_each_candidate_run(&self, c: [usize; D], mut f: impl FnMut(std::ops::Range<usize>)) {
        self.for_each_candidate_run_of_two(c, false, |run, _| f(run))
    }

    /// The candidate runs of the points in cell `c` and, with `two`, in the next cell along x
    /// too (a closed domain along x), each run with whose candidates it holds: bit 0 the
    /// points' of `c`, bit 1 those of the next cell. A row is split where the two cells'
    /// candidates differ (the column before `c`, the column after the next), the rows and
    /// columns in the same order, so each point's candidates come in its own cell's order.
    #[inline(always)]
    pub(super) fn for_each_candidate_run_of_two(
        &self,
        c: [usize; D],
        two: bool,
        mut f: impl FnMut(std::ops::Range<usize>, u8),
    ) {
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
            let mut run = |x0: usize, x1: usize, of: u8| {
                cc[0] = x0;
                let a = self.cell_start[self.linear(&cc)] as usize;
                cc[0] = x1;
                let b = self.cell_start[self.linear(&cc) + 1] as usize;
                f(a..b, of);
            };
            // A row is contiguous in memory; across a periodic seam it splits in two.
            debug_assert!(!two || (!wraps[0] && c[0] < last));
            match (wraps[0], c[0]) {
                (true, 0) => {
                    run(0, 1, 1);
                    run(last, last, 1);
                }
                (true, x) if x == last => {
                    run(0, 0, 1);
                    run(last - 1, last, 1);
                }
                (_, x) if two => {
                    if x > 0 {
                        run(x - 1, x - 1, 0b01);
                    }
                    run(x, x + 1, 0b11);
                    if x + 2 <= last {
                        run(x + 2, x + 2, 0b10);
                    }
                }
                (_, x) => run(x.saturating_sub(1), (x + 1).min(last), 1),
            }
        }
    }
}
