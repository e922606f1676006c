//! The momentum and continuity pair loops over cell groups (src/core/grid/groups.rs): eight
//! particles of one cell solved against one neighbour per instruction, the neighbour's state
//! broadcast, the pair geometry recomputed from the positions the lists were built at. Each lane
//! adds its pairs in its list's order and adds an exact zero for the others, so every rate is the
//! list loop's (src/core/rates.rs) bit for bit; tests/simd_paths.rs compares the two.

#![allow(clippy::needless_range_loop)]

use super::grid::{CellGroups, Group, GroupChunk, NeighbourList, lane_hits, lane_positions};
use super::lanes::{F8, LANES, M8, Real, lanes_of};
use super::pair_sides::{Own, Peer, dot, pair_sides, relative_velocity};
use super::reconstruction::Reconstruction;
use super::riemann::Interface;
use super::scheme::Scheme;
use super::vector::{Mat, Vect};
use rayon::prelude::*;

/// Whether a run's pair loops take the lane form: where the wider instruction set runs
/// (src/core/wide.rs), for a fixed smoothing length, one phase, no periodic seam and no
/// reconstruction (the list loops handle those). Fixed for a run.
pub fn lanes_apply<const D: usize>(scheme: &Scheme<D>) -> bool {
    super::wide::wide_path()
        && !scheme.adaptive()
        && scheme.periodic.is_none()
        && scheme.air.is_none()
        && scheme.riemann.reconstruction == Reconstruction::None
}

/// How a run's pair loops run, as `summary.json`'s `pair_loops` says it: the instruction set
/// (src/core/wide.rs), and `+lanes` where they take the lane form.
pub fn pair_loops<const D: usize>(scheme: &Scheme<D>) -> &'static str {
    use super::wide::{Form, form};
    match (form(), lanes_apply(scheme)) {
        (Form::Avx512, true) => "avx512+lanes",
        (Form::Avx2, true) => "avx2+fma+lanes",
        (f, _) => f.name(),
    }
}

/// The lanes' own state.
#[inline(always)]
fn own_lanes<const D: usize>(peers: &[Peer<D>], lanes: &[u32; LANES]) -> Own<F8, D> {
    let at = |l: usize| &peers[lanes[l] as usize];
    Own {
        vel: lanes_of(|k| F8::from_fn(|l| at(l).vel[k])),
        p: F8::from_fn(|l| at(l).p),
        rho: F8::from_fn(|l| at(l).rho),
        c: F8::from_fn(|l| at(l).c),
    }
}

/// One neighbour `j` of a group's lanes: the pair solved in every lane, with the lanes that are
/// pairs of their particle's list (`hit`), the kernel slope −dW/dr, the unit vector and V_j.
struct LanePair<const D: usize> {
    hit: M8,
    star: Interface<F8>,
    rel: [F8; D],
    dw: F8,
    unit: [F8; D],
    vol: f32,
}

/// A group's lanes as its pairs read them: which count, where they are, their own state.
struct GroupLanes<'g, const D: usize> {
    group: &'g Group,
    live: M8,
    pi: [F8; D],
    own: Own<F8, D>,
}

impl<const D: usize> Inputs<'_, D> {
    #[inline(always)]
    fn lanes<'g>(&self, group: &'g Group) -> GroupLanes<'g, D> {
        GroupLanes {
            group,
            live: group.live(),
            pi: lane_positions(&self.groups.pos, &group.lanes),
            own: own_lanes(self.peers, &group.lanes),
        }
    }

    /// The pair of the group's lanes with neighbour `j`, solved in every lane.
    #[inline(always)]
    fn solve(&self, g: &GroupLanes<D>, j: u32) -> LanePair<D> {
        let Inputs {
            groups,
            peers,
            normals,
            scheme,
        } = *self;
        let (d, r2, hit) = lane_hits(
            &g.pi,
            &g.group.lanes,
            g.live,
            j,
            groups.pos[j as usize],
            groups.support2,
        );
        // The list build's geometry: r = √r², −dW/dr, (r_j − r_i)·(1/r).
        let r = r2.sqrt();
        let dw = -scheme.kernel.slope(r);
        let inv = F8::splat(1.0) / r;
        let unit: [F8; D] = lanes_of(|k| d[k] * inv);
        let other = &peers[j as usize];
        let own = &g.own;
        let (left, right, v_j, head) =
            pair_sides(scheme, own, other, || normals[j as usize], r, &unit);
        let riemann = scheme.riemann.for_pair(other.is_wall());
        let h = F8::splat(scheme.kernel.h);
        let star = scheme
            .pair_scheme
            .solve(&riemann, &left, &right, r, h, head);
        let rel = relative_velocity(own, &v_j, &unit, &left, &right, star.u_star);
        LanePair {
            hit,
            star,
            rel,
            dw,
            unit,
            vol: other.vol,
        }
    }

    /// Calls `add` for each neighbour in `near` of the group's lanes, in order.
    #[inline(always)]
    fn for_each_pair(&self, g: &GroupLanes<D>, near: &[u32], mut add: impl FnMut(&LanePair<D>)) {
        // Two neighbours per turn: each pair's chain (square root, division, kernel, solver) is
        // long and the two are independent, so the core overlaps them; the sums still take them
        // in order. A neighbour of no lane adds an exact zero everywhere (a sum from +0 is never
        // −0).
        let mut two = near.chunks_exact(2);
        for js in &mut two {
            let (a, b) = (self.solve(g, js[0]), self.solve(g, js[1]));
            add(&a);
            add(&b);
        }
        for &j in two.remainder() {
            add(&self.solve(g, j));
        }
    }
}

/// A rate computed eight lanes at a time: each group's lanes' values from its neighbours.
/// A trait, not a closure: a closure reached through a reference is compiled out of line, in
/// the baseline instruction set, where the AVX form's operations are calls.
trait LaneRate<const D: usize>: Sync {
    type Out: Copy + Send + Sync;
    fn rate(&self, group: &Group, near: &[u32]) -> [Self::Out; LANES];
}

/// Runs `pass` for every group in parallel, each lane's value into its particle's slot of `out`
/// (zero for boundary particles).
fn run_groups<const D: usize, R: LaneRate<D>>(
    out: &mut [R::Out],
    zero: R::Out,
    groups: &CellGroups<D>,
    pass: &R,
) {
    let parts = groups.split(out);
    groups
        .chunks
        .par_iter()
        .zip(parts)
        .for_each(|(chunk, out)| {
            super::wide::run(
                #[inline(always)]
                || run_chunk(chunk, out, zero, pass),
            )
        });
}

#[inline(always)]
fn run_chunk<const D: usize, R: LaneRate<D>>(
    chunk: &GroupChunk,
    out: &mut [R::Out],
    zero: R::Out,
    pass: &R,
) {
    out.fill(zero);
    for (g, group) in chunk.groups.iter().enumerate() {
        let near = &chunk.near[chunk.start[g] as usize..chunk.start[g + 1] as usize];
        let v = pass.rate(group, near);
        for k in 0..group.len as usize {
            out[group.lanes[k] as usize - chunk.lo] = v[k];
        }
    }
}

/// What both lane passes read.
#[derive(Clone, Copy)]
struct Inputs<'a, const D: usize> {
    groups: &'a CellGroups<D>,
    peers: &'a [Peer<D>],
    normals: &'a [Vect<D>],
    scheme: &'a Scheme<D>,
}

struct Momentum<'a, const D: usize>(Inputs<'a, D>);

impl<const D: usize> LaneRate<D> for Momentum<'_, D> {
    type Out = Vect<D>;
    #[inline(always)]
    fn rate(&self, group: &Group, near: &[u32]) -> [Vect<D>; LANES] {
        let g = self.0.lanes(group);
        let mut force = [F8::splat(0.0); D];
        self.0.for_each_pair(
            &g,
            near,
            #[inline(always)]
            |pair| {
                let s = pair.dw * F8::splat(pair.vol) * pair.star.p_star;
                for k in 0..D {
                    force[k] = force[k] + F8::select(pair.hit, pair.unit[k] * s, F8::splat(0.0));
                }
            },
        );
        let f = F8::splat(-2.0 * self.0.scheme.gradient_scale) / g.own.rho;
        let mut out = [Vect::ZERO; LANES];
        for k in 0..D {
            let v = (force[k] * f).to_array();
            for l in 0..LANES {
                out[l].0[k] = v[l];
            }
        }
        out
    }
}

/// [`super::rates::momentum_rates`] in lanes: dv/dt = −(2·scale/ρ_i) Σ_j V_j p* dw e_ij.
pub(super) fn momentum_lanes<const D: usize>(
    acc: &mut [Vect<D>],
    peers: &[Peer<D>],
    normals: &[Vect<D>],
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
) -> u64 {
    let groups = &list.groups;
    let pass = Momentum(Inputs {
        groups,
        peers,
        normals,
        scheme,
    });
    run_groups(acc, Vect::ZERO, groups, &pass);
    list.pair_count() as u64
}

struct Continuity<'a, const D: usize> {
    inputs: Inputs<'a, D>,
    correction: &'a [Mat<D>],
}

impl<const D: usize> LaneRate<D> for Continuity<'_, D> {
    type Out = f32;
    #[inline(always)]
    fn rate(&self, group: &Group, near: &[u32]) -> [f32; LANES] {
        let g = self.inputs.lanes(group);
        let at = |l: usize| &self.correction[group.lanes[l] as usize].0;
        let mut b = [[F8::splat(0.0); D]; D];
        for a in 0..D {
            for c in 0..D {
                b[a][c] = F8::from_fn(|l| at(l)[a][c]);
            }
        }
        let mut div = F8::splat(0.0);
        self.inputs.for_each_pair(
            &g,
            near,
            #[inline(always)]
            |pair| {
                // B_i e, row by row from zero ([`Mat::mul_vec`]'s operations).
                let be: [F8; D] = lanes_of(|a| dot(&b[a], &pair.unit));
                let term = F8::splat(pair.vol) * pair.dw * dot(&pair.rel, &be);
                div = div + F8::select(pair.hit, term, F8::splat(0.0));
            },
        );
        (F8::splat(2.0) * g.own.rho * div).to_array()
    }
}

/// [`super::rates::continuity_rates`] in lanes: dρ/dt = 2ρ_i Σ_j V_j dw (v_i − v*)·(B_i e_ij).
pub(super) fn continuity_lanes<const D: usize>(
    drho: &mut [f32],
    correction: &[Mat<D>],
    peers: &[Peer<D>],
    normals: &[Vect<D>],
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
) -> u64 {
    let groups = &list.groups;
    let pass = Continuity {
        inputs: Inputs {
            groups,
            peers,
            normals,
            scheme,
        },
        correction,
    };
    run_groups(drho, 0.0, groups, &pass);
    list.pair_count() as u64
}

#[cfg(test)]
mod tests;
