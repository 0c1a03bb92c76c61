//! The flags of the queries: `plan`, `run`, `heuristics`, `scen`, `grid`.

use clap::Args;
use gridnav::Point2;
use gridnav::plan::{CostModel, Heuristic, PlannerKind};
use gridnav::sim::{DriveMode, Sensing};
use gridnav::study::{Bodies, CollisionPolicy};
use gridnav::world::{ControllerKind, InflationShape, Localization};
use std::path::PathBuf;

use super::{RunGains, number, parse_point, positive, whole};

/// Which grid to plan on.
#[derive(Debug, Args, Clone)]
pub struct GridChoice {
    /// Grid preset of the world (`plan`, `run`: default the case's own;
    /// `grid`: required unless --resolution).
    #[arg(long, value_name = "NAME", conflicts_with = "resolution")]
    pub grid: Option<String>,

    /// Cell side in metres, instead of a preset.
    #[arg(value_parser = number, long, value_name = "M", allow_negative_numbers = true)]
    pub resolution: Option<f64>,

    /// Inflation radius in metres (overrides the preset's; default 0 with
    /// `--resolution`).
    #[arg(value_parser = number, long, value_name = "M", allow_negative_numbers = true)]
    pub inflation: Option<f64>,

    /// Inflation shape: square or disk.
    #[arg(long, value_name = "SHAPE")]
    pub inflation_shape: Option<InflationShape>,

    /// Largest grid allowed, in cells.
    #[arg(value_parser = whole::<u64>, long, value_name = "N")]
    pub max_cells: Option<u64>,
}

/// What to plan: the case or points, the grid, the cost model, the
/// heuristic and the planner (shared by `plan` and `run`).
#[derive(Debug, Args)]
pub struct QueryArgs {
    /// Case of the world (start, goal and grid preset).
    #[arg(long, value_name = "NAME", conflicts_with_all = ["start", "goal"])]
    pub case: Option<String>,

    /// Start point in metres, `X,Y` (use `--start=-1,2` for a negative X).
    #[arg(long, value_name = "X,Y", value_parser = parse_point, allow_hyphen_values = true, requires = "goal")]
    pub start: Option<Point2>,

    /// Goal point in metres, `X,Y`.
    #[arg(long, value_name = "X,Y", value_parser = parse_point, allow_hyphen_values = true, requires = "start")]
    pub goal: Option<Point2>,

    /// The grid.
    #[command(flatten)]
    pub grid: GridChoice,

    /// Cost model: course (the assignment's) or octile (MovingAI's).
    #[arg(long, value_name = "MODEL", default_value = "course")]
    pub cost_model: CostModel,

    /// Heuristic `NAME[*SCALE]` or `NAME/DIVISOR`: zero, euclidean,
    /// manhattan, chebyshev, octile (default: the tight admissible one).
    #[arg(long, value_name = "H")]
    pub heuristic: Option<Heuristic>,

    /// Planner: offline (A* with full knowledge), online (the course's
    /// online A*: senses the 8 neighbours, never revisits), online-revisit
    /// (may revisit, learning as it goes; LRTA*), dstar-lite (senses within
    /// --sensor-range, assumes unknown cells free, repairs its plan with
    /// D* Lite), replan-astar (the same, replanning from scratch with A*),
    /// jps (jump point search with full knowledge: A*'s optimal costs with
    /// fewer expansions; --cost-model octile only).
    #[arg(long, value_name = "PLANNER", default_value = "offline")]
    pub planner: PlannerKind,

    /// Loop guard of the online planners: most moves before the outcome
    /// `stuck` (default: 20 a grid cell).
    #[arg(value_parser = whole::<usize>, long, value_name = "N")]
    pub max_steps: Option<usize>,

    /// Sensor range of dstar-lite and replan-astar in metres, with line of
    /// sight (default: one cell side, which senses the 8 neighbours).
    #[arg(value_parser = number, long, value_name = "M", allow_negative_numbers = true)]
    pub sensor_range: Option<f64>,

    /// Time limit of the run in seconds (`plan`: the robot moves one cell a
    /// step at the world's `robot.max_speed`; `run`: default 600 s); past it
    /// the outcome is `timeout`.
    #[arg(value_parser = number, long, value_name = "S", allow_negative_numbers = true)]
    pub time_limit: Option<f64>,
}

/// `gridnav plan`.
#[derive(Debug, Args)]
#[expect(
    clippy::struct_excessive_bools,
    reason = "command-line switches, each its own flag"
)]
pub struct PlanArgs {
    /// What to plan.
    #[command(flatten)]
    pub query: QueryArgs,

    /// Print the grid with the path (`*`) and the expanded cells (`o`).
    #[arg(long)]
    pub ascii: bool,

    /// Also write plan.svg (with map.csv and grid.csv, so that `gridnav
    /// plot` can redraw it); needs --out.
    #[arg(long)]
    pub svg: bool,

    /// Also write a PNG beside each SVG (plan.png), rendered at twice
    /// the SVG's size with the embedded DejaVu Sans; implies --svg.
    #[arg(long)]
    pub png: bool,

    /// Also write summary.json beside summary.csv (the same row; needs
    /// --out).
    #[arg(long)]
    pub json: bool,

    /// Folder for summary.csv, path.csv and expanded.csv.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// `gridnav run`.
#[derive(Debug, Args)]
#[expect(
    clippy::struct_excessive_bools,
    reason = "command-line switches, each its own flag"
)]
pub struct RunArgs {
    /// What to plan.
    #[command(flatten)]
    pub query: QueryArgs,

    /// Drive a route as given instead of planning one: a CSV file whose
    /// header names the columns x and y (m, the world's frame; other
    /// columns are ignored, so `plan`'s path.csv is one), a waypoint a row,
    /// the start first and the goal last (2 to 100000, inside the world's
    /// bounds, no row repeating the point before it). It replaces the
    /// planner (--case, --start, --goal, --planner, --heuristic,
    /// --max-steps, --sensor-range, --mode and --sensing are refused beside
    /// it): --grid or --resolution gives the grid its cells and clearance
    /// are measured on, --cost-model their cost.
    #[arg(
        long,
        value_name = "FILE",
        conflicts_with_all = ["case", "start", "goal", "planner", "heuristic", "max_steps", "sensor_range", "mode", "sensing"]
    )]
    pub path: Option<PathBuf>,

    /// plan-then-drive (plan the whole path, then follow it) or
    /// plan-while-drive (decide a cell, drive to it, decide again from the
    /// cell the robot is in).
    #[arg(long, value_name = "MODE", default_value = "plan-then-drive")]
    pub mode: DriveMode,

    /// Controller: p, pi, or course-pi (the course write-up's PI as
    /// written: plain sums, no braking, no turning in place, no
    /// anti-windup). Default: the world's `[control]`, else pi.
    #[arg(long, value_name = "KIND")]
    pub controller: Option<ControllerKind>,

    /// Drop the velocity caps (`robot.max_speed` and `max_omega`) to the
    /// physics' own bounds, 20 m/s and 100 rad/s, to show what they change
    /// (the write-up had none); the acceleration limits still apply.
    #[arg(long, conflicts_with_all = ["max_speed", "max_omega"])]
    pub no_speed_caps: bool,

    /// Noise of the kinematic model: none, default (2 mm and 0.005 rad per
    /// 0.1 s on the pose, a random walk scaled with the period), or sigmas
    /// XY,THETA[,V,OMEGA] in m, rad (per 0.1 s), m/s, rad/s (default: the
    /// world's `[noise]`).
    #[arg(long, value_name = "SIGMAS", allow_hyphen_values = true)]
    pub noise: Option<String>,

    /// Seed of the noise.
    #[arg(value_parser = whole::<u64>, long, value_name = "N", default_value_t = 1)]
    pub seed: u64,

    /// Control period, s.
    #[arg(value_parser = number, long, value_name = "S", allow_negative_numbers = true)]
    pub period: Option<f64>,

    /// Integration steps per control period of the kinematic model.
    #[arg(value_parser = whole::<u32>, long, value_name = "N", default_value_t = 1)]
    pub substeps: u32,

    #[command(flatten)]
    pub gains: RunGains,

    /// Speed cap, m/s (default: the world's `robot.max_speed`).
    #[arg(value_parser = number, long, value_name = "M/S", allow_negative_numbers = true)]
    pub max_speed: Option<f64>,

    /// Angular speed cap, rad/s (default: the world's `robot.max_omega`).
    #[arg(value_parser = number, long, value_name = "RAD/S", allow_negative_numbers = true)]
    pub max_omega: Option<f64>,

    /// Linear acceleration limit, m/s^2 (default: the world's
    /// `robot.max_accel`, 0.288 on ds1).
    #[arg(value_parser = number, long, value_name = "M/S2", allow_negative_numbers = true)]
    pub max_accel: Option<f64>,

    /// Angular acceleration limit, rad/s^2 (default: the world's
    /// `robot.max_alpha`, 5.579 on ds1).
    #[arg(value_parser = number, long, value_name = "RAD/S2", allow_negative_numbers = true)]
    pub max_alpha: Option<f64>,

    /// A waypoint is reached within this distance, m (or once passed).
    #[arg(value_parser = number, long, value_name = "M", allow_negative_numbers = true)]
    pub waypoint_tolerance: Option<f64>,

    /// The goal is reached within this distance, m.
    #[arg(value_parser = number, long, value_name = "M", allow_negative_numbers = true)]
    pub goal_tolerance: Option<f64>,

    /// Bodies to drive: physics (the rapier2d body), kinematic (the noisy
    /// unicycle), or both (two closed loops side by side, physics the
    /// truth).
    #[arg(long, value_name = "MODEL", default_value = "both")]
    pub model: Bodies,

    /// Physics step, s; it must divide the control period (default: the
    /// world's `[physics] dt`, 0.02 s). Faster motion takes substeps of it
    /// (no mover or robot travels half a radius in one).
    #[arg(value_parser = number, long, value_name = "S", allow_negative_numbers = true)]
    pub physics_dt: Option<f64>,

    /// The physical world's obstacles: cells (the obstacle cells at the
    /// truth resolution) or shapes (the exact circles, rectangles and
    /// posts). Default: the world's `[physics] truth`.
    #[arg(long, value_name = "KIND")]
    pub truth: Option<String>,

    /// Cell side of the obstacle colliders, m (default: the world's
    /// `[physics] truth_resolution`, its finest grid preset). The planning
    /// grid never changes the physical world unless this flag says so.
    #[arg(value_parser = number, long, value_name = "M", allow_negative_numbers = true)]
    pub truth_resolution: Option<f64>,

    /// Noise of the physics body, drawn from the seed: none, default, or
    /// sigmas `WHEEL_SPEED,SLIP,WHEEL_RADIUS,TRACK_WIDTH,MASS[,ENCODER]`
    /// (m/s per period, then fractions; default: the world's
    /// `[physics_noise]`; the encoder noise, 0 unless given, reaches only
    /// odometry).
    #[arg(long, value_name = "SIGMAS", allow_hyphen_values = true)]
    pub physics_noise: Option<String>,

    /// Where the physics body's controller takes its pose from: truth (the
    /// body's true pose) or odometry (its wheel encoders integrated with
    /// the nominal wheels and track; it drifts). Default: the world's
    /// `robot.localization`
    #[arg(long, value_name = "FROM")]
    pub localization: Option<Localization>,

    /// How plan-while-drive's sensing planners (online, online-revisit,
    /// dstar-lite, replan-astar) learn the obstacles: grid (from the planning
    /// grid) or physics (ray casts in the physics world out to the sensor
    /// range; the kinematic reference senses from the grid).
    #[arg(long, value_name = "HOW", default_value = "grid")]
    pub sensing: Sensing,

    /// What a collision of the physics body does: record (count it, drive
    /// on) or stop (end with the outcome `collided`).
    #[arg(long, value_name = "POLICY", default_value = "record")]
    pub collisions: CollisionPolicy,

    /// Also write run.svg and run-series.svg (with map.csv, grid.csv and,
    /// for worlds with events, obstacles.csv); needs --out.
    #[arg(long)]
    pub svg: bool,

    /// Also write a PNG beside each SVG (run.png, run-series.png), rendered at twice
    /// the SVG's size with the embedded DejaVu Sans; implies --svg.
    #[arg(long)]
    pub png: bool,

    /// Also write summary.json beside summary.csv (the same row; needs
    /// --out).
    #[arg(long)]
    pub json: bool,

    /// Folder for trajectory.csv and summary.csv (and the plan's path.csv).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// `gridnav heuristics`.
#[derive(Debug, Args)]
pub struct HeuristicsArgs {
    /// Cases to compare, comma separated (default: every case).
    #[arg(long, value_name = "A,B,...", value_delimiter = ',')]
    pub cases: Vec<String>,

    /// Heuristics to compare, comma separated (default: zero, chebyshev,
    /// octile, euclidean, manhattan, euclidean/2, manhattan/2, manhattan/3).
    #[arg(long, value_name = "H,...", value_delimiter = ',')]
    pub heuristics: Vec<Heuristic>,

    /// Grid preset for every case (default: each case's own).
    #[arg(long, value_name = "NAME")]
    pub grid: Option<String>,

    /// Cost model: course or octile.
    #[arg(long, value_name = "MODEL", default_value = "course")]
    pub cost_model: CostModel,

    /// Also write heuristics.svg; needs --out.
    #[arg(long)]
    pub svg: bool,

    /// Also write a PNG beside each SVG (heuristics.png), rendered at twice
    /// the SVG's size with the embedded DejaVu Sans; implies --svg.
    #[arg(long)]
    pub png: bool,

    /// Folder for heuristics.csv.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// `gridnav scen`.
#[derive(Debug, Args)]
pub struct ScenArgs {
    /// The MovingAI `.map` file.
    pub map: PathBuf,

    /// The MovingAI `.scen` file.
    pub scen: PathBuf,

    /// Solve every K-th query (1: all).
    #[arg(long, value_name = "K", default_value_t = 1, value_parser = positive::<u64>)]
    pub every: u64,

    /// Heuristic (default octile).
    #[arg(long, value_name = "H", default_value = "octile")]
    pub heuristic: Heuristic,

    /// Planner: offline (A*) or jps (jump point search: the same optimal
    /// costs, far fewer expansions; it searches with the octile heuristic).
    #[arg(value_parser = scen_planner, long, value_name = "PLANNER", default_value = "offline")]
    pub planner: PlannerKind,

    /// Folder for scen.csv (and scen-drives.csv with --drive).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,

    /// Also drive each query checked on the physics body (with the
    /// kinematic reference beside it): planned on the map's cells under
    /// octile, from the start cell's centre to the goal's; reports
    /// success, collisions and times beside the check. The robot and
    /// physics are --world's (a world file whose [map] is MAP) or the
    /// documented defaults.
    #[arg(long)]
    pub drive: bool,

    /// The side of a map cell for --drive without --world, m (a world
    /// file's [map] gives its own).
    #[arg(long, value_name = "M", requires = "drive")]
    pub cell: Option<f64>,

    /// Seed of every drive (--drive).
    #[arg(long, value_name = "N", default_value_t = 1, requires = "drive")]
    pub seed: u64,
}

/// `gridnav grid`.
#[derive(Debug, Args)]
pub struct GridArgs {
    /// The grid (a preset with `--grid`, else `--resolution`).
    #[command(flatten)]
    pub grid: GridChoice,

    /// Folder for grid.csv (the occupied and inflated cells).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,

    /// Also draw grid.svg: the occupied and inflated cells over the map
    /// and each case's start and goal (needs --out).
    #[arg(long)]
    pub svg: bool,

    /// Also write grid.png beside grid.svg, rendered at twice the SVG's
    /// size with the embedded DejaVu Sans; implies --svg.
    #[arg(long)]
    pub png: bool,
}

/// `scen --planner`: the planners that solve a query once with the whole
/// map known.
fn scen_planner(s: &str) -> Result<PlannerKind, String> {
    match s.parse::<PlannerKind>() {
        Ok(p) if p.plans_offline() => Ok(p),
        Ok(_) => Err(format!(
            "{s} walks or senses, expected offline or jps: scen solves each query once with full knowledge of the map"
        )),
        Err(_) => Err(format!(
            "{s:?} is no planner scen takes, expected offline or jps"
        )),
    }
}
