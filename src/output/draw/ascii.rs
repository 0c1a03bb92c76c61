//! A plain-text picture of a grid, north up, for terminals.
//!
//! `#` occupied, `+` inflated, `.` free, `o` expanded, `*` path, `S` start,
//! `G` goal. Later symbols win over earlier ones.

use crate::grid::{Cell, CellState, OccupancyGrid};

/// Draws `grid` with an optional path, expanded cells and endpoints, one text
/// row per grid row, the northern row first.
///
/// ```
/// use gridnav::{OccupancyGrid, World, grid::Cell, output::draw::ascii_map};
/// let w = World::ds1();
/// let g = OccupancyGrid::from_world(&w, &w.grid("coarse").unwrap().params).unwrap();
/// let text = ascii_map(&g, &[], &[], None, None);
/// assert_eq!(text.lines().count(), 12);
/// assert_eq!(text.matches('#').count(), 15);
/// ```
pub fn ascii_map(
    grid: &OccupancyGrid,
    path: &[Cell],
    expanded: &[Cell],
    start: Option<Cell>,
    goal: Option<Cell>,
) -> String {
    let (w, h) = (grid.width() as usize, grid.height() as usize);
    let mut canvas: Vec<u8> = grid
        .states()
        .iter()
        .map(|s| match s {
            CellState::Free => b'.',
            CellState::Inflated => b'+',
            CellState::Occupied => b'#',
        })
        .collect();
    let mut mark = |c: Cell, ch: u8| {
        if grid.contains(c) {
            canvas[grid.index(c)] = ch;
        }
    };
    for &c in expanded {
        mark(c, b'o');
    }
    for &c in path {
        mark(c, b'*');
    }
    if let Some(c) = start {
        mark(c, b'S');
    }
    if let Some(c) = goal {
        mark(c, b'G');
    }
    let mut out = String::with_capacity((w + 1) * h);
    for iy in (0..h).rev() {
        out.extend(canvas[iy * w..(iy + 1) * w].iter().map(|&b| char::from(b)));
        out.push('\n');
    }
    out
}
