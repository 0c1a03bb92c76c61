//! The physics truth, rapier's way: build a world, step it, assert. Walls
//! stop and deflect the robot, corner cuts on the coarse ds1 grid are
//! collisions while the inflated fine cases have none, obstacles that
//! appear are sensed and avoided, movers that hit a standing robot are
//! counted, and the kinematic reference agrees with the physics body in
//! free space.

use gridnav::control::{Pose, Twist};
use gridnav::grid::{Cell, CellState};
use gridnav::plan::{Outcome, PlannerKind};
use gridnav::sim::{
    Body, Colliders, DriveMode, Noise, Physics, PhysicsParams, Sensing, merged_rectangles,
};
use gridnav::study::{Model, RunQuery, run_query};
use gridnav::world::Scene;
use gridnav::{OccupancyGrid, Point2, World};

use crate::support::random_grid;

fn world(extra: &str) -> World {
    let text = format!(
        "name = \"box\"\n[bounds]\nx_min = 0.0\nx_max = 4.0\ny_min = 0.0\ny_max = 4.0\n[robot]\nradius = 0.1\nmax_speed = 0.5\n[[grids]]\nname = \"g\"\nresolution = 0.1\n[[cases]]\nname = \"a\"\nstart = [0.5, 0.5]\ngoal = [3.5, 3.5]\ngrid = \"g\"\n{extra}"
    );
    World::from_toml_str(&text, "box.toml").unwrap()
}

#[test]
fn a_robot_driven_into_a_wall_at_top_speed_stops_at_it_and_slides_along() {
    let w = world("");
    let scene = Scene::new(&w);
    // Heading 30 degrees left of east, toward the east wall.
    let theta = 30f64.to_radians();
    let mut p = Physics::new(
        &w,
        &scene,
        &PhysicsParams::default(),
        0.1,
        0.1,
        Pose::new(3.0, 1.0, theta),
    )
    .unwrap();
    let mut ys = Vec::new();
    for _ in 0..60 {
        p.step(Twist::new(0.5, 0.0), 0.1, None);
        let q = p.pose();
        assert!(q.x <= 4.0 - 0.1 + 1e-3, "through the wall: x {}", q.x);
        ys.push(q.y);
    }
    let r = p.report();
    assert_eq!(r.episodes.len(), 1, "one contact episode: {:?}", r.episodes);
    assert!(r.max_penetration < 1e-3, "{}", r.max_penetration);
    // Against the wall it keeps sliding north: the wall takes the normal
    // component only.
    let last = p.pose();
    assert!((last.x - 3.9).abs() < 1e-3, "{last:?}");
    let (a, b) = (ys[40], ys[59]);
    let sliding = (b - a) / 1.9;
    assert!(
        (sliding - 0.5 * theta.sin()).abs() < 0.02,
        "sliding at {sliding} m/s"
    );
    assert!(p.in_contact());
}

#[test]
fn coarse_corner_cuts_are_collisions_and_the_inflated_fine_cases_have_none() {
    let w = World::ds1();
    let mut cut_cases = 0;
    for case in &w.cases {
        let mut q = RunQuery::for_case(&w, &case.name, None).unwrap();
        q.model = Model::Physics;
        q.noise = Noise::NONE;
        let r = run_query(&w, &q).unwrap();
        let contacts = r.contacts.as_ref().unwrap();
        let cells = &r.plan.as_ref().unwrap().path.as_ref().unwrap().cells;
        // Diagonal moves that pass the corner of an occupied cell.
        let corners: Vec<Point2> = cells
            .windows(2)
            .filter(|m| m[0].ix != m[1].ix && m[0].iy != m[1].iy)
            .filter(|m| {
                [Cell::new(m[1].ix, m[0].iy), Cell::new(m[0].ix, m[1].iy)]
                    .iter()
                    .any(|&c| r.grid.state(c) == CellState::Occupied)
            })
            .map(|m| {
                let (a, b) = (r.grid.center_of(m[0]), r.grid.center_of(m[1]));
                Point2::new(f64::midpoint(a.x, b.x), f64::midpoint(a.y, b.y))
            })
            .collect();
        if case.grid == "coarse" && !corners.is_empty() {
            cut_cases += 1;
            assert!(
                !contacts.episodes.is_empty(),
                "{}: corner cut not seen",
                case.name
            );
            for e in &contacts.episodes {
                let near = corners.iter().any(|c| c.distance(e.at) < 0.5);
                assert!(
                    near,
                    "{}: collision at {} is at no corner cut",
                    case.name, e.at
                );
            }
        }
        if case.grid == "fine" {
            assert!(
                contacts.episodes.is_empty(),
                "{}: {:?}",
                case.name,
                contacts.episodes
            );
            // fine-B starts 1 cm from the east wall; nothing comes closer.
            assert!(
                contacts.min_clearance > 0.005,
                "{}: {}",
                case.name,
                contacts.min_clearance
            );
        }
        assert_eq!(r.drive.outcome, Outcome::Reached, "{}", case.name);
    }
    assert!(cut_cases >= 2, "the coarse ds1 plans cut corners");
}

#[test]
fn an_obstacle_that_appears_ahead_is_sensed_and_avoided_without_a_collision() {
    let w = World::load(&crate::support::root().join("worlds/corridor.toml")).unwrap();
    for mode in DriveMode::ALL {
        let mut q = RunQuery::for_case(&w, "east", None).unwrap();
        q.plan.planner = PlannerKind::DStarLite;
        q.mode = mode;
        q.model = Model::Physics;
        let r = run_query(&w, &q).unwrap();
        assert_eq!(r.drive.outcome, Outcome::Reached, "{mode}");
        let c = r.contacts.as_ref().unwrap();
        assert!(c.episodes.is_empty(), "{mode}: {:?}", c.episodes);
        assert!(
            matches!(c.colliders, Colliders::Voxels(_)),
            "events need voxels"
        );
        // It went round by the northern corridor.
        assert!(r.drive.samples.iter().any(|s| s.pose.y > 3.25), "{mode}");
        assert!(
            r.plans > 1 || r.plan.as_ref().is_some_and(|p| p.replans.len() > 1),
            "{mode}: replanned"
        );
    }
}

#[test]
fn a_mover_that_hits_a_robot_standing_still_is_counted() {
    let w = world(
        "[[obstacles]]\nkind = \"rect\"\nid = \"cart\"\nmin = [0.2, 1.8]\nmax = [0.6, 2.2]\n[[events]]\nobstacle = \"cart\"\naction = \"move\"\nat = 1.0\nwaypoints = [[3.6, 2.0]]\nspeed = 0.4\n",
    );
    let mut scene = Scene::new(&w);
    let start = Pose::new(2.0, 2.0, 0.0);
    let mut p = Physics::new(&w, &scene, &PhysicsParams::default(), 0.1, 0.1, start).unwrap();
    for k in 0..100 {
        let t = f64::from(k) * 0.1;
        scene.advance(t, p.pose().point());
        p.step(Twist::default(), 0.1, Some(&scene));
    }
    let r = p.report();
    assert!(!r.episodes.is_empty(), "the cart hit the robot");
    // It reached the robot's disk: 2.0 - 0.1 - 0.2 = 1.7 m to travel from x
    // 0.4 at 0.4 m/s, starting at t = 1 s: contact near t = 1 + 3.25 s.
    let first = r.episodes[0].start;
    assert!((first - 4.25).abs() < 0.2, "first contact at {first}");
    // The robot was pushed east.
    assert!(p.pose().x > 2.5, "{:?}", p.pose());
}

#[test]
fn without_noise_the_reference_and_the_physics_body_agree_in_free_space() {
    let w = world("");
    for mode in DriveMode::ALL {
        let mut q = RunQuery::for_case(&w, "a", None).unwrap();
        q.mode = mode;
        q.noise = Noise::NONE;
        q.model = Model::Both;
        let r = run_query(&w, &q).unwrap();
        assert_eq!(r.drive.outcome, Outcome::Reached);
        let d = r.divergence.unwrap();
        // The body's speed is ramped within each control period (so that no
        // physics step breaks the acceleration limit) while the reference
        // holds each command for the period: the body lags by up to
        // a·dt²/2 a period while accelerating (about 2 cm over the ramp up
        // to 0.5 m/s) and catches up while braking.
        assert!(d.max_distance < 0.03, "{mode}: {d:?}");
        assert!(d.final_distance < 0.005, "{mode}: {d:?}");
        assert!(d.time_to_goal_diff.unwrap().abs() <= 0.2, "{mode}: {d:?}");
        assert_eq!(r.contacts.as_ref().unwrap().episodes.len(), 0);
    }
}

#[test]
fn merged_rectangles_cover_exactly_the_occupied_cells() {
    for seed in 0..20 {
        let g = random_grid(seed, 37, 23, 0.3);
        let mut covered = vec![0u8; g.len()];
        for (a, b) in merged_rectangles(&g) {
            for iy in a.iy..=b.iy {
                for ix in a.ix..=b.ix {
                    let c = Cell::new(ix, iy);
                    assert_eq!(g.state(c), CellState::Occupied, "seed {seed}: {c}");
                    covered[g.index(c)] += 1;
                }
            }
        }
        for (i, &n) in covered.iter().enumerate() {
            let want = u8::from(g.state(g.cell_at(i)) == CellState::Occupied);
            assert_eq!(n, want, "seed {seed}: cell {}", g.cell_at(i));
        }
    }
    // A filled block is one rectangle.
    let mut g = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, 10, 10, 1 << 10).unwrap();
    for iy in 2..6 {
        for ix in 3..8 {
            g.set(Cell::new(ix, iy), CellState::Occupied);
        }
    }
    assert_eq!(
        merged_rectangles(&g),
        vec![(Cell::new(3, 2), Cell::new(7, 5))]
    );
}

#[test]
fn voxels_follow_appearing_and_vanishing_obstacles() {
    let w = world(
        "[[obstacles]]\nkind = \"rect\"\nid = \"door\"\nmin = [1.0, 1.0]\nmax = [1.5, 1.2]\npresent = false\n[[events]]\nobstacle = \"door\"\naction = \"appear\"\nat = 1.0\n[[events]]\nobstacle = \"door\"\naction = \"vanish\"\nat = 2.0\n",
    );
    let mut scene = Scene::new(&w);
    let mut p = Physics::new(
        &w,
        &scene,
        &PhysicsParams::default(),
        0.1,
        0.1,
        Pose::new(0.5, 0.5, 0.0),
    )
    .unwrap();
    assert_eq!(p.report().colliders, Colliders::Voxels(0));
    scene.advance(1.0, Point2::new(0.5, 0.5));
    assert_eq!(p.sync(&scene), 10, "5 x 2 cells appear");
    scene.advance(2.0, Point2::new(0.5, 0.5));
    assert_eq!(p.sync(&scene), 10, "and vanish");
    assert_eq!(p.sync(&scene), 0);
}

#[test]
fn sensing_through_physics_ray_casts_finds_the_dropped_box_and_the_landmarks() {
    // The corridor's box, sensed by rays out to 1 m: the robot detours
    // through the northern corridor and reaches the goal.
    let w = World::load(&crate::support::root().join("worlds/corridor.toml")).unwrap();
    let mut q = RunQuery::for_case(&w, "east", None).unwrap();
    q.plan.planner = PlannerKind::DStarLite;
    q.plan.sensor_range = Some(1.0);
    q.mode = DriveMode::PlanWhileDrive;
    q.model = Model::Physics;
    q.sensing = Sensing::Physics;
    let r = run_query(&w, &q).unwrap();
    assert_eq!(r.drive.outcome, Outcome::Reached);
    assert!(
        r.drive.samples.iter().any(|s| s.pose.y > 3.25),
        "went north"
    );
    assert!(
        r.plans > 2,
        "replanned as the rays found the box: {}",
        r.plans
    );
    // D* Lite on ds1 with rays out to 0.5 m: each landmark is found before
    // the robot is inside its 0.3 m margin, which the planner then keeps.
    let w = World::ds1();
    for case in ["fine-A", "fine-B", "fine-C"] {
        let mut q = RunQuery::for_case(&w, case, None).unwrap();
        q.plan.planner = PlannerKind::DStarLite;
        q.plan.sensor_range = Some(0.5);
        q.mode = DriveMode::PlanWhileDrive;
        q.model = Model::Physics;
        q.sensing = Sensing::Physics;
        let r = run_query(&w, &q).unwrap();
        assert_eq!(r.drive.outcome, Outcome::Reached, "{case}");
        let c = r.contacts.as_ref().unwrap();
        assert!(c.episodes.is_empty(), "{case}");
        assert!(c.min_clearance > 0.005, "{case}: {}", c.min_clearance);
    }
}
