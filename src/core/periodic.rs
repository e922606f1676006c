//! Periodic domains: a box whose chosen axes wrap around, so a particle leaving one face
//! re-enters through the opposite one and pairs across the seam see their nearest image.

use super::vector::Vect;

/// A box `lo..lo + len` whose axes with `wraps[k]` are periodic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodicBox<const D: usize> {
    pub lo: Vect<D>,
    pub len: Vect<D>,
    pub wraps: [bool; D],
}

impl<const D: usize> PeriodicBox<D> {
    /// The displacement `d` replaced by its nearest periodic image.
    #[inline(always)]
    pub fn nearest_image(&self, mut d: Vect<D>) -> Vect<D> {
        for k in 0..D {
            if self.wraps[k] {
                d[k] -= self.len[k] * (d[k] / self.len[k]).round();
            }
        }
        d
    }

    /// `x` moved into the box along the periodic axes.
    #[inline]
    pub fn wrap(&self, mut x: Vect<D>) -> Vect<D> {
        for k in 0..D {
            if self.wraps[k] {
                let t = (x[k] - self.lo[k]).rem_euclid(self.len[k]);
                // rem_euclid of a tiny negative number can round to `len` itself.
                x[k] = self.lo[k] + if t >= self.len[k] { 0.0 } else { t };
            }
        }
        x
    }
}

/// The displacement from `a` to `b`, through the seam when `periodic` says so.
#[inline(always)]
pub fn displacement<const D: usize>(
    periodic: Option<&PeriodicBox<D>>,
    a: Vect<D>,
    b: Vect<D>,
) -> Vect<D> {
    match periodic {
        Some(p) => p.nearest_image(b - a),
        None => b - a,
    }
}

#[cfg(test)]
mod tests {
    //! Contract: wrapping lands every point inside the box, and the nearest image is never
    //! longer than half the box along a periodic axis while non-periodic axes are untouched.
    use super::*;

    #[test]
    fn wrap_and_nearest_image() {
        let b = PeriodicBox::<2> {
            lo: Vect([0.0, -1.0]),
            len: Vect([1.0, 2.0]),
            wraps: [true, false],
        };
        for &x in &[-0.25f32, 1.25, 3.5, -1e-9, 0.999_999_9] {
            let w = b.wrap(Vect([x, 5.0]));
            assert!((0.0..1.0).contains(&w[0]), "{x} → {}", w[0]);
            assert_eq!(w[1], 5.0);
        }
        let d = b.nearest_image(Vect([0.9, 1.9]));
        assert!((d[0] + 0.1).abs() < 1e-6);
        assert_eq!(d[1], 1.9);
    }
}
