//! The text gridnav prints: a plan's and a run's description, and the
//! tables of plans, runs and heuristics (the main job's and the
//! subcommands'). Plain text, one line a row; `timing` false leaves the
//! timing columns out so that the text is byte-identical from run to run.

use std::fmt::Write as _;

pub mod columns;

pub use self::columns::yes_no;
use crate::plan::PlannerKind;
use crate::study::{HeuristicComparison, PlanReport, RunReport};
use crate::world::World;

/// A plan's outcome line: with a path, its cost, steps, length and the
/// blocked cells it entered.
fn plan_outcome(s: &mut String, r: &PlanReport) {
    match &r.path {
        Some(path) => {
            let blocked = r.blocked_cells().unwrap_or(0);
            let _ = writeln!(
                s,
                "outcome {}: cost {}, {} steps, {:.3} m, {} occupied/inflated cells entered",
                r.outcome.as_str(),
                path.cost,
                path.steps(),
                path.length_m(r.grid.resolution()),
                blocked
            );
        }
        None => {
            let _ = writeln!(s, "outcome {}", r.outcome.as_str());
        }
    }
}

/// A plan in a few lines: the query, the outcome, cost, steps, length,
/// blocked cells entered, planning effort, and (for a small grid) a map.
pub fn describe_plan(world: &World, r: &PlanReport, timing: bool) -> String {
    let q = &r.query;
    let p = &q.params;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "world {}, case {}, planner {}, grid {} ({} m, {}x{} cells, inflation {} m {}), cost model {}, heuristic {} ({})",
        world.name,
        q.case,
        q.planner,
        q.grid,
        p.resolution,
        r.grid.width(),
        r.grid.height(),
        p.inflation,
        p.inflation_shape,
        q.model,
        q.heuristic,
        if q.heuristic.is_admissible(q.model) {
            "admissible"
        } else {
            "NOT admissible"
        },
    );
    let _ = writeln!(
        s,
        "start {} cell {} -> goal {} cell {}",
        q.start, r.start, q.goal, r.goal
    );
    plan_outcome(&mut s, r);
    if q.planner == PlannerKind::Jps {
        let _ = write!(
            s,
            "expanded {} jump points, scanned {} cells, {} pushes",
            r.stats.expanded, r.stats.scanned, r.stats.pushes
        );
    } else {
        let _ = write!(
            s,
            "expanded {} cells, {} pushes",
            r.stats.expanded, r.stats.pushes
        );
    }
    if !r.replans.is_empty() {
        let switches = r.replans.iter().filter(|p| p.switched).count();
        let _ = write!(
            s,
            ", {} replans, {} path switches, sensor range {} m",
            r.replans.len(),
            switches,
            r.sensor_range.unwrap_or(0.0)
        );
    }
    if timing {
        let _ = write!(s, ", {:.3} ms", r.stats.elapsed.as_secs_f64() * 1e3);
    }
    s.push('\n');
    s
}

/// A run in a few lines: the query, outcome and success, time, lengths,
/// tracking error, accelerations, the physical world and its contacts, the
/// reference's divergence.
pub fn describe_run(world: &World, r: &RunReport, timing: bool) -> String {
    let q = &r.query;
    let m = &r.metrics;
    let mut s = String::new();
    say!(
        s,
        "world {}, case {}, grid {} ({} m), planner {}, mode {}, controller {}, noise {}, seed {}",
        world.name,
        q.plan.case,
        q.plan.grid,
        q.plan.params.resolution,
        q.planner_name(),
        q.mode,
        q.control.kind,
        q.noise,
        q.seed
    );
    if let Some(route) = &q.route {
        run_route(&mut s, world, r, route);
    }
    let time = m
        .time_to_goal
        .map_or_else(|| "-".to_string(), |t| format!("{t:.1} s"));
    say!(
        s,
        "outcome {} (success: {}): time to goal {}, driven {:.3} m (planned {:.3} m), final distance {:.4} m",
        r.drive.outcome.as_str(),
        yes_no(r.success()),
        time,
        m.path_length,
        r.drive.planned_length(),
        m.final_distance
    );
    let _ = write!(
        s,
        "cross-track RMS {:.4} m, max {:.4} m; executed max |dv/dt| {:.3} m/s^2, |domega/dt| {:.3} rad/s^2 (commanded {:.3}, {:.3}); {} plans, {} off-cell legs",
        m.cross_track_rms,
        m.cross_track_max,
        m.max_dv_dt,
        m.max_domega_dt,
        m.max_dv_dt_cmd,
        m.max_domega_dt_cmd,
        r.plans,
        r.drive.off_cell
    );
    if timing {
        let _ = write!(s, ", {:.3} ms", r.elapsed.as_secs_f64() * 1e3);
    }
    s.push('\n');
    if let Some(c) = &r.contacts {
        run_contacts(&mut s, world, r, c);
    }
    if let (Some(reference), Some(v)) = (&r.reference, &r.divergence) {
        run_reference(&mut s, reference, v);
    }
    s
}

/// A given route's line: its waypoints, length, the planning grid's
/// cells it passes through and their cost, and its clearance from the
/// grid's occupied cells against the robot's radius.
fn run_route(s: &mut String, world: &World, r: &RunReport, route: &crate::sim::Waypoints) {
    let radius = world.robot.radius;
    let clearance = match r.drive.route_clearance {
        Some(c) if c < radius => format!("{c:.4} m, closer than the robot's radius {radius} m"),
        Some(c) => format!("{c:.4} m (robot radius {radius} m)"),
        None => "- (no occupied cell)".into(),
    };
    say!(
        s,
        "route given: {} waypoints, {:.3} m through {} cells of the grid (cost {}); clearance from its occupied cells {clearance}",
        route.points().len(),
        route.length(),
        r.drive.cells.len(),
        crate::output::write::round_m(r.drive.planned_cost)
    );
}

/// A run's kinematic reference line: its outcome, time and length, and
/// how far the truth diverged from it (m, and lag, s).
fn run_reference(
    s: &mut String,
    reference: &crate::study::ReferenceDrive,
    v: &crate::metrics::Divergence,
) {
    let (d, m) = (&reference.drive, &reference.metrics);
    say!(
        s,
        "kinematic reference: {} in {}, driven {:.3} m; divergence final {:.4} m, from its path mean {:.4} m, max {:.4} m; lag mean {:.2} s, max {:.2} s",
        d.outcome.as_str(),
        m.time_to_goal
            .map_or_else(|| "-".to_string(), |t| format!("{t:.1} s")),
        m.path_length,
        v.final_distance,
        v.spatial_mean,
        v.spatial_max,
        v.lag_mean,
        v.lag_max
    );
}

/// A run's physics line: the physical world, its collisions, time in
/// contact, s, penetration and clearance, m, and the first collision.
fn run_contacts(s: &mut String, world: &World, r: &RunReport, c: &crate::sim::ContactReport) {
    let q = &r.query;
    let _ = write!(
        s,
        "physics ({}, {} colliders, dt {} s, noise {}): {} collisions, {:.2} s in contact, max penetration {:.4} m, min clearance {}",
        q.physics.truth,
        c.colliders,
        q.physics.dt,
        q.physics.noise,
        c.episodes.len(),
        c.contact_time,
        c.max_penetration,
        if c.min_clearance.is_finite() {
            // A clearance is >= 0 (contact is the penetration's story).
            format!("{:.4} m", c.min_clearance.max(0.0))
        } else {
            "- (no obstacle in range)".to_string()
        }
    );
    if let Some(e) = c.episodes.first() {
        let _ = write!(
            s,
            "; first at t {:.2} s at ({:.3}, {:.3}) with {} ({:.3} m/s at impact)",
            e.start,
            e.at.x,
            e.at.y,
            crate::output::rows::touched_name(world, e.with),
            e.impact_speed
        );
    }
    s.push('\n');
}

/// One row per plan: case, grid, planner, outcome, cost, steps, length,
/// blocked cells, expanded cells (and ms with timing).
pub fn plan_table(world: &World, plans: &[PlanReport], timing: bool) -> String {
    let rows: Vec<_> = plans
        .iter()
        .map(|r| crate::output::rows::summary_row(world, r, timing))
        .collect();
    let ms = |s: &crate::output::rows::SummaryRow| {
        s.plan_ms.map_or_else(String::new, |m| format!("{m:.3}"))
    };
    crate::output::text::columns::render_text(
        &crate::output::text::columns::PLAN_COLUMNS,
        &rows,
        timing.then_some(("ms", ms)),
    )
}

/// One row per run: case, grid, planner, mode, outcome, success, time,
/// lengths, tracking error, collisions, clearance, the reference's time
/// and divergence (and ms with timing).
pub fn run_table(world: &World, runs: &[RunReport], timing: bool) -> String {
    let rows: Vec<_> = runs
        .iter()
        .map(|r| crate::output::rows::run_summary_row(world, r, timing))
        .collect();
    let ms = |s: &crate::output::rows::RunSummaryRow| {
        s.run_ms.map_or_else(String::new, |m| format!("{m:.3}"))
    };
    crate::output::text::columns::render_text(
        &crate::output::text::columns::RUN_COLUMNS,
        &rows,
        timing.then_some(("ms", ms)),
    )
}

/// One row per case and heuristic: admissibility, cost, steps, expanded
/// cells, optimality, whether the path is Dijkstra's.
pub fn heuristic_table(rows: &[HeuristicComparison], timing: bool) -> String {
    let mut s = format!(
        "{:<10} {:<8} {:<16} {:<10} {:>8} {:>6} {:>9} {:>8} {:>10}{}\n",
        "case",
        "grid",
        "heuristic",
        "admissible",
        "cost",
        "steps",
        "expanded",
        "optimal",
        "same-path",
        if timing { "       ms" } else { "" }
    );
    for h in rows {
        let r = &h.report;
        let (cost, steps) = r.path.as_ref().map_or(("-".into(), "-".into()), |p| {
            (format!("{}", p.cost), p.steps().to_string())
        });
        let _ = write!(
            s,
            "{:<10} {:<8} {:<16} {:<10} {:>8} {:>6} {:>9} {:>8} {:>10}",
            r.query.case,
            r.query.grid,
            r.query.heuristic.to_string(),
            if h.admissible { "yes" } else { "no" },
            cost,
            steps,
            r.stats.expanded,
            if h.optimal { "yes" } else { "NO" },
            if h.same_path_as_dijkstra { "yes" } else { "no" },
        );
        if timing {
            let _ = write!(s, " {:>8.3}", r.stats.elapsed.as_secs_f64() * 1e3);
        }
        s.push('\n');
    }
    s
}

/// One row per heuristic over all cases: admissibility, optimal cases,
/// expanded cells in all.
pub fn heuristic_summary(rows: &[HeuristicComparison]) -> String {
    let mut order: Vec<String> = Vec::new();
    for h in rows {
        let name = h.report.query.heuristic.to_string();
        if !order.contains(&name) {
            order.push(name);
        }
    }
    let mut s = format!(
        "{:<16} {:<10} {:>14} {:>14}\n",
        "heuristic", "admissible", "optimal/cases", "expanded(sum)"
    );
    for name in order {
        let of: Vec<_> = rows
            .iter()
            .filter(|h| h.report.query.heuristic.to_string() == name)
            .collect();
        let optimal = of.iter().filter(|h| h.optimal).count();
        let expanded: u64 = of.iter().map(|h| h.report.stats.expanded).sum();
        let _ = writeln!(
            s,
            "{:<16} {:<10} {:>14} {:>14}",
            name,
            if of.first().is_some_and(|h| h.admissible) {
                "yes"
            } else {
                "no"
            },
            format!("{optimal}/{}", of.len()),
            expanded
        );
    }
    s
}

/// A plan drawn as text: the grid with the path (`*`) and the expanded
/// cells (`o`).
pub fn plan_ascii(r: &PlanReport) -> String {
    let path = r.path.as_ref().map_or(&[][..], |p| &p.cells[..]);
    let expanded: Vec<_> = r.expanded.iter().map(|e| e.cell).collect();
    crate::output::draw::ascii_map(&r.grid, path, &expanded, Some(r.start), Some(r.goal))
}

/// The warning for a heuristic that over-estimates under `model`
/// (`None` when it is admissible).
pub fn inadmissible_warning(
    h: crate::plan::Heuristic,
    model: crate::plan::CostModel,
) -> Option<String> {
    (!h.is_admissible(model)).then(|| {
        format!(
            "warning: heuristic {h} is not admissible under the {model} cost model (it over-estimates by up to {:.3}x); the path may not be optimal. Admissible up to {}*{:.4}.",
            h.scale * h.kind.worst_ratio(model),
            h.kind.as_str(),
            crate::plan::Heuristic::max_admissible_scale(h.kind, model),
        )
    })
}

/// A grid in a line, and the grid itself when it is at most 200 cells wide.
pub fn describe_grid(
    world: &World,
    name: &str,
    params: &crate::world::GridParams,
    g: &crate::grid::OccupancyGrid,
) -> String {
    use crate::grid::CellState;
    let mut s = String::new();
    say!(
        s,
        "world {}, grid {name}: {} m cells, {} x {} = {} cells; {} occupied, {} inflated (inflation {} m {})",
        world.name,
        params.resolution,
        g.width(),
        g.height(),
        g.len(),
        g.count(CellState::Occupied),
        g.count(CellState::Inflated),
        params.inflation,
        params.inflation_shape
    );
    if g.width() <= 200 {
        s.push_str(&crate::output::draw::ascii_map(g, &[], &[], None, None));
    }
    s
}

/// The first `most` mismatched scenarios, a line each.
pub fn scen_mismatches(job: &crate::study::ScenJob, most: usize) -> String {
    let mut s = String::new();
    for o in job.outcomes.iter().filter(|o| !o.matched).take(most) {
        let q = &o.scenario;
        say!(
            s,
            "mismatch: {}:{}: ({}, {}) -> ({}, {}) expected {}, got {}",
            job.label,
            q.line,
            q.start_x,
            q.start_y,
            q.goal_x,
            q.goal_y,
            q.optimal,
            o.cost.map_or("no path".to_string(), |c| c.to_string())
        );
    }
    s
}

/// The closing line of a scenario check (jump point search's also counts
/// the cells its jumps scanned).
pub fn scen_summary(job: &crate::study::ScenJob, timing: bool) -> String {
    let expanded: u64 = job.outcomes.iter().map(|o| o.stats.expanded).sum();
    let scanned = match job.algorithm {
        crate::plan::Algorithm::AStar => String::new(),
        crate::plan::Algorithm::Jps => format!(
            " scanned={}",
            job.outcomes.iter().map(|o| o.stats.scanned).sum::<u64>()
        ),
    };
    format!(
        "queries={} mismatched={} expanded={}{scanned} seconds={:.3}\n",
        job.outcomes.len(),
        job.mismatched(),
        expanded,
        if timing {
            job.elapsed.as_secs_f64()
        } else {
            0.0
        }
    )
}

/// The lines of `scen --drive`: how the queries were driven, and what
/// happened (`rows`, one a query).
pub fn scen_drive_summary(
    world: &crate::world::World,
    (grid, params): &(String, crate::world::GridParams),
    rows: &[crate::output::rows::ScenDriveRow],
) -> String {
    let n = rows.len();
    let reached = rows.iter().filter(|r| r.outcome == "reached").count();
    let success = rows.iter().filter(|r| r.success == Some(true)).count();
    let collided = rows
        .iter()
        .filter(|r| r.collisions.is_some_and(|c| c > 0))
        .count();
    let mut times: Vec<f64> = rows.iter().filter_map(|r| r.time_to_goal).collect();
    times.sort_by(f64::total_cmp);
    let median = times
        .get(times.len() / 2)
        .map_or("-".to_string(), |t| format!("{t:.1} s"));
    let total = times.iter().fold(0.0, |a, t| a + t);
    let refused = rows.iter().filter(|r| r.refused.is_some()).count();
    let mut s = String::new();
    say!(
        s,
        "drives on {} (grid {grid}: {} m cells, inflated {} m; robot radius {} m, physics with the kinematic reference): {n} queries, {reached} reached, {success} successes, {collided} with collisions, {refused} refused before driving; time to goal median {median}, total {total:.1} s driven to goals",
        world.name,
        crate::error::shown(params.resolution),
        crate::error::shown(params.inflation),
        crate::error::shown(world.robot.radius)
    );
    s
}
