//! Plan then drive: the whole path is planned first, then its waypoints are
//! followed (the assignment's question 9).

use super::control_loop::{ControlLoop, Tick};
use super::{Body, Drive, DriveConfig, DriveOutcome, Trip};
use crate::control::{Follower, Route};
use crate::grid::{Cell, OccupancyGrid, Truth};
use crate::plan::Outcome;

/// The drive of the plan `cells` before it starts: the cells, their cost on
/// `grid`, the plan's outcome `end`, and the trip's start as its only
/// waypoint (a drive with no plan stays there).
pub(super) fn planned_drive(
    grid: &OccupancyGrid,
    trip: &Trip,
    cells: &[Cell],
    end: Outcome,
) -> Drive {
    let planned_cost: f64 = cells
        .windows(2)
        .filter_map(|w| trip.model.step_cost(grid, w[0], w[1]))
        .fold(0.0, |sum, c| sum + c);
    Drive {
        samples: Vec::new(),
        outcome: end.into(),
        time_to_goal: None,
        waypoints: vec![trip.start],
        cells: cells.to_vec(),
        planned_cost,
        off_cell: 0,
        route_clearance: None,
        stuck_cause: None,
    }
}

/// Drives `cells` (planned beforehand, 8-adjacent) from `start` to `goal`
/// on `body`, with the world following `truth`'s events. `end` is the
/// plan's outcome: a partial plan (`stuck`, `timeout`) is driven to its last
/// cell and the drive ends with that outcome.
pub fn plan_then_drive<B: Body + ?Sized>(
    body: &mut B,
    truth: &mut Truth,
    trip: &Trip,
    cells: &[Cell],
    end: Outcome,
    config: &DriveConfig,
) -> Drive {
    let Trip { start, goal, .. } = *trip;
    let grid = truth.grid().clone();
    let mut drive = planned_drive(&grid, trip, cells, end);
    if cells.is_empty() || end == Outcome::NoPath {
        drive.outcome = DriveOutcome::NoPath;
        return drive;
    }
    let stop = if end == Outcome::Reached {
        goal
    } else {
        grid.center_of(cells[cells.len() - 1])
    };
    let route = Route::from_cells(
        &grid,
        cells,
        start,
        stop,
        config.radius,
        &config.control,
        &config.limits,
    );
    drive.waypoints = route.points().to_vec();
    drive.route_clearance = grid.route_clearance(&drive.waypoints);
    follow(body, truth, route, end, config, &mut drive);
    drive
}

/// Follows `route` on `body` from its first waypoint until the robot comes
/// within the goal tolerance of its last (the drive then ends `end`, with
/// its time to goal when `end` is `reached`) or the control loop ends the
/// drive; records the samples and the outcome into `drive`. The loop
/// [`plan_then_drive`] and [`super::drive_route`] share.
pub(super) fn follow<B: Body + ?Sized>(
    body: &mut B,
    truth: &mut Truth,
    route: Route,
    end: Outcome,
    config: &DriveConfig,
    drive: &mut Drive,
) {
    let mut follower = Follower::new(route);
    let mut lp = ControlLoop::new(body, truth, config);
    let tolerance = config.control.waypoint_tolerance;
    let outcome = loop {
        // The robot switches waypoints where it believes it is (its
        // estimate); the tracking error is measured on the truth.
        if follower.update(lp.body.estimate().point(), tolerance) {
            lp.controller.new_target();
        }
        let i = follower.index();
        let cross = follower.route().cross_track(i, lp.body.pose().point());
        match lp.tick(&follower.target(), i, cross) {
            Tick::Going => {}
            Tick::Reached => {
                drive.time_to_goal = (end == Outcome::Reached).then_some(lp.t);
                break end.into();
            }
            Tick::Ended(o) => break o,
        }
    };
    let stalled = lp.stalled;
    drive.samples = lp.samples;
    drive.end(outcome, stalled);
}
