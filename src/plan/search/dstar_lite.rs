//! D* Lite (Koenig and Likhachev, "D* Lite", AAAI 2002; the optimized
//! version of their Figure 4): incremental replanning on a grid whose cells
//! change while the robot moves.
//!
//! The search runs backward, from the goal to the robot, over the planner's
//! own copy of the map (the *known* map: cells the robot has not sensed are
//! assumed free). `g(s)` is the cost from `s` to the goal found so far and
//! `rhs(s)` its one-step lookahead, `min over successors s' of c(s, s') +
//! g(s')`; a cell is consistent when the two agree. After a change, only the
//! cells whose costs it affects are re-examined, and the priority queue is
//! keyed by `[min(g, rhs) + h(start, s) + km, min(g, rhs)]`, where `km`
//! grows by `h(last, start)` each time the robot has moved before a
//! replan, so that old keys stay lower bounds without reordering the queue.
//! Moves and their costs are those of the cost model ([`CostModel::step_cost`]),
//! with the model's tight heuristic. Costs, keys and `km` are computed
//! exactly (`a + b·√2`, see `exact_cost.rs`): D* Lite's termination test
//! compares keys whose first parts are often mathematically equal, and
//! floating-point rounding there can stop a repair early.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::exact_cost::ExactCost;
use crate::grid::{Cell, CellState, OccupancyGrid};
use crate::plan::CostModel;

/// A D* Lite key: `k1 = min(g, rhs) + h(start, s) + km`, then the tie
/// breaks among equal `k1`: locally under-consistent cells (`g < rhs`)
/// first, by smaller `g` (the paper's second component); then the others
/// by larger `rhs`, nearest the robot first, so that a plateau of equal
/// `k1` is searched toward the robot instead of flooded; last, the cell
/// nearer the robot in a straight line (squared distance), as A* breaks
/// its ties toward the goal. On a plateau the search then heads for the
/// robot's row or column first, so the plan leaves the robot along an axis
/// and takes its diagonals near the goal: a wall the robot discovers beside
/// it, cell by cell, seldom lies on the plan.
type Key = (ExactCost, u8, ExactCost, Reverse<ExactCost>, u64);

/// A D* Lite planner for one goal.
///
/// ```
/// use gridnav::{OccupancyGrid, Point2, grid::{Cell, CellState}, plan::{CostModel, DStarLite}};
/// let known = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 10, 3, 1 << 10).unwrap();
/// let mut d = DStarLite::new(&known, CostModel::Octile, Cell::new(0, 1), Cell::new(9, 1));
/// d.compute();
/// assert_eq!(d.cost(), Some(9.0));
/// // A wall across the middle row but for one gap: the plan is repaired.
/// d.set_cell(Cell::new(5, 1), CellState::Occupied);
/// d.set_cell(Cell::new(5, 0), CellState::Occupied);
/// d.compute();
/// assert!((d.cost().unwrap() - (7.0 + 2.0 * std::f64::consts::SQRT_2)).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct DStarLite {
    known: OccupancyGrid,
    model: CostModel,
    start: Cell,
    last: Cell,
    goal: Cell,
    km: ExactCost,
    g: Vec<ExactCost>,
    rhs: Vec<ExactCost>,
    /// The key a cell is queued under (`None`: not queued).
    queued: Vec<Option<Key>>,
    open: BinaryHeap<Reverse<(Key, u32)>>,
    expanded: u64,
    pushes: u64,
}

impl DStarLite {
    /// Bytes of its buffers: the known map, `g`, `rhs` and the queued keys a
    /// cell, and the open list's entries.
    pub fn buffer_bytes(&self) -> usize {
        use std::mem::size_of;
        self.known.len() * size_of::<crate::grid::CellState>()
            + (self.g.capacity() + self.rhs.capacity()) * size_of::<ExactCost>()
            + self.queued.capacity() * size_of::<Option<Key>>()
            + self.open.capacity() * size_of::<Reverse<(Key, u32)>>()
    }

    /// A planner on the `known` map (copied) from `start` to `goal`, with the
    /// cost model's tight heuristic.
    pub fn new(known: &OccupancyGrid, model: CostModel, start: Cell, goal: Cell) -> Self {
        let n = known.len();
        let mut d = DStarLite {
            known: known.clone(),
            model,
            start,
            last: start,
            goal,
            km: ExactCost::ZERO,
            g: vec![ExactCost::INFINITY; n],
            rhs: vec![ExactCost::INFINITY; n],
            queued: vec![None; n],
            open: BinaryHeap::new(),
            expanded: 0,
            pushes: 0,
        };
        let gi = d.known.index(goal);
        d.rhs[gi] = ExactCost::ZERO;
        let key = d.key(goal);
        d.enqueue(goal, key);
        d
    }

    /// The planner's map.
    pub fn known(&self) -> &OccupancyGrid {
        &self.known
    }

    /// Cells expanded (made consistent or under-consistent) so far.
    pub fn expanded(&self) -> u64 {
        self.expanded
    }

    /// Queue insertions (a cell whose key changed is inserted again) so far.
    pub fn pushes(&self) -> u64 {
        self.pushes
    }

    /// The robot's cell.
    pub fn start(&self) -> Cell {
        self.start
    }

    /// The model's tight heuristic between two cells, exactly: Chebyshev
    /// under `course`, octile under `octile`.
    fn hdist(&self, a: Cell, b: Cell) -> ExactCost {
        let (dx, dy) = (
            i64::from(a.ix.abs_diff(b.ix)),
            i64::from(a.iy.abs_diff(b.iy)),
        );
        let (hi, lo) = (dx.max(dy), dx.min(dy));
        match self.model {
            CostModel::Course => ExactCost::new(hi, 0),
            CostModel::Octile => ExactCost::new(hi - lo, lo),
        }
    }

    fn key(&self, s: Cell) -> Key {
        let i = self.known.index(s);
        let m = self.g[i].min(self.rhs[i]);
        let k1 = m + self.hdist(self.start, s) + self.km;
        let (dx, dy) = (
            u64::from(s.ix.abs_diff(self.start.ix)),
            u64::from(s.iy.abs_diff(self.start.iy)),
        );
        let near = dx * dx + dy * dy;
        if self.g[i] < self.rhs[i] {
            (k1, 0, m, Reverse(ExactCost::ZERO), near)
        } else {
            (k1, 1, ExactCost::ZERO, Reverse(m), near)
        }
    }

    fn enqueue(&mut self, s: Cell, key: Key) {
        let i = self.known.index(s);
        self.queued[i] = Some(key);
        self.open.push(Reverse((key, i as u32)));
        self.pushes += 1;
    }

    /// The queue's top (cell and key), dropping entries that are stale.
    fn top(&mut self) -> Option<(Cell, Key)> {
        while let Some(&Reverse((key, i))) = self.open.peek() {
            if self.queued[i as usize] == Some(key) {
                return Some((self.known.cell_at(i as usize), key));
            }
            self.open.pop();
        }
        None
    }

    fn neighbours(&self, c: Cell) -> impl Iterator<Item = Cell> + '_ {
        self.known.neighbours(c)
    }

    /// The cost of the move `from -> to` on the known map, exactly.
    fn edge(&self, from: Cell, to: Cell) -> ExactCost {
        let Some(c) = self.model.step_cost(&self.known, from, to) else {
            return ExactCost::INFINITY;
        };
        let diagonal = from.ix != to.ix && from.iy != to.iy;
        match self.model {
            // Course moves cost whole numbers (1 or 1000).
            CostModel::Course => ExactCost::new(c as i64, 0),
            CostModel::Octile if diagonal => ExactCost::new(0, 1),
            CostModel::Octile => ExactCost::new(1, 0),
        }
    }

    /// `rhs(s)` from scratch: the best successor's cost plus its g.
    fn lookahead(&self, s: Cell) -> ExactCost {
        if s == self.goal {
            return ExactCost::ZERO;
        }
        self.neighbours(s)
            .map(|n| self.edge(s, n) + self.g[self.known.index(n)])
            .min()
            .unwrap_or(ExactCost::INFINITY)
    }

    fn update_vertex(&mut self, s: Cell) {
        let i = self.known.index(s);
        if self.g[i] == self.rhs[i] {
            self.queued[i] = None;
        } else {
            let key = self.key(s);
            self.enqueue(s, key);
        }
    }

    /// Repairs the plan until the robot's cell is consistent and no queued
    /// key is below its own (`ComputeShortestPath`; the loop condition is
    /// the basic version's, `rhs != g`, so the robot's cell always ends
    /// consistent).
    pub fn compute(&mut self) {
        while let Some((u, old)) = self.top() {
            let si = self.known.index(self.start);
            let start_key = self.key(self.start);
            if old >= start_key && self.rhs[si] == self.g[si] {
                break;
            }
            let ui = self.known.index(u);
            let new = self.key(u);
            if old < new {
                self.enqueue(u, new);
                continue;
            }
            self.expanded += 1;
            if self.g[ui] > self.rhs[ui] {
                self.g[ui] = self.rhs[ui];
                self.queued[ui] = None;
                let gu = self.g[ui];
                let preds: Vec<Cell> = self.neighbours(u).collect();
                for p in preds {
                    if p != self.goal {
                        let pi = self.known.index(p);
                        self.rhs[pi] = self.rhs[pi].min(self.edge(p, u) + gu);
                    }
                    self.update_vertex(p);
                }
            } else {
                let g_old = self.g[ui];
                self.g[ui] = ExactCost::INFINITY;
                let mut affected: Vec<Cell> = self.neighbours(u).collect();
                affected.push(u);
                for p in affected {
                    let pi = self.known.index(p);
                    let via_u = self.rhs[pi] == self.edge(p, u) + g_old;
                    if p != self.goal && (via_u || p == u) {
                        self.rhs[pi] = self.lookahead(p);
                    }
                    self.update_vertex(p);
                }
            }
        }
    }

    /// The cost from the robot's cell to the goal on the known map, once
    /// [`DStarLite::compute`] has run (`None`: no path).
    pub fn cost(&self) -> Option<f64> {
        let v = self.g[self.known.index(self.start)];
        v.is_finite().then(|| v.to_f64())
    }

    /// The best next cell from the robot's cell (`None` at the goal or when
    /// no path). Ties go to the cell nearer the goal in a straight line.
    pub fn next(&self) -> Option<Cell> {
        self.next_from(self.start)
    }

    /// The best next cell from `from` on the current costs (`None` at the
    /// goal or when no path): a lookahead along the plan, exact on the
    /// cells the last [`DStarLite::compute`] made consistent.
    pub fn next_from(&self, from: Cell) -> Option<Cell> {
        if from == self.goal || !self.known.contains(from) {
            return None;
        }
        let mut best: Option<(ExactCost, u64, Cell)> = None;
        for n in self.neighbours(from) {
            let v = self.edge(from, n) + self.g[self.known.index(n)];
            if !v.is_finite() {
                continue;
            }
            let (dx, dy) = (
                u64::from(n.ix.abs_diff(self.goal.ix)),
                u64::from(n.iy.abs_diff(self.goal.iy)),
            );
            let tie = dx * dx + dy * dy;
            if best.is_none_or(|(bv, bt, _)| v.cmp(&bv).then(tie.cmp(&bt)).is_lt()) {
                best = Some((v, tie, n));
            }
        }
        best.map(|b| b.2)
    }

    /// Moves the robot to `cell` (the next replan accounts for the move).
    pub fn move_to(&mut self, cell: Cell) {
        self.start = cell;
    }

    /// Changes one cell of the known map; the cells whose lookahead it can
    /// change (its 3 x 3 neighbourhood) are re-examined. Returns whether the
    /// state changed.
    pub fn set_cell(&mut self, cell: Cell, state: CellState) -> bool {
        if self.known.get(cell) == Some(state) || !self.known.contains(cell) {
            return false;
        }
        if self.last != self.start {
            self.km = self.km + self.hdist(self.last, self.start);
            self.last = self.start;
        }
        self.known.set(cell, state);
        let mut around: Vec<Cell> = self.neighbours(cell).collect();
        around.push(cell);
        for s in around {
            if s != self.goal {
                let si = self.known.index(s);
                self.rhs[si] = self.lookahead(s);
            }
            self.update_vertex(s);
        }
        true
    }
}
