//! Occupancy grids: the world cut into square cells at a resolution.
//!
//! Frame: the origin is the world's lower-left corner, `ix` grows with `x`
//! (east) and `iy` grows with `y` (north). Cell `(ix, iy)` covers
//! `[x0 + ix·res, x0 + (ix+1)·res) × [y0 + iy·res, y0 + (iy+1)·res)`; a
//! point on a cell boundary belongs to the cell above/right of it, and a
//! point on the world's upper edge to the last cell. Boundary tests are
//! snapped to within 1e-9 of a cell so that `0.5 / 0.1` lands on 5, while a
//! landmark 0.16 mm left of a boundary stays left of it.
//!
//! A cell is [`CellState::Free`], [`CellState::Occupied`] (an obstacle
//! overlaps it) or [`CellState::Inflated`] (free, but within the inflation
//! radius of an occupied cell: the planning margin for the robot's size).

mod clearance;
mod movingai;
mod raster;
mod traverse;
mod truth;

use std::fmt;

use crate::error::{Error, Result};
use crate::geometry::Point2;
use crate::world::{
    BYTES_PER_CELL, DEFAULT_MAX_CELLS, GridParams, HARD_MAX_CELLS, InflationShape, MEMORY_CAP,
};
use crate::world::{Bounds, Scene, Shape, World};

pub use self::movingai::{MovingAiMap, parse_movingai_map};
pub use self::truth::{DYNAMIC_BYTES_PER_CELL, MAX_REINFLATION_VISITS, Truth, reinflation_visits};

/// The 8 moves between cells as (dx, dy): E, W, N, S, then NE, NW, SE, SW.
/// Every planner iterates them in this order (determinism); the diagonals
/// come last.
pub const MOVES: [(i32, i32); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (-1, 1),
    (1, -1),
    (-1, -1),
];

/// The columns and rows of a grid of `resolution` over `bounds` (as
/// floating point: a count past `u32` is refused by its caller).
pub fn grid_size(bounds: &Bounds, resolution: f64) -> (f64, f64) {
    bounds.grid_size(resolution)
}

/// The most cells the obstacles of one grid may fill in all (overlaps
/// counted each time): ten times the default cell cap.
pub const MAX_FILL_CELLS: f64 = 2.5e8;

/// The cells `shape`'s bounding box spans at `res` m cells, at most the
/// grid's `w` x `h`.
fn shape_cells_estimate(shape: &Shape, res: f64, w: f64, h: f64) -> f64 {
    let (nx, ny) = shape_span(shape, res);
    nx.min(w) * ny.min(h)
}

/// The columns and rows `shape`'s bounding box may span at `res` m cells
/// (a point: one).
fn shape_span(shape: &Shape, res: f64) -> (f64, f64) {
    let (dx, dy) = match *shape {
        Shape::Point { .. } => (0.0, 0.0),
        Shape::Circle { radius, .. } => (2.0 * radius, 2.0 * radius),
        Shape::Rect { min, max } => (max.x - min.x, max.y - min.y),
    };
    ((dx / res).ceil() + 1.0, (dy / res).ceil() + 1.0)
}

/// The error for a grid of `w` x `h` cells of `resolution` m over `cap`,
/// with what to do about it: coarsen, or raise `max_cells` up to the memory
/// cap.
fn too_large(w: f64, h: f64, resolution: f64, cap: u64) -> Error {
    let gib = MEMORY_CAP >> 30;
    let advice = if cap >= HARD_MAX_CELLS {
        format!(
            "that is the most gridnav's memory cap allows ({gib} GiB at {BYTES_PER_CELL} bytes a cell for the grids and the search buffers): coarsen the resolution"
        )
    } else {
        format!(
            "coarsen the resolution, or raise the grid's `max_cells` (up to {HARD_MAX_CELLS}: {gib} GiB at {BYTES_PER_CELL} bytes a cell)"
        )
    };
    Error::GridTooLarge {
        width: w,
        height: h,
        resolution,
        cells: w * h,
        cap,
        advice,
    }
}

/// A grid cell by its indices. Only the grid converts cells to points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Cell {
    /// Column, from the west edge.
    pub ix: u32,
    /// Row, from the south edge.
    pub iy: u32,
}

impl Cell {
    /// A cell from its column and row.
    pub const fn new(ix: u32, iy: u32) -> Self {
        Cell { ix, iy }
    }
}

impl fmt::Display for Cell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}, {}]", self.ix, self.iy)
    }
}

/// What a cell holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum CellState {
    /// Nothing there.
    Free = 0,
    /// Free, but within the inflation radius of an occupied cell.
    Inflated = 1,
    /// An obstacle overlaps the cell.
    Occupied = 2,
}

impl CellState {
    /// The lower-case name used in CSV files.
    pub fn as_str(self) -> &'static str {
        match self {
            CellState::Free => "free",
            CellState::Inflated => "inflated",
            CellState::Occupied => "occupied",
        }
    }
}

pub(crate) use crate::geometry::snap;

/// A rectangular grid of cells in the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    origin: Point2,
    resolution: f64,
    width: u32,
    height: u32,
    cells: Vec<CellState>,
}

impl OccupancyGrid {
    /// An all-free grid of `width` x `height` cells of side `resolution` m
    /// whose lower-left corner is `origin`.
    ///
    /// # Errors
    /// [`Error::Argument`] for a resolution that is not finite and > 0, or
    /// an empty grid; [`Error::GridTooLarge`] past `max_cells`.
    pub fn new(
        origin: Point2,
        resolution: f64,
        width: u32,
        height: u32,
        max_cells: u64,
    ) -> Result<Self> {
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(Error::argument(
                "resolution",
                resolution,
                "a cell size > 0 m",
            ));
        }
        if width == 0 || height == 0 {
            return Err(Error::argument(
                "grid size",
                format!("{width} x {height}"),
                "at least one cell",
            ));
        }
        let cells = u64::from(width) * u64::from(height);
        // Planners index the grid with a one-cell border in 32 bits.
        let max_cells = max_cells.min(HARD_MAX_CELLS);
        let padded = (u64::from(width) + 2) * (u64::from(height) + 2);
        if cells > max_cells || padded > u64::from(u32::MAX) {
            return Err(too_large(
                f64::from(width),
                f64::from(height),
                resolution,
                max_cells,
            ));
        }
        Ok(OccupancyGrid {
            origin,
            resolution,
            width,
            height,
            cells: vec![CellState::Free; cells as usize],
        })
    }

    /// Rasterizes the obstacles present at the start at `params` and inflates them.
    ///
    /// The grid covers the bounds; when the bounds are not a whole number of
    /// cells the last column and row reach past the upper edge.
    ///
    /// # Errors
    /// [`Error::Argument`] for a bad resolution or inflation,
    /// [`Error::GridTooLarge`] when the grid would exceed `params.max_cells`.
    ///
    /// ```
    /// use gridnav::{OccupancyGrid, World, grid::CellState};
    /// let world = World::ds1();
    /// let coarse = OccupancyGrid::from_world(&world, &world.grid("coarse").unwrap().params).unwrap();
    /// assert_eq!((coarse.width(), coarse.height()), (7, 12));
    /// assert_eq!(coarse.count(CellState::Occupied), 15);
    /// ```
    pub fn from_world(world: &World, params: &GridParams) -> Result<Self> {
        let present = world
            .obstacles
            .iter()
            .filter(|o| o.present)
            .map(|o| &o.shape);
        OccupancyGrid::from_shapes(&world.bounds, present, params)
    }

    /// A grid of the same size with only `occupied` marked, inflated as
    /// `params` says (its resolution is this grid's): what a robot that
    /// observed those obstacle cells plans on.
    #[must_use]
    pub fn with_obstacles(&self, occupied: &[Cell], params: &GridParams) -> OccupancyGrid {
        let mut g = self.clone();
        g.cells.fill(CellState::Free);
        for &c in occupied {
            g.set(c, CellState::Occupied);
        }
        g.inflate(params);
        g
    }

    /// Inflates the occupied cells (and the bounds, when `params` says so)
    /// by `params`' radius and shape.
    fn inflate(&mut self, params: &GridParams) {
        raster::inflate(self, self.radius_cells(params), params.inflation_shape);
        if params.inflate_bounds {
            let band = self.bounds_band(params);
            for iy in 0..self.height {
                for ix in 0..self.width {
                    let c = Cell::new(ix, iy);
                    if self.near_bounds(c, band) && self.state(c) == CellState::Free {
                        self.set(c, CellState::Inflated);
                    }
                }
            }
        }
    }

    /// How many cells in from the bounds `params`' inflation reaches: the
    /// centre of the k-th cell in (from 0) is k + 1/2 cell sides from the
    /// wall, so the band is the cells whose centre is closer than the
    /// radius, the same for both shapes.
    fn bounds_band(&self, params: &GridParams) -> u32 {
        (snap(self.radius_cells(params) - 0.5).ceil()).max(0.0) as u32
    }

    /// `params`' inflation radius in cell sides, clamped to the grid's
    /// diagonal: no two cells are farther apart, so the clamp is exact and
    /// a radius of 1e308 m inflates what the diagonal does.
    fn radius_cells(&self, params: &GridParams) -> f64 {
        radius_cells(
            params.inflation,
            self.resolution,
            f64::from(self.width),
            f64::from(self.height),
        )
    }

    /// Whether `c` lies in the `band` cells next to the bounds.
    fn near_bounds(&self, c: Cell, band: u32) -> bool {
        c.ix < band || c.iy < band || c.ix + band >= self.width || c.iy + band >= self.height
    }

    /// Keeps `self` equal to `observed.with_obstacles(<observed's occupied
    /// cells>, params)` after the cells `changed` of `observed` changed.
    /// `observed` holds free and occupied cells and has `self`'s size.
    ///
    /// The grid is cut into square tiles of [`reinflation_tile`] cells a
    /// side (at least the kernel's width); every tile within the inflation
    /// radius of a changed cell is redone whole by the full inflation's
    /// O(cells) passes over the tile grown by the radius. Memory: the list
    /// of tiles (at most four a changed cell) and one grown tile, at most
    /// `(3 · tile)²` cells, whatever the grid's size and the radius. Work:
    /// at most nine cells visited per cell of the tiles redone.
    pub fn reinflate_around(
        &mut self,
        observed: &OccupancyGrid,
        changed: &[Cell],
        params: &GridParams,
    ) {
        let radius = self.radius_cells(params);
        let half = raster::kernel(radius, params.inflation_shape);
        let k = half.len().saturating_sub(1) as u32;
        let (w, h) = (self.width, self.height);
        let band = self.bounds_band(params);
        let tile = reinflation_tile(k);
        let tiles = self.tiles_near(changed, k, tile);
        let mut g = OccupancyGrid {
            origin: self.origin,
            resolution: self.resolution,
            width: 0,
            height: 0,
            cells: Vec::new(),
        };
        for (ty, tx) in tiles {
            // The tile, and the tile grown by the kernel (clipped).
            let (qx0, qy0) = (tx * tile, ty * tile);
            let (qx1, qy1) = ((qx0 + tile).min(w), (qy0 + tile).min(h));
            let (sx0, sy0) = (qx0.saturating_sub(k), qy0.saturating_sub(k));
            let (sx1, sy1) = ((qx1 + k).min(w), (qy1 + k).min(h));
            let (sw, sh) = (sx1 - sx0, sy1 - sy0);
            g.width = sw;
            g.height = sh;
            g.cells.clear();
            // `observed` holds free and occupied cells only.
            for y in sy0..sy1 {
                let row = (y * w) as usize;
                g.cells
                    .extend_from_slice(&observed.cells[row + sx0 as usize..row + sx1 as usize]);
            }
            raster::inflate(&mut g, radius, params.inflation_shape);
            for y in qy0..qy1 {
                for x in qx0..qx1 {
                    let q = Cell::new(x, y);
                    let mut state = g.cells[((y - sy0) * sw + (x - sx0)) as usize];
                    if state == CellState::Free
                        && params.inflate_bounds
                        && self.near_bounds(q, band)
                    {
                        state = CellState::Inflated;
                    }
                    self.set(q, state);
                }
            }
        }
    }

    /// The tiles of side `tile` (row, column; sorted, each once) within `k`
    /// cells of a `changed` cell.
    fn tiles_near(&self, changed: &[Cell], k: u32, tile: u32) -> Vec<(u32, u32)> {
        let (w, h) = (self.width, self.height);
        let mut tiles: Vec<(u32, u32)> = Vec::new();
        for c in changed {
            let (x0, x1) = (c.ix.saturating_sub(k) / tile, (c.ix + k).min(w - 1) / tile);
            let (y0, y1) = (c.iy.saturating_sub(k) / tile, (c.iy + k).min(h - 1) / tile);
            for ty in y0..=y1 {
                for tx in x0..=x1 {
                    tiles.push((ty, tx));
                }
            }
        }
        tiles.sort_unstable();
        tiles.dedup();
        tiles
    }

    /// The cells `shape` occupies on this grid (without inflation), row by
    /// row.
    pub fn shape_cells(&self, shape: &Shape) -> Vec<Cell> {
        let mut cells = Vec::new();
        raster::shape_cells(self, shape, |c| cells.push(c));
        cells
    }

    /// Rasterizes the obstacles of `scene` as they are now.
    ///
    /// # Errors
    /// As [`OccupancyGrid::from_world`].
    pub fn from_scene(world: &World, scene: &Scene, params: &GridParams) -> Result<Self> {
        OccupancyGrid::from_shapes(&world.bounds, scene.shapes(), params)
    }

    /// Rasterizes `shapes` over `bounds` at `params` and inflates them.
    ///
    /// # Errors
    /// As [`OccupancyGrid::from_world`].
    pub fn from_shapes<'a>(
        bounds: &Bounds,
        shapes: impl Iterator<Item = &'a Shape>,
        params: &GridParams,
    ) -> Result<Self> {
        params.validate()?;
        let res = params.resolution;
        let b = *bounds;
        let side = b.width().min(b.height());
        if res > side / 2.0 {
            return Err(Error::argument(
                "resolution",
                crate::error::shown(res),
                format!(
                    "a cell size of at most half the world's smaller side ({} m), so that the grid has at least 2 x 2 cells",
                    side / 2.0
                ),
            ));
        }
        let (w, h) = grid_size(&b, res);
        let cap = params.max_cells.min(HARD_MAX_CELLS);
        if w * h > cap as f64 {
            return Err(too_large(w, h, res, cap));
        }
        let shapes: Vec<&Shape> = shapes.collect();
        check_fill_work(&shapes, res, (w, h))?;
        let mut grid = OccupancyGrid::new(b.min, res, w as u32, h as u32, cap)?;
        for shape in shapes {
            raster::fill_shape(&mut grid, shape);
        }
        // A grid whose obstacles fill every cell is planned on (each plan
        // an outcome: blocked); one the inflation alone fills is refused.
        let free_before = grid.count(CellState::Free);
        grid.inflate(params);
        if params.inflation > 0.0 && free_before > 0 && grid.count(CellState::Free) == 0 {
            return Err(Error::argument(
                "inflation",
                crate::error::shown(params.inflation),
                format!(
                    "a radius that leaves some cell free: at {} m it covers every free cell of the {} x {} grid",
                    crate::error::shown(params.inflation),
                    grid.width,
                    grid.height
                ),
            ));
        }
        Ok(grid)
    }

    /// Columns.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Cell side, m.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// Lower-left corner of cell `[0, 0]`, m.
    pub fn origin(&self) -> Point2 {
        self.origin
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether the grid has no cells (never, for a constructed grid).
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Whether `cell` lies in the grid.
    pub fn contains(&self, cell: Cell) -> bool {
        cell.ix < self.width && cell.iy < self.height
    }

    /// Row-major index of `cell` (`iy * width + ix`). `cell` must be in the grid.
    pub fn index(&self, cell: Cell) -> usize {
        debug_assert!(self.contains(cell));
        cell.iy as usize * self.width as usize + cell.ix as usize
    }

    /// The cell at row-major `index`.
    pub fn cell_at(&self, index: usize) -> Cell {
        let w = self.width as usize;
        Cell::new((index % w) as u32, (index / w) as u32)
    }

    /// The state of `cell`, or `None` outside the grid.
    pub fn get(&self, cell: Cell) -> Option<CellState> {
        self.contains(cell).then(|| self.cells[self.index(cell)])
    }

    /// The state of `cell`, which must be in the grid.
    ///
    /// # Panics
    /// When `cell` is outside the grid.
    pub fn state(&self, cell: Cell) -> CellState {
        self.cells[self.index(cell)]
    }

    /// Sets the state of `cell` (ignored outside the grid).
    pub fn set(&mut self, cell: Cell, state: CellState) {
        if self.contains(cell) {
            let i = self.index(cell);
            self.cells[i] = state;
        }
    }

    /// All states, row-major from the south-west cell.
    pub fn states(&self) -> &[CellState] {
        &self.cells
    }

    /// How many cells are in `state`.
    pub fn count(&self, state: CellState) -> usize {
        self.cells.iter().filter(|&&s| s == state).count()
    }

    /// The cell that contains `p`, or `None` outside the grid. A point on
    /// the grid's upper edge belongs to the last cell.
    ///
    /// ```
    /// use gridnav::{OccupancyGrid, Point2, grid::Cell};
    /// let g = OccupancyGrid::new(Point2::new(-2.0, -6.0), 0.1, 70, 120, 1 << 20).unwrap();
    /// // 0.5 m east of -2 is exactly the boundary of column 25.
    /// assert_eq!(g.cell_of(Point2::new(0.5, -1.5)), Some(Cell::new(25, 45)));
    /// // A landmark 0.16 mm left of x = -1 stays in column 9.
    /// assert_eq!(g.cell_of(Point2::new(-1.00015496, 0.1745)).unwrap().ix, 9);
    /// ```
    pub fn cell_of(&self, p: Point2) -> Option<Cell> {
        let ix = self.axis_index(p.x - self.origin.x, self.width)?;
        let iy = self.axis_index(p.y - self.origin.y, self.height)?;
        Some(Cell::new(ix, iy))
    }

    /// The cell containing `p`, or for a point outside the grid the cell
    /// nearest to it (`None` only for a point that is not finite): where a
    /// robot that believes it is a hair past a wall decides from.
    pub fn nearest_cell(&self, p: Point2) -> Option<Cell> {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return None;
        }
        let axis = |offset: f64, n: u32| {
            let q = snap(offset / self.resolution).floor();
            q.clamp(0.0, f64::from(n - 1)) as u32
        };
        Some(Cell::new(
            axis(p.x - self.origin.x, self.width),
            axis(p.y - self.origin.y, self.height),
        ))
    }

    fn axis_index(&self, offset: f64, n: u32) -> Option<u32> {
        let q = snap(offset / self.resolution);
        if !(q >= 0.0 && q <= f64::from(n)) {
            return None;
        }
        Some((q.floor() as u32).min(n - 1))
    }

    /// The 8-neighbours of `cell` that lie in the grid, in [`MOVES`] order.
    pub fn neighbours(&self, cell: Cell) -> impl Iterator<Item = Cell> + '_ {
        MOVES.iter().filter_map(move |&(dx, dy)| {
            let x = cell.ix.checked_add_signed(dx)?;
            let y = cell.iy.checked_add_signed(dy)?;
            let c = Cell::new(x, y);
            self.contains(c).then_some(c)
        })
    }

    /// The centre of `cell`, m.
    pub fn center_of(&self, cell: Cell) -> Point2 {
        Point2::new(
            self.origin.x + (f64::from(cell.ix) + 0.5) * self.resolution,
            self.origin.y + (f64::from(cell.iy) + 0.5) * self.resolution,
        )
    }

    /// The lower-left corner of `cell` (which may be one past the last
    /// column or row), m.
    pub fn cell_min(&self, cell: Cell) -> Point2 {
        Point2::new(
            self.origin.x + f64::from(cell.ix) * self.resolution,
            self.origin.y + f64::from(cell.iy) * self.resolution,
        )
    }
}

/// The cells of a `width` x `height` grid for which `filled` holds, merged
/// into rectangles (lower-left cell, upper-right cell): runs along each row,
/// stacked upward while the next row has exactly the same run; sorted by
/// lower-left row, then column. `None` as soon as there are more than
/// `limit`. Colliders and pictures both draw cells this way.
pub fn merged_runs(
    width: u32,
    height: u32,
    filled: impl Fn(u32, u32) -> bool,
    limit: usize,
) -> Option<Vec<(Cell, Cell)>> {
    let mut done = Vec::new();
    // Open rectangles, sorted by run: (x0, x1, first row).
    let mut open: Vec<(u32, u32, u32)> = Vec::new();
    let mut next: Vec<(u32, u32, u32)> = Vec::new();
    for iy in 0..=height {
        next.clear();
        let mut k = 0;
        let mut ix = 0;
        while iy < height && ix < width {
            if !filled(ix, iy) {
                ix += 1;
                continue;
            }
            let x0 = ix;
            while ix + 1 < width && filled(ix + 1, iy) {
                ix += 1;
            }
            // Close the open runs left of this one; continue an equal one.
            while k < open.len() && (open[k].0, open[k].1) < (x0, ix) {
                let (a, b, y0) = open[k];
                done.push((Cell::new(a, y0), Cell::new(b, iy - 1)));
                k += 1;
            }
            let start = if k < open.len() && (open[k].0, open[k].1) == (x0, ix) {
                k += 1;
                open[k - 1].2
            } else {
                iy
            };
            next.push((x0, ix, start));
            ix += 1;
        }
        for &(a, b, y0) in &open[k..] {
            done.push((Cell::new(a, y0), Cell::new(b, iy - 1)));
        }
        if done.len() + next.len() > limit {
            return None;
        }
        std::mem::swap(&mut open, &mut next);
    }
    done.sort_unstable_by_key(|(a, _)| (a.iy, a.ix));
    Some(done)
}

/// An inflation of `inflation` m in cell sides on a `w` x `h` grid of `res`
/// m cells, clamped to its diagonal (see [`OccupancyGrid::radius_cells`]).
fn radius_cells(inflation: f64, res: f64, w: f64, h: f64) -> f64 {
    (inflation / res).min(w.hypot(h) + 1.0)
}

/// Refuses `shapes` whose filling on a `w` x `h` grid of `res` m cells
/// costs more than [`MAX_FILL_CELLS`]: filling a shape costs its cells (a
/// world of 30 000 overlapping boxes on a fine grid would fill for hours).
fn check_fill_work(shapes: &[&Shape], res: f64, (w, h): (f64, f64)) -> Result<()> {
    let work: f64 = shapes
        .iter()
        .map(|s| shape_cells_estimate(s, res, w, h))
        .sum();
    if work > MAX_FILL_CELLS {
        return Err(Error::argument(
            "obstacles",
            format!(
                "{} shapes covering {} cells",
                shapes.len(),
                crate::error::count(work)
            ),
            format!(
                "at most {} cells filled in all at {res} m cells (coarsen the resolution, or merge overlapping shapes)",
                crate::error::count(MAX_FILL_CELLS)
            ),
        ));
    }
    Ok(())
}

/// The side, in cells, of the tiles [`OccupancyGrid::reinflate_around`]
/// redoes for a kernel reaching `k` cells: the kernel's width (a changed
/// cell's kernel then touches at most 2 x 2 tiles), at least 32.
pub fn reinflation_tile(k: u32) -> u32 {
    k.saturating_mul(2).saturating_add(1).max(32)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(res: f64, w: u32, h: u32) -> OccupancyGrid {
        OccupancyGrid::new(Point2::new(-2.0, -6.0), res, w, h, 1 << 24).unwrap()
    }

    #[test]
    fn reinflate_around_equals_a_full_rebuild_after_every_change() {
        use rand::rngs::StdRng;
        use rand::{RngExt, SeedableRng};
        let mut rng = StdRng::seed_from_u64(7);
        for (inflation, shape, bounds) in [
            (0.3, InflationShape::Square, false),
            (0.3, InflationShape::Disk, true),
            (0.25, InflationShape::Disk, false),
            (0.05, InflationShape::Square, true),
        ] {
            let params = GridParams {
                resolution: 0.1,
                inflation,
                inflation_shape: shape,
                inflate_bounds: bounds,
                ..GridParams::default()
            };
            let mut observed = grid(0.1, 23, 17);
            let mut planning = observed.with_obstacles(&[], &params);
            for _ in 0..300 {
                // A few cells flip, some of them twice.
                let changed: Vec<Cell> = (0..rng.random_range(1..4))
                    .map(|_| Cell::new(rng.random_range(0..23), rng.random_range(0..17)))
                    .collect();
                for &c in &changed {
                    let s = if observed.state(c) == CellState::Occupied {
                        CellState::Free
                    } else {
                        CellState::Occupied
                    };
                    observed.set(c, s);
                }
                planning.reinflate_around(&observed, &changed, &params);
                let occupied: Vec<Cell> = (0..observed.len())
                    .map(|i| observed.cell_at(i))
                    .filter(|&c| observed.state(c) == CellState::Occupied)
                    .collect();
                let full = observed.with_obstacles(&occupied, &params);
                assert_eq!(
                    planning.states(),
                    full.states(),
                    "{inflation} {shape:?} {bounds}"
                );
            }
            assert!(planning.count(CellState::Inflated) > 0 || inflation < 0.1);
        }
    }

    #[test]
    fn cell_of_center_of_round_trips_at_many_resolutions() {
        for &res in &[1.0, 0.5, 0.3, 0.25, 0.1, 0.05, 0.01] {
            let g = grid(res, (7.0 / res) as u32, (12.0 / res) as u32);
            for iy in (0..g.height()).step_by(3) {
                for ix in (0..g.width()).step_by(3) {
                    let c = Cell::new(ix, iy);
                    assert_eq!(g.cell_of(g.center_of(c)), Some(c), "res {res}");
                }
            }
        }
    }

    #[test]
    fn cell_of_boundary_points_belong_to_the_upper_cell() {
        let g = grid(0.1, 70, 120);
        // 2.45 is a cell centre on 0.1; 2.5 a boundary.
        assert_eq!(g.cell_of(Point2::new(2.5, -6.0)), Some(Cell::new(45, 0)));
        assert_eq!(g.cell_of(Point2::new(0.3, 0.0)).unwrap(), Cell::new(23, 60));
    }

    #[test]
    fn cell_of_upper_edge_is_last_cell_and_outside_is_none() {
        let g = grid(1.0, 7, 12);
        assert_eq!(g.cell_of(Point2::new(5.0, 6.0)), Some(Cell::new(6, 11)));
        assert_eq!(g.cell_of(Point2::new(5.01, 0.0)), None);
        assert_eq!(g.cell_of(Point2::new(-2.01, 0.0)), None);
        assert_eq!(g.cell_of(Point2::new(f64::NAN, 0.0)), None);
    }

    #[test]
    fn snap_keeps_sub_millimetre_offsets() {
        assert!((snap(9.998_450_4) - 9.998_450_4).abs() < 1e-12);
        assert!((snap(0.3 / 0.1) - 3.0).abs() < f64::EPSILON);
    }
}
