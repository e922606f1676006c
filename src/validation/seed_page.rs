//! docs/seed.md from the seed comparison's runs: the paper's equations mapped to code and tests,
//! its cases, the snapshots with their droplet counts, and the claim table with its reading.

use super::seed_variants::{ClaimRow, G, H, RHO0, VARIANTS};
use crate::scene::load_scene;
use std::path::Path;

/// Where each equation of the paper lives and what checks it.
const EQUATIONS: &[(&str, &str, &str, &str)] = &[
    ("(1)–(2)", "kernel approximation of f and ∇f", "realised through (3)–(4)", "—"),
    ("(3)", "particle approximation f_i = Σ f_j W_ij m_j/ρ_j", "`src/core/summation.rs` (density by summation), `src/sim/probes.rs` (probe interpolation)", "`tests/seed.rs` hydrostatic start"),
    ("(4)", "particle gradient Σ f_j ∇W_ij m_j/ρ_j", "`src/core/rates.rs` (pair loops)", "`tests/lattice_consistency.rs`"),
    ("(5)", "the kernel tends to a Dirac δ (normalised)", "`src/core/kernel.rs`", "`kernels_integrate_to_one_and_derivative_matches_finite_difference`, `kernels_are_normalised_and_gradient_consistent_on_lattices`"),
    ("(6)", "cubic spline, α_d = 1/h, 15/(7πh²), 3/(2πh³), support 2h", "`src/core/kernel.rs` (`KernelKind::CubicSpline`)", "same; `tests/seed.rs` (seed scenes use it)"),
    ("(7)", "continuity (1/ρ)Dρ/Dt + ∇·v = 0", "discretised as (11)", "—"),
    ("(8)", "momentum with ν∇²v and body force f", "(12) for −∇p/ρ; `src/core/viscosity.rs` (Morris et al. 1997 laminar term); gravity in `src/core/integrate.rs`", "`tests/hydrostatic.rs`, `tests/validation_quick.rs` (Taylor–Green decay rate)"),
    ("(9)", "EOS p = (γ−1)ρe", "`src/core/eos.rs` (`IdealGas`); water uses the weakly compressible `Linear` p = c0²(ρ−ρ0) (the paper prints no liquid EOS or c0)", "`liquids_invert_and_gas_sound_speed_is_textbook`, `tests/sod_shock_tube.rs`"),
    ("(10)", "sound speed c = √(γp/ρ)", "`src/core/eos.rs`", "same"),
    ("(11)", "dρ_a/dt = 2ρ_a Σ_b (u_a − u*)·∇_aW_ab V_b, gradient renormalised", "`src/core/rates.rs` `continuity_rates` with B_a from `src/core/correction.rs` (effect `KernelCorrection`)", "`kernel_correction_reproduces_linear_gradients_in_the_interior`, `tests/seed.rs`"),
    ("(12)", "du_a/dt = −2 Σ_b (p*/ρ_a) ∇_aW_ab V_b", "`src/core/rates.rs` `momentum_rates`; the seed scenes name `pressure_gradient: Raw` (as printed); Sluice's default divides ∇W by its lattice moment (`src/core/lattice_sums.rs`)", "`tests/hydrostatic.rs`"),
    ("(13)", "u* = ½[u_L + u_R + (p_L − p_R)/C_RL]", "`src/core/riemann.rs` `RiemannOptions::solve`", "`equal_states_give_the_state_itself`, `swapping_sides_keeps_p_star_and_mirrors_u_star`"),
    ("(14)", "p* = ½[p_L + p_R + C_RL(u_L − u_R)] (no limiter)", "`src/core/riemann.rs`, `Dissipation::Full`", "same; `tests/seed.rs` (seed scenes use it)"),
    ("(15)", "C_RL = (c_Rρ_R√ρ_R + c_Lρ_L√ρ_L)/(√ρ_R + √ρ_L)", "`src/core/riemann.rs`, `Impedance::Roe`", "`roe_impedance_is_the_seeds_eq_15` (values worked by hand), `tests/seed.rs`"),
];

/// The droplets of one snapshot run at one time.
pub(super) struct DropletRow {
    pub(super) file: String,
    pub(super) scheme: &'static str,
    /// The snapshot time asked for (the run's frame nearest it is within half a frame interval).
    pub(super) asked: f64,
    pub(super) droplets: super::droplets::Droplets,
}

/// The droplets of the fluid in the frame of run `dir` nearest `t`; None when the run stopped
/// before `t` (its nearest frame is more than half a frame interval away).
pub(super) fn droplets_at(dir: &Path, t: f64, dx: f64) -> Result<Option<super::droplets::Droplets>, String> {
    use crate::output::read::{frame_index, read_frame};
    let index = frame_index(dir)?;
    let Some((ft, path)) = index
        .iter()
        .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
    else {
        return Ok(None);
    };
    if (ft - t).abs() > 0.06 {
        return Ok(None);
    }
    let frame = read_frame(path)?;
    let fluid: Vec<[f32; 3]> = (0..frame.pos.len())
        .filter(|&i| frame.owner[i].is_none() && !frame.air[i])
        .map(|i| frame.pos[i])
        .collect();
    Ok(Some(super::droplets::count(&fluid, super::droplets::LINK_SPACINGS * dx)))
}

/// Which figure of the paper a seed scene's snapshots answer.
fn paper_figure(file: &str) -> &'static str {
    if file.contains("3d") {
        "the paper's Fig. 4 (the 3D flow process: the water goes round the block, curling and splashing)"
    } else {
        "the paper's Fig. 2 (the 2D flow process, where it reports \"clear droplet splashing and an even pressure distribution\")"
    }
}

pub(super) fn report_markdown(
    root: &Path,
    rows: &[ClaimRow],
    snapshots: &[(String, Vec<(String, f64, String, String)>)],
    drops: &[DropletRow],
    quick: bool,
    seconds: f64,
) -> Result<String, String> {
    use std::fmt::Write as _;
    let mut s = String::new();
    let command = if quick {
        "cargo run --release -- seed --quick --out DIR"
    } else {
        "cargo run --release -- seed --out docs"
    };
    let _ = write!(
        s,
        "# The seed paper, reproduced\n\nGenerated by `{command}` ({:.0} min). Do not edit by hand: rerun the command.\n\n**Machine:** {}.\n\n",
        seconds / 60.0,
        super::accuracy::machine()
    );
    s.push_str("Li H., Huo Y., Sun Z., Zhang Y., Yu Y., Feng Y., Zhao G. (2024). 基于黎曼求解器的 SPH 算法及其应用 (An SPH algorithm based on a Riemann solver and its application). *智能计算机与应用* 14(8): 98–101. DOI 10.20169/j.issn.2095-2163.240816.\n\n");
    s.push_str("The paper's scheme is the default of both seed scenes: `riemann: (impedance: Roe, dissipation: Full, wall_pressure: Extrapolated, pressure_jump: Total)` with `KernelCorrection` and the cubic spline. What the paper does not print, and Sluice therefore chose, is said in the scenes: h = 1.3 dx, c0 = 10√(2gH), a linear weakly compressible EOS for water, dummy-particle walls whose Riemann state mirrors the fluid's (pressure extrapolated hydrostatically), and no density reinitialisation (the paper prints none and its scheme is stable without it).\n\n## Equations, code and tests\n\n| eq. | what | where | checked by |\n|---|---|---|---|\n");
    for (eq, what, code, test) in EQUATIONS {
        let _ = writeln!(s, "| {eq} | {what} | {code} | {test} |");
    }
    s.push_str("\n## The cases\n\n");
    for file in ["dam_break_obstacle_2d.ron", "dam_break_obstacle_3d.ron"] {
        let scene = load_scene(&root.join("scenes").join(file), &[]).map_err(|e| e.to_string())?;
        let text = std::fs::read_to_string(root.join("scenes").join(file)).map_err(|e| e.to_string())?;
        let comment: Vec<&str> = text
            .lines()
            .take_while(|l| l.starts_with("//"))
            .map(|l| l.trim_start_matches("//").trim())
            .collect();
        let tank = scene.tank.as_ref().map(|t| format!("{:?} .. {:?} m", t.min, t.max)).unwrap_or_default();
        let block = &scene.fluid_blocks[0];
        let _ = write!(
            s,
            "### `scenes/{file}`: {}\n\n{}\n\n| | |\n|---|---|\n| tank interior | {tank} |\n| water column | {:?} .. {:?} m |\n| obstacle | {:?} |\n| shipped spacing | {} m (the paper: 0.002 m) |\n\n",
            scene.name,
            comment.join(" "),
            block.min,
            block.max,
            scene.obstacles.iter().map(|o| &o.shape).collect::<Vec<_>>(),
            scene.particle_spacing
        );
    }
    s.push_str("## Snapshots\n\nThe paper's scheme beside classic WCSPH (α = 0.02) at the same times, from the same run directories as the claim table; colour ranges fixed at 0..ρgH for pressure and 0..√(2gH) for speed (`sluice render`), and every snapshot of a case drawn at one zoom, the whole tank. 3D: a camera view (tank walls left out) and the mid-span slice. Times are given as t and as T = t√(g/H) (H = 0.4 m), the unit of the claim table. The paper prints its figures without times or colour scales, so these answer them in kind, not frame by frame.\n\n");
    let t_scale = (G / H).sqrt();
    for (file, shots) in snapshots {
        let _ = writeln!(s, "### {file}: {}\n", paper_figure(file));
        let mut keys: Vec<(String, String, String)> = vec![];
        for (_, t, field, view) in shots {
            let v = view.split('|').next().unwrap_or("").to_string();
            let k = (format!("{t:.3}"), field.clone(), v);
            if !keys.contains(&k) {
                keys.push(k);
            }
        }
        // Where the classic run has no frame, say why: its guard stopped it (the claim table's
        // status at the snapshot spacing).
        let snap_dim = if file.contains("3d") { 3 } else { 2 };
        // The snapshot runs are the finest spacing of each case.
        let snap_hdx = rows
            .iter()
            .filter(|r| r.dim == snap_dim && r.scheme == "paper")
            .map(|r| r.h_over_dx)
            .reduce(f64::max);
        let classic_stop = rows
            .iter()
            .find(|r| r.scheme == "classic_0.02" && r.dim == snap_dim && Some(r.h_over_dx) == snap_hdx && r.status != "finished")
            .map(|r| format!("— (stopped by its guard at t = {:.3} s, T = {:.2}: {})", r.end_time_s, r.end_time_s * t_scale, guard_gist(&r.status)));
        s.push_str("| t [s] (T) | field | view | paper's scheme | paper's, reconstructed states | classic WCSPH, α = 0.02 |\n|---|---|---|---|---|---|\n");
        for (t, field, view) in keys {
            let find = |scheme: &str| {
                shots
                    .iter()
                    .find(|(k, tt, f, v)| k == scheme && format!("{tt:.3}") == t && f == &field && v.starts_with(&format!("{view}|")))
                    .map(|(_, _, _, v)| format!("![](seed/{})", v.split('|').nth(1).unwrap_or("")))
                    .unwrap_or_else(|| if scheme == "classic_0.02" { classic_stop.clone().unwrap_or_else(|| "—".into()) } else { "—".into() })
            };
            let tt: f64 = t.parse().unwrap_or(f64::NAN);
            let _ = writeln!(s, "| {t} ({:.2}) | {field} | {view} | {} | {} | {} |", tt * t_scale, find("paper"), find("muscl"), find("classic_0.02"));
        }
        s.push('\n');
        droplet_section(&mut s, file, drops, classic_stop.is_some());
    }
    s.push_str("## The claim, measured\n\n\"Smooth pressure and velocity distributions, and less of traditional SPH's pressure and velocity oscillation at boundaries\" (§3; nothing is quantified in the paper). Figures, each averaged over samples every ΔT = 0.05 (T = t√(g/H)) of the whole run: **p roughness** = RMS over fluid particles (free surface left out) of p_i minus the kernel-weighted mean of its fluid neighbours' pressure, / ρgH; **v roughness** the same for the velocity, / √(gH); **face noise** = RMS of the obstacle-face probe p/(ρgH) about its ΔT = 0.2 moving mean over 1.5 ≤ T ≤ T_end (the wall oscillation the paper speaks of). \"Traditional SPH\" is classic WCSPH with Monaghan's artificial viscosity at α = 0.02 and α = 0.1 and a density filter (summation once per advection step: without one, classic SPH ejects the particle in the tank's corner and the run stops at t = 0.03 s in 3D), no density diffusion; same walls, kernel, c0 and time step. Raw numbers: [seed/claim.csv](seed/claim.csv).\n\n| case | H/dx | scheme | particles | T_end | p roughness | v roughness | face noise | wall s | status |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        let label = VARIANTS.iter().find(|v| v.key == r.scheme).map(|v| v.label).unwrap_or("?");
        let _ = writeln!(
            s,
            "| {}D | {:.0} | {label} | {} | {:.2} | {:.4} | {:.4} | {:.4} | {:.0} | {} |",
            r.dim, r.h_over_dx, r.particles, r.end_time_s * t_scale, r.pressure_roughness, r.velocity_roughness, r.face_noise, r.wall_s, r.status
        );
    }
    s.push_str("\n### Reading (computed from the table)\n\nRatios of the paper's scheme to each classic run at the same case and resolution (below 1: the paper's scheme is smoother; the bar for \"clearly smoother\" is 0.6).\n\n| case | H/dx | vs | p roughness | v roughness | face noise |\n|---|---|---|---|---|---|\n");
    let mut verdicts = vec![];
    for r in rows.iter().filter(|r| r.scheme == "paper") {
        for other in ["classic_0.02", "classic_0.1", "limiter", "muscl"] {
            if let Some(o) = rows.iter().find(|o| o.scheme == other && o.dim == r.dim && o.h_over_dx == r.h_over_dx) {
                let ratio = |a: f64, b: f64| a / b;
                let (p, v, f) = (
                    ratio(r.pressure_roughness, o.pressure_roughness),
                    ratio(r.velocity_roughness, o.velocity_roughness),
                    ratio(r.face_noise, o.face_noise),
                );
                let _ = writeln!(s, "| {}D | {:.0} | {other} | {p:.2} | {v:.2} | {f:.2} |", r.dim, r.h_over_dx);
                if other.starts_with("classic") {
                    let stopped = (o.status != "finished").then(|| o.end_time_s * (G / H).sqrt());
                    verdicts.push((r.dim, r.h_over_dx, other, p, v, f, stopped));
                }
            }
        }
    }
    s.push('\n');
    for (dim, hdx, other, p, v, f, stopped) in verdicts {
        let word = |x: f64| if x < 0.6 { "clearly smoother" } else if x < 1.0 { "smoother, but not by the 0.6 bar" } else { "NOT smoother" };
        let _ = writeln!(
            s,
            "- {dim}D, H/dx = {hdx:.0}, against {other}: pressure {} ({p:.2}), velocity {} ({v:.2}), obstacle face {} ({f:.2}){}.",
            word(p),
            word(v),
            word(f),
            stopped
                .map(|t| format!("; {other} was stopped by its guard at T = {t:.2}, so it is compared over its shorter run"))
                .unwrap_or_default()
        );
    }
    s.push('\n');
    s.push_str(COST);
    Ok(s)
}

/// The first clause of a guard message: where and what (the full message is in the table).
fn guard_gist(status: &str) -> String {
    let density = status
        .split("has density ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|d| d.parse::<f64>().ok());
    match density {
        Some(d) => format!("a particle's density reached {:.2} ρ0, past the guard's 30 %", d / RHO0),
        None => status.chars().take(80).collect(),
    }
}

/// The droplets table of one case and a sentence that says what it shows.
fn droplet_section(s: &mut String, file: &str, drops: &[DropletRow], classic_stopped: bool) {
    use std::fmt::Write as _;
    let t_scale = (G / H).sqrt();
    let of = |scheme: &str| -> Vec<&DropletRow> { drops.iter().filter(|d| d.file == file && d.scheme == scheme).collect() };
    let (paper, muscl, classic) = (of("paper"), of("muscl"), of("classic_0.02"));
    // The rows are the times asked for, whichever schemes ran (a `--schemes` run may lack some).
    let mut times: Vec<f64> = [&paper, &muscl, &classic].iter().flat_map(|v| v.iter().map(|d| d.asked)).collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    if times.is_empty() {
        return;
    }
    let _ = write!(
        s,
        "**Droplets.** Clusters of fluid particles apart from the main body of water (particles within {} dx of each other are one cluster; the largest is the body): all of them, those of at least {} particles in brackets, and the particles they hold.\n\n| t [s] (T) | paper's scheme | paper's, reconstructed states | classic WCSPH, α = 0.02 |\n|---|---|---|---|\n",
        super::droplets::LINK_SPACINGS,
        super::droplets::SIZEABLE
    );
    let cell = |rows: &[&DropletRow], t: f64, stopped: bool| match rows.iter().find(|d| d.asked == t) {
        Some(d) => format!("{} ({}), {} particles", d.droplets.clusters, d.droplets.sizeable, d.droplets.particles),
        None if stopped => "— (stopped)".into(),
        None => "—".into(),
    };
    for &t in &times {
        let _ = writeln!(
            s,
            "| {t:.3} ({:.2}) | {} | {} | {} |",
            t * t_scale,
            cell(&paper, t, false),
            cell(&muscl, t, false),
            cell(&classic, t, classic_stopped)
        );
    }
    if paper.is_empty() {
        s.push('\n');
        return;
    }
    // In words: where both ran, which sheds more; and the paper's own count at its times.
    let both: Vec<(&DropletRow, &DropletRow)> = paper
        .iter()
        .filter_map(|p| classic.iter().find(|c| c.asked == p.asked).map(|c| (*p, *c)))
        .collect();
    let paper_max = paper.iter().map(|d| d.droplets.sizeable).max().unwrap_or(0);
    let _ = write!(
        s,
        "\nThe paper's scheme shows {} of {} or more particles at these times",
        match paper_max {
            0 => "no droplet".to_owned(),
            1 => "at most one droplet".to_owned(),
            n => format!("at most {n} droplets"),
        },
        super::droplets::SIZEABLE
    );
    if both.is_empty() {
        let _ = writeln!(s, "; classic SPH has no frame at them.\n");
        return;
    }
    let more = both.iter().filter(|(p, c)| c.droplets.clusters > p.droplets.clusters).count();
    let _ = writeln!(
        s,
        "; where both ran ({}), classic SPH sheds more detached clusters at {more} of {} times ({}).\n",
        both.iter().map(|(p, _)| format!("T = {:.2}", p.asked * t_scale)).collect::<Vec<_>>().join(", "),
        both.len(),
        both.iter()
            .map(|(p, c)| format!("{} against {}", p.droplets.clusters, c.droplets.clusters))
            .collect::<Vec<_>>()
            .join("; ")
    );
}

/// A reading the numbers above cannot give by themselves (measured elsewhere, cited).
const COST: &str = "What the smoothness costs: the paper's full dissipation (Z̃ = C_RL on every pair, approaching or separating) acts like a strong artificial viscosity. Smooth here partly means damped: on Martin & Moyce's column at a/dx = 20 its surge front lags the table by 13.8 % at T = 1.98 where the limiter leads by 10.8 % (`tests/scheme_options.rs`, measured with the hydrostatic start kept), and the limiter's pressure is 2.6–3.6× rougher than the paper's yet 5–9× smoother than classic SPH's. The guard stops classic α = 0.02 at H/dx = 100 and 200, and α = 0.1 at H/dx = 200, at the far wall and just behind the obstacle during the impacts (density 1.31 ρ0); both Riemann schemes run every case to its end.\n";
