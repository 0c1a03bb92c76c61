//! Planning on an occupancy grid: cost models, outcomes, paths and search
//! statistics here; [`search`], the algorithms (A*, D* Lite, heuristics and
//! their queues); [`walk`], planners walking the grid cell by cell (the
//! course's online A*, sensing-limited navigation, the pilot that decides
//! one move at a time); and the MovingAI scenario checker.
//!
//! Both cost models are 8-connected. [`CostModel::Course`] is the course
//! assignment's: entering a free cell costs 1, an occupied or inflated cell
//! [`COURSE_OCCUPIED_COST`], diagonals cost the same as straight moves, and
//! occupied cells are dear but passable. [`CostModel::Octile`] is the
//! MovingAI/GPPC benchmark model: cardinal moves cost 1, diagonals √2,
//! blocked (occupied or inflated) cells are impassable and a diagonal is legal
//! only when both side cells are free (no corner cutting). Costs are in
//! "cells"; multiply by the resolution for metres under `octile`.

mod scenario;
pub mod search;
pub mod walk;

use std::time::Duration;

use crate::grid::{Cell, CellState, OccupancyGrid};
use crate::named::named_enum;

pub use self::scenario::{
    Scenario, ScenarioOutcome, length_matches, parse_scenarios, solve_scenarios,
    solve_scenarios_with,
};
pub use self::search::{AStar, DStarLite, Heuristic, HeuristicKind, Jps, OfflinePlanner};
pub use self::walk::{
    Decision, MAX_WALK_STEPS, Navigation, OnlineVariant, Pilot, ReplanEvent, Replanner, RunLimits,
    Walk, default_max_steps, follow_path, navigate, online_astar, visible_cells, walk_pilot,
};

/// The cost of entering an occupied or inflated cell under `course`.
pub const COURSE_OCCUPIED_COST: f64 = 1000.0;

named_enum! {
    /// How moves between cells are priced.
    pub enum CostModel ("cost model") {
        /// The course's: every move costs the cost of the cell entered (1
        /// free, 1000 occupied or inflated), diagonals included; all cells
        /// passable.
        Course = "course",
        /// MovingAI's: cardinal 1, diagonal √2, blocked cells impassable, no
        /// corner cutting.
        Octile = "octile",
    }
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

    /// The cost of a move out of a cell the model forbids (a robot that
    /// ended up inside its planning margin): the move's length in cell
    /// sides, whatever it enters, for an 8-adjacent `to`; otherwise the
    /// [`CostModel::step_cost`].
    pub fn leave_cost(self, grid: &OccupancyGrid, from: Cell, to: Cell) -> Option<f64> {
        let blocked = grid.get(from).is_some_and(|s| !self.passable(s));
        let adjacent = from != to && from.ix.abs_diff(to.ix) <= 1 && from.iy.abs_diff(to.iy) <= 1;
        if blocked && adjacent && grid.contains(to) {
            Some(if from.ix != to.ix && from.iy != to.iy {
                std::f64::consts::SQRT_2
            } else {
                1.0
            })
        } else {
            self.step_cost(grid, from, to)
        }
    }
}

named_enum! {
    /// How a planning run ended.
    pub enum Outcome ("outcome") {
        /// The goal was reached.
        Reached = "reached",
        /// No path exists on what the planner knows (or an end is
        /// impassable).
        NoPath = "no-path",
        /// An online planner was trapped, a plan was blocked, or a loop
        /// guard fired.
        Stuck = "stuck",
        /// The run's time limit passed.
        Timeout = "timeout",
    }
}

named_enum! {
    /// Which planner runs a query.
    pub enum PlannerKind ("planner") {
        /// A* once, with full knowledge of the grid.
        Offline = "offline",
        /// The course's online A*, never revisiting a cell.
        Online = "online",
        /// The course's online A* allowed to revisit (LRTA*), with a loop
        /// guard.
        OnlineRevisit = "online-revisit",
        /// Sensing-limited navigation replanned incrementally with D* Lite.
        DStarLite = "dstar-lite",
        /// Sensing-limited navigation replanned from scratch with A*.
        ReplanAStar = "replan-astar",
        /// Jump point search once, with full knowledge of the grid: A*'s
        /// optimal costs with far fewer expansions, under `octile` only
        /// (its pruning rules assume √2 diagonals and no corner cutting).
        Jps = "jps",
    }
}

impl PlannerKind {
    /// The memory a query of this planner needs per grid cell, bytes, over
    /// its grids and buffers, measured on a 23-million-cell ds1 grid (peak
    /// RSS of `plan`, release, the grid inflated by the robot's radius,
    /// whose build adds about 4 bytes a cell; with a margin): offline A*
    /// 18.3, online A* 17.3, online-revisit 21.5 (its learned costs),
    /// replan-astar 25.3 (the known map and a second A*), D* Lite 116
    /// uninflated (g, rhs, the queued keys); jps 15.6 (its 4-byte words a
    /// cell, the bits of the grid and of its transposed copy), and 19.6
    /// uninflated when a query's path passes 19 000 steps and its 8-byte
    /// wide words are allocated (`plan` on a 4800 x 4800 serpentine map,
    /// 187 358 steps).
    pub fn bytes_per_cell(self) -> u64 {
        match self {
            PlannerKind::Offline | PlannerKind::Online => 20,
            PlannerKind::OnlineRevisit => 26,
            PlannerKind::Jps => 22,
            PlannerKind::ReplanAStar => 32,
            PlannerKind::DStarLite => 128,
        }
    }

    /// How the planner goes: the one place a planner's name becomes its
    /// algorithm (a run's pilot, a plan's walk, what it reports).
    pub fn strategy(self) -> Strategy {
        match self {
            PlannerKind::Offline => Strategy::Offline(Algorithm::AStar),
            PlannerKind::Jps => Strategy::Offline(Algorithm::Jps),
            PlannerKind::Online => Strategy::Online(OnlineVariant::NoRevisit),
            PlannerKind::OnlineRevisit => Strategy::Online(OnlineVariant::Revisit),
            PlannerKind::DStarLite => Strategy::Sensing(Replanner::DStarLite),
            PlannerKind::ReplanAStar => Strategy::Sensing(Replanner::ReplanAStar),
        }
    }

    /// Whether the planner searches once with the whole grid known (A*,
    /// jump point search): one path, no walk.
    pub fn plans_offline(self) -> bool {
        matches!(self.strategy(), Strategy::Offline(_))
    }

    /// Whether the planner senses the obstacles around the robot (and so
    /// takes a sensor range and replans).
    pub fn senses(self) -> bool {
        matches!(self.strategy(), Strategy::Sensing(_))
    }

    /// Whether the planner searches with the cost model's tight heuristic
    /// whatever the query's (the replanners: D* Lite's exact keys need it;
    /// jps: its jumps assume octile's).
    pub fn fixes_heuristic(self) -> bool {
        self.senses() || self == PlannerKind::Jps
    }

    /// The cost models the planner searches under: all, or `octile` only
    /// (jps).
    pub fn supports(self, model: CostModel) -> bool {
        self != PlannerKind::Jps || model == CostModel::Octile
    }
}

/// The search an offline planner runs once on the whole grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algorithm {
    /// A* on flat arrays ([`AStar`]).
    AStar,
    /// Jump point search on bit rows ([`Jps`]), `octile` only.
    Jps,
}

/// How a planner goes from start to goal: what it knows, how it moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strategy {
    /// One search with full knowledge of the grid (A* or jump point
    /// search); the path is then driven.
    Offline(Algorithm),
    /// The course's online A*: one step at a time from where the robot is.
    Online(OnlineVariant),
    /// Sensing-limited navigation: moves on what it has sensed and
    /// replans when that changes.
    Sensing(Replanner),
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
            .fold(0.0, |sum, l| sum + l)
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
    /// Cells the search looked at: the cells a jump point search's jumps
    /// scanned; for the searches that go cell by cell (A*, D* Lite, the
    /// walks), their expanded cells, so that effort compares like with
    /// like across planners.
    pub scanned: u64,
    /// Wall time of the search.
    pub elapsed: Duration,
}
