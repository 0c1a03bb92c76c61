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
use crate::sim::Touched;
use crate::study::RunReport;
use crate::world::{Scene, Shape, World};

mod heuristic_paths;
mod read_aggregate;
mod read_heuristic_paths;
mod read_map;
mod read_plan;
mod read_run;
mod table;

pub use self::heuristic_paths::{
    HeuristicGrid, HeuristicPathFiles, HeuristicPathRow, HeuristicPathsFigure, MAX_PATH_PANELS,
    PathCase, PathPanel, heuristic_path_files, heuristic_paths_figure,
};
pub use self::read_aggregate::{MAX_AGGREGATE_ROWS, read_aggregate};
pub use self::read_heuristic_paths::MAX_PATH_MAP_CELLS;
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
    /// The robot's linear acceleration limit, m/s² (drawn in
    /// `run-series.svg`).
    pub max_accel: f64,
    /// The robot's angular acceleration limit, rad/s².
    pub max_alpha: f64,
    /// The robot's radius, m (its disk drawn at the start, at each
    /// collision and at the end of a run).
    pub robot_radius: f64,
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
        max_accel: world.robot.limits.max_accel,
        max_alpha: world.robot.limits.max_alpha,
        robot_radius: world.robot.radius,
    }
}

/// `obstacles.csv`: where the obstacles that events change were, every
/// second of a run (worlds with events only).
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct ObstacleRow {
    /// Time, s.
    pub t: f64,
    /// Index of the obstacle in the world file, from 0.
    pub obstacle: usize,
    /// Its name: its `id`, or `#INDEX` without one.
    pub id: String,
    /// Its bounding box, m.
    pub x_min: f64,
    /// Its bounding box, m.
    pub y_min: f64,
    /// Its bounding box, m.
    pub x_max: f64,
    /// Its bounding box, m.
    pub y_max: f64,
}

/// `truth.csv`: the physical world's fixed obstacles as the physics body
/// meets them, a row a piece: with `cells` truth, each obstacle's cells at
/// the truth resolution merged into rows of cells (shape `cells`); with
/// `shapes` truth, each rectangle (`rect`) and each circle or point's
/// post (`circle`, its bounding box). Obstacles that events change are in
/// `obstacles.csv` instead.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct TruthRow {
    /// Index of the obstacle in the world file, from 0.
    pub obstacle: usize,
    /// Its name: its `id`, or `#INDEX` without one.
    pub id: String,
    /// `cells`, `rect` or `circle`.
    pub shape: String,
    /// The piece's box (a circle's bounding box), m.
    pub x_min: f64,
    /// The piece's box, m.
    pub y_min: f64,
    /// The piece's box, m.
    pub x_max: f64,
    /// The piece's box, m.
    pub y_max: f64,
}

/// The most rows `truth.csv` may hold (a row of cells a piece: a world at
/// the most cells has fewer rows than cells).
pub const MAX_TRUTH_ROWS: usize = 1 << 20;

/// `truth.csv`'s rows of run `r` (none without physics).
pub fn truth_rows(world: &World, r: &RunReport) -> Vec<TruthRow> {
    use crate::world::TruthGeometry;
    if r.contacts.is_none() {
        return Vec::new();
    }
    let changing = |i: usize| world.events.iter().any(|e| e.obstacle == i);
    let fixed = world
        .obstacles
        .iter()
        .enumerate()
        .filter(|&(i, o)| o.present && !changing(i));
    let row = |i: usize, shape: &str, lo: (f64, f64), hi: (f64, f64)| TruthRow {
        obstacle: i,
        id: world.obstacle_name(i),
        shape: shape.into(),
        x_min: round_m(lo.0),
        y_min: round_m(lo.1),
        x_max: round_m(hi.0),
        y_max: round_m(hi.1),
    };
    let mut out = Vec::new();
    match r.query.physics.truth {
        TruthGeometry::Cells { resolution } => {
            let params = crate::world::GridParams {
                resolution,
                inflation: 0.0,
                ..crate::world::GridParams::default()
            };
            let Ok(grid) = OccupancyGrid::from_shapes(&world.bounds, std::iter::empty(), &params)
            else {
                return out;
            };
            for (i, o) in fixed {
                let mut cells = grid.shape_cells(&o.shape);
                cells.sort_by_key(|c| (c.iy, c.ix));
                let mut k = 0;
                while k < cells.len() && out.len() < MAX_TRUTH_ROWS {
                    let first = cells[k];
                    let mut last = first;
                    while k + 1 < cells.len()
                        && cells[k + 1].iy == first.iy
                        && cells[k + 1].ix == last.ix + 1
                    {
                        k += 1;
                        last = cells[k];
                    }
                    k += 1;
                    let (a, b) = (grid.center_of(first), grid.center_of(last));
                    let h = resolution / 2.0;
                    out.push(row(i, "cells", (a.x - h, a.y - h), (b.x + h, b.y + h)));
                }
            }
        }
        TruthGeometry::Shapes { post_radius } => {
            for (i, o) in fixed {
                out.push(match o.shape {
                    Shape::Rect { min, max } => row(i, "rect", (min.x, min.y), (max.x, max.y)),
                    Shape::Circle { center: c, radius } => row(
                        i,
                        "circle",
                        (c.x - radius, c.y - radius),
                        (c.x + radius, c.y + radius),
                    ),
                    Shape::Point { at } => row(
                        i,
                        "circle",
                        (at.x - post_radius, at.y - post_radius),
                        (at.x + post_radius, at.y + post_radius),
                    ),
                });
            }
        }
    }
    out
}

/// `collisions.csv`: the physics body's collision episodes (see
/// [`crate::sim::Episode`]).
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct CollisionRow {
    /// When contact began, s.
    pub start: f64,
    /// When the episode's last contact ended, s (the run's end if it never
    /// did).
    pub end: f64,
    /// The robot's centre when it began, m.
    pub x: f64,
    /// The robot's centre when it began, m.
    pub y: f64,
    /// What it touched: the obstacle's `id`, `#INDEX` for an obstacle
    /// without one, or `#wall` for the world's bounds.
    pub obstacle: String,
    /// Where the robot's disk first touched it, m.
    pub contact_x: f64,
    /// Where the robot's disk first touched it, m.
    pub contact_y: f64,
    /// Deepest penetration in the episode, m.
    pub max_penetration: f64,
    /// Largest normal impulse of one physics step, N s.
    pub max_impulse: f64,
    /// Approach speed along the contact normal at impact, m/s.
    pub impact_speed: f64,
}

/// The name of what an episode touched.
pub fn touched_name(world: &World, with: Touched) -> String {
    match with {
        Touched::Wall => crate::world::WALL_NAME.to_string(),
        Touched::Obstacle(i) => world.obstacle_name(i),
    }
}

/// The collision rows of a run (none without physics).
pub fn collision_rows(world: &World, r: &RunReport) -> Vec<CollisionRow> {
    r.contacts.as_ref().map_or_else(Vec::new, |c| {
        c.episodes
            .iter()
            .map(|e| CollisionRow {
                start: round_m(e.start),
                end: round_m(e.end),
                x: round_m(e.at.x),
                y: round_m(e.at.y),
                obstacle: touched_name(world, e.with),
                contact_x: round_m(e.point.x),
                contact_y: round_m(e.point.y),
                max_penetration: round_m(e.max_penetration),
                max_impulse: round_m(e.max_impulse),
                impact_speed: round_m(e.impact_speed),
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
                id: world.obstacle_name(i),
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
    /// Linear acceleration limit, m/s².
    pub max_accel: f64,
    /// Angular acceleration limit, rad/s².
    pub max_alpha: f64,
    /// Occupied cells.
    pub occupied: Vec<(u32, u32)>,
    /// Inflated cells.
    pub inflated: Vec<(u32, u32)>,
    /// The part of the map the figure shows (the whole map unless cropped
    /// to the route by [`MapData::route_view`]).
    pub view: View,
}

/// The window of a map a figure shows, m: whole cells of the map's grid,
/// within its bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// West edge, m.
    pub x_min: f64,
    /// East edge, m.
    pub x_max: f64,
    /// South edge, m.
    pub y_min: f64,
    /// North edge, m.
    pub y_max: f64,
}

impl View {
    /// Whether `(x, y)` (m) lies in the window, edges included.
    pub fn contains(&self, (x, y): (f64, f64)) -> bool {
        let slack = 1e-9 * (self.x_max - self.x_min).max(self.y_max - self.y_min);
        x >= self.x_min - slack
            && x <= self.x_max + slack
            && y >= self.y_min - slack
            && y <= self.y_max + slack
    }

    /// The smallest window holding both.
    #[must_use]
    pub fn union(self, o: View) -> View {
        View {
            x_min: self.x_min.min(o.x_min),
            x_max: self.x_max.max(o.x_max),
            y_min: self.y_min.min(o.y_min),
            y_max: self.y_max.max(o.y_max),
        }
    }
}

/// Cells of margin a cropped map keeps around the route on every side.
pub const VIEW_MARGIN_CELLS: u32 = 5;

/// The fewest cells a cropped map's side spans (as the map allows).
pub const VIEW_MIN_CELLS: u32 = 12;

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
            max_accel: m.max_accel,
            max_alpha: m.max_alpha,
            occupied: pick("occupied"),
            inflated: pick("inflated"),
            view: View {
                x_min: m.x_min,
                x_max: m.x_max,
                y_min: m.y_min,
                y_max: m.y_max,
            },
        }
    }

    /// The centre of cell `(ix, iy)`, m.
    pub fn center(&self, (ix, iy): (u32, u32)) -> (f64, f64) {
        (
            self.x_min + (f64::from(ix) + 0.5) * self.resolution,
            self.y_min + (f64::from(iy) + 0.5) * self.resolution,
        )
    }

    /// The map cropped to `points` (m: the start, the goal, the path, the
    /// trajectories, the cells drawn): the cells they lie in,
    /// [`VIEW_MARGIN_CELLS`] more on every side, each side at least
    /// [`VIEW_MIN_CELLS`] cells and half the other side, all within the
    /// map; the whole map without points. Every point inside the map stays
    /// in view.
    pub fn route_view(&self, points: impl IntoIterator<Item = (f64, f64)>) -> View {
        let res = self.resolution;
        let col = |x: f64| {
            ((x - self.x_min) / res)
                .floor()
                .clamp(0.0, f64::from(self.width - 1))
        };
        let row = |y: f64| {
            ((y - self.y_min) / res)
                .floor()
                .clamp(0.0, f64::from(self.height - 1))
        };
        let mut cells: Option<[f64; 4]> = None;
        for (x, y) in points {
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            let (c, r) = (col(x), row(y));
            let e = cells.get_or_insert([c, c, r, r]);
            *e = [e[0].min(c), e[1].max(c), e[2].min(r), e[3].max(r)];
        }
        let Some([c0, c1, r0, r1]) = cells else {
            return self.view;
        };
        let m = f64::from(VIEW_MARGIN_CELLS);
        let (w, h) = (c1 - c0 + 1.0 + 2.0 * m, r1 - r0 + 1.0 + 2.0 * m);
        let min = f64::from(VIEW_MIN_CELLS);
        let (w2, h2) = (w.max(min).max(h / 2.0), h.max(min).max(w / 2.0));
        // Grown about the route's middle, then shifted inside the map.
        let span = |lo: f64, hi: f64, want: f64, n: u32| {
            let n = f64::from(n);
            let want = want.min(n);
            let start = ((lo + hi + 1.0 - want) / 2.0).floor().clamp(0.0, n - want);
            (start, start + want)
        };
        let (a, b) = span(c0, c1, w2.ceil(), self.width);
        let (c, d) = span(r0, r1, h2.ceil(), self.height);
        View {
            x_min: self.x_min + a * res,
            x_max: (self.x_min + b * res).min(self.x_max),
            y_min: self.y_min + c * res,
            y_max: (self.y_min + d * res).min(self.y_max),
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
    /// Expanded cells (none for the course's online A*, whose expanded
    /// cells are the cells it visited).
    pub expanded: Vec<(u32, u32)>,
    /// The cells the walk sensed and did not visit (online and
    /// replanning planners): see [`sensed_cells`].
    pub sensed: Vec<(u32, u32)>,
    /// Their legend label.
    pub sensed_label: String,
    /// The cells an online or replanning planner's walk visited (none
    /// offline).
    pub visited: Vec<(u32, u32)>,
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
    /// The figure's data, the map cropped to the route (start, goal, path,
    /// expanded and sensed cells, replans).
    pub fn figure(&self) -> PlanFigure {
        let s = &self.summary;
        let mut map = MapData::new(&self.map, &self.cells);
        let online = matches!(s.planner.as_str(), "online" | "online-revisit");
        let walk: Vec<(u32, u32)> = self.path.iter().map(|p| (p.ix, p.iy)).collect();
        let (sensed, sensed_label) = match s.sensor_range_m {
            Some(range) if s.planner != "offline" => {
                // Every cell of the walk senses, but the goal it ends on.
                let from = if s.outcome == "reached" {
                    &walk[..walk.len().saturating_sub(1)]
                } else {
                    &walk[..]
                };
                // The planners' bound on the range (64 cells).
                let cells = (range / map.resolution).min(64.0);
                let label = if online {
                    "sensed (8 neighbours a step)".to_string()
                } else {
                    format!("sensed (in sight, {range} m)")
                };
                let mut sensed = sensed_cells(&map, from, cells);
                // The goal the walk ends on is visited, not only sensed.
                let visited: std::collections::HashSet<&(u32, u32)> = walk.iter().collect();
                sensed.retain(|c| !visited.contains(c));
                (sensed, label)
            }
            _ => (Vec::new(), String::new()),
        };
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
            visited: if s.planner == "offline" {
                Vec::new()
            } else {
                walk
            },
            path,
            path_label: if s.planner == "offline" {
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
    /// As [`plot::plan_svg`].
    pub fn svgs(&self) -> Result<Vec<(&'static str, String)>> {
        Ok(vec![("plan.svg", plot::plan_svg(&self.figure())?)])
    }
}

/// The cells a robot sensed from each cell of `from` with a range of
/// `range_cells` cell sides, as the planners sense them
/// ([`crate::plan::visible_cells`]: in range and in sight past the
/// occupied cells of the map), less the cells of `from`: each once, in
/// row-major order. With a range of one cell, the 8 neighbours of each
/// cell the course's online A* left. Empty when the map is too large to
/// rebuild as a grid, or the walk and range would test more than
/// [`MAX_SENSED_TESTS`] cells.
pub fn sensed_cells(map: &MapData, from: &[(u32, u32)], range_cells: f64) -> Vec<(u32, u32)> {
    use crate::grid::{Cell, CellState};
    let side = 2.0 * range_cells.max(0.0).ceil() + 1.0;
    if from.len() as f64 * side * side > MAX_SENSED_TESTS as f64 {
        return Vec::new();
    }
    let origin = crate::geometry::Point2::new(map.x_min, map.y_min);
    let cells = u64::from(map.width) * u64::from(map.height);
    let Ok(mut grid) = OccupancyGrid::new(origin, map.resolution, map.width, map.height, cells)
    else {
        return Vec::new();
    };
    for &(ix, iy) in &map.occupied {
        grid.set(Cell::new(ix, iy), CellState::Occupied);
    }
    let mut seen = std::collections::BTreeSet::new();
    for &(ix, iy) in from {
        let at = Cell::new(ix, iy);
        if !grid.contains(at) {
            continue;
        }
        for c in crate::plan::visible_cells(&grid, at, range_cells) {
            seen.insert((c.iy, c.ix));
        }
    }
    for &(ix, iy) in from {
        seen.remove(&(iy, ix));
    }
    seen.into_iter().map(|(iy, ix)| (ix, iy)).collect()
}

/// The most cells [`sensed_cells`] tests (walk cells times the sensor's
/// window): past it a figure draws no sensed cells rather than take long.
pub const MAX_SENSED_TESTS: u64 = 20_000_000;

/// Headings unwrapped (rad): each sample moved by whole turns to within
/// π of the one before, so a heading that crosses ±π draws no jump.
pub fn unwrap_angles(theta: &[f64]) -> Vec<f64> {
    let tau = std::f64::consts::TAU;
    let mut out: Vec<f64> = Vec::with_capacity(theta.len());
    for &t in theta {
        let v = match out.last() {
            Some(&last) if t.is_finite() && last.is_finite() => {
                last + (t - last + std::f64::consts::PI).rem_euclid(tau) - std::f64::consts::PI
            }
            _ => t,
        };
        out.push(v);
    }
    out
}

/// The rate of change of `(t, value)` samples: each value less the one
/// before over the time between, at the later time (a sample with no time
/// since the one before is skipped).
pub fn rates(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    points
        .windows(2)
        .filter(|w| w[1].0 > w[0].0)
        .map(|w| (w[1].0, (w[1].1 - w[0].1) / (w[1].0 - w[0].0)))
        .collect()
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
    /// Heading, rad, unwrapped ([`unwrap_angles`]).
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
    /// The physical world's fixed obstacles.
    pub truth: Vec<TruthRow>,
    /// The truth's setting, as in the summary (`cells:0.1`, ...).
    pub truth_label: String,
    /// The robot's disk: its radius, m, and where it is drawn (the start,
    /// each collision, the end).
    pub disks: (f64, Vec<(f64, f64)>),
    /// Start point, m.
    pub start: (f64, f64),
    /// Goal point, m.
    pub goal: (f64, f64),
    /// The truth's time series.
    pub series: Vec<SeriesPoint>,
    /// The kinematic reference's heading, unwrapped (rad), against time
    /// (s) (model `both`).
    pub ref_theta: Vec<(f64, f64)>,
    /// Accelerations as executed, from the trajectory's speeds
    /// ([`rates`]): the truth's linear (m/s²) and angular (rad/s²), then
    /// the reference's, against time (s).
    pub accel: Accelerations,
}

/// A run's executed accelerations against time, `(t, value)`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Accelerations {
    /// The truth's dv/dt, m/s².
    pub linear: Vec<(f64, f64)>,
    /// The truth's dω/dt, rad/s².
    pub angular: Vec<(f64, f64)>,
    /// The reference's dv/dt, m/s².
    pub ref_linear: Vec<(f64, f64)>,
    /// The reference's dω/dt, rad/s².
    pub ref_angular: Vec<(f64, f64)>,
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
        // On the truth's branch: the two loops may turn opposite ways from a
        // start heading pi from the target; whole turns apart they would
        // read as a bug. The whole curve moves by the whole turns that bring
        // it closest to the truth's on average.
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
                for v in &mut ref_theta {
                    *v += turns;
                }
            }
        }
        let of = |f: fn(&TrajectoryRow) -> f64| -> Vec<(f64, f64)> {
            truth.iter().map(|r| (r.t, f(r))).collect()
        };
        let accel = Accelerations {
            linear: rates(&of(|r| r.v)),
            angular: rates(&of(|r| r.omega)),
            ref_linear: rates(&refs.iter().map(|r| (r.0, r.2)).collect::<Vec<_>>()),
            ref_angular: rates(&refs.iter().map(|r| (r.0, r.3)).collect::<Vec<_>>()),
        };
        RunFigure {
            title: format!(
                "{} · {} on {} ({} m) · {}, {} · {} · seed {}",
                s.world, s.case, s.grid, s.resolution, s.planner, s.mode, s.model, s.seed
            ),
            map,
            body,
            body_label: if s.model == "kinematic" {
                "kinematic model".into()
            } else {
                "physics body".into()
            },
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
            series: truth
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
                .collect(),
            ref_theta: refs.iter().map(|r| r.0).zip(ref_theta).collect(),
            accel,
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
    /// Whether each heuristic is admissible under the cost model.
    pub admissible: Vec<bool>,
    /// Each case's optimal cost (Dijkstra's; `None`: no path).
    pub optimal: Vec<Option<f64>>,
    /// The cost model's name.
    pub cost_model: String,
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
    let mut admissible = vec![true; heuristics.len()];
    let mut optimal = vec![None; cases.len()];
    for (r, &(c, h)) in rows.iter().zip(&at) {
        costs[c][h] = r.cost;
        expanded[c][h] = Some(r.expanded as f64);
        admissible[h] &= r.admissible;
        optimal[c] = optimal[c].or(r.optimal_cost);
    }
    let world = rows.first().map_or("", |r| r.world.as_str());
    let model = rows.first().map_or("", |r| r.cost_model.as_str());
    HeuristicsFigure {
        title: format!(
            "{world} · heuristics under the {model} cost model: cost against the optimum and cells expanded"
        ),
        cases,
        heuristics,
        costs,
        expanded,
        admissible,
        optimal,
        cost_model: model.to_string(),
    }
}

/// The figures of one folder written by `plan --svg`, `run --svg`,
/// `heuristics --svg` or the main job, redrawn from its CSV files: the
/// file names and SVG texts. A folder with `summary.csv` and `map.csv` is
/// a run's when the summary has a `mode` column, else a plan's; a folder
/// with `heuristics.csv` holds the heuristic comparison (with
/// `heuristic-paths.csv` and each grid's `heuristic-map-GRID.csv` and
/// `heuristic-grid-GRID.csv`, also its paths figure); a folder with
/// `aggregate.csv` is a sweep's, its `figure-N.svg` drawn again. Nothing read is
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
        if let Some(files) = read_heuristic_paths::read_heuristic_paths(dir)? {
            out.push((
                dir.join("heuristic-paths.svg"),
                plot::heuristic_paths_svg(&heuristic_paths_figure(&rows, &files))?,
            ));
        }
    }
    // A sweep's folder: its figure-N.svg from aggregate.csv.
    let agg = dir.join("aggregate.csv");
    if present(&agg) {
        let rows = read_aggregate(&agg)?;
        for f in super::sweep_page::sweep_figures(&rows)? {
            out.push((dir.join(&f.href), f.svg));
        }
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
        collisions: collision_rows(world, r),
        truth: truth_rows(world, r),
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
            out.add_csv(dir.join("truth.csv"), &self.truth)?;
        }
        for (name, svg) in self.svgs()? {
            out.add(dir.join(name), svg.into_bytes());
        }
        Ok(())
    }
}

/// One line of a sweep figure: a value against the planning resolution,
/// with its band (drawn as a bar at each point).
#[derive(Debug, Clone, PartialEq)]
pub struct BandSeries {
    /// What the line is within its panel (a planner, a mode, ...; empty:
    /// the panel's only line).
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

/// One panel of a sweep figure (small multiples): a case, a planner or a
/// group of the sweep's other axes.
#[derive(Debug, Clone, PartialEq)]
pub struct BandPanel {
    /// What the panel is (its title).
    pub label: String,
    /// Its lines; a label keeps its colour across the panels.
    pub series: Vec<BandSeries>,
}

/// A figure of values against resolution: a panel per case (or planner, or
/// group), each on the same axes, a line a series with its band as bars.
#[derive(Debug, Clone, PartialEq)]
pub struct BandFigure {
    /// Title.
    pub title: String,
    /// The value's name and unit.
    pub y_label: String,
    /// What a point's bar spans (`p10 to p90`, `95 % interval`).
    pub band_label: String,
    /// The swept resolutions, m: the log axis has a labelled tick at each.
    pub resolutions: Vec<f64>,
    /// The y axis's range when fixed (a rate: 0 to 1), else from the data.
    pub y_range: Option<(f64, f64)>,
    /// The panels, in order.
    pub panels: Vec<BandPanel>,
}

/// The outcomes a run can end with, as a sweep's outcome figure names and
/// stacks them (bottom first).
pub const OUTCOME_NAMES: [&str; 5] = ["reached", "collided", "stuck", "timeout", "no path"];

/// A group's runs by outcome at one resolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutcomePoint {
    /// Planning resolution, m.
    pub resolution: f64,
    /// Runs by outcome, in [`OUTCOME_NAMES`] order.
    pub counts: [usize; 5],
}

/// One bar series of an outcome panel: a group's bars, a resolution each.
#[derive(Debug, Clone, PartialEq)]
pub struct OutcomeSeries {
    /// What the bars are within their panel (empty: the only series).
    pub label: String,
    /// Per resolution.
    pub points: Vec<OutcomePoint>,
}

/// One panel of an outcome figure.
#[derive(Debug, Clone, PartialEq)]
pub struct OutcomePanel {
    /// What the panel is (its title).
    pub label: String,
    /// Its series, side by side at each resolution.
    pub series: Vec<OutcomeSeries>,
}

/// Runs by outcome against resolution as stacked bars: a panel per case
/// (or planner, or group).
#[derive(Debug, Clone, PartialEq)]
pub struct OutcomeFigure {
    /// Title.
    pub title: String,
    /// The swept resolutions, m: the log axis has a labelled tick at each.
    pub resolutions: Vec<f64>,
    /// The panels, in order.
    pub panels: Vec<OutcomePanel>,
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
