//! Outputs stay byte-identical: the main job and every README example,
//! run with `--no-timing`, against the digests committed in
//! `tests/integration/expected_digests.txt`.
//!
//! The commands run in order in one scratch folder (a later example may
//! read an earlier one's files, as in the README) where `worlds/` and
//! `tests/data/` are links to the repository's, so every path they print
//! is relative and the digests do not depend on where the checkout is. A
//! command's digest covers its exit status, standard output and error, and
//! the files it wrote (path and bytes of each file new or changed). After an intended change of output, run
//! `GRIDNAV_DIGESTS=write cargo test --test integration digest` and commit
//! the file with the change that explains it.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::support::{root, scratch};

/// FNV-1a, 64 bits: enough to notice a changed byte.
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }

    fn eat(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
        // A length mark, so that ("ab", "c") and ("a", "bc") differ.
        for b in (bytes.len() as u64).to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
}

/// Every regular file under `dir` (links not followed), relative, sorted;
/// a sweep folder's lock file (its writer's host, pid and command) is no
/// part of the output.
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        for entry in std::fs::read_dir(dir.join(&rel)).unwrap() {
            let entry = entry.unwrap();
            let ty = entry.file_type().unwrap();
            let name = rel.join(entry.file_name());
            if ty.is_dir() {
                stack.push(name);
            } else if ty.is_file() && entry.file_name() != "sweep.lock" {
                out.push(name);
            }
        }
    }
    out.sort();
    out
}

fn link(from: &Path, to: &Path) {
    #[cfg(unix)]
    std::os::unix::fs::symlink(from, to).unwrap();
    #[cfg(not(unix))]
    {
        let _ = (from, to);
        panic!("the digest test needs symbolic links");
    }
}

/// The digest of `gridnav ARGS --no-timing` run in `dir`: its status,
/// output, and the files it wrote (new, or changed since `seen`, which it
/// updates).
fn digest_of(
    args: &[String],
    dir: &Path,
    seen: &mut std::collections::HashMap<PathBuf, Vec<u8>>,
) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_gridnav"))
        .args(args)
        .arg("--no-timing")
        .current_dir(dir)
        .output()
        .unwrap();
    let mut h = Fnv::new();
    h.eat(format!("{:?}", o.status.code()).as_bytes());
    h.eat(&o.stdout);
    h.eat(&o.stderr);
    for f in files_under(dir) {
        let bytes = std::fs::read(dir.join(&f)).unwrap();
        if seen.get(&f) != Some(&bytes) {
            h.eat(f.to_string_lossy().as_bytes());
            h.eat(&bytes);
            seen.insert(f, bytes);
        }
    }
    format!("{:016x}", h.0)
}

/// The commands whose outputs are held: the main job, then every README
/// example.
fn commands() -> Vec<Vec<String>> {
    let mut all = vec![Vec::new()];
    all.extend(crate::cli::readme_examples());
    all
}

#[test]
fn digest_main_job_and_readme_examples_are_byte_identical() {
    let dir = scratch("digest");
    link(&root().join("worlds"), &dir.join("worlds"));
    std::fs::create_dir_all(dir.join("tests")).unwrap();
    link(&root().join("tests/data"), &dir.join("tests/data"));
    let mut seen = std::collections::HashMap::new();
    let lines: Vec<String> = commands()
        .iter()
        .map(|args| {
            format!(
                "{} gridnav {}",
                digest_of(args, &dir, &mut seen),
                args.join(" ")
            )
        })
        .collect();
    let _ = std::fs::remove_dir_all(&dir);
    let path = root().join("tests/integration/expected_digests.txt");
    let got = lines.join("\n") + "\n";
    if std::env::var("GRIDNAV_DIGESTS").as_deref() == Ok("write") {
        std::fs::write(&path, &got).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&path).unwrap_or_default();
    let changed: Vec<String> = got
        .lines()
        .filter(|l| !want.lines().any(|w| w == *l))
        .map(String::from)
        .collect();
    assert!(
        changed.is_empty(),
        "outputs changed (or commands were added) since tests/integration/expected_digests.txt; \
         if intended, rewrite it with GRIDNAV_DIGESTS=write:\n{}",
        changed.join("\n")
    );
    assert_eq!(got, want, "commands removed or reordered");
}
