//! A plan's and a run's query from the flags, and their commands.

use crate::cli::{GridChoice, PlanArgs, QueryArgs, RunArgs};
use anyhow::{Result, bail};
use gridnav::World;
use gridnav::output::{self};
use gridnav::plan::{CostModel, Heuristic};
use gridnav::sim::Waypoints;
use gridnav::study::{self, PlanQuery, RunQuery};
use gridnav::world::{GridParams, Noise, PhysicsNoise, PhysicsOverrides, PhysicsParams};
use std::fmt::Write as _;
use std::process::ExitCode;

use super::{figures_wanted, json_wanted, write_outputs};

/// Applies `--grid`, `--resolution`, `--inflation`, ... to `params`
/// (starting from a preset, or from defaults); returns the grid's label.
pub(super) fn grid_params(
    world: &World,
    choice: &GridChoice,
    preset: Option<&str>,
) -> Result<(String, GridParams)> {
    let (mut name, mut params) = match (&choice.grid, choice.resolution, preset) {
        (Some(g), _, _) => {
            let p = world.grid(g)?;
            (p.name.clone(), p.params)
        }
        (None, Some(res), _) => (
            "custom".to_string(),
            GridParams {
                resolution: res,
                ..GridParams::default()
            },
        ),
        (None, None, Some(g)) => {
            let p = world.grid(g)?;
            (p.name.clone(), p.params)
        }
        // A world of one grid preset (a map world's `map`) plans on it.
        (None, None, None) if world.grids.len() == 1 => {
            let p = &world.grids[0];
            (p.name.clone(), p.params)
        }
        (None, None, None) => {
            let known: Vec<&str> = world.grids.iter().map(|g| g.name.as_str()).collect();
            bail!(
                "no grid: give --grid NAME (known: {}) or --resolution M",
                if known.is_empty() {
                    "none".to_string()
                } else {
                    known.join(", ")
                }
            );
        }
    };
    if let Some(r) = choice.inflation {
        params.inflation = r;
        name = "custom".into();
    }
    if let Some(s) = choice.inflation_shape {
        params.inflation_shape = s;
        name = "custom".into();
    }
    if let Some(m) = choice.max_cells {
        params.max_cells = m;
    }
    params.validate()?;
    if name == "custom"
        && let Some(w) = world.margin_warning(&name, &[params.resolution], params.inflation)
    {
        eprintln!("{w}");
    }
    Ok((name, params))
}

pub(super) fn warn_if_inadmissible(h: Heuristic, model: CostModel) {
    if let Some(w) = output::text::inadmissible_warning(h, model) {
        eprintln!("{w}");
    }
}

pub(super) fn plan_query_from(world: &World, a: &QueryArgs) -> Result<PlanQuery> {
    let model = a.cost_model;
    let mut q = match (&a.case, a.start, a.goal) {
        (Some(case), _, _) => {
            let mut q = PlanQuery::for_case(world, case, None, model)?;
            let (name, params) = grid_params(world, &a.grid, Some(&q.grid))?;
            q.grid = name;
            q.params = params;
            q
        }
        (None, Some(start), Some(goal)) => {
            let (name, params) = grid_params(world, &a.grid, None)?;
            PlanQuery::between(start, goal, &name, params, model)
        }
        _ => {
            let known: Vec<&str> = world.cases.iter().map(|c| c.name.as_str()).collect();
            bail!(
                "give --case NAME (known: {}) or --start X,Y --goal X,Y",
                known.join(", ")
            );
        }
    };
    if let Some(h) = a.heuristic {
        q.heuristic = h;
    }
    q.max_steps = a.max_steps;
    if let Some(ignored) = q.set_planner(a.planner)
        && a.heuristic.is_some()
    {
        eprintln!(
            "warning: --heuristic {ignored} is ignored by {}: it plans with {}",
            q.planner, q.heuristic
        );
    }
    q.sensor_range = a.sensor_range;
    q.time_limit = a.time_limit;
    Ok(q)
}

pub(super) fn plan(
    world: &World,
    a: &PlanArgs,
    timing: bool,
    text: &mut String,
) -> Result<ExitCode> {
    let mut q = plan_query_from(world, &a.query)?;
    if q.max_steps.is_some() && q.planner.plans_offline() {
        bail!(
            "--max-steps is the loop guard of the online planners: the {} planner searches its one path (drop --max-steps or give another --planner)",
            q.planner
        );
    }
    q.record_expanded = a.out.is_some() || a.ascii;
    let svg = figures_wanted(a.out.as_deref(), a.svg, a.png)?;
    json_wanted(a.out.as_deref(), a.json)?;
    warn_if_inadmissible(q.heuristic, q.model);
    let report = study::plan_query(world, &q)?;
    text.push_str(&output::text::describe_plan(world, &report, timing));
    if a.ascii {
        text.push_str(&output::text::plan_ascii(&report));
    }
    if let Some(dir) = &a.out {
        let mut out = output::bundles::plan_outputs(world, &report, dir, svg, timing)?;
        if a.json {
            out.add_json_beside(&dir.join("summary.csv"))?;
        }
        write_outputs(out, a.png)?;
        say!(text, "wrote {}", dir.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// The planning half of a run of `route` given by `--path`: its ends, the
/// grid (`--grid` or `--resolution`, as for `--start`/`--goal`), the cost
/// model and the time limit; nothing else of planning applies (clap
/// refuses the flags that would).
fn route_plan_query(world: &World, a: &QueryArgs, route: &Waypoints) -> Result<PlanQuery> {
    let (name, params) = grid_params(world, &a.grid, None)?;
    let mut q = PlanQuery::between(route.start(), route.goal(), &name, params, a.cost_model);
    q.time_limit = a.time_limit;
    Ok(q)
}

pub(super) fn run_query_from(world: &World, a: &RunArgs) -> Result<RunQuery> {
    let (plan, route) = match &a.path {
        Some(file) => {
            let route = output::readback::read_route(file, &world.bounds)?;
            (route_plan_query(world, &a.query, &route)?, Some(route))
        }
        None => (plan_query_from(world, &a.query)?, None),
    };
    let mut control = world.control;
    if let Some(k) = a.controller {
        control.kind = k;
    }
    let set = |slot: &mut f64, v: Option<f64>| {
        if let Some(v) = v {
            *slot = v;
        }
    };
    set(&mut control.period, a.period);
    set(&mut control.kp_v, a.gains.kp_v);
    set(&mut control.ki_v, a.gains.ki_v);
    set(&mut control.kp_omega, a.gains.kp_omega);
    set(&mut control.ki_omega, a.gains.ki_omega);
    set(&mut control.waypoint_tolerance, a.waypoint_tolerance);
    set(&mut control.goal_tolerance, a.goal_tolerance);
    control.validate()?;
    let noise = match &a.noise {
        Some(s) => Noise::parse(s, "--noise")?,
        None => world.noise,
    };
    Ok(RunQuery {
        plan,
        mode: a.mode,
        control,
        noise,
        seed: a.seed,
        substeps: a.substeps,
        model: a.model,
        physics: physics_params(world, a, control.period)?,
        collision: a.collisions,
        sensing: a.sensing,
        route,
    })
}

/// The world's physical world with `run`'s physics flags applied.
pub(super) fn physics_params(world: &World, a: &RunArgs, period: f64) -> Result<PhysicsParams> {
    let o = PhysicsOverrides {
        truth: a.truth.as_deref().map(str::parse).transpose()?,
        truth_resolution: a.truth_resolution,
        dt: a.physics_dt,
        localization: a.localization,
        noise: a
            .physics_noise
            .as_deref()
            .map(|n| PhysicsNoise::parse(n, "--physics-noise"))
            .transpose()?,
    };
    Ok(world
        .physics
        .overridden(&o, period, world.finest_resolution())?)
}

/// The world with `run`'s limit flags applied to its robot.
pub(super) fn with_limits(world: &World, a: &RunArgs) -> Result<World> {
    let mut w = world.clone();
    let l = &mut w.robot.limits;
    if a.no_speed_caps {
        l.max_speed = gridnav::world::LIMIT_CAPS.max_speed;
        l.max_omega = gridnav::world::LIMIT_CAPS.max_omega;
    }
    for (slot, v) in [
        (&mut l.max_speed, a.max_speed),
        (&mut l.max_omega, a.max_omega),
        (&mut l.max_accel, a.max_accel),
        (&mut l.max_alpha, a.max_alpha),
    ] {
        if let Some(v) = v {
            *slot = v;
        }
    }
    if let Some(p) = l.check() {
        bail!(
            "--{} is {}, expected {}",
            p.name.replace('_', "-"),
            p.value,
            p.expected
        );
    }
    Ok(w)
}

/// A run's refusal `e` with the `--path` file named when it is about the
/// route's waypoints (the library names them `waypoints[INDEX]`).
fn of_route_file(e: gridnav::Error, a: &RunArgs) -> anyhow::Error {
    match (&a.path, &e) {
        (Some(file), gridnav::Error::Argument { name, .. }) if name.starts_with("waypoints") => {
            anyhow::Error::new(e).context(format!("--path {}", file.display()))
        }
        _ => e.into(),
    }
}

pub(super) fn run_case(
    world: &World,
    a: &RunArgs,
    timing: bool,
    text: &mut String,
) -> Result<ExitCode> {
    let limited = with_limits(world, a)?;
    let world = &limited;
    let mut q = run_query_from(world, a)?;
    // The plan's expanded.csv is written with the run's files.
    q.plan.record_expanded = a.out.is_some();
    let svg = figures_wanted(a.out.as_deref(), a.svg, a.png)?;
    json_wanted(a.out.as_deref(), a.json)?;
    warn_if_inadmissible(q.plan.heuristic, q.plan.model);
    let report = study::run_query(world, &q).map_err(|e| of_route_file(e, a))?;
    text.push_str(&output::text::describe_run(world, &report, timing));
    if let Some(dir) = &a.out {
        let mut out = output::bundles::run_outputs(world, &report, dir, svg, timing)?;
        if a.json {
            out.add_json_beside(&dir.join("summary.csv"))?;
        }
        write_outputs(out, a.png)?;
        say!(text, "wrote {}", dir.display());
    }
    Ok(ExitCode::SUCCESS)
}
