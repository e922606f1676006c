//! Kernel gradient correction (renormalisation): B_i = (Σ_j V_j (r_j − r_i) ⊗ ∇_i W_ij)⁻¹,
//! blended toward the identity where the neighbourhood is truncated (free surface, spray).

use super::grid::{CellGroups, Group, Near, NeighbourList};
use super::kernel::Kernel;
use super::lane_rates::{GroupAt, LaneRate, run_widest, turns};
use super::lanes::{F8, LANES, Real, Turn};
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

/// [`moment_matrix`] of eight particles in lanes (src/core/lane_rates/), one or two neighbours
/// a turn, then each one's B: the list loop's operations in its order, so the same bits.
struct MomentLanes<'a, const D: usize> {
    parts: &'a Particles<D>,
    groups: &'a CellGroups<D>,
    kernel: &'a Kernel,
}

impl<const D: usize> LaneRate<D> for MomentLanes<'_, D> {
    type Out = Mat<D>;
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    fn rate<V: Turn>(&self, group: &Group, near: Near) -> [Mat<D>; LANES] {
        let parts = self.parts;
        let at = GroupAt::<V, D>::new(self.groups, group);
        let vol = |j: u32| parts.mass[j as usize] / parts.rho[j as usize];
        let mut m = [[F8::splat(0.0); D]; D];
        turns::<V, _, _>(
            near,
            |_, _| true,
            #[inline(always)]
            |a, b| at.neighbours(self.groups, self.kernel, a, b),
            #[inline(always)]
            |a, b, n| {
                let s = V::of_two(vol(a.0), vol(b.0)) * n.r * n.dw;
                (n, s)
            },
            #[inline(always)]
            |(n, s)| {
                for a in 0..D {
                    for b in 0..D {
                        let term = n.unit[a] * n.unit[b] * *s;
                        m[a][b] = V::add_in_order(m[a][b], V::select(n.hit, term, V::splat(0.0)));
                    }
                }
            },
        );
        let mut out = [Mat::ZERO; LANES];
        for a in 0..D {
            for b in 0..D {
                let v = m[a][b].to_array();
                for l in 0..LANES {
                    out[l].0[a][b] = v[l];
                }
            }
        }
        for o in &mut out {
            *o = blended_inverse(o);
        }
        out
    }
}

/// Refreshes B_i for every fluid particle (once per advection step). Returns pair evaluations.
pub fn update_correction<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    kernel: &Kernel,
) -> u64 {
    let mut out = std::mem::take(&mut parts.correction);
    if list.groups.is_built() {
        let groups = &list.groups;
        let pass = MomentLanes {
            parts,
            groups,
            kernel,
        };
        run_widest(&mut out, Some(Mat::IDENTITY), groups, &pass);
        parts.correction = out;
        return list.pair_count() as u64;
    }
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
