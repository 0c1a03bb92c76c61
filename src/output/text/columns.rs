//! The columns of the plan and run tables, defined once: the terminal
//! tables ([`crate::output::text`]) and the report page's tables
//! ([`crate::report::page`]) both render these, from the CSV row types.

use crate::output::rows::{RunSummaryRow, SummaryRow};

/// One column of a table over rows of type `R`.
pub struct Column<R> {
    /// Heading.
    pub head: &'static str,
    /// Width in the terminal (cells are padded to it).
    pub width: usize,
    /// Left-aligned (text) or right-aligned (numbers).
    pub left: bool,
    /// The cell of a row.
    pub cell: fn(&R) -> String,
}

fn dash(v: Option<String>) -> String {
    v.unwrap_or_else(|| "-".into())
}

/// `v` with `d` decimals ([`crate::output::write::decimals`]), or a dash.
fn fixed(v: Option<f64>, d: usize) -> String {
    dash(v.map(|x| crate::output::write::decimals(x, d)))
}

/// The plan table: one row per plan.
pub const PLAN_COLUMNS: [Column<SummaryRow>; 10] = [
    Column {
        head: "case",
        width: 10,
        left: true,
        cell: |s| s.case.clone(),
    },
    Column {
        head: "grid",
        width: 7,
        left: true,
        cell: |s| s.grid.clone(),
    },
    Column {
        head: "res_m",
        width: 5,
        left: false,
        cell: |s| s.resolution.to_string(),
    },
    Column {
        head: "planner",
        width: 14,
        left: true,
        cell: |s| s.planner.clone(),
    },
    Column {
        head: "outcome",
        width: 8,
        left: true,
        cell: |s| s.outcome.clone(),
    },
    Column {
        head: "cost",
        width: 7,
        left: false,
        cell: |s| dash(s.cost.map(|c| c.to_string())),
    },
    Column {
        head: "steps",
        width: 6,
        left: false,
        cell: |s| dash(s.steps.map(|c| c.to_string())),
    },
    Column {
        head: "length_m",
        width: 9,
        left: false,
        cell: |s| fixed(s.length_m, 3),
    },
    Column {
        head: "blocked",
        width: 8,
        left: false,
        cell: |s| dash(s.blocked_cells.map(|c| c.to_string())),
    },
    Column {
        head: "expanded",
        width: 9,
        left: false,
        cell: |s| s.expanded.to_string(),
    },
];

/// The run table: one row per run.
pub const RUN_COLUMNS: [Column<RunSummaryRow>; 18] = [
    Column {
        head: "case",
        width: 10,
        left: true,
        cell: |s| s.case.clone(),
    },
    Column {
        head: "grid",
        width: 7,
        left: true,
        cell: |s| s.grid.clone(),
    },
    Column {
        head: "planner",
        width: 8,
        left: true,
        cell: |s| s.planner.clone(),
    },
    Column {
        head: "mode",
        width: 16,
        left: true,
        cell: |s| s.mode.clone(),
    },
    Column {
        head: "outcome",
        width: 8,
        left: true,
        cell: |s| s.outcome.clone(),
    },
    Column {
        head: "success",
        width: 7,
        left: true,
        cell: |s| crate::output::text::yes_no(s.success).to_string(),
    },
    Column {
        head: "time_s",
        width: 7,
        left: false,
        cell: |s| fixed(s.time_to_goal, 1),
    },
    Column {
        head: "driven_m",
        width: 8,
        left: false,
        cell: |s| fixed(Some(s.path_length), 3),
    },
    Column {
        head: "final_m",
        width: 8,
        left: false,
        cell: |s| fixed(Some(s.final_distance), 4),
    },
    Column {
        head: "xtrack_rms",
        width: 10,
        left: false,
        cell: |s| fixed(Some(s.cross_track_rms), 4),
    },
    Column {
        head: "xtrack_max",
        width: 10,
        left: false,
        cell: |s| fixed(Some(s.cross_track_max), 4),
    },
    Column {
        head: "coll",
        width: 5,
        left: false,
        cell: |s| dash(s.collisions.map(|c| c.to_string())),
    },
    Column {
        head: "contact_s",
        width: 9,
        left: false,
        cell: |s| fixed(s.contact_time, 2),
    },
    Column {
        head: "clear_m",
        width: 8,
        left: false,
        cell: |s| fixed(s.min_clearance, 4),
    },
    Column {
        head: "ref_s",
        width: 6,
        left: false,
        cell: |s| fixed(s.ref_time_to_goal, 1),
    },
    Column {
        head: "diverg_mean_m",
        width: 13,
        left: false,
        cell: |s| fixed(s.divergence_spatial_mean, 4),
    },
    Column {
        head: "diverg_max_m",
        width: 12,
        left: false,
        cell: |s| fixed(s.divergence_spatial_max, 4),
    },
    Column {
        head: "lag_max_s",
        width: 9,
        left: false,
        cell: |s| fixed(s.divergence_lag_max, 2),
    },
];

/// A last column of the terminal table (timing): heading and cell.
pub type Extra<'a, R> = Option<(&'a str, fn(&R) -> String)>;

/// The table as text: a heading line, then a line per row, cells padded to
/// their column's width; `extra` adds a last column (timing) when given.
pub fn render_text<R>(columns: &[Column<R>], rows: &[R], extra: Extra<'_, R>) -> String {
    let pad = |c: &Column<R>, v: &str| {
        if c.left {
            format!("{v:<w$}", w = c.width)
        } else {
            format!("{v:>w$}", w = c.width)
        }
    };
    let mut heads: Vec<String> = columns.iter().map(|c| pad(c, c.head)).collect();
    if let Some((h, _)) = extra {
        heads.push(format!("{h:>8}"));
    }
    let mut s = heads.join(" ").trim_end().to_string();
    s.push('\n');
    for r in rows {
        let mut cells: Vec<String> = columns.iter().map(|c| pad(c, &(c.cell)(r))).collect();
        if let Some((_, f)) = extra {
            cells.push(format!("{:>8}", f(r)));
        }
        s.push_str(cells.join(" ").trim_end());
        s.push('\n');
    }
    s
}

/// The table as the report page's cells.
pub fn render_cells<R>(columns: &[Column<R>], rows: &[&R]) -> crate::output::page::Table {
    crate::output::page::Table {
        caption: String::new(),
        head: columns.iter().map(|c| c.head.to_string()).collect(),
        rows: rows
            .iter()
            .map(|r| columns.iter().map(|c| (c.cell)(r)).collect())
            .collect(),
    }
}

/// `yes`, `no`, or `-` when unknown.
pub fn yes_no(v: Option<bool>) -> &'static str {
    match v {
        Some(true) => "yes",
        Some(false) => "no",
        None => "-",
    }
}
