//! What the figures show, checked on their data: maps cropped to the route
//! without losing any of it, the cells the online A* sensed, headings
//! unwrapped, accelerations from the trajectory, and the heuristic
//! comparison's path files and figures (on the world where inadmissible
//! heuristics cost more), redrawn byte for byte.

use gridnav::World;
use gridnav::output::bundles;
use gridnav::output::figures::{MapData, View, rates, sensed_cells, unwrap_angles};
use gridnav::output::rows::MapRow;
use gridnav::plan::{CostModel, PlannerKind};
use gridnav::study::{self, PlanQuery};

use crate::figures::{gridnav, read};
use crate::support::{csv_rows, root, scratch};

/// The view is whole cells of the map inside its bounds.
fn assert_on_cells(view: &View, map: &MapData) {
    let whole = |v: f64, origin: f64| {
        let n = (v - origin) / map.row.resolution;
        (n - n.round()).abs() < 1e-6
    };
    assert!(view.x_min >= map.row.x_min - 1e-9 && view.x_max <= map.row.x_max + 1e-9);
    assert!(view.y_min >= map.row.y_min - 1e-9 && view.y_max <= map.row.y_max + 1e-9);
    for (v, o) in [
        (view.x_min, map.row.x_min),
        (view.x_max, map.row.x_min),
        (view.y_min, map.row.y_min),
        (view.y_max, map.row.y_min),
    ] {
        assert!(
            whole(v, o) || (v - map.row.x_max).abs() < 1e-9 || (v - map.row.y_max).abs() < 1e-9
        );
    }
}

#[test]
fn plan_views_crop_to_the_route_and_keep_all_of_it() {
    let w = World::ds1();
    for case in &w.cases {
        for planner in [PlannerKind::Offline, PlannerKind::Online] {
            let mut q = PlanQuery::for_case(&w, &case.name, None, CostModel::Course).unwrap();
            q.planner = planner;
            q.record_expanded = true;
            let r = study::plan_query(&w, &q).unwrap();
            let f = bundles::plan_files(&w, &r, false).figure();
            let v = f.map.view;
            assert_on_cells(&v, &f.map);
            assert!(v.contains(f.start) && v.contains(f.goal), "{}", case.name);
            for &p in &f.path {
                assert!(
                    v.contains(p),
                    "{} {planner}: {p:?} outside {v:?}",
                    case.name
                );
            }
            for &c in f.expanded.iter().chain(&f.sensed) {
                assert!(
                    v.contains(f.map.center(c)),
                    "{} {planner}: {c:?}",
                    case.name
                );
            }
            if case.grid == "fine" {
                let (w0, h0) = (
                    f.map.row.x_max - f.map.row.x_min,
                    f.map.row.y_max - f.map.row.y_min,
                );
                assert!(
                    (v.x_max - v.x_min) * (v.y_max - v.y_min) < 0.5 * w0 * h0,
                    "{}: the fine view is cropped ({v:?})",
                    case.name
                );
            }
        }
    }
}

#[test]
fn run_views_keep_the_trajectories_and_the_legend_is_beside_the_map() {
    let dir = scratch("views-run");
    gridnav(
        &[
            "run",
            "--case",
            "fine-C",
            "--out",
            "r",
            "--svg",
            "--no-timing",
        ],
        &dir,
    );
    let map = &csv_rows(&dir.join("r/map.csv"))[0];
    assert_eq!(map["max_accel"], "0.288");
    assert_eq!(map["max_alpha"], "5.579");
    let svg = read(&dir.join("r/run.svg"));
    let doc = roxmltree::Document::parse(&svg).unwrap();
    // The plot area is the one framed rectangle left of the legend's text.
    let width: f64 = doc
        .root_element()
        .attribute("width")
        .unwrap()
        .parse()
        .unwrap();
    let legend_x = doc
        .descendants()
        .filter(|n| n.has_tag_name("text") && n.text().map(str::trim) == Some("physics body"))
        .map(|n| n.attribute("x").unwrap().parse::<f64>().unwrap())
        .next()
        .expect("a legend entry for the body");
    assert!(
        legend_x > width - 250.0,
        "legend at x {legend_x} of {width}"
    );
    // Every body and reference position is inside the cropped view.
    let w = World::ds1();
    let mut q = gridnav::study::RunQuery::for_case(&w, "fine-C", None).unwrap();
    q.plan.record_expanded = true;
    let r = study::run_query(&w, &q).unwrap();
    let f = bundles::run_files(&w, &r, false).figure();
    assert!(f.body.len() > 10 && f.reference.len() > 10);
    for &p in f.body.iter().chain(&f.reference).chain(&f.waypoints) {
        assert!(f.map.view.contains(p), "{p:?} outside {:?}", f.map.view);
    }
    assert_on_cells(&f.map.view, &f.map);
}

#[test]
fn online_astar_senses_the_8_neighbours_of_each_cell_it_leaves() {
    let w = World::ds1();
    let mut q = PlanQuery::for_case(&w, "coarse-B", None, CostModel::Course).unwrap();
    q.planner = PlannerKind::Online;
    let r = study::plan_query(&w, &q).unwrap();
    let f = bundles::plan_files(&w, &r, false).figure();
    let walk: Vec<(u32, u32)> = r
        .path
        .as_ref()
        .unwrap()
        .cells
        .iter()
        .map(|c| (c.ix, c.iy))
        .collect();
    // By hand: the neighbours of every cell but the goal, less the walk.
    let mut expected = std::collections::BTreeSet::new();
    for &(x, y) in &walk[..walk.len() - 1] {
        for dy in -1i64..=1 {
            for dx in -1i64..=1 {
                let (nx, ny) = (i64::from(x) + dx, i64::from(y) + dy);
                if (0..7).contains(&nx) && (0..12).contains(&ny) {
                    expected.insert((nx as u32, ny as u32));
                }
            }
        }
    }
    for c in &walk {
        expected.remove(c);
    }
    let got: std::collections::BTreeSet<(u32, u32)> = f.sensed.iter().copied().collect();
    assert_eq!(got, expected);
    assert!(
        f.expanded.is_empty(),
        "the visited cells are not drawn as expanded"
    );
    assert_eq!(f.sensed_label, "sensed (8 neighbours a step)");
    let svg = gridnav::output::draw::plan_svg(&f).unwrap();
    assert!(svg.contains("sensed (8 neighbours a step)"));
    assert!(!svg.contains(">expanded<"));
}

#[test]
fn sensed_cells_of_a_known_walk_are_its_neighbourhood_less_the_walk() {
    let map = MapData {
        row: MapRow {
            world: "test".into(),
            x_min: 0.0,
            y_min: 0.0,
            x_max: 5.0,
            y_max: 5.0,
            resolution: 1.0,
            width: 5,
            height: 5,
            max_speed: 0.5,
            max_omega: 2.0,
            max_accel: 0.288,
            max_alpha: 5.579,
            robot_radius: 0.2,
        },
        occupied: vec![],
        inflated: vec![],
        view: View {
            x_min: 0.0,
            x_max: 5.0,
            y_min: 0.0,
            y_max: 5.0,
        },
    };
    // Sensing from (1, 1) and (2, 2) on the way to (3, 3): 3 x 3 twice,
    // overlapping in 4 cells, less the 2 cells sensed from.
    let s = sensed_cells(&map, &[(1, 1), (2, 2)], 1.0);
    assert_eq!(s.len(), 9 + 9 - 4 - 2);
    assert!(s.contains(&(3, 3)) && s.contains(&(0, 0)) && !s.contains(&(1, 1)));
    assert!(!s.contains(&(4, 4)) && !s.contains(&(0, 3)));
}

#[test]
fn unwrapped_heading_never_jumps_more_than_pi_between_samples() {
    let pi = std::f64::consts::PI;
    // A westward leg wrapped to (-pi, pi]: +-3.1 alternating.
    let wrapped = [3.0, 3.1, -3.1, -3.0, 3.1, 2.9, -2.9];
    let u = unwrap_angles(&wrapped);
    for w in u.windows(2) {
        assert!((w[1] - w[0]).abs() <= pi, "{u:?}");
    }
    for (a, b) in u.iter().zip(&wrapped) {
        let turns = (a - b) / std::f64::consts::TAU;
        assert!((turns - turns.round()).abs() < 1e-12, "whole turns only");
    }
    assert!((u[2] - (2.0 * pi - 3.1)).abs() < 1e-12);
    // A real run heading west and back (fine-A's legs cross +-pi).
    let w = World::ds1();
    let q = gridnav::study::RunQuery::for_case(&w, "fine-A", None).unwrap();
    let r = study::run_query(&w, &q).unwrap();
    let f = bundles::run_files(&w, &r, false).figure();
    let raw: Vec<f64> = r.drive.samples.iter().map(|s| s.pose.theta).collect();
    assert!(
        raw.windows(2).any(|w| (w[1] - w[0]).abs() > pi),
        "the wrapped heading of fine-A jumps"
    );
    for p in f.series.windows(2) {
        assert!((p[1].theta - p[0].theta).abs() <= pi, "{p:?}");
    }
    for p in f.ref_theta.windows(2) {
        assert!((p[1].1 - p[0].1).abs() <= pi);
    }
    // Accelerations: the kinematic reference keeps to the limits (its
    // actuator layer moves each command at most max_accel dt).
    assert!(!f.accel.ref_linear.is_empty() && !f.accel.linear.is_empty());
    for &(_, a) in &f.accel.ref_linear {
        assert!(a.abs() <= 0.288 * 1.001 + 1e-6, "{a}");
    }
    for &(_, a) in &f.accel.ref_angular {
        assert!(a.abs() <= 5.579 * 1.001 + 1e-6, "{a}");
    }
    // The sample at no time since the one before is a pair skipped.
    assert_eq!(
        rates(&[(0.0, 0.0), (0.1, 0.0288), (0.1, 5.0), (0.3, 0.0)]),
        vec![(0.1, 0.288), (0.3, -25.000_000_000_000_004)]
    );
}

#[test]
fn heuristics_command_writes_the_paths_and_their_figure_and_plot_redraws_it() {
    let dir = scratch("views-heuristics");
    let world = root().join("worlds/ds1-heuristics.toml");
    gridnav(
        &[
            "--world",
            world.to_str().unwrap(),
            "heuristics",
            "--out",
            "h",
            "--svg",
            "--no-timing",
        ],
        &dir,
    );
    let h = dir.join("h");
    let table = csv_rows(&h.join("heuristics.csv"));
    let euclid = table
        .iter()
        .find(|r| r["case"] == "heuristic-D" && r["heuristic"] == "euclidean")
        .unwrap();
    assert_eq!(
        (euclid["cost"].as_str(), euclid["optimal_cost"].as_str()),
        ("63.0", "53.0")
    );
    assert_eq!(euclid["optimal"], "false");
    let paths = csv_rows(&h.join("heuristic-paths.csv"));
    let of = |case: &str, heuristic: &str| {
        paths
            .iter()
            .filter(|r| r["case"] == case && r["heuristic"] == heuristic)
            .count()
    };
    assert_eq!(of("heuristic-D", "euclidean"), 64, "63 moves");
    assert_eq!(of("heuristic-D", "chebyshev"), 54, "53 moves");
    assert_eq!(of("heuristic-E", "manhattan"), 23);
    assert_eq!(csv_rows(&h.join("heuristic-map-fine.csv")).len(), 1);
    assert_eq!(
        csv_rows(&h.join("heuristic-grid-fine.csv")).len(),
        735,
        "15 landmarks, 49 cells each"
    );
    assert!(!h.join("heuristic-map-coarse.csv").exists(), "one grid");
    let svg = read(&h.join("heuristic-paths.svg"));
    roxmltree::Document::parse(&svg).expect("well-formed SVG");
    for text in [
        "cost 63 (+10 over optimum)",
        "cost 22 (+6 over optimum)",
        "cost 53 (optimal)",
        "manhattan · NOT admissible",
        "chebyshev · admissible",
        "heuristic-D@fine",
        "y (m)",
    ] {
        assert!(svg.contains(text), "{text}");
    }
    let bars = read(&h.join("heuristics.svg"));
    for text in [
        "euclidean (not admissible)",
        "chebyshev (admissible)",
        "+10",
        "+6",
        "cells expanded (log)",
        "cost above the optimum (%)",
    ] {
        assert!(bars.contains(text), "{text}");
    }
    for f in ["heuristic-paths.svg", "heuristics.svg"] {
        std::fs::remove_file(h.join(f)).unwrap();
    }
    gridnav(&["plot", "h"], &dir);
    assert_eq!(read(&h.join("heuristic-paths.svg")), svg);
    assert_eq!(read(&h.join("heuristics.svg")), bars);
}
