//! The main job's report page: a summary of every question's answer in
//! numbers, then one section per question of the assignment with its
//! prose (from the world and the measured numbers), its figures, its
//! animated drives and its tables. The frame is [`crate::output::page`].

use std::fmt::Write as _;

use crate::error::Result;
use crate::output::bundles::{PlanFiles, RunFiles};
use crate::output::draw::Figure;
use crate::output::page::anim::{self, Drive};
use crate::output::page::spread::{Estimate, SeedGroup};
use crate::output::page::{Finding, Section, Summary, Table, html};
use crate::output::rows::{HeuristicRow, RunSummaryRow, SummaryRow};
use crate::plan::{CostModel, PlannerKind};
use crate::sim::DriveMode;
use crate::world::World;

/// The coarse-vs-fine figures: each case driven by the online A*
/// (planning while driving) on its own grid and on every finer one, side by
/// side.
///
/// # Errors
/// As the figures' drawing.
pub fn resolution_figures(runs: &[RunFiles]) -> Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    let mut cases: Vec<&str> = Vec::new();
    for r in runs {
        if !cases.contains(&r.summary.case.as_str()) {
            cases.push(&r.summary.case);
        }
    }
    for case in cases {
        let mut of: Vec<&RunFiles> = runs
            .iter()
            .filter(|r| {
                let s = &r.summary;
                s.case == case
                    && s.drive_mode() == Some(DriveMode::PlanWhileDrive)
                    && s.planner_kind() == Some(PlannerKind::Online)
            })
            .collect();
        if of.len() < 2 {
            continue;
        }
        of.sort_by(|a, b| b.summary.resolution.total_cmp(&a.summary.resolution));
        let figs: Vec<_> = of.iter().map(|r| r.figure()).collect();
        let title = format!(
            "{}: planned while driving at {}",
            case,
            of.iter()
                .map(|r| format!("{} m", r.summary.resolution))
                .collect::<Vec<_>>()
                .join(" and ")
        );
        out.push((
            case.to_string(),
            crate::output::draw::side_by_side_svg(&title, &figs)?,
        ));
    }
    Ok(out)
}

fn plan_table(plans: &[&PlanFiles]) -> Table {
    let rows: Vec<&SummaryRow> = plans.iter().map(|p| &p.summary).collect();
    crate::output::text::columns::render_cells(&crate::output::text::columns::PLAN_COLUMNS, &rows)
}

fn run_table(runs: &[&RunFiles]) -> Table {
    let rows: Vec<&RunSummaryRow> = runs.iter().map(|r| &r.summary).collect();
    crate::output::text::columns::render_cells(&crate::output::text::columns::RUN_COLUMNS, &rows)
}

/// The lessons' part of the page: the trap's drives and the
/// ds1-heuristics comparison.
#[derive(Debug, Clone)]
pub struct LessonPage<'a> {
    /// The trap world.
    pub trap_world: &'a World,
    /// Its drives, in [`crate::study::TRAP_DRIVES`]' order.
    pub trap: Vec<Drive<'a>>,
    /// The ds1-heuristics world.
    pub heuristics_world: &'a World,
    /// Its comparison's rows.
    pub heuristics: Vec<HeuristicRow>,
    /// Its figures.
    pub heuristic_figures: Vec<Figure>,
}

/// What the main job's page is made of.
#[derive(Debug, Clone)]
pub struct MainPage<'a> {
    /// The world.
    pub world: &'a World,
    /// Every plan's files, in the job's order.
    pub plans: &'a [PlanFiles],
    /// Every drive of the job's runs, in the job's order.
    pub runs: &'a [Drive<'a>],
    /// `heuristics.csv`.
    pub heuristics: &'a [HeuristicRow],
    /// The heuristic figures.
    pub heuristic_figures: Vec<Figure>,
    /// The coarse-against-fine figures: case and SVG.
    pub resolution: &'a [(String, String)],
    /// `mismatch.csv`.
    pub mismatch: &'a [RunSummaryRow],
    /// The model-mismatch figure.
    pub mismatch_figure: Figure,
    /// The lessons ds1's cases cannot show (ds1's main job only).
    pub lessons: Option<LessonPage<'a>>,
    /// `seeds.csv`: the headline drives over every seed.
    pub seeds: &'a [RunSummaryRow],
    /// `controllers.csv`: question 9's table.
    pub controllers: &'a [RunSummaryRow],
    /// Its figure.
    pub controllers_figure: Figure,
    /// Its drives, for a player.
    pub controller_drives: &'a [Drive<'a>],
    /// The offline drives with the truth's noise off (question 12's
    /// mismatch), for a player.
    pub noise_off_drives: &'a [Drive<'a>],
    /// Question 10's off-cell example, and how many runs its search drove.
    pub off_cell: (Option<Drive<'a>>, usize),
    /// Question 12's world with changing obstacles and its drives.
    pub dynamic: Option<(&'a World, &'a [Drive<'a>])>,
    /// The resolution sweep's figures.
    pub sweep: &'a [Figure],
    /// The resolution sweep's answer in numbers.
    pub sweep_answer: String,
}

/// The smallest of some values, or `None`.
fn min_of(v: impl Iterator<Item = f64>) -> Option<f64> {
    v.fold(None, |m, x| Some(m.map_or(x, |m: f64| m.min(x))))
}

/// The largest of some values, or `None`.
fn max_of(v: impl Iterator<Item = f64>) -> Option<f64> {
    v.fold(None, |m, x| Some(m.map_or(x, |m: f64| m.max(x))))
}

/// The mean of some values, or `None`.
fn mean_of(v: impl Iterator<Item = f64>) -> Option<f64> {
    let (n, sum) = v.fold((0usize, 0.0), |(n, s), x| (n + 1, s + x));
    (n > 0).then(|| sum / n as f64)
}

fn metres(v: Option<f64>) -> String {
    v.map_or_else(
        || "-".to_string(),
        |x| format!("{} m", crate::output::write::decimals(x, 3)),
    )
}

fn seconds(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |x| format!("{x:.1} s"))
}

/// A cost, as the files print it.
fn cost(v: Option<f64>) -> String {
    v.map_or_else(|| "none".to_string(), |c| format!("{c}"))
}

/// The world's grids in words, for the page's prose.
struct Prose {
    /// "The 1 m grid (coarse)", or the coarse presets listed.
    coarse: String,
    /// "The 0.1 m grid (fine)".
    fine: String,
    /// The finest preset's inflation, m.
    fine_inflation: f64,
    /// Its inflation shape.
    fine_shape: String,
}

impl Prose {
    fn of(world: &World) -> Prose {
        let mut grids: Vec<&crate::world::GridPreset> = world.grids.iter().collect();
        grids.sort_by(|a, b| b.params.resolution.total_cmp(&a.params.resolution));
        let name =
            |g: &crate::world::GridPreset| format!("{} m grid ({})", g.params.resolution, g.name);
        let (fine, coarse) = match grids.split_last() {
            Some((f, rest)) => (Some(*f), rest.to_vec()),
            None => (None, Vec::new()),
        };
        let coarse = match coarse.as_slice() {
            [] => "No grid coarser than the finest".to_string(),
            many => format!(
                "The {}",
                many.iter()
                    .map(|g| name(g))
                    .collect::<Vec<_>>()
                    .join(", the ")
            ),
        };
        Prose {
            coarse,
            fine: fine.map_or_else(|| "No grid".into(), |g| format!("The {}", name(g))),
            fine_inflation: fine.map_or(0.0, |g| g.params.inflation),
            fine_shape: fine.map_or_else(String::new, |g| g.params.inflation_shape.to_string()),
        }
    }
}

/// The plans' numbers in words: "coarse-A cost 4 (7 expanded)", ...
fn plan_numbers(ps: &[&PlanFiles]) -> String {
    if ps.is_empty() {
        return "no case on such a grid".into();
    }
    ps.iter()
        .map(|p| {
            let s = &p.summary;
            format!(
                "{} cost {} in {} moves ({} expanded)",
                s.case,
                cost(s.cost),
                s.steps.map_or_else(|| "-".into(), |n| n.to_string()),
                s.expanded
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// A grid's cells in words: "7 x 12 cells, 15 occupied".
fn grid_numbers(p: Option<&&PlanFiles>) -> String {
    p.map_or_else(
        || "no plan on it".into(),
        |p| {
            let n = |st: &str| p.cells.iter().filter(|c| c.state == st).count();
            let inflated = n("inflated");
            format!(
                "{} x {} cells of {} m, {} occupied{}",
                p.map.width,
                p.map.height,
                p.map.resolution,
                n("occupied"),
                if inflated > 0 {
                    format!(", {inflated} inflated")
                } else {
                    String::new()
                }
            )
        },
    )
}

/// The online plans against the offline ones, case by case.
fn online_against_offline(online: &[&PlanFiles], offline: &[&PlanFiles]) -> String {
    if online.is_empty() {
        return "no case on such a grid".into();
    }
    online
        .iter()
        .map(|p| {
            let s = &p.summary;
            let off = offline.iter().find(|o| o.summary.case == s.case);
            format!(
                "{} {} in {} moves, cost {} (offline: {} in {} moves)",
                s.case,
                s.outcome,
                s.steps.map_or_else(|| "-".into(), |n| n.to_string()),
                cost(s.cost),
                off.map_or_else(|| "-".into(), |o| cost(o.summary.cost)),
                off.and_then(|o| o.summary.steps)
                    .map_or_else(|| "-".into(), |n| n.to_string()),
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// What to see in a plan's figure.
fn plan_caption(p: &PlanFiles) -> String {
    let s = &p.summary;
    let what = if s.planner_kind() == Some(PlannerKind::Offline) {
        format!("the path and the {} cells A* expanded", s.expanded)
    } else {
        "the cells visited (the path) and the 8 cells sensed around each".into()
    };
    format!(
        "{} on {} ({}): {} {}, cost {}; {what}.",
        s.case,
        s.grid,
        s.planner,
        s.outcome,
        s.steps
            .map_or_else(String::new, |n| format!("in {n} moves")),
        cost(s.cost)
    )
}

fn plan_section(id: &str, title: &str, text: Vec<String>, ps: &[&PlanFiles]) -> Result<Section> {
    let mut figures = Vec::new();
    for p in ps {
        for (_, svg) in p.svgs()? {
            figures.push(Figure::new(plan_caption(p), svg));
        }
    }
    Ok(Section {
        id: id.into(),
        title: title.into(),
        text,
        figures,
        tables: vec![plan_table(ps)],
        ..Section::default()
    })
}

/// What to see in a run's figure.
fn run_caption(r: &RunFiles, name: &str) -> String {
    let s = &r.summary;
    let head = format!("{} on {} ({}, {})", s.case, s.grid, s.planner, s.mode);
    if name == "run.svg" {
        format!(
            "{head}: {}, time to goal {}, cross-track RMS {:.3} m, {} collisions, smallest clearance {}; the body's path (red) against the plan, the reference's (green), heading arrows (black) every second, over the planning grid's cells the physical obstacles (orange, named) and the robot's disk at the start, each collision and the end.",
            s.outcome,
            seconds(s.time_to_goal),
            s.cross_track_rms,
            s.collisions.map_or_else(|| "-".into(), |c| c.to_string()),
            metres(s.min_clearance),
        )
    } else {
        format!(
            "{head}: v and omega, commanded and executed, against their caps; executed |dv/dt| up to {:.3} m/s^2, |domega/dt| up to {:.3} rad/s^2.",
            s.max_dv_dt, s.max_domega_dt
        )
    }
}

fn run_figures(rs: &[&RunFiles], series: bool) -> Result<Vec<Figure>> {
    let mut figures = Vec::new();
    for r in rs {
        for (name, svg) in r.svgs()? {
            if name == "run.svg" || series {
                figures.push(Figure::new(run_caption(r, name), svg));
            }
        }
    }
    Ok(figures)
}

/// A player of `drives` captioned `caption`, or none when there is no drive.
fn players(id: &str, caption: &str, drives: &[Drive]) -> Vec<String> {
    if drives.is_empty() {
        Vec::new()
    } else {
        vec![anim::player(id, caption, drives)]
    }
}

/// "n of m reached, k touched an obstacle".
fn outcomes(rs: &[&RunFiles]) -> String {
    let ok = rs
        .iter()
        .filter(|r| r.summary.success == Some(true))
        .count();
    let touched = rs
        .iter()
        .filter(|r| r.summary.collisions.unwrap_or(0) > 0)
        .count();
    format!(
        "{ok} of {} drives succeeded (reached, no collision), {touched} touched an obstacle",
        rs.len()
    )
}

/// The drives of the page, picked by planner, mode and whether on the
/// case's own grid.
struct Pick<'p, 'a> {
    page: &'p MainPage<'a>,
}

impl<'p, 'a> Pick<'p, 'a> {
    fn own(&self, case: &str, grid: &str) -> bool {
        self.page.world.case(case).is_ok_and(|c| c.grid == grid)
    }

    /// The plans of `planner` on the cases' own grids, coarse or fine.
    fn plans(&self, coarse: bool, planner: PlannerKind) -> Vec<&'p PlanFiles> {
        let finest = self.page.world.finest_resolution().unwrap_or(f64::INFINITY);
        self.page
            .plans
            .iter()
            .filter(|p| {
                let s = &p.summary;
                self.own(&s.case, &s.grid)
                    && (s.resolution > finest) == coarse
                    && s.planner_kind() == Some(planner)
            })
            .collect()
    }

    /// The drives of `planner` in `mode`, on the cases' own grids or not.
    fn drives(&self, planner: PlannerKind, mode: DriveMode, on_own: bool) -> Vec<Drive<'a>> {
        self.page
            .runs
            .iter()
            .filter(|d| {
                let s = &d.files.summary;
                s.planner_kind() == Some(planner)
                    && s.drive_mode() == Some(mode)
                    && self.own(&s.case, &s.grid) == on_own
            })
            .copied()
            .collect()
    }
}

fn files<'a>(ds: &[Drive<'a>]) -> Vec<&'a RunFiles> {
    ds.iter().map(|d| d.files).collect()
}

/// Question 2's table: each heuristic on each case.
fn heuristics_table(rows: &[HeuristicRow]) -> Table {
    let mut cases: Vec<String> = Vec::new();
    let mut heuristics: Vec<(&str, bool)> = Vec::new();
    for r in rows {
        let case = format!("{}@{}", r.case, r.grid);
        if !cases.contains(&case) {
            cases.push(case);
        }
        if !heuristics.iter().any(|(h, _)| *h == r.heuristic) {
            heuristics.push((&r.heuristic, r.admissible));
        }
    }
    let cell = |h: &str, case: &str| {
        rows.iter()
            .find(|r| r.heuristic == h && format!("{}@{}", r.case, r.grid) == case)
            .map_or_else(
                || "-".to_string(),
                |r| {
                    format!(
                        "{}{} / {}",
                        cost(r.cost),
                        if r.optimal { "" } else { " (not optimal)" },
                        r.expanded
                    )
                },
            )
    };
    Table {
        caption: "Each heuristic on each case: cost / cells expanded (heuristics.csv has the optimal costs and the paths).".into(),
        head: ["heuristic".to_string(), "admissible".to_string()]
            .into_iter()
            .chain(cases.iter().cloned())
            .collect(),
        rows: heuristics
            .iter()
            .map(|(h, adm)| {
                [h.to_string(), crate::output::text::yes_no(Some(*adm)).to_string()]
                    .into_iter()
                    .chain(cases.iter().map(|c| cell(h, c)))
                    .collect()
            })
            .collect(),
    }
}

/// The heuristic comparison's paths that are not optimal, in words.
fn worse_paths(rows: &[HeuristicRow]) -> Vec<String> {
    rows.iter()
        .filter(|r| !r.optimal && r.cost.is_some())
        .map(|r| {
            format!(
                "{} on {}@{} costs {} against {}",
                r.heuristic,
                r.case,
                r.grid,
                cost(r.cost),
                cost(r.optimal_cost)
            )
        })
        .collect()
}

/// The trap drive of `planner` under `model` in words: its outcome (and
/// why it stuck), the length driven and its collisions; "-" when not driven.
fn trap_outcome(rs: &[&RunFiles], planner: PlannerKind, model: CostModel) -> String {
    rs.iter()
        .find(|r| {
            r.summary.planner_kind() == Some(planner)
                && CostModel::named(&r.summary.cost_model) == Some(model)
        })
        .map_or_else(
            || "-".to_string(),
            |r| {
                let s = &r.summary;
                format!(
                    "{}{} after {} driven, {} collisions",
                    s.outcome,
                    s.stuck_cause
                        .as_deref()
                        .map_or_else(String::new, |c| format!(" ({c})")),
                    metres(Some(s.path_length)),
                    s.collisions.map_or_else(|| "-".into(), |c| c.to_string())
                )
            },
        )
}

/// Question 12's trap: the online A* that never revisits a cell, stuck in
/// a dead end, against the planners that revisit, and the course model's
/// online A* planning into the wall.
fn trap_section(page: &MainPage) -> Result<Section> {
    let Some(l) = &page.lessons else {
        return Ok(Section {
            id: "q12t".into(),
            title: "12. The never-revisit trap".into(),
            nav: "12 trap".into(),
            text: vec!["Skipped: ds1's main job drives worlds/trap.toml here to show an online A* that never revisits a cell getting stuck; this world's job does not.".into()],
            ..Section::default()
        });
    };
    let rs = files(&l.trap);
    let said = |planner: PlannerKind, model: CostModel| trap_outcome(&rs, planner, model);
    let w = l.trap_world;
    let text = vec![
        format!(
            "The course's online A* moves to the best neighbour it has not visited and never returns to a cell. In {} ({}), a U-shaped dead end opens toward the start and away from the goal: planning while driving {} under the octile model, where a wall is impassable, the online A* walks into the dead end and, every neighbour of its last cell a wall or visited, is stuck: {}. The revisiting online A* (LRTA*: it may return, and raises the cost of what it leaves) backs out: {}; D* Lite, which replans over everything it has seen, too: {}.",
            w.name,
            w.source,
            crate::study::TRAP_CASE,
            said(PlannerKind::Online, CostModel::Octile),
            said(PlannerKind::OnlineRevisit, CostModel::Octile),
            said(PlannerKind::DStarLite, CostModel::Octile),
        ),
        format!(
            "Why the course model does not show the trap: under it an obstacle cell is not a wall but a cell of cost 1000, so the online A* at the dead end's last cell still has unvisited neighbours (the wall's cells) and takes one rather than stopping. It plans through the wall; the body cannot pass it: {}. The planner never reports the trap, and only the physics shows that its plan was not drivable.",
            said(PlannerKind::Online, CostModel::Course)
        ),
    ];
    Ok(Section {
        id: "q12t".into(),
        title: "12. The never-revisit trap".into(),
        nav: "12 trap".into(),
        text,
        players: players(
            "play-q12t",
            "Play the trap's drives: the online A* under octile (stuck), the revisiting online A* and D* Lite (out of the dead end), and the online A* under the course model (into the wall).",
            &l.trap,
        ),
        figures: run_figures(&rs, false)?,
        tables: vec![trap_table(
            &rs.iter().map(|r| &r.summary).collect::<Vec<_>>(),
        )],
    })
}

/// The trap's table: the run columns with the cost model after the
/// planner (two of its drives differ only in that).
pub fn trap_table(rows: &[&RunSummaryRow]) -> Table {
    let mut t = crate::output::text::columns::render_cells(
        &crate::output::text::columns::RUN_COLUMNS,
        rows,
    );
    let at = t
        .head
        .iter()
        .position(|h| h == "planner")
        .map_or(0, |i| i + 1);
    t.head.insert(at, "cost_model".into());
    for (row, r) in t.rows.iter_mut().zip(rows) {
        row.insert(at, r.cost_model.clone());
    }
    t
}

/// Each heuristic of `rows` once, in their order, with whether it is
/// admissible.
fn heuristic_names(rows: &[HeuristicRow]) -> Vec<(&str, bool)> {
    let mut names: Vec<(&str, bool)> = Vec::new();
    for r in rows {
        if !names.iter().any(|(n, _)| *n == r.heuristic) {
            names.push((&r.heuristic, r.admissible));
        }
    }
    names
}

/// Each heuristic of `names` with the cells it expanded over every case of
/// `rows`, as "name count, ...".
fn expanded_totals(rows: &[HeuristicRow], names: &[(&str, bool)]) -> String {
    let expanded = |name: &str| -> u64 {
        rows.iter()
            .filter(|r| r.heuristic == name)
            .map(|r| r.expanded)
            .sum()
    };
    names
        .iter()
        .map(|(n, _)| format!("{n} {}", expanded(n)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Question 2's lesson from the ds1-heuristics world: its paragraph, its
/// figures and its table (a note and nothing else without the lessons).
fn heuristics_lesson(lessons: Option<&LessonPage>) -> (String, Vec<Figure>, Vec<Table>) {
    match lessons {
        Some(l) => {
            let w = worse_paths(&l.heuristics);
            (
                format!(
                    "On ds1's cases no heuristic does worse, so ds1's main job also compares them on {} ({}: {} cases on ds1's landmarks and fine grid where an over-estimate costs): {}. An admissible heuristic never gives up optimality; an inadmissible one may, in return for fewer cells expanded.",
                    l.heuristics_world.name,
                    l.heuristics_world.source,
                    l.heuristics_world.cases.len(),
                    if w.is_empty() {
                        "every heuristic still found an optimal path".to_string()
                    } else {
                        format!("paths not optimal: {}", w.join("; "))
                    }
                ),
                l.heuristic_figures.clone(),
                vec![heuristics_table(&l.heuristics)],
            )
        }
        None => (
            "(ds1's main job also compares the heuristics on ds1-heuristics, whose cases show what an over-estimate costs; this world's job does not.)".to_string(),
            Vec::new(),
            Vec::new(),
        ),
    }
}

/// Question 2: the heuristic comparison.
fn heuristics_section(page: &MainPage) -> (Section, Finding) {
    let rows = page.heuristics;
    let names = heuristic_names(rows);
    let model = rows.first().map_or("", |r| r.cost_model.as_str());
    let list = |adm: bool| {
        names
            .iter()
            .filter(|(_, a)| *a == adm)
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let worse = worse_paths(rows);
    let totals = expanded_totals(rows, &names);
    let answer = format!(
        "admissible under {model}: {}; not: {}; cells expanded over every case: {totals}; {}",
        list(true),
        list(false),
        if worse.is_empty() {
            "every heuristic found an optimal path on these cases".to_string()
        } else {
            format!("paths not optimal: {}", worse.join("; "))
        }
    );
    let (lesson, mut figures, mut tables) = heuristics_lesson(page.lessons.as_ref());
    figures.splice(0..0, page.heuristic_figures.iter().cloned());
    tables.insert(0, heuristics_table(rows));
    let section = Section {
        id: "q2".into(),
        title: "2. Heuristics".into(),
        text: vec![
            format!(
                "A heuristic is admissible when it never over-estimates the cost to go. Under the {model} cost model {}; {} over-estimate on diagonals and may cost optimality. Cells expanded over every case: {totals}. {}",
                if model == "octile" {
                    "a diagonal move costs sqrt(2) times a straight one, so the octile distance is the tight admissible heuristic"
                } else {
                    "a diagonal move costs what a straight one does, so the Chebyshev distance is the tight admissible heuristic"
                },
                list(false),
                if worse.is_empty() {
                    "On these cases every heuristic still found an optimal path.".to_string()
                } else {
                    format!("Paths that are not optimal: {}.", worse.join("; "))
                }
            ),
            lesson,
        ],
        figures,
        tables,
        ..Section::default()
    };
    (
        section,
        Finding {
            topic: "2. Admissible heuristic; heuristics compared".into(),
            answer,
            id: "q2".into(),
        },
    )
}

/// Table 1's groups: each case, controller and noise, over its seeds.
fn controller_groups(rows: &[RunSummaryRow]) -> Vec<SeedGroup<'_>> {
    SeedGroup::of(rows, |r| {
        (r.case.clone(), r.controller.clone(), noise_label(r))
    })
}

/// Question 9's Table 1: each case by each controller, the noise off
/// (one run) and on (over the seeds): means with 95 % intervals.
pub fn controllers_table(rows: &[RunSummaryRow]) -> Table {
    let head = [
        "case",
        "controller",
        "noise",
        "seeds",
        "success",
        "time_s",
        "driven/planned",
        "xtrack_rms_m",
        "final_m",
        "max_v_cmd",
    ];
    Table {
        caption: "Table 1: every case driven plan then drive by gridnav's P and PI and by the course's PI as written (course-pi), the noise (the reference's and the truth's) off and on; with it on, means over the seeds with their 95 % Student-t intervals (time over the reached drives). driven/planned is the length the body drove over the planned length (an orbit shows as a large ratio); max_v_cmd the largest commanded speed, m/s (controllers.csv has every run)."
            .into(),
        head: head.iter().map(ToString::to_string).collect(),
        rows: controller_groups(rows)
            .iter()
            .map(|g| {
                let s = g.first();
                vec![
                    s.case.clone(),
                    s.controller.clone(),
                    noise_label(s).into(),
                    g.seeds(),
                    format!("{}/{}", g.successes(), g.rows.len()),
                    Estimate::show(g.mean(|r| r.time_to_goal), 1),
                    Estimate::show(
                        g.mean(|r| {
                            (r.planned_length > 0.0).then(|| r.path_length / r.planned_length)
                        }),
                        2,
                    ),
                    Estimate::show(g.mean(|r| Some(r.cross_track_rms)), 4),
                    Estimate::show(g.mean(|r| Some(r.final_distance)), 4),
                    Estimate::show(g.mean(|r| Some(r.max_v_cmd)), 3),
                ]
            })
            .collect(),
    }
}

/// A headline table over seeds: each drive of `rows` (grouped by case,
/// grid, planner, mode and what steered it) with its first seed's numbers
/// (the played drive) beside the medians over every seed with their 95 %
/// distribution-free intervals; `mismatch` adds the model-mismatch columns.
pub fn seeds_table(rows: &[&RunSummaryRow], caption: &str, mismatch: bool) -> Table {
    let groups = SeedGroup::of(rows.iter().copied(), |r| {
        (
            r.case.clone(),
            r.grid.clone(),
            r.planner.clone(),
            r.mode.clone(),
            r.localization.clone(),
            r.truth_quiet(),
        )
    });
    let table_rows = groups.iter().map(|g| seeds_row(g, mismatch)).collect();
    let mut seeds: Vec<u64> = rows.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let n = seeds.len();
    let k = crate::output::page::spread::median_rank(n);
    let over = match (seeds.first(), seeds.last()) {
        (Some(a), Some(b)) if n > 2 && b - a + 1 == n as u64 => format!("seeds {a} to {b}"),
        _ => format!(
            "seeds {}",
            seeds
                .iter()
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    Table {
        caption: format!(
            "{caption} Over {over} with the noise on (the reference's and the truth's): the first seed's drive (the one played, 1st) beside the medians over every seed with their distribution-free 95 % intervals (order statistics {k} and {} of {n}; time over the reached drives); max_v_cmd is the largest commanded speed, m/s (planning while driving, the speed at which the robot can still stop within the cells it knows); success counts reached without a collision, collided the drives with one (seeds.csv has every drive).",
            n + 1 - k
        ),
        head: seeds_head(mismatch),
        rows: table_rows,
    }
}

/// The seeds table's head; `mismatch` adds the model-mismatch columns.
fn seeds_head(mismatch: bool) -> Vec<String> {
    let mut head: Vec<String> = [
        "case",
        "grid",
        "planner",
        "mode",
        "steered",
        "seeds",
        "success",
        "time_s 1st",
        "time_s median",
        "max_v_cmd median",
        "xtrack_rms_m 1st",
        "xtrack_rms_m median",
        "collided",
    ]
    .iter()
    .map(ToString::to_string)
    .collect();
    if mismatch {
        head.extend(["diverg_mean_m median", "replay_final_m median"].map(String::from));
    }
    head
}

/// The seeds table's row of one group: its first seed's numbers beside
/// the medians over every seed; `mismatch` adds the model-mismatch columns.
fn seeds_row(g: &SeedGroup, mismatch: bool) -> Vec<String> {
    let s = g.first();
    let mut row = vec![
        s.case.clone(),
        s.grid.clone(),
        s.planner.clone(),
        s.mode.clone(),
        s.localization.clone().unwrap_or_else(|| "truth".into()),
        g.seeds(),
        format!("{}/{}", g.successes(), g.rows.len()),
        s.time_to_goal
            .map_or_else(|| "-".into(), |t| format!("{t:.1}")),
        Estimate::show(g.median(|r| r.time_to_goal), 1),
        Estimate::show(g.median(|r| Some(r.max_v_cmd)), 3),
        format!("{:.4}", s.cross_track_rms),
        Estimate::show(g.median(|r| Some(r.cross_track_rms)), 4),
        format!(
            "{}/{}",
            g.rows
                .iter()
                .filter(|r| r.collisions.unwrap_or(0) > 0)
                .count(),
            g.rows.len()
        ),
    ];
    if mismatch {
        row.push(Estimate::show(g.median(|r| r.divergence_spatial_mean), 4));
        row.push(Estimate::show(g.median(|r| r.mismatch_final), 4));
    }
    row
}

/// The seeds table's rows of `page` that `keep` picks.
fn seed_rows<'a>(
    page: &MainPage<'a>,
    keep: impl Fn(&RunSummaryRow, bool) -> bool,
) -> Vec<&'a RunSummaryRow> {
    page.seeds
        .iter()
        .filter(|r| {
            let own = page.world.case(&r.case).is_ok_and(|c| c.grid == r.grid);
            keep(r, own)
        })
        .collect()
}

/// Whether a run steered by its true pose.
fn on_truth(r: &RunSummaryRow) -> bool {
    !r.on_odometry()
}

/// "on" or "off": whether a run had noise (on the reference or the truth).
fn noise_label(s: &RunSummaryRow) -> &'static str {
    if s.quiet() { "off" } else { "on" }
}

/// Table 1's group of `case` driven by `ctrl` with the noise `noise` ("on"
/// or "off").
fn controller_group<'g, 'a>(
    groups: &'g [SeedGroup<'a>],
    case: &str,
    ctrl: &str,
    noise: &str,
) -> Option<&'g SeedGroup<'a>> {
    groups.iter().find(|g| {
        let s = g.first();
        s.case == case && s.controller == ctrl && noise_label(s) == noise
    })
}

/// The cases where PI's mean cross-track RMS, m, with the noise on lies
/// below P's beyond both 95 % intervals, above, and where they overlap.
fn pi_against_p<'c>(
    groups: &[SeedGroup],
    cases: &[&'c str],
) -> (Vec<&'c str>, Vec<&'c str>, Vec<&'c str>) {
    let xt = |r: &RunSummaryRow| Some(r.cross_track_rms);
    let (mut better, mut worse, mut same) = (Vec::new(), Vec::new(), Vec::new());
    for &c in cases {
        let (Some(p), Some(pi)) = (
            controller_group(groups, c, "p", "on"),
            controller_group(groups, c, "pi", "on"),
        ) else {
            continue;
        };
        let (Some(ep), Some(epi)) = (p.mean(xt), pi.mean(xt)) else {
            continue;
        };
        if epi.below(&ep) {
            better.push(c);
        } else if ep.below(&epi) {
            worse.push(c);
        } else {
            same.push(c);
        }
    }
    (better, worse, same)
}

/// The course's PI against gridnav's PI with the noise on, a phrase per
/// case: its successes and its driven over planned length.
fn course_pi_windup(groups: &[SeedGroup], cases: &[&str]) -> Vec<String> {
    let ratio =
        |r: &RunSummaryRow| (r.planned_length > 0.0).then(|| r.path_length / r.planned_length);
    let mut wound = Vec::new();
    for &c in cases {
        if let (Some(cp), Some(pi)) = (
            controller_group(groups, c, "course-pi", "on"),
            controller_group(groups, c, "pi", "on"),
        ) {
            let ok = cp.successes();
            let r = cp.mean(ratio);
            wound.push(format!(
                "{c} {ok}/{} succeeded, driven/planned {} (PI {})",
                cp.rows.len(),
                Estimate::show(r, 2),
                Estimate::show(pi.mean(ratio), 2),
            ));
        }
    }
    wound
}

/// Question 9's table in words, from its numbers: whether the PI's
/// integral counters the noise (PI against P, noise on, case by case) and
/// where the course's unbounded sums wind up (course-pi against PI).
fn controllers_text(rows: &[RunSummaryRow]) -> String {
    let groups = controller_groups(rows);
    let mut cases: Vec<&str> = Vec::new();
    for g in &groups {
        if !cases.contains(&g.first().case.as_str()) {
            cases.push(&g.first().case);
        }
    }
    let (better, worse, same) = pi_against_p(&groups, &cases);
    let list = |v: &[&str]| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join(", ")
        }
    };
    let mut parts = vec![format!(
        "with the noise on, PI's mean cross-track RMS lies below P's beyond both 95 % intervals on {} of {} cases ({}), above on {} ({}), and the intervals overlap on {} ({}): {}",
        better.len(),
        cases.len(),
        list(&better),
        worse.len(),
        list(&worse),
        same.len(),
        list(&same),
        if better.len() > cases.len() / 2 {
            "the integral does counter the noise"
        } else {
            "gridnav's PI (its integral held by anti-windup and restarted at each waypoint; P is the same controller without it) does not measurably counter the noise on these cases"
        }
    )];
    let wound = course_pi_windup(&groups, &cases);
    if !wound.is_empty() {
        parts.push(format!(
            "the course's PI, whose sums grow every period with no bound, winds up: its distance sum keeps v at the cap after the waypoint is close, and a robot at its speed cap that cannot turn tighter than v/omega_max circles the waypoint until the noise or a pass lets it on, so the driven length grows (noise on: {})",
            wound.join("; ")
        ));
    }
    parts.join("; ")
}

/// Question 8's controller in words: its kind, gains and period, s, and
/// the limits it keeps to.
fn controller_words(w: &World) -> String {
    let lim = &w.robot.limits;
    format!(
        "The {} controller (kp_v {}, ki_v {}, kp_omega {}, ki_omega {}, period {} s) turns the distance and heading to the next waypoint into (v, omega), rate-limited to the acceleration limits ({} m/s^2, {} rad/s^2) and capped at {} m/s and {} rad/s",
        w.control.kind.as_str().to_uppercase(),
        w.control.kp_v,
        w.control.ki_v,
        w.control.kp_omega,
        w.control.ki_omega,
        w.control.period,
        lim.max_accel,
        lim.max_alpha,
        lim.max_speed,
        lim.max_omega
    )
}

/// The executed accelerations' peaks in words: over the drives `rs` (noise
/// on) and over Table 1's `controllers` rows with the noise off.
fn executed_words(rs: &[&RunFiles], controllers: &[RunSummaryRow]) -> String {
    let peak = |g: fn(&RunSummaryRow) -> f64| max_of(rs.iter().map(|r| g(&r.summary)));
    let quiet: Vec<&RunSummaryRow> = controllers
        .iter()
        .filter(|s| noise_label(s) == "off")
        .collect();
    format!(
        "the body's executed |dv/dt| peaked at {:.3} m/s^2 and |domega/dt| at {:.3} rad/s^2 over these drives with the noise on; with it off (Table 1) the peaks are {:.3} and {:.3}: the controller keeps to the limits, and the truth's wheel-speed noise on top of the command adds the rest",
        peak(|s| s.max_dv_dt).unwrap_or(0.0),
        peak(|s| s.max_domega_dt).unwrap_or(0.0),
        max_of(quiet.iter().map(|s| s.max_dv_dt)).unwrap_or(0.0),
        max_of(quiet.iter().map(|s| s.max_domega_dt)).unwrap_or(0.0),
    )
}

/// Question 9's players: the drives `all` of the planned paths, then
/// Table 1's `controller_drives`.
fn drive_players(all: &[Drive], controller_drives: &[Drive]) -> Vec<String> {
    [
        players(
            "play-q9",
            "Play a drive: the body (orange disk, red in contact; collisions marked red as they happen) with its heading and trail, the plan (dashed blue) and the waypoint it drives to (blue ring), the kinematic reference's ghost with its heading (green), over the planning grid's cells (dark: occupied, light: inflated) the physical obstacles the body meets (orange). Choose the drive above.",
            all,
        ),
        players(
            "play-q9t",
            "Play Table 1's drives: each case by P, PI and the course's PI, the noise off and on (the first seed), in the table's order.",
            controller_drives,
        ),
    ]
    .concat()
}

/// Questions 8 and 9: the controller driving the planned paths.
fn drive_section(page: &MainPage, pick: &Pick) -> Result<(Section, [Finding; 2])> {
    let offline = pick.drives(PlannerKind::Offline, DriveMode::PlanThenDrive, true);
    let online = pick.drives(PlannerKind::Online, DriveMode::PlanThenDrive, true);
    let all: Vec<Drive> = offline.iter().chain(&online).copied().collect();
    let rs = files(&all);
    let ctrl = controller_words(page.world);
    let executed = executed_words(&rs, page.controllers);
    let q9 = format!(
        "Every case's offline plan and its online A* path (question 7's) driven plan then drive on the rapier2d body with its noise, the noisy kinematic reference beside it: {}; time to goal {} to {}.",
        outcomes(&rs),
        seconds(min_of(rs.iter().filter_map(|r| r.summary.time_to_goal))),
        seconds(max_of(rs.iter().filter_map(|r| r.summary.time_to_goal)))
    );
    let mut figures = run_figures(&files(&offline), true)?;
    figures.extend(run_figures(&files(&online), false)?);
    figures.push(page.controllers_figure.clone());
    let table1 = controllers_text(page.controllers);
    let section = Section {
        id: "q9".into(),
        title: "8, 9. The controller driving the planned paths".into(),
        text: vec![
            format!("{ctrl}; {executed}."),
            q9.clone(),
            format!("Table 1 (below): {table1}."),
        ],
        players: drive_players(&all, page.controller_drives),
        figures,
        tables: vec![
            run_table(&rs),
            seeds_table(
                &seed_rows(page, |r, own| {
                    own && on_truth(r) && r.drive_mode() == Some(DriveMode::PlanThenDrive)
                }),
                "The drives above over seeds.",
                false,
            ),
            controllers_table(page.controllers),
        ],
        ..Section::default()
    };
    Ok((
        section,
        [
            Finding {
                topic: "8. A controller to a target under the acceleration limits".into(),
                answer: format!("{ctrl}; {executed}"),
                id: "q9".into(),
            },
            Finding {
                topic: "9. The planned paths driven, with motion noise".into(),
                answer: format!("{q9} Table 1: {table1}"),
                id: "q9".into(),
            },
        ],
    ))
}

/// Question 10's off-cell landings in words.
fn off_cell_text(d: &Drive) -> String {
    let f = d.files;
    let events: Vec<String> = anim::decisions(f)
        .iter()
        .filter(|e| e.off_cell())
        .map(|e| {
            let (jx, jy) = e.intended.unwrap_or(e.at);
            format!(
                "at t = {:.1} s it was sent to cell ({jx}, {jy}) and landed in ({}, {})",
                f.trajectory[e.row].t, e.at.0, e.at.1
            )
        })
        .collect();
    let s = &f.summary;
    format!(
        "{} on {}, seed {}, truth noise {}: {}; each time the online A* decided its next move from the cell the robot was in, and the run ended {} after {} decisions.",
        s.case,
        s.grid,
        s.seed,
        s.physics_noise.as_deref().unwrap_or("-"),
        events.join("; "),
        s.outcome,
        s.plans
    )
}

/// Question 10's paragraph on the off-cell search: the example found
/// among its `tried` runs, or that none landed elsewhere.
fn off_cell_example_text(example: Option<&Drive>, tried: usize) -> String {
    let (wind, slip) = crate::study::OFF_CELL_NOISE;
    example.map_or_else(
        || format!("None of the {tried} runs of the search (the online A* planning while driving on the finest grid's cases, seeds {}..={}, the truth's wheel-speed noise {wind} m/s and slip {slip} a period) landed in another cell.", crate::study::OFF_CELL_SEEDS.start(), crate::study::OFF_CELL_SEEDS.end()),
        |d| format!("To show that branch, the main job searched (the cases on the finest grid, seeds {}..={}, the truth's wheel-speed noise raised to {wind} m/s and its slip to {slip} a period) and took the first of its {tried} runs whose robot landed elsewhere: {}", crate::study::OFF_CELL_SEEDS.start(), crate::study::OFF_CELL_SEEDS.end(), off_cell_text(d)),
    )
}

/// The off-cell example's figures, captioned with its seed and noise.
fn off_cell_figures(d: &Drive) -> Result<Vec<Figure>> {
    let s = &d.files.summary;
    Ok(run_figures(&[d.files], false)?
        .into_iter()
        .map(|f| {
            Figure::new(
                format!(
                    "The off-cell example, seed {}, truth noise {}: {}",
                    s.seed,
                    s.physics_noise.as_deref().unwrap_or("-"),
                    f.caption
                ),
                f.svg,
            )
        })
        .collect())
}

/// Question 10: planning while driving.
fn planning_section(page: &MainPage, pick: &Pick) -> Result<(Section, Finding)> {
    let ds = pick.drives(PlannerKind::Online, DriveMode::PlanWhileDrive, true);
    let rs = files(&ds);
    let off: usize = rs.iter().map(|r| r.summary.off_cell).sum();
    let (example, tried) = &page.off_cell;
    let example_text = off_cell_example_text(example.as_ref(), *tried);
    let replanning = pick.drives(PlannerKind::Offline, DriveMode::PlanWhileDrive, true);
    let replanned = files(&replanning);
    let main = format!(
        "The online A* decides one cell at a time; the robot drives to it and the planner decides again from the cell the robot ended in. With the default noise: {}, {} decisions in all, and {off} landings in a cell other than the one decided. Offline A* planning while driving (a plan with full knowledge, followed leg by leg, planned again from wherever a leg ends elsewhere): {}, {} plans in all, {} landings elsewhere; each leg runs to the plan's next corner, so a leg that ends short of its cell is common.",
        outcomes(&rs),
        rs.iter().map(|r| r.summary.plans).sum::<usize>(),
        outcomes(&replanned),
        replanned.iter().map(|r| r.summary.plans).sum::<usize>(),
        replanned.iter().map(|r| r.summary.off_cell).sum::<usize>(),
    );
    let mut figures = Vec::new();
    let mut all = Vec::new();
    if let Some(d) = example {
        figures.extend(off_cell_figures(d)?);
        all.push(*d);
    }
    figures.extend(run_figures(&rs, false)?);
    all.extend(ds.iter().copied());
    all.extend(replanning.iter().copied());
    let section = Section {
        id: "q10".into(),
        title: "10. Planning while driving".into(),
        text: vec![main.clone(), example_text.clone()],
        players: players(
            "play-q10",
            "Play a drive planned while driving: the cells decided so far (dashed blue) and the target (blue ring), the 8 cells sensed at each decision (yellow), and a landing in another cell (red: the cell it was sent to, dashed: where it landed). The first drive is the off-cell example, then the online A*'s, then offline A*'s planning while driving.",
            &all,
        ),
        figures,
        tables: vec![
            run_table(&all.iter().map(|d| d.files).collect::<Vec<_>>()),
            seeds_table(
                &seed_rows(page, |r, own| {
                    own && on_truth(r) && r.drive_mode() == Some(DriveMode::PlanWhileDrive)
                }),
                "The drives planned while driving over seeds.",
                false,
            ),
        ],
        ..Section::default()
    };
    Ok((
        section,
        Finding {
            topic: "10. Plan while driving; replan from where the robot lands".into(),
            answer: format!("{main} {example_text}"),
            id: "q10".into(),
        },
    ))
}

/// Question 11's drives: the online A* planning while driving, on its
/// case's own grid and then on the others, of the cases driven so on more
/// than one grid.
fn across_grid_drives<'a>(page: &MainPage<'a>, pick: &Pick<'_, 'a>) -> Vec<Drive<'a>> {
    let on_more = |d: &Drive| {
        page.runs
            .iter()
            .filter(|o| {
                let (a, b) = (&o.files.summary, &d.files.summary);
                a.case == b.case
                    && a.planner_kind() == Some(PlannerKind::Online)
                    && a.drive_mode() == Some(DriveMode::PlanWhileDrive)
            })
            .count()
            > 1
    };
    pick.drives(PlannerKind::Online, DriveMode::PlanWhileDrive, true)
        .into_iter()
        .chain(pick.drives(PlannerKind::Online, DriveMode::PlanWhileDrive, false))
        .filter(on_more)
        .collect()
}

/// Whether two rows are the same drive (case, grid, planner and mode),
/// whatever their seeds.
fn same_drive(s: &RunSummaryRow, r: &RunSummaryRow) -> bool {
    (
        s.case.as_str(),
        s.grid.as_str(),
        s.planner.as_str(),
        s.mode.as_str(),
    ) == (
        r.case.as_str(),
        r.grid.as_str(),
        r.planner.as_str(),
        r.mode.as_str(),
    )
}

/// Question 11's figures: each case's coarse-against-fine SVG, captioned.
fn resolution_side_by_side(resolution: &[(String, String)]) -> Vec<Figure> {
    resolution
        .iter()
        .map(|(c, svg)| {
            Figure::new(
                format!("{c} planned while driving on each grid, side by side: the same physical world (its obstacles orange and named), the planning cells differ."),
                svg.clone(),
            )
        })
        .collect()
}

/// Question 11: the cases driven on more than one grid.
fn across_grids_section(page: &MainPage, pick: &Pick) -> (Section, Finding) {
    let ds = across_grid_drives(page, pick);
    let rs = files(&ds);
    let picked = |r: &RunSummaryRow| rs.iter().any(|f| same_drive(&f.summary, r));
    let seeds = seed_rows(page, |r, _| on_truth(r) && picked(r));
    let text = across_grids_text(
        &rs,
        &seeds,
        &page.world.robot.limits,
        page.world.control.period,
    );
    let section = Section {
        id: "q11".into(),
        title: "11. Coarse against fine".into(),
        text: vec![text.clone()],
        players: players(
            "play-q11",
            "Play a coarse case planned while driving on its own grid and on the finest.",
            &ds,
        ),
        figures: resolution_side_by_side(page.resolution),
        tables: vec![
            run_table(&rs),
            seeds_table(&seeds, "The same drives over seeds.", false),
        ],
        ..Section::default()
    };
    (
        section,
        Finding {
            topic: "11. The coarse cases driven while planning on the fine and the coarse grid"
                .into(),
            answer: text,
            id: "q11".into(),
        },
    )
}

/// Question 11's sentence on one grid `(name, cell side in m)`, written to
/// `text`: its drives' outcomes, clearance, times and commanded speeds, and
/// the speed from which braking stops within one cell. Returns the grid's
/// cell side, m, the speed its sensing allows, m/s, and the mean time to
/// goal over the seeds, s (when one reached).
fn write_grid(
    text: &mut String,
    (g, res): (&str, f64),
    runs: &[&RunFiles],
    seeds: &[&RunSummaryRow],
    limits: &crate::world::RobotLimits,
    period: f64,
) -> Option<(f64, f64, f64)> {
    let on: Vec<&RunFiles> = runs
        .iter()
        .copied()
        .filter(|r| r.summary.grid == g)
        .collect();
    let over: Vec<&RunSummaryRow> = seeds.iter().copied().filter(|r| r.grid == g).collect();
    let times: Vec<f64> = over.iter().filter_map(|r| r.time_to_goal).collect();
    let caps: Vec<f64> = over.iter().map(|r| r.max_v_cmd).collect();
    let stop = crate::control::braking_speed(res, 0.0, limits.max_accel, period);
    let point = crate::output::page::spread::mean(&times)
        .map(|m| (res, stop.min(limits.max_speed), m.value));
    let _ = write!(
        text,
        " On {g} ({res} m cells): {}, the smallest clearance was {}, the mean time to goal {} (over the seeds {}); the commanded speed peaked at {} m/s ({} to {} over the seeds' drives): a robot that knows the cell it is sent to and no further must stop within it, and braking at {} m/s^2 one period late stops within one {res} m cell from {:.3} m/s{}.",
        outcomes(&on),
        metres(min_of(on.iter().filter_map(|r| r.summary.min_clearance))),
        seconds(mean_of(on.iter().filter_map(|r| r.summary.time_to_goal))),
        Estimate::show(crate::output::page::spread::mean(&times), 1),
        max_of(on.iter().map(|r| r.summary.max_v_cmd))
            .map_or_else(|| "-".into(), |v| format!("{v:.3}")),
        min_of(caps.iter().copied()).map_or_else(|| "-".into(), |v| format!("{v:.3}")),
        max_of(caps.iter().copied()).map_or_else(|| "-".into(), |v| format!("{v:.3}")),
        limits.max_accel,
        stop,
        if stop >= limits.max_speed {
            format!(
                ", above the {} m/s speed cap, which binds instead",
                limits.max_speed
            )
        } else {
            " (a little more on a diagonal or while the next cell is decided)".to_string()
        },
    );
    point
}

/// Question 11's paragraph, from the drives on more than one grid (and
/// the same drives over seeds): outcomes, clearance and times, and the
/// speed cap that sensing one cell ahead sets on each grid.
fn across_grids_text(
    runs: &[&RunFiles],
    seeds: &[&RunSummaryRow],
    limits: &crate::world::RobotLimits,
    period: f64,
) -> String {
    let mut grids: Vec<(&str, f64)> = Vec::new();
    for r in runs {
        let s = &r.summary;
        if !grids.iter().any(|(g, _)| *g == s.grid) {
            grids.push((&s.grid, s.resolution));
        }
    }
    if runs.is_empty() {
        return "No case of this world has a grid coarser than the finest preset.".into();
    }
    let truth = runs[0].summary.truth.clone().unwrap_or_else(|| "-".into());
    // Per grid: cell side, the speed its sensing allows, the median time.
    let mut summary: Vec<(f64, f64, f64)> = Vec::new();
    let mut text = format!(
        "Each case whose grid is coarser than the finest preset, planned while driving by the online A* on its own grid and on the finest, in one physical world (obstacles as {truth}, whatever the planning grid)."
    );
    for (g, res) in grids {
        if let Some(point) = write_grid(&mut text, (g, res), runs, seeds, limits, period) {
            summary.push(point);
        }
    }
    // The finest grid slower than the coarsest, under a lower cap: say so.
    summary.sort_by(|a, b| a.0.total_cmp(&b.0));
    if let (Some(fine), Some(coarse)) = (summary.first(), summary.last())
        && fine.0 < coarse.0
        && fine.1 < coarse.1
        && fine.2 > coarse.2
    {
        let _ = write!(
            text,
            " So the {} m grid's drives take longer (mean over the seeds {:.1} s against {:.1} s) for the speed the sensing allows ({:.3} against {:.3} m/s), not for the path.",
            fine.0, fine.2, coarse.2, fine.1, coarse.1
        );
    }
    text
}

/// Question 12's paragraph on collisions and divergence over every drive.
fn divergence_text(runs: &[&RunFiles]) -> String {
    let s: Vec<&RunSummaryRow> = runs.iter().map(|r| &r.summary).collect();
    format!(
        "Every drive of the sections above: {}. The kinematic reference, running its own closed loop, stays on average {} from the body's path (largest {}), and the body lags it along the path by {} on average; the body's own commands replayed on the noise-free unicycle end on average {} from the body (largest {}): that gap is what the unicycle model misses of the body, its noise and its dynamics together (and any contact that held the body while the replay drove on); the next section separates the noise from the dynamics.",
        outcomes(runs),
        metres(mean_of(s.iter().filter_map(|r| r.divergence_spatial_mean))),
        metres(max_of(s.iter().filter_map(|r| r.divergence_spatial_max))),
        mean_of(s.iter().filter_map(|r| r.divergence_lag_mean))
            .map_or_else(|| "-".to_string(), |x| format!("{x:.2} s")),
        metres(mean_of(s.iter().filter_map(|r| r.mismatch_final))),
        metres(max_of(s.iter().filter_map(|r| r.mismatch_max))),
    )
}

/// Question 12's paragraph on model mismatch with the truth's noise on and
/// off.
fn mismatch_text(rows: &[RunSummaryRow]) -> String {
    let on_truth = |r: &&RunSummaryRow| !r.on_odometry();
    let by = |none: bool| -> Vec<&RunSummaryRow> {
        rows.iter()
            .filter(on_truth)
            .filter(|r| r.truth_quiet() == none)
            .collect()
    };
    let odometry: Vec<&RunSummaryRow> = rows.iter().filter(|r| !on_truth(r)).collect();
    let part = |rs: &[&RunSummaryRow]| {
        format!(
            "the reference stays {} from the body's path on average and the replayed commands end {} from it",
            metres(mean_of(rs.iter().filter_map(|r| r.divergence_spatial_mean))),
            metres(mean_of(rs.iter().filter_map(|r| r.mismatch_final)))
        )
    };
    format!(
        "Each case's offline plan driven on the dynamic body with its own noise (wheel speed, slip, wheel radius, track width and mass errors drawn from the seed) and without. With the noise, {}; without it, {}. Without noise what is left is the dynamics (the body's inertia, its speed loop's lag and its motor limits against the unicycle that does at once what it is told) and, in a drive that touched an obstacle, the contact that held the body while the replay drove on (mismatch.csv has every number, its collisions column among them).",
        part(&by(false)),
        part(&by(true))
    ) + &odometry_text(&odometry)
}

/// Question 12's sentences on the drives that steered by wheel odometry.
fn odometry_text(rows: &[&RunSummaryRow]) -> String {
    if rows.is_empty() {
        return String::new();
    }
    let reached = rows.iter().filter(|r| r.success == Some(true)).count();
    format!(
        " Driven again with the noise on but steered by the body's wheel odometry instead of its true pose (the rows whose localization is odometry), {reached} of {} drives succeed; the odometry ends on average {} from the truth (largest {}), and the robot ends on average {} from the goal point (it drives to where it believes the goal is, and a drive whose estimate has drifted can stall or run out of time). Odometry integrates the encoders through the nominal wheels and track, so the drawn wheel radii, track and slip turn into a drift that grows with the distance driven; the kinematic reference, which knows its pose, stays on average {} from the body's path.",
        rows.len(),
        metres(mean_of(
            rows.iter().filter_map(|r| r.localization_error_final)
        )),
        metres(max_of(rows.iter().filter_map(|r| r.localization_error_max))),
        metres(mean_of(rows.iter().map(|r| r.final_distance))),
        metres(mean_of(
            rows.iter().filter_map(|r| r.divergence_spatial_mean)
        )),
    )
}

fn mismatch_table(rows: &[RunSummaryRow]) -> Table {
    let head = [
        "case",
        "physics_noise",
        "localization",
        "success",
        "time_s",
        "ref_time_s",
        "diverg_mean_m",
        "diverg_max_m",
        "lag_mean_s",
        "mismatch_final_m",
        "mismatch_max_m",
        "odometry_err_m",
    ];
    let f = |v: Option<f64>, d: usize| v.map_or_else(|| "-".to_string(), |x| format!("{x:.d$}"));
    let body = rows
        .iter()
        .map(|s| {
            vec![
                s.case.clone(),
                s.physics_noise.clone().unwrap_or_else(|| "-".into()),
                s.localization.clone().unwrap_or_else(|| "-".into()),
                crate::output::text::yes_no(s.success).to_string(),
                f(s.time_to_goal, 1),
                f(s.ref_time_to_goal, 1),
                f(s.divergence_spatial_mean, 4),
                f(s.divergence_spatial_max, 4),
                f(s.divergence_lag_mean, 2),
                f(s.mismatch_final, 4),
                f(s.mismatch_max, 4),
                f(s.localization_error_final, 4),
            ]
        })
        .collect();
    Table {
        caption: "Model mismatch per case: the truth's noise on and off, and steered by odometry; odometry_err_m is the odometry's final distance from the truth (mismatch.csv).".into(),
        head: head.iter().map(ToString::to_string).collect(),
        rows: body,
    }
}

/// The cases of `rs`, each once, in their order.
fn cases_of<'a>(rs: &[&'a RunFiles]) -> Vec<&'a str> {
    let mut cases: Vec<&str> = Vec::new();
    for r in rs {
        if !cases.contains(&r.summary.case.as_str()) {
            cases.push(&r.summary.case);
        }
    }
    cases
}

/// One case among changing obstacles in words: each planner's outcome
/// and its collisions, if any.
fn dynamic_case_text(rs: &[&RunFiles], case: &str) -> String {
    let of: Vec<String> = rs
        .iter()
        .filter(|r| r.summary.case == case)
        .map(|r| {
            let s = &r.summary;
            format!(
                "{} {}{}",
                s.planner,
                s.outcome,
                s.collisions
                    .filter(|&n| n > 0)
                    .map_or_else(String::new, |n| format!(" ({n} collisions)"))
            )
        })
        .collect();
    format!("{case}: {}", of.join(", "))
}

/// Question 12's changing obstacles.
fn dynamic_section(page: &MainPage) -> Result<Option<(Section, Finding)>> {
    let Some((world, ds)) = page.dynamic else {
        return Ok(None);
    };
    let rs = files(ds);
    let cases = cases_of(&rs);
    // The cases where the planners' outcomes differ are the ones to see.
    let differs = |case: &str| {
        let of: Vec<&&RunFiles> = rs.iter().filter(|r| r.summary.case == case).collect();
        of.iter()
            .any(|r| r.summary.success != of[0].summary.success)
    };
    let shown: Vec<&str> = cases.iter().copied().filter(|c| differs(c)).collect();
    let per_case: Vec<String> = cases.iter().map(|c| dynamic_case_text(&rs, c)).collect();
    let figures = run_figures(
        &rs.iter()
            .copied()
            .filter(|r| shown.is_empty() || shown.contains(&r.summary.case.as_str()))
            .collect::<Vec<_>>(),
        false,
    )?;
    let answer = format!(
        "In {} ({}): {}.",
        world.name,
        world.description,
        per_case.join("; ")
    );
    let section = Section {
        id: "q12d".into(),
        title: "12. Changing obstacles".into(),
        nav: "12 changing obstacles".into(),
        text: vec![format!(
            "{answer} The offline plan is made once with the obstacles of t = 0 and driven blind; the course's online A* senses its 8 neighbours each move; D* Lite senses within one cell and repairs its plan as the obstacles it sees change. The figures are the cases where the planners' outcomes differ ({}).",
            if shown.is_empty() {
                "none: all shown".to_string()
            } else {
                shown.join(", ")
            }
        )],
        players: players(
            "play-q12",
            "Play a drive among changing obstacles: the obstacles that change (brown) where they are at that time, every second, over the cells of those that never do; the body (orange, red in contact), its waypoint (blue ring), the cells decided so far (dashed blue) and sensed (yellow), the reference's ghost (green).",
            ds,
        ),
        figures,
        tables: vec![run_table(&rs)],
    };
    Ok(Some((
        section,
        Finding {
            topic: "12. Changing obstacles: offline, online A*, D* Lite".into(),
            answer,
            id: "q12d".into(),
        },
    )))
}

/// Questions 1 to 7: the grids and the plans, with their answers.
fn plan_sections(page: &MainPage, pick: &Pick) -> Result<(Vec<Section>, Vec<Finding>)> {
    let prose = Prose::of(page.world);
    let coarse_off = pick.plans(true, PlannerKind::Offline);
    let coarse_on = pick.plans(true, PlannerKind::Online);
    let fine_off = pick.plans(false, PlannerKind::Offline);
    let fine_on = pick.plans(false, PlannerKind::Online);
    let q1 = format!("{}: {}", prose.coarse, grid_numbers(coarse_off.first()));
    let q3 = plan_numbers(&coarse_off);
    let q5 = online_against_offline(&coarse_on, &coarse_off);
    let q6 = format!(
        "{}, inflated by {} m ({}): {}",
        prose.fine,
        prose.fine_inflation,
        prose.fine_shape,
        grid_numbers(fine_off.first())
    );
    let q7 = online_against_offline(&fine_on, &fine_off);
    let online_text = "The course's online A*: the robot senses only its 8 neighbouring cells, moves to the best of them by cost so far plus heuristic, and never returns; the open set does not accumulate and the path is the cells visited.";
    let mut sections = vec![
        plan_section(
            "q1",
            "1, 3. The coarse grid and offline A*",
            vec![format!(
                "{q1}. Offline A* under the course cost model (Chebyshev heuristic) with full knowledge: {q3}."
            )],
            &coarse_off,
        )?,
        plan_section(
            "q4",
            "4, 5. Online A* on the coarse cases",
            vec![format!("{online_text} {q5}.")],
            &coarse_on,
        )?,
        plan_section(
            "q6",
            &format!("6. The fine grid with {} m inflation", prose.fine_inflation),
            vec![format!(
                "{q6}: each obstacle's cells occupied and the cells within {} m inflated, so that a path through free cells keeps the robot clear. Offline A*: {}.",
                prose.fine_inflation,
                plan_numbers(&fine_off)
            )],
            &fine_off,
        )?,
        plan_section(
            "q7",
            "7. Online A* on the fine cases",
            vec![format!("{online_text} {q7}.")],
            &fine_on,
        )?,
    ];
    // A world without a coarse grid has no coarse section: its summary
    // rows say so and link to the page's top.
    sections.retain(|sec| !sec.figures.is_empty());
    let shown: Vec<String> = sections.iter().map(|sec| sec.id.clone()).collect();
    Ok((sections, plan_findings(&shown, [q1, q3, q5, q6, q7])))
}

/// Questions 1, 3, 5, 6 and 7's findings from their answers, in that
/// order, each linked to its section when `shown` holds it (else to the
/// summary).
fn plan_findings(shown: &[String], [q1, q3, q5, q6, q7]: [String; 5]) -> Vec<Finding> {
    let answer = |q: &str, a: String, id: &str| Finding {
        topic: q.into(),
        answer: a,
        id: if shown.iter().any(|s| s == id) {
            id.into()
        } else {
            "summary".into()
        },
    };
    vec![
        answer("1. The coarse grid, obstacle cells marked", q1, "q1"),
        answer("3. Offline A* on the coarse cases", q3, "q1"),
        answer("4, 5. Online A* on the coarse cases", q5, "q4"),
        answer("6. The fine grid with inflation", q6, "q6"),
        answer("7. Online A* on the fine cases", q7, "q7"),
    ]
}

/// Question 12's collisions and model-mismatch sections, and its answer.
fn collision_sections(page: &MainPage) -> (Vec<Section>, Finding) {
    let mut sections = Vec::new();
    let every: Vec<&RunFiles> = page.runs.iter().map(|d| d.files).collect();
    let divergence = divergence_text(&every);
    sections.push(Section {
        id: "q12".into(),
        title: "12. Collisions and model divergence".into(),
        nav: "12 collisions".into(),
        text: vec![divergence.clone()],
        tables: vec![
            run_table(&every),
            seeds_table(
                &seed_rows(page, |r, _| on_truth(r)),
                "Every drive above over seeds.",
                false,
            ),
        ],
        ..Section::default()
    });
    let mismatch = mismatch_text(page.mismatch);
    sections.push(Section {
        id: "q12m".into(),
        title: "12. Model mismatch, with the truth's noise on and off".into(),
        nav: "12 mismatch".into(),
        text: vec![mismatch],
        figures: vec![page.mismatch_figure.clone()],
        players: players(
            "play-q12m",
            "Play the offline drives with the truth's noise off: the ghost (green) is the kinematic reference with its own noise.",
            page.noise_off_drives,
        ),
        tables: vec![
            mismatch_table(page.mismatch),
            seeds_table(
                &seed_rows(page, |r, own| {
                    own && r.planner_kind() == Some(PlannerKind::Offline) && r.drive_mode() == Some(DriveMode::PlanThenDrive)
                }),
                "The mismatch with the truth's noise on, steered by the true pose and by odometry, over seeds.",
                true,
            ),
        ],
    });
    (
        sections,
        Finding {
            topic: "12. Collisions, noise and model mismatch".into(),
            answer: divergence,
            id: "q12".into(),
        },
    )
}

/// The resolution sweep's section: what resolution alone buys, with the
/// sweep's first figures.
fn resolution_section(page: &MainPage) -> Section {
    Section {
        id: "res".into(),
        title: "What resolution buys".into(),
        nav: "resolution".into(),
        text: vec![format!(
            "A study of what resolution alone buys: the physical world, the robot and the planning margin stay the same (the inflation held in metres for every case and resolution: a cell is inflated when its centre is closer than the inflation to an obstacle's cell), and only the planning grid's cell side changes. Each point is every seed's run; the figures show the success rate with its 95 % interval, the outcomes by cause, and each metric's median with its p10-p90 bar against the planning resolution, a panel per case (sweep/ has every run, the aggregate and each figure full size). The finding: {}",
            page.sweep_answer
        )],
        // The success rate, the outcomes, time to goal, planning effort,
        // clearance and tracking, each linked to its file under sweep/.
        figures: page
            .sweep
            .iter()
            .take(6)
            .map(|f| Figure {
                href: format!("sweep/{}", f.href),
                ..f.clone()
            })
            .collect(),
        ..Section::default()
    }
}

/// The report page of the main job: the summary, then one section per
/// question group of the assignment with its prose, figures, drives and
/// tables.
///
/// # Errors
/// As the figures' drawing.
pub fn main_job_page(page: &MainPage) -> Result<String> {
    let pick = Pick { page };
    let (mut sections, mut answers) = plan_sections(page, &pick)?;
    let (heuristics, h_answer) = heuristics_section(page);
    sections.insert(1, heuristics);
    answers.insert(1, h_answer);
    let (drive, drive_answers) = drive_section(page, &pick)?;
    sections.push(drive);
    answers.extend(drive_answers);
    let (planning, p_answer) = planning_section(page, &pick)?;
    sections.push(planning);
    answers.push(p_answer);
    let (across, a_answer) = across_grids_section(page, &pick);
    sections.push(across);
    answers.push(a_answer);
    let (q12, q12_answer) = collision_sections(page);
    sections.extend(q12);
    answers.push(q12_answer);
    sections.push(trap_section(page)?);
    if let Some((dynamic, d_answer)) = dynamic_section(page)? {
        sections.push(dynamic);
        answers.push(d_answer);
    }
    sections.push(resolution_section(page));
    answers.push(Finding {
        topic: "What resolution buys".into(),
        answer: page.sweep_answer.clone(),
        id: "res".into(),
    });
    let w = page.world;
    Ok(html(
        &format!("gridnav: the {} study", w.name),
        &format!(
            "World {} from {}: {}. Produced by gridnav {} (the main job); every figure is also an SVG file under this folder, and every number is in its CSV files.",
            w.name,
            w.source,
            w.description,
            env!("CARGO_PKG_VERSION")
        ),
        Some(Summary {
            heading: "Summary: each question and its answer",
            columns: ["question", "answer"],
            rows: &answers,
        }),
        &sections,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_seeds_caption_says_the_seeds_and_ranks_it_was_given() {
        let rows: Vec<RunSummaryRow> = (3..=12)
            .map(|seed| RunSummaryRow {
                seed,
                case: "fine-A".into(),
                ..RunSummaryRow::default()
            })
            .collect();
        let refs: Vec<&RunSummaryRow> = rows.iter().collect();
        let t = seeds_table(&refs, "", false);
        // 10 seeds: the 95 % median interval is order statistics 2 and 9.
        assert!(t.caption.contains("Over seeds 3 to 12 "), "{}", t.caption);
        assert!(
            t.caption.contains("order statistics 2 and 9 of 10"),
            "{}",
            t.caption
        );
    }
}
