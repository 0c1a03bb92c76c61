//! What each subcommand does: build the query from flags, call the library,
//! print a table, write the files.

use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;

use anyhow::{Result, bail};
use gridnav::output::{self, Outputs};
use gridnav::plan::{CostModel, Strategy};
use gridnav::study::{self, PlanQuery};
use gridnav::world::WorldFiles;
use gridnav::world::map::Unknown;
use gridnav::{OccupancyGrid, World};

use crate::cli::{Cli, Command, GridArgs, HeuristicsArgs, PlotArgs, ScenArgs};

/// Appends a line to a command's text.
macro_rules! say {
    ($text:expr, $($arg:tt)*) => {{
        let _ = writeln!($text, $($arg)*);
    }};
}

mod query;
mod sweep;

use self::query::{grid_params, plan, run_case, warn_if_inadmissible};
use self::sweep::{merge, sweep, tune};

/// `--unknown` as given: 0 none, 1 occupied, 2 free.
static UNKNOWN: std::sync::atomic::AtomicU8 = std::sync::atomic::AtomicU8::new(0);

/// `--unknown` as given.
fn unknown_flag() -> Option<Unknown> {
    match UNKNOWN.load(std::sync::atomic::Ordering::Relaxed) {
        1 => Some(Unknown::Occupied),
        2 => Some(Unknown::Free),
        _ => None,
    }
}

/// Whether `--quiet` was given: no progress bars.
static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// A progress bar of `len` steps drawn with `template` on standard error
/// (only on a terminal, and never with `--quiet`).
pub(super) fn progress(len: u64, template: &str) -> Result<indicatif::ProgressBar> {
    let bar = if QUIET.load(std::sync::atomic::Ordering::Relaxed) {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(len)
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(template)
            .map_err(|e| anyhow::anyhow!("progress bar: {e}"))?,
    );
    Ok(bar)
}

/// Runs the parsed command line; returns the exit status and the text to print.
pub fn run(cli: &Cli) -> Result<(ExitCode, String)> {
    QUIET.store(cli.main.quiet, std::sync::atomic::Ordering::Relaxed);
    if let Some(u) = cli.main.unknown {
        if cli.main.world.is_none() {
            bail!(
                "--unknown {u} says what a map's unknown pixels are: give it with --world MAP.yaml (or a world file with [map]), or drop it"
            );
        }
        UNKNOWN.store(
            if u == Unknown::Free { 2 } else { 1 },
            std::sync::atomic::Ordering::Relaxed,
        );
    }
    refuse_misplaced(cli)?;
    let timing = !cli.main.no_timing;
    // Only the subcommands that use a world load one.
    let world = || load_world(cli.main.world.as_deref());
    let mut text = String::new();
    let text_ref = &mut text;
    let code = match &cli.command {
        None => main_job_command(cli, timing, text_ref),
        Some(Command::Plan(a)) => plan(&world()?, a, timing, text_ref),
        Some(Command::Run(a)) => run_case(&world()?, a, timing, text_ref),
        Some(Command::Heuristics(a)) => heuristics(&world()?, a, timing, text_ref),
        Some(Command::Scen(a)) => scen(cli.main.world.as_deref(), a, timing, text_ref),
        Some(Command::Grid(a)) => grid(&world()?, a, text_ref),
        Some(Command::Plot(a)) => plot(a, text_ref),
        Some(Command::Sweep(a)) => sweep(cli.main.world.as_deref(), a, timing, text_ref),
        Some(Command::Merge(a)) => merge(cli.main.world.as_deref(), a, timing, text_ref),
        Some(Command::Tune(a)) => tune(&world()?, a, text_ref),
    }?;
    Ok((code, text))
}

/// Refuses the main job's flags given beside a subcommand, and the
/// flags a subcommand does not read, each with what to do instead.
fn refuse_misplaced(cli: &Cli) -> Result<()> {
    if let (Some(out), Some(_)) = (&cli.main.out, &cli.command) {
        bail!(
            "--out {} comes before the subcommand, where it names the main job's folder: put it after the subcommand's name",
            out.display()
        );
    }
    if let (Some(d), Some(_)) = (&cli.main.dynamic, &cli.command) {
        bail!(
            "--dynamic {} is read by the main job only (its world with changing obstacles): drop it, or drop the subcommand",
            d.display()
        );
    }
    if let (true, Some(c)) = (cli.main.png, &cli.command) {
        match c {
            Command::Plan(_)
            | Command::Run(_)
            | Command::Heuristics(_)
            | Command::Plot(_)
            | Command::Sweep(_)
            | Command::Merge(_) => {
                bail!(
                    "--png comes before the subcommand, where it asks for the main job's PNG figures: put it after the subcommand's name"
                )
            }
            _ => bail!(
                "--png renders SVG figures, which only plan, run, heuristics, sweep, merge, plot and the main job write (scen, grid and tune write none): drop it"
            ),
        }
    }
    match (&cli.main.world, &cli.command) {
        (Some(w), Some(Command::Plot(_))) => bail!(
            "--world {} is not read by plot (it reads the CSV files of a folder): drop it",
            w.display()
        ),
        (Some(w), Some(Command::Scen(a))) if !a.drive => bail!(
            "--world {} is not read by scen without --drive (it gives the robot and physics that drive the map; the check reads the MovingAI files alone): drop it, or add --drive",
            w.display()
        ),
        _ => {}
    }
    if cli.main.force && cli.command.is_some() {
        bail!(
            "--force lets the main job replace a folder that is not an earlier main job's; subcommands write only their own files: drop it"
        );
    }
    Ok(())
}

/// The main job (no subcommand): its folder checked, then written.
fn main_job_command(cli: &Cli, timing: bool, text: &mut String) -> Result<ExitCode> {
    let dir = cli.main.out.as_deref().unwrap_or(Path::new("out"));
    let inputs: Vec<&Path> = [cli.main.world.as_deref(), cli.main.dynamic.as_deref()]
        .into_iter()
        .flatten()
        .collect();
    gridnav::report::check_main_folder(dir, cli.main.force, &inputs)?;
    let world = load_world(cli.main.world.as_deref())?;
    let manifest =
        gridnav::report::main_manifest(&world.name, cli.main.world.as_deref(), &command_line());
    main_job(
        &world,
        dynamic_world(cli.main.world.as_deref(), cli.main.dynamic.as_deref())?.as_ref(),
        (dir, &manifest),
        timing,
        cli.main.png,
        text,
    )
}

/// The figures asked for: `--png` implies `--svg`; either needs `--out`.
fn figures_wanted(out: Option<&Path>, svg: bool, png: bool) -> Result<bool> {
    if out.is_none() && (svg || png) {
        bail!(
            "--{} writes the figures beside the CSV files: give --out DIR too",
            if png { "png" } else { "svg" }
        );
    }
    Ok(svg || png)
}

/// Refuses `--json` without `--out` (summary.json goes beside
/// summary.csv).
fn json_wanted(out: Option<&Path>, json: bool) -> Result<()> {
    if json && out.is_none() {
        bail!("--json writes summary.json beside the CSV files: give --out DIR too");
    }
    Ok(())
}

/// Writes `out`, with a PNG beside each SVG when `png`.
fn write_outputs(mut out: Outputs, png: bool) -> Result<Outputs> {
    if png {
        out.add_pngs()?;
    }
    out.write()?;
    Ok(out)
}

fn load_world(path: Option<&Path>) -> Result<World> {
    Ok(match path {
        Some(p) => loaded_world(p)?,
        None => World::ds1(),
    })
}

/// The world file at `p`, its warnings printed on stderr (once: a world is
/// loaded once a command).
fn loaded_world(p: &Path) -> Result<World> {
    Ok(world_file(Some(p))?.0)
}

/// The world at `p` (`None`: the embedded ds1) with the files it was
/// read from, its warnings printed on stderr.
fn world_file(p: Option<&Path>) -> Result<(World, WorldFiles)> {
    let Some(p) = p else {
        return Ok((World::ds1(), WorldFiles::ds1()));
    };
    let (world, files) = World::load_files(p, unknown_flag()).map_err(|e| match e {
        gridnav::Error::Argument { name, .. } if name == "unknown" => anyhow::anyhow!(
            "--unknown says what a map's unknown pixels are, and {} has no map ([map] table): drop --unknown",
            p.display()
        ),
        e => e.into(),
    })?;
    for w in &world.warnings {
        eprintln!("warning: {w}");
    }
    Ok((world, files))
}

fn heuristics(
    world: &World,
    a: &HeuristicsArgs,
    timing: bool,
    text: &mut String,
) -> Result<ExitCode> {
    let names: Vec<String> = if a.cases.is_empty() {
        world.cases.iter().map(|c| c.name.clone()).collect()
    } else {
        a.cases.clone()
    };
    if names.is_empty() {
        bail!("world {} has no cases to compare", world.name);
    }
    let queries = names
        .iter()
        .map(|n| PlanQuery::for_case(world, n, a.grid.as_deref(), a.cost_model))
        .collect::<Result<Vec<_>, _>>()?;
    let hs = if a.heuristics.is_empty() {
        study::default_heuristics()
    } else {
        a.heuristics.clone()
    };
    let svg = figures_wanted(a.out.as_deref(), a.svg, a.png)?;
    let rows = study::compare_heuristics(world, &queries, &hs)?;
    text.push_str(&output::text::heuristic_table(&rows, timing));
    if let Some(dir) = &a.out {
        let out = output::bundles::heuristics_outputs(world, &rows, dir, svg, timing)?;
        write_outputs(out, a.png)?;
        say!(text, "wrote {}", dir.join("heuristics.csv").display());
    }
    Ok(ExitCode::SUCCESS)
}

fn plot(a: &PlotArgs, text: &mut String) -> Result<ExitCode> {
    let out = output::readback::redraw_folder(&a.dir)?;
    let figures = out.paths().count();
    write_outputs(out, a.png)?;
    say!(
        text,
        "redrew {figures} figures{} under {}",
        if a.png { " and their PNG copies" } else { "" },
        a.dir.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn scen(world: Option<&Path>, a: &ScenArgs, timing: bool, text: &mut String) -> Result<ExitCode> {
    let Strategy::Offline(algorithm) = a.planner.strategy() else {
        bail!(
            "--planner is {}, expected offline or jps: scen solves each query once with full knowledge of the map",
            a.planner
        );
    };
    if a.planner.fixes_heuristic() && a.heuristic != CostModel::Octile.default_heuristic() {
        eprintln!(
            "warning: --heuristic {} is ignored by {}: it plans with octile",
            a.heuristic, a.planner
        );
    } else {
        warn_if_inadmissible(a.heuristic, CostModel::Octile);
    }
    let every = usize::try_from(a.every).unwrap_or(usize::MAX);
    // The drives' world first: a bad one is refused before the check runs.
    let drive_world = if a.drive {
        Some(scen_world(world, a)?)
    } else {
        None
    };
    let bar = progress(
        0,
        "scen: {pos}/{len} queries, {per_sec}, {eta} left {wide_bar}",
    )?;
    let how = (every, a.heuristic, algorithm);
    let job = study::scen_job((&a.map, &a.scen), how, &|done, total| {
        bar.set_length(total);
        bar.set_position(done);
    })?;
    bar.finish_and_clear();
    eprint!("{}", output::text::scen_mismatches(&job, 20));
    let mut out = Outputs::new();
    if let Some(dir) = &a.out {
        out = output::bundles::scen_outputs(&job, dir, timing)?;
    }
    if let Some(w) = &drive_world {
        let grid = scen_grid(w);
        let setup = study::ScenDriveSetup {
            world: w,
            grid: (grid.0.as_str(), grid.1),
            heuristic: a.heuristic,
            planner: a.planner,
            seed: a.seed,
        };
        let bar = progress(
            job.outcomes.len() as u64,
            "drives: {pos}/{len} queries, {per_sec}, {eta} left {wide_bar}",
        )?;
        let rows = study::scen_drives(
            &job,
            &setup,
            &|q, r| output::rows::scen_drive_row(w, (q, setup.planner), &r, timing),
            &|done, _| bar.set_position(done),
        );
        bar.finish_and_clear();
        text.push_str(&output::text::scen_drive_summary(w, &grid, &rows));
        if let Some(dir) = &a.out {
            out.add_csv(dir.join("scen-drives.csv"), &rows)?;
        }
    }
    out.write()?;
    // The check's line last, as scripts read it.
    text.push_str(&output::text::scen_summary(&job, timing));
    Ok(if job.mismatched() == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The world `scen --drive` drives on: `--world`'s, whose `[map]` must be
/// the checked map (the same bytes), or the map itself in cells of
/// `--cell` m (default 1).
fn scen_world(world: Option<&Path>, a: &ScenArgs) -> Result<World> {
    let map_bytes = std::fs::read(&a.map).map_err(|source| gridnav::Error::Io {
        path: a.map.clone(),
        source,
    })?;
    if let Some(p) = world {
        if let Some(c) = a.cell {
            bail!(
                "--cell {c}: the world {} gives its map's cell side ([map] resolution): drop --cell",
                p.display()
            );
        }
        let (w, files) = world_file(Some(p))?;
        let same = matches!(&w.map, Some(m) if m.kind == gridnav::world::map::MapKind::MovingAi)
            && files.maps.first().is_some_and(|f| f.bytes == map_bytes);
        if !same {
            bail!(
                "--world {}: scen --drive drives the map it checks, and this world's [map] is not {} (a world file whose [map] file is that .map, with its resolution)",
                p.display(),
                a.map.display()
            );
        }
        return Ok(w);
    }
    let cell = a.cell.unwrap_or(1.0);
    if !(cell.is_finite() && cell > 0.0 && cell <= 1000.0) {
        bail!("--cell is {cell}, expected a cell side > 0 m, at most 1000 m");
    }
    let text = gridnav::world::map::wrapper_at(&a.map, Unknown::default(), Some(cell))?;
    Ok(World::from_toml_str(&text, &a.map.display().to_string())?)
}

/// The grid `scen --drive` plans on: the map's cells inflated by the
/// world's robot radius held in metres (not rounded up to whole cells: at
/// 1 m cells no free cell is inflated, so the plan is one of the check's
/// optimal paths).
fn scen_grid(world: &World) -> (String, gridnav::world::GridParams) {
    (
        "map".into(),
        gridnav::world::GridParams {
            resolution: world.map.as_ref().map_or(1.0, |m| m.resolution),
            inflation: world.robot.radius,
            ..gridnav::world::GridParams::default()
        },
    )
}

fn grid(world: &World, a: &GridArgs, text: &mut String) -> Result<ExitCode> {
    let (name, params) = grid_params(world, &a.grid, None)?;
    let svg = figures_wanted(a.out.as_deref(), a.svg, a.png)?;
    let g = OccupancyGrid::from_world(world, &params)?;
    text.push_str(&output::text::describe_grid(world, &name, &params, &g));
    if let Some(dir) = &a.out {
        let mut out = Outputs::new();
        let cells = output::rows::grid_rows(&g);
        out.add_csv(dir.join("grid.csv"), &cells)?;
        if svg {
            let map = output::figures::MapData::new(&output::rows::map_row(world, &g), &cells);
            let cases: Vec<_> = world
                .cases
                .iter()
                .map(|c| (c.name.clone(), (c.start.x, c.start.y), (c.goal.x, c.goal.y)))
                .collect();
            let title = format!(
                "{}: grid {name} ({} m cells, inflated {} m {})",
                world.name, params.resolution, params.inflation, params.inflation_shape
            );
            let drawn = output::draw::grid_svg(&title, &map, &cases)?;
            out.add(dir.join("grid.svg"), drawn.into_bytes());
        }
        write_outputs(out, a.png)?;
        say!(text, "wrote {}", dir.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// The main job's world with changing obstacles: `--dynamic`, else the
/// embedded ds1-dynamic beside the embedded ds1, else none (the world's own
/// events, if any).
fn dynamic_world(world: Option<&Path>, dynamic: Option<&Path>) -> Result<Option<World>> {
    Ok(match (world, dynamic) {
        (_, Some(p)) => Some(loaded_world(p)?),
        (None, None) => Some(World::ds1_dynamic()),
        (Some(_), None) => None,
    })
}

/// The command line as typed, each word quoted where the shell would need
/// it.
fn command_line() -> String {
    let word = |a: String| {
        if !a.is_empty()
            && a.chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_./=,:+@%".contains(c))
        {
            a
        } else {
            format!("'{}'", a.replace('\'', "'\\''"))
        }
    };
    let mut args = std::env::args();
    let _ = args.next();
    std::iter::once("gridnav".to_string())
        .chain(args.map(word))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The main job into `dir` (replaced whole, with `manifest` as its
/// main.toml).
fn main_job(
    world: &World,
    dynamic: Option<&World>,
    (dir, manifest): (&Path, &str),
    timing: bool,
    png: bool,
    text: &mut String,
) -> Result<ExitCode> {
    // The resolution sweep is most of the job's time: its runs on a bar
    // (drawn only on a terminal).
    let bar = progress(
        study::sweep_runs(world),
        "resolution sweep: {pos}/{len} runs, {eta} left {wide_bar}",
    )?;
    let job = study::main_job(world, dynamic, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let (main_text, mut out) = gridnav::report::main_job_outputs(world, &job, dir, timing)?;
    text.push_str(&main_text);
    out.add(
        dir.join(gridnav::report::MAIN_MANIFEST),
        manifest.as_bytes().to_vec(),
    );
    if png {
        let bar = progress(0, "PNG figures: {pos}/{len}, {eta} left {wide_bar}")?;
        out.add_pngs_with(&|done, total| {
            bar.set_length(total);
            bar.set_position(done);
        })?;
        bar.finish_and_clear();
    }
    out.replace_folder(dir)?;
    text.push('\n');
    say!(
        text,
        "wrote {} files under {}",
        out.paths().count(),
        dir.display()
    );
    Ok(ExitCode::SUCCESS)
}
