//! Pure functions of a drive: what happened, in numbers.

use crate::geometry::Point2;
use crate::sim::Drive;
use crate::world::NOISE_PERIOD;

/// What a drive measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveMetrics {
    /// When the robot came within the goal tolerance, s (`None`: never).
    pub time_to_goal: Option<f64>,
    /// Time driven, s.
    pub duration: f64,
    /// Length driven, m: the sum of the moves between samples 0.1 s apart
    /// (every sample at the 0.1 s period; see [`crate::world::NOISE_PERIOD`]).
    pub path_length: f64,
    /// Distance from the last pose to the goal point, m.
    pub final_distance: f64,
    /// RMS distance to the planned path over the samples, m.
    pub cross_track_rms: f64,
    /// Largest distance to the planned path, m.
    pub cross_track_max: f64,
    /// Largest executed |dv/dt|, m/s²: from the body's velocities over each
    /// control period, leaving out the periods that began or ended in
    /// contact (the physics body refines it to each physics step, see
    /// [`crate::sim::ContactReport::max_dv_dt`]).
    pub max_dv_dt: f64,
    /// Largest executed |dω/dt|, likewise, rad/s².
    pub max_domega_dt: f64,
    /// Largest |dv/dt| of the commands, m/s² (from rest at the start).
    pub max_dv_dt_cmd: f64,
    /// Largest |dω/dt| of the commands, rad/s².
    pub max_domega_dt_cmd: f64,
    /// Largest executed |v|, m/s: of the samples' velocities (the physics
    /// body refines it to its speed at every physics step, see
    /// [`crate::sim::ContactReport::max_speed`]).
    pub max_v: f64,
    /// Largest executed |ω|, likewise, rad/s.
    pub max_omega: f64,
    /// Largest commanded |v|, m/s.
    pub max_v_cmd: f64,
    /// Largest commanded |ω|, rad/s.
    pub max_omega_cmd: f64,
    /// Distance from the pose the robot believed it had to its true pose
    /// at the last sample, m (0 on a body localized by the truth).
    pub localization_error_final: f64,
    /// Largest such distance, m.
    pub localization_error_max: f64,
}

/// The metrics of `drive` that its ends give (time to goal, duration, s,
/// final distance to `goal`, m), every sum and maximum at 0.
fn ends_of(drive: &Drive, goal: Point2) -> DriveMetrics {
    let s = &drive.samples;
    DriveMetrics {
        time_to_goal: drive.time_to_goal,
        duration: s.last().map_or(0.0, |x| x.t),
        path_length: 0.0,
        // A drive that never moved stands at its start.
        final_distance: s
            .last()
            .map(|x| x.pose.point())
            .or(drive.waypoints.first().copied())
            .map_or(0.0, |p| p.distance(goal)),
        cross_track_rms: 0.0,
        cross_track_max: 0.0,
        max_dv_dt: 0.0,
        max_domega_dt: 0.0,
        max_dv_dt_cmd: 0.0,
        max_domega_dt_cmd: 0.0,
        max_v: 0.0,
        max_omega: 0.0,
        max_v_cmd: 0.0,
        max_omega_cmd: 0.0,
        localization_error_final: 0.0,
        localization_error_max: 0.0,
    }
}

/// Measures `drive`, whose goal point is `goal`, at a control period of
/// `period` s.
pub fn drive_metrics(drive: &Drive, goal: Point2, period: f64) -> DriveMetrics {
    let s = &drive.samples;
    let mut m = ends_of(drive, goal);
    let mut sq = 0.0;
    let (mut v0, mut w0) = (0.0, 0.0);
    // The length is measured between samples NOISE_PERIOD apart (every
    // sample at the 0.1 s period), so that the pose noise's random walk,
    // given per 0.1 s, adds the same length whatever the period.
    let stride = ((NOISE_PERIOD / period).round() as usize).max(1);
    let mut last = 0;
    for (i, x) in s.iter().enumerate() {
        if i > 0 && (i % stride == 0 || i + 1 == s.len()) {
            m.path_length += s[last].pose.point().distance(x.pose.point());
            last = i;
        }
        if i > 0 {
            let p = &s[i - 1];
            if !(p.contact || x.contact) {
                m.max_dv_dt = m
                    .max_dv_dt
                    .max((x.velocity.v - p.velocity.v).abs() / period);
                m.max_domega_dt = m
                    .max_domega_dt
                    .max((x.velocity.omega - p.velocity.omega).abs() / period);
            }
        }
        sq += x.cross_track * x.cross_track;
        m.cross_track_max = m.cross_track_max.max(x.cross_track);
        m.max_dv_dt_cmd = m.max_dv_dt_cmd.max((x.command.v - v0).abs() / period);
        m.max_domega_dt_cmd = m
            .max_domega_dt_cmd
            .max((x.command.omega - w0).abs() / period);
        m.max_v = m.max_v.max(x.velocity.v.abs());
        m.max_omega = m.max_omega.max(x.velocity.omega.abs());
        let off = x.estimate.point().distance(x.pose.point());
        m.localization_error_max = m.localization_error_max.max(off);
        m.localization_error_final = off;
        m.max_v_cmd = m.max_v_cmd.max(x.command.v.abs());
        m.max_omega_cmd = m.max_omega_cmd.max(x.command.omega.abs());
        (v0, w0) = (x.command.v, x.command.omega);
    }
    if !s.is_empty() {
        m.cross_track_rms = (sq / s.len() as f64).sqrt();
    }
    m
}

/// How far two drives of the same run (the physics body and the kinematic
/// reference) are from each other, in space and in time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Divergence {
    /// Distance between the final poses, m.
    pub final_distance: f64,
    /// Mean distance from each sample of `a` to `b`'s trajectory taken as a
    /// path (the polyline of its positions, whenever it passed there), m.
    pub spatial_mean: f64,
    /// Largest such distance, m.
    pub spatial_max: f64,
    /// Mean along-track lag of `a` behind `b`, s: for each sample of `a`,
    /// its time less the time at which `b` reached the same distance along
    /// its path (negative: `a` is ahead).
    pub lag_mean: f64,
    /// The lag of largest magnitude, s (signed).
    pub lag_max: f64,
    /// Time to goal of `a` minus that of `b`, s (`None` unless both reached).
    pub time_to_goal_diff: Option<f64>,
    /// Length driven by `a` minus that of `b`, m.
    pub path_length_diff: f64,
}

/// Segments of a path, in blocks with bounding boxes, for nearest-point
/// queries that skip most blocks.
struct PathIndex<'a> {
    points: &'a [Point2],
    /// Arc length at each point, m.
    arc: Vec<f64>,
    /// Per block of [`BLOCK`] segments: min and max corners.
    boxes: Vec<(Point2, Point2)>,
}

const BLOCK: usize = 16;

/// Distances along a path closer than this are the same place, m (a
/// micrometre: far above the f32 rounding of the physics body's position
/// near the world's centre, far below anything a robot does).
const ARC_TIE: f64 = 1e-6;

impl<'a> PathIndex<'a> {
    fn new(points: &'a [Point2]) -> Self {
        let mut arc = Vec::with_capacity(points.len());
        let mut s = 0.0;
        for (i, p) in points.iter().enumerate() {
            if i > 0 {
                s += points[i - 1].distance(*p);
            }
            arc.push(s);
        }
        let segs = points.len().saturating_sub(1);
        let boxes = (0..segs.div_ceil(BLOCK))
            .map(|b| {
                let lo = b * BLOCK;
                let hi = ((b + 1) * BLOCK).min(segs);
                let pts = &points[lo..=hi];
                let min = pts
                    .iter()
                    .fold(Point2::new(f64::INFINITY, f64::INFINITY), |m, p| {
                        Point2::new(m.x.min(p.x), m.y.min(p.y))
                    });
                let max = pts
                    .iter()
                    .fold(Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY), |m, p| {
                        Point2::new(m.x.max(p.x), m.y.max(p.y))
                    });
                (min, max)
            })
            .collect();
        PathIndex { points, arc, boxes }
    }

    /// The nearest point of the path to `q`: its distance and arc length.
    /// `order` is scratch space (the blocks by distance), kept by the
    /// caller so that a query allocates nothing once it has grown.
    fn nearest(&self, q: Point2, order: &mut Vec<(f64, usize)>) -> (f64, f64) {
        match self.points {
            [] => return (f64::NAN, f64::NAN),
            [p] => return (p.distance(q), 0.0),
            _ => {}
        }
        let box_distance = |(lo, hi): (Point2, Point2)| {
            let dx = (lo.x - q.x).max(q.x - hi.x).max(0.0);
            let dy = (lo.y - q.y).max(q.y - hi.y).max(0.0);
            dx.hypot(dy)
        };
        order.clear();
        order.extend(
            self.boxes
                .iter()
                .enumerate()
                .map(|(b, &bx)| (box_distance(bx), b)),
        );
        // Keys are unique (the block breaks ties): an unstable sort, which
        // allocates nothing, gives the one order.
        order.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        let (mut best, mut best_arc) = (f64::INFINITY, 0.0);
        let segs = self.points.len() - 1;
        for &(lower, b) in order.iter() {
            if lower > best {
                break;
            }
            for i in b * BLOCK..((b + 1) * BLOCK).min(segs) {
                let (a, c) = (self.points[i], self.points[i + 1]);
                let (dx, dy) = (c.x - a.x, c.y - a.y);
                let len2 = dx * dx + dy * dy;
                let u = if len2 > 0.0 {
                    (((q.x - a.x) * dx + (q.y - a.y) * dy) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let p = Point2::new(a.x + u * dx, a.y + u * dy);
                let d = p.distance(q);
                if d < best {
                    best = d;
                    best_arc = self.arc[i] + u * (self.arc[i + 1] - self.arc[i]);
                }
            }
        }
        (best, best_arc)
    }

    /// The first and the last (fractional, interpolated) sample index at
    /// which the path's arc length is `s`: equal unless the path stood
    /// still there.
    fn indices_at_arc(&self, s: f64) -> (f64, f64) {
        let n = self.arc.len();
        let at = |k: usize| {
            if k == 0 {
                return 0.0;
            }
            if k >= n {
                return (n - 1) as f64;
            }
            let (a, b) = (self.arc[k - 1], self.arc[k]);
            let u = if b > a {
                ((s - a) / (b - a)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (k - 1) as f64 + u
        };
        // Arc lengths within ARC_TIE of `s` count as `s`: a body standing
        // still a few f32 roundings away from where the path stood still
        // is at the same place.
        let first = at(self.arc.partition_point(|&x| x < s - ARC_TIE));
        let last = at(self.arc.partition_point(|&x| x <= s + ARC_TIE)).max(first);
        (first, last)
    }
}

/// The divergence of drive `a` from drive `b` (same control period).
pub fn divergence(a: &Drive, ma: &DriveMetrics, b: &Drive, mb: &DriveMetrics) -> Divergence {
    let pa: Vec<Point2> = a.samples.iter().map(|s| s.pose.point()).collect();
    let pb: Vec<Point2> = b.samples.iter().map(|s| s.pose.point()).collect();
    let times: Vec<f64> = b.samples.iter().map(|s| s.t).collect();
    let index = PathIndex::new(&pb);
    let (mut sum, mut max, mut lag_sum, mut lag_max) = (0.0, 0.0f64, 0.0, 0.0f64);
    let mut order = Vec::new();
    for (s, p) in a.samples.iter().zip(&pa) {
        let (d, arc) = index.nearest(*p, &mut order);
        sum += d;
        max = max.max(d);
        // While `b` stood still at that distance, any time of the stay will
        // do: the one nearest to `s.t`.
        let time_at = |k: f64| {
            let lo = k.floor() as usize;
            let hi = (lo + 1).min(times.len() - 1);
            times[lo] + (k - lo as f64) * (times[hi] - times[lo])
        };
        let (first, last) = index.indices_at_arc(arc);
        let lag = s.t - s.t.clamp(time_at(first), time_at(last));
        lag_sum += lag;
        if lag.abs() > lag_max.abs() {
            lag_max = lag;
        }
    }
    let n = pa.len();
    let empty = n == 0 || pb.is_empty();
    Divergence {
        final_distance: match (pa.last(), pb.last()) {
            (Some(x), Some(y)) => x.distance(*y),
            _ => 0.0,
        },
        spatial_mean: if empty { 0.0 } else { sum / n as f64 },
        spatial_max: if empty { 0.0 } else { max },
        lag_mean: if empty { 0.0 } else { lag_sum / n as f64 },
        lag_max: if empty { 0.0 } else { lag_max },
        time_to_goal_diff: ma.time_to_goal.zip(mb.time_to_goal).map(|(x, y)| x - y),
        path_length_diff: ma.path_length - mb.path_length,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(points: &[Point2], q: Point2) -> f64 {
        if points.len() == 1 {
            return points[0].distance(q);
        }
        points
            .windows(2)
            .map(|w| crate::geometry::segment_distance(q, w[0], w[1]))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn nearest_point_on_a_path_equals_brute_force() {
        // A winding path of 500 points and queries around it.
        let pts: Vec<Point2> = (0..500)
            .map(|i| {
                let t = f64::from(i) * 0.05;
                Point2::new(t.cos() * (1.0 + 0.1 * t), t.sin() * (1.0 + 0.1 * t))
            })
            .collect();
        let idx = PathIndex::new(&pts);
        let mut order = Vec::new();
        let mut grown = None;
        for k in 0..400 {
            let q = Point2::new(
                (f64::from(k) * 0.37).sin() * 4.0,
                (f64::from(k) * 0.71).cos() * 4.0,
            );
            let (d, arc) = idx.nearest(q, &mut order);
            assert!((d - brute(&pts, q)).abs() < 1e-12, "{k}");
            assert!((0.0..=idx.arc[499] + 1e-12).contains(&arc));
            // The scratch space grows once, at the first query.
            let (cap, ptr) = (order.capacity(), order.as_ptr());
            assert_eq!(*grown.get_or_insert((cap, ptr)), (cap, ptr), "{k}");
        }
        assert!(idx.indices_at_arc(0.0).0.abs() < 1e-12);
        assert!((idx.indices_at_arc(idx.arc[10]).0 - 10.0).abs() < 1e-9);
        assert!((idx.indices_at_arc(1e9).1 - 499.0).abs() < 1e-12);
        // A path that stands still from sample 2 to 5.
        let still = [0.0, 1.0, 2.0, 2.0, 2.0, 2.0, 3.0].map(|x| Point2::new(x, 0.0));
        let idx = PathIndex::new(&still);
        assert_eq!(idx.indices_at_arc(2.0), (2.0, 5.0));
        assert_eq!(idx.indices_at_arc(2.5), (5.5, 5.5));
    }
}
