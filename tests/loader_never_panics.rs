//! Contract: the scene loader never panics. Random mutations of every shipped scene (byte edits,
//! deletions, insertions, truncation) and random `--set` values end in Ok or in an error value.

mod common;
use proptest::prelude::*;
use sluice::scene::parse_scene;
use std::path::Path;

fn shipped() -> Vec<String> {
    common::shipped_scene_paths()
        .iter()
        .map(|f| std::fs::read_to_string(f).unwrap())
        .collect()
}

const POOL: &[u8] = b"()[],:.-0123456789eE+ \n\"aZ_/NaNinf{}";

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn mutated_scene_text_never_panics(which in 0usize..6, edits in prop::collection::vec((any::<prop::sample::Index>(), 0u8..3, 0usize..POOL.len()), 1..8), cut in any::<prop::sample::Index>(), truncate in any::<bool>()) {
        let scenes = shipped();
        let mut bytes = scenes[which % scenes.len()].clone().into_bytes();
        for (at, op, c) in edits {
            if bytes.is_empty() { break; }
            let i = at.index(bytes.len());
            match op {
                0 => bytes[i] = POOL[c],
                1 => { bytes.remove(i); }
                _ => bytes.insert(i, POOL[c]),
            }
        }
        if truncate && !bytes.is_empty() {
            bytes.truncate(cut.index(bytes.len()));
        }
        let text = String::from_utf8_lossy(&bytes);
        let _ = parse_scene(&text, Path::new("mutated.ron"), &[]);
    }

    #[test]
    fn random_overrides_never_panic(which in 0usize..6, key in prop::sample::select(vec![
        "particle_spacing", "smoothing_ratio", "fluid.density", "fluid.viscosity", "end_time", "dimension",
        "gravity", "cfl.acoustic", "fluid_blocks.0.min", "fluid_blocks.0.max", "wall_layers", "output.interval",
        "fluid.sound_speed", "kernel", "effects", "probes.0", "obstacles", "tank",
    ]), value in prop::sample::select(vec![
        "0", "-1", "1e300", "-1e-300", "NaN", "null", "[]", "[1e9, -1e9]", "[0.1, 0.2, 0.3]", "\"x\"", "true",
        "{\"Box\":{}}", "[\"Gravity\",\"Nope\"]", "18446744073709551616", "1e-9", "{}", "[[1,2]]",
    ])) {
        let scenes = shipped();
        let text = &scenes[which % scenes.len()];
        let _ = parse_scene(text, Path::new("scene.ron"), &[format!("{key}={value}")]);
    }
}
