//! ROS `map_server` maps as worlds: a YAML file (`image`, `resolution`,
//! `origin`, `negate`, `occupied_thresh`, `free_thresh`, `mode`) beside
//! its image (PGM or PNG, the first row the top of the map).
//!
//! The world is the map's rectangle; its obstacles are the occupied pixels
//! (and, by default, the unknown ones) merged into rectangles, exactly on
//! the pixels; the truth is those cells at the map's resolution, the same
//! for every planning grid; a planning cell of any size is occupied when
//! any pixel overlapping its interior is. The robot, control, noise and
//! physics are the documented defaults; one grid preset, `map`, at the
//! map's resolution, inflated by the robot's radius rounded up to whole
//! cells; no cases (`--start`, `--goal`).

use std::path::Path;

use yaml_rust2::{Yaml, YamlLoader};

use crate::named::named_enum;

use crate::error::{Error, Result};
use crate::geometry::Point2;
use crate::world::{Obstacle, Shape, World};

/// Most pixels a map may have: 4000 x 4000 and more (the grid's own cap,
/// so that the truth at the map's resolution is a grid gridnav builds).
pub const MAX_MAP_PIXELS: u64 = crate::world::DEFAULT_MAX_CELLS;

named_enum! {
    /// What an unknown pixel is.
    #[derive(Default)]
    pub enum Unknown ("unknown") {
        /// An obstacle (the default: the robot keeps out of what the map
        /// did not see).
        #[default]
        Occupied = "occupied",
        /// Free space.
        Free = "free",
    }
}

named_enum! {
    /// How a pixel's value is read (`map_server`'s `mode`).
    #[derive(Default)]
    pub enum Mode ("mode") {
        /// Occupied above `occupied_thresh`, free below `free_thresh`,
        /// unknown between.
        #[default]
        Trinary = "trinary",
        /// As trinary; the values between are unknown here too (gridnav's
        /// world is free or occupied).
        Scale = "scale",
        /// The value is the occupancy in percent (0 free, 100 occupied,
        /// above 100 unknown), held against the thresholds.
        Raw = "raw",
    }
}

/// One pixel of a map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pixel {
    /// Free space.
    Free,
    /// An obstacle.
    Occupied,
    /// Neither seen free nor occupied.
    Unknown,
}

/// A map read from its YAML and image.
#[derive(Debug, Clone, PartialEq)]
pub struct RosMap {
    /// Pixels across.
    pub width: u32,
    /// Pixels up.
    pub height: u32,
    /// Side of a pixel, m.
    pub resolution: f64,
    /// Where the lower-left pixel's lower-left corner is, m.
    pub origin: Point2,
    /// The pixels, row by row from the bottom (y up), each row from x = 0.
    pub pixels: Vec<Pixel>,
}

/// The YAML's fields, checked.
struct Fields {
    image: String,
    resolution: f64,
    origin: Point2,
    negate: bool,
    occupied: f64,
    free: f64,
    mode: Mode,
}

/// An error naming the YAML `file` and its `field`.
fn bad(file: &Path, field: &str, value: impl std::fmt::Display, expected: &str) -> Error {
    Error::argument(
        format!("{}: {field}", file.display()),
        value,
        expected.to_string(),
    )
}

/// A number field of `doc` (an integer is a number too).
fn number(doc: &Yaml, file: &Path, field: &str) -> Result<Option<f64>> {
    match &doc[field] {
        Yaml::BadValue => Ok(None),
        Yaml::Real(_) | Yaml::Integer(_) => {
            let v = match &doc[field] {
                Yaml::Integer(i) => *i as f64,
                other => other.as_f64().unwrap_or(f64::NAN),
            };
            if v.is_finite() {
                Ok(Some(v))
            } else {
                Err(bad(file, field, v, "a finite number"))
            }
        }
        other => Err(bad(file, field, shown(other), "a number")),
    }
}

/// A YAML value as a message shows it.
fn shown(v: &Yaml) -> String {
    match v {
        Yaml::String(s) => format!("{s:?}"),
        Yaml::Real(r) => r.clone(),
        Yaml::Integer(i) => i.to_string(),
        Yaml::Boolean(b) => b.to_string(),
        Yaml::Array(_) => "a list".into(),
        Yaml::Hash(_) => "a table".into(),
        _ => "nothing".into(),
    }
}

/// The YAML's `origin`: `[x, y, yaw]`, the yaw 0.
fn origin(doc: &Yaml, file: &Path) -> Result<Point2> {
    match &doc["origin"] {
        Yaml::Array(v) if v.len() == 3 => {
            let n = |k: usize, what: &str| match &v[k] {
                Yaml::Integer(i) => Ok(*i as f64),
                y @ Yaml::Real(_) => y.as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
                    bad(
                        file,
                        "origin",
                        shown(y),
                        &format!("[x, y, yaw]: {what} a finite number"),
                    )
                }),
                y => Err(bad(
                    file,
                    "origin",
                    shown(y),
                    &format!("[x, y, yaw]: {what} a number"),
                )),
            };
            let (x, y, yaw) = (n(0, "x")?, n(1, "y")?, n(2, "yaw")?);
            if yaw != 0.0 {
                return Err(bad(
                    file,
                    "origin",
                    format!("yaw {yaw}"),
                    "a yaw of 0 (gridnav's worlds are axis-aligned: rotate the map image instead)",
                ));
            }
            Ok(Point2::new(x, y))
        }
        other => Err(bad(
            file,
            "origin",
            shown(other),
            "[x, y, yaw] in m, m, rad",
        )),
    }
}

/// Reads and checks the YAML's fields.
fn fields(text: &str, file: &Path) -> Result<Fields> {
    let docs = YamlLoader::load_from_str(text).map_err(|e| Error::Syntax {
        file: file.display().to_string(),
        message: e.to_string(),
    })?;
    let doc = docs.first().cloned().unwrap_or(Yaml::Null);
    if doc.as_hash().is_none() {
        return Err(bad(
            file,
            "document",
            shown(&doc),
            "a map_server YAML table",
        ));
    }
    let image = doc["image"]
        .as_str()
        .ok_or_else(|| bad(file, "image", shown(&doc["image"]), "the image file's name"))?
        .to_string();
    let resolution = number(&doc, file, "resolution")?
        .ok_or_else(|| bad(file, "resolution", "nothing", "the pixel side in m"))?;
    if resolution <= 0.0 {
        return Err(bad(file, "resolution", resolution, "a pixel side > 0 m"));
    }
    let origin = origin(&doc, file)?;
    let negate = match &doc["negate"] {
        Yaml::BadValue | Yaml::Integer(0) | Yaml::Boolean(false) => false,
        Yaml::Integer(1) | Yaml::Boolean(true) => true,
        other => return Err(bad(file, "negate", shown(other), "0 or 1")),
    };
    let thresh = |field: &str, default: f64| -> Result<f64> {
        let v = number(&doc, file, field)?.unwrap_or(default);
        if (0.0..=1.0).contains(&v) {
            Ok(v)
        } else {
            Err(bad(file, field, v, "a probability from 0 to 1"))
        }
    };
    let occupied = thresh("occupied_thresh", 0.65)?;
    let free = thresh("free_thresh", 0.196)?;
    if free > occupied {
        return Err(bad(
            file,
            "free_thresh",
            free,
            &format!("at most occupied_thresh ({occupied})"),
        ));
    }
    let mode = match &doc["mode"] {
        Yaml::BadValue => Mode::Trinary,
        Yaml::String(s) => s
            .parse()
            .map_err(|_| bad(file, "mode", format!("{s:?}"), "trinary, scale or raw"))?,
        other => return Err(bad(file, "mode", shown(other), "trinary, scale or raw")),
    };
    Ok(Fields {
        image,
        resolution,
        origin,
        negate,
        occupied,
        free,
        mode,
    })
}

/// A pixel of mean channel value `v` (0 to 255) and alpha `a` under `f`.
fn classify(f: &Fields, v: f64, a: u8) -> Pixel {
    if f.mode == Mode::Raw {
        let p = v;
        return if p > 100.0 {
            Pixel::Unknown
        } else if p > f.occupied * 100.0 {
            Pixel::Occupied
        } else if p < f.free * 100.0 {
            Pixel::Free
        } else {
            Pixel::Unknown
        };
    }
    if a == 0 {
        return Pixel::Unknown;
    }
    let p = if f.negate {
        v / 255.0
    } else {
        (255.0 - v) / 255.0
    };
    if p > f.occupied {
        Pixel::Occupied
    } else if p < f.free {
        Pixel::Free
    } else {
        Pixel::Unknown
    }
}

impl RosMap {
    /// Reads the map of the YAML file at `path` (its image relative to it).
    ///
    /// # Errors
    /// [`Error::Io`] for a file that cannot be read; [`Error::Syntax`] for
    /// YAML that does not parse; [`Error::Argument`] naming the field, or
    /// the image, that is wrong.
    pub fn load(path: &Path) -> Result<RosMap> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let f = fields(&text, path)?;
        let image_path = path.parent().unwrap_or(Path::new("")).join(&f.image);
        let bytes = std::fs::read(&image_path).map_err(|source| Error::Io {
            path: image_path.clone(),
            source,
        })?;
        let reader = image::ImageReader::new(std::io::Cursor::new(&bytes))
            .with_guessed_format()
            .map_err(|source| Error::Io {
                path: image_path.clone(),
                source,
            })?;
        let (w, h) = reader.into_dimensions().map_err(|e| {
            bad(
                &image_path,
                "image",
                e,
                "a PGM or PNG image (map_server's formats)",
            )
        })?;
        let pixels = u64::from(w) * u64::from(h);
        if pixels == 0 || pixels > MAX_MAP_PIXELS {
            return Err(bad(
                &image_path,
                "size",
                format!("{w} x {h} pixels"),
                &format!("between 1 and {MAX_MAP_PIXELS} pixels"),
            ));
        }
        let img = image::load_from_memory(&bytes)
            .map_err(|e| bad(&image_path, "image", e, "a PGM or PNG image"))?
            .into_rgba8();
        let mut out = vec![Pixel::Unknown; pixels as usize];
        for (x, row, p) in img.enumerate_pixels() {
            let [r, g, b, a] = p.0;
            let v = (f64::from(r) + f64::from(g) + f64::from(b)) / 3.0;
            // The first image row is the top of the map.
            let y = h - 1 - row;
            out[(y as usize) * (w as usize) + x as usize] = classify(&f, v, a);
        }
        Ok(RosMap {
            width: w,
            height: h,
            resolution: f.resolution,
            origin: f.origin,
            pixels: out,
        })
    }

    /// Pixel `(x, y)` (y up from the bottom row).
    pub fn pixel(&self, x: u32, y: u32) -> Pixel {
        self.pixels[(y as usize) * (self.width as usize) + x as usize]
    }

    /// Whether pixel `(x, y)` is an obstacle, unknown pixels as `unknown`.
    pub fn blocked(&self, x: u32, y: u32, unknown: Unknown) -> bool {
        match self.pixel(x, y) {
            Pixel::Occupied => true,
            Pixel::Free => false,
            Pixel::Unknown => unknown == Unknown::Occupied,
        }
    }

    /// The lower-left corner of pixel corner `(x, y)`, m.
    fn corner(&self, x: u32, y: u32) -> Point2 {
        Point2::new(
            self.origin.x + f64::from(x) * self.resolution,
            self.origin.y + f64::from(y) * self.resolution,
        )
    }

    /// The blocked pixels as rectangles `(x0, y0, x1, y1)` of pixel
    /// corners (x1, y1 exclusive): each row's runs, a run extended up while
    /// the row above is blocked (and not yet covered) all along it. Every
    /// blocked pixel is in exactly one.
    pub fn rectangles(&self, unknown: Unknown) -> Vec<(u32, u32, u32, u32)> {
        let (w, h) = (self.width, self.height);
        let mut taken = vec![false; self.pixels.len()];
        let at = |x: u32, y: u32| (y as usize) * (w as usize) + x as usize;
        let mut out = Vec::new();
        for y in 0..h {
            let mut x = 0;
            while x < w {
                if taken[at(x, y)] || !self.blocked(x, y, unknown) {
                    x += 1;
                    continue;
                }
                let x0 = x;
                while x < w && !taken[at(x, y)] && self.blocked(x, y, unknown) {
                    x += 1;
                }
                let run =
                    |yy: u32| (x0..x).all(|xx| !taken[at(xx, yy)] && self.blocked(xx, yy, unknown));
                let mut y1 = y + 1;
                while y1 < h && run(y1) {
                    y1 += 1;
                }
                for yy in y..y1 {
                    for xx in x0..x {
                        taken[at(xx, yy)] = true;
                    }
                }
                out.push((x0, y, x, y1));
            }
        }
        out
    }

    /// The map as a world named `name` (from `source`): see the module.
    ///
    /// # Errors
    /// As the world file's own checks, which the world's frame passes.
    pub fn world(&self, name: &str, source: &str, unknown: Unknown) -> Result<World> {
        let max = self.corner(self.width, self.height);
        let radius = crate::world::Robot::default().radius;
        // The robot's radius rounded up to whole pixels.
        let cells = (radius / self.resolution - 1e-9).ceil().max(1.0);
        let frame = format!(
            "name = {name:?}\n\
             description = \"ROS map_server map {source}: {w} x {h} pixels of {res} m, unknown pixels {unknown}\"\n\
             [bounds]\nx_min = {x0:?}\nx_max = {x1:?}\ny_min = {y0:?}\ny_max = {y1:?}\n\
             [[grids]]\nname = \"map\"\nresolution = {res:?}\ninflation = {infl:?}\n\
             [physics]\ntruth = \"cells\"\ntruth_resolution = {res:?}\n",
            w = self.width,
            h = self.height,
            res = self.resolution,
            x0 = self.origin.x,
            x1 = max.x,
            y0 = self.origin.y,
            y1 = max.y,
            // Whole pixels, as a decimal (0.15, not 0.15000000000000002).
            infl = (cells * self.resolution * 1e9).round() / 1e9,
        );
        let mut world = World::from_toml_str(&frame, source)?;
        world.obstacles = self
            .rectangles(unknown)
            .into_iter()
            .map(|(x0, y0, x1, y1)| Obstacle {
                id: None,
                shape: Shape::Rect {
                    min: self.corner(x0, y0),
                    max: self.corner(x1, y1),
                },
                present: true,
            })
            .collect();
        Ok(world)
    }
}

/// The world of the ROS map whose YAML is at `path`, named by the file's
/// stem, its unknown pixels `unknown`.
///
/// # Errors
/// As [`RosMap::load`] and [`RosMap::world`].
pub fn load_world(path: &Path, unknown: Unknown) -> Result<World> {
    let name = path
        .file_stem()
        .map_or_else(|| "map".into(), |s| s.to_string_lossy().into_owned());
    RosMap::load(path)?.world(&name, &path.display().to_string(), unknown)
}

/// Whether `path` names a ROS map's YAML (`.yaml` or `.yml`).
pub fn is_map_yaml(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(rows: &[&str]) -> RosMap {
        // Rows as drawn, the top first: '#' occupied, '.' free, '?' unknown.
        let (w, h) = (rows[0].len() as u32, rows.len() as u32);
        let mut pixels = Vec::new();
        for r in rows.iter().rev() {
            pixels.extend(r.chars().map(|c| match c {
                '#' => Pixel::Occupied,
                '.' => Pixel::Free,
                _ => Pixel::Unknown,
            }));
        }
        RosMap {
            width: w,
            height: h,
            resolution: 0.5,
            origin: Point2::new(-1.0, 2.0),
            pixels,
        }
    }

    #[test]
    fn rectangles_cover_each_blocked_pixel_once() {
        let m = map(&["##..", "##.#", "?..#", "####"]);
        for unknown in [Unknown::Occupied, Unknown::Free] {
            let rects = m.rectangles(unknown);
            let mut count = vec![0; m.pixels.len()];
            for &(x0, y0, x1, y1) in &rects {
                for y in y0..y1 {
                    for x in x0..x1 {
                        count[(y * m.width + x) as usize] += 1;
                    }
                }
            }
            for y in 0..m.height {
                for x in 0..m.width {
                    let want = u32::from(m.blocked(x, y, unknown));
                    assert_eq!(count[(y * m.width + x) as usize], want, "({x}, {y})");
                }
            }
        }
        // The bottom row is one rectangle; the top-left 2 x 2 block one.
        let rects = m.rectangles(Unknown::Free);
        assert!(rects.contains(&(0, 0, 4, 1)), "{rects:?}");
        assert!(rects.contains(&(0, 2, 2, 4)), "{rects:?}");
    }

    #[test]
    fn the_world_is_the_maps_rectangle_with_a_grid_at_its_resolution() {
        let m = map(&["##..", "##.#", "?..#", "####"]);
        let w = m.world("t", "t.yaml", Unknown::Occupied).unwrap();
        assert_eq!((w.bounds.min.x, w.bounds.min.y), (-1.0, 2.0));
        assert_eq!((w.bounds.max.x, w.bounds.max.y), (1.0, 4.0));
        assert_eq!(w.grids.len(), 1);
        assert!((w.grids[0].params.resolution - 0.5).abs() < 1e-12);
        // 0.15 m rounded up to whole 0.5 m pixels.
        assert!((w.grids[0].params.inflation - 0.5).abs() < 1e-12);
        assert!(w.cases.is_empty());
    }

    #[test]
    fn thresholds_read_as_map_server_reads_them() {
        let f = Fields {
            image: String::new(),
            resolution: 1.0,
            origin: Point2::new(0.0, 0.0),
            negate: false,
            occupied: 0.65,
            free: 0.196,
            mode: Mode::Trinary,
        };
        assert_eq!(classify(&f, 0.0, 255), Pixel::Occupied);
        assert_eq!(classify(&f, 254.0, 255), Pixel::Free);
        assert_eq!(classify(&f, 205.0, 255), Pixel::Unknown);
        assert_eq!(classify(&f, 0.0, 0), Pixel::Unknown);
    }
}
