//! Viscous acceleration (Morris et al. 1997 form), no-slip at walls, evaluated once per
//! advection step and held in `acc_prior` during the acoustic sub-steps.
//!
//! dv_i/dt = ((μ_i + μ_j)/ρ_i) Σ_j V_j (v_i − v_j) (dW/dr)/(r + 0.01h) with μ_k = μ + ρ_k ν_t,k,
//! the fluid's viscosity plus a particle's eddy viscosity (zero without `Turbulence`,
//! src/core/turbulence.rs); the pair's force is then equal and opposite. A wall neighbour
//! mirrors the velocity (v_j = 2u_wall − v_i), which is the no-slip condition, and takes the
//! fluid particle's own μ_i; under `Turbulence` the part of its pair term along the face takes
//! the law of the wall's viscosity instead (`log_law_viscosity`).

use super::grid::{CellGroups, Group, Near, NeighbourList};
use super::lane_rates::{GroupAt, LaneRate, run_widest, scaled_vects, turns};
use super::lanes::{F8, LANES, Real, Turn, lanes_of};
use super::particles::{Kind, Particles};
use super::scheme::{CLOSE_PAIR, Scheme, TurbulenceModel};
use super::turbulence::wall_friction;
use super::vector::Vect;
use rayon::prelude::*;

/// Writes the viscous acceleration into `acc_prior`. Returns pair evaluations.
pub fn viscous_acceleration<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
) -> u64 {
    let mu = scheme.viscosity;
    if mu <= 0.0 {
        // Nothing to add (the plugin runs only with a positive μ; this keeps w finite).
        parts.acc_prior.iter_mut().for_each(|a| *a = Vect::ZERO);
        return 0;
    }
    let eps = CLOSE_PAIR * scheme.h();
    let mut out = std::mem::take(&mut parts.acc_prior);
    if list.groups.is_built() && scheme.turbulence.is_none() {
        let pass = ViscousLanes {
            parts,
            groups: &list.groups,
            scheme,
            eps,
        };
        run_widest(&mut out, Some(Vect::ZERO), &list.groups, &pass);
        parts.acc_prior = out;
        return list.pair_count() as u64;
    }
    {
        let parts = &*parts;
        out.par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each(|(i, a)| {
                if !parts.kind[i].is_fluid() {
                    *a = Vect::ZERO;
                    return;
                }
                let v_i = parts.vel[i];
                let kind_i = parts.kind[i];
                // μ of i's own phase: the liquid's, or the air's in a two-phase run.
                let mu_i = scheme.viscosity_of(kind_i) + parts.rho[i] * parts.eddy_viscosity[i];
                // The wall's tangential viscosity: the log law's (Turbulence) or the fluid's own.
                let mu_wall = scheme.turbulence.map_or(mu_i, |model| {
                    let nu = scheme.viscosity_of(kind_i) / scheme.eos_of(kind_i).rho0;
                    parts.rho[i] * log_law_viscosity(parts, list, i, &model, nu)
                });
                // Each pair's viscosity as a multiple of 2μ: exactly 1 without Turbulence, so
                // the laminar sums are what they were before it, to the bit.
                let (w_i, w_wall) = (mu_i / (2.0 * mu), mu_wall / (2.0 * mu));
                let mut sum = Vect::ZERO;
                for pair in list.of(i) {
                    let j = pair.j as usize;
                    let k = parts.volume(j) * pair.dw / (pair.r + eps);
                    match parts.kind[j] {
                        kind_j @ (Kind::Fluid | Kind::Air) => {
                            let w_j = (scheme.viscosity_of(kind_j)
                                + parts.rho[j] * parts.eddy_viscosity[j])
                                / (2.0 * mu);
                            // Across a phase interface the pair's viscosity is the harmonic
                            // mean 2μ_iμ_j/(μ_i + μ_j), the stress of two layers in series (Hu &
                            // Adams 2006, J. Comput. Phys. 213, 844): the arithmetic mean would
                            // give the air beside water the water's viscosity, a thousandfold
                            // drag over the air's density.
                            let pair = if kind_j == kind_i {
                                w_i + w_j
                            } else {
                                4.0 * w_i * w_j / (w_i + w_j)
                            };
                            sum += (v_i - parts.vel[j]) * (pair * k);
                        }
                        Kind::Boundary(_) => {
                            let rel = v_i - (parts.vel[j] * 2.0 - v_i);
                            if w_wall == w_i {
                                sum += rel * (2.0 * w_i * k);
                            } else {
                                // The log law acts along the face, the fluid's μ_i across it.
                                let n = parts.normal[j];
                                let across = n * rel.dot(n);
                                sum +=
                                    across * (2.0 * w_i * k) + (rel - across) * (2.0 * w_wall * k);
                            }
                        }
                    }
                }
                // dW/dr = −dw, hence the minus sign: the term relaxes v_i toward its neighbours.
                *a = sum * (-2.0 * mu / parts.rho[i]);
            });
    }
    parts.acc_prior = out;
    list.pair_count() as u64
}

/// [`viscous_acceleration`] in lanes (src/core/lane_rates/), one or two neighbours a turn,
/// for one phase without `Turbulence` (every pair's viscosity the mean of its two, a wall's the
/// fluid particle's own): the list loop's operations in its order, so the same bits.
struct ViscousLanes<'a, const D: usize> {
    parts: &'a Particles<D>,
    groups: &'a CellGroups<D>,
    scheme: &'a Scheme<D>,
    eps: f32,
}

impl<const D: usize> LaneRate<D> for ViscousLanes<'_, D> {
    type Out = Vect<D>;
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    fn rate<V: Turn>(&self, group: &Group, near: Near) -> [Vect<D>; LANES] {
        let (parts, scheme) = (self.parts, self.scheme);
        let at = GroupAt::<V, D>::new(self.groups, group);
        let mu = scheme.viscosity;
        let v_i: [F8; D] = lanes_of(|k| at.load(|i| parts.vel[i][k]));
        let rho_i = at.load(|i| parts.rho[i]);
        let mu_i = F8::splat(scheme.viscosity_of(Kind::Fluid))
            + rho_i * at.load(|i| parts.eddy_viscosity[i]);
        let w_i = V::own(mu_i / F8::splat(2.0 * mu));
        let vi: [V; D] = lanes_of(#[inline(always)] |d| V::own(v_i[d]));
        let wall = |j: u32| matches!(parts.kind[j as usize], Kind::Boundary(_));
        let w_of = |j: u32| {
            let j = j as usize;
            (scheme.viscosity_of(parts.kind[j]) + parts.rho[j] * parts.eddy_viscosity[j])
                / (2.0 * mu)
        };
        let mut sum = [F8::splat(0.0); D];
        turns::<V, _, _>(
            near,
            #[inline(always)]
            |a, b| wall(a) == wall(b),
            #[inline(always)]
            |a, b| at.neighbours(self.groups, &scheme.kernel, a, b),
            #[inline(always)]
            |a, b, n| {
                let vol = V::of_two(parts.volume(a.0 as usize), parts.volume(b.0 as usize));
                let k = vol * n.dw / (n.r + V::splat(self.eps));
                let (va, vb) = (parts.vel[a.0 as usize], parts.vel[b.0 as usize]);
                let mut term = [V::splat(0.0); D];
                if wall(a.0) {
                    let f = V::splat(2.0) * w_i * k;
                    for d in 0..D {
                        let v_j2 = V::of_two(va[d] * 2.0, vb[d] * 2.0);
                        term[d] = (vi[d] - (v_j2 - vi[d])) * f;
                    }
                } else {
                    let f = (w_i + V::of_two(w_of(a.0), w_of(b.0))) * k;
                    for d in 0..D {
                        term[d] = (vi[d] - V::of_two(va[d], vb[d])) * f;
                    }
                }
                (n.hit, term)
            },
            #[inline(always)]
            |(hit, term)| {
                for d in 0..D {
                    sum[d] = V::add_in_order(sum[d], V::select(*hit, term[d], V::splat(0.0)));
                }
            },
        );
        scaled_vects(&sum, F8::splat(-2.0 * mu) / rho_i)
    }
}

/// The viscosity of fluid particle `i`'s wall pairs along the face under `Turbulence`: the one
/// with which they carry the law of the wall's stress ρ u_τ² (src/core/turbulence.rs), u_τ from
/// i's speed along its nearest wall neighbour's face and its distance from it. The pairs carry
/// `wall_shear` × μ u_t/(dx/2) on a lattice, so μ_w = ρ (u_τ²/u_t)(dx/2)/`wall_shear`, dx/2
/// (`wall_depth`) being the first row's offset the lattice factor was summed for: each row of
/// a log profile then gives the same stress. A particle nearer than half that offset is taken
/// at half of it (a particle crowding the face does not make the wall stick). ν where no wall
/// is near.
fn log_law_viscosity<const D: usize>(
    parts: &Particles<D>,
    list: &NeighbourList<D>,
    i: usize,
    model: &TurbulenceModel,
    nu: f32,
) -> f32 {
    let nearest = list
        .of(i)
        .iter()
        .filter(|pair| !parts.kind[pair.j as usize].is_fluid())
        .min_by(|a, b| a.r.total_cmp(&b.r));
    let Some(pair) = nearest else {
        return nu;
    };
    let j = pair.j as usize;
    let n = parts.normal[j];
    let y = (pair.unit * pair.r).dot(n).abs() - model.wall_depth;
    let rel = parts.vel[i] - parts.vel[j];
    let u_t = (rel - n * rel.dot(n)).norm();
    let friction = wall_friction(u_t, y.max(0.5 * model.wall_depth), nu);
    friction * model.wall_depth / model.wall_shear
}

#[cfg(test)]
mod tests {
    //! Contract: under `Turbulence`, water over a floor with the log law's profile
    //! u(y) = (u_τ/κ) ln(E y u_τ/ν) (u_τ = 0.1 m/s, rows at y⁺ = 500 and up) feels the floor's
    //! stress ρ u_τ² on each column, to f32 rounding (1e-3 relative: the lattice factor is the
    //! same pair sum, and the fluid pairs' forces cancel across a column of a flow uniform along
    //! the floor). Without it the same floor pulls with the laminar no-slip stress, bounded by
    //! the lattice factor and the two wall-reaching rows' speeds. Broken once: the lattice factor left out (`wall_shear` = 1) → the
    //! stress reads 0.89 ρ u_τ² → fails.
    use super::*;
    use crate::core::eos::{Eos, EquationOfState};
    use crate::core::grid::{build_neighbours, sort_by_cell};
    use crate::core::kernel::{Kernel, KernelKind};
    use crate::core::lattice_sums::wall_shear_factor;

    const DX: f32 = 0.01;
    const NU: f32 = 1e-6;
    const U_TAU: f32 = 0.1;

    fn log_profile(y: f32) -> f32 {
        U_TAU / 0.41 * (9.8 * y * U_TAU / NU).ln()
    }

    /// x-force per unit floor length on the fluid column at the middle of a 41-column strip of
    /// 8 rows over 3 wall rows.
    fn column_stress(turbulent: bool) -> f32 {
        let rho = 1000.0;
        let mut p = Particles::<2>::default();
        for c in 0..41 {
            let x = (c as f32 + 0.5) * DX;
            for k in 0..8 {
                let y = (k as f32 + 0.5) * DX;
                let v = Vect([log_profile(y), 0.0]);
                p.push(
                    Kind::Fluid,
                    Vect([x, y]),
                    v,
                    rho,
                    0.0,
                    1.0,
                    0.0,
                    rho * DX * DX,
                );
            }
            for m in 0..3 {
                let y = -(m as f32 + 0.5) * DX;
                p.push(
                    Kind::Boundary(0),
                    Vect([x, y]),
                    Vect::ZERO,
                    rho,
                    0.0,
                    1.0,
                    0.0,
                    rho * DX * DX,
                );
                let i = p.len() - 1;
                p.normal[i] = Vect([0.0, 1.0]);
            }
        }
        let kernel = Kernel::new(KernelKind::CubicSpline, 2, 1.3 * DX);
        let eos = Eos {
            law: EquationOfState::default(),
            rho0: rho,
            c0: 20.0,
        };
        let scheme = Scheme {
            viscosity: rho * NU,
            turbulence: turbulent.then(|| TurbulenceModel::new::<2>(0.12, DX, &kernel)),
            ..Scheme::bare(kernel, eos)
        };
        let grid = sort_by_cell(&mut p, kernel.support(), None);
        let mut list = NeighbourList::default();
        build_neighbours(&p, &grid, &kernel, false, &mut list);
        viscous_acceleration(&mut p, &list, &scheme);
        let mid = 20.5 * DX;
        let force: f64 = (0..p.len())
            .filter(|&i| p.kind[i].is_fluid() && (p.pos[i].0[0] - mid).abs() < 0.1 * DX)
            .map(|i| (p.mass[i] * p.acc_prior[i].0[0]) as f64)
            .sum();
        (force / DX as f64) as f32
    }

    #[test]
    fn a_log_profile_feels_the_floor_s_log_law_stress() {
        let expected = -1000.0 * U_TAU * U_TAU;
        let turbulent = column_stress(true);
        assert!(
            (turbulent / expected - 1.0).abs() < 1e-3,
            "stress {turbulent} Pa against the log law's {expected}"
        );
        // Laminar: the lattice factor times μ/(dx/2) times a mean of the speeds of the two rows
        // the wall pairs reach (weighted by their pair sums), so between the first row's and the
        // second's: 0.369 to 0.417 Pa, 27 times less than the log law's.
        let laminar = -column_stress(false);
        let kernel = Kernel::new(KernelKind::CubicSpline, 2, 1.3 * DX);
        let per_speed = wall_shear_factor::<2>(&kernel, DX, CLOSE_PAIR) * 1000.0 * NU / (0.5 * DX);
        let (first, second) = (log_profile(0.5 * DX), log_profile(1.5 * DX));
        assert!(
            laminar >= per_speed * first * 0.999 && laminar <= per_speed * second * 1.001,
            "laminar stress {laminar} Pa, not within {} to {}",
            per_speed * first,
            per_speed * second
        );
    }
}
