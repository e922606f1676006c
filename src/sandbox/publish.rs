//! The frame the host publishes: the state's picture (`frame::frame_of`, through the session)
//! with the host's own part — rates since the last frame, the scene as edited, obstacles'
//! shapes, reference curves, the inspected particle.

use super::frame::Frame;
use super::host::{CountersAtLastFrame, SimHost};
use crate::scene::{MotionSpec, ShapeSpec};
use crate::sim::{SimClock, StageTimers};
use std::time::Instant;

impl SimHost {
    pub(super) fn mark_now(&self) -> CountersAtLastFrame {
        let clock = self.app.world().resource::<SimClock>();
        CountersAtLastFrame {
            at: Instant::now(),
            time: clock.time,
            steps: clock.advection_steps,
            particle_steps: clock.particle_steps,
            stage_seconds: self.app.world().resource::<StageTimers>().seconds,
        }
    }

    /// The simulation app (the same one `--headless` runs).

    /// A picture of the current state for a front end; rates cover the time since the last call.
    pub fn frame(&mut self) -> Frame {
        let now = self.mark_now();
        let wall = now.at.duration_since(self.mark.at).as_secs_f64();
        let steps = now.steps - self.mark.steps;
        if wall > 0.2 || steps > 0 {
            self.diagnostics.stage_ms = now
                .stage_seconds
                .since(&self.mark.stage_seconds, 1e3 / steps.max(1) as f64);
            self.diagnostics.particle_steps_per_s =
                (now.particle_steps - self.mark.particle_steps) as f64 / wall.max(1e-9);
            self.diagnostics.achieved_speed = (now.time - self.mark.time) / wall.max(1e-9);
            self.mark = now;
        }
        let mut f = crate::session::sim(self.app.world()).frame(self.app.world_mut());
        f.diagnostics.particle_steps_per_s = self.diagnostics.particle_steps_per_s;
        f.diagnostics.stage_ms = self.diagnostics.stage_ms;
        f.diagnostics.achieved_speed = self.diagnostics.achieved_speed;
        f.entities = self.entities.clone();
        f.effects = self.scene.effects.clone();
        f.speed_target = self.speed;
        f.scene = self.scene.clone();
        f.scene_path = self.path.clone();
        f.notice = self.notice.clone();
        f.inspected = self.inspected.and_then(|id| self.inspect(id));
        for (i, o) in self.scene.obstacles.iter().enumerate() {
            let k = self.solid_index(i);
            if let Some(s) = f.solids.get_mut(k) {
                s.shape = o.shape.clone();
                s.obstacle = Some(i);
                s.draggable = o.motion == MotionSpec::Fixed;
            }
        }
        if let Some(t) = &self.scene.tank
            && let Some(s) = f.solids.first_mut()
        {
            s.tank = true;
            s.shape = ShapeSpec::Box {
                min: t.min.clone(),
                max: t.max.clone(),
            };
        }
        for p in &mut f.probes {
            if let Some((_, label, curve)) = self.references.iter().find(|r| r.0 == p.name) {
                p.reference_label = label.clone();
                p.reference = Some(curve.clone());
            }
        }
        f
    }
}
