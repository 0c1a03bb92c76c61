//! The control loop both drive modes share: one control period at a time
//! (sense the clock's events, command, record, step the body), with the
//! outcomes that end a drive (reached, timeout, collided, stuck).

use super::{Body, DriveConfig, DriveOutcome, STUCK_DISTANCE, STUCK_TIME, Sample};
use crate::control::{Controller, Target};
use crate::grid::{Cell, OccupancyGrid};
use crate::plan::Truth;
use crate::world::Point2;

/// The loop's state shared by both modes.
pub(super) struct ControlLoop<'a, B: Body + ?Sized> {
    pub(super) body: &'a mut B,
    pub(super) truth: &'a mut Truth,
    pub(super) controller: Controller,
    pub(super) config: &'a DriveConfig,
    pub(super) samples: Vec<Sample>,
    pub(super) t: f64,
    pub(super) steps: u64,
    /// Where and when the robot last moved [`STUCK_DISTANCE`].
    pub(super) moved: (Point2, f64),
}

/// What one control period ended in.
pub(super) enum Tick {
    Going,
    Reached,
    Ended(DriveOutcome),
}

impl<'a, B: Body + ?Sized> ControlLoop<'a, B> {
    pub(super) fn new(body: &'a mut B, truth: &'a mut Truth, config: &'a DriveConfig) -> Self {
        let at = body.pose().point();
        ControlLoop {
            body,
            truth,
            controller: Controller::new(config.control, config.limits),
            config,
            samples: Vec::new(),
            t: 0.0,
            steps: 0,
            moved: (at, 0.0),
        }
    }

    pub(super) fn grid(&self) -> &OccupancyGrid {
        self.truth.grid()
    }

    pub(super) fn cell(&self) -> Option<Cell> {
        self.grid().cell_of(self.body.pose().point())
    }

    /// One control period toward `target`.
    pub(super) fn tick(&mut self, target: &Target, waypoint: usize, cross_track: f64) -> Tick {
        let pose = self.body.pose();
        if !pose.is_finite() {
            return Tick::Ended(DriveOutcome::Stuck);
        }
        if let Some(c) = self.cell() {
            self.truth.advance(self.t, c);
        }
        let step = self.controller.command(pose, target);
        self.samples.push(Sample {
            t: self.t,
            pose,
            velocity: self.body.velocity(),
            command: step.command,
            target: target.point,
            waypoint,
            cell: self.cell(),
            distance: step.distance,
            heading_error: step.heading_error,
            cross_track,
            contact: self.body.in_contact(),
            clearance: self.body.clearance(),
        });
        if target.is_final && step.distance <= self.config.control.goal_tolerance {
            return Tick::Reached;
        }
        let dt = self.config.control.period;
        // A drive stops at or before its limit: not one period past it
        // (the slack absorbs the rounding of `steps * dt`).
        if self.t + dt > self.config.time_limit + 1e-9 * dt {
            return Tick::Ended(DriveOutcome::Timeout);
        }
        if self.config.stop_on_collision && self.body.in_contact() {
            return Tick::Ended(DriveOutcome::Collided);
        }
        if pose.point().distance(self.moved.0) >= STUCK_DISTANCE {
            self.moved = (pose.point(), self.t);
        } else if self.t - self.moved.1 > STUCK_TIME {
            return Tick::Ended(DriveOutcome::Stuck);
        }
        self.body.step(step.command, dt, self.truth.scene());
        self.steps += 1;
        self.t = self.steps as f64 * dt;
        Tick::Going
    }
}
