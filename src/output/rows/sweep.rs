//! A sweep's rows: `runs.csv` (one run a row), `aggregate.csv` (runs
//! grouped by their point and case) and the tune table's.

use crate::output::rows::run_summary_row;
use crate::output::write::round_m;
use crate::sim::DriveOutcome;
use crate::study::sweep::{Group, SweepRun, SweepSpec, axes};
use crate::world::World;
use serde::{Deserialize, Serialize};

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
    /// Planning effort: cells expanded (jump points for jps; neighbours
    /// evaluated by the online A*).
    pub expanded: u64,
    /// Cells the planner looked at: jps's jumps' cells; `expanded` for the
    /// planners that go cell by cell (the effort the figures compare).
    pub scanned: u64,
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
    /// [`row_check`] of the row's other fields and the sweep's identity.
    pub row_check: String,
}

/// FNV-1a (64 bits) of `bytes`, as 16 hex digits: the checks of a sweep
/// folder (they find edits and damage, not an attacker).
pub fn fnv(bytes: impl IntoIterator<Item = u8>) -> String {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The check of a `runs.csv` row: [`fnv`] of
/// the sweep's hash (its identity: world, axes, settings; not its shard)
/// and of `fields`, the row's fields as written but its last
/// (`row_check` itself).
pub fn row_check<'a>(sweep_hash: &str, fields: impl Iterator<Item = &'a [u8]>) -> String {
    let mut bytes = sweep_hash.as_bytes().to_vec();
    for f in fields {
        bytes.push(0x1f);
        bytes.extend_from_slice(f);
    }
    fnv(bytes)
}

impl SweepRow {
    /// The row with its `row_check` for the sweep of hash `sweep_hash`.
    ///
    /// # Errors
    /// [`Error::Render`](crate::error::Error) should a row not serialize
    /// (it always does).
    pub fn checked(mut self, sweep_hash: &str) -> crate::error::Result<SweepRow> {
        self.row_check.clear();
        let mut w = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        let render = |e: String| crate::error::Error::Render {
            what: "runs.csv".into(),
            message: e,
        };
        w.serialize(&self).map_err(|e| render(e.to_string()))?;
        let bytes = w.into_inner().map_err(|e| render(e.to_string()))?;
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(&bytes[..]);
        let mut record = csv::ByteRecord::new();
        r.read_byte_record(&mut record)
            .map_err(|e| render(e.to_string()))?;
        let n = record.len().saturating_sub(1);
        self.row_check = row_check(sweep_hash, record.iter().take(n));
        Ok(self)
    }
}

impl SweepRow {
    /// The value of the axis whose column is `column` as the aggregate
    /// groups by it (`None`: no such axis column).
    pub fn axis(&self, column: &str) -> Option<String> {
        Some(match column {
            "case" => self.case.clone(),
            "resolution" => self.resolution.to_string(),
            "inflation" => self.inflation.to_string(),
            "planner" => self.planner.clone(),
            "heuristic" => self.heuristic.clone(),
            "mode" => self.mode.clone(),
            "controller" => self.controller.clone(),
            "kp_v" => self.kp_v.to_string(),
            "ki_v" => self.ki_v.to_string(),
            "kp_omega" => self.kp_omega.to_string(),
            "ki_omega" => self.ki_omega.to_string(),
            "noise" => self.noise.clone(),
            "physics_noise" => self.physics_noise.clone(),
            "seed" => self.seed.to_string(),
            _ => return None,
        })
    }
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
            .map(|p| crate::output::write::millis(p.stats.elapsed)),
        expanded: r.effort,
        scanned: r.scanned,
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
        command: spec.command(world_arg, q),
        // A sweep folder's writer checks the row (SweepRow::checked).
        row_check: String::new(),
    }
}

/// `aggregate.csv`: one row per group.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AggregateRow {
    /// The group's planning resolution, m.
    pub resolution: f64,
    /// The group's value of each of [`group_columns`] (`all` where the
    /// axis does not vary).
    pub groups: Vec<String>,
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
    pub inflation_min: f64,
    /// Success rate over the runs that a physics body judged (`None`
    /// when none did: the kinematic model alone cannot tell a collision).
    pub success_rate: Option<f64>,
    /// 95 % Wilson interval of the success rate.
    pub success_low: Option<f64>,
    /// Its upper end.
    pub success_high: Option<f64>,
    /// Median, p10 and p90 of each metric, as `metric_median`, ... (in
    /// the order of the CSV columns).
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
    pub(crate) fn count(&mut self, outcome: DriveOutcome) {
        let n = match outcome {
            DriveOutcome::Reached => &mut self.reached,
            DriveOutcome::Collided => &mut self.collided,
            DriveOutcome::Stuck => &mut self.stuck,
            DriveOutcome::Timeout => &mut self.timeout,
            DriveOutcome::NoPath => &mut self.no_path,
        };
        *n += 1;
    }

    /// The group's value of the axis whose column is `column` (`all`
    /// where it does not vary or is no group column).
    pub fn group(&self, column: &str) -> &str {
        group_columns()
            .iter()
            .position(|c| *c == column)
            .and_then(|k| self.groups.get(k))
            .map_or("all", String::as_str)
    }

    /// A metric's statistic by column name.
    pub fn stat(&self, name: &str) -> Option<f64> {
        self.stats
            .iter()
            .find(|(n, _)| n == name)
            .and_then(|(_, v)| *v)
    }
}

/// The axes `aggregate.csv` groups by in columns of their own, after
/// `resolution` (which leads): the sweep's axes of [`Group::Own`], in
/// order.
pub fn group_columns() -> &'static [&'static str] {
    static COLUMNS: std::sync::OnceLock<Vec<&'static str>> = std::sync::OnceLock::new();
    COLUMNS.get_or_init(|| {
        axes()
            .filter(|a| a.group == Group::Own)
            .map(|a| a.column)
            .collect()
    })
}

/// The columns of `aggregate.csv`, in order.
pub fn aggregate_columns() -> Vec<String> {
    let mut head: Vec<String> = vec!["resolution".into()];
    head.extend(group_columns().iter().map(ToString::to_string));
    head.extend(["runs", "successes"].map(String::from));
    head.extend(OUTCOME_COLUMNS.map(|(c, _)| c.to_string()));
    head.extend(["success_rate", "success_low", "success_high"].map(String::from));
    for (name, _) in METRICS {
        for label in ["median", "p10", "p90"] {
            head.push(format!("{name}_{label}"));
        }
    }
    head
}

/// How a metric is read off a row.
pub type Metric = fn(&SweepRow) -> Option<f64>;

/// The metrics `aggregate.csv` summarizes.
pub const METRICS: [(&str, Metric); 17] = [
    ("time_to_goal", |r| r.time_to_goal),
    ("path_length", |r| Some(r.path_length)),
    ("planned_length", |r| Some(r.planned_length)),
    ("path_cost", |r| Some(r.path_cost)),
    ("expanded", |r| Some(r.expanded as f64)),
    ("scanned", |r| Some(r.scanned as f64)),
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
