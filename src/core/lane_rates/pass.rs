//! What every lane pass shares (the Riemann passes here, viscosity, the kernel correction and
//! density reinitialisation): a group's lanes and a turn's neighbours as the lanes see them, the
//! loop over a group's turns (two pairs in flight, or two neighbours a turn), and a pass run over
//! all groups in parallel in the instruction-set form its vector needs.

#![allow(clippy::needless_range_loop)]

use crate::core::grid::{
    CellGroups, Group, GroupChunk, Near, lane_geometry, lane_offsets_to, lane_positions,
};
use crate::core::kernel::Kernel;
#[cfg(target_arch = "x86_64")]
use crate::core::lanes::F16;
use crate::core::lanes::{F8, LANES, Turn, lanes_of};
use crate::core::vector::Vect;
use rayon::prelude::*;

/// A group's lanes and where they are (the positions the groups were built at), in every
/// neighbour's copy of the lanes.
pub(crate) struct GroupAt<'g, V: Turn, const D: usize> {
    pub(crate) group: &'g Group,
    pub(crate) pi: [V; D],
}

/// A turn's neighbours as a group's lanes see them: the lanes whose lists hold each pair
/// (`hit`) and the list build's geometry in every lane (r, −dW/dr, e; any value in the other
/// lanes).
pub(crate) struct LaneNeighbour<V: Turn, const D: usize> {
    /// The (first) neighbour.
    pub(crate) j: u32,
    pub(crate) hit: V::Mask,
    pub(crate) r: V,
    pub(crate) dw: V,
    pub(crate) unit: [V; D],
}

impl<'g, V: Turn, const D: usize> GroupAt<'g, V, D> {
    #[inline(always)]
    pub(crate) fn new(groups: &CellGroups<D>, group: &'g Group) -> Self {
        let pi = lane_positions(&groups.pos, &group.lanes);
        GroupAt {
            group,
            pi: lanes_of(
                #[inline(always)]
                |k| V::own(pi[k]),
            ),
        }
    }

    /// Neighbours `a` and `b` (each an index and the lanes, bit k for lane k, whose lists hold
    /// it; `b` ignored by an [`F8`] turn), as the lanes see them.
    #[inline(always)]
    pub(crate) fn neighbours(
        &self,
        groups: &CellGroups<D>,
        kernel: &Kernel,
        a: (u32, u8),
        b: (u32, u8),
    ) -> LaneNeighbour<V, D> {
        let (pa, pb) = (groups.pos[a.0 as usize], groups.pos[b.0 as usize]);
        let (d, r2) = lane_offsets_to(
            &self.pi,
            &lanes_of(
                #[inline(always)]
                |k| V::of_two(pa[k], pb[k]),
            ),
        );
        let (r, dw, unit) = lane_geometry(kernel, &d, r2);
        let hit = V::hits(a.1, b.1);
        LaneNeighbour {
            j: a.0,
            hit,
            r,
            dw,
            unit,
        }
    }

    /// The lanes' values of a per-particle array.
    #[inline(always)]
    pub(crate) fn load(&self, of: impl Fn(usize) -> f32) -> F8 {
        F8::from_fn(
            #[inline(always)]
            |l| of(self.group.lanes[l] as usize),
        )
    }
}

/// `add(pair(j))` for each `j` of `near`, in order, the pairs computed two per turn: each
/// pair's chain (square root, division, kernel, solver) is long and the two are independent,
/// so the core overlaps them. A neighbour of no lane adds an exact zero everywhere (a sum from
/// +0 is never −0), so every lane's sum is its list's.
#[inline(always)]
fn two_per_turn<P>(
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

/// `add(finish(a, b, geometry(a, b)))` for each turn of a group's lanes with the neighbours in
/// `near`, in order: with [`F8`] one neighbour a turn (`b` is `a` hitting no lane), two turns in
/// flight ([`two_per_turn`]); with `F16` two neighbours a turn where the next one is of the same
/// kind (`same_kind`: the same branch of the pair formula for both), else one alone, its second
/// copy of the lanes hitting nothing. A turn is taken in two parts, its pair geometry and the
/// rest, and the next turn's geometry is begun before this one is finished: its square root and
/// division then overlap this turn's formula instead of waiting behind it.
#[inline(always)]
pub(crate) fn turns<V: Turn, G, P>(
    near: Near,
    same_kind: impl Fn(u32, u32) -> bool,
    mut geometry: impl FnMut((u32, u8), (u32, u8)) -> G,
    mut finish: impl FnMut((u32, u8), (u32, u8), G) -> P,
    mut add: impl FnMut(&P),
) {
    if V::NEIGHBOURS == 1 {
        return two_per_turn(
            near,
            #[inline(always)]
            |j, hits| {
                let (a, b) = ((j, hits), (j, 0));
                let g = geometry(a, b);
                finish(a, b, g)
            },
            add,
        );
    }
    // One turn in flight beside the next one's geometry: two whole turns (as the one-neighbour
    // form keeps two pairs) ran at 0.86× in 2D and 0.77× in 3D (docs/performance.md), their
    // state no longer in registers.
    let n = near.js.len();
    if n == 0 {
        return;
    }
    let mut k = 0;
    let (mut a, mut b) = next_turn(near, &same_kind, &mut k);
    let mut g = geometry(a, b);
    while k < n {
        let (a2, b2) = next_turn(near, &same_kind, &mut k);
        let g2 = geometry(a2, b2);
        add(&finish(a, b, g));
        (a, b, g) = (a2, b2, g2);
    }
    add(&finish(a, b, g));
}

/// The neighbours of the turn at `near`'s entry `k` (the second hitting no lane where the next
/// entry is of another kind), and `k` past them.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn next_turn(
    near: Near,
    same_kind: &impl Fn(u32, u32) -> bool,
    k: &mut usize,
) -> ((u32, u8), (u32, u8)) {
    let n = near.js.len();
    let (js, hits) = (near.js, &near.hits[..n]);
    let a = (js[*k], hits[*k]);
    if *k + 1 < n && same_kind(js[*k], js[*k + 1]) {
        *k += 2;
        (a, (js[*k - 1], hits[*k - 1]))
    } else {
        *k += 1;
        (a, (a.0, 0))
    }
}

/// A rate computed eight lanes at a time: each group's lanes' values from its neighbours, in
/// turns of `V` (one neighbour a turn, or two). A trait, not a closure: a closure reached
/// through a reference is compiled out of line, in the baseline instruction set, where the AVX
/// form's operations are calls.
pub(crate) trait LaneRate<const D: usize>: Sync {
    type Out: Copy + Send + Sync;
    fn rate<V: Turn>(&self, group: &Group, near: Near) -> [Self::Out; LANES];
}

/// Runs `pass` for every group in parallel, in the instruction-set form of `V` (a pass whose
/// turns are `V`'s), each lane's value into its particle's slot of `out`; the other particles'
/// (boundary particles) get `rest`, or keep their value if `None`.
fn run_groups_in<V: Turn, const D: usize, R: LaneRate<D>>(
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
            V::run(
                #[inline(always)]
                || run_chunk::<V, D, R>(chunk, out, rest, pass),
            )
        });
}

#[inline(always)]
fn run_chunk<V: Turn, const D: usize, R: LaneRate<D>>(
    chunk: &GroupChunk,
    out: &mut [R::Out],
    rest: Option<R::Out>,
    pass: &R,
) {
    if let Some(v) = rest {
        out.fill(v);
    }
    for (g, group) in chunk.groups.iter().enumerate() {
        let v = pass.rate::<V>(group, chunk.near_of(g));
        for k in 0..group.len as usize {
            out[group.lanes[k] as usize - chunk.lo] = v[k];
        }
    }
}

/// Whether the lane passes take two neighbours a turn: where the AVX-512 form runs (and, in
/// the lane passes' tests, unless a test asks for the one-neighbour turns).
fn two_neighbour_turns() -> bool {
    let on = crate::core::wide::form() == crate::core::wide::Form::Avx512;
    #[cfg(test)]
    let on = on && !super::tests::ONE_NEIGHBOUR_TURNS.with(|c| c.get());
    on
}

/// Runs `pass` over every group ([`run_groups_in`]) in the widest turn: two neighbours a turn
/// (`F16`) where src/core/wide.rs runs the AVX-512 form, one (`F8`) elsewhere; the same
/// operations either way, so the same bits.
pub(crate) fn run_widest<const D: usize, R: LaneRate<D>>(
    out: &mut [R::Out],
    rest: Option<R::Out>,
    groups: &CellGroups<D>,
    pass: &R,
) {
    #[cfg(target_arch = "x86_64")]
    if two_neighbour_turns() {
        return run_groups_in::<F16, D, R>(out, rest, groups, pass);
    }
    run_groups_in::<F8, D, R>(out, rest, groups, pass)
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
