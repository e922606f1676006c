//! The constants of one simulation's scheme, shared by every stage of the numerical core.

use super::eos::Eos;
use super::kernel::Kernel;
use super::lattice_sums::wall_shear_factor;
use super::particles::Kind;
use super::periodic::PeriodicBox;
use super::phases::AirPhase;
use super::riemann::{PairScheme, RiemannOptions};
use super::vector::Vect;
use serde::{Deserialize, Serialize};

/// ε/h of the viscous pair term's r + ε: keeps close pairs finite without changing the
/// well-resolved ones (src/core/viscosity.rs).
pub const CLOSE_PAIR: f32 = 0.01;

/// How the momentum equation's kernel gradient is normalised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum PressureGradient {
    /// Divided by the lattice moment ([`super::lattice_sums::lattice_moment`]), so that a
    /// linear pressure field on the starting lattice has exactly its gradient: still water
    /// balances gravity at ρ0·g. A constant factor, so momentum stays exactly conserved; in the
    /// interior the continuity equation's kernel gradient correction B_i is the same 1/M.
    #[default]
    LatticeNormalised,
    /// Eq. (12) of the seed paper as printed: −(2/ρ_i) Σ V_j p* ∇W. Still water then holds its
    /// pressure gradient off ρ0·g by the lattice moment (−1.0 % in 2D, +0.65 % in 3D for the
    /// cubic spline at h = 1.3 dx).
    Raw,
}

/// Motion of a solid body, as the fluid–wall Riemann state needs it.
#[derive(Clone, Copy, Debug, Default)]
pub struct SolidMotion<const D: usize> {
    pub velocity: Vect<D>,
    pub acceleration: Vect<D>,
}

/// Courant-type numbers of the dual-criteria time stepping.
#[derive(Clone, Copy, Debug)]
pub struct Cfl {
    /// Δt_adv = advection · h / max(U_ref, max|v|).
    pub advection: f32,
    /// Δt_ac = acoustic · h / max(c + |v|).
    pub acoustic: f32,
    /// Δt_visc = viscous · h² / ν.
    pub viscous: f32,
}

/// Everything a stage needs besides the particle arrays.
#[derive(Clone, Debug)]
pub struct Scheme<const D: usize> {
    pub kernel: Kernel,
    pub eos: Eos,
    pub riemann: RiemannOptions,
    /// Riemann-SPH or the classic WCSPH baseline.
    pub pair_scheme: PairScheme,
    /// Gravity when the scene names it, zero otherwise (it also enters the wall pressure).
    pub gravity: Vect<D>,
    /// Lowest liquid pressure [Pa] (only read by the pressure-floor stage).
    pub pressure_floor: f32,
    /// Artificial conductivity α_u of a gas's energy equation (0: none).
    pub conductivity: f32,
    /// Dynamic viscosity μ (only read by the viscosity stage).
    pub viscosity: f32,
    pub cfl: Cfl,
    /// Reference speed U_ref of the advection criterion.
    pub reference_velocity: f32,
    /// Per-solid motion, indexed by the owner of a boundary particle.
    pub solids: Vec<SolidMotion<D>>,
    /// Kernel sum of a full lattice, dx^D Σ W (for density summation).
    pub lattice_sigma: f32,
    /// Factor on every pressure force (and its work in the energy equation): 1/M of the
    /// starting lattice under [`PressureGradient::LatticeNormalised`], 1 under `Raw`.
    pub gradient_scale: f32,
    /// The periodic box, when the scene's domain wraps around.
    pub periodic: Option<PeriodicBox<D>>,
    /// η of h_i = η (m_i/ρ_i)^(1/d) when the scene names `AdaptiveSmoothingLength`
    /// (src/core/smoothing.rs); `None`: every particle has the kernel's fixed h.
    pub adaptive_eta: Option<f32>,
    /// The sub-particle-scale turbulence model when the scene names `Turbulence`
    /// (src/core/turbulence.rs).
    pub turbulence: Option<TurbulenceModel>,
    /// The second phase when the scene names `Air` (src/core/phases.rs).
    pub air: Option<AirPhase>,
    /// Whether a pass of the run reads the neighbour lists' pair records where the lane loops
    /// run: an effect with no lane form (`ParticleShifting`, `EnergyEquation`, `Turbulence`).
    /// Otherwise only cell groups are built there (src/core/grid/groups.rs).
    pub pair_records: bool,
}

impl<const D: usize> Scheme<D> {
    pub fn h(&self) -> f32 {
        self.kernel.h
    }

    /// Whether each particle carries its own smoothing length.
    #[inline]
    pub fn adaptive(&self) -> bool {
        self.adaptive_eta.is_some()
    }

    /// `kernel` and `eos` with no effect switched on, the default CFL numbers, a unit
    /// reference speed and unit lattice sums: the start of the core's unit tests' schemes.
    #[cfg(test)]
    pub fn bare(kernel: Kernel, eos: Eos) -> Self {
        Self {
            kernel,
            eos,
            riemann: RiemannOptions::default(),
            pair_scheme: PairScheme::default(),
            gravity: Vect::ZERO,
            pressure_floor: 0.0,
            conductivity: 0.0,
            viscosity: 0.0,
            cfl: Cfl {
                advection: 0.25,
                acoustic: 0.6,
                viscous: 0.125,
            },
            reference_velocity: 1.0,
            solids: vec![],
            lattice_sigma: 1.0,
            gradient_scale: 1.0,
            periodic: None,
            adaptive_eta: None,
            turbulence: None,
            air: None,
            pair_records: true,
        }
    }
}

/// The sub-particle-scale turbulence model of `Turbulence` (src/core/turbulence.rs): its
/// constants, from the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurbulenceModel {
    /// C_s Δ [m], Δ the particle spacing.
    pub eddy_length: f32,
    /// Depth of a solid's first particle layer behind its face [m]: a fluid particle's distance
    /// from the face is its distance from that layer less this.
    pub wall_depth: f32,
    /// The wall pairs' stress as a multiple of the linear profile's
    /// ([`wall_shear_factor`]).
    pub wall_shear: f32,
}

impl TurbulenceModel {
    /// The model of a scene with Smagorinsky constant `smagorinsky` and particle spacing `dx`
    /// (every solid's first layer is laid half a spacing behind its face).
    pub fn new<const D: usize>(smagorinsky: f32, dx: f32, kernel: &Kernel) -> Self {
        Self {
            eddy_length: smagorinsky * dx,
            wall_depth: 0.5 * dx,
            wall_shear: wall_shear_factor::<D>(kernel, dx, CLOSE_PAIR),
        }
    }
}

/// Which constants each kind of particle takes: the liquid's, or the air's in a two-phase run
/// (src/core/phases.rs).
impl<const D: usize> Scheme<D> {
    /// The equation of state particles of `kind` follow.
    #[inline(always)]
    pub fn eos_of(&self, kind: Kind) -> &Eos {
        match (kind, &self.air) {
            (Kind::Air, Some(air)) => &air.eos,
            _ => &self.eos,
        }
    }

    /// The dynamic viscosity of particles of `kind`.
    #[inline(always)]
    pub fn viscosity_of(&self, kind: Kind) -> f32 {
        match (kind, &self.air) {
            (Kind::Air, Some(air)) => air.viscosity,
            _ => self.viscosity,
        }
    }

    /// The largest kinematic viscosity μ/ρ0 of either phase (the viscous step limit).
    pub fn largest_kinematic_viscosity(&self) -> f32 {
        let liquid = self.viscosity / self.eos.rho0;
        self.air
            .map_or(liquid, |a| liquid.max(a.viscosity / a.eos.rho0))
    }
}
