//! The wider instruction sets, chosen at run time: a hot loop wrapped in [`run`] is compiled
//! twice more, with AVX2 and FMA and with AVX-512 besides, and runs in the widest form this CPU
//! has. The compiler never fuses a multiply and an add (Rust's float semantics forbid it), and
//! every operation is a correctly rounded IEEE one in any form, so all give the same bits.
//! `SLUICE_PORTABLE=1` forces the baseline form (and with it the list pair loops, not the lane
//! ones of src/core/lane_rates.rs), `SLUICE_AVX2=1` caps the choice at AVX2; tests/simd_paths.rs
//! runs scenes each way and compares the state hashes. Code that runs only in a wide form (the
//! lane passes) takes [`run_wide`] or [`run_avx2_form`] instead, and no baseline copy.

/// The instruction set [`run`] takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    Baseline,
    Avx2,
    Avx512,
}

impl Form {
    /// As `summary.json`'s `pair_loops` names it.
    pub fn name(self) -> &'static str {
        match self {
            Form::Baseline => "baseline",
            Form::Avx2 => "avx2+fma",
            Form::Avx512 => "avx512",
        }
    }
}

/// The widest form this CPU has, less what `SLUICE_PORTABLE` / `SLUICE_AVX2` rule out.
pub fn form() -> Form {
    static FORM: std::sync::OnceLock<Form> = std::sync::OnceLock::new();
    *FORM.get_or_init(|| {
        let set = |name: &str| std::env::var_os(name).is_some_and(|v| v != "0");
        #[cfg(target_arch = "x86_64")]
        {
            use std::is_x86_feature_detected as has;
            if set("SLUICE_PORTABLE") || !(has!("avx2") && has!("fma")) {
                Form::Baseline
            } else if !set("SLUICE_AVX2") && has!("avx512f") && has!("avx512vl") {
                Form::Avx512
            } else {
                Form::Avx2
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let _ = set;
            Form::Baseline
        }
    })
}

/// Whether [`run`] takes a wide form (AVX2 and FMA at least).
pub fn wide_path() -> bool {
    form() != Form::Baseline
}

/// Runs `f`, in the form [`form`] names: a wide one as [`run_wide`] runs it, else the baseline.
#[inline(always)]
pub fn run<R>(f: impl FnOnce() -> R) -> R {
    if wide_path() { run_wide(f) } else { f() }
}

/// Runs `f` in the widest form, for code that runs only where [`wide_path`] holds (the lane
/// passes and the cell groups they read, src/core/lane_rates/): [`run`] would compile a
/// baseline copy too, dead code that was a third of the crate's machine code and a good part of
/// its build time (docs/decisions.md).
#[inline(always)]
pub fn run_wide<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    match form() {
        // SAFETY: `form` found AVX-512 F and VL (and AVX2, FMA) on this CPU.
        Form::Avx512 => unsafe { run_avx512(f) },
        // SAFETY: `form` found AVX2 and FMA on this CPU.
        Form::Avx2 => unsafe { run_avx2(f) },
        Form::Baseline => panic!("lane code runs only where AVX2 and FMA do"),
    }
    #[cfg(not(target_arch = "x86_64"))]
    f()
}

/// Runs `f` in the AVX2 and FMA form alone, for code that runs only where [`wide_path`] holds
/// and needs no more: the one-neighbour lane turns, which run where AVX-512 does not (with
/// AVX-512 the turns take two neighbours) and in the lane tests.
#[inline(always)]
pub fn run_avx2_form<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        assert!(wide_path(), "lane code runs only where AVX2 and FMA do");
        // SAFETY: `form` found AVX2 and FMA on this CPU (it is not `Baseline`).
        unsafe { run_avx2(f) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    f()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,bmi1,bmi2,lzcnt,popcnt")]
unsafe fn run_avx2<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// The AVX-512 form: the same 256-bit lane code (src/core/lanes/x86.rs), with 32 vector
/// registers instead of 16, so the lane loops' two pairs in flight stay in registers.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma,bmi1,bmi2,lzcnt,popcnt")]
pub(crate) unsafe fn run_avx512<R>(f: impl FnOnce() -> R) -> R {
    f()
}
