//! Numbers a pair formula can be written over once: a plain `f32`, or [`F8`], eight of them side
//! by side (eight particles solving against the same neighbour). Every operation is the same
//! correctly rounded IEEE one in each lane as on a scalar, so a formula over `F8` gives, lane by
//! lane, the bits it gives over `f32`. On x86-64 an `F8` is one AVX register (`x86.rs`; used only
//! where src/core/wide.rs found AVX2, inside its AVX2 form, where the intrinsics inline); elsewhere
//! eight floats in an array (`portable.rs`). Left to the compiler, the array form vectorised one
//! pair loop and not the other (docs/decisions.md). With AVX-512, `F16` (`x86_512.rs`) holds a
//! group's eight lanes twice, against two neighbours, behind the same [`Real`] and [`Turn`].

#![allow(clippy::needless_range_loop)]

use std::ops::{Add, Div, Mul, Neg, Sub};

#[cfg(target_arch = "x86_64")]
mod x86;
#[cfg(target_arch = "x86_64")]
pub use x86::{F8, M8};
#[cfg(target_arch = "x86_64")]
mod x86_512;
#[cfg(target_arch = "x86_64")]
pub use x86_512::{F16, M16};

// Compiled into the x86-64 tests too, so both forms are checked here.
#[cfg(any(not(target_arch = "x86_64"), test))]
mod portable;
#[cfg(not(target_arch = "x86_64"))]
pub use portable::{F8, M8};

/// Arithmetic a pair formula needs. `Mask` is the per-lane outcome of a comparison.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    type Mask: Copy;
    fn splat(v: f32) -> Self;
    fn sqrt(self) -> Self;
    /// As `f32::max` (a NaN operand gives the other), lane by lane.
    fn max(self, o: Self) -> Self;
    /// As `f32::min`, lane by lane.
    fn min(self, o: Self) -> Self;
    fn lt(self, o: Self) -> Self::Mask;
    fn ge(self, o: Self) -> Self::Mask;
    /// `a` where `m` holds, else `b`; the other side's value never leaks (a NaN there is dropped).
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
}

impl Real for f32 {
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f32) -> Self {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f32::sqrt(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        f32::max(self, o)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        f32::min(self, o)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline(always)]
    fn ge(self, o: Self) -> bool {
        self >= o
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
}

/// `[f(0), f(1), …]`, inlined always: `std::array::from_fn` and `map` are left out of line in a
/// large loop body, and a call out of it runs in the baseline instruction set.
#[inline(always)]
pub fn lanes_of<T: Real, const N: usize>(mut f: impl FnMut(usize) -> T) -> [T; N] {
    let mut a = [T::splat(0.0); N];
    for k in 0..N {
        a[k] = f(k);
    }
    a
}

/// Lanes in an [`F8`].
pub const LANES: usize = 8;

/// The vector one turn of a Riemann lane loop computes in: a group's eight lanes against one
/// neighbour ([`F8`]) or, with AVX-512, against two side by side (`F16`, lanes 0–7 the first
/// neighbour's pairs, 8–15 the second's). Each lane's sums still take its pairs one at a time in
/// list order ([`Turn::add_in_order`]), so either gives the same bits.
pub trait Turn: Real {
    /// Neighbours a turn takes.
    const NEIGHBOURS: usize;
    /// Each lane's own value, in every neighbour's copy of the lanes.
    fn own(v: F8) -> Self;
    /// `a` (the first neighbour's value) in its copy, `b` in the second's (ignored by [`F8`]).
    fn of_two(a: f32, b: f32) -> Self;
    /// The lanes whose lists hold the first neighbour (bit k: lane k), and the second's.
    fn hits(a: u8, b: u8) -> Self::Mask;
    /// `acc + t`, one neighbour's copy of the lanes after the other, in list order.
    fn add_in_order(acc: F8, t: Self) -> F8;
    /// Runs `f` in an instruction-set form that has this vector (src/core/wide.rs).
    fn run<R>(f: impl FnOnce() -> R) -> R;
}

impl Turn for F8 {
    const NEIGHBOURS: usize = 1;
    #[inline(always)]
    fn own(v: F8) -> Self {
        v
    }
    #[inline(always)]
    fn of_two(a: f32, _: f32) -> Self {
        F8::splat(a)
    }
    #[inline(always)]
    fn hits(a: u8, _: u8) -> M8 {
        M8::from_bits(a)
    }
    #[inline(always)]
    fn add_in_order(acc: F8, t: Self) -> F8 {
        acc + t
    }
    /// Only where src/core/wide.rs's `form` is not `Baseline` (the lane passes' condition):
    /// the AVX2 form alone, since with AVX-512 the passes take `F16`'s two neighbours a turn.
    #[inline(always)]
    fn run<R>(f: impl FnOnce() -> R) -> R {
        super::wide::run_avx2_form(f)
    }
}

#[cfg(test)]
mod tests {
    //! Contract: each lane of an `F8` operation is bit for bit the scalar operation on that
    //! lane's values, signed zeros, NaNs and infinities included (the reason a lane pass can
    //! promise the scalar pass's bits), the values hidden from constant folding; the AVX form
    //! and the array form (aarch64's, compiled here too). Broken once: the AVX `max` without its
    //! NaN blend → the NaN lanes differ.
    use super::*;
    use std::hint::black_box;

    const VALUES: [f32; 8] = [
        0.0,
        -0.0,
        1.5,
        -2.25,
        f32::NAN,
        f32::INFINITY,
        1e-40,
        -3.0e38,
    ];

    /// Runs the lane-by-lane comparison for one form of `F8`/`M8`.
    macro_rules! compare {
        ($f8:ty, $m8:ty) => {{
            type F = $f8;
            type M = $m8;
            let av = black_box(VALUES);
            let a = F::from_fn(|k| av[k]);
            for shift in 0..LANES {
                let bv: [f32; LANES] =
                    black_box(std::array::from_fn(|k| VALUES[(k + shift) % LANES]));
                let b = F::from_fn(|k| bv[k]);
                let same = |x: F, f: &dyn Fn(f32, f32) -> f32| {
                    let x = x.to_array();
                    for k in 0..LANES {
                        let want = f(black_box(av[k]), black_box(bv[k]));
                        let (l, r) = (av[k], bv[k]);
                        assert_eq!(x[k].to_bits(), want.to_bits(), "lane {k}: {l} {r}");
                    }
                };
                same(a + b, &|x, y| x + y);
                same(a - b, &|x, y| x - y);
                same(a * b, &|x, y| x * y);
                same(a / b, &|x, y| x / y);
                same(Real::max(a, b), &|x, y| x.max(y));
                same(Real::min(a, b), &|x, y| x.min(y));
                same(Real::sqrt(a), &|x, _| x.sqrt());
                same(F::select(a.lt(b), a, b), &|x, y| if x < y { x } else { y });
                same(F::select(a.ge(b), a, b), &|x, y| if x >= y { x } else { y });
                same(-a, &|x, _| -x);
            }
            let ids: [u32; LANES] = black_box([3, 9, 3, 0, 7, 3, 1, 2]);
            assert_eq!(M::ne_u32(&ids, 3).bits(), 0b1101_1010, "lanes holding 3 are not others");
            assert!(!M::from_fn(|_| false).any());
            assert!(M::from_fn(|k| k == 7).any());
            assert!(!M::from_fn(|k| k == 7).and(M::from_fn(|k| k < 7)).any());
            for bits in 0..=u8::MAX {
                assert_eq!(M::from_bits(black_box(bits)).bits(), bits as u32, "mask {bits:#b}");
            }
        }};
    }

    /// Each half of an `F16` operation is the `F8` operation on that half (and so the scalar
    /// one, above); a turn of two adds its halves in order.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn two_neighbour_lanes_match_the_eight_lane_operations_bit_for_bit() {
        if !(std::is_x86_feature_detected!("avx512f") && std::is_x86_feature_detected!("avx512vl"))
        {
            println!("no AVX-512 on this CPU: the two-neighbour turns do not run here");
            return;
        }
        let f8 = |v: [f32; LANES]| F8::from_fn(|k| black_box(v)[k]);
        let same = |x: F16, lo: F8, hi: F8| {
            let (x, want) = (x.to_array(), [lo.to_array(), hi.to_array()].concat());
            for k in 0..16 {
                assert_eq!(x[k].to_bits(), want[k].to_bits(), "lane {k}");
            }
        };
        for shift in 0..LANES {
            let v = |s: usize| -> [f32; LANES] { std::array::from_fn(|k| VALUES[(k + s) % LANES]) };
            let (a0, a1, b0, b1) = (f8(v(0)), f8(v(3)), f8(v(shift)), f8(v(shift + 5)));
            let (a, b) = (F16::join(a0, a1), F16::join(b0, b1));
            let (h0, h1) = a.halves();
            same(F16::join(h0, h1), a0, a1);
            same(a + b, a0 + b0, a1 + b1);
            same(a - b, a0 - b0, a1 - b1);
            same(a * b, a0 * b0, a1 * b1);
            same(a / b, a0 / b0, a1 / b1);
            same(-a, -a0, -a1);
            same(Real::sqrt(a), Real::sqrt(a0), Real::sqrt(a1));
            same(Real::max(a, b), Real::max(a0, b0), Real::max(a1, b1));
            same(Real::min(a, b), Real::min(a0, b0), Real::min(a1, b1));
            same(
                F16::select(a.lt(b), a, b),
                F8::select(a0.lt(b0), a0, b0),
                F8::select(a1.lt(b1), a1, b1),
            );
            same(
                F16::select(a.ge(b), a, b),
                F8::select(a0.ge(b0), a0, b0),
                F8::select(a1.ge(b1), a1, b1),
            );
            let (x, y) = (black_box(VALUES[shift]), black_box(VALUES[(shift + 1) % LANES]));
            same(F16::of_two(x, y), F8::splat(x), F8::splat(y));
            same(F16::own(a0), a0, a0);
            let acc = Turn::add_in_order(b0, a);
            let want = b0 + a0 + a1;
            for (k, (x, w)) in acc.to_array().iter().zip(want.to_array()).enumerate() {
                assert_eq!(x.to_bits(), w.to_bits(), "sum, lane {k}");
            }
        }
        for bits in [0u8, 1, 0x80, 0xa5, 0xff] {
            let m = <F16 as Turn>::hits(black_box(bits), black_box(!bits));
            assert_eq!(m.bits(), bits as u32 | ((!bits) as u32) << 8, "hits {bits:#b}");
            assert_eq!(m.any(), true);
        }
        assert!(!<F16 as Turn>::hits(0, 0).any());
    }

    #[test]
    fn lanes_match_the_scalar_operations_bit_for_bit() {
        compare!(portable::F8, portable::M8);
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            compare!(F8, M8);
        }
    }
}
