//! Equations of state: pressure and sound speed from density (and internal energy for gases).

use serde::{Deserialize, Serialize};

/// The closure relation a fluid uses.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub enum EquationOfState {
    /// Weakly compressible, p = c0²(ρ − ρ0): the default for water.
    #[default]
    Linear,
    /// Tait, p = ρ0 c0²/γ ((ρ/ρ0)^γ − 1).
    Tait { gamma: f32 },
    /// Ideal gas, p = (γ − 1) ρ e, c = √(γ p / ρ): needs the energy equation.
    IdealGas { gamma: f32 },
}

/// An equation of state with its reference constants bound.
#[derive(Clone, Copy, Debug)]
pub struct Eos {
    pub law: EquationOfState,
    pub rho0: f32,
    pub c0: f32,
}

impl Eos {
    /// Pressure from density `rho` and specific internal energy `e` (ignored by liquids).
    #[inline]
    pub fn pressure(&self, rho: f32, e: f32) -> f32 {
        match self.law {
            EquationOfState::Linear => self.c0 * self.c0 * (rho - self.rho0),
            EquationOfState::Tait { gamma } => {
                self.rho0 * self.c0 * self.c0 / gamma * ((rho / self.rho0).powf(gamma) - 1.0)
            }
            EquationOfState::IdealGas { gamma } => (gamma - 1.0) * rho * e,
        }
    }

    /// Sound speed at density `rho` and pressure `p`.
    #[inline]
    pub fn sound_speed(&self, rho: f32, p: f32) -> f32 {
        match self.law {
            EquationOfState::Linear => self.c0,
            EquationOfState::Tait { gamma } => {
                self.c0 * (rho / self.rho0).powf(0.5 * (gamma - 1.0))
            }
            EquationOfState::IdealGas { gamma } => (gamma * p.max(0.0) / rho).sqrt(),
        }
    }

    /// Density that gives pressure `p` (used to start a column in hydrostatic balance).
    pub fn density_for_pressure(&self, p: f32) -> f32 {
        match self.law {
            EquationOfState::Linear => self.rho0 + p / (self.c0 * self.c0),
            EquationOfState::Tait { gamma } => {
                self.rho0 * (1.0 + gamma * p / (self.rho0 * self.c0 * self.c0)).powf(1.0 / gamma)
            }
            // A gas block states its density; pressure comes from the energy.
            EquationOfState::IdealGas { .. } => self.rho0,
        }
    }

    /// Specific internal energy of a gas at density `rho` and pressure `p`.
    pub fn energy_for_state(&self, rho: f32, p: f32) -> f32 {
        match self.law {
            EquationOfState::IdealGas { gamma } => p / ((gamma - 1.0) * rho),
            _ => 0.0,
        }
    }

    pub fn is_gas(&self) -> bool {
        matches!(self.law, EquationOfState::IdealGas { .. })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn liquids_invert_and_gas_sound_speed_is_textbook() {
        for law in [
            EquationOfState::Linear,
            EquationOfState::Tait { gamma: 7.0 },
        ] {
            let eos = Eos {
                law,
                rho0: 1000.0,
                c0: 28.0,
            };
            assert_eq!(eos.pressure(1000.0, 0.0), 0.0);
            let rho = eos.density_for_pressure(3924.0);
            assert!((eos.pressure(rho, 0.0) - 3924.0).abs() < 0.5, "{law:?}");
            assert!((eos.sound_speed(1000.0, 0.0) - 28.0).abs() < 1e-4);
        }
        let gas = Eos {
            law: EquationOfState::IdealGas { gamma: 1.4 },
            rho0: 1.0,
            c0: 0.0,
        };
        let e = gas.energy_for_state(1.0, 1.0);
        assert!((e - 2.5).abs() < 1e-6);
        assert!((gas.pressure(1.0, e) - 1.0).abs() < 1e-6);
        assert!((gas.sound_speed(1.0, 1.0) - 1.4f32.sqrt()).abs() < 1e-6);
    }
}
