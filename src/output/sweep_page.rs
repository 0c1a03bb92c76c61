//! `sweep.html` and the sweep's figures (`figure-N.svg` beside it), from
//! its aggregate: small multiples, a panel per case (or per planner when
//! the cases do not vary, else per group of the other axes), on a log axis
//! of the swept resolutions.

use std::fmt::Write as _;
use std::path::Path;

use super::Outputs;
use super::figures::{
    BandFigure, BandPanel, BandPoint, BandSeries, OutcomeFigure, OutcomePanel, OutcomePoint,
    OutcomeSeries, ScatterFigure, ScatterPoint,
};
use super::report::{Figure, Section, Table, html};
use super::sweep::{AggregateRow, Manifest};
use crate::error::Result;
use crate::study::sweep::SweepSpec;
use crate::world::World;

/// What a sweep is, for the opening of its page.
#[derive(Debug, Clone, Copy)]
pub struct SweepInfo<'a> {
    /// The world it ran on (its name; its robot's radius marks the groups
    /// planned with a smaller margin).
    pub world: &'a World,
    /// Its manifest (`sweep.toml`): the `--world` argument, the axes as
    /// given, the shard.
    pub manifest: &'a Manifest,
    /// The axes as resolved on the world.
    pub spec: &'a SweepSpec,
    /// Its folder, where the page and its figures go.
    pub dir: &'a Path,
}

/// A group's axis values other than the resolution, those that vary:
/// (axis, value).
fn parts(a: &AggregateRow) -> Vec<(&'static str, &str)> {
    [
        ("case", &a.case),
        ("inflation", &a.inflation),
        ("planner", &a.planner),
        ("heuristic", &a.heuristic),
        ("mode", &a.mode),
        ("controller", &a.controller),
        ("noise", &a.noise),
        ("physics_noise", &a.physics_noise),
    ]
    .into_iter()
    .map(|(k, v)| (k, v.as_str()))
    .filter(|(_, v)| *v != "all")
    .collect()
}

/// An axis value as a label shows it: the numbers and noises with their
/// axis's name (`inflation 0.3 m`), the names as they are.
fn shown(axis: &str, value: &str) -> String {
    match axis {
        "inflation" => format!("inflation {value} m"),
        "noise" => format!("noise {value}"),
        "physics_noise" => format!("physics noise {value}"),
        _ => value.to_string(),
    }
}

/// `parts` as a label.
fn joined(parts: &[(&str, &str)]) -> String {
    parts
        .iter()
        .map(|(k, v)| shown(k, v))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The label of a group: its axis values other than the resolution (those
/// that vary), or `all runs`.
fn series_label(a: &AggregateRow) -> String {
    let p = parts(a);
    if p.is_empty() {
        "all runs".into()
    } else {
        joined(&p)
    }
}

/// The axis the panels are: `case` when the cases vary, else `planner`
/// when the planners do, else none (a panel a group).
fn panel_axis(agg: &[AggregateRow]) -> Option<&'static str> {
    ["case", "planner"]
        .into_iter()
        .find(|axis| agg.iter().any(|a| parts(a).iter().any(|(k, _)| k == axis)))
}

/// A group's panel and its series within the panel.
fn panel_of(a: &AggregateRow, axis: Option<&str>) -> (String, String) {
    let p = parts(a);
    match axis {
        Some(axis) => {
            let panel = p
                .iter()
                .find(|(k, _)| *k == axis)
                .map_or("all", |(_, v)| *v);
            let rest: Vec<(&str, &str)> = p.iter().copied().filter(|(k, _)| *k != axis).collect();
            (panel.to_string(), joined(&rest))
        }
        None => (series_label(a), String::new()),
    }
}

/// Panels of series: each panel's label with its series' labels and
/// items.
type Panels<T> = Vec<(String, Vec<(String, Vec<T>)>)>;

/// The groups of `agg` arranged as panels of series, each series' items
/// made by `item` (groups it gives `None` are left out), in order of first
/// appearance; items sorted fine to coarse.
fn arrange<T>(
    agg: &[AggregateRow],
    item: &dyn Fn(&AggregateRow) -> Option<T>,
    resolution: fn(&T) -> f64,
) -> Panels<T> {
    let axis = panel_axis(agg);
    let mut panels: Panels<T> = Vec::new();
    for a in agg {
        let Some(x) = item(a) else { continue };
        let (panel, series) = panel_of(a, axis);
        let at = if let Some(i) = panels.iter().position(|(p, _)| *p == panel) {
            i
        } else {
            panels.push((panel, Vec::new()));
            panels.len() - 1
        };
        let lines = &mut panels[at].1;
        match lines.iter_mut().find(|(s, _)| *s == series) {
            Some((_, v)) => v.push(x),
            None => lines.push((series, vec![x])),
        }
    }
    for (_, lines) in &mut panels {
        for (_, v) in lines.iter_mut() {
            v.sort_by(|p, q| resolution(p).total_cmp(&resolution(q)));
        }
    }
    panels
}

/// The swept resolutions of `agg`, fine to coarse.
fn resolutions(agg: &[AggregateRow]) -> Vec<f64> {
    let mut r: Vec<f64> = agg.iter().map(|a| a.resolution).collect();
    r.sort_by(f64::total_cmp);
    r.dedup();
    r
}

/// A figure of `value` (a point with its band) against resolution.
fn band_figure(
    agg: &[AggregateRow],
    title: String,
    y_label: &str,
    band_label: &str,
    y_range: Option<(f64, f64)>,
    value: &dyn Fn(&AggregateRow) -> Option<BandPoint>,
) -> BandFigure {
    BandFigure {
        title,
        y_label: y_label.into(),
        band_label: band_label.into(),
        resolutions: resolutions(agg),
        y_range,
        panels: arrange(agg, value, |p| p.resolution)
            .into_iter()
            .map(|(label, lines)| BandPanel {
                label,
                series: lines
                    .into_iter()
                    .map(|(label, points)| BandSeries { label, points })
                    .collect(),
            })
            .collect(),
    }
}

/// The outcome figure: each group's runs by outcome against resolution.
fn outcome_figure(agg: &[AggregateRow]) -> OutcomeFigure {
    let point = |a: &AggregateRow| {
        Some(OutcomePoint {
            resolution: a.resolution,
            counts: a.outcomes(),
        })
    };
    OutcomeFigure {
        title: "how the runs ended against resolution".into(),
        resolutions: resolutions(agg),
        panels: arrange(agg, &point, |p| p.resolution)
            .into_iter()
            .map(|(label, lines)| OutcomePanel {
                label,
                series: lines
                    .into_iter()
                    .map(|(label, points)| OutcomeSeries { label, points })
                    .collect(),
            })
            .collect(),
    }
}

/// The metrics drawn against resolution after the success rate and the
/// outcomes, in order: (column, axis label).
const METRIC_FIGURES: [(&str, &str); 8] = [
    ("time_to_goal", "time to goal, s"),
    ("expanded", "planning effort, cells expanded"),
    ("min_clearance", "smallest clearance, m"),
    ("cross_track_rms", "cross-track RMS, m"),
    ("collisions", "collision episodes"),
    ("planned_length", "planned path length, m"),
    ("path_length", "length driven, m"),
    ("divergence_spatial_mean", "body to reference path, mean, m"),
];

/// The sweep's figures, each with its file name (`figure-N.svg`, from 1)
/// as its link: the success rate, the outcomes, each metric against
/// resolution, and planning effort against time to goal.
///
/// # Errors
/// Drawing errors.
pub fn sweep_figures(agg: &[AggregateRow]) -> Result<Vec<Figure>> {
    let mut figures = Vec::new();
    let success = band_figure(
        agg,
        "success rate (reached, no collision) against resolution".into(),
        "success rate",
        "rate; bar: 95 % interval",
        Some((-0.04, 1.04)),
        &|a| {
            Some(BandPoint {
                resolution: a.resolution,
                value: a.success_rate,
                low: a.success_low,
                high: a.success_high,
            })
        },
    );
    figures.push(Figure::new(
        "Success rate: reached without a collision, with its 95 % Wilson interval.",
        super::band_svg(&success)?,
    ));
    figures.push(Figure::new(
        "How the runs ended: reached (with or without a collision on the way), collided (stopped at a contact), stuck, timeout, no path; a bar's height is its runs.",
        super::plot::outcome_svg(&outcome_figure(agg))?,
    ));
    for (metric, label) in METRIC_FIGURES {
        let f = band_figure(
            agg,
            format!(
                "{} against resolution",
                label.split(", ").next().unwrap_or(label)
            ),
            label,
            "median; bar: p10 to p90",
            None,
            &|a| {
                Some(BandPoint {
                    resolution: a.resolution,
                    value: a.stat(&format!("{metric}_median"))?,
                    low: a.stat(&format!("{metric}_p10"))?,
                    high: a.stat(&format!("{metric}_p90"))?,
                })
            },
        );
        if f.panels.is_empty() {
            continue;
        }
        figures.push(Figure::new(
            format!("{label}: median over the runs, bar from p10 to p90."),
            super::band_svg(&f)?,
        ));
    }
    let scatter = ScatterFigure {
        title: "planning effort against time to goal (medians, a point per group)".into(),
        x_label: "cells expanded".into(),
        y_label: "time to goal, s".into(),
        points: agg
            .iter()
            .filter_map(|a| {
                Some(ScatterPoint {
                    label: series_label(a),
                    x: a.stat("expanded_median")?,
                    y: a.stat("time_to_goal_median")?,
                })
            })
            .collect(),
    };
    figures.push(Figure::new(
        "What planning effort buys in time to goal: each group's medians, a point per resolution.",
        super::scatter_svg(&scatter)?,
    ));
    for (i, f) in figures.iter_mut().enumerate() {
        f.href = figure_name(i);
    }
    Ok(figures)
}

/// The file of the sweep's figure `i` (from 0): `figure-{i+1}.svg`.
pub fn figure_name(i: usize) -> String {
    format!("figure-{}.svg", i + 1)
}

/// Seeds as a reader reads them: `1 to 20` when consecutive, else a list.
fn seeds_text(seeds: &[u64]) -> String {
    match (seeds.first(), seeds.last()) {
        (Some(a), Some(b)) if seeds.len() > 2 && seeds.windows(2).all(|w| w[1] == w[0] + 1) => {
            format!("{a} to {b} ({} seeds)", seeds.len())
        }
        _ => seeds
            .iter()
            .map(u64::to_string)
            .collect::<Vec<_>>()
            .join(", "),
    }
}

/// `values` joined, or `fallback` when the axis keeps the world's value.
fn values<T: std::fmt::Display>(v: &[Option<T>], unit: &str, fallback: &str) -> String {
    if v.iter().all(Option::is_none) {
        return fallback.into();
    }
    v.iter()
        .map(|x| {
            x.as_ref()
                .map_or_else(|| fallback.to_string(), |x| format!("{x}{unit}"))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The sweep's axes and their values, as a table.
fn axes_table(info: &SweepInfo<'_>) -> Table {
    let s = info.spec;
    let names = |v: Vec<String>| v.join(", ");
    let mut rows: Vec<(&str, String)> = vec![
        ("cases", names(s.cases.clone())),
        (
            "resolutions",
            values(&s.resolutions, " m", "each case's grid preset"),
        ),
        (
            "inflations",
            values(&s.inflations, " m", "each case's grid preset's"),
        ),
        (
            "planners",
            names(s.planners.iter().map(ToString::to_string).collect()),
        ),
        (
            "heuristics",
            values(&s.heuristics, "", "the cost model's tight one"),
        ),
        (
            "modes",
            names(s.modes.iter().map(ToString::to_string).collect()),
        ),
        ("controllers", values(&s.controllers, "", "the world's")),
    ];
    for (name, g) in crate::study::sweep::GAIN_NAMES.iter().zip(&s.gains) {
        rows.push((name, values(g, "", "the world's")));
    }
    rows.extend([
        ("noise", values(&s.noise, "", "the world's")),
        ("physics noise", values(&s.physics_noise, "", "the world's")),
        ("seeds", seeds_text(&s.seeds)),
        ("model", s.model.to_string()),
        ("cost model", s.cost_model.to_string()),
        ("robot radius", format!("{} m", info.world.robot.radius)),
    ]);
    if info.manifest.shard != "1/1" {
        rows.push(("shard", info.manifest.shard.clone()));
    }
    Table {
        caption: "The sweep's axes (every combination runs, the seeds fastest).".into(),
        head: vec!["axis".into(), "values".into()],
        rows: rows
            .into_iter()
            .map(|(k, v)| vec![k.to_string(), v])
            .collect(),
    }
}

/// The footnote of the groups marked `*`, when any is.
fn margin_note(agg: &[AggregateRow], radius: f64) -> Option<String> {
    agg.iter().any(|a| a.inflation_min < radius).then(|| {
        format!(
            "* planned with an inflation below the robot's radius ({radius} m): the planning margin is smaller than the robot."
        )
    })
}

/// `sweep.html`: what the sweep is (world, axes, seeds, the command that
/// reproduces it, gridnav's version), the success rate, the outcomes and
/// each metric against resolution (small multiples, each figure linked to
/// its file), planning effort against time to goal, and the aggregate
/// table. Self-contained: SVG inline, no script.
///
/// # Errors
/// Drawing errors.
pub fn sweep_page(info: &SweepInfo<'_>, agg: &[AggregateRow]) -> Result<String> {
    let figures = sweep_figures(agg)?;
    Ok(page(info, agg, figures))
}

fn page(info: &SweepInfo<'_>, agg: &[AggregateRow], figures: Vec<Figure>) -> String {
    let w = info.world;
    let m = info.manifest;
    let runs: usize = agg.iter().map(|a| a.runs).sum();
    let title = format!("gridnav sweep on {}: {runs} runs", w.name);
    let mut intro = format!(
        "World {} ({}): {}. {runs} runs (of {} in the sweep), seeds {}. Reproduce it, from the folder it ran in, with: {} --out DIR. Written by gridnav {}.",
        w.name,
        if m.world_arg.is_empty() {
            "embedded in gridnav".to_string()
        } else {
            format!("file {}", m.world_arg)
        },
        w.description.trim_end_matches('.'),
        m.runs,
        seeds_text(&info.spec.seeds),
        m.command(),
        env!("CARGO_PKG_VERSION")
    );
    let note = margin_note(agg, w.robot.radius);
    if let Some(n) = &note {
        let _ = write!(intro, " Groups marked {n}");
    }
    let sections = vec![
        Section {
            title: "The sweep".into(),
            tables: vec![axes_table(info)],
            ..Section::default()
        },
        Section {
            title: "What resolution buys".into(),
            text: vec!["Each figure puts a measure against the planning resolution (log axis, a tick at each swept resolution, coarse on the right), a panel per case (or planner, or group of the other axes) on the same axes; the physical world is the same for every resolution. Click a figure to open its file (figure-N.svg beside this page) at full size.".into()],
            figures,
            ..Section::default()
        },
        Section {
            title: "Aggregate".into(),
            text: vec!["aggregate.csv has every statistic; runs.csv every run and the command that repeats it.".into()],
            tables: vec![aggregate_html(agg, w.robot.radius, note)],
            ..Section::default()
        },
    ];
    html(&title, &intro, &[], &sections)
}

/// Adds `sweep.html` and its figures (`figure-N.svg`) under `info.dir`.
///
/// # Errors
/// Drawing errors.
pub fn add_page(out: &mut Outputs, info: &SweepInfo<'_>, agg: &[AggregateRow]) -> Result<()> {
    let figures = sweep_figures(agg)?;
    for f in &figures {
        out.add(info.dir.join(&f.href), f.svg.clone().into_bytes());
    }
    out.add(
        info.dir.join("sweep.html"),
        page(info, agg, figures).into_bytes(),
    );
    Ok(())
}

/// The aggregate as the page's table; a group planned with an inflation
/// below `radius` is marked `*` (the footnote `note` is its caption).
fn aggregate_html(agg: &[AggregateRow], radius: f64, note: Option<String>) -> Table {
    let f = |v: Option<f64>| v.map_or_else(|| "-".to_string(), |x| format!("{x:.4}"));
    Table {
        caption: note.unwrap_or_default(),
        head: [
            "resolution",
            "group",
            "runs",
            "success",
            "95% low",
            "95% high",
            "reached",
            "collided",
            "stuck",
            "timeout",
            "no path",
            "time_s",
            "expanded",
            "clearance_m",
            "xtrack_m",
        ]
        .map(String::from)
        .into(),
        rows: agg
            .iter()
            .map(|a| {
                let mut row = vec![
                    a.resolution.to_string(),
                    format!(
                        "{}{}",
                        series_label(a),
                        if a.inflation_min < radius { " *" } else { "" }
                    ),
                    a.runs.to_string(),
                    format!("{:.3}", a.success_rate),
                    format!("{:.3}", a.success_low),
                    format!("{:.3}", a.success_high),
                ];
                row.extend(a.outcomes().map(|n| n.to_string()));
                row.extend([
                    f(a.stat("time_to_goal_median")),
                    f(a.stat("expanded_median")),
                    f(a.stat("min_clearance_median")),
                    f(a.stat("cross_track_rms_median")),
                ]);
                row
            })
            .collect(),
    }
}
