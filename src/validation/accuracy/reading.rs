//! What the page says in words, every sentence computed from the runs: each study's reading,
//! the table of what reaching the tolerance costs, and the takeaways that open the page.

use super::studied::{Studied, error_change, error_text, signed, small};
use std::fmt::Write;

/// A reading of one study at its finest spacing: the most accurate and the cheapest setting
/// (once, when they are one), what the front is made of, and what never pays.
pub fn study_reading(st: &Studied) -> String {
    let mut out = String::new();
    let res = st.resolves();
    let Some(finest) = st.finest() else {
        return "**Reading.** Every run failed.".into();
    };
    let mut at: Vec<_> = st.ok().filter(|r| r.dx == finest).collect();
    at.sort_by(|a, b| a.error.total_cmp(&b.error));
    let _ = write!(
        out,
        "**Reading.** The metric resolves ±{} here ({}). At the finest spacing (dx = {finest}), ",
        small(res),
        resolution_source(st)
    );
    if let (Some(best), Some(cheap)) = (at.first(), at.iter().min_by(|a, b| a.wall_s.total_cmp(&b.wall_s))) {
        let (lb, lc) = (st.label(best), st.label(cheap));
        if lb == lc {
            let _ = write!(
                out,
                "one setting is both the most accurate and the cheapest: {lb} (error {}, {:.1} s). ",
                error_text(best, res),
                best.wall_s
            );
        } else {
            let _ = write!(
                out,
                "the most accurate setting is {lb} (error {}, {:.1} s) and the cheapest {lc} (error {}, {:.1} s): {:.2}× the time for {}. ",
                error_text(best, res),
                best.wall_s,
                error_text(cheap, res),
                cheap.wall_s,
                best.wall_s / cheap.wall_s,
                error_change(cheap, best, res)
            );
        }
    }
    let mut front: Vec<_> = st.ok().filter(|r| r.pareto).collect();
    front.sort_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
    let mut keys: Vec<String> = vec![];
    for r in &front {
        let l = st.label(r);
        if !keys.contains(&l) {
            keys.push(l);
        }
    }
    let _ = write!(
        out,
        "The Pareto front ({} run{}) is made of {}.",
        front.len(),
        if front.len() == 1 { "" } else { "s" },
        match keys.as_slice() {
            [one] => format!("one setting only, {one}"),
            many => format!("these settings, from cheap to accurate: {}", many.join(", ")),
        }
    );
    let never: Vec<String> = st
        .labels()
        .into_iter()
        .filter(|l| !keys.contains(l) && st.ok().any(|r| &st.label(r) == l))
        .collect();
    if !never.is_empty() {
        let _ = write!(out, " Never on it: {}.", never.join(", "));
    }
    let failed: Vec<String> = st
        .runs
        .iter()
        .filter(|r| r.failure.is_some())
        .map(|r| format!("{} at dx = {}", st.label(r), r.dx))
        .collect();
    if !failed.is_empty() {
        let _ = write!(out, " Failed (blew up or tripped the guard): {}.", failed.join(", "));
    }
    out
}

/// Where a study's resolution comes from.
pub fn resolution_source(st: &Studied) -> String {
    let measured = if st.scatter.is_finite() {
        format!("the default's error moves by {} when its Courant numbers move by ±4 %", small(st.scatter))
    } else {
        "the CFL-scatter runs failed".into()
    };
    if st.plan.data_floor.0 > st.scatter.max(0.0) {
        format!("{}; {measured}", st.plan.data_floor.1)
    } else {
        measured
    }
}

/// The table "cost to reach tolerance": for each study with a tolerance and each setting, the
/// cheapest run within it, or "not reached" with the best it got.
pub fn cost_table(studies: &[Studied]) -> String {
    let mut t = String::from(
        "| case: metric (tolerance) | setting | cheapest run within tolerance | wall s | × the default's |\n|---|---|---|---|---|\n",
    );
    for st in studies.iter().filter(|s| s.tolerance().is_finite()) {
        let tol = st.tolerance();
        let default = st.cheapest_within(&st.plan.default_label()).map(|r| r.wall_s);
        for label in st.labels() {
            let head = format!("{}: {} ({tol})", st.plan.name, short_metric(st));
            match st.cheapest_within(&label) {
                Some(r) => {
                    let _ = writeln!(
                        t,
                        "| {head} | {label} | dx = {}, error {} | {:.1} | {} |",
                        r.dx,
                        error_text(r, st.resolves()),
                        r.wall_s,
                        default.map_or("— (the default does not reach it)".into(), |d| format!("{:.2}", r.wall_s / d))
                    );
                }
                None => {
                    let best = st
                        .ok()
                        .filter(|r| st.label(r) == label)
                        .min_by(|a, b| a.error.total_cmp(&b.error));
                    let _ = writeln!(
                        t,
                        "| {head} | {label} | **not reached**{} | — | — |",
                        best.map_or(" (every run failed)".into(), |b| format!(
                            " (best {:.2}× the tolerance, at dx = {})",
                            b.error / tol,
                            b.dx
                        ))
                    );
                }
            }
        }
    }
    t
}

/// The metric's name as the plan picks it, for table heads.
fn short_metric(st: &Studied) -> &'static str {
    st.plan.metric.unwrap_or("decay-rate error")
}

/// The takeaways: each is computed from the studies and said only where the runs hold it.
pub fn takeaways(studies: &[Studied]) -> Vec<String> {
    [paper_takeaway(studies), kernel_correction_takeaway(studies), time_step_takeaway(studies), reach_takeaway(studies)]
        .into_iter()
        .flatten()
        .collect()
}

/// Where the paper's full dissipation stands: whether it reaches the tolerance, whether it is
/// on the Pareto front and only as the cheapest run, and its error beside the limiter's.
fn paper_takeaway(studies: &[Studied]) -> Option<String> {
    let with: Vec<&Studied> = studies
        .iter()
        .filter(|s| s.plan.varies_label("Paper") && s.tolerance().is_finite())
        .collect();
    if with.is_empty() {
        return None;
    }
    let paper = |s: &Studied| s.plan.with_label("Paper");
    let best = |s: &Studied| {
        s.ok()
            .filter(|r| s.label(r) == paper(s))
            .map(|r| r.error / s.tolerance())
            .fold(f64::INFINITY, f64::min)
    };
    let reached: Vec<&str> = with.iter().filter(|s| best(s) <= 1.0).map(|s| s.plan.name).collect();
    let mut text = if reached.is_empty() {
        format!(
            "**The paper's scheme (full dissipation) reaches the tolerance in none of the studies that run it** ({})",
            with.iter().map(|s| format!("{}: at best {:.2}× the tolerance", s.plan.name, best(s))).collect::<Vec<_>>().join("; ")
        )
    } else {
        format!(
            "The paper's scheme (full dissipation) reaches the tolerance in {} of the {} studies that run it ({})",
            reached.len(),
            with.len(),
            reached.join(", ")
        )
    };
    let mut fronts = vec![];
    for s in &with {
        let cheapest = s.ok().map(|r| r.wall_s).fold(f64::INFINITY, f64::min);
        for r in s.ok().filter(|r| r.pareto && s.label(r) == paper(s)) {
            fronts.push(format!(
                "{} at dx = {}{}, {:.2}× the tolerance",
                s.plan.name,
                r.dx,
                if r.wall_s == cheapest { " as the cheapest run of all" } else { "" },
                r.error / s.tolerance()
            ));
        }
    }
    if fronts.is_empty() {
        text.push_str(", and is off the Pareto front in every one of them.");
    } else {
        let _ = write!(text, "; on the Pareto front only {}.", fronts.join("; "));
    }
    let mut cmp = vec![];
    for s in &with {
        let Some(dx) = s.finest() else { continue };
        let (Some(p), Some(l)) = (s.at(&paper(s), dx), s.at(&s.plan.with_label("Limiter"), dx)) else {
            continue;
        };
        cmp.push(format!(
            "{} at dx = {dx}, the paper's error {:+.1} % and the limiter's {}",
            s.plan.name,
            100.0 * signed(p),
            if l.error < s.resolves() {
                format!("below the ±{:.2} % the metric resolves", 100.0 * s.resolves())
            } else {
                format!("{:+.1} %", 100.0 * signed(l))
            }
        ));
    }
    if !cmp.is_empty() {
        let _ = write!(text, " At the finest spacing: {}.", cmp.join("; "));
    }
    Some(text)
}

/// What kernel gradient correction does to each study that varies it.
fn kernel_correction_takeaway(studies: &[Studied]) -> Option<String> {
    let mut parts = vec![];
    for s in studies.iter().filter(|s| s.plan.varies_label("+KC")) {
        let Some(dx) = s.finest() else { continue };
        let (Some(with), Some(without)) = (s.at(&s.plan.with_label("+KC"), dx), s.at(&s.plan.with_label("−KC"), dx)) else {
            continue;
        };
        let res = s.resolves();
        let verb = if (with.error - without.error).abs() <= res {
            "changes nothing the metric resolves in".to_owned()
        } else if with.error < without.error {
            "lowers the error of".to_owned()
        } else {
            "**raises** the error of".to_owned()
        };
        parts.push(format!(
            "{verb} {} ({} without, {} with, ±{} resolved; {:.2}× the time)",
            s.plan.name,
            error_text(without, res).replace(" the metric resolves", ""),
            error_text(with, res).replace(" the metric resolves", ""),
            small(res),
            with.wall_s / without.wall_s
        ));
    }
    (!parts.is_empty()).then(|| format!("Kernel gradient correction, at each study's finest spacing, {}.", parts.join("; ")))
}

/// What half the acoustic CFL and DualSPHysics's stiffer c0 buy for their time.
fn time_step_takeaway(studies: &[Studied]) -> Option<String> {
    let mut parts = vec![];
    for label in ["CFL 0.3", "c0 ×1.4"] {
        let mut ratios = vec![];
        let mut changes = vec![];
        let mut unresolved = vec![];
        for s in studies.iter().filter(|s| s.plan.varies_label(label)) {
            let Some(dx) = s.finest() else { continue };
            let (Some(d), Some(v)) = (s.at(&s.plan.default_label(), dx), s.at(&s.plan.with_label(label), dx)) else {
                continue;
            };
            ratios.push(v.wall_s / d.wall_s);
            let change = error_change(d, v, s.resolves());
            if change.starts_with("no error difference") {
                unresolved.push(s.plan.name);
            } else {
                changes.push(format!("{} in {}", change, s.plan.name));
            }
        }
        if ratios.is_empty() {
            continue;
        }
        let (lo, hi) = ratios.iter().fold((f64::MAX, f64::MIN), |a, &r| (a.0.min(r), a.1.max(r)));
        let what = if label == "CFL 0.3" {
            "Halving the acoustic CFL"
        } else {
            "DualSPHysics's c0 = 20√(gH)"
        };
        let cost = if (hi - lo) < 0.01 { format!("{lo:.2}×") } else { format!("{lo:.2}–{hi:.2}×") };
        let mut buys = vec![];
        if !unresolved.is_empty() {
            buys.push(format!("no error change the metric resolves in {}", unresolved.join(" and ")));
        }
        buys.extend(changes);
        parts.push(format!("{what} costs {cost} the wall time for {}", buys.join(", and ")));
    }
    (!parts.is_empty()).then(|| format!("{}.", parts.join("; ")))
}

/// Which studies the default settings bring within tolerance, and at what spacing.
fn reach_takeaway(studies: &[Studied]) -> Option<String> {
    let with_tol: Vec<&Studied> = studies.iter().filter(|s| s.tolerance().is_finite()).collect();
    if with_tol.is_empty() {
        return None;
    }
    let mut reached = vec![];
    let mut not = vec![];
    for s in &with_tol {
        match s.cheapest_within(&s.plan.default_label()) {
            Some(r) => reached.push(format!("{} at dx = {} ({:.1} s)", s.plan.name, r.dx, r.wall_s)),
            None => not.push(s.plan.name.to_string()),
        }
    }
    let mut text = format!(
        "The default settings reach the tolerance in {} of {} studies: {}",
        reached.len(),
        with_tol.len(),
        if reached.is_empty() { "none".into() } else { reached.join(", ") }
    );
    if !not.is_empty() {
        let _ = write!(text, "; not {}", not.join(", "));
    }
    text.push('.');
    Some(text)
}
