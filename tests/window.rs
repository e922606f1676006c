//! Contract: the window opens for real. Under Xvfb with Mesa's software Vulkan, `sluice run SCENE
//! --frames N --screenshot FILE` opens the window on a shipped scene, runs N frames, saves a
//! screenshot through bevy and exits 0; the pixels show particles (many saturated colour-map
//! pixels in the view) and the panel (light text pixels on the left), not a blank or one-colour
//! image; and the simulation advanced (its report counts advection steps). Without a display the
//! binary says so in one line, with the `--headless` command, instead of panicking.
#![cfg(feature = "gui")]

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_sluice")
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn have(cmd: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {cmd}")])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// RGB pixels of a PNG.
fn read_png(path: &Path) -> (usize, usize, Vec<[u8; 3]>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(path).expect("screenshot exists"),
    ));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("size")];
    let info = reader.next_frame(&mut buf).expect("PNG frame");
    let channels = info.color_type.samples();
    assert!(channels >= 3, "colour image, got {:?}", info.color_type);
    let px = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    (info.width as usize, info.height as usize, px)
}

#[test]
fn window_draws_particles_and_panel_under_xvfb() {
    if !have("xvfb-run") {
        // CI installs Xvfb (see .ci/run) and must not skip; elsewhere say how to get it.
        assert!(
            std::env::var_os("CI").is_none(),
            "xvfb-run is missing in CI: apt-get install -y xvfb mesa-vulkan-drivers"
        );
        eprintln!(
            "SKIPPED: xvfb-run not found (apt-get install -y xvfb mesa-vulkan-drivers to run the window test)"
        );
        return;
    }
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("window-test");
    std::fs::create_dir_all(&dir).unwrap();
    let shot = dir.join("screenshot.png");
    let _ = std::fs::remove_file(&shot);
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1400x860x24", bin(), "run"])
        .arg(root().join("scenes/dam_break_obstacle_2d.ron"))
        .args([
            "--set",
            "particle_spacing=0.004",
            "--frames",
            "120",
            "--screenshot",
        ])
        .arg(&shot)
        .current_dir(root())
        .output()
        .expect("xvfb-run starts");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    eprintln!(
        "--- stdout\n{stdout}\n--- stderr (tail)\n{}",
        tail(&stderr, 30)
    );
    eprintln!("screenshot saved at {}", shot.display());
    assert!(out.status.success(), "exit status {:?}", out.status);
    assert!(!stderr.contains("panicked"), "no panic");

    let steps: u64 = stdout
        .lines()
        .find_map(|l| {
            let l = l.strip_prefix("simulation: ")?;
            let before = l.split(" advection steps").next()?;
            before.rsplit(' ').next()?.parse().ok()
        })
        .expect("the report counts advection steps");
    assert!(steps > 0, "the simulation advanced");

    let (w, h, px) = read_png(&shot);
    assert!(w >= 800 && h >= 500, "window-sized screenshot: {w}x{h}");
    let distinct: std::collections::HashSet<[u8; 3]> = px.iter().copied().collect();
    assert!(
        distinct.len() > 100,
        "not a blank image: {} colours",
        distinct.len()
    );
    // The panel: egui's light text on the left 330 px.
    let panel_text = (0..h)
        .flat_map(|y| (0..330.min(w)).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let p = px[y * w + x];
            p.iter().map(|&c| c as u32).sum::<u32>() > 3 * 150
        })
        .count();
    assert!(
        panel_text > 1500,
        "panel text drawn: {panel_text} light pixels"
    );
    // The particles: saturated colour-map pixels right of the panel, above the plots.
    let particles = (0..h.saturating_sub(250))
        .flat_map(|y| (340.min(w)..w).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let p = px[y * w + x];
            let (mx, mn) = (p.iter().max().unwrap(), p.iter().min().unwrap());
            mx - mn > 60
        })
        .count();
    assert!(
        particles > 5000,
        "particles drawn: {particles} coloured pixels"
    );
}

fn tail(s: &str, n: usize) -> String {
    let lines: Vec<&str> = s.lines().collect();
    lines[lines.len().saturating_sub(n)..].join("\n")
}

#[test]
fn without_a_display_it_says_so_and_shows_the_headless_command() {
    let out = Command::new(bin())
        .args(["run", "scenes/dam_break_obstacle_2d.ron"])
        .current_dir(root())
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "one line: {stderr}");
    assert!(stderr.contains("no display"), "{stderr}");
    assert!(
        stderr.contains("sluice run scenes/dam_break_obstacle_2d.ron --headless"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"));
}
