//! `--json`: `summary.json` beside a plan's and a run's `summary.csv`, and
//! `aggregate.json` beside a sweep's `aggregate.csv` (recorded in its
//! manifest: a merge and a resume write it again), each the same rows as
//! the CSV, read here field by field.

use std::path::Path;

use crate::support::{csv_rows, scratch};
use crate::sweep::{gridnav, ok};

/// The JSON file's rows against the CSV's: the same keys in the same
/// order, each value the CSV's text (numbers as numbers, empty as null).
fn same_rows(csv: &Path, json: &Path) {
    let rows = csv_rows(csv);
    let text = std::fs::read_to_string(json).unwrap();
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    let array = value.as_array().expect("an array of rows");
    assert_eq!(array.len(), rows.len(), "{}", json.display());
    let head = std::fs::read_to_string(csv).unwrap();
    let head: Vec<&str> = head.lines().next().unwrap().split(',').collect();
    for (row, object) in rows.iter().zip(array) {
        let object = object.as_object().unwrap();
        let keys: Vec<&str> = object.keys().map(String::as_str).collect();
        assert_eq!(keys, head, "{}", json.display());
        for (k, v) in object {
            let want = &row[k.as_str()];
            match v {
                serde_json::Value::Null => assert!(want.is_empty(), "{k}: {want}"),
                serde_json::Value::Number(n) => {
                    let x: f64 = want.parse().unwrap();
                    assert!((n.as_f64().unwrap() - x).abs() <= 1e-12 * x.abs(), "{k}");
                }
                serde_json::Value::Bool(b) => assert_eq!(b.to_string(), *want, "{k}"),
                serde_json::Value::String(s) => assert_eq!(s, want, "{k}"),
                other => panic!("{k}: {other}"),
            }
        }
    }
}

#[test]
fn plan_run_and_sweep_write_their_rows_as_json_too() {
    let dir = scratch("json");
    ok(&["plan", "--case", "fine-A", "--out", "p", "--json"], &dir);
    same_rows(&dir.join("p/summary.csv"), &dir.join("p/summary.json"));
    ok(
        &[
            "--no-timing",
            "run",
            "--case",
            "coarse-B",
            "--out",
            "r",
            "--json",
        ],
        &dir,
    );
    same_rows(&dir.join("r/summary.csv"), &dir.join("r/summary.json"));
    let o = gridnav(&["plan", "--case", "fine-A", "--json"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--out"));
    let axes = [
        "--cases",
        "fine-A,coarse-B",
        "--seeds",
        "1..2",
        "--model",
        "physics",
        "--no-timing",
        "--json",
    ];
    let mut all = vec!["sweep", "--out", "all"];
    all.extend(axes);
    ok(&all, &dir);
    same_rows(
        &dir.join("all/aggregate.csv"),
        &dir.join("all/aggregate.json"),
    );
    for i in 1..=2 {
        let (shard, out) = (format!("{i}/2"), format!("part{i}"));
        let mut args = vec!["sweep", "--out", &out, "--shard", &shard];
        args.extend(axes);
        ok(&args, &dir);
    }
    // The merge writes it as the shards' manifests record it.
    ok(&["merge", "merged", "part1", "part2"], &dir);
    for f in ["aggregate.json", "sweep.toml", "aggregate.csv"] {
        assert_eq!(
            std::fs::read(dir.join("all").join(f)).unwrap(),
            std::fs::read(dir.join("merged").join(f)).unwrap(),
            "{f}"
        );
    }
    // A resume writes it again.
    std::fs::remove_file(dir.join("all/aggregate.json")).unwrap();
    ok(&["sweep", "--resume", "all"], &dir);
    assert!(dir.join("all/aggregate.json").is_file());
}
