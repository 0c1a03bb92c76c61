//! The CSV row types and their construction from reports. Column names and
//! order are a stable schema: scripts rely on them, and docs/outputs.md documents
//! each one. Empty fields mean "none" (no path) or "not measured"
//! (timings when the caller asked for reproducible files).

use serde::{Deserialize, Serialize};

use crate::grid::{CellState, OccupancyGrid};
use crate::output::write::round_m;
use crate::plan::{Outcome, PlannerKind, ScenarioOutcome};
use crate::study::{HeuristicComparison, PlanReport};
use crate::world::World;

/// `summary.csv`: one row per planning query.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct SummaryRow {
    /// World name.
    pub world: String,
    /// Case name, or `custom`.
    pub case: String,
    /// Grid preset name, or `custom`.
    pub grid: String,
    /// Cell side, m.
    pub resolution: f64,
    /// Inflation radius, m.
    pub inflation: f64,
    /// `square` or `disk`.
    pub inflation_shape: String,
    /// `course` or `octile`.
    pub cost_model: String,
    /// Heuristic, as `NAME`, `NAME/D` or `NAME*S`.
    pub heuristic: String,
    /// Whether the heuristic is admissible under the cost model.
    pub admissible: bool,
    /// `offline`, `online`, `online-revisit`, `dstar-lite`, `replan-astar`
    /// or `jps`.
    pub planner: String,
    /// `reached`, `no-path` or `stuck`.
    pub outcome: String,
    /// Start point x, m.
    pub start_x: f64,
    /// Start point y, m.
    pub start_y: f64,
    /// Goal point x, m.
    pub goal_x: f64,
    /// Goal point y, m.
    pub goal_y: f64,
    /// Start cell column.
    pub start_ix: u32,
    /// Start cell row.
    pub start_iy: u32,
    /// Goal cell column.
    pub goal_ix: u32,
    /// Goal cell row.
    pub goal_iy: u32,
    /// Path cost under the cost model (empty: no path).
    pub cost: Option<f64>,
    /// Moves in the path.
    pub steps: Option<usize>,
    /// Path length through cell centres, m.
    pub length_m: Option<f64>,
    /// Occupied or inflated cells the path enters.
    pub blocked_cells: Option<usize>,
    /// Cells expanded (jump points for jps).
    pub expanded: u64,
    /// Cells looked at: jps's jumps' cells; `expanded` for the planners
    /// that go cell by cell.
    pub scanned: u64,
    /// Open-list pushes.
    pub pushes: u64,
    /// Search wall time, ms (empty with `--no-timing`).
    pub plan_ms: Option<f64>,
    /// Plans made: 1 offline, one a step for the online A*, the replans of
    /// D* Lite and repeated A*.
    pub replans: usize,
    /// How often a replan changed the next cell (replanning planners only).
    pub path_switches: Option<usize>,
    /// Sensor range, m (empty for the offline planner).
    pub sensor_range_m: Option<f64>,
}

impl SummaryRow {
    /// The planner, as a value (`None`: a name gridnav does not know).
    pub fn planner_kind(&self) -> Option<PlannerKind> {
        PlannerKind::named(&self.planner)
    }

    /// How planning ended, as a value.
    pub fn outcome_kind(&self) -> Option<Outcome> {
        Outcome::named(&self.outcome)
    }
}

/// Builds the summary row of a report; `timing` false leaves `plan_ms` empty.
pub fn summary_row(world: &World, r: &PlanReport, timing: bool) -> SummaryRow {
    let q = &r.query;
    let path = r.path.as_ref();
    SummaryRow {
        world: world.name.clone(),
        case: q.case.clone(),
        grid: q.grid.clone(),
        resolution: q.params.resolution,
        inflation: q.params.inflation,
        inflation_shape: q.params.inflation_shape.to_string(),
        cost_model: q.model.to_string(),
        heuristic: q.heuristic.to_string(),
        admissible: q.heuristic.is_admissible(q.model),
        planner: q.planner.as_str().into(),
        outcome: r.outcome.as_str().into(),
        start_x: round_m(q.start.x),
        start_y: round_m(q.start.y),
        goal_x: round_m(q.goal.x),
        goal_y: round_m(q.goal.y),
        start_ix: r.start.ix,
        start_iy: r.start.iy,
        goal_ix: r.goal.ix,
        goal_iy: r.goal.iy,
        cost: path.map(|p| p.cost),
        steps: path.map(crate::plan::Path::steps),
        length_m: path.map(|p| round_m(p.length_m(r.grid.resolution()))),
        blocked_cells: r.blocked_cells(),
        expanded: r.stats.expanded,
        scanned: r.stats.scanned,
        pushes: r.stats.pushes,
        plan_ms: timing.then_some(crate::output::write::millis(r.stats.elapsed)),
        replans: r.plans(),
        path_switches: (!r.replans.is_empty())
            .then(|| r.replans.iter().filter(|p| p.switched).count()),
        sensor_range_m: r.sensor_range.map(round_m),
    }
}

/// `replans.csv`: one row per replan of a replanning planner.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct ReplanRow {
    /// Moves made before the replan (0: the first plan).
    pub step: usize,
    /// The robot's cell column.
    pub ix: u32,
    /// The robot's cell row.
    pub iy: u32,
    /// The robot's cell centre x, m.
    pub x: f64,
    /// The robot's cell centre y, m.
    pub y: f64,
    /// Known cells that changed since the last plan.
    pub changed: usize,
    /// Cells this replan expanded.
    pub expanded: u64,
    /// Planned cost from the robot to the goal (empty: no path known).
    pub cost_to_go: Option<f64>,
    /// Whether the next cell changed.
    pub switched: bool,
}

/// The replan rows of a report.
pub fn replan_rows(r: &PlanReport) -> Vec<ReplanRow> {
    r.replans
        .iter()
        .map(|p| {
            let c = r.grid.center_of(p.at);
            ReplanRow {
                step: p.step,
                ix: p.at.ix,
                iy: p.at.iy,
                x: round_m(c.x),
                y: round_m(c.y),
                changed: p.changed,
                expanded: p.expanded,
                cost_to_go: p.cost_to_go,
                switched: p.switched,
            }
        })
        .collect()
}

/// `path.csv`: one row per path cell.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct PathRow {
    /// 0 at the start.
    pub step: usize,
    /// Cell column.
    pub ix: u32,
    /// Cell row.
    pub iy: u32,
    /// Cell centre x, m.
    pub x: f64,
    /// Cell centre y, m.
    pub y: f64,
    /// `free`, `inflated` or `occupied`: the cell's true state when the
    /// robot arrived.
    pub state: String,
    /// Cost of the move into this cell (0 at the start).
    pub step_cost: f64,
    /// Cumulative cost from the start.
    pub cost: f64,
    /// When the robot arrived, s, moving one cell a step at the robot's
    /// nominal speed.
    pub t: f64,
}

/// The path rows of a report (none when there is no path).
pub fn path_rows(r: &PlanReport) -> Vec<PathRow> {
    let Some(path) = &r.path else {
        return Vec::new();
    };
    let mut total = 0.0;
    path.cells
        .iter()
        .enumerate()
        .map(|(step, &c)| {
            let step_cost = r.step_costs.get(step).copied().unwrap_or(0.0);
            total += step_cost;
            let centre = r.grid.center_of(c);
            let state = r
                .states
                .get(step)
                .copied()
                .unwrap_or_else(|| r.grid.state(c));
            PathRow {
                step,
                ix: c.ix,
                iy: c.iy,
                x: round_m(centre.x),
                y: round_m(centre.y),
                state: state.as_str().into(),
                step_cost,
                cost: total,
                t: round_m(r.times.get(step).copied().unwrap_or(0.0)),
            }
        })
        .collect()
}

/// `expanded.csv`: one row per expanded cell, in expansion order.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct ExpandedRow {
    /// 0 for the first cell expanded (the start).
    pub order: usize,
    /// Cell column.
    pub ix: u32,
    /// Cell row.
    pub iy: u32,
    /// Cell centre x, m.
    pub x: f64,
    /// Cell centre y, m.
    pub y: f64,
    /// Cost from the start when expanded.
    pub g: f64,
}

/// The expanded rows of a report.
pub fn expanded_rows(r: &PlanReport) -> Vec<ExpandedRow> {
    r.expanded
        .iter()
        .enumerate()
        .map(|(order, &crate::study::ExpandedCell { cell: c, g })| {
            let p = r.grid.center_of(c);
            ExpandedRow {
                order,
                ix: c.ix,
                iy: c.iy,
                x: round_m(p.x),
                y: round_m(p.y),
                g,
            }
        })
        .collect()
}

/// `grid.csv`: one row per occupied or inflated cell.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct GridCellRow {
    /// Cell column.
    pub ix: u32,
    /// Cell row.
    pub iy: u32,
    /// Cell centre x, m.
    pub x: f64,
    /// Cell centre y, m.
    pub y: f64,
    /// `inflated` or `occupied`.
    pub state: String,
}

/// The non-free cells of a grid, row-major from the south-west.
pub fn grid_rows(grid: &OccupancyGrid) -> Vec<GridCellRow> {
    grid.states()
        .iter()
        .enumerate()
        .filter(|(_, s)| **s != CellState::Free)
        .map(|(i, s)| {
            let c = grid.cell_at(i);
            let p = grid.center_of(c);
            GridCellRow {
                ix: c.ix,
                iy: c.iy,
                x: round_m(p.x),
                y: round_m(p.y),
                state: s.as_str().into(),
            }
        })
        .collect()
}

/// `heuristics.csv`: one row per (case, heuristic).
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct HeuristicRow {
    /// World name.
    pub world: String,
    /// Case name.
    pub case: String,
    /// Grid preset name.
    pub grid: String,
    /// `course` or `octile`.
    pub cost_model: String,
    /// Heuristic.
    pub heuristic: String,
    /// Whether it is admissible under the cost model.
    pub admissible: bool,
    /// `reached` or `no-path`.
    pub outcome: String,
    /// Path cost (empty: no path).
    pub cost: Option<f64>,
    /// Moves in the path.
    pub steps: Option<usize>,
    /// Cells expanded.
    pub expanded: u64,
    /// Optimal cost (Dijkstra's).
    pub optimal_cost: Option<f64>,
    /// Whether this heuristic's path has the optimal cost.
    pub optimal: bool,
    /// Whether the path is cell for cell Dijkstra's.
    pub same_path_as_dijkstra: bool,
    /// Search wall time, ms (empty with `--no-timing`).
    pub plan_ms: Option<f64>,
}

/// The heuristic-comparison row of one comparison.
pub fn heuristic_row(world: &World, h: &HeuristicComparison, timing: bool) -> HeuristicRow {
    let r = &h.report;
    HeuristicRow {
        world: world.name.clone(),
        case: r.query.case.clone(),
        grid: r.query.grid.clone(),
        cost_model: r.query.model.to_string(),
        heuristic: r.query.heuristic.to_string(),
        admissible: h.admissible,
        outcome: if r.path.is_some() {
            "reached"
        } else {
            "no-path"
        }
        .into(),
        cost: r.path.as_ref().map(|p| p.cost),
        steps: r.path.as_ref().map(crate::plan::Path::steps),
        expanded: r.stats.expanded,
        optimal_cost: h.optimal_cost,
        optimal: h.optimal,
        same_path_as_dijkstra: h.same_path_as_dijkstra,
        plan_ms: timing.then_some(crate::output::write::millis(r.stats.elapsed)),
    }
}

/// `scen.csv`: one row per MovingAI query solved.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct ScenarioRow {
    /// Line of the query in the `.scen` file.
    pub line: usize,
    /// Bucket.
    pub bucket: u32,
    /// Start column (MovingAI coordinates, y down).
    pub start_x: u32,
    /// Start row, from the top.
    pub start_y: u32,
    /// Goal column.
    pub goal_x: u32,
    /// Goal row, from the top.
    pub goal_y: u32,
    /// Stored optimal length.
    pub optimal: f64,
    /// Cost found (empty: no path).
    pub cost: Option<f64>,
    /// Whether it agrees with `optimal` within the tolerance.
    pub matched: bool,
    /// Cells expanded.
    pub expanded: u64,
    /// Open-list pushes.
    pub pushes: u64,
    /// Cells looked at: the jumps' (jps); `expanded` for A*.
    pub scanned: u64,
    /// Search wall time, µs (empty with `--no-timing`).
    pub search_us: Option<f64>,
}

/// The row of one scenario outcome.
pub fn scenario_row(o: &ScenarioOutcome, timing: bool) -> ScenarioRow {
    let s = &o.scenario;
    ScenarioRow {
        line: s.line,
        bucket: s.bucket,
        start_x: s.start_x,
        start_y: s.start_y,
        goal_x: s.goal_x,
        goal_y: s.goal_y,
        optimal: s.optimal,
        cost: o.cost,
        matched: o.matched,
        expanded: o.stats.expanded,
        pushes: o.stats.pushes,
        scanned: o.stats.scanned,
        search_us: timing.then_some(crate::output::write::millis(o.stats.elapsed) * 1e3),
    }
}
