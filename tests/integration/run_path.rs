//! `gridnav run --path FILE` (issue 28 item 5): a given route driven as
//! given on the physics body and the kinematic reference. A route that
//! keeps clear reaches without a collision; one through a landmark records
//! the contact and a route clearance below the robot's radius; `plan`'s
//! `path.csv` is a route; a ROS map takes a hand route; every bad input is
//! refused (exit 2, naming the file and line, no folder written); the same
//! seed gives the same bytes. And the library example's length.

use std::collections::HashMap;
use std::path::Path;

use gridnav::sim::Waypoints;
use gridnav::study::{Bodies, RunQuery, run_query};
use gridnav::{Point2, World};

use crate::support::{csv_rows, data, gridnav, root, scratch};

/// `summary.csv`'s one row under `dir`.
fn summary(dir: &Path) -> HashMap<String, String> {
    csv_rows(&dir.join("summary.csv")).remove(0)
}

fn number(row: &HashMap<String, String>, column: &str) -> f64 {
    row[column]
        .parse()
        .unwrap_or_else(|_| panic!("{column}: {}", row[column]))
}

/// Runs `gridnav args` in `dir`, which must succeed.
fn ok(args: &[&str], dir: &Path) -> String {
    let o = gridnav(args, dir);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "gridnav {}: {err}", args.join(" "));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Around ds1's landmarks up the x = 2.4 m corridor, then west and north:
/// at least 0.5 m from every landmark.
const CLEAR: &str = "x,y\n2.4,-5.5\n2.4,1.5\n-0.3,1.5\n-0.3,4.0\n";

#[test]
fn run_path_a_clear_route_across_ds1_reaches_without_a_collision_on_both_bodies() {
    let dir = scratch("run-path-clear");
    std::fs::write(dir.join("clear.csv"), CLEAR).unwrap();
    let out = ok(
        &["run", "--path", "clear.csv", "--grid", "fine", "--out", "r"],
        &dir,
    );
    assert!(out.contains("planner route"), "{out}");
    assert!(out.contains("route given: 4 waypoints"), "{out}");
    let s = summary(&dir.join("r"));
    assert_eq!(s["planner"], "route");
    assert_eq!(s["case"], "custom");
    assert_eq!(s["outcome"], "reached");
    assert_eq!(s["success"], "true");
    assert_eq!(s["collisions"], "0");
    assert_eq!(s["ref_outcome"], "reached");
    assert_eq!((s["plans"].as_str(), s["effort"].as_str()), ("0", "0"));
    assert!((number(&s, "planned_length") - 12.2).abs() < 1e-9);
    assert!(number(&s, "route_clearance") >= 0.5 - 1e-9);
    // The waypoints driven are the route's, as given.
    let w = csv_rows(&dir.join("r/waypoints.csv"));
    let xy: Vec<(String, String)> = w.iter().map(|r| (r["x"].clone(), r["y"].clone())).collect();
    let given: Vec<(String, String)> = CLEAR
        .lines()
        .skip(1)
        .map(|l| {
            let (x, y) = l.split_once(',').unwrap();
            (x.to_string(), y.to_string())
        })
        .collect();
    assert_eq!(xy, given);
    // Nothing planned: no plan files.
    assert!(!dir.join("r/path.csv").exists() && !dir.join("r/expanded.csv").exists());
}

#[test]
fn run_path_a_route_through_a_landmark_records_the_collision_and_its_clearance() {
    // Straight through L7 at (1.776, -2.444), from a clear start.
    let world = World::ds1();
    let points = vec![
        Point2::new(1.0, -2.443_863_54),
        Point2::new(2.6, -2.443_863_54),
    ];
    let route = Waypoints::new(points, &world.bounds).unwrap();
    let fine = world.grid("fine").unwrap().params;
    let mut q = RunQuery::along(&world, route, ("fine", fine));
    q.model = Bodies::Both;
    let r = run_query(&world, &q).unwrap();
    let contacts = r.contacts.as_ref().unwrap();
    assert!(!contacts.episodes.is_empty(), "{:?}", r.drive.outcome);
    assert_eq!(r.success(), Some(false));
    let clearance = r.drive.route_clearance.unwrap();
    assert!(clearance < world.robot.radius, "{clearance}");
    assert_eq!((r.plans, r.effort), (0, 0));
    assert!(r.plan.is_none());
    // The drive's cells are the grid's cells along the segment, L7's among them.
    let l7 = r
        .grid
        .cell_of(Point2::new(1.776_484_06, -2.443_863_54))
        .unwrap();
    assert!(r.drive.cells.contains(&l7));
    assert_eq!(r.drive.cells.len(), 17);
    // The same through the binary: the contact is in its files.
    let dir = scratch("run-path-through");
    std::fs::write(
        dir.join("through.csv"),
        "x,y\n1.0,-2.44386354\n2.6,-2.44386354\n",
    )
    .unwrap();
    ok(
        &[
            "run",
            "--path",
            "through.csv",
            "--grid",
            "fine",
            "--out",
            "r",
        ],
        &dir,
    );
    let s = summary(&dir.join("r"));
    assert!(number(&s, "collisions") > 0.0, "{s:?}");
    assert!(number(&s, "route_clearance") < world.robot.radius);
    assert!(!csv_rows(&dir.join("r/collisions.csv")).is_empty());
}

#[test]
fn run_path_the_path_csv_of_plan_drives_and_reaches() {
    let dir = scratch("run-path-plan");
    ok(&["plan", "--case", "fine-A", "--out", "p"], &dir);
    ok(
        &[
            "run",
            "--path",
            "p/path.csv",
            "--grid",
            "fine",
            "--out",
            "r",
            "--svg",
        ],
        &dir,
    );
    let (plan, run) = (summary(&dir.join("p")), summary(&dir.join("r")));
    assert_eq!(run["outcome"], "reached");
    assert_eq!(run["success"], "true");
    // The route's cells are the plan's: the same cost.
    assert!((number(&run, "planned_cost") - number(&plan, "cost")).abs() < 1e-9);
    let cells = csv_rows(&dir.join("p/path.csv")).len();
    assert_eq!(csv_rows(&dir.join("r/waypoints.csv")).len(), cells);
    // fine-A's start and goal are cell centres, and a route aims at its
    // corners as a plan's does: the drive is the planned run's.
    ok(&["run", "--case", "fine-A", "--out", "planned"], &dir);
    let planned = summary(&dir.join("planned"));
    for column in [
        "time_to_goal",
        "path_length",
        "cross_track_rms",
        "planned_length",
    ] {
        assert_eq!(run[column], planned[column], "{column}");
    }
    // Its figures redraw from its files.
    let out = ok(&["plot", "r"], &dir);
    assert!(out.contains("redrew 2 figures"), "{out}");
}

#[test]
fn run_path_a_hand_route_across_the_turtlebot3_world_reaches() {
    let dir = scratch("run-path-ros");
    let yaml = data().join("ros/turtlebot3_world.yaml");
    std::fs::write(
        dir.join("tb.csv"),
        "x,y\n-1.8,-0.5\n-0.55,-0.55\n0.55,-0.55\n0.55,0.55\n1.8,0.5\n",
    )
    .unwrap();
    let yaml = yaml.to_str().unwrap();
    ok(
        &[
            "--world", yaml, "run", "--grid", "map", "--path", "tb.csv", "--out", "r",
        ],
        &dir,
    );
    let s = summary(&dir.join("r"));
    assert_eq!(s["world"], "turtlebot3_world");
    assert_eq!(s["success"], "true");
    assert_eq!(s["ref_outcome"], "reached");
    assert!(number(&s, "route_clearance") > 0.15);
}

#[test]
fn run_path_the_same_seed_gives_the_same_bytes() {
    let dir = scratch("run-path-seed");
    std::fs::write(dir.join("clear.csv"), CLEAR).unwrap();
    let run = |out: &str, seed: &str| {
        ok(
            &[
                "--no-timing",
                "run",
                "--path",
                "clear.csv",
                "--grid",
                "fine",
                "--seed",
                seed,
                "--out",
                out,
            ],
            &dir,
        );
        std::fs::read(dir.join(out).join("summary.csv")).unwrap()
    };
    let (a, b, c) = (run("a", "3"), run("b", "3"), run("c", "4"));
    assert_eq!(a, b);
    assert_ne!(a, c);
    let t = |d: &str| std::fs::read(dir.join(d).join("trajectory.csv")).unwrap();
    assert_eq!(t("a"), t("b"));
}

/// A bad route or flag: `gridnav run --grid fine --out o ARGS` with
/// `route.csv` holding `text`.
struct Bad {
    text: String,
    args: &'static [&'static str],
    says: &'static [&'static str],
}

fn bad(text: impl Into<String>, says: &'static [&'static str]) -> Bad {
    Bad {
        text: text.into(),
        args: &["--path", "route.csv"],
        says,
    }
}

fn flag(args: &'static [&'static str], says: &'static [&'static str]) -> Bad {
    Bad {
        text: CLEAR.into(),
        args,
        says,
    }
}

/// Every bad route file and every flag `--path` refuses beside it.
fn bad_rows() -> Vec<Bad> {
    let many: String = std::iter::once("x,y\n".to_string())
        .chain((0..=gridnav::sim::MAX_ROUTE_WAYPOINTS).map(|i| format!("{},0\n", i as f64 * 1e-5)))
        .collect();
    vec![
        Bad {
            args: &["--path", "gone.csv"],
            ..bad("", &["gone.csv", "does not exist"])
        },
        bad("", &["route.csv:1:", "empty", "x and y"]),
        bad(
            "1.0,2.0\n3,4\n",
            &["route.csv:1:", "no column `x`", "1.0,2.0"],
        ),
        bad("x,z\n1,2\n3,4\n", &["route.csv:1:", "no column `y`"]),
        bad("x,y,x\n1,2,3\n", &["route.csv:1:", "repeats column 1"]),
        bad(
            "x,y\n1,2\nabc,3\n",
            &["route.csv:3:", "`x`", "abc", "finite number"],
        ),
        bad(
            "x,y\n1,NaN\n2,3\n",
            &["route.csv:2:", "`y`", "NaN", "finite number"],
        ),
        bad("x,y\ninf,1\n2,3\n", &["route.csv:2:", "`x`", "inf"]),
        bad("x,y\n1,2\n3\n", &["route.csv:3:", "1 fields, expected 2"]),
        bad("x,y\n1,2\n", &["route.csv:3:", "1 waypoint", "at least 2"]),
        bad("x,y\n", &["route.csv:2:", "0 waypoints", "at least 2"]),
        bad("x,y\n1,2\n9,2\n", &["route.csv:3:", "`x`", "9", "bounds"]),
        bad("x,y\n1,2\n1,-7\n", &["route.csv:3:", "`y`", "-7", "bounds"]),
        bad(
            "x,y\n1,2\n\n1,2\n3,3\n",
            &["route.csv:4:", "`x,y`", "(1, 2)", "on line 2"],
        ),
        bad(
            many,
            &["route.csv:100002:", "`waypoints`", "at most 100000"],
        ),
        // The first waypoint in L7: the robot cannot start there.
        bad(
            "x,y\n1.776,-2.4438\n2.6,-2.4438\n",
            &["--path route.csv", "waypoints[0]", "obstacle cell"],
        ),
        flag(
            &["--path", "route.csv", "--start=0,0", "--goal", "1,1"],
            &["--path", "--start"],
        ),
        flag(
            &["--path", "route.csv", "--case", "fine-A"],
            &["--path", "--case"],
        ),
        flag(
            &["--path", "route.csv", "--planner", "online"],
            &["--path", "--planner"],
        ),
        flag(
            &["--path", "route.csv", "--mode", "plan-while-drive"],
            &["--path", "--mode"],
        ),
        flag(
            &["--path", "route.csv", "--heuristic", "zero"],
            &["--path", "--heuristic"],
        ),
        flag(
            &["--path", "route.csv", "--sensor-range", "2"],
            &["--path", "--sensor-range"],
        ),
        flag(
            &["--path", "route.csv", "--max-steps", "9"],
            &["--path", "--max-steps"],
        ),
        flag(
            &["--path", "route.csv", "--sensing", "physics"],
            &["--path", "--sensing"],
        ),
    ]
}

#[test]
fn run_path_bad_input_exits_two_naming_file_and_line_and_writes_nothing() {
    let rows = bad_rows();
    let dir = scratch("run-path-bad");
    let mut failures = Vec::new();
    for (k, row) in rows.iter().enumerate() {
        std::fs::write(dir.join("route.csv"), &row.text).unwrap();
        let mut args = vec!["run", "--grid", "fine", "--out", "o"];
        args.extend(row.args);
        let o = gridnav(&args, &dir);
        let err = String::from_utf8_lossy(&o.stderr);
        let mut wrong: Vec<String> = row
            .says
            .iter()
            .filter(|w| !err.contains(*w))
            .map(|w| format!("does not say {w:?}"))
            .collect();
        if o.status.code() != Some(2) {
            wrong.push(format!("exit {:?}", o.status.code()));
        }
        if dir.join("o").exists() {
            wrong.push("wrote o/".into());
        }
        if err.contains("panicked") {
            wrong.push("panicked".into());
        }
        if let Some(j) = crate::support::jargon(&err) {
            wrong.push(format!("jargon {j}"));
        }
        if !wrong.is_empty() {
            failures.push(format!(
                "row {k} {:?}: {}\n  {}",
                row.args,
                wrong.join("; "),
                err.trim()
            ));
        }
        let _ = std::fs::remove_dir_all(dir.join("o"));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Without a grid: named, as for --start/--goal.
    std::fs::write(dir.join("route.csv"), CLEAR).unwrap();
    let o = gridnav(&["run", "--path", "route.csv"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--grid"));
}

#[test]
fn run_path_the_drive_path_example_is_under_40_lines() {
    let text = std::fs::read_to_string(root().join("examples/drive_path.rs")).unwrap();
    let lines = text.lines().count();
    assert!(lines < 40, "examples/drive_path.rs has {lines} lines");
    assert!(text.contains("World::load") && text.contains("Waypoints::new"));
}
