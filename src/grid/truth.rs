//! The true grid as a run's clock advances: fixed for a world without
//! events, updated from the world's [`Scene`] when an obstacle appears,
//! vanishes or moves. Runs move the robot one cell a step at a nominal
//! speed, so a step of length `l` metres takes `l / speed` seconds and
//! timed events line up with seconds.
//!
//! An update touches only the cells of the obstacles that changed (where
//! each was and where it is now) and the inflation around the cells whose
//! occupancy flipped, whatever the grid's size: each cell counts the
//! obstacles covering it, so overlapping obstacles stay right.

use super::{Cell, CellState, GridParams, OccupancyGrid, raster};
use crate::error::Result;
use crate::world::{Scene, Shape, World};

/// What a changing grid keeps beside the grid itself.
#[derive(Debug, Clone)]
struct Dynamic {
    params: GridParams,
    scene: Scene,
    /// Each obstacle's shape as last rasterized (`None`: absent).
    shapes: Vec<Option<Shape>>,
    /// Per cell, how many present obstacles cover it.
    coverage: Vec<u32>,
    /// The occupied cells alone, without inflation.
    occupied: OccupancyGrid,
}

/// The true grid at the current time.
#[derive(Debug, Clone)]
pub struct Truth {
    dynamic: Option<Box<Dynamic>>,
    grid: OccupancyGrid,
}

impl Truth {
    /// A grid that never changes.
    pub fn fixed(grid: OccupancyGrid) -> Self {
        Truth {
            dynamic: None,
            grid,
        }
    }

    /// The world's grid at time 0, following its events as time advances.
    ///
    /// # Errors
    /// As [`OccupancyGrid::from_world`].
    pub fn of_world(world: &World, params: &GridParams) -> Result<Self> {
        let scene = Scene::new(world);
        let grid = OccupancyGrid::from_scene(world, &scene, params)?;
        if scene.is_static() {
            return Ok(Truth::fixed(grid));
        }
        let mut occupied = grid.clone();
        let mut coverage = vec![0u32; grid.len()];
        let shapes: Vec<Option<Shape>> = (0..scene.len())
            .map(|i| scene.present_shape(i).copied())
            .collect();
        for shape in shapes.iter().flatten() {
            for c in raster::footprint(&grid, shape) {
                coverage[grid.index(c)] += 1;
            }
        }
        for (i, state) in occupied.cells.iter_mut().enumerate() {
            *state = if coverage[i] > 0 {
                CellState::Occupied
            } else {
                CellState::Free
            };
        }
        Ok(Truth {
            dynamic: Some(Box::new(Dynamic {
                params: *params,
                scene,
                shapes,
                coverage,
                occupied,
            })),
            grid,
        })
    }

    /// The grid now.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// The scene behind a changing grid (`None` when the world has no
    /// events).
    pub fn scene(&self) -> Option<&Scene> {
        self.dynamic.as_ref().map(|d| &d.scene)
    }

    /// Whether the grid can change.
    pub fn is_dynamic(&self) -> bool {
        self.dynamic.is_some()
    }

    /// Advances the clock to `t` (s) with the robot on `robot`; returns
    /// whether the grid changed.
    pub fn advance(&mut self, t: f64, robot: Cell) -> bool {
        let Some(d) = self.dynamic.as_deref_mut() else {
            return false;
        };
        let at = self.grid.center_of(robot);
        if !d.scene.advance(t, at) {
            return false;
        }
        let mut touched = Vec::new();
        // Only the obstacles some event changes: not a scan of them all.
        for &i in d.scene.changing() {
            let now = d.scene.present_shape(i).copied();
            if now == d.shapes[i] {
                continue;
            }
            if let Some(old) = &d.shapes[i] {
                for c in raster::footprint(&self.grid, old) {
                    d.coverage[self.grid.index(c)] -= 1;
                    touched.push(c);
                }
            }
            if let Some(new) = &now {
                for c in raster::footprint(&self.grid, new) {
                    d.coverage[self.grid.index(c)] += 1;
                    touched.push(c);
                }
            }
            d.shapes[i] = now;
        }
        touched.sort_unstable_by_key(|c| (c.iy, c.ix));
        touched.dedup();
        // Only the cells whose occupancy flipped change the inflation.
        touched.retain(|&c| {
            let state = if d.coverage[self.grid.index(c)] > 0 {
                CellState::Occupied
            } else {
                CellState::Free
            };
            let flipped = d.occupied.state(c) != state;
            d.occupied.set(c, state);
            flipped
        });
        if touched.is_empty() {
            return false;
        }
        self.grid.reinflate_around(&d.occupied, &touched, &d.params);
        true
    }
}

/// The most cell visits the re-inflation of a world's changing obstacles
/// may cost one plan or run, estimated before it starts
/// ([`reinflation_visits`]): about half a minute of one core (about 3e8
/// visits a second measured; ten moving 2 m boxes estimated at 1.9e10 took
/// 66 s).
pub const MAX_REINFLATION_VISITS: f64 = 1e10;

/// Bytes a cell a changing grid keeps beside the grid: each cell's
/// obstacle count (4) and the occupied cells alone (1).
pub const DYNAMIC_BYTES_PER_CELL: u64 = 5;

/// An upper estimate of the cells [`OccupancyGrid::reinflate_around`]
/// visits over a plan or run on `world`'s grid at `params` whose clock
/// advances every `interval` s for at most `horizon` s (`None`: until the
/// motions end): each appearing or vanishing obstacle redoes the tiles
/// within the inflation radius of its bounding box once, and a moving
/// obstacle those of where it was and where it is at every advance while
/// it moves. Each tile redone visits its tile grown by the radius.
pub fn reinflation_visits(
    world: &World,
    params: &GridParams,
    interval: f64,
    horizon: Option<f64>,
) -> f64 {
    if world.events.is_empty() || !(params.resolution > 0.0 && interval > 0.0) {
        return 0.0;
    }
    let res = params.resolution;
    let (w, h) = super::grid_size(&world.bounds, res);
    let half = raster::kernel(
        super::radius_cells(params.inflation, res, w, h),
        params.inflation_shape,
    );
    let k = half.len().saturating_sub(1) as f64;
    let tile = f64::from(super::reinflation_tile(k as u32));
    // The tiles an extent of `n` cells touches on a side of `side` cells,
    // and the cells each of them visits on that side.
    let tiles = |n: f64, side: f64| (((n + 2.0 * k) / tile).ceil() + 1.0).min((side / tile).ceil());
    let grown = |side: f64| (tile + 2.0 * k).min(side);
    let redo = |shape: &Shape| {
        let (nx, ny) = super::shape_span(shape, res);
        tiles(nx, w) * tiles(ny, h) * grown(w) * grown(h)
    };
    let mut visits = 0.0;
    for e in &world.events {
        let shape = &world.obstacles[e.obstacle].shape;
        visits += match &e.action {
            crate::world::EventAction::Appear | crate::world::EventAction::Vanish => redo(shape),
            crate::world::EventAction::Move { waypoints, speed } => {
                let mut at = shape.anchor();
                let mut length = 0.0;
                for &p in waypoints {
                    length += at.distance(p);
                    at = p;
                }
                let moving = horizon.map_or(length / speed, |t| t.min(length / speed));
                2.0 * redo(shape) * ((moving / interval).ceil() + 1.0)
            }
        };
    }
    visits
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::World;

    /// At every step of the shipped dynamic worlds' events (appear, move,
    /// vanish; timed and triggered) the updated grid is the grid rasterized
    /// from scratch.
    #[test]
    fn updates_equal_rasterizing_again() {
        for (text, name) in [
            (include_str!("../../worlds/ds1-dynamic.toml"), "ds1-dynamic"),
            (include_str!("../../worlds/door.toml"), "door"),
            (include_str!("../../worlds/corridor.toml"), "corridor"),
        ] {
            let world = World::from_toml_str(text, name).unwrap();
            check(&world);
        }
    }

    fn check(world: &World) {
        // The robot walks the bounds' diagonal, so triggers fire.
        let (lo, hi) = (world.bounds.min, world.bounds.max);
        for grid in &world.grids {
            let mut truth = Truth::of_world(world, &grid.params).unwrap();
            let mut scene = Scene::new(world);
            let mut changes = 0;
            for k in 1..=400 {
                let t = f64::from(k) * 0.1;
                let f = f64::from(k) / 400.0;
                let at = crate::geometry::Point2::new(
                    lo.x + (hi.x - lo.x) * f,
                    lo.y + (hi.y - lo.y) * f,
                );
                let robot = truth.grid().cell_of(at).unwrap_or(Cell::new(0, 0));
                let changed = truth.advance(t, robot);
                scene.advance(t, truth.grid().center_of(robot));
                let again = OccupancyGrid::from_scene(world, &scene, &grid.params).unwrap();
                assert!(*truth.grid() == again, "{} at {t} s", grid.name);
                changes += usize::from(changed);
            }
            assert!(changes > 0, "{}: nothing changed", grid.name);
        }
    }
}
