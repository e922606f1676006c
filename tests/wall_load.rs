//! Contract: a `WallLoad` probe reads the pressure force the wall exerts on the water, per unit
//! face area — the load a transducer flush with the wall measures.
//!
//! Still water proves it by momentum balance, not by the interpolated pressure: the water at
//! rest (its speed is below 1 % of √(gH), tests/hydrostatic.rs) has no net force on it, so the
//! floor under a column well away from the side walls carries the column's weight, ρ0·g·H per
//! unit area (the column's sides see equal and opposite pressures by the tank's symmetry and
//! the lattice's), and a side wall at depth d holds back ρ0·g·d if the wall's mirrored state is
//! hydrostatic (it is, by construction: `wall_pressure: Extrapolated`). The bound is issue 13's
//! still-water bound, 1 %, for a face of one particle spacing and for one of many (2D and 3D).
//! A split run reads the same bits on 2 and 3 ranks: tests/ranks.rs adds wall loads to its
//! 2D obstacle case. A face turned into the wall reads NaN.
//!
//! Broken once each (2026-12-21): the face's weight divided by the face area alone, not by the
//! column's cross-section as well → every load −99 % (2D) / −99.96 % (3D); the column taken as
//! wide as the face in the overlap → the wide faces +860 % to +2400 %, the one-spacing faces
//! unchanged (they are one column either way).

mod common;
use sluice::core::wall_force::LoadPart;
use sluice::scene::{ProbeSpec, SceneSpec};

fn load(name: &str, at: Vec<f64>, normal: Vec<f64>, size: Option<f64>) -> ProbeSpec {
    ProbeSpec::WallLoad {
        name: name.into(),
        at,
        normal,
        size,
        part: Default::default(),
        reference: None,
    }
}

/// Runs `scene` to `t` and returns each named probe's last sample beside its expected load.
fn last_loads(
    mut scene: SceneSpec,
    t: f64,
    probes: Vec<(ProbeSpec, f64)>,
) -> Vec<(String, f64, f64)> {
    let expected: Vec<(String, f64)> = probes
        .iter()
        .map(|(p, e)| (p.name().to_owned(), *e))
        .collect();
    scene.probes.extend(probes.into_iter().map(|(p, _)| p));
    let mut app = common::run(scene, Some(t), |_| {});
    expected
        .into_iter()
        .map(|(name, e)| {
            let last = common::probe_rows(&mut app, &name).last().unwrap()[0];
            (name, last, e)
        })
        .collect()
}

fn assert_within_1_percent(loads: &[(String, f64, f64)]) {
    let mut failed = vec![];
    for (name, got, exact) in loads {
        let e = (got - exact) / exact;
        println!(
            "{name}: {got:.1} Pa against {exact:.1} Pa ({:+.3} %)",
            100.0 * e
        );
        if e.abs() >= 0.01 {
            failed.push(format!("{name} {:+.3} %", 100.0 * e));
        }
    }
    assert!(
        failed.is_empty(),
        "wall loads off by 1 % or more: {failed:?}"
    );
}

/// Faces as (name, sensor centre, normal, side, expected load), made probes with expectations.
type Face<'a> = (&'a str, &'a [f64], &'a [f64], Option<f64>, f64);

fn faces(rows: &[Face]) -> Vec<(ProbeSpec, f64)> {
    rows.iter()
        .map(|&(n, at, normal, size, e)| (load(n, at.to_vec(), normal.to_vec(), size), e))
        .collect()
}

#[test]
fn a_still_tank_2d_carries_its_water_on_the_floor_and_holds_it_at_the_sides() {
    let g = 1000.0 * 9.81;
    let probes = faces(&[
        ("floor_wide", &[0.5, 0.0], &[0.0, 1.0], Some(0.2), g * 0.5),
        ("floor_column", &[0.5, 0.0], &[0.0, 1.0], None, g * 0.5),
        ("side_mid_depth", &[0.0, 0.25], &[1.0, 0.0], None, g * 0.25),
        ("side_wide", &[1.0, 0.25], &[-1.0, 0.0], Some(0.1), g * 0.25),
    ]);
    let loads = last_loads(common::scene("hydrostatic_2d.ron", &[]), 1.0, probes);
    assert_within_1_percent(&loads);
}

/// An obstacle's lattice is stretched to fit its bounds (`lattice_step`): a box on the floor
/// 15.45 dx wide is 15 columns 1.03 dx apart. Its top face carries the water above it,
/// ρ0 g (H − 0.1 m), within the same 1 % — centred on a column, between two, and over several
/// (each face at least 5 dx from the box's edges, so the flat-wall lattice sum holds there).
/// Measured −0.5 % on all three. Broken once (2026-12-21): the columns taken dx wide, as the
/// probe did before → the face centred on a column +2.47 % (fails: it reads that column's
/// 1.03 dx of load as dx's), between two −0.61 %, the wide one +0.01 % (there a dx-wide
/// column's missing width and the gaps beside it cancel, as they nearly do at SPHERIC's P1).
#[test]
fn a_stretched_box_top_carries_the_water_above_it() {
    let mut scene = common::scene("hydrostatic_2d.ron", &[]);
    scene.obstacles.push(
        ron::from_str(r#"(name: "box", shape: Box(min: [0.4, 0.0], max: [0.5545, 0.1]))"#).unwrap(),
    );
    // Water around and over the box, each block on its own lattice from its corner.
    scene.fluid_blocks = [
        "(min: [0.0, 0.0], max: [0.4, 0.5])",
        "(min: [0.56, 0.0], max: [1.0, 0.5])",
        "(min: [0.4, 0.1], max: [0.56, 0.5])",
    ]
    .iter()
    .map(|b| ron::from_str(b).unwrap())
    .collect();
    let (step, load) = (0.1545 / 15.0, 1000.0 * 9.81 * 0.4);
    let column = 0.4 + 7.5 * step;
    let probes = faces(&[
        ("box_column", &[column, 0.1], &[0.0, 1.0], None, load),
        (
            "box_between",
            &[column + 0.5 * step, 0.1],
            &[0.0, 1.0],
            None,
            load,
        ),
        ("box_wide", &[column, 0.1], &[0.0, 1.0], Some(0.05), load),
    ]);
    let loads = last_loads(scene, 1.0, probes);
    assert_within_1_percent(&loads);
}

/// The load's parts: on a resting lattice the wall's kernel moment (`LoadPart::Moment`, unit
/// pressure on every wall pair) is 1 within 1 % — the lattice-normalised gradient makes a
/// uniform pressure's pair force exactly p per unit area. The load from the particles' own
/// pressures (`OwnPressure`) misses the half pair-distance of head the interface pressure p*
/// adds below each particle: ρ0 g (H − dx/2) is expected, within 0.5 % (half that offset, so the
/// check tells the two parts apart). (First written as "within 1 % of ρ0 g H", with the offset
/// miscounted as 0.1 %; it is dx/2H = 1 %, and the run read −0.97 %: the expectation was
/// corrected from the arithmetic, not widened.)
#[test]
fn a_still_floor_s_kernel_moment_is_one_and_its_own_pressure_load_the_weight() {
    let mut scene = common::scene("hydrostatic_2d.ron", &[]);
    for (name, part) in [("moment", LoadPart::Moment), ("own", LoadPart::OwnPressure)] {
        scene.probes.push(ProbeSpec::WallLoad {
            name: name.into(),
            at: vec![0.5, 0.0],
            normal: vec![0.0, 1.0],
            size: Some(0.2),
            part,
            reference: None,
        });
    }
    let mut app = common::run(scene, Some(1.0), |_| {});
    let mut last = |name: &str| common::probe_rows(&mut app, name).last().unwrap()[0];
    let (moment, own) = (last("moment"), last("own"));
    let expected = 1000.0 * 9.81 * (0.5 - 0.5 * 0.01);
    println!("kernel moment {moment:.4}, own-pressure load {own:.1} Pa against {expected:.1} Pa");
    assert!((moment - 1.0).abs() < 0.01, "moment {moment}");
    assert!(
        ((own - expected) / expected).abs() < 0.005,
        "own-pressure load {own}"
    );
}

/// A face whose normal points into the wall has no wall behind it: the probe says NaN rather
/// than a dry sensor's 0, so the mistake shows in its CSV.
#[test]
fn a_face_turned_into_the_wall_reads_nan() {
    let mut scene = common::scene("hydrostatic_2d.ron", &[]);
    scene.probes.push(load(
        "floor_reversed",
        vec![0.5, 0.0],
        vec![0.0, -1.0],
        None,
    ));
    let mut app = common::run(scene, Some(0.02), |_| {});
    let rows = common::probe_rows(&mut app, "floor_reversed");
    assert!(rows.iter().all(|r| r[0].is_nan()), "{:?}", &rows[..3]);
}

#[test]
fn a_still_tank_3d_carries_its_water_on_the_floor() {
    let g = 1000.0 * 9.81;
    let probes = faces(&[
        (
            "floor_wide",
            &[0.2, 0.1, 0.0],
            &[0.0, 0.0, 1.0],
            Some(0.1),
            g * 0.3,
        ),
        (
            "floor_column",
            &[0.2, 0.1, 0.0],
            &[0.0, 0.0, 1.0],
            None,
            g * 0.3,
        ),
        (
            "side_mid_depth",
            &[0.0, 0.1, 0.15],
            &[1.0, 0.0, 0.0],
            None,
            g * 0.15,
        ),
    ]);
    let loads = last_loads(common::scene("hydrostatic_3d.ron", &[]), 1.0, probes);
    assert_within_1_percent(&loads);
}
