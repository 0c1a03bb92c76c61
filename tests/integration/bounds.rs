//! Work and memory bounded per simulated period and per event, whatever
//! the world (issue 25): plan-while-drive reaches its time limit on a
//! world of 10 000 obstacles, and re-inflating a moving obstacle's
//! surroundings at a fine resolution stays within the memory cap or is
//! refused up front.
//!
//! The invariants (the simulated clock reaches the limit, the decisions a
//! period are bounded, the refusal names the bound) are checked in every
//! build; the wall times and the peak memory of the large cases in
//! release, by `.ci/run` (`--ignored`).

use std::time::{Duration, Instant};

use gridnav::World;
use gridnav::plan::{CostModel, PlannerKind};
use gridnav::sim::{DriveMode, DriveOutcome};
use gridnav::study::{Bodies, PlanQuery, RunQuery, main_job, plan_query, run_query};

use crate::alloc_count::Guard;
use crate::fuzz::dense_world_text;

fn dense() -> World {
    World::from_toml_str(&dense_world_text(), "dense.toml").unwrap()
}

/// Plan-while-drive on the dense world to a time limit: the outcome is
/// `timeout` at the limit, with at most eight decisions a control period.
fn drive_to_limit(world: &World, case: &str, body: Bodies, limit: f64, seed: u64) -> Duration {
    let mut q = RunQuery::for_case(world, case, None).unwrap();
    q.plan.time_limit = Some(limit);
    q.mode = DriveMode::PlanWhileDrive;
    q.model = body;
    q.seed = seed;
    let t0 = Instant::now();
    let r = run_query(world, &q).unwrap();
    let wall = t0.elapsed();
    let period = q.control.period;
    let periods = (limit / period).round() as usize;
    let mut drives = vec![("truth", &r.drive)];
    if let Some(k) = &r.reference {
        drives.push(("reference", &k.drive));
    }
    for (name, d) in drives {
        let last = d.samples.last().map_or(0.0, |s| s.t);
        if d.outcome == DriveOutcome::Timeout {
            assert!(
                last >= limit - period - 1e-9,
                "{case} {body} seed {seed} {name}: timed out at {last} s of {limit} s"
            );
        }
        assert!(
            d.waypoints.len() <= 9 * (periods + 1),
            "{case} {body} seed {seed} {name}: {} legs in {periods} periods",
            d.waypoints.len()
        );
    }
    assert!(
        r.plans <= 9 * (periods + 1),
        "{case} {body} seed {seed}: {} plans in {periods} periods",
        r.plans
    );
    wall
}

/// Seeds 1-4 on both cases, the kinematic model alone to 2 s (seed 2 of
/// case `a` once replanned 800 000 times at t = 0.1 s) and both bodies to
/// 20 s.
#[test]
fn plan_while_drive_reaches_its_time_limit_among_ten_thousand_obstacles() {
    let world = dense();
    for case in ["a", "edge"] {
        for seed in 1..=4 {
            drive_to_limit(&world, case, Bodies::Kinematic, 2.0, seed);
        }
    }
    drive_to_limit(&world, "a", Bodies::Both, 20.0, 2);
}

/// The same in release, against the wall clock: each drive within 10 s
/// (they take a tenth of a second on a 2-core machine).
#[test]
#[ignore = "wall-clock bounds: run in release by .ci/run"]
fn bounded_drives_on_the_dense_world_finish_within_ten_seconds() {
    let world = dense();
    for case in ["a", "edge"] {
        for seed in 1..=4 {
            for (body, limit) in [(Bodies::Kinematic, 2.0), (Bodies::Both, 20.0)] {
                let wall = drive_to_limit(&world, case, body, limit, seed);
                println!("bounded: {case} {body} to {limit} s, seed {seed}: {wall:.2?}");
                assert!(
                    wall < Duration::from_secs(10),
                    "{case} {body} seed {seed}: {wall:?}"
                );
            }
        }
    }
    let t0 = Instant::now();
    let job = main_job(&world, None, &|| {}).unwrap();
    println!(
        "bounded: the main job on the dense world: {:.1?}, {} runs",
        t0.elapsed(),
        job.runs.len()
    );
}

fn fine_c(resolution: f64) -> (World, PlanQuery) {
    let world = World::from_toml_str(
        include_str!("../../worlds/ds1-dynamic.toml"),
        "worlds/ds1-dynamic.toml",
    )
    .unwrap();
    let mut q = PlanQuery::for_case(&world, "fine-C", None, CostModel::Octile).unwrap();
    q.params.resolution = resolution;
    q.params.inflation = 0.3;
    q.set_planner(PlannerKind::DStarLite);
    (world, q)
}

/// At 1 mm the moving post's re-inflation would cost about 1e11 cell
/// visits: refused before anything is allocated, naming the bound.
#[test]
fn re_inflation_beyond_its_work_bound_is_refused_up_front() {
    let (world, q) = fine_c(0.001);
    let e = plan_query(&world, &q).unwrap_err().to_string();
    assert!(
        e.contains("resolution is 0.001 m (inflation 0.3 m)")
            && e.contains("at most 1e10 cell visits")
            && e.contains("coarsen the resolution"),
        "{e}"
    );
}

/// At 2.5 mm (13.4 million cells, a 0.3 m disk of 241 cells across) D*
/// Lite plans fine-C while the post moves, within 2 GiB: the re-inflation
/// redoes tiles, not every changed cell's kernel (it asked for 8 GiB).
#[test]
#[ignore = "13 million cells: run in release by .ci/run"]
fn re_inflation_at_a_fine_resolution_stays_within_two_gib() {
    let (world, q) = fine_c(0.0025);
    let guard = Guard::new(2 << 30);
    let t0 = Instant::now();
    guard.enter();
    let r = plan_query(&world, &q);
    Guard::leave();
    let wall = t0.elapsed();
    assert!(guard.tripped().is_none(), "{:?}", guard.tripped());
    let r = r.unwrap();
    println!(
        "bounded: fine-C at 0.0025 m, inflation 0.3 m, D* Lite: {:?} in {wall:.1?}, peak {:.2} GiB",
        r.outcome,
        guard.peak() as f64 / f64::from(1u32 << 30)
    );
    assert_eq!(r.outcome, gridnav::plan::Outcome::Reached);
}
