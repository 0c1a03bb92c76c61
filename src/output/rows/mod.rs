//! Every CSV schema row (docs/outputs.md): a plan's, a run's, the map's and
//! its obstacles', a sweep's; each built from a report.

mod map;
mod plan;
mod run;
mod sweep;

pub use self::map::{
    CollisionRow, MAX_TRUTH_ROWS, MapRow, ObstacleRow, TruthRow, collision_rows, map_row,
    obstacle_rows, touched_name, truth_rows,
};
pub use self::plan::{
    ExpandedRow, GridCellRow, HeuristicRow, PathRow, ReplanRow, ScenarioRow, SummaryRow,
    expanded_rows, grid_rows, heuristic_row, path_rows, replan_rows, scenario_row, summary_row,
};
pub use self::run::{
    RunSummaryRow, ScenDriveRow, TrajectoryRow, WaypointRow, run_summary_row, scen_drive_row,
    trajectory_rows, waypoint_rows,
};
pub use self::sweep::{
    AggregateRow, METRICS, Metric, OUTCOME_COLUMNS, SweepRow, TuneRow, aggregate_columns, fnv,
    group_columns, row_check, sweep_row, tune_rows,
};
