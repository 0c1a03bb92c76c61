//! Spread over seeds: means with Student-t 95 % intervals, medians with
//! their distribution-free 95 % interval (order statistics), and the
//! grouping of a headline table's seeded runs.

use crate::output::rows::RunSummaryRow;

/// Student's t 0.975 quantile for 1 to 30 degrees of freedom.
const T975: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
    2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
    2.052, 2.048, 2.045, 2.042,
];

/// Student's t 0.975 quantile for `df` ≥ 1 degrees of freedom (the table
/// to 30, then the Cornish-Fisher expansion about the normal's 1.96,
/// within 1e-4 there).
pub fn t975(df: usize) -> f64 {
    if let Some(&t) = T975.get(df.wrapping_sub(1)) {
        return t;
    }
    let z: f64 = 1.959_963_984_540_054;
    let v = df as f64;
    z + (z.powi(3) + z) / (4.0 * v)
        + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * v * v)
}

/// A statistic of a sample with its 95 % interval (`lo == hi == value`
/// for a single value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// How many values.
    pub n: usize,
    /// The mean or the median.
    pub value: f64,
    /// The interval's ends.
    pub lo: f64,
    /// The interval's upper end.
    pub hi: f64,
}

impl Estimate {
    /// "value [lo, hi]" to `d` decimals ("value" alone for one value, "-"
    /// for none).
    pub fn show(e: Option<Estimate>, d: usize) -> String {
        match e {
            None => "-".into(),
            Some(e) if e.n == 1 => format!("{:.d$}", e.value),
            Some(e) => format!("{:.d$} [{:.d$}, {:.d$}]", e.value, e.lo, e.hi),
        }
    }

    /// Whether the interval lies wholly below `other`'s.
    pub fn below(&self, other: &Estimate) -> bool {
        self.n > 1 && other.n > 1 && self.hi < other.lo
    }
}

/// The mean of `v` with its Student-t 95 % interval; `None` when empty.
pub fn mean(v: &[f64]) -> Option<Estimate> {
    let n = v.len();
    if n == 0 {
        return None;
    }
    let m = v.iter().sum::<f64>() / n as f64;
    if n == 1 {
        return Some(Estimate {
            n,
            value: m,
            lo: m,
            hi: m,
        });
    }
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1) as f64;
    let h = t975(n - 1) * (var / n as f64).sqrt();
    Some(Estimate {
        n,
        value: m,
        lo: m - h,
        hi: m + h,
    })
}

/// The 1-based rank k of the order statistics `[x(k), x(n+1-k)]` that
/// cover the median with probability at least 95 % (the largest k with
/// P(Bin(n, 1/2) < k) ≤ 0.025); 1 when no k does (n < 6).
pub fn median_rank(n: usize) -> usize {
    // P(X = i) for X ~ Bin(n, 1/2), summed from i = 0.
    let mut p = 0.5f64.powi(i32::try_from(n).unwrap_or(i32::MAX));
    let mut below = 0.0;
    let mut k = 1;
    for i in 0..n {
        below += p;
        // P(X < i + 1) = below.
        if below <= 0.025 {
            k = i + 1;
        } else {
            break;
        }
        p *= (n - i) as f64 / (i + 1) as f64;
    }
    k.min(n.div_ceil(2))
}

/// The median of `v` with its distribution-free 95 % interval (order
/// statistics [`median_rank`]); `None` when empty.
pub fn median(v: &[f64]) -> Option<Estimate> {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| !x.is_nan()).collect();
    if s.is_empty() {
        return None;
    }
    s.sort_by(f64::total_cmp);
    let n = s.len();
    let mid = if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    };
    let k = median_rank(n);
    Some(Estimate {
        n,
        value: mid,
        lo: s[k - 1],
        hi: s[n - k],
    })
}

/// Runs that differ only in their seed, in first-seen order.
#[derive(Debug, Clone)]
pub struct SeedGroup<'a> {
    /// The rows.
    pub rows: Vec<&'a RunSummaryRow>,
}

impl<'a> SeedGroup<'a> {
    /// Groups `rows` by everything but the seed (`key` gives what else
    /// tells them apart), keeping the order each key is first seen in.
    pub fn of<K: PartialEq>(
        rows: impl IntoIterator<Item = &'a RunSummaryRow>,
        key: impl Fn(&RunSummaryRow) -> K,
    ) -> Vec<SeedGroup<'a>> {
        let mut keys: Vec<K> = Vec::new();
        let mut groups: Vec<SeedGroup<'a>> = Vec::new();
        for r in rows {
            let k = key(r);
            if let Some(i) = keys.iter().position(|x| *x == k) {
                groups[i].rows.push(r);
            } else {
                keys.push(k);
                groups.push(SeedGroup { rows: vec![r] });
            }
        }
        groups
    }

    /// The first row (its case, planner, controller, noise).
    pub fn first(&self) -> &'a RunSummaryRow {
        self.rows[0]
    }

    /// How many succeeded (reached, no collision).
    pub fn successes(&self) -> usize {
        self.rows.iter().filter(|r| r.success == Some(true)).count()
    }

    /// A metric's values over the rows that have it.
    pub fn values(&self, f: impl Fn(&RunSummaryRow) -> Option<f64>) -> Vec<f64> {
        self.rows.iter().filter_map(|r| f(r)).collect()
    }

    /// A metric's mean with its interval.
    pub fn mean(&self, f: impl Fn(&RunSummaryRow) -> Option<f64>) -> Option<Estimate> {
        mean(&self.values(f))
    }

    /// A metric's median with its interval.
    pub fn median(&self, f: impl Fn(&RunSummaryRow) -> Option<f64>) -> Option<Estimate> {
        median(&self.values(f))
    }

    /// The seeds, as "A to B" (or the one seed).
    pub fn seeds(&self) -> String {
        let lo = self.rows.iter().map(|r| r.seed).min().unwrap_or(0);
        let hi = self.rows.iter().map(|r| r.seed).max().unwrap_or(0);
        if lo == hi {
            lo.to_string()
        } else {
            format!("{lo}-{hi}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_match_the_table_and_the_normal_limit() {
        assert!((t975(19) - 2.093).abs() < 1e-9);
        // Beyond the table the expansion is within 1e-3 of the exact
        // values (t(40) = 2.0211, t(60) = 2.0003, t(120) = 1.9799).
        for (df, t) in [(40, 2.0211), (60, 2.0003), (120, 1.9799)] {
            assert!((t975(df) - t).abs() < 1e-3, "{df}: {}", t975(df));
        }
        assert!((t975(31) - 2.0395).abs() < 1e-3);
    }

    #[test]
    fn a_mean_interval_is_the_textbook_one() {
        let v = [1.0, 2.0, 3.0, 4.0];
        let e = mean(&v).unwrap();
        // s = 1.2910, t(3) = 3.182: half-width 2.054.
        assert!((e.value - 2.5).abs() < 1e-12);
        assert!((e.hi - e.value - 3.182 * 1.290_994_448_7 / 2.0).abs() < 1e-9);
        assert_eq!(mean(&[]), None);
        assert_eq!(Estimate::show(mean(&[0.5]), 2), "0.50");
    }

    #[test]
    fn median_intervals_are_the_order_statistics_of_the_binomial() {
        // n = 20: ranks 6 and 15 (coverage 95.86 %); n = 10: ranks 2 and
        // 9 (97.85 %); n = 6: ranks 1 and 6 (96.9 %); below 6 the range.
        assert_eq!(median_rank(20), 6);
        assert_eq!(median_rank(10), 2);
        assert_eq!(median_rank(6), 1);
        assert_eq!(median_rank(3), 1);
        let v: Vec<f64> = (1..=20).map(f64::from).collect();
        let e = median(&v).unwrap();
        assert_eq!((e.value, e.lo, e.hi), (10.5, 6.0, 15.0));
        assert_eq!(median(&[3.0]).unwrap().n, 1);
    }
}
