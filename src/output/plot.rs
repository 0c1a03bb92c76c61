//! SVG figures, drawn with plotters' SVG backend only (text is SVG `<text>`,
//! so no font library is needed). This is the only file that uses plotters.
//!
//! Every figure is drawn from [`super::figures`]' data, which is made of
//! the CSV rows a command writes, so `gridnav plot DIR` redraws the same
//! bytes from the files. Maps have an equal aspect ratio, axes in metres,
//! a legend, and a title naming the world, case, planner and seed; grid
//! cells are drawn as merged rectangles of equal cells, not one element
//! per cell.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::figures::{HeuristicsFigure, MapData, PlanFigure, RunFigure};
use crate::error::{Error, Result};
use crate::grid::{Cell, merged_runs};

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

const OCCUPIED: RGBColor = RGBColor(40, 40, 40);
const INFLATED: RGBColor = RGBColor(176, 190, 214);
const EXPANDED: RGBColor = RGBColor(250, 214, 92);
const PLANNED: RGBColor = RGBColor(31, 119, 180);
const PHYSICS: RGBColor = RGBColor(214, 39, 40);
const REFERENCE: RGBColor = RGBColor(44, 160, 44);
const START: RGBColor = RGBColor(44, 160, 44);
const GOAL: RGBColor = RGBColor(214, 39, 40);
const REPLAN: RGBColor = RGBColor(255, 127, 14);
const MOVER: RGBColor = RGBColor(148, 103, 189);
const FONT: &str = "sans-serif";

#[expect(
    clippy::needless_pass_by_value,
    reason = "taken by value: it is map_err's argument"
)]
fn plot_error<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> Error {
    Error::Io {
        path: "<svg>".into(),
        source: std::io::Error::other(e.to_string()),
    }
}

/// The pixel size of a map figure: 800 px wide at most, equal aspect.
fn map_size(map: &MapData) -> (u32, u32) {
    let (w, h) = (map.x_max - map.x_min, map.y_max - map.y_min);
    let (mut pw, mut ph) = (720.0, 720.0 * h / w);
    if ph > 900.0 {
        ph = 900.0;
        pw = 900.0 * w / h;
    }
    // Plot area plus label areas, caption and margins.
    ((pw + 80.0).round() as u32, (ph + 100.0).round() as u32)
}

/// Draws the map (occupied and inflated cells, optionally the expanded
/// cells) on `area`; returns the chart for the layers on top.
fn draw_map<'a, 'b>(
    area: &'a Area<'b>,
    title: &str,
    map: &MapData,
    expanded: &[(u32, u32)],
) -> Result<
    ChartContext<
        'a,
        SVGBackend<'b>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 16))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(map.x_min..map.x_max, map.y_min..map.y_max)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style((FONT, 12))
        .draw()
        .map_err(plot_error)?;
    let res = map.resolution;
    let rect = |a: Cell, b: Cell| {
        [
            (
                map.x_min + f64::from(a.ix) * res,
                map.y_min + f64::from(a.iy) * res,
            ),
            (
                (map.x_min + f64::from(b.ix + 1) * res).min(map.x_max),
                (map.y_min + f64::from(b.iy + 1) * res).min(map.y_max),
            ),
        ]
    };
    let layer = |cells: &[(u32, u32)]| {
        let mut mask = vec![false; (map.width as usize) * (map.height as usize)];
        for &(ix, iy) in cells {
            if ix < map.width && iy < map.height {
                mask[iy as usize * map.width as usize + ix as usize] = true;
            }
        }
        merged_runs(
            map.width,
            map.height,
            |ix, iy| mask[iy as usize * map.width as usize + ix as usize],
            usize::MAX,
        )
        .unwrap_or_default()
    };
    for (cells, color, label) in [
        (&map.inflated[..], INFLATED, "inflated"),
        (&map.occupied[..], OCCUPIED, "occupied"),
        (expanded, EXPANDED, "expanded"),
    ] {
        if cells.is_empty() {
            continue;
        }
        let alpha = if label == "expanded" { 0.6 } else { 1.0 };
        chart
            .draw_series(
                layer(cells)
                    .into_iter()
                    .map(|(a, b)| Rectangle::new(rect(a, b), color.mix(alpha).filled())),
            )
            .map_err(plot_error)?
            .label(label)
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.mix(alpha).filled())
            });
    }
    Ok(chart)
}

fn legend<'a, 'b: 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, SVGBackend<'b>, CT>,
) -> Result<()> {
    legend_at(chart, SeriesLabelPosition::UpperRight)
}

fn legend_at<'a, 'b: 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, SVGBackend<'b>, CT>,
    at: SeriesLabelPosition,
) -> Result<()> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 12))
        .position(at)
        .draw()
        .map_err(plot_error)
}

/// The plan figure: grid, expanded cells, path, start, goal and, for the
/// replanning planners, where replans happened.
///
/// # Errors
/// Only if plotters fails to draw into a string, which it does not.
pub fn plan_svg(f: &PlanFigure) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, map_size(&f.map)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let mut chart = draw_map(&root, &f.title, &f.map, &f.expanded)?;
        if f.path.len() > 1 {
            chart
                .draw_series(LineSeries::new(
                    f.path.iter().copied(),
                    PLANNED.stroke_width(2),
                ))
                .map_err(plot_error)?
                .label(&f.path_label)
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 14, y)], PLANNED.stroke_width(2))
                });
        }
        if !f.replans.is_empty() {
            chart
                .draw_series(
                    f.replans
                        .iter()
                        .map(|&p| TriangleMarker::new(p, 6, REPLAN.filled())),
                )
                .map_err(plot_error)?
                .label("replan")
                .legend(|(x, y)| TriangleMarker::new((x + 6, y), 5, REPLAN.filled()));
        }
        endpoints(&mut chart, f.start, f.goal)?;
        legend(&mut chart)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

fn endpoints(
    chart: &mut ChartContext<
        '_,
        SVGBackend<'_>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    start: (f64, f64),
    goal: (f64, f64),
) -> Result<()> {
    chart
        .draw_series(std::iter::once(Circle::new(start, 6, START.filled())))
        .map_err(plot_error)?
        .label("start")
        .legend(|(x, y)| Circle::new((x + 6, y), 5, START.filled()));
    chart
        .draw_series(std::iter::once(Cross::new(goal, 7, GOAL.stroke_width(3))))
        .map_err(plot_error)?
        .label("goal")
        .legend(|(x, y)| Cross::new((x + 6, y), 5, GOAL.stroke_width(3)));
    Ok(())
}

/// Draws a run's map layers on `area`.
fn draw_run(area: &Area<'_>, f: &RunFigure) -> Result<()> {
    let mut chart = draw_map(area, &f.title, &f.map, &[])?;
    // Moving and changing obstacles over time, later ones darker.
    let t_end = f
        .obstacles
        .iter()
        .map(|o| o.t)
        .fold(0.0f64, f64::max)
        .max(1e-9);
    if !f.obstacles.is_empty() {
        chart
            .draw_series(f.obstacles.iter().map(|o| {
                let alpha = 0.15 + 0.6 * o.t / t_end;
                Rectangle::new(
                    [(o.x_min, o.y_min), (o.x_max, o.y_max)],
                    MOVER.mix(alpha).filled(),
                )
            }))
            .map_err(plot_error)?
            .label("changing obstacles (darker: later)")
            .legend(|(x, y)| {
                Rectangle::new([(x, y - 5), (x + 12, y + 5)], MOVER.mix(0.6).filled())
            });
    }
    if f.waypoints.len() > 1 {
        chart
            .draw_series(LineSeries::new(
                f.waypoints.iter().copied(),
                PLANNED.stroke_width(2),
            ))
            .map_err(plot_error)?
            .label("planned")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], PLANNED.stroke_width(2)));
    }
    if f.reference.len() > 1 {
        chart
            .draw_series(LineSeries::new(
                f.reference.iter().map(|p| (p.0, p.1)),
                REFERENCE.stroke_width(1),
            ))
            .map_err(plot_error)?
            .label("kinematic reference")
            .legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 14, y)], REFERENCE.stroke_width(1))
            });
    }
    if f.body.len() > 1 {
        chart
            .draw_series(LineSeries::new(
                f.body.iter().map(|p| (p.0, p.1)),
                PHYSICS.stroke_width(2),
            ))
            .map_err(plot_error)?
            .label(&f.body_label)
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], PHYSICS.stroke_width(2)));
        // Heading arrows.
        let len = 0.025 * (f.map.x_max - f.map.x_min).max(f.map.y_max - f.map.y_min);
        chart
            .draw_series(f.arrows.iter().map(|&(x, y, th)| {
                let tip = (x + len * th.cos(), y + len * th.sin());
                let b = 0.35 * len;
                let l = (tip.0 - b * (th - 0.5).cos(), tip.1 - b * (th - 0.5).sin());
                let r = (tip.0 - b * (th + 0.5).cos(), tip.1 - b * (th + 0.5).sin());
                PathElement::new(vec![(x, y), tip, l, tip, r], BLACK.stroke_width(1))
            }))
            .map_err(plot_error)?
            .label("heading (every 1 s)")
            .legend(|(x, y)| {
                PathElement::new(
                    vec![
                        (x, y),
                        (x + 14, y),
                        (x + 9, y - 4),
                        (x + 14, y),
                        (x + 9, y + 4),
                    ],
                    BLACK.stroke_width(1),
                )
            });
    }
    if !f.collisions.is_empty() {
        chart
            .draw_series(
                f.collisions
                    .iter()
                    .map(|&p| Circle::new(p, 7, PHYSICS.stroke_width(2))),
            )
            .map_err(plot_error)?
            .label("collision")
            .legend(|(x, y)| Circle::new((x + 6, y), 5, PHYSICS.stroke_width(2)));
    }
    endpoints(&mut chart, f.start, f.goal)?;
    legend(&mut chart)?;
    Ok(())
}

/// The run figure: planned path, the body's trajectory, the kinematic
/// reference, heading arrows every second, collision episodes, and the
/// changing obstacles over time.
///
/// # Errors
/// Only if plotters fails to draw into a string.
pub fn run_svg(f: &RunFigure) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, map_size(&f.map)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        draw_run(&root, f)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// Runs side by side (the same case at two or more resolutions).
///
/// # Errors
/// Only if plotters fails to draw into a string.
pub fn side_by_side_svg(title: &str, figures: &[RunFigure]) -> Result<String> {
    let mut svg = String::new();
    let Some(first) = figures.first() else {
        return Ok(svg);
    };
    let (w, h) = map_size(&first.map);
    let n = figures.len() as u32;
    {
        let root = SVGBackend::with_string(&mut svg, (w * n, h + 30)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(title, (FONT, 18)).map_err(plot_error)?;
        for (area, f) in root.split_evenly((1, figures.len())).iter().zip(figures) {
            draw_run(area, f)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// A named, coloured line of (t, value) points.
type Line<'a> = (&'a str, RGBColor, Vec<(f64, f64)>);

/// One panel of the time series: a y label and range, lines, and a cap
/// drawn at plus and minus its value.
struct Panel<'a> {
    label: &'a str,
    lo: f64,
    hi: f64,
    lines: Vec<Line<'a>>,
    cap: Option<f64>,
}

fn draw_panel(area: &Area<'_>, t_end: f64, p: Panel<'_>) -> Result<()> {
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(55)
        .build_cartesian_2d(axis(0.0, t_end), axis(p.lo, p.hi))
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(p.label)
        .label_style((FONT, 11))
        .draw()
        .map_err(plot_error)?;
    if let Some(cap) = p.cap {
        chart
            .draw_series(LineSeries::new(
                [(0.0, cap), (t_end, cap)],
                BLACK.mix(0.5).stroke_width(1),
            ))
            .map_err(plot_error)?
            .label("limit")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], BLACK.mix(0.5)));
        if p.lo < 0.0 {
            chart
                .draw_series(LineSeries::new(
                    [(0.0, -cap), (t_end, -cap)],
                    BLACK.mix(0.5).stroke_width(1),
                ))
                .map_err(plot_error)?;
        }
    }
    for (name, color, points) in p.lines {
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(1)))
            .map_err(plot_error)?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], color));
    }
    legend(&mut chart)
}

/// The run's time series: v and ω (commanded and executed, with the caps),
/// heading, distance to the target and cross-track error, against time.
///
/// # Errors
/// Only if plotters fails to draw into a string.
pub fn series_svg(f: &RunFigure) -> Result<String> {
    let s = &f.series;
    let line = |g: fn(&super::figures::SeriesPoint) -> f64| -> Vec<(f64, f64)> {
        s.iter().map(|p| (p.t, g(p))).collect()
    };
    let top = |g: fn(&super::figures::SeriesPoint) -> f64| {
        s.iter().map(g).fold(0.0, f64::max).max(0.01) * 1.1
    };
    let (v_cap, w_cap) = (f.map.max_speed, f.map.max_omega);
    let panels = [
        Panel {
            label: "v (m/s)",
            lo: -0.05 * v_cap,
            hi: 1.15 * v_cap,
            lines: vec![
                ("commanded", PLANNED, line(|p| p.v_cmd)),
                ("executed", PHYSICS, line(|p| p.v)),
            ],
            cap: Some(v_cap),
        },
        Panel {
            label: "omega (rad/s)",
            lo: -1.15 * w_cap,
            hi: 1.15 * w_cap,
            lines: vec![
                ("commanded", PLANNED, line(|p| p.omega_cmd)),
                ("executed", PHYSICS, line(|p| p.omega)),
            ],
            cap: Some(w_cap),
        },
        Panel {
            label: "heading (rad)",
            lo: -3.3,
            hi: 3.3,
            lines: vec![("theta", PHYSICS, line(|p| p.theta))],
            cap: None,
        },
        Panel {
            label: "distance to target (m)",
            lo: 0.0,
            hi: top(|p| p.distance),
            lines: vec![("distance", PHYSICS, line(|p| p.distance))],
            cap: None,
        },
        Panel {
            label: "cross-track (m)",
            lo: 0.0,
            hi: top(|p| p.cross_track),
            lines: vec![("cross-track", PHYSICS, line(|p| p.cross_track))],
            cap: None,
        },
    ];
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 1000)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(&f.title, (FONT, 16)).map_err(plot_error)?;
        let t_end = s.last().map_or(1.0, |p| p.t).max(0.1);
        for (area, panel) in root.split_evenly((5, 1)).iter().zip(panels) {
            draw_panel(area, t_end, panel)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// The heuristic comparison: cost and expanded cells per heuristic and case.
///
/// # Errors
/// Only if plotters fails to draw into a string.
pub fn heuristics_svg(f: &HeuristicsFigure) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 700)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(&f.title, (FONT, 16)).map_err(plot_error)?;
        let nh = f.heuristics.len().max(1);
        let nc = f.cases.len().max(1);
        let width = 0.8 / nh as f64;
        for (area, (label, values)) in root
            .split_evenly((2, 1))
            .iter()
            .zip([("cost", &f.costs), ("expanded cells", &f.expanded)])
        {
            let top = values
                .iter()
                .flatten()
                .flatten()
                .fold(0.0f64, |a, &b| a.max(b))
                .max(1.0)
                * 1.1;
            let cases = f.cases.clone();
            let mut chart = ChartBuilder::on(area)
                .margin(10)
                .x_label_area_size(30)
                .y_label_area_size(60)
                .build_cartesian_2d(-0.5..(nc as f64 - 0.5), axis(0.0, top))
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(nc)
                .x_label_formatter(&|x: &f64| {
                    let i = x.round();
                    if (x - i).abs() < 1e-6 && i >= 0.0 {
                        cases.get(i as usize).cloned().unwrap_or_default()
                    } else {
                        String::new()
                    }
                })
                .y_desc(label)
                .label_style((FONT, 11))
                .draw()
                .map_err(plot_error)?;
            for (k, h) in f.heuristics.iter().enumerate() {
                let color = PALETTE[k % PALETTE.len()];
                let bars = (0..f.cases.len()).filter_map(|c| {
                    let v = values
                        .get(c)
                        .and_then(|row| row.get(k))
                        .copied()
                        .flatten()?;
                    let x0 = c as f64 - 0.4 + k as f64 * width;
                    Some(Rectangle::new(
                        [(x0, 0.0), (x0 + width * 0.9, v)],
                        color.filled(),
                    ))
                });
                chart
                    .draw_series(bars)
                    .map_err(plot_error)?
                    .label(h.as_str())
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled())
                    });
            }
            legend_at(&mut chart, SeriesLabelPosition::UpperLeft)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// Colours of a figure's series, in order (matplotlib's "tab10").
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The smallest and largest x and y of `points`, `[x0, x1, y0, y1]`
/// (`empty` when there are none).
/// The largest |value| an axis spans: past it plotters' tick arithmetic
/// overflows or never ends.
const AXIS_LIMIT: f64 = 1e15;

/// An axis range from `lo` to `hi` that plotters can draw: NaN read as 0,
/// both ends within [`AXIS_LIMIT`], and `hi` above `lo`.
fn axis(lo: f64, hi: f64) -> std::ops::Range<f64> {
    let clamp = |v: f64| {
        if v.is_nan() {
            0.0
        } else {
            v.clamp(-AXIS_LIMIT, AXIS_LIMIT)
        }
    };
    let (lo, hi) = (clamp(lo), clamp(hi));
    if hi > lo { lo..hi } else { lo..lo + 1.0 }
}

fn extent(points: impl Iterator<Item = (f64, f64)>, empty: [f64; 4]) -> [f64; 4] {
    let e = points.fold(
        [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ],
        |[x0, x1, y0, y1], (x, y)| [x0.min(x), x1.max(x), y0.min(y), y1.max(y)],
    );
    if e[0].is_finite() { e } else { empty }
}

/// Values against the planning resolution (log axis, coarse on the right):
/// a line a series with its band shaded.
///
/// # Errors
/// Drawing errors.
pub fn band_svg(f: &super::figures::BandFigure) -> Result<String> {
    let pts = f.series.iter().flat_map(|s| &s.points);
    let [x0, x1, y0, y1] = extent(
        pts.flat_map(|p| [p.low, p.value, p.high].map(|y| (p.resolution, y))),
        [0.1, 1.0, 0.0, 1.0],
    );
    let pad = ((y1 - y0) * 0.08).max(1e-6);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (640, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&f.title, (FONT, 15))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(
                axis(x0 / 1.3, x1 * 1.3).log_scale(),
                axis(y0 - pad, y1 + pad),
            )
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc("planning resolution, m (log)")
            .y_desc(&f.y_label)
            .label_style((FONT, 11))
            .draw()
            .map_err(plot_error)?;
        for (k, s) in f.series.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            let mut band: Vec<(f64, f64)> =
                s.points.iter().map(|p| (p.resolution, p.high)).collect();
            band.extend(s.points.iter().rev().map(|p| (p.resolution, p.low)));
            chart
                .draw_series(std::iter::once(Polygon::new(
                    band,
                    color.mix(0.15).filled(),
                )))
                .map_err(plot_error)?;
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().map(|p| (p.resolution, p.value)),
                    color.stroke_width(2),
                ))
                .map_err(plot_error)?
                .label(s.label.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 14, y)], color.stroke_width(2))
                });
            chart
                .draw_series(
                    s.points
                        .iter()
                        .map(|p| Circle::new((p.resolution, p.value), 3, color.filled())),
                )
                .map_err(plot_error)?;
        }
        legend_at(&mut chart, SeriesLabelPosition::UpperRight)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// A scatter, a colour a label.
///
/// # Errors
/// Drawing errors.
pub fn scatter_svg(f: &super::figures::ScatterFigure) -> Result<String> {
    let [x0, x1, y0, y1] = extent(f.points.iter().map(|p| (p.x, p.y)), [0.0, 1.0, 0.0, 1.0]);
    let (px, py) = (((x1 - x0) * 0.08).max(1e-6), ((y1 - y0) * 0.08).max(1e-6));
    let mut labels: Vec<&str> = Vec::new();
    for p in &f.points {
        if !labels.contains(&p.label.as_str()) {
            labels.push(&p.label);
        }
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (640, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&f.title, (FONT, 15))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(axis(x0 - px, x1 + px), axis(y0 - py, y1 + py))
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc(&f.x_label)
            .y_desc(&f.y_label)
            .label_style((FONT, 11))
            .draw()
            .map_err(plot_error)?;
        for (k, label) in labels.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            chart
                .draw_series(
                    f.points
                        .iter()
                        .filter(|p| p.label == *label)
                        .map(|p| Circle::new((p.x, p.y), 4, color.filled())),
                )
                .map_err(plot_error)?
                .label(*label)
                .legend(move |(x, y)| Circle::new((x + 6, y), 4, color.filled()));
        }
        legend_at(&mut chart, SeriesLabelPosition::UpperRight)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}
