//! Sweeps: the runs of a cartesian product of axes (cases, resolutions,
//! inflations, planners, heuristics, modes, controllers and gains, noise
//! of the reference and of the truth, seeds) over a world, in one fixed
//! order, each a [`RunQuery`] in the world's one physical world.
//!
//! A run's index decides its axis values (mixed radix, the seed fastest),
//! so any slice of the runs (a shard, the rest of an interrupted sweep) is
//! computed without listing the others, and [`run_sweep`] hands the reports
//! over in index order whatever the number of threads.

use super::{RunQuery, RunReport, run_query};
use crate::error::{Error, Result};
use crate::sim::DriveMode;
use crate::world::{ControllerKind, World};

mod axes;

pub use self::axes::{
    AXIS_COUNT, AxisPart, Draft, Form, Group, KEYS, Key, MAX_RUNS, RunFlag, SeedList, Seeds,
    SweepFile, SweepPoint, SweepSpec, Written, axes, seeds_text,
};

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
        let res = self.resolutions[p.digit("resolution")].unwrap_or_else(|| {
            world
                .case(self.case_of(&p))
                .ok()
                .and_then(|c| world.grid(&c.grid).ok())
                .map_or(1.0, |g| g.params.resolution)
        });
        let cells = world.bounds.width() * world.bounds.height() / (res * res);
        match self.modes[p.digit("mode")] {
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
/// threads, `tick` called after each (in run order). Success needs the
/// physics body: a sweep of the kinematic model alone counts none.
///
/// # Errors
/// As [`run_sweep`].
pub fn tune(
    world: &World,
    spec: &SweepSpec,
    jobs: usize,
    tick: &dyn Fn(),
) -> Result<Vec<GainScore>> {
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
            tick();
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
