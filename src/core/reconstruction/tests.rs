//! Contract of the midpoint reconstruction, on a jittered 2D lattice (±0.2 dx, cubic spline,
//! h = 1.3 dx):
//! - a linear p, ρ and v gives no jump at any interior pair: |p_L − p_R| and |u_L − u_R| at most
//!   10⁻³ of the first-order jumps |p_j − p_i|, |u_j − u_i|. The gradients are exact for linear
//!   fields where the neighbourhood is full, so what is left is f32 rounding through sums of
//!   ~20 terms and a matrix inverse (~10⁻⁵); 10⁻³ leaves a hundredfold margin and still fails
//!   any real first-order remainder (which is 1). Interior: both particles 3 h from every edge,
//!   where the moment matrix is trusted whole;
//! - a step in p and v gives the first-order jump back, exactly, at the pairs of the step's two
//!   columns side by side on the regular lattice (the limiter sees the upwind slope change sign;
//!   on the jittered one a slope can reach past Δ/2 and keep a percent), and no midpoint state
//!   outside the pair's two own at any pair across it on either (the limiters' bound). Pairs that reach
//!   two spacings across the step keep about half the jump: the slope of the particle next to
//!   the step is smeared over 2h and reaches across it;
//! - water at rest under gravity (p hydrostatic) solves to u* = 0 at every pair under
//!   `PressureJump::Dynamic`, but for the rounding of p (8 ulps of the deepest p, over 2Z), as
//!   without reconstruction;
//! - p*_ij = p*_ji and u*_ij = −u*_ji to the bit, for both limiters, both impedances, full
//!   dissipation and the limiter's, on a random field.

use super::*;
use crate::core::eos::{Eos, EquationOfState};
use crate::core::grid::{NeighbourList, Pair, build_neighbours, sort_by_cell};
use crate::core::kernel::{Kernel, KernelKind};
use crate::core::particles::{Kind, Particles};
use crate::core::rates::{Peer, peers, solve_pair};
use crate::core::riemann::Interface;
use crate::core::riemann::{Dissipation, Impedance};

const DX: f32 = 0.01;
const N: usize = 30;

/// A value in [−1, 1] from two integers (a fixed hash: the same cloud on every run).
fn noise(a: usize, b: usize, salt: u32) -> f32 {
    let mut x = (a as u32).wrapping_mul(0x9E37_79B1) ^ (b as u32).wrapping_mul(0x85EB_CA77) ^ salt;
    x ^= x >> 15;
    x = x.wrapping_mul(0x2C1B_3C6D);
    x ^= x >> 12;
    (x & 0xFFFF) as f32 / 32767.5 - 1.0
}

struct Cloud {
    parts: Particles<2>,
    list: NeighbourList<2>,
    scheme: Scheme<2>,
}

impl Cloud {
    /// The interface state of the pair (i, `pair.j`) as the pair passes solve it.
    fn solve(&self, peers: &[Peer<2>], states: &Reconstructed<2>, i: usize, pair: &Pair<2>) -> Interface {
        let h = self.scheme.kernel.h;
        solve_pair(peers, &self.parts.normal, &self.scheme, states, i, &peers[i], pair, h).0
    }
}

/// A lattice jittered by ±`jitter` dx with p(x), ρ(x), v(x) from `field`, sorted and listed.
fn cloud(
    jitter: f32,
    limiter: Limiter,
    field: impl Fn(Vect<2>) -> (f32, f32, Vect<2>),
    configure: impl FnOnce(&mut Scheme<2>),
) -> Cloud {
    let kernel = Kernel::new(KernelKind::CubicSpline, 2, 1.3 * DX);
    let eos = Eos {
        law: EquationOfState::default(),
        rho0: 1000.0,
        c0: 20.0,
    };
    let mut scheme = Scheme::bare(kernel, eos);
    scheme.riemann.reconstruction = Reconstruction::Linear { limiter };
    scheme.riemann.dissipation = Dissipation::Full;
    configure(&mut scheme);
    let mut parts = Particles::<2>::default();
    for a in 0..N {
        for b in 0..N {
            let x = Vect([
                (a as f32 + 0.5 + jitter * noise(a, b, 1)) * DX,
                (b as f32 + 0.5 + jitter * noise(a, b, 2)) * DX,
            ]);
            let (p, rho, v) = field(x);
            parts.push(Kind::Fluid, x, v, rho, p, 20.0, 0.0, rho * DX * DX);
        }
    }
    let grid = sort_by_cell(&mut parts, kernel.support(), None);
    let mut list = NeighbourList::default();
    build_neighbours(&parts, &grid, &kernel, false, &mut list);
    Cloud {
        parts,
        list,
        scheme,
    }
}

/// Every pair (i, j) with the particles' own and the midpoint states.
fn pair_states(c: &Cloud) -> Vec<(usize, usize, SideState, SideState, SideState, SideState)> {
    let peers = peers(&c.parts);
    let grads = gradients_for(&peers, &c.list, &c.scheme).expect("the scheme reconstructs");
    let Reconstruction::Linear { limiter } = c.scheme.riemann.reconstruction else {
        unreachable!()
    };
    let mut out = Vec::new();
    for i in 0..c.parts.len() {
        for pair in c.list.of(i) {
            let j = pair.j as usize;
            let side = |k: usize| SideState {
                rho: peers[k].rho,
                p: peers[k].p,
                c: peers[k].c,
                u: peers[k].vel.dot(pair.unit),
            };
            let (l, r) = (side(i), side(j));
            let (ml, mr) = midpoint_states(
                limiter, &grads[i], &grads[j], &l, &r, pair.unit, pair.r, 0.0,
            );
            out.push((i, j, l, r, ml, mr));
        }
    }
    out
}

fn interior(c: &Cloud, i: usize) -> bool {
    let lo = 3.0 * c.scheme.kernel.h;
    let hi = N as f32 * DX - lo;
    c.parts.pos[i].0.iter().all(|&x| x > lo && x < hi)
}

#[test]
fn a_linear_field_has_no_jump_at_interior_pairs() {
    for limiter in [Limiter::VanLeer, Limiter::Minmod] {
        let c = cloud(
            0.2,
            limiter,
            |x| {
                let (px, py) = (x.0[0], x.0[1]);
                (
                    2.0e3 + 5.0e4 * px + 3.0e4 * py,
                    1000.0 + 20.0 * px - 10.0 * py,
                    Vect([0.3 + 2.0 * px - py, -0.1 + 0.5 * px + 1.5 * py]),
                )
            },
            |_| {},
        );
        let mut checked = 0;
        for (i, j, l, r, ml, mr) in pair_states(&c) {
            if !(interior(&c, i) && interior(&c, j)) {
                continue;
            }
            checked += 1;
            // 10⁻³ of the first-order jump, plus 4 ulps of the values themselves (ρ ≈ 1000
            // differs by 0.01 between neighbours: its own rounding is 6·10⁻⁵).
            let tol =
                |a: f32, b: f32| 1e-3 * (b - a).abs() + 4.0 * f32::EPSILON * a.abs().max(b.abs());
            assert!(
                (ml.p - mr.p).abs() <= tol(l.p, r.p),
                "{limiter:?} p jump {} of {}",
                ml.p - mr.p,
                r.p - l.p
            );
            assert!(
                (ml.u - mr.u).abs() <= tol(l.u, r.u),
                "{limiter:?} u jump {} of {}",
                ml.u - mr.u,
                r.u - l.u
            );
            assert!(
                (ml.rho - mr.rho).abs() <= tol(l.rho, r.rho),
                "{limiter:?} ρ jump {} of {}",
                ml.rho - mr.rho,
                r.rho - l.rho
            );
        }
        assert!(checked > 1000, "only {checked} interior pairs");
    }
}

#[test]
fn a_step_gives_the_first_order_jump_back() {
    let step = 15.0 * DX;
    for (jitter, limiter) in [
        (0.0, Limiter::VanLeer),
        (0.0, Limiter::Minmod),
        (0.2, Limiter::VanLeer),
        (0.2, Limiter::Minmod),
    ] {
        let c = cloud(
            jitter,
            limiter,
            |x| {
                let right = x.0[0] > step;
                (
                    if right { 1.0e4 } else { 0.0 },
                    1000.0,
                    Vect([if right { -0.5 } else { 0.5 }, 0.0]),
                )
            },
            |_| {},
        );
        let (mut nearest, mut across) = (0, 0);
        for (i, j, l, r, ml, mr) in pair_states(&c) {
            let (xi, xj) = (c.parts.pos[i].0[0], c.parts.pos[j].0[0]);
            if (xi > step) == (xj > step) || !(interior(&c, i) && interior(&c, j)) {
                continue;
            }
            across += 1;
            // No new extrema: both midpoint states lie between the two particles' own.
            for (f, lo, hi) in [
                (ml.p, l.p, r.p),
                (mr.p, l.p, r.p),
                (ml.u, l.u, r.u),
                (mr.u, l.u, r.u),
            ] {
                assert!(
                    f >= lo.min(hi) && f <= lo.max(hi),
                    "{limiter:?}: {f} outside {lo}..{hi}"
                );
            }
            // The pairs of the step's two columns, side by side: the first-order jump itself.
            let side_by_side = (xi - step).abs() < DX
                && (xj - step).abs() < DX
                && (c.parts.pos[i].0[1] - c.parts.pos[j].0[1]).abs() < 0.5 * DX;
            if side_by_side && jitter == 0.0 {
                nearest += 1;
                assert_eq!(
                    (ml.p, mr.p),
                    (l.p, r.p),
                    "{limiter:?}: pressure across the step"
                );
                assert_eq!(
                    (ml.u, mr.u),
                    (l.u, r.u),
                    "{limiter:?}: velocity across the step"
                );
            }
        }
        assert!(
            across > 100 && (jitter > 0.0 || nearest >= 15),
            "{nearest} side-by-side pairs of {across} across the step"
        );
    }
}

#[test]
fn water_at_rest_stays_at_rest() {
    let c = cloud(
        0.2,
        Limiter::VanLeer,
        |x| {
            let depth = N as f32 * DX - x.0[1];
            (1000.0 * 9.81 * depth, 1000.0, Vect::ZERO)
        },
        |s| s.gravity = Vect([0.0, -9.81]),
    );
    let peers = peers(&c.parts);
    let grads = gradients_for(&peers, &c.list, &c.scheme).expect("the scheme reconstructs");
    let states = Reconstructed::new(&grads, &c.scheme);
    // Zero but for the rounding of p itself: 8 ulps of the deepest pressure, over 2Z.
    let p_max = c.parts.pressure.iter().fold(0.0f32, |a, &p| a.max(p));
    let bound = 8.0 * f32::EPSILON * p_max / (2.0 * 1000.0 * 20.0);
    for i in 0..c.parts.len() {
        for pair in c.list.of(i) {
            let star = c.solve(&peers, &states, i, pair);
            assert!(
                star.u_star.abs() <= bound,
                "pair {i}–{}: u* = {} (bound {bound})",
                pair.j,
                star.u_star
            );
        }
    }
}

#[test]
fn the_pair_solution_is_symmetric_to_the_bit() {
    for limiter in [Limiter::VanLeer, Limiter::Minmod] {
        for impedance in [Impedance::Roe, Impedance::MeanDensitySoundSpeed] {
            for dissipation in [Dissipation::Full, Dissipation::LowDissipation { eta: 3.0 }] {
                let c = cloud(
                    0.2,
                    limiter,
                    |x| {
                        let (a, b) = ((x.0[0] * 1e4) as usize, (x.0[1] * 1e4) as usize);
                        (
                            3.0e3 * noise(a, b, 3),
                            1000.0 + 5.0 * noise(a, b, 4),
                            Vect([0.4 * noise(a, b, 5), 0.4 * noise(a, b, 6)]),
                        )
                    },
                    |s| {
                        s.riemann.impedance = impedance;
                        s.riemann.dissipation = dissipation;
                        s.gravity = Vect([0.0, -9.81]);
                    },
                );
                let peers = peers(&c.parts);
                let grads =
                    gradients_for(&peers, &c.list, &c.scheme).expect("the scheme reconstructs");
                let states = Reconstructed::new(&grads, &c.scheme);
                let solve = |i: usize, pair: &Pair<2>| c.solve(&peers, &states, i, pair);
                let mut pairs = 0;
                for i in 0..c.parts.len() {
                    for ij in c.list.of(i) {
                        let j = ij.j as usize;
                        let ji = c
                            .list
                            .of(j)
                            .iter()
                            .find(|q| q.j as usize == i)
                            .expect("pairs are mutual");
                        let (a, b) = (solve(i, ij), solve(j, ji));
                        assert_eq!(
                            a.p_star.to_bits(),
                            b.p_star.to_bits(),
                            "{limiter:?} {impedance:?} {dissipation:?}: p* of {i}–{j}"
                        );
                        assert_eq!(
                            a.u_star.to_bits(),
                            (-b.u_star).to_bits(),
                            "{limiter:?} {impedance:?} {dissipation:?}: u* of {i}–{j}"
                        );
                        pairs += 1;
                    }
                }
                assert!(pairs > 10_000);
            }
        }
    }
}
