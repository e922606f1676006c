//! Turbulence below the particle spacing: a Smagorinsky eddy viscosity in the fluid and the
//! log-law stress of a turbulent boundary layer at the walls, both added to the viscous term.
//!
//! A dam break's bore is turbulent (Re = U H/ν ~ 10⁵–10⁶) and its eddies are far below the
//! particle spacing. In the fluid, ν_t = (C_s Δ)² |S| (Smagorinsky 1963; in SPH Gotoh, Shibahara
//! & Sakai 2001, Dalrymple & Rogers 2006, whose C_s = 0.12 DualSPHysics ships), with
//! |S| = √(2 S:S) of the resolved strain rate S = ½(L + Lᵀ), L_i = Σ_j V_j (v_j − v_i) ⊗ B_i ∇_i W_ij
//! over fluid neighbours (B_i, the kernel gradient correction, makes it exact for a linear field
//! where the support is full). Only the eddy viscosity's Laplacian part is modelled (the Morris
//! operator with ν + ν_t); the term ∇ν_t·(∇v)ᵀ of a non-uniform ν_t is left out (Violeau & Issa
//! 2007, Int. J. Numer. Meth. Fluids 53, 277, compare SPH closures in this form).
//!
//! At a wall the first particle sits half a spacing off the face, at y⁺ = y u_τ/ν of tens to
//! hundreds in these flows, far outside the viscous sublayer the no-slip image resolves: there the
//! laminar image under-states the wall's drag by an order of magnitude, and a Smagorinsky
//! viscosity from the image's shear (2u_t/dx) over-states it by about as much. So the wall's
//! shear is left out of |S| (a wall neighbour adds nothing to L, the split of wall-modelled LES),
//! and the wall pairs' tangential viscosity is set so that their stress is the law of the wall's,
//! τ_w = ρ u_τ² with u_t/u_τ = ln(E y u_τ/ν)/κ, κ = 0.41, E = 9.8 (smooth wall; Launder &
//! Spalding 1974), and the laminar stress in the sublayer (y⁺ below 11.5, where the two meet).
//! The viscous time step takes the largest ν + ν_t; the wall law's viscosity is left out of it
//! (about κ u_τ y: 10⁻⁵–10⁻³ m²/s in the dam breaks, a bound of tenths of a second against
//! acoustic steps of 10⁻⁴ s).

use super::grid::NeighbourList;
use super::particles::Particles;
use super::scheme::Scheme;
use super::vector::Mat;
use rayon::prelude::*;

/// Von Kármán's constant and the smooth-wall constant E = exp(κ B), B = 5.5 (Launder & Spalding 1974).
const KAPPA: f32 = 0.41;
const LOG_LAW_E: f32 = 9.8;
/// y⁺ where the sublayer's u⁺ = y⁺ meets the log law (the root of y⁺ = ln(E y⁺)/κ).
const SUBLAYER_EDGE: f32 = 11.5;

/// The friction velocity u_τ of a smooth wall under a flow of speed `u_t` [m/s] along it at
/// distance `y` [m], for kinematic viscosity `nu`: the log law's, or the sublayer's √(ν u_t/y)
/// where that puts y⁺ below [`SUBLAYER_EDGE`] (also for u_t = 0).
pub fn friction_velocity(u_t: f32, y: f32, nu: f32) -> f32 {
    let laminar = (nu * u_t / y).sqrt();
    if y * laminar / nu <= SUBLAYER_EDGE {
        return laminar;
    }
    // Newton on f(u) = u ln(E y u/ν) − κ u_t, convex and increasing past the sublayer: from the
    // laminar value (below the root there) the first step lands above the root and the rest
    // come down to it monotonically, in a handful of steps.
    let mut u = laminar;
    for _ in 0..20 {
        let ln = (LOG_LAW_E * y * u / nu).ln();
        let step = (u * ln - KAPPA * u_t) / (ln + 1.0);
        u -= step;
        if step.abs() <= 1e-6 * u {
            break;
        }
    }
    u
}

/// The wall's stress per unit of slip, τ_w/(ρ u_t) = u_τ²/u_t [m/s], for a flow of speed `u_t`
/// along it at distance `y`: the law of the wall (ν/y in the sublayer, the log law above it).
pub fn wall_friction(u_t: f32, y: f32, nu: f32) -> f32 {
    let laminar = nu / y;
    // The sublayer test is friction_velocity's too; it is repeated so that the sublayer's stress
    // is ν/y to the bit rather than a square root squared back.
    if !(u_t > 0.0) || y * (laminar * u_t).sqrt() / nu <= SUBLAYER_EDGE {
        return laminar;
    }
    let u_tau = friction_velocity(u_t, y, nu);
    u_tau * u_tau / u_t
}

/// The resolved velocity gradient L_i (row a, column b: ∂v_a/∂x_b) of fluid particle `i`, over
/// its fluid neighbours (a wall's shear is the log law's, not the eddy viscosity's).
#[inline]
pub fn velocity_gradient<const D: usize>(
    parts: &Particles<D>,
    list: &NeighbourList<D>,
    i: usize,
) -> Mat<D> {
    let v_i = parts.vel[i];
    let b = parts.correction[i];
    let mut l = Mat::ZERO;
    for pair in list.of(i) {
        let j = pair.j as usize;
        if !parts.kind[j].is_fluid() {
            continue;
        }
        // ∇_i W_ij = dw·e (e from i to j), corrected: B_i e dw.
        let grad = b.mul_vec(pair.unit) * (pair.dw * parts.volume(j));
        l += (parts.vel[j] - v_i).outer(grad);
    }
    l
}

/// |S| = √(2 S:S) of the symmetric part S = ½(L + Lᵀ): the rate of strain, zero for a rigid
/// rotation, γ for a simple shear of rate γ.
#[inline]
pub fn strain_rate_magnitude<const D: usize>(l: &Mat<D>) -> f32 {
    let mut sum = 0.0;
    for a in 0..D {
        for b in 0..D {
            let s = 0.5 * (l.0[a][b] + l.0[b][a]);
            sum += s * s;
        }
    }
    (2.0 * sum).sqrt()
}

/// Refreshes every fluid particle's eddy viscosity ν_t = (C_s Δ)² |S| [m²/s] (zero for
/// boundary particles) from the current velocities, once per advection step. Returns pair
/// evaluations.
pub fn update_eddy_viscosity<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
) -> u64 {
    let Some(model) = scheme.turbulence else {
        return 0;
    };
    let l2 = model.eddy_length * model.eddy_length;
    let mut out = std::mem::take(&mut parts.eddy_viscosity);
    {
        let parts = &*parts;
        out.par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each(|(i, nu_t)| {
                *nu_t = if parts.kind[i].is_fluid() {
                    l2 * strain_rate_magnitude(&velocity_gradient(parts, list, i))
                } else {
                    0.0
                };
            });
    }
    parts.eddy_viscosity = out;
    list.pair_count() as u64
}

#[cfg(test)]
mod tests {
    //! Contract: the wall law's friction velocity is the root of the log law (to f32 Newton
    //! convergence, 1e-4) above the sublayer and the laminar one in it, the two meeting at
    //! y⁺ ≈ 11.5 within 1 %. Broken once: κ = 0.4 → u_τ = 0.1049 → fails.
    //! On the interior of a lattice with the kernel correction, |S| is exact for a
    //! linear velocity field up to f32 rounding (relative 1e-4 over ~50 terms): a simple shear of
    //! rate γ gives ν_t = (C_s Δ)² γ, a rigid rotation and a uniform flow give 0 (below 1e-4 of
    //! the shear's). Broken once: |S| from the whole gradient L instead of its symmetric part →
    //! the shear reads √2 γ (4.24 for γ = 3) → fails.
    use super::*;
    use crate::core::correction::update_correction;
    use crate::core::grid::{build_neighbours, sort_by_cell};
    use crate::core::kernel::{Kernel, KernelKind};
    use crate::core::particles::Kind;
    use crate::core::vector::Vect;

    fn lattice(n: usize, dx: f32, field: impl Fn(Vect<2>) -> Vect<2>) -> Particles<2> {
        let mut p = Particles::<2>::default();
        for k in 0..n * n {
            let x = Vect([(k % n) as f32 * dx, (k / n) as f32 * dx]);
            p.push(
                Kind::Fluid,
                x,
                field(x),
                1000.0,
                0.0,
                1.0,
                0.0,
                1000.0 * dx * dx,
            );
        }
        p
    }

    /// ν_t / (C_s Δ)² at the particle nearest the centre of a 21 × 21 lattice moving with `field`.
    fn centre_rate(field: impl Fn(Vect<2>) -> Vect<2>) -> f32 {
        let dx = 0.01;
        let kernel = Kernel::new(KernelKind::CubicSpline, 2, 1.3 * dx);
        let mut p = lattice(21, dx, field);
        let grid = sort_by_cell(&mut p, kernel.support(), None);
        let mut list = NeighbourList::default();
        build_neighbours(&p, &grid, &kernel, false, &mut list);
        update_correction(&mut p, &list, &kernel);
        let centre = Vect([0.1, 0.1]);
        let i = (0..p.len())
            .min_by(|&a, &b| {
                let da = (p.pos[a] - centre).norm();
                da.total_cmp(&(p.pos[b] - centre).norm())
            })
            .unwrap();
        strain_rate_magnitude(&velocity_gradient(&p, &list, i))
    }

    #[test]
    fn the_wall_law_in_the_log_region_in_the_sublayer_and_where_they_meet() {
        // 2 m/s at 2 mm from the face of water (ν = 10⁻⁶ m²/s): the log law's root, solved
        // independently by bisection in Python, u_τ = 0.107188 (y⁺ = 214), ν_w = 1.14893·10⁻⁵.
        let u_tau = friction_velocity(2.0, 0.002, 1e-6);
        assert!(
            (u_tau - 0.107_188).abs() < 1e-4 * 0.107_188,
            "u_tau = {u_tau}"
        );
        let per_speed = wall_friction(2.0, 0.002, 1e-6) * 0.002;
        assert!(
            (per_speed - 1.14893e-5).abs() < 1e-3 * 1.14893e-5,
            "y u_tau²/u_t = {per_speed}"
        );
        // 1 mm/s there is in the viscous sublayer (y⁺ = 1.4): the wall's stress is laminar.
        assert_eq!(wall_friction(0.001, 0.002, 1e-6), 1e-6 / 0.002);
        // Just past the edge (laminar y⁺ = 11.6) the log law's stress is the laminar one to
        // within the 0.8 % the two laws differ by there.
        let edge = wall_friction(0.067_28, 0.002, 1e-6) * 0.002 / 1e-6;
        assert!(
            (edge - 1.0).abs() < 0.01,
            "log law / laminar at the edge = {edge}"
        );
    }

    #[test]
    fn shear_gives_its_rate_rotation_and_translation_give_none() {
        let gamma = 3.0;
        let shear = centre_rate(|x| Vect([gamma * x.0[1], 0.0]));
        assert!((shear - gamma).abs() < 1e-4 * gamma, "shear |S| = {shear}");
        let rotation = centre_rate(|x| Vect([-gamma * x.0[1], gamma * x.0[0]]));
        assert!(rotation.abs() < 1e-4 * gamma, "rotation |S| = {rotation}");
        let uniform = centre_rate(|_| Vect([1.5, -0.5]));
        assert!(uniform.abs() < 1e-4 * gamma, "uniform |S| = {uniform}");
    }
}
