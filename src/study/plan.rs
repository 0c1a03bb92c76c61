//! One planning query on a world: names and points turned into cells on
//! the rasterized grid, the planner run (offline A*, the online walks,
//! sensing-limited navigation), and its report.

use crate::error::{Error, Result};
use crate::geometry::Point2;
use crate::grid::{Cell, OccupancyGrid};
use crate::grid::{CellState, Truth};
use crate::plan::{
    Algorithm, CostModel, Heuristic, OfflinePlanner, OnlineVariant, Outcome, Path, PlannerKind,
    ReplanEvent, Replanner, RunLimits, SearchStats, Strategy, Walk, follow_path, navigate,
    online_astar,
};
use crate::world::{GridParams, World};

/// A cell a search expanded (or a walk visited), with its cost from the
/// start then.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExpandedCell {
    /// The cell.
    pub cell: Cell,
    /// Its cost from the start (g) when expanded.
    pub g: f64,
}

fn expanded_cells(v: Vec<(Cell, f64)>) -> Vec<ExpandedCell> {
    v.into_iter()
        .map(|(cell, g)| ExpandedCell { cell, g })
        .collect()
}

/// The longest sensor range, in cells of the planning grid.
pub const MAX_SENSOR_CELLS: f64 = 64.0;

/// One planning query on a world.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanQuery {
    /// Case name (or `custom` for free start and goal points).
    pub case: String,
    /// Grid preset name (or `custom` for a free resolution).
    pub grid: String,
    /// Start point, m.
    pub start: Point2,
    /// Goal point, m.
    pub goal: Point2,
    /// How to rasterize.
    pub params: GridParams,
    /// Cost model.
    pub model: CostModel,
    /// Heuristic.
    pub heuristic: Heuristic,
    /// Whether to keep the expanded cells.
    pub record_expanded: bool,
    /// Which planner.
    pub planner: PlannerKind,
    /// Loop guard of the online planners: most moves before `stuck`
    /// (`None`: 20 moves a grid cell).
    pub max_steps: Option<usize>,
    /// Sensor range of the replanning planners, m (`None`: one cell side,
    /// the 8 neighbours).
    pub sensor_range: Option<f64>,
    /// Time limit of a run, s (`None`: none; the outcome past it is `timeout`).
    pub time_limit: Option<f64>,
}

impl PlanQuery {
    /// Sets the planner. The replanning planners (D* Lite, repeated A*)
    /// and jps plan with the cost model's tight heuristic (D* Lite's exact
    /// keys need it, jps's jumps assume it): for them the heuristic is
    /// replaced, and the one replaced is returned when it differed.
    pub fn set_planner(&mut self, planner: PlannerKind) -> Option<Heuristic> {
        self.planner = planner;
        let tight = self.model.default_heuristic();
        if planner.fixes_heuristic() && self.heuristic != tight {
            return Some(std::mem::replace(&mut self.heuristic, tight));
        }
        None
    }

    /// The query of `case`, on its own grid preset unless `grid` names
    /// another, under `model` with its tight heuristic.
    ///
    /// # Errors
    /// [`Error::UnknownName`] for an unknown case or grid preset.
    pub fn for_case(
        world: &World,
        case: &str,
        grid: Option<&str>,
        model: CostModel,
    ) -> Result<Self> {
        let c = world.case(case)?;
        let preset = world.grid(grid.unwrap_or(&c.grid))?;
        let mut q = PlanQuery::between(c.start, c.goal, &preset.name, preset.params, model);
        q.case.clone_from(&c.name);
        Ok(q)
    }

    /// The query from `start` to `goal` (case `custom`) on the grid `grid`
    /// (a preset's name or `custom`) with `params`, offline A* under `model`
    /// with its tight heuristic.
    pub fn between(
        start: Point2,
        goal: Point2,
        grid: &str,
        params: GridParams,
        model: CostModel,
    ) -> Self {
        PlanQuery {
            case: "custom".into(),
            grid: grid.to_string(),
            start,
            goal,
            params,
            model,
            heuristic: model.default_heuristic(),
            record_expanded: false,
            planner: PlannerKind::Offline,
            max_steps: None,
            sensor_range: None,
            time_limit: None,
        }
    }

    /// Checks the planner against the cost model, the grid parameters, the
    /// sensor range and the time limit (each finite and > 0 when given).
    ///
    /// # Errors
    /// [`Error::Argument`] naming the parameter (the planner by its flag).
    pub fn validate(&self) -> Result<()> {
        if !self.planner.supports(self.model) {
            return Err(Error::argument(
                "--planner",
                format!("{} with --cost-model {}", self.planner, self.model),
                format!(
                    "a planner for the {} cost model, or --cost-model octile: {}'s pruning rules assume octile costs (diagonals √2, no corner cutting)",
                    self.model, self.planner
                ),
            ));
        }
        self.params.validate()?;
        if let Some(r) = self.sensor_range {
            if !(r.is_finite() && r > 0.0) {
                return Err(Error::argument("sensor range", r, "a range > 0 m"));
            }
            // Each step senses (and checks the line of sight to) every cell
            // in range: the range is bounded in cells.
            let res = self.params.resolution;
            if res > 0.0 && r / res > MAX_SENSOR_CELLS {
                return Err(Error::argument(
                    "sensor range",
                    format!("{} m", crate::error::shown(r)),
                    format!(
                        "a range of at most {MAX_SENSOR_CELLS} cells ({} m at {res} m cells): each step senses every cell in range",
                        MAX_SENSOR_CELLS * res
                    ),
                ));
            }
            if !self.planner.senses() {
                return Err(Error::argument(
                    "sensor range",
                    format!("{r} m with the {} planner", self.planner),
                    "a sensing planner (dstar-lite or replan-astar): the others sense the 8 neighbours (online) or know the grid (offline)",
                ));
            }
        }
        if let Some(t) = self.time_limit
            && !(t.is_finite() && t > 0.0)
        {
            return Err(Error::argument("time limit", t, "a time > 0 s"));
        }
        if let Some(n) = self.max_steps
            && !(1..=crate::plan::MAX_WALK_STEPS).contains(&n)
        {
            return Err(Error::argument(
                "max steps",
                n,
                format!("from 1 to {} moves", crate::plan::MAX_WALK_STEPS),
            ));
        }
        Ok(())
    }

    /// A label for file and folder names: the case, `@grid` when the grid
    /// is not the case's own, and `+planner` when the planner is not offline.
    pub fn label(&self, world: &World) -> String {
        let mut label = match world.case(&self.case) {
            Ok(c) if c.grid == self.grid => self.case.clone(),
            _ => format!("{}@{}", self.case, self.grid),
        };
        if self.planner != PlannerKind::Offline {
            label.push('+');
            label.push_str(self.planner.as_str());
        }
        label
    }
}

/// What one planning query produced.
#[derive(Debug, Clone)]
pub struct PlanReport {
    /// The query.
    pub query: PlanQuery,
    /// The grid it planned on.
    pub grid: OccupancyGrid,
    /// The start cell.
    pub start: Cell,
    /// The goal cell.
    pub goal: Cell,
    /// How the run ended.
    pub outcome: Outcome,
    /// The path (for online planners the cells visited, also when stuck),
    /// or `None` when there is none.
    pub path: Option<Path>,
    /// Search effort.
    pub stats: SearchStats,
    /// Expanded cells in order with their g, when recorded.
    pub expanded: Vec<ExpandedCell>,
    /// The replans of a replanning planner (empty for the others).
    pub replans: Vec<ReplanEvent>,
    /// The sensor range used, m (`None` for the offline planner).
    pub sensor_range: Option<f64>,
    /// Per path cell: when the robot arrived, s, at the robot's nominal
    /// speed.
    pub times: Vec<f64>,
    /// Per path cell: its true state when the robot arrived.
    pub states: Vec<CellState>,
    /// Per path cell: the cost of the move onto it (0 for the start).
    pub step_costs: Vec<f64>,
}

impl PlanReport {
    /// Plans made: 1 offline; for the online A* one a step (each decision
    /// is a one-step search); the replans of a replanning planner.
    pub fn plans(&self) -> usize {
        match self.query.planner.strategy() {
            Strategy::Offline(_) => 1,
            Strategy::Online(_) => self.stats.expanded as usize,
            Strategy::Sensing(_) => self.replans.len(),
        }
    }

    /// Occupied or inflated cells the path entered, each as it was when the
    /// robot arrived (a world with events may block a cell after the plan
    /// was made); `None` without a path.
    pub fn blocked_cells(&self) -> Option<usize> {
        self.path.as_ref()?;
        Some(
            self.states
                .iter()
                .skip(1)
                .filter(|&&s| s != CellState::Free)
                .count(),
        )
    }
}

/// Rasterizes the world and plans the query.
///
/// # Errors
/// [`Error::Argument`] when the start or goal is outside the bounds, or on a
/// blocked cell under `octile` (under `course` that is legal: it costs);
/// grid errors as [`OccupancyGrid::from_world`].
pub fn plan_query(world: &World, query: &PlanQuery) -> Result<PlanReport> {
    query.validate()?;
    world.robot.limits.validate()?;
    check_memory(world, query)?;
    check_events(
        world,
        query,
        query.params.resolution / world.robot.limits.max_speed,
    )?;
    let grid = OccupancyGrid::from_world(world, &query.params)?;
    let mut planner = offline_planner(&grid, query)?;
    plan_on(world, &grid, &mut planner, query)
}

/// The offline planner `query` plans with on `grid`: its planner's
/// algorithm when it is offline, else A* (the walks run their own
/// searches).
///
/// # Errors
/// As [`OfflinePlanner::new`].
pub(super) fn offline_planner(grid: &OccupancyGrid, query: &PlanQuery) -> Result<OfflinePlanner> {
    let algorithm = match query.planner.strategy() {
        Strategy::Offline(algorithm) => algorithm,
        Strategy::Online(_) | Strategy::Sensing(_) => Algorithm::AStar,
    };
    OfflinePlanner::new(grid, query.model, algorithm)
}

/// Refuses a query whose grid and planner need more than the memory cap,
/// before anything is allocated.
///
/// # Errors
/// [`Error::Argument`] naming the planner, the cells and the memory.
pub(super) fn check_memory(world: &World, query: &PlanQuery) -> Result<()> {
    use crate::world::MEMORY_CAP;
    if !(query.params.resolution.is_finite() && query.params.resolution > 0.0) {
        return Ok(()); // refused with its own error when the grid is built
    }
    let (w, h) = crate::grid::grid_size(&world.bounds, query.params.resolution);
    if w * h > query.params.max_cells as f64 {
        return Ok(()); // refused against max_cells when the grid is built
    }
    // A world with events keeps each cell's obstacle count beside it.
    let per_cell = query.planner.bytes_per_cell()
        + if world.events.is_empty() {
            0
        } else {
            crate::grid::DYNAMIC_BYTES_PER_CELL
        };
    let need = w * h * per_cell as f64;
    if need > MEMORY_CAP as f64 {
        return Err(Error::argument(
            "resolution",
            crate::error::shown(query.params.resolution),
            format!(
                "a grid the {} planner can search within the {} GiB memory cap: {} x {} cells at about {per_cell} bytes a cell need {:.1} GiB (at most {} cells)",
                query.planner,
                MEMORY_CAP >> 30,
                crate::error::count(w),
                crate::error::count(h),
                need / f64::from(1u32 << 30),
                MEMORY_CAP / per_cell
            ),
        ));
    }
    Ok(())
}

/// Refuses a plan or run whose changing obstacles would cost more
/// re-inflation work than [`crate::grid::MAX_REINFLATION_VISITS`] cell
/// visits, its clock advancing every `interval` s (`plan`: a cell at the
/// robot's top speed; `run`: a control period) up to the query's time
/// limit.
///
/// # Errors
/// [`Error::Argument`] naming the resolution and inflation, the estimate
/// and the bound.
pub(super) fn check_events(world: &World, query: &PlanQuery, interval: f64) -> Result<()> {
    use crate::grid::{MAX_REINFLATION_VISITS, reinflation_visits};
    let visits = reinflation_visits(world, &query.params, interval, query.time_limit);
    if visits > MAX_REINFLATION_VISITS {
        return Err(Error::argument(
            "resolution",
            format!(
                "{} m (inflation {} m)",
                crate::error::shown(query.params.resolution),
                crate::error::shown(query.params.inflation)
            ),
            format!(
                "a grid whose moving and appearing obstacles gridnav can re-inflate in at most {:.0e} cell visits (about half a minute): these events need about {:.1e}, one advance every {} s; coarsen the resolution, shrink the inflation or shorten the time limit",
                MAX_REINFLATION_VISITS,
                visits,
                crate::error::derived(interval)
            ),
        ));
    }
    Ok(())
}

/// Plans `query` with a planner already built for `grid`.
pub(super) fn plan_on(
    world: &World,
    grid: &OccupancyGrid,
    planner: &mut OfflinePlanner,
    query: &PlanQuery,
) -> Result<PlanReport> {
    let start = endpoint(world, grid, query.model, "start", query.start)
        .map_err(|e| in_case(world, &query.case, e))?;
    let goal = endpoint(world, grid, query.model, "goal", query.goal)
        .map_err(|e| in_case(world, &query.case, e))?;
    let limits = RunLimits {
        max_steps: query
            .max_steps
            .unwrap_or(crate::plan::default_max_steps(grid.len())),
        speed: world.robot.limits.max_speed,
        time_limit: query.time_limit,
    };
    match query.planner.strategy() {
        Strategy::Offline(_) => {}
        Strategy::Online(variant) => {
            return walk_online(world, grid, query, (start, goal), variant, &limits);
        }
        Strategy::Sensing(replanner) => {
            return replanning(world, grid, query, (start, goal), replanner, &limits);
        }
    }
    planner.set_record_expanded(query.record_expanded);
    let (path, stats) = planner.plan(start, goal, query.heuristic);
    let mut report = PlanReport {
        query: query.clone(),
        grid: grid.clone(),
        start,
        goal,
        outcome: if path.is_some() {
            Outcome::Reached
        } else {
            Outcome::NoPath
        },
        path,
        stats,
        expanded: expanded_cells(planner.expanded()),
        replans: Vec::new(),
        sensor_range: None,
        times: Vec::new(),
        states: Vec::new(),
        step_costs: Vec::new(),
    };
    walk_plan(world, query, &mut report, &limits)?;
    Ok(report)
}

/// Executes the report's plan, if any, on the world as it changes
/// (without events the walk is the plan, step for step): its outcome, the
/// path walked and the walk's timeline.
fn walk_plan(
    world: &World,
    query: &PlanQuery,
    report: &mut PlanReport,
    limits: &RunLimits,
) -> Result<()> {
    let Some(planned) = report.path.take() else {
        return Ok(());
    };
    let mut truth = Truth::of_world(world, &query.params)?;
    let walk = follow_path(&mut truth, query.model, &planned.cells, limits);
    report.outcome = walk.outcome;
    // The path walked when the world changed it or the time limit cut
    // it short: the report never shows cells the robot did not reach.
    report.path = Some(if truth.is_dynamic() || walk.outcome != Outcome::Reached {
        Path {
            cells: walk.cells.clone(),
            cost: walk.cost,
        }
    } else {
        planned
    });
    record_walk(report, walk);
    Ok(())
}

/// Copies a walk's timeline into a report.
fn record_walk(report: &mut PlanReport, walk: Walk) {
    report.times = walk.times;
    report.states = walk.states;
    report.step_costs = walk.step_costs;
}

/// The sensor range of a sensing query on a grid of `res` m cells, m
/// (default one cell side).
///
/// # Errors
/// [`Error::Argument`] for a range that is not > 0.
pub(super) fn sensor_range_of(query: &PlanQuery, res: f64) -> Result<f64> {
    let range = query.sensor_range.unwrap_or(res);
    if !(range.is_finite() && range > 0.0) {
        return Err(Error::argument("sensor range", range, "a range > 0 m"));
    }
    Ok(range)
}

/// Runs a replanning planner with its sensor.
fn replanning(
    world: &World,
    grid: &OccupancyGrid,
    query: &PlanQuery,
    (start, goal): (Cell, Cell),
    replanner: Replanner,
    limits: &RunLimits,
) -> Result<PlanReport> {
    let res = grid.resolution();
    let range = sensor_range_of(query, res)?;
    let mut truth = Truth::of_world(world, &query.params)?;
    let t0 = std::time::Instant::now();
    let run = navigate(
        &mut truth,
        query.model,
        replanner,
        start,
        goal,
        range / res,
        limits,
    );
    let stats = SearchStats {
        expanded: run.expanded(),
        pushes: run.pushes(),
        scanned: run.expanded(),
        elapsed: t0.elapsed(),
    };
    let expanded = if query.record_expanded {
        expanded_cells(run.walk.cumulative())
    } else {
        Vec::new()
    };
    let mut report = walk_report(query, grid, goal, run.walk, stats, expanded, Some(range));
    report.replans = run.replans;
    Ok(report)
}

/// The report of a walk (online or replanning planner) from its start
/// to wherever it ended.
fn walk_report(
    query: &PlanQuery,
    grid: &OccupancyGrid,
    goal: Cell,
    walk: Walk,
    stats: SearchStats,
    expanded: Vec<ExpandedCell>,
    sensor_range: Option<f64>,
) -> PlanReport {
    let start = walk.cells[0];
    let moved = walk.cells.len() > 1 || walk.outcome != Outcome::NoPath;
    PlanReport {
        query: query.clone(),
        grid: grid.clone(),
        start,
        goal,
        outcome: walk.outcome,
        path: moved.then(|| Path {
            cells: walk.cells.clone(),
            cost: walk.cost,
        }),
        stats,
        expanded,
        replans: Vec::new(),
        sensor_range,
        times: walk.times,
        states: walk.states,
        step_costs: walk.step_costs,
    }
}

/// Runs an online planner; its expanded cells are the cells it evaluated
/// from, with the cost walked so far.
fn walk_online(
    world: &World,
    grid: &OccupancyGrid,
    query: &PlanQuery,
    (start, goal): (Cell, Cell),
    variant: OnlineVariant,
    limits: &RunLimits,
) -> Result<PlanReport> {
    let mut truth = Truth::of_world(world, &query.params)?;
    let t0 = std::time::Instant::now();
    let walk = online_astar(
        &mut truth,
        query.model,
        query.heuristic,
        start,
        goal,
        variant,
        limits,
    );
    let elapsed = t0.elapsed();
    let mut expanded = walk.cumulative();
    if walk.outcome == Outcome::Reached {
        // The goal is arrived at, not evaluated from.
        expanded.pop();
    }
    let stats = SearchStats {
        expanded: expanded.len() as u64,
        pushes: walk.evaluated,
        scanned: expanded.len() as u64,
        elapsed,
    };
    if !query.record_expanded {
        expanded.clear();
    }
    Ok(walk_report(
        query,
        grid,
        goal,
        walk,
        stats,
        expanded_cells(expanded),
        Some(grid.resolution()),
    ))
}

/// `e` with the world file and the case it is about in front of its name:
/// a start or goal refused deep in a run says where it came from.
pub(super) fn in_case(world: &World, case: &str, e: Error) -> Error {
    reworded(e, |name, expected| {
        (format!("{}: case {case}: {name}", world.source), expected)
    })
}

/// `e`, an [`Error::Argument`], with its name and expectation as `words`
/// makes them of the old ones (any other error as it is).
pub(super) fn reworded(e: Error, words: impl FnOnce(String, String) -> (String, String)) -> Error {
    match e {
        Error::Argument {
            name,
            value,
            expected,
        } => {
            let (name, expected) = words(name, expected);
            Error::Argument {
                name,
                value,
                expected,
            }
        }
        e => e,
    }
}

pub(super) fn endpoint(
    world: &World,
    grid: &OccupancyGrid,
    model: CostModel,
    what: &str,
    p: Point2,
) -> Result<Cell> {
    world.check_inside(what, p)?;
    let cell = grid
        .cell_of(p)
        .ok_or_else(|| Error::argument(what, p, "a point on the grid"))?;
    let state = grid.state(cell);
    if !model.passable(state) {
        return Err(Error::argument(
            what,
            p,
            format!(
                "a point on a free cell under the octile cost model (cell {cell} is {})",
                state.as_str()
            ),
        ));
    }
    Ok(cell)
}
