//! SVG figures, drawn with plotters' SVG backend only (text is SVG `<text>`,
//! so no font library is needed). This is the only file that uses plotters.
//!
//! Every figure is drawn from [`crate::output::figures`]' data, which is made of
//! the CSV rows a command writes, so `gridnav plot DIR` redraws the same
//! bytes from the files. Maps have an equal aspect ratio, axes in metres,
//! a legend, and a title naming the world, case, planner and seed; grid
//! cells are drawn as merged rectangles of equal cells, not one element
//! per cell.

use plotters::coord::Shift;
use plotters::coord::combinators::{LogCoord, WithKeyPoints};
use plotters::prelude::*;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;

use crate::error::{Error, Result};
use crate::grid::{Cell, merged_runs};
use crate::output::figures::{HeuristicsFigure, MapData, PlanFigure, RunFigure, View};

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
const SENSED: RGBColor = RGBColor(120, 200, 215);
const TRUTH: RGBColor = RGBColor(230, 120, 30);
const DISK: RGBColor = RGBColor(120, 20, 20);
const FONT: &str = "sans-serif";

#[expect(
    clippy::needless_pass_by_value,
    reason = "taken by value: it is map_err's argument"
)]
fn plot_error<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> Error {
    Error::Render {
        what: "<svg>".into(),
        message: e.to_string(),
    }
}

/// A map's axis: linear in metres, with its ticks (labelled, on whole
/// cells) and its cell lines chosen here rather than by plotters.
#[derive(Clone)]
struct CellAxis {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
    lines: Vec<f64>,
}

impl Ranged for CellAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.lines.clone()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

type MapChart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<CellAxis, CellAxis>>;

/// Ticks at least this many pixels apart, so their labels stay readable.
const TICK_PX: f64 = 42.0;

/// Cell lines are drawn when cells are at least this many pixels wide.
const CELL_LINE_PX: f64 = 4.0;

/// The axis from `lo` to `hi` (m) of a grid whose cells start at `origin`
/// and are `res` wide, drawn `px` pixels long: ticks every 1, 2 or 5 times
/// a power of ten cells (the fewest cells at least [`TICK_PX`] apart), a
/// line at every cell boundary when cells are [`CELL_LINE_PX`] or wider;
/// and the decimals its labels need.
fn cell_axis(lo: f64, hi: f64, origin: f64, res: f64, px: f64) -> (CellAxis, usize) {
    // The map's own range when plotters can draw it (the points on it
    // then map into the plot), else one it can.
    let (lo, hi) = if hi > lo && (hi - lo).is_finite() {
        (lo, hi)
    } else {
        let r = axis(lo, hi);
        (r.start, r.end)
    };
    let cell_px = px * res / (hi - lo);
    let mut step = 1.0f64;
    'pick: for decade in 0..16 {
        for k in [1.0, 2.0, 5.0] {
            step = k * 10f64.powi(decade);
            if step * cell_px >= TICK_PX {
                break 'pick;
            }
        }
    }
    let at = |every: f64| -> Vec<f64> {
        let first = ((lo - origin) / (res * every) - 1e-9).ceil();
        let last = ((hi - origin) / (res * every) + 1e-9).floor();
        if !(first.is_finite() && last.is_finite()) || last - first > 2000.0 {
            return Vec::new();
        }
        (first as i64..=last as i64)
            .map(|n| origin + n as f64 * res * every)
            .collect()
    };
    let ticks = at(step);
    let lines = if cell_px >= CELL_LINE_PX {
        at(1.0)
    } else {
        Vec::new()
    };
    let decimals = (0..7)
        .find(|&d| {
            let scale = 10f64.powi(d);
            ticks
                .iter()
                .all(|v| (v * scale - (v * scale).round()).abs() < 1e-6 * scale.max(1.0))
        })
        .unwrap_or(6) as usize;
    (
        CellAxis {
            inner: (lo..hi).into(),
            ticks,
            lines,
        },
        decimals,
    )
}

/// The plot area of a map figure, px: 720 wide at most and 900 high,
/// the view's aspect.
fn map_plot_size(view: &View) -> (f64, f64) {
    let (w, h) = (view.x_max - view.x_min, view.y_max - view.y_min);
    let (mut pw, mut ph) = (720.0, 720.0 * h / w);
    if !(ph.is_finite() && ph > 0.0) {
        ph = 720.0;
    }
    if ph > 900.0 {
        ph = 900.0;
        pw = 900.0 * w / h;
    }
    (pw.max(40.0), ph.max(40.0))
}

/// The margins around a map's plot area, px: left (y labels), right,
/// top (title), bottom (x labels); and the legend's width beside it.
const MAP_LEFT: f64 = 58.0;
const MAP_RIGHT: f64 = 12.0;
const MAP_TOP: f64 = 36.0;
const MAP_BOTTOM: f64 = 45.0;
const KEY_WIDTH: f64 = 240.0;

/// The pixel size of one map panel (without its legend).
fn map_size(view: &View) -> (u32, u32) {
    let (pw, ph) = map_plot_size(view);
    (
        (pw + MAP_LEFT + MAP_RIGHT).round() as u32,
        (ph + MAP_TOP + MAP_BOTTOM).round() as u32,
    )
}

/// What a legend entry shows beside its label.
#[derive(Clone, Copy)]
enum Swatch {
    Fill(RGBAColor),
    Outline(RGBColor),
    Line(RGBColor, u32),
    Dashed(RGBColor),
    Dot(RGBColor),
    Ring(RGBColor),
    Cross(RGBColor),
    Triangle(RGBColor),
    Arrow,
    /// A dot on a vertical bar: a value with its band.
    Whisker(RGBColor),
    /// Nothing: a heading among the keys.
    Blank,
}

/// A legend entry.
struct Key {
    label: String,
    swatch: Swatch,
}

fn key(label: impl Into<String>, swatch: Swatch) -> Key {
    Key {
        label: label.into(),
        swatch,
    }
}

/// Draws `keys` down `area` from `top` px, a row each.
fn draw_keys(area: &Area<'_>, keys: &[Key], top: i32) -> Result<()> {
    let x = 10;
    for (i, k) in keys.iter().enumerate() {
        let y = top + 20 * i as i32;
        draw_swatch(area, k.swatch, (x, y))?;
        area.draw(&Text::new(
            k.label.clone(),
            (x + 24, y - 8),
            (FONT, 14).into_font(),
        ))
        .map_err(plot_error)?;
    }
    Ok(())
}

/// Draws a legend row's swatch with its left end at `(x, y)` px (the
/// row's middle); the line swatches as [`draw_line_swatch`].
fn draw_swatch(area: &Area<'_>, swatch: Swatch, (x, y): (i32, i32)) -> Result<()> {
    let square = [(x, y - 5), (x + 14, y + 5)];
    match swatch {
        Swatch::Fill(c) => area
            .draw(&Rectangle::new(square, c.filled()))
            .map_err(plot_error)?,
        Swatch::Outline(c) => {
            area.draw(&Rectangle::new(square, c.mix(0.2).filled()))
                .map_err(plot_error)?;
            area.draw(&Rectangle::new(square, c.stroke_width(2)))
                .map_err(plot_error)?;
        }
        Swatch::Dot(c) => area
            .draw(&Circle::new((x + 7, y), 5, c.filled()))
            .map_err(plot_error)?,
        Swatch::Ring(c) => area
            .draw(&Circle::new((x + 7, y), 5, c.stroke_width(2)))
            .map_err(plot_error)?,
        Swatch::Cross(c) => area
            .draw(&Cross::new((x + 7, y), 5, c.stroke_width(3)))
            .map_err(plot_error)?,
        Swatch::Triangle(c) => area
            .draw(&TriangleMarker::new((x + 7, y), 5, c.filled()))
            .map_err(plot_error)?,
        Swatch::Blank => {}
        Swatch::Line(..) | Swatch::Dashed(_) | Swatch::Arrow | Swatch::Whisker(_) => {
            draw_line_swatch(area, swatch, (x, y))?;
        }
    }
    Ok(())
}

/// Draws a legend row's line swatch (a line, dashes, an arrow or a
/// whisker) with its left end at `(x, y)` px; nothing for the others.
fn draw_line_swatch(area: &Area<'_>, swatch: Swatch, (x, y): (i32, i32)) -> Result<()> {
    match swatch {
        Swatch::Line(c, w) => area
            .draw(&PathElement::new(
                vec![(x, y), (x + 16, y)],
                c.stroke_width(w),
            ))
            .map_err(plot_error)?,
        Swatch::Dashed(c) => {
            for dx in [0, 6, 12] {
                area.draw(&PathElement::new(
                    vec![(x + dx, y), (x + dx + 4, y)],
                    c.stroke_width(1),
                ))
                .map_err(plot_error)?;
            }
        }
        Swatch::Arrow => area
            .draw(&PathElement::new(
                vec![
                    (x, y),
                    (x + 14, y),
                    (x + 9, y - 4),
                    (x + 14, y),
                    (x + 9, y + 4),
                ],
                BLACK.stroke_width(1),
            ))
            .map_err(plot_error)?,
        Swatch::Whisker(c) => {
            area.draw(&PathElement::new(
                vec![(x + 7, y - 8), (x + 7, y + 8)],
                c.stroke_width(2),
            ))
            .map_err(plot_error)?;
            area.draw(&Circle::new((x + 7, y), 4, c.filled()))
                .map_err(plot_error)?;
        }
        _ => {}
    }
    Ok(())
}

/// A layer of cells drawn on a map: the cells, their colour, their label.
type Layer<'a> = (&'a [(u32, u32)], RGBAColor, &'a str);

/// Draws the map's view (cell lines, ticks at whole cells, occupied and
/// inflated cells, then `layers` of cells on top, each with its legend
/// entry) on `area`; returns the chart for the layers on top.
fn draw_map<'a, 'b>(
    area: &'a Area<'b>,
    map: &MapData,
    layers: &[Layer<'_>],
    keys: &mut Vec<Key>,
) -> Result<MapChart<'a, 'b>> {
    let v = map.view;
    let (pw, ph) = map_plot_size(&v);
    let (xs, xd) = cell_axis(v.x_min, v.x_max, map.row.x_min, map.row.resolution, pw);
    let (ys, yd) = cell_axis(v.y_min, v.y_max, map.row.y_min, map.row.resolution, ph);
    let mut chart = ChartBuilder::on(area)
        .margin_top(MAP_TOP as u32)
        .margin_right(MAP_RIGHT as u32)
        .x_label_area_size(MAP_BOTTOM as u32)
        .y_label_area_size(MAP_LEFT as u32)
        .build_cartesian_2d(xs, ys)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .bold_line_style(BLACK.mix(0.14))
        .light_line_style(BLACK.mix(0.06))
        .x_label_formatter(&|x| format!("{x:.xd$}"))
        .y_label_formatter(&|y| format!("{y:.yd$}"))
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style((FONT, 12))
        .draw()
        .map_err(plot_error)?;
    let res = map.row.resolution;
    // A run of cells as a rectangle, clipped to the view (None: outside).
    let rect = |a: Cell, b: Cell| {
        let x0 = (map.row.x_min + f64::from(a.ix) * res).max(v.x_min);
        let y0 = (map.row.y_min + f64::from(a.iy) * res).max(v.y_min);
        let x1 = (map.row.x_min + f64::from(b.ix + 1) * res).min(v.x_max);
        let y1 = (map.row.y_min + f64::from(b.iy + 1) * res).min(v.y_max);
        (x1 > x0 && y1 > y0).then_some([(x0, y0), (x1, y1)])
    };
    let base = [
        (&map.inflated[..], INFLATED.to_rgba(), "inflated"),
        (&map.occupied[..], OCCUPIED.to_rgba(), "occupied"),
    ];
    for &(cells, color, label) in base.iter().chain(layers) {
        if cells.is_empty() {
            continue;
        }
        chart
            .draw_series(
                layer_runs(map, cells)
                    .into_iter()
                    .filter_map(|(a, b)| rect(a, b))
                    .map(|r| Rectangle::new(r, color.filled())),
            )
            .map_err(plot_error)?;
        keys.push(key(label, Swatch::Fill(color)));
    }
    Ok(chart)
}

/// The cells of a layer (those on the map) merged into runs of cells
/// (lower-left, upper-right), as [`merged_runs`].
fn layer_runs(map: &MapData, cells: &[(u32, u32)]) -> Vec<(Cell, Cell)> {
    let mut mask = vec![false; (map.row.width as usize) * (map.row.height as usize)];
    for &(ix, iy) in cells {
        if ix < map.row.width && iy < map.row.height {
            mask[iy as usize * map.row.width as usize + ix as usize] = true;
        }
    }
    merged_runs(
        map.row.width,
        map.row.height,
        |ix, iy| mask[iy as usize * map.row.width as usize + ix as usize],
        usize::MAX,
    )
    .unwrap_or_default()
}

/// A map figure: the title across the top, the map on the left, the
/// legend beside it on the right (outside the map).
fn map_figure(
    title: &str,
    map: &MapData,
    draw: impl FnOnce(&Area<'_>, &mut Vec<Key>) -> Result<()>,
) -> Result<String> {
    let (w, h) = map_size(&map.view);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w + KEY_WIDTH as u32, h)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        root.draw(&Text::new(
            title.to_string(),
            (12, 8),
            (FONT, 16).into_font(),
        ))
        .map_err(plot_error)?;
        let (left, right) = root.split_horizontally(w);
        let mut keys = Vec::new();
        draw(&left, &mut keys)?;
        draw_keys(&right, &keys, MAP_TOP as i32 + 8)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// The plan figure: grid (cell lines, ticks at whole cells) cropped to the
/// route, expanded cells, the cells an online or replanning planner
/// sensed, the path (or the visited cells), start, goal and, for the
/// replanning planners, where replans happened; the legend beside it.
///
/// # Errors
/// Only if plotters fails to draw into a string, which it does not.
pub fn plan_svg(f: &PlanFigure) -> Result<String> {
    map_figure(&f.title, &f.map, |area, keys| {
        let layers = [
            (&f.sensed[..], SENSED.mix(0.75), f.sensed_label.as_str()),
            (&f.visited[..], PLANNED.mix(0.3), "visited cells"),
            (&f.expanded[..], EXPANDED.mix(0.6), "expanded"),
        ];
        let mut chart = draw_map(area, &f.map, &layers, keys)?;
        if f.path.len() > 1 {
            chart
                .draw_series(LineSeries::new(
                    f.path.iter().copied(),
                    PLANNED.stroke_width(2),
                ))
                .map_err(plot_error)?;
            keys.push(key(&f.path_label, Swatch::Line(PLANNED, 2)));
            if f.path_label != "path" && f.path.len() <= 5000 {
                chart
                    .draw_series(f.path.iter().map(|&p| Circle::new(p, 2, PLANNED.filled())))
                    .map_err(plot_error)?;
            }
        }
        if !f.replans.is_empty() {
            chart
                .draw_series(
                    f.replans
                        .iter()
                        .map(|&p| TriangleMarker::new(p, 6, REPLAN.filled())),
                )
                .map_err(plot_error)?;
            keys.push(key("replan", Swatch::Triangle(REPLAN)));
        }
        endpoints(&mut chart, f.start, f.goal, keys)
    })
}

/// A case as a grid figure marks it: its name, start and goal, m.
pub type CaseMarks = (String, (f64, f64), (f64, f64));

/// A planning grid alone: its occupied and inflated cells over the map,
/// and each case's start and goal (both labelled by the case's name), the
/// legend beside it.
///
/// # Errors
/// Only if plotters fails to draw into a string, which it does not.
pub fn grid_svg(title: &str, map: &MapData, cases: &[CaseMarks]) -> Result<String> {
    map_figure(title, map, |area, keys| {
        let mut chart = draw_map(area, map, &[], keys)?;
        for (name, start, goal) in cases {
            chart
                .draw_series(std::iter::once(Circle::new(*start, 5, START.filled())))
                .map_err(plot_error)?;
            chart
                .draw_series(std::iter::once(Cross::new(*goal, 6, GOAL.stroke_width(3))))
                .map_err(plot_error)?;
            // Both ends named, so that each goal pairs with its start.
            chart
                .draw_series(
                    [*start, *goal].map(|at| Text::new(name.clone(), at, (FONT, 11).into_font())),
                )
                .map_err(plot_error)?;
        }
        if !cases.is_empty() {
            keys.push(key("start", Swatch::Dot(START)));
            keys.push(key("goal", Swatch::Cross(GOAL)));
        }
        Ok(())
    })
}

fn endpoints(
    chart: &mut MapChart<'_, '_>,
    start: (f64, f64),
    goal: (f64, f64),
    keys: &mut Vec<Key>,
) -> Result<()> {
    chart
        .draw_series(std::iter::once(Circle::new(start, 6, START.filled())))
        .map_err(plot_error)?;
    chart
        .draw_series(std::iter::once(Cross::new(goal, 7, GOAL.stroke_width(3))))
        .map_err(plot_error)?;
    keys.push(key("start", Swatch::Dot(START)));
    keys.push(key("goal", Swatch::Cross(GOAL)));
    Ok(())
}

/// A closed polygon of 48 points round the circle in `(x0, y0)-(x1, y1)`.
fn circle_points(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<(f64, f64)> {
    let (cx, cy, r) = (0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.25 * (x1 - x0 + y1 - y0));
    (0..=48)
        .map(|k| {
            let a = std::f64::consts::TAU * f64::from(k) / 48.0;
            (cx + r * a.cos(), cy + r * a.sin())
        })
        .collect()
}

/// Draws the physical world's fixed obstacles over the planning cells,
/// each named on the map, and lists their names in the legend.
fn draw_truth(chart: &mut MapChart<'_, '_>, f: &RunFigure, keys: &mut Vec<Key>) -> Result<()> {
    let v = f.map.view;
    let inside = |t: &&crate::output::rows::TruthRow| {
        t.x_max > v.x_min && t.x_min < v.x_max && t.y_max > v.y_min && t.y_min < v.y_max
    };
    let shown: Vec<&crate::output::rows::TruthRow> = f.truth.iter().filter(inside).collect();
    if shown.is_empty() {
        return Ok(());
    }
    let clip = |t: &crate::output::rows::TruthRow| {
        [
            (t.x_min.max(v.x_min), t.y_min.max(v.y_min)),
            (t.x_max.min(v.x_max), t.y_max.min(v.y_max)),
        ]
    };
    chart
        .draw_series(
            shown
                .iter()
                .filter(|t| t.shape != "circle")
                .map(|t| Rectangle::new(clip(t), TRUTH.mix(0.85).filled())),
        )
        .map_err(plot_error)?;
    chart
        .draw_series(
            shown
                .iter()
                .filter(|t| t.shape != "circle")
                .map(|t| Rectangle::new(clip(t), BLACK.mix(0.5).stroke_width(1))),
        )
        .map_err(plot_error)?;
    chart
        .draw_series(shown.iter().filter(|t| t.shape == "circle").map(|t| {
            Polygon::new(
                circle_points(t.x_min, t.y_min, t.x_max, t.y_max),
                TRUTH.mix(0.85).filled(),
            )
        }))
        .map_err(plot_error)?;
    let names = truth_names(&shown, 0.01 * (v.x_max - v.x_min));
    chart
        .draw_series(names.iter().map(|&(n, x, y)| {
            Text::new(
                n.to_string(),
                (x.max(v.x_min), y.min(v.y_max)),
                (FONT, 11).into_font().color(&TRUTH),
            )
        }))
        .map_err(plot_error)?;
    keys.push(key(
        format!("physical obstacles ({})", f.truth_label),
        Swatch::Outline(TRUTH),
    ));
    push_name_rows(&names, keys);
    Ok(())
}

/// Where each obstacle of `shown` is named: just right (by `gap` m) of its
/// pieces' box, at its top; each name once, in the order first met.
fn truth_names<'t>(
    shown: &[&'t crate::output::rows::TruthRow],
    gap: f64,
) -> Vec<(&'t str, f64, f64)> {
    let mut names: Vec<(&str, f64, f64)> = Vec::new();
    for t in shown {
        match names.iter_mut().find(|(n, _, _)| *n == t.id) {
            Some(e) => {
                e.1 = e.1.max(t.x_max);
                e.2 = e.2.max(t.y_max);
            }
            None => names.push((&t.id, t.x_max, t.y_max)),
        }
    }
    for n in &mut names {
        n.1 += gap;
    }
    names
}

/// The obstacles' `names` in the legend, a few a row (about 30
/// characters), comma-separated.
fn push_name_rows(names: &[(&str, f64, f64)], keys: &mut Vec<Key>) {
    let mut line = String::new();
    for (i, (n, _, _)) in names.iter().enumerate() {
        let piece = if i + 1 < names.len() {
            format!("{n}, ")
        } else {
            (*n).to_string()
        };
        if line.chars().count() + piece.chars().count() > 30 && !line.is_empty() {
            keys.push(key(
                std::mem::take(&mut line).trim_end().to_string(),
                Swatch::Blank,
            ));
        }
        line.push_str(&piece);
    }
    if !line.is_empty() {
        keys.push(key(line, Swatch::Blank));
    }
}

/// Draws the robot's disk (its radius, to scale) at each of `f.disks`.
fn draw_disks(chart: &mut MapChart<'_, '_>, f: &RunFigure, keys: &mut Vec<Key>) -> Result<()> {
    let (r, at) = &f.disks;
    if at.is_empty() || *r <= 0.0 {
        return Ok(());
    }
    chart
        .draw_series(at.iter().map(|&(x, y)| {
            PathElement::new(
                circle_points(x - r, y - r, x + r, y + r),
                DISK.stroke_width(1),
            )
        }))
        .map_err(plot_error)?;
    keys.push(key(
        "robot disk (start, collisions, end)",
        Swatch::Ring(DISK),
    ));
    Ok(())
}

/// Draws the moving and changing obstacles over time, later ones darker.
fn draw_changing(chart: &mut MapChart<'_, '_>, f: &RunFigure, keys: &mut Vec<Key>) -> Result<()> {
    let v = f.map.view;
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
                    [
                        (o.x_min.max(v.x_min), o.y_min.max(v.y_min)),
                        (o.x_max.min(v.x_max), o.y_max.min(v.y_max)),
                    ],
                    MOVER.mix(alpha).filled(),
                )
            }))
            .map_err(plot_error)?;
        keys.push(key(
            "changing obstacles (later: darker)",
            Swatch::Fill(MOVER.mix(0.6)),
        ));
    }
    Ok(())
}

/// Draws a run's map layers on `area`, its legend entries into `keys`.
fn draw_run(area: &Area<'_>, f: &RunFigure, keys: &mut Vec<Key>) -> Result<()> {
    let mut chart = draw_map(area, &f.map, &[], keys)?;
    draw_truth(&mut chart, f, keys)?;
    let v = f.map.view;
    draw_changing(&mut chart, f, keys)?;
    if f.waypoints.len() > 1 {
        chart
            .draw_series(LineSeries::new(
                f.waypoints.iter().copied(),
                PLANNED.stroke_width(2),
            ))
            .map_err(plot_error)?;
        keys.push(key("planned", Swatch::Line(PLANNED, 2)));
    }
    if f.reference.len() > 1 {
        chart
            .draw_series(LineSeries::new(
                f.reference.iter().copied(),
                REFERENCE.stroke_width(1),
            ))
            .map_err(plot_error)?;
        keys.push(key("kinematic reference", Swatch::Line(REFERENCE, 1)));
    }
    if f.body.len() > 1 {
        chart
            .draw_series(LineSeries::new(
                f.body.iter().copied(),
                PHYSICS.stroke_width(2),
            ))
            .map_err(plot_error)?;
        keys.push(key(&f.body_label, Swatch::Line(PHYSICS, 2)));
        // Heading arrows.
        let len = 0.03 * (v.x_max - v.x_min).max(v.y_max - v.y_min);
        chart
            .draw_series(f.arrows.iter().map(|&(x, y, th)| {
                let tip = (x + len * th.cos(), y + len * th.sin());
                let b = 0.35 * len;
                let l = (tip.0 - b * (th - 0.5).cos(), tip.1 - b * (th - 0.5).sin());
                let r = (tip.0 - b * (th + 0.5).cos(), tip.1 - b * (th + 0.5).sin());
                PathElement::new(vec![(x, y), tip, l, tip, r], BLACK.stroke_width(1))
            }))
            .map_err(plot_error)?;
        keys.push(key("heading (every 1 s)", Swatch::Arrow));
    }
    if !f.collisions.is_empty() {
        chart
            .draw_series(
                f.collisions
                    .iter()
                    .map(|&p| Circle::new(p, 7, PHYSICS.stroke_width(2))),
            )
            .map_err(plot_error)?;
        keys.push(key("collision", Swatch::Ring(PHYSICS)));
    }
    draw_disks(&mut chart, f, keys)?;
    endpoints(&mut chart, f.start, f.goal, keys)
}

/// The run figure: planned path, the body's trajectory, the kinematic
/// reference, heading arrows every second, collision episodes, and the
/// changing obstacles over time, on the map cropped to the route; the
/// legend beside it.
///
/// # Errors
/// Only if plotters fails to draw into a string.
pub fn run_svg(f: &RunFigure) -> Result<String> {
    map_figure(&f.title, &f.map, |area, keys| draw_run(area, f, keys))
}

/// Runs side by side (the same case at two or more resolutions), each on
/// the same view (the union of their routes' views), one legend.
///
/// # Errors
/// Only if plotters fails to draw into a string.
pub fn side_by_side_svg(title: &str, figures: &[RunFigure]) -> Result<String> {
    let mut svg = String::new();
    let Some(first) = figures.first() else {
        return Ok(svg);
    };
    let view = figures
        .iter()
        .fold(first.map.view, |v, f| v.union(f.map.view));
    let (w, h) = map_size(&view);
    let n = figures.len() as u32;
    {
        let root = SVGBackend::with_string(&mut svg, (w * n + KEY_WIDTH as u32, h + 30))
            .into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(title, (FONT, 18)).map_err(plot_error)?;
        let (maps, right) = root.split_horizontally(w * n);
        let mut keys = Vec::new();
        for (area, f) in maps.split_evenly((1, figures.len())).iter().zip(figures) {
            let mut f = f.clone();
            f.map.view = view;
            area.draw(&Text::new(
                format!("{} m cells", f.map.row.resolution),
                (MAP_LEFT as i32, 2),
                (FONT, 13).into_font(),
            ))
            .map_err(plot_error)?;
            let mut these = Vec::new();
            draw_run(area, &f, &mut these)?;
            for k in these {
                if !keys.iter().any(|o: &Key| o.label == k.label) {
                    keys.push(k);
                }
            }
        }
        draw_keys(&right, &keys, MAP_TOP as i32)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// A named, coloured line of (t, value) points.
type Line<'a> = (&'a str, RGBColor, Vec<(f64, f64)>);

/// One panel of the time series: a y label and range, lines, and a cap
/// or limit drawn at plus and minus its value (dashed: a limit).
struct Panel<'a> {
    label: &'a str,
    lo: f64,
    hi: f64,
    lines: Vec<Line<'a>>,
    cap: Option<(f64, &'a str, bool)>,
}

/// The width of a time-series panel's legend, px.
const SERIES_KEY_WIDTH: u32 = 170;

fn draw_panel(area: &Area<'_>, t_end: f64, p: Panel<'_>) -> Result<()> {
    let (plot, right) = area.split_horizontally(area.dim_in_pixel().0 - SERIES_KEY_WIDTH);
    let mut keys = Vec::new();
    let range = axis(p.lo, p.hi);
    let (lo, hi) = (range.start, range.end);
    let mut chart = ChartBuilder::on(&plot)
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(60)
        .build_cartesian_2d(axis(0.0, t_end), range)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .light_line_style(TRANSPARENT)
        .bold_line_style(BLACK.mix(0.12))
        .x_desc("t (s)")
        .y_desc(p.label)
        .label_style((FONT, 11))
        .draw()
        .map_err(plot_error)?;
    if let Some((cap, label, dashed)) = p.cap {
        let style = BLACK.mix(0.5).stroke_width(1);
        for c in [cap, -cap] {
            if c < lo || c > hi {
                continue;
            }
            let pts = [(0.0, c), (t_end, c)];
            if dashed {
                chart
                    .draw_series(DashedLineSeries::new(pts, 6, 4, style))
                    .map_err(plot_error)?;
            } else {
                chart
                    .draw_series(LineSeries::new(pts, style))
                    .map_err(plot_error)?;
            }
        }
        let grey = RGBColor(110, 110, 110);
        let swatch = if dashed {
            Swatch::Dashed(grey)
        } else {
            Swatch::Line(grey, 1)
        };
        keys.push(key(label, swatch));
    }
    for (name, color, points) in p.lines {
        // Clamped to the panel: a spike past it runs along its edge.
        chart
            .draw_series(LineSeries::new(
                points.into_iter().map(|(t, v)| (t, v.clamp(lo, hi))),
                color.stroke_width(1),
            ))
            .map_err(plot_error)?;
        keys.push(key(name, Swatch::Line(color, 1)));
    }
    draw_keys(&right, &keys, 20)
}

/// The symmetric range of a panel of `values` with a limit: at least
/// 1.25 times the limit, the values' reach if larger, at most 5 limits.
fn limit_range(limit: f64, values: &[&[(f64, f64)]]) -> f64 {
    let reach = values
        .iter()
        .flat_map(|v| v.iter())
        .map(|p| p.1.abs())
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    (reach * 1.1).clamp(1.25 * limit, 5.0 * limit)
}

/// A series panel of one error of the truth (`name`, m, got by `g`), from
/// 0 to a little above its largest.
fn error_panel(
    s: &[crate::output::figures::SeriesPoint],
    label: &'static str,
    name: &'static str,
    g: fn(&crate::output::figures::SeriesPoint) -> f64,
) -> Panel<'static> {
    Panel {
        label,
        lo: 0.0,
        hi: s.iter().map(g).fold(0.0, f64::max).max(0.01) * 1.1,
        lines: vec![(name, PHYSICS, s.iter().map(|p| (p.t, g(p))).collect())],
        cap: None,
    }
}

/// A series panel's lines: the truth's, and the reference's beside it when
/// there is one.
fn with_reference<'a>(truth: Vec<(f64, f64)>, reference: &[(f64, f64)]) -> Vec<Line<'a>> {
    let mut lines = vec![("truth", PHYSICS, truth)];
    if !reference.is_empty() {
        lines.push(("reference", REFERENCE, reference.to_vec()));
    }
    lines
}

/// The series' speed panels: v and omega, commanded and executed, with
/// their caps.
fn speed_panels(f: &RunFigure) -> [Panel<'static>; 2] {
    let s = &f.series;
    let line = |g: fn(&crate::output::figures::SeriesPoint) -> f64| -> Vec<(f64, f64)> {
        s.iter().map(|p| (p.t, g(p))).collect()
    };
    let (v_cap, w_cap) = (f.map.row.max_speed, f.map.row.max_omega);
    [
        Panel {
            label: "v (m/s)",
            lo: -0.05 * v_cap,
            hi: 1.15 * v_cap,
            lines: vec![
                ("commanded", PLANNED, line(|p| p.v_cmd)),
                ("executed", PHYSICS, line(|p| p.v)),
            ],
            cap: Some((v_cap, "speed cap", false)),
        },
        Panel {
            label: "omega (rad/s)",
            lo: -1.15 * w_cap,
            hi: 1.15 * w_cap,
            lines: vec![
                ("commanded", PLANNED, line(|p| p.omega_cmd)),
                ("executed", PHYSICS, line(|p| p.omega)),
            ],
            cap: Some((w_cap, "speed cap", false)),
        },
    ]
}

/// The series' acceleration panels: dv/dt and domega/dt of the truth and
/// the reference against the robot's limits (dashed, labelled `a_label`
/// and `w_label`).
fn acceleration_panels<'a>(f: &RunFigure, a_label: &'a str, w_label: &'a str) -> [Panel<'a>; 2] {
    let a = &f.accel;
    let (a_lim, w_lim) = (f.map.row.max_accel, f.map.row.max_alpha);
    let a_top = limit_range(a_lim, &[&a.linear, &a.ref_linear]);
    let w_top = limit_range(w_lim, &[&a.angular, &a.ref_angular]);
    [
        Panel {
            label: "dv/dt (m/s²)",
            lo: -a_top,
            hi: a_top,
            lines: with_reference(a.linear.clone(), &a.ref_linear),
            cap: Some((a_lim, a_label, true)),
        },
        Panel {
            label: "dω/dt (rad/s²)",
            lo: -w_top,
            hi: w_top,
            lines: with_reference(a.angular.clone(), &a.ref_angular),
            cap: Some((w_lim, w_label, true)),
        },
    ]
}

/// The run's time series: v and ω (commanded and executed, with the caps),
/// heading (unwrapped, truth and reference), the executed linear and
/// angular accelerations of the truth and the reference against the
/// robot's limits (dashed), distance to the target and cross-track
/// error, against time.
///
/// # Errors
/// Only if plotters fails to draw into a string.
pub fn series_svg(f: &RunFigure) -> Result<String> {
    let s = &f.series;
    let line = |g: fn(&crate::output::figures::SeriesPoint) -> f64| -> Vec<(f64, f64)> {
        s.iter().map(|p| (p.t, g(p))).collect()
    };
    let (a_lim, w_lim) = (f.map.row.max_accel, f.map.row.max_alpha);
    let theta = line(|p| p.theta);
    let [_, _, h0, h1] = extent(
        theta.iter().chain(&f.ref_theta).copied(),
        [0.0, 0.0, -3.3, 3.3],
    );
    let h_pad = ((h1 - h0) * 0.08).max(0.2);
    let a_label = format!("limit ±{a_lim} m/s²");
    let w_label = format!("limit ±{w_lim} rad/s²");
    let [v, omega] = speed_panels(f);
    let [dv, domega] = acceleration_panels(f, &a_label, &w_label);
    let panels = [
        v,
        omega,
        Panel {
            label: "heading, unwrapped (rad)",
            lo: h0 - h_pad,
            hi: h1 + h_pad,
            lines: with_reference(theta, &f.ref_theta),
            cap: None,
        },
        dv,
        domega,
        error_panel(s, "distance to target (m)", "distance", |p| p.distance),
        error_panel(s, "cross-track (m)", "cross-track", |p| p.cross_track),
    ];
    let n = panels.len();
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (900, 40 + 170 * n as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(&f.title, (FONT, 16)).map_err(plot_error)?;
        let t_end = s.last().map_or(1.0, |p| p.t).max(0.1);
        for (area, panel) in root.split_evenly((n, 1)).iter().zip(panels) {
            draw_panel(area, t_end, panel)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// A bar of the heuristic figures: filled when the heuristic is
/// admissible, outlined (a pale fill inside) when not.
fn bar<C: Clone>(corners: [C; 2], color: RGBColor, admissible: bool) -> [Rectangle<C>; 2] {
    let [a, b] = corners;
    let (fill, width) = if admissible {
        (color.filled(), 1)
    } else {
        (color.mix(0.18).filled(), 2)
    };
    [
        Rectangle::new([a.clone(), b.clone()], fill),
        Rectangle::new([a, b], color.stroke_width(width)),
    ]
}

/// The x labels of the heuristic figure: the case under each group.
fn case_label(cases: &[String], x: f64) -> String {
    let i = x.round();
    if (x - i).abs() < 1e-6 && i >= 0.0 {
        cases.get(i as usize).cloned().unwrap_or_default()
    } else {
        String::new()
    }
}

/// Each case's cost above its optimum per heuristic: (%, moves).
fn excess_costs(f: &HeuristicsFigure) -> Vec<Vec<Option<(f64, f64)>>> {
    f.costs
        .iter()
        .zip(&f.optimal)
        .map(|(row, opt)| {
            row.iter()
                .map(|c| {
                    let (c, o) = (c.as_ref()?, opt.as_ref()?);
                    Some((100.0 * (c - o) / o.max(1e-9), c - o))
                })
                .collect()
        })
        .collect()
}

/// The heuristic legend: each heuristic, admissible or not under the
/// cost model, and how the bars say it.
fn heuristic_keys(f: &HeuristicsFigure) -> Vec<Key> {
    let mut keys = vec![key(
        format!("under {}:", f.cost_model),
        Swatch::Fill(TRANSPARENT),
    )];
    for (k, (h, &adm)) in f.heuristics.iter().zip(&f.admissible).enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        keys.push(if adm {
            key(format!("{h} (admissible)"), Swatch::Fill(color.to_rgba()))
        } else {
            key(format!("{h} (not admissible)"), Swatch::Outline(color))
        });
    }
    keys.push(key("filled: admissible", Swatch::Fill(TRANSPARENT)));
    keys.push(key("outlined: over-estimates", Swatch::Fill(TRANSPARENT)));
    keys.push(key("+N: moves above optimum", Swatch::Fill(TRANSPARENT)));
    keys
}

/// The top of the cost panel's axis, %: a fifth above the largest excess
/// cost (at least 8 %).
fn excess_top(excess: &[Vec<Option<(f64, f64)>>]) -> f64 {
    excess
        .iter()
        .flatten()
        .flatten()
        .map(|e| e.0)
        .fold(0.0f64, f64::max)
        .max(8.0)
        * 1.2
}

/// The heuristic figure's cost panel: cost above the optimum, %.
fn draw_excess(area: &Area<'_>, f: &HeuristicsFigure, width: f64) -> Result<()> {
    let nc = f.cases.len().max(1);
    let excess = excess_costs(f);
    let top = excess_top(&excess);
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.5..(nc as f64 - 0.5), axis(0.0, top))
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .light_line_style(TRANSPARENT)
        .x_labels(nc)
        .x_label_formatter(&|x: &f64| case_label(&f.cases, *x))
        .x_desc("case@grid")
        .y_desc("cost above the optimum (%)")
        .label_style((FONT, 11))
        .draw()
        .map_err(plot_error)?;
    if excess.iter().flatten().flatten().all(|e| e.1 <= 1e-9) {
        chart
            .draw_series(std::iter::once(Text::new(
                "every path found has the optimal cost (Dijkstra's)",
                (-0.4, top * 0.6),
                (FONT, 14).into_font(),
            )))
            .map_err(plot_error)?;
    }
    for (k, &admissible) in f.admissible.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        for (c, row) in excess.iter().enumerate() {
            let Some((pct, moves)) = row.get(k).copied().flatten() else {
                continue;
            };
            let x0 = c as f64 - 0.4 + k as f64 * width;
            // An optimal path's bar is a sliver on the axis.
            let h = pct.max(top * 0.006);
            chart
                .draw_series(bar([(x0, 0.0), (x0 + width * 0.9, h)], color, admissible))
                .map_err(plot_error)?;
            if moves > 1e-9 {
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("+{}", short(moves)),
                        (x0, h + top * 0.07),
                        (FONT, 13).into_font(),
                    )))
                    .map_err(plot_error)?;
            }
        }
    }
    Ok(())
}

/// The heuristic figure's effort panel: cells expanded, log axis.
fn draw_expanded(area: &Area<'_>, f: &HeuristicsFigure, width: f64) -> Result<()> {
    let nc = f.cases.len().max(1);
    let most = f
        .expanded
        .iter()
        .flatten()
        .flatten()
        .fold(1.0f64, |a, &b| a.max(b));
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(
            -0.5..(nc as f64 - 0.5),
            axis(1.0, most.min(AXIS_LIMIT) * 2.0).log_scale(),
        )
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .light_line_style(TRANSPARENT)
        .x_labels(nc)
        .x_label_formatter(&|x: &f64| case_label(&f.cases, *x))
        .x_desc("case@grid")
        .y_label_formatter(&|y: &f64| format!("{y}"))
        .y_desc("cells expanded (log)")
        .label_style((FONT, 11))
        .draw()
        .map_err(plot_error)?;
    for (k, &admissible) in f.admissible.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        for (c, row) in f.expanded.iter().enumerate() {
            let Some(v) = row.get(k).copied().flatten() else {
                continue;
            };
            let x0 = c as f64 - 0.4 + k as f64 * width;
            let corners = [(x0, 1.0), (x0 + width * 0.9, v.max(1.05))];
            chart
                .draw_series(bar(corners, color, admissible))
                .map_err(plot_error)?;
        }
    }
    Ok(())
}

/// The heuristic comparison, per case and heuristic: the path's cost
/// above the optimum (%, the extra moves written over the bar) and the
/// cells expanded (log axis); bars of admissible heuristics filled, of
/// inadmissible ones outlined; the legend beside them says which is which.
///
/// # Errors
/// Only if plotters fails to draw into a string.
pub fn heuristics_svg(f: &HeuristicsFigure) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1100, 760)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(&f.title, (FONT, 16)).map_err(plot_error)?;
        let (plots, right) = root.split_horizontally(860);
        let width = 0.8 / f.heuristics.len().max(1) as f64;
        let panels = plots.split_evenly((2, 1));
        draw_excess(&panels[0], f, width)?;
        draw_expanded(&panels[1], f, width)?;
        draw_keys(&right, &heuristic_keys(f), 30)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// The plot width of a panel of the paths figure, px.
const PANEL_W: f64 = 118.0;

/// The panels' layout, px: the case labels' column, the gap between
/// panels, a caption's height, the x labels' height.
const PANEL_LEFT: i32 = 150;
const PANEL_GAP: i32 = 16;
const PANEL_CAPTION: i32 = 30;
const PANEL_BOTTOM: i32 = 22;

/// A panel's plot height: the case's view at [`PANEL_W`] wide, equal
/// aspect.
fn panel_height(view: &View) -> i32 {
    let (w, h) = (view.x_max - view.x_min, view.y_max - view.y_min);
    let ph = PANEL_W * h / w;
    if ph.is_finite() {
        ph.clamp(30.0, 4.0 * PANEL_W).round() as i32
    } else {
        PANEL_W as i32
    }
}

/// The occupied and inflated cells of `map` in its view, as clipped
/// rectangles (m), each with its colour.
fn view_cells(map: &MapData) -> Vec<([(f64, f64); 2], RGBColor)> {
    let v = map.view;
    let res = map.row.resolution;
    let mut out = Vec::new();
    for (cells, color) in [(&map.inflated, INFLATED), (&map.occupied, OCCUPIED)] {
        let mask: std::collections::HashSet<(u32, u32)> = cells.iter().copied().collect();
        let runs = merged_runs(
            map.row.width,
            map.row.height,
            |ix, iy| mask.contains(&(ix, iy)),
            usize::MAX,
        )
        .unwrap_or_default();
        for (a, b) in runs {
            let x0 = (map.row.x_min + f64::from(a.ix) * res).max(v.x_min);
            let y0 = (map.row.y_min + f64::from(a.iy) * res).max(v.y_min);
            let x1 = (map.row.x_min + f64::from(b.ix + 1) * res).min(v.x_max);
            let y1 = (map.row.y_min + f64::from(b.iy + 1) * res).min(v.y_max);
            if x1 > x0 && y1 > y0 {
                out.push(([(x0, y0), (x1, y1)], color));
            }
        }
    }
    out
}

/// One panel of the paths figure: the case's cells, the heuristic's path
/// (dashed when it is not admissible), start and goal.
fn draw_path_panel(
    area: &Area<'_>,
    case: &crate::output::figures::PathCase,
    cells: &[([(f64, f64); 2], RGBColor)],
    panel: &crate::output::figures::PathPanel,
    (color, admissible, first): (RGBColor, bool, bool),
) -> Result<()> {
    let v = case.map.view;
    let ph = f64::from(panel_height(&v));
    let res = case.map.row.resolution;
    let (xs, xd) = cell_axis(v.x_min, v.x_max, case.map.row.x_min, res, PANEL_W);
    let (ys, yd) = cell_axis(v.y_min, v.y_max, case.map.row.y_min, res, ph);
    let mut chart = ChartBuilder::on(area)
        .x_label_area_size(PANEL_BOTTOM as u32)
        .y_label_area_size(if first { 44 } else { 0 })
        .build_cartesian_2d(xs, ys)
        .map_err(plot_error)?;
    let x_fmt = |x: &f64| format!("{x:.xd$}");
    let y_fmt = |y: &f64| format!("{y:.yd$}");
    let mut mesh = chart.configure_mesh();
    mesh.bold_line_style(BLACK.mix(0.1))
        .light_line_style(TRANSPARENT)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style((FONT, 9));
    if first {
        mesh.y_desc("y (m)");
    }
    mesh.draw().map_err(plot_error)?;
    chart
        .draw_series(cells.iter().map(|&(r, c)| Rectangle::new(r, c.filled())))
        .map_err(plot_error)?;
    let outline = if admissible {
        BLACK.mix(0.4).stroke_width(1)
    } else {
        color.stroke_width(3)
    };
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(v.x_min, v.y_min), (v.x_max, v.y_max)],
            outline,
        )))
        .map_err(plot_error)?;
    draw_panel_path(&mut chart, &panel.points, color, admissible)
}

/// Draws a heuristic's path `pts` on its panel (solid when `admissible`,
/// else dashed), with its start and goal.
fn draw_panel_path(
    chart: &mut MapChart<'_, '_>,
    pts: &[(f64, f64)],
    color: RGBColor,
    admissible: bool,
) -> Result<()> {
    if pts.len() > 1 {
        let style = color.stroke_width(2);
        if admissible {
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), style))
                .map_err(plot_error)?;
        } else {
            chart
                .draw_series(DashedLineSeries::new(pts.iter().copied(), 5, 3, style))
                .map_err(plot_error)?;
        }
    }
    if let (Some(&s), Some(&g)) = (pts.first(), pts.last()) {
        chart
            .draw_series(std::iter::once(Circle::new(s, 3, START.filled())))
            .map_err(plot_error)?;
        chart
            .draw_series(std::iter::once(Cross::new(g, 4, GOAL.stroke_width(2))))
            .map_err(plot_error)?;
    }
    Ok(())
}

/// A cost as a caption shows it: whole when it is, else to 2 decimals.
fn short(v: f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        format!("{v:.0}")
    } else {
        format!("{v:.2}")
    }
}

/// The caption of a panel: the heuristic, its cost and the cost above the
/// optimum.
fn panel_caption(
    h: &str,
    admissible: bool,
    cost: Option<f64>,
    optimal: Option<f64>,
) -> [String; 2] {
    let mark = if admissible {
        "admissible"
    } else {
        "NOT admissible"
    };
    let cost = match (cost, optimal) {
        (Some(c), Some(o)) if c > o + 1e-9 => {
            format!("cost {} (+{} over optimum)", short(c), short(c - o))
        }
        (Some(c), _) => format!("cost {} (optimal)", short(c)),
        (None, _) => "no path".to_string(),
    };
    [format!("{h} · {mark}"), cost]
}

/// Draws a case's row of the heuristic paths figure from `y` px down: its
/// label and optimum on the left, then a captioned panel per heuristic.
fn draw_case_row(
    root: &Area<'_>,
    f: &crate::output::figures::HeuristicPathsFigure,
    case: &crate::output::figures::PathCase,
    y: i32,
) -> Result<()> {
    let col = PANEL_W as i32 + PANEL_GAP;
    let ph = panel_height(&case.map.view);
    let optimal = case.optimal.map_or_else(
        || "no path".to_string(),
        |o| format!("optimum {}", short(o)),
    );
    for (i, line) in [case.label.clone(), optimal].into_iter().enumerate() {
        root.draw(&Text::new(
            line,
            (10, y + PANEL_CAPTION + 10 + 16 * i as i32),
            (FONT, 12).into_font(),
        ))
        .map_err(plot_error)?;
    }
    let cells = view_cells(&case.map);
    for (k, panel) in case.panels.iter().enumerate() {
        let admissible = f.admissible.get(k).copied().unwrap_or(true);
        let color = PALETTE[k % PALETTE.len()];
        let x = PANEL_LEFT + k as i32 * col;
        let caption = panel_caption(&f.heuristics[k], admissible, panel.cost, case.optimal);
        for (i, line) in caption.into_iter().enumerate() {
            root.draw(&Text::new(
                line,
                (x - 44 * i32::from(k == 0), y + 12 * i as i32),
                (FONT, 10).into_font(),
            ))
            .map_err(plot_error)?;
        }
        let (left, w) = if k == 0 {
            (x - 44, PANEL_W as i32 + 44)
        } else {
            (x, PANEL_W as i32)
        };
        let area = root
            .clone()
            .shrink((left, y + PANEL_CAPTION), (w, ph + PANEL_BOTTOM));
        draw_path_panel(&area, case, &cells, panel, (color, admissible, k == 0))?;
    }
    Ok(())
}

/// The heuristic paths figure's legend: a row across its foot, `height`
/// px being the figure's.
fn draw_path_keys(root: &Area<'_>, height: i32) -> Result<()> {
    let keys = [
        key("inflated", Swatch::Fill(INFLATED.to_rgba())),
        key("occupied", Swatch::Fill(OCCUPIED.to_rgba())),
        key("start", Swatch::Dot(START)),
        key("goal", Swatch::Cross(GOAL)),
        key(
            "path: solid admissible, dashed not",
            Swatch::Line(PLANNED, 2),
        ),
    ];
    for (i, k) in keys.iter().enumerate() {
        let area = root
            .clone()
            .shrink((10 + 200 * i as i32, height - 30), (200, 30));
        draw_keys(&area, std::slice::from_ref(k), 12)?;
    }
    Ok(())
}

/// Each heuristic's path per case, as small multiples: a row per case
/// (its panels cropped to all its heuristics' paths, axes in metres), a
/// column per heuristic; an inadmissible heuristic's panel is outlined in
/// its colour and its path dashed; each caption gives the cost and what it
/// is above the optimum.
///
/// # Errors
/// Only if plotters fails to draw into a string.
pub fn heuristic_paths_svg(f: &crate::output::figures::HeuristicPathsFigure) -> Result<String> {
    let nh = f.heuristics.len().max(1) as i32;
    let col = PANEL_W as i32 + PANEL_GAP;
    let width = (PANEL_LEFT + nh * col + 10).max(600);
    let rows: Vec<i32> = f
        .cases
        .iter()
        .map(|c| PANEL_CAPTION + panel_height(&c.map.view) + PANEL_BOTTOM + 14)
        .collect();
    let height = 70 + rows.iter().sum::<i32>() + 40;
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (width as u32, height as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        root.draw(&Text::new(
            f.title.clone(),
            (12, 10),
            (FONT, 15).into_font(),
        ))
        .map_err(plot_error)?;
        root.draw(&Text::new(
            format!(
                "rows: cases (label: case@grid, optimal cost); columns: heuristics; x (m) under each panel; under {} cost",
                f.cost_model
            ),
            (12, 32),
            (FONT, 12).into_font(),
        ))
        .map_err(plot_error)?;
        let mut y = 70;
        for (case, &row_h) in f.cases.iter().zip(&rows) {
            draw_case_row(&root, f, case, y)?;
            y += row_h;
        }
        draw_path_keys(&root, height)?;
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

/// `v` with at most 3 significant digits and no trailing zeros: a log
/// axis's 0.30000000000000004 prints 0.3.
fn short_number(v: f64) -> String {
    if !v.is_normal() {
        return format!("{v}");
    }
    let t = format!(
        "{:.*}",
        (2 - v.abs().log10().floor() as i32).clamp(0, 9) as usize,
        v
    );
    crate::output::write::trim_zeros(&t).to_string()
}

/// One panel of a sweep figure (small multiples), px.
const SMALL_W: u32 = 330;
/// Its height, px.
const SMALL_H: u32 = 280;
/// Panels a row at most.
const SMALL_COLS: usize = 3;
/// Room for a sweep figure's title, px.
const SMALL_TITLE: u32 = 36;
/// A sweep figure's text size as plotters takes it: the SVG's `font-size`
/// is 1/1.24 of it, so 14 prints 11.3 px, the smallest text of a sweep
/// figure (shown at its natural width).
const TEXT: u32 = 14;
/// A panel's title.
const PANEL_TITLE: u32 = 16;
/// A sweep figure's title.
const TITLE: u32 = 19;

/// The colours of the outcomes, in [`crate::output::figures::OUTCOME_NAMES`]
/// order.
const OUTCOME_COLORS: [RGBColor; 5] = [
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(127, 127, 127),
];

/// The width of a legend column whose longest label has `chars`
/// characters, px.
fn key_column(chars: usize) -> u32 {
    (44 + 7 * u32::try_from(chars).unwrap_or(u32::MAX / 8)).clamp(150, 420)
}

/// A sweep figure's size: `n` panels in rows of [`SMALL_COLS`], a legend
/// column `key_w` wide on the right.
fn small_size(n: usize, key_w: u32) -> (u32, u32) {
    let cols = n.clamp(1, SMALL_COLS);
    let rows = u32::try_from(n.max(1).div_ceil(cols)).unwrap_or(1);
    (cols as u32 * SMALL_W + key_w, rows * SMALL_H + SMALL_TITLE)
}

/// Draws the title on `root`; returns the `n` panels' areas and the legend
/// column's.
fn small_multiples<'a>(
    root: &Area<'a>,
    title: &str,
    n: usize,
) -> Result<(Vec<Area<'a>>, Area<'a>)> {
    let body = root.titled(title, (FONT, TITLE)).map_err(plot_error)?;
    let cols = n.clamp(1, SMALL_COLS);
    let rows = n.max(1).div_ceil(cols);
    let (panels, keys) = body.split_horizontally(cols as u32 * SMALL_W);
    let areas = panels
        .split_evenly((rows, cols))
        .into_iter()
        .take(n.max(1))
        .collect();
    Ok((areas, keys))
}

/// The smallest gap between neighbouring resolutions, decades (0.3 for
/// one resolution), within 0.05 and 0.5.
fn resolution_gap(resolutions: &[f64]) -> f64 {
    let mut l: Vec<f64> = resolutions
        .iter()
        .filter(|r| r.is_finite() && **r > 0.0)
        .map(|r| r.log10())
        .collect();
    l.sort_by(f64::total_cmp);
    l.dedup();
    let gap = l
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    if gap.is_finite() {
        gap.clamp(0.05, 0.5)
    } else {
        0.3
    }
}

/// A log axis of resolutions whose ticks are exactly `resolutions`.
fn resolution_axis(resolutions: &[f64]) -> WithKeyPoints<LogCoord<f64>> {
    let ticks: Vec<f64> = resolutions
        .iter()
        .copied()
        .filter(|r| r.is_finite() && *r > 0.0 && *r <= AXIS_LIMIT)
        .collect();
    let (lo, hi) = ticks.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &r| {
        (lo.min(r), hi.max(r))
    });
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.1, 1.0) };
    let pad = 10f64.powf(resolution_gap(&ticks) * 0.6);
    axis(lo / pad, hi * pad).log_scale().with_key_points(ticks)
}

/// The factor that moves series `k` of `m` beside the others at a
/// resolution, so that no two series' marks overlap.
fn dodge(k: usize, m: usize, gap: f64) -> f64 {
    let m = m.max(1) as f64;
    10f64.powf((k as f64 - (m - 1.0) / 2.0) * gap * 0.6 / m)
}

type SweepChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<WithKeyPoints<LogCoord<f64>>, RangedCoordf64>>;

/// A panel's chart: its title, the resolution axis and `y` (about
/// `y_ticks` labels), the mesh.
fn sweep_panel<'a, 'b>(
    area: &'a Area<'b>,
    title: &str,
    resolutions: &[f64],
    (y, y_ticks): (std::ops::Range<f64>, usize),
    y_label: &str,
) -> Result<SweepChart<'a, 'b>> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, PANEL_TITLE))
        .margin(8)
        .x_label_area_size(44)
        .y_label_area_size(68)
        .build_cartesian_2d(resolution_axis(resolutions), y)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc("planning resolution, m (log)")
        .y_desc(y_label)
        .x_label_formatter(&|v| short_number(*v))
        .y_label_formatter(&|v| short_number(*v))
        .y_labels(y_ticks)
        .max_light_lines(1)
        .label_style((FONT, TEXT))
        .axis_desc_style((FONT, TEXT))
        .draw()
        .map_err(plot_error)?;
    Ok(chart)
}

/// The series labels of panels in order of first appearance: a label
/// keeps its colour (its index) in every panel.
fn series_labels<'a>(labels: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut out: Vec<&str> = Vec::new();
    for l in labels {
        if !out.contains(&l) {
            out.push(l);
        }
    }
    out
}

fn color_of(labels: &[&str], label: &str) -> RGBColor {
    PALETTE[labels.iter().position(|l| *l == label).unwrap_or(0) % PALETTE.len()]
}

/// The legend column's width for `keys`, px (see [`key_column`]).
fn keys_column(keys: &[Key]) -> u32 {
    key_column(
        keys.iter()
            .map(|k| k.label.chars().count())
            .max()
            .unwrap_or(0),
    )
}

/// The band figure's y range when it sets none: every band and value,
/// padded by 8 % of their span.
fn band_range(f: &crate::output::figures::BandFigure) -> (f64, f64) {
    let pts = f
        .panels
        .iter()
        .flat_map(|p| &p.series)
        .flat_map(|s| &s.points);
    let [_, _, y0, y1] = extent(
        pts.flat_map(|p| [p.low, p.value, p.high].map(|y| (0.0, y))),
        [0.0, 0.0, 0.0, 1.0],
    );
    let pad = ((y1 - y0) * 0.08).max(1e-6);
    (y0 - pad, y1 + pad)
}

/// Draws one series of a band panel in `color`, its resolutions scaled by
/// `shift` (dodged beside the others): a bar from each band's low to its
/// high end, the line through the values, a dot at each.
fn draw_band_series(
    chart: &mut SweepChart<'_, '_>,
    s: &crate::output::figures::BandSeries,
    color: RGBColor,
    shift: f64,
) -> Result<()> {
    let at = |p: &crate::output::figures::BandPoint| p.resolution * shift;
    chart
        .draw_series(s.points.iter().map(|p| {
            PathElement::new(vec![(at(p), p.low), (at(p), p.high)], color.stroke_width(2))
        }))
        .map_err(plot_error)?;
    chart
        .draw_series(LineSeries::new(
            s.points.iter().map(|p| (at(p), p.value)),
            color.stroke_width(2),
        ))
        .map_err(plot_error)?;
    chart
        .draw_series(
            s.points
                .iter()
                .map(|p| Circle::new((at(p), p.value), 4, color.filled())),
        )
        .map_err(plot_error)?;
    Ok(())
}

/// Values against the planning resolution, small multiples: a panel per
/// case (or planner, or group) on the same axes; in each, a line a series
/// through its values with a bar from the band's low to its high end at
/// each resolution, series side by side (no band covers another). The log
/// axis has a labelled tick at each swept resolution; the legend stands in
/// a column beside the panels.
///
/// # Errors
/// Drawing errors.
pub fn band_svg(f: &crate::output::figures::BandFigure) -> Result<String> {
    let labels = series_labels(
        f.panels
            .iter()
            .flat_map(|p| &p.series)
            .map(|s| s.label.as_str()),
    );
    let mut keys: Vec<Key> = labels
        .iter()
        .filter(|l| !l.is_empty())
        .map(|l| key(*l, Swatch::Line(color_of(&labels, l), 2)))
        .collect();
    keys.push(key(f.band_label.clone(), Swatch::Whisker(PALETTE[0])));
    let key_w = keys_column(&keys);
    let y = f.y_range.unwrap_or_else(|| band_range(f));
    let gap = resolution_gap(&f.resolutions);
    let n = f.panels.len();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, small_size(n, key_w)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let (areas, key_area) = small_multiples(&root, &f.title, n)?;
        for (k, area) in areas.iter().enumerate() {
            let Some(panel) = f.panels.get(k) else {
                sweep_panel(
                    area,
                    "no runs",
                    &f.resolutions,
                    (axis(y.0, y.1), 10),
                    &f.y_label,
                )?;
                continue;
            };
            let mut chart = sweep_panel(
                area,
                &panel.label,
                &f.resolutions,
                (axis(y.0, y.1), 10),
                &f.y_label,
            )?;
            let m = panel.series.len();
            for (j, s) in panel.series.iter().enumerate() {
                let color = color_of(&labels, &s.label);
                draw_band_series(&mut chart, s, color, dodge(j, m, gap))?;
            }
        }
        draw_keys(&key_area, &keys, 40)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// The outcome figure's legend: the outcomes, top of the stack first, then
/// the series' `labels` in their bars' order (when they have any).
fn outcome_keys(labels: &[&str]) -> Vec<Key> {
    use crate::output::figures::OUTCOME_NAMES;
    let mut keys: Vec<Key> = (0..OUTCOME_NAMES.len())
        .rev()
        .map(|i| key(OUTCOME_NAMES[i], Swatch::Fill(OUTCOME_COLORS[i].to_rgba())))
        .collect();
    if labels.iter().any(|l| !l.is_empty()) {
        keys.push(key("bars, left to right:", Swatch::Blank));
        keys.extend(
            labels
                .iter()
                .map(|l| key(*l, Swatch::Outline(color_of(labels, l)))),
        );
    }
    keys
}

/// The most runs at one resolution of one series of the outcome figure (at
/// least 1).
fn most_runs(f: &crate::output::figures::OutcomeFigure) -> f64 {
    f.panels
        .iter()
        .flat_map(|p| &p.series)
        .flat_map(|s| &s.points)
        .map(|p| p.counts.iter().sum::<usize>())
        .max()
        .unwrap_or(1)
        .max(1) as f64
}

/// Draws one stacked bar of the outcome figure from `x0` to `x1` (in
/// resolution, m): the outcomes' counts from `reached` up, outlined in
/// `outline` (a series' colour, when there are several).
fn draw_outcome_bar(
    chart: &mut SweepChart<'_, '_>,
    p: &crate::output::figures::OutcomePoint,
    (x0, x1): (f64, f64),
    outline: Option<RGBColor>,
) -> Result<()> {
    let mut base = 0.0;
    for (i, &c) in p.counts.iter().enumerate() {
        if c == 0 {
            continue;
        }
        let top = base + c as f64;
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x0, base), (x1, top)],
                OUTCOME_COLORS[i].filled(),
            )))
            .map_err(plot_error)?;
        base = top;
    }
    if let Some(color) = outline {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x0, 0.0), (x1, base)],
                color.stroke_width(2),
            )))
            .map_err(plot_error)?;
    }
    Ok(())
}

/// Runs by outcome against the planning resolution as stacked bars, small
/// multiples: a panel per case (or planner, or group), a bar a series and
/// resolution (series side by side, each outlined in its colour), the
/// outcomes stacked from `reached` at the bottom.
///
/// # Errors
/// Drawing errors.
pub fn outcome_svg(f: &crate::output::figures::OutcomeFigure) -> Result<String> {
    let labels = series_labels(
        f.panels
            .iter()
            .flat_map(|p| &p.series)
            .map(|s| s.label.as_str()),
    );
    let keys = outcome_keys(&labels);
    let key_w = keys_column(&keys);
    let most = most_runs(f);
    let gap = resolution_gap(&f.resolutions);
    let n = f.panels.len();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, small_size(n, key_w)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let (areas, key_area) = small_multiples(&root, &f.title, n)?;
        for (k, area) in areas.iter().enumerate() {
            let (title, series) = f.panels.get(k).map_or(("no runs", &[][..]), |p| {
                (p.label.as_str(), p.series.as_slice())
            });
            // Whole runs: a label at each count up to 10.
            let ticks = (most as usize + 1).min(11);
            let mut chart = sweep_panel(
                area,
                title,
                &f.resolutions,
                (0.0..most * 1.05, ticks),
                "runs",
            )?;
            let m = series.len();
            let half = 10f64.powf(gap * 0.25 / m.max(1) as f64);
            for (j, s) in series.iter().enumerate() {
                let color = color_of(&labels, &s.label);
                let shift = dodge(j, m, gap);
                for p in &s.points {
                    let x = p.resolution * shift;
                    draw_outcome_bar(
                        &mut chart,
                        p,
                        (x / half, x * half),
                        (m > 1).then_some(color),
                    )?;
                }
            }
        }
        draw_keys(&key_area, &keys, 40)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// A scatter, a colour a label, the legend in a column beside the plot.
///
/// # Errors
/// Drawing errors.
pub fn scatter_svg(f: &crate::output::figures::ScatterFigure) -> Result<String> {
    let [x0, x1, y0, y1] = extent(f.points.iter().map(|p| (p.x, p.y)), [0.0, 1.0, 0.0, 1.0]);
    let (px, py) = (((x1 - x0) * 0.08).max(1e-6), ((y1 - y0) * 0.08).max(1e-6));
    let labels = series_labels(f.points.iter().map(|p| p.label.as_str()));
    let keys: Vec<Key> = labels
        .iter()
        .map(|l| key(*l, Swatch::Dot(color_of(&labels, l))))
        .collect();
    let key_w = key_column(labels.iter().map(|l| l.chars().count()).max().unwrap_or(0));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (640 + key_w, 460)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let body = root.titled(&f.title, (FONT, TITLE)).map_err(plot_error)?;
        let (plot, key_area) = body.split_horizontally(640);
        let mut chart = ChartBuilder::on(&plot)
            .margin(10)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(axis(x0 - px, x1 + px), axis(y0 - py, y1 + py))
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc(&f.x_label)
            .y_desc(&f.y_label)
            .x_label_formatter(&|v| short_number(*v))
            .y_label_formatter(&|v| short_number(*v))
            .max_light_lines(1)
            .label_style((FONT, TEXT))
            .axis_desc_style((FONT, TEXT))
            .draw()
            .map_err(plot_error)?;
        for label in &labels {
            let color = color_of(&labels, label);
            chart
                .draw_series(
                    f.points
                        .iter()
                        .filter(|p| p.label == *label)
                        .map(|p| Circle::new((p.x, p.y), 4, color.filled())),
                )
                .map_err(plot_error)?;
        }
        draw_keys(&key_area, &keys, 20)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}
