//! Driving a plan: the control loop (sense, decide, control, step, record)
//! on a [`Body`], at a fixed control period.
//!
//! Two ways to drive a plan (the assignment's questions 9 to 11), and one
//! to drive a route given from outside:
//! - [`DriveMode::PlanThenDrive`]: the whole path is planned first, then its
//!   waypoints are followed ([`plan_then_drive`]);
//! - [`DriveMode::PlanWhileDrive`]: a [`Pilot`](crate::plan::Pilot) chooses the next cell from
//!   the robot's cell, the robot drives to it, and the pilot decides again
//!   from the cell the robot ended in, which may not be the one it was sent
//!   to ([`plan_while_drive`]);
//! - [`drive_route`]: [`Waypoints`] given (a file, a program), followed as
//!   given by plan-then-drive's loop; nothing is planned.
//!
//! The world's clock advances with the control loop, so timed events happen
//! at their times and triggers fire when the robot's cell enters them.

mod control_loop;
mod drive_route;
mod kinematic;
mod physics;
mod plan_then_drive;
mod plan_while_drive;
mod sensing;

use crate::geometry::{Point2, Pose, Twist};
use crate::grid::Cell;
use crate::named::named_enum;
use crate::plan::{CostModel, Outcome};
use crate::world::{ControlParams, GridParams};
use crate::world::{RobotLimits, Scene};

pub use self::drive_route::{
    MAX_ROUTE_CELLS, MAX_ROUTE_WAYPOINTS, SAME_POINT, WaypointProblem, Waypoints, drive_route,
};
pub use self::kinematic::Kinematic;
pub use self::physics::{
    BodyDraw, Colliders, ContactReport, Episode, MAX_RECTANGLES, MAX_SUBSTEPS, MAX_TRAVEL, Physics,
    PhysicsSetup, Touched, merged_rectangles,
};
pub use self::plan_then_drive::plan_then_drive;
pub use self::plan_while_drive::plan_while_drive;

/// A robot the loop can drive: the kinematic reference or the physics body.
pub trait Body {
    /// The pose now.
    fn pose(&self) -> Pose;
    /// The velocity it executed over the last period.
    fn velocity(&self) -> Twist;
    /// The pose the robot believes it has, on which it is controlled and
    /// decides: the truth, or the physics body's wheel odometry
    /// ([`crate::world::Localization`]).
    fn estimate(&self) -> Pose {
        self.pose()
    }
    /// Executes `command` for one control period of `dt` s, with the world's
    /// obstacles as `scene` has them (`None`: a world without events).
    fn step(&mut self, command: Twist, dt: f64, scene: Option<&Scene>);
    /// Whether the body is in contact with an obstacle now.
    fn in_contact(&self) -> bool {
        false
    }
    /// From now on, end [`Body::step`] at the first contact, however short
    /// (the `stop` collision policy: the body checks every physics step).
    fn stop_at_contact(&mut self) {}
    /// Whether the body has touched an obstacle since it started.
    fn touched(&self) -> bool {
        false
    }
    /// The largest speed (m/s) and |yaw rate| (rad/s) the body executed,
    /// measured by the body itself finer than its samples; `None`: the
    /// metrics take them from the samples.
    fn executed_speeds(&self) -> Option<(f64, f64)> {
        None
    }
    /// Distance from the body to the nearest obstacle now, m, when the body
    /// can measure it.
    fn clearance(&self) -> Option<f64> {
        None
    }
    /// Whether the body can sense obstacles itself ([`Body::ray_hit`]).
    fn can_sense(&self) -> bool {
        false
    }
    /// Where a ray from `from` to `to` first meets an obstacle or wall
    /// (`None`: it reaches `to`, or the body cannot sense).
    fn ray_hit(&self, _from: Point2, _to: Point2) -> Option<Point2> {
        None
    }
    /// The largest executed |dv/dt| (m/s²) and |dω/dt| (rad/s²) the body
    /// measured itself, finer than its samples (the physics body: at every
    /// step, outside contact); `None`: the metrics take them from the
    /// samples' velocities, one a period.
    fn executed_accelerations(&self) -> Option<(f64, f64)> {
        None
    }
}

/// When noise held for [`crate::world::NOISE_PERIOD`] of a body's
/// simulated time is drawn again: the kinematic reference's command noise
/// and the physics body's wheel noise share it, so that the noise a drive
/// feels does not depend on its control period.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct NoiseClock {
    /// Draws made: the next is due at `draws * NOISE_PERIOD` s.
    draws: u64,
}

impl NoiseClock {
    /// Whether a draw is due at time `t`, s, with `slack` s for a clock that
    /// sums its steps in floating point; if so, the next is scheduled at the
    /// next multiple of `NOISE_PERIOD` after `t` (a step longer than it
    /// draws once a step).
    pub(crate) fn due(&mut self, t: f64, slack: f64) -> bool {
        use crate::world::NOISE_PERIOD;
        #[expect(clippy::cast_precision_loss, reason = "draws stay below 2^52")]
        let next = self.draws as f64 * NOISE_PERIOD;
        if t + slack < next {
            return false;
        }
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "a time >= 0 over 0.1 s, below 2^52"
        )]
        let now = ((t + slack) / NOISE_PERIOD).floor() as u64;
        self.draws = now + 1;
        true
    }
}

named_enum! {
    /// How a planner that senses learns the obstacles around the robot.
    pub enum Sensing ("sensing") {
        /// From the planning grid as it is now (line of sight through its
        /// occupied cells).
        Grid = "grid",
        /// From ray casts in the physics world, out to the sensor range:
        /// each cell in range is probed by a ray from the robot to its
        /// centre; a hit marks the planning-grid cell it lands in as
        /// occupied, which is then inflated as the grid preset says. A body
        /// that cannot cast rays (the kinematic reference) senses from the
        /// grid.
        Physics = "physics",
    }
}

named_enum! {
    /// How a plan is driven.
    pub enum DriveMode ("mode") {
        /// Plan the whole path, then follow its waypoints.
        PlanThenDrive = "plan-then-drive",
        /// Decide one cell, drive to it, decide again from where the robot
        /// is.
        PlanWhileDrive = "plan-while-drive",
    }
}

named_enum! {
    /// How a drive ended: a planning outcome, or a collision.
    pub enum DriveOutcome ("outcome") {
        /// The robot came within the goal tolerance.
        Reached = "reached",
        /// No path to drive (or none left on what the planner knows).
        NoPath = "no-path",
        /// The planner was trapped, the loop guard fired, or the robot did
        /// not move for [`STUCK_TIME`].
        Stuck = "stuck",
        /// The run's time limit passed.
        Timeout = "timeout",
        /// The physics body touched an obstacle under the `stop` collision
        /// policy.
        Collided = "collided",
    }
}

named_enum! {
    /// Why a drive ended `stuck`.
    pub enum StuckCause ("stuck cause") {
        /// The body did not move for [`STUCK_TIME`] while touching an
        /// obstacle: pinned.
        Contact = "contact",
        /// The body did not move for [`STUCK_TIME`] touching nothing:
        /// stalled in free space.
        Free = "free",
        /// The planner was trapped (or blocked by the world's events), or
        /// the loop guard fired.
        Planner = "planner",
    }
}

impl From<Outcome> for DriveOutcome {
    fn from(o: Outcome) -> Self {
        match o {
            Outcome::Reached => DriveOutcome::Reached,
            Outcome::NoPath => DriveOutcome::NoPath,
            Outcome::Stuck => DriveOutcome::Stuck,
            Outcome::Timeout => DriveOutcome::Timeout,
        }
    }
}

/// What a drive needs besides the plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveConfig {
    /// Controller gains, tolerances and period.
    pub control: ControlParams,
    /// Velocity and acceleration limits.
    pub limits: RobotLimits,
    /// The run ends with `timeout` past this time, s.
    pub time_limit: f64,
    /// Loop guard of plan-while-drive: most decisions before `stuck`.
    pub max_legs: usize,
    /// End the run with `collided` at the first contact (else record it
    /// and drive on).
    pub stop_on_collision: bool,
    /// How plan-while-drive's sensing planners sense.
    pub sensing: Sensing,
    /// The planning grid's inflation, for obstacles sensed by ray casts.
    pub grid: GridParams,
    /// The robot's radius, m: the clearance its route keeps from the
    /// planning grid's occupied cells where the plan leaves room.
    pub radius: f64,
}

/// What a drive is asked to do: from `start` to `goal`, its cells priced by
/// `model`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trip {
    /// The cost model of the plan's cells.
    pub model: CostModel,
    /// Start point, m.
    pub start: Point2,
    /// Goal point, m.
    pub goal: Point2,
}

/// A robot that has not moved [`STUCK_DISTANCE`] in this long is `stuck`, s.
pub const STUCK_TIME: f64 = 10.0;

/// See [`STUCK_TIME`], m.
pub const STUCK_DISTANCE: f64 = 0.01;

/// One control period of a drive, as recorded at its start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// The pose (the truth).
    pub pose: Pose,
    /// The pose the robot believed it had ([`Body::estimate`]).
    pub estimate: Pose,
    /// The velocity executed over the period before.
    pub velocity: Twist,
    /// The command for the period starting now.
    pub command: Twist,
    /// The target point.
    pub target: Point2,
    /// Index of the target among the drive's waypoints (start = 0).
    pub waypoint: usize,
    /// The robot's cell on the planning grid (`None` outside it).
    pub cell: Option<Cell>,
    /// Distance to the target, m.
    pub distance: f64,
    /// Heading error to the target, rad.
    pub heading_error: f64,
    /// Distance to the planned path, m.
    pub cross_track: f64,
    /// Whether the body touches an obstacle (physics only).
    pub contact: bool,
    /// Distance from the body to the nearest obstacle, m (physics only).
    pub clearance: Option<f64>,
}

/// A finished drive.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    /// Every control period.
    pub samples: Vec<Sample>,
    /// `reached`, `timeout`, `stuck`, `no-path`.
    pub outcome: DriveOutcome,
    /// When the robot came within the goal tolerance, s.
    pub time_to_goal: Option<f64>,
    /// The waypoints driven to, start first.
    pub waypoints: Vec<Point2>,
    /// The cells planned (plan-then-drive) or decided (plan-while-drive).
    pub cells: Vec<Cell>,
    /// Cost of those cells under the cost model.
    pub planned_cost: f64,
    /// Legs that ended in another cell than the one decided.
    pub off_cell: usize,
    /// The smallest distance from the waypoints' polyline to an occupied
    /// cell of the planning grid as the drive began, m (`None`: no
    /// occupied cell).
    pub route_clearance: Option<f64>,
    /// Why the drive ended `stuck` (`None` for any other outcome).
    pub stuck_cause: Option<StuckCause>,
}

impl Drive {
    /// The length of the waypoints' polyline, m (0 when there is none).
    pub fn planned_length(&self) -> f64 {
        self.waypoints
            .windows(2)
            .fold(0.0, |sum, w| sum + w[0].distance(w[1]))
    }

    /// A drive not begun: at `start` (its first waypoint), `reached` until
    /// something else happens.
    pub(crate) fn starting_at(start: Point2) -> Drive {
        Drive {
            samples: Vec::new(),
            outcome: DriveOutcome::Reached,
            time_to_goal: None,
            waypoints: vec![start],
            cells: Vec::new(),
            planned_cost: 0.0,
            off_cell: 0,
            route_clearance: None,
            stuck_cause: None,
        }
    }

    /// Sets `outcome`, and the cause of a `stuck` one: `stalled` (the
    /// control loop's, when it saw the body stop) or the planner's.
    pub(crate) fn end(&mut self, outcome: DriveOutcome, stalled: Option<StuckCause>) {
        self.outcome = outcome;
        self.stuck_cause =
            (outcome == DriveOutcome::Stuck).then(|| stalled.unwrap_or(StuckCause::Planner));
    }
}
