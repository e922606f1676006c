//! The momentum and continuity pair loops over cell groups (src/core/grid/groups.rs): eight
//! particles of one cell solved against one neighbour per instruction, or with AVX-512 against
//! two (src/core/lanes/x86_512.rs), the neighbours' state broadcast, the pair geometry
//! recomputed from the positions the lists were built at. Each lane adds its pairs in its list's
//! order and adds an exact zero for the others, so every rate is the list loop's
//! (src/core/rates.rs) bit for bit; tests/simd_paths.rs compares the two.

#![allow(clippy::needless_range_loop)]

mod pass;
mod pins;

pub(crate) use pass::{GroupAt, LaneNeighbour, LaneRate, run_widest, scaled_vects, turns};
use super::grid::{CellGroups, Group, Near, NeighbourList};
use pins::{Pins, PinnedRun, with_pins};
use std::marker::PhantomData;
use super::lanes::{F8, LANES, Real, Turn, lanes_of};
use super::pair_sides::{Other, Own, Peer, dot, pair_sides, relative_velocity};
use super::reconstruction::Reconstruction;
use super::riemann::Interface;
use super::scheme::Scheme;
use super::vector::{Mat, Vect};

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

/// The lanes' own state, in every neighbour's copy of the lanes.
#[inline(always)]
fn own_lanes<V: Turn, const D: usize>(peers: &[Peer<D>], lanes: &[u32; LANES]) -> Own<V, D> {
    // No closure holding the lookup: one left out of line runs in the baseline instruction set.
    let at: [&Peer<D>; LANES] = std::array::from_fn(
        #[inline(always)]
        |l| &peers[lanes[l] as usize],
    );
    Own {
        vel: lanes_of(
            #[inline(always)]
            |k| V::own(F8::from_fn(#[inline(always)] |l| at[l].vel[k])),
        ),
        p: V::own(F8::from_fn(#[inline(always)] |l| at[l].p)),
        rho: V::own(F8::from_fn(#[inline(always)] |l| at[l].rho)),
        c: V::own(F8::from_fn(#[inline(always)] |l| at[l].c)),
    }
}
/// One turn of a group's lanes with its neighbours, the pairs solved in every lane: their
/// geometry, the interface states, v_i − v* and V_j.
struct LanePair<V: Turn, const D: usize> {
    at: LaneNeighbour<V, D>,
    star: Interface<V>,
    rel: [V; D],
    vol: V,
}

/// A group's lanes as the Riemann pairs read them: where they are, their own state (and ρ_i
/// once, for the sums' last factor).
struct GroupLanes<'g, V: Turn, const D: usize> {
    at: GroupAt<'g, V, D>,
    own: Own<V, D>,
    rho: F8,
}

impl<const D: usize, P: Pins> Inputs<'_, D, P> {
    #[inline(always)]
    fn lanes<'g, V: Turn>(&self, group: &'g Group) -> GroupLanes<'g, V, D> {
        GroupLanes {
            at: GroupAt::new(self.groups, group),
            own: own_lanes(self.peers, &group.lanes),
            rho: F8::from_fn(#[inline(always)] |l| self.peers[group.lanes[l] as usize].rho),
        }
    }

    /// Whether neighbours `a` and `b` can share a turn of two: the same branch of the pair
    /// problem for both (two fluid particles, or two of one solid's boundary particles whose
    /// normals are both zero or both not).
    #[inline(always)]
    fn same_kind(&self, a: u32, b: u32) -> bool {
        let (pa, pb) = (&self.peers[a as usize], &self.peers[b as usize]);
        match (pa.is_wall(), pb.is_wall()) {
            (false, false) => true,
            (true, true) => {
                let zero = |j: u32| self.normals[j as usize] == Vect::ZERO;
                pa.owner == pb.owner && zero(a) == zero(b)
            }
            _ => false,
        }
    }

    /// The pairs of the group's lanes with neighbours `a` and `b` (`b` ignored by an [`F8`]
    /// turn; of [`Self::same_kind`] as `a`), solved in every lane.
    #[inline(always)]
    fn solve<V: Turn>(
        &self,
        g: &GroupLanes<V, D>,
        a: (u32, u8),
        b: (u32, u8),
        at: LaneNeighbour<V, D>,
    ) -> LanePair<V, D> {
        let Inputs {
            peers,
            normals,
            scheme,
            ..
        } = *self;
        let (pa, pb) = (&peers[a.0 as usize], &peers[b.0 as usize]);
        // No closures here: one left out of line runs in the baseline instruction set.
        let wall = if pa.is_wall() {
            let (na, nb) = (normals[a.0 as usize], normals[b.0 as usize]);
            let normal = if na != Vect::ZERO {
                Some(lanes_of(#[inline(always)] |d| V::of_two(na[d], nb[d])))
            } else {
                None
            };
            Some((pa.owner, normal))
        } else {
            None
        };
        let other = Other {
            vel: lanes_of(#[inline(always)] |d| V::of_two(pa.vel[d], pb.vel[d])),
            p: V::of_two(pa.p, pb.p),
            rho: V::of_two(pa.rho, pb.rho),
            c: V::of_two(pa.c, pb.c),
            wall,
        };
        let own = &g.own;
        let (left, right, v_j, head) = pair_sides(scheme, own, &other, at.r, &at.unit);
        let riemann = P::riemann(&scheme.riemann, pa.is_wall());
        let h = V::splat(scheme.kernel.h);
        let star = P::pair_scheme(&scheme.pair_scheme).solve(&riemann, &left, &right, at.r, h, head);
        let rel = relative_velocity(own, &v_j, &at.unit, &left, &right, star.u_star);
        LanePair {
            at,
            star,
            rel,
            vol: V::of_two(pa.vol, pb.vol),
        }
    }

    /// Calls `add` for each turn of the group's lanes with the neighbours in `near`, in order
    /// ([`turns`]).
    #[inline(always)]
    fn for_each_pair<V: Turn>(
        &self,
        g: &GroupLanes<V, D>,
        near: Near,
        add: impl FnMut(&LanePair<V, D>),
    ) {
        // The run's kernel with its kind a constant where pinned.
        let kernel = P::kernel::<D>(&self.scheme.kernel);
        turns::<V, _, _>(
            near,
            #[inline(always)]
            |a, b| self.same_kind(a, b),
            #[inline(always)]
            |a, b| g.at.neighbours(self.groups, &kernel, a, b),
            #[inline(always)]
            |a, b, at| self.solve(g, a, b, at),
            add,
        )
    }
}
/// What both lane passes read, and how they read the run's options (`P`).
struct Inputs<'a, const D: usize, P> {
    groups: &'a CellGroups<D>,
    peers: &'a [Peer<D>],
    normals: &'a [Vect<D>],
    scheme: &'a Scheme<D>,
    pins: PhantomData<fn() -> P>,
}

impl<const D: usize, P> Clone for Inputs<'_, D, P> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<const D: usize, P> Copy for Inputs<'_, D, P> {}

impl<'a, const D: usize> Inputs<'a, D, ()> {
    /// The inputs read with the pins `P`.
    fn pinned<P: Pins>(self) -> Inputs<'a, D, P> {
        let Inputs {
            groups,
            peers,
            normals,
            scheme,
            ..
        } = self;
        Inputs {
            groups,
            peers,
            normals,
            scheme,
            pins: PhantomData,
        }
    }
}

struct Momentum<'a, const D: usize, P>(Inputs<'a, D, P>);

impl<const D: usize, P: Pins> LaneRate<D> for Momentum<'_, D, P> {
    type Out = Vect<D>;
    #[inline(always)]
    fn rate<V: Turn>(&self, group: &Group, near: Near) -> [Vect<D>; LANES] {
        let g = self.0.lanes::<V>(group);
        let mut force = [F8::splat(0.0); D];
        self.0.for_each_pair(
            &g,
            near,
            #[inline(always)]
            |pair| {
                let s = pair.at.dw * pair.vol * pair.star.p_star;
                for k in 0..D {
                    let term = V::select(pair.at.hit, pair.at.unit[k] * s, V::splat(0.0));
                    force[k] = V::add_in_order(force[k], term);
                }
            },
        );
        let f = F8::splat(-2.0 * self.0.scheme.gradient_scale) / g.rho;
        scaled_vects(&force, f)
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
    let inputs = Inputs {
        groups,
        peers,
        normals,
        scheme,
        pins: PhantomData,
    };
    with_pins(scheme, MomentumRun { acc, inputs });
    list.pair_count() as u64
}

/// The momentum pass, to run with the pins of the run's options.
struct MomentumRun<'a, 'o, const D: usize> {
    acc: &'o mut [Vect<D>],
    inputs: Inputs<'a, D, ()>,
}

impl<const D: usize> PinnedRun for MomentumRun<'_, '_, D> {
    type Out = ();
    fn run<P: Pins>(self) {
        let pass = Momentum(self.inputs.pinned::<P>());
        run_widest(self.acc, Some(Vect::ZERO), self.inputs.groups, &pass);
    }
}

struct Continuity<'a, const D: usize, P> {
    inputs: Inputs<'a, D, P>,
    correction: &'a [Mat<D>],
}

impl<const D: usize, P: Pins> LaneRate<D> for Continuity<'_, D, P> {
    type Out = f32;
    #[inline(always)]
    fn rate<V: Turn>(&self, group: &Group, near: Near) -> [f32; LANES] {
        let g = self.inputs.lanes::<V>(group);
        let at: [&[[f32; D]; D]; LANES] = std::array::from_fn(
            #[inline(always)]
            |l| &self.correction[group.lanes[l] as usize].0,
        );
        let mut b = [[V::splat(0.0); D]; D];
        for a in 0..D {
            for c in 0..D {
                b[a][c] = V::own(F8::from_fn(#[inline(always)] |l| at[l][a][c]));
            }
        }
        let mut div = F8::splat(0.0);
        self.inputs.for_each_pair(
            &g,
            near,
            #[inline(always)]
            |pair| {
                // B_i e, row by row from zero ([`Mat::mul_vec`]'s operations).
                let be: [V; D] = lanes_of(#[inline(always)] |a| dot(&b[a], &pair.at.unit));
                let term = pair.vol * pair.at.dw * dot(&pair.rel, &be);
                div = V::add_in_order(div, V::select(pair.at.hit, term, V::splat(0.0)));
            },
        );
        (F8::splat(2.0) * g.rho * div).to_array()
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
    let inputs = Inputs {
        groups,
        peers,
        normals,
        scheme,
        pins: PhantomData,
    };
    with_pins(scheme, ContinuityRun { drho, correction, inputs });
    list.pair_count() as u64
}

/// The continuity pass, to run with the pins of the run's options.
struct ContinuityRun<'a, 'o, const D: usize> {
    drho: &'o mut [f32],
    correction: &'a [Mat<D>],
    inputs: Inputs<'a, D, ()>,
}

impl<const D: usize> PinnedRun for ContinuityRun<'_, '_, D> {
    type Out = ();
    fn run<P: Pins>(self) {
        let pass = Continuity {
            inputs: self.inputs.pinned::<P>(),
            correction: self.correction,
        };
        run_widest(self.drho, Some(0.0), self.inputs.groups, &pass);
    }
}

#[cfg(test)]
mod tests;