//! Contract: docs/cli.md is the whole command line. Every subcommand the binary lists has a
//! section `## \`sluice NAME\``, and every long flag its `--help` prints has a row of that
//! section's flag table (a line starting `| \`--flag`; a usage line does not count).
//! Broken once: with the `--rounds` row left out of the bench section this fails naming it (when
//! the usage lines counted, it passed).

use std::process::Command;

fn help(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_sluice"))
        .args(args)
        .output()
        .expect("sluice runs");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn every_subcommand_and_flag_is_documented() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/cli.md")).unwrap();
    let top = help(&["--help"]);
    let commands: Vec<&str> = top
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .collect();
    assert!(commands.len() >= 7, "{top}");
    for c in commands {
        let head = format!("## `sluice {c}`");
        let start = doc.find(&head).unwrap_or_else(|| panic!("docs/cli.md has no section {head}"));
        let section = &doc[start + head.len()..];
        let section = &section[..section.find("\n## ").unwrap_or(section.len())];
        let text = help(&[c, "--help"]);
        for flag in text
            .split(|ch: char| ch.is_whitespace() || ch == ',' || ch == '[' || ch == ']')
            .filter(|w| w.starts_with("--") && w.len() > 2)
            .map(|w| w.split('=').next().unwrap_or(w).trim_end_matches(|c: char| !(c.is_alphanumeric() || c == '-')))
        {
            if flag == "--help" {
                continue;
            }
            let row = section
                .lines()
                .any(|l| l.starts_with("| `") && l.contains(&format!("`{flag}")));
            assert!(row, "docs/cli.md, section {head}: no row for {flag}");
        }
    }
}
