//! The main job: every question of the assignment answered on a world at
//! once (the plans, the heuristic comparison, the drives, the model
//! mismatch); `report` writes its tree.

use super::{
    HeuristicComparison, PlanQuery, PlanReport, RunQuery, RunReport, compare_heuristics,
    default_heuristics, plan_query,
};
use crate::error::{Error, Result};
use crate::plan::{CostModel, PlannerKind};
use crate::sim::DriveMode;
use crate::world::{ControllerKind, Noise, PhysicsNoise, World};

/// What the main job computed.
#[derive(Debug, Clone)]
pub struct MainJob {
    /// Offline A* on every case, the course's online A* on every case, then
    /// the cases whose grid is coarser than the finest preset replanned on
    /// the finest (the assignment's question 11).
    pub plans: Vec<PlanReport>,
    /// The heuristic comparison on every case.
    pub heuristics: Vec<HeuristicComparison>,
    /// Every case driven on physics with the kinematic reference, by the
    /// offline planner and by the course's online A*, each in both modes
    /// (plan then drive: question 9; plan while driving: question 10), then
    /// the cases whose grid is coarser than the finest driven on the
    /// finest by the online A* while planning (question 11); default noise,
    /// seed 1.
    pub runs: Vec<RunReport>,
    /// Every case's offline plan driven again with the physics body's noise
    /// off (question 12: what the truth's noise adds to the mismatch).
    pub noise_off: Vec<RunReport>,
    /// Every case's offline plan driven again on the body's wheel odometry
    /// (the truth's noise on): the truth, the odometry and the kinematic
    /// reference side by side.
    pub odometry: Vec<RunReport>,
    /// The headline drives over more seeds: each of [`MainJob::runs`] and
    /// [`MainJob::odometry`] again for each of [`CONTROLLER_SEEDS`] after
    /// the first (that one is the played drive), in that order, query by
    /// query then seed by seed; without their samples.
    pub seeded: Vec<RunReport>,
    /// What resolution buys: every case planned at 1, 0.5, 0.25, 0.1 and
    /// 0.05 m with the inflation held in metres, driven by
    /// [`SWEEP_DRIVES`], seeds [`SWEEP_SEEDS`].
    pub resolution_sweep: ResolutionSweep,
    /// Question 9's table: every case on its own grid planned offline and
    /// driven plan then drive by each of [`CONTROLLERS`], first with the
    /// noise off (seed 1: the seed changes nothing then), then with the
    /// noise on (the reference's and the truth's, the world's) for each of
    /// [`CONTROLLER_SEEDS`] (the course's PI within
    /// [`COURSE_PI_TIME_LIMIT`]); case order, then controller order. Only the
    /// played drives keep their samples (see [`MainJob::played`]).
    pub controllers: Vec<RunReport>,
    /// Question 10's example of a robot landing in a cell it was not sent
    /// to, and the online A* carrying on from there.
    pub off_cell: OffCellExample,
    /// Question 12's changing obstacles: a world with events, every case
    /// of it driven by [`DYNAMIC_PLANNERS`].
    pub dynamic: Option<DynamicStudy>,
    /// The course's lessons that ds1's own cases cannot show, for the
    /// world named `ds1` only (`None` elsewhere).
    pub lessons: Option<Lessons>,
}

/// The trap's drives, in order: the planner and the cost model, each
/// planning while driving `escape`.
pub const TRAP_DRIVES: [(PlannerKind, CostModel); 4] = [
    (PlannerKind::Online, CostModel::Octile),
    (PlannerKind::OnlineRevisit, CostModel::Octile),
    (PlannerKind::DStarLite, CostModel::Octile),
    (PlannerKind::Online, CostModel::Course),
];

/// The case of the trap world the lessons drive.
pub const TRAP_CASE: &str = "escape";

/// What ds1's cases cannot teach, shown on other worlds.
#[derive(Debug, Clone)]
pub struct Lessons {
    /// Question 12: the trap world (`worlds/trap.toml`).
    pub trap_world: World,
    /// Its `escape` case planned while driving by each of
    /// [`TRAP_DRIVES`]: the online A* that never revisits a cell stuck in
    /// the dead end under `octile` (walls impassable), the revisiting
    /// online planner and D* Lite out of it, and the online A* under the
    /// course model, for which a wall is a cell of cost 1000.
    pub trap: Vec<RunReport>,
    /// Question 2: the ds1-heuristics world
    /// (`worlds/ds1-heuristics.toml`).
    pub heuristics_world: World,
    /// Its heuristic comparison under the course model, every case.
    pub heuristics: Vec<HeuristicComparison>,
}

/// The lessons for `world` when it is ds1 (by name).
///
/// # Errors
/// As [`run_query`](super::run_query) and [`compare_heuristics`].
fn lessons(world: &World) -> Result<Option<Lessons>> {
    if world.name != "ds1" {
        return Ok(None);
    }
    let trap_world = World::trap();
    let mut queries = Vec::new();
    for (planner, model) in TRAP_DRIVES {
        let mut q = RunQuery::for_case(&trap_world, TRAP_CASE, None)?;
        q.plan = PlanQuery::for_case(&trap_world, TRAP_CASE, None, model)?;
        q.plan.planner = planner;
        q.mode = DriveMode::PlanWhileDrive;
        queries.push(q);
    }
    let trap = super::sweep::run_all(&trap_world, &queries)?;
    let heuristics_world = World::ds1_heuristics();
    let hq = heuristics_world
        .cases
        .iter()
        .map(|c| PlanQuery::for_case(&heuristics_world, &c.name, None, CostModel::Course))
        .collect::<Result<Vec<_>>>()?;
    let heuristics = compare_heuristics(&heuristics_world, &hq, &default_heuristics())?;
    Ok(Some(Lessons {
        trap_world,
        trap,
        heuristics_world,
        heuristics,
    }))
}

/// Question 9's controllers, in order: gridnav's P and PI, and the
/// course write-up's PI as written.
pub const CONTROLLERS: [ControllerKind; 3] = [
    ControllerKind::P,
    ControllerKind::Pi,
    ControllerKind::CoursePi,
];

/// The time limit of question 9's table's drives by the course's PI, s:
/// 3.5 times the slowest ds1 case's drive (coarse-C, 34 s), so that a
/// robot orbiting a waypoint ends `timeout` rather than driving on to the
/// default limit (it otherwise costs the main job more than all else). P
/// and PI drive to the default limit, as the headline drives do, so that
/// the world's own controller's drives are those drives.
pub const COURSE_PI_TIME_LIMIT: f64 = 120.0;

/// The seeds of question 9's table with the noise on, and of the headline
/// tables of questions 9 to 12.
pub const CONTROLLER_SEEDS: std::ops::RangeInclusive<u64> = 1..=20;

/// The truth's noise of question 10's search: the world's, with the wheel
/// speed noise raised to 5 cm/s and the slip to 5 % a period.
pub const OFF_CELL_NOISE: (f64, f64) = (0.05, 0.05);

/// The seeds question 10's search tries, in order, on each case.
pub const OFF_CELL_SEEDS: std::ops::RangeInclusive<u64> = 1..=20;

/// Question 10's example.
#[derive(Debug, Clone)]
pub struct OffCellExample {
    /// The first run of the search (cases on the finest grid in order,
    /// then seeds [`OFF_CELL_SEEDS`]; the course's online A* planning while
    /// driving, with [`OFF_CELL_NOISE`]) whose robot landed in another
    /// cell than the one decided; `None` when no run of the search did.
    pub run: Option<RunReport>,
    /// How many runs the search drove.
    pub tried: usize,
}

/// The planners and modes of question 12's dynamic runs, in order.
pub const DYNAMIC_PLANNERS: [(PlannerKind, DriveMode); 3] = [
    (PlannerKind::Offline, DriveMode::PlanThenDrive),
    (PlannerKind::Online, DriveMode::PlanWhileDrive),
    (PlannerKind::DStarLite, DriveMode::PlanWhileDrive),
];

/// Question 12's runs in a world whose obstacles change.
#[derive(Debug, Clone)]
pub struct DynamicStudy {
    /// The world (with events).
    pub world: World,
    /// Every case of it on its own grid by each of [`DYNAMIC_PLANNERS`], in
    /// case order then planner order.
    pub runs: Vec<RunReport>,
}

/// The main job's resolution sweep.
#[derive(Debug, Clone)]
pub struct ResolutionSweep {
    /// Its axes as a whole (the planners and modes of [`SWEEP_DRIVES`]): what
    /// varies, for grouping.
    pub spec: super::sweep::SweepSpec,
    /// Its runs, each drive's in turn, numbered in that order.
    pub runs: Vec<super::sweep::SweepRun>,
}

/// The resolutions of the main job's sweep, m.
pub const SWEEP_RESOLUTIONS: [f64; 5] = [1.0, 0.5, 0.25, 0.1, 0.05];

/// The seeds of each point of the main job's sweep.
pub const SWEEP_SEEDS: std::ops::RangeInclusive<u64> = 1..=20;

/// The planners of the main job's sweep and the mode each drives in:
/// offline A* planning then driving, the course's online A* and D* Lite
/// planning while driving.
pub const SWEEP_DRIVES: [(PlannerKind, DriveMode); 3] = [
    (PlannerKind::Offline, DriveMode::PlanThenDrive),
    (PlannerKind::Online, DriveMode::PlanWhileDrive),
    (PlannerKind::DStarLite, DriveMode::PlanWhileDrive),
];

/// How many runs the main job's resolution sweep of `world` drives.
pub fn sweep_runs(world: &World) -> u64 {
    let seeds = SWEEP_SEEDS.end() - SWEEP_SEEDS.start() + 1;
    (world.cases.len() * SWEEP_RESOLUTIONS.len() * SWEEP_DRIVES.len()) as u64 * seeds
}

/// The main job's resolution sweep of `world`'s cases: every case at
/// [`SWEEP_RESOLUTIONS`], the inflation held in metres (the world's
/// largest preset inflation and its shape, for every case and
/// resolution), each of [`SWEEP_DRIVES`], seeds [`SWEEP_SEEDS`]; `done` is
/// called once a run. The runs keep their numbers and waypoints, not their
/// samples.
///
/// # Errors
/// As [`super::sweep::run_sweep`].
fn resolution_sweep(world: &World, done: &(dyn Fn() + Sync)) -> Result<ResolutionSweep> {
    use super::sweep::{Seeds, SweepFile, run_sweep};
    let seeds = Seeds::Range(format!("{}..{}", SWEEP_SEEDS.start(), SWEEP_SEEDS.end()));
    let spec_of = |planners: Vec<String>, modes: Vec<String>| {
        SweepFile {
            resolutions: Some(SWEEP_RESOLUTIONS.to_vec()),
            planners: Some(planners),
            modes: Some(modes),
            seeds: Some(seeds.clone()),
            ..SweepFile::default()
        }
        .resolve(world)
    };
    let names = |v: &mut dyn Iterator<Item = &str>| v.map(String::from).collect::<Vec<_>>();
    // The whole study's axes, for grouping; each drive's own sweep.
    let spec = spec_of(
        names(&mut SWEEP_DRIVES.iter().map(|(p, _)| p.as_str())),
        names(&mut DriveMode::ALL.iter().map(|m| m.as_str())),
    )?;
    let mut runs = Vec::new();
    for (planner, mode) in SWEEP_DRIVES {
        let part = spec_of(vec![planner.as_str().into()], vec![mode.as_str().into()])?;
        let offset = runs.len() as u64;
        run_sweep(
            world,
            &part,
            0..part.len(),
            jobs(),
            |mut r| {
                r.report.drive.samples = Vec::new();
                if let Some(rd) = r.report.reference.as_mut() {
                    rd.drive.samples = Vec::new();
                }
                done();
                r
            },
            |mut r| {
                r.point.index += offset;
                runs.push(r);
                Ok(())
            },
        )?;
    }
    Ok(ResolutionSweep { spec, runs })
}

impl MainJob {
    /// Whether a run of the seeded tables is one the page plays and whose
    /// files are written: the first seed, or the noise off.
    pub fn played(r: &RunReport) -> bool {
        r.query.seed == *CONTROLLER_SEEDS.start()
            || (r.query.noise == Noise::NONE && r.query.physics.noise == PhysicsNoise::NONE)
    }

    /// Question 12's runs: each case's offline plan driven with the truth's
    /// noise on (from [`MainJob::runs`]), then off ([`MainJob::noise_off`]),
    /// then on odometry ([`MainJob::odometry`]).
    pub fn mismatch_runs<'a>(&'a self, world: &'a World) -> impl Iterator<Item = &'a RunReport> {
        self.runs
            .iter()
            .filter(move |r| {
                r.query.plan.planner == PlannerKind::Offline
                    && r.query.mode == DriveMode::PlanThenDrive
                    && world
                        .case(&r.query.plan.case)
                        .is_ok_and(|c| c.grid == r.query.plan.grid)
            })
            .chain(&self.noise_off)
            .chain(&self.odometry)
    }
}

/// The main job: offline A* under `course` on every case of the world (the
/// expanded cells recorded), the course's online A* on every case, every
/// case again on the finest grid preset when its own is coarser, the
/// heuristic comparison, the drives of [`MainJob::runs`], question 9's
/// controller table, question 10's off-cell example and question 12's
/// changing obstacles in `dynamic` (a world with events; `None` runs them
/// in `world` when it has events, else skips them), and the resolution
/// sweep, calling `progress` once for each of its [`sweep_runs`] runs.
///
/// # Errors
/// As [`plan_query`]; `dynamic` without events.
pub fn main_job(
    world: &World,
    dynamic: Option<&World>,
    progress: &(dyn Fn() + Sync),
) -> Result<MainJob> {
    check_worlds(world, dynamic)?;
    let (plans, heuristics, extra) = main_plans(world)?;
    let mut drives = case_drives(world, &extra)?;
    // Every drive of the world at once, on every core; the reports come
    // back in the queries' order.
    let n_runs = drives.len();
    for case in &world.cases {
        let mut q = RunQuery::for_case(world, &case.name, None)?;
        q.physics.noise = crate::world::PhysicsNoise::NONE;
        drives.push(q);
    }
    let n_noise_off = world.cases.len();
    for case in &world.cases {
        let mut q = RunQuery::for_case(world, &case.name, None)?;
        q.physics.localization = crate::world::Localization::Odometry;
        drives.push(q);
    }
    let n_odometry = world.cases.len();
    let seeded = more_seeds(
        drives[..n_runs]
            .iter()
            .chain(&drives[n_runs + n_noise_off..]),
    );
    let n_seeded = seeded.len();
    drives.extend(seeded);
    drives.extend(controller_queries(world)?);
    let mut reports = drive_all(world, &drives)?;
    let controllers = reports.split_off(n_runs + n_noise_off + n_odometry + n_seeded);
    let seeded = reports.split_off(n_runs + n_noise_off + n_odometry);
    let odometry = reports.split_off(n_runs + n_noise_off);
    let noise_off = reports.split_off(n_runs);
    let runs = reports;
    let resolution_sweep = resolution_sweep(world, progress)?;
    Ok(MainJob {
        plans,
        heuristics,
        runs,
        noise_off,
        odometry,
        seeded,
        resolution_sweep,
        controllers,
        off_cell: off_cell_example(world)?,
        dynamic: dynamic_study(world, dynamic)?,
        lessons: lessons(world)?,
    })
}

/// The main job's plans: every case offline (its expanded cells
/// recorded) and by the course's online A*, then each case coarser than
/// the finest grid again on it; the heuristics compared on the cases; and
/// those re-plans on the finest grid.
fn main_plans(
    world: &World,
) -> Result<(Vec<PlanReport>, Vec<HeuristicComparison>, Vec<PlanQuery>)> {
    let model = CostModel::Course;
    let mut queries = Vec::new();
    for case in &world.cases {
        let mut q = PlanQuery::for_case(world, &case.name, None, model)?;
        q.record_expanded = true;
        queries.push(q);
    }
    // The course's online A* on every case (questions 5 and 7).
    let online: Vec<PlanQuery> = queries
        .iter()
        .map(|q| PlanQuery {
            planner: PlannerKind::Online,
            ..q.clone()
        })
        .collect();
    let finest = world
        .grids
        .iter()
        .min_by(|a, b| a.params.resolution.total_cmp(&b.params.resolution));
    let mut extra = Vec::new();
    if let Some(finest) = finest {
        for q in &queries {
            if q.params.resolution > finest.params.resolution {
                let mut on_fine = PlanQuery::for_case(world, &q.case, Some(&finest.name), model)?;
                on_fine.record_expanded = true;
                extra.push(on_fine);
            }
        }
    }
    let heuristics = compare_heuristics(world, &queries, &default_heuristics())?;
    queries.extend(online);
    queries.extend(extra.iter().cloned());
    let plans = queries
        .iter()
        .map(|q| plan_query(world, q))
        .collect::<Result<Vec<_>>>()?;
    Ok((plans, heuristics, extra))
}

/// The main job's drives of the cases: each case by the offline and the
/// online planner in both modes, then the online A* planning while
/// driving each of `on_finest`, the cases re-planned on the finest grid.
fn case_drives(world: &World, on_finest: &[PlanQuery]) -> Result<Vec<RunQuery>> {
    let mut drives = Vec::new();
    for case in &world.cases {
        for planner in [PlannerKind::Offline, PlannerKind::Online] {
            for mode in DriveMode::ALL {
                let mut q = RunQuery::for_case(world, &case.name, None)?;
                q.plan.planner = planner;
                q.mode = mode;
                drives.push(q);
            }
        }
    }
    for p in on_finest {
        let mut q = RunQuery::for_case(world, &p.case, Some(&p.grid))?;
        q.mode = DriveMode::PlanWhileDrive;
        q.plan.planner = PlannerKind::Online;
        drives.push(q);
    }
    Ok(drives)
}

/// The main job's worlds: cases to drive, and events in `dynamic`.
fn check_worlds(world: &World, dynamic: Option<&World>) -> Result<()> {
    if world.cases.is_empty() {
        return Err(Error::argument(
            format!("{}: cases", world.source),
            "none",
            "at least one [[cases]] table: the main job plans and drives every case",
        ));
    }
    if let Some(d) = dynamic.filter(|d| d.events.is_empty()) {
        return Err(Error::argument(
            format!("{}: events", d.source),
            "none",
            "a world with [[events]]: question 12 drives it to see obstacles change",
        ));
    }
    Ok(())
}

/// The cases on the world's finest grid preset (every case when none is).
fn finest_cases(world: &World) -> Vec<&str> {
    let finest = world.finest_resolution();
    let on_finest: Vec<&str> = world
        .cases
        .iter()
        .filter(|c| {
            world
                .grid(&c.grid)
                .is_ok_and(|g| Some(g.params.resolution) == finest)
        })
        .map(|c| c.name.as_str())
        .collect();
    if on_finest.is_empty() {
        world.cases.iter().map(|c| c.name.as_str()).collect()
    } else {
        on_finest
    }
}

/// The threads of the main job's runs: every core.
fn jobs() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
}

/// Question 9's table's queries: [`MainJob::controllers`].
fn controller_queries(world: &World) -> Result<Vec<RunQuery>> {
    let mut runs = Vec::new();
    for case in &world.cases {
        for kind in CONTROLLERS {
            let mut q = RunQuery::for_case(world, &case.name, None)?;
            q.control.kind = kind;
            if kind == ControllerKind::CoursePi {
                q.plan.time_limit = Some(COURSE_PI_TIME_LIMIT);
            }
            let mut quiet = q.clone();
            quiet.noise = Noise::NONE;
            quiet.physics.noise = PhysicsNoise::NONE;
            runs.push(quiet);
            for seed in CONTROLLER_SEEDS {
                runs.push(RunQuery { seed, ..q.clone() });
            }
        }
    }
    Ok(runs)
}

/// Each of `queries` again for each of [`CONTROLLER_SEEDS`] after the
/// first, query by query.
fn more_seeds<'a>(queries: impl Iterator<Item = &'a RunQuery>) -> Vec<RunQuery> {
    queries
        .flat_map(|q| {
            CONTROLLER_SEEDS
                .skip(1)
                .map(move |seed| RunQuery { seed, ..q.clone() })
        })
        .collect()
}

/// Every drive of `queries` on every core, in the queries' order; the
/// seeded tables' drives drop the samples the page does not play on the
/// worker, so that memory holds the played drives' alone, and a query
/// asked twice (Table 1's drives by the world's own controller are the
/// headline drives over seeds) is driven once.
fn drive_all(world: &World, queries: &[RunQuery]) -> Result<Vec<RunReport>> {
    let (unique, of) = dedupe(queries);
    let unique = super::sweep::par_map(&unique, |q| {
        let mut r = super::run_query(world, q)?;
        drop_unplayed_samples(&mut r);
        Ok(r)
    })
    .into_iter()
    .collect::<Result<Vec<_>>>()?;
    Ok(of.iter().map(|&i| unique[i].clone()).collect())
}

/// The distinct queries of `queries` in first-seen order, and for each
/// query the index of its copy there.
fn dedupe(queries: &[RunQuery]) -> (Vec<RunQuery>, Vec<usize>) {
    let mut unique: Vec<RunQuery> = Vec::new();
    let mut of = Vec::with_capacity(queries.len());
    for q in queries {
        // Most repeats share the seed: compare that first.
        let at = unique.iter().position(|u| u.seed == q.seed && u == q);
        of.push(at.unwrap_or_else(|| {
            unique.push(q.clone());
            unique.len() - 1
        }));
    }
    (unique, of)
}

/// Drops a run's samples unless the page plays it ([`MainJob::played`]).
fn drop_unplayed_samples(r: &mut RunReport) {
    if !MainJob::played(r) {
        r.drive.samples = Vec::new();
        if let Some(rd) = r.reference.as_mut() {
            rd.drive.samples = Vec::new();
        }
    }
}

/// Question 10's search: [`OffCellExample`].
fn off_cell_example(world: &World) -> Result<OffCellExample> {
    let mut queries = Vec::new();
    for case in finest_cases(world) {
        for seed in OFF_CELL_SEEDS {
            let mut q = RunQuery::for_case(world, case, None)?;
            q.plan.planner = PlannerKind::Online;
            q.mode = DriveMode::PlanWhileDrive;
            q.seed = seed;
            (q.physics.noise.wheel_speed, q.physics.noise.slip) = OFF_CELL_NOISE;
            queries.push(q);
        }
    }
    // In batches of a run a thread, in order: the first landing found is
    // the same whatever the number of threads.
    let mut tried = 0;
    for batch in queries.chunks(jobs()) {
        for r in super::sweep::run_all(world, batch)? {
            tried += 1;
            if r.drive.off_cell > 0 {
                return Ok(OffCellExample {
                    run: Some(r),
                    tried,
                });
            }
        }
    }
    Ok(OffCellExample { run: None, tried })
}

/// Question 12's changing obstacles: [`MainJob::dynamic`].
fn dynamic_study(world: &World, dynamic: Option<&World>) -> Result<Option<DynamicStudy>> {
    let dynamic = match dynamic {
        Some(d) => d,
        None if world.events.is_empty() => return Ok(None),
        None => world,
    };
    let mut queries = Vec::new();
    for case in &dynamic.cases {
        for (planner, mode) in DYNAMIC_PLANNERS {
            let mut q = RunQuery::for_case(dynamic, &case.name, None)?;
            q.plan.planner = planner;
            q.mode = mode;
            queries.push(q);
        }
    }
    Ok(Some(DynamicStudy {
        world: dynamic.clone(),
        runs: super::sweep::run_all(dynamic, &queries)?,
    }))
}
