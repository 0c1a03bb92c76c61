//! The `gridnav` binary end to end: the README's main job, each subcommand's
//! output files and schema, exit statuses, bad input, determinism.

use std::path::Path;
use std::process::{Command, Output};

use crate::support::{data, root, scratch};

fn gridnav(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gridnav"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn header(path: &Path) -> String {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_string()
}

fn rows(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    crate::support::csv_rows(path)
}

#[test]
fn cli_main_job_with_no_arguments_plans_every_ds1_case() {
    let dir = scratch("main-job");
    let o = gridnav(&[], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for case in [
        "coarse-A", "coarse-B", "coarse-C", "fine-A", "fine-B", "fine-C",
    ] {
        assert!(text.contains(case), "{case} missing from\n{text}");
    }
    let summary = rows(&dir.join("out/summary.csv"));
    // Six cases offline, six online, then the three coarse cases on the fine grid.
    assert_eq!(summary.len(), 15);
    assert!(
        summary
            .iter()
            .all(|r| r["outcome"] == "reached" && r["world"] == "ds1")
    );
    let online = summary.iter().filter(|r| r["planner"] == "online").count();
    assert_eq!(online, 6);
    let on_fine: Vec<_> = summary
        .iter()
        .filter(|r| r["case"].starts_with("coarse") && r["grid"] == "fine")
        .collect();
    assert_eq!(on_fine.len(), 3);
    for r in &summary {
        let mut label = if r["case"].starts_with("coarse") && r["grid"] == "fine" {
            format!("{}@fine", r["case"])
        } else {
            r["case"].clone()
        };
        if r["planner"] != "offline" {
            label = format!("{label}+{}", r["planner"]);
        }
        let path = rows(&dir.join("out/plans").join(&label).join("path.csv"));
        assert_eq!(
            path.len().to_string(),
            (r["steps"].parse::<usize>().unwrap() + 1).to_string()
        );
        let last: f64 = path.last().unwrap()["cost"].parse().unwrap();
        let total: f64 = r["cost"].parse().unwrap();
        assert!((last - total).abs() < 1e-9, "{label}: {last} vs {total}");
        let expanded = rows(&dir.join("out/plans").join(&label).join("expanded.csv"));
        assert_eq!(expanded.len().to_string(), r["expanded"]);
    }
    assert_eq!(rows(&dir.join("out/grids/coarse.csv")).len(), 15);
    assert_eq!(rows(&dir.join("out/grids/fine.csv")).len(), 735);
    assert_eq!(rows(&dir.join("out/heuristics.csv")).len(), 6 * 8);
    // Every drive in the one physical world: success beside outcome.
    for r in rows(&dir.join("out/runs.csv")) {
        assert_eq!(r["truth"], "cells:0.1", "{r:?}");
        let touched = r["collisions"] != "0";
        assert_eq!(
            r["success"] == "true",
            r["outcome"] == "reached" && !touched
        );
    }
    // Question 12: each case with the truth's noise on, then off, then
    // steered by odometry (the noise on).
    let m = rows(&dir.join("out/mismatch.csv"));
    assert_eq!(m.len(), 18);
    let (truth, odometry): (Vec<_>, Vec<_>) = m.iter().partition(|r| r["localization"] == "truth");
    assert_eq!(odometry.len(), 6);
    assert!(
        odometry.iter().all(|r| r["localization"] == "odometry"
            && r["localization_error_final"].parse::<f64>().unwrap() > 0.0),
        "{odometry:?}"
    );
    let final_gap = |none: bool| -> Vec<f64> {
        truth
            .iter()
            .filter(|r| (r["physics_noise"] == "0,0,0,0,0") == none)
            .map(|r| r["mismatch_final"].parse().unwrap())
            .collect()
    };
    let (on, off) = (final_gap(false), final_gap(true));
    assert_eq!((on.len(), off.len()), (6, 6));
    // Without its noise the body ends where the unicycle given its commands
    // does, within the distance its lag covers (and the turns it lags in).
    assert!(off.iter().all(|&d| d < 0.1), "{off:?}");
    assert!(
        on.iter().sum::<f64>() > 3.0 * off.iter().sum::<f64>(),
        "{on:?} {off:?}"
    );
    let html = std::fs::read_to_string(dir.join("out/index.html")).unwrap();
    assert!(html.contains("Model mismatch, with the truth's noise on and off"));
    // What resolution buys: every case at five resolutions, three
    // planners (each in its mode), twenty seeds, the inflation held.
    let sweep = rows(&dir.join("out/sweep/runs.csv"));
    assert_eq!(sweep.len(), 6 * 5 * 3 * 20);
    assert!(sweep.iter().all(|r| r["inflation"] == "0.3"));
    let resolutions: std::collections::BTreeSet<&str> =
        sweep.iter().map(|r| r["resolution"].as_str()).collect();
    assert_eq!(resolutions.len(), 5, "{resolutions:?}");
    assert_eq!(rows(&dir.join("out/sweep/aggregate.csv")).len(), 6 * 5 * 3);
    assert!(html.contains("What resolution buys"));
}

#[test]
fn cli_plan_writes_the_documented_schema() {
    let dir = scratch("plan");
    let o = gridnav(&["plan", "--case", "fine-A", "--out", "res"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("outcome reached"));
    assert_eq!(
        header(&dir.join("res/summary.csv")),
        "world,case,grid,resolution,inflation,inflation_shape,cost_model,heuristic,admissible,planner,outcome,start_x,start_y,goal_x,goal_y,start_ix,start_iy,goal_ix,goal_iy,cost,steps,length_m,blocked_cells,expanded,scanned,pushes,plan_ms,replans,path_switches,sensor_range_m"
    );
    assert_eq!(
        header(&dir.join("res/path.csv")),
        "step,ix,iy,x,y,state,step_cost,cost,t"
    );
    assert_eq!(header(&dir.join("res/expanded.csv")), "order,ix,iy,x,y,g");
    let s = &rows(&dir.join("res/summary.csv"))[0];
    assert_eq!(
        (
            s["case"].as_str(),
            s["grid"].as_str(),
            s["resolution"].as_str()
        ),
        ("fine-A", "fine", "0.1")
    );
    assert_eq!(
        (s["start_x"].as_str(), s["start_y"].as_str()),
        ("2.45", "-3.55")
    );
    assert_eq!(
        (s["start_ix"].as_str(), s["start_iy"].as_str()),
        ("44", "24")
    );
    assert_eq!(s["blocked_cells"], "0");
    let path = rows(&dir.join("res/path.csv"));
    assert_eq!(
        (path[0]["x"].as_str(), path[0]["y"].as_str()),
        ("2.45", "-3.55")
    );
    assert_eq!(
        (
            path.last().unwrap()["x"].as_str(),
            path.last().unwrap()["y"].as_str()
        ),
        ("0.95", "-1.55")
    );
}

#[test]
fn cli_plan_free_points_and_resolution() {
    let dir = scratch("plan-free");
    let o = gridnav(
        &[
            "plan",
            "--start=-1.5,-5.5",
            "--goal",
            "4.5,5.5",
            "--resolution",
            "0.25",
            "--inflation",
            "0.25",
            "--inflation-shape",
            "disk",
            "--cost-model",
            "octile",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("grid custom (0.25 m, 28x48 cells, inflation 0.25 m disk)"),
        "{text}"
    );
    assert!(text.contains("outcome reached"), "{text}");
}

#[test]
fn cli_plan_inadmissible_heuristic_warns() {
    let dir = scratch("plan-warn");
    let o = gridnav(
        &["plan", "--case", "coarse-A", "--heuristic", "manhattan"],
        &dir,
    );
    assert!(o.status.success());
    assert!(
        stderr(&o)
            .contains("warning: heuristic manhattan is not admissible under the course cost model"),
        "{}",
        stderr(&o)
    );
    assert!(stdout(&o).contains("NOT admissible"));
}

#[test]
fn cli_quiet_prints_no_table_but_keeps_warnings_errors_and_files() {
    let dir = scratch("quiet");
    let args = [
        "plan",
        "--case",
        "coarse-A",
        "--heuristic",
        "manhattan",
        "--no-timing",
    ];
    let mut loud: Vec<&str> = args.to_vec();
    loud.extend(["--out", "loud"]);
    let mut quiet: Vec<&str> = args.to_vec();
    quiet.extend(["--out", "quiet", "--quiet"]);
    let (l, q) = (gridnav(&loud, &dir), gridnav(&quiet, &dir));
    assert!(l.status.success() && q.status.success());
    assert!(!stdout(&l).is_empty());
    assert_eq!(stdout(&q), "");
    assert_eq!(stderr(&q), stderr(&l), "the warning stays");
    for f in ["summary.csv", "path.csv", "expanded.csv"] {
        assert_eq!(
            std::fs::read(dir.join("loud").join(f)).unwrap(),
            std::fs::read(dir.join("quiet").join(f)).unwrap(),
            "{f}"
        );
    }
    let o = gridnav(&["-q", "plan", "--case", "nope"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown case `nope`"));
}

#[test]
fn cli_heuristics_table_and_csv() {
    let dir = scratch("heuristics");
    let o = gridnav(
        &[
            "heuristics",
            "--cases",
            "fine-A,fine-B",
            "--heuristics",
            "zero,chebyshev,euclidean",
            "--out",
            "h",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let r = rows(&dir.join("h/heuristics.csv"));
    assert_eq!(r.len(), 6);
    let euclid: Vec<_> = r.iter().filter(|r| r["heuristic"] == "euclidean").collect();
    assert!(euclid.iter().all(|r| r["admissible"] == "false"));
    let cheb: Vec<_> = r.iter().filter(|r| r["heuristic"] == "chebyshev").collect();
    assert!(
        cheb.iter()
            .all(|r| r["admissible"] == "true" && r["optimal"] == "true")
    );
}

#[test]
fn cli_scen_checks_optimal_lengths_and_prints_the_closing_line() {
    let dir = scratch("scen");
    let m = data().join("movingai");
    let map = m.join("maps/dao/arena.map");
    let scen = m.join("scenarios/dao/arena.map.scen");
    let o = gridnav(
        &[
            "scen",
            map.to_str().unwrap(),
            scen.to_str().unwrap(),
            "--out",
            "s",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let last = stdout(&o).lines().last().unwrap().to_string();
    assert!(
        last.starts_with("queries=160 mismatched=0 expanded="),
        "{last}"
    );
    assert!(last.contains(" seconds="), "{last}");
    assert_eq!(rows(&dir.join("s/scen.csv")).len(), 160);
}

#[test]
fn cli_scen_mismatch_exits_one() {
    let dir = scratch("scen-mismatch");
    let m = data().join("movingai");
    let text = std::fs::read_to_string(m.join("scenarios/dao/arena.map.scen")).unwrap();
    // Lengthen the third query's optimal length by one.
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut f: Vec<String> = lines[3].split('\t').map(String::from).collect();
    f[8] = format!("{}", f[8].parse::<f64>().unwrap() + 1.0);
    lines[3] = f.join("\t");
    std::fs::write(dir.join("bad.scen"), lines.join("\n")).unwrap();
    let map = m.join("maps/dao/arena.map");
    let o = gridnav(&["scen", map.to_str().unwrap(), "bad.scen"], &dir);
    assert_eq!(o.status.code(), Some(1));
    assert!(stdout(&o).contains("mismatched=1"), "{}", stdout(&o));
    assert!(stderr(&o).contains("bad.scen:4:"), "{}", stderr(&o));
}

#[test]
fn cli_grid_prints_the_coarse_map() {
    let dir = scratch("grid");
    let o = gridnav(&["grid", "--grid", "coarse", "--out", "g"], &dir);
    assert!(o.status.success());
    let text = stdout(&o);
    assert!(
        text.contains("7 x 12 = 84 cells; 15 occupied, 0 inflated"),
        "{text}"
    );
    assert_eq!(text.matches('#').count(), 15);
    assert_eq!(rows(&dir.join("g/grid.csv")).len(), 15);
}

/// Runs gridnav with bad input; checks exit 2, the message, and no output.
fn assert_bad_input(args: &[&str], files: &[(&str, &str)], message: &str) {
    let dir = scratch(&format!(
        "bad-{}",
        args.join("_").replace(['/', '.', ' '], "")
    ));
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["--out", "res"]);
    let o = gridnav(&all, &dir);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    assert!(
        stderr(&o).contains(message),
        "{args:?}: wanted {message:?} in {}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    assert!(!dir.join("res").exists(), "{args:?} left output behind");
}

#[test]
fn cli_bad_input_exits_two_with_a_clear_error_and_no_output() {
    assert_bad_input(
        &["plan", "--case", "nope"],
        &[],
        "unknown case `nope`; known: coarse-A",
    );
    assert_bad_input(
        &["plan", "--case", "fine-A", "--grid", "medium"],
        &[],
        "unknown grid `medium`; known: coarse, fine",
    );
    assert_bad_input(
        &["plan", "--case", "fine-A", "--resolution", "0"],
        &[],
        "resolution is 0, expected a cell size > 0 m",
    );
    assert_bad_input(
        &["plan", "--case", "fine-A", "--resolution", "-0.1"],
        &[],
        "resolution is -0.1, expected a cell size > 0 m",
    );
    assert_bad_input(
        &["plan", "--case", "fine-A", "--resolution", "0.0001"],
        &[],
        "more than the cap",
    );
    assert_bad_input(
        &[
            "plan", "--start", "0,0", "--goal", "9,9", "--grid", "coarse",
        ],
        &[],
        "goal is (9, 9), expected a point inside the world bounds",
    );
    assert_bad_input(
        &["plan", "--start", "nan,0", "--goal", "1,1"],
        &[],
        "is not a point",
    );
    assert_bad_input(
        &["plan", "--case", "fine-A", "--heuristic", "cosine"],
        &[],
        "heuristic is cosine",
    );
    assert_bad_input(
        &["plan", "--case", "fine-A", "--cost-model", "taxi"],
        &[],
        "cost model is taxi",
    );
    // A landmark cell is legal under course (it costs 1000) but not octile.
    assert_bad_input(
        &[
            "plan",
            "--start",
            "1.85,-5.55",
            "--goal",
            "0.5,0.5",
            "--grid",
            "fine",
            "--cost-model",
            "octile",
        ],
        &[],
        "start is (1.85, -5.55), expected a point on a free cell under the octile cost model",
    );
    assert_bad_input(
        &["--world", "w.toml", "plan", "--case", "c"],
        &[("w.toml", "name = \"w\"\n[bounds]\nx_min = 1\n")],
        "w.toml: TOML parse error at line",
    );
    assert_bad_input(&["--world", "missing.toml"], &[], "missing.toml");
    assert_bad_input(
        &["scen", "m.map", "m.scen"],
        &[
            ("m.map", "type octile\nheight 2\nwidth 2\nmap\n..\n.\n"),
            ("m.scen", "version 1\n"),
        ],
        "m.map:6: row 1 has 1 characters, expected the header's width 2",
    );
    assert_bad_input(
        &["scen", "m.map", "m.scen"],
        &[
            ("m.map", "type octile\nheight 1\nwidth 2\nmap\n..\n"),
            ("m.scen", "version 1\n0\tm.map\t2\t1\t0\t0\t1\n"),
        ],
        "m.scen:2: 7 fields, expected 9",
    );
}

#[test]
fn cli_course_start_on_a_landmark_is_legal_and_costs() {
    let dir = scratch("course-landmark");
    let o = gridnav(
        &[
            "plan",
            "--start",
            "1.85,-5.55",
            "--goal",
            "1.85,-4.95",
            "--grid",
            "fine",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("outcome reached"));
}

#[test]
fn cli_outputs_are_byte_identical_without_timing() {
    let dir = scratch("determinism");
    let mut printed = Vec::new();
    // Folder `a` first holds another world's main job, which the ds1 job
    // replaces whole: the two trees compared below then also show that
    // nothing of it survives.
    std::fs::create_dir_all(dir.join("a")).unwrap();
    std::fs::write(dir.join("a/tiny.toml"), TINY_WORLD).unwrap();
    let o = gridnav(&["--world", "tiny.toml", "--out", "out"], &dir.join("a"));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("a/out/plans/across+online").is_dir());
    // The second run on one thread: the thread count changes nothing.
    for (run, threads) in [("a", "2"), ("b", "1")] {
        std::fs::create_dir_all(dir.join(run)).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_gridnav"))
            .args(["--no-timing", "--out", "out"])
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(dir.join(run))
            .output()
            .unwrap();
        assert!(o.status.success());
        printed.push(o.stdout);
    }
    assert_eq!(printed[0], printed[1], "the printed tables differ");
    // Every file of the two folders, byte for byte.
    let tree = |root: &Path| {
        let mut files = Vec::new();
        let mut stack = vec![root.to_path_buf()];
        while let Some(d) = stack.pop() {
            for e in std::fs::read_dir(&d).unwrap().flatten() {
                let p = e.path();
                if p.is_dir() {
                    stack.push(p);
                } else {
                    let rel = p.strip_prefix(root).unwrap().display().to_string();
                    files.push((rel, std::fs::read(&p).unwrap()));
                }
            }
        }
        files.sort();
        files
    };
    let (a, b) = (tree(&dir.join("a/out")), tree(&dir.join("b/out")));
    assert!(a.len() > 50, "{} files", a.len());
    assert_eq!(
        a.iter().map(|f| &f.0).collect::<Vec<_>>(),
        b.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{name} differs between two runs");
    }
    let s = rows(&dir.join("a/out/summary.csv"));
    assert!(s.iter().all(|r| r["plan_ms"].is_empty()));
    // Beside the folder: nothing staged or set aside is left.
    let mut beside: Vec<String> = std::fs::read_dir(dir.join("a"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    beside.sort();
    assert_eq!(beside, ["out", "tiny.toml"]);
    let manifest = std::fs::read_to_string(dir.join("a/out/main.toml")).unwrap();
    assert!(
        manifest.starts_with("# gridnav main job")
            && manifest.contains("world = \"ds1\"")
            && manifest.contains("command = \"gridnav --no-timing --out out\""),
        "{manifest}"
    );
}

/// A world whose main job takes a second: one case on a 0.5 m grid.
const TINY_WORLD: &str = "name = \"tiny\"\n[bounds]\nx_min = 0.0\nx_max = 4.0\ny_min = 0.0\ny_max = 3.0\n\
    [[grids]]\nname = \"g\"\nresolution = 0.5\n\
    [[cases]]\nname = \"across\"\nstart = [0.25, 0.25]\ngoal = [3.75, 2.75]\ngrid = \"g\"\n\
    [[obstacles]]\nkind = \"rect\"\nmin = [1.5, 0.0]\nmax = [2.0, 2.0]\n";

/// The main job writes only a folder that is missing, empty or an earlier
/// main job's: any other is refused before the job runs (exit 2, the
/// folder untouched) unless `--force` is given; a file or a dangling link
/// is refused in words.
#[test]
fn cli_main_job_owns_its_folder() {
    let dir = scratch("main-folder");
    std::fs::write(dir.join("tiny.toml"), TINY_WORLD).unwrap();
    std::fs::create_dir_all(dir.join("mine")).unwrap();
    std::fs::write(dir.join("mine/notes.txt"), "my notes").unwrap();
    let o = gridnav(&["--world", "tiny.toml", "--out", "mine"], &dir);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("--out is mine, expected a folder for the main job's files")
            && e.contains("no main.toml")
            && e.contains("--force"),
        "{e}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("mine/notes.txt")).unwrap(),
        "my notes"
    );
    let o = gridnav(&["--world", "tiny.toml", "--out", "mine", "--force"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!dir.join("mine/notes.txt").exists());
    assert!(dir.join("mine/main.toml").is_file() && dir.join("mine/index.html").is_file());
    // An earlier main job's folder is replaced without --force.
    let o = gridnav(&["--world", "tiny.toml", "--out", "mine"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(dir.join("file"), "x").unwrap();
    let o = gridnav(&["--world", "tiny.toml", "--out", "file"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("it is a file"), "{}", stderr(&o));
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(dir.join("nowhere"), dir.join("dangling")).unwrap();
        for args in [
            &["--world", "tiny.toml", "--out", "dangling"][..],
            &["plan", "--case", "fine-A", "--out", "dangling/x"][..],
        ] {
            let o = gridnav(args, &dir);
            assert_eq!(o.status.code(), Some(2));
            let e = stderr(&o);
            assert!(
                e.contains("a link to something that does not exist") && !e.contains("os error"),
                "{e}"
            );
        }
    }
    let o = gridnav(&["--force", "plan", "--case", "fine-A"], &dir);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn cli_help_lists_every_subcommand() {
    let o = gridnav(&["--help"], &root());
    let text = stdout(&o);
    for sub in ["plan", "heuristics", "scen", "grid"] {
        assert!(text.contains(sub), "{sub}");
    }
}

/// The reference documents whose examples are run and digested, in order:
/// the README, then `docs/` as the README's sections were.
pub(crate) const DOCS: &[&str] = &[
    "README.md",
    "docs/cli.md",
    "docs/course.md",
    "docs/models.md",
    "docs/outputs.md",
    "docs/errors.md",
    "docs/performance.md",
    "docs/cluster.md",
];

/// The example commands of the README and `docs/` (indented lines starting
/// `gridnav`), with continuation lines joined; placeholders (upper-case
/// words, brackets) skipped.
pub(crate) fn readme_examples() -> Vec<Vec<String>> {
    let text: String = DOCS
        .iter()
        .map(|d| std::fs::read_to_string(root().join(d)).unwrap())
        .collect::<Vec<_>>()
        .join("\n");
    let mut out = Vec::new();
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        let Some(cmd) = line.strip_prefix("    gridnav") else {
            continue;
        };
        let mut full = cmd.trim().to_string();
        while full.ends_with('\\') {
            full.pop();
            full.push(' ');
            full.push_str(lines.next().unwrap().trim());
        }
        let words: Vec<String> = full
            .split_whitespace()
            .take_while(|w| !w.starts_with('#'))
            .map(String::from)
            .collect();
        let placeholder = words
            .iter()
            .any(|w| w.contains('[') || (w.len() > 2 && w.chars().all(|c| c.is_ascii_uppercase())));
        if !placeholder {
            out.push(words);
        }
    }
    out
}

/// The README's quick start, line by line in an empty folder: the copy,
/// then each `gridnav` line.
#[test]
fn cli_readme_quick_start_runs() {
    let text = std::fs::read_to_string(root().join("README.md")).unwrap();
    let start = text.find("## Quick start").expect("a quick start");
    let block = &text[start..];
    let block = &block[block.find("```sh\n").unwrap() + 6..];
    let block = &block[..block.find("```").unwrap()];
    let dir = scratch("quick-start");
    let mut ran = 0;
    for line in block.lines() {
        let words: Vec<&str> = line
            .split_whitespace()
            .take_while(|w| !w.starts_with('#'))
            .collect();
        match words.as_slice() {
            ["cp", from, to] => {
                std::fs::copy(root().join(from), dir.join(to)).unwrap();
            }
            ["gridnav", args @ ..] => {
                let o = gridnav(args, &dir);
                assert!(o.status.success(), "{line}: {}", stderr(&o));
                ran += 1;
            }
            other => panic!("a quick-start line this test cannot run: {other:?}"),
        }
    }
    assert_eq!(ran, 2);
    assert!(dir.join("my-world-out/index.html").is_file());
    assert!(dir.join("my-world-out/main.toml").is_file());
}

#[test]
fn cli_every_readme_example_runs() {
    let examples = readme_examples();
    assert!(examples.len() >= 10, "{examples:?}");
    let dir = scratch("readme");
    for words in examples {
        // Paths in the examples are relative to the repository root.
        let args: Vec<String> = words
            .iter()
            .map(|w| {
                if w.starts_with("worlds/") || w.starts_with("tests/data/") {
                    root().join(w).display().to_string()
                } else {
                    w.clone()
                }
            })
            .collect();
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = gridnav(&refs, &dir);
        assert!(
            o.status.success(),
            "gridnav {}: {}",
            args.join(" "),
            stderr(&o)
        );
    }
}

#[test]
fn cli_online_planners_on_the_trap_world_stuck_and_escape() {
    let dir = scratch("trap");
    let world = root().join("worlds/trap.toml");
    let w = world.to_str().unwrap();
    let base = [
        "--world",
        w,
        "plan",
        "--case",
        "escape",
        "--cost-model",
        "octile",
    ];
    let mut args = base.to_vec();
    args.extend(["--planner", "online", "--out", "stuck"]);
    let o = gridnav(&args, &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = &rows(&dir.join("stuck/summary.csv"))[0];
    assert_eq!(
        (s["planner"].as_str(), s["outcome"].as_str()),
        ("online", "stuck")
    );
    let path = rows(&dir.join("stuck/path.csv"));
    assert_eq!(
        path.last().unwrap()["ix"],
        "3",
        "it stopped at the dead end"
    );
    let mut args = base.to_vec();
    args.extend(["--planner", "online-revisit", "--out", "out"]);
    let o = gridnav(&args, &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = &rows(&dir.join("out/summary.csv"))[0];
    assert_eq!(
        (s["planner"].as_str(), s["outcome"].as_str()),
        ("online-revisit", "reached")
    );
    let path = rows(&dir.join("out/path.csv"));
    assert_eq!(
        (
            path.last().unwrap()["ix"].as_str(),
            path.last().unwrap()["iy"].as_str()
        ),
        ("6", "2")
    );
    // The loop guard turns a walk that runs out of moves into `stuck`.
    let mut args = base.to_vec();
    args.extend([
        "--planner",
        "online-revisit",
        "--max-steps",
        "5",
        "--out",
        "guard",
    ]);
    assert!(gridnav(&args, &dir).status.success());
    assert_eq!(rows(&dir.join("guard/summary.csv"))[0]["outcome"], "stuck");
}

#[test]
fn cli_replanning_planners_write_replans_and_agree_on_the_first_plan() {
    let dir = scratch("replanning");
    let world = root().join("worlds/rooms.toml");
    let w = world.to_str().unwrap();
    let mut first_costs = Vec::new();
    for planner in ["dstar-lite", "replan-astar"] {
        let o = gridnav(
            &[
                "--world",
                w,
                "plan",
                "--case",
                "sw-to-se",
                "--cost-model",
                "octile",
                "--planner",
                planner,
                "--sensor-range",
                "1.5",
                "--out",
                planner,
            ],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stdout(&o).contains("replans"), "{}", stdout(&o));
        let s = &rows(&dir.join(planner).join("summary.csv"))[0];
        assert_eq!(
            (s["planner"].as_str(), s["outcome"].as_str()),
            (planner, "reached")
        );
        assert_eq!(s["sensor_range_m"], "1.5");
        let replans = rows(&dir.join(planner).join("replans.csv"));
        assert_eq!(replans.len().to_string(), s["replans"]);
        let expanded: u64 = replans
            .iter()
            .map(|r| r["expanded"].parse::<u64>().unwrap())
            .sum();
        assert_eq!(expanded.to_string(), s["expanded"]);
        assert!(s["pushes"].parse::<u64>().unwrap() >= expanded, "{s:?}");
        assert_eq!(replans[0]["step"], "0");
        let switches = replans.iter().filter(|r| r["switched"] == "true").count();
        assert_eq!(switches.to_string(), s["path_switches"]);
        first_costs.push(replans[0]["cost_to_go"].parse::<f64>().unwrap());
        let path = rows(&dir.join(planner).join("path.csv"));
        assert_eq!(
            path.len().to_string(),
            (s["steps"].parse::<usize>().unwrap() + 1).to_string()
        );
    }
    // Both plan first on the same (mostly unknown) map: the same cost.
    assert!(
        (first_costs[0] - first_costs[1]).abs() < 1e-9,
        "{first_costs:?}"
    );
}

#[test]
fn cli_bad_sensor_range_and_planner_exit_two() {
    assert_bad_input(
        &[
            "plan",
            "--case",
            "fine-A",
            "--planner",
            "dstar-lite",
            "--sensor-range",
            "0",
        ],
        &[],
        "sensor range is 0, expected a range > 0 m",
    );
    assert_bad_input(
        &[
            "plan",
            "--case",
            "fine-A",
            "--planner",
            "dstar-lite",
            "--sensor-range",
            "-1",
        ],
        &[],
        "sensor range is -1",
    );
    assert_bad_input(
        &[
            "plan",
            "--case",
            "fine-A",
            "--planner",
            "dstar-lite",
            "--sensor-range",
            "nan",
        ],
        &[],
        "sensor range is NaN",
    );
    assert_bad_input(
        &["plan", "--case", "fine-A", "--planner", "bug2"],
        &[],
        "planner is bug2, expected offline, online, online-revisit, dstar-lite, replan-astar or jps",
    );
}

#[test]
fn cli_dynamic_world_offline_is_stuck_and_dstar_lite_detours_in_time() {
    let dir = scratch("dynamic");
    let world = root().join("worlds/corridor.toml");
    let w = world.to_str().unwrap();
    for (planner, outcome) in [("offline", "stuck"), ("dstar-lite", "reached")] {
        let o = gridnav(
            &[
                "--world",
                w,
                "plan",
                "--case",
                "east",
                "--cost-model",
                "octile",
                "--planner",
                planner,
                "--out",
                planner,
            ],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(
            rows(&dir.join(planner).join("summary.csv"))[0]["outcome"],
            outcome
        );
        let path = rows(&dir.join(planner).join("path.csv"));
        let t: Vec<f64> = path.iter().map(|r| r["t"].parse().unwrap()).collect();
        assert!(t.windows(2).all(|p| p[1] > p[0]));
        // 0.25 m cells at 0.5 m/s: a straight step takes 0.5 s.
        assert!(
            (t[1] - 0.5).abs() < 1e-9 || (t[1] - 0.5 * std::f64::consts::SQRT_2).abs() < 1e-9,
            "{}",
            t[1]
        );
        assert!(path.iter().all(|r| r["state"] != "occupied"));
    }
    let o = gridnav(
        &[
            "--world",
            w,
            "plan",
            "--case",
            "east",
            "--cost-model",
            "octile",
            "--planner",
            "dstar-lite",
            "--time-limit",
            "5",
            "--out",
            "limit",
        ],
        &dir,
    );
    assert!(o.status.success());
    assert_eq!(
        rows(&dir.join("limit/summary.csv"))[0]["outcome"],
        "timeout"
    );
    assert_bad_input(
        &["plan", "--case", "fine-A", "--time-limit", "0"],
        &[],
        "time limit is 0, expected a time > 0 s",
    );
}

#[test]
fn cli_run_writes_trajectory_and_summary_with_the_documented_columns() {
    let dir = scratch("run-schema");
    let o = gridnav(
        &["run", "--case", "fine-A", "--out", "r", "--no-timing"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("outcome reached"), "{}", stdout(&o));
    assert_eq!(
        header(&dir.join("r/trajectory.csv")),
        "t,x,y,theta,v,omega,v_cmd,omega_cmd,waypoint,target_x,target_y,ix,iy,distance_error,heading_error,cross_track,contact,clearance,ref_x,ref_y,ref_theta,ref_v,ref_omega,divergence"
    );
    assert_eq!(
        header(&dir.join("r/summary.csv")),
        "world,case,grid,resolution,planner,cost_model,mode,controller,noise,seed,outcome,stuck_cause,success,time_to_goal,duration,path_length,planned_length,planned_cost,route_clearance,final_distance,cross_track_rms,cross_track_max,max_dv_dt,max_domega_dt,max_dv_dt_cmd,max_domega_dt_cmd,max_v,max_omega,max_v_cmd,max_omega_cmd,plans,effort,scanned,off_cell,steps,model,physics_dt,truth,truth_resolution,physics_noise,colliders,collision_policy,collisions,contact_time,max_penetration,min_clearance,first_collision_t,localization,localization_error_final,localization_error_max,ref_outcome,ref_time_to_goal,ref_path_length,divergence_final,divergence_spatial_mean,divergence_spatial_max,divergence_lag_mean,divergence_lag_max,mismatch_final,mismatch_max,time_to_goal_diff,path_length_diff,run_ms"
    );
    let s = &rows(&dir.join("r/summary.csv"))[0];
    assert_eq!(s["outcome"], "reached");
    assert_eq!(s["run_ms"], "");
    assert_eq!(s["model"], "both");
    assert_eq!(s["collisions"], "0");
    assert_eq!(s["ref_outcome"], "reached");
    let traj = rows(&dir.join("r/trajectory.csv"));
    assert_eq!(traj[0]["t"], "0.0");
    assert_eq!(traj[0]["contact"], "false");
    // One row per control period of the longer of the two drives.
    let steps: usize = s["steps"].parse().unwrap();
    assert!(traj.len() >= steps);
    let last = traj.last().unwrap();
    let (x, y): (f64, f64) = (last["x"].parse().unwrap(), last["y"].parse().unwrap());
    assert!((x - 0.95).hypot(y + 1.55) <= 0.02, "ended at {x},{y}");
    // The plan's files come along with plan-then-drive.
    assert!(dir.join("r/path.csv").exists() && dir.join("r/waypoints.csv").exists());
}

#[test]
fn cli_run_same_seed_same_bytes_other_seed_other_trajectory() {
    let dir = scratch("run-seed");
    let go = |seed: &str, out: &str| {
        let o = gridnav(
            &[
                "run",
                "--case",
                "fine-C",
                "--mode",
                "plan-while-drive",
                "--seed",
                seed,
                "--out",
                out,
                "--no-timing",
            ],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read(dir.join(out).join("trajectory.csv")).unwrap()
    };
    let a = go("7", "a");
    assert_eq!(a, go("7", "b"));
    assert_ne!(a, go("8", "c"));
}

#[test]
fn cli_run_bad_input_exits_two() {
    let bad = |args: &[&str], message: &str| {
        let mut all = vec!["run", "--case", "coarse-A"];
        all.extend_from_slice(args);
        assert_bad_input(&all, &[], message);
    };
    bad(&["--kp-v", "-1"], "control kp_v");
    bad(&["--ki-omega", "NaN"], "control ki_omega");
    bad(&["--period", "0"], "control period");
    bad(&["--noise", "0.01,-0.1"], "--noise");
    bad(
        &["--mode", "teleport"],
        "plan-then-drive or plan-while-drive",
    );
    bad(&["--controller", "pid"], "p, pi or course-pi");
    bad(&["--substeps", "0"], "substeps is 0");
    bad(&["--max-accel", "-0.2"], "--max-accel");
    bad(&["--max-speed", "NaN"], "--max-speed");
    bad(&["--time-limit", "-5"], "time limit is -5");
    assert_bad_input(
        &["--world", "w.toml", "run", "--case", "a"],
        &[(
            "w.toml",
            "name = \"w\"\n[bounds]\nx_min = 0.0\nx_max = 4.0\ny_min = 0.0\ny_max = 4.0\n[control]\nkp_omega = -2.0\n",
        )],
        "w.toml:8: field `control.kp_omega` is -2",
    );
}

#[test]
fn cli_run_physics_bad_input_exits_two() {
    let bad = |args: &[&str], message: &str| {
        let mut all = vec!["run"];
        if !args.iter().any(|a| a.starts_with("--start")) {
            all.extend(["--case", "fine-A"]);
        }
        all.extend_from_slice(args);
        assert_bad_input(&all, &[], message);
    };
    bad(&["--physics-dt", "0.03"], "physics dt");
    bad(&["--physics-dt", "0"], "physics dt");
    bad(&["--truth-resolution", "0"], "truth_resolution");
    bad(&["--truth-resolution", "NaN"], "truth_resolution");
    bad(&["--model", "quantum"], "physics, kinematic or both");
    bad(&["--collisions", "ignore"], "record or stop");
    // A start whose disk overlaps a landmark's collider (the course cost
    // model lets a plan start on an occupied cell; physics does not).
    bad(
        &["--start=1.75,-2.45", "--goal", "2,2", "--grid", "fine"],
        "start pose",
    );
    assert_bad_input(
        &["--world", "w.toml", "run", "--case", "a"],
        &[(
            "w.toml",
            "name = \"w\"\n[bounds]\nx_min = 0.0\nx_max = 4.0\ny_min = 0.0\ny_max = 4.0\n[robot]\nradius = 0.0\n",
        )],
        "robot.radius",
    );
}

#[test]
fn cli_run_on_physics_is_byte_identical_and_stop_ends_collided() {
    let dir = scratch("run-physics");
    let go = |out: &str, extra: &[&str]| {
        // A physical world of 1 m blocks, as the user may ask for, under
        // a plan on 0.5 m cells that passes beside a block's half.
        let mut args = vec![
            "run",
            "--case",
            "coarse-A",
            "--resolution",
            "0.5",
            "--truth-resolution",
            "1",
            "--out",
            out,
            "--no-timing",
        ];
        args.extend_from_slice(extra);
        let o = gridnav(&args, &dir);
        assert!(o.status.success(), "{}", stderr(&o));
        (
            std::fs::read(dir.join(out).join("trajectory.csv")).unwrap(),
            rows(&dir.join(out).join("summary.csv")).remove(0),
        )
    };
    let (a, sa) = go("a", &[]);
    let (b, _) = go("b", &[]);
    assert_eq!(a, b);
    // The body meets the block: recorded (and no success), then stopped.
    let collisions: usize = sa["collisions"].parse().unwrap();
    assert!(collisions >= 1, "{sa:?}");
    assert_eq!(sa["success"], "false");
    assert_eq!(sa["truth"], "cells:1");
    let (_, ss) = go("c", &["--collisions", "stop"]);
    assert_eq!(ss["outcome"], "collided");
    assert_eq!(ss["collisions"], "1");
}

#[test]
fn cli_course_pi_drives_fine_a_to_its_goal_and_its_integral_matters() {
    let dir = scratch("course-pi");
    let o = gridnav(
        &[
            "run",
            "--case",
            "fine-A",
            "--controller",
            "course-pi",
            "--out",
            "run",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = &rows(&dir.join("run/summary.csv"))[0];
    assert_eq!(
        (s["controller"].as_str(), s["outcome"].as_str()),
        ("course-pi", "reached")
    );
    // The world's caps hold the command: 0.5 m/s and 2 rad/s on ds1.
    let v: f64 = s["max_v_cmd"].parse().unwrap();
    assert!(v <= 0.5 + 1e-9, "max_v_cmd {v}");
    // Without them the wound-up sum drives the command past the cap.
    let o = gridnav(
        &[
            "run",
            "--case",
            "fine-A",
            "--controller",
            "course-pi",
            "--no-speed-caps",
            "--out",
            "free",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = &rows(&dir.join("free/summary.csv"))[0];
    let v: f64 = s["max_v_cmd"].parse().unwrap();
    assert!(v > 0.5 && v <= 20.0, "max_v_cmd {v}");
    // The flag and an explicit cap are one choice too many.
    let o = gridnav(
        &[
            "run",
            "--no-speed-caps",
            "--max-speed",
            "1",
            "--case",
            "fine-A",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn cli_course_pi_is_a_value_of_tune_and_sweep() {
    let dir = scratch("course-pi-axes");
    // Unlike pi's anti-windup integral, course-pi's sum changes the drive:
    // settings that differ only in ki_v give different medians.
    let o = gridnav(
        &[
            "tune",
            "--controllers",
            "course-pi",
            "--cases",
            "fine-A",
            "--seeds",
            "1..3",
            "--kp-v",
            "1.5",
            "--kp-omega",
            "4",
            "--ki-v",
            "0,0.2",
            "--ki-omega",
            "0",
            "--out",
            "tune",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let t = rows(&dir.join("tune/tune.csv"));
    assert_eq!(t.len(), 2);
    assert!(t.iter().all(|r| r["controller"] == "course-pi"));
    assert_ne!(
        (
            &t[0]["time_to_goal_median"],
            &t[0]["cross_track_rms_median"]
        ),
        (
            &t[1]["time_to_goal_median"],
            &t[1]["cross_track_rms_median"]
        )
    );
    // A value of the sweep's controller axis, a column of its table.
    let o = gridnav(
        &[
            "sweep",
            "--cases",
            "fine-A",
            "--controllers",
            "p,course-pi",
            "--seeds",
            "1..2",
            "--out",
            "sweep",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let kinds: Vec<String> = rows(&dir.join("sweep/runs.csv"))
        .iter()
        .map(|r| r["controller"].clone())
        .collect();
    assert_eq!(kinds, ["p", "p", "course-pi", "course-pi"]);
    assert!(
        stdout(&o).contains("course-pi 1.5 0.2 4 0.2"),
        "{}",
        stdout(&o)
    );
}
