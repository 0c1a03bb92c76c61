//! A sweep's figures and page: outcome counts in `aggregate.csv` that sum
//! to the runs.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use crate::support::{csv_rows, scratch};

fn gridnav(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gridnav"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn ok(args: &[&str], dir: &Path) -> String {
    let o = gridnav(args, dir);
    assert!(
        o.status.success(),
        "gridnav {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The resolutions of [`real_sweep`], as the axis labels print them.
const RESOLUTIONS: [&str; 5] = ["1", "0.5", "0.25", "0.1", "0.05"];

/// A small real sweep (two cases, five resolutions, two seeds, two
/// inflations, one of them below the robot's 0.04 m radius) run once for
/// the tests of this file: its folder and what it printed.
fn real_sweep() -> &'static (PathBuf, String) {
    static SWEEP: OnceLock<(PathBuf, String)> = OnceLock::new();
    SWEEP.get_or_init(|| {
        let dir = scratch("sweep-figures-real");
        let text = ok(
            &[
                "sweep",
                "--cases",
                "fine-A,coarse-B",
                "--resolutions",
                &RESOLUTIONS.join(","),
                "--inflations",
                "0.02,0.3",
                "--seeds",
                "1..2",
                "--model",
                "physics",
                "--no-timing",
                "--out",
                "s",
            ],
            &dir,
        );
        (dir.join("s"), text)
    })
}

#[test]
fn aggregate_outcome_counts_sum_to_the_runs_of_each_group() {
    let (dir, _) = real_sweep();
    let text = std::fs::read_to_string(dir.join("aggregate.csv")).unwrap();
    assert!(
        text.starts_with(
            "resolution,case,inflation,planner,heuristic,mode,controller,noise,physics_noise,runs,successes,reached,collided,stuck,timeout,no_path,success_rate,"
        ),
        "{}",
        text.lines().next().unwrap()
    );
    let runs = csv_rows(&dir.join("runs.csv"));
    let agg = csv_rows(&dir.join("aggregate.csv"));
    assert_eq!(
        agg.len(),
        2 * 5 * 2,
        "a row per case, resolution, inflation"
    );
    let n = |r: &HashMap<String, String>, k: &str| r[k].parse::<usize>().unwrap();
    for a in &agg {
        let counts = ["reached", "collided", "stuck", "timeout", "no_path"].map(|k| n(a, k));
        assert_eq!(counts.iter().sum::<usize>(), n(a, "runs"), "{a:?}");
        assert!(n(a, "successes") <= n(a, "reached"), "{a:?}");
        // Counted from the runs themselves.
        let mine: Vec<_> = runs
            .iter()
            .filter(|r| {
                r["case"] == a["case"]
                    && r["inflation"] == a["inflation"]
                    && r["resolution"].parse::<f64>().unwrap().to_bits()
                        == a["resolution"].parse::<f64>().unwrap().to_bits()
            })
            .collect();
        assert_eq!(mine.len(), n(a, "runs"));
        for (k, outcome) in ["reached", "collided", "stuck", "timeout", "no-path"]
            .iter()
            .enumerate()
        {
            let c = mine.iter().filter(|r| r["outcome"] == *outcome).count();
            assert_eq!(c, counts[k], "{outcome} of {a:?}");
        }
    }
}
