//! The world file schema (TOML, serde) and its validation into [`World`].
//!
//! Numbers and points are read as `toml::Spanned` so that a value outside its
//! domain is reported with the line it stands on. The schema is documented in
//! `worlds/README.md`.

use std::collections::HashSet;

use serde::Deserialize;
use toml::Spanned;

/// The largest |coordinate| of the bounds, m (UTM's are below 1e7).
const MAX_COORDINATE: f64 = 1e8;

/// The longest side of a world, m.
const MAX_SIDE: f64 = 1e5;

/// The smallest robot or obstacle radius, m: below it the body's inertia
/// and the wheels' lever arms vanish in `f32`, and a collider is no
/// obstacle to the physics.
const MIN_RADIUS: f64 = 0.001;

/// The longest name of a case, grid or obstacle.
pub const MAX_NAME: usize = 64;

/// What a name of a case, grid or obstacle must be, as messages say it.
pub const NAME_RULE: &str = "a name of 1 to 64 letters, digits, '-', '_' or '.', starting with a letter or digit (names become file names and flag values)";

/// What a world's name must be, as messages say it.
pub const WORLD_NAME_RULE: &str = "a world name of 1 to 64 characters, not all spaces, none a control, format (invisible) or line-separator character";

/// Whether `n` is a valid world name ([`WORLD_NAME_RULE`]): it is shown, not
/// made a file name.
pub fn is_valid_world_name(n: &str) -> bool {
    (1..=MAX_NAME).contains(&n.chars().count())
        && hidden_char(n, &[]).is_none()
        && !n.chars().all(char::is_whitespace)
}

/// The first character of `text` that is not visible text, as `U+XXXX`
/// with what it is: a format character (Unicode category Cf: the
/// bidirectional overrides and isolates, zero-width spaces and joiners,
/// the byte order mark, soft hyphens, tags), a line or paragraph
/// separator, an invisible filler, or a control character (Cc) other than
/// those `allowed`.
pub fn hidden_char(text: &str, allowed: &[char]) -> Option<String> {
    text.chars().find_map(|c| {
        let what = if is_format_char(c) {
            "a format character (invisible: a bidirectional control, zero-width character or the like)"
        } else if matches!(c, '\u{2028}' | '\u{2029}') {
            "a line or paragraph separator"
        } else if matches!(c, '\u{115F}' | '\u{1160}' | '\u{3164}' | '\u{FFA0}') {
            "an invisible filler"
        } else if c.is_control() && !allowed.contains(&c) {
            "a control character"
        } else {
            return None;
        };
        Some(format!("U+{:04X}, {what}", u32::from(c)))
    })
}

/// Whether `c` is in Unicode's general category Cf (format), as of
/// Unicode 15.
fn is_format_char(c: char) -> bool {
    matches!(u32::from(c),
        0x00AD | 0x0600..=0x0605 | 0x061C | 0x06DD | 0x070F | 0x0890..=0x0891 | 0x08E2
        | 0x180E | 0x200B..=0x200F | 0x202A..=0x202E | 0x2060..=0x2064 | 0x2066..=0x206F
        | 0xFEFF | 0xFFF9..=0xFFFB | 0x110BD | 0x110CD | 0x13430..=0x1343F
        | 0x1BCA0..=0x1BCA3 | 0x1D173..=0x1D17A | 0xE0001 | 0xE0020..=0xE007F)
}

/// Whether `n` is a valid name of a case, grid or obstacle ([`NAME_RULE`]):
/// names become file and folder names (the main job's `plans/<case>`), so
/// no separators, and no name that is `.`, `..` or hidden.
pub fn is_valid_name(n: &str) -> bool {
    (1..=MAX_NAME).contains(&n.len())
        && n.starts_with(|c: char| c.is_ascii_alphanumeric())
        && n.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.')
}

/// `s` cut to 40 characters for a message.
fn shorten(s: &str) -> String {
    match s.char_indices().nth(40) {
        Some((i, _)) => format!("{}...", &s[..i]),
        None => s.to_string(),
    }
}

/// `[x, y]` as a world file writes it: exactly two numbers (serde's
/// `[f64; 2]` would drop a third element silently).
#[derive(Debug, Clone, Copy)]
struct Xy([f64; 2]);

impl<'de> Deserialize<'de> for Xy {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Xy, D::Error> {
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = Xy;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a point [x, y]: an array of exactly two numbers")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> std::result::Result<Xy, A::Error> {
                let mut v = Vec::with_capacity(2);
                while let Some(x) = seq.next_element::<f64>()? {
                    if v.len() == 2 {
                        return Err(serde::de::Error::invalid_length(3, &self));
                    }
                    v.push(x);
                }
                match v[..] {
                    [x, y] => Ok(Xy([x, y])),
                    _ => Err(serde::de::Error::invalid_length(v.len(), &self)),
                }
            }
        }
        d.deserialize_seq(Visit)
    }
}

use super::map::{MapInfo, MapKind, MapReader, PixelMap, Unknown};
use super::{
    Bounds, Case, DriveTrain, Event, EventAction, EventTrigger, GridPreset, Obstacle, PhysicsNoise,
    PhysicsParams, Point2, Robot, RobotLimits, Shape, TruthGeometry, World,
};
use super::{ControlParams, ControllerKind, GridParams, InflationShape, Noise};
use crate::error::{Error, Result};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWorld {
    name: Spanned<String>,
    #[serde(default)]
    description: String,
    bounds: Option<RawBounds>,
    map: Option<RawMap>,
    #[serde(default)]
    robot: RawRobot,
    #[serde(default)]
    obstacles: Vec<RawObstacle>,
    #[serde(default)]
    grids: Vec<RawGrid>,
    #[serde(default)]
    cases: Vec<RawCase>,
    #[serde(default)]
    events: Vec<RawEvent>,
    #[serde(default)]
    control: RawControl,
    #[serde(default)]
    noise: RawNoise,
    #[serde(default)]
    physics: RawPhysics,
    #[serde(default)]
    physics_noise: RawPhysicsNoise,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawPhysics {
    truth: Option<Spanned<String>>,
    truth_resolution: Option<Spanned<f64>>,
    post_radius: Option<Spanned<f64>>,
    dt: Option<Spanned<f64>>,
    obstacle_friction: Option<Spanned<f64>>,
    obstacle_restitution: Option<Spanned<f64>>,
    episode_gap: Option<Spanned<f64>>,
    episode_gap_distance: Option<Spanned<f64>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawPhysicsNoise {
    encoder: Option<Spanned<f64>>,
    wheel_speed: Option<Spanned<f64>>,
    slip: Option<Spanned<f64>>,
    wheel_radius: Option<Spanned<f64>>,
    track_width: Option<Spanned<f64>>,
    mass: Option<Spanned<f64>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawControl {
    controller: Option<Spanned<String>>,
    kp_v: Option<Spanned<f64>>,
    ki_v: Option<Spanned<f64>>,
    kp_omega: Option<Spanned<f64>>,
    ki_omega: Option<Spanned<f64>>,
    integral_limit_v: Option<Spanned<f64>>,
    integral_limit_omega: Option<Spanned<f64>>,
    period: Option<Spanned<f64>>,
    waypoint_tolerance: Option<Spanned<f64>>,
    goal_tolerance: Option<Spanned<f64>>,
    turn_in_place: Option<Spanned<f64>>,
    corner_speed: Option<Spanned<f64>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawNoise {
    xy: Option<Spanned<f64>>,
    theta: Option<Spanned<f64>>,
    v: Option<Spanned<f64>>,
    omega: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEvent {
    obstacle: Spanned<String>,
    action: Spanned<String>,
    at: Option<Spanned<f64>>,
    when_robot_enters: Option<Spanned<RawRegion>>,
    waypoints: Option<Spanned<Vec<Xy>>>,
    speed: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRegion {
    min: Xy,
    max: Xy,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMap {
    file: Spanned<String>,
    resolution: Option<Spanned<f64>>,
    origin: Option<Spanned<Xy>>,
    unknown: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBounds {
    x_min: Spanned<f64>,
    x_max: Spanned<f64>,
    y_min: Spanned<f64>,
    y_max: Spanned<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    radius: Option<Spanned<f64>>,
    start_heading: Option<Spanned<f64>>,
    max_speed: Option<Spanned<f64>>,
    max_omega: Option<Spanned<f64>>,
    max_accel: Option<Spanned<f64>>,
    max_alpha: Option<Spanned<f64>>,
    mass: Option<Spanned<f64>>,
    inertia: Option<Spanned<f64>>,
    track_width: Option<Spanned<f64>>,
    friction: Option<Spanned<f64>>,
    rolling_resistance: Option<Spanned<f64>>,
    motor_time_constant: Option<Spanned<f64>>,
    localization: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObstacle {
    kind: Spanned<String>,
    id: Option<Spanned<String>>,
    at: Option<Spanned<Xy>>,
    center: Option<Spanned<Xy>>,
    radius: Option<Spanned<f64>>,
    min: Option<Spanned<Xy>>,
    max: Option<Spanned<Xy>>,
    present: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGrid {
    name: Spanned<String>,
    resolution: Spanned<f64>,
    #[serde(default)]
    inflation: Option<Spanned<f64>>,
    #[serde(default)]
    inflation_shape: Option<Spanned<String>>,
    #[serde(default)]
    inflate_bounds: Option<Spanned<bool>>,
    #[serde(default)]
    max_cells: Option<Spanned<u64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCase {
    name: Spanned<String>,
    start: Spanned<Xy>,
    goal: Spanned<Xy>,
    grid: Spanned<String>,
}

/// The world file's sections of plain parameters, whose structs check
/// themselves.
const PARAM_SECTIONS: [&str; 5] = ["robot", "control", "noise", "physics", "physics_noise"];

/// A value as written, or `default` when the field is absent (the
/// parameter struct's own check judges it).
fn given(s: Option<&Spanned<f64>>, default: f64) -> f64 {
    s.map_or(default, |s| *s.get_ref())
}

/// Turns byte spans into 1-based line numbers and builds field errors.
struct Ctx<'a> {
    text: &'a str,
    file: &'a str,
    /// The document with every key's place: where a field is written,
    /// whatever its section (the one map from fields to lines).
    spans: Option<toml::Spanned<toml::de::DeTable<'a>>>,
}

impl<'a> Ctx<'a> {
    fn new(text: &'a str, file: &'a str) -> Ctx<'a> {
        Ctx {
            text,
            file,
            spans: toml::de::DeTable::parse(text).ok(),
        }
    }

    /// The line of a byte offset, from 1.
    fn line_at(&self, at: usize) -> usize {
        let at = at.min(self.text.len());
        self.text
            .get(..at)
            .unwrap_or(self.text)
            .matches('\n')
            .count()
            + 1
    }

    /// The line where the key at `path` (`["control", "kp_v"]`,
    /// `["grids", "0", "resolution"]`) is written (0: not written, a
    /// default).
    fn line_of(&self, path: &[&str]) -> usize {
        fn find<'t, 'i>(
            t: &'t toml::de::DeTable<'i>,
            key: &str,
        ) -> Option<(usize, &'t toml::Spanned<toml::de::DeValue<'i>>)> {
            t.iter()
                .find(|(k, _)| k.get_ref() == key)
                .map(|(k, v)| (k.span().start, v))
        }
        let Some((first, rest)) = path.split_first() else {
            return 0;
        };
        let Some(mut at) = self.spans.as_ref().and_then(|d| find(d.get_ref(), first)) else {
            return 0;
        };
        for key in rest {
            let next = match at.1.get_ref() {
                toml::de::DeValue::Table(t) => find(t, key),
                toml::de::DeValue::Array(a) => key
                    .parse::<usize>()
                    .ok()
                    .and_then(|k| a.get(k))
                    .map(|v| (v.span().start, v)),
                _ => None,
            };
            match next {
                Some(next) => at = next,
                None => return 0,
            }
        }
        self.line_at(at.0)
    }

    /// The line where `section.name` is written (0: not written, a
    /// default).
    fn line_of_field(&self, section: &str, name: &str) -> usize {
        self.line_of(&[section, name])
    }

    /// A parameter struct's problem with its field `p.name` of `section`,
    /// as the error of that field's line.
    fn field_problem(&self, section: &str, p: super::FieldProblem) -> Error {
        Error::Field {
            file: self.file.to_string(),
            line: self.line_of_field(section, p.name),
            field: format!("{section}.{}", p.name),
            value: crate::error::value_text(p.value),
            expected: p.expected,
        }
    }

    /// `e`, an error of a parameter struct's own checks naming a field of
    /// a section (`SECTION.NAME` or `SECTION NAME`: `control kp_v`), as
    /// the error of that field's line; any other error as it is.
    fn at_field(&self, e: Error) -> Error {
        self.at_path(e, |name| {
            let (section, field) = name
                .split_once(['.', ' '])
                .filter(|(section, _)| PARAM_SECTIONS.contains(section))?;
            Some((
                format!("{section}.{field}"),
                self.line_of_field(section, field),
            ))
        })
    }

    /// `e`, an [`Error::Argument`] whose name `place` turns into a field
    /// and its line, as that field's error; any other error as it is.
    fn at_path(&self, e: Error, place: impl Fn(&str) -> Option<(String, usize)>) -> Error {
        match e {
            Error::Argument {
                name,
                value,
                expected,
            } => match place(&name) {
                Some((field, line)) => Error::Field {
                    file: self.file.to_string(),
                    line,
                    field,
                    value,
                    expected,
                },
                None => Error::Argument {
                    name,
                    value,
                    expected,
                },
            },
            other => other,
        }
    }

    fn line<T>(&self, s: &Spanned<T>) -> usize {
        self.line_at(s.span().start)
    }

    fn err<T>(
        &self,
        s: &Spanned<T>,
        field: &str,
        value: impl std::fmt::Display,
        expected: &str,
    ) -> Error {
        Error::Field {
            file: self.file.to_string(),
            line: self.line(s),
            field: field.to_string(),
            value: crate::error::value_text(value),
            expected: expected.to_string(),
        }
    }

    /// A finite number satisfying `ok`, described by `expected`.
    fn number(
        &self,
        s: &Spanned<f64>,
        field: &str,
        expected: &str,
        ok: impl Fn(f64) -> bool,
    ) -> Result<f64> {
        let v = *s.get_ref();
        if v.is_finite() && ok(v) {
            Ok(v)
        } else {
            Err(self.err(s, field, v, expected))
        }
    }

    fn point(&self, s: &Spanned<Xy>, field: &str) -> Result<Point2> {
        let Xy([x, y]) = *s.get_ref();
        if x.is_finite() && y.is_finite() {
            Ok(Point2::new(x, y))
        } else {
            Err(self.err(
                s,
                field,
                format!("[{x}, {y}]"),
                "two finite numbers [x, y] in m",
            ))
        }
    }

    fn inside(&self, s: &Spanned<Xy>, field: &str, bounds: &Bounds) -> Result<Point2> {
        let p = self.point(s, field)?;
        if bounds.contains(p) {
            Ok(p)
        } else {
            Err(self.err(
                s,
                field,
                p,
                &format!("a point inside the world bounds ({bounds})"),
            ))
        }
    }

    fn name(&self, s: &Spanned<String>, field: &str, seen: &mut HashSet<String>) -> Result<String> {
        let n = s.get_ref();
        if !is_valid_name(n) {
            return Err(self.err(s, field, format!("{:?}", shorten(n)), NAME_RULE));
        }
        // Names that differ only in case would share a folder on a file
        // system that ignores case.
        if !seen.insert(n.to_ascii_lowercase()) {
            return Err(self.err(
                s,
                field,
                format!("{n:?}"),
                "a name not used before (ignoring case)",
            ));
        }
        Ok(n.clone())
    }
}

/// A table written in the other form than the schema's, in words: the
/// one-table sections (`[robot]`) as an array of tables (`[[robot]]`), or
/// a list (`[[grids]]`) as one table. Looked for when the TOML does not
/// fit the schema.
fn table_form(text: &str, file: &str) -> Option<Error> {
    const ONE: &[&str] = &[
        "bounds",
        "robot",
        "control",
        "physics",
        "physics_noise",
        "noise",
    ];
    const MANY: &[&str] = &["grids", "cases", "obstacles", "events"];
    text.lines().enumerate().find_map(|(i, line)| {
        let t = line.split('#').next().unwrap_or("").trim();
        let message = if let Some(name) = t.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")) {
            let name = name.trim();
            ONE.contains(&name).then(|| {
                format!("`[{name}]` is one table; write `[{name}]`, not `[[{name}]]`")
            })?
        } else {
            let name = t.strip_prefix('[').and_then(|r| r.strip_suffix(']'))?.trim();
            MANY.contains(&name).then(|| {
                format!(
                    "`[[{name}]]` is a list of tables, one for each entry; write `[[{name}]]`, not `[{name}]`"
                )
            })?
        };
        Some(Error::Line {
            file: file.to_string(),
            line: i + 1,
            message,
        })
    })
}

/// The world's name and description are visible text.
fn check_texts(ctx: &Ctx, raw: &RawWorld) -> Result<()> {
    let name = raw.name.get_ref();
    if !is_valid_world_name(name) {
        let rule = match hidden_char(name, &[]) {
            Some(c) => format!("{WORLD_NAME_RULE}, and visible text: it holds {c}"),
            None => WORLD_NAME_RULE.to_string(),
        };
        return Err(ctx.err(&raw.name, "name", format!("{:?}", shorten(name)), &rule));
    }
    if let Some(c) = hidden_char(&raw.description, &['\t', '\n', '\r']) {
        return Err(Error::Field {
            file: ctx.file.to_string(),
            line: ctx.line_of(&["description"]),
            field: "description".into(),
            value: format!("{:?}", shorten(&raw.description)),
            expected: format!("visible text: it holds {c}"),
        });
    }
    Ok(())
}

/// How a world file's map is read: its files, and what its unknown
/// pixels are when the command line says (over the file's `unknown`).
pub(super) struct Load<'a> {
    /// The reader of the map's files (and what it read).
    pub reader: MapReader<'a>,
    /// `--unknown`, over the file's `[map] unknown`.
    pub unknown: Option<Unknown>,
    /// The world file's path, the folder its `[map]` file is read from.
    pub by: std::path::PathBuf,
}

pub(super) fn parse(text: &str, file: &str, load: &mut Load) -> Result<World> {
    let raw: RawWorld = toml::from_str(text).map_err(|e| {
        table_form(text, file).unwrap_or_else(|| Error::Syntax {
            file: file.to_string(),
            message: e.to_string().trim_end().to_string(),
        })
    })?;
    let ctx = Ctx::new(text, file);
    let map = match (&raw.map, &raw.bounds) {
        (Some(_), Some(_)) => {
            return Err(Error::Field {
                file: file.to_string(),
                line: ctx.line_of(&["bounds"]),
                field: "bounds".into(),
                value: "a [bounds] table".into(),
                expected: "no [bounds] beside [map]: the map gives the world's bounds".into(),
            });
        }
        (None, None) => {
            return Err(Error::Syntax {
                file: file.to_string(),
                message: "missing table `bounds` (the world's rectangle), or a [map] table (a map file that gives it)".into(),
            });
        }
        (Some(m), None) => Some(read_map(&ctx, m, load)?),
        (None, Some(_)) => None,
    };
    let bounds = match (&map, &raw.bounds) {
        (Some((info, _)), _) => map_bounds(info),
        (None, Some(b)) => bounds(&ctx, b)?,
        (None, None) => unreachable!("refused above"),
    };
    let robot = robot(&ctx, &raw.robot, &bounds)?;
    let mut obstacles = obstacles(&ctx, &raw.obstacles, &bounds)?;
    let mut names = HashSet::new();
    let mut warnings = Vec::new();
    let mut grids = raw
        .grids
        .iter()
        .enumerate()
        .map(|ig| grid(&ctx, ig, &bounds, &mut names, &mut warnings))
        .collect::<Result<Vec<_>>>()?;
    if let (Some((info, pixels)), true) = (&map, grids.is_empty()) {
        grids.push(map_grid(info, pixels, &robot, &bounds)?);
    }
    let cases = cases(&ctx, &raw.cases, &grids, &bounds)?;
    check_event_counts(&ctx, &raw.events)?;
    let events = raw
        .events
        .iter()
        .enumerate()
        .map(|(i, e)| event(&ctx, i, e, &obstacles, &bounds))
        .collect::<Result<Vec<_>>>()?;
    let control = control(&ctx, &raw.control, &bounds)?;
    check_corner_speed(&ctx, &raw.control, &control, &robot)?;
    let noise = noise(&ctx, &raw.noise)?;
    let truth_res = map.as_ref().map(|(info, _)| info.resolution);
    let mut physics = physics(
        &ctx,
        (&raw.physics, &raw.physics_noise),
        (&grids, truth_res),
        &control,
        &bounds,
    )?;
    // The robot's localization belongs to the physics run.
    physics.localization = localization(&ctx, &raw.robot)?;
    check_texts(&ctx, &raw)?;
    let description = match &map {
        Some((info, _)) if raw.description.is_empty() => map_description(info),
        _ => raw.description,
    };
    // The map's blocked pixels after the file's own obstacles, so that
    // the file's are named (`#i`) and evented as written.
    let info = map.map(|(info, pixels)| {
        obstacles.extend(map_obstacles(&info, &pixels));
        info
    });
    Ok(World {
        control,
        noise,
        physics,
        events,
        name: raw.name.into_inner(),
        description,
        source: file.to_string(),
        bounds,
        obstacles,
        robot,
        grids,
        cases,
        warnings,
        map: info,
    })
}

/// Reads the `[map]` table's map: its frame (`resolution` and `origin`
/// from the table unless the file carries them) and its pixels.
fn read_map(ctx: &Ctx, m: &RawMap, load: &mut Load) -> Result<(MapInfo, PixelMap)> {
    let name = m.file.get_ref();
    let kind = MapKind::of(std::path::Path::new(name))
        .ok_or_else(|| ctx.err(&m.file, "map.file", format!("{name:?}"), MapKind::EXPECTED))?;
    let unknown = match (&m.unknown, load.unknown) {
        (_, Some(u)) => u,
        (Some(s), None) => s.get_ref().parse::<Unknown>().map_err(|_| {
            ctx.err(
                s,
                "map.unknown",
                format!("{:?}", s.get_ref()),
                &Unknown::names(),
            )
        })?,
        (None, None) => Unknown::default(),
    };
    let frame = map_frame(ctx, m, kind)?;
    let (path, bytes) = load
        .reader
        .read(name, &load.by, "map.file")
        .map_err(|e| match e {
            Error::Io { path, source } => ctx.err(
                &m.file,
                "map.file",
                path.display(),
                &format!(
                    "a map file gridnav can read (it {})",
                    crate::error::io_words(&source)
                ),
            ),
            e => e,
        })?;
    let pixels = match (kind, frame) {
        (MapKind::Ros, _) => PixelMap::ros(&bytes, &path, &mut load.reader)?,
        (MapKind::Image, Some((res, origin))) => PixelMap::image(&bytes, &path, res, origin)?,
        (MapKind::MovingAi, Some((res, origin))) => {
            let text = std::str::from_utf8(&bytes).map_err(|_| Error::Line {
                file: path.display().to_string(),
                line: 1,
                message: "the file is not UTF-8 text (a MovingAI map is)".into(),
            })?;
            PixelMap::movingai(text, &path.display().to_string(), res, origin)?
        }
        (_, None) => unreachable!("map_frame gives the frame of a file without one"),
    };
    let far = pixels.corner(pixels.width, pixels.height);
    let (w, h) = (far.x - pixels.origin.x, far.y - pixels.origin.y);
    let inside = |v: f64| v.is_finite() && v.abs() <= MAX_COORDINATE;
    if !(w <= MAX_SIDE && h <= MAX_SIDE && inside(far.x) && inside(far.y)) {
        return Err(ctx.err(
            &m.file,
            "map.file",
            format!(
                "a map {w} m x {h} m from [{:?}, {:?}]",
                pixels.origin.x, pixels.origin.y
            ),
            &format!("a map at most {MAX_SIDE:e} m a side, within +-{MAX_COORDINATE:e} m"),
        ));
    }
    let info = MapInfo {
        file: name.clone(),
        kind,
        width: pixels.width,
        height: pixels.height,
        resolution: pixels.resolution,
        origin: pixels.origin,
        unknown,
    };
    Ok((info, pixels))
}

/// The `[map]` table's `resolution` and `origin` (default `[0, 0]`) for a
/// file that carries none; `None` for a ROS YAML, which carries both (the
/// table's are refused).
fn map_frame(ctx: &Ctx, m: &RawMap, kind: MapKind) -> Result<Option<(f64, Point2)>> {
    if kind.carries_frame() {
        if let Some(r) = &m.resolution {
            return Err(ctx.err(
                r,
                "map.resolution",
                r.get_ref(),
                "no resolution: the ROS YAML gives the pixel side (its own `resolution`)",
            ));
        }
        if let Some(o) = &m.origin {
            return Err(ctx.err(
                o,
                "map.origin",
                format!("{:?}", o.get_ref().0),
                "no origin: the ROS YAML gives it (its own `origin`)",
            ));
        }
        return Ok(None);
    }
    let Some(r) = &m.resolution else {
        return Err(Error::Field {
            file: ctx.file.to_string(),
            line: ctx.line_of(&["map"]),
            field: "map.resolution".into(),
            value: "nothing".into(),
            expected:
                "the side of the map's pixels (cells) in m: a MovingAI map or an image carries none"
                    .into(),
        });
    };
    let res = ctx.number(
        r,
        "map.resolution",
        "a pixel side > 0 m, at most 1000 m",
        |v| v > 0.0 && v <= 1000.0,
    )?;
    let origin = match &m.origin {
        Some(o) => {
            let p = ctx.point(o, "map.origin")?;
            if p.x.abs() > MAX_COORDINATE || p.y.abs() > MAX_COORDINATE {
                return Err(ctx.err(
                    o,
                    "map.origin",
                    format!("{:?}", o.get_ref().0),
                    &format!("[x, y] within +-{MAX_COORDINATE:e} m"),
                ));
            }
            p
        }
        None => Point2::new(0.0, 0.0),
    };
    Ok(Some((res, origin)))
}

/// The map's rectangle, m.
fn map_bounds(info: &MapInfo) -> Bounds {
    let side = |n: u32| f64::from(n) * info.resolution;
    Bounds {
        min: info.origin,
        max: Point2::new(
            info.origin.x + side(info.width),
            info.origin.y + side(info.height),
        ),
    }
}

/// The grid preset `map` of a map world without `[[grids]]`: the map's
/// resolution, inflated by the robot's radius in whole pixels.
fn map_grid(
    info: &MapInfo,
    pixels: &PixelMap,
    robot: &Robot,
    bounds: &Bounds,
) -> Result<GridPreset> {
    let params = GridParams {
        resolution: info.resolution,
        inflation: pixels.inflation_for(robot.radius),
        ..GridParams::default()
    };
    params.validate()?;
    let (nx, ny) = bounds.grid_size(params.resolution);
    if nx * ny > params.max_cells as f64 {
        return Err(Error::argument(
            "map",
            format!("{nx} x {ny} pixels"),
            format!("at most {} cells for its grid", params.max_cells),
        ));
    }
    Ok(GridPreset {
        name: "map".into(),
        params,
    })
}

/// A map world's description when its file gives none.
fn map_description(info: &MapInfo) -> String {
    let what = match info.kind {
        MapKind::Ros => "ROS map_server map",
        MapKind::MovingAi => "MovingAI map",
        MapKind::Image => "image map",
    };
    format!(
        "{what} {}: {} x {} pixels of {} m, unknown pixels {}",
        info.file,
        info.width,
        info.height,
        crate::error::shown(info.resolution),
        info.unknown
    )
}

/// The map's blocked pixels as rectangle obstacles, exactly on the pixels.
fn map_obstacles<'a>(
    info: &'a MapInfo,
    pixels: &'a PixelMap,
) -> impl Iterator<Item = Obstacle> + 'a {
    pixels
        .rectangles(info.unknown)
        .into_iter()
        .map(|(x0, y0, x1, y1)| Obstacle {
            id: None,
            shape: Shape::Rect {
                min: pixels.corner(x0, y0),
                max: pixels.corner(x1, y1),
            },
            present: true,
        })
}

/// The cases, each on a grid preset of `grids`, its name unique, its start
/// and goal inside `bounds`.
fn cases(ctx: &Ctx, raw: &[RawCase], grids: &[GridPreset], bounds: &Bounds) -> Result<Vec<Case>> {
    let mut names = HashSet::new();
    let mut cases = Vec::with_capacity(raw.len());
    for (i, c) in raw.iter().enumerate() {
        let field = |f: &str| format!("cases[{i}].{f}");
        let grid_name = c.grid.get_ref();
        if !grids.iter().any(|g| &g.name == grid_name) {
            let known: Vec<&str> = grids.iter().map(|g| g.name.as_str()).collect();
            return Err(ctx.err(
                &c.grid,
                &field("grid"),
                format!("{grid_name:?}"),
                &format!("the name of a grid preset ({})", known.join(", ")),
            ));
        }
        cases.push(Case {
            name: ctx.name(&c.name, &field("name"), &mut names)?,
            start: ctx.inside(&c.start, &field("start"), bounds)?,
            goal: ctx.inside(&c.goal, &field("goal"), bounds)?,
            grid: grid_name.clone(),
        });
    }
    Ok(cases)
}

/// Refuses a corner speed written in the file above the robot's top speed,
/// m/s (the robot never drives faster).
fn check_corner_speed(
    ctx: &Ctx,
    r: &RawControl,
    control: &ControlParams,
    robot: &Robot,
) -> Result<()> {
    if let Some(s) = &r.corner_speed
        && control.corner_speed > robot.limits.max_speed
    {
        return Err(ctx.err(
            s,
            "control.corner_speed",
            crate::error::shown(control.corner_speed),
            &format!(
                "a speed of at most robot.max_speed ({} m/s): the robot never drives faster",
                crate::error::shown(robot.limits.max_speed)
            ),
        ));
    }
    Ok(())
}

fn control(ctx: &Ctx, r: &RawControl, bounds: &Bounds) -> Result<ControlParams> {
    let params = control_fields(ctx, r)?;
    // The struct's own checks, and those against the world, named at the
    // line of the field they refuse.
    let side = bounds.width().min(bounds.height());
    params
        .validate()
        .and_then(|()| params.check_tolerances(side))
        .map_err(|e| ctx.at_field(e))?;
    Ok(params)
}

fn control_fields(ctx: &Ctx, r: &RawControl) -> Result<ControlParams> {
    let d = ControlParams::default();
    let kind = match &r.controller {
        Some(s) => s.get_ref().parse::<ControllerKind>().map_err(|_| {
            ctx.err(
                s,
                "control.controller",
                format!("{:?}", s.get_ref()),
                "p, pi or course-pi",
            )
        })?,
        None => d.kind,
    };
    Ok(ControlParams {
        kind,
        kp_v: given(r.kp_v.as_ref(), d.kp_v),
        ki_v: given(r.ki_v.as_ref(), d.ki_v),
        kp_omega: given(r.kp_omega.as_ref(), d.kp_omega),
        ki_omega: given(r.ki_omega.as_ref(), d.ki_omega),
        integral_limit_v: given(r.integral_limit_v.as_ref(), d.integral_limit_v),
        integral_limit_omega: given(r.integral_limit_omega.as_ref(), d.integral_limit_omega),
        period: given(r.period.as_ref(), d.period),
        waypoint_tolerance: given(r.waypoint_tolerance.as_ref(), d.waypoint_tolerance),
        goal_tolerance: given(r.goal_tolerance.as_ref(), d.goal_tolerance),
        turn_in_place: given(r.turn_in_place.as_ref(), d.turn_in_place),
        corner_speed: given(r.corner_speed.as_ref(), d.corner_speed),
    })
}

fn noise(ctx: &Ctx, r: &RawNoise) -> Result<Noise> {
    let d = Noise::DEFAULT;
    let noise = Noise {
        xy: given(r.xy.as_ref(), d.xy),
        theta: given(r.theta.as_ref(), d.theta),
        v: given(r.v.as_ref(), d.v),
        omega: given(r.omega.as_ref(), d.omega),
    };
    noise.validate().map_err(|e| ctx.at_field(e))?;
    Ok(noise)
}

/// The physics' truth geometry: cells (of the file's truth resolution, m,
/// else `default_res`) or shapes (with the file's post radius, m, else the
/// default), each refusing the other's field.
fn truth_geometry(ctx: &Ctx, r: &RawPhysics, default_res: f64) -> Result<TruthGeometry> {
    Ok(match r.truth.as_ref().map(|s| (s, s.get_ref().as_str())) {
        None | Some((_, "cells")) => {
            if let Some(p) = &r.post_radius {
                return Err(ctx.err(
                    p,
                    "physics.post_radius",
                    p.get_ref(),
                    "no post_radius unless truth = \"shapes\"",
                ));
            }
            TruthGeometry::Cells {
                resolution: given(r.truth_resolution.as_ref(), default_res),
            }
        }
        Some((_, "shapes")) => {
            if let Some(t) = &r.truth_resolution {
                return Err(ctx.err(
                    t,
                    "physics.truth_resolution",
                    t.get_ref(),
                    "no truth_resolution unless truth = \"cells\"",
                ));
            }
            TruthGeometry::Shapes {
                post_radius: given(r.post_radius.as_ref(), super::DEFAULT_POST_RADIUS),
            }
        }
        Some((s, other)) => {
            return Err(ctx.err(
                s,
                "physics.truth",
                format!("{other:?}"),
                "\"cells\" or \"shapes\"",
            ));
        }
    })
}

/// The physics: its truth at the file's resolution, else the map's
/// (`map_res`), else the finest grid's.
fn physics(
    ctx: &Ctx,
    (r, n): (&RawPhysics, &RawPhysicsNoise),
    (grids, map_res): (&[GridPreset], Option<f64>),
    control: &ControlParams,
    bounds: &Bounds,
) -> Result<PhysicsParams> {
    let d = PhysicsParams::default();
    let finest = grids
        .iter()
        .map(|g| g.params.resolution)
        .fold(f64::INFINITY, f64::min);
    let default_res = match map_res {
        Some(res) => res,
        None if finest.is_finite() => finest,
        None => 0.1,
    };
    let truth = truth_geometry(ctx, r, default_res)?;
    let dc = super::ContactParams::DEFAULT;
    let dn = PhysicsNoise::DEFAULT;
    let p = PhysicsParams {
        // Without a `dt`, the largest step up to the default that divides
        // the control period.
        dt: given(r.dt.as_ref(), super::step_dividing(control.period, d.dt)),
        truth,
        noise: PhysicsNoise {
            wheel_speed: given(n.wheel_speed.as_ref(), dn.wheel_speed),
            slip: given(n.slip.as_ref(), dn.slip),
            wheel_radius: given(n.wheel_radius.as_ref(), dn.wheel_radius),
            track_width: given(n.track_width.as_ref(), dn.track_width),
            mass: given(n.mass.as_ref(), dn.mass),
            encoder: given(n.encoder.as_ref(), dn.encoder),
        },
        contact: super::ContactParams {
            friction: given(r.obstacle_friction.as_ref(), dc.friction),
            restitution: given(r.obstacle_restitution.as_ref(), dc.restitution),
            episode_gap: given(r.episode_gap.as_ref(), dc.episode_gap),
            episode_gap_distance: given(r.episode_gap_distance.as_ref(), dc.episode_gap_distance),
        },
        localization: super::Localization::Truth,
    };
    // The struct's own checks (the step against the period, the geometry,
    // the contact, the noise), then a truth resolution written in the file
    // against the world (a default one too fine is the grid's to refuse);
    // each error at the line of its field.
    p.validate(control.period)
        .and_then(|()| match r.truth_resolution {
            Some(_) => p.check_truth_cells(bounds),
            None => Ok(()),
        })
        .map_err(|e| ctx.at_field(e))?;
    Ok(p)
}

fn bounds(ctx: &Ctx, b: &RawBounds) -> Result<Bounds> {
    // Coordinates as large as UTM's are fine (the world is driven in a
    // frame local to it); a side longer than 100 km is no robot's world.
    let within = |v: f64| v.abs() <= MAX_COORDINATE;
    let lo = format!("a number within +-{MAX_COORDINATE:e} m");
    let x_min = ctx.number(&b.x_min, "bounds.x_min", &lo, within)?;
    let y_min = ctx.number(&b.y_min, "bounds.y_min", &lo, within)?;
    let hi = |min: &str| format!("a number > bounds.{min}, at most {MAX_SIDE:e} m beyond it");
    let x_max = ctx.number(&b.x_max, "bounds.x_max", &hi("x_min"), |v| {
        v > x_min && v - x_min <= MAX_SIDE
    })?;
    let y_max = ctx.number(&b.y_max, "bounds.y_max", &hi("y_min"), |v| {
        v > y_min && v - y_min <= MAX_SIDE
    })?;
    Ok(Bounds {
        min: Point2::new(x_min, y_min),
        max: Point2::new(x_max, y_max),
    })
}

fn robot(ctx: &Ctx, r: &RawRobot, bounds: &Bounds) -> Result<Robot> {
    let d = Robot::default();
    let half_span = 0.5 * bounds.width().min(bounds.height());
    let radius = match &r.radius {
        Some(s) => ctx.number(
            s,
            "robot.radius",
            &format!(
                "a radius of at least {MIN_RADIUS} m that fits in the world (< {half_span} m)"
            ),
            |v| v >= MIN_RADIUS && v < half_span,
        )?,
        None => d.radius.min(0.5 * half_span),
    };
    let start_heading = match &r.start_heading {
        Some(s) => ctx.number(
            s,
            "robot.start_heading",
            "an angle from -2 pi to 2 pi rad",
            |v| v.abs() <= std::f64::consts::TAU,
        )?,
        None => d.start_heading,
    };
    // Each value as written, then each struct's own check; an error names
    // the line of the field it is about.
    let dl = RobotLimits::default();
    let limits = RobotLimits {
        max_speed: given(r.max_speed.as_ref(), dl.max_speed),
        max_omega: given(r.max_omega.as_ref(), dl.max_omega),
        max_accel: given(r.max_accel.as_ref(), dl.max_accel),
        max_alpha: given(r.max_alpha.as_ref(), dl.max_alpha),
    };
    if let Some(p) = limits.check() {
        return Err(ctx.field_problem("robot", p));
    }
    let dd = DriveTrain::for_radius(radius);
    let mass = given(r.mass.as_ref(), dd.mass);
    let drive = DriveTrain {
        mass,
        inertia: given(r.inertia.as_ref(), dd.inertia * mass / dd.mass),
        track_width: given(r.track_width.as_ref(), dd.track_width),
        friction: given(r.friction.as_ref(), dd.friction),
        rolling_resistance: given(r.rolling_resistance.as_ref(), dd.rolling_resistance),
        motor_time_constant: given(r.motor_time_constant.as_ref(), dd.motor_time_constant),
    };
    if let Some(p) = drive.check(radius) {
        return Err(ctx.field_problem("robot", p));
    }
    Ok(Robot {
        radius,
        start_heading,
        limits,
        drive,
    })
}

/// `robot.localization`: `truth` (the default) or `odometry`.
fn localization(ctx: &Ctx, r: &RawRobot) -> Result<super::Localization> {
    Ok(match &r.localization {
        Some(s) => s.get_ref().parse::<super::Localization>().map_err(|_| {
            ctx.err(
                s,
                "robot.localization",
                format!("{:?}", shorten(s.get_ref())),
                "\"truth\" or \"odometry\"",
            )
        })?,
        None => super::Localization::Truth,
    })
}

/// The obstacles, each inside `bounds`, their ids unique.
fn obstacles(ctx: &Ctx, raw: &[RawObstacle], bounds: &Bounds) -> Result<Vec<Obstacle>> {
    let mut ids = HashSet::new();
    raw.iter()
        .enumerate()
        .map(|(i, o)| obstacle(ctx, i, o, bounds, &mut ids))
        .collect()
}

fn obstacle(
    ctx: &Ctx,
    i: usize,
    o: &RawObstacle,
    bounds: &Bounds,
    ids: &mut HashSet<String>,
) -> Result<Obstacle> {
    let field = |f: &str| format!("obstacles[{i}].{f}");
    let id =
        o.id.as_ref()
            .map(|s| ctx.name(s, &field("id"), ids))
            .transpose()?;
    let kind = o.kind.get_ref().as_str();
    check_obstacle_fields(ctx, i, o)?;
    let shape = obstacle_shape(ctx, i, o, bounds)?;
    if !overlaps_bounds(&shape, bounds) {
        return Err(ctx.err(
            &o.kind,
            &field("kind"),
            kind,
            &format!("an obstacle that overlaps the world bounds ({bounds})"),
        ));
    }
    Ok(Obstacle {
        id,
        shape,
        present: o.present.unwrap_or(true),
    })
}

/// Refuses an obstacle of an unknown kind, or with a field its kind does
/// not take or without one it needs.
fn check_obstacle_fields(ctx: &Ctx, i: usize, o: &RawObstacle) -> Result<()> {
    let field = |f: &str| format!("obstacles[{i}].{f}");
    let kind = o.kind.get_ref().as_str();
    // Which fields each kind takes; any other field present is an error.
    let (takes, needs): (&[&str], &[&str]) = match kind {
        "point" => (&["at", "radius"], &["at"]),
        "circle" => (&["center", "radius"], &["center", "radius"]),
        "rect" => (&["min", "max"], &["min", "max"]),
        _ => {
            return Err(ctx.err(
                &o.kind,
                &field("kind"),
                format!("{kind:?}"),
                "one of \"point\", \"circle\", \"rect\"",
            ));
        }
    };
    let present = [
        ("at", o.at.is_some()),
        ("center", o.center.is_some()),
        ("radius", o.radius.is_some()),
        ("min", o.min.is_some()),
        ("max", o.max.is_some()),
    ];
    for (name, is) in present {
        if is && !takes.contains(&name) {
            return Err(ctx.err(
                &o.kind,
                &field(name),
                "present",
                &format!("no `{name}` on a {kind} (it takes {})", takes.join(", ")),
            ));
        }
        if !is && needs.contains(&name) {
            return Err(ctx.err(
                &o.kind,
                &field(name),
                "missing",
                &format!("a {kind} to have `{name}`"),
            ));
        }
    }
    Ok(())
}

/// The shape of an obstacle whose fields [`check_obstacle_fields`] passed:
/// a point (a circle when its radius, m, is not 0), a circle or a rect.
fn obstacle_shape(ctx: &Ctx, i: usize, o: &RawObstacle, bounds: &Bounds) -> Result<Shape> {
    let field = |f: &str| format!("obstacles[{i}].{f}");
    let kind = o.kind.get_ref().as_str();
    Ok(match (kind, &o.at, &o.center, &o.radius, &o.min, &o.max) {
        ("point", Some(at), _, radius, _, _) => {
            let at = ctx.inside(at, &field("at"), bounds)?;
            match radius {
                Some(r) if *r.get_ref() != 0.0 => Shape::Circle {
                    center: at,
                    radius: ctx.number(
                        r,
                        &field("radius"),
                        &format!("a radius of 0 (a point) or at least {MIN_RADIUS} m"),
                        |v| v >= MIN_RADIUS,
                    )?,
                },
                _ => Shape::Point { at },
            }
        }
        ("circle", _, Some(center), Some(radius), _, _) => Shape::Circle {
            center: ctx.point(center, &field("center"))?,
            radius: ctx.number(
                radius,
                &field("radius"),
                &format!("a radius of at least {MIN_RADIUS} m"),
                |v| v >= MIN_RADIUS,
            )?,
        },
        ("rect", _, _, _, Some(min), Some(max)) => {
            let lo = ctx.point(min, &field("min"))?;
            let hi = ctx.point(max, &field("max"))?;
            if !(hi.x > lo.x && hi.y > lo.y) {
                return Err(ctx.err(
                    max,
                    &field("max"),
                    hi,
                    &format!("a corner above and to the right of min {lo}"),
                ));
            }
            Shape::Rect { min: lo, max: hi }
        }
        _ => unreachable!("fields were checked above"),
    })
}

/// The most events a world has: each changing obstacle is a row of
/// `obstacles.csv` and a box of `run.svg` every second of a run.
pub const MAX_EVENTS: usize = 100;

/// The most waypoints of one move.
pub const MAX_MOVE_WAYPOINTS: usize = 100;

/// The most waypoints of all moves of a world.
pub const MAX_WAYPOINTS: usize = 1000;

/// Refuses more than [`MAX_EVENTS`] events, a move of more than
/// [`MAX_MOVE_WAYPOINTS`] waypoints, or more than [`MAX_WAYPOINTS`] in all,
/// at the line of the first past the bound.
fn check_event_counts(ctx: &Ctx, events: &[RawEvent]) -> Result<()> {
    if let Some(e) = events.get(MAX_EVENTS) {
        return Err(ctx.err(
            &e.action,
            &format!("events[{MAX_EVENTS}]"),
            format!("event {} of {}", MAX_EVENTS + 1, events.len()),
            &format!(
                "at most {MAX_EVENTS} events (each changing obstacle is drawn every second of a run: more make outputs of unbounded size)"
            ),
        ));
    }
    let mut total = 0;
    for (i, e) in events.iter().enumerate() {
        let Some(w) = &e.waypoints else { continue };
        let n = w.get_ref().len();
        total += n;
        let field = format!("events[{i}].waypoints");
        if n > MAX_MOVE_WAYPOINTS {
            return Err(ctx.err(
                w,
                &field,
                format!("{n} points"),
                &format!("at most {MAX_MOVE_WAYPOINTS} waypoints in one move"),
            ));
        }
        if total > MAX_WAYPOINTS {
            return Err(ctx.err(
                w,
                &field,
                format!("{n} points, {total} in all so far"),
                &format!("at most {MAX_WAYPOINTS} waypoints in all the moves of a world"),
            ));
        }
    }
    Ok(())
}

fn event(
    ctx: &Ctx,
    i: usize,
    e: &RawEvent,
    obstacles: &[Obstacle],
    bounds: &Bounds,
) -> Result<Event> {
    let field = |f: &str| format!("events[{i}].{f}");
    let name = e.obstacle.get_ref();
    let Some(obstacle) = obstacles
        .iter()
        .position(|o| o.id.as_deref() == Some(name.as_str()))
    else {
        let ids: Vec<&str> = obstacles.iter().filter_map(|o| o.id.as_deref()).collect();
        return Err(ctx.err(
            &e.obstacle,
            &field("obstacle"),
            format!("{name:?}"),
            &format!(
                "the id of an obstacle ({})",
                if ids.is_empty() {
                    "none has an id".to_string()
                } else {
                    ids.join(", ")
                }
            ),
        ));
    };
    Ok(Event {
        obstacle,
        trigger: event_trigger(ctx, i, e, bounds)?,
        action: event_action(ctx, i, e, bounds)?,
    })
}

fn event_trigger(ctx: &Ctx, i: usize, e: &RawEvent, bounds: &Bounds) -> Result<EventTrigger> {
    let field = |f: &str| format!("events[{i}].{f}");
    Ok(match (&e.at, &e.when_robot_enters) {
        (Some(at), None) => {
            EventTrigger::At(ctx.number(at, &field("at"), "a time >= 0 s", |v| v >= 0.0)?)
        }
        (None, Some(region)) => {
            let r = region.get_ref();
            let (lo, hi) = (
                Point2::new(r.min.0[0], r.min.0[1]),
                Point2::new(r.max.0[0], r.max.0[1]),
            );
            let finite = [lo.x, lo.y, hi.x, hi.y].iter().all(|v| v.is_finite());
            if !(finite && lo.x < hi.x && lo.y < hi.y && bounds.contains(lo) && bounds.contains(hi))
            {
                return Err(ctx.err(
                    region,
                    &field("when_robot_enters"),
                    format!("{{ min = {lo}, max = {hi} }}"),
                    &format!(
                        "a rectangle (min below and left of max) inside the world bounds ({bounds})"
                    ),
                ));
            }
            EventTrigger::RobotEnters(Bounds { min: lo, max: hi })
        }
        (Some(at), Some(_)) => {
            return Err(ctx.err(
                at,
                &field("at"),
                "given with `when_robot_enters`",
                "one trigger: `at` (a time) or `when_robot_enters` (a region), not both",
            ));
        }
        (None, None) => {
            return Err(ctx.err(
                &e.action,
                &field("at"),
                "missing",
                "a trigger: `at = <time in s>` or `when_robot_enters = { min = [x, y], max = [x, y] }`",
            ));
        }
    })
}

fn event_action(ctx: &Ctx, i: usize, e: &RawEvent, bounds: &Bounds) -> Result<EventAction> {
    let field = |f: &str| format!("events[{i}].{f}");
    Ok(match e.action.get_ref().as_str() {
        kind @ ("appear" | "vanish") => {
            if let Some(w) = &e.waypoints {
                return Err(ctx.err(
                    w,
                    &field("waypoints"),
                    "present",
                    &format!("no waypoints on a {kind}"),
                ));
            }
            if let Some(sp) = &e.speed {
                return Err(ctx.err(
                    sp,
                    &field("speed"),
                    "present",
                    &format!("no speed on a {kind}"),
                ));
            }
            if kind == "appear" {
                EventAction::Appear
            } else {
                EventAction::Vanish
            }
        }
        "move" => move_action(ctx, i, e, bounds)?,
        other => {
            return Err(ctx.err(
                &e.action,
                &field("action"),
                format!("{other:?}"),
                "one of \"appear\", \"vanish\", \"move\"",
            ));
        }
    })
}

/// A move event's action: its waypoints (one or more, inside `bounds`)
/// and its speed, m/s (above 0, at most the fastest mover the physics
/// catches).
fn move_action(ctx: &Ctx, i: usize, e: &RawEvent, bounds: &Bounds) -> Result<EventAction> {
    let field = |f: &str| format!("events[{i}].{f}");
    let Some(w) = &e.waypoints else {
        return Err(ctx.err(
            &e.action,
            &field("waypoints"),
            "missing",
            "a move to have waypoints",
        ));
    };
    let waypoints: Vec<Point2> = w
        .get_ref()
        .iter()
        .map(|p| Point2::new(p.0[0], p.0[1]))
        .collect();
    if waypoints.is_empty() {
        return Err(ctx.err(
            w,
            &field("waypoints"),
            "no points",
            "one or more points [x, y] in m",
        ));
    }
    if let Some(p) = waypoints
        .iter()
        .find(|p| !(p.x.is_finite() && p.y.is_finite() && bounds.contains(**p)))
    {
        return Err(ctx.err(
            w,
            &field("waypoints"),
            p,
            &format!("points inside the world bounds ({bounds})"),
        ));
    }
    let Some(sp) = &e.speed else {
        return Err(ctx.err(
            &e.action,
            &field("speed"),
            "missing",
            "a move to have a speed in m/s",
        ));
    };
    let speed = ctx.number(
        sp,
        &field("speed"),
        &format!(
            "a speed > 0 and at most {} m/s (the physics catches every crossing up to it)",
            super::MAX_MOVER_SPEED
        ),
        |v| v > 0.0 && v <= super::MAX_MOVER_SPEED,
    )?;
    Ok(EventAction::Move { waypoints, speed })
}

fn overlaps_bounds(shape: &Shape, b: &Bounds) -> bool {
    match *shape {
        Shape::Point { at } => b.contains(at),
        Shape::Circle { center, radius } => {
            let dx = (b.min.x - center.x).max(0.0).max(center.x - b.max.x);
            let dy = (b.min.y - center.y).max(0.0).max(center.y - b.max.y);
            dx.hypot(dy) < radius
        }
        Shape::Rect { min, max } => {
            min.x < b.max.x && max.x > b.min.x && min.y < b.max.y && max.y > b.min.y
        }
    }
}

fn grid(
    ctx: &Ctx,
    (i, g): (usize, &RawGrid),
    bounds: &Bounds,
    names: &mut HashSet<String>,
    warnings: &mut Vec<String>,
) -> Result<GridPreset> {
    let field = |f: &str| format!("grids[{i}].{f}");
    let d = GridParams::default();
    let name = ctx.name(&g.name, &field("name"), names)?;
    let max_cells = match &g.max_cells {
        Some(s) if *s.get_ref() == 0 || *s.get_ref() > super::HARD_MAX_CELLS => {
            return Err(ctx.err(
                s,
                &field("max_cells"),
                s.get_ref(),
                &format!(
                    "a cap from 1 to {} cells (the memory cap)",
                    super::HARD_MAX_CELLS
                ),
            ));
        }
        Some(s) => *s.get_ref(),
        None => d.max_cells,
    };
    let inflation_shape = match &g.inflation_shape {
        Some(s) => s.get_ref().parse::<InflationShape>().map_err(|_| {
            ctx.err(
                s,
                &field("inflation_shape"),
                format!("{:?}", s.get_ref()),
                &InflationShape::names(),
            )
        })?,
        None => d.inflation_shape,
    };
    let params = GridParams {
        resolution: *g.resolution.get_ref(),
        inflation: given(g.inflation.as_ref(), 0.0),
        inflation_shape,
        max_cells,
        inflate_bounds: g.inflate_bounds.as_ref().is_some_and(|s| *s.get_ref()),
    };
    // The struct's own checks, at the line of the field they refuse.
    params.validate().map_err(|e| {
        ctx.at_path(e, |name| {
            Some((field(name), ctx.line_of(&["grids", &i.to_string(), name])))
        })
    })?;
    let (resolution, inflation) = (params.resolution, params.inflation);
    check_grid_cells(ctx, (i, g), bounds, resolution)?;
    grid_warnings(ctx, (i, g), inflation, warnings);
    Ok(GridPreset { name, params })
}

/// Refuses a grid preset, used by a case or not, whose cells of
/// `resolution` m over `bounds` exceed the memory cap.
fn check_grid_cells(
    ctx: &Ctx,
    (i, g): (usize, &RawGrid),
    bounds: &Bounds,
    resolution: f64,
) -> Result<()> {
    let (w, h) = bounds.grid_size(resolution);
    if w * h > super::HARD_MAX_CELLS as f64 {
        return Err(ctx.err(
            &g.resolution,
            &format!("grids[{i}].resolution"),
            crate::error::shown(resolution),
            &format!(
                "a cell side that makes at most {} cells (the memory cap) over the world's bounds: {} x {} cells here",
                super::HARD_MAX_CELLS,
                crate::error::count(w),
                crate::error::count(h)
            ),
        ));
    }
    Ok(())
}

/// The warnings of a grid preset whose fields mean nothing: an inflation
/// shape or inflated bounds with no inflation.
fn grid_warnings(ctx: &Ctx, (i, g): (usize, &RawGrid), inflation: f64, warnings: &mut Vec<String>) {
    let at = |line: usize, field: &str, what: String| {
        format!("{}:{line}: field `grids[{i}].{field}` {what}", ctx.file)
    };
    if inflation == 0.0 {
        if let Some(s) = &g.inflation_shape {
            warnings.push(at(
                ctx.line(s),
                "inflation_shape",
                format!("is {:?} with no inflation: it has no effect", s.get_ref()),
            ));
        }
        if let Some(s) = g.inflate_bounds.as_ref().filter(|s| *s.get_ref()) {
            warnings.push(at(
                ctx.line(s),
                "inflate_bounds",
                "is true with no inflation: it has no effect".into(),
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_field_is_found_at_its_line_in_tables_arrays_and_dotted_keys() {
        let text = "name = \"w\"\n\n[control]\nperiod = 0.1\nkp_v = 1.0\n\n[[grids]]\nname = \"a\"\n\n[[grids]]\nname = \"b\"\nresolution = 0.5\n\n[physics]\nnoise.slip = 0.1\n";
        let ctx = Ctx::new(text, "w.toml");
        assert_eq!(ctx.line_of(&["name"]), 1);
        assert_eq!(ctx.line_of_field("control", "kp_v"), 5);
        assert_eq!(ctx.line_of(&["grids", "1", "resolution"]), 12);
        assert_eq!(ctx.line_of(&["physics", "noise", "slip"]), 15);
        // Not written: a default, line 0.
        assert_eq!(ctx.line_of_field("control", "ki_v"), 0);
        assert_eq!(ctx.line_of(&["grids", "5", "resolution"]), 0);
        let e = ctx.at_field(Error::argument("control kp_v", -1, "a finite number > 0"));
        assert_eq!(
            e.to_string(),
            "w.toml:5: field `control.kp_v` is -1, expected a finite number > 0"
        );
        // An error of no section stays as it is.
        let e = ctx.at_field(Error::argument("speed", 3, "at most 2"));
        assert_eq!(e.to_string(), "speed is 3, expected at most 2");
    }
}
