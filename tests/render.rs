//! Contract: `sluice render RUN_DIR` draws a finished run's frames as PNG snapshots without a
//! window — from VTU runs (via particles.pvd) and CSV runs (via frames.csv), 2D as the x–y plane
//! and 3D as a camera view plus a mid-span slice — with the colour range asked for (the same
//! for every image of one call, written to render.json), a colour bar running from the colour
//! map's low end at its bottom to its high end at its top, and a picture that actually shows the
//! field: in the particle area at least as many distinct colours as the column has particle
//! layers (H/dx: at t = 0 each layer has its own hydrostatic pressure, 98 Pa apart at dx = 1 cm,
//! a step of 6 of the colour map's 255 levels over 0..4000 Pa, so each layer is distinguishable).

use sluice::draw::{colour_map, rgba8};
use std::path::{Path, PathBuf};
use std::process::Command;

fn sluice(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_sluice"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned()
        + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "sluice {args:?} failed:\n{text}");
    text
}

fn tmp(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("render-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn read_png(path: &Path) -> (usize, usize, Vec<[u8; 3]>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
    ));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("size")];
    let info = reader.next_frame(&mut buf).expect("PNG frame");
    let channels = info.color_type.samples();
    let px = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    (info.width as usize, info.height as usize, px)
}

/// A pixel box [x0, y0, x1, y1] that render.json gives for an image.
fn pixel_box(img: &serde_json::Value, key: &str) -> Vec<usize> {
    img[key]
        .as_array()
        .unwrap_or_else(|| panic!("{img}: no {key}"))
        .iter()
        .map(|v| v.as_u64().unwrap() as usize)
        .collect()
}

/// Runs the scene briefly, renders it with a fixed range and checks every image.
fn check(scene: &str, spacing: &str, format: &str, views: &[&str]) {
    let layers = (0.4 / spacing.parse::<f64>().unwrap()).round() as usize;
    let dir = tmp(&format!("{format}-{}", views.len()));
    let d = dir.to_str().unwrap();
    sluice(&[
        "run", scene, "--headless", "--quiet", "--force", "--until", "0.1", "--out", d,
        "--format", format, "--set", &format!("particle_spacing={spacing}"),
        "--set", "output.interval=0.05",
    ]);
    let out = dir.join("pictures");
    sluice(&[
        "render", d, "--field", "pressure", "--times", "0,0.1", "--range", "0,4000",
        "--out", out.to_str().unwrap(),
    ]);
    let index: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("render.json")).unwrap()).unwrap();
    assert_eq!(index["range"], serde_json::json!([0.0, 4000.0]));
    let images = index["images"].as_array().unwrap();
    assert_eq!(images.len(), 2 * views.len(), "{index}");
    for img in images {
        assert!(views.contains(&img["view"].as_str().unwrap()), "{img}");
        let (w, _, px) = read_png(&out.join(img["file"].as_str().unwrap()));
        let plot = pixel_box(img, "plot");
        // Colours of the particle area only (the colour bar alone has hundreds).
        let mut colours: Vec<[u8; 3]> = (plot[1]..plot[3])
            .flat_map(|y| (plot[0]..plot[2]).map(move |x| (x, y)))
            .map(|(x, y)| px[y * w + x])
            .collect();
        colours.sort();
        colours.dedup();
        assert!(
            colours.len() >= layers,
            "{img}: only {} colours for {layers} layers",
            colours.len()
        );
        let bar = pixel_box(img, "colour_bar");
        let at = |x: usize, y: usize| px[y * w + x];
        let mid = (bar[0] + bar[2]) / 2;
        let (top, bottom) = (rgba8(colour_map(1.0)), rgba8(colour_map(0.0)));
        assert_eq!(at(mid, bar[1])[..], top[..3], "{img}: bar top");
        assert_eq!(at(mid, bar[3] - 1)[..], bottom[..3], "{img}: bar bottom");
    }
}

#[test]
fn renders_2d_vtu_run() {
    check("scenes/dam_break_obstacle_2d.ron", "0.01", "vtu", &["plane"]);
}

#[test]
fn renders_2d_csv_run() {
    check("scenes/dam_break_obstacle_2d.ron", "0.01", "csv", &["plane"]);
}

#[test]
fn renders_3d_run_as_view_and_slice() {
    check("scenes/dam_break_obstacle_3d.ron", "0.02", "vtu", &["view", "slice"]);
}
