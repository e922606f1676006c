//! The studies docs/accuracy.md runs: for each, the case, the metric taken as the error, the
//! spacings, and the settings it varies, each with the short label the page prints. The first
//! value of every axis is the scene's own setting (the default the costs are measured against).

use crate::validation::study::Run;

/// One setting a study varies besides the resolution: each value as `--vary` writes it, with
/// its short label.
pub struct Axis {
    pub key: &'static str,
    pub values: &'static [(&'static str, &'static str)],
}

/// One study on the page.
pub struct StudyPlan {
    pub name: &'static str,
    pub case: &'static str,
    /// Part of the metric's name (None: the case's first metric).
    pub metric: Option<&'static str>,
    /// The spacings, as `--vary particle_spacing=` lists them (full and `--quick`).
    pub spacings: &'static str,
    pub quick_spacings: &'static str,
    pub axes: &'static [Axis],
    /// The error below which the reference data cannot tell two runs apart, beside the
    /// scatter the page measures (0: the measured scatter alone), with its source.
    pub data_floor: (f64, &'static str),
    /// What the metric measures and why it is the one studied.
    pub about: &'static str,
}

/// The pair schemes: the limiter (every shipped dam break's), the paper's full dissipation with
/// its impedance C_RL, classic WCSPH, and the paper's with reconstructed states.
const SCHEMES: Axis = Axis {
    key: "with",
    values: &[
        (
            r#"scheme="Riemann"&riemann.dissipation={"LowDissipation":{"eta":3.0}}"#,
            "Limiter",
        ),
        (
            r#"scheme="Riemann"&riemann.dissipation="Full"&riemann.impedance="Roe""#,
            "Paper",
        ),
        (r#"scheme={"Classic":{"alpha":0.02}}"#, "Classic α=0.02"),
        (
            r#"scheme="Riemann"&riemann.dissipation="Full"&riemann.impedance="Roe"&riemann.reconstruction={"Linear":{"limiter":"VanLeer"}}"#,
            "Paper+MUSCL",
        ),
    ],
};

/// What the labels stand for, for the page's key.
pub const LABELS: &[(&str, &str)] = &[
    ("Limiter", "Riemann pairs with Zhang, Hu & Adams's (2017) low-dissipation limiter (η = 3), the default of every scene but the seed's"),
    ("Paper", "Riemann pairs with full dissipation and the impedance C_RL: the seed paper's eqs. (13)–(15); the case's walls and effects otherwise"),
    ("Classic α=0.02", "classic WCSPH: mean interface states and Monaghan's artificial viscosity α = 0.02"),
    ("Paper+MUSCL", "the paper's scheme with each fluid pair's states reconstructed to its midpoint from limited, kernel-corrected gradients (van Leer; `riemann.reconstruction`, src/core/reconstruction/)"),
    ("±KC", "with or without kernel gradient correction in the continuity equation"),
    ("adaptive h / fixed h", "Sod's smoothing length solved from the density, or fixed at 2 dx₀ with density summation"),
    ("CFL 0.3", "half the default acoustic Courant number 0.6"),
    ("c0 ×1.4", "DualSPHysics's sound speed 20√(gH), 1.41× the default 10√(2gH): a stiffer fluid and a 1.41× smaller time step"),
];

pub const STUDIES: [StudyPlan; 6] = [
    StudyPlan {
        name: "taylor_green",
        case: "taylor_green",
        metric: None,
        spacings: "0.04,0.02,0.01",
        quick_spacings: "0.04,0.02",
        axes: &[
            SCHEMES,
            Axis {
                key: "effects",
                values: &[
                    (r#"["Viscosity","KernelCorrection","ParticleShifting"]"#, "+KC"),
                    (r#"["Viscosity","ParticleShifting"]"#, "−KC"),
                ],
            },
        ],
        data_floor: (0.0, "an exact solution"),
        about: "The Taylor–Green vortex has an exact solution, so its decay-rate error is pure numerical error: the scheme's dissipation on top of the physical viscosity. The classic scheme's artificial viscosity and the Riemann solver's dissipation compete here directly.",
    },
    StudyPlan {
        name: "martin_moyce",
        case: "martin_moyce",
        metric: Some("front speed"),
        spacings: "0.05,0.025,0.0125",
        quick_spacings: "0.05,0.025",
        axes: &[SCHEMES],
        data_floor: (0.02, "Martin & Moyce's table is read to ±2 %"),
        about: "The surge front's speed once the start no longer matters (1.4 ≤ T ≤ 2.5), against Martin & Moyce (1952): a free-surface flow whose error does not vanish with dx, so the curves flatten at the data's scatter.",
    },
    StudyPlan {
        name: "sod",
        case: "sod",
        metric: Some("L1(ρ)"),
        spacings: "0.0025,0.00125,0.000625,0.0003125",
        quick_spacings: "0.0025,0.00125",
        axes: &[Axis {
            key: "effects",
            values: &[
                (r#"["EnergyEquation","AdaptiveSmoothingLength"]"#, "adaptive h"),
                (r#"["EnergyEquation","DensityReinitialisation"]"#, "fixed h"),
            ],
        }],
        data_floor: (0.0, "an exact solution"),
        about: "Sod's shock tube against the exact Riemann solution: L1 of density over the whole tube, with the smoothing length solved from the density (AdaptiveSmoothingLength, the scene's choice) against the fixed h = 2dx₀ (density summation each step). With the fixed h the rarefied gas loses its neighbours and the error stalls; the adaptive h costs about twice the time steps (the compressed gas has the smaller h) and the Newton solve. L1(ρ) has no tolerance of its own (the validation asserts its order), so this study is left out of the figure and the cost table above.",
    },
    StudyPlan {
        name: "buchner",
        case: "buchner",
        metric: Some("mean p"),
        spacings: "0.03,0.015,0.01",
        quick_spacings: "0.03,0.015",
        axes: &[Axis {
            key: "effects",
            values: &[
                (r#"["Gravity","Viscosity","KernelCorrection","PressureFloor"]"#, "+KC"),
                (r#"["Gravity","Viscosity","PressureFloor"]"#, "−KC"),
            ],
        }],
        data_floor: (0.0, "the measured scatter"),
        about: "The far-wall load of the Buchner dam break (mean p/(ρgH) over 3 ≤ T ≤ 5.5, against the experiment) with and without kernel gradient correction in the continuity equation.",
    },
    StudyPlan {
        name: "buchner_time_step",
        case: "buchner",
        metric: Some("RMS of load"),
        spacings: "0.015,0.01",
        quick_spacings: "0.03",
        axes: &[Axis {
            key: "with",
            values: &[
                ("cfl.acoustic=0.6", "default"),
                ("cfl.acoustic=0.3", "CFL 0.3"),
                ("fluid.sound_speed=48.52", "c0 ×1.4"),
            ],
        }],
        data_floor: (0.0, "the measured scatter"),
        about: "What the time step costs in accuracy: the defaults (c0 = 10√(2gH) = 34.3 m/s, acoustic CFL 0.6) against half the acoustic CFL and against DualSPHysics's c0 = 20√(gH) = 48.5 m/s (a 1.41× smaller time step and a stiffer fluid), on the far-wall load's RMS error.",
    },
    StudyPlan {
        name: "lobovsky_time_step",
        case: "lobovsky",
        metric: Some("sensor 1, z = 3 mm: mean"),
        spacings: "0.004",
        quick_spacings: "0.01",
        axes: &[Axis {
            key: "with",
            values: &[
                ("cfl.acoustic=0.6", "default"),
                ("cfl.acoustic=0.3", "CFL 0.3"),
                ("fluid.sound_speed=34.31", "c0 ×1.4"),
            ],
        }],
        data_floor: (0.0, "the measured scatter"),
        about: "The same for the Lobovský case at the peer's spacing: defaults (c0 = 24.3 m/s, acoustic CFL 0.6), acoustic CFL 0.3, and c0 = 20√(gH) = 34.3 m/s as DualSPHysics runs it, on sensor 1's quasi-static load (the noise at each is in the study's table). One spacing: no order.",
    },
];

impl Axis {
    /// The assignments value `k` sets (a `with=` bundle splits at `&`).
    fn assignments(&self, k: usize) -> Vec<String> {
        let v = self.values[k].0;
        if self.key == crate::validation::study::BUNDLE_KEY {
            v.split('&').map(|a| a.trim().to_owned()).collect()
        } else {
            vec![format!("{}={v}", self.key)]
        }
    }
}

impl StudyPlan {
    /// The `--vary` arguments of the study.
    pub fn varies(&self, quick: bool) -> Vec<String> {
        let mut v = vec![format!(
            "particle_spacing={}",
            if quick { self.quick_spacings } else { self.spacings }
        )];
        for a in self.axes {
            let values: Vec<&str> = a.values.iter().map(|x| x.0).collect();
            v.push(format!("{}={}", a.key, values.join(",")));
        }
        v
    }

    /// The scene's own settings (every axis's first value) as overrides.
    pub fn default_overrides(&self) -> Vec<String> {
        self.axes.iter().flat_map(|a| a.assignments(0)).collect()
    }

    /// The short label of a run's settings (its axes' labels joined), or its settings when a
    /// value is not the plan's.
    pub fn label(&self, run: &Run) -> String {
        let mut parts = vec![];
        for a in self.axes {
            // The most specific value whose settings the run holds: "Paper+MUSCL" holds all of
            // "Paper"'s and one more.
            let holds = |k: &usize| a.assignments(*k).iter().all(|s| run.settings.contains(s));
            match (0..a.values.len()).filter(holds).max_by_key(|&k| (a.assignments(k).len(), std::cmp::Reverse(k))) {
                Some(k) => parts.push(a.values[k].1),
                None => return run.series_key(),
            }
        }
        parts.join(" ")
    }

    /// The label of the scene's own settings.
    pub fn default_label(&self) -> String {
        self.axes.iter().map(|a| a.values[0].1).collect::<Vec<_>>().join(" ")
    }

    /// Whether one of the axes has a value labelled `label`.
    pub fn varies_label(&self, label: &str) -> bool {
        self.axes.iter().any(|a| a.values.iter().any(|v| v.1 == label))
    }

    /// The label of the default with axis value `label` put in place of its axis's default.
    pub fn with_label(&self, label: &str) -> String {
        self.axes
            .iter()
            .map(|a| {
                if a.values.iter().any(|v| v.1 == label) {
                    label
                } else {
                    a.values[0].1
                }
            })
            .collect::<Vec<_>>()
            .join(" ")
    }
}

#[cfg(test)]
mod tests {
    //! Contract: every study's varied values parse as scene overrides of its case's scene, the
    //! first value of every axis is the scene's own setting, and labels map back to runs.
    use super::*;

    #[test]
    fn labels_map_runs_and_defaults_are_first() {
        let plan = &STUDIES[0];
        let points = crate::validation::study::cross_product(&plan.varies(false)).unwrap();
        assert_eq!(points.len(), 3 * 4 * 2);
        let run = |settings: Vec<String>| Run {
            settings,
            error: 0.0,
            signed: 0.0,
            tolerance: 1.0,
            wall_s: 1.0,
            particles: 1,
            steps: 1,
            dx: 0.01,
            pareto: false,
            failure: None,
        };
        assert_eq!(plan.label(&run(points[0].clone())), "Limiter +KC");
        assert_eq!(plan.label(&run(points[3].clone())), "Paper −KC");
        assert_eq!(plan.label(&run(points[5].clone())), "Classic α=0.02 −KC");
        // A run holding all of another value's settings and more is labelled as the more
        // specific one (the first match would say "Paper −KC").
        assert_eq!(plan.label(&run(points[7].clone())), "Paper+MUSCL −KC");
        assert_eq!(plan.default_label(), "Limiter +KC");
        assert_eq!(plan.with_label("Paper"), "Paper +KC");
    }

    /// The first value of each axis must be what the case's scene already runs, or "default"
    /// would name a setting the shipped scene does not use. Broken once: Buchner's −KC listed
    /// first → "buchner: the first values are not the scene's".
    #[test]
    fn the_first_value_is_the_scenes_own() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let scene_of = |case: &str| match case {
            "taylor_green" => "taylor_green_2d.ron",
            "martin_moyce" => "bench/dambreak_val2d.ron",
            "sod" => "sod_shock_tube_1d.ron",
            "buchner" => "dam_break_2d.ron",
            "lobovsky" => "lobovsky_2d.ron",
            other => panic!("no scene for {other}"),
        };
        for plan in &STUDIES {
            let path = root.join("scenes").join(scene_of(plan.case));
            let shipped = crate::scene::load_scene(&path, &[]).unwrap();
            let with_defaults = crate::scene::load_scene(&path, &plan.default_overrides())
                .unwrap_or_else(|e| panic!("{}: {e}", plan.name));
            assert_eq!(shipped, with_defaults, "{}: the first values are not the scene's", plan.name);
            for point in crate::validation::study::cross_product(&plan.varies(false)).unwrap() {
                crate::scene::load_scene(&path, &point).unwrap_or_else(|e| panic!("{}: {e}", plan.name));
            }
        }
    }
}
