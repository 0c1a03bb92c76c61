//! The cells a route passes through: each segment walked cell by cell
//! across the grid's lines (the voxel traversal of Amanatides and Woo,
//! "A Fast Voxel Traversal Algorithm for Ray Tracing", Eurographics 1987).
//! A segment through a cell's corner steps diagonally: the two cells it
//! only touches at that corner are not counted, so the cells of a planned
//! path's centres (8-adjacent) are exactly that path's cells. Points are
//! metres in the grid's frame; a point off the grid counts as the cell
//! nearest to it.

use super::{Cell, OccupancyGrid};
use crate::geometry::Point2;

/// Two crossings closer than this (in fractions of the segment) are one:
/// the segment passes through a corner.
const CORNER: f64 = 1e-9;

impl OccupancyGrid {
    /// The cells the segment `a`-`b` passes through, from `a`'s to `b`'s,
    /// each 8-adjacent to the one before (a diagonal step where it passes
    /// through a corner), appended to `cells` (without `a`'s cell when it
    /// is already the last one there). `None` only for a point that is not
    /// finite.
    pub fn push_segment_cells(&self, a: Point2, b: Point2, cells: &mut Vec<Cell>) -> Option<()> {
        let (from, to) = (self.nearest_cell(a)?, self.nearest_cell(b)?);
        if cells.last() != Some(&from) {
            cells.push(from);
        }
        let res = self.resolution;
        // The segment in cell units from the grid's origin.
        let (ux, uy) = ((a.x - self.origin.x) / res, (a.y - self.origin.y) / res);
        let (dx, dy) = ((b.x - a.x) / res, (b.y - a.y) / res);
        let axis = |u: f64, d: f64, i: u32, last: u32| {
            let step: i64 = (i64::from(last) - i64::from(i)).signum();
            // The fraction of the segment at which it crosses the next line
            // of this axis, and the fraction between two lines.
            let next = match step {
                1 => (f64::from(i) + 1.0 - u) / d,
                -1 => (f64::from(i) - u) / d,
                _ => f64::INFINITY,
            };
            (step, next, (1.0 / d).abs())
        };
        let (sx, mut tx, ddx) = axis(ux, dx, from.ix, to.ix);
        let (sy, mut ty, ddy) = axis(uy, dy, from.iy, to.iy);
        let (mut ix, mut iy) = (i64::from(from.ix), i64::from(from.iy));
        let (lx, ly) = (i64::from(to.ix), i64::from(to.iy));
        while ix != lx || iy != ly {
            // An axis whose last column (row) is reached steps no further,
            // so the walk ends in at most |dx| + |dy| steps whatever the
            // rounding.
            let (can_x, can_y) = (ix != lx, iy != ly);
            let corner = can_x && can_y && (tx - ty).abs() <= CORNER;
            let step_x = corner || (can_x && (!can_y || tx < ty));
            if step_x {
                ix += sx;
                tx += ddx;
            }
            if corner || !step_x {
                iy += sy;
                ty += ddy;
            }
            cells.push(Cell::new(u32::try_from(ix).ok()?, u32::try_from(iy).ok()?));
        }
        Some(())
    }

    /// The cells the polyline through `points` passes through, in order
    /// ([`OccupancyGrid::push_segment_cells`] for each segment); a lone
    /// point is its cell. At most [`OccupancyGrid::route_cells_bound`]
    /// cells; `None` only for a point that is not finite.
    ///
    /// ```
    /// use gridnav::{OccupancyGrid, Point2};
    /// let g = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 4, 4, 1 << 10).unwrap();
    /// let cells = g.route_cells(&[Point2::new(0.5, 0.5), Point2::new(2.5, 2.5)]).unwrap();
    /// assert_eq!(cells.len(), 3); // through two corners: diagonal steps
    /// ```
    pub fn route_cells(&self, points: &[Point2]) -> Option<Vec<Cell>> {
        let mut cells = Vec::new();
        if let [only] = points {
            cells.push(self.nearest_cell(*only)?);
        }
        for w in points.windows(2) {
            self.push_segment_cells(w[0], w[1], &mut cells)?;
        }
        Some(cells)
    }

    /// An upper bound on the number of [`OccupancyGrid::route_cells`] of
    /// `points` (each segment's columns and rows crossed, and one), as a
    /// float so that no sum overflows: for checking a route before its
    /// cells are made. Points that are not finite count nothing.
    pub fn route_cells_bound(&self, points: &[Point2]) -> f64 {
        let cells: Vec<Cell> = points
            .iter()
            .filter_map(|&p| self.nearest_cell(p))
            .collect();
        let span = |a: u32, b: u32| f64::from(a.abs_diff(b));
        cells.windows(2).fold(1.0, |sum, w| {
            sum + span(w[0].ix, w[1].ix) + span(w[0].iy, w[1].iy)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::segment_rect_distance;

    fn grid() -> OccupancyGrid {
        OccupancyGrid::new(Point2::new(-2.0, -6.0), 0.1, 70, 120, 1 << 20).unwrap()
    }

    #[test]
    fn the_centres_of_a_planned_path_give_back_its_cells() {
        let g = grid();
        let path = [(10, 10), (11, 11), (12, 11), (13, 12), (13, 13), (12, 14)];
        let cells: Vec<Cell> = path.iter().map(|&(x, y)| Cell::new(x, y)).collect();
        let points: Vec<Point2> = cells.iter().map(|&c| g.center_of(c)).collect();
        assert_eq!(g.route_cells(&points).unwrap(), cells);
        assert!(g.route_cells_bound(&points) >= cells.len() as f64);
    }

    #[test]
    fn every_cell_of_a_segment_touches_it_and_every_cell_it_crosses_is_there() {
        let g = grid();
        let mut seed = 11u64;
        let mut next = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..300 {
            let p = |a: f64, b: f64| Point2::new(-2.0 + 7.0 * a, -6.0 + 12.0 * b);
            let (a, b) = (p(next(), next()), p(next(), next()));
            let cells = g.route_cells(&[a, b]).unwrap();
            assert!(cells.len() as f64 <= g.route_cells_bound(&[a, b]));
            for w in cells.windows(2) {
                assert!(w[0].ix.abs_diff(w[1].ix) <= 1 && w[0].iy.abs_diff(w[1].iy) <= 1);
                assert_ne!(w[0], w[1]);
            }
            for &c in &cells {
                let (min, max) = g.cell_square(c);
                assert!(segment_rect_distance(a, b, min, max) < 1e-9, "{c:?}");
            }
            for k in 0..=1000 {
                let t = f64::from(k) / 1000.0;
                let q = Point2::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
                let c = g.nearest_cell(q).unwrap();
                assert!(cells.contains(&c), "{a:?} {b:?}: {q:?} in {c:?}");
            }
        }
    }

    #[test]
    fn a_lone_point_is_its_cell_and_a_nan_is_none() {
        let g = grid();
        assert_eq!(
            g.route_cells(&[Point2::new(0.05, 0.05)]).unwrap(),
            [Cell::new(20, 60)]
        );
        assert!(g.route_cells(&[Point2::new(f64::NAN, 0.0)]).is_none());
    }
}
