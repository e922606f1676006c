//! Droplets: the clusters of fluid particles detached from the main body of water, for the
//! seed paper's "clear droplet splashing" (its Fig. 2). Particles closer than a linking length
//! belong to one cluster (friends-of-friends); the largest cluster is the main body and every
//! other cluster is a droplet.

use std::collections::HashMap;

/// The droplets of one frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Droplets {
    /// Clusters apart from the main body, of any size (a lone particle counts).
    pub clusters: usize,
    /// Of them, those of at least [`SIZEABLE`] particles.
    pub sizeable: usize,
    /// Particles in all the droplets together.
    pub particles: usize,
}

/// A droplet "of size" holds at least this many particles: fewer is one or two particles shed
/// by noise, which the paper's figure could not show as a drop.
pub const SIZEABLE: usize = 5;

/// The linking length in particle spacings: neighbours on the starting lattice are 1 dx apart
/// (√2 dx diagonally in 2D), and a particle that has drifted apart from the sheet by more than
/// half a spacing beyond that is detached.
pub const LINK_SPACINGS: f64 = 1.5;

/// Clusters `pos` (any dimension up to 3; unused coordinates 0) with linking length `link`.
pub fn count(pos: &[[f32; 3]], link: f64) -> Droplets {
    let n = pos.len();
    if n == 0 {
        return Droplets::default();
    }
    let cell = |p: &[f32; 3]| -> [i64; 3] { std::array::from_fn(|k| (p[k] as f64 / link).floor() as i64) };
    let mut cells: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for (i, p) in pos.iter().enumerate() {
        cells.entry(cell(p)).or_default().push(i);
    }
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let link2 = link * link;
    for (i, p) in pos.iter().enumerate() {
        let c = cell(p);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let Some(others) = cells.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) else {
                        continue;
                    };
                    for &j in others.iter().filter(|&&j| j > i) {
                        let d2: f64 = (0..3).map(|k| (pos[j][k] as f64 - p[k] as f64).powi(2)).sum();
                        if d2 < link2 {
                            let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                            if a != b {
                                parent[a.max(b)] = a.min(b);
                            }
                        }
                    }
                }
            }
        }
    }
    let mut sizes: HashMap<usize, usize> = HashMap::new();
    for i in 0..n {
        *sizes.entry(root(&mut parent, i)).or_default() += 1;
    }
    let mut sizes: Vec<usize> = sizes.into_values().collect();
    sizes.sort_unstable_by(|a, b| b.cmp(a));
    let droplets = &sizes[1..];
    Droplets {
        clusters: droplets.len(),
        sizeable: droplets.iter().filter(|&&s| s >= SIZEABLE).count(),
        particles: droplets.iter().sum(),
    }
}

#[cfg(test)]
mod tests {
    //! Contract: a lattice block is one body; particles further than the linking length from it
    //! are droplets, counted singly or as a cluster; the largest cluster is the body whatever
    //! the order of the particles.
    use super::*;

    #[test]
    fn a_block_with_a_drop_and_a_lone_particle() {
        let dx = 0.01f32;
        let mut pos: Vec<[f32; 3]> = vec![];
        for i in 0..20 {
            for j in 0..10 {
                pos.push([i as f32 * dx, j as f32 * dx, 0.0]);
            }
        }
        // A 3×2 drop 5 dx above the block, and one particle 3 dx to its right.
        for i in 0..3 {
            for j in 0..2 {
                pos.push([(5 + i) as f32 * dx, (15 + j) as f32 * dx, 0.0]);
            }
        }
        pos.push([22.0 * dx, 5.0 * dx, 0.0]);
        // A particle 1.2 dx off the block's edge stays attached (within 1.5 dx).
        pos.push([20.2 * dx, 2.0 * dx, 0.0]);
        pos.reverse();
        let d = count(&pos, LINK_SPACINGS * dx as f64);
        assert_eq!(d, Droplets { clusters: 2, sizeable: 1, particles: 7 });
    }

    #[test]
    fn nothing_detached_in_one_body() {
        let pos: Vec<[f32; 3]> = (0..50).map(|i| [i as f32 * 0.01, 0.0, 0.0]).collect();
        assert_eq!(count(&pos, 0.015), Droplets::default());
        assert_eq!(count(&[], 0.015), Droplets::default());
    }
}
