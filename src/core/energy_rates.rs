//! The internal-energy equation of ideal gases: the work of the momentum equation's interface
//! states, and Price's conduction between pairs.

use super::grid::{NeighbourList, Pair};
use super::particles::Particles;
use super::rates::{GradH, Peer, PeerRecords, gather, solve_pair};
use super::reconstruction::{OwnStates, PairStates, Reconstructed, gradients_for};
use super::scheme::Scheme;

/// de/dt = (2/ρ_i) Σ_j V_j p* (v̄_i − v*)·∇_i W_ij: the work of the same interface states the
/// momentum equation uses (the grad-h weights of [`GradH`] under an adaptive smoothing length),
/// so that Σ m (½v² + e) is conserved. v̄_i = v_i + ½ dt (dv_i/dt) is the sub-step's mean
/// velocity: the kick changes ½ m v² by exactly m v̄·a dt, so with v̄ here the internal energy
/// takes what the kinetic energy gives, including the O(a² dt²) part that the start-of-step
/// velocity leaves out (Caramana et al. 1998, J. Comput. Phys. 146, 227, "compatible" energy).
/// With v_i instead, the shock tubes gain energy as heat behind the shock (docs/decisions.md).
/// Must run after every acceleration of the sub-step is known and before the kick.
pub fn energy_rates<const D: usize>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
    dt: f32,
    records: &mut PeerRecords<D>,
) -> u64 {
    let peers = records.pack(parts);
    match gradients_for(&peers, list, scheme) {
        None => energy_with(parts, list, scheme, dt, &peers, &OwnStates),
        Some(g) => {
            let states = Reconstructed::new(&g, scheme);
            energy_with(parts, list, scheme, dt, &peers, &states)
        }
    }
}

fn energy_with<const D: usize, S: PairStates<D>>(
    parts: &mut Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
    dt: f32,
    peers: &[Peer<D>],
    states: &S,
) -> u64 {
    let grad_h = GradH::of(&parts.h, &parts.omega, scheme);
    let Particles {
        energy_rate: de,
        normal: normals,
        acc,
        acc_prior,
        energy,
        ..
    } = parts;
    let h = scheme.kernel.h;
    let scale = scheme.gradient_scale;
    let alpha_u = scheme.conductivity;
    // Price (2008) eq. 28: de_i += −Σ_j m_j α_u v_u (e_i − e_j) ½(dw_i + dw_j) / ρ̄, with
    // v_u = √(|p_i − p_j|/ρ̄); antisymmetric in i, j, so it moves energy without creating any.
    // Fluid pairs only: a wall is adiabatic.
    let conduction = |i: usize, me: &Peer<D>, pair: &Pair<D>, dw_mean: f32| -> f32 {
        let other = &peers[pair.j as usize];
        if alpha_u == 0.0 || other.is_wall() {
            return 0.0;
        }
        let rho_mean = 0.5 * (me.rho + other.rho);
        let v_u = ((me.p - other.p).abs() / rho_mean).sqrt();
        let m_j = other.vol * other.rho;
        -m_j * alpha_u * v_u * (energy[i] - energy[pair.j as usize]) * dw_mean / rho_mean
    };
    gather(
        de,
        peers,
        list,
        0.0,
        #[inline(always)]
        |i, me, pairs| {
            let half_kick = (acc[i] + acc_prior[i]) * (0.5 * dt);
            let mut sum = 0.0;
            if let Some(g) = &grad_h {
                for pair in pairs {
                    let (star, rel, _) = solve_pair(
                        peers,
                        normals,
                        scheme,
                        states,
                        i,
                        me,
                        pair,
                        g.pair_h(i, pair),
                    );
                    let dw_j = g.other_slope(pair);
                    let w = g.momentum_weight(i, me, &peers[pair.j as usize], pair, dw_j);
                    sum += scale * w * star.p_star * (rel + half_kick).dot(pair.unit);
                    sum += conduction(i, me, pair, 0.5 * (pair.dw + dw_j));
                }
                return sum;
            }
            let mut heat = 0.0;
            for pair in pairs {
                let (star, rel, vol_j) = solve_pair(peers, normals, scheme, states, i, me, pair, h);
                sum += vol_j * star.p_star * pair.dw * (rel + half_kick).dot(pair.unit);
                heat += conduction(i, me, pair, pair.dw);
            }
            2.0 * scale / me.rho * sum + heat
        },
    )
}
