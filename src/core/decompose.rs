//! Splitting a domain into slabs of whole cell columns balanced by particle count: the
//! decomposition a run across processes uses (issue 17). Plain functions over counts, so the
//! split can be tested without any communicator.

/// A split is redone when the busiest part holds this many times the mean: 10 % idle time on
/// the others is what a rebalance (one migration of the particles that change owner) buys back.
pub const REBALANCE_THRESHOLD: f64 = 1.10;

/// Column boundaries `[0, c_1, …, n]` of `parts` slabs over `column_counts` (particles per cell
/// column along the split axis): slab k is columns `c_k..c_{k+1}`. Each slab has at least one
/// column (so a slab is at least one kernel support wide and halos come only from its two
/// neighbours), and cut k sits at the first column where the running count reaches k/parts of
/// the total, so no slab holds more than the mean plus one column's particles. `None` if there
/// are fewer columns than parts.
pub fn balanced_cuts(column_counts: &[u64], parts: usize) -> Option<Vec<usize>> {
    let n = column_counts.len();
    if parts == 0 || n < parts {
        return None;
    }
    let total: u64 = column_counts.iter().sum();
    let mut cuts = vec![0usize];
    let mut running = 0u64;
    let mut column = 0usize;
    for k in 1..parts {
        // At least one column for this slab, and one for each slab still to come.
        let lo = cuts[k - 1] + 1;
        let hi = n - (parts - k);
        let target = (total as u128 * k as u128).div_ceil(parts as u128) as u64;
        while column < lo {
            running += column_counts[column];
            column += 1;
        }
        while column < hi && running < target {
            running += column_counts[column];
            column += 1;
        }
        cuts.push(column);
    }
    cuts.push(n);
    Some(cuts)
}

/// Busiest part over the mean (1 = perfectly balanced); compare with [`REBALANCE_THRESHOLD`].
pub fn imbalance(counts: &[u64]) -> f64 {
    let total: u64 = counts.iter().sum();
    if total == 0 {
        return 1.0;
    }
    let mean = total as f64 / counts.len() as f64;
    *counts.iter().max().unwrap_or(&0) as f64 / mean
}

/// The slab that owns column `c` under `cuts`.
pub fn owner_of_column(cuts: &[usize], c: usize) -> usize {
    cuts[1..]
        .partition_point(|&end| end <= c)
        .min(cuts.len() - 2)
}

#[cfg(test)]
mod tests {
    //! Contract: slabs are contiguous, cover every column once, each has a column, each holds at
    //! most the mean plus the largest column, and the owner lookup agrees with the cuts.
    //! Broken once: without the one-column floor the 1000-in-one-column case gives empty slabs.
    use super::*;

    fn loads(counts: &[u64], cuts: &[usize]) -> Vec<u64> {
        cuts.windows(2)
            .map(|w| counts[w[0]..w[1]].iter().sum())
            .collect()
    }

    #[test]
    fn slabs_balance_within_one_column() {
        // A dam break's columns: a full water column on the left, a thin layer to the right.
        let mut counts: Vec<u64> = (0..200).map(|c| if c < 60 { 150 } else { 4 }).collect();
        counts[150] = 0;
        for parts in 1..=7 {
            let cuts = balanced_cuts(&counts, parts).unwrap();
            assert_eq!(cuts.len(), parts + 1);
            assert_eq!((cuts[0], cuts[parts]), (0, counts.len()));
            assert!(cuts.windows(2).all(|w| w[1] > w[0]), "{cuts:?}");
            let l = loads(&counts, &cuts);
            let mean = counts.iter().sum::<u64>() as f64 / parts as f64;
            let widest = *counts.iter().max().unwrap() as f64;
            assert!(
                l.iter().all(|&x| x as f64 <= mean + widest),
                "{parts}: {l:?}"
            );
            for c in 0..counts.len() {
                let k = owner_of_column(&cuts, c);
                assert!(
                    cuts[k] <= c && c < cuts[k + 1],
                    "column {c} → {k} of {cuts:?}"
                );
            }
        }
        assert_eq!(balanced_cuts(&counts[..3], 4), None);
        assert!((imbalance(&[10, 10, 10]) - 1.0).abs() < 1e-12);
        assert!((imbalance(&[30, 0, 0]) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn every_slab_gets_a_column_even_when_the_particles_are_in_one() {
        let mut counts = vec![0u64; 10];
        counts[0] = 1000;
        let cuts = balanced_cuts(&counts, 4).unwrap();
        assert!(cuts.windows(2).all(|w| w[1] > w[0]), "{cuts:?}");
    }
}
