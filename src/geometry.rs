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

/// Distance from the segment `a`-`b` to the axis-aligned rectangle
/// `[min, max]` (0 when they meet), m: exact, as the nearer of each
/// segment end to the rectangle and each rectangle corner to the segment
/// when they do not meet (two disjoint convex sets are nearest at a vertex
/// of one of them).
pub fn segment_rect_distance(a: Point2, b: Point2, min: Point2, max: Point2) -> f64 {
    if segment_meets_rect(a, b, min, max) {
        return 0.0;
    }
    let to_rect = |p: Point2| {
        let dx = (min.x - p.x).max(0.0).max(p.x - max.x);
        let dy = (min.y - p.y).max(0.0).max(p.y - max.y);
        dx.hypot(dy)
    };
    let corners = [
        min,
        Point2::new(max.x, min.y),
        max,
        Point2::new(min.x, max.y),
    ];
    corners
        .into_iter()
        .map(|c| segment_distance(c, a, b))
        .fold(to_rect(a).min(to_rect(b)), f64::min)
}

/// Whether the segment `a`-`b` meets the closed rectangle `[min, max]`
/// (Liang-Barsky clipping).
fn segment_meets_rect(a: Point2, b: Point2, min: Point2, max: Point2) -> bool {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.x - min.x),
        (dx, max.x - a.x),
        (-dy, a.y - min.y),
        (dy, max.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_rect_distance_is_exact() {
        let (min, max) = (Point2::new(0.0, 0.0), Point2::new(1.0, 1.0));
        let d = |a: (f64, f64), b: (f64, f64)| {
            segment_rect_distance(Point2::new(a.0, a.1), Point2::new(b.0, b.1), min, max)
        };
        // Crossing, touching and inside: 0.
        for (a, b) in [
            ((-1.0, 0.5), (2.0, 0.5)),
            ((1.0, -1.0), (1.0, 2.0)),
            ((0.2, 0.2), (0.3, 0.3)),
        ] {
            assert!(d(a, b) <= 0.0, "{a:?} {b:?}");
        }
        // Beside an edge, past a corner, an end facing an edge.
        assert!((d((-1.0, 1.5), (2.0, 1.5)) - 0.5).abs() < 1e-12);
        assert!((d((2.5, 0.0), (0.0, 2.5)) - 0.125f64.sqrt()).abs() < 1e-12);
        assert!((d((1.25, 0.5), (3.0, 0.5)) - 0.25).abs() < 1e-12);
        // A degenerate segment is a point.
        assert!((d((2.0, 2.0), (2.0, 2.0)) - 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn wrap_angle_is_in_half_open_interval() {
        assert!((wrap_angle(PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!(wrap_angle(0.0).abs() < 1e-15);
    }
}
