//! All-or-nothing writes of a set of files, and the number formatting
//! every output shares.

use crate::error::{Error, Result};
use serde::Serialize;
use std::path::{Path, PathBuf};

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
/// [`Error::Render`] only if serialization fails, which it does not for
/// gridnav's rows.
pub fn to_csv<T: Serialize + Default>(rows: &[T]) -> Result<Vec<u8>> {
    let fail = |e: csv::Error| Error::Render {
        what: "<csv>".into(),
        message: e.to_string(),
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
    pub(crate) files: Vec<(PathBuf, Vec<u8>)>,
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

    /// Adds `NAME.json` beside the set's `NAME.csv` at `csv`: the same rows
    /// as an array of objects, keys the CSV's columns in order; a column
    /// whose every value is a number (or empty) holds numbers, `true`/
    /// `false` columns booleans, the others strings; an empty field is
    /// `null`. Written with `serde_json`.
    ///
    /// # Errors
    /// [`Error::Render`] when the set has no such CSV or it does not read.
    pub fn add_json_beside(&mut self, csv: &Path) -> Result<()> {
        let render = |message: String| Error::Render {
            what: csv.with_extension("json").display().to_string(),
            message,
        };
        let bytes = self
            .bytes(csv)
            .ok_or_else(|| render("no such CSV in the files written".into()))?;
        let json = csv_to_json(bytes).map_err(render)?;
        self.add(csv.with_extension("json"), json);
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
        self.check_targets()?;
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

    /// Checks every target before anything is written: no target may be a
    /// folder, no folder on the way a file or a dangling link.
    fn check_targets(&self) -> Result<()> {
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
                if dangling(dir) {
                    return Err(blocked(
                        dir,
                        "is a link to something that does not exist, expected a folder for the outputs",
                    ));
                }
            }
        }
        Ok(())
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

impl Outputs {
    /// Writes the set as the whole of the folder `dir`, replacing what it
    /// held: every file is written into a new folder beside it
    /// (`.NAME.gridnav-new`), which then takes `dir`'s place by a rename;
    /// the old folder, renamed aside first (`.NAME.gridnav-old`), is then
    /// removed. Nothing of the old folder survives beside the new files,
    /// and on an error the old folder is back and the new one gone. Every
    /// path must lie under `dir`.
    ///
    /// # Errors
    /// [`Error::Io`] naming the folder or file that could not be written.
    pub fn replace_folder(&self, dir: &Path) -> Result<()> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| Error::Io { path, source }
        };
        let (new, old) = beside(dir)?;
        for stale in [&new, &old] {
            if stale.symlink_metadata().is_ok() {
                remove_any(stale).map_err(io(stale))?;
            }
        }
        std::fs::create_dir(&new).map_err(io(&new))?;
        let staged = self.files.iter().try_for_each(|(path, bytes)| {
            let rel = path.strip_prefix(dir).map_err(|_| Error::Io {
                path: path.clone(),
                source: std::io::Error::other(format!("is not under {}", dir.display())),
            })?;
            let target = new.join(rel);
            if let Some(parent) = target.parent() {
                std::fs::create_dir_all(parent).map_err(io(path))?;
            }
            std::fs::write(&target, bytes).map_err(io(path))
        });
        if let Err(e) = staged {
            let _ = std::fs::remove_dir_all(&new);
            return Err(e);
        }
        let had = dir.symlink_metadata().is_ok();
        if had && let Err(e) = std::fs::rename(dir, &old) {
            let _ = std::fs::remove_dir_all(&new);
            return Err(io(dir)(e));
        }
        if let Err(e) = std::fs::rename(&new, dir) {
            if had {
                let _ = std::fs::rename(&old, dir);
            }
            let _ = std::fs::remove_dir_all(&new);
            return Err(io(dir)(e));
        }
        if had {
            remove_any(&old).map_err(io(&old))?;
        }
        Ok(())
    }
}

/// The folders beside `dir` that [`Outputs::replace_folder`] stages the
/// new files in and moves the old ones to.
pub(crate) fn beside(dir: &Path) -> Result<(PathBuf, PathBuf)> {
    let name = dir
        .file_name()
        .filter(|n| !n.is_empty() && *n != "." && *n != "..")
        .ok_or_else(|| Error::Io {
            path: dir.to_path_buf(),
            source: std::io::Error::other(
                "does not name a folder of its own (a main job replaces its folder whole): give a folder's name, such as out",
            ),
        })?;
    let parent = dir.parent().filter(|p| !p.as_os_str().is_empty());
    let at = |suffix: &str| {
        let mut n = std::ffi::OsString::from(".");
        n.push(name);
        n.push(suffix);
        parent.map_or_else(|| PathBuf::from(&n), |p| p.join(&n))
    };
    Ok((at(".gridnav-new"), at(".gridnav-old")))
}

/// Removes a file, a link or a folder with everything in it.
fn remove_any(path: &Path) -> std::io::Result<()> {
    if path.symlink_metadata()?.is_dir() {
        std::fs::remove_dir_all(path)
    } else {
        std::fs::remove_file(path)
    }
}

/// Whether `path` is a symbolic link to nothing.
pub(crate) fn dangling(path: &Path) -> bool {
    path.symlink_metadata()
        .is_ok_and(|m| m.file_type().is_symlink())
        && !path.exists()
}

/// The temporary file beside `path` that is renamed into it.
fn temp_path(path: &Path) -> PathBuf {
    side_path(path, "tmp")
}

/// `path` with `.suffix` appended: a file beside it.
pub(crate) fn side_path(path: &Path, suffix: &str) -> PathBuf {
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

/// A CSV file's rows as pretty JSON (see [`Outputs::add_json_beside`]).
///
/// # Errors
/// The CSV's or the JSON writer's message.
pub fn csv_to_json(bytes: &[u8]) -> std::result::Result<Vec<u8>, String> {
    use serde_json::{Map, Value};
    let mut r = csv::Reader::from_reader(bytes);
    let head: Vec<String> = r
        .headers()
        .map_err(|e| e.to_string())?
        .iter()
        .map(String::from)
        .collect();
    let rows: Vec<csv::StringRecord> = r
        .records()
        .collect::<std::result::Result<_, _>>()
        .map_err(|e| e.to_string())?;
    // Each column's kind from all its values: numbers, booleans or text.
    let all = |k: usize, f: &dyn Fn(&str) -> bool| {
        rows.iter()
            .map(|row| row.get(k).unwrap_or(""))
            .all(|v| v.is_empty() || f(v))
    };
    let kinds: Vec<u8> = (0..head.len())
        .map(|k| {
            if all(k, &|v| v.parse::<f64>().is_ok_and(f64::is_finite)) {
                b'n'
            } else if all(k, &|v| v == "true" || v == "false") {
                b'b'
            } else {
                b's'
            }
        })
        .collect();
    let out: Vec<Value> = rows
        .iter()
        .map(|row| {
            let mut m = Map::new();
            for (k, name) in head.iter().enumerate() {
                let v = row.get(k).unwrap_or("");
                let value = match (v.is_empty(), kinds[k]) {
                    (true, _) => Value::Null,
                    // Whole numbers as integers (counts), the rest as
                    // floats.
                    (false, b'n') => v
                        .parse::<i64>()
                        .ok()
                        .map(serde_json::Number::from)
                        .or_else(|| v.parse::<f64>().ok().and_then(serde_json::Number::from_f64))
                        .map_or(Value::Null, Value::Number),
                    (false, b'b') => Value::Bool(v == "true"),
                    _ => Value::String(v.to_string()),
                };
                m.insert(name.clone(), value);
            }
            Value::Object(m)
        })
        .collect();
    let mut text = serde_json::to_vec_pretty(&out).map_err(|e| e.to_string())?;
    text.push(b'\n');
    Ok(text)
}
