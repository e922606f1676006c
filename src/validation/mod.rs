//! `sluice validate`: runs validation cases, compares each with its reference (experiment or exact
//! solution) and reports metrics with their tolerances, CSVs of both series and PNG plots.

pub mod accuracy;
pub mod cases;
pub mod plot;
pub mod report;
pub mod seed;
pub mod study;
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
            format!("{}", self.tolerance)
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
}

impl CaseResult {
    pub fn pass(&self) -> bool {
        self.metrics.iter().all(Metric::pass)
    }
}
