//! The flags of the studies over many runs: `sweep`, `tune`, `merge`, and `plot`.

use clap::Args;
use std::path::PathBuf;

use super::{SweepGains, TuneGains, number, whole};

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
    #[command(flatten)]
    pub gains: SweepGains,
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
    /// Planning resolutions, m, the gains tuned over all of them (default:
    /// each case's own grid).
    #[arg(value_parser = number,
        long,
        value_name = "M,M",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub resolutions: Option<Vec<f64>>,
    /// Planners, the gains tuned over all of them (default: offline).
    #[arg(long, value_name = "P,P", value_delimiter = ',')]
    pub planners: Option<Vec<String>>,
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
    #[command(flatten)]
    pub gains: TuneGains,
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
