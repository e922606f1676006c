//! The solids as the sandbox sees them: their entities' poses and velocities (the solids'
//! authority) and a scene shape moved by a pose.

use crate::scene::ShapeSpec;
use crate::sim::entities::{Solid, SolidPose};
use bevy::prelude::*;

/// `shape` moved by `by`.
pub fn translated(shape: &ShapeSpec, by: &[f64]) -> ShapeSpec {
    let add = |v: &[f64]| v.iter().zip(by).map(|(a, b)| a + b).collect::<Vec<_>>();
    match shape {
        ShapeSpec::Box { min, max } => ShapeSpec::Box {
            min: add(min),
            max: add(max),
        },
        ShapeSpec::Sphere { center, radius } => ShapeSpec::Sphere {
            center: add(center),
            radius: *radius,
        },
        ShapeSpec::Polygon { vertices } => ShapeSpec::Polygon {
            vertices: vertices
                .iter()
                .map(|v| [v[0] + by[0], v[1] + by.get(1).copied().unwrap_or(0.0)])
                .collect(),
        },
    }
}

/// Each solid's pose by solid index, from its entity (the solids' authority).
fn solid_poses(world: &World) -> Vec<SolidPose> {
    let Some(mut q) = world.try_query::<(&Solid, &SolidPose)>() else {
        return vec![];
    };
    let mut poses: Vec<(u16, SolidPose)> = q.iter(world).map(|(s, p)| (s.index, *p)).collect();
    poses.sort_by_key(|p| p.0);
    poses.into_iter().map(|p| p.1).collect()
}

/// How far each solid has moved, in the scene's `d` coordinates.
pub(super) fn solid_offsets(world: &World, d: usize) -> Vec<Vec<f64>> {
    solid_poses(world)
        .iter()
        .map(|p| p.offset[..d].iter().map(|&x| x as f64).collect())
        .collect()
}

pub(super) fn solid_velocities(world: &World, d: usize) -> Vec<Vec<f64>> {
    solid_poses(world)
        .iter()
        .map(|p| p.velocity[..d].iter().map(|&x| x as f64).collect())
        .collect()
}

/// Moves solid `k` at `v` from the next step on: written to its entity, which the core reads.
pub(super) fn set_solid_velocity(world: &mut World, k: usize, v: &[f64]) {
    let mut q = world.query::<(&Solid, &mut SolidPose)>();
    for (solid, mut pose) in q.iter_mut(world) {
        if solid.index as usize == k {
            pose.velocity = [0.0; 3];
            for (p, &x) in pose.velocity.iter_mut().zip(v) {
                *p = x as f32;
            }
        }
    }
}

