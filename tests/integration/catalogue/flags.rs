//! Bad inputs: command-line flags of every subcommand (values out of their
//! domain, legal but absurd values bounded by the world, combinations that
//! would be silently ignored).

use super::Bad;

/// `o`, a symbolic link to nothing (elsewhere, a plain file: the row then
/// checks the file's refusal).
fn dangling_o(dir: &std::path::Path) {
    #[cfg(unix)]
    std::os::unix::fs::symlink(dir.join("nowhere"), dir.join("o")).unwrap();
    #[cfg(not(unix))]
    std::fs::write(dir.join("o"), "").unwrap();
}

#[expect(clippy::too_many_lines, reason = "a table: one row a line")]
pub fn rows() -> Vec<Bad> {
    vec![
        Bad::new(
            "an unknown case",
            &["plan", "--case", "fine-Z"],
            &["fine-Z", "fine-A"],
        ),
        // Work and memory bounded by the world.
        Bad::new(
            "an inflation of 1e308 m leaves no free cell",
            &["plan", "--case", "fine-A", "--inflation", "1e308"],
            &["inflation", "1e308", "leaves some cell free"],
        ),
        Bad::new(
            "an inflation of 1e9 m",
            &["run", "--case", "fine-A", "--inflation", "1e9"],
            &["inflation", "1000000000"],
        ),
        Bad::new(
            "a resolution coarser than half the world",
            &["plan", "--case", "fine-A", "--resolution", "1e9"],
            &["resolution", "1000000000", "at least 2 x 2 cells"],
        ),
        Bad::new(
            "a grid past the memory cap",
            &[
                "plan",
                "--case",
                "fine-A",
                "--max-cells",
                "2000000000",
                "--resolution",
                "0.0001",
            ],
            &["cells", "memory cap", "GiB"],
        ),
        Bad::new(
            "max cells above the cap",
            &["grid", "--max-cells", "200000000", "--resolution", "0.0004"],
            &["more than the cap", "coarsen the resolution"],
        ),
        Bad::new(
            "a grid past max_cells names the count, not a saturated integer",
            &["plan", "--case", "fine-A", "--resolution", "1e-9"],
            &["8.4e19 cells", "max_cells"],
        ),
        Bad::new(
            "a D* Lite grid past the memory cap",
            &[
                "plan",
                "--case",
                "fine-A",
                "--resolution",
                "0.0008",
                "--max-cells",
                "200000000",
                "--planner",
                "dstar-lite",
            ],
            &[
                "resolution",
                "dstar-lite",
                "8 GiB memory cap",
                "128 bytes a cell",
            ],
        ),
        Bad::new(
            "a D* Lite run past the memory cap",
            &[
                "run",
                "--case",
                "fine-A",
                "--resolution",
                "0.0008",
                "--max-cells",
                "200000000",
                "--planner",
                "dstar-lite",
                "--mode",
                "plan-while-drive",
            ],
            &["dstar-lite", "memory cap"],
        ),
        Bad::new(
            "a physics step of 1e-7 s",
            &["run", "--case", "fine-A", "--physics-dt", "1e-7"],
            &["physics dt", "10000 steps"],
        ),
        Bad::new(
            "4294967295 substeps",
            &["run", "--case", "fine-A", "--substeps", "4294967295"],
            &["substeps", "4294967295", "1 to 1000"],
        ),
        Bad::new(
            "a control period of 1e-7 s",
            &["run", "--case", "fine-A", "--period", "1e-7"],
            &["control period", "1e-7", "0.001 to 1 s"],
        ),
        Bad::new(
            "a control period of 100 s",
            &["run", "--case", "fine-A", "--period", "100"],
            &["control period", "100"],
        ),
        Bad::new(
            "a time limit of 1e308 s",
            &["run", "--case", "fine-A", "--time-limit", "1e308"],
            &["time limit", "1e308", "control periods"],
        ),
        Bad::new(
            "a time limit past the physics step budget",
            &[
                "run",
                "--case",
                "fine-A",
                "--time-limit",
                "90000",
                "--physics-dt",
                "0.001",
                "--period",
                "0.1",
            ],
            &["time limit", "physics steps"],
        ),
        Bad::new(
            "a sweep whose later run is refused (an inflated start under octile): no sweep/ left",
            &crate::sweep::LATE_FAILING_SWEEP,
            &["case fine-B", "start is (4.95, -0.05)", "inflated"],
        ),
        Bad::new(
            "a physics step whose budget is a float-noisy product",
            &[
                "run",
                "--case",
                "fine-A",
                "--time-limit",
                "200",
                "--physics-dt",
                "0.00001",
            ],
            &[
                "200 s and 0.00001 s",
                "a time limit of at most 100 s at this dt",
            ],
        ),
        Bad::new(
            "max steps past the walk cap",
            &[
                "plan",
                "--case",
                "fine-A",
                "--planner",
                "online-revisit",
                "--max-steps",
                "100000000000",
            ],
            &["max steps", "10000000"],
        ),
        Bad::new(
            "max steps of 0",
            &[
                "plan",
                "--case",
                "fine-A",
                "--planner",
                "online",
                "--max-steps",
                "0",
            ],
            &["max steps", "0"],
        ),
        Bad::new(
            "a goal tolerance of 1e308 m",
            &["run", "--case", "fine-A", "--goal-tolerance", "1e308"],
            &["goal_tolerance", "1e308", "a tenth of the world"],
        ),
        Bad::new(
            "a waypoint tolerance of 5 m",
            &["run", "--case", "fine-A", "--waypoint-tolerance", "5"],
            &["waypoint_tolerance", "5"],
        ),
        Bad::new(
            "kp_omega 0: the robot never turns",
            &["run", "--case", "fine-A", "--kp-omega", "0"],
            &["kp_omega", "never turns"],
        ),
        Bad::new(
            "a gain of 1e6",
            &["run", "--case", "fine-A", "--kp-v", "1e6"],
            &["kp_v", "1000"],
        ),
        Bad::new(
            "a heuristic weight of 1e300",
            &["plan", "--case", "fine-A", "--heuristic", "octile*1e300"],
            &["heuristic", "octile*1e300", "0 to 1000"],
        ),
        Bad::new(
            "an unknown heuristic",
            &["plan", "--case", "fine-A", "--heuristic", "psychic"],
            &["psychic", "octile"],
        ),
        Bad::new(
            "a negative heuristic weight",
            &["plan", "--case", "fine-A", "--heuristic", "octile*-1"],
            &["heuristic", "octile*-1"],
        ),
        // What the user typed is what runs.
        Bad::new(
            "--sensor-range on the offline planner",
            &["plan", "--case", "fine-A", "--sensor-range", "2"],
            &["sensor range", "offline", "dstar-lite or replan-astar"],
        ),
        Bad::new(
            "--sensor-range on the online planner",
            &[
                "run",
                "--case",
                "fine-A",
                "--planner",
                "online",
                "--mode",
                "plan-while-drive",
                "--sensor-range",
                "2",
            ],
            &["sensor range", "online"],
        ),
        Bad::new(
            "a sensor range of 0",
            &[
                "plan",
                "--case",
                "fine-A",
                "--planner",
                "dstar-lite",
                "--sensor-range",
                "0",
            ],
            &["sensor range", "0"],
        ),
        Bad::new(
            "--out before a subcommand",
            &["--out", "x", "plan", "--case", "fine-A"],
            &["--out x", "before the subcommand"],
        ),
        Bad::new(
            "--dynamic with a subcommand",
            &["--dynamic", "d.toml", "plan", "--case", "fine-A"],
            &["--dynamic d.toml", "main job only"],
        ),
        Bad::new(
            "--dynamic naming a world without events",
            &["--dynamic", "d.toml", "--out", "o"],
            &["d.toml", "events", "none", "[[events]]"],
        )
        .file("d.toml", gridnav::world::DS1_TOML),
        Bad::new(
            "--out naming a file",
            &["run", "--case", "fine-A", "--out", "f"],
            &["f", "is a file, expected a folder"],
        )
        .file("f", "a file"),
        Bad::new(
            "--out below a file",
            &["plan", "--case", "fine-A", "--out", "f/sub"],
            &["f", "is a file, expected a folder"],
        )
        .file("f", "a file"),
        Bad::new(
            "one target of --out is a folder: nothing is written",
            &["run", "--case", "fine-A", "--out", "o"],
            &["o/summary.csv", "is a folder"],
        )
        .prepare(|dir| std::fs::create_dir_all(dir.join("o/summary.csv")).unwrap()),
        Bad::new(
            "the main job's folder holds files of its own (no main.toml): refused, untouched",
            &["--out", "o"],
            &[
                "--out is o",
                "no main.toml of an earlier main job",
                "--force",
            ],
        )
        .prepare(|dir| std::fs::create_dir_all(dir.join("o/index.html")).unwrap()),
        Bad::new(
            "the main job's --out is a file",
            &["--out", "o"],
            &["--out is o", "it is a file"],
        )
        .file("o", "not a folder"),
        Bad::new(
            "the main job's --out is a dangling link, refused in words",
            &["--out", "o"],
            &["--out is o", "a link to something that does not exist"],
        )
        .prepare(dangling_o),
        Bad::new(
            "--force on a subcommand",
            &["--force", "grid"],
            &["--force", "drop it"],
        ),
        Bad::new(
            "a word for a whole number, refused in words",
            &["sweep", "--jobs", "abc", "--out", "o"],
            &["--jobs", "abc", "expected a whole number"],
        ),
        Bad::new(
            "a fraction for a seed",
            &["run", "--case", "fine-A", "--seed", "1.5"],
            &["--seed", "1.5", "expected a whole number"],
        ),
        Bad::new(
            "a word for a number",
            &["run", "--case", "fine-A", "--max-speed", "fast"],
            &["--max-speed", "fast", "expected a number"],
        ),
        Bad::new(
            "re-inflating the moving post at 1 mm: refused up front with the bound",
            &[
                "--world",
                "w.toml",
                "plan",
                "--case",
                "fine-C",
                "--resolution",
                "0.001",
                "--inflation",
                "0.3",
                "--cost-model",
                "octile",
                "--planner",
                "dstar-lite",
            ],
            &[
                "resolution is 0.001 m (inflation 0.3 m)",
                "1e10 cell visits",
            ],
        )
        .file("w.toml", include_str!("../../../worlds/ds1-dynamic.toml")),
        Bad::new(
            "a negative noise sigma is a value, not a flag",
            &["run", "--case", "fine-A", "--noise", "-0.1,0.2"],
            &["--noise", "-0.1,0.2", "finite and >= 0"],
        ),
        Bad::new(
            "a noise of three sigmas",
            &["run", "--case", "fine-A", "--noise", "0.1,0.2,0.3"],
            &["--noise", "0.1,0.2,0.3"],
        ),
        Bad::new(
            "a noise of NaN",
            &["run", "--case", "fine-A", "--noise", "nan,0"],
            &["--noise", "nan,0"],
        ),
        Bad::new(
            "a negative physics noise is a value, not a flag",
            &["run", "--case", "fine-A", "--physics-noise", "-0.1,0,0,0,0"],
            &["physics", "-0.1,0,0,0,0"],
        ),
        Bad::new(
            "an unknown planner",
            &["plan", "--case", "fine-A", "--planner", "teleport"],
            &["teleport", "offline"],
        ),
        Bad::new(
            "an unknown mode",
            &["run", "--case", "fine-A", "--mode", "fly"],
            &["fly", "plan-then-drive"],
        ),
        Bad::new(
            "an unknown cost model",
            &["plan", "--case", "fine-A", "--cost-model", "free"],
            &["free", "octile"],
        ),
        Bad::new(
            "an unknown truth",
            &["run", "--case", "fine-A", "--truth", "voxels"],
            &["voxels"],
        ),
        Bad::new(
            "a truth resolution of 0",
            &["run", "--case", "fine-A", "--truth-resolution", "0"],
            &["truth", "0"],
        ),
        Bad::new(
            "a max speed of 100 m/s",
            &["run", "--case", "fine-A", "--max-speed", "100"],
            &["--max-speed", "100", "20"],
        ),
        Bad::new(
            "a max accel of -1",
            &["run", "--case", "fine-A", "--max-accel", "-1"],
            &["--max-accel", "-1"],
        ),
        Bad::new(
            "a start and no goal",
            &["plan", "--start", "0,0"],
            &["--goal"],
        )
        .code(2),
        Bad::new(
            "a start outside the world",
            &["plan", "--start", "50,0", "--goal", "0,0", "--grid", "fine"],
            &["start", "(50, 0)", "bounds"],
        ),
        Bad::new(
            "a start of NaN",
            &[
                "plan", "--start", "nan,0", "--goal", "0,0", "--grid", "fine",
            ],
            &["start", "nan"],
        ),
        Bad::new(
            "neither a case nor a start",
            &["plan"],
            &["--case", "--start"],
        ),
        Bad::new(
            "an unknown grid preset",
            &["plan", "--case", "fine-A", "--grid", "medium"],
            &["medium", "coarse"],
        ),
        Bad::new(
            "a resolution of 0",
            &["grid", "--resolution", "0"],
            &["resolution", "0"],
        ),
        Bad::new(
            "a resolution of -1",
            &["grid", "--resolution", "-1"],
            &["resolution", "-1"],
        ),
        Bad::new(
            "a time limit of 0",
            &["plan", "--case", "fine-A", "--time-limit", "0"],
            &["time limit", "0"],
        ),
        Bad::new(
            "--svg without --out",
            &["plan", "--case", "fine-A", "--svg"],
            &["--svg", "--out"],
        ),
        Bad::new(
            "--png without --out",
            &["heuristics", "--png"],
            &["--png", "--out"],
        ),
        Bad::new(
            "--png before a subcommand that draws figures",
            &["--png", "run", "--case", "fine-A"],
            &[
                "--png",
                "before the subcommand",
                "after the subcommand's name",
            ],
        ),
        Bad::new(
            "--png before a subcommand without figures",
            &["--png", "scen", "a.map", "a.map.scen"],
            &["--png", "scen", "write none", "drop it"],
        ),
        Bad::new(
            "--png on grid, which draws no figure",
            &["grid", "--grid", "fine", "--png"],
            &["--png"],
        ),
        Bad::new(
            "a seed that is not a number",
            &["run", "--case", "fine-A", "--seed", "x"],
            &["--seed", "x"],
        ),
        Bad::new(
            "an unknown flag",
            &["run", "--case", "fine-A", "--colour"],
            &["--colour"],
        ),
        Bad::new("an unknown subcommand", &["fly"], &["fly"]),
        Bad::new(
            "a sensor range past 64 cells",
            &[
                "plan",
                "--case",
                "fine-A",
                "--planner",
                "dstar-lite",
                "--sensor-range",
                "20",
                "--resolution",
                "0.01",
            ],
            &["sensor range", "20 m", "64 cells"],
        ),
        Bad::new(
            "--max-steps with the offline planner",
            &["plan", "--case", "fine-A", "--max-steps", "5"],
            &["--max-steps", "offline"],
        ),
        Bad::new(
            "--world with scen",
            &["--world", "w.toml", "scen", "a.map", "a.scen"],
            &["--world", "not read"],
        ),
        Bad::new(
            "--world with plot",
            &["--world", "w.toml", "plot", "p"],
            &["--world", "not read"],
        ),
        // Sweeps, merges and tuning.
        Bad::new(
            "--jobs 0",
            &["sweep", "--out", "s", "--jobs", "0"],
            &["jobs", "0"],
        ),
        Bad::new(
            "--jobs 100000",
            &["sweep", "--out", "s", "--jobs", "100000"],
            &["jobs", "100000"],
        ),
        Bad::new(
            "a shard 0/3",
            &["sweep", "--out", "s", "--shard", "0/3"],
            &["shard", "0/3"],
        ),
        Bad::new(
            "a shard 4/3",
            &["sweep", "--out", "s", "--shard", "4/3"],
            &["shard", "4/3"],
        ),
        Bad::new(
            "an inverted seed range",
            &["sweep", "--out", "s", "--seeds", "9..3"],
            &["seeds", "9..3"],
        ),
        Bad::new(
            "a seed range of 10^12 runs",
            &["sweep", "--out", "s", "--seeds", "1..1000000000000"],
            &["seeds", "1..1000000000000"],
        ),
        Bad::new(
            "a sweep resolution of 0",
            &["sweep", "--out", "s", "--resolutions", "0"],
            &["resolution", "0"],
        ),
        Bad::new(
            "a sweep case that does not exist",
            &["sweep", "--out", "s", "--cases", "fine-Z"],
            &["fine-Z"],
        ),
        Bad::new(
            "a sweep value given twice",
            &["sweep", "--out", "s", "--resolutions", "0.5,0.5"],
            &["resolutions", "0.5"],
        ),
        Bad::new(
            "a resume of a folder that is no sweep",
            &["sweep", "--resume", "d"],
            &["d/sweep.toml"],
        )
        .prepare(|dir| std::fs::create_dir_all(dir.join("d")).unwrap()),
        Bad::new(
            "a merge of no shard folder",
            &["merge", "m", "nope"],
            &["nope"],
        ),
        Bad::new(
            "a tune gain of NaN",
            &["tune", "--kp-v", "nan"],
            &["kp_v", "NaN"],
        ),
        Bad::new(
            "a tune gain of 0 for kp_omega",
            &["tune", "--kp-omega", "0"],
            &["kp_omega", "never turns"],
        ),
    ]
}
