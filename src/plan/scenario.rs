//! MovingAI `.scen` scenario files, and checking A* (or jump point search)
//! against their optimal lengths (format in `shared/benchmarks/movingai/FORMAT.md`).
//!
//! A version-1 line has 9 whitespace-separated fields: bucket, map, map
//! width, map height, start x, start y, goal x, goal y, optimal length; a
//! legacy version-0 file has no version line and 7 fields (no width and
//! height). Coordinates are MovingAI's (y down from the top row). Lengths
//! are octile costs; an unsolvable query is stored as 0.

use std::time::Instant;

use super::{Algorithm, CostModel, Heuristic, OfflinePlanner, SearchStats};
use crate::error::{Error, Result};
use crate::grid::MovingAiMap;

/// One benchmark query.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// 1-based line of the query in its file.
    pub line: usize,
    /// Bucket (`floor(optimal / 4)`).
    pub bucket: u32,
    /// The map the file names.
    pub map: String,
    /// The map width the file declares (`None` in version 0).
    pub map_width: Option<u32>,
    /// The map height the file declares (`None` in version 0).
    pub map_height: Option<u32>,
    /// Start column.
    pub start_x: u32,
    /// Start row, counted down from the top.
    pub start_y: u32,
    /// Goal column.
    pub goal_x: u32,
    /// Goal row, counted down from the top.
    pub goal_y: u32,
    /// Optimal octile length (0 when unsolvable).
    pub optimal: f64,
}

/// Parses a `.scen` file.
///
/// # Errors
/// [`Error::Line`] naming the line for a wrong field count or a field that
/// does not parse.
///
/// ```
/// let text = "version 1\n0\tm.map\t4\t4\t0\t0\t3\t0\t3.00000000\n";
/// let s = gridnav::plan::parse_scenarios(text, "m.map.scen").unwrap();
/// assert_eq!(s.len(), 1);
/// assert_eq!((s[0].goal_x, s[0].optimal), (3, 3.0));
/// ```
pub fn parse_scenarios(text: &str, file: &str) -> Result<Vec<Scenario>> {
    let err = |line: usize, message: String| Error::Line {
        file: file.to_string(),
        line,
        message,
    };
    let mut out = Vec::new();
    let mut fields_per_line = 7;
    for (i, raw) in text.lines().enumerate() {
        let n = i + 1;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if i == 0 && line.starts_with("version") {
            match line.split_whitespace().nth(1) {
                Some("1" | "1.0") => fields_per_line = 9,
                Some("0" | "0.0") => fields_per_line = 7,
                v => {
                    return Err(err(n, format!("version is {v:?}, expected 1 or 1.0")));
                }
            }
            continue;
        }
        let f: Vec<&str> = line.split_whitespace().collect();
        out.push(scenario_line(&f, n, fields_per_line, file)?);
    }
    if out.is_empty() {
        return Err(err(
            text.lines().count().max(1),
            "no scenario line, expected at least one query (bucket, map, ..., optimal length) after the version line".to_string(),
        ));
    }
    Ok(out)
}

/// One query line of a `.scen` file, its fields `f` (split at white
/// space), `n` its line number: the bucket, the map (and its size in a
/// version 1 file's 9 fields), start, goal and optimal length.
fn scenario_line(f: &[&str], n: usize, fields_per_line: usize, file: &str) -> Result<Scenario> {
    let err = |line: usize, message: String| Error::Line {
        file: file.to_string(),
        line,
        message,
    };
    if f.len() != fields_per_line {
        return Err(err(
            n,
            format!(
                "{} fields, expected {fields_per_line} (bucket, map,{} start x, start y, goal x, goal y, optimal length)",
                f.len(),
                if fields_per_line == 9 {
                    " width, height,"
                } else {
                    ""
                }
            ),
        ));
    }
    let int = |k: usize, name: &str| -> Result<u32> {
        f[k].parse().map_err(|_| {
            err(
                n,
                format!("{name} is {:?}, expected a whole number >= 0", f[k]),
            )
        })
    };
    let (w, h, c) = if fields_per_line == 9 {
        (Some(int(2, "map width")?), Some(int(3, "map height")?), 4)
    } else {
        (None, None, 2)
    };
    let optimal: f64 = f[c + 4]
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite() && *v >= 0.0)
        .ok_or_else(|| {
            err(
                n,
                format!("optimal length is {:?}, expected a number >= 0", f[c + 4]),
            )
        })?;
    Ok(Scenario {
        line: n,
        bucket: int(0, "bucket")?,
        map: f[1].to_string(),
        map_width: w,
        map_height: h,
        start_x: int(c, "start x")?,
        start_y: int(c + 1, "start y")?,
        goal_x: int(c + 2, "goal x")?,
        goal_y: int(c + 3, "goal y")?,
        optimal,
    })
}

/// Whether a computed cost (`None`: no path) agrees with a stored optimal
/// length: within `1e-4 · max(1, expected)`, and "no path" matches 0.
pub fn length_matches(computed: Option<f64>, expected: f64) -> bool {
    match computed {
        None => expected == 0.0,
        Some(c) => (c - expected).abs() <= 1e-4 * expected.max(1.0),
    }
}

/// The result of one query.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioOutcome {
    /// The query.
    pub scenario: Scenario,
    /// The cost the search found (`None`: no path).
    pub cost: Option<f64>,
    /// Whether it agrees with the stored length.
    pub matched: bool,
    /// Search effort.
    pub stats: SearchStats,
}

/// Solves every `every`-th scenario (the 1st, the `every+1`-th, ...) on
/// `map` under `octile` with `heuristic`, reusing one planner.
///
/// # Errors
/// [`Error::Line`] when a scenario declares another map size, or its start
/// or goal is outside the map or on a blocked cell.
pub fn solve_scenarios(
    map: &MovingAiMap,
    scenarios: &[Scenario],
    every: usize,
    heuristic: Heuristic,
    file: &str,
) -> Result<Vec<ScenarioOutcome>> {
    let how = (every, heuristic, Algorithm::AStar);
    solve_scenarios_with(map, scenarios, how, file, &|_, _| ())
}

/// [`solve_scenarios`] with `algorithm` (jump point search ignores the
/// heuristic: it searches with octile's), calling `tick(done, total)`
/// after each query solved (a progress bar's door).
///
/// # Errors
/// As [`solve_scenarios`].
pub fn solve_scenarios_with(
    map: &MovingAiMap,
    scenarios: &[Scenario],
    (every, heuristic, algorithm): (usize, Heuristic, Algorithm),
    file: &str,
    tick: &dyn Fn(u64, u64),
) -> Result<Vec<ScenarioOutcome>> {
    let total = scenarios.len().div_ceil(every.max(1)) as u64;
    let err = |line: usize, message: String| Error::Line {
        file: file.to_string(),
        line,
        message,
    };
    let mut planner = OfflinePlanner::new(&map.grid, CostModel::Octile, algorithm)?;
    let mut out = Vec::with_capacity(scenarios.len() / every.max(1) + 1);
    for s in scenarios.iter().step_by(every.max(1)) {
        if let (Some(w), Some(h)) = (s.map_width, s.map_height)
            && (w, h) != (map.width(), map.height())
        {
            return Err(err(
                s.line,
                format!(
                    "declares a {w} x {h} map, but the map is {} x {}",
                    map.width(),
                    map.height()
                ),
            ));
        }
        let cell = |what: &str, x: u32, y: u32| {
            let c = map
                .cell(x, y)
                .ok_or_else(|| err(s.line, format!("{what} ({x}, {y}) is outside the map")))?;
            if CostModel::Octile.passable(map.grid.state(c)) {
                Ok(c)
            } else {
                Err(err(
                    s.line,
                    format!("{what} ({x}, {y}) is on a blocked cell"),
                ))
            }
        };
        let start = cell("start", s.start_x, s.start_y)?;
        let goal = cell("goal", s.goal_x, s.goal_y)?;
        let t0 = Instant::now();
        let (cost, mut stats) = planner.search(start, goal, heuristic);
        stats.elapsed = t0.elapsed();
        out.push(ScenarioOutcome {
            matched: length_matches(cost, s.optimal),
            scenario: s.clone(),
            cost,
            stats,
        });
        tick(out.len() as u64, total);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_scenarios_wrong_field_count_names_line() {
        let e = parse_scenarios("version 1\n0\tm.map\t4\t4\t0\t0\t3\n", "s.scen")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("s.scen:2: 7 fields, expected 9"), "{e}");
    }

    #[test]
    fn parse_scenarios_version_zero_has_seven_fields() {
        let s = parse_scenarios("0 m.map 0 0 1 1 1.41421\n", "s.scen").unwrap();
        assert_eq!(s[0].map_width, None);
        assert_eq!((s[0].goal_x, s[0].goal_y), (1, 1));
    }

    #[test]
    fn length_matches_uses_relative_tolerance_and_zero_for_unsolvable() {
        assert!(length_matches(Some(1179.80001), 1179.8));
        assert!(!length_matches(Some(1179.95), 1179.8));
        assert!(length_matches(None, 0.0));
        assert!(!length_matches(None, 3.0));
        assert!(length_matches(Some(0.0), 0.0));
    }
}
