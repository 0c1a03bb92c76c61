//! The flags of the studies over many runs: `sweep`, `tune`, `merge`, and `plot`.

use clap::Args;
use std::path::PathBuf;

use super::{TuneGains, number, whole};
use gridnav::study::sweep::{Form, KEYS, Seeds, SweepFile};

/// `gridnav sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// A sweep spec (TOML; its keys are these flags' names with `_`, see
    /// docs/cli.md); flags given as well override its keys.
    #[arg(long, value_name = "FILE")]
    pub spec: Option<PathBuf>,
    #[command(flatten)]
    pub axes: AxisFlags,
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
    /// Also write aggregate.json beside aggregate.csv (the same rows; the
    /// folder's sweep.toml records it).
    #[arg(long)]
    pub json: bool,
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
    /// Planners, the gains tuned over all of them (default: offline; jps
    /// needs --cost-model octile).
    #[arg(long, value_name = "P,P", value_delimiter = ',')]
    pub planners: Option<Vec<String>>,
    /// Cost model: course (default) or octile.
    #[arg(long, value_name = "MODEL")]
    pub cost_model: Option<String>,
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
    /// Also write aggregate.json beside aggregate.csv (the same rows; the
    /// folder's sweep.toml records it).
    #[arg(long)]
    pub json: bool,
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

/// The sweep's axis and setting flags, one per key of the library's table
/// ([`KEYS`]): its flag, value name, help and how its values are split.
#[derive(Debug, Clone, Default)]
pub struct AxisFlags {
    /// Each key given, by its index in [`KEYS`], with its values.
    given: Vec<(usize, Given)>,
}

/// A key's values as the command line gives them.
#[derive(Debug, Clone)]
enum Given {
    Names(Vec<String>),
    Numbers(Vec<f64>),
    Text(String),
}

impl AxisFlags {
    /// Whether any key is given.
    pub fn any(&self) -> bool {
        !self.given.is_empty()
    }

    /// The keys given, as a spec file holds them.
    ///
    /// # Errors
    /// A malformed list of seeds.
    pub fn file(&self) -> gridnav::Result<SweepFile> {
        use gridnav::study::sweep::Written;
        let mut file = SweepFile::default();
        for (k, given) in &self.given {
            let key = &KEYS[*k];
            let w = match (given, key.form) {
                (Given::Text(t), Form::Seeds) => Written::Seeds(Seeds::parse(t)?),
                (Given::Text(t), _) => Written::One(t.clone()),
                (Given::Names(v), _) => Written::Names(v.clone()),
                (Given::Numbers(v), _) => Written::Numbers(v.clone()),
            };
            (key.put)(&mut file, w);
        }
        Ok(file)
    }
}

impl clap::FromArgMatches for AxisFlags {
    fn from_arg_matches(m: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let mut flags = AxisFlags::default();
        flags.update_from_arg_matches(m)?;
        Ok(flags)
    }

    fn update_from_arg_matches(&mut self, m: &clap::ArgMatches) -> Result<(), clap::Error> {
        for (i, k) in KEYS.iter().enumerate() {
            let given = match k.form {
                Form::Numbers => m
                    .get_many::<f64>(k.key)
                    .map(|v| Given::Numbers(v.copied().collect())),
                Form::Names(_) => m
                    .get_many::<String>(k.key)
                    .map(|v| Given::Names(v.cloned().collect())),
                Form::Seeds | Form::One => m.get_one::<String>(k.key).cloned().map(Given::Text),
            };
            if let Some(g) = given {
                self.given.retain(|(j, _)| *j != i);
                self.given.push((i, g));
            }
        }
        Ok(())
    }
}

impl clap::Args for AxisFlags {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        use clap::{Arg, ArgAction};
        KEYS.iter().fold(cmd, |cmd, k| {
            let arg = Arg::new(k.key)
                .long(k.flag())
                .value_name(k.value_name)
                .help(k.help);
            cmd.arg(match k.form {
                Form::Numbers => arg
                    .value_parser(number)
                    .value_delimiter(',')
                    .allow_negative_numbers(true)
                    .action(ArgAction::Append),
                Form::Names(sep) => arg
                    .value_delimiter(sep)
                    .allow_hyphen_values(sep == ';')
                    .action(ArgAction::Append),
                Form::Seeds | Form::One => arg.action(ArgAction::Set),
            })
        })
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}
