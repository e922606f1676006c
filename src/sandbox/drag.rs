//! Dragging an obstacle: the velocity that takes it toward the cursor, written to its solid
//! entity (the solids' authority), and the solid poses read back from the entities.

use super::host::SimHost;
use super::solids::{set_solid_velocity, solid_offsets};
use crate::scene::{MotionSpec, build};
use crate::sim::SimClock;

/// Time constant [simulated s] with which a dragged obstacle closes the gap to the cursor.
const DRAG_RESPONSE_S: f64 = 0.02;

impl SimHost {
    pub(super) fn drag(&mut self, obstacle: usize, target: Vec<f64>) {
        let Some(o) = self.scene.obstacles.get(obstacle) else {
            return;
        };
        if o.motion != MotionSpec::Fixed {
            self.notice = Some(format!(
                "{} moves by prescribed motion and cannot be dragged",
                o.name
            ));
            return;
        }
        if !self
            .scene
            .effects
            .contains(&crate::scene::Effect::ObstacleMotion)
        {
            // Dragging makes the obstacle a moving body: that effect's systems join the schedule.
            let mut scene = self.scene.clone();
            scene.effects.push(crate::scene::Effect::ObstacleMotion);
            self.rebuild_carrying_state(scene);
        }
        self.drag = Some((self.solid_index(obstacle), target));
    }

    /// The drag's velocity for the step about to be taken, onto the dragged solid's entity.
    pub(super) fn set_drag_velocity(&mut self) {
        if let Some((k, target)) = &self.drag {
            let d = self.scene.dimension;
            let offset = solid_offsets(self.app.world(), d)[*k].clone();
            let clock = self.app.world().resource::<SimClock>();
            // The step about to be taken is about as long as the last one.
            let dt = clock.dt_advection.max(1e-6);
            let vmax = build::derived_numbers(&self.scene).reference_velocity as f64;
            let gap: Vec<f64> = (0..d).map(|i| target[i] - offset[i]).collect();
            let dist = gap.iter().map(|x| x * x).sum::<f64>().sqrt();
            // Close the gap quickly but never faster than U_ref (the time step assumes it) and
            // never past the cursor within one step.
            let speed = (dist / DRAG_RESPONSE_S).min(vmax).min(dist / dt);
            let v: Vec<f64> = gap
                .iter()
                .map(|x| if dist > 0.0 { x / dist * speed } else { 0.0 })
                .collect();
            let k = *k;
            set_solid_velocity(self.app.world_mut(), k, &v);
        }
    }
}

