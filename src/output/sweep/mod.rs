//! A sweep's folder: `sweep.toml` (what the sweep is: its axes, the
//! world's hash, the sweep's hash and checks, the shard), `world.toml` (the
//! world it runs on), `runs.csv` (one row per run, each with its check,
//! streamed in run order and flushed, so a killed sweep keeps every
//! finished row) and
//! `aggregate.csv` (per resolution and per other axis with more than one
//! value: success rate with a 95 % Wilson interval, median, p10 and p90 of
//! each metric) and `sweep.html` (its figures), written at the end from
//! `runs.csv`.

mod aggregate;
mod folder;
mod manifest;
mod page;

pub use self::aggregate::{aggregate, aggregate_csv, aggregate_table, tune_table, wilson};
pub use self::folder::{Start, SweepFolder, merge, write_aggregate};
pub use self::manifest::{
    FORMAT, MAPS_FILE, Manifest, WORLD_FILE, pack, parse_shard, shard_len, unpack, world_hash,
};
pub use self::page::{SweepInfo, add_page, sweep_page};
