//! The options a run fixes, made constants of the Riemann lane passes: the kernel and the pair
//! solver's kinds named as types, so that each pass is compiled once per kind and no pair
//! matches on them. One pair formula still (src/core/riemann.rs, src/core/kernel.rs): a
//! pinned form only restates the run's own options with their kinds as literals, which the
//! compiler folds; a run whose options have no pinned form takes [`Runtime`], the matches as
//! before. The same operations either way, so the same bits.

use crate::core::kernel::{Kernel, KernelKind};
use crate::core::reconstruction::Reconstruction;
use crate::core::riemann::{Dissipation, Impedance, PairScheme, PressureJump, RiemannOptions};
use crate::core::scheme::Scheme;

/// How a lane pass reads the options a run fixes.
pub(crate) trait Pins: Sync {
    /// The run's kernel.
    fn kernel<const D: usize>(kernel: &Kernel) -> Kernel;
    /// The run's pair scheme.
    fn pair_scheme(scheme: &PairScheme) -> PairScheme;
    /// The solver options of a pair, a wall pair (`wall`) or a fluid one.
    fn riemann(options: &RiemannOptions, wall: bool) -> RiemannOptions;
}

/// Every option read from the run's scheme, matched per pair.
pub(crate) struct Runtime;

impl Pins for Runtime {
    #[inline(always)]
    fn kernel<const D: usize>(kernel: &Kernel) -> Kernel {
        *kernel
    }
    #[inline(always)]
    fn pair_scheme(scheme: &PairScheme) -> PairScheme {
        *scheme
    }
    #[inline(always)]
    fn riemann(options: &RiemannOptions, wall: bool) -> RiemannOptions {
        options.for_pair(wall)
    }
}

/// The pair scheme of a [`Pinned`] form: the Riemann pairs with the limiter's dissipation (its
/// η read from the run), with the full dissipation, the classic scheme (its α read from the
/// run), or the seed paper's Riemann pairs (`SEED`: full dissipation, Roe's impedance and the
/// total pressure jump, as scenes/dam_break_obstacle_2d.ron and _3d.ron run them).
pub(crate) const LIMITER: u8 = 0;
pub(crate) const FULL: u8 = 1;
pub(crate) const CLASSIC: u8 = 2;
pub(crate) const SEED: u8 = 3;

/// A run's options with the kernel (the Wendland kernel or the cubic spline, `WENDLAND`) and
/// the pair scheme (`SCHEME`) pinned; Riemann pairs take one dissipation for fluid and wall
/// pairs and, but for the seed's, the impedance ρ̄c̄ and the dynamic pressure jump (the
/// defaults).
pub(crate) struct Pinned<const WENDLAND: bool, const SCHEME: u8>;

impl<const WENDLAND: bool, const SCHEME: u8> Pins for Pinned<WENDLAND, SCHEME> {
    #[inline(always)]
    fn kernel<const D: usize>(kernel: &Kernel) -> Kernel {
        let kind = if WENDLAND {
            KernelKind::WendlandC2
        } else {
            KernelKind::CubicSpline
        };
        kernel.restated(kind, D)
    }
    #[inline(always)]
    fn pair_scheme(scheme: &PairScheme) -> PairScheme {
        // The values, not the kinds, read from the run (with_pins picks the form by kind).
        let alpha = match *scheme {
            PairScheme::Classic { alpha } => alpha,
            PairScheme::Riemann => f32::NAN,
        };
        if SCHEME == CLASSIC {
            PairScheme::Classic { alpha }
        } else {
            PairScheme::Riemann
        }
    }
    #[inline(always)]
    fn riemann(options: &RiemannOptions, wall: bool) -> RiemannOptions {
        if SCHEME == CLASSIC {
            // Not read by the classic pairs but for the wall state (`pair_sides`).
            return options.for_pair(wall);
        }
        let eta = match options.dissipation {
            Dissipation::LowDissipation { eta } => eta,
            Dissipation::Full => f32::NAN,
        };
        let dissipation = if SCHEME == LIMITER {
            Dissipation::LowDissipation { eta }
        } else {
            Dissipation::Full
        };
        let (impedance, pressure_jump) = if SCHEME == SEED {
            (Impedance::Roe, PressureJump::Total)
        } else {
            (Impedance::MeanDensitySoundSpeed, PressureJump::Dynamic)
        };
        RiemannOptions {
            impedance,
            dissipation,
            wall_pressure: options.wall_pressure,
            pressure_jump,
            wall_dissipation: None,
            reconstruction: Reconstruction::None,
        }
    }
}

/// A lane pass to run with the pins of a run's options.
pub(crate) trait PinnedRun {
    type Out;
    fn run<P: Pins>(self) -> Self::Out;
}

/// Runs `pass` with the pinned form of `scheme`'s options, or with [`Runtime`] where they have
/// none (Riemann pairs with another impedance or pressure jump than the defaults' or the
/// seed's, or a wall dissipation of their own).
pub(crate) fn with_pins<const D: usize, R: PinnedRun>(scheme: &Scheme<D>, pass: R) -> R::Out {
    // In 1D the matches alone: the shipped 1D scenes are gas shock tubes with an adaptive h,
    // which take the list loops, and eight pinned forms per pass there were build time for no
    // run (docs/decisions.md). A `const` condition, so the compiler never builds them.
    if const { D == 1 } {
        return pass.run::<Runtime>();
    }
    let r = &scheme.riemann;
    let one_dissipation = r.wall_dissipation.is_none() && r.reconstruction == Reconstruction::None;
    let kinds = (r.impedance, r.pressure_jump, r.dissipation);
    let wendland = scheme.kernel.kind == KernelKind::WendlandC2;
    let scheme_kind = match (scheme.pair_scheme, kinds) {
        (PairScheme::Classic { .. }, _) => Some(CLASSIC),
        (PairScheme::Riemann, _) if !one_dissipation => None,
        (PairScheme::Riemann, (Impedance::MeanDensitySoundSpeed, PressureJump::Dynamic, d)) => {
            Some(match d {
                Dissipation::Full => FULL,
                Dissipation::LowDissipation { .. } => LIMITER,
            })
        }
        (PairScheme::Riemann, (Impedance::Roe, PressureJump::Total, Dissipation::Full)) => {
            Some(SEED)
        }
        (PairScheme::Riemann, _) => None,
    };
    match (wendland, scheme_kind) {
        (_, None) => pass.run::<Runtime>(),
        (false, Some(LIMITER)) => pass.run::<Pinned<false, LIMITER>>(),
        (false, Some(FULL)) => pass.run::<Pinned<false, FULL>>(),
        (false, Some(SEED)) => pass.run::<Pinned<false, SEED>>(),
        (false, Some(_)) => pass.run::<Pinned<false, CLASSIC>>(),
        (true, Some(LIMITER)) => pass.run::<Pinned<true, LIMITER>>(),
        (true, Some(FULL)) => pass.run::<Pinned<true, FULL>>(),
        (true, Some(SEED)) => pass.run::<Pinned<true, SEED>>(),
        (true, Some(_)) => pass.run::<Pinned<true, CLASSIC>>(),
    }
}
