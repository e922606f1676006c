//! Particles, solids and probes as entities: solid entities are the authority for their
//! place and velocity (a system copies them into the core), and particle components mirror the core at the
//! cadence a reader asks for ([`ParticleMirror`]).

use super::probes::{Probe, ProbeSeries};
use super::state::*;
use crate::core::particles::Kind;
use crate::core::vector::Vect;
use crate::geometry::solid::SolidGeometry;
use bevy::prelude::*;
use std::time::Instant;

/// A particle; `id` indexes the core's `slot_of_id`.
#[derive(Component, Clone, Copy, Debug)]
pub struct Particle {
    pub id: u32,
    pub fluid: bool,
}

/// A particle's state as of the last mirrored advection step (3 components whatever the
/// dimension): written only while a [`ParticleMirror`] asks for it.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct ParticleState {
    pub position: [f32; 3],
    pub velocity: [f32; 3],
    pub density: f32,
    pub pressure: f32,
}

/// A solid body: the tank or an obstacle. Its boundary particles are its children.
#[derive(Component, Clone, Debug)]
pub struct Solid {
    pub index: u16,
    pub name: String,
}

/// Marks the tank's solid.
#[derive(Component, Clone, Copy, Debug)]
pub struct Tank;

/// Marks an obstacle's solid.
#[derive(Component, Clone, Copy, Debug)]
pub struct Obstacle;

/// A solid's place and motion; the entity is the authority for both, and [`solids_into_core`]
/// hands them to the core at the start of the next step. Write `velocity` to move the solid
/// (the sandbox's drag does); write `offset` (how far it sits from its scene position) to place
/// it there at once. The core's integration of the velocity is written back to `offset` after
/// every step.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct SolidPose {
    pub offset: [f32; 3],
    pub velocity: [f32; 3],
}

/// Asks for the particle entities' [`ParticleState`] to be written every `every` advection
/// steps. Without it nothing is written: a batch run that reads only the core arrays pays
/// nothing for the entities. Insert it from the system (or front end) that reads them.
#[derive(Resource, Clone, Copy, Debug)]
pub struct ParticleMirror {
    pub every: u32,
}

/// Whether this step's particle states are wanted.
pub fn particle_mirror_due(mirror: Option<Res<ParticleMirror>>, clock: Res<SimClock>) -> bool {
    mirror.is_some_and(|m| clock.advection_steps % u64::from(m.every.max(1)) == 0)
}

/// An obstacle's shape as the scene gives it (scene coordinates; `SolidPose` moves it).
#[derive(Component, Clone, Debug)]
pub struct Shape(pub crate::scene::ShapeSpec);

/// An obstacle's prescribed motion.
#[derive(Component, Clone, Debug)]
pub struct Motion(pub crate::scene::MotionSpec);

/// Particle entities by particle id.
#[derive(Resource, Clone, Debug, Default)]
pub struct ParticleEntities(pub Vec<Entity>);

/// Startup: one entity per solid, per particle (boundary particles as children of their solid)
/// and per probe.
pub fn spawn_entities<const D: usize>(world: &mut World) {
    let (solids, particles, probes) = {
        let st = world.resource::<SphState<D>>();
        // A run restored from a checkpoint starts its solids where they had moved to.
        let solids: Vec<(String, bool, SolidPose)> = st
            .solids
            .iter()
            .zip(&st.solid_offsets)
            .map(|(s, offset)| {
                (
                    s.name.clone(),
                    matches!(s.geometry, SolidGeometry::Tank { .. }),
                    SolidPose {
                        offset: offset.padded(),
                        velocity: s.velocity.padded(),
                    },
                )
            })
            .collect();
        let p = &st.particles;
        let mut by_id: Vec<(u32, Kind, ParticleState)> = (0..p.len())
            .map(|i| {
                (
                    p.id[i],
                    p.kind[i],
                    ParticleState {
                        position: p.pos[i].padded(),
                        velocity: p.vel[i].padded(),
                        density: p.rho[i],
                        pressure: p.pressure[i],
                    },
                )
            })
            .collect();
        by_id.sort_by_key(|x| x.0);
        let scene = &world.resource::<super::sets::ActiveScene>().0;
        (
            solids,
            by_id,
            (scene.probes.clone(), scene.obstacles.clone()),
        )
    };
    let (probes, obstacles) = probes;
    let mut obstacles = obstacles.into_iter();
    let solid_entities: Vec<Entity> = solids
        .into_iter()
        .enumerate()
        .map(|(k, (name, tank, pose))| {
            let mut e = world.spawn((
                Solid {
                    index: k as u16,
                    name,
                },
                pose,
            ));
            if tank {
                e.insert(Tank);
            } else if let Some(o) = obstacles.next() {
                e.insert((Obstacle, Shape(o.shape), Motion(o.motion)));
            }
            e.id()
        })
        .collect();
    let mut entities = Vec::with_capacity(particles.len());
    let fluid: Vec<_> = particles
        .iter()
        .filter(|x| x.1.is_fluid())
        .map(|&(id, _, s)| (Particle { id, fluid: true }, s))
        .collect();
    let fluid_ids: Vec<u32> = particles
        .iter()
        .filter(|x| x.1.is_fluid())
        .map(|x| x.0)
        .collect();
    let mut pairs: Vec<(u32, Entity)> = fluid_ids
        .into_iter()
        .zip(world.spawn_batch(fluid))
        .collect();
    let boundary: Vec<_> = particles
        .iter()
        .filter_map(|&(id, kind, s)| match kind {
            Kind::Boundary(owner) => Some((
                id,
                (
                    Particle { id, fluid: false },
                    s,
                    ChildOf(solid_entities[owner as usize]),
                ),
            )),
            Kind::Fluid | Kind::Air => None,
        })
        .collect();
    let boundary_ids: Vec<u32> = boundary.iter().map(|b| b.0).collect();
    pairs.extend(
        boundary_ids
            .into_iter()
            .zip(world.spawn_batch(boundary.into_iter().map(|b| b.1))),
    );
    pairs.sort_by_key(|p| p.0);
    entities.extend(pairs.into_iter().map(|p| p.1));
    world.insert_resource(ParticleEntities(entities));
    for spec in probes {
        world.spawn((Probe { spec: spec.clone() }, ProbeSeries::for_probe(&spec)));
    }
}

/// Prepare: each solid entity into the core. Its velocity is handed to the core, where its
/// boundary particles and the wall's Riemann state take it from. Its offset is compared with
/// the core's: they differ only when something wrote the entity since the last writeback (the
/// core's own motion is written back every step), and then the solid is placed there — its
/// boundary particles shift by the difference before this step's binning. Fluid the solid now
/// overlaps by more than `PUT_BACK_DEPTH` is put on its nearest face by the walls' put-back
/// (`PutBack`) at the first sub-step and counted in `wall_put_backs`: a
/// placement is an event, not a motion.
pub fn solids_into_core<const D: usize>(
    mut st: ResMut<SphState<D>>,
    solids: Query<(&Solid, &SolidPose)>,
) {
    let st = &mut *st;
    for (solid, pose) in &solids {
        let k = solid.index as usize;
        let Some(s) = st.solids.get_mut(k) else {
            continue;
        };
        s.velocity = Vect(std::array::from_fn(|i| pose.velocity[i]));
        let wanted = Vect::<D>(std::array::from_fn(|i| pose.offset[i]));
        let shift = wanted - st.solid_offsets[k];
        if shift == Vect::ZERO {
            continue;
        }
        st.solid_offsets[k] = wanted;
        let p = &mut st.particles;
        for (x, kind) in p.pos.iter_mut().zip(&p.kind) {
            if *kind == Kind::Boundary(solid.index) {
                *x += shift;
            }
        }
    }
}

/// Writeback: how far each solid has moved, every step (a handful of entities).
pub fn write_back_solids<const D: usize>(
    st: Res<SphState<D>>,
    mut solids: Query<(&Solid, &mut SolidPose)>,
) {
    for (solid, mut pose) in &mut solids {
        pose.offset = st.solid_offsets[solid.index as usize].padded();
    }
}

/// Writeback: core arrays into `ParticleState` components, in parallel, on the steps a
/// [`ParticleMirror`] asks for.
pub fn write_back_particles<const D: usize>(
    st: Res<SphState<D>>,
    mut particles: Query<(&Particle, &mut ParticleState)>,
    mut timers: ResMut<StageTimers>,
) {
    let t0 = Instant::now();
    let p = &st.particles;
    particles.par_iter_mut().for_each(|(particle, mut state)| {
        let k = st.slot_of_id[particle.id as usize] as usize;
        *state = ParticleState {
            position: p.pos[k].padded(),
            velocity: p.vel[k].padded(),
            density: p.rho[k],
            pressure: p.pressure[k],
        };
    });
    timers.add(Stage::Sync, t0);
}
