//! One run: a case planned and driven by the controller on a body.

use std::time::{Duration, Instant};

use super::{PlanQuery, PlanReport, endpoint, plan_on};
use crate::control::{ControlParams, Pose};
use crate::error::{Error, Result};
use crate::grid::{Cell, OccupancyGrid};
use crate::metrics::{DriveMetrics, drive_metrics};
use crate::plan::{AStar, OnlineVariant, Pilot, PlannerKind, Replanner, Truth};
use crate::sim::{
    Drive, DriveConfig, DriveMode, Kinematic, Noise, plan_then_drive, plan_while_drive,
};
use crate::world::World;

/// A run's time limit when none is given, s.
pub const DEFAULT_RUN_TIME_LIMIT: f64 = 600.0;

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
}

impl RunQuery {
    /// The run of `case` on its own grid (or `grid`), offline plan then
    /// drive, with the world's controller and noise and seed 1.
    ///
    /// # Errors
    /// As [`PlanQuery::for_case`].
    pub fn for_case(world: &World, case: &str, grid: Option<&str>) -> Result<Self> {
        Ok(RunQuery {
            plan: PlanQuery::for_case(world, case, grid, crate::plan::CostModel::Course)?,
            mode: DriveMode::PlanThenDrive,
            control: world.control,
            noise: world.noise,
            seed: 1,
            substeps: 1,
        })
    }

    /// A label for folder names: the plan's label and the mode.
    pub fn label(&self, world: &World) -> String {
        format!("{}~{}", self.plan.label(world), self.mode.as_str())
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
    /// The plan (plan-then-drive only).
    pub plan: Option<PlanReport>,
    /// The drive.
    pub drive: Drive,
    /// Its numbers.
    pub metrics: DriveMetrics,
    /// Plans made: 1 for an offline plan, the replans of a replanning
    /// planner, the searches of plan-while-drive's offline pilot, 0 for the
    /// online A* (it never plans ahead).
    pub plans: usize,
    /// Planning effort: cells expanded, or neighbours evaluated by online A*.
    pub effort: u64,
    /// Wall time of the whole run.
    pub elapsed: Duration,
}

/// Plans and drives `query` on the kinematic model.
///
/// # Errors
/// Bad parameters (controller, noise, sensor range, substeps) as
/// [`Error::Argument`]; as [`super::plan_query`] for the endpoints and the
/// grid.
pub fn run_query(world: &World, query: &RunQuery) -> Result<RunReport> {
    let t0 = Instant::now();
    query.control.validate()?;
    query.noise.validate()?;
    if query.substeps == 0 {
        return Err(Error::argument("substeps", 0, "an integer >= 1"));
    }
    let q = &query.plan;
    let time_limit = q.time_limit.unwrap_or(DEFAULT_RUN_TIME_LIMIT);
    if !(time_limit.is_finite() && time_limit > 0.0) {
        return Err(Error::argument("time limit", time_limit, "a time > 0 s"));
    }
    let grid = OccupancyGrid::from_world(world, &q.params)?;
    let start = endpoint(world, &grid, q.model, "start", q.start)?;
    let goal = endpoint(world, &grid, q.model, "goal", q.goal)?;
    let config = DriveConfig {
        control: query.control,
        limits: world.robot.limits,
        time_limit,
        max_legs: q.max_steps.unwrap_or(20 * grid.len()),
    };
    let mut body = Kinematic::new(
        Pose::new(q.start.x, q.start.y, world.robot.start_heading),
        query.noise,
        query.seed,
        query.substeps,
    );
    let mut truth = Truth::of_world(world, &q.params)?;
    let (plan, drive, plans, effort) = match query.mode {
        DriveMode::PlanThenDrive => {
            let mut astar = AStar::new(&grid, q.model);
            let plan = plan_on(world, &grid, &mut astar, q)?;
            let cells = plan.path.as_ref().map_or(&[][..], |p| &p.cells[..]);
            let drive = plan_then_drive(
                &mut body,
                &mut truth,
                q.model,
                cells,
                q.start,
                q.goal,
                plan.outcome,
                &config,
            );
            let plans = if q.planner == PlannerKind::Offline {
                1
            } else {
                plan.replans.len()
            };
            let effort = plan.stats.expanded;
            (Some(plan), drive, plans, effort)
        }
        DriveMode::PlanWhileDrive => {
            let mut pilot = pilot(&grid, q, start, goal)?;
            let drive = plan_while_drive(
                &mut body, &mut truth, &mut pilot, q.model, q.start, q.goal, &config,
            );
            (None, drive, pilot.plans(), pilot.effort())
        }
    };
    let metrics = drive_metrics(&drive, q.goal, query.control.period);
    Ok(RunReport {
        query: query.clone(),
        grid,
        start,
        goal,
        plan,
        drive,
        metrics,
        plans,
        effort,
        elapsed: t0.elapsed(),
    })
}

/// The pilot of `q`'s planner.
fn pilot(grid: &OccupancyGrid, q: &PlanQuery, start: Cell, goal: Cell) -> Result<Pilot> {
    let res = grid.resolution();
    Ok(match q.planner {
        PlannerKind::Offline => Pilot::offline(grid, q.model, q.heuristic, goal),
        PlannerKind::Online => {
            Pilot::online(grid, q.model, q.heuristic, goal, OnlineVariant::NoRevisit)
        }
        PlannerKind::OnlineRevisit => {
            Pilot::online(grid, q.model, q.heuristic, goal, OnlineVariant::Revisit)
        }
        PlannerKind::DStarLite | PlannerKind::ReplanAStar => {
            let range = q.sensor_range.unwrap_or(res);
            if !(range.is_finite() && range > 0.0) {
                return Err(Error::argument("sensor range", range, "a range > 0 m"));
            }
            let replanner = if q.planner == PlannerKind::DStarLite {
                Replanner::DStarLite
            } else {
                Replanner::RepeatedAStar
            };
            Pilot::sensing(grid, q.model, replanner, start, goal, range / res)
        }
    })
}
