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
use crate::world::map::{Pixel, PixelMap};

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
    let map = PixelMap::movingai(text, file, 1.0, Point2::new(0.0, 0.0))?;
    let (w, h) = (map.width, map.height);
    // The map's pixels are within the grid's cap (its header is refused
    // past it).
    let mut grid = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, w, h, super::DEFAULT_MAX_CELLS)?;
    for y in 0..h {
        for x in 0..w {
            if map.pixel(x, y) == Pixel::Occupied {
                grid.set(Cell::new(x, y), CellState::Occupied);
            }
        }
    }
    Ok(MovingAiMap { grid })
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
