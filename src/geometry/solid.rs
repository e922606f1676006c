//! Solid bodies at run time: what each solid is (tank interior or obstacle shape, its velocity)
//! and the collision geometry the step asks of it every sub-step — how deep a point has gone
//! into the material, the face to put it back on, and a boundary particle's face normal.

use super::SolidShape;
use crate::core::vector::Vect;

/// What a solid is, for leak checks and drawing.
#[derive(Clone, Debug)]
pub enum SolidGeometry<const D: usize> {
    /// The tank: fluid belongs inside `interior`.
    Tank {
        interior: SolidShape<D>,
        open_top: bool,
    },
    /// An obstacle: fluid belongs outside `shape`.
    Obstacle { shape: SolidShape<D> },
}

/// One solid body and its boundary particles' owner index.
#[derive(Clone, Debug)]
pub struct SolidInfo<const D: usize> {
    pub name: String,
    pub geometry: SolidGeometry<D>,
    pub velocity: Vect<D>,
}

impl<const D: usize> SolidInfo<D> {
    /// How far `p` has gone into the solid (positive = inside the wall material).
    pub fn penetration(&self, p: Vect<D>, offset: Vect<D>) -> f32 {
        match &self.geometry {
            SolidGeometry::Tank {
                interior: SolidShape::Box { min, max },
                open_top,
            } => {
                let mut depth = 0.0f32;
                for k in 0..D {
                    depth = depth.max(min[k] + offset[k] - p[k]);
                    if !(*open_top && k == D - 1) {
                        depth = depth.max(p[k] - max[k] - offset[k]);
                    }
                }
                depth
            }
            SolidGeometry::Tank { .. } => 0.0,
            SolidGeometry::Obstacle { shape } => -shape.signed_distance(p - offset),
        }
    }
}

impl<const D: usize> SolidInfo<D> {
    /// For a point inside the solid's material: the outward unit normal of the nearest face and
    /// how deep the point is (None outside).
    pub fn push_out(&self, p: Vect<D>, offset: Vect<D>) -> Option<(Vect<D>, f32)> {
        let depth = self.penetration(p, offset);
        if depth <= 0.0 {
            return None;
        }
        let mut n = Vect::<D>::ZERO;
        match &self.geometry {
            SolidGeometry::Tank {
                interior: SolidShape::Box { min, max },
                open_top,
            } => {
                // The face the point is deepest beyond; its normal points into the tank.
                let mut best = f32::MIN;
                for k in 0..D {
                    let below = min[k] + offset[k] - p[k];
                    if below > best {
                        best = below;
                        n = Vect::ZERO;
                        n[k] = 1.0;
                    }
                    let above = p[k] - max[k] - offset[k];
                    if !(*open_top && k == D - 1) && above > best {
                        best = above;
                        n = Vect::ZERO;
                        n[k] = -1.0;
                    }
                }
            }
            SolidGeometry::Tank { .. } => return None,
            SolidGeometry::Obstacle { shape } => {
                // Outward normal from the signed distance's gradient.
                n = distance_gradient(shape, p - offset);
                let len = n.norm();
                if len.is_nan() || len <= 0.0 {
                    return None;
                }
                n *= 1.0 / len;
            }
        }
        Some((n, depth))
    }

    /// The unit normal of the solid's face nearest to `p` (a point in the solid's material, such as
    /// one of its boundary particles); zero where there is none. Its sign is not meaningful: a
    /// plate one particle thick has fluid on both sides.
    pub fn surface_normal(&self, p: Vect<D>) -> Vect<D> {
        let mut n = Vect::<D>::ZERO;
        match &self.geometry {
            SolidGeometry::Tank {
                interior: SolidShape::Box { min, max },
                ..
            } => {
                // Toward the nearest interior point: a face's normal, diagonal beyond a corner.
                for k in 0..D {
                    n[k] = p[k].clamp(min[k], max[k]) - p[k];
                }
            }
            SolidGeometry::Tank { .. } => {}
            SolidGeometry::Obstacle { shape } => {
                // The signed distance's gradient; one-sided where the central difference cancels
                // (the mid-plane of a plate, equidistant from both faces).
                let eps = GRADIENT_STEP;
                let d0 = shape.signed_distance(p);
                n = distance_gradient(shape, p);
                if n.norm() < 1e-3 * eps {
                    for k in 0..D {
                        let mut a = p;
                        a[k] += eps;
                        n[k] = shape.signed_distance(a) - d0;
                    }
                }
            }
        }
        let len = n.norm();
        if len > 0.0 {
            n * (1.0 / len)
        } else {
            Vect::ZERO
        }
    }
}

/// The finite-difference step of `distance_gradient` [m].
const GRADIENT_STEP: f32 = 1e-4;

/// The signed distance's gradient at `q` by central differences, unnormalised (its length is
/// 2·GRADIENT_STEP where the distance is smooth, zero where the two sides cancel).
fn distance_gradient<const D: usize>(shape: &SolidShape<D>, q: Vect<D>) -> Vect<D> {
    let mut n = Vect::<D>::ZERO;
    for k in 0..D {
        let (mut a, mut b) = (q, q);
        a[k] += GRADIENT_STEP;
        b[k] -= GRADIENT_STEP;
        n[k] = shape.signed_distance(a) - shape.signed_distance(b);
    }
    n
}
