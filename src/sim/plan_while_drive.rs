//! Plan while driving: a pilot chooses the next cell from the robot's cell,
//! the robot drives to it, and the pilot decides again from the cell the
//! robot ended in, which may not be the one it was sent to (questions 10
//! and 11).

use super::control_loop::{ControlLoop, Tick};
use super::sensing::sense_by_rays;
use super::{Body, Drive, DriveConfig, DriveOutcome, Sensing, Trip};
use crate::control::{
    Target, braking_speed, route::leg_done, route::segment_distance, route::turn_angle,
};
use crate::grid::{Cell, GridParams, OccupancyGrid};
use crate::plan::{Decision, Pilot, Truth};
use crate::world::Point2;

/// Drives `pilot`'s decisions from `start` to `goal` on `body`: after each
/// decision the robot drives to the chosen cell's centre (the goal point
/// for the goal cell), then the pilot decides from the cell the robot is in.
/// A leg ends when the robot is within the waypoint tolerance of its target
/// or has passed it, or after a leg time budget (10 s plus four times the
/// leg at top speed).
pub fn plan_while_drive<B: Body + ?Sized>(
    body: &mut B,
    truth: &mut Truth,
    pilot: &mut Pilot,
    trip: &Trip,
    config: &DriveConfig,
) -> Drive {
    let Trip { model, start, goal } = *trip;
    let mut drive = Drive::starting_at(start);
    let Some(mut here) = truth.grid().cell_of(start) else {
        drive.outcome = DriveOutcome::NoPath;
        return drive;
    };
    drive.cells.push(here);
    let mut lp = ControlLoop::new(body, truth, config);
    let p = config.control;
    let goal_cell = pilot.goal();
    let mut legs = 0;
    // What ray casts have found so far (physics sensing): occupied cells,
    // uninflated (a cell stays as last observed until a ray observes it),
    // and the same inflated as the grid preset says, the map the pilot
    // senses from; kept up to date around the cells that change.
    let mut observed: Option<(OccupancyGrid, OccupancyGrid)> = None;
    let outcome = 'drive: loop {
        if legs == config.max_legs {
            break DriveOutcome::Stuck;
        }
        legs += 1;
        let decision = match (config.sensing, pilot.sensed_ahead()) {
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
        };
        let (target, next) = match decision {
            Decision::Arrived => (Target::final_point(goal), goal_cell),
            Decision::NoPath => break DriveOutcome::NoPath,
            Decision::Stuck => break DriveOutcome::Stuck,
            Decision::Next(next) => {
                let Some(cost) = model.leave_cost(lp.grid(), here, next) else {
                    break DriveOutcome::Stuck;
                };
                drive.planned_cost += cost;
                drive.cells.push(next);
                let target = leg_target(lp.grid(), pilot, here, next, goal, config);
                (target, next)
            }
        };
        // The leg ends in `next` (its centre is the waypoint); the target
        // the robot steers for may lie further along the plan.
        let leg_end = if target.is_final {
            target.point
        } else {
            lp.grid().center_of(next)
        };
        let from = *drive.waypoints.last().unwrap_or(&start);
        let previous = drive
            .waypoints
            .len()
            .checked_sub(2)
            .map(|i| drive.waypoints[i]);
        drive.waypoints.push(leg_end);
        let waypoint = drive.waypoints.len() - 1;
        lp.controller.new_target();
        // "Passed" is judged along the leg from where the robot is now: the
        // pilot may send it back to a cell it has just left.
        let leg_start = lp.body.pose().point();
        let budget = lp.t + 10.0 + 4.0 * leg_start.distance(target.point) / config.limits.max_speed;
        loop {
            let at = lp.body.pose().point();
            // A leg ends once the robot has left the cell it started from:
            // on a grid finer than twice the waypoint tolerance the next
            // cell's centre is within the tolerance from the start.
            if !target.is_final
                && leg_done(leg_start, leg_end, at, p.waypoint_tolerance)
                && lp.cell() != Some(here)
            {
                break;
            }
            if !target.is_final && lp.t > budget {
                break;
            }
            let mut cross = segment_distance(at, from, leg_end);
            if let Some(prev) = previous {
                cross = cross.min(segment_distance(at, prev, from));
            }
            match lp.tick(&target, waypoint, cross) {
                Tick::Going => {}
                Tick::Reached => {
                    drive.time_to_goal = Some(lp.t);
                    break 'drive DriveOutcome::Reached;
                }
                Tick::Ended(o) => break 'drive o,
            }
        }
        let now = lp.cell().unwrap_or(here);
        if now != next {
            drive.off_cell += 1;
        }
        here = now;
    };
    drive.samples = lp.samples;
    drive.outcome = outcome;
    drive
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
    let step = |a: Cell, b: Cell| {
        (
            i64::from(b.ix) - i64::from(a.ix),
            i64::from(b.iy) - i64::from(a.iy),
        )
    };
    let origin = grid.center_of(here);
    let sensed = pilot.sensed_ahead().map(|r| r * grid.resolution());
    let within = |c: Cell| sensed.is_none_or(|r| origin.distance(grid.center_of(c)) <= r + 1e-9);
    // The straight run: the plan's cells after `next` in the same direction.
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

/// The most cells a plan-while-drive leg looks ahead along the plan.
const RUN_CELLS: usize = 64;
