//! Pure functions of a drive: what happened, in numbers.

use crate::sim::Drive;
use crate::world::Point2;

/// What a drive measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveMetrics {
    /// When the robot came within the goal tolerance, s (`None`: never).
    pub time_to_goal: Option<f64>,
    /// Time driven, s.
    pub duration: f64,
    /// Length driven, m (the sum of the moves between samples).
    pub path_length: f64,
    /// Distance from the last pose to the goal point, m.
    pub final_distance: f64,
    /// RMS distance to the planned path over the samples, m.
    pub cross_track_rms: f64,
    /// Largest distance to the planned path, m.
    pub cross_track_max: f64,
    /// Largest |dv/dt| of the commands, m/s² (from rest at the start).
    pub max_dv_dt: f64,
    /// Largest |dω/dt| of the commands, rad/s².
    pub max_domega_dt: f64,
    /// Largest commanded |v|, m/s.
    pub max_v: f64,
    /// Largest commanded |ω|, rad/s.
    pub max_omega: f64,
}

/// Measures `drive`, whose goal point is `goal`, at a control period of
/// `period` s.
pub fn drive_metrics(drive: &Drive, goal: Point2, period: f64) -> DriveMetrics {
    let s = &drive.samples;
    let mut m = DriveMetrics {
        time_to_goal: drive.time_to_goal,
        duration: s.last().map_or(0.0, |x| x.t),
        path_length: 0.0,
        final_distance: s.last().map_or(f64::NAN, |x| x.pose.point().distance(goal)),
        cross_track_rms: 0.0,
        cross_track_max: 0.0,
        max_dv_dt: 0.0,
        max_domega_dt: 0.0,
        max_v: 0.0,
        max_omega: 0.0,
    };
    let mut sq = 0.0;
    let (mut v0, mut w0) = (0.0, 0.0);
    for (i, x) in s.iter().enumerate() {
        if i > 0 {
            m.path_length += s[i - 1].pose.point().distance(x.pose.point());
        }
        sq += x.cross_track * x.cross_track;
        m.cross_track_max = m.cross_track_max.max(x.cross_track);
        m.max_dv_dt = m.max_dv_dt.max((x.command.v - v0).abs() / period);
        m.max_domega_dt = m.max_domega_dt.max((x.command.omega - w0).abs() / period);
        m.max_v = m.max_v.max(x.command.v.abs());
        m.max_omega = m.max_omega.max(x.command.omega.abs());
        (v0, w0) = (x.command.v, x.command.omega);
    }
    if !s.is_empty() {
        m.cross_track_rms = (sq / s.len() as f64).sqrt();
    }
    m
}

/// How far two drives of the same run (the physics body and the kinematic
/// reference) ended up from each other.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Divergence {
    /// Distance between the final poses, m.
    pub final_distance: f64,
    /// Largest distance between the poses at the same time, m (a drive that
    /// ended stays at its last pose).
    pub max_distance: f64,
    /// RMS of that distance over time, m.
    pub rms_distance: f64,
    /// Time to goal of `a` minus that of `b`, s (`None` unless both reached).
    pub time_to_goal_diff: Option<f64>,
    /// Length driven by `a` minus that of `b`, m.
    pub path_length_diff: f64,
}

/// The divergence of drive `a` from drive `b` (same control period).
pub fn divergence(a: &Drive, ma: &DriveMetrics, b: &Drive, mb: &DriveMetrics) -> Divergence {
    let n = a.samples.len().max(b.samples.len());
    let pose = |d: &Drive, i: usize| {
        d.samples
            .get(i)
            .or(d.samples.last())
            .map_or(Point2::new(f64::NAN, f64::NAN), |s| s.pose.point())
    };
    let (mut max, mut sq) = (0.0f64, 0.0);
    for i in 0..n {
        let d = pose(a, i).distance(pose(b, i));
        max = max.max(d);
        sq += d * d;
    }
    Divergence {
        final_distance: if n == 0 {
            0.0
        } else {
            pose(a, n - 1).distance(pose(b, n - 1))
        },
        max_distance: max,
        rms_distance: if n == 0 { 0.0 } else { (sq / n as f64).sqrt() },
        time_to_goal_diff: ma.time_to_goal.zip(mb.time_to_goal).map(|(x, y)| x - y),
        path_length_diff: ma.path_length - mb.path_length,
    }
}
