//! The sweep, merge and tune commands.

use crate::cli::{MergeArgs, SweepArgs, TuneArgs};
use anyhow::{Context, Result, bail};
use gridnav::World;
use gridnav::output::Outputs;
use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use super::world_file;

/// The sweep `--spec` and the axis flags describe (flags override the
/// spec's keys), and the world file the spec names (relative to the spec
/// file).
pub(super) fn sweep_file(
    a: &SweepArgs,
) -> Result<(gridnav::study::sweep::SweepFile, Option<std::path::PathBuf>)> {
    use gridnav::study::sweep::SweepFile;
    let (from_spec, world) = match &a.spec {
        Some(p) => {
            let label = p.display().to_string();
            let t = std::fs::read_to_string(p).with_context(|| format!("{label}: cannot read"))?;
            let f = SweepFile::parse(&t, &label)?;
            let world = f.world.as_ref().map(|w| {
                p.parent()
                    .filter(|d| !d.as_os_str().is_empty())
                    .map_or_else(|| Path::new(w).to_path_buf(), |d| d.join(w))
            });
            if let (Some(w), Some(path)) = (&f.world, &world)
                && !path.is_file()
            {
                bail!(
                    "{label}: world is {w:?}, expected a world file relative to the spec file ({} is no file)",
                    path.display()
                );
            }
            (f, world)
        }
        None => (SweepFile::default(), None),
    };
    let flags = a.axes.file()?;
    Ok((from_spec.overridden_by(&flags), world))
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

/// Refuses `--unknown` over a world file's `[map]` in a sweep: the
/// folder carries the world's files, and the flag is none of them (a map
/// given as the world carries it in the `[map]` that stands for it).
fn refuse_unknown(path: Option<&Path>) -> Result<()> {
    if let (Some(p), Some(u)) = (path, super::unknown_flag())
        && !gridnav::world::map::is_map_file(p)
    {
        bail!(
            "--unknown {u}: a sweep folder carries its world's files, and a flag over {} is none of them: write unknown = \"{u}\" in its [map] table, or drop --unknown",
            p.display()
        );
    }
    Ok(())
}

/// The world `--world` gives beside a sweep folder `carried` (a resumed
/// sweep's, a merge's first shard) that carries its own: the world and
/// its files read from `path`, to be checked against the folder's; `None`
/// when none is given, or when the given world file has the bytes of the
/// folder's copy but its map files cannot be read beside it (moved, say:
/// the folder's copies serve, as without --world).
fn given_world(
    path: Option<&Path>,
    carried: &Path,
) -> Result<Option<(World, gridnav::world::WorldFiles)>> {
    let Some(p) = path else {
        return Ok(None);
    };
    match world_file(Some(p)) {
        Ok(w) => Ok(Some(w)),
        Err(e) => {
            let copy = std::fs::read(carried.join(gridnav::output::sweep::WORLD_FILE)).ok();
            // (--unknown is refused beside a folder that carries its world.)
            let own = World::file_bytes(p, None).ok();
            if own.is_some() && own == copy {
                Ok(None)
            } else {
                Err(e)
            }
        }
    }
}

/// The folder a sweep writes, its manifest, world and world's files:
/// `--resume`'s (from its sweep.toml and world copy) or a new sweep's
/// (from the spec and flags).
fn folder_of(
    world_path: Option<&Path>,
    a: &SweepArgs,
    timing: bool,
) -> Result<(
    std::path::PathBuf,
    gridnav::output::sweep::Manifest,
    World,
    gridnav::world::WorldFiles,
)> {
    use gridnav::output::sweep::{Manifest, parse_shard};
    Ok(if let Some(dir) = &a.resume {
        if axis_flags_given(a) {
            bail!(
                "--resume takes the sweep from {}/sweep.toml: give no --spec, axis or --shard flags with it",
                dir.display()
            );
        }
        let m = Manifest::read(dir)?;
        if !timing && !m.no_timing {
            bail!(
                "--no-timing: {}/sweep.toml says the sweep began with timing (no_timing = false), and a resume keeps it: drop --no-timing, or run the sweep again with it into another folder",
                dir.display()
            );
        }
        // The world the folder carries; a --world given must be it.
        refuse_unknown(world_path)?;
        let given = given_world(world_path, dir)?;
        let (world, files) = m.world_of(dir, given.as_ref().map(|(w, f)| (w, f)))?;
        (dir.clone(), m, world, files)
    } else {
        let (file, spec_world) = sweep_file(a)?;
        // --world names the world, else the spec's `world`, else ds1.
        let path = world_path.map(Path::to_path_buf).or(spec_world);
        refuse_unknown(path.as_deref())?;
        let (world, files) = world_file(path.as_deref())?;
        let spec = file.resolve(&world)?;
        let shard = match &a.shard {
            Some(s) => parse_shard(s)?,
            None => (1, 1),
        };
        let world_arg = path.map(|p| p.display().to_string());
        let m = Manifest::new(
            &world,
            &files,
            (&spec, &file),
            shard,
            (timing, a.png, a.json),
            world_arg.as_deref(),
        );
        (a.out.clone(), m, world, files)
    })
}

pub(super) fn sweep(
    world_path: Option<&Path>,
    a: &SweepArgs,
    timing: bool,
    text: &mut String,
) -> Result<ExitCode> {
    use gridnav::output::rows::sweep_row;
    use gridnav::output::sweep::{Start, SweepFolder};
    use gridnav::study::sweep::{run_sweep, shard_indices};
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, std::num::NonZero::get));
    if !(1..=MAX_JOBS).contains(&jobs) {
        bail!("--jobs is {jobs}, expected a thread count from 1 to {MAX_JOBS}");
    }
    let (dir, manifest, world, world_files) = folder_of(world_path, a, timing)?;
    let world = &world;
    let spec = manifest.spec.resolve(world)?;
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
    let mut folder = SweepFolder::open(&dir, (&manifest, &world_files), a.force, start)?;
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
        |run| sweep_row(world, &spec, world_arg, &run, timing).checked(&manifest.sweep_hash),
        |row| {
            let row = row?;
            folder.push(&row)?;
            // The run counted done before its failure: failed <= done. A
            // kinematic-only run has no success (no contacts): it failed
            // when it did not reach.
            bar.inc(1);
            if row.success == Some(false) || (row.success.is_none() && row.outcome != "reached") {
                failed += 1;
                bar.set_message(failed.to_string());
            }
            Ok(())
        },
    )?;
    bar.finish_and_clear();
    let done = folder.done;
    // The PNGs as the manifest records them (or asked for now).
    let table = folder.finish(&spec, world, a.png || manifest.png)?;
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

pub(super) fn merge(
    world_path: Option<&Path>,
    a: &MergeArgs,
    timing: bool,
    text: &mut String,
) -> Result<ExitCode> {
    if !timing {
        // The rows are the shards' as they ran: timed or not.
        for d in &a.dirs {
            let m = gridnav::output::sweep::Manifest::read(d)?;
            if !m.no_timing {
                bail!(
                    "--no-timing: {}/sweep.toml says its rows are timed (no_timing = false), and a merge keeps the shards' rows: drop --no-timing",
                    d.display()
                );
            }
        }
    }
    // The shards carry their world; a --world given must be it.
    refuse_unknown(world_path)?;
    let given = match a.dirs.first() {
        Some(first) => given_world(world_path, first)?,
        None => None,
    };
    let table = gridnav::output::sweep::merge(
        &a.out,
        &a.dirs,
        given.as_ref().map(|(w, f)| (w, f)),
        a.force,
        (a.png, a.json),
    )?;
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
        cost_model: a.cost_model.clone(),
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
    let bar = super::progress(
        spec.len(),
        "tune: {pos}/{len} runs, {per_sec}, {eta} left {wide_bar}",
    )?;
    let scores = gridnav::study::sweep::tune(world, &spec, jobs, &|| bar.inc(1))?;
    bar.finish_and_clear();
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
