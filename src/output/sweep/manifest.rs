//! A sweep folder's `sweep.toml`, and shards.

use crate::error::{Error, Result};
use crate::output::rows::fnv;
use crate::study::sweep::{SweepFile, SweepSpec};
use crate::world::map::MapFile;
use crate::world::{World, WorldFiles};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// The format of the sweep folders this gridnav writes: 3 (`runs.csv`
/// has `scanned`, the cells each planner looked at). Format 2 (before)
/// had the world copied into the folder and every row checked, without
/// `scanned`; format 1 carried neither.
pub const FORMAT: u32 = 3;

/// The copy of the world a sweep folder carries, beside `sweep.toml`.
pub const WORLD_FILE: &str = "world.toml";

/// The copies of the map files a map world reads, beside [`WORLD_FILE`]
/// (absent for a world without a map): for each file, a line
/// `gridnav-map-file NAME LENGTH`, its LENGTH bytes and a newline.
pub const MAPS_FILE: &str = "world-maps.pack";

/// The first word of each file's line in [`MAPS_FILE`].
const PACK_WORD: &str = "gridnav-map-file";

/// The bytes of [`MAPS_FILE`] for `maps` (empty for none).
pub fn pack(maps: &[MapFile]) -> Vec<u8> {
    let mut out = Vec::new();
    for m in maps {
        out.extend_from_slice(format!("{PACK_WORD} {} {}\n", m.name, m.bytes.len()).as_bytes());
        out.extend_from_slice(&m.bytes);
        out.push(b'\n');
    }
    out
}

/// The map files of [`MAPS_FILE`]'s `bytes` (read from `path`).
///
/// # Errors
/// [`Error::Line`] naming the byte's line where the pack is not as
/// [`pack`] writes it.
pub fn unpack(bytes: &[u8], path: &Path) -> Result<Vec<MapFile>> {
    let mut out = Vec::new();
    let mut at = 0;
    let bad = |at: usize, message: &str| Error::Line {
        file: path.display().to_string(),
        line: String::from_utf8_lossy(&bytes[..at.min(bytes.len())])
            .matches('\n')
            .count()
            + 1,
        message: message.to_string(),
    };
    while at < bytes.len() {
        let end = bytes[at..]
            .iter()
            .position(|&b| b == b'\n')
            .map(|n| at + n)
            .ok_or_else(|| bad(at, "a file's line without its newline"))?;
        let line = std::str::from_utf8(&bytes[at..end]).unwrap_or("");
        let mut words = line.rsplitn(3, ' ');
        let (len, name, word) = (words.next(), words.next(), words.next());
        let len: usize = match (word, name, len.and_then(|l| l.parse().ok())) {
            (Some(PACK_WORD), Some(n), Some(len)) if !n.is_empty() => len,
            _ => return Err(bad(at, "expected `gridnav-map-file NAME LENGTH`")),
        };
        let start = end + 1;
        if bytes.len() < start + len + 1 || bytes[start + len] != b'\n' {
            return Err(bad(
                at,
                "a file shorter than its LENGTH, or not ended by a newline",
            ));
        }
        out.push(MapFile {
            name: name.unwrap_or_default().to_string(),
            bytes: bytes[start..start + len].to_vec(),
        });
        at = start + len + 1;
    }
    Ok(out)
}

/// The hash of a world's files: [`fnv`] of the world file's bytes, then
/// (for a map world) of [`MAPS_FILE`]'s.
pub fn world_hash(files: &WorldFiles) -> String {
    let maps = pack(&files.maps);
    fnv(files.world.iter().chain(&maps).copied())
}

/// What a sweep folder is: `sweep.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The folder's format, [`FORMAT`].
    pub format: u32,
    /// The world's name.
    pub world: String,
    /// [`world_hash`] of the world's files (the folder's copies,
    /// [`WORLD_FILE`] and [`MAPS_FILE`]).
    pub world_hash: String,
    /// The sweep's identity: [`fnv`] of its `checks` but the shard's and
    /// `png`'s. Every row's `row_check` includes it; the shards of one
    /// sweep share it.
    pub sweep_hash: String,
    /// Runs of the whole sweep.
    pub runs: u64,
    /// This folder's slice, `I/N` (`1/1`: the whole sweep).
    pub shard: String,
    /// Whether timing columns are left empty.
    pub no_timing: bool,
    /// Whether each figure gets a PNG beside its SVG (`--png`): a resume
    /// and a merge write them again.
    pub png: bool,
    /// Whether `aggregate.json` is written beside `aggregate.csv`
    /// (`--json`): a resume and a merge write it again.
    pub json: bool,
    /// The `--world` argument as given (empty: the embedded ds1); every
    /// row's `command` names it.
    pub world_arg: String,
    /// [`fnv`] of each field as the sweep began (every field above but
    /// `sweep_hash`, and every key of `spec`), so that a field changed
    /// since is named.
    pub checks: std::collections::BTreeMap<String, String>,
    /// The axes, as a spec file writes them.
    pub spec: SweepFile,
}

impl Manifest {
    /// The manifest of `spec` (`file`: the axes as written) on the world
    /// read from `files`.
    pub fn new(
        world: &World,
        files: &WorldFiles,
        (spec, file): (&SweepSpec, &SweepFile),
        shard: (u64, u64),
        (timing, png, json): (bool, bool, bool),
        world_arg: Option<&str>,
    ) -> Manifest {
        let mut m = Manifest {
            format: FORMAT,
            world: world.name.clone(),
            world_hash: world_hash(files),
            sweep_hash: String::new(),
            runs: spec.len(),
            shard: format!("{}/{}", shard.0, shard.1),
            no_timing: !timing,
            png,
            json,
            world_arg: world_arg.unwrap_or_default().to_string(),
            checks: std::collections::BTreeMap::new(),
            // The folder carries the world: its spec names none.
            spec: SweepFile {
                world: None,
                ..file.clone()
            },
        };
        m.checks = m.identity();
        m.sweep_hash = Manifest::hash_of(&m.checks);
        m
    }

    /// This sweep's manifest for shard `shard` with `png` and `json` (a
    /// merge's: `(1, 1)`), its checks made again; the sweep hash is the
    /// same.
    #[must_use]
    pub fn for_shard(&self, shard: (u64, u64), (png, json): (bool, bool)) -> Manifest {
        let mut m = Manifest {
            shard: format!("{}/{}", shard.0, shard.1),
            png,
            json,
            ..self.clone()
        };
        m.checks = m.identity();
        m
    }

    /// The fields checked, each with its [`fnv`].
    fn identity(&self) -> std::collections::BTreeMap<String, String> {
        let mut fields = vec![
            ("format".to_string(), self.format.to_string()),
            ("world".to_string(), self.world.clone()),
            ("world_hash".to_string(), self.world_hash.clone()),
            ("runs".to_string(), self.runs.to_string()),
            ("shard".to_string(), self.shard.clone()),
            ("no_timing".to_string(), self.no_timing.to_string()),
            ("png".to_string(), self.png.to_string()),
            ("json".to_string(), self.json.to_string()),
            ("world_arg".to_string(), self.world_arg.clone()),
            (
                "spec.world".to_string(),
                self.spec.world.clone().unwrap_or_default(),
            ),
        ];
        for k in &crate::study::sweep::KEYS {
            let v = (k.get)(&self.spec).map_or_else(|| "\0absent".into(), |w| format!("{w:?}"));
            fields.push((k.key.to_string(), v));
        }
        fields
            .into_iter()
            .map(|(k, v)| (k, fnv(v.into_bytes())))
            .collect()
    }

    /// The sweep hash of `checks`: all but the shard's, `png`'s and
    /// `json`'s (the shards of one sweep share it).
    fn hash_of(checks: &std::collections::BTreeMap<String, String>) -> String {
        fnv(checks
            .iter()
            .filter(|(k, _)| !matches!(k.as_str(), "shard" | "png" | "json"))
            .flat_map(|(k, v)| [k.as_bytes(), b"=", v.as_bytes(), b";"])
            .flatten()
            .copied())
    }

    /// Checks that the manifest read from `dir` is what its sweep wrote:
    /// each field of its identity as it began, and its sweep hash.
    ///
    /// # Errors
    /// [`Error::Argument`] naming the field that changed.
    fn check(&self, dir: &Path) -> Result<()> {
        let path = dir.join("sweep.toml");
        let now = self.identity();
        for (field, check) in &now {
            if self.checks.get(field) != Some(check) {
                let shown = if crate::study::sweep::KEYS.iter().any(|k| k.key == field) {
                    format!("spec.{field}")
                } else {
                    field.clone()
                };
                return Err(Error::argument(
                    format!("{}: {shown}", path.display()),
                    "changed since the sweep began",
                    "the value the sweep began with (its check in [checks] differs): put it back, or run the sweep again with --force",
                ));
            }
        }
        if self.checks.len() != now.len() || Manifest::hash_of(&self.checks) != self.sweep_hash {
            return Err(Error::argument(
                format!("{}: sweep_hash", path.display()),
                &self.sweep_hash,
                "the hash of its [checks] (sweep.toml was edited): run the sweep again with --force",
            ));
        }
        Ok(())
    }

    /// The world the folder `dir` carries ([`WORLD_FILE`], [`MAPS_FILE`]),
    /// or `given` (a world and its files) when its files are the same;
    /// with those files.
    ///
    /// # Errors
    /// [`Error::Argument`] for a copy changed since the sweep began, or a
    /// given world of other files; the world file's own errors.
    pub fn world_of(
        &self,
        dir: &Path,
        given: Option<(&World, &WorldFiles)>,
    ) -> Result<(World, WorldFiles)> {
        let path = dir.join(WORLD_FILE);
        if let Some((world, files)) = given {
            if world_hash(files) != self.world_hash {
                return Err(Error::argument(
                    "--world",
                    &world.source,
                    format!(
                        "the world the sweep in {} ran on (world_hash {}; this world's files differ): give no --world, the folder carries its world in {}",
                        dir.display(),
                        self.world_hash,
                        path.display()
                    ),
                ));
            }
            return Ok((world.clone(), files.clone()));
        }
        let files = self.world_copy(dir)?;
        let world = World::from_files(&files, &path, &dir.join(MAPS_FILE))?;
        Ok((world, files))
    }

    /// The world's files copied in `dir` ([`WORLD_FILE`], [`MAPS_FILE`]),
    /// checked against `world_hash`.
    ///
    /// # Errors
    /// [`Error::Io`] for a copy that cannot be read, [`Error::Argument`]
    /// for one changed since the sweep began.
    pub fn world_copy(&self, dir: &Path) -> Result<WorldFiles> {
        let read = |name: &str| {
            let path = dir.join(name);
            std::fs::read(&path).map_err(|source| Error::Io { path, source })
        };
        let world = read(WORLD_FILE)?;
        let maps_path = dir.join(MAPS_FILE);
        let maps = if maps_path.exists() {
            unpack(&read(MAPS_FILE)?, &maps_path)?
        } else {
            // A world with a [map] reads its map files from the pack.
            let has_map = std::str::from_utf8(&world)
                .ok()
                .and_then(|t| t.parse::<toml::Table>().ok())
                .is_some_and(|t| t.contains_key("map"));
            if has_map {
                return Err(Error::argument(
                    maps_path.display().to_string(),
                    "missing",
                    format!(
                        "the copies of the map files of the world in {WORLD_FILE} (it has a [map] table): restore the file, or run the sweep again"
                    ),
                ));
            }
            Vec::new()
        };
        let files = WorldFiles { world, maps };
        if world_hash(&files) != self.world_hash {
            return Err(Error::argument(
                dir.join(WORLD_FILE).display().to_string(),
                format!("changed since the sweep began (or {MAPS_FILE} beside it)"),
                format!(
                    "the world the sweep ran on (world_hash {})",
                    self.world_hash
                ),
            ));
        }
        Ok(files)
    }

    /// The shard as `(I, N)`.
    ///
    /// # Errors
    /// [`Error::Argument`] for anything but `I/N` with 1 <= I <= N.
    pub fn shard(&self) -> Result<(u64, u64)> {
        parse_shard(&self.shard)
    }

    /// Reads `dir/sweep.toml` and checks it (see [`FORMAT`]): each field
    /// of the sweep's identity as the sweep began.
    ///
    /// # Errors
    /// [`Error::Io`], [`Error::Syntax`] for a file that is no manifest,
    /// [`Error::Argument`] for a folder of an earlier format (saying how to
    /// go on) or a field changed since the sweep began (naming it).
    pub fn read(dir: &Path) -> Result<Manifest> {
        let path = dir.join("sweep.toml");
        let text = std::fs::read_to_string(&path).map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })?;
        let syntax = |e: toml::de::Error| Error::Syntax {
            file: path.display().to_string(),
            message: e.to_string().trim_end().to_string(),
        };
        let table: toml::Table = toml::from_str(&text).map_err(syntax)?;
        let format = table.get("format");
        if format.and_then(toml::Value::as_integer) != Some(i64::from(FORMAT)) {
            let (value, whose) = match format {
                None => (
                    "none (format 1)".to_string(),
                    "an earlier gridnav, whose folders carry no world and no row checks",
                ),
                Some(f)
                    if f.as_integer()
                        .is_some_and(|f| (1..i64::from(FORMAT)).contains(&f)) =>
                {
                    (
                        f.to_string(),
                        "an earlier gridnav, whose runs.csv has other columns",
                    )
                }
                Some(f) => (f.to_string(), "another gridnav, or edited"),
            };
            return Err(Error::argument(
                format!("{}: format", path.display()),
                value,
                format!(
                    "format {FORMAT} (this folder was written by {whose}): finish or merge it with the gridnav that wrote it, or run the sweep again with this one into a new folder (or over this one with --force)"
                ),
            ));
        }
        let m: Manifest = toml::from_str(&text).map_err(syntax)?;
        m.check(dir)?;
        Ok(m)
    }

    /// The `gridnav sweep` command line that runs this sweep (this shard),
    /// run from the folder the sweep ran in, without its `--out` (which
    /// names the folder, whatever the sweep is).
    pub fn command(&self) -> String {
        use crate::study::sweep::{KEYS, shell_word};
        let mut s = String::from("gridnav");
        if !self.world_arg.is_empty() {
            let _ = write!(s, " --world {}", shell_word(&self.world_arg));
        }
        s.push_str(" sweep");
        for k in &KEYS {
            if let Some(v) = (k.get)(&self.spec) {
                let _ = write!(s, " --{} {}", k.flag(), shell_word(&v.flag_text(k.form)));
            }
        }
        if self.shard != "1/1" {
            let _ = write!(s, " --shard {}", self.shard);
        }
        if self.no_timing {
            s.push_str(" --no-timing");
        }
        s
    }

    pub(crate) fn text(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| Error::Syntax {
            file: "sweep.toml".into(),
            message: e.to_string(),
        })
    }
}

/// Parses `I/N` (1 <= I <= N).
///
/// # Errors
/// [`Error::Argument`] naming the shard.
pub fn parse_shard(s: &str) -> Result<(u64, u64)> {
    let bad = || Error::argument("shard", s, "I/N with 1 <= I <= N, such as 2/8");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let i: u64 = i.trim().parse().map_err(|_| bad())?;
    let n: u64 = n.trim().parse().map_err(|_| bad())?;
    if i == 0 || i > n {
        return Err(bad());
    }
    Ok((i, n))
}

/// The runs of shard `(i, n)` of `total`: how many.
pub fn shard_len(total: u64, (i, n): (u64, u64)) -> u64 {
    if i > total { 0 } else { (total - i) / n + 1 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_runs() {
        for total in [0u64, 1, 7, 30] {
            for n in 1..5u64 {
                let mut all: Vec<u64> = (1..=n)
                    .flat_map(|i| crate::study::sweep::shard_indices(total, i, n))
                    .collect();
                let lens: u64 = (1..=n).map(|i| shard_len(total, (i, n))).sum();
                all.sort_unstable();
                assert_eq!(all, (0..total).collect::<Vec<_>>());
                assert_eq!(lens, total);
            }
        }
        assert!(parse_shard("0/3").is_err() && parse_shard("4/3").is_err());
        assert_eq!(parse_shard("2/3").unwrap(), (2, 3));
    }
}
