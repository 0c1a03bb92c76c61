//! ROS `map_server` maps as worlds (`tests/data/ros/`: `turtlebot3_world` and
//! Nav2's depot, real maps): the occupied cells at the map's resolution
//! are the pixels the thresholds make occupied, counted here from the PGM
//! bytes on their own; a drive across reaches; a planning grid of any
//! size keeps every occupied pixel inside an occupied cell.

use std::path::PathBuf;

use gridnav::grid::{CellState, OccupancyGrid};
use gridnav::world::map::{Unknown, load_world};
use gridnav::world::{GridParams, World};

use crate::support::data;

/// The map's YAML and its (occupied, unknown) thresholds and origin, as
/// the files give them (read here by hand, not by gridnav's reader).
struct Expected {
    yaml: PathBuf,
    occupied_thresh: f64,
    free_thresh: f64,
    origin: (f64, f64),
    resolution: f64,
}

fn maps() -> Vec<Expected> {
    let d = data().join("ros");
    vec![
        Expected {
            yaml: d.join("turtlebot3_world.yaml"),
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            origin: (-10.0, -10.0),
            resolution: 0.05,
        },
        Expected {
            yaml: d.join("depot.yaml"),
            occupied_thresh: 0.65,
            free_thresh: 0.25,
            origin: (0.0, 0.0),
            resolution: 0.05,
        },
    ]
}

/// A binary PGM (P5, 8 bit): width, height and the pixels, the first row
/// the top of the image. Comments (`#` lines) in the header are skipped.
fn read_pgm(bytes: &[u8]) -> (usize, usize, Vec<u8>) {
    let mut words = Vec::new();
    let mut i = 0;
    while words.len() < 4 {
        while bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        if bytes[i] == b'#' {
            while bytes[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        let start = i;
        while !bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        words.push(String::from_utf8_lossy(&bytes[start..i]).into_owned());
    }
    assert_eq!(words[0], "P5");
    let (w, h): (usize, usize) = (words[1].parse().unwrap(), words[2].parse().unwrap());
    assert_eq!(words[3], "255");
    let pixels = bytes[i + 1..i + 1 + w * h].to_vec();
    (w, h, pixels)
}

/// Whether a pixel of value `v` is occupied (trinary, negate 0) and
/// whether it is unknown, by `map_server`'s rule.
fn occupied_unknown(v: u8, e: &Expected) -> (bool, bool) {
    let p = (255.0 - f64::from(v)) / 255.0;
    (
        p > e.occupied_thresh,
        p >= e.free_thresh && p <= e.occupied_thresh,
    )
}

#[test]
fn the_occupied_cells_are_the_pixels_the_thresholds_make_occupied() {
    for e in maps() {
        let image = e.yaml.with_extension("pgm");
        let (w, h, pixels) = read_pgm(&std::fs::read(&image).unwrap());
        for unknown in [Unknown::Occupied, Unknown::Free] {
            let world = load_world(&e.yaml, unknown).unwrap();
            assert_eq!(
                (world.bounds.min.x, world.bounds.min.y),
                e.origin,
                "{}",
                e.yaml.display()
            );
            let params = GridParams {
                resolution: e.resolution,
                ..GridParams::default()
            };
            let grid = OccupancyGrid::from_world(&world, &params).unwrap();
            assert_eq!((grid.width() as usize, grid.height() as usize), (w, h));
            let mut want = 0;
            for (k, &v) in pixels.iter().enumerate() {
                let (row, x) = (k / w, k % w);
                let (occ, unk) = occupied_unknown(v, &e);
                let blocked = occ || (unk && unknown == Unknown::Occupied);
                want += usize::from(blocked);
                let cell = gridnav::grid::Cell::new(x as u32, (h - 1 - row) as u32);
                assert_eq!(
                    grid.state(cell) == CellState::Occupied,
                    blocked,
                    "{} pixel ({x}, row {row}) value {v}",
                    e.yaml.display()
                );
            }
            let got = grid
                .states()
                .iter()
                .filter(|s| **s == CellState::Occupied)
                .count();
            assert_eq!(got, want, "{} unknown {unknown}", e.yaml.display());
            assert!(want > 0);
        }
    }
}

#[test]
fn a_coarser_grid_keeps_every_occupied_pixel_inside_an_occupied_cell() {
    for e in maps() {
        let world = load_world(&e.yaml, Unknown::Occupied).unwrap();
        let fine = OccupancyGrid::from_world(
            &world,
            &GridParams {
                resolution: e.resolution,
                ..GridParams::default()
            },
        )
        .unwrap();
        for res in [0.1, 0.25, 0.3] {
            let coarse = OccupancyGrid::from_world(
                &world,
                &GridParams {
                    resolution: res,
                    ..GridParams::default()
                },
            )
            .unwrap();
            for iy in 0..fine.height() {
                for ix in 0..fine.width() {
                    let c = gridnav::grid::Cell::new(ix, iy);
                    if fine.state(c) != CellState::Occupied {
                        continue;
                    }
                    let centre = fine.center_of(c);
                    let cell = coarse.cell_of(centre).unwrap();
                    assert_eq!(
                        coarse.state(cell),
                        CellState::Occupied,
                        "{} at {res} m: pixel at ({}, {})",
                        e.yaml.display(),
                        centre.x,
                        centre.y
                    );
                }
            }
        }
    }
}

/// The drive across each map: start and goal in free space.
fn across(world: &World) -> (gridnav::Point2, gridnav::Point2) {
    match world.name.as_str() {
        "turtlebot3_world" => (
            gridnav::Point2::new(-1.8, -0.5),
            gridnav::Point2::new(1.8, 0.5),
        ),
        _ => (
            gridnav::Point2::new(2.0, 7.5),
            gridnav::Point2::new(25.0, 7.5),
        ),
    }
}

#[test]
fn a_drive_across_each_map_reaches_without_a_collision() {
    for e in maps() {
        let world = load_world(&e.yaml, Unknown::Occupied).unwrap();
        let (start, goal) = across(&world);
        let params = world.grids[0].params;
        let mut q = gridnav::study::RunQuery::between(&world, (start, goal), ("map", params));
        q.model = gridnav::study::Bodies::Physics;
        let r = gridnav::study::run_query(&world, &q).unwrap();
        assert_eq!(
            r.success(),
            Some(true),
            "{}: {:?}",
            e.yaml.display(),
            r.drive.outcome
        );
    }
}

fn gridnav(args: &[&str], dir: &std::path::Path) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_gridnav"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn a_map_is_a_world_on_the_command_line_and_bad_maps_are_named() {
    let dir = crate::support::scratch("ros-cli");
    for f in ["turtlebot3_world.yaml", "turtlebot3_world.pgm"] {
        std::fs::copy(data().join("ros").join(f), dir.join(f)).unwrap();
    }
    let map = "turtlebot3_world.yaml";
    let o = gridnav(
        &[
            "--world",
            map,
            "run",
            "--grid",
            "map",
            "--start=-1.8,-0.5",
            "--goal",
            "1.8,0.5",
            "--out",
            "r",
        ],
        &dir,
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.contains("outcome reached (success: yes)"), "{out}");
    assert!(dir.join("r/summary.csv").exists());
    // Unknown pixels free: the grid has fewer occupied cells.
    let occupied = |extra: &[&str]| -> u64 {
        let mut args = vec!["--world", map];
        args.extend(extra);
        args.extend(["grid", "--grid", "map"]);
        let o = gridnav(&args, &dir);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8_lossy(&o.stdout).into_owned();
        let at = text.find(" occupied").unwrap();
        let words: Vec<&str> = text[..at].split_whitespace().collect();
        words.last().unwrap().trim_end_matches(',').parse().unwrap()
    };
    assert!(occupied(&["--unknown", "free"]) < occupied(&[]));
    // Refused, exit 2, naming what is wrong.
    let refuse = |args: &[&str], needle: &str| {
        let o = gridnav(args, &dir);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    };
    refuse(
        &["--unknown", "free", "grid", "--grid", "fine"],
        "--unknown",
    );
    refuse(&["--world", map, "sweep", "--out", "s"], "no cases");
    let yaml = std::fs::read_to_string(dir.join(map)).unwrap();
    for (from, to, needle) in [
        ("0.000000]", "0.5]", "origin"),
        ("resolution: 0.050000", "resolution: -1", "resolution"),
        ("image: turtlebot3_world.pgm", "image: gone.pgm", "gone.pgm"),
        ("free_thresh: 0.196", "free_thresh: 0.9", "free_thresh"),
    ] {
        assert!(yaml.contains(from), "{from}");
        std::fs::write(dir.join("bad.yaml"), yaml.replace(from, to)).unwrap();
        refuse(&["--world", "bad.yaml", "grid", "--grid", "map"], needle);
    }
}

/// A 4000 x 4000-pixel map (200 m at 0.05 m: a border, 3 000 random
/// blocks, a clear corridor along its middle) loads, plans and drives
/// across, in release from `.ci/run` (`--ignored`): it prints its
/// colliders and times.
#[test]
#[ignore = "a 16-megapixel map: release only, from .ci/run"]
fn a_four_thousand_pixel_map_loads_and_drives() {
    use rand::{RngExt, SeedableRng};
    let dir = crate::support::scratch("ros-big");
    let (w, h) = (4000usize, 4000usize);
    let mut img = vec![254u8; w * h];
    for t in 0..5 {
        for x in 0..w {
            img[t * w + x] = 0;
            img[(h - 1 - t) * w + x] = 0;
        }
        for y in 0..h {
            img[y * w + t] = 0;
            img[y * w + w - 1 - t] = 0;
        }
    }
    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    for _ in 0..3000 {
        let (bx, by) = (rng.random_range(50..w - 100), rng.random_range(50..h - 100));
        if by.abs_diff(h / 2) < 150 {
            continue;
        }
        let s = rng.random_range(5..60);
        for y in by..by + s {
            img[y * w + bx..y * w + bx + s].fill(0);
        }
    }
    let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
    pgm.extend_from_slice(&img);
    std::fs::write(dir.join("big.pgm"), pgm).unwrap();
    std::fs::write(
        dir.join("big.yaml"),
        "image: big.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    let t0 = std::time::Instant::now();
    let o = gridnav(
        &[
            "--world", "big.yaml", "run", "--grid", "map", "--start", "10,100", "--goal", "190,100",
        ],
        &dir,
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.contains("outcome reached (success: yes)"), "{out}");
    let physics = out.lines().find(|l| l.starts_with("physics")).unwrap_or("");
    println!(
        "4000 x 4000 map: whole run {:.2} s; {physics}",
        t0.elapsed().as_secs_f64()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn grid_draws_a_grid_at_any_resolution_with_the_cases() {
    let dir = crate::support::scratch("grid-svg");
    let o = gridnav(&["grid", "--grid", "fine", "--out", "g", "--png"], &dir);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(dir.join("g/grid.svg")).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..40.min(svg.len())]);
    for case in gridnav::World::ds1().cases {
        // Each case labelled (plotters writes a text's content on a line
        // of its own).
        assert!(
            svg.lines()
                .any(|l| l.trim() == case.name || l.contains(&format!(">{}<", case.name))),
            "{}",
            case.name
        );
    }
    let png = std::fs::read(dir.join("g/grid.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert!(dir.join("g/grid.csv").is_file());
    // A map world at a resolution of its own; --svg needs --out.
    let map = data().join("ros/depot.yaml");
    let o = gridnav(
        &[
            "--world",
            map.to_str().unwrap(),
            "grid",
            "--resolution",
            "0.25",
            "--out",
            "d",
            "--svg",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.join("d/grid.svg").is_file());
    let o = gridnav(&["grid", "--grid", "fine", "--svg"], &dir);
    assert_eq!(o.status.code(), Some(2));
}
