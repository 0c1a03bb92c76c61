//! MovingAI / GPPC `.map` import (Sturtevant, "Benchmarks for Grid-Based
//! Pathfinding", 2012; format in `shared/benchmarks/movingai/FORMAT.md`).
//!
//! A `.map` has rows from the top (y down); gridnav's frame has `iy`
//! growing upward, so MovingAI cell `(x, y)` is gridnav cell
//! `(x, height - 1 - y)`. The grid has 1 m cells with its origin at (0, 0).
//! `.`, `G` and `S` are passable ([`CellState::Free`]); `@`, `O`, `T` and
//! `W` are not ([`CellState::Occupied`]), which is the GPPC rule and agrees
//! with hog2's terrain classes for paths that start on ground.

use std::path::Path;

use super::{Cell, CellState, OccupancyGrid};
use crate::error::{Error, Result};
use crate::geometry::Point2;

/// A MovingAI map: the grid and its size as the file states it.
#[derive(Debug, Clone)]
pub struct MovingAiMap {
    /// The map as an occupancy grid (1 m cells, y up).
    pub grid: OccupancyGrid,
}

impl MovingAiMap {
    /// Reads a `.map` file.
    ///
    /// # Errors
    /// [`Error::Io`] if unreadable, [`Error::Line`] if malformed.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        parse_movingai_map(&text, &path.display().to_string())
    }

    /// Columns (the file's `width`).
    pub fn width(&self) -> u32 {
        self.grid.width()
    }

    /// Rows (the file's `height`).
    pub fn height(&self) -> u32 {
        self.grid.height()
    }

    /// The gridnav cell of MovingAI's `(x, y)` (y counted down from the top
    /// row), or `None` outside the map.
    pub fn cell(&self, x: u32, y: u32) -> Option<Cell> {
        (x < self.width() && y < self.height()).then(|| Cell::new(x, self.height() - 1 - y))
    }
}

/// Parses the text of a `.map` file; `file` names it in errors.
///
/// # Errors
/// [`Error::Line`] naming the line for a bad header, a row whose length is
/// not the header's width, an unknown terrain character, or a wrong number
/// of rows.
///
/// ```
/// let text = "type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n";
/// let m = gridnav::grid::parse_movingai_map(text, "tiny.map").unwrap();
/// assert_eq!((m.width(), m.height()), (3, 2));
/// let wall = m.cell(1, 0).unwrap();
/// assert_eq!(m.grid.state(wall), gridnav::grid::CellState::Occupied);
/// ```
pub fn parse_movingai_map(text: &str, file: &str) -> Result<MovingAiMap> {
    let mut lines = text.lines().map(|l| l.strip_suffix('\r').unwrap_or(l));
    let (w, h, n) = read_header(&mut lines, file)?;
    let mut grid = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, w, h, super::DEFAULT_MAX_CELLS)
        .map_err(|e| line_error(file, n, e.to_string()))?;
    read_rows(&mut grid, (w, h), lines, n, file)?;
    Ok(MovingAiMap { grid })
}

/// An error at line `line` of `file`.
fn line_error(file: &str, line: usize, message: String) -> Error {
    Error::Line {
        file: file.to_string(),
        line,
        message,
    }
}

/// Reads the header through the line `map`: the map's width and height
/// (an octile map of at most the cells gridnav reads), and the lines read.
fn read_header<'t>(
    lines: &mut impl Iterator<Item = &'t str>,
    file: &str,
) -> Result<(u32, u32, usize)> {
    let err = |line: usize, message: String| line_error(file, line, message);
    let (mut width, mut height, mut kind) = (None, None, None);
    let mut n = 0;
    loop {
        n += 1;
        let Some(line) = lines.next() else {
            return Err(err(n, "the header ends before the line `map`".into()));
        };
        let mut words = line.split_whitespace();
        match (words.next(), words.next(), words.next()) {
            (Some("map"), None, None) => break,
            (Some("type"), Some(t), None) => kind = Some((t.to_string(), n)),
            (Some(key @ ("height" | "width")), Some(v), None) => {
                let v: u32 = v.parse().ok().filter(|&v| v > 0).ok_or_else(|| {
                    err(n, format!("`{key}` is {v:?}, expected a whole number > 0"))
                })?;
                if key == "height" {
                    height = Some(v);
                } else {
                    width = Some(v);
                }
            }
            _ => {
                return Err(err(
                    n,
                    format!(
                        "header line {line:?}, expected `type octile`, `height H`, `width W` or `map`"
                    ),
                ));
            }
        }
    }
    match kind {
        Some((t, _)) if t == "octile" => {}
        Some((t, line)) => {
            return Err(err(
                line,
                format!("map type is {t:?}, expected `octile` (the only benchmark type)"),
            ));
        }
        None => {
            return Err(err(
                n,
                "the header lacks `type octile` before the line `map`".into(),
            ));
        }
    }
    let (Some(w), Some(h)) = (width, height) else {
        return Err(err(n, "the header lacks `height` or `width`".into()));
    };
    let cells = u64::from(w) * u64::from(h);
    if cells > super::DEFAULT_MAX_CELLS {
        return Err(err(
            n,
            format!(
                "the header's map is {w} x {h} = {cells} cells, more than the {} cells gridnav reads from a MovingAI map",
                super::DEFAULT_MAX_CELLS
            ),
        ));
    }
    Ok((w, h, n))
}

/// Reads the map's `h` rows of `w` characters each into `grid`, the top
/// row first, after the header's `n` lines; blank lines may follow.
fn read_rows<'t>(
    grid: &mut OccupancyGrid,
    (w, h): (u32, u32),
    lines: impl Iterator<Item = &'t str>,
    mut n: usize,
    file: &str,
) -> Result<()> {
    let err = |line: usize, message: String| line_error(file, line, message);
    let mut rows = 0u32;
    for line in lines {
        n += 1;
        if rows == h {
            if line.trim().is_empty() {
                continue;
            }
            return Err(err(n, format!("more than the header's {h} rows")));
        }
        // Characters, not bytes: a non-ASCII character is named whole.
        let chars = line.chars().count();
        if chars != w as usize {
            return Err(err(
                n,
                format!("row {rows} has {chars} characters, expected the header's width {w}"),
            ));
        }
        for (x, ch) in line.chars().enumerate() {
            let state = match ch {
                '.' | 'G' | 'S' => CellState::Free,
                '@' | 'O' | 'T' | 'W' => CellState::Occupied,
                _ => {
                    return Err(err(
                        n,
                        format!("column {x} is {ch:?}, expected one of . G S @ O T W"),
                    ));
                }
            };
            grid.set(Cell::new(x as u32, h - 1 - rows), state);
        }
        rows += 1;
    }
    if rows != h {
        return Err(err(
            n,
            format!("the map has {rows} rows, expected the header's height {h}"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wrong_or_missing_type_names_its_line() {
        let e = parse_movingai_map("height 1\ntype tile\nwidth 1\nmap\n.\n", "m")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("m:2: map type is \"tile\""), "{e}");
        let e = parse_movingai_map("height 1\nwidth 1\nmap\n.\n", "m")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("m:3: the header lacks `type octile`"), "{e}");
    }

    #[test]
    fn parse_map_flips_rows_and_strips_crlf() {
        let m = parse_movingai_map(
            "type octile\r\nheight 2\r\nwidth 2\r\nmap\r\n@.\r\n..\r\n",
            "m",
        )
        .unwrap();
        assert_eq!(m.grid.state(Cell::new(0, 1)), CellState::Occupied);
        assert_eq!(m.grid.state(Cell::new(0, 0)), CellState::Free);
        assert_eq!(m.cell(0, 0), Some(Cell::new(0, 1)));
    }

    #[test]
    fn parse_map_short_row_names_line() {
        let e = parse_movingai_map("type octile\nheight 2\nwidth 3\nmap\n...\n..\n", "x.map")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("x.map:6:"), "{e}");
        assert!(e.contains("expected the header's width 3"), "{e}");
    }

    #[test]
    fn parse_map_huge_header_is_an_error_not_an_allocation() {
        let e = parse_movingai_map("type octile\nheight 100000\nwidth 100000\nmap\n", "x.map")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("x.map:4:"), "{e}");
        assert!(
            e.contains("more than the 25000000 cells gridnav reads"),
            "{e}"
        );
    }

    #[test]
    fn parse_map_missing_rows_is_an_error() {
        let e = parse_movingai_map("type octile\nheight 3\nwidth 1\nmap\n.\n", "x.map")
            .unwrap_err()
            .to_string();
        assert!(e.contains("expected the header's height 3"), "{e}");
    }
}
