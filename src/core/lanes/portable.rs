//! [`F8`] and [`M8`] as arrays, for targets without the AVX form: the same operations lane by
//! lane, left to the compiler to vectorise.

#![allow(clippy::needless_range_loop)]

use super::{LANES, Real};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Eight `f32` lanes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct F8([f32; LANES]);

/// Eight lane flags.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct M8([bool; LANES]);

impl M8 {
    #[inline(always)]
    pub fn and(mut self, o: M8) -> M8 {
        for k in 0..LANES {
            self.0[k] &= o.0[k];
        }
        self
    }

    #[inline(always)]
    pub fn from_fn(f: impl Fn(usize) -> bool) -> M8 {
        let mut m = M8([false; LANES]);
        for k in 0..LANES {
            m.0[k] = f(k);
        }
        m
    }

    /// Lane k set where bit k of `bits` is.
    #[inline(always)]
    pub fn from_bits(bits: u8) -> M8 {
        M8::from_fn(|k| bits >> k & 1 == 1)
    }

    /// Lanes whose id is not `j`.
    #[inline(always)]
    pub fn ne_u32(ids: &[u32; LANES], j: u32) -> M8 {
        M8::from_fn(|k| ids[k] != j)
    }

    #[inline(always)]
    pub fn any(self) -> bool {
        self.0.iter().any(|&b| b)
    }

    /// Bit k set where lane k is.
    pub fn bits(self) -> u32 {
        (0..LANES).map(|k| (self.0[k] as u32) << k).sum()
    }
}

impl F8 {
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> f32) -> F8 {
        let mut v = [0.0; LANES];
        for k in 0..LANES {
            v[k] = f(k);
        }
        F8(v)
    }

    #[inline(always)]
    pub fn to_array(self) -> [f32; LANES] {
        self.0
    }
}

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for F8 {
            type Output = F8;
            #[inline(always)]
            fn $f(self, o: F8) -> F8 {
                F8::from_fn(|k| self.0[k] $op o.0[k])
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl Neg for F8 {
    type Output = F8;
    #[inline(always)]
    fn neg(self) -> F8 {
        F8::from_fn(|k| -self.0[k])
    }
}

impl Real for F8 {
    type Mask = M8;
    #[inline(always)]
    fn splat(v: f32) -> Self {
        F8([v; LANES])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F8::from_fn(|k| self.0[k].sqrt())
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        F8::from_fn(|k| f32::max(self.0[k], o.0[k]))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        F8::from_fn(|k| f32::min(self.0[k], o.0[k]))
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M8 {
        M8::from_fn(|k| self.0[k] < o.0[k])
    }
    #[inline(always)]
    fn ge(self, o: Self) -> M8 {
        M8::from_fn(|k| self.0[k] >= o.0[k])
    }
    #[inline(always)]
    fn select(m: M8, a: Self, b: Self) -> Self {
        F8::from_fn(|k| if m.0[k] { a.0[k] } else { b.0[k] })
    }
}
