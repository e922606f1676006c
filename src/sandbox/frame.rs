//! A dimension-free picture of the simulation that the host hands to a front end: particle
//! positions and fields, solids, probe series and diagnostics.

use crate::core::particles::Kind;
use crate::core::wall_force::LoadPart;
use crate::scene::{Effect, ProbeSpec, ShapeSpec};
use crate::sim::probes::{Probe, ProbeSeries};
use crate::sim::{SimClock, SimStatus, SphState};
use bevy::prelude::World;
use std::sync::Arc;

/// Per-particle values a front end can colour by.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ParticleField {
    #[default]
    Pressure,
    Speed,
    DensityDeviation,
    Kind,
}

impl ParticleField {
    pub const ALL: [ParticleField; 4] = [
        ParticleField::Pressure,
        ParticleField::Speed,
        ParticleField::DensityDeviation,
        ParticleField::Kind,
    ];
    pub fn label(self) -> &'static str {
        match self {
            ParticleField::Pressure => "pressure",
            ParticleField::Speed => "speed",
            ParticleField::DensityDeviation => "density deviation",
            ParticleField::Kind => "kind",
        }
    }
    pub fn unit(self) -> &'static str {
        match self {
            ParticleField::Pressure => "Pa",
            ParticleField::Speed => "m/s",
            ParticleField::DensityDeviation => "%",
            ParticleField::Kind => "",
        }
    }
}

/// A solid as drawn: its shape at the start and how far it has moved since.
#[derive(Clone, Debug)]
pub struct SolidView {
    pub name: String,
    pub tank: bool,
    pub shape: ShapeSpec,
    pub offset: [f64; 3],
    /// Index in `scene.obstacles` (None for the tank).
    pub obstacle: Option<usize>,
    /// Only fixed obstacles can be dragged (a prescribed motion is the scene's).
    pub draggable: bool,
}

/// One probe's first column against time.
#[derive(Clone, Debug)]
pub struct ProbeView {
    pub name: String,
    pub unit: &'static str,
    pub points: Vec<[f64; 2]>,
    /// Reference curve (same units), where the scene points at data; shared, not copied per frame.
    pub reference: Option<Arc<Vec<[f64; 2]>>>,
    pub reference_label: String,
}

/// Rates and shares measured since the previous frame.
#[derive(Clone, Debug, Default)]
pub struct Diagnostics {
    pub particles: usize,
    pub fluid_particles: usize,
    pub particle_steps_per_s: f64,
    /// Wall milliseconds per advection step, per stage (sync, bin, density, forces, integrate,
    /// diagnostics).
    pub stage_ms: crate::sim::state::PerStage,
    pub max_density_deviation: f64,
    pub total_energy: f64,
    /// Simulated seconds per wall second, measured.
    pub achieved_speed: f64,
}

/// Everything a front end draws, taken between two advection steps.
#[derive(Clone, Debug)]
pub struct Frame {
    pub dimension: usize,
    pub scene_name: String,
    pub time: f64,
    pub end_time: f64,
    pub advection_steps: u64,
    pub status: SimStatus,
    pub dx: f32,
    /// What runs the simulation: `GPU: adapter (backend)` or `CPU (why not the GPU)`.
    pub device: String,
    /// Positions padded to 3 components.
    pub pos: Vec<[f32; 3]>,
    pub vel: Vec<[f32; 3]>,
    pub speed: Vec<f32>,
    pub pressure: Vec<f32>,
    /// (ρ − ρ0)/ρ0 in percent.
    pub density_deviation: Vec<f32>,
    /// None for fluid, the owning solid's index for boundary particles.
    pub owner: Vec<Option<u16>>,
    /// Which particles are the air of a two-phase run (owner None too).
    pub air: Vec<bool>,
    /// Stable particle id (index into `entities`).
    pub id: Vec<u32>,
    /// The simulation world's entity of each particle id.
    pub entities: Arc<Vec<bevy::prelude::Entity>>,
    pub solids: Vec<SolidView>,
    pub probes: Vec<ProbeView>,
    pub diagnostics: Diagnostics,
    pub effects: Vec<Effect>,
    pub speed_target: f64,
    /// The scene as the simulation runs it (parameters as edited live).
    pub scene: crate::scene::SceneSpec,
    pub scene_path: Option<std::path::PathBuf>,
    /// The host's last message (saved, refused, guard trip).
    pub notice: Option<String>,
    /// The particle the inspector shows, as its entity in the simulation world holds it.
    pub inspected: Option<InspectedParticle>,
}

/// One particle read through the ECS: its entity and components.
#[derive(Clone, Copy, Debug)]
pub struct InspectedParticle {
    pub id: u32,
    pub entity: bevy::prelude::Entity,
    pub fluid: bool,
    pub state: crate::sim::entities::ParticleState,
}

impl Frame {
    pub fn field(&self, f: ParticleField) -> &[f32] {
        match f {
            ParticleField::Pressure => &self.pressure,
            ParticleField::Speed => &self.speed,
            ParticleField::DensityDeviation => &self.density_deviation,
            ParticleField::Kind => &[],
        }
    }
    pub fn running(&self) -> bool {
        self.status == SimStatus::Running
    }
}

/// What a live plot shows around its curves: the title, the legend (label, whether it is the
/// reference series) drawn *above* the plot so it can never cover a curve, and a note when the
/// data have not started.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotCaption {
    pub title: String,
    pub legend: Vec<(String, bool)>,
    pub note: Option<String>,
}

/// The caption of probe `p`'s plot. A single series needs no legend; a series with no samples,
/// or only zeros (a pressure sensor the water has not reached), says so instead of drawing an
/// empty frame that reads as a broken plot.
pub fn plot_caption(p: &ProbeView) -> PlotCaption {
    let legend = if p.reference.is_some() {
        vec![
            (p.reference_label.clone(), true),
            ("Sluice".to_string(), false),
        ]
    } else {
        vec![]
    };
    let note = if p.points.is_empty() {
        Some("no samples yet".to_string())
    } else if p.points.iter().all(|q| q[1] == 0.0) {
        Some(format!(
            "0 so far (t ≤ {:.3} s): the flow has not reached this probe",
            p.points.last().map_or(0.0, |q| q[0])
        ))
    } else {
        None
    };
    PlotCaption {
        title: format!("{} [{}]", p.name, p.unit),
        legend,
        note,
    }
}

#[cfg(test)]
mod tests {
    //! Contract (issue 15 item 4): a plot's legend is part of its caption, never inside the plot
    //! area (so it cannot cover the curves), and lists both series where there is a reference;
    //! a plot whose data have not started says so.
    use super::*;

    fn probe(points: Vec<[f64; 2]>, reference: bool) -> ProbeView {
        ProbeView {
            name: "P1".into(),
            unit: "Pa",
            points,
            reference: reference.then(|| Arc::new(vec![[0.0, 1.0]])),
            reference_label: "experiment".into(),
        }
    }

    #[test]
    fn legends_sit_in_the_caption_and_empty_plots_say_why() {
        let c = plot_caption(&probe(vec![[0.0, 0.0], [0.1, 5.0]], true));
        assert_eq!(
            c.legend,
            vec![("experiment".into(), true), ("Sluice".into(), false)]
        );
        assert_eq!(c.note, None);
        assert!(
            plot_caption(&probe(vec![[0.0, 1.0]], false))
                .legend
                .is_empty()
        );
        assert_eq!(
            plot_caption(&probe(vec![], false)).note.as_deref(),
            Some("no samples yet")
        );
        let waiting = plot_caption(&probe(vec![[0.0, 0.0], [0.2, 0.0]], true));
        assert!(waiting.note.unwrap().contains("not reached"));
    }
}

/// The frame of the app's current state (the host adds its own fields: rates, entities, notice).
pub fn frame_of<const D: usize>(world: &mut World) -> Frame {
    crate::sim::host_copy::sync_to_host::<D>(world);
    let mut q = world.query::<(&Probe, &ProbeSeries)>();
    let probes: Vec<ProbeView> = q
        .iter(world)
        .map(|(p, s)| {
            let (unit, col) = match &p.spec {
                ProbeSpec::WallLoad {
                    part: LoadPart::Moment,
                    ..
                } => ("", 0),
                ProbeSpec::Pressure { .. } | ProbeSpec::WallLoad { .. } => ("Pa", 0),
                ProbeSpec::WaterHeight { .. } | ProbeSpec::SurgeFront { .. } => ("m", 0),
                ProbeSpec::Energy { .. } => ("J", 3),
            };
            ProbeView {
                name: p.spec.name().to_owned(),
                unit,
                points: s
                    .times
                    .iter()
                    .zip(&s.rows)
                    .map(|(t, r)| [*t, r.get(col).copied().unwrap_or(f64::NAN)])
                    .collect(),
                reference: None,
                reference_label: String::new(),
            }
        })
        .collect();
    let st = world.resource::<SphState<D>>();
    let clock = world.resource::<SimClock>();
    let p = &st.particles;
    let rho0 = st.scheme.eos.rho0;
    let n = p.len();
    let mut f = Frame {
        dimension: D,
        scene_name: world.resource::<crate::sim::ActiveScene>().0.name.clone(),
        time: clock.time,
        end_time: clock.end_time,
        advection_steps: clock.advection_steps,
        status: world.resource::<SimStatus>().clone(),
        dx: st.dx,
        device: super::device::device_line(world),
        pos: p.pos.iter().map(|&x| x.padded()).collect(),
        vel: p.vel.iter().map(|&v| v.padded()).collect(),
        speed: p.vel.iter().map(|v| v.norm()).collect(),
        pressure: p.pressure.clone(),
        // Each phase about its own ρ0 (the air's in a two-phase run).
        density_deviation: p
            .rho
            .iter()
            .zip(&p.kind)
            .map(|(r, &k)| {
                let rho0 = st.scheme.eos_of(k).rho0;
                100.0 * (r - rho0) / rho0
            })
            .collect(),
        owner: p
            .kind
            .iter()
            .map(|k| match k {
                Kind::Fluid | Kind::Air => None,
                Kind::Boundary(o) => Some(*o),
            })
            .collect(),
        air: p.kind.iter().map(|&k| k == Kind::Air).collect(),
        id: p.id.clone(),
        entities: Arc::default(),
        solids: st
            .solids
            .iter()
            .zip(&st.solid_offsets)
            .map(|(s, o)| {
                let off = o.padded();
                SolidView {
                    name: s.name.clone(),
                    tank: false,
                    shape: ShapeSpec::Box {
                        min: vec![],
                        max: vec![],
                    },
                    offset: [off[0] as f64, off[1] as f64, off[2] as f64],
                    obstacle: None,
                    draggable: false,
                }
            })
            .collect(),
        probes,
        diagnostics: Diagnostics {
            particles: n,
            fluid_particles: p.fluid_count(),
            max_density_deviation: (0..n)
                .filter(|&i| p.kind[i].is_liquid())
                .map(|i| ((p.rho[i] - rho0) / rho0).abs() as f64)
                .fold(0.0, f64::max),
            total_energy: crate::sim::probes::energy(p, &st.scheme).iter().sum(),
            ..Default::default()
        },
        effects: vec![],
        speed_target: 1.0,
        scene: world.resource::<crate::sim::ActiveScene>().0.clone(),
        scene_path: None,
        notice: None,
        inspected: None,
    };
    if st.scheme.eos.is_gas() {
        f.diagnostics.max_density_deviation = f64::NAN;
    }
    f
}
