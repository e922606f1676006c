//! One study's runs with what the page reads off them: the label of each run, the default
//! setting's runs, what the metric resolves, and the finest spacing's comparisons.

use super::plans::StudyPlan;
use crate::validation::study::Run;

/// A study run, with the scatter measured for it.
pub struct Studied<'a> {
    pub plan: &'a StudyPlan,
    pub runs: Vec<Run>,
    /// The largest change of the default setting's error at the finest spacing when its three
    /// Courant numbers move by ±4 % (a change that should not matter), NaN when those runs
    /// failed.
    pub scatter: f64,
}

impl<'a> Studied<'a> {
    /// The smallest error difference the metric resolves: the measured scatter or the data's
    /// own floor, whichever is larger.
    pub fn resolves(&self) -> f64 {
        let s = if self.scatter.is_finite() { self.scatter } else { 0.0 };
        s.max(self.plan.data_floor.0)
    }

    /// The metric's tolerance (infinite for a figure that is only reported).
    pub fn tolerance(&self) -> f64 {
        self.runs
            .iter()
            .map(|r| r.tolerance)
            .find(|t| t.is_finite())
            .unwrap_or(f64::INFINITY)
    }

    /// The finest spacing any run finished at.
    pub fn finest(&self) -> Option<f64> {
        self.ok().map(|r| r.dx).min_by(f64::total_cmp)
    }

    pub fn ok(&self) -> impl Iterator<Item = &Run> {
        self.runs.iter().filter(|r| r.failure.is_none())
    }

    pub fn label(&self, r: &Run) -> String {
        self.plan.label(r)
    }

    /// The finished run labelled `label` at spacing `dx`.
    pub fn at(&self, label: &str, dx: f64) -> Option<&Run> {
        self.ok().find(|r| r.dx == dx && self.label(r) == label)
    }

    /// The labels of the runs in the order the plan's cross product gives them.
    pub fn labels(&self) -> Vec<String> {
        let mut out: Vec<String> = vec![];
        for r in &self.runs {
            let l = self.label(r);
            if !out.contains(&l) {
                out.push(l);
            }
        }
        out
    }

    /// The default setting's run at the finest spacing.
    pub fn default_at_finest(&self) -> Option<&Run> {
        self.at(&self.plan.default_label(), self.finest()?)
    }

    /// The cheapest finished run labelled `label` whose error is within the tolerance.
    pub fn cheapest_within(&self, label: &str) -> Option<&Run> {
        let tol = self.tolerance();
        self.ok()
            .filter(|r| self.label(r) == label && r.error <= tol)
            .min_by(|a, b| a.wall_s.total_cmp(&b.wall_s))
    }
}

/// A small number as the page prints it: four decimals, or two significant digits below 10⁻³
/// (a resolution of 2·10⁻⁵ printed as "0.0000" reads as none).
pub fn small(x: f64) -> String {
    if x != 0.0 && x.abs() < 1e-3 {
        format!("{x:.1e}")
    } else {
        format!("{x:.4}")
    }
}

/// An error as the page prints it: signed to four decimals, or "below ±r" where it is under
/// what the metric resolves (so no ratio is ever taken of it).
pub fn error_text(r: &Run, resolves: f64) -> String {
    if r.error < resolves {
        format!("below the ±{} the metric resolves", small(resolves))
    } else {
        format!("{:+.4}", signed(r))
    }
}

/// The run's error with its sign where known.
pub fn signed(r: &Run) -> f64 {
    if r.signed.is_finite() { r.signed } else { r.error }
}

/// "a× less error" / "a× more error" / "no error difference the metric resolves", comparing run
/// `b` against run `a` (the reference). No ratio is taken of an error below what the metric
/// resolves: such an error is said as such.
pub fn error_change(a: &Run, b: &Run, resolves: f64) -> String {
    if (a.error - b.error).abs() <= resolves || a.error.max(b.error) < resolves {
        return "no error difference the metric resolves".into();
    }
    if b.error < resolves {
        return format!("an error below the ±{} the metric resolves (from {:+.4})", small(resolves), signed(a));
    }
    if a.error < resolves {
        return format!("an error of {:+.4} (from below the ±{} the metric resolves)", signed(b), small(resolves));
    }
    if b.error < a.error {
        format!("{:.2}× less error", a.error / b.error)
    } else {
        format!("{:.2}× more error", b.error / a.error)
    }
}
