//! How rough a field is at the particle scale: each fluid particle's value against the
//! kernel-weighted mean of its fluid neighbours. A smooth field differs from its neighbourhood
//! mean only by its curvature (O(h²)); particle-scale oscillation (checkerboard pressure,
//! velocity noise) shows up at full amplitude. Used for the seed paper's claim of "smooth
//! pressure and velocity" (docs/seed.md).

use super::grid::NeighbourList;
use super::kernel::Kernel;
use super::particles::Particles;
use super::vector::Vect;

/// RMS over fluid particles with at least `min_neighbours` fluid neighbours of
/// p_i − Σ_j W_ij V_j p_j / Σ_j W_ij V_j, and of |v_i − Σ_j W_ij V_j v_j / Σ_j W_ij V_j|
/// (j over fluid neighbours, i itself excluded), as (pressure [Pa], velocity [m/s], particles).
pub fn roughness<const D: usize>(
    parts: &Particles<D>,
    list: &NeighbourList<D>,
    kernel: &Kernel,
    min_neighbours: usize,
) -> (f64, f64, usize) {
    let (mut sp, mut sv, mut n) = (0.0f64, 0.0f64, 0usize);
    for i in 0..parts.len() {
        if !parts.kind[i].is_fluid() {
            continue;
        }
        let (mut wsum, mut psum, mut vsum, mut count) = (0.0f64, 0.0f64, Vect::<D>::ZERO, 0);
        for pair in list.of(i) {
            let j = pair.j as usize;
            if !parts.kind[j].is_fluid() {
                continue;
            }
            let w = (kernel.value(pair.r) * parts.mass[j] / parts.rho[j]) as f64;
            wsum += w;
            psum += w * parts.pressure[j] as f64;
            vsum += parts.vel[j] * w as f32;
            count += 1;
        }
        if count < min_neighbours || wsum <= 0.0 {
            continue;
        }
        let dp = parts.pressure[i] as f64 - psum / wsum;
        let dv = (parts.vel[i] - vsum * (1.0 / wsum) as f32).norm() as f64;
        sp += dp * dp;
        sv += dv * dv;
        n += 1;
    }
    if n == 0 {
        return (f64::NAN, f64::NAN, 0);
    }
    ((sp / n as f64).sqrt(), (sv / n as f64).sqrt(), n)
}

#[cfg(test)]
mod tests {
    //! A linear field is smooth (its neighbourhood mean is itself where the support is full);
    //! a checkerboard of ±A is rough at nearly its full amplitude.
    use super::*;
    use crate::core::grid::{NeighbourList, build_neighbours, sort_by_cell};
    use crate::core::kernel::KernelKind;
    use crate::core::particles::Kind;

    fn lattice(field: impl Fn(usize, usize) -> f32) -> (Particles<2>, NeighbourList<2>, Kernel) {
        let dx = 0.01;
        let kernel = Kernel::new(KernelKind::CubicSpline, 2, 1.3 * dx);
        let mut parts = Particles::<2>::default();
        for a in 0..40 {
            for b in 0..40 {
                let x = Vect([(a as f32 + 0.5) * dx, (b as f32 + 0.5) * dx]);
                parts.push(Kind::Fluid, x, Vect::ZERO, 1000.0, field(a, b), 30.0, 0.0, 0.1);
            }
        }
        let grid = sort_by_cell(&mut parts, kernel.support(), None);
        let mut list = NeighbourList::default();
        build_neighbours(&parts, &grid, &kernel, false, &mut list);
        (parts, list, kernel)
    }

    #[test]
    fn linear_field_is_smooth_and_checkerboard_is_rough() {
        // Interior only: with 20 fluid neighbours required, the rows within 2h of an edge drop out.
        let (parts, list, kernel) = lattice(|a, b| 100.0 * a as f32 + 50.0 * b as f32);
        let (p, _, n) = roughness(&parts, &list, &kernel, 20);
        assert!(n > 0 && p < 1e-2, "linear field roughness {p} over {n}");
        let (parts, list, kernel) = lattice(|a, b| if (a + b) % 2 == 0 { 100.0 } else { -100.0 });
        let (p, _, _) = roughness(&parts, &list, &kernel, 20);
        assert!(p > 50.0, "checkerboard roughness {p}");
    }
}
