//! [`F16`] and [`M16`]: one AVX-512 register holding a group's eight lanes twice over, one copy
//! against each of two neighbours, so that one instruction solves two pairs of every lane. On
//! this project's Zen 5 machine a 512-bit square root and division take the time of a 256-bit
//! one (docs/decisions.md), and those bound a lane iteration. The operations are the F8 ones
//! (x86.rs) on sixteen lanes, each the same correctly rounded IEEE operation as the scalar's;
//! `#[inline(always)]` wrappers of the intrinsics, so they may only run inside src/core/wide.rs's
//! AVX-512 form (AVX-512 F and VL found), where they inline into single instructions.

use super::{F8, Real, Turn};
use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Sixteen `f32` lanes: lanes 0–7 a group's eight against one neighbour, 8–15 against the next.
#[derive(Clone, Copy, Debug)]
pub struct F16(__m512);

/// Sixteen lane flags, bit k for lane k (what an AVX-512 compare gives).
#[derive(Clone, Copy, Debug)]
pub struct M16(__mmask16);

impl M16 {
    #[inline(always)]
    pub fn any(self) -> bool {
        self.0 != 0
    }

    /// Bit k set where lane k is.
    #[inline(always)]
    pub fn bits(self) -> u32 {
        self.0 as u32
    }
}

impl F16 {
    /// `lo` in lanes 0–7, `hi` in 8–15.
    #[inline(always)]
    pub fn join(lo: F8, hi: F8) -> F16 {
        // SAFETY: only run where AVX-512 F is (module note); 64-bit inserts are AVX-512 F.
        unsafe {
            let lo = _mm512_castps_pd(_mm512_castps256_ps512(lo.raw()));
            F16(_mm512_castpd_ps(_mm512_insertf64x4(
                lo,
                _mm256_castps_pd(hi.raw()),
                1,
            )))
        }
    }

    /// Lanes 0–7 and 8–15.
    #[inline(always)]
    pub fn halves(self) -> (F8, F8) {
        // SAFETY: as above.
        unsafe {
            let lo = _mm512_castps512_ps256(self.0);
            let hi = _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(self.0), 1));
            (F8::from_raw(lo), F8::from_raw(hi))
        }
    }

    #[inline(always)]
    pub fn to_array(self) -> [f32; 16] {
        let mut v = [0.0f32; 16];
        // SAFETY: as above; sixteen f32.
        unsafe { _mm512_storeu_ps(v.as_mut_ptr(), self.0) };
        v
    }

    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> f32) -> F16 {
        let mut v = [0.0f32; 16];
        for (k, x) in v.iter_mut().enumerate() {
            *x = f(k);
        }
        // SAFETY: as above; sixteen f32.
        F16(unsafe { _mm512_loadu_ps(v.as_ptr()) })
    }
}

macro_rules! lanewise {
    ($tr:ident, $f:ident, $intr:ident) => {
        impl $tr for F16 {
            type Output = F16;
            #[inline(always)]
            fn $f(self, o: F16) -> F16 {
                // SAFETY: as above.
                F16(unsafe { $intr(self.0, o.0) })
            }
        }
    };
}
lanewise!(Add, add, _mm512_add_ps);
lanewise!(Sub, sub, _mm512_sub_ps);
lanewise!(Mul, mul, _mm512_mul_ps);
lanewise!(Div, div, _mm512_div_ps);

impl Neg for F16 {
    type Output = F16;
    #[inline(always)]
    fn neg(self) -> F16 {
        // The sign bit flipped, as a scalar negation does (an integer xor: AVX-512 F has no
        // float one).
        // SAFETY: as above.
        unsafe {
            F16(_mm512_castsi512_ps(_mm512_xor_si512(
                _mm512_castps_si512(self.0),
                _mm512_set1_epi32(i32::MIN),
            )))
        }
    }
}

impl Real for F16 {
    type Mask = M16;
    #[inline(always)]
    fn splat(v: f32) -> Self {
        // SAFETY: as above.
        F16(unsafe { _mm512_set1_ps(v) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: as above.
        F16(unsafe { _mm512_sqrt_ps(self.0) })
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        // As F8's: maxps(o, self), and o where self is NaN.
        // SAFETY: as above.
        unsafe {
            let m = _mm512_max_ps(o.0, self.0);
            F16(_mm512_mask_blend_ps(
                _mm512_cmp_ps_mask(self.0, self.0, _CMP_UNORD_Q),
                m,
                o.0,
            ))
        }
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        // SAFETY: as above.
        unsafe {
            let m = _mm512_min_ps(o.0, self.0);
            F16(_mm512_mask_blend_ps(
                _mm512_cmp_ps_mask(self.0, self.0, _CMP_UNORD_Q),
                m,
                o.0,
            ))
        }
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M16 {
        // SAFETY: as above.
        M16(unsafe { _mm512_cmp_ps_mask(self.0, o.0, _CMP_LT_OQ) })
    }
    #[inline(always)]
    fn ge(self, o: Self) -> M16 {
        // SAFETY: as above.
        M16(unsafe { _mm512_cmp_ps_mask(self.0, o.0, _CMP_GE_OQ) })
    }
    #[inline(always)]
    fn select(m: M16, a: Self, b: Self) -> Self {
        // SAFETY: as above.
        F16(unsafe { _mm512_mask_blend_ps(m.0, b.0, a.0) })
    }
}

impl Turn for F16 {
    const NEIGHBOURS: usize = 2;
    #[inline(always)]
    fn own(v: F8) -> Self {
        F16::join(v, v)
    }
    #[inline(always)]
    fn of_two(a: f32, b: f32) -> Self {
        // Two broadcasts, the second into lanes 8–15 under a mask: from memory both are loads,
        // no shuffle (an insert of two 256-bit halves took one per value).
        // SAFETY: as above.
        unsafe {
            F16(_mm512_mask_mov_ps(
                _mm512_set1_ps(a),
                0xff00,
                _mm512_set1_ps(b),
            ))
        }
    }
    #[inline(always)]
    fn hits(a: u8, b: u8) -> M16 {
        M16(a as u16 | (b as u16) << 8)
    }
    #[inline(always)]
    fn add_in_order(acc: F8, t: Self) -> F8 {
        let (a, b) = t.halves();
        acc + a + b
    }
    /// Only where src/core/wide.rs's `form` is `Avx512`: the caller chooses `F16` there alone.
    #[inline(always)]
    fn run<R>(f: impl FnOnce() -> R) -> R {
        debug_assert_eq!(crate::core::wide::form(), crate::core::wide::Form::Avx512);
        // SAFETY: F16 is chosen only where `form` found AVX-512 F and VL (above).
        unsafe { crate::core::wide::run_avx512(f) }
    }
}
