//! Cell-by-cell decisions: where the robot goes next from the cell it is
//! on. Every planner is a [`Pilot`], so one loop walks a grid and another
//! drives a body with any of them, and a robot that ends a move in a cell it
//! was not sent to simply asks again from there.
//!
//! - [`Pilot::offline`]: A* once with full knowledge of the grid at the
//!   start; it plans again (on the same knowledge) only when the robot is
//!   off its path.
//! - [`Pilot::online`]: the course's online A*, which evaluates only the 8
//!   neighbours of the robot's cell (see [`online_astar`](super::online_astar)).
//! - [`Pilot::sensing`]: sensing-limited navigation with D* Lite or repeated
//!   A* (see [`navigate`](super::navigate)).

use super::{OnlineVariant, ReplanEvent, Replanner, RunLimits, Walk, visible_cells};
use crate::grid::{Cell, CellState, OccupancyGrid, Truth};
use crate::plan::{AStar, CostModel, DStarLite, Heuristic, OfflinePlanner, Outcome, SearchStats};

/// Whether `c` is a cell of `grid` that `model` lets a path enter.
fn passable(grid: &OccupancyGrid, model: CostModel, c: Cell) -> bool {
    grid.get(c).is_some_and(|s| model.passable(s))
}

/// The most cells [`escape`] looks through for a way out.
const ESCAPE_SEARCH: usize = 1 << 16;

/// The first move from `here` toward the nearest cell `model` lets a path
/// enter (fewest 8-connected moves, through any cells; ties to the first
/// found in the grid's neighbour order), or `None` when none is within
/// [`ESCAPE_SEARCH`] cells.
fn escape(grid: &OccupancyGrid, model: CostModel, here: Cell) -> Option<Cell> {
    let mut from = std::collections::HashMap::new();
    let mut queue = std::collections::VecDeque::from([here]);
    from.insert(here, here);
    while let Some(c) = queue.pop_front() {
        if c != here && passable(grid, model, c) {
            // Walk back to the move out of `here`.
            let mut step = c;
            while from[&step] != here {
                step = from[&step];
            }
            return Some(step);
        }
        if from.len() > ESCAPE_SEARCH {
            return None;
        }
        for n in grid.neighbours(c) {
            if let std::collections::hash_map::Entry::Vacant(e) = from.entry(n) {
                e.insert(c);
                queue.push_back(n);
            }
        }
    }
    None
}

/// What a pilot decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Decision {
    /// The robot is on the goal cell.
    Arrived,
    /// Go to this 8-adjacent cell.
    Next(Cell),
    /// No path on what the pilot knows.
    NoPath,
    /// Trapped: no neighbour the pilot may enter.
    Stuck,
}

/// A planner that decides one move at a time.
pub struct Pilot {
    model: CostModel,
    goal: Cell,
    /// Where the robot was at the last decision.
    last: Option<Cell>,
    /// The cell the last decision chose.
    chosen: Option<Cell>,
    /// Moves decided so far.
    moves: usize,
    /// Cells of the plan the robot went through past the cell it was sent
    /// to, before the last decision (see [`Pilot::take_passed`]).
    passed: Vec<Cell>,
    inner: Inner,
}

enum Inner {
    Offline {
        planner: Box<OfflinePlanner>,
        h: Heuristic,
        /// The rest of the plan, next cell last.
        path: Vec<Cell>,
        /// Searches run (the first plan included).
        searches: usize,
        /// Their effort summed: cells (jump points) expanded, cells
        /// looked at.
        effort: Effort,
    },
    Online(OnlineState),
    Sensing {
        planner: Box<SensingPlanner>,
        known: OccupancyGrid,
        range_cells: f64,
        replans: Vec<ReplanEvent>,
    },
}

/// The summed effort of an offline pilot's searches.
#[derive(Debug, Clone, Copy, Default)]
struct Effort {
    expanded: u64,
    scanned: u64,
}

/// The replanner's state.
pub(super) enum SensingPlanner {
    DStar(DStarLite),
    AStar {
        astar: AStar,
        /// The rest of the current plan, next cell last.
        path: Vec<Cell>,
    },
}

impl Pilot {
    /// A* with full knowledge of `grid` (a snapshot: the pilot never senses).
    pub fn offline(grid: &OccupancyGrid, model: CostModel, h: Heuristic, goal: Cell) -> Self {
        let astar = OfflinePlanner::AStar(Box::new(AStar::new(grid, model)));
        Pilot::searching(astar, model, h, goal)
    }

    /// An offline planner already built for a grid under `model` (A* or
    /// jump point search: see [`OfflinePlanner`]), searching with `h`.
    pub fn searching(planner: OfflinePlanner, model: CostModel, h: Heuristic, goal: Cell) -> Self {
        Pilot::with(
            model,
            goal,
            Inner::Offline {
                planner: Box::new(planner),
                h,
                path: Vec::new(),
                searches: 0,
                effort: Effort::default(),
            },
        )
    }

    /// The course's online A* on a grid of `grid`'s size.
    pub fn online(
        grid: &OccupancyGrid,
        model: CostModel,
        h: Heuristic,
        goal: Cell,
        variant: OnlineVariant,
    ) -> Self {
        Pilot::with(
            model,
            goal,
            Inner::Online(OnlineState {
                variant,
                h,
                visited: vec![false; grid.len()],
                learned: Vec::new(),
                evaluated: 0,
                steps: 0,
            }),
        )
    }

    /// Sensing-limited navigation on a grid shaped like `grid`: the robot
    /// knows only what it has sensed within `range_cells` cell sides (unknown
    /// cells are assumed free), and `replanner` repairs or redoes its plan.
    pub fn sensing(
        grid: &OccupancyGrid,
        model: CostModel,
        replanner: Replanner,
        start: Cell,
        goal: Cell,
        range_cells: f64,
    ) -> Self {
        let mut known = grid.clone();
        for i in 0..known.len() {
            let c = known.cell_at(i);
            known.set(c, CellState::Free);
        }
        let planner = match replanner {
            Replanner::DStarLite => {
                SensingPlanner::DStar(DStarLite::new(&known, model, start, goal))
            }
            Replanner::ReplanAStar => SensingPlanner::AStar {
                astar: AStar::new(&known, model),
                path: Vec::new(),
            },
        };
        Pilot::with(
            model,
            goal,
            Inner::Sensing {
                planner: Box::new(planner),
                known,
                range_cells,
                replans: Vec::new(),
            },
        )
    }

    fn with(model: CostModel, goal: Cell, inner: Inner) -> Self {
        Pilot {
            model,
            goal,
            last: None,
            chosen: None,
            moves: 0,
            passed: Vec::new(),
            inner,
        }
    }

    /// The goal cell.
    pub fn goal(&self) -> Cell {
        self.goal
    }

    /// The cells of the plan the robot went through past the cell it was
    /// sent to, before the last decision, `here` last (the offline pilot,
    /// which carries on along its plan from there; empty otherwise):
    /// moves of the plan the robot made without a decision of their own.
    pub fn take_passed(&mut self) -> Vec<Cell> {
        std::mem::take(&mut self.passed)
    }

    /// Decides the next move of a robot on `here`, with the true grid now
    /// `truth` (what the pilot may sense of it depends on the pilot).
    pub fn decide(&mut self, truth: &OccupancyGrid, here: Cell) -> Decision {
        let first = self.last.is_none();
        let moved = self.last != Some(here);
        if moved && !first {
            self.moves += 1;
        }
        let at = Moment {
            here,
            goal: self.goal,
            model: self.model,
            first,
            moved,
            expected: self.chosen == Some(here),
            steps: self.moves,
        };
        self.last = Some(here);
        let model = self.model;
        let decision = match &mut self.inner {
            Inner::Offline {
                planner,
                h,
                path,
                searches,
                effort,
            } => {
                // A robot that ended further along the plan (it overshot
                // the cell it was sent to) carries on from there: the cells
                // it went through are the plan's.
                let skipped = skip_to(path, here);
                let on_plan = skipped.is_some();
                self.passed = skipped.unwrap_or_default();
                offline_decision(planner, *h, path, (searches, effort), at, on_plan)
            }
            Inner::Online(state) => {
                if here == at.goal {
                    Decision::Arrived
                } else if first
                    && !(passable(truth, model, here) && passable(truth, model, at.goal))
                {
                    Decision::NoPath
                } else {
                    state.step(truth, model, at.goal, here)
                }
            }
            Inner::Sensing {
                planner,
                known,
                range_cells,
                replans,
            } => sensing_decision(planner, known, *range_cells, replans, truth, at),
        };
        let decision = out_of_margin(decision, truth, model, here);
        self.chosen = match decision {
            Decision::Next(c) => Some(c),
            _ => None,
        };
        decision
    }

    /// Up to `limit` cells the plan goes through after `next` (the last
    /// decision), nearest first; empty when the pilot plans no further
    /// (the online A*) or `next` is the goal.
    pub fn plan_after(&self, limit: usize) -> Vec<Cell> {
        let Some(next) = self.chosen.filter(|&c| c != self.goal) else {
            return Vec::new();
        };
        // A stored plan has its next cell last.
        let stored = |path: &[Cell]| -> Vec<Cell> {
            path.iter().rev().skip(1).take(limit).copied().collect()
        };
        match &self.inner {
            Inner::Offline { path, .. } => stored(path),
            Inner::Online(_) => Vec::new(),
            Inner::Sensing { planner, .. } => match planner.as_ref() {
                SensingPlanner::DStar(d) => {
                    std::iter::successors(d.next_from(next), |&c| d.next_from(c))
                        .take(limit)
                        .collect()
                }
                SensingPlanner::AStar { path, .. } => stored(path),
            },
        }
    }

    /// How far the pilot senses, in cell sides (`None`: it knows the whole
    /// grid). The online A* senses the 8 neighbours: one cell side.
    pub fn sensed_ahead(&self) -> Option<f64> {
        match &self.inner {
            Inner::Offline { .. } => None,
            Inner::Online(_) => Some(1.0),
            Inner::Sensing { range_cells, .. } => Some(*range_cells),
        }
    }

    /// Every replan of a sensing pilot, in order (empty for the others).
    pub fn replans(&self) -> &[ReplanEvent] {
        match &self.inner {
            Inner::Sensing { replans, .. } => replans,
            _ => &[],
        }
    }

    /// Planning effort so far: cells expanded (offline and sensing pilots;
    /// jump points for jump point search) or neighbours evaluated (online
    /// pilots).
    pub fn effort(&self) -> u64 {
        match &self.inner {
            Inner::Offline { effort, .. } => effort.expanded,
            Inner::Online(state) => state.evaluated,
            Inner::Sensing { replans, .. } => replans.iter().map(|r| r.expanded).sum(),
        }
    }

    /// Cells looked at so far ([`SearchStats::scanned`]): the cells jump
    /// point search's jumps scanned; for the pilots that go cell by cell,
    /// [`Pilot::effort`].
    pub fn scanned(&self) -> u64 {
        match &self.inner {
            Inner::Offline { effort, .. } => effort.scanned,
            _ => self.effort(),
        }
    }

    /// Bytes of the pilot's search buffers, from their sizes: the A*'s
    /// per-cell arrays and its plan (offline), the visited flags and
    /// learned costs (online), the replanner's buffers and the known map
    /// (sensing).
    pub fn search_bytes(&self) -> u64 {
        use std::mem::size_of;
        let bytes = match &self.inner {
            Inner::Offline { planner, path, .. } => {
                planner.buffer_bytes() + path.capacity() * size_of::<Cell>()
            }
            Inner::Online(state) => {
                state.visited.capacity() + state.learned.capacity() * size_of::<f64>()
            }
            Inner::Sensing { planner, known, .. } => {
                known.len() * size_of::<crate::grid::CellState>()
                    + match planner.as_ref() {
                        SensingPlanner::DStar(d) => d.buffer_bytes(),
                        SensingPlanner::AStar { astar, path } => {
                            astar.buffer_bytes() + path.capacity() * size_of::<Cell>()
                        }
                    }
            }
        };
        bytes as u64
    }

    /// Plans made so far: searches of the offline pilot, replans of a
    /// sensing pilot, and for the online A* one a decision (each is a
    /// one-step search from the robot's cell; `gridnav plan`'s `replans`
    /// counts the same).
    pub fn plans(&self) -> usize {
        match &self.inner {
            Inner::Offline { searches, .. } => *searches,
            Inner::Online(state) => state.steps,
            Inner::Sensing { replans, .. } => replans.len(),
        }
    }

    /// Takes the replans out (a sensing pilot's), leaving none.
    pub fn take_replans(&mut self) -> Vec<ReplanEvent> {
        match &mut self.inner {
            Inner::Sensing { replans, .. } => std::mem::take(replans),
            _ => Vec::new(),
        }
    }
}

/// The course's online A* as a pilot: what it has visited and learned.
#[derive(Debug, Clone)]
struct OnlineState {
    variant: OnlineVariant,
    h: Heuristic,
    visited: Vec<bool>,
    /// LRTA*'s learned heuristic (Revisit), filled on first use.
    learned: Vec<f64>,
    /// Neighbours evaluated.
    evaluated: u64,
    /// Decisions made (one-step searches).
    steps: usize,
}

impl OnlineState {
    /// One step of the course's online A*: evaluate the passable
    /// neighbours of `here` by step cost + h, pick the best (ties to the
    /// one nearer the goal in a straight line), and learn (Revisit).
    fn step(
        &mut self,
        truth: &OccupancyGrid,
        model: CostModel,
        goal: Cell,
        here: Cell,
    ) -> Decision {
        self.steps += 1;
        let h = self.h;
        let estimate = |c: Cell| h.estimate(c.ix.abs_diff(goal.ix), c.iy.abs_diff(goal.iy));
        self.visited[truth.index(here)] = true;
        let mut best: Option<(f64, u64, Cell)> = None;
        for next in truth.neighbours(here) {
            let Some(step) = model.step_cost(truth, here, next) else {
                continue;
            };
            if self.variant == OnlineVariant::NoRevisit && self.visited[truth.index(next)] {
                continue;
            }
            self.evaluated += 1;
            let hn = match self.variant {
                OnlineVariant::Revisit if !self.learned.is_empty() => {
                    self.learned[truth.index(next)]
                }
                _ => estimate(next),
            }
            .max(estimate(next));
            let value = step + hn;
            let (gx, gy) = (next.ix.abs_diff(goal.ix), next.iy.abs_diff(goal.iy));
            let tie = u64::from(gx) * u64::from(gx) + u64::from(gy) * u64::from(gy);
            if best.is_none_or(|(v, t, _)| value.total_cmp(&v).then(tie.cmp(&t)).is_lt()) {
                best = Some((value, tie, next));
            }
        }
        let Some((value, _, next)) = best else {
            return Decision::Stuck;
        };
        if self.variant == OnlineVariant::Revisit {
            if self.learned.is_empty() {
                self.learned = (0..truth.len())
                    .map(|i| estimate(truth.cell_at(i)))
                    .collect();
            }
            let i = truth.index(here);
            self.learned[i] = self.learned[i].max(value);
        }
        // Only cells the robot stood on count as visited (it marks `here`
        // above): a robot that landed elsewhere than it was sent may still
        // enter the cell it missed.
        Decision::Next(next)
    }
}

/// Where a pilot decides: the robot's cell, and what its last moves say.
#[derive(Clone, Copy)]
struct Moment {
    /// The robot's cell.
    here: Cell,
    /// The goal cell.
    goal: Cell,
    /// The cost model.
    model: CostModel,
    /// Whether this is the walk's first decision.
    first: bool,
    /// Whether the robot is in another cell than at the last decision.
    moved: bool,
    /// Whether the robot is in the cell it was last sent to.
    expected: bool,
    /// The moves made so far.
    steps: usize,
}

/// The offline pilot's decision `at`: arrived on the goal, else the plan's
/// next cell, searched again (counted in `searches` and `effort`) first,
/// when the robot is off the plan (not where it was sent, nor further along
/// it: `on_plan`) or the plan is used up.
fn offline_decision(
    planner: &mut OfflinePlanner,
    h: Heuristic,
    path: &mut Vec<Cell>,
    (searches, effort): (&mut usize, &mut Effort),
    at: Moment,
    on_plan: bool,
) -> Decision {
    if at.here == at.goal {
        return Decision::Arrived;
    }
    if at.first || !(at.expected || on_plan) || path.is_empty() {
        let (cost, stats) = planner.search(at.here, at.goal, h);
        *searches += 1;
        effort.expanded += stats.expanded;
        effort.scanned += stats.scanned;
        path.clear();
        if cost.is_some() {
            planner.write_path(path);
            path.reverse();
            path.pop();
        }
    }
    path.last().map_or(Decision::NoPath, |&c| Decision::Next(c))
}

/// The sensing pilot's decision `at`: it senses `truth` within
/// `range_cells` into `known` and tells the planner what changed; arrived
/// on the goal, else the plan's next cell, replanned (and recorded in
/// `replans`) first when the walk begins, the map changed, the robot left
/// the plan or the plan has no next cell.
fn sensing_decision(
    planner: &mut SensingPlanner,
    known: &mut OccupancyGrid,
    range_cells: f64,
    replans: &mut Vec<ReplanEvent>,
    truth: &OccupancyGrid,
    at: Moment,
) -> Decision {
    let Moment {
        here,
        goal,
        first,
        moved,
        ..
    } = at;
    let on_plan = moved && !first && planner.moved(here);
    let changed = sense(truth, known, here, range_cells);
    planner.learn(&changed);
    if here == goal {
        return Decision::Arrived;
    }
    let mut next = if first {
        None
    } else {
        planner.next_after_move()
    };
    if first || !changed.is_empty() || (moved && !at.expected && !on_plan) || next.is_none() {
        let before = next;
        let (effort, cost_to_go, planned) = planner.replan(at.model, here, goal);
        replans.push(ReplanEvent {
            step: at.steps,
            at: here,
            changed: changed.len(),
            expanded: effort.expanded,
            pushes: effort.pushes,
            cost_to_go,
            switched: !first && planned != before,
        });
        next = planned;
    }
    next.map_or(Decision::NoPath, Decision::Next)
}

/// A robot that ended a move inside its planning margin (a cell the cost
/// model forbids, say an inflated one under `octile`) has no path from
/// there: its `decision` (no path, stuck) becomes the nearest cell it may
/// plan from.
fn out_of_margin(
    decision: Decision,
    truth: &OccupancyGrid,
    model: CostModel,
    here: Cell,
) -> Decision {
    match decision {
        Decision::NoPath | Decision::Stuck if !passable(truth, model, here) => {
            escape(truth, model, here).map_or(decision, Decision::Next)
        }
        d => d,
    }
}

/// Copies what the robot at `at` senses of `truth` into `known`; returns the
/// cells whose known state changed, with their new state.
fn sense(
    truth: &OccupancyGrid,
    known: &mut OccupancyGrid,
    at: Cell,
    range: f64,
) -> Vec<(Cell, CellState)> {
    let mut changed = Vec::new();
    for c in visible_cells(truth, at, range) {
        let s = truth.state(c);
        if known.state(c) != s {
            known.set(c, s);
            changed.push((c, s));
        }
    }
    changed
}

impl SensingPlanner {
    /// Copies newly known cells into the planner's map.
    fn learn(&mut self, changed: &[(Cell, CellState)]) {
        for &(c, s) in changed {
            match self {
                SensingPlanner::DStar(d) => {
                    d.set_cell(c, s);
                }
                SensingPlanner::AStar { astar, .. } => astar.set_state(c, s),
            }
        }
    }

    /// Replans from `here`. Returns the effort (cells expanded, open-list
    /// insertions; no time), the cost to go and the next cell.
    fn replan(
        &mut self,
        model: CostModel,
        here: Cell,
        goal: Cell,
    ) -> (SearchStats, Option<f64>, Option<Cell>) {
        match self {
            SensingPlanner::DStar(d) => {
                let (expanded, pushes) = (d.expanded(), d.pushes());
                d.compute();
                let effort = SearchStats {
                    expanded: d.expanded() - expanded,
                    pushes: d.pushes() - pushes,
                    scanned: d.expanded() - expanded,
                    ..SearchStats::default()
                };
                (effort, d.cost(), d.next())
            }
            SensingPlanner::AStar { astar, path } => {
                let (cost, stats) = astar.search(here, goal, model.default_heuristic());
                path.clear();
                if cost.is_some() {
                    astar.write_path(path);
                    path.reverse();
                    path.pop();
                }
                (stats, cost, path.last().copied())
            }
        }
    }

    /// Tells the planner the robot moved; returns whether it is still on
    /// the current plan.
    fn moved(&mut self, here: Cell) -> bool {
        match self {
            SensingPlanner::DStar(d) => {
                d.move_to(here);
                false
            }
            SensingPlanner::AStar { path, .. } => skip_to(path, here).is_some(),
        }
    }

    /// The next cell of the current plan, before any replan.
    fn next_after_move(&self) -> Option<Cell> {
        match self {
            SensingPlanner::DStar(d) => d.next(),
            SensingPlanner::AStar { path, .. } => path.last().copied(),
        }
    }
}

/// Walks `pilot`'s decisions on `truth` one cell a step from `start`,
/// within `limits`: the loop guard ends the run with `stuck` after
/// `limits.max_steps` moves, a move the truth forbids (the world changed
/// under the robot) with `stuck`, the time limit with `timeout`.
pub fn walk_pilot(
    truth: &mut Truth,
    pilot: &mut Pilot,
    model: CostModel,
    start: Cell,
    limits: &RunLimits,
) -> Walk {
    let mut walk = Walk::begin(truth, start);
    let mut here = start;
    let mut steps = 0;
    loop {
        if steps == limits.max_steps && here != pilot.goal() {
            walk.outcome = Outcome::Stuck;
            return walk;
        }
        let next = match pilot.decide(truth.grid(), here) {
            Decision::Arrived => return walk,
            Decision::NoPath => {
                walk.outcome = Outcome::NoPath;
                return walk;
            }
            Decision::Stuck => {
                walk.outcome = Outcome::Stuck;
                return walk;
            }
            Decision::Next(next) => next,
        };
        let Some(step) = model.step_cost(truth.grid(), here, next) else {
            walk.outcome = Outcome::Stuck;
            return walk;
        };
        if !walk.step(truth, limits, next, step) {
            return walk;
        }
        here = next;
        steps += 1;
    }
}

/// Drops the cells of `path` (the rest of a plan, next cell last) up to and
/// including `here`; returns whether `here` was on it.
/// Drops the plan's cells up to `here` (a stored plan has its next cell
/// last) when `here` is on it; returns the cells dropped after the next
/// one, `here` last, or `None` when `here` is not on the plan.
fn skip_to(path: &mut Vec<Cell>, here: Cell) -> Option<Vec<Cell>> {
    let k = path.iter().rposition(|&c| c == here)?;
    let passed = path[k..path.len().saturating_sub(1)]
        .iter()
        .rev()
        .copied()
        .collect();
    path.truncate(k);
    Some(passed)
}
