//! A MovingAI scenario check: a map and its `.scen` file solved under
//! `octile`, each cost held against the stored optimal length.

use std::path::Path;
use std::time::{Duration, Instant};

use crate::error::{Error, Result};
use crate::grid::MovingAiMap;
use crate::plan::{Algorithm, Heuristic, ScenarioOutcome, parse_scenarios, solve_scenarios_with};

/// What a scenario check found.
#[derive(Debug, Clone)]
pub struct ScenJob {
    /// The scenario file, as named in messages.
    pub label: String,
    /// Every query solved, in file order.
    pub outcomes: Vec<ScenarioOutcome>,
    /// The search that solved them.
    pub algorithm: Algorithm,
    /// Wall time of the solving.
    pub elapsed: Duration,
}

impl ScenJob {
    /// Queries whose cost is not the stored optimal length.
    pub fn mismatched(&self) -> usize {
        self.outcomes.iter().filter(|o| !o.matched).count()
    }
}

/// Solves every `every`-th query of `scen` on `map` with `algorithm` (A*
/// with `heuristic`, or jump point search), calling `tick(done, total)`
/// after each query.
///
/// # Errors
/// [`Error::Io`] for files that cannot be read; the map's and the scenario
/// file's own errors (line and field).
pub fn scen_job(
    (map, scen): (&Path, &Path),
    (every, heuristic, algorithm): (usize, Heuristic, Algorithm),
    tick: &dyn Fn(u64, u64),
) -> Result<ScenJob> {
    let grid = MovingAiMap::load(map)?;
    let label = scen.display().to_string();
    let text = std::fs::read_to_string(scen).map_err(|source| Error::Io {
        path: scen.to_path_buf(),
        source,
    })?;
    let scenarios = parse_scenarios(&text, &label)?;
    let t0 = Instant::now();
    let outcomes = solve_scenarios_with(
        &grid,
        &scenarios,
        (every, heuristic, algorithm),
        &label,
        tick,
    )?;
    Ok(ScenJob {
        label,
        outcomes,
        algorithm,
        elapsed: t0.elapsed(),
    })
}
