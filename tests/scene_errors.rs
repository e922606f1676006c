//! Contract: bad scene input is refused with a clear message and nothing is written. A RON syntax
//! error names the file, line and column; a bad value names the field path and why.

use sluice::scene::{SceneError, parse_scene};
use std::path::Path;

const GOOD: &str = r#"SceneSpec(
    dimension: 2,
    particle_spacing: 0.02,
    fluid: (density: 1000.0, viscosity: 0.001),
    gravity: [0.0, -9.81],
    effects: [Gravity, Viscosity],
    tank: Some((min: [0.0, 0.0], max: [1.0, 1.0])),
    fluid_blocks: [(min: [0.0, 0.0], max: [0.4, 0.4])],
    obstacles: [(name: "rock", shape: Box(min: [0.6, 0.0], max: [0.7, 0.1]))],
    probes: [Pressure(name: "p", at: [1.0, 0.05])],
    end_time: 0.1,
)"#;

fn invalid(text: &str, overrides: &[&str]) -> (String, String) {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match parse_scene(text, Path::new("case.ron"), &o) {
        Err(SceneError::Invalid { field, reason, .. }) => (field, reason),
        Err(other) => panic!("expected a field error, got: {other}"),
        Ok(_) => panic!("accepted a bad scene ({overrides:?})"),
    }
}

#[test]
fn the_reference_scene_is_valid() {
    parse_scene(GOOD, Path::new("case.ron"), &[]).unwrap();
}

#[test]
fn syntax_errors_name_file_line_and_column() {
    let broken = GOOD.replace("density: 1000.0,", "density: 1000.0,,");
    match parse_scene(&broken, Path::new("scenes/case.ron"), &[]) {
        Err(e @ SceneError::Syntax { line, col, .. }) => {
            assert_eq!(line, 4, "{e}");
            assert!(col > 10, "{e}");
            assert!(e.to_string().starts_with("scenes/case.ron:4:"), "{e}");
        }
        other => panic!("expected a syntax error, got {other:?}"),
    }
    // A wrong type and an unknown field are also located.
    for bad in [
        GOOD.replace("dimension: 2", "dimension: \"two\""),
        GOOD.replace("end_time: 0.1", "end_time: 0.1, colour: 3"),
    ] {
        let e = parse_scene(&bad, Path::new("case.ron"), &[]).unwrap_err();
        assert!(matches!(e, SceneError::Syntax { .. }), "{e}");
        assert!(e.to_string().starts_with("case.ron:"), "{e}");
    }
    // A truncated file.
    let e = parse_scene(&GOOD[..GOOD.len() / 2], Path::new("case.ron"), &[]).unwrap_err();
    assert!(matches!(e, SceneError::Syntax { .. }), "{e}");
}

#[test]
fn bad_values_name_the_field_and_the_reason() {
    let cases: &[(&[&str], &str, &str)] = &[
        (&["fluid.density=-1"], "fluid.density", "positive"),
        (&["fluid.density=0"], "fluid.density", "positive"),
        (&["particle_spacing=0"], "particle_spacing", "positive"),
        (&["particle_spacing=-0.01"], "particle_spacing", "positive"),
        (&["dimension=4"], "dimension", "1, 2 or 3"),
        (
            &["fluid_blocks.0.max=[1.5, 0.4]"],
            "fluid_blocks[0]",
            "outside the tank",
        ),
        (
            &["fluid_blocks.0.min=[0.66, 0.01]", "fluid_blocks.0.max=[0.7, 0.05]"],
            "fluid_blocks[0]",
            "lies inside obstacle",
        ),
        (
            &["fluid_blocks.0.max=[0.005, 0.4]"],
            "fluid_blocks[0]",
            "no particle",
        ),
        (
            &["fluid.viscosity=0"],
            "fluid.viscosity",
            "Viscosity effect needs",
        ),
        (&["gravity=[0, 0]"], "gravity", "non-zero"),
        (&["gravity=[0, -9.81, 0]"], "gravity", "2 components"),
        (
            &["effects=[\"EnergyEquation\"]", "fluid.sound_speed=20"],
            "effects",
            "IdealGas",
        ),
        (
            &["fluid.eos={\"IdealGas\":{\"gamma\":1.4}}"],
            "effects",
            "EnergyEquation",
        ),
        (
            &["obstacles.0.motion={\"Velocity\":[1,0]}"],
            "effects",
            "ObstacleMotion",
        ),
        (
            &[
                r#"effects=["Gravity","Air"]"#,
                "tank=null",
                r#"periodic={"min":[0,0],"max":[1,1]}"#,
            ],
            "effects",
            "needs a tank",
        ),
        (
            &[r#"effects=["Gravity","Air"]"#, "fluid.air.density=1000"],
            "fluid.air.density",
            "lighter than the fluid",
        ),
        (
            &[r#"effects=["Gravity","Air","DensityReinitialisation"]"#],
            "effects",
            "one phase",
        ),
        (
            &[
                r#"effects=["Gravity","Air"]"#,
                r#"scheme={"Classic":{"alpha":0.02}}"#,
            ],
            "scheme",
            "Riemann",
        ),
        (
            &[
                r#"scheme={"Classic":{"alpha":0.02}}"#,
                r#"riemann.reconstruction={"Linear":{"limiter":"VanLeer"}}"#,
            ],
            "riemann.reconstruction",
            "Classic",
        ),
        (&["end_time=0"], "end_time", "positive"),
        (&["cfl.acoustic=1.5"], "cfl", "above 1"),
        (&["smoothing_ratio=10"], "smoothing_ratio", "outside"),
        (
            &["obstacles.0.shape={\"Box\":{\"min\":[2,0],\"max\":[3,0.1]}}"],
            "obstacles[0].shape",
            "outside the tank",
        ),
        (
            &["probes.0.Pressure.at=[1.0]"],
            "probes[0].at",
            "2 components",
        ),
        (
            &["particle_spacing=0.00001"],
            "particle_spacing",
            "exceeds the limit",
        ),
        (&["fluid_blocks=[]"], "fluid_blocks", "at least one"),
        (
            &[r#"periodic={"min":[0,0],"max":[1,1]}"#],
            "periodic",
            "no tank walls",
        ),
        (
            &["tank=null", r#"periodic={"min":[0,0],"max":[0.1,1]}"#],
            "periodic",
            "shorter than 3 kernel supports",
        ),
        (
            &["tank=null", r#"periodic={"min":[0,0],"max":[0.3,1]}"#],
            "fluid_blocks[0]",
            "outside the periodic box",
        ),
        (
            &[r#"fluid_blocks.0.flow={"TaylorGreen":{"amplitude":1.0,"wavelength":0.0}}"#],
            "fluid_blocks[0].flow.wavelength",
            "positive",
        ),
    ];
    assert!(cases.len() >= 10);
    // (`periodic` cases: a periodic box excludes a tank, needs 3 supports per axis, holds the fluid.)
    for (overrides, field, why) in cases {
        let (f, reason) = invalid(GOOD, overrides);
        assert_eq!(&f, field, "{overrides:?}: {reason}");
        assert!(
            reason.contains(why),
            "{overrides:?}: reason `{reason}` should mention `{why}`"
        );
    }
}

#[test]
fn overrides_reject_unknown_paths_with_the_valid_names() {
    let e = parse_scene(GOOD, Path::new("case.ron"), &["fluid.densty=3".into()]).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, SceneError::Override { .. }));
    assert!(msg.contains("densty") && msg.contains("density"), "{msg}");
}

#[test]
fn the_cli_writes_nothing_for_a_bad_scene() {
    let dir = std::env::temp_dir().join(format!("sluice-bad-{}", std::process::id()));
    let scene = dir.with_extension("ron");
    std::fs::write(&scene, GOOD.replace("density: 1000.0", "density: -5.0")).unwrap();
    let out = dir.join("out");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_sluice"))
        .args([
            "run",
            scene.to_str().unwrap(),
            "--headless",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("fluid.density") && stderr.contains(scene.to_str().unwrap()),
        "{stderr}"
    );
    assert!(
        !out.exists(),
        "an output directory was created for a bad scene"
    );
    let _ = std::fs::remove_file(&scene);
}

/// Non-finite numbers, absurd steps and unknown names written into the file itself (RON reads
/// `NaN` and `inf`): each is refused naming the field, or the line and column.
#[test]
fn hostile_values_in_the_file_are_refused() {
    let cases: &[(&str, &str, &str)] = &[
        ("end_time: 0.1", "end_time: NaN", "end_time"),
        (
            "particle_spacing: 0.02",
            "particle_spacing: inf",
            "particle_spacing",
        ),
        ("density: 1000.0", "density: NaN", "fluid.density"),
        ("viscosity: 0.001", "viscosity: -inf", "fluid.viscosity"),
        ("gravity: [0.0, -9.81]", "gravity: [0.0, NaN]", "gravity"),
        ("at: [1.0, 0.05]", "at: [1.0, inf]", "probes[0].at"),
        (
            "end_time: 0.1",
            "end_time: 0.1, cfl: (advection: 0.0)",
            "cfl",
        ),
        (
            "end_time: 0.1",
            "end_time: 0.1, cfl: (acoustic: 1e-30)",
            "cfl",
        ),
        (
            "max: [0.4, 0.4])]",
            "max: [0.4, 0.4], jitter: Some(0.9))]",
            "fluid_blocks[0].jitter",
        ),
        (
            "effects: [Gravity, Viscosity]",
            "effects: [Gravity, Magic]",
            "case.ron:6:",
        ),
        ("max: [0.7, 0.1]", "max: [0.5, 0.1]", "obstacles[0].shape"),
        (
            "particle_spacing: 0.02",
            "particle_spacing: 1e-9",
            "particle_spacing",
        ),
    ];
    for (from, to, expect) in cases {
        assert!(GOOD.contains(from), "{from}");
        let text = GOOD.replacen(from, to, 1);
        let e = parse_scene(&text, Path::new("case.ron"), &[])
            .expect_err(&format!("accepted `{to}`"))
            .to_string();
        assert!(e.contains(expect), "`{to}`: `{e}` should name `{expect}`");
    }
}
