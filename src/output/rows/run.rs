//! The CSV rows of a run: `trajectory.csv` (one row per control period) and
//! the run's `summary.csv` (one row per run). The columns extend the plan
//! schema's names (`outcome`, `t`, `x`, `y`) and docs/outputs.md documents each.

use serde::{Deserialize, Serialize};

use crate::output::write::round_m;
use crate::plan::PlannerKind;
use crate::sim::DriveMode;
use crate::study::{Bodies, RunReport};
use crate::world::{Localization, TruthGeometry, World};

/// `trajectory.csv`: one row per control period.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct TrajectoryRow {
    /// Time, s.
    pub t: f64,
    /// Position x, m.
    pub x: f64,
    /// Position y, m.
    pub y: f64,
    /// Heading, rad in (-π, π].
    pub theta: f64,
    /// Linear speed executed over the period before, m/s.
    pub v: f64,
    /// Angular speed executed over the period before, rad/s.
    pub omega: f64,
    /// Commanded linear speed for the period starting now, m/s.
    pub v_cmd: f64,
    /// Commanded angular speed, rad/s.
    pub omega_cmd: f64,
    /// Target waypoint index (0 = the start point).
    pub waypoint: usize,
    /// Target x, m.
    pub target_x: f64,
    /// Target y, m.
    pub target_y: f64,
    /// The robot's cell column on the planning grid (empty outside it).
    pub ix: Option<u32>,
    /// The robot's cell row.
    pub iy: Option<u32>,
    /// Distance to the target, m.
    pub distance_error: f64,
    /// Heading error to the target, rad.
    pub heading_error: f64,
    /// Distance to the planned path, m.
    pub cross_track: f64,
    /// Whether the physics body touches an obstacle or wall (empty without
    /// physics).
    pub contact: Option<bool>,
    /// Distance from the physics body to the nearest obstacle or wall, m.
    pub clearance: Option<f64>,
    /// The kinematic reference's x at the same time, m (model `both`; it
    /// stays at its last pose once it has ended).
    pub ref_x: Option<f64>,
    /// The reference's y, m.
    pub ref_y: Option<f64>,
    /// The reference's heading, rad.
    pub ref_theta: Option<f64>,
    /// The reference's linear speed, m/s.
    pub ref_v: Option<f64>,
    /// The reference's angular speed, rad/s.
    pub ref_omega: Option<f64>,
    /// Distance between the physics body and the reference, m.
    pub divergence: Option<f64>,
}

/// The trajectory rows of a run.
pub fn trajectory_rows(r: &RunReport) -> Vec<TrajectoryRow> {
    let physics = r.contacts.is_some();
    let reference = r.reference.as_ref().map(|rd| &rd.drive.samples);
    let n = r.drive.samples.len().max(reference.map_or(0, Vec::len));
    (0..n)
        .filter_map(|i| {
            let s = r.drive.samples.get(i).or(r.drive.samples.last())?;
            let k = reference.and_then(|k| k.get(i).or(k.last()));
            let mut row = trajectory_row(s);
            if physics {
                row.contact = Some(s.contact);
                row.clearance = s.clearance.map(round_m);
            }
            if let Some(k) = k {
                row.ref_x = Some(round_m(k.pose.x));
                row.ref_y = Some(round_m(k.pose.y));
                row.ref_theta = Some(round_m(k.pose.theta));
                row.ref_v = Some(round_m(k.velocity.v));
                row.ref_omega = Some(round_m(k.velocity.omega));
                row.divergence = Some(round_m(s.pose.point().distance(k.pose.point())));
                // Past the truth's end, the row's time is the reference's.
                row.t = round_m(k.t.max(s.t));
            }
            Some(row)
        })
        .collect()
}

/// The row of one sample, without the physics and reference columns.
fn trajectory_row(s: &crate::sim::Sample) -> TrajectoryRow {
    {
        TrajectoryRow {
            t: round_m(s.t),
            x: round_m(s.pose.x),
            y: round_m(s.pose.y),
            theta: round_m(s.pose.theta),
            v: round_m(s.velocity.v),
            omega: round_m(s.velocity.omega),
            v_cmd: round_m(s.command.v),
            omega_cmd: round_m(s.command.omega),
            waypoint: s.waypoint,
            target_x: round_m(s.target.x),
            target_y: round_m(s.target.y),
            ix: s.cell.map(|c| c.ix),
            iy: s.cell.map(|c| c.iy),
            distance_error: round_m(s.distance),
            heading_error: round_m(s.heading_error),
            cross_track: round_m(s.cross_track),
            ..TrajectoryRow::default()
        }
    }
}

/// A run's `summary.csv` row.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct RunSummaryRow {
    /// World name.
    pub world: String,
    /// Case name, or `custom`.
    pub case: String,
    /// Grid preset name, or `custom`.
    pub grid: String,
    /// Cell side, m.
    pub resolution: f64,
    /// The planner.
    pub planner: String,
    /// The cost model it planned under: `course` or `octile`.
    pub cost_model: String,
    /// `plan-then-drive` or `plan-while-drive`.
    pub mode: String,
    /// `p`, `pi` or `course-pi`.
    pub controller: String,
    /// Noise sigmas `XY,THETA,V,OMEGA` (m, rad, m/s, rad/s).
    pub noise: String,
    /// The seed.
    pub seed: u64,
    /// `reached`, `timeout`, `stuck` or `no-path`.
    pub outcome: String,
    /// Why a `stuck` drive stopped: `contact` (pinned), `free` (stalled in
    /// free space) or `planner` (trapped or blocked); empty otherwise.
    pub stuck_cause: Option<String>,
    /// Reached and without a collision of the physics body (empty without
    /// physics: the kinematic model cannot tell a collision).
    pub success: Option<bool>,
    /// When the robot came within the goal tolerance, s (empty: never).
    pub time_to_goal: Option<f64>,
    /// Time driven, s.
    pub duration: f64,
    /// Length driven, m.
    pub path_length: f64,
    /// Length of the planned waypoints, m.
    pub planned_length: f64,
    /// Cost of the planned (or decided) cells under the cost model.
    pub planned_cost: f64,
    /// Smallest distance from the planned waypoints' polyline to an
    /// occupied cell of the planning grid, m (empty: no occupied cell).
    pub route_clearance: Option<f64>,
    /// Distance from the last pose to the goal point, m.
    pub final_distance: f64,
    /// RMS distance to the planned path, m.
    pub cross_track_rms: f64,
    /// Largest distance to the planned path, m.
    pub cross_track_max: f64,
    /// Largest executed |dv/dt| of the truth, outside contact, m/s².
    pub max_dv_dt: f64,
    /// Largest executed |dω/dt| of the truth, outside contact, rad/s².
    pub max_domega_dt: f64,
    /// Largest |dv/dt| of the commands, m/s².
    pub max_dv_dt_cmd: f64,
    /// Largest |dω/dt| of the commands, rad/s².
    pub max_domega_dt_cmd: f64,
    /// Largest executed speed of the body, m/s (the physics body's at
    /// every physics step).
    pub max_v: f64,
    /// Largest executed |ω| of the body, rad/s.
    pub max_omega: f64,
    /// Largest commanded v, m/s.
    pub max_v_cmd: f64,
    /// Largest commanded |ω|, rad/s.
    pub max_omega_cmd: f64,
    /// Plans made (see docs/outputs.md).
    pub plans: usize,
    /// Planning effort: cells expanded (jump points for jps), or
    /// neighbours evaluated by online A*.
    pub effort: u64,
    /// Cells the planner looked at: jps's jumps' cells; `effort` for the
    /// planners that go cell by cell.
    pub scanned: u64,
    /// Legs of plan-while-drive that ended in another cell than decided.
    pub off_cell: usize,
    /// Control periods.
    pub steps: usize,
    /// `physics`, `kinematic` or `both`.
    pub model: String,
    /// Physics step, s (empty without physics).
    pub physics_dt: Option<f64>,
    /// The physical world's obstacles: `cells:RES` or `shapes:POST_RADIUS`.
    pub truth: Option<String>,
    /// Cell side of the obstacle colliders, m (empty for shapes).
    pub truth_resolution: Option<f64>,
    /// The truth's noise sigmas `WHEEL_SPEED,SLIP,WHEEL_RADIUS,TRACK,MASS`.
    pub physics_noise: Option<String>,
    /// The obstacle colliders: `rectangles:N` or `voxels:N`.
    pub colliders: Option<String>,
    /// `record` or `stop`.
    pub collision_policy: String,
    /// Collision episodes of the physics body.
    pub collisions: Option<usize>,
    /// Time in contact, s.
    pub contact_time: Option<f64>,
    /// Deepest penetration, m.
    pub max_penetration: Option<f64>,
    /// Smallest distance from the body to an obstacle or wall, m.
    pub min_clearance: Option<f64>,
    /// When the first collision began, s.
    pub first_collision_t: Option<f64>,
    /// Where the physics body's controller took its pose from: `truth` or
    /// `odometry`.
    pub localization: Option<String>,
    /// Distance from the pose the controller used to the true pose at the
    /// end, m (0 under `truth`).
    pub localization_error_final: Option<f64>,
    /// Largest such distance over the run, m.
    pub localization_error_max: Option<f64>,
    /// The kinematic reference's outcome (model `both`).
    pub ref_outcome: Option<String>,
    /// The reference's time to goal, s.
    pub ref_time_to_goal: Option<f64>,
    /// The reference's length driven, m.
    pub ref_path_length: Option<f64>,
    /// Distance between the final poses of body and reference, m.
    pub divergence_final: Option<f64>,
    /// Mean distance from the body's samples to the reference's path, m.
    pub divergence_spatial_mean: Option<f64>,
    /// Largest such distance, m.
    pub divergence_spatial_max: Option<f64>,
    /// Mean along-track lag of the body behind the reference, s.
    pub divergence_lag_mean: Option<f64>,
    /// The lag of largest magnitude, s (signed).
    pub divergence_lag_max: Option<f64>,
    /// The truth's commands replayed on the noise-free unicycle: distance
    /// from the body at the end, m (model mismatch).
    pub mismatch_final: Option<f64>,
    /// Largest such distance over the run, m.
    pub mismatch_max: Option<f64>,
    /// Physics time to goal minus the reference's, s.
    pub time_to_goal_diff: Option<f64>,
    /// Physics length driven minus the reference's, m.
    pub path_length_diff: Option<f64>,
    /// Wall time of the run, ms (empty with `--no-timing`).
    pub run_ms: Option<f64>,
}

/// Whether a list of sigmas (`noise`, `physics_noise`) is all zeros.
fn all_zero(sigmas: &str) -> bool {
    sigmas
        .split(',')
        .all(|x| x.parse::<f64>().is_ok_and(|x| x == 0.0))
}

impl RunSummaryRow {
    /// Whether the truth (the physics body) ran without noise: its
    /// `physics_noise` all zeros (`false` without physics).
    pub fn truth_quiet(&self) -> bool {
        self.physics_noise.as_deref().is_some_and(all_zero)
    }

    /// Whether the run had no noise at all: neither the reference's nor,
    /// with physics, the truth's.
    pub fn quiet(&self) -> bool {
        all_zero(&self.noise) && self.physics_noise.as_deref().is_none_or(all_zero)
    }

    /// The planner, as a value (`None`: a name gridnav does not know).
    pub fn planner_kind(&self) -> Option<PlannerKind> {
        PlannerKind::named(&self.planner)
    }

    /// How the plan was driven, as a value.
    pub fn drive_mode(&self) -> Option<DriveMode> {
        DriveMode::named(&self.mode)
    }

    /// Which bodies drove, as a value.
    pub fn bodies(&self) -> Option<Bodies> {
        Bodies::named(&self.model)
    }

    /// Whether the controller's pose came from the body's odometry (only
    /// with physics).
    pub fn on_odometry(&self) -> bool {
        self.localization.as_deref().and_then(Localization::named) == Some(Localization::Odometry)
    }
}

/// The summary row of a run; `timing` false leaves `run_ms` empty.
pub fn run_summary_row(world: &World, r: &RunReport, timing: bool) -> RunSummaryRow {
    let q = &r.query;
    let m = &r.metrics;
    let planned_length = r.drive.planned_length();
    let mut row = RunSummaryRow {
        world: world.name.clone(),
        case: q.plan.case.clone(),
        grid: q.plan.grid.clone(),
        resolution: q.plan.params.resolution,
        planner: q.planner_name().into(),
        cost_model: q.plan.model.as_str().into(),
        mode: q.mode.as_str().into(),
        controller: q.control.kind.as_str().into(),
        noise: q.noise.to_string(),
        seed: q.seed,
        outcome: r.drive.outcome.as_str().into(),
        stuck_cause: r.drive.stuck_cause.map(|c| c.as_str().into()),
        success: r.success(),
        time_to_goal: m.time_to_goal.map(round_m),
        duration: round_m(m.duration),
        path_length: round_m(m.path_length),
        planned_length: round_m(planned_length),
        planned_cost: r.drive.planned_cost,
        route_clearance: r.drive.route_clearance.map(round_m),
        final_distance: round_m(m.final_distance),
        cross_track_rms: round_m(m.cross_track_rms),
        cross_track_max: round_m(m.cross_track_max),
        max_dv_dt: round_m(m.max_dv_dt),
        max_domega_dt: round_m(m.max_domega_dt),
        max_dv_dt_cmd: round_m(m.max_dv_dt_cmd),
        max_domega_dt_cmd: round_m(m.max_domega_dt_cmd),
        max_v: round_m(m.max_v),
        max_omega: round_m(m.max_omega),
        max_v_cmd: round_m(m.max_v_cmd),
        max_omega_cmd: round_m(m.max_omega_cmd),
        plans: r.plans,
        effort: r.effort,
        scanned: r.scanned,
        off_cell: r.drive.off_cell,
        steps: r.drive.samples.len(),
        model: q.model.as_str().into(),
        collision_policy: q.collision.as_str().into(),
        run_ms: timing.then_some(crate::output::write::millis(r.elapsed)),
        ..RunSummaryRow::default()
    };
    physics_columns(&mut row, r);
    reference_columns(&mut row, r);
    row
}

/// The summary row's physics columns: the physical world, its contacts and
/// the odometry's error (all empty without physics).
fn physics_columns(row: &mut RunSummaryRow, r: &RunReport) {
    let (q, m) = (&r.query, &r.metrics);
    let Some(c) = r.contacts.as_ref() else {
        return;
    };
    row.physics_dt = Some(q.physics.dt);
    row.truth = Some(q.physics.truth.to_string());
    row.truth_resolution = match q.physics.truth {
        TruthGeometry::Cells { resolution } => Some(resolution),
        TruthGeometry::Shapes { .. } => None,
    };
    row.physics_noise = Some(q.physics.noise.to_string());
    row.colliders = Some(c.colliders.to_string());
    row.collisions = Some(c.episodes.len());
    row.contact_time = Some(round_m(c.contact_time));
    row.max_penetration = Some(round_m(c.max_penetration));
    row.min_clearance = c
        .min_clearance
        .is_finite()
        .then(|| round_m(c.min_clearance));
    row.localization = Some(q.physics.localization.as_str().into());
    row.localization_error_final = Some(round_m(m.localization_error_final));
    row.localization_error_max = Some(round_m(m.localization_error_max));
    row.first_collision_t = c.episodes.first().map(|e| round_m(e.start));
}

/// The summary row's columns of the kinematic reference, the divergence
/// from it and the model mismatch (each empty without it).
fn reference_columns(row: &mut RunSummaryRow, r: &RunReport) {
    if let Some(rd) = r.reference.as_ref() {
        row.ref_outcome = Some(rd.drive.outcome.as_str().into());
        row.ref_time_to_goal = rd.metrics.time_to_goal.map(round_m);
        row.ref_path_length = Some(round_m(rd.metrics.path_length));
    }
    if let Some(d) = r.divergence {
        row.divergence_final = Some(round_m(d.final_distance));
        row.divergence_spatial_mean = Some(round_m(d.spatial_mean));
        row.divergence_spatial_max = Some(round_m(d.spatial_max));
        row.divergence_lag_mean = Some(round_m(d.lag_mean));
        row.divergence_lag_max = Some(round_m(d.lag_max));
        row.time_to_goal_diff = d.time_to_goal_diff.map(round_m);
        row.path_length_diff = Some(round_m(d.path_length_diff));
    }
    if let Some(mm) = r.mismatch {
        row.mismatch_final = Some(round_m(mm.final_distance));
        row.mismatch_max = Some(round_m(mm.max_distance));
    }
}

/// `waypoints.csv`: the points the controller drove to, start first.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct WaypointRow {
    /// Index (0 = the start point; `trajectory.csv`'s `waypoint`).
    pub waypoint: usize,
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
}

/// The waypoint rows of a run.
pub fn waypoint_rows(r: &RunReport) -> Vec<WaypointRow> {
    r.drive
        .waypoints
        .iter()
        .enumerate()
        .map(|(waypoint, p)| WaypointRow {
            waypoint,
            x: round_m(p.x),
            y: round_m(p.y),
        })
        .collect()
}

/// `scen-drives.csv`: one row per MovingAI query driven (`scen --drive`).
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct ScenDriveRow {
    /// Line of the query in the `.scen` file.
    pub line: usize,
    /// Start column (MovingAI coordinates, y down).
    pub start_x: u32,
    /// Start row, from the top.
    pub start_y: u32,
    /// Goal column.
    pub goal_x: u32,
    /// Goal row, from the top.
    pub goal_y: u32,
    /// The start, m (the start cell's centre in the world's frame).
    pub start_m: String,
    /// The goal, m.
    pub goal_m: String,
    /// Stored optimal length, cells.
    pub optimal: f64,
    /// Octile cost of the planned cells, in steps (1 straight, √2
    /// diagonal): the stored optimal length when the plan is optimal.
    pub planned_cost: f64,
    /// The planner that planned the drive: `offline` (A*) or `jps`.
    pub planner: String,
    /// `reached`, `timeout`, `stuck` or `no-path`.
    pub outcome: String,
    /// Reached without a collision of the physics body.
    pub success: Option<bool>,
    /// Collision episodes of the physics body.
    pub collisions: Option<usize>,
    /// Time in contact, s.
    pub contact_time: Option<f64>,
    /// Smallest distance from the body to an obstacle or wall, m.
    pub min_clearance: Option<f64>,
    /// When the robot came within the goal tolerance, s (empty: never).
    pub time_to_goal: Option<f64>,
    /// Length driven, m.
    pub path_length: f64,
    /// Length of the planned waypoints, m.
    pub planned_length: f64,
    /// RMS distance to the planned path, m.
    pub cross_track_rms: f64,
    /// Largest distance to the planned path, m.
    pub cross_track_max: f64,
    /// The kinematic reference's outcome.
    pub ref_outcome: Option<String>,
    /// The reference's time to goal, s.
    pub ref_time_to_goal: Option<f64>,
    /// Largest distance from the body's samples to the reference's path, m.
    pub divergence_spatial_max: Option<f64>,
    /// Wall time of the run, ms (empty with `--no-timing`).
    pub run_ms: Option<f64>,
    /// Why the run was refused before it drove (outcome `refused`: a
    /// start the robot's disk cannot stand on, say); empty otherwise.
    pub refused: Option<String>,
}

/// The row of query `q` driven as `r` on `world` (or refused: its error),
/// planned by `planner`.
pub fn scen_drive_row(
    world: &World,
    (q, planner): (&crate::plan::Scenario, crate::plan::PlannerKind),
    r: &crate::error::Result<RunReport>,
    timing: bool,
) -> ScenDriveRow {
    let r = match r {
        Ok(r) => r,
        Err(e) => {
            return ScenDriveRow {
                line: q.line,
                start_x: q.start_x,
                start_y: q.start_y,
                goal_x: q.goal_x,
                goal_y: q.goal_y,
                optimal: q.optimal,
                planner: planner.to_string(),
                outcome: "refused".into(),
                refused: Some(e.to_string()),
                ..ScenDriveRow::default()
            };
        }
    };
    let s = run_summary_row(world, r, timing);
    let p = |p: crate::geometry::Point2| format!("{},{}", round_m(p.x), round_m(p.y));
    ScenDriveRow {
        line: q.line,
        start_x: q.start_x,
        start_y: q.start_y,
        goal_x: q.goal_x,
        goal_y: q.goal_y,
        start_m: p(r.query.plan.start),
        goal_m: p(r.query.plan.goal),
        optimal: q.optimal,
        planned_cost: round_m(s.planned_cost),
        planner: planner.to_string(),
        outcome: s.outcome,
        success: s.success,
        collisions: s.collisions,
        contact_time: s.contact_time,
        min_clearance: s.min_clearance,
        time_to_goal: s.time_to_goal,
        path_length: s.path_length,
        planned_length: s.planned_length,
        cross_track_rms: s.cross_track_rms,
        cross_track_max: s.cross_track_max,
        ref_outcome: s.ref_outcome,
        ref_time_to_goal: s.ref_time_to_goal,
        divergence_spatial_max: s.divergence_spatial_max,
        run_ms: s.run_ms,
        refused: None,
    }
}
