//! A* search on an 8-connected occupancy grid (Hart, Nilsson and Raphael,
//! "A Formal Basis for the Heuristic Determination of Minimum Cost Paths",
//! 1968). Dijkstra's algorithm is A* with the zero heuristic.
//!
//! The planner keeps flat arrays over the grid with a one-cell wall border:
//! per cell its class (free, inflated, occupied, wall) and a bit mask of the
//! moves legal out of it under the cost model (so the inner loop checks
//! neither bounds nor corners), 2 bytes; its `g`, whose sign bit marks it
//! closed, whose largest value marks it unseen and whose least marks it
//! impassable, so under uniform costs (`octile`) the inner loop reads one
//! word per neighbour and no class; and the move from its parent, 1 byte.
//! `g` is an exact integer (4 bytes, see `Exact`) under `octile` with the
//! octile, Chebyshev or zero heuristic, an `f64` (8 bytes) otherwise.
//! A query records the cells it touched (4 bytes a cell at most) and the
//! next one resets only those, so a query's work is O(touched), not
//! O(grid). All 8 neighbours are tested and masked by the legal moves
//! without branching on either, and a successor that ties the current f,
//! which the open list would hand back next anyway, is expanded without
//! the queue.
//!
//! Under a consistent heuristic (every admissible one here) the popped f
//! never decreases and the open list is a bucket queue, last in, first out
//! among equal f; each expansion pushes its successors worst first (larger
//! f, then farther from the goal in a straight line), so among equal f the
//! newest, deepest entry nearest the goal pops first, and `course` paths
//! (free diagonals) do not zigzag. Under an inconsistent heuristic the open
//! list is a 4-ary heap keyed by (f, straight-line distance, cell). Any order
//! among equal f keeps A* optimal; both are deterministic. Closed cells are
//! never reopened.

use std::f64::consts::SQRT_2;
use std::time::Instant;

use super::bucket_queue::BucketQueue;
use super::open_list::{self, OpenList};
use super::{Heuristic, HeuristicKind};
use crate::grid::{Cell, CellState, MOVES, OccupancyGrid};
use crate::plan::{CostModel, Path, SearchStats};

/// Cell class in the padded copy of the grid: the three states, and the border.
const WALL: u8 = 3;

/// The 8 moves, in the grid's fixed order (diagonals last).
const DIRS: [(i32, i32); 8] = MOVES;

/// No parent (the start).
const NO_PARENT: u8 = u8::MAX;

/// The static part of one cell: its class and its legal moves.
#[derive(Clone, Copy)]
struct Meta {
    /// `CellState as u8`, or `WALL`.
    class: u8,
    /// Bit `k` set when move `DIRS[k]` out of this cell is legal.
    moves: u8,
}

/// The search state of every cell: `g` (unseen in this query: the type's
/// largest value; closed: the sign bit set), the move from the parent, and
/// the cells whose `g` this query set. Exactly one of the two `g` arrays is
/// allocated at a time: `exact` (integer costs, [`Exact`]) or `float`.
struct Search {
    float: Vec<f64>,
    exact: Vec<i32>,
    parent: Vec<u8>,
    /// One slot a cell; the first `n_touched` are this query's.
    touched: Vec<u32>,
    n_touched: usize,
    /// Whether a cell's class changed since the last query (then a touched
    /// cell may have become impassable, and the reset reads the classes).
    reclassed: bool,
}

impl Search {
    /// Forgets the last query: O(cells it touched). Every touched cell
    /// but the first (the start, where a robot may stand on an impassable
    /// cell) was entered, so it is passable, and no class is read, unless
    /// classes changed since.
    fn reset(&mut self, meta: &[Meta], enter: &[f64; 4]) {
        if std::mem::take(&mut self.reclassed) {
            for i in 0..self.n_touched {
                let c = self.touched[i] as usize;
                self.forget(c, passable(enter, meta[c].class));
            }
            self.n_touched = 0;
            return;
        }
        let Some((&start, rest)) = self.touched[..self.n_touched].split_first() else {
            return;
        };
        let start_passable = passable(enter, meta[start as usize].class);
        if self.exact.is_empty() {
            for &c in rest {
                self.float[c as usize] = f64::INFINITY;
            }
            self.float[start as usize] = f64::unseen(start_passable);
        } else {
            for &c in rest {
                self.exact[c as usize] = i32::MAX;
            }
            self.exact[start as usize] = i32::unseen(start_passable);
        }
        self.n_touched = 0;
    }

    /// Makes the `g` array of one representation the allocated one, every
    /// cell unseen; the other is freed (the search state stays within 15
    /// bytes a cell). O(cells) when it switches, nothing otherwise.
    fn use_exact(&mut self, exact: bool, meta: &[Meta], enter: &[f64; 4]) {
        if exact != self.exact.is_empty() {
            return;
        }
        self.n_touched = 0;
        let unseen = |m: &Meta| passable(enter, m.class);
        if exact {
            self.float = Vec::new();
            self.exact = meta.iter().map(|m| i32::unseen(unseen(m))).collect();
        } else {
            self.exact = Vec::new();
            self.float = meta.iter().map(|m| f64::unseen(unseen(m))).collect();
        }
    }

    /// Marks a cell unseen.
    fn forget(&mut self, p: usize, passable: bool) {
        if self.exact.is_empty() {
            self.float[p] = f64::unseen(passable);
        } else {
            self.exact[p] = i32::unseen(passable);
        }
    }
}

/// Whether a cell of `class` can be entered.
fn passable(enter: &[f64; 4], class: u8) -> bool {
    enter[usize::from(class & 3)].is_finite()
}

/// A cost-from-start value the A* loop computes with: `f64`, or `i32`
/// counting `1/Exact::UNIT` cost units.
trait GCost: Copy + PartialOrd + std::ops::Add<Output = Self> {
    const ZERO: Self;
    /// Above it the loop stops (the integers could overflow).
    const LIMIT: Self;
    /// The g of a cell no search has reached: never improved when the
    /// cell cannot be entered.
    fn unseen(passable: bool) -> Self;
    /// The value marked closed.
    fn close(self) -> Self;
    /// Whether the value is marked closed (or the cell is impassable).
    fn is_closed(self) -> bool;
    /// As a bucket-queue key.
    fn key(self) -> u64;
    /// As a heap key's f.
    fn to_f64(self) -> f64;
}

impl GCost for f64 {
    const ZERO: f64 = 0.0;
    const LIMIT: f64 = f64::INFINITY;

    fn unseen(passable: bool) -> f64 {
        if passable {
            f64::INFINITY
        } else {
            f64::NEG_INFINITY
        }
    }

    #[inline]
    fn close(self) -> f64 {
        -self
    }

    #[inline]
    fn is_closed(self) -> bool {
        self.is_sign_negative()
    }

    #[inline]
    fn key(self) -> u64 {
        fixed_f(self)
    }

    #[inline]
    fn to_f64(self) -> f64 {
        self
    }
}

impl GCost for i32 {
    const ZERO: i32 = 0;
    const LIMIT: i32 = Exact::LIMIT;

    fn unseen(passable: bool) -> i32 {
        if passable { i32::MAX } else { i32::MIN }
    }

    #[inline]
    fn close(self) -> i32 {
        self | i32::MIN
    }

    #[inline]
    fn is_closed(self) -> bool {
        self < 0
    }

    #[inline]
    fn key(self) -> u64 {
        u64::from(self as u32)
    }

    #[inline]
    fn to_f64(self) -> f64 {
        f64::from(self) / f64::from(Exact::UNIT)
    }
}

/// Exact integer costs under `octile`: a straight move costs `UNIT`, a
/// diagonal `DIAGONAL`, and `DIAGONAL / UNIT` is the convergent
/// 114243/80782 of √2 (off by 5.4·10⁻¹¹). A cost is then an exact integer
/// `a·UNIT + b·DIAGONAL`: additions never round, mathematically equal costs
/// compare equal, and two different costs `a + b√2` of up to 9 000
/// diagonals compare as the true ones do (they differ by at least
/// 1/(2√2·b) ≈ 4·10⁻⁵, the approximation by at most b·5.4·10⁻¹¹). The
/// octile and Chebyshev heuristics are exact integers too, and consistent
/// in them. The g array is half as large as with `f64`, and the loop does
/// no float arithmetic. Costs up to `LIMIT` (13 290 units) fit; a query that
/// goes beyond it is run again with `f64`.
struct Exact;

impl Exact {
    const UNIT: i32 = 80_782;
    const DIAGONAL: i32 = 114_243;
    const LIMIT: i32 = 1 << 30;
    /// The bucket width: 512 key units, 1/158 of a cost unit (a successor's
    /// f ties its parent's or exceeds it by 2 - √2 or more).
    const BUCKET_SHIFT: u32 = 9;
    /// Twice the largest step.
    const WINDOW: u64 = 2 * Exact::DIAGONAL as u64 + 1;
    /// `DIAGONAL⁻¹ mod UNIT`.
    const DIAGONAL_INVERSE: i64 = 33_461;

    /// The cost `a + b√2` that `g = a·UNIT + b·DIAGONAL` (with `0 <= g <=
    /// LIMIT`) stands for, in `f64`: `b` is `g·DIAGONAL⁻¹ mod UNIT`, unique
    /// because `b·DIAGONAL <= LIMIT < UNIT·DIAGONAL`.
    fn to_cost(g: i32) -> f64 {
        let (g, unit) = (i64::from(g), i64::from(Exact::UNIT));
        let b = (g % unit) * Exact::DIAGONAL_INVERSE % unit;
        let a = (g - b * i64::from(Exact::DIAGONAL)) / unit;
        a as f64 + b as f64 * SQRT_2
    }
}

/// f as a fixed-point bucket-queue key: `f·2^F_FRACTION_BITS`. f values
/// equal to within 2^-32 (absolute) are ties. A sum of n costs carries up to
/// n ulps of rounding, so mathematically equal f values (a diagonal step
/// toward the goal under `octile`: g + √2, h - √2) often differ in their last
/// bits; treating them as ties keeps plateaus last in, first out. The path
/// cost found can exceed the optimum by at most about 2^-32 per expansion
/// that broke such a tie the wrong way.
const F_FRACTION_BITS: u32 = 32;

/// The narrowest bucket, as a power of two of the key unit: 1/128 of a cost
/// unit. Under `octile` with its default heuristic a successor's f either
/// ties its parent's or exceeds it by at least 2 - √2 ≈ 0.59, so it never
/// lands in the current bucket out of order. Under `course` (steps up to
/// 1000) the ring widens its buckets to 1/2, and f values there step by
/// whole units.
const BUCKET_SHIFT: u32 = F_FRACTION_BITS - 7;

#[inline]
fn fixed_f(f: f64) -> u64 {
    // Saturating: f beyond 2^31 all tie (no grid here costs that much).
    const SCALE: f64 = (1u64 << F_FRACTION_BITS) as f64;
    (f * SCALE) as i64 as u64
}

/// The open list of one search. Entries are packed keys (f, squared
/// straight-line distance to the goal, cell) that order as integers, which
/// also order the successors of one expansion.
trait Frontier {
    /// Packs an entry's key.
    fn key<C: GCost>(f: C, tie: u32, cell: u32) -> u128;
    /// Whether the successors of one expansion must be pushed worst first
    /// (a last-in, first-out list among equal f), or may come in any order.
    const SORTED: bool;
    /// Adds an entry.
    fn push(&mut self, key: u128);
    /// Removes the next cell to expand.
    fn pop(&mut self) -> Option<u32>;
    /// Whether `key`, pushed now, would be the next pop (only asked when
    /// `SORTED`).
    fn is_next(&self, key: u128) -> bool;
}

impl Frontier for BucketQueue {
    const SORTED: bool = true;

    /// f as an integer (`GCost::key`), so pushes and ties need no conversion.
    #[inline]
    fn key<C: GCost>(f: C, tie: u32, cell: u32) -> u128 {
        (u128::from(f.key()) << 64) | (u128::from(tie) << 32) | u128::from(cell)
    }

    #[inline]
    fn push(&mut self, key: u128) {
        BucketQueue::push(self, (key >> 64) as u64, open_list::cell_of(key));
    }

    #[inline]
    fn pop(&mut self) -> Option<u32> {
        BucketQueue::pop(self).map(|(_, c)| c)
    }

    #[inline]
    fn is_next(&self, key: u128) -> bool {
        (key >> 64) as u64 <= self.floor()
    }
}

impl Frontier for OpenList {
    const SORTED: bool = false;

    #[inline]
    fn key<C: GCost>(f: C, tie: u32, cell: u32) -> u128 {
        open_list::key(f.to_f64(), tie, cell)
    }

    #[inline]
    fn push(&mut self, key: u128) {
        OpenList::push(self, key);
    }

    #[inline]
    fn pop(&mut self) -> Option<u32> {
        OpenList::pop(self).map(open_list::cell_of)
    }

    fn is_next(&self, _: u128) -> bool {
        false
    }
}

/// Sorts a few keys in decreasing order (insertion sort: at most 8).
#[inline]
fn sort_descending(keys: &mut [u128]) {
    for i in 1..keys.len() {
        let k = keys[i];
        let mut j = i;
        while j > 0 && keys[j - 1] < k {
            keys[j] = keys[j - 1];
            j -= 1;
        }
        keys[j] = k;
    }
}

/// What one search needs besides the cells and the open list.
struct Query<'a> {
    offsets: [isize; 8],
    stride: u32,
    /// `ceil(2^64 / stride)`: a row by multiplication, not division.
    row_magic: u64,
    goal: u32,
    goal_xy: (u32, u32),
    record: Option<&'a mut Vec<u32>>,
}

impl Query<'_> {
    /// `p / stride`, exact for every `u32` (Lemire, Kaser and Kurz, "Faster
    /// remainder by direct computation", 2019).
    #[inline]
    fn row_of(&self, p: u32) -> u32 {
        ((u128::from(self.row_magic) * u128::from(p)) >> 64) as u32
    }
}

/// How a search ended.
enum Ended<C> {
    /// The goal was expanded, with this g.
    Reached(C),
    /// The open list ran empty: no path.
    Exhausted,
    /// A g went beyond `GCost::LIMIT`.
    TooCostly,
}

/// The cell arrays one search works on.
struct Cells<'a, C> {
    meta: &'a [Meta],
    g: &'a mut [C],
    parent: &'a mut [u8],
    touched: &'a mut [u32],
    n_touched: &'a mut usize,
}

/// The A* loop, for one cost type, open list, heuristic (`h(dx, dy)`) and
/// step cost (`step(k, v)`: move `k` into padded cell `v`).
///
/// Impassable cells have a g that no new g improves (-∞, or `i32::MIN`),
/// as closed ones do, so under uniform costs `step` reads no cell class.
fn run<C: GCost, Q: Frontier, H: Fn(u32, u32) -> C, S: Fn(usize, usize) -> C>(
    cells: Cells<C>,
    open: &mut Q,
    q: &mut Query,
    h: H,
    step: S,
    start: u32,
    stats: &mut SearchStats,
) -> Ended<C> {
    let (tx, ty) = q.goal_xy;
    let Cells {
        meta,
        g,
        parent,
        touched,
        n_touched,
    } = cells;
    g[start as usize] = C::ZERO;
    parent[start as usize] = NO_PARENT;
    touched[*n_touched] = start;
    *n_touched += 1;
    open.push(Q::key(C::ZERO, 0, start));
    let (mut expanded, mut pushes) = (0, 1);
    let mut batch = [0u128; 8];
    let mut next = open.pop();
    let ended = loop {
        let Some(u) = next else {
            break Ended::Exhausted;
        };
        let gu = g[u as usize];
        if gu.is_closed() {
            next = open.pop();
            continue;
        }
        if gu > C::LIMIT {
            break Ended::TooCostly;
        }
        g[u as usize] = gu.close();
        expanded += 1;
        if let Some(r) = q.record.as_deref_mut() {
            r.push(u);
        }
        if u == q.goal {
            break Ended::Reached(gu);
        }
        let moves = meta[u as usize].moves;
        let uy = q.row_of(u);
        let ux = u - uy * q.stride;
        // Two passes. The first tests all 8 neighbours without a branch (a
        // closed cell's g is negative, an impassable one's the least:
        // neither improves; every neighbour of an entered cell lies inside
        // the padded grid) and keeps the improved ones among the legal
        // moves: whether a move is legal or improves is data-dependent and
        // would mispredict often. The second pushes those few.
        let mut improved = 0u32;
        for k in 0..8 {
            let v = (u as isize + q.offsets[k]) as usize;
            improved |= u32::from(gu + step(k, v) < g[v]) << k;
        }
        improved &= u32::from(moves);
        let mut count = 0;
        while improved != 0 {
            let k = improved.trailing_zeros() as usize;
            improved &= improved - 1;
            let v = (u as isize + q.offsets[k]) as usize;
            let gn = gu + step(k, v);
            touched[*n_touched] = v as u32;
            *n_touched += usize::from(g[v] == C::unseen(true));
            g[v] = gn;
            parent[v] = k as u8;
            let dx = ux.wrapping_add_signed(DIRS[k].0).abs_diff(tx);
            let dy = uy.wrapping_add_signed(DIRS[k].1).abs_diff(ty);
            // Saturating: only the order among equal f suffers, on grids
            // wider than 46 000 cells.
            let tie = (u64::from(dx) * u64::from(dx) + u64::from(dy) * u64::from(dy))
                .min(u64::from(u32::MAX)) as u32;
            batch[count] = Q::key(gn + h(dx, dy), tie, v as u32);
            count += 1;
        }
        let batch = &mut batch[..count];
        pushes += count as u64;
        if Q::SORTED {
            sort_descending(batch);
            // The last successor would be the next pop when it ties the
            // current f (last in, first out): expand it without the queue.
            if let Some((&best, rest)) = batch.split_last()
                && open.is_next(best)
            {
                for &key in rest {
                    open.push(key);
                }
                next = Some(open_list::cell_of(best));
                continue;
            }
        }
        for &key in batch.iter() {
            open.push(key);
        }
        next = open.pop();
    };
    stats.expanded = expanded;
    stats.pushes = pushes;
    ended
}

/// Runs the `f64` loop with the heuristic's kind fixed at compile time;
/// `UNIFORM`: every passable cell costs 1 to enter (the loop reads no
/// class).
#[expect(
    clippy::too_many_arguments,
    reason = "the hot loop takes its buffers and constants apart, not behind a struct it would re-read"
)]
fn run_float<Q: Frontier, const UNIFORM: bool>(
    cells: Cells<f64>,
    open: &mut Q,
    q: &mut Query,
    factor: [f64; 8],
    enter: [f64; 4],
    h: Heuristic,
    start: u32,
    stats: &mut SearchStats,
) -> Ended<f64> {
    let s = h.scale;
    let meta = cells.meta;
    let step = |k: usize, v: usize| {
        if UNIFORM {
            factor[k]
        } else {
            enter[usize::from(meta[v].class & 3)] * factor[k]
        }
    };
    match h.kind {
        HeuristicKind::Zero => run(cells, open, q, |_, _| 0.0, step, start, stats),
        HeuristicKind::Chebyshev => run(
            cells,
            open,
            q,
            |dx: u32, dy: u32| s * f64::from(dx.max(dy)),
            step,
            start,
            stats,
        ),
        HeuristicKind::Manhattan => run(
            cells,
            open,
            q,
            |dx: u32, dy: u32| s * (f64::from(dx) + f64::from(dy)),
            step,
            start,
            stats,
        ),
        HeuristicKind::Octile => run(
            cells,
            open,
            q,
            |dx: u32, dy: u32| {
                let (a, b) = (f64::from(dx), f64::from(dy));
                s * (a.max(b) + (SQRT_2 - 1.0) * a.min(b))
            },
            step,
            start,
            stats,
        ),
        HeuristicKind::Euclidean => run(
            cells,
            open,
            q,
            |dx, dy| h.estimate(dx, dy),
            step,
            start,
            stats,
        ),
    }
}

/// Runs the exact-integer loop (uniform costs under `octile`, a heuristic
/// that [`exact_heuristic`] accepts).
fn run_exact(
    cells: Cells<i32>,
    open: &mut BucketQueue,
    q: &mut Query,
    h: HeuristicKind,
    start: u32,
    stats: &mut SearchStats,
) -> Ended<i32> {
    const U: i32 = Exact::UNIT;
    const D: i32 = Exact::DIAGONAL;
    let factor = [U, U, U, U, D, D, D, D];
    let step = |k: usize, _| factor[k];
    // dx and dy are below 2^30 / DIAGONAL (checked in `search`).
    match h {
        HeuristicKind::Octile => run(
            cells,
            open,
            q,
            |dx: u32, dy: u32| dx.max(dy) as i32 * U + dx.min(dy) as i32 * (D - U),
            step,
            start,
            stats,
        ),
        HeuristicKind::Chebyshev => run(
            cells,
            open,
            q,
            |dx: u32, dy: u32| dx.max(dy) as i32 * U,
            step,
            start,
            stats,
        ),
        _ => run(cells, open, q, |_, _| 0, step, start, stats),
    }
}

/// Whether the exact loop can run `h`: unscaled octile or Chebyshev, or
/// zero (integers in its units).
fn exact_heuristic(h: Heuristic) -> bool {
    #[expect(
        clippy::float_cmp,
        reason = "exact: 1 is the unscaled heuristic's scale"
    )]
    let unscaled = h.scale == 1.0;
    match h.kind {
        HeuristicKind::Zero => true,
        HeuristicKind::Octile | HeuristicKind::Chebyshev => unscaled,
        HeuristicKind::Manhattan | HeuristicKind::Euclidean => false,
    }
}

/// A reusable A* planner for one grid and cost model.
///
/// ```
/// use gridnav::{OccupancyGrid, World, plan::{AStar, CostModel}};
/// let world = World::ds1();
/// let case = world.case("coarse-A").unwrap();
/// let grid = OccupancyGrid::from_world(&world, &world.grid(&case.grid).unwrap().params).unwrap();
/// let mut astar = AStar::new(&grid, CostModel::Course);
/// let (s, g) = (grid.cell_of(case.start).unwrap(), grid.cell_of(case.goal).unwrap());
/// let path = astar.plan(s, g, CostModel::Course.default_heuristic()).0.unwrap();
/// assert_eq!(path.cells.first(), Some(&s));
/// assert_eq!(path.cells.last(), Some(&g));
/// ```
pub struct AStar {
    model: CostModel,
    width: u32,
    height: u32,
    /// Padded row length (`width + 2`).
    stride: usize,
    /// Entering cost per class (infinite: impassable).
    enter: [f64; 4],
    /// Whether every enterable cell costs 1 to enter (then the loop reads
    /// no class).
    uniform: bool,
    /// The bucket queue's window: twice the largest step cost, as a key.
    window: u64,
    /// Whether queries may run on exact integer costs (`octile`, a grid
    /// small enough, and no query has yet gone beyond `Exact::LIMIT`).
    exact: bool,
    /// The padded grid, row-major.
    meta: Vec<Meta>,
    search: Search,
    buckets: BucketQueue,
    heap: OpenList,
    record: bool,
    expanded: Vec<u32>,
    /// Padded index of the last query's goal when it was reached.
    reached: Option<u32>,
}

impl AStar {
    /// A planner for `grid` under `model`. Builds the padded copy once, O(cells).
    pub fn new(grid: &OccupancyGrid, model: CostModel) -> Self {
        let (w, h) = (grid.width() as usize, grid.height() as usize);
        let stride = w + 2;
        let wall = Meta {
            class: WALL,
            moves: 0,
        };
        let cells = stride * (h + 2);
        let mut meta = vec![wall; cells];
        for (iy, row) in grid.states().chunks_exact(w).enumerate() {
            let base = (iy + 1) * stride + 1;
            for (ix, &s) in row.iter().enumerate() {
                meta[base + ix].class = s as u8;
            }
        }
        let cost = |s| model.enter_cost(s).unwrap_or(f64::INFINITY);
        let enter = [
            cost(CellState::Free),
            cost(CellState::Inflated),
            cost(CellState::Occupied),
            f64::INFINITY,
        ];
        let mut astar = AStar {
            model,
            width: grid.width(),
            height: grid.height(),
            stride,
            uniform: false,
            window: 0,
            exact: false,
            meta,
            search: Search {
                float: vec![f64::INFINITY; cells],
                exact: Vec::new(),
                parent: vec![NO_PARENT; cells],
                // Each cell is touched at most once a query.
                touched: vec![0; cells],
                n_touched: 0,
                reclassed: false,
            },
            enter,
            buckets: BucketQueue::default(),
            heap: OpenList::default(),
            record: false,
            expanded: Vec::new(),
            reached: None,
        };
        for iy in 0..h {
            for ix in 0..w {
                astar.update_moves((iy + 1) * stride + ix + 1);
            }
        }
        for (g, m) in astar.search.float.iter_mut().zip(&astar.meta) {
            *g = f64::unseen(passable(&astar.enter, m.class));
        }
        #[expect(
            clippy::float_cmp,
            reason = "exact: the costs are the model's constants"
        )]
        let uniform = enter.iter().all(|&c| c == 1.0 || c == f64::INFINITY);
        astar.uniform = uniform;
        // A consistent heuristic keeps a successor's f within twice the
        // largest step cost of its parent's: the ring covers that.
        let step = enter
            .iter()
            .copied()
            .filter(|c| c.is_finite())
            .fold(0.0, f64::max)
            * astar.diagonal();
        astar.window = fixed_f(2.0 * step) + 1;
        // Under `octile` an h fits in i32 too: (width + height)·DIAGONAL.
        let span = (w + h + 4) as u64 * Exact::DIAGONAL as u64;
        astar.exact = model == CostModel::Octile && uniform && span < 1 << 30;
        astar
    }

    /// Recomputes the legal-move mask of padded cell `p`.
    fn update_moves(&mut self, p: usize) {
        let passable =
            |q: isize| self.enter[usize::from(self.meta[q as usize].class & 3)].is_finite();
        let offsets = self.offsets();
        let stride = self.stride as isize;
        let mut mask = 0u8;
        if self.meta[p].class != WALL {
            for (k, &(dx, dy)) in DIRS.iter().enumerate() {
                let v = p as isize + offsets[k];
                let legal = match self.model {
                    CostModel::Course => self.meta[v as usize].class != WALL,
                    CostModel::Octile => {
                        passable(v)
                            && (dx == 0
                                || dy == 0
                                || (passable(v - stride * dy as isize)
                                    && passable(v - dx as isize)))
                    }
                };
                mask |= u8::from(legal) << k;
            }
        }
        self.meta[p].moves = mask;
    }

    /// The cost model this planner searches under.
    pub fn cost_model(&self) -> CostModel {
        self.model
    }

    /// Whether later searches record the expanded cells, in order.
    pub fn set_record_expanded(&mut self, record: bool) {
        self.record = record;
    }

    /// Changes one cell of the planner's copy of the grid (ignored outside
    /// it); O(1): the move masks of the cell and its neighbours are redone.
    pub fn set_state(&mut self, cell: Cell, state: CellState) {
        let Some(p) = self.padded(cell) else {
            return;
        };
        let p = p as usize;
        self.meta[p].class = state as u8;
        self.search.forget(p, passable(&self.enter, state as u8));
        self.search.reclassed = true;
        for dy in [-1isize, 0, 1] {
            for dx in [-1isize, 0, 1] {
                let q = p as isize + dy * self.stride as isize + dx;
                self.update_moves(q as usize);
            }
        }
    }

    /// Bytes of the per-cell buffers, the grid copy included, a cell of the
    /// grid with a one-cell border: class and moves 2, g 8 (`f64`) or 4
    /// (exact integers), parent 1, the touched list 4: 15 or 11 bytes. The
    /// open list is extra, O(pushes).
    pub fn buffer_bytes(&self) -> usize {
        let s = &self.search;
        self.meta.len() * std::mem::size_of::<Meta>()
            + s.float.len() * std::mem::size_of::<f64>()
            + s.exact.len() * std::mem::size_of::<i32>()
            + s.parent.len()
            + s.touched.len() * std::mem::size_of::<u32>()
    }

    fn padded(&self, c: Cell) -> Option<u32> {
        (c.ix < self.width && c.iy < self.height)
            .then(|| ((c.iy as usize + 1) * self.stride + c.ix as usize + 1) as u32)
    }

    /// Index offsets of the moves in `DIRS`, on the padded grid.
    fn offsets(&self) -> [isize; 8] {
        let stride = self.stride as isize;
        DIRS.map(|(dx, dy)| dy as isize * stride + dx as isize)
    }

    fn unpadded(&self, p: u32) -> Cell {
        let p = p as usize;
        Cell::new((p % self.stride - 1) as u32, (p / self.stride - 1) as u32)
    }

    /// Searches from `start` to `goal`; returns the path cost, or `None` when
    /// no path exists (or an end is outside the grid, or the goal cannot be
    /// entered), and the
    /// statistics. Allocates nothing once the buffers have grown; the path
    /// is then available from [`AStar::write_path`].
    pub fn search(&mut self, start: Cell, goal: Cell, h: Heuristic) -> (Option<f64>, SearchStats) {
        let t0 = Instant::now();
        let exact = self.exact && exact_heuristic(h);
        self.begin(exact);
        let mut stats = SearchStats::default();
        let (Some(s), Some(t)) = (self.padded(start), self.padded(goal)) else {
            return (None, stats);
        };
        // The start may be any cell (a robot can stand where the world has
        // changed under it); the goal must be enterable.
        if !passable(&self.enter, self.meta[t as usize].class) {
            stats.elapsed = t0.elapsed();
            return (None, stats);
        }
        let mut found = None;
        if exact {
            match self.run_exact(s, t, h.kind, &mut stats) {
                Ended::Reached(g) => found = Some(Exact::to_cost(g)),
                Ended::Exhausted => {}
                Ended::TooCostly => {
                    // Costs beyond the integers' range on this grid: the
                    // planner uses f64 from now on.
                    self.exact = false;
                    self.begin(false);
                    found = self.run_float(s, t, h, &mut stats);
                }
            }
        } else {
            found = self.run_float(s, t, h, &mut stats);
        }
        self.reached = found.map(|_| t);
        // A* looks at the cells it expands, one by one.
        stats.scanned = stats.expanded;
        stats.elapsed = t0.elapsed();
        (found, stats)
    }

    /// The query constants for goal `t`.
    fn query(stride: usize, t: u32, record: Option<&mut Vec<u32>>) -> Query<'_> {
        let stride = stride as u32;
        Query {
            offsets: DIRS.map(|(dx, dy)| dy as isize * stride as isize + dx as isize),
            stride,
            row_magic: (u64::MAX / u64::from(stride)).wrapping_add(1),
            goal: t,
            goal_xy: (t % stride, t / stride),
            record,
        }
    }

    /// One search from `s` to `t` on exact integer costs.
    fn run_exact(
        &mut self,
        s: u32,
        t: u32,
        h: HeuristicKind,
        stats: &mut SearchStats,
    ) -> Ended<i32> {
        let mut q = Self::query(self.stride, t, self.record.then_some(&mut self.expanded));
        let search = &mut self.search;
        let cells = Cells {
            meta: &self.meta,
            g: &mut search.exact,
            parent: &mut search.parent,
            touched: &mut search.touched,
            n_touched: &mut search.n_touched,
        };
        run_exact(cells, &mut self.buckets, &mut q, h, s, stats)
    }

    /// One search from `s` to `t` on `f64` costs; the goal's cost.
    fn run_float(&mut self, s: u32, t: u32, h: Heuristic, stats: &mut SearchStats) -> Option<f64> {
        let diagonal = self.diagonal();
        let factor = [1.0, 1.0, 1.0, 1.0, diagonal, diagonal, diagonal, diagonal];
        let mut q = Self::query(self.stride, t, self.record.then_some(&mut self.expanded));
        let search = &mut self.search;
        let cells = Cells {
            meta: &self.meta,
            g: &mut search.float,
            parent: &mut search.parent,
            touched: &mut search.touched,
            n_touched: &mut search.n_touched,
        };
        let (enter, buckets) = (self.enter, &mut self.buckets);
        let ended = match (h.is_admissible(self.model), self.uniform) {
            (true, true) => {
                run_float::<_, true>(cells, buckets, &mut q, factor, enter, h, s, stats)
            }
            (true, false) => {
                run_float::<_, false>(cells, buckets, &mut q, factor, enter, h, s, stats)
            }
            (false, _) => {
                run_float::<_, false>(cells, &mut self.heap, &mut q, factor, enter, h, s, stats)
            }
        };
        match ended {
            Ended::Reached(g) => Some(g),
            Ended::Exhausted | Ended::TooCostly => None,
        }
    }

    /// The factor on a diagonal move's entering cost.
    fn diagonal(&self) -> f64 {
        match self.model {
            CostModel::Course => 1.0,
            CostModel::Octile => SQRT_2,
        }
    }

    /// Starts a query on exact or `f64` costs: forgets the last one's cells, clears the open lists
    /// and the expanded record without freeing them.
    fn begin(&mut self, exact: bool) {
        self.search.reset(&self.meta, &self.enter);
        self.search.use_exact(exact, &self.meta, &self.enter);
        if exact {
            self.buckets.reset(Exact::BUCKET_SHIFT, Exact::WINDOW);
        } else {
            self.buckets.reset(BUCKET_SHIFT, self.window);
        }
        self.heap.clear();
        self.expanded.clear();
        self.reached = None;
    }

    /// Writes the last search's path (start first) into `out`, replacing its
    /// contents; returns `false`, leaving `out` empty, when it found none.
    pub fn write_path(&self, out: &mut Vec<Cell>) -> bool {
        out.clear();
        let Some(mut p) = self.reached else {
            return false;
        };
        let offsets = self.offsets();
        loop {
            out.push(self.unpadded(p));
            let k = self.search.parent[p as usize];
            if k == NO_PARENT {
                break;
            }
            p = (p as isize - offsets[k as usize]) as u32;
        }
        out.reverse();
        true
    }

    /// The cells the last search expanded, in order, with their g (cost from
    /// the start), when recording was on.
    pub fn expanded(&self) -> impl ExactSizeIterator<Item = (Cell, f64)> + '_ {
        let s = &self.search;
        self.expanded.iter().map(move |&p| {
            let g = if s.exact.is_empty() {
                s.float[p as usize].abs()
            } else {
                Exact::to_cost(s.exact[p as usize] & i32::MAX)
            };
            (self.unpadded(p), g)
        })
    }

    /// Searches and returns the path (or `None`) and the statistics.
    pub fn plan(&mut self, start: Cell, goal: Cell, h: Heuristic) -> (Option<Path>, SearchStats) {
        let (cost, stats) = self.search(start, goal, h);
        let path = cost.map(|cost| {
            let mut cells = Vec::new();
            self.write_path(&mut cells);
            Path { cells, cost }
        });
        (path, stats)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point2;

    fn open_grid(w: u32, h: u32) -> OccupancyGrid {
        OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, w, h, 1 << 20).unwrap()
    }

    #[test]
    #[expect(
        clippy::float_cmp,
        reason = "exact: the decoding must give the very f64 that a + b√2 rounds to"
    )]
    fn exact_costs_decode_to_a_plus_b_root_two() {
        for (a, b) in [
            (0, 0),
            (1, 0),
            (0, 1),
            (13_000, 0),
            (3, 9_000),
            (4_000, 6_500),
        ] {
            let g = a * Exact::UNIT + b * Exact::DIAGONAL;
            assert!(g <= Exact::LIMIT);
            assert_eq!(Exact::to_cost(g), f64::from(a) + f64::from(b) * SQRT_2);
        }
        assert_eq!(
            (Exact::DIAGONAL_INVERSE * i64::from(Exact::DIAGONAL)) % i64::from(Exact::UNIT),
            1
        );
    }

    #[test]
    fn astar_start_equals_goal_is_zero_cost_one_cell() {
        let g = open_grid(3, 3);
        let mut a = AStar::new(&g, CostModel::Octile);
        let (p, stats) = a.plan(
            Cell::new(1, 1),
            Cell::new(1, 1),
            Heuristic::new(HeuristicKind::Octile),
        );
        let p = p.unwrap();
        assert_eq!(p.cells, vec![Cell::new(1, 1)]);
        assert!(p.cost.abs() < f64::EPSILON);
        assert_eq!(stats.expanded, 1);
    }

    #[test]
    fn astar_octile_forbids_corner_cutting() {
        // . #
        // # .   the diagonal between two touching walls is illegal.
        let mut g = open_grid(2, 2);
        g.set(Cell::new(1, 1), CellState::Occupied);
        g.set(Cell::new(0, 0), CellState::Occupied);
        let mut a = AStar::new(&g, CostModel::Octile);
        let (cost, _) = a.search(
            Cell::new(0, 1),
            Cell::new(1, 0),
            CostModel::Octile.default_heuristic(),
        );
        assert_eq!(cost, None);
        let mut c = AStar::new(&g, CostModel::Course);
        let (cost, _) = c.search(
            Cell::new(0, 1),
            Cell::new(1, 0),
            CostModel::Course.default_heuristic(),
        );
        assert_eq!(cost, Some(1.0));
    }

    #[test]
    fn astar_forgets_the_last_query_when_cells_change_between_queries() {
        // A 5 x 3 corridor; blocking the middle column's cells, which the
        // first query touched, must take effect in the next one, and
        // unblocking them must restore the first cost.
        let g = open_grid(5, 3);
        let mut a = AStar::new(&g, CostModel::Octile);
        let h = CostModel::Octile.default_heuristic();
        let (s, t) = (Cell::new(0, 1), Cell::new(4, 1));
        assert_eq!(a.search(s, t, h).0, Some(4.0));
        for iy in 0..2 {
            a.set_state(Cell::new(2, iy), CellState::Occupied);
        }
        let around = a.search(s, t, h).0.unwrap();
        assert!((around - (2.0 + 2.0 * SQRT_2)).abs() < 1e-9, "{around}");
        a.set_state(Cell::new(2, 2), CellState::Occupied);
        assert_eq!(a.search(s, t, h).0, None);
        for iy in 0..3 {
            a.set_state(Cell::new(2, iy), CellState::Free);
        }
        assert_eq!(a.search(s, t, h).0, Some(4.0));
        let mut path = Vec::new();
        assert!(a.write_path(&mut path));
        assert_eq!(path.len(), 5);
    }
}
