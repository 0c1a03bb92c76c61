//! A sweep's folder: streamed `runs.csv`, resume, the aggregate and page
//! written when the runs end, and the merge of shards.

use super::aggregate::{aggregate, aggregate_csv, aggregate_table};
use super::manifest::{MAPS_FILE, Manifest, WORLD_FILE, pack, shard_len};
use crate::error::{Error, Result};
use crate::output::rows::{SweepRow, row_check};
use crate::output::write::write_atomic;
use crate::study::sweep::SweepSpec;
use crate::world::{World, WorldFiles};
use std::fs::OpenOptions;
use std::io::{Seek, SeekFrom, Write as _};
use std::os::unix::fs::FileExt as _;
use std::path::{Path, PathBuf};

/// How [`SweepFolder::open`] treats a folder that holds the same sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// A sweep: the same sweep's folder is continued (its rows kept).
    Sweep,
    /// `--resume`: the folder must be a sweep's; its rows are kept.
    Resume,
    /// A merge: the same sweep's folder is written again from its first
    /// row.
    Rewrite,
}

/// A sweep folder being written: its `runs.csv` open for appending.
///
/// A sweep that starts a folder (a new one, or with `--force` over another
/// sweep's) is all or nothing: the other sweep's files are moved aside,
/// and unless [`SweepFolder::finish`] succeeds, dropping the folder (an
/// error on the way) removes the new files, puts the old ones back and
/// removes the folders it made. A killed sweep keeps its rows (`--resume`
/// finishes it; the files it replaced stay beside them as `NAME.replaced`
/// until then).
pub struct SweepFolder {
    dir: PathBuf,
    manifest: Manifest,
    writer: csv::Writer<std::fs::File>,
    /// Rows in `runs.csv`.
    pub done: u64,
    /// What dropping the folder undoes (`None` once finished, or for a
    /// resumed folder, whose rows are the same sweep's).
    undo: Option<Undo>,
    /// The folder's lock, held until the folder is dropped.
    lock: FolderLock,
}

/// The files of a sweep folder.
const FOLDER_FILES: [&str; 7] = [
    "runs.csv",
    "aggregate.csv",
    "aggregate.json",
    "sweep.html",
    "sweep.toml",
    WORLD_FILE,
    MAPS_FILE,
];

/// Writes the world's copies into `dir` where they differ: [`WORLD_FILE`],
/// and [`MAPS_FILE`] for a map world (none else).
fn write_world(dir: &Path, world: &WorldFiles) -> Result<()> {
    let put = |name: &str, bytes: &[u8]| -> Result<()> {
        let path = dir.join(name);
        if std::fs::read(&path).ok().as_deref() != Some(bytes) {
            write_atomic(&path, bytes)?;
        }
        Ok(())
    };
    put(WORLD_FILE, &world.world)?;
    if world.maps.is_empty() {
        let _ = std::fs::remove_file(dir.join(MAPS_FILE));
        Ok(())
    } else {
        put(MAPS_FILE, &pack(&world.maps))
    }
}

/// The lock file of a sweep folder: whoever writes the folder (a sweep, a
/// resume, a merge) holds an advisory lock on it, and it records who that
/// is. It is no part of the sweep's files.
pub const LOCK_FILE: &str = "sweep.lock";

/// The lock on a sweep folder, held while it is written (the kernel
/// releases it when its process ends, however it ends).
struct FolderLock {
    /// The lock file, held; the lock goes with it, after `drop`.
    _file: std::fs::File,
    path: PathBuf,
    /// Whether the lock file was there before this writer.
    had_lock: bool,
    /// The folders made for this writer (deepest first).
    made: Vec<PathBuf>,
    /// Whether the writer finished. Unless it did, dropping the lock
    /// removes what the writer made: the lock file (when it was not there
    /// before; removed while still held, so no other writer can have
    /// taken it) and the folders made, if empty.
    finished: bool,
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        if !self.finished {
            if !self.had_lock {
                let _ = std::fs::remove_file(&self.path);
            }
            for d in &self.made {
                let _ = std::fs::remove_dir(d);
            }
        }
    }
}

impl FolderLock {
    /// Takes the lock of `dir` (a folder that exists, the folders `made`
    /// for it deepest first), at once or not at all.
    ///
    /// # Errors
    /// [`Error::Argument`] naming the holder (host, pid, command) when
    /// another process writes the folder; I/O errors.
    fn take(dir: &Path, made: Vec<PathBuf>) -> Result<FolderLock> {
        let path = dir.join(LOCK_FILE);
        let io = |source| Error::Io {
            path: path.clone(),
            source,
        };
        if std::fs::symlink_metadata(&path).is_ok_and(|m| !m.is_file()) {
            return Err(io(std::io::Error::other(
                "is a link or a folder, expected a sweep folder's lock file",
            )));
        }
        let had_lock = path.exists();
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(io)?;
        // A lock on a file another writer has just removed (it had taken
        // it and let it go) locks nothing: the path must still be it.
        let same_file = |file: &std::fs::File| {
            use std::os::unix::fs::MetadataExt as _;
            match (file.metadata(), std::fs::metadata(&path)) {
                (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
                _ => false,
            }
        };
        let locked = file.try_lock();
        let locked = match locked {
            Ok(()) if !same_file(&file) => Err(std::fs::TryLockError::WouldBlock),
            other => other,
        };
        match locked {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                // The holder writes its line just after it locks: a
                // refusal in between waits a moment for it.
                let mut holder = String::new();
                for _ in 0..20 {
                    holder = std::fs::read_to_string(&path).unwrap_or_default();
                    if !holder.trim().is_empty() {
                        break;
                    }
                    std::thread::sleep(std::time::Duration::from_millis(5));
                }
                let holder = holder.trim();
                return Err(Error::argument(
                    "output folder",
                    dir.display(),
                    format!(
                        "a folder no other gridnav is writing; it is held by {} (wait for it to end, or stop it)",
                        if holder.is_empty() {
                            "another process"
                        } else {
                            holder
                        }
                    ),
                ));
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(io(e)),
        }
        let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
            .or_else(|_| std::fs::read_to_string("/etc/hostname"))
            .map_or_else(|_| "an unknown host".to_string(), |h| h.trim().to_string());
        let command: Vec<String> = std::env::args().collect();
        // One write of the whole line, at the start: a refused writer
        // reads the holder whole (or the previous holder's line).
        let line = format!(
            "host {host}, pid {}, command: {}\n",
            std::process::id(),
            command.join(" ")
        );
        file.write_all_at(line.as_bytes(), 0).map_err(io)?;
        file.set_len(line.len() as u64).map_err(io)?;
        Ok(FolderLock {
            _file: file,
            path,
            had_lock,
            made,
            finished: false,
        })
    }
}

/// What a sweep that started a folder undoes when it fails.
#[derive(Default)]
struct Undo {
    /// The other sweep's files it moved aside: (file, where it is now).
    aside: Vec<(PathBuf, PathBuf)>,
    /// The `NAME.replaced` files a killed `--force` sweep left, moved
    /// aside too: (file, where it is now). Gone once this sweep is done,
    /// back if it fails.
    stale: Vec<(PathBuf, PathBuf)>,
}

impl Undo {
    /// Moves the files of a sweep in `dir` aside (the folders made for it
    /// are the lock's to remove). On an error, what was done is undone.
    fn start(dir: &Path) -> Result<Undo> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| Error::Io { path, source }
        };
        // No target may be a folder: refused before anything changes.
        for f in FOLDER_FILES {
            let path = dir.join(f);
            if path.is_dir() {
                return Err(Error::Io {
                    path,
                    source: std::io::Error::other("is a folder, expected a file to write"),
                });
            }
        }
        let mut undo = Undo::default();
        let moved = (|| {
            for f in FOLDER_FILES {
                let left = crate::output::write::side_path(&dir.join(f), "replaced");
                let stale = crate::output::write::side_path(&left, "stale");
                if left.exists() {
                    std::fs::rename(&left, &stale).map_err(io(&left))?;
                    undo.stale.push((left, stale));
                } else if stale.exists() {
                    // An earlier killed --force's, alone: this sweep's to
                    // remove once done.
                    undo.stale.push((left, stale));
                }
            }
            for f in FOLDER_FILES {
                let path = dir.join(f);
                if path.exists() {
                    let old = crate::output::write::side_path(&path, "replaced");
                    std::fs::rename(&path, &old).map_err(io(&path))?;
                    undo.aside.push((path, old));
                }
            }
            Ok(())
        })();
        match moved {
            Ok(()) => Ok(undo),
            Err(e) => {
                // Only the moves made: the files not yet moved are the
                // other sweep's, kept.
                undo.put_back();
                Err(e)
            }
        }
    }

    /// Removes the new files and puts the old ones back.
    fn rollback(&self, dir: &Path) {
        for f in FOLDER_FILES {
            let _ = std::fs::remove_file(dir.join(f));
        }
        self.put_back();
    }

    /// Puts back what was moved aside (only that).
    fn put_back(&self) {
        for (path, old) in self.aside.iter().chain(&self.stale) {
            let _ = std::fs::rename(old, path);
        }
    }

    /// Deletes the files moved aside: the new sweep replaced them.
    fn commit(&self) {
        for (_, old) in self.aside.iter().chain(&self.stale) {
            let _ = std::fs::remove_file(old);
        }
    }
}

impl Drop for SweepFolder {
    fn drop(&mut self) {
        if let Some(undo) = self.undo.take() {
            undo.rollback(&self.dir);
        }
    }
}

/// How many rows a sweep folder's `runs.csv` of shard `(i, n)` of the
/// sweep of hash `sweep_hash` holds and the byte length of its complete
/// lines; the header must be gridnav's and every row the next run of the
/// shard, in order, with its `row_check`.
fn complete_rows(path: &Path, sweep_hash: &str, (i, n): (u64, u64)) -> Result<(u64, u64)> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let end = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |k| k + 1);
    if end == 0 {
        return Ok((0, 0));
    }
    let header = runs_header();
    if !bytes.starts_with(&header) {
        return Err(Error::argument(
            format!("{}:1", path.display()),
            "a changed header",
            "the columns gridnav writes (the file was edited; rerun the sweep with --force)",
        ));
    }
    let mut r = csv::Reader::from_reader(&bytes[..end]);
    let headers = r
        .byte_headers()
        .map_err(|e| Error::Syntax {
            file: path.display().to_string(),
            message: e.to_string(),
        })?
        .clone();
    let mut record = csv::ByteRecord::new();
    let mut k = 0u64;
    // Where the last row gridnav wrote ends: nothing but rows after it.
    let mut written = header.len();
    loop {
        let line = k + 2;
        let syntax = |e: csv::Error| Error::Syntax {
            file: format!("{}:{line}", path.display()),
            message: e.to_string(),
        };
        if !r.read_byte_record(&mut record).map_err(syntax)? {
            break;
        }
        let fields = record.len().saturating_sub(1);
        let check = String::from_utf8_lossy(record.get(fields).unwrap_or_default());
        if check != row_check(sweep_hash, record.iter().take(fields)) {
            return Err(Error::argument(
                format!("{}:{line}: row_check", path.display()),
                check,
                "the check of the row's fields and the sweep (the row was edited or damaged; rerun the sweep with --force)",
            ));
        }
        let row: SweepRow = record.deserialize(Some(&headers)).map_err(syntax)?;
        // The line as gridnav writes it, byte for byte (a field quoted, a
        // line ending or a blank line changed by hand would outlive the
        // resume otherwise).
        let at =
            usize::try_from(record.position().map_or(0, csv::Position::byte)).unwrap_or(usize::MAX);
        let mut again = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        again.serialize(&row).map_err(syntax)?;
        let again = again.into_inner().map_err(|e| Error::Syntax {
            file: path.display().to_string(),
            message: e.to_string(),
        })?;
        if bytes.get(at..at + again.len()) != Some(&again[..]) {
            return Err(Error::argument(
                format!("{}:{line}", path.display()),
                "a line gridnav did not write so (quoting, line ending or a blank line changed)",
                "the row as gridnav writes it: rerun the sweep with --force",
            ));
        }
        written = at + again.len();
        let want = (i - 1) + k * n;
        if row.run != want {
            return Err(Error::argument(
                format!("{}:{line}: run", path.display()),
                row.run,
                format!(
                    "run {want} (the rows of shard {i}/{n} in order, none missing or repeated): the file was edited; rerun the sweep with --force"
                ),
            ));
        }
        k += 1;
    }
    if written != end {
        return Err(Error::argument(
            format!("{}:{}", path.display(), k + 2),
            "a line gridnav did not write (a blank line or text after the rows)",
            "the rows as gridnav writes them: rerun the sweep with --force",
        ));
    }
    Ok((k, end as u64))
}

/// The header line of `runs.csv`, written when the folder is made, so a
/// shard with no runs still has a CSV with its columns.
fn runs_header() -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    // Serializing a row writes the header first; keep that line only.
    w.serialize(SweepRow::default())
        .expect("a row serializes to memory");
    let bytes = w.into_inner().expect("an in-memory writer flushes");
    let end = bytes
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |i| i + 1);
    bytes[..end].to_vec()
}

impl SweepFolder {
    /// Starts `dir` for `manifest`: a new folder (or, with `force`, one
    /// emptied of another sweep's files), or the same sweep's folder to
    /// resume (`resume`: its finished rows are kept, a torn last line is
    /// cut). With [`Start::Rewrite`] (a merge), the same sweep's folder
    /// is written again from its first row, its old files kept aside until
    /// the new ones are done: a merge repeated, or one killed and run
    /// again, ends with the same files and never appends, and one that
    /// fails leaves the folder as it was.
    ///
    /// # Errors
    /// [`Error::Argument`] for a folder of another sweep (without `force`),
    /// a non-empty folder that is no sweep's, or a resume of a folder with
    /// no manifest; I/O errors.
    pub fn open(
        dir: &Path,
        (manifest, world): (&Manifest, &WorldFiles),
        force: bool,
        start: Start,
    ) -> Result<SweepFolder> {
        let made: Vec<PathBuf> = dir
            .ancestors()
            .take_while(|d| !d.as_os_str().is_empty() && !d.exists())
            .map(Path::to_path_buf)
            .collect();
        if start == Start::Resume && !made.is_empty() {
            return Err(Error::argument(
                "--resume",
                dir.display(),
                "a sweep folder (with sweep.toml)",
            ));
        }
        // The folder exists before anything else, so that its lock can be
        // taken before it is read: one writer at a time. A writer refused
        // the lock touches nothing (the folder is the holder's).
        std::fs::create_dir_all(dir).map_err(|source| Error::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        // Refused or failed, dropping the lock removes what this writer
        // made (see FolderLock).
        let lock = FolderLock::take(dir, made)?;
        Self::open_locked(dir, (manifest, world), (force, start), lock)
    }

    /// The same sweep's folder continued (a resume, or the same sweep run
    /// again): its finished rows kept, a torn last line cut, the world's
    /// copy put back, the files made at the end removed.
    fn continued(
        dir: &Path,
        (manifest, world): (&Manifest, &WorldFiles),
        lock: FolderLock,
    ) -> Result<SweepFolder> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| Error::Io { path, source }
        };
        let runs = dir.join("runs.csv");
        let (done, end) = complete_rows(&runs, &manifest.sweep_hash, manifest.shard()?)?;
        let mut file = OpenOptions::new()
            .append(false)
            .write(true)
            .open(&runs)
            .map_err(io(&runs))?;
        file.set_len(end).map_err(io(&runs))?;
        file.seek(SeekFrom::End(0)).map_err(io(&runs))?;
        if end == 0 {
            file.write_all(&runs_header()).map_err(io(&runs))?;
        }
        // The world's copy, checked against the manifest's hash by
        // the caller: put back as the sweep began it.
        write_world(dir, world)?;
        let _ = std::fs::remove_file(dir.join("aggregate.csv"));
        let _ = std::fs::remove_file(dir.join("aggregate.json"));
        let _ = std::fs::remove_file(dir.join("sweep.html"));
        for f in figure_files(dir) {
            let _ = std::fs::remove_file(f);
        }
        // A killed --force sweep's replaced files: resuming it
        // keeps the new sweep.
        for f in FOLDER_FILES {
            let left = crate::output::write::side_path(&dir.join(f), "replaced");
            let _ = std::fs::remove_file(crate::output::write::side_path(&left, "stale"));
            let _ = std::fs::remove_file(left);
        }
        let writer = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(file);
        Ok(SweepFolder {
            dir: dir.to_path_buf(),
            manifest: manifest.clone(),
            writer,
            done,
            undo: None,
            lock,
        })
    }

    /// [`SweepFolder::open`] once the folder's lock is held.
    fn open_locked(
        dir: &Path,
        (manifest, world): (&Manifest, &WorldFiles),
        (force, start): (bool, Start),
        lock: FolderLock,
    ) -> Result<SweepFolder> {
        let resume = start == Start::Resume;
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| Error::Io { path, source }
        };
        let runs = dir.join("runs.csv");
        let existing = Manifest::read(dir).ok();
        match existing {
            // A merge into the same sweep's folder writes it again, its old
            // files kept aside until it is done (put back if it fails).
            Some(m) if m == *manifest && start == Start::Rewrite => {}
            Some(m) if m == *manifest && (resume || !force) && runs.exists() => {
                return Self::continued(dir, (manifest, world), lock);
            }
            Some(m) if m == *manifest && resume && !runs.exists() => {
                return Err(Error::Io {
                    path: runs,
                    source: std::io::Error::other(
                        "missing: a sweep folder holds its rows there (run the sweep again with --force)",
                    ),
                });
            }
            Some(_) if !force => {
                return Err(Error::argument(
                    "output folder",
                    dir.display(),
                    "a folder of this sweep (or --force to replace another sweep's)",
                ));
            }
            None if resume => {
                return Err(Error::argument(
                    "--resume",
                    dir.display(),
                    "a sweep folder (with sweep.toml)",
                ));
            }
            None if std::fs::read_dir(dir)
                .map_err(io(dir))?
                .any(|e| e.is_ok_and(|e| e.file_name() != LOCK_FILE))
                && !force =>
            {
                return Err(Error::argument(
                    "output folder",
                    dir.display(),
                    "a new or empty folder (or --force)",
                ));
            }
            _ => {}
        }
        let text = manifest.text()?;
        let undo = Undo::start(dir)?;
        let started = write_world(dir, world)
            .and_then(|()| write_atomic(&dir.join("sweep.toml"), text.as_bytes()))
            .and_then(|()| {
                let mut file = std::fs::File::create(&runs).map_err(io(&runs))?;
                file.write_all(&runs_header()).map_err(io(&runs))?;
                Ok(file)
            });
        match started {
            Ok(file) => Ok(SweepFolder {
                dir: dir.to_path_buf(),
                manifest: manifest.clone(),
                writer: csv::WriterBuilder::new()
                    .has_headers(false)
                    .from_writer(file),
                done: 0,
                undo: Some(undo),
                lock,
            }),
            Err(e) => {
                undo.rollback(dir);
                Err(e)
            }
        }
    }

    /// Appends one row and flushes it to the file.
    ///
    /// # Errors
    /// I/O errors.
    pub fn push(&mut self, row: &SweepRow) -> Result<()> {
        let path = self.dir.join("runs.csv");
        self.writer.serialize(row).map_err(|e| Error::Io {
            path: path.clone(),
            source: std::io::Error::other(e.to_string()),
        })?;
        self.writer
            .flush()
            .map_err(|source| Error::Io { path, source })?;
        self.done += 1;
        Ok(())
    }

    /// Writes `aggregate.csv`, `sweep.html` and its figures (with `png`, a
    /// PNG beside each) from `runs.csv` and returns the printed table; a
    /// sweep that started its folder is then kept (see [`SweepFolder`]).
    ///
    /// # Errors
    /// I/O and CSV errors (the folder is then put back as it was).
    pub fn finish(mut self, spec: &SweepSpec, world: &World, png: bool) -> Result<String> {
        let path = self.dir.join("runs.csv");
        self.writer.flush().map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })?;
        let info = crate::output::sweep::page::SweepInfo {
            world,
            manifest: &self.manifest,
            spec,
            dir: &self.dir,
        };
        let table = write_aggregate(&info, png)?;
        // Done: the files replaced go, and dropping undoes nothing; the
        // lock file stays, naming the last writer.
        if let Some(undo) = self.undo.take() {
            undo.commit();
        }
        self.lock.finished = true;
        Ok(table)
    }
}

/// The figure files of a sweep folder: `figure-N.svg` and `figure-N.png`.
fn figure_files(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut out: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .and_then(|n| n.strip_prefix("figure-"))
                .and_then(|n| n.strip_suffix(".svg").or_else(|| n.strip_suffix(".png")))
                .is_some_and(|k| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()))
        })
        .collect();
    out.sort();
    out
}

/// Writes `aggregate.csv`, `sweep.html` and its figures (`figure-N.svg`,
/// with `png` a `figure-N.png` beside each) in `info.dir` from its
/// `runs.csv`, all or nothing; figure files of an earlier sweep there that
/// these do not replace are removed. Returns the table to print.
///
/// # Errors
/// I/O and CSV errors.
pub fn write_aggregate(
    info: &crate::output::sweep::page::SweepInfo<'_>,
    png: bool,
) -> Result<String> {
    let dir = info.dir;
    let path = dir.join("runs.csv");
    let reader = csv::Reader::from_path(&path).map_err(|e| Error::Syntax {
        file: path.display().to_string(),
        message: e.to_string(),
    })?;
    let rows = reader.into_deserialize::<SweepRow>().map(|row| {
        row.map_err(|e| Error::Syntax {
            file: path.display().to_string(),
            message: e.to_string(),
        })
    });
    let agg = aggregate(rows, info.spec)?;
    let mut out = crate::output::write::Outputs::new();
    out.add(dir.join("aggregate.csv"), aggregate_csv(&agg)?);
    if info.manifest.json {
        out.add_json_beside(&dir.join("aggregate.csv"))?;
    } else {
        let _ = std::fs::remove_file(dir.join("aggregate.json"));
    }
    crate::output::sweep::page::add_page(&mut out, info, &agg)?;
    if png {
        out.add_pngs()?;
    }
    let stale: Vec<PathBuf> = figure_files(dir)
        .into_iter()
        .filter(|f| out.paths().all(|p| p != f))
        .collect();
    out.write()?;
    for f in stale {
        let _ = std::fs::remove_file(f);
    }
    Ok(aggregate_table(&agg, info.world.robot.radius))
}

/// The shard folders `dirs` (their `manifests`) in shard order: every
/// slice of `first`'s sweep once.
///
/// # Errors
/// [`Error::Argument`] for a folder of another sweep or another shard
/// count, a slice given twice or missing.
fn shards_in_order(
    dirs: &[PathBuf],
    manifests: &[Manifest],
    first: &Manifest,
) -> Result<Vec<PathBuf>> {
    let (_, n) = first.shard()?;
    // Every slice once: as many folders as slices, each its own.
    let mut seen: std::collections::BTreeMap<u64, PathBuf> = std::collections::BTreeMap::new();
    for (m, d) in manifests.iter().zip(dirs) {
        if m.sweep_hash != first.sweep_hash {
            let differs = first
                .checks
                .iter()
                .find(|(k, v)| m.checks.get(*k) != Some(v))
                .map_or_else(|| "sweep_hash".to_string(), |(k, _)| k.clone());
            return Err(Error::argument(
                "shard folder",
                d.display(),
                format!(
                    "a shard of the same sweep as {} (its {differs} differs)",
                    dirs[0].display()
                ),
            ));
        }
        let (i, ni) = m.shard()?;
        if ni != n {
            return Err(Error::argument(
                "shard folder",
                d.display(),
                format!("a shard of {n}"),
            ));
        }
        if let Some(other) = seen.insert(i, d.clone()) {
            return Err(Error::argument(
                "shard folder",
                d.display(),
                format!(
                    "a slice not given twice (shard {i}/{n} is also {})",
                    other.display()
                ),
            ));
        }
    }
    if let Some(i) = (1..=n).find(|i| !seen.contains_key(i)) {
        return Err(Error::argument(
            "merge",
            format!("shard {i}/{n}"),
            "every shard's folder",
        ));
    }
    Ok(seen.into_values().collect())
}

/// Merges shard folders `dirs` of one sweep into `out`: exactly the files
/// the unsharded sweep writes (with `png`, its figures' PNGs too), on the
/// world the shards carry (`given`, a world and its files, when the
/// same). Returns the printed aggregate.
///
/// # Errors
/// [`Error::Argument`] for folders of different sweeps, missing,
/// duplicate or unfinished shards, a row or a manifest changed since its
/// sweep wrote it, a given world of other bytes; I/O and CSV errors.
pub fn merge(
    out: &Path,
    dirs: &[PathBuf],
    given: Option<(&World, &WorldFiles)>,
    force: bool,
    (png, json): (bool, bool),
) -> Result<String> {
    let manifests = dirs
        .iter()
        .map(|d| Manifest::read(d))
        .collect::<Result<Vec<_>>>()?;
    let Some(first) = manifests.first() else {
        return Err(Error::argument(
            "merge",
            "no folder",
            "one shard folder or more",
        ));
    };
    let (_, n) = first.shard()?;
    let seen = shards_in_order(dirs, &manifests, first)?;
    let (world, world_files) = first.world_of(&seen[0], given)?;
    for (m, d) in manifests.iter().zip(dirs).skip(1) {
        // Each shard's own copy is its sweep's world too.
        m.world_copy(d)?;
    }
    let spec = first.spec.resolve(&world)?;
    let mut files: Vec<(
        PathBuf,
        csv::DeserializeRecordsIntoIter<std::fs::File, SweepRow>,
    )> = Vec::new();
    for (i, d) in seen.iter().enumerate() {
        let path = d.join("runs.csv");
        let (rows, _) = complete_rows(&path, &first.sweep_hash, (i as u64 + 1, n))?;
        let want = shard_len(first.runs, (i as u64 + 1, n));
        if rows != want {
            return Err(Error::argument(
                "shard folder",
                d.display(),
                format!("a finished shard ({want} runs; it has {rows}: resume it first)"),
            ));
        }
        let r = csv::Reader::from_path(&path).map_err(|e| Error::Syntax {
            file: path.display().to_string(),
            message: e.to_string(),
        })?;
        files.push((path, r.into_deserialize()));
    }
    // The merged folder is none of its shards (it would be emptied before
    // it is read).
    if let Ok(target) = out.canonicalize()
        && let Some(d) = dirs
            .iter()
            .find(|d| d.canonicalize().is_ok_and(|d| d == target))
    {
        return Err(Error::argument(
            "merge",
            out.display(),
            format!(
                "an output folder other than the shard folders ({} is one)",
                d.display()
            ),
        ));
    }
    // The PNGs as the shards' manifest records them (or asked for now).
    let png = png || first.png;
    let manifest = first.for_shard((1, 1), (png, first.json || json));
    let mut folder = SweepFolder::open(out, (&manifest, &world_files), force, Start::Rewrite)?;
    for index in 0..first.runs {
        let (path, rows) = &mut files[(index % n) as usize];
        let row = rows
            .next()
            .ok_or_else(|| Error::argument("shard", path.display(), "a finished shard"))?
            .map_err(|e| Error::Syntax {
                file: path.display().to_string(),
                message: e.to_string(),
            })?;
        if row.run != index {
            return Err(Error::argument(
                format!("{}: run", path.display()),
                row.run,
                format!("run {index} next (a shard's rows in order)"),
            ));
        }
        folder.push(&row)?;
    }
    folder.finish(&spec, &world, png)
}
