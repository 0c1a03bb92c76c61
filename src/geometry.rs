//! Geometry of the plane, the ground floor: points, poses, speeds, angles
//! and segments. SI units: metres, radians, seconds; headings are
//! counter-clockwise from `+x`.

use std::f64::consts::PI;
use std::fmt;

/// A point of the plane, in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point2 {
    /// East coordinate, m.
    pub x: f64,
    /// North coordinate, m.
    pub y: f64,
}

impl Point2 {
    /// A point from its coordinates in metres.
    pub const fn new(x: f64, y: f64) -> Self {
        Point2 { x, y }
    }

    /// Euclidean distance to `other`, m.
    pub fn distance(self, other: Point2) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }
}

impl fmt::Display for Point2 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {})", self.x, self.y)
    }
}

/// A pose in the plane: position, m, and heading, rad (counter-clockwise
/// from `+x`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Heading, rad.
    pub theta: f64,
}

impl Pose {
    /// A pose.
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Pose { x, y, theta }
    }

    /// The position.
    pub fn point(self) -> Point2 {
        Point2::new(self.x, self.y)
    }

    /// Whether every component is finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

/// Linear and angular speed: a command or a measured velocity.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Twist {
    /// Linear speed along the heading, m/s.
    pub v: f64,
    /// Angular speed, rad/s (counter-clockwise positive).
    pub omega: f64,
}

impl Twist {
    /// A twist.
    pub const fn new(v: f64, omega: f64) -> Self {
        Twist { v, omega }
    }
}

/// Snaps `q` to the nearest integer when it is within 1e-9 (relative) of
/// it (a count of cells that floating point left a hair off a whole one).
pub(crate) fn snap(q: f64) -> f64 {
    let r = q.round();
    if (q - r).abs() <= 1e-9 * r.abs().max(1.0) {
        r
    } else {
        q
    }
}

/// Wraps an angle to (-π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI { w - 2.0 * PI } else { w }
}

/// The turn at `b` from the segment `a -> b` to `b -> c`, rad in [0, π].
pub fn turn_angle(a: Point2, b: Point2, c: Point2) -> f64 {
    let h1 = (b.y - a.y).atan2(b.x - a.x);
    let h2 = (c.y - b.y).atan2(c.x - b.x);
    wrap_angle(h2 - h1).abs()
}

/// Distance from `p` to the segment `a`-`b`, m.
pub fn segment_distance(p: Point2, a: Point2, b: Point2) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let l2 = dx * dx + dy * dy;
    if l2 <= 0.0 {
        return p.distance(a);
    }
    let t = (((p.x - a.x) * dx + (p.y - a.y) * dy) / l2).clamp(0.0, 1.0);
    p.distance(Point2::new(a.x + t * dx, a.y + t * dy))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_is_in_half_open_interval() {
        assert!((wrap_angle(PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!(wrap_angle(0.0).abs() < 1e-15);
    }
}
