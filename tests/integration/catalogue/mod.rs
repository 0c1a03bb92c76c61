//! The catalogue of bad inputs: one table-driven test over every row of
//! the tables below (world files, MovingAI files, sweep specs, plot
//! folders, flags). Each row is a set of files written into a scratch
//! folder, the command line run there, and what the refusal must say: the
//! exit status (2 for bad input) and the words the message must name (the
//! file, line or field, the value, what was expected). A refusal never
//! leaves the `--out` folder behind (or changes one that was there), and
//! never panics.
//!
//! A reader sees what is covered by reading the tables: `worlds.rs`,
//! `movingai.rs`, `specs.rs`, `plot.rs`, `flags.rs`.

mod flags;
mod movingai;
mod plot;
mod specs;
mod worlds;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::support::scratch;

/// One bad input.
pub struct Bad {
    /// What the row tries, in a few words (shown when it fails).
    pub what: &'static str,
    /// Files to write in the scratch folder first: (relative path, text).
    pub files: Vec<(&'static str, String)>,
    /// Anything else to prepare in the scratch folder (a symlink, a folder
    /// where a file should be).
    pub prepare: Option<fn(&Path)>,
    /// The command line, run in the scratch folder.
    pub args: Vec<&'static str>,
    /// The exit status expected (2: bad input).
    pub code: i32,
    /// Words the message (stderr) must contain, each of them.
    pub names: Vec<&'static str>,
}

impl Bad {
    /// A row: `gridnav args` must exit 2 naming every one of `names`.
    pub fn new(what: &'static str, args: &[&'static str], names: &[&'static str]) -> Bad {
        Bad {
            what,
            files: Vec::new(),
            prepare: None,
            args: args.to_vec(),
            code: 2,
            names: names.to_vec(),
        }
    }

    /// Writes `text` to `path` (relative to the scratch folder) first.
    #[must_use]
    pub fn file(mut self, path: &'static str, text: impl Into<String>) -> Bad {
        self.files.push((path, text.into()));
        self
    }

    /// Runs `f` on the scratch folder first (after the files).
    #[must_use]
    pub fn prepare(mut self, f: fn(&Path)) -> Bad {
        self.prepare = Some(f);
        self
    }

    /// Expects exit status `code` instead of 2.
    #[must_use]
    pub fn code(mut self, code: i32) -> Bad {
        self.code = code;
        self
    }
}

/// The shipped ds1 world's text with `from` replaced by `to` (which must
/// occur), to make bad variants of a good world.
pub fn ds1_with(from: &str, to: &str) -> String {
    assert!(DS1.contains(from), "ds1.toml has no {from:?}");
    DS1.replacen(from, to, 1)
}

/// The shipped ds1 world's text, to edit into bad variants.
pub const DS1: &str = include_str!("../../../worlds/ds1.toml");

fn all_rows() -> Vec<Bad> {
    let mut rows = Vec::new();
    let mut counts = Vec::new();
    for (table, part) in [
        ("world files", worlds::rows()),
        ("MovingAI files", movingai::rows()),
        ("sweep specs", specs::rows()),
        ("plot folders", plot::rows()),
        ("flags", flags::rows()),
    ] {
        counts.push(format!("{} {table}", part.len()));
        rows.extend(part);
    }
    eprintln!("catalogue: {} rows ({})", rows.len(), counts.join(", "));
    rows
}

#[test]
fn every_bad_input_is_refused_naming_what_is_wrong() {
    let rows = all_rows();
    let mut failures = Vec::new();
    for (k, row) in rows.iter().enumerate() {
        let dir = scratch(&format!("catalogue-{k}"));
        for (path, text) in &row.files {
            let p = dir.join(path);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(&p, text).unwrap();
        }
        if let Some(f) = row.prepare {
            f(&dir);
        }
        let before = listing(&dir);
        let (status, err) = run_bounded(&row.args, &dir);
        let mut wrong = Vec::new();
        if status != Some(row.code) {
            wrong.push(format!("exit {status:?}, expected {}", row.code));
        }
        for name in &row.names {
            if !err.contains(name) {
                wrong.push(format!("message does not name {name:?}"));
            }
        }
        if err.contains("panicked") {
            wrong.push("panicked".to_string());
        }
        if let Some(j) = crate::support::jargon(&err) {
            wrong.push(format!("message in parser jargon ({j})"));
        }
        if row.code == 2 && listing(&dir) != before {
            wrong.push("the refusal changed the folder's files".to_string());
        }
        if !wrong.is_empty() {
            failures.push(format!(
                "row {k} ({}): gridnav {}: {}\n  stderr: {}",
                row.what,
                row.args.join(" "),
                wrong.join("; "),
                err.trim()
            ));
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(
        rows.len() >= 120,
        "the catalogue has {} rows, fewer than 120",
        rows.len()
    );
}

/// Runs gridnav with `args` in `dir`; its exit status (`None` when it was
/// killed after [`ROW_BUDGET`]: a refusal must be quick) and its stderr.
fn run_bounded(args: &[&str], dir: &Path) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gridnav"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = std::io::Read::read_to_string(&mut stderr, &mut s);
        s
    });
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s.code();
        }
        if t0.elapsed() > ROW_BUDGET {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let mut err = reader.join().unwrap();
    if status.is_none() {
        err.push_str("\n(killed after ROW_BUDGET: it hangs)");
    }
    (status, err)
}

/// How long a refusal may take (debug build, a shared machine).
const ROW_BUDGET: Duration = Duration::from_secs(60);

/// Every file under `dir` with its bytes, sorted.
fn listing(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            let ty = e.file_type().unwrap();
            if ty.is_dir() {
                stack.push(p);
            } else {
                let bytes = if ty.is_file() {
                    std::fs::read(&p).unwrap()
                } else {
                    Vec::new()
                };
                out.push((p.strip_prefix(dir).unwrap().display().to_string(), bytes));
            }
        }
    }
    out.sort();
    out
}
