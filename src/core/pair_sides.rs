//! What a pair loop reads of a particle ([`Peer`]), the two sides of one pair problem (a wall
//! neighbour mirrored into its state) and the relative velocity v_i − v* of the continuity
//! equation, written once over one pair (`f32`), eight side by side
//! ([`F8`](super::lanes::F8)) or sixteen (`F16`: eight lanes against two neighbours), for the
//! list loops (src/core/rates.rs) and the lane loops (src/core/lane_rates/) alike.

use super::lanes::{Real, lanes_of};
use super::particles::{Kind, Particles};
use super::riemann::{SideState, WallPressure};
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
    /// [`FLUID`] or [`AIR`] for the two phases, else the owning solid.
    pub owner: u16,
}

pub(super) const FLUID: u16 = u16::MAX;
pub(super) const AIR: u16 = u16::MAX - 1;

impl<const D: usize> Peer<D> {
    /// Whether this is a solid's boundary particle (no solid has the phases' indices).
    #[inline(always)]
    pub(super) fn is_wall(&self) -> bool {
        self.owner < AIR
    }
}

/// Packs the particles for a pair loop.
pub fn peers<const D: usize>(parts: &Particles<D>) -> Vec<Peer<D>> {
    let mut records = PeerRecords::default();
    records.pack(parts);
    records.0
}

/// The packed records of the pair loops, kept between passes: the two Riemann passes of every
/// sub-step pack into the same memory instead of collecting a new `Vec` each (8 % of a 2D
/// step's samples as a collect, 2.4 % as this fill; docs/decisions.md).
#[derive(Default)]
pub struct PeerRecords<const D: usize>(Vec<Peer<D>>);

impl<const D: usize> PeerRecords<D> {
    /// The particles packed as they are now.
    pub fn pack(&mut self, parts: &Particles<D>) -> &[Peer<D>] {
        let blank = Peer {
            vel: Vect::ZERO,
            p: 0.0,
            rho: 0.0,
            c: 0.0,
            vol: 0.0,
            owner: FLUID,
        };
        self.0.resize(parts.len(), blank);
        self.0
            .par_iter_mut()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, peer)| {
                *peer = Peer {
                    vel: parts.vel[i],
                    p: parts.pressure[i],
                    rho: parts.rho[i],
                    c: parts.c[i],
                    vol: parts.mass[i] / parts.rho[i],
                    owner: match parts.kind[i] {
                        Kind::Fluid => FLUID,
                        Kind::Air => AIR,
                        Kind::Boundary(o) => o,
                    },
                }
            });
        &self.0
    }
}

/// (g − a_w)·(r_w − r_i) for a wall particle of solid `owner` at distance `r` along `e`: the
/// pressure of the wall's mirrored state exceeds p_i by ρ_i times this (the hydrostatic and
/// inertial head between the fluid particle and the wall particle).
#[inline(always)]
pub fn wall_lift<const D: usize>(scheme: &Scheme<D>, owner: u16, e: Vect<D>, r: f32) -> f32 {
    wall_lift_of(scheme, owner, &e.0, r)
}

/// [`wall_lift`] over one pair or eight.
#[inline(always)]
pub(crate) fn wall_lift_of<T: Real, const D: usize>(scheme: &Scheme<D>, owner: u16, e: &[T; D], r: T) -> T {
    let a_w = scheme
        .solids
        .get(owner as usize)
        .map(|s| s.acceleration)
        .unwrap_or(Vect::ZERO);
    let g = scheme.gravity - a_w;
    dot(&lanes_of(#[inline(always)] |d| T::splat(g[d])), e) * r
}

/// What a pair formula reads of its own particle: one particle's, or eight side by side.
#[derive(Clone, Copy)]
pub(super) struct Own<T, const D: usize> {
    pub(super) vel: [T; D],
    pub(super) p: T,
    pub(super) rho: T,
    pub(super) c: T,
}

impl<const D: usize> Own<f32, D> {
    #[inline(always)]
    pub(super) fn of(me: &Peer<D>) -> Self {
        Own {
            vel: me.vel.0,
            p: me.p,
            rho: me.rho,
            c: me.c,
        }
    }
}

/// a·b summed in component order from zero ([`Vect::dot`]'s operations).
#[inline(always)]
pub(super) fn dot<T: Real, const D: usize>(a: &[T; D], b: &[T; D]) -> T {
    let mut s = T::splat(0.0);
    for k in 0..D {
        s = s + a[k] * b[k];
    }
    s
}

/// What a pair formula reads of its neighbour: one neighbour's values (in every lane), or with
/// [`Turn`](super::lanes::Turn)'s `F16` two neighbours' side by side. A turn of two neighbours
/// takes two of one kind: two fluid particles, or two boundary particles of one solid whose
/// normals are both zero or both not.
#[derive(Clone, Copy)]
pub(super) struct Other<T, const D: usize> {
    pub(super) vel: [T; D],
    pub(super) p: T,
    pub(super) rho: T,
    pub(super) c: T,
    /// A solid's boundary particle: the solid, and the wall's normal unless it is zero.
    pub(super) wall: Option<(u16, Option<[T; D]>)>,
}

impl<const D: usize> Other<f32, D> {
    /// Neighbour `peer`, whose wall normal `normal()` gives (read only for a wall).
    #[inline(always)]
    pub(super) fn of(peer: &Peer<D>, normal: impl FnOnce() -> Vect<D>) -> Self {
        let wall = if peer.is_wall() {
            let n = normal();
            Some((peer.owner, if n != Vect::ZERO { Some(n.0) } else { None }))
        } else {
            None
        };
        Other {
            vel: peer.vel.0,
            p: peer.p,
            rho: peer.rho,
            c: peer.c,
            wall,
        }
    }
}

/// The two sides of the pair problem of `me` with neighbour `other` (mirrored if a wall) at
/// distance `r` along `unit`, and the right side's velocity and the static head of p_L − p_R.
#[inline(always)]
#[allow(clippy::type_complexity)]
pub(super) fn pair_sides<T: Real, const D: usize>(
    scheme: &Scheme<D>,
    me: &Own<T, D>,
    other: &Other<T, D>,
    r: T,
    unit: &[T; D],
) -> (SideState<T>, SideState<T>, [T; D], T) {
    let k = T::splat;
    // The fluid side of a wall pair enters with its own pressure, tension included: a wall is the
    // mirror image of the fluid, and a mirror image of liquid in tension pulls. Entering with
    // p_i⁺ (walls never pull) keeps thin layers off the faces but makes the wall a one-sided
    // force that the classic scheme, with no Riemann dissipation, turns into energy
    // (docs/decisions.md). Where a scene wants no tension it names `PressureFloor`, which
    // removes it on both sides.
    // `head`: the static part of p_L − p_R, which `PressureJump::Dynamic` leaves out of u*.
    // Between fluid particles it is the hydrostatic −ρ̄ g·e r; a wall's mirrored state is built
    // from i's own, so its whole difference p_L − p_w is static and no pressure-driven flux
    // crosses a wall.
    let (v_j, p_j, rho_j, c_j, head) = match other.wall {
        None => {
            let head = dot(&lanes_of(#[inline(always)] |d| k(scheme.gravity[d])), unit) * r;
            (
                other.vel,
                other.p,
                other.rho,
                other.c,
                k(-0.5) * (me.rho + other.rho) * head,
            )
        }
        Some((owner, normal)) => {
            let lift = wall_lift_of(scheme, owner, unit, r);
            let p_w = match scheme.riemann.wall_pressure {
                WallPressure::Clamped => me.p.max(k(0.0)) + me.rho * lift.max(k(0.0)),
                WallPressure::Extrapolated => (me.p + me.rho * lift).max(k(0.0)),
            };
            // Mirror the velocity relative to the wall across the wall's face: v_w = v_i −
            // 2((v_i − u_w)·n)n. Only the normal part reverses; mirroring the tangential part
            // too (v_w = 2u_w − v_i) would give every diagonal wall pair a velocity jump from
            // flow *along* the wall, and the dissipation of that jump is a drag on the front
            // (docs/decisions.md). No-slip stays with the viscous term (src/core/viscosity.rs).
            let v_w: [T; D] = match normal {
                None => lanes_of(#[inline(always)] |d| other.vel[d] * k(2.0) - me.vel[d]),
                Some(n) => {
                    let rel: [T; D] = lanes_of(#[inline(always)] |d| me.vel[d] - other.vel[d]);
                    let s = k(2.0) * dot(&rel, &n);
                    lanes_of(#[inline(always)] |d| me.vel[d] - n[d] * s)
                }
            };
            (v_w, p_w, me.rho, me.c, me.p - p_w)
        }
    };
    let left = SideState {
        rho: me.rho,
        p: me.p,
        c: me.c,
        u: dot(&me.vel, unit),
    };
    let right = SideState {
        rho: rho_j,
        p: p_j,
        c: c_j,
        u: dot(&v_j, unit),
    };
    (left, right, v_j, head)
}

/// v_i − v* with v* = u* e + the mean tangential velocity: ½(v_i − v_j) + (½(U_L+U_R) − u*) e.
#[inline(always)]
pub(super) fn relative_velocity<T: Real, const D: usize>(
    me: &Own<T, D>,
    v_j: &[T; D],
    unit: &[T; D],
    left: &SideState<T>,
    right: &SideState<T>,
    u_star: T,
) -> [T; D] {
    let k = T::splat;
    let w = k(0.5) * (left.u + right.u) - u_star;
    lanes_of(#[inline(always)] |d| (me.vel[d] - v_j[d]) * k(0.5) + unit[d] * w)
}
