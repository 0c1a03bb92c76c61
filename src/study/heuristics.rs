//! The heuristic comparison (the assignment's question 2) and the
//! replanners' effort on a world's cases.

use super::{PlanQuery, PlanReport, plan_on, plan_query};
use crate::error::Result;
use crate::grid::OccupancyGrid;
use crate::plan::{
    AStar, CostModel, Heuristic, HeuristicKind, OfflinePlanner, Outcome, PlannerKind,
};
use crate::world::World;

/// One row of the heuristic comparison.
#[derive(Debug, Clone)]
pub struct HeuristicComparison {
    /// The planning report with this heuristic.
    pub report: PlanReport,
    /// Whether the heuristic is admissible under the query's cost model.
    pub admissible: bool,
    /// The optimal cost (Dijkstra's), `None` when no path.
    pub optimal_cost: Option<f64>,
    /// Whether the path has the optimal cost (within 1e-9).
    pub optimal: bool,
    /// Whether the path is cell for cell the one Dijkstra's algorithm finds.
    pub same_path_as_dijkstra: bool,
}

/// The heuristics the comparison uses by default: every kind unscaled, the
/// assignment write-up's Euclidean/2 and Manhattan/3, and the largest
/// admissible scalings of Euclidean and Manhattan under `course`.
pub fn default_heuristics() -> Vec<Heuristic> {
    let k = |kind, scale| Heuristic { kind, scale };
    vec![
        k(HeuristicKind::Zero, 1.0),
        k(HeuristicKind::Chebyshev, 1.0),
        k(HeuristicKind::Octile, 1.0),
        k(HeuristicKind::Euclidean, 1.0),
        k(HeuristicKind::Manhattan, 1.0),
        k(HeuristicKind::Euclidean, 0.5),
        k(HeuristicKind::Manhattan, 0.5),
        k(HeuristicKind::Manhattan, 1.0 / 3.0),
    ]
}

/// D* Lite against repeated A* on one case under one cost model: cells
/// expanded over the whole run by each.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplannerEffort {
    /// The case.
    pub case: String,
    /// The cost model.
    pub model: CostModel,
    /// D* Lite's run.
    pub dstar: Effort,
    /// Repeated A*'s run.
    pub astar: Effort,
}

/// How a replanning run ended and what it cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Effort {
    /// How the run ended.
    pub outcome: Outcome,
    /// Cells expanded over the whole run.
    pub expanded: u64,
}

/// Runs D* Lite and repeated A* on every case of `world` under both cost
/// models, with `sensor_range` metres (`None`: one cell side).
///
/// # Errors
/// As [`plan_query`].
pub fn compare_replanners(
    world: &World,
    sensor_range: Option<f64>,
) -> Result<Vec<ReplannerEffort>> {
    let mut rows = Vec::new();
    for case in &world.cases {
        for model in [CostModel::Octile, CostModel::Course] {
            let mut query = PlanQuery::for_case(world, &case.name, None, model)?;
            query.sensor_range = sensor_range;
            let mut run = |planner| -> Result<Effort> {
                query.planner = planner;
                let report = plan_query(world, &query)?;
                Ok(Effort {
                    outcome: report.outcome,
                    expanded: report.stats.expanded,
                })
            };
            let dstar = run(PlannerKind::DStarLite)?;
            let astar = run(PlannerKind::ReplanAStar)?;
            rows.push(ReplannerEffort {
                case: case.name.clone(),
                model,
                dstar,
                astar,
            });
        }
    }
    Ok(rows)
}

/// Plans each query with each heuristic and compares with Dijkstra's path.
///
/// # Errors
/// As [`plan_query`].
pub fn compare_heuristics(
    world: &World,
    queries: &[PlanQuery],
    heuristics: &[Heuristic],
) -> Result<Vec<HeuristicComparison>> {
    let mut rows = Vec::with_capacity(queries.len() * heuristics.len());
    for q in queries {
        let grid = OccupancyGrid::from_world(world, &q.params)?;
        let mut astar = OfflinePlanner::AStar(Box::new(AStar::new(&grid, q.model)));
        let reference = plan_on(
            world,
            &grid,
            &mut astar,
            &PlanQuery {
                heuristic: Heuristic::new(HeuristicKind::Zero),
                record_expanded: false,
                ..q.clone()
            },
        )?;
        let optimal_cost = reference.path.as_ref().map(|p| p.cost);
        for &h in heuristics {
            let report = plan_on(
                world,
                &grid,
                &mut astar,
                &PlanQuery {
                    heuristic: h,
                    ..q.clone()
                },
            )?;
            let cost = report.path.as_ref().map(|p| p.cost);
            let optimal = match (cost, optimal_cost) {
                (Some(c), Some(o)) => (c - o).abs() <= 1e-9 * o.max(1.0),
                (None, None) => true,
                _ => false,
            };
            rows.push(HeuristicComparison {
                admissible: h.is_admissible(q.model),
                same_path_as_dijkstra: report.path.as_ref().map(|p| &p.cells)
                    == reference.path.as_ref().map(|p| &p.cells),
                optimal_cost,
                optimal,
                report,
            });
        }
    }
    Ok(rows)
}
