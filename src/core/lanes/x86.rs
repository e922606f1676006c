//! [`F8`] and [`M8`] as AVX registers. The operations are `#[inline(always)]` wrappers of the
//! intrinsics: inlined into a function compiled with AVX2 (src/core/wide.rs's), they become
//! single instructions; anywhere else they are calls, so they may only run where AVX2 was found.

use super::{LANES, Real};
use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Eight `f32` lanes in one 256-bit register.
#[derive(Clone, Copy, Debug)]
pub struct F8(__m256);

/// Eight lane flags, all ones or all zeros each (what a vector compare gives).
#[derive(Clone, Copy, Debug)]
pub struct M8(__m256);

impl M8 {
    #[inline(always)]
    pub fn and(self, o: M8) -> M8 {
        // SAFETY: only run where AVX2 is (module note).
        M8(unsafe { _mm256_and_ps(self.0, o.0) })
    }

    #[inline(always)]
    pub fn from_fn(f: impl Fn(usize) -> bool) -> M8 {
        let mut m = [0u32; LANES];
        for (k, v) in m.iter_mut().enumerate() {
            *v = if f(k) { u32::MAX } else { 0 };
        }
        // SAFETY: as above; the array holds eight u32.
        M8(unsafe { _mm256_castsi256_ps(_mm256_loadu_si256(m.as_ptr().cast())) })
    }

    /// Lane k set where bit k of `bits` is.
    #[inline(always)]
    pub fn from_bits(bits: u8) -> M8 {
        // SAFETY: as above.
        unsafe {
            let bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
            let has = _mm256_and_si256(_mm256_set1_epi32(bits as i32), bit);
            M8(_mm256_castsi256_ps(_mm256_cmpeq_epi32(has, bit)))
        }
    }

    /// Lanes whose id is not `j`.
    #[inline(always)]
    pub fn ne_u32(ids: &[u32; LANES], j: u32) -> M8 {
        // SAFETY: as above.
        unsafe {
            let v = _mm256_loadu_si256(ids.as_ptr().cast());
            let eq = _mm256_cmpeq_epi32(v, _mm256_set1_epi32(j as i32));
            M8(_mm256_castsi256_ps(_mm256_xor_si256(
                eq,
                _mm256_set1_epi32(-1),
            )))
        }
    }

    #[inline(always)]
    pub fn any(self) -> bool {
        // SAFETY: as above.
        unsafe { _mm256_movemask_ps(self.0) != 0 }
    }

    /// Bit k set where lane k is.
    pub fn bits(self) -> u32 {
        // SAFETY: as above.
        unsafe { _mm256_movemask_ps(self.0) as u32 }
    }
}

impl F8 {
    /// The register (for x86_512.rs's F16).
    #[inline(always)]
    pub(super) fn raw(self) -> __m256 {
        self.0
    }

    #[inline(always)]
    pub(super) fn from_raw(v: __m256) -> F8 {
        F8(v)
    }

    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> f32) -> F8 {
        let mut v = [0.0f32; LANES];
        for (k, x) in v.iter_mut().enumerate() {
            *x = f(k);
        }
        // SAFETY: as above; eight f32.
        F8(unsafe { _mm256_loadu_ps(v.as_ptr()) })
    }

    #[inline(always)]
    pub fn to_array(self) -> [f32; LANES] {
        let mut v = [0.0f32; LANES];
        // SAFETY: as above; eight f32.
        unsafe { _mm256_storeu_ps(v.as_mut_ptr(), self.0) };
        v
    }
}

macro_rules! lanewise {
    ($tr:ident, $f:ident, $intr:ident) => {
        impl $tr for F8 {
            type Output = F8;
            #[inline(always)]
            fn $f(self, o: F8) -> F8 {
                // SAFETY: as above.
                F8(unsafe { $intr(self.0, o.0) })
            }
        }
    };
}
lanewise!(Add, add, _mm256_add_ps);
lanewise!(Sub, sub, _mm256_sub_ps);
lanewise!(Mul, mul, _mm256_mul_ps);
lanewise!(Div, div, _mm256_div_ps);

impl Neg for F8 {
    type Output = F8;
    #[inline(always)]
    fn neg(self) -> F8 {
        // The sign bit flipped, as a scalar negation does.
        // SAFETY: as above.
        F8(unsafe { _mm256_xor_ps(self.0, _mm256_set1_ps(-0.0)) })
    }
}

impl Real for F8 {
    type Mask = M8;
    #[inline(always)]
    fn splat(v: f32) -> Self {
        // SAFETY: as above.
        F8(unsafe { _mm256_set1_ps(v) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: as above.
        F8(unsafe { _mm256_sqrt_ps(self.0) })
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        // `f32::max` as the compiler lowers it: maxps(o, self) (o where o > self, else self),
        // and o where self is NaN.
        // SAFETY: as above.
        unsafe {
            let m = _mm256_max_ps(o.0, self.0);
            F8(_mm256_blendv_ps(
                m,
                o.0,
                _mm256_cmp_ps(self.0, self.0, _CMP_UNORD_Q),
            ))
        }
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        // SAFETY: as above.
        unsafe {
            let m = _mm256_min_ps(o.0, self.0);
            F8(_mm256_blendv_ps(
                m,
                o.0,
                _mm256_cmp_ps(self.0, self.0, _CMP_UNORD_Q),
            ))
        }
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M8 {
        // SAFETY: as above.
        M8(unsafe { _mm256_cmp_ps(self.0, o.0, _CMP_LT_OQ) })
    }
    #[inline(always)]
    fn ge(self, o: Self) -> M8 {
        // SAFETY: as above.
        M8(unsafe { _mm256_cmp_ps(self.0, o.0, _CMP_GE_OQ) })
    }
    #[inline(always)]
    fn select(m: M8, a: Self, b: Self) -> Self {
        // SAFETY: as above.
        F8(unsafe { _mm256_blendv_ps(b.0, a.0, m.0) })
    }
}
