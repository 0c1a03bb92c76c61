//! The physics truth, rapier's way: build a world, step it, assert. The
//! physical world does not change with the planning grid; the body is
//! driven by forces within its motor and traction limits (walls stop it or
//! let it slide as traction says, continuous collision detection holds at
//! the highest speed a world allows); its noise follows the seed; corner
//! cuts are collisions and fail a run; obstacles that appear are sensed and
//! avoided; movers push the robot, which recovers within its limits; a
//! world far from the origin drives as its translated copy; and the
//! kinematic reference agrees with the noise-free body in free space.

use gridnav::geometry::{Pose, Twist};
use gridnav::grid::{Cell, CellState};
use gridnav::plan::PlannerKind;
use gridnav::sim::DriveOutcome;
use gridnav::sim::{Body, Colliders, DriveMode, Physics, PhysicsSetup, Sensing, merged_rectangles};
use gridnav::study::{Bodies, RunQuery, run_query};
use gridnav::world::{Noise, PhysicsNoise, PhysicsParams, Scene, TruthGeometry};
use gridnav::{OccupancyGrid, Point2, World};

use crate::support::random_grid;

fn world(extra: &str) -> World {
    world_with("", extra)
}

/// A 4 m x 4 m box world; `robot` adds lines to its `[robot]` table.
fn world_with(robot: &str, extra: &str) -> World {
    let text = format!(
        "name = \"box\"\n[bounds]\nx_min = 0.0\nx_max = 4.0\ny_min = 0.0\ny_max = 4.0\n[robot]\nradius = 0.1\nmax_speed = 0.5\n{robot}\n[[grids]]\nname = \"g\"\nresolution = 0.1\n[[cases]]\nname = \"a\"\nstart = [0.5, 0.5]\ngoal = [3.5, 3.5]\ngrid = \"g\"\n{extra}"
    );
    World::from_toml_str(&text, "box.toml").unwrap()
}

/// The world's physics without noise.
fn quiet(w: &World) -> PhysicsParams {
    PhysicsParams {
        noise: PhysicsNoise::NONE,
        ..w.physics
    }
}

/// Drives the body of a world with tyre friction `mu` at full speed into
/// the east wall, heading 30 degrees left of east; returns the y it slid
/// along the wall over the last 3 s and the largest x it reached.
fn pressed_into_the_wall(mu: f64) -> (f64, f64, Physics) {
    let w = world_with(&format!("friction = {mu}"), "");
    let scene = Scene::new(&w);
    let theta = 30f64.to_radians();
    let mut p = Physics::new(&PhysicsSetup {
        world: &w,
        scene: &scene,
        params: &quiet(&w),
        period: 0.1,
        start: Pose::new(3.3, 1.0, theta),
        seed: 1,
    })
    .unwrap();
    let mut ys = Vec::new();
    let mut max_x = 0.0f64;
    for _ in 0..100 {
        p.step(Twist::new(0.5, 0.0), 0.1, None);
        let q = p.pose();
        max_x = max_x.max(q.x);
        ys.push(q.y);
    }
    (ys[99] - ys[69], max_x, p)
}

#[test]
fn pressed_into_a_wall_the_body_stops_or_slides_as_its_traction_says() {
    // Quasi-statically the wheels push m a along the heading, the wall takes
    // the normal component, and holding the body still needs a lateral
    // tyre force of m a tan 30 = 0.166 m N: well within mu m g at mu 0.8,
    // beyond it at mu 0.03 (where the wheels' own push, up to mu m g =
    // 0.29 m N, uses up the grip).
    let (slid, max_x, p) = pressed_into_the_wall(0.8);
    assert!(max_x <= 4.0 - 0.1 + 1e-3, "through the wall: x {max_x}");
    assert!(slid.abs() < 0.003, "mu 0.8 holds it: slid {slid} m");
    assert!(p.in_contact());
    // It may bounce off once at the impact; then it stays against the wall.
    let e = &p.report().episodes;
    assert!((1..=2).contains(&e.len()), "{e:?}");
    assert!(e[e.len() - 1].end > 9.9, "{e:?}");
    assert!(p.report().max_penetration < 1e-3);
    let (slid, max_x, _) = pressed_into_the_wall(0.03);
    assert!(max_x <= 4.0 - 0.1 + 1e-3, "through the wall: x {max_x}");
    assert!(slid > 0.03, "mu 0.03 lets it slide north: slid {slid} m");
}

#[test]
fn at_the_highest_speed_a_world_allows_the_body_never_passes_a_thin_wall() {
    // A 2 cm plate across the way, as an exact shape; the robot reaches the
    // world file's speed cap (20 m/s: 0.4 m a physics step) before it.
    let text = "name = \"fast\"\n[bounds]\nx_min = 0.0\nx_max = 40.0\ny_min = 0.0\ny_max = 4.0\n[robot]\nradius = 0.1\nmax_speed = 20.0\nmax_accel = 40.0\n[physics]\ntruth = \"shapes\"\n[[obstacles]]\nkind = \"rect\"\nmin = [30.0, 0.0]\nmax = [30.02, 4.0]\n";
    let w = World::from_toml_str(text, "fast.toml").unwrap();
    let mut p = Physics::new(&PhysicsSetup {
        world: &w,
        scene: &Scene::new(&w),
        params: &quiet(&w),
        period: 0.1,
        start: Pose::new(1.0, 2.0, 0.0),
        seed: 1,
    })
    .unwrap();
    let mut top = 0.0f64;
    for _ in 0..40 {
        p.step(Twist::new(20.0, 0.0), 0.1, None);
        top = top.max(p.velocity().v);
        // A step covers 0.4 m: CCD stops it at the plate, within a cm.
        assert!(
            p.pose().x <= 30.0 - 0.1 + 0.01,
            "through the plate: {:?}",
            p.pose()
        );
    }
    assert!(top > 19.0, "reached {top} m/s");
    assert!(!p.report().episodes.is_empty(), "it hit the plate");
    // A faster robot is refused by the world file.
    let e = World::from_toml_str(
        &text.replace("max_speed = 20.0", "max_speed = 20.5"),
        "fast.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("robot.max_speed") && e.contains("20"), "{e}");
}

#[test]
fn every_planning_grid_drives_in_the_same_physical_world() {
    let w = World::ds1();
    assert_eq!(w.physics.truth, TruthGeometry::Cells { resolution: 0.1 });
    let mut built = Vec::new();
    for case in ["coarse-A", "fine-A"] {
        let q = RunQuery::for_case(&w, case, None).unwrap();
        let c = w.case(case).unwrap();
        let pose = Pose::new(c.start.x, c.start.y, w.robot.start_heading);
        let p = Physics::new(&PhysicsSetup {
            world: &w,
            scene: &Scene::new(&w),
            params: &q.physics,
            period: 0.1,
            start: pose,
            seed: 1,
        })
        .unwrap();
        built.push((
            p.report().colliders,
            p.truth_cells().unwrap().states().to_vec(),
        ));
    }
    assert_eq!(
        built[0], built[1],
        "coarse-A and fine-A build the same colliders"
    );
    assert_eq!(
        built[0].0,
        Colliders::Rectangles(15),
        "one 0.1 m cell a landmark"
    );
    // The exact shapes: a post per landmark.
    let mut p = w.physics;
    p.truth = TruthGeometry::Shapes { post_radius: 0.05 };
    let body = Physics::new(&PhysicsSetup {
        world: &w,
        scene: &Scene::new(&w),
        params: &p,
        period: 0.1,
        start: Pose::new(2.45, -3.55, 0.0),
        seed: 1,
    })
    .unwrap();
    assert_eq!(body.report().colliders, Colliders::Shapes(15));
    assert!(body.truth_cells().is_none());
}

#[test]
fn diagonal_moves_past_1_m_blocks_bend_around_their_corners_without_contact() {
    // On the fixed 0.1 m world every ds1 case is reached without contact.
    let w = World::ds1();
    for case in &w.cases {
        let mut q = RunQuery::for_case(&w, &case.name, None).unwrap();
        q.model = Bodies::Physics;
        let r = run_query(&w, &q).unwrap();
        let c = r.contacts.as_ref().unwrap();
        assert_eq!(r.drive.outcome, DriveOutcome::Reached, "{}", case.name);
        assert!(c.episodes.is_empty(), "{}: {:?}", case.name, c.episodes);
        assert_eq!(r.success(), Some(true), "{}", case.name);
    }
    // A physical world of 1 m blocks (asked for: truth resolution 1 m):
    // the coarse plans' diagonal moves pass the blocks' corners, and the
    // route bends each through the free side cell's centre, so the body
    // never meets a block.
    let mut cut_cases = 0;
    for case in w.cases.iter().filter(|c| c.grid == "coarse") {
        let mut q = RunQuery::for_case(&w, &case.name, None).unwrap();
        q.model = Bodies::Physics;
        q.noise = Noise::NONE;
        q.physics.truth = TruthGeometry::Cells { resolution: 1.0 };
        let r = run_query(&w, &q).unwrap();
        let contacts = r.contacts.as_ref().unwrap();
        let cells = &r.plan.as_ref().unwrap().path.as_ref().unwrap().cells;
        // Diagonal moves past the corner of an occupied cell, and the side
        // cell each bends through.
        let bends: Vec<Point2> = cells
            .windows(2)
            .filter(|m| m[0].ix != m[1].ix && m[0].iy != m[1].iy)
            .filter_map(|m| {
                let sides = [Cell::new(m[1].ix, m[0].iy), Cell::new(m[0].ix, m[1].iy)];
                let occupied = sides.map(|c| r.grid.state(c) == CellState::Occupied);
                match occupied {
                    [true, false] => Some(r.grid.center_of(sides[1])),
                    [false, true] => Some(r.grid.center_of(sides[0])),
                    _ => None,
                }
            })
            .collect();
        if bends.is_empty() {
            continue;
        }
        cut_cases += 1;
        for b in &bends {
            assert!(
                r.drive.waypoints.iter().any(|p| p.distance(*b) < 1e-9),
                "{}: no waypoint at the side cell {b}: {:?}",
                case.name,
                r.drive.waypoints
            );
        }
        assert!(
            contacts.episodes.is_empty(),
            "{}: {:?}",
            case.name,
            contacts.episodes
        );
        assert_eq!(r.success(), Some(true), "{}", case.name);
        assert!(
            r.drive.route_clearance.unwrap() >= w.robot.radius,
            "{}",
            case.name
        );
    }
    assert!(cut_cases >= 2, "the coarse ds1 plans pass corners");
}

#[test]
fn an_obstacle_that_appears_ahead_is_sensed_and_avoided_without_a_collision() {
    let w = World::load(&crate::support::root().join("worlds/corridor.toml")).unwrap();
    for mode in DriveMode::ALL {
        let mut q = RunQuery::for_case(&w, "east", None).unwrap();
        q.plan.planner = PlannerKind::DStarLite;
        q.mode = mode;
        q.model = Bodies::Physics;
        let r = run_query(&w, &q).unwrap();
        assert_eq!(r.drive.outcome, DriveOutcome::Reached, "{mode}");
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
    let mut p = Physics::new(&PhysicsSetup {
        world: &w,
        scene: &scene,
        params: &quiet(&w),
        period: 0.1,
        start,
        seed: 1,
    })
    .unwrap();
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
        q.physics.noise = PhysicsNoise::NONE;
        q.model = Bodies::Both;
        let r = run_query(&w, &q).unwrap();
        assert_eq!(r.drive.outcome, DriveOutcome::Reached);
        let d = r.divergence.unwrap();
        // The body's wheel setpoints ramp within each period from the last
        // command to the new one (half a period behind the reference, which
        // holds each command for its period), and its speed loop lags the
        // setpoint by its time constant: the body runs behind by about
        // lag = period / 2 + tau = 0.1 s, on the same path.
        let lag = q.control.period / 2.0 + w.robot.drive.motor_time_constant;
        assert!(d.lag_mean >= 0.0 && d.lag_mean <= lag, "{mode}: {d:?}");
        assert!(d.lag_max.abs() <= lag + q.control.period, "{mode}: {d:?}");
        assert!(
            d.time_to_goal_diff.unwrap().abs() <= lag + q.control.period,
            "{mode}: {d:?}"
        );
        assert!(d.spatial_max <= q.control.goal_tolerance, "{mode}: {d:?}");
        // The same commands on the textbook model: apart by the distance
        // covered in that lag at top speed, at most.
        // (Plus a physics step: the setpoint ramps step by step.)
        let m = r.mismatch.unwrap();
        assert!(
            m.max_distance <= w.robot.limits.max_speed * (lag + q.physics.dt),
            "{mode}: {m:?}"
        );
        assert_eq!(r.contacts.as_ref().unwrap().episodes.len(), 0);
    }
}

#[test]
fn the_truths_noise_follows_the_seed() {
    let w = World::ds1();
    let traj = |seed: u64, noise: PhysicsNoise| {
        let mut q = RunQuery::for_case(&w, "fine-A", None).unwrap();
        q.model = Bodies::Physics;
        q.seed = seed;
        q.physics.noise = noise;
        let r = run_query(&w, &q).unwrap();
        let rows = gridnav::output::rows::trajectory_rows(&r);
        (format!("{rows:?}"), r.contacts.unwrap().body)
    };
    let (a, body_a) = traj(1, PhysicsNoise::DEFAULT);
    let (b, body_b) = traj(2, PhysicsNoise::DEFAULT);
    assert_ne!(a, b, "seeds 1 and 2 drive differently");
    assert_ne!(body_a, body_b, "and draw different bodies");
    assert_eq!(
        a,
        traj(1, PhysicsNoise::DEFAULT).0,
        "seed 1 twice is identical"
    );
    // Without noise the seed changes nothing, and the body is the nominal
    // robot.
    let (c, body_c) = traj(1, PhysicsNoise::NONE);
    let (d, _) = traj(2, PhysicsNoise::NONE);
    assert_eq!(c, d);
    assert_ne!(a, c);
    assert!((body_c.mass - w.robot.drive.mass).abs() < 1e-12);
    assert!(body_c.wheel_scale.iter().all(|&s| (s - 1.0).abs() < 1e-12));
}

#[test]
fn a_pushed_robot_recovers_within_its_limits() {
    // A cart overtakes the robot from behind while it drives east, shoves
    // it, and the robot drives on to its goal.
    let w = world(
        "[[obstacles]]\nkind = \"rect\"\nid = \"cart\"\nmin = [0.1, 1.6]\nmax = [0.4, 2.4]\n[[events]]\nobstacle = \"cart\"\naction = \"move\"\nat = 1.0\nwaypoints = [[3.0, 1.6]]\nspeed = 1.0\n[[cases]]\nname = \"east\"\nstart = [0.8, 2.0]\ngoal = [3.6, 2.0]\ngrid = \"g\"\n",
    );
    let mut q = RunQuery::for_case(&w, "east", None).unwrap();
    q.model = Bodies::Physics;
    q.noise = Noise::NONE;
    q.physics.noise = PhysicsNoise::NONE;
    // The robot starts facing east.
    let mut w = w;
    w.robot.start_heading = 0.0;
    let r = run_query(&w, &q).unwrap();
    let c = r.contacts.as_ref().unwrap();
    assert!(!c.episodes.is_empty(), "the cart hit the robot");
    assert!(c.impact_steps > 0);
    let l = &w.robot.limits;
    // Outside the steps with a contact impulse, the body's accelerations
    // stay within its limits (f32 rounding aside).
    assert!(c.max_dv_dt <= l.max_accel * 1.01, "{}", c.max_dv_dt);
    assert!(c.max_domega_dt <= l.max_alpha * 1.01, "{}", c.max_domega_dt);
    // And the pushed robot's speed was above what it commanded.
    let pushed = r
        .drive
        .samples
        .iter()
        .any(|s| s.velocity.v > w.robot.limits.max_speed + 0.1);
    assert!(pushed, "the cart shoved it faster than it drives");
    assert_eq!(r.drive.outcome, DriveOutcome::Reached);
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
    let mut p = Physics::new(&PhysicsSetup {
        world: &w,
        scene: &scene,
        params: &quiet(&w),
        period: 0.1,
        start: Pose::new(0.5, 0.5, 0.0),
        seed: 1,
    })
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
    q.model = Bodies::Physics;
    q.sensing = Sensing::Physics;
    let r = run_query(&w, &q).unwrap();
    assert_eq!(r.drive.outcome, DriveOutcome::Reached);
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
        q.model = Bodies::Physics;
        q.sensing = Sensing::Physics;
        let r = run_query(&w, &q).unwrap();
        assert_eq!(r.drive.outcome, DriveOutcome::Reached, "{case}");
        let c = r.contacts.as_ref().unwrap();
        assert!(c.episodes.is_empty(), "{case}");
        assert!(c.min_clearance > 0.005, "{case}: {}", c.min_clearance);
    }
}

/// The ds1 world file moved by `(dx, dy)` metres.
fn translated_ds1(dx: f64, dy: f64) -> World {
    translated(gridnav::world::DS1_TOML, dx, dy)
}

/// A world file (cases, points, circles and rectangles) moved by `(dx, dy)`
/// metres.
fn translated(text: &str, dx: f64, dy: f64) -> World {
    let mut t: toml::Table = text.parse().unwrap();
    let shift = |v: &mut toml::Value, d: f64| {
        *v = toml::Value::Float(v.as_float().unwrap() + d);
    };
    let b = t["bounds"].as_table_mut().unwrap();
    for (k, d) in [("x_min", dx), ("x_max", dx), ("y_min", dy), ("y_max", dy)] {
        shift(b.get_mut(k).unwrap(), d);
    }
    let point = |v: &mut toml::Value| {
        let a = v.as_array_mut().unwrap();
        shift(&mut a[0], dx);
        shift(&mut a[1], dy);
    };
    for c in t["cases"].as_array_mut().unwrap() {
        point(c.get_mut("start").unwrap());
        point(c.get_mut("goal").unwrap());
    }
    for o in t["obstacles"].as_array_mut().unwrap() {
        for key in ["at", "center", "min", "max"] {
            if let Some(v) = o.get_mut(key) {
                point(v);
            }
        }
    }
    World::from_toml_str(&toml::to_string(&t).unwrap(), "ds1-utm.toml").unwrap()
}

#[test]
fn a_world_at_utm_coordinates_drives_as_ds1_does() {
    // rapier works in f32 (a spacing of 0.5 m at 5e6 m); the physics runs
    // in a frame centred on the world, so only the f64 rounding of the
    // shifted inputs (1e-9 m) separates the two.
    let ds1 = World::ds1();
    let far = translated_ds1(5e5, 5e6);
    for case in &ds1.cases {
        for mode in DriveMode::ALL {
            let run = |w: &World| {
                let mut q = RunQuery::for_case(w, &case.name, None).unwrap();
                q.mode = mode;
                run_query(w, &q).unwrap()
            };
            let (a, b) = (run(&ds1), run(&far));
            let what = format!("{} {mode}", case.name);
            assert_eq!(a.drive.outcome, b.drive.outcome, "{what}");
            assert_eq!(a.drive.outcome, DriveOutcome::Reached, "{what}");
            let (ta, tb) = (
                a.metrics.time_to_goal.unwrap(),
                b.metrics.time_to_goal.unwrap(),
            );
            assert!((ta - tb).abs() <= 0.1 + 1e-9, "{what}: {ta} against {tb}");
            assert!(
                (a.metrics.path_length - b.metrics.path_length).abs() < 0.01,
                "{what}: {} against {}",
                a.metrics.path_length,
                b.metrics.path_length
            );
            for (s, t) in a.drive.samples.iter().zip(&b.drive.samples) {
                let moved = Point2::new(t.pose.x - 5e5, t.pose.y - 5e6);
                assert!(s.pose.point().distance(moved) < 0.01, "{what} at {} s", s.t);
            }
            assert_eq!(
                a.contacts.unwrap().episodes.len(),
                b.contacts.unwrap().episodes.len(),
                "{what}"
            );
        }
    }
}

#[test]
fn every_drive_of_the_main_job_stays_within_the_bodys_limits() {
    // The motors give at most m_nominal max_accel (and the matching torque);
    // the body drawn for the run has its own mass, inertia and track, so
    // its executed accelerations reach max_accel m_nominal / m_drawn (and
    // max_alpha m_nominal / m_drawn track_drawn / track_nominal), plus the
    // rolling-resistance feed-forward's error. f32 rounding: 1 %.
    let w = World::ds1();
    let job = gridnav::study::main_job(&w, None, &|| {}).unwrap();
    let (l, d) = (&w.robot.limits, &w.robot.drive);
    let mut with_noise = 0;
    for r in &job.runs {
        let c = r.contacts.as_ref().unwrap();
        let b = c.body;
        let mass = d.mass / b.mass;
        let rolling = d.rolling_resistance * gridnav::world::GRAVITY * (mass - 1.0).abs();
        let a_max = (l.max_accel * mass + rolling) * 1.01;
        let alpha_max = l.max_alpha * mass * b.track_width / d.track_width * 1.01;
        let what = format!(
            "{} {} {}",
            r.query.plan.case, r.query.plan.planner, r.query.mode
        );
        assert!(c.max_dv_dt <= a_max, "{what}: {} > {a_max}", c.max_dv_dt);
        assert!(
            c.max_domega_dt <= alpha_max,
            "{what}: {} > {alpha_max}",
            c.max_domega_dt
        );
        // It does use what it has.
        assert!(c.max_dv_dt >= 0.9 * l.max_accel, "{what}: {}", c.max_dv_dt);
        with_noise += usize::from(!r.query.physics.noise.is_none());
        assert_eq!(r.metrics.max_dv_dt.to_bits(), c.max_dv_dt.to_bits());
    }
    assert!(with_noise > 0, "the main job drives the noisy truth");
}

#[test]
fn a_far_copy_of_a_world_of_circles_rasterizes_as_the_world() {
    // cluttered's circles include one tangent to a cell's corner: exactly
    // on the edge of the overlap test, which rounding at 5e5 m must not
    // decide.
    let text =
        std::fs::read_to_string(crate::support::root().join("worlds/cluttered.toml")).unwrap();
    let near = World::from_toml_str(&text, "cluttered.toml").unwrap();
    let far = translated(&text, 5e5, 5e6);
    for g in &near.grids {
        let a = OccupancyGrid::from_world(&near, &g.params).unwrap();
        let b = OccupancyGrid::from_world(&far, &g.params).unwrap();
        assert_eq!(a.states(), b.states(), "grid {}", g.name);
    }
}

#[test]
fn standing_still_together_is_no_lag() {
    // fine-A starts with a turn in place on both bodies; the body's start
    // position comes back from f32 a few nanometres off, which must not
    // read as being a whole turn behind.
    let w = World::ds1();
    let mut q = RunQuery::for_case(&w, "fine-A", None).unwrap();
    q.noise = Noise::NONE;
    q.physics.noise = PhysicsNoise::NONE;
    let r = run_query(&w, &q).unwrap();
    let d = r.divergence.unwrap();
    assert!(d.lag_mean >= 0.0, "{d:?}");
    let late = d.time_to_goal_diff.unwrap();
    assert!(late > 0.0, "the body arrives later: {d:?}");
    assert!(d.lag_max >= -0.2, "never far ahead: {d:?}");
}

#[test]
fn the_kinematic_model_alone_cannot_tell_success() {
    let w = World::ds1();
    let mut q = RunQuery::for_case(&w, "fine-A", None).unwrap();
    q.model = Bodies::Kinematic;
    let r = run_query(&w, &q).unwrap();
    assert_eq!(r.drive.outcome, DriveOutcome::Reached);
    assert_eq!(r.success(), None);
    assert_eq!(
        gridnav::output::rows::run_summary_row(&w, &r, false).success,
        None
    );
}

#[test]
fn wheel_speed_noise_does_not_average_away_at_short_periods() {
    // The physics body's drift from the textbook model under wheel-speed
    // noise alone, over seeds: about the same at 0.02 s as at 0.1 s (each
    // draw is held for 0.1 s; drawn once a period it fell by about
    // sqrt(5): 1.05 m against 1.76 m).
    let world = World::ds1();
    let drift = |period: f64| {
        let mut sum = 0.0;
        for seed in 1..=6 {
            let mut q = RunQuery::for_case(&world, "fine-A", None).unwrap();
            q.noise = Noise::NONE;
            q.physics.noise = PhysicsNoise {
                wheel_speed: 0.05,
                ..PhysicsNoise::NONE
            };
            q.control.period = period;
            q.seed = seed;
            sum += run_query(&world, &q)
                .unwrap()
                .mismatch
                .unwrap()
                .max_distance;
        }
        sum / 6.0
    };
    let (long, short) = (drift(0.1), drift(0.02));
    assert!(
        (0.75..1.35).contains(&(short / long)),
        "drift {short} m at 0.02 s, {long} m at 0.1 s"
    );
}
