//! A solid's shape in simulation dimensions, with its signed distance (negative inside).

use crate::core::vector::Vect;

/// Shape of a solid body, in the simulation's dimension.
#[derive(Clone, Debug, PartialEq)]
pub enum SolidShape<const D: usize> {
    /// Axis-aligned box.
    Box { min: Vect<D>, max: Vect<D> },
    /// Circle in 2D, sphere in 3D, segment in 1D.
    Ball { center: Vect<D>, radius: f32 },
    /// Simple polygon (2D only), vertices in order.
    Polygon { vertices: Vec<[f32; 2]> },
}

impl<const D: usize> SolidShape<D> {
    /// Signed distance from `p` to the surface: negative inside, positive outside.
    pub fn signed_distance(&self, p: Vect<D>) -> f32 {
        match self {
            SolidShape::Box { min, max } => {
                let mut outside = 0.0f32;
                let mut inside = f32::MIN;
                for k in 0..D {
                    let c = 0.5 * (min[k] + max[k]);
                    let half = 0.5 * (max[k] - min[k]);
                    let q = (p[k] - c).abs() - half;
                    outside += q.max(0.0).powi(2);
                    inside = inside.max(q);
                }
                outside.sqrt() + inside.min(0.0)
            }
            SolidShape::Ball { center, radius } => (p - *center).norm() - radius,
            SolidShape::Polygon { vertices } => polygon_distance(vertices, [p[0], p[1]]),
        }
    }

    /// Axis-aligned bounds.
    pub fn bounds(&self) -> (Vect<D>, Vect<D>) {
        match self {
            SolidShape::Box { min, max } => (*min, *max),
            SolidShape::Ball { center, radius } => (
                *center - Vect::splat(*radius),
                *center + Vect::splat(*radius),
            ),
            SolidShape::Polygon { vertices } => {
                let (mut lo, mut hi) = (Vect::splat(f32::MAX), Vect::splat(f32::MIN));
                for v in vertices {
                    for k in 0..2.min(D) {
                        lo[k] = lo[k].min(v[k]);
                        hi[k] = hi[k].max(v[k]);
                    }
                }
                (lo, hi)
            }
        }
    }

    /// Lattice points of spacing about `dx` inside the shape and within `thickness` of its
    /// surface: enough layers of dummy particles to fill a fluid particle's kernel support.
    ///
    /// Along each axis the spacing is stretched to extent/round(extent/dx), so that the outermost
    /// points of a box sit exactly half a spacing inside its faces and the particle surface is the
    /// box's surface, whatever its size. Returns the points and the volume of one lattice cell
    /// (the product of the stretched spacings), which is the volume each point stands for.
    pub fn boundary_lattice(&self, dx: f32, thickness: f32) -> (Vec<Vect<D>>, f32) {
        let (lo, hi) = self.bounds();
        let mut counts = [0usize; D];
        let mut step = [dx; D];
        for k in 0..D {
            (counts[k], step[k]) = lattice_step(hi[k] - lo[k], dx);
        }
        let mut out = Vec::new();
        for idx in crate::core::lattice::lattice_indices(counts) {
            let mut p = lo;
            for k in 0..D {
                p[k] += (idx[k] as f32 + 0.5) * step[k];
            }
            let d = self.signed_distance(p);
            if d < 0.0 && d >= -thickness {
                out.push(p);
            }
        }
        (out, step.iter().product())
    }
}

/// How many lattice points of spacing about `dx` fill `extent` along one axis, and their
/// spacing, stretched to `extent / count` so the points end half a spacing inside both ends.
/// Solids are built on it, and the wall-load probe reads a wall particle's spacing from it.
pub fn lattice_step(extent: f32, dx: f32) -> (usize, f32) {
    let count = (extent / dx).round().max(1.0) as usize;
    (count, extent / count as f32)
}

fn polygon_distance(v: &[[f32; 2]], p: [f32; 2]) -> f32 {
    let mut dmin = f32::MAX;
    let mut inside = false;
    let n = v.len();
    for a in 0..n {
        let b = (a + 1) % n;
        let (ax, ay, bx, by) = (v[a][0], v[a][1], v[b][0], v[b][1]);
        let (ex, ey) = (bx - ax, by - ay);
        let t = (((p[0] - ax) * ex + (p[1] - ay) * ey) / (ex * ex + ey * ey).max(1e-30))
            .clamp(0.0, 1.0);
        let (dx, dy) = (p[0] - (ax + t * ex), p[1] - (ay + t * ey));
        dmin = dmin.min((dx * dx + dy * dy).sqrt());
        // Even–odd rule for the sign.
        if (ay > p[1]) != (by > p[1]) && p[0] < ax + (p[1] - ay) / (by - ay) * ex {
            inside = !inside;
        }
    }
    if inside { -dmin } else { dmin }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signed_distances_have_the_right_sign_and_size() {
        let b = SolidShape::<2>::Box {
            min: Vect([0.0, 0.0]),
            max: Vect([1.0, 2.0]),
        };
        assert!((b.signed_distance(Vect([0.5, 1.0])) + 0.5).abs() < 1e-6);
        assert!((b.signed_distance(Vect([2.0, 1.0])) - 1.0).abs() < 1e-6);
        let tri = SolidShape::<2>::Polygon {
            vertices: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        };
        assert!(tri.signed_distance(Vect([0.2, 0.2])) < 0.0);
        assert!((tri.signed_distance(Vect([-0.5, 0.2])) - 0.5).abs() < 1e-6);
        let s = SolidShape::<3>::Ball {
            center: Vect([0.0; 3]),
            radius: 1.0,
        };
        assert!((s.signed_distance(Vect([0.0, 0.0, 3.0])) - 2.0).abs() < 1e-6);
    }

    #[test]
    fn a_box_a_whole_number_of_spacings_wide_is_filled_on_its_lattice() {
        let b = SolidShape::<2>::Box {
            min: Vect([0.0, 0.0]),
            max: Vect([0.1, 0.04]),
        };
        let (pts, cell) = b.boundary_lattice(0.01, 1.0);
        assert_eq!(pts.len(), 10 * 4);
        assert!((cell / 1e-4 - 1.0).abs() < 1e-5);
        assert!(pts.iter().all(
            |p| (p[0] / 0.01 - 0.5).fract().abs() < 1e-3 || (p[0] / 0.01 - 0.5).fract() > 0.999
        ));
        // Stretched to fit (0.104 m = 10 cells of 10.4 mm): each point stands for its own cell.
        let b = SolidShape::<2>::Box {
            min: Vect([0.0, 0.0]),
            max: Vect([0.104, 0.04]),
        };
        let (pts, cell) = b.boundary_lattice(0.01, 1.0);
        assert_eq!(pts.len(), 10 * 4);
        assert!((cell / 1.04e-4 - 1.0).abs() < 1e-5, "cell {cell}");
    }
}
