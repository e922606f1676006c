//! The momentum and continuity pair loops over cell groups (src/core/grid/groups.rs): eight
//! particles of one cell solved against one neighbour per instruction, the neighbour's state
//! broadcast, the pair geometry recomputed from the positions the lists were built at. Each lane
//! adds its pairs in its list's order and adds an exact zero for the others, so every rate is the
//! list loop's (src/core/rates.rs) bit for bit; tests/simd_paths.rs compares the two.

#![allow(clippy::needless_range_loop)]

use super::grid::{
    CellGroups, Group, GroupChunk, Near, NeighbourList, lane_geometry, lane_offsets,
    lane_positions,
};
use super::kernel::Kernel;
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

/// Whether a run keeps the neighbour lists' pair records: wherever the lanes do not apply, and
/// where they do only if an effect without a lane form reads them (`Scheme::pair_records`).
pub fn lists_stored<const D: usize>(scheme: &Scheme<D>) -> bool {
    !lanes_apply(scheme) || scheme.pair_records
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

/// A group's lanes and where they are (the positions the groups were built at).
pub(crate) struct GroupAt<'g, const D: usize> {
    pub(crate) group: &'g Group,
    pub(crate) pi: [F8; D],
}

/// A neighbour `j` as a group's lanes see it: the lanes whose lists hold the pair (`hit`) and
/// the list build's geometry in every lane (r, −dW/dr, e; any value in the other lanes).
pub(crate) struct LaneNeighbour<const D: usize> {
    pub(crate) j: u32,
    pub(crate) hit: M8,
    pub(crate) r: F8,
    pub(crate) dw: F8,
    pub(crate) unit: [F8; D],
}

impl<'g, const D: usize> GroupAt<'g, D> {
    #[inline(always)]
    pub(crate) fn new(groups: &CellGroups<D>, group: &'g Group) -> Self {
        GroupAt {
            group,
            pi: lane_positions(&groups.pos, &group.lanes),
        }
    }

    /// Neighbour `j`, a pair of the lanes `hits` (bit k: lane k), as the lanes see it.
    #[inline(always)]
    pub(crate) fn neighbour(
        &self,
        groups: &CellGroups<D>,
        kernel: &Kernel,
        j: u32,
        hits: u8,
    ) -> LaneNeighbour<D> {
        let (d, r2) = lane_offsets(&self.pi, groups.pos[j as usize]);
        let (r, dw, unit) = lane_geometry(kernel, &d, r2);
        let hit = M8::from_bits(hits);
        LaneNeighbour { j, hit, r, dw, unit }
    }

    /// The lanes' values of a per-particle array.
    #[inline(always)]
    pub(crate) fn load(&self, of: impl Fn(usize) -> f32) -> F8 {
        F8::from_fn(|l| of(self.group.lanes[l] as usize))
    }
}

/// `add(pair(j))` for each `j` of `near`, in order, the pairs computed two per turn: each
/// pair's chain (square root, division, kernel, solver) is long and the two are independent,
/// so the core overlaps them. A neighbour of no lane adds an exact zero everywhere (a sum from
/// +0 is never −0), so every lane's sum is its list's.
#[inline(always)]
pub(crate) fn two_per_turn<P>(
    near: Near,
    mut pair: impl FnMut(u32, u8) -> P,
    mut add: impl FnMut(&P),
) {
    let n = near.js.len();
    let (js, hits) = (near.js, &near.hits[..n]);
    let mut k = 0;
    while k + 1 < n {
        let (a, b) = (pair(js[k], hits[k]), pair(js[k + 1], hits[k + 1]));
        add(&a);
        add(&b);
        k += 2;
    }
    if k < n {
        add(&pair(js[k], hits[k]));
    }
}

/// One neighbour of a group's lanes with the pair solved in every lane: its geometry, the
/// interface state, v_i − v* and V_j.
struct LanePair<const D: usize> {
    at: LaneNeighbour<D>,
    star: Interface<F8>,
    rel: [F8; D],
    vol: f32,
}

/// A group's lanes as the Riemann pairs read them: where they are, their own state.
struct GroupLanes<'g, const D: usize> {
    at: GroupAt<'g, D>,
    own: Own<F8, D>,
}

impl<const D: usize> Inputs<'_, D> {
    #[inline(always)]
    fn lanes<'g>(&self, group: &'g Group) -> GroupLanes<'g, D> {
        GroupLanes {
            at: GroupAt::new(self.groups, group),
            own: own_lanes(self.peers, &group.lanes),
        }
    }

    /// The pair of the group's lanes with neighbour `j`, solved in every lane.
    #[inline(always)]
    fn solve(&self, g: &GroupLanes<D>, j: u32, hits: u8) -> LanePair<D> {
        let Inputs {
            groups,
            peers,
            normals,
            scheme,
        } = *self;
        let at = g.at.neighbour(groups, &scheme.kernel, j, hits);
        let other = &peers[j as usize];
        let own = &g.own;
        let (left, right, v_j, head) =
            pair_sides(scheme, own, other, || normals[j as usize], at.r, &at.unit);
        let riemann = scheme.riemann.for_pair(other.is_wall());
        let h = F8::splat(scheme.kernel.h);
        let star = scheme
            .pair_scheme
            .solve(&riemann, &left, &right, at.r, h, head);
        let rel = relative_velocity(own, &v_j, &at.unit, &left, &right, star.u_star);
        LanePair {
            at,
            star,
            rel,
            vol: other.vol,
        }
    }

    /// Calls `add` for each neighbour in `near` of the group's lanes, in order.
    #[inline(always)]
    fn for_each_pair(&self, g: &GroupLanes<D>, near: Near, add: impl FnMut(&LanePair<D>)) {
        two_per_turn(
            near,
            #[inline(always)]
            |j, hits| self.solve(g, j, hits),
            add,
        );
    }
}

/// A rate computed eight lanes at a time: each group's lanes' values from its neighbours.
/// A trait, not a closure: a closure reached through a reference is compiled out of line, in
/// the baseline instruction set, where the AVX form's operations are calls.
pub(crate) trait LaneRate<const D: usize>: Sync {
    type Out: Copy + Send + Sync;
    fn rate(&self, group: &Group, near: Near) -> [Self::Out; LANES];
}

/// Runs `pass` for every group in parallel, each lane's value into its particle's slot of `out`;
/// the other particles' (boundary particles) get `rest`, or keep their value if `None`.
pub(crate) fn run_groups<const D: usize, R: LaneRate<D>>(
    out: &mut [R::Out],
    rest: Option<R::Out>,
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
                || run_chunk(chunk, out, rest, pass),
            )
        });
}

#[inline(always)]
fn run_chunk<const D: usize, R: LaneRate<D>>(
    chunk: &GroupChunk,
    out: &mut [R::Out],
    rest: Option<R::Out>,
    pass: &R,
) {
    if let Some(v) = rest {
        out.fill(v);
    }
    for (g, group) in chunk.groups.iter().enumerate() {
        let v = pass.rate(group, chunk.near_of(g));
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
    fn rate(&self, group: &Group, near: Near) -> [Vect<D>; LANES] {
        let g = self.0.lanes(group);
        let mut force = [F8::splat(0.0); D];
        self.0.for_each_pair(
            &g,
            near,
            #[inline(always)]
            |pair| {
                let s = pair.at.dw * F8::splat(pair.vol) * pair.star.p_star;
                for k in 0..D {
                    force[k] =
                        force[k] + F8::select(pair.at.hit, pair.at.unit[k] * s, F8::splat(0.0));
                }
            },
        );
        let f = F8::splat(-2.0 * self.0.scheme.gradient_scale) / g.own.rho;
        scaled_vects(&force, f)
    }
}

/// Each lane's vector `v·f`, the lanes taken apart into one `Vect` per particle.
#[inline(always)]
pub(crate) fn scaled_vects<const D: usize>(v: &[F8; D], f: F8) -> [Vect<D>; LANES] {
    let mut out = [Vect::ZERO; LANES];
    for k in 0..D {
        let c = (v[k] * f).to_array();
        for l in 0..LANES {
            out[l].0[k] = c[l];
        }
    }
    out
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
    run_groups(acc, Some(Vect::ZERO), groups, &pass);
    list.pair_count() as u64
}

struct Continuity<'a, const D: usize> {
    inputs: Inputs<'a, D>,
    correction: &'a [Mat<D>],
}

impl<const D: usize> LaneRate<D> for Continuity<'_, D> {
    type Out = f32;
    #[inline(always)]
    fn rate(&self, group: &Group, near: Near) -> [f32; LANES] {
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
                let be: [F8; D] = lanes_of(|a| dot(&b[a], &pair.at.unit));
                let term = F8::splat(pair.vol) * pair.at.dw * dot(&pair.rel, &be);
                div = div + F8::select(pair.at.hit, term, F8::splat(0.0));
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
    run_groups(drho, Some(0.0), groups, &pass);
    list.pair_count() as u64
}

#[cfg(test)]
mod tests;
