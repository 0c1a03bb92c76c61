//! `sweep.html`: a sweep's figures and table, from its aggregate.

use super::figures::{BandFigure, BandPoint, BandSeries, ScatterFigure, ScatterPoint};
use super::report::{Figure, Section, Table, html};
use super::sweep::AggregateRow;
use crate::error::Result;

/// A line's value with its band's low and high ends.
struct Band(f64, f64, f64);

/// The lines labelled `labels`, each with `value` of its groups, coarse to
/// fine.
fn series(
    agg: &[AggregateRow],
    labels: &[String],
    value: &dyn Fn(&AggregateRow) -> Option<Band>,
) -> Vec<BandSeries> {
    labels
        .iter()
        .map(|l| {
            let mut points: Vec<BandPoint> = agg
                .iter()
                .filter(|a| series_label(a) == *l)
                .filter_map(|a| {
                    value(a).map(|Band(v, lo, hi)| BandPoint {
                        resolution: a.resolution,
                        value: v,
                        low: lo,
                        high: hi,
                    })
                })
                .collect();
            points.sort_by(|p, q| q.resolution.total_cmp(&p.resolution));
            BandSeries {
                label: l.clone(),
                points,
            }
        })
        .filter(|s| !s.points.is_empty())
        .collect()
}

/// The label of a group's line: its axis values other than the resolution
/// (those that vary), or `all runs`.
fn series_label(a: &AggregateRow) -> String {
    let parts: Vec<&str> = [
        &a.case,
        &a.inflation,
        &a.planner,
        &a.heuristic,
        &a.mode,
        &a.controller,
        &a.noise,
        &a.physics_noise,
    ]
    .into_iter()
    .map(String::as_str)
    .filter(|v| *v != "all")
    .collect();
    if parts.is_empty() {
        "all runs".into()
    } else {
        parts.join(" ")
    }
}

/// `sweep.html`: every metric against resolution (median with its p10-p90
/// band, a line per group of the other axes), the success rate against
/// resolution (with its 95 % interval), planning effort against time to
/// goal, and the aggregate table. Self-contained: SVG inline, no script.
///
/// # Errors
/// Drawing errors.
pub fn sweep_page(title: &str, agg: &[AggregateRow]) -> Result<String> {
    let figures = sweep_figures(agg)?;
    let table = aggregate_html(agg);
    let sections = vec![
        Section {
            title: "What resolution buys".into(),
            text: vec!["Each figure puts a metric against the planning resolution (coarse on the right), a line per group of the sweep's other axes; the physical world is the same for every resolution.".into()],
            figures,
            ..Section::default()
        },
        Section {
            title: "Aggregate".into(),
            text: vec!["aggregate.csv has every statistic; runs.csv every run and the command that repeats it.".into()],
            tables: vec![table],
            ..Section::default()
        },
    ];
    Ok(html(title, "A gridnav sweep.", &[], &sections))
}

/// The sweep's figures: the success rate and each metric against
/// resolution, and planning effort against time to goal.
///
/// # Errors
/// Drawing errors.
pub fn sweep_figures(agg: &[AggregateRow]) -> Result<Vec<Figure>> {
    let mut labels: Vec<String> = Vec::new();
    for a in agg {
        let l = series_label(a);
        if !labels.contains(&l) {
            labels.push(l);
        }
    }
    let series_of = |value: &dyn Fn(&AggregateRow) -> Option<Band>| series(agg, &labels, value);
    let mut figures = Vec::new();
    let success = BandFigure {
        title: "success rate (reached, no collision) against resolution".into(),
        y_label: "success rate (95 % interval)".into(),
        series: series_of(&|a| Some(Band(a.success_rate, a.success_low, a.success_high))),
    };
    figures.push(Figure {
        caption: "Success rate: reached without a collision, with its 95 % Wilson interval.".into(),
        svg: super::band_svg(&success)?,
    });
    for (metric, label) in [
        ("time_to_goal", "time to goal, s"),
        ("expanded", "planning effort, cells expanded"),
        ("planned_length", "planned path length, m"),
        ("path_length", "length driven, m"),
        ("min_clearance", "smallest clearance, m"),
        ("collisions", "collision episodes"),
        ("cross_track_rms", "cross-track RMS, m"),
        ("divergence_spatial_mean", "body to reference path, mean, m"),
    ] {
        let f = BandFigure {
            title: format!("{label} against resolution"),
            y_label: label.into(),
            series: series_of(&|a| {
                Some(Band(
                    a.stat(&format!("{metric}_median"))?,
                    a.stat(&format!("{metric}_p10"))?,
                    a.stat(&format!("{metric}_p90"))?,
                ))
            }),
        };
        if f.series.is_empty() {
            continue;
        }
        figures.push(Figure {
            caption: format!("{label}: median over the runs, band from p10 to p90."),
            svg: super::band_svg(&f)?,
        });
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
    figures.push(Figure {
        caption: "What planning effort buys in time to goal: each group's medians.".into(),
        svg: super::scatter_svg(&scatter)?,
    });
    Ok(figures)
}

/// The aggregate as the page's table.
fn aggregate_html(agg: &[AggregateRow]) -> Table {
    let f = |v: Option<f64>| v.map_or_else(|| "-".to_string(), |x| format!("{x:.4}"));
    Table {
        caption: String::new(),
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
                    series_label(a),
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
