//! The numbers a scene implies once (h, c0, U_ref, wall layers, fluid height), shared by the
//! scheme, the particles and the validation's budgets.

use super::spec::*;
use crate::core::eos::EquationOfState;

/// Numbers derived from a scene once (h, c0, U_ref, layers, fluid height).
#[derive(Clone, Copy, Debug)]
pub struct Derived {
    pub dx: f32,
    pub h: f32,
    pub c0: f32,
    pub reference_velocity: f32,
    pub wall_layers: usize,
    /// Height of the fluid (highest top − lowest bottom) along the vertical axis.
    pub fluid_height: f32,
    pub gravity_magnitude: f32,
}

impl Derived {
    /// How deep the walls are: `wall_layers` spacings of dummy particles beyond each face.
    pub fn wall_thickness(&self) -> f32 {
        self.wall_layers as f32 * self.dx
    }
}

/// Layers of wall particles: as the scene says, else enough to fill one kernel support 2h
/// (the validation's particle budget counts the same layers).
pub fn wall_layers(s: &SceneSpec) -> usize {
    let dx = s.particle_spacing as f32;
    let support = 2.0 * (s.smoothing_ratio * s.particle_spacing) as f32;
    s.wall_layers
        .unwrap_or((support / dx - 1e-4).ceil() as usize)
}

/// Derives h, c0 = 10·√(2gH) (unless set), U_ref and the wall thickness.
pub fn derived_numbers(s: &SceneSpec) -> Derived {
    let d = s.dimension;
    let dx = s.particle_spacing as f32;
    let h = (s.smoothing_ratio * s.particle_spacing) as f32;
    let vertical = d - 1;
    let top = s
        .fluid_blocks
        .iter()
        .map(|b| b.max[vertical])
        .fold(f64::MIN, f64::max);
    let bottom = s
        .fluid_blocks
        .iter()
        .map(|b| b.min[vertical])
        .fold(f64::MAX, f64::min);
    let fluid_height = (top - bottom) as f32;
    let g = if s.effects.contains(&Effect::Gravity) {
        s.gravity.iter().map(|g| g * g).sum::<f64>().sqrt() as f32
    } else {
        0.0
    };
    let u_max = (2.0 * g * fluid_height).sqrt();
    let gas_c = match s.fluid.eos {
        EquationOfState::IdealGas { gamma } => s
            .fluid_blocks
            .iter()
            .map(|b| {
                (gamma as f64 * b.pressure.unwrap_or(0.0) / b.density.unwrap_or(1.0)).sqrt() as f32
            })
            .fold(0.0, f32::max),
        _ => 0.0,
    };
    let c0 = s
        .fluid
        .sound_speed
        .map(|c| c as f32)
        .unwrap_or(if gas_c > 0.0 { gas_c } else { 10.0 * u_max });
    let reference_velocity =
        s.fluid
            .reference_velocity
            .map(|u| u as f32)
            .unwrap_or(if gas_c > 0.0 {
                gas_c
            } else if u_max > 0.0 {
                u_max
            } else {
                c0 / 10.0
            });
    let wall_layers = wall_layers(s);
    Derived {
        dx,
        h,
        c0,
        reference_velocity,
        wall_layers,
        fluid_height,
        gravity_magnitude: g,
    }
}
