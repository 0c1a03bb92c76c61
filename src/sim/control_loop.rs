//! The control loop both drive modes share: one control period at a time
//! (sense the clock's events, command, record, step the body), with the
//! outcomes that end a drive (reached, timeout, collided, stuck).

use super::{Body, DriveConfig, DriveOutcome, STUCK_DISTANCE, STUCK_TIME, Sample, StuckCause};
use crate::control::{Controller, Target};
use crate::geometry::Point2;
use crate::grid::{Cell, OccupancyGrid, Truth};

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
    /// When the body last touched an obstacle, s.
    last_contact: Option<f64>,
    /// Why the loop ended the drive `stuck`, when it did.
    pub(super) stalled: Option<StuckCause>,
    /// Plan-while-drive's legs in a row that ended before a period passed.
    pub(super) instant_legs: u32,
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
        if config.stop_on_collision {
            body.stop_at_contact();
        }
        ControlLoop {
            body,
            truth,
            controller: Controller::new(config.control, config.limits),
            config,
            samples: Vec::new(),
            t: 0.0,
            steps: 0,
            moved: (at, 0.0),
            last_contact: None,
            stalled: None,
            instant_legs: 0,
        }
    }

    pub(super) fn grid(&self) -> &OccupancyGrid {
        self.truth.grid()
    }

    /// The robot's cell as it believes (where it decides from).
    pub(super) fn cell(&self) -> Option<Cell> {
        self.grid().cell_of(self.body.estimate().point())
    }

    /// The cell the robot believes it is in, or the nearest one when it
    /// believes it is off the grid (the kinematic model has no walls):
    /// where plan-while-drive decides from.
    pub(super) fn nearest_cell(&self) -> Option<Cell> {
        self.grid().nearest_cell(self.body.estimate().point())
    }

    /// Whether the body, now at `at`, has stood (moved less than
    /// [`STUCK_DISTANCE`], m) for more than [`STUCK_TIME`], s: then it is
    /// stalled, pinned when it touched something while it stood, else free.
    #[inline]
    fn stood_too_long(&mut self, at: Point2) -> bool {
        if at.distance(self.moved.0) >= STUCK_DISTANCE {
            self.moved = (at, self.t);
            false
        } else if self.t - self.moved.1 > STUCK_TIME {
            let pinned = self.last_contact.is_some_and(|t| t >= self.moved.1);
            self.stalled = Some(if pinned {
                StuckCause::Contact
            } else {
                StuckCause::Free
            });
            true
        } else {
            false
        }
    }

    /// One control period toward `target`.
    pub(super) fn tick(&mut self, target: &Target, waypoint: usize, cross_track: f64) -> Tick {
        let pose = self.body.pose();
        let estimate = self.body.estimate();
        if !(pose.is_finite() && estimate.is_finite()) {
            self.stalled = Some(StuckCause::Free);
            return Tick::Ended(DriveOutcome::Stuck);
        }
        // The world's triggers see where the robot is, not where it
        // believes it is.
        if let Some(c) = self.grid().cell_of(pose.point()) {
            self.truth.advance(self.t, c);
        }
        let step = self.controller.command(estimate, target);
        let contact = self.body.in_contact();
        if contact {
            self.last_contact = Some(self.t);
        }
        self.samples.push(Sample {
            t: self.t,
            pose,
            estimate,
            velocity: self.body.velocity(),
            command: step.command,
            target: target.point,
            waypoint,
            cell: self.cell(),
            distance: step.distance,
            heading_error: step.heading_error,
            cross_track,
            contact,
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
        if self.config.stop_on_collision && self.body.touched() {
            return Tick::Ended(DriveOutcome::Collided);
        }
        if self.stood_too_long(pose.point()) {
            return Tick::Ended(DriveOutcome::Stuck);
        }
        self.body.step(step.command, dt, self.truth.scene());
        self.steps += 1;
        self.t = self.steps as f64 * dt;
        Tick::Going
    }
}
