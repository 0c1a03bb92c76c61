//! A seeded, structured fuzzer on stable Rust: the shipped inputs, mutated,
//! fed to every parser, the validation after it and a short run after that.
//!
//! What is fuzzed, one kind of case each:
//!
//! - `world`: a world file of `worlds/*.toml` through
//!   [`World::from_toml_str`]; then each grid preset rasterized, one case
//!   planned (a random planner, cost model and heuristic, a short time
//!   limit) with its text and figure, and driven briefly on the kinematic
//!   and on the physics body (a random drive mode and sensing);
//! - `spec`: a sweep spec of `worlds/sweeps/*.toml` through
//!   [`SweepFile::parse`] and [`SweepFile::resolve`] on ds1; then a few of
//!   its runs' queries, command lines and cost estimates, and a short drive
//!   of one;
//! - `movingai`: a MovingAI map and its scenarios of `tests/data/movingai/`
//!   (either or both mutated) through [`parse_movingai_map`] and
//!   [`parse_scenarios`]; then a few queries solved and the scenario
//!   job's text and CSV rows;
//! - `plot`: the CSV files of a folder written by `plan --svg --out` (an
//!   offline and a D* Lite plan), `run --svg --out` or `heuristics --svg
//!   --out`, one or two of them mutated, redrawn by `gridnav plot`'s
//!   [`redraw_folder`].
//!
//! The mutations are structured and drawn from a `StdRng` seeded by the
//! case's seed, so a seed is a reproducible case: numbers replaced with
//! edge values (0, -0, -1, 1e-308, 5e-324, 1e308, 1e9, nan, inf, 2^32,
//! 2^63, 2^64, ...), lines deleted, duplicated and swapped, TOML keys
//! renamed, values swapped between keys, tables duplicated (up to
//! thousands of times) or deleted, strings made empty, `..`, non-ASCII or
//! long, arrays emptied or grown, values nested deeply, the text
//! truncated, characters inserted; map cells flipped, the `width` and
//! `height` headers changed, rows dropped or duplicated, CRLF line ends;
//! CSV fields, headers, columns and rows edited. One to four per case.
//!
//! Each case runs on a thread of its own under a time budget
//! (`recv_timeout`) and a memory guard ([`crate::alloc_count::Guard`]: one
//! allocation, or the thread's live total, above the cap is caught before
//! it is made), inside `catch_unwind`. A clean `Ok` or a clean `Err` (a
//! message, no panic) passes; a panic, a case past its budget, or an
//! allocation over the cap fails the test, each failure printed with its
//! seed, what was mutated, the mutated input (the lines that differ; the
//! whole file is written under the target's `tmp/fuzz-failures/SEED/`),
//! the panic's message and the gridnav frames of its backtrace, and the
//! command that replays it alone.
//!
//! Environment (all optional):
//!
//! - `GRIDNAV_FUZZ_CASES`: the number of cases (default 200, a few seconds
//!   in release and well under a minute in debug);
//! - `GRIDNAV_FUZZ_SEED`: the first case's seed (default `0x16`); case `i`
//!   has seed `GRIDNAV_FUZZ_SEED + i`, so `GRIDNAV_FUZZ_SEED=S
//!   GRIDNAV_FUZZ_CASES=1` replays the case of seed `S` alone;
//! - `GRIDNAV_FUZZ_KIND`: only cases of one kind (`world`, `spec`,
//!   `movingai`, `plot`);
//! - `GRIDNAV_FUZZ_SECS`: a case's time budget, s (default 10 in debug,
//!   5 in release; the slowest clean case takes well under a second), plus
//!   a second for every 2 MB of its inputs;
//! - `GRIDNAV_FUZZ_CAP`: the memory cap, bytes (default 2 GiB);
//! - `GRIDNAV_FUZZ_VERBOSE=1`: print every case's steps;
//! - `GRIDNAV_FUZZ_STRICT=1`: fail on the known failures too (`KNOWN`).
//!
//! A bigger budget, in release (as `.ci/run` runs it):
//!
//! ```text
//! GRIDNAV_FUZZ_CASES=5000 cargo test --release --test integration fuzz -- --nocapture
//! ```

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, Once, mpsc};
use std::time::{Duration, Instant};

use gridnav::grid::parse_movingai_map;
use gridnav::output::bundles::{self, heuristics_outputs, plan_outputs, run_outputs};
use gridnav::output::readback::redraw_folder;
use gridnav::output::text;
use gridnav::plan::{CostModel, Heuristic, PlannerKind, parse_scenarios, solve_scenarios};
use gridnav::sim::{DriveMode, Sensing};
use gridnav::study::sweep::SweepFile;
use gridnav::study::{
    Bodies, PlanQuery, RunQuery, ScenJob, compare_heuristics, plan_query, run_query,
};
use gridnav::{OccupancyGrid, World};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use crate::alloc_count::{Guard, Trip};
use crate::support::root;

/// The most bytes a fuzzed plan's planner may need (cells times its bytes
/// a cell): below the guard's default cap of 2 GiB.
const PLAN_BYTES: f64 = 1.5e9;

/// The largest planning grid a fuzzed drive runs on, cells.
const DRIVE_CELLS: f64 = 250_000.0;

/// Failures known and reported upstream, by the start of their signature
/// (kind, what, the step or the innermost gridnav function): printed, not
/// failed, unless `GRIDNAV_FUZZ_STRICT=1`. Delete a row when its bug is
/// fixed; the default budget (seeds 22..222) then holds it fixed.
const KNOWN: &[(&str, &str)] = &[];

/// The simulated time limit of a fuzzed plan or drive, s.
const SHORT_RUN: f64 = 3.0;

/// The fuzzer's settings, from the environment.
struct Config {
    cases: u64,
    seed: u64,
    kind: Option<Kind>,
    budget: Duration,
    cap: usize,
    verbose: bool,
}

impl Config {
    fn from_env() -> Config {
        fn var<T: std::str::FromStr>(name: &str) -> Option<T> {
            let v = std::env::var(name).ok()?;
            let v = v.trim();
            let parsed = match v.strip_prefix("0x") {
                Some(hex) => u64::from_str_radix(hex, 16).ok().map(|n| n.to_string()),
                None => Some(v.to_string()),
            };
            let parsed = parsed.and_then(|s| s.parse().ok());
            assert!(parsed.is_some(), "{name}={v:?} does not parse");
            parsed
        }
        let default_secs = if cfg!(debug_assertions) { 10 } else { 5 };
        Config {
            cases: var("GRIDNAV_FUZZ_CASES").unwrap_or(200),
            seed: var("GRIDNAV_FUZZ_SEED").unwrap_or(0x16),
            kind: std::env::var("GRIDNAV_FUZZ_KIND").ok().map(|k| {
                Kind::ALL
                    .into_iter()
                    .find(|x| x.name() == k)
                    .unwrap_or_else(|| {
                        panic!("GRIDNAV_FUZZ_KIND={k:?}: world, spec, movingai or plot")
                    })
            }),
            budget: Duration::from_secs(var("GRIDNAV_FUZZ_SECS").unwrap_or(default_secs)),
            cap: var("GRIDNAV_FUZZ_CAP").unwrap_or(2 << 30),
            verbose: std::env::var("GRIDNAV_FUZZ_VERBOSE").is_ok_and(|v| v == "1"),
        }
    }
}

/// The kinds of case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    World,
    Spec,
    MovingAi,
    Plot,
}

impl Kind {
    const ALL: [Kind; 4] = [Kind::World, Kind::Spec, Kind::MovingAi, Kind::Plot];

    fn name(self) -> &'static str {
        match self {
            Kind::World => "world",
            Kind::Spec => "spec",
            Kind::MovingAi => "movingai",
            Kind::Plot => "plot",
        }
    }
}

/// A named text file.
#[derive(Debug, Clone)]
struct TextFile {
    name: String,
    text: String,
}

/// A folder of CSV files a `--svg --out` run wrote.
#[derive(Debug, Clone)]
struct Folder {
    label: String,
    files: Vec<TextFile>,
}

/// The shipped inputs the cases start from.
struct Corpus {
    worlds: Vec<TextFile>,
    specs: Vec<TextFile>,
    /// (map, scenarios) pairs.
    maps: Vec<(TextFile, TextFile)>,
    folders: Vec<Folder>,
}

fn read_text(path: &Path) -> TextFile {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let name = path
        .strip_prefix(root())
        .unwrap_or(path)
        .display()
        .to_string();
    TextFile { name, text }
}

fn toml_files(dir: &Path) -> Vec<TextFile> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    paths.iter().map(|p| read_text(p)).collect()
}

/// A world of thousands of obstacles: 2 m x 2 m with a 0.002 m robot and
/// 10 000 landmarks on every other cell of its 0.01 m grid (200 x 200
/// cells), where plan-while-drive's legs once ended without a period
/// passing and a 2 s drive took 30 s of wall time.
pub fn dense_world_text() -> String {
    let mut text = String::from(
        "name = \"dense\"\n[bounds]\nx_min = 0.0\nx_max = 2.0\ny_min = 0.0\ny_max = 2.0\n\
         [robot]\nradius = 0.002\n[[grids]]\nname = \"g\"\nresolution = 0.01\n\
         [[cases]]\nname = \"a\"\nstart = [0.005, 0.005]\ngoal = [1.985, 1.985]\ngrid = \"g\"\n\
         [[cases]]\nname = \"edge\"\nstart = [0.005, 0.005]\ngoal = [1.985, 0.005]\ngrid = \"g\"\n",
    );
    for i in 0..100 {
        for j in 0..100 {
            let (x, y) = (
                f64::from(2 * i + 1) * 0.01 + 0.005,
                f64::from(2 * j + 1) * 0.01 + 0.005,
            );
            let _ = write!(
                text,
                "[[obstacles]]\nkind = \"point\"\nat = [{x:.3}, {y:.3}]\n"
            );
        }
    }
    text
}

impl Corpus {
    fn load() -> Corpus {
        let mut worlds = toml_files(&root().join("worlds"));
        worlds.push(TextFile {
            name: "dense.toml (generated)".into(),
            text: dense_world_text(),
        });
        let specs = toml_files(&root().join("worlds/sweeps"));
        let data = crate::support::data().join("movingai");
        let maps = [
            ("maps/dao/arena.map", "scenarios/dao/arena.map.scen"),
            ("maps/dao/den312d.map", "scenarios/dao/den312d.map.scen"),
            ("maps/dao/lak303d.map", "scenarios/dao/lak303d.map.scen"),
            ("gppc/rmtst01.map", "gppc/rmtst01.map.scen"),
            (
                "maps/rooms/8room_000.map",
                "scenarios/rooms/8room_000.map.scen",
            ),
            (
                "maps/cities/Berlin_0_256.map",
                "scenarios/cities/Berlin_0_256.map.scen",
            ),
        ]
        .iter()
        .map(|(m, s)| (read_text(&data.join(m)), read_text(&data.join(s))))
        .collect();
        assert!(worlds.len() >= 5 && !specs.is_empty());
        Corpus {
            worlds,
            specs,
            maps,
            folders: folders(),
        }
    }
}

/// The folders `plan --svg --out`, `run --svg --out` and `heuristics --svg
/// --out` write on ds1, made in-process once and read back.
fn folders() -> Vec<Folder> {
    let world = World::ds1();
    let base = crate::support::scratch("fuzz-folders");
    let plan = |case: &str, planner: PlannerKind| {
        let mut q = PlanQuery::for_case(&world, case, None, CostModel::Course).unwrap();
        q.set_planner(planner);
        q.record_expanded = true;
        plan_query(&world, &q).unwrap()
    };
    plan_outputs(
        &world,
        &plan("fine-A", PlannerKind::Offline),
        &base.join("plan"),
        true,
        false,
    )
    .unwrap()
    .write()
    .unwrap();
    plan_outputs(
        &world,
        &plan("coarse-B", PlannerKind::DStarLite),
        &base.join("dstar"),
        true,
        false,
    )
    .unwrap()
    .write()
    .unwrap();
    let mut q = RunQuery::for_case(&world, "coarse-A", None).unwrap();
    q.plan.time_limit = Some(20.0);
    q.physics.truth = gridnav::world::TruthGeometry::Cells { resolution: 0.5 };
    let r = run_query(&world, &q).unwrap();
    run_outputs(&world, &r, &base.join("run"), true, false)
        .unwrap()
        .write()
        .unwrap();
    let queries: Vec<PlanQuery> = ["coarse-A", "fine-A"]
        .iter()
        .map(|c| PlanQuery::for_case(&world, c, None, CostModel::Course).unwrap())
        .collect();
    let hs: Vec<Heuristic> = ["zero", "octile", "euclidean*2"]
        .iter()
        .map(|h| h.parse().unwrap())
        .collect();
    let rows = compare_heuristics(&world, &queries, &hs).unwrap();
    heuristics_outputs(&world, &rows, &base.join("heuristics"), true, false)
        .unwrap()
        .write()
        .unwrap();
    let out = ["plan", "dstar", "run", "heuristics"]
        .iter()
        .map(|label| {
            let dir = base.join(label);
            let mut names: Vec<PathBuf> = std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|x| x == "csv"))
                .collect();
            names.sort();
            let files = names
                .iter()
                .map(|p| TextFile {
                    name: p.file_name().unwrap().to_string_lossy().into_owned(),
                    text: std::fs::read_to_string(p).unwrap(),
                })
                .collect();
            Folder {
                label: (*label).to_string(),
                files,
            }
        })
        .collect();
    let _ = std::fs::remove_dir_all(&base);
    out
}

// ---------------------------------------------------------------------------
// Mutations

/// Edge values for a number.
const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "-0.0",
    "-1",
    "1",
    "0.5",
    "2",
    "1e-308",
    "5e-324",
    "-1e-308",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e9",
    "1e18",
    "nan",
    "inf",
    "-inf",
    "NaN",
    "255",
    "65536",
    "4294967295",
    "4294967296",
    "-4294967296",
    "9223372036854775807",
    "9223372036854775808",
    "-9223372036854775808",
    "18446744073709551615",
    "18446744073709551616",
    "1e400",
    "0.000001",
    "123456789012345678901234567890",
];

/// Values of another type, for a TOML value.
const OTHER_TYPES: &[&str] = &[
    "true",
    "\"\"",
    "\"x\"",
    "[]",
    "{}",
    "[1, 2]",
    "[[1, 2], [3, 4]]",
    "{ min = [0, 0], max = [1, 1] }",
    "1979-05-27T07:32:00Z",
];

/// Edge values for a string.
fn strings(rng: &mut StdRng) -> String {
    const S: &[&str] = &[
        "",
        "..",
        concat!("..", "/", ".."),
        ".",
        "all",
        "custom",
        "/",
        "é",
        "名前",
        "🚀",
        "\u{202e}rtl",
        "a b",
        "a,b",
        "a\\\"b",
        "\\u0000",
        "\\n",
        "fine-A",
        "coarse",
        "grid",
        "octile*2",
        "zero",
        "octile/0",
        "octile*1e308",
        "1..1",
        "0..18446744073709551615",
        "1..",
        "..5",
        "default",
        "none",
        "plan-while-drive",
        "dstar-lite",
        "physics",
        "kinematic",
        "pi",
    ];
    if rng.random_bool(0.05) {
        "x".repeat(rng.random_range(1000..100_000))
    } else {
        S[rng.random_range(0..S.len())].to_string()
    }
}

fn pick<'a, T>(rng: &mut StdRng, v: &'a [T]) -> &'a T {
    &v[rng.random_range(0..v.len())]
}

/// Byte ranges of the numeric tokens of `s` (a sign included; not inside
/// a word such as `L10` or `den312d`).
fn number_spans(s: &str) -> Vec<(usize, usize)> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let word_before = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        let signed = (b[i] == b'-' || b[i] == b'+') && b.get(i + 1).is_some_and(u8::is_ascii_digit);
        if !word_before && (b[i].is_ascii_digit() || signed) {
            let start = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.' || b[i] == b'_') {
                i += 1;
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                let mut j = i + 1;
                if j < b.len() && (b[j] == b'-' || b[j] == b'+') {
                    j += 1;
                }
                if j < b.len() && b[j].is_ascii_digit() {
                    i = j;
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let word_after = i < b.len() && (b[i].is_ascii_alphabetic() || b[i] == b'_');
            if !word_after {
                out.push((start, i));
            }
        } else {
            i += 1;
        }
    }
    out
}

/// Byte ranges of the contents of the double-quoted strings of `s` (no
/// escapes followed).
fn string_spans(s: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut open = None;
    for (i, c) in s.char_indices() {
        match (c, open) {
            ('"', None) => open = Some(i + 1),
            ('"', Some(a)) => {
                out.push((a, i));
                open = None;
            }
            ('\n', Some(_)) => open = None,
            _ => {}
        }
    }
    out
}

/// The 1-based line of byte `at`.
fn line_of(s: &str, at: usize) -> usize {
    s[..at.min(s.len())].matches('\n').count() + 1
}

fn splice(s: &mut String, (a, b): (usize, usize), with: &str) -> String {
    let old: String = s[a..b].chars().take(40).collect();
    let line = line_of(s, a);
    s.replace_range(a..b, with);
    let shown: String = with.chars().take(40).collect();
    let more = if with.chars().count() > 40 {
        format!("... ({} chars)", with.chars().count())
    } else {
        String::new()
    };
    format!("line {line}: {old:?} -> {shown:?}{more}")
}

fn lines_of(s: &str) -> Vec<String> {
    s.split_inclusive('\n').map(str::to_string).collect()
}

/// A random char boundary of `s`.
fn boundary(rng: &mut StdRng, s: &str) -> usize {
    if s.is_empty() {
        return 0;
    }
    let mut at = rng.random_range(0..=s.len());
    while !s.is_char_boundary(at) {
        at -= 1;
    }
    at
}

/// Replaces a number with an edge value (or a neighbour of itself).
fn mutate_number(rng: &mut StdRng, s: &mut String, values: &[&str]) -> Option<String> {
    let in_comment = |at: usize| {
        let start = s[..at].rfind('\n').map_or(0, |n| n + 1);
        s[start..at].contains('#')
    };
    let spans: Vec<(usize, usize)> = number_spans(s)
        .into_iter()
        .filter(|&(a, _)| !in_comment(a))
        .collect();
    if spans.is_empty() {
        return None;
    }
    let span = *pick(rng, &spans);
    let new = if rng.random_bool(0.25) {
        let v: f64 = s[span.0..span.1].replace('_', "").parse().unwrap_or(0.0);
        let n = match rng.random_range(0..6) {
            0 => v - 1.0,
            1 => v + 1.0,
            2 => v * 10.0,
            3 => v * 0.1,
            4 => v * 1000.0,
            _ => v * -2.0,
        };
        if s[span.0..span.1].contains(['.', 'e']) {
            format!("{n:?}")
        } else {
            format!("{}", n as i64)
        }
    } else {
        (*pick(rng, values)).to_string()
    };
    Some(format!("number {}", splice(s, span, &new)))
}

/// Line edits: delete, duplicate (a few or many times), swap, move.
fn mutate_lines(rng: &mut StdRng, s: &mut String) -> Option<String> {
    let mut lines = lines_of(s);
    if lines.is_empty() {
        return None;
    }
    let i = rng.random_range(0..lines.len());
    let j = rng.random_range(0..lines.len());
    let what = match rng.random_range(0..4) {
        0 => {
            let l = lines.remove(i);
            format!("deleted line {}: {:?}", i + 1, l.trim_end())
        }
        1 => {
            let n = *pick(rng, &[1, 1, 2, 5, 100, 5000]);
            let l = lines[i].clone();
            let l = if l.ends_with('\n') {
                l
            } else {
                format!("{l}\n")
            };
            lines.splice(i..i, std::iter::repeat_n(l.clone(), n));
            format!("line {} {:?} repeated {n} more times", i + 1, l.trim_end())
        }
        2 => {
            lines.swap(i, j);
            format!("swapped lines {} and {}", i + 1, j + 1)
        }
        _ => {
            let l = lines.remove(i);
            let j = j.min(lines.len());
            lines.insert(j, l.clone());
            format!("moved line {} {:?} to {}", i + 1, l.trim_end(), j + 1)
        }
    };
    *s = lines.concat();
    Some(what)
}

/// Cuts the text at a random place.
#[expect(
    clippy::unnecessary_wraps,
    reason = "every edit has the same signature"
)]
fn truncate(rng: &mut StdRng, s: &mut String) -> Option<String> {
    let at = boundary(rng, s);
    let n = s.len();
    s.truncate(at);
    Some(format!(
        "truncated at byte {at} of {n} (line {})",
        line_of(s, at)
    ))
}

/// Inserts or replaces one character.
#[expect(
    clippy::unnecessary_wraps,
    reason = "every edit has the same signature"
)]
fn poke(rng: &mut StdRng, s: &mut String) -> Option<String> {
    const C: &[&str] = &[
        "\0", "\"", "'", "[", "]", "{", "}", "=", "#", ",", "\n", "\r", "\r\n", " ", "\t", "é",
        "\u{feff}", "\u{fffd}", "\\", ".", "-", "+", "e", "0", "9",
    ];
    let at = boundary(rng, s);
    let c = *pick(rng, C);
    if rng.random_bool(0.5) || at == s.len() {
        s.insert_str(at, c);
        Some(format!("inserted {c:?} at line {}", line_of(s, at)))
    } else {
        let end = at + s[at..].chars().next().map_or(0, char::len_utf8);
        Some(format!("poked {}", splice(s, (at, end), c)))
    }
}

/// The `key = value` lines of a TOML text: (line index, key, value range
/// in the line).
fn toml_pairs(lines: &[String]) -> Vec<(usize, String, (usize, usize))> {
    let mut out = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        let t = l.trim_start();
        if t.starts_with('#') || t.starts_with('[') {
            continue;
        }
        if let Some(eq) = l.find('=') {
            let key = l[..eq].trim().to_string();
            if key.is_empty() || key.contains('"') {
                continue;
            }
            let rest = &l[eq + 1..];
            let end = rest.find(" #").map_or(rest.trim_end().len(), |c| c);
            out.push((i, key, (eq + 1, eq + 1 + end)));
        }
    }
    out
}

/// TOML-aware edits: rename a key, swap values between keys, give a value
/// another type, nest a value deeply, duplicate or delete a table, edit an
/// inline array.
#[expect(
    clippy::too_many_lines,
    reason = "one match of edits, one loop of cases: read top to bottom"
)]
fn mutate_toml(rng: &mut StdRng, s: &mut String) -> Option<String> {
    let mut lines = lines_of(s);
    let pairs = toml_pairs(&lines);
    let what = match *pick(rng, &[0, 1, 1, 1, 2, 3, 4, 4, 4, 5, 5, 5, 6, 6, 7, 7, 7, 8]) {
        7 => return add_key(rng, s),
        8 => return add_event(rng, s),
        0 if !pairs.is_empty() => {
            let (i, key, _) = pick(rng, &pairs).clone();
            let other = pick(rng, &pairs).1.clone();
            let new = match rng.random_range(0..4) {
                0 => other,
                1 => format!("{key}x"),
                2 => format!("\"{}\"", strings(rng)),
                _ => key.to_uppercase(),
            };
            let l = lines[i].replacen(&key, &new, 1);
            lines[i] = l;
            format!("line {}: key {key:?} renamed {new:?}", i + 1)
        }
        1 if !pairs.is_empty() => {
            let (i, key, (a, b)) = pick(rng, &pairs).clone();
            let (j, _, (c, d)) = pick(rng, &pairs).clone();
            let v = lines[j][c..d].to_string();
            lines[i].replace_range(a..b, &v);
            format!(
                "line {}: {key} = {} (the value of line {})",
                i + 1,
                v.trim(),
                j + 1
            )
        }
        2 if !pairs.is_empty() => {
            let (i, key, (a, b)) = pick(rng, &pairs).clone();
            let v = (*pick(rng, OTHER_TYPES)).to_string();
            lines[i].replace_range(a..b, &format!(" {v}"));
            format!("line {}: {key} = {v}", i + 1)
        }
        3 if !pairs.is_empty() => {
            let (i, key, (a, b)) = pick(rng, &pairs).clone();
            let depth = *pick(rng, &[10, 100, 1000, 20_000]);
            let v = if rng.random_bool(0.5) {
                format!(" {}1{}", "[".repeat(depth), "]".repeat(depth))
            } else {
                format!(" {}1{}", "{a=".repeat(depth), "}".repeat(depth))
            };
            lines[i].replace_range(a..b, &v);
            format!("line {}: {key} nested {depth} deep", i + 1)
        }
        4 => {
            let heads: Vec<usize> = (0..lines.len())
                .filter(|&i| lines[i].trim_start().starts_with('['))
                .collect();
            if heads.is_empty() {
                return None;
            }
            let k = rng.random_range(0..heads.len());
            let (a, b) = (heads[k], heads.get(k + 1).copied().unwrap_or(lines.len()));
            let block: Vec<String> = lines[a..b].to_vec();
            let head = lines[a].trim().to_string();
            if rng.random_bool(0.3) {
                lines.drain(a..b);
                format!("deleted the table {head} of line {}", a + 1)
            } else {
                let n = *pick(rng, &[1, 1, 2, 10, 300, 3000]);
                let mut block = block;
                if block.last().is_some_and(|l| !l.ends_with('\n')) {
                    block.last_mut().unwrap().push('\n');
                }
                for _ in 0..n {
                    lines.splice(b..b, block.iter().cloned());
                }
                format!("table {head} of line {} repeated {n} more times", a + 1)
            }
        }
        5 => {
            let spans = string_spans(s);
            if spans.is_empty() {
                return None;
            }
            let span = *pick(rng, &spans);
            let new = strings(rng);
            return Some(format!("string {}", splice(s, span, &new)));
        }
        _ => {
            // An inline array: emptied, an element dropped, one repeated,
            // one added.
            let arrays: Vec<(usize, usize, usize)> = lines
                .iter()
                .enumerate()
                .filter_map(|(i, l)| {
                    let a = l.find("= [")? + 2;
                    let b = a + l[a..].find(']')?;
                    (!l[a + 1..b].contains('[')).then_some((i, a, b))
                })
                .collect();
            if arrays.is_empty() {
                return None;
            }
            let (i, a, b) = *pick(rng, &arrays);
            let items: Vec<String> = lines[i][a + 1..b]
                .split(',')
                .map(|x| x.trim().to_string())
                .filter(|x| !x.is_empty())
                .collect();
            let mut new = items.clone();
            match rng.random_range(0..4) {
                0 => new.clear(),
                1 if !new.is_empty() => {
                    new.remove(rng.random_range(0..items.len()));
                }
                2 if !new.is_empty() => {
                    let x = new[rng.random_range(0..items.len())].clone();
                    let n = *pick(rng, &[1, 2, 1000]);
                    for _ in 0..n {
                        new.push(x.clone());
                    }
                }
                _ => new.push((*pick(rng, NUMBERS)).to_string()),
            }
            let v = format!("[{}]", new.join(", "));
            let shown: String = v.chars().take(60).collect();
            lines[i].replace_range(a..=b, &v);
            format!("line {}: array [{}] -> {shown}", i + 1, items.join(", "))
        }
    };
    *s = lines.concat();
    Some(what)
}

/// The keys of a world file's tables (`worlds/README.md`), and of a
/// sweep spec (the table `""`).
const KEYS: &[(&str, &[&str])] = &[
    (
        "[robot]",
        &[
            "radius",
            "start_heading",
            "max_speed",
            "max_omega",
            "max_accel",
            "max_alpha",
            "mass",
            "inertia",
            "track_width",
            "friction",
            "rolling_resistance",
            "motor_time_constant",
        ],
    ),
    (
        "[[grids]]",
        &[
            "resolution",
            "inflation",
            "inflation_shape",
            "max_cells",
            "inflate_bounds",
        ],
    ),
    (
        "[control]",
        &[
            "controller",
            "kp_v",
            "ki_v",
            "kp_omega",
            "ki_omega",
            "integral_limit_v",
            "integral_limit_omega",
            "period",
            "waypoint_tolerance",
            "goal_tolerance",
            "turn_in_place",
            "corner_speed",
        ],
    ),
    (
        "[physics]",
        &["truth", "truth_resolution", "post_radius", "dt"],
    ),
    (
        "[physics_noise]",
        &["wheel_speed", "slip", "wheel_radius", "track_width", "mass"],
    ),
    ("[noise]", &["xy", "theta", "v", "omega"]),
    ("[[obstacles]]", &["radius", "present"]),
    ("[[events]]", &["at", "speed", "waypoints"]),
];

/// Plausible but extreme values for a key added to a table.
const KEY_VALUES: &[&str] = &[
    "1e-9",
    "1e-6",
    "0.0001",
    "0.001",
    "0.01",
    "100.0",
    "1e5",
    "1e7",
    "25000000",
    "100000000000",
    "\"shapes\"",
    "\"cells\"",
    "\"disk\"",
    "\"square\"",
    "\"p\"",
    "false",
    "[[0.0, 0.0], [1e308, 1e308]]",
];

/// Adds a key with an extreme value to one of the tables of the file (or
/// a new table at its end).
#[expect(
    clippy::unnecessary_wraps,
    reason = "every edit has the same signature"
)]
fn add_key(rng: &mut StdRng, s: &mut String) -> Option<String> {
    let (table, keys) = *pick(rng, KEYS);
    let key = *pick(rng, keys);
    let value = if rng.random_bool(0.5) {
        *pick(rng, KEY_VALUES)
    } else {
        *pick(rng, NUMBERS)
    };
    let line = format!("{key} = {value}\n");
    let heads: Vec<usize> = s
        .match_indices(table)
        .filter(|&(i, _)| i == 0 || s.as_bytes()[i - 1] == b'\n')
        .map(|(i, _)| i)
        .collect();
    if heads.is_empty() || table.starts_with("[[") && rng.random_bool(0.1) {
        if !s.ends_with('\n') {
            s.push('\n');
        }
        let _ = write!(s, "\n{table}\n{line}");
        return Some(format!("added {table} with {}", line.trim_end()));
    }
    let at = *pick(rng, &heads);
    let at = at + s[at..].find('\n').map_or(s.len() - at, |n| n + 1);
    s.insert_str(at, &line);
    Some(format!(
        "line {}: added {} to {table}",
        line_of(s, at),
        line.trim_end()
    ))
}

/// Appends an event on one of the file's obstacles, with extreme times,
/// speeds, waypoints or trigger regions.
fn add_event(rng: &mut StdRng, s: &mut String) -> Option<String> {
    let ids: Vec<String> = s
        .lines()
        .filter_map(|l| {
            let rest = l
                .trim()
                .strip_prefix("id")?
                .trim_start()
                .strip_prefix('=')?;
            Some(rest.trim().trim_matches('"').to_string())
        })
        .collect();
    if ids.is_empty() {
        return None;
    }
    let id = pick(rng, &ids).clone();
    let n = |rng: &mut StdRng| {
        if rng.random_bool(0.5) {
            (*pick(rng, &["0.0", "0.5", "1.0", "2.0", "1e-9", "1e9"])).to_string()
        } else {
            (*pick(rng, NUMBERS)).to_string()
        }
    };
    let waypoints = match rng.random_range(0..4) {
        0 => "[]".to_string(),
        1 => format!("[[{}, {}]]", n(rng), n(rng)),
        2 => {
            let k = *pick(rng, &[2, 100, 10_000]);
            let pts: Vec<String> = (0..k)
                .map(|i| format!("[{}, {}]", i % 3, (i + 1) % 2))
                .collect();
            format!("[{}]", pts.join(", "))
        }
        _ => format!("[[{}, {}], [{}, {}]]", n(rng), n(rng), n(rng), n(rng)),
    };
    let block = match rng.random_range(0..4) {
        0 => format!(
            "obstacle = \"{id}\"\naction = \"vanish\"\nat = {}\n",
            n(rng)
        ),
        1 => format!(
            "obstacle = \"{id}\"\naction = \"appear\"\nat = {}\n",
            n(rng)
        ),
        2 => format!(
            "obstacle = \"{id}\"\naction = \"move\"\nat = {}\nwaypoints = {waypoints}\nspeed = {}\n",
            n(rng),
            n(rng)
        ),
        _ => format!(
            "obstacle = \"{id}\"\naction = \"{}\"\nwhen_robot_enters = {{ min = [{}, {}], max = [{}, {}] }}\n",
            pick(rng, &["appear", "vanish", "move"]),
            n(rng),
            n(rng),
            n(rng),
            n(rng)
        ),
    };
    let copies = *pick(rng, &[1, 1, 1, 2, 50]);
    if !s.ends_with('\n') {
        s.push('\n');
    }
    for _ in 0..copies {
        let _ = write!(s, "\n[[events]]\n{block}");
    }
    let shown: String = block.replace('\n', "; ").chars().take(200).collect();
    Some(format!("appended {copies} x [[events]] {shown}"))
}

/// MovingAI map edits: header values, cells flipped, rows dropped,
/// repeated or cut, CRLF line ends.
fn mutate_map(rng: &mut StdRng, s: &mut String) -> Option<String> {
    let mut lines = lines_of(s);
    let body = lines.iter().position(|l| l.trim_end() == "map")? + 1;
    let what = match rng.random_range(0..6) {
        0 => {
            let heads: Vec<usize> = (0..body - 1)
                .filter(|&i| lines[i].starts_with("height") || lines[i].starts_with("width"))
                .collect();
            let i = *pick(rng, &heads);
            let key = lines[i].split_whitespace().next().unwrap_or("").to_string();
            let old: i64 = lines[i]
                .split_whitespace()
                .nth(1)
                .and_then(|v| v.parse().ok())
                .unwrap_or(0);
            let v = match rng.random_range(0..3) {
                0 => (old + *pick(rng, &[-1, 1, -old, 1000])).to_string(),
                1 => (*pick(rng, NUMBERS)).to_string(),
                _ => (*pick(rng, &["", "x", "1 2", "0x10", "+5", " 7", "١٢"])).to_string(),
            };
            lines[i] = format!("{key} {v}\n");
            format!("header line {}: {key} {old} -> {v:?}", i + 1)
        }
        1 => {
            let n = *pick(rng, &[1, 3, 50, 10_000]);
            let c = *pick(
                rng,
                &['.', '@', 'T', 'G', 'S', 'O', 'W', 'x', ' ', 'é', '\t'],
            );
            let mut flipped = 0;
            for _ in 0..n {
                if lines.len() <= body {
                    break;
                }
                let i = rng.random_range(body..lines.len());
                let l = lines[i].trim_end_matches(['\n', '\r']).to_string();
                if l.is_empty() {
                    continue;
                }
                let x = boundary(rng, &l).min(l.len() - 1);
                let x = (0..=x).rev().find(|&k| l.is_char_boundary(k)).unwrap_or(0);
                let end = x + l[x..].chars().next().map_or(0, char::len_utf8);
                let mut l2 = l.clone();
                l2.replace_range(x..end, &c.to_string());
                lines[i] = format!("{l2}\n");
                flipped += 1;
            }
            format!("{flipped} map cells set to {c:?}")
        }
        2 => {
            let i = rng.random_range(0..body - 1);
            let l = lines.remove(i);
            format!("header line {} {:?} deleted", i + 1, l.trim_end())
        }
        3 => {
            let heads = body - 1;
            let (i, j) = (rng.random_range(0..heads), rng.random_range(0..heads));
            lines.swap(i, j);
            format!("header lines {} and {} swapped", i + 1, j + 1)
        }
        4 => {
            *s = s.replace('\n', "\r\n");
            return Some("CRLF line ends".into());
        }
        _ => {
            if lines.len() <= body {
                return None;
            }
            let i = rng.random_range(body..lines.len());
            let l = lines[i].clone();
            let cut = boundary(rng, l.trim_end());
            match rng.random_range(0..3) {
                0 => {
                    lines[i] = format!("{}\n", &l[..cut]);
                    format!("map row at line {} cut to {cut} characters", i + 1)
                }
                1 => {
                    lines[i] = format!("{}{}", l.trim_end(), ".\n");
                    format!("map row at line {} one character longer", i + 1)
                }
                _ => {
                    lines.insert(i, l);
                    format!("map row at line {} repeated", i + 1)
                }
            }
        }
    };
    *s = lines.concat();
    Some(what)
}

/// Scenario edits: the version line, a field dropped, repeated or
/// replaced, tabs for spaces.
fn mutate_scen(rng: &mut StdRng, s: &mut String) -> Option<String> {
    let mut lines = lines_of(s);
    if lines.len() < 2 {
        return None;
    }
    let what = match rng.random_range(0..3) {
        0 => {
            let v = *pick(
                rng,
                &[
                    "version 0",
                    "version 2",
                    "version 1.0",
                    "version",
                    "",
                    "VERSION 1",
                ],
            );
            lines[0] = format!("{v}\n");
            format!("line 1 -> {v:?}")
        }
        1 => {
            let i = rng.random_range(1..lines.len());
            let mut fields: Vec<String> = lines[i]
                .trim_end()
                .split('\t')
                .map(str::to_string)
                .collect();
            let k = rng.random_range(0..fields.len());
            let how = match rng.random_range(0..3) {
                0 => {
                    fields.remove(k);
                    "dropped"
                }
                1 => {
                    let f = fields[k].clone();
                    fields.insert(k, f);
                    "repeated"
                }
                _ => {
                    fields[k] = (*pick(rng, &["", "-1", "x", "1e3", "4294967296", "nan"])).into();
                    "replaced"
                }
            };
            lines[i] = format!("{}\n", fields.join("\t"));
            format!("line {}: field {k} {how}", i + 1)
        }
        _ => {
            *s = s.replace('\t', " ");
            return Some("tabs replaced by spaces".into());
        }
    };
    *s = lines.concat();
    Some(what)
}

/// CSV edits: a field replaced, a row repeated (many times) or dropped,
/// the header's columns renamed, swapped or dropped, a column dropped from
/// every row, a field added to one row, every row dropped.
fn mutate_csv(rng: &mut StdRng, s: &mut String) -> Option<String> {
    let mut lines = lines_of(s);
    if lines.is_empty() {
        return None;
    }
    let split = |l: &str| -> Vec<String> {
        l.trim_end_matches(['\n', '\r'])
            .split(',')
            .map(str::to_string)
            .collect()
    };
    let join = |f: &[String]| format!("{}\n", f.join(","));
    let what = match rng.random_range(0..7) {
        0 | 1 if lines.len() > 1 => {
            let i = rng.random_range(1..lines.len());
            let mut f = split(&lines[i]);
            let k = rng.random_range(0..f.len());
            let column = split(&lines[0]).get(k).cloned().unwrap_or_default();
            let old = f[k].clone();
            f[k] = if rng.random_bool(0.75) {
                (*pick(rng, NUMBERS)).to_string()
            } else {
                (*pick(
                    rng,
                    &[
                        "", "\"", "\"\"", "x", "occupied", "inflated", "free", "true", "None", "é",
                        "-", "1,2",
                    ],
                ))
                .to_string()
            };
            let new = f[k].clone();
            lines[i] = join(&f);
            format!("line {}: {column} {old:?} -> {new:?}", i + 1)
        }
        2 if lines.len() > 1 => {
            let i = rng.random_range(1..lines.len());
            if rng.random_bool(0.3) {
                lines.remove(i);
                format!("row at line {} dropped", i + 1)
            } else {
                let n = *pick(rng, &[1, 10, 10_000, 200_000]);
                let l = lines[i].clone();
                lines.splice(i..i, std::iter::repeat_n(l, n));
                format!("row at line {} repeated {n} more times", i + 1)
            }
        }
        3 => {
            let mut h = split(&lines[0]);
            let k = rng.random_range(0..h.len());
            let old = h[k].clone();
            match rng.random_range(0..3) {
                0 => {
                    h[k] = format!("{old}x");
                }
                1 => {
                    let j = rng.random_range(0..h.len());
                    h.swap(k, j);
                }
                _ => {
                    h.remove(k);
                }
            }
            lines[0] = join(&h);
            format!("header column {k} ({old}) edited: {}", lines[0].trim_end())
        }
        4 => {
            let k = rng.random_range(0..split(&lines[0]).len());
            let col = split(&lines[0])[k].clone();
            for l in &mut lines {
                let mut f = split(l);
                if k < f.len() {
                    f.remove(k);
                }
                *l = join(&f);
            }
            format!("column {col} dropped from every row")
        }
        5 if lines.len() > 1 => {
            let i = rng.random_range(1..lines.len());
            let mut f = split(&lines[i]);
            f.push("0".into());
            lines[i] = join(&f);
            format!("row at line {} has a field more", i + 1)
        }
        _ => {
            lines.truncate(1);
            "every row dropped (the header kept)".into()
        }
    };
    *s = lines.concat();
    Some(what)
}

/// Which family of edits suits a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Toml,
    Map,
    Scen,
    Csv,
}

/// One to four edits of `s`, described.
fn mutate(rng: &mut StdRng, s: &mut String, format: Format) -> Vec<String> {
    let n = *pick(rng, &[1, 1, 1, 2, 2, 3, 4]);
    let mut log = Vec::new();
    let mut tries = 0;
    while log.len() < n && tries < 20 {
        tries += 1;
        let roll = rng.random_range(0..100);
        let what = if roll < 3 {
            truncate(rng, s)
        } else if roll < 8 {
            poke(rng, s)
        } else if roll < 15 {
            mutate_lines(rng, s)
        } else if roll < 50 {
            mutate_number(rng, s, NUMBERS)
        } else {
            match format {
                Format::Toml => mutate_toml(rng, s),
                Format::Map => mutate_map(rng, s),
                Format::Scen => mutate_scen(rng, s),
                Format::Csv => mutate_csv(rng, s),
            }
        };
        log.extend(what);
    }
    log
}

// ---------------------------------------------------------------------------
// Cases

/// A generated case: its inputs (original and mutated) and how.
#[derive(Debug, Clone)]
struct Case {
    seed: u64,
    kind: Kind,
    /// The base file (or folder) it was made from.
    base: String,
    /// (name, original, mutated) of every input; an unmutated one has
    /// `original == mutated`.
    inputs: Vec<(String, String, String)>,
    mutations: Vec<String>,
}

/// The rate at which a case's inputs stretch its budget, bytes per second:
/// a mutation may grow a CSV to tens of megabytes within the readers' row
/// caps, and reading it is no hang (a 46 MB `trajectory.csv` took 4.8 s on
/// a loaded 2-core machine, 2026-12-20).
const INPUT_RATE: f64 = 2e6;

impl Case {
    /// The case's time budget: `cfg`'s, plus a second for every
    /// [`INPUT_RATE`] bytes of input, so that a slow machine reading a
    /// large input is not taken for a hang.
    fn budget(&self, cfg: &Config) -> Duration {
        let bytes: usize = self.inputs.iter().map(|(_, _, t)| t.len()).sum();
        cfg.budget + Duration::from_secs_f64(bytes as f64 / INPUT_RATE)
    }

    fn generate(corpus: &Corpus, seed: u64, only: Option<Kind>) -> Case {
        let mut rng = StdRng::seed_from_u64(seed);
        let kind = only.unwrap_or_else(|| match rng.random_range(0..100) {
            0..40 => Kind::World,
            40..55 => Kind::Spec,
            55..80 => Kind::MovingAi,
            _ => Kind::Plot,
        });
        let mut mutations = Vec::new();
        let mut edit = |rng: &mut StdRng, f: &TextFile, format: Format| {
            let mut t = f.text.clone();
            for m in mutate(rng, &mut t, format) {
                mutations.push(format!("{}: {m}", f.name));
            }
            (f.name.clone(), f.text.clone(), t)
        };
        let keep = |f: &TextFile| (f.name.clone(), f.text.clone(), f.text.clone());
        let (base, inputs) = match kind {
            Kind::World => {
                let f = pick(&mut rng, &corpus.worlds);
                (f.name.clone(), vec![edit(&mut rng, f, Format::Toml)])
            }
            Kind::Spec => {
                let f = pick(&mut rng, &corpus.specs);
                (f.name.clone(), vec![edit(&mut rng, f, Format::Toml)])
            }
            Kind::MovingAi => {
                let (m, s) = pick(&mut rng, &corpus.maps);
                let which = rng.random_range(0..10);
                let map = if which < 7 {
                    edit(&mut rng, m, Format::Map)
                } else {
                    keep(m)
                };
                let scen = if which >= 5 {
                    edit(&mut rng, s, Format::Scen)
                } else {
                    keep(s)
                };
                (m.name.clone(), vec![map, scen])
            }
            Kind::Plot => {
                let folder = pick(&mut rng, &corpus.folders);
                let first = rng.random_range(0..folder.files.len());
                let second = if rng.random_bool(0.25) {
                    Some(rng.random_range(0..folder.files.len()))
                } else {
                    None
                };
                let inputs = folder
                    .files
                    .iter()
                    .enumerate()
                    .map(|(k, f)| {
                        if k == first || Some(k) == second {
                            edit(&mut rng, f, Format::Csv)
                        } else {
                            keep(f)
                        }
                    })
                    .collect();
                (format!("{} folder", folder.label), inputs)
            }
        };
        Case {
            seed,
            kind,
            base,
            inputs,
            mutations,
        }
    }

    /// Runs the case: its steps, each a clean `Ok` or `Err`.
    fn execute(&self, scratch: &Path, progress: Arc<Mutex<String>>) -> String {
        let mut rng = StdRng::seed_from_u64(self.seed ^ 0x9e37_79b9_7f4a_7c15);
        let mut log = Steps {
            log: String::new(),
            progress,
        };
        let text = |k: usize| self.inputs[k].2.as_str();
        match self.kind {
            Kind::World => {
                let label = format!("fuzz/{}", self.inputs[0].0);
                if let Some(world) = log.step("parse", || World::from_toml_str(text(0), &label)) {
                    exercise_world(&world, &mut rng, &mut log);
                }
            }
            Kind::Spec => {
                let world = World::ds1();
                let label = format!("fuzz/{}", self.inputs[0].0);
                if let Some(file) = log.step("parse", || SweepFile::parse(text(0), &label)) {
                    exercise_spec(&world, &file, &mut rng, &mut log);
                }
            }
            Kind::MovingAi => {
                let map = log.step("map", || parse_movingai_map(text(0), &self.inputs[0].0));
                let scens = log.step("scen", || parse_scenarios(text(1), &self.inputs[1].0));
                if let (Some(map), Some(scens)) = (map, scens) {
                    let every = (scens.len() / 2).max(1);
                    let h: Heuristic = pick(&mut rng, &["octile", "zero", "octile*2", "manhattan"])
                        .parse()
                        .unwrap();
                    let t0 = Instant::now();
                    if let Some(outcomes) = log.step("solve", || {
                        solve_scenarios(&map, &scens, every, h, &self.inputs[1].0)
                    }) {
                        let job = ScenJob {
                            label: self.inputs[1].0.clone(),
                            outcomes,
                            algorithm: gridnav::plan::Algorithm::AStar,
                            elapsed: t0.elapsed(),
                        };
                        let _ = text::scen_summary(&job, false);
                        let _ = text::scen_mismatches(&job, 20);
                        log.step("rows", || bundles::scen_outputs(&job, scratch, false));
                    }
                }
            }
            Kind::Plot => {
                for (name, _, t) in &self.inputs {
                    std::fs::write(scratch.join(name), t).unwrap();
                }
                if let Some(out) = log.step("redraw", || redraw_folder(scratch)) {
                    log.note(&format!("{} figures", out.paths().count()));
                }
            }
        }
        log.log
    }

    /// The inputs that differ from their originals.
    fn changed(&self) -> impl Iterator<Item = &(String, String, String)> {
        self.inputs.iter().filter(|(_, a, b)| a != b)
    }
}

/// What a case did, step by step.
struct Steps {
    log: String,
    /// The steps so far and the one running, for the report of a case
    /// that runs out of time.
    progress: Arc<Mutex<String>>,
}

impl Steps {
    /// Records a step's result, the value when it is `Ok`. A clean `Err`
    /// has a message.
    fn step<T>(&mut self, name: &str, f: impl FnOnce() -> gridnav::Result<T>) -> Option<T> {
        if let Ok(mut p) = self.progress.lock() {
            p.clone_from(&self.log);
            p.push_str(name);
            p.push_str(": (running)");
        }
        match f() {
            Ok(v) => {
                let _ = write!(self.log, "{name}: ok; ");
                Some(v)
            }
            Err(e) => {
                let msg = e.to_string();
                assert!(!msg.trim().is_empty(), "{name}: an error without a message");
                if let Some(j) = crate::support::jargon(&msg) {
                    panic!("{name}: a message in parser jargon ({j}): {msg}");
                }
                let short: String = msg.chars().take(160).collect();
                let _ = write!(self.log, "{name}: err ({short}); ");
                None
            }
        }
    }

    fn note(&mut self, s: &str) {
        let _ = write!(self.log, "{s}; ");
    }
}

fn heuristic(rng: &mut StdRng) -> Heuristic {
    pick(
        rng,
        &[
            "octile",
            "zero",
            "euclidean",
            "manhattan*2",
            "chebyshev*0",
            "octile*1000",
        ],
    )
    .parse()
    .unwrap()
}

/// A parsed world's grids, a plan of one case, and a short drive of it on
/// each body.
fn exercise_world(world: &World, rng: &mut StdRng, log: &mut Steps) {
    for g in world.grids.iter().take(3) {
        if let Some(grid) = log.step(&format!("grid ({})", g.name), || {
            OccupancyGrid::from_world(world, &g.params)
        }) {
            let _ = text::describe_grid(world, &g.name, &g.params, &grid);
        }
    }
    if world.cases.is_empty() {
        return;
    }
    let case = world.cases[rng.random_range(0..world.cases.len())]
        .name
        .clone();
    let model = *pick(rng, &CostModel::ALL);
    let planner = *pick(rng, &PlannerKind::ALL);
    if let Some(mut q) = log.step("plan query", || {
        PlanQuery::for_case(world, &case, None, model)
    }) {
        q.set_planner(planner);
        // The library plans within its own memory cap (8 GiB); the
        // fuzzer's guard is smaller, so a plan it would need more for is
        // not fuzzed (a D* Lite plan on a 24-million-cell grid is legal).
        let (w, h) = gridnav::grid::grid_size(&world.bounds, q.params.resolution);
        let need = w * h * planner.bytes_per_cell() as f64;
        if need > PLAN_BYTES {
            log.note(&format!("no plan: {planner} needs about {need:.1e} bytes"));
            return;
        }
        if rng.random_bool(0.3) {
            q.heuristic = heuristic(rng);
        }
        q.record_expanded = rng.random_bool(0.5);
        q.time_limit = Some(SHORT_RUN);
        if rng.random_bool(0.2) {
            q.sensor_range = Some(*pick(rng, &[0.01, 0.5, 3.0, 1e6]));
        }
        let name = format!(
            "plan {} ({case}, {}, {}, sensor range {:?}, time limit {:?})",
            q.planner, q.model, q.heuristic, q.sensor_range, q.time_limit
        );
        if let Some(r) = log.step(&name, || plan_query(world, &q)) {
            let _ = text::describe_plan(world, &r, false);
            if r.grid.len() <= 1 << 20 {
                let _ = text::plan_ascii(&r);
            }
            log.step("plan svg", || bundles::plan_files(world, &r, false).svgs());
        }
    }
    // Drives on a grid of more than DRIVE_CELLS cells take longer than a
    // case's budget without being stuck: they are not fuzzed.
    let cells = world
        .cases
        .iter()
        .find(|c| c.name == case)
        .and_then(|c| world.grid(&c.grid).ok())
        .map_or(0.0, |g| {
            (world.bounds.width() / g.params.resolution).ceil()
                * (world.bounds.height() / g.params.resolution).ceil()
        });
    if cells > DRIVE_CELLS {
        log.note(&format!("no drive: {cells} cells"));
        return;
    }
    let mode = *pick(rng, &DriveMode::ALL);
    for body in [Bodies::Kinematic, Bodies::Physics] {
        let Some(mut q) = log.step("run query", || RunQuery::for_case(world, &case, None)) else {
            return;
        };
        q.plan.set_planner(planner);
        q.plan.time_limit = Some(SHORT_RUN);
        q.mode = mode;
        q.model = body;
        q.sensing = *pick(rng, &Sensing::ALL);
        q.seed = rng.random();
        let name = format!(
            "run {body} {mode} {} ({case}, {}, {}, sensing {})",
            q.plan.planner, q.plan.model, q.plan.heuristic, q.sensing
        );
        if let Some(r) = log.step(&name, || run_query(world, &q)) {
            log.note(&format!("{:?}", r.drive.outcome));
            let _ = text::describe_run(world, &r, false);
            log.step("run svg", || bundles::run_files(world, &r, false).svgs());
        }
    }
}

/// A parsed spec resolved on `world`, a few of its runs' queries, and a
/// short drive of one.
fn exercise_spec(world: &World, file: &SweepFile, rng: &mut StdRng, log: &mut Steps) {
    let file = if rng.random_bool(0.2) {
        SweepFile::default().overridden_by(file)
    } else {
        file.clone()
    };
    let Some(spec) = log.step("resolve", || file.resolve(world)) else {
        return;
    };
    let n = spec.len();
    log.note(&format!("{n} runs"));
    if n == 0 {
        return;
    }
    let mut indices = vec![0, n - 1, rng.random_range(0..n)];
    indices.dedup();
    let last = indices.len() - 1;
    for (k, i) in indices.into_iter().enumerate() {
        let _ = spec.cost_estimate(world, i);
        let p = spec.point(i);
        let Some(mut q) = log.step(&format!("query ({i})"), || spec.query(world, &p)) else {
            continue;
        };
        let _ = spec.command(Some("fuzz.toml"), &q);
        if k == last {
            q.plan.time_limit = Some(SHORT_RUN);
            q.model = *pick(rng, &[Bodies::Kinematic, Bodies::Physics]);
            if let Some(r) = log.step(&format!("run ({i})"), || run_query(world, &q)) {
                log.note(&format!("{:?}", r.drive.outcome));
            }
        }
    }
}

// ---------------------------------------------------------------------------
// Running a case under guard

/// How a case ended.
enum Verdict {
    /// A clean `Ok` or `Err` in every step: what they did, and the
    /// thread's highest live total, bytes.
    Clean(String, usize),
    /// A panic: message, location, backtrace.
    Panic(String, String, String),
    /// Past its time budget: the steps it had done and the one it was in,
    /// and the backtrace of its next allocation, when it made one in the
    /// grace period.
    Hang(Duration, String, Option<String>),
    /// An allocation over the cap: why, bytes, backtrace.
    Alloc(Trip, usize, String),
}

thread_local! {
    /// Whether this thread runs a fuzz case (the panic hook records its
    /// panics instead of printing them).
    static IN_CASE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    /// The last panic of this thread: message, location, backtrace.
    static LAST_PANIC: RefCell<Option<(String, String, String)>> = const { RefCell::new(None) };
}

/// Installs, once, a panic hook that records a fuzz case's panic (and
/// passes every other thread's panic to the previous hook).
fn install_panic_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !IN_CASE.with(std::cell::Cell::get) {
                previous(info);
                return;
            }
            // The guard is lifted while the hook allocates (a backtrace).
            let g = Guard::leave();
            let message = info
                .payload()
                .downcast_ref::<&str>()
                .map(|s| (*s).to_string())
                .or_else(|| info.payload().downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "(a non-string payload)".into());
            let location = info
                .location()
                .map(|l| format!("{}:{}:{}", l.file(), l.line(), l.column()))
                .unwrap_or_default();
            let bt = std::backtrace::Backtrace::force_capture().to_string();
            LAST_PANIC.with(|p| *p.borrow_mut() = Some((message, location, bt)));
            Guard::restore(g);
        }));
    });
}

/// Hung cases whose thread could not be stopped (it never allocated
/// again): each keeps a core busy until the test binary exits.
static SPINNING: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// How many such threads end the fuzzing early (the machine is not ours
/// alone).
const MOST_SPINNING: usize = 2;

/// Runs `case` on a thread of its own under `cfg`'s budget and cap.
fn run_guarded(case: &Arc<Case>, cfg: &Config, scratch: &Path) -> Verdict {
    let guard = Guard::new(cfg.cap);
    let (tx, rx) = mpsc::channel();
    let c = Arc::clone(case);
    let dir = scratch.to_path_buf();
    let progress = Arc::new(Mutex::new(String::new()));
    let p = Arc::clone(&progress);
    let spawned = std::thread::Builder::new()
        .name(format!("fuzz-seed-{}", case.seed))
        .stack_size(8 << 20)
        .spawn(move || {
            IN_CASE.with(|f| f.set(true));
            guard.enter();
            let r = catch_unwind(AssertUnwindSafe(|| c.execute(&dir, p)));
            Guard::leave();
            let v = if let Ok(log) = r {
                Verdict::Clean(log, guard.peak())
            } else {
                let (m, l, b) = LAST_PANIC
                    .with(|p| p.borrow_mut().take())
                    .unwrap_or_default();
                Verdict::Panic(m, l, b)
            };
            let _ = tx.send(v);
        });
    spawned.expect("spawn a fuzz thread");
    let t0 = Instant::now();
    loop {
        match rx.recv_timeout(Duration::from_millis(20)) {
            Ok(v) => return v,
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Verdict::Panic(
                    "the case's thread died".into(),
                    String::new(),
                    String::new(),
                );
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
        }
        if let Some((trip, size, bt)) = guard.tripped() {
            return Verdict::Alloc(trip, size, bt);
        }
        if t0.elapsed() > case.budget(cfg) {
            // Stop it at its next allocation, and wait a little for the
            // backtrace of where it was.
            guard.cancel();
            let at = progress.lock().map(|p| p.clone()).unwrap_or_default();
            let grace = Instant::now();
            while grace.elapsed() < Duration::from_secs(2) {
                if let Some((_, _, bt)) = guard.tripped() {
                    return Verdict::Hang(t0.elapsed(), at, Some(bt));
                }
                if let Ok(v) = rx.recv_timeout(Duration::from_millis(20)) {
                    // It finished in the grace period: still too slow.
                    drop(v);
                    return Verdict::Hang(t0.elapsed(), at, None);
                }
            }
            // Neither done nor stopped: it spins (or blocks) for good.
            SPINNING.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            return Verdict::Hang(t0.elapsed(), at, None);
        }
    }
}

// ---------------------------------------------------------------------------
// Reporting

/// The frames of a backtrace inside gridnav's library (not the fuzzer,
/// not std, not a dependency), innermost first: "function at
/// src/file:line". A frame is told by its file (a release build's line
/// tables name functions without their module path).
fn gridnav_frames(bt: &str) -> Vec<String> {
    let ours = concat!(env!("CARGO_MANIFEST_DIR"), "/src/");
    let mut out = Vec::new();
    let mut symbol = "";
    for l in bt.lines() {
        let l = l.trim();
        if let Some(at) = l.strip_prefix("at ") {
            let file = at
                .strip_prefix("./src/")
                .or_else(|| at.strip_prefix(ours))
                .or_else(|| at.strip_prefix("src/"));
            if let Some(file) = file {
                let f = symbol.rsplit_once("::h").map_or(symbol, |(a, _)| a);
                let f = f.split('<').next().unwrap_or(f);
                out.push(format!("{f} at src/{file}"));
            }
        } else {
            symbol = l.split_once(": ").map_or(l, |(n, f)| {
                if n.chars().all(|c| c.is_ascii_digit()) {
                    f
                } else {
                    l
                }
            });
        }
    }
    out
}

/// A failure's signature: what went wrong and the innermost gridnav
/// function it went wrong in (no line numbers, so that it survives edits).
fn signature(kind: Kind, v: &Verdict) -> String {
    // The innermost gridnav function and its file, without the line.
    let innermost = |bt: &str| {
        gridnav_frames(bt).first().map_or_else(
            || "(no gridnav frame)".into(),
            |f| {
                let file = f.split_once(" at ").map_or("", |(_, at)| at);
                let file = file.split(':').next().unwrap_or("");
                // The function (a closure's: the one it is in), without
                // its module path or generics.
                let name = gridnav_frames(bt)
                    .iter()
                    .map(|g| {
                        let g = g.split(" at ").next().unwrap_or("");
                        let g = g.split('<').next().unwrap_or(g);
                        g.rsplit("::")
                            .find(|p| !p.starts_with('{'))
                            .unwrap_or("")
                            .to_string()
                    })
                    .find(|g| !g.is_empty() && !g.starts_with('{'))
                    .unwrap_or_default();
                format!("{name} ({file})")
            },
        )
    };
    match v {
        Verdict::Clean(..) => String::new(),
        Verdict::Panic(m, _, bt) => {
            let m: String = m
                .chars()
                .map(|c| if c.is_ascii_digit() { '#' } else { c })
                .take(80)
                .collect();
            format!("{} panic in {}: {m}", kind.name(), innermost(bt))
        }
        Verdict::Hang(_, at, bt) => {
            // The running step's name, without its details in brackets.
            let step = at.rsplit("; ").next().unwrap_or("");
            let step = step
                .split(" (")
                .next()
                .unwrap_or(step)
                .trim_end_matches(':');
            format!(
                "{} hang in step `{step}` in {}",
                kind.name(),
                bt.as_deref()
                    .map_or("(no allocation after the budget)".into(), innermost)
            )
        }
        Verdict::Alloc(t, _, bt) => format!("{} alloc ({t:?}) in {}", kind.name(), innermost(bt)),
    }
}

/// The lines of `new` that differ from `old` (the middle between their
/// common first and last lines), at most `most` of each.
fn line_diff(old: &str, new: &str, most: usize) -> String {
    let a: Vec<&str> = old.lines().collect();
    let b: Vec<&str> = new.lines().collect();
    let head = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let tail = a[head..]
        .iter()
        .rev()
        .zip(b[head..].iter().rev())
        .take_while(|(x, y)| x == y)
        .count();
    let (a_mid, b_mid) = (&a[head..a.len() - tail], &b[head..b.len() - tail]);
    let mut s = format!(
        "    @@ line {}: {} lines -> {} lines (of {} -> {})\n",
        head + 1,
        a_mid.len(),
        b_mid.len(),
        a.len(),
        b.len()
    );
    let clip = |l: &str| -> String {
        if l.chars().count() > 200 {
            format!(
                "{}... ({} chars)",
                l.chars().take(200).collect::<String>(),
                l.chars().count()
            )
        } else {
            l.to_string()
        }
    };
    for l in a_mid.iter().take(most) {
        let _ = writeln!(s, "    - {}", clip(l));
    }
    if a_mid.len() > most {
        let _ = writeln!(s, "    - ... {} more", a_mid.len() - most);
    }
    for l in b_mid.iter().take(most) {
        let _ = writeln!(s, "    + {}", clip(l));
    }
    if b_mid.len() > most {
        let _ = writeln!(s, "    + ... {} more", b_mid.len() - most);
    }
    if new.len() < old.len() && old.starts_with(new) {
        let _ = writeln!(s, "    (the file ends after byte {})", new.len());
    }
    s
}

/// A failure, printed in full: seed, mutations, the inputs' changed lines,
/// what happened and where, and how to replay it.
fn describe(case: &Case, v: &Verdict, cfg: &Config) -> String {
    let mut s = String::new();
    let what = match v {
        Verdict::Clean(..) => unreachable!(),
        Verdict::Panic(m, l, _) => format!("PANIC at {l}: {m}"),
        Verdict::Hang(t, at, _) => format!(
            "HANG: still running after {:.1} s (budget {:.1} s); steps: {at}",
            t.as_secs_f64(),
            case.budget(cfg).as_secs_f64()
        ),
        Verdict::Alloc(Trip::Single, n, _) => {
            format!("ALLOC: one allocation of {n} bytes (cap {} bytes)", cfg.cap)
        }
        Verdict::Alloc(t, n, _) => format!(
            "ALLOC: {t:?} above the cap of {} bytes (at an allocation of {n} bytes)",
            cfg.cap
        ),
    };
    let _ = writeln!(
        s,
        "fuzz case seed {} ({}, from {}): {what}",
        case.seed,
        case.kind.name(),
        case.base
    );
    for m in &case.mutations {
        let _ = writeln!(s, "  mutation: {m}");
    }
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("fuzz-failures")
        .join(case.seed.to_string());
    let _ = std::fs::create_dir_all(&dir);
    for (name, old, new) in case.changed() {
        let file = dir.join(Path::new(name).file_name().unwrap_or_default());
        let _ = std::fs::write(&file, new);
        let _ = writeln!(
            s,
            "  mutated input {name} (whole file: {}):",
            file.display()
        );
        s.push_str(&line_diff(old, new, 12));
    }
    let bt = match v {
        Verdict::Panic(_, _, bt) | Verdict::Alloc(_, _, bt) | Verdict::Hang(_, _, Some(bt)) => {
            bt.as_str()
        }
        _ => "",
    };
    let frames = gridnav_frames(bt);
    if !frames.is_empty() {
        let _ = writeln!(s, "  gridnav frames, innermost first:");
        for f in frames.iter().take(12) {
            let _ = writeln!(s, "    {f}");
        }
    }
    let _ = writeln!(
        s,
        "  replay: GRIDNAV_FUZZ_SEED={} GRIDNAV_FUZZ_CASES=1{} cargo test --release --test integration fuzz",
        case.seed,
        cfg.kind
            .map(|k| format!(" GRIDNAV_FUZZ_KIND={}", k.name()))
            .unwrap_or_default()
    );
    s
}

#[expect(
    clippy::too_many_lines,
    reason = "one match of edits, one loop of cases: read top to bottom"
)]
#[test]
fn fuzz_mutated_inputs_never_panic_hang_or_overallocate() {
    let cfg = Config::from_env();
    install_panic_hook();
    let t0 = Instant::now();
    let corpus = Corpus::load();
    let setup = t0.elapsed();
    let scratch_root = crate::support::scratch("fuzz");
    // By signature: the failures' descriptions and seeds.
    let mut failures: BTreeMap<String, (String, Vec<u64>)> = BTreeMap::new();
    let mut tally: BTreeMap<(Kind, &str), u64> = BTreeMap::new();
    let mut slowest = (Duration::ZERO, 0);
    let mut largest = (0, 0);
    let mut stopped = None;
    for i in 0..cfg.cases {
        if SPINNING.load(std::sync::atomic::Ordering::SeqCst) >= MOST_SPINNING {
            stopped = Some(i);
            break;
        }
        let seed = cfg.seed.wrapping_add(i);
        let case = Arc::new(Case::generate(&corpus, seed, cfg.kind));
        let dir = scratch_root.join(seed.to_string());
        std::fs::create_dir_all(&dir).unwrap();
        let t = Instant::now();
        let v = run_guarded(&case, &cfg, &dir);
        let took = t.elapsed();
        if took > slowest.0 {
            slowest = (took, seed);
        }
        match &v {
            Verdict::Clean(log, peak) => {
                if *peak > largest.0 {
                    largest = (*peak, seed);
                }
                let outcome =
                    if log.starts_with("parse: ok") || log.starts_with("map: ok; scen: ok") {
                        "parsed"
                    } else if case.kind == Kind::Plot && log.starts_with("redraw: ok") {
                        "redrawn"
                    } else {
                        "refused"
                    };
                *tally.entry((case.kind, outcome)).or_default() += 1;
                if cfg.verbose {
                    eprintln!("seed {seed} ({}, {}): {log}", case.kind.name(), case.base);
                    for m in &case.mutations {
                        eprintln!("    {m}");
                    }
                }
                let _ = std::fs::remove_dir_all(&dir);
            }
            bad => {
                *tally.entry((case.kind, "FAILED")).or_default() += 1;
                let sig = signature(case.kind, bad);
                let e = failures
                    .entry(sig)
                    .or_insert_with(|| (describe(&case, bad, &cfg), Vec::new()));
                e.1.push(seed);
                if cfg.verbose {
                    eprintln!("seed {seed}: FAILED");
                }
            }
        }
    }
    let ran = stopped.unwrap_or(cfg.cases);
    let mut summary = format!(
        "fuzz: {ran} cases from seed {} in {:.1} s (setup {:.1} s; slowest {:.2} s, seed {}; \
         largest live total {:.1} MiB, seed {}):",
        cfg.seed,
        t0.elapsed().as_secs_f64(),
        setup.as_secs_f64(),
        slowest.0.as_secs_f64(),
        slowest.1,
        largest.0 as f64 / f64::from(1 << 20),
        largest.1
    );
    for ((kind, outcome), n) in &tally {
        let _ = write!(summary, " {} {outcome} {n},", kind.name());
    }
    summary.pop();
    if let Some(i) = stopped {
        let _ = write!(
            summary,
            "\nstopped early, before case {i} of {}: {MOST_SPINNING} hung threads could not be stopped",
            cfg.cases
        );
    }
    eprintln!("{summary}");
    let strict = std::env::var("GRIDNAV_FUZZ_STRICT").is_ok_and(|v| v == "1");
    if !strict {
        failures.retain(|sig, (_, seeds)| {
            let known = KNOWN.iter().find(|(k, _)| sig.starts_with(k));
            if let Some((_, note)) = known {
                eprintln!("fuzz: known failure {sig} (seeds {seeds:?}): {note}");
            }
            known.is_none()
        });
    }
    if !failures.is_empty() {
        let mut report = format!("{summary}\n{} distinct failures:\n", failures.len());
        for (sig, (text, seeds)) in &failures {
            let _ = writeln!(
                report,
                "\n== {sig}\n   {} cases, seeds {:?}\n{text}",
                seeds.len(),
                &seeds[..seeds.len().min(20)]
            );
        }
        panic!("{report}");
    }
    let _ = std::fs::remove_dir_all(&scratch_root);
}
