//! Reading the heuristic comparison's path files back
//! (`heuristic-paths.csv` and, for each grid GRID it names,
//! `heuristic-map-GRID.csv` and `heuristic-grid-GRID.csv`), every field
//! checked: grid names of the letters a world's names may have (they name
//! files); each grid's map as `map.csv` is, with at most
//! [`MAX_PATH_MAP_CELLS`] cells, and its cells as `grid.csv`'s; path cells
//! on their grid's map, each path's steps 0, 1, 2, ... in one run of rows.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use super::read_map::{Map, read_map};
use super::read_plan::read_grid;
use super::table::{Record, Table, shown};
use crate::error::{Error, Result};
use crate::output::figures::{HeuristicGrid, HeuristicPathFiles, HeuristicPathRow};
use crate::plan::Heuristic;

/// The most cells a grid of the paths figure may have (it draws a panel
/// per case and heuristic on it).
pub const MAX_PATH_MAP_CELLS: u64 = 1 << 24;

/// Reads the path files in `dir`, or `None` when `heuristic-paths.csv` is
/// not there.
///
/// # Errors
/// As [`Table::open`] for any of the files (each grid's two must be
/// there with the paths); [`Error::Field`] for a field out of its domain,
/// a grid name that could not be a preset's, a path's steps out of order
/// or a path listed in two runs of rows; [`Error::Line`] for a grid larger
/// than [`MAX_PATH_MAP_CELLS`]; as `map.csv`'s and `grid.csv`'s readers.
pub fn read_heuristic_paths(dir: &Path) -> Result<Option<HeuristicPathFiles>> {
    let path = dir.join("heuristic-paths.csv");
    if std::fs::symlink_metadata(&path).is_err() {
        return Ok(None);
    }
    // The grids first (their maps check the cells), in order.
    let mut names: Vec<String> = Vec::new();
    Table::open::<HeuristicPathRow>(&path)?.rows(|r| {
        let grid = grid_name(r)?;
        if !names.contains(&grid) {
            names.push(grid);
        }
        Ok(())
    })?;
    let mut maps: HashMap<String, Map> = HashMap::new();
    let mut grids = Vec::new();
    for name in names {
        let file = dir.join(HeuristicGrid::map_file(&name));
        let map = read_map(&file)?;
        let cells = u64::from(map.row.width) * u64::from(map.row.height);
        if cells > MAX_PATH_MAP_CELLS {
            return Err(Error::Line {
                file: file.display().to_string(),
                line: 2,
                message: format!(
                    "a grid of {cells} cells, more than the {MAX_PATH_MAP_CELLS} the paths figure draws"
                ),
            });
        }
        grids.push(HeuristicGrid {
            name: name.clone(),
            map: map.row.clone(),
            cells: read_grid(&dir.join(HeuristicGrid::cells_file(&name)), &map)?,
        });
        maps.insert(name, map);
    }
    Ok(Some(HeuristicPathFiles {
        paths: read_paths(&path, &maps)?,
        grids,
    }))
}

/// The `grid` column: a name a world's grid preset may have (1 to 64
/// letters, digits, '-', '_' or '.', starting with a letter or digit),
/// so that the files named after it stay in the folder.
fn grid_name(r: &Record<'_>) -> Result<String> {
    let grid = r.text("grid")?;
    let ok = grid.len() <= 64
        && grid
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphanumeric())
        && grid
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
    if ok {
        Ok(grid)
    } else {
        Err(r.bad(
            "grid",
            "a grid preset's name: 1 to 64 letters, digits, '-', '_' or '.', starting with a letter or digit",
        ))
    }
}

/// Reads `heuristic-paths.csv`: paths on the grids in `maps`.
fn read_paths(path: &Path, maps: &HashMap<String, Map>) -> Result<Vec<HeuristicPathRow>> {
    let mut done = HashSet::new();
    let mut current: Option<(String, String, String)> = None;
    let mut next_step = 0usize;
    Table::open::<HeuristicPathRow>(path)?.rows(|r| {
        let grid = grid_name(r)?;
        let m = maps
            .get(&grid)
            .ok_or_else(|| r.bad("grid", "a grid named when the file was first read"))?;
        let case = r.text("case")?;
        let heuristic = r.parsed("heuristic", str::parse::<Heuristic>)?;
        let key = (case.clone(), grid.clone(), heuristic.clone());
        if current.as_ref() != Some(&key) {
            if !done.insert(key.clone()) {
                return Err(r.bad(
                    "heuristic",
                    format!(
                        "a path not listed before (case {}, grid {}, heuristic {} is)",
                        shown(&case),
                        shown(&grid),
                        shown(&heuristic)
                    ),
                ));
            }
            current = Some(key);
            next_step = 0;
        }
        let step: usize = r.whole("step")?;
        if step != next_step {
            return Err(r.bad(
                "step",
                format!("{next_step}: the path's steps in order from 0"),
            ));
        }
        next_step += 1;
        let (ix, iy) = m.cell(r, "ix", "iy")?;
        let (x, y) = m.on_grid(r, "x", "y")?;
        Ok(HeuristicPathRow {
            case,
            grid,
            heuristic,
            step,
            ix,
            iy,
            x,
            y,
        })
    })
}
