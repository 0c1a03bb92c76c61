//! The course's online A*: the robot knows no obstacle in advance, senses
//! only the 8 neighbours of the cell it stands on, evaluates just those
//! (g + h), moves to the best and forgets the rest (the open set is reset
//! at every step). The path is the sequence of cells visited.
//!
//! Two variants. [`OnlineVariant::NoRevisit`] is the assignment's: a visited
//! cell is never entered again, so the robot is `stuck` when every neighbour
//! is visited or impassable. [`OnlineVariant::Revisit`] may return to visited
//! cells and learns as it goes (LRTA*, Korf, "Real-time heuristic search",
//! 1990): before leaving a cell it raises that cell's heuristic to the best
//! neighbour's cost-plus-heuristic, so a dead end fills up until the robot
//! walks out of it. With an admissible heuristic it reaches every reachable
//! goal on a finite grid; a step limit (the loop guard) ends a run that does
//! not, with the outcome `stuck`.

use super::{OnlineVariant, Pilot, RunLimits, Walk, walk_pilot};
use crate::grid::{Cell, Truth};
use crate::plan::{CostModel, Heuristic};

/// Runs the course's online A* on `truth` from `start` to `goal`, within
/// `limits`.
///
/// ```
/// use gridnav::{OccupancyGrid, World};
/// use gridnav::plan::{online_astar, CostModel, OnlineVariant, Outcome, RunLimits};
/// use gridnav::grid::Truth;
/// let world = World::ds1();
/// let grid = OccupancyGrid::from_world(&world, &world.grid("coarse").unwrap().params).unwrap();
/// let case = world.case("coarse-A").unwrap();
/// let (s, g) = (grid.cell_of(case.start).unwrap(), grid.cell_of(case.goal).unwrap());
/// let limits = RunLimits { max_steps: 1000, speed: 0.5, time_limit: None };
/// let walk = online_astar(&mut Truth::fixed(grid), CostModel::Course,
///                         CostModel::Course.default_heuristic(), s, g, OnlineVariant::NoRevisit, &limits);
/// assert_eq!(walk.outcome, Outcome::Reached);
/// assert_eq!(walk.cells.last(), Some(&g));
/// ```
pub fn online_astar(
    truth: &mut Truth,
    model: CostModel,
    h: Heuristic,
    start: Cell,
    goal: Cell,
    variant: OnlineVariant,
    limits: &RunLimits,
) -> Walk {
    let mut pilot = Pilot::online(truth.grid(), model, h, goal, variant);
    let mut walk = walk_pilot(truth, &mut pilot, model, start, limits);
    walk.evaluated = pilot.effort();
    walk
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point2;
    use crate::grid::{CellState, OccupancyGrid};
    use crate::plan::Outcome;

    const LIMITS: RunLimits = RunLimits {
        max_steps: 500,
        speed: 1.0,
        time_limit: None,
    };

    fn run(
        g: &OccupancyGrid,
        model: CostModel,
        s: Cell,
        t: Cell,
        v: OnlineVariant,
        limits: &RunLimits,
    ) -> Walk {
        let h = model.default_heuristic();
        online_astar(&mut Truth::fixed(g.clone()), model, h, s, t, v, limits)
    }

    /// A U-shaped trap open to the west, the goal east of it:
    /// ```text
    /// . . . . . . . .
    /// . # # # # . . .
    /// . . . . # . G .
    /// . # # # # . . .
    /// . . . . . . . .
    /// ```
    fn trap() -> (OccupancyGrid, Cell, Cell) {
        let mut g = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 8, 5, 1 << 10).unwrap();
        for x in 1..=4 {
            g.set(Cell::new(x, 1), CellState::Occupied);
            g.set(Cell::new(x, 3), CellState::Occupied);
        }
        g.set(Cell::new(4, 2), CellState::Occupied);
        (g, Cell::new(1, 2), Cell::new(6, 2))
    }

    #[test]
    fn online_no_revisit_is_stuck_in_a_trap_and_revisit_gets_out() {
        let (g, s, t) = trap();
        let stuck = run(
            &g,
            CostModel::Octile,
            s,
            t,
            OnlineVariant::NoRevisit,
            &LIMITS,
        );
        assert_eq!(stuck.outcome, Outcome::Stuck);
        // It walked into the dead end and stopped there.
        assert_eq!(stuck.cells.last(), Some(&Cell::new(3, 2)));
        let out = run(&g, CostModel::Octile, s, t, OnlineVariant::Revisit, &LIMITS);
        assert_eq!(out.outcome, Outcome::Reached);
        assert_eq!(out.cells.last(), Some(&t));
        assert!(
            out.cells.iter().any(|c| c.ix == 0),
            "it left the trap westward"
        );
    }

    #[test]
    fn online_walk_is_connected_its_cost_adds_up_and_time_follows_speed() {
        let (g, s, t) = trap();
        for variant in [OnlineVariant::NoRevisit, OnlineVariant::Revisit] {
            let w = run(&g, CostModel::Course, s, t, variant, &LIMITS);
            let mut sum = 0.0;
            let mut length = 0.0;
            for p in w.cells.windows(2) {
                sum += CostModel::Course
                    .step_cost(&g, p[0], p[1])
                    .expect("adjacent, legal");
                length += if p[0].ix != p[1].ix && p[0].iy != p[1].iy {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                };
            }
            assert!((sum - w.cost).abs() < 1e-9);
            // 1 m cells at 1 m/s: the clock reads the length walked.
            assert!((w.times.last().unwrap() - length).abs() < 1e-9);
            assert_eq!(w.times.len(), w.cells.len());
        }
    }

    #[test]
    fn online_step_limit_ends_with_stuck_and_time_limit_with_timeout() {
        let (g, s, t) = trap();
        let limits = RunLimits {
            max_steps: 3,
            ..LIMITS
        };
        let w = run(&g, CostModel::Octile, s, t, OnlineVariant::Revisit, &limits);
        assert_eq!(w.outcome, Outcome::Stuck);
        assert_eq!(w.cells.len(), 4);
        let limits = RunLimits {
            time_limit: Some(2.5),
            ..LIMITS
        };
        let w = run(&g, CostModel::Octile, s, t, OnlineVariant::Revisit, &limits);
        assert_eq!(w.outcome, Outcome::Timeout);
        let last = *w.times.last().unwrap();
        // The last move made ends within the limit; the next would not.
        let longest = g.resolution() * std::f64::consts::SQRT_2 / LIMITS.speed;
        assert!(last <= 2.5 && last + longest > 2.5, "{last}");
    }
}
