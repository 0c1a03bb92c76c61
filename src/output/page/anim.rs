//! The report's animated drives: each drive's rows (the truth's poses and
//! contacts, the reference's poses, the decided cells, what the planner
//! sensed, the changing obstacles, the collisions) as JSON data in the
//! page, and the small inline script that plays them in an SVG (play,
//! pause, scrub, speed). No network, no external script: the page stays
//! one self-contained file.

use std::fmt::Write as _;

use crate::output::bundles::RunFiles;
use crate::sim::DriveMode;

/// One drive of the page's players.
#[derive(Debug, Clone, Copy)]
pub struct Drive<'a> {
    /// The run's files (summary, map, cells, waypoints, trajectory,
    /// obstacles, collisions).
    pub files: &'a RunFiles,
    /// The robot's radius, m.
    pub radius: f64,
    /// Half-width of the square the planner sensed around the robot's cell
    /// at each decision, in cells (0: nothing drawn; 1: the 8 neighbours).
    pub sensed: u32,
    /// The cells to draw as the map when they are not `files.cells` (the
    /// grid at the start): in a world whose obstacles change, the cells of
    /// the obstacles that never do, the others drawn where they are at each
    /// time from `files.obstacles`.
    pub cells: Option<&'a [crate::output::rows::GridCellRow]>,
}

/// The cell of `(x, y)` on `files`' map, if inside.
fn cell_of(files: &RunFiles, x: f64, y: f64) -> Option<(i64, i64)> {
    let m = &files.map;
    let ix = ((x - m.x_min) / m.resolution).floor();
    let iy = ((y - m.y_min) / m.resolution).floor();
    (ix >= 0.0 && iy >= 0.0 && ix < f64::from(m.width) && iy < f64::from(m.height))
        .then_some((ix as i64, iy as i64))
}

/// A decision of a drive planned while driving: when it was made, the
/// robot's cell then, and the cell it had been sent to (`None` for the
/// first decision).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Decision {
    /// Index of the trajectory row where the decision was made.
    pub row: usize,
    /// The robot's cell then.
    pub at: (i64, i64),
    /// The cell it had been sent to.
    pub intended: Option<(i64, i64)>,
}

impl Decision {
    /// Whether the robot landed elsewhere than it was sent.
    pub fn off_cell(&self) -> bool {
        self.intended.is_some_and(|c| c != self.at)
    }
}

/// The decisions of a drive planned while driving, from its trajectory:
/// leg `w` (the waypoint index of the rows) was decided where the robot
/// ended leg `w - 1`, at leg `w`'s first row, and leg `w - 1` had been sent
/// to the cell of waypoint `w - 1` (the first leg starts from the start
/// point).
pub fn decisions(files: &RunFiles) -> Vec<Decision> {
    let truth = &files.trajectory[..files.summary.steps.min(files.trajectory.len())];
    let cell = |r: &crate::output::rows::TrajectoryRow| match (r.ix, r.iy) {
        (Some(ix), Some(iy)) => Some((i64::from(ix), i64::from(iy))),
        _ => cell_of(files, r.x, r.y),
    };
    let mut out = Vec::new();
    for (row, r) in truth.iter().enumerate() {
        if row > 0 && truth[row - 1].waypoint == r.waypoint {
            continue;
        }
        // A row holds the pose at the start of its period: the first row
        // of a leg is where the previous leg ended.
        let Some(at) = cell(r) else {
            continue;
        };
        let intended = r
            .waypoint
            .checked_sub(1)
            .filter(|&w| w > 0)
            .and_then(|w| files.waypoints.get(w))
            .and_then(|w| cell_of(files, w.x, w.y));
        out.push(Decision { row, at, intended });
    }
    out
}

/// `v` as a JSON string that is also safe inside an HTML `<script>` and
/// in XML (no `<`, `>`, `&` as themselves).
fn json_str(v: &str) -> String {
    let mut s = String::from("\"");
    for c in v.chars() {
        match c {
            '"' => s.push_str("\\\""),
            '\\' => s.push_str("\\\\"),
            c if matches!(c, '<' | '>' | '&') || u32::from(c) < 0x20 => {
                let _ = write!(s, "\\u{:04x}", u32::from(c));
            }
            c => s.push(c),
        }
    }
    s.push('"');
    s
}

/// Appends `v` rounded to `decimals`, without trailing zeros.
fn num(s: &mut String, v: f64, decimals: usize) {
    s.push_str(crate::output::write::trim_zeros(
        &crate::output::write::decimals(v, decimals),
    ));
}

/// Appends `"key":[v,v,...]`.
fn array(s: &mut String, key: &str, values: impl Iterator<Item = f64>, decimals: usize) {
    let _ = write!(s, "\"{key}\":[");
    for (i, v) in values.enumerate() {
        if i > 0 {
            s.push(',');
        }
        num(s, v, decimals);
    }
    s.push_str("],");
}

/// The JSON of one drive.
fn drive_json(d: &Drive) -> String {
    let f = d.files;
    let sm = &f.summary;
    let truth = &f.trajectory[..sm.steps.min(f.trajectory.len())];
    let mut s = String::from("{");
    let _ = write!(
        s,
        "\"mode\":{},\"outcome\":{},",
        json_str(&sm.mode),
        json_str(&sm.outcome)
    );
    map_arrays(&mut s, d);
    phys_array(&mut s, f);
    array(&mut s, "wp", f.waypoints.iter().flat_map(|w| [w.x, w.y]), 4);
    pose_arrays(&mut s, f, truth);
    let planning = sm.drive_mode() == Some(DriveMode::PlanWhileDrive);
    decision_array(&mut s, f, planning);
    array(
        &mut s,
        "col",
        f.collisions.iter().flat_map(|c| [c.start, c.x, c.y]),
        3,
    );
    array(
        &mut s,
        "obs",
        f.obstacles
            .iter()
            .flat_map(|o| [o.t, o.x_min, o.y_min, o.x_max, o.y_max]),
        4,
    );
    let _ = write!(
        s,
        "\"radius\":{},\"sensed\":{}}}",
        crate::output::write::round_m(d.radius),
        if planning { d.sensed } else { 0 }
    );
    s
}

/// The drive's map: its frame (origin, m, cell side, m, columns, rows),
/// then its occupied and its inflated cells.
fn map_arrays(s: &mut String, d: &Drive) {
    let f = d.files;
    let m = &f.map;
    array(
        s,
        "map",
        [
            m.x_min,
            m.y_min,
            m.resolution,
            f64::from(m.width),
            f64::from(m.height),
        ]
        .into_iter(),
        9,
    );
    for (key, state) in [("occ", "occupied"), ("inf", "inflated")] {
        array(
            s,
            key,
            d.cells
                .unwrap_or(&f.cells)
                .iter()
                .filter(|c| c.state == state)
                .flat_map(|c| [f64::from(c.ix), f64::from(c.iy)]),
            0,
        );
    }
}

/// The truth's rows (time, s, pose, waypoint, contact) and the kinematic
/// reference's poses.
fn pose_arrays(
    s: &mut String,
    f: &crate::output::bundles::RunFiles,
    truth: &[crate::output::rows::TrajectoryRow],
) {
    array(s, "t", truth.iter().map(|r| r.t), 3);
    array(s, "x", truth.iter().map(|r| r.x), 4);
    array(s, "y", truth.iter().map(|r| r.y), 4);
    array(s, "th", truth.iter().map(|r| r.theta), 3);
    array(s, "w", truth.iter().map(|r| r.waypoint as f64), 0);
    array(
        s,
        "c",
        truth
            .iter()
            .map(|r| f64::from(u8::from(r.contact == Some(true)))),
        0,
    );
    let reference: Vec<_> = f
        .trajectory
        .iter()
        .filter_map(|r| Some((r.ref_x?, r.ref_y?, r.ref_theta?)))
        .collect();
    array(s, "rx", reference.iter().map(|r| r.0), 4);
    array(s, "ry", reference.iter().map(|r| r.1), 4);
    array(s, "rth", reference.iter().map(|r| r.2), 3);
}

/// The decisions of a drive `planning` while driving (none otherwise): the
/// row, the cell it was in and the cell it was sent to, five numbers each.
fn decision_array(s: &mut String, f: &crate::output::bundles::RunFiles, planning: bool) {
    let decided = if planning { decisions(f) } else { Vec::new() };
    array(
        s,
        "dec",
        decided.iter().flat_map(|d| {
            let (jx, jy) = d.intended.unwrap_or(d.at);
            [
                d.row as f64,
                d.at.0 as f64,
                d.at.1 as f64,
                jx as f64,
                jy as f64,
            ]
        }),
        0,
    );
}

/// The physical obstacles' pieces as the player draws them: shape (0 a
/// box of cells or a rectangle, 1 a circle) and box, five numbers a piece.
fn phys_array(s: &mut String, f: &crate::output::bundles::RunFiles) {
    array(
        s,
        "phys",
        f.truth.iter().flat_map(|t| {
            [
                f64::from(u8::from(t.shape == "circle")),
                t.x_min,
                t.y_min,
                t.x_max,
                t.y_max,
            ]
        }),
        4,
    );
}

/// A player of `drives` (a choice among them, play, pause, scrub, speed)
/// with the id `id`, as HTML; [`SCRIPT`] brings it to life.
pub fn player(id: &str, caption: &str, drives: &[Drive]) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "<figure class=\"player\" id=\"{id}\"><div class=\"bar\"><select aria-label=\"drive\">"
    );
    for (i, d) in drives.iter().enumerate() {
        let sm = &d.files.summary;
        let _ = write!(
            s,
            "<option value=\"{i}\">{}</option>",
            crate::output::page::escape(&format!(
                "{} on {} · {} ({}), {} · {}, noise {}, seed {} · {}",
                sm.case,
                sm.grid,
                sm.planner,
                sm.cost_model,
                sm.mode,
                sm.controller,
                if sm.quiet() { "off" } else { "on" },
                sm.seed,
                sm.outcome
            ))
        );
    }
    s.push_str(
        "</select><button type=\"button\" class=\"play\">play</button>\
<input type=\"range\" class=\"scrub\" min=\"0\" max=\"0\" value=\"0\" aria-label=\"time\"/>\
<select class=\"speed\" aria-label=\"speed\"><option value=\"1\">1x</option><option value=\"4\" selected=\"selected\">4x</option><option value=\"16\">16x</option></select>\
<span class=\"clock\">t = 0.0 s</span></div>\
<svg class=\"stage\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 1 1\" width=\"640\" height=\"480\"></svg>",
    );
    let _ = write!(
        s,
        "<figcaption>{}</figcaption><script type=\"application/json\">[",
        crate::output::page::escape(caption)
    );
    for (i, d) in drives.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        s.push_str(&drive_json(d));
    }
    s.push_str("]</script></figure>");
    s
}

/// The players' script (inline, once a page). It reads each player's
/// JSON, draws the chosen drive's map cropped to its route, and moves the
/// robot's disk and heading, its trail, the reference's ghost, the sensed
/// cells and decisions, the obstacles as they change and the collisions as
/// they happen. `data-frame` on each player is its current row.
pub const SCRIPT: &str = concat!("//<![CDATA[\n", include_str!("player.js"), "//]]>");

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::PlannerKind;
    use crate::sim::DriveMode;
    use crate::study::{OFF_CELL_NOISE, RunQuery, run_query};
    use crate::world::World;

    /// The decisions read back from the files are the run's own: one per
    /// leg, and the off-cell landings the run counted.
    #[test]
    fn decisions_from_the_files_find_every_off_cell_landing_the_run_counted() {
        let w = World::ds1();
        let mut landings = 0;
        for (case, seed) in [("fine-A", 5), ("fine-B", 3), ("fine-C", 1), ("coarse-B", 1)] {
            let mut q = RunQuery::for_case(&w, case, None).unwrap();
            q.plan.planner = PlannerKind::Online;
            q.mode = DriveMode::PlanWhileDrive;
            q.seed = seed;
            (q.physics.noise.wheel_speed, q.physics.noise.slip) = OFF_CELL_NOISE;
            let r = run_query(&w, &q).unwrap();
            let f = crate::output::bundles::run_files(&w, &r, false);
            let d = decisions(&f);
            assert_eq!(
                d.len(),
                r.drive.waypoints.len() - 1,
                "{case}: a decision a leg"
            );
            let off = d.iter().filter(|d| d.off_cell()).count();
            assert_eq!(off, r.drive.off_cell, "{case} seed {seed}");
            landings += off;
        }
        assert!(landings > 0, "the noise makes the robot land elsewhere");
    }

    #[test]
    fn json_strings_are_safe_in_a_script_and_in_xml() {
        assert_eq!(
            json_str("a\"b\\<&>\n"),
            r#""a\"b\\\u003c\u0026\u003e\u000a""#
        );
    }
}
