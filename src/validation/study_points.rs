//! A study as data: what is varied (`study.json`) and one result file per point of the cross
//! product (`points/K.json`), so that the points can run anywhere — one after another here, or
//! as the tasks of a batch job — and the table is always built from the files.

use super::cases::{CASES, SIMULATION_FAILED, Setup, run_case};
use crate::output::files::write_atomic;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The file that describes a study in its directory.
pub const SPEC_FILE: &str = "study.json";
/// The folder of per-point results in a study's directory.
pub const POINTS_DIR: &str = "points";

/// Everything a point needs to run on its own: the case, the variations, the cross product
/// spelled out (so a task never recomputes it differently) and the directory the scene paths
/// are relative to.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct StudySpec {
    pub case: String,
    pub varies: Vec<String>,
    pub metric: Option<String>,
    pub quick: bool,
    /// The project directory whose `scenes/` the case loads (absolute).
    pub root: PathBuf,
    /// The `key=value` overrides of each point, in the order of `--vary`.
    pub points: Vec<Vec<String>>,
}

impl StudySpec {
    /// Checks the case and expands the cross product; nothing is run.
    pub fn new(
        case: &str,
        varies: &[String],
        metric: Option<&str>,
        quick: bool,
        root: &Path,
    ) -> Result<Self, String> {
        if !CASES.contains(&case) {
            return Err(format!(
                "unknown case `{case}`; cases: {}",
                CASES.join(", ")
            ));
        }
        let root = std::path::absolute(root)
            .map_err(|e| format!("cannot resolve {}: {e}", root.display()))?;
        Ok(Self {
            case: case.to_owned(),
            varies: varies.to_vec(),
            metric: metric.map(str::to_owned),
            quick,
            root,
            points: cross_product(varies)?,
        })
    }

    /// Writes `study.json` to `dir`; results of an earlier study there are removed, so that
    /// they cannot be collected with this one.
    pub fn save(&self, dir: &Path) -> Result<(), String> {
        let points = dir.join(POINTS_DIR);
        if points.is_dir() {
            std::fs::remove_dir_all(&points)
                .map_err(|e| format!("cannot clear {}: {e}", points.display()))?;
        }
        std::fs::create_dir_all(&points)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let json = serde_json::to_string_pretty(self).map_err(|e| e.to_string())?;
        write_atomic(&dir.join(SPEC_FILE), json.as_bytes()).map_err(|e| e.to_string())
    }

    pub fn load(dir: &Path) -> Result<Self, String> {
        let path = dir.join(SPEC_FILE);
        let text = std::fs::read_to_string(&path).map_err(|e| {
            format!(
                "{}: {e} (a study directory is made by `sluice study CASE --vary ... --out DIR` or `--slurm DIR`)",
                path.display()
            )
        })?;
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    }
}

/// What one point produced. Non-finite numbers are absent (JSON has none): a failed run has
/// no error, wall time or spacing.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct PointResult {
    pub index: usize,
    pub settings: Vec<String>,
    /// The name of the metric taken as the error.
    pub metric: Option<String>,
    pub error: Option<f64>,
    /// The metric's value with its sign (`error` is its magnitude): a series whose sign changes
    /// crosses zero between two spacings rather than converging. Absent in older files.
    #[serde(default)]
    pub signed_error: Option<f64>,
    /// The metric's tolerance (absent for a figure that is only reported, and in older files).
    #[serde(default)]
    pub tolerance: Option<f64>,
    pub wall_s: Option<f64>,
    pub particles: usize,
    pub steps: u64,
    pub dx: Option<f64>,
    /// Why the simulation stopped early, when its guard stopped it.
    pub failure: Option<String>,
    /// The machine that ran the point: wall times compare only on one machine.
    pub host: String,
    /// The Slurm job (`SLURM_ARRAY_JOB_ID`) when the point ran as an array task: tasks may
    /// share a node and run at the same time.
    pub slurm_job: Option<String>,
}

fn point_path(dir: &Path, index: usize) -> PathBuf {
    dir.join(POINTS_DIR).join(format!("{index}.json"))
}

/// The name this machine goes by (Slurm's node name on a cluster).
pub fn host_name() -> String {
    std::env::var("SLURMD_NODENAME")
        .ok()
        .or_else(|| std::fs::read_to_string("/etc/hostname").ok())
        .map(|s| s.trim().to_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown".into())
}

/// Runs point `index` of the study in `dir` and writes `points/index.json`. The one entry both
/// the local study and a batch task use. A run stopped by its guard is a result (written, `Ok`);
/// an error in the study itself (no such metric, a scene that does not load) is `Err`.
pub fn run_point(spec: &StudySpec, index: usize, dir: &Path) -> Result<PointResult, String> {
    let settings = spec.points.get(index).ok_or_else(|| {
        format!(
            "point {index} does not exist: the study has {} points (0..={})",
            spec.points.len(),
            spec.points.len().saturating_sub(1)
        )
    })?;
    eprintln!(
        "study {}/{}: {}",
        index + 1,
        spec.points.len(),
        settings.join(" ")
    );
    let setup = Setup {
        quick: spec.quick,
        root: &spec.root,
        overrides: settings,
    };
    let mut result = PointResult {
        index,
        settings: settings.clone(),
        metric: None,
        error: None,
        signed_error: None,
        tolerance: None,
        wall_s: None,
        particles: 0,
        steps: 0,
        dx: None,
        failure: None,
        host: host_name(),
        slurm_job: std::env::var("SLURM_ARRAY_JOB_ID").ok(),
    };
    match run_case(&spec.case, &setup) {
        Ok(r) => {
            let m = match &spec.metric {
                None => r.metrics.first().ok_or("the case has no metric")?,
                Some(name) => r
                    .metrics
                    .iter()
                    .find(|m| m.name.contains(name.as_str()))
                    .ok_or_else(|| {
                        let names: Vec<&str> = r.metrics.iter().map(|m| m.name.as_str()).collect();
                        format!(
                            "{} has no metric containing `{name}`; its metrics: {}",
                            spec.case,
                            names.join("; ")
                        )
                    })?,
            };
            eprintln!("  {} = {:.4}, {:.1} s wall", m.name, m.value, r.wall_s);
            result.metric = Some(m.name.clone());
            result.error = Some(m.value.abs()).filter(|e| e.is_finite());
            result.signed_error = Some(m.value).filter(|e| e.is_finite());
            result.tolerance = Some(m.tolerance).filter(|t| t.is_finite());
            result.wall_s = Some(r.wall_s);
            result.particles = r.particles;
            result.steps = r.steps;
            result.dx = Some(r.dx).filter(|d| d.is_finite());
        }
        // A blown-up run is a result of the study (e.g. a scheme that is unstable at this
        // resolution), not a reason to lose the others.
        Err(e) if e.starts_with(SIMULATION_FAILED) => {
            eprintln!("  failed: {e}");
            result.failure = Some(e);
        }
        Err(e) => return Err(e),
    }
    let json = serde_json::to_string_pretty(&result).map_err(|e| e.to_string())?;
    write_atomic(&point_path(dir, index), json.as_bytes()).map_err(|e| e.to_string())?;
    Ok(result)
}

/// Every point's result from `dir`, in point order; an error naming the points not there yet.
pub fn load_points(spec: &StudySpec, dir: &Path) -> Result<Vec<PointResult>, String> {
    let mut found = vec![];
    let mut missing = vec![];
    for index in 0..spec.points.len() {
        let path = point_path(dir, index);
        match std::fs::read_to_string(&path) {
            Ok(text) => {
                let p: PointResult =
                    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
                if p.settings != spec.points[index] {
                    return Err(format!(
                        "{} holds settings `{}`, but point {index} of {} is `{}`: the file belongs to another study",
                        path.display(),
                        p.settings.join(" "),
                        dir.join(SPEC_FILE).display(),
                        spec.points[index].join(" ")
                    ));
                }
                found.push(p);
            }
            Err(_) => missing.push(index),
        }
    }
    if !missing.is_empty() {
        let list: Vec<String> = missing.iter().map(|k| k.to_string()).collect();
        return Err(format!(
            "{} of {} points have no result in {} yet: task ids {} (each is `sluice study --task {} --index K`, or the array task SLURM_ARRAY_TASK_ID = K)",
            missing.len(),
            spec.points.len(),
            dir.join(POINTS_DIR).display(),
            list.join(","),
            dir.display()
        ));
    }
    Ok(found)
}

/// Splits `v1,v2,...` at top-level commas (values may be JSON with commas inside).
pub fn split_values(list: &str) -> Vec<String> {
    let (mut out, mut cur, mut depth, mut quoted) = (vec![], String::new(), 0i32, false);
    for ch in list.chars() {
        match ch {
            '"' => quoted = !quoted,
            '{' | '[' if !quoted => depth += 1,
            '}' | ']' if !quoted => depth -= 1,
            ',' if depth == 0 && !quoted => {
                out.push(std::mem::take(&mut cur));
                continue;
            }
            _ => {}
        }
        cur.push(ch);
    }
    out.push(cur);
    out.into_iter()
        .map(|s| s.trim().to_owned())
        .filter(|s| !s.is_empty())
        .collect()
}

/// The cross product of `key=v1,v2` specifications as override lists. The key `with` takes
/// bundles: each value is one or more `key=value` assignments joined by `&`, for settings that
/// only make sense together (`with=scheme="Riemann"&riemann.dissipation="Full",scheme=...`).
pub const BUNDLE_KEY: &str = "with";

pub fn cross_product(varies: &[String]) -> Result<Vec<Vec<String>>, String> {
    let mut runs = vec![vec![]];
    for v in varies {
        let (key, list) = v
            .split_once('=')
            .ok_or_else(|| format!("--vary {v}: expected key=v1,v2,..."))?;
        let values = split_values(list);
        if values.is_empty() {
            return Err(format!("--vary {v}: no values"));
        }
        runs = runs
            .into_iter()
            .flat_map(|r: Vec<String>| {
                values.iter().map(move |val| {
                    let mut r = r.clone();
                    if key.trim() == BUNDLE_KEY {
                        r.extend(val.split('&').map(|a| a.trim().to_owned()));
                    } else {
                        r.push(format!("{}={val}", key.trim()));
                    }
                    r
                })
            })
            .collect();
    }
    Ok(runs)
}

/// One run of the study.
#[derive(Clone, Debug)]
pub struct Run {
    /// The `key=value` overrides of this run.
    pub settings: Vec<String>,
    pub error: f64,
    /// The error with its sign (the metric's value); NaN where the point file has none.
    pub signed: f64,
    /// The metric's tolerance; infinite for a figure that is only reported.
    pub tolerance: f64,
    pub wall_s: f64,
    pub particles: usize,
    pub steps: u64,
    pub dx: f64,
    pub pareto: bool,
    /// Why the run stopped, when it failed (its error is then infinite).
    pub failure: Option<String>,
}

impl Run {
    /// The run's settings other than the resolution: runs with the same key form one series.
    pub fn series_key(&self) -> String {
        let key: Vec<&str> = self
            .settings
            .iter()
            .filter(|s| !s.starts_with("particle_spacing="))
            .map(|s| s.as_str())
            .collect();
        key.join(" ")
    }
}

impl From<PointResult> for Run {
    fn from(p: PointResult) -> Self {
        Run {
            settings: p.settings,
            error: p.error.unwrap_or(f64::INFINITY),
            signed: p.signed_error.unwrap_or(f64::NAN),
            tolerance: p.tolerance.unwrap_or(f64::INFINITY),
            wall_s: p.wall_s.unwrap_or(f64::NAN),
            particles: p.particles,
            steps: p.steps,
            dx: p.dx.unwrap_or(f64::NAN),
            pareto: false,
            failure: p.failure,
        }
    }
}
