//! Reference curves for the live probe plots, read once per scene from the files its probes name.

use crate::reference::table::{read_table, resolve};
use crate::scene::SceneSpec;
use std::path::Path;

/// (probe name, legend label, points in seconds and the probe's unit) for every probe of `scene`
/// that names reference data; a file that cannot be read gives an empty curve and says so.
pub fn curves(
    scene: &SceneSpec,
    scene_path: Option<&Path>,
) -> Vec<(String, String, Vec<[f64; 2]>)> {
    scene
        .probes
        .iter()
        .filter_map(|p| {
            let r = p.reference()?;
            let path = resolve(&r.file, scene_path);
            let (label, mut pts) = match read_table(&path) {
                Ok(rows) => (
                    r.label.clone(),
                    rows.iter()
                        .filter_map(|row| {
                            Some([row[0] * r.time_scale, *row.get(r.column)? * r.value_scale])
                        })
                        .collect::<Vec<_>>(),
                ),
                Err(e) => (format!("{}: {e}", r.label), vec![]),
            };
            // Digitised curves are not always sorted in time.
            pts.sort_by(|a, b| a[0].total_cmp(&b[0]));
            Some((p.name().to_owned(), label, pts))
        })
        .collect()
}
