//! Plan while driving: a pilot chooses the next cell from the robot's cell,
//! the robot drives to it, and the pilot decides again from the cell the
//! robot ended in, which may not be the one it was sent to (questions 10
//! and 11).

use super::control_loop::{ControlLoop, Tick};
use super::sensing::sense_by_rays;
use super::{Body, Drive, DriveConfig, DriveOutcome, Sensing, Trip};
use crate::control::{
    Target, braking_speed,
    route::{bend, leg_done},
};
use crate::geometry::Point2;
use crate::geometry::{segment_distance, turn_angle};
use crate::grid::{Cell, OccupancyGrid, Truth};
use crate::plan::{Decision, Pilot};
use crate::world::GridParams;

/// Drives `pilot`'s decisions from `start` to `goal` on `body`: after each
/// decision the robot drives to the chosen cell's centre (the goal point
/// for the goal cell), then the pilot decides from the cell the robot is in.
/// A leg ends when the robot is within the waypoint tolerance of its end or
/// has passed it, and out of the cell it started from, or after a leg time
/// budget (10 s plus four times the leg at top speed). Where the plan leaves
/// room the route keeps the robot's radius from the occupied cells as
/// [`crate::control::route_points`] does: through the free side cell of a
/// diagonal move past an occupied corner, and through the start's or the
/// goal's cell centre where the direct leg is less clear.
pub fn plan_while_drive<B: Body + ?Sized>(
    body: &mut B,
    truth: &mut Truth,
    pilot: &mut Pilot,
    trip: &Trip,
    config: &DriveConfig,
) -> Drive {
    let Trip { start, .. } = *trip;
    let mut drive = Drive::starting_at(start);
    let Some(mut here) = truth.grid().cell_of(start) else {
        drive.outcome = DriveOutcome::NoPath;
        return drive;
    };
    drive.cells.push(here);
    // The route's clearance is measured on the planning grid as the drive
    // began (a world's events change it later).
    let planning = truth.grid().clone();
    let mut lp = ControlLoop::new(body, truth, config);
    let mut legs = 0;
    // What ray casts have found so far (physics sensing; see `decide_in`).
    let mut observed: Option<(OccupancyGrid, OccupancyGrid)> = None;
    let outcome = loop {
        if legs == config.max_legs {
            break DriveOutcome::Stuck;
        }
        legs += 1;
        let decision = decide_in(&mut lp, pilot, &mut observed, here, config);
        let (target, next) =
            match record_moves(decision, lp.grid(), pilot, &mut drive, here, trip, config) {
                Ok(m) => m,
                Err(o) => break o,
            };
        let first = legs == 1;
        match drive_move(
            &mut lp,
            &mut drive,
            (here, next),
            target,
            first,
            trip,
            config,
        ) {
            Leg::Done => {}
            Leg::Reached => break DriveOutcome::Reached,
            Leg::Ended(o) => break o,
        }
        let now = lp.nearest_cell().unwrap_or(here);
        if now != next {
            drive.off_cell += 1;
        }
        here = now;
    };
    let stalled = lp.stalled;
    drive.samples = lp.samples;
    drive.route_clearance = planning.route_clearance(&drive.waypoints);
    drive.end(outcome, stalled);
    drive
}

/// The pilot's decision in `here`: on the map the body's rays have
/// `observed` so far (physics sensing, when the body can sense and the
/// pilot senses ahead), else on the grid. That map is the occupied cells
/// found, uninflated (a cell stays as last observed until a ray observes
/// it), and the same inflated as the grid preset says, the map the pilot
/// senses from; kept up to date around the cells that change.
fn decide_in<B: Body + ?Sized>(
    lp: &mut ControlLoop<'_, B>,
    pilot: &mut Pilot,
    observed: &mut Option<(OccupancyGrid, OccupancyGrid)>,
    here: Cell,
    config: &DriveConfig,
) -> Decision {
    match (config.sensing, pilot.sensed_ahead()) {
        (Sensing::Physics, Some(range)) if lp.body.can_sense() => {
            let (seen, planning) = observed.get_or_insert_with(|| {
                let seen = lp.grid().with_obstacles(&[], &GridParams::default());
                let planning = seen.with_obstacles(&[], &config.grid);
                (seen, planning)
            });
            let changed = sense_by_rays(&*lp.body, seen, here, range);
            planning.reinflate_around(seen, &changed, &config.grid);
            pilot.decide(planning, here)
        }
        _ => pilot.decide(lp.grid(), here),
    }
}

/// Records the pilot's `decision` in `here` in the drive: first the cells
/// of the plan the robot went through past the one it was sent to (the
/// offline pilot carries on along its plan), then the move decided. Returns
/// the leg's target and the cell it ends in, or how the drive ends.
fn record_moves(
    decision: Decision,
    grid: &OccupancyGrid,
    pilot: &mut Pilot,
    drive: &mut Drive,
    here: Cell,
    trip: &Trip,
    config: &DriveConfig,
) -> Result<(Target, Cell), DriveOutcome> {
    let Trip { model, goal, .. } = *trip;
    for c in pilot.take_passed() {
        let last = *drive.cells.last().unwrap_or(&c);
        drive.planned_cost += model.leave_cost(grid, last, c).unwrap_or(0.0);
        drive.cells.push(c);
    }
    match decision {
        Decision::Arrived => Ok((Target::final_point(goal), pilot.goal())),
        Decision::NoPath => Err(DriveOutcome::NoPath),
        Decision::Stuck => Err(DriveOutcome::Stuck),
        Decision::Next(next) => {
            let Some(cost) = model.leave_cost(grid, here, next) else {
                return Err(DriveOutcome::Stuck);
            };
            drive.planned_cost += cost;
            drive.cells.push(next);
            Ok((leg_target(grid, pilot, here, next, goal, config), next))
        }
    }
}

/// Drives the decided move `here -> next` toward `target`: through its
/// [`detours`] first (the `first` leg from the trip's start), then the leg
/// that ends in `next` (its centre is the waypoint; the target the robot
/// steers for may lie further along the plan).
fn drive_move<B: Body + ?Sized>(
    lp: &mut ControlLoop<'_, B>,
    drive: &mut Drive,
    (here, next): (Cell, Cell),
    target: Target,
    first: bool,
    trip: &Trip,
    config: &DriveConfig,
) -> Leg {
    let goal = trip.goal;
    let from = *drive.waypoints.last().unwrap_or(&trip.start);
    let (vias, target) = detours(lp.grid(), (here, next), from, first, target, goal, config);
    for via in vias {
        let leg = Target {
            point: via,
            end_speed: config
                .control
                .corner_speed_for(std::f64::consts::FRAC_PI_2, &config.limits),
            remaining: via.distance(goal),
            is_final: false,
        };
        match drive_leg(lp, drive, &leg, via, None, config) {
            Leg::Done => {}
            ended => return ended,
        }
    }
    let leg_end = if target.is_final {
        target.point
    } else {
        lp.grid().center_of(next)
    };
    drive_leg(lp, drive, &target, leg_end, Some(here), config)
}

/// How a leg of a drive ended.
enum Leg {
    /// At its end: decide again.
    Done,
    /// Within the goal tolerance of the goal.
    Reached,
    /// The drive ended.
    Ended(DriveOutcome),
}

/// Drives one leg toward `target`, ending at `leg_end` (pushed as a
/// waypoint): within the waypoint tolerance of it or past it, and, for a
/// decided move, out of the cell it is `leaving` (on a grid finer than
/// twice the tolerance the next cell's centre is within the tolerance from
/// the start), or after a leg time budget (10 s plus four times the leg at
/// top speed).
fn drive_leg<B: Body + ?Sized>(
    lp: &mut ControlLoop<'_, B>,
    drive: &mut Drive,
    target: &Target,
    leg_end: Point2,
    leaving: Option<Cell>,
    config: &DriveConfig,
) -> Leg {
    let p = config.control;
    let (from, previous, waypoint) = push_waypoint(drive, leg_end);
    lp.controller.new_target();
    // "Passed" is judged along the leg from where the robot is now: the
    // pilot may send it back to a cell it has just left. The robot judges
    // it from where it believes it is (its estimate: the truth unless it
    // steers by odometry); the tracking error is measured on the truth.
    let leg_start = lp.body.estimate().point();
    let budget = lp.t + 10.0 + 4.0 * leg_start.distance(target.point) / config.limits.max_speed;
    // A leg may end before its first period (the robot already past the
    // next cell's centre within the tolerance): the pilot then decides
    // again at once. Past `INSTANT_LEGS` such legs in a row the leg drives
    // a period first, so that every simulated period costs at most that
    // many decisions (and the clock reaches the time limit).
    let instant = lp.instant_legs < INSTANT_LEGS;
    let ticks = lp.steps;
    loop {
        let at = lp.body.pose().point();
        let believed = lp.body.estimate().point();
        // A robot that believes it is off the grid (the kinematic model has
        // no walls) is in the cell nearest to it.
        let left = leaving.is_none_or(|here| lp.nearest_cell() != Some(here));
        if !target.is_final
            && leg_done(leg_start, leg_end, believed, p.waypoint_tolerance)
            && left
            && (instant || lp.steps > ticks)
        {
            lp.instant_legs = if lp.steps > ticks {
                0
            } else {
                lp.instant_legs + 1
            };
            return Leg::Done;
        }
        if !target.is_final && lp.t > budget {
            lp.instant_legs = 0;
            return Leg::Done;
        }
        let cross = cross_track(at, (previous, from, leg_end));
        match lp.tick(target, waypoint, cross) {
            Tick::Going => {}
            Tick::Reached => {
                drive.time_to_goal = Some(lp.t);
                return Leg::Reached;
            }
            Tick::Ended(o) => return Leg::Ended(o),
        }
    }
}

/// Pushes the leg's end `leg_end` as the drive's newest waypoint: returns
/// the leg's start (the waypoint before, or `leg_end` for the first), the
/// waypoint before that, and the new waypoint's index.
fn push_waypoint(drive: &mut Drive, leg_end: Point2) -> (Point2, Option<Point2>, usize) {
    let from = *drive.waypoints.last().unwrap_or(&leg_end);
    let previous = drive
        .waypoints
        .len()
        .checked_sub(2)
        .map(|i| drive.waypoints[i]);
    drive.waypoints.push(leg_end);
    (from, previous, drive.waypoints.len() - 1)
}

/// The cross-track error at `at`, m: its distance from the leg `from ->
/// leg_end` or from the leg before it (`previous -> from`), the nearer.
fn cross_track(at: Point2, (previous, from, leg_end): (Option<Point2>, Point2, Point2)) -> f64 {
    let mut cross = segment_distance(at, from, leg_end);
    if let Some(prev) = previous {
        cross = cross.min(segment_distance(at, prev, from));
    }
    cross
}

/// Where the leg of the move `here -> next` goes before its target, so that
/// the route keeps the robot's radius from occupied cells where the plan
/// leaves room: through the free side cell of a diagonal move past an
/// occupied corner ([`bend`]), and from the exact start (`first` leg, from
/// `from`), or into the exact goal, through the cell's centre where the
/// direct leg is less clear. Returns the points, and the target (a target
/// steering for the goal along a run steers for the goal cell's centre
/// when the goal's own leg is less clear).
fn detours(
    grid: &OccupancyGrid,
    (here, next): (Cell, Cell),
    from: Point2,
    first: bool,
    mut target: Target,
    goal: Point2,
    config: &DriveConfig,
) -> (Vec<Point2>, Target) {
    let mut vias = Vec::new();
    if first && from.distance(grid.center_of(here)) > 1e-9 {
        let (c, n) = (grid.center_of(here), grid.center_of(next));
        if !joins_directly(grid, from, c, n, config.radius) {
            vias.push(c);
        }
    }
    if let Some(side) = bend(grid, here, next) {
        vias.push(grid.center_of(side));
        // Round the bend: the leg then ends on `next`'s centre, not further
        // along a diagonal run that would pass the corner again.
        if !target.is_final {
            let corner = config
                .control
                .corner_speed_for(std::f64::consts::FRAC_PI_2, &config.limits);
            target = Target {
                point: grid.center_of(next),
                end_speed: target.end_speed.min(corner),
                remaining: grid.center_of(next).distance(goal),
                is_final: false,
            };
        }
    }
    if let Some(goal_cell) = grid.cell_of(goal).filter(|_| target.point == goal) {
        let c = grid.center_of(goal_cell);
        let before =
            vias.last()
                .copied()
                .unwrap_or(if first { from } else { grid.center_of(here) });
        if c.distance(goal) > 1e-9 && !joins_directly(grid, before, c, goal, config.radius) {
            if target.is_final {
                vias.push(c);
            } else {
                target.point = c;
            }
        }
    }
    (vias, target)
}

/// Whether the leg `a -> c` keeps as far from the occupied cells (up to
/// `radius`) as the way through `b`.
fn joins_directly(grid: &OccupancyGrid, a: Point2, b: Point2, c: Point2, radius: f64) -> bool {
    let clear = |p: Point2, q: Point2| {
        grid.segment_clearance(p, q, radius)
            .map_or(radius, |d| d.min(radius))
    };
    clear(a, c) >= clear(a, b).min(clear(b, c)) - 1e-12
}

/// The plan's straight run from the move `here -> next`: its cells after
/// `next` in the same direction, within the `sensed` range, m, of `here`'s
/// centre (when the pilot senses) and not past the goal. Returns the cell
/// before the run's last, its last, and the plan's cell after it.
fn straight_run(
    grid: &OccupancyGrid,
    pilot: &Pilot,
    (here, next): (Cell, Cell),
    sensed: Option<f64>,
) -> (Cell, Cell, Option<Cell>) {
    let step = |a: Cell, b: Cell| {
        (
            i64::from(b.ix) - i64::from(a.ix),
            i64::from(b.iy) - i64::from(a.iy),
        )
    };
    let origin = grid.center_of(here);
    let within = |c: Cell| sensed.is_none_or(|r| origin.distance(grid.center_of(c)) <= r + 1e-9);
    let ahead = pilot.plan_after(RUN_CELLS);
    let direction = step(here, next);
    let (mut last, mut before) = (next, here);
    let mut after = None;
    for &c in &ahead {
        if step(last, c) == direction && within(c) && last != pilot.goal() {
            (before, last) = (last, c);
        } else {
            after = Some(c);
            break;
        }
    }
    (before, last, after)
}

/// The target of a plan-while-drive leg from `here` to `next`: the goal
/// point (final when `next` is the goal cell) when the plan's straight run
/// through `next` ends there, else the centre of the run's last cell (the
/// plan's next corner), passed at the speed its turn allows (when the
/// pilot knows the cell after it) and never faster than the robot can stop
/// within what it sensed from `here`. The robot steers for the corner and
/// the leg still ends in `next`, where the pilot decides again: it does not
/// slow for every cell of a straight run. A sensing pilot's run stops at
/// the edge of what it sensed.
fn leg_target(
    grid: &OccupancyGrid,
    pilot: &Pilot,
    here: Cell,
    next: Cell,
    goal: Point2,
    config: &DriveConfig,
) -> Target {
    let p = &config.control;
    if next == pilot.goal() {
        return Target::final_point(goal);
    }
    let origin = grid.center_of(here);
    let sensed = pilot.sensed_ahead().map(|r| r * grid.resolution());
    let (before, last, after) = straight_run(grid, pilot, (here, next), sensed);
    if last == pilot.goal() {
        // The run ends on the goal: steer for the goal point, ready to stop
        // there, and still decide again in `next`.
        return Target {
            is_final: false,
            ..Target::final_point(goal)
        };
    }
    let centre = grid.center_of(last);
    let mut end_speed = after.map_or(p.corner_speed, |after| {
        let angle = turn_angle(grid.center_of(before), centre, grid.center_of(after));
        p.corner_speed_for(angle, &config.limits)
    });
    if let Some(range) = sensed {
        let known = range - origin.distance(centre);
        end_speed = end_speed.min(braking_speed(
            known.max(0.0),
            0.0,
            config.limits.max_accel,
            p.period,
        ));
    }
    Target {
        point: centre,
        end_speed,
        remaining: centre.distance(goal),
        is_final: false,
    }
}

/// The most legs in a row that may end before a control period passes
/// (each one decision of the pilot): more cells than a waypoint tolerance
/// of 0.05 m spans on a 0.01 m grid.
const INSTANT_LEGS: u32 = 8;

/// The most cells a plan-while-drive leg looks ahead along the plan.
const RUN_CELLS: usize = 64;
