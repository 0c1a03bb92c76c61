//! The main job's folder: its manifest and the checks before it is replaced.

use crate::error::{Error, Result};
use crate::output::write::{beside, dangling};
use std::fmt::Write as _;
use std::path::Path;

/// The manifest a main job writes at the top of its folder: the world, the
/// command and the version that made it. A main job replaces only a folder
/// that is missing, empty or holds one.
pub const MAIN_MANIFEST: &str = "main.toml";

/// The manifest's first line, which marks a folder as a main job's.
const MAIN_MARK: &str = "# gridnav main job";

/// The manifest of a main job on the world `world` (its file, or `None`
/// for the embedded ds1) run as `command`.
pub fn main_manifest(world: &str, world_file: Option<&Path>, command: &str) -> String {
    let quote = |s: &str| {
        let mut q = String::from("\"");
        for c in s.chars() {
            match c {
                '"' => q.push_str("\\\""),
                '\\' => q.push_str("\\\\"),
                c if c.is_control() => {
                    let _ = write!(q, "\\u{:04X}", u32::from(c));
                }
                c => q.push(c),
            }
        }
        q.push('"');
        q
    };
    format!(
        "{MAIN_MARK}: this folder is one main job's output; the next main job given\n\
         # this folder replaces it whole.\n\
         version = {}\nworld = {}\nworld_file = {}\ncommand = {}\n",
        quote(env!("CARGO_PKG_VERSION")),
        quote(world),
        quote(
            &world_file.map_or_else(|| "(embedded ds1)".to_string(), |p| p.display().to_string())
        ),
        quote(command),
    )
}

/// Why replacing `dir` whole would delete what it must not: the working
/// folder or one of the `inputs` inside it; `None` when neither is.
fn replacing_deletes(dir: &Path, inputs: &[&Path]) -> Option<String> {
    let real = std::fs::canonicalize(dir).ok()?;
    if std::env::current_dir()
        .and_then(std::fs::canonicalize)
        .is_ok_and(|cwd| cwd.starts_with(&real))
    {
        return Some(
            "it is the working folder or holds it, which replacing it whole would delete: name a folder inside it".into(),
        );
    }
    inputs
        .iter()
        .find(|input| std::fs::canonicalize(input).is_ok_and(|p| p.starts_with(&real)))
        .map(|input| {
            format!(
                "it holds the input {}, which replacing it whole would delete: name another folder",
                input.display()
            )
        })
}

/// Checks that the main job may write `dir`: missing, empty, or holding an
/// earlier main job's [`MAIN_MANIFEST`]; any other folder only with
/// `force`.
///
/// # Errors
/// [`Error::Argument`] (`--out`) naming the folder and what it holds.
pub fn check_main_folder(dir: &Path, force: bool, inputs: &[&Path]) -> Result<()> {
    let refuse = |what: String| {
        Err(Error::argument(
            "--out",
            dir.display(),
            format!("a folder for the main job's files: {what}"),
        ))
    };
    if dangling(dir) {
        return refuse("it is a link to something that does not exist".into());
    }
    if dir
        .symlink_metadata()
        .is_ok_and(|m| m.file_type().is_symlink())
    {
        return refuse(
            "it is a symbolic link, and the main job replaces its folder whole: give the folder it points to, or a new one".into(),
        );
    }
    let Ok(meta) = std::fs::metadata(dir) else {
        return Ok(());
    };
    if !meta.is_dir() {
        return refuse("it is a file".into());
    }
    beside(dir)?;
    if let Some(what) = replacing_deletes(dir, inputs) {
        return refuse(what);
    }
    let mut entries = std::fs::read_dir(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    if entries.next().is_none() || force {
        return Ok(());
    }
    let manifest = std::fs::read_to_string(dir.join(MAIN_MANIFEST)).unwrap_or_default();
    if manifest.starts_with(MAIN_MARK) {
        return Ok(());
    }
    refuse(format!(
        "it holds files and no {MAIN_MANIFEST} of an earlier main job, and the main job replaces its folder whole: name a new or empty folder, or give --force to replace this one"
    ))
}
