//! Contract: the lane form changes nothing but speed, with one neighbour a turn (`F8`) and, where
//! this CPU has AVX-512, two (`F16`; the one-neighbour turns then run in the AVX2 form, as on
//! a CPU without AVX-512). On a jittered 2D and 3D cloud beside two
//! walls (one moving, one accelerating; normals set and zero), with halo-like unlisted particles
//! and particles moved off their bins after the sort, (1) the lists built with the groups equal
//! `build_neighbours_except`'s pair for pair, bit for bit (j, r, −dW/dr, e), and (2) the lane
//! momentum and continuity rates equal the list loops' bit for bit, for every impedance,
//! dissipation, wall state, pressure jump, per-wall dissipation, the classic scheme, both
//! kernels and a lattice-normalised gradient, with random kernel corrections; (3) a build of
//! groups alone keeps no records, the same groups and the lists' pair count, and its lane rates
//! are the same; (4) viscosity (random eddy viscosities), the kernel correction and density
//! reinitialisation from groups alone equal the list loops', in both turns. Bitwise, not a
//! tolerance: every lane operation is the scalar one (src/core/lanes/). Where this CPU has no
//! AVX2 the lane form does not run and the test says so.
//! Broken once each (2026-12-24): the lane continuity's B·e taken with B transposed → (2) fails
//! at dρ/dt in 2D and 3D; the lane build's e as d/r (one division) instead of d·(1/r) → (1)
//! fails at e. (A build testing r² ≤ support² passes: no jittered pair sits exactly at 2h.)
//! The option sets run the lane passes through their pinned forms (src/core/lane_rates/pins.rs)
//! or the run-time one; broken once (2026-12-25): the limiter's runs given the
//! full-dissipation form → (2) fails in 2D and 3D; the seed's form given the impedance ρ̄c̄
//! instead of Roe's → (2) fails at dv/dt for Roe, full dissipation and the total jump.

use super::*;
use crate::core::eos::{Eos, EquationOfState};
use crate::core::grid::{CellGrid, build_lists_and_groups, build_neighbours_except, sort_by_cell};
use crate::core::kernel::{Kernel, KernelKind};
use crate::core::particles::{Kind, Particles};
use crate::core::correction::update_correction;
use crate::core::rates::{continuity_rates, momentum_rates};
use crate::core::summation::reinitialise_density;
use crate::core::viscosity::viscous_acceleration;
use crate::core::riemann::{
    Dissipation, Impedance, PairScheme, PressureJump, RiemannOptions, WallPressure,
};
use crate::core::scheme::SolidMotion;

const DX: f32 = 0.01;

thread_local! {
    /// Set: the lane passes take one neighbour a turn even where AVX-512 runs.
    pub(super) static ONE_NEIGHBOUR_TURNS: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// A small deterministic generator (the cloud must be the same on every machine).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32) / (1u64 << 24) as f32
    }
    fn around(&mut self, x: f32, spread: f32) -> f32 {
        x + spread * (2.0 * self.next() - 1.0)
    }
}

/// Fluid on a jittered lattice above a floor (solid 0, at rest) and beside a wall at x = 0
/// (solid 1, moving and accelerating), each two layers deep.
fn cloud<const D: usize>(n: usize) -> Particles<D> {
    let mut rng = Lcg(0x5eed + D as u64);
    let mut p = Particles::<D>::default();
    let mut cell = [0usize; D];
    let total = (n + 2).pow(D as u32);
    for c in 0..total {
        let mut k = c;
        for d in cell.iter_mut() {
            *d = k % (n + 2);
            k /= n + 2;
        }
        let x: [f32; D] = std::array::from_fn(|d| (cell[d] as f32 - 1.5) * DX);
        let floor = cell[D - 1] < 2;
        let side = cell[0] < 2;
        let (kind, normal) = if floor {
            (
                Kind::Boundary(0),
                std::array::from_fn(|d| if d == D - 1 { 1.0 } else { 0.0 }),
            )
        } else if side {
            // The side wall's first layer has no normal (mirrored as a point, v_w = 2u_w − v_i).
            let n0 = if cell[0] == 1 { 0.0 } else { 1.0 };
            (
                Kind::Boundary(1),
                std::array::from_fn(|d| if d == 0 { n0 } else { 0.0 }),
            )
        } else {
            (Kind::Fluid, [0.0; D])
        };
        let jitter = if kind.is_fluid() { 0.2 * DX } else { 0.0 };
        let pos = Vect(std::array::from_fn(|d| rng.around(x[d], jitter)));
        let vel = Vect(std::array::from_fn(|_| rng.around(0.0, 0.8)));
        let rho = rng.around(1000.0, 8.0);
        let pressure = rng.around(300.0, 900.0);
        let c_s = rng.around(30.0, 1.0);
        p.push(
            kind,
            pos,
            vel,
            rho,
            pressure,
            c_s,
            0.0,
            1000.0 * DX.powi(D as i32),
        );
        let i = p.len() - 1;
        p.normal[i] = Vect(normal);
        p.eddy_viscosity[i] = rng.around(2e-5, 2e-5);
        p.correction[i] = Mat(std::array::from_fn(|a| {
            std::array::from_fn(|b| if a == b { 1.0 } else { 0.0 } + rng.around(0.0, 0.05))
        }));
    }
    p
}

fn schemes<const D: usize>() -> Vec<(String, Scheme<D>)> {
    let eos = Eos {
        law: EquationOfState::Linear,
        rho0: 1000.0,
        c0: 30.0,
    };
    let mut out = vec![];
    for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
        let kernel = Kernel::new(kind, D, 1.3 * DX);
        let mut base = Scheme::bare(kernel, eos);
        base.gravity = Vect(std::array::from_fn(
            |d| if d == D - 1 { -9.81 } else { 0.0 },
        ));
        base.solids = vec![
            SolidMotion::default(),
            SolidMotion {
                velocity: Vect::splat(0.3),
                acceleration: Vect(std::array::from_fn(|d| if d == 0 { 2.0 } else { 0.0 })),
            },
        ];
        base.gradient_scale = 0.987;
        for impedance in [
            Impedance::MeanDensitySoundSpeed,
            Impedance::Roe,
            Impedance::RoeProduct,
        ] {
            for dissipation in [Dissipation::Full, Dissipation::LowDissipation { eta: 3.0 }] {
                for wall_pressure in [WallPressure::Clamped, WallPressure::Extrapolated] {
                    for pressure_jump in [PressureJump::Total, PressureJump::Dynamic] {
                        let mut s = base.clone();
                        s.riemann = RiemannOptions {
                            impedance,
                            dissipation,
                            wall_pressure,
                            pressure_jump,
                            ..Default::default()
                        };
                        out.push((format!("{kind:?} {:?}", s.riemann), s));
                    }
                }
            }
        }
        let mut s = base.clone();
        s.riemann.wall_dissipation = Some(Dissipation::Full);
        out.push((format!("{kind:?} wall dissipation Full"), s));
        let mut s = base.clone();
        s.pair_scheme = PairScheme::Classic { alpha: 0.1 };
        out.push((format!("{kind:?} Classic"), s));
    }
    out
}

fn same_lists<const D: usize>(a: &NeighbourList<D>, b: &NeighbourList<D>, n: usize) {
    for i in 0..n {
        let (x, y) = (a.of(i), b.of(i));
        assert_eq!(x.len(), y.len(), "particle {i}: list lengths");
        for (p, q) in x.iter().zip(y) {
            assert_eq!(p.j, q.j, "particle {i}: neighbour order");
            assert_eq!(p.r.to_bits(), q.r.to_bits(), "particle {i} – {}: r", p.j);
            assert_eq!(p.dw.to_bits(), q.dw.to_bits(), "particle {i} – {}: dw", p.j);
            for d in 0..D {
                assert_eq!(
                    p.unit[d].to_bits(),
                    q.unit[d].to_bits(),
                    "particle {i} – {}: e",
                    p.j
                );
            }
        }
    }
}

fn check<const D: usize>(n: usize) {
    if !super::super::wide::wide_path() {
        println!("no AVX2 on this CPU: the lane form does not run here");
        return;
    }
    for (name, scheme) in schemes::<D>() {
        let mut p = cloud::<D>(n);
        let grid: CellGrid<D> = sort_by_cell(&mut p, scheme.kernel.support(), None);
        // Off their bins since the sort (their lists search from where they are now).
        for i in (7..p.len()).step_by(97) {
            if p.kind[i].is_fluid() {
                p.pos[i][0] += 0.6 * scheme.kernel.support();
            }
        }
        let unlisted: Vec<bool> = (0..p.len()).map(|i| i % 13 == 5).collect();
        let mut lists = NeighbourList::default();
        build_neighbours_except(&p, &grid, &scheme.kernel, false, &unlisted, &mut lists);
        let mut lanes = NeighbourList::default();
        build_lists_and_groups(&p, &grid, &scheme.kernel, &unlisted, true, &mut lanes);
        assert!(lanes.groups.is_built() && !lists.groups.is_built());
        same_lists(&lists, &lanes, p.len());
        // (3) Groups alone: the same groups, no records, the lists' pair count.
        let mut bare = NeighbourList::default();
        build_lists_and_groups(&p, &grid, &scheme.kernel, &unlisted, false, &mut bare);
        assert!(!bare.has_records() && lanes.has_records() && lists.has_records());
        assert_eq!(bare.pair_count(), lists.pair_count(), "{name}: pairs");
        assert_eq!(lanes.pair_count(), lists.pair_count(), "{name}: pairs");
        for (a, b) in bare.groups.chunks.iter().zip(&lanes.groups.chunks) {
            assert_eq!((&a.near, &a.start), (&b.near, &b.start), "{name}: groups");
        }
        let q = p.clone();
        let turns = [("one neighbour a turn", true), ("two a turn", false)];
        for ((form, list), (turn, one)) in [("lanes", &lanes), ("groups alone", &bare)]
            .into_iter()
            .flat_map(|f| turns.map(|t| (f, t)))
        {
            let form = format!("{form}, {turn}");
            ONE_NEIGHBOUR_TURNS.with(|c| c.set(one));
            let (mut p, mut q) = (p.clone(), q.clone());
            momentum_rates(&mut p, &lists, &scheme, &mut Default::default());
            momentum_rates(&mut q, list, &scheme, &mut Default::default());
            continuity_rates(&mut p, &lists, &scheme, &mut Default::default());
            continuity_rates(&mut q, list, &scheme, &mut Default::default());
            ONE_NEIGHBOUR_TURNS.with(|c| c.set(false));
            for i in 0..p.len() {
                for d in 0..D {
                    assert_eq!(
                        p.acc[i][d].to_bits(),
                        q.acc[i][d].to_bits(),
                        "{name}, {form}: dv/dt of {i}"
                    );
                }
                assert_eq!(
                    p.drho[i].to_bits(),
                    q.drho[i].to_bits(),
                    "{name}, {form}: dρ/dt of {i}"
                );
            }
            assert!(
                p.acc.iter().any(|a| a.norm() > 0.0),
                "{name}: a run with forces"
            );
        }
        once_per_step_passes(&name, &scheme, &p, &lists, &bare);
    }
}

/// (4) Viscosity, the kernel correction and density reinitialisation from the groups alone
/// equal their list loops' bit for bit.
fn once_per_step_passes<const D: usize>(
    name: &str,
    scheme: &Scheme<D>,
    p: &Particles<D>,
    lists: &NeighbourList<D>,
    bare: &NeighbourList<D>,
) {
    let mut scheme = scheme.clone();
    scheme.viscosity = 0.05;
    let mut a = p.clone();
    viscous_acceleration(&mut a, lists, &scheme);
    update_correction(&mut a, lists, &scheme.kernel);
    reinitialise_density(&mut a, lists, &scheme);
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (turn, one) in [("one neighbour a turn", true), ("two a turn", false)] {
        ONE_NEIGHBOUR_TURNS.with(|c| c.set(one));
        let mut b = p.clone();
        viscous_acceleration(&mut b, bare, &scheme);
        update_correction(&mut b, bare, &scheme.kernel);
        reinitialise_density(&mut b, bare, &scheme);
        ONE_NEIGHBOUR_TURNS.with(|c| c.set(false));
        for i in 0..p.len() {
            assert_eq!(
                bits(&a.acc_prior[i].0),
                bits(&b.acc_prior[i].0),
                "{name}, {turn}: viscous dv/dt of {i}"
            );
            for r in 0..D {
                assert_eq!(
                    bits(&a.correction[i].0[r]),
                    bits(&b.correction[i].0[r]),
                    "{name}, {turn}: B of {i}"
                );
            }
            assert_eq!(a.rho[i].to_bits(), b.rho[i].to_bits(), "{name}, {turn}: ρ of {i}");
        }
    }
    // Not vacuous: each pass moved something away from its trivial value.
    assert!(a.acc_prior.iter().any(|v| v.norm() > 0.0), "{name}: viscosity");
    assert!(a.correction.iter().any(|m| *m != Mat::IDENTITY), "{name}: B");
    assert!((0..p.len()).any(|i| a.rho[i] != p.rho[i]), "{name}: ρ");
}

#[test]
fn lane_lists_and_rates_are_the_list_ones_bit_for_bit_in_2d() {
    check::<2>(24);
}

#[test]
fn lane_lists_and_rates_are_the_list_ones_bit_for_bit_in_3d() {
    check::<3>(9);
}
