//! Sensing by ray casts in the physics world, for plan-while-drive's
//! sensing planners.

use super::Body;
use crate::geometry::Point2;
use crate::grid::{Cell, CellState, OccupancyGrid};

/// Updates `seen` (occupied or free cells, uninflated) with what `body`
/// senses from where it is: every cell within `range` cell sides of `here`
/// is probed by a ray to its centre; the cell a ray hits is occupied, a cell
/// whose ray reaches its centre is free, and occluded cells keep what was
/// last observed. Returns the cells whose state changed (a few may have
/// changed back).
pub(super) fn sense_by_rays<B: Body + ?Sized>(
    body: &B,
    seen: &mut OccupancyGrid,
    here: Cell,
    range: f64,
) -> Vec<Cell> {
    let from = body.pose().point();
    let reach = range.floor() as i64;
    let r2 = range * range + 1e-9;
    let mut hits = Vec::new();
    let mut changed = Vec::new();
    for dy in -reach..=reach {
        for dx in -reach..=reach {
            if (dx * dx + dy * dy) as f64 > r2 || (dx, dy) == (0, 0) {
                continue;
            }
            let (Ok(ix), Ok(iy)) = (
                u32::try_from(i64::from(here.ix) + dx),
                u32::try_from(i64::from(here.iy) + dy),
            ) else {
                continue;
            };
            let c = Cell::new(ix, iy);
            if !seen.contains(c) {
                continue;
            }
            match body.ray_hit(from, seen.center_of(c)) {
                Some(hit) => {
                    // A hair past the surface, into the obstacle.
                    let (ux, uy) = (hit.x - from.x, hit.y - from.y);
                    let n = ux.hypot(uy).max(1e-12);
                    let inside = Point2::new(hit.x + ux / n * 1e-4, hit.y + uy / n * 1e-4);
                    if let Some(h) = seen.cell_of(inside) {
                        hits.push(h);
                    }
                }
                None => {
                    if seen.state(c) != CellState::Free {
                        seen.set(c, CellState::Free);
                        changed.push(c);
                    }
                }
            }
        }
    }
    for h in hits {
        if seen.state(h) != CellState::Occupied {
            seen.set(h, CellState::Occupied);
            changed.push(h);
        }
    }
    changed
}
