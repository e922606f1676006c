//! Kernel gradient correction (renormalisation): B_i = (Σ_j V_j (r_j − r_i) ⊗ ∇_i W_ij)⁻¹,
//! blended toward the identity where the neighbourhood is truncated (free surface, spray).

use super::grid::NeighbourList;
use super::particles::Particles;
use super::vector::Mat;
use rayon::prelude::*;

/// Below this mean eigenvalue λ = det(M)^(1/D) the raw inverse is not trusted at all: a particle on
/// a flat free surface has λ ≈ 0.5, and inverting there amplifies noise instead of fixing consistency.
const LAMBDA_UNTRUSTED: f32 = 0.6;
/// Above this λ the neighbourhood is full enough to use the exact inverse.
const LAMBDA_TRUSTED: f32 = 0.9;

/// The moment matrix M_i = Σ_j V_j (r_j − r_i) ⊗ ∇_i W_ij.
#[inline]
pub fn moment_matrix<const D: usize>(
    parts: &Particles<D>,
    list: &NeighbourList<D>,
    i: usize,
) -> Mat<D> {
    let mut m = Mat::ZERO;
    for pair in list.of(i) {
        let j = pair.j as usize;
        let vol_j = parts.mass[j] / parts.rho[j];
        // (r_j − r_i) = r e and ∇_i W = dw e, so the outer product is r·dw·(e ⊗ e).
        m += pair.unit.outer(pair.unit) * (vol_j * pair.r * pair.dw);
    }
    m
}

/// B from M: exact inverse in the interior, identity where truncated, smooth in between.
#[inline]
pub fn blended_inverse<const D: usize>(m: &Mat<D>) -> Mat<D> {
    let det = m.determinant();
    // Also catches NaN: a non-positive or undefined determinant has no trusted inverse.
    if det.is_nan() || det <= 0.0 {
        return Mat::IDENTITY;
    }
    let lambda = det.powf(1.0 / D as f32);
    let t = ((lambda - LAMBDA_UNTRUSTED) / (LAMBDA_TRUSTED - LAMBDA_UNTRUSTED)).clamp(0.0, 1.0);
    let w = t * t * (3.0 - 2.0 * t);
    match m.inverse() {
        Some(inv) if inv.is_finite() && w > 0.0 => inv * w + Mat::IDENTITY * (1.0 - w),
        _ => Mat::IDENTITY,
    }
}

/// Refreshes B_i for every fluid particle (once per advection step). Returns pair evaluations.
pub fn update_correction<const D: usize>(parts: &mut Particles<D>, list: &NeighbourList<D>) -> u64 {
    let mut out = std::mem::take(&mut parts.correction);
    {
        let parts = &*parts;
        out.par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each(|(i, b)| {
                *b = if parts.kind[i].is_fluid() {
                    blended_inverse(&moment_matrix(parts, list, i))
                } else {
                    Mat::IDENTITY
                };
            });
    }
    parts.correction = out;
    list.pair_count() as u64
}
