//! Timed and triggered world events: the world file's checks, the scene
//! over time, and runs on the dynamic worlds.

use gridnav::grid::CellState;
use gridnav::plan::{CostModel, Outcome, PlannerKind};
use gridnav::study::{self, PlanQuery};
use gridnav::world::GridParams;
use gridnav::world::{Scene, Shape};
use gridnav::{OccupancyGrid, Point2, World};

use crate::support::root;

fn world(name: &str) -> World {
    World::load(&root().join(format!("worlds/{name}.toml"))).unwrap()
}

const BASE: &str = r#"name = "t"
[bounds]
x_min = 0.0
x_max = 10.0
y_min = 0.0
y_max = 5.0

[[obstacles]]
kind = "rect"
id = "box"
min = [4.0, 1.0]
max = [5.0, 2.0]
"#;

fn error_of(events: &str) -> String {
    World::from_toml_str(&format!("{BASE}\n{events}"), "ev.toml")
        .unwrap_err()
        .to_string()
}

#[test]
fn events_bad_input_names_line_field_and_expectation() {
    let e = error_of("[[events]]\nobstacle = \"box\"\naction = \"vanish\"\nat = -1.0\n");
    assert_eq!(
        e,
        "ev.toml:17: field `events[0].at` is -1, expected a time >= 0 s"
    );
    let e = error_of("[[events]]\nobstacle = \"crate\"\naction = \"vanish\"\nat = 1.0\n");
    assert!(
        e.contains("`events[0].obstacle` is \"crate\", expected the id of an obstacle (box)"),
        "{e}"
    );
    let e = error_of("[[events]]\nobstacle = \"box\"\naction = \"move\"\nat = 1.0\nspeed = 1.0\n");
    assert!(
        e.contains("`events[0].waypoints` is missing, expected a move to have waypoints"),
        "{e}"
    );
    let e = error_of(
        "[[events]]\nobstacle = \"box\"\naction = \"move\"\nat = 1.0\nwaypoints = [[1.0, 1.0]]\nspeed = 0.0\n",
    );
    assert!(
        e.contains("`events[0].speed` is 0, expected a speed > 0 and at most 20 m/s"),
        "{e}"
    );
    let e = error_of(
        "[[events]]\nobstacle = \"box\"\naction = \"move\"\nat = 1.0\nwaypoints = []\nspeed = 1.0\n",
    );
    assert!(e.contains("`events[0].waypoints` is no points"), "{e}");
    let e = error_of(
        "[[events]]\nobstacle = \"box\"\naction = \"appear\"\nwhen_robot_enters = { min = [8.0, 1.0], max = [12.0, 2.0] }\n",
    );
    assert!(e.contains("`events[0].when_robot_enters`"), "{e}");
    assert!(e.contains("inside the world bounds"), "{e}");
    let e = error_of("[[events]]\nobstacle = \"box\"\naction = \"vanish\"\n");
    assert!(e.contains("is missing, expected a trigger"), "{e}");
    let e = error_of("[[events]]\nobstacle = \"box\"\naction = \"explode\"\nat = 1.0\n");
    assert!(e.contains("`events[0].action` is \"explode\""), "{e}");
    let e =
        error_of("[[events]]\nobstacle = \"box\"\naction = \"vanish\"\nat = 1.0\nspeed = 2.0\n");
    assert!(e.contains("no speed on a vanish"), "{e}");
}

#[test]
fn scene_appears_vanishes_moves_and_triggers() {
    let w = World::from_toml_str(
        &format!(
            "{BASE}
[[obstacles]]
kind = \"circle\"
id = \"ball\"
center = [1.0, 4.0]
radius = 0.2
present = false

[[events]]
obstacle = \"ball\"
action = \"appear\"
when_robot_enters = {{ min = [8.0, 0.0], max = [10.0, 5.0] }}

[[events]]
obstacle = \"box\"
action = \"move\"
at = 2.0
waypoints = [[6.0, 1.0]]
speed = 0.5

[[events]]
obstacle = \"box\"
action = \"vanish\"
at = 10.0
"
        ),
        "scene.toml",
    )
    .unwrap();
    let mut scene = Scene::new(&w);
    assert_eq!(scene.shapes().count(), 1, "the ball is absent at first");
    let robot = Point2::new(0.5, 0.5);
    assert!(!scene.advance(1.0, robot));
    assert!(scene.advance(4.0, robot), "the box moves from t = 2 s");
    let anchor = |s: &Scene| s.shapes().next().map(Shape::anchor).unwrap();
    assert_eq!(anchor(&scene), Point2::new(5.0, 1.0));
    scene.advance(9.0, robot);
    assert_eq!(
        anchor(&scene),
        Point2::new(6.0, 1.0),
        "it stops at the last waypoint"
    );
    assert!(
        scene.advance(9.5, Point2::new(9.0, 2.0)),
        "the robot enters the trigger"
    );
    assert_eq!(scene.shapes().count(), 2);
    assert!(scene.advance(10.0, robot));
    assert_eq!(scene.shapes().count(), 1, "the box vanished");
    // The grid follows the scene.
    let params = GridParams {
        resolution: 0.5,
        ..GridParams::default()
    };
    let g = OccupancyGrid::from_scene(&w, &scene, &params).unwrap();
    assert!(g.count(CellState::Occupied) > 0);
    assert_eq!(
        g.state(g.cell_of(Point2::new(6.25, 1.25)).unwrap()),
        CellState::Free
    );
}

/// Runs a planner on a dynamic world's case under `octile`.
fn run(w: &World, case: &str, planner: PlannerKind) -> study::PlanReport {
    let mut q = PlanQuery::for_case(w, case, None, CostModel::Octile).unwrap();
    q.planner = planner;
    if matches!(planner, PlannerKind::DStarLite | PlannerKind::ReplanAStar) {
        q.sensor_range = Some(1.0);
    }
    study::plan_query(w, &q).unwrap()
}

#[test]
fn dynamic_worlds_are_reached_without_entering_a_cell_occupied_at_that_time() {
    let cases = [
        ("corridor", "east"),
        ("door", "through"),
        ("ds1-dynamic", "fine-A"),
        ("ds1-dynamic", "fine-C"),
    ];
    for (name, case) in cases {
        let w = world(name);
        assert!(!w.events.is_empty());
        for planner in [
            PlannerKind::OnlineRevisit,
            PlannerKind::DStarLite,
            PlannerKind::ReplanAStar,
        ] {
            let r = run(&w, case, planner);
            assert_eq!(r.outcome, Outcome::Reached, "{name} {case} {planner}");
            let path = r.path.as_ref().unwrap();
            assert_eq!(r.states.len(), path.cells.len());
            // Planned moves go to free cells; a moving obstacle's margin may
            // reach a cell while the robot moves onto it, its body never.
            assert!(
                r.states.iter().all(|&s| s != CellState::Occupied),
                "{name} {case} {planner}: entered an occupied cell"
            );
            assert!(r.times.windows(2).all(|t| t[1] > t[0]), "time runs forward");
            // Replay the scene independently of the run and check each
            // arrival against the grid at that time.
            let mut scene = Scene::new(&w);
            let params = w.grid(&w.case(case).unwrap().grid).unwrap().params;
            for (&c, &t) in path.cells.iter().zip(&r.times) {
                scene.advance(t, r.grid.center_of(c));
                let g = OccupancyGrid::from_scene(&w, &scene, &params).unwrap();
                assert_ne!(
                    g.state(c),
                    CellState::Occupied,
                    "{name} {planner}: {c} occupied at t = {t}"
                );
            }
        }
    }
}

#[test]
fn dynamic_worlds_block_fixed_plans_and_force_detours() {
    // Offline plans do not replan: the box and the drop stop them.
    assert_eq!(
        run(&world("corridor"), "east", PlannerKind::Offline).outcome,
        Outcome::Stuck
    );
    assert_eq!(
        run(&world("ds1-dynamic"), "fine-A", PlannerKind::Offline).outcome,
        Outcome::Stuck
    );
    // The replanning robot detours through the northern corridor.
    let r = run(&world("corridor"), "east", PlannerKind::DStarLite);
    assert!(
        r.path
            .unwrap()
            .cells
            .iter()
            .any(|&c| r.grid.center_of(c).y > 3.25)
    );
    assert!(r.replans.len() > 1);
    // Without its events the ds1 world's fine-A is walked straight.
    let mut w = world("ds1-dynamic");
    w.events.clear();
    assert_eq!(
        run(&w, "fine-A", PlannerKind::Offline).outcome,
        Outcome::Reached
    );
}
