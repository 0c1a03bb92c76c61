//! Reading a run folder's files back (the run's `summary.csv`,
//! `waypoints.csv`, `trajectory.csv`, `obstacles.csv`, `collisions.csv`;
//! the map and grid through [`super::read_map`] and [`super::read_plan`]), every field checked:
//! numbers finite and in their range, names from their lists, cells inside
//! the map, points near it, times in order.

use std::collections::HashSet;
use std::f64::consts::PI;
use std::path::Path;

use super::read_map::{Map, name, same_as_map, shown_m};
use super::read_plan::{Rising, read_grid};
use super::table::{Record, Table};
use crate::error::{Error, Result};
use crate::output::bundles::RunFiles;
use crate::output::rows::{CollisionRow, ObstacleRow, TruthRow};
use crate::output::rows::{RunSummaryRow, TrajectoryRow, WaypointRow};
use crate::plan::PlannerKind;
use crate::sim::{DriveMode, DriveOutcome, StuckCause};
use crate::study::{Bodies, CollisionPolicy, MAX_OBSTACLE_ROWS, MAX_PERIODS, ROUTE_PLANNER};
use crate::world::{ControllerKind, MAX_EVENTS, Noise, PhysicsNoise, TruthKind};

/// Reads `trajectory.csv`: a row a control period (at least one, at most
/// a run's periods and one), each as [`trajectory_row`] checks it.
fn read_trajectory(
    dir: &Path,
    map: &Map,
    (last, bounds): (usize, &Bounds),
) -> Result<Vec<TrajectoryRow>> {
    let mut t = Table::open::<TrajectoryRow>(&dir.join("trajectory.csv"))?;
    let mut time = Rising::new(false);
    let mut rows = 0.0;
    let trajectory = t.rows(|r| {
        rows += 1.0;
        if rows > MAX_PERIODS + 1.0 {
            return Err(Error::Line {
                file: r.file().to_string(),
                line: r.line(),
                message: format!(
                    "more than {} rows, expected at most one a control period of a run ({MAX_PERIODS} periods)",
                    MAX_PERIODS + 1.0
                ),
            });
        }
        trajectory_row(r, map, (last, bounds), &mut time)
    })?;
    if trajectory.is_empty() {
        return Err(t.no_rows("a row per control period"));
    }
    Ok(trajectory)
}

/// Reads a run folder's files (the map already read).
///
/// # Errors
/// As the files' readers: every field checked, naming file, line and
/// column.
pub fn read_run(dir: &Path, map: &Map) -> Result<RunFiles> {
    let summary =
        Table::open::<RunSummaryRow>(&dir.join("summary.csv"))?.single(|r| run_summary(r, map))?;
    let mut index = Rising::new(true);
    let mut t = Table::open::<WaypointRow>(&dir.join("waypoints.csv"))?;
    let waypoints = t.rows(|r| {
        let (x, y) = map.on_grid(r, "x", "y")?;
        Ok(WaypointRow {
            waypoint: index.next(r, "waypoint", r.whole("waypoint")?)?,
            x,
            y,
        })
    })?;
    let Some(last) = waypoints.last().map(|w| w.waypoint) else {
        return Err(t.no_rows("the start point and the waypoints driven to"));
    };
    let bounds = Bounds::of(&summary, map);
    let trajectory = read_trajectory(dir, map, (last, &bounds))?;
    let obstacles = match Table::open_optional::<ObstacleRow>(&dir.join("obstacles.csv"))? {
        Some(mut t) => {
            let mut time = Rising::new(false);
            let mut seen = Listed::default();
            t.rows(|r| obstacle_row(r, map, (&bounds, &mut seen), &mut time))?
        }
        None => Vec::new(),
    };
    let collisions = match Table::open_optional::<CollisionRow>(&dir.join("collisions.csv"))? {
        Some(mut t) => t.rows(|r| collision_row(r, map, &bounds))?,
        None => Vec::new(),
    };
    let truth = match Table::open_optional::<TruthRow>(&dir.join("truth.csv"))? {
        Some(mut t) => {
            let mut n = 0usize;
            t.rows(|r| {
                n += 1;
                truth_row(r, map, n)
            })?
        }
        None => Vec::new(),
    };
    Ok(RunFiles {
        summary,
        map: map.row.clone(),
        cells: read_grid(&dir.join("grid.csv"), map)?,
        waypoints,
        trajectory,
        obstacles,
        collisions,
        truth,
    })
}

/// How many times its cap (plus ten sigmas of the speed noise) a measured
/// speed may be: the bodies overshoot their commands a little (a few per
/// cent in the shipped worlds), never by this much.
const SPEED_FACTOR: f64 = 10.0;

/// What the summary bounds in the other files: the run's duration, the
/// measured speeds, the clearance.
struct Bounds {
    /// The run's duration, s (collision episodes and obstacle rows lie in
    /// it).
    duration: f64,
    /// The largest measured |v|, m/s.
    speed: f64,
    /// The least clearance of the run, m, when the summary has one.
    min_clearance: Option<f64>,
}

impl Bounds {
    fn of(s: &RunSummaryRow, map: &Map) -> Bounds {
        let noise = Noise::parse(&s.noise, "noise").map_or(0.0, |n| n.v);
        let wheels = s
            .physics_noise
            .as_deref()
            .and_then(|p| PhysicsNoise::parse(p, "physics_noise").ok())
            .map_or(0.0, |n| n.wheel_speed);
        Bounds {
            duration: s.duration,
            speed: SPEED_FACTOR * (map.row.max_speed + noise + wheels),
            min_clearance: s.min_clearance,
        }
    }

    /// A measured speed (`v`, `ref_v`), m/s.
    fn speed(&self, r: &Record<'_>, column: &str) -> Result<f64> {
        let most = self.speed;
        r.number_where(
            column,
            |v| v.abs() <= most,
            &format!(
                "a speed of at most {} m/s in magnitude ({SPEED_FACTOR} times map.csv's max_speed plus summary.csv's speed noise sigmas)",
                shown_m(most)
            ),
        )
    }

    /// A time within the run, s.
    fn time(&self, r: &Record<'_>, column: &str) -> Result<f64> {
        let d = self.duration;
        r.number_where(
            column,
            |v| v >= 0.0 && v <= d + 1e-9,
            &format!(
                "a time from 0 to the run's duration, {} s (summary.csv)",
                shown_m(d)
            ),
        )
    }
}

/// A heading, rad in [-π, π] (as written, rounded to 1e-9).
fn heading(r: &Record<'_>, column: &str) -> Result<f64> {
    r.number_where(
        column,
        |v| v.abs() <= PI + 1e-6,
        "a heading from -3.141592654 to 3.141592654 rad",
    )
}

/// A command within the robot's cap of `map.csv` (`range`, the cap's
/// `name`): the controller clamps every command to it.
fn command(r: &Record<'_>, column: &str, (lo, hi): (f64, f64), name: &str) -> Result<f64> {
    // The files hold values rounded to 1e-9.
    r.number_where(
        column,
        |v| v >= lo - 1e-9 && v <= hi + 1e-9,
        &format!("a command from {lo:?} to {hi:?} (map.csv's {name})"),
    )
}

/// A trajectory row's clearance, m: at least summary.csv's smallest.
fn clearance(r: &Record<'_>, bounds: &Bounds) -> Result<Option<f64>> {
    let clearance = r.optional("clearance", Record::number)?;
    if let (Some(c), Some(least)) = (clearance, bounds.min_clearance)
        && c < least - 1e-9
    {
        return Err(r.bad(
            "clearance",
            format!(
                "a clearance of at least summary.csv's min_clearance, {} m",
                shown_m(least)
            ),
        ));
    }
    Ok(clearance)
}

fn trajectory_row(
    r: &Record<'_>,
    map: &Map,
    (last_waypoint, bounds): (usize, &Bounds),
    time: &mut Rising<f64>,
) -> Result<TrajectoryRow> {
    let (x, y) = map.near(r, "x", "y")?;
    let (target_x, target_y) = map.near(r, "target_x", "target_y")?;
    let cell = map.optional_cell(r, "ix", "iy")?;
    if let Some(c) = cell {
        // The robot's cell: the one its centre is in.
        map.check_in_cell(r, ["x", "y"], (x, y), c)?;
    }
    let clearance = clearance(r, bounds)?;
    let reference = map.optional_near(r, "ref_x", "ref_y")?;
    let waypoint = r.whole("waypoint")?;
    if waypoint > last_waypoint {
        return Err(r.bad(
            "waypoint",
            format!("an index of waypoints.csv, 0 to {last_waypoint}"),
        ));
    }
    Ok(TrajectoryRow {
        t: time.next(r, "t", r.non_negative("t")?)?,
        x,
        y,
        theta: heading(r, "theta")?,
        v: bounds.speed(r, "v")?,
        omega: r.number("omega")?,
        v_cmd: command(r, "v_cmd", (0.0, map.row.max_speed), "max_speed")?,
        omega_cmd: command(
            r,
            "omega_cmd",
            (-map.row.max_omega, map.row.max_omega),
            "max_omega",
        )?,
        waypoint,
        target_x,
        target_y,
        ix: cell.map(|c| c.0),
        iy: cell.map(|c| c.1),
        distance_error: map.distance(r, "distance_error")?,
        heading_error: heading(r, "heading_error")?,
        cross_track: map.distance(r, "cross_track")?,
        contact: r.optional("contact", Record::flag)?,
        clearance,
        ref_x: reference.map(|p| p.0),
        ref_y: reference.map(|p| p.1),
        ref_theta: r.optional("ref_theta", heading)?,
        ref_v: r.optional("ref_v", |r, c| bounds.speed(r, c))?,
        ref_omega: r.optional("ref_omega", Record::number)?,
        divergence: r.optional("divergence", |r, c| map.distance(r, c))?,
    })
}

/// The obstacles of `obstacles.csv` read so far.
#[derive(Default)]
struct Listed {
    /// The time of the last row and the obstacle it lists.
    last: Option<(f64, usize)>,
    /// Every obstacle listed.
    obstacles: HashSet<usize>,
    /// Rows read.
    rows: usize,
}

/// An `obstacles.csv` row: within one time each obstacle is listed once,
/// in rising order (as gridnav replays them); at most [`MAX_EVENTS`]
/// obstacles in all (only those events change are listed) and
/// [`MAX_OBSTACLE_ROWS`] rows.
fn obstacle_row(
    r: &Record<'_>,
    map: &Map,
    (bounds, seen): (&Bounds, &mut Listed),
    time: &mut Rising<f64>,
) -> Result<ObstacleRow> {
    seen.rows += 1;
    #[expect(clippy::cast_precision_loss, reason = "a count of rows")]
    if seen.rows as f64 > MAX_OBSTACLE_ROWS {
        return Err(Error::Line {
            file: r.file().to_string(),
            line: r.line(),
            message: format!(
                "row {}, expected at most {MAX_OBSTACLE_ROWS} rows (what a run's changing obstacles may make)",
                seen.rows
            ),
        });
    }
    let (x_min, y_min) = map.near(r, "x_min", "y_min")?;
    let (x_max, y_max) = map.near(r, "x_max", "y_max")?;
    if x_max < x_min {
        return Err(r.bad("x_max", format!("a number >= x_min ({x_min:?})")));
    }
    if y_max < y_min {
        return Err(r.bad("y_max", format!("a number >= y_min ({y_min:?})")));
    }
    let t = time.next(r, "t", bounds.time(r, "t")?)?;
    let obstacle = r.whole("obstacle")?;
    if let Some((at, last)) = seen.last
        && t.to_bits() == at.to_bits()
        && obstacle <= last
    {
        return Err(r.bad(
            "obstacle",
            format!("an obstacle above the one listed before at the same time ({last})"),
        ));
    }
    seen.last = Some((t, obstacle));
    if seen.obstacles.insert(obstacle) && seen.obstacles.len() > MAX_EVENTS {
        return Err(r.bad(
            "obstacle",
            format!(
                "one of the obstacles listed before: at most {MAX_EVENTS} obstacles change (a world has at most {MAX_EVENTS} events)"
            ),
        ));
    }
    Ok(ObstacleRow {
        t,
        obstacle,
        id: super::read_map::obstacle_name(r, "id")?,
        x_min,
        y_min,
        x_max,
        y_max,
    })
}

fn collision_row(r: &Record<'_>, map: &Map, bounds: &Bounds) -> Result<CollisionRow> {
    let start = bounds.time(r, "start")?;
    let (x, y) = map.near(r, "x", "y")?;
    let end = bounds.time(r, "end")?;
    if end < start {
        return Err(r.bad("end", format!("a time >= start ({start:?} s)")));
    }
    let (contact_x, contact_y) = map.near(r, "contact_x", "contact_y")?;
    Ok(CollisionRow {
        start,
        end,
        x,
        y,
        obstacle: super::read_map::obstacle_name(r, "obstacle")?,
        contact_x,
        contact_y,
        max_penetration: r.non_negative("max_penetration")?,
        max_impulse: r.non_negative("max_impulse")?,
        impact_speed: r.non_negative("impact_speed")?,
    })
}

/// A `truth.csv` row (the `n`th): a named piece of a fixed obstacle, its
/// box near the map and not inverted.
fn truth_row(r: &Record<'_>, map: &Map, n: usize) -> Result<TruthRow> {
    if n > crate::output::rows::MAX_TRUTH_ROWS {
        return Err(Error::Line {
            file: r.file().to_string(),
            line: r.line(),
            message: format!(
                "row {n}, expected at most {} rows (a row of cells a piece)",
                crate::output::rows::MAX_TRUTH_ROWS
            ),
        });
    }
    let shape = r.text("shape")?;
    if !["cells", "rect", "circle"].contains(&shape.as_str()) {
        return Err(r.bad("shape", "cells, rect or circle"));
    }
    let (x_min, y_min) = map.near(r, "x_min", "y_min")?;
    let (x_max, y_max) = map.near(r, "x_max", "y_max")?;
    if x_max <= x_min {
        return Err(r.bad("x_max", format!("a number > x_min ({x_min:?})")));
    }
    if y_max <= y_min {
        return Err(r.bad("y_max", format!("a number > y_min ({y_min:?})")));
    }
    Ok(TruthRow {
        obstacle: r.whole("obstacle")?,
        id: super::read_map::obstacle_name(r, "id")?,
        shape,
        x_min,
        y_min,
        x_max,
        y_max,
    })
}

/// `cells:RES` or `shapes:POST_RADIUS`, the value finite and > 0.
fn truth(s: &str) -> Result<()> {
    let bad = || {
        Error::argument(
            "truth",
            s,
            "cells:RESOLUTION or shapes:POST_RADIUS, a finite number > 0 m",
        )
    };
    let (kind, v) = s.split_once(':').ok_or_else(bad)?;
    kind.parse::<TruthKind>().map_err(|_| bad())?;
    v.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v > 0.0)
        .map(|_| ())
        .ok_or_else(bad)
}

/// `rectangles:N`, `voxels:N` or `shapes:N`.
fn colliders(s: &str) -> Result<()> {
    let bad = || Error::argument("colliders", s, "rectangles:N, voxels:N or shapes:N");
    let (kind, n) = s.split_once(':').ok_or_else(bad)?;
    if ["rectangles", "voxels", "shapes"].contains(&kind) && n.parse::<u64>().is_ok() {
        Ok(())
    } else {
        Err(bad())
    }
}

/// A planner's name, or `route` (a given route, nothing planned).
fn planner(r: &Record<'_>) -> Result<String> {
    if r.raw("planner") == ROUTE_PLANNER {
        return Ok(ROUTE_PLANNER.into());
    }
    r.parsed("planner", |s| {
        s.parse::<PlannerKind>().map_err(|_| {
            let mut names: Vec<&str> = PlannerKind::ALL.iter().map(|p| p.as_str()).collect();
            names.push(ROUTE_PLANNER);
            Error::argument("planner", s, crate::named::one_of(&names))
        })
    })
}

fn run_summary(r: &Record<'_>, map: &Map) -> Result<RunSummaryRow> {
    let (world, resolution) = same_as_map(r, map)?;
    let nn = |c: &str| r.non_negative(c);
    let opt_nn = |c: &str| r.optional(c, Record::non_negative);
    let outcome = r.parsed("outcome", str::parse::<DriveOutcome>)?;
    if r.is_empty("stuck_cause") == (outcome == DriveOutcome::Stuck.as_str()) {
        return Err(r.bad(
            "stuck_cause",
            format!("a cause (contact, free or planner) exactly when the outcome is stuck; the outcome is {outcome}"),
        ));
    }
    let planner = planner(r)?;
    let effort = r.whole("effort")?;
    let scanned = r.scanned(planner == PlannerKind::Jps.as_str(), ("effort", effort))?;
    let mut row = RunSummaryRow {
        world,
        case: name(r, "case")?,
        grid: name(r, "grid")?,
        resolution,
        planner,
        cost_model: r.parsed("cost_model", str::parse::<crate::plan::CostModel>)?,
        mode: r.parsed("mode", str::parse::<DriveMode>)?,
        controller: r.parsed("controller", str::parse::<ControllerKind>)?,
        noise: r.parsed("noise", |s| Noise::parse(s, "noise"))?,
        seed: r.whole("seed")?,
        outcome,
        stuck_cause: r.optional("stuck_cause", |r, c| r.parsed(c, str::parse::<StuckCause>))?,
        success: r.optional("success", Record::flag)?,
        time_to_goal: opt_nn("time_to_goal")?,
        duration: nn("duration")?,
        path_length: nn("path_length")?,
        planned_length: nn("planned_length")?,
        planned_cost: nn("planned_cost")?,
        route_clearance: opt_nn("route_clearance")?,
        final_distance: nn("final_distance")?,
        cross_track_rms: nn("cross_track_rms")?,
        cross_track_max: nn("cross_track_max")?,
        max_dv_dt: nn("max_dv_dt")?,
        max_domega_dt: nn("max_domega_dt")?,
        max_dv_dt_cmd: nn("max_dv_dt_cmd")?,
        max_domega_dt_cmd: nn("max_domega_dt_cmd")?,
        max_v: nn("max_v")?,
        max_omega: nn("max_omega")?,
        max_v_cmd: command(r, "max_v_cmd", (0.0, map.row.max_speed), "max_speed")?,
        max_omega_cmd: command(r, "max_omega_cmd", (0.0, map.row.max_omega), "max_omega")?,
        plans: r.whole("plans")?,
        effort,
        scanned,
        off_cell: r.whole("off_cell")?,
        steps: r.whole("steps")?,
        model: r.parsed("model", str::parse::<Bodies>)?,
        ..RunSummaryRow::default()
    };
    read_physics_columns(r, map, &mut row)?;
    read_reference_columns(r, &mut row)?;
    row.run_ms = opt_nn("run_ms")?;
    Ok(row)
}

/// Reads the summary row's physics columns (the physical world, its
/// contacts, the odometry's error) into `row`, in the file's order.
fn read_physics_columns(r: &Record<'_>, map: &Map, row: &mut RunSummaryRow) -> Result<()> {
    let opt_nn = |c: &str| r.optional(c, Record::non_negative);
    row.physics_dt = r.optional("physics_dt", Record::positive)?;
    row.truth = r.optional("truth", |r, c| r.parsed(c, truth))?;
    row.truth_resolution = r.optional("truth_resolution", Record::positive)?;
    row.physics_noise = r.optional("physics_noise", |r, c| {
        r.parsed(c, |s| PhysicsNoise::parse(s, "physics_noise"))
    })?;
    row.colliders = r.optional("colliders", |r, c| r.parsed(c, colliders))?;
    row.collision_policy = r.parsed("collision_policy", str::parse::<CollisionPolicy>)?;
    row.collisions = r.optional("collisions", Record::whole)?;
    row.contact_time = opt_nn("contact_time")?;
    row.max_penetration = opt_nn("max_penetration")?;
    row.min_clearance = r.optional("min_clearance", |r, c| {
        // At worst the robot's centre is inside an obstacle: -radius,
        // and a robot's radius is below half the world's smaller side.
        let [x0, x1, y0, y1] = [map.row.x_min, map.row.x_max, map.row.y_min, map.row.y_max];
        let half = 0.5 * (x1 - x0).min(y1 - y0);
        r.number_where(
            c,
            |v| v >= -half,
            &format!(
                "a clearance of at least -{} m (minus the largest robot radius map.csv's bounds hold)",
                shown_m(half)
            ),
        )
    })?;
    row.first_collision_t = opt_nn("first_collision_t")?;
    row.localization = r.optional("localization", |r, c| {
        r.parsed(c, str::parse::<crate::world::Localization>)
            .map(|l| l.as_str().to_string())
    })?;
    row.localization_error_final = opt_nn("localization_error_final")?;
    row.localization_error_max = opt_nn("localization_error_max")?;
    Ok(())
}

/// Reads the summary row's columns of the kinematic reference, the
/// divergence from it and the model mismatch into `row`, in the file's
/// order.
fn read_reference_columns(r: &Record<'_>, row: &mut RunSummaryRow) -> Result<()> {
    let opt_nn = |c: &str| r.optional(c, Record::non_negative);
    let opt_num = |c: &str| r.optional(c, Record::number);
    row.ref_outcome = r.optional("ref_outcome", |r, c| {
        r.parsed(c, str::parse::<DriveOutcome>)
    })?;
    row.ref_time_to_goal = opt_nn("ref_time_to_goal")?;
    row.ref_path_length = opt_nn("ref_path_length")?;
    row.divergence_final = opt_nn("divergence_final")?;
    row.divergence_spatial_mean = opt_nn("divergence_spatial_mean")?;
    row.divergence_spatial_max = opt_nn("divergence_spatial_max")?;
    row.divergence_lag_mean = opt_num("divergence_lag_mean")?;
    row.divergence_lag_max = opt_num("divergence_lag_max")?;
    row.mismatch_final = opt_nn("mismatch_final")?;
    row.mismatch_max = opt_nn("mismatch_max")?;
    row.time_to_goal_diff = opt_num("time_to_goal_diff")?;
    row.path_length_diff = opt_num("path_length_diff")?;
    Ok(())
}
