//! `sluice validate`: runs validation cases, compares each with its reference (experiment or exact
//! solution) and reports metrics with their tolerances, CSVs of both series and PNG plots.

pub mod accuracy;
pub mod cases;
pub mod droplets;
pub mod plot;
pub mod report;
pub mod seed;
mod seed_page;
mod seed_variants;
pub mod study;
pub mod study_plot;
pub mod study_points;
pub mod study_slurm;

/// One measured number, the tolerance it is held to, and why that tolerance.
#[derive(Clone, Debug)]
pub struct Metric {
    pub name: String,
    pub value: f64,
    pub tolerance: f64,
    pub unit: &'static str,
    pub reason: &'static str,
}

impl Metric {
    pub fn pass(&self) -> bool {
        self.value.is_finite() && self.value.abs() <= self.tolerance
    }

    /// A figure reported beside the asserted ones, with no tolerance of its own (the report
    /// shows "—"; it fails only if it is not a number).
    pub fn reported(name: String, value: f64, unit: &'static str, reason: &'static str) -> Self {
        Metric {
            name,
            value,
            tolerance: f64::INFINITY,
            unit,
            reason,
        }
    }

    /// The tolerance as the report prints it.
    pub fn tolerance_text(&self) -> String {
        if self.tolerance.is_finite() {
            // A tolerance computed from a formula (2^-0.6, ln 2) prints to four decimals, not
            // its seventeen digits; a written one (0.05, 120) prints as written.
            let written = format!("{}", self.tolerance);
            if written.len() <= 8 {
                written
            } else {
                let short = format!("{:.4}", self.tolerance);
                short.trim_end_matches('0').trim_end_matches('.').to_owned()
            }
        } else {
            "— (reported)".into()
        }
    }
}

/// A series to plot and tabulate.
#[derive(Clone, Debug)]
pub struct Curve {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Reference data are drawn as markers, simulations as lines.
    pub markers: bool,
    /// The sub-plot this curve belongs to (cases with several gauges draw one panel per gauge);
    /// empty for a single-panel case.
    pub panel: String,
}

impl Curve {
    /// A simulated series (drawn as a line).
    pub fn simulated(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            markers: false,
            panel: String::new(),
        }
    }

    /// A reference series (drawn as markers).
    pub fn reference(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            markers: true,
            ..Self::simulated(label, points)
        }
    }

    pub fn in_panel(mut self, panel: impl Into<String>) -> Self {
        self.panel = panel.into();
        self
    }
}

/// The outcome of one case.
#[derive(Clone, Debug)]
pub struct CaseResult {
    pub id: &'static str,
    pub title: String,
    pub reference: String,
    pub x_label: String,
    pub y_label: String,
    pub curves: Vec<Curve>,
    pub metrics: Vec<Metric>,
    pub particles: usize,
    pub dx: f64,
    pub wall_s: f64,
    pub steps: u64,
    /// How often the walls' put-back net acted, over the fluid particle-steps it watched.
    pub net: NetCount,
}

impl CaseResult {
    pub fn pass(&self) -> bool {
        self.metrics.iter().all(Metric::pass)
    }
}

/// Issue 13's bound on the put-back net: a shipped dam break may need it at most once per 10⁵
/// fluid particle-steps (the reports' metric and the penetration tests hold it).
pub const MAX_PUT_BACKS_PER_1E5: f64 = 1.0;

/// The put-back net's count over a case's runs (`SimClock::wall_put_backs` and
/// `fluid_particle_steps`), for the reports' "put-backs per 10⁵" column: issue 13 holds the
/// shipped dam breaks to at most one per 10⁵ fluid particle-steps (tests/no_penetration.rs
/// asserts it over their first 0.5 s; the reports show it over the whole run).
#[derive(Clone, Copy, Debug, Default)]
pub struct NetCount {
    pub put_backs: u64,
    pub fluid_particle_steps: u64,
}

impl NetCount {
    pub fn of(clock: &crate::sim::SimClock) -> Self {
        Self {
            put_backs: clock.wall_put_backs,
            fluid_particle_steps: clock.fluid_particle_steps,
        }
    }

    /// Put-backs per 10⁵ fluid particle-steps (NaN without a run).
    pub fn per_1e5(&self) -> f64 {
        if self.fluid_particle_steps == 0 {
            return f64::NAN;
        }
        self.put_backs as f64 * 1e5 / self.fluid_particle_steps as f64
    }

    /// Put-backs per 10⁵ fluid particle-steps, as the reports print it ("—" without a run).
    pub fn per_1e5_text(&self) -> String {
        if self.fluid_particle_steps == 0 {
            return "—".into();
        }
        format!("{:.3}", self.per_1e5())
    }
}

impl std::ops::AddAssign for NetCount {
    fn add_assign(&mut self, o: Self) {
        self.put_backs += o.put_backs;
        self.fluid_particle_steps += o.fluid_particle_steps;
    }
}

#[cfg(test)]
mod tests {
    use super::Metric;

    #[test]
    fn a_tolerance_prints_as_written_or_to_four_decimals() {
        let with = |tolerance: f64| {
            Metric { tolerance, ..Metric::reported("m".into(), 0.0, "", "") }.tolerance_text()
        };
        assert_eq!(with(0.05), "0.05");
        assert_eq!(with(120.0), "120");
        assert_eq!(with(2f64.powf(-0.6)), "0.6598");
        assert_eq!(with(2f64.ln()), "0.6931");
        assert_eq!(Metric::reported("m".into(), 0.0, "", "").tolerance_text(), "— (reported)");
    }
}
