//! The drawing doors: SVG figures from figure data (`plot.rs`, the only
//! file that uses plotters), PNG from SVG (`png.rs`, the only one that uses
//! resvg) and text maps (`ascii.rs`).

mod ascii;
mod plot;
pub mod png;

pub use self::ascii::ascii_map;
pub use self::plot::{
    band_svg, grid_svg, heuristic_paths_svg, heuristics_svg, outcome_svg, plan_svg, run_svg,
    scatter_svg, series_svg, side_by_side_svg,
};

/// A drawn figure with its caption, as a page shows it.
#[derive(Debug, Clone, Default)]
pub struct Figure {
    /// What it shows, and what to see in it.
    pub caption: String,
    /// The SVG text.
    pub svg: String,
    /// The figure's file, relative to the page (empty: none). A linked
    /// figure spans the row at its natural width, and a click opens the
    /// file at full size.
    pub href: String,
}

impl Figure {
    /// A figure.
    pub fn new(caption: impl Into<String>, svg: impl Into<String>) -> Figure {
        Figure {
            caption: caption.into(),
            svg: svg.into(),
            href: String::new(),
        }
    }
}
