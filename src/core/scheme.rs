//! The constants of one simulation's scheme, shared by every stage of the numerical core.

use super::eos::Eos;
use super::kernel::Kernel;
use super::periodic::PeriodicBox;
use super::riemann::{PairScheme, RiemannOptions};
use super::vector::Vect;
use serde::{Deserialize, Serialize};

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
}
