//! Reading `map.csv` back, checked first of a plan's or run's files: its
//! bounds finite and ordered, its resolution > 0, its width and height
//! those of the grid the bounds make at that resolution, and their
//! product within the grid's caps ([`HARD_MAX_CELLS`], with the planners'
//! 32-bit indices) before any figure allocates a cell of it. The checked
//! [`Map`] then checks the other files' cells and points against it.

use std::path::Path;

use super::table::{Record, Table, parse_plain, shown};
use crate::error::{Error, Result, derived};
use crate::grid::snap;
use crate::output::rows::MapRow;
use crate::world::HARD_MAX_CELLS;
use crate::world::{LIMIT_CAPS, NAME_RULE, WORLD_NAME_RULE, is_valid_name, is_valid_world_name};

/// The largest robot radius a map row may give, m (a world's longest side).
const MAX_ROBOT_RADIUS: f64 = 1e5;

/// A checked `map.csv`: its row, and the areas the other files' points
/// must lie in.
#[derive(Debug, Clone)]
pub struct Map {
    /// The row.
    pub row: MapRow,
    /// The grid's cells' cover, `[x0, x1, y0, y1]`, m (past the bounds'
    /// upper edges when they are not a whole number of cells).
    grid: [f64; 4],
    /// The bounds grown by their size on every side, m: where a run's
    /// points (the bodies, the targets, the obstacles) may be.
    near: [f64; 4],
}

impl Map {
    /// The cell of columns `ix` and `iy`, inside the map.
    ///
    /// # Errors
    /// [`Error::Field`] for a field that is not a column (row) of the map.
    pub fn cell(&self, r: &Record<'_>, ix: &str, iy: &str) -> Result<(u32, u32)> {
        let index = |column: &str, n: u32, what: &str, size: &str| {
            parse_plain::<u64>(r.raw(column))
                .filter(|&v| v < u64::from(n))
                .map(|v| v as u32)
                .ok_or_else(|| {
                    r.bad(
                        column,
                        format!(
                            "a {what} of the map, 0 to {} (map.csv's {size} is {n})",
                            n - 1
                        ),
                    )
                })
        };
        Ok((
            index(ix, self.row.width, "column", "width")?,
            index(iy, self.row.height, "row", "height")?,
        ))
    }

    /// The cell of `ix` and `iy`, or `None` when both are empty.
    ///
    /// # Errors
    /// As [`Map::cell`]; one of the two empty without the other.
    pub fn optional_cell(&self, r: &Record<'_>, ix: &str, iy: &str) -> Result<Option<(u32, u32)>> {
        both_or_neither(r, ix, iy)?;
        if r.is_empty(ix) {
            Ok(None)
        } else {
            self.cell(r, ix, iy).map(Some)
        }
    }

    /// The point of columns `x` and `y` on the map's grid (a cell centre,
    /// a start or goal).
    ///
    /// # Errors
    /// [`Error::Field`] for a coordinate that is not a finite number on
    /// the grid.
    pub fn on_grid(&self, r: &Record<'_>, x: &str, y: &str) -> Result<(f64, f64)> {
        within(r, x, y, self.grid, "on the map's grid")
    }

    /// The cell of columns `ix` and `iy` and its centre, columns `x` and
    /// `y`: the point must be the centre of the cell under map.csv's
    /// geometry (`x_min + (ix + 0.5) * resolution`, as written: rounded to
    /// 1e-9 m).
    ///
    /// # Errors
    /// As [`Map::cell`] and [`Map::on_grid`]; [`Error::Field`] for a point
    /// that is not the cell's centre.
    pub fn cell_centre(
        &self,
        r: &Record<'_>,
        [ix, iy, x, y]: [&str; 4],
    ) -> Result<((u32, u32), (f64, f64))> {
        let cell = self.cell(r, ix, iy)?;
        let point = self.on_grid(r, x, y)?;
        let res = self.row.resolution;
        for (column, v, index, lo, name) in [
            (x, point.0, cell.0, self.row.x_min, ix),
            (y, point.1, cell.1, self.row.y_min, iy),
        ] {
            let centre = lo + (f64::from(index) + 0.5) * res;
            if (v - centre).abs() > written_slack(centre, res) {
                return Err(r.bad(
                    column,
                    format!(
                        "{} m, the centre of the cell's {name} {index} under map.csv's geometry ({axis}_min + ({name} + 0.5) * resolution)",
                        shown_m(centre),
                        axis = &column[column.len() - 1..],
                    ),
                ));
            }
        }
        Ok((cell, point))
    }

    /// Refuses a point `(x, y)` read from columns `columns` (x then y)
    /// that is not inside `cell` (with the slack of written values).
    ///
    /// # Errors
    /// [`Error::Field`] naming the coordinate outside the cell.
    pub fn check_in_cell(
        &self,
        r: &Record<'_>,
        columns: [&str; 2],
        point: (f64, f64),
        cell: (u32, u32),
    ) -> Result<()> {
        let res = self.row.resolution;
        for (column, v, index, lo) in [
            (columns[0], point.0, cell.0, self.row.x_min),
            (columns[1], point.1, cell.1, self.row.y_min),
        ] {
            let from = lo + f64::from(index) * res;
            let to = from + res;
            let slack = written_slack(from.abs().max(to.abs()), res);
            if v < from - slack || v > to + slack {
                return Err(r.bad(
                    column,
                    format!(
                        "a coordinate in its cell's span, {} to {} m under map.csv's geometry",
                        shown_m(from),
                        shown_m(to)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The point of columns `x` and `y` near the map (within its bounds
    /// grown by their size on every side).
    ///
    /// # Errors
    /// [`Error::Field`] for a coordinate that is not a finite number near
    /// the map.
    pub fn near(&self, r: &Record<'_>, x: &str, y: &str) -> Result<(f64, f64)> {
        within(
            r,
            x,
            y,
            self.near,
            "near the map (its bounds grown by their size)",
        )
    }

    /// The point of `x` and `y` near the map, or `None` when both are empty.
    ///
    /// # Errors
    /// As [`Map::near`]; one of the two empty without the other.
    pub fn optional_near(&self, r: &Record<'_>, x: &str, y: &str) -> Result<Option<(f64, f64)>> {
        both_or_neither(r, x, y)?;
        if r.is_empty(x) {
            Ok(None)
        } else {
            self.near(r, x, y).map(Some)
        }
    }

    /// A distance between two points near the map, m: >= 0 and at most
    /// the diagonal of that area.
    ///
    /// # Errors
    /// [`Error::Field`] for anything else.
    pub fn distance(&self, r: &Record<'_>, column: &str) -> Result<f64> {
        let [x0, x1, y0, y1] = self.near;
        let most = (x1 - x0).hypot(y1 - y0);
        r.number_where(
            column,
            |v| (0.0..=most).contains(&v),
            &format!(
                "a distance >= 0 m and at most {} m (across the area near the map)",
                derived(most)
            ),
        )
    }
}

/// How far a written coordinate near `v` may be from its exact value: the
/// 1e-9 m the files round to, the rounding of `v` itself and a thousandth
/// of a cell.
fn written_slack(v: f64, resolution: f64) -> f64 {
    2e-9 + 1e-12 * v.abs() + resolution * 1e-3
}

/// A computed coordinate as a message shows it: rounded to the 1e-9 m
/// the files are written to (never `0.30000000000000004`).
pub fn shown_m(v: f64) -> String {
    crate::error::shown(if v.abs() < 1e6 {
        crate::output::write::round_m(v)
    } else {
        v
    })
}

/// Refuses one of columns `a` and `b` empty without the other.
fn both_or_neither(r: &Record<'_>, a: &str, b: &str) -> Result<()> {
    match (r.is_empty(a), r.is_empty(b)) {
        (true, false) => Err(r.bad(a, format!("a value, as `{b}` has one (both or neither)"))),
        (false, true) => Err(r.bad(b, format!("a value, as `{a}` has one (both or neither)"))),
        _ => Ok(()),
    }
}

/// The point of `x` and `y` inside `[x0, x1, y0, y1]` (`what` names it).
fn within(r: &Record<'_>, x: &str, y: &str, area: [f64; 4], what: &str) -> Result<(f64, f64)> {
    let [x0, x1, y0, y1] = area;
    let inside = |lo: f64, hi: f64| {
        let slack = 1e-9 * lo.abs().max(hi.abs()).max(1.0);
        move |v: f64| v >= lo - slack && v <= hi + slack
    };
    Ok((
        r.number_where(
            x,
            inside(x0, x1),
            &format!("an x {what}, {} to {} m", derived(x0), derived(x1)),
        )?,
        r.number_where(
            y,
            inside(y0, y1),
            &format!("a y {what}, {} to {} m", derived(y0), derived(y1)),
        )?,
    ))
}

/// Reads `map.csv`: one row, bounds finite and ordered, a resolution > 0,
/// the width and height those make (as the grid counts them), at most
/// [`HARD_MAX_CELLS`] cells, the robot's caps within the world file's.
///
/// # Errors
/// As [`Table::open`]; [`Error::Field`] for a field out of its domain,
/// [`Error::Line`] for a grid larger than gridnav builds.
pub fn read_map(path: &Path) -> Result<Map> {
    Table::open::<MapRow>(path)?.single(map)
}

fn map(r: &Record<'_>) -> Result<Map> {
    let world = r.text("world")?;
    if !is_valid_world_name(&world) {
        return Err(r.bad("world", WORLD_NAME_RULE));
    }
    let x_min = r.number("x_min")?;
    let y_min = r.number("y_min")?;
    let after = |lo: f64, name: &str| {
        format!("a finite number > {name} ({lo:?}) at a finite distance from it")
    };
    let x_max = r.number_where(
        "x_max",
        |v| v > x_min && (v - x_min).is_finite(),
        &after(x_min, "x_min"),
    )?;
    let y_max = r.number_where(
        "y_max",
        |v| v > y_min && (v - y_min).is_finite(),
        &after(y_min, "y_min"),
    )?;
    let resolution = r.number_where("resolution", |v| v > 0.0, "a cell side > 0 m")?;
    let width = cells_across(r, "width", ("x", "columns"), x_max - x_min, resolution)?;
    let height = cells_across(r, "height", ("y", "rows"), y_max - y_min, resolution)?;
    check_cells(r, width, height)?;
    let cap = |column: &str, most: f64, unit: &str| {
        r.number_where(
            column,
            |v| v > 0.0 && v <= most,
            &format!("a cap > 0 and <= {most} {unit}"),
        )
    };
    let row = MapRow {
        world,
        x_min,
        y_min,
        x_max,
        y_max,
        resolution,
        // Both at most u32::MAX: checked against the cap above.
        width: width as u32,
        height: height as u32,
        max_speed: cap("max_speed", LIMIT_CAPS.max_speed, "m/s")?,
        max_omega: cap("max_omega", LIMIT_CAPS.max_omega, "rad/s")?,
        max_accel: cap("max_accel", LIMIT_CAPS.max_accel, "m/s^2")?,
        max_alpha: cap("max_alpha", LIMIT_CAPS.max_alpha, "rad/s^2")?,
        robot_radius: r.number_where(
            "robot_radius",
            |v| v > 0.0 && v <= MAX_ROBOT_RADIUS,
            &format!("a radius > 0 and <= {MAX_ROBOT_RADIUS} m"),
        )?,
    };
    Ok(map_of(row))
}

/// Refuses a grid of `width` x `height` cells larger than gridnav builds
/// (with a one-cell border in 32-bit indices).
fn check_cells(r: &Record<'_>, width: u64, height: u64) -> Result<()> {
    let cells = u128::from(width) * u128::from(height);
    let padded = (u128::from(width) + 2) * (u128::from(height) + 2);
    if cells > u128::from(HARD_MAX_CELLS) || padded > u128::from(u32::MAX) {
        return Err(Error::Line {
            file: r.file().to_string(),
            line: r.line(),
            message: format!(
                "a grid of {width} x {height} = {cells} cells, more than the {HARD_MAX_CELLS} cells gridnav builds (HARD_MAX_CELLS, with a one-cell border in 32-bit indices)"
            ),
        });
    }
    Ok(())
}

/// The map of a checked `row`: its grid's extent and the box, m, a point
/// near the map lies in (the bounds grown by their size each way).
fn map_of(row: MapRow) -> Map {
    let (x_min, y_min, x_max, y_max) = (row.x_min, row.y_min, row.x_max, row.y_max);
    let resolution = row.resolution;
    let (w, h) = (x_max - x_min, y_max - y_min);
    Map {
        grid: [
            x_min,
            x_min + f64::from(row.width) * resolution,
            y_min,
            y_min + f64::from(row.height) * resolution,
        ],
        // Saturated: a distance across it must stay finite when a figure
        // scales it.
        near: [x_min - w, x_max + w, y_min - h, y_max + h].map(|v| v.clamp(-1e300, 1e300)),
        row,
    }
}

/// The width (height) field: the cells `extent` makes at `resolution`,
/// rounded up as the grid does.
fn cells_across(
    r: &Record<'_>,
    column: &str,
    (axis, what): (&str, &str),
    extent: f64,
    resolution: f64,
) -> Result<u64> {
    let n = snap(extent / resolution).ceil().max(1.0);
    parse_plain::<u64>(r.raw(column))
        .filter(|&v| n < 2f64.powi(64) && v == n as u64)
        .ok_or_else(|| {
            r.bad(
                column,
                format!(
                    "{} {what}, ({axis}_max - {axis}_min) / resolution rounded up",
                    count(n)
                ),
            )
        })
}

/// A whole number of cells as a message shows it.
fn count(n: f64) -> String {
    if n < 1e15 {
        format!("{}", n as u64)
    } else {
        format!("{n:e}")
    }
}

/// The text of column `column` (a case or grid name): a valid name, as a
/// world file's (`custom` for a query of its own).
///
/// # Errors
/// [`Error::Field`] for anything else (a name with a separator or that
/// starts with a dot, an empty name).
pub fn name(r: &Record<'_>, column: &str) -> Result<String> {
    let n = r.text(column)?;
    if is_valid_name(&n) {
        Ok(n)
    } else {
        Err(r.bad(column, NAME_RULE))
    }
}

/// The text of column `column` naming an obstacle: a valid id, `#INDEX`,
/// or `#wall` (see [`crate::world::World::obstacle_name`]).
///
/// # Errors
/// [`Error::Field`] for anything else.
pub fn obstacle_name(r: &Record<'_>, column: &str) -> Result<String> {
    let n = r.text(column)?;
    let index = n
        .strip_prefix('#')
        .is_some_and(|i| !i.is_empty() && i.len() <= 9 && i.bytes().all(|b| b.is_ascii_digit()));
    if is_valid_name(&n) || index || n == crate::world::WALL_NAME {
        Ok(n)
    } else {
        Err(r.bad(
            column,
            format!(
                "an obstacle's id ({NAME_RULE}), #INDEX for one without, or {}",
                crate::world::WALL_NAME
            ),
        ))
    }
}

/// The world and resolution of a summary, which must be the map's.
pub fn same_as_map(r: &Record<'_>, map: &Map) -> Result<(String, f64)> {
    let world = r.text("world")?;
    if world != map.row.world {
        return Err(r.bad(
            "world",
            format!("the world of map.csv, {}", shown(&map.row.world)),
        ));
    }
    let res = map.row.resolution;
    let resolution = r.number_where(
        "resolution",
        // The same f64, written by one command to both files.
        |v| v.to_bits() == res.to_bits(),
        &format!("the resolution of map.csv, {res:?}"),
    )?;
    Ok((world, resolution))
}
