//! The pressure force walls exert on the water, pair by pair: what a wall-load probe reads.

use super::grid::NeighbourList;
use super::particles::Particles;
use super::rates::{GradH, PressureForce, peers};
use super::reconstruction::OwnStates;
use super::riemann::Interface;
use super::scheme::Scheme;
use super::vector::Vect;

/// Which pressure a wall load takes for each of its wall pairs: the interface pressure p* (the
/// force the wall exerts), or parts of it that say where that force comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum LoadPart {
    /// p*, as the momentum equation: the wall's pressure force on the water.
    #[default]
    Total,
    /// The fluid particle's own pressure p_i in place of p*: the load without the Riemann
    /// solver's dissipation and the wall state's hydrostatic lift.
    OwnPressure,
    /// 1 Pa in place of p*: the wall's kernel moment as the water beside it sees it (1 on a
    /// resting lattice; above 1 where the water crowds the wall). Dimensionless.
    Moment,
}

/// m_i Σ_j w_j a_ij for each listed fluid particle i, over the boundary particles j with a
/// weight `w_j` ≠ 0: the pressure force those wall particles exert on i, through the same pair
/// solves as [`super::rates::momentum_rates`] (so their sum is the force that holds the water back, which is
/// what a load cell or a pressure transducer in the wall reads). A wall probe weights the
/// particles behind its sensor face (src/sim/probes.rs).
pub fn pressure_forces_of_walls<const D: usize>(
    parts: &Particles<D>,
    list: &NeighbourList<D>,
    scheme: &Scheme<D>,
    listed: impl Fn(usize) -> bool,
    weight: impl Fn(usize) -> f32,
    part: LoadPart,
) -> Vec<(usize, Vect<D>)> {
    let pass = PressureForce {
        peers: &peers(parts),
        grad_h: GradH::of(&parts.h, &parts.omega, scheme),
        normals: &parts.normal,
        scheme,
    };
    let wall_weight = |j: usize| {
        if !pass.peers[j].is_wall() {
            0.0
        } else {
            weight(j)
        }
    };
    (0..parts.len())
        .filter(|&i| !pass.peers[i].is_wall() && listed(i))
        .map(|i| {
            let me = &pass.peers[i];
            let pressure = |star: &Interface| match part {
                LoadPart::Total => star.p_star,
                LoadPart::OwnPressure => me.p,
                LoadPart::Moment => 1.0,
            };
            // Only wall pairs are summed here, and wall pairs are never reconstructed.
            let a = pass.acceleration(&OwnStates, i, me, list.of(i), wall_weight, pressure);
            (i, a * parts.mass[i])
        })
        .collect()
}
