//! Sweeps: the runs of a cartesian product of axes (cases, resolutions,
//! inflations, planners, heuristics, modes, controllers and gains, noise
//! of the reference and of the truth, seeds) over a world, in one fixed
//! order, each a [`RunQuery`] in the world's one physical world.
//!
//! A run's index decides its axis values (mixed radix, the seed fastest),
//! so any slice of the runs (a shard, the rest of an interrupted sweep) is
//! computed without listing the others, and [`run_sweep`] hands the reports
//! over in index order whatever the number of threads.

use std::fmt;
use std::fmt::Write as _;

use super::{Bodies, PlanQuery, RunQuery, RunReport, run_query};
use crate::error::{Error, Result};
use crate::plan::{CostModel, Heuristic, PlannerKind};
use crate::sim::DriveMode;
use crate::world::{ControllerKind, InflationShape, Noise, PhysicsNoise, World};

/// Most runs one sweep may have.
pub const MAX_RUNS: u64 = 10_000_000;

/// The axes of a sweep; every axis has at least one value. `None` in an
/// axis means the world's (or the case's) own value.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// Case names, in order.
    pub cases: Vec<String>,
    /// Planning resolutions, m (`None`: each case's own grid preset).
    pub resolutions: Vec<Option<f64>>,
    /// Inflation radii, m, each held for every case and resolution (`None`:
    /// the case's own grid preset's, for specs built by hand).
    pub inflations: Vec<Option<f64>>,
    /// The inflation shape held with them.
    pub inflation_shape: InflationShape,
    /// Planners.
    pub planners: Vec<PlannerKind>,
    /// Heuristics (`None`: the cost model's tight one).
    pub heuristics: Vec<Option<Heuristic>>,
    /// Drive modes.
    pub modes: Vec<DriveMode>,
    /// Controllers (`None`: the world's).
    pub controllers: Vec<Option<ControllerKind>>,
    /// Gains `kp_v`, `ki_v`, `kp_omega`, `ki_omega` (`None`: the world's).
    pub gains: [Vec<Option<f64>>; 4],
    /// The kinematic reference's noise (`None`: the world's).
    pub noise: Vec<Option<Noise>>,
    /// The truth's noise (`None`: the world's).
    pub physics_noise: Vec<Option<PhysicsNoise>>,
    /// Seeds.
    pub seeds: Vec<u64>,
    /// Which bodies every run drives.
    pub model: Bodies,
    /// The cost model of every plan.
    pub cost_model: CostModel,
}

/// The names of the gain axes, in [`SweepSpec::gains`] order.
pub const GAIN_NAMES: [&str; 4] = ["kp_v", "ki_v", "kp_omega", "ki_omega"];

/// The axes in index order (the seed fastest): a run's column name and the
/// spec key.
const AXES: [(&str, &str); 14] = [
    ("case", "cases"),
    ("resolution", "resolutions"),
    ("inflation", "inflations"),
    ("planner", "planners"),
    ("heuristic", "heuristics"),
    ("mode", "modes"),
    ("controller", "controllers"),
    ("kp_v", "kp_v"),
    ("ki_v", "ki_v"),
    ("kp_omega", "kp_omega"),
    ("ki_omega", "ki_omega"),
    ("noise", "noise"),
    ("physics_noise", "physics_noise"),
    ("seed", "seeds"),
];

/// One run of a sweep: its index and axis values.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// Index in the sweep's order, from 0.
    pub index: u64,
    /// Case name.
    pub case: String,
    /// Planning resolution, m (`None`: the case's grid).
    pub resolution: Option<f64>,
    /// Inflation, m (`None`: the grid's).
    pub inflation: Option<f64>,
    /// Planner.
    pub planner: PlannerKind,
    /// Heuristic (`None`: the tight one).
    pub heuristic: Option<Heuristic>,
    /// Drive mode.
    pub mode: DriveMode,
    /// Controller (`None`: the world's).
    pub controller: Option<ControllerKind>,
    /// Gains (`None`: the world's).
    pub gains: [Option<f64>; 4],
    /// The reference's noise (`None`: the world's).
    pub noise: Option<Noise>,
    /// The truth's noise (`None`: the world's).
    pub physics_noise: Option<PhysicsNoise>,
    /// Seed.
    pub seed: u64,
}

impl SweepSpec {
    /// The sizes of the axes in index order, the seed last (fastest).
    fn radices(&self) -> [usize; 14] {
        [
            self.cases.len(),
            self.resolutions.len(),
            self.inflations.len(),
            self.planners.len(),
            self.heuristics.len(),
            self.modes.len(),
            self.controllers.len(),
            self.gains[0].len(),
            self.gains[1].len(),
            self.gains[2].len(),
            self.gains[3].len(),
            self.noise.len(),
            self.physics_noise.len(),
            self.seeds.len(),
        ]
    }

    /// How many runs.
    pub fn len(&self) -> u64 {
        self.radices()
            .iter()
            .fold(1u64, |n, &r| n.saturating_mul(r as u64))
    }

    /// Whether the sweep has no run (an axis is empty).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether the axis named `name` has more than one value (the
    /// aggregate groups by those).
    pub fn varies(&self, name: &str) -> bool {
        AXES.iter()
            .position(|(n, _)| *n == name)
            .is_some_and(|i| self.radices()[i] > 1)
    }

    /// Checks the axes against `world`: none empty, every case known,
    /// resolutions and inflations in their domains, the run count bounded,
    /// and every run's query valid (the first of each case and resolution
    /// is built).
    ///
    /// # Errors
    /// [`Error::Argument`] naming the axis; the query's own errors.
    pub fn validate(&self, world: &World) -> Result<()> {
        for ((_, name), n) in AXES.iter().zip(self.radices()) {
            if n == 0 {
                return Err(Error::argument(
                    format!("sweep {name}"),
                    "an empty list",
                    "at least one value",
                ));
            }
        }
        for c in &self.cases {
            world.case(c)?;
        }
        let extent = world.bounds.width().max(world.bounds.height());
        for r in self.resolutions.iter().flatten() {
            if !(r.is_finite() && *r > 0.0 && *r <= extent) {
                return Err(Error::argument(
                    "sweep resolutions",
                    r,
                    format!("cell sizes > 0 m and at most the world's extent ({extent} m)"),
                ));
            }
        }
        let n = self.len();
        if n > MAX_RUNS {
            return Err(Error::argument(
                "sweep size",
                format!("{n} runs"),
                format!("at most {MAX_RUNS} runs (fewer values on some axis)"),
            ));
        }
        self.check_distinct()?;
        for i in self.inflations.iter().flatten() {
            if !(i.is_finite() && *i >= 0.0) {
                return Err(Error::argument("sweep inflations", i, "radii >= 0 m"));
            }
        }
        // Every distinct (case, resolution, inflation) builds its grid once
        // here, so that a bad combination fails before any run.
        for case in &self.cases {
            for &resolution in &self.resolutions {
                for &inflation in &self.inflations {
                    let p = SweepPoint {
                        case: case.clone(),
                        resolution,
                        inflation,
                        ..self.point(0)
                    };
                    let mut q = self.query(world, &p)?;
                    crate::grid::OccupancyGrid::from_world(world, &q.plan.params)?;
                    super::plan::check_events(world, &q.plan, q.control.period)?;
                    for &planner in &self.planners {
                        q.plan.planner = planner;
                        super::plan::check_memory(world, &q.plan)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// Checks that no axis gives a value twice (its runs would count
    /// twice).
    fn check_distinct(&self) -> Result<()> {
        fn dup(name: &str, texts: &[String]) -> Result<()> {
            // A set, not a scan per value: an axis may hold a million seeds.
            let mut seen = std::collections::HashSet::with_capacity(texts.len());
            for t in texts {
                if !seen.insert(t) {
                    return Err(Error::argument(
                        format!("sweep {name}"),
                        t,
                        "each value once",
                    ));
                }
            }
            Ok(())
        }
        fn show<T: fmt::Debug>(v: &[T]) -> Vec<String> {
            v.iter().map(|x| format!("{x:?}")).collect()
        }
        fn shown<T: fmt::Display>(v: &[T]) -> Vec<String> {
            v.iter().map(ToString::to_string).collect()
        }
        fn optional<T: fmt::Display>(v: &[Option<T>]) -> Vec<String> {
            v.iter()
                .map(|x| {
                    x.as_ref()
                        .map_or_else(|| "the default".to_string(), ToString::to_string)
                })
                .collect()
        }
        dup("cases", &self.cases)?;
        dup("resolutions", &show(&self.resolutions))?;
        dup("inflations", &show(&self.inflations))?;
        dup("planners", &shown(&self.planners))?;
        dup("heuristics", &optional(&self.heuristics))?;
        dup("modes", &shown(&self.modes))?;
        dup("controllers", &optional(&self.controllers))?;
        for (g, name) in self.gains.iter().zip(GAIN_NAMES) {
            let values: Vec<String> = g
                .iter()
                .map(|v| v.map_or_else(|| "the world's value".to_string(), |v| v.to_string()))
                .collect();
            dup(name, &values)?;
        }
        dup("noise", &show(&self.noise))?;
        dup("physics_noise", &show(&self.physics_noise))?;
        dup("seeds", &show(&self.seeds))
    }

    /// The run at `index` (< [`SweepSpec::len`]).
    pub fn point(&self, index: u64) -> SweepPoint {
        let r = self.radices();
        let mut digits = [0usize; 14];
        let mut rest = index;
        for k in (0..14).rev() {
            let n = r[k].max(1) as u64;
            digits[k] = (rest % n) as usize;
            rest /= n;
        }
        SweepPoint {
            index,
            case: self.cases[digits[0]].clone(),
            resolution: self.resolutions[digits[1]],
            inflation: self.inflations[digits[2]],
            planner: self.planners[digits[3]],
            heuristic: self.heuristics[digits[4]],
            mode: self.modes[digits[5]],
            controller: self.controllers[digits[6]],
            gains: [
                self.gains[0][digits[7]],
                self.gains[1][digits[8]],
                self.gains[2][digits[9]],
                self.gains[3][digits[10]],
            ],
            noise: self.noise[digits[11]],
            physics_noise: self.physics_noise[digits[12]],
            seed: self.seeds[digits[13]],
        }
    }

    /// One warning for each held inflation below the robot's radius (see
    /// [`World::margin_warning`]), naming the resolutions it is swept at
    /// (each case's own grid's where the axis keeps them).
    pub fn margin_warnings(&self, world: &World) -> Vec<String> {
        let mut resolutions: Vec<f64> = Vec::new();
        for r in &self.resolutions {
            match r {
                Some(r) => resolutions.push(*r),
                None => resolutions.extend(self.cases.iter().filter_map(|c| {
                    let case = world.case(c).ok()?;
                    Some(world.grid(&case.grid).ok()?.params.resolution)
                })),
            }
        }
        resolutions.sort_by(|a, b| b.total_cmp(a));
        resolutions.dedup();
        self.inflations
            .iter()
            .flatten()
            .filter_map(|&i| world.margin_warning("of the sweep", &resolutions, i))
            .collect()
    }

    /// The run query of `p` on `world`.
    ///
    /// # Errors
    /// As [`RunQuery::for_case`] and the controller's validation.
    pub fn query(&self, world: &World, p: &SweepPoint) -> Result<RunQuery> {
        let mut q = RunQuery::for_case(world, &p.case, None)?;
        let case_params = q.plan.params;
        let mut params = case_params;
        if let Some(r) = p.resolution {
            params.resolution = r;
        }
        if let Some(i) = p.inflation {
            params.inflation = i;
            params.inflation_shape = self.inflation_shape;
        }
        // The case's own preset when the values are its, else a custom grid.
        if params == case_params {
            q.plan.model = self.cost_model;
            q.plan.heuristic = self.cost_model.default_heuristic();
        } else {
            q.plan =
                PlanQuery::between(q.plan.start, q.plan.goal, "custom", params, self.cost_model);
            q.plan.case.clone_from(&p.case);
        }
        if let Some(h) = p.heuristic {
            q.plan.heuristic = h;
        }
        q.plan.set_planner(p.planner);
        q.mode = p.mode;
        if let Some(k) = p.controller {
            q.control.kind = k;
        }
        let c = &mut q.control;
        for (slot, v) in [&mut c.kp_v, &mut c.ki_v, &mut c.kp_omega, &mut c.ki_omega]
            .into_iter()
            .zip(p.gains)
        {
            if let Some(v) = v {
                *slot = v;
            }
        }
        q.control.validate()?;
        if let Some(n) = p.noise {
            q.noise = n;
        }
        if let Some(n) = p.physics_noise {
            q.physics.noise = n;
        }
        q.seed = p.seed;
        q.model = self.model;
        Ok(q)
    }

    /// The `gridnav` command line that runs `p` alone (`world` is the
    /// `--world` argument as given, `None` for the embedded ds1).
    pub fn command(&self, world: Option<&str>, q: &RunQuery, p: &SweepPoint) -> String {
        let mut s = String::from("gridnav");
        if let Some(w) = world {
            let _ = write!(s, " --world {}", shell_word(w));
        }
        let _ = write!(s, " run --case {}", p.case);
        if q.plan.grid == "custom" {
            let _ = write!(
                s,
                " --resolution {} --inflation {} --inflation-shape {}",
                q.plan.params.resolution, q.plan.params.inflation, q.plan.params.inflation_shape
            );
        }
        let _ = write!(
            s,
            " --cost-model {} --planner {} --heuristic {} --mode {} --controller {} --kp-v {} --ki-v {} --kp-omega {} --ki-omega {} --noise {} --physics-noise {} --seed {} --model {}",
            q.plan.model,
            q.plan.planner,
            shell_word(&q.plan.heuristic.to_string()),
            q.mode,
            q.control.kind,
            q.control.kp_v,
            q.control.ki_v,
            q.control.kp_omega,
            q.control.ki_omega,
            q.noise,
            q.physics.noise,
            q.seed,
            q.model
        );
        s
    }
}

/// `s` as one shell word: quoted when it holds anything but letters,
/// digits and `-_./,`.
pub(crate) fn shell_word(s: &str) -> String {
    if s.chars()
        .all(|c| c.is_ascii_alphanumeric() || "-_./,".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

impl fmt::Display for SweepPoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "run {} ({} seed {})", self.index, self.case, self.seed)
    }
}

/// One finished run of a sweep.
#[derive(Debug, Clone)]
pub struct SweepRun {
    /// Its axis values.
    pub point: SweepPoint,
    /// Its query.
    pub query: RunQuery,
    /// What it produced.
    pub report: RunReport,
}

/// `f` of each of `items` on every core, in `items`' order (rayon's one
/// door: the output layer renders its PNG figures with it).
pub fn par_map<T: Sync, U: Send>(items: &[T], f: impl Fn(&T) -> U + Sync + Send) -> Vec<U> {
    use rayon::prelude::*;
    items.par_iter().map(f).collect()
}

/// Runs `queries` in `world` on every core ([`par_map`]): the reports in
/// the queries' order, whatever the number of threads (each run depends on
/// its query and its seed only).
///
/// # Errors
/// The first query's error, in the queries' order.
pub fn run_all(world: &World, queries: &[RunQuery]) -> Result<Vec<RunReport>> {
    par_map(queries, |q| run_query(world, q))
        .into_iter()
        .collect()
}

/// Runs the sweep's runs at `indices` (ascending) on `jobs` threads, turns
/// each into what `keep` makes of it (on the worker: a run's report, with
/// its trajectories, is dropped there), and hands those to `done` in index
/// order as each becomes next. Rows that finish ahead of an earlier run
/// wait in a buffer, and no worker starts a run more than
/// [`WINDOW_PER_THREAD`] a thread ahead of the last one handed over, so
/// memory stays flat.
///
/// # Errors
/// The first run's error (in index order), or `done`'s.
pub fn run_sweep<T: Send>(
    world: &World,
    spec: &SweepSpec,
    indices: impl Iterator<Item = u64> + Send,
    jobs: usize,
    keep: impl Fn(SweepRun) -> T + Sync,
    mut done: impl FnMut(T) -> Result<()>,
) -> Result<()> {
    use std::collections::BTreeMap;
    use std::sync::{Condvar, Mutex, mpsc};

    let jobs = jobs.max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| Error::argument("jobs", jobs, format!("a thread count ({e})")))?;
    let window = WINDOW_PER_THREAD * jobs;
    // Work handed out: (position in the sequence, run index), a window at a
    // time, the runs of each window costliest first (so that no thread is
    // left alone with the slowest runs at the end); and how many results
    // have been handed over, which bounds how far ahead work goes.
    let work = Mutex::new(CostliestFirst {
        inner: indices.enumerate(),
        block: std::collections::VecDeque::new(),
        size: window,
        cost: |i: u64| spec.cost_estimate(world, i),
    });
    let handed = (Mutex::new(0usize), Condvar::new());
    let stop = std::sync::atomic::AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<(usize, Result<T>)>();
    let mut first_error = None;
    pool.in_place_scope(|scope| {
        for _ in 0..jobs {
            let tx = tx.clone();
            let (work, handed, stop, keep) = (&work, &handed, &stop, &keep);
            scope.spawn(move |_| {
                loop {
                    if stop.load(std::sync::atomic::Ordering::Relaxed) {
                        return;
                    }
                    let next = work.lock().map_or(None, |mut w| w.next());
                    let Some((pos, index)) = next else { return };
                    {
                        let (lock, cv) = handed;
                        let mut h = lock
                            .lock()
                            .unwrap_or_else(std::sync::PoisonError::into_inner);
                        while pos >= *h + window && !stop.load(std::sync::atomic::Ordering::Relaxed)
                        {
                            h = cv
                                .wait(h)
                                .unwrap_or_else(std::sync::PoisonError::into_inner);
                        }
                    }
                    let result = (|| {
                        let point = spec.point(index);
                        let query = spec.query(world, &point)?;
                        let report = run_query(world, &query)?;
                        Ok(keep(SweepRun {
                            point,
                            query,
                            report,
                        }))
                    })();
                    if tx.send((pos, result)).is_err() {
                        return;
                    }
                }
            });
        }
        drop(tx);
        // The writer: hands results over in order.
        let mut ahead: BTreeMap<usize, Result<T>> = BTreeMap::new();
        let mut next = 0usize;
        for (pos, result) in &rx {
            ahead.insert(pos, result);
            while let Some(r) = ahead.remove(&next) {
                next += 1;
                {
                    let (lock, cv) = &handed;
                    *lock
                        .lock()
                        .unwrap_or_else(std::sync::PoisonError::into_inner) = next;
                    cv.notify_all();
                }
                if first_error.is_none() {
                    match r {
                        Ok(t) => {
                            if let Err(e) = done(t) {
                                first_error = Some(e);
                            }
                        }
                        Err(e) => first_error = Some(e),
                    }
                    if first_error.is_some() {
                        stop.store(true, std::sync::atomic::Ordering::Relaxed);
                        handed.1.notify_all();
                    }
                }
            }
        }
    });
    first_error.map_or(Ok(()), Err)
}

/// A sequence of `(position, index)` taken `size` at a time, each block
/// costliest first (ties in order).
struct CostliestFirst<I, F> {
    inner: std::iter::Enumerate<I>,
    block: std::collections::VecDeque<(usize, u64)>,
    size: usize,
    cost: F,
}

impl<I: Iterator<Item = u64>, F: Fn(u64) -> f64> Iterator for CostliestFirst<I, F> {
    type Item = (usize, u64);
    fn next(&mut self) -> Option<(usize, u64)> {
        if self.block.is_empty() {
            let mut v: Vec<(f64, usize, u64)> = self
                .inner
                .by_ref()
                .take(self.size)
                .map(|(p, i)| ((self.cost)(i), p, i))
                .collect();
            v.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            self.block = v.into_iter().map(|(_, p, i)| (p, i)).collect();
        }
        self.block.pop_front()
    }
}

impl SweepSpec {
    /// A rough cost of the run at `index`, for scheduling only: the cells
    /// of its planning grid, twice for plan-while-drive (it plans at every
    /// cell).
    pub fn cost_estimate(&self, world: &World, index: u64) -> f64 {
        let p = self.point(index);
        let res = p.resolution.unwrap_or_else(|| {
            world
                .case(&p.case)
                .ok()
                .and_then(|c| world.grid(&c.grid).ok())
                .map_or(1.0, |g| g.params.resolution)
        });
        let cells = world.bounds.width() * world.bounds.height() / (res * res);
        match p.mode {
            DriveMode::PlanWhileDrive => 2.0 * cells,
            DriveMode::PlanThenDrive => cells,
        }
    }
}

/// How many runs a thread may be ahead of the last run handed over.
pub const WINDOW_PER_THREAD: usize = 64;

/// The indices of shard `i` of `n` (1-based) of `total` runs: every run
/// whose index is `i - 1` modulo `n`, from `from` on.
pub fn shard_indices(total: u64, i: u64, n: u64) -> impl Iterator<Item = u64> {
    (i.saturating_sub(1)..total).step_by(usize::try_from(n.max(1)).unwrap_or(usize::MAX))
}

/// A sweep as written: a spec file (`--spec`, TOML) or the flags. Every key
/// is optional; a missing one keeps the world's value (one value).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Case names, or `["all"]` (default).
    pub cases: Option<Vec<String>>,
    /// Planning resolutions, m (default: each case's grid).
    pub resolutions: Option<Vec<f64>>,
    /// Inflation radii, m, each held for every case and resolution
    /// (default: the world's largest preset inflation).
    pub inflations: Option<Vec<f64>>,
    /// The inflation shape, `square` or `disk` (default: that preset's).
    pub inflation_shape: Option<String>,
    /// Planner names (default: offline).
    pub planners: Option<Vec<String>>,
    /// Heuristics (default: the cost model's tight one).
    pub heuristics: Option<Vec<String>>,
    /// Drive modes (default: plan-then-drive).
    pub modes: Option<Vec<String>>,
    /// Controllers, `p`, `pi` or `course-pi` (default: the world's).
    pub controllers: Option<Vec<String>>,
    /// Gain `kp_v` values (default: the world's).
    pub kp_v: Option<Vec<f64>>,
    /// Gain `ki_v` values.
    pub ki_v: Option<Vec<f64>>,
    /// Gain `kp_omega` values.
    pub kp_omega: Option<Vec<f64>>,
    /// Gain `ki_omega` values.
    pub ki_omega: Option<Vec<f64>>,
    /// The reference's noise, as `--noise` takes it (default: the world's).
    pub noise: Option<Vec<String>>,
    /// The truth's noise, as `--physics-noise` takes it (default: the
    /// world's).
    pub physics_noise: Option<Vec<String>>,
    /// Seeds: a range `"A..B"` (both included) or a list (default: 1).
    pub seeds: Option<Seeds>,
    /// `physics`, `kinematic` or `both` (default: both).
    pub model: Option<String>,
    /// `course` or `octile` (default: course).
    pub cost_model: Option<String>,
}

/// Seeds as written: a range `"A..B"` or a list.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum Seeds {
    /// `"A..B"`, both ends included.
    Range(String),
    /// The seeds themselves.
    List(Vec<u64>),
}

impl<'de> serde::Deserialize<'de> for Seeds {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Seeds, D::Error> {
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = Seeds;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a range \"A..B\" or a list of seeds such as [1, 2, 3]")
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> std::result::Result<Seeds, E> {
                Ok(Seeds::Range(s.to_string()))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> std::result::Result<Seeds, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<u64>()? {
                    v.push(x);
                }
                Ok(Seeds::List(v))
            }
        }
        d.deserialize_any(Visit)
    }
}

impl Seeds {
    /// Seeds as a flag gives them: `A..B`, or a comma list.
    ///
    /// # Errors
    /// [`Error::Argument`] for a list item that is no seed.
    pub fn parse(s: &str) -> Result<Seeds> {
        if s.contains("..") {
            return Ok(Seeds::Range(s.to_string()));
        }
        s.split(',')
            .map(|x| x.trim().parse::<u64>())
            .collect::<std::result::Result<Vec<_>, _>>()
            .map(Seeds::List)
            .map_err(|_| Error::argument("seeds", s, "A..B or a comma list of seeds"))
    }

    /// The seeds, in order.
    ///
    /// # Errors
    /// [`Error::Argument`] for a malformed or inverted range, or an empty
    /// one.
    pub fn values(&self) -> Result<Vec<u64>> {
        let bad = |s: &str| {
            Error::argument(
                "sweep seeds",
                s,
                format!(
                    "a range A..B (A <= B, both included, fewer than {MAX_RUNS} seeds) or a list of seeds"
                ),
            )
        };
        match self {
            Seeds::List(v) => Ok(v.clone()),
            Seeds::Range(s) => {
                let (a, b) = s.split_once("..").ok_or_else(|| bad(s))?;
                let a: u64 = a.trim().parse().map_err(|_| bad(s))?;
                let b: u64 = b.trim().parse().map_err(|_| bad(s))?;
                if a > b || b - a >= MAX_RUNS {
                    return Err(bad(s));
                }
                Ok((a..=b).collect())
            }
        }
    }
}

/// The values of a list key: `default` when the key is absent, an error
/// naming the key for an empty list or a value `parse` refuses.
fn each<T>(
    key: &str,
    v: Option<&[String]>,
    default: Vec<T>,
    parse: impl Fn(&str) -> Result<T>,
) -> Result<Vec<T>> {
    match v {
        None => Ok(default),
        Some([]) => Err(Error::argument(
            format!("sweep {key}"),
            "an empty list",
            "at least one value",
        )),
        Some(list) => list
            .iter()
            .map(|s| {
                parse(s.trim()).map_err(|e| match e {
                    Error::Argument {
                        value, expected, ..
                    } => Error::argument(format!("sweep {key}"), value, expected),
                    other => other,
                })
            })
            .collect(),
    }
}

/// The values of a number list key (`[None]`: the world's, when absent).
fn numbers(key: &str, v: Option<&[f64]>) -> Result<Vec<Option<f64>>> {
    match v {
        None => Ok(vec![None]),
        Some([]) => Err(Error::argument(
            format!("sweep {key}"),
            "an empty list",
            "at least one value",
        )),
        Some(list) => Ok(list.iter().map(|&x| Some(x)).collect()),
    }
}

impl SweepFile {
    /// Reads a spec file; `label` names it in errors.
    ///
    /// # Errors
    /// [`Error::Syntax`] for malformed TOML or an unknown key (the message
    /// names it, with its line).
    pub fn parse(text: &str, label: &str) -> Result<SweepFile> {
        toml::from_str(text).map_err(|e| Error::Syntax {
            file: label.to_string(),
            message: e.to_string().trim_end().to_string(),
        })
    }

    /// This file with `other`'s keys where `other` has them.
    #[must_use]
    pub fn overridden_by(&self, other: &SweepFile) -> SweepFile {
        macro_rules! pick {
            ($($k:ident),*) => {
                SweepFile { $($k: other.$k.clone().or_else(|| self.$k.clone())),* }
            };
        }
        pick!(
            cases,
            resolutions,
            inflations,
            inflation_shape,
            planners,
            heuristics,
            modes,
            controllers,
            kp_v,
            ki_v,
            kp_omega,
            ki_omega,
            noise,
            physics_noise,
            seeds,
            model,
            cost_model
        )
    }

    /// The sweep these keys describe on `world`.
    ///
    /// # Errors
    /// [`Error::Argument`] naming the key and the bad value, or an empty
    /// list.
    pub fn resolve(&self, world: &World) -> Result<SweepSpec> {
        let cases = match &self.cases {
            Some(list) if list.len() == 1 && list[0] == "all" => {
                world.cases.iter().map(|c| c.name.clone()).collect()
            }
            None => world.cases.iter().map(|c| c.name.clone()).collect(),
            Some(_) => each("cases", self.cases.as_deref(), Vec::new(), |s| {
                world.case(s).map(|c| c.name.clone())
            })?,
        };
        let cost_model = match &self.cost_model {
            Some(s) => s.parse()?,
            None => CostModel::Course,
        };
        let seeds = match &self.seeds {
            Some(s) => s.values()?,
            None => vec![1],
        };
        if seeds.is_empty() {
            return Err(Error::argument(
                "sweep seeds",
                "an empty list",
                "at least one seed",
            ));
        }
        // The planning margin is held in metres: one inflation and shape for
        // every case and resolution, by default the world's largest.
        let widest = world
            .grids
            .iter()
            .map(|g| g.params)
            .reduce(|a, b| if b.inflation > a.inflation { b } else { a })
            .unwrap_or_default();
        let inflations = match self.inflations.as_deref() {
            None => vec![Some(widest.inflation)],
            given => numbers("inflations", given)?,
        };
        let inflation_shape = match &self.inflation_shape {
            Some(s) => s.parse()?,
            None => widest.inflation_shape,
        };
        let spec = SweepSpec {
            cases,
            resolutions: numbers("resolutions", self.resolutions.as_deref())?,
            inflations,
            inflation_shape,
            planners: each(
                "planners",
                self.planners.as_deref(),
                vec![PlannerKind::Offline],
                str::parse,
            )?,
            heuristics: each("heuristics", self.heuristics.as_deref(), vec![None], |s| {
                s.parse().map(Some)
            })?,
            modes: each(
                "modes",
                self.modes.as_deref(),
                vec![DriveMode::PlanThenDrive],
                str::parse,
            )?,
            controllers: each(
                "controllers",
                self.controllers.as_deref(),
                vec![None],
                |s| s.parse().map(Some),
            )?,
            gains: [
                numbers("kp_v", self.kp_v.as_deref())?,
                numbers("ki_v", self.ki_v.as_deref())?,
                numbers("kp_omega", self.kp_omega.as_deref())?,
                numbers("ki_omega", self.ki_omega.as_deref())?,
            ],
            noise: each("noise", self.noise.as_deref(), vec![None], |s| {
                Noise::parse(s, "noise").map(Some)
            })?,
            physics_noise: each(
                "physics_noise",
                self.physics_noise.as_deref(),
                vec![None],
                |s| PhysicsNoise::parse(s, "physics_noise").map(Some),
            )?,
            seeds,
            model: match &self.model {
                Some(s) => s.parse()?,
                None => Bodies::Both,
            },
            cost_model,
        };
        spec.validate(world)?;
        Ok(spec)
    }
}

/// One gain setting of a tuning sweep, with how it did over the world's
/// cases and seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct GainScore {
    /// `p`, `pi` or `course-pi`.
    pub controller: ControllerKind,
    /// The gains `kp_v`, `ki_v`, `kp_omega`, `ki_omega`.
    pub gains: [f64; 4],
    /// Runs.
    pub runs: usize,
    /// Runs reached without a collision.
    pub successes: usize,
    /// Median time to goal over the runs that reached, s (`None`: none did).
    pub time_to_goal: Option<f64>,
    /// Median cross-track RMS, m.
    pub cross_track_rms: f64,
}

impl GainScore {
    /// Success rate.
    pub fn success_rate(&self) -> f64 {
        self.successes as f64 / self.runs.max(1) as f64
    }
}

/// The gains of `spec` (its controller and gain axes) ranked by success
/// rate, then time to goal, then tracking error, each over every other
/// axis value (cases, seeds, ...) of the sweep; the runs on `jobs`
/// threads. Success needs the physics body: a sweep of the kinematic model
/// alone counts none.
///
/// # Errors
/// As [`run_sweep`].
pub fn tune(world: &World, spec: &SweepSpec, jobs: usize) -> Result<Vec<GainScore>> {
    struct Acc {
        score: GainScore,
        times: Vec<f64>,
        tracking: Vec<f64>,
    }
    let mut acc: Vec<Acc> = Vec::new();
    run_sweep(
        world,
        spec,
        0..spec.len(),
        jobs,
        |run| {
            let c = &run.query.control;
            let r = &run.report;
            (
                c.kind,
                [c.kp_v, c.ki_v, c.kp_omega, c.ki_omega],
                // Tuning drives the physics body, which tells collisions.
                r.success() == Some(true),
                r.metrics.time_to_goal,
                r.metrics.cross_track_rms,
            )
        },
        |(kind, gains, ok, time, tracking)| {
            // Gains compare bit for bit: they come from the same axis values.
            let same = |a: &Acc| {
                a.score.controller == kind
                    && a.score.gains.map(f64::to_bits) == gains.map(f64::to_bits)
            };
            let i = if let Some(i) = acc.iter().position(same) {
                i
            } else {
                acc.push(Acc {
                    score: GainScore {
                        controller: kind,
                        gains,
                        runs: 0,
                        successes: 0,
                        time_to_goal: None,
                        cross_track_rms: 0.0,
                    },
                    times: Vec::new(),
                    tracking: Vec::new(),
                });
                acc.len() - 1
            };
            let a = &mut acc[i];
            a.score.runs += 1;
            a.score.successes += usize::from(ok);
            if let Some(t) = time {
                a.times.push(t);
            }
            a.tracking.push(tracking);
            Ok(())
        },
    )?;
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (!v.is_empty()).then(|| {
            let n = v.len();
            if n % 2 == 1 {
                v[n / 2]
            } else {
                f64::midpoint(v[n / 2 - 1], v[n / 2])
            }
        })
    };
    let mut scores: Vec<GainScore> = acc
        .into_iter()
        .map(|mut a| {
            a.score.time_to_goal = median(&mut a.times);
            a.score.cross_track_rms = median(&mut a.tracking).unwrap_or(f64::NAN);
            a.score
        })
        .collect();
    // Success first (more is better), then time (less; none reached last),
    // then tracking (less); ties in declaration order (stable sort).
    scores.sort_by(|a, b| {
        b.successes
            .cmp(&a.successes)
            .then(
                a.time_to_goal
                    .unwrap_or(f64::INFINITY)
                    .total_cmp(&b.time_to_goal.unwrap_or(f64::INFINITY)),
            )
            .then(a.cross_track_rms.total_cmp(&b.cross_track_rms))
    });
    Ok(scores)
}
