//! What the seed comparison compares: the schemes (as overrides of the seed scenes), the row
//! each run gives, and the seed cases' scales.

use serde::Serialize;

/// A scheme of the comparison, as scene overrides of the seed scenes (which run the paper's).
pub struct Variant {
    pub key: &'static str,
    pub label: &'static str,
    pub overrides: &'static [&'static str],
}

/// Classic WCSPH needs a density filter, as classic codes have (the Shepard filter of
/// Colagrossi & Landrini 2003): without one the particle in the tank's corner is ejected and
/// the run's guard trips (docs/decisions.md). It gets
/// density reinitialisation by summation once per advection step.
pub const CLASSIC_FILTER: &str =
    r#"effects=["Gravity","Viscosity","KernelCorrection","DensityReinitialisation"]"#;

pub const VARIANTS: [Variant; 5] = [
    Variant {
        key: "paper",
        label: "paper: Riemann, full dissipation, C_RL (eqs. 11-15)",
        overrides: &[],
    },
    Variant {
        key: "muscl",
        label: "the paper's, states reconstructed to the pair's midpoint (van Leer)",
        overrides: &[r#"riemann.reconstruction={"Linear":{"limiter":"VanLeer"}}"#],
    },
    Variant {
        key: "limiter",
        label: "Riemann, Zhang et al. (2017) limiter, mean ρc",
        overrides: &[
            "riemann.impedance=MeanDensitySoundSpeed",
            r#"riemann.dissipation={"LowDissipation":{"eta":3.0}}"#,
        ],
    },
    Variant {
        key: "classic_0.02",
        label: "classic WCSPH, artificial viscosity α = 0.02, density filter",
        overrides: &[r#"scheme={"Classic":{"alpha":0.02}}"#, CLASSIC_FILTER],
    },
    Variant {
        key: "classic_0.1",
        label: "classic WCSPH, artificial viscosity α = 0.1, density filter",
        overrides: &[r#"scheme={"Classic":{"alpha":0.1}}"#, CLASSIC_FILTER],
    },
];

/// One run of the comparison.
#[derive(Serialize, Clone, Debug)]
pub struct ClaimRow {
    pub scheme: String,
    pub dim: usize,
    pub h_over_dx: f64,
    pub particles: usize,
    pub end_time_s: f64,
    pub wall_s: f64,
    /// Time-averaged pressure roughness / (ρgH).
    pub pressure_roughness: f64,
    /// Time-averaged velocity roughness / √(gH).
    pub velocity_roughness: f64,
    /// Obstacle-face noise, RMS p/(ρgH) about its ΔT = 0.2 mean.
    pub face_noise: f64,
    /// "finished" or why not.
    pub status: String,
}

pub(super) const H: f64 = 0.4;
pub(super) const G: f64 = 9.81;
pub(super) const RHO0: f64 = 1000.0;
