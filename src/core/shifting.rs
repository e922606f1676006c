//! Particle shifting (Lind et al. 2012, with the anti-clustering term of Sun et al. 2017): once
//! per advection step every interior fluid particle moves a little down the gradient of its
//! particle concentration, which keeps the distribution near a lattice where the flow stretches it.
//!
//! Without it a shear flow such as the Taylor–Green vortex strings particles along its streamlines,
//! the kernel sums lose their consistency, and the vortex decays several times faster than viscosity
//! says. δr_i = −A·h·U·Δt · Σ_j V_j (1 + R (W_ij/W(dx))⁴) ∇_i W_ij with A = 2 (Lind's 1..6),
//! R = 0.2; |δr_i| ≤ 0.1·dx per step. The fields are not re-interpolated to the new position (an
//! O(|δr|·∇φ) error, as in Lind's tests). Near a free surface the concentration gradient points out
//! of the water, so particles whose kernel support is not full (Σ V_j W_ij below 95 % of the
//! lattice value) are not shifted.

use super::grid::NeighbourList;
use super::particles::Particles;
use super::scheme::Scheme;
use super::vector::Vect;
use rayon::prelude::*;

/// Lind's diffusion coefficient A in D = A·h·U·Δt.
const STRENGTH: f32 = 2.0;
/// Weight R and exponent 4 of the anti-clustering term.
const ANTI_CLUSTER: f32 = 0.2;
/// Largest shift per step, in particle spacings.
const MAX_SHIFT: f32 = 0.1;
/// Fraction of the full-lattice kernel sum below which a particle counts as near a free surface.
const FULL_SUPPORT: f32 = 0.95;

/// Shifts the interior fluid particles for an advection step of length `dt` at speed scale
/// `speed`. Returns the number of pair evaluations.
pub fn shift_particles<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
    dx: f32,
    speed: f32,
    dt: f32,
) -> u64 {
    let kernel = scheme.kernel;
    let h = kernel.h;
    let w_dx = kernel.value(dx);
    let w0 = kernel.value(0.0);
    let coefficient = STRENGTH * h * speed * dt;
    let limit = MAX_SHIFT * dx;
    let full = FULL_SUPPORT * scheme.lattice_sigma;
    let shifts: Vec<Vect<D>> = (0..parts.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|i| {
            if !parts.kind[i].is_fluid() {
                return Vect::ZERO;
            }
            let mut concentration = parts.volume(i) * w0;
            let mut gradient = Vect::ZERO;
            for pair in list.of(i) {
                let j = pair.j as usize;
                let vol = parts.volume(j);
                let w = kernel.value(pair.r);
                concentration += vol * w;
                let ratio = w / w_dx;
                let weight = 1.0 + ANTI_CLUSTER * ratio * ratio * ratio * ratio;
                // ∇_i W_ij = dw·e points at j: down the gradient is away from crowded neighbours.
                gradient += pair.unit * (vol * weight * pair.dw);
            }
            if concentration < full {
                return Vect::ZERO;
            }
            let shift = gradient * -coefficient;
            let len = shift.norm();
            if len > limit {
                shift * (limit / len)
            } else {
                shift
            }
        })
        .collect();
    parts
        .pos
        .par_iter_mut()
        .zip(shifts.par_iter())
        .for_each(|(x, d)| *x += *d);
    list.pair_count() as u64
}
