//! Walls and obstacles drawn as outlines over the particle view, clipped to the view area.

use super::view::{CameraFit, PixelMap, SimCamera, ViewSettings, projector_for, view_area};
use crate::draw::pad;
use crate::sandbox::SimView;
use crate::scene::ShapeSpec;
use bevy::prelude::*;

/// Draws every solid's outline each frame (gizmos), after the camera is fitted.
pub struct OutlinePlugin;

impl Plugin for OutlinePlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(Update, draw_solids.after(CameraFit));
    }
}

/// Outline points of a shape, in world coordinates (2D: the outline; 3D: the box's 12 edges as
/// pairs, a sphere's 3 great circles).
pub fn outline(shape: &ShapeSpec, offset: [f64; 3], dim: usize) -> Vec<Vec<[f32; 3]>> {
    let o = |p: [f32; 3]| {
        [
            p[0] + offset[0] as f32,
            p[1] + offset[1] as f32,
            p[2] + offset[2] as f32,
        ]
    };
    match shape {
        ShapeSpec::Box { min, max } => {
            let (a, b) = (pad(min), pad(max));
            if dim < 3 {
                vec![
                    [
                        [a[0], a[1], 0.0],
                        [b[0], a[1], 0.0],
                        [b[0], b[1], 0.0],
                        [a[0], b[1], 0.0],
                        [a[0], a[1], 0.0],
                    ]
                    .map(o)
                    .to_vec(),
                ]
            } else {
                let c = |i: usize| {
                    o([
                        if i & 1 == 0 { a[0] } else { b[0] },
                        if i & 2 == 0 { a[1] } else { b[1] },
                        if i & 4 == 0 { a[2] } else { b[2] },
                    ])
                };
                let mut edges = vec![];
                for i in 0..8 {
                    for bit in [1, 2, 4] {
                        if i & bit == 0 {
                            edges.push(vec![c(i), c(i | bit)]);
                        }
                    }
                }
                edges
            }
        }
        ShapeSpec::Sphere { center, radius } => {
            let c = pad(center);
            let r = *radius as f32;
            let circle = |plane: usize| {
                (0..=48)
                    .map(|k| {
                        let t = k as f32 / 48.0 * std::f32::consts::TAU;
                        let (s, cs) = t.sin_cos();
                        let mut p = c;
                        let (u, v) = [(0, 1), (0, 2), (1, 2)][plane];
                        p[u] += r * cs;
                        p[v] += r * s;
                        o(p)
                    })
                    .collect::<Vec<_>>()
            };
            if dim < 3 {
                vec![circle(0)]
            } else {
                (0..3).map(circle).collect()
            }
        }
        ShapeSpec::Polygon { vertices } => {
            let mut pts: Vec<[f32; 3]> = vertices
                .iter()
                .map(|v| o([v[0] as f32, v[1] as f32, 0.0]))
                .collect();
            if let Some(&first) = pts.first() {
                pts.push(first);
            }
            vec![pts]
        }
    }
}

fn draw_solids(
    view: Res<SimView>,
    settings: Res<ViewSettings>,
    windows: Query<&Window>,
    camera: Query<(&Transform, &Projection), With<SimCamera>>,
    mut gizmos: Gizmos,
) {
    let Some(frame) = &view.frame else { return };
    let (Ok(window), Ok((cam_tf, Projection::Orthographic(ortho)))) =
        (windows.single(), camera.single())
    else {
        return;
    };
    // The panels are unfilled, so outlines are clipped to the view area like the particles.
    let area = view_area(window).as_rect();
    let map = PixelMap::new(window, cam_tf, ortho);
    let clip = Rect::from_corners(map.world(area.min), map.world(area.max));
    let proj = projector_for(frame, &settings);
    for s in &frame.solids {
        let colour = if s.tank {
            Color::srgb(0.75, 0.75, 0.8)
        } else {
            Color::srgb(0.95, 0.65, 0.3)
        };
        for strip in outline(&s.shape, s.offset, frame.dimension) {
            for pair in strip.windows(2) {
                let (a, b) = (proj.project(pair[0]).0, proj.project(pair[1]).0);
                if let Some((a, b)) = clip_segment(a, b, clip) {
                    gizmos.line_2d(a, b, colour);
                }
            }
        }
    }
}

/// The part of segment a–b inside `r` (Liang–Barsky), if any.
pub fn clip_segment(a: Vec2, b: Vec2, r: Rect) -> Option<(Vec2, Vec2)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for (p, q) in [
        (-d.x, a.x - r.min.x),
        (d.x, r.max.x - a.x),
        (-d.y, a.y - r.min.y),
        (d.y, r.max.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| (a + t0 * d, a + t1 * d))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_are_clipped_to_the_rectangle() {
        let r = Rect::new(0.0, 0.0, 1.0, 1.0);
        let inside = (Vec2::new(0.2, 0.2), Vec2::new(0.8, 0.5));
        assert_eq!(clip_segment(inside.0, inside.1, r), Some(inside));
        let (a, b) = clip_segment(Vec2::new(-1.0, 0.5), Vec2::new(2.0, 0.5), r).unwrap();
        assert!(
            (a - Vec2::new(0.0, 0.5)).length() < 1e-6 && (b - Vec2::new(1.0, 0.5)).length() < 1e-6
        );
        assert_eq!(
            clip_segment(Vec2::new(-1.0, 2.0), Vec2::new(2.0, 2.0), r),
            None
        );
        // A diagonal that passes beside the corner.
        assert_eq!(
            clip_segment(Vec2::new(1.5, 0.0), Vec2::new(2.5, 1.0), r),
            None
        );
    }
}
