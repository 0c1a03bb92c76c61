//! What the figures show, built from the CSV rows a command writes, and the
//! same again read back from a folder of those files (`gridnav plot DIR`).
//! Building both ways from the rows is what makes a redraw byte-identical:
//! the CSV holds the shortest text that reads back as the same `f64`.

use crate::output::rows::{GridCellRow, HeuristicRow, MapRow, ObstacleRow, TruthRow};
use std::collections::HashMap;

mod heuristic_paths;

pub use self::heuristic_paths::{
    HeuristicGrid, HeuristicPathFiles, HeuristicPathRow, HeuristicPathsFigure, MAX_PATH_PANELS,
    PathCase, PathPanel, heuristic_path_files, heuristic_paths_figure,
};

/// A map with its occupied and inflated cells.
#[derive(Debug, Clone, PartialEq)]
pub struct MapData {
    /// The map's `map.csv` row: bounds, cell side, size, the robot's
    /// limits.
    pub row: MapRow,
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
    /// A map's figure data from its `map.csv` row and `grid.csv` cells.
    pub fn new(m: &MapRow, cells: &[GridCellRow]) -> Self {
        let pick = |s: &str| {
            cells
                .iter()
                .filter(|c| c.state == s)
                .map(|c| (c.ix, c.iy))
                .collect()
        };
        MapData {
            row: m.clone(),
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
            self.row.x_min + (f64::from(ix) + 0.5) * self.row.resolution,
            self.row.y_min + (f64::from(iy) + 0.5) * self.row.resolution,
        )
    }

    /// The map cropped to `points` (m: the start, the goal, the path, the
    /// trajectories, the cells drawn): the cells they lie in,
    /// [`VIEW_MARGIN_CELLS`] more on every side, each side at least
    /// [`VIEW_MIN_CELLS`] cells and half the other side, all within the
    /// map; the whole map without points. Every point inside the map stays
    /// in view.
    pub fn route_view(&self, points: impl IntoIterator<Item = (f64, f64)>) -> View {
        let res = self.row.resolution;
        let col = |x: f64| {
            ((x - self.row.x_min) / res)
                .floor()
                .clamp(0.0, f64::from(self.row.width - 1))
        };
        let row = |y: f64| {
            ((y - self.row.y_min) / res)
                .floor()
                .clamp(0.0, f64::from(self.row.height - 1))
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
        let (a, b) = span(c0, c1, w2.ceil(), self.row.width);
        let (c, d) = span(r0, r1, h2.ceil(), self.row.height);
        View {
            x_min: self.row.x_min + a * res,
            x_max: (self.row.x_min + b * res).min(self.row.x_max),
            y_min: self.row.y_min + c * res,
            y_max: (self.row.y_min + d * res).min(self.row.y_max),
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
    let origin = crate::geometry::Point2::new(map.row.x_min, map.row.y_min);
    let cells = u64::from(map.row.width) * u64::from(map.row.height);
    let Ok(mut grid) = crate::grid::OccupancyGrid::new(
        origin,
        map.row.resolution,
        map.row.width,
        map.row.height,
        cells,
    ) else {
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
