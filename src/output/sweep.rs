//! A sweep's folder: `sweep.toml` (what the sweep is: its axes, the world's
//! fingerprint, the shard), `runs.csv` (one row per run, streamed in run
//! order and flushed, so a killed sweep keeps every finished row) and
//! `aggregate.csv` (per resolution and per other axis with more than one
//! value: success rate with a 95 % Wilson interval, median, p10 and p90 of
//! each metric) and `sweep.html` (its figures), written at the end from
//! `runs.csv`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs::OpenOptions;
use std::io::{Seek, SeekFrom, Write as _};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{round_m, run_summary_row, write_atomic};
use crate::error::{Error, Result};
use crate::sim::DriveOutcome;
use crate::study::sweep::{SweepFile, SweepRun, SweepSpec};
use crate::world::World;

/// `runs.csv` of a sweep: one row per run.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct SweepRow {
    /// The run's index in the sweep's order, from 0.
    pub run: u64,
    /// World name.
    pub world: String,
    /// Case name.
    pub case: String,
    /// Grid preset name, or `custom`.
    pub grid: String,
    /// Planning resolution, m.
    pub resolution: f64,
    /// Inflation, m.
    pub inflation: f64,
    /// The planner.
    pub planner: String,
    /// The heuristic.
    pub heuristic: String,
    /// `plan-then-drive` or `plan-while-drive`.
    pub mode: String,
    /// `p`, `pi` or `course-pi`.
    pub controller: String,
    /// Gains.
    pub kp_v: f64,
    /// Gains.
    pub ki_v: f64,
    /// Gains.
    pub kp_omega: f64,
    /// Gains.
    pub ki_omega: f64,
    /// The reference's noise sigmas.
    pub noise: String,
    /// The truth's noise sigmas.
    pub physics_noise: String,
    /// The seed.
    pub seed: u64,
    /// `physics`, `kinematic` or `both`.
    pub model: String,
    /// How the truth's drive ended.
    pub outcome: String,
    /// Why a `stuck` drive stopped: `contact`, `free` or `planner`.
    pub stuck_cause: Option<String>,
    /// Reached without a collision (empty without physics).
    pub success: Option<bool>,
    /// Planning time, ms (plan-then-drive; empty with `--no-timing`).
    pub plan_ms: Option<f64>,
    /// Planning effort: cells expanded (or neighbours evaluated).
    pub expanded: u64,
    /// Cells of the planning grid.
    pub cells: u64,
    /// Bytes of the planner's search buffers, from their sizes (empty for
    /// the online and replanning planners' walks planned then driven).
    pub search_bytes: Option<u64>,
    /// Cost of the planned (or decided) cells.
    pub path_cost: f64,
    /// Length of the planned waypoints, m.
    pub planned_length: f64,
    /// Smallest distance from the waypoints to an occupied planning cell, m.
    pub route_clearance: Option<f64>,
    /// Time to goal, s.
    pub time_to_goal: Option<f64>,
    /// Length driven, m.
    pub path_length: f64,
    /// Collision episodes.
    pub collisions: Option<usize>,
    /// Time in contact, s.
    pub contact_time: Option<f64>,
    /// Smallest clearance, m.
    pub min_clearance: Option<f64>,
    /// RMS cross-track error, m.
    pub cross_track_rms: f64,
    /// Largest cross-track error, m.
    pub cross_track_max: f64,
    /// Mean distance from the body to the reference's path, m.
    pub divergence_spatial_mean: Option<f64>,
    /// Largest such distance, m.
    pub divergence_spatial_max: Option<f64>,
    /// Mean along-track lag of the body behind the reference, s.
    pub divergence_lag_mean: Option<f64>,
    /// Arrival time of the body less the reference's, s.
    pub time_to_goal_diff: Option<f64>,
    /// Wall time of the run, ms (empty with `--no-timing`).
    pub run_ms: Option<f64>,
    /// The `gridnav run` command that reproduces this row.
    pub command: String,
}

/// The row of a finished run; `world_arg` is the `--world` argument as the
/// user gave it.
pub fn sweep_row(
    world: &World,
    spec: &SweepSpec,
    world_arg: Option<&str>,
    run: &SweepRun,
    timing: bool,
) -> SweepRow {
    let r = &run.report;
    let s = run_summary_row(world, r, timing);
    let q = &run.query;
    SweepRow {
        run: run.point.index,
        world: s.world,
        case: s.case,
        grid: s.grid,
        resolution: q.plan.params.resolution,
        inflation: q.plan.params.inflation,
        planner: s.planner,
        heuristic: q.plan.heuristic.to_string(),
        mode: s.mode,
        controller: s.controller,
        kp_v: q.control.kp_v,
        ki_v: q.control.ki_v,
        kp_omega: q.control.kp_omega,
        ki_omega: q.control.ki_omega,
        noise: s.noise,
        physics_noise: q.physics.noise.to_string(),
        seed: q.seed,
        model: s.model,
        outcome: s.outcome,
        stuck_cause: s.stuck_cause,
        success: s.success,
        plan_ms: r
            .plan
            .as_ref()
            .filter(|_| timing)
            .map(|p| super::millis(p.stats.elapsed)),
        expanded: r.effort,
        cells: r.grid.len() as u64,
        search_bytes: r.search_bytes,
        path_cost: s.planned_cost,
        planned_length: s.planned_length,
        route_clearance: s.route_clearance,
        time_to_goal: s.time_to_goal,
        path_length: s.path_length,
        collisions: s.collisions,
        contact_time: s.contact_time,
        min_clearance: s.min_clearance,
        cross_track_rms: s.cross_track_rms,
        cross_track_max: s.cross_track_max,
        divergence_spatial_mean: s.divergence_spatial_mean,
        divergence_spatial_max: s.divergence_spatial_max,
        divergence_lag_mean: s.divergence_lag_mean,
        time_to_goal_diff: s.time_to_goal_diff,
        run_ms: s.run_ms,
        command: spec.command(world_arg, q, &run.point),
    }
}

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
        use crate::study::sweep::{Seeds, shell_word};
        let mut s = String::from("gridnav");
        if !self.world_arg.is_empty() {
            let _ = write!(s, " --world {}", shell_word(&self.world_arg));
        }
        s.push_str(" sweep");
        let f = &self.spec;
        let mut flag = |name: &str, v: Option<String>| {
            if let Some(v) = v {
                let _ = write!(s, " --{name} {}", shell_word(&v));
            }
        };
        let list = |v: &Option<Vec<String>>, sep: &str| v.as_ref().map(|v| v.join(sep));
        let numbers = |v: &Option<Vec<f64>>| {
            v.as_ref()
                .map(|v| v.iter().map(f64::to_string).collect::<Vec<_>>().join(","))
        };
        flag("cases", list(&f.cases, ","));
        flag("resolutions", numbers(&f.resolutions));
        flag("inflations", numbers(&f.inflations));
        flag("planners", list(&f.planners, ","));
        flag("heuristics", list(&f.heuristics, ","));
        flag("modes", list(&f.modes, ","));
        flag("controllers", list(&f.controllers, ","));
        flag("kp-v", numbers(&f.kp_v));
        flag("ki-v", numbers(&f.ki_v));
        flag("kp-omega", numbers(&f.kp_omega));
        flag("ki-omega", numbers(&f.ki_omega));
        flag("noise", list(&f.noise, ";"));
        flag("physics-noise", list(&f.physics_noise, ";"));
        flag(
            "seeds",
            f.seeds.as_ref().map(|seeds| match seeds {
                Seeds::Range(r) => r.clone(),
                Seeds::List(v) => v.iter().map(u64::to_string).collect::<Vec<_>>().join(","),
            }),
        );
        flag("model", f.model.clone());
        flag("cost-model", f.cost_model.clone());
        if self.shard != "1/1" {
            flag("shard", Some(self.shard.clone()));
        }
        if self.no_timing {
            s.push_str(" --no-timing");
        }
        s
    }

    fn text(&self) -> Result<String> {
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
}

/// The files of a sweep folder.
const FOLDER_FILES: [&str; 4] = ["runs.csv", "aggregate.csv", "sweep.html", "sweep.toml"];

/// What a sweep that started a folder undoes when it fails.
#[derive(Default)]
struct Undo {
    /// The folders it made, deepest first.
    made: Vec<PathBuf>,
    /// The other sweep's files it moved aside: (file, where it is now).
    aside: Vec<(PathBuf, PathBuf)>,
}

impl Undo {
    /// Moves the files of a sweep in `dir` aside and makes `dir` (and the
    /// folders above it that are missing). On an error, what was done is
    /// undone.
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
        let mut undo = Undo {
            made: dir
                .ancestors()
                .take_while(|d| !d.as_os_str().is_empty() && !d.exists())
                .map(Path::to_path_buf)
                .collect(),
            aside: Vec::new(),
        };
        let moved = (|| {
            for f in FOLDER_FILES {
                let path = dir.join(f);
                if path.exists() {
                    let old = super::side_path(&path, "replaced");
                    std::fs::rename(&path, &old).map_err(io(&path))?;
                    undo.aside.push((path, old));
                }
            }
            std::fs::create_dir_all(dir).map_err(io(dir))
        })();
        match moved {
            Ok(()) => Ok(undo),
            Err(e) => {
                undo.rollback(dir);
                Err(e)
            }
        }
    }

    /// Removes the new files, puts the old ones back, removes the folders
    /// made.
    fn rollback(&self, dir: &Path) {
        for f in FOLDER_FILES {
            let _ = std::fs::remove_file(dir.join(f));
        }
        for (path, old) in &self.aside {
            let _ = std::fs::rename(old, path);
        }
        for d in &self.made {
            let _ = std::fs::remove_dir(d);
        }
    }

    /// Deletes the files moved aside: the new sweep replaced them.
    fn commit(&self) {
        for (_, old) in &self.aside {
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

/// How many rows a sweep folder's `runs.csv` of shard `(i, n)` holds and
/// the byte length of its complete lines; every row must be the next run
/// of the shard, in order, and parse.
fn complete_rows(path: &Path, (i, n): (u64, u64)) -> Result<(u64, u64)> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let end = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |k| k + 1);
    let mut r = csv::Reader::from_reader(&bytes[..end]);
    let mut k = 0u64;
    for row in r.deserialize::<SweepRow>() {
        let line = k + 2;
        let row = row.map_err(|e| Error::Syntax {
            file: format!("{}:{line}", path.display()),
            message: e.to_string(),
        })?;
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
        if crate::plan::PlannerKind::ALL
            .iter()
            .all(|p| p.as_str() != row.planner)
            || crate::sim::DriveOutcome::ALL
                .iter()
                .all(|o| o.as_str() != row.outcome)
        {
            return Err(Error::argument(
                format!("{}:{line}", path.display()),
                format!("{} / {}", row.planner, row.outcome),
                "a row gridnav wrote (a known planner and outcome)",
            ));
        }
        k += 1;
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
    /// cut).
    ///
    /// # Errors
    /// [`Error::Argument`] for a folder of another sweep (without `force`),
    /// a non-empty folder that is no sweep's, or a resume of a folder with
    /// no manifest; I/O errors.
    pub fn open(dir: &Path, manifest: &Manifest, force: bool, resume: bool) -> Result<SweepFolder> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| Error::Io { path, source }
        };
        let runs = dir.join("runs.csv");
        let existing = Manifest::read(dir).ok();
        match existing {
            Some(m) if m == *manifest && (resume || !force) && runs.exists() => {
                let (done, end) = complete_rows(&runs, manifest.shard()?)?;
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
                let _ = std::fs::remove_file(dir.join("aggregate.csv"));
                let _ = std::fs::remove_file(dir.join("sweep.html"));
                for f in figure_files(dir) {
                    let _ = std::fs::remove_file(f);
                }
                // A killed --force sweep's replaced files: resuming it
                // keeps the new sweep.
                for f in FOLDER_FILES {
                    let _ = std::fs::remove_file(super::side_path(&dir.join(f), "replaced"));
                }
                let writer = csv::WriterBuilder::new()
                    .has_headers(false)
                    .from_writer(file);
                return Ok(SweepFolder {
                    dir: dir.to_path_buf(),
                    manifest: manifest.clone(),
                    writer,
                    done,
                    undo: None,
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
            None if dir.exists()
                && std::fs::read_dir(dir).map_err(io(dir))?.next().is_some()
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
        let started = write_atomic(&dir.join("sweep.toml"), text.as_bytes()).and_then(|()| {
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
        let info = super::sweep_page::SweepInfo {
            world,
            manifest: &self.manifest,
            spec,
            dir: &self.dir,
        };
        let table = write_aggregate(&info, png)?;
        // Done: the files replaced go, and dropping undoes nothing.
        if let Some(undo) = self.undo.take() {
            undo.commit();
        }
        Ok(table)
    }
}

/// `aggregate.csv`: one row per group.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct AggregateRow {
    /// The group's axis values: `resolution`, then each other axis that
    /// varies (`all` where it does not).
    pub resolution: f64,
    /// Case (or `all`).
    pub case: String,
    /// Inflation (or `all`).
    pub inflation: String,
    /// Planner (or `all`).
    pub planner: String,
    /// Heuristic (or `all`).
    pub heuristic: String,
    /// Mode (or `all`).
    pub mode: String,
    /// Controller and gains (or `all`).
    pub controller: String,
    /// The reference's noise (or `all`).
    pub noise: String,
    /// The truth's noise (or `all`).
    pub physics_noise: String,
    /// Runs in the group.
    pub runs: usize,
    /// Successes (reached, no collision).
    pub successes: usize,
    /// Runs that reached the goal, with or without a collision on the way.
    pub reached: usize,
    /// Runs that ended `collided` (`--collisions stop`).
    pub collided: usize,
    /// Runs that ended `stuck`.
    pub stuck: usize,
    /// Runs that ended `timeout`.
    pub timeout: usize,
    /// Runs that ended `no-path`.
    pub no_path: usize,
    /// The smallest inflation of the group's runs, m (not a column: the
    /// page marks a group planned with a margin below the robot's radius).
    #[serde(skip)]
    pub inflation_min: f64,
    /// Success rate.
    pub success_rate: f64,
    /// 95 % Wilson interval of the success rate.
    pub success_low: f64,
    /// Its upper end.
    pub success_high: f64,
    /// Median, p10 and p90 of each metric, as `metric_median`, ... (in
    /// the order of the CSV columns).
    #[serde(skip)]
    pub stats: Vec<(String, Option<f64>)>,
}

/// The outcome columns of `aggregate.csv`, in order, each with the run
/// outcome it counts.
pub const OUTCOME_COLUMNS: [(&str, DriveOutcome); 5] = [
    ("reached", DriveOutcome::Reached),
    ("collided", DriveOutcome::Collided),
    ("stuck", DriveOutcome::Stuck),
    ("timeout", DriveOutcome::Timeout),
    ("no_path", DriveOutcome::NoPath),
];

impl AggregateRow {
    /// The group's runs by outcome, in the order of [`OUTCOME_COLUMNS`];
    /// they sum to `runs`.
    pub fn outcomes(&self) -> [usize; 5] {
        [
            self.reached,
            self.collided,
            self.stuck,
            self.timeout,
            self.no_path,
        ]
    }

    /// Counts one run that ended `outcome`.
    fn count(&mut self, outcome: DriveOutcome) {
        let n = match outcome {
            DriveOutcome::Reached => &mut self.reached,
            DriveOutcome::Collided => &mut self.collided,
            DriveOutcome::Stuck => &mut self.stuck,
            DriveOutcome::Timeout => &mut self.timeout,
            DriveOutcome::NoPath => &mut self.no_path,
        };
        *n += 1;
    }

    /// A metric's statistic by column name.
    pub fn stat(&self, name: &str) -> Option<f64> {
        self.stats
            .iter()
            .find(|(n, _)| n == name)
            .and_then(|(_, v)| *v)
    }
}

/// How a metric is read off a row.
type Metric = fn(&SweepRow) -> Option<f64>;

/// The metrics `aggregate.csv` summarizes.
const METRICS: [(&str, Metric); 16] = [
    ("time_to_goal", |r| r.time_to_goal),
    ("path_length", |r| Some(r.path_length)),
    ("planned_length", |r| Some(r.planned_length)),
    ("path_cost", |r| Some(r.path_cost)),
    ("expanded", |r| Some(r.expanded as f64)),
    ("cells", |r| Some(r.cells as f64)),
    ("search_bytes", |r| r.search_bytes.map(|b| b as f64)),
    ("plan_ms", |r| r.plan_ms),
    ("collisions", |r| r.collisions.map(|c| c as f64)),
    ("contact_time", |r| r.contact_time),
    ("min_clearance", |r| r.min_clearance),
    ("route_clearance", |r| r.route_clearance),
    ("cross_track_rms", |r| Some(r.cross_track_rms)),
    ("cross_track_max", |r| Some(r.cross_track_max)),
    ("divergence_spatial_mean", |r| r.divergence_spatial_mean),
    ("divergence_lag_mean", |r| r.divergence_lag_mean),
];

/// The `q` quantile of sorted `v` (linear between order statistics).
fn quantile(v: &[f64], q: f64) -> f64 {
    let x = q * (v.len() - 1) as f64;
    let (lo, hi) = (x.floor() as usize, x.ceil() as usize);
    v[lo] + (v[hi] - v[lo]) * (x - lo as f64)
}

/// The 95 % Wilson score interval of `k` successes in `n`.
pub fn wilson(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (k as f64, n as f64);
    let z = 1.959_963_984_540_054;
    let p = k / n;
    let d = 1.0 + z * z / n;
    let c = (p + z * z / (2.0 * n)) / d;
    let h = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / d;
    ((c - h).max(0.0), (c + h).min(1.0))
}

/// Groups `rows` by resolution and every other axis of `spec` that varies;
/// a group keeps its counts (runs, successes, runs by outcome) and its
/// metrics' values, not the rows (memory grows by a dozen numbers a run).
///
/// # Errors
/// The rows' own errors; [`Error::Argument`] for a row whose outcome is
/// none of gridnav's.
pub fn aggregate(
    rows: impl Iterator<Item = Result<SweepRow>>,
    spec: &SweepSpec,
) -> Result<Vec<AggregateRow>> {
    struct Group {
        head: AggregateRow,
        values: Vec<Vec<f64>>,
    }
    let pick = |axis: &str, v: &str| {
        if spec.varies(axis) {
            v.to_string()
        } else {
            "all".into()
        }
    };
    let gains_vary = crate::study::sweep::GAIN_NAMES
        .iter()
        .any(|g| spec.varies(g));
    let mut groups: BTreeMap<(String, Vec<String>), Group> = BTreeMap::new();
    for r in rows {
        let r = r?;
        let controller = if gains_vary || spec.varies("controller") {
            format!(
                "{} {} {} {} {}",
                r.controller, r.kp_v, r.ki_v, r.kp_omega, r.ki_omega
            )
        } else {
            "all".into()
        };
        let head = AggregateRow {
            resolution: r.resolution,
            case: pick("case", &r.case),
            inflation: pick("inflation", &r.inflation.to_string()),
            planner: pick("planner", &r.planner),
            heuristic: pick("heuristic", &r.heuristic),
            mode: pick("mode", &r.mode),
            controller,
            noise: pick("noise", &r.noise),
            physics_noise: pick("physics_noise", &r.physics_noise),
            ..AggregateRow::default()
        };
        let key = vec![
            head.case.clone(),
            head.inflation.clone(),
            head.planner.clone(),
            head.heuristic.clone(),
            head.mode.clone(),
            head.controller.clone(),
            head.noise.clone(),
            head.physics_noise.clone(),
        ];
        // Resolutions sort as numbers: a fixed-width key.
        let res = format!("{:020.9}", r.resolution);
        let outcome: DriveOutcome = r.outcome.parse().map_err(|_| {
            Error::argument(
                format!("runs.csv: run {}: outcome", r.run),
                &r.outcome,
                "reached, collided, stuck, timeout or no-path",
            )
        })?;
        let g = groups.entry((res, key)).or_insert_with(|| Group {
            head: AggregateRow {
                inflation_min: f64::INFINITY,
                ..head
            },
            values: vec![Vec::new(); METRICS.len()],
        });
        g.head.runs += 1;
        g.head.count(outcome);
        g.head.inflation_min = g.head.inflation_min.min(r.inflation);
        g.head.successes += usize::from(r.success == Some(true));
        for (k, (_, get)) in METRICS.iter().enumerate() {
            if let Some(x) = get(&r).filter(|x| x.is_finite()) {
                g.values[k].push(x);
            }
        }
    }
    let mut out: Vec<AggregateRow> = groups
        .into_values()
        .map(|mut g| {
            let (n, k) = (g.head.runs, g.head.successes);
            let (lo, hi) = wilson(k, n);
            g.head.success_rate = round_m(k as f64 / n as f64);
            g.head.success_low = round_m(lo);
            g.head.success_high = round_m(hi);
            for ((name, _), v) in METRICS.iter().zip(&mut g.values) {
                v.sort_by(f64::total_cmp);
                for (q, label) in [(0.5, "median"), (0.1, "p10"), (0.9, "p90")] {
                    g.head.stats.push((
                        format!("{name}_{label}"),
                        (!v.is_empty()).then(|| round_m(quantile(v, q))),
                    ));
                }
            }
            g.head
        })
        .collect();
    // Coarse to fine.
    out.sort_by(|a, b| b.resolution.total_cmp(&a.resolution));
    Ok(out)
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
pub fn write_aggregate(info: &super::sweep_page::SweepInfo<'_>, png: bool) -> Result<String> {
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
    let mut out = super::Outputs::new();
    out.add(dir.join("aggregate.csv"), aggregate_csv(&agg)?);
    super::sweep_page::add_page(&mut out, info, &agg)?;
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

/// The columns of `aggregate.csv`, in order.
pub fn aggregate_columns() -> Vec<String> {
    let mut head: Vec<String> = [
        "resolution",
        "case",
        "inflation",
        "planner",
        "heuristic",
        "mode",
        "controller",
        "noise",
        "physics_noise",
        "runs",
        "successes",
    ]
    .map(String::from)
    .into();
    head.extend(OUTCOME_COLUMNS.map(|(c, _)| c.to_string()));
    head.extend(["success_rate", "success_low", "success_high"].map(String::from));
    for (name, _) in METRICS {
        for label in ["median", "p10", "p90"] {
            head.push(format!("{name}_{label}"));
        }
    }
    head
}

/// `aggregate.csv`'s bytes.
///
/// # Errors
/// CSV errors.
pub fn aggregate_csv(agg: &[AggregateRow]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let csv_err = |e: csv::Error| Error::Syntax {
        file: "aggregate.csv".into(),
        message: e.to_string(),
    };
    let head = aggregate_columns();
    w.write_record(&head).map_err(csv_err)?;
    for a in agg {
        let mut rec = vec![
            a.resolution.to_string(),
            a.case.clone(),
            a.inflation.clone(),
            a.planner.clone(),
            a.heuristic.clone(),
            a.mode.clone(),
            a.controller.clone(),
            a.noise.clone(),
            a.physics_noise.clone(),
            a.runs.to_string(),
            a.successes.to_string(),
        ];
        rec.extend(a.outcomes().map(|n| n.to_string()));
        rec.extend([
            a.success_rate.to_string(),
            a.success_low.to_string(),
            a.success_high.to_string(),
        ]);
        rec.extend(
            a.stats
                .iter()
                .map(|(_, v)| v.map_or_else(String::new, |x| x.to_string())),
        );
        w.write_record(&rec).map_err(csv_err)?;
    }
    let bytes = w.into_inner().map_err(|e| Error::Syntax {
        file: "aggregate.csv".into(),
        message: e.to_string(),
    })?;
    Ok(bytes)
}

/// The printed aggregate: one line per group, its runs by outcome
/// (reached/collided/stuck/timeout/no path); a group planned with an
/// inflation below `robot_radius` is marked `*`, with a footnote.
pub fn aggregate_table(agg: &[AggregateRow], robot_radius: f64) -> String {
    // The controller axis is a column only when it varies (it names the
    // gains too).
    let ctrl_width = agg
        .iter()
        .filter(|a| a.controller != "all")
        .map(|a| a.controller.len().max("controller".len()))
        .max();
    let ctrl = |name: &str| ctrl_width.map_or_else(String::new, |w| format!("{name:<w$} "));
    let mut s = ctrl("controller");
    let _ = write!(
        s,
        "{:>11} {:<10} {:>9} {:<10} {:<16} {:>5} {:>19} {:>14} {:>9} {:>9} {:>10}",
        "resolution",
        "case",
        "inflation",
        "planner",
        "mode",
        "runs",
        "success [95% CI]",
        "r/c/s/t/n",
        "time_s",
        "expanded",
        "xtrack_m"
    );
    s.push('\n');
    let f = |a: &AggregateRow, k: &str, d: usize| {
        a.stat(k)
            .map_or_else(|| "-".to_string(), |x| format!("{x:.d$}"))
    };
    let mut marked = false;
    for a in agg {
        let mark = a.inflation_min < robot_radius;
        marked |= mark;
        s += &ctrl(&a.controller);
        let _ = writeln!(
            s,
            "{:>11} {:<10} {:>9} {:<10} {:<16} {:>5} {:>5.1}% [{:>4.1}, {:>5.1}] {:>14} {:>9} {:>9} {:>10}",
            format!("{}{}", a.resolution, if mark { "*" } else { " " }),
            a.case,
            a.inflation,
            a.planner,
            a.mode,
            a.runs,
            100.0 * a.success_rate,
            100.0 * a.success_low,
            100.0 * a.success_high,
            a.outcomes().map(|n| n.to_string()).join("/"),
            f(a, "time_to_goal_median", 1),
            f(a, "expanded_median", 0),
            f(a, "cross_track_rms_median", 4),
        );
    }
    if marked {
        let _ = writeln!(
            s,
            "* planned with an inflation below the robot's radius ({robot_radius} m): the planning margin is smaller than the robot"
        );
    }
    s
}

/// Merges shard folders `dirs` of one sweep into `out`: exactly the files
/// the unsharded sweep writes (with `png`, its figures' PNGs too). Returns
/// the printed aggregate.
///
/// # Errors
/// [`Error::Argument`] for folders of different sweeps, missing,
/// duplicate or unfinished shards; I/O and CSV errors.
pub fn merge(
    out: &Path,
    dirs: &[PathBuf],
    world: &World,
    force: bool,
    png: bool,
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
    let mut seen = vec![None; usize::try_from(n).unwrap_or(usize::MAX).min(1 << 20)];
    for (m, d) in manifests.iter().zip(dirs) {
        if m.fingerprint != first.fingerprint
            || m.runs != first.runs
            || m.no_timing != first.no_timing
        {
            return Err(Error::argument(
                "shard folder",
                d.display(),
                format!("a shard of the same sweep as {}", dirs[0].display()),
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
        let slot = &mut seen[(i - 1) as usize];
        if let Some(other) = slot.replace(d.clone()) {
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
    if let Some(i) = seen.iter().position(Option::is_none) {
        return Err(Error::argument(
            "merge",
            format!("shard {}/{n}", i + 1),
            "every shard's folder",
        ));
    }
    let spec = first.spec.resolve(world)?;
    let mut files: Vec<(
        PathBuf,
        csv::DeserializeRecordsIntoIter<std::fs::File, SweepRow>,
    )> = Vec::new();
    for (i, d) in seen.iter().flatten().enumerate() {
        let path = d.join("runs.csv");
        let (rows, _) = complete_rows(&path, (i as u64 + 1, n))?;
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
    let manifest = Manifest {
        shard: "1/1".into(),
        ..first.clone()
    };
    let mut folder = SweepFolder::open(out, &manifest, force, false)?;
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
    folder.finish(&spec, world, png)
}

/// `tune.csv`: one row per gain setting, best first.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct TuneRow {
    /// Rank, from 1.
    pub rank: usize,
    /// `p`, `pi` or `course-pi`.
    pub controller: String,
    /// Gains.
    pub kp_v: f64,
    /// Gains.
    pub ki_v: f64,
    /// Gains.
    pub kp_omega: f64,
    /// Gains.
    pub ki_omega: f64,
    /// Runs.
    pub runs: usize,
    /// Reached without a collision.
    pub successes: usize,
    /// Success rate.
    pub success_rate: f64,
    /// Median time to goal of the runs that reached, s.
    pub time_to_goal_median: Option<f64>,
    /// Median cross-track RMS, m.
    pub cross_track_rms_median: f64,
}

/// The rows of ranked gain scores.
pub fn tune_rows(scores: &[crate::study::sweep::GainScore]) -> Vec<TuneRow> {
    scores
        .iter()
        .enumerate()
        .map(|(i, s)| TuneRow {
            rank: i + 1,
            controller: s.controller.to_string(),
            kp_v: s.gains[0],
            ki_v: s.gains[1],
            kp_omega: s.gains[2],
            ki_omega: s.gains[3],
            runs: s.runs,
            successes: s.successes,
            success_rate: round_m(s.success_rate()),
            time_to_goal_median: s.time_to_goal.map(round_m),
            cross_track_rms_median: round_m(s.cross_track_rms),
        })
        .collect()
}

/// The ranking as text, the first `most` rows.
pub fn tune_table(rows: &[TuneRow], most: usize) -> String {
    let mut s = format!(
        "{:>4} {:<9} {:>6} {:>6} {:>8} {:>8} {:>5} {:>8} {:>7} {:>9}\n",
        "rank",
        "ctrl",
        "kp_v",
        "ki_v",
        "kp_omega",
        "ki_omega",
        "runs",
        "success",
        "time_s",
        "xtrack_m"
    );
    for r in rows.iter().take(most) {
        let _ = writeln!(
            s,
            "{:>4} {:<9} {:>6} {:>6} {:>8} {:>8} {:>5} {:>7.1}% {:>7} {:>9.4}",
            r.rank,
            r.controller,
            r.kp_v,
            r.ki_v,
            r.kp_omega,
            r.ki_omega,
            r.runs,
            100.0 * r.success_rate,
            r.time_to_goal_median
                .map_or_else(|| "-".to_string(), |t| format!("{t:.2}")),
            r.cross_track_rms_median
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval_is_the_textbook_one() {
        // 8 of 10: 0.4902 to 0.9433 (Wilson 1927, z = 1.96).
        let (lo, hi) = wilson(8, 10);
        assert!(
            (lo - 0.4902).abs() < 1e-4 && (hi - 0.9433).abs() < 1e-4,
            "{lo} {hi}"
        );
        assert_eq!(wilson(0, 0), (0.0, 1.0));
        let (lo, hi) = wilson(10, 10);
        assert!((hi - 1.0).abs() < 1e-12 && lo > 0.69 && lo < 0.73, "{lo}");
    }

    #[test]
    fn quantiles_interpolate() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert!((quantile(&v, 0.5) - 3.0).abs() < 1e-12);
        assert!((quantile(&v, 0.1) - 1.4).abs() < 1e-12);
        assert!((quantile(&[7.0], 0.9) - 7.0).abs() < 1e-12);
    }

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
