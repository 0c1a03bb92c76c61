//! Admissibility claims against true costs on random cell pairs, and the
//! ds1 cases where the inadmissible heuristics return dearer paths.

use gridnav::plan::{AStar, CostModel, Heuristic, HeuristicKind};
use gridnav::study::{self, PlanQuery};
use gridnav::{OccupancyGrid, Point2, World};
use rand::SeedableRng;
use rand::rngs::StdRng;

use crate::support::{Rules, brute_force_costs, random_cell, random_grid};

fn scaled(kind: HeuristicKind, scale: f64) -> Heuristic {
    Heuristic { kind, scale }
}

#[test]
fn admissible_heuristics_never_overestimate_on_random_pairs() {
    let scales = [1.0, 0.5, 1.0 / 3.0, std::f64::consts::FRAC_1_SQRT_2, 0.75];
    let mut checked = 0;
    for (model, rules) in [
        (CostModel::Course, Rules::Course),
        (CostModel::Octile, Rules::Octile),
    ] {
        for seed in 0..12u64 {
            let g = random_grid(100 + seed, 16, 14, 0.25);
            let mut rng = StdRng::seed_from_u64(seed);
            for _ in 0..8 {
                let s = random_cell(&mut rng, &g);
                let dist = brute_force_costs(&g, rules, s);
                for (i, &d) in dist.iter().enumerate() {
                    if !d.is_finite() {
                        continue;
                    }
                    let t = g.cell_at(i);
                    for kind in HeuristicKind::ALL {
                        for &scale in &scales {
                            let h = scaled(kind, scale);
                            if h.is_admissible(model) {
                                let est = h.estimate(s.ix.abs_diff(t.ix), s.iy.abs_diff(t.iy));
                                assert!(est <= d + 1e-9, "{h} under {model}: {est} > {d}");
                                checked += 1;
                            }
                        }
                    }
                }
            }
        }
    }
    assert!(checked > 10_000, "{checked}");
}

#[test]
fn inadmissible_claims_have_a_free_space_counterexample() {
    let g = random_grid(7, 12, 12, 0.0);
    for (model, rules) in [
        (CostModel::Course, Rules::Course),
        (CostModel::Octile, Rules::Octile),
    ] {
        let s = gridnav::grid::Cell::new(0, 0);
        let dist = brute_force_costs(&g, rules, s);
        for kind in HeuristicKind::ALL {
            for scale in [1.0, 0.9, 0.75, 0.5] {
                let h = scaled(kind, scale);
                if h.is_admissible(model) {
                    continue;
                }
                let over = dist.iter().enumerate().any(|(i, &d)| {
                    let t = g.cell_at(i);
                    h.estimate(t.ix, t.iy) > d + 1e-9
                });
                assert!(
                    over,
                    "{h} is called inadmissible under {model} but never over-estimates"
                );
            }
        }
    }
}

#[test]
fn course_model_admissibility_matches_the_assignment() {
    let h = |s: &str| s.parse::<Heuristic>().unwrap();
    let course = CostModel::Course;
    assert!(h("chebyshev").is_admissible(course));
    assert!(h("zero").is_admissible(course));
    assert!(!h("euclidean").is_admissible(course));
    assert!(!h("manhattan").is_admissible(course));
    assert!(h("euclidean/2").is_admissible(course));
    assert!(h("manhattan/3").is_admissible(course));
    assert!(h("manhattan/2").is_admissible(course));
    assert!(!h("octile").is_admissible(course));
}

/// Every admissible heuristic's path has the optimal cost.
fn assert_admissible_optimal(rows: &[study::HeuristicComparison]) {
    for r in rows.iter().filter(|r| r.admissible) {
        assert!(
            r.optimal,
            "{} {}",
            r.report.query.case, r.report.query.heuristic
        );
    }
}

/// The default heuristics compared on every case of `w` under `course`.
fn compare_every_case(w: &World) -> Vec<study::HeuristicComparison> {
    let queries: Vec<_> = w
        .cases
        .iter()
        .map(|c| PlanQuery::for_case(w, &c.name, None, CostModel::Course).unwrap())
        .collect();
    study::compare_heuristics(w, &queries, &study::default_heuristics()).unwrap()
}

#[test]
fn manhattan_and_euclidean_cost_more_than_the_optimum_on_ds1_heuristics() {
    let w = World::load(&crate::support::root().join("worlds/ds1-heuristics.toml")).unwrap();
    let rows = compare_every_case(&w);
    let cost = |case: &str, h: &str| {
        let r = rows
            .iter()
            .find(|r| r.report.query.case == case && r.report.query.heuristic.to_string() == h)
            .unwrap();
        (
            r.report.path.as_ref().unwrap().cost,
            r.optimal_cost.unwrap(),
        )
    };
    assert_eq!(cost("heuristic-D", "euclidean"), (63.0, 53.0));
    assert_eq!(cost("heuristic-D", "manhattan"), (63.0, 53.0));
    assert_eq!(cost("heuristic-E", "manhattan"), (22.0, 16.0));
    assert_admissible_optimal(&rows);
}

#[test]
fn heuristic_comparison_on_ds1_finds_every_admissible_path_optimal() {
    let w = World::ds1();
    let queries: Vec<_> = w
        .cases
        .iter()
        .map(|c| PlanQuery::for_case(&w, &c.name, None, CostModel::Course).unwrap())
        .collect();
    let rows = compare_every_case(&w);
    assert_eq!(rows.len(), 6 * study::default_heuristics().len());
    assert_admissible_optimal(&rows);
    for r in &rows {
        assert!(r.report.path.is_some());
    }
    // Chebyshev expands fewer cells than Dijkstra on every case.
    for q in &queries {
        let of = |name: &str| {
            rows.iter()
                .find(|r| {
                    r.report.query.case == q.case && r.report.query.heuristic.to_string() == name
                })
                .unwrap()
                .report
                .stats
                .expanded
        };
        assert!(of("chebyshev") < of("zero"), "{}", q.case);
    }
}

#[test]
fn inadmissible_heuristic_can_return_a_costlier_path() {
    // A wall with a gap far off the straight line: an over-estimating
    // heuristic commits to the wrong side of it.
    let mut g = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 30, 30, 1 << 20).unwrap();
    for iy in 0..28 {
        g.set(
            gridnav::grid::Cell::new(15, iy),
            gridnav::grid::CellState::Occupied,
        );
    }
    let (s, t) = (
        gridnav::grid::Cell::new(2, 2),
        gridnav::grid::Cell::new(28, 2),
    );
    let mut astar = AStar::new(&g, CostModel::Course);
    let optimal = astar
        .search(s, t, Heuristic::new(HeuristicKind::Chebyshev))
        .0
        .unwrap();
    let greedy = astar
        .search(s, t, scaled(HeuristicKind::Manhattan, 50.0))
        .0
        .unwrap();
    assert!(greedy > optimal, "greedy {greedy} vs optimal {optimal}");
}
