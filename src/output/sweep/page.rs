//! `sweep.html` and the sweep's figures (`figure-N.svg` beside it), from
//! its aggregate: small multiples, a panel per case (or per planner when
//! the cases do not vary, else per group of the other axes), on a log axis
//! of the swept resolutions.

use super::manifest::Manifest;
use crate::error::Result;
use crate::output::bundles::{series_label, sweep_figures};
use crate::output::draw::Figure;
use crate::output::page::{Section, Table, html};
use crate::output::rows::AggregateRow;
use crate::output::write::Outputs;
use crate::study::sweep::{KEYS, SweepSpec, seeds_text};
use crate::world::World;
use std::fmt::Write as _;
use std::path::Path;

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

/// The sweep's axes and their values, as a table.
fn axes_table(info: &SweepInfo<'_>) -> Table {
    let s = info.spec;
    let mut rows: Vec<(&str, String)> = KEYS
        .iter()
        .filter_map(|k| k.page.map(|(label, text)| (label, text(s))))
        .collect();
    rows.push(("robot radius", format!("{} m", info.world.robot.radius)));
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
    html(&title, &intro, None, &sections)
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
    let rate = |v: Option<f64>| v.map_or_else(|| "-".to_string(), |x| format!("{x:.3}"));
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
                    rate(a.success_rate),
                    rate(a.success_low),
                    rate(a.success_high),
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
