//! Turns a validated scene into the core's particle arrays, scheme constants and solid table.

use super::spec::*;
use crate::core::eos::Eos;
use crate::core::kernel::Kernel;
use crate::core::lattice::lattice_indices;
use crate::core::lattice_sums::{lattice_moment, lattice_sigma};
use crate::core::particles::{Kind, Particles};
use crate::core::periodic::PeriodicBox;
use crate::core::scheme::{Cfl, Scheme, SolidMotion, TurbulenceModel};
use crate::core::vector::Vect;
use crate::geometry::{SealedFaces, SolidShape, clear_of_solids, shape::lattice_step};

pub use super::derived::{Derived, derived_numbers, wall_layers};
pub use crate::geometry::solid::{SolidGeometry, SolidInfo};

fn vect<const D: usize>(v: &[f64]) -> Vect<D> {
    Vect::from_slice(v)
}

/// The core shape of an obstacle spec.
pub fn solid_shape<const D: usize>(shape: &ShapeSpec) -> SolidShape<D> {
    match shape {
        ShapeSpec::Box { min, max } => SolidShape::Box {
            min: vect(min),
            max: vect(max),
        },
        ShapeSpec::Sphere { center, radius } => SolidShape::Ball {
            center: vect(center),
            radius: *radius as f32,
        },
        ShapeSpec::Polygon { vertices } => SolidShape::Polygon {
            vertices: vertices
                .iter()
                .map(|v| [v[0] as f32, v[1] as f32])
                .collect(),
        },
    }
}

/// The scheme constants of a scene.
pub fn scheme<const D: usize>(s: &SceneSpec, solids: &[SolidInfo<D>]) -> Scheme<D> {
    let dr = derived_numbers(s);
    let kernel = Kernel::new(s.kernel, D, dr.h);
    let gravity = if s.effects.contains(&Effect::Gravity) {
        vect(&s.gravity)
    } else {
        Vect::ZERO
    };
    Scheme {
        kernel,
        eos: Eos {
            law: s.fluid.eos,
            rho0: s.fluid.density as f32,
            c0: dr.c0,
        },
        riemann: s.riemann,
        pair_scheme: s.scheme,
        gravity,
        pressure_floor: s.fluid.pressure_floor as f32,
        conductivity: s.fluid.conductivity as f32,
        viscosity: if s.effects.contains(&Effect::Viscosity) {
            s.fluid.viscosity as f32
        } else {
            0.0
        },
        cfl: Cfl {
            advection: s.cfl.advection as f32,
            acoustic: s.cfl.acoustic as f32,
            viscous: s.cfl.viscous as f32,
        },
        reference_velocity: dr.reference_velocity,
        solids: solids
            .iter()
            .map(|so| SolidMotion {
                velocity: so.velocity,
                acceleration: Vect::ZERO,
            })
            .collect(),
        lattice_sigma: lattice_sigma::<D>(&kernel, dr.dx),
        gradient_scale: match s.pressure_gradient {
            PressureGradient::LatticeNormalised => 1.0 / lattice_moment::<D>(&kernel, dr.dx),
            PressureGradient::Raw => 1.0,
        },
        periodic: periodic_box::<D>(s),
        adaptive_eta: s
            .effects
            .contains(&Effect::AdaptiveSmoothingLength)
            .then_some(s.smoothing_ratio as f32),
        turbulence: s
            .effects
            .contains(&Effect::Turbulence)
            .then(|| TurbulenceModel::new::<D>(s.fluid.smagorinsky as f32, dr.dx, &kernel)),
        air: super::air::air_phase(s, &dr),
        pair_records: s.effects.iter().any(|e| {
            matches!(
                e,
                Effect::ParticleShifting | Effect::EnergyEquation | Effect::Turbulence
            )
        }),
    }
}

/// The scene's periodic box in core form.
pub fn periodic_box<const D: usize>(s: &SceneSpec) -> Option<PeriodicBox<D>> {
    let p = s.periodic.as_ref()?;
    let (lo, hi): (Vect<D>, Vect<D>) = (vect(&p.min), vect(&p.max));
    let mut wraps = [true; D];
    if let Some(axes) = &p.axes {
        for (w, a) in wraps.iter_mut().zip(axes) {
            *w = *a;
        }
    }
    Some(PeriodicBox {
        lo,
        len: hi - lo,
        wraps,
    })
}

/// Velocity and pressure of an initial flow at `x` (relative to the block's corner).
fn initial_flow<const D: usize>(
    flow: InitialFlow,
    x: Vect<D>,
    rho0: f32,
) -> (Vect<D>, Option<f32>) {
    match flow {
        InitialFlow::TaylorGreen {
            amplitude,
            wavelength,
            background_pressure,
        } => {
            let (u0, k) = (amplitude as f32, std::f32::consts::TAU / wavelength as f32);
            let mut v = Vect::ZERO;
            if D >= 2 {
                let (sx, cx) = (k * x[0]).sin_cos();
                let (sy, cy) = (k * x[1]).sin_cos();
                v[0] = u0 * sx * cy;
                v[1] = -u0 * cx * sy;
            }
            let p = if D >= 2 {
                0.25 * rho0 * u0 * u0 * ((2.0 * k * x[0]).cos() + (2.0 * k * x[1]).cos())
            } else {
                0.0
            };
            (v, Some(background_pressure as f32 + p))
        }
    }
}

/// Coordinates along one tank axis: `layers` outside each face and the interior points, which are
/// spread evenly so that the first and last sit half a (local) spacing from the faces. Each comes
/// with whether it is in a wall layer and the spacing it stands for along this axis.
fn tank_axis(
    min: f32,
    max: f32,
    dx: f32,
    layers: usize,
    high_layers: bool,
) -> Vec<(f32, bool, f32)> {
    let (n, step) = lattice_step(max - min, dx);
    let mut out = Vec::new();
    for l in (0..layers).rev() {
        out.push((min - (l as f32 + 0.5) * dx, true, dx));
    }
    for k in 0..n {
        out.push((min + (k as f32 + 0.5) * step, false, step));
    }
    if high_layers {
        for l in 0..layers {
            out.push((max + (l as f32 + 0.5) * dx, true, dx));
        }
    }
    out
}

/// Builds every particle of the scene: fluid blocks (in hydrostatic balance under gravity), tank
/// walls (solid 0 when there is a tank) and obstacles.
pub fn build_particles<const D: usize>(s: &SceneSpec) -> (Particles<D>, Vec<SolidInfo<D>>) {
    let dr = derived_numbers(s);
    let dx = dr.dx;
    let rho0 = s.fluid.density as f32;
    let eos = Eos {
        law: s.fluid.eos,
        rho0,
        c0: dr.c0,
    };
    let mut parts = Particles::<D>::default();
    let mut solids = Vec::new();
    let obstacle_shapes: Vec<SolidShape<D>> =
        s.obstacles.iter().map(|o| solid_shape(&o.shape)).collect();

    for b in &s.fluid_blocks {
        let (lo, hi): (Vect<D>, Vect<D>) = (vect(&b.min), vect(&b.max));
        let v = b.velocity.as_deref().map(vect::<D>).unwrap_or(Vect::ZERO);
        // The block is filled exactly: a length that is not a multiple of dx gets a spacing
        // stretched by under dx/(2n), never particles past its faces (at dx = 5 cm the SPHERIC
        // column's 1.228 m would otherwise end 2.2 cm inside the far wall and be blown off it).
        let (mut counts, mut step) = ([0usize; D], Vect::<D>::ZERO);
        for k in 0..D {
            (counts[k], step[k]) = lattice_step(hi[k] - lo[k], dx);
        }
        let block_volume: f32 = step.0.iter().product();
        // ĝ in f64: sqrt(g²) = |g| exactly, so an axis-aligned gravity gives ĝ = ±1 exactly.
        let g_norm = s.gravity.iter().map(|g| g * g).sum::<f64>().sqrt();
        let mut g_unit = Vect::<D>::ZERO;
        if dr.gravity_magnitude > 0.0 {
            for k in 0..D {
                g_unit[k] = (s.gravity[k] / g_norm) as f32;
            }
        }
        let mut top_corner = hi;
        for k in 0..D {
            if g_unit[k] > 0.0 {
                top_corner[k] = lo[k];
            }
        }
        let jitter = b.jitter.unwrap_or(0.0) as f32 * dx;
        let mut seed = 0x9e37_79b9_7f4a_7c15u64 ^ parts.len() as u64;
        for idx in lattice_indices(counts) {
            let mut x = lo;
            for k in 0..D {
                x[k] += (idx[k] as f32 + 0.5) * step[k];
            }
            // A block fills around the obstacles in it, as GenCase's voids and SPHinXsys's shape
            // subtraction do: the lattice points inside a solid are left out, and the rest keep
            // the block's hydrostatic start.
            if !clear_of_solids(&obstacle_shapes, x) {
                continue;
            }
            if jitter > 0.0 {
                for k in 0..D {
                    x[k] += jitter * (2.0 * unit_random(&mut seed) - 1.0);
                }
            }
            let (v, flow_p) = match b.flow {
                Some(flow) => initial_flow(flow, x - lo, rho0),
                None => (v, None),
            };
            let (rho, p, e) = if let Some(p) = flow_p.filter(|_| !eos.is_gas()) {
                (eos.density_for_pressure(p), p, 0.0)
            } else if eos.is_gas() {
                let rho = b.density.unwrap_or(1.0) as f32;
                let p = b.pressure.unwrap_or(1.0) as f32;
                (rho, p, eos.energy_for_state(rho, p))
            } else {
                // Start in hydrostatic balance below the block's own top *along gravity*: the
                // depth is measured along ĝ from the block's corner furthest against it, so a
                // flow driven along x starts with its pressure gradient along x (with g along
                // the last axis this is the block's top face, hi − x, bit for bit).
                let depth = (0..D)
                    .map(|k| g_unit[k] * (x[k] - top_corner[k]))
                    .sum::<f32>()
                    .max(0.0);
                let p = rho0 * dr.gravity_magnitude * depth;
                (eos.density_for_pressure(p), p, 0.0)
            };
            let c = eos.sound_speed(rho, p);
            // Mass = the particle's initial density times its share of the block's volume, for
            // liquids too: a particle compressed by the column above it holds ρ(p)·V. With ρ0·V
            // a density summation over the uncompressed lattice would return ρ0 and wipe out
            // the hydrostatic start (3904 Pa at the seed column's foot fell to ~40 Pa).
            let mass = rho * block_volume;
            parts.push(Kind::Fluid, x, v, rho, p, c, e, mass);
        }
    }

    let thickness = dr.wall_thickness();
    if let Some(t) = &s.tank {
        let owner = solids.len() as u16;
        let (lo, hi): (Vect<D>, Vect<D>) = (vect(&t.min), vect(&t.max));
        let axes: Vec<Vec<(f32, bool, f32)>> = (0..D)
            .map(|k| {
                tank_axis(
                    lo[k],
                    hi[k],
                    dx,
                    dr.wall_layers,
                    !(t.open_top && k == D - 1),
                )
            })
            .collect();
        let mut counts = [0usize; D];
        for k in 0..D {
            counts[k] = axes[k].len();
        }
        for idx in lattice_indices(counts) {
            let mut x = Vect::<D>::ZERO;
            let mut in_wall = false;
            let mut volume = 1.0f32;
            for k in 0..D {
                let (coord, wall, spacing) = axes[k][idx[k]];
                x[k] = coord;
                in_wall |= wall;
                volume *= spacing;
            }
            if in_wall {
                parts.push(
                    Kind::Boundary(owner),
                    x,
                    Vect::ZERO,
                    rho0,
                    0.0,
                    dr.c0,
                    0.0,
                    rho0 * volume,
                );
            }
        }
        solids.push(SolidInfo {
            name: "tank".into(),
            geometry: SolidGeometry::Tank {
                interior: SolidShape::Box { min: lo, max: hi },
                open_top: t.open_top,
            },
            velocity: Vect::ZERO,
        });
    }

    for (k, o) in s.obstacles.iter().enumerate() {
        let owner = solids.len() as u16;
        let shape = solid_shape::<D>(&o.shape);
        let velocity = match &o.motion {
            MotionSpec::Fixed => Vect::ZERO,
            MotionSpec::Velocity(v) => vect(v),
        };
        // Each dummy particle holds its own stretched cell's volume, not dx^D, or the wall reads
        // thinner than it is and loaded fluid leans into it (docs/decisions.md, SPHERIC's box).
        let (lattice, cell) = shape.boundary_lattice(dx, thickness);
        let sealed = match (&shape, &s.tank) {
            (SolidShape::Box { min, max }, Some(t)) => SealedFaces::of_box_in_tank(
                *min,
                *max,
                vect(&t.min),
                vect(&t.max),
                t.open_top,
                velocity,
                1e-3 * dx,
            ),
            _ => SealedFaces::default(),
        };
        for x in lattice {
            parts.push(
                Kind::Boundary(owner),
                x,
                velocity,
                rho0,
                0.0,
                dr.c0,
                0.0,
                rho0 * cell,
            );
        }
        let name = if o.name.is_empty() {
            format!("obstacle {k}")
        } else {
            o.name.clone()
        };
        solids.push(SolidInfo {
            name,
            geometry: SolidGeometry::Obstacle { shape, sealed },
            velocity,
        });
    }
    for i in 0..parts.len() {
        if let Kind::Boundary(o) = parts.kind[i] {
            parts.normal[i] = solids[o as usize].surface_normal(parts.pos[i]);
        }
    }
    super::air::fill_with_air(&mut parts, s, &solids, &dr);
    (parts, solids)
}

/// A uniform number in [0, 1) from a splitmix64 sequence: reproducible scene jitter without a
/// random-number crate in the core.
fn unit_random(state: &mut u64) -> f32 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    (z >> 40) as f32 / (1u64 << 24) as f32
}
