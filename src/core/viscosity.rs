//! Laminar viscous acceleration (Morris et al. 1997 form), no-slip at walls, evaluated once per
//! advection step and held in `acc_prior` during the acoustic sub-steps.
//!
//! dv_i/dt = (2μ/ρ_i) Σ_j V_j (v_i − v_j) (dW/dr)/(r + 0.01h); a wall neighbour mirrors the
//! velocity (v_j = 2u_wall − v_i), which is the no-slip condition.

use super::grid::NeighbourList;
use super::particles::{Kind, Particles};
use super::scheme::Scheme;
use super::vector::Vect;
use rayon::prelude::*;

/// Writes the viscous acceleration into `acc_prior`. Returns pair evaluations.
pub fn viscous_acceleration<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
) -> u64 {
    let mu = scheme.viscosity;
    // The 0.01h keeps close pairs finite without changing the well-resolved ones.
    let eps = 0.01 * scheme.h();
    let mut out = std::mem::take(&mut parts.acc_prior);
    {
        let parts = &*parts;
        out.par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each(|(i, a)| {
                if !parts.kind[i].is_fluid() {
                    *a = Vect::ZERO;
                    return;
                }
                let v_i = parts.vel[i];
                let mut sum = Vect::ZERO;
                for pair in list.of(i) {
                    let j = pair.j as usize;
                    let v_j = match parts.kind[j] {
                        Kind::Fluid => parts.vel[j],
                        Kind::Boundary(_) => parts.vel[j] * 2.0 - v_i,
                    };
                    let vol_j = parts.mass[j] / parts.rho[j];
                    sum += (v_i - v_j) * (vol_j * pair.dw / (pair.r + eps));
                }
                // dW/dr = −dw, hence the minus sign: the term relaxes v_i toward its neighbours.
                *a = sum * (-2.0 * mu / parts.rho[i]);
            });
    }
    parts.acc_prior = out;
    list.pair_count() as u64
}
