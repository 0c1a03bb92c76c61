//! Bad inputs: plot folders. Each row writes a folder that `gridnav plan
//! --case fine-A --svg --out p` (or `run --case coarse-A --svg --out r`,
//! `heuristics --svg --out h`) wrote, cut to a few rows, with one file
//! edited, and runs `gridnav plot` on it: the refusal must name the file
//! and line, the column and the value.

use std::fmt::Write as _;
use std::path::Path;

use super::Bad;

/// `plan --case fine-A --svg --out p --no-timing`'s files, each cut to a
/// few rows (a subset of a file's rows still redraws, if the path keeps
/// its first and last cells).
const PLAN: [(&str, &str); 5] = [
    (
        "p/map.csv",
        "world,x_min,y_min,x_max,y_max,resolution,width,height,max_speed,max_omega,max_accel,max_alpha,robot_radius\n\
         ds1,-2.0,-6.0,5.0,6.0,0.1,70,120,0.5,2.0,0.288,5.579,0.04\n",
    ),
    (
        "p/summary.csv",
        "world,case,grid,resolution,inflation,inflation_shape,cost_model,heuristic,admissible,planner,outcome,start_x,start_y,goal_x,goal_y,start_ix,start_iy,goal_ix,goal_iy,cost,steps,length_m,blocked_cells,expanded,scanned,pushes,plan_ms,replans,path_switches,sensor_range_m\n\
         ds1,fine-A,fine,0.1,0.3,square,course,chebyshev,true,offline,reached,2.45,-3.55,0.95,-1.55,44,24,29,44,23.0,23,2.797056275,0,93,93,224,,1,,\n",
    ),
    (
        "p/grid.csv",
        "ix,iy,x,y,state\n\
         35,1,1.55,-5.85,inflated\n\
         36,1,1.65,-5.85,inflated\n\
         38,4,1.85,-5.55,occupied\n",
    ),
    (
        "p/path.csv",
        "step,ix,iy,x,y,state,step_cost,cost,t\n\
         0,44,24,2.45,-3.55,free,0.0,0.0,0.0\n\
         1,43,25,2.35,-3.45,free,1.0,1.0,0.282842712\n\
         2,42,26,2.25,-3.35,free,1.0,2.0,0.565685425\n\
         23,29,44,0.95,-1.55,free,1.0,23.0,6.5\n",
    ),
    (
        "p/expanded.csv",
        "order,ix,iy,x,y,g\n\
         0,44,24,2.45,-3.55,0.0\n\
         1,43,25,2.35,-3.45,1.0\n\
         2,42,26,2.25,-3.35,2.0\n",
    ),
];

/// `run --case coarse-A --truth-resolution 1 --svg --out r --no-timing`'s
/// files, cut to a few rows.
const RUN: [(&str, &str); 6] = [
    (
        "r/map.csv",
        "world,x_min,y_min,x_max,y_max,resolution,width,height,max_speed,max_omega,max_accel,max_alpha,robot_radius\n\
         ds1,-2.0,-6.0,5.0,6.0,1.0,7,12,0.5,2.0,0.288,5.579,0.04\n",
    ),
    (
        "r/summary.csv",
        "world,case,grid,resolution,planner,cost_model,mode,controller,noise,seed,outcome,stuck_cause,success,time_to_goal,duration,path_length,planned_length,planned_cost,route_clearance,final_distance,cross_track_rms,cross_track_max,max_dv_dt,max_domega_dt,max_dv_dt_cmd,max_domega_dt_cmd,max_v,max_omega,max_v_cmd,max_omega_cmd,plans,effort,scanned,off_cell,steps,model,physics_dt,truth,truth_resolution,physics_noise,colliders,collision_policy,collisions,contact_time,max_penetration,min_clearance,first_collision_t,localization,localization_error_final,localization_error_max,ref_outcome,ref_time_to_goal,ref_path_length,divergence_final,divergence_spatial_mean,divergence_spatial_max,divergence_lag_mean,divergence_lag_max,mismatch_final,mismatch_max,time_to_goal_diff,path_length_diff,run_ms\n\
         ds1,coarse-A,coarse,1.0,offline,course,plan-then-drive,pi,\"0.002,0.005,0,0\",1,stuck,contact,false,,16.0,1.658596489,3.828427125,3.0,0.0,1.594443091,0.031830416,0.080267345,0.297983323,5.638647079,0.288,5.579,0.499999986,2.0,0.499999986,2.0,1,4,4,0,161,both,0.02,cells:1,1.0,\"0.005,0.01,0.005,0.01,0.02\",rectangles:14,record,2,9.84,0.00002072,-0.00002071,5.9,truth,0.0,0.0,reached,11.8,3.869153624,1.583839452,0.004792392,0.044133238,3.477963198,10.426888265,5.113470466,5.113470466,,-2.210557134,\n",
    ),
    (
        "r/grid.csv",
        "ix,iy,x,y,state\n\
         1,0,-0.5,-5.5,occupied\n\
         3,0,1.5,-5.5,occupied\n",
    ),
    (
        "r/waypoints.csv",
        "waypoint,x,y\n0,0.5,-1.5\n1,0.5,-0.5\n2,-0.5,0.5\n3,0.5,1.5\n",
    ),
    (
        "r/trajectory.csv",
        "t,x,y,theta,v,omega,v_cmd,omega_cmd,waypoint,target_x,target_y,ix,iy,distance_error,heading_error,cross_track,contact,clearance,ref_x,ref_y,ref_theta,ref_v,ref_omega,divergence\n\
         0.0,0.5,-1.5,-1.570796371,0.0,0.0,0.0,-0.5579,1,0.5,-0.5,2,4,1.0,-3.14159261,0.0,false,,0.5,-1.5,-1.570796327,0.0,0.0,0.0\n\
         0.1,0.500001729,-1.499779463,-1.588213325,-0.003117797,-0.39196834,0.0,-1.1158,1,0.5,-0.5,2,4,0.999779463,-3.124173927,1.729e-6,false,0.667261503,0.503327254,-1.498518665,-1.515642037,0.0,0.5579,0.003556506\n\
         0.2,0.500023782,-1.499314547,-1.64672482,-0.005261734,-0.810028672,0.0,-1.6737,1,0.5,-0.5,2,4,0.999314547,-3.065640362,0.000023782,false,0.667574844,0.502100893,-1.500338922,-1.394469829,0.0,1.1158,0.002315974\n",
    ),
    (
        "r/collisions.csv",
        "start,end,x,y,obstacle,contact_x,contact_y,max_penetration,max_impulse,impact_speed\n\
         5.9,5.98,0.084667087,-0.039987277,#3,0.084667087,0.000012723,0.00002072,0.0125,0.21\n\
         6.28,16.0,0.086378336,-0.039996214,#3,0.086378336,0.000003786,5.223e-6,0.0416,0.02\n",
    ),
];

/// `heuristics --svg --out h --no-timing`'s `heuristics.csv`, cut to three
/// rows.
const HEURISTICS: [(&str, &str); 1] = [(
    "h/heuristics.csv",
    "world,case,grid,cost_model,heuristic,admissible,outcome,cost,steps,expanded,optimal_cost,optimal,same_path_as_dijkstra,plan_ms\n\
     ds1,coarse-A,coarse,course,zero,true,reached,3.0,3,20,3.0,true,true,\n\
     ds1,coarse-A,coarse,course,chebyshev,true,reached,3.0,3,4,3.0,true,true,\n\
     ds1,coarse-A,coarse,course,octile,false,reached,3.0,3,4,3.0,true,true,\n",
)];

/// The heuristics folder with its paths: `heuristics.csv`, coarse-A's
/// Dijkstra path, the coarse grid's map and two of its cells.
const HEURISTIC_PATHS: [(&str, &str); 4] = [
    ("hp/heuristics.csv", HEURISTICS[0].1),
    (
        "hp/heuristic-paths.csv",
        "case,grid,heuristic,step,ix,iy,x,y\n\
         coarse-A,coarse,zero,0,2,4,0.5,-1.5\n\
         coarse-A,coarse,zero,1,2,5,0.5,-0.5\n\
         coarse-A,coarse,zero,2,1,6,-0.5,0.5\n\
         coarse-A,coarse,zero,3,2,7,0.5,1.5\n",
    ),
    (
        "hp/heuristic-map-coarse.csv",
        "world,x_min,y_min,x_max,y_max,resolution,width,height,max_speed,max_omega,max_accel,max_alpha,robot_radius\n\
         ds1,-2.0,-6.0,5.0,6.0,1.0,7,12,0.5,2.0,0.288,5.579,0.04\n",
    ),
    (
        "hp/heuristic-grid-coarse.csv",
        "ix,iy,x,y,state\n1,0,-0.5,-5.5,occupied\n3,0,1.5,-5.5,occupied\n",
    ),
];

/// A row on the heuristic paths folder: `file` with `from` replaced by
/// `to`.
fn paths(
    what: &'static str,
    file: &'static str,
    from: &str,
    to: &str,
    names: &[&'static str],
) -> Bad {
    let text = edited(&HEURISTIC_PATHS, file, &[(from, to)]);
    folder(&HEURISTIC_PATHS, what, file, &text, names)
}

fn no_heuristic_map(dir: &Path) {
    std::fs::remove_file(dir.join("hp/heuristic-map-coarse.csv")).unwrap();
}

fn heuristic_path_rows() -> Vec<Bad> {
    let accel = plan(
        "an acceleration limit of zero",
        "p/map.csv",
        ",0.288,5.579",
        ",0,5.579",
        &["p/map.csv:2", "`max_accel`", "is 0,", "<= 100 m/s^2"],
    );
    let mut missing = Bad::new(
        "heuristic-paths.csv without its grid's map",
        &["plot", "hp"],
        &["hp/heuristic-map-coarse.csv"],
    )
    .prepare(no_heuristic_map);
    for (path, text) in HEURISTIC_PATHS {
        missing = missing.file(path, text);
    }
    vec![
        paths(
            "a path's steps out of order",
            "hp/heuristic-paths.csv",
            "zero,2,1,6",
            "zero,5,1,6",
            &["hp/heuristic-paths.csv:4", "`step`", "5", "in order from 0"],
        ),
        paths(
            "a grid name with a slash (it names files)",
            "hp/heuristic-paths.csv",
            "coarse-A,coarse,zero,0",
            "coarse-A,p/coarse,zero,0",
            &["hp/heuristic-paths.csv:2", "`grid`", "a grid preset's name"],
        ),
        paths(
            "a path cell off its grid's map",
            "hp/heuristic-paths.csv",
            "zero,3,2,7",
            "zero,3,2,12",
            &["hp/heuristic-paths.csv:5", "`iy`", "0 to 11"],
        ),
        paths(
            "a grid's cell listed twice",
            "hp/heuristic-grid-coarse.csv",
            "3,0,1.5",
            "1,0,-0.5",
            &[
                "hp/heuristic-grid-coarse.csv:3",
                "`iy`",
                "not listed before",
            ],
        ),
        paths(
            "a grid's map with a NaN resolution",
            "hp/heuristic-map-coarse.csv",
            ",1.0,7,",
            ",NaN,7,",
            &["hp/heuristic-map-coarse.csv:2", "`resolution`", "NaN"],
        ),
        missing,
        accel,
        plan(
            "a boolean that is neither true nor false, refused in words",
            "p/summary.csv",
            "chebyshev,true,offline",
            "chebyshev,maybe,offline",
            &["p/summary.csv:2", "true or false"],
        ),
    ]
}

/// The folder of `base` (its first path's folder, the command's argument)
/// with `file` holding `text`.
fn folder(
    base: &[(&'static str, &'static str)],
    what: &'static str,
    file: &'static str,
    text: &str,
    names: &[&'static str],
) -> Bad {
    let dir: &'static str = base[0].0.split('/').next().unwrap();
    assert!(base.iter().any(|(p, _)| *p == file), "no {file} in {dir}");
    let mut bad = Bad::new(what, &["plot", dir], names);
    for &(path, base_text) in base {
        bad = bad.file(path, if path == file { text } else { base_text });
    }
    bad
}

/// `file` of `base` with each `(from, to)` replaced (once; `from` must
/// occur).
fn edited(base: &[(&'static str, &'static str)], file: &str, edits: &[(&str, &str)]) -> String {
    let (_, text) = base.iter().find(|(p, _)| *p == file).unwrap();
    let mut text = (*text).to_string();
    for (from, to) in edits {
        assert!(text.contains(from), "{file} has no {from:?}");
        text = text.replacen(from, to, 1);
    }
    text
}

/// A row on the plan folder: `file` with `from` replaced by `to`.
fn plan(
    what: &'static str,
    file: &'static str,
    from: &str,
    to: &str,
    names: &[&'static str],
) -> Bad {
    folder(
        &PLAN,
        what,
        file,
        &edited(&PLAN, file, &[(from, to)]),
        names,
    )
}

/// A row on the run folder: `file` with `from` replaced by `to`.
fn run(
    what: &'static str,
    file: &'static str,
    from: &str,
    to: &str,
    names: &[&'static str],
) -> Bad {
    folder(&RUN, what, file, &edited(&RUN, file, &[(from, to)]), names)
}

/// A row on the heuristics folder: `heuristics.csv` with `from` replaced
/// by `to`.
fn heuristics(what: &'static str, from: &str, to: &str, names: &[&'static str]) -> Bad {
    let file = "h/heuristics.csv";
    let text = edited(&HEURISTICS, file, &[(from, to)]);
    folder(&HEURISTICS, what, file, &text, names)
}

/// A heuristics.csv of 300 cases, each with a heuristic of its own.
fn too_many_bars() -> String {
    let mut text = HEURISTICS[0].1.lines().next().unwrap().to_string();
    text.push('\n');
    for k in 1..=300 {
        let _ = writeln!(
            text,
            "ds1,c{k},coarse,course,zero*{k},true,reached,3.0,3,20,3.0,true,true,"
        );
    }
    text
}

fn grid_is_a_folder(dir: &Path) {
    std::fs::remove_file(dir.join("p/grid.csv")).unwrap();
    std::fs::create_dir(dir.join("p/grid.csv")).unwrap();
}

fn no_path_csv(dir: &Path) {
    std::fs::remove_file(dir.join("p/path.csv")).unwrap();
}

fn grid_not_utf8(dir: &Path) {
    let mut bytes = std::fs::read(dir.join("p/grid.csv")).unwrap();
    bytes.extend_from_slice(b"40,4,2.05,-5.55,occ\xffpied\n");
    std::fs::write(dir.join("p/grid.csv"), bytes).unwrap();
}

#[cfg(unix)]
fn grid_is_a_device(dir: &Path) {
    std::fs::remove_file(dir.join("p/grid.csv")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", dir.join("p/grid.csv")).unwrap();
}

#[cfg(unix)]
fn links_loop_back(dir: &Path) {
    std::os::unix::fs::symlink("..", dir.join("p/up")).unwrap();
    std::os::unix::fs::symlink(".", dir.join("p/here")).unwrap();
}

#[cfg(unix)]
fn figures_only_behind_a_link(dir: &Path) {
    std::fs::create_dir(dir.join("q")).unwrap();
    // A relative link up and back down (the link text is not a path of ours).
    std::os::unix::fs::symlink(Path::new("..").join("p"), dir.join("q/p")).unwrap();
}

fn map_rows() -> Vec<Bad> {
    let map = "p/map.csv";
    vec![
        plan(
            "a NaN resolution",
            map,
            ",0.1,70,",
            ",NaN,70,",
            &["p/map.csv:2", "`resolution`", "NaN", "a cell side > 0 m"],
        ),
        plan(
            "a zero resolution",
            map,
            ",0.1,70,",
            ",0,70,",
            &["p/map.csv:2", "`resolution`", "is 0,", "> 0"],
        ),
        plan(
            "inverted bounds",
            map,
            "-2.0,-6.0,5.0,",
            "5.0,-6.0,-2.0,",
            &["p/map.csv:2", "`x_max`", "-2.0", "> x_min (5.0)"],
        ),
        plan(
            "an infinite bound",
            map,
            "ds1,-2.0,",
            "ds1,-inf,",
            &["p/map.csv:2", "`x_min`", "-inf", "a finite number"],
        ),
        plan(
            "a width of 4e9 cells",
            map,
            ",70,120,",
            ",4000000000,120,",
            &["p/map.csv:2", "`width`", "4000000000", "70 columns"],
        ),
        plan(
            "a height the bounds do not make",
            map,
            ",70,120,",
            ",70,121,",
            &["p/map.csv:2", "`height`", "121", "120 rows"],
        ),
        folder(
            &PLAN,
            "a grid past HARD_MAX_CELLS whose size matches its bounds",
            map,
            &edited(&PLAN, map, &[(",0.1,70,120,", ",0.0001,70000,120000,")]),
            &["p/map.csv:2", "70000 x 120000", "HARD_MAX_CELLS"],
        ),
        plan(
            "a speed cap of zero",
            map,
            ",0.5,2.0",
            ",0,2.0",
            &["p/map.csv:2", "`max_speed`", "is 0,", "<= 20 m/s"],
        ),
        plan(
            "a world name with a control character",
            map,
            "ds1,",
            "ds\u{7}1,",
            &["p/map.csv:2", "`world`", "control characters"],
        ),
        folder(
            &PLAN,
            "two map rows",
            map,
            &format!(
                "{}ds1,-2.0,-6.0,5.0,6.0,0.1,70,120,0.5,2.0,0.288,5.579,0.04\n",
                PLAN[0].1
            ),
            &["p/map.csv:3", "a second row"],
        ),
        folder(
            &PLAN,
            "a map.csv with its header only",
            map,
            &edited(
                &PLAN,
                map,
                &[(
                    "ds1,-2.0,-6.0,5.0,6.0,0.1,70,120,0.5,2.0,0.288,5.579,0.04\n",
                    "",
                )],
            ),
            &["p/map.csv:2", "no row under the header"],
        ),
        folder(
            &PLAN,
            "an empty map.csv",
            map,
            "",
            &["p/map.csv:1", "empty", "world,x_min"],
        ),
    ]
}

fn grid_rows() -> Vec<Bad> {
    let grid = "p/grid.csv";
    vec![
        plan(
            "an unknown cell state",
            grid,
            "inflated\n36",
            "wall\n36",
            &["p/grid.csv:2", "`state`", "wall", "inflated or occupied"],
        ),
        plan(
            "a free cell in grid.csv",
            grid,
            "inflated\n36",
            "free\n36",
            &["p/grid.csv:2", "`state`", "free", "inflated or occupied"],
        ),
        plan(
            "a cell above the map",
            grid,
            "35,1,",
            "35,500,",
            &["p/grid.csv:2", "`iy`", "500", "0 to 119"],
        ),
        plan(
            "a negative cell column",
            grid,
            "36,1,",
            "-36,1,",
            &["p/grid.csv:3", "`ix`", "-36", "0 to 69"],
        ),
        plan(
            "a cell listed twice",
            grid,
            "36,1,1.65,",
            "35,1,1.55,",
            &["p/grid.csv:3", "`iy`", "[35, 1]"],
        ),
        plan(
            "a bad row after blank lines, named at its own line",
            grid,
            "occupied\n",
            "occupied\n\n\n40,4,2.05,-5.55,wall\n",
            &["p/grid.csv:7", "wall"],
        ),
        plan(
            "a quoted field over two lines",
            grid,
            "36,1,1.65,-5.85,inflated",
            "36,1,1.65,-5.85,\"infl\nated\"",
            &["p/grid.csv:3", "infl\\nated"],
        ),
        folder(
            &PLAN,
            "CRLF line ends, a bad row named at its line",
            grid,
            &edited(&PLAN, grid, &[("occupied", "occ")]).replace('\n', "\r\n"),
            &["p/grid.csv:4", "`state`", "occ"],
        ),
    ]
}

fn path_rows() -> Vec<Bad> {
    let path = "p/path.csv";
    let expanded = "p/expanded.csv";
    vec![
        plan(
            "a NaN path point",
            path,
            "2.35,-3.45",
            "NaN,-3.45",
            &["p/path.csv:3", "`x`", "NaN", "on the map's grid"],
        ),
        plan(
            "a path point off the map",
            path,
            "2.25,-3.35",
            "2.25,40",
            &["p/path.csv:4", "`y`", "40", "-6 to 6 m"],
        ),
        plan(
            "a path row cut short",
            path,
            ",free,1.0,1.0,0.282842712",
            "",
            &["p/path.csv:3", "5 fields", "expected 9"],
        ),
        plan(
            "path steps out of order",
            path,
            "2,42,26",
            "1,42,26",
            &[
                "p/path.csv:4",
                "`step`",
                "is 1,",
                "above the previous row's (1)",
            ],
        ),
        plan(
            "an unknown state on the path",
            path,
            "free,1.0,2.0",
            "lava,1.0,2.0",
            &[
                "p/path.csv:4",
                "`state`",
                "lava",
                "free, inflated or occupied",
            ],
        ),
        plan(
            "a negative step cost",
            path,
            "free,1.0,1.0",
            "free,-1.0,1.0",
            &["p/path.csv:3", "`step_cost`", "-1.0", ">= 0"],
        ),
        plan(
            "expanded.csv without its g column",
            expanded,
            "order,ix,iy,x,y,g",
            "order,ix,iy,x,y",
            &["p/expanded.csv:1", "no column `g`"],
        ),
        plan(
            "expanded.csv with a column of its own",
            expanded,
            "order,ix,iy,x,y,g",
            "order,ix,iy,x,y,g,h",
            &["p/expanded.csv:1", "column 7 is `h`"],
        ),
        plan(
            "expanded.csv with a column twice",
            expanded,
            "order,ix,iy,x,y,g",
            "order,ix,iy,x,x,g",
            &["p/expanded.csv:1", "column 5 repeats column 4 (`x`)"],
        ),
        folder(
            &PLAN,
            "an empty expanded.csv",
            expanded,
            "",
            &["p/expanded.csv:1", "empty"],
        ),
        plan(
            "an infinite g",
            expanded,
            "-3.35,2.0",
            "-3.35,inf",
            &["p/expanded.csv:4", "`g`", "inf"],
        ),
    ]
}

fn summary_rows() -> Vec<Bad> {
    let summary = "p/summary.csv";
    vec![
        plan(
            "an unknown heuristic",
            summary,
            "course,chebyshev,",
            "course,cheb,",
            &["p/summary.csv:2", "`heuristic`", "cheb", "NAME/DIVISOR"],
        ),
        plan(
            "an unknown planner",
            summary,
            ",offline,",
            ",teleport,",
            &["p/summary.csv:2", "`planner`", "teleport", "dstar-lite"],
        ),
        plan(
            "another world than map.csv's",
            summary,
            "ds1,fine-A",
            "ds2,fine-A",
            &[
                "p/summary.csv:2",
                "`world`",
                "ds2",
                "the world of map.csv, ds1",
            ],
        ),
        plan(
            "another resolution than map.csv's",
            summary,
            "fine,0.1,",
            "fine,0.2,",
            &["p/summary.csv:2", "`resolution`", "0.2", "map.csv, 0.1"],
        ),
        plan(
            "a start cell outside the map",
            summary,
            ",44,24,29,44,",
            ",700,24,29,44,",
            &["p/summary.csv:2", "`start_ix`", "700", "0 to 69"],
        ),
        plan(
            "a boolean that is not one",
            summary,
            "chebyshev,true,",
            "chebyshev,yes,",
            &["p/summary.csv:2", "`admissible`", "yes", "true or false"],
        ),
        plan(
            "a negative count",
            summary,
            ",0,93,93,224,",
            ",0,-93,93,224,",
            &["p/summary.csv:2", "`expanded`", "-93", "a whole number"],
        ),
        plan(
            "A*'s cells looked at other than its cells expanded",
            summary,
            ",0,93,93,224,",
            ",0,93,94,224,",
            &[
                "p/summary.csv:2",
                "`scanned`",
                "94",
                "93, the row's `expanded`",
            ],
        ),
    ]
}

fn trajectory_rows() -> Vec<Bad> {
    let trajectory = "r/trajectory.csv";
    vec![
        run(
            "a NaN position",
            trajectory,
            "0.1,0.500001729,",
            "0.1,NaN,",
            &["r/trajectory.csv:3", "`x`", "NaN", "near the map"],
        ),
        run(
            "time running back",
            trajectory,
            "0.2,0.500023782,",
            "0.05,0.500023782,",
            &[
                "r/trajectory.csv:4",
                "`t`",
                "0.05",
                "at least the previous row's (0.1)",
            ],
        ),
        run(
            "a heading past pi",
            trajectory,
            "-1.588213325,",
            "7,",
            &["r/trajectory.csv:3", "`theta`", "is 7,", "heading"],
        ),
        run(
            "a command above the speed cap",
            trajectory,
            "0.0,-1.1158,",
            "9.0,-1.1158,",
            &["r/trajectory.csv:3", "`v_cmd`", "9.0", "max_speed"],
        ),
        run(
            "a cell column without its row",
            trajectory,
            "-0.5,2,4,0.999779463",
            "-0.5,2,,0.999779463",
            &["r/trajectory.csv:3", "`iy`", "empty", "both or neither"],
        ),
        run(
            "a target waypoint beyond waypoints.csv",
            trajectory,
            "-1.6737,1,",
            "-1.6737,9,",
            &["r/trajectory.csv:4", "`waypoint`", "9", "0 to 3"],
        ),
        run(
            "contact neither true nor false",
            trajectory,
            "false,0.667261503",
            "maybe,0.667261503",
            &["r/trajectory.csv:3", "`contact`", "maybe", "true or false"],
        ),
        run(
            "a distance of 1e300 m",
            trajectory,
            "0.999779463,",
            "1e300,",
            &["r/trajectory.csv:3", "`distance_error`", "1e300"],
        ),
    ]
}

fn run_summary_rows() -> Vec<Bad> {
    let summary = "r/summary.csv";
    vec![
        run(
            "an A* run's cells looked at other than its effort",
            summary,
            ",1,4,4,0,161,",
            ",1,4,40,0,161,",
            &["r/summary.csv:2", "`scanned`", "40", "4, the row's `effort`"],
        ),
        run(
            "an unknown mode",
            summary,
            "plan-then-drive",
            "plan-and-pray",
            &["r/summary.csv:2", "`mode`", "plan-and-pray", "plan-while-drive"],
        ),
        run(
            "a negative noise sigma",
            summary,
            "\"0.002,0.005,0,0\"",
            "\"0.002,-1,0,0\"",
            &["r/summary.csv:2", "`noise`", "0.002,-1,0,0", ">= 0"],
        ),
        run(
            "an unknown body model",
            summary,
            ",161,both,",
            ",161,bothh,",
            &["r/summary.csv:2", "`model`", "bothh", "physics, kinematic or both"],
        ),
        run(
            "a stuck drive without its cause",
            summary,
            ",1,stuck,contact,",
            ",1,stuck,,",
            &["r/summary.csv:2", "`stuck_cause`", "exactly when the outcome is stuck"],
        ),
        run(
            "an unknown stuck cause",
            summary,
            ",1,stuck,contact,",
            ",1,stuck,wedged,",
            &["r/summary.csv:2", "`stuck_cause`", "wedged", "contact"],
        ),
        run(
            "a collision that ends before it starts",
            "r/collisions.csv",
            "5.9,5.98,",
            "5.9,5.0,",
            &["r/collisions.csv:2", "`end`", "5.0", ">= start (5.9 s)"],
        ),
        run(
            "waypoints.csv with its header only",
            "r/waypoints.csv",
            "0,0.5,-1.5\n1,0.5,-0.5\n2,-0.5,0.5\n3,0.5,1.5\n",
            "",
            &["r/waypoints.csv:2", "no row under the header"],
        ),
        run(
            "waypoints out of order",
            "r/waypoints.csv",
            "2,-0.5,",
            "1,-0.5,",
            &["r/waypoints.csv:4", "`waypoint`", "above the previous row's (1)"],
        ),
        RUN.iter().fold(
            Bad::new(
                "an obstacle box with its corners swapped",
                &["plot", "r"],
                &["r/obstacles.csv:3", "`x_max`", "0.5", ">= x_min (1.5)"],
            )
            .file(
                "r/obstacles.csv",
                "t,obstacle,id,x_min,y_min,x_max,y_max\n0.0,1,#1,0.5,1.0,1.5,2.0\n1.0,1,#1,1.5,1.0,0.5,2.0\n",
            ),
            |b, &(path, text)| b.file(path, text),
        ),
    ]
}

fn heuristic_rows() -> Vec<Bad> {
    vec![
        heuristics(
            "a heuristic listed twice for a case",
            "course,octile,false",
            "course,zero,true",
            &[
                "h/heuristics.csv:4",
                "`heuristic`",
                "zero",
                "not listed before",
            ],
        ),
        heuristics(
            "a second cost model",
            "course,chebyshev",
            "octile,chebyshev",
            &["h/heuristics.csv:3", "`cost_model`", "octile", "course"],
        ),
        heuristics(
            "an outcome a heuristic row cannot have",
            "chebyshev,true,reached",
            "chebyshev,true,stuck",
            &[
                "h/heuristics.csv:3",
                "`outcome`",
                "stuck",
                "reached or no-path",
            ],
        ),
        heuristics(
            "a NaN cost",
            "zero,true,reached,3.0",
            "zero,true,reached,NaN",
            &["h/heuristics.csv:2", "`cost`", "NaN"],
        ),
        folder(
            &HEURISTICS,
            "more bars than a figure draws",
            "h/heuristics.csv",
            &too_many_bars(),
            &[
                "h/heuristics.csv:258",
                "257 cases x 257 heuristics",
                "65536",
            ],
        ),
    ]
}

/// Rows that are each well formed but contradict another row or file.
fn contradiction_rows() -> Vec<Bad> {
    let (summary, path) = ("p/summary.csv", "p/path.csv");
    vec![
        plan(
            "a grid cell whose x is another column's centre",
            "p/grid.csv",
            "36,1,1.65,",
            "36,1,1.75,",
            &["p/grid.csv:3", "`x`", "1.75", "1.65 m, the centre"],
        ),
        plan(
            "a path cell whose y is another row's centre",
            path,
            "1,43,25,2.35,-3.45,",
            "1,43,25,2.35,-3.35,",
            &["p/path.csv:3", "`y`", "-3.35", "-3.45 m, the centre"],
        ),
        plan(
            "an expanded cell whose iy disagrees with its y",
            "p/expanded.csv",
            "1,43,25,2.35,-3.45,1.0",
            "1,43,26,2.35,-3.45,1.0",
            &["p/expanded.csv:3", "`y`", "-3.45", "-3.35 m, the centre"],
        ),
        plan(
            "a start point outside the start cell",
            summary,
            ",2.45,-3.55,0.95,",
            ",2.95,-3.55,0.95,",
            &["p/summary.csv:2", "`start_x`", "2.95", "2.4 to 2.5 m"],
        ),
        folder(
            &PLAN,
            "a path that does not begin at the summary's start",
            summary,
            &edited(
                &PLAN,
                summary,
                &[
                    (",2.45,-3.55,0.95,", ",2.55,-3.55,0.95,"),
                    (",44,24,29,44,", ",45,24,29,44,"),
                ],
            ),
            &[
                "p/path.csv:2",
                "`ix`",
                "start cell of summary.csv, [45, 24]",
            ],
        ),
        plan(
            "a reached plan whose path does not end at the goal",
            path,
            "23,29,44,0.95,-1.55,free,1.0,23.0,6.5\n",
            "",
            &[
                "p/path.csv:4",
                "last cell of the path is [42, 26]",
                "[29, 44]",
            ],
        ),
        plan(
            "a summary whose steps are not the path's",
            summary,
            ",23.0,23,2.797056275,",
            ",23.0,24,2.797056275,",
            &["p/path.csv:5", "last step is 23", "steps (24)"],
        ),
        plan(
            "a summary whose cost is not the path's",
            summary,
            ",23.0,23,2.797056275,",
            ",22.0,23,2.797056275,",
            &["p/path.csv:5", "cost is 23", "cost (22)"],
        ),
        folder(
            &PLAN,
            "a reached plan without a path",
            path,
            "step,ix,iy,x,y,state,step_cost,cost,t\n",
            &["p/path.csv:2", "no row under the header", "reached"],
        ),
    ]
}

/// Rows whose flags, names or numbers are not what gridnav writes.
fn flag_and_name_rows() -> Vec<Bad> {
    let (summary, path) = ("p/summary.csv", "p/path.csv");
    vec![
        plan(
            "admissible false for a heuristic that never over-estimates",
            summary,
            "chebyshev,true,",
            "chebyshev,false,",
            &[
                "p/summary.csv:2",
                "`admissible`",
                "chebyshev never over-estimates",
            ],
        ),
        heuristics(
            "optimal false for the optimal cost",
            "zero,true,reached,3.0,3,20,3.0,true,",
            "zero,true,reached,3.0,3,20,3.0,false,",
            &[
                "h/heuristics.csv:2",
                "`optimal`",
                "false",
                "true: cost and optimal_cost",
            ],
        ),
        heuristics(
            "a path cheaper than the optimal one",
            "zero,true,reached,3.0,3,20,3.0,",
            "zero,true,reached,2.0,3,20,3.0,",
            &[
                "h/heuristics.csv:2",
                "`cost`",
                "2.0",
                "at least optimal_cost (3)",
            ],
        ),
        heuristics(
            "a reached row without a cost",
            "zero,true,reached,3.0,3,",
            "zero,true,reached,,3,",
            &[
                "h/heuristics.csv:2",
                "`cost`",
                "empty",
                "exactly when the outcome is reached",
            ],
        ),
        heuristics(
            "admissible true for a heuristic that over-estimates",
            "course,octile,false",
            "course,octile,true",
            &[
                "h/heuristics.csv:4",
                "`admissible`",
                "octile over-estimates",
            ],
        ),
        plan(
            "a case name that climbs out of the folder",
            summary,
            ",fine-A,fine,",
            // Two folders up (spelled in parts: no tracked file holds the
            // parent-folder prefix).
            concat!(",..", "/..", "/etc,fine,"),
            &[
                "p/summary.csv:2",
                "`case`",
                concat!("..", "/..", "/etc"),
                "starting with a letter or digit",
            ],
        ),
        run(
            "a hidden grid name",
            "r/summary.csv",
            ",coarse-A,coarse,",
            ",coarse-A,.coarse,",
            &["r/summary.csv:2", "`grid`", ".coarse", "1 to 64 letters"],
        ),
        heuristics(
            "a case name with a slash in heuristics.csv",
            "ds1,coarse-A,coarse,course,zero",
            "ds1,coarse/A,coarse,course,zero",
            &["h/heuristics.csv:2", "`case`", "coarse/A"],
        ),
        plan(
            "a time with a plus sign",
            path,
            "1.0,1.0,0.282842712",
            "1.0,1.0,+0.282842712",
            &["p/path.csv:3", "`t`", "+0.282842712", ">= 0"],
        ),
        plan(
            "a step with a plus sign",
            path,
            "1,43,25,",
            "+1,43,25,",
            &["p/path.csv:3", "`step`", "+1", "a whole number"],
        ),
    ]
}

/// An obstacles.csv listing 101 obstacles at time 0.
fn many_obstacles() -> String {
    let mut text = String::from("t,obstacle,id,x_min,y_min,x_max,y_max\n");
    for k in 0..=100 {
        let _ = writeln!(text, "0.0,{k},#{k},0.5,1.0,1.5,2.0");
    }
    text
}

/// An obstacles.csv of 200 001 rows, one obstacle every 10 us.
fn many_obstacle_rows() -> String {
    let mut text = String::from("t,obstacle,id,x_min,y_min,x_max,y_max\n");
    for k in 0..=200_000 {
        let _ = writeln!(text, "{},1,#1,0.5,1.0,1.5,2.0", f64::from(k) * 1e-5);
    }
    text
}

/// Run rows with values no run makes, or that contradict the summary.
fn impossible_run_rows() -> Vec<Bad> {
    let (trajectory, collisions) = ("r/trajectory.csv", "r/collisions.csv");
    vec![
        run(
            "a speed of 1e300 m/s",
            trajectory,
            "-0.003117797,",
            "1e300,",
            &[
                "r/trajectory.csv:3",
                "`v`",
                "1e300",
                "at most 5.05 m/s",
                "max_speed",
            ],
        ),
        run(
            "a reference speed past ten times the cap",
            trajectory,
            "0.0,0.5579,0.003556506",
            "90.0,0.5579,0.003556506",
            &["r/trajectory.csv:3", "`ref_v`", "90.0", "5.05 m/s"],
        ),
        run(
            "a clearance below the summary's least",
            trajectory,
            "false,0.667261503",
            "false,-0.5",
            &[
                "r/trajectory.csv:3",
                "`clearance`",
                "-0.5",
                "min_clearance, -0.00002071 m",
            ],
        ),
        run(
            "a least clearance deeper than any robot",
            "r/summary.csv",
            ",-0.00002071,",
            ",-9,",
            &["r/summary.csv:2", "`min_clearance`", "-9", "-3.5 m"],
        ),
        run(
            "a robot cell that does not hold its centre",
            trajectory,
            "-0.5,2,4,0.999779463",
            "-0.5,3,4,0.999779463",
            &["r/trajectory.csv:3", "`x`", "0.500001729", "1 to 2 m"],
        ),
        run(
            "a collision ending after the run",
            collisions,
            "6.28,16.0,",
            "6.28,17.0,",
            &["r/collisions.csv:3", "`end`", "17.0", "duration, 16 s"],
        ),
        run(
            "a collision starting after the run",
            collisions,
            "5.9,5.98,",
            "25.9,25.98,",
            &["r/collisions.csv:2", "`start`", "25.9", "duration, 16 s"],
        ),
    ]
}

/// The run folder with an `obstacles.csv` of `text`.
fn obstacles(what: &'static str, text: &str, names: &[&'static str]) -> Bad {
    RUN.iter().fold(
        Bad::new(what, &["plot", "r"], names).file("r/obstacles.csv", text),
        |b, &(path, text)| b.file(path, text),
    )
}

/// `obstacles.csv` files no run writes.
fn obstacle_rows() -> Vec<Bad> {
    vec![
        obstacles(
            "an obstacle listed twice at one time",
            "t,obstacle,id,x_min,y_min,x_max,y_max\n0.0,1,#1,0.5,1.0,1.5,2.0\n0.0,1,#1,0.5,1.0,1.5,2.0\n",
            &[
                "r/obstacles.csv:3",
                "`obstacle`",
                "above the one listed before",
            ],
        ),
        obstacles(
            "101 changing obstacles",
            &many_obstacles(),
            &[
                "r/obstacles.csv:102",
                "`obstacle`",
                "100",
                "at most 100 obstacles change",
            ],
        ),
        obstacles(
            "more obstacle rows than a run makes",
            &many_obstacle_rows(),
            &[
                "r/obstacles.csv:200002",
                "row 200001",
                "at most 200000 rows",
            ],
        ),
        obstacles(
            "an obstacle row after the run",
            "t,obstacle,id,x_min,y_min,x_max,y_max\n0.0,1,#1,0.5,1.0,1.5,2.0\n20.0,1,#1,0.5,1.0,1.5,2.0\n",
            &["r/obstacles.csv:3", "`t`", "20.0", "duration, 16 s"],
        ),
    ]
}

/// The plan folder as written, `args` run on it, `prepare` run first.
fn plan_folder(
    what: &'static str,
    args: &[&'static str],
    prepare: fn(&Path),
    names: &[&'static str],
) -> Bad {
    let mut b = Bad::new(what, args, names).prepare(prepare);
    for (path, text) in PLAN {
        b = b.file(path, text);
    }
    b
}

fn file_rows() -> Vec<Bad> {
    let p = &["plot", "p"];
    #[cfg_attr(not(unix), expect(unused_mut, reason = "no links to make"))]
    let mut rows = vec![
        plan_folder(
            "grid.csv is a folder",
            p,
            grid_is_a_folder,
            &["p/grid.csv", "not a regular file"],
        ),
        plan_folder(
            "path.csv missing",
            p,
            no_path_csv,
            &["p/path.csv", "does not exist"],
        ),
        plan_folder(
            "a field that is not UTF-8",
            p,
            grid_not_utf8,
            &["p/grid.csv:5", "invalid UTF-8"],
        ),
    ];
    #[cfg(unix)]
    rows.extend([
        plan_folder(
            "grid.csv a link to /dev/zero",
            p,
            grid_is_a_device,
            &["p/grid.csv", "not a regular file"],
        ),
        folder(
            &PLAN,
            "links that loop back, and a bad map: the walk ends, the map is refused",
            "p/map.csv",
            &edited(&PLAN, "p/map.csv", &[(",0.1,70,", ",-0.1,70,")]),
            &["p/map.csv:2", "`resolution`", "-0.1"],
        )
        .prepare(links_loop_back),
        plan_folder(
            "figure data only behind a symbolic link, which is not followed",
            &["plot", "q"],
            figures_only_behind_a_link,
            &["folder is q", "a folder with figure data"],
        ),
    ]);
    rows
}

pub fn rows() -> Vec<Bad> {
    let mut rows = map_rows();
    rows.extend(grid_rows());
    rows.extend(path_rows());
    rows.extend(summary_rows());
    rows.extend(trajectory_rows());
    rows.extend(run_summary_rows());
    rows.extend(heuristic_rows());
    rows.extend(heuristic_path_rows());
    rows.extend(file_rows());
    rows.extend(contradiction_rows());
    rows.extend(flag_and_name_rows());
    rows.extend(impossible_run_rows());
    rows.extend(obstacle_rows());
    rows
}

/// The base folders, unedited, redraw: each row fails for its edit alone.
#[test]
fn plot_redraws_the_catalogues_base_folders() {
    let dir = crate::support::scratch("catalogue-plot-base");
    for (path, text) in PLAN.iter().chain(&RUN).chain(&HEURISTICS) {
        let p = dir.join(path);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    for sub in ["p", "r", "h"] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_gridnav"))
            .args(["plot", sub])
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "plot {sub}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
