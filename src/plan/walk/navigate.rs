//! Sensing-limited navigation on a grid: the robot knows only what it has
//! sensed (unknown cells are assumed free), moves one cell a step, senses,
//! and replans when what it knows has changed.
//!
//! Two replanners answer the same question on the same known map, so they
//! can be compared: [`Replanner::DStarLite`] repairs its plan incrementally,
//! [`Replanner::ReplanAStar`] plans from scratch with A* every time the
//! map changes. Both follow the cheapest path on the known map, so their
//! cost-to-go after every replan is the same; their effort is not.

use super::{Pilot, ReplanEvent, Replanner, RunLimits, Walk, walk_pilot};
use crate::grid::{Cell, Truth};
use crate::plan::{CostModel, Outcome};

/// A navigation run.
#[derive(Debug, Clone, PartialEq)]
pub struct Navigation {
    /// The cells walked, with times and arrival states; its outcome is
    /// `Reached`, `NoPath` (the known map has none), `Stuck` (the step
    /// limit) or `Timeout`.
    pub walk: Walk,
    /// Every replan, the first plan included.
    pub replans: Vec<ReplanEvent>,
}

impl Navigation {
    /// Cells expanded over all replans.
    pub fn expanded(&self) -> u64 {
        self.replans.iter().map(|r| r.expanded).sum()
    }

    /// Open-list insertions over all replans.
    pub fn pushes(&self) -> u64 {
        self.replans.iter().map(|r| r.pushes).sum()
    }

    /// How often the next cell changed at a replan.
    pub fn path_switches(&self) -> usize {
        self.replans.iter().filter(|r| r.switched).count()
    }
}

/// Drives the robot from `start` to `goal` on `truth`, sensing
/// `range_cells` cell sides around it, within `limits`.
///
/// ```
/// use gridnav::{OccupancyGrid, Point2, grid::{Cell, CellState}};
/// use gridnav::plan::{navigate, CostModel, Outcome, Replanner, RunLimits};
/// use gridnav::grid::Truth;
/// let mut truth = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 10, 5, 1 << 10).unwrap();
/// for y in 0..4 { truth.set(Cell::new(5, y), CellState::Occupied); }
/// let limits = RunLimits { max_steps: 1000, speed: 1.0, time_limit: None };
/// let run = navigate(&mut Truth::fixed(truth), CostModel::Octile, Replanner::DStarLite,
///                    Cell::new(0, 0), Cell::new(9, 0), 1.0, &limits);
/// assert_eq!(run.walk.outcome, Outcome::Reached);
/// assert!(run.replans.len() > 1, "the wall was found on the way");
/// ```
pub fn navigate(
    truth: &mut Truth,
    model: CostModel,
    replanner: Replanner,
    start: Cell,
    goal: Cell,
    range_cells: f64,
    limits: &RunLimits,
) -> Navigation {
    let mut pilot = Pilot::sensing(truth.grid(), model, replanner, start, goal, range_cells);
    let walk = walk_pilot(truth, &mut pilot, model, start, limits);
    Navigation {
        walk,
        replans: pilot.take_replans(),
    }
}

/// Follows a fixed `path` (planned beforehand) on `truth` within `limits`:
/// the robot does not replan, so it is `stuck` where the world has blocked
/// its next move.
pub fn follow_path(truth: &mut Truth, model: CostModel, path: &[Cell], limits: &RunLimits) -> Walk {
    let Some(&start) = path.first() else {
        let mut w = Walk::begin(truth, Cell::new(0, 0));
        w.outcome = Outcome::NoPath;
        return w;
    };
    let mut walk = Walk::begin(truth, start);
    for pair in path.windows(2) {
        let Some(step) = model.step_cost(truth.grid(), pair[0], pair[1]) else {
            walk.outcome = Outcome::Stuck;
            return walk;
        };
        if !walk.step(truth, limits, pair[1], step) {
            return walk;
        }
    }
    walk
}
