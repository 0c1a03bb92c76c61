//! A sweep folder carries its world and checks what it holds: a custom
//! world's shards merged and resumed from another folder without
//! `--world`, a spec naming its world, a `--world` of other bytes refused,
//! every row's `row_check`, each manifest field named when changed, a
//! folder of the earlier format refused with advice, and two sweeps racing
//! for one folder.

use std::path::Path;

use crate::support::{root, scratch};
use crate::sweep::{files, gridnav, ok};

/// The error of a command that must exit 2.
fn refused(args: &[&str], dir: &Path) -> String {
    let o = gridnav(args, dir);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    err
}

const AXES: [&str; 6] = [
    "--seeds",
    "1..3",
    "--no-timing",
    "--model",
    "physics",
    "--jobs=1",
];

#[test]
fn a_custom_world_sweep_is_merged_and_resumed_from_another_folder() {
    let dir = scratch("sweep-carries");
    let lab = dir.join("lab");
    std::fs::create_dir_all(&lab).unwrap();
    std::fs::copy(root().join("worlds/corridor.toml"), lab.join("lab.toml")).unwrap();
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    // The whole sweep and its two shards, run in lab/ on lab.toml.
    let run = |out: &str, shard: Option<&str>| {
        let mut args = vec!["--world", "lab.toml", "sweep", "--out", out];
        args.extend(AXES);
        if let Some(s) = shard {
            args.extend(["--shard", s]);
        }
        ok(&args, &lab);
    };
    run("all", None);
    run("p1", Some("1/2"));
    run("p2", Some("2/2"));
    let source = std::fs::read(lab.join("lab.toml")).unwrap();
    assert_eq!(std::fs::read(lab.join("p1/world.toml")).unwrap(), source);
    // The world file goes; the folders carry it.
    std::fs::rename(lab.join("lab.toml"), lab.join("gone.toml")).unwrap();
    // The shard folders by absolute path (as a scheduler names them).
    let (p1, p2) = (lab.join("p1"), lab.join("p2"));
    let (p1, p2) = (p1.to_str().unwrap(), p2.to_str().unwrap());
    ok(&["merge", "m", p1, p2], &elsewhere);
    assert_eq!(files(&lab.join("all")), files(&elsewhere.join("m")));
    // A killed shard (its last row cut) resumes from here on its world.
    let runs = lab.join("p2/runs.csv");
    let text = std::fs::read_to_string(&runs).unwrap();
    let cut: Vec<&str> = text.lines().collect();
    std::fs::write(&runs, cut[..cut.len() - 1].join("\n") + "\n").unwrap();
    ok(&["sweep", "--resume", p2], &elsewhere);
    assert_eq!(std::fs::read_to_string(&runs).unwrap(), text);
    // --world only overrides with the same bytes.
    std::fs::copy(lab.join("gone.toml"), elsewhere.join("same.toml")).unwrap();
    ok(&["--world", "same.toml", "merge", "m2", p1, p2], &elsewhere);
    assert_eq!(files(&lab.join("all")), files(&elsewhere.join("m2")));
    let mut other = source.clone();
    other.extend_from_slice(b"\n# an edit\n");
    std::fs::write(elsewhere.join("other.toml"), &other).unwrap();
    for args in [
        vec!["--world", "other.toml", "merge", "m3", p1, p2],
        vec!["--world", "other.toml", "sweep", "--resume", p1],
    ] {
        let err = refused(&args, &elsewhere);
        assert!(
            err.contains("world_hash") && err.contains("give no --world"),
            "{err}"
        );
    }
    assert!(!elsewhere.join("m3").exists());
    // A spec names its world relative to itself.
    std::fs::write(
        lab.join("spec.toml"),
        "world = \"gone.toml\"\nseeds = \"1..3\"\nmodel = \"physics\"\n",
    )
    .unwrap();
    let spec_path = lab.join("spec.toml");
    ok(
        &[
            "--no-timing",
            "sweep",
            "--spec",
            spec_path.to_str().unwrap(),
            "--jobs=1",
            "--out",
            "s",
        ],
        &elsewhere,
    );
    let all = std::fs::read_to_string(lab.join("all/runs.csv")).unwrap();
    let spec = std::fs::read_to_string(elsewhere.join("s/runs.csv")).unwrap();
    // The same runs; the commands name the world as each was given.
    let strip = |t: &str| -> Vec<String> {
        t.lines()
            .map(|l| l.split(",\"gridnav ").next().unwrap().to_string())
            .collect()
    };
    assert_eq!(strip(&all), strip(&spec));
    let gone = format!("--world {} run", lab.join("gone.toml").display());
    assert!(spec.contains(&gone), "{spec}");
}

#[test]
fn every_row_and_each_manifest_field_is_checked() {
    let dir = scratch("sweep-checks");
    let mut args = vec!["sweep", "--out", "s", "--cases", "fine-A"];
    args.extend(AXES);
    ok(&args, &dir);
    let folder = dir.join("s");
    let keep: Vec<(String, Vec<u8>)> = files(&folder);
    let put_back = || {
        for (name, bytes) in &keep {
            std::fs::write(folder.join(name), bytes).unwrap();
        }
    };
    let runs = folder.join("runs.csv");
    let text = std::fs::read_to_string(&runs).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert_eq!(header.last(), Some(&"row_check"));
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    // A field of row 2 edited, as a hand or a damaged disk would.
    for (column, to) in [("success", "false"), ("path_cost", "-1"), ("seed", "9")] {
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        let mut fields: Vec<String> = lines[2].split(',').map(String::from).collect();
        assert_ne!(fields[col(column)], to);
        fields[col(column)] = to.to_string();
        lines[2] = fields.join(",");
        std::fs::write(&runs, lines.join("\n") + "\n").unwrap();
        for args in [vec!["sweep", "--resume", "s"], vec!["merge", "m", "s"]] {
            let err = refused(&args, &dir);
            assert!(err.contains("runs.csv:3: row_check"), "{column}: {err}");
        }
        put_back();
    }
    // A manifest field changed: named.
    let manifest = std::fs::read_to_string(folder.join("sweep.toml")).unwrap();
    for (from, to, named) in [
        ("seeds = \"1..3\"", "seeds = \"1..2\"", "spec.seeds"),
        ("no_timing = true", "no_timing = false", "no_timing"),
        ("runs = 3", "runs = 4", "runs"),
    ] {
        assert!(manifest.contains(from), "{manifest}");
        std::fs::write(folder.join("sweep.toml"), manifest.replace(from, to)).unwrap();
        let err = refused(&["sweep", "--resume", "s"], &dir);
        assert!(
            err.contains(&format!("sweep.toml: {named}"))
                && err.contains("changed since the sweep began"),
            "{named}: {err}"
        );
        put_back();
    }
    // The world's copy changed.
    let mut world = std::fs::read(folder.join("world.toml")).unwrap();
    world.extend_from_slice(b"# edited\n");
    std::fs::write(folder.join("world.toml"), world).unwrap();
    let err = refused(&["sweep", "--resume", "s"], &dir);
    assert!(
        err.contains("world.toml") && err.contains("changed since"),
        "{err}"
    );
    put_back();
    // Untouched, it resumes to the same files.
    ok(&["sweep", "--resume", "s"], &dir);
    assert_eq!(files(&folder), keep);
    // A folder of the earlier format (no world copy, no row checks).
    let old = manifest
        .lines()
        .filter(|l| !l.starts_with("format ="))
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(folder.join("sweep.toml"), old).unwrap();
    for args in [vec!["sweep", "--resume", "s"], vec!["merge", "m", "s"]] {
        let err = refused(&args, &dir);
        assert!(
            err.contains("format") && err.contains("earlier gridnav"),
            "{err}"
        );
    }
    // A folder of format 2 (runs.csv without `scanned`).
    std::fs::write(
        folder.join("sweep.toml"),
        manifest.replace("format = 3", "format = 2"),
    )
    .unwrap();
    let err = refused(&["sweep", "--resume", "s"], &dir);
    assert!(
        err.contains("format") && err.contains("earlier gridnav, whose runs.csv"),
        "{err}"
    );
}

#[test]
fn two_sweeps_racing_for_one_folder_end_as_one_solo_sweep() {
    let dir = scratch("sweep-race");
    let mut solo = vec!["sweep", "--out", "solo", "--cases", "fine-A,fine-B"];
    solo.extend(AXES);
    ok(&solo, &dir);
    let mut race = vec!["sweep", "--out", "race", "--cases", "fine-A,fine-B"];
    race.extend(AXES);
    let spawn = || {
        std::process::Command::new(env!("CARGO_BIN_EXE_gridnav"))
            .args(&race)
            .current_dir(&dir)
            .stderr(std::process::Stdio::piped())
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(), spawn());
    let outs = [a.wait_with_output().unwrap(), b.wait_with_output().unwrap()];
    // Whichever held the folder wrote it; the other was refused at once
    // naming the holder, or (started after the first had finished) found
    // the same sweep done. Never two writers at once.
    for o in &outs {
        let err = String::from_utf8_lossy(&o.stderr);
        match o.status.code() {
            Some(0) => {}
            // The holder named, or (refused in the moment between the
            // lock and the holder's line, under load) "another process".
            Some(2) => assert!(
                err.contains("held by host") || err.contains("held by another process"),
                "{err}"
            ),
            other => panic!("{other:?}: {err}"),
        }
    }
    assert!(outs.iter().any(|o| o.status.success()));
    assert_eq!(files(&dir.join("solo")), files(&dir.join("race")));
}

#[test]
fn what_a_reviewer_broke_is_refused_or_mended() {
    let dir = scratch("sweep-review");
    let mut args = vec!["sweep", "--out", "s", "--cases", "fine-A"];
    args.extend(AXES);
    ok(&args, &dir);
    let folder = dir.join("s");
    let keep = files(&folder);
    let put_back = || {
        for (name, bytes) in &keep {
            std::fs::write(folder.join(name), bytes).unwrap();
        }
    };
    // A merge of a shard of two million: refused, not a panic.
    let mut huge = vec!["sweep", "--out", "h", "--cases", "fine-A", "--no-timing"];
    huge.extend(["--seeds", "1..2000000", "--shard", "1999999/2000000"]);
    ok(&huge, &dir);
    let err = refused(&["merge", "hm", "h"], &dir);
    assert!(err.contains("shard 1/2000000"), "{err}");
    // Fields not in the axes are named too.
    let manifest = std::fs::read_to_string(folder.join("sweep.toml")).unwrap();
    for (from, to, named) in [
        ("world_arg = \"\"", "world_arg = \"w.toml\"", "world_arg"),
        ("shard = \"1/1\"", "shard = \"1/2\"", "shard"),
        ("world = \"ds1\"", "world = \"door\"", "world"),
        ("format = 3", "format = 4", "format"),
    ] {
        assert!(manifest.contains(from), "{manifest}");
        std::fs::write(folder.join("sweep.toml"), manifest.replace(from, to)).unwrap();
        let err = refused(&["sweep", "--resume", "s"], &dir);
        assert!(
            err.contains(&format!("sweep.toml: {named}")),
            "{named}: {err}"
        );
        put_back();
    }
    // A row's bytes changed but not its fields: refused, naming the line.
    let runs = folder.join("runs.csv");
    let text = std::fs::read_to_string(&runs).unwrap();
    for edit in [
        text.replacen(",fine-A,", ",\"fine-A\",", 2),
        text.replacen('\n', "\r\n", 2),
        text.clone() + "\n",
    ] {
        std::fs::write(&runs, &edit).unwrap();
        let err = refused(&["sweep", "--resume", "s"], &dir);
        assert!(err.contains("runs.csv:"), "{err}");
        put_back();
    }
    // The world's copy gone: a resume with the same world puts it back.
    std::fs::remove_file(folder.join("world.toml")).unwrap();
    std::fs::write(dir.join("ds1.toml"), gridnav::world::DS1_TOML).unwrap();
    ok(&["--world", "ds1.toml", "sweep", "--resume", "s"], &dir);
    assert_eq!(files(&folder), keep);
    // A stale leftover of an earlier killed --force goes with the next one.
    std::fs::write(folder.join("aggregate.csv.replaced.stale"), "old").unwrap();
    let mut again = args.clone();
    again.push("--force");
    ok(&again, &dir);
    assert!(!folder.join("aggregate.csv.replaced.stale").exists());
    // A lock file that is a link is refused; what it points to is kept.
    std::fs::create_dir_all(dir.join("lk")).unwrap();
    std::fs::write(dir.join("victim.txt"), "precious").unwrap();
    std::os::unix::fs::symlink(dir.join("victim.txt"), dir.join("lk/sweep.lock")).unwrap();
    let mut into = vec!["sweep", "--out", "lk", "--cases", "fine-A"];
    into.extend(AXES);
    let err = refused(&into, &dir);
    assert!(err.contains("sweep.lock") && err.contains("link"), "{err}");
    assert_eq!(
        std::fs::read_to_string(dir.join("victim.txt")).unwrap(),
        "precious"
    );
}

#[test]
fn flags_a_folder_cannot_honour_are_refused_and_missing_files_named() {
    let dir = scratch("sweep-flags");
    let axes = ["--cases", "fine-A", "--seeds", "1..2", "--model", "physics"];
    let mut timed = vec!["sweep", "--out", "t"];
    timed.extend(axes);
    ok(&timed, &dir);
    // A timed sweep resumed or merged with --no-timing: refused, not
    // silently kept timed.
    for args in [
        vec!["--no-timing", "sweep", "--resume", "t"],
        vec!["--no-timing", "merge", "m", "t"],
    ] {
        let err = refused(&args, &dir);
        assert!(
            err.contains("--no-timing") && err.contains("no_timing = false"),
            "{err}"
        );
    }
    assert!(!dir.join("m").exists());
    // runs.csv gone: named.
    std::fs::remove_file(dir.join("t/runs.csv")).unwrap();
    let err = refused(&["sweep", "--resume", "t"], &dir);
    assert!(err.contains("runs.csv") && err.contains("missing"), "{err}");
    // A spec's world that is no file: the spec's key named.
    std::fs::write(dir.join("spec.toml"), "world = \"nope.toml\"\n").unwrap();
    let err = refused(&["sweep", "--spec", "spec.toml", "--out", "s"], &dir);
    assert!(err.contains("spec.toml: world is \"nope.toml\""), "{err}");
}
