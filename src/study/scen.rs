//! A MovingAI scenario check: a map and its `.scen` file solved under
//! `octile`, each cost held against the stored optimal length.

use std::path::Path;
use std::time::{Duration, Instant};

use super::run::{RunQuery, RunReport, run_query};
use crate::error::{Error, Result};
use crate::geometry::Point2;
use crate::grid::MovingAiMap;
use crate::plan::{
    Algorithm, CostModel, Heuristic, PlannerKind, Scenario, ScenarioOutcome, parse_scenarios,
    solve_scenarios_with,
};
use crate::world::{GridParams, World};

/// What a scenario check found.
#[derive(Debug, Clone)]
pub struct ScenJob {
    /// The scenario file, as named in messages.
    pub label: String,
    /// Every query solved, in file order.
    pub outcomes: Vec<ScenarioOutcome>,
    /// The search that solved them.
    pub algorithm: Algorithm,
    /// Wall time of the solving.
    pub elapsed: Duration,
}

impl ScenJob {
    /// Queries whose cost is not the stored optimal length.
    pub fn mismatched(&self) -> usize {
        self.outcomes.iter().filter(|o| !o.matched).count()
    }
}

/// Solves every `every`-th query of `scen` on `map` with `algorithm` (A*
/// with `heuristic`, or jump point search), calling `tick(done, total)`
/// after each query.
///
/// # Errors
/// [`Error::Io`] for files that cannot be read; the map's and the scenario
/// file's own errors (line and field).
pub fn scen_job(
    (map, scen): (&Path, &Path),
    (every, heuristic, algorithm): (usize, Heuristic, Algorithm),
    tick: &dyn Fn(u64, u64),
) -> Result<ScenJob> {
    let grid = MovingAiMap::load(map)?;
    let label = scen.display().to_string();
    let text = std::fs::read_to_string(scen).map_err(|source| Error::Io {
        path: scen.to_path_buf(),
        source,
    })?;
    let scenarios = parse_scenarios(&text, &label)?;
    let t0 = Instant::now();
    let outcomes = solve_scenarios_with(
        &grid,
        &scenarios,
        (every, heuristic, algorithm),
        &label,
        tick,
    )?;
    Ok(ScenJob {
        label,
        outcomes,
        algorithm,
        elapsed: t0.elapsed(),
    })
}

/// How `scen --drive` drives each query checked: on `world` (a map world
/// whose map is the checked map), planned on its grid preset `grid` under
/// `octile` with `heuristic` and driven offline on the physics body with the kinematic
/// reference beside it, seed `seed`.
#[derive(Debug, Clone, Copy)]
pub struct ScenDriveSetup<'w> {
    /// The world: the map's cells and the robot, control and physics.
    pub world: &'w World,
    /// The planning grid: a preset's name and its parameters.
    pub grid: (&'w str, GridParams),
    /// The planner's heuristic (the check's).
    pub heuristic: Heuristic,
    /// The planner: the check's, `offline` (A*) or `jps`.
    pub planner: PlannerKind,
    /// Seed of every run.
    pub seed: u64,
}

/// The centre of MovingAI cell `(x, y)` (y counted down from the top row)
/// of the map world `world`, m.
///
/// # Errors
/// [`Error::Argument`] for a world without a map, or a cell outside it.
pub fn scen_point(world: &World, (x, y): (u32, u32)) -> Result<Point2> {
    let map = world.map.as_ref().ok_or_else(|| {
        Error::argument(
            "world",
            &world.name,
            "a map world (a MovingAI .map, or a world file whose [map] is one)",
        )
    })?;
    if x >= map.width || y >= map.height {
        return Err(Error::argument(
            "cell",
            format!("({x}, {y})"),
            format!("a cell of the {} x {} map", map.width, map.height),
        ));
    }
    let res = map.resolution;
    Ok(Point2::new(
        map.origin.x + (f64::from(x) + 0.5) * res,
        map.origin.y + (f64::from(map.height - 1 - y) + 0.5) * res,
    ))
}

/// Drives every query of `job` as `setup` says, each run's report (or
/// the error that refused the run: a start the robot's disk cannot stand
/// on, say; an outcome of its query, not of the whole check) turned into
/// `T` by `keep` as it ends (a report holds its grid: keep only what is
/// needed), in the order of `job.outcomes`, whatever the number of
/// threads; `tick(done, total)` after each.
pub fn scen_drives<T: Send>(
    job: &ScenJob,
    setup: &ScenDriveSetup,
    keep: &(dyn Fn(&Scenario, Result<RunReport>) -> T + Sync),
    tick: &(dyn Fn(u64, u64) + Sync),
) -> Vec<T> {
    use rayon::prelude::*;
    use std::sync::atomic::{AtomicU64, Ordering};
    let total = job.outcomes.len() as u64;
    let done = AtomicU64::new(0);
    let world = setup.world;
    job.outcomes
        .par_iter()
        .map(|o| {
            let q = &o.scenario;
            let report = (|| {
                let start = scen_point(world, (q.start_x, q.start_y))?;
                let goal = scen_point(world, (q.goal_x, q.goal_y))?;
                let mut query = RunQuery::between(world, (start, goal), setup.grid);
                query.plan.model = CostModel::Octile;
                query.plan.heuristic = setup.heuristic;
                query.plan.set_planner(setup.planner);
                query.seed = setup.seed;
                run_query(world, &query)
            })();
            let kept = keep(q, report);
            tick(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            kept
        })
        .collect()
}
