//! What the walking planners record and choose between: the cells walked
//! ([`Walk`]), the online A*'s variant, the replanner and its replans.
//! Below the planners that use them (`pilot`, `online`, `navigate`).

use super::RunLimits;
use crate::grid::{Cell, CellState, Truth};
use crate::plan::Outcome;

/// Which online A* to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OnlineVariant {
    /// Never enter a visited cell (the assignment's).
    NoRevisit,
    /// May revisit, learning the heuristic of the cells it leaves (LRTA*).
    Revisit,
}

/// The cells an online planner walked.
#[derive(Debug, Clone, PartialEq)]
pub struct Walk {
    /// Cells visited, start first (a cell appears again when revisited).
    pub cells: Vec<Cell>,
    /// When the robot arrived on each cell, s (0 at the start).
    pub times: Vec<f64>,
    /// The true state of each cell when the robot arrived on it.
    pub states: Vec<CellState>,
    /// The cost of the move onto each cell (0 for the start).
    pub step_costs: Vec<f64>,
    /// Cost of the walk under the cost model.
    pub cost: f64,
    /// `Reached`, `Stuck` (trapped, blocked, or the loop guard), `Timeout`
    /// (the time limit), or `NoPath` (an end is impassable at the start).
    pub outcome: Outcome,
    /// Neighbours evaluated over the walk (the planning effort).
    pub evaluated: u64,
}

impl Walk {
    /// Each cell with the cost walked to it.
    pub fn cumulative(&self) -> Vec<(Cell, f64)> {
        let mut g = 0.0;
        self.cells
            .iter()
            .zip(&self.step_costs)
            .map(|(&c, &s)| {
                g += s;
                (c, g)
            })
            .collect()
    }

    /// A walk standing on `start` at time 0 on `truth`.
    pub(super) fn begin(truth: &mut Truth, start: Cell) -> Walk {
        truth.advance(0.0, start);
        Walk {
            cells: vec![start],
            times: vec![0.0],
            states: vec![truth.grid().state(start)],
            step_costs: vec![0.0],
            cost: 0.0,
            outcome: Outcome::Reached,
            evaluated: 0,
        }
    }

    /// Moves to `next` at a cost of `step`: the clock advances by the
    /// move's time and the world with it. Returns `false` (outcome
    /// `Timeout`, the move not made) when it would end past the time
    /// limit: a walk stops at or before its limit.
    pub(super) fn step(
        &mut self,
        truth: &mut Truth,
        limits: &RunLimits,
        next: Cell,
        step: f64,
    ) -> bool {
        let here = *self.cells.last().unwrap_or(&next);
        let t =
            self.times.last().copied().unwrap_or(0.0) + limits.step_time(truth.grid(), here, next);
        if limits.time_limit.is_some_and(|limit| t > limit) {
            self.outcome = Outcome::Timeout;
            return false;
        }
        truth.advance(t, next);
        self.cost += step;
        self.step_costs.push(step);
        self.cells.push(next);
        self.times.push(t);
        self.states.push(truth.grid().state(next));
        true
    }
}

/// Which replanner drives the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Replanner {
    /// D* Lite: incremental repairs.
    DStarLite,
    /// A* from scratch after every change of the known map.
    ReplanAStar,
}

/// One replan.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplanEvent {
    /// Moves made before it (0: the first plan, at the start).
    pub step: usize,
    /// Where the robot was.
    pub at: Cell,
    /// Known cells that changed since the last plan.
    pub changed: usize,
    /// Cells expanded by this replan.
    pub expanded: u64,
    /// Open-list insertions by this replan.
    pub pushes: u64,
    /// Planned cost from `at` to the goal (`None`: no path known).
    pub cost_to_go: Option<f64>,
    /// Whether the next cell differs from the one the previous plan had.
    pub switched: bool,
}
