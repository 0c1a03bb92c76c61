//! The jobs gridnav runs on a world: one planning query ([`plan_query`]),
//! one run planned and driven on the physics body and the kinematic
//! reference ([`run_query`]), the heuristic and replanner comparisons, and
//! the main job ([`main_job`]) that answers every question of the
//! assignment at once.
//!
//! A job turns names and points into cells on a rasterized grid, runs the
//! planner, and returns reports that the output module turns into CSV rows.
//! Outcomes ("no path") are values here; only bad input is an error.

mod heuristics;
mod main_job;
mod plan;
mod run;
mod scen;
pub mod sweep;

pub use self::run::{
    Bodies, CollisionPolicy, DEFAULT_RUN_TIME_LIMIT, MAX_OBSTACLE_ROWS, MAX_PERIODS, Mismatch,
    ROUTE_PLANNER, ReferenceDrive, RunQuery, RunReport, model_mismatch, run_query,
};

pub use self::heuristics::{
    Effort, HeuristicComparison, ReplannerEffort, compare_heuristics, compare_replanners,
    default_heuristics,
};
pub use self::main_job::{
    CONTROLLER_SEEDS, CONTROLLERS, COURSE_PI_TIME_LIMIT, DYNAMIC_PLANNERS, DynamicStudy, Lessons,
    MainJob, OFF_CELL_NOISE, OFF_CELL_SEEDS, OffCellExample, ResolutionSweep, SWEEP_DRIVES,
    SWEEP_RESOLUTIONS, SWEEP_SEEDS, TRAP_CASE, TRAP_DRIVES, main_job, sweep_runs,
};
pub use self::plan::{ExpandedCell, PlanQuery, PlanReport, plan_query};
use self::plan::{endpoint, in_case, offline_planner, plan_on, sensor_range_of};
pub use self::scen::{ScenDriveSetup, ScenJob, scen_drives, scen_job, scen_point};
