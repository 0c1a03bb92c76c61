//! World files that wrap a map (`[map]`: a ROS YAML, a MovingAI `.map` or
//! a PGM/PNG image) with cases and obstacles on top, MovingAI maps given
//! as the world, and sweeps that carry the map's files in their folder.

use std::path::Path;

use gridnav::grid::{CellState, MovingAiMap, OccupancyGrid};
use gridnav::world::World;

use crate::support::{csv_rows, data, scratch};
use crate::sweep::{gridnav, ok};

/// `args` run in `dir`, which must be refused with exit 2 and a message
/// holding each of `needles`; no folder `out` is left.
fn refused(args: &[&str], dir: &Path, needles: &[&str]) {
    let o = gridnav(args, dir);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: {err} lacks {n:?}");
    }
}

/// A folder with the turtlebot3 map in `maps/` and a world file beside
/// it naming it relative to itself, with a box and a case on top.
fn tb3_folder(name: &str, extra: &str) -> std::path::PathBuf {
    let dir = scratch(name);
    std::fs::create_dir_all(dir.join("maps")).unwrap();
    for f in ["turtlebot3_world.yaml", "turtlebot3_world.pgm"] {
        std::fs::copy(data().join("ros").join(f), dir.join("maps").join(f)).unwrap();
    }
    std::fs::write(
        dir.join("tb3.toml"),
        format!(
            "name = \"tb3\"\n[map]\nfile = \"maps/turtlebot3_world.yaml\"\n{extra}\
             [[obstacles]]\nkind = \"rect\"\nid = \"box\"\nmin = [0.3, -0.3]\nmax = [0.7, 0.3]\n\
             [[cases]]\nname = \"across\"\nstart = [-1.8, -0.5]\ngoal = [1.8, 0.5]\ngrid = \"map\"\n"
        ),
    )
    .unwrap();
    dir
}

#[test]
fn a_world_file_wraps_a_ros_map_with_its_own_obstacles_and_cases() {
    let dir = tb3_folder("map-world", "");
    let world = World::load(&dir.join("tb3.toml")).unwrap();
    let bare = World::load(&dir.join("maps/turtlebot3_world.yaml")).unwrap();
    // The map gives the bounds and the one grid; the file's box comes first.
    assert_eq!(world.bounds, bare.bounds);
    assert_eq!(world.grids, bare.grids);
    assert_eq!(world.obstacles[0].id.as_deref(), Some("box"));
    assert_eq!(world.obstacles.len(), bare.obstacles.len() + 1);
    assert_eq!(world.obstacles[1..], bare.obstacles[..]);
    let info = world.map.as_ref().unwrap();
    assert_eq!((info.width, info.height), (384, 384));
    // The box's cells are occupied on top of the map's.
    let g = |w: &World| {
        OccupancyGrid::from_world(w, &w.grids[0].params)
            .unwrap()
            .count(CellState::Occupied)
    };
    // 0.4 m x 0.6 m of 0.05 m cells: 8 x 12, where the map had them free.
    assert_eq!(g(&world) - g(&bare), 8 * 12);
    // Every command takes it: a run of its case reaches without a collision.
    let out = ok(
        &[
            "--world", "tb3.toml", "run", "--case", "across", "--out", "r",
        ],
        &dir,
    );
    assert!(out.contains("outcome reached"), "{out}");
    let s = &csv_rows(&dir.join("r/summary.csv"))[0];
    assert_eq!(s["outcome"], "reached");
    assert_eq!(s["collisions"], "0");
    // unknown = "free" (or --unknown free) frees the unknown pixels.
    let free = tb3_folder("map-world-free", "unknown = \"free\"\n");
    let w_free = World::load(&free.join("tb3.toml")).unwrap();
    assert!(g(&w_free) < g(&world));
    let (w_flag, _) = gridnav::World::load_files(
        &dir.join("tb3.toml"),
        Some(gridnav::world::map::Unknown::Free),
    )
    .unwrap();
    assert_eq!(g(&w_flag), g(&w_free));
}

#[test]
fn a_world_files_map_table_refuses_what_does_not_fit() {
    let dir = tb3_folder("map-world-bad", "");
    let good = std::fs::read_to_string(dir.join("tb3.toml")).unwrap();
    let cases: [(&str, &str, &[&str]); 6] = [
        (
            "[map]\n",
            "[bounds]\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 1.0\n[map]\n",
            &["bounds", "beside [map]", "bad.toml:2"],
        ),
        (
            "file = \"maps/turtlebot3_world.yaml\"\n",
            "file = \"maps/turtlebot3_world.yaml\"\nresolution = 0.1\n",
            &["map.resolution", "ROS YAML gives", "bad.toml:4"],
        ),
        (
            "file = \"maps/turtlebot3_world.yaml\"\n",
            "file = \"maps/turtlebot3_world.tiff\"\n",
            &["map.file", ".yaml or .yml", "bad.toml:3"],
        ),
        (
            "file = \"maps/turtlebot3_world.yaml\"\n",
            "file = \"maps/gone.yaml\"\n",
            &["gone.yaml"],
        ),
        (
            "file = \"maps/turtlebot3_world.yaml\"\n",
            "file = \"maps/turtlebot3_world.yaml\"\nunknown = \"maybe\"\n",
            &["map.unknown", "\"maybe\"", "occupied"],
        ),
        (
            "file = \"maps/turtlebot3_world.yaml\"\n",
            "file = \"maps/turtlebot3_world.pgm\"\n",
            &["map.resolution", "carries none"],
        ),
    ];
    for (from, to, needles) in cases {
        std::fs::write(dir.join("bad.toml"), good.replacen(from, to, 1)).unwrap();
        refused(&["--world", "bad.toml", "grid"], &dir, needles);
    }
    // A world with neither [bounds] nor [map] names both.
    std::fs::write(dir.join("bad.toml"), "name = \"x\"\n").unwrap();
    refused(&["--world", "bad.toml", "grid"], &dir, &["bounds", "[map]"]);
    // --unknown over a world without a map, and over a world file's map
    // in a sweep (the folder would not carry it).
    std::fs::write(dir.join("bad.toml"), gridnav::world::DS1_TOML).unwrap();
    refused(
        &["--world", "bad.toml", "--unknown", "free", "grid"],
        &dir,
        &["--unknown", "bad.toml has no map"],
    );
    refused(
        &[
            "--world",
            "tb3.toml",
            "--unknown",
            "free",
            "sweep",
            "--out",
            "s",
        ],
        &dir,
        &["--unknown", "[map]"],
    );
    assert!(!dir.join("s").exists());
    // A map's image that is a device (endless) or a pipe (blocking) is
    // refused before it is read.
    std::fs::write(
        dir.join("dev.yaml"),
        "image: /dev/zero\nresolution: 0.05\norigin: [0, 0, 0]\n",
    )
    .unwrap();
    refused(
        &["--world", "dev.yaml", "grid"],
        &dir,
        &["/dev/zero", "not a regular file"],
    );
    // A bare image has no pixel size: wrapped, it needs one.
    refused(
        &["--world", "maps/turtlebot3_world.pgm", "grid"],
        &dir,
        &["world file", "resolution"],
    );
}

#[test]
fn a_movingai_map_and_an_image_are_worlds_cell_for_pixel() {
    let dir = scratch("map-world-movingai");
    let arena = data().join("movingai/maps/dao/arena.map");
    std::fs::copy(&arena, dir.join("arena.map")).unwrap();
    let ma = MovingAiMap::load(&arena).unwrap();
    // Given as the world: 1 m cells from (0, 0), the same cells as scen's.
    let world = World::load(&dir.join("arena.map")).unwrap();
    let grid = OccupancyGrid::from_world(
        &world,
        &gridnav::world::GridParams {
            resolution: 1.0,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!((grid.width(), grid.height()), (ma.width(), ma.height()));
    for c in (0..grid.len()).map(|i| grid.cell_at(i)) {
        assert_eq!(grid.state(c), ma.grid.state(c), "{c}");
    }
    // Wrapped at 0.5 m from (10, 20): the same pixels, scaled and moved.
    std::fs::write(
        dir.join("w.toml"),
        "name = \"a\"\n[map]\nfile = \"arena.map\"\nresolution = 0.5\norigin = [10.0, 20.0]\n",
    )
    .unwrap();
    let w = World::load(&dir.join("w.toml")).unwrap();
    assert_eq!((w.bounds.min.x, w.bounds.min.y), (10.0, 20.0));
    assert!((w.bounds.max.x - (10.0 + 0.5 * f64::from(ma.width()))).abs() < 1e-9);
    assert!((w.grids[0].params.resolution - 0.5).abs() < 1e-12);
    let g = OccupancyGrid::from_world(
        &w,
        &gridnav::world::GridParams {
            resolution: 0.5,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(
        g.count(CellState::Occupied),
        ma.grid.count(CellState::Occupied)
    );
    // A PGM drawn here: 4 x 3 pixels, black (occupied) on the top row's
    // left, the rest white, at 0.25 m.
    let mut pgm = b"P5\n4 3\n255\n".to_vec();
    pgm.extend([0, 0, 255, 255, 255, 255, 255, 255, 255, 255, 255, 0]);
    std::fs::write(dir.join("tiny.pgm"), &pgm).unwrap();
    std::fs::write(
        dir.join("img.toml"),
        "name = \"img\"\n[map]\nfile = \"tiny.pgm\"\nresolution = 0.25\n",
    )
    .unwrap();
    let w = World::load(&dir.join("img.toml")).unwrap();
    assert_eq!((w.bounds.max.x, w.bounds.max.y), (1.0, 0.75));
    let g = OccupancyGrid::from_world(
        &w,
        &gridnav::world::GridParams {
            resolution: 0.25,
            ..Default::default()
        },
    )
    .unwrap();
    let occupied: Vec<(u32, u32)> = g
        .states()
        .iter()
        .enumerate()
        .filter(|&(_, s)| *s == CellState::Occupied)
        .map(|(i, _)| (g.cell_at(i).ix, g.cell_at(i).iy))
        .collect();
    // The first image row is the top (iy 2); the last row's right pixel.
    assert_eq!(occupied, vec![(3, 0), (0, 2), (1, 2)]);
}

#[test]
fn a_sweep_folder_carries_its_map_and_runs_without_it() {
    let dir = tb3_folder("map-world-sweep", "");
    let sweep = [
        "--world",
        "tb3.toml",
        "sweep",
        "--seeds",
        "1..2",
        "--model",
        "kinematic",
        "--no-timing",
        "--out",
        "s",
    ];
    ok(&sweep, &dir);
    assert!(dir.join("s/world-maps.pack").exists());
    ok(
        &[
            "--world",
            "tb3.toml",
            "sweep",
            "--seeds",
            "1..2",
            "--model",
            "kinematic",
            "--no-timing",
            "--shard",
            "1/2",
            "--out",
            "s1",
        ],
        &dir,
    );
    ok(
        &[
            "--world",
            "tb3.toml",
            "sweep",
            "--seeds",
            "1..2",
            "--model",
            "kinematic",
            "--no-timing",
            "--shard",
            "2/2",
            "--out",
            "s2",
        ],
        &dir,
    );
    // The map's files gone: the folders still resume and merge, with the
    // world file given (its bytes are the folder's: the folder's map
    // copies serve) or without.
    std::fs::remove_dir_all(dir.join("maps")).unwrap();
    ok(&["--world", "tb3.toml", "merge", "m0", "s1", "s2"], &dir);
    std::fs::remove_file(dir.join("s/aggregate.csv")).unwrap();
    ok(&["--world", "tb3.toml", "sweep", "--resume", "s"], &dir);
    assert!(dir.join("s/aggregate.csv").exists());
    // A world file of other bytes whose map is missing: its own error.
    let other = std::fs::read_to_string(dir.join("tb3.toml")).unwrap() + "\n# edited\n";
    std::fs::write(dir.join("other.toml"), other).unwrap();
    refused(
        &["--world", "other.toml", "sweep", "--resume", "s"],
        &dir,
        &["other.toml"],
    );
    std::fs::remove_file(dir.join("tb3.toml")).unwrap();
    ok(&["merge", "m", "s1", "s2"], &dir);
    let runs = |d: &str| std::fs::read(dir.join(d).join("runs.csv")).unwrap();
    assert_eq!(runs("m"), runs("s"));
    assert_eq!(runs("m0"), runs("s"));
    std::fs::remove_file(dir.join("s/aggregate.csv")).unwrap();
    ok(&["sweep", "--resume", "s"], &dir);
    assert!(dir.join("s/aggregate.csv").exists());
    // A map copy changed since is refused, naming the folder's world.
    let pack = dir.join("s/world-maps.pack");
    let mut bytes = std::fs::read(&pack).unwrap();
    let last = bytes.len() - 2;
    bytes[last] ^= 1;
    std::fs::write(&pack, bytes).unwrap();
    refused(
        &["sweep", "--resume", "s"],
        &dir,
        &["world.toml", "changed since the sweep began"],
    );
    // The pack gone: named as missing.
    std::fs::remove_file(&pack).unwrap();
    refused(
        &["sweep", "--resume", "s"],
        &dir,
        &["world-maps.pack", "missing", "[map]"],
    );
}

#[test]
fn the_main_job_runs_on_a_map_world() {
    let dir = tb3_folder("map-world-main", "");
    let out = ok(&["--world", "tb3.toml", "--out", "main"], &dir);
    assert!(out.contains("wrote"), "{out}");
    let page = std::fs::read_to_string(dir.join("main/index.html")).unwrap();
    assert!(page.contains("tb3"));
}

#[test]
fn a_default_too_big_for_a_tiny_map_is_named_as_the_default_without_a_line() {
    let dir = scratch("map-world-tiny");
    std::fs::write(
        dir.join("t.map"),
        "type octile\nheight 4\nwidth 4\nmap\n....\n....\n....\n....\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("w.toml"),
        "name = \"tiny\"\n[map]\nfile = \"t.map\"\nresolution = 0.001\n",
    )
    .unwrap();
    let args = [
        "--world",
        "w.toml",
        "plan",
        "--start",
        "0.0005,0.0005",
        "--goal",
        "0.0035,0.0035",
    ];
    refused(
        &args,
        &dir,
        &["w.toml: field `control.goal_tolerance` (not set in the file: its default) is 0.02"],
    );
}
