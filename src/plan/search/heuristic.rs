//! A* heuristics on the grid and their admissibility under each cost model.
//!
//! A heuristic estimates the cost from a cell to the goal from the cell
//! offsets `dx`, `dy` (in cells, so in the cost units of both models: one
//! free straight move costs 1). A scale factor multiplies it. In free space
//! the cheapest cost between two cells is Chebyshev distance under `course`
//! (diagonals cost 1) and octile distance under `octile` (diagonals cost
//! √2); obstacles only make it dearer. So a scaled heuristic is admissible
//! exactly when `scale · h(d) <= cheapest(d)` for every direction `d`, that is
//! when `scale <= 1 / worst_ratio`, where `worst_ratio` is the supremum of
//! `h / cheapest` over directions (reached on the diagonal or the axis).
//! These heuristics are norms, so an admissible one is also consistent.
//! Reference: Hart, Nilsson and Raphael, 1968; Pearl, *Heuristics*, 1984.

use std::fmt;
use std::str::FromStr;

use crate::error::{Error, Result};
use crate::plan::CostModel;

const SQRT_2: f64 = std::f64::consts::SQRT_2;

/// The shape of a heuristic, before scaling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HeuristicKind {
    /// 0 everywhere: A* becomes Dijkstra's algorithm.
    Zero,
    /// `sqrt(dx² + dy²)`.
    Euclidean,
    /// `dx + dy`.
    Manhattan,
    /// `max(dx, dy)`: the exact free-space cost under `course`.
    Chebyshev,
    /// `max(dx, dy) + (√2 - 1) · min(dx, dy)`: the exact free-space cost under `octile`.
    Octile,
}

impl HeuristicKind {
    /// Every kind, in a fixed order.
    pub const ALL: [HeuristicKind; 5] = [
        HeuristicKind::Zero,
        HeuristicKind::Chebyshev,
        HeuristicKind::Octile,
        HeuristicKind::Euclidean,
        HeuristicKind::Manhattan,
    ];

    /// The name used on the command line and in files.
    pub fn as_str(self) -> &'static str {
        match self {
            HeuristicKind::Zero => "zero",
            HeuristicKind::Euclidean => "euclidean",
            HeuristicKind::Manhattan => "manhattan",
            HeuristicKind::Chebyshev => "chebyshev",
            HeuristicKind::Octile => "octile",
        }
    }

    /// Supremum over directions of `h(d) / cheapest(d)` under `model`.
    pub fn worst_ratio(self, model: CostModel) -> f64 {
        match (self, model) {
            (HeuristicKind::Zero, _) => 0.0,
            // Chebyshev is the course's exact cost, and below octile's.
            (HeuristicKind::Chebyshev, _)
            | (HeuristicKind::Octile | HeuristicKind::Euclidean, CostModel::Octile) => 1.0,
            // On a diagonal: √2 (or 2) per move where a move costs 1.
            (HeuristicKind::Euclidean | HeuristicKind::Octile, CostModel::Course)
            | (HeuristicKind::Manhattan, CostModel::Octile) => SQRT_2,
            (HeuristicKind::Manhattan, CostModel::Course) => 2.0,
        }
    }
}

/// A heuristic: a kind and a scale factor (>= 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Heuristic {
    /// The shape.
    pub kind: HeuristicKind,
    /// Multiplies the estimate (1 for none; the assignment's write-up uses 1/2
    /// on Euclidean and 1/3 on Manhattan).
    pub scale: f64,
}

impl Heuristic {
    /// An unscaled heuristic of `kind`.
    pub const fn new(kind: HeuristicKind) -> Self {
        Heuristic { kind, scale: 1.0 }
    }

    /// The estimate for offsets `dx`, `dy` in cells.
    ///
    /// ```
    /// use gridnav::plan::{Heuristic, HeuristicKind};
    /// assert_eq!(Heuristic::new(HeuristicKind::Chebyshev).estimate(3, 5), 5.0);
    /// assert_eq!("manhattan/2".parse::<Heuristic>().unwrap().estimate(3, 5), 4.0);
    /// ```
    #[inline]
    pub fn estimate(&self, dx: u32, dy: u32) -> f64 {
        let (a, b) = (f64::from(dx), f64::from(dy));
        let raw = match self.kind {
            HeuristicKind::Zero => return 0.0,
            HeuristicKind::Euclidean => a.hypot(b),
            HeuristicKind::Manhattan => a + b,
            HeuristicKind::Chebyshev => a.max(b),
            HeuristicKind::Octile => a.max(b) + (SQRT_2 - 1.0) * a.min(b),
        };
        self.scale * raw
    }

    /// Whether the heuristic never over-estimates under `model`.
    ///
    /// ```
    /// use gridnav::plan::{CostModel, Heuristic};
    /// let h = |s: &str| s.parse::<Heuristic>().unwrap();
    /// assert!(h("chebyshev").is_admissible(CostModel::Course));
    /// assert!(!h("euclidean").is_admissible(CostModel::Course));
    /// assert!(h("euclidean/2").is_admissible(CostModel::Course));
    /// assert!(h("euclidean").is_admissible(CostModel::Octile));
    /// ```
    pub fn is_admissible(&self, model: CostModel) -> bool {
        self.scale * self.kind.worst_ratio(model) <= 1.0 + 1e-12
    }

    /// The largest scale at which this kind stays admissible under `model`
    /// (infinite for the zero heuristic).
    pub fn max_admissible_scale(kind: HeuristicKind, model: CostModel) -> f64 {
        1.0 / kind.worst_ratio(model)
    }
}

impl fmt::Display for Heuristic {
    #[expect(
        clippy::float_cmp,
        reason = "exact: prints the scale that parses back bit for bit"
    )]
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = self.kind.as_str();
        if self.scale == 1.0 {
            return f.write_str(name);
        }
        let divisor = (1.0 / self.scale).round();
        if divisor >= 2.0 && 1.0 / divisor == self.scale {
            write!(f, "{name}/{divisor}")
        } else {
            write!(f, "{name}*{}", self.scale)
        }
    }
}

impl FromStr for Heuristic {
    type Err = Error;

    /// `NAME`, `NAME*SCALE` or `NAME/DIVISOR`, NAME one of zero, euclidean,
    /// manhattan, chebyshev, octile.
    fn from_str(s: &str) -> Result<Self> {
        let bad = |what: &str| {
            Error::argument(
                "heuristic",
                s,
                format!(
                    "NAME, NAME*SCALE or NAME/DIVISOR with NAME one of zero, euclidean, manhattan, chebyshev, octile{what}"
                ),
            )
        };
        let (name, scale) = if let Some((n, v)) = s.split_once('*') {
            (n, v.trim().parse::<f64>().map_err(|_| bad(""))?)
        } else if let Some((n, v)) = s.split_once('/') {
            let d = v.trim().parse::<f64>().map_err(|_| bad(""))?;
            (n, 1.0 / d)
        } else {
            (s, 1.0)
        };
        // A weight past 1000 is greedy search already; beyond it the
        // estimates only lose precision.
        if !(scale.is_finite() && (0.0..=1000.0).contains(&scale)) {
            return Err(bad(", and a scale from 0 to 1000"));
        }
        let kind = HeuristicKind::ALL
            .into_iter()
            .find(|k| k.as_str() == name.trim())
            .ok_or_else(|| bad(""))?;
        Ok(Heuristic { kind, scale })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_parse_round_trips() {
        for s in [
            "zero",
            "octile",
            "euclidean/2",
            "manhattan/3",
            "euclidean*0.75",
        ] {
            let h: Heuristic = s.parse().unwrap();
            assert_eq!(h.to_string(), s);
            assert_eq!(h.to_string().parse::<Heuristic>().unwrap(), h);
        }
    }

    #[test]
    fn parse_rejects_unknown_and_negative() {
        assert!("cosine".parse::<Heuristic>().is_err());
        assert!("euclidean*-1".parse::<Heuristic>().is_err());
        assert!("euclidean/0".parse::<Heuristic>().is_err());
    }

    #[test]
    fn worst_ratio_is_reached_on_axis_or_diagonal() {
        for kind in HeuristicKind::ALL {
            for model in [CostModel::Course, CostModel::Octile] {
                let h = Heuristic::new(kind);
                let cheapest = |dx: u32, dy: u32| match model {
                    CostModel::Course => f64::from(dx.max(dy)),
                    CostModel::Octile => Heuristic::new(HeuristicKind::Octile).estimate(dx, dy),
                };
                let mut worst: f64 = 0.0;
                for dx in 0..20 {
                    for dy in 0..20 {
                        if dx + dy > 0 {
                            worst = worst.max(h.estimate(dx, dy) / cheapest(dx, dy));
                        }
                    }
                }
                assert!(
                    (worst - kind.worst_ratio(model)).abs() < 1e-12,
                    "{kind:?} {model:?}"
                );
            }
        }
    }
}
