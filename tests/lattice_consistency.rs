//! Contract: on regular lattices in 1D, 2D and 3D, the kernels are normalised (Σ_j V_j W_ij = 1),
//! their gradients are consistent (Σ_j V_j ∇W_ij = 0, Σ_j V_j (r_j − r_i) ⊗ ∇_i W_ij = I to the
//! lattice's quadrature accuracy), and kernel gradient correction reproduces the gradient of a
//! linear field to 1e-4 in the interior, also on a perturbed lattice.

use sluice::core::correction::update_correction;
use sluice::core::grid::{NeighbourList, build_neighbours, sort_by_cell};
use sluice::core::kernel::{Kernel, KernelKind};
use sluice::core::particles::{Kind, Particles};
use sluice::core::vector::{Mat, Vect};

const DX: f32 = 0.01;

/// A cube of n^D particles of spacing DX; optionally jittered by ±`jitter`·DX.
fn lattice<const D: usize>(n: usize, jitter: f32) -> Particles<D> {
    let mut p = Particles::<D>::default();
    let mut seed = 7u64;
    let total = n.pow(D as u32);
    for code in 0..total {
        let mut c = code;
        let mut x = Vect::<D>::ZERO;
        for k in 0..D {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let r = ((seed >> 33) as f32 / (1u64 << 31) as f32) - 0.5;
            x[k] = (c % n) as f32 * DX + jitter * DX * r;
            c /= n;
        }
        p.push(
            Kind::Fluid,
            x,
            Vect::ZERO,
            1000.0,
            0.0,
            10.0,
            0.0,
            1000.0 * DX.powi(D as i32),
        );
    }
    p
}

fn lists<const D: usize>(p: &mut Particles<D>, k: &Kernel) -> NeighbourList<D> {
    let grid = sort_by_cell(p, k.support(), None);
    let mut list = NeighbourList::default();
    build_neighbours(p, &grid, k, false, &mut list);
    list
}

/// Whether particle i is at least one support away from the lattice's faces.
fn interior<const D: usize>(p: &Particles<D>, i: usize, n: usize, k: &Kernel) -> bool {
    (0..D).all(|a| {
        p.pos[i][a] > k.support() + DX && p.pos[i][a] < (n - 1) as f32 * DX - k.support() - DX
    })
}

fn check_consistency<const D: usize>(kind: KernelKind, tol_w: f32, tol_m: f32) {
    let n = if D == 3 { 14 } else { 24 };
    let k = Kernel::new(kind, D, 1.3 * DX);
    let mut p = lattice::<D>(n, 0.0);
    let list = lists(&mut p, &k);
    let mut checked = 0;
    for i in 0..p.len() {
        if !interior(&p, i, n, &k) {
            continue;
        }
        let vol = p.volume(i);
        let mut sum_w = vol * k.value(0.0);
        let mut sum_grad = Vect::<D>::ZERO;
        let mut m = Mat::<D>::ZERO;
        for pair in list.of(i) {
            sum_w += vol * k.value(pair.r);
            sum_grad += pair.unit * (vol * pair.dw);
            m += pair.unit.outer(pair.unit) * (vol * pair.r * pair.dw);
        }
        assert!(
            (sum_w - 1.0).abs() < tol_w,
            "{kind:?} {D}D: Σ V W = {sum_w}"
        );
        assert!(
            sum_grad.norm() * k.h < 1e-4,
            "{kind:?} {D}D: Σ V ∇W = {sum_grad:?}"
        );
        for a in 0..D {
            for b in 0..D {
                let want = if a == b { 1.0 } else { 0.0 };
                assert!(
                    (m.0[a][b] - want).abs() < tol_m,
                    "{kind:?} {D}D: M[{a}][{b}] = {}",
                    m.0[a][b]
                );
            }
        }
        checked += 1;
    }
    assert!(checked > 0);
}

#[test]
fn kernels_are_normalised_and_gradient_consistent_on_lattices() {
    // h = 1.3 dx: the lattice sum of the cubic spline is within 1% of 1 (the summation density
    // divides by the exact lattice sum for this reason); the moment matrix within a few percent.
    for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
        check_consistency::<1>(kind, 0.02, 0.05);
        check_consistency::<2>(kind, 0.02, 0.05);
        check_consistency::<3>(kind, 0.03, 0.06);
    }
}

fn check_correction<const D: usize>(jitter: f32) {
    let n = if D == 3 { 14 } else { 24 };
    let k = Kernel::new(KernelKind::CubicSpline, D, 1.3 * DX);
    let mut p = lattice::<D>(n, jitter);
    let list = lists(&mut p, &k);
    update_correction(&mut p, &list, &k);
    let a: Vect<D> = Vect::from_slice(&[3.0, -2.0, 0.5]);
    let f = |x: Vect<D>| a.dot(x) + 1.5;
    let mut worst = 0.0f32;
    for i in 0..p.len() {
        if !interior(&p, i, n, &k) {
            continue;
        }
        let mut grad = Vect::<D>::ZERO;
        for pair in list.of(i) {
            let j = pair.j as usize;
            grad += p.correction[i].mul_vec(pair.unit * pair.dw)
                * (p.volume(j) * (f(p.pos[j]) - f(p.pos[i])));
        }
        worst = worst.max((grad - a).norm() / a.norm());
    }
    assert!(
        worst < 1e-4,
        "{D}D, jitter {jitter}: corrected gradient relative error {worst}"
    );
}

#[test]
fn kernel_correction_reproduces_linear_gradients_in_the_interior() {
    for jitter in [0.0, 0.2] {
        check_correction::<1>(jitter);
        check_correction::<2>(jitter);
        check_correction::<3>(jitter);
    }
}
