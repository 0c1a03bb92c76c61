//! What each subcommand does: build the query from flags, call the library,
//! print a table, write the files.

use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use gridnav::grid::GridParams;
use gridnav::output::{self, Outputs};
use gridnav::plan::{CostModel, Heuristic};
use gridnav::sim::{Noise, PhysicsNoise, PhysicsParams};
use gridnav::study::{self, PlanQuery, RunQuery};
use gridnav::world::PhysicsOverrides;
use gridnav::{OccupancyGrid, World};

use crate::cli::{
    Cli, Command, GridArgs, GridChoice, HeuristicsArgs, MergeArgs, PlanArgs, PlotArgs, QueryArgs,
    RunArgs, ScenArgs, SweepArgs, TuneArgs,
};

/// Appends a line to a command's text.
macro_rules! say {
    ($text:expr, $($arg:tt)*) => {{
        let _ = writeln!($text, $($arg)*);
    }};
}

/// Runs the parsed command line; returns the exit status and the text to print.
pub fn run(cli: &Cli) -> Result<(ExitCode, String)> {
    let timing = !cli.main.no_timing;
    // Only the subcommands that use a world load one.
    let world = || load_world(cli.main.world.as_deref());
    let mut text = String::new();
    let text_ref = &mut text;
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
    if let (Some(w), Some(Command::Scen(_) | Command::Plot(_))) = (&cli.main.world, &cli.command) {
        bail!(
            "--world {} is not read by this subcommand (scen reads MovingAI files, plot the CSV files of a folder): drop it",
            w.display()
        );
    }
    if cli.main.force && cli.command.is_some() {
        bail!(
            "--force lets the main job replace a folder that is not an earlier main job's; subcommands write only their own files: drop it"
        );
    }
    let code = match &cli.command {
        None => {
            let dir = cli.main.out.as_deref().unwrap_or(Path::new("out"));
            let inputs: Vec<&Path> = [cli.main.world.as_deref(), cli.main.dynamic.as_deref()]
                .into_iter()
                .flatten()
                .collect();
            gridnav::report::check_main_folder(dir, cli.main.force, &inputs)?;
            let world = world()?;
            let manifest = gridnav::report::main_manifest(
                &world.name,
                cli.main.world.as_deref(),
                &command_line(),
            );
            main_job(
                &world,
                dynamic_world(cli.main.world.as_deref(), cli.main.dynamic.as_deref())?.as_ref(),
                (dir, &manifest),
                timing,
                cli.main.png,
                text_ref,
            )
        }
        Some(Command::Plan(a)) => plan(&world()?, a, timing, text_ref),
        Some(Command::Run(a)) => run_case(&world()?, a, timing, text_ref),
        Some(Command::Heuristics(a)) => heuristics(&world()?, a, timing, text_ref),
        Some(Command::Scen(a)) => scen(a, timing, text_ref),
        Some(Command::Grid(a)) => grid(&world()?, a, text_ref),
        Some(Command::Plot(a)) => plot(a, text_ref),
        Some(Command::Sweep(a)) => sweep(cli.main.world.as_deref(), &world()?, a, timing, text_ref),
        Some(Command::Merge(a)) => merge(&world()?, a, text_ref),
        Some(Command::Tune(a)) => tune(&world()?, a, text_ref),
    }?;
    Ok((code, text))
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
    let world = World::load(p)?;
    for w in &world.warnings {
        eprintln!("warning: {w}");
    }
    Ok(world)
}

/// Applies `--grid`, `--resolution`, `--inflation`, ... to `params`
/// (starting from a preset, or from defaults); returns the grid's label.
fn grid_params(
    world: &World,
    choice: &GridChoice,
    preset: Option<&str>,
) -> Result<(String, GridParams)> {
    let (mut name, mut params) = match (&choice.grid, choice.resolution, preset) {
        (Some(g), _, _) => {
            let p = world.grid(g)?;
            (p.name.clone(), p.params)
        }
        (None, Some(res), _) => (
            "custom".to_string(),
            GridParams {
                resolution: res,
                ..GridParams::default()
            },
        ),
        (None, None, Some(g)) => {
            let p = world.grid(g)?;
            (p.name.clone(), p.params)
        }
        (None, None, None) => {
            let known: Vec<&str> = world.grids.iter().map(|g| g.name.as_str()).collect();
            bail!(
                "no grid: give --grid NAME (known: {}) or --resolution M",
                if known.is_empty() {
                    "none".to_string()
                } else {
                    known.join(", ")
                }
            );
        }
    };
    if let Some(r) = choice.inflation {
        params.inflation = r;
        name = "custom".into();
    }
    if let Some(s) = choice.inflation_shape {
        params.inflation_shape = s;
        name = "custom".into();
    }
    if let Some(m) = choice.max_cells {
        params.max_cells = m;
    }
    params.validate()?;
    if name == "custom"
        && let Some(w) = world.margin_warning(&name, &[params.resolution], params.inflation)
    {
        eprintln!("{w}");
    }
    Ok((name, params))
}

fn warn_if_inadmissible(h: Heuristic, model: CostModel) {
    if let Some(w) = output::text::inadmissible_warning(h, model) {
        eprintln!("{w}");
    }
}

fn plan_query_from(world: &World, a: &QueryArgs) -> Result<PlanQuery> {
    let model = a.cost_model;
    let mut q = match (&a.case, a.start, a.goal) {
        (Some(case), _, _) => {
            let mut q = PlanQuery::for_case(world, case, None, model)?;
            let (name, params) = grid_params(world, &a.grid, Some(&q.grid))?;
            q.grid = name;
            q.params = params;
            q
        }
        (None, Some(start), Some(goal)) => {
            let (name, params) = grid_params(world, &a.grid, None)?;
            PlanQuery::between(start, goal, &name, params, model)
        }
        _ => {
            let known: Vec<&str> = world.cases.iter().map(|c| c.name.as_str()).collect();
            bail!(
                "give --case NAME (known: {}) or --start X,Y --goal X,Y",
                known.join(", ")
            );
        }
    };
    if let Some(h) = a.heuristic {
        q.heuristic = h;
    }
    q.max_steps = a.max_steps;
    if let Some(ignored) = q.set_planner(a.planner)
        && a.heuristic.is_some()
    {
        eprintln!(
            "warning: --heuristic {ignored} is ignored by {}: it plans with {}",
            q.planner, q.heuristic
        );
    }
    q.sensor_range = a.sensor_range;
    q.time_limit = a.time_limit;
    Ok(q)
}

fn plan(world: &World, a: &PlanArgs, timing: bool, text: &mut String) -> Result<ExitCode> {
    let mut q = plan_query_from(world, &a.query)?;
    if q.max_steps.is_some() && q.planner == gridnav::plan::PlannerKind::Offline {
        bail!(
            "--max-steps is the loop guard of the online planners: the offline planner walks its one path (drop --max-steps or give --planner)"
        );
    }
    q.record_expanded = a.out.is_some() || a.ascii;
    let svg = figures_wanted(a.out.as_deref(), a.svg, a.png)?;
    warn_if_inadmissible(q.heuristic, q.model);
    let report = study::plan_query(world, &q)?;
    text.push_str(&output::text::describe_plan(world, &report, timing));
    if a.ascii {
        text.push_str(&output::text::plan_ascii(&report));
    }
    if let Some(dir) = &a.out {
        let out = output::bundles::plan_outputs(world, &report, dir, svg, timing)?;
        write_outputs(out, a.png)?;
        say!(text, "wrote {}", dir.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn run_query_from(world: &World, a: &RunArgs) -> Result<RunQuery> {
    let plan = plan_query_from(world, &a.query)?;
    let mut control = world.control;
    if let Some(k) = a.controller {
        control.kind = k;
    }
    let set = |slot: &mut f64, v: Option<f64>| {
        if let Some(v) = v {
            *slot = v;
        }
    };
    set(&mut control.period, a.period);
    set(&mut control.kp_v, a.kp_v);
    set(&mut control.ki_v, a.ki_v);
    set(&mut control.kp_omega, a.kp_omega);
    set(&mut control.ki_omega, a.ki_omega);
    set(&mut control.waypoint_tolerance, a.waypoint_tolerance);
    set(&mut control.goal_tolerance, a.goal_tolerance);
    control.validate()?;
    let noise = match &a.noise {
        Some(s) => Noise::parse(s, "--noise")?,
        None => world.noise,
    };
    Ok(RunQuery {
        plan,
        mode: a.mode,
        control,
        noise,
        seed: a.seed,
        substeps: a.substeps,
        model: a.model,
        physics: physics_params(world, a, control.period)?,
        collision: a.collisions,
        sensing: a.sensing,
    })
}

/// The world's physical world with `run`'s physics flags applied.
fn physics_params(world: &World, a: &RunArgs, period: f64) -> Result<PhysicsParams> {
    let o = PhysicsOverrides {
        truth: a.truth.as_deref().map(str::parse).transpose()?,
        truth_resolution: a.truth_resolution,
        dt: a.physics_dt,
        localization: a.localization,
        noise: a
            .physics_noise
            .as_deref()
            .map(|n| PhysicsNoise::parse(n, "--physics-noise"))
            .transpose()?,
    };
    Ok(world
        .physics
        .overridden(&o, period, world.finest_resolution())?)
}

/// The world with `run`'s limit flags applied to its robot.
fn with_limits(world: &World, a: &RunArgs) -> Result<World> {
    let mut w = world.clone();
    let l = &mut w.robot.limits;
    if a.no_speed_caps {
        l.max_speed = gridnav::world::LIMIT_CAPS.max_speed;
        l.max_omega = gridnav::world::LIMIT_CAPS.max_omega;
    }
    for (slot, v) in [
        (&mut l.max_speed, a.max_speed),
        (&mut l.max_omega, a.max_omega),
        (&mut l.max_accel, a.max_accel),
        (&mut l.max_alpha, a.max_alpha),
    ] {
        if let Some(v) = v {
            *slot = v;
        }
    }
    if let Some(p) = l.check() {
        bail!(
            "--{} is {}, expected {}",
            p.name.replace('_', "-"),
            p.value,
            p.expected
        );
    }
    Ok(w)
}

fn run_case(world: &World, a: &RunArgs, timing: bool, text: &mut String) -> Result<ExitCode> {
    let limited = with_limits(world, a)?;
    let world = &limited;
    let mut q = run_query_from(world, a)?;
    // The plan's expanded.csv is written with the run's files.
    q.plan.record_expanded = a.out.is_some();
    let svg = figures_wanted(a.out.as_deref(), a.svg, a.png)?;
    warn_if_inadmissible(q.plan.heuristic, q.plan.model);
    let report = study::run_query(world, &q)?;
    text.push_str(&output::text::describe_run(world, &report, timing));
    if let Some(dir) = &a.out {
        let out = output::bundles::run_outputs(world, &report, dir, svg, timing)?;
        write_outputs(out, a.png)?;
        say!(text, "wrote {}", dir.display());
    }
    Ok(ExitCode::SUCCESS)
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

fn scen(a: &ScenArgs, timing: bool, text: &mut String) -> Result<ExitCode> {
    warn_if_inadmissible(a.heuristic, CostModel::Octile);
    let every = usize::try_from(a.every).unwrap_or(usize::MAX);
    let job = study::scen_job(&a.map, &a.scen, every, a.heuristic)?;
    eprint!("{}", output::text::scen_mismatches(&job, 20));
    if let Some(dir) = &a.out {
        output::bundles::scen_outputs(&job, dir, timing)?.write()?;
    }
    text.push_str(&output::text::scen_summary(&job, timing));
    Ok(if job.mismatched() == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn grid(world: &World, a: &GridArgs, text: &mut String) -> Result<ExitCode> {
    let (name, params) = grid_params(world, &a.grid, None)?;
    let g = OccupancyGrid::from_world(world, &params)?;
    text.push_str(&output::text::describe_grid(world, &name, &params, &g));
    if let Some(dir) = &a.out {
        let mut out = Outputs::new();
        out.add_csv(dir.join("grid.csv"), &output::rows::grid_rows(&g))?;
        out.write()?;
        say!(text, "wrote {}", dir.join("grid.csv").display());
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
    let bar = indicatif::ProgressBar::new(study::sweep_runs(world));
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "resolution sweep: {pos}/{len} runs, {eta} left {wide_bar}",
        )
        .map_err(|e| anyhow::anyhow!("progress bar: {e}"))?,
    );
    let job = study::main_job(world, dynamic, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let (main_text, mut out) = gridnav::report::main_job_outputs(world, &job, dir, timing)?;
    text.push_str(&main_text);
    out.add(
        dir.join(gridnav::report::MAIN_MANIFEST),
        manifest.as_bytes().to_vec(),
    );
    if png {
        out.add_pngs()?;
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

/// The sweep `--spec` and the axis flags describe (flags override the
/// spec's keys).
fn sweep_file(a: &SweepArgs) -> Result<gridnav::study::sweep::SweepFile> {
    use gridnav::study::sweep::{Seeds, SweepFile};
    let from_spec = match &a.spec {
        Some(p) => {
            let label = p.display().to_string();
            let t = std::fs::read_to_string(p).with_context(|| format!("{label}: cannot read"))?;
            SweepFile::parse(&t, &label)?
        }
        None => SweepFile::default(),
    };
    let flags = SweepFile {
        cases: a.cases.clone(),
        resolutions: a.resolutions.clone(),
        inflations: a.inflations.clone(),
        inflation_shape: a.inflation_shape.clone(),
        planners: a.planners.clone(),
        heuristics: a.heuristics.clone(),
        modes: a.modes.clone(),
        controllers: a.controllers.clone(),
        kp_v: a.kp_v.clone(),
        ki_v: a.ki_v.clone(),
        kp_omega: a.kp_omega.clone(),
        ki_omega: a.ki_omega.clone(),
        noise: a.noise.clone(),
        physics_noise: a.physics_noise.clone(),
        seeds: a.seeds.as_deref().map(Seeds::parse).transpose()?,
        model: a.model.clone(),
        cost_model: a.cost_model.clone(),
    };
    Ok(from_spec.overridden_by(&flags))
}

/// Whether any flag that describes a sweep (rather than how to run it) is
/// given.
fn axis_flags_given(a: &SweepArgs) -> bool {
    a.spec.is_some()
        || a.cases.is_some()
        || a.resolutions.is_some()
        || a.inflations.is_some()
        || a.inflation_shape.is_some()
        || a.planners.is_some()
        || a.heuristics.is_some()
        || a.modes.is_some()
        || a.controllers.is_some()
        || a.kp_v.is_some()
        || a.ki_v.is_some()
        || a.kp_omega.is_some()
        || a.ki_omega.is_some()
        || a.noise.is_some()
        || a.physics_noise.is_some()
        || a.seeds.is_some()
        || a.model.is_some()
        || a.cost_model.is_some()
        || a.shard.is_some()
}

/// A sweep's progress on standard error (drawn only on a terminal): runs
/// done, failures so far, rate, time left.
fn progress_bar(todo: u64, already: u64) -> Result<indicatif::ProgressBar> {
    let bar = indicatif::ProgressBar::new(todo);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{pos}/{len} runs, {msg} failed, {per_sec}, {eta} left {wide_bar}",
        )
        .map_err(|e| anyhow::anyhow!("progress bar: {e}"))?,
    );
    bar.set_position(already);
    bar.set_message("0");
    Ok(bar)
}

/// Most threads a sweep or tuning runs on.
const MAX_JOBS: usize = 256;

fn sweep(
    world_path: Option<&Path>,
    world: &World,
    a: &SweepArgs,
    timing: bool,
    text: &mut String,
) -> Result<ExitCode> {
    use gridnav::output::rows::sweep_row;
    use gridnav::output::sweep::{Manifest, SweepFolder, parse_shard};
    use gridnav::study::sweep::{run_sweep, shard_indices};
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, std::num::NonZero::get));
    if !(1..=MAX_JOBS).contains(&jobs) {
        bail!("--jobs is {jobs}, expected a thread count from 1 to {MAX_JOBS}");
    }
    let world_arg = world_path.map(|p| p.display().to_string());
    let loaded;
    let mut world = world;
    let (dir, manifest) = if let Some(dir) = &a.resume {
        if axis_flags_given(a) {
            bail!(
                "--resume takes the sweep from {}/sweep.toml: give no --spec, axis or --shard flags with it",
                dir.display()
            );
        }
        let m = Manifest::read(dir)?;
        // The world it was run on, unless --world names it now.
        if world_path.is_none() && !m.world_arg.is_empty() {
            loaded = loaded_world(Path::new(&m.world_arg))?;
            world = &loaded;
        }
        (dir.clone(), m)
    } else {
        let file = sweep_file(a)?;
        let spec = file.resolve(world)?;
        let shard = match &a.shard {
            Some(s) => parse_shard(s)?,
            None => (1, 1),
        };
        let m = Manifest::new(world, &spec, &file, shard, timing, world_arg.as_deref());
        (a.out.clone(), m)
    };
    let spec = manifest.spec.resolve(world)?;
    if a.resume.is_some() {
        let here = Manifest::new(
            world,
            &spec,
            &manifest.spec,
            manifest.shard()?,
            !manifest.no_timing,
            world_arg.as_deref(),
        );
        if here.fingerprint != manifest.fingerprint {
            bail!(
                "{} is a sweep of another world (or another version of it): give the --world it was run on",
                dir.display()
            );
        }
    }
    for w in spec.margin_warnings(world) {
        eprintln!("{w}");
    }
    let timing = !manifest.no_timing;
    let (i, n) = manifest.shard()?;
    let world_arg = (!manifest.world_arg.is_empty()).then_some(manifest.world_arg.as_str());
    let mut folder = SweepFolder::open(&dir, &manifest, a.force, a.resume.is_some())?;
    let already = folder.done;
    let todo = gridnav::output::sweep::shard_len(spec.len(), (i, n));
    let bar = progress_bar(todo, already)?;
    let mut failed = 0u64;
    let t0 = Instant::now();
    run_sweep(
        world,
        &spec,
        shard_indices(spec.len(), i, n).skip(usize::try_from(already).unwrap_or(usize::MAX)),
        jobs,
        |run| sweep_row(world, &spec, world_arg, &run, timing),
        |row| {
            if row.success != Some(true) {
                failed += 1;
                bar.set_message(failed.to_string());
            }
            folder.push(&row)?;
            bar.inc(1);
            Ok(())
        },
    )?;
    bar.finish_and_clear();
    let done = folder.done;
    let table = folder.finish(&spec, world, a.png)?;
    say!(
        text,
        "sweep of {} runs on world {} (shard {i}/{n}: {todo} runs, {} run now{}); wrote {}",
        spec.len(),
        world.name,
        done - already,
        if timing {
            format!(", {:.2} s on {jobs} threads", t0.elapsed().as_secs_f64())
        } else {
            String::new()
        },
        dir.display()
    );
    text.push_str(&table);
    Ok(ExitCode::SUCCESS)
}

fn merge(world: &World, a: &MergeArgs, text: &mut String) -> Result<ExitCode> {
    let table = gridnav::output::sweep::merge(&a.out, &a.dirs, world, a.force, a.png)?;
    say!(
        text,
        "merged {} shard folders into {}",
        a.dirs.len(),
        a.out.display()
    );
    text.push_str(&table);
    Ok(ExitCode::SUCCESS)
}

fn tune(world: &World, a: &TuneArgs, text: &mut String) -> Result<ExitCode> {
    use gridnav::study::sweep::{Seeds, SweepFile};
    let seeds = Seeds::parse(&a.seeds)?;
    let file = SweepFile {
        cases: a.cases.clone(),
        modes: Some(a.modes.clone()),
        controllers: Some(a.controllers.clone()),
        kp_v: Some(a.kp_v.clone()),
        ki_v: Some(a.ki_v.clone()),
        kp_omega: Some(a.kp_omega.clone()),
        ki_omega: Some(a.ki_omega.clone()),
        seeds: Some(seeds),
        model: Some("physics".into()),
        ..SweepFile::default()
    };
    let spec = file.resolve(world)?;
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, std::num::NonZero::get));
    if !(1..=MAX_JOBS).contains(&jobs) {
        bail!("--jobs is {jobs}, expected a thread count from 1 to {MAX_JOBS}");
    }
    let scores = gridnav::study::sweep::tune(world, &spec, jobs)?;
    let rows = gridnav::output::rows::tune_rows(&scores);
    say!(
        text,
        "tuned {} gain settings over {} runs on the physics body of world {} (best first):",
        rows.len(),
        spec.len(),
        world.name
    );
    text.push_str(&gridnav::output::sweep::tune_table(&rows, a.top));
    if let Some(dir) = &a.out {
        let mut out = Outputs::new();
        out.add_csv(dir.join("tune.csv"), &rows)?;
        out.write()?;
        say!(text, "wrote {}", dir.join("tune.csv").display());
    }
    Ok(ExitCode::SUCCESS)
}
