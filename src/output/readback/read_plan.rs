//! Reading a plan folder's files back (`grid.csv`, the plan's
//! `summary.csv`, `path.csv`, `expanded.csv`, `replans.csv`; `map.csv`
//! through [`super::read_map`]) and a `heuristics.csv`, every field
//! checked: numbers finite and in their range, names from their lists,
//! cells inside the map that `map.csv` describes, points on it, rows in
//! the order gridnav writes them.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use super::read_map::{Map, name, same_as_map};
use super::table::{Record, Table, shown};
use crate::error::{Error, Result};
use crate::grid::CellState;
use crate::output::bundles::PlanFiles;
use crate::output::rows::{ExpandedRow, GridCellRow, HeuristicRow, PathRow, ReplanRow, SummaryRow};
use crate::plan::{CostModel, Heuristic, Outcome, PlannerKind};
use crate::world::{InflationShape, WORLD_NAME_RULE, is_valid_world_name};

/// The most bars (cases x heuristics) one heuristic figure draws.
pub const MAX_HEURISTIC_BARS: usize = 1 << 16;

/// Checks that a sequence of values read from successive records rises
/// (strictly or not).
pub struct Rising<T> {
    last: Option<T>,
    strict: bool,
}

impl<T: PartialOrd + Copy> Rising<T> {
    /// Each value above the last (`strict`) or not below it.
    pub fn new(strict: bool) -> Self {
        Rising { last: None, strict }
    }

    /// Takes the next value, read from `column` of `r`.
    ///
    /// # Errors
    /// [`Error::Field`] when it falls (or repeats, if strict).
    pub fn next(&mut self, r: &Record<'_>, column: &str, v: T) -> Result<T>
    where
        T: std::fmt::Debug,
    {
        if let Some(last) = self.last {
            let ok = if self.strict { v > last } else { v >= last };
            if !ok {
                let than = if self.strict { "above" } else { "at least" };
                return Err(r.bad(
                    column,
                    format!("a value {than} the previous row's ({last:?}): the rows in order"),
                ));
            }
        }
        self.last = Some(v);
        Ok(v)
    }
}

/// The columns of a row's cell and its centre.
const CELL: [&str; 4] = ["ix", "iy", "x", "y"];

/// The states a cell of `grid.csv` or `path.csv` may have.
fn states(all: bool) -> Vec<&'static str> {
    [CellState::Free, CellState::Inflated, CellState::Occupied]
        .into_iter()
        .filter(|&s| all || s != CellState::Free)
        .map(CellState::as_str)
        .collect()
}

/// Reads `grid.csv`: occupied or inflated cells of the map, each once.
///
/// # Errors
/// As [`Table::open`]; [`Error::Field`] for a bad field or a cell listed
/// twice.
pub fn read_grid(path: &Path, map: &Map) -> Result<Vec<GridCellRow>> {
    let mut seen = HashSet::new();
    let listed = states(false);
    Table::open::<GridCellRow>(path)?.rows(|r| {
        let ((ix, iy), (x, y)) = map.cell_centre(r, CELL)?;
        if !seen.insert((ix, iy)) {
            return Err(r.bad(
                "iy",
                format!("a cell not listed before (cell [{ix}, {iy}] is)"),
            ));
        }
        Ok(GridCellRow {
            ix,
            iy,
            x,
            y,
            state: r.one_of("state", &listed)?,
        })
    })
}

/// Reads a plan folder's files (the map already read): the summary, the
/// grid, the path, the expanded cells and the replans.
///
/// # Errors
/// As the files' readers: every field checked, naming file, line and
/// column.
pub fn read_plan(dir: &Path, map: &Map) -> Result<PlanFiles> {
    let summary =
        Table::open::<SummaryRow>(&dir.join("summary.csv"))?.single(|r| plan_summary(r, map))?;
    let mut step = Rising::new(true);
    let all = states(true);
    let mut t = Table::open::<PathRow>(&dir.join("path.csv"))?;
    let mut last_line = 0;
    let path = t.rows(|r| {
        let ((ix, iy), (x, y)) = map.cell_centre(r, CELL)?;
        if last_line == 0 && (ix, iy) != (summary.start_ix, summary.start_iy) {
            return Err(r.bad(
                "ix",
                format!(
                    "the start cell of summary.csv, [{}, {}] (a path begins there): ix {ix}, iy {iy}",
                    summary.start_ix, summary.start_iy
                ),
            ));
        }
        last_line = r.line();
        Ok(PathRow {
            step: step.next(r, "step", r.whole("step")?)?,
            ix,
            iy,
            x,
            y,
            state: r.one_of("state", &all)?,
            step_cost: r.non_negative("step_cost")?,
            cost: r.non_negative("cost")?,
            t: r.non_negative("t")?,
        })
    })?;
    path_ends(&t, &summary, path.last().map(|p| (p, last_line)))?;
    let mut order = Rising::new(true);
    let expanded = Table::open::<ExpandedRow>(&dir.join("expanded.csv"))?.rows(|r| {
        let ((ix, iy), (x, y)) = map.cell_centre(r, CELL)?;
        Ok(ExpandedRow {
            order: order.next(r, "order", r.whole("order")?)?,
            ix,
            iy,
            x,
            y,
            g: r.non_negative("g")?,
        })
    })?;
    let replans = match Table::open_optional::<ReplanRow>(&dir.join("replans.csv"))? {
        Some(mut t) => read_replans(&mut t, map)?,
        None => Vec::new(),
    };
    Ok(PlanFiles {
        summary,
        map: map.row.clone(),
        cells: read_grid(&dir.join("grid.csv"), map)?,
        path,
        expanded,
        replans,
    })
}

fn read_replans(t: &mut Table, map: &Map) -> Result<Vec<ReplanRow>> {
    let mut step = Rising::new(false);
    t.rows(|r| {
        let ((ix, iy), (x, y)) = map.cell_centre(r, CELL)?;
        Ok(ReplanRow {
            step: step.next(r, "step", r.whole("step")?)?,
            ix,
            iy,
            x,
            y,
            changed: r.whole("changed")?,
            expanded: r.whole("expanded")?,
            cost_to_go: r.optional("cost_to_go", Record::non_negative)?,
            switched: r.flag("switched")?,
        })
    })
}

/// Refuses a path whose last row (on its line) is not where the summary
/// says the path ends: its step the summary's `steps`, its cumulative cost
/// the summary's `cost`, and its cell the goal's when the outcome is
/// `reached`; or a reached plan without a path.
fn path_ends(t: &Table, s: &SummaryRow, last: Option<(&PathRow, usize)>) -> Result<()> {
    let reached = s.outcome == Outcome::Reached.as_str();
    let Some((p, line)) = last else {
        if reached {
            return Err(t.no_rows("the path's cells, as summary.csv's outcome is reached"));
        }
        return Ok(());
    };
    let bad = |message: String| {
        Err(Error::Line {
            file: t.file().to_string(),
            line,
            message,
        })
    };
    if reached && (p.ix, p.iy) != (s.goal_ix, s.goal_iy) {
        return bad(format!(
            "the last cell of the path is [{}, {}], expected the goal cell of summary.csv, [{}, {}], as its outcome is reached",
            p.ix, p.iy, s.goal_ix, s.goal_iy
        ));
    }
    if s.steps != Some(p.step) {
        return bad(format!(
            "the path's last step is {}, expected summary.csv's steps ({})",
            p.step,
            s.steps.map_or("empty".into(), |n| n.to_string())
        ));
    }
    match s.cost {
        Some(c) if (c - p.cost).abs() <= 1e-9 * c.max(1.0) => Ok(()),
        c => bad(format!(
            "the path's cost is {}, expected summary.csv's cost ({})",
            p.cost,
            c.map_or("empty".into(), |c| c.to_string())
        )),
    }
}

/// The `optimal` column of `r`, which must say whether `cost` is
/// `optimal_cost` (within 1e-9, as gridnav compares them); no path is
/// cheaper than the optimal one.
fn optimal(r: &Record<'_>, cost: Option<f64>, optimal_cost: Option<f64>) -> Result<bool> {
    let flag = r.flag("optimal")?;
    if let (Some(c), Some(o)) = (cost, optimal_cost)
        && c < o - 1e-9 * o.max(1.0)
    {
        return Err(r.bad(
            "cost",
            format!("a cost of at least optimal_cost ({o}): no path is cheaper than the optimal"),
        ));
    }
    let is = match (cost, optimal_cost) {
        (Some(c), Some(o)) => (c - o).abs() <= 1e-9 * o.max(1.0),
        (None, None) => true,
        _ => false,
    };
    if flag != is {
        return Err(r.bad("optimal", format!("{is}: cost and optimal_cost say so")));
    }
    Ok(flag)
}

/// The `admissible` column of `r`, which must be what the heuristic and
/// cost model it names make it.
fn admissible(r: &Record<'_>, heuristic: &str, model: &str) -> Result<bool> {
    let flag = r.flag("admissible")?;
    if let (Ok(h), Ok(m)) = (heuristic.parse::<Heuristic>(), model.parse::<CostModel>()) {
        let is = h.is_admissible(m);
        if flag != is {
            return Err(r.bad(
                "admissible",
                format!(
                    "{is}: heuristic {h} {} under the {m} cost model",
                    if is {
                        "never over-estimates"
                    } else {
                        "over-estimates"
                    }
                ),
            ));
        }
    }
    Ok(flag)
}

fn plan_summary(r: &Record<'_>, map: &Map) -> Result<SummaryRow> {
    let (world, resolution) = same_as_map(r, map)?;
    let (start_x, start_y) = map.on_grid(r, "start_x", "start_y")?;
    let (goal_x, goal_y) = map.on_grid(r, "goal_x", "goal_y")?;
    let (start_ix, start_iy) = map.cell(r, "start_ix", "start_iy")?;
    let (goal_ix, goal_iy) = map.cell(r, "goal_ix", "goal_iy")?;
    map.check_in_cell(
        r,
        ["start_x", "start_y"],
        (start_x, start_y),
        (start_ix, start_iy),
    )?;
    map.check_in_cell(
        r,
        ["goal_x", "goal_y"],
        (goal_x, goal_y),
        (goal_ix, goal_iy),
    )?;
    let cost_model = r.parsed("cost_model", str::parse::<CostModel>)?;
    let heuristic = r.parsed("heuristic", str::parse::<Heuristic>)?;
    let planner = r.parsed("planner", str::parse::<PlannerKind>)?;
    let expanded = r.whole("expanded")?;
    let scanned = r.scanned(planner == PlannerKind::Jps.as_str(), ("expanded", expanded))?;
    Ok(SummaryRow {
        world,
        case: name(r, "case")?,
        grid: name(r, "grid")?,
        resolution,
        inflation: r.non_negative("inflation")?,
        inflation_shape: r.parsed("inflation_shape", str::parse::<InflationShape>)?,
        admissible: admissible(r, &heuristic, &cost_model)?,
        cost_model,
        heuristic,
        planner,
        outcome: r.parsed("outcome", str::parse::<Outcome>)?,
        start_x,
        start_y,
        goal_x,
        goal_y,
        start_ix,
        start_iy,
        goal_ix,
        goal_iy,
        cost: r.optional("cost", Record::non_negative)?,
        steps: r.optional("steps", Record::whole)?,
        length_m: r.optional("length_m", Record::non_negative)?,
        blocked_cells: r.optional("blocked_cells", Record::whole)?,
        expanded,
        scanned,
        pushes: r.whole("pushes")?,
        plan_ms: r.optional("plan_ms", Record::non_negative)?,
        replans: r.whole("replans")?,
        path_switches: r.optional("path_switches", Record::whole)?,
        sensor_range_m: r.optional("sensor_range_m", Record::non_negative)?,
    })
}

/// Reads `heuristics.csv`: at least one row, all of one world and cost
/// model, each (case, grid, heuristic) once, at most
/// [`MAX_HEURISTIC_BARS`] cases x heuristics.
///
/// # Errors
/// As [`Table::open`]; [`Error::Field`] for a bad field or a repeated
/// row; [`Error::Line`] past the bars' cap.
pub fn read_heuristics(path: &Path) -> Result<Vec<HeuristicRow>> {
    let mut t = Table::open::<HeuristicRow>(path)?;
    let mut first: Option<(String, String, usize)> = None;
    let mut seen = HashSet::new();
    let mut cases = HashMap::new();
    let mut heuristics = HashMap::new();
    let rows = t.rows(|r| {
        let row = heuristic_row(r)?;
        let (world, model, line) = first
            .get_or_insert_with(|| (row.world.clone(), row.cost_model.clone(), r.line()));
        if row.world != *world {
            return Err(r.bad(
                "world",
                format!("the world of line {line}, {}", shown(world)),
            ));
        }
        if row.cost_model != *model {
            return Err(r.bad(
                "cost_model",
                format!("the cost model of line {line}, {model}"),
            ));
        }
        let key = (row.case.clone(), row.grid.clone(), row.heuristic.clone());
        if !seen.insert(key) {
            return Err(r.bad(
                "heuristic",
                format!(
                    "a heuristic not listed before for case {} on grid {}",
                    shown(&row.case),
                    shown(&row.grid)
                ),
            ));
        }
        let n = cases.len();
        cases.entry(format!("{}@{}", row.case, row.grid)).or_insert(n);
        let n = heuristics.len();
        heuristics.entry(row.heuristic.clone()).or_insert(n);
        if cases.len() * heuristics.len() > MAX_HEURISTIC_BARS {
            return Err(Error::Line {
                file: r.file().to_string(),
                line: r.line(),
                message: format!(
                    "{} cases x {} heuristics, more than the {MAX_HEURISTIC_BARS} bars a heuristic figure draws",
                    cases.len(),
                    heuristics.len()
                ),
            });
        }
        Ok(row)
    })?;
    if rows.is_empty() {
        return Err(t.no_rows("a row per case and heuristic"));
    }
    Ok(rows)
}

fn heuristic_row(r: &Record<'_>) -> Result<HeuristicRow> {
    let world = r.text("world")?;
    if !is_valid_world_name(&world) {
        return Err(r.bad("world", WORLD_NAME_RULE));
    }
    let cost_model = r.parsed("cost_model", str::parse::<CostModel>)?;
    let heuristic = r.parsed("heuristic", str::parse::<Heuristic>)?;
    let outcome = r.one_of(
        "outcome",
        &[Outcome::Reached.as_str(), Outcome::NoPath.as_str()],
    )?;
    let cost = r.optional("cost", Record::non_negative)?;
    if cost.is_some() != (outcome == Outcome::Reached.as_str()) {
        return Err(r.bad(
            "cost",
            format!("a cost exactly when the outcome is reached (it is {outcome})"),
        ));
    }
    let optimal_cost = r.optional("optimal_cost", Record::non_negative)?;
    Ok(HeuristicRow {
        world,
        case: name(r, "case")?,
        grid: name(r, "grid")?,
        admissible: admissible(r, &heuristic, &cost_model)?,
        optimal: optimal(r, cost, optimal_cost)?,
        cost_model,
        heuristic,
        outcome,
        cost,
        optimal_cost,
        steps: r.optional("steps", Record::whole)?,
        expanded: r.whole("expanded")?,
        same_path_as_dijkstra: r.flag("same_path_as_dijkstra")?,
        plan_ms: r.optional("plan_ms", Record::non_negative)?,
    })
}
