//! The host side of the shaders' uniform and solid records (src/gpu/sph.wgsl `Params`,
//! `Solid`), field for field, and the constants a scheme gives them.

use crate::core::eos::EquationOfState;
use crate::core::riemann::{Dissipation, Impedance, PressureJump, WallPressure};
use crate::core::kernel::KernelKind;
use crate::core::scheme::{CLOSE_PAIR, Scheme};
use crate::geometry::shape::SolidShape;
use crate::geometry::solid::{SolidGeometry, SolidInfo};
use crate::sim::stages::{PUT_BACK_DEPTH, RUNAWAY_FACTOR};
use bytemuck::{Pod, Zeroable};

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(super) struct Params {
    pub n: u32,
    pub n_cells: u32,
    pub n_solids: u32,
    pub _pad0: u32,
    pub dims: [u32; 4],
    pub origin: [f32; 4],
    pub gravity: [f32; 4],
    pub cell: f32,
    pub support2: f32,
    pub h: f32,
    pub inv_h: f32,
    pub alpha: f32,
    pub rho0: f32,
    pub c0: f32,
    pub gamma: f32,
    pub dt: f32,
    pub gradient_scale: f32,
    pub mu: f32,
    pub eps: f32,
    pub eta: f32,
    pub wall_eta: f32,
    pub liquid_bound: f32,
    pub put_back_band: f32,
    pub lattice_sigma: f32,
    pub w0: f32,
    pub _pad1: f32,
    pub _pad2: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(super) struct SolidRecord {
    pub min: [f32; 4],
    pub max: [f32; 4],
    pub shape: u32,
    pub open_top: u32,
    pub sealed_low: u32,
    pub sealed_high: u32,
}

/// The cell lattice: a box around the starting particles with two cells to spare on each side
/// (a particle beyond it is binned into the edge cell, which keeps every pair within one cell).
pub(super) struct Lattice {
    pub origin: [f32; 4],
    pub dims: [u32; 4],
}

impl Lattice {
    pub fn around<const D: usize>(pos: &[crate::core::vector::Vect<D>], cell: f32) -> Self {
        let mut origin = [0.0f32; 4];
        let mut dims = [1u32; 4];
        for k in 0..D {
            let lo = pos.iter().map(|p| p[k]).fold(f32::MAX, f32::min);
            let hi = pos.iter().map(|p| p[k]).fold(f32::MIN, f32::max);
            origin[k] = lo - 2.0 * cell;
            dims[k] = (((hi - lo) / cell).floor() as u32) + 5;
        }
        Self { origin, dims }
    }

    pub fn cells(&self) -> u32 {
        self.dims[0] * self.dims[1] * self.dims[2]
    }
}

fn eta_of(d: Dissipation) -> (bool, f32) {
    match d {
        Dissipation::Full => (true, 0.0),
        Dissipation::LowDissipation { eta } => (false, eta),
    }
}

impl Params {
    pub fn new<const D: usize>(scheme: &Scheme<D>, n: u32, lattice: &Lattice, n_solids: u32) -> Self {
        let k = &scheme.kernel;
        let mut gravity = [0.0f32; 4];
        gravity[..D].copy_from_slice(&scheme.gravity.0);
        let (_, eta) = eta_of(scheme.riemann.dissipation);
        let (_, wall_eta) = eta_of(scheme.riemann.wall_dissipation.unwrap_or(scheme.riemann.dissipation));
        let gamma = match scheme.eos.law {
            EquationOfState::Tait { gamma } => gamma,
            _ => 1.0,
        };
        Self {
            n,
            n_cells: lattice.cells(),
            n_solids,
            _pad0: 0,
            dims: lattice.dims,
            origin: lattice.origin,
            gravity,
            cell: k.support(),
            support2: k.support() * k.support(),
            h: k.h,
            inv_h: 1.0 / k.h,
            alpha: k.normalisation(),
            rho0: scheme.eos.rho0,
            c0: scheme.eos.c0,
            gamma,
            dt: 0.0,
            gradient_scale: scheme.gradient_scale,
            mu: scheme.viscosity,
            eps: CLOSE_PAIR * k.h,
            eta,
            wall_eta,
            liquid_bound: RUNAWAY_FACTOR * scheme.reference_velocity / scheme.eos.c0,
            put_back_band: 0.0,
            lattice_sigma: scheme.lattice_sigma,
            w0: k.value(0.0),
            _pad1: 0.0,
            _pad2: 0.0,
        }
    }
}

/// The shaders' override constants for a scheme: its options, fixed for the run.
pub(super) fn overrides<const D: usize>(scheme: &Scheme<D>, gravity: bool) -> Vec<(&'static str, f64)> {
    let r = &scheme.riemann;
    let (full, _) = eta_of(r.dissipation);
    let (wall_full, _) = eta_of(r.wall_dissipation.unwrap_or(r.dissipation));
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    vec![
        ("D", D as f64),
        ("KERNEL", if scheme.kernel.kind == KernelKind::CubicSpline { 0.0 } else { 1.0 }),
        (
            "IMPEDANCE",
            match r.impedance {
                Impedance::MeanDensitySoundSpeed => 0.0,
                Impedance::Roe => 1.0,
                Impedance::RoeProduct => 2.0,
            },
        ),
        ("FULL", flag(full)),
        ("WALL_FULL", flag(wall_full)),
        ("EXTRAPOLATED", flag(r.wall_pressure == WallPressure::Extrapolated)),
        ("DYNAMIC_JUMP", flag(r.pressure_jump == PressureJump::Dynamic)),
        ("EOS", if let EquationOfState::Tait { .. } = scheme.eos.law { 1.0 } else { 0.0 }),
        ("GRAVITY", flag(gravity)),
    ]
}

/// The put-back net's band: PUT_BACK_DEPTH spacings.
pub(super) fn put_back_band(dx: f32) -> f32 {
    PUT_BACK_DEPTH * dx
}

pub(super) fn solid_records<const D: usize>(solids: &[SolidInfo<D>]) -> Vec<SolidRecord> {
    solids
        .iter()
        .map(|s| {
            let mut rec = SolidRecord {
                min: [0.0; 4],
                max: [0.0; 4],
                shape: 0,
                open_top: 0,
                sealed_low: 0,
                sealed_high: 0,
            };
            let (shape, open_top, sealed) = match &s.geometry {
                SolidGeometry::Tank { interior, open_top } => (interior, *open_top, None),
                SolidGeometry::Obstacle { shape, sealed } => (shape, false, Some(sealed)),
            };
            if let SolidShape::Box { min, max } = shape {
                rec.min[..D].copy_from_slice(&min.0);
                rec.max[..D].copy_from_slice(&max.0);
            }
            rec.open_top = open_top as u32;
            if let Some(sealed) = sealed {
                rec.shape = 1;
                for k in 0..D {
                    rec.sealed_low |= (sealed.low[k] as u32) << k;
                    rec.sealed_high |= (sealed.high[k] as u32) << k;
                }
            }
            rec
        })
        .collect()
}
