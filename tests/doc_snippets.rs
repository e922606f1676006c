//! Contract: what the docs show is what the program reads. Every fenced ```ron block in README.md
//! and docs/*.md parses and validates: a whole `SceneSpec(..)`, or a few of a scene's fields
//! (`riemann: (..),` as a user pastes them into a scene), put into a small valid 2D scene in
//! place of its own fields of those names. And every test file in `tests/` is listed in
//! docs/testing.md, so a new contract gets its line there; README.md, the front door, stays at
//! 200 lines or fewer (issue 38: it was 657), its generated results block included.
//! Broken once (2026-12-24): docs/scenes.md's `Polygon(vertices: [[x, y], ..])`, written out as
//! a block before the vertex lists were read, failed with "Expected opening `(`".

use sluice::scene::parse_scene;
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The fields of the scene a field snippet is put into (2D, valid as it stands).
const BASE: &[(&str, &str)] = &[
    ("dimension", "2"),
    ("particle_spacing", "0.02"),
    ("fluid", "(density: 1000.0, viscosity: 0.001)"),
    ("gravity", "[0.0, -9.81]"),
    ("effects", "[Gravity, Viscosity]"),
    ("tank", "Some((min: [0.0, 0.0], max: [1.0, 1.0]))"),
    ("fluid_blocks", "[(min: [0.0, 0.0], max: [0.4, 0.4])]"),
    ("end_time", "0.1"),
];

fn docs() -> Vec<PathBuf> {
    let mut files = vec![Path::new(ROOT).join("README.md")];
    for e in std::fs::read_dir(Path::new(ROOT).join("docs")).unwrap().flatten() {
        if e.path().extension().is_some_and(|x| x == "md") {
            files.push(e.path());
        }
    }
    files.sort();
    files
}

/// The ```ron blocks of a markdown text, with the line each starts on.
fn ron_blocks(text: &str) -> Vec<(usize, String)> {
    let mut out = vec![];
    let mut current: Option<(usize, String)> = None;
    for (k, line) in text.lines().enumerate() {
        let t = line.trim_start();
        match &mut current {
            None if t.starts_with("```ron") => current = Some((k + 2, String::new())),
            Some(_) if t.starts_with("```") => out.push(current.take().unwrap()),
            Some((_, body)) => {
                body.push_str(line);
                body.push('\n');
            }
            None => {}
        }
    }
    out
}

/// The names of the fields a fragment sets: identifiers followed by `:` outside any bracket
/// or string.
fn field_names(fragment: &str) -> Vec<String> {
    let (mut depth, mut quoted, mut word, mut names) = (0i32, false, String::new(), vec![]);
    for ch in fragment.chars() {
        match ch {
            '"' => quoted = !quoted,
            _ if quoted => {}
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            ':' if depth == 0 && !word.is_empty() => names.push(std::mem::take(&mut word)),
            c if depth == 0 && (c.is_alphanumeric() || c == '_') => word.push(c),
            _ if depth == 0 => word.clear(),
            _ => {}
        }
    }
    names
}

/// The scene a block stands for: itself, or its fields put into [`BASE`] in place of the
/// base's fields of the same names.
fn scene_text(block: &str) -> Result<String, String> {
    let code: String = block
        .lines()
        .map(|l| match l.find("//") {
            Some(k) => &l[..k],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n");
    if code.trim_start().starts_with("SceneSpec(") {
        return Ok(block.to_owned());
    }
    let names = field_names(&code);
    if names.is_empty() {
        return Err("neither a scene nor scene fields (`name: value,`)".into());
    }
    let mut body: Vec<String> = BASE
        .iter()
        .filter(|(k, _)| !names.iter().any(|n| n == k))
        .map(|(k, v)| format!("    {k}: {v},"))
        .collect();
    let own = code.trim().trim_end_matches(',');
    body.push(format!("    {own},"));
    Ok(format!("SceneSpec(\n{}\n)", body.join("\n")))
}

#[test]
fn every_ron_block_in_the_docs_parses() {
    let mut checked = 0;
    let mut failures = vec![];
    for file in docs() {
        let text = std::fs::read_to_string(&file).unwrap();
        for (line, block) in ron_blocks(&text) {
            let name = format!("{}:{line}", file.strip_prefix(ROOT).unwrap().display());
            match scene_text(&block).and_then(|s| parse_scene(&s, Path::new(&name), &[]).map_err(|e| e.to_string())) {
                Ok(_) => checked += 1,
                Err(e) => failures.push(format!("{name}: {e}")),
            }
        }
    }
    assert!(failures.is_empty(), "RON blocks that do not read:\n{}", failures.join("\n"));
    println!("{checked} RON blocks parse");
    assert!(checked >= 10, "only {checked} RON blocks found");
}

#[test]
fn every_test_file_is_listed_in_testing_md() {
    let page = std::fs::read_to_string(Path::new(ROOT).join("docs/testing.md")).unwrap();
    for e in std::fs::read_dir(Path::new(ROOT).join("tests")).unwrap().flatten() {
        let p = e.path();
        if p.extension().is_some_and(|x| x == "rs") {
            let name = format!("tests/{}", p.file_name().unwrap().to_string_lossy());
            assert!(page.contains(&name), "docs/testing.md does not list {name}");
        }
    }
}

#[test]
fn readme_stays_a_front_door() {
    let readme = std::fs::read_to_string(Path::new(ROOT).join("README.md")).unwrap();
    let lines = readme.lines().count();
    assert!(lines <= 200, "README.md has {lines} lines; the front door holds at most 200 (move the rest to docs/)");
}
