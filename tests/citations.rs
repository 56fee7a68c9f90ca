//! Every citation of the model document in the repository's sources names `docs/model.md`
//! and a section that the document has.

use std::fs;
use std::path::{Path, PathBuf};

/// Where sources live, relative to the workspace root.
const SOURCES: &[&str] = &[
    "core",
    "web",
    "cli",
    "www",
    "tests",
    "README.md",
    "BENCHMARKS.md",
];

/// Files that can hold a citation.
const EXTENSIONS: &[&str] = &["rs", "js", "mjs", "html", "md", "toml", "sh", "py"];

/// Build outputs and installed packages, not sources.
const SKIPPED_DIRS: &[&str] = &["target", "node_modules", "pkg", "e2e-pkg"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn sources(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_dir() {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if SKIPPED_DIRS.contains(&name) {
            return;
        }
        for entry in fs::read_dir(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())) {
            sources(&entry.unwrap().path(), out);
        }
    } else if path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| EXTENSIONS.contains(&e))
    {
        out.push(path.to_path_buf());
    }
}

/// The section numbers of the document's `## §N.` headings.
fn sections(model: &str) -> Vec<u32> {
    model
        .lines()
        .filter_map(|l| l.strip_prefix("## §"))
        .filter_map(|l| l.split('.').next()?.parse().ok())
        .collect()
}

/// What is wrong with each citation in `text`: a bare `model.md`, or a section not in `have`.
fn bad_citations(text: &str, have: &[u32]) -> Vec<String> {
    let mut bad = Vec::new();
    for (line_no, line) in text.lines().enumerate() {
        for (at, _) in line.match_indices("model.md") {
            if !line[..at].ends_with("docs/") {
                bad.push(format!(
                    "line {}: cites model.md, not docs/model.md",
                    line_no + 1
                ));
                continue;
            }
            let Some(rest) = line[at..].strip_prefix("model.md §") else {
                continue;
            };
            let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
            match digits.parse::<u32>() {
                Ok(n) if have.contains(&n) => {}
                _ => bad.push(format!(
                    "line {}: cites docs/model.md §{digits}, which docs/model.md does not have",
                    line_no + 1
                )),
            }
        }
    }
    bad
}

#[test]
fn every_model_citation_names_a_section_that_exists() {
    let root = root();
    let model = fs::read_to_string(root.join("docs/model.md")).expect("docs/model.md");
    let have = sections(&model);
    assert!(have.len() >= 7, "docs/model.md has sections {have:?}");
    let mut files = Vec::new();
    for s in SOURCES {
        sources(&root.join(s), &mut files);
    }
    let me = Path::new(file!()).file_name().unwrap();
    let mut bad = Vec::new();
    let mut cited = 0;
    for f in files.iter().filter(|f| f.file_name() != Some(me)) {
        let text = fs::read_to_string(f).unwrap_or_default();
        cited += text.matches("docs/model.md §").count();
        for b in bad_citations(&text, &have) {
            bad.push(format!(
                "{}: {b}",
                f.strip_prefix(&root).unwrap_or(f).display()
            ));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
    assert!(
        cited > 0,
        "no citation found: is the scan looking in the right place?"
    );
}

#[test]
fn a_bad_citation_is_found() {
    let have = [1, 2, 3];
    assert!(bad_citations("see docs/model.md §3 and docs/model.md §2", &have).is_empty());
    assert_eq!(bad_citations("x\n(docs/model.md §4)", &have).len(), 1);
    assert_eq!(bad_citations("(model.md §1)", &have).len(), 1);
    assert_eq!(sections("# t\n## §1. Units\ntext\n## §12. More"), [1, 12]);
}
