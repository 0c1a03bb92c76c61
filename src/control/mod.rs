//! The controller: from the robot's pose, its speeds and a target point to
//! a command (v, ω) under the robot's limits (the assignment's question 8).
//!
//! `v = Kp_v·d + Ki_v·∫d` and `ω = Kp_ω·e + Ki_ω·∫e`, with d the distance to the
//! target plus the path left after it (the distance left to stop in) and e
//! the heading error (atan2, wrapped to (-π, π]); Ki = 0 is a
//! plain P controller. What a robot needs beyond that, all here:
//!
//! - **Anti-windup** by conditional integration: an integral grows only
//!   while its output is not saturated (by a cap, the stopping profile or a
//!   turn in place), and is clamped to `integral_limit_*`. Both integrals
//!   restart at every new target, so a waypoint switch does not carry the
//!   last leg's error.
//! - **Slowing down on approach**: v is capped so that braking at the
//!   acceleration limit ends at the target at its `end_speed` (0 at the
//!   goal, a corner speed at a turn), and ω so that braking ends at zero
//!   heading error; both profiles account for one control period of delay.
//! - **Turning in place** when |e| exceeds `turn_in_place` (v is 0; below
//!   it v is scaled by cos e). A robot still rolling when its target is
//!   behind it (|e| > π/2) brakes along its line to a stop before it turns.
//! - **Actuator limits**: the command moves from the previous command by at
//!   most `max_accel·dt` and `max_alpha·dt` and stays within the velocity
//!   caps. The robot only drives forward (v ≥ 0), so it never backs up past
//!   a goal.
//!
//! `course-pi` ([`ControllerKind::CoursePi`]) is the course write-up's
//! controller as written, for comparison: `v = Kp_v·d + Ki_v·Σd` and
//! `ω = Kp_ω·e + Ki_ω·Σe` with d the distance to the waypoint alone and Σ
//! a plain sum over control periods (no period factor, so Ki is in 1/s per
//! period, and no anti-windup: the sums restart only at a new waypoint).
//! No braking profile and no turning in place; only the actuator layer
//! (the acceleration limits per period and the velocity caps) applies, and
//! `integral_limit_*`, `turn_in_place` and `corner_speed` do not.
//!
//! [`Route`] turns planned cells into waypoints with a final approach to the
//! true goal point, and [`Follower`] switches waypoints within a tolerance.

pub mod route;

use crate::geometry::{Pose, Twist, wrap_angle};
use crate::world::RobotLimits;
use crate::world::{ControlParams, ControllerKind};

pub use self::route::{Follower, Route, Target, route_points};

/// The largest speed from which braking at `a` (one period `dt` late) stops
/// within `d` at `v_end`: `v²/(2a) + v·dt/2 = d + v_end²/(2a)`.
pub fn braking_speed(d: f64, v_end: f64, a: f64, dt: f64) -> f64 {
    let half = 0.5 * a * dt;
    (half * half + 2.0 * a * d.max(0.0) + v_end * v_end).sqrt() - half
}

/// The controller's state: its integrals and the last command.
#[derive(Debug, Clone)]
pub struct Controller {
    params: ControlParams,
    limits: RobotLimits,
    int_d: f64,
    int_e: f64,
    last: Twist,
}

/// One control step: the command and what it was computed from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlStep {
    /// The command after the actuator limits.
    pub command: Twist,
    /// Distance to the target, m.
    pub distance: f64,
    /// Heading error to the target, rad, in (-π, π].
    pub heading_error: f64,
}

impl Controller {
    /// A controller at rest.
    pub fn new(params: ControlParams, limits: RobotLimits) -> Self {
        Controller {
            params,
            limits,
            int_d: 0.0,
            int_e: 0.0,
            last: Twist::default(),
        }
    }

    /// Its parameters.
    pub fn params(&self) -> &ControlParams {
        &self.params
    }

    /// The integrals (∫d dt, ∫e dt; for `course-pi` the plain sums Σd,
    /// Σe).
    pub fn integrals(&self) -> (f64, f64) {
        (self.int_d, self.int_e)
    }

    /// Starts a new target: the integrals restart.
    pub fn new_target(&mut self) {
        self.int_d = 0.0;
        self.int_e = 0.0;
    }

    /// The command for a robot at `pose` heading for `target`. When the
    /// target is final and within the goal tolerance the robot brakes.
    pub fn command(&mut self, pose: Pose, target: &Target) -> ControlStep {
        let p = &self.params;
        let (dx, dy) = (target.point.x - pose.x, target.point.y - pose.y);
        let d = dx.hypot(dy);
        let e = if d > 1e-12 {
            wrap_angle(dy.atan2(dx) - pose.theta)
        } else {
            0.0
        };
        let (v_des, w_des) = if target.is_final && d <= p.goal_tolerance {
            (0.0, 0.0)
        } else if p.kind == ControllerKind::CoursePi {
            // The write-up's PI: the errors summed once a period, as
            // written, before they are used.
            self.int_d += d;
            self.int_e += e;
            (
                p.kp_v * d + p.ki_v * self.int_d,
                p.kp_omega * e + p.ki_omega * self.int_e,
            )
        } else {
            self.track(target, d, e)
        };
        let command = self.actuate(Twist::new(v_des, w_des));
        ControlStep {
            command,
            distance: d,
            heading_error: e,
        }
    }

    /// The desired (v, omega) of gridnav's P and PI controllers toward
    /// `target`, `d` m away at heading error `e` rad, before the actuator
    /// layer: PI on the distance left to stop at, under the caps and the
    /// braking profiles, and PI on the heading error, braking to zero
    /// error; the integrals (PI only) held by anti-windup.
    #[inline]
    fn track(&mut self, target: &Target, d: f64, e: f64) -> (f64, f64) {
        let p = &self.params;
        let l = &self.limits;
        let dt = p.period;
        let pi = p.kind == ControllerKind::Pi;
        // Linear: PI on distance under the caps and braking profiles.
        let cap = l
            .max_speed
            .min(braking_speed(d, target.end_speed, l.max_accel, dt))
            .min(braking_speed(d + target.remaining, 0.0, l.max_accel, dt));
        let turning = e.abs() > p.turn_in_place;
        // The distance term is the distance left to stop at: to the
        // target and on to the goal, so that passing through a waypoint
        // does not slow the robot to Kp·d; the caps slow it at corners.
        let to_stop = d + target.remaining;
        let v_pi = p.kp_v * to_stop + if pi { p.ki_v * self.int_d } else { 0.0 };
        let v = if turning {
            0.0
        } else {
            v_pi.min(cap) * e.cos()
        };
        if pi && !turning && v_pi < cap {
            self.int_d = (self.int_d + to_stop * dt).min(p.integral_limit_v);
        }
        // Angular: PI on heading error, braking to zero error.
        let w_cap = l
            .max_omega
            .min(braking_speed(e.abs(), 0.0, l.max_alpha, dt));
        let w_pi = p.kp_omega * e + if pi { p.ki_omega * self.int_e } else { 0.0 };
        if pi && w_pi.abs() < w_cap {
            self.int_e =
                (self.int_e + e * dt).clamp(-p.integral_limit_omega, p.integral_limit_omega);
        }
        // A target behind means stopping first: a robot still rolling
        // brakes along its line (the way it was sent, known free)
        // before it turns round, rather than sweeping a wide arc.
        let behind = e.abs() > std::f64::consts::FRAC_PI_2;
        let w = if behind && self.last.v > l.max_accel * dt {
            0.0
        } else {
            w_pi.clamp(-w_cap, w_cap)
        };
        (v.max(0.0), w)
    }

    /// The actuator layer: at most `max_accel·dt` and `max_alpha·dt` from
    /// the previous command, within the caps, forward only.
    fn actuate(&mut self, want: Twist) -> Twist {
        let l = &self.limits;
        let dt = self.params.period;
        let dv = l.max_accel * dt;
        let dw = l.max_alpha * dt;
        let v = want
            .v
            .clamp(self.last.v - dv, self.last.v + dv)
            .clamp(0.0, l.max_speed);
        let omega = want
            .omega
            .clamp(self.last.omega - dw, self.last.omega + dw)
            .clamp(-l.max_omega, l.max_omega);
        self.last = Twist::new(v, omega);
        self.last
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point2;

    #[test]
    fn braking_speed_stops_in_the_distance() {
        // Brake from v at a, one step late: the distance covered is d.
        let (a, dt) = (0.288, 0.1);
        for d in [0.01, 0.1, 1.0, 3.0] {
            let mut v = braking_speed(d, 0.0, a, dt);
            let mut s = 0.0;
            while v > 0.0 {
                s += v * dt;
                v -= a * dt;
            }
            assert!(s <= d + 1e-9 + a * dt * dt, "d {d}: covered {s}");
        }
    }

    #[test]
    fn commands_respect_the_limits_and_turn_in_place_first() {
        let limits = RobotLimits::default();
        let mut c = Controller::new(ControlParams::default(), limits);
        // Target behind the robot: it turns in place before driving.
        let target = Target::final_point(Point2::new(-2.0, 0.0));
        let step = c.command(Pose::new(0.0, 0.0, 0.0), &target);
        assert!(step.command.v.abs() < 1e-12);
        assert!(step.command.omega > 0.0 && step.command.omega <= 5.579 * 0.1 + 1e-12);
    }

    #[test]
    fn course_pi_is_the_write_ups_sums_without_braking() {
        let limits = RobotLimits {
            max_accel: 100.0,
            max_alpha: 1000.0,
            ..RobotLimits::default()
        };
        let p = ControlParams {
            kind: ControllerKind::CoursePi,
            ..ControlParams::default()
        };
        let mut c = Controller::new(p, limits);
        // A target 0.2 m ahead and 0.1 m left of a robot heading east.
        let target = Target::final_point(Point2::new(0.2, 0.1));
        let pose = Pose::new(0.0, 0.0, 0.0);
        let d = 0.2f64.hypot(0.1);
        let e = 0.1f64.atan2(0.2);
        for n in 1..=3u32 {
            let s = c.command(pose, &target);
            let n = f64::from(n);
            // Plain sums: n periods of the same error, no period factor.
            let v = p.kp_v * d + p.ki_v * n * d;
            let w = p.kp_omega * e + p.ki_omega * n * e;
            assert!(
                (s.command.v - v.min(limits.max_speed)).abs() < 1e-12,
                "v {}",
                s.command.v
            );
            assert!((s.command.omega - w.min(limits.max_omega)).abs() < 1e-12);
            let (sd, se) = c.integrals();
            assert!((sd - n * d).abs() < 1e-12 && (se - n * e).abs() < 1e-12);
        }
        // A target behind: no turning in place, the robot drives an arc.
        let mut c = Controller::new(p, limits);
        let s = c.command(pose, &Target::final_point(Point2::new(-1.0, 0.1)));
        assert!(s.command.v > 0.1 && s.command.omega > 0.0);
        // No anti-windup: the sum grows without bound while the robot is
        // pinned (here the velocity caps hold the command).
        let mut c = Controller::new(p, limits);
        let far = Target::final_point(Point2::new(3.0, 0.0));
        for _ in 0..1000 {
            c.command(pose, &far);
        }
        assert!((c.integrals().0 - 3000.0).abs() < 1e-9);
    }

    #[test]
    fn integrals_stay_bounded_when_the_target_cannot_be_reached() {
        let limits = RobotLimits::default();
        let p = ControlParams::default();
        let mut c = Controller::new(p, limits);
        let target = Target::final_point(Point2::new(0.3, 0.2));
        // The robot never moves (pinned against a wall, say).
        for _ in 0..100_000 {
            let s = c.command(Pose::new(0.0, 0.0, 0.4), &target);
            assert!(s.command.v <= limits.max_speed && s.command.omega.abs() <= limits.max_omega);
        }
        let (d, e) = c.integrals();
        assert!(d.abs() <= p.integral_limit_v && e.abs() <= p.integral_limit_omega);
    }
}
