//! How close segments come to a grid's occupied cells: the clearance a
//! route keeps from the obstacles it was planned around, measured as the
//! geometric distance to each occupied cell's square (inflated cells are
//! free space here: they count only through the inflation rule).

use super::{Cell, CellState, OccupancyGrid};
use crate::geometry::{Point2, segment_rect_distance};

impl OccupancyGrid {
    /// The square of `cell`: its lower-left and upper-right corners, m.
    pub fn cell_square(&self, cell: Cell) -> (Point2, Point2) {
        let min = self.cell_min(cell);
        let max = self.cell_min(Cell::new(cell.ix + 1, cell.iy + 1));
        (min, max)
    }

    /// The distance from the segment `a`-`b` to the nearest occupied cell's
    /// square, when one lies within `limit` m of it; `None` otherwise. It
    /// visits only the cells within `limit` of the segment, row by row.
    pub fn segment_clearance(&self, a: Point2, b: Point2, limit: f64) -> Option<f64> {
        let res = self.resolution;
        let (ox, oy) = (self.origin.x, self.origin.y);
        let last_row = f64::from(self.height) - 1.0;
        let last_col = f64::from(self.width) - 1.0;
        let row_lo = ((a.y.min(b.y) - limit - oy) / res).floor().max(0.0);
        let row_hi = ((a.y.max(b.y) + limit - oy) / res).floor().min(last_row);
        if row_lo > row_hi {
            return None;
        }
        let mut best: Option<f64> = None;
        for iy in row_lo as u32..=row_hi as u32 {
            // The part of the segment within `limit` of this row's band.
            let y0 = oy + f64::from(iy) * res - limit;
            let y1 = y0 + res + 2.0 * limit;
            let Some((xa, xb)) = x_range_in_band(a, b, y0, y1) else {
                continue;
            };
            let col_lo = ((xa - limit - ox) / res).floor().max(0.0);
            let col_hi = ((xb + limit - ox) / res).floor().min(last_col);
            if col_lo > col_hi {
                continue;
            }
            for ix in col_lo as u32..=col_hi as u32 {
                let c = Cell::new(ix, iy);
                if self.state(c) != CellState::Occupied {
                    continue;
                }
                let (min, max) = self.cell_square(c);
                let d = segment_rect_distance(a, b, min, max);
                if d <= limit && best.is_none_or(|m| d < m) {
                    best = Some(d);
                }
            }
        }
        best
    }

    /// The smallest distance from the polyline through `points` to an
    /// occupied cell's square, m; `None` when the grid has no occupied
    /// cell (a lone point is a segment of zero length).
    pub fn route_clearance(&self, points: &[Point2]) -> Option<f64> {
        let first = *points.first()?;
        let diagonal = f64::from(self.width).hypot(f64::from(self.height)) * self.resolution;
        let segments = points
            .windows(2)
            .map(|w| (w[0], w[1]))
            .chain((points.len() == 1).then_some((first, first)));
        let mut best: Option<f64> = None;
        for (a, b) in segments {
            if best == Some(0.0) {
                break;
            }
            // Once one distance is known, only a nearer cell matters; before
            // that, the search widens until it finds one or covers the grid.
            if let Some(m) = best {
                if let Some(d) = self.segment_clearance(a, b, m) {
                    best = Some(d.min(m));
                }
                continue;
            }
            let mut limit = (4.0 * self.resolution).max(0.5);
            loop {
                if let Some(d) = self.segment_clearance(a, b, limit) {
                    best = Some(d);
                    break;
                }
                if limit > 2.0 * diagonal + a.distance(b) {
                    break;
                }
                limit *= 2.0;
            }
        }
        best
    }
}

/// The x range of the points of segment `a`-`b` whose y lies in `[y0, y1]`,
/// or `None` when there is none.
fn x_range_in_band(a: Point2, b: Point2, y0: f64, y1: f64) -> Option<(f64, f64)> {
    let dy = b.y - a.y;
    let (t0, t1) = if dy == 0.0 {
        if a.y < y0 || a.y > y1 {
            return None;
        }
        (0.0, 1.0)
    } else {
        let (ta, tb) = ((y0 - a.y) / dy, (y1 - a.y) / dy);
        (ta.min(tb).max(0.0), ta.max(tb).min(1.0))
    };
    if t0 > t1 {
        return None;
    }
    let (xa, xb) = (a.x + t0 * (b.x - a.x), a.x + t1 * (b.x - a.x));
    Some((xa.min(xb), xa.max(xb)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The clearance by brute force: every occupied cell's square.
    fn brute(g: &OccupancyGrid, pts: &[Point2]) -> Option<f64> {
        let mut best: Option<f64> = None;
        for i in 0..g.len() {
            let c = g.cell_at(i);
            if g.state(c) != CellState::Occupied {
                continue;
            }
            let (min, max) = g.cell_square(c);
            for w in pts.windows(2) {
                let d = segment_rect_distance(w[0], w[1], min, max);
                best = Some(best.map_or(d, |m: f64| m.min(d)));
            }
        }
        best
    }

    #[test]
    fn route_clearance_matches_brute_force() {
        let mut g = OccupancyGrid::new(Point2::new(-1.0, -2.0), 0.25, 40, 30, 1 << 20).unwrap();
        for c in [(3, 4), (20, 20), (39, 0), (10, 29), (11, 28), (25, 5)] {
            g.set(Cell::new(c.0, c.1), CellState::Occupied);
        }
        g.set(Cell::new(5, 5), CellState::Inflated);
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..300 {
            let pts: Vec<Point2> = (0..3)
                .map(|_| Point2::new(-1.0 + 10.0 * next(), -2.0 + 7.5 * next()))
                .collect();
            let (got, want) = (g.route_clearance(&pts).unwrap(), brute(&g, &pts).unwrap());
            assert!((got - want).abs() < 1e-12, "{pts:?}: {got} against {want}");
        }
        let empty = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 4, 4, 1 << 10).unwrap();
        assert_eq!(empty.route_clearance(&[Point2::new(1.0, 1.0)]), None);
    }
}
