//! Waypoints from planned cells, and following them.
//!
//! A [`Route`] keeps the start point, the centres of the cells where the
//! path turns (cells in a straight run lie on the segment between its
//! corners) and the true goal point in place of the goal cell's centre, so
//! the final approach ends on the goal point and never backs up from a cell
//! centre. Each waypoint carries the speed allowed through it (from its turn
//! angle) and the path length left after it, which the controller's braking
//! profiles use.

use super::ControlParams;
use crate::geometry::Point2;
use crate::geometry::{segment_distance, turn_angle};
use crate::grid::{Cell, CellState, OccupancyGrid};
use crate::world::RobotLimits;

/// Where the controller steers, with what the braking profiles need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// The target point, m.
    pub point: Point2,
    /// Speed allowed on reaching it, m/s (0 at the goal).
    pub end_speed: f64,
    /// Path length from it to the goal, m (0 at the goal).
    pub remaining: f64,
    /// Whether it is the goal.
    pub is_final: bool,
}

impl Target {
    /// The goal point: stop there.
    pub fn final_point(point: Point2) -> Self {
        Target {
            point,
            end_speed: 0.0,
            remaining: 0.0,
            is_final: true,
        }
    }
}

/// Waypoints from the start point to the goal point.
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    points: Vec<Point2>,
    end_speeds: Vec<f64>,
    remaining: Vec<f64>,
}

impl Route {
    /// The route through `cells` (a path of 8-adjacent cells of `grid`)
    /// from `start` to `goal` for a robot of `radius` m: the waypoints of
    /// [`route_points`].
    pub fn from_cells(
        grid: &OccupancyGrid,
        cells: &[Cell],
        start: Point2,
        goal: Point2,
        radius: f64,
        params: &ControlParams,
        limits: &RobotLimits,
    ) -> Route {
        Route::through(
            route_points(grid, cells, start, goal, radius),
            params,
            limits,
        )
    }

    /// The route through `points`, start first: at least two points (its
    /// callers, [`Route::from_cells`] and the sim's given routes, which
    /// are validated, make sure of it).
    pub(crate) fn through(
        points: Vec<Point2>,
        params: &ControlParams,
        limits: &RobotLimits,
    ) -> Route {
        let n = points.len();
        let mut end_speeds = vec![0.0; n];
        for i in 1..n.saturating_sub(1) {
            let angle = turn_angle(points[i - 1], points[i], points[i + 1]);
            end_speeds[i] = params.corner_speed_for(angle, limits);
        }
        let mut remaining = vec![0.0; n];
        for i in (0..n.saturating_sub(1)).rev() {
            remaining[i] = remaining[i + 1] + points[i].distance(points[i + 1]);
        }
        Route {
            points,
            end_speeds,
            remaining,
        }
    }

    /// The waypoints, start first.
    pub fn points(&self) -> &[Point2] {
        &self.points
    }

    /// Length through the waypoints, m.
    pub fn length(&self) -> f64 {
        self.remaining.first().copied().unwrap_or(0.0)
    }

    /// The target of waypoint `i`.
    pub fn target(&self, i: usize) -> Target {
        let last = self.points.len() - 1;
        let i = i.min(last);
        Target {
            point: self.points[i],
            end_speed: self.end_speeds[i],
            remaining: self.remaining[i],
            is_final: i == last,
        }
    }

    /// Distance from `p` to the route near waypoint `i`: the nearer of the
    /// segment into `i` and the one before it, m.
    pub fn cross_track(&self, i: usize, p: Point2) -> f64 {
        let i = i.clamp(1, self.points.len() - 1);
        let mut d = segment_distance(p, self.points[i - 1], self.points[i]);
        if i >= 2 {
            d = d.min(segment_distance(p, self.points[i - 2], self.points[i - 1]));
        }
        d
    }
}

/// Follows a route: the current waypoint advances when the robot is within
/// the tolerance of it or has passed it (crossed the line through it
/// perpendicular to the segment into it). The goal is never passed: it is
/// reached within the goal tolerance.
#[derive(Debug, Clone)]
pub struct Follower {
    route: Route,
    index: usize,
}

impl Follower {
    /// Starts on the first segment.
    pub fn new(route: Route) -> Self {
        let index = usize::from(route.points.len() > 1);
        Follower { route, index }
    }

    /// The route.
    pub fn route(&self) -> &Route {
        &self.route
    }

    /// The current waypoint's index.
    pub fn index(&self) -> usize {
        self.index
    }

    /// The current target.
    pub fn target(&self) -> Target {
        self.route.target(self.index)
    }

    /// Advances past the waypoints the robot at `p` has reached; returns
    /// whether the target changed.
    pub fn update(&mut self, p: Point2, tolerance: f64) -> bool {
        let last = self.route.points.len() - 1;
        let mut switched = false;
        while self.index < last
            && leg_done(
                self.route.points[self.index - 1],
                self.route.points[self.index],
                p,
                tolerance,
            )
        {
            self.index += 1;
            switched = true;
        }
        switched
    }
}

/// Whether a robot at `p` on the leg `from -> to` has reached `to`: within
/// `tolerance` of it, or past the line through it perpendicular to the leg.
/// A leg of zero length is reached only within the tolerance.
pub fn leg_done(from: Point2, to: Point2, p: Point2, tolerance: f64) -> bool {
    let (lx, ly) = (to.x - from.x, to.y - from.y);
    let passed = (lx != 0.0 || ly != 0.0) && (p.x - to.x) * lx + (p.y - to.y) * ly >= 0.0;
    p.distance(to) <= tolerance || passed
}

/// The waypoints a disk of `radius` m can follow through `cells` (a path
/// of 8-adjacent cells of `grid`) from `start` to `goal`, at least two:
///
/// - the centres of the cells where the path turns: a straight run lies on
///   the segment between its end cells' centres, inside its cells;
/// - a diagonal move past the corner of an occupied cell bends through the
///   centre of the free side cell ([`bend`]), so no segment passes through
///   an occupied corner; between two occupied side cells (a squeeze the
///   plan chose) it stays diagonal;
/// - the exact start joins the second waypoint directly only where that
///   leg is as clear as the way through the first cell's centre (or keeps
///   `radius` from every occupied cell), else through that centre; the
///   exact goal likewise with the last cell's centre.
///
/// So every segment keeps `radius` from every occupied cell's square
/// unless the plan leaves no room: the start or goal is closer itself, the
/// plan squeezes between diagonally touching occupied cells, or it runs
/// through or beside occupied cells closer than `radius` (cells narrower
/// than the robot, or the `course` model's occupied cells entered).
/// Inflated cells are free space here: the inflation is the planner's
/// margin, this the geometry's.
pub fn route_points(
    grid: &OccupancyGrid,
    cells: &[Cell],
    start: Point2,
    goal: Point2,
    radius: f64,
) -> Vec<Point2> {
    let mut mid = turning_centres(grid, cells);
    // The joins: the first cell's centre goes where the leg from the start
    // past it is as clear, then the last cell's where the leg into the goal
    // is.
    let clear = |a: Point2, b: Point2| {
        grid.segment_clearance(a, b, radius)
            .map_or(radius, |d| d.min(radius))
    };
    let skippable =
        |a: Point2, b: Point2, c: Point2| clear(a, c) >= clear(a, b).min(clear(b, c)) - 1e-12;
    if let Some(&first) = mid.first() {
        let next = mid.get(1).copied().unwrap_or(goal);
        if first.distance(start) > 1e-9 && skippable(start, first, next) {
            mid.remove(0);
        }
    }
    if let Some(&last) = mid.last() {
        let before = mid.len().checked_sub(2).map_or(start, |i| mid[i]);
        if last.distance(goal) > 1e-9 && skippable(before, last, goal) {
            mid.pop();
        }
    }
    let mut points = vec![start];
    for p in mid {
        push_distinct(&mut points, p);
    }
    push_distinct(&mut points, goal);
    if points.len() == 1 {
        points.push(goal);
    }
    points
}

/// The centres of the first and last cells of `cells` and of every cell
/// where the path turns, the path first bent through the side cell of each
/// diagonal move past an occupied corner ([`bend`]).
fn turning_centres(grid: &OccupancyGrid, cells: &[Cell]) -> Vec<Point2> {
    let mut dense: Vec<Cell> = cells.first().copied().into_iter().collect();
    for w in cells.windows(2) {
        if let Some(side) = bend(grid, w[0], w[1]) {
            dense.push(side);
        }
        dense.push(w[1]);
    }
    let step = |a: Cell, b: Cell| {
        (
            i64::from(b.ix) - i64::from(a.ix),
            i64::from(b.iy) - i64::from(a.iy),
        )
    };
    let mut mid: Vec<Point2> = Vec::new();
    for (i, &c) in dense.iter().enumerate() {
        let turns =
            i == 0 || i + 1 == dense.len() || step(dense[i - 1], c) != step(c, dense[i + 1]);
        if turns {
            push_distinct(&mut mid, grid.center_of(c));
        }
    }
    mid
}

/// The side cell a diagonal move `a -> b` bends through: the free one of
/// the two cells beside the corner it passes, when the other is occupied;
/// `None` for a straight move, two free side cells, or two occupied ones.
pub fn bend(grid: &OccupancyGrid, a: Cell, b: Cell) -> Option<Cell> {
    if a.ix == b.ix || a.iy == b.iy {
        return None;
    }
    let (s1, s2) = (Cell::new(b.ix, a.iy), Cell::new(a.ix, b.iy));
    let occupied = |c: Cell| grid.get(c) == Some(CellState::Occupied);
    match (occupied(s1), occupied(s2)) {
        (true, false) => Some(s2),
        (false, true) => Some(s1),
        _ => None,
    }
}

fn push_distinct(points: &mut Vec<Point2>, p: Point2) {
    if points.last().is_none_or(|q| q.distance(p) > 1e-9) {
        points.push(p);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn route_keeps_corners_and_ends_on_the_goal_point() {
        let grid = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 5, 5, 1 << 10).unwrap();
        let cells = [
            Cell::new(0, 0),
            Cell::new(1, 0),
            Cell::new(2, 0),
            Cell::new(3, 1),
            Cell::new(3, 2),
        ];
        let route = Route::from_cells(
            &grid,
            &cells,
            Point2::new(0.5, 0.5),
            Point2::new(3.2, 2.9),
            0.04,
            &ControlParams::default(),
            &RobotLimits::default(),
        );
        let pts = route.points();
        assert_eq!(pts.len(), 4, "{pts:?}");
        assert_eq!(pts[1], Point2::new(2.5, 0.5));
        assert_eq!(pts[2], Point2::new(3.5, 1.5));
        assert_eq!(pts[3], Point2::new(3.2, 2.9));
        let t = route.target(3);
        assert!(t.is_final && t.end_speed == 0.0 && t.remaining == 0.0);
        assert!(route.target(1).end_speed > 0.0);
    }

    #[test]
    fn follower_switches_within_tolerance_or_once_passed() {
        let route = Route::through(
            vec![
                Point2::new(0.0, 0.0),
                Point2::new(1.0, 0.0),
                Point2::new(1.0, 1.0),
            ],
            &ControlParams::default(),
            &RobotLimits::default(),
        );
        let mut f = Follower::new(route);
        assert!(!f.update(Point2::new(0.5, 0.1), 0.05));
        assert!(f.update(Point2::new(1.02, -0.3), 0.05), "passed");
        assert_eq!(f.index(), 2);
        // The goal is never passed.
        assert!(!f.update(Point2::new(1.0, 5.0), 0.05));
        assert_eq!(f.index(), 2);
    }
}
