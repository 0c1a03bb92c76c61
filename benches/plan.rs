//! Planning benchmarks: the ds1 cases, and five MovingAI maps (random,
//! rooms, Dragon Age, maze, city) with gridnav's A* and jump point search
//! beside two baselines on the same queries: the `pathfinding` crate's
//! `astar` with the same costs in integers (octile: cardinal 80 782,
//! diagonal 114 243, their ratio √2 to 5·10⁻¹¹, no corner cutting, the
//! octile heuristic), and the `grid_pathfinding` crate's jump point search
//! with improved pruning (it cuts corners, so its paths are shorter than
//! MovingAI's: a speed anchor only). Each solves the queries without
//! writing the path out (`grid_pathfinding`: its waypoints). Correctness
//! (gridnav's two searches and `pathfinding` meet the stored optimal
//! lengths; `grid_pathfinding` finds a path exactly when one exists) is
//! checked once, outside the timed loops.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use grid_pathfinding::PathingGrid;
use grid_util::grid::ValueGrid;
use grid_util::point::Point;
use gridnav::grid::{Cell, MOVES, MovingAiMap};
use gridnav::plan::{AStar, CostModel, Jps, Scenario, length_matches, parse_scenarios};
use gridnav::study::PlanQuery;
use gridnav::{OccupancyGrid, World};

fn movingai() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/movingai")
}

/// The map and its queries (every 25th, so all buckets are represented).
fn load(name: &str) -> (MovingAiMap, Vec<(Cell, Cell, f64)>) {
    let map = MovingAiMap::load(&movingai().join(format!("maps/{name}.map"))).unwrap();
    let path = movingai().join(format!("scenarios/{name}.map.scen"));
    let scen: Vec<Scenario> =
        parse_scenarios(&std::fs::read_to_string(&path).unwrap(), name).unwrap();
    let queries = scen
        .iter()
        .step_by(25)
        .map(|s| {
            (
                map.cell(s.start_x, s.start_y).unwrap(),
                map.cell(s.goal_x, s.goal_y).unwrap(),
                s.optimal,
            )
        })
        .collect();
    (map, queries)
}

/// The integer cost units of the `pathfinding` baseline: a straight move,
/// a diagonal one (114243/80782 is a convergent of √2).
const UNIT: i64 = 80_782;
const DIAGONAL: i64 = 114_243;

/// The baseline: `pathfinding::directed::astar::astar` over cell
/// coordinates with the same move rules and heuristic, in integers; the
/// cost in cells.
fn baseline(grid: &OccupancyGrid, start: Cell, goal: Cell) -> Option<f64> {
    let (w, h) = (i64::from(grid.width()), i64::from(grid.height()));
    let free = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && x < w
            && y < h
            && CostModel::Octile.passable(grid.state(Cell::new(x as u32, y as u32)))
    };
    let (gx, gy) = (i64::from(goal.ix), i64::from(goal.iy));
    let octile = |x: i64, y: i64| {
        let (dx, dy) = ((x - gx).abs(), (y - gy).abs());
        dx.max(dy) * UNIT + dx.min(dy) * (DIAGONAL - UNIT)
    };
    pathfinding::directed::astar::astar(
        &(i64::from(start.ix), i64::from(start.iy)),
        |&(x, y)| {
            let mut next = Vec::with_capacity(8);
            for (dx, dy) in MOVES.map(|(dx, dy)| (i64::from(dx), i64::from(dy))) {
                let (nx, ny) = (x + dx, y + dy);
                if !free(nx, ny) {
                    continue;
                }
                if dx != 0 && dy != 0 {
                    if free(x + dx, y) && free(x, y + dy) {
                        next.push(((nx, ny), DIAGONAL));
                    }
                } else {
                    next.push(((nx, ny), UNIT));
                }
            }
            next
        },
        |&(x, y)| octile(x, y),
        |&p| p == (gx, gy),
    )
    .map(|(_, c)| {
        // c = a·UNIT + b·DIAGONAL: b from c mod UNIT (DIAGONAL⁻¹ mod UNIT
        // is 33 461).
        let b = (c % UNIT) * 33_461 % UNIT;
        let a = (c - b * DIAGONAL) / UNIT;
        a as f64 + b as f64 * std::f64::consts::SQRT_2
    })
}

/// `grid_pathfinding`'s grid of the map's blocked cells, its connected
/// components computed (as its own benchmarks do).
fn jps_baseline_grid(grid: &OccupancyGrid) -> PathingGrid {
    let (w, h) = (grid.width(), grid.height());
    let mut g = PathingGrid::new(w as usize, h as usize, false);
    for iy in 0..h {
        for ix in 0..w {
            if !CostModel::Octile.passable(grid.state(Cell::new(ix, iy))) {
                g.set(ix as i32, iy as i32, true);
            }
        }
    }
    g.generate_components();
    g
}

fn point(c: Cell) -> Point {
    Point::new(c.ix as i32, c.iy as i32)
}

fn bench_movingai(c: &mut Criterion) {
    let mut group = c.benchmark_group("movingai");
    group.sample_size(10);
    for name in [
        "random/random512-10-0",
        "rooms/8room_000",
        "dao/den312d",
        "mazes/maze512-1-0",
        "cities/Berlin_0_1024",
    ] {
        let (map, queries) = load(name);
        let mut astar = AStar::new(&map.grid, CostModel::Octile);
        let mut jps = Jps::new(&map.grid);
        let anchor = jps_baseline_grid(&map.grid);
        let h = CostModel::Octile.default_heuristic();
        // Correctness once.
        for &(s, t, optimal) in &queries {
            let cost = astar.search(s, t, h).0;
            assert!(
                length_matches(cost, optimal),
                "{name}: A* {cost:?} vs {optimal}"
            );
            let cost = jps.search(s, t).0;
            assert!(
                length_matches(cost, optimal),
                "{name}: JPS {cost:?} vs {optimal}"
            );
            let cost = baseline(&map.grid, s, t);
            assert!(length_matches(cost, optimal), "{name}: baseline {cost:?}");
            let found = anchor.get_waypoints_single_goal(point(s), point(t), false);
            assert_eq!(
                found.is_some(),
                optimal > 0.0 || s == t,
                "{name}: grid_pathfinding"
            );
        }
        let short = name.split('/').next_back().unwrap();
        group.bench_function(BenchmarkId::new("astar", short), |b| {
            b.iter(|| {
                for &(s, t, _) in &queries {
                    black_box(astar.search(s, t, h).0);
                }
            });
        });
        group.bench_function(BenchmarkId::new("jps", short), |b| {
            b.iter(|| {
                for &(s, t, _) in &queries {
                    black_box(jps.search(s, t).0);
                }
            });
        });
        group.bench_function(BenchmarkId::new("pathfinding", short), |b| {
            b.iter(|| {
                for &(s, t, _) in &queries {
                    black_box(baseline(&map.grid, s, t));
                }
            });
        });
        group.bench_function(BenchmarkId::new("grid_pathfinding", short), |b| {
            b.iter(|| {
                for &(s, t, _) in &queries {
                    black_box(anchor.get_waypoints_single_goal(point(s), point(t), false));
                }
            });
        });
    }
    group.finish();
}

fn bench_ds1(c: &mut Criterion) {
    let world = World::ds1();
    let mut group = c.benchmark_group("ds1");
    for case in &world.cases {
        let q = PlanQuery::for_case(&world, &case.name, None, CostModel::Course).unwrap();
        let grid = OccupancyGrid::from_world(&world, &q.params).unwrap();
        let (s, t) = (
            grid.cell_of(q.start).unwrap(),
            grid.cell_of(q.goal).unwrap(),
        );
        let mut astar = AStar::new(&grid, q.model);
        assert!(astar.search(s, t, q.heuristic).0.is_some());
        group.bench_function(BenchmarkId::new("astar", &case.name), |b| {
            b.iter(|| black_box(astar.search(s, t, q.heuristic).0));
        });
    }
    group.finish();
}

criterion_group!(benches, bench_ds1, bench_movingai);
criterion_main!(benches);
