//! Sensing-limited replanning: D* Lite against a fresh A* after random
//! changes, and navigation runs on the shipped worlds.

use gridnav::grid::Truth;
use gridnav::grid::{Cell, CellState};
use gridnav::plan::{AStar, CostModel, DStarLite, Outcome, Replanner, RunLimits, navigate};

const LIMITS: RunLimits = RunLimits {
    max_steps: 100_000,
    speed: 0.5,
    time_limit: None,
};
use gridnav::{OccupancyGrid, World};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use crate::support::{random_cell, random_grid, root};

fn free_cell(rng: &mut StdRng, g: &OccupancyGrid) -> Cell {
    loop {
        let c = random_cell(rng, g);
        if g.state(c) == CellState::Free {
            return c;
        }
    }
}

/// Random worlds per cost model (more in release would only take longer).
const SEEDS: u64 = 30;

#[test]
fn dstar_lite_cost_equals_fresh_astar_after_random_changes() {
    let mut checks = 0;
    for model in [CostModel::Course, CostModel::Octile] {
        for seed in 0..SEEDS {
            let (w, h) = (10 + (seed % 9) as u32, 8 + (seed % 13) as u32);
            let grid = random_grid(500 + seed, w, h, 0.15 + 0.01 * (seed % 10) as f64);
            let mut rng = StdRng::seed_from_u64(seed);
            let (start, goal) = (free_cell(&mut rng, &grid), free_cell(&mut rng, &grid));
            let mut d = DStarLite::new(&grid, model, start, goal);
            for round in 0..15 {
                d.compute();
                let mut astar = AStar::new(d.known(), model);
                let fresh = astar.search(d.start(), goal, model.default_heuristic()).0;
                match (d.cost(), fresh) {
                    (Some(a), Some(b)) => assert!(
                        (a - b).abs() < 1e-9 * b.max(1.0),
                        "{model} seed {seed} round {round}: D* Lite {a}, A* {b}"
                    ),
                    (a, b) => assert_eq!(a, b, "{model} seed {seed} round {round}"),
                }
                checks += 1;
                // Following the plan (best next cell, no further repair)
                // reaches the goal at the planned cost.
                if let Some(planned) = d.cost() {
                    let mut walker = d.clone();
                    let mut walked = 0.0;
                    while walker.start() != goal {
                        let here = walker.start();
                        let n = walker.next().expect("a next cell on a planned path");
                        walked += model.step_cost(d.known(), here, n).expect("a legal move");
                        walker.move_to(n);
                        assert!(
                            walked <= planned + 1e-9,
                            "{model} seed {seed} round {round}: walked past the plan"
                        );
                    }
                    assert!(
                        (walked - planned).abs() < 1e-9 * planned.max(1.0),
                        "{model} seed {seed} round {round}: walked {walked}, planned {planned}"
                    );
                }
                // Walk a few steps along the plan, then change some cells,
                // near the robot and anywhere.
                for _ in 0..rng.random_range(0..3) {
                    if let Some(n) = d.next() {
                        d.move_to(n);
                    }
                }
                for k in 0..rng.random_range(1..6) {
                    let c = if k % 2 == 0 {
                        let s = d.start();
                        let x = i64::from(s.ix) + rng.random_range(-2..=2);
                        let y = i64::from(s.iy) + rng.random_range(-2..=2);
                        Cell::new(
                            x.clamp(0, i64::from(w) - 1) as u32,
                            y.clamp(0, i64::from(h) - 1) as u32,
                        )
                    } else {
                        random_cell(&mut rng, &grid)
                    };
                    if c == d.start() || c == goal {
                        continue;
                    }
                    let s = match rng.random_range(0..3) {
                        0 => CellState::Free,
                        1 => CellState::Inflated,
                        _ => CellState::Occupied,
                    };
                    d.set_cell(c, s);
                }
            }
        }
    }
    assert_eq!(checks, 2 * SEEDS as usize * 15);
}

fn case_cells(world: &World, case: &str) -> (OccupancyGrid, Cell, Cell) {
    let c = world.case(case).unwrap();
    let grid = OccupancyGrid::from_world(world, &world.grid(&c.grid).unwrap().params).unwrap();
    let (s, t) = (
        grid.cell_of(c.start).unwrap(),
        grid.cell_of(c.goal).unwrap(),
    );
    (grid, s, t)
}

#[test]
fn navigate_reaches_the_goal_without_entering_blocked_cells_and_dstar_expands_less() {
    let trap = World::load(&root().join("worlds/trap.toml")).unwrap();
    let rooms = World::load(&root().join("worlds/rooms.toml")).unwrap();
    for (world, case, range) in [
        (&trap, "escape-fine", 1.0),
        (&rooms, "sw-to-se", 1.0),
        (&rooms, "sw-to-se", 4.0),
    ] {
        let (grid, s, t) = case_cells(world, case);
        let mut expanded = Vec::new();
        for replanner in [Replanner::DStarLite, Replanner::ReplanAStar] {
            let run = navigate(
                &mut Truth::fixed(grid.clone()),
                CostModel::Octile,
                replanner,
                s,
                t,
                range,
                &LIMITS,
            );
            assert_eq!(run.walk.outcome, Outcome::Reached, "{case} {replanner:?}");
            assert_eq!(run.walk.cells.last(), Some(&t));
            for w in run.walk.cells.windows(2) {
                assert!(
                    CostModel::Octile.step_cost(&grid, w[0], w[1]).is_some(),
                    "{case}: illegal move {} -> {}",
                    w[0],
                    w[1]
                );
            }
            assert!(
                run.replans.len() > 1,
                "{case}: obstacles were discovered on the way"
            );
            // The walk costs at least the offline optimum.
            let mut astar = AStar::new(&grid, CostModel::Octile);
            let optimal = astar
                .search(s, t, CostModel::Octile.default_heuristic())
                .0
                .unwrap();
            assert!(run.walk.cost >= optimal - 1e-9);
            // Every expanded cell was inserted at least once, the
            // robot's first cell included.
            assert!(
                run.pushes() >= run.expanded() && run.replans[0].pushes > 0,
                "{case} {replanner:?}: {} pushes, {} expanded",
                run.pushes(),
                run.expanded()
            );
            expanded.push(run.expanded());
        }
        assert!(
            expanded[0] < expanded[1],
            "{case} range {range}: D* Lite {} vs repeated A* {}",
            expanded[0],
            expanded[1]
        );
    }
}

#[test]
fn navigate_with_no_known_path_ends_with_no_path() {
    // The goal is walled in: the robot finds out and stops.
    let mut grid = random_grid(1, 12, 12, 0.0);
    for (x, y) in [
        (8, 8),
        (9, 8),
        (10, 8),
        (8, 9),
        (10, 9),
        (8, 10),
        (9, 10),
        (10, 10),
    ] {
        grid.set(Cell::new(x, y), CellState::Occupied);
    }
    let run = navigate(
        &mut Truth::fixed(grid),
        CostModel::Octile,
        Replanner::DStarLite,
        Cell::new(0, 0),
        Cell::new(9, 9),
        2.0,
        &LIMITS,
    );
    assert_eq!(run.walk.outcome, Outcome::NoPath);
    assert!(
        run.walk.cells.len() > 1,
        "it had to get close to see the walls"
    );
}

#[test]
fn dstar_lite_expands_fewer_cells_than_repeated_astar_on_the_dynamic_worlds() {
    use gridnav::study::compare_replanners;
    // Every case of the dynamic worlds and rooms, both cost models: the
    // counts are deterministic. One-cell sensing (the course's) and a 2 m
    // sensor; the README's table reports the totals.
    let worlds: Vec<World> = ["corridor", "door", "ds1-dynamic", "rooms"]
        .iter()
        .map(|w| World::load(&root().join(format!("worlds/{w}.toml"))).unwrap())
        .collect();
    for (range, at_least) in [(None, 4.0), (Some(2.0), 5.0)] {
        let (mut dstar, mut astar, mut runs) = (0, 0, 0);
        for world in &worlds {
            for row in compare_replanners(world, range).unwrap() {
                assert_eq!(
                    row.dstar.outcome,
                    Outcome::Reached,
                    "{} {row:?}",
                    world.name
                );
                assert_eq!(
                    row.astar.outcome,
                    Outcome::Reached,
                    "{} {row:?}",
                    world.name
                );
                dstar += row.dstar.expanded;
                astar += row.astar.expanded;
                runs += 1;
            }
        }
        assert_eq!(runs, 22);
        let ratio = astar as f64 / dstar as f64;
        assert!(
            ratio >= at_least,
            "sensor {range:?}: D* Lite {dstar} against repeated A* {astar} ({ratio:.2}x)"
        );
    }
}
