//! Pacing: how many advection steps the host takes to hold the wanted ratio of simulated to
//! wall time.

use super::host::SimHost;
use crate::sim::SimStatus;
use std::time::Instant;

impl SimHost {
    /// Steps while the simulation is behind the wanted speed, for at most `budget` of wall time.
    /// Returns the number of steps taken.
    pub fn advance(&mut self, budget: std::time::Duration) -> usize {
        if self.status() != SimStatus::Running {
            return 0;
        }
        let t = self.time();
        let (w0, t0) = *self.anchor.get_or_insert((Instant::now(), t));
        let begin = Instant::now();
        let mut n = 0;
        while self.status() == SimStatus::Running
            && self.time() < t0 + self.speed * w0.elapsed().as_secs_f64()
            && begin.elapsed() < budget
        {
            self.step();
            n += 1;
        }
        // Far behind (slower than wanted): measure from now, so catching up never bursts.
        if self.time() + 0.25 * self.speed < t0 + self.speed * w0.elapsed().as_secs_f64() {
            self.anchor = Some((Instant::now(), self.time()));
        }
        n
    }
}
