//! The figure bundles of a plan and a run: the rows a figure is drawn
//! from, with the figure data built from them and the SVG files.

use crate::error::Result;
use crate::output::draw;
use crate::output::figures::{
    Accelerations, MapData, PlanFigure, RunFigure, SeriesPoint, rates, sensed_cells, unwrap_angles,
};
use crate::output::rows::{
    CollisionRow, ExpandedRow, GridCellRow, MapRow, ObstacleRow, PathRow, ReplanRow, RunSummaryRow,
    SummaryRow, TrajectoryRow, TruthRow, WaypointRow, collision_rows, map_row, obstacle_rows,
    truth_rows,
};
use crate::plan::{Outcome, PlannerKind, Strategy};
use crate::study::{Bodies, RunReport};
use crate::world::World;
use std::path::Path;

/// Everything a plan's files hold.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanFiles {
    /// `summary.csv`'s row.
    pub summary: SummaryRow,
    /// `map.csv`'s row.
    pub map: MapRow,
    /// `grid.csv`.
    pub cells: Vec<GridCellRow>,
    /// `path.csv`.
    pub path: Vec<PathRow>,
    /// `expanded.csv`.
    pub expanded: Vec<ExpandedRow>,
    /// `replans.csv` (empty when absent).
    pub replans: Vec<ReplanRow>,
}

/// The cells a sensing walk `walk` sensed and did not visit (every cell of
/// the walk senses, but the goal it ends on), with their legend's label;
/// none for the offline planner or without a sensor range.
fn sensed_along(
    s: &SummaryRow,
    map: &MapData,
    walk: &[(u32, u32)],
    online: bool,
) -> (Vec<(u32, u32)>, String) {
    match s.sensor_range_m {
        Some(range) if !s.planner_kind().is_some_and(PlannerKind::plans_offline) => {
            let from = if s.outcome_kind() == Some(Outcome::Reached) {
                &walk[..walk.len().saturating_sub(1)]
            } else {
                walk
            };
            // The planners' bound on the range (64 cells).
            let cells = (range / map.row.resolution).min(64.0);
            let label = if online {
                "sensed (8 neighbours a step)".to_string()
            } else {
                format!("sensed (in sight, {range} m)")
            };
            let mut sensed = sensed_cells(map, from, cells);
            // The goal the walk ends on is visited, not only sensed.
            let visited: std::collections::HashSet<&(u32, u32)> = walk.iter().collect();
            sensed.retain(|c| !visited.contains(c));
            (sensed, label)
        }
        _ => (Vec::new(), String::new()),
    }
}

impl PlanFiles {
    /// The figure's data, the map cropped to the route (start, goal, path,
    /// expanded and sensed cells, replans).
    pub fn figure(&self) -> PlanFigure {
        let s = &self.summary;
        let mut map = MapData::new(&self.map, &self.cells);
        let online = matches!(
            s.planner_kind().map(PlannerKind::strategy),
            Some(Strategy::Online(_))
        );
        let walk: Vec<(u32, u32)> = self.path.iter().map(|p| (p.ix, p.iy)).collect();
        let (sensed, sensed_label) = sensed_along(s, &map, &walk, online);
        // The online A*'s expanded cells are the cells it visited: the path.
        let expanded: Vec<(u32, u32)> = if online {
            Vec::new()
        } else {
            self.expanded.iter().map(|e| (e.ix, e.iy)).collect()
        };
        let path: Vec<(f64, f64)> = self.path.iter().map(|p| (p.x, p.y)).collect();
        let replans: Vec<(f64, f64)> = self.replans.iter().map(|r| (r.x, r.y)).collect();
        let (start, goal) = ((s.start_x, s.start_y), (s.goal_x, s.goal_y));
        let cells: Vec<(f64, f64)> = expanded
            .iter()
            .chain(&sensed)
            .map(|&c| map.center(c))
            .collect();
        map.view = map.route_view(
            [start, goal]
                .into_iter()
                .chain(path.iter().copied())
                .chain(replans.iter().copied())
                .chain(cells),
        );
        PlanFigure {
            title: format!(
                "{} · {} on {} ({} m) · {} · {}, {}",
                s.world, s.case, s.grid, s.resolution, s.planner, s.cost_model, s.heuristic
            ),
            map,
            expanded,
            sensed,
            sensed_label,
            visited: if s.planner_kind().is_some_and(PlannerKind::plans_offline) {
                Vec::new()
            } else {
                walk
            },
            path,
            path_label: if s.planner_kind().is_some_and(PlannerKind::plans_offline) {
                "path".into()
            } else {
                "visited".into()
            },
            replans,
            start,
            goal,
        }
    }

    /// `plan.svg`.
    ///
    /// # Errors
    /// As [`draw::plan_svg`].
    pub fn svgs(&self) -> Result<Vec<(&'static str, String)>> {
        Ok(vec![("plan.svg", draw::plan_svg(&self.figure())?)])
    }

    /// Adds every file (CSVs and figures) under `dir`.
    ///
    /// # Errors
    /// As [`crate::output::write::Outputs::add_csv`] and [`draw::plan_svg`].
    pub fn add_to(&self, out: &mut crate::output::write::Outputs, dir: &Path) -> Result<()> {
        out.add_csv(dir.join("summary.csv"), std::slice::from_ref(&self.summary))?;
        out.add_csv(dir.join("map.csv"), std::slice::from_ref(&self.map))?;
        out.add_csv(dir.join("grid.csv"), &self.cells)?;
        out.add_csv(dir.join("path.csv"), &self.path)?;
        out.add_csv(dir.join("expanded.csv"), &self.expanded)?;
        if !self.replans.is_empty() {
            out.add_csv(dir.join("replans.csv"), &self.replans)?;
        }
        for (name, svg) in self.svgs()? {
            out.add(dir.join(name), svg.into_bytes());
        }
        Ok(())
    }
}

/// Everything a run's files hold.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFiles {
    /// `summary.csv`'s row.
    pub summary: RunSummaryRow,
    /// `map.csv`'s row.
    pub map: MapRow,
    /// `grid.csv`.
    pub cells: Vec<GridCellRow>,
    /// `waypoints.csv`.
    pub waypoints: Vec<WaypointRow>,
    /// `trajectory.csv`.
    pub trajectory: Vec<TrajectoryRow>,
    /// `obstacles.csv` (empty when absent).
    pub obstacles: Vec<ObstacleRow>,
    /// `collisions.csv` (empty without physics).
    pub collisions: Vec<CollisionRow>,
    /// `truth.csv` (empty without physics).
    pub truth: Vec<TruthRow>,
}

/// The poses of `rows` a second apart, for heading arrows.
fn every_second(rows: &[TrajectoryRow]) -> Vec<(f64, f64, f64)> {
    let mut arrows = Vec::new();
    let mut next = 0.0;
    for r in rows {
        if r.t + 1e-9 >= next {
            arrows.push((r.x, r.y, r.theta));
            next += 1.0;
        }
    }
    arrows
}

/// Where a run figure draws the robot's disk: the start, each collision,
/// the end.
fn disk_places(body: &[(f64, f64)], collisions: &[(f64, f64)]) -> Vec<(f64, f64)> {
    body.first()
        .into_iter()
        .chain(collisions)
        .chain(body.last())
        .copied()
        .collect()
}

/// Moves the reference's unwrapped headings `ref_theta`, rad, onto the
/// truth's branch `theta`: the two loops may turn opposite ways from a
/// start heading pi from the target; whole turns apart they would read as
/// a bug. The whole curve moves by the whole turns that bring it closest to
/// the truth's on average.
fn onto_branch(theta: &[f64], ref_theta: &mut [f64]) {
    let common = theta.len().min(ref_theta.len());
    if common > 0 {
        let gap = theta[..common]
            .iter()
            .zip(&ref_theta[..common])
            .map(|(a, b)| a - b)
            .sum::<f64>()
            / common as f64;
        let turns = (gap / std::f64::consts::TAU).round() * std::f64::consts::TAU;
        if turns.is_finite() {
            for v in ref_theta {
                *v += turns;
            }
        }
    }
}

/// The truth's and the reference's accelerations, from the truth's rows
/// and the reference's `(t, theta, v, omega)`.
fn accelerations(truth: &[TrajectoryRow], refs: &[(f64, f64, f64, f64)]) -> Accelerations {
    let of = |f: fn(&TrajectoryRow) -> f64| -> Vec<(f64, f64)> {
        truth.iter().map(|r| (r.t, f(r))).collect()
    };
    Accelerations {
        linear: rates(&of(|r| r.v)),
        angular: rates(&of(|r| r.omega)),
        ref_linear: rates(&refs.iter().map(|r| (r.0, r.2)).collect::<Vec<_>>()),
        ref_angular: rates(&refs.iter().map(|r| (r.0, r.3)).collect::<Vec<_>>()),
    }
}

/// The legend's name of the body a run drove as its truth.
fn body_label(s: &RunSummaryRow) -> &'static str {
    if s.bodies() == Some(Bodies::Kinematic) {
        "kinematic model"
    } else {
        "physics body"
    }
}

/// The time series of the truth's rows, with its unwrapped headings
/// `theta`, rad.
fn series(truth: &[TrajectoryRow], theta: Vec<f64>) -> Vec<SeriesPoint> {
    truth
        .iter()
        .zip(theta)
        .map(|(r, theta)| SeriesPoint {
            t: r.t,
            v: r.v,
            omega: r.omega,
            v_cmd: r.v_cmd,
            omega_cmd: r.omega_cmd,
            theta,
            distance: r.distance_error,
            cross_track: r.cross_track,
        })
        .collect()
}

impl RunFiles {
    /// The figures' data.
    pub fn figure(&self) -> RunFigure {
        let s = &self.summary;
        // Rows past the truth's end repeat its last pose.
        let truth = &self.trajectory[..s.steps.min(self.trajectory.len())];
        let arrows = every_second(truth);
        let collisions: Vec<(f64, f64)> = self.collisions.iter().map(|c| (c.x, c.y)).collect();
        let wp: Vec<(f64, f64)> = self.waypoints.iter().map(|w| (w.x, w.y)).collect();
        let body: Vec<(f64, f64)> = truth.iter().map(|r| (r.x, r.y)).collect();
        let reference: Vec<(f64, f64)> = self
            .trajectory
            .iter()
            .filter_map(|r| r.ref_x.zip(r.ref_y))
            .collect();
        let disks = disk_places(&body, &collisions);
        let mut map = MapData::new(&self.map, &self.cells);
        map.view = map.route_view(
            wp.iter()
                .chain(&body)
                .chain(&reference)
                .chain(&collisions)
                .copied()
                .chain(
                    self.obstacles
                        .iter()
                        .flat_map(|o| [(o.x_min, o.y_min), (o.x_max, o.y_max)]),
                ),
        );
        let theta = unwrap_angles(&truth.iter().map(|r| r.theta).collect::<Vec<_>>());
        let refs: Vec<_> = self
            .trajectory
            .iter()
            .filter_map(|r| Some((r.t, r.ref_theta?, r.ref_v?, r.ref_omega?)))
            .collect();
        let mut ref_theta = unwrap_angles(&refs.iter().map(|r| r.1).collect::<Vec<_>>());
        onto_branch(&theta, &mut ref_theta);
        let accel = accelerations(truth, &refs);
        RunFigure {
            title: format!(
                "{} · {} on {} ({} m) · {}, {} · {} · seed {}",
                s.world, s.case, s.grid, s.resolution, s.planner, s.mode, s.model, s.seed
            ),
            map,
            body,
            body_label: body_label(s).into(),
            reference,
            arrows,
            collisions,
            obstacles: self.obstacles.clone(),
            truth: self.truth.clone(),
            truth_label: s.truth.clone().unwrap_or_default(),
            disks: (self.map.robot_radius, disks),
            start: wp.first().copied().unwrap_or_default(),
            goal: wp.last().copied().unwrap_or_default(),
            waypoints: wp,
            series: series(truth, theta),
            ref_theta: refs.iter().map(|r| r.0).zip(ref_theta).collect(),
            accel,
        }
    }

    /// `run.svg` and `run-series.svg`.
    ///
    /// # Errors
    /// As [`draw::run_svg`].
    pub fn svgs(&self) -> Result<Vec<(&'static str, String)>> {
        let f = self.figure();
        Ok(vec![
            ("run.svg", draw::run_svg(&f)?),
            ("run-series.svg", draw::series_svg(&f)?),
        ])
    }

    /// Adds every file (CSVs and figures) under `dir`.
    ///
    /// # Errors
    /// As [`crate::output::write::Outputs::add_csv`] and [`draw::run_svg`].
    pub fn add_to(&self, out: &mut crate::output::write::Outputs, dir: &Path) -> Result<()> {
        out.add_csv(dir.join("summary.csv"), std::slice::from_ref(&self.summary))?;
        out.add_csv(dir.join("map.csv"), std::slice::from_ref(&self.map))?;
        out.add_csv(dir.join("grid.csv"), &self.cells)?;
        out.add_csv(dir.join("waypoints.csv"), &self.waypoints)?;
        out.add_csv(dir.join("trajectory.csv"), &self.trajectory)?;
        if !self.obstacles.is_empty() {
            out.add_csv(dir.join("obstacles.csv"), &self.obstacles)?;
        }
        if self.summary.collisions.is_some() {
            out.add_csv(dir.join("collisions.csv"), &self.collisions)?;
            out.add_csv(dir.join("truth.csv"), &self.truth)?;
        }
        for (name, svg) in self.svgs()? {
            out.add(dir.join(name), svg.into_bytes());
        }
        Ok(())
    }
}

/// The files of a plan, as `plan --out --svg` writes them.
pub fn plan_files(world: &World, r: &crate::study::PlanReport, timing: bool) -> PlanFiles {
    PlanFiles {
        summary: crate::output::rows::summary_row(world, r, timing),
        map: map_row(world, &r.grid),
        cells: crate::output::rows::grid_rows(&r.grid),
        path: crate::output::rows::path_rows(r),
        expanded: crate::output::rows::expanded_rows(r),
        replans: crate::output::rows::replan_rows(r),
    }
}

/// The files of a run, as `run --out --svg` writes them.
pub fn run_files(world: &World, r: &RunReport, timing: bool) -> RunFiles {
    RunFiles {
        summary: crate::output::rows::run_summary_row(world, r, timing),
        map: map_row(world, &r.grid),
        cells: crate::output::rows::grid_rows(&r.grid),
        waypoints: crate::output::rows::waypoint_rows(r),
        trajectory: crate::output::rows::trajectory_rows(r),
        obstacles: obstacle_rows(world, r),
        collisions: collision_rows(world, r),
        truth: truth_rows(world, r),
    }
}
