//! Time integration: the dual-criteria step sizes and the pieces of an acoustic sub-step.
//!
//! A sub-step is symplectic (position-Verlet, as in SPHinXsys): half kick of ρ, new pressure,
//! momentum rates and a full velocity kick, half drift; continuity rates with the *new*
//! velocity, second half kick of ρ, half drift. Updating ρ and v from rates taken at the same
//! point instead (both from one evaluation) is forward Euler on the acoustic waves and grows
//! energy without bound.

use super::eos::Eos;
use super::particles::{Kind, Particles};
use super::scheme::Scheme;
use super::vector::Vect;
use rayon::prelude::*;

/// Advection step: Δt_adv = CFL_adv·h / max(U_ref, max|v|), and the viscous limit when viscous.
pub fn advection_dt<const D: usize>(
    parts: &Particles<D>,
    scheme: &Scheme<D>,
    viscous: bool,
) -> f32 {
    let vmax = max_speed(parts);
    let h = if scheme.adaptive() {
        smallest_fluid_h(parts)
    } else {
        scheme.h()
    };
    // The largest ν + ν_t of a fluid particle; ν_t is zero without `Turbulence`, so the
    // reduction over it is skipped there.
    let nu_t = if viscous && scheme.turbulence.is_some() {
        (0..parts.len())
            .into_par_iter()
            .with_min_len(1024)
            .filter(|&i| parts.kind[i].is_fluid())
            .map(|i| parts.eddy_viscosity[i])
            .reduce(|| 0.0f32, f32::max)
    } else {
        0.0
    };
    advection_dt_at(vmax, h, scheme, viscous, nu_t)
}

/// Δt_adv from the largest speed `vmax`, the smallest h and the largest eddy viscosity (a
/// device measures them itself).
pub fn advection_dt_at<const D: usize>(
    vmax: f32,
    h: f32,
    scheme: &Scheme<D>,
    viscous: bool,
    nu_t: f32,
) -> f32 {
    let mut dt = scheme.cfl.advection * h / vmax.max(scheme.reference_velocity).max(1e-12);
    if viscous {
        let nu = scheme.largest_kinematic_viscosity() + nu_t;
        if nu > 0.0 {
            dt = dt.min(scheme.cfl.viscous * scheme.h() * scheme.h() / nu);
        }
    }
    dt
}

/// Acoustic step: Δt_ac = CFL_ac·h / max(c + |v|) over fluid particles.
pub fn acoustic_dt<const D: usize>(parts: &Particles<D>, scheme: &Scheme<D>) -> f32 {
    if scheme.adaptive() {
        // Each particle's own h: a compressed region (small h) sets the step.
        return (0..parts.len())
            .into_par_iter()
            .with_min_len(1024)
            .filter(|&i| parts.kind[i].is_fluid())
            .map(|i| {
                scheme.cfl.acoustic * parts.h[i] / (parts.c[i] + parts.vel[i].norm()).max(1e-12)
            })
            .reduce(|| f32::MAX, f32::min);
    }
    let signal = (0..parts.len())
        .into_par_iter()
        .with_min_len(1024)
        .filter(|&i| parts.kind[i].is_fluid())
        .map(|i| parts.c[i] + parts.vel[i].norm())
        .reduce(|| 0.0f32, f32::max);
    acoustic_dt_at(signal, scheme)
}

/// Δt_ac from the largest c + |v| (fixed h).
pub fn acoustic_dt_at<const D: usize>(signal: f32, scheme: &Scheme<D>) -> f32 {
    scheme.cfl.acoustic * scheme.h() / signal.max(1e-12)
}

/// Smallest smoothing length of a fluid particle.
fn smallest_fluid_h<const D: usize>(parts: &Particles<D>) -> f32 {
    (0..parts.len())
        .into_par_iter()
        .with_min_len(1024)
        .filter(|&i| parts.kind[i].is_fluid())
        .map(|i| parts.h[i])
        .reduce(|| f32::MAX, f32::min)
}

/// Largest fluid speed.
pub fn max_speed<const D: usize>(parts: &Particles<D>) -> f32 {
    (0..parts.len())
        .into_par_iter()
        .with_min_len(1024)
        .filter(|&i| parts.kind[i].is_fluid())
        .map(|i| parts.vel[i].norm())
        .reduce(|| 0.0f32, f32::max)
}

/// ρ += dt·dρ/dt, then p and c (fluid only): the half kick before the momentum pass, one sweep.
pub fn kick_density_and_pressure<const D: usize>(
    parts: &mut Particles<D>,
    scheme: &Scheme<D>,
    dt: f32,
) {
    let Particles {
        rho,
        drho,
        energy: e,
        pressure,
        c,
        kind,
        ..
    } = parts;
    rho.par_iter_mut()
        .zip(pressure.par_iter_mut())
        .zip(c.par_iter_mut())
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, ((r, p), c))| {
            if kind[i].is_fluid() {
                *r += drho[i] * dt;
                (*p, *c) = state_of(scheme, kind[i], *r, e[i]);
            }
        });
}

/// p and c of a fluid particle from ρ (and e) through its phase's equation of state.
#[inline(always)]
fn state_of<const D: usize>(scheme: &Scheme<D>, kind: Kind, rho: f32, e: f32) -> (f32, f32) {
    let eos = scheme.eos_of(kind);
    let p = eos.pressure(rho, e);
    (p, eos.sound_speed(rho, p))
}

/// v += dt(a + a_prior), e += dt·de/dt (fluid only), then x += drift·v for every particle
/// (boundary particles carry their solid's velocity): the kick and the half drift, one sweep.
pub fn kick_velocity_and_drift<const D: usize>(parts: &mut Particles<D>, dt: f32, drift: f32) {
    let Particles {
        pos,
        vel,
        energy: e,
        acc,
        energy_rate: de,
        acc_prior,
        kind,
        ..
    } = parts;
    vel.par_iter_mut()
        .zip(e.par_iter_mut())
        .zip(pos.par_iter_mut())
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, ((v, en), x))| {
            if kind[i].is_fluid() {
                *v += (acc[i] + acc_prior[i]) * dt;
                *en += de[i] * dt;
            }
            *x += *v * drift;
        });
}

/// ρ += dt·dρ/dt (fluid only), then x += drift·v for every particle (the last half kick and half
/// drift), then `after(x, v)` for each fluid particle (the walls' put-back net), one sweep;
/// returns what `after` gave, joined by `join` from `none`, and the largest c + |v| of a fluid
/// particle as the sweep left it — the next sub-step's Δt ([`acoustic_dt_at`]) without a sweep
/// and a fork–join of its own. Per particle the same operations as the three passes they were,
/// one after another, and a maximum does not depend on the order it is taken in, so the bits are
/// theirs.
pub fn kick_density_and_drift<const D: usize, R: Copy + Send + Sync>(
    parts: &mut Particles<D>,
    dt: f32,
    drift: f32,
    none: R,
    after: impl Fn(&mut Vect<D>, &mut Vect<D>) -> R + Sync,
    join: impl Fn(R, R) -> R + Sync,
) -> (R, f32) {
    let Particles {
        pos,
        vel,
        rho,
        drho,
        c,
        kind,
        ..
    } = parts;
    rho.par_iter_mut()
        .zip(pos.par_iter_mut())
        .zip(vel.par_iter_mut())
        .enumerate()
        .with_min_len(1024)
        .map(|(i, ((r, x), v))| {
            let fluid = kind[i].is_fluid();
            if fluid {
                *r += drho[i] * dt;
            }
            *x += *v * drift;
            if !fluid {
                return (none, 0.0f32);
            }
            let out = after(x, v);
            (out, c[i] + v.norm())
        })
        .reduce(|| (none, 0.0f32), |a, b| (join(a.0, b.0), f32::max(a.1, b.1)))
}

/// Adds a uniform body force (gravity) to the pressure acceleration of fluid particles.
pub fn add_body_force<const D: usize>(parts: &mut Particles<D>, g: Vect<D>) {
    let Particles { acc, kind, .. } = parts;
    acc.par_iter_mut()
        .zip(kind.par_iter())
        .with_min_len(1024)
        .for_each(|(a, k)| {
            if k.is_fluid() {
                *a += g;
            }
        });
}

/// p and c from ρ (and e) through the equation of state, fluid only.
pub fn update_pressure<const D: usize>(parts: &mut Particles<D>, scheme: &Scheme<D>) {
    let Particles {
        rho,
        energy: e,
        pressure,
        c,
        kind,
        ..
    } = parts;
    pressure
        .par_iter_mut()
        .zip(c.par_iter_mut())
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, (p, c))| {
            if kind[i].is_fluid() {
                (*p, *c) = state_of(scheme, kind[i], rho[i], e[i]);
            }
        });
}

/// ρ ← max(ρ, ρ(floor)), p ← max(p, floor) for liquid particles (not the air of a two-phase
/// run, whose gauge pressure may fall below the ambient's): where a single-phase liquid
/// would go into tension (flow separating from a body's top or lee, a column's corner leaving a
/// wall), a real one ventilates (air from the free surface reaches it: gauge pressure 0) or
/// cavitates (vapour pressure; Brennen 1995, *Cavitation and Bubble Dynamics*, ch. 1: water in
/// practice holds no tension below it). The density is held too: a particle at the floor
/// pressure has nothing pulling it back, and with p floored alone its continuity density keeps
/// falling as it drifts off (docs/decisions.md); the volume it would gain is the air's. Mass is the
/// particles' and unaffected. Returns how many particles were floored.
pub fn floor_pressure<const D: usize>(parts: &mut Particles<D>, eos: &Eos, floor: f32) -> u64 {
    let rho_floor = eos.density_for_pressure(floor);
    let Particles {
        rho,
        pressure,
        c,
        kind,
        ..
    } = parts;
    pressure
        .par_iter_mut()
        .zip(rho.par_iter_mut())
        .zip(c.par_iter_mut())
        .zip(kind.par_iter())
        .with_min_len(1024)
        .map(|(((p, rho), c), k)| {
            if k.is_liquid() && *p < floor {
                *rho = rho_floor;
                *p = floor;
                *c = eos.sound_speed(rho_floor, floor);
                1
            } else {
                0
            }
        })
        .sum()
}

#[cfg(test)]
mod tests {
    //! Contract: the pressure floor lifts only liquid pressures below it (with their density to
    //! the floor's), and leaves other particles, the air and walls alone. Broken once (2026-12-15): with the
    //! density left as it was, the test failed.
    use super::*;
    use crate::core::particles::Kind;
    use crate::core::vector::Vect;

    #[test]
    fn floor_lifts_only_fluid_pressure_below_it() {
        let mut p = Particles::<2>::default();
        for (kind, pressure) in [
            (Kind::Fluid, -500.0),
            (Kind::Fluid, 300.0),
            (Kind::Boundary(0), -500.0),
            (Kind::Air, -500.0),
        ] {
            p.push(
                kind,
                Vect::ZERO,
                Vect::ZERO,
                999.0,
                pressure,
                20.0,
                0.0,
                1.0,
            );
        }
        let eos = Eos {
            law: crate::core::eos::EquationOfState::Linear,
            rho0: 1000.0,
            c0: 20.0,
        };
        assert_eq!(floor_pressure(&mut p, &eos, 0.0), 1);
        assert_eq!(p.pressure, vec![0.0, 300.0, -500.0, -500.0]);
        // The floored particle sits at the floor's density (ρ0 for 0 Pa); the others keep theirs.
        assert_eq!(p.rho, vec![1000.0, 999.0, 999.0, 999.0]);
        // A cavitation floor below every pressure changes nothing.
        assert_eq!(floor_pressure(&mut p, &eos, -99e3), 0);
    }
}
