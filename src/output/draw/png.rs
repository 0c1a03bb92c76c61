//! PNG copies of the SVG figures, rendered in-process with resvg (a
//! pure-Rust SVG renderer on tiny-skia). This is the only file that uses
//! resvg.
//!
//! A PNG is drawn at [`PNG_SCALE`] times the SVG's size in pixels (a
//! 605 x 1000 `plan.svg` makes a 1210 x 2000 `plan.png`), on the white the
//! figures paint first. Every text is set in DejaVu Sans, embedded in the
//! binary (`assets/fonts/`), whatever family the SVG names: no system
//! font is looked up, so a PNG is the same, byte for byte, on every
//! machine.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use resvg::{tiny_skia, usvg};

use crate::error::{Error, Result};
use crate::output::write::Outputs;

/// Pixels of a PNG per SVG pixel (user unit).
pub const PNG_SCALE: f32 = 2.0;

/// DejaVu Sans 2.37 (`assets/fonts/README.md` says where it comes from).
const FONT: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/assets/fonts/DejaVuSans.ttf"
));

/// The family name inside [`FONT`].
const FONT_FAMILY: &str = "DejaVu Sans";

/// The renderer's options: only the embedded font, mapped to every
/// generic family (a named family that is not found falls back to the
/// serif family, which is it too).
fn options() -> usvg::Options<'static> {
    let mut fonts = usvg::fontdb::Database::new();
    fonts.load_font_data(FONT.to_vec());
    fonts.set_serif_family(FONT_FAMILY);
    fonts.set_sans_serif_family(FONT_FAMILY);
    fonts.set_monospace_family(FONT_FAMILY);
    fonts.set_cursive_family(FONT_FAMILY);
    fonts.set_fantasy_family(FONT_FAMILY);
    usvg::Options {
        font_family: FONT_FAMILY.to_string(),
        fontdb: Arc::new(fonts),
        // Nothing outside the SVG is read: gridnav's figures embed no image.
        image_href_resolver: usvg::ImageHrefResolver {
            resolve_data: Box::new(|_, _, _| None),
            resolve_string: Box::new(|_, _| None),
        },
        ..usvg::Options::default()
    }
}

/// Renders an SVG document to PNG bytes at [`PNG_SCALE`] times its size.
///
/// # Errors
/// [`Error::Render`] naming `path` (the SVG's file, for the message) when the
/// text is not SVG, the image would be empty or too large, or the PNG
/// cannot be encoded.
pub fn svg_to_png(svg: &[u8], path: &Path) -> Result<Vec<u8>> {
    render(svg, path, &options())
}

fn render(svg: &[u8], path: &Path, options: &usvg::Options) -> Result<Vec<u8>> {
    let fail = |what: String| Error::Render {
        what: path.display().to_string(),
        message: format!("cannot render it as PNG: {what}"),
    };
    let tree = usvg::Tree::from_data(svg, options).map_err(|e| fail(e.to_string()))?;
    let size = (tree.size().to_int_size().scale_by(PNG_SCALE))
        .ok_or_else(|| fail("the scaled image has no pixels".into()))?;
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).ok_or_else(|| {
        fail(format!(
            "{} x {} pixels is too large",
            size.width(),
            size.height()
        ))
    })?;
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(PNG_SCALE, PNG_SCALE),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| fail(e.to_string()))
}

/// The PNG beside an SVG file: `plan.svg` -> `plan.png`.
pub fn png_path(svg: &Path) -> PathBuf {
    svg.with_extension("png")
}

impl Outputs {
    /// Adds a PNG beside every SVG file in the set (`plan.svg` ->
    /// `plan.png`, see [`svg_to_png`]), written with the rest, all or
    /// nothing. Returns how many were added.
    ///
    /// # Errors
    /// As [`svg_to_png`].
    pub fn add_pngs(&mut self) -> Result<usize> {
        self.add_pngs_with(&|_, _| ())
    }

    /// [`Outputs::add_pngs`], calling `tick(done, total)` as each PNG is
    /// rendered (from the rendering threads: a progress bar's door).
    ///
    /// # Errors
    /// As [`svg_to_png`].
    pub fn add_pngs_with(&mut self, tick: &(dyn Fn(u64, u64) + Sync)) -> Result<usize> {
        let options = options();
        let svgs: Vec<&(PathBuf, Vec<u8>)> = self
            .files
            .iter()
            .filter(|(path, _)| path.extension().is_some_and(|e| e == "svg"))
            .collect();
        // On every core; the PNGs come back in the SVGs' order, so the set
        // is the same whatever the number of threads.
        let total = svgs.len() as u64;
        let done = std::sync::atomic::AtomicU64::new(0);
        let pngs = crate::study::sweep::par_map(&svgs, |(path, bytes)| {
            let png = render(bytes, path, &options).map(|png| (png_path(path), png));
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            tick(n, total);
            png
        })
        .into_iter()
        .collect::<Result<Vec<_>>>()?;
        let n = pngs.len();
        self.files.extend(pngs);
        Ok(n)
    }
}
