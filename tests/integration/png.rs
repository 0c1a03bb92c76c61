//! PNG figures (`--png`): each command writes a PNG beside every SVG, twice
//! its size, that decodes, is not blank, draws its paths in their colours
//! (not filled black wedges), and is the same bytes from run to run and
//! when `gridnav plot --png` redraws it. The refusals are rows of
//! `catalogue/flags.rs`.

use crate::figures::gridnav;
use crate::support::scratch;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Drives `case` with a physical world of 1 m blocks (fast) into `out`,
/// with `--png` (which implies `--svg`).
fn run_with_png(case: &str, out: &str, dir: &Path) {
    let query = ["run", "--case", case, "--truth-resolution", "1"];
    gridnav(
        &[&query[..], &["--out", out, "--png", "--no-timing"]].concat(),
        dir,
    );
}

/// A decoded PNG: width, height, RGBA bytes.
struct Image {
    width: u32,
    height: u32,
    rgba: Vec<u8>,
}

impl Image {
    fn read(path: &Path) -> Image {
        let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info();
        let mut reader = reader.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut rgba = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut rgba).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgba, "{}", path.display());
        assert_eq!(info.bit_depth, png::BitDepth::Eight, "{}", path.display());
        Image {
            width: info.width,
            height: info.height,
            rgba,
        }
    }

    fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = 4 * (y as usize * self.width as usize + x as usize);
        [
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ]
    }

    /// The share of pixels within 16 of `rgb` in every channel.
    fn share(&self, rgb: [u8; 3]) -> f64 {
        let n = self
            .rgba
            .chunks_exact(4)
            .filter(|p| (0..3).all(|c| p[c].abs_diff(rgb[c]) <= 16))
            .count();
        n as f64 / (f64::from(self.width) * f64::from(self.height))
    }
}

/// An SVG's size (its `width`, `height`) and its polylines as (stroke
/// colour, points).
struct Svg {
    width: u32,
    height: u32,
    polylines: Vec<(String, Vec<(f64, f64)>)>,
}

fn svg(path: &Path) -> Svg {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let root = doc.root_element();
    let size = |a: &str| root.attribute(a).unwrap().parse::<u32>().unwrap();
    let polylines = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| {
            let points = n
                .attribute("points")
                .unwrap()
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            (n.attribute("stroke").unwrap_or("").to_string(), points)
        })
        .collect();
    Svg {
        width: size("width"),
        height: size("height"),
        polylines,
    }
}

fn rgb(hex: &str) -> [u8; 3] {
    let h = hex.trim_start_matches('#');
    let c = |i: usize| u8::from_str_radix(&h[i..i + 2], 16).unwrap();
    [c(0), c(2), c(4)]
}

/// Checks the PNG beside `svg_path`: twice the SVG's size, opaque, not
/// blank, no black wedges, and (given a colour) the midpoints of the
/// segments of the polylines stroked in `colour` mostly in that colour.
fn check_png(svg_path: &Path, colour: Option<&str>) {
    let s = svg(svg_path);
    let png = svg_path.with_extension("png");
    let img = Image::read(&png);
    let at = png.display();
    assert_eq!((img.width, img.height), (2 * s.width, 2 * s.height), "{at}");
    assert!(
        img.rgba.chunks_exact(4).all(|p| p[3] == 255),
        "{at}: opaque"
    );
    let white = img.share([255, 255, 255]);
    assert!(white < 0.99, "{at}: {white} white, blank");
    // Axes, ticks and text are black: a few per cent. A path filled as a
    // polygon (a wedge) would blacken far more.
    let black = img.share([0, 0, 0]);
    assert!(black < 0.05, "{at}: {black} black");
    let Some(colour) = colour else { return };
    let want = rgb(colour);
    let mut on = 0;
    let mut all = 0;
    for (_, points) in s.polylines.iter().filter(|(c, _)| c == colour) {
        for pair in points.windows(2) {
            let (x, y) = (pair[0].0.midpoint(pair[1].0), pair[0].1.midpoint(pair[1].1));
            // The pixel or one within 2 px of it (at twice the size): the
            // heading arrows drawn over a trajectory cover its centre line
            // here and there.
            let (px, py) = ((2.0 * x) as i64, (2.0 * y) as i64);
            all += 1;
            let near = (-2..=2).any(|dy| {
                (-2..=2).any(|dx| {
                    let (qx, qy) = (px + dx, py + dy);
                    qx >= 0 && qy >= 0 && (qx as u32) < img.width && (qy as u32) < img.height && {
                        let p = img.pixel(qx as u32, qy as u32);
                        (0..3).all(|c| p[c].abs_diff(want[c]) <= 24)
                    }
                })
            });
            if near {
                on += 1;
            }
        }
    }
    assert!(all > 0, "{at}: no {colour} polyline");
    assert!(2 * on >= all, "{at}: {on} of {all} path points in {colour}");
}

fn pngs_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "png" || x == "svg") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

fn bytes(paths: &[PathBuf]) -> HashMap<PathBuf, Vec<u8>> {
    paths
        .iter()
        .map(|p| (p.clone(), std::fs::read(p).unwrap()))
        .collect()
}

#[test]
fn png_beside_every_svg_of_plan_run_and_heuristics_drawn_in_its_colours() {
    let dir = scratch("png-commands");
    // --png implies --svg.
    gridnav(
        &[
            "plan",
            "--case",
            "fine-B",
            "--out",
            "p",
            "--png",
            "--no-timing",
        ],
        &dir,
    );
    run_with_png("coarse-A", "r", &dir);
    gridnav(
        &[
            "heuristics",
            "--cases",
            "coarse-A",
            "--out",
            "h",
            "--png",
            "--no-timing",
        ],
        &dir,
    );
    let files = pngs_under(&dir);
    let svgs: Vec<_> = files
        .iter()
        .filter(|p| p.extension().unwrap() == "svg")
        .collect();
    assert_eq!(svgs.len(), 5, "{files:?}");
    for s in &svgs {
        assert!(s.with_extension("png").is_file(), "{}", s.display());
    }
    // The planned path (blue), the physics body (red), the commanded speed.
    check_png(&dir.join("p/plan.svg"), Some("#1F77B4"));
    check_png(&dir.join("r/run.svg"), Some("#D62728"));
    check_png(&dir.join("r/run-series.svg"), Some("#1F77B4"));
    let h = Image::read(&dir.join("h/heuristics.png"));
    let s = svg(&dir.join("h/heuristics.svg"));
    assert_eq!((h.width, h.height), (2 * s.width, 2 * s.height));
    // The zero heuristic's bars are blue.
    assert!(h.share(rgb("#1F77B4")) > 0.001);
    // Without --png, no PNG.
    gridnav(&["plan", "--case", "fine-A", "--out", "q", "--svg"], &dir);
    assert!(!dir.join("q/plan.png").exists());
}

#[test]
fn png_is_the_same_bytes_from_run_to_run_and_when_plot_redraws_it() {
    let dir = scratch("png-determinism");
    for out in ["a", "b"] {
        run_with_png("coarse-B", out, &dir);
    }
    let a = bytes(&pngs_under(&dir.join("a")));
    let b = bytes(&pngs_under(&dir.join("b")));
    assert_eq!(a.len(), 4);
    for (p, v) in &a {
        let q = dir.join("b").join(p.file_name().unwrap());
        assert!(&b[&q] == v, "{} differs", p.display());
    }
    for p in a.keys().filter(|p| p.extension().unwrap() == "png") {
        std::fs::remove_file(p).unwrap();
    }
    gridnav(&["plot", "a", "--png"], &dir);
    assert_eq!(bytes(&pngs_under(&dir.join("a"))), a);
}

#[test]
fn main_job_png_writes_a_png_beside_every_svg() {
    let dir = scratch("png-main");
    gridnav(&["--out", "o", "--png", "--no-timing"], &dir);
    let files = pngs_under(&dir.join("o"));
    let svgs: Vec<_> = files
        .iter()
        .filter(|p| p.extension().unwrap() == "svg")
        .collect();
    assert!(svgs.len() > 60, "{}", svgs.len());
    assert_eq!(files.len(), 2 * svgs.len());
    // The heading arrows cover much of a drive's path: only the sizes,
    // the background and the absence of wedges are checked on every one.
    for s in &svgs {
        check_png(s, None);
    }
    check_png(&dir.join("o/plans/fine-C/plan.svg"), Some("#1F77B4"));
}
