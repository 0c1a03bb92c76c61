//! Figures and the report page: every SVG parses and draws what the run
//! holds (paths, markers), `gridnav plot` redraws the same bytes from the
//! CSV files (a whole main job's tree too), skips symbolic links to
//! folders and draws extreme values in range without panicking (its
//! refusals are rows of `catalogue/plot.rs`), the report page is
//! well-formed and inlines every figure it names, and a 1000 x 1000 grid
//! stays a small SVG.

use std::path::Path;
use std::process::Command;

use crate::support::scratch;

/// Runs gridnav in `dir` and asserts it succeeded.
pub(crate) fn gridnav(args: &[&str], dir: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_gridnav"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The text of `path`.
pub fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Parses an SVG and returns its elements as (tag, attributes).
fn elements(svg: &str) -> Vec<(String, std::collections::HashMap<String, String>)> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(roxmltree::Node::is_element)
        .map(|n| {
            (
                n.tag_name().name().to_string(),
                n.attributes()
                    .map(|a| (a.name().to_string(), a.value().to_string()))
                    .collect(),
            )
        })
        .collect()
}

fn count(
    els: &[(String, std::collections::HashMap<String, String>)],
    tag: &str,
    attrs: &[(&str, &str)],
) -> usize {
    els.iter()
        .filter(|(t, a)| {
            t == tag
                && attrs
                    .iter()
                    .all(|(k, v)| a.get(*k).map(String::as_str) == Some(*v))
        })
        .count()
}

fn rows(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    crate::support::csv_rows(path)
}

#[test]
fn run_figures_draw_the_paths_and_markers_of_the_run_and_plot_redraws_them() {
    let dir = scratch("fig-run");
    gridnav(
        &[
            "run",
            "--case",
            "coarse-A",
            "--resolution",
            "0.5",
            "--truth-resolution",
            "1",
            "--out",
            "r",
            "--svg",
            "--no-timing",
        ],
        &dir,
    );
    let r = dir.join("r");
    let els = elements(&read(&r.join("run.svg")));
    // Each line series is one polyline, and one more in the legend.
    let planned = count(
        &els,
        "polyline",
        &[("stroke", "#1F77B4"), ("stroke-width", "2")],
    );
    assert_eq!(planned, 2, "planned path and its legend line");
    let body = count(
        &els,
        "polyline",
        &[("stroke", "#D62728"), ("stroke-width", "2")],
    );
    assert_eq!(body, 2, "physics trajectory and its legend line");
    let reference = count(
        &els,
        "polyline",
        &[("stroke", "#2CA02C"), ("stroke-width", "1")],
    );
    assert_eq!(reference, 2, "kinematic reference and its legend line");
    // One heading arrow a second, plus the legend's.
    let summary = &rows(&r.join("summary.csv"))[0];
    let duration: f64 = summary["duration"].parse().unwrap();
    let arrows = els
        .iter()
        .filter(|(t, a)| {
            t == "polyline"
                && a.get("stroke").map(String::as_str) == Some("#000000")
                && a.get("points")
                    .is_some_and(|p| p.split_whitespace().count() == 5)
        })
        .count();
    assert_eq!(
        arrows,
        duration.floor() as usize + 1 + 1,
        "arrows every 1 s + legend"
    );
    // A collision marker per episode, plus the legend's.
    let collisions: usize = summary["collisions"].parse().unwrap();
    assert!(
        collisions >= 1,
        "coarse-A planned on 0.5 m cells meets a 1 m block"
    );
    assert_eq!(rows(&r.join("collisions.csv")).len(), collisions);
    let marks = count(&els, "circle", &[("fill", "none"), ("stroke", "#D62728")]);
    assert_eq!(marks, collisions + 1);
    // Start marker and goal cross.
    assert_eq!(count(&els, "circle", &[("fill", "#2CA02C")]), 2);
    // The time series: seven panels with their axes, v and omega with
    // caps, the accelerations with the limits.
    let series = read(&r.join("run-series.svg"));
    let sels = elements(&series);
    for label in [
        "v (m/s)",
        "omega (rad/s)",
        "heading, unwrapped (rad)",
        "dv/dt (m/s²)",
        "dω/dt (rad/s²)",
        "limit ±0.288 m/s²",
        "limit ±5.579 rad/s²",
        "cross-track (m)",
        "t (s)",
    ] {
        assert!(series.contains(label), "{label}");
    }
    let limits = count(
        &sels,
        "polyline",
        &[("stroke", "#000000"), ("opacity", "0.5")],
    );
    assert!(limits >= 4, "v and omega caps drawn: {limits}");
    // Redrawing from the CSV files gives the same bytes.
    let before: Vec<String> = ["run.svg", "run-series.svg"]
        .iter()
        .map(|f| read(&r.join(f)))
        .collect();
    for f in ["run.svg", "run-series.svg"] {
        std::fs::remove_file(r.join(f)).unwrap();
    }
    gridnav(&["plot", "r"], &dir);
    let after: Vec<String> = ["run.svg", "run-series.svg"]
        .iter()
        .map(|f| read(&r.join(f)))
        .collect();
    assert_eq!(before, after);
}

#[test]
fn plan_and_heuristic_figures_parse_and_redraw_identically() {
    let dir = scratch("fig-plan");
    gridnav(
        &[
            "plan",
            "--case",
            "fine-A",
            "--planner",
            "dstar-lite",
            "--sensor-range",
            "1",
            "--out",
            "p",
            "--svg",
            "--no-timing",
        ],
        &dir,
    );
    gridnav(&["heuristics", "--out", "h", "--svg", "--no-timing"], &dir);
    let plan = read(&dir.join("p/plan.svg"));
    let els = elements(&plan);
    // The landmarks in the view cropped to the route: one occupied
    // rectangle each, plus a legend swatch.
    let view = fine_a_dstar_view();
    let grid = rows(&dir.join("p/grid.csv"));
    let landmarks = grid
        .iter()
        .filter(|c| c["state"] == "occupied")
        .filter(|c| {
            let (x, y): (f64, f64) = (c["x"].parse().unwrap(), c["y"].parse().unwrap());
            view.contains((x, y))
        })
        .count();
    assert!(landmarks >= 1, "fine-A passes landmark 7");
    assert_eq!(count(&els, "rect", &[("fill", "#282828")]), landmarks + 1);
    assert!(
        plan.contains("sensed (in sight, 1 m)"),
        "the sensed cells' legend"
    );
    let replans = rows(&dir.join("p/replans.csv")).len();
    assert!(replans > 1);
    assert_eq!(
        count(&els, "polygon", &[("fill", "#FF7F0E")]),
        replans + 1,
        "a triangle per replan"
    );
    let heur = read(&dir.join("h/heuristics.svg"));
    elements(&heur);
    for name in ["zero", "chebyshev", "manhattan/3", "fine-C@fine"] {
        assert!(heur.contains(name), "{name}");
    }
    std::fs::remove_file(dir.join("p/plan.svg")).unwrap();
    std::fs::remove_file(dir.join("h/heuristics.svg")).unwrap();
    gridnav(&["plot", "."], &dir);
    assert_eq!(read(&dir.join("p/plan.svg")), plan);
    assert_eq!(read(&dir.join("h/heuristics.svg")), heur);
}

/// The view of fine-A's D* Lite plan figure (1 m sensor).
fn fine_a_dstar_view() -> gridnav::output::figures::View {
    let w = gridnav::World::ds1();
    let mut q =
        gridnav::study::PlanQuery::for_case(&w, "fine-A", None, gridnav::plan::CostModel::Course)
            .unwrap();
    q.planner = gridnav::plan::PlannerKind::DStarLite;
    q.sensor_range = Some(1.0);
    q.record_expanded = true;
    let r = gridnav::study::plan_query(&w, &q).unwrap();
    gridnav::output::bundles::plan_files(&w, &r, false)
        .figure()
        .map
        .view
}

#[test]
fn the_report_page_is_well_formed_and_inlines_every_figure_it_names() {
    let dir = scratch("fig-report");
    gridnav(&["--out", "o", "--no-timing"], &dir);
    let page = read(&dir.join("o/index.html"));
    let doc = roxmltree::Document::parse_with_options(
        &page,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..roxmltree::ParsingOptions::default()
        },
    )
    .expect("well-formed");
    // Scripts are inline: the players' one script and each player's data.
    for s in doc.descendants().filter(|n| n.has_tag_name("script")) {
        assert!(s.attribute("src").is_none(), "an inline script");
        assert!(!s.text().unwrap_or("").trim().is_empty());
    }
    assert!(!page.contains("src=\"http"), "nothing from the network");
    let players: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("figure") && n.attribute("class") == Some("player"))
        .collect();
    assert!(players.len() >= 4, "{} players", players.len());
    for p in &players {
        let options = p.descendants().filter(|n| n.has_tag_name("option")).count();
        let data = p
            .children()
            .find(|c| c.has_tag_name("script"))
            .and_then(|c| c.text())
            .expect("the player's data");
        // One drive's record per option of its choice (3 speed options).
        assert_eq!(data.matches("\"mode\":").count(), options - 3);
        assert!(p.descendants().any(|n| n.has_tag_name("button")));
    }
    // The summary links every answer to a section of the page.
    let ids: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("section"))
        .filter_map(|n| n.attribute("id"))
        .collect();
    let summary = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("summary"))
        .expect("a summary");
    let links: Vec<&str> = summary
        .descendants()
        .filter_map(|n| n.attribute("href"))
        .collect();
    assert!(links.len() >= 12, "{links:?}");
    for l in &links {
        assert!(ids.contains(&l.trim_start_matches('#')), "{l} in {ids:?}");
    }
    let figures: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("figure") && n.attribute("class") != Some("player"))
        .collect();
    assert!(figures.len() >= 20, "{} figures", figures.len());
    for f in &figures {
        // Inline, or inside the link that opens its file.
        let svg = f
            .children()
            .flat_map(|c| {
                if c.has_tag_name("a") {
                    c.children().collect()
                } else {
                    vec![c]
                }
            })
            .filter(|c| c.has_tag_name("svg"))
            .count();
        let caption = f
            .children()
            .find(|c| c.has_tag_name("figcaption"))
            .and_then(|c| c.text())
            .unwrap_or("");
        assert_eq!(svg, 1, "figure {caption:?} inlines its SVG");
        assert!(!caption.is_empty());
    }
    // A section per question group, each with a heading.
    let headings: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("h2"))
        .filter_map(|n| n.text())
        .collect();
    for q in [
        "1, 3.",
        "2.",
        "4, 5.",
        "6.",
        "7.",
        "8, 9.",
        "10.",
        "11.",
        "12. Collisions",
        "12. Model mismatch",
        "12. Changing obstacles",
    ] {
        assert!(
            headings.iter().any(|h| h.starts_with(q)),
            "{q} in {headings:?}"
        );
    }
    // The coarse-vs-fine figures exist as files too.
    for c in ["coarse-A", "coarse-B", "coarse-C"] {
        elements(&read(&dir.join(format!("o/resolution-{c}.svg"))));
    }
}

#[test]
fn a_1000_by_1000_grid_stays_a_small_svg() {
    use std::fmt::Write as _;
    let dir = scratch("fig-big");
    let mut text = String::from(
        "name = \"big\"\n[bounds]\nx_min = 0.0\nx_max = 1000.0\ny_min = 0.0\ny_max = 1000.0\n",
    );
    // 400 boxes of 10 x 20 m and 800 posts: rooms-and-clutter structure.
    for k in 0..400 {
        let (x, y) = (5 + (k * 37) % 980, 5 + (k * 53) % 970);
        let _ = writeln!(
            text,
            "[[obstacles]]\nkind = \"rect\"\nmin = [{x}.0, {y}.0]\nmax = [{}.0, {}.0]",
            x + 10,
            y + 20
        );
    }
    for k in 0..800 {
        let (x, y) = ((k * 131) % 997, (k * 71) % 991);
        let _ = writeln!(
            text,
            "[[obstacles]]\nkind = \"circle\"\ncenter = [{x}.5, {y}.5]\nradius = 1.5"
        );
    }
    std::fs::write(dir.join("big.toml"), text).unwrap();
    gridnav(
        &[
            "--world",
            "big.toml",
            "plan",
            "--start",
            "1,1",
            "--goal",
            "999,999",
            "--resolution",
            "1",
            "--inflation",
            "1",
            "--out",
            "b",
            "--svg",
            "--no-timing",
        ],
        &dir,
    );
    let size = std::fs::metadata(dir.join("b/plan.svg")).unwrap().len();
    assert!(size < 5_000_000, "{size} bytes");
    elements(&read(&dir.join("b/plan.svg")));
}

/// The SVG files `gridnav plot` redraws under `dir`, with their text.
fn redrawn_figures(dir: &Path) -> Vec<(std::path::PathBuf, String)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            let name = e.file_name().to_string_lossy().to_string();
            if e.file_type().unwrap().is_dir() {
                stack.push(p);
            } else if [
                "plan.svg",
                "run.svg",
                "run-series.svg",
                "heuristics.svg",
                "heuristic-paths.svg",
            ]
            .contains(&name.as_str())
            {
                out.push((p.clone(), read(&p)));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn plot_redraws_every_figure_of_a_main_job_with_changing_obstacles_byte_for_byte() {
    let dir = scratch("fig-main-redraw");
    let world = crate::support::root().join("worlds/door.toml");
    gridnav(
        &[
            "--world",
            world.to_str().unwrap(),
            "--out",
            "o",
            "--no-timing",
        ],
        &dir,
    );
    let before = redrawn_figures(&dir.join("o"));
    assert!(before.len() >= 10, "{} figures", before.len());
    let obstacles = before
        .iter()
        .filter(|(p, _)| p.ends_with("run.svg") && p.with_file_name("obstacles.csv").exists())
        .count();
    assert!(obstacles >= 1, "a run with obstacles.csv is redrawn");
    for (p, _) in &before {
        std::fs::remove_file(p).unwrap();
    }
    gridnav(&["plot", "o"], &dir);
    assert_eq!(redrawn_figures(&dir.join("o")), before);
}

#[cfg(unix)]
#[test]
fn plot_skips_symbolic_links_to_folders_instead_of_following_them() {
    use std::os::unix::fs::symlink;
    let dir = scratch("fig-links");
    gridnav(
        &[
            "plan",
            "--case",
            "fine-A",
            "--out",
            "p",
            "--svg",
            "--no-timing",
        ],
        &dir,
    );
    // Links that would loop, and one to a folder with figure data.
    symlink("..", dir.join("p/up")).unwrap();
    symlink(".", dir.join("p/here")).unwrap();
    std::fs::create_dir(dir.join("q")).unwrap();
    symlink(Path::new("..").join("p"), dir.join("q/p")).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_gridnav"))
        .args(["plot", "p"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("redrew 1 figures"));
    // A link given as DIR itself is followed: the user named it.
    gridnav(&["plot", "q/p"], &dir);
    let o = Command::new(env!("CARGO_BIN_EXE_gridnav"))
        .args(["plot", "q"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("a folder with figure data"));
}

#[test]
fn plot_draws_extreme_numbers_in_range_without_panicking() {
    let dir = scratch("fig-extreme");
    let p = dir.join("p");
    std::fs::create_dir(&p).unwrap();
    let files = [
        (
            "map.csv",
            "world,x_min,y_min,x_max,y_max,resolution,width,height,max_speed,max_omega,max_accel,max_alpha,robot_radius\n\
             huge,0,0,1e300,1e300,1e299,10,10,20,100,100,1000,1\n",
        ),
        (
            "summary.csv",
            "world,case,grid,resolution,inflation,inflation_shape,cost_model,heuristic,admissible,planner,outcome,start_x,start_y,goal_x,goal_y,start_ix,start_iy,goal_ix,goal_iy,cost,steps,length_m,blocked_cells,expanded,scanned,pushes,plan_ms,replans,path_switches,sensor_range_m\n\
             huge,far,custom,1e299,0,square,course,zero,true,offline,reached,0,0,1e300,1e300,0,0,9,9,1e308,4000000000,1e308,0,18446744073709551615,18446744073709551615,0,,1,,\n",
        ),
        (
            "grid.csv",
            "ix,iy,x,y,state\n0,9,5e298,9.5e299,occupied\n9,0,9.5e299,5e298,inflated\n",
        ),
        (
            "path.csv",
            "step,ix,iy,x,y,state,step_cost,cost,t\n0,0,0,5e298,5e298,free,0,0,0\n4000000000,9,9,9.5e299,9.5e299,occupied,1e308,1e308,1e308\n",
        ),
        (
            "expanded.csv",
            "order,ix,iy,x,y,g\n0,0,0,5e298,5e298,1e308\n",
        ),
    ];
    for (name, text) in files {
        std::fs::write(p.join(name), text).unwrap();
    }
    gridnav(&["plot", "p"], &dir);
    elements(&read(&p.join("plan.svg")));
}

#[test]
fn plot_skips_a_byte_order_mark_and_blank_lines_in_every_file() {
    let dir = scratch("fig-bom");
    gridnav(
        &[
            "run",
            "--case",
            "coarse-A",
            "--out",
            "r",
            "--svg",
            "--no-timing",
        ],
        &dir,
    );
    let figure = read(&dir.join("r/run.svg"));
    for entry in std::fs::read_dir(dir.join("r")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "csv") {
            // A mark at the start, a blank line after the header, one at the end.
            let text = read(&path).replacen('\n', "\n\n", 1);
            std::fs::write(&path, format!("\u{feff}{text}\n")).unwrap();
        }
    }
    std::fs::remove_file(dir.join("r/run.svg")).unwrap();
    gridnav(&["plot", "r"], &dir);
    assert_eq!(read(&dir.join("r/run.svg")), figure);
}

/// The main job's answers beyond the plans and drives: question 9's table
/// (every case by P, PI and course-pi, noise off once and on over 20 seeds;
/// with the noise off the executed accelerations keep to the limits), the
/// headline drives over seeds, question 10's off-cell example
/// (a run that landed elsewhere, with the raised truth noise) and question
/// 12's changing obstacles (offline A* stuck on fine-A's dropped obstacle,
/// D* Lite reaching).
#[test]
fn the_main_job_answers_questions_9_10_and_12_in_its_files() {
    let dir = scratch("fig-answers");
    gridnav(&["--out", "o", "--no-timing"], &dir);
    let controllers = rows(&dir.join("o/controllers.csv"));
    assert_eq!(
        controllers.len(),
        6 * 3 * 21,
        "6 cases x 3 controllers x 21"
    );
    let quiet = |r: &std::collections::HashMap<String, String>| {
        [&r["noise"], &r["physics_noise"]]
            .iter()
            .all(|n| n.split(',').all(|x| x.parse::<f64>() == Ok(0.0)))
    };
    for case in [
        "coarse-A", "coarse-B", "coarse-C", "fine-A", "fine-B", "fine-C",
    ] {
        for kind in ["p", "pi", "course-pi"] {
            let of: Vec<_> = controllers
                .iter()
                .filter(|r| r["case"] == case && r["controller"] == kind)
                .collect();
            // The noise off once, then on over seeds 1 to 20.
            assert!(quiet(of[0]), "{case} {kind}");
            let seeds: Vec<&str> = of[1..].iter().map(|r| r["seed"].as_str()).collect();
            let want: Vec<String> = (1..=20).map(|s: u32| s.to_string()).collect();
            assert_eq!(seeds, want, "{case} {kind}");
            assert!(of[1..].iter().all(|r| !quiet(r)), "{case} {kind}");
            if kind == "course-pi" {
                continue;
            }
            for r in &of {
                assert_eq!(r["outcome"], "reached", "{case} {kind} seed {}", r["seed"]);
                if quiet(r) {
                    let dv: f64 = r["max_dv_dt"].parse().unwrap();
                    // Within 0.1 % of the limit (the physics step's rounding).
                    assert!(dv <= 0.288 * 1.001, "{case}: {dv} m/s^2 with the noise off");
                }
            }
        }
    }
    // The headline drives over seeds: the 27 main drives and the 6
    // odometry-steered ones, each at seeds 1 to 20, the first the played one.
    let seeds = rows(&dir.join("o/seeds.csv"));
    assert_eq!(seeds.len(), 33 * 20);
    let runs = rows(&dir.join("o/runs.csv"));
    for (i, run) in runs.iter().enumerate() {
        let first = &seeds[i * 20];
        assert_eq!(first["seed"], "1");
        for k in [
            "case",
            "grid",
            "planner",
            "mode",
            "time_to_goal",
            "cross_track_rms",
        ] {
            assert_eq!(first[k], run[k], "{k} of run {i}");
        }
        assert_eq!(seeds[i * 20 + 19]["seed"], "20");
    }
    let off: Vec<_> = std::fs::read_dir(dir.join("o/off-cell"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(off.len(), 1, "{off:?}");
    let example = &rows(&off[0].join("summary.csv"))[0];
    assert_eq!(
        (example["planner"].as_str(), example["mode"].as_str()),
        ("online", "plan-while-drive")
    );
    assert!(example["off_cell"].parse::<usize>().unwrap() > 0);
    assert!(example["physics_noise"].as_str().starts_with("0.05,0.05,"));
    let dynamic = rows(&dir.join("o/dynamic.csv"));
    assert_eq!(dynamic.len(), 18, "6 cases x 3 planners");
    let outcome = |case: &str, planner: &str| {
        dynamic
            .iter()
            .find(|r| r["case"] == case && r["planner"] == planner)
            .map(|r| r["outcome"].clone())
            .unwrap()
    };
    assert_eq!(outcome("fine-A", "offline"), "stuck");
    assert_eq!(outcome("fine-A", "dstar-lite"), "reached");
    assert_eq!(outcome("fine-A", "online"), "reached");
    lessons_are_answered(&dir.join("o"));
}

/// `run.svg` draws the physical world's obstacles (`truth.csv`) over the
/// planning grid's cells and names them in its legend, and the robot's
/// disk; with `--truth shapes` the pieces are the shapes.
#[test]
fn run_figures_draw_the_physical_obstacles_and_name_them() {
    let dir = scratch("fig-truth");
    gridnav(&["run", "--case", "coarse-B", "--svg", "--out", "r"], &dir);
    let truth = rows(&dir.join("r/truth.csv"));
    // ds1's 15 landmarks, each a single 0.1 m truth cell.
    assert_eq!(truth.len(), 15);
    for t in &truth {
        assert_eq!(t["shape"], "cells");
        let w: f64 = t["x_max"].parse::<f64>().unwrap() - t["x_min"].parse::<f64>().unwrap();
        assert!((w - 0.1).abs() < 1e-9, "{t:?}");
    }
    let svg = read(&dir.join("r/run.svg"));
    assert!(svg.contains("physical obstacles (cells:0.1)"), "legend");
    assert!(svg.contains("L12") && svg.contains("L20"), "names");
    assert!(svg.contains("robot disk (start, collisions, end)"));
    gridnav(
        &[
            "run", "--case", "coarse-B", "--truth", "shapes", "--svg", "--out", "s",
        ],
        &dir,
    );
    let shapes = rows(&dir.join("s/truth.csv"));
    assert_eq!(shapes.len(), 15);
    assert!(shapes.iter().all(|t| t["shape"] == "circle"), "posts");
    assert!(read(&dir.join("s/run.svg")).contains("physical obstacles (shapes:"));
}

/// Question 12's trap and question 2's over-estimates, in ds1's main job
/// folder `o` and on its page.
fn lessons_are_answered(o: &Path) {
    // Question 12's trap and question 2's over-estimates, on ds1's page.
    let trap = rows(&o.join("trap.csv"));
    let got: Vec<(&str, &str, &str)> = trap
        .iter()
        .map(|r| {
            (
                r["planner"].as_str(),
                r["cost_model"].as_str(),
                r["outcome"].as_str(),
            )
        })
        .collect();
    assert_eq!(
        got,
        [
            ("online", "octile", "stuck"),
            ("online-revisit", "octile", "reached"),
            ("dstar-lite", "octile", "reached"),
            ("online", "course", "stuck"),
        ]
    );
    assert_eq!(trap[0]["stuck_cause"], "planner", "trapped by the dead end");
    assert_eq!(trap[3]["stuck_cause"], "contact", "planned into the wall");
    assert!(trap[3]["collisions"].parse::<u32>().unwrap() >= 1);
    let over = rows(&o.join("ds1-heuristics/heuristics.csv"));
    assert!(
        over.iter().any(|r| r["optimal"] == "false"),
        "an over-estimate costs on ds1-heuristics"
    );
    let page = read(&o.join("index.html"));
    for name in ["trap", "ds1-heuristics", "id=\"q12t\"", "course-pi"] {
        assert!(page.contains(name), "the page names {name}");
    }
}
