//! Planning on an occupancy grid: cost models, heuristics, A*, and the
//! MovingAI scenario checker.
//!
//! Both cost models are 8-connected. [`CostModel::Course`] is the course
//! assignment's: entering a free cell costs 1, an occupied or inflated cell
//! [`COURSE_OCCUPIED_COST`], diagonals cost the same as straight moves, and
//! occupied cells are dear but passable. [`CostModel::Octile`] is the
//! MovingAI/GPPC benchmark model: cardinal moves cost 1, diagonals √2,
//! blocked (occupied or inflated) cells are impassable and a diagonal is legal
//! only when both side cells are free (no corner cutting). Costs are in
//! "cells"; multiply by the resolution for metres under `octile`.

mod astar;
mod bucket_queue;
mod dstar_lite;
mod exact_cost;
mod heuristic;
mod navigate;
mod online;
mod open_list;
mod pilot;
mod scenario;
mod sensing;
mod truth;

use std::fmt;
use std::str::FromStr;
use std::time::Duration;

use crate::error::{Error, Result};
use crate::grid::{Cell, CellState, OccupancyGrid};

pub use self::astar::AStar;
pub use self::dstar_lite::DStarLite;
pub use self::heuristic::{Heuristic, HeuristicKind};
pub use self::navigate::{Navigation, Replan, Replanner, follow_path, navigate};
pub use self::online::{OnlineVariant, Walk, online_astar};
pub use self::pilot::{Decision, Pilot, walk_pilot};
pub use self::scenario::{
    Scenario, ScenarioOutcome, length_matches, parse_scenarios, solve_scenarios,
};
pub use self::sensing::visible_cells;
pub use self::truth::{RunLimits, Truth};

/// The cost of entering an occupied or inflated cell under `course`.
pub const COURSE_OCCUPIED_COST: f64 = 1000.0;

/// How moves between cells are priced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CostModel {
    /// The course's: every move costs the cost of the cell entered (1 free,
    /// 1000 occupied or inflated), diagonals included; all cells passable.
    Course,
    /// MovingAI's: cardinal 1, diagonal √2, blocked cells impassable, no
    /// corner cutting.
    Octile,
}

impl CostModel {
    /// The cost of entering a cell in `state` by a straight move, or `None`
    /// when the cell cannot be entered.
    pub fn enter_cost(self, state: CellState) -> Option<f64> {
        match (self, state) {
            (_, CellState::Free) => Some(1.0),
            (CostModel::Course, _) => Some(COURSE_OCCUPIED_COST),
            (CostModel::Octile, _) => None,
        }
    }

    /// Whether a cell in `state` can be entered.
    pub fn passable(self, state: CellState) -> bool {
        self.enter_cost(state).is_some()
    }

    /// The tight admissible heuristic: Chebyshev for `course`, octile for `octile`.
    pub fn default_heuristic(self) -> Heuristic {
        Heuristic::new(match self {
            CostModel::Course => HeuristicKind::Chebyshev,
            CostModel::Octile => HeuristicKind::Octile,
        })
    }

    /// The cost of the single move `from -> to` on `grid`, or `None` when it
    /// is not a legal move (not 8-adjacent, out of the grid, blocked, or a
    /// corner cut under `octile`).
    pub fn step_cost(self, grid: &OccupancyGrid, from: Cell, to: Cell) -> Option<f64> {
        let dx = i64::from(to.ix) - i64::from(from.ix);
        let dy = i64::from(to.iy) - i64::from(from.iy);
        if dx.abs() > 1 || dy.abs() > 1 || (dx == 0 && dy == 0) || !grid.contains(from) {
            return None;
        }
        let enter = self.enter_cost(grid.get(to)?)?;
        let diagonal = dx != 0 && dy != 0;
        match self {
            CostModel::Octile if diagonal => {
                let side_a = grid.get(Cell::new(to.ix, from.iy))?;
                let side_b = grid.get(Cell::new(from.ix, to.iy))?;
                (self.passable(side_a) && self.passable(side_b))
                    .then_some(enter * std::f64::consts::SQRT_2)
            }
            // Course diagonals cost what straight moves cost.
            CostModel::Course | CostModel::Octile => Some(enter),
        }
    }
}

impl fmt::Display for CostModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            CostModel::Course => "course",
            CostModel::Octile => "octile",
        })
    }
}

impl FromStr for CostModel {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "course" => Ok(CostModel::Course),
            "octile" => Ok(CostModel::Octile),
            _ => Err(Error::argument("cost model", s, "course or octile")),
        }
    }
}

/// How a planning run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Outcome {
    /// The goal was reached.
    Reached,
    /// No path exists on what the planner knows (or an end is impassable).
    NoPath,
    /// An online planner was trapped, a plan was blocked, or a loop guard
    /// fired.
    Stuck,
    /// The run's time limit passed.
    Timeout,
    /// The physics body touched an obstacle under the `stop` collision
    /// policy.
    Collided,
}

impl Outcome {
    /// The name used in files: `reached`, `no-path`, `stuck`, `timeout`,
    /// `collided`.
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Reached => "reached",
            Outcome::NoPath => "no-path",
            Outcome::Stuck => "stuck",
            Outcome::Timeout => "timeout",
            Outcome::Collided => "collided",
        }
    }
}

/// Which planner runs a query.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlannerKind {
    /// A* once, with full knowledge of the grid.
    Offline,
    /// The course's online A*, never revisiting a cell.
    Online,
    /// The course's online A* allowed to revisit (LRTA*), with a loop guard.
    OnlineRevisit,
    /// Sensing-limited navigation replanned incrementally with D* Lite.
    DStarLite,
    /// Sensing-limited navigation replanned from scratch with A*.
    ReplanAStar,
}

impl PlannerKind {
    /// Every planner, in a fixed order.
    pub const ALL: [PlannerKind; 5] = [
        PlannerKind::Offline,
        PlannerKind::Online,
        PlannerKind::OnlineRevisit,
        PlannerKind::DStarLite,
        PlannerKind::ReplanAStar,
    ];

    /// The name used on the command line and in files.
    pub fn as_str(self) -> &'static str {
        match self {
            PlannerKind::Offline => "offline",
            PlannerKind::Online => "online",
            PlannerKind::OnlineRevisit => "online-revisit",
            PlannerKind::DStarLite => "dstar-lite",
            PlannerKind::ReplanAStar => "replan-astar",
        }
    }
}

impl fmt::Display for PlannerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for PlannerKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        PlannerKind::ALL
            .into_iter()
            .find(|p| p.as_str() == s)
            .ok_or_else(|| {
                Error::argument(
                    "planner",
                    s,
                    "offline, online, online-revisit, dstar-lite or replan-astar",
                )
            })
    }
}

/// A path of cells from start to goal, each 8-adjacent to the next.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    /// The cells, start first, goal last (one cell when start = goal).
    pub cells: Vec<Cell>,
    /// Total cost under the cost model it was planned with.
    pub cost: f64,
}

impl Path {
    /// Number of moves.
    pub fn steps(&self) -> usize {
        self.cells.len().saturating_sub(1)
    }

    /// Euclidean length through the cell centres, m.
    pub fn length_m(&self, resolution: f64) -> f64 {
        self.cells
            .windows(2)
            .map(|w| {
                let diagonal = w[0].ix != w[1].ix && w[0].iy != w[1].iy;
                if diagonal {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                }
            })
            .sum::<f64>()
            * resolution
    }

    /// The cost of each move in order (one fewer than cells), or `None` when
    /// some move is illegal under `model` on `grid`.
    pub fn step_costs(&self, grid: &OccupancyGrid, model: CostModel) -> Option<Vec<f64>> {
        self.cells
            .windows(2)
            .map(|w| model.step_cost(grid, w[0], w[1]))
            .collect()
    }
}

/// Effort of one search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SearchStats {
    /// Cells taken off the open list and expanded (closed).
    pub expanded: u64,
    /// Entries pushed onto the open list (including the start).
    pub pushes: u64,
    /// Wall time of the search.
    pub elapsed: Duration,
}
