//! World files: every shipped world and the README example parse; bad
//! files get errors that name the file, the line and the field.

use gridnav::World;

use crate::support::root;

#[test]
fn worlds_every_shipped_world_parses_and_plans_its_cases() {
    let mut n = 0;
    for entry in std::fs::read_dir(root().join("worlds")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let w = World::load(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(!w.cases.is_empty(), "{}", path.display());
            assert!(w.warnings.is_empty(), "{:?}", w.warnings);
            for c in &w.cases {
                let q = gridnav::study::PlanQuery::for_case(
                    &w,
                    &c.name,
                    None,
                    gridnav::plan::CostModel::Octile,
                )
                .unwrap();
                let r = gridnav::study::plan_query(&w, &q).unwrap();
                assert!(r.path.is_some(), "{} {}", w.name, c.name);
            }
            n += 1;
        }
    }
    assert!(n >= 3);
}

#[test]
fn worlds_readme_example_parses() {
    let text = std::fs::read_to_string(root().join("worlds/README.md")).unwrap();
    let start = text.find("```toml\n").expect("a toml block") + "```toml\n".len();
    let end = start + text[start..].find("```").unwrap();
    let w = World::from_toml_str(&text[start..end], "worlds/README.md").unwrap();
    assert_eq!(w.name, "example");
    assert_eq!(w.obstacles.len(), 3);
    assert_eq!(w.grids.len(), 2);
    assert_eq!(w.cases.len(), 1);
}

const GOOD: &str = r#"name = "t"
[bounds]
x_min = 0.0
x_max = 10.0
y_min = 0.0
y_max = 5.0

[[grids]]
name = "g"
resolution = 0.5

[[obstacles]]
kind = "circle"
center = [5.0, 2.5]
radius = 1.0

[[cases]]
name = "c"
start = [1.0, 1.0]
goal = [9.0, 4.0]
grid = "g"
"#;

fn error_of(text: &str) -> String {
    World::from_toml_str(text, "bad.toml")
        .unwrap_err()
        .to_string()
}

#[test]
fn worlds_good_example_parses() {
    let w = World::from_toml_str(GOOD, "good.toml").unwrap();
    assert_eq!(w.cases[0].grid, "g");
}

#[test]
fn world_error_malformed_toml_names_file_and_line() {
    let e = error_of(&GOOD.replace("x_max = 10.0", "x_max = = 10.0"));
    assert!(e.starts_with("bad.toml:"), "{e}");
    assert!(e.contains("line 4"), "{e}");
}

#[test]
fn world_error_unknown_field_names_it() {
    let e = error_of(&GOOD.replace("radius = 1.0", "radius = 1.0\ncolour = \"red\""));
    assert!(e.contains("colour"), "{e}");
    assert!(e.contains("line 16"), "{e}");
}

#[test]
fn world_error_nan_and_infinite_name_line_and_field() {
    let e = error_of(&GOOD.replace("radius = 1.0", "radius = nan"));
    assert_eq!(
        e,
        "bad.toml:15: field `obstacles[0].radius` is NaN, expected a radius of at least 0.001 m"
    );
    let e = error_of(&GOOD.replace("y_max = 5.0", "y_max = inf"));
    assert!(
        e.starts_with("bad.toml:6: field `bounds.y_max` is inf"),
        "{e}"
    );
}

#[test]
fn world_error_inverted_bounds() {
    let e = error_of(&GOOD.replace("x_max = 10.0", "x_max = -1.0"));
    assert_eq!(
        e,
        "bad.toml:4: field `bounds.x_max` is -1, expected a number > bounds.x_min, at most 1e5 m beyond it"
    );
}

#[test]
fn world_error_resolution_not_positive() {
    let e = error_of(&GOOD.replace("resolution = 0.5", "resolution = 0.0"));
    assert_eq!(
        e,
        "bad.toml:10: field `grids[0].resolution` is 0, expected a cell size > 0 m"
    );
}

#[test]
fn world_error_case_outside_bounds() {
    let e = error_of(&GOOD.replace("goal = [9.0, 4.0]", "goal = [9.0, 40.0]"));
    assert!(e.starts_with("bad.toml:20: field `cases[0].goal` is (9, 40), expected a point inside the world bounds"), "{e}");
}

#[test]
fn world_error_unknown_grid_lists_known_presets() {
    let e = error_of(&GOOD.replace("grid = \"g\"", "grid = \"fine\""));
    assert!(
        e.starts_with("bad.toml:21: field `cases[0].grid` is \"fine\""),
        "{e}"
    );
    assert!(e.contains("(g)"), "{e}");
}

#[test]
fn world_error_rect_corners_inverted_and_kind_unknown() {
    let rect = GOOD.replace(
        "kind = \"circle\"\ncenter = [5.0, 2.5]\nradius = 1.0",
        "kind = \"rect\"\nmin = [5.0, 2.5]\nmax = [4.0, 3.0]",
    );
    let e = error_of(&rect);
    assert!(
        e.starts_with("bad.toml:15: field `obstacles[0].max`"),
        "{e}"
    );
    let e = error_of(&GOOD.replace("kind = \"circle\"", "kind = \"blob\""));
    assert!(
        e.contains("`obstacles[0].kind` is \"blob\", expected one of"),
        "{e}"
    );
    let e = error_of(&GOOD.replace("kind = \"circle\"", "kind = \"point\""));
    assert!(e.contains("obstacles[0]"), "{e}");
}

#[test]
fn world_error_duplicate_case_names() {
    let twice = format!(
        "{GOOD}\n[[cases]]\nname = \"c\"\nstart = [1.0, 1.0]\ngoal = [2.0, 2.0]\ngrid = \"g\"\n"
    );
    let e = error_of(&twice);
    assert!(
        e.contains("`cases[1].name` is \"c\", expected a name not used before"),
        "{e}"
    );
}

#[test]
fn world_error_robot_radius_too_large() {
    let e = error_of(&format!("{GOOD}\n[robot]\nradius = 3.0\n"));
    assert!(e.contains("`robot.radius` is 3"), "{e}");
}

#[test]
fn world_lookup_unknown_case_lists_known_ones() {
    let w = World::ds1();
    let e = w.case("nope").unwrap_err().to_string();
    assert_eq!(
        e,
        "unknown case `nope`; known: coarse-A, coarse-B, coarse-C, fine-A, fine-B, fine-C"
    );
}

#[test]
fn world_error_the_physical_truth_stays_a_robot() {
    // Each row: what the file adds, the field the error names.
    for (extra, field) in [
        ("[robot]\nmass = 1e300\n", "robot.mass"),
        ("[robot]\nmass = 0.0\n", "robot.mass"),
        ("[robot]\ninertia = 1e-30\n", "robot.inertia"),
        ("[robot]\ntrack_width = 5.0\n", "robot.track_width"),
        ("[robot]\nfriction = -1.0\n", "robot.friction"),
        (
            "[robot]\nrolling_resistance = 2.0\n",
            "robot.rolling_resistance",
        ),
        (
            "[robot]\nmotor_time_constant = nan\n",
            "robot.motor_time_constant",
        ),
        ("[robot]\nmax_speed = 20.5\n", "robot.max_speed"),
        ("[robot]\nmax_alpha = 1e9\n", "robot.max_alpha"),
        (
            "[physics]\ntruth_resolution = 1e-5\n",
            "physics.truth_resolution",
        ),
        (
            "[physics]\ntruth = \"shapes\"\ntruth_resolution = 0.1\n",
            "physics.truth_resolution",
        ),
        ("[physics]\npost_radius = 0.1\n", "physics.post_radius"),
        ("[physics]\ntruth = \"voxels\"\n", "physics.truth"),
        ("[physics]\ndt = 0.03\n", "physics.dt"),
        ("[physics_noise]\nmass = 0.5\n", "physics_noise.mass"),
        ("[physics_noise]\nslip = -0.1\n", "physics_noise.slip"),
    ] {
        let e = error_of(&format!("{GOOD}\n{extra}"));
        assert!(e.contains(&format!("`{field}`")), "{extra}: {e}");
        assert!(e.contains("bad.toml:"), "{extra}: no line in {e}");
        assert!(!e.contains("bad.toml:0:"), "{extra}: line 0 in {e}");
    }
}

#[test]
fn world_a_control_period_the_default_step_does_not_divide_is_fine() {
    let w = World::from_toml_str(&format!("{GOOD}\n[control]\nperiod = 0.05\n"), "p.toml").unwrap();
    let ratio = w.control.period / w.physics.dt;
    assert!(
        (ratio - ratio.round()).abs() < 1e-9 && w.physics.dt <= 0.02,
        "{}",
        w.physics.dt
    );
}

#[test]
fn world_built_in_code_with_absurd_limits_is_refused_by_every_job() {
    let mut w = World::ds1();
    w.robot.limits.max_speed = 0.0;
    let q =
        gridnav::study::PlanQuery::for_case(&w, "fine-A", None, gridnav::plan::CostModel::Course)
            .unwrap();
    let e = gridnav::study::plan_query(&w, &q).unwrap_err().to_string();
    assert!(e.contains("robot.max_speed is 0"), "{e}");
    let r = gridnav::study::RunQuery::for_case(&w, "fine-A", None).unwrap();
    let e = gridnav::study::run_query(&w, &r).unwrap_err().to_string();
    assert!(e.contains("robot.max_speed is 0"), "{e}");
}

#[test]
fn worlds_fields_that_mean_nothing_are_warned_about_with_their_line() {
    let ds1 = gridnav::world::DS1_TOML;
    let warnings = |text: &str| World::from_toml_str(text, "w.toml").unwrap().warnings;
    assert!(warnings(ds1).is_empty());
    let coarse = "resolution = 1.0         # m; 7 x 12 cells\ninflation = 0.0\n";
    assert!(ds1.contains(coarse));
    let shaped = ds1.replace(
        coarse,
        &format!("{coarse}inflation_shape = \"disk\"\ninflate_bounds = true\n"),
    );
    assert_eq!(
        warnings(&shaped),
        [
            "w.toml:32: field `grids[0].inflation_shape` is \"disk\" with no inflation: it has no effect",
            "w.toml:33: field `grids[0].inflate_bounds` is true with no inflation: it has no effect",
        ]
    );
    let thin = ds1.replace(
        "inflation = 0.3          # m",
        "inflation = 0.05          # m",
    );
    // An inflation under one cell side still marks the neighbours (the
    // margin is held in metres), and a world's own presets do not warn.
    assert!(warnings(&thin).is_empty(), "{:?}", warnings(&thin));
    // The binary prints each once, and goes on.
    let dir = crate::support::scratch("world-warnings");
    std::fs::write(dir.join("w.toml"), &shaped).unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_gridnav"))
        .args(["--world", "w.toml", "plan", "--case", "coarse-A"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.matches("warning: w.toml:").count(), 2, "{err}");
    assert_eq!(err.matches("inflation_shape").count(), 1, "{err}");
}
