//! The files each job writes, assembled into one [`Outputs`] set (written
//! all or nothing by [`Outputs::write`]): a plan's, a run's, the heuristic
//! comparison's and the main job's whole tree; and the redrawing of a
//! folder's figures (`gridnav plot`).

use crate::error::Result;
use crate::output::figures::{self};
use crate::output::rows::collision_rows;
use crate::output::write::Outputs;
use crate::study::{PlanReport, RunReport};
use crate::world::World;
use std::path::Path;

pub use self::files::{PlanFiles, RunFiles, plan_files, run_files};
pub use self::sweep::{figure_name, series_label, sweep_figures};

mod files;
mod sweep;

/// Adds a plan's `path.csv` and `expanded.csv` (and `replans.csv` for a
/// replanning planner) under `dir`.
///
/// # Errors
/// As the rows' serialization.
pub fn add_plan_files(out: &mut Outputs, r: &PlanReport, dir: &Path) -> Result<()> {
    out.add_csv(dir.join("path.csv"), &crate::output::rows::path_rows(r))?;
    out.add_csv(
        dir.join("expanded.csv"),
        &crate::output::rows::expanded_rows(r),
    )?;
    if r.query.planner.senses() {
        out.add_csv(
            dir.join("replans.csv"),
            &crate::output::rows::replan_rows(r),
        )?;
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
        plan_files(world, r, timing).add_to(&mut out, dir)?;
    } else {
        add_plan_files(&mut out, r, dir)?;
        out.add_csv(
            dir.join("summary.csv"),
            &[crate::output::rows::summary_row(world, r, timing)],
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
        run_files(world, r, timing).add_to(&mut out, dir)?;
        if let Some(plan) = &r.plan {
            add_plan_files(&mut out, plan, dir)?;
        }
    } else {
        add_run_files(&mut out, r, dir)?;
        out.add_csv(
            dir.join("summary.csv"),
            &[crate::output::rows::run_summary_row(world, r, timing)],
        )?;
        if r.contacts.is_some() {
            out.add_csv(dir.join("collisions.csv"), &collision_rows(world, r))?;
        }
    }
    Ok(out)
}

/// Adds a run's `trajectory.csv` and `waypoints.csv` (and its plan's files
/// for plan-then-drive) under `dir`.
///
/// # Errors
/// As the rows' serialization.
pub fn add_run_files(out: &mut Outputs, r: &RunReport, dir: &Path) -> Result<()> {
    out.add_csv(
        dir.join("trajectory.csv"),
        &crate::output::rows::trajectory_rows(r),
    )?;
    out.add_csv(
        dir.join("waypoints.csv"),
        &crate::output::rows::waypoint_rows(r),
    )?;
    if let Some(plan) = &r.plan {
        add_plan_files(out, plan, dir)?;
    }
    Ok(())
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
        .map(|h| crate::output::rows::heuristic_row(world, h, timing))
        .collect();
    if svg {
        let svg = crate::output::draw::heuristics_svg(&figures::heuristics_figure(&csv))?;
        out.add(dir.join("heuristics.svg"), svg.into_bytes());
    }
    out.add_csv(dir.join("heuristics.csv"), &csv)?;
    add_heuristic_paths(world, rows, &csv, dir, svg, &mut out)?;
    Ok(out)
}

/// Adds the heuristic comparison's paths under `dir`:
/// `heuristic-paths.csv`, each grid's `heuristic-map-GRID.csv` and
/// `heuristic-grid-GRID.csv` and, with `svg`, `heuristic-paths.svg` (see
/// [`heuristic_paths_svg_of`]); returns the figure's SVG.
///
/// # Errors
/// As the rows' and figures' serialization.
pub fn add_heuristic_paths(
    world: &World,
    rows: &[crate::study::HeuristicComparison],
    csv: &[crate::output::rows::HeuristicRow],
    dir: &Path,
    svg: bool,
    out: &mut Outputs,
) -> Result<Option<String>> {
    let files = figures::heuristic_path_files(world, rows);
    let mut drawn = None;
    if svg {
        let figure = crate::output::draw::heuristic_paths_svg(&figures::heuristic_paths_figure(
            csv, &files,
        ))?;
        out.add(dir.join("heuristic-paths.svg"), figure.clone().into_bytes());
        drawn = Some(figure);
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
    Ok(drawn)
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
        .map(|h| crate::output::rows::heuristic_row(world, h, false))
        .collect();
    let files = figures::heuristic_path_files(world, rows);
    crate::output::draw::heuristic_paths_svg(&figures::heuristic_paths_figure(&csv, &files))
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
        .map(|o| crate::output::rows::scenario_row(o, timing))
        .collect();
    out.add_csv(dir.join("scen.csv"), &rows)?;
    Ok(out)
}
