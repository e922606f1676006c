//! Pair loops of the Riemann scheme: momentum and continuity, each once per acoustic sub-step
//! (the internal-energy equation of ideal gases, which shares them, is in `energy_rates.rs`).
//!
//! Each fluid particle gathers over its own list, so the sums are deterministic and independent
//! of the thread count. A boundary neighbour enters through its mirrored state:
//! p_w = p_i + ρ_i·max(0, (g − a_w)·(r_w − r_i)), v_w = v_i − 2((v_i − u_w)·n)n (n the wall normal).

use super::grid::{NeighbourList, Pair};
use super::kernel::Kernel;
use super::lane_rates::{continuity_lanes, momentum_lanes};
use super::pair_sides::{Other, Own, pair_sides, relative_velocity};
use super::particles::Particles;
use super::reconstruction::{Gradients, OwnStates, PairStates, Reconstructed, gradients_for};
use super::riemann::Interface;
use super::scheme::Scheme;
use super::vector::Vect;
use rayon::prelude::*;

pub use super::pair_sides::{Peer, PeerRecords, peers, wall_lift};

/// Solves the pair problem of fluid particle `me` with neighbour `pair` (mirrored if a wall);
/// returns the interface state, v_i − v*, and V_j.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn solve_pair<const D: usize, S: PairStates<D>>(
    peers: &[Peer<D>],
    normals: &[Vect<D>],
    scheme: &Scheme<D>,
    states: &S,
    i: usize,
    me: &Peer<D>,
    pair: &Pair<D>,
    h: f32,
) -> (Interface, Vect<D>, f32) {
    let other = &peers[pair.j as usize];
    let wall = other.is_wall();
    let own = Own::of(me);
    let unit = &pair.unit.0;
    let side = Other::of(other, || normals[pair.j as usize]);
    let (left, right, v_j, head) = pair_sides(scheme, &own, &side, pair.r, unit);
    // A pair across the phase interface of a two-phase run takes the two-impedance solution;
    // every other pair (all of them in a single-phase run) the scheme's own.
    let star = if !wall && other.owner != me.owner {
        scheme.riemann.solve_across_phases(&left, &right, head)
    } else {
        // A reconstructing pass solves its fluid pairs from the midpoint states; rel below keeps
        // the particles' own normal velocities, so a linear field gives v_i − v* = ½(v_i − v_j).
        // `S::RECONSTRUCTS` is a constant: the first-order passes compile without the branch.
        if S::RECONSTRUCTS && !wall {
            let (l, r) = states.of_pair(i, pair, &left, &right, head);
            scheme
                .pair_scheme
                .solve(&scheme.riemann.for_pair(wall), &l, &r, pair.r, h, head)
        } else {
            scheme
                .pair_scheme
                .solve(&scheme.riemann.for_pair(wall), &left, &right, pair.r, h, head)
        }
    };
    let rel = relative_velocity(&own, &v_j, unit, &left, &right, star.u_star);
    (star, Vect(rel), other.vol)
}

/// Runs `rate(i, me, pairs)` for every fluid particle in parallel into `out` (zero for boundary
/// particles): the gather loop all pair rates share. Returns the number of pair evaluations.
pub(super) fn gather<const D: usize, T: Send + Sync + Copy>(
    out: &mut [T],
    peers: &[Peer<D>],
    list: &NeighbourList<D>,
    zero: T,
    rate: impl Fn(usize, &Peer<D>, &[Pair<D>]) -> T + Sync,
) -> u64 {
    const TASK: usize = 256;
    out.par_chunks_mut(TASK).enumerate().for_each(|(c, chunk)| {
        // The loop compiled twice, the second with AVX2 and FMA, taken where the CPU has them
        // (src/core/wide.rs): the same operations, the same bits.
        // Inlined by order, not by the compiler's estimate: left to it, the loops of one build
        // were inlined whole into the AVX2 form and those of the next (more code beside them) were
        // not and ran in the baseline form, 10 % slower (docs/decisions.md).
        super::wide::run(#[inline(always)]
        || {
            for (k, o) in chunk.iter_mut().enumerate() {
                let i = c * TASK + k;
                let me = &peers[i];
                *o = if !me.is_wall() {
                    rate(i, me, list.of(i))
                } else {
                    zero
                };
            }
        })
    });
    list.pair_count() as u64
}

/// The pair terms of an adaptive smoothing length (src/core/smoothing.rs): each particle's h and
/// grad-h factor Ω. With them the momentum equation is Price (2012) eq. 35 with the interface
/// pressure p* in place of P_i and P_j (Inutsuka 2002's Godunov SPH does the same):
///   dv_i/dt = −Σ_j m_j p* [∂W(h_i)/(Ω_i ρ_i²) + ∂W(h_j)/(Ω_j ρ_j²)] e_ij,
/// symmetric in i and j, so momentum and (with the energy rate below) total energy are conserved.
/// A wall particle mirrors i (ρ_j = ρ_i, h_j = h_i, Ω_j = Ω_i, m_j = ρ_i V_j).
pub(super) struct GradH<'a> {
    h: &'a [f32],
    omega: &'a [f32],
    /// Each particle's kernel at its own h, built once per pass (not once per pair).
    kernels: Vec<Kernel>,
}

impl<'p> GradH<'p> {
    pub(super) fn of<const D: usize>(
        h: &'p [f32],
        omega: &'p [f32],
        scheme: &Scheme<D>,
    ) -> Option<Self> {
        scheme.adaptive().then(|| GradH {
            h,
            omega,
            kernels: h.par_iter().map(|&h| scheme.kernel.with_h(h)).collect(),
        })
    }

    /// The pair's smoothing length for the Riemann solver's h-scaled terms: the mean.
    #[inline(always)]
    pub(super) fn pair_h<const D: usize>(&self, i: usize, pair: &Pair<D>) -> f32 {
        0.5 * (self.h[i] + self.h[pair.j as usize])
    }

    /// The kernel slope of the pair's other side at its own h_j (pair.dw is i's, at h_i).
    #[inline(always)]
    pub(super) fn other_slope<const D: usize>(&self, pair: &Pair<D>) -> f32 {
        -self.kernels[pair.j as usize].derivative(pair.r)
    }

    /// w_ij with dv_i/dt = −Σ_j p* w_ij e_ij; `dw_j` is [`Self::other_slope`].
    #[inline(always)]
    pub(super) fn momentum_weight<const D: usize>(
        &self,
        i: usize,
        me: &Peer<D>,
        other: &Peer<D>,
        pair: &Pair<D>,
        dw_j: f32,
    ) -> f32 {
        let own = pair.dw / (self.omega[i] * me.rho);
        if other.is_wall() {
            return 2.0 * other.vol * own;
        }
        let j = pair.j as usize;
        let m_j = other.vol * other.rho;
        m_j * (own / me.rho + dw_j / (self.omega[j] * other.rho * other.rho))
    }

    /// The factor of (v_i − v*)·e dw_i in dρ_i/dt: 2 m_j/Ω_i, the time derivative of the
    /// summation density at fixed h (Price 2012 eq. 29) with the Riemann solver's v*.
    #[inline(always)]
    fn continuity_weight<const D: usize>(&self, i: usize, me: &Peer<D>, other: &Peer<D>) -> f32 {
        let rho_j = if !other.is_wall() { other.rho } else { me.rho };
        2.0 * other.vol * rho_j / self.omega[i]
    }
}

/// dv/dt = −(2/ρ_i) Σ_j V_j p* ∇_i W_ij (seed eq. 12) times `scheme.gradient_scale` (the
/// lattice normalisation of [`super::scheme::PressureGradient`]) for every fluid particle, from
/// the current pressures and velocities (the grad-h form of [`GradH`] under an adaptive
/// smoothing length). Returns the number of pair evaluations.
pub fn momentum_rates<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
    records: &mut PeerRecords<D>,
) -> u64 {
    let pass = PressureForce {
        peers: records.pack(parts),
        grad_h: GradH::of(&parts.h, &parts.omega, scheme),
        normals: &parts.normal,
        scheme,
    };
    // The pair states are a type, chosen once per pass: the first-order loops carry nothing of
    // the reconstruction (a run-time choice per pair made them 18 % slower).
    if let Some(g) = gradients_for(&pass.peers, list, scheme) {
        return momentum_reconstructed(&pass, &mut parts.acc, list, &g);
    }
    if list.groups.is_built() {
        return momentum_lanes(&mut parts.acc, &pass.peers, &parts.normal, list, scheme);
    }
    gather(&mut parts.acc, &pass.peers, list, Vect::ZERO, #[inline(always)] |i, me, pairs| {
        pass.acceleration(&OwnStates, i, me, pairs, |_| 1.0, |star| star.p_star)
    })
}

#[inline(never)]
fn momentum_reconstructed<const D: usize>(
    pass: &PressureForce<D>,
    acc: &mut [Vect<D>],
    list: &NeighbourList<D>,
    gradients: &[Gradients<D>],
) -> u64 {
    let states = Reconstructed::new(gradients, pass.scheme);
    gather(acc, &pass.peers, list, Vect::ZERO, #[inline(always)] |i, me, pairs| {
        pass.acceleration(&states, i, me, pairs, |_| 1.0, |star| star.p_star)
    })
}

/// What the pressure term of the momentum equation reads, gathered once per pass.
pub(super) struct PressureForce<'a, const D: usize> {
    pub(super) peers: &'a [Peer<D>],
    pub(super) grad_h: Option<GradH<'a>>,
    pub(super) normals: &'a [Vect<D>],
    pub(super) scheme: &'a Scheme<D>,
}

impl<const D: usize> PressureForce<'_, D> {
    /// dv_i/dt from the pairs of i, each taken `weight(j)` times (1 for the momentum equation;
    /// a wall probe's weights pick its sensor's face) with the pair pressure `pressure(p*)`
    /// (p* itself but for a wall load's parts, [`LoadPart`]). A weight of exactly 1 leaves the
    /// sum bit-for-bit as it is without one.
    #[inline(always)]
    pub(super) fn acceleration<S: PairStates<D>>(
        &self,
        states: &S,
        i: usize,
        me: &Peer<D>,
        pairs: &[Pair<D>],
        weight: impl Fn(usize) -> f32,
        pressure: impl Fn(&Interface) -> f32,
    ) -> Vect<D> {
        let (peers, scheme) = (&self.peers, self.scheme);
        let scale = scheme.gradient_scale;
        let mut force = Vect::ZERO;
        if let Some(g) = &self.grad_h {
            for pair in pairs {
                let k = weight(pair.j as usize);
                if k == 0.0 {
                    continue;
                }
                let (star, _, _) =
                    solve_pair(peers, self.normals, scheme, states, i, me, pair, g.pair_h(i, pair));
                let w =
                    g.momentum_weight(i, me, &peers[pair.j as usize], pair, g.other_slope(pair));
                force += pair.unit * (w * pressure(&star) * k);
            }
            return force * -scale;
        }
        let h = scheme.kernel.h;
        for pair in pairs {
            let k = weight(pair.j as usize);
            if k == 0.0 {
                continue;
            }
            let (star, _, vol_j) = solve_pair(peers, self.normals, scheme, states, i, me, pair, h);
            force += pair.unit * (pair.dw * vol_j * pressure(&star) * k);
        }
        force * (-2.0 * scale / me.rho)
    }
}

/// dρ/dt = 2ρ_i Σ_j V_j (v_i − v*)·(B_i ∇_i W_ij) (seed eq. 11) for every fluid particle, from the
/// current velocities and pressures. Returns the number of pair evaluations.
pub fn continuity_rates<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
    records: &mut PeerRecords<D>,
) -> u64 {
    let peers = records.pack(parts);
    if list.groups.is_built() {
        return continuity_lanes(&mut parts.drho, &parts.correction, &peers, &parts.normal, list, scheme);
    }
    match gradients_for(&peers, list, scheme) {
        None => continuity_with(parts, list, scheme, &peers, &OwnStates),
        Some(g) => continuity_reconstructed(parts, list, scheme, &peers, &g),
    }
}

#[inline(never)]
fn continuity_reconstructed<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
    peers: &[Peer<D>],
    gradients: &[Gradients<D>],
) -> u64 {
    continuity_with(parts, list, scheme, peers, &Reconstructed::new(gradients, scheme))
}

#[inline(always)]
fn continuity_with<const D: usize, S: PairStates<D>>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
    peers: &[Peer<D>],
    states: &S,
) -> u64 {
    let Particles {
        drho,
        correction,
        normal: normals,
        h: hs,
        omega,
        ..
    } = parts;
    let grad_h = GradH::of(hs, omega, scheme);
    let h = scheme.kernel.h;
    gather(drho, peers, list, 0.0, #[inline(always)] |i, me, pairs| {
        let b = correction[i];
        let mut div = 0.0;
        if let Some(g) = &grad_h {
            for pair in pairs {
                let (_, rel, _) =
                    solve_pair(peers, normals, scheme, states, i, me, pair, g.pair_h(i, pair));
                let w = g.continuity_weight(i, me, &peers[pair.j as usize]);
                div += w * pair.dw * rel.dot(b.mul_vec(pair.unit));
            }
            return div;
        }
        for pair in pairs {
            let (_, rel, vol_j) = solve_pair(peers, normals, scheme, states, i, me, pair, h);
            div += vol_j * pair.dw * rel.dot(b.mul_vec(pair.unit));
        }
        2.0 * me.rho * div
    })
}
