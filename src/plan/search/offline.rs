//! The offline planner: one search on the whole grid, A* ([`AStar`]) or
//! jump point search ([`Jps`]) as [`Algorithm`] says, behind one type for
//! the plan, the run and the scenario check.

use super::{AStar, Heuristic, Jps};
use crate::error::{Error, Result};
use crate::grid::{Cell, OccupancyGrid};
use crate::plan::{Algorithm, CostModel, Path, SearchStats};

/// A reusable offline planner for one grid and cost model.
///
/// ```
/// use gridnav::{OccupancyGrid, Point2, grid::Cell};
/// use gridnav::plan::{Algorithm, CostModel, OfflinePlanner};
/// let grid = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 6, 4, 1 << 20).unwrap();
/// let h = CostModel::Octile.default_heuristic();
/// let mut costs = Vec::new();
/// for algorithm in [Algorithm::AStar, Algorithm::Jps] {
///     let mut p = OfflinePlanner::new(&grid, CostModel::Octile, algorithm).unwrap();
///     costs.push(p.search(Cell::new(0, 0), Cell::new(5, 3), h).0.unwrap());
/// }
/// assert_eq!(costs[0], costs[1]);
/// assert!(OfflinePlanner::new(&grid, CostModel::Course, Algorithm::Jps).is_err());
/// ```
pub enum OfflinePlanner {
    /// A*.
    AStar(Box<AStar>),
    /// Jump point search.
    Jps(Box<Jps>),
}

impl OfflinePlanner {
    /// The planner of `algorithm` for `grid` under `model`.
    ///
    /// # Errors
    /// [`Error::Argument`] for jump point search under another cost model
    /// than `octile`.
    pub fn new(grid: &OccupancyGrid, model: CostModel, algorithm: Algorithm) -> Result<Self> {
        Ok(match algorithm {
            Algorithm::AStar => OfflinePlanner::AStar(Box::new(AStar::new(grid, model))),
            Algorithm::Jps if model == CostModel::Octile => {
                OfflinePlanner::Jps(Box::new(Jps::new(grid)))
            }
            Algorithm::Jps => {
                return Err(Error::argument(
                    "cost model",
                    format!("{model} with jump point search"),
                    "octile: jump point search's pruning rules assume octile costs",
                ));
            }
        })
    }

    /// Searches from `start` to `goal` (A* with `h`; jump point search
    /// with the octile heuristic): the path cost or `None`, and the
    /// statistics; the path is then available from
    /// [`OfflinePlanner::write_path`].
    pub fn search(&mut self, start: Cell, goal: Cell, h: Heuristic) -> (Option<f64>, SearchStats) {
        match self {
            OfflinePlanner::AStar(a) => a.search(start, goal, h),
            OfflinePlanner::Jps(j) => j.search(start, goal),
        }
    }

    /// Writes the last search's path, every cell, start first, into `out`;
    /// `false`, leaving `out` empty, when it found none.
    pub fn write_path(&self, out: &mut Vec<Cell>) -> bool {
        match self {
            OfflinePlanner::AStar(a) => a.write_path(out),
            OfflinePlanner::Jps(j) => j.write_path(out),
        }
    }

    /// Searches and returns the path (or `None`) and the statistics.
    pub fn plan(&mut self, start: Cell, goal: Cell, h: Heuristic) -> (Option<Path>, SearchStats) {
        match self {
            OfflinePlanner::AStar(a) => a.plan(start, goal, h),
            OfflinePlanner::Jps(j) => {
                let (cost, stats) = j.search(start, goal);
                let mut cells = Vec::new();
                let found = cost.filter(|_| j.write_path(&mut cells));
                (found.map(|cost| Path { cells, cost }), stats)
            }
        }
    }

    /// Whether later searches record what they expand (cells; jump points).
    pub fn set_record_expanded(&mut self, record: bool) {
        match self {
            OfflinePlanner::AStar(a) => a.set_record_expanded(record),
            OfflinePlanner::Jps(j) => j.set_record_expanded(record),
        }
    }

    /// What the last search expanded, in order, with its g, when recorded.
    pub fn expanded(&self) -> Vec<(Cell, f64)> {
        match self {
            OfflinePlanner::AStar(a) => a.expanded().collect(),
            OfflinePlanner::Jps(j) => j.expanded().collect(),
        }
    }

    /// Bytes of the search buffers.
    pub fn buffer_bytes(&self) -> usize {
        match self {
            OfflinePlanner::AStar(a) => a.buffer_bytes(),
            OfflinePlanner::Jps(j) => j.buffer_bytes(),
        }
    }
}
