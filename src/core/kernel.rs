//! Smoothing kernels W(r, h) with support radius 2h: the cubic spline of the seed paper (eq. 6)
//! and Wendland C2, with their radial derivatives dW/dr.

use super::lanes::Real;
use serde::{Deserialize, Serialize};
use std::f32::consts::PI;

/// Which kernel a scene uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum KernelKind {
    /// M4 cubic B-spline, the seed paper's eq. 6.
    #[default]
    CubicSpline,
    /// Wendland C2 (1D: the C2 member of the 1D family), no pairing instability at large h/dx.
    WendlandC2,
}

/// A kernel at a fixed smoothing length, with its normalisation folded in.
#[derive(Clone, Copy, Debug)]
pub struct Kernel {
    pub kind: KernelKind,
    pub h: f32,
    inv_h: f32,
    /// Normalisation α_d, already divided by h^d.
    alpha: f32,
    /// The 1D Wendland C2 is a different polynomial from the 2D/3D one.
    one_d: bool,
    dim: u8,
}

impl Kernel {
    /// Builds the kernel for dimension `dim` (1, 2 or 3) and smoothing length `h`.
    pub fn new(kind: KernelKind, dim: usize, h: f32) -> Self {
        let hd = h.powi(dim as i32);
        let alpha = match (kind, dim) {
            (KernelKind::CubicSpline, 1) => 1.0 / h,
            (KernelKind::CubicSpline, 2) => 15.0 / (7.0 * PI * hd),
            (KernelKind::CubicSpline, 3) => 3.0 / (2.0 * PI * hd),
            (KernelKind::WendlandC2, 1) => 5.0 / (8.0 * h),
            (KernelKind::WendlandC2, 2) => 7.0 / (4.0 * PI * hd),
            (KernelKind::WendlandC2, 3) => 21.0 / (16.0 * PI * hd),
            _ => panic!("kernel dimension must be 1, 2 or 3, got {dim}"),
        };
        Self {
            kind,
            h,
            inv_h: 1.0 / h,
            alpha,
            one_d: dim == 1,
            dim: dim as u8,
        }
    }

    /// The same kernel at smoothing length `h` (a particle's own h under an adaptive smoothing
    /// length): W(r, h) = (h₀/h)^d W(r h₀/h, h₀), so only the scale factors change.
    #[inline]
    pub fn with_h(&self, h: f32) -> Self {
        let ratio = self.h / h;
        Self {
            h,
            inv_h: 1.0 / h,
            alpha: self.alpha * ratio.powi(self.dim as i32),
            ..*self
        }
    }

    /// This kernel with its kind and dimension restated as `kind` and `dim`, which must be its
    /// own: a caller that names them as constants lets the compiler drop the matches on them
    /// (src/core/lane_rates/pins.rs).
    #[inline(always)]
    pub(crate) fn restated(&self, kind: KernelKind, dim: usize) -> Self {
        debug_assert!(self.kind == kind && self.dim as usize == dim);
        Self {
            kind,
            one_d: dim == 1,
            dim: dim as u8,
            ..*self
        }
    }

    /// ∂W/∂h at fixed r: −(d W + r ∂W/∂r)/h (W depends on r and h only through q = r/h and the
    /// 1/h^d normalisation). The grad-h terms of an adaptive smoothing length are sums of it.
    #[inline]
    pub fn dh(&self, r: f32) -> f32 {
        -(self.dim as f32 * self.value(r) + r * self.derivative(r)) * self.inv_h
    }

    /// The normalisation α_d/h^d folded into [`Self::value`] (for a device that evaluates the
    /// same polynomials).
    pub fn normalisation(&self) -> f32 {
        self.alpha
    }

    /// Support radius (the kernel is zero beyond it).
    #[inline]
    pub fn support(&self) -> f32 {
        2.0 * self.h
    }

    /// W(r).
    #[inline]
    pub fn value(&self, r: f32) -> f32 {
        self.value_of(r)
    }

    /// W(r) over one distance or eight side by side, the pieces selected as in [`Self::slope`].
    #[inline(always)]
    pub fn value_of<T: Real>(&self, r: T) -> T {
        let k = T::splat;
        let q = r * k(self.inv_h);
        match self.kind {
            KernelKind::CubicSpline => {
                let inner = k(2.0 / 3.0) - q * q + k(0.5) * q * q * q;
                let t = k(2.0) - q;
                let outer = t * t * t / k(6.0);
                let w = T::select(q.lt(k(1.0)), inner, T::select(q.lt(k(2.0)), outer, k(0.0)));
                k(self.alpha) * w
            }
            KernelKind::WendlandC2 => {
                let t = k(1.0) - k(0.5) * q;
                let w = if self.one_d {
                    // 1D: (1 - q/2)^3 (1.5 q + 1)
                    k(self.alpha) * t * t * t * (k(1.5) * q + k(1.0))
                } else {
                    // 2D/3D: (1 - q/2)^4 (2 q + 1)
                    k(self.alpha) * t * t * t * t * (k(2.0) * q + k(1.0))
                };
                T::select(q.ge(k(2.0)), k(0.0), w)
            }
        }
    }

    /// dW/dr (never positive).
    #[inline]
    pub fn derivative(&self, r: f32) -> f32 {
        self.slope(r)
    }

    /// dW/dr over one distance or eight side by side (src/core/lanes.rs): the pieces are
    /// selected, not branched to, so each lane takes the operations a scalar call takes.
    #[inline(always)]
    pub fn slope<T: Real>(&self, r: T) -> T {
        let k = T::splat;
        let q = r * k(self.inv_h);
        match self.kind {
            KernelKind::CubicSpline => {
                let inner = k(-2.0) * q + k(1.5) * q * q;
                let t = k(2.0) - q;
                let outer = k(-0.5) * t * t;
                let dw = T::select(q.lt(k(1.0)), inner, T::select(q.lt(k(2.0)), outer, k(0.0)));
                k(self.alpha) * dw * k(self.inv_h)
            }
            KernelKind::WendlandC2 => {
                let t = k(1.0) - k(0.5) * q;
                let dw = if self.one_d {
                    // d/dq [(1-q/2)^3 (1.5q+1)] = -1.5 (1-q/2)^2 (1.5q+1) + 1.5 (1-q/2)^3 = -3 q (1-q/2)^2
                    k(self.alpha) * (k(-3.0) * q * t * t) * k(self.inv_h)
                } else {
                    // d/dq [(1-q/2)^4 (2q+1)] = -5 q (1-q/2)^3
                    k(self.alpha) * (k(-5.0) * q * t * t * t) * k(self.inv_h)
                };
                T::select(q.ge(k(2.0)), k(0.0), dw)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Numerical radial integral of W over all space in `dim` dimensions.
    fn integral(k: &Kernel, dim: usize) -> f64 {
        let n = 20_000;
        let dr = k.support() as f64 / n as f64;
        (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                let shell = match dim {
                    1 => 2.0,
                    2 => 2.0 * std::f64::consts::PI * r,
                    _ => 4.0 * std::f64::consts::PI * r * r,
                };
                k.value(r as f32) as f64 * shell * dr
            })
            .sum()
    }

    #[test]
    fn kernels_integrate_to_one_and_derivative_matches_finite_difference() {
        for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
            for dim in 1..=3 {
                let k = Kernel::new(kind, dim, 0.013);
                let m = integral(&k, dim);
                assert!((m - 1.0).abs() < 1e-4, "{kind:?} {dim}D integrates to {m}");
                for i in 1..40 {
                    let r = k.support() * i as f32 / 40.0;
                    let eps = 1e-6;
                    let fd =
                        (k.value(r + eps) as f64 - k.value(r - eps) as f64) / (2.0 * eps as f64);
                    let dw = k.derivative(r) as f64;
                    assert!(dw <= 0.0);
                    let scale = k.derivative(0.5 * k.h).abs() as f64;
                    assert!(
                        (fd - dw).abs() < 2e-3 * scale,
                        "{kind:?} {dim}D r={r}: fd {fd} vs {dw}"
                    );
                }
                assert_eq!(k.value(k.support() * 1.0001), 0.0);
                // with_h is the kernel built at that h, and dh its finite difference in h.
                let h2 = 0.017;
                let (k2, fresh) = (k.with_h(h2), Kernel::new(kind, dim, h2));
                for i in 1..40 {
                    let r = k2.support() * i as f32 / 40.0;
                    let scale = fresh.value(0.0);
                    assert!((k2.value(r) - fresh.value(r)).abs() < 1e-5 * scale);
                    let eps = 1e-5;
                    let fd = (k.with_h(h2 + eps).value(r) as f64
                        - k.with_h(h2 - eps).value(r) as f64)
                        / (2.0 * eps as f64);
                    assert!(
                        (fd - k2.dh(r) as f64).abs() < 3e-3 * scale as f64 / h2 as f64,
                        "{kind:?} {dim}D r={r}: dW/dh fd {fd} vs {}",
                        k2.dh(r)
                    );
                }
            }
        }
    }
}
