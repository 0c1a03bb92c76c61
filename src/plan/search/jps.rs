//! Jump point search under `octile` without corner cutting (Harabor and
//! Grastien, "Online Graph Pruning for Pathfinding on Grid Maps", AAAI
//! 2011; the no-corner-cutting rules and block-based jumps of "Improving
//! Jump Point Search", ICAPS 2014).
//!
//! A* over jump points: from a jump point the search expands only the
//! canonical directions (a straight move keeps its direction and turns only
//! toward a forced neighbour; a diagonal move keeps its direction and its
//! two straight parts), and a jump runs on in its direction until it finds
//! the next jump point: the goal, a cell with a forced neighbour (straight
//! moves), or a cell whose straight parts find one (diagonal moves). Under
//! no corner cutting a diagonal step needs both side cells free, and
//! forced neighbours arise only in straight moves: moving east into a
//! cell, the cell north of it is forced when it is free and the cell
//! north-west is blocked (the only short way there is through this cell),
//! and so is the north-east diagonal; likewise south and for each
//! direction. Jump points are expanded back to cells for the path, each
//! leg straight or diagonal.
//!
//! Straight jumps scan 64 cells at a time ([`BitRows`]: the blocked bits
//! row by row, and a transposed copy for columns). Costs are exact
//! integers (a straight step `UNIT`, a diagonal `DIAGONAL`, their ratio a
//! convergent of √2 off by 5·10⁻¹⁴, so costs of up to a million diagonals
//! compare as the real ones), and the path's cost is `a + b·√2` from its
//! straight and diagonal step counts, the very `f64` that A* reports for
//! the same optimal cost. The open list is a radix heap keyed by f (which
//! never decreases: the octile heuristic is consistent in the integer
//! units too), last in, first out among equal f. `expanded` counts jump points expanded; `scanned` the cells the
//! jumps looked at.

use std::f64::consts::SQRT_2;
use std::time::Instant;

use super::bit_rows::BitRows;
use super::radix_heap::RadixHeap;
use crate::grid::{Cell, MOVES, OccupancyGrid};
use crate::plan::{CostModel, SearchStats};

/// A straight step's cost in integer units.
const UNIT: i64 = 2_744_210;
/// A diagonal step's: `DIAGONAL / UNIT` is the convergent 3880899/2744210 of √2.
const DIAGONAL: i64 = 3_880_899;
/// The g of a cell this query has not reached.
const UNSEEN: i64 = i64::MAX;

/// The index in [`MOVES`] of the move `(dx, dy)`.
const fn move_index(dx: isize, dy: isize) -> usize {
    match (dx, dy) {
        (1, 0) => 0,
        (-1, 0) => 1,
        (0, 1) => 2,
        (0, -1) => 3,
        (1, 1) => 4,
        (-1, 1) => 5,
        (1, -1) => 6,
        _ => 7,
    }
}

/// The octile distance between two padded cells, in integer units.
#[inline]
fn octile(dx: usize, dy: usize) -> i64 {
    let (long, short) = (dx.max(dy) as i64, dx.min(dy) as i64);
    long * UNIT + short * (DIAGONAL - UNIT)
}

/// The jumps of one query: the bits, the goal and the cells looked at.
struct Jumps<'a> {
    rows: &'a BitRows,
    cols: &'a BitRows,
    /// The goal's padded column and row.
    goal: (usize, usize),
    scanned: u64,
}

impl Jumps<'_> {
    /// A straight jump from padded `(x, y)` along a row (`vertical`: a
    /// column) toward larger (`up`) or smaller coordinates: the position
    /// along the line of the next jump point, if any.
    #[inline]
    fn straight(&mut self, x: usize, y: usize, vertical: bool, up: bool) -> Option<usize> {
        let (bits, lane, from, goal_lane, goal_at) = if vertical {
            (self.cols, x, y, self.goal.0, self.goal.1)
        } else {
            (self.rows, y, x, self.goal.1, self.goal.0)
        };
        let stop = if up {
            bits.scan_up(lane, from)
        } else {
            bits.scan_down(lane, from)
        };
        if goal_lane == lane {
            // The goal before the stop (or on it, when it is free).
            let (near, far) = if up { (from, stop.at) } else { (stop.at, from) };
            let inside = goal_at > near.min(far) && goal_at < near.max(far);
            if inside || (stop.forced && goal_at == stop.at) {
                self.scanned += goal_at.abs_diff(from) as u64;
                return Some(goal_at);
            }
        }
        self.scanned += stop.at.abs_diff(from) as u64;
        stop.forced.then_some(stop.at)
    }
}

/// The canonical directions out of jump point `(x, y)` entered by
/// `(dx, dy)` (each -1, 0 or 1; both 0 at the start), as a mask over
/// [`MOVES`]: the start's all 8; a diagonal's own and its two straight
/// parts; a straight move's own, and toward each side whose cell is free
/// while the side cell one step back is blocked (the forced neighbour),
/// that side's straight and diagonal move.
#[inline]
fn directions(rows: &BitRows, (x, y): (usize, usize), (dx, dy): (isize, isize)) -> u8 {
    let blocked = |x: usize, y: usize| rows.blocked(x, y);
    let bit = |dx, dy| 1u8 << move_index(dx, dy);
    match (dx, dy) {
        (0, 0) => u8::MAX,
        (_, 0) => {
            let back = x.wrapping_add_signed(-dx);
            let mut m = bit(dx, 0);
            for s in [1, -1] {
                let side = y.wrapping_add_signed(s);
                if blocked(back, side) && !blocked(x, side) {
                    m |= bit(0, s) | bit(dx, s);
                }
            }
            m
        }
        (0, _) => {
            let back = y.wrapping_add_signed(-dy);
            let mut m = bit(0, dy);
            for s in [1, -1] {
                let side = x.wrapping_add_signed(s);
                if blocked(side, back) && !blocked(side, y) {
                    m |= bit(s, 0) | bit(s, dy);
                }
            }
            m
        }
        _ => bit(dx, 0) | bit(0, dy) | bit(dx, dy),
    }
}

/// The search state of one query: g and parents, the open list, the
/// counts.
struct Frontier<'a> {
    g: &'a mut [i64],
    parent: &'a mut [u32],
    touched: &'a mut Vec<u32>,
    open: &'a mut RadixHeap,
    /// The expanded jump points, when recorded.
    expanded: Option<&'a mut Vec<u32>>,
    stride: usize,
    goal: (usize, usize),
    pushes: u64,
    /// Jump points expanded.
    count: u64,
}

impl Frontier<'_> {
    /// Lowers padded cell `v`'s g to `g` through jump point `from`, when
    /// that improves it; returns whether it did.
    #[inline]
    fn lower(&mut self, v: usize, g: i64, from: usize) -> bool {
        let old = self.g[v];
        if g >= old {
            return false;
        }
        if old == UNSEEN {
            self.touched.push(v as u32);
        }
        self.g[v] = g;
        self.parent[v] = from as u32;
        true
    }

    /// [`Frontier::lower`], and on an improvement the open list entry.
    #[inline]
    fn relax(&mut self, v: usize, g: i64, from: usize) {
        if self.lower(v, g, from) {
            let (x, y) = (v % self.stride, v / self.stride);
            let h = octile(x.abs_diff(self.goal.0), y.abs_diff(self.goal.1));
            self.open.push((g + h) as u64, v as u32);
            self.pushes += 1;
        }
    }

    /// Counts (and records) jump point `u` expanded.
    #[inline]
    fn expand(&mut self, u: usize) {
        self.count += 1;
        if let Some(r) = self.expanded.as_deref_mut() {
            r.push(u as u32);
        }
    }

    /// The next jump point to expand, closed (its g's sign bit set).
    #[inline]
    fn pop(&mut self) -> Option<usize> {
        loop {
            let u = self.open.pop()?.1 as usize;
            if self.g[u] >= 0 {
                self.g[u] |= i64::MIN;
                self.expand(u);
                return Some(u);
            }
        }
    }
}

/// The diagonal jump from jump point `u` (its g `gu`) by `(dx, dy)`. A
/// cell on the diagonal whose straight parts find jump points is a jump
/// point itself, but it is not queued: it is expanded on the spot (Harabor
/// and Grastien 2014's pruning of intermediate jump points), its g set and
/// the straight parts' jump points relaxed through it, and the diagonal
/// runs on from it, unless an earlier path reached it no dearer (then that
/// path's expansion covers what lies beyond). The goal on the diagonal is
/// queued.
#[inline]
fn diagonal(
    jumps: &mut Jumps,
    open: &mut Frontier,
    (u, gu): (usize, i64),
    (dx, dy): (isize, isize),
) {
    let stride = open.stride;
    let (mut x, mut y) = (u % stride, u / stride);
    let (mut from, mut g0, mut steps) = (u, gu, 0i64);
    loop {
        let (nx, ny) = (x.wrapping_add_signed(dx), y.wrapping_add_signed(dy));
        // No corner cutting: both side cells free.
        if jumps.rows.blocked(nx, ny) || jumps.rows.blocked(nx, y) || jumps.rows.blocked(x, ny) {
            return;
        }
        (x, y) = (nx, ny);
        steps += 1;
        jumps.scanned += 1;
        let c = y * stride + x;
        let gc = g0 + steps * DIAGONAL;
        if (x, y) == jumps.goal {
            open.relax(c, gc, from);
            return;
        }
        let across = jumps.straight(x, y, false, dx > 0);
        let along = jumps.straight(x, y, true, dy > 0);
        if across.is_none() && along.is_none() {
            continue;
        }
        if !open.lower(c, gc, from) {
            return;
        }
        open.expand(c);
        if let Some(at) = across {
            open.relax(y * stride + at, gc + at.abs_diff(x) as i64 * UNIT, c);
        }
        if let Some(at) = along {
            open.relax(at * stride + x, gc + at.abs_diff(y) as i64 * UNIT, c);
        }
        (from, g0, steps) = (c, gc, 0);
    }
}

/// A reusable jump point search planner for one grid under `octile`.
///
/// ```
/// use gridnav::{OccupancyGrid, Point2, grid::{Cell, CellState}, plan::Jps};
/// let mut grid = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 8, 5, 1 << 20).unwrap();
/// for iy in 0..4 {
///     grid.set(Cell::new(4, iy), CellState::Occupied);
/// }
/// let mut jps = Jps::new(&grid);
/// let (cost, stats) = jps.search(Cell::new(0, 0), Cell::new(7, 0));
/// // Over the wall's top, never cutting its corners: 5 straight and 5
/// // diagonal moves, every cell of them in the path.
/// assert!((cost.unwrap() - 5.0 * (1.0 + 2f64.sqrt())).abs() < 1e-9);
/// let mut path = Vec::new();
/// assert!(jps.write_path(&mut path));
/// assert_eq!(path.len(), 11);
/// assert!(stats.expanded < 8 && stats.scanned > 0);
/// ```
pub struct Jps {
    width: usize,
    height: usize,
    /// Padded row length (`width + 2`).
    stride: usize,
    rows: BitRows,
    cols: BitRows,
    /// Per padded cell: g in integer units; negative once closed (the sign
    /// bit set on it), [`UNSEEN`] when not reached.
    g: Vec<i64>,
    /// Per padded cell: the padded index of the jump point it was reached
    /// from (the start: itself).
    parent: Vec<u32>,
    /// The cells whose g this query set.
    touched: Vec<u32>,
    open: RadixHeap,
    record: bool,
    expanded: Vec<u32>,
    /// The last query's start and goal when the goal was reached.
    reached: Option<(u32, u32)>,
}

impl Jps {
    /// A planner for `grid` under `octile`: occupied and inflated cells are
    /// blocked. Builds the bits and buffers once, O(cells).
    pub fn new(grid: &OccupancyGrid) -> Self {
        let (w, h) = (grid.width() as usize, grid.height() as usize);
        let states = grid.states();
        let blocked = |ix: usize, iy: usize| !CostModel::Octile.passable(states[iy * w + ix]);
        let cells = (w + 2) * (h + 2);
        Jps {
            width: w,
            height: h,
            stride: w + 2,
            rows: BitRows::new(w, h, blocked),
            cols: BitRows::new(h, w, |iy, ix| blocked(ix, iy)),
            g: vec![UNSEEN; cells],
            parent: vec![0; cells],
            touched: Vec::new(),
            open: RadixHeap::default(),
            record: false,
            expanded: Vec::new(),
            reached: None,
        }
    }

    /// Whether later searches record the expanded jump points, in order.
    pub fn set_record_expanded(&mut self, record: bool) {
        self.record = record;
    }

    /// Bytes of the per-cell buffers: g 8 and parent 4 a padded cell, the
    /// bits (a row copy and a column copy, 2 bits a cell), and what the
    /// touched list and the open list hold (O(jump points)).
    pub fn buffer_bytes(&self) -> usize {
        self.rows.bytes()
            + self.cols.bytes()
            + self.g.len() * std::mem::size_of::<i64>()
            + self.parent.len() * std::mem::size_of::<u32>()
            + self.touched.capacity() * std::mem::size_of::<u32>()
            + self.expanded.capacity() * std::mem::size_of::<u32>()
            + self.open.capacity() * std::mem::size_of::<(u64, u32)>()
    }

    /// The padded index of `c`, if it is in the grid.
    fn padded(&self, c: Cell) -> Option<usize> {
        ((c.ix as usize) < self.width && (c.iy as usize) < self.height)
            .then(|| (c.iy as usize + 1) * self.stride + c.ix as usize + 1)
    }

    /// The padded column and row of padded index `p`.
    #[inline]
    fn xy(&self, p: usize) -> (usize, usize) {
        (p % self.stride, p / self.stride)
    }

    fn unpadded(&self, p: usize) -> Cell {
        let (x, y) = self.xy(p);
        Cell::new((x - 1) as u32, (y - 1) as u32)
    }

    /// Forgets the last query: O(cells it touched).
    fn begin(&mut self) {
        for &c in &self.touched {
            self.g[c as usize] = UNSEEN;
        }
        self.touched.clear();
        self.open.clear();
        self.expanded.clear();
        self.reached = None;
    }

    /// Searches from `start` to `goal`; returns the path cost, or `None`
    /// when no path exists (or an end is outside the grid, or the goal is
    /// blocked), and the statistics. A blocked start is left by the moves
    /// `octile` allows out of it, as [`super::AStar`] does. Allocates
    /// nothing once the buffers have grown; the path is then available
    /// from [`Jps::write_path`].
    pub fn search(&mut self, start: Cell, goal: Cell) -> (Option<f64>, SearchStats) {
        let t0 = Instant::now();
        self.begin();
        let mut stats = SearchStats::default();
        let (Some(s), Some(t)) = (self.padded(start), self.padded(goal)) else {
            return (None, stats);
        };
        let goal_xy = self.xy(t);
        if self.rows.blocked(goal_xy.0, goal_xy.1) {
            stats.elapsed = t0.elapsed();
            return (None, stats);
        }
        let mut jumps = Jumps {
            rows: &self.rows,
            cols: &self.cols,
            goal: goal_xy,
            scanned: 0,
        };
        let mut open = Frontier {
            g: &mut self.g,
            parent: &mut self.parent,
            touched: &mut self.touched,
            open: &mut self.open,
            expanded: self.record.then_some(&mut self.expanded),
            stride: self.stride,
            goal: goal_xy,
            pushes: 0,
            count: 0,
        };
        open.relax(s, 0, s);
        let mut found = false;
        while let Some(u) = open.pop() {
            if u == t {
                found = true;
                break;
            }
            let stride = open.stride;
            let (ux, uy) = (u % stride, u / stride);
            let p = open.parent[u] as usize;
            let (px, py) = (p % stride, p / stride);
            let from = (
                (ux as isize - px as isize).signum(),
                (uy as isize - py as isize).signum(),
            );
            let gu = open.g[u] & i64::MAX;
            let mut dirs = directions(jumps.rows, (ux, uy), from);
            while dirs != 0 {
                let k = dirs.trailing_zeros() as usize;
                dirs &= dirs - 1;
                let (dx, dy) = (MOVES[k].0 as isize, MOVES[k].1 as isize);
                if dx != 0 && dy != 0 {
                    diagonal(&mut jumps, &mut open, (u, gu), (dx, dy));
                    continue;
                }
                let vertical = dx == 0;
                if let Some(at) = jumps.straight(ux, uy, vertical, dx + dy > 0) {
                    let (v, steps) = if vertical {
                        (at * stride + ux, at.abs_diff(uy))
                    } else {
                        (uy * stride + at, at.abs_diff(ux))
                    };
                    open.relax(v, gu + steps as i64 * UNIT, u);
                }
            }
        }
        stats.expanded = open.count;
        stats.pushes = open.pushes;
        stats.scanned = jumps.scanned;
        let cost = found.then(|| {
            self.reached = Some((s as u32, t as u32));
            self.path_cost()
        });
        stats.elapsed = t0.elapsed();
        (cost, stats)
    }

    /// The reached goal's cost `a + b·√2` from the straight and diagonal
    /// steps of its legs.
    fn path_cost(&self) -> f64 {
        let Some((s, t)) = self.reached else {
            return f64::INFINITY;
        };
        let (mut straight, mut diagonal) = (0u64, 0u64);
        let mut p = t as usize;
        while p != s as usize {
            let q = self.parent[p] as usize;
            let ((px, py), (qx, qy)) = (self.xy(p), self.xy(q));
            let (dx, dy) = (px.abs_diff(qx) as u64, py.abs_diff(qy) as u64);
            if dx == 0 || dy == 0 {
                straight += dx + dy;
            } else {
                diagonal += dx;
            }
            p = q;
        }
        straight as f64 + diagonal as f64 * SQRT_2
    }

    /// Writes the last search's path (start first), every cell of every
    /// leg, into `out`, replacing its contents; returns `false`, leaving
    /// `out` empty, when it found none.
    pub fn write_path(&self, out: &mut Vec<Cell>) -> bool {
        out.clear();
        let Some((s, t)) = self.reached else {
            return false;
        };
        let mut p = t as usize;
        out.push(self.unpadded(p));
        while p != s as usize {
            let q = self.parent[p] as usize;
            let ((mut x, mut y), (qx, qy)) = (self.xy(p), self.xy(q));
            let (dx, dy) = (
                (qx as isize - x as isize).signum(),
                (qy as isize - y as isize).signum(),
            );
            while (x, y) != (qx, qy) {
                (x, y) = (x.wrapping_add_signed(dx), y.wrapping_add_signed(dy));
                out.push(self.unpadded(y * self.stride + x));
            }
            p = q;
        }
        out.reverse();
        true
    }

    /// The jump points the last search expanded, in order, with their g
    /// (cost from the start), when recording was on.
    pub fn expanded(&self) -> impl ExactSizeIterator<Item = (Cell, f64)> + '_ {
        self.expanded.iter().map(move |&p| {
            let g = (self.g[p as usize] & i64::MAX) as f64 / UNIT as f64;
            (self.unpadded(p as usize), g)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point2;
    use crate::grid::CellState;
    use crate::plan::{AStar, Path};

    /// A small linear congruential generator (the tests' own seeds).
    struct Lcg(u64);

    impl Lcg {
        fn below(&mut self, n: u32) -> u32 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((self.0 >> 33) % u64::from(n)) as u32
        }
    }

    fn random_grid(rng: &mut Lcg, w: u32, h: u32, percent: u32) -> OccupancyGrid {
        let mut g = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, w, h, 1 << 20).unwrap();
        for iy in 0..h {
            for ix in 0..w {
                if rng.below(100) < percent {
                    let state = if rng.below(2) == 0 {
                        CellState::Occupied
                    } else {
                        CellState::Inflated
                    };
                    g.set(Cell::new(ix, iy), state);
                }
            }
        }
        g
    }

    /// A cell, on an edge of the grid half the time.
    fn random_cell(rng: &mut Lcg, w: u32, h: u32) -> Cell {
        let (ix, iy) = (rng.below(w), rng.below(h));
        match rng.below(6) {
            0 => Cell::new(0, iy),
            1 => Cell::new(w - 1, iy),
            2 => Cell::new(ix, 0),
            3 => Cell::new(ix, h - 1),
            _ => Cell::new(ix, iy),
        }
    }

    /// Checks a JPS path: it starts and ends right, each move is legal
    /// under `octile`, and its costs sum to the reported cost.
    fn check_path(grid: &OccupancyGrid, jps: &Jps, s: Cell, t: Cell, cost: f64) {
        let mut cells = Vec::new();
        assert!(jps.write_path(&mut cells));
        assert_eq!((cells.first(), cells.last()), (Some(&s), Some(&t)));
        let path = Path { cells, cost };
        let steps = path
            .step_costs(grid, CostModel::Octile)
            .expect("every move legal under octile");
        let sum: f64 = steps.iter().sum();
        assert!((sum - cost).abs() < 1e-9, "{sum} vs {cost}");
    }

    #[test]
    fn jps_costs_equal_astar_costs_on_random_grids() {
        let mut rng = Lcg(29);
        let mut solved = 0;
        let mut queries = 0;
        for round in 0..600 {
            let (w, h) = (1 + rng.below(70), 1 + rng.below(40));
            let grid = random_grid(&mut rng, w, h, [0, 5, 15, 25, 35, 45][round % 6]);
            let mut astar = AStar::new(&grid, CostModel::Octile);
            let mut jps = Jps::new(&grid);
            let heuristic = CostModel::Octile.default_heuristic();
            for _ in 0..20 {
                let s = random_cell(&mut rng, w, h);
                let t = if rng.below(10) == 0 {
                    s
                } else {
                    random_cell(&mut rng, w, h)
                };
                let (expected, _) = astar.search(s, t, heuristic);
                let (got, stats) = jps.search(s, t);
                assert_eq!(
                    got,
                    expected,
                    "round {round}: {w} x {h}, {s} -> {t} (start {:?})",
                    grid.state(s)
                );
                queries += 1;
                if let Some(cost) = got {
                    solved += 1;
                    check_path(&grid, &jps, s, t, cost);
                    assert!(stats.expanded >= 1);
                }
            }
        }
        assert_eq!(queries, 12_000);
        assert!(solved > 4_000, "{solved}");
    }

    #[test]
    fn jps_start_equals_goal_is_zero_cost_one_cell() {
        let grid = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 3, 3, 1 << 20).unwrap();
        let mut jps = Jps::new(&grid);
        let (cost, stats) = jps.search(Cell::new(1, 1), Cell::new(1, 1));
        assert!(cost.unwrap().abs() < f64::EPSILON);
        let mut cells = Vec::new();
        assert!(jps.write_path(&mut cells));
        assert_eq!(cells, vec![Cell::new(1, 1)]);
        assert_eq!(stats.expanded, 1);
    }

    #[test]
    fn jps_forbids_corner_cutting_and_blocked_goals() {
        // . #
        // # .   the diagonal between two touching walls is illegal.
        let mut g = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 2, 2, 1 << 20).unwrap();
        g.set(Cell::new(1, 1), CellState::Occupied);
        g.set(Cell::new(0, 0), CellState::Occupied);
        let mut jps = Jps::new(&g);
        assert_eq!(jps.search(Cell::new(0, 1), Cell::new(1, 0)).0, None);
        assert_eq!(jps.search(Cell::new(0, 1), Cell::new(1, 1)).0, None);
        assert_eq!(jps.search(Cell::new(0, 1), Cell::new(5, 5)).0, None);
        let mut out = vec![Cell::new(0, 0)];
        assert!(!jps.write_path(&mut out));
        assert!(out.is_empty());
    }
}
