//! A sweep folder's `aggregate.csv` read back for `gridnav plot`, every
//! field checked: the columns gridnav writes (in any order), positive
//! resolutions, whole counts, the runs by outcome summing to `runs`,
//! successes no more than the runs that reached, rates within 0 and 1,
//! statistics finite or empty.

use std::path::Path;

use super::table::{Record, Table};
use crate::error::{Error, Result};
use crate::output::rows::{AggregateRow, OUTCOME_COLUMNS, aggregate_columns, group_columns};

/// Most groups a sweep figure draws from a file: each is a point of a
/// panel, and a panel is 330 x 280 px.
pub const MAX_AGGREGATE_ROWS: usize = 10_000;

/// The statistics' columns: every column after the success interval.
fn stat_columns() -> Vec<String> {
    let all = aggregate_columns();
    let from = all
        .iter()
        .position(|c| c == "success_high")
        .map_or(all.len(), |k| k + 1);
    all[from..].to_vec()
}

/// One row of `aggregate.csv`.
fn row(r: &Record<'_>, stats: &[String]) -> Result<AggregateRow> {
    let rate = |r: &Record<'_>, c: &str| {
        r.number_where(c, |v| (0.0..=1.0).contains(&v), "a rate from 0 to 1")
    };
    let mut a = AggregateRow {
        resolution: r.positive("resolution")?,
        groups: group_columns()
            .iter()
            .map(|c| r.text(c))
            .collect::<Result<_>>()?,
        runs: r.whole("runs")?,
        successes: r.whole("successes")?,
        success_rate: r.optional("success_rate", |r, c| rate(r, c))?,
        success_low: r.optional("success_low", |r, c| rate(r, c))?,
        success_high: r.optional("success_high", |r, c| rate(r, c))?,
        ..AggregateRow::default()
    };
    // Not drawn; a group's inflation when it is one number.
    a.inflation_min = a.group("inflation").parse().unwrap_or(f64::NAN);
    let counts = OUTCOME_COLUMNS
        .iter()
        .map(|(c, _)| r.whole::<usize>(c))
        .collect::<Result<Vec<_>>>()?;
    [a.reached, a.collided, a.stuck, a.timeout, a.no_path] =
        [counts[0], counts[1], counts[2], counts[3], counts[4]];
    if a.runs == 0 {
        return Err(r.bad("runs", "a group's runs, at least 1"));
    }
    if counts.iter().try_fold(0usize, |s, &n| s.checked_add(n)) != Some(a.runs) {
        return Err(r.bad(
            "runs",
            format!(
                "the sum of reached, collided, stuck, timeout and no_path ({})",
                counts
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join(" + ")
            ),
        ));
    }
    if a.successes > a.reached {
        return Err(r.bad("successes", format!("at most reached ({})", a.reached)));
    }
    for c in stats {
        a.stats.push((c.clone(), r.optional(c, Record::number)?));
    }
    Ok(a)
}

/// Reads `path`, an `aggregate.csv` gridnav wrote.
///
/// # Errors
/// [`Error::Io`] for a file missing or not a regular file, [`Error::Line`]
/// for a header without the columns gridnav writes; [`Error::Field`] naming the line, column
/// and value of a field out of its range or counts that disagree;
/// [`Error::Line`] past [`MAX_AGGREGATE_ROWS`] rows.
pub fn read_aggregate(path: &Path) -> Result<Vec<AggregateRow>> {
    let mut t = Table::open_columns(path, &aggregate_columns())?;
    let stats = stat_columns();
    let mut out = Vec::new();
    while let Some(r) = t.next()? {
        if out.len() == MAX_AGGREGATE_ROWS {
            return Err(Error::Line {
                file: r.file().to_string(),
                line: r.line(),
                message: format!("more than {MAX_AGGREGATE_ROWS} groups to draw"),
            });
        }
        out.push(row(&r, &stats)?);
    }
    Ok(out)
}
