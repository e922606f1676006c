//! Second-order Riemann states (MUSCL-type reconstruction): each fluid pair's left and right
//! states are taken at the pair's midpoint from limited, kernel-corrected gradients of p, ρ and
//! v, so that the solver's dissipative part, ½Z(u_L − u_R) and (p_L − p_R)/(2Z), is O(dx²) where
//! the flow is smooth instead of O(dx), and first order where it is not (noise, impacts, shocks).
//!
//! The form is the edge-based MUSCL of unstructured finite volumes (Vila 1999's SPH-ALE uses the
//! same): along the pair vector r_ij = r_j − r_i, with Δ = f_j − f_i and the particle's own slope
//! s_i = ∇f_i·r_ij, i's two one-sided slopes are the downwind Δ and the upwind 2s_i − Δ (the
//! difference to the virtual particle behind i), and
//!   f_L = f_i + ½ φ(2s_i − Δ, Δ),   f_R = f_j − ½ φ(2s_j − Δ, Δ),
//! with φ van Leer's or minmod's limiter (zero where the two slopes disagree in sign). A linear
//! field has s_i = s_j = Δ, so f_L = f_R: no jump, no dissipation. At a step between i and j the
//! kernel-smoothed slopes are below Δ/2 (0.44 Δ for the cubic spline at h = 1.3 dx in 1D), the
//! upwind slopes change sign and the first-order states come back.
//!
//! Pressure is reconstructed without its hydrostatic part where the pair solve leaves the static
//! head out of u* (`PressureJump::Dynamic`): the slopes are of p − ρ g·r and Δ is the pair's
//! dynamic jump, so water at rest stays at rest whatever its gradients. The velocity enters as
//! its component along the pair, u = v·e_ij, whose slope is e·(∇v_i r_ij).
//!
//! Which pairs: fluid pairs of one phase. A wall pair keeps its first-order states: its right
//! state is the mirror of i's own (the normal velocity reversed about the wall's, the static
//! head added), so its jump is the wall's boundary condition, not a smoothness error, and
//! reconstructing the fluid side alone would leave the mirror inconsistent with it. A pair
//! across the phase interface keeps its two-impedance solution. The gradients sum over the same
//! pairs (fluid neighbours of the particle's own phase) with their own moment matrix, blended
//! toward the identity where the neighbourhood is truncated as the kernel correction is
//! (src/core/correction.rs): exact for linear fields in the interior; at the free surface and
//! beside walls the slopes come out small and the limiter returns first order.
//!
//! Symmetry: swapping i and j negates e, Δ and every slope exactly, the limiters are odd to the
//! bit, so p*_ij = p*_ji and u*_ij = −u*_ji bit for bit and momentum stays conserved.
//!
//! Cost: one gradient pass before each Riemann pair pass (momentum, continuity, energy), a pair
//! loop with no solve (docs/accuracy.md measures the whole).

use super::correction::blended_inverse;
use super::grid::{NeighbourList, Pair};
use super::rates::Peer;
use super::riemann::{PressureJump, SideState};
use super::scheme::Scheme;
use super::vector::{Mat, Vect};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Where the Riemann states of a pair are taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Reconstruction {
    /// The particles' own states (first order): the seed paper's scheme.
    #[default]
    None,
    /// Limited linear reconstruction to the pair's midpoint (second order where smooth).
    Linear { limiter: Limiter },
}

/// The slope limiter of [`Reconstruction::Linear`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Limiter {
    /// van Leer's harmonic mean 2ab/(a + b): smooth, up to twice the smaller slope.
    VanLeer,
    /// The smaller slope: the most dissipative of the TVD limiters.
    Minmod,
}

impl Limiter {
    /// The limited slope of the one-sided slopes `a` and `b`: zero unless they share a sign.
    /// Odd to the bit, φ(−a, −b) = −φ(a, b): what keeps the pair states symmetric.
    #[inline(always)]
    pub fn limit(self, a: f32, b: f32) -> f32 {
        // Computed whole and then selected, not branched on: the sign test is data (noise
        // flips it pair to pair) and a mispredicted branch per limiter call cost more than the
        // whole Riemann solve. Where the test fails the value is discarded (a + b may be 0).
        let prod = a * b;
        let value = match self {
            Limiter::VanLeer => 2.0 * prod / (a + b),
            // The smaller magnitude with the slopes' (common) sign: min and copysign, no branch.
            Limiter::Minmod => a.abs().min(b.abs()).copysign(a),
        };
        // Also zero for NaN: a slope that is not a number does not reconstruct.
        if prod > 0.0 { value } else { 0.0 }
    }

    /// (f_L, f_R) at the midpoint from f_i, f_j, their slopes s_i, s_j over r_ij and the
    /// pair's jump Δ (f_j − f_i, or its dynamic part for the pressure).
    #[inline(always)]
    pub fn midpoint(self, f_i: f32, f_j: f32, s_i: f32, s_j: f32, delta: f32) -> (f32, f32) {
        (
            f_i + 0.5 * self.limit(2.0 * s_i - delta, delta),
            f_j - 0.5 * self.limit(2.0 * s_j - delta, delta),
        )
    }
}

/// Kernel-corrected gradients of one particle's state.
#[derive(Clone, Copy, Debug, Default)]
pub struct Gradients<const D: usize> {
    /// ∇p, less ρ g where the pair solve treats the hydrostatic head as static.
    pub p: Vect<D>,
    pub rho: Vect<D>,
    /// ∇v: row a, column b is ∂v_a/∂x_b.
    pub vel: Mat<D>,
}

/// The gradients of every particle (zero for boundary particles), when `scheme` reconstructs.
pub fn gradients_for<const D: usize>(
    peers: &[Peer<D>],
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
) -> Option<Vec<Gradients<D>>> {
    if !matches!(scheme.riemann.reconstruction, Reconstruction::Linear { .. }) {
        return None;
    }
    let dynamic = scheme.riemann.pressure_jump == PressureJump::Dynamic;
    Some(
        (0..peers.len())
            .into_par_iter()
            .with_min_len(256)
            .map(|i| {
                let me = &peers[i];
                if me.is_wall() {
                    return Gradients::default();
                }
                let (mut m, mut gp, mut grho, mut gv) =
                    (Mat::ZERO, Vect::ZERO, Vect::ZERO, Mat::ZERO);
                for pair in list.of(i) {
                    let other = &peers[pair.j as usize];
                    if other.is_wall() || other.owner != me.owner {
                        continue;
                    }
                    // V_j ∇_i W_ij = V_j dw e; (r_j − r_i) = r e.
                    let w = other.vol * pair.dw;
                    m += pair.unit.outer(pair.unit) * (w * pair.r);
                    gp += pair.unit * (w * (other.p - me.p));
                    grho += pair.unit * (w * (other.rho - me.rho));
                    gv += (other.vel - me.vel).outer(pair.unit) * w;
                }
                // G = M ∇f for a linear f, and for v, G_v = (∇v) M (M is symmetric).
                let b = blended_inverse(&m);
                let mut p = b.mul_vec(gp);
                if dynamic {
                    p -= scheme.gravity * me.rho;
                }
                Gradients {
                    p,
                    rho: b.mul_vec(grho),
                    vel: gv * b,
                }
            })
            .collect(),
    )
}

/// Where a pair pass takes each fluid pair's Riemann states: a type, so that the choice is made
/// once per pass and the first-order loops carry nothing of the reconstruction.
pub trait PairStates<const D: usize>: Sync {
    /// Whether [`Self::of_pair`] does anything (false: the pass uses the own states directly).
    const RECONSTRUCTS: bool;
    /// The (left, right) states of fluid pair (i, `pair.j`) from the particles' own `left`,
    /// `right` and the pair's static head (as [`super::rates`] computes it).
    fn of_pair(
        &self,
        i: usize,
        pair: &Pair<D>,
        left: &SideState,
        right: &SideState,
        head: f32,
    ) -> (SideState, SideState);
}

/// The particles' own states (first order).
pub struct OwnStates;

impl<const D: usize> PairStates<D> for OwnStates {
    const RECONSTRUCTS: bool = false;
    #[inline(always)]
    fn of_pair(
        &self,
        _: usize,
        _: &Pair<D>,
        l: &SideState,
        r: &SideState,
        _: f32,
    ) -> (SideState, SideState) {
        (*l, *r)
    }
}

/// The states at the pair's midpoint, from this pass's gradients.
pub struct Reconstructed<'a, const D: usize> {
    gradients: &'a [Gradients<D>],
    limiter: Limiter,
    /// Whether the pair solve leaves the static head out of u* (`PressureJump::Dynamic`).
    dynamic: bool,
}

impl<'a, const D: usize> Reconstructed<'a, D> {
    pub fn new(gradients: &'a [Gradients<D>], scheme: &Scheme<D>) -> Self {
        let Reconstruction::Linear { limiter } = scheme.riemann.reconstruction else {
            panic!("Reconstructed states for a scheme that does not reconstruct");
        };
        Self {
            gradients,
            limiter,
            dynamic: scheme.riemann.pressure_jump == PressureJump::Dynamic,
        }
    }
}

impl<const D: usize> PairStates<D> for Reconstructed<'_, D> {
    const RECONSTRUCTS: bool = true;
    #[inline(always)]
    fn of_pair(
        &self,
        i: usize,
        pair: &Pair<D>,
        l: &SideState,
        r: &SideState,
        head: f32,
    ) -> (SideState, SideState) {
        let static_head = if self.dynamic { head } else { 0.0 };
        midpoint_states(
            self.limiter,
            &self.gradients[i],
            &self.gradients[pair.j as usize],
            l,
            r,
            pair.unit,
            pair.r,
            static_head,
        )
    }
}

/// The states of fluid pair (i, j) at its midpoint, from the particles' own `l`, `r` (u along
/// `unit`), their gradients, the pair's distance and `static_head`, the part of p_i − p_j that
/// the solve treats as static (the hydrostatic head under `PressureJump::Dynamic`, else 0).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn midpoint_states<const D: usize>(
    limiter: Limiter,
    gi: &Gradients<D>,
    gj: &Gradients<D>,
    l: &SideState,
    r: &SideState,
    unit: Vect<D>,
    dist: f32,
    static_head: f32,
) -> (SideState, SideState) {
    let slope = |g: Vect<D>| g.dot(unit) * dist;
    let (p_l, p_r) = limiter.midpoint(
        l.p,
        r.p,
        slope(gi.p),
        slope(gj.p),
        (r.p - l.p) + static_head,
    );
    let (rho_l, rho_r) =
        limiter.midpoint(l.rho, r.rho, slope(gi.rho), slope(gj.rho), r.rho - l.rho);
    let u_slope = |g: &Mat<D>| unit.dot(g.mul_vec(unit)) * dist;
    let (u_l, u_r) = limiter.midpoint(l.u, r.u, u_slope(&gi.vel), u_slope(&gj.vel), r.u - l.u);
    (
        SideState {
            rho: rho_l,
            p: p_l,
            c: l.c,
            u: u_l,
        },
        SideState {
            rho: rho_r,
            p: p_r,
            c: r.c,
            u: u_r,
        },
    )
}

#[cfg(test)]
mod tests;
