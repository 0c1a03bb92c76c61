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

/// The 1-based line of the first top-level `key = ...` in `text` (0 when
/// none is found).
fn line_of_key(text: &str, key: &str) -> usize {
    text.lines()
        .position(|l| {
            l.trim_start()
                .strip_prefix(key)
                .is_some_and(|r| r.trim_start().starts_with('='))
        })
        .map_or(0, |i| i + 1)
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
    bounds: RawBounds,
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

/// Turns byte spans into 1-based line numbers and builds field errors.
struct Ctx<'a> {
    text: &'a str,
    file: &'a str,
}

impl Ctx<'_> {
    fn line<T>(&self, s: &Spanned<T>) -> usize {
        let at = s.span().start.min(self.text.len());
        self.text
            .get(..at)
            .unwrap_or(self.text)
            .matches('\n')
            .count()
            + 1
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
            line: line_of_key(ctx.text, "description"),
            field: "description".into(),
            value: format!("{:?}", shorten(&raw.description)),
            expected: format!("visible text: it holds {c}"),
        });
    }
    Ok(())
}

pub(super) fn parse(text: &str, file: &str) -> Result<World> {
    let raw: RawWorld = toml::from_str(text).map_err(|e| {
        table_form(text, file).unwrap_or_else(|| Error::Syntax {
            file: file.to_string(),
            message: e.to_string().trim_end().to_string(),
        })
    })?;
    let ctx = Ctx { text, file };
    let bounds = bounds(&ctx, &raw.bounds)?;
    let robot = robot(&ctx, &raw.robot, &bounds)?;
    let mut ids = HashSet::new();
    let obstacles = raw
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| obstacle(&ctx, i, o, &bounds, &mut ids))
        .collect::<Result<Vec<_>>>()?;
    let mut names = HashSet::new();
    let mut warnings = Vec::new();
    let grids = raw
        .grids
        .iter()
        .enumerate()
        .map(|ig| grid(&ctx, ig, &bounds, &mut names, &mut warnings))
        .collect::<Result<Vec<_>>>()?;
    let mut names = HashSet::new();
    let mut cases = Vec::with_capacity(raw.cases.len());
    for (i, c) in raw.cases.iter().enumerate() {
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
            start: ctx.inside(&c.start, &field("start"), &bounds)?,
            goal: ctx.inside(&c.goal, &field("goal"), &bounds)?,
            grid: grid_name.clone(),
        });
    }
    check_event_counts(&ctx, &raw.events)?;
    let events = raw
        .events
        .iter()
        .enumerate()
        .map(|(i, e)| event(&ctx, i, e, &obstacles, &bounds))
        .collect::<Result<Vec<_>>>()?;
    let control = control(&ctx, &raw.control, &bounds)?;
    if let Some(s) = &raw.control.corner_speed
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
    let noise = noise(&ctx, &raw.noise)?;
    let mut physics = physics(
        &ctx,
        &raw.physics,
        &raw.physics_noise,
        &grids,
        &control,
        &bounds,
    )?;
    // The robot's localization belongs to the physics run.
    physics.localization = localization(&ctx, &raw.robot)?;
    check_texts(&ctx, &raw)?;
    Ok(World {
        control,
        noise,
        physics,
        events,
        name: raw.name.into_inner(),
        description: raw.description,
        source: file.to_string(),
        bounds,
        obstacles,
        robot,
        grids,
        cases,
        warnings,
    })
}

fn control(ctx: &Ctx, r: &RawControl, bounds: &Bounds) -> Result<ControlParams> {
    let params = control_fields(ctx, r)?;
    // The checks that weigh fields together or against the world, named
    // at the line of the field they refuse.
    let side = bounds.width().min(bounds.height());
    params
        .validate()
        .and_then(|()| params.check_tolerances(side))
        .map_err(|e| at_control_line(ctx, r, e))?;
    Ok(params)
}

/// `e`, an error of [`ControlParams`]'s checks naming `control NAME`, as
/// the error of the line of `control.NAME` in the file.
fn at_control_line(ctx: &Ctx, r: &RawControl, e: Error) -> Error {
    let Error::Argument {
        name,
        value,
        expected,
    } = e
    else {
        return e;
    };
    let field = name.strip_prefix("control ").unwrap_or(&name);
    let span = match field {
        "kp_v" => &r.kp_v,
        "ki_v" => &r.ki_v,
        "kp_omega" => &r.kp_omega,
        "ki_omega" => &r.ki_omega,
        "integral_limit_v" => &r.integral_limit_v,
        "integral_limit_omega" => &r.integral_limit_omega,
        "period" => &r.period,
        "waypoint_tolerance" => &r.waypoint_tolerance,
        "goal_tolerance" => &r.goal_tolerance,
        "turn_in_place" => &r.turn_in_place,
        "corner_speed" => &r.corner_speed,
        _ => &None,
    };
    match span {
        Some(s) => Error::Field {
            file: ctx.file.to_string(),
            line: ctx.line(s),
            field: format!("control.{field}"),
            value,
            expected,
        },
        None => Error::Argument {
            name,
            value,
            expected,
        },
    }
}

fn control_fields(ctx: &Ctx, r: &RawControl) -> Result<ControlParams> {
    let d = ControlParams::default();
    let value = |s: &Option<Spanned<f64>>, name: &str, default: f64, strict: bool| match s {
        Some(s) => ctx.number(
            s,
            &format!("control.{name}"),
            if strict {
                "a finite number > 0"
            } else {
                "a finite number >= 0"
            },
            |v| if strict { v > 0.0 } else { v >= 0.0 },
        ),
        None => Ok(default),
    };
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
    let kp_v = match &r.kp_v {
        Some(s) => ctx.number(s, "control.kp_v", "a finite number > 0, 1/s", |v| v > 0.0)?,
        None => d.kp_v,
    };
    Ok(ControlParams {
        kind,
        kp_v,
        ki_v: value(&r.ki_v, "ki_v", d.ki_v, false)?,
        kp_omega: value(&r.kp_omega, "kp_omega", d.kp_omega, false)?,
        ki_omega: value(&r.ki_omega, "ki_omega", d.ki_omega, false)?,
        integral_limit_v: value(
            &r.integral_limit_v,
            "integral_limit_v",
            d.integral_limit_v,
            false,
        )?,
        integral_limit_omega: value(
            &r.integral_limit_omega,
            "integral_limit_omega",
            d.integral_limit_omega,
            false,
        )?,
        period: value(&r.period, "period", d.period, true)?,
        waypoint_tolerance: value(
            &r.waypoint_tolerance,
            "waypoint_tolerance",
            d.waypoint_tolerance,
            true,
        )?,
        goal_tolerance: value(&r.goal_tolerance, "goal_tolerance", d.goal_tolerance, true)?,
        turn_in_place: value(&r.turn_in_place, "turn_in_place", d.turn_in_place, true)?,
        corner_speed: value(&r.corner_speed, "corner_speed", d.corner_speed, false)?,
    })
}

fn noise(ctx: &Ctx, r: &RawNoise) -> Result<Noise> {
    let d = Noise::DEFAULT;
    let sigma = |s: &Option<Spanned<f64>>, name: &str, default: f64, cap: f64, unit: &str| match s {
        Some(s) => ctx.number(
            s,
            &format!("noise.{name}"),
            &format!("a sigma from 0 to {cap} {unit}"),
            |v| (0.0..=cap).contains(&v),
        ),
        None => Ok(default),
    };
    Ok(Noise {
        xy: sigma(&r.xy, "xy", d.xy, 1.0, "m")?,
        theta: sigma(&r.theta, "theta", d.theta, std::f64::consts::PI, "rad")?,
        v: sigma(&r.v, "v", d.v, 20.0, "m/s")?,
        omega: sigma(&r.omega, "omega", d.omega, 100.0, "rad/s")?,
    })
}

fn physics(
    ctx: &Ctx,
    r: &RawPhysics,
    n: &RawPhysicsNoise,
    grids: &[GridPreset],
    control: &ControlParams,
    bounds: &Bounds,
) -> Result<PhysicsParams> {
    let d = PhysicsParams::default();
    let positive = |s: &Option<Spanned<f64>>, field: &str, default: f64| match s {
        Some(s) => ctx.number(s, field, "a finite number > 0", |v| v > 0.0),
        None => Ok(default),
    };
    let finest = grids
        .iter()
        .map(|g| g.params.resolution)
        .fold(f64::INFINITY, f64::min);
    let default_res = if finest.is_finite() { finest } else { 0.1 };
    let truth = match r.truth.as_ref().map(|s| (s, s.get_ref().as_str())) {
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
                resolution: positive(&r.truth_resolution, "physics.truth_resolution", default_res)?,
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
                post_radius: positive(
                    &r.post_radius,
                    "physics.post_radius",
                    super::DEFAULT_POST_RADIUS,
                )?,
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
    };
    // Without a `dt`, the largest step up to the default that divides the
    // control period.
    let dt = positive(
        &r.dt,
        "physics.dt",
        super::step_dividing(control.period, d.dt),
    )?;
    let noise = physics_noise(ctx, n)?;
    let contact = contact_params(ctx, r)?;
    let p = PhysicsParams {
        dt,
        truth,
        noise,
        contact,
        localization: super::Localization::Truth,
    };
    if let (Err(e), Some(raw)) = (p.check_truth_cells(bounds), &r.truth_resolution) {
        return Err(Error::Field {
            file: ctx.file.to_string(),
            line: ctx.line(raw),
            field: "physics.truth_resolution".into(),
            value: crate::error::value_text(raw.get_ref()),
            expected: match e {
                Error::Argument { expected, .. } => expected,
                other => other.to_string(),
            },
        });
    }
    if p.validate(control.period).is_err() {
        let at = r.dt.as_ref().map_or(0, |s| ctx.line(s));
        return Err(Error::Field {
            file: ctx.file.to_string(),
            line: at,
            field: "physics.dt".into(),
            value: crate::error::value_text(dt),
            expected: format!(
                "a step > 0 s that divides control.period ({} s) into at most {} steps",
                control.period,
                crate::world::MAX_SUBSTEPS_PER_PERIOD
            ),
        });
    }
    Ok(p)
}

/// `[physics_noise]`: each sigma within its bound.
fn physics_noise(ctx: &Ctx, n: &RawPhysicsNoise) -> Result<PhysicsNoise> {
    let dn = PhysicsNoise::DEFAULT;
    let sigma = |s: &Option<Spanned<f64>>, name: &str, default: f64, limit: f64| match s {
        Some(s) => ctx.number(
            s,
            &format!("physics_noise.{name}"),
            &format!("a finite sigma >= 0 and < {limit}"),
            |v| v >= 0.0 && v < limit,
        ),
        None => Ok(default),
    };
    Ok(PhysicsNoise {
        wheel_speed: sigma(&n.wheel_speed, "wheel_speed", dn.wheel_speed, 10.0)?,
        slip: sigma(&n.slip, "slip", dn.slip, 0.3)?,
        wheel_radius: sigma(&n.wheel_radius, "wheel_radius", dn.wheel_radius, 0.3)?,
        track_width: sigma(&n.track_width, "track_width", dn.track_width, 0.3)?,
        mass: sigma(&n.mass, "mass", dn.mass, 0.3)?,
        encoder: sigma(&n.encoder, "encoder", dn.encoder, 0.3)?,
    })
}

/// `[physics]`'s contact material and episode gaps: each value as written
/// (finite), then [`super::ContactParams::check`], the error on the line
/// of the field it is about.
fn contact_params(ctx: &Ctx, r: &RawPhysics) -> Result<super::ContactParams> {
    let dc = super::ContactParams::DEFAULT;
    let fields = [
        ("obstacle_friction", &r.obstacle_friction, dc.friction),
        (
            "obstacle_restitution",
            &r.obstacle_restitution,
            dc.restitution,
        ),
        ("episode_gap", &r.episode_gap, dc.episode_gap),
        (
            "episode_gap_distance",
            &r.episode_gap_distance,
            dc.episode_gap_distance,
        ),
    ];
    let mut v = [0.0; 4];
    for (slot, (name, raw, default)) in v.iter_mut().zip(&fields) {
        *slot = match raw {
            Some(s) => ctx.number(s, &format!("physics.{name}"), "a finite number", |_| true)?,
            None => *default,
        };
    }
    let c = super::ContactParams {
        friction: v[0],
        restitution: v[1],
        episode_gap: v[2],
        episode_gap_distance: v[3],
    };
    match c.check() {
        None => Ok(c),
        Some(p) => {
            let raw = fields
                .iter()
                .find(|f| f.0 == p.name)
                .and_then(|f| f.1.as_ref());
            Err(Error::Field {
                file: ctx.file.to_string(),
                line: raw.map_or(0, |s| ctx.line(s)),
                field: format!("physics.{}", p.name),
                value: crate::error::value_text(p.value),
                expected: p.expected,
            })
        }
    }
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
    // Each value as written (finite), then each struct's own check; an
    // error names the line of the field it is about.
    let finite = |s: &Option<Spanned<f64>>, field: &str, default: f64| match s {
        Some(s) => ctx.number(s, field, "a finite number", |_| true),
        None => Ok(default),
    };
    let field_error = |raw: &Option<Spanned<f64>>, name: &str, v: f64, expected: String| {
        let line = raw.as_ref().map_or(0, |s| ctx.line(s));
        Error::Field {
            file: ctx.file.to_string(),
            line,
            field: format!("robot.{name}"),
            value: crate::error::value_text(v),
            expected,
        }
    };
    let dl = RobotLimits::default();
    let limits = RobotLimits {
        max_speed: finite(&r.max_speed, "robot.max_speed", dl.max_speed)?,
        max_omega: finite(&r.max_omega, "robot.max_omega", dl.max_omega)?,
        max_accel: finite(&r.max_accel, "robot.max_accel", dl.max_accel)?,
        max_alpha: finite(&r.max_alpha, "robot.max_alpha", dl.max_alpha)?,
    };
    if let Some(super::FieldProblem {
        name,
        value: v,
        expected,
    }) = limits.check()
    {
        let raw = match name {
            "max_speed" => &r.max_speed,
            "max_omega" => &r.max_omega,
            "max_accel" => &r.max_accel,
            _ => &r.max_alpha,
        };
        return Err(field_error(raw, name, v, expected));
    }
    let dd = DriveTrain::for_radius(radius);
    let mass = finite(&r.mass, "robot.mass", dd.mass)?;
    let drive = DriveTrain {
        mass,
        inertia: finite(&r.inertia, "robot.inertia", dd.inertia * mass / dd.mass)?,
        track_width: finite(&r.track_width, "robot.track_width", dd.track_width)?,
        friction: finite(&r.friction, "robot.friction", dd.friction)?,
        rolling_resistance: finite(
            &r.rolling_resistance,
            "robot.rolling_resistance",
            dd.rolling_resistance,
        )?,
        motor_time_constant: finite(
            &r.motor_time_constant,
            "robot.motor_time_constant",
            dd.motor_time_constant,
        )?,
    };
    if let Some(super::FieldProblem {
        name,
        value: v,
        expected,
    }) = drive.check(radius)
    {
        let raw = match name {
            "mass" => &r.mass,
            "inertia" => &r.inertia,
            "track_width" => &r.track_width,
            "friction" => &r.friction,
            "rolling_resistance" => &r.rolling_resistance,
            _ => &r.motor_time_constant,
        };
        return Err(field_error(raw, name, v, expected));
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
    let shape = match (kind, &o.at, &o.center, &o.radius, &o.min, &o.max) {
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
    };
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
        "move" => {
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
            EventAction::Move { waypoints, speed }
        }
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
    let resolution = ctx.number(
        &g.resolution,
        &field("resolution"),
        "a cell size > 0 m",
        |v| v > 0.0,
    )?;
    let inflation = match &g.inflation {
        Some(s) => ctx.number(s, &field("inflation"), "a radius >= 0 m", |v| v >= 0.0)?,
        None => 0.0,
    };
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
    // Every preset, used by a case or not, fits the memory cap.
    let (w, h) = bounds.grid_size(resolution);
    if w * h > super::HARD_MAX_CELLS as f64 {
        return Err(ctx.err(
            &g.resolution,
            &field("resolution"),
            crate::error::shown(resolution),
            &format!(
                "a cell side that makes at most {} cells (the memory cap) over the world's bounds: {} x {} cells here",
                super::HARD_MAX_CELLS,
                crate::error::count(w),
                crate::error::count(h)
            ),
        ));
    }
    let inflate_bounds = g.inflate_bounds.as_ref().is_some_and(|s| *s.get_ref());
    grid_warnings(ctx, (i, g), inflation, warnings);
    Ok(GridPreset {
        name,
        params: GridParams {
            resolution,
            inflation,
            inflation_shape,
            max_cells,
            inflate_bounds,
        },
    })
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
