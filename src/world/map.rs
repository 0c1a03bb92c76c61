//! Maps as worlds: a ROS `map_server` map (a YAML file with `image`,
//! `resolution`, `origin`, `negate`, `occupied_thresh`, `free_thresh`,
//! `mode`, beside its PGM or PNG image), a MovingAI `.map`, or a bare PNG
//! or PGM image, read into a [`PixelMap`]: square pixels, each free,
//! occupied or unknown.
//!
//! A world file wraps a map with a `[map]` table (`file`, `resolution`
//! where the file carries none, `origin`, `unknown`); `--world lab.yaml`
//! is the same as a world file holding only `[map] file = "lab.yaml"`.
//! The world is the map's rectangle; its obstacles are the file's own
//! (first, so that events name them as written) and the map's blocked
//! pixels (occupied, and unknown unless `unknown = "free"`) merged into
//! rectangles exactly on the pixels; the truth is cells at the map's
//! resolution, the same for every planning grid; a planning cell of any
//! size is occupied when any pixel overlapping its interior is. Without
//! `[[grids]]`, one preset `map` at the map's resolution, inflated by the
//! robot's radius rounded up to whole pixels.

use std::path::{Path, PathBuf};

use yaml_rust2::{Yaml, YamlLoader};

use crate::named::named_enum;

use crate::error::{Error, Result};
use crate::geometry::Point2;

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

/// What kind of file a map is, by its name's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapKind {
    /// A ROS `map_server` YAML (`.yaml`, `.yml`) and the image it names.
    Ros,
    /// A MovingAI `.map` (rows of `.`, `G`, `S` free; `@`, `O`, `T`, `W`
    /// blocked).
    MovingAi,
    /// A bare PNG or PGM image, read as `map_server` reads one with its
    /// defaults (trinary, `occupied_thresh` 0.65, `free_thresh` 0.196, not
    /// negated).
    Image,
}

impl MapKind {
    /// The kind of the map file `path`, or `None` for another extension.
    pub fn of(path: &Path) -> Option<MapKind> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "yaml" | "yml" => Some(MapKind::Ros),
            "map" => Some(MapKind::MovingAi),
            "png" | "pgm" => Some(MapKind::Image),
            _ => None,
        }
    }

    /// Whether the file gives the pixel's side and the origin itself (a
    /// ROS YAML does; a `[map]` table must give them for the others).
    pub fn carries_frame(self) -> bool {
        self == MapKind::Ros
    }

    /// What a `[map]`'s `file` may be.
    pub const EXPECTED: &'static str =
        "a map file: .yaml or .yml (ROS map_server), .map (MovingAI), or .png or .pgm (an image)";
}

/// The world's map, as the world keeps it: where it came from and its frame.
#[derive(Debug, Clone, PartialEq)]
pub struct MapInfo {
    /// The map file as the world file names it.
    pub file: String,
    /// Its kind.
    pub kind: MapKind,
    /// Pixels across.
    pub width: u32,
    /// Pixels up.
    pub height: u32,
    /// Side of a pixel, m.
    pub resolution: f64,
    /// The lower-left corner of the lower-left pixel, m.
    pub origin: Point2,
    /// What its unknown pixels are.
    pub unknown: Unknown,
}

/// A map read from its files.
#[derive(Debug, Clone, PartialEq)]
pub struct PixelMap {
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

/// The largest map file read, bytes: an image of [`MAX_MAP_PIXELS`] at 4
/// bytes a pixel, and some (a `.map` is a byte a cell and a line break a
/// row).
pub const MAX_MAP_FILE_BYTES: u64 = 4 * MAX_MAP_PIXELS + (1 << 20);

/// The largest world file read, bytes.
pub const MAX_WORLD_FILE_BYTES: u64 = 64 << 20;

/// The bytes of the regular file `path`, at most `cap` of them.
///
/// # Errors
/// [`Error::Io`] for a file that cannot be read, is not a regular file (a
/// folder, a pipe, a device: reading one could block or never end), or is
/// larger than `cap`.
pub fn read_file(path: &Path, cap: u64) -> Result<Vec<u8>> {
    use std::io::Read as _;
    let io = |source: std::io::Error| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if meta.is_dir() {
        return Err(io(std::io::Error::other("is a folder, expected a file")));
    }
    if !meta.is_file() {
        return Err(io(std::io::Error::other(
            "is not a regular file (a pipe or a device), expected a file",
        )));
    }
    if meta.len() > cap {
        return Err(io(std::io::Error::other(format!(
            "is {} bytes, more than the {cap} bytes gridnav reads from such a file",
            meta.len()
        ))));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(cap + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > cap {
        return Err(io(std::io::Error::other(format!(
            "grew past the {cap} bytes gridnav reads from such a file"
        ))));
    }
    Ok(bytes)
}

/// A file a world reads beside it: its name as a sweep folder keeps it
/// (the file's base name) and its bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapFile {
    /// The file's base name.
    pub name: String,
    /// Its bytes.
    pub bytes: Vec<u8>,
}

/// Where a world's map files are read from.
#[derive(Debug, Clone, Copy)]
pub enum MapFiles<'a> {
    /// From disk, each relative to the folder of the file that names it.
    Disk,
    /// A folder's copies: each file by its base name from `files`, named
    /// in messages as in `dir`.
    Carried {
        /// The folder that holds the copies (for messages).
        dir: &'a Path,
        /// The copies.
        files: &'a [MapFile],
    },
}

/// Reads a world's map files and keeps the bytes it read, so that a
/// sweep folder can carry them.
#[derive(Debug)]
pub struct MapReader<'a> {
    from: MapFiles<'a>,
    /// The files read, in the order read.
    pub read: Vec<MapFile>,
}

impl<'a> MapReader<'a> {
    /// A reader of files from `from`.
    pub fn new(from: MapFiles<'a>) -> MapReader<'a> {
        MapReader {
            from,
            read: Vec::new(),
        }
    }

    /// The bytes of the file `name`, named by the file `by` (relative to
    /// its folder), and the path that names it in messages; `field` is
    /// the field that names it.
    ///
    /// # Errors
    /// [`Error::Io`] for a file that cannot be read; [`Error::Argument`]
    /// for a name with no base name, or one whose base name another file
    /// read has with other bytes (a folder keeps them by base name).
    pub fn read(&mut self, name: &str, by: &Path, field: &str) -> Result<(PathBuf, Vec<u8>)> {
        let base = Path::new(name)
            .file_name()
            .map(|b| b.to_string_lossy().into_owned())
            .ok_or_else(|| {
                bad(
                    by,
                    field,
                    format!("{name:?}"),
                    "a file's name (with a base name)",
                )
            })?;
        let (path, bytes) = match self.from {
            MapFiles::Disk => {
                let path = by.parent().unwrap_or(Path::new("")).join(name);
                let bytes = read_file(&path, MAX_MAP_FILE_BYTES)?;
                (path, bytes)
            }
            MapFiles::Carried { dir, files } => {
                let path = dir.join(&base);
                let file = files
                    .iter()
                    .find(|f| f.name == base)
                    .ok_or_else(|| Error::Io {
                        path: path.clone(),
                        source: std::io::Error::new(
                            std::io::ErrorKind::NotFound,
                            "the folder's copy of a map file is missing",
                        ),
                    })?;
                (path, file.bytes.clone())
            }
        };
        match self.read.iter().find(|f| f.name == base) {
            Some(f) if f.bytes != bytes => {
                return Err(bad(
                    by,
                    field,
                    format!("{name:?}"),
                    &format!(
                        "a file whose base name {base:?} no other map file of the world has (a sweep folder keeps them by base name)"
                    ),
                ));
            }
            Some(_) => {}
            None => self.read.push(MapFile {
                name: base,
                bytes: bytes.clone(),
            }),
        }
        Ok((path, bytes))
    }
}

/// How pixel values become free, occupied or unknown.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Thresholds {
    negate: bool,
    occupied: f64,
    free: f64,
    mode: Mode,
}

impl Thresholds {
    /// `map_server`'s defaults.
    const DEFAULT: Thresholds = Thresholds {
        negate: false,
        occupied: 0.65,
        free: 0.196,
        mode: Mode::Trinary,
    };
}

/// The YAML's fields, checked.
struct Fields {
    image: String,
    resolution: f64,
    origin: Point2,
    thresholds: Thresholds,
}

/// An error naming the `file` and its `field`.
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

/// The YAML's thresholds (`negate`, `occupied_thresh`, `free_thresh`,
/// `mode`), `map_server`'s defaults where absent.
fn thresholds(doc: &Yaml, file: &Path) -> Result<Thresholds> {
    let d = Thresholds::DEFAULT;
    let negate = match &doc["negate"] {
        Yaml::BadValue | Yaml::Integer(0) | Yaml::Boolean(false) => false,
        Yaml::Integer(1) | Yaml::Boolean(true) => true,
        other => return Err(bad(file, "negate", shown(other), "0 or 1")),
    };
    let thresh = |field: &str, default: f64| -> Result<f64> {
        let v = number(doc, file, field)?.unwrap_or(default);
        if (0.0..=1.0).contains(&v) {
            Ok(v)
        } else {
            Err(bad(file, field, v, "a probability from 0 to 1"))
        }
    };
    let occupied = thresh("occupied_thresh", d.occupied)?;
    let free = thresh("free_thresh", d.free)?;
    if free > occupied {
        return Err(bad(
            file,
            "free_thresh",
            free,
            &format!("at most occupied_thresh ({occupied})"),
        ));
    }
    let mode = match &doc["mode"] {
        Yaml::BadValue => d.mode,
        Yaml::String(s) => s
            .parse()
            .map_err(|_| bad(file, "mode", format!("{s:?}"), "trinary, scale or raw"))?,
        other => return Err(bad(file, "mode", shown(other), "trinary, scale or raw")),
    };
    Ok(Thresholds {
        negate,
        occupied,
        free,
        mode,
    })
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
    Ok(Fields {
        image,
        resolution,
        origin: origin(&doc, file)?,
        thresholds: thresholds(&doc, file)?,
    })
}

/// A pixel of mean channel value `v` (0 to 255) and alpha `a` under `t`.
fn classify(t: &Thresholds, v: f64, a: u8) -> Pixel {
    if t.mode == Mode::Raw {
        let p = v;
        return if p > 100.0 {
            Pixel::Unknown
        } else if p > t.occupied * 100.0 {
            Pixel::Occupied
        } else if p < t.free * 100.0 {
            Pixel::Free
        } else {
            Pixel::Unknown
        };
    }
    if a == 0 {
        return Pixel::Unknown;
    }
    let p = if t.negate {
        v / 255.0
    } else {
        (255.0 - v) / 255.0
    };
    if p > t.occupied {
        Pixel::Occupied
    } else if p < t.free {
        Pixel::Free
    } else {
        Pixel::Unknown
    }
}

/// The pixels of the PGM or PNG image `bytes` (from `path`) under `t`:
/// its width, height and pixels from the bottom row (the first image row
/// is the top of the map).
fn decode(bytes: &[u8], path: &Path, t: &Thresholds) -> Result<(u32, u32, Vec<Pixel>)> {
    let reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
    let (w, h) = reader.into_dimensions().map_err(|e| {
        bad(
            path,
            "image",
            e,
            "a PGM or PNG image (map_server's formats)",
        )
    })?;
    let pixels = u64::from(w) * u64::from(h);
    if pixels == 0 || pixels > MAX_MAP_PIXELS {
        return Err(bad(
            path,
            "size",
            format!("{w} x {h} pixels"),
            &format!("between 1 and {MAX_MAP_PIXELS} pixels"),
        ));
    }
    let img = image::load_from_memory(bytes)
        .map_err(|e| bad(path, "image", e, "a PGM or PNG image"))?
        .into_rgba8();
    let mut out = vec![Pixel::Unknown; pixels as usize];
    for (x, row, p) in img.enumerate_pixels() {
        let [r, g, b, a] = p.0;
        let v = (f64::from(r) + f64::from(g) + f64::from(b)) / 3.0;
        let y = h - 1 - row;
        out[(y as usize) * (w as usize) + x as usize] = classify(t, v, a);
    }
    Ok((w, h, out))
}

/// An error at line `line` of `file`.
fn line_error(file: &str, line: usize, message: String) -> Error {
    Error::Line {
        file: file.to_string(),
        line,
        message,
    }
}

/// Reads a MovingAI header through the line `map`: the map's width and
/// height (an octile map of at most [`MAX_MAP_PIXELS`]), and the lines
/// read.
fn read_header<'t>(
    lines: &mut impl Iterator<Item = &'t str>,
    file: &str,
) -> Result<(u32, u32, usize)> {
    let err = |line: usize, message: String| line_error(file, line, message);
    let (mut width, mut height, mut kind) = (None, None, None);
    let mut n = 0;
    loop {
        n += 1;
        let Some(line) = lines.next() else {
            return Err(err(n, "the header ends before the line `map`".into()));
        };
        let mut words = line.split_whitespace();
        match (words.next(), words.next(), words.next()) {
            (Some("map"), None, None) => break,
            (Some("type"), Some(t), None) => kind = Some((t.to_string(), n)),
            (Some(key @ ("height" | "width")), Some(v), None) => {
                let v: u32 = v.parse().ok().filter(|&v| v > 0).ok_or_else(|| {
                    err(n, format!("`{key}` is {v:?}, expected a whole number > 0"))
                })?;
                if key == "height" {
                    height = Some(v);
                } else {
                    width = Some(v);
                }
            }
            _ => {
                return Err(err(
                    n,
                    format!(
                        "header line {line:?}, expected `type octile`, `height H`, `width W` or `map`"
                    ),
                ));
            }
        }
    }
    match kind {
        Some((t, _)) if t == "octile" => {}
        Some((t, line)) => {
            return Err(err(
                line,
                format!("map type is {t:?}, expected `octile` (the only benchmark type)"),
            ));
        }
        None => {
            return Err(err(
                n,
                "the header lacks `type octile` before the line `map`".into(),
            ));
        }
    }
    let (Some(w), Some(h)) = (width, height) else {
        return Err(err(n, "the header lacks `height` or `width`".into()));
    };
    let cells = u64::from(w) * u64::from(h);
    if cells > MAX_MAP_PIXELS {
        return Err(err(
            n,
            format!(
                "the header's map is {w} x {h} = {cells} cells, more than the {MAX_MAP_PIXELS} cells gridnav reads from a MovingAI map"
            ),
        ));
    }
    Ok((w, h, n))
}

/// Reads a MovingAI map's `h` rows of `w` characters each, the top row
/// first, after the header's `n` lines (blank lines may follow): the
/// pixels from the bottom row.
fn read_rows<'t>(
    (w, h): (u32, u32),
    lines: impl Iterator<Item = &'t str>,
    mut n: usize,
    file: &str,
) -> Result<Vec<Pixel>> {
    let err = |line: usize, message: String| line_error(file, line, message);
    let mut out = vec![Pixel::Free; (w as usize) * (h as usize)];
    let mut rows = 0u32;
    for line in lines {
        n += 1;
        if rows == h {
            if line.trim().is_empty() {
                continue;
            }
            return Err(err(n, format!("more than the header's {h} rows")));
        }
        // Characters, not bytes: a non-ASCII character is named whole.
        let chars = line.chars().count();
        if chars != w as usize {
            return Err(err(
                n,
                format!("row {rows} has {chars} characters, expected the header's width {w}"),
            ));
        }
        let y = (h - 1 - rows) as usize;
        for (x, ch) in line.chars().enumerate() {
            out[y * w as usize + x] = match ch {
                '.' | 'G' | 'S' => Pixel::Free,
                '@' | 'O' | 'T' | 'W' => Pixel::Occupied,
                _ => {
                    return Err(err(
                        n,
                        format!("column {x} is {ch:?}, expected one of . G S @ O T W"),
                    ));
                }
            };
        }
        rows += 1;
    }
    if rows != h {
        return Err(err(
            n,
            format!("the map has {rows} rows, expected the header's height {h}"),
        ));
    }
    Ok(out)
}

impl PixelMap {
    /// The map of a ROS YAML file's `bytes` (from `path`), its image read
    /// by `reader` relative to it.
    ///
    /// # Errors
    /// [`Error::Syntax`] for YAML that does not parse; [`Error::Argument`]
    /// naming the field, or the image, that is wrong; the reader's errors.
    pub fn ros(bytes: &[u8], path: &Path, reader: &mut MapReader) -> Result<PixelMap> {
        let text = std::str::from_utf8(bytes)
            .map_err(|_| bad(path, "document", "bytes that are not UTF-8", "YAML text"))?;
        let f = fields(text, path)?;
        let (image_path, image) = reader.read(&f.image, path, "image")?;
        let (width, height, pixels) = decode(&image, &image_path, &f.thresholds)?;
        Ok(PixelMap {
            width,
            height,
            resolution: f.resolution,
            origin: f.origin,
            pixels,
        })
    }

    /// The map of a bare PGM or PNG image's `bytes` (from `path`), its
    /// pixels `resolution` m wide from `origin`, read with `map_server`'s
    /// default thresholds.
    ///
    /// # Errors
    /// [`Error::Argument`] naming the image that does not decode.
    pub fn image(bytes: &[u8], path: &Path, resolution: f64, origin: Point2) -> Result<PixelMap> {
        let (width, height, pixels) = decode(bytes, path, &Thresholds::DEFAULT)?;
        Ok(PixelMap {
            width,
            height,
            resolution,
            origin,
            pixels,
        })
    }

    /// The map of a MovingAI `.map`'s text (`file` names it), its cells
    /// `resolution` m wide from `origin`.
    ///
    /// # Errors
    /// [`Error::Line`] naming the line for a bad header, a row whose
    /// length is not the header's width, an unknown terrain character, or
    /// a wrong number of rows.
    pub fn movingai(text: &str, file: &str, resolution: f64, origin: Point2) -> Result<PixelMap> {
        let mut lines = text.lines().map(|l| l.strip_suffix('\r').unwrap_or(l));
        let (width, height, n) = read_header(&mut lines, file)?;
        let pixels = read_rows((width, height), lines, n, file)?;
        Ok(PixelMap {
            width,
            height,
            resolution,
            origin,
            pixels,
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

    /// Pixel corner `(x, y)`, m.
    pub fn corner(&self, x: u32, y: u32) -> Point2 {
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

    /// The inflation of a robot of `radius` m rounded up to whole pixels,
    /// m (at least one pixel), as a short decimal.
    pub fn inflation_for(&self, radius: f64) -> f64 {
        let cells = (radius / self.resolution - 1e-9).ceil().max(1.0);
        (cells * self.resolution * 1e9).round() / 1e9
    }
}

/// The world file that `--world MAP` stands for: the map `path` (a ROS
/// YAML or a MovingAI `.map`, which gets 1 m cells as MovingAI counts
/// them) wrapped in a `[map]` table, named by the file's stem, its
/// unknown pixels `unknown`.
///
/// # Errors
/// [`Error::Argument`] for a path that is no map file, or an image (its
/// pixels' size is the world file's to give).
pub fn wrapper(path: &Path, unknown: Unknown) -> Result<String> {
    wrapper_at(path, unknown, None)
}

/// [`wrapper`], a MovingAI map's cells `resolution` m (`None`: 1 m).
///
/// # Errors
/// As [`wrapper`].
pub fn wrapper_at(path: &Path, unknown: Unknown, resolution: Option<f64>) -> Result<String> {
    if path.file_name().and_then(|s| s.to_str()).is_none() {
        return Err(Error::argument(
            "world",
            path.display(),
            "a map file whose name is UTF-8 text (it is written into the world's [map] table): rename it, or wrap it in a world file",
        ));
    }
    let resolution = match MapKind::of(path) {
        Some(MapKind::Ros) => "",
        Some(MapKind::MovingAi) => &format!("resolution = {:?}\n", resolution.unwrap_or(1.0)),
        Some(MapKind::Image) => {
            return Err(Error::argument(
                "world",
                path.display(),
                format!(
                    "a world file: an image carries no pixel size, so wrap it in one with [map] file = {:?} and resolution = its pixel side in m",
                    path.file_name()
                        .map_or_else(String::new, |s| s.to_string_lossy().into_owned())
                ),
            ));
        }
        None => return Err(Error::argument("world", path.display(), MapKind::EXPECTED)),
    };
    let name = path
        .file_stem()
        .map_or_else(|| "map".into(), |s| s.to_string_lossy().into_owned());
    let file = path
        .file_name()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    Ok(format!(
        "name = {name:?}\n[map]\nfile = {file:?}\n{resolution}unknown = \"{unknown}\"\n"
    ))
}

/// The world of the map at `path` (a ROS YAML or a MovingAI `.map`), as
/// [`wrapper`] makes it.
///
/// # Errors
/// As [`wrapper`] and the world file's own reading.
pub fn load_world(path: &Path, unknown: Unknown) -> Result<crate::world::World> {
    let text = wrapper(path, unknown)?;
    crate::world::World::from_toml_str(&text, &path.display().to_string())
}

/// Whether `path` names a map file (a ROS YAML, a MovingAI `.map`, a PNG
/// or PGM image) rather than a world file.
pub fn is_map_file(path: &Path) -> bool {
    MapKind::of(path).is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(rows: &[&str]) -> PixelMap {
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
        PixelMap {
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
    fn inflation_is_the_radius_in_whole_pixels() {
        let m = map(&["."]);
        // 0.15 m rounded up to whole 0.5 m pixels.
        assert!((m.inflation_for(0.15) - 0.5).abs() < 1e-12);
        assert!((m.inflation_for(0.5) - 0.5).abs() < 1e-12);
        assert!((m.inflation_for(0.51) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn thresholds_read_as_map_server_reads_them() {
        let t = Thresholds::DEFAULT;
        assert_eq!(classify(&t, 0.0, 255), Pixel::Occupied);
        assert_eq!(classify(&t, 254.0, 255), Pixel::Free);
        assert_eq!(classify(&t, 205.0, 255), Pixel::Unknown);
        assert_eq!(classify(&t, 0.0, 0), Pixel::Unknown);
    }

    #[test]
    fn a_movingai_map_reads_its_rows_from_the_top() {
        let m = PixelMap::movingai(
            "type octile\nheight 2\nwidth 3\nmap\n.@.\nT..\n",
            "t.map",
            1.0,
            Point2::new(0.0, 0.0),
        )
        .unwrap();
        assert_eq!((m.width, m.height), (3, 2));
        assert_eq!(m.pixel(1, 1), Pixel::Occupied);
        assert_eq!(m.pixel(0, 0), Pixel::Occupied);
        assert_eq!(m.pixel(1, 0), Pixel::Free);
    }

    #[test]
    fn kinds_come_from_the_extension() {
        assert_eq!(MapKind::of(Path::new("a/lab.YAML")), Some(MapKind::Ros));
        assert_eq!(MapKind::of(Path::new("x.map")), Some(MapKind::MovingAi));
        assert_eq!(MapKind::of(Path::new("x.pgm")), Some(MapKind::Image));
        assert_eq!(MapKind::of(Path::new("x.toml")), None);
    }
}
