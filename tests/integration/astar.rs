//! A* against a brute-force Dijkstra, path validity, and reuse without
//! allocation.

use gridnav::grid::{Cell, CellState, MovingAiMap};
use gridnav::plan::{AStar, CostModel, Heuristic, HeuristicKind, Path};
use rand::SeedableRng;
use rand::rngs::StdRng;

use crate::alloc_count::allocations;
use crate::support::{Rules, brute_force_costs, data, random_cell, random_grid};

fn rules(model: CostModel) -> Rules {
    match model {
        CostModel::Course => Rules::Course,
        CostModel::Octile => Rules::Octile,
    }
}

/// Checks that `path` is a legal, connected path from `start` to `goal` whose
/// recomputed step costs add up to its cost.
fn assert_valid_path(
    g: &gridnav::OccupancyGrid,
    model: CostModel,
    path: &Path,
    start: Cell,
    goal: Cell,
) {
    assert_eq!(path.cells.first(), Some(&start));
    assert_eq!(path.cells.last(), Some(&goal));
    for w in path.cells.windows(2) {
        let (dx, dy) = (w[0].ix.abs_diff(w[1].ix), w[0].iy.abs_diff(w[1].iy));
        assert!(
            dx <= 1 && dy <= 1 && dx + dy > 0,
            "cells {} -> {} are not adjacent",
            w[0],
            w[1]
        );
    }
    let steps = path.step_costs(g, model).expect("every move is legal");
    let sum: f64 = steps.iter().sum();
    assert!(
        (sum - path.cost).abs() < 1e-9 * path.cost.max(1.0),
        "sum {sum} vs cost {}",
        path.cost
    );
}

#[test]
fn astar_cost_equals_brute_force_dijkstra_on_random_grids() {
    let mut checked = 0;
    for model in [CostModel::Course, CostModel::Octile] {
        for seed in 0..40u64 {
            let (w, h) = (8 + (seed % 13) as u32, 6 + (seed % 17) as u32);
            let g = random_grid(seed, w, h, 0.1 + 0.02 * (seed % 15) as f64);
            let mut rng = StdRng::seed_from_u64(seed ^ 0x00ab_cdef);
            let mut astar = AStar::new(&g, model);
            for _ in 0..6 {
                let start = random_cell(&mut rng, &g);
                let dist = brute_force_costs(&g, rules(model), start);
                for _ in 0..5 {
                    let goal = random_cell(&mut rng, &g);
                    let truth = dist[g.index(goal)];
                    // The start may be blocked (a robot stands there); the goal may not.
                    let endpoints_ok = model.passable(g.state(goal));
                    // Besides the default and Dijkstra, two admissible
                    // heuristics whose f steps by fractions, so successors
                    // land inside the open list's current bucket.
                    let others = match model {
                        CostModel::Course => ["euclidean/2", "manhattan/3"],
                        CostModel::Octile => ["euclidean", "chebyshev"],
                    };
                    for h in [
                        model.default_heuristic(),
                        Heuristic::new(HeuristicKind::Zero),
                        others[0].parse().unwrap(),
                        others[1].parse().unwrap(),
                    ] {
                        assert!(h.is_admissible(model));
                        let (path, _) = astar.plan(start, goal, h);
                        match path {
                            Some(p) => {
                                assert!(
                                    (p.cost - truth).abs() < 1e-9 * truth.max(1.0),
                                    "{model} seed {seed} {start}->{goal}: A* {} vs Dijkstra {truth}",
                                    p.cost
                                );
                                assert_valid_path(&g, model, &p, start, goal);
                            }
                            None => assert!(
                                truth.is_infinite() || !endpoints_ok,
                                "{model} seed {seed} {start}->{goal}: A* found none, Dijkstra {truth}"
                            ),
                        }
                        checked += 1;
                    }
                }
            }
        }
    }
    assert_eq!(checked, 2 * 40 * 6 * 5 * 4);
}

#[test]
fn astar_unreachable_goal_returns_none() {
    let mut g = random_grid(1, 9, 9, 0.0);
    for iy in 0..9 {
        g.set(Cell::new(4, iy), CellState::Occupied);
    }
    let mut astar = AStar::new(&g, CostModel::Octile);
    let (cost, stats) = astar.search(
        Cell::new(0, 0),
        Cell::new(8, 8),
        CostModel::Octile.default_heuristic(),
    );
    assert_eq!(cost, None);
    // Every free cell west of the wall was expanded, and nothing else.
    assert_eq!(stats.expanded, 4 * 9);
    let mut out = vec![Cell::new(0, 0)];
    assert!(!astar.write_path(&mut out));
    assert!(out.is_empty());
    // Under course the wall is dear but passable: one occupied cell entered.
    let mut course = AStar::new(&g, CostModel::Course);
    let (cost, _) = course.search(
        Cell::new(0, 0),
        Cell::new(8, 8),
        CostModel::Course.default_heuristic(),
    );
    assert_eq!(cost, Some(1000.0 + 7.0));
}

#[test]
fn astar_set_state_changes_later_searches() {
    let g = random_grid(2, 5, 1, 0.0);
    let mut astar = AStar::new(&g, CostModel::Octile);
    let h = CostModel::Octile.default_heuristic();
    assert_eq!(
        astar.search(Cell::new(0, 0), Cell::new(4, 0), h).0,
        Some(4.0)
    );
    astar.set_state(Cell::new(2, 0), CellState::Occupied);
    assert_eq!(astar.search(Cell::new(0, 0), Cell::new(4, 0), h).0, None);
}

#[test]
fn astar_records_expanded_cells_in_order_from_the_start() {
    let g = random_grid(3, 12, 12, 0.2);
    let mut astar = AStar::new(&g, CostModel::Course);
    astar.set_record_expanded(true);
    let (_, stats) = astar.search(
        Cell::new(0, 0),
        Cell::new(11, 11),
        CostModel::Course.default_heuristic(),
    );
    let expanded: Vec<_> = astar.expanded().collect();
    assert_eq!(expanded.len() as u64, stats.expanded);
    assert_eq!(expanded[0], (Cell::new(0, 0), 0.0));
    assert_eq!(expanded.last().unwrap().0, Cell::new(11, 11));
    // With a consistent heuristic, f never decreases along the expansion order.
    let h = CostModel::Course.default_heuristic();
    let f = |&(c, g): &(Cell, f64)| g + h.estimate(c.ix.abs_diff(11), c.iy.abs_diff(11));
    for w in expanded.windows(2) {
        assert!(f(&w[1]) >= f(&w[0]) - 1e-9);
    }
}

#[test]
fn astar_search_allocates_nothing_after_warm_up() {
    let map = MovingAiMap::load(&data().join("movingai/maps/dao/arena.map")).unwrap();
    let mut astar = AStar::new(&map.grid, CostModel::Octile);
    let h = CostModel::Octile.default_heuristic();
    let (a, b) = (map.cell(3, 3).unwrap(), map.cell(45, 45).unwrap());
    let pairs: Vec<(Cell, Cell)> = (0..20u32)
        .map(|i| {
            (
                map.cell(2 + i, 2 + i).unwrap(),
                map.cell(46 - i, 40 - i).unwrap(),
            )
        })
        .filter(|&(s, t)| {
            map.grid.state(s) == CellState::Free && map.grid.state(t) == CellState::Free
        })
        .collect();
    assert!(pairs.len() > 5);
    // Warm-up: grows the open list to its high-water mark.
    for &(s, t) in &pairs {
        astar.search(s, t, h);
    }
    astar.search(a, b, h);
    let mut path = Vec::with_capacity(1024);
    let before = allocations();
    let mut total = 0.0;
    for &(s, t) in &pairs {
        if let (Some(c), _) = astar.search(s, t, h) {
            total += c;
            astar.write_path(&mut path);
        }
    }
    assert_eq!(allocations() - before, 0, "searches allocated");
    assert!(total > 0.0);
}

#[test]
fn astar_search_buffers_are_at_most_sixteen_bytes_a_cell() {
    let g = random_grid(4, 512, 512, 0.1);
    let mut astar = AStar::new(&g, CostModel::Octile);
    // 15 bytes per cell of the grid with its border: class and moves 2,
    // g 8 (f64), parent 1, the touched list 4.
    let padded = 514 * 514;
    assert_eq!(astar.buffer_bytes(), padded * 15);
    assert!(astar.buffer_bytes() <= 512 * 512 * 16);
    let (s, t) = (Cell::new(0, 0), Cell::new(511, 511));
    let octile = CostModel::Octile.default_heuristic();
    let euclidean: Heuristic = "euclidean".parse().unwrap();
    // The octile heuristic runs on exact integer costs: g is 4 bytes, and
    // the f64 array is freed, not kept beside it.
    let exact = astar.search(s, t, octile).0.unwrap();
    assert_eq!(astar.buffer_bytes(), padded * 11);
    // Euclidean needs f64 again; both find the same cost.
    let float = astar.search(s, t, euclidean).0.unwrap();
    assert_eq!(astar.buffer_bytes(), padded * 15);
    assert!((exact - float).abs() < 1e-9 * float, "{exact} vs {float}");
}

/// A serpentine under `octile`: full walls on every odd row, each with one
/// gap, at alternating ends.
fn serpentine(w: u32, h: u32) -> gridnav::OccupancyGrid {
    let mut g = random_grid(0, w, h, 0.0);
    for iy in (1..h).step_by(2) {
        for ix in 0..w {
            g.set(Cell::new(ix, iy), CellState::Occupied);
        }
        let gap = if (iy / 2) % 2 == 0 { w - 1 } else { 0 };
        g.set(Cell::new(gap, iy), CellState::Free);
    }
    g
}

#[test]
fn astar_octile_costs_beyond_the_exact_integer_range_fall_back_to_f64() {
    // The exact integers hold costs up to 13 290; this path is longer.
    let g = serpentine(201, 141);
    let mut astar = AStar::new(&g, CostModel::Octile);
    let h = CostModel::Octile.default_heuristic();
    let (start, goal) = (Cell::new(0, 0), Cell::new(200, 140));
    let truth = brute_force_costs(&g, Rules::Octile, start)[g.index(goal)];
    assert!(truth > 13_290.0, "{truth}");
    let path = astar
        .plan(start, goal, h)
        .0
        .expect("the serpentine has a path");
    assert!(
        (path.cost - truth).abs() < 1e-9 * truth,
        "{} vs {truth}",
        path.cost
    );
    assert_valid_path(&g, CostModel::Octile, &path, start, goal);
    // The planner stays on f64 from then on, and stays right.
    assert_eq!(astar.buffer_bytes(), 203 * 143 * 15);
    let near = Cell::new(0, 2);
    let dist = brute_force_costs(&g, Rules::Octile, near);
    let (cost, _) = astar.search(near, Cell::new(100, 4), h);
    assert_eq!(cost, Some(dist[g.index(Cell::new(100, 4))]));
}

#[test]
fn astar_exact_and_f64_costs_agree_and_expand_alike_on_movingai_maps() {
    // The octile heuristic (exact integers) against euclidean (f64), which
    // is admissible under octile too: the same costs; and Dijkstra (zero,
    // exact) expands at least as many cells as either.
    let name = "movingai/maps/dao/den312d.map";
    let map = MovingAiMap::load(&data().join(name)).unwrap();
    let mut astar = AStar::new(&map.grid, CostModel::Octile);
    let mut rng = StdRng::seed_from_u64(7);
    let euclidean: Heuristic = "euclidean".parse().unwrap();
    let mut reached = 0;
    for _ in 0..40 {
        let (s, t) = (
            random_cell(&mut rng, &map.grid),
            random_cell(&mut rng, &map.grid),
        );
        let (exact, se) = astar.search(s, t, CostModel::Octile.default_heuristic());
        let (float, sf) = astar.search(s, t, euclidean);
        let (zero, sz) = astar.search(s, t, Heuristic::new(HeuristicKind::Zero));
        match (exact, float, zero) {
            (Some(a), Some(b), Some(c)) => {
                assert!((a - b).abs() < 1e-9 * b.max(1.0) && (a - c).abs() < 1e-9 * b.max(1.0));
                assert!(sz.expanded >= se.expanded && se.expanded <= sf.expanded);
                reached += 1;
            }
            (None, None, None) => {}
            other => panic!("{s}->{t}: {other:?}"),
        }
    }
    assert!(reached > 10, "{reached}");
}

#[test]
fn online_astar_reaches_every_ds1_goal_along_a_connected_walk() {
    use gridnav::grid::Truth;
    use gridnav::plan::{OnlineVariant, Outcome, RunLimits, online_astar};
    let limits = RunLimits {
        max_steps: 100_000,
        speed: 0.5,
        time_limit: None,
    };
    let world = gridnav::World::ds1();
    for case in &world.cases {
        let grid =
            gridnav::OccupancyGrid::from_world(&world, &world.grid(&case.grid).unwrap().params)
                .unwrap();
        let (s, t) = (
            grid.cell_of(case.start).unwrap(),
            grid.cell_of(case.goal).unwrap(),
        );
        for variant in [OnlineVariant::NoRevisit, OnlineVariant::Revisit] {
            let model = CostModel::Course;
            let w = online_astar(
                &mut Truth::fixed(grid.clone()),
                model,
                model.default_heuristic(),
                s,
                t,
                variant,
                &limits,
            );
            assert_eq!(w.outcome, Outcome::Reached, "{} {variant:?}", case.name);
            let path = Path {
                cells: w.cells.clone(),
                cost: w.cost,
            };
            assert_valid_path(&grid, model, &path, s, t);
            // Online never beats the offline optimum.
            let mut astar = AStar::new(&grid, model);
            let optimal = astar.search(s, t, model.default_heuristic()).0.unwrap();
            assert!(
                w.cost >= optimal - 1e-9,
                "{}: {} < {optimal}",
                case.name,
                w.cost
            );
        }
    }
}
