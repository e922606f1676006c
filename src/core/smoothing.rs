//! Adaptive smoothing length: each particle's h solved together with its summation density,
//! h_i = η (m_i/ρ_i)^(1/d) and ρ_i = Σ_j m_j W(r_ij, h_i), and the grad-h factor Ω_i that makes
//! the pair equations the exact derivatives of that density (Springel & Hernquist 2002, MNRAS 333,
//! 649; Price 2012, J. Comput. Phys. 231, 759, §2.7–2.9).
//!
//! Why: with a fixed h a gas that expands to 2.3× its spacing (Sod's rarefaction) is left with
//! under one neighbour per side inside the support, and the density sum of a gas torn apart has a
//! floor of m W(0): the error stops falling with resolution. With h ∝ (m/ρ)^(1/d) every particle
//! keeps the same number of neighbours (≈ 2η per side in 1D) whatever the compression.
//!
//! Pairs are symmetric under the larger support: j is i's neighbour if r_ij < 2 max(h_i, h_j),
//! and each side of a pair enters with its own kernel W(r, h_i), W(r, h_j) (the "gather" and
//! "scatter" halves of Price 2012 eq. 35), so momentum and energy stay exactly conserved.
//! A wall particle mirrors the fluid particle it faces, so it enters with that particle's h.

use super::grid::CellGrid;
use super::kernel::Kernel;
use super::particles::{Kind, Particles};
use super::rates::wall_lift;
use super::scheme::Scheme;
use super::vector::Vect;
use rayon::prelude::*;

/// The cell size is this times the largest support 2 h_max, so that h can grow by a quarter
/// between binnings before the cells must be rebuilt (a rebuild is cheap but costs a re-sort).
pub const GRID_SLACK: f32 = 1.25;

/// Newton iterations are stopped when the density and h = η(m/ρ)^(1/d) agree to this relative
/// difference (f32 resolves 1e-7; 1e-5 leaves the last two digits to round-off).
const TOLERANCE: f32 = 1e-5;
const MAX_ITERATIONS: usize = 40;

/// What one solve did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveReport {
    /// Largest smoothing length of a fluid particle after the solve.
    pub h_max: f32,
    /// Newton iterations summed over particles.
    pub iterations: u64,
    /// Particles whose solution needed a support larger than the grid's cells: the caller must
    /// rebin with larger cells and solve again.
    pub outgrown: usize,
    /// Particles whose iteration did not converge within `MAX_ITERATIONS` (kept at their last
    /// iterate; reported so a test can assert there are none).
    pub unconverged: usize,
}

/// Cell size for particles whose largest smoothing length is `h_max`.
pub fn cell_size_for(h_max: f32) -> f32 {
    2.0 * h_max * GRID_SLACK
}

/// Largest smoothing length of any particle.
pub fn largest_h<const D: usize>(parts: &Particles<D>) -> f32 {
    parts.h.par_iter().copied().reduce(|| 0.0, f32::max)
}

/// Density sums of particle `i` at smoothing length `h`: ρ(h) and dρ/dh, with the walls' mirrored
/// state (as [`super::summation::reinitialise_density`]): a wall particle j counts as fluid of
/// density ρ_i(1 + λ_j/c_i²), so ρ = S_f / (1 − S_w) with S_f = Σ_fluid m_j W, S_w = Σ_wall V_j
/// (1 + λ_j/c_i²) W.
fn density_at<const D: usize>(
    parts: &Particles<D>,
    grid: &CellGrid<D>,
    scheme: &Scheme<D>,
    i: usize,
    kernel: &Kernel,
) -> (f32, f32) {
    let xi = parts.pos[i];
    let inv_c2 = 1.0 / (parts.c[i] * parts.c[i]).max(f32::MIN_POSITIVE);
    let (mut sf, mut sf_h) = (
        parts.mass[i] * kernel.value(0.0),
        parts.mass[i] * kernel.dh(0.0),
    );
    let (mut sw, mut sw_h) = (0.0f32, 0.0f32);
    let support = kernel.support();
    // Inlined by force: left to the compiler it was once a call per candidate (5 % more
    // instructions in the gas bench case, callgrind; docs/performance.md).
    grid.for_each_near(
        xi,
        #[inline(always)]
        |j| {
            if j == i {
                return;
            }
            let mut d: Vect<D> = parts.pos[j] - xi;
            if let Some(b) = &scheme.periodic {
                d = b.nearest_image(d);
            }
            let r = d.norm();
            if r >= support || r == 0.0 {
                return;
            }
            let (w, w_h) = (kernel.value(r), kernel.dh(r));
            match parts.kind[j] {
                Kind::Fluid => {
                    sf += parts.mass[j] * w;
                    sf_h += parts.mass[j] * w_h;
                }
                // The scene check keeps `Air` and `AdaptiveSmoothingLength` apart.
                Kind::Air => {}
                Kind::Boundary(owner) => {
                    let v = parts.mass[j] / parts.rho[j]
                        * (1.0 + wall_lift(scheme, owner, d / r, r) * inv_c2);
                    sw += v * w;
                    sw_h += v * w_h;
                }
            }
        },
    );
    // The particle's own volume is in its support whatever the walls fill (as in the fixed-h sum).
    let free = (1.0 - sw).max(parts.mass[i] / parts.rho[i] * kernel.value(0.0));
    let rho = sf / free;
    (rho, (sf_h + rho * sw_h) / free)
}

/// Solves h_i, ρ_i and Ω_i of every fluid particle by Newton's method on
/// f(h) = ρ_sum(h) − m_i (η/h)^d, starting from the particle's current h. Candidates come from
/// `grid` (whose cells must hold the support 2h); the caller refreshes pressures.
pub fn solve_smoothing_lengths<const D: usize>(
    parts: &mut Particles<D>,
    grid: &CellGrid<D>,
    scheme: &Scheme<D>,
    eta: f32,
) -> SolveReport {
    let d = D as f32;
    let h_cap = 0.5 * grid.cell_size;
    let base = scheme.kernel;
    let view = &*parts;
    let solved: Vec<(f32, f32, f32, u32, u8)> = (0..view.len())
        .into_par_iter()
        .with_min_len(128)
        .map(|i| {
            if !view.kind[i].is_fluid() {
                return (view.h[i], view.rho[i], 1.0, 0, 0);
            }
            let m = view.mass[i];
            let mut h = view.h[i].min(h_cap);
            let mut its = 0u32;
            loop {
                let kernel = base.with_h(h);
                let (rho, drho_dh) = density_at(view, grid, scheme, i, &kernel);
                let rho_h = m * (eta / h).powi(D as i32);
                let f = rho - rho_h;
                its += 1;
                if (f / rho_h).abs() < TOLERANCE || its as usize >= MAX_ITERATIONS {
                    let omega = 1.0 + h / (d * rho) * drho_dh;
                    let status = u8::from(its as usize >= MAX_ITERATIONS);
                    return (h, rho, omega, its, status);
                }
                // f'(h) = dρ/dh + d ρ_h / h > 0 for any kernel whose sum falls as h grows slower
                // than ρ_h does; the step is limited to a factor 2 either way (Price 2012 §2.9
                // falls back to bisection for the same reason).
                let fp = drho_dh + d * rho_h / h;
                let next = if fp > 0.0 { h - f / fp } else { h * 1.5 };
                let next = next.clamp(0.5 * h, 2.0 * h);
                if next > h_cap {
                    // The support outgrows the cells: report, the caller rebins and repeats.
                    return (next, rho, 1.0, its, 2);
                }
                h = next;
            }
        })
        .collect();
    let mut report = SolveReport::default();
    for (i, &(h, rho, omega, its, status)) in solved.iter().enumerate() {
        parts.h[i] = h;
        if parts.kind[i].is_fluid() {
            parts.rho[i] = rho;
            parts.omega[i] = omega;
            report.h_max = report.h_max.max(h);
        }
        report.iterations += its as u64;
        match status {
            1 => report.unconverged += 1,
            2 => report.outgrown += 1,
            _ => {}
        }
    }
    report
}

#[cfg(test)]
mod tests {
    //! Contract: on a uniform lattice of spacing dx the solve returns h = η dx and the lattice
    //! density (the sum of a perfect lattice is ρ exactly up to the kernel's discretisation,
    //! under 0.1 % at η = 2 in 1D), Ω within 1 % of 1 (a uniform lattice's sum hardly
    //! depends on h); and for a lattice stretched ×2 it returns h = 2η dx, ρ halved.
    use super::*;
    use crate::core::eos::{Eos, EquationOfState};
    use crate::core::grid::sort_by_cell;
    use crate::core::kernel::KernelKind;
    use crate::core::periodic::PeriodicBox;

    fn periodic_line(n: usize, dx: f32, rho: f32, h0: f32) -> (Particles<1>, Scheme<1>) {
        let mut p = Particles::<1>::default();
        for k in 0..n {
            let x = Vect::<1>::splat((k as f32 + 0.5) * dx);
            p.push(Kind::Fluid, x, Vect::ZERO, rho, 1.0, 1.0, 1.0, rho * dx);
        }
        p.set_smoothing_length(h0);
        let eos = Eos {
            law: EquationOfState::IdealGas { gamma: 1.4 },
            rho0: rho,
            c0: 1.0,
        };
        let scheme = Scheme {
            periodic: Some(PeriodicBox {
                lo: Vect::ZERO,
                len: Vect::splat(n as f32 * dx),
                wraps: [true],
            }),
            adaptive_eta: Some(2.0),
            ..Scheme::bare(Kernel::new(KernelKind::CubicSpline, 1, h0), eos)
        };
        (p, scheme)
    }

    #[test]
    fn uniform_lattice_gives_eta_dx_and_its_density() {
        for (dx, start) in [(0.01f32, 0.02f32), (0.02, 0.02)] {
            // The particles were set up at h = 0.02: at dx = 0.02 the answer is h = 0.04.
            let (mut p, scheme) = periodic_line(100, dx, 1.0 * 0.01 / dx, start);
            let grid = sort_by_cell(&mut p, cell_size_for(2.0 * dx), scheme.periodic.as_ref());
            let rep = solve_smoothing_lengths(&mut p, &grid, &scheme, 2.0);
            assert_eq!((rep.unconverged, rep.outgrown), (0, 0));
            let rho_exact = 1.0 * 0.01 / dx;
            for i in 0..p.len() {
                assert!(
                    (p.h[i] / (2.0 * dx) - 1.0).abs() < 1e-3,
                    "h {} at dx {dx}",
                    p.h[i]
                );
                assert!(
                    (p.rho[i] / rho_exact - 1.0).abs() < 1e-3,
                    "rho {}",
                    p.rho[i]
                );
                assert!((p.omega[i] - 1.0).abs() < 0.01, "omega {}", p.omega[i]);
            }
        }
    }

    #[test]
    fn outgrowing_the_cells_is_reported() {
        let (mut p, scheme) = periodic_line(100, 0.02, 0.5, 0.02);
        // Cells sized for h = 0.02: the answer h = 0.04 does not fit.
        let grid = sort_by_cell(&mut p, cell_size_for(0.02), scheme.periodic.as_ref());
        let rep = solve_smoothing_lengths(&mut p, &grid, &scheme, 2.0);
        assert_eq!(rep.outgrown, 100);
    }
}
