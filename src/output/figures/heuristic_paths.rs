//! Each heuristic's path per case (the write-up's table of cases by
//! heuristics, question 2): the rows of `heuristic-paths.csv` (the path
//! cells) and, for each grid GRID they name, `heuristic-map-GRID.csv` and
//! `heuristic-grid-GRID.csv` (its map and its occupied and inflated cells,
//! as `map.csv` and `grid.csv`), written beside `heuristics.csv`; and the
//! small-multiples figure's data built from them with the comparison's
//! rows.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use super::{MapData, heuristics_figure};
use crate::output::rows::{GridCellRow, HeuristicRow};
use crate::output::rows::{MapRow, map_row};
use crate::output::write::round_m;
use crate::study::HeuristicComparison;
use crate::world::World;

/// The most panels (cases x heuristics) the paths figure draws; cases past
/// it are left out of the figure (the files keep them).
pub const MAX_PATH_PANELS: usize = 240;

/// `heuristic-paths.csv`: one row per cell of each heuristic's path, start
/// first.
#[derive(Debug, Clone, Serialize, Deserialize, Default, PartialEq)]
pub struct HeuristicPathRow {
    /// Case name.
    pub case: String,
    /// Grid preset name (its map is `heuristic-map-GRID.csv`).
    pub grid: String,
    /// Heuristic.
    pub heuristic: String,
    /// Moves from the start (0 the start cell).
    pub step: usize,
    /// Cell column.
    pub ix: u32,
    /// Cell row.
    pub iy: u32,
    /// Cell centre, m.
    pub x: f64,
    /// Cell centre, m.
    pub y: f64,
}

/// The grids a heuristic comparison planned on, each with its map and its
/// occupied and inflated cells (`heuristic-map-GRID.csv` and
/// `heuristic-grid-GRID.csv`, the schemas of `map.csv` and `grid.csv`).
#[derive(Debug, Clone, PartialEq)]
pub struct HeuristicGrid {
    /// Grid preset name.
    pub name: String,
    /// Its map.
    pub map: MapRow,
    /// Its occupied and inflated cells.
    pub cells: Vec<GridCellRow>,
}

impl HeuristicGrid {
    /// The file of its map.
    pub fn map_file(name: &str) -> String {
        format!("heuristic-map-{name}.csv")
    }

    /// The file of its cells.
    pub fn cells_file(name: &str) -> String {
        format!("heuristic-grid-{name}.csv")
    }
}

/// The path files' rows.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HeuristicPathFiles {
    /// `heuristic-paths.csv`.
    pub paths: Vec<HeuristicPathRow>,
    /// Each grid named in it, in order of first appearance.
    pub grids: Vec<HeuristicGrid>,
}

/// The path files of a heuristic comparison: every path found, and the
/// map and cells of each grid planned on (the first query's grid of each
/// name).
pub fn heuristic_path_files(world: &World, rows: &[HeuristicComparison]) -> HeuristicPathFiles {
    let mut files = HeuristicPathFiles::default();
    for h in rows {
        let r = &h.report;
        let grid = &r.query.grid;
        if !files.grids.iter().any(|g| &g.name == grid) {
            files.grids.push(HeuristicGrid {
                name: grid.clone(),
                map: map_row(world, &r.grid),
                cells: crate::output::rows::grid_rows(&r.grid),
            });
        }
        let Some(path) = &r.path else { continue };
        for (step, &c) in path.cells.iter().enumerate() {
            let p = r.grid.center_of(c);
            files.paths.push(HeuristicPathRow {
                case: r.query.case.clone(),
                grid: grid.clone(),
                heuristic: r.query.heuristic.to_string(),
                step,
                ix: c.ix,
                iy: c.iy,
                x: round_m(p.x),
                y: round_m(p.y),
            });
        }
    }
    files
}

/// One heuristic's path in one case.
#[derive(Debug, Clone, PartialEq)]
pub struct PathPanel {
    /// The path through cell centres, m (empty: no path).
    pub points: Vec<(f64, f64)>,
    /// Its cost (`None`: no path).
    pub cost: Option<f64>,
}

/// One case: its map cropped to all its heuristics' paths, and a panel
/// per heuristic.
#[derive(Debug, Clone, PartialEq)]
pub struct PathCase {
    /// `case@grid`.
    pub label: String,
    /// The grid's map, its view the paths' area.
    pub map: MapData,
    /// The optimal cost (Dijkstra's).
    pub optimal: Option<f64>,
    /// A panel per heuristic, in the figure's order.
    pub panels: Vec<PathPanel>,
}

/// The paths figure's data: cases (rows) by heuristics (columns).
#[derive(Debug, Clone, PartialEq)]
pub struct HeuristicPathsFigure {
    /// Title.
    pub title: String,
    /// Heuristics, in order.
    pub heuristics: Vec<String>,
    /// Whether each is admissible under the cost model.
    pub admissible: Vec<bool>,
    /// The cost model's name.
    pub cost_model: String,
    /// The cases, at most [`MAX_PATH_PANELS`] panels in all.
    pub cases: Vec<PathCase>,
}

/// The paths figure of `heuristics.csv`'s rows and the path files: a case
/// (`case@grid`) whose grid has no map row is left out.
pub fn heuristic_paths_figure(
    rows: &[HeuristicRow],
    files: &HeuristicPathFiles,
) -> HeuristicPathsFigure {
    let bars = heuristics_figure(rows);
    let mut paths: HashMap<(String, String), Vec<(f64, f64)>> = HashMap::new();
    for p in &files.paths {
        paths
            .entry((format!("{}@{}", p.case, p.grid), p.heuristic.clone()))
            .or_default()
            .push((p.x, p.y));
    }
    let nh = bars.heuristics.len().max(1);
    let mut cases = Vec::new();
    for (c, label) in bars.cases.iter().enumerate() {
        if (cases.len() + 1) * nh > MAX_PATH_PANELS {
            break;
        }
        let grid = label.rsplit_once('@').map_or("", |(_, g)| g);
        let Some(g) = files.grids.iter().find(|g| g.name == grid) else {
            continue;
        };
        let mut map = MapData::new(&g.map, &g.cells);
        let panels: Vec<PathPanel> = bars
            .heuristics
            .iter()
            .enumerate()
            .map(|(k, h)| PathPanel {
                points: paths
                    .get(&(label.clone(), h.clone()))
                    .cloned()
                    .unwrap_or_default(),
                cost: bars.costs[c][k],
            })
            .collect();
        map.view = map.route_view(panels.iter().flat_map(|p| p.points.iter().copied()));
        cases.push(PathCase {
            label: label.clone(),
            map,
            optimal: bars.optimal[c],
            panels,
        });
    }
    let world = rows.first().map_or("", |r| r.world.as_str());
    HeuristicPathsFigure {
        title: format!(
            "{world} · each heuristic's path under the {} cost model (outlined panel, dashed path: not admissible)",
            bars.cost_model
        ),
        heuristics: bars.heuristics,
        admissible: bars.admissible,
        cost_model: bars.cost_model,
        cases,
    }
}
