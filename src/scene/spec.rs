//! The scene file format (RON, SI units): every field a scene can set, with its default.
//! `docs/scenes.md` documents the same fields for users.

use crate::core::eos::EquationOfState;
use crate::core::kernel::KernelKind;
use crate::core::riemann::{PairScheme, RiemannOptions};
pub use crate::core::scheme::PressureGradient;
use serde::{Deserialize, Serialize};

/// A complete simulation case. (Not called `Scene`: that name is bevy's.)
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// Human-readable title.
    #[serde(default)]
    pub name: String,
    /// 1, 2 or 3. In 2D the second axis is vertical; in 3D the third.
    pub dimension: usize,
    /// Initial particle spacing dx [m].
    pub particle_spacing: f64,
    #[serde(default)]
    pub kernel: KernelKind,
    /// h/dx.
    #[serde(default = "default_smoothing_ratio")]
    pub smoothing_ratio: f64,
    pub fluid: FluidSpec,
    /// Gravity vector [m/s²], one component per dimension; used when `effects` names `Gravity`.
    #[serde(default)]
    pub gravity: Vec<f64>,
    /// Optional physics; anything not listed is not scheduled at all.
    #[serde(default)]
    pub effects: Vec<Effect>,
    /// `Riemann` (default) or the `Classic(alpha: ..)` WCSPH baseline with artificial viscosity.
    #[serde(default)]
    pub scheme: PairScheme,
    #[serde(default)]
    pub riemann: RiemannOptions,
    /// `LatticeNormalised` (default) or `Raw` (the seed's eq. 12 as printed): see
    /// [`PressureGradient`].
    #[serde(default)]
    pub pressure_gradient: PressureGradient,
    #[serde(default)]
    pub cfl: CflSpec,
    /// The tank: a box whose walls are boundary particles outside it.
    #[serde(default)]
    pub tank: Option<TankSpec>,
    /// A periodic domain: particles leaving through a face of this box re-enter through the
    /// opposite one (no tank; e.g. the Taylor–Green vortex).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub periodic: Option<PeriodicSpec>,
    /// Layers of dummy particles in walls and obstacles (default: enough to fill the kernel support).
    #[serde(default)]
    pub wall_layers: Option<usize>,
    pub fluid_blocks: Vec<FluidBlock>,
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec>,
    #[serde(default)]
    pub probes: Vec<ProbeSpec>,
    /// Simulated time at which a run stops [s].
    pub end_time: f64,
    #[serde(default)]
    pub output: OutputSpec,
}

impl SceneSpec {
    /// Whether `name` is a field that a scene may leave out and that serialisation then omits
    /// (so an override can still set it), at any level of the scene.
    pub fn optional_field(name: &str) -> bool {
        matches!(name, "periodic" | "reference" | "jitter" | "flow" | "axes")
    }
}

fn default_smoothing_ratio() -> f64 {
    1.3
}

/// The fluid's material and closure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidSpec {
    /// Reference density ρ0 [kg/m³].
    pub density: f64,
    /// Dynamic viscosity μ [Pa·s]; used when `effects` names `Viscosity`.
    #[serde(default)]
    pub viscosity: f64,
    #[serde(default)]
    pub eos: EquationOfState,
    /// Artificial sound speed c0 [m/s] of a liquid; default 10·√(2gH).
    #[serde(default)]
    pub sound_speed: Option<f64>,
    /// U_ref of the advection time-step criterion [m/s]; default √(2gH) (liquids) or the largest
    /// initial sound speed (gases).
    #[serde(default)]
    pub reference_velocity: Option<f64>,
    /// Lowest gauge pressure the liquid can hold [Pa], read only when `effects` names
    /// `PressureFloor`: 0 (the default) is ventilation, the ambient air reaching liquid that
    /// separates from a body; p_v − p_atm ≈ −99 kPa (water at 20 °C) is the cavitation limit.
    #[serde(default)]
    pub pressure_floor: f64,
    /// Artificial conductivity α_u of a gas (read only with `EnergyEquation`; 0, the default,
    /// is none): internal energy diffuses between neighbours at the signal speed
    /// √(|p_i − p_j|/ρ̄), which vanishes where the pressure is uniform, so a contact in
    /// pressure balance is left alone while the start-up pressure blip at a contact is smoothed
    /// (Price 2008, J. Comput. Phys. 227, 10040; α_u = 1 there).
    #[serde(default)]
    pub conductivity: f64,
    /// Smagorinsky constant C_s of the eddy viscosity ν_t = (C_s dx)² |S|, read only when
    /// `effects` names `Turbulence`; 0.12, the default, is Dalrymple & Rogers (2006)'s, which
    /// DualSPHysics ships for its sub-particle-scale model.
    #[serde(default = "default_smagorinsky")]
    pub smagorinsky: f64,
    /// The air that fills the rest of the tank, read only when `effects` names `Air`.
    #[serde(default)]
    pub air: AirSpec,
}

fn default_smagorinsky() -> f64 {
    0.12
}

/// The second phase of a two-phase run (src/core/phases.rs): air at 20 °C by default.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AirSpec {
    /// Reference density [kg/m³]; 1.204 at 20 °C and 1 atm.
    pub density: f64,
    /// Dynamic viscosity μ [Pa·s] (used with `Viscosity`); 1.81e-5 at 20 °C.
    pub viscosity: f64,
    /// Sound speed of the air [m/s]; by default the liquid's c0, which makes the air far softer
    /// than real air (ρc² 0.7 kPa against 142 kPa for a 0.3 m dam break) but costs no smaller
    /// time step. Real air's 343 m/s is the stiff end: a pocket the liquid traps then holds.
    pub sound_speed: Option<f64>,
}

impl Default for AirSpec {
    fn default() -> Self {
        Self {
            density: 1.204,
            viscosity: 1.81e-5,
            sound_speed: None,
        }
    }
}

/// Optional physics a scene can ask for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Effect {
    Gravity,
    Viscosity,
    KernelCorrection,
    #[serde(alias = "DensityReinitialization")]
    DensityReinitialisation,
    EnergyEquation,
    ObstacleMotion,
    /// Shift interior particles toward uniform spacing once per advection step (for shear flows
    /// such as the Taylor–Green vortex; see src/core/shifting.rs).
    ParticleShifting,
    /// Liquid pressure never below `fluid.pressure_floor` (see src/core/integrate.rs
    /// `floor_pressure`): a single-phase model's stand-in for air or vapour entering where a
    /// real flow cannot sustain tension.
    PressureFloor,
    /// Each particle's smoothing length solved with its density, h = η (m/ρ)^(1/d) with
    /// η = `smoothing_ratio` (src/core/smoothing.rs): compressible flow, where the spacing
    /// changes several-fold. Density comes from the summation, so it replaces
    /// `DensityReinitialisation`.
    AdaptiveSmoothingLength,
    /// A Smagorinsky eddy viscosity added to `Viscosity`'s, from each particle's resolved strain
    /// rate (src/core/turbulence.rs): the momentum that eddies below the particle spacing carry
    /// and dissipate in a turbulent flow. Needs `Viscosity`.
    Turbulence,
    /// A second phase, air (`fluid.air`), filling the tank's space that no fluid block or
    /// obstacle takes, on the same lattice (src/core/phases.rs): the liquid then moves against
    /// air instead of into nothing. Needs a tank and the Riemann pair scheme.
    Air,
}

impl Effect {
    pub const ALL: [Effect; 11] = [
        Effect::Gravity,
        Effect::Viscosity,
        Effect::KernelCorrection,
        Effect::DensityReinitialisation,
        Effect::EnergyEquation,
        Effect::ObstacleMotion,
        Effect::ParticleShifting,
        Effect::PressureFloor,
        Effect::AdaptiveSmoothingLength,
        Effect::Turbulence,
        Effect::Air,
    ];
}

/// Courant numbers of the dual-criteria stepping.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CflSpec {
    pub advection: f64,
    pub acoustic: f64,
    pub viscous: f64,
}

impl Default for CflSpec {
    fn default() -> Self {
        Self {
            advection: 0.25,
            acoustic: 0.6,
            viscous: 0.125,
        }
    }
}

/// A rectangular tank; its interior is `min..max`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TankSpec {
    pub min: Vec<f64>,
    pub max: Vec<f64>,
    /// No lid on the vertical axis (default true).
    #[serde(default = "yes")]
    pub open_top: bool,
}

fn yes() -> bool {
    true
}

/// A box whose faces wrap around along the periodic axes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeriodicSpec {
    pub min: Vec<f64>,
    pub max: Vec<f64>,
    /// Which axes wrap (default: all).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axes: Option<Vec<bool>>,
}

/// An initial flow field that replaces a block's uniform velocity (and sets the pressure that
/// balances it, so the start launches no acoustic waves).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum InitialFlow {
    /// u = U sin(2πx/L) cos(2πy/L), v = −U cos(2πx/L) sin(2πy/L) (in the first two axes),
    /// p = p_b + ρ0U²/4 (cos(4πx/L) + cos(4πy/L)); measured from the block's `min` corner.
    TaylorGreen {
        amplitude: f64,
        wavelength: f64,
        #[serde(default)]
        background_pressure: f64,
    },
}

/// A box of fluid on the particle lattice.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidBlock {
    pub min: Vec<f64>,
    pub max: Vec<f64>,
    /// Initial velocity (default at rest).
    #[serde(default)]
    pub velocity: Option<Vec<f64>>,
    /// Initial density (gases; liquids start at ρ0 in hydrostatic balance).
    #[serde(default)]
    pub density: Option<f64>,
    /// Initial pressure (gases).
    #[serde(default)]
    pub pressure: Option<f64>,
    /// Random displacement of each particle from the lattice, as a fraction of dx (a disordered
    /// start; reproducible: the same scene gives the same positions).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jitter: Option<f64>,
    /// A flow field instead of the uniform `velocity`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flow: Option<InitialFlow>,
}

/// A solid body in the fluid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    #[serde(default)]
    pub name: String,
    pub shape: ShapeSpec,
    #[serde(default)]
    pub motion: MotionSpec,
}

/// Shape of an obstacle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ShapeSpec {
    Box {
        min: Vec<f64>,
        max: Vec<f64>,
    },
    /// A circle in 2D, a sphere in 3D.
    #[serde(alias = "Circle")]
    Sphere {
        center: Vec<f64>,
        radius: f64,
    },
    /// A simple polygon (2D), vertices in order: `[[x, y], ..]` (or RON's `[(x, y), ..]`).
    Polygon {
        #[serde(with = "super::vertices")]
        vertices: Vec<[f64; 2]>,
    },
}

/// How an obstacle moves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub enum MotionSpec {
    #[default]
    Fixed,
    /// Prescribed constant velocity [m/s] (needs the `ObstacleMotion` effect).
    Velocity(Vec<f64>),
}

/// A measurement written as a time series.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ProbeSpec {
    /// Pressure interpolated from the fluid at a point (put it on a wall to get wall pressure).
    Pressure {
        name: String,
        at: Vec<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        reference: Option<ReferenceSpec>,
    },
    /// The pressure load the water exerts on a sensor face of a wall: the force of the wall
    /// particles behind the face on the fluid (the momentum equation's own pair terms), along the
    /// face's `normal` (pointing from the wall into the water), per unit face area. What a
    /// transducer flush with the wall reads, where `Pressure` interpolates the fluid's state.
    WallLoad {
        name: String,
        /// The sensor's centre, on the face.
        at: Vec<f64>,
        /// The face's normal, from the wall into the water (any length).
        normal: Vec<f64>,
        /// The sensor face's side [m] (a segment in 2D, a square in 3D); one particle spacing
        /// when not given.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        size: Option<f64>,
        /// The load (`Total`, default) or one of its parts, to see where it comes from.
        #[serde(default, skip_serializing_if = "is_total")]
        part: crate::core::wall_force::LoadPart,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        reference: Option<ReferenceSpec>,
    },
    /// Water height along the vertical line through `at` (horizontal coordinates: 1 in 2D, 2 in 3D).
    WaterHeight {
        name: String,
        at: Vec<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        reference: Option<ReferenceSpec>,
    },
    /// Furthest fluid particle along `axis` (surge front), measured from the tank's `min` wall.
    SurgeFront {
        name: String,
        #[serde(default)]
        axis: usize,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        reference: Option<ReferenceSpec>,
    },
    /// Total kinetic, potential (and internal, for gases) energy.
    Energy { name: String },
}

fn is_total(p: &crate::core::wall_force::LoadPart) -> bool {
    *p == crate::core::wall_force::LoadPart::Total
}

/// Measured data a probe is compared with (drawn over its live plot): a CSV file whose first
/// column is time and whose `column` holds the value, both scaled into seconds and the probe's unit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// CSV path, relative to the project root (the scene folder's parent) or absolute.
    pub file: String,
    /// 0-based column of the value.
    #[serde(default = "default_reference_column")]
    pub column: usize,
    /// Seconds per unit of the file's time column (e.g. √(H/g) for T = t·√(g/H)).
    #[serde(default = "one")]
    pub time_scale: f64,
    /// Probe units per unit of the file's value (e.g. ρgH for p/(ρgH)).
    #[serde(default = "one")]
    pub value_scale: f64,
    /// Legend text, e.g. "Buchner (2002)".
    #[serde(default)]
    pub label: String,
}

fn default_reference_column() -> usize {
    1
}

fn one() -> f64 {
    1.0
}

impl ProbeSpec {
    /// The reference data the probe is compared with, if any.
    pub fn reference(&self) -> Option<&ReferenceSpec> {
        match self {
            ProbeSpec::Pressure { reference, .. }
            | ProbeSpec::WallLoad { reference, .. }
            | ProbeSpec::WaterHeight { reference, .. }
            | ProbeSpec::SurgeFront { reference, .. } => reference.as_ref(),
            ProbeSpec::Energy { .. } => None,
        }
    }

    pub fn name(&self) -> &str {
        match self {
            ProbeSpec::Pressure { name, .. }
            | ProbeSpec::WallLoad { name, .. }
            | ProbeSpec::WaterHeight { name, .. }
            | ProbeSpec::SurgeFront { name, .. }
            | ProbeSpec::Energy { name } => name,
        }
    }
}

/// What a run writes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// Simulated time between particle frames [s]; 0 writes none.
    pub interval: f64,
    /// Simulated time between probe samples [s]; 0 samples every advection step.
    pub probe_interval: f64,
    pub format: FrameFormat,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            interval: 0.05,
            probe_interval: 0.0,
            format: FrameFormat::Vtu,
        }
    }
}

/// Format of particle frames.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default, clap::ValueEnum)]
pub enum FrameFormat {
    /// VTK unstructured grid with a `.pvd` index (ParaView).
    #[default]
    Vtu,
    /// One CSV row per particle.
    Csv,
}
