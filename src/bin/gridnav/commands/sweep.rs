//! The sweep, merge and tune commands.

use crate::cli::{MergeArgs, SweepArgs, TuneArgs};
use anyhow::{Context, Result, bail};
use gridnav::World;
use gridnav::output::Outputs;
use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use super::loaded_world;

/// The sweep `--spec` and the axis flags describe (flags override the
/// spec's keys).
pub(super) fn sweep_file(a: &SweepArgs) -> Result<gridnav::study::sweep::SweepFile> {
    use gridnav::study::sweep::SweepFile;
    let from_spec = match &a.spec {
        Some(p) => {
            let label = p.display().to_string();
            let t = std::fs::read_to_string(p).with_context(|| format!("{label}: cannot read"))?;
            SweepFile::parse(&t, &label)?
        }
        None => SweepFile::default(),
    };
    let flags = a.axes.file()?;
    Ok(from_spec.overridden_by(&flags))
}

/// Whether any flag that describes a sweep (rather than how to run it) is
/// given.
pub(super) fn axis_flags_given(a: &SweepArgs) -> bool {
    a.spec.is_some() || a.axes.any() || a.shard.is_some()
}

/// A sweep's progress on standard error (drawn only on a terminal): runs
/// done, failures so far, rate, time left.
pub(super) fn progress_bar(todo: u64, already: u64) -> Result<indicatif::ProgressBar> {
    let bar = super::progress(
        todo,
        "{pos}/{len} runs, {msg} failed, {per_sec}, {eta} left {wide_bar}",
    )?;
    bar.set_position(already);
    bar.set_message("0");
    Ok(bar)
}

/// Most threads a sweep or tuning runs on.
pub(super) const MAX_JOBS: usize = 256;

/// Refuses to resume `dir`'s sweep (its `manifest`) on a world other than
/// the one it was run on.
fn same_world(
    world: &World,
    spec: &gridnav::study::sweep::SweepSpec,
    manifest: &gridnav::output::sweep::Manifest,
    world_arg: Option<&str>,
    dir: &Path,
) -> Result<()> {
    let here = gridnav::output::sweep::Manifest::new(
        world,
        spec,
        &manifest.spec,
        manifest.shard()?,
        !manifest.no_timing,
        world_arg,
    );
    if here.fingerprint != manifest.fingerprint {
        bail!(
            "{} is a sweep of another world (or another version of it): give the --world it was run on",
            dir.display()
        );
    }
    Ok(())
}

pub(super) fn sweep(
    world_path: Option<&Path>,
    world: &World,
    a: &SweepArgs,
    timing: bool,
    text: &mut String,
) -> Result<ExitCode> {
    use gridnav::output::rows::sweep_row;
    use gridnav::output::sweep::{Manifest, Start, SweepFolder, parse_shard};
    use gridnav::study::sweep::{run_sweep, shard_indices};
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, std::num::NonZero::get));
    if !(1..=MAX_JOBS).contains(&jobs) {
        bail!("--jobs is {jobs}, expected a thread count from 1 to {MAX_JOBS}");
    }
    let world_arg = world_path.map(|p| p.display().to_string());
    let loaded;
    let mut world = world;
    let (dir, manifest) = if let Some(dir) = &a.resume {
        if axis_flags_given(a) {
            bail!(
                "--resume takes the sweep from {}/sweep.toml: give no --spec, axis or --shard flags with it",
                dir.display()
            );
        }
        let m = Manifest::read(dir)?;
        // The world it was run on, unless --world names it now.
        if world_path.is_none() && !m.world_arg.is_empty() {
            loaded = loaded_world(Path::new(&m.world_arg))?;
            world = &loaded;
        }
        (dir.clone(), m)
    } else {
        let file = sweep_file(a)?;
        let spec = file.resolve(world)?;
        let shard = match &a.shard {
            Some(s) => parse_shard(s)?,
            None => (1, 1),
        };
        let m = Manifest::new(world, &spec, &file, shard, timing, world_arg.as_deref());
        (a.out.clone(), m)
    };
    let spec = manifest.spec.resolve(world)?;
    if a.resume.is_some() {
        same_world(world, &spec, &manifest, world_arg.as_deref(), &dir)?;
    }
    for w in spec.margin_warnings(world) {
        eprintln!("{w}");
    }
    let timing = !manifest.no_timing;
    let (i, n) = manifest.shard()?;
    let world_arg = (!manifest.world_arg.is_empty()).then_some(manifest.world_arg.as_str());
    let start = if a.resume.is_some() {
        Start::Resume
    } else {
        Start::Sweep
    };
    let mut folder = SweepFolder::open(&dir, &manifest, a.force, start)?;
    let already = folder.done;
    let todo = gridnav::output::sweep::shard_len(spec.len(), (i, n));
    let bar = progress_bar(todo, already)?;
    let mut failed = 0u64;
    let t0 = Instant::now();
    run_sweep(
        world,
        &spec,
        shard_indices(spec.len(), i, n).skip(usize::try_from(already).unwrap_or(usize::MAX)),
        jobs,
        |run| sweep_row(world, &spec, world_arg, &run, timing),
        |row| {
            folder.push(&row)?;
            // The run counted done before its failure: failed <= done.
            bar.inc(1);
            if row.success != Some(true) {
                failed += 1;
                bar.set_message(failed.to_string());
            }
            Ok(())
        },
    )?;
    bar.finish_and_clear();
    let done = folder.done;
    let table = folder.finish(&spec, world, a.png)?;
    say!(
        text,
        "sweep of {} runs on world {} (shard {i}/{n}: {todo} runs, {} run now{}); wrote {}",
        spec.len(),
        world.name,
        done - already,
        if timing {
            format!(", {:.2} s on {jobs} threads", t0.elapsed().as_secs_f64())
        } else {
            String::new()
        },
        dir.display()
    );
    text.push_str(&table);
    Ok(ExitCode::SUCCESS)
}

pub(super) fn merge(world: &World, a: &MergeArgs, text: &mut String) -> Result<ExitCode> {
    let table = gridnav::output::sweep::merge(&a.out, &a.dirs, world, a.force, a.png)?;
    say!(
        text,
        "merged {} shard folders into {}",
        a.dirs.len(),
        a.out.display()
    );
    text.push_str(&table);
    Ok(ExitCode::SUCCESS)
}

pub(super) fn tune(world: &World, a: &TuneArgs, text: &mut String) -> Result<ExitCode> {
    use gridnav::study::sweep::{Seeds, SweepFile};
    let seeds = Seeds::parse(&a.seeds)?;
    let file = SweepFile {
        cases: a.cases.clone(),
        resolutions: a.resolutions.clone(),
        planners: a.planners.clone(),
        modes: Some(a.modes.clone()),
        controllers: Some(a.controllers.clone()),
        kp_v: Some(a.gains.kp_v.clone()),
        ki_v: Some(a.gains.ki_v.clone()),
        kp_omega: Some(a.gains.kp_omega.clone()),
        ki_omega: Some(a.gains.ki_omega.clone()),
        seeds: Some(seeds),
        model: Some("physics".into()),
        ..SweepFile::default()
    };
    let spec = file.resolve(world)?;
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, std::num::NonZero::get));
    if !(1..=MAX_JOBS).contains(&jobs) {
        bail!("--jobs is {jobs}, expected a thread count from 1 to {MAX_JOBS}");
    }
    let scores = gridnav::study::sweep::tune(world, &spec, jobs)?;
    let rows = gridnav::output::rows::tune_rows(&scores);
    say!(
        text,
        "tuned {} gain settings over {} runs on the physics body of world {} (best first):",
        rows.len(),
        spec.len(),
        world.name
    );
    text.push_str(&gridnav::output::sweep::tune_table(&rows, a.top));
    if let Some(dir) = &a.out {
        let mut out = Outputs::new();
        out.add_csv(dir.join("tune.csv"), &rows)?;
        out.write()?;
        say!(text, "wrote {}", dir.join("tune.csv").display());
    }
    Ok(ExitCode::SUCCESS)
}
