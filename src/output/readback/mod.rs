//! Figures redrawn from a folder's CSV files (`gridnav plot DIR`), every
//! row read checked (file, line, column); and a route to drive read from
//! a CSV file ([`read_route`]), checked the same way.

use crate::error::{Error, Result};
use crate::output::draw;
use crate::output::write::Outputs;
use std::path::{Path, PathBuf};

mod read_aggregate;
mod read_heuristic_paths;
mod read_map;
mod read_plan;
mod read_route;
mod read_run;
mod table;

pub use self::read_aggregate::{MAX_AGGREGATE_ROWS, read_aggregate};
pub use self::read_heuristic_paths::MAX_PATH_MAP_CELLS;
pub use self::read_plan::MAX_HEURISTIC_BARS;
pub use self::read_route::{MAX_ROUTE_FILE_BYTES, read_route};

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
            draw::heuristics_svg(&crate::output::figures::heuristics_figure(&rows))?,
        ));
        if let Some(files) = read_heuristic_paths::read_heuristic_paths(dir)? {
            out.push((
                dir.join("heuristic-paths.svg"),
                draw::heuristic_paths_svg(&crate::output::figures::heuristic_paths_figure(
                    &rows, &files,
                ))?,
            ));
        }
    }
    // A sweep's folder: its figure-N.svg from aggregate.csv.
    let agg = dir.join("aggregate.csv");
    if present(&agg) {
        let rows = read_aggregate(&agg)?;
        for f in crate::output::bundles::sweep_figures(&rows)? {
            out.push((dir.join(&f.href), f.svg));
        }
    }
    Ok(out)
}

/// The figures of `dir` and every folder below it, redrawn from their CSV
/// files (`gridnav plot`). Symbolic links to folders below `dir` are
/// skipped, not followed (a link to a parent would loop); `dir` itself may
/// be one.
///
/// # Errors
/// [`Error::Io`] for a folder that cannot be read; [`Error::Argument`] when
/// there is no figure data at all; the figures' own errors (every row read
/// is checked, see [`redraw_dir`]).
pub fn redraw_folder(dir: &Path) -> Result<Outputs> {
    let mut dirs = vec![dir.to_path_buf()];
    let mut i = 0;
    while i < dirs.len() {
        let io = |source| Error::Io {
            path: dirs[i].clone(),
            source,
        };
        let mut subs = Vec::new();
        for entry in std::fs::read_dir(&dirs[i]).map_err(io)? {
            let entry = entry.map_err(io)?;
            // The entry's own type: a symbolic link is not a folder here.
            if entry.file_type().map_err(io)?.is_dir() {
                subs.push(entry.path());
            }
        }
        subs.sort();
        dirs.extend(subs);
        i += 1;
    }
    let mut out = Outputs::new();
    for d in &dirs {
        for (path, svg) in redraw_dir(d)? {
            out.add(path, svg.into_bytes());
        }
    }
    if out.paths().count() == 0 {
        return Err(Error::argument(
            "folder",
            dir.display(),
            "a folder with figure data: summary.csv with map.csv (from plan --svg, run --svg or the main job), heuristics.csv, or a sweep's aggregate.csv",
        ));
    }
    Ok(out)
}
