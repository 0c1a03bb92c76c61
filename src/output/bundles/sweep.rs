//! A sweep's figures from its aggregate rows: small multiples, a panel
//! per case (also redrawn by `gridnav plot`).

use crate::error::Result;
use crate::output::draw::Figure;
use crate::output::figures::{
    BandFigure, BandPanel, BandPoint, BandSeries, OutcomeFigure, OutcomePanel, OutcomePoint,
    OutcomeSeries, ScatterFigure, ScatterPoint,
};
use crate::output::rows::{AggregateRow, group_columns};
use crate::study::sweep::axes;

/// A group's axis values other than the resolution, those that vary:
/// (axis, value).
fn parts(a: &AggregateRow) -> Vec<(&'static str, &str)> {
    group_columns()
        .iter()
        .zip(&a.groups)
        .map(|(k, v)| (*k, v.as_str()))
        .filter(|(_, v)| *v != "all")
        .collect()
}

/// An axis value as a label shows it: with the words its axis puts
/// around it (`inflation 0.3 m`), the names as they are.
fn shown(axis: &str, value: &str) -> String {
    axes().find(|a| a.column == axis).map_or_else(
        || value.to_string(),
        |a| format!("{}{value}{}", a.label.0, a.label.1),
    )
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
pub fn series_label(a: &AggregateRow) -> String {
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
    (
        "scanned",
        "planning effort, cells looked at (A*: expanded; jps: scanned)",
    ),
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
                value: a.success_rate?,
                low: a.success_low?,
                high: a.success_high?,
            })
        },
    );
    figures.push(Figure::new(
        "Success rate: reached without a collision, with its 95 % Wilson interval.",
        crate::output::draw::band_svg(&success)?,
    ));
    figures.push(Figure::new(
        "How the runs ended: reached (with or without a collision on the way), collided (stopped at a contact), stuck, timeout, no path; a bar's height is its runs.",
        crate::output::draw::outcome_svg(&outcome_figure(agg))?,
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
            crate::output::draw::band_svg(&f)?,
        ));
    }
    let scatter = ScatterFigure {
        title: "planning effort against time to goal (medians, a point per group)".into(),
        x_label: "cells looked at (A*: expanded; jps: scanned)".into(),
        y_label: "time to goal, s".into(),
        points: agg
            .iter()
            .filter_map(|a| {
                Some(ScatterPoint {
                    label: series_label(a),
                    x: a.stat("scanned_median")?,
                    y: a.stat("time_to_goal_median")?,
                })
            })
            .collect(),
    };
    figures.push(Figure::new(
        "What planning effort buys in time to goal: each group's medians, a point per resolution.",
        crate::output::draw::scatter_svg(&scatter)?,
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
