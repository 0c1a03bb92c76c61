//! Bad inputs: world files. Each row is ds1.toml with one edit (or a small
//! world of its own), loaded by `grid`, `plan`, `run` or the main job; the
//! message names the file and line, the field, the value and what was
//! expected.

use super::{Bad, DS1, ds1_with};

/// A row that writes `text` as `w.toml` and runs `args` on it.
fn world(what: &'static str, text: String, args: &[&'static str], names: &[&'static str]) -> Bad {
    let mut full = vec!["--world", "w.toml"];
    full.extend_from_slice(args);
    let leaked: &'static [&'static str] = Box::leak(full.into_boxed_slice());
    Bad::new(what, leaked, names).file("w.toml", text)
}

const GRID: &[&str] = &["grid", "--grid", "fine"];
const PLAN: &[&str] = &["plan", "--case", "fine-A"];
const RUN: &[&str] = &["run", "--case", "fine-A"];

pub fn rows() -> Vec<Bad> {
    let mut rows = table();
    rows.extend(meaningless_rows());
    rows.extend(event_rows());
    rows
}

/// ds1 with `n` circles in its top-left corner, each moved by an event
/// through `per` waypoints.
fn moving(n: usize, per: usize) -> String {
    use std::fmt::Write as _;
    let mut text = DS1.to_string();
    for k in 0..n {
        let _ = write!(
            text,
            "\n[[obstacles]]\nkind = \"circle\"\nid = \"m{k}\"\ncenter = [-1.5, 5.5]\nradius = 0.05\n"
        );
    }
    let points = vec!["[-1.5, 5.5]"; per].join(", ");
    for k in 0..n {
        let _ = write!(
            text,
            "\n[[events]]\nobstacle = \"m{k}\"\naction = \"move\"\nat = 0.5\nwaypoints = [{points}]\nspeed = 0.1\n"
        );
    }
    text
}

/// Events past what a world may have, and a time limit past the rows its
/// changing obstacles may make.
fn event_rows() -> Vec<Bad> {
    vec![
        world(
            "101 events",
            moving(101, 1),
            GRID,
            &[
                "w.toml:",
                "`events[100]`",
                "event 101 of 101",
                "at most 100 events",
            ],
        ),
        world(
            "a move through 101 waypoints",
            moving(1, 101),
            GRID,
            &[
                "w.toml:",
                "`events[0].waypoints`",
                "101 points",
                "at most 100 waypoints in one move",
            ],
        ),
        world(
            "1020 waypoints in all",
            moving(17, 60),
            GRID,
            &[
                "`events[16].waypoints`",
                "1020 in all",
                "at most 1000 waypoints in all",
            ],
        ),
        world(
            "a time limit at which 100 moving obstacles make too many rows",
            moving(100, 2),
            &["run", "--case", "fine-A", "--time-limit", "2000"],
            &[
                "time limit is 2000",
                "at most 1999 s with the 100 obstacles",
                "200000 rows",
            ],
        ),
    ]
}

/// Fields that would mean nothing, or a value no case would notice.
fn meaningless_rows() -> Vec<Bad> {
    let edit = |from: &str, to: &str| ds1_with(from, to);
    let unused_grid = |resolution: &str| {
        format!("{DS1}\n[[grids]]\nname = \"unused\"\nresolution = {resolution}\n")
    };
    vec![
        world(
            "an obstacle point's radius of 1e-300 m",
            edit("id = \"L6\"\n", "id = \"L6\"\nradius = 1e-300\n"),
            GRID,
            &[
                "w.toml:78",
                "`obstacles[0].radius`",
                "1e-300",
                "at least 0.001 m",
            ],
        ),
        world(
            "a circle of radius 1e-5 m",
            format!("{DS1}\n[[obstacles]]\nkind = \"circle\"\ncenter = [0, 0]\nradius = 1e-5\n"),
            GRID,
            &["`obstacles[", "].radius`", "0.00001", "at least 0.001 m"],
        ),
        world(
            "a preset no case uses, past the memory cap",
            unused_grid("1e-6"),
            PLAN,
            &[
                "w.toml:",
                "`grids[2].resolution`",
                "0.000001",
                "the memory cap",
            ],
        ),
        world(
            "a corner speed above the speed cap",
            format!("{DS1}\n[control]\ncorner_speed = 0.6\n"),
            RUN,
            &[
                "w.toml:151",
                "`control.corner_speed`",
                "0.6",
                "robot.max_speed (0.5 m/s)",
            ],
        ),
        world(
            "a goal tolerance wider than a tenth of the world",
            format!("{DS1}\n[control]\ngoal_tolerance = 5\n"),
            RUN,
            &[
                "w.toml:151",
                "`control.goal_tolerance`",
                "is 5,",
                "a tenth of the world's smaller side (0.7 m)",
            ],
        ),
        world(
            "a proportional gain past the cap",
            format!("{DS1}\n[control]\nkp_omega = 2000\n"),
            RUN,
            &["w.toml:151", "`control.kp_omega`", "2000", "at most 1000"],
        ),
        world(
            "integral limits past the cap",
            format!("{DS1}\n[control]\nintegral_limit_v = 5000\n"),
            GRID,
            &[
                "w.toml:151",
                "`control.integral_limit_v`",
                "5000",
                "at most 1000",
            ],
        ),
    ]
}

#[expect(clippy::too_many_lines, reason = "a table: one row a line")]
fn table() -> Vec<Bad> {
    let edit = |from: &str, to: &str| ds1_with(from, to);
    vec![
        // Syntax and structure.
        world("not TOML", "name = \n".into(), GRID, &["w.toml", "line 1"]),
        world(
            "[[robot]], an array of one-table sections",
            edit("[robot]", "[[robot]]"),
            GRID,
            &[
                "w.toml:",
                "`[robot]` is one table; write `[robot]`, not `[[robot]]`",
            ],
        ),
        world(
            "[grids], one table for a list",
            DS1.replacen("[[grids]]", "[grids]", 1),
            GRID,
            &["w.toml:", "write `[[grids]]`, not `[grids]`"],
        ),
        world(
            "text for a number of metres",
            edit("radius = 0.04", "radius = \"small\""),
            GRID,
            &["w.toml", "line", "radius", "expected a number of metres"],
        ),
        world(
            "a table for a number",
            edit("max_speed = 0.5", "max_speed = { v = 0.5 }"),
            GRID,
            &[
                "w.toml",
                "max_speed",
                "is a table, expected a number in m/s",
            ],
        ),
        world(
            "a world name with a right-to-left override and a zero-width space",
            DS1.replacen("name = \"ds1\"", "name = \"ds\u{202e}1\u{200b}\"", 1),
            GRID,
            &["w.toml:5", "`name`", "U+202E", "format character"],
        ),
        world(
            "a description with a zero-width space",
            DS1.replacen("description = \"", "description = \"\u{200b}", 1),
            GRID,
            &["w.toml:6", "`description`", "U+200B"],
        ),
        world(
            "an unknown key",
            edit("[robot]", "[robot]\ncolour = \"red\""),
            GRID,
            &["w.toml", "colour"],
        ),
        world(
            "an unknown table",
            format!("{DS1}\n[wheels]\nn = 4\n"),
            GRID,
            &["w.toml", "wheels"],
        ),
        world(
            "no bounds",
            DS1.replace("[bounds]", "[bounds_]"),
            GRID,
            &["w.toml", "bounds"],
        ),
        world(
            "no name",
            DS1.replacen("name = \"ds1\"", "", 1),
            GRID,
            &["w.toml", "name"],
        ),
        world(
            "an empty world name",
            edit("name = \"ds1\"", "name = \"\""),
            GRID,
            &["w.toml:5", "name", "1 to 64"],
        ),
        world(
            "a world name with a newline",
            edit("name = \"ds1\"", "name = \"a\\nb\""),
            GRID,
            &["w.toml:5", "control character"],
        ),
        // Points: exactly two finite numbers.
        world(
            "a start with four elements",
            edit("start = [0.5, -1.5]", "start = [0.75, 0.75, \"junk\", 7]"),
            GRID,
            &["w.toml", "line 41", "junk"],
        ),
        world(
            "a start with three numbers",
            edit("start = [0.5, -1.5]", "start = [0.5, -1.5, 7]"),
            GRID,
            &["w.toml", "line 41", "exactly two numbers"],
        ),
        world(
            "a start with one number",
            edit("start = [0.5, -1.5]", "start = [0.5]"),
            GRID,
            &[
                "w.toml",
                "line 41",
                "is an array of 1 value, expected a point",
            ],
        ),
        world(
            "a start outside the bounds",
            edit("start = [0.5, -1.5]", "start = [50.5, -1.5]"),
            GRID,
            &["w.toml:41", "cases[0].start", "inside the world bounds"],
        ),
        world(
            "a goal of NaN",
            edit("goal = [0.5, 1.5]", "goal = [nan, 1.5]"),
            GRID,
            &["w.toml:42", "cases[0].goal", "finite"],
        ),
        world(
            "a point obstacle at inf",
            edit("at = [1.88032539, -5.57229508]", "at = [inf, -5.57229508]"),
            GRID,
            &["w.toml:78", "at"],
        ),
        world(
            "a point obstacle with a third number",
            edit("at = [1.88032539, -5.57229508]", "at = [1.88, -5.57, nan]"),
            GRID,
            &["w.toml", "line 78", "exactly two numbers"],
        ),
        // Bounds.
        world(
            "x_max of NaN",
            edit("x_max = 5.0", "x_max = nan"),
            GRID,
            &["w.toml:10", "bounds.x_max", "NaN"],
        ),
        world(
            "inverted bounds",
            edit("x_max = 5.0", "x_max = -5.0"),
            GRID,
            &["w.toml:10", "bounds.x_max", "-5"],
        ),
        world(
            "bounds of 1e308",
            edit("x_max = 5.0", "x_max = 1e308"),
            GRID,
            &["w.toml:10", "x_max"],
        ),
        world(
            "a string for y_min",
            edit("y_min = -6.0", "y_min = \"low\""),
            GRID,
            &["w.toml", "line 11", "low"],
        ),
        // The robot.
        world(
            "a negative radius",
            edit("radius = 0.04 ", "radius = -0.04 "),
            GRID,
            &["w.toml:21", "robot.radius", "-0.04"],
        ),
        world(
            "a radius of 1e308",
            edit("radius = 0.04 ", "radius = 1e308 "),
            GRID,
            &["w.toml:21", "robot.radius"],
        ),
        world(
            "a max_speed of 0",
            edit("max_speed = 0.5 ", "max_speed = 0 "),
            GRID,
            &["w.toml:23", "robot.max_speed"],
        ),
        world(
            "a max_speed of 1e9",
            edit("max_speed = 0.5 ", "max_speed = 1e9 "),
            GRID,
            &["w.toml:23", "robot.max_speed", "20"],
        ),
        world(
            "a max_accel of NaN",
            edit("max_accel = 0.288 ", "max_accel = nan "),
            GRID,
            &["w.toml:25", "robot.max_accel"],
        ),
        world(
            "a heading of 1e300",
            edit(
                "start_heading = -1.5707963267948966",
                "start_heading = 1e300",
            ),
            GRID,
            &["w.toml:22", "start_heading", "2 pi"],
        ),
        world(
            "a radius of 1e-9",
            edit("radius = 0.04 ", "radius = 1e-9 "),
            GRID,
            &["w.toml:21", "robot.radius", "at least 0.001"],
        ),
        world(
            "a case named -x",
            edit("name = \"fine-A\"", "name = \"-x\""),
            GRID,
            &["w.toml:58", "\"-x\"", "starting with a letter or digit"],
        ),
        world(
            "cases differing only in case",
            edit("name = \"fine-A\"", "name = \"FINE-B\""),
            GRID,
            &["w.toml:64", "fine-B", "ignoring case"],
        ),
        world(
            "turn_in_place above pi",
            format!("{DS1}\n[control]\nturn_in_place = 100.0\n"),
            RUN,
            &["turn_in_place", "pi"],
        ),
        world(
            "an integral limit of 1e300",
            format!("{DS1}\n[control]\nintegral_limit_v = 1e300\n"),
            RUN,
            &["integral_limit_v", "1000"],
        ),
        world(
            "a heading of inf",
            edit("start_heading = -1.5707963267948966", "start_heading = inf"),
            GRID,
            &["w.toml:22", "start_heading"],
        ),
        world(
            "a mass of 0",
            edit("max_alpha = 5.579 ", "mass = 0.0\nmax_alpha = 5.579 "),
            RUN,
            &["w.toml", "robot.mass", "0.01 to 10000"],
        ),
        // Grids.
        world(
            "a grid resolution of 0",
            edit("resolution = 1.0 ", "resolution = 0.0 "),
            GRID,
            &["w.toml:30", "resolution"],
        ),
        world(
            "a grid resolution of -1",
            edit("resolution = 1.0 ", "resolution = -1.0 "),
            GRID,
            &["w.toml:30", "resolution", "-1"],
        ),
        world(
            "a grid inflation of NaN",
            edit("inflation = 0.0", "inflation = nan"),
            GRID,
            &["w.toml:31", "inflation"],
        ),
        world(
            "a grid inflation of -0.3",
            edit("inflation = 0.3 ", "inflation = -0.3 "),
            GRID,
            &["w.toml:36", "inflation", "-0.3"],
        ),
        world(
            "an unknown inflation shape",
            edit("inflation_shape = \"square\"", "inflation_shape = \"star\""),
            GRID,
            &["w.toml:37", "star", "square"],
        ),
        world(
            "max_cells of 0",
            edit("inflation = 0.0", "inflation = 0.0\nmax_cells = 0"),
            GRID,
            &["w.toml:32", "max_cells"],
        ),
        world(
            "a grid named twice",
            edit("name = \"fine\"", "name = \"coarse\""),
            GRID,
            &["w.toml:34", "coarse", "not used before"],
        ),
        world(
            "an inflation of 1e308 in the world file",
            edit("inflation = 0.3 ", "inflation = 1e308 "),
            GRID,
            &["inflation", "1e308", "leaves some cell free"],
        ),
        world(
            "a grid too fine for max_cells",
            edit("resolution = 0.1 ", "resolution = 0.001 "),
            GRID,
            &["cells", "max_cells"],
        ),
        world(
            "a grid past the memory cap, refused at load",
            edit("resolution = 0.1 ", "resolution = 1e-7 "),
            GRID,
            &[
                "w.toml:35",
                "`grids[1].resolution`",
                "1e-7",
                "the memory cap",
                "70000000 x 120000000",
            ],
        ),
        world(
            "a grid coarser than the world",
            edit("resolution = 1.0 ", "resolution = 1e9 "),
            &["grid", "--grid", "coarse"],
            &["resolution", "at least 2 x 2 cells"],
        ),
        // Cases: names become folder names.
        world(
            "a case named ..",
            edit("name = \"fine-A\"", "name = \"..\""),
            &[],
            &["w.toml:58", "cases[3].name", "\"..\"", "file names"],
        ),
        world(
            "a case named .",
            edit("name = \"fine-A\"", "name = \".\""),
            &[],
            &["w.toml:58", "\".\""],
        ),
        world(
            "a case named .hidden",
            edit("name = \"fine-A\"", "name = \".hidden\""),
            &[],
            &["w.toml:58", ".hidden"],
        ),
        world(
            "a case name with a slash",
            edit("name = \"fine-A\"", "name = \"a/b\""),
            &[],
            &["w.toml:58", "a/b"],
        ),
        world(
            "a case name of 100 letters",
            edit(
                "name = \"fine-A\"",
                &format!("name = \"{}\"", "a".repeat(100)),
            ),
            &[],
            &["w.toml:58", "1 to 64"],
        ),
        world(
            "an empty case name",
            edit("name = \"fine-A\"", "name = \"\""),
            &[],
            &["w.toml:58", "cases[3].name"],
        ),
        world(
            "a case named twice",
            edit("name = \"fine-A\"", "name = \"coarse-A\""),
            &[],
            &["w.toml:58", "coarse-A", "not used before"],
        ),
        world(
            "a case on an unknown grid",
            edit("grid = \"coarse\"", "grid = \"medium\""),
            GRID,
            &["w.toml", "medium", "coarse"],
        ),
        world(
            "a world with no cases runs no main job",
            {
                let end = DS1.find("[[cases]]").unwrap();
                let obstacles = DS1.find("[[obstacles]]").unwrap();
                format!("{}{}", &DS1[..end], &DS1[obstacles..])
            },
            &[],
            &["w.toml", "cases", "at least one [[cases]]"],
        ),
        world(
            "a start inside an obstacle, in the run",
            edit("start = [0.5, -1.5]", "start = [1.77, -2.44]"),
            &["run", "--case", "coarse-A"],
            &["w.toml", "case coarse-A", "start pose", "overlaps"],
        ),
        world(
            "a start on an occupied cell under octile",
            edit("start = [0.5, -1.5]", "start = [1.77, -2.44]"),
            &["plan", "--case", "coarse-A", "--cost-model", "octile"],
            &["w.toml", "case coarse-A", "start", "occupied"],
        ),
        // Obstacles.
        world(
            "an unknown obstacle kind",
            edit("kind = \"point\"", "kind = \"blob\""),
            GRID,
            &["w.toml:76", "blob"],
        ),
        world(
            "an obstacle id used twice",
            edit("id = \"L6\"", "id = \"L11\""),
            GRID,
            &["w.toml", "L11", "not used before"],
        ),
        world(
            "a circle of radius -1",
            format!(
                "{DS1}\n[[obstacles]]\nkind = \"circle\"\ncenter = [1.0, 1.0]\nradius = -1.0\n"
            ),
            GRID,
            &["w.toml", "radius", "-1"],
        ),
        world(
            "a rect with min above max",
            format!("{DS1}\n[[obstacles]]\nkind = \"rect\"\nmin = [2.0, 2.0]\nmax = [1.0, 1.0]\n"),
            GRID,
            &["w.toml", "min", "max"],
        ),
        world(
            "a point with a rectangle's corner",
            edit(
                "at = [1.88032539, -5.57229508]",
                "at = [1.88032539, -5.57229508]\nmin = [0.0, 0.0]",
            ),
            GRID,
            &["w.toml", "min"],
        ),
        world(
            "bounds 1000 km wide",
            edit("x_max = 5.0", "x_max = 1e6"),
            GRID,
            &["w.toml:10", "bounds.x_max", "1e5 m"],
        ),
        world(
            "bounds at 1e300",
            edit("x_min = -2.0", "x_min = -1e300"),
            GRID,
            &["w.toml:9", "bounds.x_min", "1e8"],
        ),
        world(
            "30 000 boxes filling the grid again and again",
            {
                let mut t = String::from(
                    "name = \"many\"\n[bounds]\nx_min = 0.0\nx_max = 10.0\ny_min = 0.0\ny_max = 10.0\n",
                );
                for _ in 0..30_000 {
                    t.push_str(
                        "[[obstacles]]\nkind = \"rect\"\nmin = [0.3, 0.3]\nmax = [9.7, 9.7]\n",
                    );
                }
                t
            },
            &["grid", "--resolution", "0.01"],
            &["obstacles", "30000 shapes", "cells filled"],
        ),
        world(
            "max_cells above the memory cap",
            edit(
                "inflation = 0.0",
                "inflation = 0.0\nmax_cells = 10000000000",
            ),
            GRID,
            &["w.toml:32", "max_cells", "10000000000", "memory cap"],
        ),
        // Control and noise.
        world(
            "a control period of 0",
            format!("{DS1}\n[control]\nperiod = 0.0\n"),
            RUN,
            &["w.toml", "period"],
        ),
        world(
            "a control period of 1e-7",
            format!("{DS1}\n[control]\nperiod = 1e-7\n"),
            RUN,
            &["w.toml:151", "`control.period`", "1e-7", "0.001 to 1 s"],
        ),
        world(
            "an unknown controller",
            format!("{DS1}\n[control]\ncontroller = \"pid\"\n"),
            RUN,
            &["w.toml", "pid", "p"],
        ),
        world(
            "kp_v of -1",
            format!("{DS1}\n[control]\nkp_v = -1.0\n"),
            RUN,
            &["w.toml", "kp_v", "-1"],
        ),
        world(
            "kp_omega of 0",
            format!("{DS1}\n[control]\nkp_omega = 0.0\n"),
            RUN,
            &["kp_omega", "never turns"],
        ),
        world(
            "a goal tolerance of 1e308",
            format!("{DS1}\n[control]\ngoal_tolerance = 1e308\n"),
            RUN,
            &["goal_tolerance", "1e308", "a tenth of the world"],
        ),
        world(
            "a noise sigma of -1",
            format!("{DS1}\n[noise]\nxy = -1.0\n"),
            RUN,
            &["w.toml", "xy", "-1"],
        ),
        world(
            "an unknown noise key",
            format!("{DS1}\n[noise]\nloud = 1.0\n"),
            RUN,
            &["w.toml", "loud"],
        ),
        world(
            "a physics dt of 0",
            format!("{DS1}\n[physics]\ndt = 0.0\n"),
            RUN,
            &["w.toml", "dt"],
        ),
        world(
            "an unknown truth",
            format!("{DS1}\n[physics]\ntruth = \"voxels\"\n"),
            RUN,
            &["w.toml", "voxels"],
        ),
        world(
            "a slip of 5",
            format!("{DS1}\n[physics_noise]\nslip = 5.0\n"),
            RUN,
            &["w.toml", "slip", "5"],
        ),
        // Events.
        world(
            "an event on an unknown obstacle",
            format!("{DS1}\n[[events]]\nobstacle = \"L99\"\naction = \"vanish\"\nat = 1.0\n"),
            PLAN,
            &["w.toml", "L99"],
        ),
        world(
            "an event with no trigger",
            format!("{DS1}\n[[events]]\nobstacle = \"L6\"\naction = \"vanish\"\n"),
            PLAN,
            &["w.toml", "events[0].at", "missing", "a trigger"],
        ),
        world(
            "an event with both triggers",
            format!(
                "{DS1}\n[[events]]\nobstacle = \"L6\"\naction = \"vanish\"\nat = 1.0\nwhen_robot_enters = {{ min = [0.0, 0.0], max = [1.0, 1.0] }}\n"
            ),
            PLAN,
            &["w.toml", "events[0].at", "not both"],
        ),
        world(
            "an event at a negative time",
            format!("{DS1}\n[[events]]\nobstacle = \"L6\"\naction = \"vanish\"\nat = -1.0\n"),
            PLAN,
            &["w.toml", "events[0].at", "-1"],
        ),
        world(
            "a move to a waypoint outside the world",
            format!(
                "{DS1}\n[[events]]\nobstacle = \"L6\"\naction = \"move\"\nat = 1.0\nwaypoints = [[1.0, 1.0], [100.0, 1.0]]\nspeed = 0.3\n"
            ),
            PLAN,
            &[
                "w.toml",
                "events[0].waypoints",
                "(100, 1)",
                "inside the world bounds",
            ],
        ),
        world(
            "a move with no waypoints",
            format!(
                "{DS1}\n[[events]]\nobstacle = \"L6\"\naction = \"move\"\nat = 1.0\nwaypoints = []\nspeed = 0.3\n"
            ),
            PLAN,
            &["w.toml", "events[0].waypoints", "no points"],
        ),
        world(
            "a move at speed 0",
            format!(
                "{DS1}\n[[events]]\nobstacle = \"L6\"\naction = \"move\"\nat = 1.0\nwaypoints = [[1.0, 1.0]]\nspeed = 0.0\n"
            ),
            PLAN,
            &["w.toml", "events[0].speed"],
        ),
        world(
            "a vanish with waypoints",
            format!(
                "{DS1}\n[[events]]\nobstacle = \"L6\"\naction = \"vanish\"\nat = 1.0\nwaypoints = [[1.0, 1.0]]\n"
            ),
            PLAN,
            &["w.toml", "events[0].waypoints", "no waypoints on a vanish"],
        ),
        world(
            "an unknown action",
            format!("{DS1}\n[[events]]\nobstacle = \"L6\"\naction = \"explode\"\nat = 1.0\n"),
            PLAN,
            &["w.toml", "explode"],
        ),
        world(
            "a trigger region outside the world",
            format!(
                "{DS1}\n[[events]]\nobstacle = \"L6\"\naction = \"vanish\"\nwhen_robot_enters = {{ min = [0.0, 0.0], max = [100.0, 1.0] }}\n"
            ),
            PLAN,
            &["w.toml", "when_robot_enters", "inside the world bounds"],
        ),
        // Files.
        Bad::new(
            "a world file that does not exist",
            &["--world", "nope.toml", "grid", "--grid", "fine"],
            &["nope.toml"],
        ),
        Bad::new(
            "a world file that is a folder",
            &["--world", "d", "grid", "--grid", "fine"],
            &["d"],
        )
        .prepare(|dir| {
            std::fs::create_dir_all(dir.join("d")).unwrap();
        }),
        world(
            "a world file that is not UTF-8",
            String::from_utf8_lossy(b"name = \"\xff\"").into_owned(),
            GRID,
            &["w.toml"],
        )
        .code(2),
    ]
}
