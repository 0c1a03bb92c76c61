//! What the figures show, built from the CSV rows a command writes, and the
//! same again read back from a folder of those files (`gridnav plot DIR`).
//! Building both ways from the rows is what makes a redraw byte-identical:
//! the CSV holds the shortest text that reads back as the same `f64`.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::rows::{ExpandedRow, GridCellRow, HeuristicRow, PathRow, ReplanRow, SummaryRow};
use super::run_rows::{RunSummaryRow, TrajectoryRow, WaypointRow};
use super::{plot, round_m};
use crate::error::Result;
use crate::grid::OccupancyGrid;
use crate::study::RunReport;
use crate::world::{Scene, Shape, World};

mod read_map;
mod read_plan;
mod read_run;
mod table;

pub use self::read_plan::MAX_HEURISTIC_BARS;

/// `map.csv`: the map a figure is drawn on (one row).
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct MapRow {
    /// World name.
    pub world: String,
    /// Bounds, m.
    pub x_min: f64,
    /// Bounds, m.
    pub y_min: f64,
    /// Bounds, m.
    pub x_max: f64,
    /// Bounds, m.
    pub y_max: f64,
    /// Cell side, m.
    pub resolution: f64,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// The robot's speed cap, m/s.
    pub max_speed: f64,
    /// The robot's angular speed cap, rad/s.
    pub max_omega: f64,
}

/// The map row of `grid` in `world`.
pub fn map_row(world: &World, grid: &OccupancyGrid) -> MapRow {
    MapRow {
        world: world.name.clone(),
        x_min: world.bounds.min.x,
        y_min: world.bounds.min.y,
        x_max: world.bounds.max.x,
        y_max: world.bounds.max.y,
        resolution: grid.resolution(),
        width: grid.width(),
        height: grid.height(),
        max_speed: world.robot.limits.max_speed,
        max_omega: world.robot.limits.max_omega,
    }
}

/// `obstacles.csv`: where the obstacles that events change were, every
/// second of a run (worlds with events only).
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct ObstacleRow {
    /// Time, s.
    pub t: f64,
    /// Index of the obstacle in the world file.
    pub obstacle: usize,
    /// Its bounding box, m.
    pub x_min: f64,
    /// Its bounding box, m.
    pub y_min: f64,
    /// Its bounding box, m.
    pub x_max: f64,
    /// Its bounding box, m.
    pub y_max: f64,
}

/// `collisions.csv`: the physics body's collision episodes.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct CollisionRow {
    /// When contact began, s.
    pub start: f64,
    /// When it ended, s (the run's end if it never did).
    pub end: f64,
    /// The robot's centre when it began, m.
    pub x: f64,
    /// The robot's centre when it began, m.
    pub y: f64,
    /// Deepest penetration in the episode, m.
    pub max_penetration: f64,
}

/// The collision rows of a run (none without physics).
pub fn collision_rows(r: &RunReport) -> Vec<CollisionRow> {
    r.contacts.as_ref().map_or_else(Vec::new, |c| {
        c.episodes
            .iter()
            .map(|e| CollisionRow {
                start: round_m(e.start),
                end: round_m(e.end),
                x: round_m(e.at.x),
                y: round_m(e.at.y),
                max_penetration: round_m(e.max_penetration),
            })
            .collect()
    })
}

/// The obstacles events change, replayed along the run every second.
pub fn obstacle_rows(world: &World, r: &RunReport) -> Vec<ObstacleRow> {
    let mut scene = Scene::new(world);
    if scene.is_static() {
        return Vec::new();
    }
    let changing: Vec<usize> = (0..scene.len())
        .filter(|&i| world.events.iter().any(|e| e.obstacle == i))
        .collect();
    let mut out = Vec::new();
    let mut next = 0.0;
    for s in &r.drive.samples {
        let at = s.cell.map_or(s.pose.point(), |c| r.grid.center_of(c));
        scene.advance(s.t, at);
        if s.t + 1e-9 < next {
            continue;
        }
        next += 1.0;
        for &i in &changing {
            if !scene.is_present(i) {
                continue;
            }
            let (lo, hi) = match scene.shape_at(i, s.t) {
                Shape::Point { at } => {
                    let h = r.grid.resolution() / 2.0;
                    ((at.x - h, at.y - h), (at.x + h, at.y + h))
                }
                Shape::Circle { center, radius } => (
                    (center.x - radius, center.y - radius),
                    (center.x + radius, center.y + radius),
                ),
                Shape::Rect { min, max } => ((min.x, min.y), (max.x, max.y)),
            };
            out.push(ObstacleRow {
                t: round_m(s.t),
                obstacle: i,
                x_min: round_m(lo.0),
                y_min: round_m(lo.1),
                x_max: round_m(hi.0),
                y_max: round_m(hi.1),
            });
        }
    }
    out
}

/// A map with its occupied and inflated cells.
#[derive(Debug, Clone, PartialEq)]
pub struct MapData {
    /// Bounds, m.
    pub x_min: f64,
    /// Bounds, m.
    pub y_min: f64,
    /// Bounds, m.
    pub x_max: f64,
    /// Bounds, m.
    pub y_max: f64,
    /// Cell side, m.
    pub resolution: f64,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Speed cap, m/s.
    pub max_speed: f64,
    /// Angular speed cap, rad/s.
    pub max_omega: f64,
    /// Occupied cells.
    pub occupied: Vec<(u32, u32)>,
    /// Inflated cells.
    pub inflated: Vec<(u32, u32)>,
}

impl MapData {
    fn new(m: &MapRow, cells: &[GridCellRow]) -> Self {
        let pick = |s: &str| {
            cells
                .iter()
                .filter(|c| c.state == s)
                .map(|c| (c.ix, c.iy))
                .collect()
        };
        MapData {
            x_min: m.x_min,
            y_min: m.y_min,
            x_max: m.x_max,
            y_max: m.y_max,
            resolution: m.resolution,
            width: m.width,
            height: m.height,
            max_speed: m.max_speed,
            max_omega: m.max_omega,
            occupied: pick("occupied"),
            inflated: pick("inflated"),
        }
    }
}

/// The plan figure's data.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanFigure {
    /// Title: world, case, grid, planner, cost model and heuristic.
    pub title: String,
    /// The map.
    pub map: MapData,
    /// Expanded cells.
    pub expanded: Vec<(u32, u32)>,
    /// The path through cell centres (the walk of an online planner), m.
    pub path: Vec<(f64, f64)>,
    /// Its legend label.
    pub path_label: String,
    /// Where the replans happened, m.
    pub replans: Vec<(f64, f64)>,
    /// Start point, m.
    pub start: (f64, f64),
    /// Goal point, m.
    pub goal: (f64, f64),
}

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

impl PlanFiles {
    /// The figure's data.
    pub fn figure(&self) -> PlanFigure {
        let s = &self.summary;
        PlanFigure {
            title: format!(
                "{} · {} on {} ({} m) · {} · {}, {}",
                s.world, s.case, s.grid, s.resolution, s.planner, s.cost_model, s.heuristic
            ),
            map: MapData::new(&self.map, &self.cells),
            expanded: self.expanded.iter().map(|e| (e.ix, e.iy)).collect(),
            path: self.path.iter().map(|p| (p.x, p.y)).collect(),
            path_label: if s.planner == "offline" {
                "path".into()
            } else {
                "visited".into()
            },
            replans: self.replans.iter().map(|r| (r.x, r.y)).collect(),
            start: (s.start_x, s.start_y),
            goal: (s.goal_x, s.goal_y),
        }
    }

    /// `plan.svg`.
    ///
    /// # Errors
    /// As [`plot::plan_svg`].
    pub fn svgs(&self) -> Result<Vec<(&'static str, String)>> {
        Ok(vec![("plan.svg", plot::plan_svg(&self.figure())?)])
    }
}

/// One point of a run's time series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesPoint {
    /// Time, s.
    pub t: f64,
    /// Executed speed, m/s.
    pub v: f64,
    /// Executed angular speed, rad/s.
    pub omega: f64,
    /// Commanded speed, m/s.
    pub v_cmd: f64,
    /// Commanded angular speed, rad/s.
    pub omega_cmd: f64,
    /// Heading, rad.
    pub theta: f64,
    /// Distance to the target, m.
    pub distance: f64,
    /// Cross-track error, m.
    pub cross_track: f64,
}

/// The run figures' data.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFigure {
    /// Title: world, case, grid, planner, mode, model and seed.
    pub title: String,
    /// The map.
    pub map: MapData,
    /// The planned waypoints, m.
    pub waypoints: Vec<(f64, f64)>,
    /// The truth body's positions, m.
    pub body: Vec<(f64, f64)>,
    /// Its legend label.
    pub body_label: String,
    /// The kinematic reference's positions (model `both`), m.
    pub reference: Vec<(f64, f64)>,
    /// Poses for heading arrows, every second.
    pub arrows: Vec<(f64, f64, f64)>,
    /// Where collision episodes began, m.
    pub collisions: Vec<(f64, f64)>,
    /// Changing obstacles over time.
    pub obstacles: Vec<ObstacleRow>,
    /// Start point, m.
    pub start: (f64, f64),
    /// Goal point, m.
    pub goal: (f64, f64),
    /// The truth's time series.
    pub series: Vec<SeriesPoint>,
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
}

impl RunFiles {
    /// The figures' data.
    pub fn figure(&self) -> RunFigure {
        let s = &self.summary;
        // Rows past the truth's end repeat its last pose.
        let truth = &self.trajectory[..s.steps.min(self.trajectory.len())];
        let mut arrows = Vec::new();
        let mut next = 0.0;
        for r in truth {
            if r.t + 1e-9 >= next {
                arrows.push((r.x, r.y, r.theta));
                next += 1.0;
            }
        }
        let collisions = self.collisions.iter().map(|c| (c.x, c.y)).collect();
        let wp: Vec<(f64, f64)> = self.waypoints.iter().map(|w| (w.x, w.y)).collect();
        RunFigure {
            title: format!(
                "{} · {} on {} ({} m) · {}, {} · {} · seed {}",
                s.world, s.case, s.grid, s.resolution, s.planner, s.mode, s.model, s.seed
            ),
            map: MapData::new(&self.map, &self.cells),
            body: truth.iter().map(|r| (r.x, r.y)).collect(),
            body_label: if s.model == "kinematic" {
                "kinematic model".into()
            } else {
                "physics body".into()
            },
            reference: self
                .trajectory
                .iter()
                .filter_map(|r| r.ref_x.zip(r.ref_y))
                .collect(),
            arrows,
            collisions,
            obstacles: self.obstacles.clone(),
            start: wp.first().copied().unwrap_or_default(),
            goal: wp.last().copied().unwrap_or_default(),
            waypoints: wp,
            series: truth
                .iter()
                .map(|r| SeriesPoint {
                    t: r.t,
                    v: r.v,
                    omega: r.omega,
                    v_cmd: r.v_cmd,
                    omega_cmd: r.omega_cmd,
                    theta: r.theta,
                    distance: r.distance_error,
                    cross_track: r.cross_track,
                })
                .collect(),
        }
    }

    /// `run.svg` and `run-series.svg`.
    ///
    /// # Errors
    /// As [`plot::run_svg`].
    pub fn svgs(&self) -> Result<Vec<(&'static str, String)>> {
        let f = self.figure();
        Ok(vec![
            ("run.svg", plot::run_svg(&f)?),
            ("run-series.svg", plot::series_svg(&f)?),
        ])
    }
}

/// The heuristic comparison's data: values per case and heuristic.
#[derive(Debug, Clone, PartialEq)]
pub struct HeuristicsFigure {
    /// Title.
    pub title: String,
    /// Cases, in order.
    pub cases: Vec<String>,
    /// Heuristics, in order.
    pub heuristics: Vec<String>,
    /// Cost per case and heuristic (`None`: no path).
    pub costs: Vec<Vec<Option<f64>>>,
    /// Expanded cells per case and heuristic.
    pub expanded: Vec<Vec<Option<f64>>>,
}

/// The heuristic figure of `heuristics.csv`'s rows.
pub fn heuristics_figure(rows: &[HeuristicRow]) -> HeuristicsFigure {
    // Each name's index, in the order of first appearance.
    let mut cases: Vec<String> = Vec::new();
    let mut heuristics: Vec<String> = Vec::new();
    let mut case_at = HashMap::new();
    let mut heuristic_at = HashMap::new();
    let mut at = Vec::with_capacity(rows.len());
    for r in rows {
        let case = format!("{}@{}", r.case, r.grid);
        let c = *case_at.entry(case.clone()).or_insert_with(|| {
            cases.push(case);
            cases.len() - 1
        });
        let h = *heuristic_at.entry(r.heuristic.as_str()).or_insert_with(|| {
            heuristics.push(r.heuristic.clone());
            heuristics.len() - 1
        });
        at.push((c, h));
    }
    let mut costs = vec![vec![None; heuristics.len()]; cases.len()];
    let mut expanded = vec![vec![None; heuristics.len()]; cases.len()];
    for (r, &(c, h)) in rows.iter().zip(&at) {
        costs[c][h] = r.cost;
        expanded[c][h] = Some(r.expanded as f64);
    }
    let world = rows.first().map_or("", |r| r.world.as_str());
    let model = rows.first().map_or("", |r| r.cost_model.as_str());
    HeuristicsFigure {
        title: format!(
            "{world} · heuristics under the {model} cost model: cost and expanded cells"
        ),
        cases,
        heuristics,
        costs,
        expanded,
    }
}

/// The figures of one folder written by `plan --svg`, `run --svg`,
/// `heuristics --svg` or the main job, redrawn from its CSV files: the
/// file names and SVG texts. A folder with `summary.csv` and `map.csv` is
/// a run's when the summary has a `mode` column, else a plan's; a folder
/// with `heuristics.csv` holds the heuristic comparison. Nothing read is
/// trusted: every row is checked (see the readers) before a figure is
/// drawn, and the map's size against the grid's caps before any cell of
/// it is allocated.
///
/// # Errors
/// [`crate::Error::Io`] for a file missing, unreadable or not a regular
/// file; [`crate::Error::Line`] for an empty file, a header without a
/// column, a row of the wrong length, a missing row, a grid larger than
/// gridnav builds; [`crate::Error::Field`] for a value outside its
/// column's domain, naming the file, the line, the column, the value and
/// what was expected.
pub fn redraw_dir(dir: &Path) -> Result<Vec<(PathBuf, String)>> {
    let mut out = Vec::new();
    // Present even as a dangling link: reading it then says so.
    let present = |p: &Path| std::fs::symlink_metadata(p).is_ok();
    let summary = dir.join("summary.csv");
    let map = dir.join("map.csv");
    if present(&summary) && present(&map) {
        let map = read_map::read_map(&map)?;
        let svgs = if table::has_column(&summary, "mode")? {
            read_run::read_run(dir, &map)?.svgs()?
        } else {
            read_plan::read_plan(dir, &map)?.svgs()?
        };
        out.extend(svgs.into_iter().map(|(n, s)| (dir.join(n), s)));
    }
    let h = dir.join("heuristics.csv");
    if present(&h) {
        let rows = read_plan::read_heuristics(&h)?;
        out.push((
            dir.join("heuristics.svg"),
            plot::heuristics_svg(&heuristics_figure(&rows))?,
        ));
    }
    Ok(out)
}

/// The files of a plan, as `plan --out --svg` writes them.
pub fn plan_files(world: &World, r: &crate::study::PlanReport, timing: bool) -> PlanFiles {
    PlanFiles {
        summary: super::summary_row(world, r, timing),
        map: map_row(world, &r.grid),
        cells: super::grid_rows(&r.grid),
        path: super::path_rows(r),
        expanded: super::expanded_rows(r),
        replans: super::replan_rows(r),
    }
}

/// The files of a run, as `run --out --svg` writes them.
pub fn run_files(world: &World, r: &RunReport, timing: bool) -> RunFiles {
    RunFiles {
        summary: super::run_summary_row(world, r, timing),
        map: map_row(world, &r.grid),
        cells: super::grid_rows(&r.grid),
        waypoints: super::waypoint_rows(r),
        trajectory: super::trajectory_rows(r),
        obstacles: obstacle_rows(world, r),
        collisions: collision_rows(r),
    }
}

impl PlanFiles {
    /// Adds every file (CSVs and figures) under `dir`.
    ///
    /// # Errors
    /// As [`super::Outputs::add_csv`] and [`plot::plan_svg`].
    pub fn add_to(&self, out: &mut super::Outputs, dir: &Path) -> Result<()> {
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

impl RunFiles {
    /// Adds every file (CSVs and figures) under `dir`.
    ///
    /// # Errors
    /// As [`super::Outputs::add_csv`] and [`plot::run_svg`].
    pub fn add_to(&self, out: &mut super::Outputs, dir: &Path) -> Result<()> {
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
        }
        for (name, svg) in self.svgs()? {
            out.add(dir.join(name), svg.into_bytes());
        }
        Ok(())
    }
}

/// One line of a sweep figure: a value against the planning resolution,
/// with its band.
#[derive(Debug, Clone, PartialEq)]
pub struct BandSeries {
    /// What the line is (a case, a planner, ...).
    pub label: String,
    /// Per resolution (m): the line's value and the band's low and high.
    pub points: Vec<BandPoint>,
}

/// A point of a [`BandSeries`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandPoint {
    /// Planning resolution, m.
    pub resolution: f64,
    /// The line's value (a median, a rate).
    pub value: f64,
    /// The band's low end (p10, the interval's low end).
    pub low: f64,
    /// The band's high end.
    pub high: f64,
}

/// A figure of values against resolution, one line a series.
#[derive(Debug, Clone, PartialEq)]
pub struct BandFigure {
    /// Title.
    pub title: String,
    /// The value's name and unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<BandSeries>,
}

/// A scatter of two quantities, one point per label.
#[derive(Debug, Clone, PartialEq)]
pub struct ScatterFigure {
    /// Title.
    pub title: String,
    /// The x quantity.
    pub x_label: String,
    /// The y quantity.
    pub y_label: String,
    /// The points: label, x, y.
    pub points: Vec<ScatterPoint>,
}

/// A point of a [`ScatterFigure`].
#[derive(Debug, Clone, PartialEq)]
pub struct ScatterPoint {
    /// Which series it belongs to (its colour).
    pub label: String,
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
}
