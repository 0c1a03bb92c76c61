//! A route read from a CSV file to drive as given (`gridnav run --path`):
//! a header naming the columns `x` and `y` (m, the world's frame) beside
//! any others (so the `path.csv` of `gridnav plan` is one: its cell
//! centres), then one waypoint a row, the start first. Every refusal names
//! the file, the line (1-based) and the column, the value as read and what
//! was expected.

use std::path::Path;

use super::table::{Record, Table};
use crate::error::{Error, Result};
use crate::geometry::Point2;
use crate::sim::{MAX_ROUTE_WAYPOINTS, Waypoints};
use crate::world::Bounds;

/// The largest route file read, bytes (64 MiB: a `path.csv` of
/// [`MAX_ROUTE_WAYPOINTS`] rows is about 7 MB).
pub const MAX_ROUTE_FILE_BYTES: u64 = 64 << 20;

/// A coordinate of `column`, m: a finite number, spaces around it allowed.
fn coordinate(r: &Record<'_>, column: &str) -> Result<f64> {
    match super::table::parse_plain::<f64>(r.raw(column).trim()) {
        Some(v) if v.is_finite() => Ok(v),
        _ => Err(r.bad(column, "a finite number, m")),
    }
}

/// Reads the route of `path` for a world of `bounds`: its `x` and `y`
/// columns, one waypoint a row (at least 2, at most
/// [`MAX_ROUTE_WAYPOINTS`], each inside `bounds`, none the same point as
/// the one before it).
///
/// # Errors
/// [`Error::Io`] for a file missing, unreadable or not a regular file;
/// [`Error::Argument`] for one over [`MAX_ROUTE_FILE_BYTES`];
/// [`Error::Line`] for a header without `x` or `y`, a malformed record or
/// too few waypoints; [`Error::Field`] for a coordinate that is not a
/// finite number or lies outside `bounds`, a repeated waypoint, one past
/// the cap: each naming file, line and column.
pub fn read_route(path: &Path, bounds: &Bounds) -> Result<Waypoints> {
    let file = path.display().to_string();
    if let Ok(m) = std::fs::metadata(path)
        && m.is_file()
        && m.len() > MAX_ROUTE_FILE_BYTES
    {
        return Err(Error::argument(
            file,
            format!("{} bytes", m.len()),
            format!("a route file of at most {MAX_ROUTE_FILE_BYTES} bytes (64 MiB)"),
        ));
    }
    let mut t = Table::open_requiring(path, &["x", "y"])?;
    let (mut points, mut lines) = (Vec::new(), Vec::new());
    // One past the cap is read, for the check to name its line.
    while points.len() <= MAX_ROUTE_WAYPOINTS {
        let Some(r) = t.next()? else { break };
        points.push(Point2::new(coordinate(&r, "x")?, coordinate(&r, "y")?));
        lines.push(r.line());
    }
    let Some(p) = Waypoints::check(&points, bounds) else {
        return Waypoints::new(points, bounds);
    };
    let Some(&line) = lines.get(p.index) else {
        return Err(Error::Line {
            file,
            line: lines.last().map_or(2, |l| l + 1),
            message: format!("{}, expected {}", p.value, p.expected),
        });
    };
    let expected = match p.field {
        "x,y" => p.expected.replace(
            "the waypoint before it",
            &format!("the waypoint before it, on line {}", lines[p.index - 1]),
        ),
        _ => p.expected,
    };
    Err(Error::Field {
        file,
        line,
        field: p.field.into(),
        value: p.value,
        expected,
    })
}
