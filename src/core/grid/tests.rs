//! Contract: the grid finds exactly the pairs a brute-force O(N²) search finds, in 1D, 2D and
//! 3D, including particles placed exactly on cell borders, and in periodic boxes (whose length
//! is not a multiple of the cell size) the pairs across the seam with their nearest image.
use super::*;
use crate::core::kernel::Kernel;
use crate::core::particles::Particles;
use crate::core::periodic::PeriodicBox;
use crate::core::vector::Vect;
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
