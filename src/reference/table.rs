//! Reading the numeric tables in `assets/reference/` and `tests/data/`: comma- or
//! whitespace-separated numbers, `#` comment lines, and header rows (skipped because they do not
//! parse as numbers).

use std::path::Path;

/// The numeric rows of a table file.
pub fn read_table(path: &Path) -> Result<Vec<Vec<f64>>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    Ok(parse_table(&text))
}

/// The numeric rows of table text.
pub fn parse_table(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .filter_map(|l| {
            l.split(|c: char| c == ',' || c == ';' || c.is_whitespace())
                .filter(|v| !v.is_empty())
                .map(|v| v.parse::<f64>().ok())
                .collect::<Option<Vec<f64>>>()
                .filter(|row| !row.is_empty())
        })
        .collect()
}

/// Where a reference file named in a scene lives: absolute, relative to the working directory,
/// or relative to the project root (the parent of the scene's folder).
pub fn resolve(file: &str, scene_path: Option<&Path>) -> std::path::PathBuf {
    let p = Path::new(file);
    if p.is_absolute() || p.exists() {
        return p.to_owned();
    }
    if let Some(dir) = scene_path.and_then(|s| s.parent()) {
        for base in dir.ancestors().take(3) {
            let c = base.join(p);
            if c.exists() {
                return c;
            }
        }
    }
    p.to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn skips_comments_and_headers() {
        let rows = parse_table("# source\nT,Z\n0.5,1.0\n1.5 2.0\n\n");
        assert_eq!(rows, vec![vec![0.5, 1.0], vec![1.5, 2.0]]);
    }
}
