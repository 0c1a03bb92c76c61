//! Physics validation: each a number against what a rigid body must do.
//!
//! - the default step is converged: ds1's six drives (noise off,
//!   plan-then-drive) within 2 % of their cross-track RMS and time to goal
//!   at a step of 0.001 s;
//! - a fast robot does not sink: under 5 mm of penetration at up to 5 m/s,
//!   against cells (merged cuboids and voxels) and exact shapes;
//! - an episode is a physical event: a bump, a press and a slide are one
//!   episode each, two bumps apart in time and place are two;
//! - movers up to the speed bound are caught, faster ones refused, and the
//!   `stop` policy ends a drive at a brief contact;
//! - a free-rolling body decelerates at c g;
//! - an impact at restitution e rebounds at e times its speed.

use gridnav::World;
use gridnav::geometry::{Pose, Twist};
use gridnav::sim::{Body, DriveOutcome, Physics, PhysicsSetup, Touched};
use gridnav::study::{Bodies, CollisionPolicy, RunQuery, run_query};
use gridnav::world::{GRAVITY, Scene};
use gridnav::world::{PhysicsNoise, PhysicsParams};

fn quiet(w: &World) -> PhysicsParams {
    PhysicsParams {
        noise: PhysicsNoise::NONE,
        ..w.physics
    }
}

/// A 20 m x 4 m world with a robot of radius 0.1 m; `robot` and `physics`
/// add lines to its tables, `extra` adds tables.
fn strip(robot: &str, physics: &str, extra: &str) -> World {
    let text = format!(
        "name = \"strip\"\n[bounds]\nx_min = 0.0\nx_max = 20.0\ny_min = 0.0\ny_max = 4.0\n[robot]\nradius = 0.1\n{robot}\n[physics]\n{physics}\n[[grids]]\nname = \"g\"\nresolution = 0.1\n{extra}"
    );
    World::from_toml_str(&text, "strip.toml").unwrap()
}

fn body(w: &World, at: Pose) -> Physics {
    Physics::new(&PhysicsSetup {
        world: w,
        scene: &Scene::new(w),
        params: &quiet(w),
        period: 0.1,
        start: at,
        seed: 1,
    })
    .unwrap()
}

#[test]
fn the_default_step_is_converged_on_ds1s_six_drives() {
    // Noise off, plan-then-drive on the physics body: the default step
    // (0.02 s) against 0.001 s. Measured: within 0.2 %.
    let w = World::ds1();
    for case in [
        "fine-A", "fine-B", "fine-C", "coarse-A", "coarse-B", "coarse-C",
    ] {
        let drive = |dt: Option<f64>| {
            let mut q = RunQuery::for_case(&w, case, None).unwrap();
            q.model = Bodies::Physics;
            q.noise = gridnav::world::Noise::NONE;
            q.physics.noise = PhysicsNoise::NONE;
            if let Some(dt) = dt {
                q.physics.dt = dt;
            }
            let r = run_query(&w, &q).unwrap();
            assert_eq!(r.drive.outcome, DriveOutcome::Reached, "{case}");
            (r.metrics.cross_track_rms, r.metrics.time_to_goal.unwrap())
        };
        let (rms, ttg) = drive(None);
        let (rms_fine, ttg_fine) = drive(Some(0.001));
        assert!(
            (rms / rms_fine - 1.0).abs() < 0.02,
            "{case}: cross-track RMS {rms} against {rms_fine} at 0.001 s"
        );
        assert!(
            (ttg / ttg_fine - 1.0).abs() < 0.02,
            "{case}: time to goal {ttg} against {ttg_fine} at 0.001 s"
        );
    }
}

/// The deepest penetration of a robot driven at `speed` m/s (accelerating
/// at up to 100 m/s^2, tyres of friction `mu`) into a 1 m block at x = 10,
/// heading `theta` rad; `truth` is the `[physics]` truth, `events` adds an
/// event (making the cells voxels).
fn sink(speed: f64, truth: &str, theta: f64, mu: f64, events: bool) -> f64 {
    let extra = "[[obstacles]]\nkind = \"rect\"\nmin = [10.0, 1.0]\nmax = [11.0, 3.0]\n";
    let event = "[[obstacles]]\nkind = \"point\"\nid = \"far\"\nat = [19.0, 3.5]\n[[events]]\nobstacle = \"far\"\naction = \"vanish\"\nat = 100.0\n";
    let w = strip(
        &format!(
            "max_speed = {speed}\nmax_accel = 100.0\nmax_alpha = 500.0\nmax_omega = 10.0\nfriction = {mu}"
        ),
        truth,
        &format!("{extra}{}", if events { event } else { "" }),
    );
    let start = Pose::new(
        9.0 - 8.0 * theta.cos().max(0.3),
        2.05 - 0.8 * theta.sin(),
        theta,
    );
    let mut scene = Scene::new(&w);
    let mut p = Physics::new(&PhysicsSetup {
        world: &w,
        scene: &scene,
        params: &quiet(&w),
        period: 0.1,
        start,
        seed: 1,
    })
    .unwrap();
    for k in 0..(30 + (90.0 / speed) as u32) {
        scene.advance(f64::from(k) * 0.1, p.pose().point());
        let s = (!scene.is_static()).then_some(&scene);
        p.step(Twist::new(speed, 0.0), 0.1, s);
    }
    assert!(p.touched(), "it reached the block");
    p.report().max_penetration
}

#[test]
fn a_fast_robot_sinks_under_5_mm_into_cells_cuboids_and_shapes() {
    // Measured before this bound: 15.6 mm at 2 m/s head-on, 5.0 mm at
    // 5 m/s (the CCD clamp's standoff); now at most 0.7 mm.
    for (truth, events) in [
        ("truth = \"cells\"\ntruth_resolution = 0.1", false),
        ("truth = \"cells\"\ntruth_resolution = 0.1", true),
        ("truth = \"shapes\"", false),
    ] {
        for speed in [0.5, 2.0, 5.0] {
            for theta in [0.0f64, 30.0, 60.0] {
                for mu in [0.8, 10.0] {
                    let d = sink(speed, truth, theta.to_radians(), mu, events);
                    assert!(
                        d < 5e-3,
                        "{truth} (events {events}) at {speed} m/s, {theta} deg, mu {mu}: {d} m"
                    );
                }
            }
        }
    }
}

/// Steps `p` for `seconds` at the command `(v, omega)`.
fn drive(p: &mut Physics, v: f64, omega: f64, seconds: f64) {
    for _ in 0..(seconds * 10.0).round() as u32 {
        p.step(Twist::new(v, omega), 0.1, None);
    }
}

#[test]
fn a_bump_a_press_and_a_slide_are_one_episode_each() {
    let wall =
        "[[obstacles]]\nkind = \"rect\"\nid = \"wall-block\"\nmin = [5.0, 0.0]\nmax = [6.0, 4.0]\n";
    // A bump: into the block at 0.5 m/s, then back off.
    let w = strip("max_speed = 0.5", "", wall);
    let mut p = body(&w, Pose::new(3.5, 2.0, 0.0));
    drive(&mut p, 0.5, 0.0, 5.0);
    drive(&mut p, -0.5, 0.0, 4.0);
    let e = &p.report().episodes;
    assert_eq!(e.len(), 1, "a bump: {e:?}");
    assert_eq!(e[0].with, Touched::Obstacle(0));
    assert!(e[0].impact_speed > 0.3, "{e:?}");
    assert!((e[0].point.x - 5.0).abs() < 1e-3, "{e:?}");
    // A press: 30 s pushing into it (the tyres hold, nothing moves).
    let mut p = body(&w, Pose::new(3.5, 2.0, 0.0));
    drive(&mut p, 0.5, 0.0, 30.0);
    let e = &p.report().episodes;
    assert_eq!(e.len(), 1, "a press: {e:?}");
    assert!(e[0].end > 29.9 && p.report().contact_time > 25.0, "{e:?}");
    // A slide: at 30 degrees into the block with tyres that let go.
    let w = strip("max_speed = 0.5\nfriction = 0.03", "", wall);
    let mut p = body(&w, Pose::new(4.0, 0.5, 30f64.to_radians()));
    drive(&mut p, 0.5, 0.0, 8.0);
    let e = &p.report().episodes;
    assert!(p.pose().y > 1.0, "it slid: {:?}", p.pose());
    assert_eq!(e.len(), 1, "a slide: {e:?}");
    // Two bumps 4 s and 1.5 m apart are two episodes.
    let w = strip("max_speed = 0.5", "", wall);
    let mut p = body(&w, Pose::new(3.5, 2.0, 0.0));
    drive(&mut p, 0.5, 0.0, 5.0);
    drive(&mut p, -0.5, 0.0, 4.0);
    drive(&mut p, 0.5, 0.0, 10.0);
    let e = &p.report().episodes;
    assert_eq!(e.len(), 2, "two bumps: {e:?}");
    // Into the world's east wall: the walls are one obstacle.
    let w = strip("max_speed = 0.5", "", "");
    let mut p = body(&w, Pose::new(18.0, 2.0, 0.0));
    drive(&mut p, 0.5, 0.0, 10.0);
    let e = &p.report().episodes;
    assert_eq!(e.len(), 1, "{e:?}");
    assert_eq!(e[0].with, Touched::Wall);
}

/// A box of `speed` m/s crossing the robot's path at x = 1.55-1.95 (north to
/// south, from y = 3.9), as the robot drives east from (0.5, 2.0), in a run
/// under `policy`.
fn crossing(speed: f64, policy: CollisionPolicy) -> gridnav::study::RunReport {
    let text = format!(
        "name = \"crossing\"\n[bounds]\nx_min = 0.0\nx_max = 4.0\ny_min = 0.0\ny_max = 4.0\n[robot]\nradius = 0.1\n[physics]\ntruth = \"shapes\"\n[[grids]]\nname = \"g\"\nresolution = 0.1\n[[cases]]\nname = \"east\"\nstart = [0.5, 2.0]\ngoal = [3.5, 2.0]\ngrid = \"g\"\n[[obstacles]]\nkind = \"rect\"\nid = \"cart\"\nmin = [1.55, 3.7]\nmax = [1.95, 3.9]\npresent = true\n[[events]]\nobstacle = \"cart\"\naction = \"move\"\nwhen_robot_enters = {{ min = [1.55, 1.5], max = [1.65, 2.5] }}\nwaypoints = [[1.55, 0.1]]\nspeed = {speed}\n"
    );
    let w = World::from_toml_str(&text, "crossing.toml").unwrap();
    let mut q = RunQuery::for_case(&w, "east", None).unwrap();
    q.model = Bodies::Physics;
    q.collision = policy;
    q.physics.noise = PhysicsNoise::NONE;
    q.noise = gridnav::world::Noise::NONE;
    run_query(&w, &q).unwrap()
}

#[test]
fn movers_up_to_the_speed_bound_are_caught_and_faster_ones_refused() {
    for speed in [5.0, 20.0] {
        let r = crossing(speed, CollisionPolicy::Record);
        let c = r.contacts.as_ref().unwrap();
        assert!(
            c.episodes.iter().any(|e| e.with == Touched::Obstacle(0)),
            "a cart at {speed} m/s hit the robot: {:?}",
            c.episodes
        );
        // Stopping on contact ends the drive `collided`, however short the
        // contact (a cart at 20 m/s is 0.02 s past the robot's disk).
        let r = crossing(speed, CollisionPolicy::Stop);
        assert_eq!(r.drive.outcome, DriveOutcome::Collided, "at {speed} m/s");
    }
    let e = World::from_toml_str(
        "name = \"x\"\n[bounds]\nx_min = 0.0\nx_max = 4.0\ny_min = 0.0\ny_max = 4.0\n[[obstacles]]\nkind = \"point\"\nid = \"p\"\nat = [1.0, 1.0]\n[[events]]\nobstacle = \"p\"\naction = \"move\"\nat = 1.0\nwaypoints = [[2.0, 2.0]]\nspeed = 100.0\n",
        "fast.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("fast.toml") && e.contains("speed") && e.contains("at most 20 m/s"),
        "{e}"
    );
}

#[test]
fn a_free_rolling_body_decelerates_at_c_g() {
    for c in [0.01, 0.05] {
        let w = strip(
            &format!("max_speed = 1.0\nrolling_resistance = {c}"),
            "",
            "",
        );
        let mut p = body(&w, Pose::new(1.0, 2.0, 0.0));
        drive(&mut p, 1.0, 0.0, 6.0);
        p.set_coasting(true);
        drive(&mut p, 1.0, 0.0, 0.5);
        let v0 = p.velocity().v;
        drive(&mut p, 1.0, 0.0, 1.0);
        let decel = v0 - p.velocity().v;
        assert!(
            (decel / (c * GRAVITY) - 1.0).abs() < 0.01,
            "c {c}: {decel} m/s^2 against {}",
            c * GRAVITY
        );
    }
}

#[test]
fn an_impact_rebounds_at_the_restitution_times_its_speed() {
    for e in [0.0, 0.5, 0.8] {
        let w = strip(
            "max_speed = 1.0\nrolling_resistance = 0.0",
            &format!("obstacle_restitution = {e}"),
            "[[obstacles]]\nkind = \"rect\"\nmin = [5.0, 0.0]\nmax = [6.0, 4.0]\n",
        );
        let mut p = body(&w, Pose::new(1.0, 2.0, 0.0));
        drive(&mut p, 1.0, 0.0, 3.5);
        p.set_coasting(true);
        let before = p.velocity().v;
        let mut after = before;
        for _ in 0..40 {
            drive(&mut p, 1.0, 0.0, 0.1);
            after = after.min(p.velocity().v);
        }
        assert!(p.touched());
        let ratio = -after / before;
        assert!(
            (ratio - e).abs() < 0.05,
            "restitution {e}: rebound {after} m/s after {before} m/s ({ratio})"
        );
    }
}

/// `world`'s `case` driven on the physics body alone (`localization`, if
/// given), the kinematic noise off and the truth's noise `noise` (`None`:
/// the world's), seed `seed`.
fn physics_run(
    world: &World,
    case: &str,
    localization: Option<gridnav::world::Localization>,
    noise: Option<PhysicsNoise>,
    seed: u64,
) -> gridnav::study::RunReport {
    let w = world.clone();
    let mut q = RunQuery::for_case(&w, case, None).unwrap();
    if let Some(l) = localization {
        q.physics.localization = l;
    }
    q.model = Bodies::Physics;
    q.seed = seed;
    if let Some(n) = noise {
        q.noise = gridnav::world::Noise::NONE;
        q.physics.noise = n;
    }
    run_query(&w, &q).unwrap()
}

/// ds1's `case` on odometry with the truth's noise `noise`, seed `seed`.
fn on_odometry(case: &str, noise: PhysicsNoise, seed: u64) -> gridnav::study::RunReport {
    let odometry = Some(gridnav::world::Localization::Odometry);
    physics_run(&World::ds1(), case, odometry, Some(noise), seed)
}

#[test]
fn odometry_equals_the_truth_without_noise_and_drifts_with_distance_with_it() {
    // Noise off: the encoders read the body's own wheel speeds, so the
    // odometry is the truth within 1 mm (measured: at most 0.76 mm).
    for case in [
        "fine-A", "fine-B", "fine-C", "coarse-A", "coarse-B", "coarse-C",
    ] {
        let r = on_odometry(case, PhysicsNoise::NONE, 1);
        assert_eq!(r.drive.outcome, DriveOutcome::Reached, "{case}");
        assert!(
            r.metrics.localization_error_max < 1e-3,
            "{case}: {}",
            r.metrics.localization_error_max
        );
    }
    // Noise on (the default truth's, with 1 % encoder noise): the
    // controller drives on the estimate while the truth drifts, more over
    // a longer drive (the mean over seeds of coarse-C's 12 m against
    // fine-A's 3 m).
    let noise = PhysicsNoise {
        encoder: 0.01,
        ..PhysicsNoise::DEFAULT
    };
    let mean_error = |case: &str| {
        let mut sum = 0.0;
        for seed in 1..=4 {
            let r = on_odometry(case, noise, seed);
            // A robot that reached stopped where it believed the goal is
            // (the drift may also take it into a wall, or stall it).
            if r.drive.outcome == DriveOutcome::Reached {
                let believed = r.drive.samples.last().unwrap().estimate.point();
                let goal = World::ds1().case(case).unwrap().goal;
                assert!(believed.distance(goal) < 0.05, "{case} seed {seed}");
            }
            sum += r.metrics.localization_error_final;
        }
        sum / 4.0
    };
    let (short, long) = (mean_error("fine-A"), mean_error("coarse-C"));
    assert!(short > 0.01, "fine-A drifts: {short} m");
    assert!(long > short, "coarse-C {long} m against fine-A {short} m");
    // The five-value form still reads and prints as it did; six values
    // add the encoder.
    let five = PhysicsNoise::parse("0.005,0.01,0.005,0.01,0.02", "n").unwrap();
    assert_eq!(five, PhysicsNoise::DEFAULT);
    assert_eq!(five.to_string(), "0.005,0.01,0.005,0.01,0.02");
    let six = PhysicsNoise::parse("0.005,0.01,0.005,0.01,0.02,0.01", "n").unwrap();
    assert_eq!(six, noise);
    assert_eq!(six.to_string(), "0.005,0.01,0.005,0.01,0.02,0.01");
}

#[test]
fn executed_speeds_are_the_bodys_and_the_commands_are_apart() {
    // With the truth's noise, the drawn body turns faster than its
    // commands (unequal wheels, wheel-speed noise): the summary shows both.
    let w = World::ds1();
    let r = physics_run(&w, "fine-A", None, None, 1);
    let m = &r.metrics;
    assert!(m.max_v_cmd <= w.robot.limits.max_speed + 1e-9, "{m:?}");
    assert!(m.max_omega_cmd <= w.robot.limits.max_omega + 1e-9, "{m:?}");
    assert!(m.max_omega > m.max_omega_cmd, "{m:?}");
    let fastest = r
        .drive
        .samples
        .iter()
        .map(|s| s.velocity.omega.abs())
        .fold(0.0, f64::max);
    assert!(
        m.max_omega >= fastest,
        "{m:?}: a sample turned at {fastest}"
    );
}

#[test]
fn the_dropped_obstacle_of_ds1_dynamic_is_one_episode() {
    // The fine-A offline drive bumps into the box dropped on its path and
    // presses against it: one physical event (it was two, 6.84-6.90 s and
    // 7.04-16.9 s, before episodes merged contacts 0.25 s apart).
    let w = World::ds1_dynamic();
    let r = physics_run(&w, "fine-A", None, None, 1);
    let e = &r.contacts.as_ref().unwrap().episodes;
    assert_eq!(e.len(), 1, "{e:?}");
    assert_eq!(
        w.obstacle_name(match e[0].with {
            Touched::Obstacle(i) => i,
            Touched::Wall => panic!("{e:?}"),
        }),
        "drop"
    );
    assert!(e[0].end - e[0].start > 5.0, "{e:?}");
}
