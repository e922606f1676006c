//! The wider instruction set, chosen at run time: a hot loop wrapped in [`run`] is compiled a
//! second time with AVX2 and FMA enabled and runs that way on a CPU that has them. The compiler
//! never fuses a multiply and an add (Rust's float semantics forbid it), and every operation is
//! a correctly rounded IEEE one in either form, so both give the same bits; `SLUICE_PORTABLE=1`
//! forces the baseline form (tests/simd_paths.rs runs a scene both ways and compares the state
//! hashes).

/// Whether [`run`] takes the wide form: AVX2 and FMA on this CPU, and `SLUICE_PORTABLE` not set
/// (or `0`).
pub fn wide_path() -> bool {
    static WIDE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *WIDE.get_or_init(|| {
        let off = std::env::var_os("SLUICE_PORTABLE").is_some_and(|v| v != "0");
        #[cfg(target_arch = "x86_64")]
        {
            !off && std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let _ = off;
            false
        }
    })
}

/// Runs `f`, in its AVX2 form where [`wide_path`] says so.
#[inline(always)]
pub fn run<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if wide_path() {
        // SAFETY: `wide_path` found AVX2 and FMA on this CPU.
        return unsafe { run_avx2(f) };
    }
    f()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,bmi1,bmi2,lzcnt,popcnt")]
unsafe fn run_avx2<R>(f: impl FnOnce() -> R) -> R {
    f()
}
