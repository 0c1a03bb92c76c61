//! Helpers shared by the tests: paths to shipped files, scratch folders,
//! seeded random grids, and a plainly written Dijkstra to compare with.

use std::collections::BinaryHeap;
use std::path::PathBuf;

use gridnav::grid::{Cell, CellState};
use gridnav::{OccupancyGrid, Point2};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The test data the repository carries (`tests/data/`).
pub fn data() -> PathBuf {
    root().join("tests/data")
}

/// `gridnav ARGS` run in `dir`, waited for.
pub fn gridnav(args: &[&str], dir: &std::path::Path) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_gridnav"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// A fresh, empty scratch folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gridnav-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A seeded random grid: each cell occupied with probability `p`, and a
/// few inflated cells too.
pub fn random_grid(seed: u64, w: u32, h: u32, p: f64) -> OccupancyGrid {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut g = OccupancyGrid::new(Point2::new(0.0, 0.0), 1.0, w, h, 1 << 20).unwrap();
    for iy in 0..h {
        for ix in 0..w {
            let r: f64 = rng.random();
            let s = if r < p {
                CellState::Occupied
            } else if r < p * 1.2 {
                CellState::Inflated
            } else {
                CellState::Free
            };
            g.set(Cell::new(ix, iy), s);
        }
    }
    g
}

/// A random cell of the grid.
pub fn random_cell(rng: &mut StdRng, g: &OccupancyGrid) -> Cell {
    Cell::new(
        rng.random_range(0..g.width()),
        rng.random_range(0..g.height()),
    )
}

/// Which move rules the brute force uses.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Rules {
    /// 8-connected, entering cost 1 free / 1000 otherwise, diagonals alike.
    Course,
    /// 8-connected, 1 / sqrt 2, blocked impassable, no corner cutting.
    Octile,
}

/// Dijkstra's algorithm written plainly (no shared code with the library):
/// the cheapest cost from `start` to every cell, infinite where unreachable.
pub fn brute_force_costs(g: &OccupancyGrid, rules: Rules, start: Cell) -> Vec<f64> {
    let (w, h) = (i64::from(g.width()), i64::from(g.height()));
    let free = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && x < w
            && y < h
            && g.state(Cell::new(x as u32, y as u32)) == CellState::Free
    };
    let inside = |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h;
    let mut dist = vec![f64::INFINITY; (w * h) as usize];
    let mut heap = BinaryHeap::new();
    let s = (i64::from(start.iy) * w + i64::from(start.ix)) as usize;
    // The start may be blocked (a robot can stand there); moves out of it
    // follow the same rules.
    dist[s] = 0.0;
    heap.push((std::cmp::Reverse(0u64), s));
    while let Some((std::cmp::Reverse(d_bits), u)) = heap.pop() {
        let d = f64::from_bits(d_bits);
        if d > dist[u] {
            continue;
        }
        let (x, y) = (u as i64 % w, u as i64 / w);
        for dy in -1..=1 {
            for dx in -1..=1 {
                if dx == 0 && dy == 0 {
                    continue;
                }
                let (nx, ny) = (x + dx, y + dy);
                let step = match rules {
                    Rules::Course => {
                        if !inside(nx, ny) {
                            continue;
                        }
                        if free(nx, ny) { 1.0 } else { 1000.0 }
                    }
                    Rules::Octile => {
                        if !free(nx, ny) {
                            continue;
                        }
                        if dx != 0 && dy != 0 {
                            if !free(x + dx, y) || !free(x, y + dy) {
                                continue;
                            }
                            std::f64::consts::SQRT_2
                        } else {
                            1.0
                        }
                    }
                };
                let v = (ny * w + nx) as usize;
                let nd = d + step;
                if nd < dist[v] {
                    dist[v] = nd;
                    heap.push((std::cmp::Reverse(nd.to_bits()), v));
                }
            }
        }
    }
    dist
}

/// Rows of a CSV file as maps from column to value.
pub fn csv_rows(path: &std::path::Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let h = r.headers().unwrap().clone();
    r.records()
        .map(|rec| {
            h.iter()
                .map(String::from)
                .zip(rec.unwrap().iter().map(String::from))
                .collect()
        })
        .collect()
}

/// Parser and system jargon a message to the user must not hold:
/// serde's, Rust's number parsers', and a bare `(os error N)`.
pub const JARGON: &[&str] = &[
    "invalid type",
    "expected u64",
    "expected f64",
    "invalid digit",
    "untagged",
    "deserialize",
];

/// The jargon `message` holds, if any.
pub fn jargon(message: &str) -> Option<String> {
    let lower = message.to_lowercase();
    if let Some(j) = JARGON.iter().find(|j| lower.contains(*j)) {
        return Some((*j).to_string());
    }
    let at = lower.find("(os error ")?;
    Some(lower[at..].chars().take(16).collect())
}
