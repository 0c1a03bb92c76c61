//! The assignment's study: the main job's files and page.

use crate::error::Result;
use crate::grid::OccupancyGrid;
use crate::output::draw::{self, Figure};
use crate::output::page::anim::Drive;
use crate::output::rows::{self, HeuristicRow};
use crate::output::write::Outputs;
use crate::output::{bundles, figures, text};
use crate::plan::Strategy;
use crate::study::{CONTROLLER_SEEDS, MainJob, RunReport};
use crate::world::World;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

pub use self::folder::{MAIN_MANIFEST, check_main_folder, main_manifest};

mod folder;
pub mod page;

/// The main job's text and whole file tree under `dir` (see docs/cli.md):
/// the tables it prints, every plan's and run's files and figures, the
/// CSV files of all of them, the heuristic comparison, the report page.
///
/// # Errors
/// As the rows' and figures' serialization.
pub fn main_job_outputs(
    world: &World,
    job: &MainJob,
    dir: &Path,
    timing: bool,
) -> Result<(String, Outputs)> {
    let seed_rows = seed_rows(world, job, timing);
    let mut text = main_text(world, job, &seed_rows, timing);
    let text = &mut text;
    let mut out = Outputs::new();
    let plan_files = add_plans(world, job, dir, timing, &mut out)?;
    let run_rows: Vec<_> = job
        .runs
        .iter()
        .map(|r| rows::run_summary_row(world, r, timing))
        .collect();
    out.add_csv(dir.join("runs.csv"), &run_rows)?;
    let mismatch_rows: Vec<_> = job
        .mismatch_runs(world)
        .map(|r| rows::run_summary_row(world, r, timing))
        .collect();
    out.add_csv(dir.join("mismatch.csv"), &mismatch_rows)?;
    out.add_csv(dir.join("seeds.csv"), &seed_rows)?;
    let run_files = add_runs(world, &job.runs, &dir.join("runs"), timing, &mut out)?;
    let (hrows, heuristic_figures) = add_heuristics(world, job, dir, timing, &mut out)?;
    let resolution = add_resolution_figures(&run_files, dir, &mut out)?;
    let (sweep_figures, sweep_answer) =
        add_resolution_sweep(world, job, dir, timing, &mut out, text)?;
    let q = add_questions(world, job, dir, timing, &mut out, text)?;
    let lessons = add_lessons(job, dir, timing, &mut out, text)?;
    let mismatch_figure = mismatch_figure(&mismatch_rows, dir, &mut out)?;
    let d = drives(world, job, &run_files, &q);
    let page = page::main_job_page(&page::MainPage {
        world,
        plans: &plan_files,
        runs: &d.runs,
        heuristics: &hrows,
        heuristic_figures,
        resolution: &resolution,
        mismatch: &mismatch_rows,
        mismatch_figure,
        seeds: &seed_rows,
        lessons: lesson_page(job, lessons.as_ref()),
        controllers: &q.controllers,
        controllers_figure: q.controllers_figure.clone(),
        off_cell: (d.off_cell, job.off_cell.tried),
        controller_drives: &d.controllers,
        noise_off_drives: &d.noise_off,
        dynamic: job
            .dynamic
            .as_ref()
            .map(|w| (&w.world, d.dynamic.as_slice())),
        sweep: &sweep_figures,
        sweep_answer,
    })?;
    out.add(dir.join("index.html"), page.into_bytes());
    Ok((std::mem::take(text), out))
}

/// The plans' `summary.csv` and `plans/` (a folder a plan), and each grid
/// preset's `grids/NAME.csv`: the plans' files, for the page.
fn add_plans(
    world: &World,
    job: &MainJob,
    dir: &Path,
    timing: bool,
    out: &mut Outputs,
) -> Result<Vec<bundles::PlanFiles>> {
    let summary: Vec<_> = job
        .plans
        .iter()
        .map(|r| rows::summary_row(world, r, timing))
        .collect();
    out.add_csv(dir.join("summary.csv"), &summary)?;
    let mut plan_files = Vec::new();
    for r in &job.plans {
        let sub: PathBuf = dir.join("plans").join(r.query.label(world));
        let files = bundles::plan_files(world, r, timing);
        files.add_to(out, &sub)?;
        plan_files.push(files);
    }
    for preset in &world.grids {
        let g = OccupancyGrid::from_world(world, &preset.params)?;
        out.add_csv(
            dir.join("grids").join(format!("{}.csv", preset.name)),
            &rows::grid_rows(&g),
        )?;
    }
    Ok(plan_files)
}

/// The coarse-against-fine figures (see [`page::resolution_figures`]), each
/// as `resolution-CASE.svg`: the case and SVG of each.
fn add_resolution_figures(
    run_files: &[bundles::RunFiles],
    dir: &Path,
    out: &mut Outputs,
) -> Result<Vec<(String, String)>> {
    let resolution = page::resolution_figures(run_files)?;
    for (case, svg) in &resolution {
        out.add(
            dir.join(format!("resolution-{case}.svg")),
            svg.clone().into_bytes(),
        );
    }
    Ok(resolution)
}

/// The heuristic comparison's `heuristics.csv`, its figure and the paths'
/// figure: the rows and the page's figures.
fn add_heuristics(
    world: &World,
    job: &MainJob,
    dir: &Path,
    timing: bool,
    out: &mut Outputs,
) -> Result<(Vec<HeuristicRow>, Vec<Figure>)> {
    let hrows: Vec<_> = job
        .heuristics
        .iter()
        .map(|h| rows::heuristic_row(world, h, timing))
        .collect();
    out.add_csv(dir.join("heuristics.csv"), &hrows)?;
    let heuristics_svg = draw::heuristics_svg(&figures::heuristics_figure(&hrows))?;
    out.add(
        dir.join("heuristics.svg"),
        heuristics_svg.clone().into_bytes(),
    );
    let paths_svg = bundles::add_heuristic_paths(world, &job.heuristics, &hrows, dir, true, out)?;
    let figures = std::iter::once(Figure::new(
        "Per case and heuristic: the cost above the optimum (top) and the cells expanded on a log axis (bottom); inadmissible heuristics' bars outlined.",
        heuristics_svg,
    ))
    .chain(paths_svg.map(|svg| {
        Figure::new(
            "Each heuristic's path per case (the write-up's table): an inadmissible heuristic's panel outlined and its path dashed, its cost against the optimum in the caption.",
            svg,
        )
    }))
    .collect();
    Ok((hrows, figures))
}

/// `seeds.csv`'s rows: each headline drive (the main runs, then the
/// odometry drives) at its first seed, then at every other seed.
fn seed_rows(world: &World, job: &MainJob, timing: bool) -> Vec<rows::RunSummaryRow> {
    let more = (CONTROLLER_SEEDS.end() - CONTROLLER_SEEDS.start()) as usize;
    job.runs
        .iter()
        .chain(&job.odometry)
        .zip(job.seeded.chunks(more.max(1)))
        .flat_map(|(first, rest)| std::iter::once(first).chain(rest))
        .map(|r| rows::run_summary_row(world, r, timing))
        .collect()
}

/// The main job's printed text before its sweep and questions: the plans,
/// the drives and the heuristics.
fn main_text(world: &World, job: &MainJob, seeds: &[rows::RunSummaryRow], timing: bool) -> String {
    let mut text = String::new();
    let text = &mut text;
    say!(
        text,
        "gridnav main job on world {} ({})",
        world.name,
        world.source
    );
    say!(
        text,
        "Offline and online A* (course cost model, Chebyshev heuristic):"
    );
    text.push_str(&text::plan_table(world, &job.plans, timing));
    text.push('\n');
    say!(
        text,
        "Driven by the {} controller on the rapier2d body, the noisy kinematic unicycle beside it (see runs.csv):",
        world.control.kind.as_str().to_uppercase()
    );
    text.push_str(&text::run_table(world, &job.runs, timing));
    text.push('\n');
    say!(
        text,
        "The same drives and the odometry-steered ones over seeds {} to {}: the first seed's (the one above) beside the medians [95 % intervals] (see seeds.csv):",
        CONTROLLER_SEEDS.start(),
        CONTROLLER_SEEDS.end()
    );
    text.push_str(&page::seeds_table(&seeds.iter().collect::<Vec<_>>(), "", true).text());
    text.push('\n');
    say!(
        text,
        "Heuristics over {} cases (see heuristics.csv):",
        world.cases.len()
    );
    text.push_str(&text::heuristic_summary(&job.heuristics));
    std::mem::take(text)
}

/// Question 12's model-mismatch figure, `mismatch.svg`.
fn mismatch_figure(
    mismatch_rows: &[rows::RunSummaryRow],
    dir: &Path,
    out: &mut Outputs,
) -> Result<draw::Figure> {
    let mismatch_figure = scatter_figure(
        mismatch_rows,
        "model mismatch: the reference's mean distance from the body's path against the replayed commands' final gap",
        "reference from the body's path, mean (m)",
        "replayed commands' final gap (m)",
        |r| {
            Some((
                r.divergence_spatial_mean?,
                r.mismatch_final?,
                if r.on_odometry() {
                    "steered by odometry, truth noise on".to_string()
                } else {
                    format!("truth noise {}", if r.truth_quiet() { "off" } else { "on" })
                },
            ))
        },
    )?;
    out.add(
        dir.join("mismatch.svg"),
        mismatch_figure.svg.clone().into_bytes(),
    );
    Ok(mismatch_figure)
}

/// The page's drives: the main runs', the dynamic world's and the off-cell
/// example's.
fn drives<'a>(
    world: &World,
    job: &MainJob,
    run_files: &'a [bundles::RunFiles],
    q: &'a Questions,
) -> PageDrives<'a> {
    let of = |fs: &'a [bundles::RunFiles], rs: &[RunReport]| -> Vec<Drive<'a>> {
        fs.iter()
            .zip(rs)
            .map(|(f, r)| drive_of(world, f, r))
            .collect()
    };
    let drives: Vec<Drive> = run_files
        .iter()
        .zip(&job.runs)
        .zip(&q.main_static_cells)
        .map(|((f, r), cells)| Drive {
            cells: cells.as_deref(),
            ..drive_of(world, f, r)
        })
        .collect();
    let dynamic_drives: Vec<Drive> = match (&job.dynamic, &q.dynamic) {
        (Some(d), Some(fs)) => fs
            .iter()
            .zip(&d.runs)
            .zip(&q.static_cells)
            .map(|((f, r), cells)| Drive {
                cells: cells.as_deref(),
                ..drive_of(&d.world, f, r)
            })
            .collect(),
        _ => Vec::new(),
    };
    let off_cell = match (&job.off_cell.run, &q.off_cell) {
        (Some(r), Some(f)) => Some(drive_of(world, f, r)),
        _ => None,
    };
    PageDrives {
        runs: drives,
        dynamic: dynamic_drives,
        off_cell,
        controllers: q
            .controller_files
            .iter()
            .zip(job.controllers.iter().filter(|r| MainJob::played(r)))
            .map(|(f, r)| drive_of(world, f, r))
            .collect(),
        noise_off: of(&q.noise_off_files, &job.noise_off),
    }
}

/// The page's drives, by what they answer.
struct PageDrives<'a> {
    /// The main runs'.
    runs: Vec<Drive<'a>>,
    /// The dynamic world's.
    dynamic: Vec<Drive<'a>>,
    /// Question 10's example.
    off_cell: Option<Drive<'a>>,
    /// Question 9's table's.
    controllers: Vec<Drive<'a>>,
    /// The offline drives with the truth's noise off.
    noise_off: Vec<Drive<'a>>,
}

/// A run's drive for the page's players: its robot's radius, and the
/// square its planner senses at each decision (the 8 neighbours for the
/// online A*s, the sensor range for the replanners).
fn drive_of<'a>(world: &World, files: &'a bundles::RunFiles, r: &RunReport) -> Drive<'a> {
    let res = r.grid.resolution();
    let sensed = match r.query.plan.planner.strategy() {
        Strategy::Offline(_) => 0,
        Strategy::Online(_) => 1,
        Strategy::Sensing(_) => {
            let range = r.query.plan.sensor_range.unwrap_or(res);
            ((range / res).ceil() as u32).max(1)
        }
    };
    Drive {
        files,
        radius: world.robot.radius,
        sensed,
        cells: None,
    }
}

/// The cells of `world`'s obstacles that no event changes, on `r`'s
/// planning grid (`None` in a static world): the map a player draws under
/// the changing obstacles.
///
/// # Errors
/// As [`OccupancyGrid::from_world`].
fn static_cells(world: &World, r: &RunReport) -> Result<Option<Vec<rows::GridCellRow>>> {
    if world.events.is_empty() {
        return Ok(None);
    }
    let mut fixed = world.clone();
    let changing: Vec<usize> = world.events.iter().map(|e| e.obstacle).collect();
    fixed.obstacles = world
        .obstacles
        .iter()
        .enumerate()
        .filter(|(i, _)| !changing.contains(i))
        .map(|(_, o)| o.clone())
        .collect();
    fixed.events.clear();
    let g = OccupancyGrid::from_world(&fixed, &r.query.plan.params)?;
    Ok(Some(rows::grid_rows(&g)))
}

/// Each run's files (CSVs and figures) under `dir`, a folder per run.
fn add_runs(
    world: &World,
    runs: &[RunReport],
    dir: &Path,
    timing: bool,
    out: &mut Outputs,
) -> Result<Vec<bundles::RunFiles>> {
    add_runs_named(world, runs, dir, timing, out, |r| r.query.label(world))
}

/// [`add_runs`] with each run's folder named by `name`.
fn add_runs_named(
    world: &World,
    runs: &[RunReport],
    dir: &Path,
    timing: bool,
    out: &mut Outputs,
    name: impl Fn(&RunReport) -> String,
) -> Result<Vec<bundles::RunFiles>> {
    let mut run_files = Vec::new();
    for r in runs {
        let files = bundles::run_files(world, r, timing);
        files.add_to(out, &dir.join(name(r)))?;
        run_files.push(files);
    }
    Ok(run_files)
}

/// A scatter figure of `rows`, a point per row that `point` gives
/// (x, y, label).
fn scatter_figure<R>(
    rows: &[R],
    title: &str,
    x_label: &str,
    y_label: &str,
    point: impl Fn(&R) -> Option<(f64, f64, String)>,
) -> Result<draw::Figure> {
    let f = figures::ScatterFigure {
        title: title.into(),
        x_label: x_label.into(),
        y_label: y_label.into(),
        points: rows
            .iter()
            .filter_map(|r| point(r).map(|(x, y, label)| figures::ScatterPoint { label, x, y }))
            .collect(),
    };
    Ok(draw::Figure::new(
        format!("{title}: a point per case."),
        draw::scatter_svg(&f)?,
    ))
}

/// The files of questions 9, 10 and 12 beyond the main runs.
struct Questions {
    /// `controllers.csv`'s rows.
    controllers: Vec<rows::RunSummaryRow>,
    /// `controllers.svg`.
    controllers_figure: draw::Figure,
    /// The off-cell example's files.
    off_cell: Option<bundles::RunFiles>,
    /// The dynamic world's runs' files.
    dynamic: Option<Vec<bundles::RunFiles>>,
    /// The dynamic world's runs' unchanging cells (see [`static_cells`]).
    static_cells: Vec<Option<Vec<rows::GridCellRow>>>,
    /// The main runs' unchanging cells, when the world's obstacles change.
    main_static_cells: Vec<Option<Vec<rows::GridCellRow>>>,
    /// Question 9's table's runs' files, for the page's players only.
    controller_files: Vec<bundles::RunFiles>,
    /// The drives with the truth's noise off, likewise.
    noise_off_files: Vec<bundles::RunFiles>,
}

/// The files of `runs`, kept in memory.
fn files_of(world: &World, runs: &[RunReport], timing: bool) -> Vec<bundles::RunFiles> {
    runs.iter()
        .map(|r| bundles::run_files(world, r, timing))
        .collect()
}

/// The lessons' part of the page, when the job has them.
fn lesson_page<'a>(
    job: &'a MainJob,
    files: Option<&'a LessonFiles>,
) -> Option<page::LessonPage<'a>> {
    let (l, f) = job.lessons.as_ref().zip(files)?;
    Some(page::LessonPage {
        trap_world: &l.trap_world,
        trap: f
            .trap
            .iter()
            .zip(&l.trap)
            .map(|(f, r)| drive_of(&l.trap_world, f, r))
            .collect(),
        heuristics_world: &l.heuristics_world,
        heuristics: f.heuristics.clone(),
        heuristic_figures: f.figures.clone(),
    })
}

/// The lessons' files (ds1's main job): the trap's runs and the
/// ds1-heuristics comparison.
struct LessonFiles {
    /// The trap's runs' files.
    trap: Vec<bundles::RunFiles>,
    /// ds1-heuristics' rows.
    heuristics: Vec<rows::HeuristicRow>,
    /// Its figures: the bars and the paths.
    figures: Vec<draw::Figure>,
}

/// The ds1-heuristics comparison's figures, from its files `h` under
/// `hdir`: the bars and the paths, captioned.
fn lesson_heuristic_figures(h: &Outputs, hdir: &Path) -> Vec<draw::Figure> {
    let svg = |name: &str| {
        h.bytes(&hdir.join(name))
            .map(|b| String::from_utf8_lossy(b).into_owned())
    };
    [
        ("heuristics.svg", "On ds1-heuristics: the cost above the optimum (top) and the cells expanded (bottom) per case and heuristic."),
        ("heuristic-paths.svg", "On ds1-heuristics: each heuristic's path per case, an inadmissible heuristic's panel outlined and its path dashed."),
    ]
    .iter()
    .filter_map(|(name, caption)| svg(name).map(|s| draw::Figure::new(*caption, s)))
    .collect()
}

/// The lessons' `trap.csv` and `trap/` (a folder a drive, named by its
/// label and cost model), and `ds1-heuristics/` (what `gridnav
/// heuristics --out` writes), with their printed tables.
fn add_lessons(
    job: &MainJob,
    dir: &Path,
    timing: bool,
    out: &mut Outputs,
    text: &mut String,
) -> Result<Option<LessonFiles>> {
    let Some(l) = &job.lessons else {
        return Ok(None);
    };
    let w = &l.trap_world;
    let rows: Vec<_> = l
        .trap
        .iter()
        .map(|r| rows::run_summary_row(w, r, timing))
        .collect();
    out.add_csv(dir.join("trap.csv"), &rows)?;
    // Two of its drives differ only in the cost model: it names them too.
    let trap = add_runs_named(w, &l.trap, &dir.join("trap"), timing, out, |r| {
        format!("{}~{}", r.query.label(w), r.query.plan.model.as_str())
    })?;
    text.push('\n');
    say!(
        text,
        "Question 12, the never-revisit trap: {}'s {} case planned while driving (see trap.csv):",
        w.name,
        crate::study::TRAP_CASE
    );
    text.push_str(&page::trap_table(&rows.iter().collect::<Vec<_>>()).text());
    let hw = &l.heuristics_world;
    let hdir = dir.join(&hw.name);
    let h = bundles::heuristics_outputs(hw, &l.heuristics, &hdir, true, timing)?;
    let figures = lesson_heuristic_figures(&h, &hdir);
    out.extend(h);
    let heuristics: Vec<_> = l
        .heuristics
        .iter()
        .map(|r| rows::heuristic_row(hw, r, timing))
        .collect();
    text.push('\n');
    say!(
        text,
        "Question 2 on {}, where an over-estimate costs (see {}/heuristics.csv):",
        hw.name,
        hw.name
    );
    text.push_str(&text::heuristic_summary(&l.heuristics));
    Ok(Some(LessonFiles {
        trap,
        heuristics,
        figures,
    }))
}

/// Question 9's `controllers.csv`, `controllers.svg` and printed Table 1.
fn add_controllers(
    world: &World,
    job: &MainJob,
    dir: &Path,
    timing: bool,
    out: &mut Outputs,
    text: &mut String,
) -> Result<(Vec<rows::RunSummaryRow>, draw::Figure)> {
    let controllers: Vec<_> = job
        .controllers
        .iter()
        .map(|r| rows::run_summary_row(world, r, timing))
        .collect();
    out.add_csv(dir.join("controllers.csv"), &controllers)?;
    let controllers_figure = scatter_figure(
        &controllers,
        "question 9: P, PI and the course's PI, noise on and off: time to goal against tracking error",
        "time to goal (s)",
        "cross-track RMS (m)",
        |r| {
            Some((
                r.time_to_goal?,
                r.cross_track_rms,
                format!(
                    "{}, noise {}",
                    r.controller.to_uppercase(),
                    if r.quiet() { "off" } else { "on" }
                ),
            ))
        },
    )?;
    out.add(
        dir.join("controllers.svg"),
        controllers_figure.svg.clone().into_bytes(),
    );
    text.push('\n');
    say!(
        text,
        "Question 9, Table 1: P, PI and the course's PI, the noise off and on over seeds {} to {} (means, 95 % intervals; see controllers.csv):",
        CONTROLLER_SEEDS.start(),
        CONTROLLER_SEEDS.end()
    );
    text.push_str(&page::controllers_table(&controllers).text());
    Ok((controllers, controllers_figure))
}

/// Question 10's off-cell example `r` under `off-cell/`, and its printed
/// line: its files.
fn add_off_cell(
    world: &World,
    r: &RunReport,
    dir: &Path,
    timing: bool,
    out: &mut Outputs,
    text: &mut String,
) -> Result<bundles::RunFiles> {
    let f = bundles::run_files(world, r, timing);
    f.add_to(out, &dir.join("off-cell").join(r.query.label(world)))?;
    say!(
        text,
        "\nQuestion 10, a robot landing in another cell: {} seed {}, {} off-cell legs (see off-cell/)",
        r.query.plan.case,
        r.query.seed,
        r.drive.off_cell
    );
    Ok(f)
}

/// Question 12's changing obstacles: `dynamic.csv`, `dynamic/` (a folder a
/// drive) and the printed table; the drives' files.
fn add_dynamic(
    d: &crate::study::DynamicStudy,
    dir: &Path,
    timing: bool,
    out: &mut Outputs,
    text: &mut String,
) -> Result<Vec<bundles::RunFiles>> {
    let rows: Vec<_> = d
        .runs
        .iter()
        .map(|r| rows::run_summary_row(&d.world, r, timing))
        .collect();
    out.add_csv(dir.join("dynamic.csv"), &rows)?;
    text.push('\n');
    say!(
        text,
        "Question 12, changing obstacles in {} (see dynamic.csv):",
        d.world.name
    );
    text.push_str(&text::run_table(&d.world, &d.runs, timing));
    add_runs(&d.world, &d.runs, &dir.join("dynamic"), timing, out)
}

/// Question 9's `controllers.csv` and `controllers.svg`, question 10's
/// `off-cell/`, question 12's `dynamic.csv` and `dynamic/`.
fn add_questions(
    world: &World,
    job: &MainJob,
    dir: &Path,
    timing: bool,
    out: &mut Outputs,
    text: &mut String,
) -> Result<Questions> {
    let (controllers, controllers_figure) = add_controllers(world, job, dir, timing, out, text)?;
    let off_cell = match &job.off_cell.run {
        Some(r) => Some(add_off_cell(world, r, dir, timing, out, text)?),
        None => None,
    };
    let dynamic = match &job.dynamic {
        Some(d) => Some(add_dynamic(d, dir, timing, out, text)?),
        None => None,
    };
    let static_cells = match &job.dynamic {
        Some(d) => d
            .runs
            .iter()
            .map(|r| static_cells(&d.world, r))
            .collect::<Result<Vec<_>>>()?,
        None => Vec::new(),
    };
    Ok(Questions {
        controllers,
        controllers_figure,
        off_cell,
        dynamic,
        static_cells,
        main_static_cells: job
            .runs
            .iter()
            .map(|r| self::static_cells(world, r))
            .collect::<Result<Vec<_>>>()?,
        controller_files: job
            .controllers
            .iter()
            .filter(|r| MainJob::played(r))
            .map(|r| bundles::run_files(world, r, timing))
            .collect(),
        noise_off_files: files_of(world, &job.noise_off, timing),
    })
}

/// The main job's resolution sweep: its files under `dir/sweep/`, its table
/// in `text`; returns its figures for the page.
fn add_resolution_sweep(
    world: &World,
    job: &MainJob,
    dir: &Path,
    timing: bool,
    out: &mut Outputs,
    text: &mut String,
) -> Result<(Vec<draw::Figure>, String)> {
    // What resolution buys: the sweep's files and figures.
    let sweep = &job.resolution_sweep;
    let sweep_rows: Vec<_> = sweep
        .runs
        .iter()
        .map(|r| rows::sweep_row(world, &sweep.spec, None, r, timing))
        .collect();
    out.add_csv(dir.join("sweep").join("runs.csv"), &sweep_rows)?;
    let answer = resolution_findings(&sweep.spec, &sweep_rows);
    let agg = crate::output::sweep::aggregate(sweep_rows.into_iter().map(Ok), &sweep.spec)?;
    out.add(
        dir.join("sweep").join("aggregate.csv"),
        crate::output::sweep::aggregate_csv(&agg)?,
    );
    let sweep_figures = bundles::sweep_figures(&agg)?;
    text.push('\n');
    say!(
        text,
        "What resolution buys: {answer} (see sweep/aggregate.csv):"
    );
    text.push_str(&crate::output::sweep::aggregate_table(
        &agg,
        world.robot.radius,
    ));
    for f in &sweep_figures {
        out.add(dir.join("sweep").join(&f.href), f.svg.clone().into_bytes());
    }
    Ok((sweep_figures, answer))
}

/// The resolution study's finding, from its rows: for each planner and
/// mode over all cases, the success at each resolution and where it stops
/// rising, what each halving of the cell side costs in planning (the
/// median factor on cells expanded and on search memory) and what it buys
/// in time to goal and clearance (medians at the coarsest and finest
/// resolutions), and the failures by cause.
fn resolution_findings(spec: &crate::study::sweep::SweepSpec, rows: &[rows::SweepRow]) -> String {
    let mut resolutions: Vec<f64> = rows.iter().map(|r| r.resolution).collect();
    resolutions.sort_by(|a, b| b.total_cmp(a));
    resolutions.dedup();
    let inflation = spec
        .inflations
        .iter()
        .flatten()
        .map(|&i| crate::error::shown(i))
        .collect::<Vec<_>>()
        .join(", ");
    let mut parts = vec![format!(
        "every case at {} m with the inflation held at {inflation} m ({}), seeds {} to {} ({} runs)",
        resolutions
            .iter()
            .map(|&r| crate::error::shown(r))
            .collect::<Vec<_>>()
            .join(", "),
        spec.inflation_shape,
        crate::study::SWEEP_SEEDS.start(),
        crate::study::SWEEP_SEEDS.end(),
        rows.len()
    )];
    for (planner, mode) in crate::study::SWEEP_DRIVES {
        let d = SweepDrive {
            rows,
            planner: planner.as_str(),
            mode: mode.as_str(),
        };
        parts.push(format!(
            "{planner} {mode}: {}",
            drive_finding(d, &resolutions)
        ));
    }
    parts.join(". ")
}

/// The median of the finite values of `v`, the mean of the middle two when
/// their number is even; `None` without any.
fn finite_median(mut v: Vec<f64>) -> Option<f64> {
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    (!v.is_empty()).then(|| {
        let m = v.len() / 2;
        if v.len() % 2 == 1 {
            v[m]
        } else {
            f64::midpoint(v[m - 1], v[m])
        }
    })
}

/// One planner and mode's rows of the resolution sweep.
#[derive(Clone, Copy)]
struct SweepDrive<'r> {
    /// Every row of the sweep.
    rows: &'r [rows::SweepRow],
    /// The planner's name.
    planner: &'r str,
    /// The drive mode's name.
    mode: &'r str,
}

impl<'r> SweepDrive<'r> {
    /// Its rows at the resolution `res`, m.
    fn at(self, res: f64) -> impl Iterator<Item = &'r rows::SweepRow> {
        self.rows.iter().filter(move |r| {
            r.planner == self.planner && r.mode == self.mode && r.resolution.total_cmp(&res).is_eq()
        })
    }

    /// Its successes and its runs at the resolution `res`, m.
    fn rate(self, res: f64) -> (usize, usize) {
        self.at(res).fold((0usize, 0usize), |(ok, n), r| {
            (ok + usize::from(r.success == Some(true)), n + 1)
        })
    }

    /// Its share of successes at the resolution `res`, m (0 without runs).
    fn share(self, res: f64) -> f64 {
        let (ok, n) = self.rate(res);
        if n == 0 { 0.0 } else { ok as f64 / n as f64 }
    }

    /// The median of `get` over its rows at the resolution `res`, m.
    fn median(self, res: f64, get: &dyn Fn(&rows::SweepRow) -> Option<f64>) -> Option<f64> {
        finite_median(self.at(res).filter_map(get).collect())
    }
}

/// One drive's sentence of the resolution finding (after its name), over
/// `resolutions`, m, coarsest first: success at each, where it stops
/// rising, what each halving costs and buys, and the failures by cause.
fn drive_finding(d: SweepDrive, resolutions: &[f64]) -> String {
    let rates: Vec<String> = resolutions
        .iter()
        .map(|&res| {
            let (ok, n) = d.rate(res);
            format!("{ok}/{n} at {} m", crate::error::shown(res))
        })
        .collect();
    let expanded = halving_factor(d, resolutions, &|r| {
        Some(r.expanded as f64).filter(|&e| e > 0.0)
    });
    let memory = halving_factor(d, resolutions, &|r| r.search_bytes.map(|b| b as f64));
    let times = |x: Option<f64>| {
        x.map_or("-".into(), |x| {
            format!("x{}", crate::output::write::decimals(x, 2))
        })
    };
    format!(
        "success {}; it stops rising at {}; each halving of the cell side multiplies the cells expanded by {} and the search memory by {}, and takes the median time to goal from {} s and the body's median clearance from {} m (coarsest -> finest); failures: {}",
        rates.join(", "),
        plateau(d, resolutions).map_or("-".into(), |r| format!("{} m", crate::error::shown(r))),
        times(expanded),
        times(memory),
        ends(d, resolutions, &|r| r.time_to_goal, 1),
        ends(d, resolutions, &|r| r.min_clearance, 3),
        failure_causes(d)
    )
}

/// Where success stops rising: the coarsest of `resolutions`, m (coarsest
/// first), from which no finer one succeeds more often.
fn plateau(d: SweepDrive, resolutions: &[f64]) -> Option<f64> {
    resolutions
        .iter()
        .enumerate()
        .find(|(i, res)| {
            resolutions[i + 1..]
                .iter()
                .all(|&f| d.share(f) <= d.share(**res) + 1e-12)
        })
        .map(|(_, &r)| r)
}

/// What each halving of the cell side multiplies `get` by: the median
/// ratio of the medians of neighbouring `resolutions`, per halving.
fn halving_factor(
    d: SweepDrive,
    resolutions: &[f64],
    get: &dyn Fn(&rows::SweepRow) -> Option<f64>,
) -> Option<f64> {
    let meds: Vec<Option<f64>> = resolutions.iter().map(|&res| d.median(res, get)).collect();
    let ratios: Vec<f64> = meds
        .windows(2)
        .zip(resolutions.windows(2))
        .filter_map(|(m, r)| Some((m[1]? / m[0]?).powf(1.0 / (r[0] / r[1]).log2())))
        .filter(|x| x.is_finite())
        .collect();
    finite_median(ratios)
}

/// The medians of `get` at the coarsest and the finest of `resolutions`,
/// to `decimals`, as "coarse -> fine" ("-" without both).
fn ends(
    d: SweepDrive,
    resolutions: &[f64],
    get: &dyn Fn(&rows::SweepRow) -> Option<f64>,
    decimals: usize,
) -> String {
    let at = |r: Option<&f64>| r.and_then(|&r| d.median(r, get));
    match (at(resolutions.first()), at(resolutions.last())) {
        (Some(c), Some(f)) => {
            format!(
                "{} -> {}",
                crate::output::write::decimals(c, decimals),
                crate::output::write::decimals(f, decimals)
            )
        }
        _ => "-".into(),
    }
}

/// The drive's failures over every resolution by cause, as "count cause,
/// ..." in the order first met ("none" without any).
fn failure_causes(d: SweepDrive) -> String {
    let mut causes: Vec<(String, usize)> = Vec::new();
    for r in d
        .rows
        .iter()
        .filter(|r| r.planner == d.planner && r.mode == d.mode && r.success != Some(true))
    {
        let cause = match (&r.outcome[..], &r.stuck_cause) {
            ("stuck", Some(c)) => format!("stuck ({c})"),
            ("reached", _) => "reached with a collision".into(),
            (o, _) => o.to_string(),
        };
        match causes.iter_mut().find(|(c, _)| *c == cause) {
            Some((_, n)) => *n += 1,
            None => causes.push((cause, 1)),
        }
    }
    if causes.is_empty() {
        "none".to_string()
    } else {
        causes
            .iter()
            .map(|(c, n)| format!("{n} {c}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}
