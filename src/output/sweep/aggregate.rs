//! `aggregate.csv`: a sweep's runs grouped, with Wilson intervals and
//! quantiles, and its terminal table.

use crate::error::{Error, Result};
use crate::output::rows::{
    AggregateRow, METRICS, SweepRow, TuneRow, aggregate_columns, group_columns,
};
use crate::output::write::round_m;
use crate::sim::DriveOutcome;
use crate::study::sweep::SweepSpec;
use crate::study::sweep::axes;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The `q` quantile of sorted `v` (linear between order statistics).
fn quantile(v: &[f64], q: f64) -> f64 {
    let x = q * (v.len() - 1) as f64;
    let (lo, hi) = (x.floor() as usize, x.ceil() as usize);
    v[lo] + (v[hi] - v[lo]) * (x - lo as f64)
}

/// The 95 % Wilson score interval of `k` successes in `n`.
pub fn wilson(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (k as f64, n as f64);
    let z = 1.959_963_984_540_054;
    let p = k / n;
    let d = 1.0 + z * z / n;
    let c = (p + z * z / (2.0 * n)) / d;
    let h = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / d;
    ((c - h).max(0.0), (c + h).min(1.0))
}

/// Groups `rows` by resolution and every other axis of `spec` that varies;
/// a group keeps its counts (runs, successes, runs by outcome) and its
/// metrics' values, not the rows (memory grows by a dozen numbers a run).
///
/// # Errors
/// The rows' own errors; [`Error::Argument`] for a row whose outcome is
/// none of gridnav's.
pub fn aggregate(
    rows: impl Iterator<Item = Result<SweepRow>>,
    spec: &SweepSpec,
) -> Result<Vec<AggregateRow>> {
    use crate::study::sweep::Group;
    // Each group column with the axes joined to it, and whether any of
    // them varies (else the column is `all`).
    let columns: Vec<(Vec<&str>, bool)> = group_columns()
        .iter()
        .map(|&c| {
            let mut parts = vec![c];
            parts.extend(
                axes()
                    .filter(|a| a.group == Group::Joins(c))
                    .map(|a| a.column),
            );
            let varies = parts.iter().any(|p| spec.varies(p));
            (parts, varies)
        })
        .collect();
    let mut groups: BTreeMap<(String, Vec<String>), Acc> = BTreeMap::new();
    for r in rows {
        let r = r?;
        let key: Vec<String> = columns
            .iter()
            .map(|(parts, varies)| {
                if *varies {
                    let v: Vec<String> = parts.iter().filter_map(|p| r.axis(p)).collect();
                    v.join(" ")
                } else {
                    "all".into()
                }
            })
            .collect();
        let head = AggregateRow {
            resolution: r.resolution,
            groups: key.clone(),
            ..AggregateRow::default()
        };
        // Resolutions sort as numbers: a fixed-width key.
        let res = format!("{:020.9}", r.resolution);
        let outcome: DriveOutcome = r.outcome.parse().map_err(|_| {
            Error::argument(
                format!("runs.csv: run {}: outcome", r.run),
                &r.outcome,
                "reached, collided, stuck, timeout or no-path",
            )
        })?;
        let g = groups.entry((res, key)).or_insert_with(|| Acc {
            head: AggregateRow {
                inflation_min: f64::INFINITY,
                ..head
            },
            values: vec![Vec::new(); METRICS.len()],
            judged: 0,
        });
        g.add(&r, outcome);
    }
    let mut out: Vec<AggregateRow> = groups.into_values().map(Acc::summary).collect();
    // Coarse to fine.
    out.sort_by(|a, b| b.resolution.total_cmp(&a.resolution));
    Ok(out)
}

/// One group's runs as they are read: its row so far and each metric's
/// values.
struct Acc {
    head: AggregateRow,
    values: Vec<Vec<f64>>,
    /// Runs with a success judged (a physics body ran).
    judged: usize,
}

impl Acc {
    /// Counts run `r`, which ended as `outcome`.
    fn add(&mut self, r: &SweepRow, outcome: DriveOutcome) {
        self.head.runs += 1;
        self.head.count(outcome);
        self.head.inflation_min = self.head.inflation_min.min(r.inflation);
        self.head.successes += usize::from(r.success == Some(true));
        self.judged += usize::from(r.success.is_some());
        for (k, (_, get)) in METRICS.iter().enumerate() {
            if let Some(x) = get(r).filter(|x| x.is_finite()) {
                self.values[k].push(x);
            }
        }
    }

    /// The group's row: the success rate with its Wilson interval over the
    /// runs a physics body judged (none with the kinematic model alone),
    /// and each metric's median, p10 and p90.
    fn summary(mut self) -> AggregateRow {
        let (n, k) = (self.judged, self.head.successes);
        if n > 0 {
            let (lo, hi) = wilson(k, n);
            self.head.success_rate = Some(round_m(k as f64 / n as f64));
            self.head.success_low = Some(round_m(lo));
            self.head.success_high = Some(round_m(hi));
        }
        for ((name, _), v) in METRICS.iter().zip(&mut self.values) {
            v.sort_by(f64::total_cmp);
            for (q, label) in [(0.5, "median"), (0.1, "p10"), (0.9, "p90")] {
                self.head.stats.push((
                    format!("{name}_{label}"),
                    (!v.is_empty()).then(|| round_m(quantile(v, q))),
                ));
            }
        }
        self.head
    }
}

/// `aggregate.csv`'s bytes.
///
/// # Errors
/// CSV errors.
pub fn aggregate_csv(agg: &[AggregateRow]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let csv_err = |e: csv::Error| Error::Syntax {
        file: "aggregate.csv".into(),
        message: e.to_string(),
    };
    let head = aggregate_columns();
    w.write_record(&head).map_err(csv_err)?;
    for a in agg {
        let mut rec = vec![a.resolution.to_string()];
        rec.extend(a.groups.iter().cloned());
        rec.extend([a.runs.to_string(), a.successes.to_string()]);
        rec.extend(a.outcomes().map(|n| n.to_string()));
        rec.extend(
            [a.success_rate, a.success_low, a.success_high]
                .map(|v| v.map_or_else(String::new, |x| x.to_string())),
        );
        rec.extend(
            a.stats
                .iter()
                .map(|(_, v)| v.map_or_else(String::new, |x| x.to_string())),
        );
        w.write_record(&rec).map_err(csv_err)?;
    }
    let bytes = w.into_inner().map_err(|e| Error::Syntax {
        file: "aggregate.csv".into(),
        message: e.to_string(),
    })?;
    Ok(bytes)
}

/// The printed aggregate: one line per group, its runs by outcome
/// (reached/collided/stuck/timeout/no path); a group planned with an
/// inflation below `robot_radius` is marked `*`, with a footnote.
pub fn aggregate_table(agg: &[AggregateRow], robot_radius: f64) -> String {
    // The controller axis is a column only when it varies (it names the
    // gains too).
    let ctrl_width = agg
        .iter()
        .filter(|a| a.group("controller") != "all")
        .map(|a| a.group("controller").len().max("controller".len()))
        .max();
    let ctrl = |name: &str| ctrl_width.map_or_else(String::new, |w| format!("{name:<w$} "));
    let mut s = ctrl("controller");
    let _ = write!(
        s,
        "{:>11} {:<10} {:>9} {:<10} {:<16} {:>5} {:>19} {:>14} {:>9} {:>9} {:>10}",
        "resolution",
        "case",
        "inflation",
        "planner",
        "mode",
        "runs",
        "success [95% CI]",
        "r/c/s/t/n",
        "time_s",
        "expanded",
        "xtrack_m"
    );
    s.push('\n');
    let f = |a: &AggregateRow, k: &str, d: usize| {
        a.stat(k)
            .map_or_else(|| "-".to_string(), |x| format!("{x:.d$}"))
    };
    let mut marked = false;
    for a in agg {
        let mark = a.inflation_min < robot_radius;
        marked |= mark;
        s += &ctrl(a.group("controller"));
        let _ = writeln!(
            s,
            "{:>11} {:<10} {:>9} {:<10} {:<16} {:>5} {:>19} {:>14} {:>9} {:>9} {:>10}",
            format!("{}{}", a.resolution, if mark { "*" } else { " " }),
            a.group("case"),
            a.group("inflation"),
            a.group("planner"),
            a.group("mode"),
            a.runs,
            success_text(a),
            a.outcomes().map(|n| n.to_string()).join("/"),
            f(a, "time_to_goal_median", 1),
            f(a, "expanded_median", 0),
            f(a, "cross_track_rms_median", 4),
        );
    }
    if marked {
        let _ = writeln!(
            s,
            "* planned with an inflation below the robot's radius ({robot_radius} m): the planning margin is smaller than the robot"
        );
    }
    s
}

/// A group's success rate and interval as the table shows them (`n/a`
/// when no physics body judged a run).
fn success_text(a: &AggregateRow) -> String {
    match (a.success_rate, a.success_low, a.success_high) {
        (Some(r), Some(lo), Some(hi)) => format!(
            "{:>5.1}% [{:>4.1}, {:>5.1}]",
            100.0 * r,
            100.0 * lo,
            100.0 * hi
        ),
        _ => "n/a (no physics)".to_string(),
    }
}

/// The ranking as text, the first `most` rows.
pub fn tune_table(rows: &[TuneRow], most: usize) -> String {
    let mut s = format!(
        "{:>4} {:<9} {:>6} {:>6} {:>8} {:>8} {:>5} {:>8} {:>7} {:>9}\n",
        "rank",
        "ctrl",
        "kp_v",
        "ki_v",
        "kp_omega",
        "ki_omega",
        "runs",
        "success",
        "time_s",
        "xtrack_m"
    );
    for r in rows.iter().take(most) {
        let _ = writeln!(
            s,
            "{:>4} {:<9} {:>6} {:>6} {:>8} {:>8} {:>5} {:>7.1}% {:>7} {:>9.4}",
            r.rank,
            r.controller,
            r.kp_v,
            r.ki_v,
            r.kp_omega,
            r.ki_omega,
            r.runs,
            100.0 * r.success_rate,
            r.time_to_goal_median
                .map_or_else(|| "-".to_string(), |t| format!("{t:.2}")),
            r.cross_track_rms_median
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval_is_the_textbook_one() {
        // 8 of 10: 0.4902 to 0.9433 (Wilson 1927, z = 1.96).
        let (lo, hi) = wilson(8, 10);
        assert!(
            (lo - 0.4902).abs() < 1e-4 && (hi - 0.9433).abs() < 1e-4,
            "{lo} {hi}"
        );
        assert_eq!(wilson(0, 0), (0.0, 1.0));
        let (lo, hi) = wilson(10, 10);
        assert!((hi - 1.0).abs() < 1e-12 && lo > 0.69 && lo < 0.73, "{lo}");
    }

    #[test]
    fn quantiles_interpolate() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert!((quantile(&v, 0.5) - 3.0).abs() < 1e-12);
        assert!((quantile(&v, 0.1) - 1.4).abs() < 1e-12);
        assert!((quantile(&[7.0], 0.9) - 7.0).abs() < 1e-12);
    }
}
