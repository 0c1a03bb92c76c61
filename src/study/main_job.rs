//! The main job: every question of the assignment answered on a world at
//! once (the plans, the heuristic comparison, the drives, the model
//! mismatch); `output::files` writes its tree.

use super::{
    HeuristicComparison, PlanQuery, PlanReport, RunQuery, RunReport, compare_heuristics,
    default_heuristics, plan_query, run_query,
};
use crate::error::{Error, Result};
use crate::plan::{CostModel, PlannerKind};
use crate::sim::DriveMode;
use crate::world::World;

/// What the main job computed.
#[derive(Debug, Clone)]
pub struct MainJob {
    /// Offline A* on every case, the course's online A* on every case, then
    /// the cases whose grid is coarser than the finest preset replanned on
    /// the finest (the assignment's question 11).
    pub plans: Vec<PlanReport>,
    /// The heuristic comparison on every case.
    pub heuristics: Vec<HeuristicComparison>,
    /// Every case driven on physics with the kinematic reference, by the
    /// offline planner and by the course's online A*, each in both modes
    /// (plan then drive: question 9; plan while driving: question 10), then
    /// the cases whose grid is coarser than the finest driven on the
    /// finest by the online A* while planning (question 11); default noise,
    /// seed 1.
    pub runs: Vec<RunReport>,
    /// Every case's offline plan driven again with the physics body's noise
    /// off (question 12: what the truth's noise adds to the mismatch).
    pub noise_off: Vec<RunReport>,
    /// What resolution buys: every case planned at 1, 0.5, 0.25, 0.1 and
    /// 0.05 m (its grid's inflation) and driven, seeds 1 to 3.
    pub resolution_sweep: ResolutionSweep,
}

/// The main job's resolution sweep.
#[derive(Debug, Clone)]
pub struct ResolutionSweep {
    /// Its axes.
    pub spec: super::sweep::SweepSpec,
    /// Its runs, in order.
    pub runs: Vec<super::sweep::SweepRun>,
}

/// The resolutions of the main job's sweep, m.
pub const SWEEP_RESOLUTIONS: [f64; 5] = [1.0, 0.5, 0.25, 0.1, 0.05];

/// The main job's resolution sweep of `world`'s cases.
///
/// # Errors
/// As [`super::sweep::run_sweep`].
fn resolution_sweep(world: &World) -> Result<ResolutionSweep> {
    use super::sweep::{Seeds, SweepFile, run_sweep};
    let file = SweepFile {
        resolutions: Some(SWEEP_RESOLUTIONS.to_vec()),
        seeds: Some(Seeds::Range("1..3".into())),
        ..SweepFile::default()
    };
    let spec = file.resolve(world)?;
    let jobs = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    let mut runs = Vec::new();
    run_sweep(
        world,
        &spec,
        0..spec.len(),
        jobs,
        |r| r,
        |r| {
            runs.push(r);
            Ok(())
        },
    )?;
    Ok(ResolutionSweep { spec, runs })
}

impl MainJob {
    /// Question 12's runs: each case's offline plan driven with the truth's
    /// noise on (from [`MainJob::runs`]), then off ([`MainJob::noise_off`]).
    pub fn mismatch_runs<'a>(&'a self, world: &'a World) -> impl Iterator<Item = &'a RunReport> {
        self.runs
            .iter()
            .filter(move |r| {
                r.query.plan.planner == PlannerKind::Offline
                    && r.query.mode == DriveMode::PlanThenDrive
                    && world
                        .case(&r.query.plan.case)
                        .is_ok_and(|c| c.grid == r.query.plan.grid)
            })
            .chain(&self.noise_off)
    }
}

/// The main job: offline A* under `course` on every case of the world (the
/// expanded cells recorded), the course's online A* on every case, every
/// case again on the finest grid preset when its own is coarser, the
/// heuristic comparison, and the drives of [`MainJob::runs`].
///
/// # Errors
/// As [`plan_query`].
pub fn main_job(world: &World) -> Result<MainJob> {
    if world.cases.is_empty() {
        return Err(Error::argument(
            format!("{}: cases", world.source),
            "none",
            "at least one [[cases]] table: the main job plans and drives every case",
        ));
    }
    let model = CostModel::Course;
    let mut queries = Vec::new();
    for case in &world.cases {
        let mut q = PlanQuery::for_case(world, &case.name, None, model)?;
        q.record_expanded = true;
        queries.push(q);
    }
    // The course's online A* on every case (questions 5 and 7).
    let online: Vec<PlanQuery> = queries
        .iter()
        .map(|q| PlanQuery {
            planner: PlannerKind::Online,
            ..q.clone()
        })
        .collect();
    let finest = world
        .grids
        .iter()
        .min_by(|a, b| a.params.resolution.total_cmp(&b.params.resolution));
    let mut extra = Vec::new();
    if let Some(finest) = finest {
        for q in &queries {
            if q.params.resolution > finest.params.resolution {
                let mut on_fine = PlanQuery::for_case(world, &q.case, Some(&finest.name), model)?;
                on_fine.record_expanded = true;
                extra.push(on_fine);
            }
        }
    }
    let heuristics = compare_heuristics(world, &queries, &default_heuristics())?;
    queries.extend(online);
    queries.extend(extra.iter().cloned());
    let plans = queries
        .iter()
        .map(|q| plan_query(world, q))
        .collect::<Result<Vec<_>>>()?;
    let mut drives = Vec::new();
    for case in &world.cases {
        for planner in [PlannerKind::Offline, PlannerKind::Online] {
            for mode in DriveMode::ALL {
                let mut q = RunQuery::for_case(world, &case.name, None)?;
                q.plan.planner = planner;
                q.mode = mode;
                drives.push(q);
            }
        }
    }
    for p in &extra {
        let mut q = RunQuery::for_case(world, &p.case, Some(&p.grid))?;
        q.mode = DriveMode::PlanWhileDrive;
        q.plan.planner = PlannerKind::Online;
        drives.push(q);
    }
    let runs = drives
        .iter()
        .map(|q| run_query(world, q))
        .collect::<Result<Vec<_>>>()?;
    let noise_off = world
        .cases
        .iter()
        .map(|case| {
            let mut q = RunQuery::for_case(world, &case.name, None)?;
            q.physics.noise = crate::world::PhysicsNoise::NONE;
            run_query(world, &q)
        })
        .collect::<Result<Vec<_>>>()?;
    let resolution_sweep = resolution_sweep(world)?;
    Ok(MainJob {
        plans,
        heuristics,
        runs,
        noise_off,
        resolution_sweep,
    })
}
