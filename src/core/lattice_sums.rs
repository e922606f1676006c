//! Kernel sums over a perfect square/cubic lattice: the discretisation biases a particle with a
//! full support sees at rest, computed once per scene so the equations can divide them out.

use super::kernel::Kernel;

/// dx^D Σ f(x₀, r) over every lattice point of spacing `dx` within the kernel's support of a
/// point at the origin (x₀ the offset along the first axis, r the distance; the origin included).
fn lattice_sum<const D: usize>(kernel: &Kernel, dx: f32, f: impl Fn(f32, f32) -> f64) -> f32 {
    let n = (kernel.support() / dx).ceil() as i32 + 1;
    let mut sum = 0.0f64;
    for idx in super::lattice::lattice_indices([(2 * n + 1) as usize; D]) {
        let offset: [f32; D] = std::array::from_fn(|k| (idx[k] as i32 - n) as f32 * dx);
        let r = offset.iter().map(|x| x * x).sum::<f32>().sqrt();
        sum += f(offset[0], r);
    }
    (sum * (dx as f64).powi(D as i32)) as f32
}

/// dx^D Σ W: the summation density of a perfect lattice is ρ0 times this, so dividing by it
/// removes the kernel's bias from a density summation.
pub fn lattice_sigma<const D: usize>(kernel: &Kernel, dx: f32) -> f32 {
    lattice_sum::<D>(kernel, dx, |_, r| kernel.value(r) as f64)
}

/// A diagonal entry of the moment matrix M = dx^D Σ (r_j − r_i) ⊗ ∇_i W_ij of a perfect lattice
/// (isotropic there, so one number): the SPH gradient of a linear field p on the lattice is
/// M·∇p, not ∇p. For the cubic spline at h = 1.3 dx it is 1.0105 in 2D and 0.9935 in 3D, so
/// still water balancing gravity with the raw gradient holds a pressure gradient 1 % shallower
/// (2D) or 0.65 % steeper (3D) than ρ0·g. Kernel gradient correction computes the same matrix
/// per particle ([`super::correction::moment_matrix`]); in the interior B_i = M⁻¹.
///
/// Rounded to 10⁻⁶: the f32 kernel values carry ~10⁻⁷ of rounding, and where the exact sum is
/// 1 (the 1D cubic spline at h = 2 dx, the shock tubes) the normalisation must be exactly 1,
/// not 1 + 6·10⁻⁸ — that one-ulp change of every force moved Sod's L1(ρ) at dx = 1.25 mm by 8 %
/// (0.0052 → 0.0056; docs/decisions.md).
pub fn lattice_moment<const D: usize>(kernel: &Kernel, dx: f32) -> f32 {
    let m = lattice_sum::<D>(kernel, dx, |x0, r| {
        if r == 0.0 {
            return 0.0;
        }
        // (r_j − r_i) = −x and ∇_i W_ij = W'(r) (r_i − r_j)/r, so the (0, 0) entry is
        // −x₀² W'(r)/r (positive: W' < 0).
        -(x0 as f64).powi(2) * kernel.derivative(r) as f64 / r as f64
    });
    ((m as f64 * 1e6).round() / 1e6) as f32
}

/// The stress a no-slip wall's particles put on a fluid lattice sliding over it at U, through
/// the viscous term's wall pairs (src/core/viscosity.rs: image velocity, `close_pair`·h in the
/// denominator), as a multiple of μU/(dx/2), the stress of a linear profile from the face to the
/// first particle row. Fluid rows at (k + ½)dx above the face, wall rows at (m + ½)dx below it,
/// so a pair's normal offset is n dx (n = k + m + 1 ≥ 1), met by n (k, m) pairs; the stress per
/// face area is 4μU dx^(D+1) Σ dw/(r + ε) over those pairs. The wall function divides by it so
/// that the wall pairs carry the log law's stress, not 0.89 of it (cubic spline, h = 1.3 dx).
pub fn wall_shear_factor<const D: usize>(kernel: &Kernel, dx: f32, close_pair: f32) -> f32 {
    let eps = close_pair * kernel.h;
    let sum = lattice_sum::<D>(kernel, dx, |x0, r| {
        let n = (x0 / dx).round();
        if n < 1.0 {
            return 0.0;
        }
        n as f64 * -(kernel.derivative(r) as f64) / (r + eps) as f64
    });
    2.0 * dx * dx * sum
}

#[cfg(test)]
mod tests {
    //! Contract: the lattice sums are the numbers the docs quote (worked independently in
    //! Python from the kernel's polynomial: cubic spline, h = 1.3 dx), and the moment tends to
    //! one as h/dx grows (the sum tends to the integral, which is exactly the identity).
    use super::*;
    use crate::core::kernel::KernelKind;

    #[test]
    fn cubic_spline_lattice_moments_at_h_1_3_dx() {
        let dx = 0.01;
        let k2 = Kernel::new(KernelKind::CubicSpline, 2, 1.3 * dx);
        let k3 = Kernel::new(KernelKind::CubicSpline, 3, 1.3 * dx);
        assert!((lattice_moment::<2>(&k2, dx) - 1.010543).abs() < 2e-5);
        assert!((lattice_moment::<3>(&k3, dx) - 0.993484).abs() < 2e-5);
        assert!((lattice_sigma::<2>(&k2, dx) - 0.999947).abs() < 2e-5);
        assert!((lattice_sigma::<3>(&k3, dx) - 0.997262).abs() < 2e-5);
    }

    #[test]
    fn a_no_slip_wall_carries_0_89_of_the_linear_profile_stress() {
        // Worked independently in Python (the pair sum of the doc comment): 0.891564 (2D),
        // 0.895309 (3D), with the viscous term's ε = 0.01 h.
        let dx = 0.01;
        let k2 = Kernel::new(KernelKind::CubicSpline, 2, 1.3 * dx);
        let k3 = Kernel::new(KernelKind::CubicSpline, 3, 1.3 * dx);
        assert!((wall_shear_factor::<2>(&k2, dx, 0.01) - 0.891564).abs() < 2e-5);
        assert!((wall_shear_factor::<3>(&k3, dx, 0.01) - 0.895309).abs() < 2e-5);
    }

    #[test]
    fn one_d_cubic_spline_at_h_2_dx_is_exactly_one() {
        let k = Kernel::new(KernelKind::CubicSpline, 1, 0.005);
        assert_eq!(lattice_moment::<1>(&k, 0.0025), 1.0);
    }

    #[test]
    fn moment_tends_to_one_for_a_wide_kernel() {
        let dx = 0.01;
        for d in [2usize, 3] {
            let k = Kernel::new(KernelKind::CubicSpline, d, 3.0 * dx);
            let m = if d == 2 {
                lattice_moment::<2>(&k, dx)
            } else {
                lattice_moment::<3>(&k, dx)
            };
            assert!((m - 1.0).abs() < 1e-3, "{d}D moment at h = 3 dx: {m}");
        }
    }
}
