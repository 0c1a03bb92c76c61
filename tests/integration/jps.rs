//! Jump point search (`--planner jps`): its costs against a plain
//! Dijkstra's and A*'s on seeded random grids, a sample of every shipped
//! MovingAI scenario (all of them run in release from `.ci/run`), its path
//! back in cells, and its refusal under the course cost model.

use gridnav::grid::{CellState, MovingAiMap};
use gridnav::plan::{AStar, Algorithm, CostModel, Jps, parse_scenarios, solve_scenarios_with};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use crate::support::{Rules, brute_force_costs, data, random_cell, random_grid, scratch};
use crate::sweep::{gridnav, ok};

#[test]
fn jps_costs_equal_dijkstra_and_astar_on_random_grids() {
    let mut queries = 0;
    let mut unreachable = 0;
    for seed in 0..120u64 {
        let mut rng = StdRng::seed_from_u64(seed);
        let (w, h) = (rng.random_range(1..48), rng.random_range(1..48));
        let grid = random_grid(seed, w, h, [0.0, 0.1, 0.25, 0.4][seed as usize % 4]);
        let mut jps = Jps::new(&grid);
        let mut astar = AStar::new(&grid, CostModel::Octile);
        for _ in 0..8 {
            let s = random_cell(&mut rng, &grid);
            if grid.state(s) != CellState::Free {
                continue;
            }
            let truth = brute_force_costs(&grid, Rules::Octile, s);
            for _ in 0..6 {
                let t = random_cell(&mut rng, &grid);
                let (cost, _) = jps.search(s, t);
                let expected = truth[grid.index(t)];
                let free = grid.state(t) == CellState::Free;
                match cost {
                    Some(c) => assert!(
                        (c - expected).abs() < 1e-9,
                        "seed {seed}: {s} -> {t}: jps {c}, Dijkstra {expected}"
                    ),
                    None => assert!(
                        !expected.is_finite() || !free,
                        "seed {seed}: {s} -> {t}: jps none, Dijkstra {expected}"
                    ),
                }
                let a = astar.search(s, t, CostModel::Octile.default_heuristic()).0;
                assert_eq!(cost, a, "seed {seed}: {s} -> {t}");
                unreachable += usize::from(cost.is_none());
                queries += 1;
            }
        }
    }
    assert!(
        queries > 2_000 && unreachable > 100,
        "{queries} {unreachable}"
    );
}

#[test]
fn jps_sample_of_every_shipped_scenario_matches_optimal_lengths() {
    let mut total = 0;
    for (map_path, scen_path) in crate::movingai::pairs() {
        let map = MovingAiMap::load(&map_path).unwrap();
        let label = scen_path.display().to_string();
        let scen = parse_scenarios(&std::fs::read_to_string(&scen_path).unwrap(), &label).unwrap();
        let every = if map.width() * map.height() > 100_000 {
            29
        } else {
            5
        };
        let h = CostModel::Octile.default_heuristic();
        let out = solve_scenarios_with(&map, &scen, (every, h, Algorithm::Jps), &label, &|_, _| ())
            .unwrap();
        crate::movingai::assert_all_matched(&label, &out);
        total += out.len();
    }
    assert!(total > 1_000, "{total}");
}

#[test]
fn cli_plan_jps_writes_a_connected_path_of_astars_cost() {
    let dir = scratch("jps-plan");
    let mut costs = Vec::new();
    for planner in ["offline", "jps"] {
        let out = format!("p-{planner}");
        let o = gridnav(
            &[
                "plan",
                "--case",
                "fine-B",
                "--cost-model",
                "octile",
                "--planner",
                planner,
                "--out",
                &out,
            ],
            &dir,
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let summary = crate::support::csv_rows(&dir.join(&out).join("summary.csv"));
        costs.push(summary[0]["cost"].clone());
        let (expanded, scanned): (u64, u64) = (
            summary[0]["expanded"].parse().unwrap(),
            summary[0]["scanned"].parse().unwrap(),
        );
        if planner == "jps" {
            assert!(scanned > expanded, "{:?}", summary[0]);
        } else {
            assert_eq!(scanned, expanded, "{:?}", summary[0]);
        }
        let path = crate::support::csv_rows(&dir.join(&out).join("path.csv"));
        let cells: Vec<(i64, i64)> = path
            .iter()
            .map(|r| (r["ix"].parse().unwrap(), r["iy"].parse().unwrap()))
            .collect();
        assert!(cells.len() > 2);
        for w in cells.windows(2) {
            let (dx, dy) = ((w[1].0 - w[0].0).abs(), (w[1].1 - w[0].1).abs());
            assert!(dx <= 1 && dy <= 1 && dx + dy > 0, "{planner}: {w:?}");
        }
        let text = String::from_utf8_lossy(&o.stdout).into_owned();
        if planner == "jps" {
            assert!(text.contains(" jump points, scanned "), "{text}");
        }
    }
    assert_eq!(costs[0], costs[1]);
}

#[test]
fn cli_jps_under_course_costs_is_refused_naming_the_flag_or_axis() {
    let dir = scratch("jps-course");
    let o = gridnav(&["plan", "--case", "fine-A", "--planner", "jps"], &dir);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(
        e.contains("--planner is jps with --cost-model course"),
        "{e}"
    );
    let o = gridnav(
        &[
            "run",
            "--case",
            "coarse-A",
            "--planner",
            "jps",
            "--cost-model",
            "course",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2));
    let o = gridnav(
        &[
            "sweep",
            "--cases",
            "coarse-A",
            "--planners",
            "offline,jps",
            "--out",
            "s",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(e.contains("sweep planners (--planners"), "{e}");
    assert!(!dir.join("s/runs.csv").exists());
}

#[test]
fn cli_scen_jps_counts_scanned_cells_and_refuses_walking_planners() {
    let dir = scratch("jps-scen");
    let m = data().join("movingai");
    let (map, scen) = (
        m.join("maps/dao/arena.map"),
        m.join("scenarios/dao/arena.map.scen"),
    );
    let (map, scen) = (map.to_str().unwrap(), scen.to_str().unwrap());
    let o = gridnav(&["scen", map, scen, "--planner", "jps", "--out", "s"], &dir);
    assert!(o.status.success());
    let last = String::from_utf8_lossy(&o.stdout)
        .lines()
        .last()
        .unwrap()
        .to_string();
    assert!(
        last.starts_with("queries=160 mismatched=0 expanded="),
        "{last}"
    );
    assert!(last.contains(" scanned="), "{last}");
    let rows = crate::support::csv_rows(&dir.join("s/scen.csv"));
    assert!(rows.iter().any(|r| r["scanned"] != "0"));
    let o = gridnav(&["scen", map, scen, "--planner", "online"], &dir);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn scanned_compares_jps_and_astar_effort_in_runs_sweeps_and_figures() {
    let dir = scratch("jps-scanned");
    // A sweep of both planners: runs.csv carries `scanned`, A*'s equal to
    // its cells expanded, jps's the cells its jumps looked at.
    ok(
        &[
            "--no-timing",
            "sweep",
            "--cases",
            "fine-A,fine-B",
            "--planners",
            "offline,jps",
            "--cost-model",
            "octile",
            "--model",
            "kinematic",
            "--quiet",
            "--out",
            "s",
        ],
        &dir,
    );
    let runs = crate::support::csv_rows(&dir.join("s/runs.csv"));
    assert_eq!(runs.len(), 4);
    let n =
        |r: &std::collections::HashMap<String, String>, k: &str| -> f64 { r[k].parse().unwrap() };
    for case in ["fine-A", "fine-B"] {
        let of = |p: &str| {
            runs.iter()
                .find(|r| r["case"] == case && r["planner"] == p)
                .unwrap()
        };
        let (a, j) = (of("offline"), of("jps"));
        assert_eq!(a["scanned"], a["expanded"], "{a:?}");
        assert_eq!(a["path_cost"], j["path_cost"]);
        // A jump point search expands a few jump points but looks at every
        // cell of its path at least (each is on a jump).
        // (path_cost is in cells: a move costs at most √2.)
        let steps = n(j, "path_cost") / std::f64::consts::SQRT_2;
        assert!(n(j, "expanded") < n(j, "scanned"), "{j:?}");
        assert!(n(j, "scanned") >= steps, "{j:?}");
        assert!(n(j, "expanded") < n(a, "expanded"), "{j:?} {a:?}");
    }
    // The aggregate summarizes it, and the effort figures draw it.
    let agg = crate::support::csv_rows(&dir.join("s/aggregate.csv"));
    assert!(agg.iter().all(|r| r.contains_key("scanned_median")));
    let figures: String = (1..=12)
        .filter_map(|i| std::fs::read_to_string(dir.join(format!("s/figure-{i}.svg"))).ok())
        .collect();
    assert!(
        figures.contains("cells looked at"),
        "no effort figure of scanned cells"
    );
    // A run's summary.csv carries it too.
    ok(
        &[
            "--no-timing",
            "run",
            "--case",
            "fine-B",
            "--planner",
            "jps",
            "--cost-model",
            "octile",
            "--model",
            "kinematic",
            "--out",
            "r",
        ],
        &dir,
    );
    let s = crate::support::csv_rows(&dir.join("r/summary.csv"));
    let b = runs
        .iter()
        .find(|r| r["case"] == "fine-B" && r["planner"] == "jps")
        .unwrap();
    assert_eq!(s[0]["effort"], b["expanded"]);
    assert_eq!(s[0]["scanned"], b["scanned"]);
}

#[test]
fn scanned_counts_the_cells_a_jump_looks_at_in_a_corridor() {
    use gridnav::grid::{Cell, CellState};
    use gridnav::plan::{Algorithm, CostModel, OfflinePlanner};
    use gridnav::{OccupancyGrid, Point2};
    // A corridor one cell high. From the start (expanded: 1) the jump east
    // looks at 9 cells and reaches the goal (expanded: 2); west, north and
    // south each look at the one cell they stop on, the wall (3 more);
    // the diagonals cannot start (no corner cutting), looking at nothing.
    let grid = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 10, 1, 1 << 20).unwrap();
    let h = CostModel::Octile.default_heuristic();
    let mut jps = OfflinePlanner::new(&grid, CostModel::Octile, Algorithm::Jps).unwrap();
    let (cost, stats) = jps.search(Cell::new(0, 0), Cell::new(9, 0), h);
    assert_eq!(cost, Some(9.0));
    assert_eq!((stats.expanded, stats.scanned), (2, 12), "{stats:?}");
    // A* expands the ten cells of the corridor, the goal last, and looks
    // at each as it expands it.
    let mut astar = OfflinePlanner::new(&grid, CostModel::Octile, Algorithm::AStar).unwrap();
    let (_, a) = astar.search(Cell::new(0, 0), Cell::new(9, 0), h);
    assert_eq!((a.expanded, a.scanned), (10, 10), "{a:?}");
    // A wall across a 10 x 3 room but for one door cell: the jump from the
    // start finds the door's forced neighbours.
    let mut room = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 10, 3, 1 << 20).unwrap();
    room.set(Cell::new(5, 0), CellState::Occupied);
    room.set(Cell::new(5, 2), CellState::Occupied);
    let mut jps = OfflinePlanner::new(&room, CostModel::Octile, Algorithm::Jps).unwrap();
    let (cost, stats) = jps.search(Cell::new(0, 1), Cell::new(9, 1), h);
    assert_eq!(cost, Some(9.0));
    assert!(stats.scanned >= 9 && stats.expanded <= 3, "{stats:?}");
}

#[test]
fn cli_jps_is_an_offline_planner_everywhere_and_its_misuse_is_refused() {
    let dir = scratch("jps-offline");
    let err = |args: &[&str]| {
        let o = gridnav(args, &dir);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    // Its figure draws a path, as offline A*'s does (not a walk).
    let o = gridnav(
        &[
            "plan",
            "--case",
            "fine-C",
            "--planner",
            "jps",
            "--cost-model",
            "octile",
            "--out",
            "p",
            "--svg",
        ],
        &dir,
    );
    assert!(o.status.success());
    let svg = std::fs::read_to_string(dir.join("p/plan.svg")).unwrap();
    assert!(svg.lines().any(|l| l == "path"), "no path in the legend");
    assert!(!svg.contains("visited"), "a walk's legend for jps");
    // The walks' loop guard is refused, as for offline A*.
    let e = err(&[
        "plan",
        "--case",
        "fine-C",
        "--planner",
        "jps",
        "--cost-model",
        "octile",
        "--max-steps",
        "5",
    ]);
    assert!(
        e.contains("--max-steps") && e.contains("the jps planner"),
        "{e}"
    );
    // scen names its own two planners.
    let e = err(&["scen", "a.map", "a.scen", "--planner", "jpss"]);
    assert!(e.contains("expected offline or jps"), "{e}");
    // A heuristics axis beside it would repeat its runs.
    let e = err(&[
        "sweep",
        "--cases",
        "coarse-A",
        "--planners",
        "jps,offline",
        "--heuristics",
        "octile,zero",
        "--cost-model",
        "octile",
        "--out",
        "s",
    ]);
    assert!(e.contains("sweep heuristics") && e.contains("jps"), "{e}");
    assert!(!dir.join("s").exists());
    // tune takes the cost model jps needs.
    let tune = [
        "tune",
        "--cases",
        "coarse-A",
        "--seeds",
        "1",
        "--planners",
        "jps",
        "--cost-model",
        "octile",
        "--kp-v",
        "1.5",
        "--ki-v",
        "0.2",
        "--kp-omega",
        "4",
        "--ki-omega",
        "0.2",
    ];
    let text = ok(&tune, &dir);
    assert!(text.contains("tuned 1 gain settings over 1 runs"), "{text}");
}

#[test]
fn jps_expands_each_jump_point_once_a_cost_and_records_the_g_it_had() {
    let (mut queries, mut reopened) = (0, 0);
    for seed in 0..30u64 {
        let mut rng = StdRng::seed_from_u64(seed);
        let grid = random_grid(seed, 128, 100, [0.1, 0.25, 0.35][seed as usize % 3]);
        let mut jps = Jps::new(&grid);
        jps.set_record_expanded(true);
        for _ in 0..4 {
            let s = random_cell(&mut rng, &grid);
            if grid.state(s) != CellState::Free {
                continue;
            }
            let truth = brute_force_costs(&grid, Rules::Octile, s);
            let t = random_cell(&mut rng, &grid);
            let (cost, stats) = jps.search(s, t);
            let rows: Vec<(gridnav::grid::Cell, f64)> = jps.expanded().collect();
            assert_eq!(rows.len() as u64, stats.expanded);
            let mut seen = std::collections::HashMap::new();
            for &(c, g) in &rows {
                // A path's cost: never below the cell's distance.
                let d = truth[grid.index(c)];
                assert!(
                    g >= d - 1e-9,
                    "seed {seed}: {c} expanded at {g}, below its distance {d}"
                );
                // Again only when a cheaper path reached it since.
                if let Some(&before) = seen.get(&c) {
                    assert!(g < before - 1e-9, "seed {seed}: {c} expanded twice at {g}");
                    reopened += 1;
                }
                seen.insert(c, g);
            }
            if let Some(c) = cost {
                assert!((c - truth[grid.index(t)]).abs() < 1e-9);
                let (goal, g) = rows.last().copied().unwrap();
                assert_eq!(goal, t);
                assert!(
                    (g - c).abs() < 1e-9,
                    "seed {seed}: the goal's g {g}, the cost {c}"
                );
            }
            queries += 1;
        }
    }
    assert!(queries > 60, "{queries}");
    // On clutter a diagonal's jump point expanded on the spot is reached
    // cheaper later now and then, and expanded again (its g lower).
    assert!(reopened > 0, "{reopened}");
}
