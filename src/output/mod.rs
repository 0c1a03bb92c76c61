//! Output files: CSV rows with a stable, documented schema (README.md,
//! "Output files"), and writing them so that no half-written file is left.
//!
//! Files are built in memory first ([`Outputs`]); [`Outputs::write`] then
//! writes each to a temporary file beside its target and renames it into
//! place. Coordinates are in metres rounded to 1 nm, so that a cell centre
//! such as 0.55 prints as `0.55`, not `0.5500000000000003`.

/// Appends a line to a `String` (the text gridnav prints).
macro_rules! say {
    ($s:expr, $($arg:tt)*) => {{
        let _ = writeln!($s, $($arg)*);
    }};
}

pub mod anim;
mod ascii;
pub mod columns;
pub mod figures;
pub mod files;
mod plot;
pub mod png;
pub mod report;
pub mod report_page;
mod rows;
mod run_rows;
pub mod spread;
pub mod sweep;
pub mod sweep_page;
pub mod text;

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{Error, Result};

pub use self::ascii::ascii_map;
pub use self::plot::{
    band_svg, heuristic_paths_svg, heuristics_svg, plan_svg, run_svg, scatter_svg, series_svg,
    side_by_side_svg,
};
pub use self::rows::{
    ExpandedRow, GridCellRow, HeuristicRow, PathRow, ReplanRow, ScenarioRow, SummaryRow,
    expanded_rows, grid_rows, heuristic_row, path_rows, replan_rows, scenario_row, summary_row,
};
pub use self::run_rows::{
    RunSummaryRow, TrajectoryRow, WaypointRow, run_summary_row, trajectory_rows, waypoint_rows,
};

/// Rounds a length in metres to 1 nm for printing.
pub fn round_m(v: f64) -> f64 {
    let r = (v * 1e9).round() / 1e9;
    if r == 0.0 { 0.0 } else { r }
}

/// `x` with `d` decimals; a value that rounds to zero prints without a
/// sign (a penetration of 1e-6 m is not "-0.0000").
pub(crate) fn decimals(x: f64, d: usize) -> String {
    let t = format!("{x:.d$}");
    match t.strip_prefix('-') {
        Some(u) if u.bytes().all(|b| b == b'0' || b == b'.') => u.to_string(),
        _ => t,
    }
}

/// A number's text without the trailing zeros of its fraction (nor a bare
/// point): `0.300` is `0.3`, `2.000` is `2`.
pub(crate) fn trim_zeros(t: &str) -> &str {
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.')
    } else {
        t
    }
}

/// A duration in milliseconds, rounded to the nanosecond.
pub fn millis(d: std::time::Duration) -> f64 {
    d.as_nanos() as f64 / 1e6
}

/// Serializes rows as CSV with a header (the header is written even when
/// there are no rows).
///
/// # Errors
/// [`Error::Io`] only if serialization fails, which it does not for gridnav's rows.
pub fn to_csv<T: Serialize + Default>(rows: &[T]) -> Result<Vec<u8>> {
    let fail = |e: csv::Error| Error::Io {
        path: PathBuf::from("<csv>"),
        source: std::io::Error::other(e),
    };
    let mut w = csv::WriterBuilder::new()
        .has_headers(true)
        .from_writer(Vec::new());
    if rows.is_empty() {
        // serde writes the header with the first row; emit it from a default row.
        let mut probe = csv::Writer::from_writer(Vec::new());
        probe.serialize(T::default()).map_err(fail)?;
        let bytes = probe
            .into_inner()
            .map_err(|e| fail(e.into_error().into()))?;
        let header_end = bytes
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |i| i + 1);
        return Ok(bytes[..header_end].to_vec());
    }
    for r in rows {
        w.serialize(r).map_err(fail)?;
    }
    w.into_inner().map_err(|e| fail(e.into_error().into()))
}

/// A set of files to write together.
#[derive(Debug, Default)]
pub struct Outputs {
    files: Vec<(PathBuf, Vec<u8>)>,
}

impl Outputs {
    /// An empty set.
    pub fn new() -> Self {
        Outputs::default()
    }

    /// Adds a file.
    pub fn add(&mut self, path: impl Into<PathBuf>, bytes: Vec<u8>) {
        self.files.push((path.into(), bytes));
    }

    /// Adds rows as a CSV file.
    ///
    /// # Errors
    /// As [`to_csv`].
    pub fn add_csv<T: Serialize + Default>(
        &mut self,
        path: impl Into<PathBuf>,
        rows: &[T],
    ) -> Result<()> {
        let bytes = to_csv(rows)?;
        self.add(path, bytes);
        Ok(())
    }

    /// Adds every file of `other`, in its order.
    pub fn extend(&mut self, other: Outputs) {
        self.files.extend(other.files);
    }

    /// The bytes of the file at `path`, if the set has it.
    pub fn bytes(&self, path: &Path) -> Option<&[u8]> {
        self.files
            .iter()
            .find(|(p, _)| p == path)
            .map(|(_, b)| b.as_slice())
    }

    /// The paths in the set, in the order added.
    pub fn paths(&self) -> impl Iterator<Item = &Path> {
        self.files.iter().map(|(p, _)| p.as_path())
    }

    /// Writes every file, all or none: checks every target first (no
    /// target may be a folder, no folder on the way a file), writes each
    /// file to a temporary file beside its target, and only when all are
    /// written renames them into place. On any error the temporary files
    /// and the folders this call made are removed, and no target changed.
    ///
    /// # Errors
    /// [`Error::Io`] naming the file or folder that could not be written.
    pub fn write(&self) -> Result<()> {
        let blocked = |path: &Path, what: &str| Error::Io {
            path: path.to_path_buf(),
            source: std::io::Error::other(what.to_string()),
        };
        for (path, _) in &self.files {
            if path.is_dir() {
                return Err(blocked(path, "is a folder, expected a file to write"));
            }
            for dir in path.ancestors().skip(1) {
                if dir.as_os_str().is_empty() {
                    break;
                }
                if dir.exists() && !dir.is_dir() {
                    return Err(blocked(dir, "is a file, expected a folder for the outputs"));
                }
            }
        }
        let mut made_dirs: Vec<PathBuf> = Vec::new();
        let mut temps: Vec<PathBuf> = Vec::new();
        // Targets that existed, moved aside (target, where it is now), and
        // the new files put in place: what an error undoes.
        let mut aside: Vec<(PathBuf, PathBuf)> = Vec::new();
        let mut placed: Vec<PathBuf> = Vec::new();
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| Error::Io { path, source }
        };
        let result = self.stage(&mut made_dirs, &mut temps).and_then(|()| {
            // Every old file moves aside first (a file that cannot be
            // replaced fails here, before anything new is in place) ...
            for (path, _) in &self.files {
                if path.exists() {
                    let old = side_path(path, "old");
                    std::fs::rename(path, &old).map_err(io(path))?;
                    aside.push((path.clone(), old));
                }
            }
            // ... then every new file takes its place.
            for ((path, _), tmp) in self.files.iter().zip(&temps) {
                std::fs::rename(tmp, path).map_err(io(path))?;
                placed.push(path.clone());
            }
            Ok(())
        });
        if result.is_ok() {
            for (_, old) in &aside {
                let _ = std::fs::remove_file(old);
            }
        } else {
            for path in &placed {
                let _ = std::fs::remove_file(path);
            }
            for (path, old) in &aside {
                let _ = std::fs::rename(old, path);
            }
            for tmp in &temps {
                let _ = std::fs::remove_file(tmp);
            }
            for dir in made_dirs.iter().rev() {
                let _ = std::fs::remove_dir(dir);
            }
        }
        result
    }

    /// Writes every file's temporary copy, recording the folders made and
    /// the temporary files written so that the caller can undo them.
    fn stage(&self, made_dirs: &mut Vec<PathBuf>, temps: &mut Vec<PathBuf>) -> Result<()> {
        for (path, bytes) in &self.files {
            if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                let missing: Vec<&Path> = dir
                    .ancestors()
                    .take_while(|d| !d.as_os_str().is_empty() && !d.exists())
                    .collect();
                for d in missing.into_iter().rev() {
                    std::fs::create_dir(d).map_err(|source| Error::Io {
                        path: d.to_path_buf(),
                        source,
                    })?;
                    made_dirs.push(d.to_path_buf());
                }
            }
            // Recorded before it is written: a write that fails half-way
            // (a full disk) leaves a file to remove.
            let tmp = temp_path(path);
            temps.push(tmp.clone());
            std::fs::write(&tmp, bytes).map_err(|source| Error::Io {
                path: path.clone(),
                source,
            })?;
        }
        Ok(())
    }
}

/// The temporary file beside `path` that is renamed into it.
fn temp_path(path: &Path) -> PathBuf {
    side_path(path, "tmp")
}

/// `path` with `.suffix` appended: a file beside it.
fn side_path(path: &Path, suffix: &str) -> PathBuf {
    let mut p = path.as_os_str().to_owned();
    p.push(".");
    p.push(suffix);
    PathBuf::from(p)
}

/// Writes `bytes` to `path` through a temporary file and a rename.
///
/// # Errors
/// [`Error::Io`] naming the file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |source| Error::Io { path: p, source }
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io(dir))?;
    }
    let tmp = temp_path(path);
    if let Err(source) = std::fs::write(&tmp, bytes) {
        let _ = std::fs::remove_file(&tmp);
        return Err(Error::Io {
            path: path.to_path_buf(),
            source,
        });
    }
    std::fs::rename(&tmp, path).map_err(|source| {
        let _ = std::fs::remove_file(&tmp);
        Error::Io {
            path: path.to_path_buf(),
            source,
        }
    })
}
