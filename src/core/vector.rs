//! Fixed-size vectors and matrices over `f32`, generic in the dimension `D` (1, 2 or 3).
//!
//! One type for every dimension keeps the scheme a single code path: the compiler unrolls the
//! `[f32; D]` loops, so the 2D and 3D builds are as fast as hand-written `Vec2`/`Vec3` code.

// Index loops over 0..D read as the maths they implement; the macro spells out `a = a op b`
// for both the binary and the assigning operator.
#![allow(clippy::needless_range_loop, clippy::assign_op_pattern)]

use std::ops::{Add, AddAssign, Div, Index, IndexMut, Mul, MulAssign, Neg, Sub, SubAssign};

/// A `D`-dimensional vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vect<const D: usize>(pub [f32; D]);

impl<const D: usize> Vect<D> {
    /// The components padded with zeros to three (the dimension-free form of front ends).
    #[inline]
    pub fn padded(self) -> [f32; 3] {
        let mut out = [0.0; 3];
        out[..D].copy_from_slice(&self.0);
        out
    }

    pub const ZERO: Self = Self([0.0; D]);

    #[inline]
    pub fn splat(v: f32) -> Self {
        Self([v; D])
    }

    /// Builds a vector from a slice, ignoring components beyond `D` and padding with zeros.
    pub fn from_slice(s: &[f64]) -> Self {
        let mut out = [0.0; D];
        for (o, v) in out.iter_mut().zip(s) {
            *o = *v as f32;
        }
        Self(out)
    }

    #[inline]
    pub fn dot(self, o: Self) -> f32 {
        let mut s = 0.0;
        for k in 0..D {
            s += self.0[k] * o.0[k];
        }
        s
    }

    #[inline]
    pub fn norm_squared(self) -> f32 {
        self.dot(self)
    }

    #[inline]
    pub fn norm(self) -> f32 {
        self.norm_squared().sqrt()
    }

    #[inline]
    pub fn is_finite(self) -> bool {
        self.0.iter().all(|v| v.is_finite())
    }

    /// Outer product `self ⊗ o` (row `a`, column `b` is `self[a]·o[b]`).
    #[inline]
    pub fn outer(self, o: Self) -> Mat<D> {
        let mut m = Mat::ZERO;
        for a in 0..D {
            for b in 0..D {
                m.0[a][b] = self.0[a] * o.0[b];
            }
        }
        m
    }

    pub fn min_by_component(self, o: Self) -> Self {
        let mut out = self;
        for k in 0..D {
            out.0[k] = out.0[k].min(o.0[k]);
        }
        out
    }

    pub fn max_by_component(self, o: Self) -> Self {
        let mut out = self;
        for k in 0..D {
            out.0[k] = out.0[k].max(o.0[k]);
        }
        out
    }

    /// Components as `f64`, padded to three (the layout VTK and CSV writers want).
    pub fn to_xyz(self) -> [f64; 3] {
        let mut out = [0.0; 3];
        for k in 0..D.min(3) {
            out[k] = self.0[k] as f64;
        }
        out
    }
}

impl<const D: usize> Default for Vect<D> {
    fn default() -> Self {
        Self::ZERO
    }
}

impl<const D: usize> Index<usize> for Vect<D> {
    type Output = f32;
    #[inline]
    fn index(&self, i: usize) -> &f32 {
        &self.0[i]
    }
}

impl<const D: usize> IndexMut<usize> for Vect<D> {
    #[inline]
    fn index_mut(&mut self, i: usize) -> &mut f32 {
        &mut self.0[i]
    }
}

macro_rules! componentwise {
    ($trait:ident, $fn:ident, $op:tt, $assign_trait:ident, $assign_fn:ident) => {
        impl<const D: usize> $trait for Vect<D> {
            type Output = Self;
            #[inline]
            fn $fn(mut self, o: Self) -> Self {
                for k in 0..D {
                    self.0[k] = self.0[k] $op o.0[k];
                }
                self
            }
        }
        impl<const D: usize> $assign_trait for Vect<D> {
            #[inline]
            fn $assign_fn(&mut self, o: Self) {
                for k in 0..D {
                    self.0[k] = self.0[k] $op o.0[k];
                }
            }
        }
    };
}
componentwise!(Add, add, +, AddAssign, add_assign);
componentwise!(Sub, sub, -, SubAssign, sub_assign);

impl<const D: usize> Mul<f32> for Vect<D> {
    type Output = Self;
    #[inline]
    fn mul(mut self, s: f32) -> Self {
        for k in 0..D {
            self.0[k] *= s;
        }
        self
    }
}

impl<const D: usize> Mul<Vect<D>> for f32 {
    type Output = Vect<D>;
    #[inline]
    fn mul(self, v: Vect<D>) -> Vect<D> {
        v * self
    }
}

impl<const D: usize> MulAssign<f32> for Vect<D> {
    #[inline]
    fn mul_assign(&mut self, s: f32) {
        for k in 0..D {
            self.0[k] *= s;
        }
    }
}

impl<const D: usize> Div<f32> for Vect<D> {
    type Output = Self;
    #[inline]
    fn div(self, s: f32) -> Self {
        self * (1.0 / s)
    }
}

impl<const D: usize> Neg for Vect<D> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self * -1.0
    }
}

/// A `D×D` matrix, row-major.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mat<const D: usize>(pub [[f32; D]; D]);

impl<const D: usize> Default for Mat<D> {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl<const D: usize> Mat<D> {
    pub const ZERO: Self = Self([[0.0; D]; D]);
    pub const IDENTITY: Self = {
        let mut m = [[0.0; D]; D];
        let mut k = 0;
        while k < D {
            m[k][k] = 1.0;
            k += 1;
        }
        Self(m)
    };

    #[inline]
    pub fn mul_vec(&self, v: Vect<D>) -> Vect<D> {
        let mut out = [0.0; D];
        for a in 0..D {
            let mut s = 0.0;
            for b in 0..D {
                s += self.0[a][b] * v.0[b];
            }
            out[a] = s;
        }
        Vect(out)
    }

    pub fn determinant(&self) -> f32 {
        let m = &self.0;
        match D {
            1 => m[0][0],
            2 => m[0][0] * m[1][1] - m[0][1] * m[1][0],
            3 => {
                m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                    - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                    + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
            }
            _ => unreachable!("Sluice supports dimensions 1 to 3"),
        }
    }

    /// Inverse by cofactors; `None` when the matrix is singular.
    pub fn inverse(&self) -> Option<Self> {
        let det = self.determinant();
        if !det.is_finite() || det.abs() < 1e-12 {
            return None;
        }
        let m = &self.0;
        let inv_det = 1.0 / det;
        let mut out = Self::ZERO;
        match D {
            1 => out.0[0][0] = inv_det,
            2 => {
                out.0[0][0] = m[1][1] * inv_det;
                out.0[0][1] = -m[0][1] * inv_det;
                out.0[1][0] = -m[1][0] * inv_det;
                out.0[1][1] = m[0][0] * inv_det;
            }
            3 => {
                for a in 0..3 {
                    for b in 0..3 {
                        // Cofactor of (b, a) gives the adjugate's (a, b) entry.
                        let (r0, r1) = ((b + 1) % 3, (b + 2) % 3);
                        let (c0, c1) = ((a + 1) % 3, (a + 2) % 3);
                        out.0[a][b] = (m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]) * inv_det;
                    }
                }
            }
            _ => unreachable!("Sluice supports dimensions 1 to 3"),
        }
        Some(out)
    }

    pub fn is_finite(&self) -> bool {
        self.0.iter().all(|r| r.iter().all(|v| v.is_finite()))
    }
}

impl<const D: usize> Add for Mat<D> {
    type Output = Self;
    fn add(mut self, o: Self) -> Self {
        for a in 0..D {
            for b in 0..D {
                self.0[a][b] += o.0[a][b];
            }
        }
        self
    }
}

impl<const D: usize> AddAssign for Mat<D> {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<const D: usize> Mul<f32> for Mat<D> {
    type Output = Self;
    fn mul(mut self, s: f32) -> Self {
        for row in self.0.iter_mut() {
            for v in row.iter_mut() {
                *v *= s;
            }
        }
        self
    }
}

impl<const D: usize> Mul for Mat<D> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let mut out = Self::ZERO;
        for a in 0..D {
            for b in 0..D {
                let mut s = 0.0;
                for k in 0..D {
                    s += self.0[a][k] * o.0[k][b];
                }
                out.0[a][b] = s;
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_times_matrix_is_identity_in_every_dimension() {
        fn check<const D: usize>() {
            let mut m = Mat::<D>::IDENTITY * 2.0;
            for a in 0..D {
                for b in 0..D {
                    m.0[a][b] += 0.1 * (a as f32 + 1.0) * (b as f32 + 0.5);
                }
            }
            let p = m * m.inverse().unwrap();
            for a in 0..D {
                for b in 0..D {
                    let want = if a == b { 1.0 } else { 0.0 };
                    assert!(
                        (p.0[a][b] - want).abs() < 1e-5,
                        "D={D} ({a},{b}) = {}",
                        p.0[a][b]
                    );
                }
            }
        }
        check::<1>();
        check::<2>();
        check::<3>();
    }
}
