//! The world: a rectangle of the plane in metres, its obstacles, the robot,
//! named grid presets and named cases.
//!
//! Frame: `x` grows to the right (east), `y` grows upward (north), both in
//! metres; headings are in radians, counter-clockwise from the `+x` axis.
//! A world is read once from a TOML file (format in `worlds/README.md`),
//! validated into [`World`], and trusted from then on.

mod file;
pub mod map;
mod params;
mod physics;
mod scene;

use std::fmt;
use std::path::Path;

use crate::error::{Error, Result};
use crate::geometry::Point2;

pub use self::file::{
    MAX_EVENTS, MAX_MOVE_WAYPOINTS, MAX_NAME, MAX_WAYPOINTS, NAME_RULE, WORLD_NAME_RULE,
    is_valid_name, is_valid_world_name,
};
pub use self::params::{
    BYTES_PER_CELL, ControlParams, ControllerKind, DEFAULT_MAX_CELLS, GridParams, HARD_MAX_CELLS,
    InflationShape, MAX_GAIN, MAX_PERIOD, MEMORY_CAP, MIN_PERIOD, NOISE_PERIOD, Noise,
};
pub use self::physics::{
    ContactParams, DEFAULT_PHYSICS_DT, DEFAULT_POST_RADIUS, DriveTrain, GRAVITY, Localization,
    MAX_MOVER_SPEED, MAX_SUBSTEPS_PER_PERIOD, PhysicsNoise, PhysicsOverrides, PhysicsParams,
    TruthGeometry, TruthKind, step_dividing,
};
pub use self::scene::Scene;

/// The reference world of the course's A* assignment, embedded in the binary.
pub const DS1_TOML: &str = include_str!("../../worlds/ds1.toml");

/// The label under which the embedded ds1 world reports its errors.
pub const DS1_LABEL: &str = "worlds/ds1.toml (embedded)";

/// The ds1 world with changing obstacles, embedded for the main job's
/// question 12.
pub const DS1_DYNAMIC_TOML: &str = include_str!("../../worlds/ds1-dynamic.toml");

/// The label under which the embedded ds1-dynamic world reports its errors.
pub const DS1_DYNAMIC_LABEL: &str = "worlds/ds1-dynamic.toml (embedded)";

/// The trap world (a dead end between start and goal), embedded for the
/// ds1 main job's question 12: an online A* that never revisits a cell.
pub const TRAP_TOML: &str = include_str!("../../worlds/trap.toml");

/// The label under which the embedded trap world reports its errors.
pub const TRAP_LABEL: &str = "worlds/trap.toml (embedded)";

/// ds1 with cases where an inadmissible heuristic costs optimality,
/// embedded for the ds1 main job's question 2.
pub const DS1_HEURISTICS_TOML: &str = include_str!("../../worlds/ds1-heuristics.toml");

/// The label under which the embedded ds1-heuristics world reports its
/// errors.
pub const DS1_HEURISTICS_LABEL: &str = "worlds/ds1-heuristics.toml (embedded)";

/// The world's rectangle, m. Invariant: `min.x < max.x`, `min.y < max.y`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Lower-left corner, m.
    pub min: Point2,
    /// Upper-right corner, m.
    pub max: Point2,
}

impl Bounds {
    /// The columns and rows of a grid of `resolution` m cells over the
    /// bounds, as the grid counts them (as floating point: a count past
    /// `u32` is refused by its caller).
    pub fn grid_size(&self, resolution: f64) -> (f64, f64) {
        (
            crate::geometry::snap(self.width() / resolution)
                .ceil()
                .max(1.0),
            crate::geometry::snap(self.height() / resolution)
                .ceil()
                .max(1.0),
        )
    }

    /// Whether `p` lies in the closed rectangle.
    pub fn contains(&self, p: Point2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// Width (x extent), m.
    pub fn width(&self) -> f64 {
        self.max.x - self.min.x
    }

    /// Height (y extent), m.
    pub fn height(&self) -> f64 {
        self.max.y - self.min.y
    }
}

impl fmt::Display for Bounds {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "x in [{}, {}], y in [{}, {}]",
            self.min.x, self.max.x, self.min.y, self.max.y
        )
    }
}

/// The geometry of an obstacle, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A point (a landmark): it occupies the grid cell that contains it.
    Point {
        /// Position, m.
        at: Point2,
    },
    /// A disk: it occupies every cell whose interior it overlaps.
    Circle {
        /// Centre, m.
        center: Point2,
        /// Radius, m (> 0).
        radius: f64,
    },
    /// An axis-aligned rectangle: it occupies every cell whose interior it
    /// overlaps.
    Rect {
        /// Lower-left corner, m.
        min: Point2,
        /// Upper-right corner, m.
        max: Point2,
    },
}

/// One obstacle of the world.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Optional name, unique in the world (events refer to it).
    pub id: Option<String>,
    /// Geometry at the start, m.
    pub shape: Shape,
    /// Whether it exists at the start (an `appear` event can add it later).
    pub present: bool,
}

impl Shape {
    /// The point that places the shape: a point's position, a circle's
    /// centre, a rectangle's lower-left corner. `move` waypoints are
    /// positions of this point.
    pub fn anchor(&self) -> Point2 {
        match *self {
            Shape::Point { at } => at,
            Shape::Circle { center, .. } => center,
            Shape::Rect { min, .. } => min,
        }
    }

    /// The shape moved by `(dx, dy)` metres.
    #[must_use]
    pub fn translated(&self, dx: f64, dy: f64) -> Shape {
        let t = |p: Point2| Point2::new(p.x + dx, p.y + dy);
        match *self {
            Shape::Point { at } => Shape::Point { at: t(at) },
            Shape::Circle { center, radius } => Shape::Circle {
                center: t(center),
                radius,
            },
            Shape::Rect { min, max } => Shape::Rect {
                min: t(min),
                max: t(max),
            },
        }
    }
}

/// When an event fires.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EventTrigger {
    /// At a time, s (>= 0).
    At(f64),
    /// When the robot's cell centre first lies in the rectangle.
    RobotEnters(Bounds),
}

/// What an event does to its obstacle.
#[derive(Debug, Clone, PartialEq)]
pub enum EventAction {
    /// The obstacle comes into existence.
    Appear,
    /// The obstacle is removed.
    Vanish,
    /// The obstacle's anchor travels through the waypoints at a speed.
    Move {
        /// Positions of the anchor, m, visited in order.
        waypoints: Vec<Point2>,
        /// Speed along the waypoints, m/s (> 0).
        speed: f64,
    },
}

/// A timed or triggered change of one obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Index of the obstacle in [`World::obstacles`].
    pub obstacle: usize,
    /// When it fires.
    pub trigger: EventTrigger,
    /// What it does.
    pub action: EventAction,
}

/// Velocity and acceleration limits of the robot. SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotLimits {
    /// Largest linear speed, m/s (typical 0.5).
    pub max_speed: f64,
    /// Largest angular speed, rad/s (typical 2.0).
    pub max_omega: f64,
    /// Largest linear acceleration, m/s² (ds1: 0.288).
    pub max_accel: f64,
    /// Largest angular acceleration, rad/s² (ds1: 5.579).
    pub max_alpha: f64,
}

/// The largest limits a robot may have: faster than any wheeled robot
/// gridnav simulates (20 m/s is what the physics' continuous collision
/// detection is tested at).
pub const LIMIT_CAPS: RobotLimits = RobotLimits {
    max_speed: 20.0,
    max_omega: 100.0,
    max_accel: 100.0,
    max_alpha: 1000.0,
};

/// A field outside its domain: which, its value, and what it accepts.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldProblem {
    /// The field's name (such as `max_speed`).
    pub name: &'static str,
    /// Its value.
    pub value: f64,
    /// What it accepts.
    pub expected: String,
}

impl RobotLimits {
    /// The first field outside its domain (finite, > 0, at most
    /// [`LIMIT_CAPS`]): its name, value and what it accepts.
    pub fn check(&self) -> Option<FieldProblem> {
        let c = LIMIT_CAPS;
        [
            ("max_speed", self.max_speed, c.max_speed, "m/s"),
            ("max_omega", self.max_omega, c.max_omega, "rad/s"),
            ("max_accel", self.max_accel, c.max_accel, "m/s^2"),
            ("max_alpha", self.max_alpha, c.max_alpha, "rad/s^2"),
        ]
        .into_iter()
        .find(|&(_, v, cap, _)| !(v.is_finite() && v > 0.0 && v <= cap))
        .map(|(name, value, cap, unit)| FieldProblem {
            name,
            value,
            expected: format!("a finite limit > 0 and <= {cap} {unit}"),
        })
    }

    /// [`RobotLimits::check`] as an error.
    ///
    /// # Errors
    /// [`Error::Argument`] naming the field (`robot.max_speed`, ...).
    pub fn validate(&self) -> Result<()> {
        match self.check() {
            Some(p) => Err(Error::argument(
                format!("robot.{}", p.name),
                p.value,
                p.expected,
            )),
            None => Ok(()),
        }
    }
}

impl Default for RobotLimits {
    fn default() -> Self {
        RobotLimits {
            max_speed: 0.5,
            max_omega: 2.0,
            max_accel: 0.288,
            max_alpha: 5.579,
        }
    }
}

/// The robot: a disk on wheels (unicycle kinematics).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Robot {
    /// Radius of the robot's disk, m (typical 0.15).
    pub radius: f64,
    /// Heading at the start, rad, counter-clockwise from `+x` (ds1: -π/2).
    pub start_heading: f64,
    /// Velocity and acceleration limits.
    pub limits: RobotLimits,
    /// Mass, inertia, wheels, motors and tyres of the physics body.
    pub drive: DriveTrain,
}

impl Default for Robot {
    fn default() -> Self {
        Robot {
            radius: 0.15,
            start_heading: 0.0,
            limits: RobotLimits::default(),
            drive: DriveTrain::for_radius(0.15),
        }
    }
}

/// A named grid preset: how to rasterize the world for planning.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPreset {
    /// Name, unique in the world (such as `coarse`).
    pub name: String,
    /// Resolution, inflation and cell cap.
    pub params: GridParams,
}

/// A named planning query: start, goal and the grid preset it uses.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Name, unique in the world (such as `fine-A`).
    pub name: String,
    /// Start point, m, inside the bounds.
    pub start: Point2,
    /// Goal point, m, inside the bounds.
    pub goal: Point2,
    /// Name of the grid preset (a key of [`World::grids`]).
    pub grid: String,
}

/// A validated world.
#[derive(Debug, Clone, PartialEq)]
pub struct World {
    /// Short name (such as `ds1`).
    pub name: String,
    /// Free text describing the world.
    pub description: String,
    /// Where the world came from (a path, or the embedded label), for messages.
    pub source: String,
    /// The rectangle of the world; its edges are walls.
    pub bounds: Bounds,
    /// Obstacles, in file order.
    pub obstacles: Vec<Obstacle>,
    /// The robot.
    pub robot: Robot,
    /// Grid presets, in file order.
    pub grids: Vec<GridPreset>,
    /// Cases, in file order.
    pub cases: Vec<Case>,
    /// Timed and triggered obstacle events, in file order.
    pub events: Vec<Event>,
    /// The controller's defaults for runs on this world (`[control]`).
    pub control: ControlParams,
    /// The kinematic model's default noise (`[noise]`).
    pub noise: Noise,
    /// The physical world of runs (`[physics]`, `[physics_noise]`): the
    /// same for every planning grid.
    pub physics: PhysicsParams,
    /// What the file holds that means nothing (an inflation shape with no
    /// inflation, an inflation under one cell): each a message naming the
    /// file, line and field, which the binary prints once as `warning: ...`
    /// on stderr. Empty for the embedded ds1.
    pub warnings: Vec<String>,
    /// The map the world wraps (`[map]`, or a map file given as the
    /// world), whose blocked pixels are the last of [`World::obstacles`].
    pub map: Option<map::MapInfo>,
}

/// The files a world was read from: the world file's bytes (for a map
/// given as the world, the `[map]` table that stands for it) and the map
/// files it read, each by its base name. A sweep folder carries them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WorldFiles {
    /// The world file's bytes.
    pub world: Vec<u8>,
    /// The map files read, in the order read (none without `[map]`).
    pub maps: Vec<map::MapFile>,
}

impl WorldFiles {
    /// The embedded ds1 world's.
    pub fn ds1() -> WorldFiles {
        WorldFiles {
            world: DS1_TOML.as_bytes().to_vec(),
            maps: Vec::new(),
        }
    }
}

/// How the output names the world's bounds when the robot touches them:
/// not a valid obstacle id, so no obstacle can share it.
pub const WALL_NAME: &str = "#wall";

impl World {
    /// The obstacle of index `i` as the output names it: its `id`, or
    /// `#i` (its index in the world file, from 0) without one. No id starts
    /// with `#`.
    pub fn obstacle_name(&self, i: usize) -> String {
        match self.obstacles.get(i).and_then(|o| o.id.as_ref()) {
            Some(id) => id.clone(),
            None => format!("#{i}"),
        }
    }

    /// The finest grid preset's resolution, m (`None` without presets).
    pub fn finest_resolution(&self) -> Option<f64> {
        self.grids
            .iter()
            .map(|g| g.params.resolution)
            .reduce(f64::min)
    }

    /// The warning for a planning grid whose inflation is below the
    /// robot's radius (a plan that keeps the margin may still bring the
    /// body into an obstacle), naming the grid, its inflation, its
    /// resolutions (m) and the radius; `None` when the margin covers the
    /// robot. A world's own presets are its author's choice: callers warn
    /// only for grids a user made (`--resolution`, `--inflation`, a sweep's
    /// axes).
    pub fn margin_warning(
        &self,
        grid: &str,
        resolutions: &[f64],
        inflation: f64,
    ) -> Option<String> {
        let r = self.robot.radius;
        let cells: Vec<String> = resolutions
            .iter()
            .map(|&v| crate::error::shown(v))
            .collect();
        (inflation < r).then(|| {
            format!(
                "warning: grid {grid} ({} m cells) is inflated by {} m, less than the robot's radius {} m: a plan may bring the body into an obstacle (an inflation of at least {} m keeps it clear)",
                cells.join(", "),
                crate::error::shown(inflation),
                crate::error::shown(r),
                crate::error::shown(r)
            )
        })
    }

    /// Parses and validates a world from TOML text; `source` names it in
    /// errors, and a `[map]`'s file is read relative to its folder.
    ///
    /// # Errors
    /// [`Error::Syntax`] for malformed TOML or fields that do not fit the
    /// schema, [`Error::Field`] for values outside their domain (with the line),
    /// [`Error::UnknownName`] for a case naming an unknown grid preset.
    ///
    /// ```
    /// let w = gridnav::World::from_toml_str(gridnav::world::DS1_TOML, "ds1.toml").unwrap();
    /// assert_eq!(w.obstacles.len(), 15);
    /// assert_eq!(w.cases.len(), 6);
    /// ```
    pub fn from_toml_str(text: &str, source: &str) -> Result<World> {
        parse_at(text, Path::new(source), map::MapFiles::Disk, None).map(|(w, _)| w)
    }

    /// Reads and validates a world file (TOML), or a map file given as
    /// the world (a ROS `map_server` YAML or a MovingAI `.map`; see
    /// [`map`]).
    ///
    /// # Errors
    /// [`Error::Io`] when the file cannot be read, else as
    /// [`World::from_toml_str`] or [`map::wrapper`].
    pub fn load(path: &Path) -> Result<World> {
        Ok(World::load_files(path, None)?.0)
    }

    /// [`World::load`], with the files read; `unknown` (`--unknown`) says
    /// what a map's unknown pixels are, over the world file's `[map]
    /// unknown`.
    ///
    /// # Errors
    /// As [`World::load`]; [`Error::Argument`] naming `unknown` for a
    /// world without a map.
    pub fn load_files(path: &Path, unknown: Option<map::Unknown>) -> Result<(World, WorldFiles)> {
        let bytes = World::file_bytes(path, unknown)?;
        let unknown = unknown.filter(|_| !map::is_map_file(path));
        let (world, maps) = parse_at(utf8(&bytes, path)?, path, map::MapFiles::Disk, unknown)?;
        if let (Some(u), None) = (unknown, &world.map) {
            return Err(Error::argument(
                "unknown",
                u,
                format!(
                    "a world with a map ({} has no [map] table): drop it",
                    path.display()
                ),
            ));
        }
        let files = WorldFiles { world: bytes, maps };
        Ok((world, files))
    }

    /// The world file's own bytes at `path`, its map files not read: the
    /// file (at most [`map::MAX_WORLD_FILE_BYTES`]), or for a bare map
    /// file the `[map]` world that wraps it ([`map::wrapper`], with
    /// `unknown`).
    ///
    /// # Errors
    /// As [`map::read_file`] and [`map::wrapper`].
    pub fn file_bytes(path: &Path, unknown: Option<map::Unknown>) -> Result<Vec<u8>> {
        Ok(if map::is_map_file(path) {
            map::wrapper(path, unknown.unwrap_or_default())?.into_bytes()
        } else {
            map::read_file(path, map::MAX_WORLD_FILE_BYTES)?
        })
    }

    /// The world of a folder's copies `files` of a world file and its
    /// maps: the world file named as `path` in messages, its map files
    /// read from the copies by their base names (named as in `dir`).
    ///
    /// # Errors
    /// As [`World::load`], the copies' missing files as [`Error::Io`].
    pub fn from_files(files: &WorldFiles, path: &Path, dir: &Path) -> Result<World> {
        let carried = map::MapFiles::Carried {
            dir,
            files: &files.maps,
        };
        parse_at(utf8(&files.world, path)?, path, carried, None).map(|(w, _)| w)
    }

    /// A world file's bytes read from `path` (named in errors), parsed
    /// and validated, its map files read beside it.
    ///
    /// # Errors
    /// [`Error::Io`] for bytes that are not UTF-8, else as
    /// [`World::from_toml_str`].
    pub fn from_file_bytes(bytes: &[u8], path: &Path) -> Result<World> {
        parse_at(utf8(bytes, path)?, path, map::MapFiles::Disk, None).map(|(w, _)| w)
    }

    /// The embedded reference world (the ds1 landmarks).
    ///
    /// # Panics
    /// Never in a released build: the embedded file is validated by the tests.
    pub fn ds1() -> World {
        World::from_toml_str(DS1_TOML, DS1_LABEL).expect("the embedded ds1 world is valid")
    }

    /// The embedded ds1 world with changing obstacles (`ds1-dynamic`).
    ///
    /// # Panics
    /// Never in a released build: the embedded file is validated by the tests.
    pub fn ds1_dynamic() -> World {
        World::from_toml_str(DS1_DYNAMIC_TOML, DS1_DYNAMIC_LABEL)
            .expect("the embedded ds1-dynamic world is valid")
    }

    /// The embedded trap world (`trap`).
    ///
    /// # Panics
    /// Never in a released build: the embedded file is validated by the tests.
    pub fn trap() -> World {
        World::from_toml_str(TRAP_TOML, TRAP_LABEL).expect("the embedded trap world is valid")
    }

    /// The embedded ds1-heuristics world.
    ///
    /// # Panics
    /// Never in a released build: the embedded file is validated by the tests.
    pub fn ds1_heuristics() -> World {
        World::from_toml_str(DS1_HEURISTICS_TOML, DS1_HEURISTICS_LABEL)
            .expect("the embedded ds1-heuristics world is valid")
    }

    /// The case named `name`.
    ///
    /// # Errors
    /// [`Error::UnknownName`] listing the known cases.
    pub fn case(&self, name: &str) -> Result<&Case> {
        self.cases
            .iter()
            .find(|c| c.name == name)
            .ok_or_else(|| Error::UnknownName {
                kind: "case",
                name: name.to_string(),
                known: join_names(self.cases.iter().map(|c| c.name.as_str())),
            })
    }

    /// The grid preset named `name`.
    ///
    /// # Errors
    /// [`Error::UnknownName`] listing the known presets.
    pub fn grid(&self, name: &str) -> Result<&GridPreset> {
        self.grids
            .iter()
            .find(|g| g.name == name)
            .ok_or_else(|| Error::UnknownName {
                kind: "grid",
                name: name.to_string(),
                known: join_names(self.grids.iter().map(|g| g.name.as_str())),
            })
    }

    /// Checks that `p` lies inside the bounds; `what` names it in the error.
    ///
    /// # Errors
    /// [`Error::Argument`] when it does not.
    pub fn check_inside(&self, what: &str, p: Point2) -> Result<()> {
        if p.x.is_finite() && p.y.is_finite() && self.bounds.contains(p) {
            Ok(())
        } else {
            Err(Error::argument(
                what,
                p,
                format!("a point inside the world bounds ({})", self.bounds),
            ))
        }
    }
}

/// The world of the file text `text` read from `path` (named in
/// messages; its `[map]`'s file read from `from`, relative to its folder),
/// `unknown` over the file's `[map] unknown`; with the map files read.
fn parse_at(
    text: &str,
    path: &Path,
    from: map::MapFiles,
    unknown: Option<map::Unknown>,
) -> Result<(World, Vec<map::MapFile>)> {
    let mut load = file::Load {
        reader: map::MapReader::new(from),
        unknown,
        by: path.to_path_buf(),
    };
    let world = file::parse(text, &path.display().to_string(), &mut load)?;
    Ok((world, load.reader.read))
}

/// `bytes` (read from `path`) as text.
fn utf8<'b>(bytes: &'b [u8], path: &Path) -> Result<&'b str> {
    std::str::from_utf8(bytes).map_err(|_| Error::Io {
        path: path.to_path_buf(),
        source: std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        ),
    })
}

fn join_names<'a>(names: impl Iterator<Item = &'a str>) -> String {
    let all: Vec<&str> = names.collect();
    if all.is_empty() {
        "(none)".to_string()
    } else {
        all.join(", ")
    }
}
