//! Contract (issue 16 item 4): no import cycles between the files of `src/`. Every path a file
//! names (`crate::a::b…`, `super::x…`, comments and `#[cfg(test)] mod tests` left out) is
//! resolved to the longest module that exists; the graph of file → module it names must have no
//! cycle. Also: no file over 450 lines unless its `//!` says why ("Over 450 lines: …").
//! Broken once: `sim/probes.rs` importing `super::plugin::SphCorePlugin` → "cycle: sim::probes
//! → sim::plugin → sim::effects → sim::entities → sim::probes".

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// `a::b` for src/a/b.rs and src/a/b/mod.rs; "" for lib.rs/main.rs.
fn module_of(src: &Path, file: &Path) -> (String, bool) {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel
        .iter()
        .map(|s| s.to_string_lossy().into_owned())
        .collect();
    let is_dir = matches!(
        parts.last().map(|s| s.as_str()),
        Some("mod" | "lib" | "main")
    );
    if is_dir {
        parts.pop();
    }
    (parts.join("::"), is_dir)
}

/// The source without comments and without the unit-test module.
fn code_of(text: &str) -> String {
    let text = match text.find("#[cfg(test)]\nmod tests") {
        Some(k) => &text[..k],
        None => text,
    };
    text.lines()
        .map(|l| match l.find("//") {
            Some(k) => &l[..k],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn no_import_cycles_between_files_and_no_long_files_without_a_reason() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = vec![];
    rust_files(&src, &mut files);
    let mut modules: BTreeMap<String, (PathBuf, bool)> = BTreeMap::new();
    for f in &files {
        let (m, is_dir) = module_of(&src, f);
        modules.insert(m, (f.clone(), is_dir));
    }
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut long = vec![];
    for (m, (f, is_dir)) in &modules {
        let text = std::fs::read_to_string(f).unwrap();
        let lines = text.lines().count();
        if lines > 450
            && !text
                .lines()
                .take(12)
                .any(|l| l.starts_with("//!") && l.contains("Over 450 lines:"))
        {
            long.push(format!("{} ({lines} lines)", f.display()));
        }
        let code = code_of(&text);
        let here: Vec<&str> = if m.is_empty() {
            vec![]
        } else {
            m.split("::").collect()
        };
        let parent: Vec<&str> = if *is_dir {
            here.clone()
        } else {
            here[..here.len().saturating_sub(1)].to_vec()
        };
        let bytes = code.as_bytes();
        for (k, _) in code
            .match_indices("crate::")
            .chain(code.match_indices("super::"))
        {
            if k > 0 && (bytes[k - 1].is_ascii_alphanumeric() || bytes[k - 1] == b'_') {
                continue;
            }
            let path: String = code[k..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
                .collect();
            let mut segs: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
            let mut base: Vec<&str> = if segs[0] == "crate" {
                segs.remove(0);
                vec![]
            } else {
                let mut b = parent.clone();
                while segs.first() == Some(&"super") {
                    segs.remove(0);
                    if segs.first() == Some(&"super") {
                        b.pop();
                    }
                }
                b
            };
            base.extend(segs);
            let target = (0..=base.len())
                .rev()
                .map(|n| base[..n].join("::"))
                .find(|t| modules.contains_key(t))
                .unwrap_or_default();
            // A file naming its own ancestors' re-exports or itself is not an edge.
            if target != *m && !m.starts_with(&format!("{target}::")) && !target.is_empty() {
                edges.entry(m.clone()).or_default().insert(target);
            }
        }
    }
    // Depth-first search for a back edge.
    fn visit(
        m: &str,
        edges: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
        cycles: &mut Vec<String>,
    ) {
        state.insert(m.to_owned(), 1);
        stack.push(m.to_owned());
        for t in edges.get(m).into_iter().flatten() {
            match state.get(t.as_str()).copied().unwrap_or(0) {
                0 => visit(t, edges, state, stack, cycles),
                1 => {
                    let from = stack.iter().position(|s| s == t).unwrap();
                    let mut c = stack[from..].to_vec();
                    c.push(t.clone());
                    cycles.push(c.join(" → "));
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(m.to_owned(), 2);
    }
    let (mut state, mut cycles) = (BTreeMap::new(), vec![]);
    for m in modules.keys() {
        if !state.contains_key(m.as_str()) {
            visit(m, &edges, &mut state, &mut vec![], &mut cycles);
        }
    }
    assert!(
        cycles.is_empty(),
        "import cycles between files:\n  cycle: {}",
        cycles.join("\n  cycle: ")
    );
    assert!(
        long.is_empty(),
        "files over 450 lines whose //! gives no reason: {long:?}"
    );
}
