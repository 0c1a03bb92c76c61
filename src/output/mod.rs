//! Output files: CSV rows with a stable, documented schema (docs/outputs.md,
//! "Output files"), figures, pages and the printed text, in layers, bottom
//! to top (each file imports only its own layer and those below it;
//! `tests/integration/layers.rs` checks the order `ARCHITECTURE.md` states):
//!
//! - [`write`](mod@write): all-or-nothing writes ([`Outputs`]) and number formatting;
//! - [`rows`]: every CSV schema row;
//! - [`figures`]: figure data built from rows;
//! - [`draw`]: the SVG and PNG doors (plotters, resvg) and text maps;
//! - [`bundles`]: a plan's, a run's, a sweep's figures with their rows, and
//!   each job's file set;
//! - [`readback`]: rows read back from a folder and its figures redrawn;
//! - [`page`]: the HTML page frame, the drive players, means over seeds;
//! - [`text`]: the terminal tables and descriptions;
//! - [`sweep`]: a sweep's folder, aggregate and page.

/// Appends a line to a `String` (the text gridnav prints).
macro_rules! say {
    ($s:expr, $($arg:tt)*) => {{
        let _ = writeln!($s, $($arg)*);
    }};
}

pub mod bundles;
pub mod draw;
pub mod figures;
pub mod page;
pub mod readback;
pub mod rows;
pub mod sweep;
pub mod text;
pub mod write;

pub use self::write::{Outputs, millis, round_m, to_csv, write_atomic};
