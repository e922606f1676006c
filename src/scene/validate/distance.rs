//! Signed distance of a scene shape in f64: the validation's overlap checks and the window's
//! hit test use it (the run's own geometry is `geometry::SolidShape`, in f32).

use super::super::spec::*;

/// Signed distance in f64 for validation (negative inside).
pub fn shape_signed_distance(shape: &ShapeSpec, p: &[f64]) -> f64 {
    match shape {
        ShapeSpec::Box { min, max } => {
            let (mut out, mut ins) = (0.0f64, f64::MIN);
            for a in 0..p.len() {
                let q = (p[a] - 0.5 * (min[a] + max[a])).abs() - 0.5 * (max[a] - min[a]);
                out += q.max(0.0).powi(2);
                ins = ins.max(q);
            }
            out.sqrt() + ins.min(0.0)
        }
        ShapeSpec::Sphere { center, radius } => {
            p.iter()
                .zip(center)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt()
                - radius
        }
        ShapeSpec::Polygon { vertices } => {
            let v: Vec<[f32; 2]> = vertices
                .iter()
                .map(|v| [v[0] as f32, v[1] as f32])
                .collect();
            crate::geometry::SolidShape::<2>::Polygon { vertices: v }
                .signed_distance(crate::core::vector::Vect([p[0] as f32, p[1] as f32]))
                as f64
        }
    }
}
