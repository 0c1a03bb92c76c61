//! The map, obstacle, truth and collision rows of a plan's or run's files.

use crate::grid::{Cell, OccupancyGrid};
use crate::output::write::round_m;
use crate::sim::Touched;
use crate::study::RunReport;
use crate::world::{Scene, Shape, World};
use serde::{Deserialize, Serialize};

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

/// The runs along rows of `cells` (sorted by row, then column): the first
/// and the last cell of each; at most `most`.
fn row_runs(cells: &[Cell], most: usize) -> Vec<(Cell, Cell)> {
    let mut runs = Vec::new();
    let mut k = 0;
    while k < cells.len() && runs.len() < most {
        let first = cells[k];
        let mut last = first;
        while k + 1 < cells.len() && cells[k + 1].iy == first.iy && cells[k + 1].ix == last.ix + 1 {
            k += 1;
            last = cells[k];
        }
        k += 1;
        runs.push((first, last));
    }
    runs
}

/// A shape as the truth's shapes draw it: "rect" or "circle" (a point as
/// a post of `post_radius` m), with its box's corners, m.
fn shape_box(shape: &Shape, post_radius: f64) -> (&'static str, (f64, f64), (f64, f64)) {
    match *shape {
        Shape::Rect { min, max } => ("rect", (min.x, min.y), (max.x, max.y)),
        Shape::Circle { center: c, radius } => (
            "circle",
            (c.x - radius, c.y - radius),
            (c.x + radius, c.y + radius),
        ),
        Shape::Point { at } => (
            "circle",
            (at.x - post_radius, at.y - post_radius),
            (at.x + post_radius, at.y + post_radius),
        ),
    }
}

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
                for (first, last) in row_runs(&cells, MAX_TRUTH_ROWS - out.len()) {
                    let (a, b) = (grid.center_of(first), grid.center_of(last));
                    let h = resolution / 2.0;
                    out.push(row(i, "cells", (a.x - h, a.y - h), (b.x + h, b.y + h)));
                }
            }
        }
        TruthGeometry::Shapes { post_radius } => {
            for (i, o) in fixed {
                let (shape, lo, hi) = shape_box(&o.shape, post_radius);
                out.push(row(i, shape, lo, hi));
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
