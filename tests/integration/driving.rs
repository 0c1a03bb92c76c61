//! Driving plans with the controller on the kinematic unicycle: every ds1
//! case in both modes reaches its goal within tolerance, the commands stay
//! within the limits, the final approach ends on the goal point, seeds make
//! runs reproducible, and dynamic worlds are driven through their events.

use gridnav::grid::Truth;
use gridnav::plan::{CostModel, Outcome, PlannerKind};
use gridnav::sim::{DriveMode, DriveOutcome};
use gridnav::study::{Bodies, RunQuery, RunReport, run_query};
use gridnav::world::Noise;
use gridnav::{Point2, World};

fn run(world: &World, case: &str, grid: Option<&str>, mode: DriveMode, noise: Noise) -> RunReport {
    let mut q = RunQuery::for_case(world, case, grid).unwrap();
    q.mode = mode;
    q.noise = noise;
    q.model = Bodies::Kinematic;
    run_query(world, &q).unwrap()
}

/// Checks every command of a run against the robot's limits.
fn assert_within_limits(world: &World, r: &RunReport) {
    let l = world.robot.limits;
    let dt = r.query.control.period;
    let eps = 1e-9;
    let mut prev = (0.0, 0.0);
    for s in &r.drive.samples {
        let (v, w) = (s.command.v, s.command.omega);
        assert!(v >= 0.0 && v <= l.max_speed + eps, "v {v} at t {}", s.t);
        assert!(w.abs() <= l.max_omega + eps, "omega {w} at t {}", s.t);
        assert!(
            (v - prev.0).abs() <= l.max_accel * dt + eps,
            "dv at t {}",
            s.t
        );
        assert!(
            (w - prev.1).abs() <= l.max_alpha * dt + eps,
            "domega at t {}",
            s.t
        );
        prev = (v, w);
    }
}

#[test]
fn every_ds1_case_in_both_modes_with_and_without_noise_reaches_its_goal_within_limits() {
    let world = World::ds1();
    let tol = world.control.goal_tolerance;
    for case in &world.cases {
        for mode in DriveMode::ALL {
            for noise in [Noise::NONE, Noise::DEFAULT] {
                let r = run(&world, &case.name, None, mode, noise);
                let label = format!("{} {mode} {noise}", case.name);
                assert_eq!(r.drive.outcome, DriveOutcome::Reached, "{label}");
                assert!(r.metrics.final_distance <= tol, "{label}: {:?}", r.metrics);
                let t = r.metrics.time_to_goal.expect("reached");
                assert!(t > 0.0 && t < 60.0, "{label}: {t} s");
                assert_within_limits(&world, &r);
                // The trajectory stays near the plan (the fine grid's margin
                // is the 0.3 m inflation).
                assert!(r.metrics.cross_track_max < 0.15, "{label}: {:?}", r.metrics);
            }
        }
    }
}

#[test]
fn final_approach_ends_on_the_goal_point_and_never_backs_up_past_it() {
    // coarse-A's goal (0.5, 1.5) is a corner of four cells of the fine grid:
    // a robot that drives to the goal cell's centre and back misses it.
    let world = World::ds1();
    let goal = Point2::new(0.5, 1.5);
    for mode in DriveMode::ALL {
        let r = run(&world, "coarse-A", Some("fine"), mode, Noise::NONE);
        assert_eq!(r.drive.outcome, DriveOutcome::Reached, "{mode}");
        let last = r.drive.samples.last().unwrap().pose.point();
        assert!(
            last.distance(goal) <= world.control.goal_tolerance,
            "{mode}: {last}"
        );
        let centre = r.grid.center_of(r.goal);
        assert!(
            last.distance(centre) > 0.05,
            "{mode}: ended on the cell centre"
        );
        // Never past the goal along the last leg's direction.
        let wp = &r.drive.waypoints;
        let prev = wp[wp.len() - 2];
        let (lx, ly) = (goal.x - prev.x, goal.y - prev.y);
        let n = lx.hypot(ly);
        for s in &r.drive.samples {
            let p = s.pose.point();
            let beyond = ((p.x - goal.x) * lx + (p.y - goal.y) * ly) / n;
            assert!(
                beyond <= world.control.goal_tolerance,
                "{mode}: {beyond} m past at t {}",
                s.t
            );
            assert!(s.command.v >= 0.0);
        }
    }
}

#[test]
fn p_controller_reaches_the_goals_too() {
    let world = World::ds1();
    for case in ["coarse-B", "fine-C"] {
        let mut q = RunQuery::for_case(&world, case, None).unwrap();
        q.control.kind = gridnav::world::ControllerKind::P;
        let r = run_query(&world, &q).unwrap();
        assert_eq!(r.drive.outcome, DriveOutcome::Reached, "{case}");
        assert_within_limits(&world, &r);
    }
}

#[test]
fn a_time_limit_too_short_ends_with_timeout() {
    let world = World::ds1();
    let mut q = RunQuery::for_case(&world, "coarse-C", None).unwrap();
    q.plan.time_limit = Some(3.0);
    let r = run_query(&world, &q).unwrap();
    assert_eq!(r.drive.outcome, DriveOutcome::Timeout);
    assert!(r.metrics.time_to_goal.is_none());
    assert!(r.drive.samples.last().unwrap().t <= 3.0 + 1e-9);
}

#[test]
fn a_drive_stops_at_or_before_its_time_limit_whatever_the_period() {
    let world = World::ds1();
    for (limit, period) in [(1.0, 0.1), (1.0, 0.3), (0.9, 0.3), (1.05, 0.1), (0.5, 0.02)] {
        let mut q = RunQuery::for_case(&world, "fine-A", None).unwrap();
        q.plan.time_limit = Some(limit);
        q.control.period = period;
        let r = run_query(&world, &q).unwrap();
        assert_eq!(r.drive.outcome, DriveOutcome::Timeout, "{limit} {period}");
        let last = r.drive.samples.last().unwrap().t;
        // At or before the limit, and the next period would pass it.
        assert!(last <= limit + 1e-9, "{limit} {period}: {last}");
        assert!(last + period > limit + 1e-9, "{limit} {period}: {last}");
        let reference = r.reference.as_ref().unwrap();
        assert_eq!(reference.drive.outcome, DriveOutcome::Timeout);
        assert!(reference.drive.samples.last().unwrap().t <= limit + 1e-9);
    }
}

#[test]
fn an_offline_plan_cut_by_its_time_limit_reports_the_cells_it_reached() {
    let world = World::ds1();
    let mut q = gridnav::study::PlanQuery::for_case(
        &world,
        "fine-A",
        None,
        gridnav::plan::CostModel::Course,
    )
    .unwrap();
    q.time_limit = Some(3.0);
    let r = gridnav::study::plan_query(&world, &q).unwrap();
    assert_eq!(r.outcome, Outcome::Timeout);
    let path = r.path.as_ref().unwrap();
    assert_eq!(path.cells.len(), r.times.len());
    assert_eq!(path.cells.len(), r.step_costs.len());
    assert!(r.times.iter().all(|&t| t <= 3.0), "{:?}", r.times);
    assert!(r.step_costs[1..].iter().all(|&c| c > 0.0));
    assert!((path.cost - r.step_costs.iter().sum::<f64>()).abs() < 1e-9);
}

#[test]
fn every_planner_drives_in_both_modes_on_the_fine_cases() {
    let world = World::ds1();
    for planner in PlannerKind::ALL {
        for mode in DriveMode::ALL {
            let mut q = RunQuery::for_case(&world, "fine-B", None).unwrap();
            if !planner.supports(q.plan.model) {
                // jps: octile only.
                q.plan.model = CostModel::Octile;
                q.plan.heuristic = CostModel::Octile.default_heuristic();
            }
            q.plan.planner = planner;
            q.mode = mode;
            let r = run_query(&world, &q).unwrap();
            assert_eq!(r.drive.outcome, DriveOutcome::Reached, "{planner} {mode}");
            // The planned cells run from start to goal; a plan made first is
            // connected (plan-while-drive's decisions are made from wherever
            // the robot ended, so they need not be).
            let cells = &r.drive.cells;
            assert_eq!(cells.first(), Some(&r.start), "{planner} {mode}");
            assert_eq!(cells.last(), Some(&r.goal), "{planner} {mode}");
            if mode == DriveMode::PlanThenDrive {
                assert!(
                    cells
                        .windows(2)
                        .all(|w| w[0].ix.abs_diff(w[1].ix) <= 1 && w[0].iy.abs_diff(w[1].iy) <= 1),
                    "{planner} {mode}"
                );
            }
        }
    }
}

#[test]
fn dynamic_worlds_are_driven_through_their_events_without_entering_occupied_cells() {
    for (file, case) in [
        ("corridor.toml", "east"),
        ("door.toml", "through"),
        ("ds1-dynamic.toml", "fine-A"),
    ] {
        let world = World::load(&crate::support::root().join("worlds").join(file)).unwrap();
        assert!(world.cases.iter().any(|c| c.name == case), "{file}: {case}");
        for mode in DriveMode::ALL {
            let mut q = RunQuery::for_case(&world, case, None).unwrap();
            q.plan.planner = PlannerKind::DStarLite;
            q.mode = mode;
            q.model = Bodies::Kinematic;
            let r = run_query(&world, &q).unwrap();
            assert_eq!(r.drive.outcome, DriveOutcome::Reached, "{file} {mode}");
            // Replay the world's clock along the trajectory.
            let preset = world.grid(&q.plan.grid).unwrap();
            let mut truth = Truth::of_world(&world, &preset.params).unwrap();
            for s in &r.drive.samples {
                let cell = s.cell.expect("on the grid");
                truth.advance(s.t, cell);
                assert_ne!(
                    truth.grid().state(cell),
                    gridnav::grid::CellState::Occupied,
                    "{file} {mode}: in an occupied cell at t {}",
                    s.t
                );
            }
        }
    }
}

/// A body whose state turns to NaN after a few periods (a solver blowing
/// up): the run ends with an outcome, not a panic.
struct Exploding {
    inner: gridnav::sim::Kinematic,
    steps: u32,
}

impl gridnav::sim::Body for Exploding {
    fn pose(&self) -> gridnav::geometry::Pose {
        if self.steps > 5 {
            gridnav::geometry::Pose::new(f64::NAN, f64::NAN, f64::NAN)
        } else {
            self.inner.pose()
        }
    }
    fn velocity(&self) -> gridnav::geometry::Twist {
        self.inner.velocity()
    }
    fn step(
        &mut self,
        command: gridnav::geometry::Twist,
        dt: f64,
        scene: Option<&gridnav::world::Scene>,
    ) {
        self.steps += 1;
        self.inner.step(command, dt, scene);
    }
}

#[test]
fn a_body_whose_state_turns_nan_ends_the_run_with_an_outcome() {
    use gridnav::sim::{DriveConfig, Sensing, plan_then_drive};
    let world = World::ds1();
    let preset = world.grid("coarse").unwrap();
    let grid = gridnav::OccupancyGrid::from_world(&world, &preset.params).unwrap();
    let case = world.case("coarse-A").unwrap();
    let (s, g) = (
        grid.cell_of(case.start).unwrap(),
        grid.cell_of(case.goal).unwrap(),
    );
    let mut astar = gridnav::plan::AStar::new(&grid, gridnav::plan::CostModel::Course);
    let (path, _) = astar.plan(s, g, gridnav::plan::CostModel::Course.default_heuristic());
    let mut body = Exploding {
        inner: gridnav::sim::Kinematic::new(
            gridnav::geometry::Pose::new(case.start.x, case.start.y, 0.0),
            Noise::NONE,
            1,
            1,
        ),
        steps: 0,
    };
    let config = DriveConfig {
        control: world.control,
        limits: world.robot.limits,
        time_limit: 60.0,
        max_legs: 1000,
        stop_on_collision: false,
        sensing: Sensing::Grid,
        grid: preset.params,
        radius: world.robot.radius,
    };
    let mut truth = gridnav::grid::Truth::fixed(grid);
    let trip = gridnav::sim::Trip {
        model: gridnav::plan::CostModel::Course,
        start: case.start,
        goal: case.goal,
    };
    let drive = plan_then_drive(
        &mut body,
        &mut truth,
        &trip,
        &path.unwrap().cells,
        Outcome::Reached,
        &config,
    );
    assert_eq!(drive.outcome, DriveOutcome::Stuck);
    assert!(drive.samples.iter().all(|x| x.pose.is_finite()));
    assert!(drive.time_to_goal.is_none());
}

#[test]
fn plan_while_drive_on_a_grid_finer_than_the_waypoint_tolerance_moves_on() {
    // At 0.05 m the next cell's centre is within the 0.05 m waypoint
    // tolerance from the start: a leg must still take the robot out of
    // its cell (it used to end at once and repeat until the leg cap).
    let world = World::ds1();
    let mut q = RunQuery::for_case(&world, "fine-A", None).unwrap();
    q.plan.params.resolution = 0.05;
    assert!(q.control.waypoint_tolerance >= q.plan.params.resolution);
    q.mode = DriveMode::PlanWhileDrive;
    q.model = Bodies::Kinematic;
    let r = run_query(&world, &q).unwrap();
    assert_eq!(r.drive.outcome, DriveOutcome::Reached);
    // About 60 cells of path, one plan a leg (it was 671 997 legs, to the
    // cap, and the robot stuck 2 m short).
    assert!(r.plans < 100, "{} plans", r.plans);
    assert_within_limits(&world, &r);
}

#[test]
fn plan_while_drive_follows_the_offline_plan_about_as_fast_as_plan_then_drive() {
    // The robot decides cell by cell but steers for the plan's next corner.
    // It used to aim at every cell centre: 43.4 s over the three fine cases
    // against 32.4 s planning first (fine-C 17.3 s against 11.2 s); now
    // 37.0 s (fine-B, whose plan weaves between margins, is the slowest).
    let world = World::ds1();
    let (mut then, mut meanwhile) = (0.0, 0.0);
    for case in ["fine-A", "fine-B", "fine-C"] {
        let time = |mode| {
            let r = run(&world, case, None, mode, Noise::NONE);
            assert_eq!(r.drive.outcome, DriveOutcome::Reached, "{case} {mode:?}");
            assert_within_limits(&world, &r);
            r.drive.time_to_goal.unwrap()
        };
        then += time(DriveMode::PlanThenDrive);
        meanwhile += time(DriveMode::PlanWhileDrive);
    }
    assert!(
        meanwhile <= 1.2 * then,
        "plan-while-drive {meanwhile:.1} s in all against {then:.1} s"
    );
}

/// A robot that cuts a corner into an inflated cell, which `octile` forbids,
/// heads for the nearest cell it may plan from and reaches the goal that
/// `plan` reaches: a reachable goal is never `no-path` (issue 16).
#[test]
fn a_robot_inside_its_planning_margin_finds_its_way_out() {
    let world = World::ds1();
    for planner in [PlannerKind::Offline, PlannerKind::Online] {
        let mut q = RunQuery::for_case(&world, "fine-C", None).unwrap();
        q.plan.params.resolution = 0.02;
        q.plan.params.inflation = 0.3;
        q.plan.grid = "custom".into();
        q.plan.model = gridnav::plan::CostModel::Octile;
        q.plan.heuristic = q.plan.model.default_heuristic();
        q.plan.set_planner(planner);
        q.mode = DriveMode::PlanWhileDrive;
        q.model = Bodies::Physics;
        let r = run_query(&world, &q).unwrap();
        assert_eq!(r.drive.outcome, DriveOutcome::Reached, "{planner}");
        assert!(
            r.drive.off_cell > 0,
            "{planner}: the robot never left its cells"
        );
    }
}

/// A run with no path stands at its start: its final distance is the start's
/// distance to the goal, its planned length 0 (not NaN, not -0).
#[test]
fn a_run_with_no_path_reports_where_the_robot_stands() {
    let text = include_str!("../../worlds/trap.toml").to_string()
        + "\n[[obstacles]]\nkind = \"rect\"\nid = \"lid\"\nmin = [0.0, 1.0]\nmax = [1.0, 4.0]\n";
    let world = World::from_toml_str(&text, "closed trap").unwrap();
    let mut q = RunQuery::for_case(&world, "escape", None).unwrap();
    q.plan.model = gridnav::plan::CostModel::Octile;
    q.plan.heuristic = q.plan.model.default_heuristic();
    let r = run_query(&world, &q).unwrap();
    assert_eq!(r.drive.outcome, DriveOutcome::NoPath);
    let case = world.case("escape").unwrap();
    assert!((r.metrics.final_distance - case.start.distance(case.goal)).abs() < 1e-12);
    assert!(r.drive.planned_length().to_bits() == 0.0f64.to_bits());
}

/// A robot steering by its wheel odometry switches waypoints where it
/// believes it is: it used to wait at a waypoint its estimate had reached
/// and its true pose had not, turning in place until it was `stuck`.
#[test]
fn odometry_steered_drives_switch_waypoints_on_the_estimate() {
    let world = World::ds1();
    for seed in [1, 3] {
        let mut q = RunQuery::for_case(&world, "coarse-A", None).unwrap();
        q.physics.localization = gridnav::world::Localization::Odometry;
        q.seed = seed;
        let r = run_query(&world, &q).unwrap();
        assert_eq!(r.drive.outcome, DriveOutcome::Reached, "seed {seed}");
    }
}
