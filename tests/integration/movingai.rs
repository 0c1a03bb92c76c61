//! The shipped MovingAI scenarios: a sample of every pair in debug (all of
//! them run in release from `.ci/run`), the coordinate flip, unsolvable queries.

use std::path::PathBuf;

use gridnav::grid::MovingAiMap;
use gridnav::plan::{CostModel, parse_scenarios, solve_scenarios};

use crate::support::data;

/// Every shipped (map, scen) pair.
pub fn pairs() -> Vec<(PathBuf, PathBuf)> {
    let m = data().join("movingai");
    let hog = [
        "dao/arena",
        "dao/den312d",
        "dao/lak303d",
        "cities/Berlin_0_256",
        "cities/Berlin_0_1024",
        "mazes/maze512-1-0",
        "rooms/8room_000",
        "random/random512-10-0",
    ];
    let mut v: Vec<_> = hog
        .iter()
        .map(|p| {
            (
                m.join(format!("maps/{p}.map")),
                m.join(format!("scenarios/{p}.map.scen")),
            )
        })
        .collect();
    for g in ["rmtst01", "AcrosstheCape"] {
        v.push((
            m.join(format!("gppc/{g}.map")),
            m.join(format!("gppc/{g}.map.scen")),
        ));
    }
    v
}

#[test]
fn movingai_sample_of_every_pair_matches_optimal_lengths() {
    let mut total = 0;
    for (map_path, scen_path) in pairs() {
        let map = MovingAiMap::load(&map_path).unwrap();
        let label = scen_path.display().to_string();
        let scen = parse_scenarios(&std::fs::read_to_string(&scen_path).unwrap(), &label).unwrap();
        // Big maps get a sparser sample: debug builds are slow.
        let every = if map.width() * map.height() > 100_000 {
            97
        } else {
            13
        };
        let out = solve_scenarios(
            &map,
            &scen,
            every,
            CostModel::Octile.default_heuristic(),
            &label,
        )
        .unwrap();
        assert!(!out.is_empty());
        assert_all_matched(&label, &out);
        total += out.len();
    }
    assert!(total > 200, "{total}");
}

/// Fails naming the first query of `label` whose cost missed its optimal
/// length.
pub fn assert_all_matched(label: &str, out: &[gridnav::plan::ScenarioOutcome]) {
    for o in out {
        assert!(
            o.matched,
            "{label}:{}: expected {}, got {:?}",
            o.scenario.line, o.scenario.optimal, o.cost
        );
    }
}

#[test]
fn movingai_rmtst01_unsolvable_queries_are_no_path_and_match() {
    let m = data().join("movingai/gppc");
    let map = MovingAiMap::load(&m.join("rmtst01.map")).unwrap();
    let label = "rmtst01.map.scen";
    let scen = parse_scenarios(&std::fs::read_to_string(m.join(label)).unwrap(), label).unwrap();
    let zero: Vec<_> = scen
        .iter()
        .filter(|s| s.optimal == 0.0 && (s.start_x, s.start_y) != (s.goal_x, s.goal_y))
        .cloned()
        .collect();
    assert_eq!(zero.len(), 2);
    let out =
        solve_scenarios(&map, &zero, 1, CostModel::Octile.default_heuristic(), label).unwrap();
    for o in out {
        assert_eq!(o.cost, None);
        assert!(o.matched);
    }
}

#[test]
fn movingai_non_square_map_keeps_x_as_column() {
    // den312d is 65 wide and 81 high: swapped coordinates fail at once.
    let m = data().join("movingai");
    let map = MovingAiMap::load(&m.join("maps/dao/den312d.map")).unwrap();
    assert_eq!((map.width(), map.height()), (65, 81));
    assert!(map.cell(64, 80).is_some());
    assert!(map.cell(80, 64).is_none());
}

#[test]
fn movingai_scenario_with_wrong_map_size_is_an_error_naming_the_line() {
    let m = data().join("movingai");
    let map = MovingAiMap::load(&m.join("maps/dao/arena.map")).unwrap();
    let scen = parse_scenarios(
        "version 1\n0\tarena.map\t50\t49\t1\t1\t2\t2\t1.41421\n",
        "x.scen",
    )
    .unwrap();
    let e = solve_scenarios(
        &map,
        &scen,
        1,
        CostModel::Octile.default_heuristic(),
        "x.scen",
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("x.scen:2:"), "{e}");
    assert!(e.contains("50 x 49"), "{e}");
}
