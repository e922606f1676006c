//! Semantic checks of a parsed scene: every bad value is refused with the field path and the reason.

use super::load::FieldError;
use super::spec::*;
use crate::core::eos::EquationOfState;
use crate::core::riemann::Dissipation;

/// Scenes above this many particles are refused before anything is allocated.
pub const MAX_PARTICLES: f64 = 50_000_000.0;
/// Rough bytes per particle of the core arrays plus its neighbour list (3D, ~75 neighbours).
pub const BYTES_PER_PARTICLE: f64 = 2_000.0;

type Check = Result<(), FieldError>;

fn positive(field: &str, v: f64) -> Check {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must be a positive number, got {v}"),
        ))
    }
}

fn finite_vec(field: &str, v: &[f64], len: usize) -> Check {
    if v.len() != len {
        return Err(FieldError::new(
            field,
            format!(
                "needs {len} components (the scene's dimension), got {}",
                v.len()
            ),
        ));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(FieldError::new(
            field,
            format!("components must be finite, got {x}"),
        ));
    }
    Ok(())
}

fn ordered_box(field: &str, min: &[f64], max: &[f64], dim: usize) -> Check {
    finite_vec(&format!("{field}.min"), min, dim)?;
    finite_vec(&format!("{field}.max"), max, dim)?;
    for k in 0..dim {
        if max[k] <= min[k] {
            return Err(FieldError::new(
                format!("{field}.max"),
                format!("component {k} ({}) must exceed min ({})", max[k], min[k]),
            ));
        }
    }
    Ok(())
}

/// Bounds of an obstacle shape (only called after its vectors were checked).
pub fn shape_bounds(shape: &ShapeSpec, dim: usize) -> (Vec<f64>, Vec<f64>) {
    match shape {
        ShapeSpec::Box { min, max } => (min.clone(), max.clone()),
        ShapeSpec::Sphere { center, radius } => (
            center.iter().map(|c| c - radius).collect(),
            center.iter().map(|c| c + radius).collect(),
        ),
        ShapeSpec::Polygon { vertices } => {
            let mut lo = vec![f64::MAX; dim];
            let mut hi = vec![f64::MIN; dim];
            for v in vertices {
                for k in 0..2 {
                    lo[k] = lo[k].min(v[k]);
                    hi[k] = hi[k].max(v[k]);
                }
            }
            (lo, hi)
        }
    }
}

/// Checks a scene; the first problem found is returned.
pub fn validate(s: &SceneSpec) -> Check {
    let d = s.dimension;
    if !(1..=3).contains(&d) {
        return Err(FieldError::new(
            "dimension",
            format!("must be 1, 2 or 3, got {d}"),
        ));
    }
    positive("particle_spacing", s.particle_spacing)?;
    positive("smoothing_ratio", s.smoothing_ratio)?;
    if !(0.9..=4.0).contains(&s.smoothing_ratio) {
        return Err(FieldError::new(
            "smoothing_ratio",
            format!(
                "h/dx = {} is outside 0.9..4 (1.3 is usual)",
                s.smoothing_ratio
            ),
        ));
    }
    positive("fluid.density", s.fluid.density)?;
    if !(s.fluid.viscosity.is_finite() && s.fluid.viscosity >= 0.0) {
        return Err(FieldError::new(
            "fluid.viscosity",
            format!("must be zero or positive, got {}", s.fluid.viscosity),
        ));
    }
    if let Some(c) = s.fluid.sound_speed {
        positive("fluid.sound_speed", c)?;
    }
    if let Some(u) = s.fluid.reference_velocity {
        positive("fluid.reference_velocity", u)?;
    }
    let has = |e: Effect| s.effects.contains(&e);
    let gas = matches!(s.fluid.eos, EquationOfState::IdealGas { .. });
    match s.fluid.eos {
        EquationOfState::Tait { gamma } if !(gamma >= 1.0 && gamma.is_finite()) => {
            return Err(FieldError::new(
                "fluid.eos.Tait.gamma",
                format!("must be at least 1, got {gamma}"),
            ));
        }
        EquationOfState::IdealGas { gamma } if !(gamma > 1.0 && gamma.is_finite()) => {
            return Err(FieldError::new(
                "fluid.eos.IdealGas.gamma",
                format!("must exceed 1, got {gamma}"),
            ));
        }
        _ => {}
    }
    if gas && !has(Effect::EnergyEquation) {
        return Err(FieldError::new(
            "effects",
            "the IdealGas equation of state needs the EnergyEquation effect",
        ));
    }
    if !gas && has(Effect::EnergyEquation) {
        return Err(FieldError::new(
            "effects",
            "EnergyEquation is only meaningful with fluid.eos: IdealGas(..)",
        ));
    }
    if !(s.fluid.conductivity >= 0.0 && s.fluid.conductivity.is_finite()) {
        return Err(FieldError::new(
            "fluid.conductivity",
            format!("must be zero or positive, got {}", s.fluid.conductivity),
        ));
    }
    if s.fluid.conductivity > 0.0 && !gas {
        return Err(FieldError::new(
            "fluid.conductivity",
            "artificial conductivity acts on a gas's internal energy: it needs fluid.eos: IdealGas(..)",
        ));
    }
    if has(Effect::AdaptiveSmoothingLength) {
        // The adaptive solve is itself a density summation, and the viscous and shifting
        // stages are written for one h (their pair terms are not yet symmetrised over h_i, h_j).
        for (other, why) in [
            (Effect::DensityReinitialisation, "the adaptive solve already sets the density by summation"),
            (Effect::Viscosity, "the viscous term is not yet formulated for a varying h"),
            (Effect::ParticleShifting, "shifting is not yet formulated for a varying h"),
        ] {
            if has(other) {
                return Err(FieldError::new(
                    "effects",
                    format!("AdaptiveSmoothingLength cannot be combined with {other:?}: {why}"),
                ));
            }
        }
    }
    if has(Effect::Viscosity) && s.fluid.viscosity <= 0.0 {
        return Err(FieldError::new(
            "fluid.viscosity",
            "the Viscosity effect needs a positive viscosity",
        ));
    }
    if has(Effect::Gravity) {
        finite_vec("gravity", &s.gravity, d)?;
        if s.gravity.iter().all(|g| *g == 0.0) {
            return Err(FieldError::new(
                "gravity",
                "the Gravity effect needs a non-zero gravity vector",
            ));
        }
    } else if !s.gravity.is_empty() {
        finite_vec("gravity", &s.gravity, d)?;
    }
    if !gas && !has(Effect::Gravity) && s.fluid.sound_speed.is_none() {
        return Err(FieldError::new(
            "fluid.sound_speed",
            "a liquid without Gravity needs an explicit sound speed",
        ));
    }
    if let Dissipation::LowDissipation { eta } = s.riemann.dissipation
        && !(eta.is_finite() && eta > 0.0)
    {
        {
            return Err(FieldError::new(
                "riemann.dissipation.LowDissipation.eta",
                format!("must be positive, got {eta}"),
            ));
        }
    }
    if let crate::core::riemann::PairScheme::Classic { alpha } = s.scheme
        && !(alpha.is_finite() && alpha >= 0.0)
    {
        return Err(FieldError::new(
            "scheme.Classic.alpha",
            format!("must be zero or positive, got {alpha}"),
        ));
    }
    positive("cfl.advection", s.cfl.advection)?;
    positive("cfl.acoustic", s.cfl.acoustic)?;
    positive("cfl.viscous", s.cfl.viscous)?;
    // A tiny CFL number is a run that never ends (1e-3 already means ~1000× the usual steps).
    for (k, v) in [
        ("cfl.advection", s.cfl.advection),
        ("cfl.acoustic", s.cfl.acoustic),
        ("cfl.viscous", s.cfl.viscous),
    ] {
        if v < 1e-3 {
            return Err(FieldError::new(
                k,
                format!(
                    "{v} is too small (at least 0.001; the usual values are 0.1-0.6): the run would take forever"
                ),
            ));
        }
    }
    if s.cfl.advection > 1.0 || s.cfl.acoustic > 1.0 || s.cfl.viscous > 1.0 {
        return Err(FieldError::new(
            "cfl",
            "Courant numbers above 1 are unstable for this scheme",
        ));
    }
    positive("end_time", s.end_time)?;
    if !(s.output.interval.is_finite() && s.output.interval >= 0.0) {
        return Err(FieldError::new(
            "output.interval",
            format!("must be zero or positive, got {}", s.output.interval),
        ));
    }
    if !(s.output.probe_interval.is_finite() && s.output.probe_interval >= 0.0) {
        return Err(FieldError::new(
            "output.probe_interval",
            format!("must be zero or positive, got {}", s.output.probe_interval),
        ));
    }
    if let Some(l) = s.wall_layers
        && (l == 0 || l > 10)
    {
        {
            return Err(FieldError::new(
                "wall_layers",
                format!("must be 1..10, got {l}"),
            ));
        }
    }
    let dx = s.particle_spacing;
    if let Some(t) = &s.tank {
        ordered_box("tank", &t.min, &t.max, d)?;
    }
    if let Some(p) = &s.periodic {
        ordered_box("periodic", &p.min, &p.max, d)?;
        if s.tank.is_some() {
            return Err(FieldError::new(
                "periodic",
                "a periodic domain has no tank walls: set `tank: None`",
            ));
        }
        if let Some(axes) = &p.axes
            && axes.len() != d
        {
            return Err(FieldError::new(
                "periodic.axes",
                format!("needs one flag per axis ({d}), got {}", axes.len()),
            ));
        }
        // The cell grid needs 3 cells of one kernel support across a periodic axis, or a cell
        // would neighbour itself through the seam.
        let support = 2.0 * s.smoothing_ratio * dx;
        for a in 0..d {
            let wraps = p.axes.as_ref().is_none_or(|x| x[a]);
            if wraps && p.max[a] - p.min[a] < 3.0 * support {
                return Err(FieldError::new(
                    "periodic",
                    format!(
                        "axis {a} is {:.4} m long, shorter than 3 kernel supports ({:.4} m)",
                        p.max[a] - p.min[a],
                        3.0 * support
                    ),
                ));
            }
        }
    }
    for (k, o) in s.obstacles.iter().enumerate() {
        let f = format!("obstacles[{k}]");
        match &o.shape {
            ShapeSpec::Box { min, max } => ordered_box(&format!("{f}.shape.Box"), min, max, d)?,
            ShapeSpec::Sphere { center, radius } => {
                finite_vec(&format!("{f}.shape.Sphere.center"), center, d)?;
                positive(&format!("{f}.shape.Sphere.radius"), *radius)?;
            }
            ShapeSpec::Polygon { vertices } => {
                if d != 2 {
                    return Err(FieldError::new(
                        format!("{f}.shape"),
                        "a Polygon is a 2D shape",
                    ));
                }
                if vertices.len() < 3 || vertices.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(FieldError::new(
                        format!("{f}.shape.Polygon.vertices"),
                        "needs at least 3 finite vertices",
                    ));
                }
            }
        }
        if let MotionSpec::Velocity(v) = &o.motion {
            finite_vec(&format!("{f}.motion"), v, d)?;
            if !has(Effect::ObstacleMotion) {
                return Err(FieldError::new(
                    "effects",
                    format!(
                        "obstacle {k} ('{}') moves: add the ObstacleMotion effect",
                        o.name
                    ),
                ));
            }
        }
        if let Some(t) = &s.tank {
            let (lo, hi) = shape_bounds(&o.shape, d);
            if (0..d).any(|a| hi[a] <= t.min[a] || lo[a] >= t.max[a]) {
                return Err(FieldError::new(
                    format!("{f}.shape"),
                    "the obstacle lies entirely outside the tank",
                ));
            }
        }
    }
    if s.fluid_blocks.is_empty() {
        return Err(FieldError::new(
            "fluid_blocks",
            "a scene needs at least one fluid block",
        ));
    }
    let mut estimate = 0.0;
    if let Some(t) = &s.tank {
        // Wall particles: the shell of `layers` spacings around the tank. Building them walks the
        // whole lattice box, so that box is bounded too.
        let layers = s
            .wall_layers
            .unwrap_or((2.0 * s.smoothing_ratio).ceil() as usize) as f64;
        let inner: f64 = (0..d)
            .map(|a| ((t.max[a] - t.min[a]) / dx).round())
            .product();
        let outer: f64 = (0..d)
            .map(|a| ((t.max[a] - t.min[a]) / dx).round() + 2.0 * layers)
            .product();
        estimate += outer - inner;
        if outer > 20.0 * MAX_PARTICLES {
            return Err(FieldError::new(
                "particle_spacing",
                format!(
                    "the tank spans about {outer:.3e} lattice points at this spacing, which exceeds the limit of {:.0e}; use a larger spacing",
                    20.0 * MAX_PARTICLES
                ),
            ));
        }
    }
    for (k, b) in s.fluid_blocks.iter().enumerate() {
        let f = format!("fluid_blocks[{k}]");
        ordered_box(&f, &b.min, &b.max, d)?;
        if let Some(v) = &b.velocity {
            finite_vec(&format!("{f}.velocity"), v, d)?;
        }
        if let Some(j) = b.jitter
            && !(j.is_finite() && (0.0..=0.4).contains(&j))
        {
            // Beyond 0.4 dx particles may swap places or start inside a wall.
            return Err(FieldError::new(
                format!("{f}.jitter"),
                format!("must be between 0 and 0.4 (a fraction of dx), got {j}"),
            ));
        }
        let mut count = 1.0;
        for a in 0..d {
            let n = ((b.max[a] - b.min[a]) / dx).round();
            if n < 1.0 {
                return Err(FieldError::new(
                    &f,
                    format!(
                        "is thinner than one particle spacing ({dx} m) along axis {a}: it would hold no particle"
                    ),
                ));
            }
            count *= n;
        }
        estimate += count;
        // Refuse before anything scans or allocates per particle.
        if estimate > MAX_PARTICLES {
            return Err(FieldError::new(
                "particle_spacing",
                format!(
                    "about {estimate:.3e} particles (~{:.1} GiB) exceeds the limit of {MAX_PARTICLES:.0e}; use a larger spacing",
                    estimate * BYTES_PER_PARTICLE / (1u64 << 30) as f64
                ),
            ));
        }
        if let Some(t) = &s.tank {
            let tol = 1e-6 * dx;
            if (0..d).any(|a| b.min[a] < t.min[a] - tol || b.max[a] > t.max[a] + tol) {
                return Err(FieldError::new(&f, "extends outside the tank"));
            }
        }
        if let Some(p) = &s.periodic {
            let tol = 1e-6 * dx;
            if (0..d).any(|a| b.min[a] < p.min[a] - tol || b.max[a] > p.max[a] + tol) {
                return Err(FieldError::new(&f, "extends outside the periodic box"));
            }
        }
        if let Some(InitialFlow::TaylorGreen {
            amplitude,
            wavelength,
            background_pressure,
        }) = b.flow
        {
            if d < 2 {
                return Err(FieldError::new(
                    format!("{f}.flow"),
                    "TaylorGreen is a 2D flow (the first two axes of a 2D or 3D scene)",
                ));
            }
            if !amplitude.is_finite() || !background_pressure.is_finite() {
                return Err(FieldError::new(
                    format!("{f}.flow"),
                    "amplitude and background_pressure must be finite",
                ));
            }
            positive(&format!("{f}.flow.wavelength"), wavelength)?;
            if gas {
                return Err(FieldError::new(
                    format!("{f}.flow"),
                    "an initial flow field is for liquids (its pressure is set through ρ0)",
                ));
            }
        }
        if gas {
            positive(&format!("{f}.density"), b.density.unwrap_or(f64::NAN)).map_err(|_| {
                FieldError::new(
                    format!("{f}.density"),
                    "a gas block needs a positive density",
                )
            })?;
            positive(&format!("{f}.pressure"), b.pressure.unwrap_or(f64::NAN)).map_err(|_| {
                FieldError::new(
                    format!("{f}.pressure"),
                    "a gas block needs a positive pressure",
                )
            })?;
        }
        for (o, obs) in s.obstacles.iter().enumerate() {
            let (lo, hi) = shape_bounds(&obs.shape, d);
            // Overlap of the block with the obstacle's bounds, shrunk by half a spacing so that fluid
            // touching a face (particles dx/2 from it) is allowed.
            let overlap =
                (0..d).all(|a| b.min[a] < hi[a] - 0.5 * dx && b.max[a] > lo[a] + 0.5 * dx);
            if overlap && block_hits_shape(b, &obs.shape, dx, d) {
                return Err(FieldError::new(
                    &f,
                    format!(
                        "overlaps obstacle {o} ('{}'); split the block around it",
                        obs.name
                    ),
                ));
            }
        }
    }
    let mut names = std::collections::HashSet::new();
    for (k, p) in s.probes.iter().enumerate() {
        let f = format!("probes[{k}]");
        if p.name().is_empty() || !names.insert(p.name().to_owned()) {
            return Err(FieldError::new(
                format!("{f}.name"),
                "probe names must be non-empty and unique",
            ));
        }
        if p.name().contains(['/', '\\']) {
            return Err(FieldError::new(
                format!("{f}.name"),
                "a probe name becomes a file name: no slashes",
            ));
        }
        match p {
            ProbeSpec::Pressure { at, .. } => finite_vec(&format!("{f}.at"), at, d)?,
            ProbeSpec::WaterHeight { at, .. } => {
                if d < 2 {
                    return Err(FieldError::new(
                        &f,
                        "a water-height gauge needs a vertical axis (2D or 3D)",
                    ));
                }
                finite_vec(&format!("{f}.at"), at, d - 1)?
            }
            ProbeSpec::SurgeFront { axis, .. } if *axis >= d => {
                return Err(FieldError::new(
                    format!("{f}.axis"),
                    format!("must be below the dimension {d}"),
                ));
            }
            _ => {}
        }
    }
    Ok(())
}

/// Whether any fluid lattice point of block `b` lies inside `shape` by more than a quarter spacing.
fn block_hits_shape(b: &FluidBlock, shape: &ShapeSpec, dx: f64, d: usize) -> bool {
    let n: Vec<usize> = (0..d)
        .map(|a| ((b.max[a] - b.min[a]) / dx).round() as usize)
        .collect();
    let total: usize = n.iter().product();
    (0..total).any(|code| {
        let mut c = code;
        let p: Vec<f64> = (0..d)
            .map(|a| {
                let k = c % n[a];
                c /= n[a];
                b.min[a] + (k as f64 + 0.5) * dx
            })
            .collect();
        shape_signed_distance(shape, &p) < 0.25 * dx
    })
}

/// Signed distance in f64 for validation (negative inside).
pub fn shape_signed_distance(shape: &ShapeSpec, p: &[f64]) -> f64 {
    match shape {
        ShapeSpec::Box { min, max } => {
            let (mut out, mut ins) = (0.0f64, f64::MIN);
            for a in 0..p.len() {
                let q = (p[a] - 0.5 * (min[a] + max[a])).abs() - 0.5 * (max[a] - min[a]);
                out += q.max(0.0).powi(2);
                ins = ins.max(q);
            }
            out.sqrt() + ins.min(0.0)
        }
        ShapeSpec::Sphere { center, radius } => {
            p.iter()
                .zip(center)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt()
                - radius
        }
        ShapeSpec::Polygon { vertices } => {
            let v: Vec<[f32; 2]> = vertices
                .iter()
                .map(|v| [v[0] as f32, v[1] as f32])
                .collect();
            crate::geometry::SolidShape::<2>::Polygon { vertices: v }
                .signed_distance(crate::core::vector::Vect([p[0] as f32, p[1] as f32]))
                as f64
        }
    }
}
