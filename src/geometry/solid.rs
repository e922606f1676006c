//! Solid bodies at run time: what each solid is (tank interior or obstacle shape, its velocity)
//! and the collision geometry the step asks of it every sub-step — how deep a point has gone
//! into the material, the face to put it back on, and a boundary particle's face normal.

use super::SolidShape;
use super::shape::lattice_step;
use crate::core::vector::Vect;

/// What a solid is, for leak checks and drawing.
#[derive(Clone, Debug)]
pub enum SolidGeometry<const D: usize> {
    /// The tank: fluid belongs inside `interior`.
    Tank {
        interior: SolidShape<D>,
        open_top: bool,
    },
    /// An obstacle: fluid belongs outside `shape`. `sealed` names the faces of a box that rest
    /// on a tank wall, which no fluid can reach.
    Obstacle {
        shape: SolidShape<D>,
        sealed: SealedFaces<D>,
    },
}

/// The faces of a box obstacle that lie on a tank wall (`low[k]`: the face at min along axis k).
/// A point in the box is put back through the nearest *open* face: through a sealed one it would
/// land in the crack between the box and the tank wall, where nothing pushes it out (SPHERIC's
/// box on the floor: 187 particles put onto the floor under it, and one later crushed there to
/// 1.3 ρ0, docs/decisions.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SealedFaces<const D: usize> {
    pub low: [bool; D],
    pub high: [bool; D],
}

impl<const D: usize> Default for SealedFaces<D> {
    fn default() -> Self {
        Self {
            low: [false; D],
            high: [false; D],
        }
    }
}

impl<const D: usize> SealedFaces<D> {
    /// The faces of box `[min, max]` that lie on or beyond the tank interior's faces, along the
    /// axes the obstacle does not move on (a box sliding along the floor stays sealed to it).
    pub fn of_box_in_tank(
        min: Vect<D>,
        max: Vect<D>,
        tank_min: Vect<D>,
        tank_max: Vect<D>,
        open_top: bool,
        velocity: Vect<D>,
        tolerance: f32,
    ) -> Self {
        let mut sealed = Self::default();
        for k in 0..D {
            if velocity[k] != 0.0 {
                continue;
            }
            sealed.low[k] = min[k] <= tank_min[k] + tolerance;
            sealed.high[k] = max[k] >= tank_max[k] - tolerance && !(open_top && k == D - 1);
        }
        sealed
    }

    fn any(&self) -> bool {
        self.low.iter().chain(self.high.iter()).any(|&b| b)
    }
}

/// For a point inside box `[min, max]`: the outward normal of the nearest open face and the
/// distance to it (None outside the box, or when every face is sealed). A sealed face does not
/// bound the box: the box reaches on through the tank wall it rests on, so a point that slid
/// under its footprint, within the band the tank's own put-back leaves (z in (−0.1 dx, 0]), is
/// still inside it and goes out of a side rather than staying in the crack.
fn box_open_face<const D: usize>(
    min: Vect<D>,
    max: Vect<D>,
    sealed: &SealedFaces<D>,
    p: Vect<D>,
) -> Option<(Vect<D>, f32)> {
    if (0..D).any(|k| (p[k] <= min[k] && !sealed.low[k]) || (p[k] >= max[k] && !sealed.high[k])) {
        return None;
    }
    let mut best: Option<(Vect<D>, f32)> = None;
    for k in 0..D {
        for (is_sealed, depth, sign) in [
            (sealed.low[k], p[k] - min[k], -1.0f32),
            (sealed.high[k], max[k] - p[k], 1.0),
        ] {
            if !is_sealed && best.is_none_or(|(_, d)| depth < d) {
                let mut n = Vect::<D>::ZERO;
                n[k] = sign;
                best = Some((n, depth));
            }
        }
    }
    best
}

/// For a point and a tank interior `[min, max]` (no lid when `open_top`): the wall the point is
/// furthest beyond, as its normal into the tank, and how far beyond it (negative when inside, the
/// distance to the nearest wall). `penetration` and `push_out` both read it, so the face a point
/// is put back through is the one its depth was measured to.
fn tank_wall_beyond<const D: usize>(
    min: Vect<D>,
    max: Vect<D>,
    open_top: bool,
    p: Vect<D>,
) -> (Vect<D>, f32) {
    let mut best = (Vect::<D>::ZERO, f32::MIN);
    for k in 0..D {
        let lidded = !(open_top && k == D - 1);
        for (walled, beyond, sign) in [(true, min[k] - p[k], 1.0f32), (lidded, p[k] - max[k], -1.0)]
        {
            if walled && beyond > best.1 {
                let mut n = Vect::<D>::ZERO;
                n[k] = sign;
                best = (n, beyond);
            }
        }
    }
    best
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
            } => tank_wall_beyond(*min, *max, *open_top, p - offset)
                .1
                .max(0.0),
            SolidGeometry::Tank { .. } => 0.0,
            SolidGeometry::Obstacle {
                shape: SolidShape::Box { min, max },
                sealed,
            } if sealed.any() => {
                box_open_face(*min, *max, sealed, p - offset).map_or(0.0, |(_, depth)| depth)
            }
            SolidGeometry::Obstacle { shape, .. } => -shape.signed_distance(p - offset),
        }
    }
}

impl<const D: usize> SolidInfo<D> {
    /// For a box tank: how far `p` is inside its nearest wall's face (negative beyond it). None
    /// for an obstacle or a tank of another shape: an obstacle is filled solid to `wall_layers`
    /// below its surface or is a plate thinner than that, where a support reaching through it is
    /// the thin solid's known limit (the put-back's case), not a wall too thin for its fluid.
    pub fn wall_clearance(&self, p: Vect<D>, offset: Vect<D>) -> Option<f32> {
        match &self.geometry {
            SolidGeometry::Tank {
                interior: SolidShape::Box { min, max },
                open_top,
            } => Some(-tank_wall_beyond(*min, *max, *open_top, p - offset).1),
            _ => None,
        }
    }

    /// For a point inside the solid's material: the outward unit normal of the nearest face and
    /// how deep the point is (None outside).
    pub fn push_out(&self, p: Vect<D>, offset: Vect<D>) -> Option<(Vect<D>, f32)> {
        // A tank's face and depth come from one walk over its faces (this runs for every fluid
        // particle every sub-step).
        if let SolidGeometry::Tank {
            interior: SolidShape::Box { min, max },
            open_top,
        } = &self.geometry
        {
            let (n, beyond) = tank_wall_beyond(*min, *max, *open_top, p - offset);
            return (beyond > 0.0).then_some((n, beyond));
        }
        let depth = self.penetration(p, offset);
        if depth <= 0.0 {
            return None;
        }
        let n = match &self.geometry {
            SolidGeometry::Tank { .. } => return None,
            SolidGeometry::Obstacle {
                shape: SolidShape::Box { min, max },
                sealed,
            } if sealed.any() => box_open_face(*min, *max, sealed, p - offset)?.0,
            SolidGeometry::Obstacle { shape, .. } => {
                // Outward normal from the signed distance's gradient.
                let n = distance_gradient(shape, p - offset);
                let len = n.norm();
                if len.is_nan() || len <= 0.0 {
                    return None;
                }
                n * (1.0 / len)
            }
        };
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
            SolidGeometry::Obstacle { shape, sealed } => {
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
                // No fluid lies beyond a sealed face: drop the normal's part through it (a
                // particle by the box's foot faces out of its side, not into the floor).
                for k in 0..D {
                    if (sealed.low[k] && n[k] < 0.0) || (sealed.high[k] && n[k] > 0.0) {
                        n[k] = 0.0;
                    }
                }
                if n.norm() == 0.0
                    && let SolidShape::Box { min, max } = shape
                    && let Some((open, _)) = box_open_face(*min, *max, sealed, p)
                {
                    n = open;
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

    /// The spacing along each axis of the boundary lattice at `p` (one of the solid's boundary
    /// particles, at its place when built) for a scene of spacing `dx`: an obstacle's lattice
    /// is stretched to fit its bounds, a tank's wall layers are `dx` apart across the wall and
    /// on the interior's stretched spacing along it (`lattice_step`, as the builder lays them).
    pub fn lattice_spacing(&self, p: Vect<D>, dx: f32) -> Vect<D> {
        let (lo, hi) = match &self.geometry {
            SolidGeometry::Tank { interior, .. }
            | SolidGeometry::Obstacle {
                shape: interior, ..
            } => interior.bounds(),
        };
        let tank = matches!(self.geometry, SolidGeometry::Tank { .. });
        let mut step = Vect::<D>::splat(dx);
        for k in 0..D {
            if !tank || (lo[k]..=hi[k]).contains(&p[k]) {
                step[k] = lattice_step(hi[k] - lo[k], dx).1;
            }
        }
        step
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

#[cfg(test)]
mod tests {
    //! A box resting on the tank floor puts fluid back out of its sides, never through the face
    //! it rests on (which would leave the particle in the crack between box and floor); a tank
    //! puts a point back through, and measures its clearance to, its walled faces only.
    use super::*;

    fn box_on_floor(sealed: bool) -> SolidInfo<3> {
        let (min, max) = (Vect([0.6, 0.3, 0.0]), Vect([0.8, 0.7, 0.16]));
        let sealed = if sealed {
            SealedFaces::of_box_in_tank(
                min,
                max,
                Vect([0.0; 3]),
                Vect([3.0, 1.0, 1.0]),
                false,
                Vect::ZERO,
                1e-5,
            )
        } else {
            SealedFaces::default()
        };
        SolidInfo {
            name: "box".into(),
            geometry: SolidGeometry::Obstacle {
                shape: SolidShape::Box { min, max },
                sealed,
            },
            velocity: Vect::ZERO,
        }
    }

    #[test]
    fn only_the_face_on_the_floor_is_sealed() {
        let SolidGeometry::Obstacle { sealed, .. } = box_on_floor(true).geometry else {
            unreachable!()
        };
        assert_eq!(sealed.low, [false, false, true]);
        assert_eq!(sealed.high, [false, false, false]);
    }

    #[test]
    fn a_point_low_in_the_box_goes_out_of_its_side_not_into_the_floor() {
        // 3 mm into the front face (x = 0.8), 2 mm above the floor: nearer the bottom face.
        let p = Vect([0.797, 0.5, 0.002]);
        let (n, depth) = box_on_floor(true).push_out(p, Vect::ZERO).unwrap();
        assert_eq!(n.0, [1.0, 0.0, 0.0]);
        assert!((depth - 0.003).abs() < 1e-6, "depth {depth}");
        // Unsealed (the old behaviour) it went down through the bottom, into the floor.
        let (n, _) = box_on_floor(false).push_out(p, Vect::ZERO).unwrap();
        assert!(n[2] < -0.9, "unsealed normal {:?}", n.0);
    }

    /// A 1 m × 0.5 m tank.
    fn tank_2d(open_top: bool) -> SolidInfo<2> {
        SolidInfo {
            name: "tank".into(),
            geometry: SolidGeometry::Tank {
                interior: SolidShape::Box {
                    min: Vect::ZERO,
                    max: Vect([1.0, 0.5]),
                },
                open_top,
            },
            velocity: Vect::ZERO,
        }
    }

    #[test]
    fn a_point_in_the_crack_under_the_box_goes_out_of_its_side() {
        // Under the footprint, 0.5 mm below the floor (inside the tank's 0.1 dx band, where the
        // tank does not put it back), 4 mm in from the front face: the box puts it out there.
        let p = Vect([0.796, 0.5, -0.0005]);
        let (n, depth) = box_on_floor(true).push_out(p, Vect::ZERO).unwrap();
        assert_eq!(n.0, [1.0, 0.0, 0.0]);
        assert!((depth - 0.004).abs() < 1e-6, "depth {depth}");
        // Beside the box, not under it: nothing to do with the box.
        assert!(
            box_on_floor(true)
                .push_out(Vect([0.81, 0.5, -0.0005]), Vect::ZERO)
                .is_none()
        );
    }

    #[test]
    fn a_particle_by_the_foot_faces_out_of_the_side() {
        // A dummy particle in the box's bottom front corner: its normal loses the part that
        // pointed into the floor.
        let n = box_on_floor(true).surface_normal(Vect([0.79, 0.5, 0.01]));
        assert!((n[0] - 1.0).abs() < 1e-5 && n[2].abs() < 1e-5, "{:?}", n.0);
    }
    #[test]
    fn a_tank_puts_a_point_back_through_the_face_it_is_deepest_beyond() {
        // 2 mm past the far wall, 1 mm below the floor: out through the wall, 2 mm deep.
        let (n, depth) = tank_2d(true)
            .push_out(Vect([1.002, -0.001]), Vect::ZERO)
            .unwrap();
        assert_eq!(n.0, [-1.0, 0.0]);
        assert!((depth - 0.002).abs() < 1e-6, "depth {depth}");
        // Above the top: nothing when it is open, down through the lid when it is not.
        let above = Vect([0.5, 0.503]);
        assert!(tank_2d(true).push_out(above, Vect::ZERO).is_none());
        let (n, depth) = tank_2d(false).push_out(above, Vect::ZERO).unwrap();
        assert_eq!(n.0, [0.0, -1.0]);
        assert!((depth - 0.003).abs() < 1e-6, "depth {depth}");
        // The offset moves the tank: 5 mm up, the same point is inside.
        assert!(tank_2d(false).push_out(above, Vect([0.0, 0.005])).is_none());
    }

    #[test]
    fn a_tanks_clearance_is_the_distance_to_its_nearest_walled_face() {
        let near_top = Vect([0.3, 0.49]);
        // 10 mm under the lid, 0.3 m from the nearest wall when the top is open.
        let lidded = tank_2d(false).wall_clearance(near_top, Vect::ZERO).unwrap();
        let open = tank_2d(true).wall_clearance(near_top, Vect::ZERO).unwrap();
        assert!(
            (lidded - 0.01).abs() < 1e-6 && (open - 0.3).abs() < 1e-6,
            "{lidded} {open}"
        );
        // 2 mm past the far wall: negative.
        let past = tank_2d(true)
            .wall_clearance(Vect([1.002, 0.2]), Vect::ZERO)
            .unwrap();
        assert!((past + 0.002).abs() < 1e-6, "{past}");
        // An obstacle has no wall depth to fill.
        assert!(
            box_on_floor(true)
                .wall_clearance(Vect([0.7, 0.5, 0.1]), Vect::ZERO)
                .is_none()
        );
    }
}
