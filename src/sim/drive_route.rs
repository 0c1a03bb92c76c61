//! Driving a given route: waypoints from outside the planner (a file, a
//! program), followed as given, start first and goal last, by the loop
//! plan-then-drive uses. Nothing is planned: a waypoint in an obstacle, or
//! a segment through one, is driven as given, and the drive records what
//! happens (contacts, clearance). Points are metres in the world's frame.

use super::plan_then_drive::{follow, planned_drive};
use super::{Body, Drive, DriveConfig, Trip};
use crate::control::Route;
use crate::error::{Error, Result};
use crate::geometry::{Point2, segment_distance};
use crate::grid::Truth;
use crate::plan::{CostModel, Outcome};
use crate::world::Bounds;

/// The most waypoints a route may have.
pub const MAX_ROUTE_WAYPOINTS: usize = 100_000;

/// The most grid cells a route may pass through (its
/// [`crate::grid::OccupancyGrid::route_cells`], kept in the drive): 10^7,
/// 80 MB.
pub const MAX_ROUTE_CELLS: f64 = 1e7;

/// Two consecutive waypoints closer than this are one point, m.
pub const SAME_POINT: f64 = 1e-9;

/// A route to drive as given: 2 to [`MAX_ROUTE_WAYPOINTS`] points inside
/// a world's bounds, finite, no two consecutive ones within
/// [`SAME_POINT`] of each other (such a repeat is refused, not dropped).
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoints {
    points: Vec<Point2>,
}

/// Why a list of points is no route: the waypoint at fault, the field, its
/// value and what was expected.
#[derive(Debug, Clone, PartialEq)]
pub struct WaypointProblem {
    /// The waypoint's index from 0 (for too few, the list's length).
    pub index: usize,
    /// `x`, `y`, `x,y` (a repeat) or `waypoints` (the count).
    pub field: &'static str,
    /// The value as given.
    pub value: String,
    /// What was expected.
    pub expected: String,
}

impl Waypoints {
    /// The first problem of `points` as a route in `bounds`, in order: past
    /// [`MAX_ROUTE_WAYPOINTS`], a coordinate not finite or outside the
    /// bounds, a repeat of the point before; then fewer than 2 points.
    pub fn check(points: &[Point2], bounds: &Bounds) -> Option<WaypointProblem> {
        let problem = |index, field, value: String, expected: String| {
            Some(WaypointProblem {
                index,
                field,
                value,
                expected,
            })
        };
        for (i, p) in points.iter().enumerate() {
            if i >= MAX_ROUTE_WAYPOINTS {
                return problem(
                    i,
                    "waypoints",
                    format!("more than {MAX_ROUTE_WAYPOINTS}"),
                    format!("at most {MAX_ROUTE_WAYPOINTS} waypoints"),
                );
            }
            for (field, v, lo, hi) in [
                ("x", p.x, bounds.min.x, bounds.max.x),
                ("y", p.y, bounds.min.y, bounds.max.y),
            ] {
                if !(v >= lo && v <= hi) {
                    let what = if v.is_finite() {
                        "inside"
                    } else {
                        "finite, inside"
                    };
                    return problem(
                        i,
                        field,
                        crate::error::shown(v),
                        format!("a coordinate in metres {what} the world's bounds ({bounds})"),
                    );
                }
            }
            if i > 0 && p.distance(points[i - 1]) <= SAME_POINT {
                return problem(
                    i,
                    "x,y",
                    p.to_string(),
                    "a point other than the waypoint before it (a repeated waypoint is refused: drop the repeat)".into(),
                );
            }
        }
        (points.len() < 2).then(|| WaypointProblem {
            index: points.len(),
            field: "waypoints",
            value: format!(
                "{} waypoint{}",
                points.len(),
                if points.len() == 1 { "" } else { "s" }
            ),
            expected: "at least 2 waypoints (the start, then the goal)".into(),
        })
    }

    /// The route through `points` in `bounds`.
    ///
    /// # Errors
    /// [`Error::Argument`] naming the first problem [`Waypoints::check`]
    /// finds (as `waypoints[INDEX].FIELD`).
    ///
    /// ```
    /// use gridnav::sim::Waypoints;
    /// use gridnav::{Point2, World};
    /// let world = World::ds1();
    /// let ok = Waypoints::new(vec![Point2::new(0.0, 0.0), Point2::new(1.0, 0.0)], &world.bounds);
    /// assert_eq!(ok.unwrap().length(), 1.0);
    /// assert!(Waypoints::new(vec![Point2::new(0.0, 0.0)], &world.bounds).is_err());
    /// ```
    pub fn new(points: Vec<Point2>, bounds: &Bounds) -> Result<Waypoints> {
        match Waypoints::check(&points, bounds) {
            None => Ok(Waypoints { points }),
            Some(p) => Err(p.into_error()),
        }
    }

    /// The waypoints, start first.
    pub fn points(&self) -> &[Point2] {
        &self.points
    }

    /// The first waypoint, m.
    pub fn start(&self) -> Point2 {
        self.points[0]
    }

    /// The last waypoint, m.
    pub fn goal(&self) -> Point2 {
        self.points[self.points.len() - 1]
    }

    /// The length of the polyline, m.
    pub fn length(&self) -> f64 {
        self.points
            .windows(2)
            .fold(0.0, |sum, w| sum + w[0].distance(w[1]))
    }
}

impl WaypointProblem {
    /// The problem as the library's error, `waypoints[INDEX].FIELD`.
    pub fn into_error(self) -> Error {
        let name = if self.field == "waypoints" {
            "waypoints".to_string()
        } else {
            format!("waypoints[{}].{}", self.index, self.field)
        };
        Error::Argument {
            name,
            value: self.value,
            expected: self.expected,
        }
    }
}

/// Drives `route` as given on `body` (which starts at its first waypoint:
/// placing the body is the caller's), with the world following `truth`'s
/// events, by the loop [`super::plan_then_drive`] follows its waypoints
/// with, aiming at the route's corners (a waypoint on the straight segment
/// between its neighbours is passed through, not steered for; each
/// sample's `waypoint` is its target's index among the route's): the
/// waypoints are the drive's, its cells the planning grid's
/// cells the route passes through
/// ([`crate::grid::OccupancyGrid::route_cells`]) and its planned cost their
/// cost under `model` (a move `model` forbids, such as into an occupied
/// cell under `octile`, adds nothing), its route clearance the
/// waypoints' distance to the grid's occupied cells. The drive ends
/// `reached` within the goal tolerance of the last waypoint.
///
/// Memory: the route's cells, at most
/// [`crate::grid::OccupancyGrid::route_cells_bound`] (a run checks it
/// against [`MAX_ROUTE_CELLS`]).
pub fn drive_route<B: Body + ?Sized>(
    body: &mut B,
    truth: &mut Truth,
    route: &Waypoints,
    model: CostModel,
    config: &DriveConfig,
) -> Drive {
    let grid = truth.grid();
    // Finite points (checked when the route was made): never `None`.
    let cells = grid.route_cells(route.points()).unwrap_or_default();
    let trip = Trip {
        model,
        start: route.start(),
        goal: route.goal(),
    };
    let mut drive = planned_drive(grid, &trip, &cells, Outcome::Reached);
    drive.waypoints = route.points().to_vec();
    drive.route_clearance = grid.route_clearance(&drive.waypoints);
    let corners = corners(route.points());
    let aims = corners.iter().map(|&i| route.points()[i]).collect();
    let path = Route::through(aims, &config.control, &config.limits);
    follow(body, truth, path, Outcome::Reached, config, &mut drive);
    // Each sample's target as an index among the route's own waypoints.
    for sample in &mut drive.samples {
        sample.waypoint = corners[sample.waypoint.min(corners.len() - 1)];
    }
    drive
}

/// The indices of the waypoints of `points` the controller aims at: the
/// first, the last, and every one not within [`SAME_POINT`] of the
/// straight segment from the last one kept to the next (a point on a
/// straight run, such as the cell centres of a plan's `path.csv`, is passed
/// through at speed, as a planned route's straight runs are, instead of
/// being steered for from a cell away). The polyline is the same.
fn corners(points: &[Point2]) -> Vec<usize> {
    let mut kept = vec![0];
    for i in 1..points.len().saturating_sub(1) {
        let from = points[kept[kept.len() - 1]];
        if segment_distance(points[i], from, points[i + 1]) > SAME_POINT {
            kept.push(i);
        }
    }
    kept.push(points.len() - 1);
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bounds() -> Bounds {
        Bounds {
            min: Point2::new(-2.0, -6.0),
            max: Point2::new(5.0, 6.0),
        }
    }

    #[test]
    fn a_straight_run_of_waypoints_is_aimed_at_its_ends() {
        let p = |x, y| Point2::new(x, y);
        let run = [
            p(0.0, 0.0),
            p(0.1, 0.0),
            p(0.2, 0.0),
            p(0.3, 0.1),
            p(0.4, 0.2),
        ];
        assert_eq!(corners(&run), [0, 2, 4]);
        // Back along the same line: the turn is a corner.
        let back = [p(0.0, 0.0), p(1.0, 0.0), p(0.5, 0.0)];
        assert_eq!(corners(&back), [0, 1, 2]);
        assert_eq!(corners(&[p(0.0, 0.0), p(1.0, 0.0)]), [0, 1]);
    }

    #[test]
    fn each_problem_names_its_waypoint_and_field() {
        let b = bounds();
        let p = |x, y| Point2::new(x, y);
        let field = |pts: &[Point2]| Waypoints::check(pts, &b).map(|e| (e.index, e.field));
        assert_eq!(field(&[p(0.0, 0.0), p(1.0, 1.0)]), None);
        assert_eq!(field(&[p(0.0, 0.0)]), Some((1, "waypoints")));
        assert_eq!(field(&[]), Some((0, "waypoints")));
        assert_eq!(field(&[p(0.0, 0.0), p(f64::NAN, 1.0)]), Some((1, "x")));
        assert_eq!(field(&[p(0.0, f64::INFINITY), p(1.0, 1.0)]), Some((0, "y")));
        assert_eq!(field(&[p(0.0, 0.0), p(6.0, 0.0)]), Some((1, "x")));
        assert_eq!(
            field(&[p(0.0, 0.0), p(0.0, 0.0), p(1.0, 0.0)]),
            Some((1, "x,y"))
        );
        // A loop back to an earlier point is a route.
        assert_eq!(field(&[p(0.0, 0.0), p(1.0, 0.0), p(0.0, 0.0)]), None);
        let many: Vec<Point2> = (0..=MAX_ROUTE_WAYPOINTS)
            .map(|i| p(i as f64 * 1e-5, 0.0))
            .collect();
        assert_eq!(field(&many), Some((MAX_ROUTE_WAYPOINTS, "waypoints")));
        let e = Waypoints::new(vec![p(0.0, 0.0), p(9.0, 0.0)], &b).unwrap_err();
        assert!(e.to_string().starts_with("waypoints[1].x is 9"), "{e}");
    }
}
