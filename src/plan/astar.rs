//! A* search on an 8-connected occupancy grid (Hart, Nilsson and Raphael,
//! "A Formal Basis for the Heuristic Determination of Minimum Cost Paths",
//! 1968). Dijkstra's algorithm is A* with the zero heuristic.
//!
//! The planner keeps flat arrays over the grid with a one-cell wall border:
//! per cell its class (free, inflated, occupied, wall) and a bit mask of the
//! moves legal out of it under the cost model (so the inner loop checks
//! neither bounds nor corners), 2 bytes; its `g`, 8 bytes, whose sign bit
//! marks it closed, whose +∞ marks it unseen and whose -∞ marks it
//! impassable, so under uniform costs (`octile`) the inner loop reads one
//! word per neighbour and no class; and the move from its parent, 1 byte.
//! A query records the cells it touched (4 bytes a cell at most) and the
//! next one resets only those, so a query's work is O(touched), not
//! O(grid). The legal neighbours are tested without branching on the
//! outcome, and a successor that ties the current f, which the open list
//! would hand back next anyway, is expanded without the queue.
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
use super::{CostModel, Heuristic, HeuristicKind, Path, SearchStats};
use crate::grid::{Cell, CellState, MOVES, OccupancyGrid};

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

/// The search state of every cell: `g` (infinite: unseen in this query;
/// sign bit set: closed, with g = -value), the move from the parent, and
/// the cells whose `g` this query set.
struct Search {
    g: Vec<f64>,
    parent: Vec<u8>,
    /// One slot a cell; the first `n_touched` are this query's.
    touched: Vec<u32>,
    n_touched: usize,
}

impl Search {
    /// Forgets the last query: O(cells it touched).
    fn reset(&mut self, meta: &[Meta], enter: &[f64; 4]) {
        for &c in &self.touched[..self.n_touched] {
            self.g[c as usize] = unseen(enter, meta[c as usize].class);
        }
        self.n_touched = 0;
    }
}

/// The g of a cell no search has reached: infinite, or -∞ when it cannot
/// be entered (so it is never improved).
fn unseen(enter: &[f64; 4], class: u8) -> f64 {
    if enter[usize::from(class & 3)].is_finite() {
        f64::INFINITY
    } else {
        f64::NEG_INFINITY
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
    fn key(f: f64, tie: u32, cell: u32) -> u128;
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

    /// f in fixed point (`fixed_f`), so pushes and ties need no conversion.
    #[inline]
    fn key(f: f64, tie: u32, cell: u32) -> u128 {
        (u128::from(fixed_f(f)) << 64) | (u128::from(tie) << 32) | u128::from(cell)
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
    fn key(f: f64, tie: u32, cell: u32) -> u128 {
        open_list::key(f, tie, cell)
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
    /// Multiplies the entering cost: 1 straight, 1 or √2 diagonal.
    factor: [f64; 8],
    enter: [f64; 4],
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

/// The A* loop, for one open list and one heuristic (`h(dx, dy)`).
/// Returns the goal's cost when reached.
///
/// `UNIFORM`: every passable cell costs the same to enter (1), and the
/// impassable ones have g = -∞ (never improved), so the loop reads no
/// cell class.
fn run<Q: Frontier, H: Fn(u32, u32) -> f64, const UNIFORM: bool>(
    meta: &[Meta],
    search: &mut Search,
    open: &mut Q,
    q: &mut Query,
    h: H,
    start: u32,
    stats: &mut SearchStats,
) -> Option<f64> {
    let (tx, ty) = q.goal_xy;
    let Search {
        g,
        parent,
        touched,
        n_touched,
    } = search;
    g[start as usize] = 0.0;
    parent[start as usize] = NO_PARENT;
    touched[*n_touched] = start;
    *n_touched += 1;
    open.push(Q::key(0.0, 0, start));
    let (mut expanded, mut pushes) = (0, 1);
    let mut batch = [0u128; 8];
    let mut next = open.pop();
    while let Some(u) = next {
        let gu = g[u as usize];
        if gu.is_sign_negative() {
            next = open.pop();
            continue;
        }
        g[u as usize] = -gu;
        expanded += 1;
        if let Some(r) = q.record.as_deref_mut() {
            r.push(u);
        }
        if u == q.goal {
            stats.expanded = expanded;
            stats.pushes = pushes;
            return Some(gu);
        }
        let moves = meta[u as usize].moves;
        let uy = q.row_of(u);
        let ux = u - uy * q.stride;
        // Two passes. The first tests the legal neighbours without a branch
        // (a closed cell's g is negative, an impassable one's -∞: neither
        // improves) and collects the improved ones: whether a neighbour
        // improves is data-dependent and would mispredict often. The second
        // pushes those few.
        let mut improved = [0u8; 8];
        let mut n = 0;
        let mut test = |k: usize| {
            let v = (u as isize + q.offsets[k]) as usize;
            improved[n & 7] = k as u8;
            n += usize::from(gu + step::<UNIFORM>(q, meta, k, v) < g[v]);
        };
        if moves == u8::MAX {
            // All 8 legal (open space, the common case): a fixed loop.
            (0..8).for_each(&mut test);
        } else {
            let mut legal = moves;
            while legal != 0 {
                test(legal.trailing_zeros() as usize);
                legal &= legal - 1;
            }
        }
        let mut count = 0;
        for &k in &improved[..n] {
            let k = usize::from(k);
            let v = (u as isize + q.offsets[k]) as usize;
            let gn = gu + step::<UNIFORM>(q, meta, k, v);
            touched[*n_touched] = v as u32;
            *n_touched += usize::from(g[v] == f64::INFINITY);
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
    }
    stats.expanded = expanded;
    stats.pushes = pushes;
    None
}

/// The cost of move `k` into cell `v`.
#[inline]
fn step<const UNIFORM: bool>(q: &Query, meta: &[Meta], k: usize, v: usize) -> f64 {
    if UNIFORM {
        q.factor[k]
    } else {
        q.enter[usize::from(meta[v].class & 3)] * q.factor[k]
    }
}

/// Runs the loop with the heuristic's kind fixed at compile time.
fn run_with<Q: Frontier, const UNIFORM: bool>(
    meta: &[Meta],
    search: &mut Search,
    open: &mut Q,
    q: &mut Query,
    h: Heuristic,
    start: u32,
    stats: &mut SearchStats,
) -> Option<f64> {
    let s = h.scale;
    match h.kind {
        HeuristicKind::Zero => {
            run::<_, _, UNIFORM>(meta, search, open, q, |_, _| 0.0, start, stats)
        }
        HeuristicKind::Chebyshev => run::<_, _, UNIFORM>(
            meta,
            search,
            open,
            q,
            |dx: u32, dy: u32| s * f64::from(dx.max(dy)),
            start,
            stats,
        ),
        HeuristicKind::Manhattan => run::<_, _, UNIFORM>(
            meta,
            search,
            open,
            q,
            |dx: u32, dy: u32| s * (f64::from(dx) + f64::from(dy)),
            start,
            stats,
        ),
        HeuristicKind::Octile => run::<_, _, UNIFORM>(
            meta,
            search,
            open,
            q,
            |dx: u32, dy: u32| {
                let (a, b) = (f64::from(dx), f64::from(dy));
                s * (a.max(b) + (SQRT_2 - 1.0) * a.min(b))
            },
            start,
            stats,
        ),
        HeuristicKind::Euclidean => run::<_, _, UNIFORM>(
            meta,
            search,
            open,
            q,
            |dx, dy| h.estimate(dx, dy),
            start,
            stats,
        ),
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
            meta,
            search: Search {
                g: vec![f64::INFINITY; cells],
                parent: vec![NO_PARENT; cells],
                // Each cell is touched at most once a query.
                touched: vec![0; cells],
                n_touched: 0,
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
        for (g, m) in astar.search.g.iter_mut().zip(&astar.meta) {
            *g = unseen(&astar.enter, m.class);
        }
        // Exact: the costs are the model's constants.
        #[allow(clippy::float_cmp)]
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
        self.search.g[p] = unseen(&self.enter, state as u8);
        for dy in [-1isize, 0, 1] {
            for dx in [-1isize, 0, 1] {
                let q = p as isize + dy * self.stride as isize + dx;
                self.update_moves(q as usize);
            }
        }
    }

    /// Bytes of the per-cell buffers, the grid copy included (15 a cell of
    /// the grid with a one-cell border: class and moves 2, g 8, parent 1,
    /// the touched list 4; the open list is extra, O(pushes)).
    pub fn buffer_bytes(&self) -> usize {
        let s = &self.search;
        self.meta.len() * std::mem::size_of::<Meta>()
            + s.g.len() * std::mem::size_of::<f64>()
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
        self.begin();
        let mut stats = SearchStats::default();
        let (Some(s), Some(t)) = (self.padded(start), self.padded(goal)) else {
            return (None, stats);
        };
        // The start may be any cell (a robot can stand where the world has
        // changed under it); the goal must be enterable.
        if !self.enter[usize::from(self.meta[t as usize].class & 3)].is_finite() {
            stats.elapsed = t0.elapsed();
            return (None, stats);
        }
        let stride = self.stride as u32;
        let diagonal = self.diagonal();
        let uniform = self.uniform;
        let mut q = Query {
            offsets: self.offsets(),
            factor: [1.0, 1.0, 1.0, 1.0, diagonal, diagonal, diagonal, diagonal],
            enter: self.enter,
            stride,
            row_magic: (u64::MAX / u64::from(stride)).wrapping_add(1),
            goal: t,
            goal_xy: (t % stride, t / stride),
            record: self.record.then_some(&mut self.expanded),
        };
        let (meta, search) = (&self.meta, &mut self.search);
        let found = match (h.is_admissible(self.model), uniform) {
            (true, true) => {
                run_with::<_, true>(meta, search, &mut self.buckets, &mut q, h, s, &mut stats)
            }
            (true, false) => {
                run_with::<_, false>(meta, search, &mut self.buckets, &mut q, h, s, &mut stats)
            }
            (false, _) => {
                run_with::<_, false>(meta, search, &mut self.heap, &mut q, h, s, &mut stats)
            }
        };
        self.reached = found.map(|_| t);
        stats.elapsed = t0.elapsed();
        (found, stats)
    }

    /// The factor on a diagonal move's entering cost.
    fn diagonal(&self) -> f64 {
        match self.model {
            CostModel::Course => 1.0,
            CostModel::Octile => SQRT_2,
        }
    }

    /// Starts a query: forgets the last one's cells, clears the open lists
    /// and the expanded record without freeing them.
    fn begin(&mut self) {
        self.search.reset(&self.meta, &self.enter);
        self.buckets.reset(BUCKET_SHIFT, self.window);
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
        self.expanded
            .iter()
            .map(|&p| (self.unpadded(p), self.search.g[p as usize].abs()))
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
    use crate::world::Point2;

    fn open_grid(w: u32, h: u32) -> OccupancyGrid {
        OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, w, h, 1 << 20).unwrap()
    }

    #[test]
    fn astar_start_equals_goal_is_zero_cost_one_cell() {
        let g = open_grid(3, 3);
        let mut a = AStar::new(&g, CostModel::Octile);
        let (p, stats) = a.plan(
            Cell::new(1, 1),
            Cell::new(1, 1),
            Heuristic::new(super::super::HeuristicKind::Octile),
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
