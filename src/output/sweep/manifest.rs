//! A sweep folder's `sweep.toml`, and shards.

use crate::error::{Error, Result};
use crate::study::sweep::{SweepFile, SweepSpec};
use crate::world::World;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// What a sweep folder is: `sweep.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The world's name.
    pub world: String,
    /// A fingerprint of the world (its every value) and the axes: folders
    /// of different sweeps never mix.
    pub fingerprint: String,
    /// Runs of the whole sweep.
    pub runs: u64,
    /// This folder's slice, `I/N` (`1/1`: the whole sweep).
    pub shard: String,
    /// Whether timing columns are left empty.
    pub no_timing: bool,
    /// The `--world` argument as given (empty: the embedded ds1).
    pub world_arg: String,
    /// The axes, as a spec file writes them.
    pub spec: SweepFile,
}

impl Manifest {
    /// The manifest of `spec` on `world` (`file`: the axes as resolved).
    pub fn new(
        world: &World,
        spec: &SweepSpec,
        file: &SweepFile,
        shard: (u64, u64),
        timing: bool,
        world_arg: Option<&str>,
    ) -> Manifest {
        let mut h = 0xcbf2_9ce4_8422_2325u64;
        // The world's every value but where it was read from and its
        // warnings (which the values make): printed as before the world
        // carried warnings, so older sweep folders still resume.
        let world = World {
            source: String::new(),
            warnings: Vec::new(),
            ..world.clone()
        };
        let values = format!("{world:?}");
        let values = values
            .strip_suffix(", warnings: [] }")
            .map_or(values.clone(), |v| format!("{v} }}"));
        for b in format!("{values}|{spec:?}").bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        Manifest {
            world: world.name.clone(),
            fingerprint: format!("{h:016x}"),
            runs: spec.len(),
            shard: format!("{}/{}", shard.0, shard.1),
            no_timing: !timing,
            world_arg: world_arg.unwrap_or_default().to_string(),
            spec: file.clone(),
        }
    }

    /// The shard as `(I, N)`.
    ///
    /// # Errors
    /// [`Error::Argument`] for anything but `I/N` with 1 <= I <= N.
    pub fn shard(&self) -> Result<(u64, u64)> {
        parse_shard(&self.shard)
    }

    /// Reads `dir/sweep.toml`.
    ///
    /// # Errors
    /// [`Error::Io`], or [`Error::Syntax`] for a file that is no manifest.
    pub fn read(dir: &Path) -> Result<Manifest> {
        let path = dir.join("sweep.toml");
        let text = std::fs::read_to_string(&path).map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })?;
        toml::from_str(&text).map_err(|e| Error::Syntax {
            file: path.display().to_string(),
            message: e.to_string().trim_end().to_string(),
        })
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
