//! Density by kernel summation, used to reinitialise the continuity density once per advection
//! step. Liquids with a free surface take ρ_i = max(ρ_sum, ρ0), so a truncated support never
//! produces tension; gases take ρ_sum itself, which conserves mass exactly across shocks, where
//! integrating the continuity equation drifts from the particles' actual spacing.

use super::grid::NeighbourList;
use super::kernel::Kernel;
use super::particles::Particles;
use super::scheme::Scheme;
use rayon::prelude::*;

/// dx^D Σ_lattice W over a full square/cubic lattice of spacing `dx`: the summation density of a
/// perfect lattice is ρ0 times this, so dividing by it removes the kernel's discretisation bias.
pub fn lattice_sigma<const D: usize>(kernel: &Kernel, dx: f32) -> f32 {
    let n = (kernel.support() / dx).ceil() as i32 + 1;
    let mut sum = 0.0f64;
    let total = (2 * n + 1).pow(D as u32);
    for code in 0..total {
        let mut c = code;
        let mut r2 = 0.0f32;
        for _ in 0..D {
            let k = (c % (2 * n + 1)) - n;
            c /= 2 * n + 1;
            r2 += (k as f32 * dx).powi(2);
        }
        sum += kernel.value(r2.sqrt()) as f64;
    }
    (sum * (dx as f64).powi(D as i32)) as f32
}

/// ρ_i ← max(Σ_j m_j W_ij / σ_lattice, ρ0) for liquids, Σ_j m_j W_ij / σ_lattice for gases
/// (the caller refreshes p and c).
pub fn reinitialise_density<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
) -> u64 {
    let kernel = scheme.kernel;
    let w0 = kernel.value(0.0);
    let sigma = scheme.lattice_sigma;
    // A gas has no free surface and no reference density to clamp to.
    let floor = if scheme.eos.is_gas() {
        0.0
    } else {
        scheme.eos.rho0
    };
    let mut rho = std::mem::take(&mut parts.rho);
    {
        let parts_ref = &*parts;
        let mass = &parts_ref.mass;
        rho.par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each(|(i, r)| {
                if !parts_ref.kind[i].is_fluid() {
                    return;
                }
                let mut sum = mass[i] * w0;
                for pair in list.of(i) {
                    sum += mass[pair.j as usize] * kernel.value(pair.r);
                }
                *r = (sum / sigma).max(floor);
            });
    }
    parts.rho = rho;
    list.pair_count() as u64
}
