//! Command-line flags (clap derive; the doc comments are the help text).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use gridnav::Point2;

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
#[expect(
    clippy::struct_excessive_bools,
    reason = "command-line switches, each its own flag"
)]
pub struct MainArgs {
    /// World file (TOML), or a map file as the world: a ROS `map_server`
    /// YAML (`.yaml`, `.yml`) or a MovingAI `.map` (1 m cells);
    /// default: the embedded ds1 world. A sweep folder carries its own:
    /// `--resume` and `merge` need none (one given must be the same bytes).
    #[arg(long, global = true, value_name = "FILE")]
    pub world: Option<PathBuf>,
    /// What a map's unknown pixels are: `occupied` (default) or `free`
    /// (over a world file's `[map] unknown`).
    #[arg(long, global = true, value_name = "WHAT")]
    pub unknown: Option<gridnav::world::map::Unknown>,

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

    /// Print no progress bars and no tables (warnings and errors still go
    /// to standard error; the files are written as without it).
    #[arg(long, short = 'q', global = true)]
    pub quiet: bool,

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
    /// and the noisy kinematic unicycle side by side (or, with --path, drive
    /// a given route as given); with --out, writes summary.csv,
    /// trajectory.csv, waypoints.csv and the plan's files.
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

/// The controller's four gains as flags, declared once: `$name` holds
/// them as `$ty` (one value, or a list split at `$delimiter`), each with
/// its unit, `$help` after it, and its default if given.
macro_rules! gain_flags {
    (
        $(#[$meta:meta])*
        $name:ident: $ty:ty, value_name = $value_name:literal, help = $help:literal
        $(, delimiter = $delimiter:literal)?
        $(, defaults = [$kp_v:literal, $ki_v:literal, $kp_omega:literal, $ki_omega:literal])?
    ) => {
        $(#[$meta])*
        #[derive(Debug, Args)]
        pub struct $name {
            /// Proportional gain on distance, 1/s.
            #[arg(help = concat!("Proportional gain on distance, 1/s", $help), value_parser = number, long, value_name = $value_name,
                allow_negative_numbers = true
                $(, value_delimiter = $delimiter)? $(, default_value = $kp_v)?)]
            pub kp_v: $ty,
            /// Integral gain on distance, 1/s^2.
            #[arg(help = concat!("Integral gain on distance, 1/s^2", $help), value_parser = number, long, value_name = $value_name,
                allow_negative_numbers = true
                $(, value_delimiter = $delimiter)? $(, default_value = $ki_v)?)]
            pub ki_v: $ty,
            /// Proportional gain on heading error, 1/s.
            #[arg(help = concat!("Proportional gain on heading error, 1/s", $help), value_parser = number, long, value_name = $value_name,
                allow_negative_numbers = true
                $(, value_delimiter = $delimiter)? $(, default_value = $kp_omega)?)]
            pub kp_omega: $ty,
            /// Integral gain on heading error, 1/s^2.
            #[arg(help = concat!("Integral gain on heading error, 1/s^2", $help), value_parser = number, long, value_name = $value_name,
                allow_negative_numbers = true
                $(, value_delimiter = $delimiter)? $(, default_value = $ki_omega)?)]
            pub ki_omega: $ty,
        }
    };
}

mod query;
mod sweep;

pub use self::query::{
    GridArgs, GridChoice, HeuristicsArgs, PlanArgs, QueryArgs, RunArgs, ScenArgs,
};
pub use self::sweep::{MergeArgs, PlotArgs, SweepArgs, TuneArgs};

gain_flags! {
    /// `gridnav run`'s gains: one value each (default: the world's).
    RunGains: Option<f64>, value_name = "K", help = ""
}

gain_flags! {
    /// `gridnav tune`'s gains: the values to try.
    TuneGains: Vec<f64>, value_name = "K,K", help = ": the values to try", delimiter = ',',
    defaults = ["1,1.5,2", "0,0.2", "2,4,6", "0,0.2"]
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
