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
//! integers, a straight step and a diagonal one in the ratio of a
//! convergent of √2: first in narrow units (13 860 and 19 601) with each
//! cell's g, the direction it was reached by and its closed bit in one
//! 4-byte word, exact for paths of up to [`NARROW_STEPS`] steps; a query
//! that needs more runs again in wide units (2 744 210 and 3 880 899, off
//! √2 by 5·10⁻¹⁴: exact for a million diagonals) in 8-byte words. No
//! parent is stored: a jump point's predecessor is the first cell back
//! along its direction whose g plus the steps between is its g. The
//! path's cost is `a + b·√2` from its straight and diagonal step counts,
//! the very `f64` that A* reports for the same optimal cost. The open list
//! is a radix heap keyed by f (which never decreases: the octile heuristic
//! is consistent in the integer units too), last in, first out among
//! equal f. `expanded` counts jump points expanded; `scanned` the cells
//! the jumps looked at.

use std::f64::consts::SQRT_2;
use std::time::Instant;

use super::bit_rows::BitRows;
use super::radix_heap::RadixHeap;
use crate::grid::{Cell, MOVES, OccupancyGrid};
use crate::plan::{CostModel, SearchStats};

/// A straight step's cost in the wide integer units (a cell's word a
/// `u64`).
const UNIT: i64 = 2_744_210;
/// A diagonal step's: `DIAGONAL / UNIT` is the convergent 3880899/2744210 of √2.
const DIAGONAL: i64 = 3_880_899;

/// A straight step's cost in the narrow integer units (a cell's word a
/// `u32`): 19601/13860 is a convergent of √2 from above
/// (19601² = 2·13860² + 1).
const NARROW_UNIT: i64 = 13_860;
/// A diagonal step's, narrow.
const NARROW_DIAGONAL: i64 = 19_601;
/// The most steps a path costed in the narrow units may have. A narrow g
/// below `NARROW_STEPS · NARROW_UNIT` (< 2²⁸, the word's g bits) is the
/// cost of a path of fewer steps (`D > U√2`, so a path's steps are at most
/// its real cost, at most its integer cost over `U`). For two such paths
/// the narrow costs order them as their real costs do:
/// `a·U + b·D = U·(a + b√2) + b·(D − U√2)`, with `D − U√2 = 1/(D + U√2)`
/// below 2.6·10⁻⁵, so a difference's second term is below
/// `NARROW_STEPS · 2.6·10⁻⁵ < 0.49` in size; the signs of
/// `Δa·U + Δb·D` and `Δa + Δb√2` could differ (or the first be 0) only
/// where `U·|Δa + Δb√2| < 0.49`, at the two `Δa` nearest `−Δb√2` (any
/// other is `U` further off), and a test checks those for every `Δb`
/// below the bound (the first `Δb` where they fail is 19 601). So the
/// path the narrow search finds is optimal in real costs, its step counts
/// A*'s. A search that would set a g at or above the bound skips it (such
/// a cell is dearer than any goal it finds); if it then finds no path it
/// runs again in the wide units.
const NARROW_STEPS: i64 = 19_000;
/// A narrow g at or above this is not stored.
const NARROW_LIMIT: i64 = NARROW_STEPS * NARROW_UNIT;
const _: () = assert!(NARROW_LIMIT < 1 << 28);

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

/// The octile distance between two padded cells, in integer units
/// (`unit` a straight step, `diagonal` a diagonal one).
#[inline]
fn octile(dx: usize, dy: usize, (unit, diagonal): (i64, i64)) -> i64 {
    let (long, short) = (dx.max(dy) as i64, dx.min(dy) as i64);
    long * unit + short * (diagonal - unit)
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
    /// A straight jump from padded `(x, y)` along a row (`VERTICAL`: a
    /// column) toward larger (`UP`) or smaller coordinates: the position
    /// along the line of the next jump point, if any. The direction is a
    /// constant of each copy: no branch on it (it was a tenth of the
    /// branch mispredictions on random512-10-0 under cachegrind). Always
    /// inlined: as a call (`#[inline]` left it one) each copy's constants
    /// are lost.
    #[allow(clippy::inline_always)]
    #[inline(always)]
    fn straight<const VERTICAL: bool, const UP: bool>(
        &mut self,
        x: usize,
        y: usize,
    ) -> Option<usize> {
        let (vertical, up) = (VERTICAL, UP);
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
                let forced = blocked(back, side) & !blocked(x, side);
                m |= (bit(0, s) | bit(dx, s)) * u8::from(forced);
            }
            m
        }
        (0, _) => {
            let back = y.wrapping_add_signed(-dy);
            let mut m = bit(0, dy);
            for s in [1, -1] {
                let side = x.wrapping_add_signed(s);
                let forced = blocked(side, back) & !blocked(side, y);
                m |= (bit(s, 0) | bit(s, dy)) * u8::from(forced);
            }
            m
        }
        _ => bit(dx, 0) | bit(0, dy) | bit(dx, dy),
    }
}

/// The search state of one query: each cell's word, the open list, the
/// counts. A cell's word holds its g, the direction it was reached by
/// (the index in [`MOVES`]: a jump point's parent lies back along it, the
/// first cell there whose g plus the steps between is its g) and whether
/// it is closed: `NARROW`, in a `u32` (g in bits 0-27 in the narrow units,
/// the direction in 28-30, closed bit 31); else in a `u64` (g in bits 0-59
/// in the wide units, the direction in 60-62, closed bit 63). A cell not
/// reached has all g bits set.
struct Frontier<'a, const NARROW: bool> {
    /// The narrow words.
    narrow: &'a mut [u32],
    /// The wide words (empty in a narrow search).
    wide: &'a mut [u64],
    touched: &'a mut Vec<u32>,
    open: &'a mut RadixHeap,
    /// The expanded jump points with their g then, when recorded.
    expanded: Option<&'a mut Vec<(u32, i64)>>,
    stride: usize,
    goal: (usize, usize),
    pushes: u64,
    /// Jump points expanded.
    count: u64,
    /// Whether a narrow g was skipped for reaching [`NARROW_LIMIT`].
    overflow: bool,
}

/// A cell word's layout, narrow or wide.
struct Word<const NARROW: bool>;

impl<const NARROW: bool> Word<NARROW> {
    /// The direction's shift.
    const SHIFT: u32 = if NARROW { 28 } else { 60 };
    /// The g bits, all set when not reached.
    const G: u64 = (1 << Self::SHIFT) - 1;
    /// The closed bit.
    const CLOSED: u64 = 1 << (Self::SHIFT + 3);
    /// The step costs.
    const UNITS: (i64, i64) = if NARROW {
        (NARROW_UNIT, NARROW_DIAGONAL)
    } else {
        (UNIT, DIAGONAL)
    };

    /// A word's g, direction and closed bit.
    #[inline]
    fn split(w: u64) -> (i64, usize, bool) {
        (
            (w & Self::G) as i64,
            ((w >> Self::SHIFT) & 7) as usize,
            w & Self::CLOSED != 0,
        )
    }
}

impl<const NARROW: bool> Frontier<'_, NARROW> {
    /// Padded cell `v`'s word.
    #[inline]
    fn word(&self, v: usize) -> u64 {
        if NARROW {
            u64::from(self.narrow[v])
        } else {
            self.wide[v]
        }
    }

    #[inline]
    fn set_word(&mut self, v: usize, w: u64) {
        if NARROW {
            self.narrow[v] = w as u32;
        } else {
            self.wide[v] = w;
        }
    }

    /// Lowers padded cell `v`'s g to `g`, reached by move `dir`, when
    /// that improves it; `old` is `v`'s word, read beforehand (early, so
    /// that its cache miss overlaps other work). Returns whether it did.
    /// A closed cell so lowered opens again: one expanded on the spot in
    /// a diagonal jump, out of f order, before a cheaper path reached it
    /// (a cell popped in f order is never lowered: the heuristic is
    /// consistent).
    #[inline]
    fn lower(&mut self, v: usize, old: u64, g: i64, dir: usize) -> bool {
        // (Before the comparison: an unseen narrow g reads 2²⁸ − 1, below
        // the dearest costs.)
        if NARROW && g >= NARROW_LIMIT {
            self.overflow = true;
            return false;
        }
        let old_g = old & Word::<NARROW>::G;
        if g as u64 >= old_g {
            return false;
        }
        if old_g == Word::<NARROW>::G {
            self.touched.push(v as u32);
        }
        self.set_word(v, g as u64 | (dir as u64) << Word::<NARROW>::SHIFT);
        true
    }

    /// [`Frontier::lower`], and on an improvement the open list entry;
    /// `(x, y)` is `v`'s padded column and row.
    #[inline]
    fn relax(&mut self, v: usize, (x, y): (usize, usize), old: u64, g: i64, dir: usize) {
        if self.lower(v, old, g, dir) {
            let h = octile(
                x.abs_diff(self.goal.0),
                y.abs_diff(self.goal.1),
                Word::<NARROW>::UNITS,
            );
            self.open.push((g + h) as u64, v as u32);
            self.pushes += 1;
        }
    }

    /// Closes jump point `u`, expanded at g `g`, and counts (and records)
    /// it: an entry of `u` still queued from a dearer path is then passed
    /// over.
    #[inline]
    fn expand(&mut self, u: usize, g: i64) {
        let w = self.word(u);
        self.set_word(u, w | Word::<NARROW>::CLOSED);
        self.count += 1;
        if let Some(r) = self.expanded.as_deref_mut() {
            r.push((u as u32, g));
        }
    }

    /// The next jump point to expand, closed, with its g and the direction
    /// it was reached by.
    #[inline]
    fn pop(&mut self) -> Option<(usize, i64, usize)> {
        loop {
            let u = self.open.pop()?.1 as usize;
            let w = self.word(u);
            let (g, dir, closed) = Word::<NARROW>::split(w);
            if !closed {
                self.expand(u, g);
                return Some((u, g, dir));
            }
        }
    }
}

/// The diagonal jump from jump point `u` (its g `gu`) toward larger
/// columns (`EAST`) or smaller, larger rows (`NORTH`) or smaller. A
/// cell on the diagonal whose straight parts find jump points is a jump
/// point itself, but it is not queued: it is expanded on the spot (Harabor
/// and Grastien 2014's pruning of intermediate jump points), its g set and
/// the straight parts' jump points relaxed through it, and the diagonal
/// runs on from it, unless an earlier path reached it no dearer (then that
/// path's expansion covers what lies beyond). The goal on the diagonal is
/// queued.
#[allow(clippy::inline_always)]
#[inline(always)]
fn diagonal<const NARROW: bool, const EAST: bool, const NORTH: bool>(
    jumps: &mut Jumps,
    open: &mut Frontier<NARROW>,
    (u, gu): (usize, i64),
) {
    let (dx, dy): (isize, isize) = (if EAST { 1 } else { -1 }, if NORTH { 1 } else { -1 });
    let dir = move_index(dx, dy);
    let (across_dir, along_dir) = (move_index(dx, 0), move_index(0, dy));
    let (unit, diag) = Word::<NARROW>::UNITS;
    let stride = open.stride;
    let (mut x, mut y) = (u % stride, u / stride);
    let (mut g0, mut steps) = (gu, 0i64);
    loop {
        let (nx, ny) = (x.wrapping_add_signed(dx), y.wrapping_add_signed(dy));
        // No corner cutting: both side cells free (one branch for the
        // three).
        if jumps.rows.blocked(nx, ny) | jumps.rows.blocked(nx, y) | jumps.rows.blocked(x, ny) {
            return;
        }
        (x, y) = (nx, ny);
        steps += 1;
        jumps.scanned += 1;
        let c = y * stride + x;
        let gc = g0 + steps * diag;
        // Each word read as soon as its cell is known: the reads' cache
        // misses overlap the scans.
        let old_c = open.word(c);
        if (x, y) == jumps.goal {
            open.relax(c, (x, y), old_c, gc, dir);
            return;
        }
        let across = jumps.straight::<false, EAST>(x, y).map(|at| {
            let v = y * stride + at;
            (v, (at, y), open.word(v), at.abs_diff(x), across_dir)
        });
        let along = jumps.straight::<true, NORTH>(x, y).map(|at| {
            let v = at * stride + x;
            (v, (x, at), open.word(v), at.abs_diff(y), along_dir)
        });
        if across.is_none() && along.is_none() {
            continue;
        }
        if !open.lower(c, old_c, gc, dir) {
            return;
        }
        open.expand(c, gc);
        for (v, xy, old, steps, d) in [across, along].into_iter().flatten() {
            open.relax(v, xy, old, gc + steps as i64 * unit, d);
        }
        (g0, steps) = (gc, 0);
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
    /// Per padded cell: its narrow word (g, the direction it was reached
    /// by, closed: see [`Frontier`]), 4 bytes, no parent stored.
    cells: Vec<u32>,
    /// Per padded cell, for the queries the narrow units cannot cost (a
    /// path of [`NARROW_STEPS`] steps or more): its wide word; empty until
    /// such a query.
    wide: Vec<u64>,
    /// Whether the last query ran in the wide units.
    last_wide: bool,
    /// The cells whose g this query set.
    touched: Vec<u32>,
    open: RadixHeap,
    record: bool,
    /// The expanded jump points, padded, with their g then.
    expanded: Vec<(u32, i64)>,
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
            cells: vec![Word::<true>::G as u32; cells],
            wide: Vec::new(),
            last_wide: false,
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

    /// Bytes of the per-cell buffers: the narrow words 4 a padded cell, the
    /// wide words 8 more once a query needed them, the bits
    /// (a row copy and a column copy, 2 bits a cell), and what the touched
    /// list and the open list hold (O(jump points)).
    pub fn buffer_bytes(&self) -> usize {
        self.rows.bytes()
            + self.cols.bytes()
            + self.cells.len() * std::mem::size_of::<u32>()
            + self.wide.capacity() * std::mem::size_of::<u64>()
            + self.touched.capacity() * std::mem::size_of::<u32>()
            + self.expanded.capacity() * std::mem::size_of::<(u32, i64)>()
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
        if self.last_wide {
            for &c in &self.touched {
                self.wide[c as usize] = Word::<false>::G;
            }
        } else {
            for &c in &self.touched {
                self.cells[c as usize] = Word::<true>::G as u32;
            }
        }
        self.last_wide = false;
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
        let (mut found, overflow) = self.run::<true>(s, t, goal_xy, &mut stats);
        if !found && overflow {
            // Some path of the narrow units' length bound was cut off:
            // again in the wide units.
            self.begin();
            self.last_wide = true;
            if self.wide.is_empty() {
                self.wide = vec![Word::<false>::G; self.cells.len()];
            }
            (found, _) = self.run::<false>(s, t, goal_xy, &mut stats);
        }
        let cost = found.then(|| {
            self.reached = Some((s as u32, t as u32));
            self.path_cost()
        });
        stats.elapsed = t0.elapsed();
        (cost, stats)
    }

    /// One search from padded `s` to padded `t` (at `goal`) in the narrow
    /// or the wide units, its counts into `stats`: whether it reached the
    /// goal, and whether it skipped a narrow g for its bound.
    fn run<const NARROW: bool>(
        &mut self,
        s: usize,
        t: usize,
        goal: (usize, usize),
        stats: &mut SearchStats,
    ) -> (bool, bool) {
        let unit = Word::<NARROW>::UNITS.0;
        let mut jumps = Jumps {
            rows: &self.rows,
            cols: &self.cols,
            goal,
            scanned: 0,
        };
        let mut open = Frontier::<NARROW> {
            narrow: &mut self.cells,
            wide: &mut self.wide,
            touched: &mut self.touched,
            open: &mut self.open,
            expanded: self.record.then_some(&mut self.expanded),
            stride: self.stride,
            goal,
            pushes: 0,
            count: 0,
            overflow: false,
        };
        let stride = self.stride;
        open.relax(s, (s % stride, s / stride), open.word(s), 0, 0);
        let mut found = false;
        while let Some((u, gu, dir)) = open.pop() {
            if u == t {
                found = true;
                break;
            }
            let (ux, uy) = (u % stride, u / stride);
            let from = if u == s {
                (0, 0)
            } else {
                (MOVES[dir].0 as isize, MOVES[dir].1 as isize)
            };
            let mut dirs = directions(jumps.rows, (ux, uy), from);
            while dirs != 0 {
                let k = dirs.trailing_zeros() as usize;
                dirs &= dirs - 1;
                let at = match MOVES[k] {
                    (1, 0) => jumps.straight::<false, true>(ux, uy),
                    (-1, 0) => jumps.straight::<false, false>(ux, uy),
                    (0, 1) => jumps.straight::<true, true>(ux, uy),
                    (0, -1) => jumps.straight::<true, false>(ux, uy),
                    (1, 1) => {
                        diagonal::<NARROW, true, true>(&mut jumps, &mut open, (u, gu));
                        continue;
                    }
                    (-1, 1) => {
                        diagonal::<NARROW, false, true>(&mut jumps, &mut open, (u, gu));
                        continue;
                    }
                    (1, -1) => {
                        diagonal::<NARROW, true, false>(&mut jumps, &mut open, (u, gu));
                        continue;
                    }
                    _ => {
                        diagonal::<NARROW, false, false>(&mut jumps, &mut open, (u, gu));
                        continue;
                    }
                };
                if let Some(at) = at {
                    let (v, xy, steps) = if MOVES[k].0 == 0 {
                        (at * stride + ux, (ux, at), at.abs_diff(uy))
                    } else {
                        (uy * stride + at, (at, uy), at.abs_diff(ux))
                    };
                    open.relax(v, xy, open.word(v), gu + steps as i64 * unit, k);
                }
            }
        }
        stats.expanded += open.count;
        stats.pushes += open.pushes;
        stats.scanned += jumps.scanned;
        (found, open.overflow)
    }

    /// Padded cell `p`'s g (in the last query's units), the direction it
    /// was reached by, and that direction's step cost.
    fn word(&self, p: usize) -> (i64, usize, i64) {
        let (g, dir, (unit, diagonal)) = if self.last_wide {
            let (g, dir, _) = Word::<false>::split(self.wide[p]);
            (g, dir, Word::<false>::UNITS)
        } else {
            let (g, dir, _) = Word::<true>::split(u64::from(self.cells[p]));
            (g, dir, Word::<true>::UNITS)
        };
        let step = if dir >= 4 { diagonal } else { unit };
        (g, dir, step)
    }

    /// The leg into padded jump point `p` (not the start) of the last
    /// path: its move in [`MOVES`], its steps, and the jump point before.
    /// The one before lies back along the move `p` was reached by: the
    /// first cell there whose g plus the steps between is `p`'s g (on an
    /// optimal path every jump point's g is optimal, so its
    /// predecessor's g stayed as it was when it reached it; any such cell
    /// begins an optimal path to `p`).
    fn leg(&self, p: usize) -> (usize, usize, usize) {
        let (g, dir, step) = self.word(p);
        let (dx, dy) = (MOVES[dir].0 as isize, MOVES[dir].1 as isize);
        let (mut x, mut y) = self.xy(p);
        let mut steps = 0;
        loop {
            (x, y) = (x.wrapping_add_signed(-dx), y.wrapping_add_signed(-dy));
            steps += 1;
            let q = y * self.stride + x;
            if self.word(q).0 + steps as i64 * step == g {
                return (dir, steps, q);
            }
        }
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
            let (dir, steps, q) = self.leg(p);
            if dir >= 4 {
                diagonal += steps as u64;
            } else {
                straight += steps as u64;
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
            let (dir, steps, q) = self.leg(p);
            let (dx, dy) = (MOVES[dir].0 as isize, MOVES[dir].1 as isize);
            let (mut x, mut y) = self.xy(p);
            for _ in 0..steps {
                (x, y) = (x.wrapping_add_signed(-dx), y.wrapping_add_signed(-dy));
                out.push(self.unpadded(y * self.stride + x));
            }
            p = q;
        }
        out.reverse();
        true
    }

    /// The jump points the last search expanded, in order, with their g
    /// (cost from the start) when expanded, when recording was on: the
    /// `a + b·√2` of the straight and diagonal steps the integer g counts,
    /// the f64 A* reports for the same cost.
    pub fn expanded(&self) -> impl ExactSizeIterator<Item = (Cell, f64)> + '_ {
        let units = if self.last_wide {
            (UNIT, DIAGONAL)
        } else {
            (NARROW_UNIT, NARROW_DIAGONAL)
        };
        let inverse = inverse_mod(units.1 % units.0, units.0);
        self.expanded.iter().map(move |&(p, g)| {
            let cost = steps_of(g, units, inverse).map_or(g as f64 / units.0 as f64, |(a, b)| {
                a as f64 + b as f64 * SQRT_2
            });
            (self.unpadded(p as usize), cost)
        })
    }
}

/// The inverse of `x` modulo `m` (coprime).
fn inverse_mod(x: i64, m: i64) -> i64 {
    // Extended Euclid on (x, m).
    let (mut r0, mut r1, mut t0, mut t1) = (x, m, 1i64, 0i64);
    while r1 != 0 {
        let q = r0 / r1;
        (r0, r1) = (r1, r0 - q * r1);
        (t0, t1) = (t1, t0 - q * t1);
    }
    t0.rem_euclid(m)
}

/// The straight and diagonal step counts `(a, b)` whose cost is `g` in
/// `units` (a straight step, a diagonal one; coprime), `inverse` the
/// diagonal unit's inverse modulo the straight one: of the counts that
/// make `g` (they differ by a diagonal unit of straight steps for a
/// straight unit of diagonals), the one with the most diagonals, the
/// fewest steps; exact while `a` stays below the diagonal unit (every
/// narrow g, whose paths have fewer steps; a wide one up to 3.8 million
/// straight steps); `None` for a g no such sum makes.
fn steps_of(g: i64, (unit, diagonal): (i64, i64), inverse: i64) -> Option<(i64, i64)> {
    let b = (i128::from(g % unit) * i128::from(inverse) % i128::from(unit)) as i64;
    let a = (g - diagonal * b) / unit;
    if a < 0 {
        return None;
    }
    let k = a / diagonal;
    Some((a - k * diagonal, b + k * unit))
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
    fn jps_integer_g_gives_back_its_step_counts() {
        for units in [(NARROW_UNIT, NARROW_DIAGONAL), (UNIT, DIAGONAL)] {
            let inverse = inverse_mod(units.1 % units.0, units.0);
            assert_eq!(inverse * (units.1 % units.0) % units.0, 1);
            let mut rng = Lcg(units.0 as u64);
            for _ in 0..20_000 {
                let b = i64::from(rng.below(NARROW_STEPS as u32));
                let a = i64::from(rng.below((NARROW_STEPS - b) as u32 + 1));
                let g = a * units.0 + b * units.1;
                assert_eq!(steps_of(g, units, inverse), Some((a, b)), "{units:?}");
            }
        }
    }

    #[test]
    fn jps_narrow_units_order_paths_as_their_real_costs() {
        // 19601/13860 is a convergent of √2 from above (the bound's g fits
        // the word's g bits: a constant assertion beside it).
        let (u, d) = (i128::from(NARROW_UNIT), i128::from(NARROW_DIAGONAL));
        assert_eq!(d * d, 2 * u * u + 1);
        // For two paths of fewer than NARROW_STEPS steps (a, b each below
        // it) the difference Δa + Δb·√2 and its integer image Δa·U + Δb·D
        // have the same sign, and the image is never 0: checked for every
        // Δb > 0 at the Δa nearest −Δb·√2 on either side (a Δa further off
        // only widens the real gap, as each unit of Δa adds U to the
        // image).
        let n = i128::from(NARROW_STEPS);
        for db in 1..n {
            let r = (2 * db * db).isqrt();
            for da in [-r, -r - 1] {
                if da.abs() >= n {
                    continue;
                }
                // da < 0: da + db·√2 > 0 exactly when 2·db² > da².
                let real_positive = 2 * db * db > da * da;
                let image = da * u + db * d;
                assert!(image != 0 && (image > 0) == real_positive, "{da} {db}");
            }
        }
    }

    #[test]
    fn jps_paths_past_the_narrow_bound_are_costed_in_the_wide_units() {
        // A corridor longer than NARROW_STEPS: the narrow search skips the
        // far cells and runs again in the wide units, for a path found
        // and for none.
        let n = NARROW_STEPS as u32 + 500;
        let mut grid = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, n, 2, 1 << 20).unwrap();
        grid.set(Cell::new(n - 3, 0), CellState::Occupied);
        let mut astar = AStar::new(&grid, CostModel::Octile);
        let mut jps = Jps::new(&grid);
        let heuristic = CostModel::Octile.default_heuristic();
        for (s, t) in [
            (Cell::new(0, 0), Cell::new(n - 1, 0)),
            (Cell::new(0, 1), Cell::new(n - 1, 1)),
            (Cell::new(3, 0), Cell::new(5, 1)),
        ] {
            let (expected, _) = astar.search(s, t, heuristic);
            let (got, _) = jps.search(s, t);
            assert_eq!(got, expected, "{s} -> {t}");
            check_path(&grid, &jps, s, t, got.unwrap());
        }
        assert!(!jps.wide.is_empty());
        // Cut the corridor: no path, after a search past the bound (a
        // jump point beyond it, by the cell blocked 200 before the end).
        grid.set(Cell::new(n - 3, 1), CellState::Occupied);
        grid.set(Cell::new(n - 200, 0), CellState::Occupied);
        let mut jps = Jps::new(&grid);
        assert_eq!(jps.search(Cell::new(0, 0), Cell::new(n - 1, 0)).0, None);
        assert!(!jps.wide.is_empty());
        assert!(jps.search(Cell::new(0, 0), Cell::new(n - 4, 1)).0.is_some());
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
