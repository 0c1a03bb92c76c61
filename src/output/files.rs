//! The files each job writes, assembled into one [`Outputs`] set (written
//! all or nothing by [`Outputs::write`]): a plan's, a run's, the heuristic
//! comparison's and the main job's whole tree; and the redrawing of a
//! folder's figures (`gridnav plot`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::text;
use super::{Outputs, figures};
use crate::error::{Error, Result};
use crate::grid::OccupancyGrid;
use crate::plan::PlannerKind;
use crate::study::{MainJob, PlanReport, RunReport};
use crate::world::World;

/// Adds a plan's `path.csv` and `expanded.csv` (and `replans.csv` for a
/// replanning planner) under `dir`.
///
/// # Errors
/// As the rows' serialization.
pub fn add_plan_files(out: &mut Outputs, r: &PlanReport, dir: &Path) -> Result<()> {
    out.add_csv(dir.join("path.csv"), &super::path_rows(r))?;
    out.add_csv(dir.join("expanded.csv"), &super::expanded_rows(r))?;
    if matches!(
        r.query.planner,
        PlannerKind::DStarLite | PlannerKind::ReplanAStar
    ) {
        out.add_csv(dir.join("replans.csv"), &super::replan_rows(r))?;
    }
    Ok(())
}

/// A plan's files under `dir`: `summary.csv`, `path.csv`, `expanded.csv`
/// (and `replans.csv` for a replanning planner); with `svg` the figure and
/// the CSV files it is drawn from.
///
/// # Errors
/// As the rows' and figures' serialization.
pub fn plan_outputs(
    world: &World,
    r: &PlanReport,
    dir: &Path,
    svg: bool,
    timing: bool,
) -> Result<Outputs> {
    let mut out = Outputs::new();
    if svg {
        figures::plan_files(world, r, timing).add_to(&mut out, dir)?;
    } else {
        add_plan_files(&mut out, r, dir)?;
        out.add_csv(
            dir.join("summary.csv"),
            &[super::summary_row(world, r, timing)],
        )?;
    }
    Ok(out)
}

/// A run's files under `dir`: `summary.csv`, `trajectory.csv`,
/// `waypoints.csv` and the plan's; with `svg` the figures and the CSV
/// files they are drawn from.
///
/// # Errors
/// As the rows' and figures' serialization.
pub fn run_outputs(
    world: &World,
    r: &RunReport,
    dir: &Path,
    svg: bool,
    timing: bool,
) -> Result<Outputs> {
    let mut out = Outputs::new();
    if svg {
        figures::run_files(world, r, timing).add_to(&mut out, dir)?;
        if let Some(plan) = &r.plan {
            add_plan_files(&mut out, plan, dir)?;
        }
    } else {
        add_run_files(&mut out, r, dir)?;
        out.add_csv(
            dir.join("summary.csv"),
            &[super::run_summary_row(world, r, timing)],
        )?;
    }
    Ok(out)
}

/// Adds a run's `trajectory.csv` and `waypoints.csv` (and its plan's files
/// for plan-then-drive) under `dir`.
///
/// # Errors
/// As the rows' serialization.
pub fn add_run_files(out: &mut Outputs, r: &RunReport, dir: &Path) -> Result<()> {
    out.add_csv(dir.join("trajectory.csv"), &super::trajectory_rows(r))?;
    out.add_csv(dir.join("waypoints.csv"), &super::waypoint_rows(r))?;
    if let Some(plan) = &r.plan {
        add_plan_files(out, plan, dir)?;
    }
    Ok(())
}

/// The figures of `dir` and every folder below it, redrawn from their CSV
/// files (`gridnav plot`). Symbolic links to folders below `dir` are
/// skipped, not followed (a link to a parent would loop); `dir` itself may
/// be one.
///
/// # Errors
/// [`Error::Io`] for a folder that cannot be read; [`Error::Argument`] when
/// there is no figure data at all; the figures' own errors (every row read
/// is checked, see [`figures::redraw_dir`]).
pub fn redraw_folder(dir: &Path) -> Result<Outputs> {
    let mut dirs = vec![dir.to_path_buf()];
    let mut i = 0;
    while i < dirs.len() {
        let io = |source| Error::Io {
            path: dirs[i].clone(),
            source,
        };
        let mut subs = Vec::new();
        for entry in std::fs::read_dir(&dirs[i]).map_err(io)? {
            let entry = entry.map_err(io)?;
            // The entry's own type: a symbolic link is not a folder here.
            if entry.file_type().map_err(io)?.is_dir() {
                subs.push(entry.path());
            }
        }
        subs.sort();
        dirs.extend(subs);
        i += 1;
    }
    let mut out = Outputs::new();
    for d in &dirs {
        for (path, svg) in figures::redraw_dir(d)? {
            out.add(path, svg.into_bytes());
        }
    }
    if out.paths().count() == 0 {
        return Err(Error::argument(
            "folder",
            dir.display(),
            "a folder with figure data: summary.csv with map.csv (from plan --svg, run --svg or the main job) or heuristics.csv",
        ));
    }
    Ok(out)
}

/// The main job's text and whole file tree under `dir` (see the README):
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
        "Heuristics over {} cases (see heuristics.csv):",
        world.cases.len()
    );
    text.push_str(&text::heuristic_summary(&job.heuristics));
    let mut out = Outputs::new();
    let summary: Vec<_> = job
        .plans
        .iter()
        .map(|r| super::summary_row(world, r, timing))
        .collect();
    out.add_csv(dir.join("summary.csv"), &summary)?;
    let mut plan_files = Vec::new();
    for r in &job.plans {
        let sub: PathBuf = dir.join("plans").join(r.query.label(world));
        let files = figures::plan_files(world, r, timing);
        files.add_to(&mut out, &sub)?;
        plan_files.push(files);
    }
    for preset in &world.grids {
        let g = OccupancyGrid::from_world(world, &preset.params)?;
        out.add_csv(
            dir.join("grids").join(format!("{}.csv", preset.name)),
            &super::grid_rows(&g),
        )?;
    }
    let run_rows: Vec<_> = job
        .runs
        .iter()
        .map(|r| super::run_summary_row(world, r, timing))
        .collect();
    out.add_csv(dir.join("runs.csv"), &run_rows)?;
    let mismatch_rows: Vec<_> = job
        .mismatch_runs(world)
        .map(|r| super::run_summary_row(world, r, timing))
        .collect();
    out.add_csv(dir.join("mismatch.csv"), &mismatch_rows)?;
    let mut run_files = Vec::new();
    for r in &job.runs {
        let sub: PathBuf = dir.join("runs").join(r.query.label(world));
        let files = figures::run_files(world, r, timing);
        files.add_to(&mut out, &sub)?;
        run_files.push(files);
    }
    let hrows: Vec<_> = job
        .heuristics
        .iter()
        .map(|h| super::heuristic_row(world, h, timing))
        .collect();
    out.add_csv(dir.join("heuristics.csv"), &hrows)?;
    let heuristics_svg = super::heuristics_svg(&figures::heuristics_figure(&hrows))?;
    out.add(
        dir.join("heuristics.svg"),
        heuristics_svg.clone().into_bytes(),
    );
    add_heuristic_paths(world, &job.heuristics, &hrows, dir, true, &mut out)?;
    let resolution = super::report::resolution_figures(&run_files)?;
    for (case, svg) in &resolution {
        out.add(
            dir.join(format!("resolution-{case}.svg")),
            svg.clone().into_bytes(),
        );
    }
    let sweep_figures = add_resolution_sweep(world, job, dir, timing, &mut out, text)?;
    let page = super::report::main_job_page(
        world,
        &plan_files,
        &run_files,
        &heuristics_svg,
        &resolution,
        &mismatch_rows,
        &sweep_figures,
    )?;
    out.add(dir.join("index.html"), page.into_bytes());
    Ok((std::mem::take(text), out))
}

/// The heuristic comparison's files under `dir`: `heuristics.csv`, and with
/// `svg` `heuristics.svg`.
///
/// # Errors
/// As the rows' and figures' serialization.
pub fn heuristics_outputs(
    world: &World,
    rows: &[crate::study::HeuristicComparison],
    dir: &Path,
    svg: bool,
    timing: bool,
) -> Result<Outputs> {
    let mut out = Outputs::new();
    let csv: Vec<_> = rows
        .iter()
        .map(|h| super::heuristic_row(world, h, timing))
        .collect();
    if svg {
        let svg = super::heuristics_svg(&figures::heuristics_figure(&csv))?;
        out.add(dir.join("heuristics.svg"), svg.into_bytes());
    }
    out.add_csv(dir.join("heuristics.csv"), &csv)?;
    add_heuristic_paths(world, rows, &csv, dir, svg, &mut out)?;
    Ok(out)
}

/// Adds the heuristic comparison's paths under `dir`:
/// `heuristic-paths.csv`, each grid's `heuristic-map-GRID.csv` and
/// `heuristic-grid-GRID.csv` and, with `svg`, `heuristic-paths.svg` (see
/// [`heuristic_paths_svg_of`]).
///
/// # Errors
/// As the rows' and figures' serialization.
fn add_heuristic_paths(
    world: &World,
    rows: &[crate::study::HeuristicComparison],
    csv: &[super::HeuristicRow],
    dir: &Path,
    svg: bool,
    out: &mut Outputs,
) -> Result<()> {
    let files = figures::heuristic_path_files(world, rows);
    if svg {
        let figure = figures::heuristic_paths_figure(csv, &files);
        out.add(
            dir.join("heuristic-paths.svg"),
            super::heuristic_paths_svg(&figure)?.into_bytes(),
        );
    }
    out.add_csv(dir.join("heuristic-paths.csv"), &files.paths)?;
    for g in &files.grids {
        out.add_csv(
            dir.join(figures::HeuristicGrid::map_file(&g.name)),
            std::slice::from_ref(&g.map),
        )?;
        out.add_csv(
            dir.join(figures::HeuristicGrid::cells_file(&g.name)),
            &g.cells,
        )?;
    }
    Ok(())
}

/// The paths figure of a heuristic comparison (`heuristic-paths.svg`, as
/// the main job writes it beside `heuristics.svg`): a panel per case and
/// heuristic, each case's panels cropped to its paths, inadmissible
/// heuristics' panels outlined and their paths dashed, each panel's cost
/// and its excess over the optimum in its caption.
///
/// # Errors
/// Only if plotters fails to draw into a string.
pub fn heuristic_paths_svg_of(
    world: &World,
    rows: &[crate::study::HeuristicComparison],
) -> Result<String> {
    let csv: Vec<_> = rows
        .iter()
        .map(|h| super::heuristic_row(world, h, false))
        .collect();
    let files = figures::heuristic_path_files(world, rows);
    super::heuristic_paths_svg(&figures::heuristic_paths_figure(&csv, &files))
}

/// A scenario check's `scen.csv` under `dir`.
///
/// # Errors
/// As the rows' serialization.
pub fn scen_outputs(job: &crate::study::ScenJob, dir: &Path, timing: bool) -> Result<Outputs> {
    let mut out = Outputs::new();
    let rows: Vec<_> = job
        .outcomes
        .iter()
        .map(|o| super::scenario_row(o, timing))
        .collect();
    out.add_csv(dir.join("scen.csv"), &rows)?;
    Ok(out)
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
) -> Result<Vec<super::report::Figure>> {
    // What resolution buys: the sweep's files and figures.
    let sweep = &job.resolution_sweep;
    let sweep_rows: Vec<_> = sweep
        .runs
        .iter()
        .map(|r| super::sweep::sweep_row(world, &sweep.spec, None, r, timing))
        .collect();
    out.add_csv(dir.join("sweep").join("runs.csv"), &sweep_rows)?;
    let agg = super::sweep::aggregate(sweep_rows.into_iter().map(Ok), &sweep.spec)?;
    out.add(
        dir.join("sweep").join("aggregate.csv"),
        super::sweep::aggregate_csv(&agg)?,
    );
    let sweep_figures = super::sweep_page::sweep_figures(&agg)?;
    text.push('\n');
    say!(
        text,
        "What resolution buys: every case at {} m, seeds 1 to 3 (see sweep/aggregate.csv):",
        crate::study::SWEEP_RESOLUTIONS
            .map(|r| r.to_string())
            .join(", ")
    );
    text.push_str(&super::sweep::aggregate_table(&agg));
    Ok(sweep_figures)
}
