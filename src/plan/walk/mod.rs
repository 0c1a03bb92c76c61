//! Planners that walk the grid cell by cell as a run's clock advances: the
//! [`Pilot`] that decides one move from the robot's cell for every planner,
//! the course's online A* ([`online_astar`]), sensing-limited navigation
//! with D* Lite or repeated A* ([`navigate`]), and line-of-sight sensing
//! ([`visible_cells`]).

mod navigate;
mod online;
mod pilot;
mod record;
mod sensing;

use crate::grid::{Cell, OccupancyGrid};

pub use self::navigate::{Navigation, follow_path, navigate};
pub use self::online::online_astar;
pub use self::pilot::{Decision, Pilot, walk_pilot};
pub use self::record::{OnlineVariant, ReplanEvent, Replanner, Walk};
pub use self::sensing::visible_cells;

/// The most moves a walk records, whatever the grid: 10 million (about
/// 240 MB of cells, times, states and costs).
pub const MAX_WALK_STEPS: usize = 10_000_000;

/// The loop guard for a walk on a grid of `cells` cells: 20 moves a cell,
/// at most [`MAX_WALK_STEPS`].
pub fn default_max_steps(cells: usize) -> usize {
    cells.saturating_mul(20).min(MAX_WALK_STEPS)
}

/// How long a run may go on, and how fast the robot moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunLimits {
    /// Moves before the loop guard ends the run with `stuck`.
    pub max_steps: usize,
    /// Nominal speed, m/s: a move of `l` m takes `l / speed` s.
    pub speed: f64,
    /// Time after which the run ends with `timeout`, s (`None`: no limit).
    pub time_limit: Option<f64>,
}

impl RunLimits {
    /// The time a move between two 8-adjacent cells of `grid` takes, s.
    pub fn step_time(&self, grid: &OccupancyGrid, from: Cell, to: Cell) -> f64 {
        let diagonal = from.ix != to.ix && from.iy != to.iy;
        let l = grid.resolution()
            * if diagonal {
                std::f64::consts::SQRT_2
            } else {
                1.0
            };
        l / self.speed
    }
}
