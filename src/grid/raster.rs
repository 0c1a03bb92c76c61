//! Rasterizing obstacle shapes into cells, and inflating occupied cells.
//!
//! A point occupies the cell containing it; a circle or rectangle occupies
//! every cell whose interior it overlaps (touching a cell's edge is not
//! overlapping it). Inflation marks free cells whose centre lies closer
//! than the radius to an occupied cell's square, by Chebyshev (square) or
//! Euclidean (disk) distance (see [`kernel`]): the margin is held in
//! metres at any resolution. It runs row by row in O(cells · rows of the
//! kernel), not O(occupied · kernel area).

use super::{Cell, CellState, InflationShape, OccupancyGrid, snap};
use crate::geometry::Point2;
use crate::world::Shape;

/// Marks the cells `shape` overlaps as occupied.
pub(super) fn fill_shape(grid: &mut OccupancyGrid, shape: &Shape) {
    for c in footprint(grid, shape) {
        grid.set(c, CellState::Occupied);
    }
}

/// The cells [`fill_shape`] marks for `shape`.
pub(super) fn footprint(grid: &OccupancyGrid, shape: &Shape) -> Vec<Cell> {
    let mut cells = Vec::new();
    shape_cells(grid, shape, |c| cells.push(c));
    cells
}

/// Calls `f` with every cell of `grid` that `shape` occupies.
pub(super) fn shape_cells(grid: &OccupancyGrid, shape: &Shape, mut f: impl FnMut(Cell)) {
    match *shape {
        Shape::Point { at } => {
            if let Some(c) = grid.cell_of(at) {
                f(c);
            }
        }
        Shape::Rect { min, max } => {
            let (Some(xs), Some(ys)) = (
                span(
                    grid,
                    min.x - grid.origin.x,
                    max.x - grid.origin.x,
                    grid.width,
                ),
                span(
                    grid,
                    min.y - grid.origin.y,
                    max.y - grid.origin.y,
                    grid.height,
                ),
            ) else {
                return;
            };
            for iy in ys.0..=ys.1 {
                for ix in xs.0..=xs.1 {
                    f(Cell::new(ix, iy));
                }
            }
        }
        Shape::Circle { center, radius } => circle_cells(grid, center, radius, f),
    }
}

/// Calls `f` with every cell of `grid` that the circle of `radius` m about
/// `center` overlaps (a circle tangent to a cell does not), row by row.
fn circle_cells(grid: &OccupancyGrid, center: Point2, radius: f64, mut f: impl FnMut(Cell)) {
    let (cx, cy) = (center.x - grid.origin.x, center.y - grid.origin.y);
    let (Some(xs), Some(ys)) = (
        span(grid, cx - radius, cx + radius, grid.width),
        span(grid, cy - radius, cy + radius, grid.height),
    ) else {
        return;
    };
    let res = grid.resolution;
    // The tolerance covers the rounding of the coordinates themselves (a
    // world at UTM coordinates rasterizes as its translated copy does).
    let scale = center
        .x
        .abs()
        .max(center.y.abs())
        .max(grid.origin.x.abs())
        .max(grid.origin.y.abs());
    let tol = 1e-9 + 8.0 * f64::EPSILON * scale;
    let inner = (radius - tol).max(0.0);
    let r2 = inner * inner;
    for iy in ys.0..=ys.1 {
        let (y0, y1) = (f64::from(iy) * res, f64::from(iy + 1) * res);
        let dy = (y0 - cy).max(0.0).max(cy - y1);
        for ix in xs.0..=xs.1 {
            let (x0, x1) = (f64::from(ix) * res, f64::from(ix + 1) * res);
            let dx = (x0 - cx).max(0.0).max(cx - x1);
            if dx * dx + dy * dy < r2 {
                f(Cell::new(ix, iy));
            }
        }
    }
}

/// The inclusive index range of cells whose interior meets `[lo, hi]`
/// (offsets from the origin, m), clipped to `0..n`; `None` when empty.
fn span(grid: &OccupancyGrid, lo: f64, hi: f64, n: u32) -> Option<(u32, u32)> {
    let a = snap(lo / grid.resolution).floor().max(0.0);
    let b = (snap(hi / grid.resolution).ceil() - 1.0).min(f64::from(n) - 1.0);
    (a <= b).then_some((a as u32, b as u32))
}

/// The inflation kernel of `radius_cells` (the radius in cell sides): its
/// half-width in each row offset `dy = 0..=k`; empty when it marks nothing.
///
/// The rule holds the radius in metres at any resolution: a cell is
/// inflated when its centre is closer than the radius to an occupied
/// cell's square, by Chebyshev (square) or Euclidean (disk) distance. The
/// centre of a cell `d` cells away (Chebyshev) is `d - 1/2` cell sides from
/// that square, so the square kernel reaches the `d` with `d - 1/2 <
/// radius / side`: 0.3 m is +-3 cells at 0.1 m and +-6 at 0.05 m, +-1 at
/// 0.25 m and 0.5 m, and none at 1 m (a neighbour's centre is 0.5 m from
/// the obstacle's cell). So every cell centre a plan goes through outside
/// the margin, and the route between them ([`crate::control::route_points`]),
/// keeps the radius from every occupied cell.
pub(super) fn kernel(radius_cells: f64, shape: InflationShape) -> Vec<usize> {
    let r = snap(radius_cells);
    // The largest whole d with d - 1/2 < x (x > 0), else 0.
    let reach = |x: f64| (snap(x + 0.5).ceil() - 1.0).max(0.0) as usize;
    let k = reach(r);
    if k == 0 {
        return Vec::new();
    }
    (0..=k)
        .map(|dy| match shape {
            InflationShape::Square => k,
            InflationShape::Disk => {
                // The centre is (dx - 1/2, dy - 1/2) cell sides from the
                // square (0 where the offset is 0): within the radius while
                // (dx - 1/2)^2 < r^2 - (dy - 1/2)^2.
                let a = if dy == 0 { 0.0 } else { dy as f64 - 0.5 };
                let room = r * r - a * a;
                if room > 0.0 { reach(room.sqrt()) } else { 0 }
            }
        })
        .collect()
}

/// Inflates occupied cells by `radius_cells` (the radius in cell sides),
/// in O(cells) whatever the radius: a cell is inflated when some occupied
/// cell lies `dy` rows away within the kernel's half-width of row `dy`.
/// The half-widths do not grow with `dy`, so in each column only the
/// nearest occupied cell (in rows) counts; a column pass finds it for every
/// cell, and a row pass paints each column's reach as an interval.
pub(super) fn inflate(grid: &mut OccupancyGrid, radius_cells: f64, shape: InflationShape) {
    let half = kernel(radius_cells, shape);
    if half.is_empty() {
        return;
    }
    let (w, h) = (grid.width as usize, grid.height as usize);
    let k = half.len() - 1;
    let far = (k + 1) as u32;
    // near[y * w + x]: rows from (x, y) to the nearest occupied cell of
    // column x, capped at k + 1 (out of reach).
    let mut near = vec![far; w * h];
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            near[i] = if grid.cells[i] == CellState::Occupied {
                0
            } else if y > 0 {
                (near[i - w] + 1).min(far)
            } else {
                far
            };
        }
    }
    for y in (0..h.saturating_sub(1)).rev() {
        for x in 0..w {
            let i = y * w + x;
            near[i] = near[i].min(near[i + w] + 1);
        }
    }
    // Per row: +1 where a column's reach starts, -1 past its end.
    let mut marks = vec![0i32; w + 1];
    for y in 0..h {
        let row_near = &near[y * w..(y + 1) * w];
        if row_near.iter().all(|&d| d == far) {
            continue;
        }
        marks.fill(0);
        for (x, &d) in row_near.iter().enumerate() {
            if d < far {
                let reach = half[d as usize];
                marks[x.saturating_sub(reach)] += 1;
                marks[(x + reach + 1).min(w)] -= 1;
            }
        }
        let row = &mut grid.cells[y * w..(y + 1) * w];
        let mut covered = 0;
        for (x, state) in row.iter_mut().enumerate() {
            covered += marks[x];
            if covered > 0 && *state == CellState::Free {
                *state = CellState::Inflated;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point2;

    fn grid(n: u32) -> OccupancyGrid {
        OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, n, n, 1 << 20).unwrap()
    }

    fn inflated_count(shape: InflationShape, r: f64) -> usize {
        let mut g = grid(21);
        g.set(Cell::new(10, 10), CellState::Occupied);
        inflate(&mut g, r, shape);
        g.count(CellState::Inflated)
    }

    #[test]
    fn inflate_square_radius_three_marks_seven_by_seven() {
        assert_eq!(inflated_count(InflationShape::Square, 3.0), 48);
        // 0.3 / 0.1 is 2.9999999999999996 in floating point: still 3 cells.
        assert_eq!(inflated_count(InflationShape::Square, 0.3 / 0.1), 48);
    }

    #[test]
    fn inflate_disk_marks_cells_whose_centres_come_within_the_radius() {
        // Offsets with (|dx|-1/2)^2 + (|dy|-1/2)^2 < 9 (an offset of 0
        // counting 0), the obstacle excluded: the 7 x 7 square less its 4
        // corners, whose centres are 3.54 cells away.
        assert_eq!(inflated_count(InflationShape::Disk, 3.0), 44);
        // One cell: the 4 side neighbours (a diagonal one's centre is
        // 0.71 cells away), and nothing under half a cell.
        assert_eq!(inflated_count(InflationShape::Disk, 1.0), 8);
        assert_eq!(inflated_count(InflationShape::Disk, 0.7), 4);
        assert_eq!(inflated_count(InflationShape::Disk, 0.5), 0);
    }

    #[test]
    fn inflation_holds_its_radius_in_metres_at_any_resolution() {
        // 0.3 m: +-6 cells at 0.05 m, +-3 at 0.1 m, +-1 at 0.25 m and
        // 0.5 m, none at 1 m.
        for (res, k) in [(1.0, 0), (0.5, 1), (0.25, 1), (0.1, 3), (0.05, 6)] {
            let side = 2 * k + 1;
            assert_eq!(
                inflated_count(InflationShape::Square, 0.3 / res),
                side * side - 1,
                "{res} m"
            );
        }
        assert_eq!(inflated_count(InflationShape::Square, 0.0), 0);
    }

    #[test]
    fn inflate_matches_brute_force_on_scattered_cells() {
        for shape in [InflationShape::Square, InflationShape::Disk] {
            let mut g = grid(30);
            let occupied: [(i64, i64); 6] =
                [(0, 0), (29, 3), (12, 15), (13, 15), (5, 29), (20, 22)];
            for &(x, y) in &occupied {
                g.set(Cell::new(x as u32, y as u32), CellState::Occupied);
            }
            inflate(&mut g, 2.5, shape);
            // The gap from each centre to the obstacle's square, in cell
            // sides, below 2.5.
            for iy in 0..30i64 {
                for ix in 0..30i64 {
                    let near = occupied.iter().any(|&(x, y)| {
                        let (dx, dy) = ((ix - x).abs(), (iy - y).abs());
                        let gap = |d: i64| if d == 0 { 0.0 } else { d as f64 - 0.5 };
                        let (gx, gy) = (gap(dx), gap(dy));
                        match shape {
                            InflationShape::Square => gx.max(gy) < 2.5,
                            InflationShape::Disk => gx * gx + gy * gy < 6.25,
                        }
                    });
                    let s = g.state(Cell::new(ix as u32, iy as u32));
                    let is_occ = occupied.contains(&(ix, iy));
                    let want = if is_occ {
                        CellState::Occupied
                    } else if near {
                        CellState::Inflated
                    } else {
                        CellState::Free
                    };
                    assert_eq!(s, want, "{shape} at ({ix}, {iy})");
                }
            }
        }
    }

    #[test]
    fn fill_rect_touching_edges_does_not_spill() {
        let mut g = grid(10);
        fill_shape(
            &mut g,
            &Shape::Rect {
                min: Point2::new(2.0, 3.0),
                max: Point2::new(4.0, 4.0),
            },
        );
        assert_eq!(g.count(CellState::Occupied), 2);
        assert_eq!(g.state(Cell::new(2, 3)), CellState::Occupied);
        assert_eq!(g.state(Cell::new(3, 3)), CellState::Occupied);
    }

    #[test]
    fn fill_circle_marks_overlapped_cells_only() {
        let mut g = grid(10);
        // A circle of radius 1 centred on a grid vertex overlaps 4 cells;
        // its tangents to the next cells do not count.
        fill_shape(
            &mut g,
            &Shape::Circle {
                center: Point2::new(5.0, 5.0),
                radius: 1.0,
            },
        );
        assert_eq!(g.count(CellState::Occupied), 4);
    }
}
