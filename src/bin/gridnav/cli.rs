//! Command-line flags (clap derive; the doc comments are the help text).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use gridnav::Point2;
use gridnav::control::ControllerKind;
use gridnav::grid::InflationShape;
use gridnav::plan::{CostModel, Heuristic, PlannerKind};
use gridnav::sim::{DriveMode, Sensing};
use gridnav::study::{Bodies, CollisionPolicy};
use gridnav::world::Localization;

/// A wheeled robot navigating a 2D world: occupancy grids at any resolution,
/// A* planning (offline, online, D* Lite), a P or PI controller (or the course's plain PI) under velocity
/// and acceleration limits, a force-driven rapier2d body as the truth and
/// the noisy kinematic unicycle as the reference.
///
/// With no subcommand, runs the main job on the world (the embedded ds1 by
/// default): offline and online A* on every case and the coarse cases on
/// the fine grid, the heuristic comparison, every case driven on the
/// physics body with the reference (plan then drive, plan while driving)
/// at seed 1 and over seeds 1 to 20, Table 1 (P, PI and course-pi), the
/// model mismatch with the truth's noise on and off, the resolution study,
/// and for ds1 the trap and ds1-heuristics lessons; printed as tables and
/// written under `--out` with a report page (index.html).
#[derive(Debug, Parser)]
#[command(name = "gridnav", version, about, long_about)]
pub struct Cli {
    /// What to run; none runs the main job.
    #[command(subcommand)]
    pub command: Option<Command>,

    /// Options of the main job.
    #[command(flatten)]
    pub main: MainArgs,
}

/// Options of the main job.
#[derive(Debug, Args)]
pub struct MainArgs {
    /// World file (TOML); default: the embedded ds1 world.
    #[arg(long, global = true, value_name = "FILE")]
    pub world: Option<PathBuf>,

    /// Folder for the main job's files [default: out]. A subcommand takes
    /// its own `--out` after its name.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,

    /// Replace the --out folder whole even when it holds files and no
    /// main.toml of an earlier main job (without it such a folder is
    /// refused; a missing or empty folder, or an earlier main job's, is
    /// replaced whole either way).
    #[arg(long)]
    pub force: bool,

    /// The main job's world with changing obstacles (its replanning study: a
    /// world file with [[events]]); default: the world itself when it has
    /// events, else the embedded ds1-dynamic with the embedded ds1, else
    /// none.
    #[arg(long, value_name = "FILE")]
    pub dynamic: Option<PathBuf>,

    /// Leave timing columns empty so that the files are byte-identical
    /// from run to run.
    #[arg(long, global = true)]
    pub no_timing: bool,

    /// Also write a PNG beside each of the main job's SVG figures
    /// (`plan.svg` -> `plan.png`), rendered at twice the SVG's size with
    /// the embedded DejaVu Sans. A subcommand takes its own `--png` after
    /// its name.
    #[arg(long)]
    pub png: bool,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Plan one query (offline A*, or an online or replanning planner
    /// walking the grid cell by cell) and print its summary.
    Plan(PlanArgs),
    /// Plan and drive one case with the world's controller (P, PI or the course's plain PI) under
    /// the robot's velocity and acceleration limits, on the rapier2d body
    /// and the noisy kinematic unicycle side by side; with --out, writes
    /// summary.csv, trajectory.csv, waypoints.csv and the plan's files.
    Run(Box<RunArgs>),
    /// Compare heuristics on the world's cases: admissibility, cost, steps,
    /// expanded cells, and whether the path is optimal.
    Heuristics(HeuristicsArgs),
    /// Solve MovingAI benchmark scenarios under `octile` and check every cost
    /// against the stored optimal length.
    Scen(ScenArgs),
    /// Rasterize the world and print the grid (occupied `#`, inflated `+`).
    Grid(GridArgs),
    /// Run a sweep: every combination of the given axes (cases,
    /// resolutions, planners, modes, controllers, gains, noise, seeds) as
    /// runs on the physics body with the reference, in parallel, streamed to
    /// runs.csv in a fixed order, summarized in aggregate.csv; resumable
    /// and shardable.
    Sweep(Box<SweepArgs>),
    /// Merge the shard folders of one sweep into the files the unsharded
    /// sweep writes.
    Merge(MergeArgs),
    /// Tune the controller: every combination of the given gains driven
    /// over the world's cases and seeds on the physics body, ranked by
    /// success rate, then time to goal, then tracking error; tune.csv.
    Tune(Box<TuneArgs>),
    /// Redraw the SVG figures of a folder (and its sub-folders) from the
    /// CSV files that `plan --svg`, `run --svg`, `heuristics --svg`, the
    /// main job or a sweep (figure-N.svg from aggregate.csv) wrote there.
    Plot(PlotArgs),
}

/// `gridnav sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// A sweep spec (TOML; its keys are these flags' names with `_`, see
    /// docs/cli.md); flags given as well override its keys.
    #[arg(long, value_name = "FILE")]
    pub spec: Option<PathBuf>,
    /// Cases: `all` (default) or names, comma separated.
    #[arg(long, value_name = "A,B", value_delimiter = ',')]
    pub cases: Option<Vec<String>>,
    /// Planning resolutions, m (default: each case's own grid).
    #[arg(value_parser = number,
        long,
        value_name = "M,M",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub resolutions: Option<Vec<f64>>,
    /// Inflation radii, m, each held for every case and resolution
    /// (default: the world's largest preset inflation; ds1: 0.3).
    #[arg(value_parser = number,
        long,
        value_name = "M,M",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub inflations: Option<Vec<f64>>,
    /// The inflation shape held with them, `square` or `disk` (default:
    /// that preset's).
    #[arg(long, value_name = "SHAPE")]
    pub inflation_shape: Option<String>,
    /// Planners (default: offline).
    #[arg(long, value_name = "P,P", value_delimiter = ',')]
    pub planners: Option<Vec<String>>,
    /// Heuristics (default: the cost model's tight one).
    #[arg(long, value_name = "H,H", value_delimiter = ',')]
    pub heuristics: Option<Vec<String>>,
    /// Drive modes (default: plan-then-drive).
    #[arg(long, value_name = "M,M", value_delimiter = ',')]
    pub modes: Option<Vec<String>>,
    /// Controllers: p, pi and/or course-pi (default: the world's).
    #[arg(long, value_name = "C,C", value_delimiter = ',')]
    pub controllers: Option<Vec<String>>,
    /// Gain `kp_v` values (default: the world's).
    #[arg(value_parser = number,
        long,
        value_name = "K,K",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub kp_v: Option<Vec<f64>>,
    /// Gain `ki_v` values.
    #[arg(value_parser = number,
        long,
        value_name = "K,K",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub ki_v: Option<Vec<f64>>,
    /// Gain `kp_omega` values.
    #[arg(value_parser = number,
        long,
        value_name = "K,K",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub kp_omega: Option<Vec<f64>>,
    /// Gain `ki_omega` values.
    #[arg(value_parser = number,
        long,
        value_name = "K,K",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub ki_omega: Option<Vec<f64>>,
    /// The reference's noise values, `;` separated (each as `run --noise`
    /// takes it; default: the world's).
    #[arg(
        long,
        value_name = "N;N",
        value_delimiter = ';',
        allow_hyphen_values = true
    )]
    pub noise: Option<Vec<String>>,
    /// The truth's noise values, `;` separated (each as `run
    /// --physics-noise` takes it; default: the world's).
    #[arg(
        long,
        value_name = "N;N",
        value_delimiter = ';',
        allow_hyphen_values = true
    )]
    pub physics_noise: Option<Vec<String>>,
    /// Seeds: `A..B` (both included) or a comma list (default: 1).
    #[arg(long, value_name = "A..B")]
    pub seeds: Option<String>,
    /// Bodies: physics, kinematic or both (default: both).
    #[arg(long, value_name = "MODEL")]
    pub model: Option<String>,
    /// Cost model: course (default) or octile.
    #[arg(long, value_name = "MODEL")]
    pub cost_model: Option<String>,
    /// Threads (default: all cores); the files do not depend on it.
    #[arg(value_parser = whole::<usize>, long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Run only slice I of N (1-based; deterministic: every run whose
    /// index is I-1 modulo N), into its own folder; `gridnav merge` joins
    /// the slices.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// The sweep's folder.
    #[arg(
        long,
        value_name = "DIR",
        default_value = "sweep",
        conflicts_with = "resume"
    )]
    pub out: PathBuf,
    /// Finish the sweep in DIR (its sweep.toml says what it is): only the
    /// missing runs are run.
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
    /// Replace another sweep's folder.
    #[arg(long)]
    pub force: bool,
    /// Also write figure-N.png beside each figure-N.svg, rendered at twice
    /// the SVG's size with the embedded DejaVu Sans.
    #[arg(long)]
    pub png: bool,
}

/// `gridnav tune`.
#[derive(Debug, Args)]
pub struct TuneArgs {
    /// Cases: `all` (default) or names, comma separated.
    #[arg(long, value_name = "A,B", value_delimiter = ',')]
    pub cases: Option<Vec<String>>,
    /// Seeds: `A..B` or a comma list.
    #[arg(long, value_name = "A..B", default_value = "1..5")]
    pub seeds: String,
    /// Drive modes.
    #[arg(
        long,
        value_name = "M,M",
        value_delimiter = ',',
        default_value = "plan-then-drive"
    )]
    pub modes: Vec<String>,
    /// Controllers: p, pi and/or course-pi.
    #[arg(long, value_name = "C,C", value_delimiter = ',', default_value = "pi")]
    pub controllers: Vec<String>,
    /// Gain `kp_v` values.
    #[arg(value_parser = number,
        long,
        value_name = "K,K",
        value_delimiter = ',',
        default_value = "1,1.5,2"
    )]
    pub kp_v: Vec<f64>,
    /// Gain `ki_v` values.
    #[arg(value_parser = number,
        long,
        value_name = "K,K",
        value_delimiter = ',',
        default_value = "0,0.2"
    )]
    pub ki_v: Vec<f64>,
    /// Gain `kp_omega` values.
    #[arg(value_parser = number,
        long,
        value_name = "K,K",
        value_delimiter = ',',
        default_value = "2,4,6"
    )]
    pub kp_omega: Vec<f64>,
    /// Gain `ki_omega` values.
    #[arg(value_parser = number,
        long,
        value_name = "K,K",
        value_delimiter = ',',
        default_value = "0,0.2"
    )]
    pub ki_omega: Vec<f64>,
    /// Threads (default: all cores).
    #[arg(value_parser = whole::<usize>, long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Rows to print.
    #[arg(value_parser = whole::<usize>, long, value_name = "N", default_value_t = 10)]
    pub top: usize,
    /// Folder for tune.csv (every setting, ranked).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// `gridnav merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The merged sweep's folder.
    pub out: PathBuf,
    /// The shard folders, every slice once.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Replace another sweep's folder at OUT.
    #[arg(long)]
    pub force: bool,
    /// Also write figure-N.png beside each figure-N.svg, rendered at twice
    /// the SVG's size with the embedded DejaVu Sans.
    #[arg(long)]
    pub png: bool,
}

/// `gridnav plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// The folder. Its sub-folders are redrawn too; symbolic links to
    /// folders are skipped, not followed. Every row read is checked first:
    /// a bad one exits 2 naming the file, line, column and value.
    pub dir: PathBuf,

    /// Also write a PNG beside each SVG redrawn (`plan.svg` ->
    /// `plan.png`), rendered at twice the SVG's size with the embedded
    /// DejaVu Sans.
    #[arg(long)]
    pub png: bool,
}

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
    /// D* Lite), replan-astar (the same, replanning from scratch with A*).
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

    /// Folder for summary.csv, path.csv and expanded.csv.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// `gridnav run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// What to plan.
    #[command(flatten)]
    pub query: QueryArgs,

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

    /// Proportional gain on distance, 1/s.
    #[arg(value_parser = number, long, value_name = "K", allow_negative_numbers = true)]
    pub kp_v: Option<f64>,

    /// Integral gain on distance, 1/s^2.
    #[arg(value_parser = number, long, value_name = "K", allow_negative_numbers = true)]
    pub ki_v: Option<f64>,

    /// Proportional gain on heading error, 1/s.
    #[arg(value_parser = number, long, value_name = "K", allow_negative_numbers = true)]
    pub kp_omega: Option<f64>,

    /// Integral gain on heading error, 1/s^2.
    #[arg(value_parser = number, long, value_name = "K", allow_negative_numbers = true)]
    pub ki_omega: Option<f64>,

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

    /// Folder for scen.csv.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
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
}

fn parse_point(s: &str) -> Result<Point2, String> {
    let bad = || format!("{s:?} is not a point: expected X,Y in metres, such as 0.5,-1.5");
    let (x, y) = s.split_once(',').ok_or_else(bad)?;
    let x: f64 = x.trim().parse().map_err(|_| bad())?;
    let y: f64 = y.trim().parse().map_err(|_| bad())?;
    if x.is_finite() && y.is_finite() {
        Ok(Point2::new(x, y))
    } else {
        Err(bad())
    }
}

/// A whole number flag's value: refused in words (clap's own message is
/// Rust's "invalid digit found in string").
fn whole<T: TryFrom<u64>>(s: &str) -> Result<T, String> {
    let t = s.trim();
    let n: u64 = t.parse().map_err(|_| {
        if t.starts_with('-') {
            "expected a whole number, 0 or more".to_string()
        } else {
            "expected a whole number (0, 1, 2, ...)".to_string()
        }
    })?;
    T::try_from(n).map_err(|_| format!("expected a whole number, {n} is too large"))
}

/// A whole number of at least 1.
fn positive<T: TryFrom<u64>>(s: &str) -> Result<T, String> {
    match s.trim().parse::<u64>() {
        Ok(0) => Err("expected a whole number of at least 1".into()),
        _ => whole(s).map_err(|e| e.replace("(0, 1, 2, ...)", "of at least 1")),
    }
}

/// A number flag's value: refused in words (clap's own message is Rust's
/// "invalid float literal"). Range checks are the library's.
fn number(s: &str) -> Result<f64, String> {
    s.trim()
        .parse()
        .map_err(|_| "expected a number, such as 0.5 or 1e-3".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn cli_debug_asserts() {
        Cli::command().debug_assert();
    }

    #[test]
    fn parse_point_reads_negative_and_rejects_nan() {
        assert_eq!(parse_point("-0.5,5.5"), Ok(Point2::new(-0.5, 5.5)));
        assert!(parse_point("nan,1").is_err());
        assert!(parse_point("1").is_err());
    }
}
