//! `gridnav sweep` and `gridnav merge` end to end: the product of the
//! axes, files independent of the thread count, shards merged into the
//! unsharded files, a killed sweep resumed into the uninterrupted one, bad
//! specs refused, and a row re-run alone reproducing itself.

use std::path::Path;
use std::process::{Command, Output};

use crate::support::{csv_rows, root, scratch};

pub(crate) fn gridnav(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gridnav"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

pub(crate) fn ok(args: &[&str], dir: &Path) -> String {
    let o = gridnav(args, dir);
    assert!(
        o.status.success(),
        "gridnav {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A sweep folder's files (its figures too) with their bytes, by name.
pub(crate) fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = [
        "sweep.toml",
        "world.toml",
        "runs.csv",
        "aggregate.csv",
        "sweep.html",
    ]
    .iter()
    .map(|f| (f.to_string(), std::fs::read(dir.join(f)).unwrap()))
    .collect();
    let mut figures: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("figure-"))
        .collect();
    figures.sort();
    assert!(!figures.is_empty(), "{} has no figure-N.svg", dir.display());
    out.extend(figures.into_iter().map(|n| {
        let bytes = std::fs::read(dir.join(&n)).unwrap();
        (n, bytes)
    }));
    out
}

/// A 2 x 2 x 2 sweep: two cases, two resolutions, two seeds.
const SMALL: [&str; 8] = [
    "--cases",
    "fine-A,coarse-B",
    "--resolutions",
    "0.5,0.25",
    "--seeds",
    "3..4",
    "--no-timing",
    "--model=physics",
];

#[test]
fn sweep_rows_are_the_product_of_the_axes_in_order() {
    let dir = scratch("sweep-small");
    let mut args = vec!["sweep", "--out", "s"];
    args.extend(SMALL);
    ok(&args, &dir);
    let rows = csv_rows(&dir.join("s/runs.csv"));
    assert_eq!(rows.len(), 8);
    let mut want = Vec::new();
    for case in ["fine-A", "coarse-B"] {
        for res in ["0.5", "0.25"] {
            for seed in ["3", "4"] {
                want.push((case, res, seed));
            }
        }
    }
    for (i, (r, w)) in rows.iter().zip(&want).enumerate() {
        assert_eq!(r["run"], i.to_string());
        assert_eq!(
            (
                r["case"].as_str(),
                r["resolution"].as_str(),
                r["seed"].as_str()
            ),
            *w
        );
        assert_eq!(r["model"], "physics");
        assert!(
            r["command"].starts_with("gridnav run --case "),
            "{}",
            r["command"]
        );
    }
    // Aggregated per resolution and case (both vary), seeds pooled.
    let agg = csv_rows(&dir.join("s/aggregate.csv"));
    assert_eq!(agg.len(), 4);
    assert!(
        agg.iter()
            .all(|a| a["runs"] == "2" && a["planner"] == "all")
    );
    // Different seeds drive different truths.
    assert_ne!(rows[0]["path_length"], rows[1]["path_length"]);
    // The page: the success rate, each metric and the scatter, every one an
    // SVG with a line a group (the two cases).
    let page = std::fs::read_to_string(dir.join("s/sweep.html")).unwrap();
    assert!(page.starts_with("<!DOCTYPE html>") && !page.contains("<script"));
    assert!(page.matches("<svg").count() >= 8, "figures");
    for label in [
        "success rate",
        "time to goal",
        "planning effort against time to goal",
    ] {
        assert!(page.contains(label), "{label}");
    }
    assert!(page.contains("fine-A") && page.contains("coarse-B"));
}

#[test]
fn sweep_files_do_not_depend_on_the_thread_count() {
    let dir = scratch("sweep-jobs");
    for (out, jobs) in [("j1", "1"), ("j2", "2")] {
        let mut args = vec!["sweep", "--out", out, "--jobs", jobs];
        args.extend(SMALL);
        ok(&args, &dir);
    }
    assert_eq!(files(&dir.join("j1")), files(&dir.join("j2")));
}

#[test]
fn three_shards_merged_are_the_unsharded_sweep() {
    let dir = scratch("sweep-shards");
    let mut args = vec!["sweep", "--out", "all"];
    args.extend(SMALL);
    ok(&args, &dir);
    for i in 1..=3 {
        let shard = format!("{i}/3");
        let out = format!("part{i}");
        let mut args = vec!["sweep", "--out", &out, "--shard", &shard];
        args.extend(SMALL);
        ok(&args, &dir);
    }
    // Given in any order.
    ok(&["merge", "merged", "part3", "part1", "part2"], &dir);
    assert_eq!(files(&dir.join("all")), files(&dir.join("merged")));
    // A scheduler's retry: the same merge again is a no-op that passes, and
    // a merge killed half way, merged again, ends the same; never appended.
    ok(&["merge", "merged", "part1", "part2", "part3"], &dir);
    assert_eq!(files(&dir.join("all")), files(&dir.join("merged")));
    let runs = dir.join("merged/runs.csv");
    let text = std::fs::read_to_string(&runs).unwrap();
    let half = text.lines().take(4).collect::<Vec<_>>().join("\n") + "\n";
    std::fs::write(&runs, half).unwrap();
    std::fs::remove_file(dir.join("merged/aggregate.csv")).unwrap();
    ok(&["merge", "merged", "part1", "part2", "part3"], &dir);
    assert_eq!(files(&dir.join("all")), files(&dir.join("merged")));
    // Into the unsharded sweep's own folder: the same files.
    ok(&["merge", "all", "part1", "part2", "part3"], &dir);
    assert_eq!(files(&dir.join("all")), files(&dir.join("merged")));
    // Into one of its own shards: refused, the shard intact.
    let part1 = everything(&dir.join("part1"));
    let o = gridnav(&["merge", "part1", "part1", "part2", "part3"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("other than the shard folders"));
    assert_eq!(everything(&dir.join("part1")), part1);
    // A missing, a duplicate, or another sweep's shard is refused.
    for bad in [
        vec!["merge", "m2", "part1", "part2"],
        vec!["merge", "m3", "part1", "part1", "part2"],
    ] {
        let o = gridnav(&bad, &dir);
        assert_eq!(o.status.code(), Some(2), "{bad:?}");
    }
    let mut other = vec![
        "sweep", "--out", "other", "--shard", "3/3", "--seeds", "1..2",
    ];
    other.extend(&SMALL[..4]);
    other.push("--no-timing");
    ok(&other, &dir);
    // A shard with no runs still writes the columns, and merges.
    let mut args = vec!["sweep", "--out", "empty9", "--shard", "9/9"];
    args.extend(SMALL);
    ok(&args, &dir);
    let header = std::fs::read_to_string(dir.join("empty9/runs.csv")).unwrap();
    assert!(header.starts_with("run,world,case,") && header.lines().count() == 1);
    let o = gridnav(&["merge", "m4", "part1", "part2", "other"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("same sweep"));
    // A folder of a different sweep is refused without --force, replaced
    // with it.
    let o = gridnav(&["merge", "empty9", "part1", "part2", "part3"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--force"));
    ok(
        &["merge", "empty9", "part1", "part2", "part3", "--force"],
        &dir,
    );
    assert_eq!(files(&dir.join("all")), files(&dir.join("empty9")));
}

#[test]
fn one_writer_at_a_time_the_second_is_refused_naming_the_holder() {
    let dir = scratch("sweep-lock");
    let mut args = vec!["sweep", "--out", "solo"];
    args.extend(SMALL);
    ok(&args, &dir);
    // Another process (this test) holds the lock of folder `busy`, as a
    // running sweep does.
    std::fs::create_dir_all(dir.join("busy")).unwrap();
    let mut lock = std::fs::OpenOptions::new()
        .create(true)
        .truncate(true)
        .write(true)
        .open(dir.join("busy/sweep.lock"))
        .unwrap();
    lock.try_lock().unwrap();
    std::io::Write::write_all(
        &mut lock,
        b"host testhost, pid 4242, command: gridnav sweep\n",
    )
    .unwrap();
    let mut busy = vec!["sweep", "--out", "busy"];
    busy.extend(SMALL);
    for attempt in [busy.clone(), vec!["merge", "busy", "solo"]] {
        let o = gridnav(&attempt, &dir);
        assert_eq!(o.status.code(), Some(2), "{attempt:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("held by host testhost, pid 4242, command: gridnav sweep"),
            "{attempt:?}: {err}"
        );
        // Refused at once: nothing written beside the lock.
        let names: Vec<_> = std::fs::read_dir(dir.join("busy"))
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["sweep.lock"], "{attempt:?}");
    }
    // Released (its process ended): the sweep runs, and its files are the
    // solo sweep's; the lock file records the last writer.
    drop(lock);
    ok(&busy, &dir);
    assert_eq!(files(&dir.join("solo")), files(&dir.join("busy")));
    let holder = std::fs::read_to_string(dir.join("busy/sweep.lock")).unwrap();
    assert!(
        holder.starts_with("host ")
            && holder.contains("pid ")
            && holder.contains("sweep --out busy")
    );
    // A sweep refused for another reason leaves no lock file behind in a
    // folder that had none.
    std::fs::create_dir_all(dir.join("notes")).unwrap();
    std::fs::write(dir.join("notes/readme.txt"), "mine").unwrap();
    let mut into_notes = vec!["sweep", "--out", "notes"];
    into_notes.extend(SMALL);
    assert_eq!(gridnav(&into_notes, &dir).status.code(), Some(2));
    assert!(!dir.join("notes/sweep.lock").exists());
}

#[test]
fn a_killed_sweep_resumed_ends_as_an_uninterrupted_one() {
    let dir = scratch("sweep-resume");
    let axes = [
        "--cases",
        "fine-A",
        "--seeds",
        "1..40",
        "--modes",
        "plan-then-drive,plan-while-drive",
        "--no-timing",
        "--jobs",
        "1",
    ];
    let mut args = vec!["sweep", "--out", "whole"];
    args.extend(axes);
    ok(&args, &dir);
    // The same sweep, killed once it has written some rows.
    let mut args = vec!["sweep", "--out", "cut"];
    args.extend(axes);
    let mut child = Command::new(env!("CARGO_BIN_EXE_gridnav"))
        .args(&args)
        .current_dir(&dir)
        .spawn()
        .unwrap();
    let runs = dir.join("cut/runs.csv");
    let t0 = std::time::Instant::now();
    loop {
        let lines = std::fs::read_to_string(&runs).map_or(0, |t| t.lines().count());
        if lines > 10 || t0.elapsed().as_secs() > 60 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let text = std::fs::read_to_string(&runs).unwrap();
    if text.lines().count() >= 81 {
        // On a loaded machine the sweep may finish before the kill: cut
        // it as the kill would have.
        let keep: Vec<&str> = text.lines().take(12).collect();
        std::fs::write(&runs, keep.join("\n") + "\n").unwrap();
    }
    // A torn last line, as a kill mid-write leaves.
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(&runs)
        .unwrap();
    std::io::Write::write_all(&mut f, b"99,ds1,fine-A,cu").unwrap();
    drop(f);
    // A different sweep into the folder is refused; resuming finishes it.
    let o = gridnav(&["sweep", "--out", "cut", "--seeds", "1..3"], &dir);
    assert_eq!(o.status.code(), Some(2));
    ok(&["sweep", "--resume", "cut"], &dir);
    assert_eq!(files(&dir.join("whole")), files(&dir.join("cut")));
}

#[test]
fn bad_specs_are_refused_naming_what_is_wrong() {
    let dir = scratch("sweep-bad");
    for (spec, message) in [
        ("planners = [\"offline\"]\ncolour = 3\n", "colour"),
        ("planners = []\n", "planners"),
        ("planners = [\"teleport\"]\n", "teleport"),
        ("resolutions = [0.0]\n", "resolutions"),
        ("seeds = \"9..3\"\n", "seeds"),
        ("cases = [\"fine-Z\"]\n", "fine-Z"),
        ("physics_noise = [\"loud\"]\n", "loud"),
        ("seeds = 7\n", "a range \"A..B\" or a list of seeds"),
        ("seeds = []\n", "seeds"),
        ("kp_omega = [0.0]\n", "kp_omega"),
        ("kp_v = [1e6]\n", "at most 1000"),
    ] {
        std::fs::write(dir.join("spec.toml"), spec).unwrap();
        let o = gridnav(&["sweep", "--spec", "spec.toml", "--out", "x"], &dir);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{spec}: {err}");
        assert!(err.contains(message), "{spec}: {err}");
        assert!(!dir.join("x").exists(), "{spec}: left a folder");
    }
}

#[test]
fn a_rows_command_reproduces_the_row() {
    let dir = scratch("sweep-rerun");
    let mut args = vec![
        "sweep",
        "--out",
        "s",
        "--planners",
        "online",
        "--modes",
        "plan-while-drive",
    ];
    args.extend(SMALL);
    ok(&args, &dir);
    let rows = csv_rows(&dir.join("s/runs.csv"));
    for row in [&rows[1], &rows[6]] {
        let words: Vec<&str> = row["command"].split_whitespace().skip(1).collect();
        let mut words = words.clone();
        words.extend(["--out", "again", "--no-timing"]);
        ok(&words, &dir);
        let again = &csv_rows(&dir.join("again/summary.csv"))[0];
        for key in [
            "outcome",
            "time_to_goal",
            "path_length",
            "collisions",
            "min_clearance",
            "cross_track_rms",
        ] {
            assert_eq!(again[key], row[key], "{key} of {}", row["command"]);
        }
        std::fs::remove_dir_all(dir.join("again")).unwrap();
    }
}

#[test]
fn the_pages_command_reproduces_the_sweep() {
    // Every key given, the settings included: the command on the page
    // (made from the table of keys) must give the same runs.
    let dir = scratch("sweep-reproduce");
    let spec = "cases = [\"fine-A\"]\nresolutions = [0.5]\ninflations = [0.25]\n\
        inflation_shape = \"disk\"\nplanners = [\"offline\"]\nheuristics = [\"euclidean\"]\n\
        modes = [\"plan-then-drive\"]\ncontrollers = [\"pi\"]\nkp_v = [1.5]\nki_v = [0.1]\n\
        kp_omega = [4.0]\nki_omega = [0.0]\nnoise = [\"none\"]\nphysics_noise = [\"none\"]\n\
        seeds = [2]\nmodel = \"physics\"\ncost_model = \"octile\"\n";
    std::fs::write(dir.join("spec.toml"), spec).unwrap();
    ok(
        &["--no-timing", "sweep", "--spec", "spec.toml", "--out", "a"],
        &dir,
    );
    let page = std::fs::read_to_string(dir.join("a/sweep.html")).unwrap();
    let from = page.find("with: gridnav ").unwrap() + "with: gridnav ".len();
    let command = &page[from..from + page[from..].find(" --out DIR").unwrap()];
    for key in [
        "--inflation-shape disk",
        "--cost-model octile",
        "--ki-v 0.1",
    ] {
        assert!(command.contains(key), "{key} in {command}");
    }
    let mut words: Vec<&str> = command.split_whitespace().collect();
    words.extend(["--out", "b"]);
    ok(&words, &dir);
    let runs = |d: &str| std::fs::read(dir.join(d).join("runs.csv")).unwrap();
    assert_eq!(runs("a"), runs("b"));
}

#[test]
fn the_readme_sweep_spec_parses() {
    let text = std::fs::read_to_string(root().join("docs/cli.md")).unwrap();
    let start = text
        .find("```toml\n# a sweep spec")
        .expect("docs/cli.md has the sweep spec example");
    let body = &text[start + "```toml\n".len()..];
    let spec = &body[..body.find("```").unwrap()];
    let shipped =
        std::fs::read_to_string(root().join("worlds/sweeps/ds1-resolution.toml")).unwrap();
    assert_eq!(spec, shipped, "the README shows the shipped spec");
    let file = gridnav::study::sweep::SweepFile::parse(spec, "README.md").unwrap();
    let s = file.resolve(&gridnav::World::ds1()).unwrap();
    assert!(s.len() > 1);
}

#[test]
fn tune_ranks_gains_by_success_then_time_then_tracking() {
    let dir = scratch("tune");
    let text = ok(
        &[
            "tune",
            "--cases",
            "fine-A,coarse-B",
            "--seeds",
            "1..2",
            "--kp-v",
            "0.3,1.5",
            "--ki-v",
            "0.2",
            "--kp-omega",
            "1,4",
            "--ki-omega",
            "0.2",
            "--out",
            "t",
        ],
        &dir,
    );
    assert!(
        text.contains("tuned 4 gain settings over 16 runs"),
        "{text}"
    );
    let rows = csv_rows(&dir.join("t/tune.csv"));
    assert_eq!(rows.len(), 4);
    let key = |r: &std::collections::HashMap<String, String>| {
        (
            -r["success_rate"].parse::<f64>().unwrap(),
            r["time_to_goal_median"]
                .parse::<f64>()
                .unwrap_or(f64::INFINITY),
            r["cross_track_rms_median"].parse::<f64>().unwrap(),
        )
    };
    for w in rows.windows(2) {
        assert!(key(&w[0]) <= key(&w[1]), "{:?} before {:?}", w[0], w[1]);
        assert_eq!(w[0]["runs"], "4");
    }
    // A slow distance gain is not the best.
    assert_ne!(rows[0]["kp_v"], "0.3", "{:?}", rows[0]);
    // At any setting: resolutions, planners and modes as lists, every
    // gain setting scored over all of them.
    let text = ok(
        &[
            "tune",
            "--cases",
            "fine-A",
            "--seeds",
            "1",
            "--resolutions",
            "0.5,0.25",
            "--planners",
            "offline,dstar-lite",
            "--modes",
            "plan-then-drive,plan-while-drive",
            "--kp-v",
            "1,1.5",
            "--ki-v",
            "0",
            "--kp-omega",
            "4",
            "--ki-omega",
            "0",
            "--out",
            "t2",
        ],
        &dir,
    );
    assert!(
        text.contains("tuned 2 gain settings over 16 runs"),
        "{text}"
    );
    let rows = csv_rows(&dir.join("t2/tune.csv"));
    assert!(
        rows.len() == 2 && rows.iter().all(|r| r["runs"] == "8"),
        "{rows:?}"
    );
    let o = gridnav(&["tune", "--planners", "teleport"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("teleport"));
}

#[test]
fn a_sweep_folder_that_was_edited_or_misused_is_refused() {
    let dir = scratch("sweep-misuse");
    let axes = [
        "--cases",
        "fine-A",
        "--seeds",
        "1..6",
        "--no-timing",
        "--jobs",
        "1",
    ];
    let mut args = vec!["sweep", "--out", "s"];
    args.extend(axes);
    ok(&args, &dir);
    let runs = dir.join("s/runs.csv");
    let text = std::fs::read_to_string(&runs).unwrap();
    // Rows deleted from the middle: resume names the line, runs nothing.
    let lines: Vec<&str> = text.lines().collect();
    let cut: Vec<&str> = lines
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != 2)
        .map(|(_, l)| *l)
        .collect();
    std::fs::write(&runs, cut.join("\n") + "\n").unwrap();
    let o = gridnav(&["sweep", "--resume", "s"], &dir);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("runs.csv:3") && err.contains("run 1"), "{err}");
    // Axis flags with --resume, --jobs 0, a value twice: refused, no folder.
    for bad in [
        vec!["sweep", "--resume", "s", "--seeds", "1..9"],
        vec!["sweep", "--out", "j0", "--jobs", "0", "--cases", "fine-A"],
        vec!["sweep", "--out", "d2", "--seeds", "1,1"],
        vec!["sweep", "--out", "r9", "--resolutions", "1e9"],
    ] {
        let o = gridnav(&bad, &dir);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{bad:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    for d in ["j0", "d2", "r9"] {
        assert!(!dir.join(d).exists(), "{d} left behind");
    }
    // merge will not write over another sweep's folder without --force.
    let mut p1 = vec!["sweep", "--out", "p1", "--shard", "1/1"];
    p1.extend(axes);
    ok(&p1, &dir);
    let mut other = vec!["sweep", "--out", "o", "--seeds", "1..2", "--no-timing"];
    other.extend(["--cases", "fine-A"]);
    ok(&other, &dir);
    assert_eq!(gridnav(&["merge", "o", "p1"], &dir).status.code(), Some(2));
    ok(&["merge", "o", "p1", "--force"], &dir);
}

#[test]
fn a_sweep_of_a_world_file_resumes_on_that_world() {
    let dir = scratch("sweep-world");
    std::fs::copy(root().join("worlds/corridor.toml"), dir.join("corr.toml")).unwrap();
    ok(
        &[
            "--world",
            "corr.toml",
            "sweep",
            "--seeds",
            "1..2",
            "--out",
            "w",
            "--no-timing",
        ],
        &dir,
    );
    let before = files(&dir.join("w"));
    ok(&["sweep", "--resume", "w"], &dir);
    assert_eq!(before, files(&dir.join("w")));
}

/// A sweep whose runs of fine-A pass and whose later run of fine-B is
/// refused (its start is inflated under octile), after rows were written.
pub const LATE_FAILING_SWEEP: [&str; 10] = [
    "sweep",
    "--cases",
    "fine-A,fine-B",
    "--cost-model",
    "octile",
    "--inflations",
    "0,0.6",
    "--no-timing",
    "--jobs",
    "1",
];

/// Every entry of `dir` with its bytes (a folder as none), by name.
fn everything(dir: &Path) -> Vec<(String, Option<Vec<u8>>)> {
    // The lock file records its last writer: no part of the comparison.
    let mut out: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter(|e| e.as_ref().map_or(true, |e| e.file_name() != "sweep.lock"))
        .map(|e| {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).ok())
        })
        .collect();
    out.sort();
    out
}

#[test]
fn a_force_after_a_killed_force_leaves_no_replaced_files() {
    let dir = scratch("sweep-replaced");
    let mut solo = vec!["sweep", "--out", "solo"];
    solo.extend(SMALL);
    ok(&solo, &dir);
    let mut first = vec![
        "sweep", "--out", "t", "--cases", "fine-A", "--seeds", "1..2",
    ];
    first.push("--no-timing");
    ok(&first, &dir);
    // As a --force sweep killed early leaves the folder: the first sweep's
    // files moved aside as NAME.replaced, a partial runs.csv of its own.
    for f in ["aggregate.csv", "sweep.html"] {
        std::fs::rename(
            dir.join("t").join(f),
            dir.join("t").join(format!("{f}.replaced")),
        )
        .unwrap();
    }
    let left = everything(&dir.join("t"));
    // A --force that fails puts every file back, the leftovers too.
    let mut failing = LATE_FAILING_SWEEP.to_vec();
    failing.extend(["--out", "t", "--force"]);
    assert_eq!(gridnav(&failing, &dir).status.code(), Some(2));
    assert_eq!(everything(&dir.join("t")), left);
    // One that succeeds leaves the new sweep's files and no *.replaced.
    let mut again = vec!["sweep", "--out", "t", "--force"];
    again.extend(SMALL);
    ok(&again, &dir);
    let names: Vec<String> = everything(&dir.join("t"))
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    assert!(names.iter().all(|n| !n.contains(".replaced")), "{names:?}");
    assert_eq!(files(&dir.join("solo")), files(&dir.join("t")));
}

#[test]
fn a_sweep_or_merge_that_fails_late_leaves_the_folder_as_it_was() {
    let dir = scratch("sweep-late");
    let one = [
        "--cases",
        "fine-A",
        "--seeds",
        "1..2",
        "--no-timing",
        "--jobs",
        "1",
    ];
    let mut args = vec!["sweep", "--out", "s"];
    args.extend(one);
    ok(&args, &dir);
    let before = everything(&dir.join("s"));
    // Runs of fine-A pass, a later run of fine-B is refused (its start is
    // inflated under octile): after it wrote rows.
    for out in [&["--out", "s", "--force"][..], &["--out", "new"][..]] {
        let mut args = LATE_FAILING_SWEEP.to_vec();
        args.extend(out);
        let o = gridnav(&args, &dir);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("fine-B"), "{err}");
    }
    assert_eq!(everything(&dir.join("s")), before);
    assert!(!dir.join("new").exists());
    // Into a folder of the user's, empty: left empty, no lock file.
    std::fs::create_dir_all(dir.join("mine")).unwrap();
    let mut args = LATE_FAILING_SWEEP.to_vec();
    args.extend(["--out", "mine"]);
    assert_eq!(gridnav(&args, &dir).status.code(), Some(2));
    assert!(everything(&dir.join("mine")).is_empty() && !dir.join("mine/sweep.lock").exists());
    // merge --force into a sweep folder it cannot finish: refused before
    // anything changed.
    let mut p1 = vec!["sweep", "--out", "p1", "--shard", "1/1"];
    p1.extend(one);
    ok(&p1, &dir);
    std::fs::create_dir(dir.join("s/sweep.html.d")).unwrap();
    std::fs::rename(dir.join("s/sweep.html"), dir.join("s/sweep.html.f")).unwrap();
    std::fs::rename(dir.join("s/sweep.html.d"), dir.join("s/sweep.html")).unwrap();
    let listing = everything(&dir.join("s"));
    let o = gridnav(&["merge", "s", "p1", "--force"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is a folder"));
    assert_eq!(everything(&dir.join("s")), listing);
}

#[test]
fn a_kinematic_sweep_reports_no_success_rate_rather_than_zero() {
    // The kinematic model alone cannot tell a collision: its runs' success
    // is empty, and so is their group's rate (not 0 %).
    let dir = scratch("sweep-kinematic-rate");
    let out = ok(
        &[
            "sweep",
            "--cases",
            "fine-A",
            "--seeds",
            "1..3",
            "--model",
            "kinematic",
            "--out",
            "k",
        ],
        &dir,
    );
    assert!(out.contains("n/a (no physics)"), "{out}");
    let agg = csv_rows(&dir.join("k/aggregate.csv"));
    assert_eq!(agg.len(), 1);
    assert_eq!(agg[0]["reached"], "3");
    for c in ["success_rate", "success_low", "success_high"] {
        assert_eq!(agg[0][c], "", "{c}");
    }
    // Read back: plot redraws the folder.
    ok(&["plot", "k"], &dir);
    // With physics, judged: a rate.
    ok(
        &[
            "sweep", "--cases", "fine-A", "--seeds", "1..2", "--out", "p",
        ],
        &dir,
    );
    let agg = csv_rows(&dir.join("p/aggregate.csv"));
    assert_eq!(agg[0]["success_rate"], "1");
}
