//! One run: a case planned and driven by the controller on the physics body,
//! the kinematic reference, or both side by side.

use std::time::{Duration, Instant};

use super::{PlanQuery, PlanReport, endpoint, in_case, offline_planner, plan_on, sensor_range_of};
use crate::error::{Error, Result};
use crate::geometry::{Point2, Pose};
use crate::grid::{Cell, OccupancyGrid, Truth};
use crate::metrics::{Divergence, DriveMetrics, divergence, drive_metrics};
use crate::named::named_enum;
use crate::plan::{OfflinePlanner, Pilot, Strategy};
use crate::sim::{
    Body, ContactReport, Drive, DriveConfig, DriveMode, DriveOutcome, Kinematic, MAX_ROUTE_CELLS,
    Physics, PhysicsSetup, Sensing, Trip, Waypoints, drive_route, plan_then_drive,
    plan_while_drive,
};
use crate::world::{ControlParams, GridParams, Noise, PhysicsParams};
use crate::world::{Scene, World};

/// A run's time limit when none is given, s.
pub const DEFAULT_RUN_TIME_LIMIT: f64 = 600.0;

/// The `planner` a run of a given route names in its rows and text:
/// nothing was planned.
pub const ROUTE_PLANNER: &str = "route";

/// The most integration steps per period of the kinematic model.
pub const MAX_SUBSTEPS: u32 = 1000;

/// The most control periods a run may last (each is a trajectory row).
pub const MAX_PERIODS: f64 = 1e6;

/// The most physics steps a run may take.
pub const MAX_PHYSICS_STEPS: f64 = 1e7;

named_enum! {
    /// Which bodies a run drives.
    pub enum Bodies ("model") {
        /// The rapier2d body only.
        Physics = "physics",
        /// The noisy kinematic unicycle only.
        Kinematic = "kinematic",
        /// Both, as two closed loops from the same start with the same
        /// planner, controller and seed; the physics body is the truth.
        Both = "both",
    }
}

named_enum! {
    /// What a run does when the physics body touches an obstacle.
    pub enum CollisionPolicy ("collision policy") {
        /// Count it and keep driving.
        Record = "record",
        /// End the run with the outcome `collided`.
        Stop = "stop",
    }
}

/// A case to plan and drive.
#[derive(Debug, Clone, PartialEq)]
pub struct RunQuery {
    /// The planning half: case, grid, planner, cost model, sensor range,
    /// loop guard and time limit (`None`: [`DEFAULT_RUN_TIME_LIMIT`]).
    pub plan: PlanQuery,
    /// Plan then drive, or plan while driving.
    pub mode: DriveMode,
    /// Controller parameters.
    pub control: ControlParams,
    /// Noise of the kinematic model.
    pub noise: Noise,
    /// Seed of every random draw of the run.
    pub seed: u64,
    /// Integration steps per control period of the kinematic model (≥ 1).
    pub substeps: u32,
    /// Which bodies.
    pub model: Bodies,
    /// The physics world's step and truth resolution.
    pub physics: PhysicsParams,
    /// What a collision does.
    pub collision: CollisionPolicy,
    /// How plan-while-drive's sensing planners sense (the kinematic
    /// reference always senses from the grid).
    pub sensing: Sensing,
    /// A route to drive as given instead of a plan (`None`: plan one). Its
    /// first waypoint is the start and its last the goal (they replace the
    /// planning half's); nothing is planned: the planning half gives only
    /// the grid (the route's cells and clearance), the cost model (their
    /// cost) and the time limit, and its planner must be the default
    /// offline one, the mode plan-then-drive.
    pub route: Option<Waypoints>,
}

impl RunQuery {
    /// The run of `case` on its own grid (or `grid`): offline plan then
    /// drive, on physics with the kinematic reference, with the world's
    /// controller and noise and seed 1.
    ///
    /// # Errors
    /// As [`PlanQuery::for_case`].
    pub fn for_case(world: &World, case: &str, grid: Option<&str>) -> Result<Self> {
        let plan = PlanQuery::for_case(world, case, grid, crate::plan::CostModel::Course)?;
        Ok(RunQuery::of_plan(world, plan))
    }

    /// The run from `start` to `goal` (case `custom`) on the grid `grid`
    /// (a preset's name, or `custom`) of `params`, otherwise as
    /// [`RunQuery::for_case`].
    pub fn between(
        world: &World,
        (start, goal): (Point2, Point2),
        (grid, params): (&str, GridParams),
    ) -> Self {
        let plan = PlanQuery::between(start, goal, grid, params, crate::plan::CostModel::Course);
        RunQuery::of_plan(world, plan)
    }

    /// The run of `route` as given (case `custom`) on the grid `grid` (a
    /// preset's name, or `custom`) of `params`, which its clearance and
    /// cells are measured on, otherwise as [`RunQuery::for_case`].
    ///
    /// ```
    /// use gridnav::sim::Waypoints;
    /// use gridnav::study::{RunQuery, run_query};
    /// use gridnav::{Point2, World};
    /// let world = World::ds1();
    /// let points = vec![Point2::new(2.4, -5.5), Point2::new(2.4, -4.5)];
    /// let route = Waypoints::new(points, &world.bounds).unwrap();
    /// let fine = world.grid("fine").unwrap().params;
    /// let r = run_query(&world, &RunQuery::along(&world, route, ("fine", fine))).unwrap();
    /// assert_eq!(r.success(), Some(true));
    /// assert_eq!(r.contacts.unwrap().episodes.len(), 0);
    /// ```
    pub fn along(world: &World, route: Waypoints, (grid, params): (&str, GridParams)) -> Self {
        let (start, goal) = (route.start(), route.goal());
        let plan = PlanQuery::between(start, goal, grid, params, crate::plan::CostModel::Course);
        RunQuery {
            route: Some(route),
            ..RunQuery::of_plan(world, plan)
        }
    }

    /// The run of `plan`: offline then drive, on physics with the
    /// kinematic reference, with the world's controller, noise and
    /// physics, seed 1.
    fn of_plan(world: &World, plan: PlanQuery) -> Self {
        RunQuery {
            plan,
            mode: DriveMode::PlanThenDrive,
            control: world.control,
            noise: world.noise,
            seed: 1,
            substeps: 1,
            model: Bodies::Both,
            physics: world.physics,
            collision: CollisionPolicy::Record,
            sensing: Sensing::Grid,
            route: None,
        }
    }

    /// A label for folder names: the plan's label (`+route` for a given
    /// route) and the mode.
    pub fn label(&self, world: &World) -> String {
        let route = if self.route.is_some() { "+route" } else { "" };
        format!("{}{route}~{}", self.plan.label(world), self.mode.as_str())
    }

    /// The planner's name as rows and text show it: [`ROUTE_PLANNER`] for
    /// a given route.
    pub fn planner_name(&self) -> &'static str {
        if self.route.is_some() {
            ROUTE_PLANNER
        } else {
            self.plan.planner.as_str()
        }
    }
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// The query.
    pub query: RunQuery,
    /// The planning grid at the start.
    pub grid: OccupancyGrid,
    /// Start cell.
    pub start: Cell,
    /// Goal cell.
    pub goal: Cell,
    /// The plan (plan-then-drive only; none for a given route).
    pub plan: Option<PlanReport>,
    /// The drive of the truth: the physics body, or the kinematic model
    /// when it runs alone.
    pub drive: Drive,
    /// Its numbers.
    pub metrics: DriveMetrics,
    /// The kinematic reference's drive beside the physics (model `both`).
    pub reference: Option<ReferenceDrive>,
    /// The physics body's contacts and clearance (models with physics).
    pub contacts: Option<ContactReport>,
    /// Physics body against reference (model `both`).
    pub divergence: Option<Divergence>,
    /// Model mismatch (models with physics): the truth's own commands
    /// replayed open loop on the noise-free kinematic unicycle.
    pub mismatch: Option<Mismatch>,
    /// Plans made: 1 for an offline plan, the replans of a replanning
    /// planner, the searches of plan-while-drive's offline pilot, 0 for the
    /// online A* (it never plans ahead) and a given route (nothing was
    /// planned). Of the truth's drive.
    pub plans: usize,
    /// Planning effort: cells expanded, or neighbours evaluated by online
    /// A*; 0 for a given route.
    pub effort: u64,
    /// Cells the planner looked at ([`crate::plan::SearchStats::scanned`]):
    /// the cells jump point search's jumps scanned; `effort` for the
    /// planners that go cell by cell.
    pub scanned: u64,
    /// Bytes of the planner's search buffers, from their sizes (offline A*
    /// planning then driving, and every pilot planning while driving).
    pub search_bytes: Option<u64>,
    /// Wall time of the whole run.
    pub elapsed: Duration,
}

/// The kinematic reference's drive and its numbers.
#[derive(Debug, Clone)]
pub struct ReferenceDrive {
    /// The drive.
    pub drive: Drive,
    /// Its numbers.
    pub metrics: DriveMetrics,
}

/// How far the physics body went from where the textbook model, given the
/// same commands at the same times, says it would be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mismatch {
    /// Distance at the last sample, m.
    pub final_distance: f64,
    /// Largest distance over the samples, m.
    pub max_distance: f64,
    /// Heading difference at the last sample, rad (truth less model).
    pub final_heading: f64,
}

/// Replays `drive`'s commands on the noise-free unicycle from its first
/// pose and measures the gap.
pub fn model_mismatch(drive: &Drive, period: f64) -> Option<Mismatch> {
    let first = drive.samples.first()?;
    let mut model = Kinematic::new(first.pose, Noise::NONE, 0, 1);
    let mut m = Mismatch {
        final_distance: 0.0,
        max_distance: 0.0,
        final_heading: 0.0,
    };
    for s in &drive.samples {
        let p = model.pose();
        let d = p.point().distance(s.pose.point());
        m.max_distance = m.max_distance.max(d);
        m.final_distance = d;
        m.final_heading = crate::geometry::wrap_angle(s.pose.theta - p.theta);
        model.step(s.command, period, None);
    }
    Some(m)
}

impl RunReport {
    /// Reached the goal without a collision of the physics body; `None`
    /// when no physics body ran (the kinematic model alone cannot tell a
    /// collision).
    pub fn success(&self) -> Option<bool> {
        let contacts = self.contacts.as_ref()?;
        Some(self.drive.outcome == DriveOutcome::Reached && contacts.episodes.is_empty())
    }
}

/// What one body's closed loop produced.
struct ClosedLoop {
    drive: Drive,
    plans: usize,
    effort: u64,
    scanned: u64,
    search_bytes: Option<u64>,
}

/// Plans and drives `query`.
///
/// # Errors
/// Bad parameters (controller, noise, sensor range, substeps, physics dt,
/// truth resolution, a start pose in a collider) as [`Error::Argument`]; as
/// [`super::plan_query`] for the endpoints and the grid.
pub fn run_query(world: &World, query: &RunQuery) -> Result<RunReport> {
    let t0 = Instant::now();
    let routed;
    let query = match &query.route {
        Some(route) => {
            routed = checked_route(world, query, route)?;
            &routed
        }
        None => query,
    };
    let time_limit = checked_run(world, query)?;
    let q = &query.plan;
    let grid = OccupancyGrid::from_world(world, &q.params)?;
    let (start, goal) = endpoints(world, &grid, query)?;
    let config = drive_config(world, query, &grid, time_limit);
    let pose = Pose::new(q.start.x, q.start.y, world.robot.start_heading);
    let (plan, search_bytes) = plan_first(world, &grid, query)?;
    let setup = Setup {
        world,
        query,
        grid: &grid,
        start,
        goal,
        plan: plan.as_ref(),
        config: &config,
        search_bytes,
    };
    let physics = physics_body(world, query, pose)?;
    let Driven {
        truth,
        reference,
        contacts,
        executed,
    } = drive_bodies(&setup, physics, pose)?;
    let period = query.control.period;
    let metrics = truth_metrics(&truth.drive, q.goal, period, executed);
    let reference = reference.map(|r| reference_drive(r, q.goal, period));
    // No divergence from a truth that never moved.
    let divergence = (reference.as_ref())
        .filter(|_| !truth.drive.samples.is_empty())
        .map(|r| divergence(&truth.drive, &metrics, &r.drive, &r.metrics));
    let mismatch = contacts
        .as_ref()
        .and_then(|_| model_mismatch(&truth.drive, period));
    Ok(RunReport {
        query: query.clone(),
        grid,
        start,
        goal,
        plan,
        drive: truth.drive,
        metrics,
        reference,
        contacts,
        divergence,
        mismatch,
        plans: truth.plans,
        effort: truth.effort,
        scanned: truth.scanned,
        search_bytes: truth.search_bytes,
        elapsed: t0.elapsed(),
    })
}

/// The start and goal cells of `query` on `grid`: a plan's endpoints
/// (refused where the cost model cannot start or end), or a given route's
/// first and last waypoints wherever they lie.
fn endpoints(world: &World, grid: &OccupancyGrid, query: &RunQuery) -> Result<(Cell, Cell)> {
    let q = &query.plan;
    let cell = |what: &str, p: Point2| match query.route {
        Some(_) => grid
            .nearest_cell(p)
            .ok_or_else(|| Error::argument(what, p, "a point on the grid")),
        None => endpoint(world, grid, q.model, what, p).map_err(|e| in_case(world, &q.case, e)),
    };
    Ok((cell("start", q.start)?, cell("goal", q.goal)?))
}

/// The query of a given `route` with the route's ends as its start and
/// goal, once the route is checked against the world's bounds and the
/// query asks for nothing a given route cannot do (a planner other than
/// the default, plan-while-drive, a planner's loop guard or sensor).
fn checked_route(world: &World, query: &RunQuery, route: &Waypoints) -> Result<RunQuery> {
    if let Some(p) = Waypoints::check(route.points(), &world.bounds) {
        return Err(p.into_error());
    }
    let q = &query.plan;
    let refuse = |what: &str, value: String| {
        Err(Error::argument(
            what,
            value,
            "none with a given route: it replaces the planner (plan then drive, nothing planned)",
        ))
    };
    if q.planner != crate::plan::PlannerKind::Offline {
        return refuse("planner", q.planner.to_string());
    }
    if query.mode != DriveMode::PlanThenDrive {
        return refuse("mode", query.mode.to_string());
    }
    if let Some(n) = q.max_steps {
        return refuse("max steps", n.to_string());
    }
    if let Some(r) = q.sensor_range {
        return refuse("sensor range", format!("{r} m"));
    }
    let mut routed = query.clone();
    routed.plan.start = route.start();
    routed.plan.goal = route.goal();
    Ok(routed)
}

/// Refuses a route through more than [`MAX_ROUTE_CELLS`] cells of `grid`
/// (the drive keeps them), before any is made.
fn check_route_cells(grid: &OccupancyGrid, route: &Waypoints) -> Result<()> {
    let cells = grid.route_cells_bound(route.points());
    if cells <= MAX_ROUTE_CELLS {
        return Ok(());
    }
    Err(Error::argument(
        "waypoints",
        format!(
            "a route through up to {} cells of {} m",
            crate::error::count(cells),
            crate::error::shown(grid.resolution())
        ),
        format!(
            "a route through at most {} cells of the planning grid (fewer or shorter segments, or a coarser grid)",
            crate::error::count(MAX_ROUTE_CELLS)
        ),
    ))
}

/// The kinematic reference's closed loop `r` as a drive with its metrics
/// toward `goal`, over control periods of `period` s.
fn reference_drive(r: ClosedLoop, goal: crate::geometry::Point2, period: f64) -> ReferenceDrive {
    let metrics = drive_metrics(&r.drive, goal, period);
    ReferenceDrive {
        drive: r.drive,
        metrics,
    }
}

/// The drive's configuration for `query` on `grid`, with the run's
/// `time_limit`, s.
fn drive_config(
    world: &World,
    query: &RunQuery,
    grid: &OccupancyGrid,
    time_limit: f64,
) -> DriveConfig {
    let q = &query.plan;
    DriveConfig {
        control: query.control,
        limits: world.robot.limits,
        time_limit,
        max_legs: q
            .max_steps
            .unwrap_or(crate::plan::default_max_steps(grid.len())),
        stop_on_collision: query.collision == CollisionPolicy::Stop,
        sensing: query.sensing,
        grid: q.params,
        radius: world.robot.radius,
    }
}

/// The plan made before driving (plan then drive only) and the offline
/// planner's search buffers, bytes (the walks of the other planners run
/// their own searches).
fn plan_first(
    world: &World,
    grid: &OccupancyGrid,
    query: &RunQuery,
) -> Result<(Option<PlanReport>, Option<u64>)> {
    let q = &query.plan;
    if let Some(route) = &query.route {
        check_route_cells(grid, route)?;
        return Ok((None, None));
    }
    match query.mode {
        DriveMode::PlanThenDrive => {
            let mut planner = offline_planner(grid, q)?;
            let plan = plan_on(world, grid, &mut planner, q)?;
            let bytes = q
                .planner
                .plans_offline()
                .then(|| planner.buffer_bytes() as u64);
            Ok((Some(plan), bytes))
        }
        DriveMode::PlanWhileDrive => Ok((None, None)),
    }
}

/// The rapier2d body at `pose` when `query` drives it (physics or both).
fn physics_body(world: &World, query: &RunQuery, pose: Pose) -> Result<Option<Physics>> {
    match query.model {
        Bodies::Physics | Bodies::Both => Ok(Some(
            Physics::new(&PhysicsSetup {
                world,
                scene: &Scene::new(world),
                params: &query.physics,
                period: query.control.period,
                start: pose,
                seed: query.seed,
            })
            .map_err(|e| match query.route {
                Some(_) => at_route_start(e),
                None => in_case(world, &query.plan.case, e),
            })?,
        )),
        Bodies::Kinematic => Ok(None),
    }
}

/// `e`, a refusal of the start pose, as the refusal of a given route's
/// first waypoint (a route may run through obstacles; it cannot start in
/// one).
fn at_route_start(e: Error) -> Error {
    super::plan::reworded(e, |name, expected| {
        (
            format!("waypoints[0] ({name})"),
            format!(
                "{expected}; a route may run through obstacles, but the robot starts clear of them"
            ),
        )
    })
}

/// What the bodies of a run drove.
struct Driven {
    /// The truth's closed loop: the physics body's when there is one.
    truth: ClosedLoop,
    /// The kinematic reference's beside the physics body (both bodies).
    reference: Option<ClosedLoop>,
    /// The physics body's contacts.
    contacts: Option<ContactReport>,
    /// The accelerations and speeds the truth measured itself, when it does.
    executed: (Executed, Executed),
}

/// Drives `setup` on `physics` (and on the kinematic reference from `pose`
/// beside it when the run has both), or on the kinematic body alone.
fn drive_bodies(setup: &Setup, physics: Option<Physics>, pose: Pose) -> Result<Driven> {
    let query = setup.query;
    let run = |body: &mut dyn Body| drive_on(setup, body);
    let kinematic =
        |query: &RunQuery| Kinematic::new(pose, query.noise, query.seed, query.substeps);
    Ok(if let Some(mut p) = physics {
        let truth = run(&mut p)?;
        let both = query.model == Bodies::Both;
        let reference = both.then(|| run(&mut kinematic(query))).transpose()?;
        Driven {
            truth,
            reference,
            contacts: Some(p.report().clone()),
            executed: (p.executed_accelerations(), p.executed_speeds()),
        }
    } else {
        let mut k = kinematic(query);
        Driven {
            truth: run(&mut k)?,
            reference: None,
            contacts: None,
            executed: (k.executed_accelerations(), k.executed_speeds()),
        }
    })
}

/// A pair of maxima a body measured itself (`None`: it does not).
type Executed = Option<(f64, f64)>;

/// The metrics of the truth's `drive`, with the accelerations and speeds
/// the body measured itself (`executed`, [`Body::executed_accelerations`]
/// and [`Body::executed_speeds`]) in place of those of its samples.
fn truth_metrics(
    drive: &crate::sim::Drive,
    goal: crate::geometry::Point2,
    period: f64,
    executed: (Executed, Executed),
) -> DriveMetrics {
    let mut metrics = drive_metrics(drive, goal, period);
    if let Some((dv, domega)) = executed.0 {
        metrics.max_dv_dt = dv;
        metrics.max_domega_dt = domega;
    }
    if let Some((v, omega)) = executed.1 {
        metrics.max_v = v;
        metrics.max_omega = omega;
    }
    metrics
}

/// Checks everything a run is given before it allocates or drives: the
/// query's parameters, the grid's memory, the controller, the noise, the
/// limits, the tolerances against the world, the substeps and the physics
/// step, and the periods and physics steps its time limit makes; returns
/// the time limit, s.
fn checked_run(world: &World, query: &RunQuery) -> Result<f64> {
    query.plan.validate()?;
    super::plan::check_memory(world, &query.plan)?;
    query.control.validate()?;
    super::plan::check_events(world, &query.plan, query.control.period)?;
    query.noise.validate()?;
    world.robot.limits.validate()?;
    query
        .control
        .check_tolerances(world.bounds.width().min(world.bounds.height()))?;
    if !(1..=MAX_SUBSTEPS).contains(&query.substeps) {
        return Err(Error::argument(
            "substeps",
            query.substeps,
            format!("an integer from 1 to {MAX_SUBSTEPS}"),
        ));
    }
    let time_limit = query.plan.time_limit.unwrap_or(DEFAULT_RUN_TIME_LIMIT);
    if !(time_limit.is_finite() && time_limit > 0.0) {
        return Err(Error::argument("time limit", time_limit, "a time > 0 s"));
    }
    // Every period is a trajectory row, every physics step work: both are
    // bounded before the drive starts.
    let period = query.control.period;
    let periods = time_limit / period;
    if periods > MAX_PERIODS {
        return Err(Error::argument(
            "time limit",
            crate::error::shown(time_limit),
            format!(
                "at most {MAX_PERIODS} control periods of {period} s ({} s); {} periods are too many to record",
                crate::error::derived(MAX_PERIODS * period),
                crate::error::count(periods.ceil())
            ),
        ));
    }
    check_obstacle_rows(world, time_limit)?;
    // Checked whether or not the physics runs: a bad value is refused,
    // not ignored.
    query.physics.validate(period)?;
    if query.model != Bodies::Kinematic {
        let dt = query.physics.dt;
        if time_limit / dt > MAX_PHYSICS_STEPS {
            return Err(Error::argument(
                "time limit and physics dt",
                format!(
                    "{} s and {} s ({} steps)",
                    crate::error::shown(time_limit),
                    crate::error::shown(dt),
                    crate::error::count((time_limit / dt).ceil())
                ),
                format!(
                    "at most {MAX_PHYSICS_STEPS} physics steps: a time limit of at most {} s at this dt, or a longer dt",
                    crate::error::derived(MAX_PHYSICS_STEPS * dt)
                ),
            ));
        }
    }
    Ok(time_limit)
}

/// The most rows the changing obstacles of a run make in `obstacles.csv`
/// (one per obstacle every second; each is also a box of `run.svg`, about
/// 30 bytes of CSV and 90 of SVG): 200 000, about 6 MB and 19 MB.
pub const MAX_OBSTACLE_ROWS: f64 = 2e5;

/// Refuses a time limit at which the obstacles the world's events change
/// would make more than [`MAX_OBSTACLE_ROWS`] rows (and boxes of
/// `run.svg`).
fn check_obstacle_rows(world: &World, time_limit: f64) -> Result<()> {
    let mut changing: Vec<usize> = world.events.iter().map(|e| e.obstacle).collect();
    changing.sort_unstable();
    changing.dedup();
    let n = changing.len() as f64;
    if n * (time_limit.floor() + 1.0) <= MAX_OBSTACLE_ROWS {
        return Ok(());
    }
    Err(Error::argument(
        "time limit",
        crate::error::shown(time_limit),
        format!(
            "at most {} s with the {n} obstacles the world's events change: each is a row of obstacles.csv every second, at most {MAX_OBSTACLE_ROWS} rows",
            (MAX_OBSTACLE_ROWS / n).floor() - 1.0
        ),
    ))
}

/// What every closed loop of one run shares.
struct Setup<'a> {
    world: &'a World,
    query: &'a RunQuery,
    /// The planning grid at the start.
    grid: &'a OccupancyGrid,
    start: Cell,
    goal: Cell,
    /// The plan (plan-then-drive only).
    plan: Option<&'a PlanReport>,
    config: &'a DriveConfig,
    /// The offline plan's search buffers, bytes.
    search_bytes: Option<u64>,
}

/// One closed loop of the run on `body`.
fn drive_on(setup: &Setup, body: &mut dyn Body) -> Result<ClosedLoop> {
    let Setup {
        world,
        query,
        grid,
        start,
        goal,
        plan,
        config,
        ..
    } = *setup;
    let q = &query.plan;
    let mut truth = Truth::of_world(world, &q.params)?;
    let trip = Trip {
        model: q.model,
        start: q.start,
        goal: q.goal,
    };
    Ok(if let Some(route) = &query.route {
        ClosedLoop {
            drive: drive_route(body, &mut truth, route, q.model, config),
            plans: 0,
            effort: 0,
            scanned: 0,
            search_bytes: None,
        }
    } else if let Some(plan) = plan {
        let cells = plan.path.as_ref().map_or(&[][..], |p| &p.cells[..]);
        let drive = plan_then_drive(body, &mut truth, &trip, cells, plan.outcome, config);
        let plans = plan.plans();
        ClosedLoop {
            drive,
            plans,
            effort: plan.stats.expanded,
            scanned: plan.stats.scanned,
            search_bytes: setup.search_bytes,
        }
    } else {
        let mut pilot = pilot(grid, q, start, goal)?;
        let drive = plan_while_drive(body, &mut truth, &mut pilot, &trip, config);
        ClosedLoop {
            drive,
            plans: pilot.plans(),
            effort: pilot.effort(),
            scanned: pilot.scanned(),
            search_bytes: Some(pilot.search_bytes()),
        }
    })
}

/// The pilot of `q`'s planner.
fn pilot(grid: &OccupancyGrid, q: &PlanQuery, start: Cell, goal: Cell) -> Result<Pilot> {
    let res = grid.resolution();
    Ok(match q.planner.strategy() {
        Strategy::Offline(algorithm) => {
            let planner = OfflinePlanner::new(grid, q.model, algorithm)?;
            Pilot::searching(planner, q.model, q.heuristic, goal)
        }
        Strategy::Online(variant) => Pilot::online(grid, q.model, q.heuristic, goal, variant),
        Strategy::Sensing(replanner) => {
            let range = sensor_range_of(q, res)?;
            Pilot::sensing(grid, q.model, replanner, start, goal, range / res)
        }
    })
}
