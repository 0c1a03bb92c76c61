//! What the robot senses: the cells within a sensor range that it can see.
//!
//! A cell is in range when its nearest point is within the range of the
//! robot's cell centre, so a range of one cell side covers exactly the 8
//! neighbours (the course's sensing). It is seen when the segment from the
//! robot's cell centre to its centre crosses no occupied cell on the way
//! (a grid traversal in the manner of Amanatides and Woo, "A fast voxel
//! traversal algorithm", 1987; a segment through a cell corner passes
//! between the two cells that touch there). Inflated cells do not block the
//! view: inflation is a planning margin, not an obstacle.

use crate::grid::{Cell, CellState, OccupancyGrid};

/// The cells of `truth` the robot at `from` senses with a range of
/// `range_cells` cell sides, in row-major order.
///
/// ```
/// use gridnav::{OccupancyGrid, Point2, grid::Cell, plan::visible_cells};
/// let g = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 9, 9, 1 << 10).unwrap();
/// // One cell of range: the cell itself and its 8 neighbours.
/// assert_eq!(visible_cells(&g, Cell::new(4, 4), 1.0).len(), 9);
/// ```
pub fn visible_cells(truth: &OccupancyGrid, from: Cell, range_cells: f64) -> Vec<Cell> {
    let mut out = Vec::new();
    let (w, h) = (i64::from(truth.width()), i64::from(truth.height()));
    // The window is clipped to the grid: a range past the grid's diagonal
    // senses what the diagonal does.
    let reach = range_cells.max(0.0).min((w + h) as f64).ceil() as i64;
    let (fx, fy) = (i64::from(from.ix), i64::from(from.iy));
    for dy in (-reach).max(-fy)..=reach.min(h - 1 - fy) {
        for dx in (-reach).max(-fx)..=reach.min(w - 1 - fx) {
            let (x, y) = (fx + dx, fy + dy);
            // Nearest point of the target cell to the robot's centre.
            let nx = (dx.abs() as f64 - 0.5).max(0.0);
            let ny = (dy.abs() as f64 - 0.5).max(0.0);
            if nx * nx + ny * ny > range_cells * range_cells + 1e-9 {
                continue;
            }
            let to = Cell::new(x as u32, y as u32);
            if line_of_sight(truth, from, to) {
                out.push(to);
            }
        }
    }
    out
}

/// Whether no occupied cell lies strictly between `a` and `b` on the
/// segment joining their centres.
fn line_of_sight(grid: &OccupancyGrid, a: Cell, b: Cell) -> bool {
    let (mut x, mut y) = (i64::from(a.ix), i64::from(a.iy));
    let (tx, ty) = (i64::from(b.ix), i64::from(b.iy));
    let (dx, dy) = ((tx - x).abs(), (ty - y).abs());
    let (sx, sy) = ((tx - x).signum(), (ty - y).signum());
    // Parameter of the next vertical / horizontal boundary crossing, scaled
    // by 2·dx·dy to stay in integers: crossings at (2k+1)·dy and (2k+1)·dx.
    let (mut next_x, mut next_y) = (dy, dx);
    while (x, y) != (tx, ty) {
        match next_x.cmp(&next_y) {
            std::cmp::Ordering::Less => {
                x += sx;
                next_x += 2 * dy;
            }
            std::cmp::Ordering::Greater => {
                y += sy;
                next_y += 2 * dx;
            }
            std::cmp::Ordering::Equal => {
                // Through a corner: step diagonally.
                x += sx;
                y += sy;
                next_x += 2 * dy;
                next_y += 2 * dx;
            }
        }
        if (x, y) != (tx, ty) && grid.state(Cell::new(x as u32, y as u32)) == CellState::Occupied {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point2;

    #[test]
    fn visible_cells_are_blocked_by_occupied_cells_not_inflated_ones() {
        let mut g = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 9, 1, 1 << 10).unwrap();
        g.set(Cell::new(3, 0), CellState::Occupied);
        g.set(Cell::new(6, 0), CellState::Inflated);
        let seen = visible_cells(&g, Cell::new(0, 0), 8.0);
        // Cells 0..=3 seen (the wall itself too), nothing behind it.
        assert_eq!(seen, (0..=3).map(|x| Cell::new(x, 0)).collect::<Vec<_>>());
        let seen = visible_cells(&g, Cell::new(4, 0), 4.0);
        assert!(
            seen.contains(&Cell::new(7, 0)),
            "inflated cells do not block"
        );
        assert!(seen.contains(&Cell::new(3, 0)));
        assert!(!seen.contains(&Cell::new(2, 0)));
    }

    #[test]
    fn visible_cells_range_is_a_disk() {
        let g = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 21, 21, 1 << 10).unwrap();
        let seen = visible_cells(&g, Cell::new(10, 10), 3.0);
        assert!(seen.contains(&Cell::new(13, 10)));
        assert!(seen.contains(&Cell::new(12, 12)));
        assert!(!seen.contains(&Cell::new(13, 13)));
        assert!(!seen.contains(&Cell::new(14, 10)));
    }
}
