//! A wall-load sensor's face over the wall lattice: how much of each wall particle's column it covers.

use crate::core::vector::Vect;

/// D − 1 orthonormal vectors across `n`: the coordinate axes other than the one most along `n`,
/// made orthogonal to `n` and to each other (for an axis-aligned face, the face's own axes).
pub fn face_tangents<const D: usize>(n: Vect<D>) -> Vec<Vect<D>> {
    let along = (0..D)
        .max_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs()))
        .unwrap_or(0);
    let mut tangents: Vec<Vect<D>> = Vec::with_capacity(D.saturating_sub(1));
    for k in (0..D).filter(|&k| k != along) {
        let mut t = Vect::<D>::ZERO;
        t[k] = 1.0;
        for u in std::iter::once(n).chain(tangents.iter().copied()) {
            t -= u * t.dot(u);
        }
        tangents.push(t / t.norm());
    }
    tangents
}

/// The weight of a wall particle at offset `d` from the centre of a face (unit normal `n` out
/// of the wall, `tangents` across it, square of side `side`) in the face's mean load: the share
/// of the particle's column cross-section that lies on the face, per face area and per
/// cross-section, so that Σ weight × force over the wall's particles is the mean force per
/// area over the face. A column is as wide as the particle's own lattice `spacing` (per axis)
/// along each tangent: the columns of a stretched lattice then tile the face with no gaps and
/// no overlaps. 0 for a particle in front of the face.
pub fn column_share<const D: usize>(
    d: Vect<D>,
    n: Vect<D>,
    tangents: &[Vect<D>],
    spacing: Vect<D>,
    side: f32,
) -> f32 {
    if d.dot(n) >= 0.0 {
        return 0.0;
    }
    tangents.iter().fold(1.0, |w, t| {
        let width: f32 = (0..D).map(|k| t[k].abs() * spacing[k]).sum();
        let c = d.dot(*t);
        let overlap = (c + 0.5 * width).min(0.5 * side) - (c - 0.5 * width).max(-0.5 * side);
        w * overlap.max(0.0) / (width * side)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wall lattice stretched off `dx` (as obstacles are, to fit their bounds) under a uniform
    /// load p per area: each column carries p times its own cross-section, and a face anywhere
    /// on the wall, of any size, reads p — to f32 rounding (1e-5), as the columns tile it.
    /// Broken once (2026-12-21): columns taken dx wide, as the probe did before → the first
    /// face, 0.3 dx wide between two columns of the 7 %-stretched lattice, reads 0.82 p (2D)
    /// and 0.94 p (3D): it falls in the gap the dx-wide columns leave between them.
    fn reads_the_uniform_load<const D: usize>(spacing: Vect<D>, dx: f32) {
        let p = 2500.0f32;
        let mut n = Vect::<D>::ZERO;
        n[D - 1] = 1.0;
        let tangents = face_tangents(n);
        let area: f32 = (0..D - 1).map(|k| spacing[k]).product();
        let columns = 40usize;
        for &side in &[0.3 * dx, dx, 2.5 * dx, 7.0 * dx] {
            for &shift in &[0.0f32, 0.25, 0.5, 0.83] {
                let centre = Vect::<D>::splat(shift * dx);
                let mut load = 0.0f64;
                for idx in crate::core::lattice::lattice_indices([columns; D]) {
                    let mut x = Vect::<D>::ZERO;
                    for k in 0..D - 1 {
                        x[k] = (idx[k] as f32 - (columns / 2) as f32 + 0.5) * spacing[k];
                    }
                    // Two layers behind the face share the column's force, one in front none.
                    x[D - 1] = -(idx[D - 1] as f32 - 1.5) * spacing[D - 1];
                    let share = if idx[D - 1] > 3 { 0.0 } else { 0.5 };
                    let mut d = x - centre;
                    d[D - 1] = x[D - 1];
                    let w = column_share(d, n, &tangents, spacing, side);
                    if x[D - 1] >= 0.0 {
                        assert_eq!(w, 0.0, "a particle in front of the face has no share");
                    }
                    load += (w * share * p * area) as f64;
                }
                let e = (load / p as f64 - 1.0).abs();
                assert!(e < 1e-5, "side {side}, shift {shift}: {load} against {p}");
            }
        }
    }

    #[test]
    fn a_face_on_a_stretched_lattice_reads_its_uniform_load_2d() {
        reads_the_uniform_load::<2>(Vect([0.0107, 0.01]), 0.01);
    }

    #[test]
    fn a_face_on_a_stretched_lattice_reads_its_uniform_load_3d() {
        reads_the_uniform_load::<3>(Vect([0.0107, 0.0093, 0.01]), 0.01);
    }
}
