//! Slabs along x: cell columns one kernel support wide, each rank owning a run of them
//! ([`crate::core::decompose::balanced_cuts`]). A particle's column decides its owner; the
//! columns next to another rank's slab are what that rank needs as halo.

use crate::core::decompose::{balanced_cuts, owner_of_column};

/// The column lattice along x and the current cuts, the same on every rank.
#[derive(Clone, Debug, PartialEq)]
pub struct Slabs {
    /// x of column 0's low face.
    pub origin: f32,
    /// Column width: the kernel support, so a particle's neighbours lie in its own column or
    /// the two beside it.
    pub width: f32,
    pub columns: usize,
    /// x wraps (a periodic box): column 0 and the last column are neighbours.
    pub wraps: bool,
    /// Slab k is columns `cuts[k]..cuts[k+1]`.
    pub cuts: Vec<usize>,
}

impl Slabs {
    /// Columns from `origin` to `hi`, or exactly `len / width` of them (the last absorbing the
    /// remainder, as the cell grid does) along a periodic x.
    pub fn lattice(origin: f32, hi: f32, width: f32, periodic_len: Option<f32>) -> Self {
        let columns = match periodic_len {
            Some(len) => (len / width).floor() as usize,
            None => ((hi - origin) / width).floor() as usize + 1,
        }
        .max(1);
        Slabs {
            origin,
            width,
            columns,
            wraps: periodic_len.is_some(),
            cuts: vec![0, columns],
        }
    }

    /// The column of x (outside the lattice: the end column it is beyond).
    #[inline]
    pub fn column(&self, x: f32) -> usize {
        let c = ((x - self.origin) / self.width).floor();
        (c.max(0.0) as usize).min(self.columns - 1)
    }

    pub fn owner(&self, x: f32) -> usize {
        owner_of_column(&self.cuts, self.column(x))
    }

    pub fn ranks(&self) -> usize {
        self.cuts.len() - 1
    }

    /// Cuts `ranks` slabs balanced by `column_counts`; an error when there are fewer columns
    /// than ranks (a slab must be at least one support wide).
    pub fn balance(&mut self, column_counts: &[u64], ranks: usize) -> Result<(), String> {
        self.cuts = balanced_cuts(column_counts, ranks).ok_or_else(|| {
            format!(
                "{ranks} ranks need at least {ranks} cell columns along x; the domain has {} \
                 (one kernel support each)",
                self.columns
            )
        })?;
        Ok(())
    }

    /// Ranks other than `me` whose slab has column `c` in it or beside it: the ranks that need a
    /// particle in column `c` as a halo copy. Each rank at most once.
    pub fn halo_ranks(&self, c: usize, me: usize) -> impl Iterator<Item = usize> + '_ {
        let n = self.columns;
        let mut near = [Some(c), c.checked_sub(1), (c + 1 < n).then_some(c + 1)];
        if self.wraps && n > 1 {
            if c == 0 {
                near[1] = Some(n - 1);
            }
            if c + 1 == n {
                near[2] = Some(0);
            }
        }
        let mut seen = [usize::MAX; 3];
        near.into_iter()
            .flatten()
            .enumerate()
            .filter_map(move |(k, col)| {
                let r = owner_of_column(&self.cuts, col);
                if r == me || seen.contains(&r) {
                    return None;
                }
                seen[k] = r;
                Some(r)
            })
    }
}

#[cfg(test)]
mod tests {
    //! Contract: a particle's halo ranks are exactly the other owners of its own and adjacent
    //! columns (across the seam when x wraps), each once; columns clamp at the ends.
    use super::*;

    #[test]
    fn halo_ranks_are_the_owners_of_adjacent_columns() {
        let mut s = Slabs::lattice(0.0, 0.95, 0.1, None);
        assert_eq!(s.columns, 10);
        s.cuts = vec![0, 3, 4, 10];
        let of = |s: &Slabs, c, me| s.halo_ranks(c, me).collect::<Vec<_>>();
        assert_eq!(of(&s, 0, 0), Vec::<usize>::new());
        assert_eq!(of(&s, 2, 0), vec![1]);
        // The one-column slab: both neighbours need it.
        assert_eq!(of(&s, 3, 1), vec![0, 2]);
        assert_eq!(of(&s, 9, 2), Vec::<usize>::new());
        assert_eq!(s.column(-5.0), 0);
        assert_eq!(s.column(7.0), 9);
        s.wraps = true;
        assert_eq!(of(&s, 9, 2), vec![0]);
        assert_eq!(of(&s, 0, 0), vec![2]);
        // Two ranks across a seam: rank 1 is both neighbours of rank 0, sent to once.
        s.cuts = vec![0, 5, 10];
        assert_eq!(of(&s, 0, 0), vec![1]);
    }
}
