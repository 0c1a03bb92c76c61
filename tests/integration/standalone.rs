//! The repository stands alone: no tracked file outside `tests/data/`
//! reaches for a path above the repository root, and the vendored test
//! data is complete.

use std::path::{Component, Path, PathBuf};

use crate::support::{data, root};

/// The tracked files (`git ls-files`), or every file under the root but
/// `target/`, `out/` and `.git/` where git is not at hand.
fn tracked_files() -> Vec<PathBuf> {
    let root = root();
    if let Ok(o) = std::process::Command::new("git")
        .arg("-C")
        .arg(&root)
        .args(["ls-files", "-z"])
        .output()
        && o.status.success()
    {
        return o
            .stdout
            .split(|&b| b == 0)
            .filter(|p| !p.is_empty())
            .map(|p| PathBuf::from(String::from_utf8_lossy(p).into_owned()))
            .collect();
    }
    let mut out = Vec::new();
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        for entry in std::fs::read_dir(root.join(&rel)).unwrap() {
            let entry = entry.unwrap();
            let name = rel.join(entry.file_name());
            let ty = entry.file_type().unwrap();
            if ty.is_dir() {
                if !matches!(
                    name.to_str(),
                    Some("target" | "out" | ".git" | "tests/data")
                ) {
                    stack.push(name);
                }
            } else if ty.is_file() {
                out.push(name);
            }
        }
    }
    out
}

/// A parent-folder step, spelled out so that this file holds none.
const DOTDOT: [char; 3] = ['.', '.', '/'];

/// The same step as text, for the check's own examples.
const UP: &str = concat!("..", "/");

/// Every path-like token in `text` that contains a `..` component: the
/// run of path characters around each parent-folder step.
fn dotdot_paths(text: &str) -> Vec<(usize, String)> {
    let is_path = |c: char| c.is_ascii_alphanumeric() || "._-/".contains(c);
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let bytes: Vec<char> = line.chars().collect();
        let mut i = 0;
        while i < bytes.len() {
            if bytes[i..].starts_with(&DOTDOT) {
                let mut s = i;
                while s > 0 && is_path(bytes[s - 1]) {
                    s -= 1;
                }
                let mut e = i;
                while e < bytes.len() && is_path(bytes[e]) {
                    e += 1;
                }
                out.push((n + 1, bytes[s..e].iter().collect()));
                i = e;
            } else {
                i += 1;
            }
        }
    }
    out
}

/// Whether `path`, taken relative to `base` (a folder inside the root,
/// relative to it), leaves the root.
fn escapes(base: &Path, path: &str) -> bool {
    let mut depth: i64 = base.components().count() as i64;
    for c in Path::new(path).components() {
        match c {
            Component::ParentDir => depth -= 1,
            Component::Normal(_) => depth += 1,
            _ => {}
        }
        if depth < 0 {
            return true;
        }
    }
    false
}

/// Whether the `..` path `p` on this line is a Rust `include_*!` or
/// `#[path]` literal, which the compiler takes relative to the file, or a
/// Markdown link's target (`](p)`), which a reader's viewer does: not
/// relative to the root.
fn file_relative(path: &Path, line: &str, p: &str) -> bool {
    let rust = path.extension().is_some_and(|e| e == "rs")
        && (line.contains("include_str!")
            || line.contains("include_bytes!")
            || line.contains("#[path"));
    let link = path.extension().is_some_and(|e| e == "md") && line.contains(&format!("]({p}"));
    rust || link
}

/// Where the tracked file `rel` (outside `tests/data/`) reaches above the
/// root, as `file:line: path`.
fn reaches_above_root(rel: &Path, text: &str) -> Vec<String> {
    let lines: Vec<&str> = text.lines().collect();
    let mut found = Vec::new();
    for (n, p) in dotdot_paths(text) {
        let line = lines[n - 1];
        let base = if file_relative(rel, line, &p) {
            rel.parent().unwrap_or(Path::new("")).to_path_buf()
        } else {
            // Run-time paths (commands in the README and CI, paths joined to
            // the manifest folder) are taken from the root.
            PathBuf::new()
        };
        if escapes(&base, &p) {
            found.push(format!("{}:{n}: {p}", rel.display()));
        }
    }
    found
}

#[test]
fn standalone_no_tracked_file_reaches_above_the_root() {
    let files = tracked_files();
    assert!(files.len() > 50, "{} tracked files", files.len());
    let mut found = Vec::new();
    for rel in files {
        if rel.starts_with("tests/data") {
            continue;
        }
        let Ok(text) = std::fs::read_to_string(root().join(&rel)) else {
            continue; // binary or vanished: nothing to read
        };
        found.extend(reaches_above_root(&rel, &text));
    }
    assert!(
        found.is_empty(),
        "paths above the repository root:\n{}",
        found.join("\n")
    );
}

#[test]
fn standalone_the_check_sees_what_it_must() {
    let rs = Path::new("src/world/mod.rs");
    // A file-relative include that stays inside, and one that leaves.
    let inside = format!("include_str!(\"{UP}{UP}worlds/ds1.toml\")");
    assert!(reaches_above_root(rs, &inside).is_empty());
    let outside = format!("include_str!(\"{UP}{UP}{UP}x.toml\")");
    assert_eq!(reaches_above_root(rs, &outside).len(), 1);
    // Run-time paths are taken from the root.
    let t = Path::new("tests/integration/support.rs");
    assert_eq!(
        reaches_above_root(t, &format!("root().join(\"{UP}shared/benchmarks\")")),
        [format!(
            "tests/integration/support.rs:1: {UP}shared/benchmarks"
        )]
    );
    let ci = Path::new(".ci/run");
    let shared = format!("x\nshared={UP}shared/benchmarks/movingai");
    assert_eq!(reaches_above_root(ci, &shared).len(), 1);
    assert!(reaches_above_root(ci, "cd \"$(dirname \"$0\")/..\"").is_empty());
    assert!(reaches_above_root(ci, &format!("a/b/{UP}c")).is_empty());
}

#[test]
fn standalone_vendored_movingai_files_are_all_there() {
    let m = data().join("movingai");
    let manifest = std::fs::read_to_string(m.join("MANIFEST.sha256")).unwrap();
    let mut n = 0;
    for line in manifest.lines().filter(|l| !l.trim().is_empty()) {
        let (_, name) = line.split_once("  ").unwrap();
        let len = std::fs::metadata(m.join(name))
            .unwrap_or_else(|e| panic!("{name}: {e}"))
            .len();
        assert!(len > 0, "{name} is empty");
        n += 1;
    }
    assert_eq!(n, 20, "10 map/scenario pairs");
    for f in ["ds1_landmarks.csv", "ds1-world.md"] {
        assert!(data().join("ds1").join(f).is_file(), "tests/data/ds1/{f}");
    }
}
