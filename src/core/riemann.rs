//! The linearised (acoustic) Riemann solver between two particles, with the low-dissipation limiter.
//!
//! States are projected on e = (r_j − r_i)/|r_j − r_i|: left U_L = v_i·e, right U_R = v_j·e.
//!   u* = ½(U_L + U_R) + (p_L − p_R)/(2Z)
//!   p* = ½(p_L + p_R) + ½ Z̃ (U_L − U_R)
//! Z is the acoustic impedance; Z̃ the dissipation impedance, equal to Z (full) or, with the
//! limiter, ρ̄·min(η·max(U_L − U_R, 0), c̄), which vanishes for separating pairs.

use super::lanes::Real;
use super::reconstruction::Reconstruction;
use serde::{Deserialize, Serialize};

/// How the acoustic impedance Z of a pair is averaged.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Impedance {
    /// Z = ρ̄ c̄ with arithmetic means (Zhang, Hu & Adams 2017).
    #[default]
    MeanDensitySoundSpeed,
    /// The seed's C_RL, eq. (15) exactly as printed (Li et al. 2024):
    /// Z = (c_R ρ_R √ρ_R + c_L ρ_L √ρ_L)/(√ρ_R + √ρ_L), the √ρ-weighted (Roe) mean of ρc.
    Roe,
    /// Roe-averaged density times Roe-averaged sound speed: Z = √(ρ_L ρ_R)·(√ρ_L c_L + √ρ_R c_R)
    /// /(√ρ_L + √ρ_R). Not the seed's eq. (15) (until 2026-12 this was wrongly called `Roe`);
    /// equal to it for equal states, 0.41 against 0.91 for Sod's 8:1 jump.
    RoeProduct,
}

/// How much numerical dissipation the interface pressure carries.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Dissipation {
    /// Z̃ = Z: the full acoustic Riemann dissipation (seed eq. 14); robust for shocks.
    Full,
    /// Z̃ = ρ̄·min(η·max(U_L − U_R, 0), c̄): dissipation only under compression (Zhang et al. 2017).
    LowDissipation { eta: f32 },
}

impl Default for Dissipation {
    fn default() -> Self {
        Dissipation::LowDissipation { eta: 3.0 }
    }
}

/// How the pressure of a wall's mirrored state is extrapolated from fluid particle i.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum WallPressure {
    /// p_w = p_i⁺ + ρ_i·max(0, (g − a_w)·(r_w − r_i)) (Zhang et al. 2017, SPHinXsys), with
    /// p_i⁺ = max(p_i, 0); the fluid side keeps p_i (see `core::rates`). Beside a vertical wall
    /// the wall particles above i get p_i, which pushes still water down along it (a 3D tank at
    /// rest +2.6 % at mid-depth after 1 s). The 2D dam breaks against a wall measure better with
    /// it (Buchner's arrival 0.194 against 0.218 with `Extrapolated`, tolerance 0.2), so the
    /// validation's 2D dam breaks name it (docs/decisions.md has the runs).
    Clamped,
    /// p_w = max(0, p_i + ρ_i·(g − a_w)·(r_w − r_i)): the hydrostatic extrapolation in every
    /// direction, floored at zero; exact for water at rest beside vertical walls. The default
    /// since 2026-12-24: a scene that names no wall state keeps still water within 1 %.
    #[default]
    Extrapolated,
}

/// Which pressure difference drives the interface velocity's dissipative part (p_L − p_R)/(2Z).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum PressureJump {
    /// The whole difference p_L − p_R (the seed's eq. 14 as printed). Under gravity that includes
    /// the hydrostatic head, so water at rest has u* ≠ 0 and the continuity equation diffuses its
    /// density: near a free surface the one-sided stencil turns that into a source, and a tank at
    /// rest gains pressure without end (docs/decisions.md).
    Total,
    /// p_L − p_R less its hydrostatic part −ρ̄(g − a_w)·e r: only the dynamic pressure diffuses,
    /// the correction Fourtakas et al. (2019, Comput. Fluids 190) make to density diffusion for
    /// the same reason. Water at rest then has u* = 0 exactly; nothing changes without gravity.
    /// The default.
    #[default]
    Dynamic,
}

/// Options of the pair solver.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct RiemannOptions {
    pub impedance: Impedance,
    pub dissipation: Dissipation,
    pub wall_pressure: WallPressure,
    pub pressure_jump: PressureJump,
    /// The dissipation of wall pairs when it differs from `dissipation`; `None` (the default)
    /// takes the same for both. `Full` at the walls alone cuts SPHERIC's put-backs tenfold but
    /// lowers the fluid's pressure at the face, where the probes read it (docs/decisions.md).
    pub wall_dissipation: Option<Dissipation>,
    /// Where a fluid pair's states are taken: the particles' own (`None`, the default and the
    /// seed paper's) or reconstructed to the pair's midpoint (src/core/reconstruction/).
    pub reconstruction: Reconstruction,
}

/// How a pair's interface state is formed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub enum PairScheme {
    /// The linearised Riemann solver with the options of [`RiemannOptions`].
    #[default]
    Riemann,
    /// Classic WCSPH, the baseline to compare against: mean pressure and velocity, plus Monaghan's
    /// artificial viscosity Π_ij = −α c̄ h μ_ij / ρ̄ (μ_ij = h v_ij·r_ij / (r² + 0.01h²), only for
    /// approaching pairs), no Riemann dissipation anywhere.
    Classic { alpha: f32 },
}

impl PairScheme {
    /// The interface state of a pair at distance `r` for smoothing length `h`; `head` is the
    /// hydrostatic part of p_L − p_R (see [`PressureJump`]). Over `f32` or eight lanes
    /// (src/core/lanes.rs), the same operations either way.
    #[inline(always)]
    pub fn solve<T: Real>(
        &self,
        riemann: &RiemannOptions,
        l: &SideState<T>,
        r: &SideState<T>,
        dist: T,
        h: T,
        head: T,
    ) -> Interface<T> {
        let k = T::splat;
        match *self {
            PairScheme::Riemann => riemann.solve_with_head(l, r, head),
            PairScheme::Classic { alpha } => {
                // v_ij·r_ij = −r (U_L − U_R) with r_ij = r_i − r_j = −r e.
                let vr = -dist * (l.u - r.u);
                let mu = h * vr / (dist * dist + k(0.01) * h * h);
                let rho_bar = k(0.5) * (l.rho + r.rho);
                let pi = -k(alpha) * k(0.5) * (l.c + r.c) * mu / rho_bar;
                // −m_j Π ∇W written as the −(2/ρ_i) V_j p ∇W of the momentum equation; only
                // approaching pairs (vr < 0) carry it.
                let p_av = T::select(vr.lt(k(0.0)), k(0.5) * l.rho * r.rho * pi, k(0.0));
                Interface {
                    u_star: k(0.5) * (l.u + r.u),
                    p_star: k(0.5) * (l.p + r.p) + p_av,
                }
            }
        }
    }
}

/// One side of a pair problem, already projected on e (of one pair, or of eight side by side).
#[derive(Clone, Copy, Debug)]
pub struct SideState<T = f32> {
    pub rho: T,
    pub p: T,
    pub c: T,
    /// Normal velocity v·e.
    pub u: T,
}

/// Interface velocity u* and pressure p*.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interface<T = f32> {
    pub u_star: T,
    pub p_star: T,
}

impl RiemannOptions {
    #[inline(always)]
    pub fn impedance<T: Real>(&self, l: &SideState<T>, r: &SideState<T>) -> T {
        match self.impedance {
            Impedance::MeanDensitySoundSpeed => T::splat(0.25) * (l.rho + r.rho) * (l.c + r.c),
            Impedance::Roe => {
                let (sl, sr) = (l.rho.sqrt(), r.rho.sqrt());
                (r.c * r.rho * sr + l.c * l.rho * sl) / (sr + sl)
            }
            Impedance::RoeProduct => {
                let (sl, sr) = (l.rho.sqrt(), r.rho.sqrt());
                sl * sr * (sl * l.c + sr * r.c) / (sl + sr)
            }
        }
    }

    /// The options a pair is solved with: a wall pair takes `wall_dissipation` where it is set.
    #[inline(always)]
    pub fn for_pair(&self, wall: bool) -> RiemannOptions {
        match self.wall_dissipation {
            Some(dissipation) if wall => RiemannOptions {
                dissipation,
                ..*self
            },
            _ => *self,
        }
    }

    /// Solves the pair problem.
    #[inline(always)]
    pub fn solve(&self, l: &SideState, r: &SideState) -> Interface {
        self.solve_with_head(l, r, 0.0)
    }

    /// Solves the pair problem, with `head` the hydrostatic part of p_L − p_R, which
    /// [`PressureJump::Dynamic`] leaves out of u*.
    #[inline(always)]
    pub fn solve_with_head<T: Real>(
        &self,
        l: &SideState<T>,
        r: &SideState<T>,
        head: T,
    ) -> Interface<T> {
        let k = T::splat;
        let z = self.impedance(l, r);
        let jump = match self.pressure_jump {
            PressureJump::Total => l.p - r.p,
            PressureJump::Dynamic => l.p - r.p - head,
        };
        let du = l.u - r.u;
        let z_diss = match self.dissipation {
            Dissipation::Full => z,
            Dissipation::LowDissipation { eta } => {
                let rho_bar = k(0.5) * (l.rho + r.rho);
                let c_bar = k(0.5) * (l.c + r.c);
                rho_bar * (k(eta) * du.max(k(0.0))).min(c_bar)
            }
        };
        Interface {
            u_star: k(0.5) * (l.u + r.u) + jump / (k(2.0) * z),
            p_star: k(0.5) * (l.p + r.p) + k(0.5) * z_diss * du,
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    //! Pins the signs of the solver: consistency, the limiter's one-sidedness and i↔j symmetry.
    use super::*;

    /// A water-like side at c = 30 m/s (also for src/core/phases.rs's tests).
    pub(crate) fn side(rho: f32, p: f32, u: f32) -> SideState {
        SideState { rho, p, c: 30.0, u }
    }

    /// Every impedance and dissipation, with the total pressure jump.
    pub(crate) fn all_options() -> Vec<RiemannOptions> {
        let mut v = Vec::new();
        for impedance in [
            Impedance::MeanDensitySoundSpeed,
            Impedance::Roe,
            Impedance::RoeProduct,
        ] {
            for dissipation in [Dissipation::Full, Dissipation::LowDissipation { eta: 3.0 }] {
                v.push(RiemannOptions {
                    impedance,
                    dissipation,
                    wall_pressure: WallPressure::Clamped,
                    pressure_jump: PressureJump::Total,
                    wall_dissipation: None,
                    reconstruction: Default::default(),
                });
            }
        }
        v
    }

    fn z(impedance: Impedance, l: (f32, f32), r: (f32, f32)) -> f64 {
        let o = RiemannOptions {
            impedance,
            ..Default::default()
        };
        let side = |(rho, c)| SideState {
            rho,
            p: 0.0,
            c,
            u: 0.0,
        };
        o.impedance(&side(l), &side(r)) as f64
    }

    /// Eq. (15) of the seed, C_RL = (c_R ρ_R √ρ_R + c_L ρ_L √ρ_L)/(√ρ_R + √ρ_L), against values
    /// worked out by hand from the printed formula (to 7 digits).
    #[test]
    fn roe_impedance_is_the_seeds_eq_15() {
        // Water pair: L ρ = 1000, c = 30; R ρ = 1021, c = 30.3.
        //   √1000 = 31.62278, √1021 = 31.95309
        //   (30.3·1021·31.95309 + 30·1000·31.62278)/(31.95309 + 31.62278)
        //   = (988 510.4 + 948 683.3)/63.57587 = 30 470.58
        let water = z(Impedance::Roe, (1000.0, 30.0), (1021.0, 30.3));
        assert!((water - 30_470.58).abs() < 0.05, "water pair: {water}");
        // Sod's states, γ = 1.4: L ρ = 1, p = 1, c = √1.4 = 1.183216; R ρ = 0.125, p = 0.1,
        // c = √(1.4·0.1/0.125) = 1.058301.
        //   (1.058301·0.125·0.3535534 + 1.183216·1·1)/(0.3535534 + 1) = 1.229987/1.353553 = 0.908709
        let (cl, cr) = (1.183_216, 1.058_301);
        let sod = z(Impedance::Roe, (1.0, cl), (0.125, cr));
        assert!((sod - 0.908_709).abs() < 2e-6, "Sod: {sod}");
        // The other Roe form is a different quantity: √0.125·(1.183216 + 0.3535534·1.058301)
        // /1.353553 = 0.406794.
        let product = z(Impedance::RoeProduct, (1.0, cl), (0.125, cr));
        assert!((product - 0.406_794).abs() < 2e-6, "Roe product: {product}");
        // And the seed's C_RL is symmetric in L and R, as an impedance must be.
        assert_eq!(sod, z(Impedance::Roe, (0.125, cr), (1.0, cl)));
    }

    #[test]
    fn equal_states_give_the_state_itself() {
        for o in all_options() {
            let s = side(1000.0, 2500.0, 0.7);
            let i = o.solve(&s, &s);
            assert_eq!(i.p_star, 2500.0);
            assert!((i.u_star - 0.7).abs() < 1e-6);
        }
    }

    #[test]
    fn separating_pair_gets_no_limiter_dissipation() {
        let o = RiemannOptions {
            dissipation: Dissipation::LowDissipation { eta: 3.0 },
            ..Default::default()
        };
        // U_L < U_R: i moves away from j.
        let i = o.solve(&side(1000.0, 100.0, -0.5), &side(1000.0, 300.0, 0.5));
        assert_eq!(i.p_star, 200.0);
        // Compressing pair (U_L > U_R): p* rises above the mean.
        let c = o.solve(&side(1000.0, 100.0, 0.5), &side(1000.0, 300.0, -0.5));
        assert!(c.p_star > 200.0);
        // Full dissipation lowers p* for a separating pair, as the acoustic solution does.
        let full = RiemannOptions {
            dissipation: Dissipation::Full,
            ..o
        };
        assert!(
            full.solve(&side(1000.0, 100.0, -0.5), &side(1000.0, 300.0, 0.5))
                .p_star
                < 200.0
        );
    }

    #[test]
    fn dynamic_jump_leaves_water_at_rest_at_rest() {
        // Two particles at rest, j 0.01 m below i, pressures hydrostatic: p_L − p_R = −ρ g 0.01
        // = −98.1 Pa, the head the caller passes. `Dynamic` gives u* = 0; `Total` the diffusive
        // velocity −98.1/(2Z) that made a tank at rest gain pressure.
        let (l, r) = (side(1000.0, 1000.0, 0.0), side(1000.0, 1098.1, 0.0));
        let head = -1000.0 * 9.81 * 0.01;
        let dynamic = RiemannOptions::default();
        assert_eq!(dynamic.pressure_jump, PressureJump::Dynamic);
        assert!(dynamic.solve_with_head(&l, &r, head).u_star.abs() < 1e-9);
        let total = RiemannOptions {
            pressure_jump: PressureJump::Total,
            ..dynamic
        };
        let u = total.solve_with_head(&l, &r, head).u_star;
        let z = total.impedance(&l, &r);
        assert!((u - head / (2.0 * z)).abs() < 1e-6 * u.abs(), "{u}");
        // The head changes u* only: p* is the same either way.
        assert_eq!(
            total.solve_with_head(&l, &r, head).p_star,
            dynamic.solve_with_head(&l, &r, head).p_star
        );
    }

    #[test]
    fn classic_scheme_adds_artificial_viscosity_only_for_approaching_pairs() {
        let classic = PairScheme::Classic { alpha: 0.1 };
        let o = RiemannOptions::default();
        let (h, r) = (0.013, 0.01);
        let apart = classic.solve(
            &o,
            &side(1000.0, 100.0, -0.5),
            &side(1000.0, 300.0, 0.5),
            r,
            h,
            0.0,
        );
        assert_eq!(apart.p_star, 200.0);
        assert_eq!(apart.u_star, 0.0);
        let closing = classic.solve(
            &o,
            &side(1000.0, 100.0, 0.5),
            &side(1000.0, 300.0, -0.5),
            r,
            h,
            0.0,
        );
        assert!(closing.p_star > 200.0);
        // No pressure-jump term in u*: the classic scheme has no Riemann dissipation.
        assert_eq!(closing.u_star, 0.0);
    }

    #[test]
    fn swapping_sides_keeps_p_star_and_mirrors_u_star() {
        for o in all_options() {
            let (a, b) = (side(1010.0, 300.0, 0.4), side(990.0, -100.0, -0.2));
            let ij = o.solve(&a, &b);
            // Seen from j, e flips sign, so both normal velocities flip.
            let (a2, b2) = (SideState { u: -b.u, ..b }, SideState { u: -a.u, ..a });
            let ji = o.solve(&a2, &b2);
            assert!((ij.p_star - ji.p_star).abs() < 1e-3);
            assert!((ij.u_star + ji.u_star).abs() < 1e-6);
        }
    }
    #[test]
    fn wall_dissipation_applies_to_wall_pairs_only() {
        // An approaching pair at rest pressure: p* = ½ Z̃ (U_L − U_R), Z̃ = ρ·min(3·2, 10) = 6ρ
        // under the limiter, ρc = 10ρ under full dissipation.
        let side = |u| SideState {
            rho: 1.0,
            p: 0.0,
            c: 10.0,
            u,
        };
        let o = RiemannOptions {
            wall_dissipation: Some(Dissipation::Full),
            ..Default::default()
        };
        let p_star = |wall| o.for_pair(wall).solve(&side(1.0), &side(-1.0)).p_star;
        assert_eq!(p_star(false), 6.0);
        assert_eq!(p_star(true), 10.0);
        // Unset, a wall pair is solved as any other.
        let unset = RiemannOptions::default().for_pair(true);
        assert_eq!(unset.solve(&side(1.0), &side(-1.0)).p_star, 6.0);
    }
}
