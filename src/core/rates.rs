//! Pair loops of the Riemann scheme: momentum and continuity (each once per acoustic sub-step)
//! and the internal-energy equation (ideal gases only).
//!
//! Each fluid particle gathers over its own list, so the sums are deterministic and independent
//! of the thread count. A boundary neighbour enters through its mirrored state:
//! p_w = p_i + ρ_i·max(0, (g − a_w)·(r_w − r_i)), v_w = v_i − 2((v_i − u_w)·n)n (n the wall normal).

use super::grid::{NeighbourList, Pair};
use super::particles::{Kind, Particles};
use super::riemann::{Interface, SideState, WallPressure};
use super::scheme::Scheme;
use super::vector::Vect;
use rayon::prelude::*;

/// What a pair loop reads of one particle, packed so that a neighbour costs one cache line
/// instead of five scattered loads.
#[derive(Clone, Copy, Debug)]
pub struct Peer<const D: usize> {
    pub vel: Vect<D>,
    pub p: f32,
    pub rho: f32,
    pub c: f32,
    /// Volume m/ρ.
    pub vol: f32,
    /// `u16::MAX` for fluid, else the owning solid.
    pub owner: u16,
}

const FLUID: u16 = u16::MAX;

/// Packs the particles for a pair loop.
pub fn peers<const D: usize>(parts: &Particles<D>) -> Vec<Peer<D>> {
    (0..parts.len())
        .into_par_iter()
        .with_min_len(1024)
        .map(|i| Peer {
            vel: parts.vel[i],
            p: parts.p[i],
            rho: parts.rho[i],
            c: parts.c[i],
            vol: parts.mass[i] / parts.rho[i],
            owner: match parts.kind[i] {
                Kind::Fluid => FLUID,
                Kind::Boundary(o) => o,
            },
        })
        .collect()
}

/// (g − a_w)·(r_w − r_i) for wall particle `pair.j` of solid `owner`: the pressure of the
/// wall's mirrored state exceeds p_i by ρ_i times this (the hydrostatic and inertial head between
/// the fluid particle and the wall particle).
#[inline(always)]
pub fn wall_lift<const D: usize>(scheme: &Scheme<D>, owner: u16, pair: &Pair<D>) -> f32 {
    let a_w = scheme
        .solids
        .get(owner as usize)
        .map(|s| s.acceleration)
        .unwrap_or(Vect::ZERO);
    (scheme.gravity - a_w).dot(pair.e) * pair.r
}

/// Solves the pair problem of fluid particle `me` with neighbour `pair` (mirrored if a wall);
/// returns the interface state, v_i − v*, and V_j.
#[inline(always)]
fn solve_pair<const D: usize>(
    peers: &[Peer<D>],
    normals: &[Vect<D>],
    scheme: &Scheme<D>,
    me: &Peer<D>,
    pair: &Pair<D>,
) -> (Interface, Vect<D>, f32) {
    let other = &peers[pair.j as usize];
    let wall = other.owner != FLUID;
    // The fluid side of a wall pair enters with its own pressure, tension included: a wall is the
    // mirror image of the fluid, and a mirror image of liquid in tension pulls. Entering with
    // p_i⁺ (walls never pull) kept thin layers in tension off the faces (the put-back net's rate
    // in an H/dx = 10 dam break fell from 3.9e-4 to 0) but made the wall a one-sided force: the
    // classic scheme, which has no Riemann dissipation to absorb it, gained 29 % energy in the
    // same case. Where a scene wants no tension it names `PressureFloor`, which removes it on
    // both sides.
    // `head`: the static part of p_L − p_R, which `PressureJump::Dynamic` leaves out of u*.
    // Between fluid particles it is the hydrostatic −ρ̄ g·e r; a wall's mirrored state is built
    // from i's own, so its whole difference p_L − p_w is static and no pressure-driven flux
    // crosses a wall.
    let (v_j, p_j, rho_j, c_j, head) = if !wall {
        let head = scheme.gravity.dot(pair.e) * pair.r;
        (other.vel, other.p, other.rho, other.c, -0.5 * (me.rho + other.rho) * head)
    } else {
        let lift = wall_lift(scheme, other.owner, pair);
        let p_w = match scheme.riemann.wall_pressure {
            WallPressure::Clamped => me.p.max(0.0) + me.rho * lift.max(0.0),
            WallPressure::Extrapolated => (me.p + me.rho * lift).max(0.0),
        };
        // Mirror the velocity relative to the wall across the wall's face: v_w = v_i − 2((v_i −
        // u_w)·n)n. Only the normal part reverses; mirroring the tangential part too (v_w =
        // 2u_w − v_i) would give every diagonal wall pair a velocity jump from flow *along* the
        // wall, and the dissipation of that jump is a drag that slowed a dam break's front by
        // 10 % at H/dx = 40. No-slip stays with the viscous term (src/core/viscosity.rs).
        let n = normals[pair.j as usize];
        let v_w = if n == Vect::ZERO {
            other.vel * 2.0 - me.vel
        } else {
            me.vel - n * (2.0 * (me.vel - other.vel).dot(n))
        };
        (v_w, p_w, me.rho, me.c, me.p - p_w)
    };
    let left = SideState {
        rho: me.rho,
        p: me.p,
        c: me.c,
        u: me.vel.dot(pair.e),
    };
    let right = SideState {
        rho: rho_j,
        p: p_j,
        c: c_j,
        u: v_j.dot(pair.e),
    };
    let star = scheme
        .pair_scheme
        .solve(&scheme.riemann, &left, &right, pair.r, scheme.kernel.h, head);
    // v* = u* e + the mean tangential velocity, so v_i − v* = ½(v_i − v_j) + (½(U_L+U_R) − u*) e.
    let rel = (me.vel - v_j) * 0.5 + pair.e * (0.5 * (left.u + right.u) - star.u_star);
    (star, rel, other.vol)
}

/// Runs `rate(i, me, pairs)` for every fluid particle in parallel into `out` (zero for boundary
/// particles): the gather loop all pair rates share. Returns the number of pair evaluations.
fn gather<const D: usize, T: Send + Sync + Copy>(
    out: &mut [T],
    peers: &[Peer<D>],
    list: &NeighbourList<D>,
    zero: T,
    rate: impl Fn(usize, &Peer<D>, &[Pair<D>]) -> T + Sync,
) -> u64 {
    out.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, o)| {
            let me = &peers[i];
            *o = if me.owner == FLUID {
                rate(i, me, list.of(i))
            } else {
                zero
            };
        });
    list.pair_count() as u64
}

/// dv/dt = −(2/ρ_i) Σ_j V_j p* ∇_i W_ij (seed eq. 12) for every fluid particle, from the current
/// pressures and velocities. Returns the number of pair evaluations.
pub fn momentum_rates<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
) -> u64 {
    let peers = peers(parts);
    let normals = &parts.normal;
    gather(&mut parts.acc, &peers, list, Vect::ZERO, |_, me, pairs| {
        let mut force = Vect::ZERO;
        for pair in pairs {
            let (star, _, vol_j) = solve_pair(&peers, normals, scheme, me, pair);
            force += pair.e * (pair.dw * vol_j * star.p_star);
        }
        force * (-2.0 / me.rho)
    })
}

/// dρ/dt = 2ρ_i Σ_j V_j (v_i − v*)·(B_i ∇_i W_ij) (seed eq. 11) for every fluid particle, from the
/// current velocities and pressures. Returns the number of pair evaluations.
pub fn continuity_rates<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
) -> u64 {
    let peers = peers(parts);
    let Particles {
        drho,
        correction,
        normal: normals,
        ..
    } = parts;
    gather(drho, &peers, list, 0.0, |i, me, pairs| {
        let b = correction[i];
        let mut div = 0.0;
        for pair in pairs {
            let (_, rel, vol_j) = solve_pair(&peers, normals, scheme, me, pair);
            div += vol_j * pair.dw * rel.dot(b.mul_vec(pair.e));
        }
        2.0 * me.rho * div
    })
}

/// de/dt = (2/ρ_i) Σ_j V_j p* (v_i − v*)·∇_i W_ij: the work of the same interface states the
/// momentum equation uses, so that Σ m (½v² + e) is conserved by the semi-discrete scheme.
pub fn energy_rates<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
) -> u64 {
    let peers = peers(parts);
    let normals = &parts.normal;
    gather(&mut parts.de, &peers, list, 0.0, |_, me, pairs| {
        let mut sum = 0.0;
        for pair in pairs {
            let (star, rel, vol_j) = solve_pair(&peers, normals, scheme, me, pair);
            sum += vol_j * star.p_star * pair.dw * rel.dot(pair.e);
        }
        2.0 / me.rho * sum
    })
}
