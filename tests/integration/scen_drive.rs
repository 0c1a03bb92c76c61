//! `scen --drive`: a MovingAI map's queries driven on the physics body,
//! beside the optimal-length check.

use crate::support::{csv_rows, data, scratch};
use crate::sweep::gridnav;

/// A folder holding arena.map and the first 20 queries of its scenario
/// file (`first20.scen`).
fn arena_folder(name: &str) -> std::path::PathBuf {
    let dir = scratch(name);
    let m = data().join("movingai");
    std::fs::copy(m.join("maps/dao/arena.map"), dir.join("arena.map")).unwrap();
    let scen = std::fs::read_to_string(m.join("scenarios/dao/arena.map.scen")).unwrap();
    let first: Vec<&str> = scen.lines().take(21).collect();
    std::fs::write(dir.join("first20.scen"), first.join("\n") + "\n").unwrap();
    dir
}

#[test]
fn a_movingai_map_drives_its_first_20_queries() {
    let dir = arena_folder("scen-drive");
    let args = [
        "--no-timing",
        "scen",
        "arena.map",
        "first20.scen",
        "--drive",
        "--out",
        "d",
    ];
    let o = gridnav(&args, &dir);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(text.contains("queries=20 mismatched=0"), "{text}");
    assert!(
        text.contains("20 queries, 20 reached, 20 successes, 0 with collisions, 0 refused"),
        "{text}"
    );
    let rows = csv_rows(&dir.join("d/scen-drives.csv"));
    let check = csv_rows(&dir.join("d/scen.csv"));
    assert_eq!(rows.len(), 20);
    for (r, c) in rows.iter().zip(&check) {
        assert_eq!(r["line"], c["line"]);
        assert_eq!(r["outcome"], "reached", "{r:?}");
        assert_eq!(r["success"], "true");
        assert_eq!(r["collisions"], "0");
        // 1 m cells: the plan costs the stored optimal length, and the
        // body drives about that far.
        let opt: f64 = r["optimal"].parse().unwrap();
        let cost: f64 = r["planned_cost"].parse().unwrap();
        let driven: f64 = r["path_length"].parse().unwrap();
        assert!((cost - opt).abs() < 1e-3, "{r:?}");
        assert!(driven > 0.8 * opt && driven < 1.2 * opt + 0.5, "{r:?}");
        let t: f64 = r["time_to_goal"].parse().unwrap();
        // At most 0.5 m/s.
        assert!(t >= driven / 0.5 - 0.2, "{r:?}");
        // The start is the start cell's centre (y counted down from the top).
        let (sx, sy): (f64, f64) = (r["start_x"].parse().unwrap(), r["start_y"].parse().unwrap());
        assert_eq!(r["start_m"], format!("{},{}", sx + 0.5, 49.0 - sy - 0.5));
    }
    // The same seed: the same bytes.
    let again = [
        "--no-timing",
        "scen",
        "arena.map",
        "first20.scen",
        "--drive",
        "--out",
        "e",
    ];
    assert!(gridnav(&again, &dir).status.success());
    assert_eq!(
        std::fs::read(dir.join("d/scen-drives.csv")).unwrap(),
        std::fs::read(dir.join("e/scen-drives.csv")).unwrap()
    );
    assert!(rows.iter().all(|r| r["planner"] == "offline"));
    // The check's planner plans the drives: jps, the same optimal costs.
    let jps = [
        "--no-timing",
        "scen",
        "arena.map",
        "first20.scen",
        "--planner",
        "jps",
        "--drive",
        "--out",
        "j",
    ];
    let o = gridnav(&jps, &dir);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{text}");
    assert!(text.contains("20 reached"), "{text}");
    let by_jps = csv_rows(&dir.join("j/scen-drives.csv"));
    assert_eq!(by_jps.len(), 20);
    for (j, a) in by_jps.iter().zip(&rows) {
        assert_eq!(j["planner"], "jps", "{j:?}");
        assert_eq!(j["outcome"], "reached", "{j:?}");
        let (cj, ca): (f64, f64) = (
            j["planned_cost"].parse().unwrap(),
            a["planned_cost"].parse().unwrap(),
        );
        assert!((cj - ca).abs() < 1e-3, "{j:?} {a:?}");
    }
}

#[test]
fn scen_drives_on_a_world_file_around_the_map_and_refuses_what_does_not_fit() {
    let dir = arena_folder("scen-drive-world");
    std::fs::write(
        dir.join("arena.toml"),
        "name = \"arena-half\"\n[map]\nfile = \"arena.map\"\nresolution = 0.5\n\
         [[grids]]\nname = \"half\"\nresolution = 0.5\ninflation = 0.15\n",
    )
    .unwrap();
    let o = gridnav(
        &[
            "--world",
            "arena.toml",
            "scen",
            "arena.map",
            "first20.scen",
            "--drive",
            "--every",
            "4",
            "--out",
            "w",
        ],
        &dir,
    );
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(text.contains("grid map: 0.5 m cells"), "{text}");
    let rows = csv_rows(&dir.join("w/scen-drives.csv"));
    assert_eq!(rows.len(), 5);
    for r in &rows {
        // Half-metre cells: the plan is optimal, half as long in m.
        let opt: f64 = r["optimal"].parse().unwrap();
        let cost: f64 = r["planned_cost"].parse().unwrap();
        let planned: f64 = r["planned_length"].parse().unwrap();
        assert!((cost - opt).abs() < 1e-3, "{r:?}");
        assert!((planned - 0.5 * opt).abs() < 1e-3, "{r:?}");
        assert_eq!(r["outcome"], "reached", "{r:?}");
    }
    let refused = |args: &[&str], needle: &str| {
        let o = gridnav(args, &dir);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    };
    let scen = ["scen", "arena.map", "first20.scen"];
    let with = |pre: &[&'static str], post: &[&'static str]| -> Vec<&'static str> {
        pre.iter().chain(&scen).chain(post).copied().collect()
    };
    refused(
        &with(&["--world", "arena.toml"], &[]),
        "not read by scen without --drive",
    );
    refused(
        &with(&["--world", "arena.toml"], &["--drive", "--cell", "2"]),
        "--cell",
    );
    refused(&with(&[], &["--cell", "2"]), "--drive");
    refused(&with(&[], &["--drive", "--cell", "0"]), "--cell");
    // A world around another map.
    std::fs::copy(
        data().join("movingai/maps/dao/den312d.map"),
        dir.join("den.map"),
    )
    .unwrap();
    std::fs::write(
        dir.join("den.toml"),
        "name = \"den\"\n[map]\nfile = \"den.map\"\nresolution = 1.0\n",
    )
    .unwrap();
    refused(
        &with(&["--world", "den.toml"], &["--drive"]),
        "is not arena.map",
    );
    assert!(!dir.join("out").exists());
}
