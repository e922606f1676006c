//! Density by kernel summation, used to reinitialise the continuity density once per advection
//! step. Liquids with a free surface take ρ_i = max(ρ_sum, ρ0), so a truncated support never
//! produces tension; gases take ρ_sum itself, which conserves mass exactly across shocks, where
//! integrating the continuity equation drifts from the particles' actual spacing.

use super::grid::{CellGroups, Group, Near, NeighbourList};
use super::lane_rates::{GroupAt, LaneRate, run_widest, turns};
use super::lanes::{F8, LANES, Real, Turn};
use super::pair_sides::wall_lift_of;
use super::particles::{Kind, Particles};
use super::rates::wall_lift;
use super::riemann::WallPressure;
use super::scheme::Scheme;
use rayon::prelude::*;

/// ρ_i ← max(ρ_sum, ρ0) for liquids, ρ_sum for gases (the caller refreshes p and c), where the
/// wall particles in i's support carry i's own mirrored state, as in the pair loops: a wall
/// particle j counts as fluid of density ρ_w = ρ_i + (p_w − p_i)/c_i² (the hydrostatic head
/// between the two, see [`wall_lift`]), so
///   ρ_i σ = m_i W_0 + Σ_fluid m_j W_ij + Σ_wall V_j ρ_i (1 + λ_j/c_i²) W_ij
///   ⇒ ρ_i = (m_i W_0 + Σ_fluid m_j W_ij) / (σ − Σ_wall V_j (1 + λ_j/c_i²) W_ij).
/// Taking the walls' own ρ0 instead halved the density excess of the first fluid layers of a
/// column at rest (their pressure with it), and piled a gas up against a closed end at several
/// times its density.
pub fn reinitialise_density<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
) -> u64 {
    let kernel = scheme.kernel;
    let w0 = kernel.value(0.0);
    let sigma = scheme.lattice_sigma;
    // A gas has no free surface and no reference density to clamp to.
    let floor = if scheme.eos.is_gas() {
        0.0
    } else {
        scheme.eos.rho0
    };
    let clamped = scheme.riemann.wall_pressure == WallPressure::Clamped;
    if list.groups.is_built() {
        let groups = &list.groups;
        let mut rho = parts.rho.clone();
        let pass = SummationLanes {
            parts,
            groups,
            scheme,
            floor,
            clamped,
        };
        run_widest(&mut rho, None, groups, &pass);
        parts.rho = rho;
        return list.pair_count() as u64;
    }
    let old = &parts.rho;
    let (mass, kind, c) = (&parts.mass, &parts.kind, &parts.c);
    let rho: Vec<f32> = (0..parts.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|i| {
            if !kind[i].is_fluid() {
                return old[i];
            }
            let inv_c2 = 1.0 / (c[i] * c[i]);
            let mut sum = mass[i] * w0;
            let mut wall_weight = 0.0;
            for pair in list.of(i) {
                let j = pair.j as usize;
                let w = kernel.value(pair.r);
                match kind[j] {
                    Kind::Fluid => sum += mass[j] * w,
                    // A summation over two phases would mix their densities; the scene check
                    // keeps `Air` and `DensityReinitialisation` apart.
                    Kind::Air => {}
                    Kind::Boundary(owner) => {
                        let lift = wall_lift(scheme, owner, pair.unit, pair.r);
                        let lift = if clamped { lift.max(0.0) } else { lift };
                        wall_weight += mass[j] / old[j] * (1.0 + lift * inv_c2) * w;
                    }
                }
            }
            // The particle's own volume is in its support whatever the walls fill.
            let own = mass[i] / old[i] * w0;
            (sum / (sigma - wall_weight).max(own)).max(floor)
        })
        .collect();
    parts.rho = rho;
    list.pair_count() as u64
}

/// [`reinitialise_density`] in lanes (src/core/lane_rates/), one phase, one or two neighbours a
/// turn: the list loop's operations in its order, so the same bits.
struct SummationLanes<'a, const D: usize> {
    parts: &'a Particles<D>,
    groups: &'a CellGroups<D>,
    scheme: &'a Scheme<D>,
    floor: f32,
    clamped: bool,
}

impl<const D: usize> LaneRate<D> for SummationLanes<'_, D> {
    type Out = f32;
    #[inline(always)]
    fn rate<V: Turn>(&self, group: &Group, near: Near) -> [f32; LANES] {
        let (parts, scheme, k) = (self.parts, self.scheme, F8::splat);
        let kernel = &scheme.kernel;
        let at = GroupAt::<V, D>::new(self.groups, group);
        let w0 = kernel.value(0.0);
        let (mass, old, c) = (&parts.mass, &parts.rho, &parts.c);
        let c_i = at.load(|i| c[i]);
        let inv_c2 = V::own(k(1.0) / (c_i * c_i));
        let (mass_i, old_i) = (at.load(|i| mass[i]), at.load(|i| old[i]));
        let mut sum = mass_i * k(w0);
        let mut wall_weight = k(0.0);
        // Two neighbours share a turn if one branch serves both: both fluid, or both walls of
        // one solid (its lift).
        let kind = |j: u32| parts.kind[j as usize];
        turns::<V, _, _>(
            near,
            #[inline(always)]
            |a, b| kind(a) == kind(b),
            #[inline(always)]
            |a, b| at.neighbours(self.groups, kernel, a, b),
            #[inline(always)]
            |_, b, n| (n, b.0),
            #[inline(always)]
            |(n, b)| {
                let (a, b) = (n.j as usize, *b as usize);
                let w = kernel.value_of(n.r);
                let zero = V::splat(0.0);
                match parts.kind[a] {
                    Kind::Fluid => {
                        let term = V::of_two(mass[a], mass[b]) * w;
                        sum = V::add_in_order(sum, V::select(n.hit, term, zero));
                    }
                    Kind::Air => {}
                    Kind::Boundary(owner) => {
                        let lift = wall_lift_of(scheme, owner, &n.unit, n.r);
                        let lift = if self.clamped { lift.max(zero) } else { lift };
                        let vol = V::of_two(mass[a] / old[a], mass[b] / old[b]);
                        let term = vol * (V::splat(1.0) + lift * inv_c2) * w;
                        wall_weight = V::add_in_order(wall_weight, V::select(n.hit, term, zero));
                    }
                }
            },
        );
        let own = mass_i / old_i * k(w0);
        let rho = (sum / (k(self.scheme.lattice_sigma) - wall_weight).max(own)).max(k(self.floor));
        rho.to_array()
    }
}

/// Σ_j V_j W_ij / σ over fluid and wall neighbours and the particle itself: 1 where the support
/// is full, about ½ on a flat free surface.
pub fn support_fill<const D: usize>(
    parts: &Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
) -> Vec<f32> {
    let kernel = scheme.kernel;
    let w0 = kernel.value(0.0);
    (0..parts.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|i| {
            let vol = |j: usize| parts.mass[j] / parts.rho[j];
            let mut fill = vol(i) * w0;
            for pair in list.of(i) {
                fill += vol(pair.j as usize) * kernel.value(pair.r);
            }
            fill / scheme.lattice_sigma
        })
        .collect()
}

/// A particle whose support is at least this full gets its mass matched to its density by
/// [`match_masses_to_density`]; the free surface (fill ≈ ½ … 0.9) keeps its block share.
const FULL_SUPPORT_FILL: f32 = 0.97;

/// Masses for a disordered start: each `selected` fluid particle with a full support gets
/// m_i ← m_i ρ_i/ρ_sum,i (three Jacobi sweeps), so that the summation density of the start
/// reads the density it was given. On a lattice the block share ρ·V does this by itself; on a
/// jittered one (±0.1 dx) the kernel sum reads 1.3 % high on average, RMS 2.2 % (the
/// disorder's bias of Σ W), and a scene that reinitialises its density would re-impose that
/// excess pressure every step and make the column expand. Particles are left with unequal
/// masses, as their unequal volumes are.
pub fn match_masses_to_density<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
    selected: &[bool],
) {
    let fill = support_fill(parts, list, scheme);
    for _ in 0..3 {
        let mut probe = parts.clone();
        reinitialise_density(&mut probe, list, scheme);
        for i in 0..parts.len() {
            if selected[i] && parts.kind[i].is_fluid() && fill[i] >= FULL_SUPPORT_FILL {
                parts.mass[i] *= parts.rho[i] / probe.rho[i];
            }
        }
    }
}
